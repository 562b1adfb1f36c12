#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "graspkit/geometry/detail/hull_input.hpp"
#include "graspkit/geometry/detail/hull_linalg.hpp"

#if defined(__SSE2__) && (defined(__x86_64__) || defined(__i386__))
#include <emmintrin.h>
#define GRASPKIT_DETAIL_OQ_SSE2 1
#else
#define GRASPKIT_DETAIL_OQ_SSE2 0
#endif

// The incremental simplicial hull behind origin_query(): a Quickhull-style insertion engine
// (Barber, Dobkin & Huhdanpaa 1996) specialised for the expanding-polytope query of Zheng 2013.
// Differences from the general engine (quickhull_engine.hpp):
//  * no outside sets: the caller picks the point to insert (a support point);
//  * every facet keeps its vertices sorted, so a new facet is a merge, not a sort;
//  * facets are one array of structs (plane, vertices and neighbours side by side);
//  * a facet's offset b is min_i nᵀv_i over its vertices, which makes every offset a
//    rigorous lower bound of |y| for the points y of the facet's simplex (see origin_query.hpp);
//  * a budget on the facets created, so an insertion never runs away;
//  * facet ids are reused, each allocation gets a new serial number (for lazy heaps).
// Robustness: the new facets' horizon must be a closed manifold and must not fold over a kept
// facet, otherwise the insertion is retried with other visibility thresholds (up to the thick
// facets of the general engine: visible AND coplanar facets replaced) or refused.

namespace graspkit {
namespace detail {

/// Outcome of OriginQueryEngine::insert().
enum class OqInsert {
  kOk,          ///< point added, new_facets() lists the cone
  kDegenerate,  ///< every threshold gave a non-manifold or folded horizon; hull unchanged
  kBudget       ///< the facet budget would be exceeded; hull unchanged
};

template <int Dim>
class OriginQueryEngine {
 public:
  using Real = double;
  /// Storage per facet (the run-time dimension is at most this).
  static constexpr int kS = Dim == Eigen::Dynamic ? kHullMaxDim : Dim;

  struct Facet {
    Real n[kS];  // unit outward normal
    Real b;      // min over the vertices of nᵀv
    Real vd;     // scratch: distance of the point being inserted
    int v[kS];   // vertex indices, ascending
    int nb[kS];  // nb[k]: the facet across the ridge opposite v[k]
    unsigned serial;
    unsigned stamp;
    unsigned char alive;
    unsigned char del;
  };

  int dim() const { return Dim == Eigen::Dynamic ? d_ : Dim; }
  int num_points() const { return n_; }
  const Real* point(int j) const { return pts_.data() + static_cast<std::ptrdiff_t>(j) * dim(); }
  Real max_abs() const { return maxabs_; }
  Real radius() const { return radius_; }

  /// Copies the d × n points into the engine (as doubles) and measures their extent.
  template <typename Derived>
  void load(const Eigen::MatrixBase<Derived>& points) {
    d_ = static_cast<int>(points.rows());
    n_ = static_cast<int>(points.cols());
    load_hull_points(points, pts_);
    hull_point_extent(pts_.data(), dim(), n_, &maxabs_, &radius_);
    used_.assign(static_cast<std::size_t>(n_), 0);
  }

  /// Scales the loaded points by the power of two 2^k that brings max |x_ij| into [1, 2)
  /// when it lies outside the safe range (normalizing_exponent(), hull_input.hpp), and
  /// measures their extent again; returns k (0: unchanged).
  int normalize_scale() {
    const int k = normalizing_exponent(maxabs_);
    if (k != 0) {
      scale_by_power_of_two(pts_.data(), pts_.size(), k);
      hull_point_extent(pts_.data(), dim(), n_, &maxabs_, &radius_);
    }
    return k;
  }

  /// Affine rank by greedy pivoting (hull_linalg.hpp); pivots() gives rank + 1 point indices.
  int compute_rank(Real tol) {
    Real basis[kHullMaxDim * kHullMaxDim];
    return greedy_affine_pivots(pts_.data(), dim(), n_, tol, pivots_, basis);
  }
  const int* pivots() const { return pivots_; }

  /// Starts the hull as the simplex of the d + 1 given points (affinely independent).
  /// `max_created` bounds the facets created by all later insertions.
  void init_simplex(const int* simplex, Real tol, long max_created) {
    const int d = dim();
    tol_ = tol;
    rotate_tol_ = std::min(tol / 16, Real(16) * d * std::numeric_limits<Real>::epsilon() * maxabs_);
    max_created_ = max_created;
    created_ = 0;
    f_.clear();
    queue_.clear();
    free_.clear();
    if (f_.capacity() < 512) {  // one allocation instead of a doubling sequence
      f_.reserve(512);
      queue_.reserve(512);
    }
    const int bits = d > 2 ? std::min(32, 64 / (d - 2)) : 32;
    exact_keys_ = d > 2 && static_cast<long long>(n_) < (1LL << bits) - 1;
    // match_cone packs d − 1 indices per key: 12 bits each in 6-D (fewer than 4095 points)
    const int cone_bits = std::min(32, 64 / (d - 1));
    fast_keys_ = static_cast<long long>(n_) < (1LL << cone_bits) - 1;
    key_bits_ = fast_keys_ ? cone_bits : bits;
    std::fill(used_.begin(), used_.end(), static_cast<unsigned char>(0));
    simplex_centroid(pts_.data(), d, simplex, interior_);
    for (int k = 0; k <= d; ++k) used_[static_cast<std::size_t>(simplex[k])] = 1;
    // Facet k omits simplex[k]; across vertex simplex[j] lies facet j.
    for (int k = 0; k <= d; ++k) {
      const int f = alloc();
      Facet& F = f_[static_cast<std::size_t>(f)];
      int c = 0;
      int owner[kS + 1];
      for (int j = 0; j <= d; ++j) {
        if (j == k) continue;
        F.v[c] = simplex[j];
        owner[c] = j;
        ++c;
      }
      // sort the vertices, carrying the neighbour ids along
      for (int a = 1; a < d; ++a)
        for (int b = a; b > 0 && F.v[b - 1] > F.v[b]; --b) {
          std::swap(F.v[b - 1], F.v[b]);
          std::swap(owner[b - 1], owner[b]);
        }
      for (int a = 0; a < d; ++a) F.nb[a] = owner[a];
      plane_qr(f);
      queue_[static_cast<std::size_t>(f)] = F.b;
    }
  }

  // ---- access ----
  int capacity() const { return static_cast<int>(f_.size()); }
  const Facet& facet(int f) const { return f_[static_cast<std::size_t>(f)]; }
  bool alive(int f) const { return f_[static_cast<std::size_t>(f)].alive != 0; }
  bool used(int j) const { return used_[static_cast<std::size_t>(j)] != 0; }
  long created() const { return created_; }
  const std::vector<int>& new_facets() const { return newf_; }
  /// Offsets of the queued facets, indexed by facet id: b for alive facets not yet taken by
  /// take(), +inf otherwise (contiguous, for a fast minimum scan).
  const std::vector<Real>& queue() const { return queue_; }
  /// Removes facet f from queue() (it stays in the hull).
  void take(int f) { queue_[static_cast<std::size_t>(f)] = std::numeric_limits<Real>::infinity(); }
  /// The queued facet with the smallest offset (-1 when none) and the second smallest offset.
  int nearest(Real* second) const {
    const Real inf = std::numeric_limits<Real>::infinity();
    Real m1 = inf, m2 = inf;
    int arg = -1;
    const Real* q = queue_.data();
    const int cap = static_cast<int>(queue_.size());
    for (int f = 0; f < cap; ++f) {
      const Real x = q[f];
      if (x < m2) {
        if (x < m1) {
          m2 = m1;
          m1 = x;
          arg = f;
        } else {
          m2 = x;
        }
      }
    }
    *second = m2;
    return arg;
  }
  int num_alive() const { return static_cast<int>(f_.size() - free_.size()); }
  Real distance(int f, const Real* x) const {
    const Facet& F = f_[static_cast<std::size_t>(f)];
    return dot(F.n, x) - F.b;
  }

  /// aᵀb over the run-time dimension as two interleaved partial sums: half the dependency
  /// chain of a serial sum, and the pairs map onto 2-wide SIMD (the hot loops are all d ≤ 8).
  /// SSE2 and the scalar fallback round identically (lane 0 = even terms, lane 1 = odd).
  Real dot(const Real* a, const Real* b) const {
    const int d = dim();
    int i = 0;
#if GRASPKIT_DETAIL_OQ_SSE2
    __m128d acc = _mm_setzero_pd();
    for (; i + 1 < d; i += 2)
      acc = _mm_add_pd(acc, _mm_mul_pd(_mm_loadu_pd(a + i), _mm_loadu_pd(b + i)));
    Real s = _mm_cvtsd_f64(acc) + _mm_cvtsd_f64(_mm_unpackhi_pd(acc, acc));
#else
    Real s0 = 0, s1 = 0;
    for (; i + 1 < d; i += 2) {
      s0 += a[i] * b[i];
      s1 += a[i + 1] * b[i + 1];
    }
    Real s = s0 + s1;
#endif
    if (i < d) s += a[i] * b[i];
    return s;
  }

  /// Adds point p, which lies beyond facet f0 by more than tol. First only the facets that p
  /// is beyond by more than tol are replaced (threshold +tol); on a degenerate horizon the
  /// visible set (0), then thick sets with growing coplanar neighbourhoods (−tol, −8·tol,
  /// −64·tol). Keeping the facets within tol of p (rather than retriangulating them, the
  /// thick-facet rule) leaves P convex to within tol, which every later test allows for (a
  /// facet is confirmed when no point is beyond it by more than tol); the bounds never assumed
  /// convexity. On the Dex-Net set, whose true facets each hold several coplanar points, it
  /// creates 256 facets instead of 616.
  OqInsert insert(int p, int f0) {
    const Real thresholds[5] = {tol_, Real(0), -tol_, -8 * tol_, -64 * tol_};
    for (const Real t : thresholds) {
      const OqInsert r = add_point(p, f0, t);
      if (r != OqInsert::kDegenerate) {
        if (r == OqInsert::kOk) used_[static_cast<std::size_t>(p)] = 1;
        return r;
      }
    }
    return OqInsert::kDegenerate;
  }

 private:
  struct Horizon {
    int facet;  // deleted facet
    int slot;   // its slot across the horizon ridge
    int kept;   // kept neighbour
    int kslot;  // the kept facet's slot that points to `facet`
    int apex;   // position of the new point in the new facet's sorted vertices
  };
  struct Pair {
    std::uint64_t tag;  // the ridge key
    int refs;           // XOR of the (facet * 8 + slot) of the facets seen on the ridge
    int count;          // how many new facets have the ridge
    unsigned gen;       // insertion that filled the entry (pair_gen_); older = empty
  };
  struct Slot {
    std::uint64_t tag;  // the ridge key
    int ref;            // facet * 8 + slot, bitwise-negated once matched
    unsigned gen;       // insertion that filled the slot (table_gen_); older = empty
  };

  int alloc() {
    int f;
    if (!free_.empty()) {
      f = free_.back();
      free_.pop_back();
    } else {
      f = static_cast<int>(f_.size());
      f_.emplace_back();
      f_.back().stamp = 0;
      queue_.push_back(std::numeric_limits<Real>::infinity());
    }
    Facet& F = f_[static_cast<std::size_t>(f)];
    F.alive = 1;
    F.del = 0;
    F.serial = ++serial_;
    return f;
  }
  void release(int f) {
    f_[static_cast<std::size_t>(f)].alive = 0;
    queue_[static_cast<std::size_t>(f)] = std::numeric_limits<Real>::infinity();
    free_.push_back(f);
  }

  /// Sets b = min_i nᵀv_i and returns max_i nᵀv_i − b (the vertices' spread about the plane).
  Real set_offset(Facet& F) const {
    const int d = dim();
    Real lo = dot(F.n, point(F.v[0]));
    Real hi = lo;
    for (int k = 1; k < d; ++k) {
      const Real s = dot(F.n, point(F.v[k]));
      lo = std::min(lo, s);  // min/max instructions, no data-dependent branches
      hi = std::max(hi, s);
    }
    F.b = lo;
    return hi - lo;
  }

  /// Plane through the facet's vertices by Householder QR, oriented away from the interior.
  void plane_qr(int f) {
    Facet& F = f_[static_cast<std::size_t>(f)];
    const int d = dim();
    const Real* x0 = point(F.v[0]);
    Real a[kHullMaxDim * kHullMaxDim];
    for (int k = 1; k < d; ++k) {
      const Real* xk = point(F.v[k]);
      for (int i = 0; i < d; ++i) a[(k - 1) * d + i] = xk[i] - x0[i];
    }
    householder_null_vector(a, d, F.n);
    Real side = 0;
    for (int i = 0; i < d; ++i) side += F.n[i] * (interior_[i] - x0[i]);
    if (side > 0)
      for (int i = 0; i < d; ++i) F.n[i] = -F.n[i];
    set_offset(F);
  }

  /// Plane of the new facet `nf` = horizon ridge + p by rotating about the ridge: the ridge's
  /// normal space is span(n_kept, n_deleted) and n ∝ dist_deleted·n_kept − dist_kept·n_deleted
  /// is orthogonal to p − r for every ridge point r (O(d) instead of a QR). Accepted when every
  /// vertex lies within rotate_tol_ of the plane and the interior is below it.
  bool plane_rotate(int nf, const Facet& kept, const Facet& deleted) {
    Facet& F = f_[static_cast<std::size_t>(nf)];
    const int d = dim();
    const Real a = deleted.vd, c = -kept.vd;
    for (int i = 0; i < d; ++i) F.n[i] = a * kept.n[i] + c * deleted.n[i];
    const Real nn = dot(F.n, F.n);
    if (!(nn > 0)) return false;
    const Real inv = 1 / std::sqrt(nn);
    for (int i = 0; i < d; ++i) F.n[i] *= inv;
    if (!(set_offset(F) <= rotate_tol_)) return false;
    return dot(F.n, interior_) - F.b < 0;
  }

  static std::uint64_t vertex_hash(int v) {
    std::uint64_t x = static_cast<std::uint64_t>(v) + 0x9e3779b97f4a7c15ULL;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
    return x ^ (x >> 31);
  }
  bool ridge_equal(int f, int k, int g, int l) const {
    const int d = dim();
    const int* a = f_[static_cast<std::size_t>(f)].v;
    const int* b = f_[static_cast<std::size_t>(g)].v;
    int i = 0, j = 0;
    while (true) {
      if (i == k) ++i;
      if (j == l) ++j;
      if (i >= d || j >= d) return i >= d && j >= d;
      if (a[i] != b[j]) return false;
      ++i;
      ++j;
    }
  }

  /// Links the new facets' ridges through p; false if the cone's boundary is not a closed
  /// manifold (a ridge in 1 or in 3+ new facets). A ridge through p is identified by its other
  /// d − 2 vertices: packed exactly into 64 bits when the point indices fit (exact_keys_),
  /// otherwise hashed and compared vertex by vertex.
  bool match_new_facets(int p) {
    const int d = dim();
    const std::size_t entries = newf_.size() * static_cast<std::size_t>(d - 1);
    int log2 = 6;
    while ((std::size_t{1} << log2) < entries + entries / 2) ++log2;
    const std::size_t size = std::size_t{1} << log2;
    if (table_.size() < size) {
      table_.assign(size, Slot{0, 0, 0});
      table_gen_ = 0;
    }
    if (++table_gen_ == 0) {  // wrapped: clear the stamps
      for (Slot& t : table_) t.gen = 0;
      table_gen_ = 1;
    }
    const unsigned gen = table_gen_;
    const std::size_t mask = size - 1;
    const int shift = 64 - log2;
    std::size_t open = 0;
    bool ok = true;
    for (const int f : newf_) {
      Facet& F = f_[static_cast<std::size_t>(f)];
      int w[kS];  // the vertices other than p, ascending
      int slot_of[kS];
      int m = 0;
      for (int k = 0; k < d; ++k)
        if (F.v[k] != p) {
          w[m] = F.v[k];
          slot_of[m] = k;
          ++m;
        }
      std::uint64_t vh[kS];
      std::uint64_t total = 0;
      if (!exact_keys_) {
        for (int t = 0; t < m; ++t) {
          vh[t] = vertex_hash(w[t]);
          total += vh[t];
        }
      }
      for (int t = 0; t < m && ok; ++t) {
        std::uint64_t key;
        if (exact_keys_) {
          key = 0;
          for (int u = 0; u < m; ++u)
            if (u != t) key = (key << key_bits_) | static_cast<std::uint64_t>(w[u]);
        } else {
          key = total - vh[t];
        }
        const std::uint64_t tag = key;
        const int k = slot_of[t];
        std::size_t h = static_cast<std::size_t>((key * 0x9e3779b97f4a7c15ULL) >> shift) & mask;
        while (true) {
          Slot& s = table_[h];
          if (s.gen != gen) {
            s.tag = tag;
            s.ref = f * 8 + k;
            s.gen = gen;
            ++open;
            break;
          }
          if (s.tag == tag) {
            const int ref = s.ref < 0 ? ~s.ref : s.ref;
            const int g = ref >> 3, l = ref & 7;
            if (exact_keys_ || ridge_equal(f, k, g, l)) {
              if (s.ref < 0) {
                ok = false;  // a third facet on one ridge
                break;
              }
              s.ref = ~s.ref;
              F.nb[k] = g;
              f_[static_cast<std::size_t>(g)].nb[l] = f;
              --open;
              break;
            }
          }
          h = (h + 1) & mask;
        }
      }
      if (!ok) break;
    }
    return ok && open == 0;
  }

  /// Links the ridges through p of the nh new facets (fast_keys_ only); false unless every
  /// such ridge lies in exactly two of them (a closed manifold cone). A ridge is named by its
  /// d − 2 vertices other than p, packed into one 64-bit key (key_bits_ each): the new facet's
  /// d − 1 other vertices are packed once and each key drops one field. Two passes without
  /// data-dependent branches: (1) every ridge counts itself into its table entry and XORs its
  /// reference in; (2) a ridge seen exactly twice finds its partner as that XOR minus itself.
  bool match_cone(std::size_t nh) {
    const int d = dim();
    const int m = d - 1;  // vertices other than p per new facet
    const std::size_t entries = nh * static_cast<std::size_t>(m);
    int log2 = 6;
    while ((std::size_t{1} << log2) < entries) ++log2;  // ≤ entries / 2 keys: at most half full
    const std::size_t size = std::size_t{1} << log2;
    if (pairs_.size() < size) {
      pairs_.assign(size, Pair{0, 0, 0, 0});
      pair_gen_ = 0;
    }
    if (++pair_gen_ == 0) {  // wrapped: clear the stamps
      for (Pair& t : pairs_) t.gen = 0;
      pair_gen_ = 1;
    }
    if (ridge_pair_.size() < entries) ridge_pair_.resize(entries);
    const unsigned gen = pair_gen_;
    const std::size_t mask = size - 1;
    const int shift = 64 - log2;
    const int bits = key_bits_;
    std::size_t r = 0;
    for (std::size_t i = 0; i < nh; ++i) {
      const int f = newf_[i];
      const Facet& F = f_[static_cast<std::size_t>(f)];
      const int apex = horizon_[i].apex;
      std::uint64_t packed = 0;  // the vertices other than p, ascending, field t = vertex t
      for (int k = d - 1; k >= 0; --k) {
        const std::uint64_t shifted = (packed << bits) | static_cast<std::uint64_t>(F.v[k]);
        packed = k != apex ? shifted : packed;
      }
      for (int t = 0; t < m; ++t, ++r) {
        const int low_bits = bits * t;
        const std::uint64_t low = packed & ((std::uint64_t{1} << low_bits) - 1);
        const std::uint64_t key = low | (((packed >> low_bits) >> bits) << low_bits);
        std::size_t h = static_cast<std::size_t>((key * 0x9e3779b97f4a7c15ULL) >> shift) & mask;
        // one branch, nearly always false (the table is at most half full); `&`, not `&&`,
        // so the empty-or-not test (a coin flip) is not a branch of its own
        while ((pairs_[h].gen == gen) & (pairs_[h].tag != key)) h = (h + 1) & mask;
        Pair& e = pairs_[h];
        const bool fresh = e.gen != gen;
        const int k = t + (t >= apex ? 1 : 0);  // the facet slot opposite the dropped vertex
        e.tag = key;
        e.refs = (fresh ? 0 : e.refs) ^ (f * 8 + k);
        e.count = (fresh ? 0 : e.count) + 1;
        e.gen = gen;
        ridge_pair_[r] = static_cast<int>(h);
      }
    }
    bool ok = true;
    r = 0;
    for (std::size_t i = 0; i < nh; ++i) {
      const int f = newf_[i];
      Facet& F = f_[static_cast<std::size_t>(f)];
      const int apex = horizon_[i].apex;
      for (int t = 0; t < m; ++t, ++r) {
        const Pair& e = pairs_[static_cast<std::size_t>(ridge_pair_[r])];
        const int k = t + (t >= apex ? 1 : 0);
        ok = ok && e.count == 2;
        F.nb[k] = (e.refs ^ (f * 8 + k)) >> 3;
      }
    }
    return ok;
  }

  /// One insertion attempt: facets connected to f0 whose distance to p exceeds `threshold`
  /// are replaced by the cone from p over their horizon. The inner loops are written without
  /// data-dependent branches (selects and counted stores): on the query's typical input every
  /// such branch is a coin flip, and mispredictions dominated the cost.
  OqInsert add_point(int p, int f0, Real threshold) {
    const int d = dim();
    const Real* x = point(p);
    ++stamp_;
    if (stamp_ == 0) {
      for (Facet& F : f_) F.stamp = 0;
      stamp_ = 1;
    }
    // Visible set by a search from f0; every neighbour's distance is computed (recomputing an
    // already stamped one gives the same value), the lists grow by counted stores.
    if (visible_.size() < f_.size() + 1) visible_.resize(f_.size() + 1);
    std::size_t nv = 1, nh = 0;
    {
      Facet& F0 = f_[static_cast<std::size_t>(f0)];
      F0.stamp = stamp_;
      F0.del = 1;
      F0.vd = distance(f0, x);
      visible_[0] = f0;
    }
    for (std::size_t i = 0; i < nv; ++i) {
      const int f = visible_[i];
      const Facet& F = f_[static_cast<std::size_t>(f)];
      // room for this facet's d stores (grown on demand: sizing it for the worst case, d per
      // facet of P, would touch far more memory than any horizon needs)
      if (horizon_.size() < nh + static_cast<std::size_t>(d))
        horizon_.resize(2 * (nh + static_cast<std::size_t>(d)));
      for (int k = 0; k < d; ++k) {
        const int g = F.nb[k];
        Facet& G = f_[static_cast<std::size_t>(g)];
        const Real vd = dot(G.n, x) - G.b;
        const unsigned fresh = G.stamp != stamp_ ? 1u : 0u;
        const unsigned del = fresh ? (vd > threshold ? 1u : 0u) : G.del;
        G.vd = vd;
        G.del = static_cast<unsigned char>(del);
        G.stamp = stamp_;
        visible_[nv] = g;
        nv += fresh & del;
        Horizon& h = horizon_[nh];
        h.facet = f;
        h.slot = k;
        h.kept = g;
        nh += del ^ 1u;
      }
    }
    if (created_ + static_cast<long>(nh) > max_created_) {
      for (std::size_t i = 0; i < nv; ++i) f_[static_cast<std::size_t>(visible_[i])].del = 0;
      return OqInsert::kBudget;
    }
    // The cone: new facet = ridge (deleted facet minus its horizon slot) + p, kept sorted.
    newf_.resize(nh);
    bool ok = true;
    for (std::size_t i = 0; i < nh; ++i) {
      Horizon& h = horizon_[i];
      const int nf = alloc();
      newf_[i] = nf;
      Facet& N = f_[static_cast<std::size_t>(nf)];
      const Facet& D = f_[static_cast<std::size_t>(h.facet)];
      const Facet& K = f_[static_cast<std::size_t>(h.kept)];
      // D's vertices without the horizon slot, with p merged in: a ridge vertex of rank r
      // goes to r + (v > p); the dropped vertex goes to a scratch entry.
      int merged[kS + 1];
      int apex = 0;
      for (int k = 0; k < d; ++k) {
        const int v = D.v[k];
        const int skip = k == h.slot ? 1 : 0;  // arithmetic selects, no branches
        const int dst = k - (k > h.slot ? 1 : 0) + (v > p ? 1 : 0);
        merged[dst + ((d - dst) & -skip)] = v;
        apex += (skip ^ 1) & (v < p ? 1 : 0);
      }
      merged[apex] = p;
      for (int k = 0; k < d; ++k) {
        N.v[k] = merged[k];
        N.nb[k] = -1;
      }
      N.nb[apex] = h.kept;
      h.apex = apex;
      if (d <= 2 || !plane_rotate(nf, K, D)) plane_qr(nf);
      // fold check: the kept facet's vertex opposite the horizon ridge must not lie above the
      // new facet (a flipped facet would cover part of the surface twice)
      int ks = -1;
      for (int k = 0; k < d; ++k) ks = K.nb[k] == h.facet ? k : ks;
      h.kslot = ks;
      ok = ok && ks >= 0 && !(distance(nf, point(K.v[ks])) > tol_);
    }
    if (ok) ok = fast_keys_ ? match_cone(nh) : match_new_facets(p);
    if (!ok) {
      for (const int nf : newf_) release(nf);
      newf_.clear();
      for (std::size_t i = 0; i < nv; ++i) f_[static_cast<std::size_t>(visible_[i])].del = 0;
      return OqInsert::kDegenerate;
    }
    for (std::size_t i = 0; i < nh; ++i) {
      const Horizon& h = horizon_[i];
      f_[static_cast<std::size_t>(h.kept)].nb[h.kslot] = newf_[i];
    }
    for (std::size_t i = 0; i < nv; ++i) release(visible_[i]);
    for (const int nf : newf_)
      queue_[static_cast<std::size_t>(nf)] = f_[static_cast<std::size_t>(nf)].b;
    created_ += static_cast<long>(nh);
    return OqInsert::kOk;
  }

  int d_ = Dim == Eigen::Dynamic ? 0 : Dim;
  int n_ = 0;
  Real maxabs_ = 0;
  Real radius_ = 0;
  Real tol_ = 0;
  Real rotate_tol_ = 0;
  long max_created_ = 0;
  long created_ = 0;
  unsigned serial_ = 0;
  unsigned stamp_ = 0;
  int pivots_[kHullMaxDim + 1] = {};
  Real interior_[kHullMaxDim] = {};
  std::vector<Real> pts_;
  std::vector<unsigned char> used_;
  std::vector<Facet> f_;
  std::vector<int> free_;
  std::vector<int> visible_, newf_;
  std::vector<Horizon> horizon_;
  std::vector<Real> queue_;
  std::vector<Slot> table_;
  unsigned table_gen_ = 0;
  std::vector<Pair> pairs_;
  std::vector<int> ridge_pair_;  // match_cone: table entry of each ridge
  unsigned pair_gen_ = 0;
  bool exact_keys_ = false;
  bool fast_keys_ = false;
  int key_bits_ = 64;
};

}  // namespace detail
}  // namespace graspkit
