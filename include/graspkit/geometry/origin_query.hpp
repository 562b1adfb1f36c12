#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>
#include <utility>
#include <vector>

#include "graspkit/core/error.hpp"
#include "graspkit/geometry/detail/hull_linalg.hpp"
#include "graspkit/geometry/detail/quickhull_engine.hpp"

/// @file
/// Where is the origin relative to conv(points), and how deep inside? A Quickhull driven by the
/// facet nearest the origin (the expanding-polytope scheme of Zheng 2013, "An efficient
/// algorithm for a grasp quality measure", IEEE T-RO 29(2)), which does not build the whole
/// hull: starting from a well-conditioned simplex, it repeatedly takes the facet f with the
/// smallest offset b_f, queries the support point of the points in direction n_f and either
/// confirms f as a facet of the full hull (no point beyond it by more than tol) or inserts the
/// support point. With the origin inside the partial hull, min_f b_f is a lower bound of the
/// signed margin ε = min over the full hull's facets of b_f (the hull only grows) and every
/// support value max_j n_fᵀx_j is an upper bound; a confirmed nearest facet closes the gap.

namespace graspkit {

/// Position of the origin relative to the hull of the points.
enum class OriginStatus {
  kInside,            ///< strictly inside: margin > tolerance (force closure for wrench sets)
  kBoundary,          ///< on the boundary within tolerance (|margin| <= tolerance)
  kOutside,           ///< outside by more than tolerance
  kLowerDimensional,  ///< the points' affine rank is < Dim (or fewer than Dim+1 points)
  kEmpty              ///< no points
};

/// Options of origin_query().
template <typename Scalar = double>
struct OriginQueryOptions {
  /// Relative distance tolerance (times the bounding-box half-diagonal R), as in
  /// QuickhullOptions: tol = relative_tolerance·R + 8·Dim·eps(double)·max|x_ij|.
  Scalar relative_tolerance = Scalar(64) * std::numeric_limits<Scalar>::epsilon();
  /// Absolute distance tolerance; used instead when > 0.
  Scalar absolute_tolerance = 0;
  /// With early_exit, stop as soon as the bounds decide margin > threshold (status kInside,
  /// lower bound > threshold) or margin <= threshold (upper bound <= threshold).
  bool early_exit = false;
  /// The threshold of early_exit.
  Scalar threshold = 0;
};

/// Result of origin_query(). The signed margin is ε = min_f b_f over the facets n_fᵀx ≤ b_f of
/// the full hull (the radius of the largest origin-centred ball inside when positive).
template <typename Scalar = double>
struct OriginQueryResult {
  OriginStatus status = OriginStatus::kEmpty;
  /// Lower bound of ε (−inf when unknown, e.g. origin outside).
  Scalar margin_lower = -std::numeric_limits<Scalar>::infinity();
  /// Upper bound of ε (+inf when unknown).
  Scalar margin_upper = std::numeric_limits<Scalar>::infinity();
  /// True when margin_lower == margin_upper is the exact ε (inside or boundary, no early exit).
  bool exact = false;
  /// True when the query stopped early on the threshold test.
  bool early_exit = false;
  /// Unit normal of the facet realising margin_upper (the nearest facet when exact); Dim
  /// entries (no heap: at most 8).
  Eigen::Matrix<Scalar, Eigen::Dynamic, 1, 0, detail::kHullMaxDim, 1> normal;
  /// Affine rank of the points (Dim unless kLowerDimensional; −1 when empty).
  int affine_rank = -1;
  /// Support queries performed.
  int iterations = 0;
  /// Simplices of the partial hull when the query stopped.
  int num_simplices = 0;
  /// The absolute distance tolerance used.
  Scalar tolerance = 0;
  /// ε when exact, otherwise the best known value (the upper bound).
  [[nodiscard]] Scalar margin() const noexcept { return exact ? margin_lower : margin_upper; }
};

/// Reusable state of origin_query(): repeated queries reuse every buffer (no heap traffic
/// once grown). Not thread-safe; one workspace per thread.
template <typename Scalar, int Dim>
class OriginQueryWorkspace {
  static_assert(std::is_same<Scalar, float>::value || std::is_same<Scalar, double>::value,
                "graspkit::OriginQueryWorkspace: Scalar must be float or double");
  static_assert(Dim == Eigen::Dynamic || (Dim >= 2 && Dim <= detail::kHullMaxDim),
                "graspkit::OriginQueryWorkspace: Dim must be 2..8 or Eigen::Dynamic");

 public:
  /// Classifies the origin against conv(points) (Dim × N, one point per column).
  /// @throws std::invalid_argument if points.rows() != Dim (outside 2..8 for Eigen::Dynamic),
  ///         if a coordinate is NaN or infinite, or if an option is negative / not finite.
  template <typename Derived>
  [[nodiscard]] OriginQueryResult<Scalar> query(const Eigen::MatrixBase<Derived>& points,
                                                const OriginQueryOptions<Scalar>& options = {}) {
    return run(points, options, "graspkit::OriginQueryWorkspace::query");
  }

  /// Implementation shared with origin_query(); `fn` names the caller in error messages.
  template <typename Derived>
  [[nodiscard]] OriginQueryResult<Scalar> run(const Eigen::MatrixBase<Derived>& points,
                                              const OriginQueryOptions<Scalar>& options,
                                              const char* fn) {
    validate(points, options, fn);
    engine_.load(points);
    return solve(options);
  }

 private:
  using Real = double;
  using LD = long double;

  template <typename Derived>
  static void validate(const Eigen::MatrixBase<Derived>& points,
                       const OriginQueryOptions<Scalar>& options, const char* fn) {
    if (Dim != Eigen::Dynamic) {
      detail::require(points.rows() == Dim, fn, "points must have Dim = ", Dim,
                      " rows (one point per column), got ", points.rows(), " rows");
    } else {
      detail::require(points.rows() >= 2 && points.rows() <= detail::kHullMaxDim, fn,
                      "points.rows() (the dimension) must be in 2..", detail::kHullMaxDim, ", got ",
                      points.rows());
    }
    detail::require(points.cols() < (Eigen::Index{1} << 30), fn,
                    "too many points: ", points.cols());
    detail::require_finite(points, fn, "points");
    detail::require(std::isfinite(options.relative_tolerance) && options.relative_tolerance >= 0,
                    fn, "options.relative_tolerance must be finite and >= 0, got ",
                    options.relative_tolerance);
    detail::require(std::isfinite(options.absolute_tolerance) && options.absolute_tolerance >= 0,
                    fn, "options.absolute_tolerance must be finite and >= 0, got ",
                    options.absolute_tolerance);
    detail::require(std::isfinite(options.threshold), fn, "options.threshold must be finite, got ",
                    options.threshold);
  }

  struct Entry {
    Real offset;
    int facet;
    bool operator<(const Entry& o) const { return offset > o.offset; }  // min-heap
  };

  void push(int f) {
    heap_.push_back(Entry{engine_.foffset(f), f});
    std::push_heap(heap_.begin(), heap_.end());
  }

  OriginQueryResult<Scalar> solve(const OriginQueryOptions<Scalar>& options) {
    OriginQueryResult<Scalar> res;
    const int d = engine_.dim();
    const int n = engine_.num_points();
    res.normal.setZero(d);
    if (n == 0) return res;
    Real maxabs = 0, radius = 0;
    engine_.extent(&maxabs, &radius);
    const Real tol = options.absolute_tolerance > 0
                         ? static_cast<Real>(options.absolute_tolerance)
                         : static_cast<Real>(options.relative_tolerance) * radius +
                               8 * d * std::numeric_limits<Real>::epsilon() * maxabs;
    res.tolerance = static_cast<Scalar>(tol);
    const int rank = engine_.compute_rank(tol);
    res.affine_rank = rank;
    if (rank < d) {
      res.status = OriginStatus::kLowerDimensional;
      res.margin_upper = 0;
      return res;
    }
    engine_.init_simplex(engine_.pivots(), tol);
    heap_.clear();
    for (int f = 0; f <= d; ++f) push(f);
    const Real thr = static_cast<Real>(options.threshold);
    Real upper = std::numeric_limits<Real>::infinity();
    int upper_facet_normal_src = -1;
    Real upper_normal[detail::kHullMaxDim] = {};
    while (!heap_.empty()) {
      std::pop_heap(heap_.begin(), heap_.end());
      const Entry e = heap_.back();
      heap_.pop_back();
      const int f = e.facet;
      if (!engine_.alive(f) || engine_.foffset(f) != e.offset) continue;
      const Real bf = e.offset;
      // support query in direction n_f
      const Real* nf = engine_.fnormal(f);
      int best = -1;
      Real s = -std::numeric_limits<Real>::infinity();
      for (int j = 0; j < n; ++j) {
        const Real* x = engine_.point(j);
        Real v = 0;
        for (int i = 0; i < d; ++i) v += nf[i] * x[i];
        if (v > s) {
          s = v;
          best = j;
        }
      }
      ++res.iterations;
      if (s < upper) {
        upper = s;
        upper_facet_normal_src = f;
        for (int i = 0; i < d; ++i) upper_normal[i] = nf[i];
      }
      const bool inside_partial = bf > 0;
      if (s <= bf + tol) {
        // f is (up to tol) a facet of the full hull and the nearest facet of the partial hull
        Real nrm[detail::kHullMaxDim];
        const Real eps_val = refit(f, tol, nrm);
        for (int i = 0; i < d; ++i) res.normal(i) = static_cast<Scalar>(nrm[i]);
        res.margin_upper = static_cast<Scalar>(eps_val);
        if (inside_partial || eps_val > -tol) {
          res.margin_lower = res.margin_upper;
          res.exact = true;
        }
        res.status = eps_val > tol    ? OriginStatus::kInside
                     : eps_val < -tol ? OriginStatus::kOutside
                                      : OriginStatus::kBoundary;
        res.num_simplices = count_alive();
        return res;
      }
      if (options.early_exit) {
        if (inside_partial && bf > thr) {
          // lower bound beats the threshold
          res.status = bf > tol ? OriginStatus::kInside : OriginStatus::kBoundary;
          res.margin_lower = static_cast<Scalar>(bf);
          res.margin_upper = static_cast<Scalar>(upper);
          for (int i = 0; i < d; ++i) res.normal(i) = static_cast<Scalar>(upper_normal[i]);
          res.early_exit = true;
          res.num_simplices = count_alive();
          return res;
        }
        if (upper <= thr) {
          res.status = upper < -tol   ? OriginStatus::kOutside
                       : upper <= tol ? OriginStatus::kBoundary
                                      : OriginStatus::kInside;
          if (inside_partial) res.margin_lower = static_cast<Scalar>(bf);
          res.margin_upper = static_cast<Scalar>(upper);
          for (int i = 0; i < d; ++i) res.normal(i) = static_cast<Scalar>(upper_normal[i]);
          res.early_exit = true;
          res.num_simplices = count_alive();
          return res;
        }
      }
      if (!engine_.insert_point(best, f)) {
        // numerical breakdown: report the bounds we have
        res.status = upper < -tol ? OriginStatus::kOutside
                     : bf > tol   ? OriginStatus::kInside
                                  : OriginStatus::kBoundary;
        if (inside_partial) res.margin_lower = static_cast<Scalar>(bf);
        res.margin_upper = static_cast<Scalar>(upper);
        for (int i = 0; i < d; ++i) res.normal(i) = static_cast<Scalar>(upper_normal[i]);
        res.num_simplices = count_alive();
        return res;
      }
      for (const int nf2 : engine_.new_facets()) push(nf2);
    }
    (void)upper_facet_normal_src;
    GRASPKIT_DEMAND(false && "origin_query: facet heap exhausted");
    return res;
  }

  int count_alive() const {
    int c = 0;
    for (int f = 0; f < engine_.facet_capacity(); ++f) c += engine_.alive(f) ? 1 : 0;
    return c;
  }

  /// Refits the plane of a confirmed facet over all points within tol of it (best-conditioned
  /// d-subset, long-double QR) and returns the support value in the refit normal.
  Real refit(int f, Real tol, Real* out) {
    const int d = engine_.dim();
    const int n = engine_.num_points();
    on_.clear();
    for (int j = 0; j < n; ++j)
      if (std::abs(engine_.distance(f, engine_.point(j))) <= tol) on_.push_back(j);
    const Real* nf = engine_.fnormal(f);
    const int m = static_cast<int>(on_.size());
    LD nrm[detail::kHullMaxDim];
    for (int i = 0; i < d; ++i) nrm[i] = nf[i];
    if (m >= d) {
      // greedy max-volume subset
      res_.resize(static_cast<std::size_t>(m) * d);
      const Real* x0 = engine_.point(on_[0]);
      for (int t = 0; t < m; ++t) {
        const Real* x = engine_.point(on_[t]);
        for (int i = 0; i < d; ++i) res_[static_cast<std::size_t>(t) * d + i] = x[i] - x0[i];
      }
      int sub[detail::kHullMaxDim];
      sub[0] = on_[0];
      bool ok = true;
      for (int k = 1; k < d && ok; ++k) {
        int bi = 1;
        Real b2 = -1;
        for (int t = 1; t < m; ++t) {
          Real n2 = 0;
          for (int i = 0; i < d; ++i)
            n2 += res_[static_cast<std::size_t>(t) * d + i] *
                  res_[static_cast<std::size_t>(t) * d + i];
          if (n2 > b2) {
            b2 = n2;
            bi = t;
          }
        }
        if (!(b2 > 0)) {
          ok = false;
          break;
        }
        sub[k] = on_[bi];
        Real e[detail::kHullMaxDim];
        const Real inv = 1 / std::sqrt(b2);
        for (int i = 0; i < d; ++i) e[i] = res_[static_cast<std::size_t>(bi) * d + i] * inv;
        for (int t = 1; t < m; ++t) {
          Real sd = 0;
          for (int i = 0; i < d; ++i) sd += e[i] * res_[static_cast<std::size_t>(t) * d + i];
          for (int i = 0; i < d; ++i) res_[static_cast<std::size_t>(t) * d + i] -= sd * e[i];
        }
      }
      if (ok) {
        LD a[detail::kHullMaxDim * detail::kHullMaxDim];
        const Real* y0 = engine_.point(sub[0]);
        for (int k = 1; k < d; ++k) {
          const Real* yk = engine_.point(sub[k]);
          for (int i = 0; i < d; ++i)
            a[(k - 1) * d + i] = static_cast<LD>(yk[i]) - static_cast<LD>(y0[i]);
        }
        LD cand[detail::kHullMaxDim];
        detail::householder_null_vector(a, d, cand);
        LD dot = 0;
        for (int i = 0; i < d; ++i) dot += cand[i] * static_cast<LD>(nf[i]);
        if (dot < 0)
          for (int i = 0; i < d; ++i) cand[i] = -cand[i];
        for (int i = 0; i < d; ++i) nrm[i] = cand[i];
      }
    }
    LD s = -std::numeric_limits<LD>::infinity();
    for (int j = 0; j < n; ++j) {
      const Real* x = engine_.point(j);
      LD v = 0;
      for (int i = 0; i < d; ++i) v += nrm[i] * static_cast<LD>(x[i]);
      s = std::max(s, v);
    }
    for (int i = 0; i < d; ++i) out[i] = static_cast<Real>(nrm[i]);
    return static_cast<Real>(s);
  }

  detail::QuickhullEngine<Dim> engine_;
  std::vector<Entry> heap_;
  std::vector<int> on_;
  std::vector<Real> res_;
};

/// Classifies the origin against conv(points) (Dim × N, one point per column) and bounds or
/// computes the signed margin ε = min_f b_f of the full hull without building all of it.
/// @return status, margin bounds (equal and `exact` when the nearest facet was confirmed).
/// @throws std::invalid_argument if points.rows() != Dim (outside 2..8 for Eigen::Dynamic), if
///         a coordinate is NaN or infinite, or if an option is negative / not finite.
template <typename Scalar, int Dim, typename Derived>
[[nodiscard]] OriginQueryResult<Scalar> origin_query(
    const Eigen::MatrixBase<Derived>& points, const OriginQueryOptions<Scalar>& options = {}) {
  OriginQueryWorkspace<Scalar, Dim> ws;
  return ws.run(points, options, "graspkit::origin_query");
}

}  // namespace graspkit
