// The insertion order of the exact 3-D construction (docs/quickhull.md, "Insertion order"):
// on cylinders (two rims of cocircular points), the farthest-point order of Quickhull makes
// fans that every later point rebuilds, quadratic work; the construction then switches to a
// fixed pseudo-random order. These tests hold the work (QuickhullWorkspace::
// num_simplices_created(), a machine-independent count) to a linear bound and the hulls built
// after the switch to Qhull, the exact checker, determinism and permutation invariance.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "graspkit/geometry/quickhull.hpp"
#include "support/exact_hull_checker.hpp"
#include "support/point_sets.hpp"
#include "support/quickhull_diff.hpp"

namespace graspkit {
namespace test {
namespace {

using Rims = CylinderRims;

const char* rims_name(Rims r) {
  return r == Rims::kRandom ? "random rims" : r == Rims::kMatched ? "matched rims" : "tapered";
}

Eigen::Matrix3Xd cylinder(Rims rims, int n, unsigned seed) {
  std::mt19937 rng(seed);
  return cylinder_rim_points(n, rims, rng);
}

/// The hull's structure: two caps listing every point of their rim, and the sides (one
/// triangle per point for distinct angles, one rectangle per angle for matched rims).
void expect_cylinder_structure(const Eigen::Matrix3Xd& p, const ConvexHull<double, 3>& h, Rims rims,
                               const std::string& what) {
  const int n = static_cast<int>(p.cols());
  ASSERT_EQ(h.status(), HullStatus::kOk) << what;
  EXPECT_EQ(h.num_facets(), rims == Rims::kMatched ? n / 2 + 2 : n + 2) << what;
  std::vector<int> all(static_cast<std::size_t>(n));
  std::iota(all.begin(), all.end(), 0);
  EXPECT_EQ(h.vertices(), all) << what;
  int caps = 0;
  for (int f = 0; f < h.num_facets(); ++f) {
    const auto& list = h.facet_vertices()[static_cast<std::size_t>(f)];
    const double nz = h.normals()(2, f);
    if (std::abs(std::abs(nz) - 1) > 1e-12) {
      EXPECT_EQ(list.size(), rims == Rims::kMatched ? 4u : 3u) << what << ": side facet " << f;
      continue;
    }
    ++caps;
    ASSERT_EQ(list.size(), static_cast<std::size_t>(n / 2)) << what << ": cap " << f;
    const int parity = nz > 0 ? 1 : 0;
    for (const int v : list) EXPECT_EQ(v % 2, parity) << what << ": cap " << f;
  }
  EXPECT_EQ(caps, 2) << what;
}

/// Work bound: a 3-D construction in general position creates about 5-6 simplices per hull
/// vertex; 12 per point allows for the initial fans of the farthest-point phase. The order
/// without the switch creates 27-40 per point at 4000-6000 points and 126 at 2·10^4.
constexpr long kSimplicesPerPoint = 12;

TEST(QuickhullInsertionOrder, CylinderWorkStaysLinear) {
  const int n = kSanitizedBuild ? 6000 : 20000;
  QuickhullWorkspace<double, 3> ws;
  for (const Rims rims : {Rims::kRandom, Rims::kMatched, Rims::kTapered})
    for (const int order_min : {10000, std::numeric_limits<int>::max()}) {
      const std::string what = std::string(rims_name(rims)) + " n=" + std::to_string(n) +
                               (order_min == 10000 ? " (default order)" : " (input order)");
      const Eigen::Matrix3Xd p = cylinder(rims, n, 3);
      QuickhullOptions<double> o;
      o.spatial_order_min_points = order_min;
      const auto& h = ws.compute(p, o);
      EXPECT_EQ(ws.num_skipped_points(), 0) << what;
      EXPECT_LE(ws.num_simplices_created(), kSimplicesPerPoint * n) << what;
      expect_cylinder_structure(p, h, rims, what);
    }
}

TEST(QuickhullInsertionOrder, CylinderAfterTheSwitchMatchesQhullAndTheExactChecker) {
  // 4000 points: the farthest-point order creates 17.6-23.2 simplices per point on these
  // sets, past the switch, and Qhull (quadratic too) still takes 0.2 s. (The checkers are
  // O(F N): the exact one runs on the random rims only, the tolerance one in
  // expect_matches_qhull.)
  const Rims all[] = {Rims::kRandom, Rims::kMatched, Rims::kTapered};
  for (const Rims rims : all) {
    const std::string what = rims_name(rims);
    const Eigen::Matrix3Xd p = cylinder(rims, 4000, 11);
    QuickhullWorkspace<double, 3> ws;
    const auto& h = ws.compute(p);
    EXPECT_LE(ws.num_simplices_created(), kSimplicesPerPoint * p.cols()) << what;
    expect_cylinder_structure(p, h, rims, what);
    expect_matches_qhull<double, 3>(p, what);
    if (rims != Rims::kRandom) continue;
    QuickhullOptions<double> exact;
    exact.exact_facets = true;
    const auto& he = ws.compute(p, exact);
    EXPECT_TRUE(check_exact_hull_object(p, he)) << what;
  }
}

TEST(QuickhullInsertionOrder, RandomOrderIsDeterministicAndPermutationInvariant) {
  const Eigen::Matrix3Xd p = cylinder(Rims::kRandom, 8000, 17);
  QuickhullWorkspace<double, 3> a, b;
  const auto& ha = a.compute(p);
  // a workspace that built another hull first gives the same hull, bit for bit
  b.compute(cylinder(Rims::kMatched, 6000, 1));
  const auto& hb = b.compute(p);
  EXPECT_EQ(a.num_simplices_created(), b.num_simplices_created());
  EXPECT_EQ(ha.facet_vertices(), hb.facet_vertices());
  EXPECT_EQ(ha.facet_neighbors(), hb.facet_neighbors());
  EXPECT_EQ(ha.normals(), hb.normals());
  EXPECT_EQ(ha.offsets(), hb.offsets());
  // the columns reversed: the same facets as sets of points
  const Eigen::Matrix3Xd r = p.rowwise().reverse();
  const auto& hr = b.compute(r);
  const int n = static_cast<int>(p.cols());
  std::set<std::vector<int>> fa, fr;
  for (const auto& list : ha.facet_vertices()) fa.insert(list);
  for (const auto& list : hr.facet_vertices()) {
    std::vector<int> mapped;
    for (const int v : list) mapped.push_back(n - 1 - v);
    std::sort(mapped.begin(), mapped.end());
    fr.insert(mapped);
  }
  EXPECT_EQ(fa, fr);
  EXPECT_LE(b.num_simplices_created(), kSimplicesPerPoint * n);
}

TEST(QuickhullInsertionOrder, SimplexCountMeasuresTheBuild) {
  std::mt19937 rng(41);
  QuickhullWorkspace<double, 3> ws;
  // points on a sphere: every point a vertex, about 6 simplices per vertex
  const Eigen::Matrix3Xd s = sphere_points(3, 5000, rng);
  ws.compute(s);
  EXPECT_GE(ws.num_simplices_created(), 4 * 5000);
  EXPECT_LE(ws.num_simplices_created(), 8 * 5000);
  // a cone (one rim and an apex): each rim point replaces one side triangle by three
  Eigen::Matrix3Xd cone = cylinder(Rims::kRandom, 3001, 5);
  cone.row(2).setZero();
  cone.col(0) << 0, 0, 1;
  ws.compute(cone);
  EXPECT_EQ(ws.hull().num_facets(), 3001);
  EXPECT_LE(ws.num_simplices_created(), 4 * 3001);
  // a flat input: the subspace hull's simplices; a single point or none: no simplex
  Eigen::Matrix3Xd flat = cube_points(3, 500, rng);
  flat.row(2).setConstant(0.5);
  ws.compute(flat);
  ASSERT_EQ(ws.hull().status(), HullStatus::kLowerDimensional);
  EXPECT_GT(ws.num_simplices_created(), 0);
  ws.compute(Eigen::Matrix3Xd::Ones(3, 4));
  EXPECT_EQ(ws.num_simplices_created(), 0);
  ws.compute(Eigen::Matrix3Xd(3, 0));
  EXPECT_EQ(ws.num_simplices_created(), 0);
}

}  // namespace
}  // namespace test
}  // namespace graspkit
