#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "graspkit/image/normals.hpp"
#include "support/expect_invalid.hpp"
#include "support/synthetic_scenes.hpp"

namespace {

namespace syn = graspkit::synthetic;
constexpr unsigned kSeed = 20261213;

using graspkit::test::expect_invalid;

template <typename Scalar>
class ImageNormals : public ::testing::Test {
 protected:
  static double tol() { return std::is_same_v<Scalar, float> ? 2e-4 : 1e-10; }
};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(ImageNormals, Scalars);

// A depth image linear in the pixel coordinates has the exact gradient everywhere: central,
// one-sided and renormalised Sobel differences of a linear function are all exact.
TYPED_TEST(ImageNormals, LinearRampGradientIsExactEvenNextToHolesAndBorders) {
  using S = TypeParam;
  const int w = 40, h = 30;
  graspkit::ImageX<S> depth(h, w);
  const double a = 0.6, b = 0.002, c = -0.001;
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) depth(v, u) = static_cast<S>(a + b * u + c * v);
  }
  syn::fill_disc<S>(depth, {10, 10}, 3, S(0));
  syn::fill_disc<S>(depth, {25, 20}, 2, std::numeric_limits<S>::quiet_NaN());
  depth(0, 0) = 0;
  const auto g = graspkit::depth_gradient_normals(depth);
  const double len = std::hypot(b, c);
  int checked = 0;
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      ASSERT_TRUE(std::isfinite(static_cast<double>(g.gradient_u(v, u))));
      ASSERT_TRUE(std::isfinite(static_cast<double>(g.normal_u(v, u))));
      const bool valid = depth(v, u) > 0;  // false for 0 and NaN
      ASSERT_EQ(g.valid(v, u), valid ? 1 : 0) << u << "," << v;
      if (!valid) {
        EXPECT_EQ(g.normal_u(v, u), S(0));
        continue;
      }
      EXPECT_NEAR(g.gradient_u(v, u), b, 1e3 * this->tol() * b + 1e-7) << u << "," << v;
      EXPECT_NEAR(g.gradient_v(v, u), c, 1e3 * this->tol() * std::abs(c) + 1e-7) << u << "," << v;
      EXPECT_NEAR(g.normal_u(v, u), -b / len, this->tol() * 10);
      EXPECT_NEAR(g.normal_v(v, u), -c / len, this->tol() * 10);
      ++checked;
    }
  }
  EXPECT_GT(checked, w * h / 2);
}

// With every depth valid the gradient is the Sobel operator divided by 8 (brute force).
TYPED_TEST(ImageNormals, MatchesSobelOnRandomFullImages) {
  using S = TypeParam;
  std::mt19937 rng{kSeed};
  std::uniform_real_distribution<double> z(0.4, 0.8);
  graspkit::ImageX<S> depth(17, 23);
  for (Eigen::Index i = 0; i < depth.size(); ++i) depth.data()[i] = static_cast<S>(z(rng));
  const auto g = graspkit::depth_gradient_normals(depth);
  for (int v = 1; v + 1 < depth.rows(); ++v) {
    for (int u = 1; u + 1 < depth.cols(); ++u) {
      double su = 0, sv = 0;
      const double k[3] = {1, 2, 1};
      for (int i = -1; i <= 1; ++i) {
        su += k[i + 1] * (static_cast<double>(depth(v + i, u + 1)) - depth(v + i, u - 1));
        sv += k[i + 1] * (static_cast<double>(depth(v + 1, u + i)) - depth(v - 1, u + i));
      }
      EXPECT_NEAR(g.gradient_u(v, u), su / 8, 1e-6);
      EXPECT_NEAR(g.gradient_v(v, u), sv / 8, 1e-6);
    }
  }
}

// At a box silhouette the 2-D normal points INTO the object on every side.
TYPED_TEST(ImageNormals, SilhouetteNormalPointsIntoTheObject) {
  using S = TypeParam;
  syn::Camera cam;
  syn::Scene scene;
  scene.table_depth = 0.5;
  scene.boxes.push_back({Eigen::Vector2d(0, 0), 0.0, Eigen::Vector2d(0.03, 0.02), 0.05});
  const auto depth = syn::render_depth<S>(scene, cam);
  const auto ids = syn::render_ids(scene, cam);
  const auto g = graspkit::depth_gradient_normals(depth);
  const int vc = 240, uc = 320;
  // Walk from each side toward the centre to the first object pixel.
  const int dirs[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
  for (const auto& d : dirs) {
    int u = uc - 100 * d[0], v = vc - 100 * d[1];
    while (ids(v, u) < 0) {
      u += d[0];
      v += d[1];
    }
    ASSERT_EQ(g.valid(v, u), 1);
    EXPECT_NEAR(g.normal_u(v, u), d[0], 1e-6) << d[0] << "," << d[1];
    EXPECT_NEAR(g.normal_v(v, u), d[1], 1e-6) << d[0] << "," << d[1];
    // The table pixel just outside has the same inward direction.
    ASSERT_EQ(g.valid(v - d[1], u - d[0]), 1);
    EXPECT_NEAR(g.normal_u(v - d[1], u - d[0]), d[0], 1e-6);
  }
}

// Edges: the top face of a box centred under the camera meets the table with a 5 cm jump; the
// edge mask is exactly the set of pixels with a 4-neighbour on the other surface. Holes on the
// table are not edges and do not create edges around them.
TYPED_TEST(ImageNormals, EdgesAreTheSilhouetteAndIgnoreHoles) {
  using S = TypeParam;
  const syn::Camera cam = syn::centred_camera(160, 120, 600);
  syn::Scene scene;
  scene.table_depth = 0.6;
  scene.boxes.push_back({Eigen::Vector2d(0.004, -0.003), 0.3, Eigen::Vector2d(0.02, 0.015), 0.05});
  auto depth = syn::render_depth<S>(scene, cam);
  const auto ids = syn::render_ids(scene, cam);
  syn::fill_disc<S>(depth, {20, 20}, 4, S(0));
  syn::fill_disc<S>(depth, {140, 100}, 3, std::numeric_limits<S>::quiet_NaN());
  const auto edges = graspkit::depth_edges(depth);
  for (int v = 0; v < cam.height; ++v) {
    for (int u = 0; u < cam.width; ++u) {
      bool expect = false;
      if (depth(v, u) > 0) {
        const int nb[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
        for (const auto& n : nb) {
          const int uu = u + n[0], vv = v + n[1];
          if (uu < 0 || vv < 0 || uu >= cam.width || vv >= cam.height) continue;
          if (!(depth(vv, uu) > 0)) continue;
          if (ids(vv, uu) != ids(v, u)) expect = true;
        }
      }
      EXPECT_EQ(edges(v, u), expect ? 1 : 0) << u << "," << v;
    }
  }
  const auto map = graspkit::normal_map(syn::intrinsics_of<S>(cam), depth);
  EXPECT_EQ(map.edges, edges);
}

// 3-D normals of an exact tilted plane equal the plane normal (toward the camera) everywhere,
// also next to holes (one-sided tangents stay in the plane).
TYPED_TEST(ImageNormals, PlaneNormalsAreExact) {
  using S = TypeParam;
  syn::Camera cam;
  cam.width = 64;
  cam.height = 48;
  cam.cx = 31.5;
  cam.cy = 23.5;
  cam.fx = 80;
  cam.fy = 70;
  const Eigen::Vector3d n = Eigen::Vector3d(0.3, -0.2, -1.0).normalized();  // toward the camera
  const double offset = n.dot(Eigen::Vector3d(0, 0, 0.7));                  // n · X = offset
  graspkit::ImageX<S> depth(cam.height, cam.width);
  for (int v = 0; v < cam.height; ++v) {
    for (int u = 0; u < cam.width; ++u) {
      depth(v, u) = static_cast<S>(offset / n.dot(syn::ray_direction(cam, u, v)));
    }
  }
  syn::fill_disc<S>(depth, {30, 20}, 3, S(0));
  const auto map = graspkit::normal_map(syn::intrinsics_of<S>(cam), depth);
  const double tol = std::is_same_v<S, float> ? 2e-3 : 1e-9;
  for (int v = 0; v < cam.height; ++v) {
    for (int u = 0; u < cam.width; ++u) {
      if (!(depth(v, u) > 0)) {
        EXPECT_EQ(map.normals_valid(v, u), 0);
        EXPECT_TRUE(map.normals.col(v * cam.width + u).isZero());
        continue;
      }
      ASSERT_EQ(map.normals_valid(v, u), 1) << u << "," << v;
      const Eigen::Vector3d got = map.normals.col(v * cam.width + u).template cast<double>();
      EXPECT_NEAR((got - n).norm(), 0.0, tol) << u << "," << v;
    }
  }
  EXPECT_EQ(map.edges.template cast<int>().sum(), 0);
}

// Sphere: away from the silhouette the 3-D normals approach the analytic ones; at the top-face
// silhouette of a box the discontinuity-aware normal is the top face normal (0, 0, −1).
TYPED_TEST(ImageNormals, CurvedAndSilhouette3dNormals) {
  using S = TypeParam;
  syn::Camera cam;
  syn::Scene scene;
  scene.table_depth = 0.5;
  scene.spheres.push_back({Eigen::Vector2d(0.09, 0.0), 0.04});
  // Centred under the camera: its side faces are back-facing, only the top face is seen.
  scene.boxes.push_back({Eigen::Vector2d(0.0, 0.0), 0.0, Eigen::Vector2d(0.02, 0.02), 0.05});
  const auto depth = syn::render_depth<S>(scene, cam);
  const auto map = graspkit::normal_map(syn::intrinsics_of<S>(cam), depth);
  int sphere_checked = 0;
  for (int v = 0; v < cam.height; ++v) {
    for (int u = 0; u < cam.width; ++u) {
      const syn::Hit hit = syn::ray_cast(scene, cam, u, v);
      if (hit.object == 1 && hit.normal.z() < -0.5) {
        ASSERT_EQ(map.normals_valid(v, u), 1) << u << "," << v;
        const Eigen::Vector3d got = map.normals.col(v * cam.width + u).template cast<double>();
        EXPECT_GT(got.dot(hit.normal), std::cos(2.0 * M_PI / 180));
        ++sphere_checked;
      }
      if (hit.object == 0 && map.edges(v, u) == 1) {
        ASSERT_EQ(map.normals_valid(v, u), 1);
        EXPECT_NEAR(map.normals(2, v * cam.width + u), -1.0, 1e-5);
      }
    }
  }
  EXPECT_GT(sphere_checked, 1000);
  // The 2-D part of normal_map() equals depth_gradient_normals(), also when reusing buffers
  // (first filled from another image of the same size).
  const auto g = graspkit::depth_gradient_normals(depth);
  EXPECT_EQ(map.gradient.normal_u, g.normal_u);
  EXPECT_EQ(map.gradient.valid, g.valid);
  graspkit::GradientNormals<S> reused = graspkit::depth_gradient_normals(
      graspkit::ImageX<S>(graspkit::ImageX<S>::Constant(cam.height, cam.width, S(0.3))));
  graspkit::depth_gradient_normals(depth, {}, reused);
  EXPECT_EQ(reused.gradient_u, g.gradient_u);
  EXPECT_EQ(reused.normal_u, g.normal_u);
  EXPECT_EQ(reused.normal_v, g.normal_v);
  EXPECT_EQ(reused.valid, g.valid);
  // The buffer-reusing normal_map() overload equals the returning one (out first filled from
  // another image of the same size).
  graspkit::NormalMap<S> reused_map = graspkit::normal_map(
      syn::intrinsics_of<S>(cam),
      graspkit::ImageX<S>(graspkit::ImageX<S>::Constant(cam.height, cam.width, S(0.3))));
  graspkit::normal_map(syn::intrinsics_of<S>(cam), depth, {}, reused_map);
  EXPECT_EQ(reused_map.normals, map.normals);
  EXPECT_EQ(reused_map.normals_valid, map.normals_valid);
  EXPECT_EQ(reused_map.edges, map.edges);
  EXPECT_EQ(reused_map.gradient.normal_v, map.gradient.normal_v);
  EXPECT_EQ(reused_map.gradient.valid, map.gradient.valid);
}

// The vectorised map (row-wise Sobel, packet window sums, SSE2 finish) is bit-identical to the
// per-pixel definition: depth_gradient_at() (general missing-aware path, no fast path) and the
// clamped coherent window_normal(), and to the local gradient_normal_at() the antipodal march
// uses. Odd sizes (vector tails), a strided Map (sub-block of a larger buffer), holes of 0, NaN
// and +inf, and depths quantised to 1 mm (many exactly zero gradients: the non-coherent window).
TYPED_TEST(ImageNormals, FastMapIsBitIdenticalToThePerPixelReference) {
  using S = TypeParam;
  namespace gd = graspkit::detail;
  std::mt19937 rng{kSeed + 7};
  std::uniform_real_distribution<double> z(0.5, 0.7), slope(-0.003, 0.003);
  std::uniform_int_distribution<int> coin(0, 19);
  const int sizes[][2] = {{37, 23}, {64, 48}, {5, 41}, {29, 3}};
  for (const auto& sz : sizes) {
    const int w = sz[0], h = sz[1];
    graspkit::ImageX<S> buffer(h + 2, w + 3);
    const double z0 = z(rng), a = slope(rng), b = slope(rng);
    for (int v = 0; v < h + 2; ++v) {
      for (int u = 0; u < w + 3; ++u) {
        double d = z0 + a * u + b * v + 0.001 * std::sin(0.7 * u) * std::cos(0.5 * v);
        if (u > w / 2) d = std::round(d * 1000) / 1000;  // flat plateaus: zero gradients
        S value = static_cast<S>(d);
        const int c = coin(rng);
        if (c == 0) value = 0;
        if (c == 1) value = std::numeric_limits<S>::quiet_NaN();
        if (c == 2 && u % 3 == 0) value = std::numeric_limits<S>::infinity();
        buffer(v, u) = value;
      }
    }
    const Eigen::Ref<const graspkit::ImageX<S>> depth = buffer.block(1, 2, h, w);
    const gd::DepthRef<S> ref(depth);
    for (int r : {0, 1, 3, 4}) {
      for (double min_gradient : {0.0, 2e-4}) {
        graspkit::NormalOptions<S> o;
        o.smoothing_radius = r;
        o.min_gradient = static_cast<S>(min_gradient);
        const auto g = graspkit::depth_gradient_normals(depth, o);
        auto grad = [&](Eigen::Index qu, Eigen::Index qv, S& gu, S& gv) {
          return gd::depth_gradient_at(ref, qu, qv, gu, gv);
        };
        for (int v = 0; v < h; ++v) {
          for (int u = 0; u < w; ++u) {
            S gu = 0, gv = 0;
            if (!gd::depth_gradient_at(ref, u, v, gu, gv)) gu = gv = 0;
            ASSERT_EQ(g.gradient_u(v, u), gu) << w << "x" << h << " " << u << "," << v;
            ASSERT_EQ(g.gradient_v(v, u), gv) << w << "x" << h << " " << u << "," << v;
            S nu = 0, nv = 0;
            const bool ok = gd::window_normal<S>(u, v, w, h, r, o.min_gradient, grad, nu, nv);
            ASSERT_EQ(g.valid(v, u), ok ? 1 : 0) << w << "x" << h << " r " << r << " " << u;
            ASSERT_EQ(g.normal_u(v, u), ok ? nu : S(0)) << w << "x" << h << " r " << r;
            ASSERT_EQ(g.normal_v(v, u), ok ? nv : S(0)) << w << "x" << h << " r " << r;
            S lu = 0, lv = 0;
            const bool local = gd::gradient_normal_at(ref, u, v, r, o.min_gradient, lu, lv);
            ASSERT_EQ(local, ok) << u << "," << v;
            if (ok) {
              ASSERT_EQ(lu, nu);
              ASSERT_EQ(lv, nv);
            }
          }
        }
      }
    }
  }
}

// NormalWindow::kBox: the map equals the plain (not coherent) window sum of the per-pixel
// gradients computed independently in double (brute force, clamped window, missing pixels add
// nothing), equals the local gradient_normal_at() bit for bit, and equals kCoherent at r = 0.
TYPED_TEST(ImageNormals, BoxWindowIsTheClampedGradientSum) {
  using S = TypeParam;
  namespace gd = graspkit::detail;
  std::mt19937 rng{kSeed + 11};
  std::uniform_real_distribution<double> z(0.5, 0.7);
  std::uniform_int_distribution<int> coin(0, 14);
  for (const auto& sz : {std::array<int, 2>{41, 29}, std::array<int, 2>{6, 17}}) {
    const int w = sz[0], h = sz[1];
    graspkit::ImageX<S> depth(h, w);
    for (int v = 0; v < h; ++v) {
      for (int u = 0; u < w; ++u) {
        const int c = coin(rng);
        depth(v, u) = c == 0   ? S(0)
                      : c == 1 ? std::numeric_limits<S>::quiet_NaN()
                               : static_cast<S>(z(rng));
      }
    }
    const gd::DepthRef<S> ref(depth);
    for (int r : {1, 2, 3, 5}) {
      graspkit::NormalOptions<S> o;
      o.smoothing_radius = r;
      o.window = graspkit::NormalWindow::kBox;
      const auto g = graspkit::depth_gradient_normals(depth, o);
      for (int v = 0; v < h; ++v) {
        for (int u = 0; u < w; ++u) {
          double su = 0, sv = 0;
          for (int qv = std::max(0, v - r); qv <= std::min(h - 1, v + r); ++qv) {
            for (int qu = std::max(0, u - r); qu <= std::min(w - 1, u + r); ++qu) {
              S gu = 0, gv = 0;
              if (!gd::depth_gradient_at(ref, qu, qv, gu, gv)) continue;
              su += gu;
              sv += gv;
            }
          }
          const double len = std::hypot(su, sv);
          const bool expect =
              depth(v, u) > 0 &&
              g.gradient_u(v, u) * g.gradient_u(v, u) + g.gradient_v(v, u) * g.gradient_v(v, u) > 0;
          if (!expect || len < 1e-6) {  // (|G| ~ rounding: direction undefined, skip)
            if (!expect) {
              EXPECT_EQ(g.valid(v, u), 0) << u << "," << v;
            }
            continue;
          }
          ASSERT_EQ(g.valid(v, u), 1) << w << "x" << h << " r " << r << " " << u << "," << v;
          EXPECT_NEAR(g.normal_u(v, u), -su / len, 1e-3) << u << "," << v;
          EXPECT_NEAR(g.normal_v(v, u), -sv / len, 1e-3) << u << "," << v;
          S lu = 0, lv = 0;
          ASSERT_TRUE(gd::gradient_normal_at(ref, u, v, r, S(0), lu, lv, o.window));
          EXPECT_EQ(lu, g.normal_u(v, u));
          EXPECT_EQ(lv, g.normal_v(v, u));
        }
      }
    }
    graspkit::NormalOptions<S> box, coherent;
    box.smoothing_radius = coherent.smoothing_radius = 0;
    box.window = graspkit::NormalWindow::kBox;
    const auto a = graspkit::depth_gradient_normals(depth, box);
    const auto b = graspkit::depth_gradient_normals(depth, coherent);
    EXPECT_EQ(a.normal_u, b.normal_u);
    EXPECT_EQ(a.valid, b.valid);
  }
}

// Thin object (a 4 px wide bar, narrower than the 7 × 7 window): the coherent window keeps the
// inward normal at both silhouettes; the box window sums both opposite edges and loses it (the
// documented trade-off of kBox).
TEST(ImageNormalsWindow, CoherentKeepsThinObjectNormalsBoxCancels) {
  graspkit::ImageX<float> depth = graspkit::ImageX<float>::Constant(20, 30, 0.6f);
  depth.block(0, 13, 20, 4).setConstant(0.55f);  // columns 13..16
  graspkit::NormalOptions<float> o;
  const auto coherent = graspkit::depth_gradient_normals(depth, o);
  o.window = graspkit::NormalWindow::kBox;
  const auto box = graspkit::depth_gradient_normals(depth, o);
  // Object pixel at the left silhouette (u = 13): inward = +u.
  ASSERT_EQ(coherent.valid(10, 13), 1);
  EXPECT_NEAR(coherent.normal_u(10, 13), 1.0f, 1e-6f);
  ASSERT_EQ(coherent.valid(10, 16), 1);
  EXPECT_NEAR(coherent.normal_u(10, 16), -1.0f, 1e-6f);
  // Box: the centre column's window holds both edges with opposite gradients: G = 0.
  EXPECT_EQ(box.valid(10, 14) + box.valid(10, 15), 0);
}

#if defined(GRASPKIT_NORMALS_AVX2_DISPATCH)
// Pass 1's AVX2 row kernels (8 lanes, dispatched at run time, no FMA) give the same bits as the
// SSE2 ones (4 lanes) and as the per-pixel definition (depth_gradient_at(), finish_pixel()):
// rows with holes (0, NaN, ±inf, negative), the first / last row (a missing neighbour row), with
// and without the r = 0 finish, widths with vector tails. invalid_span() contains every missing
// column with both instruction sets.
TEST(ImageNormalsDispatch, Avx2RowKernelsAreBitIdenticalToSse2AndTheDefinition) {
  namespace gd = graspkit::detail;
  if (!gd::cpu_has_avx2()) GTEST_SKIP() << "CPU without AVX2";
  std::mt19937 rng{kSeed + 13};
  std::uniform_real_distribution<float> z(0.5f, 0.7f);
  std::uniform_int_distribution<int> coin(0, 24);
  const float inf = std::numeric_limits<float>::infinity();
  for (const int w : {10, 17, 45, 64}) {
    for (int trial = 0; trial < 20; ++trial) {
      graspkit::ImageX<float> depth(3, w);
      for (Eigen::Index i = 0; i < depth.size(); ++i) {
        const int c = coin(rng);
        depth.data()[i] = c == 0   ? 0.0f
                          : c == 1 ? std::numeric_limits<float>::quiet_NaN()
                          : c == 2 ? (trial % 2 ? inf : -inf)
                          : c == 3 ? -0.3f
                                   : z(rng);
      }
      const float* r0 = depth.data();
      const float* r1 = r0 + w;
      const float* r2 = r1 + w;
      Eigen::Index b_sse = 0, e_sse = 0, b_avx = 0, e_avx = 0;
      gd::invalid_span_lanes<gd::Sse2Float>(r1, w, b_sse, e_sse);
      gd::invalid_span_lanes_avx2<gd::Avx2Float>(r1, w, b_avx, e_avx);
      for (int u = 0; u < w; ++u) {
        if (gd::depth_ok(r1[u])) continue;
        EXPECT_TRUE(b_sse <= u && u < e_sse) << u;
        EXPECT_TRUE(b_avx <= u && u < e_avx) << u;
      }
      // top = false / bottom = false: the image is rows 1..2 / 0..1 (row 1 = the kernel's row).
      for (const auto& tb : {std::array<bool, 2>{true, true}, std::array<bool, 2>{false, true},
                             std::array<bool, 2>{true, false}}) {
        const bool top = tb[0], bottom = tb[1];
        const graspkit::ImageX<float> image = depth.middleRows(top ? 0 : 1, top && bottom ? 3 : 2);
        const gd::DepthRef<float> ref(image);
        const Eigen::Index row = top ? 1 : 0;
        for (const bool finish : {false, true}) {
          const float ming = trial % 3 == 0 ? 2e-3f : 0.0f;
          std::array<std::vector<float>, 4> a, b;
          for (auto* x : {&a, &b})
            for (auto& buffer : *x) buffer.assign(static_cast<std::size_t>(w), -1.0f);
          std::vector<std::uint8_t> va(static_cast<std::size_t>(w), 7), vb = va;
          // The span [0, w): every chunk is tested (the kernels' contract for rows with holes).
          if (finish) {
            gd::sobel_row_lanes<true, gd::Sse2Float>(r0, r1, r2, top, bottom, w, 0, w, ming,
                                                     a[0].data(), a[1].data(), a[2].data(),
                                                     a[3].data(), va.data());
            gd::sobel_row_lanes_avx2<true, gd::Avx2Float>(r0, r1, r2, top, bottom, w, 0, w, ming,
                                                          b[0].data(), b[1].data(), b[2].data(),
                                                          b[3].data(), vb.data());
          } else {
            gd::sobel_row_lanes<false, gd::Sse2Float>(r0, r1, r2, top, bottom, w, 0, w, ming,
                                                      a[0].data(), a[1].data(), a[2].data(),
                                                      a[3].data(), va.data());
            gd::sobel_row_lanes_avx2<false, gd::Avx2Float>(r0, r1, r2, top, bottom, w, 0, w, ming,
                                                           b[0].data(), b[1].data(), b[2].data(),
                                                           b[3].data(), vb.data());
          }
          for (int k = 0; k < 4; ++k) {
            EXPECT_EQ(std::memcmp(a[k].data(), b[k].data(), a[k].size() * sizeof(float)), 0)
                << "w " << w << " output " << k;
          }
          EXPECT_EQ(va, vb) << "w " << w;
          for (int u = 1; u + 1 < w; ++u) {
            float gu = 0, gv = 0;
            if (!gd::depth_gradient_at(ref, u, row, gu, gv)) gu = gv = 0;
            ASSERT_EQ(b[0][u], gu) << "w " << w << " u " << u << " top " << top << bottom;
            ASSERT_EQ(b[1][u], gv) << "w " << w << " u " << u << " top " << top << bottom;
            if (!finish) continue;
            float nu = 0, nv = 0;
            std::uint8_t valid = 0;
            gd::finish_pixel(image(row, u), gu, gv, gu, gv, ming, nu, nv, valid);
            ASSERT_EQ(b[2][u], nu) << u;
            ASSERT_EQ(b[3][u], nv) << u;
            ASSERT_EQ(vb[u], valid) << u;
          }
        }
      }
    }
  }
}
#endif

// Bitwise equality (distinguishes +0 from −0 and compares NaN payloads).
template <typename T>
bool same_bits(const T& a, const T& b) {
  return std::memcmp(&a, &b, sizeof(T)) == 0;
}

// One hole (0, NaN, ±inf, a negative depth, −0) at every pixel of small images, through the
// public map, r = 0 and 1: every output equals the per-pixel definition bit for bit
// (depth_gradient_at() for the gradients; at r = 0 finish_pixel() on them, at r = 1 the local
// gradient_normal_at()). The widths put W − 2 below, at and between 1 and 2 vector lengths for
// L = 2, 4 and 8, so a hole at a chunk or span boundary, in column 0 / W − 1 and in the first /
// last row exercises the missing-range skip (rows whose span misses a chunk take the fast path)
// and the three-row span union. Not under the AVX2-dispatch macro: on any CPU it checks the
// kernels the build selects (AVX2 or SSE2 float, SSE2 double, or the scalar rows).
TYPED_TEST(ImageNormals, SingleHoleAtEveryPixelMatchesTheDefinitionBitForBit) {
  using S = TypeParam;
  namespace gd = graspkit::detail;
  const S holes[] = {S(0),
                     std::numeric_limits<S>::quiet_NaN(),
                     std::numeric_limits<S>::infinity(),
                     -std::numeric_limits<S>::infinity(),
                     S(-0.5),
                     -S(0)};
  std::mt19937 rng{kSeed + 29};
  std::uniform_real_distribution<double> z(0.5, 0.7);
  long images = 0;
  for (const int w : {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 17, 18, 19, 33}) {
    for (int h = 1; h <= 4; ++h) {
      // hole = −1: no hole (every chunk takes the fast path).
      for (int hole = -1; hole < w * h; ++hole) {
        for (int k = 0; k < (hole < 0 ? 1 : 6); ++k) {
          graspkit::ImageX<S> depth(h, w);
          for (Eigen::Index i = 0; i < depth.size(); ++i) depth.data()[i] = static_cast<S>(z(rng));
          if (hole >= 0) depth.data()[hole] = holes[k];
          const gd::DepthRef<S> ref(depth);
          for (const int r : {0, 1}) {
            graspkit::NormalOptions<S> o;
            o.smoothing_radius = r;
            o.min_gradient = S(0);
            const auto g = graspkit::depth_gradient_normals(depth, o);
            ++images;
            for (int v = 0; v < h; ++v) {
              for (int u = 0; u < w; ++u) {
                S gu = 0, gv = 0;
                if (!gd::depth_gradient_at(ref, u, v, gu, gv)) gu = gv = 0;
                S nu = 0, nv = 0;
                std::uint8_t valid = 0;
                if (r == 0) {
                  gd::finish_pixel(depth(v, u), gu, gv, gu, gv, S(0), nu, nv, valid);
                } else {
                  valid = gd::gradient_normal_at(ref, u, v, r, S(0), nu, nv) ? 1 : 0;
                  if (!valid) nu = nv = 0;
                }
                const bool ok = same_bits(g.gradient_u(v, u), gu) &&
                                same_bits(g.gradient_v(v, u), gv) &&
                                same_bits(g.normal_u(v, u), nu) &&
                                same_bits(g.normal_v(v, u), nv) && g.valid(v, u) == valid;
                ASSERT_TRUE(ok) << "w " << w << " h " << h << " hole " << hole << " value #" << k
                                << " r " << r << " at (u, v) = (" << u << ", " << v << "): map g ("
                                << g.gradient_u(v, u) << ", " << g.gradient_v(v, u) << ") n ("
                                << g.normal_u(v, u) << ", " << g.normal_v(v, u) << ") valid "
                                << int{g.valid(v, u)} << "; definition g (" << gu << ", " << gv
                                << ") n (" << nu << ", " << nv << ") valid " << int{valid};
              }
            }
          }
        }
      }
    }
  }
  // Per width: sum over h = 1..4 of (1 + 6 w h) images, times 2 radii; the widths sum to 178.
  EXPECT_EQ(images, 2 * (17 * 4 + 6 * 10 * 178));
}

TEST(ImageNormalsBadInput, ThrowsNamingTheValue) {
  graspkit::ImageX<double> empty(0, 0);
  graspkit::ImageX<double> depth = graspkit::ImageX<double>::Constant(4, 5, 0.5);
  expect_invalid([&] { (void)graspkit::depth_gradient_normals(empty); },
                 "graspkit::depth_gradient_normals: depth image must not be empty, got 0 x 0");
  graspkit::NormalOptions<double> o;
  o.relative_jump_threshold = 0;
  expect_invalid([&] { (void)graspkit::depth_gradient_normals(depth, o); },
                 "relative_jump_threshold must be finite and > 0, got 0");
  o.relative_jump_threshold = 0.01;
  o.min_gradient = -1;
  expect_invalid([&] { (void)graspkit::depth_gradient_normals(depth, o); },
                 "min_gradient must be finite and >= 0, got -1");
  o.min_gradient = 0;
  o.window = static_cast<graspkit::NormalWindow>(7);
  expect_invalid([&] { (void)graspkit::depth_gradient_normals(depth, o); },
                 "graspkit::depth_gradient_normals: window must be NormalWindow::kCoherent or "
                 "kBox, got 7");
  expect_invalid([&] { (void)graspkit::depth_edges(depth, std::nan("")); },
                 "graspkit::depth_edges: relative_jump_threshold must be finite and > 0, got nan");
  graspkit::CameraIntrinsics<double> k{100, 100, 2, 1.5, 5, 4};
  EXPECT_NO_THROW((void)graspkit::normal_map(k, depth));
  graspkit::CameraIntrinsics<double> bad = k;
  bad.fx = -1;
  expect_invalid([&] { (void)graspkit::normal_map(bad, depth); },
                 "graspkit::normal_map: focal length fx must be finite and > 0, got -1");
  bad = k;
  bad.width = 6;
  expect_invalid([&] { (void)graspkit::normal_map(bad, depth); },
                 "graspkit::normal_map: depth image is 4 x 5 (rows x cols), expected 4 x 6");
  depth(2, 3) = -0.1;
  expect_invalid(
      [&] { (void)graspkit::normal_map(k, depth); },
      "depth must be > 0, finite, 0 or NaN (missing), got -0.10000000000000001 at (u, v) "
      "= (3, 2)");
}

}  // namespace
