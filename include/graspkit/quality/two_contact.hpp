#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>

#include "graspkit/core/error.hpp"
#include "graspkit/geometry/detail/hull_input.hpp"

/// @file
/// Nguyen's two-contact force-closure test (V.-D. Nguyen, "Constructing force-closure grasps",
/// IJRR 7(3), 1988): two frictional contacts form a force-closure grasp iff the segment between
/// them lies inside both friction cones.

namespace graspkit {

/// Nguyen's two-contact test by cosines (never `acos`): with `d = (p2 − p1)/‖p2 − p1‖` and
/// `c = cos(atan μ) = 1/√(1 + μ²)`, returns
/// `n̂1·d > c  and  n̂2·(−d) > c`, where `n̂ = n/‖n‖`.
///
/// Normals point INTO the object (the direction of the finger's normal force), so the sign
/// matters: a contact whose inward normal points away from the other contact fails (unlike
/// Dex-Net's `abs()` form). The cones are open (strict inequality): a segment on a cone's
/// boundary has zero margin and is not force closure, consistent with `is_force_closure`; with
/// μ = 0 the test is therefore always false.
///
/// The test is exact for planar grasps and for soft-finger contacts in 3-D; for two hard
/// fingers in 3-D the grasp cannot resist torsion about the contact axis (its 6-D wrench set is
/// lower-dimensional, see `ferrari_canny`), so the test is the usual antipodal criterion.
/// Positions and normals of any magnitude are handled: far from unit size they are scaled by
/// a power of two first, which leaves the verdict unchanged (docs/quickhull.md, "Scale").
///
/// @param p1,p2 contact positions (2- or 3-vectors, same size; object frame, metres).
/// @param n1,n2 inward contact normals (same size as p1; need not be unit, must be non-zero).
/// @param mu Coulomb friction coefficient μ ≥ 0.
/// @return true iff the segment p1–p2 lies strictly inside both friction cones.
/// @throws std::invalid_argument if the vectors are not all 2- or all 3-vectors.
/// @throws std::invalid_argument if an entry or μ is not finite.
/// @throws std::invalid_argument if μ < 0.
/// @throws std::invalid_argument if a normal is zero.
/// @throws std::invalid_argument if the contacts coincide (‖p2 − p1‖ = 0 to round-off).
template <typename D1, typename D2, typename D3, typename D4>
[[nodiscard]] bool two_contact_force_closure(const Eigen::MatrixBase<D1>& p1,
                                             const Eigen::MatrixBase<D2>& n1,
                                             const Eigen::MatrixBase<D3>& p2,
                                             const Eigen::MatrixBase<D4>& n2,
                                             typename D1::Scalar mu) {
  using Scalar = typename D1::Scalar;
  static constexpr const char* kFn = "graspkit::two_contact_force_closure";
  const Eigen::Index dim = p1.size();
  detail::require((dim == 2 || dim == 3) && p1.cols() == 1, kFn,
                  "p1 must be a 2- or 3-vector, got ", p1.rows(), " x ", p1.cols());
  detail::require(n1.rows() == dim && n1.cols() == 1, kFn, "n1 must be a ", dim, "-vector, got ",
                  n1.rows(), " x ", n1.cols());
  detail::require(p2.rows() == dim && p2.cols() == 1, kFn, "p2 must be a ", dim, "-vector, got ",
                  p2.rows(), " x ", p2.cols());
  detail::require(n2.rows() == dim && n2.cols() == 1, kFn, "n2 must be a ", dim, "-vector, got ",
                  n2.rows(), " x ", n2.cols());
  detail::require_finite(p1, kFn, "p1");
  detail::require_finite(n1, kFn, "n1");
  detail::require_finite(p2, kFn, "p2");
  detail::require_finite(n2, kFn, "n2");
  detail::require(std::isfinite(mu), kFn, "mu must be finite, got ", mu);
  detail::require(mu >= 0, kFn, "mu must be >= 0, got ", mu);

  // Planar input is embedded in 3-D with a zero third coordinate.
  using Vec = Eigen::Matrix<Scalar, 3, 1>;
  Vec a = Vec::Zero(), b = Vec::Zero(), m1 = Vec::Zero(), m2 = Vec::Zero();
  for (Eigen::Index i = 0; i < dim; ++i) {
    a(i) = static_cast<Scalar>(p1(i));
    b(i) = static_cast<Scalar>(p2(i));
    m1(i) = static_cast<Scalar>(n1(i));
    m2(i) = static_cast<Scalar>(n2(i));
  }
  // Far from unit magnitude (docs/quickhull.md, "Scale"), the positions (together) and each
  // normal are scaled by a power of two first. That is exact, and the test below is homogeneous
  // in d and in each normal, so the verdict is unchanged, while no squared norm overflows or
  // underflows (which read contacts 1e200 m apart as coincident).
  const auto max_abs = [](const Vec& u) { return static_cast<double>(u.cwiseAbs().maxCoeff()); };
  const int position_exponent = detail::normalizing_exponent(std::max(max_abs(a), max_abs(b)));
  detail::scale_by_power_of_two(a.data(), 3, position_exponent);
  detail::scale_by_power_of_two(b.data(), 3, position_exponent);
  detail::scale_by_power_of_two(m1.data(), 3, detail::normalizing_exponent(max_abs(m1)));
  detail::scale_by_power_of_two(m2.data(), 3, detail::normalizing_exponent(max_abs(m2)));
  const Scalar n1_norm = m1.norm();
  const Scalar n2_norm = m2.norm();
  detail::require(n1_norm > 0, kFn, "n1 must be non-zero");
  detail::require(n2_norm > 0, kFn, "n2 must be non-zero");
  const Vec d = b - a;
  const Scalar len = d.norm();
  const Scalar scale = std::max(a.norm(), b.norm());
  detail::require(len > Scalar(4) * std::numeric_limits<Scalar>::epsilon() * scale && len > 0, kFn,
                  "contacts coincide: p1 = p2 (distance ", std::ldexp(len, -position_exponent),
                  ")");
  // cos(atan mu) = 1 / sqrt(1 + mu^2); compare n.d > |n||d| cos.
  const Scalar c = Scalar(1) / std::sqrt(Scalar(1) + mu * mu);
  const bool ok1 = m1.dot(d) > c * n1_norm * len;
  const bool ok2 = -m2.dot(d) > c * n2_norm * len;
  return ok1 && ok2;
}

}  // namespace graspkit
