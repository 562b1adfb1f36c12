#pragma once

#include <Eigen/Core>
#include <cmath>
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

}  // namespace detail
}  // namespace graspkit
