#pragma once
/// @file
/// Spatial (Morton, Z-order) ordering of 3-D points: the order in which QuickhullWorkspace
/// stores large 3-D inputs, so that the points of one facet's outside set lie close in memory
/// (docs/quickhull.md, "Point order of large 3-D inputs"). Internal; Eigen-free and
/// allocation-free once its buffers have grown.

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

namespace graspkit::detail {

/// Bits per axis of the Morton key: 2^8 cells along each side of the bounding box (2^24
/// cells, against at most a few 10^6 points), so the key fits two 12-bit radix passes.
inline constexpr int kMortonBitsPerAxis = 8;

/// The buffers of morton_order3(), kept by the caller for reuse (8 bytes per point; the keys
/// themselves are held in `order` until the last pass overwrites them).
struct MortonBuffers {
  std::vector<std::uint32_t> sorted_keys, counts;
  std::vector<int> first_pass;
};

/// The Morton order of n 3-D points `xyz` (3 × n, column-major, finite): `order` gets the
/// point indices sorted by the key that interleaves the bits of their cells in a 2^8-per-axis
/// grid over the bounding box (x in the lowest bit of each triple), ties (points in one cell)
/// by increasing index. The order depends only on the coordinates, so the same input gives
/// the same permutation on every platform, and equal points stay in input order. A stable
/// least-significant-digit radix sort, two passes of 12 bits, in O(n): about 0.5 ms for 10^5
/// points, half of it the keys (a spread table instead of bit tricks, 10 bits per axis and
/// 64-bit words took twice as long). Precondition: 0 ≤ n < 2^31.
inline void morton_order3(const double* xyz, int n, std::vector<int>& order, MortonBuffers& buf) {
  const auto size = static_cast<std::size_t>(n);
  order.resize(size);
  if (n == 0) return;
  // the bounding box; points 1, 3, 5, ... and 2, 4, 6, ... apart (two dependency chains)
  double lo[3] = {xyz[0], xyz[1], xyz[2]}, hi[3] = {xyz[0], xyz[1], xyz[2]};
  double lo1[3] = {lo[0], lo[1], lo[2]}, hi1[3] = {lo[0], lo[1], lo[2]};
  std::size_t next = 1;
  for (; next + 1 < size; next += 2)
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], xyz[3 * next + a]);
      hi[a] = std::max(hi[a], xyz[3 * next + a]);
      lo1[a] = std::min(lo1[a], xyz[3 * next + 3 + a]);
      hi1[a] = std::max(hi1[a], xyz[3 * next + 3 + a]);
    }
  for (int a = 0; a < 3; ++a) {
    if (next < size) {
      lo[a] = std::min(lo[a], xyz[3 * next + a]);
      hi[a] = std::max(hi[a], xyz[3 * next + a]);
    }
    lo[a] = std::min(lo[a], lo1[a]);
    hi[a] = std::max(hi[a], hi1[a]);
  }
  constexpr int kCells = 1 << kMortonBitsPerAxis;
  double scale[3];
  for (int a = 0; a < 3; ++a) {
    // cells of width (hi − lo) / 2^8; an axis that is flat, or whose width or its inverse
    // overflows, puts every point in cell 0
    const double width = hi[a] - lo[a];
    const double s = width > 0 ? kCells / width : 0.0;
    scale[a] =
        width <= std::numeric_limits<double>::max() && s <= std::numeric_limits<double>::max()
            ? s
            : 0.0;
  }
  // spread[v]: bit i of v moved to bit 3i
  static const std::array<std::uint32_t, kCells> spread = [] {
    std::array<std::uint32_t, kCells> t{};
    for (std::uint32_t v = 0; v < kCells; ++v)
      for (int b = 0; b < kMortonBitsPerAxis; ++b) t[v] |= ((v >> b) & 1u) << (3 * b);
    return t;
  }();
  constexpr double kTop = kCells - 1;
  // the keys (24 bits) are kept in `order`, whose memory the last pass reuses
  for (std::size_t j = 0; j < size; ++j) {
    const double* p = xyz + 3 * j;
    std::uint32_t key = 0;
    for (int a = 0; a < 3; ++a) {
      // (p − lo)·scale is in [0, 2^8] up to rounding where the width is finite (the top face
      // lands on 2^8 and is clamped into the last cell); with scale 0 and p − lo infinite it
      // is NaN, which the clamp also sends to cell 0
      double c = (p[a] - lo[a]) * scale[a];
      c = c > 0 ? (c < kTop ? c : kTop) : 0.0;
      key |= spread[static_cast<std::size_t>(static_cast<int>(c))] << a;
    }
    order[j] = static_cast<int>(key);
  }
  constexpr int kBits = 12;
  constexpr std::uint32_t kMask = (1u << kBits) - 1;
  constexpr std::size_t kBuckets = std::size_t{1} << kBits;
  buf.counts.assign(2 * kBuckets, 0);
  std::uint32_t* low = buf.counts.data();
  std::uint32_t* high = low + kBuckets;
  for (const int key : order) {
    const auto k = static_cast<std::uint32_t>(key);
    ++low[k & kMask];
    ++high[k >> kBits];
  }
  for (std::uint32_t* c : {low, high}) {
    std::uint32_t sum = 0;
    for (std::size_t b = 0; b < kBuckets; ++b) {
      const std::uint32_t here = c[b];
      c[b] = sum;
      sum += here;
    }
  }
  buf.sorted_keys.resize(size);
  buf.first_pass.resize(size);
  for (std::size_t i = 0; i < size; ++i) {
    const auto k = static_cast<std::uint32_t>(order[i]);
    const std::uint32_t at = low[k & kMask]++;
    buf.sorted_keys[at] = k;
    buf.first_pass[at] = static_cast<int>(i);
  }
  for (std::size_t i = 0; i < size; ++i)
    order[high[buf.sorted_keys[i] >> kBits]++] = buf.first_pass[i];
}

}  // namespace graspkit::detail
