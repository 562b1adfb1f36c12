#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>
#include <vector>

#include "graspkit/core/error.hpp"
#include "graspkit/geometry/detail/hull_input.hpp"
#include "graspkit/geometry/detail/hull_linalg.hpp"
#include "graspkit/geometry/detail/origin_query_engine.hpp"

/// @file
/// Where is the origin relative to conv(points), and how deep inside? The expanding-polytope
/// scheme of Zheng 2013 ("An efficient algorithm for a grasp quality measure", IEEE T-RO 29(2)),
/// which does not build the whole hull: starting from a simplex of input points, it repeatedly
/// takes the facet f of the partial hull P with the smallest offset b_f, queries the support
/// value h(n_f) = max_j n_fᵀx_j and either confirms f (no point beyond it by more than tol) or
/// inserts the support point into P.
///
/// Bounds (see docs/quality.md, "Origin query"). The signed margin is ε = min_f b_f over the
/// facets of the full hull.
///  * Upper: ε ≤ h(u) for every unit u when the origin is inside (the ball of radius ε lies in
///    the hull), so the smallest support value seen is an upper bound.
///  * Lower: P's boundary is a closed simplicial cycle of input points; if every facet has
///    min_i n_fᵀv_i ≥ r > 0 over its vertices, every segment from the origin to a point outside
///    conv(points) crosses some facet simplex S at a point y with ‖y‖ ≥ n_Sᵀy ≥ r, so the ball
///    of radius r is inside conv(points). This holds for any unit n_S (an inaccurate plane only
///    weakens the bound) and needs no convexity of P.
/// The query terminates: every point is inserted at most once, a popped facet is either
/// confirmed, replaced by an insertion or set aside ("stuck"), and the facets created are
/// bounded by OriginQueryOptions::max_facets. When it cannot close the gap between the bounds
/// (numerical breakdown on near-degenerate input, or the budget) it says so (`stop`, `exact`).

namespace graspkit {

/// Position of the origin relative to the hull of the points.
enum class OriginStatus {
  kInside,            ///< strictly inside: margin > tolerance (force closure for wrench sets)
  kBoundary,          ///< on the boundary within tolerance (|margin| <= tolerance)
  kOutside,           ///< outside by more than tolerance
  kLowerDimensional,  ///< the points' affine rank is < Dim (or fewer than Dim+1 points)
  kEmpty,             ///< no points
  kUndecided          ///< the query stopped (see OriginQueryStop) before the bounds decided
};

/// Why origin_query() stopped.
enum class OriginQueryStop {
  kConverged,  ///< a nearest facet was confirmed (exact unless a stuck facet holds the bound)
  kEarlyExit,  ///< the bounds decided the early-exit threshold
  kStalled,    ///< numerical breakdown: facets left whose gap could not be closed
  kBudget,     ///< options.max_facets reached
  kDegenerate  ///< no query: empty or lower-dimensional input
};

/// Options of origin_query().
template <typename Scalar = double>
struct OriginQueryOptions {
  /// Relative distance tolerance (times the bounding-box half-diagonal R), as in
  /// QuickhullOptions: tol = relative_tolerance·R + 8·Dim·eps(double)·max|x_ij|. A point is
  /// beyond a facet when its distance exceeds tol.
  Scalar relative_tolerance = Scalar(64) * std::numeric_limits<Scalar>::epsilon();
  /// Absolute distance tolerance; used instead when > 0.
  Scalar absolute_tolerance = 0;
  /// With early_exit, stop as soon as the bounds decide margin > threshold (status kInside,
  /// lower bound > threshold) or margin <= threshold (upper bound <= threshold).
  bool early_exit = false;
  /// The threshold of early_exit (the quality API uses its tolerance t > 0). The status tells
  /// the side when the bounds also decide it, else it is kUndecided.
  Scalar threshold = 0;
  /// The result is `exact` when margin_upper − margin_lower ≤ max(tol, relative_accuracy ·
  /// |margin_upper|). Default 0 (gap within tol). Must be finite and >= 0.
  Scalar relative_accuracy = 0;
  /// Budget of facets created by insertions (bounds the time); 0 = automatic (2^20).
  /// Must be >= 0. When reached, the query stops with OriginQueryStop::kBudget.
  long max_facets = 0;
};

/// Result of origin_query(). The signed margin is ε = min_f b_f over the facets n_fᵀx ≤ b_f of
/// the full hull (the radius of the largest origin-centred ball inside when positive).
template <typename Scalar = double>
struct OriginQueryResult {
  OriginStatus status = OriginStatus::kEmpty;
  /// Why the query stopped.
  OriginQueryStop stop = OriginQueryStop::kDegenerate;
  /// Lower bound of ε (−inf when unknown, e.g. the origin outside the partial hull).
  Scalar margin_lower = -std::numeric_limits<Scalar>::infinity();
  /// Upper bound of ε when the origin is inside; when it is outside, the (negative) offset of a
  /// confirmed facet of the hull with the origin beyond it (+inf when unknown).
  Scalar margin_upper = std::numeric_limits<Scalar>::infinity();
  /// True when the bounds meet (within the accuracy of OriginQueryOptions): ε = margin().
  bool exact = false;
  /// True when the query stopped early on the threshold test.
  bool early_exit = false;
  /// Unit normal of the direction realising margin_upper (the nearest facet when exact); Dim
  /// entries (no heap: at most 8).
  Eigen::Matrix<Scalar, Eigen::Dynamic, 1, 0, detail::kHullMaxDim, 1> normal;
  /// Affine rank of the points (Dim unless kLowerDimensional; −1 when empty).
  int affine_rank = -1;
  /// Support queries performed (facets popped).
  int iterations = 0;
  /// Points inserted into the partial hull (after the initial simplex).
  int num_inserted = 0;
  /// Simplices of the partial hull when the query stopped.
  int num_simplices = 0;
  /// Facets created by the insertions.
  long num_facets_created = 0;
  /// The absolute distance tolerance used.
  Scalar tolerance = 0;
  /// The best value of ε: margin_upper when finite, otherwise margin_lower.
  [[nodiscard]] Scalar margin() const noexcept {
    return std::isfinite(margin_upper) ? margin_upper : margin_lower;
  }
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
  OriginQueryWorkspace();
  ~OriginQueryWorkspace();
  OriginQueryWorkspace(const OriginQueryWorkspace&) = default;
  OriginQueryWorkspace(OriginQueryWorkspace&&) = default;
  OriginQueryWorkspace& operator=(const OriginQueryWorkspace&) = default;
  OriginQueryWorkspace& operator=(OriginQueryWorkspace&&) = default;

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
    // Points far from unit magnitude are solved scaled by 2^k (exact; docs/quickhull.md,
    // "Scale"): the tolerances and threshold scale with them, the margins scale back.
    const int k = engine_.normalize_scale();
    if (k == 0) return solve(options);
    OriginQueryOptions<Scalar> scaled = options;
    scaled.absolute_tolerance = std::ldexp(options.absolute_tolerance, k);
    scaled.threshold = std::ldexp(options.threshold, k);
    OriginQueryResult<Scalar> r = solve(scaled);
    r.margin_lower = std::ldexp(r.margin_lower, -k);
    r.margin_upper = std::ldexp(r.margin_upper, -k);
    r.tolerance = std::ldexp(r.tolerance, -k);
    return r;
  }

 private:
  using Real = double;
  using LD = long double;
  using Engine = detail::OriginQueryEngine<Dim>;
  static constexpr int kMax = detail::kHullMaxDim;

  template <typename Derived>
  static void validate(const Eigen::MatrixBase<Derived>& points,
                       const OriginQueryOptions<Scalar>& options, const char* fn) {
    detail::validate_hull_points<Dim>(points, 2, fn);
    detail::validate_hull_tolerances(options.relative_tolerance, options.absolute_tolerance, fn);
    detail::require(std::isfinite(options.threshold), fn, "options.threshold must be finite, got ",
                    options.threshold);
    detail::require(std::isfinite(options.relative_accuracy) && options.relative_accuracy >= 0, fn,
                    "options.relative_accuracy must be finite and >= 0, got ",
                    options.relative_accuracy);
    detail::require(options.max_facets >= 0, fn, "options.max_facets must be >= 0, got ",
                    options.max_facets);
  }

  /// Support value h(n) = max_j nᵀx_j in double; `best` receives the argmax.
  Real support(const Real* n, int* best) const {
    const int d = engine_.dim();
    const int m = engine_.num_points();
    Real s = -std::numeric_limits<Real>::infinity();
    int arg = 0;
    for (int j = 0; j < m; ++j) {
      const Real* x = engine_.point(j);
      Real v = 0;
      for (int i = 0; i < d; ++i) v += n[i] * x[i];
      if (v > s) {
        s = v;
        arg = j;
      }
    }
    *best = arg;
    return s;
  }

  /// Facet f's plane recomputed in long double through its vertices.
  struct Refined {
    Real n[kMax];
    Real lower;       // min over the vertices of nᵀv
    Real support;     // max over all points of nᵀx
    int best_unused;  // the unused point farthest beyond (by > tol), or -1
  };
  Refined refine(int f, Real tol) const {
    const int d = engine_.dim();
    const int m = engine_.num_points();
    const auto& F = engine_.facet(f);
    LD a[kMax * kMax];
    const Real* x0 = engine_.point(F.v[0]);
    for (int k = 1; k < d; ++k) {
      const Real* xk = engine_.point(F.v[k]);
      for (int i = 0; i < d; ++i)
        a[(k - 1) * d + i] = static_cast<LD>(xk[i]) - static_cast<LD>(x0[i]);
    }
    LD nl[kMax];
    detail::householder_null_vector(a, d, nl);
    LD dot = 0;
    for (int i = 0; i < d; ++i) dot += nl[i] * static_cast<LD>(F.n[i]);
    if (dot < 0)
      for (int i = 0; i < d; ++i) nl[i] = -nl[i];
    Refined r;
    LD lo = std::numeric_limits<LD>::infinity();
    for (int k = 0; k < d; ++k) {
      const Real* x = engine_.point(F.v[k]);
      LD v = 0;
      for (int i = 0; i < d; ++i) v += nl[i] * static_cast<LD>(x[i]);
      lo = std::min(lo, v);
    }
    LD hi = -std::numeric_limits<LD>::infinity();
    LD beyond = static_cast<LD>(tol);
    r.best_unused = -1;
    for (int j = 0; j < m; ++j) {
      const Real* x = engine_.point(j);
      LD v = 0;
      for (int i = 0; i < d; ++i) v += nl[i] * static_cast<LD>(x[i]);
      hi = std::max(hi, v);
      if (!engine_.used(j) && v - lo > beyond) {
        beyond = v - lo;
        r.best_unused = j;
      }
    }
    for (int i = 0; i < d; ++i) r.n[i] = static_cast<Real>(nl[i]);
    r.lower = static_cast<Real>(lo);
    r.support = static_cast<Real>(hi);
    return r;
  }

  void set_upper(Real s, const Real* n) {
    if (s < upper_) {
      upper_ = s;
      for (int i = 0; i < engine_.dim(); ++i) upper_n_[i] = n[i];
    }
  }

  OriginQueryResult<Scalar> solve(const OriginQueryOptions<Scalar>& options);

  Engine engine_;
  Real upper_ = 0;
  Real upper_n_[kMax] = {};
  Real confirmed_n_[kMax] = {};
};

// Out of the class body on purpose (see QualityEvaluator in quality/ferrari_canny.hpp): an
// `extern template class OriginQueryWorkspace<double, 6>;` then keeps the engine out of the
// translation units that only call query() or origin_query().
template <typename Scalar, int Dim>
OriginQueryWorkspace<Scalar, Dim>::OriginQueryWorkspace() = default;
template <typename Scalar, int Dim>
OriginQueryWorkspace<Scalar, Dim>::~OriginQueryWorkspace() = default;

template <typename Scalar, int Dim>
OriginQueryResult<Scalar> OriginQueryWorkspace<Scalar, Dim>::solve(
    const OriginQueryOptions<Scalar>& options) {
  OriginQueryResult<Scalar> res;
  const int d = engine_.dim();
  const int n = engine_.num_points();
  res.normal.setZero(d);
  if (n == 0) return res;
  const Real tol = detail::hull_distance_tolerance(static_cast<Real>(options.absolute_tolerance),
                                                   static_cast<Real>(options.relative_tolerance),
                                                   engine_.radius(), engine_.max_abs(), d);
  res.tolerance = static_cast<Scalar>(tol);
  const int rank = engine_.compute_rank(tol);
  res.affine_rank = rank;
  if (rank < d) {
    res.status = OriginStatus::kLowerDimensional;
    res.margin_upper = 0;
    return res;
  }
  const long budget = options.max_facets > 0 ? options.max_facets : (1L << 20);
  engine_.init_simplex(engine_.pivots(), tol, budget);
  const Real thr = static_cast<Real>(options.threshold);
  const Real rel_acc = static_cast<Real>(options.relative_accuracy);
  upper_ = std::numeric_limits<Real>::infinity();
  for (int i = 0; i < d; ++i) upper_n_[i] = 0;
  Real stuck = std::numeric_limits<Real>::infinity();  // min lower bound of set-aside facets
  OriginQueryStop stop = OriginQueryStop::kStalled;
  bool confirmed = false;
  Real lower = -std::numeric_limits<Real>::infinity();
  Real confirmed_value = 0;
  while (true) {
    Real next = 0;
    const int f = engine_.nearest(&next);
    if (f < 0) break;  // every facet set aside
    const Real bf = engine_.facet(f).b;
    engine_.take(f);
    ++res.iterations;
    int best = 0;
    const Real s = support(engine_.facet(f).n, &best);
    set_upper(s, engine_.facet(f).n);
    if (options.early_exit) {
      const Real lo = std::min(stuck, bf);
      if (lo > 0 && lo > thr) {
        lower = lo;
        stop = OriginQueryStop::kEarlyExit;
        break;
      }
      if (upper_ <= thr) {
        lower = std::min(stuck, bf);
        stop = OriginQueryStop::kEarlyExit;
        break;
      }
    }
    bool confirm = s <= bf + tol;
    Real lower_f = bf;
    int insert_point = confirm ? -1 : best;
    if (!confirm && engine_.used(best)) {
      // The support point is already a vertex: f's double-precision plane is off (sliver
      // facet) or P is not convex there. Recompute the plane in long double.
      const Refined r = refine(f, tol);
      set_upper(r.support, r.n);
      lower_f = std::max(bf, r.lower);
      confirm = r.support <= r.lower + tol;
      insert_point = confirm ? -1 : r.best_unused;
      if (insert_point >= 0 && !(engine_.distance(f, engine_.point(insert_point)) > tol))
        insert_point = -1;  // the double plane must see the point for the insertion
    }
    if (confirm) {
      const Refined r = refine(f, tol);
      set_upper(r.support, r.n);
      lower_f = std::max(lower_f, r.lower);
      lower = std::min({stuck, lower_f, next});
      confirmed = true;
      confirmed_value = r.support;
      for (int i = 0; i < d; ++i) confirmed_n_[i] = r.n[i];
      stop = OriginQueryStop::kConverged;
      break;
    }
    if (insert_point < 0) {
      stuck = std::min(stuck, lower_f);  // set f aside; its bound stays in `lower`
      continue;
    }
    const detail::OqInsert ins = engine_.insert(insert_point, f);
    if (ins == detail::OqInsert::kOk) {
      ++res.num_inserted;
    } else if (ins == detail::OqInsert::kBudget) {
      lower = std::min({stuck, bf, next});
      stop = OriginQueryStop::kBudget;
      break;
    } else {
      stuck = std::min(stuck, lower_f);
    }
  }
  if (stop == OriginQueryStop::kStalled) lower = stuck;  // heap exhausted
  res.stop = stop;
  res.num_simplices = engine_.num_alive();
  res.num_facets_created = engine_.created();
  const bool inside_partial = lower > 0;
  res.margin_lower =
      inside_partial ? static_cast<Scalar>(lower) : -std::numeric_limits<Scalar>::infinity();
  res.margin_upper = static_cast<Scalar>(upper_);
  for (int i = 0; i < d; ++i) res.normal(i) = static_cast<Scalar>(upper_n_[i]);
  if (stop == OriginQueryStop::kEarlyExit) {
    res.early_exit = true;
    if (inside_partial) {
      res.status = lower > tol ? OriginStatus::kInside : OriginStatus::kBoundary;
    } else {
      res.status = upper_ < -tol   ? OriginStatus::kOutside
                   : upper_ <= tol ? OriginStatus::kBoundary
                                   : OriginStatus::kUndecided;  // margin <= threshold only
    }
    return res;
  }
  if (inside_partial) {
    const Real acc = std::max(tol, rel_acc * std::abs(upper_));
    res.exact = upper_ - lower <= acc;
    if (res.exact || lower > tol) {
      res.status = lower > tol ? OriginStatus::kInside : OriginStatus::kBoundary;
    } else {
      res.status = upper_ <= tol ? OriginStatus::kBoundary : OriginStatus::kUndecided;
    }
    return res;
  }
  // The origin is not inside the partial hull (its bound is unknown).
  if (confirmed) {
    // The confirmed facet supports every point: a facet of the hull, offset confirmed_value.
    res.margin_upper = static_cast<Scalar>(confirmed_value);
    for (int i = 0; i < d; ++i) res.normal(i) = static_cast<Scalar>(confirmed_n_[i]);
    if (confirmed_value < -tol) {
      res.status = OriginStatus::kOutside;
    } else {
      res.status = OriginStatus::kBoundary;
      if (lower > -tol) {
        const Real lo = std::min(lower, confirmed_value);
        res.margin_lower = static_cast<Scalar>(lo);
        res.exact = confirmed_value - lo <= std::max(tol, rel_acc * std::abs(confirmed_value));
      }
    }
    return res;
  }
  // Stopped without a confirmed facet: a support value below 0 still separates the origin.
  res.status = upper_ < -tol ? OriginStatus::kOutside : OriginStatus::kUndecided;
  return res;
}

/// Classifies the origin against conv(points) (Dim × N, one point per column) and bounds or
/// computes the signed margin ε = min_f b_f of the full hull without building all of it.
/// @return status, margin bounds (meeting, `exact`, when the nearest facet was confirmed), and
///         why the query stopped.
/// @throws std::invalid_argument if points.rows() != Dim (outside 2..8 for Eigen::Dynamic), if
///         a coordinate is NaN or infinite, or if an option is negative / not finite.
template <typename Scalar, int Dim, typename Derived>
[[nodiscard]] OriginQueryResult<Scalar> origin_query(
    const Eigen::MatrixBase<Derived>& points, const OriginQueryOptions<Scalar>& options = {}) {
  OriginQueryWorkspace<Scalar, Dim> ws;
  return ws.run(points, options, "graspkit::origin_query");
}

}  // namespace graspkit
