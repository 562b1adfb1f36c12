#pragma once

#include <stb_image_write.h>

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "graspkit/core/error.hpp"
#include "graspkit/core/types.hpp"
#include "graspkit/image/depth_jet.hpp"
#include "graspkit/image/labels.hpp"

/// @file
/// PNG output of 8-bit images, label maps, value maps and depth-jet images.
///
/// Not a core header: it needs stb_image_write from Debian's libstb (link the CMake target
/// graspkit::io, which links libstb.so; the stb implementation lives in that library, so this
/// header never defines STB_IMAGE_WRITE_IMPLEMENTATION). It touches no stb global setting
/// (compression level, vertical flip), so it is safe to call from several threads on different
/// paths. Images are row-major, row 0 is the top row of the PNG.
///
/// Errors: bad input (empty image, a column count that is not a multiple of 3, NaN values, an
/// empty path) throws std::invalid_argument naming the function and the value; a failure to
/// write the file (missing directory, no permission, full disk) throws std::runtime_error naming
/// the path.

namespace graspkit {

namespace detail {

inline void png_check_path(const std::string& path, const char* fn) {
  require(!path.empty(), fn, "path must not be empty");
}

/// Writes `rows` × `cols` pixels of `channels` bytes with the given row stride (bytes).
inline void png_write(const std::string& path, const std::uint8_t* data, Eigen::Index cols,
                      Eigen::Index rows, int channels, Eigen::Index stride_bytes, const char* fn) {
  require(cols <= (1 << 24) && rows <= (1 << 24) && stride_bytes <= (1 << 30), fn,
          "image too large for PNG output: ", rows, " x ", cols);
  const int ok = stbi_write_png(path.c_str(), static_cast<int>(cols), static_cast<int>(rows),
                                channels, data, static_cast<int>(stride_bytes));
  if (ok == 0) {
    throw std::runtime_error(std::string(fn) + ": cannot write PNG file '" + path + "'");
  }
}

}  // namespace detail

/// Writes an 8-bit RGB image to a PNG file.
/// @param path output file (created or overwritten).
/// @param rgb H × 3W row-major bytes, interleaved (R, G, B) per pixel: pixel (v, u) at columns
///        3u, 3u + 1, 3u + 2 — the layout of depth_to_jet() and label_map_to_rgb() (any outer
///        stride, e.g. an Eigen::Map over a numpy buffer).
/// @throws std::invalid_argument if path is empty, the image is empty or its column count is not
///         a multiple of 3.
/// @throws std::runtime_error naming the path if the file cannot be written.
inline void write_png_rgb8(const std::string& path,
                           const Eigen::Ref<const ImageX<std::uint8_t>>& rgb) {
  constexpr const char* kFn = "graspkit::write_png_rgb8";
  detail::png_check_path(path, kFn);
  detail::require(rgb.rows() > 0 && rgb.cols() > 0, kFn, "image must not be empty, got ",
                  rgb.rows(), " x ", rgb.cols());
  detail::require(rgb.cols() % 3 == 0, kFn,
                  "an interleaved RGB image needs a multiple of 3 columns (H x 3W), got ",
                  rgb.cols());
  detail::png_write(path, rgb.data(), rgb.cols() / 3, rgb.rows(), 3, rgb.outerStride(), kFn);
}

/// Writes an 8-bit grayscale image (H × W bytes) to a PNG file.
/// @throws std::invalid_argument if path is empty or the image is empty.
/// @throws std::runtime_error naming the path if the file cannot be written.
inline void write_png_gray8(const std::string& path,
                            const Eigen::Ref<const ImageX<std::uint8_t>>& gray) {
  constexpr const char* kFn = "graspkit::write_png_gray8";
  detail::png_check_path(path, kFn);
  detail::require(gray.rows() > 0 && gray.cols() > 0, kFn, "image must not be empty, got ",
                  gray.rows(), " x ", gray.cols());
  detail::png_write(path, gray.data(), gray.cols(), gray.rows(), 1, gray.outerStride(), kFn);
}

/// Writes a class map (LabelMaps::classes[k]) as the conventional RGB label PNG: negative
/// (255, 0, 0), positive (0, 255, 0), background (0, 0, 255), ignore (0, 0, 0) (label_color()).
/// @throws std::invalid_argument if path is empty, the map is empty, or an entry is outside 0..3
///         (naming the pixel and value).
/// @throws std::runtime_error naming the path if the file cannot be written.
inline void write_label_png(const std::string& path,
                            const Eigen::Ref<const ImageX<std::uint8_t>>& class_map) {
  constexpr const char* kFn = "graspkit::write_label_png";
  detail::png_check_path(path, kFn);
  detail::require(class_map.rows() > 0 && class_map.cols() > 0, kFn,
                  "class map must not be empty, got ", class_map.rows(), " x ", class_map.cols());
  write_png_rgb8(path, label_map_to_rgb(class_map));
}

/// Converts a value map (LabelMaps::values[k], values in [0, 1]) to 8-bit gray:
/// g = round(255 · clamp(value, 0, 1)) (half away from zero).
/// @throws std::invalid_argument naming the pixel of a NaN value.
template <typename Scalar>
[[nodiscard]] ImageX<std::uint8_t> value_map_to_gray8(
    const Eigen::Ref<const ImageX<detail::type_identity_t<Scalar>>>& values) {
  constexpr const char* kFn = "graspkit::value_map_to_gray8";
  ImageX<std::uint8_t> gray(values.rows(), values.cols());
  for (Eigen::Index v = 0; v < values.rows(); ++v) {
    for (Eigen::Index u = 0; u < values.cols(); ++u) {
      const double x = static_cast<double>(values(v, u));
      detail::require(!std::isnan(x), kFn, "values(", v, ", ", u, ") is NaN");
      const double c = x < 0 ? 0.0 : (x > 1 ? 1.0 : x);
      gray(v, u) = static_cast<std::uint8_t>(std::lround(255.0 * c));
    }
  }
  return gray;
}

/// Writes a value map (values in [0, 1]) as an 8-bit grayscale PNG (value_map_to_gray8()).
/// @throws std::invalid_argument if path is empty, the map is empty or holds a NaN.
/// @throws std::runtime_error naming the path if the file cannot be written.
template <typename Scalar>
void write_value_png(const std::string& path,
                     const Eigen::Ref<const ImageX<detail::type_identity_t<Scalar>>>& values) {
  constexpr const char* kFn = "graspkit::write_value_png";
  detail::png_check_path(path, kFn);
  detail::require(values.rows() > 0 && values.cols() > 0, kFn, "value map must not be empty, got ",
                  values.rows(), " x ", values.cols());
  write_png_gray8(path, value_map_to_gray8<Scalar>(values));
}

/// Writes the depth-jet encoding (depth_to_jet()) of a depth image (metres, 0 / NaN = missing)
/// as an RGB PNG. options.channel_order is ignored: a PNG is always written in RGB order.
/// @throws std::invalid_argument if path is empty, or as depth_to_jet().
/// @throws std::runtime_error naming the path if the file cannot be written.
inline void write_jet_png(const std::string& path, const Eigen::Ref<const ImageX<float>>& depth,
                          JetOptions options = {}) {
  detail::png_check_path(path, "graspkit::write_jet_png");
  options.channel_order = ChannelOrder::kRGB;
  write_png_rgb8(path, depth_to_jet<float>(depth, options));
}

/// Double-precision overload of write_jet_png().
inline void write_jet_png(const std::string& path, const Eigen::Ref<const ImageX<double>>& depth,
                          JetOptions options = {}) {
  detail::png_check_path(path, "graspkit::write_jet_png");
  options.channel_order = ChannelOrder::kRGB;
  write_png_rgb8(path, depth_to_jet<double>(depth, options));
}

}  // namespace graspkit
