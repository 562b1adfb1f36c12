// Differential tests of graspkit::origin_query (EPA-style origin classification and margin ε)
// against Qhull's full hull (ε = min_f b_f): grasp wrench sets, 6-D sphere sets, shifted 3-D/4-D
// balls with the origin inside, near the boundary and outside, rank-deficient sets, early exit.

#include <gtest/gtest.h>

#include <random>
#include <string>

#include "graspkit/geometry/origin_query.hpp"
#include "support/point_sets.hpp"
#include "support/qhull_oracle.hpp"

namespace graspkit {
namespace test {
namespace {

constexpr unsigned kSeed = 5150;

const char* name(OriginStatus s) {
  switch (s) {
    case OriginStatus::kInside:
      return "kInside";
    case OriginStatus::kBoundary:
      return "kBoundary";
    case OriginStatus::kOutside:
      return "kOutside";
    case OriginStatus::kLowerDimensional:
      return "kLowerDimensional";
    case OriginStatus::kEmpty:
      return "kEmpty";
    case OriginStatus::kUndecided:
      return "kUndecided";
  }
  return "?";
}

/// origin_query against Qhull's margin on the same points.
template <int Dim>
void expect_agrees(const Eigen::MatrixXd& p, const std::string& what) {
  const QhullHull q = qhull_hull(p);
  const auto r = origin_query<double, Dim>(p);
  const double scale = p.cwiseAbs().maxCoeff();
  if (!q.ok()) {
    EXPECT_EQ(name(r.status), std::string("kLowerDimensional")) << what << ": " << q.message;
    return;
  }
  const double m = q.origin_margin();
  const double tol = r.tolerance;
  EXPECT_EQ(r.affine_rank, static_cast<int>(p.rows())) << what;
  EXPECT_LE(r.margin_lower, m + tol + 1e-12 * scale) << what;
  EXPECT_GE(r.margin_upper, m - tol - 1e-12 * scale) << what;
  if (m > 2 * tol) {
    EXPECT_EQ(name(r.status), std::string("kInside")) << what << " (Qhull margin " << m << ")";
  }
  if (m < -2 * tol) {
    EXPECT_EQ(name(r.status), std::string("kOutside")) << what << " (Qhull margin " << m << ")";
  }
  if (r.exact) {
    EXPECT_NEAR(r.margin(), m, 1e-9 * scale) << what << " (status " << name(r.status) << ")";
    EXPECT_NEAR(r.normal.norm(), 1.0, 1e-9) << what;
  } else {
    EXPECT_EQ(name(r.status), std::string("kOutside")) << what << ": inexact but not outside";
  }
  // early exit at threshold 0: the verdict must agree with Qhull's whenever Qhull is decisive
  OriginQueryOptions<double> early;
  early.early_exit = true;
  const auto e = origin_query<double, Dim>(p, early);
  if (m > 2 * tol) {
    EXPECT_GT(e.margin_lower, 0.0) << what << ": early exit missed force closure";
  }
  if (m < -2 * tol) {
    EXPECT_LE(e.margin_upper, 0.0 + tol) << what << ": early exit claims force closure";
  }
}

TEST(OriginQueryVsQhull, RandomGrasps) {
  std::mt19937 rng{kSeed};
  for (int i = 0; i < 30; ++i) {
    const TestGrasp g = random_grasp(rng);
    expect_agrees<6>(g.wrenches, g.description + " #" + std::to_string(i));
  }
}

TEST(OriginQueryVsQhull, NamedGraspSets) {
  expect_agrees<6>(dexnet_two_soft_fingers(), "Dex-Net two soft fingers");
  expect_agrees<6>(two_hard_finger_rank5(), "two hard fingers (rank 5)");
  for (int k = 3; k <= 6; ++k) expect_agrees<6>(equator_grasp(k), "equator k=" + std::to_string(k));
}

TEST(OriginQueryVsQhull, SphereSets6D) {
  std::mt19937 rng{kSeed + 1};
  for (int n : {7, 16, 32, 64}) {
    expect_agrees<6>(sphere_points(6, n, rng), "6-D sphere n=" + std::to_string(n));
  }
}

TEST(OriginQueryVsQhull, ShiftedBalls) {
  std::mt19937 rng{kSeed + 2};
  for (int d : {3, 4}) {
    const Eigen::MatrixXd b = ball_points(d, 200, rng);
    for (double shift : {0.0, 0.5, 0.9, 1.5, 3.0}) {
      Eigen::MatrixXd p = b;
      p.row(0).array() += shift;
      expect_agrees<Eigen::Dynamic>(p, std::to_string(d) + "-D ball shifted by " + sci(shift));
    }
  }
}

}  // namespace
}  // namespace test
}  // namespace graspkit
