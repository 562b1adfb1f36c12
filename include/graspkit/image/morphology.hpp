#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <limits>
#include <type_traits>
#include <vector>

#include "graspkit/core/error.hpp"
#include "graspkit/core/types.hpp"
#include "graspkit/image/detail/image_common.hpp"

/// @file
/// Grey-scale morphology on row-major images: dilation (max filter), erosion (min filter),
/// closing and opening.
///
/// Rectangular kernels are separable (a column pass, then a row pass): up to 9 pixels by direct
/// vectorised running extrema, larger by the van Herk / Gil–Werman algorithm (van Herk 1992, Gil
/// and Werman 1993; about three comparisons per pixel and pass, independent of the kernel size).
/// Arbitrary small structuring elements (cross, diamond, custom) use a direct loop over their
/// "on" offsets. Kernels are centred (odd sizes); pixels outside the image are ignored (as if
/// they held −∞ for dilation, +∞ for erosion), so the border is never darkened or brightened by
/// padding.

namespace graspkit {

/// Shape of a structuring element built by structuring_element().
enum class KernelShape {
  kRectangle,  ///< All size × size pixels.
  kCross,      ///< Centre row and centre column (|du| = 0 or |dv| = 0).
  kDiamond,    ///< |du| + |dv| ≤ size / 2 (the L1 ball; Ku et al.'s 5 × 5 diamond).
};

/// Odd size × size structuring element (1 = on). @throws std::invalid_argument unless size is
/// odd and ≥ 1.
[[nodiscard]] inline ImageX<std::uint8_t> structuring_element(KernelShape shape, int size) {
  detail::require(size >= 1 && size % 2 == 1, "graspkit::structuring_element",
                  "size must be odd and >= 1, got ", size);
  const int r = size / 2;
  ImageX<std::uint8_t> k(size, size);
  for (int dv = -r; dv <= r; ++dv) {
    for (int du = -r; du <= r; ++du) {
      bool on = true;
      if (shape == KernelShape::kCross) on = du == 0 || dv == 0;
      if (shape == KernelShape::kDiamond) on = std::abs(du) + std::abs(dv) <= r;
      k(dv + r, du + r) = on ? 1 : 0;
    }
  }
  return k;
}

namespace detail {

template <typename Scalar>
void check_morphology_input(const Eigen::Ref<const ImageX<Scalar>>& img, const char* fn) {
  require(img.rows() > 0 && img.cols() > 0, fn, "image must not be empty, got ", img.rows(), " x ",
          img.cols());
  if constexpr (std::is_floating_point_v<Scalar>) {
    for (Eigen::Index v = 0; v < img.rows(); ++v) {
      const Scalar* row = img.data() + v * img.outerStride();
      int nan = 0;
      for (Eigen::Index u = 0; u < img.cols(); ++u) {  // no early exit: vectorisable
        if constexpr (std::is_same_v<Scalar, float>) {
          std::int32_t b;
          std::memcpy(&b, row + u, sizeof b);
          nan |= static_cast<int>((b & 0x7fffffff) > 0x7f800000);
        } else {
          nan |= static_cast<int>(std::isnan(row[u]));
        }
      }
      if (!nan) continue;
      for (Eigen::Index u = 0; u < img.cols(); ++u) {
        if (std::isnan(row[u])) {
          throw_invalid_argument(fn, cat("image has a NaN at (u, v) = (", u, ", ", v,
                                         "); replace missing values first"));
        }
      }
    }
  }
}

inline void check_kernel_size(int kw, int kh, const char* fn) {
  require(kw >= 1 && kw % 2 == 1, fn, "kernel width must be odd and >= 1, got ", kw);
  require(kh >= 1 && kh % 2 == 1, fn, "kernel height must be odd and >= 1, got ", kh);
}

/// 1-D van Herk / Gil–Werman running extremum of window k (odd) over n samples of `in`
/// (contiguous), written to `out`. `buf`, `g`, `h` are scratch of size ≥ n + 2k. Op is max or
/// min, `pad` its identity.
template <typename T, typename Op>
void vhgw_row(const T* in, T* out, int n, int k, T pad, Op op, T* buf, T* g, T* h) {
  const int r = k / 2;
  const int m = n + 2 * r;             // padded length; padded index j <-> sample j - r
  const int mm = (m + k - 1) / k * k;  // rounded up to whole blocks
  std::fill(buf, buf + r, pad);
  std::copy_n(in, n, buf + r);
  std::fill(buf + r + n, buf + mm, pad);
  for (int b = 0; b < mm; b += k) {
    const int e = b + k;
    g[b] = buf[b];
    for (int j = b + 1; j < e; ++j) g[j] = op(g[j - 1], buf[j]);
    h[e - 1] = buf[e - 1];
    for (int j = e - 2; j >= b; --j) h[j] = op(h[j + 1], buf[j]);
  }
  // Window over padded [i, i + k - 1] for output i: suffix of one block + prefix of the next.
  for (int i = 0; i < n; ++i) out[i] = op(h[i], g[i + k - 1]);
}

/// Vertical pass of van Herk / Gil–Werman, on strips of up to 64 columns (small scratch that
/// stays in cache; vectorisable inner loops over the strip).
template <typename T, typename Op>
void vhgw_columns(const T* in_data, Eigen::Index in_stride, ImageX<T>& out, int k, T pad, Op op) {
  constexpr int kStrip = 64;
  const int h = static_cast<int>(out.rows());
  const int w = static_cast<int>(out.cols());
  const std::size_t stride = static_cast<std::size_t>(in_stride);
  const int r = k / 2;
  const int m = h + 2 * r;             // padded length; padded row j <-> row j - r
  const int mm = (m + k - 1) / k * k;  // whole blocks
  std::vector<T> g(static_cast<std::size_t>(mm) * kStrip),
      hh(static_cast<std::size_t>(mm) * kStrip);
  for (int u0 = 0; u0 < w; u0 += kStrip) {
    const int sw = std::min(kStrip, w - u0);
    const auto src = [&](int j, int du) {
      return (j >= r && j < h + r) ? in_data[static_cast<std::size_t>(j - r) * stride + u0 + du]
                                   : pad;
    };
    for (int b = 0; b < mm; b += k) {
      const int e = b + k;
      T* gb = g.data() + static_cast<std::size_t>(b) * kStrip;
      for (int du = 0; du < sw; ++du) gb[du] = src(b, du);
      for (int j = b + 1; j < e; ++j) {
        T* dst = g.data() + static_cast<std::size_t>(j) * kStrip;
        const T* prev = dst - kStrip;
        if (j >= r && j < h + r) {
          const T* row = in_data + static_cast<std::size_t>(j - r) * stride + u0;
          for (int du = 0; du < sw; ++du) dst[du] = op(prev[du], row[du]);
        } else {
          for (int du = 0; du < sw; ++du) dst[du] = op(prev[du], pad);
        }
      }
      T* he = hh.data() + static_cast<std::size_t>(e - 1) * kStrip;
      for (int du = 0; du < sw; ++du) he[du] = src(e - 1, du);
      for (int j = e - 2; j >= b; --j) {
        T* dst = hh.data() + static_cast<std::size_t>(j) * kStrip;
        const T* next = dst + kStrip;
        if (j >= r && j < h + r) {
          const T* row = in_data + static_cast<std::size_t>(j - r) * stride + u0;
          for (int du = 0; du < sw; ++du) dst[du] = op(next[du], row[du]);
        } else {
          for (int du = 0; du < sw; ++du) dst[du] = op(next[du], pad);
        }
      }
    }
    for (int i = 0; i < h; ++i) {
      const T* a = hh.data() + static_cast<std::size_t>(i) * kStrip;
      const T* c = g.data() + static_cast<std::size_t>(i + k - 1) * kStrip;
      T* dst = out.data() + static_cast<std::size_t>(i) * w + u0;
      for (int du = 0; du < sw; ++du) dst[du] = op(a[du], c[du]);
    }
  }
}

/// Kernels up to this size use direct (vectorised) running extrema, larger ones van Herk /
/// Gil–Werman.
inline constexpr int kDirectKernelMax = 9;

template <typename T, typename Op>
[[nodiscard]] ImageX<T> rect_filter(const Eigen::Ref<const ImageX<T>>& img, int kw, int kh, T pad,
                                    Op op) {
  // Columns first into the output, then rows in place: one image-sized allocation.
  const int h = static_cast<int>(img.rows());
  const int w = static_cast<int>(img.cols());
  ImageX<T> out(h, w);
  if (kh == 1) {
    out = img;
  } else if (kh <= kDirectKernelMax) {
    const int r = kh / 2;
    for (int v = 0; v < h; ++v) {
      T* dst = out.data() + static_cast<std::size_t>(v) * w;
      const int y0 = std::max(0, v - r), y1 = std::min(h - 1, v + r);
      std::copy_n(img.data() + y0 * img.outerStride(), w, dst);
      for (int y = y0 + 1; y <= y1; ++y) {
        const T* src = img.data() + y * img.outerStride();
        for (int u = 0; u < w; ++u) dst[u] = op(dst[u], src[u]);
      }
    }
  } else {
    vhgw_columns(img.data(), img.outerStride(), out, kh, pad, op);
  }
  if (kw > 1) {
    const int r = kw / 2;
    const std::size_t len = static_cast<std::size_t>(w + 2 * kw);
    std::vector<T> buf(len), g(len), hh(len);
    for (int v = 0; v < h; ++v) {
      T* row = out.data() + static_cast<std::size_t>(v) * w;
      if (kw <= kDirectKernelMax) {
        std::fill(buf.begin(), buf.begin() + r, pad);
        std::copy_n(row, w, buf.begin() + r);
        std::fill(buf.begin() + r + w, buf.begin() + 2 * r + w, pad);
        const T* b = buf.data();
        for (int u = 0; u < w; ++u) row[u] = b[u];
        for (int d = 1; d < kw; ++d)
          for (int u = 0; u < w; ++u) row[u] = op(row[u], b[u + d]);
      } else {
        vhgw_row(row, row, w, kw, pad, op, buf.data(), g.data(), hh.data());
      }
    }
  }
  return out;
}

template <typename T>
[[nodiscard]] constexpr T lowest_value() noexcept {
  return std::numeric_limits<T>::has_infinity ? -std::numeric_limits<T>::infinity()
                                              : std::numeric_limits<T>::lowest();
}
template <typename T>
[[nodiscard]] constexpr T highest_value() noexcept {
  return std::numeric_limits<T>::has_infinity ? std::numeric_limits<T>::infinity()
                                              : std::numeric_limits<T>::max();
}

struct MaxOp {
  template <typename T>
  T operator()(T a, T b) const noexcept {
    return a < b ? b : a;
  }
};
struct MinOp {
  template <typename T>
  T operator()(T a, T b) const noexcept {
    return b < a ? b : a;
  }
};

template <typename T, typename Op>
[[nodiscard]] ImageX<T> element_filter(const Eigen::Ref<const ImageX<T>>& img,
                                       const ImageX<std::uint8_t>& se, T pad, Op op) {
  const int h = static_cast<int>(img.rows());
  const int w = static_cast<int>(img.cols());
  const int rv = static_cast<int>(se.rows()) / 2;
  const int ru = static_cast<int>(se.cols()) / 2;
  std::vector<std::pair<int, int>> offs;
  for (int dv = -rv; dv <= rv; ++dv)
    for (int du = -ru; du <= ru; ++du)
      if (se(dv + rv, du + ru)) offs.emplace_back(dv, du);
  ImageX<T> out(h, w);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      T acc = pad;
      for (const auto& [dv, du] : offs) {
        const int y = v + dv, x = u + du;
        if (y >= 0 && y < h && x >= 0 && x < w) acc = op(acc, img(y, x));
      }
      out(v, u) = acc;
    }
  }
  return out;
}

inline void check_element(const ImageX<std::uint8_t>& se, const char* fn) {
  require(se.rows() >= 1 && se.rows() % 2 == 1 && se.cols() >= 1 && se.cols() % 2 == 1, fn,
          "structuring element must have odd sizes, got ", se.rows(), " x ", se.cols());
  require((se.array() != 0).any(), fn, "structuring element has no 'on' pixel");
}

}  // namespace detail

/// Grey dilation (max filter) of an H × W image with a centred kernel_width × kernel_height
/// rectangle: out(v, u) = max of img over the window, pixels outside the image ignored.
/// O(1) comparisons per pixel (van Herk / Gil–Werman). On a depth image (0 = missing) it picks the
/// FARTHEST depth in the window; Ku et al. dilate the inverted depth to pick the nearest.
/// @throws std::invalid_argument for an empty image, a NaN pixel, or even / non-positive kernel
///         sizes.
template <typename Scalar>
[[nodiscard]] ImageX<Scalar> dilate(
    const Eigen::Ref<const ImageX<detail::type_identity_t<Scalar>>>& img, int kernel_width,
    int kernel_height) {
  constexpr const char* kFn = "graspkit::dilate";
  detail::check_kernel_size(kernel_width, kernel_height, kFn);
  detail::check_morphology_input<Scalar>(img, kFn);
  return detail::rect_filter<Scalar>(img, kernel_width, kernel_height,
                                     detail::lowest_value<Scalar>(), detail::MaxOp{});
}

/// Grey erosion (min filter) with a centred rectangle; see dilate().
/// @throws std::invalid_argument as dilate().
template <typename Scalar>
[[nodiscard]] ImageX<Scalar> erode(
    const Eigen::Ref<const ImageX<detail::type_identity_t<Scalar>>>& img, int kernel_width,
    int kernel_height) {
  constexpr const char* kFn = "graspkit::erode";
  detail::check_kernel_size(kernel_width, kernel_height, kFn);
  detail::check_morphology_input<Scalar>(img, kFn);
  return detail::rect_filter<Scalar>(img, kernel_width, kernel_height,
                                     detail::highest_value<Scalar>(), detail::MinOp{});
}

/// Grey dilation with an arbitrary odd-sized structuring element `element` (non-zero = on,
/// centred), direct evaluation (use it for small kernels: cross, diamond).
/// @throws std::invalid_argument for an empty image, a NaN pixel, or an element with an even size
///         or no "on" pixel.
template <typename Scalar>
[[nodiscard]] ImageX<Scalar> dilate(
    const Eigen::Ref<const ImageX<detail::type_identity_t<Scalar>>>& img,
    const ImageX<std::uint8_t>& element) {
  constexpr const char* kFn = "graspkit::dilate";
  detail::check_element(element, kFn);
  detail::check_morphology_input<Scalar>(img, kFn);
  return detail::element_filter<Scalar>(img, element, detail::lowest_value<Scalar>(),
                                        detail::MaxOp{});
}

/// Grey erosion with an arbitrary structuring element; see dilate().
/// @throws std::invalid_argument as dilate().
template <typename Scalar>
[[nodiscard]] ImageX<Scalar> erode(
    const Eigen::Ref<const ImageX<detail::type_identity_t<Scalar>>>& img,
    const ImageX<std::uint8_t>& element) {
  constexpr const char* kFn = "graspkit::erode";
  detail::check_element(element, kFn);
  detail::check_morphology_input<Scalar>(img, kFn);
  return detail::element_filter<Scalar>(img, element, detail::highest_value<Scalar>(),
                                        detail::MinOp{});
}

/// Grey closing (dilation then erosion) with a centred size × size rectangle: fills dark gaps
/// narrower than the kernel. @throws std::invalid_argument as dilate().
template <typename Scalar>
[[nodiscard]] ImageX<Scalar> closing(
    const Eigen::Ref<const ImageX<detail::type_identity_t<Scalar>>>& img, int kernel_size) {
  const ImageX<Scalar> d = dilate<Scalar>(img, kernel_size, kernel_size);
  return erode<Scalar>(d, kernel_size, kernel_size);
}

/// Grey opening (erosion then dilation) with a centred size × size rectangle.
/// @throws std::invalid_argument as dilate().
template <typename Scalar>
[[nodiscard]] ImageX<Scalar> opening(
    const Eigen::Ref<const ImageX<detail::type_identity_t<Scalar>>>& img, int kernel_size) {
  const ImageX<Scalar> e = erode<Scalar>(img, kernel_size, kernel_size);
  return dilate<Scalar>(e, kernel_size, kernel_size);
}

}  // namespace graspkit
