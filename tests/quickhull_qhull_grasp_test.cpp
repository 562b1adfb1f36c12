// Differential tests of graspkit::quickhull against Qhull on 6-D grasp wrench sets (hard and
// soft fingers, spheres and boxes, the Dex-Net two-soft-finger box case, the rank-5
// two-hard-finger set), in double and float: same facet hyperplanes, vertex set, min offset ε
// and force-closure verdict; the checker on every graspkit hull.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <iterator>
#include <random>
#include <string>
#include <utility>

#include "graspkit/geometry/quickhull.hpp"
#include "support/point_sets.hpp"
#include "support/quickhull_diff.hpp"

namespace graspkit {
namespace test {
namespace {

constexpr unsigned kSeed = kRandomGraspSeed;

// Was bugs B2, B3, B6 (coplanar pieces left unmerged, folded patches counted twice in the volume).
// Grasps #0..#19 here, #20..#39 in quickhull_qhull_grasp2_test.cpp (same seeded stream).
TEST(QuickhullVsQhullGrasp, RandomGraspsDouble) { random_grasps_vs_qhull(kSeed, 0, 20); }

/// quickhull<float, 6> of the float-rounded wrenches contains every input point (within 2 tol,
/// in double), skips none, and its ε (min offset) and force-closure verdict match Qhull's on the
/// same float values (double). Was bug B5 (points outside by up to 0.1 on 5 of 25 sets before
/// the convexity-checked insertions and inherited coplanar planes, docs/quickhull.md step 3, and
/// on 1 before the repair pass, step 4).
void expect_float_hull_contains(const Eigen::MatrixXd& w, const std::string& what) {
  const Eigen::Matrix<float, 6, Eigen::Dynamic> wf = w.cast<float>();
  const Eigen::MatrixXd wd = wf.cast<double>();
  QuickhullWorkspace<float, 6> ws;
  const auto& hull = ws.compute(wf);
  const QhullHull q = qhull_hull(wd);
  if (!q.ok()) {
    EXPECT_EQ(hull.status(), HullStatus::kLowerDimensional) << what << ": " << q.message;
    return;
  }
  if (hull.status() == HullStatus::kLowerDimensional) {
    // affine rank < 6 within the float tolerance (#9): then no force closure within it either
    EXPECT_LE(q.origin_margin(), hull.tolerance()) << what;
    return;
  }
  ASSERT_EQ(hull.status(), HullStatus::kOk) << what;
  EXPECT_EQ(ws.num_skipped_points(), 0) << what;
  const double tol = hull.tolerance();
  const double worst =
      detail::hull_max_excess(hull.normals().cast<double>(), hull.offsets().cast<double>(), wd);
  EXPECT_LE(worst, 2 * tol) << what << ": a point lies outside the hull";
  EXPECT_NEAR(hull.min_offset(), q.origin_margin(), 1e-6) << what;
  EXPECT_EQ(hull.min_offset() > tol, q.origin_margin() > tol) << what;
}

TEST(QuickhullVsQhullGrasp, RandomGraspsFloatContainEveryPoint) {
  std::mt19937 rng{kSeed + 1};
  for (int i = 0; i < 25; ++i) {
    const TestGrasp g = random_grasp(rng);
    if (!run_case(i)) continue;
    expect_float_hull_contains(g.wrenches, g.description + " #" + std::to_string(i) + " (float)");
  }
}

// Was the last B5 containment failure (docs/known_hull_bugs.md): grasp #11 of this stream
// ("sphere k=8 m=15 mu=0.661484 hard") left point 39 outside by 1.8e-3 (~100 tol) after an
// unchecked insertion of point 21; fixed by the repair pass (docs/quickhull.md step 4). Run on
// its own so that the sanitizer builds, which sample every 4th case above, cover it too.
TEST(QuickhullVsQhullGrasp, RandomGraspFloatContainment11) {
  std::mt19937 rng{kSeed + 1};
  for (int i = 0; i < 11; ++i) (void)random_grasp(rng);
  const TestGrasp g = random_grasp(rng);
  expect_float_hull_contains(g.wrenches, g.description + " #11 (float)");
}

// Was bug B5 (containment; found in session 5, fixed in session 6): grasp #36 of the stream
// kSeed + 2 ("box k=7 m=16 mu=0.684629 soft") left points 0.185 (~1e4 tol) outside its float
// hull, 22 of them reported by num_skipped_points(). Fixed by rebuilding the simplicial hull at
// the double-precision tolerance when the float-tolerance build skips points
// (docs/quickhull.md step 4, docs/known_hull_bugs.md).
TEST(QuickhullVsQhullGrasp, RandomGraspFloatContainmentSeed8130Grasp36) {
  std::mt19937 rng{kSeed + 2};
  for (int i = 0; i < 36; ++i) (void)random_grasp(rng);
  const TestGrasp g = random_grasp(rng);
  expect_float_hull_contains(g.wrenches, g.description + " seed 8130 #36 (float)");
}

// The same failure in double with a coarse user tolerance (relative 7.6e-6 ... 1e-4, float
// level): before the fallback 21, 33 and 1 points stayed up to 1.2e4 tol outside.
TEST(QuickhullVsQhullGrasp, CoarseUserToleranceContainsEveryPointSeed8130Grasp36) {
  std::mt19937 rng{kSeed + 2};
  for (int i = 0; i < 36; ++i) (void)random_grasp(rng);
  const TestGrasp g = random_grasp(rng);
  const Eigen::MatrixXd w = g.wrenches;
  const QhullHull q = qhull_hull(w);
  ASSERT_TRUE(q.ok()) << q.message;
  for (const double rel : {7.62939453125e-06, 1e-5, 1e-4}) {
    QuickhullOptions<double> o;
    o.relative_tolerance = rel;
    QuickhullWorkspace<double, 6> ws;
    const auto& hull = ws.compute(w, o);
    ASSERT_EQ(hull.status(), HullStatus::kOk) << "rel " << rel;
    EXPECT_EQ(ws.num_skipped_points(), 0) << "rel " << rel;
    EXPECT_LE(detail::hull_max_excess(hull.normals(), hull.offsets(), w), hull.tolerance())
        << "rel " << rel;
    EXPECT_NEAR(hull.min_offset(), q.origin_margin(), hull.tolerance()) << "rel " << rel;
  }
}

// Float hulls vs Qhull facet by facet (bug B5, structure part). Before the merge by seed planes
// (docs/quickhull.md, "Merging by seed planes") 8 of the 25 sets failed the checker: merged-facet
// vertices up to 7 tol off their plane (#1, #14, #20), adjacent facets coplanar within tol/2 (#8,
// #23), a ridge in two neighbours (#19). #14 was fixed in session 11: facet 186 (a cone's
// 13-gon joined with a triangle) and two neighbours 2-3e-4 rad away shared six vertices
// spanning a 5-flat, so vertices 38, 40, 41 lay on 4 shared ridges; one plane holds all three
// within 1.1 tol and they are now one facet (merge_overlapping, docs/quickhull.md step 7).
// Two break the ridge rule (#11, #19: a ridge in two neighbours, a vertex on fewer than Dim-1
// shared ridges; there the overlapping groups lie 180-300 tol apart) and are checked without
// it, below. #9 has affine rank 5 within the float tolerance; RandomGraspsFloatContainEveryPoint
// checks it.
constexpr int kFloatThinStructure[] = {11, 19};

bool is_float_thin_structure(int i) {
  return std::find(std::begin(kFloatThinStructure), std::end(kFloatThinStructure), i) !=
         std::end(kFloatThinStructure);
}

TEST(QuickhullVsQhullGrasp, RandomGraspsFloat) {
  std::mt19937 rng{kSeed + 1};
  for (int i = 0; i < 25; ++i) {
    const TestGrasp g = random_grasp(rng);
    if (i == 9 || is_float_thin_structure(i) || !run_case(i)) continue;
    expect_grasp_matches_qhull<float>(
        g.wrenches, g.description + " #" + std::to_string(i) + " (float)", float_compare_options());
  }
}

// Was a B5 structure failure until session 11 (see kFloatThinStructure): float #14 of the
// stream. Run on its own so that the sanitizer builds, which sample every 4th case of
// RandomGraspsFloat, cover the overlapping-group merge too.
TEST(QuickhullVsQhullGrasp, RandomGraspFloatStructure14) {
  std::mt19937 rng{kSeed + 1};
  for (int i = 0; i < 14; ++i) (void)random_grasp(rng);
  const TestGrasp g = random_grasp(rng);
  expect_grasp_matches_qhull<float>(g.wrenches, g.description + " #14 (float)",
                                    float_compare_options());
}

// #11 and #19: thin features (6-vertex sets whose 4th singular value is ~50 tol, shared by
// facets 0.01 rad apart) where no grouping within tol meets the checker's ridge rule
// (docs/quickhull.md, "Structure guarantees"; docs/known_hull_bugs.md, B5). The tolerance hull
// must still match Qhull (planes, vertex set, ε, verdict) and pass every other check; the
// exact structure of the same input (exact_facets) is judged by the exact checker in
// QuickhullExactFacets.FloatGraspStructureFailures.
TEST(QuickhullVsQhullGrasp, RandomGraspsFloatThinStructure) {
  std::mt19937 rng{kSeed + 1};
  for (int i = 0; i < 25; ++i) {
    const TestGrasp g = random_grasp(rng);
    if (!is_float_thin_structure(i)) continue;
    expect_grasp_matches_qhull<float>(g.wrenches,
                                      g.description + " #" + std::to_string(i) + " (float)",
                                      float_compare_options(), /*check_ridges=*/false);
  }
}

// Found by a sweep over new seeds (session 15): quickhull<float, 6> of grasp 15 of the stream
// 9000 ("box k=7 m=7 mu=0.999426 hard") and grasp 2 of 9003 reported three and five adjacent
// facets with the same plane bit for bit (groups grown from seeds that inherited one plane,
// with a vertex 0.95-1 tol below it between them), which the checker rejects as facets on one
// hyperplane. The equal-plane join of step 6 ran only on noisy input; it now always runs.
// Checked without the ridge rule (thin features, "Structure guarantees").
TEST(QuickhullVsQhullGrasp, FloatFacetsOnOneHyperplaneAreOneFacet) {
  for (const auto& [seed, index] : {std::pair{9000u, 15}, std::pair{9003u, 2}}) {
    std::mt19937 rng{seed};
    TestGrasp g;
    for (int i = 0; i <= index; ++i) g = random_grasp(rng);
    expect_grasp_matches_qhull<float>(
        g.wrenches, g.description + " #" + std::to_string(index) + " of " + std::to_string(seed),
        float_compare_options(), /*check_ridges=*/false);
  }
}

TEST(QuickhullVsQhullGrasp, DexNetTwoSoftFingers) {
  const Eigen::MatrixXd w = dexnet_two_soft_fingers();
  expect_matches_qhull<double, 6>(w, "Dex-Net 2 soft fingers");
  expect_matches_qhull<float, 6>(w, "Dex-Net 2 soft fingers (float)", float_compare_options());
  const auto hull = quickhull<double, 6>(w);
  const QhullHull q = qhull_hull(w);
  EXPECT_GT(hull.min_offset(), 0.01);  // force closure
  EXPECT_NEAR(hull.min_offset(), q.origin_margin(), 1e-12);
}

TEST(QuickhullVsQhullGrasp, EquatorAndManyContacts) {
  for (int k = 3; k <= 8; ++k) {
    expect_matches_qhull<double, 6>(equator_grasp(k), "equator k=" + std::to_string(k));
  }
  std::mt19937 rng{kSeed + 2};
  TestWrenchParams w;
  w.torque_length = 0.05;
  for (int k : {3, 4, 5, 8}) {
    const auto cs = sphere_contacts(k, rng, 0.05);
    expect_matches_qhull<double, 6>(grasp_wrench_set(cs, w), "sphere k=" + std::to_string(k));
  }
}

TEST(QuickhullVsQhullGrasp, TwoHardFingersAreRankFive) {
  expect_lower_dimensional<double, 6>(two_hard_finger_rank5(), 5, "2 hard fingers");
  expect_lower_dimensional<float, 6>(two_hard_finger_rank5(), 5, "2 hard fingers (float)");
  expect_lower_dimensional<double, 6>(two_hard_finger_rank5(0.2, 16), 5, "2 hard fingers m=16");
}

TEST(QuickhullVsQhullGrasp, ExtremeTorqueScales) {
  // Same contacts, torques scaled by 1e-6 .. 1e6 (rho): the hull is ill-proportioned but valid.
  std::mt19937 rng{kSeed + 3};
  const auto cs = box_contacts(4, rng, Eigen::Vector3d(0.03, 0.02, 0.05));
  for (double rho : {1e-3, 1.0, 1e3}) {
    TestWrenchParams w;
    w.torque_length = rho;
    HullCompareOptions o;
    o.normal_tolerance = 1e-6;
    expect_matches_qhull<double, 6>(grasp_wrench_set(cs, w), "rho=" + sci(rho), o);
  }
}

}  // namespace
}  // namespace test
}  // namespace graspkit
