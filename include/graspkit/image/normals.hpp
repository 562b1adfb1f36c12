#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <type_traits>
#include <vector>

#include "graspkit/core/error.hpp"
#include "graspkit/core/types.hpp"
#include "graspkit/image/camera.hpp"
#include "graspkit/image/detail/image_common.hpp"

/// @file
/// Normals of a depth image: the 2-D depth-gradient normal used by the friction-cone test at an
/// object's silhouette, 3-D camera-frame surface normals, and the mask of depth discontinuities.
///
/// Conventions (docs/antipodal.md): images are H × W row-major, pixel (u, v) = (column, row), u
/// right, v down, pixel centres at integer coordinates; depth in metres, 0 or NaN = missing.
///
/// 2-D normal. The depth gradient g = (∂z/∂u, ∂z/∂v) (metres per pixel) is a missing-aware Sobel
/// derivative: for each of the rows v−1, v, v+1 (weights 1, 2, 1) the central difference
/// (z(u+1) − z(u−1)) / 2, or a one-sided difference when one neighbour is missing, or nothing
/// when both are; the available rows are averaged with their weights renormalised (likewise for
/// ∂z/∂v over columns); a central difference spans 2 pixels, a one-sided one 1 pixel, and the
/// estimate is Σ w_i Δz_i / Σ w_i len_i. With no missing pixel this is exactly the Sobel operator
/// divided by 8. The 2-D normal is n = −G / |G| with G the coherent sum of the gradients g(q) over
/// the (2r+1)² window around p (r = smoothing_radius; only valid q with g(q) · g(p) > 0, so the
/// opposite edge of a thin object does not cancel it). At a silhouette the depth increases outward
/// (object in front of the table), so n points from the table INTO the object: it is the inward
/// contact normal of a jaw closing in the image plane (the project's "normals point into the
/// object" convention). It is undefined (valid = 0, n = 0) where the pixel's depth is missing or
/// |g| ≤ min_gradient.
///
/// Edges. A valid pixel p is a depth-discontinuity edge when one of its valid 4-neighbours q has
/// |z_q − z_p| > relative_jump_threshold · min(z_p, z_q); both sides of a jump are marked. Missing
/// pixels are never edges and never spread: they are skipped, not read as depth 0 or NaN.
///
/// 3-D normal. Each valid pixel is back-projected, P = ((u − cx) z / fx, (v − cy) z / fy, z).
/// The tangents are central differences t_u = P(u+1, v) − P(u−1, v) and t_v = P(u, v+1) − P(u,
/// v−1), one-sided when a neighbour is missing or across an edge (discontinuity-aware), and
/// n = t_u × t_v / |t_u × t_v| oriented toward the camera (n · P < 0): an OUTWARD normal (negate
/// it for the inward contact normal). Undefined where no tangent is available along u or v.

namespace graspkit {

/// Options of the normal and edge computations.
template <typename Scalar = double>
struct NormalOptions {
  /// τ of the edge rule |z_q − z_p| > τ · min(z_p, z_q) (dimensionless, > 0). The default 0.01
  /// marks a 5 mm step at 0.5 m; a plane is marked only when its slope exceeds atan(τ f) from the
  /// image plane (80° at f = 600 px).
  Scalar relative_jump_threshold = Scalar(0.01);
  /// 2-D normals need |g(p)| > min_gradient at the pixel itself (metres per pixel, ≥ 0).
  Scalar min_gradient = Scalar(0);
  /// Radius r (pixels, 0..8) of the (2r+1)² window whose coherent gradient sum gives the 2-D
  /// normal; 0 = the pixel's own Sobel gradient. Measured on rotated box edges (the object-side
  /// silhouette pixels): mean / max error 8.3° / 25° at r = 0, 2.5° / 8.5° at r = 2, 1.9° / 5.6°
  /// at r = 3 (default), 1.4° / 5.2° at r = 4.
  int smoothing_radius = 3;
};

/// 2-D depth-gradient normals of an H × W depth image (see the file comment).
template <typename Scalar = double>
struct GradientNormals {
  ImageX<Scalar> gradient_u;   ///< H × W, ∂z/∂u in metres per pixel (0 where missing)
  ImageX<Scalar> gradient_v;   ///< H × W, ∂z/∂v in metres per pixel (0 where missing)
  ImageX<Scalar> normal_u;     ///< H × W, u component of n = −g/|g| (0 where invalid)
  ImageX<Scalar> normal_v;     ///< H × W, v component of n = −g/|g| (0 where invalid)
  ImageX<std::uint8_t> valid;  ///< H × W, 1 where n is defined
};

/// All normals of a depth image: 2-D gradient normals, 3-D outward surface normals and edges.
template <typename Scalar = double>
struct NormalMap {
  GradientNormals<Scalar> gradient;  ///< 2-D normals (inward at silhouettes)
  /// 3 × (W·H), the outward unit 3-D normal (camera frame) of pixel (u, v) in column v·W + u,
  /// (0, 0, 0) where undefined. Same column order as PointMap::points.
  Matrix3X<Scalar> normals;
  ImageX<std::uint8_t> normals_valid;  ///< H × W, 1 where the 3-D normal is defined
  ImageX<std::uint8_t> edges;          ///< H × W, 1 on depth discontinuities (see file comment)
};

namespace detail {

template <typename Scalar>
using DepthRef = Eigen::Ref<const ImageX<Scalar>>;

template <typename Scalar>
[[nodiscard]] inline bool depth_ok(Scalar z) noexcept {
  return z > 0 && std::isfinite(z);
}

template <typename Scalar>
void check_depth_image(const DepthRef<Scalar>& depth, const char* fn) {
  require(depth.rows() > 0 && depth.cols() > 0, fn, "depth image must not be empty, got ",
          depth.rows(), " x ", depth.cols());
}

template <typename Scalar>
void check_normal_options(const NormalOptions<Scalar>& o, const char* fn) {
  const double tau = static_cast<double>(o.relative_jump_threshold);
  require(std::isfinite(tau) && tau > 0, fn, "relative_jump_threshold must be finite and > 0, got ",
          tau);
  const double g = static_cast<double>(o.min_gradient);
  require(std::isfinite(g) && g >= 0, fn, "min_gradient must be finite and >= 0, got ", g);
  require(o.smoothing_radius >= 0 && o.smoothing_radius <= 8, fn,
          "smoothing_radius must be in 0..8, got ", o.smoothing_radius);
}

/// Missing-aware difference along one line through the values at −1, 0, +1 (0 is the centre):
/// numerator z(+1) − z(−1) over 2 pixels, or a one-sided difference over 1 pixel.
template <typename Scalar>
[[nodiscard]] inline int line_difference(Scalar zm, Scalar z0, Scalar zp, Scalar& num) noexcept {
  const bool m = depth_ok(zm), c = depth_ok(z0), p = depth_ok(zp);
  if (m && p) {
    num = zp - zm;
    return 2;
  }
  if (c && p) {
    num = zp - z0;
    return 1;
  }
  if (c && m) {
    num = z0 - zm;
    return 1;
  }
  return 0;
}

/// Missing-aware Sobel gradient at pixel (u, v) (inside the image): Σ w_i num_i / Σ w_i len_i
/// over the lines i with a difference (weights 1, 2, 1). With all 9 depths valid this is the
/// Sobel operator / 8, evaluated in the same order as the fast path of the map (bit-identical).
/// Returns false when the centre depth is missing. Out-of-image neighbours count as missing.
template <typename Scalar>
[[nodiscard]] bool depth_gradient_at(const DepthRef<Scalar>& depth, Eigen::Index u, Eigen::Index v,
                                     Scalar& gu, Scalar& gv) noexcept {
  const Eigen::Index w = depth.cols(), h = depth.rows();
  if (!depth_ok(depth(v, u))) return false;
  const Scalar nan = std::numeric_limits<Scalar>::quiet_NaN();
  Scalar z[3][3];
  for (int dv = -1; dv <= 1; ++dv) {
    for (int du = -1; du <= 1; ++du) {
      const Eigen::Index uu = u + du, vv = v + dv;
      z[dv + 1][du + 1] = (uu >= 0 && uu < w && vv >= 0 && vv < h) ? depth(vv, uu) : nan;
    }
  }
  constexpr int kW[3] = {1, 2, 1};
  Scalar su = 0, sv = 0, num = 0;
  int lu = 0, lv = 0;
  for (int i = 0; i < 3; ++i) {
    if (const int len = line_difference(z[i][0], z[i][1], z[i][2], num)) {
      su += static_cast<Scalar>(kW[i]) * num;
      lu += kW[i] * len;
    }
    if (const int len = line_difference(z[0][i], z[1][i], z[2][i], num)) {
      sv += static_cast<Scalar>(kW[i]) * num;
      lv += kW[i] * len;
    }
  }
  gu = lu > 0 ? su / static_cast<Scalar>(lu) : Scalar(0);
  gv = lv > 0 ? sv / static_cast<Scalar>(lv) : Scalar(0);
  return true;
}

/// Gradient with the 9-valid fast path (same values as depth_gradient_at()).
template <typename Scalar>
[[nodiscard]] inline bool depth_gradient_fast(const DepthRef<Scalar>& depth, Eigen::Index u,
                                              Eigen::Index v, Scalar& gu, Scalar& gv) noexcept {
  if (v > 0 && v + 1 < depth.rows() && u > 0 && u + 1 < depth.cols()) {
    const Eigen::Index os = depth.outerStride();
    const Scalar* r1 = depth.data() + v * os + (u - 1);
    const Scalar* r0 = r1 - os;
    const Scalar* r2 = r1 + os;
    const Scalar sum = r0[0] + r0[1] + r0[2] + r1[0] + r1[1] + r1[2] + r2[0] + r2[1] + r2[2];
    if (std::isfinite(sum) && r0[0] > 0 && r0[1] > 0 && r0[2] > 0 && r1[0] > 0 && r1[1] > 0 &&
        r1[2] > 0 && r2[0] > 0 && r2[1] > 0 && r2[2] > 0) {
      gu = ((r0[2] - r0[0]) + Scalar(2) * (r1[2] - r1[0]) + (r2[2] - r2[0])) / Scalar(8);
      gv = ((r2[0] - r0[0]) + Scalar(2) * (r2[1] - r0[1]) + (r2[2] - r0[2])) / Scalar(8);
      return true;
    }
  }
  return depth_gradient_at(depth, u, v, gu, gv);
}

/// |(a, b)| without std::hypot's (slow) overflow protection: depth gradients are far from the
/// range limits. Used by the map and the local evaluation alike (bit-identical results).
template <typename Scalar>
[[nodiscard]] inline Scalar norm2(Scalar a, Scalar b) noexcept {
  return std::sqrt(a * a + b * b);
}

/// Final step shared by every path: n = −G/|G| given G = (su, sv).
template <typename Scalar>
[[nodiscard]] inline bool finish_normal(Scalar su, Scalar sv, Scalar& nu, Scalar& nv) noexcept {
  const Scalar g = norm2(su, sv);
  if (!(g > 0)) return false;
  nu = -su / g;
  nv = -sv / g;
  return true;
}

/// Coherent window sum G = Σ g(q) over the (2r+1)² window clamped to the image (valid q with
/// g(q)·g(p) > 0, or all valid q when g(p) = 0), visiting rows then columns in increasing order.
/// `grad(q_u, q_v, gu, gv)` returns the gradient of a pixel inside the image (false: missing).
template <typename Scalar, typename Grad>
[[nodiscard]] inline bool window_normal(Eigen::Index u, Eigen::Index v, Eigen::Index w,
                                        Eigen::Index h, int radius, Scalar min_gradient,
                                        Grad&& grad, Scalar& nu, Scalar& nv) noexcept {
  Scalar pu = 0, pv = 0;
  if (!grad(u, v, pu, pv)) return false;
  if (!(norm2(pu, pv) > min_gradient)) return false;
  const bool coherent = pu != 0 || pv != 0;
  Scalar su = 0, sv = 0;
  for (Eigen::Index qv = std::max<Eigen::Index>(0, v - radius);
       qv <= std::min<Eigen::Index>(h - 1, v + radius); ++qv) {
    for (Eigen::Index qu = std::max<Eigen::Index>(0, u - radius);
         qu <= std::min<Eigen::Index>(w - 1, u + radius); ++qu) {
      Scalar gu = 0, gv = 0;
      if (!grad(qu, qv, gu, gv)) continue;
      if (coherent && !(gu * pu + gv * pv > 0)) continue;
      su += gu;
      sv += gv;
    }
  }
  return finish_normal(su, sv, nu, nv);
}

/// Largest smoothing radius (NormalOptions::smoothing_radius).
inline constexpr int kMaxSmoothingRadius = 8;

/// 2-D inward normal at (u, v) computed locally (bit-identical to the map's); false when
/// undefined. Fast path: when the (2r+3)² depth patch is inside the image and fully valid, the
/// window's gradients are computed from the patch with the Sobel fast-path expression.
template <typename Scalar>
[[nodiscard]] bool gradient_normal_at(const DepthRef<Scalar>& depth, Eigen::Index u, Eigen::Index v,
                                      int radius, Scalar min_gradient, Scalar& nu,
                                      Scalar& nv) noexcept {
  const Eigen::Index w = depth.cols(), h = depth.rows();
  const Eigen::Index r = radius;
  if (radius <= kMaxSmoothingRadius && u - r - 1 >= 0 && u + r + 1 < w && v - r - 1 >= 0 &&
      v + r + 1 < h) {
    constexpr int kP = 2 * kMaxSmoothingRadius + 3;
    const int np = 2 * radius + 3;
    const int nw = 2 * radius + 1;
    // dx[i][j] = z[i][j + 2] − z[i][j], dy[i][j] = z[i + 2][j] − z[i][j]: the Sobel fast-path
    // differences, shared by the window's gradients (each gradient is the same expression of the
    // same differences: bit-identical). Validity per element (z > 0 and finite) without a serial
    // sum; an all-valid patch gives the same gradients as depth_gradient_fast().
    Scalar z[kP][kP];
    bool ok = true;
    const Eigen::Index os = depth.outerStride();
    const Scalar zmax = std::numeric_limits<Scalar>::max();
    for (int i = 0; i < np; ++i) {
      const Scalar* row = depth.data() + (v - r - 1 + i) * os + (u - r - 1);
      bool row_ok = true;
      for (int j = 0; j < np; ++j) {
        z[i][j] = row[j];
        row_ok &= (row[j] > 0) & (row[j] <= zmax);
      }
      ok &= row_ok;
    }
    if (ok) {
      Scalar dx[kP][kP - 2], dy[kP - 2][kP];
      for (int i = 0; i < np; ++i)
        for (int j = 0; j < nw; ++j) dx[i][j] = z[i][j + 2] - z[i][j];
      for (int i = 0; i < nw; ++i)
        for (int j = 0; j < np; ++j) dy[i][j] = z[i + 2][j] - z[i][j];
      auto gu_at = [&](int a, int b) {
        return (dx[a][b] + Scalar(2) * dx[a + 1][b] + dx[a + 2][b]) / Scalar(8);
      };
      auto gv_at = [&](int a, int b) {
        return (dy[a][b] + Scalar(2) * dy[a][b + 1] + dy[a][b + 2]) / Scalar(8);
      };
      const Scalar pu = gu_at(radius, radius), pv = gv_at(radius, radius);
      if (!(norm2(pu, pv) > min_gradient)) return false;
      const bool coherent = pu != 0 || pv != 0;
      Scalar su = 0, sv = 0;
      for (int a = 0; a < nw; ++a) {
        Scalar gu[kP], gv[kP];
        for (int b = 0; b < nw; ++b) {
          gu[b] = gu_at(a, b);
          gv[b] = gv_at(a, b);
        }
        for (int b = 0; b < nw; ++b) {
          // Branch-free coherence mask (adding ±0 leaves the sum bit-identical to skipping).
          const Scalar keep = (!coherent || gu[b] * pu + gv[b] * pv > 0) ? Scalar(1) : Scalar(0);
          su += keep * gu[b];
          sv += keep * gv[b];
        }
      }
      return finish_normal(su, sv, nu, nv);
    }
  }
  auto grad = [&](Eigen::Index qu, Eigen::Index qv, Scalar& gu, Scalar& gv) {
    return depth_gradient_fast(depth, qu, qv, gu, gv);
  };
  return window_normal(u, v, w, h, radius, min_gradient, grad, nu, nv);
}

template <typename Scalar>
[[nodiscard]] inline bool is_jump(Scalar a, Scalar b, Scalar tau) noexcept {
  return std::abs(a - b) > tau * std::min(a, b);
}

/// Scalar coherent window at (u, v) over the stored gradient maps (0 where missing, which adds
/// nothing and never passes the coherence test), clamped to the image, in window_normal()'s
/// order: bit-identical to the local path. Used at the image border and for leftover columns.
template <typename Scalar>
inline void window_pixel(const Scalar* gu_data, const Scalar* gv_data, Eigen::Index w,
                         Eigen::Index h, Eigen::Index u, Eigen::Index v, Eigen::Index r,
                         Scalar min_gradient, bool depth_valid, Scalar& nu, Scalar& nv,
                         std::uint8_t& valid) noexcept {
  nu = 0;
  nv = 0;
  valid = 0;
  if (!depth_valid) return;  // the gradient is defined iff the depth is valid
  const Scalar pu = gu_data[v * w + u], pv = gv_data[v * w + u];
  if (!(norm2(pu, pv) > min_gradient)) return;
  const bool coherent = pu != 0 || pv != 0;
  const Eigen::Index v0 = std::max<Eigen::Index>(0, v - r),
                     v1 = std::min<Eigen::Index>(h - 1, v + r);
  const Eigen::Index u0 = std::max<Eigen::Index>(0, u - r),
                     u1 = std::min<Eigen::Index>(w - 1, u + r);
  Scalar su = 0, sv = 0;
  for (Eigen::Index qv = v0; qv <= v1; ++qv) {
    const Scalar* a = gu_data + qv * w;
    const Scalar* b = gv_data + qv * w;
    for (Eigen::Index qu = u0; qu <= u1; ++qu) {
      const Scalar gu = a[qu], gv = b[qu];
      // Branch-free coherence mask (adding ±0 leaves the sum bit-identical to skipping).
      const Scalar keep = (!coherent || gu * pu + gv * pv > 0) ? Scalar(1) : Scalar(0);
      su += keep * gu;
      sv += keep * gv;
    }
  }
  if (finish_normal(su, sv, nu, nv)) valid = 1;
}

/// Coherent window sums of the pixels u .. u + 2P − 1 of row v (P = Eigen's packet size), the
/// window inside the image: G = Σ g(q) [g(q)·g(p) > 0 or g(p) = 0], visiting the window in
/// window_normal()'s order, so every lane's sum is bit-identical to the scalar one (the masked
/// terms add +0 instead of ±0, which leaves a sum that starts at +0 unchanged). All 2 × 2 packet
/// accumulators stay in registers across the (2r + 1)² offsets.
template <typename Scalar>
inline void window_sums_strip(const Scalar* gu_data, const Scalar* gv_data, Eigen::Index w,
                              Eigen::Index u, Eigen::Index v, Eigen::Index r, Scalar* su_out,
                              Scalar* sv_out) noexcept {
  namespace ei = Eigen::internal;
  using P = typename ei::packet_traits<Scalar>::type;
  constexpr Eigen::Index kP = ei::packet_traits<Scalar>::size;
  const P zero = ei::pset1<P>(Scalar(0));
  const Scalar* gp = gu_data + v * w + u;
  const Scalar* hp = gv_data + v * w + u;
  const P pu0 = ei::ploadu<P>(gp), pu1 = ei::ploadu<P>(gp + kP);
  const P pv0 = ei::ploadu<P>(hp), pv1 = ei::ploadu<P>(hp + kP);
  const P nc0 = ei::pand(ei::pcmp_eq(pu0, zero), ei::pcmp_eq(pv0, zero));
  const P nc1 = ei::pand(ei::pcmp_eq(pu1, zero), ei::pcmp_eq(pv1, zero));
  P su0 = zero, su1 = zero, sv0 = zero, sv1 = zero;
  const Eigen::Index n = 2 * r + 1;
  for (Eigen::Index qv = v - r; qv <= v + r; ++qv) {
    const Scalar* a = gu_data + qv * w + (u - r);
    const Scalar* b = gv_data + qv * w + (u - r);
    for (Eigen::Index k = 0; k < n; ++k) {
      const P a0 = ei::ploadu<P>(a + k), a1 = ei::ploadu<P>(a + k + kP);
      const P b0 = ei::ploadu<P>(b + k), b1 = ei::ploadu<P>(b + k + kP);
      const P m0 = ei::por(ei::pcmp_lt(zero, ei::padd(ei::pmul(a0, pu0), ei::pmul(b0, pv0))), nc0);
      const P m1 = ei::por(ei::pcmp_lt(zero, ei::padd(ei::pmul(a1, pu1), ei::pmul(b1, pv1))), nc1);
      su0 = ei::padd(su0, ei::pand(m0, a0));
      sv0 = ei::padd(sv0, ei::pand(m0, b0));
      su1 = ei::padd(su1, ei::pand(m1, a1));
      sv1 = ei::padd(sv1, ei::pand(m1, b1));
    }
  }
  ei::pstoreu(su_out + u, su0);
  ei::pstoreu(su_out + u + kP, su1);
  ei::pstoreu(sv_out + u, sv0);
  ei::pstoreu(sv_out + u + kP, sv1);
}

/// Final step of the map for the pixels [u_begin, u_end) of one row, from the window sums: the
/// scalar expressions of window_pixel() / finish_normal(); vectorised with SSE2 (whose sqrt and
/// division are correctly rounded like the scalar ones: bit-identical), scalar otherwise.
template <typename Scalar>
inline void finish_row(const Scalar* drow, const Scalar* pu_row, const Scalar* pv_row,
                       const Scalar* su, const Scalar* sv, Eigen::Index u_begin, Eigen::Index u_end,
                       Scalar min_gradient, Scalar* nu_row, Scalar* nv_row,
                       std::uint8_t* valid_row) noexcept {
  Eigen::Index u = u_begin;
#if defined(__SSE2__)
  if constexpr (std::is_same_v<Scalar, float>) {
    const __m128 zero = _mm_setzero_ps(), maxv = _mm_set1_ps(std::numeric_limits<float>::max());
    const __m128 ming = _mm_set1_ps(min_gradient), sign = _mm_set1_ps(-0.0f);
    for (; u + 4 <= u_end; u += 4) {
      const __m128 z = _mm_loadu_ps(drow + u);
      const __m128 ok = _mm_and_ps(_mm_cmplt_ps(zero, z), _mm_cmple_ps(z, maxv));
      const __m128 pu = _mm_loadu_ps(pu_row + u), pv = _mm_loadu_ps(pv_row + u);
      const __m128 pn = _mm_sqrt_ps(_mm_add_ps(_mm_mul_ps(pu, pu), _mm_mul_ps(pv, pv)));
      const __m128 a = _mm_loadu_ps(su + u), b = _mm_loadu_ps(sv + u);
      const __m128 g = _mm_sqrt_ps(_mm_add_ps(_mm_mul_ps(a, a), _mm_mul_ps(b, b)));
      const __m128 keep = _mm_and_ps(_mm_and_ps(ok, _mm_cmplt_ps(ming, pn)), _mm_cmplt_ps(zero, g));
      _mm_storeu_ps(nu_row + u, _mm_and_ps(keep, _mm_div_ps(_mm_xor_ps(a, sign), g)));
      _mm_storeu_ps(nv_row + u, _mm_and_ps(keep, _mm_div_ps(_mm_xor_ps(b, sign), g)));
      const int bits = _mm_movemask_ps(keep);
      for (int i = 0; i < 4; ++i) valid_row[u + i] = static_cast<std::uint8_t>((bits >> i) & 1);
    }
  } else if constexpr (std::is_same_v<Scalar, double>) {
    const __m128d zero = _mm_setzero_pd(), maxv = _mm_set1_pd(std::numeric_limits<double>::max());
    const __m128d ming = _mm_set1_pd(min_gradient), sign = _mm_set1_pd(-0.0);
    for (; u + 2 <= u_end; u += 2) {
      const __m128d z = _mm_loadu_pd(drow + u);
      const __m128d ok = _mm_and_pd(_mm_cmplt_pd(zero, z), _mm_cmple_pd(z, maxv));
      const __m128d pu = _mm_loadu_pd(pu_row + u), pv = _mm_loadu_pd(pv_row + u);
      const __m128d pn = _mm_sqrt_pd(_mm_add_pd(_mm_mul_pd(pu, pu), _mm_mul_pd(pv, pv)));
      const __m128d a = _mm_loadu_pd(su + u), b = _mm_loadu_pd(sv + u);
      const __m128d g = _mm_sqrt_pd(_mm_add_pd(_mm_mul_pd(a, a), _mm_mul_pd(b, b)));
      const __m128d keep =
          _mm_and_pd(_mm_and_pd(ok, _mm_cmplt_pd(ming, pn)), _mm_cmplt_pd(zero, g));
      _mm_storeu_pd(nu_row + u, _mm_and_pd(keep, _mm_div_pd(_mm_xor_pd(a, sign), g)));
      _mm_storeu_pd(nv_row + u, _mm_and_pd(keep, _mm_div_pd(_mm_xor_pd(b, sign), g)));
      const int bits = _mm_movemask_pd(keep);
      valid_row[u] = static_cast<std::uint8_t>(bits & 1);
      valid_row[u + 1] = static_cast<std::uint8_t>((bits >> 1) & 1);
    }
  }
#endif
  for (; u < u_end; ++u) {
    nu_row[u] = 0;
    nv_row[u] = 0;
    valid_row[u] = 0;
    if (!depth_ok(drow[u]) || !(norm2(pu_row[u], pv_row[u]) > min_gradient)) continue;
    Scalar nu = 0, nv = 0;
    if (finish_normal(su[u], sv[u], nu, nv)) {
      nu_row[u] = nu;
      nv_row[u] = nv;
      valid_row[u] = 1;
    }
  }
}

/// The map. Pass 1: gradients, the Sobel fast-path expression over whole rows (vectorised by the
/// compiler, no per-pixel branch), then the pixels whose 3 × 3 neighbourhood is not all valid (or
/// on the border) are recomputed with depth_gradient_at() (found by a byte mask scanned 8 pixels
/// at a time). Pass 2: coherent window sums, register-blocked packets over the interior and
/// window_pixel() at the border. Results are bit-identical to the per-pixel definition.
template <typename Scalar>
void gradient_normals_into(const DepthRef<Scalar>& depth, const NormalOptions<Scalar>& options,
                           const char* fn, GradientNormals<Scalar>& out) {
  check_depth_image(depth, fn);
  check_normal_options(options, fn);
  const Eigen::Index h = depth.rows(), w = depth.cols();
  const Eigen::Index ds = depth.outerStride();
  // Every element is written below: resize only (no-op when `out` is reused at the same size).
  out.gradient_u.resize(h, w);
  out.gradient_v.resize(h, w);
  out.normal_u.resize(h, w);
  out.normal_v.resize(h, w);
  out.valid.resize(h, w);
  Scalar* gu_data = out.gradient_u.data();
  Scalar* gv_data = out.gradient_v.data();
  std::uint8_t* ok_data = out.valid.data();  // scratch: depth validity until pass 2
  for (Eigen::Index v = 0; v < h; ++v) {
    const Scalar* drow = depth.data() + v * ds;
    std::uint8_t* ok = ok_data + v * w;
    for (Eigen::Index u = 0; u < w; ++u) ok[u] = depth_ok(drow[u]) ? 1 : 0;
  }
  auto general = [&](Eigen::Index u, Eigen::Index v) {
    Scalar gu = 0, gv = 0;
    if (!depth_gradient_at(depth, u, v, gu, gv)) gu = gv = 0;
    gu_data[v * w + u] = gu;
    gv_data[v * w + u] = gv;
  };
  std::vector<std::uint8_t> all_ok(static_cast<std::size_t>(w) + 8, 0);
  for (Eigen::Index v = 0; v < h; ++v) {
    if (v == 0 || v + 1 == h || w < 3) {
      for (Eigen::Index u = 0; u < w; ++u) general(u, v);
      continue;
    }
    const Scalar* r0 = depth.data() + (v - 1) * ds;
    const Scalar* r1 = r0 + ds;
    const Scalar* r2 = r1 + ds;
    Scalar* gur = gu_data + v * w;
    Scalar* gvr = gv_data + v * w;
    for (Eigen::Index u = 1; u + 1 < w; ++u) {
      gur[u] = ((r0[u + 1] - r0[u - 1]) + Scalar(2) * (r1[u + 1] - r1[u - 1]) +
                (r2[u + 1] - r2[u - 1])) /
               Scalar(8);
      gvr[u] = ((r2[u - 1] - r0[u - 1]) + Scalar(2) * (r2[u] - r0[u]) + (r2[u + 1] - r0[u + 1])) /
               Scalar(8);
    }
    general(0, v);
    general(w - 1, v);
    const std::uint8_t* k0 = ok_data + (v - 1) * w;
    const std::uint8_t* k1 = k0 + w;
    const std::uint8_t* k2 = k1 + w;
    std::uint8_t* all = all_ok.data();
    for (Eigen::Index u = 1; u + 1 < w; ++u) {
      all[u] = static_cast<std::uint8_t>(k0[u - 1] & k0[u] & k0[u + 1] & k1[u - 1] & k1[u] &
                                         k1[u + 1] & k2[u - 1] & k2[u] & k2[u + 1]);
    }
    for (Eigen::Index u = 1; u + 1 < w;) {
      if (u + 8 < w) {
        std::uint64_t word = 0;
        std::memcpy(&word, all + u, 8);
        if (word == 0x0101010101010101ull) {
          u += 8;
          continue;
        }
      }
      if (!all[u]) general(u, v);
      ++u;
    }
  }
  // Pass 2. Vector strips cover the columns [r, w − r) of the rows [r, h − r) in groups of 2P.
  const Eigen::Index r = options.smoothing_radius;
  const Scalar ming = options.min_gradient;
  constexpr Eigen::Index kStrip = 2 * Eigen::internal::packet_traits<Scalar>::size;
  constexpr bool kVector = kStrip > 2;
  std::vector<Scalar> su(static_cast<std::size_t>(w)), sv(static_cast<std::size_t>(w));
  for (Eigen::Index v = 0; v < h; ++v) {
    const Scalar* drow = depth.data() + v * ds;
    Scalar* nur = out.normal_u.data() + v * w;
    Scalar* nvr = out.normal_v.data() + v * w;
    std::uint8_t* valr = ok_data + v * w;
    Eigen::Index ub = 0, ue = 0;  // vector columns [ub, ue)
    if (kVector && v >= r && v + r < h && w - 2 * r >= kStrip) {
      ub = r;
      ue = ub + (w - 2 * r) / kStrip * kStrip;
    }
    auto scalar = [&](Eigen::Index u) {
      window_pixel(gu_data, gv_data, w, h, u, v, r, ming, depth_ok(drow[u]), nur[u], nvr[u],
                   valr[u]);
    };
    for (Eigen::Index u = 0; u < ub; ++u) scalar(u);
    for (Eigen::Index u = ue; u < w; ++u) scalar(u);
    if (ue > ub) {
      for (Eigen::Index u = ub; u < ue; u += kStrip)
        window_sums_strip(gu_data, gv_data, w, u, v, r, su.data(), sv.data());
      finish_row(drow, gu_data + v * w, gv_data + v * w, su.data(), sv.data(), ub, ue, ming, nur,
                 nvr, valr);
    }
  }
}

template <typename Scalar>
[[nodiscard]] GradientNormals<Scalar> gradient_normals_impl(const DepthRef<Scalar>& depth,
                                                            const NormalOptions<Scalar>& options,
                                                            const char* fn) {
  GradientNormals<Scalar> out;
  gradient_normals_into(depth, options, fn, out);
  return out;
}

template <typename Scalar>
void depth_edges_into(const DepthRef<Scalar>& depth, Scalar tau, const char* fn,
                      ImageX<std::uint8_t>& edges) {
  check_depth_image(depth, fn);
  const double t = static_cast<double>(tau);
  require(std::isfinite(t) && t > 0, fn, "relative_jump_threshold must be finite and > 0, got ", t);
  const Eigen::Index h = depth.rows(), w = depth.cols();
  edges.setZero(h, w);
  for (Eigen::Index v = 0; v < h; ++v) {
    for (Eigen::Index u = 0; u < w; ++u) {
      const Scalar z = depth(v, u);
      if (!depth_ok(z)) continue;
      if (u + 1 < w && depth_ok(depth(v, u + 1)) && is_jump(z, depth(v, u + 1), tau)) {
        edges(v, u) = 1;
        edges(v, u + 1) = 1;
      }
      if (v + 1 < h && depth_ok(depth(v + 1, u)) && is_jump(z, depth(v + 1, u), tau)) {
        edges(v, u) = 1;
        edges(v + 1, u) = 1;
      }
    }
  }
}

template <typename Scalar>
[[nodiscard]] ImageX<std::uint8_t> depth_edges_impl(const DepthRef<Scalar>& depth, Scalar tau,
                                                    const char* fn) {
  ImageX<std::uint8_t> edges;
  depth_edges_into(depth, tau, fn, edges);
  return edges;
}

}  // namespace detail

/// 2-D depth-gradient normals n = −∇z/|∇z| of an H × W depth image (metres; 0/NaN missing); see
/// the file comment for the missing-aware Sobel gradient. At a silhouette n points INTO the
/// object. Accepts Eigen::Map over a caller buffer without copying.
/// @throws std::invalid_argument for an empty image, relative_jump_threshold not finite > 0 or
///         min_gradient not finite ≥ 0.
[[nodiscard]] inline GradientNormals<float> depth_gradient_normals(
    const Eigen::Ref<const ImageX<float>>& depth, const NormalOptions<float>& options = {}) {
  return detail::gradient_normals_impl<float>(depth, options, "graspkit::depth_gradient_normals");
}

/// Double-precision overload of depth_gradient_normals().
[[nodiscard]] inline GradientNormals<double> depth_gradient_normals(
    const Eigen::Ref<const ImageX<double>>& depth, const NormalOptions<double>& options = {}) {
  return detail::gradient_normals_impl<double>(depth, options, "graspkit::depth_gradient_normals");
}

/// depth_gradient_normals() into `out`, reusing its buffers (no allocation when `out` already has
/// the image's size): for repeated calls on a stream of frames.
/// @throws std::invalid_argument as depth_gradient_normals().
inline void depth_gradient_normals(const Eigen::Ref<const ImageX<float>>& depth,
                                   const NormalOptions<float>& options,
                                   GradientNormals<float>& out) {
  detail::gradient_normals_into<float>(depth, options, "graspkit::depth_gradient_normals", out);
}

/// Double-precision overload of the buffer-reusing depth_gradient_normals().
inline void depth_gradient_normals(const Eigen::Ref<const ImageX<double>>& depth,
                                   const NormalOptions<double>& options,
                                   GradientNormals<double>& out) {
  detail::gradient_normals_into<double>(depth, options, "graspkit::depth_gradient_normals", out);
}

/// Depth-discontinuity mask (H × W, 1 = edge): |z_q − z_p| > τ · min(z_p, z_q) between valid
/// 4-neighbours, both pixels marked; missing pixels are never edges.
/// @throws std::invalid_argument for an empty image or τ not finite > 0.
[[nodiscard]] inline ImageX<std::uint8_t> depth_edges(const Eigen::Ref<const ImageX<float>>& depth,
                                                      float relative_jump_threshold = 0.01f) {
  return detail::depth_edges_impl<float>(depth, relative_jump_threshold, "graspkit::depth_edges");
}

/// Double-precision overload of depth_edges().
[[nodiscard]] inline ImageX<std::uint8_t> depth_edges(const Eigen::Ref<const ImageX<double>>& depth,
                                                      double relative_jump_threshold = 0.01) {
  return detail::depth_edges_impl<double>(depth, relative_jump_threshold, "graspkit::depth_edges");
}

/// 2-D gradient normals, discontinuity-aware 3-D outward surface normals (camera frame) and the
/// edge mask of an H × W depth image (see the file comment for the definitions), into `out`.
/// @param intrinsics pinhole intrinsics; width × height must equal the image size.
/// @param depth H × W row-major depth (metres; 0/NaN missing); Eigen::Map accepted without copy.
/// @param out the result, its buffers reused (no allocation when it already has the image's size,
///        e.g. from a previous frame): on the test VM the page faults of fresh H × W buffers cost
///        several times the computation.
/// @throws std::invalid_argument for invalid intrinsics, an empty image, a size mismatch, a
///         negative or infinite depth (named by pixel), or invalid options.
template <typename Scalar>
void normal_map(const CameraIntrinsics<Scalar>& intrinsics,
                const Eigen::Ref<const ImageX<detail::type_identity_t<Scalar>>>& depth,
                const NormalOptions<detail::type_identity_t<Scalar>>& options,
                NormalMap<Scalar>& out) {
  constexpr const char* kFn = "graspkit::normal_map";
  validate_intrinsics(intrinsics, kFn);
  detail::check_depth_image<Scalar>(depth, kFn);
  detail::require(depth.rows() == intrinsics.height && depth.cols() == intrinsics.width, kFn,
                  "depth image is ", depth.rows(), " x ", depth.cols(), " (rows x cols), expected ",
                  intrinsics.height, " x ", intrinsics.width, " from the intrinsics");
  detail::check_normal_options(options, kFn);
  const Eigen::Index h = depth.rows(), w = depth.cols();
  for (Eigen::Index v = 0; v < h; ++v) {
    for (Eigen::Index u = 0; u < w; ++u) {
      const Scalar z = depth(v, u);
      if (std::isnan(z) || z == 0) continue;
      if (!(z > 0) || std::isinf(z)) {
        detail::throw_invalid_argument(
            kFn, detail::cat("depth must be > 0, finite, 0 or NaN (missing), got ",
                             static_cast<double>(z), " at (u, v) = (", u, ", ", v, ")"));
      }
    }
  }
  detail::gradient_normals_into<Scalar>(depth, options, kFn, out.gradient);
  detail::depth_edges_into<Scalar>(depth, options.relative_jump_threshold, kFn, out.edges);
  out.normals.setZero(3, w * h);
  out.normals_valid.setZero(h, w);
  const Scalar tau = options.relative_jump_threshold;
  // Back-projected x, y of the rows v − 1, v, v + 1 (rolling buffers, slot = row mod 3): each
  // point is computed once instead of up to 5 times (same expression: same values).
  std::vector<Scalar> xs(static_cast<std::size_t>(3 * w)), ys(static_cast<std::size_t>(3 * w));
  auto fill_row = [&](Eigen::Index v) {
    Scalar* x = xs.data() + (v % 3) * w;
    Scalar* y = ys.data() + (v % 3) * w;
    const Scalar* drow = depth.data() + v * depth.outerStride();
    const Scalar yv = static_cast<Scalar>(v) - intrinsics.cy;
    for (Eigen::Index u = 0; u < w; ++u) {
      const Scalar z = drow[u];
      x[u] = (static_cast<Scalar>(u) - intrinsics.cx) * z / intrinsics.fx;
      y[u] = yv * z / intrinsics.fy;
    }
  };
  auto point = [&](Eigen::Index u, Eigen::Index v) {
    const Eigen::Index i = (v % 3) * w + u;
    return Vector3<Scalar>(xs[i], ys[i], depth(v, u));
  };
  auto usable = [&](Eigen::Index u, Eigen::Index v, Scalar z0) {
    if (u < 0 || v < 0 || u >= w || v >= h) return false;
    const Scalar z = depth(v, u);
    return detail::depth_ok(z) && !detail::is_jump(z0, z, tau);
  };
  fill_row(0);
  for (Eigen::Index v = 0; v < h; ++v) {
    if (v + 1 < h) fill_row(v + 1);  // overwrites row v − 2, no longer needed
    for (Eigen::Index u = 0; u < w; ++u) {
      const Scalar z0 = depth(v, u);
      if (!detail::depth_ok(z0)) continue;
      const bool um = usable(u - 1, v, z0), up = usable(u + 1, v, z0);
      const bool vm = usable(u, v - 1, z0), vp = usable(u, v + 1, z0);
      if (!(um || up) || !(vm || vp)) continue;
      const Vector3<Scalar> p0 = point(u, v);
      const Vector3<Scalar> tu = (up ? point(u + 1, v) : p0) - (um ? point(u - 1, v) : p0);
      const Vector3<Scalar> tv = (vp ? point(u, v + 1) : p0) - (vm ? point(u, v - 1) : p0);
      Vector3<Scalar> n = tu.cross(tv);
      const Scalar len = n.norm();
      if (!(len > 0)) continue;
      n /= len;
      if (n.dot(p0) > 0) n = -n;
      out.normals.col(v * w + u) = n;
      out.normals_valid(v, u) = 1;
    }
  }
}

/// 2-D gradient normals, discontinuity-aware 3-D outward surface normals (camera frame) and the
/// edge mask of an H × W depth image (see the file comment for the definitions).
/// @param intrinsics pinhole intrinsics; width × height must equal the image size.
/// @param depth H × W row-major depth (metres; 0/NaN missing); Eigen::Map accepted without copy.
/// @throws std::invalid_argument for invalid intrinsics, an empty image, a size mismatch, a
///         negative or infinite depth (named by pixel), or invalid options.
template <typename Scalar>
[[nodiscard]] NormalMap<Scalar> normal_map(
    const CameraIntrinsics<Scalar>& intrinsics,
    const Eigen::Ref<const ImageX<detail::type_identity_t<Scalar>>>& depth,
    const NormalOptions<detail::type_identity_t<Scalar>>& options = {}) {
  NormalMap<Scalar> out;
  normal_map(intrinsics, depth, options, out);
  return out;
}

}  // namespace graspkit
