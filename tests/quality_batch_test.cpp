// Batch API: input order, bit-identical results for 1, 2 and 4 threads, errors with the index.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <limits>
#include <random>
#include <vector>

#include "graspkit/quality/batch.hpp"
#include "graspkit/quality/force_closure.hpp"
#include "support/expect_invalid.hpp"
#include "support/point_sets.hpp"
#include "support/quality_compare.hpp"

namespace {

using graspkit::test::invalid_argument_message;
using graspkit::test::same_bits;
using ::testing::HasSubstr;
constexpr unsigned kSeed = 5150;

std::vector<graspkit::Matrix6X<double>> grasps(int count) {
  std::mt19937 rng{kSeed};
  std::vector<graspkit::Matrix6X<double>> out;
  for (int i = 0; i < count; ++i) {
    auto g = graspkit::test::random_grasp(rng);
    // Keep the sets small so the test stays fast.
    while (g.wrenches.cols() > 60) g = graspkit::test::random_grasp(rng);
    out.push_back(g.wrenches);
  }
  return out;
}

TEST(QualityBatch, IdenticalForAnyThreadCountAndInInputOrder) {
  const auto sets = grasps(40);
  graspkit::BatchOptions b1;
  b1.num_threads = 1;
  const auto r1 = graspkit::ferrari_canny_batch(sets, {}, b1);
  ASSERT_EQ(r1.size(), sets.size());
  for (std::size_t i = 0; i < sets.size(); ++i) {
    EXPECT_TRUE(same_bits(r1[i], graspkit::ferrari_canny(sets[i]))) << "grasp " << i;
  }
  for (int threads : {2, 4, 0}) {
    graspkit::BatchOptions b;
    b.num_threads = threads;
    const auto r = graspkit::ferrari_canny_batch(sets, {}, b);
    ASSERT_EQ(r.size(), sets.size());
    for (std::size_t i = 0; i < sets.size(); ++i) {
      EXPECT_TRUE(same_bits(r[i], r1[i])) << "threads " << threads << " grasp " << i;
    }
    const auto v = graspkit::is_force_closure_batch(sets, {}, b);
    ASSERT_EQ(v.size(), sets.size());
    for (std::size_t i = 0; i < sets.size(); ++i) {
      EXPECT_EQ(v[i], graspkit::is_force_closure(sets[i])) << "grasp " << i;
    }
  }
  EXPECT_TRUE(graspkit::ferrari_canny_batch(std::vector<graspkit::Matrix6X<double>>{}).empty());
}

TEST(QualityBatch, ContactsAndModel) {
  std::mt19937 rng{kSeed + 1};
  std::vector<graspkit::GraspContacts<double>> gs;
  for (int i = 0; i < 24; ++i) {
    const int k = 2 + i % 4;
    const auto cs = graspkit::test::sphere_contacts(k, rng, 0.05);
    graspkit::GraspContacts<double> g{Eigen::Matrix3Xd(3, k), Eigen::Matrix3Xd(3, k)};
    for (int j = 0; j < k; ++j) {
      g.positions.col(j) = cs[static_cast<std::size_t>(j)].position;
      g.normals.col(j) = cs[static_cast<std::size_t>(j)].normal;
    }
    gs.push_back(g);
  }
  graspkit::ContactModel<double> model;
  model.type = graspkit::ContactType::kSoftFinger;
  graspkit::TorqueOptions<double> torque;
  torque.torque_scale = 0.05;
  graspkit::BatchOptions b1;
  b1.num_threads = 1;
  graspkit::BatchOptions b2;
  b2.num_threads = 2;
  const auto r1 = graspkit::ferrari_canny_batch(gs, model, torque, {}, b1);
  const auto r2 = graspkit::ferrari_canny_batch(gs, model, torque, {}, b2);
  ASSERT_EQ(r1.size(), gs.size());
  int closed = 0;
  for (std::size_t i = 0; i < gs.size(); ++i) {
    EXPECT_TRUE(same_bits(r1[i], r2[i])) << "grasp " << i;
    const auto W = graspkit::contact_wrenches(gs[i].positions, gs[i].normals, model, torque);
    EXPECT_TRUE(same_bits(r1[i], graspkit::ferrari_canny(W))) << "grasp " << i;
    closed += r1[i].force_closure ? 1 : 0;
  }
  EXPECT_GT(closed, 0);
}

TEST(QualityBatch, BadInputsNameTheGrasp) {
  auto sets = grasps(6);
  sets[4](2, 1) = std::numeric_limits<double>::quiet_NaN();
  graspkit::BatchOptions b;
  b.num_threads = 2;
  EXPECT_THAT(invalid_argument_message([&] { (void)graspkit::ferrari_canny_batch(sets, {}, b); }),
              HasSubstr("graspkit::ferrari_canny_batch: grasp 4: graspkit::ferrari_canny: W has "
                        "a non-finite entry at (2, 1)"));
  EXPECT_THAT(
      invalid_argument_message([&] { (void)graspkit::is_force_closure_batch(sets, {}, b); }),
      HasSubstr("graspkit::is_force_closure_batch: grasp 4:"));
  b.num_threads = -1;
  EXPECT_THAT(
      invalid_argument_message([&] { (void)graspkit::ferrari_canny_batch(grasps(2), {}, b); }),
      HasSubstr("graspkit::ferrari_canny_batch: options.num_threads must be >= 0, got -1"));
  std::vector<graspkit::GraspContacts<double>> gs(1);
  gs[0].positions = Eigen::Matrix3Xd::Zero(3, 2);
  gs[0].normals = Eigen::Matrix3Xd::Zero(3, 2);
  graspkit::ContactModel<double> model;
  EXPECT_THAT(invalid_argument_message([&] { (void)graspkit::ferrari_canny_batch(gs, model); }),
              HasSubstr("graspkit::ferrari_canny_batch: grasp 0: graspkit::contact_wrenches:"));
  model.friction = -1;
  EXPECT_THAT(invalid_argument_message([&] { (void)graspkit::ferrari_canny_batch(gs, model); }),
              HasSubstr("graspkit::ferrari_canny_batch: friction (mu) must be finite and >= 0"));
}

}  // namespace
