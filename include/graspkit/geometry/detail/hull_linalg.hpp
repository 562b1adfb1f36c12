#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

#include "graspkit/geometry/detail/double_double.hpp"

// Small dense kernels of the Quickhull (no heap, dimension <= kHullMaxDim): Householder null
// vectors of facet simplices, streamed QR + SVD plane fits, greedy affine pivoting (a column-
// pivoted Gram-Schmidt QR), determinants, and the point loading and extent shared by the two
// hull engines (quickhull_engine.hpp, origin_query_engine.hpp).

namespace graspkit {
namespace detail {

/// Largest dimension supported at run time (Eigen::Dynamic hulls).
inline constexpr int kHullMaxDim = 8;

/// Copies the d x n points (any Eigen expression, one point per column) into `pts` as doubles,
/// column after column (point j at pts[j*d .. j*d+d-1]).
template <typename Derived>
inline void load_hull_points(const Eigen::MatrixBase<Derived>& points, std::vector<double>& pts) {
  const Eigen::Index d = points.rows(), n = points.cols();
  pts.resize(static_cast<std::size_t>(d) * static_cast<std::size_t>(n));
  for (Eigen::Index j = 0; j < n; ++j)
    for (Eigen::Index i = 0; i < d; ++i)
      pts[static_cast<std::size_t>(j * d + i)] = static_cast<double>(points(i, j));
}

/// Extent of d x n packed points: max |x_ij| and the radius of the bounding box (half its
/// diagonal); both 0 for n = 0.
inline void hull_point_extent(const double* pts, int d, int n, double* maxabs, double* radius) {
  double ma = 0, r2 = 0;
  for (int i = 0; i < d; ++i) {
    double lo = 0, hi = 0;
    for (int j = 0; j < n; ++j) {
      const double v = pts[static_cast<std::size_t>(j) * d + i];
      if (j == 0 || v < lo) lo = v;
      if (j == 0 || v > hi) hi = v;
    }
    ma = std::max(ma, std::max(std::abs(lo), std::abs(hi)));
    r2 += 0.25 * (hi - lo) * (hi - lo);
  }
  *maxabs = ma;
  *radius = std::sqrt(r2);
}

/// c = (x1 − x0) × (x2 − x0) for three 3-D points: twice the triangle's area times its
/// right-hand unit normal.
inline void triangle_cross(const double* x0, const double* x1, const double* x2, double* c) {
  const double a0 = x1[0] - x0[0], a1 = x1[1] - x0[1], a2 = x1[2] - x0[2];
  const double b0 = x2[0] - x0[0], b1 = x2[1] - x0[1], b2 = x2[2] - x0[2];
  c[0] = a1 * b2 - a2 * b1;
  c[1] = a2 * b0 - a0 * b2;
  c[2] = a0 * b1 - a1 * b0;
}

/// Centroid of the d + 1 points `simplex` (indices into packed d-dimensional points): a point
/// strictly inside a non-degenerate simplex, used to orient facet normals outward.
inline void simplex_centroid(const double* pts, int d, const int* simplex, double* out) {
  for (int i = 0; i < d; ++i) {
    double s = 0;
    for (int k = 0; k <= d; ++k) s += pts[static_cast<std::size_t>(simplex[k]) * d + i];
    out[i] = s / static_cast<double>(d + 1);
  }
}

/// Unit vector orthogonal to the m = d-1 columns of `a` (d x m, column-major, leading dimension
/// d), computed by Householder QR: the last column of Q. Backward stable. The columns are
/// overwritten: on return the upper triangle of `a` (entries i <= j of column j) holds the
/// factor R of a = QR, diagonal included; the entries below it are scratch. `out` receives d
/// entries. T is double or long double. Returns min_j |R_jj|, a conditioning indicator (0 if
/// the columns are dependent).
template <typename T>
inline T householder_null_vector(T* a, int d, T* out) {
  T rmin = std::numeric_limits<T>::infinity();
  const int m = d - 1;
  T vs[kHullMaxDim * kHullMaxDim];  // Householder vectors, column j stored at vs + j*d (i >= j)
  T scales[kHullMaxDim];            // 2 / |v_j|², 0 for an unused reflection
  for (int j = 0; j < m; ++j) {
    T* col = a + j * d;
    T norm2 = 0;
    for (int i = j; i < d; ++i) norm2 += col[i] * col[i];
    T* v = vs + j * d;
    scales[j] = 0;
    if (!(norm2 > 0)) {
      rmin = 0;
      continue;
    }
    const T norm = std::sqrt(norm2);
    rmin = std::min(rmin, norm);
    const T alpha = col[j] > 0 ? -norm : norm;
    for (int i = j; i < d; ++i) v[i] = col[i];
    v[j] -= alpha;
    col[j] = alpha;  // R_jj
    T vnorm2 = 0;
    for (int i = j; i < d; ++i) vnorm2 += v[i] * v[i];
    if (!(vnorm2 > 0)) continue;
    const T scale = T(2) / vnorm2;
    scales[j] = scale;
    for (int c = j + 1; c < m; ++c) {
      T* cc = a + c * d;
      T s = 0;
      for (int i = j; i < d; ++i) s += v[i] * cc[i];
      s *= scale;
      for (int i = j; i < d; ++i) cc[i] -= s * v[i];
    }
  }
  for (int i = 0; i < d; ++i) out[i] = 0;
  out[d - 1] = 1;
  for (int j = m - 1; j >= 0; --j) {
    if (!(scales[j] > 0)) continue;
    const T* v = vs + j * d;
    T s = 0;
    for (int i = j; i < d; ++i) s += v[i] * out[i];
    s *= scales[j];
    for (int i = j; i < d; ++i) out[i] -= s * v[i];
  }
  T n2 = 0;
  for (int i = 0; i < d; ++i) n2 += out[i] * out[i];
  const T inv = T(1) / std::sqrt(n2);
  for (int i = 0; i < d; ++i) out[i] *= inv;
  return rmin;
}

/// Streams the rows of a k x d matrix into an upper-triangular d x d factor R (R^T R = A^T A)
/// by Givens rotations. `r` is d x d column-major and must start at zero.
template <typename T>
inline void givens_add_row(T* r, int d, T* row) {
  for (int j = 0; j < d; ++j) {
    const T x = row[j];
    if (x == T(0)) continue;
    T& rjj = r[j + j * d];
    const T h = std::hypot(rjj, x);
    const T c = rjj / h, s = x / h;
    rjj = h;
    row[j] = 0;
    for (int c2 = j + 1; c2 < d; ++c2) {
      T& rj = r[j + c2 * d];
      const T y = row[c2];
      const T new_r = c * rj + s * y;
      row[c2] = -s * rj + c * y;
      rj = new_r;
    }
  }
}

/// One-sided Jacobi (Hestenes) on the m x k matrix a (column-major, leading dimension m,
/// overwritten; m >= k for the k singular values of a): plane rotations applied to pairs of
/// columns of a, and accumulated in v (k x k entries, or nullptr when the vectors are not
/// needed), until every pair of columns is orthogonal to working precision. On return
/// a_in · V = a_out, whose column norms are the singular values of a_in; column j of V is the
/// right singular vector of column j's norm. One-sided Jacobi is accurate in the sense
/// of Demmel and Veselić (1992): it computes small singular values and their vectors to high
/// relative accuracy. Deterministic: a fixed cyclic order, at most 64 sweeps.
///
/// Own code rather than Eigen::JacobiSVD: for a dynamic-size matrix (the long double fits of the
/// hull merge, the quality rank test of an Eigen::Dynamic W) Eigen's SVD makes GCC 12 report
/// -Wmaybe-uninitialized inside Eigen at -O2 when Eigen is not a system include (for example
/// with `pkg-config --cflags eigen3`), which -Werror turns into an error in users' builds.
template <typename T>
inline void one_sided_jacobi(T* a, int m, int k, T* v) {
  if (v)
    for (int c = 0; c < k; ++c)
      for (int i = 0; i < k; ++i) v[i + c * k] = i == c ? T(1) : T(0);
  const T eps = std::numeric_limits<T>::epsilon();
  for (int sweep = 0; sweep < 64; ++sweep) {
    bool rotated = false;
    for (int p = 0; p + 1 < k; ++p)
      for (int q = p + 1; q < k; ++q) {
        T* ap = a + static_cast<std::ptrdiff_t>(p) * m;
        T* aq = a + static_cast<std::ptrdiff_t>(q) * m;
        T alpha = 0, beta = 0, gamma = 0;
        for (int i = 0; i < m; ++i) {
          alpha += ap[i] * ap[i];
          beta += aq[i] * aq[i];
          gamma += ap[i] * aq[i];
        }
        if (!(std::abs(gamma) > eps * std::sqrt(alpha) * std::sqrt(beta))) continue;
        rotated = true;
        // the rotation by the smaller angle that makes columns p and q orthogonal
        const T zeta = (beta - alpha) / (2 * gamma);
        const T t = std::abs(zeta) > T(1e30) ? T(1) / (2 * zeta)
                                             : (zeta >= 0 ? T(1) : T(-1)) /
                                                   (std::abs(zeta) + std::sqrt(1 + zeta * zeta));
        const T c = 1 / std::sqrt(1 + t * t);
        const T s = c * t;
        for (int i = 0; i < m; ++i) {
          const T x = ap[i], y = aq[i];
          ap[i] = c * x - s * y;
          aq[i] = s * x + c * y;
        }
        if (!v) continue;
        T* vp = v + p * k;
        T* vq = v + q * k;
        for (int i = 0; i < k; ++i) {
          const T x = vp[i], y = vq[i];
          vp[i] = c * x - s * y;
          vq[i] = s * x + c * y;
        }
      }
    if (!rotated) break;
  }
}

/// Singular values of the d x d matrix r (column-major, d <= kHullMaxDim) into sv (d entries,
/// in no particular order) and their right singular vectors into v (d x d, column j for sv[j];
/// unit up to rounding), by one_sided_jacobi().
template <typename T>
inline void jacobi_svd(const T* r, int d, T* sv, T* v) {
  T a[kHullMaxDim * kHullMaxDim];
  for (int i = 0; i < d * d; ++i) a[i] = r[i];
  one_sided_jacobi(a, d, d, v);
  for (int c = 0; c < d; ++c) {
    T n2 = 0;
    for (int i = 0; i < d; ++i) n2 += a[i + c * d] * a[i + c * d];
    sv[c] = std::sqrt(n2);
  }
}

/// Singular values of the d x d matrix r (d entries, in no particular order), by jacobi_svd().
template <typename T>
inline void singular_values(const T* r, int d, T* sv) {
  T v[kHullMaxDim * kHullMaxDim];
  jacobi_svd(r, d, sv, v);
}

/// Unit right singular vector of the smallest singular value of the d x d matrix r
/// (column-major, d <= kHullMaxDim), by jacobi_svd().
template <typename T>
inline void smallest_right_singular_vector(const T* r, int d, T* out) {
  T sv[kHullMaxDim];
  T v[kHullMaxDim * kHullMaxDim];
  jacobi_svd(r, d, sv, v);
  int best = 0;
  for (int c = 1; c < d; ++c)
    if (sv[c] < sv[best]) best = c;
  T vn = 0;
  for (int i = 0; i < d; ++i) vn += v[i + best * d] * v[i + best * d];
  vn = 1 / std::sqrt(vn);
  for (int i = 0; i < d; ++i) out[i] = v[i + best * d] * vn;
}

/// Determinant of the d x d matrix a (column-major, overwritten) by Gaussian elimination with
/// partial pivoting.
template <typename T>
inline T small_determinant(T* a, int d) {
  T det = 1;
  for (int j = 0; j < d; ++j) {
    int p = j;
    for (int i = j + 1; i < d; ++i)
      if (std::abs(a[i + j * d]) > std::abs(a[p + j * d])) p = i;
    if (a[p + j * d] == T(0)) return T(0);
    if (p != j) {
      for (int c = 0; c < d; ++c) std::swap(a[j + c * d], a[p + c * d]);
      det = -det;
    }
    const T piv = a[j + j * d];
    det *= piv;
    for (int i = j + 1; i < d; ++i) {
      const T f = a[i + j * d] / piv;
      if (f == T(0)) continue;
      for (int c = j + 1; c < d; ++c) a[i + c * d] -= f * a[j + c * d];
    }
  }
  return det;
}

/// Greedy affine pivoting (column-pivoted Gram-Schmidt QR of the points relative to a first
/// pivot): pivot 0 is the point with the smallest first coordinate, pivot 1 the point farthest
/// from it, pivot k+1 the point farthest from the affine span of pivots 0..k. Stops when the
/// largest distance is <= tol or d+1 pivots are found. `pts` is d x n column-major. Returns the
/// affine rank r (pivots[0..r], r+1 entries; -1 if n == 0) and an orthonormal basis of the span
/// in `basis` (d x r, column-major, d*d entries of storage).
inline int greedy_affine_pivots(const double* pts, int d, int n, double tol, int* pivots,
                                double* basis) {
  if (n <= 0) return -1;
  int p0 = 0;
  for (int j = 1; j < n; ++j) {
    const double* q = pts + static_cast<std::ptrdiff_t>(j) * d;
    const double* b = pts + static_cast<std::ptrdiff_t>(p0) * d;
    for (int i = 0; i < d; ++i) {
      if (q[i] < b[i]) {
        p0 = j;
        break;
      }
      if (q[i] > b[i]) break;
    }
  }
  pivots[0] = p0;
  const double* x0 = pts + static_cast<std::ptrdiff_t>(p0) * d;
  int rank = 0;
  double r[kHullMaxDim];
  while (rank < d) {
    int best = -1;
    double best_d2 = -1;
    for (int j = 0; j < n; ++j) {
      const double* q = pts + static_cast<std::ptrdiff_t>(j) * d;
      for (int i = 0; i < d; ++i) r[i] = q[i] - x0[i];
      for (int k = 0; k < rank; ++k) {
        const double* e = basis + k * d;
        double s = 0;
        for (int i = 0; i < d; ++i) s += e[i] * r[i];
        for (int i = 0; i < d; ++i) r[i] -= s * e[i];
      }
      double d2 = 0;
      for (int i = 0; i < d; ++i) d2 += r[i] * r[i];
      if (d2 > best_d2) {
        best_d2 = d2;
        best = j;
      }
    }
    if (!(std::sqrt(best_d2) > tol)) break;
    const double* q = pts + static_cast<std::ptrdiff_t>(best) * d;
    double* e = basis + rank * d;
    for (int i = 0; i < d; ++i) e[i] = q[i] - x0[i];
    for (int pass = 0; pass < 2; ++pass) {
      for (int k = 0; k < rank; ++k) {
        const double* f = basis + k * d;
        double s = 0;
        for (int i = 0; i < d; ++i) s += f[i] * e[i];
        for (int i = 0; i < d; ++i) e[i] -= s * f[i];
      }
    }
    double nn = 0;
    for (int i = 0; i < d; ++i) nn += e[i] * e[i];
    nn = std::sqrt(nn);
    for (int i = 0; i < d; ++i) e[i] /= nn;
    ++rank;
    pivots[rank] = best;
  }
  return rank;
}

/// Unit normal of the hyperplane through the d points `verts` (indices into packed
/// d-dimensional points `pts`), accurate to a few ulps even for a sliver simplex, where a
/// double-precision QR gives a normal off by about eps · cond (docs/quickhull.md, "Accurate
/// facet planes"). The differences x_k − x_0 are formed exactly as double-doubles, made
/// orthogonal by modified Gram–Schmidt run twice in double-double arithmetic, and the
/// approximate normal `n` (in/out, e.g. the double QR result) is projected onto their
/// orthogonal complement, then rounded and normalised. Keeps the orientation of `n`. Returns
/// false, leaving `n` unchanged, if the points are affinely dependent even in double-double.
inline bool accurate_null_vector(const double* pts, int d, const int* verts, double* n) {
  const int m = d - 1;
  DoubleDouble a[kHullMaxDim][kHullMaxDim];
  DoubleDouble nn[kHullMaxDim];
  auto dot = [d](const DoubleDouble* x, const DoubleDouble* y) {
    DoubleDouble s;
    for (int i = 0; i < d; ++i) s = dd_add(s, dd_mul(x[i], y[i]));
    return s;
  };
  auto project_out = [&](DoubleDouble* x, int count) {
    for (int pass = 0; pass < 2; ++pass)
      for (int j = 0; j < count; ++j) {
        const DoubleDouble c = dd_div(dot(x, a[j]), nn[j]);
        for (int i = 0; i < d; ++i) x[i] = dd_sub(x[i], dd_mul(c, a[j][i]));
      }
  };
  const double* x0 = pts + static_cast<std::ptrdiff_t>(verts[0]) * d;
  for (int k = 0; k < m; ++k) {
    const double* xk = pts + static_cast<std::ptrdiff_t>(verts[k + 1]) * d;
    for (int i = 0; i < d; ++i) a[k][i] = two_sum(xk[i], -x0[i]);
    project_out(a[k], k);
    nn[k] = dot(a[k], a[k]);
    if (!(nn[k].hi > 0)) return false;
  }
  double norm_in = 0;
  for (int i = 0; i < d; ++i) norm_in += n[i] * n[i];
  DoubleDouble u[kHullMaxDim];
  for (int i = 0; i < d; ++i) u[i] = {n[i], 0};
  project_out(u, m);
  double out[kHullMaxDim];
  double norm_out = 0;
  for (int i = 0; i < d; ++i) {
    out[i] = u[i].hi + u[i].lo;
    norm_out += out[i] * out[i];
  }
  if (!(norm_out > 1e-6 * norm_in)) {
    // `n` was (nearly) in the simplex's span: start from the unit axis with the largest
    // component in the complement instead, oriented like `n`.
    norm_out = 0;
    for (int e = 0; e < d; ++e) {
      DoubleDouble t[kHullMaxDim];
      for (int i = 0; i < d; ++i) t[i] = {i == e ? 1.0 : 0.0, 0};
      project_out(t, m);
      double tn = 0;
      for (int i = 0; i < d; ++i) tn += t[i].hi * t[i].hi;
      if (tn > norm_out) {
        norm_out = tn;
        for (int i = 0; i < d; ++i) out[i] = t[i].hi + t[i].lo;
      }
    }
    if (!(norm_out > 0)) return false;
    double side = 0;
    for (int i = 0; i < d; ++i) side += out[i] * n[i];
    if (side < 0)
      for (int i = 0; i < d; ++i) out[i] = -out[i];
    norm_out = 0;
    for (int i = 0; i < d; ++i) norm_out += out[i] * out[i];
  }
  const double inv = 1 / std::sqrt(norm_out);
  for (int i = 0; i < d; ++i) n[i] = out[i] * inv;
  return true;
}

}  // namespace detail
}  // namespace graspkit
