// Differential tests of graspkit::quickhull against Qhull, double precision, 4-D and 5-D (Qhull
// uses Qx exact pre-merges from 5-D up). See quickhull_qhull_test.cpp.

#include <gtest/gtest.h>

#include "support/quickhull_diff.hpp"

namespace graspkit {
namespace test {
namespace {

constexpr unsigned kSeed = 4712;

TEST(QuickhullVsQhull, Random4D) { differential_random_sets<4>(4, {5, 12, 100, 300}, kSeed); }
TEST(QuickhullVsQhull, Random5D) { differential_random_sets<5>(5, {6, 15, 80, 150}, kSeed); }
TEST(QuickhullVsQhull, Coplanar4D) { differential_coplanar_sets<4>(4, kSeed); }
TEST(QuickhullVsQhull, Coplanar5D) { differential_coplanar_sets<5>(5, kSeed); }

}  // namespace
}  // namespace test
}  // namespace graspkit
