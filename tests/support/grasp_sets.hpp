#pragma once

/// @file
/// Grasp wrench sets built with graspkit's own mechanics (graspkit::contact_wrenches), shared by
/// the quality tests and benchmarks. (tests/support/point_sets.hpp builds its sets without the
/// library, for use as an independent oracle.)

#include <Eigen/Core>

#include "graspkit/core/types.hpp"
#include "graspkit/mechanics/contact_model.hpp"
#include "graspkit/mechanics/contact_wrenches.hpp"

namespace graspkit {
namespace test {

/// Dex-Net's soft-finger contact: ContactType::kSoftFinger with SoftFingerModel::kDexNet
/// (torsion columns ±π r² μ n), graspkit's defaults otherwise (μ 0.5, 8 edges, r = 0.005 m).
[[nodiscard]] inline ContactModel<double> dexnet_soft_finger_model() {
  ContactModel<double> model;
  model.type = ContactType::kSoftFinger;
  model.soft_model = SoftFingerModel::kDexNet;
  return model;
}

/// Dex-Net's torque convention: τ = (p − r) × f multiplied by the torque scaling s = 1000
/// (TorqueConvention::kMultiplyByScaling), r = the origin.
[[nodiscard]] inline TorqueOptions<double> dexnet_torque_options() {
  TorqueOptions<double> torque;
  torque.convention = TorqueConvention::kMultiplyByScaling;
  torque.torque_scale = 1000;
  return torque;
}

/// The Dex-Net box grasp: two contacts at x = ±0.025 m (object frame, metres) with inward
/// normals ∓x, with `model` and dexnet_torque_options(). With the default model: 2 × (8 edges
/// + 2 torsion columns) = 20 wrenches.
/// @return 6 × N wrenches [f; τ], one per column (contact_wrenches()' column order).
[[nodiscard]] inline Matrix6X<double> dexnet_two_finger_wrenches(
    const ContactModel<double>& model = dexnet_soft_finger_model()) {
  Eigen::Matrix3Xd p(3, 2);
  p << 0.025, -0.025, 0, 0, 0, 0;
  Eigen::Matrix3Xd n(3, 2);
  n << -1, 1, 0, 0, 0, 0;
  return contact_wrenches(p, n, model, dexnet_torque_options());
}

}  // namespace test
}  // namespace graspkit
