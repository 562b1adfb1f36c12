#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iterator>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "graspkit/core/error.hpp"
#include "graspkit/geometry/detail/hull_input.hpp"
#include "graspkit/geometry/detail/hull_linalg.hpp"
#include "graspkit/geometry/detail/quickhull_engine.hpp"
#include "graspkit/geometry/detail/size_order.hpp"
#include "graspkit/geometry/detail/small_lp.hpp"
#include "graspkit/geometry/detail/spatial_order.hpp"

/// @file
/// d-dimensional convex hull by Quickhull (Barber, Dobkin & Huhdanpaa 1996) with thick facets,
/// coplanar-facet replacement, a manifold check of every horizon and a final merge of coplanar
/// simplices into the true (possibly non-simplicial) facets, whose planes are refit in long
/// double over all their vertices; fragments of a true facet that the coplanar merge cannot
/// reach (folds, sliver-cut pieces) are merged into it. Degenerate input (too few points, affine
/// rank < Dim, duplicates) is a status, never an exception. See docs/quickhull.md.

namespace graspkit {

/// Outcome of a hull computation.
enum class HullStatus {
  kOk,                ///< full-dimensional hull (affine_rank() == dimension())
  kLowerDimensional,  ///< at least Dim+1 points but affine rank < Dim; see subspace_hull()
  kTooFewPoints,      ///< fewer than Dim+1 points (so affine rank < Dim); see subspace_hull()
  kEmpty              ///< no points at all
};

/// Options of quickhull() and QuickhullWorkspace::compute().
///
/// The distance tolerance is
///   tol = absolute_tolerance                                  if absolute_tolerance > 0,
///   tol = relative_tolerance · R + 8·Dim·eps(double)·max|x_ij| otherwise,
/// with R the half-diagonal of the points' bounding box. A point is outside a facet when its
/// distance exceeds tol; points within tol of the affine span of others do not raise the rank;
/// adjacent simplices whose opposite vertices lie within tol of each other's plane are merged.
/// In 3-D the simplicial hull is built with exact orientation signs and tol only decides the
/// rank and the merge (docs/quickhull.md, "Exact 3-D construction").
template <typename Scalar = double>
struct QuickhullOptions {
  /// Relative distance tolerance (times the bounding-box half-diagonal R). Must be >= 0.
  Scalar relative_tolerance = Scalar(64) * std::numeric_limits<Scalar>::epsilon();
  /// Absolute distance tolerance in the points' units; used instead when > 0.
  Scalar absolute_tolerance = 0;
  /// Merge coplanar simplices into true facets (true) or report the simplicial facets (false).
  bool merge_coplanar = true;
  /// Build subspace_hull() for lower-dimensional input.
  bool compute_subspace_hull = true;
  /// In 4-D and up, build the simplicial hull with exact orientation signs from the start
  /// (docs/quickhull.md, "Exact construction in d dimensions") instead of only where the
  /// tolerance-based build leaves points outside or collapses. Exact on any input, and slower
  /// on near-degenerate sets (grasp wrench sets), whose exact triangulation has many more
  /// simplices. 3-D hulls are always exact; 2-D hulls never need it.
  bool exact_construction = false;
  /// Report the exact facets of the hull of the input points (docs/quickhull.md, "Exact
  /// facets"): the simplicial hull is built with exact orientation signs (as with
  /// exact_construction, and in 2-D too), simplices are merged only where they are exactly
  /// coplanar, and a facet's vertices are the points on its hyperplane that are vertices of
  /// the exact hull. The structure (facets, vertex lists, adjacency) is then that of the
  /// exact polytope, which the tolerance-based merge cannot guarantee on near-degenerate
  /// input; facets that are coplanar only within tol stay apart. The tolerance still decides
  /// the affine rank (input flat within tol is kLowerDimensional); the subspace hull is built
  /// the same way from the projected (rounded) coordinates. merge_coplanar is ignored. Should
  /// the exact construction return false (exact signs rule it out), the tolerance-merged hull
  /// is returned. About 1.6-1.9x the cost of exact_construction on grasp wrench sets.
  bool exact_facets = false;
  /// 3-D inputs of at least this many points are stored in Morton (Z-)order of their
  /// coordinates before the build (docs/quickhull.md, "Point order of large 3-D inputs"), so
  /// that the points of one facet's outside set lie close in memory; indices in the result
  /// still refer to the input's columns. It changes no hull of points in general position
  /// (the same facets, vertices and volume); where several triangulations of a facet are
  /// possible (coplanar points) the simplices may differ, as they may for reordered input.
  /// Hulls of 10^5 random points take 5 % (sphere) to 17 % (noisy cube surface) less time;
  /// the workspace needs 12 more bytes per point. Must be >= 0; 0 orders every 3-D input, a
  /// value above N keeps the input order.
  int spatial_order_min_points = 10000;
};

template <typename Scalar, int Dim>
class QuickhullWorkspace;
template <typename Scalar, int Dim>
class ConvexHull;

/// Convex hull of `points` (Dim × N, one point per column) by Quickhull.
/// @return the hull; degenerate input gives a status (see HullStatus), never an exception.
/// @throws std::invalid_argument if points.rows() != Dim (or outside 1..8 for Eigen::Dynamic),
///         if a coordinate is NaN or infinite, or if a tolerance option is negative/not finite.
template <typename Scalar, int Dim, typename Derived>
[[nodiscard]] ConvexHull<Scalar, Dim> quickhull(const Eigen::MatrixBase<Derived>& points,
                                                const QuickhullOptions<Scalar>& options = {});

/// Immutable convex hull of a Dim × N point set (one point per column).
///
/// Facet f is the half-space n_fᵀx ≤ b_f with unit normal n_f = normals().col(f) and offset
/// b_f = offsets()(f); every input point satisfies n_fᵀx ≤ b_f + tolerance(). Facets are the
/// true facets: coplanar simplices are merged, so a facet may have more than Dim vertices.
/// Indices refer to the columns of the input matrix.
///
/// For lower-dimensional input (status kLowerDimensional / kTooFewPoints) there are no facets;
/// affine_basis() (Dim × r, orthonormal) and affine_origin() describe the affine hull
/// {origin + B·y}, subspace_hull() is the hull of the projected points y = Bᵀ(x − origin) in
/// dimension r = affine_rank() (its indices also refer to the original input) and vertices()
/// are its vertices.
template <typename Scalar, int Dim>
class ConvexHull {
  static_assert(std::is_same<Scalar, float>::value || std::is_same<Scalar, double>::value,
                "graspkit::ConvexHull: Scalar must be float or double");
  static_assert(Dim == Eigen::Dynamic || (Dim >= 1 && Dim <= detail::kHullMaxDim),
                "graspkit::ConvexHull: Dim must be 1..8 or Eigen::Dynamic");

 public:
  using NormalMatrix = Eigen::Matrix<Scalar, Dim, Eigen::Dynamic>;
  using OffsetVector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  using PointVector = Eigen::Matrix<Scalar, Dim, 1>;
  using SubspaceHull = ConvexHull<Scalar, Eigen::Dynamic>;

  /// An empty hull (status kEmpty).
  ConvexHull() = default;

  /// kOk for a full-dimensional hull, otherwise the degeneracy.
  [[nodiscard]] HullStatus status() const noexcept { return status_; }
  /// Ambient dimension (the run-time value for Eigen::Dynamic).
  [[nodiscard]] int dimension() const noexcept { return dim_; }
  /// Rank of the input's affine hull: dimension() when kOk, -1 for no points.
  [[nodiscard]] int affine_rank() const noexcept { return rank_; }
  /// Unit facet normals, Dim × F (outward).
  [[nodiscard]] const NormalMatrix& normals() const noexcept { return normals_; }
  /// Facet offsets b (F entries): n_fᵀx ≤ b_f.
  [[nodiscard]] const OffsetVector& offsets() const noexcept { return offsets_; }
  /// Hull vertex indices into the input, sorted ascending (extreme points only).
  [[nodiscard]] const std::vector<int>& vertices() const noexcept { return vertices_; }
  /// Per facet, its sorted vertex indices (≥ Dim of them).
  [[nodiscard]] const std::vector<std::vector<int>>& facet_vertices() const noexcept {
    return facet_vertices_;
  }
  /// Per facet, the sorted ids of the facets sharing a ridge with it; symmetric, without
  /// self-loops. Default merge: neighbours are not coplanar within tol/2, and each ridge of a
  /// facet lies in exactly one neighbour unless the input has features within ~100 tol of
  /// degeneracy. exact_facets: neighbours are not exactly coplanar, and each ridge lies in
  /// exactly one neighbour always (docs/quickhull.md, "Structure guarantees").
  [[nodiscard]] const std::vector<std::vector<int>>& facet_neighbors() const noexcept {
    return facet_neighbors_;
  }
  /// Dim-volume of the hull (0 unless kOk; length for Dim = 1).
  [[nodiscard]] Scalar volume() const noexcept { return volume_; }
  /// The absolute distance tolerance that was used (see QuickhullOptions).
  [[nodiscard]] Scalar tolerance() const noexcept { return tol_; }
  /// Number of facets F.
  [[nodiscard]] int num_facets() const noexcept { return static_cast<int>(offsets_.size()); }
  /// Number of simplices of the triangulated boundary before the coplanar merge.
  [[nodiscard]] int num_simplices() const noexcept { return num_simplices_; }
  /// min_f b_f: the signed distance from the origin to the boundary when the origin is inside
  /// (the Ferrari–Canny ε of a wrench hull); +inf when there are no facets.
  [[nodiscard]] Scalar min_offset() const noexcept {
    return offsets_.size() ? offsets_.minCoeff() : std::numeric_limits<Scalar>::infinity();
  }
  /// Orthonormal basis (Dim × affine_rank()) of the affine hull's directions; the identity
  /// when kOk, empty for kEmpty.
  [[nodiscard]] const NormalMatrix& affine_basis() const noexcept { return basis_; }
  /// A point of the affine hull (an input point); zero for kOk and kEmpty.
  [[nodiscard]] const PointVector& affine_origin() const noexcept { return origin_; }
  /// Hull of the points projected onto the affine hull (dimension affine_rank() ≥ 1), with
  /// indices into the original input; nullptr when kOk, kEmpty, affine rank 0 or disabled.
  [[nodiscard]] const SubspaceHull* subspace_hull() const noexcept { return subspace_.get(); }

 private:
  template <typename S, int D>
  friend class QuickhullWorkspace;

  HullStatus status_ = HullStatus::kEmpty;
  int dim_ = Dim == Eigen::Dynamic ? 0 : Dim;
  int rank_ = -1;
  int num_simplices_ = 0;
  NormalMatrix normals_;
  OffsetVector offsets_;
  std::vector<int> vertices_;
  std::vector<std::vector<int>> facet_vertices_;
  std::vector<std::vector<int>> facet_neighbors_;
  Scalar volume_ = 0;
  Scalar tol_ = 0;
  NormalMatrix basis_;
  PointVector origin_;
  std::shared_ptr<SubspaceHull> subspace_;
};

/// Reusable Quickhull state: repeated compute() calls reuse every internal buffer and the
/// hull's per-facet lists. Once they have grown to the largest input, compute() calls no
/// operator new, and Eigen allocates only the normals and offsets arrays when the facet count
/// differs from the previous hull's (plus a few small arrays, independent of N, when the input
/// switches between full-dimensional and flat; docs/quickhull.md). Not thread-safe; use one
/// workspace per thread.
template <typename Scalar, int Dim>
class QuickhullWorkspace {
 public:
  using Hull = ConvexHull<Scalar, Dim>;

  QuickhullWorkspace();
  ~QuickhullWorkspace();
  QuickhullWorkspace(const QuickhullWorkspace&) = delete;
  QuickhullWorkspace& operator=(const QuickhullWorkspace&) = delete;
  QuickhullWorkspace(QuickhullWorkspace&&) = default;
  QuickhullWorkspace& operator=(QuickhullWorkspace&&) = default;

  /// Computes the hull of `points` (Dim × N, one point per column).
  /// @return the hull, owned by the workspace and valid until the next compute().
  /// @throws std::invalid_argument if points.rows() != Dim (or is outside 1..8 for
  ///         Eigen::Dynamic), if a coordinate is NaN or infinite, or if a tolerance option is
  ///         negative or not finite.
  template <typename Derived>
  const Hull& compute(const Eigen::MatrixBase<Derived>& points,
                      const QuickhullOptions<Scalar>& options = {}) {
    static constexpr const char* kFn = "graspkit::QuickhullWorkspace::compute";
    validate(points, options, kFn);
    load_and_run(points, options);
    return hull_;
  }

  /// The hull of the last compute().
  [[nodiscard]] const Hull& hull() const noexcept { return hull_; }

  /// Moves the last hull out of the workspace.
  [[nodiscard]] Hull take_hull() { return std::move(hull_); }

  /// Number of input points the last compute() left more than tol outside its simplicial hull:
  /// points that no insertion attempt could add, or vertices at which the surface stayed reflex,
  /// after the bounded repair pass and, when tol is coarser than the double-precision default,
  /// the rebuild at that default (docs/quickhull.md step 4); or, if larger, the number of input
  /// points more than 2 tol beyond the hull vertices' reach along a coordinate direction (a
  /// collapsed build, bug B8). 0 on every grasp test set (double, float, float-rounded, coarse
  /// user tolerances); > 0 on some noisy 3-D cube surfaces (docs/known_hull_bugs.md, B8). Such
  /// points may lie outside by more than tol; callers may re-run with the columns in another
  /// order.
  [[nodiscard]] int num_skipped_points() const noexcept { return skipped_; }

  /// Number of simplices the construction of the last compute() created: those of its
  /// full-dimensional build (the initial simplex and every rebuild included), or of its
  /// subspace hull for a lower-dimensional input. A deterministic measure of the build's
  /// work, independent of the machine.
  /// About 6 per point inserted on 3-D inputs in general position (6.1 per point on a
  /// sphere, where every point is a vertex); tests use it to guard against quadratic
  /// insertion orders (docs/quickhull.md, "Insertion order").
  [[nodiscard]] long num_simplices_created() const noexcept {
    return engine_.facets_created() + subspace_created_;
  }

 private:
  template <typename S, int D>
  friend class QuickhullWorkspace;
  template <typename S, int D, typename Derived>
  friend ConvexHull<S, D> quickhull(const Eigen::MatrixBase<Derived>&, const QuickhullOptions<S>&);
  using Engine = detail::QuickhullEngine<Dim>;
  using Real = double;

  template <typename Derived>
  static void validate(const Eigen::MatrixBase<Derived>& points,
                       const QuickhullOptions<Scalar>& options, const char* fn) {
    detail::validate_hull_points<Dim>(points, 1, fn);
    detail::validate_hull_tolerances(options.relative_tolerance, options.absolute_tolerance, fn);
    detail::require(options.spatial_order_min_points >= 0, fn,
                    "options.spatial_order_min_points must be >= 0, got ",
                    options.spatial_order_min_points);
  }

  /// Loads `points` into the engine (in Morton order when 3-D with at least
  /// options.spatial_order_min_points of them) and computes hull_, its indices referring to
  /// the columns of `points`.
  template <typename Derived>
  void load_and_run(const Eigen::MatrixBase<Derived>& points,
                    const QuickhullOptions<Scalar>& options) {
    engine_.load(points);
    const bool ordered =
        engine_.dim() == 3 && engine_.num_points() >= options.spatial_order_min_points;
    if (ordered) order_points_spatially(points);
    run_normalized(options);
    if (ordered) restore_input_indices(hull_);
  }

  /// Permutes the engine's 3-D points into Morton order; order_[i] is the input column of
  /// engine point i. The loaded points give the order, and are then loaded again from
  /// `points` in that order (as load() converts them): a copy of the loaded points would
  /// double their memory, which on a cold workspace costs more in page faults than the order
  /// saves (10^6 points: 24 MB); permuting them in place, cycle by cycle, made the warm 10^6
  /// ball and cube hulls 20-25 % slower than this gather.
  template <typename Derived>
  void order_points_spatially(const Eigen::MatrixBase<Derived>& points) {
    const int n = engine_.num_points();
    Real* x = engine_.raw_points();
    detail::morton_order3(x, n, order_, order_buffers_);
    for (int i = 0; i < n; ++i) {
      const int from = order_[static_cast<std::size_t>(i)];
      for (int a = 0; a < 3; ++a)
        x[3 * static_cast<std::size_t>(i) + static_cast<std::size_t>(a)] =
            static_cast<Real>(points(a, from));
    }
  }

  /// Maps the point indices of h (and of its subspace hull) from engine order back to the
  /// input's columns, keeping every list sorted.
  /// O(N + total list length · log): the vertex list by a pass over marks (a sort of 10^5
  /// vertices took 7 % of the sphere's hull), the facet lists by insertion (most have 3
  /// entries), or by std::sort when longer (insertion is quadratic in a list's length).
  /// The marks reuse the order's scratch buffer, so a cold workspace touches no more memory.
  template <typename S, int D>
  void restore_input_indices(ConvexHull<S, D>& h) {
    std::vector<std::uint32_t>& marks = order_buffers_.sorted_keys;
    marks.assign(order_.size(), 0);
    for (const int v : h.vertices_) marks[static_cast<std::size_t>(order_[v])] = 1;
    h.vertices_.clear();
    for (std::size_t j = 0; j < marks.size(); ++j)
      if (marks[j]) h.vertices_.push_back(static_cast<int>(j));
    for (std::vector<int>& list : h.facet_vertices_) {
      if (list.size() > 16) {  // a merged facet (a cylinder's cap lists every rim point)
        for (int& v : list) v = order_[static_cast<std::size_t>(v)];
        std::sort(list.begin(), list.end());
        continue;
      }
      for (std::size_t i = 0; i < list.size(); ++i) {
        const int v = order_[static_cast<std::size_t>(list[i])];
        std::size_t k = i;
        for (; k > 0 && list[k - 1] > v; --k) list[k] = list[k - 1];
        list[k] = v;
      }
    }
    if (h.subspace_) restore_input_indices(*h.subspace_);
  }

  void reset_hull(HullStatus status, int d, int rank, Real tol) {
    hull_.status_ = status;
    hull_.dim_ = d;
    hull_.rank_ = rank;
    hull_.num_simplices_ = 0;
    // A kOk hull gets its facets from extract() or run_1d(), which resize these only to a new
    // facet count; so a warmed-up workspace does not allocate for them.
    if (status != HullStatus::kOk) {
      hull_.normals_.resize(d, 0);
      hull_.offsets_.resize(0);
      resize_lists(hull_.facet_vertices_, 0, spare_vertex_lists_);
      resize_lists(hull_.facet_neighbors_, 0, spare_neighbor_lists_);
    }
    hull_.vertices_.clear();
    hull_.volume_ = 0;
    hull_.tol_ = static_cast<Scalar>(tol);
    hull_.origin_.setZero(d);
    if (status == HullStatus::kOk) {
      hull_.basis_.setIdentity(d, d);
    } else {
      hull_.basis_.resize(d, std::max(rank, 0));
    }
    if (status == HullStatus::kOk || status == HullStatus::kEmpty) release_subspace();
  }

  /// Drops the hull's subspace hull, keeping it for reuse when nobody else holds it.
  void release_subspace() {
    if (hull_.subspace_ && hull_.subspace_.use_count() == 1) spare_subspace_ = hull_.subspace_;
    hull_.subspace_.reset();
  }

  /// Resizes a per-facet list of index lists to `n` without freeing: lists beyond `n` go to
  /// a pool of the workspace with their capacity, and new ones come from it, so a warmed-up
  /// workspace fills its hull's facet_vertices() and facet_neighbors() without allocating.
  /// The pool is last in, first out, so list i gets its own buffer back (one pool per list of
  /// lists).
  static void resize_lists(std::vector<std::vector<int>>& lists, std::size_t n,
                           std::vector<std::vector<int>>& pool) {
    while (lists.size() > n) {
      pool.push_back(std::move(lists.back()));
      lists.pop_back();
    }
    while (lists.size() < n) {
      if (pool.empty()) {
        lists.emplace_back();
      } else {
        lists.push_back(std::move(pool.back()));
        pool.pop_back();
      }
      lists.back().clear();
    }
  }

  /// dst = src for two index-list lists, reusing dst's (and the pool's) capacity.
  static void assign_lists(std::vector<std::vector<int>>& dst,
                           const std::vector<std::vector<int>>& src,
                           std::vector<std::vector<int>>& pool) {
    resize_lists(dst, src.size(), pool);
    for (std::size_t i = 0; i < src.size(); ++i) dst[i].assign(src[i].begin(), src[i].end());
  }

  /// Support check of the result, O(n·d): along each of the 2d coordinate directions the hull
  /// vertices must reach as far as the input does. Returns the largest number of input points
  /// more than 2 tol beyond the vertices' support in one direction (0 for a true hull). It
  /// turns a build that collapsed while its planes still contain every point (bug B8,
  /// docs/known_hull_bugs.md) into a reported failure (num_skipped_points()) instead of a
  /// silent one.
  int beyond_vertex_support(Real tol) const { return support_shortfall(hull_.vertices_, tol); }

  /// The largest number of input points more than 2 tol beyond the reach of `vertices` along
  /// one of the 2d coordinate directions.
  int support_shortfall(const std::vector<int>& vertices, Real tol) const {
    const int d = engine_.dim();
    const int n = engine_.num_points();
    int worst = 0;
    for (int i = 0; i < d; ++i)
      for (const Real s : {Real(1), Real(-1)}) {
        Real reach = -std::numeric_limits<Real>::infinity();
        for (const int v : vertices) reach = std::max(reach, s * engine_.point(v)[i]);
        int beyond = 0;
        for (int j = 0; j < n; ++j) beyond += s * engine_.point(j)[i] > reach + 2 * tol ? 1 : 0;
        worst = std::max(worst, beyond);
      }
    return worst;
  }

  /// The tolerance-based simplicial build at tol; returns the number of points it left more
  /// than tol outside. Fallback (docs/quickhull.md, step 4): with a tolerance far above the
  /// double arithmetic of the engine (float input, or a large user tolerance) an insertion can
  /// see a facet as both visible and coplanar and leave points outside that no repair can add
  /// (bug B5). The simplicial hull is then rebuilt at the double-precision tolerance (the
  /// default of a double hull, initial simplex included), which the engine's arithmetic
  /// resolves; extract() still merges and reports with `tol`. Kept if it leaves fewer points
  /// more than tol outside, else the first build is redone.
  /// With `stop_before_merging` (4-D and up, where the exact construction takes over) the
  /// build gives up at the first insertion that needs merging, and is not retried.
  int tolerance_build(Real tol, Real radius, Real maxabs, int d, bool stop_before_merging) {
    engine_.set_stop_before_merging(stop_before_merging);
    int skipped = engine_.build(tol);
    if (skipped == 0 || engine_.exhausted()) return skipped;
    const Real fine = detail::hull_distance_tolerance(
        0, Real(64) * std::numeric_limits<Real>::epsilon(), radius, maxabs, d);
    if (fine < tol && engine_.compute_rank(fine) == d) {
      engine_.build(fine);
      const int again = engine_.count_outside(tol);  // skipped at the promised tolerance
      if (again < skipped) {
        skipped = again;
      } else {
        engine_.compute_rank(tol);
        skipped = engine_.build(tol);
      }
    }
    return skipped;
  }

  /// beyond_vertex_support() over the vertices of the engine's simplicial hull (before
  /// extract()): nonzero when the build collapsed (bug B10).
  int simplicial_support_shortfall(Real tol) {
    int facets = 0;
    const int stamp = engine_.stamp_vertices(&facets);
    scratch_vertices_.clear();
    for (int v = 0; v < engine_.num_points(); ++v)
      if (engine_.vertex_stamp(v) == stamp) scratch_vertices_.push_back(v);
    return support_shortfall(scratch_vertices_, tol);
  }

  /// Runs on the loaded engine; forced_tol > 0 overrides the options' tolerance.
  void run(const QuickhullOptions<Scalar>& options, Real forced_tol);

  /// run() on the loaded points scaled by the power of two 2^k that brings their largest
  /// |coordinate| into [1, 2), when it lies outside [2^-60, 2^60) (detail::normalizing_exponent;
  /// docs/quickhull.md, "Scale"); the hull is then scaled back by 2^-k. Scaling by a power of
  /// two is exact, so the hull of 2^j·P is that of P with offsets, tolerance, origin and volume
  /// scaled, for every j whose 2^j·P is representable: no squared norm, tolerance or d-fold
  /// predicate product overflows or underflows.
  void run_normalized(const QuickhullOptions<Scalar>& options) {
    const std::size_t size = static_cast<std::size_t>(engine_.dim()) * engine_.num_points();
    Real* x = engine_.raw_points();
    const int k = detail::normalizing_exponent(detail::max_abs_entry(x, size));
    if (k == 0) {
      run(options, -1);
      return;
    }
    detail::scale_by_power_of_two(x, size, k);
    const Real absolute = static_cast<Real>(options.absolute_tolerance);
    run(options, absolute > 0 ? std::ldexp(absolute, k) : Real(-1));
    scale_hull(hull_, -k);
  }

  /// Scales hull h (of points scaled by 2^-e) back by 2^e: offsets, tolerance, affine origin,
  /// volume (by 2^(e·dimension)) and the subspace hull. Normals, basis and indices are
  /// invariant.
  template <typename S, int D>
  static void scale_hull(ConvexHull<S, D>& h, int e) {
    detail::scale_by_power_of_two(h.offsets_.data(), static_cast<std::size_t>(h.offsets_.size()),
                                  e);
    detail::scale_by_power_of_two(h.origin_.data(), static_cast<std::size_t>(h.origin_.size()), e);
    h.tol_ = std::ldexp(h.tol_, e);
    h.volume_ = std::ldexp(h.volume_, e * h.dim_);
    if (h.subspace_) scale_hull(*h.subspace_, e);
  }

  void run_1d(Real tol) {
    if constexpr (Dim != 1 && Dim != Eigen::Dynamic) {
      (void)tol;
    } else {
      run_1d_impl(tol);
    }
  }

  template <int D = Dim>
  void run_1d_impl(Real tol) {
    const int n = engine_.num_points();
    int lo = 0, hi = 0;
    for (int j = 1; j < n; ++j) {
      if (engine_.point(j)[0] < engine_.point(lo)[0]) lo = j;
      if (engine_.point(j)[0] > engine_.point(hi)[0]) hi = j;
    }
    const Real xlo = engine_.point(lo)[0], xhi = engine_.point(hi)[0];
    if (!(xhi - xlo > tol)) {
      reset_hull(n < 2 ? HullStatus::kTooFewPoints : HullStatus::kLowerDimensional, 1, 0, tol);
      hull_.origin_(0) = static_cast<Scalar>(xlo);
      hull_.vertices_.push_back(lo);
      return;
    }
    reset_hull(HullStatus::kOk, 1, 1, tol);
    hull_.normals_.resize(1, 2);
    hull_.normals_(0, 0) = Scalar(1);
    hull_.normals_(0, 1) = Scalar(-1);
    hull_.offsets_.resize(2);
    hull_.offsets_(0) = static_cast<Scalar>(xhi);
    hull_.offsets_(1) = static_cast<Scalar>(-xlo);
    resize_lists(hull_.facet_vertices_, 2, spare_vertex_lists_);
    hull_.facet_vertices_[0].assign(1, hi);
    hull_.facet_vertices_[1].assign(1, lo);
    resize_lists(hull_.facet_neighbors_, 2, spare_neighbor_lists_);
    hull_.facet_neighbors_[0].assign(1, 1);
    hull_.facet_neighbors_[1].assign(1, 0);
    hull_.vertices_ = {std::min(lo, hi), std::max(lo, hi)};
    hull_.volume_ = static_cast<Scalar>(xhi - xlo);
    hull_.num_simplices_ = 2;
  }

  int find(int a) {
    while (parent_[a] != a) {
      parent_[a] = parent_[parent_[a]];
      a = parent_[a];
    }
    return a;
  }

  /// Step 6's repair passes (steps 2-6 redone after a join) at most; a join can make its
  /// neighbours joinable, and noisy 5-D exact builds took up to 7 (session 17).
  static constexpr int kMaxRepairPasses = 8;

  /// Turns the engine's simplices into true facets.
  /// Steps 1-8 (extract_once()). Where the tests of bug B26 (the centred span test, the
  /// sliver round of step 6) changed a decision, every listed vertex is checked against its
  /// facet's plane; if one lies more than tol off, the extraction is redone without them.
  /// (On unseen grids a later join could make a vertex that such a join left off a plane
  /// extreme; the rules before B26 never listed one, and this keeps that promise.)
  void extract(const QuickhullOptions<Scalar>& options, Real tol) {
    sliver_rules_ = true;
    sliver_rules_used_ = false;
    extract_once(options, tol);
    if (sliver_rules_used_ && !listed_vertices_on_planes(tol)) {
      sliver_rules_ = false;
      extract_once(options, tol);
      sliver_rules_ = true;
    }
  }

  /// Whether every listed vertex of every facet lies within tol of its plane (long double).
  bool listed_vertices_on_planes(Real tol) const {
    const int d = engine_.dim();
    const int nf = static_cast<int>(hull_.facet_vertices_.size());
    for (int g = 0; g < nf; ++g)
      for (const int v : hull_.facet_vertices_[static_cast<std::size_t>(g)])
        if (!(std::abs(group_plane_distance(v, g, d)) <= static_cast<long double>(tol)))
          return false;
    return true;
  }

  void extract_once(const QuickhullOptions<Scalar>& options, Real tol) {
    using LD = long double;
    const int d = engine_.dim();
    const int n = engine_.num_points();
    const int cap = engine_.facet_capacity();
    loc_.assign(static_cast<std::size_t>(cap), -1);
    simp_.clear();
    for (int f = 0; f < cap; ++f)
      if (engine_.alive(f)) {
        loc_[f] = static_cast<int>(simp_.size());
        simp_.push_back(f);
      }
    const int s = static_cast<int>(simp_.size());
    hull_.num_simplices_ = s;
    parent_.resize(static_cast<std::size_t>(s));
    for (int a = 0; a < s; ++a) parent_[a] = a;
    fold_.assign(static_cast<std::size_t>(s), 0);
    off_plane_.assign(static_cast<std::size_t>(n), 0);
    split_.assign(static_cast<std::size_t>(s), 0);
    orient_.assign(static_cast<std::size_t>(s), 2);  // 2: not computed yet
    fit_.assign(static_cast<std::size_t>(s), 0);
    tried_.clear();
    // 1. merge coplanar neighbours: region growing bounded by seed planes (an exact 3-D hull
    //    and d >= 4), or the pairwise merge of coplanar neighbours (2-D)
    const bool exact = engine_.exact();
    // exact facets: only exactly coplanar simplices are joined (docs/quickhull.md, "Exact
    // facets"); the options ask for it and the simplicial hull is exact
    const bool exact_facets = options.exact_facets && exact;
    const bool seeded = !exact_facets && options.merge_coplanar && (exact || d >= 4);
    if (seeded) group_by_seed_planes(d, tol, exact);
    if (exact_facets) {
      // exactly coplanar: the opposite vertex lies on the other's hyperplane (exact sign 0).
      // A facet of the exact polytope is triangulated by simplices connected through ridges
      // inside it, so the groups are the exact facets.
      join_adjacent_simplices(d, [&](int f, int, int g, int l) {
        return engine_.orient_facet(f, engine_.point(engine_.fverts(g)[l])) == 0;
      });
    } else if (options.merge_coplanar && !seeded) {
      join_adjacent_simplices(d, [&](int f, int k, int g, int l) {
        const Real da = engine_.distance(g, engine_.point(engine_.fverts(f)[k]));
        const Real db = engine_.distance(f, engine_.point(engine_.fverts(g)[l]));
        if (std::abs(da) <= tol && std::abs(db) <= tol) return true;
        // nearly parallel planes, or one vertex within tol of the other's plane (a short
        // simplex next to a long one: the short one's plane is the ill-determined one):
        // decide on the d+1 points with a well-conditioned plane
        Real cosang = 0;
        for (int i = 0; i < d; ++i) cosang += engine_.fnormal(f)[i] * engine_.fnormal(g)[i];
        return (cosang > 1 - 1e-6 || std::min(std::abs(da), std::abs(db)) <= tol) &&
               pair_coplanar(f, k, g, l, d, tol);
      });
    }
    const Real* c = engine_.interior();
    Real maxabs = 0, radius = 0;
    engine_.extent(&maxabs, &radius);
    // incident normals differing by less than ~8 tol / R are indistinguishable
    const Real span_tol =
        std::min(Real(1e-6), std::max(Real(1e-13), 8 * tol / std::max(radius, tol)));
    // A facet's vertices must span a (d-1)-flat by more than this (facet_spans): tol with
    // the allowance a containment test at tol gives for rounding (1 % and 8 eps of Scalar at
    // the input's scale, that of the hull checker), so that what passes as a facet here is
    // no flatter than a point that passes as inside is outside.
    flat_tol_ =
        Real(1.01) * tol + 8 * static_cast<Real>(std::numeric_limits<Scalar>::epsilon()) * maxabs;
    // Pre-test of step 6's sliver round on a group's first simplex. Within flat_tol_ of a
    // (d-2)-flat, its k = d - 1 edges from one vertex have singular values s_1 >= ... >= s_k
    // with s_k <= sqrt(2d) flat_tol_ and s_1 <= 2R sqrt(k) (R the bounding-box radius); the
    // |R_jj| of their QR multiply to the same product, so the least of them, the engine's
    // height proxy, is at most (s_k s_1^(k-1))^(1/k).
    const Real sliver_height = std::pow(
        std::sqrt(Real(2 * d)) * flat_tol_ * std::pow(2 * radius * std::sqrt(Real(d - 1)), d - 2),
        Real(1) / (d - 1));
    int num_groups = 0;
    int splits = 0;
    bool span_dropped = false;   // step 5 dropped a vertex that lies on d or more facets
    bool any_redundant = false;  // step 5 dropped a vertex
    bool noisy = false;          // step 5's first pass dropped a vertex on d or more facets
    bool regrown = false;        // step 1 was redone with accurate seed planes (xplane_)
    for (int pass = 0;; ++pass) {
      num_groups = bucket_groups(s, n);  // steps 2 and 3
      // 4. refit every group's plane in long double: QR null vector of the best-conditioned
      //    d-subset of the group's vertices (greedy max-volume pivoting); if some vertex of the
      //    group deviates from that plane, a least-squares fit (SVD) over all of them.
      gnormal_.resize(static_cast<std::size_t>(num_groups) * d);
      goffset_.resize(static_cast<std::size_t>(num_groups));
      gflat_.assign(static_cast<std::size_t>(num_groups), 0);
      bool regrow = false;
      for (int g = 0; g < num_groups; ++g) {
        const int b0 = gvbegin_[g], b1 = gvbegin_[g + 1];
        const int m = b1 - b0;
        const int* gv = gv_.data() + b0;
        LD nrm[detail::kHullMaxDim];
        bool accurate_seed = false;  // (an exact build's seed plane in double-double)
        LD lo = 0, hi = 0;
        bool spread_known = false;  // [lo, hi] already taken over the group's vertices
        // a group grown from a seed: the plane of its seed simplex, its union-find root
        const int seed = seeded ? find(gsimp_[group_begin_[g]]) : gsimp_[group_begin_[g]];
        // the seed plane of a tolerance-based group (d >= 4), kept with its offset
        const bool seed_plane_kept = seeded && !exact;
        // a group joined across overlapping groups (step 6): the plane fitted to all of them
        const bool fitted = fit_[static_cast<std::size_t>(seed)];
        if (fitted) {
          const LD* nf = fitn_.data() + static_cast<std::size_t>(seed) * d;
          for (int i = 0; i < d; ++i) nrm[i] = nf[i];
        } else if (seed_plane_kept) {
          // a group grown from a seed (d >= 4): the seed's plane, which holds every point
          // and every vertex of the group within tol
          const Real* ns = snormal_.data() + static_cast<std::size_t>(seed) * d;
          for (int i = 0; i < d; ++i) nrm[i] = ns[i];
        } else if (exact_facets) {
          // an exact facet: the hyperplane through its seed simplex (exactly independent)
          exact_facet_normal(simp_[seed], d, nrm);
        } else if (exact || m == d) {
          // an exact hull's group, or a single simplex (unmerged, or split off a non-coplanar
          // group below): the engine plane, which holds every point within tol, not the plane
          // through its vertices (a sliver's may tilt; so may a short 2-D edge whose engine
          // plane was inherited from its long neighbour: a point 1.4 tol outside, bug B12)
          const Real* ne = engine_.fnormal(simp_[seed]);
          for (int i = 0; i < d; ++i) nrm[i] = ne[i];
          // An exact build's engine plane is the double plane of its simplex, off by about
          // eps·extent/height; a thin simplex above the engine's sliver height can have its
          // own vertices several tol off it (bug B18, a rotated 3-D cube). Its exact plane is
          // then taken in double-double arithmetic.
          if (exact) {
            const int* sv = engine_.fverts(simp_[seed]);
            LD slo = 0, shi = 0;
            long_double_spread(sv, d, d, nrm, &slo, &shi);
            if (shi - slo > static_cast<LD>(tol) / 64) {
              accurate_normal_along(sv, d, ne, nrm);
              accurate_seed = true;
            } else if (m == d) {  // the group is its seed simplex: the same spread
              lo = slo;
              hi = shi;
              spread_known = true;
            }
          }
        } else {
          int sub[detail::kHullMaxDim] = {};
          if (m == d) {
            for (int k = 0; k < d; ++k) sub[k] = gv[k];
          } else {
            select_subset(gv, m, d, sub);
          }
          // double QR when the subset is well conditioned, long double otherwise
          Real nd[detail::kHullMaxDim];
          Real emax = 0;
          const Real rmin = edge_null_vector(sub, d, nd, &emax);
          // vertices within ~tol of a (d-2)-flat: a sliver or fold fragment, not a true facet
          if (!(rmin > 2 * tol)) gflat_[static_cast<std::size_t>(g)] = 1;
          // a sliver subset: the double normal is off by ~eps·emax/rmin; refine it in
          // double-double arithmetic
          if (!(rmin > 1e-3 * emax))
            detail::accurate_null_vector(engine_.points_data(), d, sub, nd);
          for (int i = 0; i < d; ++i) nrm[i] = nd[i];
        }
        if (!spread_known) long_double_spread(gv, m, d, nrm, &lo, &hi);
        // An exact build's group grew under its seed's engine plane (step 1). Where the
        // accurate plane above leaves a group vertex more than tol below it, that vertex would
        // be listed off its facet (bug B28, rotated noisy 3-D cube surfaces): step 1 is redone
        // once, growing such seeds under their accurate planes.
        if (accurate_seed && seeded && pass == 0 && !regrown && hi - lo > static_cast<LD>(tol)) {
          if (!regrow) {
            xplane_.assign(simp_.size(), 0);
            xnormal_.resize(simp_.size() * static_cast<std::size_t>(d));
            xoffset_.resize(simp_.size());
          }
          const int* sv = engine_.fverts(simp_[seed]);
          LD slo = 0, shi = 0;
          long_double_spread(sv, d, d, nrm, &slo, &shi);
          std::copy_n(nrm, d, xnormal_.data() + static_cast<std::size_t>(seed) * d);
          xoffset_[static_cast<std::size_t>(seed)] = shi;
          xplane_[static_cast<std::size_t>(seed)] = 1;
          regrow = true;
        }
        bool refit = false;
        if (!seeded && !exact_facets && m > d && hi - lo > static_cast<LD>(tol) / 4) {
          refit = true;
          least_squares_normal(gv, m, d, nrm);
          long_double_spread(gv, m, d, nrm, &lo, &hi);
        }
        LD side = 0;
        for (int i = 0; i < d; ++i) side += nrm[i] * static_cast<LD>(c[i]);
        LD off = fitted            ? fito_[static_cast<std::size_t>(seed)]
                 : seed_plane_kept ? soffset_[static_cast<std::size_t>(seed)]
                                   : hi;
        if (!seed_plane_kept && !fitted && side > 0.5L * (lo + hi)) {
          for (int i = 0; i < d; ++i) nrm[i] = -nrm[i];
          off = -lo;
        }
        for (int i = 0; i < d; ++i) gnormal_[static_cast<std::size_t>(g) * d + i] = nrm[i];
        goffset_[g] = off;
        // A least-squares refit means the group's vertices are not coplanar within tol/4: the
        // pairwise coplanarity merge is not transitive, and on sliver-rich input (float-rounded
        // wrenches) it can chain simplices whose vertices spread over 1e4-1e6 tol, whose refit
        // plane leaves points outside (bug B7). Such a group is checked against every point
        // (O(n), rare) and, if a point lies more than tol above it, split back into its
        // simplices with their engine planes (docs/quickhull.md step 6).
        if (refit && splits < 4 && !plane_contains_points(g, d, tol)) bad_.push_back(g);
      }
      if (regrow) {
        group_by_seed_planes<true>(d, tol, exact);
        regrown = true;
        --pass;  // (still the first pass)
        continue;
      }
      if (!bad_.empty()) {
        for (const int g : bad_)
          for (int t = group_begin_[g]; t < group_begin_[g + 1]; ++t) {
            const int a = gsimp_[t];
            parent_[a] = a;
            split_[static_cast<std::size_t>(a)] = 1;
          }
        bad_.clear();
        ++splits;
        continue;  // regroup (steps 2-4)
      }
      // 5. redundant (non-extreme) vertices: fewer than d incident facets, or incident normals
      //    of rank < d. Incidences bucketed by vertex (counting sort).
      bucket_incidences(n, num_groups);
      redundant_.assign(static_cast<std::size_t>(n), 0);
      for (int v = 0; v < n; ++v)
        if (vbegin_[v + 1] > vbegin_[v] && !extreme_vertex(v, d, exact_facets, span_tol))
          redundant_[static_cast<std::size_t>(v)] = 1;
      dropped_kinds(n, d, exact_facets, &span_dropped, &any_redundant);
      // 6. repair: a group that is flat, or keeps fewer than d extreme vertices, is a fragment
      //    of a true facet that the coplanar-neighbour merge could not reach (a fold of the
      //    triangulation, or a piece cut off by slivers). It joins a group incident to its
      //    vertices whose plane contains all of them; then steps 2-5 are redone.
      if (!options.merge_coplanar || exact_facets || pass >= kMaxRepairPasses) break;
      bool merged = false;
      // Adjacent groups whose seeds carry the same plane bit for bit (a plane inherited
      // across a horizon, step 3) lie on one hyperplane: one facet, even where the growth
      // could not join them (noise at the tolerance scale between them, bug B4; a vertex
      // 0.95-1 tol below the shared plane in float grasp hulls, session 15). Until session 15
      // only where step 5 dropped a vertex on d or more facets; on float grasp sets of other
      // seeds (9000 #15, 9003 #2) the split groups were reported as facets on one hyperplane.
      // Each join below sees the groups of this pass; joined_ keeps one from acting on a
      // union-find class that another changed in this pass (bug B14): 1 = the group grew
      // and kept its plane, 2 = its plane or class changed. Steps 2-5 redo the groups.
      joined_.assign(static_cast<std::size_t>(num_groups), 0);
      if (seeded && !exact) merged = merge_equal_planes(d);
      // Groups that share a full-dimensional piece of extreme vertices overlap (nearly
      // coplanar groups folded over each other): one facet where one plane holds them. Not
      // where step 5's first pass dropped a vertex on d or more facets (noise at the
      // tolerance scale): there the plane fits cost 25-45 % of a 4-D/5-D hull.
      if (pass == 0) noisy = span_dropped;
      // On noisy tolerance-based input (d >= 4) only the flat or reflex ridges are tried
      // (rare; bug B13).
      if (seeded && (!noisy || (d >= 4 && !exact)) && merge_overlapping(num_groups, d, tol, !noisy))
        merged = true;
      // An exact build's groups grow one-sided under tilted seed planes, and noise at the
      // tolerance scale stops them short: adjacent groups whose extreme vertices lie within
      // tol of one plane, one facet where a plane of theirs holds both (bug B16).
      if (seeded && exact && d >= 4)
        for (int g = 0; g < num_groups; ++g)
          if (!cannot_join(g) && join_neighbour(g, d, tol, false)) merged = true;
      // Round 1, only once round 0 joined nothing (exact builds, and noisy ones in d >= 4): a
      // seeded group that kept all its vertices, all within flat_tol_ of a (d-2)-flat, is a
      // fragment too, with nothing for 6b to restore (bug B26: slivers of the triangulation
      // at a (d-2)-face of a grid with noise at the tolerance scale; in 3-D, B27: sliver
      // triangles of nearly collinear points along an edge).
      const bool sliver_round = sliver_rules_ && seeded && (exact || (d >= 4 && noisy));
      for (int round = 0; round < 2 && !(round == 1 && (merged || !sliver_round)); ++round)
        for (int g = 0; g < num_groups; ++g) {
          const bool sliver = round == 1;
          // (a subset's centred spread bounds the group's from below: a group whose first
          // simplex is higher than sliver_height, or whose greedy residuals all exceed 64
          // flat_tol_, is no sliver; the SVD runs only for the thin ones)
          const int first = simp_[gsimp_[group_begin_[g]]];
          if (sliver && engine_.fheight(first) > sliver_height) continue;
          int extreme = 0;
          for (int t = gvbegin_[g]; t < gvbegin_[g + 1]; ++t) extreme += redundant_[gv_[t]] ? 0 : 1;
          bool flat = gflat_[static_cast<std::size_t>(g)] != 0;
          if (sliver) {
            if (extreme < gvbegin_[g + 1] - gvbegin_[g]) continue;
            const int* sv = engine_.fverts(first);
            const Real far = kFarFromFlat * flat_tol_;
            if (greedy_residual(sv, d, d - 1, far) > far ||
                (extreme > d &&
                 greedy_residual(gv_.data() + gvbegin_[g], extreme, d - 1, far) > far) ||
                centred_span(gv_.data() + gvbegin_[g], extreme, d))
              continue;
            flat = true;
            sliver_rules_used_ = true;
          } else if (!flat && seeded && extreme >= d && extreme < gvbegin_[g + 1] - gvbegin_[g]) {
            // a seeded group that lost a vertex to step 5 and whose extreme vertices lie
            // within tol of a (d-2)-flat (a sliver whose apex is not extreme): a fragment too
            span_idx_.clear();
            for (int t = gvbegin_[g]; t < gvbegin_[g + 1]; ++t)
              if (!redundant_[gv_[t]]) span_idx_.push_back(gv_[t]);
            flat = !facet_spans(span_idx_.data(), extreme, d, tol);
          }
          if (!flat && extreme >= d) continue;
          if (split_[static_cast<std::size_t>(gsimp_[group_begin_[g]])]) continue;
          // (a fragment that grew or moved in this pass may hold vertices the test below does
          // not see; a target whose plane changed is not the plane it tests)
          if (joined_[static_cast<std::size_t>(g)]) continue;
          const int target = same_plane_group(g, d, tol);
          // no group's plane holds the fragment: one plane for it and a neighbour (bug B16),
          // unless step 6b will restore vertices that make it a facet; in 3-D on exact
          // builds only (which the sliver round's gate implies there)
          if (target < 0 && seeded && (d >= 4 || exact) &&
              (sliver || !restorable_span(g, d, tol)) &&
              (join_neighbour(g, d, tol, true) || dissolve_fragment(g, d, tol) ||
               (extreme < d && merge_degenerate(g, d, tol, span_tol)))) {
            merged = true;
            continue;
          }
          if (target < 0 || joined_[static_cast<std::size_t>(target)] == 2) continue;
          const int ra = find(gsimp_[group_begin_[g]]), rb = find(gsimp_[group_begin_[target]]);
          if (ra != rb) {
            // (a seeded group's root is the seed whose plane the group takes: the target's)
            if (seeded)
              parent_[ra] = rb;
            else
              parent_[std::max(ra, rb)] = std::min(ra, rb);
            fold_[static_cast<std::size_t>(ra)] = 1;  // fragments overlap their facet
            joined_[static_cast<std::size_t>(g)] = 2;
            joined_[static_cast<std::size_t>(target)] =
                std::max<unsigned char>(joined_[static_cast<std::size_t>(target)], 1);
            merged = true;
          }
        }
      // Adjacent groups on one hyperplane (bug B25) join once no other rule applies, each
      // round with a local update of steps 2-5 instead of another pass (the prototype that
      // redid the pass cost up to 14 % on noisy 5-D hulls, docs/known_hull_bugs.md).
      if (!merged && seeded && d >= 4 && (exact || noisy)) {
        int round = 0;
        while (round < kMaxHyperplaneRounds &&
               join_on_one_hyperplane(&num_groups, s, n, d, tol, span_tol, &span_dropped,
                                      &any_redundant))
          ++round;
      }
      if (!merged) break;
    }  // pass
    // 6b. A facet whose extreme vertices do not span a (d-1)-flat by more than tol (noise at
    //     the tolerance scale: vertices whose incident normals span R^d only within span_tol
    //     were dropped in step 5) keeps those of its dropped vertices that lie on at least d
    //     facets. Only groups that lost a vertex are tested.
    const auto restorable = [&](int v) { return dropped_on_d_groups(v, d); };
    for (int g = 0; g < num_groups && span_dropped; ++g) {
      const int* gb = gv_.data() + gvbegin_[g];
      const int* ge = gv_.data() + gvbegin_[g + 1];
      if (std::none_of(gb, ge, restorable)) continue;
      span_idx_.clear();
      for (const int* t = gb; t != ge; ++t)
        if (!redundant_[*t]) span_idx_.push_back(*t);
      const int extreme = static_cast<int>(span_idx_.size());
      if (extreme >= d && facet_spans(span_idx_.data(), extreme, d, tol)) continue;
      for (const int* t = gb; t != ge; ++t)
        if (restorable(*t)) redundant_[*t] = 0;
    }
    // 6c. Adjacent facets of which one has no extreme vertex more than tol/2 below the
    //     other's plane are not two facets (bug B17); where step 6 could not join them, the
    //     first keeps the dropped vertex (on d or more facets, within 0.99 tol of each) deepest
    //     below the other's plane, if that is deeper than 0.625 tol.
    if (seeded && d >= 4 && span_dropped) restore_distinguishing_vertices(d, tol);
    // the extreme vertices (step 5, with 6b's and 6c's restored ones)
    hull_.vertices_.clear();
    for (int v = 0; v < n; ++v)
      if (vbegin_[v + 1] > vbegin_[v] && !redundant_[v]) hull_.vertices_.push_back(v);
    // 7. output
    hull_.normals_.resize(d, num_groups);
    hull_.offsets_.resize(num_groups);
    resize_lists(hull_.facet_vertices_, static_cast<std::size_t>(num_groups), spare_vertex_lists_);
    resize_lists(hull_.facet_neighbors_, static_cast<std::size_t>(num_groups),
                 spare_neighbor_lists_);
    gmark_.assign(static_cast<std::size_t>(num_groups), -1);
    for (int g = 0; g < num_groups; ++g) {
      for (int i = 0; i < d; ++i)
        hull_.normals_(i, g) = static_cast<Scalar>(gnormal_[static_cast<std::size_t>(g) * d + i]);
      hull_.offsets_(g) = static_cast<Scalar>(goffset_[g]);
      auto& fv = hull_.facet_vertices_[g];
      fv.clear();
      // (one allocation per list on a first call, none when the workspace is reused)
      const std::size_t most = static_cast<std::size_t>(gvbegin_[g + 1] - gvbegin_[g]);
      if (fv.capacity() < most) fv.reserve(most);
      for (int t = gvbegin_[g]; t < gvbegin_[g + 1]; ++t) {
        const int v = gv_[t];
        if (!redundant_[v]) fv.push_back(v);
      }
    }
    for (int g = 0; g < num_groups; ++g) {
      auto& fn = hull_.facet_neighbors_[g];
      fn.clear();
      if (fn.capacity() < static_cast<std::size_t>(d)) fn.reserve(static_cast<std::size_t>(d));
      for (int t = group_begin_[g]; t < group_begin_[g + 1]; ++t) {
        const int* nb = engine_.fnbrs(simp_[gsimp_[t]]);
        for (int k = 0; k < d; ++k) {
          const int gb = group_[loc_[nb[k]]];
          if (gb != g && gmark_[gb] != g) {
            // An exact triangulation of a near-degenerate set has sliver simplices whose
            // ridges are flat within tol; two facets that meet only in such a ridge meet in a
            // lower-dimensional face, and are not neighbours.
            // (Exact facets meet in exact ridges: kept.)
            if (exact && !exact_facets && d >= 4 && !ridge_spans(simp_[gsimp_[t]], k, d, tol))
              continue;
            // Facets whose extreme vertices share fewer than d - 1 points cannot share a
            // ridge (their common simplex ridge lost vertices to step 5 on noisy input).
            // Symmetric, and never true of a hull whose facets meet in ridges.
            if (!exact_facets && any_redundant && ridge_lost_vertex(simp_[gsimp_[t]], k) &&
                !share_at_least(hull_.facet_vertices_[g], hull_.facet_vertices_[gb], d - 1))
              continue;
            gmark_[gb] = g;
            fn.push_back(gb);
          }
        }
      }
      std::sort(fn.begin(), fn.end());
    }
    // 8. volume: the signed cones of the simplices from the interior point, oriented
    //    consistently over the closed simplicial surface (oriented_volume); the sum of
    //    area_f * (b_f - n_f^T c) / d over the facets only if no consistent orientation exists.
    Real vol = oriented_volume(d, c, seeded && d >= 4, exact);
    unoriented_ = !(vol >= 0);
    if (unoriented_) vol = facet_cone_volume(num_groups, d, c, tol, seeded, exact, options);
    hull_.volume_ = static_cast<Scalar>(vol);
  }

  /// Steps 2 and 3: group ids (the union-find classes of the simplices) in order of first
  /// appearance; the simplices bucketed by group (group_begin_, gsimp_); each group's sorted
  /// vertex set (gvbegin_, gv_; stamps, no global sort). Returns the number of groups.
  int bucket_groups(int s, int n) {
    const int d = engine_.dim();  // (a constant for a fixed Dim: the vertex loop unrolls)
    group_.assign(static_cast<std::size_t>(s), -1);
    int num_groups = 0;
    for (int a = 0; a < s; ++a) {
      const int r = find(a);
      if (group_[r] < 0) group_[r] = num_groups++;
      group_[a] = group_[r];
    }
    group_begin_.assign(static_cast<std::size_t>(num_groups) + 1, 0);
    for (int a = 0; a < s; ++a) ++group_begin_[static_cast<std::size_t>(group_[a]) + 1];
    for (int g = 0; g < num_groups; ++g) group_begin_[g + 1] += group_begin_[g];
    gsimp_.resize(static_cast<std::size_t>(s));
    cursor_.assign(group_begin_.begin(), group_begin_.end() - 1);
    for (int a = 0; a < s; ++a) gsimp_[static_cast<std::size_t>(cursor_[group_[a]]++)] = a;
    vmark_.assign(static_cast<std::size_t>(n), -1);
    gv_.clear();
    gvbegin_.assign(static_cast<std::size_t>(num_groups) + 1, 0);
    for (int g = 0; g < num_groups; ++g) {
      const std::size_t start = gv_.size();
      for (int t = group_begin_[g]; t < group_begin_[g + 1]; ++t) {
        const int* v = engine_.fverts(simp_[gsimp_[t]]);
        for (int k = 0; k < d; ++k)
          if (vmark_[v[k]] != g) {
            vmark_[v[k]] = g;
            gv_.push_back(v[k]);
          }
      }
      std::sort(gv_.begin() + static_cast<std::ptrdiff_t>(start), gv_.end());
      gvbegin_[g + 1] = static_cast<int>(gv_.size());
    }
    return num_groups;
  }

  /// Step 5: each vertex's incident groups (vbegin_, incid_; counting sort).
  void bucket_incidences(int n, int num_groups) {
    vbegin_.assign(static_cast<std::size_t>(n) + 1, 0);
    for (const int v : gv_) ++vbegin_[static_cast<std::size_t>(v) + 1];
    for (int v = 0; v < n; ++v) vbegin_[v + 1] += vbegin_[v];
    incid_.resize(gv_.size());
    cursor_.assign(vbegin_.begin(), vbegin_.end() - 1);
    for (int g = 0; g < num_groups; ++g)
      for (int t = gvbegin_[g]; t < gvbegin_[g + 1]; ++t)
        incid_[static_cast<std::size_t>(cursor_[gv_[t]]++)] = g;
  }

  /// Step 5: whether vertex v (on at least one group) is extreme: it lies on d or more
  /// groups whose normals span R^d (within span_tol, d >= 4), or is a vertex of the exact
  /// facets it lies on. A vertex in off_plane_ (merge_degenerate() left it more than tol off
  /// the plane of a group it lies on) is not: listed there, it would be off its plane.
  bool extreme_vertex(int v, int d, bool exact_facets, Real span_tol) {
    if (vbegin_[v + 1] - vbegin_[v] < d || off_plane_[static_cast<std::size_t>(v)]) return false;
    if (exact_facets) return exact_vertex(v, vbegin_[v], vbegin_[v + 1]);
    return d < 4 || normals_span(vbegin_[v], vbegin_[v + 1], d, span_tol);
  }

  /// Step 5: whether a vertex was dropped (*any_redundant) and whether one on d or more groups
  /// was (*span_dropped: its incident normals span R^d only within span_tol; never for exact
  /// facets).
  void dropped_kinds(int n, int d, bool exact_facets, bool* span_dropped,
                     bool* any_redundant) const {
    *span_dropped = false;
    *any_redundant = false;
    for (int v = 0; v < n; ++v)
      if (redundant_[v]) {
        *any_redundant = true;
        if (!exact_facets && vbegin_[v + 1] - vbegin_[v] >= d) *span_dropped = true;
      }
  }

  /// Step 1 by pairs: unions (smaller root wins) every two adjacent simplices, each pair once,
  /// for which `coplanar(f, k, g, l)` holds: engine facets f and g, g across f's slot k and f
  /// across g's slot l. Joined pairs are checked for folds (mark_fold).
  template <typename Coplanar>
  void join_adjacent_simplices(int d, Coplanar&& coplanar) {
    const int s = static_cast<int>(simp_.size());
    for (int a = 0; a < s; ++a) {
      const int f = simp_[a];
      const int* nb = engine_.fnbrs(f);
      for (int k = 0; k < d; ++k) {
        const int g = nb[k];
        const int b = loc_[g];
        if (b <= a) continue;
        const int l = ridge_slot(g, f);
        if (!coplanar(f, k, g, l)) continue;
        const int ra = find(a), rb = find(b);
        if (ra != rb) parent_[std::max(ra, rb)] = std::min(ra, rb);
        mark_fold(a, k, b, l, d);
      }
    }
  }

  /// Double Householder null vector `nd` of the edge matrix [x_k − x_0] of the d points `v`;
  /// returns min |R_jj| and sets *emax to the largest |edge coordinate|.
  Real edge_null_vector(const int* v, int d, Real* nd, Real* emax) const {
    Real ad[detail::kHullMaxDim * detail::kHullMaxDim];
    const Real* x0 = engine_.point(v[0]);
    *emax = 0;
    for (int k = 1; k < d; ++k) {
      const Real* xk = engine_.point(v[k]);
      for (int i = 0; i < d; ++i) {
        ad[(k - 1) * d + i] = xk[i] - x0[i];
        *emax = std::max(*emax, std::abs(ad[(k - 1) * d + i]));
      }
    }
    return detail::householder_null_vector(ad, d, nd);
  }

  /// Unit normal of the hyperplane through the vertices of engine facet f of an exact build,
  /// accurate to a few ulps. The double Householder null vector of the edge matrix where
  /// min |R_jj| > 0.1 of the largest edge coordinate; refined in double-double
  /// (accurate_null_vector()) down to 1e-13 of it; below that (a simplex flat at the rounding
  /// level of its differences, which only exact signs resolve) the exact cofactors
  /// (exact_normal()). The seed simplex, not a subset of the facet's vertices chosen in
  /// floating point, which could be exactly dependent. (Unrefined, the double null vector was
  /// off by 1.2e-13 over a B7 hull at min |R_jj| = 2e-3 of the edges.)
  void exact_facet_normal(int f, int d, long double* nrm) {
    const int* v = engine_.fverts(f);
    Real nd[detail::kHullMaxDim];
    Real emax = 0;
    const Real rmin = edge_null_vector(v, d, nd, &emax);
    if (!(rmin > Real(1e-13) * emax)) {
      exact_normal(f, d, nrm);
      return;
    }
    // (well conditioned: the double normal is within ~eps·emax/rmin <= 10 eps already)
    if (!(rmin > Real(0.1) * emax) &&
        !detail::accurate_null_vector(engine_.points_data(), d, v, nd)) {
      exact_normal(f, d, nrm);
      return;
    }
    for (int i = 0; i < d; ++i) nrm[i] = nd[i];
  }

  /// Unit normal of the exact hyperplane through the vertices of engine facet f: the
  /// cofactors of the last row of the orientation determinant (exact expansions), each summed
  /// to long double, then normalised. Accurate to rounding even for the thinnest exact facet,
  /// where a plane fitted to the rounded vertex differences is not.
  void exact_normal(int f, int d, long double* nrm) {
    const double* c = engine_.facet_cofactors(f);
    const double* e = c + d + 1;
    long double big = 0;
    for (int j = 0; j < d; ++j) {
      const int m = static_cast<int>(c[j]);
      long double sum = 0;  // nonoverlapping components, smallest first
      for (int i = 0; i < m; ++i) sum += static_cast<long double>(e[i]);
      e += m;
      nrm[j] = sum;
      big = std::max(big, std::abs(sum));
    }
    long double nn = 0;
    for (int j = 0; j < d; ++j) {
      nrm[j] /= big;
      nn += nrm[j] * nrm[j];
    }
    nn = 1 / std::sqrt(nn);
    for (int j = 0; j < d; ++j) nrm[j] *= nn;
  }

  /// Step 5 for exact facets: whether vertex v (incident groups incid_[t..u)) is a vertex of
  /// the exact polytope. v lies in the relative interior of the face F where its incident
  /// facets meet; F is a point (v is a vertex) unless F has another vertex, and F's vertices
  /// are in the vertex list of every facet containing F. So v is a vertex iff no other point
  /// is in the vertex lists of all its incident groups (exact, combinatorial).
  bool exact_vertex(int v, int t, int u) {
    const int g0 = incid_[static_cast<std::size_t>(t)];
    common_.clear();
    for (int q = gvbegin_[g0]; q < gvbegin_[g0 + 1]; ++q)
      if (gv_[q] != v) common_.push_back(gv_[q]);
    for (int i = t + 1; i < u && !common_.empty(); ++i) {
      const int g = incid_[static_cast<std::size_t>(i)];
      const int* b = gv_.data() + gvbegin_[g];
      const int* e = gv_.data() + gvbegin_[g + 1];
      std::size_t keep = 0;
      for (const int w : common_)
        if (std::binary_search(b, e, w)) common_[keep++] = w;
      common_.resize(keep);
    }
    return common_.empty();
  }

  /// The d x d upper-triangular factor R (column-major, long double) of the m points idx
  /// centred on their mean, rows streamed in by Givens rotations: RᵀR is their scatter matrix,
  /// and R has their singular values; r must start at zero. O(m d²).
  void centred_factor(const int* idx, int m, int d, long double* r) const {
    using LD = long double;
    LD mean[detail::kHullMaxDim] = {};
    for (int t = 0; t < m; ++t) {
      const Real* x = engine_.point(idx[t]);
      for (int i = 0; i < d; ++i) mean[i] += static_cast<LD>(x[i]);
    }
    for (int i = 0; i < d; ++i) mean[i] /= static_cast<LD>(m);
    LD row[detail::kHullMaxDim];
    for (int t = 0; t < m; ++t) {
      const Real* x = engine_.point(idx[t]);
      for (int i = 0; i < d; ++i) row[i] = static_cast<LD>(x[i]) - mean[i];
      detail::givens_add_row(r, d, row);
    }
  }

  /// Unit normal of the least-squares plane of the m points idx (long double): the smallest
  /// right singular vector of the centred points (centred_factor(), then the SVD of R).
  void least_squares_normal(const int* idx, int m, int d, long double* nrm) const {
    using LD = long double;
    LD r[detail::kHullMaxDim * detail::kHullMaxDim] = {};
    centred_factor(idx, m, d, r);
    detail::smallest_right_singular_vector(r, d, nrm);
    LD nn = 0;
    for (int i = 0; i < d; ++i) nn += nrm[i] * nrm[i];
    nn = 1 / std::sqrt(nn);
    for (int i = 0; i < d; ++i) nrm[i] *= nn;
  }

  /// Whether one of the m points idx (only the extreme ones with `extreme_only`) lies more
  /// than `depth` below the plane nrmᵀx = off (long double).
  bool any_below(const int* idx, int m, const long double* nrm, long double off, int d,
                 long double depth, bool extreme_only) const {
    for (int t = 0; t < m; ++t) {
      if (extreme_only && redundant_[idx[t]]) continue;
      if (-plane_distance(idx[t], nrm, off, d) > depth) return true;
    }
    return false;
  }

  /// Whether none of the points `idx` lies more than `depth` below group g's plane.
  bool coplanar_within(const std::vector<int>& idx, int g, int d, Real depth) const {
    return !any_below(
        idx.data(), static_cast<int>(idx.size()), gnormal_.data() + static_cast<std::size_t>(g) * d,
        goffset_[static_cast<std::size_t>(g)], d, static_cast<long double>(depth), false);
  }

  /// Step 6: joins a group with the adjacent groups whose extreme vertices it shares on a
  /// (d-1)-flat (by more than tol). Two facets of a convex polytope meet in a face of
  /// dimension d - 2 at most; sharing a full-dimensional piece means the groups overlap, as
  /// where nearly coplanar groups fold over each other. The overlapping neighbours are taken
  /// one at a time: one joins if the union still fits one plane (fit_union(): all vertices
  /// within 0.75 tol of it, no input point more than tol above it, and every adjacent group
  /// coplanar with it joining too). The joined group takes that plane. True if any were
  /// joined. O(S·d) plus the shared vertex lists when nothing overlaps; the span test runs
  /// only for neighbours sharing d or more extreme vertices. Adjacent groups of which one has
  /// no extreme vertex more than tol/2 below the other's plane (a ridge flat or reflex within
  /// tol, bug B13) are tried the same way; only the vertices the other group lacks count, as
  /// common vertices may lie up to tol below either seed plane. `overlaps = false` (noisy input)
  /// leaves out the overlap trigger and its span tests, and keeps that one.
  bool merge_overlapping(int num_groups, int d, Real tol, bool overlaps) {
    using LD = long double;
    bool merged = false;
    failed_.clear();
    for (int g = 0; g < num_groups; ++g) {
      // (pairs are found from the side of the group with more than d vertices: two adjacent
      // simplices share d - 1)
      if (gvbegin_[g + 1] - gvbegin_[g] <= d || cannot_join(g)) continue;
      over_.clear();
      for_each_joinable_neighbour(g, d, [&](int h) {
        if (overlaps_neighbour(g, h, d, tol, overlaps)) over_.push_back(h);
      });
      if (over_.empty()) continue;
      // Greedily, each overlapping neighbour joins if the union still fits one plane.
      cand_.clear();
      LD nrm[detail::kHullMaxDim];
      LD mid = 0;
      bool any = false;
      const int root = find(gsimp_[group_begin_[g]]);
      for (const int h : over_) {
        if (std::find(cand_.begin(), cand_.end(), h) != cand_.end()) continue;
        // a pair that did not fit in an earlier pass is not tried again (the fits are the
        // cost of this step on noisy input; repeated, they doubled the 5-D noisy hull's time)
        const std::pair<int, int> key(root, find(gsimp_[group_begin_[h]]));
        if (std::binary_search(tried_.begin(), tried_.end(), key)) continue;
        const std::size_t kept = cand_.size();
        cand_.push_back(h);
        LD n1[detail::kHullMaxDim];
        LD m1 = 0;
        if (fit_union(g, d, tol, n1, &m1)) {
          any = true;
          std::copy(n1, n1 + d, nrm);
          mid = m1;
        } else {
          cand_.resize(kept);
          failed_.push_back(key);
        }
      }
      if (!any) continue;
      for (const int h : cand_) {
        const int rh = find(gsimp_[group_begin_[h]]);
        if (rh != root) parent_[rh] = root;
        joined_[static_cast<std::size_t>(h)] = 2;
      }
      joined_[static_cast<std::size_t>(g)] = 2;
      fitn_.resize(simp_.size() * static_cast<std::size_t>(d));
      fito_.resize(simp_.size());
      fit_[static_cast<std::size_t>(root)] = 1;
      for (int i = 0; i < d; ++i) fitn_[static_cast<std::size_t>(root) * d + i] = nrm[i];
      fito_[static_cast<std::size_t>(root)] = mid;
      merged = true;
    }
    tried_.insert(tried_.end(), failed_.begin(), failed_.end());
    std::sort(tried_.begin(), tried_.end());
    return merged;
  }

  /// merge_overlapping(): whether adjacent groups g and h overlap (their common extreme
  /// vertices, d - 1 of them on a proper ridge, span a (d-1)-flat by more than tol; only with
  /// `overlaps`) or meet at a ridge flat or reflex within tol (the extreme vertices of one
  /// that the other lacks all within tol/2 below the other's plane, bug B13). Where one
  /// vertex list is over kLopsided times the other's (a cap of many coplanar vertices and
  /// the triangles around it), the shorter list's vertices are looked up in the longer one,
  /// and the longer one's own vertices are tested against the other plane until the first
  /// one below it. The result is that of comparing the whole lists, in O(short · log long)
  /// plus the vertices tested, not O(long) per neighbour: merging the lists made the
  /// cylinder's caps quadratic (docs/quickhull.md, step 6).
  /// With GRASPKIT_QUICKHULL_SELF_CHECK defined (the sanitizer build of the tests), every
  /// lookup is checked against the merge, and a difference throws std::logic_error.
  bool overlaps_neighbour(int g, int h, int d, Real tol, bool overlaps) {
    const int ng = gvbegin_[g + 1] - gvbegin_[g], nh = gvbegin_[h + 1] - gvbegin_[h];
    if (std::max(ng, nh) <= kLopsided * std::min(ng, nh))
      return overlaps_by_merge(g, h, d, tol, overlaps);
    const bool lookup = ng > nh ? overlaps_by_lookup(g, h, d, tol, overlaps)
                                : overlaps_by_lookup(h, g, d, tol, overlaps);
#ifdef GRASPKIT_QUICKHULL_SELF_CHECK
    if (lookup != overlaps_by_merge(g, h, d, tol, overlaps))
      throw std::logic_error("graspkit::QuickhullWorkspace: the vertex lookup of groups " +
                             std::to_string(g) + " and " + std::to_string(h) +
                             " disagrees with the merge of their lists");
#endif
    return lookup;
  }

  /// overlaps_neighbour() by merging the two sorted vertex lists: O(ng + nh).
  bool overlaps_by_merge(int g, int h, int d, Real tol, bool overlaps) {
    compare_vertex_lists(g, h, &span_idx_, nullptr);
    const int m = static_cast<int>(span_idx_.size());
    if (overlaps && m >= d && facet_spans(span_idx_.data(), m, d, tol)) return true;
    return coplanar_within(only_h_, g, d, tol / 2) || coplanar_within(only_g_, h, d, tol / 2);
  }

  /// overlaps_neighbour() by looking the vertices of the group with the shorter list, `small`,
  /// up in the longer list of `big` (the test is symmetric in the two groups).
  bool overlaps_by_lookup(int big, int small, int d, Real tol, bool overlaps) {
    const Real depth = tol / 2;
    const int* bb = gv_.data() + gvbegin_[big];
    const int* be = gv_.data() + gvbegin_[big + 1];
    const int* sb = gv_.data() + gvbegin_[small];
    const int* se = gv_.data() + gvbegin_[small + 1];
    // the common extreme vertices in increasing order, as compare_vertex_lists() gives them,
    // and the shorter list's own
    std::vector<int>& only_small = only_g_;
    span_idx_.clear();
    only_small.clear();
    for (const int* t = sb; t != se; ++t) {
      if (redundant_[*t]) continue;
      (std::binary_search(bb, be, *t) ? span_idx_ : only_small).push_back(*t);
    }
    const int m = static_cast<int>(span_idx_.size());
    if (overlaps && m >= d && facet_spans(span_idx_.data(), m, d, tol)) return true;
    if (coplanar_within(only_small, big, d, depth)) return true;
    const long double limit = static_cast<long double>(depth);
    for (const int* t = bb; t != be; ++t)
      if (!redundant_[*t] && !std::binary_search(sb, se, *t) &&
          -group_plane_distance(*t, small, d) > limit)
        return false;
    return true;
  }

  /// Step 6: merges the sorted vertex lists of groups g and h. only_g_ and only_h_ get the
  /// extreme vertices of one group only; `common` (if given) the extreme vertices of both,
  /// `all` (if given) every vertex of either.
  void compare_vertex_lists(int g, int h, std::vector<int>* common, std::vector<int>* all) {
    only_g_.clear();
    only_h_.clear();
    if (common) common->clear();
    if (all) all->clear();
    const int* i = gv_.data() + gvbegin_[g];
    const int* ie = gv_.data() + gvbegin_[g + 1];
    const int* j = gv_.data() + gvbegin_[h];
    const int* je = gv_.data() + gvbegin_[h + 1];
    while (i != ie || j != je) {
      int v;
      std::vector<int>* extreme_list = common;
      if (j == je || (i != ie && *i < *j)) {
        v = *i++;
        extreme_list = &only_g_;
      } else if (i == ie || *j < *i) {
        v = *j++;
        extreme_list = &only_h_;
      } else {
        v = *i++;
        ++j;
      }
      if (all) all->push_back(v);
      if (extreme_list && !redundant_[v]) extreme_list->push_back(v);
    }
  }

  /// Signed distance of point v above the plane nrmᵀx = off (long double).
  long double plane_distance(int v, const long double* nrm, long double off, int d) const {
    long double e = -off;
    const Real* x = engine_.point(v);
    for (int i = 0; i < d; ++i) e += nrm[i] * static_cast<long double>(x[i]);
    return e;
  }

  /// Signed distance of point v above group g's plane (gnormal_, goffset_).
  long double group_plane_distance(int v, int g, int d) const {
    return plane_distance(v, gnormal_.data() + static_cast<std::size_t>(g) * d,
                          goffset_[static_cast<std::size_t>(g)], d);
  }

  /// Step 5/6b: vertex v was dropped though it lies on d or more groups (its incident normals
  /// span R^d only within span_tol), so 6b or 6c may restore it.
  bool dropped_on_d_groups(int v, int d) const {
    return redundant_[v] && vbegin_[v + 1] - vbegin_[v] >= d &&
           !off_plane_[static_cast<std::size_t>(v)];
  }

  /// Step 6: whether group g's extreme vertices, with the dropped ones that lie on d or more
  /// groups (those step 6b restores), span a (d-1)-flat by more than tol.
  bool restorable_span(int g, int d, Real tol) {
    span_idx_.clear();
    for (int t = gvbegin_[g]; t < gvbegin_[g + 1]; ++t) {
      const int v = gv_[t];
      if (!redundant_[v] || dropped_on_d_groups(v, d)) span_idx_.push_back(v);
    }
    const int m = static_cast<int>(span_idx_.size());
    return m >= d && facet_spans(span_idx_.data(), m, d, tol);
  }

  /// Step 6 (bugs B16, B17): joins group g with one adjacent group h when one plane
  /// holds both, that is when every vertex of the two lies within a slab of 0.99 tol that
  /// includes the plane (the rule of group_by_seed_planes). The candidate planes are h's and
  /// g's and, for a `fragment` (a group whose vertices do not make a facet), the minimax plane
  /// near h's (minimax_plane) and the least-squares plane of the union moved out to the
  /// farthest input point, both holding every point; in 3-D a fragment's union leaves out the
  /// vertices step 5 dropped. Of the neighbours and planes that hold their union, the
  /// thinnest slab wins (a plane of the groups on ties). Without `fragment` only neighbours
  /// are tried of which one has no extreme vertex more than tol from the other's plane, apart
  /// from those they share (the pair would be one hyperplane; see the checker's rule 7). True
  /// if g was joined (both are marked in joined_). O(neighbours · vertices · d), plus, for a
  /// fragment, O(n d) and a linear program on the binding rows per neighbour.
  bool join_neighbour(int g, int d, Real tol, bool fragment) {
    using LD = long double;
    const LD tl = static_cast<LD>(tol);
    int best_h = -1, best_root = -1;
    LD best = 0.99L * tl;
    LD fit_nrm[detail::kHullMaxDim] = {};
    LD fit_off = 0;
    const int rg = find(gsimp_[group_begin_[g]]);
    const LD* ng = gnormal_.data() + static_cast<std::size_t>(g) * d;
    // (g's vertices stamped: a neighbour's other extreme vertices are tested against g's
    // plane, the first one off it ends the test; the other direction is tested from h)
    const unsigned mine =
        fragment ? 0 : stamp_points(gv_.data() + gvbegin_[g], gv_.data() + gvbegin_[g + 1]);
    for_each_joinable_neighbour(g, d, [&](int h) {
      const LD* nh = gnormal_.data() + static_cast<std::size_t>(h) * d;
      if (!fragment) {
        for (int t = gvbegin_[h]; t < gvbegin_[h + 1]; ++t) {
          const int v = gv_[t];
          if (redundant_[v] || pmark_[static_cast<std::size_t>(v)] == mine) continue;
          if (std::abs(group_plane_distance(v, g, d)) > tl) return;
        }
      }
      // the union's vertices
      compare_vertex_lists(g, h, nullptr, &span_idx_);
      // In 3-D, a fragment's union without the vertices step 5 dropped (session 24): a
      // dropped vertex lies inside a facet or on an edge of two, and a join only takes
      // incident groups away from it. Their depth below the plane changes no guarantee (every
      // point is within tol above it), and with them the slab of `d3 s12 grid 6 noise 5e-14`
      // was 1.16 tol where its listed vertices spread 0.78. (Not in d >= 4: there, testing
      // only the extreme vertices joined fragments whose dropped vertices lay 2 tol below or
      // were later listed off the plane, 4-D cube seeds 45 and 1193 of the tests, and made
      // `hull_sweep grid 64 512` fail on 162 cases, not 40.) The extraction's final check
      // covers it.
      if (fragment && d == 3 && sliver_rules_) {
        const auto dropped = [&](int v) { return redundant_[v] != 0; };
        const auto kept =
            std::count_if(span_idx_.begin(), span_idx_.end(), [&](int v) { return !dropped(v); });
        if (kept >= d && kept < static_cast<std::ptrdiff_t>(span_idx_.size())) {
          span_idx_.erase(std::remove_if(span_idx_.begin(), span_idx_.end(), dropped),
                          span_idx_.end());
          sliver_rules_used_ = true;
        }
      }
      // the slab of the union's vertices and the plane nrmᵀx = off, if thinner than best
      const auto consider = [&](const LD* nrm, LD off, int root) {
        LD lo = 0, hi = 0;
        for (const int v : span_idx_) {
          const LD e = plane_distance(v, nrm, off, d);
          lo = std::min(lo, e);
          hi = std::max(hi, e);
          if (!(hi - lo <= best)) return;
        }
        if (root < 0 && !(hi - lo < best)) return;  // (ties: a plane of the groups)
        best = hi - lo;
        best_h = h;
        best_root = root;
        if (root < 0) {
          std::copy(nrm, nrm + d, fit_nrm);
          fit_off = off;
        }
      };
      consider(nh, goffset_[h], find(gsimp_[group_begin_[h]]));
      consider(ng, goffset_[g], rg);
      if (fragment) {
        LD nrm[detail::kHullMaxDim];
        LD top = 0;
        // the thinnest slab near h's plane that holds the union, every point within tol
        // above it (session 23: the flat triangles of noisy 3-D grids; session 24: in every
        // dimension, the flat fragments of noisy 4-D to 6-D cubes and 5-D grids)
        if (minimax_plane(nh, d, tl, nrm, &top)) consider(nrm, top, -1);
        least_squares_normal(span_idx_.data(), static_cast<int>(span_idx_.size()), d, nrm);
        LD lo = 0, hi = 0;  // (the slab is at least the vertices' own spread)
        long_double_spread(span_idx_.data(), static_cast<int>(span_idx_.size()), d, nrm, &lo, &hi);
        if (!(hi - lo <= best)) return;
        LD cs = 0;
        for (int c = 0; c < d; ++c) cs += nrm[c] * nh[c];
        if (cs < 0)
          for (int c = 0; c < d; ++c) nrm[c] = -nrm[c];
        top = -std::numeric_limits<LD>::infinity();
        for (int q = 0; q < engine_.num_points(); ++q)
          top = std::max(top, plane_distance(q, nrm, 0, d));
        consider(nrm, top, -1);
      }
    });
    if (best_h < 0) return false;
    const int rh = find(gsimp_[group_begin_[best_h]]);
    if (best_root < 0) {  // the fitted plane, kept by h's root
      best_root = rh;
      fitn_.resize(simp_.size() * static_cast<std::size_t>(d));
      fito_.resize(simp_.size());
      fit_[static_cast<std::size_t>(rh)] = 1;
      std::copy(fit_nrm, fit_nrm + d, fitn_.begin() + static_cast<std::ptrdiff_t>(rh) * d);
      fito_[static_cast<std::size_t>(rh)] = fit_off;
    }
    if (rg != best_root) parent_[rg] = best_root;
    if (rh != best_root) parent_[rh] = best_root;
    joined_[static_cast<std::size_t>(g)] = 2;
    joined_[static_cast<std::size_t>(best_h)] = 2;
    return true;
  }

  /// Step 6, a candidate plane of join_neighbour for a fragment: the plane near n0 (unit) that
  /// holds the union's vertices (span_idx_) in the thinnest slab below it while every input
  /// point lies within tl above it. A linear program over the tilt: n = n0 + (tl/r)·Σ tᵢeᵢ
  /// with eᵢ an orthonormal basis of n0's complement, r the union's radius about its
  /// centroid c and |tᵢ| ≤ 16, offset β about c and width w, all in units of tl: minimise w
  /// with β − w ≤ nᵀ(u − c) ≤ β for the union's vertices u and nᵀ(x − c) ≤ β + 1 for the
  /// points x that the tilt can bring above (the others cannot bind). The result is
  /// normalised and its offset taken again over all points (nrm, off), so it holds every
  /// point within tl whatever the rounding; the caller measures its slab. False if the
  /// program found nothing. O(n d) plus the simplex on the binding rows.
  bool minimax_plane(const long double* n0, int d, long double tl, long double* nrm,
                     long double* off) {
    using LD = long double;
    constexpr LD kTilt = 16;
    const int mu = static_cast<int>(span_idx_.size());
    if (mu < d) return false;
    LD c[detail::kHullMaxDim] = {};
    for (const int v : span_idx_)
      for (int i = 0; i < d; ++i) c[i] += static_cast<LD>(engine_.point(v)[i]);
    for (int i = 0; i < d; ++i) c[i] /= mu;
    LD r = 0;
    for (const int v : span_idx_) {
      LD q = 0;
      for (int i = 0; i < d; ++i) {
        const LD x = static_cast<LD>(engine_.point(v)[i]) - c[i];
        q += x * x;
      }
      r = std::max(r, std::sqrt(q));
    }
    if (!(r > 0) || !(tl > 0)) return false;
    // e_1..e_{d-1}: the coordinate axes but the one nearest n0, orthonormalised against n0
    int skip = 0;
    for (int i = 1; i < d; ++i)
      if (std::abs(n0[i]) > std::abs(n0[skip])) skip = i;
    LD e[detail::kHullMaxDim][detail::kHullMaxDim] = {};
    int ne = 0;
    for (int axis = 0; axis < d; ++axis) {
      if (axis == skip) continue;
      LD* v = e[ne];
      for (int i = 0; i < d; ++i) v[i] = i == axis ? 1 : 0;
      for (int twice = 0; twice < 2; ++twice) {
        const auto remove = [&](const LD* w) {
          LD dot = 0;
          for (int i = 0; i < d; ++i) dot += v[i] * w[i];
          for (int i = 0; i < d; ++i) v[i] -= dot * w[i];
        };
        remove(n0);
        for (int j = 0; j < ne; ++j) remove(e[j]);
      }
      LD norm = 0;
      for (int i = 0; i < d; ++i) norm += v[i] * v[i];
      norm = std::sqrt(norm);
      if (!(norm > 0)) return false;
      for (int i = 0; i < d; ++i) v[i] /= norm;
      ++ne;
    }
    // height z (tl units) over n0 and tilt coefficients a (per unit t) of point q
    const int nt = d - 1;
    const auto coords = [&](int q, LD* z, LD* a) {
      const Real* x = engine_.point(q);
      LD h = 0;
      for (int i = 0; i < d; ++i) h += n0[i] * (static_cast<LD>(x[i]) - c[i]);
      *z = h / tl;
      for (int j = 0; j < nt; ++j) {
        LD t = 0;
        for (int i = 0; i < d; ++i) t += e[j][i] * (static_cast<LD>(x[i]) - c[i]);
        a[j] = t / r;
      }
    };
    LD zmax = -std::numeric_limits<LD>::infinity(), zmin = std::numeric_limits<LD>::infinity();
    LD z = 0, a[detail::kHullMaxDim] = {};
    for (const int v : span_idx_) {
      coords(v, &z, a);
      zmax = std::max(zmax, z);
      zmin = std::min(zmin, z);
    }
    // No tilt can bring the union within a slab of tl: each vertex moves by at most nt·kTilt
    // (in units of tl) before the normalisation, which divides by at most
    // sqrt(1 + nt (kTilt tl / r)^2) (session 24: in 5-D most neighbours of a fragment lie at
    // a large angle to it, and their programs were wasted)
    const LD shrink = std::sqrt(1 + nt * (kTilt * tl / r) * (kTilt * tl / r));
    if ((zmax - zmin) - 2 * nt * kTilt > shrink) return false;
    // points the tilt can bring within reach of the plane, which lies at least at
    // zmax - nt·kTilt (the union's vertices move by at most kTilt·Σ|aᵢ| ≤ nt·kTilt)
    lp_rows_.clear();
    LD zpmax = -std::numeric_limits<LD>::infinity();
    for (int q = 0; q < engine_.num_points(); ++q) {
      coords(q, &z, a);
      LD reach = 0;
      for (int j = 0; j < nt; ++j) reach += kTilt * std::abs(a[j]);
      if (z + reach < zmax - nt * kTilt) continue;
      lp_rows_.push_back(q);
      zpmax = std::max(zpmax, z);
    }
    const LD beta0 = std::max(zmax, zpmax - 1), w0 = beta0 - zmin;
    // y = [t+ (nt), t- (nt), beta+, beta-, omega]: t = t+ - t-, beta = beta0 + beta+ - beta-,
    // w = w0 - omega; maximise omega
    const int k = 2 * nt + 3;
    const int m = 2 * mu + static_cast<int>(lp_rows_.size()) + 2 * nt + 1;
    lp_a_.assign(static_cast<std::size_t>(m) * k, 0);
    lp_h_.assign(static_cast<std::size_t>(m), 0);
    int row = 0;
    const auto put = [&](const LD* coef, LD sign, LD beta_sign, LD omega, LD rhs) {
      LD* ar = lp_a_.data() + static_cast<std::size_t>(row) * k;
      for (int j = 0; j < nt; ++j) {
        ar[j] = sign * coef[j];
        ar[nt + j] = -sign * coef[j];
      }
      ar[2 * nt] = beta_sign;
      ar[2 * nt + 1] = -beta_sign;
      ar[2 * nt + 2] = omega;
      lp_h_[static_cast<std::size_t>(row)] = rhs;
      ++row;
    };
    for (const int v : span_idx_) {
      coords(v, &z, a);
      put(a, 1, -1, 0, beta0 - z);  // below the plane
      put(a, -1, 1, 1, z - zmin);   // within w of it
    }
    for (const int q : lp_rows_) {
      coords(q, &z, a);
      put(a, 1, -1, 0, 1 + beta0 - z);  // at most tl above it
    }
    for (int j = 0; j < 2 * nt; ++j) {  // |t_j| <= kTilt
      LD* ar = lp_a_.data() + static_cast<std::size_t>(row) * k;
      ar[j] = 1;
      lp_h_[static_cast<std::size_t>(row)] = kTilt;
      ++row;
    }
    lp_a_[static_cast<std::size_t>(row) * k + 2 * nt + 2] = 1;  // omega <= w0
    lp_h_[static_cast<std::size_t>(row)] = w0;
    LD obj[2 * detail::kHullMaxDim + 3] = {};
    obj[2 * nt + 2] = 1;
    LD y[2 * detail::kHullMaxDim + 3] = {};
    detail::maximize_lp_from_origin(m, k, lp_a_.data(), lp_h_.data(), obj, y, lp_tab_, lp_basis_);
    if (!(y[2 * nt + 2] > 0)) return false;  // no thinner slab than at t = 0
    LD norm = 0;
    for (int i = 0; i < d; ++i) {
      nrm[i] = n0[i];
      for (int j = 0; j < nt; ++j) nrm[i] += (tl / r) * (y[j] - y[nt + j]) * e[j][i];
      norm += nrm[i] * nrm[i];
    }
    norm = std::sqrt(norm);
    for (int i = 0; i < d; ++i) nrm[i] /= norm;
    LD top = -std::numeric_limits<LD>::infinity();
    for (const int v : span_idx_) top = std::max(top, plane_distance(v, nrm, 0, d));
    for (int q = 0; q < engine_.num_points(); ++q)
      top = std::max(top, plane_distance(q, nrm, 0, d) - tl);
    *off = top;
    return true;
  }

  /// Step 6 (a fragment that no group's plane holds and that joins no neighbour): hands each
  /// simplex of group g to an adjacent group whose plane holds the simplex's vertices, with the
  /// group's own and those of the simplices it already took, within a slab of 0.99 tol that
  /// includes the plane (the rule of group_by_seed_planes), or within the group's own spread
  /// if that is wider. A simplex whose free neighbours are
  /// g's own simplices follows one that was handed on; of several groups, the thinnest slab
  /// wins. All or nothing: true if every simplex of g found a group (g and the groups that
  /// took its simplices are marked in joined_). The planes stay, so every input point stays
  /// within tol above them. O(k² d²) for k simplices (a fragment has a few).
  bool dissolve_fragment(int g, int d, Real tol) {
    using LD = long double;
    const LD limit = 0.99L * static_cast<LD>(tol);
    const int b0 = group_begin_[g], k = group_begin_[g + 1] - b0;
    dest_.assign(static_cast<std::size_t>(k), -1);
    slabs_.clear();  // the groups taking simplices: (group, lowest, highest distance)
    const auto slab_of = [&](int h) -> std::size_t {
      for (std::size_t i = 0; i < slabs_.size(); ++i)
        if (slabs_[i].group == h) return i;
      Slab e{h, 0, 0};
      group_slab(h, d, &e.lo, &e.hi);
      slabs_.push_back(e);
      return slabs_.size() - 1;
    };
    int open = k;
    for (bool progress = true; open > 0 && progress;) {
      progress = false;
      for (int i = 0; i < k; ++i) {
        if (dest_[static_cast<std::size_t>(i)] >= 0) continue;
        const int f = simp_[gsimp_[b0 + i]];
        const int* v = engine_.fverts(f);
        const int* nb = engine_.fnbrs(f);
        int best = -1;
        LD best_lo = 0, best_hi = 0;
        for (int j = 0; j < d; ++j) {
          const int a = loc_[nb[j]];
          int h = group_[a];
          if (h == g) {  // a simplex of g: the group it went to, if any
            int at = 0;
            while (gsimp_[b0 + at] != a) ++at;
            h = dest_[static_cast<std::size_t>(at)];
            if (h < 0) continue;
          } else if (cannot_join(h) || gflat_[static_cast<std::size_t>(h)]) {
            continue;
          }
          const Slab e = slabs_[slab_of(h)];
          // (a group whose own vertices spread a little more keeps that spread)
          const LD allowed = std::max(limit, e.hi - e.lo);
          LD lo = e.lo, hi = e.hi;
          for (int c = 0; c < d && hi - lo <= allowed; ++c) {
            const LD x = group_plane_distance(v[c], h, d);
            lo = std::min(lo, x);
            hi = std::max(hi, x);
          }
          if (hi - lo <= allowed && (best < 0 || hi - lo < best_hi - best_lo)) {
            best = h;
            best_lo = lo;
            best_hi = hi;
          }
        }
        if (best < 0) continue;
        Slab& e = slabs_[slab_of(best)];
        e.lo = best_lo;
        e.hi = best_hi;
        dest_[static_cast<std::size_t>(i)] = best;
        --open;
        progress = true;
      }
    }
    if (open > 0) return false;
    // (no simplex outside g has a parent in g: g is one union-find class)
    for (int i = 0; i < k; ++i) {
      const int h = dest_[static_cast<std::size_t>(i)];
      parent_[gsimp_[b0 + i]] = find(gsimp_[group_begin_[h]]);
      joined_[static_cast<std::size_t>(h)] = std::max<unsigned char>(joined_[h], 1);
    }
    joined_[static_cast<std::size_t>(g)] = 2;
    return true;
  }

  /// Step 6 (a fragment with fewer than d extreme vertices that no group's plane holds, that
  /// joins no neighbour and whose simplices no neighbours take): g is no facet, since its
  /// extreme vertices do not span a hyperplane, and it joins an adjacent group h whose normal
  /// agrees with g's and whose plane holds those vertices together with h's own within a slab
  /// of 0.99 tol that includes the plane (or within h's own spread, if wider). Of those, the
  /// plane nearest to all of g's vertices wins (the least spread of g's and h's vertices
  /// together). The group keeps h's plane, which holds every input point; g's dropped vertices
  /// may lie further below it (they are no hull vertices; those more than tol off are marked
  /// in off_plane_, so that 6b and 6c do not restore them). Qhull merges its degenerate facets (too
  /// few neighbours) and redundant ones (vertices a subset of a neighbour's) into a neighbour in
  /// the same spirit. True if g joined a group (both are marked in joined_). O(neighbours ·
  /// vertices · d).
  bool merge_degenerate(int g, int d, Real tol, Real span_tol) {
    using LD = long double;
    const LD limit = 0.99L * static_cast<LD>(tol);
    const LD* ng = gnormal_.data() + static_cast<std::size_t>(g) * d;
    int best = -1;
    LD best_spread = 0;
    for_each_joinable_neighbour(g, d, [&](int h) {
      if (gflat_[static_cast<std::size_t>(h)]) return;
      const LD* nh = gnormal_.data() + static_cast<std::size_t>(h) * d;
      LD cs = 0;
      for (int i = 0; i < d; ++i) cs += ng[i] * nh[i];
      if (!(cs > 0.5L)) return;
      LD lo = 0, hi = 0;
      group_slab(h, d, &lo, &hi);
      const LD allowed = std::max(limit, hi - lo);
      LD all_lo = lo, all_hi = hi;  // with g's dropped vertices
      for (int t = gvbegin_[g]; t < gvbegin_[g + 1]; ++t) {
        const LD x = group_plane_distance(gv_[t], h, d);
        all_lo = std::min(all_lo, x);
        all_hi = std::max(all_hi, x);
        if (redundant_[gv_[t]]) continue;
        lo = std::min(lo, x);
        hi = std::max(hi, x);
        if (!(hi - lo <= allowed)) return;
      }
      // a dropped vertex that h's plane leaves more than tol off must stay dropped: not one
      // whose incident normals, with h's for g's, would span R^d (it would be listed on the
      // union, more than tol off its plane; found with the span test of session 21)
      for (int t = gvbegin_[g]; t < gvbegin_[g + 1]; ++t) {
        const int v = gv_[t];
        if (redundant_[v] && !(std::abs(group_plane_distance(v, h, d)) <= tol) &&
            extreme_after_join(v, g, h, d, span_tol))
          return;
      }
      if (best < 0 || all_hi - all_lo < best_spread) {
        best = h;
        best_spread = all_hi - all_lo;
      }
    });
    if (best < 0) return false;
    for (int t = gvbegin_[g]; t < gvbegin_[g + 1]; ++t) {
      const int v = gv_[t];
      if (redundant_[v] && !(std::abs(group_plane_distance(v, best, d)) <= tol))
        off_plane_[static_cast<std::size_t>(v)] = 1;
    }
    // (a seeded group's root is the seed whose plane the group takes: best's)
    parent_[find(gsimp_[group_begin_[g]])] = find(gsimp_[group_begin_[best]]);
    joined_[static_cast<std::size_t>(g)] = 2;
    joined_[static_cast<std::size_t>(best)] = 1;
    return true;
  }

  /// Greedy residuals above this many flat_tol_ mark a group as far from flat: the SVD of
  /// centred_span() is skipped (facet_spans(), the sliver round of step 6).
  static constexpr Real kFarFromFlat = 64;

  /// Rounds of join_on_one_hyperplane() at most (a join is deferred to the next round when a
  /// group it changes is changed by an earlier join of the round).
  static constexpr int kMaxHyperplaneRounds = 4;

  /// Step 6, after the other rules (bug B25): a group g joins an adjacent group h that lies on
  /// the same hyperplane, that is when their unit normals differ by at most span_tol (or by
  /// 64 eps of Scalar, the checker's rule, if that is wider) and h's plane holds every vertex
  /// of g, extreme or dropped, within tol on either side. Of such neighbours the one whose
  /// plane is nearest to g's vertices wins, and the join must keep every group a facet and
  /// list no vertex more than tol off its plane (join_keeps_facets()). The union keeps h's
  /// plane, which holds every input point. A join changes no group's plane and only the
  /// incident groups of the union's vertices, so the grouping (steps 2-3) is rebuilt, the
  /// planes are carried over, and step 5 is redone for the union's vertices only; two joins
  /// of one round change disjoint sets of groups. True if a group joined. O(s d) for the scan
  /// of the ridges, plus O(vertices · incidences · d²) per candidate pair.
  bool join_on_one_hyperplane(int* num_groups, int s, int n, int d, Real tol, Real span_tol,
                              bool* span_dropped, bool* any_redundant) {
    using LD = long double;
    // (normals agree within span_tol, or within 64 eps of Scalar where that is wider: float
    // normals are rounded to ~1e-7, while span_tol is at most 1e-6)
    const LD agree = std::max(static_cast<LD>(span_tol),
                              64 * static_cast<LD>(std::numeric_limits<Scalar>::epsilon()));
    const LD span2 = agree * agree;
    // candidate pairs: adjacent groups whose normals agree, both ways, from one scan of the
    // simplices' ridges (rare; cheaper than each group's walk over its neighbours). (Only
    // seeded builds get here, and step 4 marks no seeded group flat: gflat_ is all 0.)
    hyper_pairs_.clear();
    for (int a = 0; a < s; ++a) {
      const int g = group_[a];
      const int* nb = engine_.fnbrs(simp_[a]);
      const LD* ng = gnormal_.data() + static_cast<std::size_t>(g) * d;
      for (int k = 0; k < d; ++k) {
        const int h = group_[loc_[nb[k]]];
        if (h <= g) continue;
        const LD* nh = gnormal_.data() + static_cast<std::size_t>(h) * d;
        LD dn = 0;
        int i = 0;
        for (; i < d && dn <= span2; ++i) dn += (ng[i] - nh[i]) * (ng[i] - nh[i]);
        if (i < d || !(dn <= span2)) continue;
        hyper_pairs_.emplace_back(g, h);
        hyper_pairs_.emplace_back(h, g);
      }
    }
    if (hyper_pairs_.empty()) return false;
    std::sort(hyper_pairs_.begin(), hyper_pairs_.end());
    hyper_pairs_.erase(std::unique(hyper_pairs_.begin(), hyper_pairs_.end()), hyper_pairs_.end());
    joined_.assign(static_cast<std::size_t>(*num_groups), 0);
    const unsigned changed = next_group_stamp();  // the groups this round's joins change
    bool any = false;
    for (std::size_t j = 0; j < hyper_pairs_.size();) {
      const int g = hyper_pairs_[j].first;
      const std::size_t first = j;
      while (j < hyper_pairs_.size() && hyper_pairs_[j].first == g) ++j;
      if (cannot_join(g)) continue;
      int best = -1;
      LD best_dev = static_cast<LD>(tol);
      for (std::size_t q = first; q < j; ++q) {
        const int h = hyper_pairs_[q].second;
        if (cannot_join(h)) continue;
        LD dev = 0;
        for (int t = gvbegin_[g]; t < gvbegin_[g + 1] && dev <= best_dev; ++t)
          dev = std::max(dev, std::abs(group_plane_distance(gv_[t], h, d)));
        if (dev <= best_dev && (best < 0 || dev < best_dev)) {
          best = h;
          best_dev = dev;
        }
      }
      if (best < 0 || !join_keeps_facets(g, best, d, tol, span_tol)) continue;
      // the groups on the union's vertices: none may have been changed by this round's joins
      bool clash = false;
      for (const int v : union_)
        for (int w = vbegin_[v]; w < vbegin_[v + 1] && !clash; ++w)
          clash = nmark_[static_cast<std::size_t>(incid_[static_cast<std::size_t>(w)])] == changed;
      if (clash) continue;
      for (const int v : union_)
        for (int w = vbegin_[v]; w < vbegin_[v + 1]; ++w)
          nmark_[static_cast<std::size_t>(incid_[static_cast<std::size_t>(w)])] = changed;
      for (const int v : off_marks_) off_plane_[static_cast<std::size_t>(v)] = 1;
      // (a seeded group's root is the seed whose plane the group takes: best's)
      parent_[find(gsimp_[group_begin_[g]])] = find(gsimp_[group_begin_[best]]);
      joined_[static_cast<std::size_t>(g)] = 2;
      joined_[static_cast<std::size_t>(best)] = 1;
      any = true;
    }
    if (!any) return false;
    // steps 2-3 again; each group's plane is its root's, as step 4 would take it
    prev_group_.swap(group_);
    prev_normal_.swap(gnormal_);
    prev_offset_.swap(goffset_);
    *num_groups = bucket_groups(s, n);
    gnormal_.resize(static_cast<std::size_t>(*num_groups) * d);
    goffset_.resize(static_cast<std::size_t>(*num_groups));
    gflat_.assign(static_cast<std::size_t>(*num_groups), 0);  // (seeded: none is flat)
    touched_groups_.clear();
    for (int g = 0; g < *num_groups; ++g) {
      const int old = prev_group_[find(gsimp_[group_begin_[g]])];
      for (int i = 0; i < d; ++i)
        gnormal_[static_cast<std::size_t>(g) * d + i] =
            prev_normal_[static_cast<std::size_t>(old) * d + i];
      goffset_[static_cast<std::size_t>(g)] = prev_offset_[static_cast<std::size_t>(old)];
      if (joined_[static_cast<std::size_t>(old)] == 1) touched_groups_.push_back(g);
    }
    // step 5 for the vertices of the unions (every other vertex keeps its incident groups,
    // in the same order, and their planes)
    bucket_incidences(n, *num_groups);
    for (const int g : touched_groups_)
      for (int t = gvbegin_[g]; t < gvbegin_[g + 1]; ++t) {
        const int v = gv_[t];
        redundant_[static_cast<std::size_t>(v)] = extreme_vertex(v, d, false, span_tol) ? 0 : 1;
      }
    dropped_kinds(n, d, false, span_dropped, any_redundant);
    return true;
  }

  /// join_on_one_hyperplane(): whether joining group g into h (h's plane kept) keeps every
  /// group that is a facet a facet. A vertex of the union loses g from its incident groups (h
  /// stands for the union, in the place of the first of the two), so a shared vertex lies on one
  /// group fewer: it may be dropped (step 5) or no longer be restorable (6b). A vertex more
  /// than tol off h's plane (a dropped vertex of a merge_degenerate() group) must not be
  /// extreme after the join; if it would be restorable it goes to off_marks_ (off_plane_ once
  /// g joins) and is not. A group is taken
  /// as a facet when its extreme vertices number d or more and span a (d-1)-flat (or are all
  /// of its vertices), or when they do with its restorable vertices (6b). The union must be
  /// one after the join, and every other group on a vertex that loses either status must stay
  /// one if it was. Leaves the union's vertices, sorted, in union_. O((|g| + |h|) ·
  /// incidences · d²).
  bool join_keeps_facets(int g, int h, int d, Real tol, Real span_tol) {
    union_.clear();  // (both vertex lists are sorted)
    std::set_union(gv_.begin() + gvbegin_[g], gv_.begin() + gvbegin_[g + 1],
                   gv_.begin() + gvbegin_[h], gv_.begin() + gvbegin_[h + 1],
                   std::back_inserter(union_));
    const std::size_t n = static_cast<std::size_t>(engine_.num_points());
    if (vstatus_.size() < n) vstatus_.resize(n);
    const auto status = [&](int v) {  // bit 0: extreme, bit 1: extreme or restorable
      return redundant_[v] ? (dropped_on_d_groups(v, d) ? 2 : 0) : 3;
    };
    lost_.clear();
    off_marks_.clear();
    for (const int v : union_) {
      const bool extreme = extreme_after_join(v, g, h, d, span_tol);
      const int m = static_cast<int>(scratch_groups_.size());
      bool restorable = m >= d && !off_plane_[static_cast<std::size_t>(v)];
      // a vertex more than tol off h's plane (one of g's dropped ones) cannot be listed
      if (m >= d && !(std::abs(group_plane_distance(v, h, d)) <= tol)) {
        if (extreme) return false;
        if (restorable) off_marks_.push_back(v);
        restorable = false;
      }
      const int after = extreme ? 3 : restorable ? 2 : 0;
      vstatus_[static_cast<std::size_t>(v)] = static_cast<unsigned char>(after);
      if ((status(v) & ~after) != 0) lost_.push_back(v);
    }
    const unsigned stamp = stamp_points(union_.data(), union_.data() + union_.size());
    const auto is_facet = [&](const int* first, const int* last, bool after) {
      for (int bit = 1; bit <= 2; ++bit) {
        span_idx_.clear();
        for (const int* t = first; t != last; ++t) {
          const bool changes = after && pmark_[static_cast<std::size_t>(*t)] == stamp;
          const int st = changes ? vstatus_[static_cast<std::size_t>(*t)] : status(*t);
          if (st & bit) span_idx_.push_back(*t);
        }
        const int m = static_cast<int>(span_idx_.size());
        if (m >= d && (m == last - first || facet_spans(span_idx_.data(), m, d, tol))) return true;
      }
      return false;
    };
    if (!is_facet(union_.data(), union_.data() + union_.size(), true)) return false;
    for (const int v : lost_)
      for (int w = vbegin_[v]; w < vbegin_[v + 1]; ++w) {
        const int f = incid_[static_cast<std::size_t>(w)];
        if (f == g || f == h) continue;
        const int* first = gv_.data() + gvbegin_[f];
        const int* last = gv_.data() + gvbegin_[f + 1];
        if (is_facet(first, last, false) && !is_facet(first, last, true)) return false;
      }
    return true;
  }

  /// Steps 6 and 7: whether vertex v would be extreme (step 5) once g joins h: its incident
  /// groups with the union for g and h (left in scratch_groups_) number d or more and their
  /// normals span R^d. The incident groups are sorted by id, and the union takes the place of
  /// the first of g and h, as bucket_groups() numbers it, so that step 5's Gram–Schmidt sees
  /// the same order. O(incidences · d²).
  bool extreme_after_join(int v, int g, int h, int d, Real span_tol) {
    scratch_groups_.clear();
    const int union_slot = std::min(g, h);
    bool placed = false;
    for (int w = vbegin_[v]; w < vbegin_[v + 1]; ++w) {
      const int x = incid_[static_cast<std::size_t>(w)];
      if (!placed && x >= union_slot) {
        scratch_groups_.push_back(h);
        placed = true;
      }
      if (x != g && x != h) scratch_groups_.push_back(x);
    }
    const int m = static_cast<int>(scratch_groups_.size());
    return m >= d && !off_plane_[static_cast<std::size_t>(v)] &&
           group_normals_span(scratch_groups_.data(), m, d, span_tol);
  }

  /// Step 6: the slab of group h's vertices about its plane (gnormal_, goffset_), the plane
  /// itself included: *lo <= 0 <= *hi.
  void group_slab(int h, int d, long double* lo, long double* hi) const {
    *lo = 0;
    *hi = 0;
    for (int t = gvbegin_[h]; t < gvbegin_[h + 1]; ++t) {
      const long double x = group_plane_distance(gv_[t], h, d);
      *lo = std::min(*lo, x);
      *hi = std::max(*hi, x);
    }
  }

  /// Step 6c: for adjacent groups f, g of which g has no extreme vertex more than tol/2 below
  /// f's plane, g keeps its dropped vertex (step 5: on d or more groups, and within 0.99 tol
  /// of each of their planes) that lies deepest below f's plane, if deeper than 0.625 tol.
  /// O(S d m).
  void restore_distinguishing_vertices(int d, Real tol) {
    using LD = long double;
    const LD tl = static_cast<LD>(tol);
    const auto below = [&](int v, int g) { return -group_plane_distance(v, g, d); };
    const int num_groups = static_cast<int>(group_begin_.size()) - 1;
    for (int g = 0; g < num_groups; ++g) {
      const int* gb = gv_.data() + gvbegin_[g];
      const int* ge = gv_.data() + gvbegin_[g + 1];
      if (std::none_of(gb, ge, [&](int v) { return dropped_on_d_groups(v, d); }))
        continue;  // nothing to restore
      // each neighbour f of g: whether g has an extreme vertex more than tol/2 below f's
      // plane (f's side is tested when f's turn comes)
      for_each_neighbour(g, d, [&](int f) {
        bool deep = false;
        for (int t = gvbegin_[g]; t < gvbegin_[g + 1] && !deep; ++t)
          deep = !redundant_[gv_[t]] && below(gv_[t], f) > tl / 2;
        if (deep) return;
        int pick = -1;
        LD depth = 0.625L * tl;
        for (int t = gvbegin_[g]; t < gvbegin_[g + 1]; ++t) {
          const int v = gv_[t];
          if (!dropped_on_d_groups(v, d)) continue;
          const LD e = below(v, f);
          if (!(e > depth)) continue;
          bool on = true;
          for (int w = vbegin_[v]; w < vbegin_[v + 1] && on; ++w)
            on = std::abs(below(v, incid_[static_cast<std::size_t>(w)])) <= 0.99L * tl;
          if (on) {
            pick = v;
            depth = e;
          }
        }
        if (pick >= 0) redundant_[static_cast<std::size_t>(pick)] = 0;
      });
    }
  }

  /// A fresh stamp for `marks` (at least `size` entries; all cleared when the counter wraps).
  static unsigned next_stamp(std::vector<unsigned>& marks, unsigned& stamp, std::size_t size) {
    if (marks.size() < size) marks.assign(size, 0);
    if (++stamp == 0) {
      std::fill(marks.begin(), marks.end(), 0);
      stamp = 1;
    }
    return stamp;
  }

  /// A fresh stamp for nmark_ (per group: the stamp of its last visit).
  unsigned next_group_stamp() { return next_stamp(nmark_, stamp_, group_begin_.size() - 1); }

  /// Calls fn(h) once for every group h adjacent to group g through a simplex ridge.
  template <typename Fn>
  void for_each_neighbour(int g, int d, Fn&& fn) {
    const unsigned stamp = next_group_stamp();
    nmark_[static_cast<std::size_t>(g)] = stamp;
    for (int t = group_begin_[g]; t < group_begin_[g + 1]; ++t) {
      const int* nb = engine_.fnbrs(simp_[gsimp_[t]]);
      for (int k = 0; k < d; ++k) {
        const int h = group_[loc_[nb[k]]];
        if (nmark_[static_cast<std::size_t>(h)] == stamp) continue;
        nmark_[static_cast<std::size_t>(h)] = stamp;
        fn(h);
      }
    }
  }

  /// Step 6: for_each_neighbour() over the neighbours that can join in this pass.
  template <typename Fn>
  void for_each_joinable_neighbour(int g, int d, Fn&& fn) {
    for_each_neighbour(g, d, [&](int h) {
      if (!cannot_join(h)) fn(h);
    });
  }

  /// Stamps the points [first, last) in pmark_ with a fresh stamp, which it returns.
  unsigned stamp_points(const int* first, const int* last) {
    const unsigned stamp =
        next_stamp(pmark_, pstamp_, static_cast<std::size_t>(engine_.num_points()));
    for (const int* v = first; v != last; ++v) pmark_[static_cast<std::size_t>(*v)] = stamp;
    return stamp;
  }

  /// merge_overlapping(): group g was joined to another in this pass, or is a split simplex.
  bool cannot_join(int g) const {
    return joined_[static_cast<std::size_t>(g)] ||
           split_[static_cast<std::size_t>(gsimp_[group_begin_[g]])];
  }

  /// merge_overlapping(): fits one plane to group g and the groups cand_ (their vertices go
  /// to span_idx_) and lets the adjacent groups coplanar with it join (cand_ grows), up to
  /// four rounds. True if the result holds every vertex within 0.75 tol of the plane
  /// nrmᵀx = *mid and no input point more than tol above it, and borders no coplanar group.
  bool fit_union(int g, int d, Real tol, long double* nrm, long double* mid) {
    using LD = long double;
    // One plane for g and its overlapping neighbours. Adjacent groups coplanar with it
    // (within tol/2 either way) join too, and the plane is fitted again, so that the joined
    // group stays distinct from every group it borders.
    for (int round = 0; round < 4; ++round) {
      span_idx_.assign(gv_.begin() + gvbegin_[g], gv_.begin() + gvbegin_[g + 1]);
      for (const int h : cand_)
        span_idx_.insert(span_idx_.end(), gv_.begin() + gvbegin_[h], gv_.begin() + gvbegin_[h + 1]);
      std::sort(span_idx_.begin(), span_idx_.end());
      span_idx_.erase(std::unique(span_idx_.begin(), span_idx_.end()), span_idx_.end());
      const int m = static_cast<int>(span_idx_.size());
      int sub[detail::kHullMaxDim] = {};
      select_subset(span_idx_.data(), m, d, sub);
      accurate_normal(sub, d, nrm);
      LD lo = 0, hi = 0;
      long_double_spread(span_idx_.data(), m, d, nrm, &lo, &hi);
      if (hi - lo > static_cast<LD>(tol) / 4) {
        least_squares_normal(span_idx_.data(), m, d, nrm);
        long_double_spread(span_idx_.data(), m, d, nrm, &lo, &hi);
      }
      // within 1.5 tol of each other: within 0.75 tol of the middle plane, which the group
      // takes (the margin absorbs the rounding of the Scalar output)
      if (!(hi - lo <= 1.5L * static_cast<LD>(tol))) return false;
      const Real* c = engine_.interior();
      LD side = 0;
      for (int i = 0; i < d; ++i) side += nrm[i] * static_cast<LD>(c[i]);
      if (side > 0.5L * (lo + hi)) {
        for (int i = 0; i < d; ++i) nrm[i] = -nrm[i];
        const LD t = lo;
        lo = -hi;
        hi = -t;
      }
      *mid = 0.5L * (lo + hi);
      if (!plane_holds_points(nrm, *mid, d, tol)) return false;
      const int added = join_coplanar_neighbours(g, nrm, *mid, d, tol);
      if (added < 0) return false;
      if (added == 0) return true;
    }
    return false;
  }

  /// merge_overlapping(): appends to cand_ the groups adjacent to g or to cand_ that are not
  /// distinct from the union (vertices span_idx_) on the plane nrmᵀx = off: one of them has
  /// no vertex more than tol/2 below the other's plane. Returns how many were appended, or -1
  /// if such a group cannot join (split, or joined elsewhere in this pass).
  int join_coplanar_neighbours(int g, const long double* nrm, long double off, int d, Real tol) {
    using LD = long double;
    const LD half = static_cast<LD>(tol) / 2;
    const std::size_t before = cand_.size();
    // each group once per call: the union's members and the neighbours seen get the stamp
    next_group_stamp();
    nmark_[g] = stamp_;
    for (std::size_t u = 0; u < before; ++u) nmark_[cand_[u]] = stamp_;
    for (std::size_t u = 0; u <= before; ++u) {
      const int grp = u == before ? g : cand_[u];
      for (int t = group_begin_[grp]; t < group_begin_[grp + 1]; ++t) {
        const int* nb = engine_.fnbrs(simp_[gsimp_[t]]);
        for (int k = 0; k < d; ++k) {
          const int h = group_[loc_[nb[k]]];
          if (nmark_[h] == stamp_) continue;
          nmark_[h] = stamp_;
          // distinct if some vertex of h lies more than tol/2 under the union's plane and
          // some vertex of the union more than tol/2 under h's plane
          const bool deep_h = any_below(gv_.data() + gvbegin_[h], gvbegin_[h + 1] - gvbegin_[h],
                                        nrm, off, d, half, false);
          const bool deep_u =
              deep_h && any_below(span_idx_.data(), static_cast<int>(span_idx_.size()),
                                  gnormal_.data() + static_cast<std::size_t>(h) * d,
                                  goffset_[static_cast<std::size_t>(h)], d, half, false);
          if (deep_h && deep_u) continue;
          if (cannot_join(h)) return -1;
          cand_.push_back(h);
        }
      }
    }
    return static_cast<int>(cand_.size() - before);
  }

  /// Step 6: joins adjacent groups whose planes (gnormal_, goffset_) are equal bit for bit;
  /// true if any were joined. O(S·d), one comparison per simplex ridge between groups in the
  /// common case.
  bool merge_equal_planes(int d) {
    bool merged = false;
    const int s = static_cast<int>(simp_.size());
    for (int a = 0; a < s; ++a) {
      const int ga = group_[a];
      const int* nbr = engine_.fnbrs(simp_[a]);
      for (int k = 0; k < d; ++k) {
        const int b = loc_[nbr[k]];
        const int gb = group_[b];
        if (gb <= ga) continue;  // each pair of groups from its lower side
        const long double* na = gnormal_.data() + static_cast<std::size_t>(ga) * d;
        const long double* nb = gnormal_.data() + static_cast<std::size_t>(gb) * d;
        if (!std::equal(na, na + d, nb) || goffset_[ga] != goffset_[gb]) continue;
        const int ra = find(a), rb = find(b);
        if (ra == rb) continue;
        parent_[rb] = ra;  // a seeded group's root is its seed: ra's plane, equal to rb's
        joined_[static_cast<std::size_t>(ga)] = 1;
        joined_[static_cast<std::size_t>(gb)] = 1;
        merged = true;
      }
    }
    return merged;
  }

  /// Whether a vertex of the ridge of engine facet f opposite its slot k was dropped in step 5.
  bool ridge_lost_vertex(int f, int k) const {
    const int* v = engine_.fverts(f);
    for (int i = 0; i < engine_.dim(); ++i)
      if (i != k && redundant_[static_cast<std::size_t>(v[i])]) return true;
    return false;
  }

  /// Whether the sorted index lists a and b have at least `need` elements in common.
  static bool share_at_least(const std::vector<int>& a, const std::vector<int>& b, int need) {
    int common = 0;
    auto i = a.begin(), j = b.begin();
    while (i != a.end() && j != b.end() && common < need) {
      if (*i < *j) {
        ++i;
      } else if (*j < *i) {
        ++j;
      } else {
        ++common;
        ++i;
        ++j;
      }
    }
    return common >= need;
  }

  /// Index of neighbour g in engine facet f's neighbour list (the slot of f's vertex opposite
  /// their shared ridge).
  int ridge_slot(int f, int g) const {
    const int* nb = engine_.fnbrs(f);
    int l = 0;
    while (l < engine_.dim() && nb[l] != g) ++l;
    GRASPKIT_DEMAND(l < engine_.dim());
    return l;
  }

  /// +1 or −1: the parity of the permutation that sorts engine facet f's vertex list (the
  /// tolerance-based engine stores [p, sorted ridge], the exact constructions sorted lists).
  int list_parity(int f) const {
    const int* v = engine_.fverts(f);
    const int d = engine_.dim();
    int inversions = 0;
    for (int i = 0; i < d; ++i)
      for (int j = i + 1; j < d; ++j) inversions += v[i] > v[j] ? 1 : 0;
    return inversions % 2 == 0 ? 1 : -1;
  }

  /// Position of engine facet f's vertex in slot k within its sorted vertex list.
  int vertex_rank(int f, int k) const {
    const int* v = engine_.fverts(f);
    int rank = 0;
    for (int i = 0; i < engine_.dim(); ++i) rank += v[i] < v[k] ? 1 : 0;
    return rank;
  }

  /// Volume enclosed by the simplicial surface (step 8): the sum of the signed cones
  /// det[v_1 − c, ..., v_d − c] / d! over the simplices (vertices in sorted order), each with
  /// the sign that orients the closed surface consistently. By the divergence theorem this is
  /// exact for any closed oriented surface, whatever c, so a fold of a coplanar patch or a
  /// sliver whose plane was inherited counts with its true sign instead of twice (bug B11).
  /// Orientations spread from the simplex with the largest |det| (sign chosen to make its
  /// cone positive) across ridges: simplices f and g that omit the vertices of sorted ranks k
  /// and l induce opposite orientations on their shared ridge (the same ordered vertex list
  /// in both) iff s_g = −(−1)^(k+l) s_f. Returns −1 if the orientations conflict or the
  /// surface is not connected (not seen). `have_dets`: sdet_ already holds each simplex's
  /// det[v − c] (group_by_seed_planes, d >= 4). An exact hull needs no orientation pass: its
  /// triangulation is convex, so every cone from c is positive.
  Real oriented_volume(int d, const Real* c, bool have_dets, bool exact) {
    const int s = static_cast<int>(simp_.size());
    sdet_.resize(static_cast<std::size_t>(s));
    Real fact = 1;
    for (int k = 2; k <= d; ++k) fact *= k;
    if (exact) {
      // an exact hull's triangulation is convex with c strictly inside: every cone is
      // positive, whatever the vertex order
      Real vol = 0;
      for (int a = 0; a < s; ++a)
        vol += std::abs(have_dets ? sdet_[static_cast<std::size_t>(a)] : simplex_det(a, d, c));
      return vol / fact;
    }
    osign_.assign(static_cast<std::size_t>(s), 0);
    rank_.resize(static_cast<std::size_t>(s) * d);
    int start = 0;
    for (int a = 0; a < s; ++a) {
      // slot ranks within the sorted vertex list, and the det over that list
      int* r = rank_.data() + static_cast<std::size_t>(a) * d;
      for (int i = 0; i < d; ++i) r[i] = vertex_rank(simp_[a], i);
      // (group_by_seed_planes left det[v − c] over the engine's vertex order in sdet_)
      const Real det = have_dets ? sdet_[static_cast<std::size_t>(a)] : simplex_det(a, d, c);
      sdet_[static_cast<std::size_t>(a)] = list_parity(simp_[a]) * det;
      if (std::abs(sdet_[static_cast<std::size_t>(a)]) >
          std::abs(sdet_[static_cast<std::size_t>(start)]))
        start = a;
    }
    if (s == 0 || !(std::abs(sdet_[static_cast<std::size_t>(start)]) > 0)) return -1;
    osign_[static_cast<std::size_t>(start)] = sdet_[static_cast<std::size_t>(start)] > 0 ? 1 : -1;
    queue_.assign(1, start);
    for (std::size_t i = 0; i < queue_.size(); ++i) {
      const int a = queue_[i];
      const int f = simp_[a];
      const int* nb = engine_.fnbrs(f);
      const int sa = osign_[static_cast<std::size_t>(a)];
      for (int k = 0; k < d; ++k) {
        const int b = loc_[nb[k]];
        const int ks = rank_[static_cast<std::size_t>(a) * d + k];
        const int ls = rank_[static_cast<std::size_t>(b) * d + ridge_slot(nb[k], f)];
        const signed char sb = static_cast<signed char>((ks + ls) % 2 == 0 ? -sa : sa);
        if (osign_[static_cast<std::size_t>(b)] == 0) {
          osign_[static_cast<std::size_t>(b)] = sb;
          queue_.push_back(b);
        } else if (osign_[static_cast<std::size_t>(b)] != sb) {
          return -1;
        }
      }
    }
    if (static_cast<int>(queue_.size()) != s) return -1;  // not connected
    Real vol = 0;
    for (int a = 0; a < s; ++a)
      vol += osign_[static_cast<std::size_t>(a)] * sdet_[static_cast<std::size_t>(a)];
    return vol / fact;
  }

  /// The volume as sessions 1–8 computed it: per facet the smaller of two upper bounds of its
  /// cone, the sum of its simplices' |det| / d! (overlapping folds count twice) and, for a
  /// folded group, the cone over the hull of its vertices in its plane (a non-convex group
  /// counts its concavities). Used only if oriented_volume() finds no consistent orientation.
  Real facet_cone_volume(int num_groups, int d, const Real* c, Real tol, bool seeded, bool exact,
                         const QuickhullOptions<Scalar>& options) {
    Real vol = 0;
    Real fact = 1;
    for (int k = 2; k <= d; ++k) fact *= k;
    for (int g = 0; g < num_groups; ++g) {
      Real cones = 0;
      for (int t = group_begin_[g]; t < group_begin_[g + 1]; ++t) {
        if (seeded && !exact) {  // |det| computed by group_by_seed_planes
          cones += area_[static_cast<std::size_t>(gsimp_[t])] / fact;
          continue;
        }
        cones += simplex_cone(gsimp_[t], d, c) / fact;
      }
      bool folded = false;
      for (int t = group_begin_[g]; t < group_begin_[g + 1] && !folded; ++t)
        folded = fold_[static_cast<std::size_t>(gsimp_[t])] != 0;
      if (folded) cones = std::min(cones, facet_area(g, d, tol, options) * height(g, d, c) / d);
      vol += cones;
    }
    return vol;
  }

  /// Fold test for coplanar neighbours a (ridge opposite its vertex k) and b (opposite l):
  /// the opposite vertices must lie on opposite sides of the shared ridge inside the common
  /// plane, i.e. (-1)^k sgn D_f != (-1)^l sgn D_g, with k, l and D taken over the sorted
  /// vertex lists (so the ridge has the same order in both). A fold marks both simplices
  /// (step 8's fallback then bounds the group's cone).
  void mark_fold(int a, int k, int b, int l, int d) {
    signed char& cf = orient_[static_cast<std::size_t>(a)];
    signed char& cg = orient_[static_cast<std::size_t>(b)];
    // orientations and slots of the sorted vertex lists (the tolerance-based engine stores
    // [p, sorted ridge]; before session 9 these were taken as sorted, and folds were missed)
    if (cf == 2) cf = static_cast<signed char>(orientation(simp_[a], d) * list_parity(simp_[a]));
    if (cg == 2) cg = static_cast<signed char>(orientation(simp_[b], d) * list_parity(simp_[b]));
    const int of = cf, og = cg;
    const int ks = vertex_rank(simp_[a], k), ls = vertex_rank(simp_[b], l);
    if (of == 0 || og == 0 || ((ks + ls) % 2 == 0) == (of == og)) {
      fold_[static_cast<std::size_t>(a)] = 1;
      fold_[static_cast<std::size_t>(b)] = 1;
    }
  }

  /// Step 1 by seed planes (docs/quickhull.md, "Merging by seed planes"). Every simplex's
  /// plane holds every input point within tol (exactly, up to rounding, for an exact 3-D
  /// hull), so a group that takes the plane of one of its simplices (its seed, the union-find
  /// root) contains the input, and it is a true facet when all its vertices lie within tol of
  /// that plane. Seeds in order of decreasing size (area in 3-D; in 4-D and up the volume of
  /// the cone from the interior point, which step 8 reuses) grow over unassigned neighbours
  /// while the distances of the group's vertices to the seed's plane (and the plane itself,
  /// distance 0) span at most 0.99 tol (exact: while every vertex lies within 0.99 tol below
  /// it; nothing lies above); then adjacent groups merge while one's plane holds both in the
  /// same way. Afterwards no two adjacent groups can take either plane for both.
  /// With kAccuratePlanes (step 4's redo, bug B28), an exact build's seeds marked in xplane_
  /// grow under their accurate planes instead.
  template <bool kAccuratePlanes = false>
  void group_by_seed_planes(int d, Real tol, bool exact) {
    const int s = static_cast<int>(simp_.size());
    const Real tau = Real(0.99) * tol;
    if (!exact) {
      snormal_.resize(static_cast<std::size_t>(s) * d);
      soffset_.resize(static_cast<std::size_t>(s));
    }
    // distance of vertex x to seed a's plane (exact: the engine plane, or the plane step 4
    // takes instead when that is off (xplane_))
    const auto dist = [&](int a, int x) {
      if (exact) {
        if constexpr (kAccuratePlanes) {
          const std::size_t at = static_cast<std::size_t>(a);
          if (xplane_[at])
            return static_cast<Real>(plane_distance(x, xnormal_.data() + at * d, xoffset_[at], d));
        }
        return engine_.distance(simp_[a], engine_.point(x));
      }
      const Real* nrm = snormal_.data() + static_cast<std::size_t>(a) * d;
      const Real* y = engine_.point(x);
      Real e = -soffset_[static_cast<std::size_t>(a)];
      for (int i = 0; i < d; ++i) e += nrm[i] * y[i];
      return e;
    };
    // extends [lo, hi], the distances of a group's vertices to seed a's plane, by vertex x;
    // false (and [lo, hi] unchanged) if they would span more than tau
    const auto fits = [&](int a, int x, Real* lo, Real* hi) {
      const Real e = dist(a, x);
      if (exact) return !(e < -tau);
      const Real l = std::min(*lo, e), h = std::max(*hi, e);
      if (h - l > tau) return false;
      *lo = l;
      *hi = h;
      return true;
    };
    // index of simplex a's vertex opposite the ridge it shares with neighbour f
    const auto opposite = [&](int a, int f) {
      return engine_.fverts(simp_[a])[ridge_slot(simp_[a], f)];
    };
    seeds_.resize(static_cast<std::size_t>(s));
    area_.resize(static_cast<std::size_t>(s));
    sdet_.resize(static_cast<std::size_t>(s));
    glo_.resize(static_cast<std::size_t>(s));
    ghi_.resize(static_cast<std::size_t>(s));
    if (exact) grows_.resize(static_cast<std::size_t>(s));
    for (int a = 0; a < s; ++a) {
      const int* v = engine_.fverts(simp_[a]);
      if (exact) {  // would a, as a seed, take a neighbour? (asked here in memory order)
        const int* nb = engine_.fnbrs(simp_[a]);
        bool grows = false;
        for (int k = 0; k < d && !grows; ++k)
          grows = !(dist(a, opposite(loc_[nb[k]], simp_[a])) < -tau);
        grows_[static_cast<std::size_t>(a)] = grows ? 1 : 0;
      }
      Real size = 0;
      if (d == 3) {
        Real c[3];
        detail::triangle_cross(engine_.point(v[0]), engine_.point(v[1]), engine_.point(v[2]), c);
        size = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
      } else {  // d! times the volume of the cone from the interior point (step 8 reuses it)
        const Real det = simplex_det(a, d, engine_.interior());
        sdet_[static_cast<std::size_t>(a)] = det;
        size = std::abs(det);
      }
      area_[static_cast<std::size_t>(a)] = size;
      seeds_[static_cast<std::size_t>(a)] = {size, a};
      parent_[a] = -1;
    }
    detail::sort_by_size_descending(seeds_, seeds_scratch_, seeds_counts_);  // ties by index
    for (const auto& entry : seeds_) {
      const int seed = entry.second;
      if (parent_[seed] >= 0) continue;
      parent_[seed] = seed;
      Real lo = 0, hi = 0;
      // exact: the same test as the growth's first round, so a seed that takes no neighbour
      // there stays alone (the tests in seed order missed the cache on large hulls)
      if (exact && !grows_[static_cast<std::size_t>(seed)]) {
        glo_[static_cast<std::size_t>(seed)] = ghi_[static_cast<std::size_t>(seed)] = 0;
        continue;
      }
      if (!exact) {
        seed_plane(seed, d, tol);
        const int* v = engine_.fverts(simp_[seed]);
        for (int k = 0; k < d; ++k) {
          const Real e = dist(seed, v[k]);
          lo = std::min(lo, e);
          hi = std::max(hi, e);
        }
      }
      queue_.assign(1, seed);
      for (std::size_t i = 0; i < queue_.size(); ++i) {
        const int f = simp_[queue_[i]];
        const int* nb = engine_.fnbrs(f);
        for (int k = 0; k < d; ++k) {
          const int b = loc_[nb[k]];
          // b shares a ridge with the group: only its opposite vertex is new
          if (parent_[b] >= 0 || !fits(seed, opposite(b, f), &lo, &hi)) continue;
          parent_[b] = seed;
          queue_.push_back(b);
        }
      }
      glo_[static_cast<std::size_t>(seed)] = lo;
      ghi_[static_cast<std::size_t>(seed)] = hi;
    }
    // merge adjacent groups while one's plane holds both (members listed by root)
    for (int pass = 0; pass < 16; ++pass) {
      group_begin_.assign(static_cast<std::size_t>(s) + 1, 0);
      for (int a = 0; a < s; ++a) ++group_begin_[static_cast<std::size_t>(find(a)) + 1];
      for (int a = 0; a < s; ++a) group_begin_[a + 1] += group_begin_[a];
      gsimp_.resize(static_cast<std::size_t>(s));
      cursor_.assign(group_begin_.begin(), group_begin_.end() - 1);
      for (int a = 0; a < s; ++a) gsimp_[static_cast<std::size_t>(cursor_[find(a)]++)] = a;
      // ra's plane holds all of group rb; x (b's vertex opposite the shared ridge) first
      const auto group_holds = [&](int ra, int rb, int x) {
        Real lo = glo_[static_cast<std::size_t>(ra)], hi = ghi_[static_cast<std::size_t>(ra)];
        if (!fits(ra, x, &lo, &hi)) return false;
        for (int t = group_begin_[rb]; t < group_begin_[rb + 1]; ++t) {
          const int* v = engine_.fverts(simp_[gsimp_[t]]);
          for (int k = 0; k < d; ++k)
            if (!fits(ra, v[k], &lo, &hi)) return false;
        }
        glo_[static_cast<std::size_t>(ra)] = lo;
        ghi_[static_cast<std::size_t>(ra)] = hi;
        return true;
      };
      // exact: a group of one simplex that took no neighbour in growth holds no neighbour
      // (group_holds' first test is one that growth asked)
      const auto alone = [&](int r) {
        return exact && group_begin_[r + 1] - group_begin_[r] == 1 &&
               !grows_[static_cast<std::size_t>(r)];
      };
      touched_.assign(static_cast<std::size_t>(s), 0);
      bool changed = false;
      for (int a = 0; a < s; ++a) {
        const int f = simp_[a];
        const int* nb = engine_.fnbrs(f);
        for (int k = 0; k < d; ++k) {
          const int b = loc_[nb[k]];
          if (b < a) continue;  // each pair once, both ways
          const int ra = find(a), rb = find(b);
          if (ra == rb || touched_[ra] || touched_[rb]) continue;
          if (!alone(ra) && group_holds(ra, rb, opposite(b, f))) {
            parent_[rb] = ra;
          } else if (!alone(rb) && group_holds(rb, ra, engine_.fverts(f)[k])) {
            parent_[ra] = rb;
          } else {
            continue;
          }
          touched_[ra] = touched_[rb] = 1;  // regroup before they take part again
          changed = true;
        }
      }
      if (!changed) break;
    }
    if (exact) return;  // an exact hull's triangles do not fold
    for (int a = 0; a < s; ++a) {
      const int* nb = engine_.fnbrs(simp_[a]);
      for (int k = 0; k < d; ++k) {
        const int b = loc_[nb[k]];
        if (b <= a || find(a) != find(b)) continue;
        mark_fold(a, k, b, ridge_slot(simp_[b], simp_[a]), d);
      }
    }
  }

  /// True if the ridge of engine facet f opposite its slot k (d − 1 vertices) spans a
  /// (d − 2)-flat by more than tol (points_span). Facet vertex lists are sorted, so both
  /// facets on a ridge compute the same answer.
  bool ridge_spans(int f, int k, int d, Real tol) {
    const int* v = engine_.fverts(f);
    int idx[detail::kHullMaxDim];
    int m = 0;
    for (int i = 0; i < d; ++i)
      if (i != k) idx[m++] = v[i];
    return points_span(idx, m, d - 2, tol);
  }

  /// Steps 6 and 6b: whether the m points idx (a group's extreme vertices) span a
  /// (d-1)-flat as a facet must: points_span() at tol, and centred_span() unless every greedy
  /// residual exceeds 64 flat_tol_ (far from flat; the SVD runs only for thin groups).
  bool facet_spans(const int* idx, int m, int d, Real tol) {
    const Real r = greedy_residual(idx, m, d - 1, tol);
    if (!(r > tol)) return false;
    if (!sliver_rules_ || r > kFarFromFlat * flat_tol_ || centred_span(idx, m, d)) return true;
    sliver_rules_used_ = true;
    return false;
  }

  /// Whether the m points idx span a (d-1)-flat by more than flat_tol_ in the
  /// root-mean-square sense of the hull checker: the second-smallest singular value of the
  /// centred points exceeds flat_tol_ (the smallest is their spread across the facet's
  /// hyperplane). The greedy test of points_span() can pass on a group that this fails:
  /// the corners of a unit square, one lifted 1.2 tol within the hyperplane, have greedy
  /// residuals of 1.41 and 0.71 side lengths and then of 1.2 tol, but a centred singular
  /// value of 0.6 tol. The singular values of centred_factor()'s R (one-sided Jacobi).
  /// O(m d² + d³).
  bool centred_span(const int* idx, int m, int d) const {
    using LD = long double;
    if (m < d) return false;
    LD r[detail::kHullMaxDim * detail::kHullMaxDim] = {};
    centred_factor(idx, m, d, r);
    LD sv[detail::kHullMaxDim];
    detail::singular_values(r, d, sv);
    // the second-smallest (singular_values() leaves them in no particular order)
    LD least = sv[0], second = std::numeric_limits<LD>::infinity();
    for (int i = 1; i < d; ++i) {
      if (sv[i] < least) {
        second = least;
        least = sv[i];
      } else if (sv[i] < second) {
        second = sv[i];
      }
    }
    return second > static_cast<LD>(flat_tol_);
  }

  /// True if the m points idx[0..m) span a `rank`-flat by more than tol: greedy Gram-Schmidt
  /// on the edges from idx[0], each step taking the point farthest from the flat of those
  /// taken, `rank` steps, each farther than tol. O(m · d · rank).
  bool points_span(const int* idx, int m, int rank, Real tol) {
    return greedy_residual(idx, m, rank, tol) > tol;
  }

  /// Greedy Gram-Schmidt on the edges of the m points idx from idx[0]: each of `rank` steps
  /// takes the point farthest from the flat of those taken. Returns the least of those
  /// distances, or the first one that is not above `stop` (then the steps end there); 0
  /// for fewer than rank + 1 points. O(m · d · rank).
  Real greedy_residual(const int* idx, int m, int rank, Real stop) {
    const int d = engine_.dim();
    if (m < rank + 1) return 0;
    span_edges_.resize(static_cast<std::size_t>(m) * d);
    span_used_.assign(static_cast<std::size_t>(m), 0);
    Real* r = span_edges_.data();
    const Real* x0 = engine_.point(idx[0]);
    for (int j = 1; j < m; ++j) {
      const Real* x = engine_.point(idx[j]);
      for (int i = 0; i < d; ++i) r[(j - 1) * d + i] = x[i] - x0[i];
    }
    Real least = std::numeric_limits<Real>::infinity();
    for (int step = 0; step < rank; ++step) {
      int best = -1;
      Real best_norm = 0;
      for (int j = 0; j < m - 1; ++j) {
        if (span_used_[static_cast<std::size_t>(j)]) continue;
        Real s = 0;
        for (int i = 0; i < d; ++i) s += r[j * d + i] * r[j * d + i];
        if (best < 0 || s > best_norm) {
          best = j;
          best_norm = s;
        }
      }
      best_norm = std::sqrt(best_norm);
      least = std::min(least, best_norm);
      if (!(best_norm > stop)) return best_norm;
      span_used_[static_cast<std::size_t>(best)] = 1;
      const Real* q = r + best * d;
      for (int j = 0; j < m - 1; ++j) {
        if (span_used_[static_cast<std::size_t>(j)]) continue;
        Real s = 0;
        for (int i = 0; i < d; ++i) s += q[i] * r[j * d + i];
        s /= best_norm * best_norm;
        for (int i = 0; i < d; ++i) r[j * d + i] -= s * q[i];
      }
    }
    return least;
  }

  /// |det[v_1 - c, ..., v_d - c]| over simplex a's vertices: d! times the volume of its cone
  /// from c.
  Real simplex_cone(int a, int d, const Real* c) const { return std::abs(simplex_det(a, d, c)); }

  /// det[v_1 - c, ..., v_d - c] over simplex a's vertices in the engine's order.
  Real simplex_det(int a, int d, const Real* c) const {
    const int* v = engine_.fverts(simp_[a]);
    Real m[detail::kHullMaxDim * detail::kHullMaxDim];
    for (int k = 0; k < d; ++k) {
      const Real* x = engine_.point(v[k]);
      for (int i = 0; i < d; ++i) m[k * d + i] = x[i] - c[i];
    }
    return detail::small_determinant(m, d);
  }

  /// The plane of seed simplex a for group_by_seed_planes (tolerance-based hull): its engine
  /// plane when the simplex's vertices lie on it (within tol/64); otherwise (an engine plane
  /// inherited from a neighbour, which may tilt by ~tol over a facet) the plane through its
  /// vertices in double-double arithmetic, if that holds every input point within tol, else
  /// the engine plane after all (a sliver's plane through its vertices may tilt).
  void seed_plane(int a, int d, Real tol) {
    const int f = simp_[a];
    const int* v = engine_.fverts(f);
    const Real* ne = engine_.fnormal(f);
    Real* nrm = snormal_.data() + static_cast<std::size_t>(a) * d;
    const Real* x0 = engine_.point(v[0]);
    Real off = -engine_.distance(f, x0);
    for (int i = 0; i < d; ++i) off += ne[i] * x0[i];
    Real dev = 0;
    for (int k = 0; k < d; ++k)
      dev = std::max(dev, std::abs(engine_.distance(f, engine_.point(v[k]))));
    for (int i = 0; i < d; ++i) nrm[i] = ne[i];
    soffset_[static_cast<std::size_t>(a)] = off;
    if (!(dev > tol / 64)) return;
    long double acc[detail::kHullMaxDim];
    accurate_normal_along(v, d, ne, acc);
    long double lo = 0, hi = 0;
    long_double_spread(v, d, d, acc, &lo, &hi);
    if (!plane_holds_points(acc, hi, d, tol)) return;
    for (int i = 0; i < d; ++i) nrm[i] = static_cast<Real>(acc[i]);
    soffset_[static_cast<std::size_t>(a)] = static_cast<Real>(hi);
  }

  /// Sign of D_f = det[n_f, v_1 - v_0, ..., v_{d-1} - v_0] over simplex f's sorted vertices
  /// (0 when |D_f| is at rounding level: unreliable, treated as a possible fold).
  int orientation(int f, int d) const {
    Real m[detail::kHullMaxDim * detail::kHullMaxDim];
    const Real* n = engine_.fnormal(f);
    const int* v = engine_.fverts(f);
    const Real* x0 = engine_.point(v[0]);
    Real scale = 0;
    for (int i = 0; i < d; ++i) m[i] = n[i];
    for (int k = 1; k < d; ++k) {
      const Real* xk = engine_.point(v[k]);
      for (int i = 0; i < d; ++i) {
        m[k * d + i] = xk[i] - x0[i];
        scale = std::max(scale, std::abs(m[k * d + i]));
      }
    }
    const Real det = detail::small_determinant(m, d);
    Real bound = 1e-10;
    for (int k = 1; k < d; ++k) bound *= scale;
    return det > bound ? 1 : det < -bound ? -1 : 0;
  }

  /// True if no input point lies more than lim above the plane nrmᵀx = off (long double).
  bool plane_holds_points(const long double* nrm, long double off, int d, Real lim) const {
    const long double top = off + static_cast<long double>(lim);
    for (int q = 0; q < engine_.num_points(); ++q) {
      const Real* x = engine_.point(q);
      long double e = 0;
      for (int i = 0; i < d; ++i) e += nrm[i] * static_cast<long double>(x[i]);
      if (e > top) return false;
    }
    return true;
  }

  /// True if no input point lies more than tol above group g's refit plane.
  bool plane_contains_points(int g, int d, Real tol) const {
    return plane_holds_points(gnormal_.data() + static_cast<std::size_t>(g) * d,
                              goffset_[static_cast<std::size_t>(g)], d, tol);
  }

  /// Distance from the interior point c to group g's plane (b - n^T c > 0).
  Real height(int g, int d, const Real* c) const {
    long double h = goffset_[static_cast<std::size_t>(g)];
    for (int i = 0; i < d; ++i)
      h -= gnormal_[static_cast<std::size_t>(g) * d + i] * static_cast<long double>(c[i]);
    return static_cast<Real>(std::max(h, 0.0L));
  }

  /// (d-1)-volume of the convex hull of group g's vertices, projected onto its plane.
  Real facet_area(int g, int d, Real tol, const QuickhullOptions<Scalar>& options) {
    const int b0 = gvbegin_[g], m = gvbegin_[g + 1] - b0;
    if (d == 2) {  // a segment: extent along the direction orthogonal to the normal
      const long double nx = gnormal_[static_cast<std::size_t>(g) * 2],
                        ny = gnormal_[static_cast<std::size_t>(g) * 2 + 1];
      long double lo = 0, hi = 0;
      for (int t = 0; t < m; ++t) {
        const Real* x = engine_.point(gv_[b0 + t]);
        const long double u = -ny * x[0] + nx * x[1];
        if (t == 0 || u < lo) lo = u;
        if (t == 0 || u > hi) hi = u;
      }
      return static_cast<Real>(hi - lo);
    }
    // orthonormal basis of the plane: Householder reflection mapping n to +-e_{d-1}
    Real u[detail::kHullMaxDim] = {};
    for (int i = 0; i < d; ++i)
      u[i] = static_cast<Real>(gnormal_[static_cast<std::size_t>(g) * d + i]);
    const Real sgn = u[d - 1] >= 0 ? Real(1) : Real(-1);
    u[d - 1] += sgn;
    Real uu = 0;
    for (int i = 0; i < d; ++i) uu += u[i] * u[i];
    if (!sub_) sub_ = std::make_unique<QuickhullWorkspace<Scalar, Eigen::Dynamic>>();
    auto& se = sub_->engine_;
    se.load_raw(d - 1, m);
    Real* y = se.raw_points();
    for (int t = 0; t < m; ++t) {
      const Real* x = engine_.point(gv_[b0 + t]);
      Real s = 0;
      for (int i = 0; i < d; ++i) s += u[i] * x[i];
      s *= 2 / uu;
      for (int i = 0; i < d - 1; ++i)
        y[static_cast<std::size_t>(t) * (d - 1) + i] = x[i] - s * u[i];
    }
    QuickhullOptions<Scalar> o = options;
    o.compute_subspace_hull = false;
    sub_->run(o, tol);
    return sub_->hull_.status() == HullStatus::kOk ? static_cast<Real>(sub_->hull_.volume()) : 0;
  }

  /// A group other than g, incident to g's vertices, whose plane contains every vertex of g
  /// within tol (and whose normal agrees with g's), or -1.
  int same_plane_group(int g, int d, Real tol) const {
    const int b0 = gvbegin_[g], b1 = gvbegin_[g + 1];
    int best = -1;
    std::size_t best_size = 0;
    for (int t = b0; t < b1; ++t) {
      const int v = gv_[t];
      for (int w = vbegin_[v]; w < vbegin_[v + 1]; ++w) {
        const int h = incid_[static_cast<std::size_t>(w)];
        if (h == g || gflat_[static_cast<std::size_t>(h)]) continue;
        if (split_[static_cast<std::size_t>(gsimp_[group_begin_[h]])]) continue;
        const std::size_t size = static_cast<std::size_t>(gvbegin_[h + 1] - gvbegin_[h]);
        if (best >= 0 && size <= best_size) continue;
        if (!gflat_[static_cast<std::size_t>(g)]) {
          long double cs = 0;
          for (int i = 0; i < d; ++i)
            cs += gnormal_[static_cast<std::size_t>(g) * d + i] *
                  gnormal_[static_cast<std::size_t>(h) * d + i];
          if (!(cs > 0.5L)) continue;
        }
        bool on = true;
        for (int q = b0; q < b1 && on; ++q) {
          const Real* x = engine_.point(gv_[q]);
          long double s = -goffset_[static_cast<std::size_t>(h)];
          for (int i = 0; i < d; ++i)
            s += gnormal_[static_cast<std::size_t>(h) * d + i] * static_cast<long double>(x[i]);
          on = std::abs(s) <= static_cast<long double>(tol);
        }
        if (on) {
          best = h;
          best_size = size;
        }
      }
    }
    return best;
  }

  /// True if the d+1 vertices of adjacent simplices f and g lie within tol of the long-double
  /// plane through their best-conditioned d-subset.
  bool pair_coplanar(int f, int k, int g, int l, int d, Real tol) {
    using LD = long double;
    int pts[detail::kHullMaxDim + 1];
    for (int i = 0; i < d; ++i) pts[i] = engine_.fverts(f)[i];
    pts[d] = engine_.fverts(g)[l];
    (void)k;
    int sub[detail::kHullMaxDim];
    select_subset(pts, d + 1, d, sub);
    LD nrm[detail::kHullMaxDim];
    accurate_normal(sub, d, nrm);
    LD lo = 0, hi = 0;
    long_double_spread(pts, d + 1, d, nrm, &lo, &hi);
    return hi - lo <= static_cast<LD>(tol);
  }

  /// Unit normal of the hyperplane through the d points `sub`: double Householder QR, refined
  /// in double-double arithmetic (accurate even for a sliver).
  void accurate_normal(const int* sub, int d, long double* nrm) const {
    Real a[detail::kHullMaxDim * detail::kHullMaxDim];
    Real n[detail::kHullMaxDim];
    const Real* x0 = engine_.point(sub[0]);
    for (int j = 1; j < d; ++j) {
      const Real* xj = engine_.point(sub[j]);
      for (int i = 0; i < d; ++i) a[(j - 1) * d + i] = xj[i] - x0[i];
    }
    detail::householder_null_vector(a, d, n);
    detail::accurate_null_vector(engine_.points_data(), d, sub, n);
    for (int i = 0; i < d; ++i) nrm[i] = n[i];
  }

  /// accurate_normal(), oriented to agree with the normal `ref` (an engine plane's).
  void accurate_normal_along(const int* sub, int d, const Real* ref, long double* nrm) const {
    accurate_normal(sub, d, nrm);
    long double agree = 0;
    for (int i = 0; i < d; ++i) agree += nrm[i] * static_cast<long double>(ref[i]);
    if (agree < 0)
      for (int i = 0; i < d; ++i) nrm[i] = -nrm[i];
  }

  /// Range [lo, hi] of nrmᵀx (long double) over the m points `idx`.
  void long_double_spread(const int* idx, int m, int d, const long double* nrm, long double* lo,
                          long double* hi) const {
    for (int t = 0; t < m; ++t) {
      const Real* x = engine_.point(idx[t]);
      long double dot = 0;
      for (int i = 0; i < d; ++i) dot += nrm[i] * static_cast<long double>(x[i]);
      if (t == 0 || dot < *lo) *lo = dot;
      if (t == 0 || dot > *hi) *hi = dot;
    }
  }

  /// Greedy max-volume choice of d of the m group vertices gv (pivoted Gram–Schmidt with
  /// residuals updated in place, O(m·d²)).
  void select_subset(const int* gv, int m, int d, int* sub) {
    res_.resize(static_cast<std::size_t>(m) * d);
    Real* res = res_.data();
    const Real* x0 = engine_.point(gv[0]);
    for (int t = 0; t < m; ++t) {
      const Real* x = engine_.point(gv[t]);
      for (int i = 0; i < d; ++i) res[t * d + i] = x[i] - x0[i];
    }
    sub[0] = gv[0];
    for (int k = 1; k < d; ++k) {
      int best = 1;
      Real best2 = -1;
      for (int t = 1; t < m; ++t) {
        const Real* r = res + t * d;
        Real n2 = 0;
        for (int i = 0; i < d; ++i) n2 += r[i] * r[i];
        if (n2 > best2) {
          best2 = n2;
          best = t;
        }
      }
      sub[k] = gv[best];
      if (k == d - 1 || !(best2 > 0)) {
        if (k < d - 1) {  // degenerate group: fill with the remaining vertices
          for (int j = k + 1; j < d; ++j) sub[j] = gv[std::min(j, m - 1)];
        }
        break;
      }
      Real e[detail::kHullMaxDim];
      const Real inv = 1 / std::sqrt(best2);
      for (int i = 0; i < d; ++i) e[i] = res[best * d + i] * inv;
      for (int t = 1; t < m; ++t) {
        Real* r = res + t * d;
        Real sdot = 0;
        for (int i = 0; i < d; ++i) sdot += e[i] * r[i];
        for (int i = 0; i < d; ++i) r[i] -= sdot * e[i];
      }
    }
  }

  /// True if the normals of the groups incid_[t..u) span R^d (Gram–Schmidt residual > span_tol).
  bool normals_span(int t, int u, int d, Real span_tol) const {
    return group_normals_span(incid_.data() + t, u - t, d, span_tol);
  }

  /// True if the normals of the m groups `groups` span R^d (Gram–Schmidt residual > span_tol).
  bool group_normals_span(const int* groups, int m, int d, Real span_tol) const {
    Real q[detail::kHullMaxDim * detail::kHullMaxDim];
    int r = 0;
    for (int w = 0; w < m && r < d; ++w) {
      const int g = groups[w];
      Real* e = q + r * d;
      for (int i = 0; i < d; ++i)
        e[i] = static_cast<Real>(gnormal_[static_cast<std::size_t>(g) * d + i]);
      for (int k = 0; k < r; ++k) {  // one modified Gram–Schmidt pass decides the rank
        const Real* f = q + k * d;
        Real sdot = 0;
        for (int i = 0; i < d; ++i) sdot += f[i] * e[i];
        for (int i = 0; i < d; ++i) e[i] -= sdot * f[i];
      }
      Real nn = 0;
      for (int i = 0; i < d; ++i) nn += e[i] * e[i];
      nn = std::sqrt(nn);
      if (nn > span_tol) {
        for (int i = 0; i < d; ++i) e[i] /= nn;
        ++r;
      }
    }
    return r == d;
  }

  /// dst = src, reusing dst's buffers (the subspace hull of a lower-dimensional input). Lists
  /// every member of ConvexHull: extend it with the class.
  void copy_hull(const ConvexHull<Scalar, Eigen::Dynamic>& src,
                 ConvexHull<Scalar, Eigen::Dynamic>& dst) {
    dst.status_ = src.status_;
    dst.dim_ = src.dim_;
    dst.rank_ = src.rank_;
    dst.num_simplices_ = src.num_simplices_;
    dst.normals_ = src.normals_;
    dst.offsets_ = src.offsets_;
    dst.vertices_ = src.vertices_;
    assign_lists(dst.facet_vertices_, src.facet_vertices_, spare_sub_lists_[0]);
    assign_lists(dst.facet_neighbors_, src.facet_neighbors_, spare_sub_lists_[1]);
    dst.volume_ = src.volume_;
    dst.tol_ = src.tol_;
    dst.basis_ = src.basis_;
    dst.origin_ = src.origin_;
    dst.subspace_ = src.subspace_;
  }

  Engine engine_;
  Hull hull_;
  int skipped_ = 0;
  // load_and_run() in Morton order: order_[i] is the input column of engine point i
  std::vector<int> order_;
  detail::MortonBuffers order_buffers_;
  std::unique_ptr<QuickhullWorkspace<Scalar, Eigen::Dynamic>> sub_;
  long subspace_created_ = 0;  // num_simplices_created() of the last subspace hull
  // list pools of resize_lists(), one per list of lists so that each list gets its own back
  std::vector<std::vector<int>> spare_vertex_lists_, spare_neighbor_lists_, spare_sub_lists_[2];
  std::shared_ptr<ConvexHull<Scalar, Eigen::Dynamic>> spare_subspace_;  // see release_subspace()
  std::vector<int> loc_, simp_, parent_, group_, group_begin_, gv_, gvbegin_, gsimp_, cursor_,
      vmark_, vbegin_, incid_, gmark_;
  std::vector<long double> gnormal_, goffset_;
  std::vector<Real> res_;
  std::vector<unsigned char> redundant_, gflat_, fold_;
  // per point: a dropped vertex that a join left more than tol off a plane it lies on
  // (merge_degenerate); steps 6b and 6c do not restore it
  std::vector<unsigned char> off_plane_;
  std::vector<unsigned char> split_;  // per simplex: split off a non-coplanar group
  std::vector<int> bad_;              // groups to split in this pass
  std::vector<signed char> orient_;
  std::vector<unsigned char> grows_;  // group_by_seed_planes, exact: a neighbour fits the plane
  // group_by_seed_planes: (size, simplex), largest first, and the sort's buffers
  std::vector<std::pair<Real, int>> seeds_, seeds_scratch_;
  std::vector<std::uint32_t> seeds_counts_;
  std::vector<int> queue_;               // group_by_seed_planes: growing queue
  std::vector<Real> area_;               // group_by_seed_planes: size of each simplex
  std::vector<Real> glo_, ghi_;          // group_by_seed_planes: per root, its vertices' distances
  std::vector<Real> snormal_, soffset_;  // group_by_seed_planes: seed planes (d >= 4)
  // step 4's redo of group_by_seed_planes on an exact build: seeds with xplane_ 1 grow under
  // the accurate plane xnormal_ᵀx = xoffset_ (bug B28)
  std::vector<unsigned char> xplane_;
  std::vector<long double> xnormal_, xoffset_;
  std::vector<unsigned char> touched_;
  std::vector<int> scratch_vertices_;  // simplicial_support_shortfall
  std::vector<Real> span_edges_;       // points_span: edge vectors
  Real flat_tol_ = 0;                  // facet_spans: the tolerance of centred_span
  bool sliver_rules_ = true;           // extract: the tests of bug B26 are on
  bool sliver_rules_used_ = false;     // extract: and changed a decision
  std::vector<char> span_used_;        // points_span: edges taken
  std::vector<int> span_idx_;          // step 6b: a group's extreme vertices
  // minimax_plane: the points that can bind, and the linear program's data and buffers
  std::vector<int> lp_rows_, lp_basis_;
  std::vector<long double> lp_a_, lp_h_, lp_tab_;
  std::vector<int> common_;  // exact_vertex(): points on all of a vertex's facets
  std::vector<int> cand_;    // merge_overlapping: the groups joining a group
  struct Slab {
    int group;
    long double lo, hi;
  };
  std::vector<int> dest_;    // dissolve_fragment: per simplex of the fragment, its new group
  std::vector<Slab> slabs_;  // dissolve_fragment: the slabs of the groups taking simplices
  // extract(): the simplicial surface had no consistent orientation (step 8; bug B23)
  bool unoriented_ = false;
  std::vector<std::pair<int, int>> tried_, failed_;  // merge_overlapping: root pairs that
                                                     // did not fit (all passes, this pass)
  std::vector<unsigned> nmark_;  // join_coplanar_neighbours: per group, the stamp of its visit
  unsigned stamp_ = 0;
  std::vector<unsigned> pmark_;  // stamp_points(): per point, the stamp of its last marking
  unsigned pstamp_ = 0;
  std::vector<int> over_;              // merge_overlapping: a group's overlapping neighbours
  std::vector<int> only_g_, only_h_;   // merge_overlapping: extreme vertices of one group only
  static constexpr int kLopsided = 8;  // overlaps_neighbour(): list length ratio for lookups
  std::vector<unsigned char> joined_;  // step 6: per group, 1 grew, 2 plane changed this pass
  // join_on_one_hyperplane: per simplex its group, per group its plane, before the joins;
  // the groups that took a join, after them
  std::vector<int> prev_group_, touched_groups_;
  std::vector<std::pair<int, int>> hyper_pairs_;  // its candidate pairs of groups
  // join_keeps_facets: the vertices that would lose a status, a vertex's groups after the join,
  // the union's vertices, and its restorable vertices more than tol off h's plane (off_plane_
  // once g joins)
  std::vector<int> lost_, scratch_groups_, union_, off_marks_;
  std::vector<unsigned char> vstatus_;  // join_keeps_facets: per vertex of the union, after
  std::vector<long double> prev_normal_, prev_offset_;
  std::vector<unsigned char> fit_;        // per root simplex: its group takes fitn_/fito_
  std::vector<long double> fitn_, fito_;  // merge_overlapping: fitted plane per root
  std::vector<Real> sdet_;                // oriented_volume: signed cone of each simplex
  std::vector<signed char> osign_;        // oriented_volume: orientation of each simplex
  std::vector<int> rank_;                 // oriented_volume: per simplex, its slots' sorted ranks
};

// Out of the class body on purpose (see QualityEvaluator in quality/ferrari_canny.hpp): an
// `extern template class QuickhullWorkspace<double, 6>;` then keeps the whole engine out of
// the translation units that only call compute() or quickhull().
template <typename Scalar, int Dim>
QuickhullWorkspace<Scalar, Dim>::QuickhullWorkspace() = default;
template <typename Scalar, int Dim>
QuickhullWorkspace<Scalar, Dim>::~QuickhullWorkspace() = default;

template <typename Scalar, int Dim>
void QuickhullWorkspace<Scalar, Dim>::run(const QuickhullOptions<Scalar>& options,
                                          Real forced_tol) {
  const int d = engine_.dim();
  const int n = engine_.num_points();
  skipped_ = 0;
  engine_.reset_facets_created();
  subspace_created_ = 0;
  if (n == 0) {
    reset_hull(HullStatus::kEmpty, d, -1, 0);
    return;
  }
  Real maxabs = 0, radius = 0;
  engine_.extent(&maxabs, &radius);
  Real tol = forced_tol;
  if (!(tol > 0)) {
    tol = detail::hull_distance_tolerance(static_cast<Real>(options.absolute_tolerance),
                                          static_cast<Real>(options.relative_tolerance), radius,
                                          maxabs, d);
  }
  if constexpr (Dim == 1 || Dim == Eigen::Dynamic) {
    if (d == 1) {
      run_1d(tol);
      return;
    }
  }
  const int rank = engine_.compute_rank(tol);
  if (rank == d) {
    reset_hull(HullStatus::kOk, d, d, tol);
    // 3-D: the exact construction (docs/quickhull.md, "Exact 3-D construction"); the
    // tolerance-based build below only if it returned false, which exact signs rule out.
    // 4-D and up: the tolerance-based build, and the exact construction in d dimensions
    // ("Exact construction in d dimensions") where that build left points outside or
    // collapsed (bug B10), or when the options ask for it.
    // (exact d-D signs need products of d coordinate differences that do not overflow)
    bool exact = false;
    bool may_build_exact = (d >= 4 || (d == 2 && options.exact_facets)) &&
                           maxabs <= std::ldexp(Real(1), detail::kSafeScaleExponent);
    if (d == 3) {
      exact = engine_.build_exact3(tol);
    } else if (may_build_exact && (options.exact_construction || options.exact_facets)) {
      exact = engine_.build_exact(tol);
      if (!exact) engine_.compute_rank(tol);  // (resets the pivots for the build below)
      may_build_exact = false;                // it failed: do not retry it below
    }
    // The exact construction in place of a failed tolerance-based build; where it cannot
    // close a horizon (the filter's bound was too tight), the tolerance-based build again.
    const auto rebuild_exact = [&] {
      exact = engine_.build_exact(tol);
      if (exact) {
        skipped_ = 0;
      } else {
        engine_.compute_rank(tol);
        skipped_ = tolerance_build(tol, radius, maxabs, d, false);
      }
    };
    if (!exact) {
      skipped_ = tolerance_build(tol, radius, maxabs, d, may_build_exact);
      if (d >= 4) {
        if (skipped_ == 0) skipped_ = simplicial_support_shortfall(tol);
        if (skipped_ > 0 && may_build_exact) rebuild_exact();
      }
    }
    extract(options, tol);
    // A tolerance-based surface that cannot be oriented consistently folds over itself (bug
    // B23: a 4-D noisy cube whose simplices covered part of a face twice, volume 17.38 for
    // 16, every point inside and every ridge convex within tol): the exact construction.
    if (!exact && unoriented_ && may_build_exact && d >= 4) {
      rebuild_exact();
      extract(options, tol);
    }
    // a collapsed tolerance-based build (bug B8) contains every point through wrong planes;
    // the exact construction cannot collapse
    if (!exact) skipped_ = std::max(skipped_, beyond_vertex_support(tol));
    return;
  }
  const HullStatus status = n < d + 1 ? HullStatus::kTooFewPoints : HullStatus::kLowerDimensional;
  reset_hull(status, d, rank, tol);
  const int* piv = engine_.pivots();
  const Real* basis = engine_.basis();
  const Real* x0 = engine_.point(piv[0]);
  for (int i = 0; i < d; ++i) hull_.origin_(i) = static_cast<Scalar>(x0[i]);
  for (int k = 0; k < rank; ++k)
    for (int i = 0; i < d; ++i) hull_.basis_(i, k) = static_cast<Scalar>(basis[k * d + i]);
  if (rank == 0 || !options.compute_subspace_hull) {
    release_subspace();
    if (rank == 0) {
      hull_.vertices_.push_back(piv[0]);
    } else {
      for (int k = 0; k <= rank; ++k) hull_.vertices_.push_back(piv[k]);
      std::sort(hull_.vertices_.begin(), hull_.vertices_.end());
    }
    return;
  }
  if (!sub_) sub_ = std::make_unique<QuickhullWorkspace<Scalar, Eigen::Dynamic>>();
  auto& se = sub_->engine_;
  se.load_raw(rank, n);
  Real* y = se.raw_points();
  for (int j = 0; j < n; ++j) {
    const Real* x = engine_.point(j);
    for (int k = 0; k < rank; ++k) {
      const Real* e = basis + k * d;
      Real s = 0;
      for (int i = 0; i < d; ++i) s += e[i] * (x[i] - x0[i]);
      y[static_cast<std::size_t>(j) * rank + k] = s;
    }
  }
  sub_->run(options, tol);
  skipped_ = sub_->skipped_;
  subspace_created_ = sub_->num_simplices_created();
  if (hull_.subspace_.use_count() > 1) hull_.subspace_.reset();  // a copy of the hull keeps it
  if (!hull_.subspace_) {
    hull_.subspace_ = spare_subspace_ ? std::move(spare_subspace_)
                                      : std::make_shared<ConvexHull<Scalar, Eigen::Dynamic>>();
  }
  // A copy into the kept buffers, not a swap with sub_->hull_: a swap would hand the
  // sub-workspace the buffers of an older subspace hull, sized for another input.
  copy_hull(sub_->hull_, *hull_.subspace_);
  hull_.vertices_ = sub_->hull_.vertices_;
}

template <typename Scalar, int Dim, typename Derived>
ConvexHull<Scalar, Dim> quickhull(const Eigen::MatrixBase<Derived>& points,
                                  const QuickhullOptions<Scalar>& options) {
  QuickhullWorkspace<Scalar, Dim> ws;
  static constexpr const char* kFn = "graspkit::quickhull";
  QuickhullWorkspace<Scalar, Dim>::validate(points, options, kFn);
  ws.load_and_run(points, options);
  return ws.take_hull();
}

/// quickhull() with Scalar and Dim taken from the argument's type.
template <typename Derived>
[[nodiscard]] ConvexHull<typename Derived::Scalar, Derived::RowsAtCompileTime> quickhull(
    const Eigen::MatrixBase<Derived>& points,
    const QuickhullOptions<typename Derived::Scalar>& options = {}) {
  return quickhull<typename Derived::Scalar, Derived::RowsAtCompileTime>(points, options);
}

}  // namespace graspkit
