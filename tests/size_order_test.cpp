// Quickhull's seed order (geometry/detail/size_order.hpp): sort_by_size_descending against
// std::sort with the same comparison (the oracle), on both of its paths (below and from 2048
// items), with ties, zeros, −0, subnormals, huge and infinite sizes, and reused buffers.

#include "graspkit/geometry/detail/size_order.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <utility>
#include <vector>

namespace graspkit {
namespace test {
namespace {

using Items = std::vector<std::pair<double, int>>;

Items oracle(Items items) {
  std::sort(items.begin(), items.end(), [](const auto& x, const auto& y) {
    return x.first > y.first || (x.first == y.first && x.second < y.second);
  });
  return items;
}

/// n sizes drawn from `pick`, item i carrying index i (the function's precondition).
template <typename Pick>
Items make_items(int n, Pick pick) {
  Items items(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) items[static_cast<std::size_t>(i)] = {pick(i), i};
  return items;
}

void expect_sorted_like_oracle(const Items& items, Items& scratch,
                               std::vector<std::uint32_t>& counts) {
  Items got = items;
  detail::sort_by_size_descending(got, scratch, counts);
  const Items want = oracle(items);
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    ASSERT_EQ(got[i].second, want[i].second) << "position " << i << " of " << got.size();
    // −0 and +0 compare equal, so compare values, not bits
    ASSERT_EQ(got[i].first, want[i].first) << "position " << i;
  }
}

TEST(SizeOrder, MatchesStdSortOnBothPathsWithTies) {
  std::mt19937 rng(20261225u);
  Items scratch;
  std::vector<std::uint32_t> counts;
  for (const int n : {0, 1, 2, 17, 2047, 2048, 2049, 5000, 200000}) {
    std::uniform_real_distribution<double> u(0.5, 1.5);
    std::uniform_int_distribution<int> level(0, 9);
    // continuous sizes (a sphere's triangles), sizes of few distinct values (a grid's), and
    // a mix over many binades
    const Items continuous = make_items(n, [&](int) { return 1e-4 * u(rng) * u(rng); });
    const Items few = make_items(n, [&](int) { return 0.25 * level(rng); });
    const Items wide =
        make_items(n, [&](int) { return std::ldexp(u(rng), level(rng) * 40 - 200); });
    SCOPED_TRACE(n);
    expect_sorted_like_oracle(continuous, scratch, counts);
    expect_sorted_like_oracle(few, scratch, counts);
    expect_sorted_like_oracle(wide, scratch, counts);
  }
}

TEST(SizeOrder, SpecialValuesOrderAsNumbers) {
  const double tiny = std::numeric_limits<double>::denorm_min();
  const double huge = std::numeric_limits<double>::max();
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<double> values = {0.0, -0.0, tiny, 2 * tiny, 1e-300, 1.0, huge, inf};
  Items scratch;
  std::vector<std::uint32_t> counts;
  for (const int n : {64, 4096}) {  // std::sort path, radix path
    std::mt19937 rng(static_cast<unsigned>(n));
    std::uniform_int_distribution<std::size_t> pick(0, values.size() - 1);
    const Items items = make_items(n, [&](int) { return values[pick(rng)]; });
    SCOPED_TRACE(n);
    expect_sorted_like_oracle(items, scratch, counts);
    // −0 sits among the zeros by index, after every positive size
    Items got = items;
    detail::sort_by_size_descending(got, scratch, counts);
    EXPECT_EQ(got.front().first, inf);
    EXPECT_EQ(got.back().first, 0.0);
  }
}

TEST(SizeOrder, ReusedBuffersDoNotCarryOver) {
  // a large sort, then smaller ones with the grown buffers: the counts restart each call
  Items scratch;
  std::vector<std::uint32_t> counts;
  std::mt19937 rng(7u);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (const int n : {100000, 3000, 2048, 10}) {
    const Items items = make_items(n, [&](int) { return u(rng); });
    SCOPED_TRACE(n);
    expect_sorted_like_oracle(items, scratch, counts);
  }
}

}  // namespace
}  // namespace test
}  // namespace graspkit
