#pragma once

/// @file
/// Numerical constants shared by graspkit headers.

namespace graspkit {
namespace detail {

/// π in double precision (EIGEN_PI is a long double).
inline constexpr double kPi = 3.14159265358979323846;

}  // namespace detail
}  // namespace graspkit
