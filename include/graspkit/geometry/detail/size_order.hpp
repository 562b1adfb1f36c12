#pragma once
/// @file
/// Ordering (size, index) pairs by decreasing size: Quickhull's seed order (step 1 of
/// QuickhullWorkspace::extract). Internal; Eigen-free and allocation-free once its buffers
/// have grown.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <utility>
#include <vector>

namespace graspkit::detail {

/// Sorts `items` by decreasing `first`, ties by increasing `second`.
///
/// Precondition: every `first` is a non-negative double (−0 included; no NaN), and the input is
/// in increasing `second` order (as when item i carries index i). Under it the result is the
/// one total order, whichever path runs: below 2048 items, `std::sort` with that comparison;
/// from 2048 on, a stable least-significant-digit radix sort of the IEEE-754 bit patterns
/// (which order non-negative doubles as unsigned integers), 11 bits per pass, skipping the
/// passes whose digit all items share. On 2·10^5 items it is about 7× faster than `std::sort`.
/// `scratch` and `counts` are the radix sort's buffers, kept by the caller for reuse.
inline void sort_by_size_descending(std::vector<std::pair<double, int>>& items,
                                    std::vector<std::pair<double, int>>& scratch,
                                    std::vector<std::uint32_t>& counts) {
  const std::size_t n = items.size();
  if (n < 2048) {
    std::sort(items.begin(), items.end(), [](const auto& x, const auto& y) {
      return x.first > y.first || (x.first == y.first && x.second < y.second);
    });
    return;
  }
  constexpr int kBits = 11;
  constexpr std::uint64_t kMask = (std::uint64_t{1} << kBits) - 1;
  constexpr int kBuckets = 1 << kBits;
  constexpr int kPasses = (64 + kBits - 1) / kBits;
  // complemented bits: increasing keys are decreasing sizes; −0 counts as +0
  const auto key = [](double x) {
    std::uint64_t u = 0;
    if (x > 0) std::memcpy(&u, &x, sizeof u);
    return ~u;
  };
  counts.assign(static_cast<std::size_t>(kPasses) * kBuckets, 0);
  for (const auto& item : items) {
    const std::uint64_t k = key(item.first);
    for (int j = 0; j < kPasses; ++j)
      ++counts[static_cast<std::size_t>(j) * kBuckets + ((k >> (j * kBits)) & kMask)];
  }
  scratch.resize(n);
  std::pair<double, int>* src = items.data();
  std::pair<double, int>* dst = scratch.data();
  for (int j = 0; j < kPasses; ++j) {
    std::uint32_t* c = counts.data() + static_cast<std::size_t>(j) * kBuckets;
    if (c[(key(src[0].first) >> (j * kBits)) & kMask] == n) continue;  // one digit for all
    std::uint32_t sum = 0;
    for (int b = 0; b < kBuckets; ++b) {
      const std::uint32_t here = c[b];
      c[b] = sum;
      sum += here;
    }
    for (std::size_t i = 0; i < n; ++i)
      dst[c[(key(src[i].first) >> (j * kBits)) & kMask]++] = src[i];
    std::swap(src, dst);
  }
  if (src != items.data()) std::copy(src, src + n, items.data());
}

}  // namespace graspkit::detail
