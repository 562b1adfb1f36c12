#pragma once

#include <cmath>

// Double-double arithmetic: a value is the unevaluated sum hi + lo of two doubles with
// |lo| <= ulp(hi) / 2, about 106 bits of mantissa. Built from the error-free transformations
// TwoSum (Knuth) and TwoProduct (an FMA, or Dekker's splitting where the target has no fast
// FMA); see Dekker 1971, "A floating-point technique for extending the available precision",
// and Hida, Li & Bailey 2001, "Algorithms for quad-double precision floating point arithmetic".
// Used by the hull engines to compute the hyperplane of an ill-conditioned (sliver) facet
// simplex accurately (hull_linalg.hpp, accurate_null_vector).

namespace graspkit {
namespace detail {

/// hi + lo, |lo| <= ulp(hi) / 2.
struct DoubleDouble {
  double hi = 0;
  double lo = 0;
};

/// s + e == a + b exactly (no precondition on the magnitudes).
inline DoubleDouble two_sum(double a, double b) {
  const double s = a + b;
  const double bb = s - a;
  const double e = (a - (s - bb)) + (b - bb);
  return {s, e};
}

/// s + e == a + b exactly, for |a| >= |b| (or a == 0).
inline DoubleDouble quick_two_sum(double a, double b) {
  const double s = a + b;
  return {s, b - (s - a)};
}

/// p + e == a · b exactly (barring underflow).
inline DoubleDouble two_prod(double a, double b) {
  const double p = a * b;
#ifdef FP_FAST_FMA
  return {p, std::fma(a, b, -p)};
#else
  // Dekker: split each factor into 26-bit halves whose products are exact.
  constexpr double kSplit = 134217729.0;  // 2^27 + 1
  const double ta = kSplit * a, tb = kSplit * b;
  const double ah = ta - (ta - a), al = a - ah;
  const double bh = tb - (tb - b), bl = b - bh;
  return {p, ((ah * bh - p) + ah * bl + al * bh) + al * bl};
#endif
}

inline DoubleDouble dd_add(DoubleDouble x, DoubleDouble y) {
  DoubleDouble s = two_sum(x.hi, y.hi);
  const DoubleDouble t = two_sum(x.lo, y.lo);
  s.lo += t.hi;
  s = quick_two_sum(s.hi, s.lo);
  s.lo += t.lo;
  return quick_two_sum(s.hi, s.lo);
}

inline DoubleDouble dd_neg(DoubleDouble x) { return {-x.hi, -x.lo}; }

inline DoubleDouble dd_sub(DoubleDouble x, DoubleDouble y) { return dd_add(x, dd_neg(y)); }

inline DoubleDouble dd_mul(DoubleDouble x, DoubleDouble y) {
  DoubleDouble p = two_prod(x.hi, y.hi);
  p.lo += x.hi * y.lo + x.lo * y.hi;
  return quick_two_sum(p.hi, p.lo);
}

/// x / y (y != 0), two correction steps of the double quotient.
inline DoubleDouble dd_div(DoubleDouble x, DoubleDouble y) {
  const double q1 = x.hi / y.hi;
  const DoubleDouble r = dd_sub(x, dd_mul(y, {q1, 0}));
  const double q2 = r.hi / y.hi;
  const DoubleDouble r2 = dd_sub(r, dd_mul(y, {q2, 0}));
  const double q3 = r2.hi / y.hi;
  const DoubleDouble q = quick_two_sum(q1, q2);
  return dd_add(q, {q3, 0});
}

}  // namespace detail
}  // namespace graspkit
