// CGAL (exact GMP rationals) as a second oracle for graspkit::quickhull on degenerate sets
// where a floating-point oracle can itself be wrong: CGAL::Convex_hull_d with the
// Cartesian_d<Gmpq> kernel on the (exactly representable) rounded input. Compared: exact affine
// rank, exact extreme vertices, exact distinct facet hyperplanes (for exactly coplanar sets),
// the origin's exact position (inside / boundary / outside) and ε, and containment both ways.
// Few small sets: exact d-D hulls cost tens of milliseconds each.

// CGAL first: libqhull_r (pulled in by the support headers) defines macros such as True/False.
// Convex_hull_d is deprecated in favour of the Triangulation package but is the exact d-D hull.
#define CGAL_NO_DEPRECATION_WARNINGS 1
#include <CGAL/Cartesian_d.h>
#include <CGAL/Convex_hull_d.h>
#include <CGAL/Gmpq.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "graspkit/geometry/quickhull.hpp"
#include "support/hull_checker.hpp"
#include "support/point_sets.hpp"
#include "support/quickhull_diff.hpp"

namespace graspkit {
namespace test {
namespace {

using FT = CGAL::Gmpq;
using Kernel = CGAL::Cartesian_d<FT>;
using Hull = CGAL::Convex_hull_d<Kernel>;
using PointD = Kernel::Point_d;

/// Exact facts about the hull of a point set.
struct ExactHull {
  int rank = -1;                              ///< affine dimension
  std::vector<int> extreme;                   ///< sorted input indices (first copy)
  std::vector<std::vector<FT>> planes;        ///< distinct facet planes c·x + c_d ≤ 0, scaled
  std::vector<Eigen::VectorXd> unit_normals;  ///< per plane, double
  std::vector<double> unit_offsets;           ///< per plane: n·x ≤ b
  int origin_side = 0;                        ///< +1 strictly inside, 0 boundary, −1 outside
  double epsilon = 0;                         ///< min_f b_f (double from exact planes)
};

/// Rank of a set of exact vectors by Gaussian elimination over Q.
int exact_rank(std::vector<std::vector<FT>> rows) {
  int rank = 0;
  const std::size_t cols = rows.empty() ? 0 : rows[0].size();
  for (std::size_t c = 0; c < cols && rank < static_cast<int>(rows.size()); ++c) {
    std::size_t piv = static_cast<std::size_t>(rank);
    while (piv < rows.size() && rows[piv][c] == 0) ++piv;
    if (piv == rows.size()) continue;
    std::swap(rows[piv], rows[static_cast<std::size_t>(rank)]);
    const auto& p = rows[static_cast<std::size_t>(rank)];
    for (std::size_t r = static_cast<std::size_t>(rank) + 1; r < rows.size(); ++r) {
      if (rows[r][c] == 0) continue;
      const FT f = rows[r][c] / p[c];
      for (std::size_t k = c; k < cols; ++k) rows[r][k] -= f * p[k];
    }
    ++rank;
  }
  return rank;
}

ExactHull exact_hull(const Eigen::MatrixXd& points) {
  const int d = static_cast<int>(points.rows());
  const int n = static_cast<int>(points.cols());
  ExactHull out;
  Hull hull(d);
  std::map<std::vector<double>, int> index_of;
  for (int j = 0; j < n; ++j) {
    std::vector<double> x(points.col(j).data(), points.col(j).data() + d);
    index_of.emplace(x, j);  // first copy wins
    std::vector<FT> c(x.begin(), x.end());
    hull.insert(PointD(d, c.begin(), c.end()));
  }
  out.rank = hull.current_dimension();
  if (out.rank < d) return out;
  // distinct planes, normalised so that the largest |coefficient| of the normal is 1
  std::map<std::vector<FT>, std::set<int>> plane_vertices;
  for (auto f = hull.facets_begin(); f != hull.facets_end(); ++f) {
    const auto h = hull.hyperplane_supporting(f);
    std::vector<FT> c(static_cast<std::size_t>(d + 1));
    FT m = 0;
    for (int i = 0; i < d; ++i) {
      c[i] = h.coefficient(i);
      const FT a = c[i] < 0 ? FT(-c[i]) : c[i];
      if (a > m) m = a;
    }
    c[d] = h.coefficient(d);
    for (auto& v : c) v /= m;
    auto& verts = plane_vertices[c];
    for (int i = 0; i < d; ++i) {
      const auto p = hull.point_of_facet(f, i);
      std::vector<double> x(static_cast<std::size_t>(d));
      for (int k = 0; k < d; ++k) x[k] = CGAL::to_double(p.cartesian(k));
      verts.insert(index_of.at(x));
    }
  }
  out.origin_side = 1;
  out.epsilon = HUGE_VAL;
  std::map<int, std::vector<std::vector<FT>>> normals_at_vertex;
  for (const auto& [c, verts] : plane_vertices) {
    out.planes.push_back(c);
    Eigen::VectorXd nrm(d);
    for (int i = 0; i < d; ++i) nrm(i) = CGAL::to_double(c[i]);
    const double len = nrm.norm();
    out.unit_normals.push_back(nrm / len);
    out.unit_offsets.push_back(-CGAL::to_double(c[d]) / len);
    out.epsilon = std::min(out.epsilon, out.unit_offsets.back());
    // value at the origin is c_d: < 0 inside (CGAL orients the interior to the negative side)
    if (c[d] == 0) out.origin_side = std::min(out.origin_side, 0);
    if (c[d] > 0) out.origin_side = -1;
    for (int v : verts) normals_at_vertex[v].push_back(std::vector<FT>(c.begin(), c.end() - 1));
  }
  for (auto& [v, normals] : normals_at_vertex) {
    if (exact_rank(normals) == d) out.extreme.push_back(v);
  }
  return out;
}

/// graspkit's double hull against the exact hull of the same points.
void expect_matches_exact(const Eigen::MatrixXd& p, const std::string& what,
                          bool exactly_coplanar) {
  const ExactHull ex = exact_hull(p);
  const auto hull = quickhull<double, Eigen::Dynamic>(p);
  const int d = static_cast<int>(p.rows());
  ASSERT_EQ(hull.affine_rank(), ex.rank) << what;
  if (ex.rank < d) {
    EXPECT_EQ(hull.status(), HullStatus::kLowerDimensional) << what;
    return;
  }
  ASSERT_EQ(hull.status(), HullStatus::kOk) << what;
  EXPECT_TRUE(check_hull_object(p, hull, checker_options_for(p, hull))) << what;
  const double tol = hull.tolerance();
  const std::vector<int> rep = detail::duplicate_representatives(p);
  const std::vector<int> gv = detail::canonical(hull.vertices(), rep);
  // ε and the origin's position
  EXPECT_NEAR(hull.min_offset(), ex.epsilon, 4 * tol) << what;
  if (ex.origin_side > 0 && ex.epsilon > 4 * tol) {
    EXPECT_GT(hull.min_offset(), 0) << what;
  }
  if (ex.origin_side <= 0) {
    EXPECT_LE(hull.min_offset(), tol) << what;
  }
  // containment both ways: exact extreme vertices inside graspkit's hull, graspkit's facet
  // planes supporting the exact hull
  const Eigen::MatrixXd gn = hull.normals();
  const Eigen::VectorXd gb = hull.offsets();
  for (int v : ex.extreme) {
    const double e = ((gn.transpose() * p.col(v)) - gb).maxCoeff();
    EXPECT_LE(e, tol) << what << ": exact vertex " << v << " outside graspkit's hull";
    if (!std::binary_search(gv.begin(), gv.end(), v)) {
      EXPECT_GE(e, -tol) << what << ": exact vertex " << v << " missing and not within tol";
    }
  }
  for (int v : gv) {
    if (std::binary_search(ex.extreme.begin(), ex.extreme.end(), v)) continue;
    double worst = -HUGE_VAL;  // distance to the exact boundary (max over exact planes)
    for (std::size_t f = 0; f < ex.planes.size(); ++f) {
      worst = std::max(worst, ex.unit_normals[f].dot(p.col(v)) - ex.unit_offsets[f]);
    }
    EXPECT_GE(worst, -tol) << what << ": graspkit vertex " << v << " is not extreme";
  }
  if (exactly_coplanar) {
    EXPECT_EQ(gv, ex.extreme) << what;
    ASSERT_EQ(hull.num_facets(), static_cast<int>(ex.planes.size())) << what;
    for (std::size_t f = 0; f < ex.planes.size(); ++f) {
      bool found = false;
      for (int g = 0; g < hull.num_facets() && !found; ++g) {
        found = (gn.col(g) - ex.unit_normals[f]).norm() < 1e-12 &&
                std::fabs(gb(g) - ex.unit_offsets[f]) < 1e-12;
      }
      EXPECT_TRUE(found) << what << ": exact plane " << f
                         << " (n = " << ex.unit_normals[f].transpose()
                         << ", b = " << ex.unit_offsets[f] << ") not among graspkit's facets";
    }
  }
}

constexpr unsigned kSeed = 2718;

TEST(QuickhullVsCgal, ExactlyCoplanarSets) {
  std::mt19937 rng{kSeed};
  expect_matches_exact(grid_points(3, 4), "grid 4^3", true);
  expect_matches_exact(grid_points(4, 3), "grid 3^4", true);
  expect_matches_exact(cube_surface_points(3, 40, rng), "cube surface 3-D", true);
  expect_matches_exact(cube_surface_points(4, 40, rng), "cube surface 4-D", true);
  expect_matches_exact(cross_polytope_points(5), "cross polytope 5-D", true);
  expect_matches_exact(with_duplicates(cube_surface_points(3, 0, rng), 16, rng),
                       "duplicated cube corners", true);
}

/// The near-coplanar family (seeded, in generation order): cube corners plus 30 face points
/// with noise 1e-15, 1e-13, 1e-10 in 3-D and 4-D.
struct NearCoplanarCase {
  std::string what;
  double noise = 0;
  int dim = 0;
  Eigen::MatrixXd points;
};
std::vector<NearCoplanarCase> near_coplanar_cases() {
  std::mt19937 rng{kSeed + 1};
  std::vector<NearCoplanarCase> out;
  for (double noise : {1e-15, 1e-13, 1e-10}) {
    for (int d : {3, 4}) {
      const Eigen::MatrixXd p = cube_with_noisy_faces(d, 30, rng, noise);
      out.push_back({std::to_string(d) + "-D near-coplanar noise " + sci(noise), noise, d, p});
    }
  }
  return out;
}

// Was bug B4 (facets made of cube 2-faces, exact vertices outside by 2e-13). Its last case,
// 4-D with noise 1e-13 (3x the tolerance), kept "facets" of four cube corners spanning a 2-flat
// after step 5 dropped their face points, and two facets on one seed plane, until session 10
// (docs/quickhull.md steps 6 and 6b).
TEST(QuickhullVsCgal, NearCoplanarSets) {
  for (const auto& c : near_coplanar_cases()) expect_matches_exact(c.points, c.what, false);
}

// The exact construction in d dimensions (QuickhullEngine::build_exact, docs/quickhull.md): its
// simplicial hull is the exact hull, so the vertices of its simplices are CGAL's extreme points
// plus, possibly, points exactly on the exact boundary, on every 4-D near-coplanar set (the B4
// case included) and on exactly coplanar 4-D and 5-D sets. (The hull object's vertices() drop
// vertices whose incident normals span R^d only within tol, step 5.) Merged
// (QuickhullOptions::exact_construction), every exact vertex lies within tol of the hull and ε is
// CGAL's within 4 tol.
TEST(QuickhullVsCgal, ExactConstructionGivesTheExactVertices) {
  std::vector<std::pair<std::string, Eigen::MatrixXd>> sets;
  for (const auto& c : near_coplanar_cases())
    if (c.dim == 4) sets.emplace_back(c.what, c.points);
  std::mt19937 rng{kSeed + 4};
  sets.emplace_back("cube surface 4-D", cube_surface_points(4, 40, rng));
  sets.emplace_back("cross polytope 5-D", cross_polytope_points(5));
  sets.emplace_back("4-D noise 1e-13, no corners", near_coplanar_points(4, 60, rng, 1e-13));
  for (const auto& [what, p] : sets) {
    const ExactHull ex = exact_hull(p);
    const int d = static_cast<int>(p.rows());
    ASSERT_EQ(ex.rank, d) << what;
    graspkit::detail::QuickhullEngine<Eigen::Dynamic> e;
    e.load(p);
    ASSERT_EQ(e.compute_rank(1e-13), d) << what;
    ASSERT_TRUE(e.build_exact(1e-13)) << what;
    std::vector<int> verts;
    for (int f = 0; f < e.facet_capacity(); ++f)
      if (e.alive(f)) verts.insert(verts.end(), e.fverts(f), e.fverts(f) + d);
    std::sort(verts.begin(), verts.end());
    verts.erase(std::unique(verts.begin(), verts.end()), verts.end());
    const std::vector<int> rep = detail::duplicate_representatives(p);
    const std::vector<int> gv = detail::canonical(verts, rep);
    // every extreme point is a vertex; a vertex that is not extreme lies exactly on the exact
    // hull's boundary (a point inserted while outside, later left in a face's relative
    // interior, e.g. a face point without noise), which merging drops
    for (const int v : ex.extreme)
      EXPECT_TRUE(std::binary_search(gv.begin(), gv.end(), v)) << what << ": extreme " << v;
    for (const int v : gv) {
      if (std::binary_search(ex.extreme.begin(), ex.extreme.end(), v)) continue;
      bool on_boundary = false;
      for (const auto& c : ex.planes) {
        FT value = c[static_cast<std::size_t>(d)];
        for (int i = 0; i < d; ++i) value += c[static_cast<std::size_t>(i)] * FT(p(i, v));
        on_boundary |= value == 0;
      }
      EXPECT_TRUE(on_boundary) << what << ": vertex " << v
                               << " is neither extreme nor on the boundary";
    }
    QuickhullOptions<double> merged;
    merged.exact_construction = true;
    const auto m = quickhull<double, Eigen::Dynamic>(p, merged);
    ASSERT_EQ(m.status(), HullStatus::kOk) << what;
    const double tol = m.tolerance();
    for (const int v : ex.extreme)
      EXPECT_LE(((m.normals().transpose() * p.col(v)) - m.offsets()).maxCoeff(), tol)
          << what << ": exact vertex " << v << " outside";
    EXPECT_NEAR(m.min_offset(), ex.epsilon, 4 * tol) << what;
  }
}

TEST(QuickhullVsCgal, RankDeficientSetsExactRank) {
  std::mt19937 rng{kSeed + 2};
  expect_matches_exact(two_hard_finger_rank5(), "two hard fingers", false);
  // an exactly planar 3-D set: z = 0
  Eigen::MatrixXd p = cube_points(3, 20, rng);
  p.row(2).setZero();
  expect_matches_exact(p, "planar 3-D", false);
}

TEST(QuickhullVsCgal, GraspWrenchSets) {
  expect_matches_exact(dexnet_two_soft_fingers(), "Dex-Net two soft fingers", false);
  expect_matches_exact(equator_grasp(3), "equator k=3", false);
  std::mt19937 rng{kSeed + 3};
  TestWrenchParams w;
  w.soft = true;
  w.torque_length = 0.05;
  w.num_edges = 4;
  const auto cs = box_contacts(3, rng, Eigen::Vector3d(0.03, 0.02, 0.05));
  expect_matches_exact(grasp_wrench_set(cs, w), "3 soft contacts on a box, 4 edges", false);
}

}  // namespace
}  // namespace test
}  // namespace graspkit
