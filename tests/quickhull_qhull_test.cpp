// Differential tests of graspkit::quickhull against Qhull (libqhull_r), double precision, 2-D
// and 3-D: random sets and exactly coplanar sets (merged facets). Every graspkit hull also
// passes the independent checker. Higher dimensions: quickhull_qhull_{4d5d,6d}_test.cpp.

#include <gtest/gtest.h>

#include <random>
#include <string>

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

// Found by a sweep in session 15, float hulls of 400 random points on the unit circle:
// - a short edge next to a long one stayed unmerged although the long edge's line holds the
//   short edge's far vertex within tol (the checker: adjacent facets coplanar within tol/2), on
//   47 of 300 seeds (e.g. 3, 13, 16, 37). The short edge's line is the ill-determined one, so
//   the 2-D merge now decides on the three points whenever one lies within tol of the other
//   edge's line;
// - on 4 of 300 (19, 205, 226, 260) a point was 1.25-1.4 tol outside an unmerged edge whose
//   engine plane had been inherited from its long neighbour (docs/quickhull.md step 3): the
//   output took the line through the edge's two vertices instead. A single simplex now
//   reports its engine plane, which holds every point within tol (bug B12).
TEST(QuickhullVsQhull, Float2DShortEdges) {
  for (const unsigned seed : {3u, 13u, 16u, 37u, 19u, 205u, 226u, 260u}) {
    std::mt19937 rng(seed);
    const Eigen::MatrixXd p = sphere_points(2, 400, rng);
    expect_matches_qhull<float, 2>(p, "circle 400 (float) seed " + std::to_string(seed),
                                   float_compare_options());
  }
}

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
