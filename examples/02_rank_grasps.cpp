// 02 — Rank many candidate grasps, as a planner's inner loop does.
//
// 500 two-finger candidates on a 6 × 4 × 10 cm box: each finger on one of two opposite faces,
// at a random point (so most pairs are not exactly antipodal). One QualityWorkspace evaluates
// them all: the same ε as graspkit::ferrari_canny, without rebuilding the evaluation state for
// every candidate (docs/quality.md, "Repeated evaluation").
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "graspkit/graspkit.hpp"

namespace {

struct Candidate {
  Eigen::Matrix<double, 3, 2> positions;
  Eigen::Matrix<double, 3, 2> normals;
  double epsilon = 0;
};

// A random point on the face of the box [-h, h] whose outward normal is sign · e_axis.
Eigen::Vector3d point_on_face(const Eigen::Vector3d& h, int axis, double sign, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::Vector3d p(u(rng) * h.x(), u(rng) * h.y(), u(rng) * h.z());
  p(axis) = sign * h(axis);
  return p;
}

}  // namespace

int main() {
  const Eigen::Vector3d half(0.03, 0.02, 0.05);  // metres
  graspkit::ContactModeld model;                 // μ = 0.5, 8 edges
  model.type = graspkit::ContactType::kSoftFinger;
  graspkit::TorqueOptionsd torque;    // r = centre of mass (the origin)
  torque.torque_scale = half.norm();  // ρ = largest distance from r to the surface

  std::mt19937 rng(2026);  // seeded: the same ranking on every run
  std::vector<Candidate> candidates(500);
  for (Candidate& c : candidates) {
    const int axis = static_cast<int>(rng() % 3);
    for (int k = 0; k < 2; ++k) {
      const double sign = k == 0 ? 1.0 : -1.0;
      c.positions.col(k) = point_on_face(half, axis, sign, rng);
      c.normals.col(k) = -sign * Eigen::Vector3d::Unit(axis);  // normals point into the box
    }
  }

  graspkit::QualityWorkspace<> ws;  // one per thread, reused for every candidate
  int closure = 0;
  for (Candidate& c : candidates) {
    const auto W = graspkit::contact_wrenches(c.positions, c.normals, model, torque);
    const auto q = ws.ferrari_canny(W);
    c.epsilon = q.epsilon;
    closure += q.force_closure ? 1 : 0;
  }
  std::sort(candidates.begin(), candidates.end(),
            [](const Candidate& a, const Candidate& b) { return a.epsilon > b.epsilon; });

  std::printf("%d of %zu candidates are force closure; the best five:\n", closure,
              candidates.size());
  std::printf("%-28s %-28s %s\n", "finger 1 [m]", "finger 2 [m]", "epsilon");
  for (int i = 0; i < 5; ++i) {
    const Candidate& c = candidates[static_cast<std::size_t>(i)];
    std::printf("(%+.3f, %+.3f, %+.3f)   (%+.3f, %+.3f, %+.3f)   %.6f\n", c.positions(0, 0),
                c.positions(1, 0), c.positions(2, 0), c.positions(0, 1), c.positions(1, 1),
                c.positions(2, 1), c.epsilon);
  }
  // The workspace and the free function agree on the winner.
  const Candidate& best = candidates.front();
  const double again = graspkit::ferrari_canny(
      graspkit::contact_wrenches(best.positions, best.normals, model, torque));
  return closure > 0 && again == best.epsilon ? 0 : 1;
}
