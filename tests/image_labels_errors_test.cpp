// Tests of graspkit/image/labels.hpp: bad inputs (message names the value), class weights,
// per-pixel weight maps and the RGB label colours.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "graspkit/image/labels.hpp"
#include "support/expect_invalid.hpp"

namespace {

using graspkit::ImageGrasp;
using graspkit::ImageGraspd;
using graspkit::ImageX;
using graspkit::LabelOptions;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

using graspkit::test::expect_invalid;

ImageGraspd grasp(double cu, double cv, double angle, double width) {
  ImageGraspd g;
  g.center = Eigen::Vector2d(cu, cv);
  g.angle = angle;
  g.width = width;
  return g;
}

struct Call {
  std::vector<ImageGraspd> grasps = {grasp(10, 10, 0.3, 8), grasp(5, 6, 1.0, 4)};
  Eigen::VectorXd q = Eigen::Vector2d(0.2, 0.7);
  int w = 20, h = 16;
  ImageX<std::uint8_t> mask = ImageX<std::uint8_t>::Ones(16, 20);
  LabelOptions<double> opt;
  void run() const { (void)graspkit::make_label_maps(grasps, q, w, h, mask, opt); }
};

TEST(LabelErrors, ValidCallDoesNotThrow) { EXPECT_NO_THROW(Call{}.run()); }

TEST(LabelErrors, ImageSize) {
  constexpr const char* kFn = "graspkit::make_label_maps: ";
  Call c;
  c.w = 0;
  expect_invalid([&] { c.run(); }, std::string(kFn) + "width must be > 0, got 0");
  c = Call{};
  c.h = -3;
  expect_invalid([&] { c.run(); }, "height must be > 0, got -3");
  c = Call{};
  c.mask = ImageX<std::uint8_t>::Ones(16, 21);
  expect_invalid([&] { c.run(); }, "object_mask must be height x width = 16 x 20, got 16 x 21");
  c = Call{};
  c.mask.resize(0, 0);
  expect_invalid([&] { c.run(); }, "got 0 x 0");
  c = Call{};
  c.w = 0;
  c.h = 0;
  c.mask.resize(0, 0);
  expect_invalid([&] { c.run(); }, "width must be > 0, got 0");  // empty image
}

TEST(LabelErrors, SizeMismatch) {
  Call c;
  c.q = Eigen::VectorXd::Constant(3, 0.5);
  expect_invalid([&] { c.run(); }, "grasps and qualities must have the same size, got 2 and 3");
}

TEST(LabelErrors, GraspValues) {
  Call c;
  c.grasps[1].center.x() = kNaN;
  expect_invalid([&] { c.run(); }, "grasps[1].center must be finite, got (nan, 6)");
  c = Call{};
  c.grasps[0].angle = kInf;
  expect_invalid([&] { c.run(); }, "grasps[0].angle must be finite, got inf");
  c = Call{};
  c.grasps[1].width = 0;
  expect_invalid([&] { c.run(); }, "grasps[1].width must be finite and > 0, got 0");
  c = Call{};
  c.grasps[1].width = -2.5;
  expect_invalid([&] { c.run(); }, "grasps[1].width must be finite and > 0, got -2.5");
  c = Call{};
  c.grasps[0].width = kNaN;
  expect_invalid([&] { c.run(); }, "grasps[0].width must be finite and > 0, got nan");
}

TEST(LabelErrors, Qualities) {
  Call c;
  c.q(1) = kNaN;
  expect_invalid([&] { c.run(); }, "qualities[1] must be finite and in [0, 1], got nan");
  c.q(1) = 1.5;
  expect_invalid([&] { c.run(); }, "qualities[1] must be finite and in [0, 1], got 1.5");
  c.q(1) = -0.25;
  expect_invalid([&] { c.run(); }, "qualities[1] must be finite and in [0, 1], got -0.25");
  expect_invalid([&] { (void)graspkit::normalize_qualities(Eigen::Vector2d(0.5, 2.0)); },
                 "graspkit::normalize_qualities: qualities[1] must be finite and in [0, 1], got 2");
  expect_invalid([&] { (void)graspkit::label_threshold(Eigen::VectorXd(0)); },
                 "graspkit::label_threshold: needs at least one quality, got 0");
  expect_invalid([&] { (void)graspkit::label_threshold(Eigen::Vector2d(0.5, kNaN)); },
                 "graspkit::label_threshold: normalized has a non-finite entry at (1, 0) = nan");
}

TEST(LabelErrors, Options) {
  Call c;
  c.opt.sigma = 0;
  expect_invalid([&] { c.run(); }, "sigma must be finite and > 0, got 0");
  c.opt.sigma = kNaN;
  expect_invalid([&] { c.run(); }, "sigma must be finite and > 0, got nan");
  c = Call{};
  c.opt.thickness = 0;
  expect_invalid([&] { c.run(); }, "thickness must be >= 1, got 0");
  c = Call{};
  c.opt.threshold = 1.5;
  expect_invalid([&] { c.run(); }, "threshold must be finite and in [0, 1], got 1.5");
  c.opt.threshold = kNaN;
  expect_invalid([&] { c.run(); }, "threshold must be finite and in [0, 1], got nan");
}

TEST(LabelErrors, FromContacts) {
  expect_invalid(
      [] {
        (void)ImageGraspd::from_contacts({1, 2}, {1, 2});
      },
      "graspkit::ImageGrasp::from_contacts: contacts must differ, got p1 = p2 = (1, 2)");
  expect_invalid(
      [] {
        (void)ImageGraspd::from_contacts({kNaN, 2}, {1, 2});
      },
      "p1 has a non-finite entry at (0, 0) = nan");
}

TEST(LabelErrors, ClassValuesOutOfRange) {
  ImageX<std::uint8_t> m = ImageX<std::uint8_t>::Zero(3, 4);
  m(2, 1) = 7;
  expect_invalid([&] { (void)graspkit::class_weights(m); },
                 "graspkit::class_weights: class_map(2, 1) must be a ClassLabel 0..3, got 7");
  std::vector<ImageX<std::uint8_t>> maps = {ImageX<std::uint8_t>::Zero(3, 4), m};
  expect_invalid([&] { (void)graspkit::class_weights(maps); },
                 "graspkit::class_weights: class_maps[1](2, 1) must be a ClassLabel 0..3, got 7");
  expect_invalid([&] { (void)graspkit::label_map_to_rgb(m); },
                 "graspkit::label_map_to_rgb: class_map(2, 1) must be a ClassLabel 0..3, got 7");
  expect_invalid([&] { (void)graspkit::class_weight_map(m, graspkit::ClassWeights{}); },
                 "graspkit::class_weight_map: class_map(2, 1) must be a ClassLabel 0..3, got 7");
}

TEST(LabelWeights, CountsAndWeightsByHand) {
  // 2 negative, 1 positive, 5 background, 4 ignore.
  ImageX<std::uint8_t> m(3, 4);
  m << 0, 0, 1, 2,  //
      2, 2, 2, 2,   //
      3, 3, 3, 3;
  const auto cw = graspkit::class_weights(m);
  EXPECT_EQ(cw.counts[0], 2);
  EXPECT_EQ(cw.counts[1], 1);
  EXPECT_EQ(cw.counts[2], 5);
  EXPECT_EQ(cw.counts[3], 4);
  EXPECT_DOUBLE_EQ(cw.weights[0], 8.0 / 2);
  EXPECT_DOUBLE_EQ(cw.weights[1], 8.0 / 1);
  EXPECT_DOUBLE_EQ(cw.weights[2], 8.0 / 5);
  EXPECT_EQ(cw.weights[3], 0.0);
  const ImageX<float> wm = graspkit::class_weight_map(m, cw);
  EXPECT_EQ(wm(0, 0), 4.0f);
  EXPECT_EQ(wm(0, 2), 8.0f);
  EXPECT_EQ(wm(1, 1), 1.6f);
  EXPECT_EQ(wm(2, 3), 0.0f);
  // Balanced: Σ_c λ_c N_c = 3 Σ N over the three loss classes.
  double s = 0;
  for (std::size_t c = 0; c < 3; ++c) s += cw.weights[c] * static_cast<double>(cw.counts[c]);
  EXPECT_DOUBLE_EQ(s, 3 * 8.0);
  // An empty class gets weight 0; several maps add up; a strided view works.
  ImageX<std::uint8_t> bg = ImageX<std::uint8_t>::Constant(2, 2, 2);
  const auto cw2 = graspkit::class_weights(std::vector<ImageX<std::uint8_t>>{m, bg});
  EXPECT_EQ(cw2.counts[2], 9);
  EXPECT_DOUBLE_EQ(cw2.weights[2], 12.0 / 9);
  const auto only_bg = graspkit::class_weights(bg);
  EXPECT_EQ(only_bg.weights[0], 0.0);
  EXPECT_EQ(only_bg.weights[1], 0.0);
  EXPECT_DOUBLE_EQ(only_bg.weights[2], 1.0);
  const auto block = graspkit::class_weights(m.block(0, 1, 2, 2));  // {0, 1; 2, 2}
  EXPECT_EQ(block.counts[0], 1);
  EXPECT_EQ(block.counts[1], 1);
  EXPECT_EQ(block.counts[2], 2);
  const auto none = graspkit::class_weights(std::vector<ImageX<std::uint8_t>>{});
  EXPECT_EQ(none.weights[0] + none.weights[1] + none.weights[2], 0.0);
}

TEST(LabelColors, ConventionalRgb) {
  ImageX<std::uint8_t> m(1, 4);
  m << 0, 1, 2, 3;
  const ImageX<std::uint8_t> rgb = graspkit::label_map_to_rgb(m);
  ASSERT_EQ(rgb.rows(), 1);
  ASSERT_EQ(rgb.cols(), 12);
  const std::vector<int> want = {255, 0, 0, 0, 255, 0, 0, 0, 255, 0, 0, 0};
  for (int i = 0; i < 12; ++i) EXPECT_EQ(rgb(0, i), want[static_cast<std::size_t>(i)]) << i;
  EXPECT_EQ(graspkit::label_color(graspkit::ClassLabel::kPositive)[1], 255);
}

}  // namespace
