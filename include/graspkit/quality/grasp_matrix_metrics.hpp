#pragma once

#include <Eigen/Core>
#include <Eigen/SVD>
#include <algorithm>

#include "graspkit/core/error.hpp"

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

/// The `rows()` singular values of G in decreasing order (zero-padded when cols < rows).
template <typename Derived>
Eigen::Matrix<typename Derived::Scalar, Eigen::Dynamic, 1> padded_singular_values(
    const Eigen::MatrixBase<Derived>& G) {
  using Scalar = typename Derived::Scalar;
  const Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic> M = G.template cast<Scalar>();
  Eigen::JacobiSVD<Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>> svd(M);
  Eigen::Matrix<Scalar, Eigen::Dynamic, 1> s =
      Eigen::Matrix<Scalar, Eigen::Dynamic, 1>::Zero(G.rows());
  const Eigen::Index k = std::min(G.rows(), G.cols());
  s.head(k) = svd.singularValues().head(k);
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
