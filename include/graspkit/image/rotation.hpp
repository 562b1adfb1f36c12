#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>
#include <vector>

#include "graspkit/core/error.hpp"
#include "graspkit/core/types.hpp"
#include "graspkit/image/detail/image_common.hpp"

/// @file
/// Rotation of depth images and label maps into the 16 grasp-orientation bins, with exact
/// pixel-coordinate mapping between the rotated and the original frame.
///
/// Conventions (docs/depth_preprocessing.md): pixel (u, v) = (column, row), u right, v down,
/// pixel centres at integer coordinates. Angles θ are measured from +u toward +v (clockwise on
/// screen). The rotation centre is c = ((W − 1) / 2, (H − 1) / 2). The rotated image for angle θ
/// has the SAME size W × H and shows the original so that a grasp at angle θ in the original is
/// horizontal (parallel to +u) in the rotated image:
///   p_rot = c + R(−θ) (p − c),   p = c + R(θ) (p_rot − c),   R(a) = [cos a, −sin a; sin a, cos a].
/// Bin k ∈ 0..15 has θ_k = k π / 8; a parallel-jaw grasp at θ equals the one at θ + π, so bins k
/// and k + 8 describe the same grasp (their images differ by a half turn).
///
/// Multiples of π/2 use exact cos/sin ∈ {0, ±1}; rotations by multiples of π (any size) and by odd
/// multiples of π/2 when W − H is even are then pure pixel permutations (bit-exact, both
/// interpolations). When W − H is odd a quarter turn about c maps pixel centres to half-pixel
/// positions: nearest rounds half up (floor(x + 0.5)), bilinear averages the two neighbours.

namespace graspkit {

/// Number of grasp-orientation bins (θ_k = k π / 8, k = 0..15).
inline constexpr int kNumOrientationBins = 16;

/// Interpolation of rotate_image().
enum class Interpolation {
  kNearest,   ///< Nearest pixel (round half up): for label maps and masks; values are copied.
  kBilinear,  ///< Bilinear over the valid (finite, non-zero) neighbours: for depth images.
};

/// Angle of orientation bin `k`: k π / 8 radians.
/// @throws std::invalid_argument if k is outside 0..15.
[[nodiscard]] inline double bin_angle(int k) {
  detail::require(k >= 0 && k < kNumOrientationBins, "graspkit::bin_angle",
                  "bin must be in 0..15, got ", k);
  return k * (detail::kPi / 8);
}

/// Nearest orientation bin of angle `theta` (radians, any value): round(θ / (π/8)) mod 16, in
/// 0..15 (never 16: θ ≥ 15.5 π/8 wraps to bin 0). Ties round half up. Note that a grasp at θ is the
/// same as at θ + π, i.e. bins k and (k + 8) mod 16 are the same grasp.
/// @throws std::invalid_argument if theta is not finite.
[[nodiscard]] inline int angle_to_bin(double theta) {
  detail::require(std::isfinite(theta), "graspkit::angle_to_bin", "theta must be finite, got ",
                  theta);
  const double q = std::floor(theta / (detail::kPi / 8) + 0.5);
  const double m = std::fmod(q, static_cast<double>(kNumOrientationBins));
  int k = static_cast<int>(m);
  if (k < 0) k += kNumOrientationBins;
  return k % kNumOrientationBins;
}

namespace detail {

/// (cos θ, sin θ), exact (0, ±1) when θ is within 1e-12 (relative to a quarter turn) of a
/// multiple of π/2, so quarter turns are pure pixel permutations.
struct CosSin {
  double c;
  double s;
};

[[nodiscard]] inline CosSin exact_cos_sin(double theta) noexcept {
  const double q = theta / (kPi / 2);
  const double n = std::nearbyint(q);
  if (std::abs(q - n) <= 1e-12) {
    double m = std::fmod(n, 4.0);
    if (m < 0) m += 4.0;
    switch (static_cast<int>(m)) {
      case 0:
        return {1.0, 0.0};
      case 1:
        return {0.0, 1.0};
      case 2:
        return {-1.0, 0.0};
      default:
        return {0.0, -1.0};
    }
  }
  return {std::cos(theta), std::sin(theta)};
}

/// Samples ur ∈ [0, w) of a row with source (u0 + ur c, v0 + ur s) inside the half-open box
/// [ulo, uhi) × [vlo, vhi): one interval [*lo, *hi] (empty: *lo > *hi). Solved analytically,
/// then the ends are settled with the exact predicate (the set is convex along the row).
inline void row_interval(double u0, double v0, double c, double s, double ulo, double uhi,
                         double vlo, double vhi, int w, int* lo, int* hi) {
  const auto in = [&](int ur) {
    const double pu = u0 + ur * c, pv = v0 + ur * s;
    return pu >= ulo && pu < uhi && pv >= vlo && pv < vhi;
  };
  double flo = 0, fhi = w - 1;
  const auto clip = [&](double p0, double dp, double pmin, double pmax) {
    if (dp > 0) {
      flo = std::max(flo, (pmin - p0) / dp);
      fhi = std::min(fhi, (pmax - p0) / dp);
    } else if (dp < 0) {
      flo = std::max(flo, (pmax - p0) / dp);
      fhi = std::min(fhi, (pmin - p0) / dp);
    } else if (!(p0 >= pmin && p0 < pmax)) {
      fhi = -2;
    }
  };
  clip(u0, c, ulo, uhi);
  clip(v0, s, vlo, vhi);
  *lo = w;
  *hi = -1;
  if (!(flo <= fhi + 2)) return;
  int a = std::clamp(static_cast<int>(std::ceil(flo)), 0, w - 1);
  int b = std::clamp(static_cast<int>(std::floor(fhi)), 0, w - 1);
  while (a > 0 && in(a - 1)) --a;
  while (a < w && !in(a)) ++a;
  while (b < w - 1 && in(b + 1)) ++b;
  while (b >= a && !in(b)) --b;
  if (b >= a) {
    *lo = a;
    *hi = b;
  }
}

inline void check_rotation_args(const char* fn, double theta, int width, int height) {
  require(std::isfinite(theta), fn, "theta must be finite, got ", theta);
  require(width > 0, fn, "width must be > 0, got ", width);
  require(height > 0, fn, "height must be > 0, got ", height);
}

}  // namespace detail

/// Maps pixel coordinates of the image rotated by `theta` (size width × height) back to the
/// original image: p = c + R(θ) (p_rot − c). Exact inverse of original_to_rotated() up to
/// rounding (< 1e-12 px for images below 10⁴ px).
/// @throws std::invalid_argument if theta or uv_rot is not finite, or width/height ≤ 0.
[[nodiscard]] inline Eigen::Vector2d rotated_to_original(const Eigen::Vector2d& uv_rot,
                                                         double theta, int width, int height) {
  constexpr const char* kFn = "graspkit::rotated_to_original";
  detail::check_rotation_args(kFn, theta, width, height);
  detail::require_finite(uv_rot, kFn, "uv_rot");
  const detail::CosSin cs = detail::exact_cos_sin(theta);
  const double cu = 0.5 * (width - 1);
  const double cv = 0.5 * (height - 1);
  const double du = uv_rot.x() - cu;
  const double dv = uv_rot.y() - cv;
  return Eigen::Vector2d(cu + cs.c * du - cs.s * dv, cv + cs.s * du + cs.c * dv);
}

/// Maps pixel coordinates of the original image (size width × height) into the image rotated by
/// `theta`: p_rot = c + R(−θ) (p − c). A grasp axis at angle θ becomes parallel to +u.
/// @throws std::invalid_argument if theta or uv is not finite, or width/height ≤ 0.
[[nodiscard]] inline Eigen::Vector2d original_to_rotated(const Eigen::Vector2d& uv, double theta,
                                                         int width, int height) {
  constexpr const char* kFn = "graspkit::original_to_rotated";
  detail::check_rotation_args(kFn, theta, width, height);
  detail::require_finite(uv, kFn, "uv");
  const detail::CosSin cs = detail::exact_cos_sin(theta);
  const double cu = 0.5 * (width - 1);
  const double cv = 0.5 * (height - 1);
  const double du = uv.x() - cu;
  const double dv = uv.y() - cv;
  return Eigen::Vector2d(cu + cs.c * du + cs.s * dv, cv - cs.s * du + cs.c * dv);
}

/// Result of rotate_image(): the rotated image and the mask of padded pixels.
template <typename Scalar>
struct RotatedImage {
  /// H × W rotated image (same size as the input).
  ImageX<Scalar> image;
  /// H × W, 1 where the rotated pixel maps outside the original image (its nearest original
  /// pixel centre is out of range) and was set to the pad value, else 0.
  ImageX<std::uint8_t> padded;
};

/// Rotates an H × W row-major image by `theta` (radians, the grasp angle to make horizontal, see
/// the file comment) into an image of the same size.
///
/// Output pixel p_rot samples the original at p = c + R(θ)(p_rot − c). It is padding (value
/// `pad_value`, padded = 1) when round(p) is outside the image, i.e. p ∉ [−½, W − ½) × [−½, H − ½).
/// Otherwise:
///  - kNearest copies the pixel at (floor(u + ½), floor(v + ½)) (labels, masks, any scalar);
///  - kBilinear (floating-point only) averages the 2 × 2 neighbours with bilinear weights,
///    ignoring missing neighbours (0 or non-finite) and renormalising the weights; neighbours
///    beyond the border (within the half-pixel band) are replaced by the border pixel. A pixel
///    whose neighbours with non-zero weight are all missing is missing (0) in the output. Quarter
///    turns whose samples are pixel centres (half turns, or W − H even) copy pixels as is (0 and
///    NaN included): pure permutations for both interpolations.
/// The scalar type is deduced from `pad_value` (or give it explicitly: rotate_image<float>(...)).
/// Accepts Eigen::Map over caller buffers without copying.
/// @throws std::invalid_argument for an empty image, non-finite theta, or kBilinear on an integral
///         image.
template <typename Scalar>
[[nodiscard]] RotatedImage<Scalar> rotate_image(
    const Eigen::Ref<const ImageX<detail::type_identity_t<Scalar>>>& image, double theta,
    Interpolation interpolation, Scalar pad_value) {
  constexpr const char* kFn = "graspkit::rotate_image";
  detail::require(image.rows() > 0 && image.cols() > 0, kFn, "image must not be empty, got ",
                  image.rows(), " x ", image.cols());
  detail::require(std::isfinite(theta), kFn, "theta must be finite, got ", theta);
  const bool bilinear = interpolation == Interpolation::kBilinear;
  detail::require(!bilinear || std::is_floating_point_v<Scalar>, kFn,
                  "bilinear interpolation needs a floating-point image (use kNearest for labels)");
  const int w = static_cast<int>(image.cols());
  const int h = static_cast<int>(image.rows());
  RotatedImage<Scalar> out;
  out.image.resize(h, w);
  out.padded.resize(h, w);
  const detail::CosSin cs = detail::exact_cos_sin(theta);
  const double cu = 0.5 * (w - 1);
  const double cv = 0.5 * (h - 1);
  const double umax = w - 0.5;
  const double vmax = h - 0.5;
  const Scalar* src = image.data();
  const Eigen::Index stride = image.outerStride();
  // Quarter turns with integral sample positions (W - H even, or a half turn): pure copies.
  const bool quarter = (cs.c == 0 || cs.s == 0);
  const bool integral = quarter && (cs.c != 0 || (w - h) % 2 == 0);
  const bool copy = !bilinear || integral;
  std::vector<int> offs;  // per-row scratch of the bilinear interior
  const bool int_offsets = (static_cast<double>(h) + 1) * static_cast<double>(stride) < 2e9;
  std::vector<Scalar> fx, fy;
  for (int vr = 0; vr < h; ++vr) {
    // Source of (0, vr); moving one pixel along u_rot moves the source by (c, s).
    const double dv = vr - cv;
    const double u0 = cu + cs.c * (-cu) - cs.s * dv;
    const double v0 = cv + cs.s * (-cu) + cs.c * dv;
    Scalar* dst = out.image.data() + static_cast<Eigen::Index>(vr) * w;
    std::uint8_t* pad = out.padded.data() + static_cast<Eigen::Index>(vr) * w;
    int lo = 0, hi = 0;
    detail::row_interval(u0, v0, cs.c, cs.s, -0.5, umax, -0.5, vmax, w, &lo, &hi);
    if (hi < lo) {
      lo = w;
      hi = w - 1;
    }
    for (int ur = 0; ur < lo; ++ur) {
      dst[ur] = pad_value;
      pad[ur] = 1;
    }
    for (int ur = hi + 1; ur < w; ++ur) {
      dst[ur] = pad_value;
      pad[ur] = 1;
    }
    std::fill(pad + lo, pad + hi + 1, std::uint8_t{0});
    if (copy) {
      const int n_in = hi - lo + 1;
      if (int_offsets && n_in > 0) {
        // Offsets first (a vectorisable loop), then gathers.
        if (static_cast<int>(offs.size()) < n_in) offs.resize(n_in);
        int* off = offs.data();
        const int istride = static_cast<int>(stride);
        for (int t = 0; t < n_in; ++t) {
          // The same expression as the inside test (no out-of-range rounding); floor(p + 0.5)
          // by truncation of a positive number (p + 1.5 > 0 inside).
          const int ur = lo + t;
          int x = static_cast<int>(u0 + ur * cs.c + 1.5) - 1;
          int y = static_cast<int>(v0 + ur * cs.s + 1.5) - 1;
          x = std::min(std::max(x, 0), w - 1);  // guards the rounding of p + 1.5
          y = std::min(std::max(y, 0), h - 1);
          off[t] = y * istride + x;
        }
        for (int t = 0; t < n_in; ++t) dst[lo + t] = src[off[t]];
      } else {
        for (int ur = lo; ur <= hi; ++ur) {
          const Eigen::Index x = std::clamp<Eigen::Index>(
              static_cast<Eigen::Index>(u0 + ur * cs.c + 1.5) - 1, 0, w - 1);
          const Eigen::Index y = std::clamp<Eigen::Index>(
              static_cast<Eigen::Index>(v0 + ur * cs.s + 1.5) - 1, 0, h - 1);
          dst[ur] = src[y * stride + x];
        }
      }
      continue;
    }
    if constexpr (std::is_floating_point_v<Scalar>) {
      // Interior samples (all four neighbours inside: p ∈ [0, W − 1) × [0, H − 1)) need no clamp.
      int ilo = 0, ihi = -1;
      detail::row_interval(u0, v0, cs.c, cs.s, 0.0, w - 1.0, 0.0, h - 1.0, w, &ilo, &ihi);
      if (ihi < ilo || ilo < lo || ihi > hi) {
        ilo = hi + 1;
        ihi = hi;
      }
      const auto sample = [&](int ur, bool clamp) {
        const double pu = u0 + ur * cs.c;
        const double pv = v0 + ur * cs.s;
        // floor by truncation of a positive number (p + 1 > 0 inside).
        const int x0 = static_cast<int>(pu + 1.0) - 1;
        const int y0 = static_cast<int>(pv + 1.0) - 1;
        const Scalar ax = static_cast<Scalar>(pu - x0);
        const Scalar ay = static_cast<Scalar>(pv - y0);
        int xa = x0, xb = x0 + 1;
        const Scalar* ra;
        const Scalar* rb;
        if (clamp) {
          xa = std::max(x0, 0);
          xb = std::min(x0 + 1, w - 1);
          ra = src + std::max(y0, 0) * stride;
          rb = src + std::min(y0 + 1, h - 1) * stride;
        } else {
          ra = src + y0 * stride;
          rb = ra + stride;
        }
        const Scalar z00 = ra[xa], z01 = ra[xb], z10 = rb[xa], z11 = rb[xb];
        if (z00 != 0 && z01 != 0 && z10 != 0 && z11 != 0 && std::isfinite(z00 + z01 + z10 + z11)) {
          const Scalar top = z00 + ax * (z01 - z00);
          const Scalar bottom = z10 + ax * (z11 - z10);
          return top + ay * (bottom - top);
        }
        const Scalar w00 = (1 - ax) * (1 - ay), w01 = ax * (1 - ay);
        const Scalar w10 = (1 - ax) * ay, w11 = ax * ay;
        Scalar sum = 0, wsum = 0;
        const Scalar zs[4] = {z00, z01, z10, z11};
        const Scalar ws[4] = {w00, w01, w10, w11};
        for (int i = 0; i < 4; ++i) {
          if (ws[i] > 0 && !detail::depth_missing(zs[i])) {
            sum += ws[i] * zs[i];
            wsum += ws[i];
          }
        }
        return wsum > 0 ? sum / wsum : Scalar(0);
      };
      for (int ur = lo; ur < ilo; ++ur) dst[ur] = sample(ur, true);
      // Interior: coordinates first (a vectorisable loop), then gathers.
      const int n_in = ihi - ilo + 1;
      if (n_in > 0 && !int_offsets) {
        for (int ur = ilo; ur <= ihi; ++ur) dst[ur] = sample(ur, false);
      } else if (n_in > 0) {
        if (static_cast<int>(offs.size()) < n_in) {
          offs.resize(n_in);
          fx.resize(n_in);
          fy.resize(n_in);
        }
        int* off = offs.data();
        Scalar* ax = fx.data();
        Scalar* ay = fy.data();
        for (int t = 0; t < n_in; ++t) {
          // The same expression as the interior test, so 0 <= p < W - 1 holds here.
          const double pu = u0 + (ilo + t) * cs.c;
          const double pv = v0 + (ilo + t) * cs.s;
          const int x0 = static_cast<int>(pu);  // p >= 0 in the interior: truncation = floor
          const int y0 = static_cast<int>(pv);
          ax[t] = static_cast<Scalar>(pu - x0);
          ay[t] = static_cast<Scalar>(pv - y0);
          off[t] = y0 * static_cast<int>(stride) + x0;
        }
        Scalar* out_row = dst + ilo;
        for (int t = 0; t < n_in; ++t) {
          const Scalar* ra = src + off[t];
          const Scalar* rb = ra + stride;
          const Scalar z00 = ra[0], z01 = ra[1], z10 = rb[0], z11 = rb[1];
          if (z00 != 0 && z01 != 0 && z10 != 0 && z11 != 0 &&
              std::isfinite(z00 + z01 + z10 + z11)) {
            const Scalar top = z00 + ax[t] * (z01 - z00);
            const Scalar bottom = z10 + ax[t] * (z11 - z10);
            out_row[t] = top + ay[t] * (bottom - top);
          } else {
            out_row[t] = sample(ilo + t, false);
          }
        }
      }
      for (int ur = ihi + 1; ur <= hi; ++ur) dst[ur] = sample(ur, true);
    }
  }
  return out;
}

/// Rotates an image into orientation bin `k` (θ = k π / 8); see rotate_image().
/// @throws std::invalid_argument as rotate_image(), or if k is outside 0..15.
template <typename Scalar>
[[nodiscard]] RotatedImage<Scalar> rotate_image_to_bin(
    const Eigen::Ref<const ImageX<detail::type_identity_t<Scalar>>>& image, int k,
    Interpolation interpolation, Scalar pad_value) {
  detail::require(k >= 0 && k < kNumOrientationBins, "graspkit::rotate_image_to_bin",
                  "bin must be in 0..15, got ", k);
  return rotate_image<Scalar>(image, bin_angle(k), interpolation, pad_value);
}

namespace detail {

template <typename Scalar>
[[nodiscard]] double background_depth_impl(const Eigen::Ref<const ImageX<Scalar>>& depth,
                                           double bin_width) {
  constexpr const char* kFn = "graspkit::background_depth";
  require(depth.rows() > 0 && depth.cols() > 0, kFn, "depth image must not be empty, got ",
          depth.rows(), " x ", depth.cols());
  require(std::isfinite(bin_width) && bin_width > 0, kFn, "bin_width must be finite and > 0, got ",
          bin_width);
  double lo = std::numeric_limits<double>::infinity();
  double hi = -lo;
  Eigen::Index n_valid = 0;
  for (Eigen::Index v = 0; v < depth.rows(); ++v) {
    for (Eigen::Index u = 0; u < depth.cols(); ++u) {
      const double z = static_cast<double>(depth(v, u));
      if (!(z > 0) || !std::isfinite(z)) continue;
      lo = std::min(lo, z);
      hi = std::max(hi, z);
      ++n_valid;
    }
  }
  require(n_valid > 0, kFn, "depth image has no valid (finite, > 0) pixel");
  const double base = std::floor(lo / bin_width);
  const double span = std::floor(hi / bin_width) - base + 1;
  require(span <= 1 << 24, kFn, "depth range / bin_width too large: ", span, " bins");
  const std::size_t nbins = static_cast<std::size_t>(span);
  std::vector<int> count(nbins, 0);
  std::vector<double> sum(nbins, 0.0);
  for (Eigen::Index v = 0; v < depth.rows(); ++v) {
    for (Eigen::Index u = 0; u < depth.cols(); ++u) {
      const double z = static_cast<double>(depth(v, u));
      if (!(z > 0) || !std::isfinite(z)) continue;
      const double b = std::floor(z / bin_width) - base;
      const std::size_t i = std::min(nbins - 1, static_cast<std::size_t>(std::max(0.0, b)));
      ++count[i];
      sum[i] += z;
    }
  }
  std::size_t best = 0;
  for (std::size_t i = 1; i < nbins; ++i) {
    if (count[i] >= count[best]) best = i;  // ties: the farther bin (background)
  }
  return sum[best] / count[best];
}

}  // namespace detail

/// Background (table) depth of a depth image: the mode of the valid depths (finite, > 0),
/// histogrammed in bins [j·bin_width, (j+1)·bin_width) (default 1 mm); returns the mean of the
/// depths in the most populated bin (ties: the farther bin). Use it as the pad value of a
/// rotated depth image (never 0, which would read as missing or as an obstacle).
/// @throws std::invalid_argument for an empty image, an image without a valid depth, or a
///         non-positive bin_width.
[[nodiscard]] inline double background_depth(const Eigen::Ref<const ImageX<float>>& depth,
                                             double bin_width = 1e-3) {
  return detail::background_depth_impl<float>(depth, bin_width);
}

/// Double-precision overload of background_depth().
[[nodiscard]] inline double background_depth(const Eigen::Ref<const ImageX<double>>& depth,
                                             double bin_width = 1e-3) {
  return detail::background_depth_impl<double>(depth, bin_width);
}

namespace detail {
template <typename Scalar>
[[nodiscard]] RotatedImage<Scalar> rotate_depth_impl(const Eigen::Ref<const ImageX<Scalar>>& depth,
                                                     double theta) {
  const Scalar pad = static_cast<Scalar>(background_depth(depth));
  return rotate_image<Scalar>(depth, theta, Interpolation::kBilinear, pad);
}
}  // namespace detail

/// Rotates a depth image (metres; 0/NaN = missing) by `theta` with bilinear interpolation
/// (missing neighbours ignored) and adaptive padding: padded pixels get background_depth(depth)
/// (the table depth), never 0.
/// @throws std::invalid_argument as rotate_image() and background_depth().
[[nodiscard]] inline RotatedImage<float> rotate_depth(const Eigen::Ref<const ImageX<float>>& depth,
                                                      double theta) {
  return detail::rotate_depth_impl<float>(depth, theta);
}

/// Double-precision overload of rotate_depth().
[[nodiscard]] inline RotatedImage<double> rotate_depth(
    const Eigen::Ref<const ImageX<double>>& depth, double theta) {
  return detail::rotate_depth_impl<double>(depth, theta);
}

}  // namespace graspkit
