#include "graspkit/mechanics/friction_cone.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "support/eigen_compare.hpp"
#include "support/expect_invalid.hpp"

namespace graspkit {
namespace {

using ::testing::HasSubstr;

constexpr unsigned kSeed = 20260613;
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
class FrictionConeTyped : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(FrictionConeTyped, Scalars);

TYPED_TEST(FrictionConeTyped, TangentBasisSmallestAxisClosedForm) {
  using S = TypeParam;
  // n = +z: smallest |n_i| is a tie between x and y -> lowest index x: t1 = x, t2 = z × x = y.
  const TangentBasis<S> bz = tangent_basis<S>(Vector3<S>::UnitZ());
  EXPECT_TRUE(test::matrices_near(bz.tangent1, Vector3<S>::UnitX(), 0));
  EXPECT_TRUE(test::matrices_near(bz.tangent2, Vector3<S>::UnitY(), 0));
  // n = -x: tie y/z -> y; t2 = (-x) × y = -z.
  const TangentBasis<S> bx = tangent_basis<S>(-Vector3<S>::UnitX());
  EXPECT_TRUE(test::matrices_near(bx.tangent1, Vector3<S>::UnitY(), 0));
  EXPECT_TRUE(test::matrices_near(bx.tangent2, -Vector3<S>::UnitZ(), 0));
  // n = (3, -1, 2)/√14: smallest |n_i| is index 1: t1 = normalise(e_y − n_y n).
  const Eigen::Vector3d nd = Eigen::Vector3d(3, -1, 2).normalized();
  Eigen::Vector3d t1 = Eigen::Vector3d::UnitY() - nd.y() * nd;
  t1.normalize();
  const TangentBasis<S> b = tangent_basis<S>(Vector3<S>(3, -1, 2));  // normalised on use
  EXPECT_TRUE(test::matrices_near(b.normal, nd.cast<S>(), tol<S>()));
  EXPECT_TRUE(test::matrices_near(b.tangent1, t1.cast<S>(), tol<S>()));
  EXPECT_TRUE(test::matrices_near(b.tangent2, nd.cross(t1).cast<S>(), tol<S>()));
}

TYPED_TEST(FrictionConeTyped, TangentBasisIsOrthonormalRightHanded) {
  using S = TypeParam;
  std::mt19937 rng{kSeed};
  for (int i = 0; i < 200; ++i) {
    const Vector3<S> n = random_unit<S>(rng);
    for (TangentBasisRule rule :
         {TangentBasisRule::kSmallestAxis, TangentBasisRule::kReferenceDirection}) {
      const TangentBasis<S> b = tangent_basis<S>(n, rule, random_unit<S>(rng));
      EXPECT_NEAR(b.tangent1.norm(), 1, tol<S>());
      EXPECT_NEAR(b.tangent2.norm(), 1, tol<S>());
      EXPECT_NEAR(b.tangent1.dot(b.normal), 0, tol<S>());
      EXPECT_NEAR(b.tangent2.dot(b.normal), 0, tol<S>());
      EXPECT_NEAR(b.tangent1.dot(b.tangent2), 0, tol<S>());
      EXPECT_TRUE(test::matrices_near(b.tangent1.cross(b.tangent2), b.normal, 4 * tol<S>()));
    }
  }
}

TYPED_TEST(FrictionConeTyped, ReferenceDirectionGivesClosestTangent) {
  using S = TypeParam;
  std::mt19937 rng{kSeed + 1};
  for (int i = 0; i < 100; ++i) {
    const Vector3<S> n = random_unit<S>(rng);
    const Vector3<S> d = Vector3<S>::UnitX();
    const TangentBasis<S> b = tangent_basis<S>(n, TangentBasisRule::kReferenceDirection, d);
    // No unit tangent (t1 rotated about n by any angle) is closer to d.
    for (int k = 1; k < 64; ++k) {
      const double a = 2 * kPi * k / 64;
      const Vector3<S> t =
          static_cast<S>(std::cos(a)) * b.tangent1 + static_cast<S>(std::sin(a)) * b.tangent2;
      EXPECT_LE(t.dot(d), b.tangent1.dot(d) + tol<S>());
    }
  }
  // d parallel to n falls back to the smallest-axis rule.
  const Vector3<S> n = -Vector3<S>::UnitX();
  const TangentBasis<S> fb =
      tangent_basis<S>(n, TangentBasisRule::kReferenceDirection, Vector3<S>(2, 0, 0));
  const TangentBasis<S> sa = tangent_basis<S>(n);
  EXPECT_TRUE(test::matrices_near(fb.tangent1, sa.tangent1, 0));
  EXPECT_TRUE(test::matrices_near(fb.tangent2, sa.tangent2, 0));
}

TYPED_TEST(FrictionConeTyped, InscribedEdgesClosedForm) {
  using S = TypeParam;
  std::mt19937 rng{kSeed + 2};
  for (int m : {3, 4, 8, 13}) {
    for (S mu : {S(0.1), S(0.5), S(1.3)}) {
      const Vector3<S> n = random_unit<S>(rng);
      const FrictionCone<S> cone(n, mu, m);
      ASSERT_EQ(cone.num_edges(), m);
      ASSERT_EQ(cone.edges().cols(), m);
      EXPECT_EQ(cone.edge_scale(), S(1));
      for (int j = 0; j < m; ++j) {
        const Vector3<S> e = cone.edges().col(j);
        EXPECT_NEAR(e.dot(cone.normal()), 1, tol<S>()) << "L1 convention";
        const Vector3<S> et = e - e.dot(cone.normal()) * cone.normal();
        EXPECT_NEAR(et.norm(), mu, tol<S>()) << "on the cone boundary";
        const double angle = std::atan2(static_cast<double>(et.dot(cone.tangent2())),
                                        static_cast<double>(et.dot(cone.tangent1())));
        const double expected = 2 * kPi * j / m;
        EXPECT_NEAR(std::cos(angle), std::cos(expected), 1e3 * static_cast<double>(tol<S>()))
            << "j = " << j;
        EXPECT_NEAR(std::sin(angle), std::sin(expected), 1e3 * static_cast<double>(tol<S>()))
            << "j = " << j;
        EXPECT_TRUE(cone.contains(e, 4 * tol<S>()));
        EXPECT_FALSE(cone.contains(cone.normal() + S(1.01) * (e - cone.normal())));
      }
    }
  }
}

TYPED_TEST(FrictionConeTyped, CircumscribedEdgesAreTangentScaled) {
  using S = TypeParam;
  const Vector3<S> n = Vector3<S>(1, 2, 2) / S(3);
  for (int m : {3, 6, 8}) {
    const S mu = S(0.7);
    const FrictionCone<S> in(n, mu, m, ConeApproximation::kInscribed);
    const FrictionCone<S> out(n, mu, m, ConeApproximation::kCircumscribed);
    const S scale = static_cast<S>(1.0 / std::cos(kPi / m));
    EXPECT_NEAR(out.edge_scale(), scale, tol<S>());
    for (int j = 0; j < m; ++j) {
      const Vector3<S> ei = in.edges().col(j);
      const Vector3<S> eo = out.edges().col(j);
      EXPECT_TRUE(test::matrices_near(eo - n, scale * (ei - n), 4 * tol<S>()));
      EXPECT_NEAR(eo.dot(n), 1, tol<S>());
      // Side midpoints of the circumscribed polygon touch the circle (tangency).
      const Vector3<S> mid = (eo + out.edges().col((j + 1) % m)) / S(2);
      const Vector3<S> mt = mid - mid.dot(n) * n;
      EXPECT_NEAR(mt.norm(), mu, 4 * tol<S>());
      EXPECT_FALSE(out.contains(eo));  // vertices lie outside the circular cone
    }
  }
}

TYPED_TEST(FrictionConeTyped, ExactQuarterTurnsAndSymmetry) {
  using S = TypeParam;
  const FrictionCone<S> cone(Vector3<S>::UnitZ(), S(0.5), 8);
  // t1 = x, t2 = y: edge 2 is n + μ t2 exactly, edge 4 = n − μ t1, edge 6 = n − μ t2.
  EXPECT_TRUE(test::matrices_near(cone.edges().col(0), Vector3<S>(S(0.5), 0, 1), 0));
  EXPECT_TRUE(test::matrices_near(cone.edges().col(2), Vector3<S>(0, S(0.5), 1), 0));
  EXPECT_TRUE(test::matrices_near(cone.edges().col(4), Vector3<S>(S(-0.5), 0, 1), 0));
  EXPECT_TRUE(test::matrices_near(cone.edges().col(6), Vector3<S>(0, S(-0.5), 1), 0));
  for (int j = 0; j < 4; ++j) {
    const Vector3<S> a = cone.edges().col(j) - cone.normal();
    const Vector3<S> b = cone.edges().col(j + 4) - cone.normal();
    EXPECT_TRUE(test::matrices_near(a, -b, 0)) << "antipodal edges are exact negatives";
  }
}

TYPED_TEST(FrictionConeTyped, ContainsClosedForm) {
  using S = TypeParam;
  const FrictionCone<S> cone(Vector3<S>(0, 0, 2), S(0.5));  // normalised to +z
  EXPECT_TRUE(test::matrices_near(cone.normal(), Vector3<S>::UnitZ(), 0));
  EXPECT_TRUE(cone.contains(Vector3<S>(0, 0, 1)));
  EXPECT_TRUE(cone.contains(Vector3<S>::Zero()));             // apex
  EXPECT_TRUE(cone.contains(Vector3<S>(S(0.3), S(0.4), 1)));  // ‖f_t‖ = 0.5 = μ f_n
  EXPECT_FALSE(cone.contains(Vector3<S>(S(0.3), S(0.41), 1)));
  EXPECT_FALSE(cone.contains(Vector3<S>(0, 0, -1)));
  EXPECT_TRUE(cone.contains(Vector3<S>(S(0.3), S(0.41), 1), S(0.01)));
  EXPECT_FALSE(cone.contains(Vector3<S>(std::numeric_limits<S>::quiet_NaN(), 0, 1)));
}

TYPED_TEST(FrictionConeTyped, ContainmentIsMonotoneInFriction) {
  using S = TypeParam;
  std::mt19937 rng{kSeed + 3};
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Vector3<S> n = random_unit<S>(rng);
  const FrictionCone<S> c1(n, S(0.2)), c2(n, S(0.5)), c3(n, S(1.0));
  int inside1 = 0, inside3 = 0;
  for (int i = 0; i < 2000; ++i) {
    const Vector3<S> f(static_cast<S>(u(rng)), static_cast<S>(u(rng)), static_cast<S>(u(rng)));
    if (c1.contains(f)) {
      ++inside1;
      EXPECT_TRUE(c2.contains(f));
    }
    if (c2.contains(f)) {
      EXPECT_TRUE(c3.contains(f));
    }
    if (c3.contains(f)) ++inside3;
  }
  EXPECT_GT(inside1, 0);
  EXPECT_GT(inside3, inside1);
}

TYPED_TEST(FrictionConeTyped, PolyhedralNesting) {
  using S = TypeParam;
  std::mt19937 rng{kSeed + 4};
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int m : {3, 5, 8}) {
    const Vector3<S> n = random_unit<S>(rng);
    const FrictionCone<S> in(n, S(0.6), m, ConeApproximation::kInscribed);
    const FrictionCone<S> out(n, S(0.6), m, ConeApproximation::kCircumscribed);
    int strict = 0;
    for (int i = 0; i < 2000; ++i) {
      const Vector3<S> f(static_cast<S>(u(rng)), static_cast<S>(u(rng)), static_cast<S>(u(rng)));
      if (in.contains_polyhedral(f)) {
        EXPECT_TRUE(in.contains(f, tol<S>()));
      }
      if (in.contains(f)) {
        EXPECT_TRUE(out.contains_polyhedral(f, tol<S>()));
      }
      if (out.contains_polyhedral(f) && !in.contains_polyhedral(f)) ++strict;
    }
    EXPECT_GT(strict, 0);
    // The edges span the polyhedral cone: nonnegative combinations are inside.
    std::uniform_real_distribution<double> w(0.0, 1.0);
    for (int i = 0; i < 200; ++i) {
      Vector3<S> f = Vector3<S>::Zero();
      for (int j = 0; j < m; ++j) f += static_cast<S>(w(rng)) * in.edges().col(j);
      EXPECT_TRUE(in.contains_polyhedral(f, 8 * tol<S>()));
    }
    for (int j = 0; j < m; ++j) {
      EXPECT_TRUE(in.contains_polyhedral(in.edges().col(j), 4 * tol<S>()));
      EXPECT_TRUE(out.contains_polyhedral(out.edges().col(j), 4 * tol<S>()));
      EXPECT_FALSE(in.contains_polyhedral(out.edges().col(j)));
    }
  }
}

TYPED_TEST(FrictionConeTyped, ZeroFrictionAndModelConstructor) {
  using S = TypeParam;
  const Vector3<S> n = Vector3<S>(0, 1, 1).normalized();
  const FrictionCone<S> c0(n, S(0), 5);
  for (int j = 0; j < 5; ++j) EXPECT_TRUE(test::matrices_near(c0.edges().col(j), c0.normal(), 0));
  ContactModel<S> m;
  m.type = ContactType::kFrictionless;  // ignored by the cone
  m.friction = S(0.3);
  m.num_edges = 6;
  m.approximation = ConeApproximation::kCircumscribed;
  const FrictionCone<S> a(n, m);
  const FrictionCone<S> b(n, S(0.3), 6, ConeApproximation::kCircumscribed);
  EXPECT_TRUE(test::matrices_near(a.edges(), b.edges(), 0));
  EXPECT_EQ(a.approximation(), ConeApproximation::kCircumscribed);
  EXPECT_EQ(a.friction(), S(0.3));
}

TYPED_TEST(FrictionConeTyped, TinyAndHugeNormalsAreNormalised) {
  using S = TypeParam;
  const FrictionCone<S> ref(Vector3<S>(0, 3, 4));
  for (S scale : {S(1e-30), S(1e30)}) {
    const FrictionCone<S> c(Vector3<S>(0, 3, 4) * scale);
    EXPECT_TRUE(test::matrices_near(c.normal(), ref.normal(), tol<S>()));
    EXPECT_TRUE(test::matrices_near(c.edges(), ref.edges(), 4 * tol<S>()));
  }
}

TYPED_TEST(FrictionConeTyped, Deterministic) {
  using S = TypeParam;
  const Vector3<S> n(S(0.3), S(-0.7), S(0.2));
  const FrictionCone<S> a(n, S(0.45), 11, ConeApproximation::kInscribed,
                          TangentBasisRule::kReferenceDirection, Vector3<S>(1, 1, 0));
  const FrictionCone<S> b(n, S(0.45), 11, ConeApproximation::kInscribed,
                          TangentBasisRule::kReferenceDirection, Vector3<S>(1, 1, 0));
  EXPECT_TRUE((a.edges().array() == b.edges().array()).all());
}

TYPED_TEST(FrictionConeTyped, BadInputsThrowWithMessage) {
  using S = TypeParam;
  const Vector3<S> n = Vector3<S>::UnitZ();
  const S nan = std::numeric_limits<S>::quiet_NaN();
  const S inf = std::numeric_limits<S>::infinity();
  EXPECT_THAT(invalid_argument_message([&] { FrictionCone<S> c(n, S(-0.1)); }),
              HasSubstr("graspkit::FrictionCone: friction (mu) must be finite and >= 0, got "
                        "friction = -0.1"));
  EXPECT_THAT(invalid_argument_message([&] { FrictionCone<S> c(n, nan); }),
              HasSubstr("friction = nan"));
  EXPECT_THAT(invalid_argument_message([&] { FrictionCone<S> c(n, inf); }),
              HasSubstr("friction = inf"));
  EXPECT_THAT(
      invalid_argument_message([&] { FrictionCone<S> c(n, S(0.5), 2); }),
      HasSubstr("graspkit::FrictionCone: num_edges must be in [3, 65536], got num_edges = 2"));
  EXPECT_THAT(invalid_argument_message([&] { FrictionCone<S> c(Vector3<S>::Zero()); }),
              HasSubstr("graspkit::FrictionCone: normal must be a non-zero vector, got (0, 0, 0)"));
  EXPECT_THAT(invalid_argument_message([&] { FrictionCone<S> c(Vector3<S>(0, nan, 1)); }),
              HasSubstr("graspkit::FrictionCone: normal must be finite, got (0, nan, 1)"));
  EXPECT_THAT(invalid_argument_message([&] {
                FrictionCone<S> c(n, S(0.5), 8, ConeApproximation::kInscribed,
                                  TangentBasisRule::kReferenceDirection, Vector3<S>::Zero());
              }),
              HasSubstr("tangent_reference must be non-zero"));
  EXPECT_THAT(invalid_argument_message([&] { (void)tangent_basis<S>(Vector3<S>::Zero()); }),
              HasSubstr("graspkit::tangent_basis: normal must be a non-zero vector"));
  EXPECT_THAT(invalid_argument_message([&] {
                (void)tangent_basis<S>(n, TangentBasisRule::kReferenceDirection,
                                       Vector3<S>(inf, 0, 0));
              }),
              HasSubstr("graspkit::tangent_basis: reference has a non-finite entry"));
}

}  // namespace
}  // namespace graspkit
