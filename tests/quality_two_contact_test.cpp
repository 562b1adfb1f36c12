// Nguyen's two-contact test and the grasp-matrix measures.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <random>

#include "graspkit/mechanics/grasp_matrix.hpp"
#include "graspkit/quality/ferrari_canny.hpp"
#include "graspkit/quality/grasp_matrix_metrics.hpp"
#include "graspkit/quality/two_contact.hpp"
#include "support/expect_invalid.hpp"

namespace {

using graspkit::test::invalid_argument_message;
using ::testing::HasSubstr;
constexpr unsigned kSeed = 99;

template <typename Scalar>
class TwoContact : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(TwoContact, Scalars);

TYPED_TEST(TwoContact, AntipodalAndTiltedContacts) {
  using S = TypeParam;
  using V = Eigen::Matrix<S, 3, 1>;
  const V p1(S(0.025), 0, 0), p2(S(-0.025), 0, 0);
  const V n1(-1, 0, 0), n2(1, 0, 0);  // inward
  EXPECT_TRUE(graspkit::two_contact_force_closure(p1, n1, p2, n2, S(0.5)));
  // Outward normals (sign respected; Dex-Net's abs() would accept this).
  EXPECT_FALSE(graspkit::two_contact_force_closure(p1, V(-n1), p2, V(-n2), S(0.5)));
  EXPECT_FALSE(graspkit::two_contact_force_closure(p1, n1, p2, V(-n2), S(0.5)));
  // μ = 0: open cones are empty.
  EXPECT_FALSE(graspkit::two_contact_force_closure(p1, n1, p2, n2, S(0)));
  // Tilt n1 by an angle just inside / outside atan(μ).
  const double mu = 0.4;
  const double half = std::atan(mu);
  for (double delta : {-1e-3, 1e-3}) {
    const double a = half + delta;
    const V tilted(S(-std::cos(a)), S(std::sin(a)), 0);
    EXPECT_EQ(graspkit::two_contact_force_closure(p1, tilted, p2, n2, S(mu)), delta < 0)
        << "delta " << delta;
    EXPECT_EQ(graspkit::two_contact_force_closure(p2, n2, p1, tilted, S(mu)), delta < 0)
        << "delta " << delta;
  }
  // Non-unit normals are normalised.
  EXPECT_TRUE(graspkit::two_contact_force_closure(p1, V(S(3) * n1), p2, V(S(0.1) * n2), S(0.5)));
  // Planar (2-vector) version.
  const Eigen::Matrix<S, 2, 1> q1(1, 0), q2(-1, 0), m1(-1, S(0.1)), m2(1, 0);
  EXPECT_TRUE(graspkit::two_contact_force_closure(q1, m1, q2, m2, S(0.2)));
  EXPECT_FALSE(graspkit::two_contact_force_closure(q1, m1, q2, m2, S(0.05)));
}

// Planar wrench set of two contacts with 2 cone edges each: [fx, fy, τ], τ = p × f.
Eigen::Matrix<double, 3, 4> planar_wrenches(const Eigen::Vector2d& p1, const Eigen::Vector2d& n1,
                                            const Eigen::Vector2d& p2, const Eigen::Vector2d& n2,
                                            double mu) {
  Eigen::Matrix<double, 3, 4> W;
  int c = 0;
  for (int k = 0; k < 2; ++k) {
    const Eigen::Vector2d p = k == 0 ? p1 : p2;
    const Eigen::Vector2d n = (k == 0 ? n1 : n2).normalized();
    const Eigen::Vector2d t(-n.y(), n.x());
    for (double s : {1.0, -1.0}) {
      const Eigen::Vector2d f = n + s * mu * t;
      W.col(c++) << f.x(), f.y(), p.x() * f.y() - p.y() * f.x();
    }
  }
  return W;
}

TEST(TwoContact, AgreesWithPlanarFerrariCanny) {
  // Nguyen (1988): a planar two-contact grasp is force closure iff the segment lies inside both
  // friction cones. The planar GWS verdict is an independent check.
  std::mt19937 rng{kSeed};
  std::uniform_real_distribution<double> ang(-3.14159, 3.14159);
  std::uniform_real_distribution<double> tilt(-0.8, 0.8);
  std::uniform_real_distribution<double> mu_d(0.05, 1.0);
  int closed = 0;
  int open = 0;
  for (int t = 0; t < 400; ++t) {
    const double a = ang(rng);
    const Eigen::Vector2d p1(std::cos(a), std::sin(a));
    const Eigen::Vector2d p2 = -p1 + 0.3 * Eigen::Vector2d(tilt(rng), tilt(rng));
    const double t1 = tilt(rng);
    const double t2 = tilt(rng);
    const Eigen::Vector2d n1 = Eigen::Rotation2Dd(t1) * Eigen::Vector2d(-p1);
    const Eigen::Vector2d n2 = Eigen::Rotation2Dd(t2) * Eigen::Vector2d(p1);
    const double mu = mu_d(rng);
    // Skip near-boundary cases.
    const Eigen::Vector2d d = (p2 - p1).normalized();
    const double c = 1 / std::sqrt(1 + mu * mu);
    if (std::abs(n1.normalized().dot(d) - c) < 1e-6 || std::abs(-n2.normalized().dot(d) - c) < 1e-6)
      continue;
    const bool nguyen = graspkit::two_contact_force_closure(p1, n1, p2, n2, mu);
    const auto r = graspkit::ferrari_canny(planar_wrenches(p1, n1, p2, n2, mu));
    EXPECT_EQ(nguyen, r.force_closure) << "seed " << kSeed << " trial " << t;
    (nguyen ? closed : open)++;
  }
  EXPECT_GT(closed, 40);
  EXPECT_GT(open, 40);
}

TEST(TwoContact, BadInputs) {
  const Eigen::Vector3d p1(0.025, 0, 0), p2(-0.025, 0, 0), n1(-1, 0, 0), n2(1, 0, 0);
  EXPECT_THAT(invalid_argument_message(
                  [&] { (void)graspkit::two_contact_force_closure(p1, n1, p1, n2, 0.5); }),
              HasSubstr("graspkit::two_contact_force_closure: contacts coincide"));
  EXPECT_THAT(invalid_argument_message(
                  [&] { (void)graspkit::two_contact_force_closure(p1, n1, p2, n2, -0.1); }),
              HasSubstr("graspkit::two_contact_force_closure: mu must be >= 0, got -0.1"));
  EXPECT_THAT(invalid_argument_message([&] {
                (void)graspkit::two_contact_force_closure(p1, n1, p2, n2,
                                                          std::numeric_limits<double>::quiet_NaN());
              }),
              HasSubstr("mu must be finite, got nan"));
  EXPECT_THAT(invalid_argument_message([&] {
                (void)graspkit::two_contact_force_closure(p1, Eigen::Vector3d::Zero(), p2, n2, 0.5);
              }),
              HasSubstr("n1 must be non-zero"));
  Eigen::Vector3d bad = n2;
  bad(1) = std::numeric_limits<double>::infinity();
  EXPECT_THAT(invalid_argument_message(
                  [&] { (void)graspkit::two_contact_force_closure(p1, n1, p2, bad, 0.5); }),
              HasSubstr("n2 has a non-finite entry at (1, 0) = inf"));
  const Eigen::VectorXd four = Eigen::VectorXd::Ones(4);
  EXPECT_THAT(invalid_argument_message(
                  [&] { (void)graspkit::two_contact_force_closure(four, four, four, four, 0.5); }),
              HasSubstr("p1 must be a 2- or 3-vector, got 4 x 1"));
  const Eigen::VectorXd two = Eigen::VectorXd::Ones(2);
  EXPECT_THAT(invalid_argument_message(
                  [&] { (void)graspkit::two_contact_force_closure(p1, two, p2, n2, 0.5); }),
              HasSubstr("n1 must be a 3-vector, got 2 x 1"));
}

TEST(GraspMatrixMetrics, ClosedFormsAndIndependentEigenvalues) {
  // G = [I | 2I]: G Gᵀ = 5 I → every singular value √5, isotropy 1.
  Eigen::Matrix<double, 6, 12> G;
  G << Eigen::Matrix<double, 6, 6>::Identity(), 2 * Eigen::Matrix<double, 6, 6>::Identity();
  EXPECT_NEAR(graspkit::grasp_sigma_min(G), std::sqrt(5.0), 1e-14);
  EXPECT_NEAR(graspkit::grasp_isotropy(G), 1.0, 1e-14);
  // Fewer columns than rows: σ_min = 0.
  const Eigen::Matrix<double, 6, 3> thin = Eigen::Matrix<double, 6, 3>::Identity();
  EXPECT_EQ(graspkit::grasp_sigma_min(thin), 0.0);
  EXPECT_EQ(graspkit::grasp_isotropy(thin), 0.0);
  EXPECT_EQ(graspkit::grasp_singular_values(thin).size(), 6);
  EXPECT_EQ(graspkit::grasp_isotropy(Eigen::Matrix<double, 6, 6>::Zero()), 0.0);
  // Random hard-finger grasp matrices vs the eigenvalues of G Gᵀ.
  std::mt19937 rng{kSeed};
  std::normal_distribution<double> g(0.0, 1.0);
  for (int t = 0; t < 20; ++t) {
    const int k = 3 + t % 3;
    Eigen::Matrix3Xd p(3, k), n(3, k);
    for (int i = 0; i < k; ++i) {
      p.col(i) = 0.05 * Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
      n.col(i) = -p.col(i);
    }
    graspkit::TorqueOptions<double> torque;
    torque.torque_scale = 0.05;
    const auto Gk = graspkit::grasp_matrix(p, n, graspkit::ContactType::kHardFinger, torque);
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> es(Gk * Gk.transpose());
    const double smin = std::sqrt(std::max(0.0, es.eigenvalues()(0)));
    const double smax = std::sqrt(es.eigenvalues()(5));
    EXPECT_NEAR(graspkit::grasp_sigma_min(Gk), smin, 1e-7 * smax);
    EXPECT_NEAR(graspkit::grasp_isotropy(Gk), smin / smax, 1e-7);
    const Eigen::Matrix<float, 6, Eigen::Dynamic> Gf = Gk.cast<float>();
    EXPECT_NEAR(static_cast<double>(graspkit::grasp_sigma_min(Gf)), smin, 1e-4 * smax);
  }
}

TEST(GraspMatrixMetrics, BadInputs) {
  Eigen::Matrix<double, 6, 6> G = Eigen::Matrix<double, 6, 6>::Identity();
  G(2, 4) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT(invalid_argument_message([&] { (void)graspkit::grasp_sigma_min(G); }),
              HasSubstr("graspkit::grasp_sigma_min: G has a non-finite entry at (2, 4) = nan"));
  EXPECT_THAT(invalid_argument_message([&] { (void)graspkit::grasp_isotropy(G); }),
              HasSubstr("graspkit::grasp_isotropy: G has a non-finite entry"));
  const Eigen::MatrixXd empty(6, 0);
  EXPECT_THAT(invalid_argument_message([&] { (void)graspkit::grasp_singular_values(empty); }),
              HasSubstr("graspkit::grasp_singular_values: G is empty (6 x 0)"));
}

}  // namespace
