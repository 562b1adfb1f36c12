#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

#include "graspkit/core/error.hpp"
#include "graspkit/core/types.hpp"
#include "graspkit/image/detail/image_common.hpp"
#include "graspkit/image/detail/labels_raster.hpp"
#include "graspkit/image/rotation.hpp"

/// @file
/// Training labels for pixel-wise grasp networks (Zeng et al. 2018; MetaGrasp, Cai et al. 2019):
/// per orientation bin a float value map and a class map, with optional Gaussian augmentation
/// along the grasp axis, plus the class-balancing weights of the weighted cross-entropy.
///
/// Conventions (docs/labels.md, docs/conventions.md): images are row-major H × W, pixel (u, v) =
/// (column, row), u right, v down, pixel centres at integers. A grasp angle θ is measured from +u
/// toward +v. Bin k ∈ 0..15 has θ_k = k π / 8; its rotated frame is p_rot = c + R(−θ_k)(p − c)
/// with c = ((W − 1) / 2, (H − 1) / 2) (graspkit/image/rotation.hpp), so the bin's grasps are
/// horizontal there. Every map of bin k lives in that rotated frame.
///
/// Label definition, per bin b and grasp g binned into b (k = b mod 8):
///  1. the contacts of g are mapped with original_to_rotated(·, θ_k); for b ≥ 8 the result is
///     reflected through c (p ↦ 2c − p, which equals original_to_rotated(·, θ_b) since
///     R(θ + π) = −R(θ)), so the maps of bins k and k + 8 are exact half turns of each other;
///  2. the rotated axis is projected onto the horizontal line through the rotated centre (the
///     bin's grasp direction): centre (u_c, v_c), half-length h = |u_2 − u_1| / 2 (≥ 0.98 w / 2);
///  3. the labelled pixels are the columns u = u_0 + d, u_0 = floor(u_c + ½), |d| ≤ h (at least the
///     centre column), in `thickness` rows starting at floor(v_c − (thickness − 1)/2 + ½);
///  4. value(u, v) = q · exp(−x² / (2σ²)), x = d / h (0 at the centre pixel, ≈ ±1 at the
///     contacts), q the normalised quality; overlapping grasps keep the maximum;
///  5. class: background where the rotated object mask is 0 (padding included), else positive when
///     labelled with value ≥ threshold and value > 0, negative when labelled otherwise, ignore
///     when not labelled. The value map is 0 on every pixel that is not a labelled object pixel.

namespace graspkit {

/// Per-pixel class of a label map (the integer stored in LabelMaps::classes).
enum class ClassLabel : std::uint8_t {
  kNegative = 0,    ///< Labelled object pixel whose value is below the threshold (PNG red).
  kPositive = 1,    ///< Labelled object pixel with value ≥ threshold and > 0 (PNG green).
  kBackground = 2,  ///< Not an object pixel, or padding of the rotation (PNG blue).
  kIgnore = 3,      ///< Object pixel without a label: weight 0 in the loss (PNG black).
};

/// Number of ClassLabel values.
inline constexpr int kNumClassLabels = 4;

static_assert(static_cast<std::uint8_t>(ClassLabel::kNegative) == detail::kLabelNegative &&
                  static_cast<std::uint8_t>(ClassLabel::kPositive) == detail::kLabelPositive &&
                  static_cast<std::uint8_t>(ClassLabel::kBackground) == detail::kLabelBackground &&
                  static_cast<std::uint8_t>(ClassLabel::kIgnore) == detail::kLabelIgnore,
              "ClassLabel values must match the rasteriser's constants");

/// How make_label_maps() maps the raw qualities of one scene to [0, 1].
enum class QualityNormalization {
  kMinMax,       ///< (q − min) / (max − min); all equal: 1 if the common value is > 0, else 0.
  kDivideByMax,  ///< q / max; all 0: 0.
  kNone,         ///< Used as given (already in [0, 1]).
};

/// Shape of the label drawn for one grasp.
enum class LabelProfile {
  kGaussian,     ///< The segment between the contacts with the Gaussian profile (default).
  kCenterPixel,  ///< Only the centre column (no augmentation, Zeng et al.), value = q.
};

/// Default σ of the Gaussian profile, in units of the half-length: the contacts (x = ±1) get 1 %
/// of the centre value, exp(−1 / (2σ²)) = 0.01, σ = 1 / sqrt(2 ln 100) ≈ 0.32951.
inline constexpr double kDefaultLabelSigma = 0.3295051144911304;

/// A parallel-jaw grasp in pixel coordinates of the original (unrotated) image.
///
/// The contacts are center ∓ (width / 2) (cos θ, sin θ); θ and θ + π are the same grasp, but with
/// LabelOptions::symmetric = false the label goes only into the bin nearest θ itself.
template <typename Scalar = double>
struct ImageGrasp {
  Eigen::Matrix<Scalar, 2, 1> center = Eigen::Matrix<Scalar, 2, 1>::Zero();  ///< (u, v), pixels.
  Scalar angle = 0;  ///< Axis angle θ from +u toward +v, radians (any finite value).
  Scalar width = 0;  ///< Distance between the two contacts, pixels (> 0).

  /// The grasp whose contacts are `p1` and `p2` (pixels): centre = midpoint, θ = atan2(Δv, Δu)
  /// (from p1 toward p2), width = |p2 − p1|.
  /// @throws std::invalid_argument if a coordinate is not finite or p1 == p2.
  [[nodiscard]] static ImageGrasp from_contacts(const Eigen::Matrix<Scalar, 2, 1>& p1,
                                                const Eigen::Matrix<Scalar, 2, 1>& p2) {
    constexpr const char* kFn = "graspkit::ImageGrasp::from_contacts";
    detail::require_finite(p1, kFn, "p1");
    detail::require_finite(p2, kFn, "p2");
    const Eigen::Matrix<Scalar, 2, 1> d = p2 - p1;
    const Scalar w = d.norm();
    detail::require(w > 0, kFn, "contacts must differ, got p1 = p2 = (", p1.x(), ", ", p1.y(), ")");
    ImageGrasp g;
    g.center = (p1 + p2) / Scalar(2);
    g.angle = std::atan2(d.y(), d.x());
    g.width = w;
    return g;
  }

  /// Contact `i` (0 or 1): center − (width / 2) a for i = 0, center + (width / 2) a for i = 1,
  /// with a = (cos θ, sin θ).
  /// @throws std::invalid_argument if i is not 0 or 1.
  [[nodiscard]] Eigen::Matrix<Scalar, 2, 1> contact(int i) const {
    detail::require(i == 0 || i == 1, "graspkit::ImageGrasp::contact", "i must be 0 or 1, got ", i);
    const Eigen::Matrix<Scalar, 2, 1> a(std::cos(angle), std::sin(angle));
    const Scalar s = (i == 0 ? Scalar(-0.5) : Scalar(0.5)) * width;
    return center + s * a;
  }
};

/// Double-precision image grasp.
using ImageGraspd = ImageGrasp<double>;
/// Single-precision image grasp.
using ImageGraspf = ImageGrasp<float>;

/// Options of make_label_maps(); the defaults are the documented label definition.
template <typename Scalar = double>
struct LabelOptions {
  /// Gaussian (default) or centre pixel only.
  LabelProfile profile = LabelProfile::kGaussian;
  /// σ of exp(−x² / 2σ²) in units of the half-length (> 0); default: 1 % at the contacts.
  Scalar sigma = static_cast<Scalar>(kDefaultLabelSigma);
  /// Number of rows of the label band, ≥ 1 (default 1 px).
  int thickness = 1;
  /// Label each grasp in bins k and k + 8 (true, default) or only in its nearest bin.
  bool symmetric = true;
  /// Normalisation of the scene's qualities (default min-max).
  QualityNormalization normalization = QualityNormalization::kMinMax;
  /// Class threshold on the value; default (nullopt): label_threshold() of the normalised
  /// qualities (the lower median). When set: finite, in [0, 1].
  std::optional<Scalar> threshold;
};

/// Label maps of one scene, all in the rotated frames of the 16 orientation bins.
template <typename Scalar = double>
struct LabelMaps {
  int width = 0;   ///< W (columns).
  int height = 0;  ///< H (rows).
  /// 16 value maps (index = bin), H × W: q · profile on labelled object pixels, 0 elsewhere.
  std::vector<ImageX<Scalar>> values;
  /// 16 class maps (index = bin), H × W, ClassLabel values as integers 0..3.
  std::vector<ImageX<std::uint8_t>> classes;
  /// The scene's normalised qualities, one per grasp (input order).
  VectorX<Scalar> normalized_qualities;
  /// Nearest bin angle_to_bin(θ) of each grasp (0..15); with symmetric labels the grasp is also
  /// drawn into (bin + 8) mod 16.
  std::vector<int> bins;
  /// The class threshold used; nullopt when there are no grasps (then no pixel is labelled).
  std::optional<Scalar> threshold;
};

/// Class counts and the balancing weights of the adaptive weighted cross-entropy.
struct ClassWeights {
  /// Pixels per class, indexed by ClassLabel (negative, positive, background, ignore).
  std::array<std::int64_t, kNumClassLabels> counts{};
  /// λ_c = (N_neg + N_pos + N_bg) / N_c for the three loss classes, 0 for an empty class;
  /// λ_ignore = 0 always.
  std::array<double, kNumClassLabels> weights{};
};

namespace detail {

/// Normalised copy of `q` (already validated finite and in [0, 1]).
template <typename Derived>
[[nodiscard]] VectorX<typename Derived::Scalar> labels_normalize(
    const Eigen::MatrixBase<Derived>& q, QualityNormalization normalization) {
  using Scalar = typename Derived::Scalar;
  VectorX<Scalar> out = q;
  if (q.size() == 0 || normalization == QualityNormalization::kNone) return out;
  const Scalar lo = q.minCoeff();
  const Scalar hi = q.maxCoeff();
  if (normalization == QualityNormalization::kDivideByMax) {
    if (hi > 0) {
      for (Eigen::Index i = 0; i < q.size(); ++i) out(i) = std::min(Scalar(1), q(i) / hi);
    } else {
      out.setZero();
    }
    return out;
  }
  if (hi > lo) {
    const Scalar range = hi - lo;
    for (Eigen::Index i = 0; i < q.size(); ++i) {
      out(i) = std::clamp((q(i) - lo) / range, Scalar(0), Scalar(1));
    }
  } else {
    out.setConstant(hi > 0 ? Scalar(1) : Scalar(0));
  }
  return out;
}

}  // namespace detail

/// Normalises the qualities of one scene to [0, 1] (see QualityNormalization).
/// @param qualities N raw qualities (a vector expression), each finite and in [0, 1] (e.g.
///        Ferrari–Canny ε).
/// @return N normalised qualities.
/// @throws std::invalid_argument naming the index and value of a quality that is not finite or
///         outside [0, 1].
template <typename Derived>
[[nodiscard]] VectorX<typename Derived::Scalar> normalize_qualities(
    const Eigen::MatrixBase<Derived>& qualities,
    QualityNormalization normalization = QualityNormalization::kMinMax) {
  constexpr const char* kFn = "graspkit::normalize_qualities";
  detail::labels_check_qualities(qualities, kFn);
  return detail::labels_normalize(qualities, normalization);
}

/// Default class threshold of a scene: the median of the normalised qualities; for an even count
/// the lower of the two middle values (the ⌊(N − 1)/2⌋-th smallest). With the ≥ rule a grasp at
/// the threshold is positive, so at least ⌈N/2⌉ (N odd) or N/2 + 1 (N even) of the grasps are
/// positive at their centre pixel (unless it is background).
/// @param normalized N ≥ 1 normalised qualities (a vector expression).
/// @throws std::invalid_argument if `normalized` is empty or has an entry that is not finite.
template <typename Derived>
[[nodiscard]] typename Derived::Scalar label_threshold(
    const Eigen::MatrixBase<Derived>& normalized) {
  constexpr const char* kFn = "graspkit::label_threshold";
  detail::require(normalized.size() > 0, kFn, "needs at least one quality, got 0");
  detail::require_finite(normalized, kFn, "normalized");
  return detail::labels_lower_median(normalized);
}

/// Rasterises the training labels of one scene into the 16 orientation bins, reusing the storage
/// of `out` (no allocation when `out` already holds maps of this size: use it in a data-generation
/// loop). Same result as the returning overload; see it for the parameters.
/// @throws std::invalid_argument as the returning overload (`out` is then unspecified).
template <typename Scalar>
void make_label_maps(const std::vector<ImageGrasp<Scalar>>& grasps,
                     const Eigen::Ref<const VectorX<detail::type_identity_t<Scalar>>>& qualities,
                     int width, int height,
                     const Eigen::Ref<const ImageX<std::uint8_t>>& object_mask,
                     const LabelOptions<Scalar>& options, LabelMaps<Scalar>& out) {
  constexpr const char* kFn = "graspkit::make_label_maps";
  detail::require(width > 0, kFn, "width must be > 0, got ", width);
  detail::require(height > 0, kFn, "height must be > 0, got ", height);
  detail::require(object_mask.rows() == height && object_mask.cols() == width, kFn,
                  "object_mask must be height x width = ", height, " x ", width, ", got ",
                  object_mask.rows(), " x ", object_mask.cols());
  detail::require(static_cast<Eigen::Index>(grasps.size()) == qualities.size(), kFn,
                  "grasps and qualities must have the same size, got ", grasps.size(), " and ",
                  qualities.size());
  const double sigma = static_cast<double>(options.sigma);
  detail::require(std::isfinite(sigma) && sigma > 0, kFn, "sigma must be finite and > 0, got ",
                  sigma);
  detail::require(options.thickness >= 1, kFn, "thickness must be >= 1, got ", options.thickness);
  if (options.threshold) {
    const double t = static_cast<double>(*options.threshold);
    detail::require(std::isfinite(t) && t >= 0 && t <= 1, kFn,
                    "threshold must be finite and in [0, 1], got ", t);
  }
  for (std::size_t i = 0; i < grasps.size(); ++i) {
    const ImageGrasp<Scalar>& g = grasps[i];
    const double cu = static_cast<double>(g.center.x());
    const double cv = static_cast<double>(g.center.y());
    detail::require(std::isfinite(cu) && std::isfinite(cv), kFn, "grasps[", i,
                    "].center must be finite, got (", cu, ", ", cv, ")");
    const double a = static_cast<double>(g.angle);
    detail::require(std::isfinite(a), kFn, "grasps[", i, "].angle must be finite, got ", a);
    const double w = static_cast<double>(g.width);
    detail::require(std::isfinite(w) && w > 0, kFn, "grasps[", i,
                    "].width must be finite and > 0, got ", w);
  }
  detail::labels_check_qualities(qualities, kFn);

  out.width = width;
  out.height = height;
  out.normalized_qualities = detail::labels_normalize(qualities, options.normalization);
  out.threshold.reset();
  if (!grasps.empty()) {
    out.threshold = options.threshold ? *options.threshold
                                      : detail::labels_lower_median(out.normalized_qualities);
  }
  const Scalar threshold = out.threshold.value_or(Scalar(1));
  constexpr int kHalf = kNumOrientationBins / 2;

  // Class maps start as background / ignore from the rotated mask (bins 0..7: rotate_image with
  // nearest interpolation, padding 0; bins 8..15: their half turn); value maps start at 0.
  out.values.resize(kNumOrientationBins);
  out.classes.resize(kNumOrientationBins);
  for (int k = 0; k < kNumOrientationBins; ++k) {
    out.values[static_cast<std::size_t>(k)].setZero(height, width);
    out.classes[static_cast<std::size_t>(k)].resize(height, width);
  }
  for (int k = 0; k < kHalf; ++k) {
    const RotatedImage<std::uint8_t> rot =
        rotate_image<std::uint8_t>(object_mask, bin_angle(k), Interpolation::kNearest, 0);
    detail::labels_classes_from_mask(rot.image, out.classes[static_cast<std::size_t>(k)],
                                     out.classes[static_cast<std::size_t>(k + kHalf)]);
  }

  // Draw every grasp (max of the values; the first label of a pixel replaces "ignore"), then
  // classify the drawn pixels from their final values.
  out.bins.resize(grasps.size());
  std::vector<Scalar> profile;
  std::vector<detail::LabelSegment> segments;
  segments.reserve(2 * grasps.size());
  const bool center_only = options.profile == LabelProfile::kCenterPixel;
  for (std::size_t i = 0; i < grasps.size(); ++i) {
    const ImageGrasp<Scalar>& g = grasps[i];
    const double theta = static_cast<double>(g.angle);
    const int bin = angle_to_bin(theta);
    out.bins[i] = bin;
    const int k = bin % kHalf;
    detail::LabelSegment seg = detail::labels_segment(
        static_cast<double>(g.center.x()), static_cast<double>(g.center.y()), theta,
        static_cast<double>(g.width), bin_angle(k), width, height, options.thickness, center_only);
    if (seg.empty) continue;
    detail::labels_gaussian_profile(seg, out.normalized_qualities(static_cast<Eigen::Index>(i)),
                                    sigma, profile);
    for (int half_turn = 0; half_turn < 2; ++half_turn) {
      const int b = k + half_turn * kHalf;
      if (!options.symmetric && b != bin) continue;
      seg.bin = b;
      seg.mirrored = half_turn == 1;
      detail::labels_draw(seg, profile, out.values[static_cast<std::size_t>(b)],
                          out.classes[static_cast<std::size_t>(b)]);
      segments.push_back(seg);
    }
  }
  for (const detail::LabelSegment& seg : segments) {
    detail::labels_classify(seg, threshold, out.values[static_cast<std::size_t>(seg.bin)],
                            out.classes[static_cast<std::size_t>(seg.bin)]);
  }
}

/// Rasterises the training labels of one scene into the 16 orientation bins (see the file
/// comment and docs/labels.md for the exact definition).
///
/// @param grasps N grasps in pixel coordinates of the original W × H image (they may extend past
///        the border; pixels outside the image are clipped).
/// @param qualities N raw qualities in [0, 1], one per grasp (normalised with
/// options.normalization).
/// @param width W, height H: the image size (> 0).
/// @param object_mask H × W, non-zero on object pixels; rotated per bin with nearest-neighbour
///        interpolation (as rotate_image; bins 8..15 are the half turns of bins 0..7), padded
///        pixels are background.
/// @return 16 value and class maps (bin order) plus the normalised qualities, bins and threshold.
/// @throws std::invalid_argument (message naming the value) if width or height ≤ 0, the mask is
///         not H × W, grasps and qualities differ in size, a grasp has a non-finite centre or
///         angle or a width that is not finite and > 0, a quality is not finite or outside [0, 1],
///         sigma is not finite and > 0, thickness < 1, or a given threshold is not in [0, 1].
template <typename Scalar>
[[nodiscard]] LabelMaps<Scalar> make_label_maps(
    const std::vector<ImageGrasp<Scalar>>& grasps,
    const Eigen::Ref<const VectorX<detail::type_identity_t<Scalar>>>& qualities, int width,
    int height, const Eigen::Ref<const ImageX<std::uint8_t>>& object_mask,
    const LabelOptions<Scalar>& options = {}) {
  LabelMaps<Scalar> out;
  make_label_maps(grasps, qualities, width, height, object_mask, options, out);
  return out;
}

/// Counts the classes of label maps and returns the balancing weights
/// λ_c = (N_neg + N_pos + N_bg) / N_c (0 for an empty class; ignore pixels get weight 0).
/// @param class_maps class maps (e.g. LabelMaps::classes of one scene or of a batch), any sizes.
/// @throws std::invalid_argument naming the map, pixel and value of an entry outside 0..3.
[[nodiscard]] inline ClassWeights class_weights(
    const std::vector<ImageX<std::uint8_t>>& class_maps) {
  constexpr const char* kFn = "graspkit::class_weights";
  ClassWeights cw;
  for (std::size_t m = 0; m < class_maps.size(); ++m) {
    detail::labels_count(class_maps[m], m, true, kFn, cw.counts);
  }
  cw.weights = detail::labels_weights(cw.counts);
  return cw;
}

/// class_weights() of a single class map.
/// @throws std::invalid_argument naming the pixel and value of an entry outside 0..3.
[[nodiscard]] inline ClassWeights class_weights(
    const Eigen::Ref<const ImageX<std::uint8_t>>& class_map) {
  constexpr const char* kFn = "graspkit::class_weights";
  ClassWeights cw;
  detail::labels_count(class_map, 0, false, kFn, cw.counts);
  cw.weights = detail::labels_weights(cw.counts);
  return cw;
}

/// Per-pixel loss weights of a class map: weight(v, u) = weights.weights[class(v, u)] (0 on
/// ignore pixels).
/// @return H × W float map.
/// @throws std::invalid_argument naming the pixel and value of an entry outside 0..3.
[[nodiscard]] inline ImageX<float> class_weight_map(
    const Eigen::Ref<const ImageX<std::uint8_t>>& class_map, const ClassWeights& weights) {
  constexpr const char* kFn = "graspkit::class_weight_map";
  ImageX<float> out(class_map.rows(), class_map.cols());
  for (Eigen::Index v = 0; v < class_map.rows(); ++v) {
    for (Eigen::Index u = 0; u < class_map.cols(); ++u) {
      const int c = class_map(v, u);
      detail::require(c < kNumClassLabels, kFn, "class_map(", v, ", ", u,
                      ") must be a ClassLabel 0..3, got ", c);
      out(v, u) = static_cast<float>(weights.weights[static_cast<std::size_t>(c)]);
    }
  }
  return out;
}

/// RGB colour of a class in the conventional label PNG (Zeng et al.; MetaGrasp): negative
/// (255, 0, 0), positive (0, 255, 0), background (0, 0, 255), ignore (0, 0, 0).
[[nodiscard]] constexpr std::array<std::uint8_t, 3> label_color(ClassLabel c) noexcept {
  switch (c) {
    case ClassLabel::kNegative:
      return {255, 0, 0};
    case ClassLabel::kPositive:
      return {0, 255, 0};
    case ClassLabel::kBackground:
      return {0, 0, 255};
    default:
      return {0, 0, 0};
  }
}

/// Converts a class map to the conventional label colours (label_color()).
/// @return H × 3W row-major bytes, pixel (v, u) at columns 3u, 3u + 1, 3u + 2 = (R, G, B): the
///         interleaved RGB8 layout of a PNG row (and of a numpy H × W × 3 array).
/// @throws std::invalid_argument naming the pixel and value of an entry outside 0..3.
[[nodiscard]] inline ImageX<std::uint8_t> label_map_to_rgb(
    const Eigen::Ref<const ImageX<std::uint8_t>>& class_map) {
  constexpr const char* kFn = "graspkit::label_map_to_rgb";
  ImageX<std::uint8_t> rgb(class_map.rows(), 3 * class_map.cols());
  for (Eigen::Index v = 0; v < class_map.rows(); ++v) {
    for (Eigen::Index u = 0; u < class_map.cols(); ++u) {
      const int c = class_map(v, u);
      detail::require(c < kNumClassLabels, kFn, "class_map(", v, ", ", u,
                      ") must be a ClassLabel 0..3, got ", c);
      const auto col = label_color(static_cast<ClassLabel>(c));
      rgb(v, 3 * u) = col[0];
      rgb(v, 3 * u + 1) = col[1];
      rgb(v, 3 * u + 2) = col[2];
    }
  }
  return rgb;
}

}  // namespace graspkit
