#pragma once

#include <cmath>
#include <utility>
#include <vector>

#include "graspkit/geometry/detail/double_double.hpp"

// The exact sign of the orientation determinant of d + 1 double points in d dimensions, for
// any d up to kHullMaxDim: det of the (d+1) x (d+1) matrix whose rows are (x_i, 1). The
// arithmetic is Shewchuk's floating-point expansions ("Adaptive Precision Floating-Point
// Arithmetic and Fast Robust Geometric Predicates", 1997): scaling an expansion by a double,
// summing two expansions and compressing one are error-free. The determinant is a cofactor
// expansion organised by column subsets (the minors of the first k rows over every k-subset of
// the columns, from those of the first k - 1 rows), (d + 1) 2^d scalings in all and no
// division, so it is exact for any double input unless a product of d coordinates underflows
// (nonzero coordinates below ~1e-300^(1/d)) or overflows (coordinate differences above
// ~1e300^(1/d), 1e50 in 6-D; the workspace uses the exact construction only for max|x| below
// 1e40). It is slow (tens of microseconds in 6-D) and is
// meant to be called only where a floating-point filter cannot decide the sign. Needs IEEE
// double arithmetic with round-to-nearest (no -ffast-math, no x87 extended precision).

namespace graspkit {
namespace detail {

/// h = b · e exactly, for an expansion e[0..m) (nonoverlapping components of increasing
/// magnitude); h (room for 2m) receives a nonoverlapping expansion without zeros. Returns its
/// length. Shewchuk's SCALE-EXPANSION with zero elimination.
inline int expansion_scale(const double* e, int m, double b, double* h) {
  if (m == 0 || b == 0) return 0;
  int k = 0;
  const DoubleDouble p0 = two_prod(e[0], b);
  double q = p0.hi;
  if (p0.lo != 0) h[k++] = p0.lo;
  for (int i = 1; i < m; ++i) {
    const DoubleDouble t = two_prod(e[i], b);
    const DoubleDouble s = two_sum(q, t.lo);
    if (s.lo != 0) h[k++] = s.lo;
    const DoubleDouble u = quick_two_sum(t.hi, s.hi);
    if (u.lo != 0) h[k++] = u.lo;
    q = u.hi;
  }
  if (q != 0) h[k++] = q;
  return k;
}

/// h = e + f exactly, for expansions e[0..m) and f[0..n); h (room for m + n) receives a
/// nonoverlapping expansion without zeros. Returns its length. The components are merged by
/// magnitude and swept with TwoSum (Shewchuk's FAST-EXPANSION-SUM).
inline int expansion_sum(const double* e, int m, const double* f, int n, double* h) {
  if (m + n == 0) return 0;
  int i = 0, j = 0, k = 0;
  const auto next = [&]() {
    if (j >= n || (i < m && std::abs(e[i]) < std::abs(f[j]))) return e[i++];
    return f[j++];
  };
  double q = next();
  for (int t = 1; t < m + n; ++t) {
    const DoubleDouble s = two_sum(q, next());
    if (s.lo != 0) h[k++] = s.lo;
    q = s.hi;
  }
  if (q != 0) h[k++] = q;
  return k;
}

/// Compresses the expansion e[0..m) in place (Shewchuk's COMPRESS): the same value in as few
/// components as two sweeps give, the largest one within an ulp of the whole value. Returns
/// the new length.
inline int expansion_compress(double* e, int m) {
  if (m <= 1) return m;
  int bottom = m - 1;
  double q = e[bottom];
  for (int i = m - 2; i >= 0; --i) {
    const DoubleDouble s = quick_two_sum(q, e[i]);
    if (s.lo != 0) {
      e[bottom--] = s.hi;
      q = s.lo;
    } else {
      q = s.hi;
    }
  }
  int top = 0;
  for (int i = bottom + 1; i < m; ++i) {
    const DoubleDouble s = quick_two_sum(e[i], q);
    if (s.lo != 0) e[top++] = s.lo;
    q = s.hi;
  }
  e[top++] = q;
  // a compressed zero is one zero component
  return top == 1 && q == 0 ? 0 : top;
}

/// Exact orientation determinants in any dimension, with reusable scratch memory (no heap
/// traffic once warmed up to the largest dimension and expansion length seen).
class ExactOrientation {
 public:
  /// Exact sign (+1, 0, −1) of det M, M the (d+1) x (d+1) matrix with rows (x_i, 1),
  /// x_i = rows[i] (d coordinates each), i = 0..d. Equals the sign of det[x_i − x_d]
  /// (rows, i < d); in 3-D it is orient3d(x_0, x_1, x_2, x_3). filtered_sign() and
  /// dd_filtered_sign() first.
  int sign(int d, const double* const* rows) {
    int f = filtered_sign(d, rows);
    if (f == 0) f = dd_filtered_sign(d, rows);
    if (f != 0) return f;
    minors(d, rows, d + 1);
    const int full = (1 << (d + 1)) - 1;
    const int m = len_[static_cast<std::size_t>(full)];
    if (m == 0) return 0;
    return level_[cur_][static_cast<std::size_t>(off_[static_cast<std::size_t>(full)] + m - 1)] > 0
               ? 1
               : -1;
  }

  /// The sign of det M from a double evaluation when that provably decides it, else 0 (the
  /// sign may still be nonzero). det M = det A, A the d x d matrix of the rows x_i − x_d,
  /// evaluated by the same cofactor expansion over column subsets as the exact stage, with the
  /// permanent of |A| alongside. Rounding the d² differences and the products and sums of the
  /// expansion (d(d+3)/2 − 1 roundings along any term: one difference per factor, d products,
  /// and the sums of each level) moves the result by at most γ_{d(d+3)/2} · perm|A|
  /// (γ_n = n u / (1 − n u), u = 2^-53; Higham's bound for sums of products); the sign is
  /// taken when |det| exceeds 4 d eps · perm|A| = 8 d u · perm|A| (eps = 2u), which is above
  /// that for d ≤ 13. Undecided (0) when perm|A| is below 2^-900, where the products may
  /// underflow and the bound no longer holds. d·2^(d−1) multiply-adds: ~100 flops in 4-D, ~600
  /// in 6-D.
  static int filtered_sign(int d, const double* const* rows) {
    double a[kFilterMax][kFilterMax];
    double mag[kFilterMax][kFilterMax];
    for (int i = 0; i < d; ++i) {
      for (int j = 0; j < d; ++j) {
        a[i][j] = rows[i][j] - rows[d][j];
        mag[i][j] = std::abs(a[i][j]);
      }
    }
    double det = 0;
    const double per = subset_expansion(
        d, a, mag, [](double x, double y) { return x * y; },
        [](double x, double y) { return x + y; }, [](double x) { return -x; }, &det);
    if (!(per >= 0x1p-900)) return 0;  // underflow (or NaN): leave it to the exact stage
    const double bound = 4 * d * 2.220446049250313e-16 * per;
    return det > bound ? 1 : det < -bound ? -1 : 0;
  }

  /// The sign of det M from a double-double evaluation when that provably decides it, else 0:
  /// the stage between filtered_sign() and the exact expansions. The differences x_i − x_d
  /// are exact as double-double values (TwoSum), and det A is the same cofactor expansion over
  /// column subsets in double-double arithmetic (dd_mul, dd_add). Each double-double operation
  /// has relative error at most 7u² (u = 2^-53; Joldes, Muller & Popescu 2017, "Tight and
  /// rigorous error bounds for basic building blocks of double-word arithmetic": DWTimesDW1
  /// 7u², AccurateDWPlusDW 3u² + 13u³). Along any term of the expansion at most d products and
  /// d² sums act, so the computed value is within γ_{d² + d} · perm|A| of det A, γ_n =
  /// 7nu² / (1 − 7nu²): below 6.3e-30 · perm|A| for d ≤ 8. The sign is taken when |det|
  /// exceeds 1e-28 · perm|A| (perm|A| in double from the high parts, within a factor 1 + 4du of
  /// the exact permanent of |A|, below the margin). Undecided (0) when perm|A| is below
  /// 2^-700, so that underflow in the low parts stays far below the bound. It decides the
  /// determinants that rounding pushed 1e-16 from zero (one lost dimension), not those of
  /// points that lie within rounding of a flat two dimensions lower (det ~ u² · perm|A|).
  /// About 20 d·2^(d−1) flops: ~4000 in 6-D, against tens of microseconds for the exact stage.
  static int dd_filtered_sign(int d, const double* const* rows) {
    DoubleDouble a[kFilterMax][kFilterMax];
    double mag[kFilterMax][kFilterMax];
    for (int i = 0; i < d; ++i) {
      for (int j = 0; j < d; ++j) {
        a[i][j] = two_sum(rows[i][j], -rows[d][j]);
        mag[i][j] = std::abs(a[i][j].hi);
      }
    }
    DoubleDouble det;
    const double per = subset_expansion(
        d, a, mag, [](DoubleDouble x, DoubleDouble y) { return dd_mul(x, y); },
        [](DoubleDouble x, DoubleDouble y) { return dd_add(x, y); },
        [](DoubleDouble x) { return dd_neg(x); }, &det);
    if (!(per >= 0x1p-700)) return 0;  // underflow (or NaN): leave it to the exact stage
    const double bound = 1e-28 * per;
    return det.hi > bound ? 1 : det.hi < -bound ? -1 : 0;
  }

  /// The cofactors of the last row of M for the d fixed rows x_0..x_{d-1} (a facet's
  /// vertices): det M = sum_j c_j y_j + c_d for a last row (y, 1). Appended to `pool` as d + 1
  /// lengths (stored as doubles) followed by the d + 1 expansions; returns their offset, for
  /// cofactor_sign().
  std::size_t cofactors(int d, const double* const* rows, std::vector<double>* pool) {
    minors(d, rows, d);
    const int full = (1 << (d + 1)) - 1;
    const std::size_t at = pool->size();
    for (int j = 0; j <= d; ++j)
      pool->push_back(static_cast<double>(len_[static_cast<std::size_t>(full & ~(1 << j))]));
    for (int j = 0; j <= d; ++j) {
      const int mask = full & ~(1 << j);
      const int m = len_[static_cast<std::size_t>(mask)];
      const double* e = level_[cur_].data() + off_[static_cast<std::size_t>(mask)];
      // expansion along the last row (index d): sign (−1)^(d + j)
      const bool negate = (d + j) % 2 != 0;
      for (int i = 0; i < m; ++i) pool->push_back(negate ? -e[i] : e[i]);
    }
    return at;
  }

  /// Exact sign of sum_j c_j y_j + c_d for the cofactors stored at c by cofactors().
  int cofactor_sign(int d, const double* c, const double* y) {
    const double* e = c + d + 1;
    int acc_len = 0;
    for (int j = 0; j <= d; ++j) {
      const int m = static_cast<int>(c[j]);
      const double a = j < d ? y[j] : 1.0;
      if (m > 0 && a != 0) {
        reserve(2 * m + acc_len);
        const int tl = expansion_scale(e, m, a, term_.data());
        acc_len = expansion_sum(acc_.data(), acc_len, term_.data(), tl, sum_.data());
        std::swap(acc_, sum_);
      }
      e += m;
    }
    if (acc_len == 0) return 0;
    acc_len = expansion_compress(acc_.data(), acc_len);
    if (acc_len == 0) return 0;
    return acc_[static_cast<std::size_t>(acc_len - 1)] > 0 ? 1 : -1;
  }

 private:
  static constexpr int kFilterMax = 8;  // largest d of the filters (kHullMaxDim)

  /// det A for the d x d matrix a, by the cofactor expansion over column subsets that both
  /// filters share (the minor of the first |S| rows over the columns S, from those of S \ {j},
  /// subsets in increasing numeric order so that S \ {j} comes first), in the arithmetic of
  /// `mul`, `add` and `neg` on Value; *det receives it. Returns the permanent of `mag` (|a| in
  /// double) by the same recursion, the scale of the filters' error bounds.
  template <typename Value, typename Mul, typename Add, typename Neg>
  static double subset_expansion(int d, const Value (*a)[kFilterMax],
                                 const double (*mag)[kFilterMax], Mul mul, Add add, Neg neg,
                                 Value* det) {
    Value val[1 << kFilterMax];
    double per[1 << kFilterMax];
    val[0] = Value{1};
    per[0] = 1;
    const int full = (1 << d) - 1;
    for (int mask = 1; mask <= full; ++mask) {
      int k = -1;  // the row this minor ends on: |S| − 1
      for (int j = 0; j < d; ++j) k += (mask >> j) & 1;
      Value v{};
      double p = 0;
      int pos = 0;
      for (int j = 0; j < d; ++j) {
        if (!((mask >> j) & 1)) continue;
        const int sub = mask & ~(1 << j);
        const Value t = mul(a[k][j], val[sub]);
        v = add(v, (k + pos) % 2 == 0 ? t : neg(t));
        p += mag[k][j] * per[sub];
        ++pos;
      }
      val[mask] = v;
      per[mask] = p;
    }
    *det = val[full];
    return per[full];
  }

  /// The minors of the first `used` rows of M over every `used`-subset of its d + 1 columns,
  /// each an expansion at level_[cur_].data() + off_[mask], length len_[mask].
  void minors(int d, const double* const* rows, int used) {
    const int cols = d + 1;
    const int masks = 1 << cols;
    off_.resize(static_cast<std::size_t>(masks));
    len_.resize(static_cast<std::size_t>(masks));
    if (by_count_d_ != d) index_masks(cols);
    cur_ = 0;
    std::vector<double>* cur = &level_[0];
    std::vector<double>* nxt = &level_[1];
    // minors of row 0: its entries
    cur->clear();
    for (int j = 0; j < cols; ++j) {
      const double a = j < d ? rows[0][j] : 1.0;
      const std::size_t mask = static_cast<std::size_t>(1) << j;
      off_[mask] = static_cast<int>(cur->size());
      if (a != 0) cur->push_back(a);
      len_[mask] = static_cast<int>(cur->size()) - off_[mask];
    }
    for (int k = 1; k < used; ++k) {
      // minors of rows 0..k over every (k+1)-subset S of the columns, expanded along row k:
      // M(S) = sum over j in S of (−1)^(k + position of j in S) · a_kj · M(S \ {j})
      nxt->clear();
      for (int t = by_count_begin_[k + 1]; t < by_count_begin_[k + 2]; ++t) {
        const int mask = by_count_[static_cast<std::size_t>(t)];
        int acc_len = 0;
        int pos = 0;
        for (int j = 0; j < cols; ++j) {
          if (!((mask >> j) & 1)) continue;
          const int sub = mask & ~(1 << j);
          double a = j < d ? rows[k][j] : 1.0;
          if ((pos + k) % 2 != 0) a = -a;
          ++pos;
          const int m = len_[static_cast<std::size_t>(sub)];
          if (a == 0 || m == 0) continue;
          reserve(2 * m + acc_len);
          const int tl = expansion_scale(cur->data() + off_[static_cast<std::size_t>(sub)], m, a,
                                         term_.data());
          acc_len = expansion_sum(acc_.data(), acc_len, term_.data(), tl, sum_.data());
          std::swap(acc_, sum_);
        }
        acc_len = expansion_compress(acc_.data(), acc_len);
        off_[static_cast<std::size_t>(mask)] = static_cast<int>(nxt->size());
        nxt->insert(nxt->end(), acc_.begin(), acc_.begin() + acc_len);
        len_[static_cast<std::size_t>(mask)] = acc_len;
      }
      std::swap(cur, nxt);
      cur_ = 1 - cur_;
    }
  }

  void reserve(int n) {
    if (static_cast<int>(term_.size()) < n) {
      const std::size_t s = static_cast<std::size_t>(2 * n);
      term_.resize(s);
      acc_.resize(s);
      sum_.resize(s);
    }
  }
  /// Column subsets listed by their number of elements.
  void index_masks(int cols) {
    by_count_.clear();
    by_count_begin_.assign(static_cast<std::size_t>(cols) + 2, 0);
    for (int c = 0; c <= cols; ++c) {
      by_count_begin_[static_cast<std::size_t>(c)] = static_cast<int>(by_count_.size());
      for (int mask = 0; mask < (1 << cols); ++mask) {
        int bits = 0;
        for (int j = 0; j < cols; ++j) bits += (mask >> j) & 1;
        if (bits == c) by_count_.push_back(mask);
      }
    }
    by_count_begin_[static_cast<std::size_t>(cols) + 1] = static_cast<int>(by_count_.size());
    by_count_d_ = cols - 1;
  }

  std::vector<double> level_[2];  // minors of one level, concatenated
  int cur_ = 0;                   // the level_ buffer minors() ended on
  std::vector<int> off_, len_;    // per column subset: its minor in its level's buffer
  std::vector<double> term_, acc_, sum_;
  std::vector<int> by_count_, by_count_begin_;
  int by_count_d_ = -1;
};

}  // namespace detail
}  // namespace graspkit
