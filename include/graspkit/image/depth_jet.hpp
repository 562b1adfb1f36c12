#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <type_traits>
#include <vector>

#include "graspkit/core/error.hpp"
#include "graspkit/core/types.hpp"
#include "graspkit/image/detail/image_common.hpp"

/// @file
/// Depth-jet encoding of depth images: normalise over the valid pixels so the highest point of the
/// scene (nearest the camera, smallest depth) maps to x = 1 (red) and the lowest (largest depth)
/// to x = 0 (blue), then colour x with the jet colormap in one of three modes:
///  - kOpenCV: bit-exact with OpenCV 4.6 `cv::applyColorMap(q, COLORMAP_JET)` applied to the
///    8-bit image q = round_half_even(255 x);
///  - kMatplotlib: bit-exact with matplotlib 3.6 `cm.jet(x, bytes=True)`;
///  - kContinuous: the ideal jet J(x) without quantisation of x.
/// Output is interleaved 3-channel, H × 3W row-major (the memory layout of a numpy (H, W, 3) array
/// or a cv::Mat CV_8UC3); channel order RGB (default) or BGR (OpenCV's).
/// See docs/depth_preprocessing.md for the formulas.

namespace graspkit {

/// Jet colouring mode (see the file comment).
enum class JetMode {
  kOpenCV,      ///< OpenCV 4.6 COLORMAP_JET on the round-half-even 8-bit quantisation of x.
  kMatplotlib,  ///< matplotlib 3.6 'jet' (256-entry LUT, index min(floor(256 x), 255)).
  kContinuous,  ///< Ideal jet J(x) of the unquantised x (8-bit output: round_half_even(255 J)).
};

/// Channel order of the interleaved output.
enum class ChannelOrder {
  kRGB,  ///< red, green, blue (numpy / matplotlib / PNG).
  kBGR,  ///< blue, green, red (OpenCV).
};

/// One colour, always given in RGB order regardless of ChannelOrder.
using Rgb8 = std::array<std::uint8_t, 3>;

/// Options of depth_to_jet() and depth_to_jet_float().
struct JetOptions {
  JetMode mode = JetMode::kOpenCV;                  ///< Colouring mode.
  ChannelOrder channel_order = ChannelOrder::kRGB;  ///< Output channel order.
  Rgb8 missing_color = {0, 0, 0};  ///< Colour (RGB) of missing pixels (0 / NaN depth): black.
  /// Depth (metres) mapped to x = 1 (red). NaN (default): the smallest valid depth.
  double near_depth = std::numeric_limits<double>::quiet_NaN();
  /// Depth (metres) mapped to x = 0 (blue). NaN (default): the largest valid depth.
  double far_depth = std::numeric_limits<double>::quiet_NaN();
};

/// Ideal jet colour J(x) = (R, G, B) in [0, 1]³ for x ∈ [0, 1] (clamped outside):
///   R = clamp(min(4x − 1.5, 4.5 − 4x)), G = clamp(min(4x − 0.5, 3.5 − 4x)),
///   B = clamp(min(4x + 0.5, 2.5 − 4x)), clamp to [0, 1].
/// @throws std::invalid_argument if x is NaN.
[[nodiscard]] inline Eigen::Array3d jet_color(double x) {
  detail::require(!std::isnan(x), "graspkit::jet_color", "x must not be NaN");
  x = std::clamp(x, 0.0, 1.0);
  const auto c = [](double t) { return std::clamp(t, 0.0, 1.0); };
  return Eigen::Array3d(c(std::min(4 * x - 1.5, 4.5 - 4 * x)),
                        c(std::min(4 * x - 0.5, 3.5 - 4 * x)),
                        c(std::min(4 * x + 0.5, 2.5 - 4 * x)));
}

/// 256-entry jet lookup table, RGB.
using JetLut = std::array<Rgb8, 256>;

namespace detail {

/// OpenCV 4.6 COLORMAP_JET: entry i = round_half_even(255 J(i / 255)) evaluated exactly (255 J is
/// a multiple of 1/2: 2·255·R = 8i − 765, etc.), except B[159] = 1 (OpenCV's table).
[[nodiscard]] inline JetLut opencv_jet_lut() noexcept {
  JetLut lut{};
  const auto rhe_half = [](int twice) {  // round_half_even(twice / 2), twice clamped to [0, 510]
    twice = std::clamp(twice, 0, 510);
    const int q = twice / 2;
    return static_cast<std::uint8_t>((twice % 2 == 0 || q % 2 == 0) ? q : q + 1);
  };
  for (int i = 0; i < 256; ++i) {
    lut[i] = {rhe_half(std::min(8 * i - 765, 2295 - 8 * i)),
              rhe_half(std::min(8 * i - 255, 1785 - 8 * i)),
              rhe_half(std::min(8 * i + 255, 1275 - 8 * i))};
  }
  lut[159][2] = 1;
  return lut;
}

/// matplotlib 3.6 'jet': its segment data (_cm.py) interpolated like
/// LinearSegmentedColormap._create_lookup_table(256) in float64 (numpy's linspace arithmetic
/// step = 1/255, x_i = i·step, last = 1), then bytes = trunc(255 · value).
[[nodiscard]] inline JetLut matplotlib_jet_lut() noexcept {
  struct Seg {
    int n;
    double x[6], y[6];
  };
  // Anchors (x, y); jet's segments are continuous (y0 = y1 at every anchor).
  const Seg segs[3] = {
      {5, {0.0, 0.35, 0.66, 0.89, 1.0}, {0.0, 0.0, 1.0, 1.0, 0.5}},
      {6, {0.0, 0.125, 0.375, 0.64, 0.91, 1.0}, {0.0, 0.0, 1.0, 1.0, 0.0, 0.0}},
      {5, {0.0, 0.11, 0.34, 0.65, 1.0}, {0.5, 1.0, 1.0, 0.0, 0.0}},
  };
  JetLut lut{};
  const double step = 1.0 / 255.0;
  for (int c = 0; c < 3; ++c) {
    const Seg& s = segs[c];
    double xs[6];
    for (int k = 0; k < s.n; ++k) xs[k] = s.x[k] * 255.0;
    for (int i = 0; i < 256; ++i) {
      double value;
      if (i == 0) {
        value = s.y[0];
      } else if (i == 255) {
        value = s.y[s.n - 1];
      } else {
        const double xi = 255.0 * (i * step);
        int ind = 0;  // searchsorted(xs, xi, side='left')
        while (ind < s.n && xs[ind] < xi) ++ind;
        const double dist = (xi - xs[ind - 1]) / (xs[ind] - xs[ind - 1]);
        value = dist * (s.y[ind] - s.y[ind - 1]) + s.y[ind - 1];
      }
      value = std::clamp(value, 0.0, 1.0);
      lut[i][c] = static_cast<std::uint8_t>(value * 255.0);
    }
  }
  return lut;
}

struct DepthRange {
  double near_depth;
  double far_depth;
  bool any_valid;
};

template <typename Scalar>
[[nodiscard]] DepthRange jet_depth_range(const Eigen::Ref<const ImageX<Scalar>>& depth,
                                         const JetOptions& options, const char* fn) {
  require(depth.rows() > 0 && depth.cols() > 0, fn, "depth image must not be empty, got ",
          depth.rows(), " x ", depth.cols());
  const bool auto_near = std::isnan(options.near_depth);
  const bool auto_far = std::isnan(options.far_depth);
  require(auto_near || std::isfinite(options.near_depth), fn,
          "near_depth must be finite or NaN (auto), got ", options.near_depth);
  require(auto_far || std::isfinite(options.far_depth), fn,
          "far_depth must be finite or NaN (auto), got ", options.far_depth);
  const Scalar inf = std::numeric_limits<Scalar>::infinity();
  Scalar lo = inf;
  Scalar hi = -inf;
  for (Eigen::Index v = 0; v < depth.rows(); ++v) {
    const Scalar* row = depth.data() + v * depth.outerStride();
    bool bad = false;
    Scalar rlo = inf, rhi = -inf;
    if constexpr (std::is_same_v<Scalar, float>) {
      // On the IEEE bit patterns as int32 (integer compares vectorise; float compares do not
      // under -ftrapping-math): positive finite floats are ordered like their patterns.
      constexpr std::int32_t kInfBits = 0x7f800000;
      std::int32_t blo = kInfBits, bhi = 0, nbad = 0;
      for (Eigen::Index u = 0; u < depth.cols(); ++u) {
        std::int32_t b;
        std::memcpy(&b, row + u, sizeof b);
        const std::int32_t mag = b & 0x7fffffff;
        const std::int32_t valid =
            static_cast<std::int32_t>(b > 0) & static_cast<std::int32_t>(b < kInfBits);
        // < 0 (negative, non-zero, not NaN) or +inf
        nbad |= (static_cast<std::int32_t>(b < 0) & static_cast<std::int32_t>(mag != 0) &
                 static_cast<std::int32_t>(mag <= kInfBits)) |
                static_cast<std::int32_t>(b == kInfBits);
        const std::int32_t lo_b = valid ? b : kInfBits;
        const std::int32_t hi_b = valid ? b : 0;
        blo = lo_b < blo ? lo_b : blo;
        bhi = hi_b > bhi ? hi_b : bhi;
      }
      bad = nbad != 0;
      if (blo != kInfBits) {
        std::memcpy(&rlo, &blo, sizeof rlo);
        std::memcpy(&rhi, &bhi, sizeof rhi);
      }
    } else {
      for (Eigen::Index u = 0; u < depth.cols(); ++u) {
        const Scalar z = row[u];
        bad |= (z < 0) | (z == inf);
        if (z > 0 && z < inf) {  // false for 0 and NaN
          rlo = std::min(rlo, z);
          rhi = std::max(rhi, z);
        }
      }
    }
    if (bad) {
      for (Eigen::Index u = 0; u < depth.cols(); ++u) {
        const Scalar z = row[u];
        if (z < 0 || z == inf) {
          throw_invalid_argument(
              fn, cat("depth must be >= 0, finite or NaN, got ", static_cast<double>(z),
                      " at (u, v) = (", u, ", ", v, ")"));
        }
      }
    }
    lo = std::min(lo, rlo);
    hi = std::max(hi, rhi);
  }
  DepthRange r{auto_near ? static_cast<double>(lo) : options.near_depth,
               auto_far ? static_cast<double>(hi) : options.far_depth, lo <= hi};
  if (r.any_valid || (!auto_near && !auto_far)) {
    require(r.near_depth <= r.far_depth, fn, "near_depth (", r.near_depth,
            ") must be <= far_depth (", r.far_depth, ")");
  }
  return r;
}

/// Valid depth for the encoder: finite and > 0 (the range pass has rejected < 0 and +inf).
/// For float, tested on the bit pattern (an integer compare keeps the loops vectorisable).
template <typename Scalar>
[[nodiscard]] inline int jet_valid(Scalar z) noexcept {
  if constexpr (std::is_same_v<Scalar, float>) {
    std::int32_t b;
    std::memcpy(&b, &z, sizeof b);
    return static_cast<int>(b > 0) & static_cast<int>(b < 0x7f800000);
  } else {
    return z > 0 && z < std::numeric_limits<Scalar>::infinity();
  }
}

/// Depth clamp bounds for the encoder loops, as float bit patterns (float) or values (double).
struct JetBounds {
  std::int32_t lo_bits, hi_bits;
  double lo, hi;
};

/// Bounds [lo, hi] ⊇ [near, far] (float: rounded outwards), so that x = (far − z)·s stays within
/// [−1, 256] for every clamped z and converting it to int is defined.
template <typename Scalar>
[[nodiscard]] inline JetBounds jet_bounds(double near_depth, double far_depth) noexcept {
  JetBounds b{0, 0, near_depth, far_depth};
  if constexpr (std::is_same_v<Scalar, float>) {
    float lo = static_cast<float>(near_depth), hi = static_cast<float>(far_depth);
    if (static_cast<double>(lo) > near_depth) lo = std::nextafter(lo, -1.0f);
    if (static_cast<double>(hi) < far_depth)
      hi = std::nextafter(hi, std::numeric_limits<float>::infinity());
    lo = std::max(lo, std::numeric_limits<float>::denorm_min());
    hi = std::max(hi, lo);
    std::memcpy(&b.lo_bits, &lo, sizeof lo);
    std::memcpy(&b.hi_bits, &hi, sizeof hi);
  }
  return b;
}

/// z clamped to the bounds (any input; NaN and ≤ 0 give a bound, the caller masks them).
template <typename Scalar>
[[nodiscard]] inline Scalar jet_clamp(Scalar z, const JetBounds& b) noexcept {
  if constexpr (std::is_same_v<Scalar, float>) {
    std::int32_t bits;
    std::memcpy(&bits, &z, sizeof bits);
    // Positive floats order like their bit patterns; negative ones (and -NaN) are < lo_bits,
    // +NaN patterns are > hi_bits.
    bits = std::min(std::max(bits, b.lo_bits), b.hi_bits);
    float out;
    std::memcpy(&out, &bits, sizeof out);
    return out;
  } else {
    return z > b.lo ? (z < b.hi ? z : static_cast<Scalar>(b.hi)) : static_cast<Scalar>(b.lo);
  }
}

inline void put_rgb(std::uint8_t* dst, const Rgb8& rgb, bool bgr) noexcept {
  dst[0] = rgb[bgr ? 2 : 0];
  dst[1] = rgb[1];
  dst[2] = rgb[bgr ? 0 : 2];
}

}  // namespace detail

/// The 256-entry LUT (RGB) of an 8-bit mode: kOpenCV (OpenCV 4.6 COLORMAP_JET) or kMatplotlib
/// (matplotlib 3.6 'jet' bytes).
/// @throws std::invalid_argument for kContinuous (it has no LUT).
[[nodiscard]] inline JetLut jet_lut(JetMode mode) {
  detail::require(mode != JetMode::kContinuous, "graspkit::jet_lut",
                  "mode kContinuous has no lookup table");
  return mode == JetMode::kOpenCV ? detail::opencv_jet_lut() : detail::matplotlib_jet_lut();
}

/// Normalised height of every pixel: x = (far − z) / (far − near) clamped to [0, 1] (near = the
/// smallest valid depth, far = the largest, unless given in `options`), NaN at missing pixels
/// (0 or NaN depth). When far = near every valid pixel gets x = 0 (matplotlib's Normalize).
/// @throws std::invalid_argument for an empty image, a negative or +inf depth, near > far, or a
///         non-finite explicit near/far.
template <typename Scalar>
[[nodiscard]] ImageX<double> normalized_height(
    const Eigen::Ref<const ImageX<detail::type_identity_t<Scalar>>>& depth,
    const JetOptions& options = {}) {
  const detail::DepthRange r =
      detail::jet_depth_range<Scalar>(depth, options, "graspkit::normalized_height");
  ImageX<double> x(depth.rows(), depth.cols());
  const double span = r.far_depth - r.near_depth;
  for (Eigen::Index v = 0; v < depth.rows(); ++v) {
    for (Eigen::Index u = 0; u < depth.cols(); ++u) {
      const double z = static_cast<double>(depth(v, u));
      x(v, u) = !(z > 0) ? std::numeric_limits<double>::quiet_NaN()
                         : (span > 0 ? std::clamp((r.far_depth - z) / span, 0.0, 1.0) : 0.0);
    }
  }
  return x;
}

/// Encodes an H × W depth image (metres; 0 or NaN = missing) as an 8-bit jet image, H × 3W
/// interleaved (see the file comment). With x = normalized_height() and inv = 1 / (far − near)
/// (x = 0 everywhere when far = near):
///  - kOpenCV: q = round_half_even(clamp((far − z) · (255 · inv), 0, 255)), colour = OpenCV LUT[q];
///  - kMatplotlib: q = min(floor(256 · clamp((far − z) · inv, 0, 1)), 255), colour = matplotlib
///    LUT[q];
///  - kContinuous: round_half_even(255 · J(x)) per channel.
/// Missing pixels get options.missing_color. Accepts Eigen::Map over caller buffers.
/// @throws std::invalid_argument as normalized_height().
template <typename Scalar>
[[nodiscard]] ImageX<std::uint8_t> depth_to_jet(
    const Eigen::Ref<const ImageX<detail::type_identity_t<Scalar>>>& depth,
    const JetOptions& options = {}) {
  constexpr const char* kFn = "graspkit::depth_to_jet";
  const detail::DepthRange r = detail::jet_depth_range<Scalar>(depth, options, kFn);
  const Eigen::Index h = depth.rows();
  const Eigen::Index w = depth.cols();
  ImageX<std::uint8_t> out(h, 3 * w);
  const bool bgr = options.channel_order == ChannelOrder::kBGR;
  const double span = r.far_depth - r.near_depth;
  const double inv = span > 0 ? 1.0 / span : 0.0;
  const double far = r.far_depth;
  // LUT in output channel order, plus the missing colour at index 256.
  std::array<std::uint8_t, 3 * 257 + 1> lut{};
  if (options.mode != JetMode::kContinuous) {
    const JetLut rgb = jet_lut(options.mode);
    for (int i = 0; i < 256; ++i) detail::put_rgb(&lut[3 * i], rgb[i], bgr);
  }
  detail::put_rgb(&lut[3 * 256], options.missing_color, bgr);
  std::vector<int> idx(static_cast<std::size_t>(w));
  const double clamp_lo = r.any_valid ? std::min(r.near_depth, r.far_depth) : 1.0;
  const double clamp_hi = r.any_valid ? r.far_depth : 1.0;
  const detail::JetBounds zbounds = detail::jet_bounds<Scalar>(clamp_lo, clamp_hi);
  // The same LUT as 4-byte words: one load and one (overlapping) 4-byte store per pixel.
  std::array<std::uint32_t, 257> lut4{};
  for (int i = 0; i < 257; ++i) std::memcpy(&lut4[i], &lut[3 * i], 3);
  const auto gather = [&](const int* q, std::uint8_t* dst) {
    for (Eigen::Index u = 0; u + 1 < w; ++u) std::memcpy(dst + 3 * u, &lut4[q[u]], 4);
    std::memcpy(dst + 3 * (w - 1), &lut[3 * q[w - 1]], 3);
  };
  for (Eigen::Index v = 0; v < h; ++v) {
    const Scalar* src = depth.data() + v * depth.outerStride();
    std::uint8_t* dst = out.data() + v * 3 * w;
    switch (options.mode) {
      case JetMode::kOpenCV: {
        const double s = 255.0 * inv;
        // round_half_even(x) for 0 <= x <= 255: adding and subtracting 1.5 · 2^52 rounds to an
        // integer in the default rounding mode (to nearest, ties to even); vectorisable.
        constexpr double kRound = 6755399441055744.0;
        for (Eigen::Index u = 0; u < w; ++u) {
          const Scalar zc = detail::jet_clamp(src[u], zbounds);
          const double x = (far - static_cast<double>(zc)) * s;  // bounded: no UB converting
          const int q = static_cast<int>((x + kRound) - kRound);
          const int qc = std::min(std::max(q, 0), 255);  // = clamping x to [0, 255] first
          const int valid = detail::jet_valid(src[u]);
          idx[u] = qc + (1 - valid) * (256 - qc);  // branch-free: valid ? qc : 256
        }
        gather(idx.data(), dst);
        break;
      }
      case JetMode::kMatplotlib: {
        for (Eigen::Index u = 0; u < w; ++u) {
          const Scalar zc = detail::jet_clamp(src[u], zbounds);
          const double x = (far - static_cast<double>(zc)) * inv;
          const int q = static_cast<int>(256.0 * x);  // truncation = floor for x >= 0
          const int qc = std::min(std::max(q, 0), 255);
          const int valid = detail::jet_valid(src[u]);
          idx[u] = qc + (1 - valid) * (256 - qc);
        }
        gather(idx.data(), dst);
        break;
      }
      case JetMode::kContinuous: {
        for (Eigen::Index u = 0; u < w; ++u) {
          const double z = static_cast<double>(src[u]);
          if (!(z > 0)) {
            std::copy_n(&lut[3 * 256], 3, dst + 3 * u);
            continue;
          }
          const Eigen::Array3d j = jet_color(std::clamp((far - z) * inv, 0.0, 1.0));
          const Rgb8 rgb = {static_cast<std::uint8_t>(std::nearbyint(255.0 * j[0])),
                            static_cast<std::uint8_t>(std::nearbyint(255.0 * j[1])),
                            static_cast<std::uint8_t>(std::nearbyint(255.0 * j[2]))};
          detail::put_rgb(dst + 3 * u, rgb, bgr);
        }
        break;
      }
    }
  }
  return out;
}

/// Continuous jet encoding as floats in [0, 1]: H × 3W interleaved, pixel (v, u) channel c at
/// (v, 3u + c) in options.channel_order, J(x) with x = normalized_height() (options.mode is
/// ignored). Missing pixels get options.missing_color / 255.
/// @throws std::invalid_argument as normalized_height().
template <typename Scalar>
[[nodiscard]] ImageX<float> depth_to_jet_float(
    const Eigen::Ref<const ImageX<detail::type_identity_t<Scalar>>>& depth,
    const JetOptions& options = {}) {
  constexpr const char* kFn = "graspkit::depth_to_jet_float";
  const detail::DepthRange r = detail::jet_depth_range<Scalar>(depth, options, kFn);
  const Eigen::Index h = depth.rows();
  const Eigen::Index w = depth.cols();
  ImageX<float> out(h, 3 * w);
  const bool bgr = options.channel_order == ChannelOrder::kBGR;
  const double span = r.far_depth - r.near_depth;
  const double inv = span > 0 ? 1.0 / span : 0.0;
  const Rgb8& m = options.missing_color;
  for (Eigen::Index v = 0; v < h; ++v) {
    for (Eigen::Index u = 0; u < w; ++u) {
      const double z = static_cast<double>(depth(v, u));
      Eigen::Array3d c;
      if (z > 0) {
        c = jet_color(std::clamp((r.far_depth - z) * inv, 0.0, 1.0));
      } else {
        c = Eigen::Array3d(m[0], m[1], m[2]) / 255.0;
      }
      out(v, 3 * u) = static_cast<float>(bgr ? c[2] : c[0]);
      out(v, 3 * u + 1) = static_cast<float>(c[1]);
      out(v, 3 * u + 2) = static_cast<float>(bgr ? c[0] : c[2]);
    }
  }
  return out;
}

}  // namespace graspkit
