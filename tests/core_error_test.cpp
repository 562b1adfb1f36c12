#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <limits>
#include <stdexcept>
#include <string>

#include "graspkit/core/error.hpp"
#include "support/expect_invalid.hpp"

namespace {

using ::testing::HasSubstr;

TEST(CoreError, RequireThrowsWithFunctionAndValue) {
  graspkit::test::expect_invalid(
      [] { graspkit::detail::require(false, "graspkit::f", "mu must be >= 0, got ", -0.5); },
      "graspkit::f: mu must be >= 0, got -0.5");
  EXPECT_NO_THROW(graspkit::detail::require(true, "graspkit::f", "unused"));
}

TEST(CoreError, RequireFiniteNamesTheEntry) {
  Eigen::Matrix3d m = Eigen::Matrix3d::Identity();
  EXPECT_NO_THROW(graspkit::detail::require_finite(m, "graspkit::g", "points"));
  m(2, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT(graspkit::test::invalid_argument_message(
                  [&] { graspkit::detail::require_finite(m, "graspkit::g", "points"); }),
              HasSubstr("graspkit::g: points has a non-finite entry at (2, 1) = nan"));
}

}  // namespace
