#pragma once

/// @file
/// Shared driver of the differential Quickhull-vs-Qhull tests: runs graspkit's quickhull on the
/// points cast to Scalar, Qhull on the same (rounded) values in double, the independent hull
/// checker on graspkit's hull and compare_with_qhull() on the pair.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <initializer_list>
#include <limits>
#include <random>
#include <string>
#include <type_traits>

#include "graspkit/geometry/quickhull.hpp"
#include "support/hull_checker.hpp"
#include "support/hull_compare.hpp"
#include "support/point_sets.hpp"
#include "support/qhull_oracle.hpp"

namespace graspkit {
namespace test {

/// True in AddressSanitizer builds (the CI's Debug -O1 ASan + UBSan pass), where the
/// differential suites run a seeded sample of every case family to stay within the time budget.
#if defined(__SANITIZE_ADDRESS__)
inline constexpr bool kSanitizedBuild = true;
#else
inline constexpr bool kSanitizedBuild = false;
#endif

/// True if case `i` of a seeded family runs in this build: every case in Release, every
/// `stride`-th (always case 0) under sanitizers. Callers still generate every case, so the
/// random streams and the cases that do run are the same in both builds.
inline bool run_case(int i, int stride = 4) { return !kSanitizedBuild || i % stride == 0; }

/// Checker options for a graspkit hull: containment/support within its own tolerance (plus
/// rounding of the Scalar output), coplanarity threshold half of it.
template <typename Hull>
HullCheckOptions checker_options_for(const Eigen::MatrixXd& points, const Hull& hull) {
  using Scalar = typename std::decay_t<decltype(hull.offsets())>::Scalar;
  HullCheckOptions c;
  const double scale = points.cwiseAbs().maxCoeff();
  const double out_round = 8 * std::numeric_limits<Scalar>::epsilon() * scale;
  c.tolerance = 1.01 * static_cast<double>(hull.tolerance()) + out_round;
  c.coplanar_tolerance = 0.5 * static_cast<double>(hull.tolerance());
  c.normal_tolerance = 64 * std::numeric_limits<Scalar>::epsilon();
  return c;
}

/// Runs both hulls and every check; `o` sets the comparison tolerances. `check_ridges = false`
/// leaves out the checker's ridge rule (HullCheckOptions::check_ridges), for the
/// tolerance-merged structure of inputs with features thinner than ~100 tol.
template <typename Scalar, int Dim>
void expect_matches_qhull(const Eigen::MatrixXd& points_in, const std::string& what,
                          const HullCompareOptions& o = {}, bool check_ridges = true) {
  using PointMatrix = Eigen::Matrix<Scalar, Dim, Eigen::Dynamic>;
  const PointMatrix p = points_in.cast<Scalar>();
  const Eigen::MatrixXd pd = p.template cast<double>();
  const auto hull = quickhull<Scalar, Dim>(p);
  const QhullHull q = qhull_hull(pd);
  ASSERT_TRUE(q.ok()) << what << ": Qhull failed: " << q.message;
  ASSERT_EQ(hull.status(), HullStatus::kOk) << what;
  EXPECT_EQ(hull.affine_rank(), static_cast<int>(pd.rows())) << what;
  HullCheckOptions c = checker_options_for(pd, hull);
  c.check_ridges = check_ridges;
  EXPECT_TRUE(check_hull_object(pd, hull, c)) << what;
  HullCompareOptions oo = o;
  if (!oo.exact_structure && !(oo.distance_tolerance > 0)) {
    oo.distance_tolerance = 2.0 * static_cast<double>(hull.tolerance());
  }
  EXPECT_TRUE(compare_with_qhull(pd, hull, q, oo)) << what;
}

/// Options for float hulls: planes and ε agree to float rounding of the output and tolerance.
inline HullCompareOptions float_compare_options() {
  HullCompareOptions o;
  o.normal_tolerance = 1e-4;
  o.offset_tolerance = 1e-4;
  o.epsilon_tolerance = 1e-4;
  o.volume_tolerance = 1e-4;
  o.verdict_margin = 1e-4;
  o.exact_structure = false;
  o.distance_tolerance = 0;  // set by callers from hull.tolerance() when needed
  return o;
}

/// Ball, sphere and cube sets of the given sizes in dimension d (Dim fixed or Dynamic).
template <int Dim>
void differential_random_sets(int d, std::initializer_list<int> sizes, unsigned seed) {
  std::mt19937 rng{seed};
  for (int n : sizes) {
    if (kSanitizedBuild && n > 200) n = 200;  // same family, smaller set
    const std::string tag =
        std::to_string(d) + "-D n=" + std::to_string(n) + " seed " + std::to_string(seed);
    expect_matches_qhull<double, Dim>(ball_points(d, n, rng), "ball " + tag);
    expect_matches_qhull<double, Dim>(sphere_points(d, n, rng), "sphere " + tag);
    expect_matches_qhull<double, Dim>(cube_points(d, n, rng), "cube " + tag);
  }
}

/// Exactly coplanar sets (cube surface with corners, 3^d grid, cross-polytope) and a rotated
/// cube surface (coplanar up to rounding) in dimension d.
template <int Dim>
void differential_coplanar_sets(int d, unsigned seed) {
  std::mt19937 rng{seed};
  const std::string tag = std::to_string(d) + "-D seed " + std::to_string(seed);
  expect_matches_qhull<double, Dim>(cube_surface_points(d, 60, rng), "cube surface " + tag);
  HullCompareOptions grid_options;
  grid_options.allow_extra_qhull_vertices = true;  // Qhull keeps face centres in 6-D
  expect_matches_qhull<double, Dim>(grid_points(d, 3), "grid 3^d " + tag, grid_options);
  expect_matches_qhull<double, Dim>(cross_polytope_points(d), "cross polytope " + tag);
  const Eigen::MatrixXd r = random_rotation(d, rng) * cube_surface_points(d, 40, rng);
  expect_matches_qhull<double, Dim>(r, "rotated cube surface " + tag);
}

/// A 6-D grasp wrench set: the full comparison when Qhull builds the hull, otherwise Qhull's
/// QH6154 and graspkit's kLowerDimensional with affine rank < 6.
template <typename Scalar>
void expect_grasp_matches_qhull(const Eigen::MatrixXd& w, const std::string& what,
                                const HullCompareOptions& o, bool check_ridges = true) {
  const Eigen::MatrixXd wd = w.cast<Scalar>().template cast<double>();
  const QhullHull q = qhull_hull(wd);
  if (q.ok()) {
    expect_matches_qhull<Scalar, 6>(w, what, o, check_ridges);
    return;
  }
  ASSERT_EQ(q.status, QhullStatus::kFlatSimplex) << what << ": " << q.message;
  const auto hull = quickhull<Scalar, 6>(w.cast<Scalar>().eval());
  EXPECT_EQ(hull.status(), HullStatus::kLowerDimensional) << what;
  EXPECT_LT(hull.affine_rank(), 6) << what;
}

/// Seed of the random grasp family of the double differential tests.
inline constexpr unsigned kRandomGraspSeed = 8128;

/// Grasps begin..end−1 of the seeded random_grasp() stream against Qhull, in double (every
/// grasp is generated, so the stream is the same whatever subset runs). Defined once in
/// support/test_support.cpp.
void random_grasps_vs_qhull(unsigned seed, int begin, int end);

/// Lower-dimensional input: graspkit reports kLowerDimensional with `expected_rank`, Qhull
/// fails with a flat simplex (QH6154), and graspkit's subspace hull (rank ≥ 2) passes the
/// checker and matches Qhull's hull of the projected points y = Bᵀ(x − origin).
template <typename Scalar, int Dim>
void expect_lower_dimensional(const Eigen::MatrixXd& points_in, int expected_rank,
                              const std::string& what) {
  using PointMatrix = Eigen::Matrix<Scalar, Dim, Eigen::Dynamic>;
  const PointMatrix p = points_in.cast<Scalar>();
  const Eigen::MatrixXd pd = p.template cast<double>();
  const auto hull = quickhull<Scalar, Dim>(p);
  EXPECT_EQ(hull.status(), HullStatus::kLowerDimensional) << what;
  EXPECT_EQ(hull.affine_rank(), expected_rank) << what;
  EXPECT_EQ(hull.num_facets(), 0) << what;
  const QhullHull q = qhull_hull(pd);
  // In float the rounding lifts the set off its flat by ~1e-8: Qhull (double tolerances) then
  // builds a sliver hull; graspkit's float tolerance correctly calls it lower-dimensional.
  if (std::is_same<Scalar, double>::value) {
    EXPECT_FALSE(q.ok()) << what << ": Qhull built a hull of rank-deficient input";
    if (!q.ok()) {
      EXPECT_EQ(q.error_id, 6154) << what << ": " << q.message;
    }
  }
  if (expected_rank < 2 || hull.affine_rank() != expected_rank) return;
  const auto* sub = hull.subspace_hull();
  ASSERT_NE(sub, nullptr) << what;
  const Eigen::MatrixXd basis = hull.affine_basis().template cast<double>();
  const Eigen::VectorXd origin = hull.affine_origin().template cast<double>();
  EXPECT_LE((basis.transpose() * basis - Eigen::MatrixXd::Identity(expected_rank, expected_rank))
                .cwiseAbs()
                .maxCoeff(),
            64 * std::numeric_limits<Scalar>::epsilon())
      << what << ": affine basis not orthonormal";
  const Eigen::MatrixXd y = basis.transpose() * (pd.colwise() - origin);
  // the points lie in the affine hull: the residual is below the tolerance
  const double residual = (pd.colwise() - origin - basis * y).colwise().norm().maxCoeff();
  EXPECT_LE(residual, 2 * static_cast<double>(hull.tolerance()) + 1e-12) << what;
  EXPECT_EQ(sub->status(), HullStatus::kOk) << what;
  EXPECT_TRUE(check_hull_object(y, *sub, checker_options_for(y, *sub))) << what << " (subspace)";
  EXPECT_EQ(hull.vertices(), sub->vertices()) << what;
  const QhullHull qy = qhull_hull(y);
  if (qy.ok()) {
    HullCompareOptions o;
    o.exact_structure = false;
    o.distance_tolerance = 4 * static_cast<double>(hull.tolerance()) + 1e-12;
    o.epsilon_tolerance = 1e-6;
    o.volume_tolerance = 1e-6;
    EXPECT_TRUE(compare_with_qhull(y, *sub, qy, o)) << what << " (subspace vs Qhull)";
  }
}

}  // namespace test
}  // namespace graspkit
