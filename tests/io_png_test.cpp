// Tests of graspkit/io/png.hpp: every writer is checked by reading the file back with
// stb_image's stbi_load (libstb) and comparing bytes; I/O failures and bad inputs.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <stb_image.h>

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "graspkit/image/depth_jet.hpp"
#include "graspkit/image/labels.hpp"
#include "graspkit/io/png.hpp"
#include "support/expect_invalid.hpp"

namespace {

using graspkit::ImageX;

constexpr unsigned kSeed = 4242u;

struct Loaded {
  int w = 0, h = 0, n = 0;
  std::vector<std::uint8_t> bytes;
};

// Reads a PNG with stbi_load in its own channel count and removes the file.
Loaded load_and_remove(const std::string& path) {
  Loaded out;
  unsigned char* data = stbi_load(path.c_str(), &out.w, &out.h, &out.n, 0);
  EXPECT_NE(data, nullptr) << "stbi_load failed on " << path << ": " << stbi_failure_reason();
  if (data != nullptr) {
    out.bytes.assign(data, data + static_cast<std::size_t>(out.w) * out.h * out.n);
    stbi_image_free(data);
  }
  std::remove(path.c_str());
  return out;
}

std::string temp_path(const std::string& name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  return ::testing::TempDir() + "graspkit_io_png_" + info->name() + "_" + name + ".png";
}

std::vector<std::uint8_t> flat(const ImageX<std::uint8_t>& m) {
  return std::vector<std::uint8_t>(m.data(), m.data() + m.size());
}

using graspkit::test::expect_throw_with;

ImageX<std::uint8_t> random_bytes(Eigen::Index rows, Eigen::Index cols, std::mt19937& rng) {
  std::uniform_int_distribution<int> d(0, 255);
  ImageX<std::uint8_t> m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = static_cast<std::uint8_t>(d(rng));
  return m;
}

TEST(IoPng, Rgb8RoundTrip) {
  std::mt19937 rng{kSeed};
  for (const auto& [w, h] : std::vector<std::pair<int, int>>{{1, 1}, {7, 5}, {64, 33}}) {
    const ImageX<std::uint8_t> rgb = random_bytes(h, 3 * w, rng);
    const std::string path = temp_path(std::to_string(w));
    graspkit::write_png_rgb8(path, rgb);
    const Loaded l = load_and_remove(path);
    EXPECT_EQ(l.w, w);
    EXPECT_EQ(l.h, h);
    EXPECT_EQ(l.n, 3);
    EXPECT_EQ(l.bytes, flat(rgb));
  }
}

TEST(IoPng, Rgb8StridedView) {
  std::mt19937 rng{kSeed + 1};
  const ImageX<std::uint8_t> big = random_bytes(20, 60, rng);
  const ImageX<std::uint8_t> part = big.block(3, 6, 10, 30);  // 10 pixels wide, 10 rows
  const std::string path = temp_path("block");
  graspkit::write_png_rgb8(path, big.block(3, 6, 10, 30));
  const Loaded l = load_and_remove(path);
  EXPECT_EQ(l.w, 10);
  EXPECT_EQ(l.h, 10);
  EXPECT_EQ(l.bytes, flat(part));
}

TEST(IoPng, Gray8RoundTrip) {
  std::mt19937 rng{kSeed + 2};
  const ImageX<std::uint8_t> g = random_bytes(13, 17, rng);
  const std::string path = temp_path("gray");
  graspkit::write_png_gray8(path, g);
  const Loaded l = load_and_remove(path);
  EXPECT_EQ(l.w, 17);
  EXPECT_EQ(l.h, 13);
  EXPECT_EQ(l.n, 1);
  EXPECT_EQ(l.bytes, flat(g));
}

TEST(IoPng, LabelPngUsesTheConventionalColours) {
  ImageX<std::uint8_t> m(2, 3);
  m << 0, 1, 2,  //
      3, 2, 1;
  const std::string path = temp_path("label");
  graspkit::write_label_png(path, m);
  const Loaded l = load_and_remove(path);
  ASSERT_EQ(l.n, 3);
  const std::vector<std::uint8_t> want = {255, 0, 0, 0, 255, 0,   0, 0,   255,
                                          0,   0, 0, 0, 0,   255, 0, 255, 0};
  EXPECT_EQ(l.bytes, want);
}

TEST(IoPng, LabelPngOfRealLabelMaps) {
  const int w = 40, h = 30;
  ImageX<std::uint8_t> mask = ImageX<std::uint8_t>::Zero(h, w);
  mask.block(5, 5, 20, 30).setOnes();
  const std::vector<graspkit::ImageGraspd> gs = {
      graspkit::ImageGraspd::from_contacts({6, 15}, {33, 15}),
      graspkit::ImageGraspd::from_contacts({20, 6}, {20, 24})};
  const auto maps = graspkit::make_label_maps(gs, Eigen::Vector2d(0.3, 0.9), w, h, mask);
  for (std::size_t k : {std::size_t{0}, std::size_t{3}, std::size_t{12}}) {
    const std::string path = temp_path(std::to_string(k));
    graspkit::write_label_png(path, maps.classes[k]);
    const Loaded l = load_and_remove(path);
    EXPECT_EQ(l.bytes, flat(graspkit::label_map_to_rgb(maps.classes[k]))) << "bin " << k;
  }
}

TEST(IoPng, ValuePngRoundsAndClamps) {
  ImageX<float> v(1, 6);
  v << 0.0f, 1.0f, 0.5f, 0.2f, -0.3f, 1.7f;
  const ImageX<std::uint8_t> g = graspkit::value_map_to_gray8<float>(v);
  const std::vector<int> want = {0, 255, 128, 51, 0, 255};  // round(127.5) = 128, round(51) = 51
  for (int i = 0; i < 6; ++i) EXPECT_EQ(g(0, i), want[static_cast<std::size_t>(i)]) << i;
  const std::string path = temp_path("value");
  graspkit::write_value_png<float>(path, v);
  const Loaded l = load_and_remove(path);
  EXPECT_EQ(l.n, 1);
  EXPECT_EQ(l.bytes, flat(g));
  ImageX<double> vd = v.cast<double>();
  vd(0, 2) = std::numeric_limits<double>::quiet_NaN();
  expect_throw_with<std::invalid_argument>([&] { (void)graspkit::value_map_to_gray8<double>(vd); },
                                           "graspkit::value_map_to_gray8: values(0, 2) is NaN");
}

TEST(IoPng, JetPngMatchesDepthToJetInRgbOrder) {
  std::mt19937 rng{kSeed + 3};
  std::uniform_real_distribution<float> z(0.5f, 0.8f);
  ImageX<float> depth(12, 16);
  for (Eigen::Index i = 0; i < depth.size(); ++i) depth.data()[i] = z(rng);
  depth(3, 4) = 0;  // missing
  graspkit::JetOptions opt;
  opt.channel_order = graspkit::ChannelOrder::kBGR;  // ignored: PNG is RGB
  const std::string path = temp_path("jet");
  graspkit::write_jet_png(path, depth, opt);
  const Loaded l = load_and_remove(path);
  EXPECT_EQ(l.w, 16);
  EXPECT_EQ(l.h, 12);
  EXPECT_EQ(l.bytes, flat(graspkit::depth_to_jet<float>(depth)));
  const ImageX<double> dd = depth.cast<double>();
  const std::string path2 = temp_path("jetd");
  graspkit::write_jet_png(path2, dd);
  EXPECT_EQ(load_and_remove(path2).bytes, flat(graspkit::depth_to_jet<double>(dd)));
}

TEST(IoPng, BadInputs) {
  const ImageX<std::uint8_t> rgb = ImageX<std::uint8_t>::Zero(4, 12);
  expect_throw_with<std::invalid_argument>([&] { graspkit::write_png_rgb8("", rgb); },
                                           "graspkit::write_png_rgb8: path must not be empty");
  expect_throw_with<std::invalid_argument>(
      [&] { graspkit::write_png_rgb8(temp_path("x"), ImageX<std::uint8_t>::Zero(4, 10)); },
      "graspkit::write_png_rgb8: an interleaved RGB image needs a multiple of 3 columns (H x 3W), "
      "got 10");
  expect_throw_with<std::invalid_argument>(
      [&] { graspkit::write_png_rgb8(temp_path("x"), ImageX<std::uint8_t>(0, 0)); },
      "graspkit::write_png_rgb8: image must not be empty, got 0 x 0");
  expect_throw_with<std::invalid_argument>(
      [&] { graspkit::write_png_gray8(temp_path("x"), ImageX<std::uint8_t>(0, 3)); },
      "graspkit::write_png_gray8: image must not be empty, got 0 x 3");
  expect_throw_with<std::invalid_argument>(
      [&] { graspkit::write_label_png(temp_path("x"), ImageX<std::uint8_t>(0, 0)); },
      "graspkit::write_label_png: class map must not be empty, got 0 x 0");
  ImageX<std::uint8_t> bad = ImageX<std::uint8_t>::Zero(2, 2);
  bad(1, 0) = 9;
  expect_throw_with<std::invalid_argument>([&] { graspkit::write_label_png(temp_path("x"), bad); },
                                           "class_map(1, 0) must be a ClassLabel 0..3, got 9");
  expect_throw_with<std::invalid_argument>(
      [&] { graspkit::write_value_png<float>(temp_path("x"), ImageX<float>(0, 0)); },
      "graspkit::write_value_png: value map must not be empty, got 0 x 0");
  expect_throw_with<std::invalid_argument>(
      [&] { graspkit::write_jet_png("", ImageX<float>::Ones(2, 2)); },
      "graspkit::write_jet_png: path must not be empty");
}

TEST(IoPng, UnwritablePathThrowsRuntimeErrorNamingIt) {
  const std::string path = ::testing::TempDir() + "graspkit_no_such_dir_9f3a/out.png";
  const ImageX<std::uint8_t> rgb = ImageX<std::uint8_t>::Zero(2, 6);
  expect_throw_with<std::runtime_error>(
      [&] { graspkit::write_png_rgb8(path, rgb); },
      "graspkit::write_png_rgb8: cannot write PNG file '" + path + "'");
  expect_throw_with<std::runtime_error>(
      [&] { graspkit::write_png_gray8(path, ImageX<std::uint8_t>::Zero(2, 2)); },
      "cannot write PNG file '" + path + "'");
  expect_throw_with<std::runtime_error>(
      [&] { graspkit::write_label_png(path, ImageX<std::uint8_t>::Zero(2, 2)); }, path);
}

}  // namespace
