#include <limits>
#include <stdexcept>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Core>

#include "graspkit/core/error.hpp"

namespace {

using ::testing::HasSubstr;

TEST(CoreError, RequireThrowsWithFunctionAndValue) {
  try {
    graspkit::detail::require(false, "graspkit::f", "mu must be >= 0, got ", -0.5);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("graspkit::f: mu must be >= 0, got -0.5"));
  }
  EXPECT_NO_THROW(graspkit::detail::require(true, "graspkit::f", "unused"));
}

TEST(CoreError, RequireFiniteNamesTheEntry) {
  Eigen::Matrix3d m = Eigen::Matrix3d::Identity();
  EXPECT_NO_THROW(graspkit::detail::require_finite(m, "graspkit::g", "points"));
  m(2, 1) = std::numeric_limits<double>::quiet_NaN();
  try {
    graspkit::detail::require_finite(m, "graspkit::g", "points");
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("graspkit::g: points has a non-finite entry at (2, 1) = nan"));
  }
}

}  // namespace
