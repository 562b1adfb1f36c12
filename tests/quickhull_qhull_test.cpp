// Differential tests of graspkit::quickhull against Qhull (libqhull_r), double precision, 2-D
// and 3-D: random sets and exactly coplanar sets (merged facets). Every graspkit hull also
// passes the independent checker. Higher dimensions: quickhull_qhull_{4d5d,6d}_test.cpp.

#include <gtest/gtest.h>

#include <random>

#include "graspkit/geometry/quickhull.hpp"
#include "support/point_sets.hpp"
#include "support/quickhull_diff.hpp"

namespace graspkit {
namespace test {
namespace {

constexpr unsigned kSeed = 4711;

TEST(QuickhullVsQhull, Random2D) { differential_random_sets<2>(2, {3, 10, 100, 1000}, kSeed); }
TEST(QuickhullVsQhull, Random3D) { differential_random_sets<3>(3, {4, 10, 100, 1000}, kSeed); }
TEST(QuickhullVsQhull, Coplanar2D) { differential_coplanar_sets<2>(2, kSeed); }
TEST(QuickhullVsQhull, Coplanar3D) { differential_coplanar_sets<3>(3, kSeed); }

TEST(QuickhullVsQhull, ThreeDLarge) {
  std::mt19937 rng{kSeed};
  const int scale = kSanitizedBuild ? 5 : 1;  // same families, smaller sets under sanitizers
  expect_matches_qhull<double, 3>(ball_points(3, 5000 / scale, rng), "3-D ball");
  expect_matches_qhull<double, 3>(sphere_points(3, 3000 / scale, rng), "3-D sphere");
  expect_matches_qhull<double, 3>(cube_points(3, 5000 / scale, rng), "3-D cube");
}

TEST(QuickhullVsQhull, GridIn3DKeepsOnlyCorners) {
  const Eigen::MatrixXd g = grid_points(3, 6);
  const auto hull = quickhull<double, 3>(g);
  ASSERT_EQ(hull.status(), HullStatus::kOk);
  EXPECT_EQ(hull.num_facets(), 6);
  EXPECT_EQ(hull.vertices().size(), 8u);
  EXPECT_NEAR(hull.volume(), 8.0, 1e-12);
  expect_matches_qhull<double, 3>(g, "grid 6^3");
}

TEST(QuickhullVsQhull, ScaledAndTranslatedSets) {
  // Qhull and graspkit on the same ball at extreme scales and far from the origin.
  std::mt19937 rng{kSeed};
  const Eigen::MatrixXd b = ball_points(3, 300, rng);
  for (double s : {1e-6, 1e6}) {
    expect_matches_qhull<double, 3>(s * b, "ball scaled by " + sci(s));
  }
  const Eigen::MatrixXd far = (b.array() + 1e3).matrix();
  HullCompareOptions o;
  o.normal_tolerance = 1e-5;  // planes of a unit ball at distance 1e3: conditioning
  expect_matches_qhull<double, 3>(far, "ball translated by 1e3", o);
}

}  // namespace
}  // namespace test
}  // namespace graspkit
