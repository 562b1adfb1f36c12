#include "graspkit/mechanics/grasp_matrix.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

#include "graspkit/mechanics/contact_wrenches.hpp"
#include "support/eigen_compare.hpp"
#include "support/expect_invalid.hpp"

namespace graspkit {
namespace {

using ::testing::HasSubstr;

constexpr unsigned kSeed = 777;

using graspkit::test::invalid_argument_message;

template <typename Scalar>
Scalar tol() {
  return std::is_same_v<Scalar, float> ? Scalar(1e-4) : Scalar(1e-12);
}

template <typename Scalar>
Vector3<Scalar> random_vec(std::mt19937& rng, double scale) {
  std::normal_distribution<double> g(0.0, scale);
  return Eigen::Vector3d(g(rng), g(rng), g(rng)).cast<Scalar>();
}

template <typename Scalar>
class GraspMatrixTyped : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(GraspMatrixTyped, Scalars);

TYPED_TEST(GraspMatrixTyped, BlocksClosedForm) {
  using S = TypeParam;
  Matrix3X<S> p(3, 1), n(3, 1);
  p << 1, 2, 3;
  n << 0, 0, 2;
  TorqueOptions<S> t;
  t.reference_point = Vector3<S>(1, 0, 0);
  t.torque_scale = 2;  // T = 1/2
  const Matrix6X<S> gh = grasp_matrix(p, n, ContactType::kHardFinger, t);
  ASSERT_EQ(gh.cols(), 3);
  // arm = (0, 2, 3); [arm]× = [0 -3 2; 3 0 0; -2 0 0].
  Eigen::Matrix<S, 6, 3> expected;
  expected << 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, -3, 2, 3, 0, 0, -2, 0, 0;
  expected.bottomRows(3) /= S(2);
  EXPECT_TRUE(test::matrices_near(gh, expected, tol<S>()));
  const Matrix6X<S> gs = grasp_matrix(p, n, ContactType::kSoftFinger, t);
  ASSERT_EQ(gs.cols(), 4);
  EXPECT_TRUE(test::matrices_near(gs.leftCols(3), expected, tol<S>()));
  Vector6<S> torsion;
  torsion << 0, 0, 0, 0, 0, S(0.5);
  EXPECT_TRUE(test::matrices_near(gs.col(3), torsion, tol<S>()));
  const Matrix6X<S> gf = grasp_matrix(p, n, ContactType::kFrictionless, t);
  ASSERT_EQ(gf.cols(), 1);
  EXPECT_TRUE(test::matrices_near(gf.col(0), expected.col(2), tol<S>()));
}

TYPED_TEST(GraspMatrixTyped, TimesForcesEqualsSumOfWrenches) {
  using S = TypeParam;
  std::mt19937 rng{kSeed};
  std::uniform_real_distribution<double> w01(0.0, 1.0);
  const int k_count = 3;
  Matrix3X<S> p(3, k_count), n(3, k_count);
  for (int k = 0; k < k_count; ++k) {
    p.col(k) = random_vec<S>(rng, 0.05);
    n.col(k) = random_vec<S>(rng, 1.0);
  }
  for (TorqueConvention conv :
       {TorqueConvention::kDivideByLength, TorqueConvention::kMultiplyByScaling}) {
    for (ContactType type :
         {ContactType::kFrictionless, ContactType::kHardFinger, ContactType::kSoftFinger}) {
      for (SoftFingerModel sm : {SoftFingerModel::kLinearizedElliptic, SoftFingerModel::kDexNet}) {
        ContactModel<S> m;
        m.type = type;
        m.soft_model = sm;
        m.num_edges = 6;
        m.num_torsion_levels = 2;
        TorqueOptions<S> t;
        t.reference_point = random_vec<S>(rng, 0.01);
        t.torque_scale = S(0.07);
        t.convention = conv;
        const Matrix6X<S> w = contact_wrenches(p, n, m, t);
        const Matrix6X<S> g = grasp_matrix(p, n, type, t);
        const int per = num_wrench_columns(m);
        const int b = type == ContactType::kFrictionless ? 1
                      : type == ContactType::kHardFinger ? 3
                                                         : 4;
        ASSERT_EQ(g.cols(), b * k_count);
        VectorX<S> alpha(w.cols());
        for (Eigen::Index i = 0; i < alpha.size(); ++i) alpha(i) = static_cast<S>(w01(rng));
        // x_k = Σ_j α_kj g_kj, the generalised contact force of contact k.
        VectorX<S> x = VectorX<S>::Zero(g.cols());
        for (int k = 0; k < k_count; ++k) {
          const Vector3<S> nk = n.col(k);
          const auto gen = contact_generators(nk, m);
          const Eigen::Matrix<S, 4, 1> xk = gen * alpha.segment(k * per, per);
          if (b == 1) {
            x(k) = xk.template head<3>().dot(nk.normalized());
          } else {
            x.segment(k * b, 3) = xk.template head<3>();
            if (b == 4) x(k * b + 3) = xk(3);
          }
        }
        EXPECT_TRUE(test::matrices_near(g * x, w * alpha, 20 * tol<S>()));
      }
    }
  }
}

TYPED_TEST(GraspMatrixTyped, HeterogeneousContacts) {
  using S = TypeParam;
  std::mt19937 rng{kSeed + 1};
  std::vector<Contact<S>> cs(3);
  cs[0].model.type = ContactType::kSoftFinger;
  cs[1].model.type = ContactType::kFrictionless;
  cs[2].model.type = ContactType::kHardFinger;
  for (auto& c : cs) {
    c.position = random_vec<S>(rng, 0.05);
    c.normal = random_vec<S>(rng, 1.0);
  }
  const Matrix6X<S> g = grasp_matrix(cs);
  ASSERT_EQ(g.cols(), 4 + 1 + 3);
  Eigen::Index col = 0;
  for (const auto& c : cs) {
    const Matrix3X<S> p = c.position, n = c.normal;
    const Matrix6X<S> gk = grasp_matrix(p, n, c.model.type);
    EXPECT_TRUE(test::matrices_near(g.middleCols(col, gk.cols()), gk, 0));
    col += gk.cols();
  }
}

TYPED_TEST(GraspMatrixTyped, BadInputsThrowWithMessage) {
  using S = TypeParam;
  Matrix3X<S> p = Matrix3X<S>::Zero(3, 2), n = Matrix3X<S>::Zero(3, 2);
  n(0, 0) = 1;
  EXPECT_THAT(invalid_argument_message([&] { (void)grasp_matrix(p, n, ContactType::kHardFinger); }),
              HasSubstr("graspkit::grasp_matrix: normals column 1 must be a non-zero vector"));
  n(0, 1) = 1;
  EXPECT_THAT(invalid_argument_message(
                  [&] { (void)grasp_matrix(p.leftCols(1), n, ContactType::kHardFinger); }),
              HasSubstr("same number of columns, got 1 and 2"));
  TorqueOptions<S> t;
  t.torque_scale = S(-1);
  EXPECT_THAT(
      invalid_argument_message([&] { (void)grasp_matrix(p, n, ContactType::kSoftFinger, t); }),
      HasSubstr("torque_scale must be finite and > 0, got torque_scale = -1"));
  std::vector<Contact<S>> cs(2);
  cs[1].position.y() = std::numeric_limits<S>::infinity();
  EXPECT_THAT(invalid_argument_message([&] { (void)grasp_matrix(cs); }),
              HasSubstr("graspkit::grasp_matrix: contact 1: "));
}

}  // namespace
}  // namespace graspkit
