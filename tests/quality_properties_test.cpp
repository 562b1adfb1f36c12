// Properties of ferrari_canny: permutation and rotation invariance, monotonicity in μ and in
// contacts, homogeneity, agreement between algorithms and scalar types.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include "graspkit/mechanics/contact_wrenches.hpp"
#include "graspkit/quality/ferrari_canny.hpp"
#include "graspkit/quality/force_closure.hpp"
#include "support/point_sets.hpp"

namespace {

constexpr unsigned kSeed = 424242;

struct Grasp {
  Eigen::Matrix3Xd p;
  Eigen::Matrix3Xd n;
};

Grasp sphere_grasp(int k, std::mt19937& rng) {
  const auto cs = graspkit::test::sphere_contacts(k, rng, 0.05);
  Grasp g{Eigen::Matrix3Xd(3, k), Eigen::Matrix3Xd(3, k)};
  for (int i = 0; i < k; ++i) {
    g.p.col(i) = cs[static_cast<std::size_t>(i)].position;
    g.n.col(i) = cs[static_cast<std::size_t>(i)].normal;
  }
  return g;
}

graspkit::Matrix6X<double> wrenches(const Grasp& g, double mu, graspkit::ContactType type) {
  graspkit::ContactModel<double> model;
  model.type = type;
  model.friction = mu;
  model.num_edges = 8;
  graspkit::TorqueOptions<double> torque;
  torque.torque_scale = 0.05;
  return graspkit::contact_wrenches(g.p, g.n, model, torque);
}

TEST(QualityProperties, ColumnPermutationInvariance) {
  std::mt19937 rng{kSeed};
  for (int t = 0; t < 20; ++t) {
    const auto W =
        wrenches(sphere_grasp(3 + t % 3, rng), 0.3 + 0.05 * t, graspkit::ContactType::kHardFinger);
    std::vector<int> perm(static_cast<std::size_t>(W.cols()));
    std::iota(perm.begin(), perm.end(), 0);
    std::shuffle(perm.begin(), perm.end(), rng);
    graspkit::Matrix6X<double> P(6, W.cols());
    for (Eigen::Index j = 0; j < W.cols(); ++j) P.col(j) = W.col(perm[static_cast<std::size_t>(j)]);
    const auto a = graspkit::ferrari_canny(W);
    const auto b = graspkit::ferrari_canny(P);
    EXPECT_EQ(a.status, b.status) << "seed " << kSeed << " trial " << t;
    EXPECT_NEAR(a.epsilon, b.epsilon, 1e-12 * std::max(1.0, a.epsilon));
    EXPECT_NEAR(a.distance_outside, b.distance_outside, 1e-12);
  }
}

TEST(QualityProperties, CommonRotationInvariance) {
  // Rotating every contact (position, normal and tangent frame) about the reference point maps
  // each wrench w = [f; τ] to blockdiag(R, R) w, an isometry of wrench space: ε is unchanged.
  std::mt19937 rng{kSeed + 1};
  std::normal_distribution<double> g(0.0, 1.0);
  int closed = 0;
  for (int t = 0; t < 20; ++t) {
    const auto W = wrenches(sphere_grasp(3 + t % 4, rng), 0.5, graspkit::ContactType::kHardFinger);
    const Eigen::Quaterniond q(g(rng), g(rng), g(rng), g(rng));
    const Eigen::Matrix3d R = q.normalized().toRotationMatrix();
    graspkit::Matrix6X<double> RW(6, W.cols());
    RW.topRows<3>() = R * W.topRows<3>();
    RW.bottomRows<3>() = R * W.bottomRows<3>();
    const auto a = graspkit::ferrari_canny(W);
    const auto b = graspkit::ferrari_canny(RW);
    EXPECT_EQ(a.status, b.status) << "trial " << t;
    EXPECT_NEAR(a.epsilon, b.epsilon, 1e-10 * std::max(1.0, a.epsilon)) << "trial " << t;
    EXPECT_NEAR(a.distance_outside, b.distance_outside, 1e-10);
    closed += a.force_closure ? 1 : 0;
  }
  EXPECT_GT(closed, 3);
}

TEST(QualityProperties, RotatingTheContactsOfASphereGrasp) {
  // Physical rotation through contact_wrenches (positions and normals): the tangent frames
  // follow their own rule, so only the verdict (not ε to the last digit) is compared, and ε
  // within the cone-approximation effect. With m = 64 edges the polygonal cone ≈ the circular
  // cone, which is rotation invariant.
  std::mt19937 rng{kSeed + 2};
  std::normal_distribution<double> g(0.0, 1.0);
  graspkit::ContactModel<double> model;
  model.num_edges = 64;
  model.friction = 0.5;
  graspkit::TorqueOptions<double> torque;
  torque.torque_scale = 0.05;
  for (int t = 0; t < 5; ++t) {
    Grasp gr = sphere_grasp(3, rng);
    const Eigen::Quaterniond q(g(rng), g(rng), g(rng), g(rng));
    const Eigen::Matrix3d R = q.normalized().toRotationMatrix();
    const auto a = graspkit::ferrari_canny(graspkit::contact_wrenches(gr.p, gr.n, model, torque));
    const Eigen::Matrix3Xd rp = R * gr.p;
    const Eigen::Matrix3Xd rn = R * gr.n;
    const auto b = graspkit::ferrari_canny(graspkit::contact_wrenches(rp, rn, model, torque));
    if (a.epsilon > 1e-3 || b.epsilon > 1e-3) {
      EXPECT_EQ(a.force_closure, b.force_closure) << "trial " << t;
    }
    EXPECT_NEAR(a.epsilon, b.epsilon, 0.01 * std::max(a.epsilon, 1e-3)) << "trial " << t;
  }
}

TEST(QualityProperties, MonotonicInFrictionAndContacts) {
  std::mt19937 rng{kSeed + 3};
  for (int t = 0; t < 12; ++t) {
    const Grasp g = sphere_grasp(4, rng);
    for (auto type : {graspkit::ContactType::kHardFinger, graspkit::ContactType::kSoftFinger}) {
      double prev_eps = 0;
      double prev_dist = 1e300;
      for (double mu : {0.1, 0.2, 0.4, 0.7, 1.0}) {
        const auto r = graspkit::ferrari_canny(wrenches(g, mu, type));
        EXPECT_GE(r.epsilon, prev_eps - 1e-12) << "trial " << t << " mu " << mu;
        EXPECT_LE(r.distance_outside, prev_dist + 1e-12) << "trial " << t << " mu " << mu;
        prev_eps = r.epsilon;
        prev_dist = r.distance_outside;
      }
    }
    // Adding contacts one by one: the GWS grows.
    const Grasp big = sphere_grasp(6, rng);
    double prev_eps = 0;
    double prev_dist = 1e300;
    for (int k = 1; k <= 6; ++k) {
      const Grasp sub{big.p.leftCols(k), big.n.leftCols(k)};
      const auto r =
          graspkit::ferrari_canny(wrenches(sub, 0.5, graspkit::ContactType::kHardFinger));
      EXPECT_GE(r.epsilon, prev_eps - 1e-12) << "trial " << t << " k " << k;
      EXPECT_LE(r.distance_outside, prev_dist + 1e-12) << "trial " << t << " k " << k;
      prev_eps = r.epsilon;
      prev_dist = r.distance_outside;
    }
  }
}

TEST(QualityProperties, Homogeneity) {
  std::mt19937 rng{kSeed + 4};
  for (int t = 0; t < 10; ++t) {
    const auto W = wrenches(sphere_grasp(4, rng), 0.6, graspkit::ContactType::kSoftFinger);
    const auto a = graspkit::ferrari_canny(W);
    for (double s : {1e-3, 0.5, 3.7, 1e4}) {
      const graspkit::Matrix6X<double> sW = s * W;
      const auto b = graspkit::ferrari_canny(sW);
      EXPECT_EQ(a.status, b.status) << "s " << s;
      EXPECT_NEAR(b.epsilon, s * a.epsilon, 1e-11 * s * std::max(a.epsilon, 1.0)) << "s " << s;
      EXPECT_NEAR(b.distance_outside, s * a.distance_outside, 1e-11 * s) << "s " << s;
      EXPECT_NEAR(b.tolerance, s * a.tolerance, 1e-12 * s * a.tolerance);
    }
  }
}

TEST(QualityProperties, AlgorithmsAndScalarsAgree) {
  std::mt19937 rng{kSeed + 5};
  for (int t = 0; t < 40; ++t) {
    const auto tg = graspkit::test::random_grasp(rng);
    const auto& W = tg.wrenches;
    graspkit::QualityOptions<double> full;
    full.algorithm = graspkit::QualityAlgorithm::kFullHull;
    graspkit::QualityOptions<double> expansion;
    expansion.algorithm = graspkit::QualityAlgorithm::kExpansion;
    const auto a = graspkit::ferrari_canny(W, full);
    const auto b = graspkit::ferrari_canny(W, expansion);
    const auto c = graspkit::ferrari_canny(W);
    EXPECT_EQ(a.status, b.status) << tg.description;
    EXPECT_EQ(a.status, c.status) << tg.description;
    EXPECT_NEAR(a.epsilon, b.epsilon, 1e-12 * std::max(1.0, a.epsilon)) << tg.description;
    EXPECT_NEAR(a.distance_outside, b.distance_outside, 1e-12) << tg.description;
    EXPECT_EQ(graspkit::is_force_closure(W, full), a.force_closure);
    EXPECT_EQ(graspkit::is_force_closure(W, expansion), a.force_closure);
    EXPECT_EQ(graspkit::is_force_closure(W), a.force_closure);
  }
}

// float input (rounded to float, evaluated in double) must give the double verdict and ε to
// float precision (ε is 1-Lipschitz in the data). The default path is the origin query, whose ε
// bounds are proven, so this holds although the full hull of float-rounded grasp sets can still
// be invalid (bug B5 in docs/known_hull_bugs.md).
TEST(QualityProperties, FloatInputMatchesDouble) {
  std::mt19937 rng{kSeed + 5};
  for (int t = 0; t < 40; ++t) {
    const auto tg = graspkit::test::random_grasp(rng);
    const auto& W = tg.wrenches;
    const auto a = graspkit::ferrari_canny(W);
    const graspkit::Matrix6X<float> Wf = W.cast<float>();
    const auto f = graspkit::ferrari_canny(Wf);
    if (a.status == graspkit::QualityStatus::kForceClosure &&
        a.epsilon > 1e-4 * a.tolerance / 1e-9) {
      EXPECT_TRUE(f.force_closure) << tg.description;
      EXPECT_NEAR(static_cast<double>(f.epsilon), a.epsilon, 1e-5 * (1.0 + a.epsilon))
          << tg.description;
    }
    if (a.status == graspkit::QualityStatus::kOriginOutside &&
        a.distance_outside > 1e-4 * a.tolerance / 1e-9) {
      EXPECT_EQ(f.status, graspkit::QualityStatus::kOriginOutside) << tg.description;
      EXPECT_NEAR(static_cast<double>(f.distance_outside), a.distance_outside,
                  1e-5 * (1.0 + a.distance_outside));
    }
  }
}

}  // namespace
