#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "graspkit/image/depth_jet.hpp"
#include "support/expect_invalid.hpp"

namespace {

using graspkit::ImageX;
using graspkit::JetMode;
using graspkit::JetOptions;

constexpr unsigned kSeed = 20260615;

using graspkit::test::expect_invalid;

// OpenCV 4.6 COLORMAP_JET from its published description (peers.md): the ideal jet sampled at
// i / 255, times 255, rounded half to even; 255 J(i / 255) is a multiple of 1/2 exactly
// representable in double, so std::nearbyint rounds it exactly. One exception: B[159] = 1.
std::array<std::array<int, 3>, 256> opencv_oracle() {
  std::array<std::array<int, 3>, 256> t{};
  for (int i = 0; i < 256; ++i) {
    const double r = std::clamp(std::min(4.0 * i - 382.5, 1147.5 - 4.0 * i), 0.0, 255.0);
    const double g = std::clamp(std::min(4.0 * i - 127.5, 892.5 - 4.0 * i), 0.0, 255.0);
    const double b = std::clamp(std::min(4.0 * i + 127.5, 637.5 - 4.0 * i), 0.0, 255.0);
    t[i] = {static_cast<int>(std::nearbyint(r)), static_cast<int>(std::nearbyint(g)),
            static_cast<int>(std::nearbyint(b))};
  }
  t[159][2] = 1;
  return t;
}

// matplotlib 3.6 'jet' (matplotlib/_cm.py segment data, rows (x, y0, y1)), tabulated the way
// LinearSegmentedColormap._create_lookup_table does it in float64 with numpy's linspace
// (x_i = i * (1 / 255)), then Colormap(bytes=True) truncates lut * 255.
int matplotlib_channel(const std::vector<std::array<double, 3>>& seg, int i) {
  const int n = 256;
  if (i == 0) return static_cast<int>(seg.front()[2] * 255);
  if (i == n - 1) return static_cast<int>(seg.back()[1] * 255);
  std::vector<double> x;
  for (const auto& s : seg) x.push_back(s[0] * (n - 1));
  const double xi = (n - 1) * (i * (1.0 / (n - 1)));
  const auto ind = static_cast<std::size_t>(std::lower_bound(x.begin(), x.end(), xi) - x.begin());
  const double distance = (xi - x[ind - 1]) / (x[ind] - x[ind - 1]);
  const double value =
      std::clamp(distance * (seg[ind][1] - seg[ind - 1][2]) + seg[ind - 1][2], 0.0, 1.0);
  return static_cast<int>(value * 255);
}

std::array<std::array<int, 3>, 256> matplotlib_oracle() {
  const std::vector<std::array<double, 3>> red = {
      {0., 0, 0}, {0.35, 0, 0}, {0.66, 1, 1}, {0.89, 1, 1}, {1, 0.5, 0.5}};
  const std::vector<std::array<double, 3>> green = {{0., 0, 0},   {0.125, 0, 0}, {0.375, 1, 1},
                                                    {0.64, 1, 1}, {0.91, 0, 0},  {1, 0, 0}};
  const std::vector<std::array<double, 3>> blue = {
      {0., 0.5, 0.5}, {0.11, 1, 1}, {0.34, 1, 1}, {0.65, 0, 0}, {1, 0, 0}};
  std::array<std::array<int, 3>, 256> t{};
  for (int i = 0; i < 256; ++i)
    t[i] = {matplotlib_channel(red, i), matplotlib_channel(green, i), matplotlib_channel(blue, i)};
  return t;
}

TEST(ImageJet, OpenCvTableAllLevels) {
  const auto lut = graspkit::jet_lut(JetMode::kOpenCV);
  const auto ref = opencv_oracle();
  for (int i = 0; i < 256; ++i)
    for (int c = 0; c < 3; ++c)
      EXPECT_EQ(lut[i][c], ref[i][c]) << "level " << i << " channel " << c;
  // Endpoints: dark blue (0, 0, 128) at 0, dark red (128, 0, 0) at 255 (RGB).
  EXPECT_EQ(lut[0], (graspkit::Rgb8{0, 0, 128}));
  EXPECT_EQ(lut[255], (graspkit::Rgb8{128, 0, 0}));
}

TEST(ImageJet, MatplotlibTableAllLevels) {
  const auto lut = graspkit::jet_lut(JetMode::kMatplotlib);
  const auto ref = matplotlib_oracle();
  for (int i = 0; i < 256; ++i)
    for (int c = 0; c < 3; ++c)
      EXPECT_EQ(lut[i][c], ref[i][c]) << "level " << i << " channel " << c;
  // Levels where 255 * value falls one ulp below an integer in float64, so truncation gives
  // one less than exact arithmetic (matches published float dumps of cm.jet:
  // 0.0980392156862744...).
  EXPECT_EQ(lut[97][0], 24);
  EXPECT_EQ(lut[128][0], 124);
  EXPECT_EQ(lut[159][0], 224);
  EXPECT_EQ(lut[158][2], 24);
  EXPECT_EQ(lut[0], (graspkit::Rgb8{0, 0, 127}));
  EXPECT_EQ(lut[255], (graspkit::Rgb8{127, 0, 0}));
  // The two tables differ in 197 of 256 entries by up to 33 levels, as measured with the real
  // OpenCV 4.6 and matplotlib 3.6 (reference/peers.md).
  const auto cv = graspkit::jet_lut(JetMode::kOpenCV);
  int differ = 0, most = 0;
  for (int i = 0; i < 256; ++i) {
    differ += lut[i] != cv[i];
    for (int c = 0; c < 3; ++c) most = std::max(most, std::abs(int{lut[i][c]} - int{cv[i][c]}));
  }
  EXPECT_EQ(differ, 197);
  EXPECT_EQ(most, 33);
  expect_invalid([] { (void)graspkit::jet_lut(JetMode::kContinuous); },
                 "graspkit::jet_lut: mode kContinuous has no lookup table");
}

TEST(ImageJet, IdealJetClosedForm) {
  EXPECT_TRUE(graspkit::jet_color(0.0).isApprox(Eigen::Array3d(0, 0, 0.5)));
  EXPECT_TRUE(graspkit::jet_color(0.125).isApprox(Eigen::Array3d(0, 0, 1)));
  EXPECT_TRUE(graspkit::jet_color(0.375).isApprox(Eigen::Array3d(0, 1, 1)));
  EXPECT_TRUE(graspkit::jet_color(0.5).isApprox(Eigen::Array3d(0.5, 1, 0.5)));
  EXPECT_TRUE(graspkit::jet_color(0.625).isApprox(Eigen::Array3d(1, 1, 0)));
  EXPECT_TRUE(graspkit::jet_color(0.875).isApprox(Eigen::Array3d(1, 0, 0)));
  EXPECT_TRUE(graspkit::jet_color(1.0).isApprox(Eigen::Array3d(0.5, 0, 0)));
  EXPECT_TRUE(graspkit::jet_color(7.0).isApprox(Eigen::Array3d(0.5, 0, 0)));  // clamped
  expect_invalid([] { (void)graspkit::jet_color(std::nan("")); },
                 "graspkit::jet_color: x must not be NaN");
}

// A random scene in a caller buffer with 0 and NaN holes.
std::vector<float> random_depth(int w, int h, std::mt19937& rng) {
  std::uniform_real_distribution<double> z(0.5, 0.9);
  std::vector<float> buf(static_cast<std::size_t>(w) * h);
  for (std::size_t i = 0; i < buf.size(); ++i) {
    buf[i] = static_cast<float>(z(rng));
    if (i % 13 == 0) buf[i] = 0;
    if (i % 17 == 0) buf[i] = std::numeric_limits<float>::quiet_NaN();
  }
  buf[5] = 0.5f;  // nearest
  buf[6] = 0.9f;  // farthest
  return buf;
}

TEST(ImageJet, EncodingMatchesTheQuantisedLutsEndToEnd) {
  std::mt19937 rng{kSeed};
  const int w = 31, h = 17;
  std::vector<float> buf = random_depth(w, h, rng);
  const Eigen::Map<const ImageX<float>> depth(buf.data(), h, w);
  const double near = 0.5f, far = 0.9f;  // float values promoted, as the encoder reads them
  const auto cv = opencv_oracle();
  const auto mpl = matplotlib_oracle();
  for (const JetMode mode : {JetMode::kOpenCV, JetMode::kMatplotlib, JetMode::kContinuous}) {
    for (const auto order : {graspkit::ChannelOrder::kRGB, graspkit::ChannelOrder::kBGR}) {
      JetOptions opt;
      opt.mode = mode;
      opt.channel_order = order;
      opt.missing_color = {10, 20, 30};
      const ImageX<std::uint8_t> img = graspkit::depth_to_jet<float>(depth, opt);
      ASSERT_EQ(img.rows(), h);
      ASSERT_EQ(img.cols(), 3 * w);
      for (int v = 0; v < h; ++v)
        for (int u = 0; u < w; ++u) {
          const double z = depth(v, u);
          std::array<int, 3> rgb{};
          if (!(z > 0)) {
            rgb = {10, 20, 30};
          } else if (mode == JetMode::kOpenCV) {
            rgb = cv[static_cast<int>(std::nearbyint((far - z) * (255.0 / (far - near))))];
          } else if (mode == JetMode::kMatplotlib) {
            const double x = (far - z) * (1.0 / (far - near));
            rgb = mpl[std::min(static_cast<int>(std::floor(256 * x)), 255)];
          } else {
            const Eigen::Array3d j = graspkit::jet_color((far - z) / (far - near));
            for (int c = 0; c < 3; ++c) rgb[c] = static_cast<int>(std::nearbyint(255 * j[c]));
          }
          const bool bgr = order == graspkit::ChannelOrder::kBGR;
          EXPECT_EQ(img(v, 3 * u + 0), rgb[bgr ? 2 : 0]);
          EXPECT_EQ(img(v, 3 * u + 1), rgb[1]);
          EXPECT_EQ(img(v, 3 * u + 2), rgb[bgr ? 0 : 2]);
        }
      // Highest point (smallest depth) red, lowest blue.
      const int red = order == graspkit::ChannelOrder::kRGB ? 0 : 2;
      if (mode != JetMode::kContinuous) {
        EXPECT_GE(img(0, 3 * 5 + red), 127);
        EXPECT_EQ(img(0, 3 * 5 + 2 - red), 0);
        EXPECT_EQ(img(0, 3 * 6 + red), 0);
        EXPECT_GE(img(0, 3 * 6 + 2 - red), 127);
      }
    }
  }
}

TEST(ImageJet, NormalisationRangeFloatOutputAndEdgeCases) {
  ImageX<double> d(1, 4);
  d << 0.6, 0.8, 0.0, 1.0;
  const ImageX<double> x = graspkit::normalized_height<double>(d);
  EXPECT_DOUBLE_EQ(x(0, 0), 1.0);
  EXPECT_DOUBLE_EQ(x(0, 1), 0.5);
  EXPECT_TRUE(std::isnan(x(0, 2)));
  EXPECT_DOUBLE_EQ(x(0, 3), 0.0);
  JetOptions opt;
  opt.near_depth = 0.7;
  opt.far_depth = 0.9;
  const ImageX<double> xr = graspkit::normalized_height<double>(d, opt);
  EXPECT_DOUBLE_EQ(xr(0, 0), 1.0);  // clamped
  EXPECT_NEAR(xr(0, 1), 0.5, 1e-12);
  EXPECT_DOUBLE_EQ(xr(0, 3), 0.0);
  // Float RGB output is the continuous jet; BGR swaps; missing colour / 255.
  JetOptions fo;
  fo.channel_order = graspkit::ChannelOrder::kBGR;
  fo.missing_color = {255, 0, 51};
  const ImageX<float> f = graspkit::depth_to_jet_float<double>(d, fo);
  ASSERT_EQ(f.cols(), 12);
  const Eigen::Array3d j = graspkit::jet_color(0.5);
  EXPECT_FLOAT_EQ(f(0, 3), static_cast<float>(j[2]));
  EXPECT_FLOAT_EQ(f(0, 4), static_cast<float>(j[1]));
  EXPECT_FLOAT_EQ(f(0, 5), static_cast<float>(j[0]));
  EXPECT_FLOAT_EQ(f(0, 6), 0.2f);
  EXPECT_FLOAT_EQ(f(0, 8), 1.0f);
  EXPECT_FLOAT_EQ(f(0, 0), 0.0f);  // x = 1: (0.5, 0, 0) in BGR
  EXPECT_FLOAT_EQ(f(0, 2), 0.5f);
  // Flat scene: x = 0 (blue) everywhere, as matplotlib's Normalize with vmin == vmax.
  const ImageX<std::uint8_t> flat =
      graspkit::depth_to_jet<float>(ImageX<float>::Constant(2, 2, 0.7f));
  EXPECT_EQ(flat(1, 3), 0);
  EXPECT_EQ(flat(1, 5), 128);
  // All missing: missing colour only.
  const ImageX<std::uint8_t> none = graspkit::depth_to_jet<float>(ImageX<float>::Zero(2, 2));
  EXPECT_EQ(none.cast<int>().sum(), 0);
}

TEST(ImageJet, BadInputsAreNamed) {
  expect_invalid([] { (void)graspkit::depth_to_jet<float>(ImageX<float>(0, 0)); },
                 "graspkit::depth_to_jet: depth image must not be empty, got 0 x 0");
  ImageX<float> d = ImageX<float>::Constant(3, 3, 0.5f);
  d(2, 1) = -0.1f;
  expect_invalid([&] { (void)graspkit::depth_to_jet<float>(d); },
                 "got -0.10000000149011612 at (u, v) = (1, 2)");
  d(2, 1) = std::numeric_limits<float>::infinity();
  expect_invalid([&] { (void)graspkit::depth_to_jet_float<float>(d); },
                 "graspkit::depth_to_jet_float: depth must be >= 0, finite or NaN, got inf");
  d(2, 1) = 0.6f;
  JetOptions opt;
  opt.near_depth = 0.9;
  opt.far_depth = 0.4;
  expect_invalid(
      [&] { (void)graspkit::normalized_height<float>(d, opt); },
      "graspkit::normalized_height: near_depth (0.90000000000000002) must be <= far_depth");
  opt.near_depth = std::numeric_limits<double>::infinity();
  expect_invalid([&] { (void)graspkit::depth_to_jet<float>(d, opt); },
                 "near_depth must be finite or NaN");
}

}  // namespace
