// Differential tests of graspkit::quickhull against Qhull, double precision, 6-D (the wrench
// space) and Eigen::Dynamic dimension 2..6. See quickhull_qhull_test.cpp.

#include <gtest/gtest.h>

#include "support/quickhull_diff.hpp"

namespace graspkit {
namespace test {
namespace {

constexpr unsigned kSeed = 4713;

TEST(QuickhullVsQhull, Random6D) { differential_random_sets<6>(6, {7, 16, 32, 64, 100}, kSeed); }
// Was bug B1 (a true facet split into coplanar fold fragments, volume 64.10 instead of 64).
TEST(QuickhullVsQhull, Coplanar6D) { differential_coplanar_sets<6>(6, kSeed); }
TEST(QuickhullVsQhull, RandomDynamicDim) {
  for (int d = 2; d <= 6; ++d) {
    differential_random_sets<Eigen::Dynamic>(d, {d + 1, 30}, kSeed + static_cast<unsigned>(d));
  }
}
TEST(QuickhullVsQhull, CoplanarDynamicDim) {
  for (int d = 2; d <= 6; ++d) differential_coplanar_sets<Eigen::Dynamic>(d, kSeed);
}

}  // namespace
}  // namespace test
}  // namespace graspkit
