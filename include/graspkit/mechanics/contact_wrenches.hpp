#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <type_traits>
#include <vector>

#include "graspkit/core/error.hpp"
#include "graspkit/core/types.hpp"
#include "graspkit/mechanics/contact_model.hpp"
#include "graspkit/mechanics/friction_cone.hpp"

/// @file
/// Primitive contact wrenches (the L1 matrix W of Ferrari & Canny 1992):
///   w = [f; T((p − r) × f + τ_n n)],  T = 1/ρ (kDivideByLength) or T = s (kMultiplyByScaling),
/// for each generator (f, τ_n) of each contact's model (see contact_generators()).
/// Units: forces per unit normal force (dimensionless), positions in metres.

namespace graspkit {

/// How torques are made commensurate with forces.
enum class TorqueConvention {
  kDivideByLength,    ///< τ / ρ with ρ a characteristic length in metres (GraspIt!'s maxRadius)
  kMultiplyByScaling  ///< τ · s (Dex-Net's `torque_scaling`, 1/metres)
};

/// Torque reference and scaling. Defaults: r = 0, ρ = 1, kDivideByLength (torques unscaled).
template <typename Scalar = double>
struct TorqueOptions {
  Vector3<Scalar> reference_point = Vector3<Scalar>::Zero();  ///< r, usually the centre of mass
  Scalar torque_scale = Scalar(1);  ///< ρ (kDivideByLength) or s (kMultiplyByScaling), > 0
  TorqueConvention convention = TorqueConvention::kDivideByLength;  ///< convention
};

using TorqueOptionsd = TorqueOptions<double>;
using TorqueOptionsf = TorqueOptions<float>;

namespace detail {

template <typename Scalar>
void validate_torque_options(const TorqueOptions<Scalar>& t, const char* function) {
  require_finite(t.reference_point, function, "reference_point");
  const double s = static_cast<double>(t.torque_scale);
  require(std::isfinite(s) && s > 0, function,
          "torque_scale must be finite and > 0, got torque_scale = ", s);
}

/// The factor T applied to torques.
template <typename Scalar>
[[nodiscard]] Scalar torque_factor(const TorqueOptions<Scalar>& t) {
  return t.convention == TorqueConvention::kDivideByLength ? Scalar(1) / t.torque_scale
                                                           : t.torque_scale;
}

/// Scale k ≥ 1 making the latitude/longitude polytope of kLinearizedElliptic (m longitudes,
/// L levels, vertices on the unit sphere in normalised coordinates) circumscribe the sphere:
/// 1 / (smallest distance from the origin to a band facet).
inline double elliptic_circumscribed_scale(int m, int levels) {
  const double c = std::cos(detail::kPi / static_cast<double>(m));
  double dmin = 1.0;
  for (int l = 0; l < levels; ++l) {
    const double p0 = detail::kPi * static_cast<double>(l) / (2.0 * levels);
    const double p1 = detail::kPi * static_cast<double>(l + 1) / (2.0 * levels);
    const double x0 = c * std::cos(p0), z0 = std::sin(p0);
    const double x1 = (l + 1 == levels) ? 0.0 : c * std::cos(p1);
    const double z1 = (l + 1 == levels) ? 1.0 : std::sin(p1);
    const double d = std::abs(x0 * z1 - x1 * z0) / std::hypot(x1 - x0, z1 - z0);
    dmin = std::min(dmin, d);
  }
  return 1.0 / dmin;
}

template <typename Scalar>
void contact_generators_into(const Vector3<Scalar>& unit_n, const ContactModel<Scalar>& model,
                             Eigen::Ref<Eigen::Matrix<Scalar, 4, Eigen::Dynamic>> out) {
  if (model.type == ContactType::kFrictionless) {
    out.col(0) << unit_n, Scalar(0);
    return;
  }
  const TangentBasis<Scalar> b =
      tangent_basis_unchecked(unit_n, model.tangent_rule, model.tangent_reference);
  const int m = model.num_edges;
  const Scalar mu = model.friction;
  const bool elliptic = model.type == ContactType::kSoftFinger &&
                        model.soft_model == SoftFingerModel::kLinearizedElliptic;
  Scalar k = cone_edge_scale<Scalar>(model.approximation, m);
  const int levels = elliptic ? model.num_torsion_levels : 1;
  if (elliptic && model.approximation == ConeApproximation::kCircumscribed) {
    k = static_cast<Scalar>(elliptic_circumscribed_scale(m, levels));
  }
  // Rings: l = 0 (equator, zero torsion), then +φ_l and −φ_l for l = 1..L−1.
  int col = 0;
  for (int l = 0; l < levels; ++l) {
    const double phi = detail::kPi * static_cast<double>(l) / (2.0 * levels);
    const Scalar radius = mu * k * static_cast<Scalar>(std::cos(phi));
    const Scalar torsion =
        elliptic ? model.torsional_coefficient * k * static_cast<Scalar>(std::sin(phi)) : Scalar(0);
    for (int sign = 0; sign < (l == 0 ? 1 : 2); ++sign) {
      const Scalar tn = sign == 0 ? torsion : -torsion;
      for (int j = 0; j < m; ++j) {
        Scalar c, s;
        edge_angle<Scalar>(j, m, c, s);
        out.template topRows<3>().col(col) = unit_n + radius * (c * b.tangent1 + s * b.tangent2);
        out(3, col) = tn;
        ++col;
      }
    }
  }
  if (model.type == ContactType::kSoftFinger) {
    if (elliptic) {
      const Scalar t = model.torsional_coefficient * k;
      out.col(col++) << unit_n, t;
      out.col(col++) << unit_n, -t;
    } else {
      const Scalar t =
          static_cast<Scalar>(detail::kPi) * model.finger_radius * model.finger_radius * mu;
      out.col(col++) << Vector3<Scalar>::Zero(), t;
      out.col(col++) << Vector3<Scalar>::Zero(), -t;
    }
  }
  GRASPKIT_DEMAND(col == out.cols());
}

template <typename Scalar, typename Derived>
void check_contact_matrix(const Eigen::MatrixBase<Derived>& m, const char* function,
                          const char* name) {
  static_assert(Derived::RowsAtCompileTime == 3 || Derived::RowsAtCompileTime == Eigen::Dynamic,
                "graspkit: contact positions/normals/points must be 3 x K (one per column)");
  require(m.rows() == 3, function, name, " must have 3 rows (one contact per column), got ",
          m.rows(), " rows");
  require_finite(m, function, name);
}

}  // namespace detail

/// Generalised contact forces of one contact, at unit normal force: a 4 × M matrix whose
/// column i is (f_i; τ_i) with f_i ∈ ℝ³ the force on the object (object frame) and τ_i the
/// torsional moment about n (metres × unit normal force). M = num_wrench_columns(model).
///
/// Column order: frictionless [n; 0]; hard: the m cone edges of FrictionCone (j = 0..m−1);
/// soft kDexNet: the m edges, then (0; +π r² μ), (0; −π r² μ); soft kLinearizedElliptic:
/// ring l = 0 (the m edges, τ = 0), then for l = 1..L−1 the rings f = n + μ k cos φ_l (cos θ_j
/// t1 + sin θ_j t2), τ = +μ_t k sin φ_l, and the same with −μ_t k sin φ_l (φ_l = lπ/(2L)),
/// then the poles (n; +μ_t k), (n; −μ_t k). k = 1 (inscribed: all points on the ellipsoid) or,
/// kCircumscribed, 1/cos(π/m) for hard/DexNet edges and for the elliptic model the factor that
/// makes the polytope circumscribe the ellipsoid (1/min band-facet distance, see docs).
/// @param normal inward normal (object frame), normalised here
/// @throws std::invalid_argument for a zero or non-finite normal or an invalid model.
template <typename Scalar>
[[nodiscard]] Eigen::Matrix<Scalar, 4, Eigen::Dynamic> contact_generators(
    const Vector3<Scalar>& normal, const ContactModel<Scalar>& model) {
  const char* fn = "graspkit::contact_generators";
  validate_contact_model(model, fn);
  const Vector3<Scalar> n = detail::unit_normal(normal, fn, "normal");
  Eigen::Matrix<Scalar, 4, Eigen::Dynamic> out(4, num_wrench_columns(model));
  detail::contact_generators_into<Scalar>(n, model, out);
  return out;
}

/// The L1 primitive wrench matrix W (6 × N, one wrench [f; τ] per column) of K contacts with
/// the same model: contact k contributes num_wrench_columns(model) consecutive columns
/// (contacts in input order; within a contact, the order of contact_generators()), each
///   w = [f; T((p_k − r) × f + τ_n n_k)],  T = 1/ρ or s (TorqueOptions).
/// @param positions 3 × K contact points p_k (object frame, metres)
/// @param normals 3 × K inward normals n_k (normalised here)
/// @param model contact model (default: hard finger, μ 0.5, 8 inscribed edges)
/// @param torque reference point r and scale (default r = 0, ρ = 1)
/// @return 6 × (K · num_wrench_columns(model)); 6 × 0 for K = 0
/// @throws std::invalid_argument if positions or normals do not have 3 rows, their column
///         counts differ, an entry is non-finite, a normal is zero, the model is invalid, or
///         torque_scale ≤ 0 / non-finite or reference_point non-finite.
template <typename Scalar, typename D1, typename D2>
[[nodiscard]] Matrix6X<Scalar> contact_wrenches(const Eigen::MatrixBase<D1>& positions,
                                                const Eigen::MatrixBase<D2>& normals,
                                                const ContactModel<Scalar>& model,
                                                const TorqueOptions<Scalar>& torque = {}) {
  static_assert(
      std::is_same_v<typename D1::Scalar, Scalar> && std::is_same_v<typename D2::Scalar, Scalar>,
      "graspkit::contact_wrenches: positions, normals and model must share a Scalar");
  const char* fn = "graspkit::contact_wrenches";
  detail::check_contact_matrix<Scalar>(positions, fn, "positions");
  detail::check_contact_matrix<Scalar>(normals, fn, "normals");
  detail::require(positions.cols() == normals.cols(), fn,
                  "positions and normals must have the same number of columns, got ",
                  positions.cols(), " and ", normals.cols());
  validate_contact_model(model, fn);
  detail::validate_torque_options(torque, fn);
  const Eigen::Index k_count = positions.cols();
  const int per = num_wrench_columns(model);
  Matrix6X<Scalar> w(6, k_count * per);
  Eigen::Matrix<Scalar, 4, Eigen::Dynamic> g(4, per);
  const Scalar t = detail::torque_factor(torque);
  for (Eigen::Index k = 0; k < k_count; ++k) {
    const Vector3<Scalar> nk = normals.col(k);
    const Vector3<Scalar> n = detail::unit_normal(nk, fn, "normals", k);
    const Vector3<Scalar> arm = positions.col(k) - torque.reference_point;
    detail::contact_generators_into<Scalar>(n, model, g);
    for (int i = 0; i < per; ++i) {
      const Vector3<Scalar> f = g.template topRows<3>().col(i);
      w.template topRows<3>().col(k * per + i) = f;
      w.template bottomRows<3>().col(k * per + i) = t * (arm.cross(f) + g(3, i) * n);
    }
  }
  return w;
}

/// Per-contact (heterogeneous) version: each contact has its own model; contact k contributes
/// num_wrench_columns(contacts[k].model) consecutive columns.
/// @throws std::invalid_argument as the matrix version, naming the contact index.
template <typename Scalar>
[[nodiscard]] Matrix6X<Scalar> contact_wrenches(const std::vector<Contact<Scalar>>& contacts,
                                                const TorqueOptions<Scalar>& torque = {}) {
  const char* fn = "graspkit::contact_wrenches";
  detail::validate_torque_options(torque, fn);
  Eigen::Index total = 0;
  for (std::size_t k = 0; k < contacts.size(); ++k) {
    try {
      validate_contact_model(contacts[k].model, fn);
      detail::require_finite(contacts[k].position, fn, "position");
      (void)detail::unit_normal(contacts[k].normal, fn, "normal");
    } catch (const std::invalid_argument& e) {
      detail::throw_invalid_argument(fn, detail::cat("contact ", k, ": ", e.what()));
    }
    total += num_wrench_columns(contacts[k].model);
  }
  Matrix6X<Scalar> w(6, total);
  const Scalar t = detail::torque_factor(torque);
  Eigen::Index col = 0;
  for (const Contact<Scalar>& c : contacts) {
    const Vector3<Scalar> n = c.normal.normalized();
    const Vector3<Scalar> arm = c.position - torque.reference_point;
    const int per = num_wrench_columns(c.model);
    Eigen::Matrix<Scalar, 4, Eigen::Dynamic> g(4, per);
    detail::contact_generators_into<Scalar>(n, c.model, g);
    for (int i = 0; i < per; ++i, ++col) {
      const Vector3<Scalar> f = g.template topRows<3>().col(i);
      w.template topRows<3>().col(col) = f;
      w.template bottomRows<3>().col(col) = t * (arm.cross(f) + g(3, i) * n);
    }
  }
  return w;
}

/// GraspIt!-style torque scale ρ: the largest distance from r to the given points (e.g. the
/// mesh vertices), max_i ‖p_i − r‖ in metres (Miller & Allen 2004, maxRadius).
/// @param points 3 × N, N ≥ 1 (object frame, metres)
/// @param reference_point r (default 0)
/// @return ρ ≥ 0 (0 only when every point equals r; not a valid torque_scale)
/// @throws std::invalid_argument if points does not have 3 rows, N = 0, or an entry of points
///         or reference_point is non-finite.
template <typename Derived>
[[nodiscard]] typename Derived::Scalar max_radius(
    const Eigen::MatrixBase<Derived>& points,
    const Vector3<typename Derived::Scalar>& reference_point =
        Vector3<typename Derived::Scalar>::Zero()) {
  using Scalar = typename Derived::Scalar;
  const char* fn = "graspkit::max_radius";
  detail::check_contact_matrix<Scalar>(points, fn, "points");
  detail::require(points.cols() > 0, fn, "points must have at least one column, got 0");
  detail::require_finite(reference_point, fn, "reference_point");
  Scalar best = 0;
  for (Eigen::Index i = 0; i < points.cols(); ++i) {
    const Vector3<Scalar> d = points.col(i) - reference_point;
    best = std::max(best, d.norm());
  }
  return best;
}

/// Dex-Net's default torque_scaling s = 1 / median(max_x, max_y, max_z), the median of the
/// coordinates of the axis-aligned bounding box's maximum corner (object frame, 1/metres), for
/// use with TorqueConvention::kMultiplyByScaling.
/// @param points 3 × N, N ≥ 1 (e.g. mesh vertices, object frame, metres)
/// @throws std::invalid_argument if points does not have 3 rows, N = 0, an entry is
///         non-finite, or the median is ≤ 0.
template <typename Derived>
[[nodiscard]] typename Derived::Scalar bounding_box_torque_scaling(
    const Eigen::MatrixBase<Derived>& points) {
  using Scalar = typename Derived::Scalar;
  const char* fn = "graspkit::bounding_box_torque_scaling";
  detail::check_contact_matrix<Scalar>(points, fn, "points");
  detail::require(points.cols() > 0, fn, "points must have at least one column, got 0");
  Vector3<Scalar> mx = points.rowwise().maxCoeff();
  std::sort(mx.data(), mx.data() + 3);
  detail::require(mx(1) > Scalar(0), fn,
                  "the median of the bounding box's max corner must be > 0, got ",
                  static_cast<double>(mx(1)));
  return Scalar(1) / mx(1);
}

}  // namespace graspkit
