// The exact 3-D orientation predicate (geometry/detail/exact_orient.hpp) against an integer
// oracle, and the exact 3-D construction of the Quickhull engine (build_exact3): every input
// point on or below every triangle in exact arithmetic, a closed triangulated sphere, on
// near-coplanar and exactly coplanar inputs.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "graspkit/geometry/detail/exact_orient.hpp"
#include "graspkit/geometry/detail/exact_orient_nd.hpp"
#include "graspkit/geometry/quickhull.hpp"
#include "support/point_sets.hpp"

namespace graspkit {
namespace test {
namespace {

__extension__ typedef __int128 I128;  // GCC / Clang; __extension__ for -Wpedantic

/// Exact sign of det[a − d; b − d; c − d] for integer coordinates (|x| < 2^40: the products
/// of three differences stay far below 2^127).
int integer_orient(const long long* a, const long long* b, const long long* c, const long long* d) {
  I128 u[3], v[3], w[3];
  for (int i = 0; i < 3; ++i) {
    u[i] = static_cast<I128>(a[i]) - d[i];
    v[i] = static_cast<I128>(b[i]) - d[i];
    w[i] = static_cast<I128>(c[i]) - d[i];
  }
  const I128 det = u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) +
                   u[2] * (v[0] * w[1] - v[1] * w[0]);
  return det > 0 ? 1 : det < 0 ? -1 : 0;
}

struct IntPoints {
  long long p[4][3];
};

/// Four integer points: a, b, c random in [−2^20, 2^20]^3 (plus an offset), d an integer
/// combination of them moved by at most `jitter` units per coordinate, so that the four are
/// coplanar or within a few units of it.
IntPoints near_coplanar(std::mt19937_64& rng, long long offset, int jitter) {
  std::uniform_int_distribution<long long> coord(-(1LL << 20), 1LL << 20);
  std::uniform_int_distribution<long long> coef(-3, 3);
  std::uniform_int_distribution<int> jit(-jitter, jitter);
  IntPoints q{};
  for (int k = 0; k < 3; ++k)
    for (int i = 0; i < 3; ++i) q.p[k][i] = coord(rng) + offset;
  const long long s = coef(rng), t = coef(rng);
  for (int i = 0; i < 3; ++i)
    q.p[3][i] = q.p[0][i] + s * (q.p[1][i] - q.p[0][i]) + t * (q.p[2][i] - q.p[0][i]) + jit(rng);
  return q;
}

TEST(ExactOrient, MatchesIntegerOracleOnNearCoplanarPoints) {
  std::mt19937_64 rng(11);
  int zeros = 0, filtered_out = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    // offsets up to 2^39 make the floating-point filter fail (the determinant is tiny against
    // the coordinates); the scale 2^-k keeps every coordinate exact in double
    const long long offset = trial % 3 == 0 ? 0 : (trial % 3 == 1 ? (1LL << 30) : (1LL << 39));
    const IntPoints q = near_coplanar(rng, offset, trial % 4);
    const double scale = std::ldexp(1.0, -(trial % 7) * 9);
    double x[4][3];
    for (int k = 0; k < 4; ++k)
      for (int i = 0; i < 3; ++i) x[k][i] = static_cast<double>(q.p[k][i]) * scale;
    const int want = integer_orient(q.p[0], q.p[1], q.p[2], q.p[3]);
    const int got = detail::orient3d(x[0], x[1], x[2], x[3]);
    ASSERT_EQ(got, want) << "trial " << trial;
    ASSERT_EQ(detail::orient3d_exact(x[0], x[1], x[2], x[3]), want) << "trial " << trial;
    ASSERT_EQ(detail::orient3d_expansion(x[0], x[1], x[2], x[3]), want) << "trial " << trial;
    zeros += want == 0 ? 1 : 0;
    // the double determinant alone gets some of these wrong
    const double* a = x[0];
    const double* b = x[1];
    const double* c = x[2];
    const double* d = x[3];
    const double det =
        (a[0] - d[0]) * ((b[1] - d[1]) * (c[2] - d[2]) - (b[2] - d[2]) * (c[1] - d[1])) -
        (a[1] - d[1]) * ((b[0] - d[0]) * (c[2] - d[2]) - (b[2] - d[2]) * (c[0] - d[0])) +
        (a[2] - d[2]) * ((b[0] - d[0]) * (c[1] - d[1]) - (b[1] - d[1]) * (c[0] - d[0]));
    filtered_out += (det > 0 ? 1 : det < 0 ? -1 : 0) != want ? 1 : 0;
  }
  EXPECT_GT(zeros, 1000);        // exactly coplanar cases were exercised
  EXPECT_GT(filtered_out, 100);  // and cases the plain double determinant gets wrong
}

// Differences that are not exact doubles (coordinates from 1e-20 to 1e20): the general
// expansion stage. a, b, c span the plane z = 0 with normal (b − a) × (c − a) along +z, so the
// sign is −sgn(h) for d = (x, y, h), and 0 for h = 0.
TEST(ExactOrient, MixedMagnitudesTakeTheGeneralStage) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> expo(-20, 20);
  std::uniform_int_distribution<int> sgn(0, 1);
  auto mixed = [&] { return (sgn(rng) ? 1.0 : -1.0) * std::pow(10.0, expo(rng)); };
  for (int trial = 0; trial < 5000; ++trial) {
    const double a[3] = {0, 0, 0}, b[3] = {std::abs(mixed()), 0, 0},
                 c[3] = {0, std::abs(mixed()), 0};
    const double h = trial % 5 == 0 ? 0.0 : mixed() * 1e-100;
    const double d[3] = {mixed(), mixed(), h};
    const double a2[3] = {mixed(), 0, 0};  // a second point on the x axis: (b − a2) ∥ x
    const int want = h > 0 ? -1 : h < 0 ? 1 : 0;
    ASSERT_EQ(detail::orient3d(a, b, c, d), want) << "trial " << trial;
    ASSERT_EQ(detail::orient3d_expansion(a, b, c, d), want) << "trial " << trial;
    // translated along the plane by a2 (inexact differences, same plane): same sign
    const double sb = b[0] > a2[0] ? 1 : b[0] < a2[0] ? -1 : 0;
    ASSERT_EQ(detail::orient3d(a2, b, c, d), c[1] > 0 ? static_cast<int>(sb) * want : 0)
        << "trial " << trial;
  }
}

// Four points sharing one coordinate exactly (an axis-aligned face: a box, a cylinder's cap)
// are coplanar whatever the other differences: the exact stage returns 0 at once. One ulp off
// in that coordinate, the general stage decides, and both agree with it.
TEST(ExactOrient, SharedCoordinateIsExactlyCoplanar) {
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> expo(-8, 8);
  std::uniform_int_distribution<int> sgn(0, 1);
  auto mixed = [&] { return (sgn(rng) ? 1.0 : -1.0) * std::pow(10.0, expo(rng)); };
  int nonzero = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const int axis = trial % 3;
    double x[4][3];
    for (int k = 0; k < 4; ++k)
      for (int i = 0; i < 3; ++i) x[k][i] = mixed();
    const double shared = mixed();
    for (int k = 0; k < 4; ++k) x[k][axis] = shared;
    ASSERT_EQ(detail::orient3d_exact(x[0], x[1], x[2], x[3]), 0) << "trial " << trial;
    ASSERT_EQ(detail::orient3d_expansion(x[0], x[1], x[2], x[3]), 0) << "trial " << trial;
    // any of the four moved by one ulp off the shared plane
    const int moved = (trial / 3) % 4;
    x[moved][axis] = std::nextafter(shared, trial % 2 ? 1e300 : -1e300);
    const int want = detail::orient3d_expansion(x[0], x[1], x[2], x[3]);
    ASSERT_EQ(detail::orient3d_exact(x[0], x[1], x[2], x[3]), want) << "trial " << trial;
    ASSERT_EQ(detail::orient3d(x[0], x[1], x[2], x[3]), want) << "trial " << trial;
    nonzero += want != 0 ? 1 : 0;
  }
  EXPECT_GT(nonzero, 2900);  // (zero only where the other three are collinear in projection)
}

// Coplanar points moved off their plane by rounding (a rotated face): the double filter
// cannot decide them, the double-double stage of orient3d_exact can; every sign agrees with
// the plain expansion, and the exactly coplanar (unrotated) copies give 0.
TEST(ExactOrient, RoundedRotatedFacesAgreeWithTheExpansion) {
  std::mt19937_64 rng(29);
  std::uniform_real_distribution<double> u(-1, 1);
  int nonzero = 0, decided = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    const Eigen::Matrix3d r = random_rotation(3, rng);
    const double z = u(rng);
    double x[4][3], y[4][3];
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector3d p(u(rng), u(rng), z);
      const Eigen::Vector3d q = r * p;
      for (int i = 0; i < 3; ++i) {
        x[k][i] = p(i);
        y[k][i] = q(i);
      }
    }
    ASSERT_EQ(detail::orient3d_exact(x[0], x[1], x[2], x[3]), 0) << "trial " << trial;
    const int want = detail::orient3d_expansion(y[0], y[1], y[2], y[3]);
    ASSERT_EQ(detail::orient3d_exact(y[0], y[1], y[2], y[3]), want) << "trial " << trial;
    ASSERT_EQ(detail::orient3d(y[0], y[1], y[2], y[3]), want) << "trial " << trial;
    // the double-double stage, where it decides, decides right
    const double* rows[4] = {y[0], y[1], y[2], y[3]};
    const int dd = detail::ExactOrientation::dd_filtered_sign(3, rows);
    if (dd != 0) {
      ASSERT_EQ(dd, want) << "trial " << trial;
    }
    nonzero += want != 0 ? 1 : 0;
    decided += dd != 0 ? 1 : 0;
  }
  EXPECT_GT(nonzero, 3900);  // rounding moved the rotated quadruples off their plane
  EXPECT_GT(decided, 3900);  // and the double-double stage decides them (4000 of 4000 here)
}

TEST(ExactOrient, SignConventionAndAntisymmetry) {
  const double a[3] = {0, 0, 0}, b[3] = {1, 0, 0}, c[3] = {0, 1, 0};
  const double up[3] = {0, 0, 1}, down[3] = {0.3, 0.2, -1e-300}, on[3] = {5, -7, 0};
  // d on the side the right-hand normal (b − a) × (c − a) points to: negative
  EXPECT_EQ(detail::orient3d(a, b, c, up), -1);
  EXPECT_EQ(detail::orient3d(a, b, c, down), 1);
  EXPECT_EQ(detail::orient3d(a, b, c, on), 0);
  std::mt19937_64 rng(5);
  for (int trial = 0; trial < 2000; ++trial) {
    const IntPoints q = near_coplanar(rng, 1LL << 35, 1);
    double x[4][3];
    for (int k = 0; k < 4; ++k)
      for (int i = 0; i < 3; ++i) x[k][i] = static_cast<double>(q.p[k][i]) * 1e-3;  // inexact
    const int s = detail::orient3d(x[0], x[1], x[2], x[3]);
    EXPECT_EQ(detail::orient3d(x[1], x[0], x[2], x[3]), -s);
    EXPECT_EQ(detail::orient3d(x[0], x[2], x[1], x[3]), -s);
    EXPECT_EQ(detail::orient3d(x[3], x[1], x[2], x[0]), -s);
    EXPECT_EQ(detail::orient3d(x[1], x[2], x[0], x[3]), s);  // cyclic
  }
}

/// Builds the engine's simplicial hull of P and checks it in exact arithmetic: every point on
/// or below every triangle (the interior point is strictly below), neighbours symmetric and
/// sharing an edge, and Euler's F = 2V − 4 of a triangulated sphere.
void expect_exact_simplicial_hull(const Eigen::Matrix3Xd& P, const std::string& what) {
  detail::QuickhullEngine<3> e;
  e.load(P);
  double maxabs = 0, radius = 0;
  e.extent(&maxabs, &radius);
  const double tol = 64 * 2.220446049250313e-16 * radius + 24 * 2.220446049250313e-16 * maxabs;
  ASSERT_EQ(e.compute_rank(tol), 3) << what;
  ASSERT_TRUE(e.build_exact3(tol)) << what;
  ASSERT_TRUE(e.exact()) << what;
  std::vector<int> is_vertex(static_cast<std::size_t>(P.cols()), 0);
  int facets = 0, violations = 0;
  for (int f = 0; f < e.facet_capacity(); ++f) {
    if (!e.alive(f)) continue;
    ++facets;
    const int* v = e.fverts(f);
    const int inner = detail::orient3d(e.point(v[0]), e.point(v[1]), e.point(v[2]), e.interior());
    ASSERT_NE(inner, 0) << what;
    for (int k = 0; k < 3; ++k) {
      is_vertex[static_cast<std::size_t>(v[k])] = 1;
      const int g = e.fnbrs(f)[k];
      ASSERT_TRUE(e.alive(g)) << what;
      int shared = 0, back = 0;
      for (int l = 0; l < 3; ++l) {
        back += e.fnbrs(g)[l] == f ? 1 : 0;
        for (int m = 0; m < 3; ++m) shared += (m != k && e.fverts(g)[l] == v[m]) ? 1 : 0;
      }
      EXPECT_EQ(back, 1) << what << ": facet " << f;
      EXPECT_EQ(shared, 2) << what << ": facet " << f;
    }
    for (int q = 0; q < P.cols(); ++q)
      violations +=
          detail::orient3d(e.point(v[0]), e.point(v[1]), e.point(v[2]), e.point(q)) == -inner ? 1
                                                                                              : 0;
  }
  EXPECT_EQ(violations, 0) << what << ": points strictly above a triangle";
  int vertices = 0;
  for (const int x : is_vertex) vertices += x;
  EXPECT_EQ(facets, 2 * vertices - 4) << what;
}

TEST(QuickhullExact3, NoisyCubeSurfacesAreExactHulls) {
  for (const double noise : {0.0, 1e-15, 3e-14, 1e-13, 1e-9}) {
    std::mt19937 rng(7);
    expect_exact_simplicial_hull(noisy_cube_surface_points(2000, noise, rng),
                                 "noise " + std::to_string(noise));
  }
  std::mt19937 rng(2);  // a session-6 collapse (bug B8)
  expect_exact_simplicial_hull(noisy_cube_surface_points(10000, 1e-13, rng), "10k seed 2");
  // extreme scales and a far translation (the double-distance filter of each triangle scales
  // with the extent; the exact stage must take over where it cannot decide)
  std::mt19937 rng2(9);
  const Eigen::Matrix3Xd P = noisy_cube_surface_points(2000, 1e-13, rng2);
  expect_exact_simplicial_hull(P * 1e-6, "scale 1e-6");
  expect_exact_simplicial_hull(P * 1e6, "scale 1e6");
  expect_exact_simplicial_hull(P.colwise() + Eigen::Vector3d(1e3, -2e3, 5e2), "offset 1e3");
}

// A slab 1e-11 thick (about 700 tol): the interior point lies within ~1e-11 of the two large
// faces, so the double planes are oriented by the exact signs, not by the interior point.
TEST(QuickhullExact3, ThinSlab) {
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-1, 1);
  Eigen::Matrix3Xd P(3, 3000);
  for (int j = 0; j < P.cols(); ++j) P.col(j) = Eigen::Vector3d(u(rng), u(rng), 5e-12 * u(rng));
  expect_exact_simplicial_hull(P, "slab");
  const auto hull = quickhull<double, 3>(P);
  ASSERT_EQ(hull.status(), HullStatus::kOk);
  EXPECT_LE(((hull.normals().transpose() * P).colwise() - hull.offsets()).maxCoeff(),
            hull.tolerance());
  EXPECT_NEAR(hull.volume(), 4 * 1e-11, 4e-12);
}

TEST(QuickhullExact3, LatticeWithExactlyCoplanarFaces) {
  // the 5 x 5 x 5 integer lattice: 98 of its points lie on the cube's faces, all but the 8
  // corners exactly inside a face or an edge
  Eigen::Matrix3Xd P(3, 125);
  int c = 0;
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j)
      for (int k = 0; k < 5; ++k) P.col(c++) = Eigen::Vector3d(i, j, k) * 0.1;  // inexact 0.1
  expect_exact_simplicial_hull(P, "lattice");
  // merged: the cube's 6 faces and 8 corners, whatever the triangulation of the faces
  const auto hull = quickhull<double, 3>(P);
  ASSERT_EQ(hull.status(), HullStatus::kOk);
  EXPECT_EQ(hull.num_facets(), 6);
  EXPECT_EQ(hull.vertices(), (std::vector<int>{0, 4, 20, 24, 100, 104, 120, 124}));
  EXPECT_NEAR(hull.volume(), 0.4 * 0.4 * 0.4, 1e-15);
  for (int f = 0; f < 6; ++f) EXPECT_EQ(hull.facet_neighbors()[f].size(), 4u);
}

TEST(QuickhullExact3, DynamicDimensionBuildsTheSameHull) {
  std::mt19937 rng(3);
  const Eigen::Matrix3Xd P = noisy_cube_surface_points(500, 1e-13, rng);
  detail::QuickhullEngine<Eigen::Dynamic> e;
  e.load(Eigen::MatrixXd(P));
  ASSERT_EQ(e.compute_rank(1e-13), 3);
  EXPECT_TRUE(e.build_exact3(1e-13));
  EXPECT_TRUE(e.exact());
  detail::QuickhullEngine<3> e3;
  e3.load(P);
  ASSERT_EQ(e3.compute_rank(1e-13), 3);
  EXPECT_TRUE(e3.build_exact3(1e-13));
  ASSERT_EQ(e.facet_capacity(), e3.facet_capacity());
  for (int f = 0; f < e.facet_capacity(); ++f) {
    ASSERT_EQ(e.alive(f), e3.alive(f));
    if (!e.alive(f)) continue;
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(e.fverts(f)[k], e3.fverts(f)[k]);
      EXPECT_EQ(e.fnbrs(f)[k], e3.fnbrs(f)[k]);
    }
  }
  // a later tolerance-based build clears the flag
  e.build(1e-13);
  EXPECT_FALSE(e.exact());
}

}  // namespace
}  // namespace test
}  // namespace graspkit
