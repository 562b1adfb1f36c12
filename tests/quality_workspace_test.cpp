// QualityWorkspace: the same results as the free functions, bit for bit, whatever was evaluated
// before in the same workspace (larger and smaller sets, failed, flat and too small ones, float
// and double, every algorithm); bad input with its message. Its heap use is tested in
// workspace_alloc_test.cpp.
#include "graspkit/quality/quality_workspace.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "graspkit/mechanics/contact_wrenches.hpp"
#include "graspkit/mechanics/wrench_space.hpp"
#include "graspkit/quality/ferrari_canny.hpp"
#include "graspkit/quality/force_closure.hpp"
#include "support/expect_invalid.hpp"
#include "support/point_sets.hpp"
#include "support/quality_compare.hpp"

namespace {

using graspkit::test::expect_invalid;
using graspkit::test::same_bits;
constexpr unsigned kSeed = 20261221;

// Random grasps of every size the generator makes, interleaved with the awkward ones: the
// rank-5 two-hard-finger set, too few wrenches, a set with the origin far outside, duplicates.
std::vector<graspkit::Matrix6X<double>> mixed_sets() {
  std::mt19937 rng{kSeed};
  std::vector<graspkit::Matrix6X<double>> out;
  for (int i = 0; i < 24; ++i) {
    out.push_back(graspkit::test::random_grasp(rng).wrenches);
    if (i % 6 == 1) out.push_back(graspkit::test::two_hard_finger_rank5(0.3 + 0.05 * i, 4 + i));
    if (i % 6 == 3) out.push_back(out.front().leftCols(5));
    if (i % 6 == 5) {
      graspkit::Matrix6X<double> shifted = out.back();
      shifted.row(0).array() += 10.0;  // every force has f_x > 0: the origin is outside
      out.push_back(shifted);
      graspkit::Matrix6X<double> twice(6, 2 * out.front().cols());
      twice << out.front(), out.front();
      out.push_back(twice);
    }
  }
  out.push_back(graspkit::test::dexnet_two_soft_fingers());
  return out;
}

const graspkit::QualityAlgorithm kAlgorithms[] = {graspkit::QualityAlgorithm::kAuto,
                                                  graspkit::QualityAlgorithm::kFullHull,
                                                  graspkit::QualityAlgorithm::kExpansion};

TEST(QualityWorkspace, MatchesTheFreeFunctionsBitForBit) {
  const auto sets = mixed_sets();
  graspkit::QualityWorkspace<> ws;  // one workspace for every set, algorithm and pass
  int closure = 0;
  int outside = 0;
  int flat = 0;
  for (int pass = 0; pass < 2; ++pass) {
    for (std::size_t i = 0; i < sets.size(); ++i) {
      for (auto alg : kAlgorithms) {
        graspkit::QualityOptions<double> o;
        o.algorithm = alg;
        const std::string what =
            "set " + std::to_string(i) + " algorithm " + std::to_string(static_cast<int>(alg));
        const auto expected = graspkit::ferrari_canny(sets[i], o);
        EXPECT_TRUE(same_bits(ws.ferrari_canny(sets[i], o), expected)) << what;
        EXPECT_EQ(ws.is_force_closure(sets[i], o), graspkit::is_force_closure(sets[i], o)) << what;
        if (pass == 0 && alg == graspkit::QualityAlgorithm::kFullHull) {
          closure += expected.force_closure;
          outside += expected.status == graspkit::QualityStatus::kOriginOutside;
          flat += expected.status == graspkit::QualityStatus::kLowerDimensional ||
                  expected.status == graspkit::QualityStatus::kTooFewWrenches;
        }
      }
    }
  }
  // The sample covers every outcome.
  EXPECT_GT(closure, 3);
  EXPECT_GT(outside, 3);
  EXPECT_GT(flat, 3);
}

TEST(QualityWorkspace, FloatInputMatchesTheFreeFunctions) {
  const auto sets = mixed_sets();
  graspkit::QualityWorkspace<6> ws;
  for (std::size_t i = 0; i < sets.size(); ++i) {
    const graspkit::Matrix6X<float> wf = sets[i].cast<float>();
    EXPECT_TRUE(same_bits(ws.ferrari_canny(wf), graspkit::ferrari_canny(wf))) << "set " << i;
    EXPECT_EQ(ws.is_force_closure(wf), graspkit::is_force_closure(wf)) << "set " << i;
  }
}

TEST(QualityWorkspace, DynamicAndReducedRowCounts) {
  const auto sets = mixed_sets();
  graspkit::QualityWorkspace<Eigen::Dynamic> dyn;
  graspkit::QualityWorkspace<3> planar;  // (f_x, f_y, τ_z)-like 3-row wrenches
  for (std::size_t i = 0; i < sets.size(); ++i) {
    const Eigen::MatrixXd w6 = sets[i];
    const Eigen::MatrixXd w4 = sets[i].topRows(4);
    const Eigen::Matrix<double, 3, Eigen::Dynamic> w3 = sets[i].topRows(3);
    EXPECT_TRUE(same_bits(dyn.ferrari_canny(w6), graspkit::ferrari_canny(w6))) << i;
    EXPECT_TRUE(same_bits(dyn.ferrari_canny(w4), graspkit::ferrari_canny(w4))) << i;
    EXPECT_TRUE(same_bits(planar.ferrari_canny(w3), graspkit::ferrari_canny(w3))) << i;
    EXPECT_EQ(planar.is_force_closure(w3), graspkit::is_force_closure(w3)) << i;
  }
}

TEST(QualityWorkspace, WrenchSpaceOverloads) {
  std::mt19937 rng{kSeed + 1};
  graspkit::QualityWorkspace<> ws;
  graspkit::ContactModel<double> model;
  model.num_edges = 6;
  graspkit::TorqueOptions<double> torque;
  torque.torque_scale = 0.05;
  for (int k : {2, 3, 4}) {
    const auto cs = graspkit::test::sphere_contacts(k, rng, 0.05);
    Eigen::Matrix3Xd p(3, k);
    Eigen::Matrix3Xd n(3, k);
    for (int i = 0; i < k; ++i) {
      p.col(i) = cs[static_cast<std::size_t>(i)].position;
      n.col(i) = cs[static_cast<std::size_t>(i)].normal;
    }
    const auto l1 = graspkit::l1_wrench_space(p, n, model, torque);
    const auto linf = graspkit::linf_wrench_space(p, n, model, torque);
    EXPECT_TRUE(same_bits(ws.ferrari_canny(l1), graspkit::ferrari_canny(l1))) << k;
    EXPECT_TRUE(same_bits(ws.ferrari_canny(linf), graspkit::ferrari_canny(linf))) << k;
    EXPECT_EQ(ws.is_force_closure(l1), graspkit::is_force_closure(l1)) << k;
    EXPECT_EQ(ws.is_force_closure(linf), graspkit::is_force_closure(linf)) << k;
  }
}

TEST(QualityWorkspace, BadInputNamesTheValue) {
  graspkit::QualityWorkspace<6> ws;
  const Eigen::MatrixXd five = Eigen::MatrixXd::Random(5, 12);
  expect_invalid([&] { (void)ws.ferrari_canny(five); },
                 "graspkit::QualityWorkspace::ferrari_canny: W must have Dim = 6 rows (one wrench "
                 "per column), got 5 rows");
  expect_invalid([&] { (void)ws.is_force_closure(five); },
                 "graspkit::QualityWorkspace::is_force_closure: W must have Dim = 6 rows");
  graspkit::Matrix6X<double> w = graspkit::test::dexnet_two_soft_fingers();
  w(2, 7) = std::numeric_limits<double>::quiet_NaN();
  expect_invalid([&] { (void)ws.ferrari_canny(w); },
                 "graspkit::QualityWorkspace::ferrari_canny: W has a non-finite entry at (2, 7)");
  expect_invalid([&] { (void)ws.ferrari_canny(graspkit::Matrix6X<double>(6, 0)); },
                 "graspkit::QualityWorkspace::ferrari_canny: W is empty");
  graspkit::QualityOptions<double> bad;
  bad.relative_tolerance = -1;
  expect_invalid([&] { (void)ws.is_force_closure(graspkit::test::dexnet_two_soft_fingers(), bad); },
                 "options.relative_tolerance must be finite and >= 0, got -1");
  graspkit::QualityWorkspace<Eigen::Dynamic> dyn;
  expect_invalid([&] { (void)dyn.ferrari_canny(Eigen::MatrixXd::Random(7, 20)); },
                 "graspkit::QualityWorkspace::ferrari_canny: W must have 2 to 6 rows");
  // A failed call leaves the workspace usable.
  const auto ok = graspkit::test::dexnet_two_soft_fingers();
  EXPECT_TRUE(same_bits(ws.ferrari_canny(ok), graspkit::ferrari_canny(ok)));
}

}  // namespace
