#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

#include "graspkit/core/error.hpp"
#include "graspkit/geometry/detail/hull_linalg.hpp"

// Input checks and the distance tolerance shared by the hull algorithms (quickhull.hpp,
// origin_query.hpp): one place for the messages, so both report bad input the same way.

namespace graspkit {
namespace detail {

/// Checks a Dim × N point matrix (one point per column): the row count (== Dim, or in
/// min_dim..kHullMaxDim for Eigen::Dynamic), N < 2^30 and finite coordinates. `fn` names the
/// public function in the message ("graspkit::fn: ...").
template <int Dim, typename Derived>
void validate_hull_points(const Eigen::MatrixBase<Derived>& points, int min_dim, const char* fn) {
  if (Dim != Eigen::Dynamic) {
    require(points.rows() == Dim, fn, "points must have Dim = ", Dim,
            " rows (one point per column), got ", points.rows(), " rows");
  } else {
    require(points.rows() >= min_dim && points.rows() <= kHullMaxDim, fn,
            "points.rows() (the dimension) must be in ", min_dim, "..", kHullMaxDim, ", got ",
            points.rows());
  }
  require(points.cols() < (Eigen::Index{1} << 30), fn, "too many points: ", points.cols());
  require_finite(points, fn, "points");
}

/// Checks the two tolerance options of the hull algorithms (finite and >= 0).
template <typename Scalar>
void validate_hull_tolerances(Scalar relative_tolerance, Scalar absolute_tolerance,
                              const char* fn) {
  require(std::isfinite(relative_tolerance) && relative_tolerance >= 0, fn,
          "options.relative_tolerance must be finite and >= 0, got ", relative_tolerance);
  require(std::isfinite(absolute_tolerance) && absolute_tolerance >= 0, fn,
          "options.absolute_tolerance must be finite and >= 0, got ", absolute_tolerance);
}

/// The distance tolerance of the hull algorithms: `absolute` when > 0, otherwise
/// relative·R + 8·d·eps(double)·max|x_ij| (R = half-diagonal of the bounding box).
inline double hull_distance_tolerance(double absolute, double relative, double radius,
                                      double maxabs, int d) {
  if (absolute > 0) return absolute;
  return relative * radius + 8 * d * std::numeric_limits<double>::epsilon() * maxabs;
}

/// Inputs whose largest |coordinate| lies in [2^-kSafeScaleExponent, 2^kSafeScaleExponent)
/// are used as given; others are first scaled by a power of two (normalizing_exponent()).
/// Inside that range the d-fold products of the exact d-D predicates (d ≤ 8, exact_orient_nd.hpp)
/// and the squared norms of every tolerance and plane computation neither overflow nor
/// underflow.
inline constexpr int kSafeScaleExponent = 60;

/// The exponent k for which 2^k · maxabs lies in [1, 2), when `maxabs` (the largest |x_ij| of
/// an input, ≥ 0) is outside the safe range above; 0 otherwise (and for maxabs = 0). Scaling by
/// 2^k is exact (barring coordinates that become subnormal, which lie more than 2^-1020 times
/// the extent below it), so a hull or quality computed on the scaled input and scaled back by
/// 2^-k does not depend on the magnitude of the input (docs/quickhull.md, "Scale").
inline int normalizing_exponent(double maxabs) {
  if (!(maxabs > 0) || !std::isfinite(maxabs)) return 0;
  const int e = std::ilogb(maxabs);  // maxabs ∈ [2^e, 2^(e+1))
  if (e >= -kSafeScaleExponent && e < kSafeScaleExponent) return 0;
  return -e;
}

/// x_i ← 2^k · x_i for the n entries of x (float or double; exact unless a result is
/// subnormal or out of range). Nothing to do for k = 0.
template <typename T>
inline void scale_by_power_of_two(T* x, std::size_t n, int k) {
  if (k == 0) return;
  for (std::size_t i = 0; i < n; ++i) x[i] = std::ldexp(x[i], k);
}

/// Largest |x_i| of n doubles (0 for n = 0).
inline double max_abs_entry(const double* x, std::size_t n) {
  double m = 0;
  for (std::size_t i = 0; i < n; ++i) m = std::max(m, std::abs(x[i]));
  return m;
}

}  // namespace detail
}  // namespace graspkit
