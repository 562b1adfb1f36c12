// Differential tests of graspkit::quickhull against Qhull on 6-D random grasp wrench sets, part 2
// (grasps #20..#39 of the seeded stream; #0..#19 and the named sets are in
// quickhull_qhull_grasp_test.cpp). Split so that each file stays within the CI time budget.

#include <gtest/gtest.h>

#include "support/quickhull_diff.hpp"

namespace graspkit {
namespace test {
namespace {

// Was bugs B2, B3, B6 (coplanar pieces left unmerged, folded patches counted twice in the volume).
TEST(QuickhullVsQhullGrasp, RandomGraspsDoublePart2) {
  random_grasps_vs_qhull(kRandomGraspSeed, 20, 40);
}

}  // namespace
}  // namespace test
}  // namespace graspkit
