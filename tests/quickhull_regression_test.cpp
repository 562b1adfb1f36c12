// Regression corpus of degenerate hull inputs (tests/data/hull_regression/*.txt): duplicates,
// coplanar and collinear points, cospherical sets, rank-deficient sets, the two-hard-finger
// rank-5 wrench set, the Dex-Net two-soft-finger set, extreme scales. Each file states the
// expected status and affine rank (and, where known in closed form, facet/vertex counts and
// the force-closure verdict); every full-dimensional hull is run through the checker.

#include <dirent.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <iterator>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "graspkit/geometry/quickhull.hpp"
#include "support/hull_checker.hpp"
#include "support/hull_compare.hpp"
#include "support/quickhull_diff.hpp"

namespace graspkit {
namespace test {
namespace {

struct RegressionCase {
  std::string name;
  std::string description;
  std::string status;
  int rank = -1;
  int facets = -1;
  int vertices = -1;
  int force_closure = -1;  // -1 unknown, 0 no, 1 yes
  Eigen::MatrixXd points;
};

std::string data_dir() { return std::string(GRASPKIT_TEST_DATA_DIR) + "/hull_regression"; }

RegressionCase load_case(const std::string& file) {
  RegressionCase c;
  c.name = file.substr(0, file.size() - 4);
  std::ifstream in(data_dir() + "/" + file);
  std::string line;
  int dim = 0;
  int n = 0;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    if (line[0] == '#') {
      c.description = line.substr(std::min<std::size_t>(2, line.size()));
      continue;
    }
    std::istringstream ls(line);
    std::string key;
    ls >> key;
    if (key == "dim") ls >> dim;
    if (key == "points") ls >> n;
    if (key == "status") ls >> c.status;
    if (key == "rank") ls >> c.rank;
    if (key == "facets") ls >> c.facets;
    if (key == "vertices") ls >> c.vertices;
    if (key == "force_closure") {
      std::string v;
      ls >> v;
      c.force_closure = v == "yes" ? 1 : 0;
    }
    if (key == "data") break;
  }
  c.points.resize(dim, n);
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < dim; ++i) in >> c.points(i, j);
  }
  if (!in) c.status = "unreadable";
  return c;
}

std::vector<std::string> case_files() {
  std::vector<std::string> files;
  if (DIR* d = opendir(data_dir().c_str())) {
    while (dirent* e = readdir(d)) {
      const std::string f = e->d_name;
      if (f.size() > 4 && f.substr(f.size() - 4) == ".txt") files.push_back(f);
    }
    closedir(d);
  }
  std::sort(files.begin(), files.end());
  return files;
}

const char* status_name(HullStatus s) {
  switch (s) {
    case HullStatus::kOk:
      return "ok";
    case HullStatus::kLowerDimensional:
      return "lower_dimensional";
    case HullStatus::kTooFewPoints:
      return "too_few_points";
    case HullStatus::kEmpty:
      return "empty";
  }
  return "?";
}

template <typename Scalar>
void check_case(const RegressionCase& c) {
  const std::string what = c.name + " (" + c.description + ")";
  const Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic> p = c.points.cast<Scalar>();
  const Eigen::MatrixXd pd = p.template cast<double>();
  const auto hull = quickhull<Scalar, Eigen::Dynamic>(p);
  EXPECT_EQ(status_name(hull.status()), c.status) << what;
  EXPECT_EQ(hull.affine_rank(), c.rank) << what;
  EXPECT_EQ(hull.dimension(), static_cast<int>(c.points.rows())) << what;
  const std::vector<int> rep = detail::duplicate_representatives(pd);
  if (hull.status() == HullStatus::kOk) {
    EXPECT_TRUE(check_hull_object(pd, hull, checker_options_for(pd, hull))) << what;
    if (c.facets >= 0) {
      EXPECT_EQ(hull.num_facets(), c.facets) << what;
    }
    if (c.force_closure >= 0) {
      EXPECT_EQ(hull.min_offset() > 100 * hull.tolerance(), c.force_closure == 1)
          << what << ": min offset " << hull.min_offset();
    }
  }
  if (c.vertices >= 0) {
    EXPECT_EQ(static_cast<int>(detail::canonical(hull.vertices(), rep).size()), c.vertices) << what;
  }
}

TEST(QuickhullRegression, CorpusIsPresent) {
  const auto files = case_files();
  EXPECT_GE(files.size(), 15u) << "no regression data in " << data_dir();
  for (const auto& f : files) {
    const RegressionCase c = load_case(f);
    EXPECT_NE(c.status, "unreadable") << f;
    EXPECT_GT(c.points.cols(), 0) << f;
    EXPECT_GE(c.rank, 0) << f;
  }
}

// near_coplanar_1e-11_5d was bug B4 (facets spanning only a 3-flat).
TEST(QuickhullRegression, EveryCaseDouble) {
  for (const auto& f : case_files()) check_case<double>(load_case(f));
}

TEST(QuickhullRegression, EveryCaseFloat) {
  for (const auto& f : case_files()) {
    const RegressionCase c = load_case(f);
    if (c.name.find("1e-6") != std::string::npos) continue;  // below float resolution of shape
    check_case<float>(c);
  }
}

TEST(QuickhullRegression, DexNetEpsilonMatchesQhull) {
  const RegressionCase c = load_case("dexnet_two_soft_fingers.txt");
  const auto hull = quickhull<double, 6>(c.points);
  const auto q = qhull_origin_margin(c.points);
  ASSERT_TRUE(q.has_value());
  EXPECT_NEAR(hull.min_offset(), *q, 1e-12);
}

TEST(QuickhullRegression, RankFiveSubspaceHull) {
  const RegressionCase c = load_case("two_hard_fingers_rank5.txt");
  expect_lower_dimensional<double, 6>(c.points, 5, c.name);
}

// Largest shortfall, over the 26 directions of {-1, 0, 1}^3 \ {0}, of the hull vertices' support
// against the input's: max_j u·x_j − max_{v ∈ vertices} u·x_v ≥ 0 (0 for a true hull).
double max_support_gap(const Eigen::Matrix3Xd& P, const std::vector<int>& vertices) {
  double gap = 0;
  for (int a = -1; a <= 1; ++a)
    for (int b = -1; b <= 1; ++b)
      for (int c = -1; c <= 1; ++c) {
        if (a == 0 && b == 0 && c == 0) continue;
        const Eigen::Vector3d u = Eigen::Vector3d(a, b, c).normalized();
        double hv = -1e300;
        for (const int v : vertices) hv = std::max(hv, u.dot(P.col(v)));
        gap = std::max(gap, (u.transpose() * P).maxCoeff() - hv);
      }
  return gap;
}

// A true hull of P: nothing skipped, every point within tol of every facet plane, and not a
// collapsed "hull" that contains the points only through wrong planes (bug B8): at least the
// cube's 6 facets, in every direction the vertices reach as far as the input does, and the
// volume of a hull inside [-1, 1]^3 that holds the surface points. Of the hull checker's
// structure rules, the two the region-growing merge of an exact 3-D hull guarantees
// (docs/quickhull.md, "Exact 3-D construction"): every facet's vertices within tol of its plane,
// and adjacent facets not coplanar (each has a vertex deeper than tol/2 below the other's
// plane). The checker's ridge rule fails at a few notch vertices per hull (bug B9,
// docs/known_hull_bugs.md).
void expect_true_hull(const Eigen::Matrix3Xd& P, const QuickhullWorkspace<double, 3>& ws,
                      const ConvexHull<double, 3>& hull, const std::string& what) {
  ASSERT_EQ(hull.status(), HullStatus::kOk) << what;
  EXPECT_EQ(ws.num_skipped_points(), 0) << what;
  EXPECT_GE(hull.num_facets(), 6) << what;
  EXPECT_LE(max_support_gap(P, hull.vertices()), 2 * hull.tolerance()) << what;
  EXPECT_LE(detail::hull_max_excess(hull.normals(), hull.offsets(), P), hull.tolerance()) << what;
  EXPECT_GT(hull.volume(), 7.98) << what;
  EXPECT_LE(hull.volume(), 8.0) << what;
  const double tol = hull.tolerance();
  const auto depth = [&](int f, int v) {  // how far vertex v lies below facet f's plane
    return hull.offsets()(f) - hull.normals().col(f).dot(P.col(v));
  };
  int off_plane = 0, coplanar = 0;
  for (int f = 0; f < hull.num_facets(); ++f) {
    for (const int v : hull.facet_vertices()[f]) off_plane += std::abs(depth(f, v)) > tol ? 1 : 0;
    for (const int g : hull.facet_neighbors()[f]) {
      double below_g = 0, below_f = 0;
      for (const int v : hull.facet_vertices()[g]) below_g = std::max(below_g, depth(f, v));
      for (const int v : hull.facet_vertices()[f]) below_f = std::max(below_f, depth(g, v));
      coplanar += below_g <= tol / 2 || below_f <= tol / 2 ? 1 : 0;
    }
  }
  EXPECT_EQ(off_plane, 0) << what << ": facet vertices more than tol off their plane";
  EXPECT_EQ(coplanar, 0) << what << ": adjacent facets coplanar within tol/2";
}

// Points on the surface of the cube [-1, 1]^3 (corners excluded) with Gaussian noise of
// 1-3 tolerances (tol ≈ 3e-14 here): near-coplanar clusters at the scale of the thick facets.
// The session-4 engine left points 6-15 tol outside at 2000 points (3e3 tol at 1e4, 2e11 tol
// and 168 skipped points at 1e5); the session-6 engine collapsed some 10^4-point builds into a
// flat tetrahedron (bug B8) and returned 0 facets at 10^5 points, seed 788. 3-D hulls are now
// built with exact orientation predicates (docs/quickhull.md, "Exact 3-D construction").
TEST(QuickhullRegression, NoisyCubeSurfaceContainsEveryPoint) {
  for (const double noise : {3e-14, 1e-13}) {
    std::mt19937 rng(7);
    const Eigen::Matrix3Xd P = noisy_cube_surface_points(2000, noise, rng);
    QuickhullWorkspace<double, 3> ws;
    expect_true_hull(P, ws, ws.compute(P), "noise " + std::to_string(noise));
  }
}

// Bug B8's reproducers: at 10^4 points seeds 2, 4, 17 collapsed and 13, 20 skipped ~1700 points.
TEST(QuickhullRegression, NoisyCubeSurface10kSeeds1To20) {
  QuickhullWorkspace<double, 3> ws;
  for (unsigned seed = 1; seed <= 20; ++seed) {
    std::mt19937 rng(seed);
    const Eigen::Matrix3Xd P = noisy_cube_surface_points(10000, 1e-13, rng);
    expect_true_hull(P, ws, ws.compute(P), "seed " + std::to_string(seed));
  }
}

// The benchmark input that returned 0 facets in session 6 (10^5 points, seed 788).
TEST(QuickhullRegression, NoisyCubeSurface100kSeed788) {
  std::mt19937 rng(788);
  const Eigen::Matrix3Xd P = noisy_cube_surface_points(100000, 1e-13, rng);
  QuickhullWorkspace<double, 3> ws;
  expect_true_hull(P, ws, ws.compute(P), "seed 788");
}

// Bug B10 (found in session 8): the cube surface [-1, 1]^d with noise 1e-13 (~3 tol) collapsed
// in 4-D like the 3-D one did (B8): from 1000 points on, the tolerance-based build kept one facet
// and skipped every point (status kOk, only num_skipped_points() told), and 2000 points of
// another stream took ~10 s. Since session 9 the tolerance-based build stops at its first
// merged insertion in 4-D and up and the exact construction takes over (docs/quickhull.md,
// "Exact construction in d dimensions"). A true hull: nothing skipped, every point within tol
// of every facet, every facet vertex within tol of its plane, the vertices reaching as far as
// the input along every coordinate direction, and Qhull's volume.
/// The checks above for P's hull with `options`.
void expect_true_hull_nd(const Eigen::MatrixXd& P, const QuickhullOptions<double>& options,
                         const std::string& what) {
  const int dim = static_cast<int>(P.rows());
  QuickhullWorkspace<double, Eigen::Dynamic> ws;
  const auto& hull = ws.compute(P, options);
  ASSERT_EQ(hull.status(), HullStatus::kOk) << what;
  EXPECT_EQ(ws.num_skipped_points(), 0) << what;
  EXPECT_GE(hull.num_facets(), 2 * dim) << what;
  const double tol = hull.tolerance();
  EXPECT_LE(detail::hull_max_excess(hull.normals(), hull.offsets(), P), tol) << what;
  int off_plane = 0;
  for (int f = 0; f < hull.num_facets(); ++f)
    for (const int v : hull.facet_vertices()[f])
      off_plane += std::abs(hull.normals().col(f).dot(P.col(v)) - hull.offsets()(f)) > tol;
  EXPECT_EQ(off_plane, 0) << what << ": facet vertices more than tol off their plane";
  // structure (session 10, docs/quickhull.md steps 6, 6b and 7): every facet's vertices span its
  // hyperplane, and neighbours share at least d - 1 vertices. Before, step 5 left facets with
  // 2 or 3 vertices (4-D) and neighbours sharing none on these inputs.
  int thin = 0, loose = 0;
  for (int f = 0; f < hull.num_facets(); ++f) {
    const auto& fv = hull.facet_vertices()[f];
    Eigen::MatrixXd c(dim, static_cast<Eigen::Index>(fv.size()));
    for (std::size_t k = 0; k < fv.size(); ++k) c.col(static_cast<Eigen::Index>(k)) = P.col(fv[k]);
    c.colwise() -= c.rowwise().mean().eval();
    const Eigen::VectorXd sv = Eigen::JacobiSVD<Eigen::MatrixXd>(c).singularValues();
    thin += static_cast<int>(fv.size()) < dim || !(sv(dim - 2) > tol) ? 1 : 0;
    for (const int g : hull.facet_neighbors()[f]) {
      const auto& gv = hull.facet_vertices()[g];
      std::vector<int> common;
      std::set_intersection(fv.begin(), fv.end(), gv.begin(), gv.end(), std::back_inserter(common));
      loose += static_cast<int>(common.size()) < dim - 1 ? 1 : 0;
    }
  }
  EXPECT_EQ(thin, 0) << what << ": facets whose vertices do not span a hyperplane";
  EXPECT_EQ(loose, 0) << what << ": neighbours sharing fewer than d - 1 vertices";
  for (int i = 0; i < dim; ++i) {
    double lo = 1e300, hi = -1e300;
    for (const int v : hull.vertices()) {
      lo = std::min(lo, P(i, v));
      hi = std::max(hi, P(i, v));
    }
    EXPECT_LE(P.row(i).maxCoeff() - hi, 2 * tol) << what << ", axis " << i;
    EXPECT_LE(lo - P.row(i).minCoeff(), 2 * tol) << what << ", axis " << i;
  }
  const QhullHull q = qhull_hull(P);
  ASSERT_TRUE(q.ok()) << what << ": " << q.message;
  EXPECT_NEAR(hull.volume(), q.volume, 1e-9 * q.volume) << what;
  EXPECT_LE(hull.volume(), std::pow(2.0, dim)) << what;
}

TEST(QuickhullRegression, NoisyCubeSurfaces4DTo6D) {
  struct Case {
    int dim, n;
    unsigned seed;
    bool exact;
  };
  // 6-D, 120 points: the tolerance-based build completes there; its volume was 1.7e-5
  // (relative) too large before session 9 (bug B11: folds missed, cones counted twice)
  for (const Case c : {Case{4, 1000, 3, false}, Case{4, 2000, 4, false}, Case{5, 300, 3, false},
                       Case{6, 120, 3, false}, Case{6, 120, 3, true}}) {
    std::mt19937 rng(c.seed);
    QuickhullOptions<double> o;
    o.exact_construction = c.exact;
    expect_true_hull_nd(near_coplanar_points(c.dim, c.n, rng, 1e-13), o,
                        std::to_string(c.dim) + "-D, " + std::to_string(c.n) + " points" +
                            (c.exact ? ", exact" : ""));
  }
}

}  // namespace
}  // namespace test
}  // namespace graspkit
