#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>

#include "graspkit/core/error.hpp"
#include "graspkit/geometry/detail/hull_input.hpp"
#include "graspkit/geometry/detail/hull_linalg.hpp"

/// @file
/// Grasp-matrix quality measures: the smallest singular value σ_min(G) (Li & Sastry 1988) and
/// the isotropy index σ_min/σ_max (Kim et al.; survey: Roa & Suárez 2015; used by Borst et al.).

namespace graspkit {

namespace detail {

template <typename Derived>
void check_grasp_matrix(const Eigen::MatrixBase<Derived>& G, const char* fn) {
  require(G.rows() > 0 && G.cols() > 0, fn, "G is empty (", G.rows(), " x ", G.cols(), ")");
  require_finite(G, fn, "G");
}

/// The `rows()` singular values of G in decreasing order (zero-padded when cols < rows), by
/// one-sided Jacobi (detail::one_sided_jacobi, geometry/detail/hull_linalg.hpp) on the
/// k = min(rows, cols) rows or columns of G: their norms after the rotations are the singular
/// values. Not Eigen::JacobiSVD, whose dynamic-size instantiation makes GCC 12 warn inside
/// Eigen for users who include it with -I (see one_sided_jacobi()).
template <typename Derived>
Eigen::Matrix<typename Derived::Scalar, Eigen::Dynamic, 1> padded_singular_values(
    const Eigen::MatrixBase<Derived>& G) {
  using Scalar = typename Derived::Scalar;
  using Mat = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  // k vectors of length m >= k whose Gram matrix has the nonzero singular values of G squared
  const bool wide = G.cols() >= G.rows();
  Mat A = wide ? Mat(G.transpose()) : Mat(G);
  const Eigen::Index k = A.cols();
  Eigen::Matrix<Scalar, Eigen::Dynamic, 1> s =
      Eigen::Matrix<Scalar, Eigen::Dynamic, 1>::Zero(G.rows());
  // scaled by a power of two to max |A_ij| ∈ [1, 2) (exact): no squared norm over- or underflows
  const Scalar amax = A.cwiseAbs().maxCoeff();
  if (!(amax > 0)) return s;
  const int e = std::ilogb(amax);
  detail::scale_by_power_of_two(A.data(), static_cast<std::size_t>(A.size()), -e);
  detail::one_sided_jacobi(A.data(), static_cast<int>(A.rows()), static_cast<int>(k),
                           static_cast<Scalar*>(nullptr));
  for (Eigen::Index j = 0; j < k; ++j) s(j) = std::ldexp(A.col(j).norm(), e);
  std::sort(s.data(), s.data() + k, [](Scalar a, Scalar b) { return a > b; });
  return s;
}

}  // namespace detail

/// Singular values of the grasp matrix G (6 × M: one column per contact force component, e.g.
/// the mechanics module's `grasp_matrix`, 6 × 3K for hard fingers), decreasing, padded with
/// zeros to `G.rows()` entries when `G.cols() < G.rows()` (G then cannot span the wrench space).
/// @throws std::invalid_argument if G is empty or has a non-finite entry.
template <typename Derived>
[[nodiscard]] Eigen::Matrix<typename Derived::Scalar, Eigen::Dynamic, 1> grasp_singular_values(
    const Eigen::MatrixBase<Derived>& G) {
  detail::check_grasp_matrix(G, "graspkit::grasp_singular_values");
  return detail::padded_singular_values(G);
}

/// Smallest singular value σ_min(G) of the grasp matrix (Li & Sastry 1988, "Task-oriented optimal
/// grasping by multifingered robot hands"): the smallest wrench magnitude produced by a unit
/// contact-force vector in the worst direction. 0 when G does not have full row rank (including
/// `G.cols() < G.rows()`). Same units as G's entries (N per unit contact force, torque rows as
/// scaled by the torque convention).
/// @param G rows × M grasp matrix (typically 6 × 3K).
/// @throws std::invalid_argument if G is empty or has a non-finite entry.
template <typename Derived>
[[nodiscard]] typename Derived::Scalar grasp_sigma_min(const Eigen::MatrixBase<Derived>& G) {
  detail::check_grasp_matrix(G, "graspkit::grasp_sigma_min");
  const auto s = detail::padded_singular_values(G);
  return s(s.size() - 1);
}

/// Grasp isotropy index σ_min(G)/σ_max(G) ∈ [0, 1] (1 = isotropic: every wrench direction is
/// equally easy to produce; used e.g. by Borst, Fischer & Hirzinger 2004 among the grasp-matrix
/// measures). 0 when G is rank-deficient; also 0 for G = 0 (no wrench at all).
/// @param G rows × M grasp matrix (typically 6 × 3K).
/// @throws std::invalid_argument if G is empty or has a non-finite entry.
template <typename Derived>
[[nodiscard]] typename Derived::Scalar grasp_isotropy(const Eigen::MatrixBase<Derived>& G) {
  using Scalar = typename Derived::Scalar;
  detail::check_grasp_matrix(G, "graspkit::grasp_isotropy");
  const auto s = detail::padded_singular_values(G);
  if (!(s(0) > Scalar(0))) return Scalar(0);
  return s(s.size() - 1) / s(0);
}

}  // namespace graspkit
