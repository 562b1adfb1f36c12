// Tests of the verification support code: the Qhull oracle wrapper, the independent hull
// checker (accepts Qhull's hulls, catches broken ones), the Eigen comparison helper and the
// point-set generators.

#include "support/hull_checker.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "support/eigen_compare.hpp"
#include "support/point_sets.hpp"
#include "support/qhull_oracle.hpp"

namespace graspkit {
namespace test {
namespace {

using ::testing::HasSubstr;
constexpr unsigned kSeed = 20240613;

::testing::AssertionResult check_qhull(const Eigen::MatrixXd& p, const QhullHull& h,
                                       HullCheckOptions opt = {}) {
  if (!h.ok()) return ::testing::AssertionFailure() << "qhull failed: " << h.message;
  return check_hull(p, h.normals, h.offsets, h.facet_vertices, h.facet_neighbors, h.vertices, opt);
}

HullCheckOptions tol_for(const Eigen::MatrixXd& p) {
  HullCheckOptions opt;
  opt.tolerance = default_check_tolerance(p, 2.220446049250313e-16);
  return opt;
}

// ---------------------------------------------------------------------------------- oracle

TEST(QhullOracle, UnitCubeFacetsVolumeAndMargin) {
  Eigen::MatrixXd p = grid_points(3, 2);  // 8 corners of [-1,1]^3
  p.conservativeResize(3, 9);
  p.col(8).setZero();  // interior point, not a vertex
  const QhullHull h = qhull_hull(p);
  ASSERT_TRUE(h.ok()) << h.message;
  EXPECT_EQ(h.num_facets(), 6);  // merged squares, not 12 triangles
  EXPECT_EQ(h.vertices, (std::vector<int>{0, 1, 2, 3, 4, 5, 6, 7}));
  EXPECT_NEAR(h.volume, 8.0, 1e-12);
  EXPECT_NEAR(h.area, 24.0, 1e-12);
  for (int f = 0; f < 6; ++f) {
    EXPECT_NEAR(h.offsets(f), 1.0, 1e-12);
    EXPECT_NEAR(h.normals.col(f).cwiseAbs().maxCoeff(), 1.0, 1e-12);
    EXPECT_EQ(h.facet_vertices[f].size(), 4u);
    EXPECT_EQ(h.facet_neighbors[f].size(), 4u);
  }
  EXPECT_NEAR(h.origin_margin(), 1.0, 1e-12);
  const auto m = qhull_origin_margin(p);
  ASSERT_TRUE(m.has_value());
  EXPECT_NEAR(*m, 1.0, 1e-12);
}

TEST(QhullOracle, TriangulatedVariantKeepsPlanes) {
  const Eigen::MatrixXd p = grid_points(3, 2);
  QhullOptions o;
  o.triangulate = true;
  const QhullHull h = qhull_hull(p, o);
  ASSERT_TRUE(h.ok()) << h.message;
  EXPECT_EQ(h.num_facets(), 12);
  EXPECT_NEAR(h.volume, 8.0, 1e-12);
  for (int f = 0; f < h.num_facets(); ++f) EXPECT_NEAR(h.offsets(f), 1.0, 1e-12);
  EXPECT_THAT(h.command, HasSubstr("Qt"));
}

TEST(QhullOracle, FlatSimplexIsAStatusWithTheQhNumber) {
  const Eigen::MatrixXd w = two_hard_finger_rank5();
  const QhullHull h = qhull_hull(w);
  EXPECT_EQ(h.status, QhullStatus::kFlatSimplex);
  EXPECT_EQ(h.exit_code, qh_ERRsingular);
  EXPECT_EQ(h.error_id, 6154);
  EXPECT_THAT(h.message, HasSubstr("flat"));
  EXPECT_EQ(h.num_facets(), 0);
  EXPECT_FALSE(qhull_origin_margin(w).has_value());
}

TEST(QhullOracle, TooFewPointsIsAnError) {
  const Eigen::MatrixXd p = Eigen::MatrixXd::Identity(3, 3);
  const QhullHull h = qhull_hull(p);
  EXPECT_FALSE(h.ok());
  EXPECT_NE(h.status, QhullStatus::kOk);
  EXPECT_STRNE(to_string(h.status), "kOk");
}

TEST(QhullOracle, FloatInputAndQuietMode) {
  std::mt19937 rng{kSeed};
  const Eigen::MatrixXd p = ball_points(4, 60, rng);
  const Eigen::MatrixXf pf = p.cast<float>();
  QhullOptions quiet;
  quiet.capture_messages = false;
  const QhullHull h = qhull_hull(pf, quiet);
  ASSERT_TRUE(h.ok());
  EXPECT_TRUE(h.message.empty());
  const QhullHull hd = qhull_hull(pf.cast<double>().eval());
  EXPECT_EQ(h.vertices, hd.vertices);
  EXPECT_NEAR(h.volume, hd.volume, 1e-12);
}

TEST(QhullOracle, CrossPolytopeVolume) {
  // Volume of the d-dimensional cross-polytope is 2^d / d!.
  double fact = 1;
  for (int d = 2; d <= 6; ++d) {
    fact *= d;
    const QhullHull h = qhull_hull(cross_polytope_points(d));
    ASSERT_TRUE(h.ok()) << "d = " << d << ": " << h.message;
    EXPECT_NEAR(h.volume, std::pow(2.0, d) / fact, 1e-12) << "d = " << d;
    EXPECT_EQ(h.num_facets(), 1 << d) << "d = " << d;
    EXPECT_EQ(static_cast<int>(h.vertices.size()), 2 * d);
    EXPECT_NEAR(h.origin_margin(), 1.0 / std::sqrt(static_cast<double>(d)), 1e-12);
  }
}

// --------------------------------------------------------------- checker accepts Qhull

TEST(HullChecker, AcceptsQhullOnRandomSets2Dto6D) {
  std::mt19937 rng{kSeed};
  for (int d = 2; d <= 6; ++d) {
    const int n = d <= 4 ? 200 : 60;
    const Eigen::MatrixXd sets[] = {ball_points(d, n, rng), sphere_points(d, n, rng),
                                    cube_points(d, n, rng)};
    for (const auto& p : sets) {
      EXPECT_TRUE(check_qhull(p, qhull_hull(p), tol_for(p))) << "d = " << d << " seed " << kSeed;
    }
  }
}

TEST(HullChecker, AcceptsQhullOnMergedFacets) {
  std::mt19937 rng{kSeed};
  for (int d = 2; d <= 5; ++d) {
    const Eigen::MatrixXd cube = cube_surface_points(d, 40, rng);
    EXPECT_TRUE(check_qhull(cube, qhull_hull(cube), tol_for(cube))) << "cube surface d = " << d;
    const Eigen::MatrixXd grid = grid_points(d, 3);
    const QhullHull h = qhull_hull(grid);
    EXPECT_TRUE(check_qhull(grid, h, tol_for(grid))) << "grid d = " << d;
    EXPECT_EQ(h.num_facets(), 2 * d);
    EXPECT_EQ(static_cast<int>(h.vertices.size()), 1 << d);
  }
}

TEST(HullChecker, AcceptsQhullOnGraspWrenchSets) {
  std::mt19937 rng{kSeed};
  int checked = 0;
  for (int i = 0; i < 12; ++i) {
    const TestGrasp g = random_grasp(rng);
    const Eigen::MatrixXd w = g.wrenches;
    const QhullHull h = qhull_hull(w);
    if (!h.ok()) continue;  // rank-deficient grasps are fine; checked elsewhere
    ++checked;
    EXPECT_TRUE(check_qhull(w, h, tol_for(w))) << g.description;
  }
  EXPECT_GE(checked, 6);
  const Eigen::MatrixXd dex = dexnet_two_soft_fingers();
  EXPECT_TRUE(check_qhull(dex, qhull_hull(dex), tol_for(dex)));
}

TEST(HullChecker, FlagsTriangulatedCoplanarNeighbours) {
  // Qt splits merged facets into coplanar simplices: valid, but adjacent facets share planes.
  const Eigen::MatrixXd p = grid_points(3, 2);
  QhullOptions o;
  o.triangulate = true;
  HullCheckOptions opt = tol_for(p);
  opt.check_duplicate_planes = false;
  const auto r = check_qhull(p, qhull_hull(p, o), opt);
  EXPECT_FALSE(r);
  EXPECT_THAT(std::string(r.message()), HasSubstr("coplanar"));
}

// --------------------------------------------------------------- checker catches bugs

class BrokenHull : public ::testing::Test {
 protected:
  void SetUp() override {
    std::mt19937 rng{kSeed};
    points_ = ball_points(4, 80, rng);
    hull_ = qhull_hull(points_);
    ASSERT_TRUE(hull_.ok());
    opt_ = tol_for(points_);
    ASSERT_TRUE(check_qhull(points_, hull_, opt_));
  }
  std::string failure(const QhullHull& h) {
    const auto r = check_qhull(points_, h, opt_);
    EXPECT_FALSE(r);
    return r.message();
  }
  Eigen::MatrixXd points_;
  QhullHull hull_;
  HullCheckOptions opt_;
};

TEST_F(BrokenHull, RemovedFacetBreaksAdjacency) {
  QhullHull h = hull_;
  const int f = 3;
  const int nf = h.num_facets();
  // Drop facet f and renumber the remaining ones consistently (no dangling indices).
  std::vector<int> map(static_cast<std::size_t>(nf));
  for (int g = 0, k = 0; g < nf; ++g) map[g] = (g == f) ? -1 : k++;
  QhullHull out = h;
  out.normals.resize(h.dim, nf - 1);
  out.offsets.resize(nf - 1);
  out.facet_vertices.clear();
  out.facet_neighbors.clear();
  for (int g = 0; g < nf; ++g) {
    if (g == f) continue;
    out.normals.col(map[g]) = h.normals.col(g);
    out.offsets(map[g]) = h.offsets(g);
    out.facet_vertices.push_back(h.facet_vertices[g]);
    std::vector<int> nb;
    for (int x : h.facet_neighbors[g]) {
      if (x != f) nb.push_back(map[x]);
    }
    out.facet_neighbors.push_back(nb);
  }
  EXPECT_THAT(failure(out), HasSubstr("in 0 neighbours"));
}

TEST_F(BrokenHull, FlippedNormal) {
  QhullHull h = hull_;
  h.normals.col(5) = -h.normals.col(5);
  h.offsets(5) = -h.offsets(5);
  const std::string msg = failure(h);
  EXPECT_THAT(msg, HasSubstr("outside facet 5"));
}

TEST_F(BrokenHull, ShiftedOffsetInward) {
  QhullHull h = hull_;
  h.offsets(2) -= 1e-6;
  const std::string msg = failure(h);
  EXPECT_THAT(msg, HasSubstr("outside facet 2"));
  EXPECT_THAT(msg, HasSubstr("off its plane"));
}

TEST_F(BrokenHull, ShiftedOffsetOutward) {
  QhullHull h = hull_;
  h.offsets(2) += 1e-6;
  EXPECT_THAT(failure(h), HasSubstr("off its plane"));
}

TEST_F(BrokenHull, AsymmetricAdjacency) {
  QhullHull h = hull_;
  const int g = h.facet_neighbors[0].front();
  h.facet_neighbors[0].erase(h.facet_neighbors[0].begin());
  const std::string msg = failure(h);
  EXPECT_THAT(msg, HasSubstr("not symmetric"));
  EXPECT_THAT(msg, HasSubstr(std::to_string(g)));
}

TEST_F(BrokenHull, WrongNeighbour) {
  QhullHull h = hull_;
  // Make 0 and some non-adjacent facet x neighbours (symmetrically).
  int x = -1;
  for (int g = 1; g < h.num_facets() && x < 0; ++g) {
    if (!std::binary_search(h.facet_neighbors[0].begin(), h.facet_neighbors[0].end(), g)) x = g;
  }
  ASSERT_GE(x, 0);
  h.facet_neighbors[0].push_back(x);
  std::sort(h.facet_neighbors[0].begin(), h.facet_neighbors[0].end());
  h.facet_neighbors[x].push_back(0);
  std::sort(h.facet_neighbors[x].begin(), h.facet_neighbors[x].end());
  EXPECT_THAT(failure(h), HasSubstr("shares no ridge"));
}

TEST_F(BrokenHull, WithoutTheRidgeRuleOnlyRidgesGoUnchecked) {
  opt_.check_ridges = false;
  EXPECT_TRUE(check_qhull(points_, hull_, opt_));
  QhullHull asymmetric = hull_;
  asymmetric.facet_neighbors[0].erase(asymmetric.facet_neighbors[0].begin());
  EXPECT_THAT(failure(asymmetric), HasSubstr("not symmetric"));
  QhullHull flipped = hull_;
  flipped.normals.col(5) = -flipped.normals.col(5);
  flipped.offsets(5) = -flipped.offsets(5);
  EXPECT_THAT(failure(flipped), HasSubstr("outside facet 5"));
  // a neighbour that shares no ridge is what the option lets through
  QhullHull wrong = hull_;
  int far = -1;
  for (int g = 1; g < wrong.num_facets() && far < 0; ++g) {
    const auto& nb = wrong.facet_neighbors[0];
    if (!std::binary_search(nb.begin(), nb.end(), g)) far = g;
  }
  ASSERT_GE(far, 0);
  wrong.facet_neighbors[0].push_back(far);
  std::sort(wrong.facet_neighbors[0].begin(), wrong.facet_neighbors[0].end());
  wrong.facet_neighbors[far].push_back(0);
  std::sort(wrong.facet_neighbors[far].begin(), wrong.facet_neighbors[far].end());
  EXPECT_TRUE(check_qhull(points_, wrong, opt_));
  opt_.check_ridges = true;
  EXPECT_THAT(failure(wrong), HasSubstr("shares no ridge"));
}

TEST_F(BrokenHull, MissingVertexAndNonUnitNormal) {
  QhullHull h = hull_;
  h.vertices.pop_back();
  EXPECT_THAT(failure(h), HasSubstr("vertex list != union"));
  QhullHull h2 = hull_;
  h2.normals.col(1) *= 1.01;
  EXPECT_THAT(failure(h2), HasSubstr("normal has length"));
}

TEST_F(BrokenHull, FacetWithTooFewVertices) {
  QhullHull h = hull_;
  h.facet_vertices[4].pop_back();
  EXPECT_THAT(failure(h), HasSubstr("fewer than Dim"));
}

TEST_F(BrokenHull, UnsortedAndOutOfRangeIndices) {
  QhullHull h = hull_;
  std::swap(h.facet_vertices[0][0], h.facet_vertices[0][1]);
  EXPECT_THAT(failure(h), HasSubstr("not sorted"));
  QhullHull h2 = hull_;
  h2.facet_neighbors[0].back() = 100000;
  EXPECT_THAT(failure(h2), HasSubstr("out-of-range"));
}

TEST(HullChecker, CatchesCoplanarNeighboursAndDuplicatePlanes) {
  // Qt's coplanar triangles are reported both as coplanar neighbours and as duplicate planes.
  const Eigen::MatrixXd p = grid_points(3, 2);
  QhullOptions o;
  o.triangulate = true;
  const auto r = check_qhull(p, qhull_hull(p, o), tol_for(p));
  EXPECT_FALSE(r);
  EXPECT_THAT(std::string(r.message()), HasSubstr("same hyperplane"));
}

TEST(HullChecker, CatchesQhullsNonExtremeVerticesOnThe6DGrid) {
  // Qhull's merged facets keep two face centres of {-1,0,1}^6 as vertices (66 instead of the
  // cube's 64); a polytope vertex lies on >= Dim facets, these lie on 4.
  const Eigen::MatrixXd p = grid_points(6, 3);
  const QhullHull h = qhull_hull(p);
  ASSERT_TRUE(h.ok());
  EXPECT_EQ(h.num_facets(), 12);
  const auto r = check_qhull(p, h, tol_for(p));
  EXPECT_FALSE(r);
  EXPECT_THAT(std::string(r.message()), HasSubstr("fewer than Dim = 6"));
}

TEST(HullChecker, CatchesAPointLeftOutside) {
  std::mt19937 rng{kSeed};
  const Eigen::MatrixXd p = ball_points(3, 50, rng);
  const QhullHull h = qhull_hull(p);
  Eigen::MatrixXd q(3, 51);
  q << p, Eigen::Vector3d(2, 0, 0);
  const auto r = check_qhull(q, h, tol_for(q));
  EXPECT_FALSE(r);
  EXPECT_THAT(std::string(r.message()), HasSubstr("point 50 is outside"));
}

TEST(HullChecker, WeakRidgeFallbackStillChecksSharing) {
  std::mt19937 rng{kSeed};
  const Eigen::MatrixXd p = ball_points(3, 60, rng);
  HullCheckOptions opt = tol_for(p);
  opt.max_ridge_subsets = 0;  // force the fallback
  EXPECT_TRUE(check_qhull(p, qhull_hull(p), opt));
}

TEST(HullChecker, ShapeMismatchIsReported) {
  const Eigen::MatrixXd p = grid_points(3, 2);
  QhullHull h = qhull_hull(p);
  h.offsets.conservativeResize(4);
  const auto r = check_qhull(p, h, tol_for(p));
  EXPECT_FALSE(r);
  EXPECT_THAT(std::string(r.message()), HasSubstr("offsets has 4 entries, expected 6"));
}

// ------------------------------------------------------------------ eigen_compare

TEST(EigenCompare, ReportsWorstEntryAndBothMatrices) {
  Eigen::Matrix2d a;
  a << 1, 2, 3, 4;
  Eigen::Matrix2d b = a;
  EXPECT_TRUE(matrices_near(a, b, 0.0));
  b(1, 0) += 0.5;
  b(0, 1) += 0.1;
  const auto r = matrices_near(a, b, 0.2);
  EXPECT_FALSE(r);
  const std::string msg = r.message();
  EXPECT_THAT(msg, HasSubstr("worst entry (1, 0)"));
  EXPECT_THAT(msg, HasSubstr("a - b"));
  EXPECT_THAT(msg, HasSubstr("3.5"));
  EXPECT_TRUE(
      matrices_near(a * 1e6, ((a * 1e6).array() + 0.5).matrix(), 1e-6, Tolerance::kRelative));
  EXPECT_FALSE(matrices_near(a, Eigen::Matrix3d::Zero(), 1.0));
  Eigen::Vector2d nan_a(std::nan(""), 1);
  EXPECT_TRUE(matrices_near(nan_a, nan_a, 0.0));
  EXPECT_FALSE(matrices_near(nan_a, Eigen::Vector2d(0, 1), 1e9));
  EXPECT_TRUE(matrices_near(Eigen::Vector2f(1, 2), Eigen::Vector2d(1, 2), 0.0));
}

// ------------------------------------------------------------------ point sets

TEST(PointSets, GeneratorsHaveTheirProperties) {
  std::mt19937 rng{kSeed};
  const Eigen::MatrixXd s = sphere_points(5, 30, rng, 2.0);
  EXPECT_NEAR(s.colwise().norm().maxCoeff(), 2.0, 1e-12);
  EXPECT_NEAR(s.colwise().norm().minCoeff(), 2.0, 1e-12);
  EXPECT_LE(ball_points(4, 100, rng, 3.0).colwise().norm().maxCoeff(), 3.0);
  EXPECT_LE(cube_points(3, 100, rng).cwiseAbs().maxCoeff(), 1.0);
  const Eigen::MatrixXd cs = cube_surface_points(3, 50, rng);
  EXPECT_EQ(cs.cols(), 58);
  for (int j = 0; j < cs.cols(); ++j) EXPECT_DOUBLE_EQ(cs.col(j).cwiseAbs().maxCoeff(), 1.0);
  EXPECT_EQ(grid_points(3, 4).cols(), 64);
  const Eigen::MatrixXd dup = with_duplicates(s, 5, rng);
  EXPECT_EQ(dup.cols(), 35);
  for (int rank = 1; rank < 6; ++rank) {
    const Eigen::MatrixXd r = rank_deficient_points(6, rank, 40, rng);
    const Eigen::MatrixXd d = r.rightCols(39).colwise() - r.col(0);
    Eigen::FullPivLU<Eigen::MatrixXd> lu(d);
    lu.setThreshold(1e-10);
    EXPECT_EQ(lu.rank(), rank);
  }
  const Eigen::MatrixXd q = random_rotation(4, rng);
  EXPECT_TRUE(matrices_near(q.transpose() * q, Eigen::MatrixXd::Identity(4, 4), 1e-12));
}

TEST(PointSets, GraspWrenchBuilder) {
  TestWrenchParams w;
  w.friction = 0.5;
  w.num_edges = 4;
  w.soft = true;
  w.torsion = 0.2;
  w.torque_length = 2.0;
  const std::vector<TestContact> cs = {{Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(-1, 0, 0)}};
  const auto wr = grasp_wrench_set(cs, w);
  ASSERT_EQ(wr.cols(), 6);
  for (int j = 0; j < 4; ++j) {
    const Eigen::Vector3d f = wr.col(j).head<3>();
    EXPECT_NEAR(f.dot(Eigen::Vector3d(-1, 0, 0)), 1.0, 1e-15);  // normal component 1
    EXPECT_NEAR((f - Eigen::Vector3d(-1, 0, 0)).norm(), 0.5, 1e-15);
    const Eigen::Vector3d tau = Eigen::Vector3d(1, 0, 0).cross(f) / 2.0;
    EXPECT_TRUE(matrices_near(wr.col(j).tail<3>(), tau, 1e-15));
  }
  EXPECT_TRUE(matrices_near(wr.col(4), (Eigen::VectorXd(6) << 0, 0, 0, -0.2, 0, 0).finished(), 0));
  EXPECT_TRUE(matrices_near(wr.col(5), (Eigen::VectorXd(6) << 0, 0, 0, 0.2, 0, 0).finished(), 0));
  // Rank 5 for two antipodal hard fingers; 20 columns for the Dex-Net case.
  const Eigen::MatrixXd r5 = two_hard_finger_rank5();
  const Eigen::MatrixXd d = r5.rightCols(r5.cols() - 1).colwise() - r5.col(0);
  EXPECT_EQ(Eigen::FullPivLU<Eigen::MatrixXd>(d).rank(), 5);
  EXPECT_EQ(dexnet_two_soft_fingers().cols(), 20);
  EXPECT_EQ(equator_grasp(3).cols(), 24);
  std::mt19937 rng{kSeed};
  const TestGrasp g = random_grasp(rng);
  EXPECT_FALSE(g.description.empty());
  EXPECT_GE(g.wrenches.cols(), 8);
  const auto box = box_contacts(10, rng, Eigen::Vector3d(1, 2, 3));
  for (const auto& c : box) {
    EXPECT_NEAR(c.normal.norm(), 1.0, 0);
    // inward: moving along n from p enters the box
    const Eigen::Vector3d inside = c.position + 1e-3 * c.normal;
    EXPECT_TRUE((inside.cwiseAbs().array() < Eigen::Array3d(1, 2, 3)).all());
  }
}

}  // namespace
}  // namespace test
}  // namespace graspkit
