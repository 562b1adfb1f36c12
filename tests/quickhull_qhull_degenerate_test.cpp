// Differential tests of graspkit::quickhull against Qhull on near-degenerate input, in
// Eigen::Dynamic dimension 2..6: exact duplicates, nearly coplanar clusters (noise below and
// above the tolerance), rank-deficient sets (Qhull: QH6154, graspkit: kLowerDimensional with the
// right rank and a valid subspace hull), extreme scales, and float input.

#include <gtest/gtest.h>

#include <random>
#include <string>
#include <tuple>
#include <utility>

#include "graspkit/geometry/quickhull.hpp"
#include "support/point_sets.hpp"
#include "support/quickhull_diff.hpp"

namespace graspkit {
namespace test {
namespace {

constexpr unsigned kSeed = 31337;
constexpr int kDyn = Eigen::Dynamic;

TEST(QuickhullVsQhullDegenerate, ExactDuplicates) {
  std::mt19937 rng{kSeed};
  for (int d = 2; d <= 6; ++d) {
    const Eigen::MatrixXd base = ball_points(d, 40, rng);
    expect_matches_qhull<double, kDyn>(with_duplicates(base, 40, rng),
                                       "duplicates " + std::to_string(d) + "-D");
    const Eigen::MatrixXd corners = cube_surface_points(d, 0, rng);
    expect_matches_qhull<double, kDyn>(
        with_duplicates(corners, 2 * static_cast<int>(corners.cols()), rng),
        "duplicated corners " + std::to_string(d) + "-D");
  }
}

// Was bug B4 (facets with < Dim vertices, points outside by O(1), wrong volume).
TEST(QuickhullVsQhullDegenerate, NearCoplanarClusters) {
  std::mt19937 rng{kSeed + 1};
  for (int d = 2; d <= 5; ++d) {
    for (double noise : {1e-14, 1e-11, 1e-7}) {
      const std::string what = "near-coplanar " + std::to_string(d) + "-D noise " + sci(noise);
      const Eigen::MatrixXd p = cube_with_noisy_faces(d, 80, rng, noise);
      // Structure may differ where the two tolerances disagree; epsilon and containment must not.
      HullCompareOptions o;
      o.exact_structure = noise > 1e-9;
      o.volume_tolerance = 1e-6;
      o.epsilon_tolerance = 1e-6;
      expect_matches_qhull<double, kDyn>(p, what, o);
    }
  }
}

// Cube surfaces in 4-D-6-D with noise 1e-13 (about 3 tol) and no corners: the merged facets
// hold points up to tol off their planes, and in places the ridges of their vertex sets at tol
// lie in two or no neighbours, which no grouping within tol avoids (docs/quickhull.md,
// "Structure guarantees"). The hull must still match Qhull's within 2 tol (containment both
// ways, ε, volume) and pass the checker without its ridge rule. QuickhullExactFacets judges the
// exact structure of such sets.
TEST(QuickhullVsQhullDegenerate, NoisyCubeSurfacesWithoutCorners) {
  struct Case {
    int dim, n;
    unsigned seed;
  };
  for (const Case c :
       {Case{4, 200, 1}, Case{4, 1000, 3}, Case{5, 100, 1}, Case{5, 300, 3}, Case{6, 120, 3}}) {
    if (kSanitizedBuild && c.n > 200) continue;
    std::mt19937 rng(c.seed);
    const Eigen::MatrixXd p = near_coplanar_points(c.dim, c.n, rng, 1e-13);
    HullCompareOptions o;
    o.exact_structure = false;
    o.volume_tolerance = 1e-6;
    o.epsilon_tolerance = 1e-6;
    expect_matches_qhull<double, kDyn>(
        p, "noisy " + std::to_string(c.dim) + "-D cube surface, " + std::to_string(c.n) + " points",
        o, /*check_ridges=*/false);
  }
}

// Noisy-cube comparisons: structure within tolerance, volume and ε to 1e-6.
HullCompareOptions noisy_cube_options() {
  HullCompareOptions o;
  o.exact_structure = false;
  o.volume_tolerance = 1e-6;
  o.epsilon_tolerance = 1e-6;
  return o;
}

// Found by a sweep in session 15 (its stream replayed here): 4-D cube corners plus 80 points
// on the faces with noise 1e-12 (~30 tol). A group grown from a seed kept the corners 8-11 of
// the x4 = 1 face as its only extreme vertices after step 5 dropped its apex, a noisy point
// 1e-12 off the face: a facet whose vertices span only a 2-flat, coplanar with a neighbour.
// Step 6 now treats a seeded group whose extreme vertices do not span a (d-1)-flat as a
// fragment. Checked without the ridge rule (noise of 30 tol: thin features).
TEST(QuickhullVsQhullDegenerate, NoisyCubeFaceFragmentJoinsItsFacet) {
  const int d = 4;
  std::mt19937 rng{502};
  for (int n : {20, 100, 400})
    for (int k = 0; k < 3; ++k) (void)(k == 0 ? ball_points(d, n, rng) : sphere_points(d, n, rng));
  (void)cube_surface_points(d, 80, rng);
  (void)random_rotation(d, rng);
  (void)with_duplicates(sphere_points(d, 40, rng), 40, rng);
  Eigen::MatrixXd p;
  for (const double noise : {1e-15, 1e-12}) p = cube_with_noisy_faces(d, 80, rng, noise);
  expect_matches_qhull<double, kDyn>(p, "4-D cube corners + noisy faces (1e-12)",
                                     noisy_cube_options(), /*check_ridges=*/false);
}

// Cube corners in `dim` dimensions followed by n face points with uniform noise of amplitude
// `noise`, from std::mt19937(seed), against Qhull and the checker without the ridge rule
// (thin features).
void expect_noisy_cube_matches_qhull(unsigned seed, double noise, int dim = 4, int n = 80) {
  std::mt19937 rng(seed);
  expect_matches_qhull<double, kDyn>(
      cube_with_noisy_faces(dim, n, rng, noise),
      std::to_string(dim) + "-D noisy cube seed " + std::to_string(seed) + " noise " + sci(noise),
      noisy_cube_options(),
      /*check_ridges=*/false);
}

// Bug B13 (found by a sweep in session 15): 4-D cube corners plus face points with noise
// 1e-12 (~30 tol). On seeds 200, 204, 219 and 252 two adjacent facets met in a ridge flat or
// reflex within tol/2 (each had a vertex up to 0.83 tol above the other's plane, the
// checker's coplanar neighbours); one plane holds their union within 0.84 tol. Step 6 now
// joins such pairs where fit_union() allows, also on noisy input. On seed 165 two adjacent
// facets sharing five vertices lay on one hyperplane (session 16): their common vertices sat
// up to 0.99 tol below the seed planes and hid the flat ridge; the trigger now looks only at
// the vertices one group has and the other lacks.
TEST(QuickhullVsQhullDegenerate, NoisyCubeFacetsMeetingFlatAreOneFacet) {
  for (const unsigned seed : {165u, 200u, 204u, 219u, 252u})
    expect_noisy_cube_matches_qhull(seed, 1e-12);
}

// Bug B14 (found by a sweep in session 16): the same family with noise 1e-13 (~3 tol). On 24
// of 300 seeds a facet listed a vertex 1.2-7 tol below its plane. Step 6 joins groups three
// ways in one pass (equal planes, fitted overlaps, fragments), each on the groups of the
// pass; one join then moved a union-find class that another had grown, with vertices its
// test had not seen. A group changed in the pass is now left to the next pass.
TEST(QuickhullVsQhullDegenerate, OneJoinPerGroupAndPass) {
  for (const unsigned seed : {8u, 47u, 105u, 164u}) expect_noisy_cube_matches_qhull(seed, 1e-13);
}

// Bug B15 (found by a sweep in session 16): an insertion that is not ambiguous (the point
// more than tol above every deleted facet, more than tol below every kept one) is committed
// without testing its cone for convexity, yet over a horizon reflex within tol the cone can
// be reflex by more than tol. Seed 215 of the 1e-13 family had points 11 and 23 1.6 and
// 1.1 tol outside two facets. The build now checks every ridge of its simplicial surface
// once at the end, and a reflex one sends it through the repair pass.
TEST(QuickhullVsQhullDegenerate, ReflexConeIsRepaired) {
  expect_noisy_cube_matches_qhull(215, 1e-13);
}

// The same defect in the simplicial hull (merge_coplanar = false) of the 6-D noisy cube
// surface of the benchmarks: a point 44 tol above a simplex, where the merged facets had
// hidden it (their planes are refitted).
// The simplicial hull of p (merge_coplanar = false): every point within `slack` · tol of
// every simplex's plane, and the volume if `volume` > 0 (to 1e-9).
void expect_simplices_contain_every_point(const Eigen::MatrixXd& p, const std::string& what,
                                          double slack = 1.0, double volume = 0) {
  QuickhullOptions<double> opt;
  opt.merge_coplanar = false;
  const auto h = quickhull<double, kDyn>(p, opt);
  ASSERT_EQ(h.status(), HullStatus::kOk) << what;
  EXPECT_EQ(h.num_facets(), h.num_simplices()) << what;
  const Eigen::MatrixXd excess = (h.normals().transpose() * p).colwise() - h.offsets();
  EXPECT_LE(excess.maxCoeff(), slack * h.tolerance()) << what << ", tol " << h.tolerance();
  if (volume > 0) {
    EXPECT_NEAR(h.volume(), volume, 1e-9) << what;
  }
}

TEST(QuickhullVsQhullDegenerate, UnmergedNoisySimplicesContainEveryPoint) {
  std::mt19937 rng{3};
  expect_simplices_contain_every_point(near_coplanar_points(6, 120, rng, 1e-13),
                                       "6-D noisy cube surface", 1.01);
}

// Bug B18 (found by a sweep in session 16): a rotated 3-D cube with face noise 1e-10 (about
// 2000 tol). A facet that is one thin triangle reported the exact build's double plane of
// that triangle, off by about eps·extent/height: its own vertices lay up to 7 tol below it.
// An exact build now takes the plane through its seed's vertices in double-double arithmetic
// where they spread more than tol/64 about the engine plane.
TEST(QuickhullVsQhullDegenerate, ThinTrianglesOfExactBuildsKeepTheirVertices) {
  for (const unsigned seed : {203u, 245u}) {
    std::mt19937 rng(seed);
    Eigen::MatrixXd p = cube_with_noisy_faces(3, 80, rng, 1e-10);
    p = random_rotation(3, rng) * p;
    expect_matches_qhull<double, 3>(p, "rotated 3-D noisy cube seed " + std::to_string(seed),
                                    noisy_cube_options());
  }
}

// The 4-D noisy cube of `seed`: merged hull against Qhull (expect_noisy_cube_matches_qhull),
// and its simplicial hull holds every point within tol, with volume 16.
void expect_noisy_cube_and_simplices(unsigned seed, double noise) {
  expect_noisy_cube_matches_qhull(seed, noise);
  std::mt19937 rng(seed);
  expect_simplices_contain_every_point(cube_with_noisy_faces(4, 80, rng, noise),
                                       "seed " + std::to_string(seed), 1.0, 16.0);
}

// Bug B19 (found by a sweep in session 17): 4-D cube corners plus face points with noise
// 3e-14 (0.85 tol). On seed 162 corner 5 lay 0.5 outside the hull, whose volume came out
// 15.76 for 16: an insertion dropped it as inside because it lay in the hyperplane of a new
// facet (the corners are exactly coplanar), while it was beyond a kept facet far from the
// horizon. Points dropped within tol of a new facet's plane are now tested against every
// facet once the queue is empty.
TEST(QuickhullVsQhullDegenerate, PointsInANewFacetsHyperplaneAreNotLost) {
  expect_noisy_cube_and_simplices(162, 3e-14);
}

// Bug B21 (found by a sweep in session 17): the same family with noise 5e-14 (1.4 tol),
// seed 63. Point 70 was a vertex until an insertion removed it, just inside the new cone;
// a later insertion deleted facets it was below (the -tol flood) and its cone passed 1.27
// tol under it. Removed vertices within 2 tol of the cone are now rechecked with the dropped
// points of B19.
TEST(QuickhullVsQhullDegenerate, RemovedVerticesStayInside) {
  // (seed 202: the first version of the fix skipped the check of a coplanar deleted facet's
  // vertex that a non-coplanar deleted facet had listed first, and built a hull of volume
  // 16.54 with a point 1.37 tol outside)
  for (const unsigned seed : {63u, 202u}) expect_noisy_cube_and_simplices(seed, 5e-14);
}

// Bug B22 (found by a sweep of 3000 seeds per noise level in session 18): the same family.
// The simplicial surface of seed 1741 (noise 2e-14) was convex within tol at every ridge, yet
// corner 0, a vertex of 6 simplices, lay 0.69 above 25 others (volume 15.62 for 16). Seeds
// 581, 1550, 364, 752 and 1067 had points 1.7 tol to 0.45 outside in the same way. Once the
// queue is empty the build now tests every point against every facet, and sends those
// outside to the repair pass.
TEST(QuickhullVsQhullDegenerate, EveryPointIsTestedAgainstEveryFacet) {
  struct Case {
    unsigned seed;
    double noise;
  };
  for (const Case c : {Case{1741, 2e-14}, Case{581, 5e-14}, Case{1550, 7e-14}, Case{364, 1e-13},
                       Case{752, 2e-13}, Case{1067, 2e-13}})
    expect_noisy_cube_and_simplices(c.seed, c.noise);
}

// Bug B23 (found by the same sweep): seed 254 with noise 1e-14 (0.27 tol) came out with volume
// 17.38 for 16 and two facets on one hyperplane, every point inside and every ridge convex
// within tol. Its simplices folded over each other within a face, and the simplicial surface
// had no consistent orientation (step 8 fell back to a per-facet sum, which counts the overlap
// twice). Such a tolerance-based build now goes to the exact construction.
TEST(QuickhullVsQhullDegenerate, UnorientableToleranceBuildsGoExact) {
  expect_noisy_cube_and_simplices(254, 1e-14);
}

// Bug B24 (found by the same sweep): groups left with three extreme vertices in 4-D, so a
// facet whose vertices span only a 2-flat. Seed 2686 (noise 1e-13, exact build): two simplices
// whose face points lie on only three groups; no neighbour's plane holds both, but one holds
// each. Step 6 now hands such a fragment's simplices to the neighbours one by one. Seed 2944
// (2e-13, tolerance build): three simplices with one inherited plane whose extreme vertices
// all lie on a neighbour's plane and whose face points lie 3-5 tol below it; no neighbour
// takes a simplex. Such a group now joins the neighbour whose plane holds its extreme
// vertices (as Qhull merges its degenerate and redundant facets into a neighbour).
TEST(QuickhullVsQhullDegenerate, FacetsWithFewerThanDimVerticesDissolve) {
  expect_noisy_cube_matches_qhull(2686, 1e-13);
  expect_noisy_cube_matches_qhull(2944, 2e-13);
}

// Bug B25 (found by the sweeps of session 18): adjacent facets that lie on one hyperplane.
// On seed 493 (5e-14, a tolerance build) two facets on the cube face x0 = -1 held 7 and 5 of
// its 8 corners. Every vertex of their union lay within 0.75 tol of one plane, but face points
// 0.3-0.6 tol above it and a corner 0.75 tol below it fit no slab of 0.99 tol, which the
// other joins require. Once no other rule applies, a group now joins an adjacent group whose
// normal agrees within the span tolerance and whose plane holds all its vertices within tol.
// The same join mends adjacent facets that the checker finds coplanar (depth 0, equal
// normals): seeds 728 (1e-13) and 488, 628, 2753 (2e-13).
TEST(QuickhullVsQhullDegenerate, AdjacentFacetsOnOneHyperplaneJoin) {
  for (const unsigned seed : {493u, 556u, 1860u, 2716u, 2731u})
    expect_noisy_cube_matches_qhull(seed, 5e-14);
  expect_noisy_cube_matches_qhull(2207, 7e-14);
  for (const unsigned seed : {728u, 1435u}) expect_noisy_cube_matches_qhull(seed, 1e-13);
  for (const unsigned seed : {488u, 628u, 2753u}) expect_noisy_cube_matches_qhull(seed, 2e-13);
  expect_noisy_cube_matches_qhull(744, 1e-12);
  // A join that would leave a neighbour flat is not made: the first version joined on 5-D
  // seeds 241 (2e-14) and 379 (5e-14), and facets of 6 and 7 cube corners spanned 3-flats.
  expect_noisy_cube_matches_qhull(241, 2e-14, 5, 120);
  expect_noisy_cube_matches_qhull(379, 5e-14, 5, 120);
  // Every vertex of the joining group, dropped ones too, must lie within tol of the plane:
  // testing only its extreme vertices joined a fragment whose face points lay 2 tol below
  // (seed 45: the union was left coplanar with another neighbour) and, with the union in the
  // wrong place of the incidence order, listed a vertex 2.8 tol off (seed 1193).
  for (const unsigned seed : {45u, 1193u}) expect_noisy_cube_matches_qhull(seed, 1e-13);
}

// The float sets of the `ndf` sweep family (tests/diagnostics/hull_sweep.cpp) replayed: seed
// `seed`, dimension `dim`, noise level `level` (0-5: 1e-5 ... 10 in float units) and with or
// without the cube corners.
Eigen::MatrixXd float_noisy_cube_case(unsigned seed, int dim, int level, bool corners) {
  std::mt19937 rng(seed);
  const double noises[] = {1e-5, 1e-4, 1e-3, 1e-2, 1e-1, 10};
  for (int d = 3; d <= 6; ++d)
    for (int l = 0; l < 6; ++l)
      for (int c = 0; c < 2; ++c) {
        const int n = d <= 4 ? 80 : d == 5 ? 120 : 160;
        Eigen::MatrixXd p = cube_with_noisy_faces(d, n, rng, noises[l], c != 0);
        if (d == dim && l == level && (c != 0) == corners) return p;
      }
  return {};
}

// Bug B25 in float: on the `ndf` family at noise 1e-4 (about 5 tol), adjacent facets on one
// hyperplane whose normals differ by 6e-6, more than span_tol (at most 1e-6) but within the
// checker's 64 float eps. The join's normal test now takes the wider of the two; this fixed
// 13 of the family's 18 failures (seeds 0-63).
TEST(QuickhullVsQhullDegenerate, FloatFacetsOnOneHyperplaneJoin) {
  const HullCompareOptions o = float_compare_options();
  const std::pair<unsigned, int> cases[] = {{0, 6}, {11, 6}, {12, 5}, {19, 6}};
  for (const auto& [seed, dim] : cases)
    expect_matches_qhull<float, kDyn>(
        float_noisy_cube_case(seed, dim, 1, true),
        std::to_string(dim) + "-D float noisy cube seed " + std::to_string(seed), o,
        /*check_ridges=*/false);
}

// The `grid` sets of the sweep family (tests/diagnostics/hull_sweep.cpp) replayed: grids of
// 3^d points (5^d for d <= 3) under a random rotation, with Gaussian noise of deviation 0,
// 1e-13 or 1e-11, from std::mt19937(seed).
Eigen::MatrixXd noisy_grid_case(unsigned seed, int dim, double level) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> gauss(0, 1);
  for (int d = 2; d <= 5; ++d) {
    const Eigen::MatrixXd g = grid_points(d, d <= 3 ? 5 : 3);
    for (const double noise : {0.0, 1e-13, 1e-11}) {
      Eigen::MatrixXd p = with_gaussian_noise(random_rotation(d, rng) * g, noise, gauss, rng);
      if (d == dim && noise == level) return p;
    }
  }
  return {};
}

// Bug B26 (found by the session-20 sweeps, fixed in session 21): rotated 4-D and 5-D grids
// with noise 1e-13 (about 1.5 tol). Facets whose vertices lie within tol of a (d-2)-flat: a
// sliver of the triangulation at a (d-2)-face of the grid, or a group whose dropped vertex
// 6b restored. The greedy span test had passed them (its residuals ignore the centring);
// step 6 now also asks the centred singular value of the checker, at tol plus the checker's
// rounding allowance, and a seeded group that kept all its vertices is tested too. Every
// case failed before. Without the centred test, 4-D seeds 17, 21, 22, 40, 57 and twelve 5-D
// ones fail; without the test of groups that kept all their vertices, 4-D seeds 0, 6, 12,
// 15, 31, 34, 55 and fourteen 5-D ones; at tol without the allowance, 4-D seed 6 and 5-D
// seeds 7, 18, 21, 26, 53.
TEST(QuickhullVsQhullDegenerate, SliverFacetsOfNoisyGridsJoin) {
  const std::pair<unsigned, int> cases[] = {
      {0, 4},  {6, 4},  {12, 4}, {15, 4}, {17, 4}, {21, 4}, {22, 4}, {31, 4}, {34, 4},
      {40, 4}, {55, 4}, {57, 4}, {7, 5},  {15, 5}, {18, 5}, {21, 5}, {25, 5}, {26, 5},
      {27, 5}, {33, 5}, {35, 5}, {45, 5}, {47, 5}, {53, 5}, {54, 5}, {57, 5}};
  for (const auto& [seed, dim] : cases)
    expect_matches_qhull<double, kDyn>(
        noisy_grid_case(seed, dim, 1e-13),
        std::to_string(dim) + "-D noisy grid seed " + std::to_string(seed), noisy_cube_options(),
        /*check_ridges=*/false);
}

// Every vertex listed on a facet lies within the checker's tolerance of the facet's plane.
template <typename Hull>
void expect_listed_vertices_on_planes(const Eigen::MatrixXd& p, const Hull& hull,
                                      const std::string& what) {
  const double tol = checker_options_for(p, hull).tolerance;
  for (int f = 0; f < hull.num_facets(); ++f)
    for (const int v : hull.facet_vertices()[static_cast<std::size_t>(f)])
      EXPECT_LE(std::abs(hull.normals().col(f).dot(p.col(v)) - hull.offsets()(f)), tol)
          << what << ": vertex " << v << " of facet " << f;
}

// Every listed vertex lies within tol of its facet's plane, on grids where the B26 rules
// first broke that promise. On 5-D seed 9, merge_degenerate() joined a fragment whose dropped
// vertex 144 then became extreme, 1.6 tol off the union's plane; it now refuses such a
// neighbour. On unseen seeds (64-511) a later join made such a vertex extreme: 5-D 78, 288
// and 4-D 489, mended by keeping the vertices that merge_degenerate() leaves off a plane
// dropped in step 5; 5-D 415 by redoing the extraction without the B26 rules when a listed
// vertex is off its plane. (These grids keep sliver facets that no join mends.)
TEST(QuickhullVsQhullDegenerate, ListedVerticesStayOnTheirPlanesOnNoisyGrids) {
  const std::pair<unsigned, int> cases[] = {{9, 5}, {78, 5}, {288, 5}, {415, 5}, {489, 4}};
  for (const auto& [seed, dim] : cases) {
    const Eigen::MatrixXd p = noisy_grid_case(seed, dim, 1e-13);
    const auto hull = quickhull<double, kDyn>(p);
    ASSERT_EQ(hull.status(), HullStatus::kOk);
    expect_listed_vertices_on_planes(p, hull,
                                     std::to_string(dim) + "-D grid seed " + std::to_string(seed));
  }
}

// Bug B27 (session 22): rotated 3-D grids of 5^3 points with noise 1e-13 (about 2 tol). The
// exact triangulation keeps sliver triangles along the cube's edges: three grid points of an
// edge whose centred singular value is below tol, with each of the three neighbours' planes
// leaving one of them 1.0-1.5 tol off. Step 6's sliver round (B26) now runs on exact 3-D
// builds too, and tries the same moves as in d >= 4 (here, a neighbour's fitted plane).
// Every case failed before.
TEST(QuickhullVsQhullDegenerate, SliverTrianglesOfNoisy3DGridsJoin) {
  for (const unsigned seed : {56u, 108u, 208u, 245u, 264u, 299u, 397u, 449u, 460u, 483u})
    expect_matches_qhull<double, 3>(noisy_grid_case(seed, 3, 1e-13),
                                    "3-D noisy grid seed " + std::to_string(seed),
                                    noisy_cube_options(), /*check_ridges=*/false);
}

// The rotated 3-D grids of the sweep family `d3` (tests/diagnostics/hull_sweep.cpp)
// replayed: k^3 points (k = 4, 6, 8) under a random rotation, with Gaussian noise of
// deviation 0, 2e-14, 5e-14, 1e-13, 3e-13 or 1e-12, from std::mt19937(seed).
Eigen::MatrixXd d3_grid_case(unsigned seed, int k, double level) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> gauss(0, 1);
  for (const int kk : {4, 6, 8})
    for (const double noise : {0.0, 2e-14, 5e-14, 1e-13, 3e-13, 1e-12}) {
      Eigen::MatrixXd p =
          with_gaussian_noise(random_rotation(3, rng) * grid_points(3, kk), noise, gauss, rng);
      if (kk == k && noise == level) return p;
    }
  return {};
}

// A `d3` grid (d3_grid_case) against Qhull, with the checker but not its ridge rule.
void expect_d3_grid_matches_qhull(unsigned seed, int k, double noise) {
  expect_matches_qhull<double, 3>(
      d3_grid_case(seed, k, noise),
      "d3 grid seed " + std::to_string(seed) + " k " + std::to_string(k) + " noise " + sci(noise),
      noisy_cube_options(), /*check_ridges=*/false);
}

// Session 23 (the `d3` flat triangles, docs/known_hull_bugs.md): triangles of nearly
// collinear points along a grid edge, at noise 0.4-1 tol, stayed facets. Two gaps: a 3-D
// fragment that had lost a vertex to step 5 never reached join_neighbour (only slivers did),
// and join_neighbour's candidate planes (the groups' own and the least-squares plane moved
// out) left the union's slab above 0.99 tol where a slightly tilted plane holds it (the
// minimax plane with containment, a linear program: minimax_plane). Each case failed before;
// the first group needs both changes, the second only the first, the third only the second.
TEST(QuickhullVsQhullDegenerate, FlatTrianglesOfNoisy3DGridsJoin) {
  const std::tuple<unsigned, int, double> cases[] = {
      {34, 6, 2e-14}, {37, 8, 2e-14}, {41, 6, 2e-14}, {58, 8, 2e-14},   // both
      {17, 4, 5e-14}, {27, 8, 2e-14}, {50, 8, 2e-14},                   // the fragment path
      {13, 8, 2e-14}, {20, 4, 2e-14}, {28, 8, 1e-13}, {53, 4, 5e-14}};  // the minimax plane
  for (const auto& [seed, k, noise] : cases) expect_d3_grid_matches_qhull(seed, k, noise);
}

// Session 24: flat triangles along the edges of `d3` grids whose union with a neighbour
// holds under the minimax plane only without the vertices step 5 dropped (points inside a
// facet or on an edge of two; a join only takes incident groups from them). With them the slab
// was 1.0-1.2 tol; `d3 s12 grid 6 noise 5e-14`, facet {211 214 215} with neighbour {70 211
// 214}, is 1.16 tol with the dropped 141, 178 and 213 and 0.78 tol without. Each case fails on
// 5c533eb. (`s59 grid 8 noise 2e-14`, also fixed, is left out: Qhull's default merged-facet
// volume is wrong there, 7.869 for 8.)
TEST(QuickhullVsQhullDegenerate, FlatTrianglesJoinWithoutTheirDroppedVertices) {
  const std::tuple<unsigned, int, double> cases[] = {{12, 6, 5e-14}, {14, 8, 2e-14}, {17, 8, 2e-14},
                                                     {30, 8, 2e-14}, {31, 8, 5e-14}, {37, 8, 5e-14},
                                                     {47, 8, 1e-13}};
  for (const auto& [seed, k, noise] : cases) expect_d3_grid_matches_qhull(seed, k, noise);
}

// Session 24: the minimax plane of session 23 in 4-D to 6-D. Flat fragments of noisy cubes
// at 0.8-1.9 tol of noise (cube corners listed on a facet that spans a (d-2)-flat, with an
// adjacent facet coplanar) and sliver facets of rotated 5-D grids join a neighbour under a
// plane tilted by a few tol per unit length. 5-D seed 268 is the case analysed in session 19
// (docs/known_hull_bugs.md, "5-D flat fragments"): the pyramid over a 3-face of the cube,
// neither a facet nor part of one under the groups' own planes. Each case fails on 5c533eb.
TEST(QuickhullVsQhullDegenerate, FlatFragmentsJoinUnderTheMinimaxPlaneIn4DTo6D) {
  expect_noisy_cube_matches_qhull(232, 3e-14);
  for (const unsigned seed : {423u, 1045u, 1365u, 2104u})
    expect_noisy_cube_matches_qhull(seed, 5e-14);
  expect_noisy_cube_matches_qhull(1003, 7e-14);
  for (const unsigned seed : {16u, 268u, 353u})
    expect_noisy_cube_matches_qhull(seed, 5e-14, 5, 120);
  expect_noisy_cube_matches_qhull(34, 5e-14, 6, 200);
  for (const unsigned seed : {9u, 14u, 20u})
    expect_matches_qhull<double, kDyn>(noisy_grid_case(seed, 5, 1e-13),
                                       "5-D noisy grid seed " + std::to_string(seed),
                                       noisy_cube_options(), /*check_ridges=*/false);
}

// Bug B28 (session 22): an exact build's group grew under its seed's engine plane (the double
// plane of the seed simplex), while step 4 reports a thin seed's accurate plane (B18). Here
// the accurate plane left a vertex of the group 1.04-1.81 tol below it, listed off its facet.
// Step 1 now grows such a seed again under the accurate plane. Rotated cube surfaces of 2000
// points with Gaussian noise 2e-14 to 1e-13 (0.4-2 tol); each case listed a vertex off its
// plane before.
TEST(QuickhullVsQhullDegenerate, ListedVerticesStayOnTheirPlanesOnNoisy3DCubes) {
  const std::pair<unsigned, double> cases[] = {{483, 2e-14},  {1440, 2e-14}, {2418, 2e-14},
                                               {1797, 5e-14}, {2244, 5e-14}, {244, 1e-13}};
  for (const auto& [seed, noise] : cases) {
    std::mt19937 rng(seed);
    const Eigen::Matrix3d r = random_rotation(3, rng);
    const Eigen::Matrix3Xd p = r * noisy_cube_surface_points(2000, noise, rng);
    const std::string what = "3-D noisy cube seed " + std::to_string(seed) + " noise " + sci(noise);
    const auto hull = quickhull<double, 3>(p);
    ASSERT_EQ(hull.status(), HullStatus::kOk) << what;
    expect_listed_vertices_on_planes(p, hull, what);
    HullCheckOptions c = checker_options_for(p, hull);
    c.check_ridges = false;
    EXPECT_TRUE(check_hull_object(p, hull, c)) << what;
  }
}

// Bug B16 (found by a sweep in session 16): the same family with noise 1e-13 (~3 tol) and
// 3e-14 (0.85 tol). A group of simplices along a 2-face of the cube kept only the four
// corners of that square as extreme vertices: a facet spanning a 2-flat. No neighbour's plane
// held its vertices within tol (1.1-1.4 tol off). Step 6 now gives such a fragment one plane
// with a neighbour where the two groups' planes or their least-squares plane (moved out to
// the farthest point) hold the union within 0.99 tol. Seeds 49, 108, 196 (1e-13) and 0, 1,
// 6, 35 (3e-14) failed before.
TEST(QuickhullVsQhullDegenerate, FlatFragmentsJoinANeighbour) {
  for (const unsigned seed : {49u, 108u, 196u}) expect_noisy_cube_matches_qhull(seed, 1e-13);
  for (const unsigned seed : {0u, 1u, 6u, 35u}) expect_noisy_cube_matches_qhull(seed, 3e-14);
}

// Bug B17 (found by a sweep in session 16): adjacent facets of an exact build of which one
// has no vertex more than tol/2 below the other's plane (4-D seeds 12, 94, 191, 208 with
// noise 1e-13; 5-D seeds 2, 4, 54 with 120 face points). Their union is not within 0.99 tol of
// any of their planes: one has a dropped vertex (on d or more facets, whose normals span R^d
// only within span_tol) 2.8 tol below the other's plane. Step 6c now keeps it. On tolerance
// builds too: seeds 184, 237, 244 with noise 2e-13 (session 17).
TEST(QuickhullVsQhullDegenerate, CoplanarNeighboursKeepADistinguishingVertex) {
  for (const unsigned seed : {12u, 94u, 191u, 208u}) expect_noisy_cube_matches_qhull(seed, 1e-13);
  for (const unsigned seed : {184u, 237u, 244u}) expect_noisy_cube_matches_qhull(seed, 2e-13);
  for (const unsigned seed : {2u, 4u, 54u}) expect_noisy_cube_matches_qhull(seed, 1e-13, 5, 120);
}

// Session 17: 5-D cubes with face noise 3e-14 (0.74 tol), where 12 of the first 20 seeds
// failed: flat fragments, coplanar neighbours, and (once fragments joined) adjacent facets
// on one hyperplane. Step 6 joins adjacent groups of an exact build of which one has its
// extreme vertices within tol of the other's plane, where one of their planes holds both.
TEST(QuickhullVsQhullDegenerate, NoisyFiveDimensionalCubeFacesAreFacets) {
  for (const unsigned seed : {0u, 1u, 2u, 5u, 7u})
    expect_noisy_cube_matches_qhull(seed, 3e-14, 5, 120);
}

TEST(QuickhullVsQhullDegenerate, RankDeficient) {
  std::mt19937 rng{kSeed + 2};
  for (int d = 2; d <= 6; ++d) {
    for (int r = 1; r < d; ++r) {
      expect_lower_dimensional<double, kDyn>(
          rank_deficient_points(d, r, 30, rng), r,
          "rank " + std::to_string(r) + " in " + std::to_string(d) + "-D");
    }
  }
}

TEST(QuickhullVsQhullDegenerate, ExtremeScales) {
  std::mt19937 rng{kSeed + 3};
  for (int d : {3, 6}) {
    const Eigen::MatrixXd b = ball_points(d, 60, rng);
    const Eigen::MatrixXd c = cube_surface_points(d, 30, rng);
    for (double s : {1e-6, 1e6}) {
      const std::string tag = std::to_string(d) + "-D scale " + sci(s);
      expect_matches_qhull<double, kDyn>(s * b, "ball " + tag);
      expect_matches_qhull<double, kDyn>(s * c, "cube surface " + tag);
      expect_lower_dimensional<double, kDyn>(s * rank_deficient_points(d, d - 1, 30, rng), d - 1,
                                             "rank-deficient " + tag);
    }
  }
}

TEST(QuickhullVsQhullDegenerate, FloatRandomSets) {
  std::mt19937 rng{kSeed + 4};
  for (int d = 2; d <= 6; ++d) {
    for (int n : {d + 1, 50, 200}) {
      const std::string tag = std::to_string(d) + "-D n=" + std::to_string(n) + " (float)";
      expect_matches_qhull<float, kDyn>(ball_points(d, n, rng), "ball " + tag,
                                        float_compare_options());
      expect_matches_qhull<float, kDyn>(cube_surface_points(d, n, rng), "cube surface " + tag,
                                        float_compare_options());
    }
    expect_lower_dimensional<float, kDyn>(rank_deficient_points(d, d - 1, 40, rng), d - 1,
                                          "rank-deficient " + std::to_string(d) + "-D (float)");
  }
}

}  // namespace
}  // namespace test
}  // namespace graspkit
