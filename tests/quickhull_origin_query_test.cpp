// origin_query: agreement with the full hull (ε to 1e-9 relative, same verdict), early exit,
// degenerate and bad input.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

#include "graspkit/geometry/origin_query.hpp"
#include "graspkit/geometry/quickhull.hpp"
#include "quickhull_test_util.hpp"
#include "support/point_sets.hpp"

namespace graspkit {
namespace {

using ::testing::HasSubstr;
constexpr unsigned kSeed = 97531;

template <typename F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "<no exception>";
}

void expect_agrees(const Eigen::MatrixXd& w, const std::string& what) {
  const auto h = quickhull<double, 6>(w);
  const auto q = origin_query<double, 6>(w);
  if (h.status() != HullStatus::kOk) {
    EXPECT_EQ(q.status, OriginStatus::kLowerDimensional) << what;
    EXPECT_EQ(q.affine_rank, h.affine_rank()) << what;
    return;
  }
  const double eps = h.min_offset();
  if (eps > 1e-12) {
    EXPECT_EQ(q.status, OriginStatus::kInside) << what;
    EXPECT_TRUE(q.exact) << what;
    EXPECT_NEAR(q.margin_lower, eps, 1e-9 * eps) << what;
    EXPECT_EQ(q.margin_lower, q.margin_upper) << what;
    EXPECT_NEAR(q.normal.norm(), 1.0, 1e-12) << what;
    // the reported normal supports the points at the margin
    EXPECT_NEAR((q.normal.transpose() * w).maxCoeff(), q.margin_upper, 1e-12) << what;
  } else if (eps < -1e-12) {
    EXPECT_EQ(q.status, OriginStatus::kOutside) << what;
    EXPECT_LT(q.margin_upper, 0.0) << what;
    EXPECT_GE(q.margin_upper, eps - 1e-12) << what;  // a facet offset is >= the min offset
  }
}

TEST(OriginQuery, AgreesWithFullHullOnGraspSets) {
  std::mt19937 rng{kSeed};
  for (int t = 0; t < 40; ++t) {
    const auto g = test::random_grasp(rng);
    expect_agrees(g.wrenches, g.description);
  }
  for (int k = 3; k <= 4; ++k)
    for (int t = 0; t < 5; ++t)
      expect_agrees(test::sphere_grasp(k, rng, 0.5, 8, t % 2 ? 0.2 : 0.0), "sphere grasp");
  expect_agrees(test::dexnet_set(), "dexnet");
  const auto q = origin_query<double, 6>(test::dexnet_set());
  EXPECT_NEAR(q.margin_lower, 0.0390986298, 1e-10);
}

TEST(OriginQuery, AgreesWithFullHullOnRandomSets) {
  std::mt19937 rng{kSeed};
  for (int t = 0; t < 30; ++t) {
    Eigen::MatrixXd p = test::ball(6, 30 + t, rng);
    p.colwise() += Eigen::VectorXd::Constant(6, 0.15 * (t % 5));  // origin inside → outside
    expect_agrees(p, "ball " + std::to_string(t));
  }
}

TEST(OriginQuery, OtherDimensionsAndFloat) {
  std::mt19937 rng{kSeed};
  for (int d = 2; d <= 5; ++d) {
    const Eigen::MatrixXd p = test::cube(d, 50, rng);
    const auto h = quickhull<double, Eigen::Dynamic>(p);
    const auto q = origin_query<double, Eigen::Dynamic>(p);
    ASSERT_EQ(q.status, OriginStatus::kInside) << d;
    EXPECT_NEAR(q.margin_lower, h.min_offset(), 1e-9 * h.min_offset()) << d;
    const Eigen::MatrixXf pf = p.cast<float>();
    const auto qf = origin_query<float, Eigen::Dynamic>(pf);
    EXPECT_NEAR(qf.margin_lower, h.min_offset(), 1e-5) << d;
  }
}

TEST(OriginQuery, EarlyExitDecidesThreshold) {
  const Eigen::MatrixXd w = test::dexnet_set();
  OriginQueryOptions<double> opt;
  opt.early_exit = true;
  opt.threshold = 0.01;  // ε = 0.039 > 0.01
  const auto a = origin_query<double, 6>(w, opt);
  EXPECT_EQ(a.status, OriginStatus::kInside);
  EXPECT_GT(a.margin_lower, 0.01);
  EXPECT_LE(a.margin_lower, 0.0390986298 + 1e-12);
  EXPECT_GE(a.margin_upper, 0.0390986298 - 1e-12);
  opt.threshold = 0.1;  // ε < 0.1
  const auto b = origin_query<double, 6>(w, opt);
  EXPECT_LE(b.margin_upper, 0.1);
  EXPECT_GE(b.margin_upper, 0.0390986298 - 1e-12);
  EXPECT_LE(b.margin_lower, 0.0390986298 + 1e-12);
}

TEST(OriginQuery, DegenerateInput) {
  const Eigen::MatrixXd w = test::two_hard_finger_rank5();
  const auto q = origin_query<double, 6>(w);
  EXPECT_EQ(q.status, OriginStatus::kLowerDimensional);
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
}

TEST(OriginQuery, WorkspaceReuse) {
  std::mt19937 rng{kSeed};
  OriginQueryWorkspace<double, 6> ws;
  const Eigen::MatrixXd a = test::dexnet_set();
  const Eigen::MatrixXd b = test::ball(6, 40, rng);
  const auto qa = origin_query<double, 6>(a);
  const auto qb = origin_query<double, 6>(b);
  for (int rep = 0; rep < 3; ++rep) {
    EXPECT_EQ(ws.query(a).margin_lower, qa.margin_lower);
    EXPECT_EQ(ws.query(b).margin_lower, qb.margin_lower);
  }
}

TEST(OriginQuery, BadInputThrows) {
  Eigen::MatrixXd p = Eigen::MatrixXd::Random(5, 10);
  EXPECT_THAT(error_of([&] { (void)origin_query<double, 6>(p); }),
              HasSubstr("graspkit::origin_query: points must have Dim = 6 rows"));
  Eigen::MatrixXd one(1, 3);
  one << 1, 2, 3;
  EXPECT_THAT(error_of([&] { (void)origin_query<double, Eigen::Dynamic>(one); }),
              HasSubstr("must be in 2..8, got 1"));
  p(2, 3) = std::numeric_limits<double>::quiet_NaN();
  OriginQueryWorkspace<double, 5> ws;
  EXPECT_THAT(error_of([&] { (void)ws.query(p); }),
              HasSubstr("graspkit::OriginQueryWorkspace::query: points has a non-finite entry "
                        "at (2, 3) = nan"));
  p(2, 3) = 0;
  OriginQueryOptions<double> opt;
  opt.threshold = std::numeric_limits<double>::infinity();
  EXPECT_THAT(error_of([&] { (void)origin_query<double, 5>(p, opt); }),
              HasSubstr("options.threshold must be finite, got inf"));
  opt.threshold = 0;
  opt.absolute_tolerance = -1;
  EXPECT_THAT(error_of([&] { (void)origin_query<double, 5>(p, opt); }),
              HasSubstr("absolute_tolerance must be finite and >= 0, got -1"));
}

}  // namespace
}  // namespace graspkit
