#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "graspkit/core/error.hpp"
#include "graspkit/core/types.hpp"
#include "graspkit/mechanics/contact_model.hpp"
#include "graspkit/mechanics/contact_wrenches.hpp"
#include "graspkit/mechanics/friction_cone.hpp"

/// @file
/// The grasp matrix G mapping contact forces (object frame) to object wrenches [f; τ]:
///   frictionless: one column [n; T (p − r) × n] per contact (input: normal force f_n);
///   hard finger:  a 6 × 3 block [I; T [p − r]×] per contact (input: force f ∈ ℝ³);
///   soft finger:  a 6 × 4 block [I, 0; T [p − r]×, T n] (input: f and torsion τ_n about n).
/// T = 1/ρ or s (TorqueOptions). With the generators g of contact_generators(), G_k g equals
/// the wrench columns of contact_wrenches().

namespace graspkit {

namespace detail {

template <typename Scalar>
[[nodiscard]] int grasp_matrix_block_cols(ContactType type) {
  switch (type) {
    case ContactType::kFrictionless:
      return 1;
    case ContactType::kHardFinger:
      return 3;
    case ContactType::kSoftFinger:
      return 4;
  }
  return 0;
}

template <typename Scalar>
void grasp_block_into(const Vector3<Scalar>& arm, const Vector3<Scalar>& unit_n, ContactType type,
                      Scalar t, Matrix6X<Scalar>& g, Eigen::Index col) {
  if (type == ContactType::kFrictionless) {
    g.col(col) << unit_n, t * arm.cross(unit_n);
    return;
  }
  Eigen::Matrix<Scalar, 3, 3> skew;
  skew << Scalar(0), -arm.z(), arm.y(), arm.z(), Scalar(0), -arm.x(), -arm.y(), arm.x(), Scalar(0);
  g.template block<3, 3>(0, col).setIdentity();
  g.template block<3, 3>(3, col) = t * skew;
  if (type == ContactType::kSoftFinger) {
    g.col(col + 3) << Vector3<Scalar>::Zero(), t * unit_n;
  }
}

}  // namespace detail

/// Grasp matrix of K contacts of one type: 6 × K (frictionless), 6 × 3K (hard), 6 × 4K (soft).
/// Block k occupies columns [k b, (k + 1) b) with b = 1, 3, 4.
/// @param positions 3 × K contact points (object frame, metres)
/// @param normals 3 × K inward normals (normalised here)
/// @param type contact type
/// @param torque reference point r and scale (default r = 0, ρ = 1)
/// @throws std::invalid_argument for wrong shapes, non-finite entries, a zero normal, or
///         invalid torque options.
template <typename D1, typename D2, typename Scalar = typename D1::Scalar>
[[nodiscard]] Matrix6X<Scalar> grasp_matrix(const Eigen::MatrixBase<D1>& positions,
                                            const Eigen::MatrixBase<D2>& normals, ContactType type,
                                            const TorqueOptions<Scalar>& torque = {}) {
  static_assert(
      std::is_same_v<typename D1::Scalar, Scalar> && std::is_same_v<typename D2::Scalar, Scalar>,
      "graspkit::grasp_matrix: positions, normals and torque must share a Scalar");
  const char* fn = "graspkit::grasp_matrix";
  detail::check_contact_matrix<Scalar>(positions, fn, "positions");
  detail::check_contact_matrix<Scalar>(normals, fn, "normals");
  detail::require(positions.cols() == normals.cols(), fn,
                  "positions and normals must have the same number of columns, got ",
                  positions.cols(), " and ", normals.cols());
  detail::validate_torque_options(torque, fn);
  const int b = detail::grasp_matrix_block_cols<Scalar>(type);
  Matrix6X<Scalar> g = Matrix6X<Scalar>::Zero(6, positions.cols() * b);
  const Scalar t = detail::torque_factor(torque);
  for (Eigen::Index k = 0; k < positions.cols(); ++k) {
    const Vector3<Scalar> nk = normals.col(k);
    const Vector3<Scalar> n = detail::unit_normal(nk, fn, "normals", k);
    const Vector3<Scalar> arm = positions.col(k) - torque.reference_point;
    detail::grasp_block_into<Scalar>(arm, n, type, t, g, k * b);
  }
  return g;
}

/// Grasp matrix of heterogeneous contacts: blocks of 1, 3 or 4 columns following each
/// contact's model.type, in input order.
/// @throws std::invalid_argument for a non-finite position, a zero or non-finite normal, or
///         invalid torque options (naming the contact index).
template <typename Scalar>
[[nodiscard]] Matrix6X<Scalar> grasp_matrix(const std::vector<Contact<Scalar>>& contacts,
                                            const TorqueOptions<Scalar>& torque = {}) {
  const char* fn = "graspkit::grasp_matrix";
  detail::validate_torque_options(torque, fn);
  Eigen::Index total = 0;
  for (std::size_t k = 0; k < contacts.size(); ++k) {
    try {
      detail::require_finite(contacts[k].position, fn, "position");
      (void)detail::unit_normal(contacts[k].normal, fn, "normal");
    } catch (const std::invalid_argument& e) {
      detail::throw_invalid_argument(fn, detail::cat("contact ", k, ": ", e.what()));
    }
    total += detail::grasp_matrix_block_cols<Scalar>(contacts[k].model.type);
  }
  Matrix6X<Scalar> g = Matrix6X<Scalar>::Zero(6, total);
  const Scalar t = detail::torque_factor(torque);
  Eigen::Index col = 0;
  for (const Contact<Scalar>& c : contacts) {
    const Vector3<Scalar> arm = c.position - torque.reference_point;
    detail::grasp_block_into<Scalar>(arm, c.normal.normalized(), c.model.type, t, g, col);
    col += detail::grasp_matrix_block_cols<Scalar>(c.model.type);
  }
  return g;
}

}  // namespace graspkit
