#pragma once

#include <Eigen/Core>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>
#include <vector>

#include "graspkit/core/error.hpp"
#include "graspkit/geometry/detail/hull_input.hpp"

/// @file
/// Minimum-norm point of a polytope given by its points (Wolfe 1976), the Euclidean distance from
/// the origin (or from a query point) to the convex hull of a point set.

namespace graspkit {

/// Options of `min_norm_point`.
template <typename Scalar = double>
struct MinNormPointOptions {
  /// Relative optimality tolerance: the iteration stops when
  /// `‖x‖² − min_j xᵀp_j ≤ relative_tolerance · max_j ‖p_j‖²` (Wolfe's Z1). Default: 1e-12 for
  /// double, 1e-6 for float.
  Scalar relative_tolerance = std::is_same<Scalar, float>::value ? Scalar(1e-6) : Scalar(1e-12);
  /// Iteration limit (major + minor cycles); 0 = automatic, `50 · (N + Dim) + 100`.
  int max_iterations = 0;
};

/// Result of `min_norm_point`: the point `x` of `conv{p_j}` closest to the origin, written as a
/// convex combination `x = Σ_k weights[k] · p_{support[k]}` of at most `Dim + 1` affinely
/// independent input points.
template <typename Scalar, int Dim>
struct MinNormPointResult {
  Eigen::Matrix<Scalar, Dim, 1> point;  ///< nearest point x (Dim, same frame and units as input)
  Scalar distance = 0;                  ///< ‖x‖ ≥ 0 (0 when the origin is in the hull)
  std::vector<int> support;             ///< column indices of the corral (sorted ascending)
  std::vector<Scalar> weights;          ///< barycentric weights of `support` (≥ 0, sum 1)
  int iterations = 0;                   ///< major + minor cycles used
  bool converged = false;  ///< optimality test met (false only when max_iterations hit)
};

namespace detail {

/// Largest number of rows of a fixed-capacity Dim-vector: Dim, or MaxDim when Dim is dynamic.
constexpr int min_norm_max_rows(int dim, int max_dim) {
  return dim == Eigen::Dynamic ? max_dim : dim;
}

/// Affine minimum-norm point of the columns `idx` of `P`: `v` with Σv = 1 minimising ‖P_S v‖.
/// Solved as least squares on the differences to the first point (column-pivoting QR, robust
/// when the corral is nearly affinely dependent). With a fixed Dim, or a dynamic one bounded by
/// MaxDim, the QR runs in fixed-capacity storage (no heap).
template <typename Scalar, int Dim, int MaxDim = Dim, typename Derived>
void affine_min_norm(const Eigen::MatrixBase<Derived>& P, const std::vector<int>& idx,
                     std::vector<Scalar>& v) {
  constexpr int kMaxRows = min_norm_max_rows(Dim, MaxDim);
  constexpr int kMaxCols = kMaxRows == Eigen::Dynamic ? Eigen::Dynamic : kMaxRows + 1;
  const int k = static_cast<int>(idx.size());
  v.assign(static_cast<std::size_t>(k), Scalar(0));
  if (k <= 1) {  // (k ≥ 1 always; "≤" also tells the optimiser that D below is not empty)
    if (k == 1) v[0] = 1;
    return;
  }
  const Eigen::Index d = P.rows();
  Eigen::Matrix<Scalar, Dim, Eigen::Dynamic, 0, kMaxRows, kMaxCols> D(d, k - 1);
  const auto p0 = P.col(idx[0]);
  for (int i = 1; i < k; ++i) D.col(i - 1) = P.col(idx[static_cast<std::size_t>(i)]) - p0;
  Eigen::ColPivHouseholderQR<decltype(D)> qr(D);
  const Eigen::Matrix<Scalar, Dim, 1, 0, kMaxRows, 1> rhs = -p0;
  const Eigen::Matrix<Scalar, Eigen::Dynamic, 1, 0, kMaxCols, 1> a = qr.solve(rhs);
  Scalar sum = 0;
  for (int i = 1; i < k; ++i) {
    v[static_cast<std::size_t>(i)] = a(i - 1);
    sum += a(i - 1);
  }
  v[0] = Scalar(1) - sum;
}

/// Reusable buffers of min_norm_core(): a warmed-up scratch lets Wolfe's iteration run
/// without heap allocation (QualityEvaluator keeps one).
template <typename Scalar>
struct MinNormScratch {
  std::vector<int> S, S2;
  std::vector<Scalar> w, v, w2, dots;
};

/// Outcome of min_norm_core(): x has fixed capacity (MaxDim rows when Dim is dynamic).
template <typename Scalar, int Dim, int MaxDim>
struct MinNormCore {
  Eigen::Matrix<Scalar, Dim, 1, 0, min_norm_max_rows(Dim, MaxDim), 1> x;
  int iterations = 0;
  bool converged = false;
};

/// Wolfe's iteration on the columns of P (validated by the caller): the nearest point, the
/// iterations and the convergence flag; the corral (unsorted) stays in scratch.S, its weights
/// in scratch.w. No heap allocation once the scratch has grown, when Dim is fixed or bounded
/// by MaxDim.
template <typename Scalar, int Dim, int MaxDim = Dim>
MinNormCore<Scalar, Dim, MaxDim> min_norm_core(
    const Eigen::Map<const Eigen::Matrix<Scalar, Dim, Eigen::Dynamic>>& P,
    const MinNormPointOptions<Scalar>& options, MinNormScratch<Scalar>& scratch) {
  MinNormCore<Scalar, Dim, MaxDim> out;
  const Eigen::Index d = P.rows();
  const Eigen::Index n = P.cols();
  const int max_iter =
      options.max_iterations > 0 ? options.max_iterations : static_cast<int>(50 * (n + d) + 100);

  // Start at the input point of least norm.
  Eigen::Index j0 = 0;
  Scalar max_sq = 0;
  {
    Scalar best = std::numeric_limits<Scalar>::infinity();
    for (Eigen::Index j = 0; j < n; ++j) {
      const Scalar s = P.col(j).squaredNorm();
      max_sq = std::max(max_sq, s);
      if (s < best) {
        best = s;
        j0 = j;
      }
    }
  }
  std::vector<int>& S = scratch.S;
  std::vector<Scalar>& w = scratch.w;
  std::vector<Scalar>& v = scratch.v;
  S.assign(1, static_cast<int>(j0));
  w.assign(1, Scalar(1));
  auto& x = out.x;
  x = P.col(j0);
  const Scalar z1 = options.relative_tolerance * max_sq;
  // Points closer than this to the origin count as the origin itself.
  const Scalar zero_sq = Scalar(16) * std::numeric_limits<Scalar>::epsilon() *
                         std::numeric_limits<Scalar>::epsilon() * max_sq;
  const Eigen::Index max_corral = d + 1;

  auto recompute_x = [&]() {
    x.setZero(d);
    for (std::size_t i = 0; i < S.size(); ++i) x.noalias() += w[i] * P.col(S[i]);
  };

  int it = 0;
  bool converged = false;
  scratch.dots.resize(static_cast<std::size_t>(n));
  Eigen::Map<Eigen::Matrix<Scalar, Eigen::Dynamic, 1>> dots(scratch.dots.data(), n);
  while (it < max_iter) {
    ++it;
    const Scalar xx = x.squaredNorm();
    if (xx <= zero_sq) {
      converged = true;
      break;
    }
    // Major cycle: the point minimising x^T p_j.
    dots.noalias() = P.transpose() * x;
    Eigen::Index jmin = 0;
    const Scalar dmin = dots.minCoeff(&jmin);
    if (xx - dmin <= z1 || static_cast<Eigen::Index>(S.size()) >= max_corral ||
        std::find(S.begin(), S.end(), static_cast<int>(jmin)) != S.end()) {
      converged = true;
      break;
    }
    const Scalar before = xx;
    S.push_back(static_cast<int>(jmin));
    w.push_back(Scalar(0));
    // Minor cycles.
    while (it < max_iter) {
      ++it;
      detail::affine_min_norm<Scalar, Dim, MaxDim>(P, S, v);
      const Scalar vmin = *std::min_element(v.begin(), v.end());
      if (vmin > Scalar(0)) {
        w = v;
        break;
      }
      // Move from w toward v until a weight hits zero (index `iblock`); drop zero weights.
      Scalar theta = 1;
      std::size_t iblock = S.size();
      for (std::size_t i = 0; i < S.size(); ++i) {
        if (v[i] <= 0) {
          const Scalar den = w[i] - v[i];
          const Scalar t = den > 0 ? w[i] / den : Scalar(0);
          if (iblock == S.size() || t < theta) {
            theta = t;
            iblock = i;
          }
        }
      }
      theta = std::clamp(theta, Scalar(0), Scalar(1));
      std::vector<int>& S2 = scratch.S2;
      std::vector<Scalar>& w2 = scratch.w2;
      S2.clear();
      w2.clear();
      Scalar sum = 0;
      for (std::size_t i = 0; i < S.size(); ++i) {
        const Scalar wi = theta * v[i] + (Scalar(1) - theta) * w[i];
        if (i != iblock && wi > Scalar(0)) {
          S2.push_back(S[i]);
          w2.push_back(wi);
          sum += wi;
        }
      }
      if (S2.empty() || !(sum > 0)) {
        S2.assign(1, S[iblock == 0 && S.size() > 1 ? 1 : 0]);
        w2.assign(1, Scalar(1));
        sum = 1;
      }
      for (auto& wi : w2) wi /= sum;
      S.swap(S2);
      w.swap(w2);
    }
    recompute_x();
    if (!(x.squaredNorm() < before)) {
      // No strict progress: round-off limit reached; x is optimal to working precision.
      converged = true;
      break;
    }
  }
  recompute_x();
  out.iterations = it;
  out.converged = converged;
  return out;
}

/// Validates min_norm_point()'s input (throws std::invalid_argument naming the value).
template <typename Scalar, typename Derived>
void check_min_norm_input(const Eigen::MatrixBase<Derived>& points,
                          const MinNormPointOptions<Scalar>& options) {
  static constexpr const char* kFn = "graspkit::min_norm_point";
  detail::require(points.cols() > 0, kFn, "points is empty (0 columns)");
  detail::require(points.rows() > 0, kFn, "points has 0 rows");
  detail::require_finite(points, kFn, "points");
  detail::require(options.relative_tolerance >= 0, kFn,
                  "options.relative_tolerance must be >= 0, got ", options.relative_tolerance);
  detail::require(options.max_iterations >= 0, kFn, "options.max_iterations must be >= 0, got ",
                  options.max_iterations);
}

/// min_norm_point() on a plain matrix: every input shape of one (Scalar, Dim) shares this
/// function (it is not inline, so an `extern template` declaration of it keeps it out of a
/// translation unit; see docs/performance.md, "Test suite time").
template <typename Scalar, int Dim>
MinNormPointResult<Scalar, Dim> min_norm_point_impl(
    const Eigen::Matrix<Scalar, Dim, Eigen::Dynamic>& points,
    const MinNormPointOptions<Scalar>& options) {
  check_min_norm_input(points, options);
  // Points far from unit magnitude: solved scaled by 2^k (exact), so that no squared norm
  // overflows or underflows; the point and its norm scale back, the weights do not change
  // (docs/quickhull.md, "Scale").
  const int k = normalizing_exponent(static_cast<double>(points.cwiseAbs().maxCoeff()));
  if (k != 0) {
    Eigen::Matrix<Scalar, Dim, Eigen::Dynamic> scaled = points;
    scale_by_power_of_two(scaled.data(), static_cast<std::size_t>(scaled.size()), k);
    MinNormPointResult<Scalar, Dim> res = min_norm_point_impl<Scalar, Dim>(scaled, options);
    scale_by_power_of_two(res.point.data(), static_cast<std::size_t>(res.point.size()), -k);
    res.distance = std::ldexp(res.distance, -k);
    return res;
  }
  MinNormScratch<Scalar> scratch;
  const Eigen::Map<const Eigen::Matrix<Scalar, Dim, Eigen::Dynamic>> P(points.data(), points.rows(),
                                                                       points.cols());
  const MinNormCore<Scalar, Dim, Dim> core = min_norm_core<Scalar, Dim>(P, options, scratch);
  MinNormPointResult<Scalar, Dim> res;
  res.point = core.x;
  res.distance = core.x.norm();
  res.iterations = core.iterations;
  res.converged = core.converged;
  // Report with sorted support.
  const std::vector<int>& S = scratch.S;
  std::vector<std::size_t> order(S.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return S[a] < S[b]; });
  res.support.reserve(S.size());
  res.weights.reserve(S.size());
  for (std::size_t i : order) {
    res.support.push_back(S[i]);
    res.weights.push_back(scratch.w[i]);
  }
  return res;
}

}  // namespace detail

/// Minimum-norm point of the convex hull of the columns of `points` — Wolfe's algorithm
/// (P. Wolfe, "Finding the nearest point in a polytope", Math. Programming 11, 1976).
///
/// An active-set method: it keeps a "corral" S of affinely independent points whose affine
/// minimum-norm point lies in their relative interior; a major cycle adds the point minimising
/// `xᵀp_j`, minor cycles drop points whose weights would turn negative. Every affine sub-problem
/// is solved by column-pivoting QR on point differences (no normal equations), which keeps it
/// accurate on the near-degenerate 6-D wrench sets of grasps. Terminates in finitely many steps;
/// a strict decrease test and an iteration limit guard against round-off cycling.
///
/// @param points Dim × N matrix, one point per column (any Dim ≥ 1, fixed or Eigen::Dynamic).
/// @return the nearest point, its norm, its corral and weights.
/// @throws std::invalid_argument if `points` has no column, or a non-finite entry.
/// @throws std::invalid_argument if an option is negative or NaN.
/// Thread-safe (no shared state); allocates O(N + Dim²).
template <typename Derived>
[[nodiscard]] MinNormPointResult<typename Derived::Scalar, Derived::RowsAtCompileTime>
min_norm_point(const Eigen::MatrixBase<Derived>& points,
               const MinNormPointOptions<typename Derived::Scalar>& options = {}) {
  // A plain Dim × N matrix binds directly; any other expression is evaluated into one.
  return detail::min_norm_point_impl<typename Derived::Scalar, Derived::RowsAtCompileTime>(
      points.derived(), options);
}

/// Euclidean distance from `query` to the convex hull of the columns of `points`:
/// `min_norm_point(points − query·1ᵀ).distance` (Wolfe 1976).
/// @param points Dim × N, one point per column. @param query Dim-vector, same frame and units.
/// @throws std::invalid_argument on empty or non-finite `points`, non-finite `query`, or when
///         `query` does not have `points.rows()` entries.
template <typename Derived, typename DerivedQ>
[[nodiscard]] typename Derived::Scalar distance_to_hull(
    const Eigen::MatrixBase<Derived>& points, const Eigen::MatrixBase<DerivedQ>& query,
    const MinNormPointOptions<typename Derived::Scalar>& options = {}) {
  static constexpr const char* kFn = "graspkit::distance_to_hull";
  detail::require(query.rows() == points.rows() && query.cols() == 1, kFn, "query must be a ",
                  points.rows(), "-vector, got ", query.rows(), " x ", query.cols());
  detail::require_finite(query, kFn, "query");
  detail::require(points.cols() > 0, kFn, "points is empty (0 columns)");
  using Scalar = typename Derived::Scalar;
  constexpr int Dim = Derived::RowsAtCompileTime;
  const Eigen::Matrix<Scalar, Dim, Eigen::Dynamic> shifted =
      points.colwise() - query.template cast<Scalar>().col(0);
  return min_norm_point(shifted, options).distance;
}

}  // namespace graspkit
