#pragma once

#include <Eigen/Core>
#include <cmath>

#include "graspkit/core/error.hpp"
#include "graspkit/core/types.hpp"

/// @file
/// Contact models: which generalised forces a finger can apply at a point contact
/// (frictionless, hard finger with Coulomb friction, soft finger with torsional friction).
/// See docs/mechanics.md for the formulas, defaults and references.

namespace graspkit {

/// Point-contact model (Salisbury's taxonomy; Ferrari & Canny 1992; Howe & Cutkosky 1996).
enum class ContactType {
  kFrictionless,  ///< normal force only: one wrench column per contact
  kHardFinger,    ///< point contact with Coulomb friction: `num_edges` cone edges
  kSoftFinger     ///< hard finger + torsional friction about the normal (see SoftFingerModel)
};

/// Polyhedral approximation of the circular Coulomb cone by `m` edges.
enum class ConeApproximation {
  kInscribed,     ///< edges on the cone boundary (tangential length μ): polytope ⊂ cone
  kCircumscribed  ///< tangential length μ / cos(π/m): cone ⊂ polytope
};

/// Torsional-friction model of a soft finger.
enum class SoftFingerModel {
  /// Linearised elliptic limit surface (Howe & Cutkosky 1996; Kao & Cutkosky 1992):
  /// `(‖f_t‖/μ)² + (τ_n/μ_t)² ≤ f_n²` with μ_t = `torsional_coefficient` (a length, metres).
  /// Generators at `f_n = 1`: the `m` tangential cone edges at zero torsion, optional latitude
  /// rings (`num_torsion_levels` > 1), and the two pure-torsion poles `f = n, τ_n = ±μ_t`.
  kLinearizedElliptic,
  /// Dex-Net compatible (Mahler et al. 2017): the `m` hard-finger edges plus two pure-torsion
  /// columns with zero force and torque `±π r² μ n` (r = `finger_radius`).
  kDexNet
};

/// How the first tangent t1 of a contact frame is chosen (t2 = n × t1 in every case).
enum class TangentBasisRule {
  /// t1 = normalise(e_k − (e_k·n) n) with k = argmin_i |n_i| (ties → lowest index).
  kSmallestAxis,
  /// t1 = normalise(d − (d·n) n) for the reference direction d (`tangent_reference`): the unit
  /// tangent closest to d (Dex-Net rotates t1 towards the object's +x). Falls back to
  /// kSmallestAxis when ‖d − (d·n) n‖ ≤ √ε_machine · ‖d‖ (d parallel to n).
  kReferenceDirection
};

/// Largest accepted `num_edges` (a guard against accidental huge allocations).
inline constexpr int kMaxConeEdges = 1 << 16;
/// Largest accepted `num_torsion_levels`.
inline constexpr int kMaxTorsionLevels = 1 << 12;

/// Parameters of a contact model. Every default is a documented constant; nothing is derived
/// from other fields behind the caller's back.
template <typename Scalar = double>
struct ContactModel {
  ContactType type = ContactType::kHardFinger;  ///< contact type
  Scalar friction = Scalar(0.5);                ///< Coulomb coefficient μ ≥ 0 (dimensionless)
  int num_edges = 8;                            ///< cone edges m ≥ 3 (hard and soft fingers)
  ConeApproximation approximation = ConeApproximation::kInscribed;    ///< cone approximation
  SoftFingerModel soft_model = SoftFingerModel::kLinearizedElliptic;  ///< soft-finger model
  /// μ_t of kLinearizedElliptic, metres (max torsion per newton of normal force). Default
  /// 0.005/3 m = (2/3)·μ·a for a uniformly loaded circular patch of radius a = 5 mm with μ = 0.5
  /// (Howe & Cutkosky 1996). Must be finite and ≥ 0.
  Scalar torsional_coefficient = Scalar(0.005) / Scalar(3);
  /// Number of latitude levels L ≥ 1 of kLinearizedElliptic: L = 1 gives the equator (the m
  /// cone edges) and the two poles (m + 2 columns); L > 1 adds 2(L − 1) rings of m points at
  /// latitudes ±lπ/(2L), l = 1..L−1 (m(2L − 1) + 2 columns).
  int num_torsion_levels = 1;
  Scalar finger_radius = Scalar(0.005);  ///< r of kDexNet, metres (Dex-Net default 0.005)
  TangentBasisRule tangent_rule = TangentBasisRule::kSmallestAxis;  ///< tangent basis rule
  Vector3<Scalar> tangent_reference = Vector3<Scalar>::UnitX();     ///< d of kReferenceDirection
};

using ContactModeld = ContactModel<double>;
using ContactModelf = ContactModel<float>;

/// One contact for the heterogeneous (per-contact) API: position p and inward normal n in the
/// object frame (metres) and the contact's own model.
template <typename Scalar = double>
struct Contact {
  Vector3<Scalar> position = Vector3<Scalar>::Zero();  ///< p, object frame, metres
  Vector3<Scalar> normal = Vector3<Scalar>::UnitZ();   ///< n, INTO the object; normalised on use
  ContactModel<Scalar> model{};                        ///< model of this contact
};

using Contactd = Contact<double>;
using Contactf = Contact<float>;

/// Number of wrench columns one contact contributes to the L1 primitive wrench matrix:
/// 1 (frictionless), m (hard), m + 2 (soft kDexNet), m(2L − 1) + 2 (soft kLinearizedElliptic).
/// @throws std::invalid_argument if the model is invalid (see validate_contact_model()).
template <typename Scalar>
[[nodiscard]] int num_wrench_columns(const ContactModel<Scalar>& model);

/// Checks a contact model. `function` names the caller in the message.
/// @throws std::invalid_argument for μ < 0 or non-finite, m outside [3, kMaxConeEdges] (hard/soft),
/// μ_t < 0 or
///         non-finite, L outside [1, kMaxTorsionLevels], finger_radius < 0 or non-finite, or a
///         non-finite or zero tangent_reference (kReferenceDirection).
template <typename Scalar>
void validate_contact_model(const ContactModel<Scalar>& model,
                            const char* function = "graspkit::validate_contact_model") {
  const double mu = static_cast<double>(model.friction);
  detail::require(std::isfinite(mu) && mu >= 0, function,
                  "friction (mu) must be finite and >= 0, got friction = ", mu);
  if (model.type != ContactType::kFrictionless) {
    detail::require(model.num_edges >= 3 && model.num_edges <= kMaxConeEdges, function,
                    "num_edges must be in [3, ", kMaxConeEdges,
                    "], got num_edges = ", model.num_edges);
  }
  if (model.type == ContactType::kSoftFinger) {
    if (model.soft_model == SoftFingerModel::kLinearizedElliptic) {
      const double mt = static_cast<double>(model.torsional_coefficient);
      detail::require(
          std::isfinite(mt) && mt >= 0, function,
          "torsional_coefficient must be finite and >= 0, got torsional_coefficient = ", mt);
      detail::require(
          model.num_torsion_levels >= 1 && model.num_torsion_levels <= kMaxTorsionLevels, function,
          "num_torsion_levels must be in [1, ", kMaxTorsionLevels,
          "], got num_torsion_levels = ", model.num_torsion_levels);
    } else {
      const double r = static_cast<double>(model.finger_radius);
      detail::require(std::isfinite(r) && r >= 0, function,
                      "finger_radius must be finite and >= 0, got finger_radius = ", r);
    }
  }
  if (model.tangent_rule == TangentBasisRule::kReferenceDirection) {
    detail::require_finite(model.tangent_reference, function, "tangent_reference");
    detail::require(model.tangent_reference.squaredNorm() > Scalar(0), function,
                    "tangent_reference must be non-zero, got tangent_reference = (",
                    static_cast<double>(model.tangent_reference.x()), ", ",
                    static_cast<double>(model.tangent_reference.y()), ", ",
                    static_cast<double>(model.tangent_reference.z()), ")");
  }
}

template <typename Scalar>
int num_wrench_columns(const ContactModel<Scalar>& model) {
  validate_contact_model(model, "graspkit::num_wrench_columns");
  switch (model.type) {
    case ContactType::kFrictionless:
      return 1;
    case ContactType::kHardFinger:
      return model.num_edges;
    case ContactType::kSoftFinger:
      if (model.soft_model == SoftFingerModel::kDexNet) return model.num_edges + 2;
      return model.num_edges * (2 * model.num_torsion_levels - 1) + 2;
  }
  return 0;
}

}  // namespace graspkit
