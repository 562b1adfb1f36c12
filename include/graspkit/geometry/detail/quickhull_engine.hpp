#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include "graspkit/core/error.hpp"
#include "graspkit/geometry/detail/exact_orient.hpp"
#include "graspkit/geometry/detail/exact_orient_nd.hpp"
#include "graspkit/geometry/detail/hull_linalg.hpp"

// The Quickhull engine (Barber, Dobkin & Huhdanpaa 1996) over simplicial facets, with the
// robustness rules documented in docs/quickhull.md:
//  * a point is outside a facet when its distance exceeds tol (thick facets);
//  * when point p is added, every facet connected to the seed facet whose distance to p is
//    > -tol is replaced (visible AND coplanar facets), so each kept horizon facet lies below p
//    by at least tol: every new facet's apex stands >= tol above its base ridge and every new
//    horizon dihedral is convex by a margin;
//  * the horizon is checked to be a closed (d-2)-manifold before any change is committed; if it
//    is not, the point is retried with stricter deletion thresholds.
// All state lives in flat std::vectors that keep their capacity between calls.

namespace graspkit {
namespace detail {

template <int Dim>
class QuickhullEngine {
 public:
  using Real = double;
  /// Facet simplices lower than this fraction of the points' extent are slivers whose plane is
  /// computed in double-double arithmetic (docs/quickhull.md, "Accurate facet planes"): 1e-3
  /// in 4-D and up (float-rounded grasp wrench sets need it), 1e-5 in 2-D and 3-D (where
  /// double planes of float-rounded meshes measured correct; fine meshes have many low but
  /// harmless triangles).
  static constexpr Real sliver_relative_height(int d) { return d >= 4 ? 1e-3 : 1e-5; }

  int dim() const { return Dim == Eigen::Dynamic ? d_ : Dim; }
  int num_points() const { return n_; }
  /// Facets allocated since reset_facets_created(): the simplices of every construction, a
  /// measure of the build's work.
  long facets_created() const { return facets_created_; }
  void reset_facets_created() { facets_created_ = 0; }
  const Real* point(int i) const { return pts_.data() + static_cast<std::ptrdiff_t>(i) * dim(); }
  /// The packed d x n point coordinates (column-major), as taken by accurate_null_vector().
  const Real* points_data() const { return pts_.data(); }
  Real tolerance() const { return tol_; }
  /// True if the last build was an exact construction (build_exact3, build_exact) and it
  /// succeeded.
  bool exact() const { return exact_; }
  /// With `on`, build() gives up (exhausted()) instead of making a merged insertion
  /// (add_point_merged). The workspace sets it in 4-D and up, where the exact construction
  /// can take over: no grasp wrench set measured needed a merged insertion, while noisy
  /// near-coplanar sets that need them can cost the tolerance-based build seconds (bug B10).
  void set_stop_before_merging(bool on) { stop_before_merging_ = on; }
  /// True if the last build() stopped at a merged insertion (set_stop_before_merging()).
  bool exhausted() const { return exhausted_; }
  const Real* interior() const { return interior_; }

  /// Copies the d x n points (any Eigen expression) into the engine as doubles.
  template <typename Derived>
  void load(const Eigen::MatrixBase<Derived>& points) {
    d_ = static_cast<int>(points.rows());
    n_ = static_cast<int>(points.cols());
    load_hull_points(points, pts_);
  }

  /// Loads already-converted coordinates (d x n, column-major).
  void load_raw(int d, int n) {
    d_ = d;
    n_ = n;
    pts_.resize(static_cast<std::size_t>(d) * n);
  }
  Real* raw_points() { return pts_.data(); }

  /// max |x_ij| and the radius of the bounding box (half its diagonal).
  void extent(Real* maxabs, Real* radius) const {
    hull_point_extent(pts_.data(), dim(), n_, maxabs, radius);
  }

  /// Affine rank by greedy pivoting; fills pivots() and basis().
  int compute_rank(Real tol) {
    rank_ = greedy_affine_pivots(pts_.data(), dim(), n_, tol, pivots_, basis_);
    return rank_;
  }
  const int* pivots() const { return pivots_; }
  const Real* basis() const { return basis_; }

  /// Builds the full-dimensional hull from the d+1 pivots of compute_rank() (rank must be d).
  /// Returns the number of points that could not be inserted (0 normally).
  int build(Real tol) {
    exact_ = false;
    exhausted_ = false;
    tol_ = tol;
    set_rotate_tol();
    const int d = dim();
    clear_facets();
    pnext_.assign(static_cast<std::size_t>(n_), -1);
    vstamp_.assign(static_cast<std::size_t>(n_), 0);
    stamp_ = 0;
    skipped_ = 0;
    requeued_ = 0;
    simplex_centroid(pts_.data(), d, pivots_, interior_);
    // Initial simplex: facet k omits pivot k; its neighbour across pivot j is facet j.
    for (int k = 0; k <= d; ++k) {
      const int f = alloc_facet();
      initial_facet(f, k);
      compute_plane(f);
    }
    // Initial outside sets.
    for (int q = 0; q < n_; ++q) {
      if (is_pivot(q)) continue;
      const Real* x = point(q);
      for (int f = 0; f <= d; ++f) {
        const Real dist = distance(f, x);
        if (dist > tol_) {
          push_outside(f, q, dist);
          break;
        }
      }
    }
    for (int f = 0; f <= d; ++f)
      if (fhead_[f] >= 0) pending_.push_back(f);
    deferred_.clear();
    recheck_.clear();
    dirty_ = false;
    for (int round = 0;; ++round) {
      do {
        while (!pending_.empty()) {
          const int f0 = pending_.back();
          pending_.pop_back();
          if (!falive_[f0] || fhead_[f0] < 0) continue;
          const int p = ffar_[f0];
          const bool inserted = try_insert(p, f0);
          if (exhausted_) {
            pending_.clear();
            skipped_ = std::max(1, count_outside(tol_));
            return skipped_;
          }
          if (!inserted) {
            // Defer p: the hull around it changes as other points are added.
            remove_outside(f0, p);
            deferred_.push_back(p);
            dirty_ = true;
            if (fhead_[f0] >= 0) pending_.push_back(f0);
          }
        }
      } while (recheck_dropped());
      // A cone that was not ambiguous is not tested for convexity (cone_convex()), yet over a
      // horizon reflex within tol it can be reflex by more than tol: a vertex more than tol
      // above a neighbouring facet (bug B15, a 4-D noisy cube). The repair pass re-inserts it.
      // Nor does convexity at every ridge make the surface the boundary of a convex set
      // (bug B22, a 4-D noisy cube: a vertex of 6 simplices 0.69 above 25 others): every point
      // is tested against every facet, those outside go to the repair pass with the deferred
      // ones.
      if (!dirty_ && round == 0) {
        if (!surface_convex()) dirty_ = true;
        if (defer_outside_points() > 0) dirty_ = true;
      }
      if (!dirty_) break;
      dirty_ = false;
      const bool last = round >= kMaxRepairRounds;
      bool changed = false;
      const int outside = repair(!last, &changed);
      if (outside == 0) break;
      if (last || !changed) {
        skipped_ = outside;  // give up (counted)
        break;
      }
      dirty_ = true;  // check again after this round's insertions
    }
    return skipped_;
  }

  /// The exact 3-D build (docs/quickhull.md, "Exact 3-D construction"), run by the workspace
  /// when build() left points outside or failed the support check: Quickhull over triangles
  /// whose visibility tests are exact orientation signs (orient3d), not distances against
  /// tol. A point is above a facet iff it lies strictly on its outer side, so the visible set
  /// of every insertion is exactly the set of triangles whose plane separates the point from
  /// the hull, its boundary is a simple cycle and the new cone is convex (weakly, where the
  /// point lies in a kept facet's plane): the simplicial hull is exact however coplanar the
  /// input, and extract() merges its coplanar triangles at tol. Every point ends up on or
  /// below every triangle in exact arithmetic; the double planes (compute_plane) are within
  /// rounding of the triangles. Facets are stored with their vertices sorted; the outer side
  /// is kept as an orientation sign per facet. False (nothing usable built) only if the
  /// initial simplex is flat in exact arithmetic or a horizon is not a simple cycle, which
  /// exact signs rule out.
  bool build_exact3(Real tol) {
    begin_exact_build(tol);
    xstart_.assign(static_cast<std::size_t>(n_), -1);
    xend_.assign(static_cast<std::size_t>(n_), -1);
    // Initial simplex: facet k omits pivot k, its neighbour across pivot j is facet j; the
    // omitted pivot lies on the inner side.
    for (int k = 0; k <= 3; ++k) {
      const int f = alloc_exact3();
      initial_facet(f, k);
      const int* v = fverts(f);
      const int s = orient3d(point(v[0]), point(v[1]), point(v[2]), point(pivots_[k]));
      if (s == 0) return false;
      fsign_[f] = static_cast<signed char>(-s);
      exact_plane(f);
    }
    return finish_exact_build();
  }

  /// The common start of build_exact3() and build_exact(): state reset, interior point and
  /// extent.
  void begin_exact_build(Real tol) {
    exact_ = false;
    exhausted_ = false;
    tol_ = tol;
    set_rotate_tol();
    clear_facets();
    fsign_.clear();
    fcof_.clear();
    cofpool_.clear();
    pnext_.assign(static_cast<std::size_t>(n_), -1);
    vstamp_.assign(static_cast<std::size_t>(n_), 0);
    stamp_ = 0;
    skipped_ = 0;
    requeued_ = 0;
    dirty_ = false;
    deferred_.clear();
    pending_.clear();
    simplex_centroid(pts_.data(), dim(), pivots_, interior_);
    extent(&ext_maxabs_, &ext_radius_);
  }

  /// The common end of build_exact3() and build_exact(), once the initial simplex has its
  /// signs and planes: each non-pivot point goes to the first initial facet it is exactly
  /// above, then Quickhull runs until no facet has an outside point. False if an insertion
  /// failed (a horizon that did not close).
  ///
  /// The facets with outside points are taken last in, first out (the newest first, which
  /// keeps consecutive insertions next to each other on the surface), each with its farthest
  /// point. In 3-D that order has quadratic cases: on two parallel rims of cocircular points
  /// (a cylinder), it refines one rim over an arc while the other keeps a single vertex
  /// there, so the side becomes a fan of triangles to that vertex, and each point of the
  /// other rim then deletes and rebuilds nearly the whole fan (126 new triangles per point
  /// at 2·10^4 points, 600 at 10^5). So once a 3-D build has made more than kFanFactor new
  /// facets per point inserted (plus kFanSlack), finish_in_random_order() inserts the
  /// remaining outside points in a fixed pseudo-random order, whose expected work is
  /// O(n log n) on any input (Clarkson and Shor 1989). Ordinary inputs make about 5-6 new
  /// triangles per point and never switch (docs/quickhull.md, "Insertion order").
  bool finish_exact_build() {
    const int d = dim();
    for (int q = 0; q < n_; ++q) {
      if (is_pivot(q)) continue;
      const Real* x = point(q);
      for (int f = 0; f <= d; ++f)
        if (above_exact(f, x)) {
          push_outside(f, q, distance(f, x));
          break;
        }
    }
    for (int f = 0; f <= d; ++f)
      if (fhead_[f] >= 0) pending_.push_back(f);
    long inserted = 0, created = 0;
    while (!pending_.empty()) {
      const int f0 = pending_.back();
      pending_.pop_back();
      if (!falive_[f0] || fhead_[f0] < 0) continue;
      const bool ok = d == 3 ? insert_exact3(ffar_[f0], f0) : insert_exact_nd(ffar_[f0], f0);
      if (!ok) {
        pending_.clear();
        return false;
      }
      ++inserted;
      created += static_cast<long>(newf_.size());
      if (d == 3 && created > kFanFactor * inserted + kFanSlack) {
        if (!finish_in_random_order()) return false;
        break;
      }
    }
    exact_ = true;
    sort_exact_facets();
    return true;
  }

  /// finish_exact_build() in 3-D in a pseudo-random order: every point still outside is taken once,
  /// in an order fixed by the input (a Fisher-Yates shuffle of the outside lists in facet
  /// order, driven by splitmix64 from a constant seed, so the same on every platform), and
  /// inserted if it is still outside then, over the facet that holds it (powner_). Any point
  /// exactly above a facet can be inserted: the exact signs make the visible set, and a point
  /// of a deleted facet's list that is above no new facet is inside the new hull, whichever
  /// point was inserted (the segment from the deleted facet to it leaves the new hull through
  /// a new facet). False if an insertion failed.
  bool finish_in_random_order() {
    powner_.assign(static_cast<std::size_t>(n_), -1);
    shuffled_.clear();
    for (int f = 0; f < facet_capacity(); ++f) {
      if (!falive_[f]) continue;
      for (int q = fhead_[f]; q >= 0; q = pnext_[q]) {
        powner_[static_cast<std::size_t>(q)] = f;
        shuffled_.push_back(q);
      }
    }
    std::uint64_t state = 0x9E3779B97F4A7C15ull;
    for (std::size_t i = shuffled_.size(); i > 1; --i) {
      // splitmix64, then a draw in [0, i) from its high 32 bits by a multiply and shift (i
      // is below 2^31; the bias, below i / 2^32, does not matter for an insertion order)
      state += 0x9E3779B97F4A7C15ull;
      std::uint64_t z = state;
      z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
      z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
      z ^= z >> 31;
      const std::size_t j = static_cast<std::size_t>(((z >> 32) * i) >> 32);
      std::swap(shuffled_[i - 1], shuffled_[j]);
    }
    track_owners_ = true;
    bool ok = true;
    for (const int q : shuffled_) {
      const int f = powner_[static_cast<std::size_t>(q)];
      if (f < 0) continue;
      ok = insert_exact3(q, f);
      pending_.clear();  // (commit_exact() files the new facets with points; not used here)
      if (!ok) break;
    }
    track_owners_ = false;
    return ok;
  }

  /// Whether input point q is one of the d + 1 pivots of compute_rank().
  bool is_pivot(int q) const {
    for (int k = 0; k <= dim(); ++k)
      if (pivots_[k] == q) return true;
    return false;
  }

  /// Exact test: x strictly on the outer side of facet f of an exact construction.
  bool above_exact(int f, const Real* x) const {
    return dim() == 3 ? above3(f, x) : above_nd(f, x);
  }

  /// Facets visible from x in an exact construction (begin_attempt() seeded visible_ with
  /// one): the connected set of facets x is exactly above, grown across neighbours, and the
  /// horizon ridges between them and the kept facets.
  void find_exact_visible(const Real* x) {
    const int d = dim();
    for (std::size_t i = 0; i < visible_.size(); ++i) {
      const int f = visible_[i];
      const int* nb = fnbrs(f);
      for (int k = 0; k < d; ++k) {
        const int g = nb[k];
        if (fstamp_[g] != stamp_) {
          fstamp_[g] = stamp_;
          fdel_[g] = above_exact(g, x) ? 1 : 0;
          if (fdel_[g]) visible_.push_back(g);
        }
        if (!fdel_[g]) horizon_.push_back(Horizon{f, k, g, 0, 0});
      }
    }
  }

  /// Facet f (allocated k-th, ids 0..d in order) of the initial simplex over the pivots: it
  /// omits pivot k, and its neighbour across pivot j is facet j.
  void initial_facet(int f, int k) {
    const int d = dim();
    int* v = mverts(f);
    int* nb = mnbrs(f);
    int c = 0;
    for (int j = 0; j <= d; ++j) {
      if (j == k) continue;
      v[c] = pivots_[j];
      nb[c] = j;
      ++c;
    }
  }

  /// Sorts every alive facet's vertex list (neighbours along, the orientation sign flipped per
  /// transposition): extract() expects sorted lists.
  void sort_exact_facets() {
    const int d = dim();
    for (int f = 0; f < facet_capacity(); ++f) {
      if (!falive_[f]) continue;
      int* v = mverts(f);
      int* nb = mnbrs(f);
      for (int i = 1; i < d; ++i)
        for (int j = i; j > 0 && v[j - 1] > v[j]; --j) {
          std::swap(v[j - 1], v[j]);
          std::swap(nb[j - 1], nb[j]);
          fsign_[f] = static_cast<signed char>(-fsign_[f]);  // a transposition flips it
        }
      // cached cofactors belong to the old vertex order
      if (static_cast<std::size_t>(f) < fcof_.size()) fcof_[f] = kNoCofactors;
    }
  }

  /// Exact test: x strictly on the outer side of triangle f.
  /// The double plane distance decides when it is farther from 0 than the facet's bound
  /// (fbound_, exact_plane()); orient3d() otherwise.
  bool above3(int f, const Real* x) const {
    const Real dist = distance(f, x);
    if (dist > fbound_[f]) return true;
    if (dist < -fbound_[f]) return false;
    const int* v = fverts(f);
    return orient3d(point(v[0]), point(v[1]), point(v[2]), x) * fsign_[f] > 0;
  }

  int alloc_exact3() {
    const int f = alloc_facet();
    if (fsign_.size() < falive_.size()) {
      fsign_.resize(falive_.size(), 0);
      fbound_.resize(falive_.size(), 0);
      fcof_.resize(falive_.size(), kNoCofactors);
    }
    fcof_[static_cast<std::size_t>(f)] = kNoCofactors;
    return f;
  }

  /// compute_plane() plus a bound on the error of distance(f, x) against the exact triangle's
  /// signed distance, for x within the points' diameter D = 2R. Rounded edge vectors a, b
  /// (longest edge L) give a cross product off by at most ~6.3 eps L², so the normal's angle
  /// is off by ~6.3 eps L / h = 12.6 eps L² / |a × b| (h the height over the longest edge);
  /// over D that moves the distance by D times as much, and the rounding of nᵀx − b adds
  /// ~16 eps max|x|. The bound is 64 eps (D L² / |a × b| + max|x|), 10x that estimate;
  /// infinite for a triangle that is flat in double.
  void exact_plane(int f) {
    compute_plane(f);
    const int* v = fverts(f);
    const Real* x0 = point(v[0]);
    const Real* x1 = point(v[1]);
    const Real* x2 = point(v[2]);
    Real c[3];
    triangle_cross(x0, x1, x2, c);
    const Real cross = std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
    const auto dist2 = [](const Real* p, const Real* q) {
      return (p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) +
             (p[2] - q[2]) * (p[2] - q[2]);
    };
    const Real l2 = std::max({dist2(x1, x0), dist2(x2, x0), dist2(x2, x1)});
    const Real eps = std::numeric_limits<Real>::epsilon();
    fbound_[f] = cross > 0 ? 64 * eps * (2 * ext_radius_ * l2 / cross + ext_maxabs_)
                           : std::numeric_limits<Real>::infinity();
    fsig_[f] = cross > 0 ? cross / std::sqrt(l2) : 0;  // the height over the longest edge
    // The outer normal is −fsign · (a × b) (orient3d is positive on the side a × b points
    // away from). compute_plane() oriented n by the interior point, which can be within
    // rounding of a plane on thin input; the exact sign decides instead.
    if (cross > 0) {
      Real* n = mnormal(f);
      const Real along = n[0] * c[0] + n[1] * c[1] + n[2] * c[2];
      if (along * fsign_[f] > 0) {
        for (int i = 0; i < 3; ++i) n[i] = -n[i];
        fb_[f] = -fb_[f];
      }
    }
  }

  /// Starts an insertion attempt: a fresh visit stamp, the deletion set {f0}, no horizon.
  void begin_attempt(int f0) {
    ++stamp_;
    visible_.clear();
    horizon_.clear();
    visible_.push_back(f0);
    fstamp_[f0] = stamp_;
    fdel_[f0] = 1;
  }

  /// Inserts p, exactly above facet f0: deletes the triangles p is exactly above (a connected
  /// set), fans p over the horizon cycle and files the deleted facets' outside points with the
  /// new triangles. A triangle (t0, t1, t2) stored with sign s has its outer side where
  /// s · orient3d(t0, t1, t2, x) > 0. The new triangle on a horizon edge of a deleted facet is
  /// (p, a, b) with sign +1, (a, b) being the edge in the direction the deleted facet's outer
  /// orientation runs it, so the new surface is oriented the way the deleted one was (shared
  /// edges run in opposite directions). Horizon vertices map to the new triangle whose edge
  /// starts (xstart_) and ends (xend_) there, which links the cone.
  bool insert_exact3(int p, int f0) {
    begin_attempt(f0);
    find_exact_visible(point(p));
    newf_.clear();
    bool simple = true;
    for (const Horizon& h : horizon_) {
      const int nf = alloc_exact3();
      const int* fv = fverts(h.facet);
      // the ridge in the direction the deleted facet's outer orientation runs it
      const bool pos = fsign_[h.facet] > 0;
      const int t1 = fv[(h.slot + (pos ? 1 : 2)) % 3], t2 = fv[(h.slot + (pos ? 2 : 1)) % 3];
      int* v = mverts(nf);
      v[0] = p;
      v[1] = t1;
      v[2] = t2;
      mnbrs(nf)[0] = h.kept;
      fsign_[nf] = 1;
      simple &= xstart_[t1] < 0 && xend_[t2] < 0;
      xstart_[t1] = nf;
      xend_[t2] = nf;
      newf_.push_back(nf);
    }
    for (const int nf : newf_) {
      const int* v = fverts(nf);
      int* nb = mnbrs(nf);
      nb[1] = xstart_[v[2]];  // shares edge (t2, p)
      nb[2] = xend_[v[1]];    // shares edge (p, t1)
      simple &= nb[1] >= 0 && nb[2] >= 0;
    }
    for (const int nf : newf_) {
      xstart_[fverts(nf)[1]] = -1;
      xend_[fverts(nf)[2]] = -1;
    }
    if (!simple || horizon_.empty()) return false;
    commit_exact(p);
    return true;
  }

  /// The common end of insert_exact3() and insert_exact_nd(), once the new facets are
  /// linked: kept horizon facets point to the new facets, which get their planes and bounds,
  /// and the deleted facets' outside points go to the first new facet they are exactly above
  /// (or are dropped: exactly inside).
  void commit_exact(int p) {
    const int d = dim();
    for (std::size_t i = 0; i < horizon_.size(); ++i) {
      int* nb = mnbrs(horizon_[i].kept);
      for (int k = 0; k < d; ++k)
        if (nb[k] == horizon_[i].facet) {
          nb[k] = newf_[i];
          break;
        }
      if (d == 3) {
        exact_plane(newf_[i]);
      } else {
        exact_plane_nd(newf_[i]);
      }
    }
    for (const int f : visible_) {
      falive_[f] = 0;
      for (int q = fhead_[f]; q >= 0;) {
        const int next = pnext_[q];
        int owner = -1;
        if (q != p) {
          const Real* xq = point(q);
          for (const int nf : newf_)
            if (above_exact(nf, xq)) {
              push_outside(nf, q, distance(nf, xq));
              owner = nf;
              break;
            }
        }
        if (track_owners_) powner_[static_cast<std::size_t>(q)] = owner;
        q = next;
      }
      fhead_[f] = -1;
      free_.push_back(f);
    }
    for (const int nf : newf_)
      if (fhead_[nf] >= 0) pending_.push_back(nf);
  }

  /// The exact construction in 4-D and up (docs/quickhull.md, "Exact construction in d
  /// dimensions"): Quickhull over simplices whose visibility tests are exact orientation signs,
  /// as build_exact3() in 3-D. A facet (v_0, ..., v_{d-1}) stored with sign s has its outer side
  /// where s · orient(v_0, ..., v_{d-1}, x) > 0, orient being the sign of the (d+1) x (d+1)
  /// determinant with rows (x, 1) (ExactOrientation). The visible set of an insertion is
  /// exactly the set of facets the point lies strictly above, so it is connected, its boundary
  /// is a closed (d-2)-manifold and every new facet is a proper simplex: the simplicial hull is
  /// exact however degenerate the input, and extract() merges its coplanar facets at tol.
  /// Double plane distances decide wherever they exceed a per-facet error bound
  /// (exact_plane_nd()). False (nothing usable built) if the initial simplex is flat in exact
  /// arithmetic, the interior point is not strictly inside it, or a horizon does not close,
  /// which exact signs rule out.
  bool build_exact(Real tol) {
    const int d = dim();
    begin_exact_build(tol);
    // Initial simplex: facet k omits pivot k, its neighbour across pivot j is facet j; the
    // omitted pivot lies on the inner side, and so must the interior point.
    for (int k = 0; k <= d; ++k) {
      const int f = alloc_exact3();
      initial_facet(f, k);
      const int s = orient_facet(f, point(pivots_[k]));
      if (s == 0 || orient_facet(f, interior_) != s) return false;
      fsign_[f] = static_cast<signed char>(-s);
      exact_plane_nd(f);
    }
    return finish_exact_build();
  }

  /// Exact sign of orient(v_0, ..., v_{d-1}, x) over facet f's vertices (without its fsign_):
  /// ExactOrientation::filtered_sign() (a double determinant with a permanent bound) when it
  /// decides, else exactly. The cofactors of x's row depend on the facet only; they are
  /// computed at the facet's first exact test and kept (cofpool_), so each further test costs
  /// d + 1 expansion scalings instead of the (d + 1) 2^d of a whole determinant. Until the
  /// facet has them, dd_filtered_sign() (the double filter in double-double) is tried first:
  /// it decides most signs that the double filter leaves open on grasp wrench sets, so most
  /// facets never need their cofactors (Dex-Net set: exact construction 6.8 → 3.7 ms).
  int orient_facet(int f, const Real* x) const {
    const int d = dim();
    const Real* rows[kHullMaxDim + 1] = {};
    const int* v = fverts(f);
    for (int k = 0; k < d; ++k) rows[k] = point(v[k]);
    rows[d] = x;
    int s = ExactOrientation::filtered_sign(d, rows);
    if (s != 0) return s;
    if (fcof_[static_cast<std::size_t>(f)] != kNoCofactors)
      return orient_.cofactor_sign(d, facet_cofactors(f), x);
    s = ExactOrientation::dd_filtered_sign(d, rows);
    if (s != 0) return s;
    return orient_.cofactor_sign(d, facet_cofactors(f), x);
  }

  /// Exact builds: the cofactors of the last row of facet f's orientation determinant
  /// (ExactOrientation::cofactors() layout: d + 1 lengths, then d + 1 expansions), so that
  /// orient(facet, x) = sum_j c_j x_j + c_d. Computed at the first request and kept (cofpool_);
  /// the pointer is valid until the next facet's cofactors are computed.
  const double* facet_cofactors(int f) const {
    std::size_t& at = fcof_[static_cast<std::size_t>(f)];
    if (at == kNoCofactors) {
      const int d = dim();
      const Real* rows[kHullMaxDim + 1] = {};
      const int* v = fverts(f);
      for (int k = 0; k < d; ++k) rows[k] = point(v[k]);
      at = orient_.cofactors(d, rows, &cofpool_);
    }
    return cofpool_.data() + at;
  }

  /// Exact test: x strictly on the outer side of facet f (d >= 4). The double plane distance
  /// decides when it is farther from 0 than the facet's bound (exact_plane_nd()), the exact
  /// orientation otherwise.
  bool above_nd(int f, const Real* x) const {
    const Real dist = distance(f, x);
    if (dist > fbound_[f]) return true;
    if (dist < -fbound_[f]) return false;
    return orient_facet(f, x) * fsign_[f] > 0;
  }

  /// compute_plane() plus a bound on the error of distance(f, x) against the signed distance
  /// to the exact hyperplane through the facet's vertices, for x within the points' diameter
  /// D = 2R (docs/quickhull.md, "Exact construction in d dimensions"). The computed plane's
  /// residuals r_i = nᵀv_i − b at the vertices measure its tilt: the normal's error within the
  /// facet's span is at most |Δr| / σ_min(E), E the edge matrix [v_i − v_0], and over D that
  /// moves the distance by D times as much. With ρ = 2 d eps max|x| (the rounding of one
  /// distance) and σ a lower bound of σ_min(E) (1 / ||R⁻¹||_F of E's QR), the bound is
  /// 8 (2 √d D (max |r_i| + ρ) / σ + max |r_i| + 2ρ); infinite when E is singular within
  /// its own rounding. The double normal is oriented by the exact sign of the interior point
  /// (strictly inside), or where that is within the bound, of a point R along the normal.
  void exact_plane_nd(int f) {
    const int d = dim();
    Real r[kHullMaxDim * kHullMaxDim] = {};  // (d >= 4 here; zeroed for the compiler)
    compute_plane(f, r);
    const int* v = fverts(f);
    Real* n = mnormal(f);
    const Real eps = std::numeric_limits<Real>::epsilon();
    const Real rho = 2 * d * eps * ext_maxabs_;
    Real rmax = 0;
    for (int k = 0; k < d; ++k) rmax = std::max(rmax, std::abs(distance(f, point(v[k]))));
    // the edge matrix's largest entry, for the singularity threshold on R's diagonal
    const int m = d - 1;
    const Real* x0 = point(v[0]);
    Real emax = 0;
    for (int j = 0; j < m; ++j) {
      const Real* xj = point(v[j + 1]);
      for (int i = 0; i < d; ++i) emax = std::max(emax, std::abs(xj[i] - x0[i]));
    }
    // R(i, j) = r[j * d + i], i <= j: the Householder factor of the edge matrix
    bool singular = false;
    for (int j = 0; j < m; ++j)
      singular = singular || !(std::abs(r[j * d + j]) > 64 * d * eps * emax);
    Real bound = std::numeric_limits<Real>::infinity();
    if (!singular) {
      // ||R⁻¹||_F by back substitution, one column of R⁻¹ at a time
      Real frob = 0;
      Real col[kHullMaxDim];
      for (int j = 0; j < m; ++j) {
        for (int i = j; i >= 0; --i) {
          Real s = i == j ? Real(1) : Real(0);
          for (int c = i + 1; c <= j; ++c) s -= r[c * d + i] * col[c];
          col[i] = s / r[i * d + i];
          frob += col[i] * col[i];
        }
      }
      const Real sigma = 1 / std::sqrt(frob);
      const Real diameter = 2 * ext_radius_;
      bound = 8 * (2 * std::sqrt(Real(d)) * diameter * (rmax + rho) / sigma + rmax + 2 * rho);
    }
    fbound_[f] = bound;
    // orientation of the double normal: the interior point must be below
    Real side = distance(f, interior_);
    int expect = -1;  // the exact side of the test point
    if (!(std::abs(side) > bound)) {
      Real y[kHullMaxDim];
      for (int i = 0; i < d; ++i) y[i] = x0[i] + ext_radius_ * n[i];
      side = distance(f, y);
      expect = orient_facet(f, y) * fsign_[f];
      if (expect == 0) {  // the double normal lies in the facet's span: useless
        fbound_[f] = std::numeric_limits<Real>::infinity();
        return;
      }
    }
    if ((side > 0) != (expect > 0)) {
      for (int i = 0; i < d; ++i) n[i] = -n[i];
      fb_[f] = -fb_[f];
    }
  }

  /// Inserts p, exactly above facet f0 (d >= 4): deletes the facets p is exactly above (a
  /// connected set) and cones p over the horizon ridges. The new facet on the horizon ridge
  /// opposite slot k of a deleted facet D is D's vertex list with slot k replaced by p; it has
  /// D's sign (D's vertex off the ridge lies below it: the orientation of the new facet
  /// against it is that of D against p with two rows swapped). It is stored as p followed by
  /// the ridge vertices in increasing order, the sign flipped once per transposition, which is
  /// the layout match_new_facets() links. The deleted facets' outside points go to the first
  /// new facet they lie exactly above.
  bool insert_exact_nd(int p, int f0) {
    const int d = dim();
    begin_attempt(f0);
    find_exact_visible(point(p));
    if (horizon_.empty()) return false;
    newf_.clear();
    for (const Horizon& h : horizon_) {
      const int nf = alloc_exact3();
      const int* fv = fverts(h.facet);
      int* v = mverts(nf);
      int sign = fsign_[h.facet];
      // p moves from slot k to slot 0: k adjacent transpositions
      if (h.slot % 2 != 0) sign = -sign;
      v[0] = p;
      int c = 1;
      for (int k = 0; k < d; ++k)
        if (k != h.slot) v[c++] = fv[k];
      for (int i = 2; i < d; ++i)
        for (int j = i; j > 1 && v[j - 1] > v[j]; --j) {
          std::swap(v[j - 1], v[j]);
          sign = -sign;
        }
      int* nb = mnbrs(nf);
      nb[0] = h.kept;
      for (int k = 1; k < d; ++k) nb[k] = -1;
      fsign_[nf] = static_cast<signed char>(sign);
      newf_.push_back(nf);
    }
    if (!match_new_facets()) {
      for (const int nf : newf_) release_facet(nf);
      newf_.clear();
      return false;
    }
    commit_exact(p);
    return true;
  }

  /// Repair pass (docs/quickhull.md step 4), run only after an unchecked or merged insertion or
  /// a deferred point: such an insertion may leave a reflex cone, whose outside points were
  /// filed with the new facets only, and a deferred point may be inside now. Every point is
  /// tested against every facet (O(n F); beyond kRepairBudget point-facet pairs only the
  /// deferred points, as before this pass existed). Returns the number more than tol outside;
  /// with `act`, a non-vertex one is re-queued on the facet it is farthest above and a vertex
  /// (the surface is reflex at it) is re-inserted by add_point_merged(); *changed is set if
  /// either happened (else another round would find the same points).
  int repair(bool act, bool* changed) {
    int facets = 0;
    int vertex_stamp = stamp_vertices(&facets);
    const bool full = static_cast<double>(n_) * facets <= kRepairBudget;
    retry_.clear();
    if (full)
      for (int q = 0; q < n_; ++q) retry_.push_back(q);
    else
      retry_.swap(deferred_);
    deferred_.clear();
    int outside = 0;
    std::size_t reflex = 0;  // vertices outside a facet, moved to the front of retry_
    for (const int q : retry_) {
      Real best = tol_;
      const int f0 = farthest_facet(q, &best);
      if (f0 < 0) continue;
      ++outside;
      if (vstamp_[q] == vertex_stamp) {
        retry_[reflex++] = q;
      } else if (act) {
        push_outside(f0, q, best);
        pending_.push_back(f0);
        *changed = true;
      }
    }
    if (act)
      for (std::size_t i = 0; i < reflex; ++i) {
        const int q = retry_[i];
        Real best = tol_;
        const int f0 = farthest_facet(q, &best);
        if (f0 >= 0 && vstamp_[q] == vertex_stamp && add_point_merged(q, f0)) {
          *changed = true;
          vertex_stamp = stamp_vertices(&facets);  // the re-insertion changed the vertex set
        }
      }
    return outside;
  }

  /// True if every ridge of the simplicial surface is convex within tol: the vertex of each
  /// facet opposite a ridge lies at most tol above the neighbour's plane, judged by the
  /// neighbour's engine plane and, where that says no, by the accurate plane through its
  /// vertices (an inherited or sliver engine plane can be off by more than tol far from its
  /// vertices). O(F d²).
  bool surface_convex() const {
    const int d = dim();
    for (int f = 0; f < facet_capacity(); ++f) {
      if (!falive_[f]) continue;
      const int* nb = fnbrs(f);
      const int* v = fverts(f);
      for (int k = 0; k < d; ++k)
        if (distance(nb[k], point(v[k])) > tol_ && accurate_distance(nb[k], v[k]) > tol_)
          return false;
    }
    return true;
  }

  /// Appends to deferred_ every point more than tol above an alive facet, judged as
  /// surface_convex() judges (the engine plane, and where that says yes the accurate plane
  /// through the facet's vertices), and returns their number. A point in the ball about the
  /// points' mean that every facet's plane keeps more than tol/2 clear of is inside without a
  /// test. The m others (hull vertices among them) are tested by matrix products of blocks of
  /// points and facets: O(n d + F d + m F d). Skipped (0) beyond kContainmentBudget
  /// point-facet pairs (e.g. a 2-D hull of more than 2048 points on a circle, which would cost
  /// far more than the build).
  int defer_outside_points() {
    const int d = dim();
    Real c[kHullMaxDim] = {};
    for (int q = 0; q < n_; ++q)
      for (int i = 0; i < d; ++i) c[i] += point(q)[i];
    for (int i = 0; i < d; ++i) c[i] /= n_;
    Real r = std::numeric_limits<Real>::infinity();
    int facets = 0;
    for (int f = 0; f < facet_capacity(); ++f)
      if (falive_[f]) {
        r = std::min(r, -distance(f, c));
        ++facets;
      }
    const Real reach = r + Real(0.5) * tol_;
    const Real reach2 = reach > 0 ? reach * reach : Real(-1);
    near_.clear();
    for (int q = 0; q < n_; ++q) {
      const Real* x = point(q);
      Real s = 0;
      for (int i = 0; i < d; ++i) s += (x[i] - c[i]) * (x[i] - c[i]);
      if (s > reach2) near_.push_back(q);
    }
    if (static_cast<double>(near_.size()) * facets > kContainmentBudget) return 0;
    // blocks of kPoints points (d x m) times blocks of kFacets facets (d x nb): m x nb
    constexpr int kPoints = 256, kFacets = 64;
    near_pts_.resize(static_cast<std::size_t>(kPoints) * (d + kFacets));
    using Block = Eigen::Map<const Eigen::Matrix<Real, Dim, Eigen::Dynamic>>;
    int count = 0;
    for (std::size_t p0 = 0; p0 < near_.size(); p0 += kPoints) {
      const int m = static_cast<int>(std::min<std::size_t>(kPoints, near_.size() - p0));
      for (int k = 0; k < m; ++k)
        std::copy(point(near_[p0 + k]), point(near_[p0 + k]) + d, near_pts_.data() + k * d);
      const Block xs(near_pts_.data(), d, m);
      for (int f0 = 0; f0 < facet_capacity(); f0 += kFacets) {
        const int nb = std::min(kFacets, facet_capacity() - f0);
        Eigen::Map<Eigen::Matrix<Real, Eigen::Dynamic, Eigen::Dynamic>> e(
            near_pts_.data() + kPoints * d, m, nb);  // point p0 + k, facet f0 + j
        e.noalias() = xs.transpose() * Block(fnormal(f0), d, nb);
        for (int j = 0; j < nb; ++j) {
          const int f = f0 + j;
          if (!falive_[f] || !(e.col(j).maxCoeff() > fb_[f] + tol_)) continue;
          for (int k = 0; k < m; ++k) {
            const int q = near_[p0 + k];
            if (q < 0 || !(e(k, j) > fb_[f] + tol_) || !(accurate_distance(f, q) > tol_)) continue;
            deferred_.push_back(q);
            near_[p0 + k] = -1;  // (listed once)
            ++count;
          }
        }
      }
    }
    return count;
  }

  /// Distance of point q above the hyperplane through facet f's vertices: f's engine normal
  /// projected onto their orthogonal complement in double-double (accurate_null_vector(),
  /// which keeps its orientation), offset the long-double mean over the vertices.
  long double accurate_distance(int f, int q) const {
    const int d = dim();
    const int* v = fverts(f);
    Real n[kHullMaxDim];
    std::copy(fnormal(f), fnormal(f) + d, n);
    accurate_null_vector(pts_.data(), d, v, n);
    long double b = 0;
    for (int k = 0; k < d; ++k)
      for (int i = 0; i < d; ++i) b += static_cast<long double>(n[i]) * point(v[k])[i];
    b /= d;
    long double e = -b;
    for (int i = 0; i < d; ++i) e += static_cast<long double>(n[i]) * point(q)[i];
    return e;
  }

  /// Stamps every vertex of an alive facet in vstamp_ with a fresh stamp (returned) and counts
  /// the alive facets.
  int stamp_vertices(int* facets) {
    const int d = dim();
    ++stamp_;
    *facets = 0;
    for (int f = 0; f < facet_capacity(); ++f)
      if (falive_[f]) {
        ++*facets;
        const int* v = fverts(f);
        for (int k = 0; k < d; ++k) vstamp_[v[k]] = stamp_;
      }
    return stamp_;
  }

  /// The stamp of point v's last visit (stamp_vertices() marks the vertices of alive facets).
  int vertex_stamp(int v) const { return vstamp_[static_cast<std::size_t>(v)]; }

  /// Number of points more than t above some alive facet (O(n F)).
  int count_outside(Real t) const {
    int count = 0;
    for (int q = 0; q < n_; ++q) {
      Real dist = t;
      count += farthest_facet(q, &dist) >= 0 ? 1 : 0;
    }
    return count;
  }

  /// The alive facet point q is farthest above, if more than *dist (updated); else -1.
  int farthest_facet(int q, Real* dist) const {
    int best = -1;
    for (int f = 0; f < facet_capacity(); ++f)
      if (falive_[f]) {
        const Real e = distance(f, point(q));
        if (e > *dist) {
          *dist = e;
          best = f;
        }
      }
    return best;
  }

  // ---- facet access (valid after build) ----
  int facet_capacity() const { return static_cast<int>(falive_.size()); }
  bool alive(int f) const { return falive_[f] != 0; }
  const int* fverts(int f) const { return fv_.data() + static_cast<std::ptrdiff_t>(f) * dim(); }
  const int* fnbrs(int f) const { return fnb_.data() + static_cast<std::ptrdiff_t>(f) * dim(); }
  const Real* fnormal(int f) const { return fn_.data() + static_cast<std::ptrdiff_t>(f) * dim(); }
  /// Facet f's height proxy: min |R_jj| of the QR of its edge matrix (compute_plane, d >= 4),
  /// or a bound from the facet it was rotated from; the height over the longest edge of an
  /// exact 3-D build's triangle (exact_plane); 0 when unknown.
  Real fheight(int f) const { return fsig_[static_cast<std::size_t>(f)]; }
  Real foffset(int f) const { return fb_[f]; }
  Real distance(int f, const Real* x) const {
    const int d = dim();
    const Real* n = fnormal(f);
    Real s = -fb_[f];
    for (int i = 0; i < d; ++i) s += n[i] * x[i];
    return s;
  }

 private:
  struct Horizon {
    int facet;          // deleted facet
    int slot;           // its slot across the horizon ridge
    int kept;           // kept neighbour
    Real dist_deleted;  // distance of the new point to the deleted facet's plane (> threshold)
    Real dist_kept;     // ... to the kept facet's plane (<= threshold)
  };

  int* mverts(int f) { return fv_.data() + static_cast<std::ptrdiff_t>(f) * dim(); }
  int* mnbrs(int f) { return fnb_.data() + static_cast<std::ptrdiff_t>(f) * dim(); }
  Real* mnormal(int f) { return fn_.data() + static_cast<std::ptrdiff_t>(f) * dim(); }

  /// Deletion-set rules of one insertion attempt (docs/quickhull.md, step 3).
  enum class Spread {
    kFlood,    // every facet connected to the seed with distance > threshold
    kAdjacent  // facets p is above, plus their neighbours with distance > threshold
  };

  /// Strict attempts first: committed only if the new cone is convex within tol wherever the
  /// deletion set is ambiguous (cone_convex, no lost vertex): coplanar facets replaced
  /// (threshold -tol), then only those next to a visible facet, then visible-only (0), larger
  /// coplanar neighbourhoods (-8 tol, -64 tol) and +tol. If none is convex, the same thresholds
  /// without that check (the rule of earlier sessions; lost vertices are re-queued).
  bool try_insert(int p, int f0) {
    const Real t = tol_;
    if (add_point(p, f0, -t, Spread::kFlood, true) ||
        add_point(p, f0, -t, Spread::kAdjacent, true) ||
        add_point(p, f0, Real(0), Spread::kFlood, true) ||
        add_point(p, f0, -8 * t, Spread::kFlood, true) ||
        add_point(p, f0, -64 * t, Spread::kFlood, true) ||
        add_point(p, f0, t, Spread::kFlood, true))
      return true;
    if (stop_before_merging_) {  // the caller has the exact construction to fall back on
      exhausted_ = true;
      return false;
    }
    if (add_point_merged(p, f0)) return true;
    return add_point(p, f0, -t, Spread::kFlood, false) ||
           add_point(p, f0, -8 * t, Spread::kFlood, false) ||
           add_point(p, f0, -64 * t, Spread::kFlood, false) ||
           add_point(p, f0, Real(0), Spread::kFlood, false) ||
           add_point(p, f0, t, Spread::kFlood, false);
  }

  void set_rotate_tol() {
    Real ma = 0, r = 0;
    extent(&ma, &r);
    rotate_tol_ = std::min(tol_ / 16, Real(16) * dim() * std::numeric_limits<Real>::epsilon() * ma);
    // A double normal is off by about eps · extent / height, a far point's distance by
    // eps · extent² / height; below tol / 64 that is harmless (large tolerances, float input).
    const Real ext = std::max(ma, r);
    const Real eps = std::numeric_limits<Real>::epsilon();
    const Real rel = sliver_relative_height(dim());
    sliver_height_ = tol_ > 0 ? std::min(rel * ext, 64 * eps * ext * ext / tol_) : rel * ext;
  }

  void clear_facets() {
    fv_.clear();
    fnb_.clear();
    fn_.clear();
    fb_.clear();
    fsig_.clear();
    fhead_.clear();
    ffar_.clear();
    ffard_.clear();
    fstamp_.clear();
    fdel_.clear();
    fvd_.clear();
    falive_.clear();
    free_.clear();
    pending_.clear();
  }

  int alloc_facet() {
    const int d = dim();
    ++facets_created_;
    int f;
    if (!free_.empty()) {
      f = free_.back();
      free_.pop_back();
    } else {
      f = static_cast<int>(falive_.size());
      fv_.resize(fv_.size() + d);
      fnb_.resize(fnb_.size() + d);
      fn_.resize(fn_.size() + d);
      fb_.push_back(0);
      fsig_.push_back(0);
      fhead_.push_back(-1);
      ffar_.push_back(-1);
      ffard_.push_back(0);
      fstamp_.push_back(0);
      fdel_.push_back(0);
      fvd_.push_back(0);
      falive_.push_back(0);
    }
    falive_[f] = 1;
    fhead_[f] = -1;
    ffar_[f] = -1;
    ffard_[f] = 0;
    fstamp_[f] = 0;
    return f;
  }

  void release_facet(int f) {
    falive_[f] = 0;
    free_.push_back(f);
  }

  /// Files q (not a vertex) with the new facets: outside set of the first one it is more than
  /// tol above, else dropped (inside). A point dropped within tol of a new facet's plane is
  /// kept for recheck_dropped().
  void classify_new(int q) {
    const Real* xq = point(q);
    Real top = -std::numeric_limits<Real>::infinity();
    for (const int nf : newf_) {
      const Real dist = distance(nf, xq);
      if (dist > tol_) {
        push_outside(nf, q, dist);
        return;
      }
      top = std::max(top, dist);
    }
    if (top > -tol_) recheck_.push_back(q);
  }

  /// Bug B19 (docs/known_hull_bugs.md): Quickhull drops a point of a deleted facet's outside
  /// set that no new facet sees, as inside. That holds for a point strictly below the new
  /// cone, not for one in (within tol of) a new facet's hyperplane: on a 4-D cube whose
  /// corners are exactly coplanar, a corner in the hyperplane of a new facet lay 0.5 beyond a
  /// kept facet far from the horizon, and was lost. Bug B21: a vertex an insertion removed,
  /// just inside the new cone, ended 1.27 tol outside after a later insertion deleted facets
  /// it was below. The points classify_new() dropped within tol of a new facet's plane and the
  /// vertices commit() removed within 2 tol of the cone are tested against every alive facet
  /// when the queue is empty; one more than tol outside is filed with the facet it is farthest
  /// above. True if any was. O(k F d) for k such points. Containment as such is guaranteed by
  /// defer_outside_points() at the end of the build (bug B22); this list is kept because it
  /// files its points while the queue still runs, and it is the only check of hulls above the
  /// budgets of that scan and of the repair pass (kContainmentBudget, kRepairBudget).
  bool recheck_dropped() {
    if (recheck_.empty()) return false;
    int facets = 0;
    const int stamp = stamp_vertices(&facets);
    bool any = false;
    for (const int q : recheck_) {
      if (vstamp_[q] == stamp) continue;  // (a vertex: the repair pass tests those)
      vstamp_[q] = stamp;                 // (a point listed twice is tested once)
      Real best = tol_;
      const int f = farthest_facet(q, &best);
      if (f < 0) continue;
      push_outside(f, q, best);
      pending_.push_back(f);
      any = true;
    }
    recheck_.clear();
    return any;
  }

  /// The new facet point q lies farthest above, if more than tol above it, else -1; *top gets
  /// that largest distance.
  int farthest_new_facet(int q, Real* top) const {
    int best = -1;
    *top = -std::numeric_limits<Real>::infinity();
    for (const int nf : newf_) {
      const Real dist = distance(nf, point(q));
      if (dist > *top) {
        *top = dist;
        best = nf;
      }
    }
    return *top > tol_ ? best : -1;
  }

  void push_outside(int f, int q, Real dist) {
    pnext_[q] = fhead_[f];
    fhead_[f] = q;
    if (ffar_[f] < 0 || dist > ffard_[f]) {
      ffar_[f] = q;
      ffard_[f] = dist;
    }
  }

  void remove_outside(int f, int q) {
    int prev = -1;
    for (int c = fhead_[f]; c >= 0; prev = c, c = pnext_[c]) {
      if (c != q) continue;
      if (prev < 0)
        fhead_[f] = pnext_[c];
      else
        pnext_[prev] = pnext_[c];
      break;
    }
    ffar_[f] = -1;
    ffard_[f] = 0;
    for (int c = fhead_[f]; c >= 0; c = pnext_[c]) {
      const Real dist = distance(f, point(c));
      if (ffar_[f] < 0 || dist > ffard_[f]) {
        ffar_[f] = c;
        ffard_[f] = dist;
      }
    }
  }

  /// Plane through the facet's d vertices, oriented away from the interior point; the offset
  /// is the mean of n^T v over the vertices. A sliver simplex (height below sliver_height_:
  /// |edge| in 2-D, the smaller triangle height in 3-D, min |R_jj| of the QR otherwise) gets
  /// its normal recomputed in double-double arithmetic, because the double normal is only
  /// accurate to about eps · extent / height. fsig_[f] receives min |R_jj| (d >= 4). With
  /// `r` (d >= 4, kHullMaxDim² entries), the upper triangle of r receives the Householder
  /// factor R of the edge matrix [v_k − v_0] (R(i, j) = r[j·d + i], i <= j).
  void compute_plane(int f, Real* r = nullptr) {
    const int d = dim();
    const int* v = mverts(f);
    Real* n = mnormal(f);
    const Real* x0 = point(v[0]);
    Real sig = 0;
    bool sliver = false;
    if (d == 2) {
      const Real* x1 = point(v[1]);
      n[0] = x1[1] - x0[1];
      n[1] = x0[0] - x1[0];
    } else if (d == 3) {
      const Real* x1 = point(v[1]);
      const Real* x2 = point(v[2]);
      const Real a0 = x1[0] - x0[0], a1 = x1[1] - x0[1], a2 = x1[2] - x0[2];
      const Real b0 = x2[0] - x0[0], b1 = x2[1] - x0[1], b2 = x2[2] - x0[2];
      n[0] = a1 * b2 - a2 * b1;
      n[1] = a2 * b0 - a0 * b2;
      n[2] = a0 * b1 - a1 * b0;
      // height² = |a × b|² / max(|a|², |b|²), compared without square roots
      const Real l2 = std::max(a0 * a0 + a1 * a1 + a2 * a2, b0 * b0 + b1 * b1 + b2 * b2);
      const Real c2 = n[0] * n[0] + n[1] * n[1] + n[2] * n[2];
      sliver = c2 < sliver_height_ * sliver_height_ * l2;
    } else {
      Real local[kHullMaxDim * kHullMaxDim];
      Real* a = r ? r : local;
      for (int k = 1; k < d; ++k) {
        const Real* xk = point(v[k]);
        for (int i = 0; i < d; ++i) a[(k - 1) * d + i] = xk[i] - x0[i];
      }
      sig = householder_null_vector(a, d, n);
      sliver = sig < sliver_height_;
    }
    if (d <= 3) {
      Real nn = 0;
      for (int i = 0; i < d; ++i) nn += n[i] * n[i];
      nn = std::sqrt(nn);
      if (d == 2) sliver = nn < sliver_height_;
      if (nn > 0)
        for (int i = 0; i < d; ++i) n[i] /= nn;
    }
    if (sliver) accurate_null_vector(pts_.data(), d, v, n);
    if (d >= 4) fsig_[f] = sig;  // read by rotate_plane (d >= 4 only)
    Real b = 0;
    for (int k = 0; k < d; ++k) {
      const Real* xk = point(v[k]);
      Real s = 0;
      for (int i = 0; i < d; ++i) s += n[i] * xk[i];
      b += s;
    }
    b /= static_cast<Real>(d);
    Real side = -b;
    for (int i = 0; i < d; ++i) side += n[i] * interior_[i];
    if (side > 0) {
      for (int i = 0; i < d; ++i) n[i] = -n[i];
      b = -b;
    }
    fb_[f] = b;
  }

  /// Plane of new facet nf = ridge + p by rotating about the horizon ridge: the ridge's normal
  /// space is span(n_kept, n_deleted) and n ∝ dist_deleted·n_kept − dist_kept·n_deleted is
  /// orthogonal to p − r for every ridge point r. O(d²) instead of a QR; accepted only if every
  /// vertex lies within rotate_tol_ of the resulting plane (else the caller falls back to QR).
  bool rotate_plane(int nf, const Horizon& h) {
    const int d = dim();
    const Real* nk = fnormal(h.kept);
    const Real* nd = fnormal(h.facet);
    Real* n = mnormal(nf);
    const Real a = h.dist_deleted, b = -h.dist_kept;
    // Height proxy of the new simplex: its ridge is a face of the deleted facet's simplex, and
    // p lies at least max(|a|, |b|) from the ridge's flat. A sliver takes the QR path (and the
    // double-double normal there): the rotated normal inherits eps · extent / height errors.
    const Real sig = std::min(fsig_[h.facet], std::max(std::abs(a), std::abs(b)));
    if (!(sig >= sliver_height_)) return false;
    fsig_[nf] = sig;
    Real nn = 0;
    for (int i = 0; i < d; ++i) {
      n[i] = a * nk[i] + b * nd[i];
      nn += n[i] * n[i];
    }
    if (!(nn > 0)) return false;
    const Real inv = 1 / std::sqrt(nn);
    for (int i = 0; i < d; ++i) n[i] *= inv;
    const int* v = fverts(nf);
    Real lo = 0, hi = 0;
    for (int k = 0; k < d; ++k) {
      const Real* x = point(v[k]);
      Real s = 0;
      for (int i = 0; i < d; ++i) s += n[i] * x[i];
      if (k == 0 || s < lo) lo = s;
      if (k == 0 || s > hi) hi = s;
    }
    if (!(hi - lo <= rotate_tol_)) return false;
    const Real off = 0.5 * (lo + hi);
    Real side = -off;
    for (int i = 0; i < d; ++i) side += n[i] * interior_[i];
    if (!(side < 0)) return false;
    fb_[nf] = off;
    return true;
  }

  /// A new facet on the horizon ridge between deleted D and kept K takes the plane of src = K
  /// (p within tol of K: it extends K) or D (p within tol of D: it re-fans D's patch): all its
  /// vertices lie within tol of that plane, while the plane through them can be tilted
  /// arbitrarily when p is near the ridge's flat (a sliver). docs/quickhull.md step 3.
  void inherit_plane(int nf, int src) {
    const int d = dim();
    const Real* ns = fnormal(src);
    Real* n = mnormal(nf);
    for (int i = 0; i < d; ++i) n[i] = ns[i];
    fb_[nf] = fb_[src];
    fsig_[nf] = 0;  // not through its ridges exactly: children take the QR path
  }

  static std::uint64_t mix(std::uint64_t h, std::uint64_t x) {
    h ^= x + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2);
    return h;
  }

  /// Hash of the ridge of new facet f opposite slot k (k >= 1): a commutative sum of
  /// per-vertex hashes of vertices 1..d-1 except k.
  static std::uint64_t vertex_hash(int v) {
    std::uint64_t x = static_cast<std::uint64_t>(v) + 0x9e3779b97f4a7c15ULL;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
    return x ^ (x >> 31);
  }
  bool ridge_equal(int f, int k, int g, int l) const {
    const int d = dim();
    const int* a = fverts(f);
    const int* b = fverts(g);
    int i = 1, j = 1;
    while (true) {
      if (i == k) ++i;
      if (j == l) ++j;
      if (i >= d || j >= d) return i >= d && j >= d;
      if (a[i] != b[j]) return false;
      ++i;
      ++j;
    }
  }

  /// Connects the new facets' ridges through p; false if the horizon is not a closed manifold.
  bool match_new_facets() {
    const int d = dim();
    const std::size_t entries = newf_.size() * static_cast<std::size_t>(d - 1);
    std::size_t size = 16;
    while (size < 2 * entries) size <<= 1;
    if (table_.size() < size) {
      table_.resize(size);
      table_stamp_.assign(size, 0);
      table_gen_ = 0;
    }
    size = table_.size();
    ++table_gen_;
    if (table_gen_ == 0) {
      std::fill(table_stamp_.begin(), table_stamp_.end(), 0u);
      table_gen_ = 1;
    }
    const std::size_t mask = size - 1;
    std::size_t open = 0;
    for (const int f : newf_) {
      const int* v = fverts(f);
      std::uint64_t vh[kHullMaxDim];
      std::uint64_t total = 0;
      for (int k = 1; k < d; ++k) {
        vh[k] = vertex_hash(v[k]);
        total += vh[k];
      }
      for (int k = 1; k < d; ++k) {
        const std::uint64_t key = total - vh[k];
        std::size_t h = static_cast<std::size_t>(key) & mask;
        while (true) {
          if (table_stamp_[h] != table_gen_) {
            table_stamp_[h] = table_gen_;
            table_[h] = Slot{key, f, k, false};
            ++open;
            break;
          }
          Slot& s = table_[h];
          if (s.key == key && ridge_equal(f, k, s.facet, s.slot)) {
            if (s.matched) return false;  // a third facet on one ridge
            s.matched = true;
            mnbrs(f)[k] = s.facet;
            mnbrs(s.facet)[s.slot] = f;
            --open;
            break;
          }
          h = (h + 1) & mask;
        }
      }
    }
    return open == 0;
  }

  /// Tries to add point p (outside facet f0); facets connected to f0 with distance > threshold
  /// are replaced. Returns false (and leaves the hull unchanged) if the horizon is degenerate.
  bool add_point(int p, int f0, Real threshold, Spread spread, bool strict) {
    const int d = dim();
    const Real* x = point(p);
    begin_attempt(f0);
    fvd_[f0] = distance(f0, x);
    bool ambiguous = false;  // a deleted facet p is not > tol above, or a kept one not tol below
    for (std::size_t i = 0; i < visible_.size(); ++i) {
      const int f = visible_[i];
      const bool expand = spread == Spread::kFlood || fvd_[f] > 0;
      ambiguous |= !(fvd_[f] > tol_);
      const int* nb = fnbrs(f);
      for (int k = 0; k < d; ++k) {
        const int g = nb[k];
        if (first_visit(g, x) && fvd_[g] > (expand ? threshold : Real(0))) {
          fdel_[g] = 1;
          visible_.push_back(g);
        }
        if (!fdel_[g]) {
          horizon_.push_back(Horizon{f, k, g, fvd_[f], fvd_[g]});
          ambiguous |= fvd_[g] > -tol_;
        }
      }
    }
    // Every facet deleted (a threshold below −tol on a hull that is thin at that scale): no
    // horizon, no cone. Committing would leave an empty hull (it did, on a noisy cube surface
    // of 10^5 points: status kOk with 0 facets); this attempt fails instead.
    if (horizon_.empty()) return false;
    // New facets: [p, sorted ridge vertices], neighbour 0 = the kept facet.
    newf_.clear();
    bool folded = false;
    for (const Horizon& h : horizon_) folded |= new_facet_folds(p, h);
    if (folded || !match_new_facets() || (strict && ambiguous && !cone_convex())) {
      discard_new_facets();
      return false;
    }
    return commit(p, strict);
  }

  /// Merged insertion (docs/quickhull.md step 4), the last checked attempt and the repair of a
  /// vertex that sticks out of a facet: the deletion set starts as the -tol flood from f0 (plus
  /// every facet incident to p when p is already a vertex) and grows by the kept facets at
  /// every defect of the trial cone — a fold at a horizon ridge, a reflex ridge between two new
  /// facets (both kept facets), a new-facet component other than the largest one (an island
  /// of kept facets inside the deletion set) — until the cone is a convex closed manifold
  /// within tol. Deleted vertices left above the cone are re-queued. This is the simplicial
  /// counterpart of Qhull's merging of non-convex new facets into their neighbours (Barber et
  /// al. 1996, "merged facets"; Qhull's concave merges): the facets that make the new surface
  /// reflex are removed together instead of being committed. Bounded: at most
  /// kMaxMergeSteps growth steps; false (hull unchanged) if no convex cone was found.
  bool add_point_merged(int p, int f0) {
    const int d = dim();
    const Real* x = point(p);
    ++stamp_;
    visible_.clear();
    const auto remove = [&](int f) {
      fstamp_[f] = stamp_;
      fdel_[f] = 1;
      fvd_[f] = distance(f, x);
      visible_.push_back(f);
    };
    remove(f0);
    int star = 0;  // facets incident to p (p re-inserted as a vertex), all deleted
    for (int f = 0; f < facet_capacity(); ++f)
      if (falive_[f] && has_vertex(f, p)) {
        ++star;
        if (fstamp_[f] != stamp_) remove(f);
      }
    for (std::size_t i = 0; i < visible_.size(); ++i) {
      const int* nb = fnbrs(visible_[i]);
      for (int k = 0; k < d; ++k) {
        const int g = nb[k];
        if (first_visit(g, x) && fvd_[g] > -tol_) {
          fdel_[g] = 1;
          visible_.push_back(g);
        }
      }
    }
    for (int step = 0;; ++step) {
      horizon_.clear();
      for (const int f : visible_) {
        const int* nb = fnbrs(f);
        for (int k = 0; k < d; ++k) {
          const int g = nb[k];
          first_visit(g, x);
          if (!fdel_[g]) horizon_.push_back(Horizon{f, k, g, fvd_[f], fvd_[g]});
        }
      }
      if (horizon_.empty()) return false;  // everything deleted
      newf_.clear();
      grow_.clear();
      for (const Horizon& h : horizon_)
        if (new_facet_folds(p, h)) grow_.push_back(h.kept);
      if (grow_.empty()) {
        if (!match_new_facets()) {
          discard_new_facets();
          return false;
        }
        reflex_and_island_facets();
      }
      if (grow_.empty()) break;
      discard_new_facets();
      if (step >= kMaxMergeSteps) return false;
      for (const int g : grow_)
        if (!fdel_[g]) {
          fdel_[g] = 1;
          visible_.push_back(g);
        }
    }
    // Every facet incident to p must be deleted (else p would be a vertex twice).
    if (star > 0) {
      int deleted = 0;
      for (const int f : visible_) deleted += has_vertex(f, p) ? 1 : 0;
      if (deleted != star) {
        discard_new_facets();
        return false;
      }
    }
    dirty_ = true;  // interior points next to a deleted kept facet may be outside now
    return commit(p, false);
  }

  bool has_vertex(int f, int q) const {
    const int* v = fverts(f);
    for (int k = 0; k < dim(); ++k)
      if (v[k] == q) return true;
    return false;
  }

  /// First visit of facet g in the current attempt (stamp_): stamps it, stores the distance of
  /// x to its plane in fvd_ and marks it kept. False if g was visited already.
  bool first_visit(int g, const Real* x) {
    if (fstamp_[g] == stamp_) return false;
    fstamp_[g] = stamp_;
    fvd_[g] = distance(g, x);
    fdel_[g] = 0;
    return true;
  }

  /// Appends to grow_ the kept facets of both new facets at every ridge between new facets that
  /// is reflex by more than tol, and those of the new facets outside the largest connected
  /// component of the cone.
  void reflex_and_island_facets() {
    const int d = dim();
    for (const int f : newf_) {
      const int* nb = fnbrs(f);
      const int* v = fverts(f);
      for (int k = 1; k < d; ++k) {
        const int g = nb[k];
        if (g < f) continue;
        const int* gnb = fnbrs(g);
        int l = 1;
        while (l < d && gnb[l] != f) ++l;
        if (distance(f, point(fverts(g)[l])) > tol_ || distance(g, point(v[k])) > tol_) {
          grow_.push_back(nb[0]);
          grow_.push_back(gnb[0]);
        }
      }
    }
    // Connected components of the cone through new-new ridges (mark_: 1 + component id).
    if (mark_.size() < falive_.size()) mark_.resize(falive_.size(), 0);
    int comps = 0, best = 0;
    std::size_t best_size = 0;
    comp_.clear();
    for (const int f : newf_) {
      if (mark_[f] != 0) continue;
      const std::size_t start = comp_.size();
      ++comps;
      mark_[f] = comps;
      comp_.push_back(f);
      for (std::size_t i = start; i < comp_.size(); ++i) {
        const int* nb = fnbrs(comp_[i]);
        for (int k = 1; k < d; ++k)
          if (mark_[nb[k]] == 0) {
            mark_[nb[k]] = comps;
            comp_.push_back(nb[k]);
          }
      }
      if (comp_.size() - start > best_size) {
        best_size = comp_.size() - start;
        best = comps;
      }
    }
    for (const int f : newf_) {
      if (comps > 1 && mark_[f] != best) grow_.push_back(fnbrs(f)[0]);
      mark_[f] = 0;
    }
  }

  /// Creates the new facet [p, ridge of h] (neighbour 0 = the kept facet) and appends it to
  /// newf_. Returns true if it folds over the kept facet: the kept facet's vertex opposite the
  /// horizon ridge lies more than tol above it (it would cover part of the surface twice).
  bool new_facet_folds(int p, const Horizon& h) {
    const int d = dim();
    const int nf = alloc_facet();
    int* v = mverts(nf);
    const int* dv = fverts(h.facet);
    v[0] = p;
    int c = 1;
    for (int k = 0; k < d; ++k)
      if (k != h.slot) v[c++] = dv[k];
    std::sort(v + 1, v + d);
    mnbrs(nf)[0] = h.kept;
    if (std::abs(h.dist_kept) <= tol_)
      inherit_plane(nf, h.kept);
    else if (std::abs(h.dist_deleted) <= tol_)
      inherit_plane(nf, h.facet);
    else if (d <= 3 || !rotate_plane(nf, h))
      compute_plane(nf);
    newf_.push_back(nf);
    const int* kv = fverts(h.kept);
    const int* kn = fnbrs(h.kept);
    for (int k = 0; k < d; ++k)
      if (kn[k] == h.facet) return distance(nf, point(kv[k])) > tol_;
    return false;
  }

  void discard_new_facets() {
    for (const int nf : newf_) release_facet(nf);
    newf_.clear();
  }

  /// Commits the cone newf_ over horizon_ (deleting visible_). Vertices of deleted facets that
  /// are not on the new facets leave the hull: each must lie within tol below every new facet
  /// (deleting coplanar facets can otherwise cut them off). Strict: such a vertex rejects the
  /// attempt (false, nothing changed); otherwise it is re-queued as an outside point of the new
  /// facet it is farthest above.
  bool commit(int p, bool strict) {
    const int d = dim();
    lost_.clear();
    bool any_coplanar = false;
    for (const int f : visible_) any_coplanar |= !(fvd_[f] > 0);
    for (const int nf : newf_) {
      const int* v = fverts(nf);
      for (int k = 0; k < d; ++k) vstamp_[v[k]] = stamp_;
    }
    // The vertices the insertion removes: the coplanar deleted facets' first (those p is not
    // strictly above), of which one more than tol above a new facet fails a strict attempt
    // (or is re-queued), then the others. A removed vertex within 2 tol of the new cone is
    // kept for recheck_dropped(): a later insertion that deletes facets it is below can cut
    // the surface in under it (bug B21).
    const auto coplanar = [&](int f) { return any_coplanar && !(fvd_[f] > 0); };
    // Vertex k of deleted facet f, each vertex once (-2 when seen): the new facet it is more
    // than tol above, or -1
    const auto removed = [&](int f, int k) {
      const int q = fverts(f)[k];
      if (vstamp_[q] == stamp_) return -2;
      vstamp_[q] = stamp_;
      Real top = 0;
      const int best = farthest_new_facet(q, &top);
      if ((best < 0 || !coplanar(f)) && top > -2 * tol_) recheck_.push_back(q);
      return best;
    };
    for (const int f : visible_)
      for (int k = 0; k < d && coplanar(f); ++k) {
        const int best = removed(f, k);
        if (best < 0) continue;
        if (strict) {
          discard_new_facets();
          return false;
        }
        lost_.push_back(fverts(f)[k]);
        lost_.push_back(best);
      }
    for (const int f : visible_)
      for (int k = 0; k < d && !coplanar(f); ++k) removed(f, k);
    // Commit: re-link kept facets, retire deleted ones, redistribute their outside points.
    if (!strict) dirty_ = true;
    for (std::size_t i = 0; i < horizon_.size(); ++i) {
      const Horizon& h = horizon_[i];
      int* nb = mnbrs(h.kept);
      for (int k = 0; k < d; ++k)
        if (nb[k] == h.facet) {
          nb[k] = newf_[i];
          break;
        }
    }
    for (const int f : visible_) {
      falive_[f] = 0;
      int q = fhead_[f];
      while (q >= 0) {
        const int next = pnext_[q];
        if (q != p) classify_new(q);
        q = next;
      }
      fhead_[f] = -1;
      free_.push_back(f);
    }
    for (std::size_t i = 0; i < lost_.size(); i += 2) {
      if (requeued_ >= n_) break;  // guard against ping-pong between coplanar points
      ++requeued_;
      push_outside(lost_[i + 1], lost_[i], distance(lost_[i + 1], point(lost_[i])));
    }
    for (const int nf : newf_)
      if (fhead_[nf] >= 0) pending_.push_back(nf);
    return true;
  }

  /// True if every ridge between two new facets is convex within tol: the vertex of each new
  /// facet opposite a shared ridge lies at most tol above the other facet's plane.
  bool cone_convex() const {
    const int d = dim();
    for (const int f : newf_) {
      const int* nb = fnbrs(f);
      const int* v = fverts(f);
      for (int k = 1; k < d; ++k) {
        const int g = nb[k];
        if (g < f) continue;  // each pair once, both directions
        const int* gnb = fnbrs(g);
        int l = 1;
        while (l < d && gnb[l] != f) ++l;
        if (distance(f, point(fverts(g)[l])) > tol_ || distance(g, point(v[k])) > tol_)
          return false;
      }
    }
    return true;
  }

  struct Slot {
    std::uint64_t key;
    int facet;
    int slot;
    bool matched;
  };

  int d_ = Dim == Eigen::Dynamic ? 0 : Dim;
  int n_ = 0;
  int rank_ = -1;
  Real tol_ = 0;
  Real rotate_tol_ = 0;
  Real sliver_height_ = 0;  // facets lower than this get double-double planes
  static constexpr int kMaxRepairRounds = 8;
  static constexpr double kRepairBudget = 1 << 26;       // point-facet pairs of a full repair scan
  static constexpr double kContainmentBudget = 1 << 22;  // of defer_outside_points()
  int stamp_ = 0;
  int skipped_ = 0;
  long facets_created_ = 0;
  bool dirty_ = false;
  bool exact_ = false;
  bool stop_before_merging_ = false;  // set_stop_before_merging()
  bool exhausted_ = false;
  static constexpr int kMaxMergeSteps = 64;
  std::vector<int> grow_, comp_;  // add_point_merged: facets to delete next, component BFS
  std::vector<int> mark_;         // per facet scratch of add_point_merged (0 outside it)
  std::vector<Real> pts_;
  int pivots_[kHullMaxDim + 1] = {};
  Real basis_[kHullMaxDim * kHullMaxDim] = {};
  Real interior_[kHullMaxDim] = {};
  // facets (struct of arrays)
  std::vector<int> fv_, fnb_;
  std::vector<Real> fn_, fb_;
  std::vector<Real> fsig_;  // per facet: height proxy of its simplex (see compute_plane)
  std::vector<int> fhead_, ffar_;
  std::vector<Real> ffard_;
  std::vector<int> fstamp_;
  std::vector<Real> fvd_;
  std::vector<unsigned char> fdel_, falive_;
  std::vector<int> free_, pending_;
  // finish_exact_build(): the order switches to finish_in_random_order() past kFanFactor new
  // facets per point inserted (plus kFanSlack); there, per point the facet whose outside
  // list holds it (-1: none, kept by commit_exact() while track_owners_), and the order
  static constexpr long kFanFactor = 16;
  static constexpr long kFanSlack = 4096;
  bool track_owners_ = false;
  std::vector<int> powner_, shuffled_;
  // points
  std::vector<int> pnext_;
  std::vector<int> vstamp_;   // per point: stamp_ of the last insertion that visited it
  std::vector<int> lost_;     // (vertex, new facet) pairs re-queued by a last-resort insertion
  std::vector<int> recheck_;  // recheck_dropped(): dropped points and removed vertices near
                              // the new cones
  std::vector<int> deferred_, retry_;  // points whose insertion failed, retried later
  std::vector<int> near_;              // defer_outside_points(): points outside its ball
  std::vector<Real> near_pts_;         // a block of their coordinates, and its distances
  // build_exact3
  std::vector<Real> fbound_;  // per facet: error bound of its double plane distance
  Real ext_maxabs_ = 0, ext_radius_ = 0;
  std::vector<signed char> fsign_;   // per facet: outer side = sign · orient3d(v0, v1, v2, x) > 0
  mutable ExactOrientation orient_;  // build_exact: exact d-D orientation scratch
  static constexpr std::size_t kNoCofactors = static_cast<std::size_t>(-1);
  mutable std::vector<std::size_t> fcof_;  // per facet: its cofactors in cofpool_, or none
  mutable std::vector<double> cofpool_;    // build_exact: cofactor expansions of facets
  std::vector<int> xstart_,
      xend_;  // per point: new triangle whose horizon edge starts / ends there
  int requeued_ = 0;

  // per-insertion scratch
  std::vector<int> visible_, newf_;
  std::vector<Horizon> horizon_;
  std::vector<Slot> table_;
  std::vector<unsigned> table_stamp_;
  unsigned table_gen_ = 0;
};

}  // namespace detail
}  // namespace graspkit
