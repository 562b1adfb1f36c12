#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "graspkit/core/error.hpp"
#include "graspkit/core/types.hpp"
#include "graspkit/image/antipodal.hpp"
#include "graspkit/image/camera.hpp"
#include "graspkit/image/detail/image_common.hpp"
#include "graspkit/image/rotation.hpp"
#include "graspkit/mechanics/contact_model.hpp"
#include "graspkit/mechanics/contact_wrenches.hpp"
#include "graspkit/quality/ferrari_canny.hpp"

/// @file
/// Grasp affordance maps over the 16 orientation bins: grasp candidates from a network's maps
/// (top-k with non-maximum suppression, mapped back from each bin's rotated frame), and an
/// analytic affordance that scores every pixel and orientation with the depth-based antipodal
/// test (optionally weighted by the Ferrari–Canny ε of the two-contact soft-finger grasp), so the
/// whole execution chain runs without a network.
///
/// Map layout (MetaGrasp / Zeng et al. 2018 style): 16 maps, one per bin k (θ_k = k π / 8), each
/// an H × 3W row-major matrix holding the H × W × 3 class probabilities interleaved as a C-order
/// numpy array would be: entry (v, 3u + c) with c = 0 negative (bad grasp), 1 positive (good
/// grasp), 2 background. Map k is in bin k's ROTATED frame (rotation.hpp): its pixel p_rot is the
/// grasp at p = rotated_to_original(p_rot, θ_k, W, H) with angle θ_k in the original image.

namespace graspkit {

/// Class channels of an affordance map (entry (v, 3u + c)).
enum class AffordanceChannel : int { kNegative = 0, kPositive = 1, kBackground = 2 };

/// Candidate score computed from a map pixel.
enum class CandidateScore {
  kPositive,  ///< s = p_positive
  kRatio,     ///< s = p_positive / (p_negative + ratio_epsilon)
};

/// Options of candidates_from_maps().
template <typename Scalar = double>
struct CandidateOptions {
  CandidateScore score = CandidateScore::kPositive;  ///< score of a pixel
  Scalar ratio_epsilon = Scalar(1e-6);               ///< ε of kRatio's denominator (finite, > 0)
  int max_candidates = 10;                           ///< k of top-k (≥ 1)
  Scalar min_score = Scalar(0);                      ///< pixels need s > min_score (finite)
  /// Non-maximum suppression: a candidate is suppressed by an already selected one when both
  /// |Δp| ≤ nms_radius (pixels, original frame, ≥ 0) and |Δθ| mod π ≤ nms_angle (radians, in
  /// [0, π/2]; the default π/8 also suppresses the neighbouring bins; π/2 = position only).
  Scalar nms_radius = Scalar(10);
  Scalar nms_angle = Scalar(detail::kPi / 8);
};

/// How the analytic affordance scores a grasp.
enum class AffordanceScore {
  /// positive = the friction-cone margin (min(cos_0, cos_1) − c_μ) / (1 − c_μ) ∈ [0, 1] of an
  /// accepted grasp (1 when both normals lie on the axis; c_μ = 1/sqrt(1 + μ²); 1 when μ = 0),
  /// else 0.
  kAntipodal,
  kFerrariCanny,  ///< positive = ε / ε_max for an accepted grasp (ε_max over all 16 maps), else 0
};

/// Options of analytic_affordance().
template <typename Scalar = double>
struct AnalyticAffordanceOptions {
  AntipodalOptions<Scalar> antipodal;  ///< the test (μ, background, threshold, ...); no refinement
  AffordanceScore score = AffordanceScore::kAntipodal;  ///< scoring rule
  /// Evaluate rotated pixels whose u and v are multiples of `stride` (≥ 1) and copy the result
  /// to the stride × stride block they start (deterministic, stride² fewer evaluations).
  int stride = 1;
  int num_edges = 8;  ///< friction-cone edges of each soft-finger contact (ε only, ≥ 3)
  /// Characteristic length ρ (metres, > 0) dividing torques for ε; default gripper max_opening / 2.
  std::optional<Scalar> torque_length;
};

/// Result of analytic_affordance().
template <typename Scalar = double>
struct AnalyticAffordance {
  /// 16 maps, H × 3W, layout of the file comment (in each bin's rotated frame).
  std::vector<ImageX<Scalar>> maps;
  /// 16 H × W maps of the GraspStatus of each rotated pixel's grasp (as its integer value);
  /// rotated pixels outside the original image are kOutsideImage.
  std::vector<ImageX<std::uint8_t>> status;
  /// 16 H × W maps of ε (kFerrariCanny; 0 where not force closure or not computed); empty for
  /// kAntipodal. ε is computed where both contacts are found and the width fits.
  std::vector<ImageX<Scalar>> epsilon;
  Scalar max_epsilon = 0;  ///< ε_max (kFerrariCanny)
};

namespace detail {

template <typename Scalar>
void check_candidate_options(const CandidateOptions<Scalar>& o, const char* fn) {
  const double e = static_cast<double>(o.ratio_epsilon);
  require(std::isfinite(e) && e > 0, fn, "ratio_epsilon must be finite and > 0, got ", e);
  require(o.max_candidates >= 1, fn, "max_candidates must be >= 1, got ", o.max_candidates);
  require(std::isfinite(static_cast<double>(o.min_score)), fn, "min_score must be finite, got ",
          static_cast<double>(o.min_score));
  const double r = static_cast<double>(o.nms_radius), a = static_cast<double>(o.nms_angle);
  require(std::isfinite(r) && r >= 0, fn, "nms_radius must be finite and >= 0, got ", r);
  require(std::isfinite(a) && a >= 0 && a <= kPi / 2 + 1e-12, fn,
          "nms_angle must be in [0, pi/2] radians, got ", a);
}

template <typename Scalar>
struct MapPixel {
  Scalar score;
  int bin;
  int v;
  int u;
};

}  // namespace detail

/// Top-k grasp candidates from 16 affordance maps (layout of the file comment) with
/// non-maximum suppression. Every pixel with score s > min_score whose centre maps inside the
/// original image (padding of the rotated frame is skipped) is a grasp at p =
/// rotated_to_original(p_rot, θ_k, W, H) with θ = θ_k = k π / 8 ∈ [0, 2π); they are visited by
/// decreasing s (ties: lower bin, then row, then column) and kept unless an already kept
/// candidate lies within nms_radius and nms_angle (see CandidateOptions).
/// @param maps 16 maps of equal size H × 3W (Eigen::Ref: Map over caller buffers, no copy).
/// @return at most max_candidates candidates, best first; fewer (possibly none) when fewer
///         pixels pass.
/// @throws std::invalid_argument if there are not 16 maps, a map is empty, sizes differ, the
///         column count is not a multiple of 3, an entry used by the score is not finite (named by
///         bin, pixel and channel), kRatio meets a negative p_negative, or an option is invalid.
template <typename Scalar>
[[nodiscard]] std::vector<GraspCandidate<Scalar>> candidates_from_maps(
    const std::vector<Eigen::Ref<const ImageX<Scalar>>>& maps,
    const CandidateOptions<detail::type_identity_t<Scalar>>& options = {}) {
  constexpr const char* kFn = "graspkit::candidates_from_maps";
  detail::require(maps.size() == static_cast<std::size_t>(kNumOrientationBins), kFn,
                  "expected 16 maps (one per orientation bin), got ", maps.size());
  detail::check_candidate_options(options, kFn);
  const Eigen::Index rows = maps[0].rows(), cols = maps[0].cols();
  detail::require(rows > 0 && cols > 0, kFn, "map 0 must not be empty, got ", rows, " x ", cols);
  detail::require(cols % 3 == 0, kFn, "maps must be H x 3W (3 interleaved channels), got ", cols,
                  " columns");
  for (int k = 1; k < kNumOrientationBins; ++k) {
    detail::require(maps[k].rows() == rows && maps[k].cols() == cols, kFn, "map ", k, " is ",
                    maps[k].rows(), " x ", maps[k].cols(), ", expected ", rows, " x ", cols,
                    " like map 0");
  }
  const int h = static_cast<int>(rows), w = static_cast<int>(cols / 3);
  const bool ratio = options.score == CandidateScore::kRatio;
  std::vector<detail::MapPixel<Scalar>> pixels;
  for (int k = 0; k < kNumOrientationBins; ++k) {
    const auto& m = maps[k];
    for (int v = 0; v < h; ++v) {
      for (int u = 0; u < w; ++u) {
        const Scalar pos = m(v, 3 * u + 1);
        detail::require(std::isfinite(pos), kFn, "map ", k, " has a non-finite positive entry ",
                        static_cast<double>(pos), " at (u, v) = (", u, ", ", v, ")");
        Scalar s = pos;
        if (ratio) {
          const Scalar neg = m(v, 3 * u);
          detail::require(std::isfinite(neg) && neg >= 0, kFn, "map ", k,
                          " has a negative-class entry that is not finite >= 0: ",
                          static_cast<double>(neg), " at (u, v) = (", u, ", ", v, ")");
          s = pos / (neg + options.ratio_epsilon);
        }
        if (s > options.min_score) pixels.push_back({s, k, v, u});
      }
    }
  }
  std::sort(pixels.begin(), pixels.end(), [](const auto& a, const auto& b) {
    if (a.score != b.score) return a.score > b.score;
    if (a.bin != b.bin) return a.bin < b.bin;
    if (a.v != b.v) return a.v < b.v;
    return a.u < b.u;
  });
  std::vector<GraspCandidate<Scalar>> out;
  const double r2 = static_cast<double>(options.nms_radius) * options.nms_radius;
  const double angle = static_cast<double>(options.nms_angle) + 1e-9;
  for (const auto& px : pixels) {
    if (static_cast<int>(out.size()) >= options.max_candidates) break;
    const double theta = bin_angle(px.bin);
    const Eigen::Vector2d p = rotated_to_original(Eigen::Vector2d(px.u, px.v), theta, w, h);
    if (!(p.x() >= -0.5 && p.x() < w - 0.5 && p.y() >= -0.5 && p.y() < h - 0.5)) continue;
    bool suppressed = false;
    for (const auto& c : out) {
      const double du = p.x() - static_cast<double>(c.u), dv = p.y() - static_cast<double>(c.v);
      if (du * du + dv * dv <= r2 &&
          std::abs(std::remainder(theta - static_cast<double>(c.theta), detail::kPi)) <= angle) {
        suppressed = true;
        break;
      }
    }
    if (suppressed) continue;
    out.push_back({static_cast<Scalar>(p.x()), static_cast<Scalar>(p.y()),
                   static_cast<Scalar>(theta), px.score});
  }
  return out;
}

/// Overload for 16 owned maps (no copy: each is viewed through an Eigen::Ref).
/// @throws std::invalid_argument as the Ref overload.
template <typename Scalar>
[[nodiscard]] std::vector<GraspCandidate<Scalar>> candidates_from_maps(
    const std::vector<ImageX<Scalar>>& maps,
    const CandidateOptions<detail::type_identity_t<Scalar>>& options = {}) {
  std::vector<Eigen::Ref<const ImageX<Scalar>>> refs;
  refs.reserve(maps.size());
  for (const auto& m : maps) refs.emplace_back(m);
  return candidates_from_maps<Scalar>(refs, options);
}

namespace detail {

/// ε of the two-contact soft-finger grasp of an evaluated grasp (contacts found).
template <typename Scalar>
[[nodiscard]] Scalar two_contact_epsilon(const AntipodalGrasp<Scalar>& g,
                                         const ContactModel<Scalar>& model,
                                         const TorqueOptions<Scalar>& torque_base) {
  Matrix3X<Scalar> p(3, 2), n(3, 2);
  p.col(0) = g.contacts[0];
  p.col(1) = g.contacts[1];
  n.col(0) = g.normals[0];
  n.col(1) = g.normals[1];
  TorqueOptions<Scalar> torque = torque_base;
  torque.reference_point = g.centre_3d;
  const Matrix6X<Scalar> w = contact_wrenches(p, n, model, torque);
  return ferrari_canny(w).epsilon;
}

}  // namespace detail

/// Analytic affordance: for every bin k and every rotated pixel p_rot (every `stride`-th), the
/// grasp at p = rotated_to_original(p_rot, θ_k, W, H) with angle θ_k is evaluated by
/// evaluate_grasp() (no refinement) and written to map k at p_rot:
///  - centre outside the image (padding), on missing depth or off the object: background
///    (0, 0, 1);
///  - otherwise (negative, positive, background) = (1 − q, q, 0) with q = the friction-cone margin
///    of an accepted grasp (kAntipodal) or q = ε / ε_max (kFerrariCanny; 0 when ε_max = 0), and
///    q = 0 when rejected.
/// ε (kFerrariCanny) is Ferrari–Canny's Q1 of the two soft-finger contacts (contact_wrenches() +
/// ferrari_canny()): back-projected contacts, inward normals lifted to the camera's x-y plane
/// (the silhouette normals; the top-face 3-D normals would always fail), linearised elliptic
/// model with μ, num_edges and torsional coefficient (2/3) μ a, a = finger_width / 2 (uniform
/// circular patch), torques about the contacts' midpoint divided by ρ = torque_length.
/// Deterministic (single thread, fixed visiting order).
/// @throws std::invalid_argument as evaluate_grasp(), or for stride < 1, num_edges < 3, or
///         torque_length not finite > 0.
template <typename Scalar>
[[nodiscard]] AnalyticAffordance<Scalar> analytic_affordance(
    const CameraIntrinsics<Scalar>& intrinsics,
    const Eigen::Ref<const ImageX<detail::type_identity_t<Scalar>>>& depth,
    const GripperModel<detail::type_identity_t<Scalar>>& gripper = {},
    const AnalyticAffordanceOptions<detail::type_identity_t<Scalar>>& options = {}) {
  constexpr const char* kFn = "graspkit::analytic_affordance";
  const auto cx = detail::make_context<Scalar>(intrinsics, depth, gripper, options.antipodal, kFn);
  detail::require(options.stride >= 1, kFn, "stride must be >= 1, got ", options.stride);
  detail::require(options.num_edges >= 3, kFn, "num_edges must be >= 3, got ", options.num_edges);
  if (options.torque_length) {
    const double rho = static_cast<double>(*options.torque_length);
    detail::require(std::isfinite(rho) && rho > 0, kFn,
                    "torque_length must be finite and > 0, got ", rho);
  }
  const bool use_eps = options.score == AffordanceScore::kFerrariCanny;
  ContactModel<Scalar> model;
  model.type = ContactType::kSoftFinger;
  model.soft_model = SoftFingerModel::kLinearizedElliptic;
  model.friction = options.antipodal.friction;
  model.num_edges = options.num_edges;
  model.torsional_coefficient =
      Scalar(2) / Scalar(3) * options.antipodal.friction * gripper.finger_width / Scalar(2);
  TorqueOptions<Scalar> torque;
  torque.torque_scale = options.torque_length ? *options.torque_length : gripper.max_opening / 2;
  const Scalar cos_mu = cx.cos_mu;
  auto cone_margin = [cos_mu](const AntipodalGrasp<Scalar>& g) {
    const Scalar c = std::min(g.cone_cosines[0], g.cone_cosines[1]);
    if (!(cos_mu < 1)) return Scalar(1);
    return std::clamp((c - cos_mu) / (1 - cos_mu), Scalar(0), Scalar(1));
  };
  const int w = intrinsics.width, h = intrinsics.height, s = options.stride;
  AnalyticAffordance<Scalar> out;
  out.maps.assign(kNumOrientationBins, ImageX<Scalar>::Zero(h, 3 * w));
  out.status.assign(kNumOrientationBins, ImageX<std::uint8_t>::Zero(h, w));
  if (use_eps) out.epsilon.assign(kNumOrientationBins, ImageX<Scalar>::Zero(h, w));
  for (int k = 0; k < kNumOrientationBins; ++k) {
    const double theta = bin_angle(k);
    const Scalar th = static_cast<Scalar>(theta);
    for (int vr = 0; vr < h; vr += s) {
      for (int ur = 0; ur < w; ur += s) {
        const Eigen::Vector2d p = rotated_to_original(Eigen::Vector2d(ur, vr), theta, w, h);
        const AntipodalGrasp<Scalar> g = detail::evaluate_unchecked(
            cx, static_cast<Scalar>(p.x()), static_cast<Scalar>(p.y()), th, Scalar(0));
        Scalar eps = 0;
        if (use_eps && g.contacts_found && g.status != GraspStatus::kTooWide &&
            g.normals_valid[0] && g.normals_valid[1] && g.width_m > 0) {
          eps = detail::two_contact_epsilon(g, model, torque);
        }
        const bool background = g.status == GraspStatus::kOutsideImage ||
                                g.status == GraspStatus::kOnMissingDepth ||
                                g.status == GraspStatus::kCentreOffObject;
        // q: cone margin (kAntipodal) or ε (kFerrariCanny, normalised by ε_max below).
        Scalar q = 0;
        if (g.status == GraspStatus::kAccepted) {
          q = use_eps ? eps : cone_margin(g);
        }
        for (int bv = vr; bv < std::min(h, vr + s); ++bv) {
          for (int bu = ur; bu < std::min(w, ur + s); ++bu) {
            out.status[k](bv, bu) = static_cast<std::uint8_t>(g.status);
            if (use_eps) out.epsilon[k](bv, bu) = eps;
            if (background) {
              out.maps[k](bv, 3 * bu + 2) = 1;
            } else {
              out.maps[k](bv, 3 * bu + 1) = q;
            }
          }
        }
        if (g.status == GraspStatus::kAccepted && eps > out.max_epsilon) out.max_epsilon = eps;
      }
    }
  }
  // Normalise q and fill the negative channel of object pixels.
  const Scalar scale =
      use_eps ? (out.max_epsilon > 0 ? Scalar(1) / out.max_epsilon : Scalar(0)) : Scalar(1);
  for (int k = 0; k < kNumOrientationBins; ++k) {
    ImageX<Scalar>& m = out.maps[k];
    for (int v = 0; v < h; ++v) {
      for (int u = 0; u < w; ++u) {
        if (m(v, 3 * u + 2) != 0) continue;
        const Scalar q = std::min(Scalar(1), m(v, 3 * u + 1) * scale);
        m(v, 3 * u + 1) = q;
        m(v, 3 * u) = 1 - q;
      }
    }
  }
  return out;
}

}  // namespace graspkit
