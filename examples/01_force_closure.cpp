// 01 — The primitive wrenches of an antipodal grasp on a box.
#include <cstdio>

#include <Eigen/Core>

#include "graspkit/mechanics/contact_wrenches.hpp"

int main() {
  Eigen::Matrix<double, 3, 2> positions, normals;
  positions << 0.025, -0.025, 0, 0, 0, 0;  // contacts at x = ±0.025 m
  normals << -1, 1, 0, 0, 0, 0;            // normals point into the object
  graspkit::ContactModeld model;           // μ = 0.5, 8 edges, hard fingers
  const graspkit::Matrix6X<double> W =
      graspkit::contact_wrenches(positions, normals, model, graspkit::TorqueOptionsd{});
  std::printf("%d primitive wrenches\n", int(W.cols()));
  return W.cols() == 16 ? 0 : 1;
}
