#pragma once

#include <Eigen/Core>

#include "graspkit/core/error.hpp"
#include "graspkit/geometry/quickhull.hpp"
#include "graspkit/mechanics/wrench_space.hpp"
#include "graspkit/quality/ferrari_canny.hpp"

/// @file
/// Volume of the grasp wrench space (Miller & Allen 1999, GraspIt!'s "volume" quality).

namespace graspkit {

/// Dim-volume of conv(W), the grasp wrench space (0 when W is lower-dimensional or has at most
/// Dim columns). Units: W's units to the power Dim. Computed from the Quickhull hull (in double).
/// @param W Dim × N wrenches, one per column, Dim in 2..6.
/// @throws std::invalid_argument if W does not have 2 to 6 rows, is empty, or has a non-finite
///         entry.
template <typename Derived>
[[nodiscard]] typename Derived::Scalar gws_volume(const Eigen::MatrixBase<Derived>& W) {
  using Scalar = typename Derived::Scalar;
  constexpr int Dim = Derived::RowsAtCompileTime;
  detail::check_wrench_matrix(W, "graspkit::gws_volume");
  if (W.cols() <= W.rows()) return Scalar(0);
  const Eigen::Matrix<double, Dim, Eigen::Dynamic> Wd = W.template cast<double>();
  QuickhullOptions<double> o;
  o.compute_subspace_hull = false;
  const auto hull = quickhull<double, Dim>(Wd, o);
  return hull.status() == HullStatus::kOk ? static_cast<Scalar>(hull.volume()) : Scalar(0);
}

/// Volume of a wrench space's hull (L1 or L∞ points `ws.wrenches`).
/// @throws std::invalid_argument as the matrix overload.
template <typename Scalar>
[[nodiscard]] Scalar gws_volume(const WrenchSpace<Scalar>& ws) {
  return gws_volume(ws.wrenches);
}

}  // namespace graspkit
