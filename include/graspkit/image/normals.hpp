#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <type_traits>
#include <vector>
#if defined(__SSE2__) && (defined(__x86_64__) || defined(__i386__))
#include <immintrin.h>
#endif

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
/// opposite edge of a thin object does not cancel it; NormalOptions::window = NormalWindow::kBox
/// sums all valid q instead: a box filter of the gradients). At a silhouette the depth increases
/// outward (object in front of the table), so n points from the table INTO the object: it is the
/// inward contact normal of a jaw closing in the image plane (the project's "normals point into the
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

/// How the (2r + 1)² window combines the gradients into the 2-D normal's G.
enum class NormalWindow {
  /// G = Σ g(q) over the valid q with g(q) · g(p) > 0 (default): the opposite silhouette of an
  /// object thinner than the window does not cancel the normal. O(r²) per pixel.
  kCoherent,
  /// G = Σ g(q) over the whole window (missing pixels add 0): a box filter of the gradients, the
  /// work of OpenCV's Sobel + boxFilter; separable, O(r) per pixel. Opposite silhouettes closer
  /// than 2r + 1 px cancel (thin objects lose their normal).
  kBox,
};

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
  /// Window combination (NormalWindow); smoothing_radius = 0 gives g(p) for both.
  NormalWindow window = NormalWindow::kCoherent;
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
  require(o.window == NormalWindow::kCoherent || o.window == NormalWindow::kBox, fn,
          "window must be NormalWindow::kCoherent or kBox, got ", static_cast<int>(o.window));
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
  // The 3 × 3 depths and their validity, each tested once (out-of-image = missing).
  Scalar z[3][3];
  bool ok[3][3];
  for (int dv = -1; dv <= 1; ++dv) {
    for (int du = -1; du <= 1; ++du) {
      const Eigen::Index uu = u + du, vv = v + dv;
      const bool inside = uu >= 0 && uu < w && vv >= 0 && vv < h;
      const Scalar d = inside ? depth(vv, uu) : Scalar(0);
      z[dv + 1][du + 1] = d;
      ok[dv + 1][du + 1] = inside && depth_ok(d);
    }
  }
  // Missing-aware difference along one line through the values at −1, 0, +1 (0 is the centre):
  // numerator z(+1) − z(−1) over 2 pixels, or a one-sided difference over 1 pixel, or none.
  auto line = [](Scalar zm, bool m, Scalar z0, bool c, Scalar zp, bool p, Scalar& num) {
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
  };
  constexpr int kW[3] = {1, 2, 1};
  Scalar su = 0, sv = 0, num = 0;
  int lu = 0, lv = 0;
  for (int i = 0; i < 3; ++i) {
    if (const int len = line(z[i][0], ok[i][0], z[i][1], ok[i][1], z[i][2], ok[i][2], num)) {
      su += static_cast<Scalar>(kW[i]) * num;
      lu += kW[i] * len;
    }
    if (const int len = line(z[0][i], ok[0][i], z[1][i], ok[1][i], z[2][i], ok[2][i], num)) {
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

/// Box window sum G = Σ_{qu} (Σ_{qv} g(q)) over the (2r+1)² window clamped to the image (missing
/// q add nothing), each column summed over increasing rows, then the columns in increasing order:
/// the order of the map's separable box pass (bit-identical). `grad` as in window_normal().
template <typename Scalar, typename Grad>
[[nodiscard]] inline bool box_window_normal(Eigen::Index u, Eigen::Index v, Eigen::Index w,
                                            Eigen::Index h, int radius, Scalar min_gradient,
                                            Grad&& grad, Scalar& nu, Scalar& nv) noexcept {
  Scalar pu = 0, pv = 0;
  if (!grad(u, v, pu, pv)) return false;
  if (!(norm2(pu, pv) > min_gradient)) return false;
  Scalar su = 0, sv = 0;
  for (Eigen::Index qu = std::max<Eigen::Index>(0, u - radius);
       qu <= std::min<Eigen::Index>(w - 1, u + radius); ++qu) {
    Scalar cu = 0, cv = 0;
    for (Eigen::Index qv = std::max<Eigen::Index>(0, v - radius);
         qv <= std::min<Eigen::Index>(h - 1, v + radius); ++qv) {
      Scalar gu = 0, gv = 0;
      if (!grad(qu, qv, gu, gv)) continue;
      cu += gu;
      cv += gv;
    }
    su += cu;
    sv += cv;
  }
  return finish_normal(su, sv, nu, nv);
}

/// Largest smoothing radius (NormalOptions::smoothing_radius).
inline constexpr int kMaxSmoothingRadius = 8;

#if defined(__SSE2__)
/// gradient_normal_at()'s all-valid-patch fast path for float and 2 ≤ r ≤ kMaxSmoothingRadius
/// with SSE2: the differences, gradients, coherence masks and masked values of each window row
/// in 4-lane chunks (the last chunk overlapping), the same expressions as the scalar path; the
/// sums then add the masked values in the scalar order (bit-identical). `p` points at the patch's
/// top-left depth (u − r − 1, v − r − 1), `os` is the row stride.
/// @return −1 when the patch has a missing depth (the caller falls back), else whether the normal
///         is defined.
inline int gradient_normal_patch_sse2(const float* p, Eigen::Index os, int radius,
                                      float min_gradient, float& nu, float& nv) noexcept {
  const int np = 2 * radius + 3, nw = 2 * radius + 1;
  const __m128 zero = _mm_setzero_ps(), zmax = _mm_set1_ps(std::numeric_limits<float>::max());
  // Chunk starts 0, 4, ... and nw − 4 (overlap) cover the columns 0..nw−1; likewise for np.
  int starts[8], nchunks = 0;
  for (int c = 0; c + 4 < nw; c += 4) starts[nchunks++] = c;
  starts[nchunks++] = nw - 4;
  int all = 0xF;
  for (int i = 0; i < np; ++i) {
    const float* row = p + i * os;
    for (int c = 0; c + 4 < np; c += 4) {
      const __m128 z = _mm_loadu_ps(row + c);
      all &= _mm_movemask_ps(_mm_and_ps(_mm_cmplt_ps(zero, z), _mm_cmple_ps(z, zmax)));
    }
    const __m128 z = _mm_loadu_ps(row + np - 4);
    all &= _mm_movemask_ps(_mm_and_ps(_mm_cmplt_ps(zero, z), _mm_cmple_ps(z, zmax)));
  }
  if (all != 0xF) return -1;
  const __m128 two = _mm_set1_ps(2.0f), eighth = _mm_set1_ps(0.125f);
  // gu(a, b) = ((dx[a][b] + 2 dx[a+1][b]) + dx[a+2][b]) / 8, dx[i][j] = z[i][j+2] − z[i][j];
  // gv(a, b) = ((dy[a][b] + 2 dy[a][b+1]) + dy[a][b+2]) / 8, dy[i][j] = z[i+2][j] − z[i][j]
  // (x / 8 = x · 0.125 exactly).
  auto gradients = [&](int a, int c, __m128& gu, __m128& gv) {
    const float* r0 = p + a * os + c;
    const float* r1 = r0 + os;
    const float* r2 = r1 + os;
    const __m128 dx0 = _mm_sub_ps(_mm_loadu_ps(r0 + 2), _mm_loadu_ps(r0));
    const __m128 dx1 = _mm_sub_ps(_mm_loadu_ps(r1 + 2), _mm_loadu_ps(r1));
    const __m128 dx2 = _mm_sub_ps(_mm_loadu_ps(r2 + 2), _mm_loadu_ps(r2));
    gu = _mm_mul_ps(_mm_add_ps(_mm_add_ps(dx0, _mm_mul_ps(two, dx1)), dx2), eighth);
    const __m128 dy0 = _mm_sub_ps(_mm_loadu_ps(r2), _mm_loadu_ps(r0));
    const __m128 dy1 = _mm_sub_ps(_mm_loadu_ps(r2 + 1), _mm_loadu_ps(r0 + 1));
    const __m128 dy2 = _mm_sub_ps(_mm_loadu_ps(r2 + 2), _mm_loadu_ps(r0 + 2));
    gv = _mm_mul_ps(_mm_add_ps(_mm_add_ps(dy0, _mm_mul_ps(two, dy1)), dy2), eighth);
  };
  // The centre's gradient: window row r, column r.
  float pu = 0, pv = 0;
  {
    __m128 gu, gv;
    const int c = radius - 3 >= 0 ? radius - 3 : 0;  // a chunk containing column r
    gradients(radius, c, gu, gv);
    alignas(16) float tu[4], tv[4];
    _mm_store_ps(tu, gu);
    _mm_store_ps(tv, gv);
    pu = tu[radius - c];
    pv = tv[radius - c];
  }
  if (!(norm2(pu, pv) > min_gradient)) return 0;
  const bool coherent = pu != 0 || pv != 0;
  const __m128 vpu = _mm_set1_ps(pu), vpv = _mm_set1_ps(pv);
  const __m128 all_keep = coherent ? zero : _mm_castsi128_ps(_mm_set1_epi32(-1));
  float su = 0, sv = 0;
  alignas(16) float mu[kMaxSmoothingRadius * 2 + 4], mv[kMaxSmoothingRadius * 2 + 4];
  for (int a = 0; a < nw; ++a) {
    for (int k = 0; k < nchunks; ++k) {
      __m128 gu, gv;
      gradients(a, starts[k], gu, gv);
      const __m128 dot = _mm_add_ps(_mm_mul_ps(gu, vpu), _mm_mul_ps(gv, vpv));
      const __m128 keep = _mm_or_ps(_mm_cmplt_ps(zero, dot), all_keep);
      _mm_storeu_ps(mu + starts[k], _mm_and_ps(keep, gu));
      _mm_storeu_ps(mv + starts[k], _mm_and_ps(keep, gv));
    }
    for (int b = 0; b < nw; ++b) {  // the scalar order (masked terms add +0: no change)
      su += mu[b];
      sv += mv[b];
    }
  }
  return finish_normal(su, sv, nu, nv) ? 1 : 0;
}
#endif

/// 2-D inward normal at (u, v) computed locally (bit-identical to the map's); false when
/// undefined. Fast path: when the (2r+3)² depth patch is inside the image and fully valid, the
/// window's gradients are computed from the patch with the Sobel fast-path expression.
template <typename Scalar>
[[nodiscard]] bool gradient_normal_at(const DepthRef<Scalar>& depth, Eigen::Index u, Eigen::Index v,
                                      int radius, Scalar min_gradient, Scalar& nu, Scalar& nv,
                                      NormalWindow window = NormalWindow::kCoherent) noexcept {
  const Eigen::Index w = depth.cols(), h = depth.rows();
  const Eigen::Index r = radius;
  if (window == NormalWindow::kBox && radius > 0) {
    auto grad = [&](Eigen::Index qu, Eigen::Index qv, Scalar& gu, Scalar& gv) {
      return depth_gradient_fast(depth, qu, qv, gu, gv);
    };
    return box_window_normal(u, v, w, h, radius, min_gradient, grad, nu, nv);
  }
  if (radius <= kMaxSmoothingRadius && u - r - 1 >= 0 && u + r + 1 < w && v - r - 1 >= 0 &&
      v + r + 1 < h) {
#if defined(__SSE2__)
    if constexpr (std::is_same_v<Scalar, float>) {
      if (radius >= 2) {
        const int res = gradient_normal_patch_sse2(
            depth.data() + (v - r - 1) * depth.outerStride() + (u - r - 1), depth.outerStride(),
            radius, min_gradient, nu, nv);
        if (res >= 0) return res == 1;
        auto grad = [&](Eigen::Index qu, Eigen::Index qv, Scalar& gu, Scalar& gv) {
          return depth_gradient_fast(depth, qu, qv, gu, gv);
        };
        return window_normal(u, v, w, h, radius, min_gradient, grad, nu, nv);
      }
    }
#endif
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

/// Column sums of the box pass: out[u] = (((a_0[u] + a_1[u]) + …) + a_{n−1}[u]) for the rows
/// a_i = base + (first + i) · w, i < n (n ≥ 1; the first term alone equals 0 + it: gradients are
/// never −0).
template <typename Scalar>
inline void box_columns(const Scalar* base, Eigen::Index first, Eigen::Index n, Eigen::Index w,
                        Scalar* out) noexcept {
  const Scalar* a = base + first * w;
  for (Eigen::Index u = 0; u < w; ++u) out[u] = a[u];
  for (Eigen::Index i = 1; i < n; ++i) {
    const Scalar* b = a + i * w;
    for (Eigen::Index u = 0; u < w; ++u) out[u] += b[u];
  }
}

/// Interior row sums of the box pass: out[u] = Σ_{k = −r..r} c[u + k] in increasing k, for u in
/// [ib, ie) (all u + k inside the row).
template <typename Scalar>
inline void box_rows(const Scalar* c, Eigen::Index ib, Eigen::Index ie, Eigen::Index r,
                     Scalar* out) noexcept {
  for (Eigen::Index u = ib; u < ie; ++u) out[u] = c[u - r];
  for (Eigen::Index k = -r + 1; k <= r; ++k)
    for (Eigen::Index u = ib; u < ie; ++u) out[u] += c[u + k];
}

// Runtime dispatch to AVX2 for the float row kernels when the build targets plain x86-64 (SSE2)
// and the CPU has AVX2 (as OpenCV dispatches its filters). target("avx2") does not enable FMA,
// so no multiply-add is contracted: the AVX2 kernels give bit-identical results.
#if defined(__SSE2__) && !defined(__AVX2__) && (defined(__GNUC__) || defined(__clang__)) && \
    (defined(__x86_64__) || defined(__i386__))
#define GRASPKIT_NORMALS_AVX2_DISPATCH 1

/// Compiles a function for AVX2 (and AVX, SSE*), without FMA.
#define GRASPKIT_DETAIL_TARGET_AVX2 __attribute__((target("avx2")))

/// True when the CPU supports AVX2 (libgcc's CPU model, read per call: no state of ours).
[[nodiscard]] inline bool cpu_has_avx2() noexcept { return __builtin_cpu_supports("avx2"); }

/// box_columns() and box_rows() for float, compiled for AVX2: `flatten` inlines the generic loop,
/// which the compiler then vectorises with 8 lanes (the same IEEE operations per element, so the
/// same values as the SSE2 and scalar builds of the loop).
GRASPKIT_DETAIL_TARGET_AVX2 __attribute__((flatten)) inline void box_columns_avx2(
    const float* base, Eigen::Index first, Eigen::Index n, Eigen::Index w, float* out) noexcept {
  box_columns(base, first, n, w, out);
}

GRASPKIT_DETAIL_TARGET_AVX2 __attribute__((flatten)) inline void box_rows_avx2(
    const float* c, Eigen::Index ib, Eigen::Index ie, Eigen::Index r, float* out) noexcept {
  box_rows(c, ib, ie, r, out);
}
#endif

#if defined(__SSE2__)
// Vector operations of one instruction set, for the kernels written once for every vector width
// (finish_row_lanes() below, march_inside_lanes() in antipodal.hpp). Each traits type has
// Scalar, Real (kLanes lanes of Scalar) and element-wise IEEE operations, correctly rounded like
// the scalar ones (no FMA): a kernel gives the same values with every traits type.

/// SSE2, 4 floats (Int: 4 int32 lanes).
struct Sse2Float {
  using Scalar = float;
  using Real = __m128;
  using Int = __m128i;
  static constexpr int kLanes = 4;
  static Real load(const float* p) noexcept { return _mm_loadu_ps(p); }
  static void store(float* p, Real x) noexcept { _mm_storeu_ps(p, x); }
  static void store(std::int32_t* p, Int x) noexcept {
    _mm_storeu_si128(reinterpret_cast<__m128i*>(p), x);
  }
  static Real set1(float x) noexcept { return _mm_set1_ps(x); }
  static Real zero() noexcept { return _mm_setzero_ps(); }
  static Real iota() noexcept { return _mm_setr_ps(0, 1, 2, 3); }  ///< lane k holds k
  static Real set_lanes(const float (&x)[4]) noexcept {
    return _mm_setr_ps(x[0], x[1], x[2], x[3]);
  }
  static float last(Real x) noexcept { return _mm_cvtss_f32(_mm_shuffle_ps(x, x, 0xFF)); }
  static Real add(Real a, Real b) noexcept { return _mm_add_ps(a, b); }
  static Real sub(Real a, Real b) noexcept { return _mm_sub_ps(a, b); }
  static Real mul(Real a, Real b) noexcept { return _mm_mul_ps(a, b); }
  static Real div(Real a, Real b) noexcept { return _mm_div_ps(a, b); }
  static Real sqrt(Real a) noexcept { return _mm_sqrt_ps(a); }
  static Real max(Real a, Real b) noexcept { return _mm_max_ps(a, b); }
  static Real min(Real a, Real b) noexcept { return _mm_min_ps(a, b); }
  static Real bit_and(Real a, Real b) noexcept { return _mm_and_ps(a, b); }
  static Real bit_xor(Real a, Real b) noexcept { return _mm_xor_ps(a, b); }
  static Real bit_or(Real a, Real b) noexcept { return _mm_or_ps(a, b); }
  static Real bit_andnot(Real a, Real b) noexcept { return _mm_andnot_ps(a, b); }  ///< ~a & b
  static Real lt(Real a, Real b) noexcept { return _mm_cmplt_ps(a, b); }  ///< lanes 0 / all ones
  static Real le(Real a, Real b) noexcept { return _mm_cmple_ps(a, b); }
  static int movemask(Real m) noexcept { return _mm_movemask_ps(m); }  ///< bit k = lane k's sign
  static Int truncate(Real a) noexcept { return _mm_cvttps_epi32(a); }
  static Real to_real(Int a) noexcept { return _mm_cvtepi32_ps(a); }
  /// Lane k = data[index lane k].
  static Real gather(const float* data, Int index) noexcept {
    const int i0 = _mm_cvtsi128_si32(index);
    const int i1 = _mm_cvtsi128_si32(_mm_shuffle_epi32(index, 0x55));
    const int i2 = _mm_cvtsi128_si32(_mm_shuffle_epi32(index, 0xAA));
    const int i3 = _mm_cvtsi128_si32(_mm_shuffle_epi32(index, 0xFF));
    return _mm_setr_ps(data[i0], data[i1], data[i2], data[i3]);
  }
  /// Mask lanes (0 / all ones) → the bytes 0 / 1 at out[0 .. 4).
  static void store_mask_bytes(std::uint8_t* out, Real m) noexcept {
    const __m128i k16 = _mm_packs_epi32(_mm_castps_si128(m), _mm_castps_si128(m));
    const int k8 = _mm_cvtsi128_si32(_mm_and_si128(_mm_packs_epi16(k16, k16), _mm_set1_epi8(1)));
    std::memcpy(out, &k8, 4);
  }
};

/// SSE2, 2 doubles (the operations finish_row_lanes() and sobel_row_lanes() use).
struct Sse2Double {
  using Scalar = double;
  using Real = __m128d;
  static constexpr int kLanes = 2;
  static Real load(const double* p) noexcept { return _mm_loadu_pd(p); }
  static void store(double* p, Real x) noexcept { _mm_storeu_pd(p, x); }
  static Real set1(double x) noexcept { return _mm_set1_pd(x); }
  static Real zero() noexcept { return _mm_setzero_pd(); }
  static Real add(Real a, Real b) noexcept { return _mm_add_pd(a, b); }
  static Real sub(Real a, Real b) noexcept { return _mm_sub_pd(a, b); }
  static Real mul(Real a, Real b) noexcept { return _mm_mul_pd(a, b); }
  static Real min(Real a, Real b) noexcept { return _mm_min_pd(a, b); }
  static Real div(Real a, Real b) noexcept { return _mm_div_pd(a, b); }
  static Real sqrt(Real a) noexcept { return _mm_sqrt_pd(a); }
  static Real bit_and(Real a, Real b) noexcept { return _mm_and_pd(a, b); }
  static Real bit_xor(Real a, Real b) noexcept { return _mm_xor_pd(a, b); }
  static Real bit_or(Real a, Real b) noexcept { return _mm_or_pd(a, b); }
  static Real bit_andnot(Real a, Real b) noexcept { return _mm_andnot_pd(a, b); }
  static Real lt(Real a, Real b) noexcept { return _mm_cmplt_pd(a, b); }
  static Real le(Real a, Real b) noexcept { return _mm_cmple_pd(a, b); }
  static int movemask(Real m) noexcept { return _mm_movemask_pd(m); }
  static void store_mask_bytes(std::uint8_t* out, Real m) noexcept {
    const int bits = _mm_movemask_pd(m);
    out[0] = static_cast<std::uint8_t>(bits & 1);
    out[1] = static_cast<std::uint8_t>((bits >> 1) & 1);
  }
};

#if defined(GRASPKIT_NORMALS_AVX2_DISPATCH)
/// AVX2, 8 floats (Int: 8 int32 lanes); callable from GRASPKIT_DETAIL_TARGET_AVX2 code only.
struct Avx2Float {
  using Scalar = float;
  using Real = __m256;
  using Int = __m256i;
  static constexpr int kLanes = 8;
  GRASPKIT_DETAIL_TARGET_AVX2 static Real load(const float* p) noexcept {
    return _mm256_loadu_ps(p);
  }
  GRASPKIT_DETAIL_TARGET_AVX2 static void store(float* p, Real x) noexcept {
    _mm256_storeu_ps(p, x);
  }
  GRASPKIT_DETAIL_TARGET_AVX2 static void store(std::int32_t* p, Int x) noexcept {
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(p), x);
  }
  GRASPKIT_DETAIL_TARGET_AVX2 static Real set1(float x) noexcept { return _mm256_set1_ps(x); }
  GRASPKIT_DETAIL_TARGET_AVX2 static Real zero() noexcept { return _mm256_setzero_ps(); }
  GRASPKIT_DETAIL_TARGET_AVX2 static Real iota() noexcept {
    return _mm256_setr_ps(0, 1, 2, 3, 4, 5, 6, 7);
  }
  GRASPKIT_DETAIL_TARGET_AVX2 static Real set_lanes(const float (&x)[8]) noexcept {
    return _mm256_setr_ps(x[0], x[1], x[2], x[3], x[4], x[5], x[6], x[7]);
  }
  GRASPKIT_DETAIL_TARGET_AVX2 static float last(Real x) noexcept {
    const __m128 high = _mm256_extractf128_ps(x, 1);
    return _mm_cvtss_f32(_mm_shuffle_ps(high, high, 0xFF));
  }
  GRASPKIT_DETAIL_TARGET_AVX2 static Real add(Real a, Real b) noexcept {
    return _mm256_add_ps(a, b);
  }
  GRASPKIT_DETAIL_TARGET_AVX2 static Real sub(Real a, Real b) noexcept {
    return _mm256_sub_ps(a, b);
  }
  GRASPKIT_DETAIL_TARGET_AVX2 static Real mul(Real a, Real b) noexcept {
    return _mm256_mul_ps(a, b);
  }
  GRASPKIT_DETAIL_TARGET_AVX2 static Real div(Real a, Real b) noexcept {
    return _mm256_div_ps(a, b);
  }
  GRASPKIT_DETAIL_TARGET_AVX2 static Real sqrt(Real a) noexcept { return _mm256_sqrt_ps(a); }
  GRASPKIT_DETAIL_TARGET_AVX2 static Real max(Real a, Real b) noexcept {
    return _mm256_max_ps(a, b);
  }
  GRASPKIT_DETAIL_TARGET_AVX2 static Real min(Real a, Real b) noexcept {
    return _mm256_min_ps(a, b);
  }
  GRASPKIT_DETAIL_TARGET_AVX2 static Real bit_and(Real a, Real b) noexcept {
    return _mm256_and_ps(a, b);
  }
  GRASPKIT_DETAIL_TARGET_AVX2 static Real bit_xor(Real a, Real b) noexcept {
    return _mm256_xor_ps(a, b);
  }
  GRASPKIT_DETAIL_TARGET_AVX2 static Real bit_or(Real a, Real b) noexcept {
    return _mm256_or_ps(a, b);
  }
  GRASPKIT_DETAIL_TARGET_AVX2 static Real bit_andnot(Real a, Real b) noexcept {
    return _mm256_andnot_ps(a, b);
  }
  GRASPKIT_DETAIL_TARGET_AVX2 static Real lt(Real a, Real b) noexcept {
    return _mm256_cmp_ps(a, b, _CMP_LT_OQ);
  }
  GRASPKIT_DETAIL_TARGET_AVX2 static Real le(Real a, Real b) noexcept {
    return _mm256_cmp_ps(a, b, _CMP_LE_OQ);
  }
  GRASPKIT_DETAIL_TARGET_AVX2 static int movemask(Real m) noexcept { return _mm256_movemask_ps(m); }
  GRASPKIT_DETAIL_TARGET_AVX2 static Int truncate(Real a) noexcept {
    return _mm256_cvttps_epi32(a);
  }
  GRASPKIT_DETAIL_TARGET_AVX2 static Real to_real(Int a) noexcept { return _mm256_cvtepi32_ps(a); }
  GRASPKIT_DETAIL_TARGET_AVX2 static Real gather(const float* data, Int index) noexcept {
    return _mm256_i32gather_ps(data, index, 4);
  }
  GRASPKIT_DETAIL_TARGET_AVX2 static void store_mask_bytes(std::uint8_t* out, Real m) noexcept {
    const __m256i k = _mm256_castps_si256(m);
    const __m128i k16 = _mm_packs_epi32(_mm256_castsi256_si128(k), _mm256_extracti128_si256(k, 1));
    const __m128i k8 = _mm_and_si128(_mm_packs_epi16(k16, k16), _mm_set1_epi8(1));
    _mm_storel_epi64(reinterpret_cast<__m128i*>(out), k8);
  }
};
#endif

// A function's target attribute cannot depend on a template argument, and a function compiled
// without AVX2 can neither inline nor call (by value) the AVX2 operations. So each kernel that
// is written once for every traits type is a macro defining a function template over S:
// expanded once with no attributes (SSE2 traits) and once with GRASPKIT_DETAIL_TARGET_AVX2.

/// finish_row()'s vector loop, S::kLanes pixels at a time from column u while they fit before
/// u_end: the scalar expressions of window_pixel() / finish_normal() (no sqrt, division or
/// comparison differs from the scalar one: bit-identical). `same` (r = 0): the window sums are
/// the gradients, |G| = |g(p)| is computed once. @return the first column not processed.
#define GRASPKIT_DETAIL_FINISH_ROW_LANES(ATTRIBUTES, NAME)                                      \
  template <typename S, typename T = typename S::Scalar>                                        \
  ATTRIBUTES inline Eigen::Index NAME(const T* drow, const T* pu_row, const T* pv_row,          \
                                      const T* su, const T* sv, Eigen::Index u,                 \
                                      Eigen::Index u_end, T min_gradient, bool same, T* nu_row, \
                                      T* nv_row, std::uint8_t* valid_row) noexcept {            \
    using Real = typename S::Real;                                                              \
    const Real zero = S::zero(), maxv = S::set1(std::numeric_limits<T>::max());                 \
    const Real ming = S::set1(min_gradient), sign = S::set1(-T(0));                             \
    for (; u + S::kLanes <= u_end; u += S::kLanes) {                                            \
      const Real z = S::load(drow + u);                                                         \
      const Real ok = S::bit_and(S::lt(zero, z), S::le(z, maxv)); /* depth_ok(z) */             \
      const Real pu = S::load(pu_row + u), pv = S::load(pv_row + u);                            \
      const Real pn = S::sqrt(S::add(S::mul(pu, pu), S::mul(pv, pv))); /* |g(p)| */             \
      const Real a = S::load(su + u), b = S::load(sv + u);                                      \
      const Real g = same ? pn : S::sqrt(S::add(S::mul(a, a), S::mul(b, b))); /* |G| */         \
      const Real keep = S::bit_and(S::bit_and(ok, S::lt(ming, pn)), S::lt(zero, g));            \
      S::store(nu_row + u, S::bit_and(keep, S::div(S::bit_xor(a, sign), g))); /* -G / |G| */    \
      S::store(nv_row + u, S::bit_and(keep, S::div(S::bit_xor(b, sign), g)));                   \
      S::store_mask_bytes(valid_row + u, keep);                                                 \
    }                                                                                           \
    return u;                                                                                   \
  }

GRASPKIT_DETAIL_FINISH_ROW_LANES(, finish_row_lanes)
#if defined(GRASPKIT_NORMALS_AVX2_DISPATCH)
GRASPKIT_DETAIL_FINISH_ROW_LANES(GRASPKIT_DETAIL_TARGET_AVX2, finish_row_lanes_avx2)
#endif
#undef GRASPKIT_DETAIL_FINISH_ROW_LANES

/// depth_gradient_at() for the S::kLanes pixels u .. u + S::kLanes − 1 of one row (1 ≤ u,
/// u + S::kLanes < w), from the depth rows above (r0), at (r1) and below (r2); `top` / `bottom`
/// are all-ones lanes, or zero when that row is outside the image (its pointer is then any
/// readable row). Each line's difference and length are selected with masks (a missing line adds
/// +0 to the sums, which are never −0: bit-identical to skipping it), G = Σ wᵢ Δzᵢ / Σ wᵢ lenᵢ
/// with the same operations; with kFinish also the normal and validity (finish_pixel()).
#define GRASPKIT_DETAIL_SOBEL_GENERAL_LANES(ATTRIBUTES, NAME)                                      \
  template <bool kFinish, typename S, typename T = typename S::Scalar>                             \
  ATTRIBUTES inline void NAME(const T* r0, const T* r1, const T* r2, typename S::Real top,         \
                              typename S::Real bottom, Eigen::Index u, T min_gradient, T* gur,     \
                              T* gvr, T* nur, T* nvr, std::uint8_t* valr) noexcept {               \
    using Real = typename S::Real;                                                                 \
    const Real zero = S::zero(), one = S::set1(T(1)), two = S::set1(T(2));                         \
    const Real maxv = S::set1(std::numeric_limits<T>::max());                                      \
    const T* rows[3] = {r0, r1, r2};                                                               \
    const Real inside[3] = {top, S::le(zero, zero), bottom};                                       \
    Real z[3][3], k[3][3]; /* depths and depth_ok() masks, [row][column] */                        \
    for (int i = 0; i < 3; ++i) {                                                                  \
      for (int j = 0; j < 3; ++j) {                                                                \
        z[i][j] = S::load(rows[i] + u - 1 + j);                                                    \
        k[i][j] = S::bit_and(inside[i], S::bit_and(S::lt(zero, z[i][j]), S::le(z[i][j], maxv)));   \
      }                                                                                            \
    }                                                                                              \
    Real su = zero, sv = zero, lu = zero, lv = zero;                                               \
    for (int i = 0; i < 3; ++i) {                                                                  \
      const Real wi = i == 1 ? two : one;                                                          \
      for (int axis = 0; axis < 2; ++axis) { /* u: row i, v: column i (values at −1, 0, +1) */   \
        const Real zm = axis == 0 ? z[i][0] : z[0][i], km = axis == 0 ? k[i][0] : k[0][i];         \
        const Real z0 = axis == 0 ? z[i][1] : z[1][i], kc = axis == 0 ? k[i][1] : k[1][i];         \
        const Real zp = axis == 0 ? z[i][2] : z[2][i], kp = axis == 0 ? k[i][2] : k[2][i];         \
        const Real both = S::bit_and(km, kp);                                                      \
        const Real cp = S::bit_andnot(both, S::bit_and(kc, kp));                                   \
        const Real cm = S::bit_andnot(kp, S::bit_and(kc, km));                                     \
        const Real num =                                                                           \
            S::bit_or(S::bit_or(S::bit_and(both, S::sub(zp, zm)), S::bit_and(cp, S::sub(zp, z0))), \
                      S::bit_and(cm, S::sub(z0, zm)));                                             \
        const Real len = S::bit_or(S::bit_and(both, two), S::bit_and(S::bit_or(cp, cm), one));     \
        if (axis == 0) {                                                                           \
          su = S::add(su, S::mul(wi, num));                                                        \
          lu = S::add(lu, S::mul(wi, len));                                                        \
        } else {                                                                                   \
          sv = S::add(sv, S::mul(wi, num));                                                        \
          lv = S::add(lv, S::mul(wi, len));                                                        \
        }                                                                                          \
      }                                                                                            \
    }                                                                                              \
    const Real centre = k[1][1];                                                                   \
    const Real gu = S::bit_and(S::bit_and(centre, S::lt(zero, lu)), S::div(su, lu));               \
    const Real gv = S::bit_and(S::bit_and(centre, S::lt(zero, lv)), S::div(sv, lv));               \
    S::store(gur + u, gu);                                                                         \
    S::store(gvr + u, gv);                                                                         \
    if constexpr (kFinish) {                                                                       \
      const Real ming = S::set1(min_gradient), sign = S::set1(-T(0));                              \
      const Real g = S::sqrt(S::add(S::mul(gu, gu), S::mul(gv, gv)));                              \
      const Real keep = S::bit_and(centre, S::bit_and(S::lt(ming, g), S::lt(zero, g)));            \
      S::store(nur + u, S::bit_and(keep, S::div(S::bit_xor(gu, sign), g)));                        \
      S::store(nvr + u, S::bit_and(keep, S::div(S::bit_xor(gv, sign), g)));                        \
      S::store_mask_bytes(valr + u, keep);                                                         \
    }                                                                                              \
  }

/// Pass 1 of the map for the interior columns [1, w − 1) of one row (w − 2 ≥ S::kLanes),
/// S::kLanes pixels at a time (the last chunk overlapping its neighbour; recomputing a pixel
/// gives the same values). Inside rows (top and bottom): the Sobel fast-path expression of
/// depth_gradient_fast() (x / 8 = x · 0.125 exactly) and, with kFinish (r = 0), the normal and
/// validity of finish_pixel() from the gradients still in registers. Only a chunk whose 3 × 3
/// neighbourhoods meet the columns [bad_begin, bad_end) (where the three rows may hold a missing
/// depth) is tested: when one of its pixels has a 3 × 3 depth that is not valid (0 < z ≤ max:
/// the minimum is > 0 and the sum ≤ max, since a NaN makes the sum NaN and an infinity makes it
/// infinite or NaN; a finite sum that overflows is only a needless fallback) the chunk is
/// recomputed by GENERAL (the missing-aware lanes above). The first and last row (top or bottom
/// false) use GENERAL throughout.
#define GRASPKIT_DETAIL_SOBEL_ROW_LANES(ATTRIBUTES, NAME, GENERAL)                                \
  template <bool kFinish, typename S, typename T = typename S::Scalar>                            \
  ATTRIBUTES inline void NAME(const T* r0, const T* r1, const T* r2, bool top, bool bottom,       \
                              Eigen::Index w, Eigen::Index bad_begin, Eigen::Index bad_end,       \
                              T min_gradient, T* gur, T* gvr, T* nur, T* nvr,                     \
                              std::uint8_t* valr) noexcept {                                      \
    using Real = typename S::Real;                                                                \
    constexpr int kAll = (1 << S::kLanes) - 1;                                                    \
    const Real zero = S::zero(), maxv = S::set1(std::numeric_limits<T>::max());                   \
    const Real two = S::set1(T(2)), eighth = S::set1(T(0.125));                                   \
    const Real ming = S::set1(min_gradient), sign = S::set1(-T(0));                               \
    const Real all = S::le(zero, zero);                                                           \
    const Eigen::Index last = w - 1 - S::kLanes; /* start of the last chunk */                    \
    if (!(top && bottom)) {                                                                       \
      const Real t = top ? all : zero, b = bottom ? all : zero;                                   \
      for (Eigen::Index u = 1;; u += S::kLanes) {                                                 \
        if (u > last) u = last;                                                                   \
        GENERAL<kFinish, S>(r0, r1, r2, t, b, u, min_gradient, gur, gvr, nur, nvr, valr);         \
        if (u == last) break;                                                                     \
      }                                                                                           \
      return;                                                                                     \
    }                                                                                             \
    for (Eigen::Index u = 1;; u += S::kLanes) {                                                   \
      if (u > last) u = last;                                                                     \
      const Real a0 = S::load(r0 + u - 1), a1 = S::load(r0 + u), a2 = S::load(r0 + u + 1);        \
      const Real b0 = S::load(r1 + u - 1), b1 = S::load(r1 + u), b2 = S::load(r1 + u + 1);        \
      const Real c0 = S::load(r2 + u - 1), c1 = S::load(r2 + u), c2 = S::load(r2 + u + 1);        \
      bool fast = true;                                                                           \
      if (u <= bad_end && u + S::kLanes >= bad_begin) { /* [u − 1, u + kLanes] meets them */    \
        const Real lo = S::min(S::min(S::min(a0, a1), S::min(a2, b0)),                            \
                               S::min(S::min(b1, b2), S::min(S::min(c0, c1), c2)));               \
        const Real sum = S::add(S::add(S::add(a0, a1), S::add(a2, b0)),                           \
                                S::add(S::add(b1, b2), S::add(S::add(c0, c1), c2)));              \
        fast = S::movemask(S::bit_and(S::lt(zero, lo), S::le(sum, maxv))) == kAll;                \
      }                                                                                           \
      if (!fast) {                                                                                \
        GENERAL<kFinish, S>(r0, r1, r2, all, all, u, min_gradient, gur, gvr, nur, nvr, valr);     \
      } else {                                                                                    \
        const Real gu = S::mul(                                                                   \
            S::add(S::add(S::sub(a2, a0), S::mul(two, S::sub(b2, b0))), S::sub(c2, c0)), eighth); \
        const Real gv = S::mul(                                                                   \
            S::add(S::add(S::sub(c0, a0), S::mul(two, S::sub(c1, a1))), S::sub(c2, a2)), eighth); \
        S::store(gur + u, gu);                                                                    \
        S::store(gvr + u, gv);                                                                    \
        if constexpr (kFinish) { /* G = g(p), |G| = |g(p)|; every depth is valid */               \
          const Real g = S::sqrt(S::add(S::mul(gu, gu), S::mul(gv, gv)));                         \
          const Real keep = S::bit_and(S::lt(ming, g), S::lt(zero, g));                           \
          S::store(nur + u, S::bit_and(keep, S::div(S::bit_xor(gu, sign), g))); /* -g / |g| */    \
          S::store(nvr + u, S::bit_and(keep, S::div(S::bit_xor(gv, sign), g)));                   \
          S::store_mask_bytes(valr + u, keep);                                                    \
        }                                                                                         \
      }                                                                                           \
      if (u == last) break;                                                                       \
    }                                                                                             \
  }

/// invalid_span() for a row of w ≥ S::kLanes depths, S::kLanes at a time (the last chunk
/// overlapping its neighbour): a chunk with a depth that is not valid (depth_ok()) widens the span.
#define GRASPKIT_DETAIL_INVALID_SPAN_LANES(ATTRIBUTES, NAME)                     \
  template <typename S, typename T = typename S::Scalar>                         \
  ATTRIBUTES inline void NAME(const T* row, Eigen::Index w, Eigen::Index& begin, \
                              Eigen::Index& end) noexcept {                      \
    using Real = typename S::Real;                                               \
    constexpr int kAll = (1 << S::kLanes) - 1;                                   \
    const Real zero = S::zero(), maxv = S::set1(std::numeric_limits<T>::max());  \
    const Eigen::Index last = w - S::kLanes;                                     \
    begin = w;                                                                   \
    end = 0;                                                                     \
    for (Eigen::Index u = 0;; u += S::kLanes) {                                  \
      if (u > last) u = last;                                                    \
      const Real z = S::load(row + u);                                           \
      if (S::movemask(S::bit_and(S::lt(zero, z), S::le(z, maxv))) != kAll) {     \
        if (u < begin) begin = u;                                                \
        end = u + S::kLanes;                                                     \
      }                                                                          \
      if (u == last) break;                                                      \
    }                                                                            \
  }

GRASPKIT_DETAIL_INVALID_SPAN_LANES(, invalid_span_lanes)
GRASPKIT_DETAIL_SOBEL_GENERAL_LANES(, sobel_general_lanes)
GRASPKIT_DETAIL_SOBEL_ROW_LANES(, sobel_row_lanes, sobel_general_lanes)
#if defined(GRASPKIT_NORMALS_AVX2_DISPATCH)
GRASPKIT_DETAIL_INVALID_SPAN_LANES(GRASPKIT_DETAIL_TARGET_AVX2, invalid_span_lanes_avx2)
GRASPKIT_DETAIL_SOBEL_GENERAL_LANES(GRASPKIT_DETAIL_TARGET_AVX2, sobel_general_lanes_avx2)
GRASPKIT_DETAIL_SOBEL_ROW_LANES(GRASPKIT_DETAIL_TARGET_AVX2, sobel_row_lanes_avx2,
                                sobel_general_lanes_avx2)
#endif
#undef GRASPKIT_DETAIL_SOBEL_ROW_LANES
#undef GRASPKIT_DETAIL_SOBEL_GENERAL_LANES
#undef GRASPKIT_DETAIL_INVALID_SPAN_LANES
#endif

/// Final step of the map for one pixel: n = −G/|G| (valid = 1) when the depth z is valid,
/// |g(p)| > min_gradient and |G| > 0, else n = 0 and valid = 0 (window_pixel()'s expressions).
template <typename Scalar>
inline void finish_pixel(Scalar z, Scalar pu, Scalar pv, Scalar su, Scalar sv, Scalar min_gradient,
                         Scalar& nu, Scalar& nv, std::uint8_t& valid) noexcept {
  nu = 0;
  nv = 0;
  valid = 0;
  if (!depth_ok(z) || !(norm2(pu, pv) > min_gradient)) return;
  if (finish_normal(su, sv, nu, nv)) valid = 1;
}

/// Final step of the map for the pixels [u_begin, u_end) of one row, from the window sums: the
/// scalar expressions of window_pixel() / finish_normal(); vectorised with SSE2 (whose sqrt and
/// division are correctly rounded like the scalar ones: bit-identical), AVX2 when dispatched
/// (float), scalar otherwise and for the remaining columns.
template <typename Scalar>
inline void finish_row(const Scalar* drow, const Scalar* pu_row, const Scalar* pv_row,
                       const Scalar* su, const Scalar* sv, Eigen::Index u_begin, Eigen::Index u_end,
                       Scalar min_gradient, Scalar* nu_row, Scalar* nv_row,
                       std::uint8_t* valid_row) noexcept {
  Eigen::Index u = u_begin;
#if defined(__SSE2__)
  const bool same = su == pu_row && sv == pv_row;  // r = 0: |G| = |g(p)|, computed once
  if constexpr (std::is_same_v<Scalar, float>) {
#if defined(GRASPKIT_NORMALS_AVX2_DISPATCH)
    if (cpu_has_avx2())
      u = finish_row_lanes_avx2<Avx2Float>(drow, pu_row, pv_row, su, sv, u, u_end, min_gradient,
                                           same, nu_row, nv_row, valid_row);
#endif
    u = finish_row_lanes<Sse2Float>(drow, pu_row, pv_row, su, sv, u, u_end, min_gradient, same,
                                    nu_row, nv_row, valid_row);
  } else if constexpr (std::is_same_v<Scalar, double>) {
    u = finish_row_lanes<Sse2Double>(drow, pu_row, pv_row, su, sv, u, u_end, min_gradient, same,
                                     nu_row, nv_row, valid_row);
  }
#endif
  for (; u < u_end; ++u) {
    finish_pixel(drow[u], pu_row[u], pv_row[u], su[u], sv[u], min_gradient, nu_row[u], nv_row[u],
                 valid_row[u]);
  }
}

/// The columns [begin, end) of one depth row (w ≥ 1) outside which every depth is valid, to
/// S::kLanes columns (begin = w, end = 0 when the whole row is valid); vectorised as
/// invalid_span_lanes() when the row holds a vector.
template <typename Scalar>
inline void invalid_span(const Scalar* row, Eigen::Index w, Eigen::Index& begin,
                         Eigen::Index& end) noexcept {
#if defined(__SSE2__)
  if constexpr (std::is_same_v<Scalar, float>) {
#if defined(GRASPKIT_NORMALS_AVX2_DISPATCH)
    if (w >= Avx2Float::kLanes && cpu_has_avx2()) {
      invalid_span_lanes_avx2<Avx2Float>(row, w, begin, end);
      return;
    }
#endif
    if (w >= Sse2Float::kLanes) {
      invalid_span_lanes<Sse2Float>(row, w, begin, end);
      return;
    }
  } else if constexpr (std::is_same_v<Scalar, double>) {
    if (w >= Sse2Double::kLanes) {
      invalid_span_lanes<Sse2Double>(row, w, begin, end);
      return;
    }
  }
#endif
  begin = w;
  end = 0;
  for (Eigen::Index u = 0; u < w; ++u) {
    if (depth_ok(row[u])) continue;
    begin = std::min(begin, u);
    end = u + 1;
  }
}

/// Pass 1 of the map for one row: the gradients and, with `finish` (r = 0), the normals and
/// validity of the columns [1, w − 1), from the depth rows above (r0), at (r1) and below (r2);
/// `top` / `bottom` false when that row is outside the image (its pointer is then any readable
/// row, e.g. r1); the three rows' depths are valid outside the columns [bad_begin, bad_end).
/// Vectorised (AVX2 when dispatched, SSE2): bit-identical to depth_gradient_at() and
/// finish_pixel(). @return false when the row is too narrow for a vector (or there is no SSE2):
/// nothing is written, the caller uses the scalar path.
template <typename Scalar>
inline bool sobel_row(const Scalar* r0, const Scalar* r1, const Scalar* r2, bool top, bool bottom,
                      Eigen::Index w, Eigen::Index bad_begin, Eigen::Index bad_end, bool finish,
                      Scalar min_gradient, Scalar* gur, Scalar* gvr, Scalar* nur, Scalar* nvr,
                      std::uint8_t* valr) noexcept {
#if defined(__SSE2__)
  if constexpr (std::is_same_v<Scalar, float>) {
#if defined(GRASPKIT_NORMALS_AVX2_DISPATCH)
    if (w - 2 >= Avx2Float::kLanes && cpu_has_avx2()) {
      if (finish) {
        sobel_row_lanes_avx2<true, Avx2Float>(r0, r1, r2, top, bottom, w, bad_begin, bad_end,
                                              min_gradient, gur, gvr, nur, nvr, valr);
      } else {
        sobel_row_lanes_avx2<false, Avx2Float>(r0, r1, r2, top, bottom, w, bad_begin, bad_end,
                                               min_gradient, gur, gvr, nur, nvr, valr);
      }
      return true;
    }
#endif
    if (w - 2 >= Sse2Float::kLanes) {
      if (finish) {
        sobel_row_lanes<true, Sse2Float>(r0, r1, r2, top, bottom, w, bad_begin, bad_end,
                                         min_gradient, gur, gvr, nur, nvr, valr);
      } else {
        sobel_row_lanes<false, Sse2Float>(r0, r1, r2, top, bottom, w, bad_begin, bad_end,
                                          min_gradient, gur, gvr, nur, nvr, valr);
      }
      return true;
    }
  } else if constexpr (std::is_same_v<Scalar, double>) {
    if (w - 2 >= Sse2Double::kLanes) {
      if (finish) {
        sobel_row_lanes<true, Sse2Double>(r0, r1, r2, top, bottom, w, bad_begin, bad_end,
                                          min_gradient, gur, gvr, nur, nvr, valr);
      } else {
        sobel_row_lanes<false, Sse2Double>(r0, r1, r2, top, bottom, w, bad_begin, bad_end,
                                           min_gradient, gur, gvr, nur, nvr, valr);
      }
      return true;
    }
  }
#else
  (void)r0, (void)r1, (void)r2, (void)top, (void)bottom, (void)w, (void)bad_begin, (void)bad_end;
  (void)finish, (void)min_gradient;
  (void)gur, (void)gvr, (void)nur, (void)nvr, (void)valr;
#endif
  return false;
}

/// The map. Pass 1, row by row (sobel_row()): the Sobel fast-path gradients of the pixels whose
/// 3 × 3 depths are all valid, their validity tested in the same vector pass; chunks that fail
/// the test and the first / last rows use the vector missing-aware formula
/// (sobel_general_lanes). Only the columns 0 and W − 1 and rows too narrow for a vector are
/// scalar (depth_gradient_fast(), i.e. depth_gradient_at() where a depth is missing). r = 0:
/// the window is the pixel itself, so the normals are finished in the same pass (the gradients
/// are still in registers). kBox: separable column and row sums. kCoherent: window sums in
/// register-blocked packets over the interior and window_pixel() at the border. Results are
/// bit-identical to the per-pixel definitions.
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
  const Eigen::Index r = options.smoothing_radius;
  const Scalar ming = options.min_gradient;
  // r = 0: G = g(p) when g(p) · g(p) > 0, else G = 0 (then |G| = |g(p)| = 0 too).
  const bool finish = r == 0;
  // The columns of rows v − 1, v, v + 1 that may hold a missing depth (slot = row mod 3), each
  // found just before the row is first read by the gradients (it is then in cache).
  Eigen::Index span[3][2];
  invalid_span(depth.data(), w, span[0][0], span[0][1]);
  for (Eigen::Index v = 0; v < h; ++v) {
    const Scalar* drow = depth.data() + v * ds;
    Scalar* gur = gu_data + v * w;
    Scalar* gvr = gv_data + v * w;
    Scalar* nur = out.normal_u.data() + v * w;
    Scalar* nvr = out.normal_v.data() + v * w;
    std::uint8_t* valr = out.valid.data() + v * w;
    const bool top = v > 0, bottom = v + 1 < h;
    auto scalar = [&](Eigen::Index u) {
      if (!depth_gradient_fast(depth, u, v, gur[u], gvr[u])) gur[u] = gvr[u] = 0;
      if (finish) {
        finish_pixel(drow[u], gur[u], gvr[u], gur[u], gvr[u], ming, nur[u], nvr[u], valr[u]);
      }
    };
    Eigen::Index bad_begin = w, bad_end = 0;  // the union of the spans of rows v − 1 .. v + 1
    if (bottom) invalid_span(drow + ds, w, span[(v + 1) % 3][0], span[(v + 1) % 3][1]);
    for (Eigen::Index q = std::max<Eigen::Index>(0, v - 1); q <= std::min(h - 1, v + 1); ++q) {
      bad_begin = std::min(bad_begin, span[q % 3][0]);
      bad_end = std::max(bad_end, span[q % 3][1]);
    }
    if (w >= 3 && sobel_row(top ? drow - ds : drow, drow, bottom ? drow + ds : drow, top, bottom, w,
                            bad_begin, bad_end, finish, ming, gur, gvr, nur, nvr, valr)) {
      scalar(0);
      scalar(w - 1);
    } else {
      for (Eigen::Index u = 0; u < w; ++u) scalar(u);
    }
  }
  if (finish) return;
  if (options.window == NormalWindow::kBox) {
    // Separable box sums: column sums over the clamped rows v − r .. v + r (increasing rows),
    // then the clamped columns u − r .. u + r in increasing order: box_window_normal()'s order.
    // Both loops run over contiguous rows (the compiler vectorises them); O(r) per pixel.
    std::vector<Scalar> cu(static_cast<std::size_t>(w)), cv(static_cast<std::size_t>(w));
    std::vector<Scalar> bu(static_cast<std::size_t>(w)), bv(static_cast<std::size_t>(w));
    Scalar* cup = cu.data();
    Scalar* cvp = cv.data();
    Scalar* bup = bu.data();
    Scalar* bvp = bv.data();
    bool avx2 = false;
#if defined(GRASPKIT_NORMALS_AVX2_DISPATCH)
    if constexpr (std::is_same_v<Scalar, float>) avx2 = cpu_has_avx2();
#endif
    for (Eigen::Index v = 0; v < h; ++v) {
      const Eigen::Index q0 = std::max<Eigen::Index>(0, v - r);
      const Eigen::Index nq = std::min<Eigen::Index>(h - 1, v + r) - q0 + 1;
      const Eigen::Index ib = std::min(r, w), ie = std::max(ib, w - r);  // interior [ib, ie)
#if defined(GRASPKIT_NORMALS_AVX2_DISPATCH)
      if constexpr (std::is_same_v<Scalar, float>) {
        if (avx2) {
          box_columns_avx2(gu_data, q0, nq, w, cup);
          box_columns_avx2(gv_data, q0, nq, w, cvp);
          box_rows_avx2(cup, ib, ie, r, bup);
          box_rows_avx2(cvp, ib, ie, r, bvp);
        }
      }
#endif
      if (!avx2) {
        box_columns(gu_data, q0, nq, w, cup);
        box_columns(gv_data, q0, nq, w, cvp);
        box_rows(cup, ib, ie, r, bup);
        box_rows(cvp, ib, ie, r, bvp);
      }
      auto clamped = [&](Eigen::Index u) {
        Scalar x = 0, y = 0;
        for (Eigen::Index qu = std::max<Eigen::Index>(0, u - r);
             qu <= std::min<Eigen::Index>(w - 1, u + r); ++qu) {
          x += cup[qu];
          y += cvp[qu];
        }
        bup[u] = x;
        bvp[u] = y;
      };
      for (Eigen::Index u = 0; u < ib; ++u) clamped(u);
      for (Eigen::Index u = ie; u < w; ++u) clamped(u);
      finish_row(depth.data() + v * ds, gu_data + v * w, gv_data + v * w, bup, bvp, 0, w, ming,
                 out.normal_u.data() + v * w, out.normal_v.data() + v * w,
                 out.valid.data() + v * w);
    }
    return;
  }
  // Pass 2. Vector strips cover the columns [r, w − r) of the rows [r, h − r) in groups of 2P.
  constexpr Eigen::Index kStrip = 2 * Eigen::internal::packet_traits<Scalar>::size;
  constexpr bool kVector = kStrip > 2;
  std::vector<Scalar> su(static_cast<std::size_t>(w)), sv(static_cast<std::size_t>(w));
  for (Eigen::Index v = 0; v < h; ++v) {
    const Scalar* drow = depth.data() + v * ds;
    Scalar* nur = out.normal_u.data() + v * w;
    Scalar* nvr = out.normal_v.data() + v * w;
    std::uint8_t* valr = out.valid.data() + v * w;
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
/// @throws std::invalid_argument for an empty image, relative_jump_threshold not finite > 0,
///         min_gradient not finite ≥ 0, smoothing_radius outside 0..8 or window not a
///         NormalWindow enumerator.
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
