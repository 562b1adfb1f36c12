#pragma once
/// @file
/// A dense simplex method for the small linear programs of the hull's step 6 (the thinnest
/// slab that holds a fragment and a neighbour, QuickhullWorkspace::join_neighbour). Internal;
/// Eigen-free.

#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

namespace graspkit::detail {

/// Maximises cᵀy subject to A y ≤ h and y ≥ 0, where h ≥ 0 (so y = 0 is feasible), by the
/// simplex method on a condensed (Tucker) tableau in long double: one row per constraint and
/// one column per non-basic variable, so memory and each pivot are O(m·k) (no slack
/// columns; the programs of step 6 have thousands of rows and a handful of variables).
/// Bland's rule (the smallest variable label enters, ties in the ratio test leave by the
/// smallest label) cannot cycle on degenerate vertices.
///
/// @param m, k     constraints and variables (m ≥ 0, k ≥ 1)
/// @param a        m × k, row-major
/// @param h        m right-hand sides, each ≥ 0 (a negative one is treated as 0)
/// @param c        k objective coefficients
/// @param y        out: k values of an optimal vertex
/// @param tableau  work buffer, (m + 1) × (k + 1) entries after the call
/// @param labels   work buffer, m + k entries after the call (the basic variables' labels,
///                 then the non-basic ones'; y_j has label j, slack r label k + r)
/// @return false if the objective is unbounded above or 50·(m + k) + 100 pivots did not reach
///         an optimum (y then holds the last vertex, which is feasible up to rounding).
inline bool maximize_lp_from_origin(int m, int k, const long double* a, const long double* h,
                                    const long double* c, long double* y,
                                    std::vector<long double>& tableau, std::vector<int>& labels) {
  using LD = long double;
  const int cols = k + 1;  // non-basic variables, then the right-hand side
  // row r < m: basic variable = T[r][k] − Σ_j T[r][j]·(non-basic j); row m: the objective,
  // z = T[m][k] − Σ_j T[m][j]·(non-basic j)
  const auto at = [&](int r, int j) -> LD& {
    return tableau[static_cast<std::size_t>(r) * static_cast<std::size_t>(cols) +
                   static_cast<std::size_t>(j)];
  };
  tableau.assign(static_cast<std::size_t>(m + 1) * static_cast<std::size_t>(cols), 0);
  labels.resize(static_cast<std::size_t>(m + k));
  int* basic = labels.data();
  int* nonbasic = labels.data() + m;
  for (int r = 0; r < m; ++r) {
    for (int j = 0; j < k; ++j)
      at(r, j) = a[static_cast<std::size_t>(r) * static_cast<std::size_t>(k) +
                   static_cast<std::size_t>(j)];
    at(r, k) = h[r] > 0 ? h[r] : 0;
    basic[r] = k + r;
  }
  for (int j = 0; j < k; ++j) {
    at(m, j) = -c[j];
    nonbasic[j] = j;
  }
  // tolerances relative to the data's scale
  LD scale = 1;
  for (int j = 0; j < k; ++j) scale = std::fmax(scale, std::fabs(c[j]));
  const LD eps = 64 * std::numeric_limits<LD>::epsilon() * scale;
  const LD pivot_eps = 64 * std::numeric_limits<LD>::epsilon();
  bool optimal = false;
  for (int iter = 0, limit = 50 * (m + k) + 100; iter < limit; ++iter) {
    int q = -1;
    for (int j = 0; j < k; ++j)
      if (at(m, j) < -eps && (q < 0 || nonbasic[j] < nonbasic[q])) q = j;
    if (q < 0) {
      optimal = true;
      break;
    }
    int p = -1;
    LD best = 0;
    for (int r = 0; r < m; ++r) {
      const LD coef = at(r, q);
      if (!(coef > pivot_eps)) continue;
      const LD ratio = at(r, k) / coef;
      if (p < 0 || ratio < best || (ratio == best && basic[r] < basic[p])) {
        p = r;
        best = ratio;
      }
    }
    if (p < 0) break;  // unbounded
    const LD piv = at(p, q);
    for (int j = 0; j < cols; ++j)
      if (j != q) at(p, j) /= piv;
    at(p, q) = 1 / piv;
    for (int r = 0; r <= m; ++r) {
      if (r == p) continue;
      const LD f = at(r, q);
      if (f == 0) continue;
      for (int j = 0; j < cols; ++j)
        if (j != q) at(r, j) -= f * at(p, j);
      at(r, q) = -f / piv;
    }
    const int swap = basic[p];
    basic[p] = nonbasic[q];
    nonbasic[q] = swap;
  }
  for (int j = 0; j < k; ++j) y[j] = 0;
  for (int r = 0; r < m; ++r)
    if (basic[r] < k) y[basic[r]] = at(r, k);
  return optimal;
}

}  // namespace graspkit::detail
