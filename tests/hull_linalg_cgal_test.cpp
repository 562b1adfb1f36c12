// Double-double arithmetic and the accurate (sliver-safe) facet normal of the hull engines,
// checked against exact rational arithmetic (CGAL::Gmpq, GMP rationals; tests only): the
// error-free transformations are exact, the double-double quotient is accurate to ~1e-31, and
// accurate_null_vector() gives the exact normal of a sliver simplex to a few ulps where a
// double Householder QR is off by orders of magnitude more.

#include <CGAL/Gmpq.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "graspkit/geometry/detail/double_double.hpp"
#include "graspkit/geometry/detail/hull_linalg.hpp"
#include "support/point_sets.hpp"

namespace {

using graspkit::detail::DoubleDouble;
using Q = CGAL::Gmpq;

Q exact(double x) { return Q(x); }
Q exact(DoubleDouble x) { return Q(x.hi) + Q(x.lo); }

/// |a − b| / |b| as a double (b != 0).
double relative_error(const Q& a, const Q& b) {
  const Q diff = a - b;
  return std::abs(CGAL::to_double(diff)) / std::abs(CGAL::to_double(b));
}

/// Random doubles spread over many binades, with both signs.
double random_double(std::mt19937& rng) {
  std::uniform_real_distribution<double> m(-1.0, 1.0);
  std::uniform_int_distribution<int> e(-40, 40);
  return std::ldexp(m(rng), e(rng));
}

TEST(DoubleDouble, ErrorFreeTransformationsAreExact) {
  std::mt19937 rng{601};
  for (int t = 0; t < 2000; ++t) {
    const double a = random_double(rng), b = random_double(rng);
    const DoubleDouble s = graspkit::detail::two_sum(a, b);
    EXPECT_EQ(exact(s), exact(a) + exact(b)) << a << " + " << b;
    EXPECT_EQ(s.hi, a + b);
    const DoubleDouble p = graspkit::detail::two_prod(a, b);
    EXPECT_EQ(exact(p), exact(a) * exact(b)) << a << " * " << b;
    EXPECT_EQ(p.hi, a * b);
    const double big = std::abs(a) >= std::abs(b) ? a : b,
                 small = std::abs(a) >= std::abs(b) ? b : a;
    EXPECT_EQ(exact(graspkit::detail::quick_two_sum(big, small)), exact(a) + exact(b));
  }
}

TEST(DoubleDouble, ArithmeticIsAccurateToAbout106Bits) {
  std::mt19937 rng{602};
  const double tol = 1e-30;
  for (int t = 0; t < 1000; ++t) {
    const DoubleDouble x = graspkit::detail::two_prod(random_double(rng), random_double(rng));
    const DoubleDouble y = graspkit::detail::two_prod(random_double(rng), random_double(rng));
    const Q qx = exact(x), qy = exact(y);
    EXPECT_LT(relative_error(exact(graspkit::detail::dd_mul(x, y)), qx * qy), tol);
    EXPECT_LT(relative_error(exact(graspkit::detail::dd_div(x, y)), qx / qy), tol);
    // sums and differences are accurate relative to the larger operand
    const double scale = std::max(std::abs(x.hi), std::abs(y.hi));
    const Q add_err = exact(graspkit::detail::dd_add(x, y)) - (qx + qy);
    EXPECT_LT(std::abs(CGAL::to_double(add_err)) / scale, tol);
    const Q sub_err = exact(graspkit::detail::dd_sub(x, y)) - (qx - qy);
    EXPECT_LT(std::abs(CGAL::to_double(sub_err)) / scale, tol);
  }
}

TEST(DoubleDouble, DifferenceOfNearlyEqualValuesIsAccurate) {
  // Cancellation: y = x + δ with δ 1e-10…1e-25 of |x|; the difference must keep its ~106-bit
  // relative accuracy with respect to |x| (a double subtraction would keep 0 bits of δ below
  // ulp(x)).
  std::mt19937 rng{603};
  for (int t = 0; t < 1000; ++t) {
    const DoubleDouble x = graspkit::detail::two_prod(random_double(rng), random_double(rng));
    const int k = 10 + t % 16;
    const DoubleDouble delta =
        graspkit::detail::two_prod(x.hi, std::ldexp(1.0 + random_double(rng) * 1e-20, -3 * k));
    const DoubleDouble y = graspkit::detail::dd_add(x, delta);
    const Q exact_diff = exact(x) - exact(y);
    const Q err = exact(graspkit::detail::dd_sub(x, y)) - exact_diff;
    EXPECT_LT(std::abs(CGAL::to_double(err)) / std::abs(x.hi), 1e-30) << "k = " << k;
    EXPECT_NE(exact_diff, Q(0));
  }
}

/// Exact determinant of a small square matrix of rationals (Gaussian elimination).
Q exact_determinant(std::vector<std::vector<Q>> a) {
  const int n = static_cast<int>(a.size());
  Q det(1);
  for (int j = 0; j < n; ++j) {
    int p = j;
    while (p < n && a[p][j] == Q(0)) ++p;
    if (p == n) return Q(0);
    if (p != j) {
      std::swap(a[p], a[j]);
      det = -det;
    }
    det *= a[j][j];
    for (int i = j + 1; i < n; ++i) {
      const Q f = a[i][j] / a[j][j];
      for (int c = j; c < n; ++c) a[i][c] -= f * a[j][c];
    }
  }
  return det;
}

/// The exact normal of the hyperplane through the d columns of `x` (cofactors of the exact
/// differences), rounded to double and normalised.
Eigen::VectorXd exact_normal(const Eigen::MatrixXd& x) {
  const int d = static_cast<int>(x.rows());
  std::vector<std::vector<Q>> diff(static_cast<std::size_t>(d - 1), std::vector<Q>(d));
  for (int k = 1; k < d; ++k)
    for (int i = 0; i < d; ++i) diff[k - 1][i] = exact(x(i, k)) - exact(x(i, 0));
  Eigen::VectorXd n(d);
  for (int i = 0; i < d; ++i) {
    std::vector<std::vector<Q>> minor(static_cast<std::size_t>(d - 1));
    for (int k = 0; k < d - 1; ++k)
      for (int c = 0; c < d; ++c)
        if (c != i) minor[k].push_back(diff[k][c]);
    const Q cof = exact_determinant(minor);
    n(i) = CGAL::to_double(i % 2 == 0 ? cof : -cof);
  }
  return n.normalized();
}

/// A sliver simplex: d points, the last within `height` of the affine span of the others.
Eigen::MatrixXd sliver_simplex(int d, double height, std::mt19937& rng) {
  Eigen::MatrixXd x = graspkit::test::ball_points(d, d, rng);
  Eigen::VectorXd c = Eigen::VectorXd::Zero(d);
  for (int k = 0; k < d - 1; ++k) c += x.col(k) / (d - 1);
  // foot point: the centroid of the others moved along their span, then lifted by `height`
  Eigen::MatrixXd span(d, d - 2);
  for (int k = 1; k < d - 1; ++k) span.col(k - 1) = x.col(k) - x.col(0);
  Eigen::VectorXd off = x.col(d - 1) - c;
  if (d > 2) {
    const Eigen::HouseholderQR<Eigen::MatrixXd> qr(span);
    const Eigen::MatrixXd qfull = qr.householderQ();
    const Eigen::MatrixXd q = qfull.leftCols(d - 2);
    off -= q * (q.transpose() * off);
  }
  x.col(d - 1) = c + 0.5 * (x.col(1) - x.col(0)) + height * off.normalized();
  return x;
}

/// Angle-like distance between two unit vectors up to sign.
double direction_error(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return std::min((a - b).norm(), (a + b).norm());
}

TEST(AccurateNullVector, MatchesTheExactNormalOfSliverSimplices) {
  std::mt19937 rng{603};
  const double eps = std::numeric_limits<double>::epsilon();
  for (const int d : {3, 4, 5, 6}) {
    double worst_double = 0, worst_accurate = 0;
    for (const double h : {1e-4, 1e-7, 1e-10, 1e-12}) {
      for (int t = 0; t < 5; ++t) {
        const Eigen::MatrixXd x = sliver_simplex(d, h, rng);
        const Eigen::VectorXd exact_n = exact_normal(x);
        // double Householder QR, the engines' first estimate
        double a[graspkit::detail::kHullMaxDim * graspkit::detail::kHullMaxDim];
        for (int k = 1; k < d; ++k)
          for (int i = 0; i < d; ++i) a[(k - 1) * d + i] = x(i, k) - x(i, 0);
        double n[graspkit::detail::kHullMaxDim];
        graspkit::detail::householder_null_vector(a, d, n);
        const Eigen::VectorXd nd = Eigen::Map<Eigen::VectorXd>(n, d);
        worst_double = std::max(worst_double, direction_error(nd, exact_n));
        const double before_sign = nd.dot(exact_n);
        std::vector<double> packed(x.data(), x.data() + x.size());
        std::vector<int> verts(static_cast<std::size_t>(d));
        for (int k = 0; k < d; ++k) verts[static_cast<std::size_t>(k)] = k;
        ASSERT_TRUE(graspkit::detail::accurate_null_vector(packed.data(), d, verts.data(), n));
        const Eigen::VectorXd na = Eigen::Map<Eigen::VectorXd>(n, d);
        EXPECT_NEAR(na.norm(), 1.0, 4 * eps);
        EXPECT_GT(na.dot(exact_n) * before_sign, 0) << "orientation of the estimate kept";
        const double err = direction_error(na, exact_n);
        worst_accurate = std::max(worst_accurate, err);
        EXPECT_LE(err, 16 * eps) << "d=" << d << " height " << h;
      }
    }
    // the test can fail: the double normal of the thinnest slivers is far off
    EXPECT_GT(worst_double, 1e-9) << "d=" << d;
    EXPECT_LE(worst_accurate, 16 * eps) << "d=" << d;
  }
}

// The exact d-D construction reads R from householder_null_vector() for its plane-error bound
// (quickhull_engine.hpp, exact_plane_nd): R^T R = A^T A, min |R_jj| is the return value, R's
// diagonal magnitudes are Eigen's Householder QR's, and the normal is a unit vector orthogonal
// to A's columns.
TEST(HouseholderNullVector, LeavesTheRFactorOfTheColumns) {
  std::mt19937 rng{605};
  std::normal_distribution<double> g;
  const double eps = std::numeric_limits<double>::epsilon();
  for (const int d : {2, 3, 4, 5, 6}) {
    for (int t = 0; t < 20; ++t) {
      const int m = d - 1;
      Eigen::MatrixXd am(d, m);
      for (int j = 0; j < m; ++j)
        for (int i = 0; i < d; ++i) am(i, j) = g(rng);
      if (t % 4 == 1) am.col(m - 1) = am.col(0) * 0.5 + 1e-9 * am.col(m - 1);  // ill-conditioned
      double a[graspkit::detail::kHullMaxDim * graspkit::detail::kHullMaxDim];
      for (int j = 0; j < m; ++j)
        for (int i = 0; i < d; ++i) a[j * d + i] = am(i, j);
      double n[graspkit::detail::kHullMaxDim];
      const double rmin = graspkit::detail::householder_null_vector(a, d, n);
      Eigen::MatrixXd r = Eigen::MatrixXd::Zero(m, m);
      for (int j = 0; j < m; ++j)
        for (int i = 0; i <= j; ++i) r(i, j) = a[j * d + i];
      const double scale = am.squaredNorm();
      EXPECT_LE((r.transpose() * r - am.transpose() * am).cwiseAbs().maxCoeff(), 64 * eps * scale)
          << "d=" << d << " t=" << t;
      EXPECT_EQ(rmin, r.diagonal().cwiseAbs().minCoeff()) << "d=" << d << " t=" << t;
      const Eigen::HouseholderQR<Eigen::MatrixXd> qr(am);
      const Eigen::MatrixXd re = qr.matrixQR().topRows(m).triangularView<Eigen::Upper>();
      for (int j = 0; j < m; ++j)
        EXPECT_NEAR(std::abs(r(j, j)), std::abs(re(j, j)), 64 * eps * std::sqrt(scale))
            << "d=" << d << " t=" << t << " j=" << j;
      const Eigen::VectorXd nv = Eigen::Map<Eigen::VectorXd>(n, d);
      EXPECT_NEAR(nv.norm(), 1.0, 4 * eps);
      EXPECT_LE((am.transpose() * nv).cwiseAbs().maxCoeff(), 64 * eps * std::sqrt(scale));
    }
  }
}

TEST(AccurateNullVector, StartsFromAnAxisWhenTheEstimateLiesInTheSpan) {
  // The estimate is a difference vector (inside the simplex's span): the result is still the
  // exact normal, oriented to have a non-negative component along the estimate.
  std::mt19937 rng{604};
  const Eigen::MatrixXd x = sliver_simplex(5, 1e-8, rng);
  const Eigen::VectorXd exact_n = exact_normal(x);
  std::vector<double> packed(x.data(), x.data() + x.size());
  const int verts[5] = {0, 1, 2, 3, 4};
  Eigen::VectorXd guess = x.col(1) - x.col(0);
  double n[5];
  for (int i = 0; i < 5; ++i) n[i] = guess(i);
  ASSERT_TRUE(graspkit::detail::accurate_null_vector(packed.data(), 5, verts, n));
  EXPECT_LE(direction_error(Eigen::Map<Eigen::VectorXd>(n, 5), exact_n),
            16 * std::numeric_limits<double>::epsilon());
}

TEST(AccurateNullVector, ReportsAffinelyDependentPoints) {
  // Four points on a line in 3-D, and a repeated vertex in 4-D: no hyperplane, n unchanged.
  const double pts3[9] = {0, 0, 0, 1, 2, 3, 2, 4, 6};
  const int v3[3] = {0, 1, 2};
  double n3[3] = {0.6, 0.8, 0};
  EXPECT_FALSE(graspkit::detail::accurate_null_vector(pts3, 3, v3, n3));
  EXPECT_EQ(n3[0], 0.6);
  EXPECT_EQ(n3[1], 0.8);
  const double pts4[12] = {0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0};
  const int v4[4] = {0, 1, 2, 1};
  double n4[4] = {0, 0, 1, 0};
  EXPECT_FALSE(graspkit::detail::accurate_null_vector(pts4, 4, v4, n4));
  EXPECT_EQ(n4[2], 1.0);
}

}  // namespace
