#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>

#include "graspkit/core/error.hpp"
#include "graspkit/core/types.hpp"
#include "graspkit/image/detail/image_common.hpp"

/// @file
/// Pinhole camera intrinsics, back-projection of depth pixels and projection of camera-frame
/// points.
///
/// Conventions (docs/depth_preprocessing.md): images are row-major, pixel (u, v) is column u
/// (pointing right) and row v (pointing down), pixel centres at integer coordinates (OpenCV
/// convention, row 0 at the top). The camera frame has x right, y down and z forward (optical
/// axis), metres. A depth image holds the z coordinate (not the ray length) in metres; 0 or NaN
/// means "missing". Pinhole model:
///   u = fx x / z + cx,   v = fy y / z + cy,
///   x = (u - cx) z / fx, y = (v - cy) z / fy.

namespace graspkit {

/// Pinhole intrinsics of a depth camera (OpenCV convention, see the file comment).
///
/// An aggregate; every function taking it validates it: fx, fy finite and > 0, cx, cy finite,
/// width, height > 0. pyrender's camera (yfov) maps to it with intrinsics_from_fov().
template <typename Scalar = double>
struct CameraIntrinsics {
  Scalar fx;   ///< Focal length along u, pixels (> 0).
  Scalar fy;   ///< Focal length along v, pixels (> 0).
  Scalar cx;   ///< Principal point, column coordinate u in pixels.
  Scalar cy;   ///< Principal point, row coordinate v in pixels.
  int width;   ///< Image width W in pixels (number of columns, > 0).
  int height;  ///< Image height H in pixels (number of rows, > 0).
};

/// Double-precision intrinsics.
using CameraIntrinsicsd = CameraIntrinsics<double>;
/// Single-precision intrinsics.
using CameraIntrinsicsf = CameraIntrinsics<float>;

/// Organised point map: the back-projection of every pixel of a depth image.
template <typename Scalar = double>
struct PointMap {
  /// 3 × (W·H), one camera-frame point (metres) per column, column index v·W + u (the row-major
  /// pixel order). Missing pixels hold (0, 0, 0) and valid(v, u) = 0.
  Matrix3X<Scalar> points;
  /// H × W, 1 where the depth was valid (finite and > 0), 0 where it was missing.
  ImageX<std::uint8_t> valid;
};

/// Throws unless `intrinsics` is valid (see CameraIntrinsics); `function` names the caller.
/// @throws std::invalid_argument naming fx, fy, cx, cy, width or height and its value.
template <typename Scalar>
void validate_intrinsics(const CameraIntrinsics<Scalar>& intrinsics,
                         const char* function = "graspkit::validate_intrinsics") {
  const double fx = static_cast<double>(intrinsics.fx);
  const double fy = static_cast<double>(intrinsics.fy);
  detail::require(std::isfinite(fx) && fx > 0, function,
                  "focal length fx must be finite and > 0, got ", fx);
  detail::require(std::isfinite(fy) && fy > 0, function,
                  "focal length fy must be finite and > 0, got ", fy);
  detail::require(std::isfinite(static_cast<double>(intrinsics.cx)), function,
                  "principal point cx must be finite, got ", static_cast<double>(intrinsics.cx));
  detail::require(std::isfinite(static_cast<double>(intrinsics.cy)), function,
                  "principal point cy must be finite, got ", static_cast<double>(intrinsics.cy));
  detail::require(intrinsics.width > 0, function, "width must be > 0, got ", intrinsics.width);
  detail::require(intrinsics.height > 0, function, "height must be > 0, got ", intrinsics.height);
}

/// Intrinsics of a pinhole camera with vertical field of view `yfov` (radians), as pyrender's
/// PerspectiveCamera: fx = fy = (H / 2) / tan(yfov / 2), principal point at the image centre
/// ((W - 1) / 2, (H - 1) / 2) in pixel-centre coordinates.
/// @throws std::invalid_argument if yfov is not in (0, π) or width/height ≤ 0.
template <typename Scalar = double>
[[nodiscard]] CameraIntrinsics<Scalar> intrinsics_from_fov(double yfov, int width, int height) {
  constexpr const char* kFn = "graspkit::intrinsics_from_fov";
  detail::require(std::isfinite(yfov) && yfov > 0 && yfov < 3.14159265358979323846, kFn,
                  "yfov must be in (0, pi) radians, got ", yfov);
  detail::require(width > 0, kFn, "width must be > 0, got ", width);
  detail::require(height > 0, kFn, "height must be > 0, got ", height);
  const double f = 0.5 * height / std::tan(0.5 * yfov);
  return CameraIntrinsics<Scalar>{static_cast<Scalar>(f),
                                  static_cast<Scalar>(f),
                                  static_cast<Scalar>(0.5 * (width - 1)),
                                  static_cast<Scalar>(0.5 * (height - 1)),
                                  width,
                                  height};
}

/// Back-projects pixel (u, v) (column, row; may be fractional and outside the image) with depth
/// `z` (metres, z coordinate) to the camera-frame point ((u - cx) z / fx, (v - cy) z / fy, z).
/// @throws std::invalid_argument for invalid intrinsics, non-finite u or v, or z not finite > 0.
template <typename Scalar>
[[nodiscard]] Vector3<Scalar> back_project(const CameraIntrinsics<Scalar>& intrinsics, Scalar u,
                                           Scalar v, Scalar z) {
  constexpr const char* kFn = "graspkit::back_project";
  validate_intrinsics(intrinsics, kFn);
  detail::require(std::isfinite(static_cast<double>(u)), kFn, "u must be finite, got ",
                  static_cast<double>(u));
  detail::require(std::isfinite(static_cast<double>(v)), kFn, "v must be finite, got ",
                  static_cast<double>(v));
  detail::require(std::isfinite(static_cast<double>(z)) && z > 0, kFn,
                  "depth z must be finite and > 0, got ", static_cast<double>(z));
  return Vector3<Scalar>((u - intrinsics.cx) * z / intrinsics.fx,
                         (v - intrinsics.cy) * z / intrinsics.fy, z);
}

/// Projects a camera-frame point (3-vector, metres; x right, y down, z forward) to pixel
/// coordinates (u, v) = (fx x / z + cx, fy y / z + cy). The result may lie outside the image.
/// @throws std::invalid_argument for invalid intrinsics, a non-finite point, or z ≤ 0 (behind or
///         on the camera plane).
template <typename Scalar, typename Derived>
[[nodiscard]] Eigen::Matrix<Scalar, 2, 1> project(const CameraIntrinsics<Scalar>& intrinsics,
                                                  const Eigen::MatrixBase<Derived>& point) {
  constexpr const char* kFn = "graspkit::project";
  validate_intrinsics(intrinsics, kFn);
  detail::require(point.rows() == 3 && point.cols() == 1, kFn, "point must be a 3-vector, got ",
                  point.rows(), " x ", point.cols());
  detail::require_finite(point, kFn, "point");
  const Scalar x = static_cast<Scalar>(point(0));
  const Scalar y = static_cast<Scalar>(point(1));
  const Scalar z = static_cast<Scalar>(point(2));
  detail::require(z > 0, kFn, "point must lie in front of the camera (z > 0), got z = ",
                  static_cast<double>(z));
  return Eigen::Matrix<Scalar, 2, 1>(intrinsics.fx * x / z + intrinsics.cx,
                                     intrinsics.fy * y / z + intrinsics.cy);
}

/// Back-projects every pixel of an H × W row-major depth image (metres; 0 or NaN = missing) to an
/// organised point map (see PointMap). Accepts Eigen::Map over a caller buffer without copying.
/// @throws std::invalid_argument for invalid intrinsics, an image whose size differs from
///         (intrinsics.height, intrinsics.width), or a negative or infinite depth (named by
///         pixel).
template <typename Scalar>
[[nodiscard]] PointMap<Scalar> back_project_image(
    const CameraIntrinsics<Scalar>& intrinsics,
    const Eigen::Ref<const ImageX<detail::type_identity_t<Scalar>>>& depth) {
  constexpr const char* kFn = "graspkit::back_project_image";
  validate_intrinsics(intrinsics, kFn);
  detail::require(depth.rows() == intrinsics.height && depth.cols() == intrinsics.width, kFn,
                  "depth image is ", depth.rows(), " x ", depth.cols(), " (rows x cols), expected ",
                  intrinsics.height, " x ", intrinsics.width, " from the intrinsics");
  const Eigen::Index h = depth.rows();
  const Eigen::Index w = depth.cols();
  PointMap<Scalar> out;
  out.points.setZero(3, w * h);
  out.valid.setZero(h, w);
  for (Eigen::Index v = 0; v < h; ++v) {
    const Scalar dv = static_cast<Scalar>(v) - intrinsics.cy;
    for (Eigen::Index u = 0; u < w; ++u) {
      const Scalar z = depth(v, u);
      if (std::isnan(z) || z == 0) continue;
      if (!(z > 0) || std::isinf(z)) {
        detail::throw_invalid_argument(
            kFn, detail::cat("depth must be > 0, finite, 0 or NaN (missing), got ",
                             static_cast<double>(z), " at (u, v) = (", u, ", ", v, ")"));
      }
      const Scalar du = static_cast<Scalar>(u) - intrinsics.cx;
      const Eigen::Index col = v * w + u;
      // Same expression as back_project(), so both give bit-identical points.
      out.points(0, col) = du * z / intrinsics.fx;
      out.points(1, col) = dv * z / intrinsics.fy;
      out.points(2, col) = z;
      out.valid(v, u) = 1;
    }
  }
  return out;
}

}  // namespace graspkit
