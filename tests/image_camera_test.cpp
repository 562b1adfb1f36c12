#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "graspkit/image/camera.hpp"
#include "support/expect_invalid.hpp"

namespace {

using graspkit::CameraIntrinsics;
using graspkit::ImageX;

constexpr unsigned kSeed = 20260614;

using graspkit::test::expect_invalid;

template <typename Scalar>
class ImageCameraTyped : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(ImageCameraTyped, Scalars);

TYPED_TEST(ImageCameraTyped, BackProjectAndProjectAreInverse) {
  using S = TypeParam;
  const CameraIntrinsics<S> k{S(525), S(520), S(319.5), S(239.5), 640, 480};
  std::mt19937 rng{kSeed};
  std::uniform_real_distribution<double> u(-20, 660), v(-20, 500), z(0.2, 3.0);
  const double tol = std::is_same_v<S, float> ? 1e-3 : 1e-9;
  for (int t = 0; t < 500; ++t) {
    const S uu = static_cast<S>(u(rng)), vv = static_cast<S>(v(rng)), zz = static_cast<S>(z(rng));
    const graspkit::Vector3<S> p = graspkit::back_project(k, uu, vv, zz);
    // Closed form, camera frame x right, y down, z forward.
    EXPECT_NEAR(p.x(), (uu - S(319.5)) * zz / S(525), tol);
    EXPECT_NEAR(p.y(), (vv - S(239.5)) * zz / S(520), tol);
    EXPECT_EQ(p.z(), zz);
    const Eigen::Matrix<S, 2, 1> q = graspkit::project(k, p);
    EXPECT_NEAR(q.x(), uu, tol);
    EXPECT_NEAR(q.y(), vv, tol);
  }
  // The principal point is on the optical axis; +u is +x, +v is +y.
  EXPECT_EQ(graspkit::back_project(k, S(319.5), S(239.5), S(1)), graspkit::Vector3<S>(0, 0, 1));
  EXPECT_GT(graspkit::back_project(k, S(400), S(300), S(1)).x(), 0);
  EXPECT_GT(graspkit::back_project(k, S(400), S(300), S(1)).y(), 0);
}

TYPED_TEST(ImageCameraTyped, BackProjectImageOverMappedBuffer) {
  using S = TypeParam;
  const int w = 8, h = 5;
  const CameraIntrinsics<S> k{S(50), S(60), S(3.5), S(2), w, h};
  std::vector<S> buffer(static_cast<std::size_t>(w) * h);
  for (std::size_t i = 0; i < buffer.size(); ++i)
    buffer[i] = static_cast<S>(0.5 + 0.01 * static_cast<double>(i));
  buffer[3] = 0;
  buffer[17] = std::numeric_limits<S>::quiet_NaN();
  const Eigen::Map<const ImageX<S>> depth(buffer.data(), h, w);
  const graspkit::PointMap<S> pm = graspkit::back_project_image(k, depth);
  ASSERT_EQ(pm.points.cols(), w * h);
  ASSERT_EQ(pm.valid.rows(), h);
  ASSERT_EQ(pm.valid.cols(), w);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const int i = v * w + u;
      if (i == 3 || i == 17) {
        EXPECT_EQ(pm.valid(v, u), 0);
        EXPECT_EQ(pm.points.col(i), graspkit::Vector3<S>::Zero());
        continue;
      }
      EXPECT_EQ(pm.valid(v, u), 1);
      EXPECT_EQ(pm.points.col(i),
                graspkit::back_project(k, static_cast<S>(u), static_cast<S>(v), depth(v, u)));
    }
  expect_invalid(
      [&] { (void)graspkit::back_project_image(k, ImageX<S>::Ones(5, 7)); },
      "graspkit::back_project_image: depth image is 5 x 7 (rows x cols), expected 5 x 8");
  ImageX<S> bad = depth;
  bad(1, 2) = S(-0.5);
  expect_invalid([&] { (void)graspkit::back_project_image(k, bad); },
                 "got -0.5 at (u, v) = (2, 1)");
}

TYPED_TEST(ImageCameraTyped, InvalidIntrinsicsAndInputsAreNamed) {
  using S = TypeParam;
  const CameraIntrinsics<S> good{S(500), S(500), S(10), S(10), 20, 20};
  auto k = good;
  k.fx = 0;
  expect_invalid([&] { (void)graspkit::back_project(k, S(1), S(1), S(1)); },
                 "graspkit::back_project: focal length fx must be finite and > 0, got 0");
  k = good;
  k.fy = S(-3);
  expect_invalid([&] { (void)graspkit::project(k, graspkit::Vector3<S>(0, 0, 1)); },
                 "graspkit::project: focal length fy must be finite and > 0, got -3");
  k = good;
  k.cx = std::numeric_limits<S>::quiet_NaN();
  expect_invalid([&] { graspkit::validate_intrinsics(k); },
                 "principal point cx must be finite, got nan");
  k = good;
  k.cy = std::numeric_limits<S>::infinity();
  expect_invalid([&] { graspkit::validate_intrinsics(k); },
                 "principal point cy must be finite, got inf");
  k = good;
  k.width = 0;
  expect_invalid([&] { (void)graspkit::back_project_image(k, ImageX<S>::Ones(20, 20)); },
                 "graspkit::back_project_image: width must be > 0, got 0");
  k = good;
  k.height = -1;
  expect_invalid([&] { graspkit::validate_intrinsics(k, "graspkit::caller"); },
                 "graspkit::caller: height must be > 0, got -1");
  expect_invalid([&] { (void)graspkit::back_project(good, S(1), S(1), S(0)); },
                 "depth z must be finite and > 0, got 0");
  expect_invalid(
      [&] { (void)graspkit::back_project(good, std::numeric_limits<S>::quiet_NaN(), S(1), S(1)); },
      "u must be finite, got nan");
  expect_invalid(
      [&] { (void)graspkit::back_project(good, S(1), std::numeric_limits<S>::infinity(), S(1)); },
      "v must be finite, got inf");
  expect_invalid([&] { (void)graspkit::project(good, graspkit::Vector3<S>(0, 0, -1)); },
                 "graspkit::project: point must lie in front of the camera (z > 0), got z = -1");
  expect_invalid(
      [&] {
        (void)graspkit::project(good,
                                graspkit::Vector3<S>(std::numeric_limits<S>::quiet_NaN(), 0, 1));
      },
      "point has a non-finite entry at (0, 0) = nan");
  EXPECT_NO_THROW(graspkit::validate_intrinsics(good));
}

TEST(ImageCamera, IntrinsicsFromPyrenderFov) {
  const double pi = 3.14159265358979323846;
  const auto k = graspkit::intrinsics_from_fov(pi / 3, 600, 600);  // 60 degrees
  EXPECT_NEAR(k.fx, 300.0 / std::tan(pi / 6), 1e-9);
  EXPECT_NEAR(k.fx, 519.615, 1e-3);  // peers.md: 519.6 px at H = 600
  EXPECT_EQ(k.fx, k.fy);
  EXPECT_EQ(k.cx, 299.5);
  EXPECT_EQ(k.cy, 299.5);
  const auto kf = graspkit::intrinsics_from_fov<float>(54 * pi / 180, 640, 600);
  EXPECT_NEAR(kf.fy, 588.8, 0.05);
  EXPECT_EQ(kf.cx, 319.5f);
  EXPECT_EQ(kf.width, 640);
  expect_invalid([] { (void)graspkit::intrinsics_from_fov(0.0, 10, 10); },
                 "graspkit::intrinsics_from_fov: yfov must be in (0, pi) radians, got 0");
  expect_invalid([] { (void)graspkit::intrinsics_from_fov(1.0, 0, 10); },
                 "width must be > 0, got 0");
}

}  // namespace
