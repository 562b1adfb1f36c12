// 00 — graspkit's main demonstration: a table of grasp qualities.
//
// For a handful of classic grasps it prints the force-closure verdict, Ferrari–Canny ε for the
// L1 and L∞ wrench spaces, the signed margin of the origin, σmin and isotropy of the grasp
// matrix, the number of hull facets and the time of one ε evaluation.
#include <Eigen/Core>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "graspkit/graspkit.hpp"

namespace {

struct DemoGrasp {
  std::string name;
  graspkit::Matrix3X<double> positions;
  graspkit::Matrix3X<double> normals;  // inward
  graspkit::ContactModeld model;
  graspkit::TorqueOptionsd torque;
};

graspkit::Matrix3X<double> columns(std::initializer_list<Eigen::Vector3d> cols) {
  graspkit::Matrix3X<double> m(3, static_cast<Eigen::Index>(cols.size()));
  Eigen::Index j = 0;
  for (const auto& c : cols) m.col(j++) = c;
  return m;
}

// Contacts on a sphere of radius R at the given unit directions; inward normals.
DemoGrasp sphere_grasp(const std::string& name, const graspkit::Matrix3X<double>& dirs, double R,
                       graspkit::ContactType type) {
  DemoGrasp g;
  g.name = name;
  g.positions = R * dirs;
  g.normals = -dirs;
  g.model.type = type;
  g.torque.torque_scale = R;  // ρ = largest distance from the centre of mass to the surface
  return g;
}

template <typename F>
double time_us(F&& f) {
  using Clock = std::chrono::steady_clock;
  int reps = 0;
  const auto t0 = Clock::now();
  auto t1 = t0;
  do {
    f();
    ++reps;
    t1 = Clock::now();
  } while (std::chrono::duration<double>(t1 - t0).count() < 0.05 && reps < 100000);
  return std::chrono::duration<double, std::micro>(t1 - t0).count() / reps;
}

}  // namespace

int main() {
  using graspkit::ContactType;
  std::vector<DemoGrasp> grasps;
  {
    DemoGrasp g;  // antipodal grasp on a 5 cm box, soft fingers (Dex-Net reference setting)
    g.name = "box antipodal, 2 soft (Dex-Net)";
    g.positions = columns({{0.025, 0, 0}, {-0.025, 0, 0}});
    g.normals = columns({{-1, 0, 0}, {1, 0, 0}});
    g.model.type = ContactType::kSoftFinger;
    g.model.soft_model = graspkit::SoftFingerModel::kDexNet;
    g.torque.convention = graspkit::TorqueConvention::kMultiplyByScaling;
    g.torque.torque_scale = 1000;
    grasps.push_back(g);
  }
  {
    DemoGrasp g;  // the same box, two hard fingers: rank 5, never force closure
    g.name = "box antipodal, 2 hard";
    g.positions = columns({{0.025, 0, 0}, {-0.025, 0, 0}});
    g.normals = columns({{-1, 0, 0}, {1, 0, 0}});
    g.torque.torque_scale = 0.025 * std::sqrt(3.0);
    grasps.push_back(g);
  }
  const double s = std::sqrt(3.0) / 2;
  grasps.push_back(sphere_grasp("sphere, 3 hard on the equator",
                                columns({{1, 0, 0}, {-0.5, s, 0}, {-0.5, -s, 0}}), 0.04,
                                ContactType::kHardFinger));
  const double a = 1 / std::sqrt(3.0);
  grasps.push_back(sphere_grasp("sphere, 4 hard (tetrahedron)",
                                columns({{a, a, a}, {a, -a, -a}, {-a, a, -a}, {-a, -a, a}}), 0.04,
                                ContactType::kHardFinger));
  grasps.push_back(sphere_grasp("sphere, 4 frictionless",
                                columns({{a, a, a}, {a, -a, -a}, {-a, a, -a}, {-a, -a, a}}), 0.04,
                                ContactType::kFrictionless));
  grasps.push_back(sphere_grasp("sphere, 3 soft on the equator",
                                columns({{1, 0, 0}, {-0.5, s, 0}, {-0.5, -s, 0}}), 0.04,
                                ContactType::kSoftFinger));

  std::printf("%-34s %-6s %-11s %-11s %-11s %-9s %-9s %-7s %-9s %s\n", "grasp", "FC", "eps L1",
              "eps Linf", "margin", "sigmin", "isotropy", "facets", "t_eps[us]", "status");
  for (const DemoGrasp& g : grasps) {
    const auto W = graspkit::contact_wrenches(g.positions, g.normals, g.model, g.torque);
    const auto l1 = graspkit::ferrari_canny(W);
    const auto linf_space = graspkit::linf_wrench_space(g.positions, g.normals, g.model, g.torque);
    const auto linf = graspkit::ferrari_canny(linf_space);
    const auto G = graspkit::grasp_matrix(g.positions, g.normals, g.model.type, g.torque);
    graspkit::QualityOptions<double> full;
    full.algorithm = graspkit::QualityAlgorithm::kFullHull;
    const auto hull_q = graspkit::ferrari_canny(W, full);
    const double t = time_us([&] {
      const auto r = graspkit::ferrari_canny(W);
      if (r.epsilon < 0) std::printf("?");
    });
    std::printf("%-34s %-6s %-11.7f %-11.7f %-+11.3e %-9.4f %-9.4f %-7d %-9.2f %s\n",
                g.name.c_str(), l1.force_closure ? "yes" : "no", l1.epsilon, linf.epsilon,
                hull_q.signed_margin, graspkit::grasp_sigma_min(G), graspkit::grasp_isotropy(G),
                hull_q.num_facets, t, graspkit::to_string(l1.status));
  }
  return 0;
}
