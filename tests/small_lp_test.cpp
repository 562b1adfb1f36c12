// The dense simplex of the hull's step 6 (geometry/detail/small_lp.hpp):
// maximize_lp_from_origin against closed forms, a degenerate program that cycles without
// Bland's rule (Beale's), an unbounded one, and random bounded programs against a brute-force
// oracle that enumerates every vertex.

#include "graspkit/geometry/detail/small_lp.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace graspkit {
namespace test {
namespace {

using LD = long double;

struct Lp {
  int m = 0, k = 0;
  std::vector<LD> a, h, c;
};

LD solve(const Lp& lp, std::vector<LD>* y, bool* ok) {
  std::vector<LD> tableau;
  std::vector<int> basis;
  y->assign(static_cast<std::size_t>(lp.k), 0);
  *ok = detail::maximize_lp_from_origin(lp.m, lp.k, lp.a.data(), lp.h.data(), lp.c.data(),
                                        y->data(), tableau, basis);
  LD obj = 0;
  for (int j = 0; j < lp.k; ++j) obj += lp.c[j] * (*y)[j];
  return obj;
}

bool feasible(const Lp& lp, const std::vector<double>& y, double slack) {
  for (int j = 0; j < lp.k; ++j)
    if (y[j] < -slack) return false;
  for (int r = 0; r < lp.m; ++r) {
    double s = 0;
    for (int j = 0; j < lp.k; ++j) s += static_cast<double>(lp.a[r * lp.k + j]) * y[j];
    if (s > static_cast<double>(lp.h[r]) + slack) return false;
  }
  return true;
}

/// The best objective over all vertices: every choice of k tight constraints among the m rows
/// and the k bounds y ≥ 0 whose solution is feasible (the program is bounded and feasible).
double brute_force_optimum(const Lp& lp) {
  const int total = lp.m + lp.k;
  double best = -std::numeric_limits<double>::infinity();
  std::vector<int> pick(static_cast<std::size_t>(lp.k));
  for (int i = 0; i < lp.k; ++i) pick[static_cast<std::size_t>(i)] = i;
  while (true) {
    Eigen::MatrixXd m(lp.k, lp.k);
    Eigen::VectorXd rhs(lp.k);
    for (int i = 0; i < lp.k; ++i) {
      const int row = pick[static_cast<std::size_t>(i)];
      for (int j = 0; j < lp.k; ++j)
        m(i, j) = row < lp.m ? static_cast<double>(lp.a[row * lp.k + j]) : (row - lp.m == j);
      rhs(i) = row < lp.m ? static_cast<double>(lp.h[row]) : 0;
    }
    Eigen::FullPivLU<Eigen::MatrixXd> lu(m);
    if (lu.isInvertible()) {
      const Eigen::VectorXd x = lu.solve(rhs);
      const std::vector<double> y(x.data(), x.data() + lp.k);
      if (feasible(lp, y, 1e-9)) {
        double obj = 0;
        for (int j = 0; j < lp.k; ++j) obj += static_cast<double>(lp.c[j]) * y[j];
        best = std::max(best, obj);
      }
    }
    // next combination
    int i = lp.k - 1;
    while (i >= 0 && pick[static_cast<std::size_t>(i)] == total - lp.k + i) --i;
    if (i < 0) break;
    ++pick[static_cast<std::size_t>(i)];
    for (int j = i + 1; j < lp.k; ++j)
      pick[static_cast<std::size_t>(j)] = pick[static_cast<std::size_t>(j - 1)] + 1;
  }
  return best;
}

TEST(SmallLp, ClosedForms) {
  // max x + y, x <= 1, y <= 2, x + y <= 2.5: 2.5
  Lp lp{3, 2, {1, 0, 0, 1, 1, 1}, {1, 2, 2.5L}, {1, 1}};
  std::vector<LD> y;
  bool ok = false;
  EXPECT_NEAR(static_cast<double>(solve(lp, &y, &ok)), 2.5, 1e-15);
  EXPECT_TRUE(ok);
  // max 3x + 2y, x + y <= 4, x + 3y <= 6, x <= 3: x = 3, y = 1, 11
  Lp lp2{3, 2, {1, 1, 1, 3, 1, 0}, {4, 6, 3}, {3, 2}};
  EXPECT_NEAR(static_cast<double>(solve(lp2, &y, &ok)), 11.0, 1e-15);
  EXPECT_TRUE(ok);
  EXPECT_NEAR(static_cast<double>(y[0]), 3.0, 1e-15);
  EXPECT_NEAR(static_cast<double>(y[1]), 1.0, 1e-15);
  // the origin optimal: max -x, x <= 1
  Lp lp3{1, 1, {1}, {1}, {-1}};
  EXPECT_EQ(solve(lp3, &y, &ok), 0);
  EXPECT_TRUE(ok);
  // no constraints but a zero objective: bounded at the origin
  Lp lp4{0, 2, {}, {}, {0, 0}};
  EXPECT_EQ(solve(lp4, &y, &ok), 0);
  EXPECT_TRUE(ok);
}

TEST(SmallLp, BealesDegenerateProgramTerminates) {
  // Beale (1955): the textbook rule (most negative reduced cost) cycles from the origin;
  // Bland's rule reaches the optimum 1.25 at y = (1, 0, 1, 0).
  Lp lp{
      3, 4, {0.25L, -8, -1, 9, 0.5L, -12, -0.5L, 3, 0, 0, 1, 0}, {0, 0, 1}, {0.75L, -20, 0.5L, -6}};
  std::vector<LD> y;
  bool ok = false;
  const LD obj = solve(lp, &y, &ok);
  EXPECT_TRUE(ok);
  EXPECT_NEAR(static_cast<double>(obj), brute_force_optimum(lp), 1e-12);
  EXPECT_NEAR(static_cast<double>(obj), 1.25, 1e-12);
}

TEST(SmallLp, UnboundedIsReported) {
  // max x, -x <= 1: unbounded
  Lp lp{1, 1, {-1}, {1}, {1}};
  std::vector<LD> y;
  bool ok = true;
  solve(lp, &y, &ok);
  EXPECT_FALSE(ok);
}

TEST(SmallLp, RandomBoundedProgramsMatchTheVertexOracle) {
  std::mt19937 rng(2026u);
  std::uniform_real_distribution<double> u(-1, 1);
  std::uniform_int_distribution<int> kk(1, 4), mm(1, 6);
  for (int trial = 0; trial < 300; ++trial) {
    Lp lp;
    lp.k = kk(rng);
    lp.m = mm(rng) + lp.k;  // the last k rows bound each variable
    lp.a.assign(static_cast<std::size_t>(lp.m * lp.k), 0);
    lp.h.assign(static_cast<std::size_t>(lp.m), 0);
    lp.c.resize(static_cast<std::size_t>(lp.k));
    for (int r = 0; r < lp.m - lp.k; ++r) {
      for (int j = 0; j < lp.k; ++j) lp.a[r * lp.k + j] = u(rng);
      // some rows tight at the origin (degenerate), the others with room
      lp.h[r] = trial % 3 == 0 && r % 2 == 0 ? 0 : 1 + u(rng);
    }
    for (int j = 0; j < lp.k; ++j) {
      lp.a[(lp.m - lp.k + j) * lp.k + j] = 1;
      lp.h[lp.m - lp.k + j] = 2 + u(rng);
      lp.c[j] = u(rng);
    }
    std::vector<LD> y;
    bool ok = false;
    const LD obj = solve(lp, &y, &ok);
    SCOPED_TRACE(trial);
    ASSERT_TRUE(ok);
    std::vector<double> yd(y.begin(), y.end());
    EXPECT_TRUE(feasible(lp, yd, 1e-12));
    EXPECT_NEAR(static_cast<double>(obj), brute_force_optimum(lp), 1e-10);
  }
}

}  // namespace
}  // namespace test
}  // namespace graspkit
