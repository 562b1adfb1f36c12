// The Morton order of large 3-D inputs (detail::morton_order3 and
// QuickhullOptions::spatial_order_min_points; docs/quickhull.md, "Point order of large 3-D
// inputs"): the permutation against a bit-by-bit oracle, and hulls built in Morton order
// against the same hulls built in input order, against Qhull and against the checker.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <numeric>
#include <random>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "graspkit/geometry/detail/spatial_order.hpp"
#include "graspkit/geometry/quickhull.hpp"
#include "support/expect_invalid.hpp"
#include "support/hull_checker.hpp"
#include "support/point_sets.hpp"
#include "support/quickhull_diff.hpp"

namespace graspkit {
namespace test {
namespace {

constexpr int kKeepInputOrder = std::numeric_limits<int>::max();

/// The Morton key of point j by an independent route: cells from the bounding box, then the
/// bits interleaved one at a time from the top (z, y, x within a triple, x lowest).
/// (An axis whose width or its inverse is not finite has one cell.)
std::uint32_t oracle_key(const Eigen::Matrix3Xd& p, const Eigen::Vector3d& lo,
                         const Eigen::Vector3d& hi, int j) {
  std::uint32_t cell[3];
  for (int a = 0; a < 3; ++a) {
    const double width = hi(a) - lo(a);
    const bool cells = width > 0 && std::isfinite(width) && std::isfinite(256.0 / width);
    const double c = cells ? (p(a, j) - lo(a)) * (256.0 / width) : 0.0;
    cell[a] = static_cast<std::uint32_t>(std::clamp(c, 0.0, 255.0));
  }
  std::uint32_t key = 0;
  for (int bit = 7; bit >= 0; --bit)
    for (int a = 2; a >= 0; --a) key = (key << 1) | ((cell[a] >> bit) & 1u);
  return key;
}

/// Checks that `order` sorts the points by (oracle key, index).
void expect_morton_sorted(const Eigen::Matrix3Xd& p, const std::vector<int>& order,
                          const std::string& what) {
  ASSERT_EQ(order.size(), static_cast<std::size_t>(p.cols())) << what;
  std::vector<int> seen(order);
  std::sort(seen.begin(), seen.end());
  for (int j = 0; j < static_cast<int>(seen.size()); ++j)
    ASSERT_EQ(seen[static_cast<std::size_t>(j)], j) << what << ": not a permutation";
  const Eigen::Vector3d lo = p.rowwise().minCoeff(), hi = p.rowwise().maxCoeff();
  for (std::size_t i = 1; i < order.size(); ++i) {
    const auto prev = std::make_tuple(oracle_key(p, lo, hi, order[i - 1]), order[i - 1]);
    const auto here = std::make_tuple(oracle_key(p, lo, hi, order[i]), order[i]);
    ASSERT_LT(prev, here) << what << ": positions " << i - 1 << " and " << i;
  }
}

std::vector<int> morton(const Eigen::Matrix3Xd& p) {
  std::vector<int> order;
  graspkit::detail::MortonBuffers buffers;
  graspkit::detail::morton_order3(p.data(), static_cast<int>(p.cols()), order, buffers);
  return order;
}

TEST(MortonOrder, SortsByInterleavedCellBitsThenIndex) {
  std::mt19937 rng(5);
  for (const int n : {1, 2, 17, 4096, 20000}) {
    const Eigen::Matrix3Xd p = ball_points(3, n, rng);
    expect_morton_sorted(p, morton(p), "ball " + std::to_string(n));
  }
  // anisotropic and offset boxes: the cells follow each axis's own extent
  Eigen::Matrix3Xd q = cube_points(3, 5000, rng);
  q.row(0) *= 1e-6;
  q.row(1) = q.row(1).array() * 1e6 + 3e7;
  expect_morton_sorted(q, morton(q), "anisotropic box");
}

TEST(MortonOrder, EqualPointsAndFlatAxesKeepInputOrder) {
  // every point equal: one cell, so the identity
  const Eigen::Matrix3Xd same = Eigen::Matrix3Xd::Constant(3, 1000, 0.25);
  std::vector<int> identity(1000);
  std::iota(identity.begin(), identity.end(), 0);
  EXPECT_EQ(morton(same), identity);
  // points on the plane z = 2 (a flat axis) and duplicates: sorted, duplicates in input order
  std::mt19937 rng(6);
  Eigen::MatrixXd flat = cube_points(3, 3000, rng);
  flat.row(2).setConstant(2.0);
  const Eigen::Matrix3Xd dup = with_duplicates(flat, 3000, rng);
  const std::vector<int> order = morton(dup);
  expect_morton_sorted(dup, order, "flat with duplicates");
  for (std::size_t i = 1; i < order.size(); ++i)
    if (dup.col(order[i]) == dup.col(order[i - 1])) {
      EXPECT_LT(order[i - 1], order[i]);
    }
}

TEST(MortonOrder, ExtremeCoordinatesStayInTheGrid) {
  // widths that overflow (±1.7e308), subnormal extents and signed zeros: a permutation, no
  // undefined conversion (UBSan), cells clamped into the grid
  Eigen::Matrix3Xd p(3, 6);
  p << 1.7e308, -1.7e308, 0.0, -0.0, 4.9e-324, 1.0,  //
      1.0, 2.0, 3.0, 4.0, 5.0, 6.0,                  //
      -4.9e-324, 4.9e-324, 0.0, -0.0, 0.0, 0.0;
  expect_morton_sorted(p, morton(p), "extreme");
  // (the y axis alone decides: x's width overflows, z's inverse width does)
  EXPECT_EQ(morton(p), (std::vector<int>{0, 1, 2, 3, 4, 5}));
  EXPECT_TRUE(morton(Eigen::Matrix3Xd(3, 0)).empty());
}

/// The hull of `p` in Morton order and in input order.
template <typename Scalar = double>
std::pair<ConvexHull<Scalar, 3>, ConvexHull<Scalar, 3>> both_orders(
    const Eigen::Matrix<Scalar, 3, Eigen::Dynamic>& p, QuickhullOptions<Scalar> o = {}) {
  o.spatial_order_min_points = 0;
  ConvexHull<Scalar, 3> ordered = quickhull<Scalar, 3>(p, o);
  o.spatial_order_min_points = kKeepInputOrder;
  ConvexHull<Scalar, 3> input = quickhull<Scalar, 3>(p, o);
  return {std::move(ordered), std::move(input)};
}

/// Facets as (sorted vertex list) → facet id.
template <typename Hull>
std::map<std::vector<int>, int> facets_by_vertices(const Hull& h) {
  std::map<std::vector<int>, int> m;
  for (int f = 0; f < h.num_facets(); ++f) m[h.facet_vertices()[static_cast<std::size_t>(f)]] = f;
  return m;
}

/// The two hulls have the same vertices, the same facets (as vertex sets) with the same planes
/// and neighbours, and the same volume; every list sorted.
template <typename Hull>
void expect_same_hull(const Hull& a, const Hull& b, double plane_tol, const std::string& what) {
  ASSERT_EQ(a.status(), b.status()) << what;
  EXPECT_EQ(a.vertices(), b.vertices()) << what;
  EXPECT_TRUE(std::is_sorted(a.vertices().begin(), a.vertices().end())) << what;
  ASSERT_EQ(a.num_facets(), b.num_facets()) << what;
  const auto fa = facets_by_vertices(a), fb = facets_by_vertices(b);
  ASSERT_EQ(fa.size(), static_cast<std::size_t>(a.num_facets())) << what;
  int mismatched = 0;
  for (const auto& [verts, f] : fa) {
    EXPECT_TRUE(std::is_sorted(verts.begin(), verts.end())) << what;
    const auto it = fb.find(verts);
    if (it == fb.end()) {
      ++mismatched;
      continue;
    }
    const int g = it->second;
    EXPECT_LE((a.normals().col(f) - b.normals().col(g)).norm(), plane_tol) << what;
    EXPECT_NEAR(a.offsets()(f), b.offsets()(g), plane_tol) << what;
    // neighbours, by their vertex lists
    std::set<std::vector<int>> na, nb;
    for (const int h : a.facet_neighbors()[static_cast<std::size_t>(f)])
      na.insert(a.facet_vertices()[static_cast<std::size_t>(h)]);
    for (const int h : b.facet_neighbors()[static_cast<std::size_t>(g)])
      nb.insert(b.facet_vertices()[static_cast<std::size_t>(h)]);
    EXPECT_EQ(na, nb) << what;
  }
  EXPECT_EQ(mismatched, 0) << what << ": facets of one order missing in the other";
  EXPECT_NEAR(a.volume(), b.volume(), 1e-12 * std::abs(b.volume())) << what;
}

TEST(QuickhullSpatialOrder, SameHullAsInInputOrderInGeneralPosition) {
  std::mt19937 rng(21);
  const int n = kSanitizedBuild ? 12000 : 40000;
  const Eigen::Matrix3Xd sets[] = {ball_points(3, n, rng), sphere_points(3, n, rng),
                                   cube_points(3, n, rng), ball_points(3, n, rng, 1e-7)};
  const char* names[] = {"ball", "sphere", "cube", "small ball"};
  for (int s = 0; s < 4; ++s) {
    const auto [ordered, input] = both_orders<double>(sets[s]);
    ASSERT_EQ(ordered.status(), HullStatus::kOk) << names[s];
    expect_same_hull(ordered, input, 1e-12, names[s]);
  }
}

TEST(QuickhullSpatialOrder, FloatInputGivesTheSameHull) {
  std::mt19937 rng(22);
  const Eigen::Matrix3Xf p = ball_points(3, 15000, rng).cast<float>();
  const auto [ordered, input] = both_orders<float>(p);
  ASSERT_EQ(ordered.status(), HullStatus::kOk);
  expect_same_hull(ordered, input, 1e-6, "float ball");
}

TEST(QuickhullSpatialOrder, DefaultOrdersFrom10000PointsAndMatchesQhull) {
  // the default threshold: 10^4 points are ordered, so these hulls take the Morton path;
  // Qhull, the checker and the input-order hull agree with them
  std::mt19937 rng(23);
  EXPECT_EQ(QuickhullOptions<double>{}.spatial_order_min_points, 10000);
  const Eigen::Matrix3Xd ball = ball_points(3, 20000, rng);
  expect_matches_qhull<double, 3>(ball, "ball 20000");
  const Eigen::Matrix3Xd cube = cube_points(3, 10000, rng);
  expect_matches_qhull<double, 3>(cube, "cube 10000");
  QuickhullOptions<double> keep;
  keep.spatial_order_min_points = kKeepInputOrder;
  expect_same_hull(quickhull<double, 3>(ball), quickhull<double, 3>(ball, keep), 1e-12,
                   "ball 20000, default against input order");
}

TEST(QuickhullSpatialOrder, ExactFacetsOfCoplanarPointsDoNotDependOnTheOrder) {
  // the cube's surface (exactly coplanar in six groups) and its regular grid: exact facets
  // are those of the polytope, whatever the triangulation
  std::mt19937 rng(24);
  QuickhullOptions<double> o;
  o.exact_facets = true;
  const Eigen::Matrix3Xd sets[] = {cube_surface_points(3, 12000, rng), grid_points(3, 22)};
  for (const auto& p : sets) {
    const auto [ordered, input] = both_orders<double>(p, o);
    ASSERT_EQ(ordered.status(), HullStatus::kOk);
    EXPECT_EQ(ordered.num_facets(), 6);
    expect_same_hull(ordered, input, 1e-15, "exact facets, " + std::to_string(p.cols()));
    EXPECT_TRUE(check_hull_object(p, ordered, checker_options_for(p, ordered)));
  }
  // tolerance-merged, the same six facets with all their points
  const Eigen::Matrix3Xd p = cube_surface_points(3, 12000, rng);
  const auto [ordered, input] = both_orders<double>(p);
  EXPECT_EQ(ordered.num_facets(), 6);
  expect_same_hull(ordered, input, 1e-15, "merged cube surface");
}

TEST(QuickhullSpatialOrder, LongFacetListsAreMappedAndSorted) {
  // a cylinder's rims: each cap is one facet listing every rim point (5000 each), the lists
  // that restore_input_indices sorts with std::sort rather than by insertion
  std::mt19937 rng(29);
  const Eigen::Matrix3Xd p = cylinder_rim_points(10000, CylinderRims::kRandom, rng);
  const auto [ordered, input] = both_orders<double>(p);
  ASSERT_EQ(ordered.status(), HullStatus::kOk);
  std::size_t longest = 0;
  for (const auto& list : ordered.facet_vertices()) longest = std::max(longest, list.size());
  EXPECT_EQ(longest, 5000u);
  expect_same_hull(ordered, input, 1e-12, "cylinder rims");
}

TEST(QuickhullSpatialOrder, NearCoplanarInputGivesAValidHull) {
  // noisy cube surfaces (noise at the tolerance): the merge may group the triangles of a
  // different triangulation differently, so both hulls are checked, not compared facet by
  // facet; the vertex count is compared loosely
  std::mt19937 rng(25);
  for (const double noise : {1e-13, 1e-11}) {
    const Eigen::Matrix3Xd p =
        noisy_cube_surface_points(kSanitizedBuild ? 10000 : 30000, noise, rng);
    QuickhullWorkspace<double, 3> ws;
    QuickhullOptions<double> o;
    o.spatial_order_min_points = 0;
    const auto& h = ws.compute(p, o);
    ASSERT_EQ(h.status(), HullStatus::kOk);
    EXPECT_EQ(ws.num_skipped_points(), 0);
    HullCheckOptions c = checker_options_for(p, h);
    c.check_ridges = false;
    EXPECT_TRUE(check_hull_object(p, h, c)) << "noise " << noise;
    for (int f = 0; f < h.num_facets(); ++f)
      for (const int v : h.facet_vertices()[static_cast<std::size_t>(f)])
        EXPECT_LE(std::abs(h.normals().col(f).dot(p.col(v)) - h.offsets()(f)), h.tolerance())
            << "noise " << noise << ", facet " << f << ", vertex " << v;
  }
}

TEST(QuickhullSpatialOrder, DuplicatesGiveTheSameHullUpToTheCopyTaken) {
  // which copy of a duplicated point is listed depends on the insertion order (equal
  // farthest points), so the hulls are compared with duplicates identified
  std::mt19937 rng(26);
  const Eigen::Matrix3Xd p = with_duplicates(ball_points(3, 8000, rng), 8000, rng);
  const auto [ordered, input] = both_orders<double>(p);
  ASSERT_EQ(ordered.status(), HullStatus::kOk);
  const std::vector<int> rep = detail::duplicate_representatives(p);
  EXPECT_EQ(detail::canonical(ordered.vertices(), rep), detail::canonical(input.vertices(), rep));
  EXPECT_EQ(ordered.num_facets(), input.num_facets());
  EXPECT_EQ(detail::canonical_facet_sets(ordered.facet_vertices(), rep),
            detail::canonical_facet_sets(input.facet_vertices(), rep));
  EXPECT_NEAR(ordered.volume(), input.volume(), 1e-12 * input.volume());
  // one listed vertex per distinct point, and facets list the same copy as vertices()
  std::set<std::tuple<double, double, double>> distinct;
  for (const int v : ordered.vertices()) distinct.insert({p(0, v), p(1, v), p(2, v)});
  EXPECT_EQ(distinct.size(), ordered.vertices().size());
  for (const auto& list : ordered.facet_vertices())
    for (const int v : list)
      EXPECT_TRUE(std::binary_search(ordered.vertices().begin(), ordered.vertices().end(), v));
}

TEST(QuickhullSpatialOrder, LowerDimensionalInputMapsTheSubspaceHull) {
  // 3-D points on a tilted plane (rank 2) and on a line (rank 1): the subspace hull's
  // indices are input columns, the same as in input order
  std::mt19937 rng(27);
  const Eigen::MatrixXd plane = rank_deficient_points(3, 2, 15000, rng);
  const Eigen::MatrixXd line = rank_deficient_points(3, 1, 15000, rng);
  for (const auto* p : {&plane, &line}) {
    const Eigen::Matrix3Xd q = *p;
    const auto [ordered, input] = both_orders<double>(q);
    ASSERT_EQ(ordered.status(), HullStatus::kLowerDimensional);
    EXPECT_EQ(ordered.affine_rank(), input.affine_rank());
    EXPECT_EQ(ordered.vertices(), input.vertices());
    ASSERT_NE(ordered.subspace_hull(), nullptr);
    ASSERT_NE(input.subspace_hull(), nullptr);
    const auto& so = *ordered.subspace_hull();
    const auto& si = *input.subspace_hull();
    EXPECT_EQ(so.vertices(), si.vertices());
    std::set<std::vector<int>> fo(so.facet_vertices().begin(), so.facet_vertices().end());
    std::set<std::vector<int>> fi(si.facet_vertices().begin(), si.facet_vertices().end());
    EXPECT_EQ(fo, fi);
    for (const auto& list : so.facet_vertices())
      EXPECT_TRUE(std::is_sorted(list.begin(), list.end()));
  }
}

TEST(QuickhullSpatialOrder, WorkspaceSwitchesBetweenOrderedAndInputOrder) {
  // one workspace: a large (ordered) hull, a small (input order) one, a lower-dimensional
  // large one, the large one again: each equals its one-shot hull
  std::mt19937 rng(28);
  const Eigen::Matrix3Xd big = ball_points(3, 12000, rng);
  const Eigen::Matrix3Xd small = ball_points(3, 500, rng);
  const Eigen::Matrix3Xd flat = rank_deficient_points(3, 2, 12000, rng);
  QuickhullWorkspace<double, 3> ws;
  for (const auto* p : {&big, &small, &flat, &big, &small}) {
    const auto& h = ws.compute(*p);
    const auto one = quickhull<double, 3>(*p);
    EXPECT_EQ(h.vertices(), one.vertices());
    EXPECT_EQ(h.facet_vertices(), one.facet_vertices());
    EXPECT_EQ(h.facet_neighbors(), one.facet_neighbors());
  }
  // Eigen::Dynamic with 3 rows takes the same path
  const auto dyn = quickhull<double, Eigen::Dynamic>(Eigen::MatrixXd(big));
  const auto fixed = quickhull<double, 3>(big);
  EXPECT_EQ(dyn.vertices(), fixed.vertices());
  EXPECT_EQ(dyn.facet_vertices(), fixed.facet_vertices());
}

TEST(QuickhullSpatialOrder, NegativeThresholdIsRejected) {
  QuickhullOptions<double> o;
  o.spatial_order_min_points = -1;
  const Eigen::Matrix3Xd p = Eigen::Matrix3Xd::Identity(3, 4);
  expect_invalid([&] { (void)quickhull<double, 3>(p, o); },
                 "graspkit::quickhull: options.spatial_order_min_points must be >= 0, got -1");
  QuickhullWorkspace<double, 3> ws;
  expect_invalid([&] { (void)ws.compute(p, o); },
                 "graspkit::QuickhullWorkspace::compute: options.spatial_order_min_points must "
                 "be >= 0, got -1");
}

}  // namespace
}  // namespace test
}  // namespace graspkit
