// Closed forms and bad inputs of ferrari_canny / is_force_closure / gws_volume.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <string>

#include "graspkit/mechanics/contact_wrenches.hpp"
#include "graspkit/mechanics/wrench_space.hpp"
#include "graspkit/quality/ferrari_canny.hpp"
#include "graspkit/quality/force_closure.hpp"
#include "graspkit/quality/gws_volume.hpp"
#include "support/expect_invalid.hpp"
#include "support/grasp_sets.hpp"
#include "support/point_sets.hpp"
#include "support/qhull_oracle.hpp"

namespace {

using graspkit::QualityAlgorithm;
using graspkit::QualityStatus;
using ::testing::HasSubstr;

using graspkit::test::invalid_argument_message;

const QualityAlgorithm kAlgorithms[] = {QualityAlgorithm::kAuto, QualityAlgorithm::kFullHull,
                                        QualityAlgorithm::kExpansion};

// Planar antipodal grasp: contacts (±a, 0), inward normals (∓1, 0), 2 cone edges each, wrenches
// [fx, fy, τ/ρ]. The four wrenches (∓1, ±μ, ±c), c = aμ/ρ, form a vertex-transitive tetrahedron
// with ε = μc / sqrt(μ²c² + c² + μ²) (derived in docs/quality.md).
template <typename Scalar>
Eigen::Matrix<Scalar, 3, Eigen::Dynamic> planar_antipodal(Scalar mu, Scalar a, Scalar rho) {
  Eigen::Matrix<Scalar, 3, Eigen::Dynamic> W(3, 4);
  const Scalar c = a * mu / rho;
  W << -1, -1, 1, 1, mu, -mu, mu, -mu, c, -c, -c, c;
  return W;
}

template <typename Scalar>
class QualityClosedForm : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(QualityClosedForm, Scalars);

TYPED_TEST(QualityClosedForm, PlanarAntipodalTetrahedron) {
  using S = TypeParam;
  const double tol = std::is_same<S, float>::value ? 1e-6 : 1e-14;
  for (double mu : {0.2, 0.5, 1.0}) {
    for (double rho : {0.05, 1.0}) {
      const double a = 0.05;
      const double c = a * mu / rho;
      const double expected = mu * c / std::sqrt(mu * mu * c * c + c * c + mu * mu);
      const auto W = planar_antipodal<S>(S(mu), S(a), S(rho));
      for (auto alg : kAlgorithms) {
        graspkit::QualityOptions<S> o;
        o.algorithm = alg;
        const auto r = graspkit::ferrari_canny(W, o);
        EXPECT_EQ(r.status, QualityStatus::kForceClosure);
        EXPECT_TRUE(r.force_closure);
        EXPECT_NEAR(static_cast<double>(r.epsilon), expected, tol * 4) << "mu " << mu;
        const S as_scalar = r;  // operator Scalar()
        EXPECT_EQ(as_scalar, r.epsilon);
        EXPECT_EQ(r.affine_rank, 3);
        EXPECT_TRUE(graspkit::is_force_closure(W, o));
        // Dynamic-row version agrees.
        const Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic> Wd = W;
        EXPECT_EQ(graspkit::ferrari_canny(Wd, o).epsilon, r.epsilon);
      }
    }
  }
}

TYPED_TEST(QualityClosedForm, TwoDimensionalSquareAndCrossPolytopes) {
  using S = TypeParam;
  const double tol = std::is_same<S, float>::value ? 1e-6 : 1e-14;
  Eigen::Matrix<S, 2, 4> sq;
  sq << 1, -1, 0, 0, 0, 0, 1, -1;  // diamond: ε = 1/√2
  EXPECT_NEAR(static_cast<double>(graspkit::ferrari_canny(sq).epsilon), 1 / std::sqrt(2.0), tol);
  // 6-D cross-polytope ±e_i: ε = 1/√6; hypercube corners: ε = 1.
  const auto X = graspkit::test::cross_polytope_points(6).cast<S>().eval();
  const graspkit::Matrix6X<S> X6 = X;
  EXPECT_NEAR(static_cast<double>(graspkit::ferrari_canny(X6).epsilon), 1 / std::sqrt(6.0), tol);
  graspkit::Matrix6X<S> C(6, 64);
  for (int c = 0; c < 64; ++c)
    for (int i = 0; i < 6; ++i) C(i, c) = ((c >> i) & 1) ? S(1) : S(-1);
  for (auto alg : kAlgorithms) {
    graspkit::QualityOptions<S> o;
    o.algorithm = alg;
    EXPECT_NEAR(static_cast<double>(graspkit::ferrari_canny(C, o).epsilon), 1.0, tol);
    // Shifted cube: the origin 0.5 outside the face x0 = -1 → distance 0.5 exactly.
    graspkit::Matrix6X<S> Cs = C;
    Cs.row(0).array() += S(1.5);
    const auto r = graspkit::ferrari_canny(Cs, o);
    EXPECT_EQ(r.status, QualityStatus::kOriginOutside);
    EXPECT_NEAR(static_cast<double>(r.distance_outside), 0.5, tol);
    EXPECT_NEAR(static_cast<double>(r.signed_margin), -0.5, tol);
    // Touching: the origin on a face.
    Cs.row(0).array() -= S(0.5);
    const auto b = graspkit::ferrari_canny(Cs, o);
    EXPECT_EQ(b.status, QualityStatus::kOriginOnBoundary);
    EXPECT_FALSE(b.force_closure);
    EXPECT_EQ(b.epsilon, S(0));
  }
  EXPECT_NEAR(static_cast<double>(graspkit::gws_volume(C)), 64.0, 64 * tol);
  EXPECT_NEAR(static_cast<double>(graspkit::gws_volume(X6)), 64.0 / 720.0, tol);
}

TEST(QualityClosedForm, FrictionlessContactsOnASphereAreRankThree) {
  // Frictionless contacts on a sphere: forces along −p, torques p × (−p) = 0 → rank ≤ 3.
  graspkit::ContactModel<double> model;
  model.type = graspkit::ContactType::kFrictionless;
  Eigen::Matrix3Xd p(3, 4);
  p << 1, -1, -1, 1, 1, -1, 1, -1, 1, 1, -1, -1;  // regular tetrahedron
  p *= 0.05 / std::sqrt(3.0);
  const Eigen::Matrix3Xd n = -p;
  const auto W = graspkit::contact_wrenches(p, n, model);
  for (auto alg : kAlgorithms) {
    graspkit::QualityOptions<double> o;
    o.algorithm = alg;
    const auto r = graspkit::ferrari_canny(W, o);
    EXPECT_EQ(r.status, QualityStatus::kTooFewWrenches);
    EXPECT_EQ(r.affine_rank, 3);
  }
  // Eight frictionless contacts (cube corners): still rank 3, lower-dimensional.
  Eigen::Matrix3Xd q(3, 8);
  for (int c = 0; c < 8; ++c)
    for (int i = 0; i < 3; ++i) q(i, c) = ((c >> i) & 1) ? 0.03 : -0.03;
  const auto W8 = graspkit::contact_wrenches(q, Eigen::Matrix3Xd(-q), model);
  const auto r8 = graspkit::ferrari_canny(W8);
  EXPECT_EQ(r8.status, QualityStatus::kLowerDimensional);
  EXPECT_EQ(r8.affine_rank, 3);
  EXPECT_LT(r8.distance_outside, 1e-15);  // the origin (sum of opposite forces) is inside
  EXPECT_FALSE(graspkit::is_force_closure(W8));
  EXPECT_EQ(graspkit::gws_volume(W8), 0.0);
  // With friction the tetrahedral grasp closes (Qhull agrees).
  model.type = graspkit::ContactType::kHardFinger;
  const auto Wf = graspkit::contact_wrenches(p, n, model);
  const auto rf = graspkit::ferrari_canny(Wf);
  EXPECT_TRUE(rf.force_closure);
  const auto q4 = graspkit::test::qhull_hull(Wf);
  ASSERT_TRUE(q4.ok());
  EXPECT_NEAR(rf.epsilon, q4.origin_margin(), 1e-9 * rf.epsilon);
  EXPECT_NEAR(graspkit::gws_volume(Wf), q4.volume, 1e-9 * q4.volume);
}

TEST(QualityClosedForm, FrictionlessFailuresAndOneSidedGrasps) {
  graspkit::ContactModel<double> model;
  model.type = graspkit::ContactType::kFrictionless;
  // Two frictionless antipodal fingers: 2 wrenches → too few.
  Eigen::Matrix3Xd p(3, 2);
  p << 0.05, -0.05, 0, 0, 0, 0;
  const auto W = graspkit::contact_wrenches(p, Eigen::Matrix3Xd(-p), model);
  EXPECT_EQ(graspkit::ferrari_canny(W).status, QualityStatus::kTooFewWrenches);
  // Hard fingers all on one face of a box push in +z only: every edge has f_z = 1, so W lies in
  // the hyperplane f_z = 1 (rank 5) at distance exactly 1 from the origin: the symmetric
  // combination with zero tangential force and zero torque reaches (0, 0, 1, 0, 0, 0).
  model.type = graspkit::ContactType::kHardFinger;
  Eigen::Matrix3Xd q(3, 4);
  q << 0.01, -0.01, 0.01, -0.01, 0.01, 0.01, -0.01, -0.01, 0, 0, 0, 0;
  const Eigen::Matrix3Xd nz = Eigen::Vector3d::UnitZ().replicate(1, 4);
  const auto Wq = graspkit::contact_wrenches(q, nz, model);
  for (auto alg : kAlgorithms) {
    graspkit::QualityOptions<double> o;
    o.algorithm = alg;
    const auto r = graspkit::ferrari_canny(Wq, o);
    EXPECT_EQ(r.status, QualityStatus::kLowerDimensional);
    EXPECT_EQ(r.affine_rank, 5);
    EXPECT_NEAR(r.distance_outside, 1.0, 1e-12);
    EXPECT_NEAR(r.signed_margin, -1.0, 1e-12);
    EXPECT_FALSE(graspkit::is_force_closure(Wq, o));
  }
  // Tilt one normal: full-dimensional, still pushing only upwards → origin outside; the
  // minimum-norm distance is the exact distance (checked against Wolfe's optimality test).
  Eigen::Matrix3Xd nt = nz;
  nt.col(0) = Eigen::Vector3d(0.3, 0.1, 1).normalized();
  const auto Wt = graspkit::contact_wrenches(q, nt, model);
  for (auto alg : kAlgorithms) {
    graspkit::QualityOptions<double> o;
    o.algorithm = alg;
    const auto r = graspkit::ferrari_canny(Wt, o);
    EXPECT_EQ(r.status, QualityStatus::kOriginOutside);
    const auto mnp = graspkit::min_norm_point(Wt);
    EXPECT_EQ(r.distance_outside, mnp.distance);
    EXPECT_GE((Wt.transpose() * mnp.point).minCoeff(), mnp.point.squaredNorm() - 1e-12);
    EXPECT_LE(r.signed_margin, 0.0);
    EXPECT_GE(r.signed_margin, -r.distance_outside - 1e-12);
  }
}

TEST(QualityClosedForm, TwoHardFingersLowerDimensional) {
  const auto W = graspkit::test::two_hard_finger_rank5();
  for (auto alg : kAlgorithms) {
    graspkit::QualityOptions<double> o;
    o.algorithm = alg;
    const auto r = graspkit::ferrari_canny(W, o);
    EXPECT_EQ(r.status, QualityStatus::kLowerDimensional);
    EXPECT_EQ(r.affine_rank, 5);
    EXPECT_EQ(r.num_facets, 0);
  }
}

TEST(QualityClosedForm, DexNetModeReproducesDexNetEpsilon) {
  // Dex-Net: two soft contacts at x = ±0.025 m, inward normals ∓x, μ 0.5, 8 edges, r = 0.005,
  // torque_scaling 1000 → ε = 0.039098631 (Dex-Net, cvxopt abstol 1e-7); exact 0.0390986298.
  graspkit::ContactModel<double> model = graspkit::test::dexnet_soft_finger_model();
  model.friction = 0.5;
  model.num_edges = 8;
  model.finger_radius = 0.005;
  model.tangent_rule = graspkit::TangentBasisRule::kReferenceDirection;
  model.tangent_reference = Eigen::Vector3d::UnitX();
  const auto W = graspkit::test::dexnet_two_finger_wrenches(model);
  ASSERT_EQ(W.cols(), 20);
  for (auto alg : kAlgorithms) {
    graspkit::QualityOptions<double> o;
    o.algorithm = alg;
    const auto r = graspkit::ferrari_canny(W, o);
    EXPECT_EQ(r.status, QualityStatus::kForceClosure);
    EXPECT_NEAR(r.epsilon, 0.0390986298, 5e-10);
    EXPECT_NEAR(r.epsilon, 0.039098631, 2e-9);  // Dex-Net's published value
  }
  // The test-support builder (its own tangent basis) gives the same ε: rotating both contacts'
  // tangent frames by one angle about the grasp axis is a symmetry of this grasp.
  EXPECT_NEAR(graspkit::ferrari_canny(graspkit::test::dexnet_two_soft_fingers()).epsilon,
              0.0390986298, 5e-10);
  // Without torsion columns (hard fingers) the same grasp is rank 5.
  model.type = graspkit::ContactType::kHardFinger;
  EXPECT_EQ(graspkit::ferrari_canny(graspkit::test::dexnet_two_finger_wrenches(model)).status,
            QualityStatus::kLowerDimensional);
}

// The float-rounded Dex-Net set: the full Quickhull builds an invalid hull here (known hull bug
// B5: a facet with normal ≈ e_τx and offset 3e-12 that a torsion column violates by 0.0393);
// the default path (origin query, whose proven bounds also guard the hull fallback) does not.
TEST(QualityClosedForm, DexNetModeInFloat) {
  const graspkit::Matrix6X<float> Wf = graspkit::test::dexnet_two_soft_fingers().cast<float>();
  const auto r = graspkit::ferrari_canny(Wf);
  EXPECT_TRUE(r.force_closure);
  EXPECT_NEAR(static_cast<double>(r.epsilon), 0.0390986298, 1e-6);
  EXPECT_TRUE(graspkit::is_force_closure(Wf));
}

TEST(QualityClosedForm, DexNetTorsionColumnsPutTheOriginOnTheBoundary) {
  // One soft finger: origin in the hull (torsion ±) but on its boundary → not force closure.
  const graspkit::ContactModel<double> model = graspkit::test::dexnet_soft_finger_model();
  const graspkit::TorqueOptions<double> torque = graspkit::test::dexnet_torque_options();
  Eigen::Matrix3Xd p(3, 3);
  p << 0.025, 0.0, -0.02, 0, 0.025, 0.0, 0, 0, 0.01;
  Eigen::Matrix3Xd n(3, 3);
  n << -1, 0, 0.3, 0, -1, 0, 0, 0, -1;  // no opposing contact along +x: cannot push back
  const auto W = graspkit::contact_wrenches(p, n, model, torque);
  const auto r = graspkit::ferrari_canny(W);
  EXPECT_FALSE(r.force_closure);
  EXPECT_TRUE(r.status == QualityStatus::kOriginOnBoundary ||
              r.status == QualityStatus::kLowerDimensional)
      << graspkit::to_string(r.status);
  EXPECT_LT(r.distance_outside, 1e-12);
}

TEST(QualityClosedForm, WrenchSpaceOverloadsL1AndLinf) {
  graspkit::ContactModel<double> model;
  model.friction = 0.6;
  model.num_edges = 6;
  Eigen::Matrix3Xd p(3, 3);
  const double r0 = 0.05;
  for (int i = 0; i < 3; ++i) {
    const double a = 2 * graspkit::test::kPi * i / 3;
    p.col(i) = r0 * Eigen::Vector3d(std::cos(a), std::sin(a), 0);
  }
  graspkit::TorqueOptions<double> torque;
  torque.torque_scale = r0;
  const auto l1 = graspkit::l1_wrench_space(p, Eigen::Matrix3Xd(-p), model, torque);
  const auto linf = graspkit::linf_wrench_space(p, Eigen::Matrix3Xd(-p), model, torque);
  const auto q1 = graspkit::ferrari_canny(l1);
  const auto qinf = graspkit::ferrari_canny(linf);
  EXPECT_EQ(q1.epsilon, graspkit::ferrari_canny(l1.wrenches).epsilon);
  ASSERT_TRUE(q1.force_closure);
  ASSERT_TRUE(qinf.force_closure);
  // GWS_L1 ⊂ GWS_L∞ (each L1 point is a convex combination of Minkowski points) → Q∞ ≥ Q1.
  EXPECT_GE(qinf.epsilon, q1.epsilon);
  const auto q = graspkit::test::qhull_hull(linf.wrenches);
  ASSERT_TRUE(q.ok());
  EXPECT_NEAR(qinf.epsilon, q.origin_margin(), 1e-9 * qinf.epsilon);
  EXPECT_EQ(graspkit::is_force_closure(linf), true);
  EXPECT_NEAR(graspkit::gws_volume(linf), q.volume, 1e-9 * q.volume);
  EXPECT_GT(graspkit::gws_volume(linf), graspkit::gws_volume(l1));
}

TEST(QualityBadInput, MessagesNameFunctionAndValue) {
  graspkit::Matrix6X<double> W = graspkit::test::dexnet_two_soft_fingers();
  W(3, 5) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT(invalid_argument_message([&] { (void)graspkit::ferrari_canny(W); }),
              HasSubstr("graspkit::ferrari_canny: W has a non-finite entry at (3, 5) = nan"));
  EXPECT_THAT(invalid_argument_message([&] { (void)graspkit::is_force_closure(W); }),
              HasSubstr("graspkit::is_force_closure: W has a non-finite entry at (3, 5)"));
  W(3, 5) = std::numeric_limits<double>::infinity();
  EXPECT_THAT(invalid_argument_message([&] { (void)graspkit::gws_volume(W); }),
              HasSubstr("graspkit::gws_volume: W has a non-finite entry at (3, 5) = inf"));
  const Eigen::MatrixXd seven = Eigen::MatrixXd::Ones(7, 10);
  EXPECT_THAT(invalid_argument_message([&] { (void)graspkit::ferrari_canny(seven); }),
              HasSubstr("graspkit::ferrari_canny: W must have 2 to 6 rows (the wrench "
                        "dimension), got 7"));
  const Eigen::MatrixXd one = Eigen::MatrixXd::Ones(1, 10);
  EXPECT_THAT(invalid_argument_message([&] { (void)graspkit::is_force_closure(one); }),
              HasSubstr("W must have 2 to 6 rows (the wrench dimension), got 1"));
  const graspkit::Matrix6X<double> empty(6, 0);
  EXPECT_THAT(invalid_argument_message([&] { (void)graspkit::ferrari_canny(empty); }),
              HasSubstr("graspkit::ferrari_canny: W is empty (6 x 0)"));
  graspkit::QualityOptions<double> o;
  o.relative_tolerance = -1e-3;
  const auto good = graspkit::test::dexnet_two_soft_fingers();
  EXPECT_THAT(invalid_argument_message([&] { (void)graspkit::ferrari_canny(good, o); }),
              HasSubstr("options.relative_tolerance must be finite and >= 0, got -0.001"));
  o.relative_tolerance = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT(invalid_argument_message([&] { (void)graspkit::is_force_closure(good, o); }),
              HasSubstr("options.relative_tolerance must be finite and >= 0, got nan"));
  graspkit::QualityOptions<float> of;
  of.algorithm = static_cast<QualityAlgorithm>(42);
  const graspkit::Matrix6X<float> gf = good.cast<float>();
  EXPECT_THAT(invalid_argument_message([&] { (void)graspkit::ferrari_canny(gf, of); }),
              HasSubstr("options.algorithm is not a QualityAlgorithm value: 42"));
}

TEST(QualityStatusNames, ToString) {
  EXPECT_STREQ(graspkit::to_string(QualityStatus::kForceClosure), "kForceClosure");
  EXPECT_STREQ(graspkit::to_string(QualityStatus::kOriginOutside), "kOriginOutside");
  EXPECT_STREQ(graspkit::to_string(QualityStatus::kOriginOnBoundary), "kOriginOnBoundary");
  EXPECT_STREQ(graspkit::to_string(QualityStatus::kLowerDimensional), "kLowerDimensional");
  EXPECT_STREQ(graspkit::to_string(QualityStatus::kTooFewWrenches), "kTooFewWrenches");
  EXPECT_STREQ(graspkit::to_string(QualityAlgorithm::kAuto), "kAuto");
  EXPECT_STREQ(graspkit::to_string(QualityAlgorithm::kFullHull), "kFullHull");
  EXPECT_STREQ(graspkit::to_string(QualityAlgorithm::kExpansion), "kExpansion");
}

}  // namespace
