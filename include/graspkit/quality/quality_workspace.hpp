#pragma once

#include <Eigen/Core>

#include "graspkit/core/error.hpp"
#include "graspkit/mechanics/wrench_space.hpp"
#include "graspkit/quality/ferrari_canny.hpp"
#include "graspkit/quality/quality_options.hpp"

/// @file
/// Reusable state for evaluating the quality of many grasps in one thread: the inner loop of a
/// grasp planner or of a dataset generator.

namespace graspkit {

/// Reusable Ferrari–Canny / force-closure evaluation. `ws.ferrari_canny(W)` and
/// `ws.is_force_closure(W)` return exactly what the free functions `ferrari_canny(W)` and
/// `is_force_closure(W)` return (bit for bit), but keep the origin query's, the Quickhull's and
/// Wolfe's buffers between calls instead of building them anew each time.
///
/// Heap use once the buffers have grown to the largest input seen (docs/quality.md,
/// "Repeated evaluation"): none on the kAuto / kExpansion paths, which decide almost every
/// grasp, including failed ones (min-norm distance and rank test run in fixed-capacity storage);
/// when the full hull is built (kFullHull, or kAuto's fallback on undecided input), only its
/// two output arrays, and only when the facet count differs from the previous hull's.
///
/// @tparam Dim rows of W: 6 (wrenches [f; τ], the default) or 2..5 for planar and reduced
/// wrench spaces, or Eigen::Dynamic for any of 2..6 at run time.
/// Not thread-safe: use one workspace per thread (the batch functions keep one per worker).
template <int Dim = 6>
class QualityWorkspace {
  static_assert(Dim == Eigen::Dynamic || (Dim >= 2 && Dim <= detail::kQualityMaxDim),
                "graspkit::QualityWorkspace: Dim must be 2..6 or Eigen::Dynamic");

 public:
  /// Ferrari–Canny quality of W (see the free function ferrari_canny()).
  /// @param W Dim × N primitive wrenches, one per column (float or double).
  /// @throws std::invalid_argument if W does not have Dim rows (2..6 for Eigen::Dynamic), is
  ///         empty or has a NaN or infinite entry, or if options.relative_tolerance is negative
  ///         or not finite.
  template <typename Derived>
  [[nodiscard]] FerrariCannyResult<typename Derived::Scalar> ferrari_canny(
      const Eigen::MatrixBase<Derived>& W,
      const QualityOptions<typename Derived::Scalar>& options = {}) {
    static constexpr const char* kFn = "graspkit::QualityWorkspace::ferrari_canny";
    check_rows(W.rows(), kFn);
    return detail::ferrari_canny_with(evaluator_, W, options, false, kFn);
  }

  /// Ferrari–Canny quality of a wrench space (Q1 for kL1, Q∞ for kLInf; 6 rows).
  /// @throws std::invalid_argument as the matrix overload (W = ws.wrenches).
  template <typename Scalar>
  [[nodiscard]] FerrariCannyResult<Scalar> ferrari_canny(
      const WrenchSpace<Scalar>& ws, const QualityOptions<Scalar>& options = {}) {
    return ferrari_canny(ws.wrenches, options);
  }

  /// Force-closure verdict of W (see the free function is_force_closure()).
  /// @throws std::invalid_argument as ferrari_canny().
  template <typename Derived>
  [[nodiscard]] bool is_force_closure(
      const Eigen::MatrixBase<Derived>& W,
      const QualityOptions<typename Derived::Scalar>& options = {}) {
    static constexpr const char* kFn = "graspkit::QualityWorkspace::is_force_closure";
    check_rows(W.rows(), kFn);
    return detail::ferrari_canny_with(evaluator_, W, options, true, kFn).force_closure;
  }

  /// Force-closure verdict of a wrench space (6 rows).
  /// @throws std::invalid_argument as ferrari_canny().
  template <typename Scalar>
  [[nodiscard]] bool is_force_closure(const WrenchSpace<Scalar>& ws,
                                      const QualityOptions<Scalar>& options = {}) {
    return is_force_closure(ws.wrenches, options);
  }

 private:
  static void check_rows(Eigen::Index rows, const char* fn) {
    if constexpr (Dim != Eigen::Dynamic) {
      detail::require(rows == Dim, fn, "W must have Dim = ", Dim,
                      " rows (one wrench per column), got ", rows, " rows");
    }
  }

  detail::QualityEvaluator<detail::evaluator_dim(Dim)> evaluator_;
};

}  // namespace graspkit
