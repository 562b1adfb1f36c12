#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "graspkit/core/error.hpp"
#include "graspkit/core/types.hpp"
#include "graspkit/image/detail/image_common.hpp"
#include "graspkit/image/morphology.hpp"

/// @file
/// Filling of missing depth (0 or NaN) in a tabletop depth image, in the spirit of Ku, Harakeh and
/// Waslander 2018, "In defense of classical image processing: fast depth completion on the CPU"
/// (dilations, hole fill, smoothing), re-tuned for an RGB-D camera above a table:
///  1. far-side boundary fill (kFarSide, default): for each missing pixel, the nearest valid pixel
///     along each of the 8 grid directions is found (8 linear scans, O(N)); of these boundary
///     samples only the far-side cluster (depth ≥ max − far_tolerance) is used, interpolated with
///     inverse-distance weights (exact linear interpolation between two opposite samples). A hole
///     between an object and the table (an RGB-D shadow) therefore takes the table's depth and
///     the object is not fattened; a hole inside a surface is interpolated from all sides.
///     kInvertedDilation instead follows Ku et al.'s order (dilate the inverted depth 100 − z with
///     a diamond, then a 7 × 7 rectangle: the NEAREST side wins, objects grow by 1–3 px);
///  2. propagation for what step 1 left (pixels with no valid pixel on any of the 8 rays, or
///     beyond the 7 × 7 reach of kInvertedDilation; border bands): ring by ring (a geodesic
///     3 × 3 dilation restricted to the holes, run with a frontier queue, at most max_iterations
///     rings), each pixel from the far-side cluster of its known 8-neighbours (synchronous
///     rings: independent of the scan order);
///  3. smoothing of the filled pixels only (a box bilateral filter: mean or median of the known
///     pixels of a k × k window within smoothing_tolerance of the pixel), so seams are removed
///     without mixing object and table depths. Valid pixels are kept bit-exactly unless
///     smooth_valid is set.
/// The result never contains NaN: pixels that could not be filled (no valid pixel at all, or
/// max_iterations reached) are 0 and counted in num_unfilled.

namespace graspkit {

/// Smoothing applied in step 3 of fill_holes().
enum class HoleSmoothing {
  kNone,    ///< Keep the values of steps 1–2.
  kMean,    ///< Mean of the in-range known pixels of the window.
  kMedian,  ///< Median of the in-range known pixels of the window (lower median for even counts).
};

/// Step-1 method of fill_holes().
enum class HoleFillMethod {
  kFarSide,           ///< Tabletop default: far-side boundary interpolation (objects not fattened).
  kInvertedDilation,  ///< Ku et al.'s order: dilation of the inverted depth (nearest side wins).
};

/// Options of fill_holes() (defaults tuned for a tabletop RGB-D camera at 0.5–1.5 m).
struct HoleFillOptions {
  HoleFillMethod method = HoleFillMethod::kFarSide;  ///< Step 1.
  int dilation_kernel = 5;      ///< Diamond size of kInvertedDilation (odd ≥ 1).
  double far_tolerance = 0.01;  ///< Metres: width of the far-side cluster (steps 1–2), > 0.
  int max_iterations = 100000;  ///< Maximum number of propagation rings of step 2 (≥ 0).
  HoleSmoothing smoothing = HoleSmoothing::kMean;  ///< Step 3 filter.
  int smoothing_kernel = 5;                        ///< k of step 3 (odd ≥ 1).
  double smoothing_tolerance = 0.005;              ///< Metres: range of the step-3 filter, > 0.
  bool smooth_valid = false;  ///< Also smooth the valid pixels (changes them); default: keep them.
};

/// Result of fill_holes().
template <typename Scalar>
struct HoleFillResult {
  ImageX<Scalar> depth;           ///< H × W filled depth, metres; 0 only at unfilled pixels.
  ImageX<std::uint8_t> filled;    ///< H × W, 1 at the pixels that were missing and got filled.
  Eigen::Index num_filled = 0;    ///< Number of filled pixels (sum of `filled`).
  Eigen::Index num_unfilled = 0;  ///< Missing pixels left at 0 (no source within max_iterations).
  int iterations = 0;             ///< Propagation rings run in step 2.
};

namespace detail {

/// Step 1 of kFarSide: for every hole pixel, the nearest valid pixel along each of the 8
/// directions (O(N) scans per direction); the far-side cluster of these boundary samples
/// (depth ≥ max − tol) is interpolated with inverse-distance weights (exact linear interpolation
/// between two opposite samples).
template <typename Scalar>
void far_side_fill(Scalar* d, std::uint8_t* known, std::uint8_t* filled, int h, int w,
                   const std::vector<int>& holes, Scalar tol, std::vector<int>* remaining) {
  const std::size_t n = static_cast<std::size_t>(h) * w;
  std::vector<int> hole_id(n, -1);
  for (std::size_t t = 0; t < holes.size(); ++t) hole_id[holes[t]] = static_cast<int>(t);
  constexpr int kDirs = 8;
  std::vector<Scalar> sval(holes.size() * kDirs, Scalar(0));
  std::vector<Scalar> sdist(holes.size() * kDirs, Scalar(0));  // 0 = no sample
  const auto put = [&](int i, int dir, Scalar z, Scalar dist) {
    const std::size_t k = static_cast<std::size_t>(hole_id[i]) * kDirs + dir;
    sval[k] = z;
    sdist[k] = dist;
  };
  const Scalar diag = static_cast<Scalar>(std::sqrt(2.0));
  // Horizontal rays (0: from the left, 1: from the right).
  for (int v = 0; v < h; ++v) {
    const int base = v * w;
    int last = -1;
    for (int u = 0; u < w; ++u) {
      if (known[base + u]) {
        last = u;
      } else if (last >= 0) {
        put(base + u, 0, d[base + last], static_cast<Scalar>(u - last));
      }
    }
    last = -1;
    for (int u = w - 1; u >= 0; --u) {
      if (known[base + u]) {
        last = u;
      } else if (last >= 0) {
        put(base + u, 1, d[base + last], static_cast<Scalar>(last - u));
      }
    }
  }
  // Vertical and diagonal rays, one pass downwards (from above) and one upwards (from below).
  // State per column / diagonal: row of the last valid pixel and its depth.
  std::vector<int> col_row(w), dl_row(w + h), dr_row(w + h);
  std::vector<Scalar> col_z(w), dl_z(w + h), dr_z(w + h);
  for (int pass = 0; pass < 2; ++pass) {
    std::fill(col_row.begin(), col_row.end(), -1);
    std::fill(dl_row.begin(), dl_row.end(), -1);
    std::fill(dr_row.begin(), dr_row.end(), -1);
    const int dir0 = 2 + 3 * pass;
    for (int step = 0; step < h; ++step) {
      const int v = pass == 0 ? step : h - 1 - step;
      const int base = v * w;
      for (int u = 0; u < w; ++u) {
        const int a = u - v + h - 1;  // diagonal u - v = const
        const int b = u + v;          // anti-diagonal u + v = const
        if (known[base + u]) {
          const Scalar z = d[base + u];
          col_row[u] = v;
          col_z[u] = z;
          dl_row[a] = v;
          dl_z[a] = z;
          dr_row[b] = v;
          dr_z[b] = z;
          continue;
        }
        if (col_row[u] >= 0)
          put(base + u, dir0, col_z[u], static_cast<Scalar>(std::abs(v - col_row[u])));
        if (dl_row[a] >= 0)
          put(base + u, dir0 + 1, dl_z[a], diag * static_cast<Scalar>(std::abs(v - dl_row[a])));
        if (dr_row[b] >= 0)
          put(base + u, dir0 + 2, dr_z[b], diag * static_cast<Scalar>(std::abs(v - dr_row[b])));
      }
    }
  }
  std::vector<Scalar> value(holes.size(), Scalar(0));
  for (std::size_t t = 0; t < holes.size(); ++t) {
    const Scalar* z = &sval[t * kDirs];
    const Scalar* r = &sdist[t * kDirs];
    Scalar far = 0;
    for (int k = 0; k < kDirs; ++k)
      if (r[k] > 0) far = std::max(far, z[k]);
    if (!(far > 0)) continue;
    const Scalar lim = far - tol;
    Scalar num = 0, den = 0;
    for (int k = 0; k < kDirs; ++k) {
      if (r[k] > 0 && z[k] >= lim) {
        num += z[k] / r[k];
        den += Scalar(1) / r[k];
      }
    }
    value[t] = num / den;
  }
  for (std::size_t t = 0; t < holes.size(); ++t) {
    if (value[t] > 0) {
      d[holes[t]] = value[t];
      known[holes[t]] = 1;
      filled[holes[t]] = 1;
    } else {
      remaining->push_back(holes[t]);
    }
  }
}

/// Step 1 of kInvertedDilation (Ku et al.'s order: nearest side wins): holes take the dilation of
/// the inverted depth (100 − z) with a dilation_kernel diamond, then with a 7 × 7 rectangle.
template <typename Scalar>
void inverted_dilation_fill(ImageX<Scalar>& depth, std::uint8_t* known, std::uint8_t* filled,
                            const std::vector<int>& holes, const HoleFillOptions& opt,
                            std::vector<int>* remaining) {
  const Scalar kInv = 100;
  ImageX<Scalar> inv(depth.rows(), depth.cols());
  for (Eigen::Index i = 0; i < depth.size(); ++i)
    inv.data()[i] = known[i] ? kInv - depth.data()[i] : Scalar(0);
  const ImageX<std::uint8_t> diamond =
      structuring_element(KernelShape::kDiamond, std::max(3, opt.dilation_kernel));
  const ImageX<Scalar> d1 = element_filter<Scalar>(inv, diamond, Scalar(0), MaxOp{});
  const ImageX<Scalar> d2 = rect_filter<Scalar>(inv, 7, 7, Scalar(0), MaxOp{});
  for (const int i : holes) {
    const Scalar z = d1.data()[i] > 0 ? d1.data()[i] : d2.data()[i];
    if (z > 0) {
      depth.data()[i] = kInv - z;
      known[i] = 1;
      filled[i] = 1;
    } else {
      remaining->push_back(i);
    }
  }
}

template <typename Scalar>
[[nodiscard]] HoleFillResult<Scalar> fill_holes_impl(const Eigen::Ref<const ImageX<Scalar>>& depth,
                                                     const HoleFillOptions& opt) {
  constexpr const char* kFn = "graspkit::fill_holes";
  require(depth.rows() > 0 && depth.cols() > 0, kFn, "depth image must not be empty, got ",
          depth.rows(), " x ", depth.cols());
  require(opt.dilation_kernel >= 1 && opt.dilation_kernel % 2 == 1, kFn,
          "dilation_kernel must be odd and >= 1, got ", opt.dilation_kernel);
  require(opt.smoothing_kernel >= 1 && opt.smoothing_kernel % 2 == 1, kFn,
          "smoothing_kernel must be odd and >= 1, got ", opt.smoothing_kernel);
  require(std::isfinite(opt.far_tolerance) && opt.far_tolerance > 0, kFn,
          "far_tolerance must be finite and > 0, got ", opt.far_tolerance);
  require(std::isfinite(opt.smoothing_tolerance) && opt.smoothing_tolerance > 0, kFn,
          "smoothing_tolerance must be finite and > 0, got ", opt.smoothing_tolerance);
  require(opt.max_iterations >= 0, kFn, "max_iterations must be >= 0, got ", opt.max_iterations);

  const int h = static_cast<int>(depth.rows());
  const int w = static_cast<int>(depth.cols());
  const std::size_t n = static_cast<std::size_t>(h) * w;
  HoleFillResult<Scalar> res;
  res.depth.resize(h, w);
  res.filled.setZero(h, w);
  Scalar* d = res.depth.data();
  std::uint8_t* filled = res.filled.data();
  std::vector<std::uint8_t> known(n, 0);
  std::vector<int> holes;
  for (int v = 0; v < h; ++v) {
    const Scalar* row = depth.data() + v * depth.outerStride();
    for (int u = 0; u < w; ++u) {
      const Scalar z = row[u];
      const std::size_t i = static_cast<std::size_t>(v) * w + u;
      if (z > 0 && z < std::numeric_limits<Scalar>::infinity()) {
        d[i] = z;
        known[i] = 1;
      } else if (z == 0 || std::isnan(z)) {
        d[i] = 0;
        holes.push_back(static_cast<int>(i));
      } else {
        throw_invalid_argument(kFn, cat("depth must be > 0, 0 or NaN (missing), got ",
                                        static_cast<double>(z), " at (u, v) = (", u, ", ", v, ")"));
      }
    }
  }
  const Scalar far_tol = static_cast<Scalar>(opt.far_tolerance);

  // Step 1: far-side boundary interpolation along 8 rays (or Ku-style inverted dilation).
  std::vector<int> remaining;
  if (!holes.empty() && holes.size() < n) {
    if (opt.method == HoleFillMethod::kFarSide) {
      far_side_fill(d, known.data(), filled, h, w, holes, far_tol, &remaining);
    } else {
      inverted_dilation_fill(res.depth, known.data(), filled, holes, opt, &remaining);
    }
  } else {
    remaining = holes;
  }

  // Step 2: ring-by-ring propagation into the remaining holes (3 x 3 far-side cluster).
  if (!remaining.empty() && remaining.size() < n) {
    std::vector<std::uint8_t> queued(n, 0);
    std::vector<int> frontier;
    const auto has_known_neighbour = [&](int i) {
      const int v = i / w, u = i % w;
      for (int y = std::max(0, v - 1); y <= std::min(h - 1, v + 1); ++y)
        for (int x = std::max(0, u - 1); x <= std::min(w - 1, u + 1); ++x)
          if (known[static_cast<std::size_t>(y) * w + x]) return true;
      return false;
    };
    for (int i : remaining) {
      if (has_known_neighbour(i)) {
        frontier.push_back(i);
        queued[i] = 1;
      }
    }
    std::vector<Scalar> value;
    std::vector<int> next;
    while (!frontier.empty() && res.iterations < opt.max_iterations) {
      value.resize(frontier.size());
      for (std::size_t t = 0; t < frontier.size(); ++t) {
        const int i = frontier[t];
        const int v = i / w, u = i % w;
        const int y0 = std::max(0, v - 1), y1 = std::min(h - 1, v + 1);
        const int x0 = std::max(0, u - 1), x1 = std::min(w - 1, u + 1);
        Scalar f = 0;
        for (int y = y0; y <= y1; ++y)
          for (int x = x0; x <= x1; ++x) {
            const std::size_t j = static_cast<std::size_t>(y) * w + x;
            if (known[j]) f = std::max(f, d[j]);
          }
        const Scalar lim = f - far_tol;
        Scalar sum = 0;
        int cnt = 0;
        for (int y = y0; y <= y1; ++y)
          for (int x = x0; x <= x1; ++x) {
            const std::size_t j = static_cast<std::size_t>(y) * w + x;
            if (known[j] && d[j] >= lim) {
              sum += d[j];
              ++cnt;
            }
          }
        value[t] = sum / static_cast<Scalar>(cnt);
      }
      next.clear();
      for (std::size_t t = 0; t < frontier.size(); ++t) {
        const int i = frontier[t];
        d[i] = value[t];
        known[i] = 1;
        filled[i] = 1;
      }
      for (const int i : frontier) {
        const int v = i / w, u = i % w;
        for (int y = std::max(0, v - 1); y <= std::min(h - 1, v + 1); ++y)
          for (int x = std::max(0, u - 1); x <= std::min(w - 1, u + 1); ++x) {
            const std::size_t j = static_cast<std::size_t>(y) * w + x;
            if (!known[j] && !queued[j]) {
              queued[j] = 1;
              next.push_back(static_cast<int>(j));
            }
          }
      }
      frontier.swap(next);
      ++res.iterations;
    }
  }

  // Step 3: range-limited smoothing of the filled (and optionally valid) pixels. New values are
  // collected first (reads see the step-2 result only), then written.
  if (opt.smoothing != HoleSmoothing::kNone && opt.smoothing_kernel > 1) {
    const int r = opt.smoothing_kernel / 2;
    const Scalar tol = static_cast<Scalar>(opt.smoothing_tolerance);
    std::vector<int> targets;
    if (opt.smooth_valid) {
      for (std::size_t i = 0; i < n; ++i)
        if (known[i]) targets.push_back(static_cast<int>(i));
    } else {
      for (const int i : holes)
        if (filled[i]) targets.push_back(i);
    }
    std::vector<Scalar> smoothed(targets.size());
    std::vector<Scalar> win;
    win.reserve(static_cast<std::size_t>(opt.smoothing_kernel) * opt.smoothing_kernel);
    for (std::size_t t = 0; t < targets.size(); ++t) {
      const int i = targets[t];
      const int v = i / w, u = i % w;
      const Scalar c = d[i];
      win.clear();
      Scalar sum = 0;
      for (int y = std::max(0, v - r); y <= std::min(h - 1, v + r); ++y)
        for (int x = std::max(0, u - r); x <= std::min(w - 1, u + r); ++x) {
          const std::size_t j = static_cast<std::size_t>(y) * w + x;
          if (known[j] && std::abs(d[j] - c) <= tol) {
            sum += d[j];
            win.push_back(d[j]);
          }
        }
      if (opt.smoothing == HoleSmoothing::kMean) {
        smoothed[t] = sum / static_cast<Scalar>(win.size());
      } else {
        const auto mid = win.begin() + static_cast<std::ptrdiff_t>((win.size() - 1) / 2);
        std::nth_element(win.begin(), mid, win.end());
        smoothed[t] = *mid;
      }
    }
    for (std::size_t t = 0; t < targets.size(); ++t) d[targets[t]] = smoothed[t];
  }

  for (std::size_t i = 0; i < n; ++i) {
    if (filled[i]) ++res.num_filled;
  }
  res.num_unfilled = static_cast<Eigen::Index>(holes.size()) - res.num_filled;
  return res;
}

}  // namespace detail

/// Fills the missing pixels (0 or NaN) of an H × W row-major depth image (metres) from their
/// surroundings, preferring the farther (background) side of each hole boundary; see the file
/// comment for the three steps and HoleFillOptions for the defaults. Valid pixels are returned
/// unchanged (bit-exact) unless options.smooth_valid. Accepts Eigen::Map over caller buffers;
/// never modifies the input.
/// @return filled depth, mask of filled pixels (exactly the missing pixels that received a
///         value), counts.
/// @throws std::invalid_argument for an empty image, a negative or infinite depth (named by
///         pixel), or invalid options (named).
[[nodiscard]] inline HoleFillResult<float> fill_holes(const Eigen::Ref<const ImageX<float>>& depth,
                                                      const HoleFillOptions& options = {}) {
  return detail::fill_holes_impl<float>(depth, options);
}

/// Double-precision overload of fill_holes().
[[nodiscard]] inline HoleFillResult<double> fill_holes(
    const Eigen::Ref<const ImageX<double>>& depth, const HoleFillOptions& options = {}) {
  return detail::fill_holes_impl<double>(depth, options);
}

}  // namespace graspkit
