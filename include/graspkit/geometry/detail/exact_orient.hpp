#pragma once

#include <cmath>
#include <limits>

#include "graspkit/geometry/detail/double_double.hpp"
#include "graspkit/geometry/detail/exact_orient_nd.hpp"

// The exact sign of the 3-D orientation determinant of four double points, with a floating-point
// filter. The idea (a floating-point evaluation with a forward error bound, exact arithmetic
// only when the sign is in doubt) is Shewchuk's, "Adaptive Precision Floating-Point Arithmetic
// and Fast Robust Geometric Predicates" (1997); the exact stage here is a plain expansion sum
// of the 24 Leibniz terms of the 4 x 4 determinant, not his adaptive stages, after two cheaper
// ones (a shared coordinate, and a double-double evaluation with an error bound; see
// orient3d_exact()). Exact as long as
// no product of three coordinates (or the rounding error of one) underflows: every nonzero
// coordinate above ~1e-90 in magnitude, far beyond the scales the hull supports. Needs IEEE
// double arithmetic with round-to-nearest (no -ffast-math, no x87 extended precision), as
// every error-free transformation does.

namespace graspkit {
namespace detail {

/// Adds b to the expansion e[0..m) (nonoverlapping components of increasing magnitude, zeros
/// removed) exactly; returns the new length (at most m + 1). Shewchuk's GROW-EXPANSION.
inline int expansion_grow(double* e, int m, double b) {
  double q = b;
  int k = 0;
  for (int i = 0; i < m; ++i) {
    const DoubleDouble s = two_sum(q, e[i]);
    q = s.hi;
    if (s.lo != 0) e[k++] = s.lo;
  }
  if (q != 0) e[k++] = q;
  return k;
}

/// Adds sign · a · b · c to the expansion e[0..m) exactly; returns the new length.
inline int expansion_add_product3(double* e, int m, double sign, double a, double b, double c) {
  const DoubleDouble ab = two_prod(a, b);
  const DoubleDouble hi = two_prod(ab.hi, c);
  const DoubleDouble lo = two_prod(ab.lo, c);
  m = expansion_grow(e, m, sign * lo.lo);
  m = expansion_grow(e, m, sign * lo.hi);
  m = expansion_grow(e, m, sign * hi.lo);
  return expansion_grow(e, m, sign * hi.hi);
}

/// Sign of the expansion e[0..m): that of its largest (last) component, 0 if it is empty.
inline int expansion_sign(const double* e, int m) { return m == 0 ? 0 : (e[m - 1] > 0 ? 1 : -1); }

/// Adds sign · det[r0; r1; r2] (rows) to the expansion e[0..m) exactly, by its six Leibniz
/// terms; returns the new length (at most m + 24).
inline int expansion_add_det3(double* e, int m, double sign, const double* r0, const double* r1,
                              const double* r2) {
  m = expansion_add_product3(e, m, sign, r0[0], r1[1], r2[2]);
  m = expansion_add_product3(e, m, -sign, r0[0], r1[2], r2[1]);
  m = expansion_add_product3(e, m, -sign, r0[1], r1[0], r2[2]);
  m = expansion_add_product3(e, m, sign, r0[1], r1[2], r2[0]);
  m = expansion_add_product3(e, m, sign, r0[2], r1[0], r2[1]);
  return expansion_add_product3(e, m, -sign, r0[2], r1[1], r2[0]);
}

inline int orient3d_expansion(const double* a, const double* b, const double* c, const double* d);

/// Exact sign of det[a − d; b − d; c − d] (rows), i.e. of the 4 x 4 determinant with rows
/// (x, 1): +1, 0 or −1. Stages, cheapest first: a coordinate shared by all four points (0),
/// a double-double evaluation with an error bound, the six Leibniz terms of exact
/// differences, and the 24 terms of the 4 x 4 determinant (orient3d_expansion()). It is positive
/// when d lies on the side of the plane through a, b, c from which a, b, c appear clockwise (the
/// right-hand normal (b − a) × (c − a) points away from d).
inline int orient3d_exact(const double* a, const double* b, const double* c, const double* d) {
  // Four points sharing one coordinate exactly (an axis-aligned face: a box, a cylinder's cap)
  // make a zero column of the difference matrix: coplanar, whatever the other differences.
  for (int i = 0; i < 3; ++i)
    if (a[i] == d[i] && b[i] == d[i] && c[i] == d[i]) return 0;
  // The double-double evaluation with its rigorous bound (ExactOrientation::dd_filtered_sign,
  // shared with the d-D predicate) decides the determinants that rounding pushed off zero,
  // such as those of a rotated face's points: about 250 flops against several thousand for
  // the expansions below.
  const double* rows[4] = {a, b, c, d};
  const int dd = ExactOrientation::dd_filtered_sign(3, rows);
  if (dd != 0) return dd;
  // Fast exact stage: when the nine differences x − d are exact doubles (points sharing
  // exponents, exactly coplanar facets of meshes and grids), the determinant is the six
  // Leibniz terms of the 3 x 3 difference matrix.
  double u[3][3];
  bool exact_differences = true;
  for (int i = 0; i < 3; ++i) {
    const DoubleDouble da = two_sum(a[i], -d[i]), db = two_sum(b[i], -d[i]),
                       dc = two_sum(c[i], -d[i]);
    u[0][i] = da.hi;
    u[1][i] = db.hi;
    u[2][i] = dc.hi;
    exact_differences &= da.lo == 0 && db.lo == 0 && dc.lo == 0;
  }
  if (exact_differences) {
    double e[24];
    return expansion_sign(e, expansion_add_det3(e, 0, 1, u[0], u[1], u[2]));
  }
  return orient3d_expansion(a, b, c, d);
}

/// orient3d_exact() without its fast stage: the 24 Leibniz terms of the 4 x 4 determinant
/// with rows (x, 1), summed exactly, for any double input.
inline int orient3d_expansion(const double* a, const double* b, const double* c, const double* d) {
  // Cofactor expansion of the 4 x 4 determinant along its column of ones:
  // det = −det3(b, c, d) + det3(a, c, d) − det3(a, b, d) + det3(a, b, c).
  const double* rows[4] = {a, b, c, d};
  // 24 terms of 4 exact components each: the expansion never has more than 96 components.
  double e[96];
  int m = 0;
  for (int skip = 0; skip < 4; ++skip) {
    const double s = skip % 2 == 0 ? -1.0 : 1.0;
    const double* r3[3];
    int c3 = 0;
    for (int r = 0; r < 4; ++r)
      if (r != skip) r3[c3++] = rows[r];
    m = expansion_add_det3(e, m, s, r3[0], r3[1], r3[2]);
  }
  return expansion_sign(e, m);
}

/// The same sign as orient3d_exact(), from a double evaluation whenever its error bound
/// (Shewchuk's orient3d bound, (7 + 56 u) u times the permanent, u = 2^-53, rounded up)
/// proves the sign; the exact expansion otherwise.
inline int orient3d(const double* a, const double* b, const double* c, const double* d) {
  const double adx = a[0] - d[0], ady = a[1] - d[1], adz = a[2] - d[2];
  const double bdx = b[0] - d[0], bdy = b[1] - d[1], bdz = b[2] - d[2];
  const double cdx = c[0] - d[0], cdy = c[1] - d[1], cdz = c[2] - d[2];
  const double bc = bdy * cdz - bdz * cdy;
  const double ca = cdy * adz - cdz * ady;
  const double ab = ady * bdz - adz * bdy;
  const double det = adx * bc + bdx * ca + cdx * ab;
  const double perm = std::abs(adx) * (std::abs(bdy * cdz) + std::abs(bdz * cdy)) +
                      std::abs(bdx) * (std::abs(cdy * adz) + std::abs(cdz * ady)) +
                      std::abs(cdx) * (std::abs(ady * bdz) + std::abs(adz * bdy));
  constexpr double kBound = 7.8e-16;  // (7 + 56 u) u = 7.7716e-16
  const double bound = kBound * perm;
  if (det > bound) return 1;
  if (det < -bound) return -1;
  return orient3d_exact(a, b, c, d);
}

}  // namespace detail
}  // namespace graspkit
