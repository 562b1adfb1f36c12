#pragma once

#include <Eigen/Core>
#include <Eigen/LU>
#include <Eigen/QR>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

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
/// matrix above `tol` (Householder QR of the N × d transpose, then SVD of the d × d factor).
template <int Dim>
int affine_rank(const Eigen::Matrix<double, Dim, Eigen::Dynamic>& W, double tol) {
  const Eigen::Index d = W.rows();
  const Eigen::Index n = W.cols();
  if (n <= 1) return n == 1 ? 0 : -1;
  const Eigen::Matrix<double, Dim, 1> c = W.rowwise().mean();
  Eigen::Matrix<double, Eigen::Dynamic, Dim> A = (W.colwise() - c).transpose();
  Eigen::Matrix<double, Dim, Dim> R(d, d);
  R.setZero();
  if (n >= d) {
    Eigen::HouseholderQR<Eigen::Matrix<double, Eigen::Dynamic, Dim>> qr(A);
    R = qr.matrixQR().topRows(d).template triangularView<Eigen::Upper>();
  } else {
    R.topRows(n) = A;
  }
  Eigen::JacobiSVD<Eigen::Matrix<double, Dim, Dim>> svd(R);
  int rank = 0;
  for (Eigen::Index i = 0; i < svd.singularValues().size(); ++i)
    if (svd.singularValues()(i) > tol) ++rank;
  return rank;
}

/// Evaluates the origin against conv(W) (W in double). Holds a reusable Quickhull workspace
/// (one evaluator per thread).
template <int Dim>
class QualityEvaluator {
 public:
  using Mat = Eigen::Matrix<double, Dim, Eigen::Dynamic>;

  FerrariCannyResult<double> evaluate(const Mat& W, double relative_tolerance,
                                      QualityAlgorithm algorithm, bool verdict_only) {
    (void)verdict_only;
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
      r.affine_rank = affine_rank<Dim>(W, tol);
      set_outside_distance(W, r);
      r.signed_margin = -r.distance_outside;
      return r;
    }
    r.affine_rank = affine_rank<Dim>(W, tol);
    if (r.affine_rank < d) {
      r.status = QualityStatus::kLowerDimensional;
      set_outside_distance(W, r);
      r.signed_margin = -r.distance_outside;
      return r;
    }
    if (!full) {
      // Wolfe's minimum-norm point decides "outside" without any hull.
      const auto mnp = min_norm_point(W);
      r.distance_outside = mnp.distance;
      if (r.distance_outside > tol) {
        r.status = QualityStatus::kOriginOutside;
        r.signed_margin = -r.distance_outside;
        return r;
      }
      // Verdict only: Wolfe's final corral is a simplex of Dim + 1 wrenches around the origin;
      // if the origin is inside it by more than the tolerance it is inside conv(W) as well.
      if (verdict_only && static_cast<Eigen::Index>(mnp.support.size()) == d + 1) {
        const double m = simplex_margin(W, mnp.support);
        // Certificate threshold ≥ 1e-7·extent: far above the round-off of the 7 × 7 inverse.
        if (m > std::max(tol, 1e-7 * scale)) {
          r.status = QualityStatus::kForceClosure;
          r.force_closure = true;
          r.epsilon = m;  // a lower bound of ε (is_force_closure reports only the verdict)
          r.signed_margin = m;
          r.distance_outside = 0;
          return r;
        }
      }
    }
    if (algorithm == QualityAlgorithm::kExpansion) {
      // Expanding-polytope origin query (Zheng 2013): builds only the part of the hull near the
      // origin. For a verdict it stops as soon as its bounds decide margin > tol or ≤ tol.
      // Opt-in only (not used by kAuto): on some near-degenerate inputs (float-rounded grasp
      // sets) the current geometry/origin_query.hpp does not terminate.
      OriginQueryOptions<double> oq_options;
      oq_options.early_exit = verdict_only;
      oq_options.threshold = tol;
      const auto q = origin_query_.query(W, oq_options);
      if (q.status == OriginStatus::kLowerDimensional) {
        r.status = QualityStatus::kLowerDimensional;
        r.affine_rank = std::min(r.affine_rank, q.affine_rank);
        r.signed_margin = -r.distance_outside;
        return r;
      }
      const bool decided_inside = q.margin_lower > tol;
      const bool decided_not_inside = q.margin_upper <= tol;
      if ((q.exact || verdict_only) && (decided_inside || decided_not_inside)) {
        if (decided_inside) {
          r.status = QualityStatus::kForceClosure;
          r.force_closure = true;
          r.epsilon = q.margin_lower;  // exact ε, or (verdict only) a lower bound
          r.signed_margin = r.epsilon;
          r.distance_outside = 0;
        } else {
          // The min-norm distance is ≤ tol here and min_f b_f ≥ −distance: on the boundary.
          r.status = QualityStatus::kOriginOnBoundary;
          r.signed_margin = q.exact ? q.margin_lower : std::min(q.margin_upper, tol);
        }
        return r;
      }
    }
    // Full hull: ε = min facet offset. The column order does not change the GWS; should the
    // hull report points it could not insert, it is recomputed in other insertion orders.
    const auto& hull = compute_hull(W);
    if (hull.status() != HullStatus::kOk) {
      r.status = QualityStatus::kLowerDimensional;
      r.affine_rank = std::min(r.affine_rank, hull.affine_rank());
      if (full) set_outside_distance(W, r);
      r.signed_margin = -r.distance_outside;
      return r;
    }
    r.num_facets = hull.num_facets();
    r.algorithm = QualityAlgorithm::kFullHull;
    const double margin = hull.min_offset();
    r.signed_margin = margin;
    if (margin > tol) {
      r.status = QualityStatus::kForceClosure;
      r.force_closure = true;
      r.epsilon = margin;
      r.distance_outside = 0;
      return r;
    }
    r.status = margin >= -tol ? QualityStatus::kOriginOnBoundary : QualityStatus::kOriginOutside;
    if (full) set_outside_distance(W, r);
    if (r.status == QualityStatus::kOriginOutside && r.distance_outside <= tol) {
      // Min-norm point says the origin is within tolerance: trust the exact distance.
      r.status = QualityStatus::kOriginOnBoundary;
    }
    return r;
  }

 private:
  /// True if the hull inserted every point and its minimum-offset facet (the one that decides
  /// ε and the verdict) supports every input point: max_j n_fᵀw_j ≤ b_f + 16·tol_hull.
  bool hull_trustworthy(const Mat& W) const {
    if (workspace_.num_skipped_points() != 0) return false;
    const auto& h = workspace_.hull();
    if (h.status() != HullStatus::kOk || h.num_facets() == 0) return true;
    Eigen::Index f = 0;
    const double b = h.offsets().minCoeff(&f);
    const double support = (h.normals().col(f).transpose() * W).maxCoeff();
    return support <= b + 16 * h.tolerance();
  }

  /// The full hull of W. The column order does not change the GWS: should the hull skip
  /// points or fail the support check of its deciding facet, it is recomputed in up to three
  /// other insertion orders (reversed, then two coprime strides).
  const ConvexHull<double, Dim>& compute_hull(const Mat& W) {
    workspace_.compute(W);
    if (hull_trustworthy(W)) return workspace_.hull();
    const Eigen::Index n = W.cols();
    for (int attempt = 1; attempt <= 3; ++attempt) {
      permuted_.resize(W.rows(), n);
      for (Eigen::Index j = 0; j < n; ++j) {
        Eigen::Index src = n - 1 - j;
        if (attempt > 1) {
          Eigen::Index stride = attempt == 2 ? 7 : 13;
          while (std::gcd(stride, n) != 1) ++stride;
          src = (j * stride) % n;
        }
        permuted_.col(j) = W.col(src);
      }
      workspace_.compute(permuted_);
      if (hull_trustworthy(permuted_)) break;
    }
    return workspace_.hull();
  }

  /// Distance from the origin to the boundary of the simplex spanned by the columns `idx`
  /// (Dim + 1 of them), negative if outside: min_i λ_i(0) / ‖∇λ_i‖ with the barycentric
  /// coordinates λ = A⁻¹ [x; 1], A = [v_0 … v_d; 1 … 1]. −inf for a singular simplex.
  static double simplex_margin(const Mat& W, const std::vector<int>& idx) {
    const Eigen::Index d = W.rows();
    Eigen::MatrixXd A(d + 1, d + 1);
    for (Eigen::Index k = 0; k <= d; ++k) {
      A.col(k).head(d) = W.col(idx[static_cast<std::size_t>(k)]);
      A(d, k) = 1;
    }
    Eigen::FullPivLU<Eigen::MatrixXd> lu(A);
    if (lu.rank() < d + 1) return -std::numeric_limits<double>::infinity();
    const Eigen::MatrixXd inv = lu.inverse();
    double m = std::numeric_limits<double>::infinity();
    for (Eigen::Index i = 0; i <= d; ++i) {
      const double g = inv.row(i).head(d).norm();
      if (!(g > 0)) return -std::numeric_limits<double>::infinity();
      m = std::min(m, inv(i, d) / g);
    }
    return m;
  }

  static void set_outside_distance(const Mat& W, FerrariCannyResult<double>& r) {
    r.distance_outside = min_norm_point(W).distance;
  }

  QuickhullWorkspace<double, Dim> workspace_;
  OriginQueryWorkspace<double, Dim> origin_query_;
  Mat permuted_;
};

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
  const Eigen::Matrix<double, Dim, Eigen::Dynamic> Wd = W.template cast<double>();
  return cast_result<Scalar>(ev.evaluate(Wd, static_cast<double>(options.relative_tolerance),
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
/// Thread-safe: concurrent calls share no state.
template <typename Derived>
[[nodiscard]] FerrariCannyResult<typename Derived::Scalar> ferrari_canny(
    const Eigen::MatrixBase<Derived>& W,
    const QualityOptions<typename Derived::Scalar>& options = {}) {
  detail::QualityEvaluator<Derived::RowsAtCompileTime> ev;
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
