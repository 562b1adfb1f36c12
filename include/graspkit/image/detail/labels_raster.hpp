#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "graspkit/core/error.hpp"
#include "graspkit/core/types.hpp"
#include "graspkit/image/rotation.hpp"

/// @file
/// Internals of graspkit/image/labels.hpp (no public API).

namespace graspkit {

namespace detail {

/// Throws unless every quality is finite and in [0, 1].
template <typename Derived>
void labels_check_qualities(const Eigen::MatrixBase<Derived>& qualities, const char* fn) {
  for (Eigen::Index i = 0; i < qualities.size(); ++i) {
    const double q = static_cast<double>(qualities(i));
    require(std::isfinite(q) && q >= 0 && q <= 1, fn, "qualities[", i,
            "] must be finite and in [0, 1], got ", q);
  }
}

/// The ⌊(N − 1)/2⌋-th smallest entry (N ≥ 1): the median, the lower middle one for even N.
template <typename Derived>
[[nodiscard]] typename Derived::Scalar labels_lower_median(const Eigen::MatrixBase<Derived>& v) {
  std::vector<typename Derived::Scalar> s(static_cast<std::size_t>(v.size()));
  for (Eigen::Index i = 0; i < v.size(); ++i) s[static_cast<std::size_t>(i)] = v(i);
  const auto mid = s.begin() + (static_cast<std::ptrdiff_t>(s.size()) - 1) / 2;
  std::nth_element(s.begin(), mid, s.end());
  return *mid;
}

/// One grasp's label band in the canonical frame of bin k = bin mod 8, clipped to the image.
struct LabelSegment {
  double u0 = 0;            ///< Centre column floor(u_c + ½).
  double h = 0;             ///< Half-length |u_2 − u_1| / 2 of the projected axis, pixels.
  bool empty = true;        ///< No pixel of the band inside the image.
  int u_lo = 0, u_hi = -1;  ///< Clipped columns (inclusive).
  int v_lo = 0, v_hi = -1;  ///< Clipped rows (inclusive).
  int bin = 0;              ///< Bin drawn into (set by the caller).
  bool mirrored = false;    ///< Drawn at its half turn (bins 8..15).
};

constexpr std::uint8_t kLabelNegative = 0;
constexpr std::uint8_t kLabelPositive = 1;
constexpr std::uint8_t kLabelBackground = 2;
constexpr std::uint8_t kLabelIgnore = 3;

/// Class maps of a rotated mask: kLabelIgnore where `rotated` (H × W, from rotate_image with
/// nearest interpolation and pad value 0) is non-zero (object), kLabelBackground where it is 0
/// (background or padding); `half_turn` receives the same map turned by π (flat index N − 1 − i).
inline void labels_classes_from_mask(const ImageX<std::uint8_t>& rotated,
                                     ImageX<std::uint8_t>& classes,
                                     ImageX<std::uint8_t>& half_turn) {
  classes.resize(rotated.rows(), rotated.cols());
  half_turn.resize(rotated.rows(), rotated.cols());
  const Eigen::Index n = rotated.size();
  const std::uint8_t* src = rotated.data();
  std::uint8_t* dst = classes.data();
  std::uint8_t* rev = half_turn.data() + (n - 1);
  for (Eigen::Index i = 0; i < n; ++i) {
    const std::uint8_t c = src[i] != 0 ? kLabelIgnore : kLabelBackground;
    dst[i] = c;
    rev[-i] = c;
  }
}

/// The band of a grasp with centre (cu, cv), angle theta and width w (pixels, original image) in
/// the frame of the bin with angle theta_k: the contacts are mapped with original_to_rotated and
/// projected onto the horizontal line through their midpoint. `center_only` keeps the centre
/// column only.
[[nodiscard]] inline LabelSegment labels_segment(double cu, double cv, double theta, double w,
                                                 double theta_k, int width, int height,
                                                 int thickness, bool center_only) {
  const double hu = 0.5 * w * std::cos(theta);
  const double hv = 0.5 * w * std::sin(theta);
  const Eigen::Vector2d p1 =
      original_to_rotated(Eigen::Vector2d(cu - hu, cv - hv), theta_k, width, height);
  const Eigen::Vector2d p2 =
      original_to_rotated(Eigen::Vector2d(cu + hu, cv + hv), theta_k, width, height);
  LabelSegment s;
  const double uc = 0.5 * (p1.x() + p2.x());
  const double vc = 0.5 * (p1.y() + p2.y());
  s.h = 0.5 * std::abs(p2.x() - p1.x());
  s.u0 = std::floor(uc + 0.5);
  const double reach = center_only ? 0.0 : std::floor(s.h);
  const double v_first = std::floor(vc - 0.5 * (thickness - 1) + 0.5);
  const double v_last = v_first + (thickness - 1);
  const double u_first = s.u0 - reach;
  const double u_last = s.u0 + reach;
  if (!(v_last >= 0 && v_first <= height - 1 && u_last >= 0 && u_first <= width - 1)) return s;
  s.empty = false;
  s.u_lo = static_cast<int>(std::max(u_first, 0.0));
  s.u_hi = static_cast<int>(std::min(u_last, width - 1.0));
  s.v_lo = static_cast<int>(std::max(v_first, 0.0));
  s.v_hi = static_cast<int>(std::min(v_last, height - 1.0));
  return s;
}

/// Values q · exp(−x² / 2σ²), x = (u − u0) / h, of the columns u_lo..u_hi of `s` into `out`
/// (the centre column gets exactly q).
template <typename Scalar>
void labels_gaussian_profile(const LabelSegment& s, Scalar q, double sigma,
                             std::vector<Scalar>& out) {
  out.clear();
  if (s.empty) return;
  const double qd = static_cast<double>(q);
  const double k = -0.5 / (sigma * sigma);
  for (int u = s.u_lo; u <= s.u_hi; ++u) {
    const double d = u - s.u0;
    if (d == 0) {
      out.push_back(q);
    } else {
      const double x = d / s.h;
      out.push_back(static_cast<Scalar>(qd * std::exp(k * x * x)));
    }
  }
}

/// Draws the band `s` with per-column values `profile` into bin `s.bin`'s maps (at its half turn
/// about the image centre, flat index N − 1 − i, when `s.mirrored`): background pixels are
/// skipped, the first label of an ignore pixel sets its value and marks it labelled
/// (kLabelNegative), later labels keep the maximum.
template <typename Scalar>
void labels_draw(const LabelSegment& s, const std::vector<Scalar>& profile, ImageX<Scalar>& values,
                 ImageX<std::uint8_t>& classes) {
  const Eigen::Index w = values.cols();
  const Eigen::Index last = values.size() - 1;
  Scalar* val = values.data();
  std::uint8_t* cls = classes.data();
  for (int v = s.v_lo; v <= s.v_hi; ++v) {
    const Eigen::Index row = static_cast<Eigen::Index>(v) * w;
    for (int u = s.u_lo; u <= s.u_hi; ++u) {
      const Eigen::Index i = s.mirrored ? last - (row + u) : row + u;
      const std::uint8_t c = cls[i];
      if (c == kLabelBackground) continue;
      const Scalar x = profile[static_cast<std::size_t>(u - s.u_lo)];
      if (c == kLabelIgnore) {
        val[i] = x;
        cls[i] = kLabelNegative;
      } else if (x > val[i]) {
        val[i] = x;
      }
    }
  }
}

/// Classifies the labelled pixels of band `s` from their final values: positive when
/// value ≥ threshold and value > 0, else negative.
template <typename Scalar>
void labels_classify(const LabelSegment& s, Scalar threshold, const ImageX<Scalar>& values,
                     ImageX<std::uint8_t>& classes) {
  const Eigen::Index w = values.cols();
  const Eigen::Index last = values.size() - 1;
  const Scalar* val = values.data();
  std::uint8_t* cls = classes.data();
  for (int v = s.v_lo; v <= s.v_hi; ++v) {
    const Eigen::Index row = static_cast<Eigen::Index>(v) * w;
    for (int u = s.u_lo; u <= s.u_hi; ++u) {
      const Eigen::Index i = s.mirrored ? last - (row + u) : row + u;
      if (cls[i] == kLabelBackground) continue;
      const Scalar x = val[i];
      cls[i] = (x >= threshold && x > 0) ? kLabelPositive : kLabelNegative;
    }
  }
}

/// Adds the class counts of `map` to `counts`; throws for an entry outside 0..3 (named
/// class_maps[index](v, u) when `indexed`, else class_map(v, u)).
inline void labels_count(const Eigen::Ref<const ImageX<std::uint8_t>>& map, std::size_t index,
                         bool indexed, const char* fn, std::array<std::int64_t, 4>& counts) {
  std::array<std::int64_t, 256> hist{};
  for (Eigen::Index v = 0; v < map.rows(); ++v) {
    const std::uint8_t* row = map.data() + v * map.outerStride();
    for (Eigen::Index u = 0; u < map.cols(); ++u) ++hist[row[u]];
  }
  for (int c = 4; c < 256; ++c) {
    if (hist[static_cast<std::size_t>(c)] == 0) continue;
    for (Eigen::Index v = 0; v < map.rows(); ++v) {
      for (Eigen::Index u = 0; u < map.cols(); ++u) {
        if (map(v, u) != c) continue;
        if (indexed) {
          throw_invalid_argument(fn, cat("class_maps[", index, "](", v, ", ", u,
                                         ") must be a ClassLabel 0..3, got ", c));
        }
        throw_invalid_argument(
            fn, cat("class_map(", v, ", ", u, ") must be a ClassLabel 0..3, got ", c));
      }
    }
  }
  for (std::size_t c = 0; c < 4; ++c) counts[c] += hist[c];
}

/// λ_c = (N_0 + N_1 + N_2) / N_c for c < 3 (0 when N_c = 0), λ_3 = 0.
inline std::array<double, 4> labels_weights(const std::array<std::int64_t, 4>& counts) {
  const double total = static_cast<double>(counts[0] + counts[1] + counts[2]);
  std::array<double, 4> w{};
  for (std::size_t c = 0; c < 3; ++c) {
    w[c] = counts[c] > 0 ? total / static_cast<double>(counts[c]) : 0.0;
  }
  w[3] = 0.0;
  return w;
}

}  // namespace detail
}  // namespace graspkit
