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

#include "graspkit/image/rotation.hpp"
#include "support/expect_invalid.hpp"

namespace {

using graspkit::ImageX;
using graspkit::Interpolation;

constexpr unsigned kSeed = 20260613;
constexpr double kPi = 3.14159265358979323846;

using graspkit::test::expect_invalid;

// Bitwise equality that treats NaN == NaN.
template <typename Scalar>
bool same_bits(Scalar a, Scalar b) {
  if constexpr (std::is_floating_point_v<Scalar>) {
    if (std::isnan(a) && std::isnan(b)) return true;
  }
  return a == b;
}

TEST(ImageRotation, BinAngles) {
  for (int k = 0; k < graspkit::kNumOrientationBins; ++k) {
    EXPECT_DOUBLE_EQ(graspkit::bin_angle(k), k * kPi / 8);
    EXPECT_EQ(graspkit::angle_to_bin(graspkit::bin_angle(k)), k);
    // theta + pi is the same grasp: bin k + 8 (mod 16).
    EXPECT_EQ(graspkit::angle_to_bin(graspkit::bin_angle(k) + kPi), (k + 8) % 16);
    EXPECT_EQ(graspkit::angle_to_bin(graspkit::bin_angle(k) - 2 * kPi), k);
    EXPECT_EQ(graspkit::angle_to_bin(graspkit::bin_angle(k) + 0.19), k);
    EXPECT_EQ(graspkit::angle_to_bin(graspkit::bin_angle(k) - 0.19), k);
  }
  // MetaGrasp's round(theta / 22.5 deg) gives 16 here; we wrap to 0.
  EXPECT_EQ(graspkit::angle_to_bin(2 * kPi - 1e-9), 0);
  EXPECT_EQ(graspkit::angle_to_bin(15.5 * kPi / 8), 0);
  EXPECT_EQ(graspkit::angle_to_bin(-kPi / 8), 15);
  EXPECT_EQ(graspkit::angle_to_bin(1e6 * kPi / 8), static_cast<int>(std::fmod(1e6, 16.0)));
  expect_invalid([] { (void)graspkit::bin_angle(16); },
                 "graspkit::bin_angle: bin must be in 0..15, got 16");
  expect_invalid([] { (void)graspkit::bin_angle(-1); }, "got -1");
  expect_invalid([] { (void)graspkit::angle_to_bin(std::nan("")); },
                 "graspkit::angle_to_bin: theta must be finite, got nan");
}

TEST(ImageRotation, CoordinateRoundTripsAndGraspAxisBecomesHorizontal) {
  std::mt19937 rng{kSeed};
  std::uniform_real_distribution<double> ang(-10, 10), coord(-50, 400);
  const int sizes[][2] = {{300, 300}, {640, 480}, {5, 4}, {1, 1}, {7, 10}};
  for (const auto& s : sizes) {
    for (int t = 0; t < 200; ++t) {
      const double theta = t < 16 ? graspkit::bin_angle(t) : ang(rng);
      const Eigen::Vector2d p(coord(rng), coord(rng));
      const Eigen::Vector2d q = graspkit::original_to_rotated(p, theta, s[0], s[1]);
      const Eigen::Vector2d back = graspkit::rotated_to_original(q, theta, s[0], s[1]);
      EXPECT_LT((back - p).norm(), 1e-9);
      const Eigen::Vector2d q2 = graspkit::rotated_to_original(p, theta, s[0], s[1]);
      EXPECT_LT((graspkit::original_to_rotated(q2, theta, s[0], s[1]) - p).norm(), 1e-9);
      // A grasp axis at theta (direction (cos, sin) in (u, v)) maps to +u.
      const Eigen::Vector2d dir(std::cos(theta), std::sin(theta));
      const Eigen::Vector2d q_end = graspkit::original_to_rotated(p + 10 * dir, theta, s[0], s[1]);
      EXPECT_NEAR(q_end.y(), q.y(), 1e-9);
      EXPECT_NEAR(q_end.x() - q.x(), 10.0, 1e-9);
    }
    // The centre ((W-1)/2, (H-1)/2) is fixed.
    const Eigen::Vector2d c(0.5 * (s[0] - 1), 0.5 * (s[1] - 1));
    EXPECT_LT((graspkit::original_to_rotated(c, 0.7, s[0], s[1]) - c).norm(), 1e-12);
  }
  // Quarter turn, by hand: (u, v) -> c + R(-pi/2)(p - c), R(-pi/2) = [0 1; -1 0].
  const Eigen::Vector2d q = graspkit::original_to_rotated(Eigen::Vector2d(4, 1), kPi / 2, 5, 5);
  EXPECT_EQ(q, Eigen::Vector2d(1, 0));  // du = 2, dv = -1 -> (dv, -du) = (-1, -2) + c
  expect_invalid([] { (void)graspkit::original_to_rotated(Eigen::Vector2d(0, 0), 0.1, 0, 5); },
                 "graspkit::original_to_rotated: width must be > 0, got 0");
  expect_invalid([] { (void)graspkit::rotated_to_original(Eigen::Vector2d(0, 0), 0.1, 5, -2); },
                 "graspkit::rotated_to_original: height must be > 0, got -2");
  expect_invalid([] { (void)graspkit::rotated_to_original(Eigen::Vector2d(0, 0), INFINITY, 5, 5); },
                 "theta must be finite, got inf");
  expect_invalid([] { (void)graspkit::original_to_rotated(Eigen::Vector2d(NAN, 0), 0.2, 5, 5); },
                 "uv has a non-finite entry at (0, 0) = nan");
}

// Reference for quarter turns, integer arithmetic only: pixel (ur, vr) of the rotated image
// shows original pixel c + R(theta)(p_rot - c) with 2c = (W - 1, H - 1).
// Returns false when the source is outside (padding) or not a pixel centre (W - H odd).
bool quarter_source(int quarter, int w, int h, int ur, int vr, int* u, int* v) {
  const int du2 = 2 * ur - (w - 1), dv2 = 2 * vr - (h - 1);  // 2 (p_rot - c)
  int su2 = 0, sv2 = 0;                                      // 2 R (p_rot - c)
  switch (quarter) {
    case 0:
      su2 = du2;
      sv2 = dv2;
      break;
    case 1:
      su2 = -dv2;
      sv2 = du2;
      break;
    case 2:
      su2 = -du2;
      sv2 = -dv2;
      break;
    default:
      su2 = dv2;
      sv2 = -du2;
      break;
  }
  const int pu2 = su2 + (w - 1), pv2 = sv2 + (h - 1);  // 2 p
  if (pu2 % 2 != 0 || pv2 % 2 != 0) return false;
  *u = pu2 / 2;
  *v = pv2 / 2;
  return *u >= 0 && *u < w && *v >= 0 && *v < h;
}

template <typename Scalar>
ImageX<Scalar> random_image(int h, int w, std::mt19937& rng, bool with_missing) {
  std::uniform_real_distribution<double> z(0.4, 1.2);
  ImageX<Scalar> img(h, w);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      img(v, u) = static_cast<Scalar>(z(rng));
      if (with_missing && (u * 7 + v * 3) % 11 == 0) img(v, u) = 0;
      if constexpr (std::is_floating_point_v<Scalar>) {
        if (with_missing && (u * 5 + v) % 13 == 0)
          img(v, u) = std::numeric_limits<Scalar>::quiet_NaN();
      }
    }
  return img;
}

template <typename Scalar>
class ImageRotationTyped : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(ImageRotationTyped, Scalars);

TYPED_TEST(ImageRotationTyped, QuarterTurnsArePixelPermutationsSquareAndEvenDifference) {
  using S = TypeParam;
  std::mt19937 rng{kSeed};
  const int sizes[][2] = {{7, 7}, {8, 8}, {6, 4}, {4, 10}, {1, 3}};  // (W, H), W - H even
  for (const auto& s : sizes) {
    const int w = s[0], h = s[1];
    // Caller buffer wrapped without copying.
    std::vector<S> buffer(static_cast<std::size_t>(w) * h);
    Eigen::Map<ImageX<S>> img(buffer.data(), h, w);
    img = random_image<S>(h, w, rng, true);
    const S pad = static_cast<S>(0.777);
    for (int k = 0; k < 16; k += 4) {
      for (Interpolation interp : {Interpolation::kNearest, Interpolation::kBilinear}) {
        const auto r = graspkit::rotate_image(img, graspkit::bin_angle(k), interp, pad);
        ASSERT_EQ(r.image.rows(), h);
        ASSERT_EQ(r.image.cols(), w);
        for (int vr = 0; vr < h; ++vr)
          for (int ur = 0; ur < w; ++ur) {
            int u = 0, v = 0;
            const bool inside = quarter_source(k / 4, w, h, ur, vr, &u, &v);
            EXPECT_EQ(r.padded(vr, ur), inside ? 0 : 1) << "k=" << k << " W=" << w;
            EXPECT_TRUE(same_bits(r.image(vr, ur), inside ? img(v, u) : pad))
                << "k=" << k << " W=" << w << " H=" << h << " at " << ur << "," << vr;
          }
        if (w == h) {
          EXPECT_EQ(r.padded.template cast<int>().sum(), 0);
        }
      }
    }
  }
}

TYPED_TEST(ImageRotationTyped, QuarterTurnOddSizeDifferenceLandsOnHalfPixels) {
  using S = TypeParam;
  // W = 5, H = 4: c = (2, 1.5); a quarter turn maps pixel centres to half-pixel positions.
  const int w = 5, h = 4;
  ImageX<S> img(h, w);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) img(v, u) = static_cast<S>(1 + u + 10 * v);
  const S pad = static_cast<S>(-1);
  const auto nearest = graspkit::rotate_image(img, kPi / 2, Interpolation::kNearest, pad);
  const auto bilinear = graspkit::rotate_image(img, kPi / 2, Interpolation::kBilinear, pad);
  for (int vr = 0; vr < h; ++vr)
    for (int ur = 0; ur < w; ++ur) {
      // p = c + R(pi/2)(p_rot - c): u = 2 - (vr - 1.5), v = 1.5 + (ur - 2).
      const double pu = 3.5 - vr, pv = ur - 0.5;
      const bool inside = pu >= -0.5 && pu < w - 0.5 && pv >= -0.5 && pv < h - 0.5;
      EXPECT_EQ(nearest.padded(vr, ur), inside ? 0 : 1);
      EXPECT_EQ(bilinear.padded(vr, ur), inside ? 0 : 1);
      if (!inside) {
        EXPECT_EQ(nearest.image(vr, ur), pad);
        continue;
      }
      // Nearest rounds half up; bilinear averages the four neighbours (clamped at the border).
      const int nu = static_cast<int>(std::floor(pu + 0.5)),
                nv = static_cast<int>(std::floor(pv + 0.5));
      EXPECT_EQ(nearest.image(vr, ur), img(nv, nu));
      const int u0 = static_cast<int>(std::floor(pu)), v0 = static_cast<int>(std::floor(pv));
      double mean = 0;
      for (int dv = 0; dv < 2; ++dv)
        for (int du = 0; du < 2; ++du)
          mean += 0.25 * img(std::clamp(v0 + dv, 0, h - 1), std::clamp(u0 + du, 0, w - 1));
      EXPECT_NEAR(bilinear.image(vr, ur), mean, 1e-5);
    }
}

TYPED_TEST(ImageRotationTyped, LabelMapsUseNearestAndBilinearNeedsFloat) {
  std::mt19937 rng{kSeed + 1};
  ImageX<std::uint8_t> labels = random_image<std::uint8_t>(9, 9, rng, false);
  for (int v = 0; v < 9; ++v)
    for (int u = 0; u < 9; ++u) labels(v, u) = static_cast<std::uint8_t>((u + 3 * v) % 4);
  const auto r = graspkit::rotate_image(labels, graspkit::bin_angle(3), Interpolation::kNearest,
                                        std::uint8_t{9});
  for (int vr = 0; vr < 9; ++vr)
    for (int ur = 0; ur < 9; ++ur) {
      const Eigen::Vector2d p =
          graspkit::rotated_to_original(Eigen::Vector2d(ur, vr), graspkit::bin_angle(3), 9, 9);
      const int u = static_cast<int>(std::floor(p.x() + 0.5)),
                v = static_cast<int>(std::floor(p.y() + 0.5));
      const bool inside = u >= 0 && u < 9 && v >= 0 && v < 9;
      EXPECT_EQ(r.padded(vr, ur), inside ? 0 : 1);
      EXPECT_EQ(r.image(vr, ur), inside ? labels(v, u) : 9);
    }
  expect_invalid(
      [&] { (void)graspkit::rotate_image(labels, 0.3, Interpolation::kBilinear, std::uint8_t{0}); },
      "graspkit::rotate_image: bilinear interpolation needs a floating-point image");
}

TYPED_TEST(ImageRotationTyped, BilinearIsExactOnPlanesAndIgnoresMissingNeighbours) {
  using S = TypeParam;
  const int w = 40, h = 30;
  ImageX<S> plane(h, w);
  const auto f = [](double u, double v) { return 0.8 + 0.002 * u - 0.001 * v; };
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) plane(v, u) = static_cast<S>(f(u, v));
  const double theta = 0.4;
  const auto r = graspkit::rotate_image(plane, theta, Interpolation::kBilinear, S(0.9));
  const double tol = std::is_same_v<S, float> ? 1e-5 : 1e-12;
  int interior = 0;
  for (int vr = 0; vr < h; ++vr)
    for (int ur = 0; ur < w; ++ur) {
      const Eigen::Vector2d p = graspkit::rotated_to_original(Eigen::Vector2d(ur, vr), theta, w, h);
      if (p.x() < 0 || p.x() > w - 1 || p.y() < 0 || p.y() > h - 1) continue;
      ++interior;
      EXPECT_EQ(r.padded(vr, ur), 0);
      EXPECT_NEAR(r.image(vr, ur), f(p.x(), p.y()), tol);
    }
  EXPECT_GT(interior, 600);

  // One valid pixel among missing ones: every interpolated sample touching it equals it.
  ImageX<S> sparse = ImageX<S>::Zero(h, w);
  sparse.row(10).setConstant(std::numeric_limits<S>::quiet_NaN());
  sparse(12, 20) = S(0.5);
  const auto s = graspkit::rotate_image(sparse, theta, Interpolation::kBilinear, S(0.9));
  int touched = 0;
  for (int vr = 0; vr < h; ++vr)
    for (int ur = 0; ur < w; ++ur) {
      EXPECT_FALSE(std::isnan(s.image(vr, ur))) << ur << "," << vr;
      if (s.padded(vr, ur)) continue;
      const Eigen::Vector2d p = graspkit::rotated_to_original(Eigen::Vector2d(ur, vr), theta, w, h);
      const bool near = std::abs(p.x() - 20) < 1 && std::abs(p.y() - 12) < 1;
      if (near) ++touched;
      EXPECT_EQ(s.image(vr, ur), near ? S(0.5) : S(0)) << ur << "," << vr;
    }
  EXPECT_GT(touched, 0);
}

TYPED_TEST(ImageRotationTyped, AdaptivePaddingWithBackgroundDepth) {
  using S = TypeParam;
  // Table at 0.7 m with noise inside one 1 mm bin, a box at 0.62 m, some missing pixels.
  const int w = 60, h = 50;
  std::vector<S> buffer(static_cast<std::size_t>(w) * h);
  Eigen::Map<ImageX<S>> depth(buffer.data(), h, w);
  std::mt19937 rng{kSeed + 2};
  std::uniform_real_distribution<double> noise(0.7001, 0.7009);
  double sum = 0;
  int cnt = 0;
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      S z = static_cast<S>(noise(rng));
      if (u > 20 && u < 45 && v > 10 && v < 35) z = S(0.62);
      if ((u + v) % 17 == 0) z = 0;
      if ((u * v) % 23 == 5) z = std::numeric_limits<S>::quiet_NaN();
      depth(v, u) = z;
      if (z > S(0.69) && z < S(0.71)) {
        sum += static_cast<double>(z);
        ++cnt;
      }
    }
  const double bg = graspkit::background_depth(depth);
  EXPECT_NEAR(bg, sum / cnt, 1e-9);
  const auto r = graspkit::rotate_depth(depth, graspkit::bin_angle(3));
  int padded = 0;
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      if (r.padded(v, u)) {
        ++padded;
        EXPECT_EQ(r.image(v, u), static_cast<S>(bg));
      }
    }
  EXPECT_GT(padded, 100);  // the corners of a 67.5 degree turn
  // Mode, not mean: more table than box pixels, so the box depth never wins.
  EXPECT_GT(bg, 0.7);
}

TEST(ImageRotation, RandomSizesAndAnglesAgreeWithTheCoordinateMap) {
  std::mt19937 rng{kSeed + 3};
  std::uniform_int_distribution<int> size(1, 13);
  std::uniform_real_distribution<double> ang(-7, 7);
  int checked = 0;
  for (int t = 0; t < 300; ++t) {
    const int w = size(rng), h = size(rng);
    const double theta = ang(rng);
    ImageX<float> img(h, w);
    for (int i = 0; i < w * h; ++i) img.data()[i] = static_cast<float>(i + 1);
    const auto n = graspkit::rotate_image(img, theta, Interpolation::kNearest, -1.f);
    const auto b = graspkit::rotate_image(img, theta, Interpolation::kBilinear, -1.f);
    for (int vr = 0; vr < h; ++vr)
      for (int ur = 0; ur < w; ++ur) {
        const Eigen::Vector2d p =
            graspkit::rotated_to_original(Eigen::Vector2d(ur, vr), theta, w, h);
        // Skip samples within 1e-9 px of a padding boundary or a rounding tie.
        const auto near_half = [](double x) { return std::abs(x - std::floor(x) - 0.5) < 1e-9; };
        if (near_half(p.x()) || near_half(p.y())) continue;
        ++checked;
        const bool inside = p.x() > -0.5 && p.x() < w - 0.5 && p.y() > -0.5 && p.y() < h - 0.5;
        ASSERT_EQ(n.padded(vr, ur), inside ? 0 : 1) << w << "x" << h << " theta " << theta;
        ASSERT_EQ(b.padded(vr, ur), n.padded(vr, ur));
        if (!inside) {
          EXPECT_EQ(n.image(vr, ur), -1.f);
          EXPECT_EQ(b.image(vr, ur), -1.f);
          continue;
        }
        const int u = static_cast<int>(std::floor(p.x() + 0.5)),
                  v = static_cast<int>(std::floor(p.y() + 0.5));
        EXPECT_EQ(n.image(vr, ur), img(v, u));
        // Bilinear of the index image (affine in u, v) at the clamped position.
        const double cu = std::clamp(p.x(), 0.0, w - 1.0), cv = std::clamp(p.y(), 0.0, h - 1.0);
        EXPECT_NEAR(b.image(vr, ur), 1 + cu + w * cv, 1e-3);
      }
  }
  EXPECT_GT(checked, 5000);
}

TEST(ImageRotation, BackgroundDepthTiesAndErrors) {
  ImageX<double> d(1, 4);
  d << 0.5, 0.5, 0.9, 0.9;  // tie: the farther bin wins
  EXPECT_DOUBLE_EQ(graspkit::background_depth(d), 0.9);
  d << 0.5, 0.5, 0.5, 0.9;
  EXPECT_DOUBLE_EQ(graspkit::background_depth(d), 0.5);
  EXPECT_DOUBLE_EQ(graspkit::background_depth(d, 1.0), (0.5 * 3 + 0.9) / 4);
  expect_invalid([] { (void)graspkit::background_depth(ImageX<float>()); },
                 "graspkit::background_depth: depth image must not be empty, got 0 x 0");
  expect_invalid([] { (void)graspkit::background_depth(ImageX<float>::Zero(3, 3)); },
                 "has no valid (finite, > 0) pixel");
  expect_invalid([&] { (void)graspkit::background_depth(d, 0.0); },
                 "bin_width must be finite and > 0, got 0");
}

TEST(ImageRotation, ImageErrors) {
  const ImageX<float> img = ImageX<float>::Constant(4, 4, 1.f);
  expect_invalid(
      [] { (void)graspkit::rotate_image(ImageX<float>(0, 3), 0.1, Interpolation::kBilinear, 1.f); },
      "graspkit::rotate_image: image must not be empty, got 0 x 3");
  expect_invalid([&] { (void)graspkit::rotate_image(img, NAN, Interpolation::kBilinear, 1.f); },
                 "graspkit::rotate_image: theta must be finite, got nan");
  expect_invalid(
      [&] { (void)graspkit::rotate_image_to_bin(img, 16, Interpolation::kNearest, 1.f); },
      "graspkit::rotate_image_to_bin: bin must be in 0..15, got 16");
  const auto r = graspkit::rotate_image_to_bin(img, 0, Interpolation::kBilinear, 2.f);
  EXPECT_EQ(r.image, img);
  EXPECT_EQ(r.padded.cast<int>().sum(), 0);
}

}  // namespace
