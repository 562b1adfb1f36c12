#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "graspkit/core/types.hpp"
#include "graspkit/quality/min_norm_point.hpp"
#include "support/expect_invalid.hpp"
#include "support/qhull_oracle.hpp"

namespace {

using graspkit::test::invalid_argument_message;
using ::testing::HasSubstr;
constexpr unsigned kSeed = 20261213;

// Independent brute force: min over all subsets S (|S| <= d+1) whose affine minimum-norm point
// has non-negative weights (KKT system solved by full-pivot LU in long double).
double brute_force_distance(const Eigen::MatrixXd& P) {
  using LMat = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;
  using LVec = Eigen::Matrix<long double, Eigen::Dynamic, 1>;
  const int d = static_cast<int>(P.rows());
  const int n = static_cast<int>(P.cols());
  double best = std::numeric_limits<double>::infinity();
  const int kmax = std::min(n, d + 1);
  std::vector<int> idx;
  for (int mask = 1; mask < (1 << n); ++mask) {
    idx.clear();
    for (int j = 0; j < n; ++j)
      if (mask & (1 << j)) idx.push_back(j);
    const int k = static_cast<int>(idx.size());
    if (k > kmax) continue;
    LMat K = LMat::Zero(k + 1, k + 1);
    for (int a = 0; a < k; ++a) {
      for (int b = 0; b < k; ++b)
        K(a, b) = static_cast<long double>(P.col(idx[a]).dot(P.col(idx[b])));
      K(a, k) = 1;
      K(k, a) = 1;
    }
    Eigen::FullPivLU<LMat> lu(K);
    if (lu.rank() < k + 1) continue;  // affinely dependent subset
    LVec rhs = LVec::Zero(k + 1);
    rhs(k) = 1;
    const LVec sol = lu.solve(rhs);
    bool ok = true;
    Eigen::VectorXd x = Eigen::VectorXd::Zero(d);
    for (int a = 0; a < k; ++a) {
      if (sol(a) < -1e-12L) ok = false;
      x += static_cast<double>(sol(a)) * P.col(idx[a]);
    }
    if (ok) best = std::min(best, x.norm());
  }
  return best;
}

TEST(MinNormPoint, ClosedForms) {
  Eigen::Matrix2d seg;
  seg << 1, 1, -1, 1;  // points (1,-1), (1,1)
  auto r = graspkit::min_norm_point(seg);
  EXPECT_NEAR(r.distance, 1.0, 1e-14);
  EXPECT_NEAR(r.point(0), 1.0, 1e-14);
  EXPECT_NEAR(r.point(1), 0.0, 1e-14);
  EXPECT_TRUE(r.converged);
  EXPECT_EQ(r.support, (std::vector<int>{0, 1}));

  // Standard simplex in 6-D: nearest point (1/6, ..., 1/6), distance 1/sqrt(6).
  const graspkit::Matrix6X<double> E = Eigen::Matrix<double, 6, 6>::Identity();
  auto s = graspkit::min_norm_point(E);
  EXPECT_NEAR(s.distance, 1.0 / std::sqrt(6.0), 1e-14);
  EXPECT_EQ(s.support.size(), 6u);
  for (double w : s.weights) EXPECT_NEAR(w, 1.0 / 6.0, 1e-14);

  // Cross-polytope contains the origin.
  Eigen::Matrix<double, 3, 6> X;
  X << Eigen::Matrix3d::Identity(), -Eigen::Matrix3d::Identity();
  EXPECT_NEAR(graspkit::min_norm_point(X).distance, 0.0, 1e-15);

  // A single point.
  Eigen::Vector3d p(3, 4, 0);
  EXPECT_DOUBLE_EQ(graspkit::min_norm_point(p).distance, 5.0);
  // distance_to_hull from a query point.
  EXPECT_NEAR(graspkit::distance_to_hull(X, Eigen::Vector3d(2, 0, 0)), 1.0, 1e-14);
  EXPECT_NEAR(graspkit::distance_to_hull(X, Eigen::Vector3d(1, 1, 1)), std::sqrt(3.0) * 2.0 / 3.0,
              1e-14);
}

TEST(MinNormPoint, MatchesBruteForceInDimensions2To6) {
  std::mt19937 rng{kSeed};
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> shift(-2.0, 2.0);
  for (int d = 2; d <= 6; ++d) {
    for (int trial = 0; trial < 25; ++trial) {
      const int n = 1 + static_cast<int>(rng() % 11);
      Eigen::MatrixXd P(d, n);
      for (Eigen::Index i = 0; i < P.size(); ++i) P.data()[i] = g(rng);
      Eigen::VectorXd c(d);
      for (int i = 0; i < d; ++i) c(i) = shift(rng);
      P.colwise() += c;
      const auto r = graspkit::min_norm_point(P);
      const double bf = brute_force_distance(P);
      EXPECT_NEAR(r.distance, bf, 1e-10) << "seed " << kSeed << " d " << d << " trial " << trial;
      EXPECT_TRUE(r.converged);
      // The returned weights reproduce the point.
      Eigen::VectorXd x = Eigen::VectorXd::Zero(d);
      double sum = 0;
      for (std::size_t k = 0; k < r.support.size(); ++k) {
        EXPECT_GE(r.weights[k], 0.0);
        x += r.weights[k] * P.col(r.support[k]);
        sum += r.weights[k];
      }
      EXPECT_NEAR(sum, 1.0, 1e-12);
      EXPECT_LT((x - r.point).norm(), 1e-12);
      EXPECT_LE(static_cast<int>(r.support.size()), d + 1);
    }
  }
}

TEST(MinNormPoint, OptimalityCertificateOnLargeSets) {
  // For many points the nearest point x satisfies x.p_j >= |x|^2 for every j (Wolfe's test).
  std::mt19937 rng{kSeed + 1};
  std::normal_distribution<double> g(0.0, 1.0);
  for (int trial = 0; trial < 40; ++trial) {
    graspkit::Matrix6X<double> P(6, 200);
    for (Eigen::Index i = 0; i < P.size(); ++i) P.data()[i] = g(rng);
    P.colwise() += graspkit::Vector6<double>::Constant(trial % 2 ? 2.5 : 0.3);
    const auto r = graspkit::min_norm_point(P);
    const double xx = r.point.squaredNorm();
    const double smax = P.colwise().squaredNorm().maxCoeff();
    EXPECT_GE((P.transpose() * r.point).minCoeff(), xx - 1e-11 * smax) << "trial " << trial;
    EXPECT_TRUE(r.converged);
    // The Qhull facets give a lower bound: dist >= max_f (-b_f).
    const auto hull = graspkit::test::qhull_hull(P);
    ASSERT_TRUE(hull.ok()) << hull.message;
    EXPECT_GE(r.distance, -hull.origin_margin() - 1e-12);
    if (hull.origin_margin() > 1e-9) {
      EXPECT_LT(r.distance, 1e-12);
    }
    if (hull.origin_margin() < -1e-9) {
      EXPECT_GT(r.distance, 0.0);
    }
  }
}

TEST(MinNormPoint, PermutationInvariantAndFloat) {
  std::mt19937 rng{kSeed + 2};
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::Matrix<double, 4, 30> P;
  for (Eigen::Index i = 0; i < P.size(); ++i) P.data()[i] = g(rng) + 1.5;
  const double d0 = graspkit::min_norm_point(P).distance;
  std::vector<int> perm(30);
  for (int i = 0; i < 30; ++i) perm[i] = i;
  std::shuffle(perm.begin(), perm.end(), rng);
  Eigen::Matrix<double, 4, 30> Q;
  for (int i = 0; i < 30; ++i) Q.col(i) = P.col(perm[i]);
  EXPECT_NEAR(graspkit::min_norm_point(Q).distance, d0, 1e-12);
  const Eigen::Matrix<float, 4, 30> Pf = P.cast<float>();
  const auto rf = graspkit::min_norm_point(Pf);
  EXPECT_NEAR(static_cast<double>(rf.distance), d0, 1e-5);
  EXPECT_TRUE(rf.converged);
}

TEST(MinNormPoint, DegenerateInputs) {
  // Duplicated points, collinear points in 6-D, a flat (rank-5) set around the origin.
  graspkit::Matrix6X<double> P(6, 8);
  P.setZero();
  for (int j = 0; j < 8; ++j) P(0, j) = 1.0 + (j % 2);
  EXPECT_NEAR(graspkit::min_norm_point(P).distance, 1.0, 1e-14);
  graspkit::Matrix6X<double> F(6, 10);
  F.setZero();
  for (int j = 0; j < 5; ++j) {
    F(j, 2 * j) = 1;
    F(j, 2 * j + 1) = -1;
  }
  EXPECT_NEAR(graspkit::min_norm_point(F).distance, 0.0, 1e-15);
  F.row(5).setConstant(0.25);  // lift the flat set off the origin
  EXPECT_NEAR(graspkit::min_norm_point(F).distance, 0.25, 1e-14);
}

TEST(MinNormPoint, BadInputs) {
  Eigen::Matrix3Xd empty(3, 0);
  EXPECT_THAT(invalid_argument_message([&] { (void)graspkit::min_norm_point(empty); }),
              HasSubstr("graspkit::min_norm_point: points is empty"));
  Eigen::Matrix3d P = Eigen::Matrix3d::Identity();
  P(1, 2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT(invalid_argument_message([&] { (void)graspkit::min_norm_point(P); }),
              HasSubstr("graspkit::min_norm_point: points has a non-finite entry at (1, 2)"));
  graspkit::MinNormPointOptions<double> o;
  o.relative_tolerance = -1;
  EXPECT_THAT(invalid_argument_message(
                  [&] { (void)graspkit::min_norm_point(Eigen::Matrix3d::Identity(), o); }),
              HasSubstr("relative_tolerance must be >= 0, got -1"));
  EXPECT_THAT(invalid_argument_message([&] {
                (void)graspkit::distance_to_hull(Eigen::MatrixXd::Identity(3, 3),
                                                 Eigen::VectorXd::Zero(2));
              }),
              HasSubstr("graspkit::distance_to_hull: query must be a 3-vector, got 2 x 1"));
}

}  // namespace
