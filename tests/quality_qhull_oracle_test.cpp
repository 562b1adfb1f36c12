// Differential tests of ferrari_canny / is_force_closure against Qhull (min facet offset).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "graspkit/mechanics/contact_wrenches.hpp"
#include "graspkit/mechanics/wrench_space.hpp"
#include "graspkit/quality/ferrari_canny.hpp"
#include "graspkit/quality/force_closure.hpp"
#include "support/point_sets.hpp"
#include "support/qhull_oracle.hpp"

namespace {

constexpr unsigned kSeed = 7031;
#if defined(__SANITIZE_ADDRESS__)
constexpr int kCases = 25;  // the 6-D hulls of 8 contacts are slow under ASan
#else
constexpr int kCases = 80;
#endif

struct Case {
  std::string description;
  graspkit::Matrix6X<double> W;
};

// Positions and normals of test contacts as 3 × k matrices.
void split_contacts(const std::vector<graspkit::test::TestContact>& cs, Eigen::Matrix3Xd& p,
                    Eigen::Matrix3Xd& n) {
  const Eigen::Index k = static_cast<Eigen::Index>(cs.size());
  p.resize(3, k);
  n.resize(3, k);
  for (Eigen::Index i = 0; i < k; ++i) {
    p.col(i) = cs[static_cast<std::size_t>(i)].position;
    n.col(i) = cs[static_cast<std::size_t>(i)].normal;
  }
}

// Random contacts on a sphere (radius 0.05) or box, built with graspkit's own mechanics module.
Case random_case(std::mt19937& rng) {
  std::uniform_int_distribution<int> contacts(2, 8);
  std::uniform_int_distribution<int> edges(4, 16);
  std::uniform_real_distribution<double> mu(0.1, 1.0);
  std::bernoulli_distribution coin(0.5);
  const bool sphere = coin(rng);
  const int k = contacts(rng);
  std::vector<graspkit::test::TestContact> cs =
      sphere ? graspkit::test::sphere_contacts(k, rng, 0.05)
             : graspkit::test::box_contacts(k, rng, Eigen::Vector3d(0.03, 0.02, 0.05));
  graspkit::ContactModel<double> model;
  model.num_edges = edges(rng);
  model.friction = mu(rng);
  const int kind = static_cast<int>(rng() % 3);
  model.type = kind == 0 ? graspkit::ContactType::kHardFinger : graspkit::ContactType::kSoftFinger;
  model.soft_model = kind == 2 ? graspkit::SoftFingerModel::kDexNet
                               : graspkit::SoftFingerModel::kLinearizedElliptic;
  graspkit::TorqueOptions<double> torque;
  torque.torque_scale = 0.05;
  Eigen::Matrix3Xd p;
  Eigen::Matrix3Xd n;
  split_contacts(cs, p, n);
  Case c;
  c.description = std::string(sphere ? "sphere" : "box") + " k=" + std::to_string(k) +
                  " m=" + std::to_string(model.num_edges) +
                  " mu=" + std::to_string(model.friction) + " kind=" + std::to_string(kind);
  c.W = graspkit::contact_wrenches(p, n, model, torque);
  return c;
}

void compare_with_qhull(const graspkit::Matrix6X<double>& W, const std::string& what,
                        int& num_closure, int& num_flat) {
  const auto q = graspkit::test::qhull_hull(W);
  for (auto alg : {graspkit::QualityAlgorithm::kFullHull, graspkit::QualityAlgorithm::kAuto,
                   graspkit::QualityAlgorithm::kExpansion}) {
    graspkit::QualityOptions<double> o;
    o.algorithm = alg;
    const auto r = graspkit::ferrari_canny(W, o);
    const bool fc = graspkit::is_force_closure(W, o);
    EXPECT_EQ(fc, r.force_closure) << what;
    if (!q.ok()) {
      // Qhull fails (QH6154) exactly on the flat sets; we report a status.
      // QH6154 (flat initial simplex) or QH6013 (a constant coordinate).
      EXPECT_TRUE(q.error_id == 6154 || q.error_id == 6013) << what << "\n" << q.message;
      EXPECT_EQ(r.status, graspkit::QualityStatus::kLowerDimensional) << what;
      EXPECT_LT(r.affine_rank, 6) << what;
      EXPECT_FALSE(fc) << what;
      if (alg == graspkit::QualityAlgorithm::kFullHull) ++num_flat;
      continue;
    }
    const double qm = q.origin_margin();
    const bool q_fc = qm > r.tolerance;
    EXPECT_EQ(r.force_closure, q_fc) << what << " qhull margin " << qm << " ours "
                                     << r.signed_margin << " " << graspkit::to_string(r.status);
    if (q_fc) {
      EXPECT_NEAR(r.epsilon, qm, 1e-9 * qm) << what;
      EXPECT_EQ(r.distance_outside, 0.0);
      if (alg == graspkit::QualityAlgorithm::kFullHull) ++num_closure;
    } else {
      EXPECT_EQ(r.epsilon, 0.0) << what;
      // The exact distance is at least the largest facet violation.
      EXPECT_GE(r.distance_outside, -qm - 1e-12) << what;
      if (alg == graspkit::QualityAlgorithm::kFullHull) {
        EXPECT_NEAR(r.signed_margin, qm, 1e-9 * std::max(1.0, std::abs(qm))) << what;
        EXPECT_GT(r.num_facets, 0) << what;
      }
    }
  }
}

TEST(QualityQhullOracle, RandomGraspsWithGraspkitMechanics) {
  std::mt19937 rng{kSeed};
  int closure = 0;
  int flat = 0;
  for (int t = 0; t < kCases; ++t) {
    const Case c = random_case(rng);
    compare_with_qhull(
        c.W, "seed " + std::to_string(kSeed) + " case " + std::to_string(t) + " " + c.description,
        closure, flat);
  }
  // The sample must exercise both verdicts.
  EXPECT_GT(closure, kCases / 12);
  RecordProperty("force_closure_cases", closure);
}

TEST(QualityQhullOracle, RandomGraspsFromTestSupport) {
  std::mt19937 rng{kSeed + 1};
  int closure = 0;
  int flat = 0;
  for (int t = 0; t < kCases; ++t) {
    const auto g = graspkit::test::random_grasp(rng);
    compare_with_qhull(g.wrenches, "case " + std::to_string(t) + " " + g.description, closure,
                       flat);
  }
  EXPECT_GT(closure, kCases / 12);
}

TEST(QualityQhullOracle, TwoHardFingersAreLowerDimensionalWhereQhullFails) {
  const auto W = graspkit::test::two_hard_finger_rank5();
  const auto q = graspkit::test::qhull_hull(W);
  EXPECT_FALSE(q.ok());
  EXPECT_EQ(q.error_id, 6154);
  const auto r = graspkit::ferrari_canny(W);
  EXPECT_EQ(r.status, graspkit::QualityStatus::kLowerDimensional);
  EXPECT_EQ(r.affine_rank, 5);
  EXPECT_FALSE(r.force_closure);
  EXPECT_EQ(r.epsilon, 0.0);
  EXPECT_LT(r.distance_outside, 1e-12);  // the origin lies in the flat hull
  EXPECT_FALSE(graspkit::is_force_closure(W));
  // Qhull with joggle builds a sliver and calls it force closure; we never do.
  const auto qj = graspkit::test::qhull_hull(W, {false, true, true, "QJ"});
  if (qj.ok()) {
    EXPECT_LT(std::abs(qj.origin_margin()), 1e-9);
  }
}

// Q∞: ferrari_canny of random L∞ wrench spaces (Minkowski sums of 2–3 contacts' edge sets, with
// and without the zero wrench) against Qhull's hull of the same points; flat sums (Qhull's
// QH6154) must be kLowerDimensional. Qhull 2020.2 also stops with a precision error on some
// large, highly structured sums (QH6297 / QH6271, 2 of 120 in the session-12 audit); those are
// counted, and graspkit must still return a status.
TEST(QualityQhullOracle, LinfWrenchSpacesMatchQhull) {
  std::mt19937 rng{kSeed + 2};
  const int cases = kCases / 3;
  int closure = 0;
  int compared = 0;
  int flat = 0;
  int qhull_failed = 0;
  for (int t = 0; t < cases; ++t) {
    const int k = 2 + static_cast<int>(rng() % 2);
    const bool sphere = rng() % 2 == 0;
    const auto cs = sphere
                        ? graspkit::test::sphere_contacts(k, rng, 0.05)
                        : graspkit::test::box_contacts(k, rng, Eigen::Vector3d(0.03, 0.02, 0.05));
    graspkit::ContactModel<double> model;
    model.num_edges = 4 + static_cast<int>(rng() % 5);  // ≤ 8: at most 9^3 = 729 points
    model.friction = 0.2 + 0.8 * static_cast<double>(rng() % 1000) / 1000;
    model.type =
        rng() % 2 ? graspkit::ContactType::kHardFinger : graspkit::ContactType::kSoftFinger;
    graspkit::TorqueOptions<double> torque;
    torque.torque_scale = 0.05;
    Eigen::Matrix3Xd p;
    Eigen::Matrix3Xd n;
    split_contacts(cs, p, n);
    graspkit::LinfOptions lo;
    lo.include_zero_wrench = rng() % 2 == 0;
    const auto ws = graspkit::linf_wrench_space(p, n, model, torque, lo);
    const std::string what = "case " + std::to_string(t) + " k=" + std::to_string(k) +
                             " m=" + std::to_string(model.num_edges) +
                             " P=" + std::to_string(ws.num_points()) +
                             (lo.include_zero_wrench ? " with 0" : "");
    const auto q = graspkit::test::qhull_hull(ws.wrenches);
    for (auto alg : {graspkit::QualityAlgorithm::kAuto, graspkit::QualityAlgorithm::kFullHull}) {
      graspkit::QualityOptions<double> o;
      o.algorithm = alg;
      const auto r = graspkit::ferrari_canny(ws, o);
      EXPECT_EQ(graspkit::is_force_closure(ws, o), r.force_closure) << what;
      if (!q.ok() && q.error_id == 6154) {
        // Flat: the sum of two hard contacts' polygons spans 4 dimensions, and contacts on
        // parallel faces leave the sum of three flat too.
        EXPECT_EQ(r.status, graspkit::QualityStatus::kLowerDimensional) << what;
        EXPECT_LT(r.affine_rank, 6) << what;
        if (alg == graspkit::QualityAlgorithm::kFullHull) ++flat;
        continue;
      }
      if (!q.ok()) {  // Qhull's precision errors: no reference
        if (alg == graspkit::QualityAlgorithm::kFullHull) ++qhull_failed;
        continue;
      }
      const double qm = q.origin_margin();
      EXPECT_EQ(r.force_closure, qm > r.tolerance) << what << " qhull " << qm;
      if (qm > r.tolerance) {
        EXPECT_NEAR(r.epsilon, qm, 1e-9 * qm) << what;
      } else if (r.num_facets > 0) {
        EXPECT_NEAR(r.signed_margin, qm, 1e-9 * std::max(1.0, std::abs(qm))) << what;
      } else {
        EXPECT_GE(r.distance_outside, -qm - 1e-12) << what;  // found outside without a hull
      }
      if (alg == graspkit::QualityAlgorithm::kFullHull) {
        ++compared;
        closure += r.force_closure;
      }
    }
  }
  EXPECT_EQ(compared + flat + qhull_failed, cases);
  EXPECT_LE(qhull_failed, cases / 8);
  EXPECT_GT(compared, cases / 3);
  EXPECT_GT(flat, 0);
  EXPECT_GT(closure, 0);
}

}  // namespace
