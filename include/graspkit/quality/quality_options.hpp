#pragma once

#include <type_traits>

/// @file
/// Options and status values shared by the wrench-space quality measures (force closure,
/// Ferrari–Canny ε, batch evaluation).

namespace graspkit {

/// Which algorithm evaluates the origin against the grasp wrench space (GWS).
enum class QualityAlgorithm {
  /// The fastest exact path (default): the expanding-polytope origin query of
  /// geometry/origin_query.hpp (Zheng 2013) builds only the part of the hull near the origin and
  /// proves ε (or, for `is_force_closure`, the verdict) with matching lower and upper bounds. If
  /// the grasp is not force closure: rank test, then Wolfe's minimum-norm point (an origin
  /// outside by more than the tolerance is decided without a hull). Only when the query cannot
  /// prove its answer (it always terminates, but may stop early on near-degenerate input) is the
  /// full hull built — and its ε is then kept within the query's proven bounds.
  kAuto,
  /// Always build the full convex hull (Quickhull) and read ε = min facet offset; also reports
  /// `num_facets` and the exact min facet offset when the origin is outside.
  kFullHull,
  /// The same path as kAuto (kept as an explicit name for the origin-query path).
  kExpansion
};

/// Outcome of a wrench-space quality evaluation (an expected result, never an error).
enum class QualityStatus {
  kForceClosure,      ///< origin strictly inside the GWS: margin > tolerance
  kOriginOutside,     ///< origin outside the GWS by more than the tolerance
  kOriginOnBoundary,  ///< |margin| ≤ tolerance: not force closure (e.g. Dex-Net torsion columns)
  kLowerDimensional,  ///< the wrenches span an affine subspace of dimension < Dim (see rank)
  kTooFewWrenches     ///< N ≤ Dim wrenches: cannot span a full-dimensional GWS
};

/// Name of a QualityStatus ("kForceClosure", ...).
[[nodiscard]] inline const char* to_string(QualityStatus s) noexcept {
  switch (s) {
    case QualityStatus::kForceClosure:
      return "kForceClosure";
    case QualityStatus::kOriginOutside:
      return "kOriginOutside";
    case QualityStatus::kOriginOnBoundary:
      return "kOriginOnBoundary";
    case QualityStatus::kLowerDimensional:
      return "kLowerDimensional";
    case QualityStatus::kTooFewWrenches:
      return "kTooFewWrenches";
  }
  return "unknown";
}

/// Name of a QualityAlgorithm ("kAuto", ...).
[[nodiscard]] inline const char* to_string(QualityAlgorithm a) noexcept {
  switch (a) {
    case QualityAlgorithm::kAuto:
      return "kAuto";
    case QualityAlgorithm::kFullHull:
      return "kFullHull";
    case QualityAlgorithm::kExpansion:
      return "kExpansion";
  }
  return "unknown";
}

/// Default relative tolerance of the quality measures: 1e-9 for double, 1e-5 for float
/// (about 100 float ulps). The absolute tolerance is this times the extent of W.
template <typename Scalar>
[[nodiscard]] constexpr Scalar default_quality_tolerance() noexcept {
  return std::is_same<Scalar, float>::value ? Scalar(1e-5) : Scalar(1e-9);
}

/// Options of `is_force_closure`, `ferrari_canny` and the batch API.
///
/// Tolerance: with the extent `s = max_j ‖w_j‖` of the wrench matrix W, the absolute tolerance
/// is `t = relative_tolerance · s`. The origin is strictly inside (force closure) iff the margin
/// (min facet offset) exceeds t; a margin in [−t, t] is "on the boundary"; W is lower-
/// dimensional when a singular value of the centred W is ≤ t (a flat set cannot contain a ball
/// of radius > t, so no force-closure grasp with ε > t is ever called lower-dimensional).
/// Scaling W by k > 0 scales t by k: every verdict is scale-invariant.
template <typename Scalar = double>
struct QualityOptions {
  /// Relative tolerance (≥ 0, finite); see above. Default default_quality_tolerance<Scalar>().
  Scalar relative_tolerance = default_quality_tolerance<Scalar>();
  /// Algorithm (default kAuto). All algorithms agree on status, force_closure and ε (to
  /// round-off); they differ only in speed and in the fields documented in FerrariCannyResult.
  QualityAlgorithm algorithm = QualityAlgorithm::kAuto;
};

using QualityOptionsd = QualityOptions<double>;
using QualityOptionsf = QualityOptions<float>;

}  // namespace graspkit
