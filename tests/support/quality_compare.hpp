#pragma once

/// @file
/// Bit-for-bit comparison of two FerrariCannyResult values, for the tests that require the
/// same answer from two ways of evaluating a grasp (batch vs single call, QualityWorkspace vs
/// the free functions).

#include <cstring>

#include "graspkit/quality/ferrari_canny.hpp"

namespace graspkit {
namespace test {

/// True if every field of a and b is equal, floating-point fields bit for bit.
template <typename Scalar>
bool same_bits(const FerrariCannyResult<Scalar>& a, const FerrariCannyResult<Scalar>& b) {
  return a.status == b.status && a.force_closure == b.force_closure &&
         std::memcmp(&a.epsilon, &b.epsilon, sizeof(Scalar)) == 0 &&
         std::memcmp(&a.signed_margin, &b.signed_margin, sizeof(Scalar)) == 0 &&
         std::memcmp(&a.distance_outside, &b.distance_outside, sizeof(Scalar)) == 0 &&
         std::memcmp(&a.tolerance, &b.tolerance, sizeof(Scalar)) == 0 &&
         a.num_facets == b.num_facets && a.affine_rank == b.affine_rank &&
         a.algorithm == b.algorithm;
}

}  // namespace test
}  // namespace graspkit
