#pragma once

#include <Eigen/Core>
#include <Eigen/LU>
#include <Eigen/QR>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>

#include "graspkit/core/error.hpp"
#include "graspkit/core/types.hpp"
#include "graspkit/geometry/origin_query.hpp"
#include "graspkit/geometry/quickhull.hpp"
#include "graspkit/mechanics/wrench_space.hpp"
#include "graspkit/quality/min_norm_point.hpp"
#include "graspkit/quality/quality_options.hpp"

/// @file
/// Ferrari–Canny ε (C. Ferrari & J. Canny, "Planning optimal grasps", ICRA 1992): the radius of
/// the largest ball about the origin inside the grasp wrench space (GWS), i.e. the smallest
/// facet offset of the GWS's convex hull when the origin is strictly inside. Q1 for the L1 GWS
/// (hull of the primitive wrenches), Q∞ for the L∞ GWS (hull of their Minkowski sum).

namespace graspkit {

/// Result of `ferrari_canny` (and, internally, of `is_force_closure`). Converts to ε.
///
/// Field meaning by status:
/// | status            | force_closure | epsilon | signed_margin          | distance_outside |
/// |-------------------|---------------|---------|------------------------|------------------|
/// | kForceClosure     | true          | ε > t   | ε                      | 0                |
/// | kOriginOutside    | false         | 0       | min facet offset (< −t)| > 0              |
/// | kOriginOnBoundary | false         | 0       | min facet offset ∈[−t,t]| ≥ 0 (≤ t)       |
/// | kLowerDimensional | false         | 0       | −distance_outside      | ≥ 0              |
/// | kTooFewWrenches   | false         | 0       | −distance_outside      | ≥ 0              |
/// (t = `tolerance`). When the origin is found outside without building the hull (algorithms
/// kAuto / kExpansion, `num_facets == 0`), signed_margin = −distance_outside, which is a lower
/// bound of the min facet offset.
template <typename Scalar>
struct FerrariCannyResult {
  QualityStatus status = QualityStatus::kTooFewWrenches;  ///< outcome (see table)
  bool force_closure = false;                             ///< status == kForceClosure
  /// ε: min facet offset when force closure, else 0 (same units as W).
  Scalar epsilon = 0;
  /// Signed margin of the origin (> 0 inside, < 0 outside); see the table.
  Scalar signed_margin = 0;
  /// Exact Euclidean distance from the origin to conv(W) (Wolfe's minimum-norm point); 0 when
  /// the origin is in the GWS. Ranks failed grasps: smaller is closer to force closure.
  Scalar distance_outside = 0;
  /// Facets of the full hull; 0 when no hull was built (rank test, min-norm point).
  int num_facets = 0;
  /// Rank of the affine hull of W's columns (Dim when full-dimensional).
  int affine_rank = 0;
  /// Absolute tolerance t used (relative_tolerance × max_j ‖w_j‖).
  Scalar tolerance = 0;
  /// Algorithm that produced the verdict (kFullHull or kExpansion; never kAuto).
  QualityAlgorithm algorithm = QualityAlgorithm::kFullHull;

  /// ε, so that `double e = ferrari_canny(W);` works.
  operator Scalar() const noexcept { return epsilon; }  // NOLINT(google-explicit-constructor)
};

using FerrariCannyResultd = FerrariCannyResult<double>;
using FerrariCannyResultf = FerrariCannyResult<float>;

namespace detail {

/// Largest supported wrench dimension of the quality measures.
inline constexpr int kQualityMaxDim = 6;

/// Relative accuracy asked of the origin query on the fast path: its ε is accepted as exact
/// when its bounds agree to 1e-11 relative (or to its distance tolerance), well inside the
/// 1e-9 agreement with the full hull that the tests demand.
inline constexpr double kQueryAccuracy = 1e-11;

template <typename Derived>
void check_wrench_matrix(const Eigen::MatrixBase<Derived>& W, const char* fn) {
  require(W.rows() >= 2 && W.rows() <= kQualityMaxDim, fn,
          "W must have 2 to 6 rows (the wrench dimension), got ", W.rows());
  require(W.cols() > 0, fn, "W is empty (", W.rows(), " x 0): at least one wrench is needed");
  require_finite(W, fn, "W");
}

template <typename Scalar>
void check_quality_options(const QualityOptions<Scalar>& o, const char* fn) {
  const double r = static_cast<double>(o.relative_tolerance);
  require(std::isfinite(r) && r >= 0, fn,
          "options.relative_tolerance must be finite and >= 0, got ", r);
  require(o.algorithm == QualityAlgorithm::kAuto || o.algorithm == QualityAlgorithm::kFullHull ||
              o.algorithm == QualityAlgorithm::kExpansion,
          fn, "options.algorithm is not a QualityAlgorithm value: ", static_cast<int>(o.algorithm));
}

/// Rank of the affine hull of the columns of W: the number of singular values of the centred
/// matrix above `tol`. The d × d triangular factor R of the N × d centred transpose A (RᵀR =
/// AᵀA) is accumulated one row of A at a time by Givens rotations (a QR factorisation, as
/// stable as Householder's) on A scaled to max |A_ij| = 1; one-sided Jacobi on R gives the
/// singular values. All storage has a fixed capacity (d ≤ kQualityMaxDim): no heap.
template <typename Derived>
int affine_rank(const Eigen::MatrixBase<Derived>& W, double tol) {
  constexpr int Dim = Derived::RowsAtCompileTime;
  constexpr int kMax = Dim == Eigen::Dynamic ? kQualityMaxDim : Dim;
  const Eigen::Index d = W.rows();
  const Eigen::Index n = W.cols();
  if (n <= 1) return n == 1 ? 0 : -1;
  const Eigen::Matrix<double, Dim, 1, 0, kMax, 1> c = W.rowwise().mean();
  // work on A / s, s = max |A_ij|, so that the squares below neither overflow nor underflow
  const double s = (W.colwise() - c).cwiseAbs().maxCoeff();
  if (!(s > 0)) return 0;
  Eigen::Matrix<double, Dim, Dim, 0, kMax, kMax> R(d, d);
  R.setZero();
  Eigen::Matrix<double, Dim, 1, 0, kMax, 1> a(d);
  for (Eigen::Index j = 0; j < n; ++j) {
    a = (W.col(j) - c) / s;
    for (Eigen::Index i = 0; i < d; ++i) {  // rotate (R_i, a) so that a_i becomes 0
      const double y = a(i);
      if (y == 0) continue;
      const double x = R(i, i);
      const double h = std::sqrt(x * x + y * y);
      const double cs = x / h, sn = y / h;
      R(i, i) = h;
      for (Eigen::Index k = i + 1; k < d; ++k) {
        const double t = R(i, k);
        R(i, k) = cs * t + sn * a(k);
        a(k) = cs * a(k) - sn * t;
      }
    }
  }
  double sv[kHullMaxDim];
  singular_values(R.data(), static_cast<int>(d), sv);  // (one-sided Jacobi, hull_linalg.hpp)
  int rank = 0;
  for (Eigen::Index i = 0; i < d; ++i)
    if (sv[i] * s > tol) ++rank;
  return rank;
}

/// Dimension of the evaluator used for W with `rows` compile-time rows: 6-row input (spatial
/// wrenches) keeps the fixed-size evaluator; every other row count (2..5 fixed, or
/// Eigen::Dynamic) uses the run-time-dimension one. A program then compiles at most two copies
/// of the hull and origin-query engines for quality, however many matrix shapes it passes; the
/// results do not depend on the choice (both run the same double arithmetic).
constexpr int evaluator_dim(int rows) { return rows == 6 ? 6 : Eigen::Dynamic; }

/// Evaluates the origin against conv(W) (W in double). Holds a reusable Quickhull workspace
/// (one evaluator per thread).
template <int Dim>
class QualityEvaluator {
 public:
  using Mat = Eigen::Matrix<double, Dim, Eigen::Dynamic>;
  using MatMap = Eigen::Map<const Mat>;

  QualityEvaluator();
  ~QualityEvaluator();
  QualityEvaluator(const QualityEvaluator&) = default;
  QualityEvaluator(QualityEvaluator&&) = default;
  QualityEvaluator& operator=(const QualityEvaluator&) = default;
  QualityEvaluator& operator=(QualityEvaluator&&) = default;

  /// Copies W (float or double, any expression) into the evaluator's double buffer, which
  /// keeps its capacity between calls; the map is valid until the next load(). A W whose
  /// largest |entry| lies outside [2^-60, 2^60) is stored scaled by the power of two that
  /// brings it into [1, 2) (exact; docs/quickhull.md, "Scale"), and evaluate() scales its
  /// result back, so that no squared norm or predicate product overflows or underflows.
  template <typename Derived>
  MatMap load(const Eigen::MatrixBase<Derived>& W) {
    const Eigen::Index d = W.rows();
    const Eigen::Index n = W.cols();
    const std::size_t size = static_cast<std::size_t>(d * n);
    buffer_.resize(size);
    Eigen::Map<Mat>(buffer_.data(), d, n) = W.template cast<double>();
    scale_exponent_ = normalizing_exponent(max_abs_entry(buffer_.data(), size));
    scale_by_power_of_two(buffer_.data(), size, scale_exponent_);
    return MatMap(buffer_.data(), d, n);
  }

  /// Classifies the origin against conv(W) and measures ε (see ferrari_canny); W is the map of
  /// the last load(), the result in the units of the loaded matrix. Once the evaluator's
  /// buffers have grown, it allocates only when it builds the full hull (the two output
  /// arrays of a new facet count, docs/quickhull.md).
  FerrariCannyResult<double> evaluate(const MatMap& W, double relative_tolerance,
                                      QualityAlgorithm algorithm, bool verdict_only) {
    FerrariCannyResult<double> r = evaluate_loaded(W, relative_tolerance, algorithm, verdict_only);
    if (scale_exponent_ != 0) {
      const int e = -scale_exponent_;
      r.epsilon = std::ldexp(r.epsilon, e);
      r.signed_margin = std::ldexp(r.signed_margin, e);
      r.distance_outside = std::ldexp(r.distance_outside, e);
      r.tolerance = std::ldexp(r.tolerance, e);
    }
    return r;
  }

 private:
  /// evaluate() in the scaled units of the loaded buffer.
  FerrariCannyResult<double> evaluate_loaded(const MatMap& W, double relative_tolerance,
                                             QualityAlgorithm algorithm, bool verdict_only);

  /// Wolfe's distance from the origin to conv(W) (min_norm_point with default options).
  double outside_distance(const MatMap& W) {
    return min_norm_core<double, Dim, kQualityMaxDim>(W, MinNormPointOptions<double>{}, min_norm_)
        .x.norm();
  }

  QuickhullWorkspace<double, Dim> workspace_;
  OriginQueryWorkspace<double, Dim> origin_query_;
  MinNormScratch<double> min_norm_;
  std::vector<double> buffer_;
  int scale_exponent_ = 0;  // the loaded buffer holds 2^scale_exponent_ · W
};

// Out of the class body on purpose: member functions defined in the class are inline, and an
// `extern template class QualityEvaluator<6>;` in a user's (or the tests') translation unit
// does not stop the compiler from instantiating inline members for inlining. Defined here,
// they are compiled only where they are instantiated implicitly or explicitly.
template <int Dim>
QualityEvaluator<Dim>::QualityEvaluator() = default;
template <int Dim>
QualityEvaluator<Dim>::~QualityEvaluator() = default;

template <int Dim>
FerrariCannyResult<double> QualityEvaluator<Dim>::evaluate_loaded(const MatMap& W,
                                                                  double relative_tolerance,
                                                                  QualityAlgorithm algorithm,
                                                                  bool verdict_only) {
  FerrariCannyResult<double> r;
  const Eigen::Index d = W.rows();
  const Eigen::Index n = W.cols();
  const double scale = std::sqrt(W.colwise().squaredNorm().maxCoeff());
  const double tol = relative_tolerance * scale;
  r.tolerance = tol;
  const bool full = algorithm == QualityAlgorithm::kFullHull;
  r.algorithm = full ? QualityAlgorithm::kFullHull : QualityAlgorithm::kExpansion;
  if (n <= d) {
    r.status = QualityStatus::kTooFewWrenches;
    r.affine_rank = affine_rank(W, tol);
    r.distance_outside = outside_distance(W);
    r.signed_margin = -r.distance_outside;
    return r;
  }
  // Fast path (kAuto, kExpansion): the expanding-polytope origin query (Zheng 2013). It always
  // terminates; when it cannot prove its answer (stalled on near-degenerate input, budget) the
  // full hull below decides, checked against the query's bounds.
  OriginQueryResult<double> q;
  bool have_query = false;
  if (!full) {
    OriginQueryOptions<double> oq;
    oq.relative_accuracy = kQueryAccuracy;
    if (verdict_only) {
      oq.early_exit = true;
      oq.threshold = tol;
    }
    q = origin_query_.query(W, oq);
    have_query = q.status != OriginStatus::kLowerDimensional;
    if (have_query && q.margin_lower > tol && (verdict_only || q.exact)) {
      // A ball of radius ε > t inside conv(W): every singular value of the centred W exceeds
      // t, so the rank test cannot fail (see QualityOptions) and is skipped.
      r.status = QualityStatus::kForceClosure;
      r.force_closure = true;
      r.epsilon = verdict_only ? q.margin_lower : q.margin_upper;  // verdict: a lower bound
      r.signed_margin = r.epsilon;
      r.affine_rank = static_cast<int>(d);
      return r;
    }
    if (verdict_only && have_query && q.margin_upper <= tol) {
      // Not force closure: ε ≤ h(u) ≤ t for the query's direction u.
      r.status =
          q.margin_upper < -tol ? QualityStatus::kOriginOutside : QualityStatus::kOriginOnBoundary;
      r.signed_margin = q.margin_upper;
      r.affine_rank = static_cast<int>(d);
      return r;
    }
  }
  r.affine_rank = affine_rank(W, tol);
  if (r.affine_rank < d) {
    r.status = QualityStatus::kLowerDimensional;
    r.distance_outside = outside_distance(W);
    r.signed_margin = -r.distance_outside;
    return r;
  }
  if (!full) {
    // Wolfe's minimum-norm point decides "outside" without any hull.
    r.distance_outside = outside_distance(W);
    if (r.distance_outside > tol) {
      r.status = QualityStatus::kOriginOutside;
      r.signed_margin = -r.distance_outside;
      return r;
    }
    if (have_query && q.exact && q.margin_upper <= tol) {
      // The min-norm distance is ≤ t and the exact margin ≤ t: on the boundary.
      r.status = QualityStatus::kOriginOnBoundary;
      r.signed_margin = std::max(q.margin(), -tol);
      return r;
    }
  }
  // Full hull: ε = min facet offset.
  const auto& hull = workspace_.compute(W);
  if (hull.status() != HullStatus::kOk) {
    r.status = QualityStatus::kLowerDimensional;
    r.affine_rank = std::min(r.affine_rank, hull.affine_rank());
    if (full) r.distance_outside = outside_distance(W);
    r.signed_margin = -r.distance_outside;
    return r;
  }
  r.num_facets = hull.num_facets();
  r.algorithm = QualityAlgorithm::kFullHull;
  double margin = hull.min_offset();
  if (have_query && q.margin_lower > tol &&
      !(margin >= q.margin_lower && margin <= q.margin_upper)) {
    // The query proved the origin inside with ε ∈ [margin_lower, margin_upper] (bounds that
    // hold whatever the accuracy of its facet planes, see origin_query.hpp): a hull value
    // outside that interval is a hull failure on near-degenerate input (known hull bug B5).
    // The query's estimate (a support value, the upper bound) replaces it.
    margin = q.margin_upper;
    r.algorithm = QualityAlgorithm::kExpansion;
  }
  r.signed_margin = margin;
  if (margin > tol) {
    r.status = QualityStatus::kForceClosure;
    r.force_closure = true;
    r.epsilon = margin;
    r.distance_outside = 0;
    return r;
  }
  r.status = margin >= -tol ? QualityStatus::kOriginOnBoundary : QualityStatus::kOriginOutside;
  if (full) r.distance_outside = outside_distance(W);
  if (r.status == QualityStatus::kOriginOutside && r.distance_outside <= tol) {
    // Min-norm point says the origin is within tolerance: trust the exact distance.
    r.status = QualityStatus::kOriginOnBoundary;
  }
  return r;
}

template <typename Scalar>
FerrariCannyResult<Scalar> cast_result(const FerrariCannyResult<double>& r) {
  FerrariCannyResult<Scalar> o;
  o.status = r.status;
  o.force_closure = r.force_closure;
  o.epsilon = static_cast<Scalar>(r.epsilon);
  o.signed_margin = static_cast<Scalar>(r.signed_margin);
  o.distance_outside = static_cast<Scalar>(r.distance_outside);
  o.num_facets = r.num_facets;
  o.affine_rank = r.affine_rank;
  o.tolerance = static_cast<Scalar>(r.tolerance);
  o.algorithm = r.algorithm;
  if (o.force_closure && !(o.epsilon > Scalar(0))) {
    // ε underflowed in the cast (only for denormal-sized float ε): keep the verdict consistent.
    o.epsilon = std::numeric_limits<Scalar>::min();
  }
  return o;
}

/// Validates and evaluates W with the given evaluator (used by the single and batch APIs).
template <int Dim, typename Derived>
FerrariCannyResult<typename Derived::Scalar> ferrari_canny_with(
    QualityEvaluator<Dim>& ev, const Eigen::MatrixBase<Derived>& W,
    const QualityOptions<typename Derived::Scalar>& options, bool verdict_only, const char* fn) {
  using Scalar = typename Derived::Scalar;
  check_wrench_matrix(W, fn);
  check_quality_options(options, fn);
  return cast_result<Scalar>(ev.evaluate(ev.load(W),
                                         static_cast<double>(options.relative_tolerance),
                                         options.algorithm, verdict_only));
}

}  // namespace detail

/// Ferrari–Canny quality of the wrench set W: ε = min_f b_f over the facets n_fᵀw ≤ b_f of
/// conv(W) when the origin is strictly inside (margin > tolerance), else 0, together with a
/// status that tells the failure modes apart (see FerrariCannyResult) and, for failed grasps,
/// the exact distance from the origin to conv(W) (Wolfe's minimum-norm point).
///
/// W holds one primitive wrench per column: for the L1 GWS (Q1) the contact_wrenches() matrix;
/// for Q∞ the L∞ wrench-space points (or use the WrenchSpace overload). ε has W's units. The
/// computation runs in double for both Scalar types. No joggling, no per-facet QP: the facet
/// offsets of the exact-ish hull give ε directly.
///
/// @param W Dim × N matrix, Dim in 2..6 (fixed or Eigen::Dynamic rows), N ≥ 1.
/// @param options tolerance and algorithm (see QualityOptions).
/// @return the result; converts to ε.
/// @throws std::invalid_argument if W does not have 2 to 6 rows.
/// @throws std::invalid_argument if W has no column ("W is empty").
/// @throws std::invalid_argument if W has a NaN or infinite entry (naming it).
/// @throws std::invalid_argument if options.relative_tolerance is negative or not finite.
/// Thread-safe: concurrent calls share no state. Each call builds its evaluation state anew;
/// loops over many grasps can keep it in a QualityWorkspace (quality/quality_workspace.hpp).
template <typename Derived>
[[nodiscard]] FerrariCannyResult<typename Derived::Scalar> ferrari_canny(
    const Eigen::MatrixBase<Derived>& W,
    const QualityOptions<typename Derived::Scalar>& options = {}) {
  detail::QualityEvaluator<detail::evaluator_dim(Derived::RowsAtCompileTime)> ev;
  return detail::ferrari_canny_with(ev, W, options, false, "graspkit::ferrari_canny");
}

/// Ferrari–Canny quality of a wrench space: Q1 for a kL1 space (hull of the primitive
/// wrenches), Q∞ for a kLInf space (hull of the Minkowski-sum points `ws.wrenches`).
/// @throws std::invalid_argument as the matrix overload (W = ws.wrenches).
template <typename Scalar>
[[nodiscard]] FerrariCannyResult<Scalar> ferrari_canny(const WrenchSpace<Scalar>& ws,
                                                       const QualityOptions<Scalar>& options = {}) {
  detail::QualityEvaluator<6> ev;
  return detail::ferrari_canny_with(ev, ws.wrenches, options, false, "graspkit::ferrari_canny");
}

}  // namespace graspkit
