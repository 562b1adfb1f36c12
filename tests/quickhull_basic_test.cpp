// Quickhull: API, statuses, bad input, closed forms and the brute-force oracle.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "graspkit/geometry/quickhull.hpp"
#include "quickhull_test_util.hpp"
#include "support/expect_invalid.hpp"
#include "support/hull_checker.hpp"

namespace graspkit {

// Explicit instantiations: every member compiles for both scalars and a fixed/dynamic Dim.
template class ConvexHull<double, 3>;
template class ConvexHull<float, 6>;
template class ConvexHull<double, Eigen::Dynamic>;
template class QuickhullWorkspace<double, 6>;
template class QuickhullWorkspace<float, Eigen::Dynamic>;

namespace {

using graspkit::test::invalid_argument_message;
using ::testing::HasSubstr;
constexpr unsigned kSeed = 20240613;

TEST(QuickhullBasic, UnitCubeClosedForm) {
  Eigen::Matrix<double, 3, 8> c;
  for (int k = 0; k < 8; ++k)
    for (int i = 0; i < 3; ++i) c(i, k) = (k >> i) & 1;
  const auto h = quickhull<double, 3>(c);
  ASSERT_EQ(h.status(), HullStatus::kOk);
  EXPECT_EQ(h.dimension(), 3);
  EXPECT_EQ(h.affine_rank(), 3);
  EXPECT_EQ(h.num_facets(), 6);
  EXPECT_EQ(h.num_simplices(), 12);
  EXPECT_NEAR(h.volume(), 1.0, 1e-14);
  EXPECT_EQ(h.vertices(), (std::vector<int>{0, 1, 2, 3, 4, 5, 6, 7}));
  for (int f = 0; f < 6; ++f) {
    EXPECT_EQ(h.facet_vertices()[f].size(), 4u);
    EXPECT_EQ(h.facet_neighbors()[f].size(), 4u);
    EXPECT_NEAR(h.normals().col(f).norm(), 1.0, 1e-15);
    const double b = h.offsets()(f);
    EXPECT_TRUE(std::abs(b - 1) < 1e-15 || std::abs(b) < 1e-15) << b;
  }
  EXPECT_TRUE(test::check_hull_object(c, h));
}

TEST(QuickhullBasic, CrossPolytopeAndSimplexAllDims) {
  for (int d = 2; d <= 6; ++d) {
    Eigen::MatrixXd p(d, 2 * d);
    p.setZero();
    for (int i = 0; i < d; ++i) {
      p(i, 2 * i) = 1;
      p(i, 2 * i + 1) = -1;
    }
    const auto h = quickhull<double, Eigen::Dynamic>(p);
    ASSERT_EQ(h.status(), HullStatus::kOk) << d;
    EXPECT_EQ(h.num_facets(), 1 << d) << d;
    double fact = 1;
    for (int k = 2; k <= d; ++k) fact *= k;
    EXPECT_NEAR(h.volume(), std::pow(2.0, d) / fact, 1e-13) << d;
    for (int f = 0; f < h.num_facets(); ++f) EXPECT_NEAR(h.offsets()(f), 1 / std::sqrt(d), 1e-14);
    EXPECT_NEAR(h.min_offset(), 1 / std::sqrt(d), 1e-14);
    EXPECT_TRUE(test::check_hull_object(p, h));

    Eigen::MatrixXd s = Eigen::MatrixXd::Zero(d, d + 1);
    for (int i = 0; i < d; ++i) s(i, i + 1) = 1;
    const auto hs = quickhull<double, Eigen::Dynamic>(s);
    ASSERT_EQ(hs.status(), HullStatus::kOk);
    EXPECT_EQ(hs.num_facets(), d + 1);
    EXPECT_NEAR(hs.volume(), 1 / fact, 1e-15);
  }
}

TEST(QuickhullBasic, DeducedOverloadAndFixedVsDynamicAgree) {
  std::mt19937 rng{kSeed};
  const Eigen::MatrixXd p = test::ball_points(4, 60, rng);
  const Eigen::Matrix<double, 4, Eigen::Dynamic> pf = p;
  const auto a = quickhull(pf);
  const auto b = quickhull<double, Eigen::Dynamic>(p);
  ASSERT_EQ(a.num_facets(), b.num_facets());
  EXPECT_EQ(a.facet_vertices(), b.facet_vertices());
  EXPECT_EQ(a.vertices(), b.vertices());
  EXPECT_NEAR(a.volume(), b.volume(), 1e-14);
}

TEST(QuickhullBasic, BruteForceOracleRandomAllDims) {
  std::mt19937 rng{kSeed};
  for (int d = 2; d <= 6; ++d) {
    for (int trial = 0; trial < 3; ++trial) {
      const int n = d + 4 + trial * 3;
      const Eigen::MatrixXd p =
          trial == 1 ? test::sphere_points(d, n, rng) : test::cube_points(d, n, rng);
      const auto h = quickhull<double, Eigen::Dynamic>(p);
      ASSERT_EQ(h.status(), HullStatus::kOk);
      EXPECT_TRUE(test::matches_brute_force(p, h, 1e-10, 1e-9)) << "d=" << d << " n=" << n;
      EXPECT_TRUE(test::check_hull_object(p, h)) << "d=" << d << " n=" << n;
      // general position: every brute-force facet is a simplex
      for (const auto& fv : h.facet_vertices()) EXPECT_EQ(static_cast<int>(fv.size()), d);
    }
  }
}

TEST(QuickhullBasic, BruteForceOracleDegenerateSets) {
  // grids (coplanar facets with interior points, collinear edge points) and duplicates
  for (int d = 2; d <= 4; ++d) {
    const Eigen::MatrixXd g = test::grid_points(d, d == 4 ? 2 : 3);
    const auto h = quickhull<double, Eigen::Dynamic>(g);
    ASSERT_EQ(h.status(), HullStatus::kOk);
    EXPECT_EQ(h.num_facets(), 2 * d) << d;
    EXPECT_EQ(static_cast<int>(h.vertices().size()), 1 << d) << d;
    EXPECT_NEAR(h.volume(), std::pow(2.0, d), 1e-12);
    EXPECT_TRUE(test::check_hull_object(
        test::grid_points(d, 4), quickhull<double, Eigen::Dynamic>(test::grid_points(d, 4))));
    EXPECT_TRUE(test::matches_brute_force(g, h, 1e-10, 1e-9)) << d;
    EXPECT_TRUE(test::check_hull_object(g, h)) << d;
  }
  std::mt19937 rng{kSeed};
  Eigen::MatrixXd p = test::cube_points(3, 12, rng);
  Eigen::MatrixXd dup(3, 36);
  dup << p, p, p;
  const auto h = quickhull<double, 3>(dup);
  const auto h1 = quickhull<double, 3>(p);
  EXPECT_EQ(h.num_facets(), h1.num_facets());
  std::vector<int> base;  // vertices modulo the copies
  for (const int v : h.vertices()) base.push_back(v % 12);
  std::sort(base.begin(), base.end());
  EXPECT_EQ(base, h1.vertices());
  EXPECT_NEAR(h.volume(), h1.volume(), 1e-14);
  EXPECT_TRUE(test::matches_brute_force(dup, h, 1e-10, 1e-9));
}

TEST(QuickhullBasic, DexNetWrenchSetEpsilon) {
  const Eigen::MatrixXd w = test::dexnet_two_soft_fingers();
  const auto h = quickhull<double, 6>(w);
  ASSERT_EQ(h.status(), HullStatus::kOk);
  EXPECT_NEAR(h.min_offset(), 0.0390986298, 1e-10);
  EXPECT_TRUE(test::check_hull_object(w, h));
  EXPECT_TRUE(test::matches_brute_force(w, h, 1e-10, 1e-8));
}

TEST(QuickhullBasic, TwoHardFingersAreRankFive) {
  const Eigen::MatrixXd w =
      test::wrench_set({Eigen::Vector3d(0.05, 0, 0), Eigen::Vector3d(-0.05, 0, 0)},
                       {Eigen::Vector3d(-1, 0, 0), Eigen::Vector3d(1, 0, 0)}, 0.5, 8, 0, 20);
  const auto h = quickhull<double, 6>(w);
  EXPECT_EQ(h.status(), HullStatus::kLowerDimensional);
  EXPECT_EQ(h.affine_rank(), 5);
  EXPECT_EQ(h.num_facets(), 0);
  EXPECT_EQ(h.volume(), 0.0);
  ASSERT_EQ(h.affine_basis().cols(), 5);
  EXPECT_TRUE((h.affine_basis().transpose() * h.affine_basis())
                  .isApprox(Eigen::MatrixXd::Identity(5, 5), 1e-14));
  // the affine hull contains every point
  for (int j = 0; j < w.cols(); ++j) {
    const Eigen::VectorXd r = w.col(j) - h.affine_origin();
    EXPECT_LT((r - h.affine_basis() * (h.affine_basis().transpose() * r)).norm(), 1e-12);
  }
  ASSERT_NE(h.subspace_hull(), nullptr);
  const auto& s = *h.subspace_hull();
  EXPECT_EQ(s.status(), HullStatus::kOk);
  EXPECT_EQ(s.dimension(), 5);
  EXPECT_EQ(h.vertices(), s.vertices());
  const Eigen::MatrixXd y = h.affine_basis().transpose() * (w.colwise() - h.affine_origin());
  EXPECT_TRUE(test::check_hull_object(y, s));
  EXPECT_GT(s.volume(), 0.0);
}

TEST(QuickhullBasic, LowerDimensionalSubspaceHulls) {
  std::mt19937 rng{kSeed};
  // a 2-D square embedded in 4-D by a random isometry: subspace hull = square
  Eigen::MatrixXd sq(2, 5);
  sq << 0, 1, 1, 0, 0.5, 0, 0, 1, 1, 0.5;
  const Eigen::MatrixXd q = Eigen::MatrixXd::Random(4, 4).householderQr().householderQ();
  const Eigen::MatrixXd p = (q.leftCols(2) * sq).colwise() + Eigen::Vector4d(1, 2, 3, 4);
  const auto h = quickhull<double, 4>(p);
  EXPECT_EQ(h.status(), HullStatus::kLowerDimensional);
  EXPECT_EQ(h.affine_rank(), 2);
  ASSERT_NE(h.subspace_hull(), nullptr);
  EXPECT_EQ(h.subspace_hull()->num_facets(), 4);
  EXPECT_NEAR(h.subspace_hull()->volume(), 1.0, 1e-13);
  EXPECT_EQ(h.vertices(), (std::vector<int>{0, 1, 2, 3}));
  // collinear points in 3-D: a segment
  Eigen::Matrix<double, 3, 4> seg;
  seg << 0, 1, 3, 2, 0, 2, 6, 4, 0, 3, 9, 6;
  const auto hs = quickhull<double, 3>(seg);
  EXPECT_EQ(hs.status(), HullStatus::kLowerDimensional);
  EXPECT_EQ(hs.affine_rank(), 1);
  EXPECT_EQ(hs.vertices(), (std::vector<int>{0, 2}));
  ASSERT_NE(hs.subspace_hull(), nullptr);
  EXPECT_NEAR(hs.subspace_hull()->volume(), 3 * std::sqrt(14.0), 1e-12);
  // all points equal: rank 0, one vertex, no subspace hull
  const Eigen::MatrixXd same = Eigen::MatrixXd::Constant(3, 5, 0.25);
  const auto h0 = quickhull<double, Eigen::Dynamic>(same);
  EXPECT_EQ(h0.status(), HullStatus::kLowerDimensional);
  EXPECT_EQ(h0.affine_rank(), 0);
  EXPECT_EQ(h0.vertices().size(), 1u);
  EXPECT_EQ(h0.subspace_hull(), nullptr);
  (void)rng;
}

TEST(QuickhullBasic, TooFewAndNoPoints) {
  const Eigen::Matrix<double, 3, 3> tri = Eigen::Matrix3d::Identity();
  const auto h = quickhull<double, 3>(tri);
  EXPECT_EQ(h.status(), HullStatus::kTooFewPoints);
  EXPECT_EQ(h.affine_rank(), 2);
  ASSERT_NE(h.subspace_hull(), nullptr);
  EXPECT_NEAR(h.subspace_hull()->volume(), std::sqrt(3.0) / 2, 1e-14);
  const Eigen::Matrix<double, 3, Eigen::Dynamic> none(3, 0);
  const auto e = quickhull<double, 3>(none);
  EXPECT_EQ(e.status(), HullStatus::kEmpty);
  EXPECT_EQ(e.affine_rank(), -1);
  EXPECT_EQ(e.num_facets(), 0);
  EXPECT_TRUE(e.vertices().empty());
}

TEST(QuickhullBasic, OneDimensional) {
  Eigen::Matrix<double, 1, 5> x;
  x << 3, -1, 2, 7, 7;
  const auto h = quickhull<double, 1>(x);
  ASSERT_EQ(h.status(), HullStatus::kOk);
  EXPECT_EQ(h.num_facets(), 2);
  EXPECT_EQ(h.vertices(), (std::vector<int>{1, 3}));
  EXPECT_DOUBLE_EQ(h.volume(), 8.0);
  EXPECT_DOUBLE_EQ(h.offsets()(0), 7.0);
  EXPECT_DOUBLE_EQ(h.offsets()(1), 1.0);
}

TEST(QuickhullBasic, FloatMatchesDouble) {
  std::mt19937 rng{kSeed};
  const Eigen::MatrixXd p = test::cube_points(3, 200, rng);
  const Eigen::MatrixXf pf = p.cast<float>();
  const auto hf = quickhull<float, Eigen::Dynamic>(pf);
  const auto hd = quickhull<double, Eigen::Dynamic>(pf.cast<double>());
  ASSERT_EQ(hf.status(), HullStatus::kOk);
  EXPECT_EQ(hf.vertices(), hd.vertices());
  EXPECT_NEAR(hf.volume(), hd.volume(), 1e-5);
  test::HullCheckOptions opt;
  opt.tolerance = 1e-5;
  EXPECT_TRUE(test::check_hull_object(pf.cast<double>(), hf, opt));
  const Eigen::MatrixXf wf = test::dexnet_two_soft_fingers().cast<float>();
  const auto hw = quickhull<float, 6>(wf);
  ASSERT_EQ(hw.status(), HullStatus::kOk);
  EXPECT_NEAR(hw.min_offset(), 0.0390986298f, 1e-5f);
}

TEST(QuickhullBasic, WorkspaceReuseGivesSameResults) {
  std::mt19937 rng{kSeed};
  QuickhullWorkspace<double, 6> ws;
  const Eigen::MatrixXd a = test::sphere_grasp(3, rng, 0.5, 8, 0.1);
  const Eigen::MatrixXd b = test::ball_points(6, 40, rng);
  const auto ha = quickhull<double, 6>(a);
  const auto hb = quickhull<double, 6>(b);
  for (int rep = 0; rep < 3; ++rep) {
    const auto& ra = ws.compute(a);
    EXPECT_EQ(ra.facet_vertices(), ha.facet_vertices());
    EXPECT_EQ(ra.min_offset(), ha.min_offset());
    const auto& rb = ws.compute(b);
    EXPECT_EQ(rb.facet_vertices(), hb.facet_vertices());
    EXPECT_EQ(rb.volume(), hb.volume());
    EXPECT_EQ(ws.num_skipped_points(), 0);
  }
  // rank-deficient input through the same workspace
  const Eigen::MatrixXd flat = Eigen::MatrixXd::Zero(6, 10);
  EXPECT_EQ(ws.compute(flat).status(), HullStatus::kLowerDimensional);
  EXPECT_EQ(ws.compute(a).num_facets(), ha.num_facets());
}

TEST(QuickhullBasic, UnmergedOptionGivesSimplices) {
  Eigen::Matrix<double, 3, 8> c;
  for (int k = 0; k < 8; ++k)
    for (int i = 0; i < 3; ++i) c(i, k) = (k >> i) & 1;
  QuickhullOptions<double> opt;
  opt.merge_coplanar = false;
  const auto h = quickhull<double, 3>(c, opt);
  EXPECT_EQ(h.num_facets(), 12);
  EXPECT_NEAR(h.volume(), 1.0, 1e-14);
}

TEST(QuickhullBasic, ToleranceScalesWithExtent) {
  std::mt19937 rng{kSeed};
  const Eigen::MatrixXd p = test::cube_points(3, 50, rng);
  const auto h1 = quickhull<double, 3>(p);
  const auto h2 = quickhull<double, 3>(Eigen::MatrixXd(1000.0 * p));
  EXPECT_NEAR(h2.tolerance() / h1.tolerance(), 1000.0, 1e-6);
  EXPECT_EQ(h1.facet_vertices(), h2.facet_vertices());
  QuickhullOptions<double> opt;
  opt.absolute_tolerance = 1e-6;
  EXPECT_EQ((quickhull<double, 3>(p, opt).tolerance()), 1e-6);
}

TEST(QuickhullBasic, BadInputThrowsNamingTheValue) {
  Eigen::MatrixXd p = Eigen::MatrixXd::Random(3, 10);
  EXPECT_THAT(invalid_argument_message([&] { (void)quickhull<double, 4>(p); }),
              HasSubstr("graspkit::quickhull: points must have Dim = 4 rows"));
  EXPECT_THAT(invalid_argument_message([&] { (void)quickhull<double, 4>(p); }),
              HasSubstr("got 3 rows"));
  Eigen::MatrixXd big = Eigen::MatrixXd::Random(9, 20);
  EXPECT_THAT(invalid_argument_message([&] { (void)quickhull<double, Eigen::Dynamic>(big); }),
              HasSubstr("must be in 1..8, got 9"));
  Eigen::MatrixXd zero_rows(0, 4);
  EXPECT_THAT(invalid_argument_message([&] { (void)quickhull<double, Eigen::Dynamic>(zero_rows); }),
              HasSubstr("got 0"));
  p(1, 7) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT(invalid_argument_message([&] { (void)quickhull<double, 3>(p); }),
              HasSubstr("points has a non-finite entry at (1, 7) = nan"));
  p(1, 7) = std::numeric_limits<double>::infinity();
  QuickhullWorkspace<double, 3> ws;
  EXPECT_THAT(invalid_argument_message([&] { (void)ws.compute(p); }),
              HasSubstr("graspkit::QuickhullWorkspace::compute: points has a non-finite entry"));
  p(1, 7) = 0;
  QuickhullOptions<double> opt;
  opt.relative_tolerance = -1;
  EXPECT_THAT(invalid_argument_message([&] { (void)quickhull<double, 3>(p, opt); }),
              HasSubstr("relative_tolerance must be finite and >= 0, got -1"));
  opt.relative_tolerance = 1e-12;
  opt.absolute_tolerance = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT(invalid_argument_message([&] { (void)quickhull<double, 3>(p, opt); }),
              HasSubstr("absolute_tolerance must be finite and >= 0, got nan"));
}

}  // namespace
}  // namespace graspkit
