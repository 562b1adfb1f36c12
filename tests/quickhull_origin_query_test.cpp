// origin_query: agreement with Qhull's full hull (ε to 1e-9 relative, same verdict), valid
// bounds, termination on near-degenerate (float-rounded) input, the facet budget, early exit,
// degenerate and bad input.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "graspkit/geometry/origin_query.hpp"
#include "quickhull_test_util.hpp"
#include "support/expect_invalid.hpp"
#include "support/point_sets.hpp"
#include "support/qhull_oracle.hpp"

namespace graspkit {
namespace {

using graspkit::test::invalid_argument_message;
using ::testing::HasSubstr;
constexpr unsigned kSeed = 97531;

/// The query's answer against Qhull's min facet offset m on the same points.
template <int Dim>
void expect_agrees(const Eigen::MatrixXd& w, const std::string& what) {
  const auto q = origin_query<double, Dim>(w);
  const auto h = test::qhull_hull(w);
  if (!h.ok()) {
    EXPECT_EQ(q.status, OriginStatus::kLowerDimensional) << what << "\n" << h.message;
    EXPECT_LT(q.affine_rank, static_cast<int>(w.rows())) << what;
    return;
  }
  const double m = h.origin_margin();
  const double scale = w.cwiseAbs().maxCoeff();
  EXPECT_NE(q.status, OriginStatus::kUndecided) << what;
  EXPECT_EQ(q.stop, OriginQueryStop::kConverged) << what;
  if (m > 1e-12 * scale) {
    EXPECT_EQ(q.status, OriginStatus::kInside) << what << " (Qhull margin " << m << ")";
    ASSERT_TRUE(q.exact) << what;
    EXPECT_NEAR(q.margin(), m, 1e-9 * m) << what;
    // proven bounds: lower <= m <= upper, gap within the tolerance
    EXPECT_LE(q.margin_lower, m + 1e-13 * scale) << what;
    EXPECT_GE(q.margin_upper, m - 1e-13 * scale) << what;
    EXPECT_LE(q.margin_upper - q.margin_lower, q.tolerance) << what;
    EXPECT_NEAR(q.normal.norm(), 1.0, 1e-12) << what;
    // the reported normal supports the points at the margin (margin_upper is a support value)
    EXPECT_NEAR((q.normal.transpose() * w).maxCoeff(), q.margin_upper, 1e-12 * scale) << what;
  } else if (m < -1e-12 * scale) {
    EXPECT_EQ(q.status, OriginStatus::kOutside) << what << " (Qhull margin " << m << ")";
    EXPECT_LT(q.margin_upper, 0.0) << what;
    EXPECT_GE(q.margin_upper, m - 1e-12 * scale) << what;  // a facet offset >= the min offset
  }
}

TEST(OriginQuery, AgreesWithQhullOnGraspSets) {
  std::mt19937 rng{kSeed};
  for (int t = 0; t < 40; ++t) {
    const auto g = test::random_grasp(rng);
    expect_agrees<6>(g.wrenches, "seed " + std::to_string(kSeed) + " grasp " + std::to_string(t) +
                                     " " + g.description);
  }
  for (int k = 3; k <= 4; ++k)
    for (int t = 0; t < 5; ++t)
      expect_agrees<6>(test::sphere_grasp(k, rng, 0.5, 8, t % 2 ? 0.2 : 0.0), "sphere grasp");
  expect_agrees<6>(test::dexnet_two_soft_fingers(), "dexnet");
  const auto q = origin_query<double, 6>(test::dexnet_two_soft_fingers());
  EXPECT_NEAR(q.margin(), 0.0390986298, 1e-10);  // Dex-Net's published case (peers.md)
}

TEST(OriginQuery, AgreesWithQhullOnRandomSets) {
  std::mt19937 rng{kSeed};
  for (int t = 0; t < 30; ++t) {
    Eigen::MatrixXd p = test::ball_points(6, 30 + t, rng);
    p.colwise() += Eigen::VectorXd::Constant(6, 0.15 * (t % 5));  // origin inside → outside
    expect_agrees<6>(p, "ball " + std::to_string(t));
  }
  for (int d = 2; d <= 5; ++d) {
    for (int t = 0; t < 5; ++t) {
      const Eigen::MatrixXd p = test::cube_points(d, 20 + 10 * t, rng);
      expect_agrees<Eigen::Dynamic>(p, "cube d=" + std::to_string(d));
    }
  }
}

TEST(OriginQuery, FloatInput) {
  std::mt19937 rng{kSeed};
  for (int d = 2; d <= 5; ++d) {
    const Eigen::MatrixXf pf = test::cube_points(d, 50, rng).cast<float>();
    const Eigen::MatrixXd p = pf.cast<double>();
    const auto h = test::qhull_hull(p);
    ASSERT_TRUE(h.ok()) << d;
    const auto qf = origin_query<float, Eigen::Dynamic>(pf);
    ASSERT_EQ(qf.status, OriginStatus::kInside) << d;
    EXPECT_NEAR(qf.margin(), h.origin_margin(), 1e-5) << d;
  }
}

// The Dex-Net set rounded to float has its coplanar octagons broken into slivers (heights
// ~5e-7): the old query cycled forever here. Each point is now inserted at most once, so the
// query stops; its bounds must still hold and decide the verdict.
TEST(OriginQuery, TerminatesOnFloatRoundedSets) {
  std::mt19937 rng{kSeed + 1};
  std::vector<Eigen::MatrixXd> sets;
  sets.push_back(test::dexnet_two_soft_fingers().cast<float>().cast<double>());
  for (int t = 0; t < 25; ++t)
    sets.push_back(test::random_grasp(rng).wrenches.cast<float>().cast<double>());
  for (std::size_t i = 0; i < sets.size(); ++i) {
    const Eigen::MatrixXd& w = sets[i];
    const std::string what = "float-rounded set " + std::to_string(i);
    const auto q = origin_query<double, 6>(w);
    EXPECT_LE(q.iterations, q.num_facets_created + 7) << what;  // one support query per facet
    EXPECT_LE(q.num_inserted, static_cast<int>(w.cols()) - 7) << what;
    const auto h = test::qhull_hull(w);
    if (!h.ok()) {
      EXPECT_EQ(q.status, OriginStatus::kLowerDimensional) << what;
      continue;
    }
    const double m = h.origin_margin();
    const double scale = w.cwiseAbs().maxCoeff();
    if (std::isfinite(q.margin_lower)) {
      EXPECT_LE(q.margin_lower, m + 1e-9 * scale) << what;
    }
    if (m > 1e-6 * scale) {
      EXPECT_EQ(q.status, OriginStatus::kInside) << what << " Qhull " << m;
      EXPECT_GE(q.margin_upper, m - 1e-9 * scale) << what;
      EXPECT_NEAR(q.margin(), m, 1e-7 * m) << what;
    }
    if (m < -1e-6 * scale) {
      EXPECT_EQ(q.status, OriginStatus::kOutside) << what << " " << m;
    }
  }
  const auto q = origin_query<double, 6>(sets[0]);
  EXPECT_EQ(q.status, OriginStatus::kInside);
  EXPECT_NEAR(q.margin(), 0.0390986309, 1e-9);
}

TEST(OriginQuery, FacetBudgetStopsWithValidBounds) {
  std::mt19937 rng{kSeed + 2};
  const Eigen::MatrixXd w = test::sphere_points(6, 64, rng);
  const double m = test::qhull_hull(w).origin_margin();
  OriginQueryOptions<double> opt;
  opt.max_facets = 40;
  const auto q = origin_query<double, 6>(w, opt);
  EXPECT_EQ(q.stop, OriginQueryStop::kBudget);
  EXPECT_FALSE(q.exact);
  EXPECT_LE(q.num_facets_created, 40);
  if (std::isfinite(q.margin_lower)) {
    EXPECT_LE(q.margin_lower, m + 1e-12);
  }
  EXPECT_GE(q.margin_upper, m - 1e-12);
  // the full budget converges to Qhull's value
  const auto full = origin_query<double, 6>(w);
  EXPECT_EQ(full.stop, OriginQueryStop::kConverged);
  EXPECT_NEAR(full.margin(), m, 1e-9 * m);
}

TEST(OriginQuery, EarlyExitDecidesThreshold) {
  const Eigen::MatrixXd w = test::dexnet_two_soft_fingers();
  OriginQueryOptions<double> opt;
  opt.early_exit = true;
  opt.threshold = 0.01;  // ε = 0.039 > 0.01
  const auto a = origin_query<double, 6>(w, opt);
  EXPECT_EQ(a.status, OriginStatus::kInside);
  EXPECT_EQ(a.stop, OriginQueryStop::kEarlyExit);
  EXPECT_TRUE(a.early_exit);
  EXPECT_GT(a.margin_lower, 0.01);
  EXPECT_LE(a.margin_lower, 0.0390986298 + 1e-12);
  EXPECT_GE(a.margin_upper, 0.0390986298 - 1e-12);
  opt.threshold = 0.1;  // ε < 0.1
  const auto b = origin_query<double, 6>(w, opt);
  EXPECT_TRUE(b.early_exit);
  EXPECT_LE(b.margin_upper, 0.1);
  EXPECT_GE(b.margin_upper, 0.0390986298 - 1e-12);
  EXPECT_LE(b.margin_lower, 0.0390986298 + 1e-12);
}

TEST(OriginQuery, DegenerateInput) {
  const Eigen::MatrixXd w = test::two_hard_finger_rank5();
  const auto q = origin_query<double, 6>(w);
  EXPECT_EQ(q.status, OriginStatus::kLowerDimensional);
  EXPECT_EQ(q.stop, OriginQueryStop::kDegenerate);
  EXPECT_EQ(q.affine_rank, 5);
  EXPECT_FALSE(q.exact);
  const Eigen::Matrix<double, 6, Eigen::Dynamic> none(6, 0);
  EXPECT_EQ((origin_query<double, 6>(none).status), OriginStatus::kEmpty);
  // origin on a facet: boundary
  Eigen::Matrix<double, 2, 4> sq;
  sq << 0, 1, 1, 0, -1, -1, 1, 1;
  const auto b = origin_query<double, 2>(sq);
  EXPECT_EQ(b.status, OriginStatus::kBoundary);
  EXPECT_NEAR(b.margin_upper, 0.0, 1e-15);
  // exact duplicates change nothing
  std::mt19937 rng{kSeed + 3};
  const Eigen::MatrixXd d = test::dexnet_two_soft_fingers();
  const Eigen::MatrixXd dd = test::with_duplicates(d, 15, rng);
  EXPECT_NEAR((origin_query<double, 6>(dd).margin()), 0.0390986298023676, 1e-13);
}

TEST(OriginQuery, WorkspaceReuse) {
  std::mt19937 rng{kSeed};
  OriginQueryWorkspace<double, 6> ws;
  const Eigen::MatrixXd a = test::dexnet_two_soft_fingers();
  const Eigen::MatrixXd b = test::ball_points(6, 40, rng);
  const auto qa = origin_query<double, 6>(a);
  const auto qb = origin_query<double, 6>(b);
  for (int rep = 0; rep < 3; ++rep) {
    EXPECT_EQ(ws.query(a).margin_upper, qa.margin_upper);
    EXPECT_EQ(ws.query(b).margin_upper, qb.margin_upper);
  }
}

TEST(OriginQuery, BadInputThrows) {
  Eigen::MatrixXd p = Eigen::MatrixXd::Random(5, 10);
  EXPECT_THAT(invalid_argument_message([&] { (void)origin_query<double, 6>(p); }),
              HasSubstr("graspkit::origin_query: points must have Dim = 6 rows"));
  Eigen::MatrixXd one(1, 3);
  one << 1, 2, 3;
  EXPECT_THAT(invalid_argument_message([&] { (void)origin_query<double, Eigen::Dynamic>(one); }),
              HasSubstr("must be in 2..8, got 1"));
  p(2, 3) = std::numeric_limits<double>::quiet_NaN();
  OriginQueryWorkspace<double, 5> ws;
  EXPECT_THAT(invalid_argument_message([&] { (void)ws.query(p); }),
              HasSubstr("graspkit::OriginQueryWorkspace::query: points has a non-finite entry "
                        "at (2, 3) = nan"));
  p(2, 3) = 0;
  OriginQueryOptions<double> opt;
  opt.threshold = std::numeric_limits<double>::infinity();
  EXPECT_THAT(invalid_argument_message([&] { (void)origin_query<double, 5>(p, opt); }),
              HasSubstr("options.threshold must be finite, got inf"));
  opt.threshold = 0;
  opt.absolute_tolerance = -1;
  EXPECT_THAT(invalid_argument_message([&] { (void)origin_query<double, 5>(p, opt); }),
              HasSubstr("absolute_tolerance must be finite and >= 0, got -1"));
  opt.absolute_tolerance = 0;
  opt.relative_accuracy = -1e-3;
  EXPECT_THAT(invalid_argument_message([&] { (void)origin_query<double, 5>(p, opt); }),
              HasSubstr("graspkit::origin_query: options.relative_accuracy must be finite and "
                        ">= 0, got -0.001"));
  opt.relative_accuracy = 0;
  opt.max_facets = -5;
  EXPECT_THAT(invalid_argument_message([&] { (void)origin_query<double, 5>(p, opt); }),
              HasSubstr("graspkit::origin_query: options.max_facets must be >= 0, got -5"));
}

}  // namespace
}  // namespace graspkit
