// Quickhull on degenerate grasp wrench sets and random sets: independent validity checker and
// differential agreement with Qhull (facet count, vertices, ε, volume).

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "graspkit/geometry/quickhull.hpp"
#include "quickhull_test_util.hpp"
#include "support/hull_checker.hpp"
#include "support/point_sets.hpp"
#include "support/qhull_oracle.hpp"
#include "support/quickhull_diff.hpp"

namespace graspkit {
namespace {

constexpr unsigned kSeed = 424242;

void expect_like_qhull(const Eigen::MatrixXd& w, const std::string& what) {
  QuickhullWorkspace<double, Eigen::Dynamic> ws;
  const auto& h = ws.compute(w);
  const auto q = test::qhull_hull(w);
  ASSERT_EQ(h.status(), HullStatus::kOk) << what;
  ASSERT_EQ(q.status, test::QhullStatus::kOk) << what;
  EXPECT_EQ(ws.num_skipped_points(), 0) << what;
  EXPECT_EQ(h.num_facets(), q.normals.cols()) << what;
  EXPECT_EQ(h.vertices(), q.vertices) << what;
  EXPECT_NEAR(h.min_offset(), q.offsets.minCoeff(), 1e-9 * std::max(1.0, std::abs(h.min_offset())))
      << what;
  EXPECT_NEAR(h.volume(), q.volume, 1e-3 * q.volume) << what;
  test::HullCheckOptions opt;
  opt.tolerance = 1e-11;
  EXPECT_TRUE(test::check_hull_object(w, h, opt)) << what;
}

TEST(QuickhullGrasp, NamedWrenchSets) {
  expect_like_qhull(test::dexnet_two_soft_fingers(), "dexnet");
  expect_like_qhull(test::dexnet_two_soft_fingers(), "dexnet (support)");
  expect_like_qhull(test::equator_grasp(3), "equator 3");
  expect_like_qhull(test::equator_grasp(4), "equator 4");
  std::mt19937 rng{kSeed};
  for (int k = 3; k <= 4; ++k)
    for (int t = 0; t < 3; ++t)
      expect_like_qhull(test::sphere_grasp(k, rng, 0.5, 8, t == 2 ? 0.1 : 0.0),
                        "sphere k=" + std::to_string(k));
}

TEST(QuickhullGrasp, RandomGraspSets) {
  std::mt19937 rng{kSeed};
  for (int t = 0; t < 12; ++t) {
    const auto g = test::random_grasp(rng);
    if (!test::run_case(t)) continue;  // every 4th grasp under sanitizers
    const auto h = quickhull<double, 6>(g.wrenches);
    if (h.status() != HullStatus::kOk) {
      EXPECT_EQ(h.status(), HullStatus::kLowerDimensional) << g.description;
      continue;
    }
    expect_like_qhull(g.wrenches, g.description);
  }
}

TEST(QuickhullGrasp, TwoHardFingersRankFiveNeverASliver) {
  for (const double mu : {0.2, 0.5, 1.0}) {
    const auto h = quickhull<double, 6>(test::two_hard_finger_rank5(mu, 8));
    EXPECT_EQ(h.status(), HullStatus::kLowerDimensional);
    EXPECT_EQ(h.affine_rank(), 5);
    EXPECT_EQ(h.num_facets(), 0);
  }
}

TEST(QuickhullGrasp, RandomSetsAllDimsLikeQhull) {
  std::mt19937 rng{kSeed};
  for (int d = 2; d <= 6; ++d) {
    expect_like_qhull(test::ball_points(d, 100, rng), "ball d=" + std::to_string(d));
    expect_like_qhull(test::sphere_points(d, 60, rng), "sphere d=" + std::to_string(d));
    expect_like_qhull(test::cube_points(d, 80, rng), "cube d=" + std::to_string(d));
  }
  // grids: massively coplanar and cospherical
  expect_like_qhull(test::grid_points(3, 5), "grid 3x5");
  expect_like_qhull(test::grid_points(4, 3), "grid 4x3");
}

TEST(QuickhullGrasp, Large3DSetsAreValid) {
  std::mt19937 rng{kSeed};
  const int n = test::kSanitizedBuild ? 600 : 3000;
  const Eigen::MatrixXd s = test::sphere_points(3, n, rng);
  const auto h = quickhull<double, 3>(s);
  ASSERT_EQ(h.status(), HullStatus::kOk);
  EXPECT_EQ(static_cast<int>(h.vertices().size()), n);
  EXPECT_EQ(h.num_facets(), 2 * n - 4);
  const auto q = test::qhull_hull(s);
  EXPECT_NEAR(h.volume(), q.volume, 1e-12);
  test::HullCheckOptions opt;
  opt.tolerance = 1e-11;
  opt.check_duplicate_planes = false;
  EXPECT_TRUE(test::check_hull_object(s, h, opt));
}

}  // namespace
}  // namespace graspkit
