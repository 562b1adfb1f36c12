#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <limits>
#include <vector>

#include "graspkit/core/error.hpp"
#include "graspkit/core/types.hpp"
#include "graspkit/mechanics/contact_model.hpp"
#include "graspkit/mechanics/contact_wrenches.hpp"

/// @file
/// Grasp wrench spaces (Ferrari & Canny 1992): the convex hull of a set of wrench points.
///   L1 (Q1, total normal force ≤ 1):  GWS = conv(∪_k W_k), the primitive wrenches themselves;
///   L∞ (Q∞, each normal force ≤ 1):  GWS = conv(W_1 ⊕ … ⊕ W_K), all sums choosing one
///   primitive wrench per contact (optionally with the zero wrench added to each W_k).

namespace graspkit {

/// Norm bounding the contact normal forces.
enum class WrenchNorm {
  kL1,   ///< Σ_k f_{n,k} ≤ 1: union of the primitive wrenches
  kLInf  ///< max_k f_{n,k} ≤ 1: Minkowski sum of the per-contact primitive sets
};

/// A grasp wrench space given by points (its convex hull is the GWS).
template <typename Scalar = double>
struct WrenchSpace {
  /// 6 × P points [f; τ]; the GWS is their convex hull. For kL1 equal to primitive_wrenches.
  Matrix6X<Scalar> wrenches;
  /// K + 1 offsets: columns [contact_begin[k], contact_begin[k + 1]) of primitive_wrenches
  /// (and, for kL1, of wrenches) belong to contact k.
  std::vector<int> contact_begin;
  /// 6 × N primitive (L1) wrenches of all contacts, as built by contact_wrenches().
  Matrix6X<Scalar> primitive_wrenches;
  WrenchNorm norm = WrenchNorm::kL1;  ///< which norm the points represent
  bool includes_zero_wrench = false;  ///< kLInf: whether 0 was added to each contact's set

  /// Number of contacts K.
  [[nodiscard]] int num_contacts() const noexcept {
    return contact_begin.empty() ? 0 : static_cast<int>(contact_begin.size()) - 1;
  }
  /// Number of points P.
  [[nodiscard]] Eigen::Index num_points() const noexcept { return wrenches.cols(); }
};

using WrenchSpaced = WrenchSpace<double>;
using WrenchSpacef = WrenchSpace<float>;

/// Options of the L∞ builders.
struct LinfOptions {
  /// Largest accepted number of Minkowski points (the product of the per-contact set sizes
  /// after removing exact duplicates within each contact). Default 2^20.
  std::size_t max_points = std::size_t{1} << 20;
  /// Add the zero wrench to each contact's set (the exact "f_n ≤ 1 per contact" set,
  /// conv({0} ∪ W_k)); default false: Ferrari & Canny's / GraspIt!'s ⊕_k W_k.
  bool include_zero_wrench = false;
};

namespace detail {

inline void check_contact_begin(const std::vector<int>& begin, Eigen::Index cols, const char* fn) {
  require(!begin.empty(), fn, "contact_begin must have K + 1 >= 1 entries, got 0");
  require(begin.front() == 0, fn, "contact_begin[0] must be 0, got ", begin.front());
  for (std::size_t k = 1; k < begin.size(); ++k) {
    require(begin[k] > begin[k - 1], fn, "contact_begin must be strictly increasing, got ",
            begin[k - 1], " then ", begin[k], " at index ", k);
  }
  require(begin.back() == cols, fn, "contact_begin.back() must equal the number of columns ", cols,
          ", got ", begin.back());
}

template <typename Scalar>
std::vector<int> offsets_same_model(Eigen::Index k_count, const ContactModel<Scalar>& model) {
  const int per = num_wrench_columns(model);
  std::vector<int> b(static_cast<std::size_t>(k_count) + 1);
  for (Eigen::Index k = 0; k <= k_count; ++k)
    b[static_cast<std::size_t>(k)] = static_cast<int>(k) * per;
  return b;
}

template <typename Scalar>
std::vector<int> offsets_contacts(const std::vector<Contact<Scalar>>& contacts) {
  std::vector<int> b(contacts.size() + 1, 0);
  for (std::size_t k = 0; k < contacts.size(); ++k) {
    b[k + 1] = b[k] + num_wrench_columns(contacts[k].model);
  }
  return b;
}

/// Columns of `w` in [begin, end) without exact duplicates (first occurrence kept, in order),
/// optionally preceded by the zero column.
template <typename Scalar>
Matrix6X<Scalar> unique_columns(const Matrix6X<Scalar>& w, int begin, int end, bool add_zero) {
  std::vector<int> keep;
  Matrix6X<Scalar> out(6, end - begin + (add_zero ? 1 : 0));
  int n = 0;
  if (add_zero) out.col(n++).setZero();
  for (int c = begin; c < end; ++c) {
    bool dup = false;
    for (int i = 0; i < n && !dup; ++i) dup = (out.col(i).array() == w.col(c).array()).all();
    if (!dup) out.col(n++) = w.col(c);
  }
  return out.leftCols(n);
}

}  // namespace detail

/// L1 wrench space of given primitive wrenches.
/// @param primitive_wrenches 6 × N, one wrench per column
/// @param contact_begin K + 1 offsets (0, …, N), strictly increasing
/// @throws std::invalid_argument if contact_begin is malformed or W has a non-finite entry.
template <typename Derived>
[[nodiscard]] WrenchSpace<typename Derived::Scalar> l1_wrench_space(
    const Eigen::MatrixBase<Derived>& primitive_wrenches, std::vector<int> contact_begin) {
  using Scalar = typename Derived::Scalar;
  const char* fn = "graspkit::l1_wrench_space";
  detail::require(primitive_wrenches.rows() == 6, fn, "primitive_wrenches must have 6 rows, got ",
                  primitive_wrenches.rows());
  detail::require_finite(primitive_wrenches, fn, "primitive_wrenches");
  detail::check_contact_begin(contact_begin, primitive_wrenches.cols(), fn);
  WrenchSpace<Scalar> ws;
  ws.primitive_wrenches = primitive_wrenches;
  ws.wrenches = ws.primitive_wrenches;
  ws.contact_begin = std::move(contact_begin);
  ws.norm = WrenchNorm::kL1;
  return ws;
}

/// L1 wrench space of K contacts with one model (see contact_wrenches()).
/// @throws std::invalid_argument as contact_wrenches().
template <typename Scalar, typename D1, typename D2>
[[nodiscard]] WrenchSpace<Scalar> l1_wrench_space(const Eigen::MatrixBase<D1>& positions,
                                                  const Eigen::MatrixBase<D2>& normals,
                                                  const ContactModel<Scalar>& model,
                                                  const TorqueOptions<Scalar>& torque = {}) {
  Matrix6X<Scalar> w = contact_wrenches(positions, normals, model, torque);
  return l1_wrench_space(w, detail::offsets_same_model(positions.cols(), model));
}

/// L1 wrench space of heterogeneous contacts.
/// @throws std::invalid_argument as contact_wrenches().
template <typename Scalar>
[[nodiscard]] WrenchSpace<Scalar> l1_wrench_space(const std::vector<Contact<Scalar>>& contacts,
                                                  const TorqueOptions<Scalar>& torque = {}) {
  Matrix6X<Scalar> w = contact_wrenches(contacts, torque);
  return l1_wrench_space(w, detail::offsets_contacts(contacts));
}

/// L∞ wrench space: all sums Σ_k w_k(i_k) choosing one column i_k of each contact's set
/// (exact duplicates within a contact removed first, keeping the first occurrence; with
/// include_zero_wrench the zero wrench is the set's first element). Point order: the last
/// contact's index varies fastest. No hull-based pruning: the size is the product of the set
/// sizes, limited by options.max_points.
/// @param primitive_wrenches 6 × N
/// @param contact_begin K + 1 offsets (0, …, N), strictly increasing, K ≥ 1
/// @throws std::invalid_argument if contact_begin is malformed, W is non-finite, or the
///         number of points would exceed options.max_points.
template <typename Derived>
[[nodiscard]] WrenchSpace<typename Derived::Scalar> linf_wrench_space(
    const Eigen::MatrixBase<Derived>& primitive_wrenches, std::vector<int> contact_begin,
    const LinfOptions& options = {}) {
  using Scalar = typename Derived::Scalar;
  const char* fn = "graspkit::linf_wrench_space";
  detail::require(primitive_wrenches.rows() == 6, fn, "primitive_wrenches must have 6 rows, got ",
                  primitive_wrenches.rows());
  detail::require_finite(primitive_wrenches, fn, "primitive_wrenches");
  detail::check_contact_begin(contact_begin, primitive_wrenches.cols(), fn);
  const int k_count = static_cast<int>(contact_begin.size()) - 1;
  detail::require(k_count >= 1, fn, "at least one contact is needed, got 0");
  WrenchSpace<Scalar> ws;
  ws.primitive_wrenches = primitive_wrenches;
  ws.contact_begin = std::move(contact_begin);
  ws.norm = WrenchNorm::kLInf;
  ws.includes_zero_wrench = options.include_zero_wrench;
  std::vector<Matrix6X<Scalar>> sets;
  std::size_t total = 1;
  for (int k = 0; k < k_count; ++k) {
    sets.push_back(detail::unique_columns<Scalar>(ws.primitive_wrenches, ws.contact_begin[k],
                                                  ws.contact_begin[k + 1],
                                                  options.include_zero_wrench));
    const auto n = static_cast<std::size_t>(sets.back().cols());
    detail::require(total <= options.max_points / n, fn,
                    "the Minkowski sum would have more than max_points = ", options.max_points,
                    " points (contacts 0..", k, " already give ",
                    static_cast<double>(total) * static_cast<double>(n), ")");
    total *= n;
  }
  Matrix6X<Scalar> pts = sets[0];
  for (int k = 1; k < k_count; ++k) {
    const Matrix6X<Scalar>& s = sets[static_cast<std::size_t>(k)];
    Matrix6X<Scalar> next(6, pts.cols() * s.cols());
    for (Eigen::Index a = 0; a < pts.cols(); ++a) {
      for (Eigen::Index b = 0; b < s.cols(); ++b)
        next.col(a * s.cols() + b) = pts.col(a) + s.col(b);
    }
    pts.swap(next);
  }
  ws.wrenches = std::move(pts);
  return ws;
}

/// L∞ wrench space of K ≥ 1 contacts with one model.
/// @throws std::invalid_argument as contact_wrenches() and linf_wrench_space().
template <typename Scalar, typename D1, typename D2>
[[nodiscard]] WrenchSpace<Scalar> linf_wrench_space(const Eigen::MatrixBase<D1>& positions,
                                                    const Eigen::MatrixBase<D2>& normals,
                                                    const ContactModel<Scalar>& model,
                                                    const TorqueOptions<Scalar>& torque = {},
                                                    const LinfOptions& options = {}) {
  Matrix6X<Scalar> w = contact_wrenches(positions, normals, model, torque);
  return linf_wrench_space(w, detail::offsets_same_model(positions.cols(), model), options);
}

/// L∞ wrench space of heterogeneous contacts (K ≥ 1).
/// @throws std::invalid_argument as contact_wrenches() and linf_wrench_space().
template <typename Scalar>
[[nodiscard]] WrenchSpace<Scalar> linf_wrench_space(const std::vector<Contact<Scalar>>& contacts,
                                                    const TorqueOptions<Scalar>& torque = {},
                                                    const LinfOptions& options = {}) {
  Matrix6X<Scalar> w = contact_wrenches(contacts, torque);
  return linf_wrench_space(w, detail::offsets_contacts(contacts), options);
}

}  // namespace graspkit
