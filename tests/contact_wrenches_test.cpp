#include "graspkit/mechanics/contact_wrenches.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "graspkit/mechanics/friction_cone.hpp"
#include "support/eigen_compare.hpp"
#include "support/expect_invalid.hpp"
#include "support/qhull_oracle.hpp"

namespace graspkit {
namespace {

using ::testing::HasSubstr;

constexpr unsigned kSeed = 4242;
constexpr double kPi = 3.14159265358979323846;

using graspkit::test::invalid_argument_message;

template <typename Scalar>
Scalar tol() {
  return std::is_same_v<Scalar, float> ? Scalar(2e-5) : Scalar(1e-12);
}

template <typename Scalar>
Vector3<Scalar> random_unit(std::mt19937& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::Vector3d v(g(rng), g(rng), g(rng));
  return v.normalized().cast<Scalar>();
}

template <typename Scalar>
class ContactWrenchesTyped : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(ContactWrenchesTyped, Scalars);

TYPED_TEST(ContactWrenchesTyped, ColumnCounts) {
  using S = TypeParam;
  ContactModel<S> m;
  EXPECT_EQ(num_wrench_columns(m), 8);
  m.type = ContactType::kFrictionless;
  EXPECT_EQ(num_wrench_columns(m), 1);
  m.type = ContactType::kSoftFinger;
  EXPECT_EQ(num_wrench_columns(m), 10);
  m.num_torsion_levels = 3;
  EXPECT_EQ(num_wrench_columns(m), 8 * 5 + 2);
  m.soft_model = SoftFingerModel::kDexNet;
  EXPECT_EQ(num_wrench_columns(m), 10);
}

TYPED_TEST(ContactWrenchesTyped, HardFingerTorquesByHand) {
  using S = TypeParam;
  // Contact at p = (1, 0, 0) pushing along n = -x; cone edges f = (-1, a, b) -> τ = p × f =
  // (0, -b, a).
  Matrix3X<S> p(3, 1), n(3, 1);
  p << 1, 0, 0;
  n << -1, 0, 0;
  const Matrix6X<S> w = contact_wrenches(p, n, ContactModel<S>{});
  ASSERT_EQ(w.cols(), 8);
  for (int j = 0; j < 8; ++j) {
    const S a = w(1, j), b = w(2, j);
    EXPECT_EQ(w(0, j), S(-1));
    EXPECT_NEAR(std::hypot(a, b), S(0.5), tol<S>());
    EXPECT_TRUE(test::matrices_near(w.col(j).template tail<3>(), Vector3<S>(0, -b, a), tol<S>()));
  }
  // Forces are exactly the cone edges of FrictionCone.
  const FrictionCone<S> cone(Vector3<S>(-1, 0, 0));
  EXPECT_TRUE(test::matrices_near(w.topRows(3), cone.edges(), 0));
}

TYPED_TEST(ContactWrenchesTyped, FrictionlessIsNormalWrench) {
  using S = TypeParam;
  Matrix3X<S> p(3, 2), n(3, 2);
  p << 1, 0, 2, 1, 0, 3;
  n << 0, 0, 0, 0, 0, -2;  // second normal is normalised to -z
  n(2, 0) = 1;
  ContactModel<S> m;
  m.type = ContactType::kFrictionless;
  TorqueOptions<S> t;
  t.reference_point = Vector3<S>(0, 0, 1);
  t.torque_scale = 2;  // divide by ρ = 2
  const Matrix6X<S> w = contact_wrenches(p, n, m, t);
  ASSERT_EQ(w.cols(), 2);
  // p0 = (1, 2, 0), n0 = z: arm = (1, 2, -1), arm × z = (2, -1, 0), / 2.
  Vector6<S> w0;
  w0 << 0, 0, 1, 1, S(-0.5), 0;
  // p1 = (0, 1, 3), n1 = -z: arm = (0, 1, 2), arm × (-z) = (-1, 0, 0), / 2.
  Vector6<S> w1;
  w1 << 0, 0, -1, S(-0.5), 0, 0;
  EXPECT_TRUE(test::matrices_near(w.col(0), w0, tol<S>()));
  EXPECT_TRUE(test::matrices_near(w.col(1), w1, tol<S>()));
}

TYPED_TEST(ContactWrenchesTyped, TorqueConventionsAndReferencePoint) {
  using S = TypeParam;
  std::mt19937 rng{kSeed};
  std::uniform_real_distribution<double> u(-0.1, 0.1);
  Matrix3X<S> p(3, 3), n(3, 3);
  for (int k = 0; k < 3; ++k) {
    p.col(k) = Vector3<S>(static_cast<S>(u(rng)), static_cast<S>(u(rng)), static_cast<S>(u(rng)));
    n.col(k) = random_unit<S>(rng);
  }
  const ContactModel<S> m;
  const Matrix6X<S> w1 = contact_wrenches(p, n, m);  // r = 0, ρ = 1
  TorqueOptions<S> div;
  div.torque_scale = S(0.25);
  TorqueOptions<S> mul;
  mul.torque_scale = S(4);
  mul.convention = TorqueConvention::kMultiplyByScaling;
  const Matrix6X<S> wd = contact_wrenches(p, n, m, div);
  const Matrix6X<S> wm = contact_wrenches(p, n, m, mul);
  EXPECT_TRUE(test::matrices_near(wd.topRows(3), w1.topRows(3), 0));
  EXPECT_TRUE(test::matrices_near(wd.bottomRows(3), S(4) * w1.bottomRows(3), 4 * tol<S>()));
  EXPECT_TRUE(test::matrices_near(wm, wd, 4 * tol<S>()));
  // Moving r by δ changes every torque by −δ × f.
  const Vector3<S> delta(S(0.03), S(-0.02), S(0.05));
  TorqueOptions<S> shifted;
  shifted.reference_point = delta;
  const Matrix6X<S> ws = contact_wrenches(p, n, m, shifted);
  for (Eigen::Index c = 0; c < w1.cols(); ++c) {
    const Vector3<S> f = w1.col(c).template head<3>();
    const Vector3<S> expected = w1.col(c).template tail<3>() - delta.cross(f);
    EXPECT_TRUE(test::matrices_near(ws.col(c).template tail<3>(), expected, 4 * tol<S>()));
  }
  // Translating contacts and r together leaves W unchanged.
  Matrix3X<S> p2 = p;
  p2.colwise() += delta;
  EXPECT_TRUE(test::matrices_near(contact_wrenches(p2, n, m, shifted), w1, 4 * tol<S>()));
}

TYPED_TEST(ContactWrenchesTyped, RotationEquivarianceWithReferenceDirection) {
  using S = TypeParam;
  std::mt19937 rng{kSeed + 1};
  std::uniform_real_distribution<double> u(-0.1, 0.1);
  const int k_count = 4;
  Matrix3X<S> p(3, k_count), n(3, k_count);
  for (int k = 0; k < k_count; ++k) {
    p.col(k) = Vector3<S>(static_cast<S>(u(rng)), static_cast<S>(u(rng)), static_cast<S>(u(rng)));
    n.col(k) = random_unit<S>(rng);
  }
  const Vector3<S> r(S(0.01), S(0.02), S(-0.01));
  const Eigen::Matrix<S, 3, 3> rot =
      Eigen::AngleAxis<S>(S(0.7), Vector3<S>(1, 2, 3).normalized()).toRotationMatrix();
  for (ContactType type :
       {ContactType::kFrictionless, ContactType::kHardFinger, ContactType::kSoftFinger}) {
    ContactModel<S> m;
    m.type = type;
    m.tangent_rule = TangentBasisRule::kReferenceDirection;
    m.tangent_reference = Vector3<S>(1, 0, 0);
    m.num_torsion_levels = 2;
    TorqueOptions<S> t;
    t.reference_point = r;
    t.torque_scale = S(0.1);
    const Matrix6X<S> w = contact_wrenches(p, n, m, t);
    // Rotate contacts and normals about r, and the reference direction with them.
    Matrix3X<S> pr = rot * (p.colwise() - r);
    pr.colwise() += r;
    const Matrix3X<S> nr = rot * n;
    m.tangent_reference = rot * m.tangent_reference;
    const Matrix6X<S> wr = contact_wrenches(pr, nr, m, t);
    Matrix6X<S> expected(6, w.cols());
    expected.topRows(3) = rot * w.topRows(3);
    expected.bottomRows(3) = rot * w.bottomRows(3);
    EXPECT_TRUE(test::matrices_near(wr, expected, 50 * tol<S>()));
  }
}

TYPED_TEST(ContactWrenchesTyped, RotationWithDefaultRuleKeepsConeAndTorque) {
  using S = TypeParam;
  // The smallest-axis rule is not rotation-equivariant (the edge phase may change), but the
  // rotated-back forces still lie on the original cone boundary and τ = (p − r) × f.
  std::mt19937 rng{kSeed + 2};
  const Vector3<S> p(S(0.02), S(-0.01), S(0.03));
  const Vector3<S> n = random_unit<S>(rng);
  const Eigen::Matrix<S, 3, 3> rot =
      Eigen::AngleAxis<S>(S(1.1), Vector3<S>(-1, 2, 0.5).normalized()).toRotationMatrix();
  const Matrix3X<S> pr = rot * p, nr = rot * n;
  const Matrix6X<S> wr = contact_wrenches(pr, nr, ContactModel<S>{});
  const FrictionCone<S> cone(n);
  for (Eigen::Index c = 0; c < wr.cols(); ++c) {
    const Vector3<S> f = rot.transpose() * wr.col(c).template head<3>();
    const Vector3<S> tau = rot.transpose() * wr.col(c).template tail<3>();
    EXPECT_NEAR(f.dot(cone.normal()), 1, 10 * tol<S>());
    EXPECT_TRUE(cone.contains(f, 10 * tol<S>()));
    EXPECT_FALSE(cone.contains(f, -10 * tol<S>() - S(1e-4)));  // on the boundary
    EXPECT_TRUE(test::matrices_near(tau, p.cross(f), 10 * tol<S>()));
  }
}

TYPED_TEST(ContactWrenchesTyped, SoftEllipticColumns) {
  using S = TypeParam;
  Matrix3X<S> p(3, 1), n(3, 1);
  p << 0, S(0.1), 0;
  n << 0, -1, 0;
  ContactModel<S> m;
  m.type = ContactType::kSoftFinger;
  m.torsional_coefficient = S(0.01);
  const Matrix6X<S> w = contact_wrenches(p, n, m);
  ASSERT_EQ(w.cols(), 10);
  // First m columns equal the hard-finger wrenches.
  ContactModel<S> hard;
  EXPECT_TRUE(test::matrices_near(w.leftCols(8), contact_wrenches(p, n, hard), 0));
  // Poles: f = n, τ = p × n ± μ_t n = 0 ± 0.01 (0, -1, 0).
  Vector6<S> plus, minus;
  plus << 0, -1, 0, 0, S(-0.01), 0;
  minus << 0, -1, 0, 0, S(0.01), 0;
  EXPECT_TRUE(test::matrices_near(w.col(8), plus, tol<S>()));
  EXPECT_TRUE(test::matrices_near(w.col(9), minus, tol<S>()));
  // Default torsional coefficient is the documented constant 0.005/3 m.
  EXPECT_EQ(ContactModel<S>{}.torsional_coefficient, S(0.005) / S(3));
}

TYPED_TEST(ContactWrenchesTyped, SoftEllipticPointsLieOnTheEllipsoid) {
  using S = TypeParam;
  std::mt19937 rng{kSeed + 3};
  ContactModel<S> m;
  m.type = ContactType::kSoftFinger;
  m.friction = S(0.4);
  m.torsional_coefficient = S(0.02);
  for (int levels : {1, 2, 4}) {
    m.num_torsion_levels = levels;
    const Vector3<S> n = random_unit<S>(rng);
    const auto g = contact_generators(n, m);
    ASSERT_EQ(g.cols(), num_wrench_columns(m));
    const FrictionCone<S> cone(n);
    for (Eigen::Index c = 0; c < g.cols(); ++c) {
      const Vector3<S> f = g.col(c).template head<3>();
      const S fn = f.dot(cone.normal());
      const S ft = (f - fn * cone.normal()).norm();
      EXPECT_NEAR(fn, 1, tol<S>());
      const S lhs = (ft / m.friction) * (ft / m.friction) +
                    (g(3, c) / m.torsional_coefficient) * (g(3, c) / m.torsional_coefficient);
      EXPECT_NEAR(lhs, 1, 10 * tol<S>()) << "levels " << levels << " column " << c;
    }
  }
}

TEST(ContactWrenches, SoftEllipticCircumscribedContainsEllipsoidQhull) {
  // In normalised coordinates (f_t/μ, τ/μ_t) the circumscribed generators' hull must contain
  // the unit disc-sphere and touch it: min facet offset = 1 (Qhull oracle, 3-D).
  for (int m_edges : {4, 8, 12}) {
    for (int levels : {1, 2, 3, 5}) {
      ContactModel<double> m;
      m.type = ContactType::kSoftFinger;
      m.num_edges = m_edges;
      m.num_torsion_levels = levels;
      m.approximation = ConeApproximation::kCircumscribed;
      m.friction = 0.3;
      m.torsional_coefficient = 0.004;
      const Eigen::Vector3d n = Eigen::Vector3d(1, -2, 0.5).normalized();
      const auto g = contact_generators(n, m);
      const TangentBasis<double> b = tangent_basis(n);
      Eigen::Matrix3Xd q(3, g.cols());
      for (Eigen::Index c = 0; c < g.cols(); ++c) {
        const Eigen::Vector3d f = g.col(c).head<3>();
        q.col(c) << f.dot(b.tangent1) / m.friction, f.dot(b.tangent2) / m.friction,
            g(3, c) / m.torsional_coefficient;
        EXPECT_NEAR(f.dot(n), 1, 1e-12);
      }
      const std::optional<double> margin = test::qhull_origin_margin(q);
      ASSERT_TRUE(margin.has_value());
      EXPECT_NEAR(*margin, 1.0, 1e-9) << "m " << m_edges << " L " << levels;
    }
  }
}

TEST(ContactWrenches, DexNetTwoSoftContactsLayoutAndEpsilon) {
  // Dex-Net's published case: two soft contacts at x = ±0.025 m on a box, inward normals
  // (the contact at +0.025 pushes along −x), μ 0.5, 8 edges, r = 0.005, torque_scaling 1000.
  Eigen::Matrix3Xd p(3, 2), n(3, 2);
  p << 0.025, -0.025, 0, 0, 0, 0;
  n << -1, 1, 0, 0, 0, 0;
  ContactModel<double> m;
  m.type = ContactType::kSoftFinger;
  m.soft_model = SoftFingerModel::kDexNet;
  m.friction = 0.5;
  m.num_edges = 8;
  m.finger_radius = 0.005;
  TorqueOptions<double> t;
  t.torque_scale = 1000;
  t.convention = TorqueConvention::kMultiplyByScaling;
  const Matrix6X<double> w = contact_wrenches(p, n, m, t);
  ASSERT_EQ(w.cols(), 20);
  const double torsion = kPi * 0.005 * 0.005 * 0.5 * 1000;
  for (int k = 0; k < 2; ++k) {
    const Eigen::Vector3d nk = n.col(k);
    for (int j = 0; j < 8; ++j) {
      const Eigen::Vector3d f = w.col(10 * k + j).head<3>();
      EXPECT_NEAR(f.dot(nk), 1, 1e-15);
      EXPECT_TRUE(test::matrices_near(w.col(10 * k + j).tail<3>(),
                                      1000 * Eigen::Vector3d(p.col(k)).cross(f), 1e-12));
    }
    Vector6<double> plus, minus;
    plus << 0, 0, 0, torsion * nk;
    minus << 0, 0, 0, -torsion * nk;
    EXPECT_TRUE(test::matrices_near(w.col(10 * k + 8), plus, 1e-15));
    EXPECT_TRUE(test::matrices_near(w.col(10 * k + 9), minus, 1e-15));
  }
  // Ferrari–Canny ε = min facet offset of conv(W) (Qhull oracle); Dex-Net: 0.039098631.
  const std::optional<double> eps = test::qhull_origin_margin(w);
  ASSERT_TRUE(eps.has_value());
  EXPECT_NEAR(*eps, 0.0390986, 1e-6);
}

TYPED_TEST(ContactWrenchesTyped, HeterogeneousContactsMatchPerModelCalls) {
  using S = TypeParam;
  std::mt19937 rng{kSeed + 4};
  std::vector<Contact<S>> contacts(3);
  contacts[0].model.type = ContactType::kFrictionless;
  contacts[1].model.type = ContactType::kHardFinger;
  contacts[1].model.num_edges = 5;
  contacts[1].model.friction = S(0.8);
  contacts[2].model.type = ContactType::kSoftFinger;
  contacts[2].model.soft_model = SoftFingerModel::kDexNet;
  for (auto& c : contacts) {
    c.position = S(0.05) * random_unit<S>(rng);
    c.normal = S(3) * random_unit<S>(rng);
  }
  TorqueOptions<S> t;
  t.reference_point = Vector3<S>(S(0.01), 0, 0);
  t.torque_scale = S(0.05);
  const Matrix6X<S> w = contact_wrenches(contacts, t);
  ASSERT_EQ(w.cols(), 1 + 5 + 10);
  Eigen::Index col = 0;
  for (const auto& c : contacts) {
    const Matrix3X<S> p = c.position, n = c.normal;
    const Matrix6X<S> wk = contact_wrenches(p, n, c.model, t);
    EXPECT_TRUE(test::matrices_near(w.middleCols(col, wk.cols()), wk, 0));
    col += wk.cols();
  }
}

TYPED_TEST(ContactWrenchesTyped, DeterministicAndEmpty) {
  using S = TypeParam;
  std::mt19937 rng{kSeed + 5};
  Matrix3X<S> p(3, 5), n(3, 5);
  for (int k = 0; k < 5; ++k) {
    p.col(k) = random_unit<S>(rng);
    n.col(k) = random_unit<S>(rng);
  }
  ContactModel<S> m;
  m.type = ContactType::kSoftFinger;
  const Matrix6X<S> a = contact_wrenches(p, n, m);
  const Matrix6X<S> b = contact_wrenches(p, n, m);
  EXPECT_TRUE((a.array() == b.array()).all());
  const Matrix3X<S> none(3, 0);
  EXPECT_EQ(contact_wrenches(none, none, m).cols(), 0);
}

TYPED_TEST(ContactWrenchesTyped, TorqueScaleHelpers) {
  using S = TypeParam;
  Matrix3X<S> v(3, 4);
  v << 1, -2, 0, 0.5, 0, 0, 3, 0.5, 0, 0, 0, 0.5;
  EXPECT_NEAR(max_radius(v), S(3), tol<S>());
  EXPECT_NEAR(max_radius(v, Vector3<S>(0, 3, 0)), std::sqrt(S(13)), tol<S>());
  // max corner (1, 3, 0.5): median 1 -> s = 1.
  EXPECT_NEAR(bounding_box_torque_scaling(v), S(1), tol<S>());
  Matrix3X<S> box(3, 2);
  box << S(-0.02), S(0.02), S(-0.05), S(0.05), S(-0.1), S(0.1);
  EXPECT_NEAR(bounding_box_torque_scaling(box), S(20), 100 * tol<S>());
  EXPECT_THAT(invalid_argument_message([&] { (void)max_radius(Matrix3X<S>(3, 0)); }),
              HasSubstr("graspkit::max_radius: points must have at least one column, got 0"));
  EXPECT_THAT(invalid_argument_message([&] { (void)bounding_box_torque_scaling(-box.cwiseAbs()); }),
              HasSubstr("graspkit::bounding_box_torque_scaling: the median of the bounding box's "
                        "max corner must be > 0"));
}

TYPED_TEST(ContactWrenchesTyped, BadInputsThrowWithMessage) {
  using S = TypeParam;
  Matrix3X<S> p = Matrix3X<S>::Zero(3, 2), n(3, 2);
  n << 1, 0, 0, 1, 0, 0;
  const ContactModel<S> good;
  const S nan = std::numeric_limits<S>::quiet_NaN();
  {
    const MatrixX<S> p2 = MatrixX<S>::Zero(2, 2);
    EXPECT_THAT(invalid_argument_message([&] { (void)contact_wrenches(p2, n, good); }),
                HasSubstr("graspkit::contact_wrenches: positions must have 3 rows (one contact "
                          "per column), got 2 rows"));
  }
  EXPECT_THAT(invalid_argument_message([&] { (void)contact_wrenches(p.leftCols(1), n, good); }),
              HasSubstr("positions and normals must have the same number of columns, got 1 and 2"));
  {
    Matrix3X<S> pn = p;
    pn(2, 1) = nan;
    EXPECT_THAT(invalid_argument_message([&] { (void)contact_wrenches(pn, n, good); }),
                HasSubstr("positions has a non-finite entry at (2, 1) = nan"));
  }
  {
    Matrix3X<S> nz = n;
    nz.col(1).setZero();
    EXPECT_THAT(invalid_argument_message([&] { (void)contact_wrenches(p, nz, good); }),
                HasSubstr("graspkit::contact_wrenches: normals column 1 must be a non-zero vector, "
                          "got (0, 0, 0)"));
  }
  {
    ContactModel<S> bad = good;
    bad.friction = S(-1);
    EXPECT_THAT(invalid_argument_message([&] { (void)contact_wrenches(p, n, bad); }),
                HasSubstr("graspkit::contact_wrenches: friction (mu) must be finite and >= 0, "
                          "got friction = -1"));
    bad = good;
    bad.num_edges = 0;
    EXPECT_THAT(invalid_argument_message([&] { (void)contact_wrenches(p, n, bad); }),
                HasSubstr("got num_edges = 0"));
    bad = good;
    bad.type = ContactType::kSoftFinger;
    bad.torsional_coefficient = S(-0.1);
    EXPECT_THAT(invalid_argument_message([&] { (void)contact_wrenches(p, n, bad); }),
                HasSubstr("torsional_coefficient must be finite and >= 0, got "
                          "torsional_coefficient = -0.1"));
    bad.torsional_coefficient = S(0.1);
    bad.num_torsion_levels = 0;
    EXPECT_THAT(invalid_argument_message([&] { (void)contact_wrenches(p, n, bad); }),
                HasSubstr("got num_torsion_levels = 0"));
    bad.soft_model = SoftFingerModel::kDexNet;
    bad.finger_radius = nan;
    EXPECT_THAT(invalid_argument_message([&] { (void)contact_wrenches(p, n, bad); }),
                HasSubstr("finger_radius must be finite and >= 0, got finger_radius = nan"));
  }
  for (S scale : {S(0), S(-2), nan}) {
    TorqueOptions<S> t;
    t.torque_scale = scale;
    EXPECT_THAT(invalid_argument_message([&] { (void)contact_wrenches(p, n, good, t); }),
                HasSubstr("graspkit::contact_wrenches: torque_scale must be finite and > 0"));
  }
  {
    TorqueOptions<S> t;
    t.reference_point.x() = nan;
    EXPECT_THAT(invalid_argument_message([&] { (void)contact_wrenches(p, n, good, t); }),
                HasSubstr("reference_point has a non-finite entry at (0, 0) = nan"));
  }
  {
    std::vector<Contact<S>> cs(3);
    cs[2].normal.setZero();
    EXPECT_THAT(invalid_argument_message([&] { (void)contact_wrenches(cs); }),
                HasSubstr("graspkit::contact_wrenches: contact 2: "));
  }
  EXPECT_THAT(
      invalid_argument_message([&] { (void)contact_generators(Vector3<S>(0, 0, 0), good); }),
      HasSubstr("graspkit::contact_generators: normal must be a non-zero vector"));
}

}  // namespace
}  // namespace graspkit
