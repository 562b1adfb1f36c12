#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "graspkit/image/hole_filling.hpp"
#include "graspkit/image/morphology.hpp"
#include "support/expect_invalid.hpp"

namespace {

using graspkit::ImageX;

constexpr unsigned kSeed = 20260616;

using graspkit::test::expect_invalid;

// ---------------------------------------------------------------- morphology vs brute force
template <typename Scalar>
ImageX<Scalar> brute_filter(const ImageX<Scalar>& img, const ImageX<std::uint8_t>& se, bool max) {
  const int h = static_cast<int>(img.rows()), w = static_cast<int>(img.cols());
  const int rv = static_cast<int>(se.rows()) / 2, ru = static_cast<int>(se.cols()) / 2;
  ImageX<Scalar> out(h, w);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      bool any = false;
      Scalar acc = 0;
      for (int dv = -rv; dv <= rv; ++dv)
        for (int du = -ru; du <= ru; ++du) {
          const int y = v + dv, x = u + du;
          if (!se(dv + rv, du + ru) || y < 0 || y >= h || x < 0 || x >= w) continue;
          if (!any || (max ? img(y, x) > acc : img(y, x) < acc)) acc = img(y, x);
          any = true;
        }
      out(v, u) = acc;
    }
  return out;
}

template <typename Scalar>
class ImageMorphologyTyped : public ::testing::Test {};
using Scalars = ::testing::Types<float, double, std::uint8_t>;
TYPED_TEST_SUITE(ImageMorphologyTyped, Scalars);

TYPED_TEST(ImageMorphologyTyped, RectangleAndElementsMatchBruteForce) {
  using S = TypeParam;
  std::mt19937 rng{kSeed};
  std::uniform_int_distribution<int> val(0, 200);
  const int sizes[][2] = {{1, 1}, {2, 3}, {17, 9}, {32, 40}};
  const int kernels[][2] = {{1, 1}, {3, 3}, {5, 5}, {7, 3}, {1, 9}, {11, 11}};
  for (const auto& s : sizes) {
    std::vector<S> buf(static_cast<std::size_t>(s[0]) * s[1]);
    for (auto& b : buf) b = static_cast<S>(val(rng));
    const Eigen::Map<const ImageX<S>> img(buf.data(), s[1], s[0]);
    const ImageX<S> copy = img;
    for (const auto& k : kernels) {
      const ImageX<std::uint8_t> rect = ImageX<std::uint8_t>::Ones(k[1], k[0]);
      EXPECT_EQ(graspkit::dilate<S>(img, k[0], k[1]), brute_filter(copy, rect, true))
          << s[0] << "x" << s[1] << " k " << k[0] << "x" << k[1];
      EXPECT_EQ(graspkit::erode<S>(img, k[0], k[1]), brute_filter(copy, rect, false));
      EXPECT_EQ(graspkit::dilate<S>(img, rect), brute_filter(copy, rect, true));
    }
    for (const auto shape : {graspkit::KernelShape::kCross, graspkit::KernelShape::kDiamond}) {
      const ImageX<std::uint8_t> se = graspkit::structuring_element(shape, 5);
      EXPECT_EQ(graspkit::dilate<S>(img, se), brute_filter(copy, se, true));
      EXPECT_EQ(graspkit::erode<S>(img, se), brute_filter(copy, se, false));
    }
    // Closing is extensive, opening anti-extensive, both idempotent.
    const ImageX<S> c = graspkit::closing<S>(img, 5);
    const ImageX<S> o = graspkit::opening<S>(img, 5);
    EXPECT_TRUE((c.array() >= copy.array()).all());
    EXPECT_TRUE((o.array() <= copy.array()).all());
    EXPECT_EQ(graspkit::closing<S>(c, 5), c);
    EXPECT_EQ(graspkit::opening<S>(o, 5), o);
  }
}

TEST(ImageMorphology, ElementsAndBadInputs) {
  const ImageX<std::uint8_t> diamond =
      graspkit::structuring_element(graspkit::KernelShape::kDiamond, 5);
  EXPECT_EQ(diamond.cast<int>().sum(), 13);  // Ku et al.'s 5 x 5 diamond
  EXPECT_EQ(diamond(0, 2), 1);
  EXPECT_EQ(diamond(0, 1), 0);
  EXPECT_EQ(graspkit::structuring_element(graspkit::KernelShape::kCross, 3).cast<int>().sum(), 5);
  EXPECT_EQ(graspkit::structuring_element(graspkit::KernelShape::kRectangle, 3).cast<int>().sum(),
            9);
  expect_invalid([] { (void)graspkit::structuring_element(graspkit::KernelShape::kCross, 4); },
                 "graspkit::structuring_element: size must be odd and >= 1, got 4");
  ImageX<float> img = ImageX<float>::Ones(4, 4);
  expect_invalid([&] { (void)graspkit::dilate<float>(img, 4, 3); },
                 "graspkit::dilate: kernel width must be odd and >= 1, got 4");
  expect_invalid([&] { (void)graspkit::erode<float>(img, 3, 0); },
                 "graspkit::erode: kernel height must be odd and >= 1, got 0");
  expect_invalid([&] { (void)graspkit::dilate<float>(ImageX<float>(), 3, 3); },
                 "graspkit::dilate: image must not be empty, got 0 x 0");
  expect_invalid([&] { (void)graspkit::dilate<float>(img, ImageX<std::uint8_t>::Zero(3, 3)); },
                 "structuring element has no 'on' pixel");
  expect_invalid([&] { (void)graspkit::erode<float>(img, ImageX<std::uint8_t>::Ones(2, 3)); },
                 "structuring element must have odd sizes, got 2 x 3");
  img(2, 3) = std::numeric_limits<float>::quiet_NaN();
  expect_invalid([&] { (void)graspkit::dilate<float>(img, 3, 3); },
                 "graspkit::dilate: image has a NaN at (u, v) = (3, 2)");
}

// ---------------------------------------------------------------- synthetic tabletop scenes
// Pinhole camera (fx = fy = 300, 160 x 120) above a table tilted by a few degrees, with a box
// (5 cm tall) standing on it. Depth = z of the first hit along each ray.
struct Scene {
  ImageX<double> truth;
  ImageX<std::uint8_t> is_box;
};

Scene tabletop(int w, int h) {
  const double f = 300, cx = 0.5 * (w - 1), cy = 0.5 * (h - 1);
  // Table plane n . p = d (n unit, towards the camera is -n).
  const Eigen::Vector3d n = Eigen::Vector3d(0.0, -0.08, 1.0).normalized();
  const double d = 0.75;
  Scene s{ImageX<double>(h, w), ImageX<std::uint8_t>::Zero(h, w)};
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const Eigen::Vector3d ray((u - cx) / f, (v - cy) / f, 1.0);
      const double t_table = d / n.dot(ray);
      const double t_top = (d - 0.05) / n.dot(ray);
      const Eigen::Vector3d p = t_top * ray;  // on the box's top plane
      const bool in_box = p.x() > -0.06 && p.x() < 0.04 && p.y() > -0.03 && p.y() < 0.05;
      s.truth(v, u) = in_box ? p.z() : (t_table * ray).z();
      s.is_box(v, u) = in_box ? 1 : 0;
    }
  return s;
}

// Distance (Chebyshev, pixels) from (u, v) to the nearest box/table boundary.
bool near_boundary(const ImageX<std::uint8_t>& is_box, int u, int v, int r) {
  for (int y = std::max(0, v - r); y <= std::min<int>(static_cast<int>(is_box.rows()) - 1, v + r);
       ++y)
    for (int x = std::max(0, u - r); x <= std::min<int>(static_cast<int>(is_box.cols()) - 1, u + r);
         ++x)
      if (is_box(y, x) != is_box(v, u)) return true;
  return false;
}

template <typename Scalar>
class ImageHoleFillingTyped : public ::testing::Test {};
using FloatScalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(ImageHoleFillingTyped, FloatScalars);

TYPED_TEST(ImageHoleFillingTyped, TabletopHolesAndBorderBandsAreFilledAccurately) {
  using S = TypeParam;
  const int w = 160, h = 120;
  const Scene scene = tabletop(w, h);
  std::vector<S> buf(static_cast<std::size_t>(w) * h);
  Eigen::Map<ImageX<S>> depth(buf.data(), h, w);
  depth = scene.truth.cast<S>();
  std::mt19937 rng{kSeed};
  std::uniform_int_distribution<int> uu(0, w - 1), vv(0, h - 1), rad(0, 4);
  ImageX<std::uint8_t> missing = ImageX<std::uint8_t>::Zero(h, w);
  // Random blobs (speckle and larger holes) on the table and on the box top, 0 or NaN.
  for (int b = 0; b < 60; ++b) {
    const int u0 = uu(rng), v0 = vv(rng), r = rad(rng);
    for (int v = std::max(0, v0 - r); v <= std::min(h - 1, v0 + r); ++v)
      for (int u = std::max(0, u0 - r); u <= std::min(w - 1, u0 + r); ++u) missing(v, u) = 1;
  }
  // Border bands: 6 columns on the left, 4 rows at the bottom, 2 columns on the right.
  missing.leftCols(6).setOnes();
  missing.bottomRows(4).setOnes();
  missing.rightCols(2).setOnes();
  // A 12 x 12 hole in the middle of the table.
  missing.block(90, 120, 12, 12).setOnes();
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u)
      if (missing(v, u)) depth(v, u) = (u + v) % 2 ? S(0) : std::numeric_limits<S>::quiet_NaN();
  const ImageX<S> input = depth;

  const graspkit::HoleFillResult<S> res = graspkit::fill_holes(depth);
  EXPECT_EQ(res.num_unfilled, 0);
  EXPECT_EQ(res.num_filled, missing.cast<Eigen::Index>().sum());
  EXPECT_EQ(res.filled, missing);  // mask is exactly the missing set
  double worst = 0;
  int checked = 0;
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      ASSERT_FALSE(std::isnan(res.depth(v, u)));
      if (!missing(v, u)) {
        EXPECT_EQ(res.depth(v, u), input(v, u));  // valid pixels unchanged, bit-exact
        continue;
      }
      if (near_boundary(scene.is_box, u, v, 6)) continue;  // holes across the box edge: below
      worst = std::max(worst, std::abs(static_cast<double>(res.depth(v, u)) - scene.truth(v, u)));
      ++checked;
    }
  EXPECT_GT(checked, 1500);
  EXPECT_LT(worst, 0.003) << "worst error " << worst << " m over " << checked << " pixels";
  // The input buffer is untouched.
  for (std::size_t i = 0; i < buf.size(); ++i) {
    if (std::isnan(input.data()[i])) {
      EXPECT_TRUE(std::isnan(buf[i]));
    } else {
      EXPECT_EQ(buf[i], input.data()[i]);
    }
  }
}

TYPED_TEST(ImageHoleFillingTyped, ShadowAtTheBoxEdgeIsFilledFromTheTableSide) {
  using S = TypeParam;
  const int w = 160, h = 120;
  const Scene scene = tabletop(w, h);
  ImageX<S> depth = scene.truth.cast<S>();
  // RGB-D shadow: a 5-pixel band of missing table pixels along the box's right edge, plus the
  // box's last 1-pixel column (the edge itself is often lost).
  int box_pixels_before = 0;
  ImageX<std::uint8_t> missing = ImageX<std::uint8_t>::Zero(h, w);
  for (int v = 0; v < h; ++v) {
    int last = -1;
    for (int u = 0; u < w; ++u)
      if (scene.is_box(v, u)) last = u;
    if (last < 0) continue;
    for (int u = last; u <= std::min(w - 1, last + 5); ++u) missing(v, u) = 1;
  }
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      if (missing(v, u)) depth(v, u) = 0;
      box_pixels_before += scene.is_box(v, u) && !missing(v, u);
    }
  const auto res = graspkit::fill_holes(depth);
  EXPECT_EQ(res.filled, missing);
  int box_pixels_after = 0;
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      // "Box-like": at least 2.5 cm above the table surface seen through this pixel.
      const Eigen::Vector3d ray((u - 0.5 * (w - 1)) / 300, (v - 0.5 * (h - 1)) / 300, 1.0);
      const double table_z = 0.75 / Eigen::Vector3d(0.0, -0.08, 1.0).normalized().dot(ray);
      box_pixels_after += static_cast<double>(res.depth(v, u)) < table_z - 0.025;
      if (missing(v, u) && !scene.is_box(v, u)) {
        // Table pixels of the shadow get table depth (within 3 mm), never the box top's.
        EXPECT_NEAR(static_cast<double>(res.depth(v, u)), scene.truth(v, u), 0.003)
            << u << "," << v;
      }
    }
  // The object is not fattened: no more box-like pixels than the valid box pixels.
  EXPECT_LE(box_pixels_after, box_pixels_before);
  // Ku et al.'s order (dilating the inverted depth) fattens the box into its shadow.
  graspkit::HoleFillOptions ku;
  ku.method = graspkit::HoleFillMethod::kInvertedDilation;
  const auto fat = graspkit::fill_holes(depth, ku);
  EXPECT_EQ(fat.filled, missing);
  int fat_box = 0;
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const Eigen::Vector3d ray((u - 0.5 * (w - 1)) / 300, (v - 0.5 * (h - 1)) / 300, 1.0);
      const double table_z = 0.75 / Eigen::Vector3d(0.0, -0.08, 1.0).normalized().dot(ray);
      fat_box += static_cast<double>(fat.depth(v, u)) < table_z - 0.025;
    }
  EXPECT_GT(fat_box, box_pixels_before + 50);
}

TYPED_TEST(ImageHoleFillingTyped, OptionsIterationsAndDegenerateImages) {
  using S = TypeParam;
  // All missing: nothing to fill from (an outcome, not an error).
  const auto none = graspkit::fill_holes(ImageX<S>::Zero(5, 6));
  EXPECT_EQ(none.num_unfilled, 30);
  EXPECT_EQ(none.num_filled, 0);
  EXPECT_EQ(none.depth, (ImageX<S>::Zero(5, 6)));
  // No holes: output equals input.
  const ImageX<S> full = ImageX<S>::Constant(4, 4, S(0.8));
  EXPECT_EQ(graspkit::fill_holes(full).depth, full);
  // A single valid pixel: the far-side rays fill its 8-direction star, propagation the rest.
  ImageX<S> one = ImageX<S>::Zero(21, 21);
  one(10, 10) = S(0.9);
  const auto all = graspkit::fill_holes(one);
  EXPECT_EQ(all.num_filled, 21 * 21 - 1);
  EXPECT_EQ(all.num_unfilled, 0);
  EXPECT_GT(all.iterations, 0);
  // Inverted dilation reaches a 7 x 7 square, then max_iterations rings of one pixel each.
  graspkit::HoleFillOptions opt;
  opt.method = graspkit::HoleFillMethod::kInvertedDilation;
  opt.max_iterations = 2;
  const auto r = graspkit::fill_holes(one, opt);
  EXPECT_EQ(r.iterations, 2);
  EXPECT_EQ(r.num_filled, 11 * 11 - 1);
  EXPECT_EQ(r.num_unfilled, 21 * 21 - 121);
  for (int v = 0; v < 21; ++v)
    for (int u = 0; u < 21; ++u) {
      const bool inside = std::abs(u - 10) <= 5 && std::abs(v - 10) <= 5;
      EXPECT_NEAR(r.depth(v, u), inside ? S(0.9) : S(0), 1e-5);
      EXPECT_EQ(r.filled(v, u), inside && !(u == 10 && v == 10) ? 1 : 0);
    }
  // smooth_valid changes valid pixels (noisy plane), the default keeps them.
  std::mt19937 rng{kSeed + 1};
  std::normal_distribution<double> noise(0, 0.001);
  ImageX<S> noisy(20, 20);
  for (int v = 0; v < 20; ++v)
    for (int u = 0; u < 20; ++u) noisy(v, u) = static_cast<S>(0.7 + noise(rng));
  noisy(5, 5) = 0;
  graspkit::HoleFillOptions sv;
  sv.smooth_valid = true;
  sv.smoothing = graspkit::HoleSmoothing::kMedian;
  const auto smoothed = graspkit::fill_holes(noisy, sv);
  EXPECT_GT((smoothed.depth.array() != noisy.array()).count(), 300);
  EXPECT_EQ(smoothed.filled.template cast<int>().sum(), 1);
  const auto kept = graspkit::fill_holes(noisy);
  EXPECT_EQ((kept.depth.array() != noisy.array()).count(), 1);
  graspkit::HoleFillOptions ns;
  ns.smoothing = graspkit::HoleSmoothing::kNone;
  EXPECT_NEAR(graspkit::fill_holes(noisy, ns).depth(5, 5), 0.7, 0.003);
}

TEST(ImageHoleFilling, BadInputsAreNamed) {
  ImageX<float> d = ImageX<float>::Constant(4, 5, 0.7f);
  expect_invalid([] { (void)graspkit::fill_holes(ImageX<float>(0, 4)); },
                 "graspkit::fill_holes: depth image must not be empty, got 0 x 4");
  d(3, 4) = -1.f;
  expect_invalid(
      [&] { (void)graspkit::fill_holes(d); },
      "graspkit::fill_holes: depth must be > 0, 0 or NaN (missing), got -1 at (u, v) = (4, 3)");
  d(3, 4) = std::numeric_limits<float>::infinity();
  expect_invalid([&] { (void)graspkit::fill_holes(d); }, "got inf at (u, v) = (4, 3)");
  d(3, 4) = 0.7f;
  graspkit::HoleFillOptions o;
  o.dilation_kernel = 4;
  expect_invalid([&] { (void)graspkit::fill_holes(d, o); },
                 "dilation_kernel must be odd and >= 1, got 4");
  o = {};
  o.smoothing_kernel = -3;
  expect_invalid([&] { (void)graspkit::fill_holes(d, o); },
                 "smoothing_kernel must be odd and >= 1, got -3");
  o = {};
  o.far_tolerance = 0;
  expect_invalid([&] { (void)graspkit::fill_holes(d, o); },
                 "far_tolerance must be finite and > 0, got 0");
  o = {};
  o.smoothing_tolerance = std::nan("");
  expect_invalid([&] { (void)graspkit::fill_holes(d, o); },
                 "smoothing_tolerance must be finite and > 0, got nan");
  o = {};
  o.max_iterations = -1;
  expect_invalid([&] { (void)graspkit::fill_holes(d, o); }, "max_iterations must be >= 0, got -1");
}

}  // namespace
