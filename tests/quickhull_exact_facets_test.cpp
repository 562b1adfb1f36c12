// QuickhullOptions::exact_facets: the exact facet structure of the input's hull, judged by the
// exact checker (support/exact_hull_checker.hpp), on the sets whose tolerance-merged structure
// fails the tolerance checker (bugs B5 and B7, noisy surfaces) and on closed-form cases.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "graspkit/geometry/quickhull.hpp"
#include "support/exact_hull_checker.hpp"
#include "support/hull_checker.hpp"
#include "support/point_sets.hpp"
#include "support/quickhull_diff.hpp"

namespace graspkit {
namespace test {
namespace {

template <typename Scalar>
QuickhullOptions<Scalar> exact_facets() {
  QuickhullOptions<Scalar> o;
  o.exact_facets = true;
  return o;
}

/// The i-th grasp of the random_grasp() stream `seed`, rounded to float.
Eigen::Matrix<float, 6, Eigen::Dynamic> float_grasp(unsigned seed, int i) {
  std::mt19937 rng{seed};
  TestGrasp g;
  for (int k = 0; k <= i; ++k) g = random_grasp(rng);
  return g.wrenches.cast<float>();
}

std::set<std::vector<int>> facet_sets(const std::vector<std::vector<int>>& fv) {
  return {fv.begin(), fv.end()};
}

/// Facet vertex sets with each index replaced by the first index of the same coordinates
/// (hulls may pick different copies of a duplicated vertex).
std::set<std::vector<int>> facet_coordinate_sets(const Eigen::MatrixXd& p,
                                                 const std::vector<std::vector<int>>& fv) {
  std::set<std::vector<int>> out;
  for (const auto& f : fv) {
    std::vector<int> c;
    for (const int v : f) {
      int first = v;
      for (int j = 0; j < v; ++j)
        if (p.col(j) == p.col(v)) {
          first = j;
          break;
        }
      c.push_back(first);
    }
    std::sort(c.begin(), c.end());
    out.insert(c);
  }
  return out;
}

TEST(QuickhullExactFacets, FloatRoundedGraspSetsInDouble) {
  // Bug B7: double hulls of float-rounded grasp sets. The tolerance-merged hull of #12 and #13
  // fails the tolerance checker (a ridge in two or three neighbours: a thin 4-simplex of cone
  // edges lies within tol of five nearly coplanar facets, of which exactly two contain it).
  const int count = kSanitizedBuild ? 4 : 16;
  for (int i = 0; i < count; ++i) {
    const int gi = kSanitizedBuild ? 10 + i : i;
    const Eigen::MatrixXd p = float_grasp(kRandomGraspSeed, gi).cast<double>();
    const auto tolerance_hull = quickhull<double, 6>(p);
    const auto hull = quickhull<double, 6>(p, exact_facets<double>());
    const std::string what = "8128 #" + std::to_string(gi);
    ASSERT_EQ(hull.status(), tolerance_hull.status()) << what;
    if (hull.status() != HullStatus::kOk) continue;
    EXPECT_TRUE(check_exact_hull_object(p, hull)) << what;
    // same polytope up to the tolerance: volume (the tolerance build leaves out points within
    // tol of its facets; these hulls are thin), margin of the origin, vertex set
    EXPECT_NEAR(hull.volume(), tolerance_hull.volume(), 1e-6 * tolerance_hull.volume()) << what;
    EXPECT_NEAR(hull.min_offset(), tolerance_hull.min_offset(), 2 * tolerance_hull.tolerance())
        << what;
    EXPECT_EQ(hull.vertices(), tolerance_hull.vertices()) << what;
    EXPECT_EQ(hull.tolerance(), tolerance_hull.tolerance()) << what;
    // facets coplanar only within tol stay apart: at least as many facets
    EXPECT_GE(hull.num_facets(), tolerance_hull.num_facets()) << what;
  }
}

TEST(QuickhullExactFacets, TheToleranceHullOfB7Number12IsNotExact) {
  // The exact checker can fail: the tolerance-merged hull of 8128 #12 lists vertices that lie
  // within tol of a facet's hyperplane but not on it.
  const Eigen::MatrixXd p = float_grasp(kRandomGraspSeed, 12).cast<double>();
  const auto tolerance_hull = quickhull<double, 6>(p);
  ASSERT_EQ(tolerance_hull.status(), HullStatus::kOk);
  EXPECT_FALSE(check_exact_hull_object(p, tolerance_hull));
  EXPECT_FALSE(check_hull_object(p, tolerance_hull, checker_options_for(p, tolerance_hull)));
  // Qhull's merged hull of the set has the same facets and fails the tolerance checker's ridge
  // rule the same way: the rule, not the merge, gives way on such inputs.
  const QhullHull q = qhull_hull(p);
  ASSERT_TRUE(q.ok()) << q.message;
  HullCheckOptions c = checker_options_for(p, tolerance_hull);
  const auto qhull_check =
      check_hull(p, q.normals, q.offsets, q.facet_vertices, q.facet_neighbors, q.vertices, c);
  EXPECT_FALSE(qhull_check);
  EXPECT_THAT(std::string(qhull_check.message()), ::testing::HasSubstr("neighbours"));
  c.check_ridges = false;
  EXPECT_TRUE(
      check_hull(p, q.normals, q.offsets, q.facet_vertices, q.facet_neighbors, q.vertices, c));
  EXPECT_TRUE(check_hull_object(p, tolerance_hull, c));
  const auto hull = quickhull<double, 6>(p, exact_facets<double>());
  EXPECT_TRUE(check_exact_hull_object(p, hull));
}

TEST(QuickhullExactFacets, FloatGraspStructureFailures) {
  // Bug B5: quickhull<float, 6> of the float grasps #11 and #19 of the stream of
  // QuickhullVsQhullGrasp.RandomGraspsFloatThinStructure (seed 8129).
  for (const int gi : {11, 19}) {
    const Eigen::Matrix<float, 6, Eigen::Dynamic> w = float_grasp(kRandomGraspSeed + 1, gi);
    const Eigen::MatrixXd p = w.cast<double>();
    const auto hull = quickhull<float, 6>(w, exact_facets<float>());
    ASSERT_EQ(hull.status(), HullStatus::kOk) << gi;
    EXPECT_TRUE(check_exact_hull_object(p, hull)) << "float #" << gi;
    const auto tolerance_hull = quickhull<float, 6>(w);
    EXPECT_NEAR(hull.volume(), tolerance_hull.volume(), 1e-5f * tolerance_hull.volume());
  }
}

TEST(QuickhullExactFacets, NoisyCubeSurfaces) {
  // noise 1e-13 (about 3 tol): the tolerance-merged structure fails the ridge rule in places
  struct Case {
    int dim, n;
    unsigned seed;
  };
  for (const Case c : {Case{3, 2000, 1}, Case{4, 200, 1}, Case{5, 100, 1}}) {
    std::mt19937 rng(c.seed);
    const int n = kSanitizedBuild ? std::min(c.n, 200) : c.n;
    const Eigen::MatrixXd p = near_coplanar_points(c.dim, n, rng, 1e-13);
    const auto hull = quickhull<double, Eigen::Dynamic>(p, exact_facets<double>());
    const auto tolerance_hull = quickhull<double, Eigen::Dynamic>(p);
    ASSERT_EQ(hull.status(), HullStatus::kOk);
    EXPECT_TRUE(check_exact_hull_object(p, hull)) << c.dim << "-D, " << n << " points";
    EXPECT_NEAR(hull.volume(), tolerance_hull.volume(), 1e-12 * tolerance_hull.volume());
  }
}

TEST(QuickhullExactFacets, GridCubesInTwoToSixDimensions) {
  // {-1, 0, 1}^d: 2d facets with 3^(d-1) points each, of which the 2^(d-1) corners are
  // vertices; volume 2^d
  for (int d = 2; d <= 6; ++d) {
    const Eigen::MatrixXd p = grid_points(d, 3);
    const auto hull = quickhull<double, Eigen::Dynamic>(p, exact_facets<double>());
    ASSERT_EQ(hull.status(), HullStatus::kOk) << d;
    EXPECT_EQ(hull.num_facets(), 2 * d);
    EXPECT_EQ(static_cast<int>(hull.vertices().size()), 1 << d);
    for (const auto& fv : hull.facet_vertices())
      EXPECT_EQ(static_cast<int>(fv.size()), 1 << (d - 1));
    EXPECT_NEAR(hull.volume(), std::ldexp(1.0, d), 1e-12);
    EXPECT_TRUE(check_exact_hull_object(p, hull)) << d << "-D";
  }
}

TEST(QuickhullExactFacets, PointsJustOffAFaceStayVertices) {
  // A point just beyond a face (far within tol) is a vertex of the exact hull; the tolerance
  // merge drops it.
  Eigen::MatrixXd sq(2, 5);
  sq << 0, 2, 2, 0, 1,  //
      0, 0, 2, 2, -1e-20;
  const auto h2 = quickhull<double, 2>(sq, exact_facets<double>());
  ASSERT_EQ(h2.status(), HullStatus::kOk);
  EXPECT_EQ(h2.num_facets(), 5);
  const std::vector<int> all5{0, 1, 2, 3, 4};
  EXPECT_EQ(h2.vertices(), all5);
  EXPECT_TRUE(check_exact_hull_object(sq, h2));
  EXPECT_EQ((quickhull<double, 2>(sq).num_facets()), 4);
  // cube {-1, 1}^3 and the centre of its bottom face pushed out by 1.1e-15 (tol 2.4e-14):
  // four triangles instead of the square
  Eigen::MatrixXd cube = grid_points(3, 2);
  cube.conservativeResize(3, 9);
  cube(0, 8) = 0;
  cube(1, 8) = 0;
  cube(2, 8) = -1 - 1e-15;
  const auto h3 = quickhull<double, 3>(cube, exact_facets<double>());
  ASSERT_EQ(h3.status(), HullStatus::kOk);
  EXPECT_EQ(h3.num_facets(), 9);
  EXPECT_EQ(h3.vertices().size(), 9u);
  EXPECT_TRUE(check_exact_hull_object(cube, h3));
  EXPECT_EQ((quickhull<double, 3>(cube).num_facets()), 6);
}

TEST(QuickhullExactFacets, CollinearAndDuplicatePointsAreNotVertices) {
  std::mt19937 rng(5);
  for (int d : {2, 3, 4}) {
    for (int rep = 0; rep < 10; ++rep) {
      // lattice points: many exactly collinear and coplanar, some duplicates
      Eigen::MatrixXd p(d, 60);
      std::uniform_int_distribution<int> u(-3, 3);
      for (int j = 0; j < 60; ++j)
        for (int i = 0; i < d; ++i) p(i, j) = u(rng) * 0.25;
      const auto hull = quickhull<double, Eigen::Dynamic>(p, exact_facets<double>());
      if (hull.status() != HullStatus::kOk) continue;
      EXPECT_TRUE(check_exact_hull_object(p, hull)) << d << "-D lattice " << rep;
      // a lattice hull has no near-coplanarity: the tolerance merge finds the same facets
      const auto tolerance_hull = quickhull<double, Eigen::Dynamic>(p);
      EXPECT_EQ(facet_coordinate_sets(p, hull.facet_vertices()),
                facet_coordinate_sets(p, tolerance_hull.facet_vertices()));
    }
  }
}

TEST(QuickhullExactFacets, GenericInputGivesTheToleranceHull) {
  // points in general position: no facet is coplanar with another, exactly or within tol
  std::mt19937 rng(17);
  for (int d : {3, 4, 6}) {
    const Eigen::MatrixXd p = ball_points(d, 80, rng);
    const auto hull = quickhull<double, Eigen::Dynamic>(p, exact_facets<double>());
    const auto tolerance_hull = quickhull<double, Eigen::Dynamic>(p);
    ASSERT_EQ(hull.status(), HullStatus::kOk);
    EXPECT_EQ(facet_sets(hull.facet_vertices()), facet_sets(tolerance_hull.facet_vertices()));
    EXPECT_EQ(hull.vertices(), tolerance_hull.vertices());
    EXPECT_NEAR(hull.volume(), tolerance_hull.volume(), 1e-12 * tolerance_hull.volume());
    EXPECT_TRUE(check_exact_hull_object(p, hull)) << d;
  }
}

TEST(QuickhullExactFacets, RankIsStillDecidedAtTheTolerance) {
  const auto w = two_hard_finger_rank5();
  const auto hull = quickhull<double, 6>(w, exact_facets<double>());
  EXPECT_EQ(hull.status(), HullStatus::kLowerDimensional);
  EXPECT_EQ(hull.affine_rank(), 5);
}

TEST(QuickhullExactFacets, ScaledByPowersOfTwo) {
  const Eigen::MatrixXd p = float_grasp(kRandomGraspSeed, 13).cast<double>();
  const auto base = quickhull<double, 6>(p, exact_facets<double>());
  for (const int k : {-300, 200}) {
    const Eigen::MatrixXd q = p * std::ldexp(1.0, k);
    const auto hull = quickhull<double, 6>(q, exact_facets<double>());
    ASSERT_EQ(hull.status(), HullStatus::kOk);
    EXPECT_EQ(hull.facet_vertices(), base.facet_vertices()) << k;
    EXPECT_EQ(hull.facet_neighbors(), base.facet_neighbors()) << k;
  }
}

TEST(QuickhullExactFacets, ExactCheckerRejectsBrokenHulls) {
  const Eigen::MatrixXd p = grid_points(3, 3);
  const auto hull = quickhull<double, 3>(p, exact_facets<double>());
  ASSERT_TRUE(check_exact_hull_object(p, hull));
  const Eigen::MatrixXd n = hull.normals();
  const Eigen::VectorXd b = hull.offsets();
  auto fv = hull.facet_vertices();
  const auto& nb = hull.facet_neighbors();
  const auto& v = hull.vertices();
  const double tol = 1e-12;
  // a face centre listed as a vertex of its facet
  auto fv1 = fv;
  int centre = -1;
  for (int j = 0; j < p.cols(); ++j)
    if (n.col(0).dot(p.col(j)) == b(0) && !std::binary_search(fv[0].begin(), fv[0].end(), j))
      centre = j;
  ASSERT_GE(centre, 0);
  fv1[0].push_back(centre);
  std::sort(fv1[0].begin(), fv1[0].end());
  EXPECT_FALSE(check_exact_hull(p, n, b, fv1, nb, v, tol));
  // a corner dropped from a facet
  auto fv2 = fv;
  fv2[0].erase(fv2[0].begin());
  EXPECT_FALSE(check_exact_hull(p, n, b, fv2, nb, v, tol));
  // a flipped normal
  Eigen::MatrixXd n3 = n;
  n3.col(1) = -n3.col(1);
  Eigen::VectorXd b3 = b;
  b3(1) = -b3(1);
  EXPECT_FALSE(check_exact_hull(p, n3, b3, fv, nb, v, tol));
  // a missing neighbour
  auto nb4 = nb;
  nb4[0].pop_back();
  EXPECT_FALSE(check_exact_hull(p, n, b, fv, nb4, v, tol));
  // a vertex missing from vertices()
  auto v5 = v;
  v5.pop_back();
  EXPECT_FALSE(check_exact_hull(p, n, b, fv, nb, v5, tol));
}

}  // namespace
}  // namespace test
}  // namespace graspkit
