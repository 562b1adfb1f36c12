// The default (kAuto) path of ferrari_canny / is_force_closure — the origin query of
// geometry/origin_query.hpp — against the full hull (kFullHull) and Qhull: ε within 1e-9
// relative, identical verdicts and statuses, on seeded random grasps and near-degenerate sets
// (rank 5, float-rounded, duplicated columns, tiny and huge scales, permuted columns).

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include "graspkit/quality/ferrari_canny.hpp"
#include "graspkit/quality/force_closure.hpp"
#include "support/point_sets.hpp"
#include "support/qhull_oracle.hpp"

namespace {

using graspkit::QualityAlgorithm;
using graspkit::QualityStatus;
using Wrenches = Eigen::Matrix<double, 6, Eigen::Dynamic>;

constexpr unsigned kSeed = 424242;
#if defined(__SANITIZE_ADDRESS__)
constexpr int kGrasps = 20;  // the full hulls of 8 contacts are slow under ASan
#else
constexpr int kGrasps = 70;
#endif

graspkit::FerrariCannyResultd run(const Wrenches& W, QualityAlgorithm alg) {
  graspkit::QualityOptions<double> o;
  o.algorithm = alg;
  return graspkit::ferrari_canny(W, o);
}

/// kAuto against kFullHull and Qhull on one wrench set; returns true for a force-closure set.
bool expect_fast_path_agrees(const Wrenches& W, const std::string& what) {
  const auto fast = graspkit::ferrari_canny(W);  // default options: kAuto
  const auto full = run(W, QualityAlgorithm::kFullHull);
  const bool verdict = graspkit::is_force_closure(W);
  EXPECT_EQ(fast.status, full.status)
      << what << ": " << to_string(fast.status) << " vs " << to_string(full.status);
  EXPECT_EQ(fast.force_closure, full.force_closure) << what;
  EXPECT_EQ(verdict, full.force_closure) << what;
  EXPECT_EQ(fast.tolerance, full.tolerance) << what;
  const auto q = graspkit::test::qhull_hull(W);
  if (q.ok()) {
    EXPECT_EQ(fast.force_closure, q.origin_margin() > fast.tolerance)
        << what << " Qhull margin " << q.origin_margin();
  } else {
    EXPECT_EQ(fast.status, QualityStatus::kLowerDimensional) << what << "\n" << q.message;
  }
  if (fast.force_closure) {
    EXPECT_NEAR(fast.epsilon, full.epsilon, 1e-9 * full.epsilon) << what;
    if (q.ok()) {
      EXPECT_NEAR(fast.epsilon, q.origin_margin(), 1e-9 * fast.epsilon) << what;
    }
    EXPECT_EQ(fast.signed_margin, fast.epsilon) << what;
    EXPECT_EQ(fast.distance_outside, 0.0) << what;
    EXPECT_EQ(fast.affine_rank, 6) << what;
  } else {
    EXPECT_EQ(fast.epsilon, 0.0) << what;
    EXPECT_NEAR(fast.distance_outside, full.distance_outside,
                1e-9 * std::max(1.0, full.distance_outside))
        << what;
  }
  return fast.force_closure;
}

TEST(QualityFastPath, RandomGraspsAgreeWithFullHullAndQhull) {
  std::mt19937 rng{kSeed};
  int closure = 0, expansion = 0;
  for (int t = 0; t < kGrasps; ++t) {
    const auto g = graspkit::test::random_grasp(rng);
    const std::string what =
        "seed " + std::to_string(kSeed) + " grasp " + std::to_string(t) + " " + g.description;
    if (expect_fast_path_agrees(g.wrenches, what)) {
      ++closure;
      // the fast path answered without the full hull
      const auto r = graspkit::ferrari_canny(g.wrenches);
      expansion += r.algorithm == QualityAlgorithm::kExpansion && r.num_facets == 0 ? 1 : 0;
    }
  }
  EXPECT_GT(closure, kGrasps / 5);  // both verdicts exercised
  EXPECT_EQ(expansion, closure);
}

TEST(QualityFastPath, NamedGraspSets) {
  expect_fast_path_agrees(graspkit::test::dexnet_two_soft_fingers(), "dexnet 2 soft");
  EXPECT_NEAR(graspkit::ferrari_canny(graspkit::test::dexnet_two_soft_fingers()).epsilon,
              0.0390986298, 1e-10);  // Dex-Net's published case (peers.md)
  for (int k = 3; k <= 6; ++k) {
    expect_fast_path_agrees(graspkit::test::equator_grasp(k), "equator " + std::to_string(k));
  }
  std::mt19937 rng{kSeed + 1};
  graspkit::test::TestWrenchParams p;
  p.torque_length = 0.05;
  for (int k = 3; k <= 5; ++k) {
    const auto W = graspkit::test::grasp_wrench_set(graspkit::test::sphere_contacts(k, rng), p);
    expect_fast_path_agrees(W, "sphere contacts " + std::to_string(k));
  }
}

TEST(QualityFastPath, RankFiveTwoHardFingers) {
  for (const Wrenches& W :
       {Wrenches(graspkit::test::two_hard_finger_rank5()),
        Wrenches(graspkit::test::two_hard_finger_rank5(0.8, 16).cast<float>().cast<double>())}) {
    const auto r = graspkit::ferrari_canny(W);
    EXPECT_EQ(r.status, QualityStatus::kLowerDimensional);
    EXPECT_EQ(r.affine_rank, 5);
    EXPECT_FALSE(r.force_closure);
    EXPECT_EQ(r.epsilon, 0.0);
    EXPECT_FALSE(graspkit::is_force_closure(W));
    expect_fast_path_agrees(W, "two hard fingers");
  }
}

// Rounded to float, the exactly coplanar cone edges become slivers: the case on which the
// previous origin query never terminated, and on which the full hull can fail (known hull bug
// B5). The fast path must terminate and agree with Qhull on the same rounded values.
TEST(QualityFastPath, FloatRoundedSetsAgreeWithQhull) {
  std::mt19937 rng{kSeed + 2};
  std::vector<Wrenches> sets{
      graspkit::test::dexnet_two_soft_fingers().cast<float>().cast<double>()};
  for (int t = 0; t < 30; ++t)
    sets.push_back(graspkit::test::random_grasp(rng).wrenches.cast<float>().cast<double>());
  int closure = 0;
  for (std::size_t i = 0; i < sets.size(); ++i) {
    const Wrenches& W = sets[i];
    const std::string what = "float-rounded set " + std::to_string(i);
    const auto r = graspkit::ferrari_canny(W);
    EXPECT_EQ(graspkit::is_force_closure(W), r.force_closure) << what;
    const auto q = graspkit::test::qhull_hull(W);
    if (!q.ok()) {
      EXPECT_EQ(r.status, QualityStatus::kLowerDimensional) << what;
      continue;
    }
    const double m = q.origin_margin();
    EXPECT_EQ(r.force_closure, m > r.tolerance) << what << " Qhull margin " << m;
    if (r.force_closure) {
      ++closure;
      // relative 1e-9, plus the rounding level of both hulls for ε barely above the tolerance
      const double scale = W.cwiseAbs().maxCoeff();
      EXPECT_NEAR(r.epsilon, m, 1e-9 * m + 1e-15 * scale) << what;
    }
    // the float API (default tolerance 1e-5) computes in double on the same values
    const Eigen::Matrix<float, 6, Eigen::Dynamic> Wf = W.cast<float>();
    const auto rf = graspkit::ferrari_canny(Wf);
    EXPECT_EQ(graspkit::is_force_closure(Wf), rf.force_closure) << what;
    EXPECT_EQ(rf.force_closure, m > rf.tolerance) << what << " Qhull margin " << m;
  }
  EXPECT_GT(closure, 5);
  const auto dex = graspkit::ferrari_canny(sets[0]);
  EXPECT_TRUE(dex.force_closure);
  EXPECT_NEAR(dex.epsilon, 0.0390986309, 1e-9);
}

TEST(QualityFastPath, DuplicatedColumnsAndPermutations) {
  std::mt19937 rng{kSeed + 3};
  for (int t = 0; t < 12; ++t) {
    const auto g = graspkit::test::random_grasp(rng);
    const Eigen::MatrixXd base = g.wrenches;
    const Wrenches dup = graspkit::test::with_duplicates(base, 10, rng);
    std::vector<int> perm(static_cast<std::size_t>(base.cols()));
    std::iota(perm.begin(), perm.end(), 0);
    std::shuffle(perm.begin(), perm.end(), rng);
    Wrenches shuffled(6, base.cols());
    for (std::size_t j = 0; j < perm.size(); ++j)
      shuffled.col(static_cast<Eigen::Index>(j)) = base.col(perm[j]);
    const auto a = graspkit::ferrari_canny(Wrenches(base));
    for (const Wrenches& W : {dup, shuffled}) {
      const auto b = graspkit::ferrari_canny(W);
      EXPECT_EQ(a.status, b.status) << g.description;
      EXPECT_NEAR(a.epsilon, b.epsilon, 1e-9 * a.epsilon) << g.description;
      EXPECT_EQ(graspkit::is_force_closure(W), a.force_closure) << g.description;
    }
  }
}

TEST(QualityFastPath, TinyAndHugeScales) {
  std::mt19937 rng{kSeed + 4};
  int closure = 0;
  for (int t = 0; t < 12; ++t) {
    const auto g = graspkit::test::random_grasp(rng);
    const auto a = graspkit::ferrari_canny(g.wrenches);
    closure += a.force_closure ? 1 : 0;
    for (const double s : {1e-9, 1e-4, 1e5, 1e12}) {
      const Wrenches W = s * g.wrenches;
      const auto b = graspkit::ferrari_canny(W);
      EXPECT_EQ(a.status, b.status) << g.description << " scale " << s;
      EXPECT_NEAR(b.epsilon, s * a.epsilon, 1e-9 * s * a.epsilon) << g.description << " " << s;
      EXPECT_EQ(graspkit::is_force_closure(W), a.force_closure) << g.description << " " << s;
      if (a.force_closure) expect_fast_path_agrees(W, g.description + " scaled");
    }
  }
  EXPECT_GT(closure, 0);
}

TEST(QualityFastPath, ExpansionIsTheAutoPath) {
  const Wrenches W = graspkit::test::dexnet_two_soft_fingers();
  const auto a = graspkit::ferrari_canny(W);
  const auto e = run(W, QualityAlgorithm::kExpansion);
  EXPECT_EQ(a.epsilon, e.epsilon);
  EXPECT_EQ(a.algorithm, QualityAlgorithm::kExpansion);
  EXPECT_EQ(a.num_facets, 0);
  const auto f = run(W, QualityAlgorithm::kFullHull);
  EXPECT_EQ(f.algorithm, QualityAlgorithm::kFullHull);
  EXPECT_GT(f.num_facets, 0);
}

}  // namespace
