#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <string>

#include "graspkit/core/constants.hpp"
#include "graspkit/core/error.hpp"
#include "graspkit/core/types.hpp"
#include "graspkit/mechanics/contact_model.hpp"

/// @file
/// Coulomb friction cone, its deterministic contact frame and its m-edge polyhedral
/// approximation. Edges follow the L1 convention: e_j = n + μ s (cos θ_j t1 + sin θ_j t2),
/// θ_j = 2πj/m, j = 0..m−1, normal component exactly 1, s = 1 (inscribed) or 1/cos(π/m)
/// (circumscribed). Normals point INTO the object; any non-zero finite normal is normalised.

namespace graspkit {

/// Orthonormal right-handed contact frame (t1, t2, n): t2 = n × t1, so t1 × t2 = n.
template <typename Scalar = double>
struct TangentBasis {
  Vector3<Scalar> normal;    ///< unit inward normal n
  Vector3<Scalar> tangent1;  ///< unit t1 ⟂ n
  Vector3<Scalar> tangent2;  ///< unit t2 = n × t1
};

namespace detail {

/// The normalised normal; throws (naming `what`, and `index` when ≥ 0) for non-finite or zero
/// vectors. Uses Eigen's stableNorm() when norm() under- or overflows.
template <typename Scalar>
[[nodiscard]] Vector3<Scalar> unit_normal(const Vector3<Scalar>& n, const char* function,
                                          const char* what, Eigen::Index index = -1) {
  const bool finite = std::isfinite(static_cast<double>(n.x())) &&
                      std::isfinite(static_cast<double>(n.y())) &&
                      std::isfinite(static_cast<double>(n.z()));
  Scalar norm = finite ? n.norm() : Scalar(0);
  if (finite && !(norm > Scalar(0) && std::isfinite(static_cast<double>(norm)))) {
    norm = n.stableNorm();
  }
  if (!finite || !(norm > Scalar(0))) {
    const std::string name = index >= 0 ? cat(what, " column ", index) : std::string(what);
    throw_invalid_argument(
        function, cat(name, finite ? " must be a non-zero vector" : " must be finite", ", got (",
                      static_cast<double>(n.x()), ", ", static_cast<double>(n.y()), ", ",
                      static_cast<double>(n.z()), ")"));
  }
  return n / norm;
}

/// Tangent basis of a unit normal (no checks).
template <typename Scalar>
[[nodiscard]] TangentBasis<Scalar> tangent_basis_unchecked(const Vector3<Scalar>& n,
                                                           TangentBasisRule rule,
                                                           const Vector3<Scalar>& reference) {
  TangentBasis<Scalar> b;
  b.normal = n;
  bool done = false;
  if (rule == TangentBasisRule::kReferenceDirection) {
    const Vector3<Scalar> proj = reference - reference.dot(n) * n;
    const Scalar pn = proj.norm();
    if (pn > std::sqrt(std::numeric_limits<Scalar>::epsilon()) * reference.norm()) {
      b.tangent1 = proj / pn;
      done = true;
    }
  }
  if (!done) {
    int k = 0;
    for (int i = 1; i < 3; ++i) {
      if (std::abs(n(i)) < std::abs(n(k))) k = i;
    }
    Vector3<Scalar> t = -n(k) * n;
    t(k) += Scalar(1);
    b.tangent1 = t / t.norm();
  }
  b.tangent2 = n.cross(b.tangent1);
  return b;
}

/// cos and sin of 2πj/m (0 ≤ j < m): reduced to the first quadrant with exact integer
/// arithmetic, evaluated in double on (π/2)·rem/m and rounded to Scalar, so quarter turns are
/// exact (cos(π/2) = 0) and the four quadrants are exact sign/swap images of each other.
template <typename Scalar>
inline void edge_angle(int j, int m, Scalar& c, Scalar& s) {
  const long long q4 = 4LL * j;
  const long long q = q4 / m;
  const long long rem = q4 - q * m;
  const double theta = 0.5 * kPi * static_cast<double>(rem) / static_cast<double>(m);
  const double c0 = rem == 0 ? 1.0 : std::cos(theta);
  const double s0 = rem == 0 ? 0.0 : std::sin(theta);
  double cx = c0, sx = s0;
  switch (q & 3) {
    case 1:
      cx = -s0;
      sx = c0;
      break;
    case 2:
      cx = -c0;
      sx = -s0;
      break;
    case 3:
      cx = s0;
      sx = -c0;
      break;
    default:
      break;
  }
  c = static_cast<Scalar>(cx);
  s = static_cast<Scalar>(sx);
}

/// Tangential scale s of an approximation: 1 or 1/cos(π/m).
template <typename Scalar>
[[nodiscard]] inline Scalar cone_edge_scale(ConeApproximation a, int m) {
  if (a == ConeApproximation::kInscribed) return Scalar(1);
  return static_cast<Scalar>(1.0 / std::cos(detail::kPi / static_cast<double>(m)));
}

}  // namespace detail

/// The deterministic contact frame of a normal.
///
/// kSmallestAxis: t1 = normalise(e_k − (e_k·n) n), k = argmin_i |n_i| (ties → lowest index);
/// kReferenceDirection: t1 = normalise(d − (d·n) n), falling back to kSmallestAxis when
/// ‖d − (d·n) n‖ ≤ √ε_machine ‖d‖. In both cases t2 = n × t1.
/// @param normal inward normal (object frame); normalised here
/// @param rule tangent rule
/// @param reference d (used by kReferenceDirection only)
/// @throws std::invalid_argument if `normal` is zero or non-finite, or (kReferenceDirection)
///         `reference` is zero or non-finite.
template <typename Scalar>
[[nodiscard]] TangentBasis<Scalar> tangent_basis(
    const Vector3<Scalar>& normal, TangentBasisRule rule = TangentBasisRule::kSmallestAxis,
    const Vector3<Scalar>& reference = Vector3<Scalar>::UnitX()) {
  const char* fn = "graspkit::tangent_basis";
  const Vector3<Scalar> n = detail::unit_normal(normal, fn, "normal");
  if (rule == TangentBasisRule::kReferenceDirection) {
    detail::require_finite(reference, fn, "reference");
    detail::require(reference.squaredNorm() > Scalar(0), fn, "reference must be non-zero");
  }
  return detail::tangent_basis_unchecked(n, rule, reference);
}

/// Coulomb friction cone {f : ‖f − (f·n) n‖ ≤ μ (f·n)} at a contact with inward normal n, and
/// its m-edge polyhedral approximation (L1 convention, normal component 1).
///
/// Edge j (column j of edges()), j = 0..m−1: e_j = n + μ s (cos(2πj/m) t1 + sin(2πj/m) t2)
/// with the frame of tangent_basis() and s = 1 (kInscribed: the edges lie on the cone) or
/// s = 1/cos(π/m) (kCircumscribed: the polyhedral cone contains the circular one).
/// The object is an immutable value; thread-safe for concurrent const use.
template <typename Scalar = double>
class FrictionCone {
 public:
  /// @param normal inward normal (object frame), normalised here
  /// @param friction μ ≥ 0 (default 0.5)
  /// @param num_edges m ≥ 3 (default 8)
  /// @param approximation kInscribed (default) or kCircumscribed
  /// @param rule tangent rule (default kSmallestAxis)
  /// @param reference reference direction for kReferenceDirection (default +x)
  /// @throws std::invalid_argument for a zero or non-finite normal, μ < 0 or non-finite,
  ///         m < 3 (or m > kMaxConeEdges), a zero or non-finite reference (kReferenceDirection).
  explicit FrictionCone(const Vector3<Scalar>& normal, Scalar friction = Scalar(0.5),
                        int num_edges = 8,
                        ConeApproximation approximation = ConeApproximation::kInscribed,
                        TangentBasisRule rule = TangentBasisRule::kSmallestAxis,
                        const Vector3<Scalar>& reference = Vector3<Scalar>::UnitX()) {
    ContactModel<Scalar> model;
    model.type = ContactType::kHardFinger;
    model.friction = friction;
    model.num_edges = num_edges;
    model.approximation = approximation;
    model.tangent_rule = rule;
    model.tangent_reference = reference;
    init(normal, model);
  }

  /// Cone of a contact model (uses friction, num_edges, approximation, tangent_rule and
  /// tangent_reference; the contact type is ignored).
  /// @throws std::invalid_argument as the other constructor.
  FrictionCone(const Vector3<Scalar>& normal, const ContactModel<Scalar>& model) {
    ContactModel<Scalar> m = model;
    m.type = ContactType::kHardFinger;
    init(normal, m);
  }

  /// Unit inward normal n.
  [[nodiscard]] const Vector3<Scalar>& normal() const noexcept { return basis_.normal; }
  /// Unit tangent t1.
  [[nodiscard]] const Vector3<Scalar>& tangent1() const noexcept { return basis_.tangent1; }
  /// Unit tangent t2 = n × t1.
  [[nodiscard]] const Vector3<Scalar>& tangent2() const noexcept { return basis_.tangent2; }
  /// The contact frame.
  [[nodiscard]] const TangentBasis<Scalar>& basis() const noexcept { return basis_; }
  /// Friction coefficient μ.
  [[nodiscard]] Scalar friction() const noexcept { return friction_; }
  /// Number of edges m.
  [[nodiscard]] int num_edges() const noexcept { return static_cast<int>(edges_.cols()); }
  /// The approximation.
  [[nodiscard]] ConeApproximation approximation() const noexcept { return approximation_; }
  /// Tangential scale s: 1 (inscribed) or 1/cos(π/m) (circumscribed).
  [[nodiscard]] Scalar edge_scale() const noexcept { return scale_; }
  /// Edges, 3 × m, one per column, normal component 1 (object frame, dimensionless: force per
  /// unit normal force).
  [[nodiscard]] const Matrix3X<Scalar>& edges() const noexcept { return edges_; }

  /// Whether f lies in the exact circular cone: ‖f_t‖ ≤ μ f_n + tolerance with f_n = n·f,
  /// f_t = f − f_n n (no acos). The apex f = 0 is contained. Non-finite f gives false.
  [[nodiscard]] bool contains(const Vector3<Scalar>& f, Scalar tolerance = Scalar(0)) const {
    const Scalar fn = basis_.normal.dot(f);
    const Scalar ft = (f - fn * basis_.normal).norm();
    return ft <= friction_ * fn + tolerance;
  }

  /// Whether f lies in the polyhedral cone spanned by edges(): f_n ≥ −tolerance and, for every
  /// polygon side j (outward direction u_j at angle (2j+1)π/m in the (t1, t2) plane),
  /// u_j·f_t ≤ μ s cos(π/m) f_n + tolerance. Non-finite f gives false.
  [[nodiscard]] bool contains_polyhedral(const Vector3<Scalar>& f,
                                         Scalar tolerance = Scalar(0)) const {
    const Scalar fn = basis_.normal.dot(f);
    if (!(fn >= -tolerance)) return false;
    const Scalar a = basis_.tangent1.dot(f);
    const Scalar b = basis_.tangent2.dot(f);
    const int m = num_edges();
    const Scalar bound = friction_ * scale_ *
                             static_cast<Scalar>(std::cos(detail::kPi / static_cast<double>(m))) *
                             fn +
                         tolerance;
    for (int j = 0; j < m; ++j) {
      Scalar c, s;
      detail::edge_angle<Scalar>(2 * j + 1, 2 * m, c, s);
      if (!(c * a + s * b <= bound)) return false;
    }
    return true;
  }

 private:
  void init(const Vector3<Scalar>& normal, const ContactModel<Scalar>& model) {
    const char* fn = "graspkit::FrictionCone";
    validate_contact_model(model, fn);
    const Vector3<Scalar> n = detail::unit_normal(normal, fn, "normal");
    basis_ = detail::tangent_basis_unchecked(n, model.tangent_rule, model.tangent_reference);
    friction_ = model.friction;
    approximation_ = model.approximation;
    scale_ = detail::cone_edge_scale<Scalar>(model.approximation, model.num_edges);
    const int m = model.num_edges;
    edges_.resize(3, m);
    const Scalar radius = friction_ * scale_;
    for (int j = 0; j < m; ++j) {
      Scalar c, s;
      detail::edge_angle<Scalar>(j, m, c, s);
      edges_.col(j) = n + radius * (c * basis_.tangent1 + s * basis_.tangent2);
    }
  }

  TangentBasis<Scalar> basis_;
  Scalar friction_ = Scalar(0.5);
  ConeApproximation approximation_ = ConeApproximation::kInscribed;
  Scalar scale_ = Scalar(1);
  Matrix3X<Scalar> edges_;
};

using FrictionConed = FrictionCone<double>;
using FrictionConef = FrictionCone<float>;

}  // namespace graspkit
