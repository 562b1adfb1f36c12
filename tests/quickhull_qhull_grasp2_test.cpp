// Differential tests of graspkit::quickhull against Qhull on 6-D random grasp wrench sets, part 2
// (grasps #20..#39 of the seeded stream; #0..#19 and the named sets are in
// quickhull_qhull_grasp_test.cpp), and quickhull<double, 6> on the same kind of sets rounded to
// float and back (the wrenches of a float pipeline seen by double code). That rounding breaks
// the exact structure of the cone edges by ~1e-8 relative, far above the double tolerance
// (~1e-14), so the hull is full of sliver facets whose double-precision planes are off by
// eps · extent / height: before the double-double planes of slivers (docs/quickhull.md,
// "Accurate facet planes"; bug B7 in docs/known_hull_bugs.md), 10-15 % of these hulls left
// points outside by up to 0.8 (seeds 8128 and 8129: 21 of 80).

#include <gtest/gtest.h>

#include <random>
#include <set>
#include <string>
#include <vector>

#include "support/quickhull_diff.hpp"

namespace graspkit {
namespace test {
namespace {

// Was bugs B2, B3, B6 (coplanar pieces left unmerged, folded patches counted twice in the volume).
TEST(QuickhullVsQhullGrasp, RandomGraspsDoublePart2) {
  random_grasps_vs_qhull(kRandomGraspSeed, 20, 40);
}

Eigen::MatrixXd float_rounded(const Eigen::MatrixXd& w) { return w.cast<float>().cast<double>(); }

/// The double hull of the float-rounded wrenches contains every input point (within 2 tol),
/// its ε (min offset) equals Qhull's to 1e-9 and the verdict is the same. The full structural
/// comparison is not asserted: merged facets of these sets still have vertices ~1e-8 off their
/// plane, some ridges lie in two neighbours and volumes differ by up to 1e-3 (bug B7).
void expect_contains_float_rounded(const Eigen::MatrixXd& w, const std::string& what) {
  const Eigen::MatrixXd wr = float_rounded(w);
  const Eigen::Matrix<double, 6, Eigen::Dynamic> w6 = wr;
  QuickhullWorkspace<double, 6> ws;
  const auto& hull = ws.compute(w6);
  const QhullHull q = qhull_hull(wr);
  if (!q.ok()) {
    EXPECT_EQ(hull.status(), HullStatus::kLowerDimensional) << what << ": " << q.message;
    return;
  }
  ASSERT_EQ(hull.status(), HullStatus::kOk) << what;
  EXPECT_EQ(ws.num_skipped_points(), 0) << what;
  const double worst = detail::hull_max_excess(hull.normals(), hull.offsets(), wr);
  EXPECT_LE(worst, 2 * hull.tolerance()) << what << ": a point lies outside the hull";
  EXPECT_NEAR(hull.min_offset(), q.origin_margin(), 1e-9) << what;
  EXPECT_EQ(hull.min_offset() > hull.tolerance(), q.origin_margin() > hull.tolerance()) << what;
}

/// Every `stride`-th grasp of the seeded stream (every grasp is generated).
void float_rounded_grasps(unsigned seed, int count, int stride) {
  std::mt19937 rng{seed};
  for (int i = 0; i < count; ++i) {
    const TestGrasp g = random_grasp(rng);
    if (i % stride != 0 || !run_case(i / stride)) continue;
    expect_contains_float_rounded(g.wrenches,
                                  g.description + " #" + std::to_string(i) + " (float-rounded)");
  }
}

TEST(QuickhullFloatRounded, RandomGraspsContainEveryPoint) {
  float_rounded_grasps(kRandomGraspSeed, 40, 1);
}

TEST(QuickhullFloatRounded, SecondStreamContainsEveryPoint) {
  float_rounded_grasps(kRandomGraspSeed + 1, 40, 2);
}

/// Grasp `index` of the stream seeded with `seed`, float-rounded, contains every point.
void expect_seeded_grasp_contains(unsigned seed, int index) {
  std::mt19937 rng{seed};
  for (int i = 0; i < index; ++i) (void)random_grasp(rng);
  const TestGrasp g = random_grasp(rng);
  expect_contains_float_rounded(g.wrenches, g.description + " #" + std::to_string(index) +
                                                " of seed " + std::to_string(seed) +
                                                " (float-rounded)");
}

// Was one of the two remaining B7 containment failures of session 3 (outside by 0.33 before the
// convexity-checked insertions with inherited coplanar planes, docs/quickhull.md step 3).
TEST(QuickhullFloatRounded, Seed8132Grasp5ContainsEveryPoint) {
  expect_seeded_grasp_contains(8132, 5);
}

// Were the last two B7 containment failures (docs/known_hull_bugs.md): points 40 and 47 of
// seed 8129 #13 ("box k=5 m=8 mu=0.703035 soft") were never inserted (every attempt folded at
// a sliver, 0.29 outside); seed 8133 #36 ("box k=5 m=9 mu=0.400962 hard") left a vertex 6.6e-10
// above a facet after an unchecked insertion, and its coplanar merge chained simplices whose
// refit plane left a point 2e-9 outside. Fixed by the merged insertion and repair pass
// (docs/quickhull.md step 4) and the split of non-coplanar merged groups (step 6).
TEST(QuickhullFloatRounded, Seed8129Grasp13ContainsEveryPoint) {
  expect_seeded_grasp_contains(8129, 13);
}

TEST(QuickhullFloatRounded, Seed8133Grasp36ContainsEveryPoint) {
  expect_seeded_grasp_contains(8133, 36);
}

/// Bug B7, structure part: the double hull of float-rounded grasps has Qhull's facets, vertex
/// set by vertex set (all 960,751 facets of the 236 sets of seeds 8128-8133), and its vertex
/// set, margin and volume. Planes agree to 1e-5: on sliver
/// facets Qhull's double planes are off by up to 2.6e-6 (8130 #5), ours are refined in
/// double-double and pass the checker's support test at tol. Two sets with the origin outside
/// (8130 #14, #25) differ from Qhull's margin by 1.3e-9 and 3.7e-9, and tiny volumes (1e-13)
/// by up to 2e-8 relative. The checker runs without its ridge rule: thin 4-simplices of cone
/// edges lie within tol of several facets, where no grouping within tol meets it
/// (docs/quickhull.md, "Structure guarantees"); QuickhullExactFacets judges the exact
/// structure of the same sets.
void float_rounded_structure(unsigned seed, int count, int stride) {
  HullCompareOptions o;
  o.normal_tolerance = 1e-5;
  o.offset_tolerance = 1e-6;
  o.epsilon_tolerance = 1e-8;
  o.volume_tolerance = 1e-7;
  std::mt19937 rng{seed};
  for (int i = 0; i < count; ++i) {
    const TestGrasp g = random_grasp(rng);
    if (i % stride != 0 || !run_case(i / stride)) continue;
    const std::string what =
        g.description + " #" + std::to_string(i) + " of seed " + std::to_string(seed);
    const Eigen::MatrixXd w = float_rounded(g.wrenches);
    expect_grasp_matches_qhull<double>(w, what, o, /*check_ridges=*/false);
    // the same facets as Qhull's, vertex set by vertex set (duplicates identified)
    const QhullHull q = qhull_hull(w);
    const auto hull = quickhull<double, 6>(Eigen::Matrix<double, 6, Eigen::Dynamic>(w));
    if (!q.ok() || hull.status() != HullStatus::kOk) continue;
    const std::vector<int> rep = detail::duplicate_representatives(w);
    const auto ours = detail::canonical_facet_sets(hull.facet_vertices(), rep);
    const auto theirs = detail::canonical_facet_sets(q.facet_vertices, rep);
    EXPECT_TRUE(ours == theirs) << what << ": " << ours.size() << " vs " << theirs.size()
                                << " distinct facet vertex sets";
  }
}

TEST(QuickhullFloatRounded, StructureMatchesQhull) {
  float_rounded_structure(kRandomGraspSeed, 40, 1);
}

TEST(QuickhullFloatRounded, SecondStreamStructureMatchesQhull) {
  float_rounded_structure(kRandomGraspSeed + 2, 40, 2);
}

TEST(QuickhullFloatRounded, DexNetSetMatchesQhull) {
  // Few slivers here: the full differential comparison holds.
  expect_grasp_matches_qhull<double>(float_rounded(dexnet_two_soft_fingers()),
                                     "Dex-Net 2 soft fingers (float-rounded)", {});
  expect_contains_float_rounded(dexnet_two_soft_fingers(), "Dex-Net (float-rounded)");
}

}  // namespace
}  // namespace test
}  // namespace graspkit
