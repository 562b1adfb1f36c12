#pragma once

#include <cmath>
#include <type_traits>

#include "graspkit/core/constants.hpp"

/// @file
/// Internals shared by the graspkit image headers (no public API).

namespace graspkit {
namespace detail {

/// C++20 std::type_identity: blocks template argument deduction through Eigen::Ref parameters,
/// so the scalar is deduced from another argument and Eigen::Map / Matrix arguments convert.
template <typename T>
struct TypeIdentity {
  using type = T;
};
template <typename T>
using type_identity_t = typename TypeIdentity<T>::type;

/// A depth value is missing when it is 0 or not finite (NaN; ±inf is treated the same way).
template <typename Scalar>
[[nodiscard]] inline bool depth_missing(Scalar z) noexcept {
  if constexpr (std::is_floating_point_v<Scalar>) {
    return z == 0 || !std::isfinite(z);
  } else {
    return z == 0;
  }
}

}  // namespace detail
}  // namespace graspkit
