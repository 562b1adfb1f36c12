// 01 — Is an antipodal grasp on a box force closure, and how good is it?
//
// Two soft fingers squeeze a 5 cm box across its x faces (the Dex-Net reference case).
#include <Eigen/Core>
#include <cstdio>

#include "graspkit/graspkit.hpp"

int main() {
  Eigen::Matrix<double, 3, 2> positions, normals;
  positions << 0.025, -0.025, 0, 0, 0, 0;  // contacts at x = ±0.025 m
  normals << -1, 1, 0, 0, 0, 0;            // normals point into the object

  graspkit::ContactModeld model;  // μ = 0.5, 8 edges
  model.type = graspkit::ContactType::kSoftFinger;
  model.soft_model = graspkit::SoftFingerModel::kDexNet;  // ±π r² μ n torsion columns
  graspkit::TorqueOptionsd torque;                        // r = centre of mass at the origin
  torque.convention = graspkit::TorqueConvention::kMultiplyByScaling;
  torque.torque_scale = 1000;

  const graspkit::Matrix6X<double> W =
      graspkit::contact_wrenches(positions, normals, model, torque);
  const auto q = graspkit::ferrari_canny(W);
  std::printf("wrenches %d  force closure %s  epsilon %.7f  status %s\n", int(W.cols()),
              q.force_closure ? "yes" : "no", q.epsilon, graspkit::to_string(q.status));
  return q.force_closure ? 0 : 1;
}
