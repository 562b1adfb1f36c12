#pragma once

#include <Eigen/Core>

#include "graspkit/mechanics/wrench_space.hpp"
#include "graspkit/quality/ferrari_canny.hpp"
#include "graspkit/quality/quality_options.hpp"

/// @file
/// Force-closure verdict: the origin strictly inside the grasp wrench space (Ferrari & Canny
/// 1992; Murray, Li & Sastry 1994, §5.4).

namespace graspkit {

/// True iff the origin lies strictly inside conv(W) by more than the tolerance: the grasp can
/// resist every external wrench (force closure). Equivalent to
/// `ferrari_canny(W, options).force_closure`, but stops as soon as the verdict is known:
/// a rank-deficient (lower-dimensional) W is false without any hull (never a sliver hull);
/// an origin outside by more than the tolerance is false after Wolfe's minimum-norm point;
/// only the remaining cases evaluate facets.
///
/// Tolerance: `options.relative_tolerance × max_j ‖w_j‖` (see QualityOptions), so the verdict is
/// invariant under scaling W.
///
/// @param W Dim × N primitive wrenches (one per column; the L1 GWS), Dim in 2..6, N ≥ 1.
/// @throws std::invalid_argument if W does not have 2 to 6 rows, is empty, or has a NaN or
///         infinite entry; or if options.relative_tolerance is negative or not finite.
/// Thread-safe. Loops over many grasps can keep the evaluation state in a QualityWorkspace
/// (quality/quality_workspace.hpp).
template <typename Derived>
[[nodiscard]] bool is_force_closure(const Eigen::MatrixBase<Derived>& W,
                                    const QualityOptions<typename Derived::Scalar>& options = {}) {
  detail::QualityEvaluator<detail::evaluator_dim(Derived::RowsAtCompileTime)> ev;
  return detail::ferrari_canny_with(ev, W, options, true, "graspkit::is_force_closure")
      .force_closure;
}

/// Force-closure verdict for a wrench space (L1: primitive wrenches; L∞: Minkowski points).
/// @throws std::invalid_argument as the matrix overload (W = ws.wrenches).
template <typename Scalar>
[[nodiscard]] bool is_force_closure(const WrenchSpace<Scalar>& ws,
                                    const QualityOptions<Scalar>& options = {}) {
  detail::QualityEvaluator<6> ev;
  return detail::ferrari_canny_with(ev, ws.wrenches, options, true, "graspkit::is_force_closure")
      .force_closure;
}

}  // namespace graspkit
