#include "graspkit/mechanics/wrench_space.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

#include "graspkit/mechanics/contact_wrenches.hpp"
#include "support/eigen_compare.hpp"
#include "support/expect_invalid.hpp"
#include "support/qhull_oracle.hpp"

namespace graspkit {
namespace {

using ::testing::HasSubstr;

constexpr unsigned kSeed = 99;

using graspkit::test::invalid_argument_message;

template <typename Scalar>
Scalar tol() {
  return std::is_same_v<Scalar, float> ? Scalar(1e-5) : Scalar(1e-12);
}

template <typename Scalar>
Vector3<Scalar> random_vec(std::mt19937& rng, double scale) {
  std::normal_distribution<double> g(0.0, scale);
  return Eigen::Vector3d(g(rng), g(rng), g(rng)).cast<Scalar>();
}

template <typename Scalar>
class WrenchSpaceTyped : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(WrenchSpaceTyped, Scalars);

template <typename Scalar>
void random_contacts(std::mt19937& rng, int k_count, Matrix3X<Scalar>& p, Matrix3X<Scalar>& n) {
  p.resize(3, k_count);
  n.resize(3, k_count);
  for (int k = 0; k < k_count; ++k) {
    p.col(k) = random_vec<Scalar>(rng, 0.05);
    n.col(k) = random_vec<Scalar>(rng, 1.0);
  }
}

TYPED_TEST(WrenchSpaceTyped, L1IsThePrimitiveWrenches) {
  using S = TypeParam;
  std::mt19937 rng{kSeed};
  Matrix3X<S> p, n;
  random_contacts(rng, 3, p, n);
  ContactModel<S> m;
  m.type = ContactType::kSoftFinger;
  const WrenchSpace<S> ws = l1_wrench_space(p, n, m);
  EXPECT_EQ(ws.norm, WrenchNorm::kL1);
  EXPECT_EQ(ws.num_contacts(), 3);
  EXPECT_EQ(ws.contact_begin, (std::vector<int>{0, 10, 20, 30}));
  EXPECT_TRUE(test::matrices_near(ws.wrenches, contact_wrenches(p, n, m), 0));
  EXPECT_TRUE(test::matrices_near(ws.primitive_wrenches, ws.wrenches, 0));
  EXPECT_EQ(ws.num_points(), 30);
  // Heterogeneous version.
  std::vector<Contact<S>> cs(2);
  cs[0].model.type = ContactType::kFrictionless;
  cs[1].normal = Vector3<S>(1, 0, 0);
  const WrenchSpace<S> wh = l1_wrench_space(cs);
  EXPECT_EQ(wh.contact_begin, (std::vector<int>{0, 1, 9}));
  EXPECT_TRUE(test::matrices_near(wh.wrenches, contact_wrenches(cs), 0));
}

TYPED_TEST(WrenchSpaceTyped, LinfIsAllSumsInDocumentedOrder) {
  using S = TypeParam;
  std::mt19937 rng{kSeed + 1};
  Matrix3X<S> p, n;
  random_contacts(rng, 3, p, n);
  ContactModel<S> m;
  m.num_edges = 4;
  TorqueOptions<S> t;
  t.torque_scale = S(0.05);
  const WrenchSpace<S> ws = linf_wrench_space(p, n, m, t);
  const Matrix6X<S> w = contact_wrenches(p, n, m, t);
  EXPECT_EQ(ws.norm, WrenchNorm::kLInf);
  EXPECT_FALSE(ws.includes_zero_wrench);
  EXPECT_EQ(ws.contact_begin, (std::vector<int>{0, 4, 8, 12}));
  EXPECT_TRUE(test::matrices_near(ws.primitive_wrenches, w, 0));
  ASSERT_EQ(ws.num_points(), 64);
  for (int a = 0; a < 4; ++a) {
    for (int b = 0; b < 4; ++b) {
      for (int c = 0; c < 4; ++c) {
        const Vector6<S> sum = w.col(a) + w.col(4 + b) + w.col(8 + c);
        EXPECT_TRUE(test::matrices_near(ws.wrenches.col(16 * a + 4 * b + c), sum, 4 * tol<S>()));
      }
    }
  }
}

TYPED_TEST(WrenchSpaceTyped, LinfWithZeroContainsL1AndPartialSums) {
  using S = TypeParam;
  std::mt19937 rng{kSeed + 2};
  Matrix3X<S> p, n;
  random_contacts(rng, 2, p, n);
  ContactModel<S> m;
  m.num_edges = 5;
  LinfOptions o;
  o.include_zero_wrench = true;
  const WrenchSpace<S> ws = linf_wrench_space(p, n, m, TorqueOptions<S>{}, o);
  EXPECT_TRUE(ws.includes_zero_wrench);
  ASSERT_EQ(ws.num_points(), 36);
  EXPECT_TRUE(test::matrices_near(ws.wrenches.col(0), Vector6<S>::Zero(), 0));
  const Matrix6X<S> w = contact_wrenches(p, n, m);
  for (int j = 0; j < 5; ++j) {
    EXPECT_TRUE(test::matrices_near(ws.wrenches.col(1 + j), w.col(5 + j), 0));    // 0 + w2
    EXPECT_TRUE(test::matrices_near(ws.wrenches.col(6 * (1 + j)), w.col(j), 0));  // w1 + 0
  }
}

TEST(WrenchSpace, LinfHullContainsScaledL1HullQhull) {
  // With the zero wrench included, conv(⊕(W_k ∪ 0)) ⊇ conv(∪ W_k), so its origin margin is at
  // least the L1 margin; both grasps here are force closure (Qhull oracle).
  Eigen::Matrix3Xd p(3, 3), n(3, 3);
  const double c = 0.05;
  for (int k = 0; k < 3; ++k) {
    const double a = 2 * 3.14159265358979323846 * k / 3;
    p.col(k) << c * std::cos(a), c * std::sin(a), 0;
    n.col(k) = -p.col(k).normalized();
  }
  ContactModel<double> m;
  m.type = ContactType::kSoftFinger;
  m.torsional_coefficient = 0.01;
  TorqueOptions<double> t;
  t.torque_scale = c;
  const WrenchSpace<double> l1 = l1_wrench_space(p, n, m, t);
  LinfOptions o;
  o.include_zero_wrench = true;
  const WrenchSpace<double> li = linf_wrench_space(p, n, m, t, o);
  const auto e1 = test::qhull_origin_margin(l1.wrenches);
  const auto ei = test::qhull_origin_margin(li.wrenches);
  ASSERT_TRUE(e1.has_value());
  ASSERT_TRUE(ei.has_value());
  EXPECT_GT(*e1, 0);
  EXPECT_GE(*ei, *e1 - 1e-12);
}

TEST(WrenchSpace, EpsilonMonotoneInFrictionAndApproximationQhull) {
  // conv(W(μ1)) ⊆ conv(W(μ2)) for μ1 ≤ μ2 and conv(W_inscribed) ⊆ conv(W_circumscribed) (n is
  // the centroid of each contact's edges), so the Ferrari–Canny ε grows (Qhull oracle).
  Eigen::Matrix3Xd p(3, 3), n(3, 3);
  for (int k = 0; k < 3; ++k) {
    const double a = 2 * 3.14159265358979323846 * k / 3 + 0.1 * k;
    p.col(k) << 0.04 * std::cos(a), 0.04 * std::sin(a), 0.005 * k;
    n.col(k) = -Eigen::Vector3d(std::cos(a), std::sin(a), 0.1);
  }
  TorqueOptions<double> t;
  t.torque_scale = 0.04;
  double previous = -1;
  for (double mu : {0.3, 0.5, 0.8}) {
    ContactModel<double> m;
    m.friction = mu;
    const auto ein = test::qhull_origin_margin(contact_wrenches(p, n, m, t));
    m.approximation = ConeApproximation::kCircumscribed;
    const auto eout = test::qhull_origin_margin(contact_wrenches(p, n, m, t));
    ASSERT_TRUE(ein.has_value());
    ASSERT_TRUE(eout.has_value());
    EXPECT_GT(*ein, 0) << "force closure at mu " << mu;
    EXPECT_GE(*eout, *ein - 1e-12);
    EXPECT_GE(*ein, previous - 1e-12);
    previous = *ein;
  }
}

TEST(WrenchSpace, LinfOfThreeHardContactsHasOnlyVerticesQhull) {
  // docs/mechanics.md: the sum of 3 polygons in independent 2-planes of R^6 is affinely their
  // product, so every one of the 8^3 Minkowski points is a hull vertex (nothing to prune).
  std::mt19937 rng{kSeed + 7};
  Eigen::Matrix3Xd p, n;
  random_contacts(rng, 3, p, n);
  TorqueOptions<double> t;
  t.torque_scale = 0.05;
  const WrenchSpace<double> ws = linf_wrench_space(p, n, ContactModel<double>{}, t);
  ASSERT_EQ(ws.num_points(), 512);
  const test::QhullHull h = test::qhull_hull(ws.wrenches);
  ASSERT_TRUE(h.ok()) << h.message;
  EXPECT_EQ(h.vertices.size(), 512u);
}

TYPED_TEST(WrenchSpaceTyped, LinfRemovesDuplicatesWithinAContact) {
  using S = TypeParam;
  // μ = 0: the m edges of a hard contact coincide, so each contact's set has one element.
  Matrix3X<S> p(3, 2), n(3, 2);
  p << 1, -1, 0, 0, 0, 0;
  n << -1, 1, 0, 0, 0, 0;
  ContactModel<S> m;
  m.friction = 0;
  const WrenchSpace<S> ws = linf_wrench_space(p, n, m);
  ASSERT_EQ(ws.num_points(), 1);
  EXPECT_TRUE(test::matrices_near(ws.wrenches.col(0), Vector6<S>::Zero(), 0));
  EXPECT_EQ(ws.primitive_wrenches.cols(), 16);
}

TYPED_TEST(WrenchSpaceTyped, LinfSizeLimitAndBadInputs) {
  using S = TypeParam;
  std::mt19937 rng{kSeed + 3};
  Matrix3X<S> p, n;
  random_contacts(rng, 7, p, n);
  ContactModel<S> m;  // 8^7 = 2^21 > 2^20
  EXPECT_THAT(invalid_argument_message([&] { (void)linf_wrench_space(p, n, m); }),
              HasSubstr("graspkit::linf_wrench_space: the Minkowski sum would have more than "
                        "max_points = 1048576 points"));
  LinfOptions small;
  small.max_points = 63;
  EXPECT_THAT(invalid_argument_message([&] {
                (void)linf_wrench_space(p.leftCols(2), n.leftCols(2), m, TorqueOptions<S>{}, small);
              }),
              HasSubstr("max_points = 63"));
  small.max_points = 64;
  EXPECT_EQ(
      linf_wrench_space(p.leftCols(2), n.leftCols(2), m, TorqueOptions<S>{}, small).num_points(),
      64);
  const Matrix6X<S> w = Matrix6X<S>::Zero(6, 4);
  EXPECT_THAT(invalid_argument_message([&] {
                (void)linf_wrench_space(w, {0, 2});
              }),
              HasSubstr("contact_begin.back() must equal the number of columns 4, got 2"));
  EXPECT_THAT(invalid_argument_message([&] {
                (void)l1_wrench_space(w, {1, 4});
              }),
              HasSubstr("graspkit::l1_wrench_space: contact_begin[0] must be 0, got 1"));
  EXPECT_THAT(invalid_argument_message([&] {
                (void)l1_wrench_space(w, {0, 2, 2, 4});
              }),
              HasSubstr("contact_begin must be strictly increasing, got 2 then 2 at index 2"));
  EXPECT_THAT(invalid_argument_message([&] { (void)linf_wrench_space(Matrix6X<S>(6, 0), {0}); }),
              HasSubstr("at least one contact is needed, got 0"));
  Matrix6X<S> bad = w;
  bad(3, 1) = std::numeric_limits<S>::quiet_NaN();
  EXPECT_THAT(invalid_argument_message([&] {
                (void)l1_wrench_space(bad, {0, 4});
              }),
              HasSubstr("primitive_wrenches has a non-finite entry at (3, 1) = nan"));
  const MatrixX<S> five = MatrixX<S>::Zero(5, 4);
  EXPECT_THAT(invalid_argument_message([&] {
                (void)l1_wrench_space(five, {0, 4});
              }),
              HasSubstr("primitive_wrenches must have 6 rows, got 5"));
}

}  // namespace
}  // namespace graspkit
