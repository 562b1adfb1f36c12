// The exact d-dimensional orientation predicate (geometry/detail/exact_orient_nd.hpp) against
// an integer oracle and the 3-D predicate, and the exact construction of the Quickhull engine
// in 4-D and up (build_exact): every input point on or below every simplex in exact
// arithmetic, a closed simplicial surface, on near-coplanar and exactly coplanar inputs; and
// the workspace's use of it (the fallback of bug B10, QuickhullOptions::exact_construction).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "graspkit/geometry/detail/exact_orient.hpp"
#include "graspkit/geometry/detail/exact_orient_nd.hpp"
#include "graspkit/geometry/quickhull.hpp"
#include "support/hull_checker.hpp"
#include "support/point_sets.hpp"
#include "support/quickhull_diff.hpp"

namespace graspkit {
namespace test {
namespace {

__extension__ typedef __int128 I128;  // GCC / Clang; __extension__ for -Wpedantic

/// det of the k x k integer matrix a (row-major, row stride kHullMaxDim) by cofactor expansion.
I128 integer_det(const I128* a, int k) {
  if (k == 1) return a[0];
  I128 sum = 0;
  I128 sub[graspkit::detail::kHullMaxDim * graspkit::detail::kHullMaxDim];
  for (int j = 0; j < k; ++j) {
    for (int r = 1; r < k; ++r) {
      int c = 0;
      for (int col = 0; col < k; ++col)
        if (col != j)
          sub[(r - 1) * graspkit::detail::kHullMaxDim + c++] =
              a[r * graspkit::detail::kHullMaxDim + col];
    }
    const I128 minor = integer_det(sub, k - 1);
    sum += (j % 2 == 0 ? a[j] : -a[j]) * minor;
  }
  return sum;
}

/// Exact sign of the (d+1) x (d+1) determinant with rows (x_i, 1) for integer points: that of
/// the d x d determinant of the rows x_i − x_d (subtract the last row, expand along the ones).
int integer_orient(const std::vector<std::vector<long long>>& x, int d) {
  I128 a[graspkit::detail::kHullMaxDim * graspkit::detail::kHullMaxDim];
  for (int i = 0; i < d; ++i)
    for (int j = 0; j < d; ++j)
      a[i * graspkit::detail::kHullMaxDim + j] = static_cast<I128>(x[i][j]) - x[d][j];
  const I128 det = integer_det(a, d);
  return det > 0 ? 1 : det < 0 ? -1 : 0;
}

/// d + 1 integer points: d random in [−2^10, 2^10]^d, the last an integer affine combination
/// of them moved by at most `jitter` units per coordinate (coplanar or within a few units).
std::vector<std::vector<long long>> near_flat(std::mt19937_64& rng, int d, int jitter) {
  std::uniform_int_distribution<long long> coord(-(1LL << 10), 1LL << 10);
  std::uniform_int_distribution<long long> coef(-2, 2);
  std::uniform_int_distribution<int> jit(-jitter, jitter);
  std::vector<std::vector<long long>> x(static_cast<std::size_t>(d + 1),
                                        std::vector<long long>(static_cast<std::size_t>(d)));
  for (int k = 0; k < d; ++k)
    for (int i = 0; i < d; ++i) x[k][i] = coord(rng);
  std::vector<long long> c(static_cast<std::size_t>(d));
  for (int k = 1; k < d; ++k) c[k] = coef(rng);
  for (int i = 0; i < d; ++i) {
    long long v = x[0][i];
    for (int k = 1; k < d; ++k) v += c[k] * (x[k][i] - x[0][i]);
    x[d][i] = v + jit(rng);
  }
  return x;
}

TEST(ExactOrientationNd, MatchesIntegerOracleOnNearFlatSimplices) {
  std::mt19937_64 rng(5);
  graspkit::detail::ExactOrientation orient;
  for (int d = 2; d <= 6; ++d) {
    int zeros = 0, nonzeros = 0, decided = 0;
    for (int trial = 0; trial < 600; ++trial) {
      const auto x = near_flat(rng, d, trial % 3);
      // scaled by 2^-7 (exact) so that the coordinates are not integers
      std::vector<std::vector<double>> y(x.size());
      const double* rows[graspkit::detail::kHullMaxDim + 1];
      for (std::size_t k = 0; k < x.size(); ++k) {
        for (const long long v : x[k]) y[k].push_back(static_cast<double>(v) * 0.0078125);
        rows[k] = y[k].data();
      }
      const int expected = integer_orient(x, d);
      ASSERT_EQ(orient.sign(d, rows), expected) << "d " << d << " trial " << trial;
      // the double filter decides only when it is right
      const int filtered = graspkit::detail::ExactOrientation::filtered_sign(d, rows);
      ASSERT_TRUE(filtered == 0 || filtered == expected) << "d " << d << " trial " << trial;
      decided += filtered != 0 ? 1 : 0;
      // and so does the double-double stage, at least where the double filter does
      const int dd = graspkit::detail::ExactOrientation::dd_filtered_sign(d, rows);
      ASSERT_TRUE(dd == 0 || dd == expected) << "d " << d << " trial " << trial;
      if (filtered != 0) {
        ASSERT_EQ(dd, filtered) << "d " << d << " trial " << trial;
      }
      // the cofactors of the last row give the same sign
      std::vector<double> pool;
      const std::size_t at = orient.cofactors(d, rows, &pool);
      ASSERT_EQ(orient.cofactor_sign(d, pool.data() + at, rows[d]), expected)
          << "d " << d << " trial " << trial;
      (expected == 0 ? zeros : nonzeros) += 1;
    }
    // the generator reaches both outcomes; the filter decides nearly all nonzero signs (a
    // jitter of one unit in 2^10 leaves |det| far above its bound), the exact stage the rest
    EXPECT_GT(zeros, 50) << "d " << d;
    EXPECT_GT(nonzeros, 50) << "d " << d;
    EXPECT_GE(decided, 0.9 * nonzeros) << "d " << d;
  }
}

// The double-double stage between the double filter and the exact expansions: it decides only
// when it is right (against the exact sign), and it decides the determinants that the double
// filter leaves open down to ~1e-27 of the permanent: a point moved off the hyperplane of d
// points by 10^-k (k = 15 ... 27; at k = 15 the double filter decides part of them), and the
// point rounded onto that hyperplane (det ~ eps). Points rounded onto a flat of dimension d − 2
// (det ~ eps²) stay mostly undecided, never wrong.
TEST(ExactOrientationNd, DoubleDoubleFilterDecidesOnlyWhenRight) {
  using graspkit::detail::ExactOrientation;
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> u(-1, 1);
  ExactOrientation orient;
  for (int d = 2; d <= 6; ++d) {
    int open = 0, dd_decided = 0;
    for (int trial = 0; trial < 400; ++trial) {
      std::vector<std::vector<double>> x(static_cast<std::size_t>(d + 1),
                                         std::vector<double>(static_cast<std::size_t>(d)));
      const int kind = trial % 4;  // 0: off by 10^-k, 1: rounded onto it, 2/3: two lost dims
      const int base_points = kind >= 2 ? d - 1 : d;  // spanning a (d−1)- or (d−2)-flat
      for (int k = 0; k < base_points; ++k)
        for (int i = 0; i < d; ++i) x[k][i] = u(rng);
      for (int k = base_points; k <= d; ++k) {
        // an affine combination of the base points, rounded to double
        std::vector<double> c(static_cast<std::size_t>(base_points));
        double sum = 0;
        for (int b = 1; b < base_points; ++b) sum += (c[b] = u(rng));
        c[0] = 1 - sum;
        for (int i = 0; i < d; ++i) {
          double v = 0;
          for (int b = 0; b < base_points; ++b) v += c[b] * x[b][i];
          x[k][i] = v;
        }
      }
      if (kind == 0) x[d][trial % d] += std::pow(10.0, -(15 + (trial / 4) % 13));
      const double* rows[graspkit::detail::kHullMaxDim + 1];
      for (int k = 0; k <= d; ++k) rows[k] = x[k].data();
      const int exact = orient.sign(d, rows);
      const int filtered = ExactOrientation::filtered_sign(d, rows);
      const int dd = ExactOrientation::dd_filtered_sign(d, rows);
      ASSERT_TRUE(dd == 0 || dd == exact) << "d " << d << " trial " << trial;
      ASSERT_TRUE(filtered == 0 || filtered == exact) << "d " << d << " trial " << trial;
      if (kind <= 1 && filtered == 0 && exact != 0) {
        ++open;
        dd_decided += dd != 0 ? 1 : 0;
      }
    }
    EXPECT_GT(open, 100) << "d " << d;  // the double filter leaves these open
    EXPECT_GE(dd_decided, 0.9 * open) << "d " << d << ": " << dd_decided << " of " << open;
  }
}

// Coordinates from 1e-20 to 1e20: the d points v_0..v_{d-1} span the hyperplane x_0 = 0, and the
// last point is (h, ...): the sign is that of h times the orientation of the base (closed form),
// 0 for h = 0, however small h is against the other coordinates.
TEST(ExactOrientationNd, MixedMagnitudesAndTinyOffsets) {
  std::mt19937_64 rng(6);
  std::uniform_real_distribution<double> mant(1, 2);
  std::uniform_int_distribution<int> expo(-66, 66);
  graspkit::detail::ExactOrientation orient;
  for (int d = 3; d <= 6; ++d) {
    for (int trial = 0; trial < 200; ++trial) {
      std::vector<std::vector<double>> x(static_cast<std::size_t>(d + 1),
                                         std::vector<double>(static_cast<std::size_t>(d), 0.0));
      for (int k = 0; k < d; ++k)
        for (int i = 1; i < d; ++i) x[k][i] = std::ldexp(mant(rng), expo(rng)) * (i % 2 ? 1 : -1);
      for (int i = 1; i < d; ++i) x[d][i] = std::ldexp(mant(rng), expo(rng));
      const double* rows[graspkit::detail::kHullMaxDim + 1];
      for (int k = 0; k <= d; ++k) rows[k] = x[k].data();
      // the base's orientation: move the last point to x_0 = 1 (a well-separated point)
      x[d][0] = 1;
      const int base = orient.sign(d, rows);
      if (base == 0) continue;  // the base simplex happens to be flat within x_0 = 0
      // (|h| ≥ 1e-150: products of d coordinates stay above the underflow threshold)
      for (const double h : {1e-150, -1e-150, 1e-30, -3e-17, 0.0}) {
        x[d][0] = h;
        const int expected = h > 0 ? base : h < 0 ? -base : 0;
        EXPECT_EQ(orient.sign(d, rows), expected) << "d " << d << " h " << h;
        // the double-double stage on its own (an unsound bound, e.g. 1e-36 · perm, fails here)
        const int dd = graspkit::detail::ExactOrientation::dd_filtered_sign(d, rows);
        EXPECT_TRUE(dd == 0 || dd == expected) << "d " << d << " h " << h;
      }
    }
  }
}

TEST(ExactOrientationNd, AgreesWithTheThreeDimensionalPredicate) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  graspkit::detail::ExactOrientation orient;
  for (int trial = 0; trial < 2000; ++trial) {
    double p[4][3];
    for (int k = 0; k < 3; ++k)
      for (int i = 0; i < 3; ++i) p[k][i] = u(rng);
    // the fourth point on the plane of the first three, rounded: near-coplanar
    const double s = u(rng), t = u(rng);
    for (int i = 0; i < 3; ++i)
      p[3][i] = p[0][i] + s * (p[1][i] - p[0][i]) + t * (p[2][i] - p[0][i]);
    const double* rows[4] = {p[0], p[1], p[2], p[3]};
    // orient3d(a, b, c, d) is the sign of det[a − d; b − d; c − d] = det[(x, 1)] (d = 3)
    EXPECT_EQ(orient.sign(3, rows), graspkit::detail::orient3d_exact(p[0], p[1], p[2], p[3]))
        << "trial " << trial;
  }
}

TEST(ExactOrientationNd, SwappingTwoRowsFlipsTheSign) {
  std::mt19937_64 rng(8);
  graspkit::detail::ExactOrientation orient;
  for (int d = 4; d <= 6; ++d)
    for (int trial = 0; trial < 100; ++trial) {
      const auto x = near_flat(rng, d, 1);
      std::vector<std::vector<double>> y(x.size());
      const double* rows[graspkit::detail::kHullMaxDim + 1];
      for (std::size_t k = 0; k < x.size(); ++k) {
        for (const long long v : x[k]) y[k].push_back(static_cast<double>(v) * 0.1);
        rows[k] = y[k].data();
      }
      const int s = orient.sign(d, rows);
      std::swap(rows[0], rows[d]);
      EXPECT_EQ(orient.sign(d, rows), -s);
      std::swap(rows[1], rows[2]);
      EXPECT_EQ(orient.sign(d, rows), s);
    }
}

/// Builds the engine's exact simplicial hull of P (d >= 4) and checks it in exact arithmetic:
/// every point on or below every simplex (the interior point strictly below), neighbours
/// symmetric and sharing d − 1 vertices. Returns the number of simplices.
int expect_exact_simplicial_hull(const Eigen::MatrixXd& P, const std::string& what) {
  const int d = static_cast<int>(P.rows());
  graspkit::detail::QuickhullEngine<Eigen::Dynamic> e;
  e.load(P);
  double maxabs = 0, radius = 0;
  e.extent(&maxabs, &radius);
  const double tol =
      graspkit::detail::hull_distance_tolerance(0.0, 64 * 2.220446049250313e-16, radius, maxabs, d);
  EXPECT_EQ(e.compute_rank(tol), d) << what;
  EXPECT_TRUE(e.build_exact(tol)) << what;
  EXPECT_TRUE(e.exact()) << what;
  if (!e.exact()) return 0;
  graspkit::detail::ExactOrientation orient;
  const double* rows[graspkit::detail::kHullMaxDim + 1];
  int facets = 0, violations = 0, bad_links = 0;
  for (int f = 0; f < e.facet_capacity(); ++f) {
    if (!e.alive(f)) continue;
    ++facets;
    const int* v = e.fverts(f);
    for (int k = 0; k < d; ++k) rows[k] = e.point(v[k]);
    rows[d] = e.interior();
    const int inner = orient.sign(d, rows);
    EXPECT_NE(inner, 0) << what;
    for (int k = 0; k < d; ++k) {
      const int g = e.fnbrs(f)[k];
      if (g < 0 || !e.alive(g)) {
        ++bad_links;
        continue;
      }
      int back = 0, shared = 0;
      for (int l = 0; l < d; ++l) {
        back += e.fnbrs(g)[l] == f ? 1 : 0;
        for (int m = 0; m < d; ++m) shared += (m != k && e.fverts(g)[l] == v[m]) ? 1 : 0;
      }
      bad_links += back == 1 && shared == d - 1 ? 0 : 1;
    }
    for (int q = 0; q < P.cols(); ++q) {
      rows[d] = e.point(q);
      violations += orient.sign(d, rows) == -inner ? 1 : 0;
    }
  }
  EXPECT_EQ(violations, 0) << what << ": points strictly above a simplex";
  EXPECT_EQ(bad_links, 0) << what << ": neighbour links not symmetric or not across a ridge";
  return facets;
}

TEST(QuickhullExactNd, NoisyCubeSurfacesAreExactHulls) {
  for (const int d : {4, 5}) {
    for (const double noise : {0.0, 1e-15, 1e-13, 1e-9}) {
      std::mt19937 rng(7);
      expect_exact_simplicial_hull(near_coplanar_points(d, 150, rng, noise),
                                   std::to_string(d) + "-D noise " + std::to_string(noise));
    }
  }
  std::mt19937 rng(3);  // bug B10's reproducer (collapsed to one facet)
  const Eigen::MatrixXd P = near_coplanar_points(4, 400, rng, 1e-13);
  expect_exact_simplicial_hull(P, "B10");
  // extreme scales and a far translation: the double-distance filter of each simplex scales
  // with the extent, and the exact stage must take over where it cannot decide
  expect_exact_simplicial_hull(P * 1e-6, "scale 1e-6");
  expect_exact_simplicial_hull(P * 1e6, "scale 1e6");
  Eigen::VectorXd shift(4);
  shift << 1e3, -2e3, 5e2, 7e2;
  expect_exact_simplicial_hull(P.colwise() + shift, "offset 1e3");
}

/// The exact simplicial facets of P built by engine e: each facet's sorted vertex list, sorted.
std::vector<std::vector<int>> exact_simplices(graspkit::detail::QuickhullEngine<Eigen::Dynamic>& e,
                                              const Eigen::MatrixXd& P) {
  const int d = static_cast<int>(P.rows());
  e.load(P);
  double maxabs = 0, radius = 0;
  e.extent(&maxabs, &radius);
  const double tol =
      graspkit::detail::hull_distance_tolerance(0.0, 64 * 2.220446049250313e-16, radius, maxabs, d);
  EXPECT_EQ(e.compute_rank(tol), d);
  EXPECT_TRUE(e.build_exact(tol));
  std::vector<std::vector<int>> out;
  for (int f = 0; f < e.facet_capacity(); ++f) {
    if (!e.alive(f)) continue;
    std::vector<int> v(e.fverts(f), e.fverts(f) + d);
    std::sort(v.begin(), v.end());
    out.push_back(v);
  }
  std::sort(out.begin(), out.end());
  return out;
}

// One engine reused across dimensions and sizes (its per-facet signs, cofactor cache and
// outside sets from the previous hull) builds the same simplices as a fresh engine.
TEST(QuickhullExactNd, ReusedEngineMatchesFreshEngines) {
  std::mt19937 rng(13);
  const std::vector<Eigen::MatrixXd> sets = {
      near_coplanar_points(6, 50, rng, 1e-13), near_coplanar_points(4, 200, rng, 1e-13),
      near_coplanar_points(6, 40, rng, 0.0), near_coplanar_points(5, 80, rng, 1e-15)};
  graspkit::detail::QuickhullEngine<Eigen::Dynamic> reused;
  for (std::size_t i = 0; i < sets.size(); ++i) {
    graspkit::detail::QuickhullEngine<Eigen::Dynamic> fresh;
    const auto expected = exact_simplices(fresh, sets[i]);
    EXPECT_GT(expected.size(), 2 * static_cast<std::size_t>(sets[i].rows())) << "set " << i;
    EXPECT_EQ(exact_simplices(reused, sets[i]), expected) << "set " << i;
  }
}

TEST(QuickhullExactNd, SixDimensionalNoisyCube) {
  std::mt19937 rng(11);
  expect_exact_simplicial_hull(near_coplanar_points(6, 60, rng, 1e-13), "6-D");
}

// The 4^4 integer lattice scaled by the inexact 0.1: 240 of its 256 points lie on the cube's
// boundary, all but the 16 corners exactly inside a face of some dimension. Merged: the 8
// facets of the tesseract and its 16 corners, whatever the triangulation of its faces.
TEST(QuickhullExactNd, LatticeWithExactlyCoplanarFaces) {
  Eigen::MatrixXd P(4, 256);
  int c = 0;
  std::vector<int> corners;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 4; ++k)
        for (int l = 0; l < 4; ++l) {
          if ((i % 3 == 0) && (j % 3 == 0) && (k % 3 == 0) && (l % 3 == 0)) corners.push_back(c);
          P.col(c++) = Eigen::Vector4d(i, j, k, l) * 0.1;
        }
  expect_exact_simplicial_hull(P, "lattice");
  QuickhullOptions<double> o;
  o.exact_construction = true;
  QuickhullWorkspace<double, 4> ws;
  const auto& hull = ws.compute(P, o);
  ASSERT_EQ(hull.status(), HullStatus::kOk);
  EXPECT_EQ(hull.num_facets(), 8);
  EXPECT_EQ(hull.vertices(), corners);
  EXPECT_NEAR(hull.volume(), std::pow(0.3, 4), 1e-15);
  for (int f = 0; f < 8; ++f) EXPECT_EQ(hull.facet_neighbors()[f].size(), 6u);
  EXPECT_TRUE(check_hull_object(P, hull, checker_options_for(P, hull)));
}

// A 4-D slab 1e-11 thick (about 700 tol): the interior point lies within ~1e-11 of the two
// large facets, so the double planes are oriented by exact signs where it cannot decide.
TEST(QuickhullExactNd, ThinSlab) {
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-1, 1);
  Eigen::MatrixXd P(4, 600);
  for (int j = 0; j < P.cols(); ++j)
    P.col(j) = Eigen::Vector4d(u(rng), u(rng), u(rng), 5e-12 * u(rng));
  expect_exact_simplicial_hull(P, "slab");
  QuickhullOptions<double> o;
  o.exact_construction = true;
  const auto hull = quickhull<double, 4>(P, o);
  ASSERT_EQ(hull.status(), HullStatus::kOk);
  EXPECT_LE(detail::hull_max_excess(hull.normals(), hull.offsets(), P), hull.tolerance());
}

// Generic input (points in general position): the exact construction and the tolerance-based
// build give Qhull's hull facet by facet.
TEST(QuickhullExactNd, ExactConstructionMatchesQhullOnGenericSets) {
  std::mt19937 rng(12);
  QuickhullOptions<double> o;
  o.exact_construction = true;
  for (const int d : {4, 5, 6}) {
    const Eigen::MatrixXd P = ball_points(d, d == 6 ? 60 : 150, rng);
    const QhullHull q = qhull_hull(P);
    ASSERT_TRUE(q.ok());
    for (const bool exact : {false, true}) {
      o.exact_construction = exact;
      const auto hull = quickhull<double, Eigen::Dynamic>(P, o);
      const std::string what = std::to_string(d) + "-D, exact " + std::to_string(exact);
      ASSERT_EQ(hull.status(), HullStatus::kOk) << what;
      EXPECT_TRUE(check_hull_object(P, hull, checker_options_for(P, hull))) << what;
      EXPECT_TRUE(compare_with_qhull(P, hull, q, HullCompareOptions{})) << what;
    }
  }
}

// Grasp wrench sets (near-degenerate: each contact's cone edges lie on a 2-flat up to
// rounding): the exact construction triangulates them differently but merges to the same
// facets, ε and volume as the tolerance-based build.
TEST(QuickhullExactNd, ExactConstructionAgreesOnGraspWrenchSets) {
  std::mt19937 rng(13);
  QuickhullOptions<double> exact;
  exact.exact_construction = true;
  for (int trial = 0; trial < 6; ++trial) {
    TestWrenchParams w;
    w.torque_length = 0.05;
    w.soft = trial % 2 == 1;
    w.num_edges = 4 + 2 * (trial % 3);
    const Eigen::MatrixXd W = grasp_wrench_set(sphere_contacts(3 + trial % 2, rng, 0.05), w);
    const std::string what = "trial " + std::to_string(trial);
    const auto a = quickhull<double, 6>(W);
    const auto b = quickhull<double, 6>(W, exact);
    ASSERT_EQ(a.status(), HullStatus::kOk) << what;
    ASSERT_EQ(b.status(), HullStatus::kOk) << what;
    EXPECT_TRUE(check_hull_object(W, b, checker_options_for(W, b))) << what;
    EXPECT_EQ(a.num_facets(), b.num_facets()) << what;
    EXPECT_EQ(a.vertices(), b.vertices()) << what;
    EXPECT_NEAR(a.min_offset(), b.min_offset(), 4 * a.tolerance()) << what;
    EXPECT_NEAR(a.volume(), b.volume(), 1e-9 * a.volume()) << what;
    const QhullHull q = qhull_hull(W);
    ASSERT_TRUE(q.ok()) << what;
    EXPECT_TRUE(compare_with_qhull(W, b, q, HullCompareOptions{})) << what;
  }
}

}  // namespace
}  // namespace test
}  // namespace graspkit
