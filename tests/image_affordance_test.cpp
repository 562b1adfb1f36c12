#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "graspkit/image/affordance.hpp"
#include "graspkit/mechanics/contact_wrenches.hpp"
#include "graspkit/quality/ferrari_canny.hpp"
#include "support/expect_invalid.hpp"
#include "support/synthetic_scenes.hpp"

namespace {

using graspkit::GraspStatus;
namespace syn = graspkit::synthetic;
constexpr unsigned kSeed = 777;
constexpr double kPi = 3.14159265358979323846;
using Maps = std::vector<graspkit::ImageX<double>>;

using graspkit::test::expect_invalid;

Maps empty_maps(int w, int h) {
  Maps m(16, graspkit::ImageX<double>::Zero(h, 3 * w));
  for (auto& x : m) {
    for (int v = 0; v < h; ++v) {
      for (int u = 0; u < w; ++u) x(v, 3 * u + 2) = 1;
    }
  }
  return m;
}

void set_pixel(Maps& m, int bin, int u, int v, double neg, double pos) {
  m[bin](v, 3 * u) = neg;
  m[bin](v, 3 * u + 1) = pos;
  m[bin](v, 3 * u + 2) = 1 - neg - pos;
}

// Rotated-frame pixel of an original pixel for bin k, written out independently of rotation.hpp:
// p_rot = c + R(−θ)(p − c), c = ((W−1)/2, (H−1)/2).
Eigen::Vector2d to_rotated(const Eigen::Vector2d& p, int bin, int w, int h) {
  const double t = bin * kPi / 8, c = std::cos(t), s = std::sin(t);
  const Eigen::Vector2d ctr(0.5 * (w - 1), 0.5 * (h - 1));
  const Eigen::Vector2d d = p - ctr;
  return ctr + Eigen::Vector2d(c * d.x() + s * d.y(), -s * d.x() + c * d.y());
}

TEST(CandidatesFromMaps, MapsBackFromEachRotatedFrame) {
  const int w = 41, h = 31;  // odd sizes: quarter turns map pixel centres to pixel centres
  for (int bin = 0; bin < 16; ++bin) {
    Maps m = empty_maps(w, h);
    // An original pixel whose rotated position is a pixel centre for quarter turns; for the other
    // bins pick the rotated pixel and compute its original position.
    const Eigen::Vector2i pr(22, 13);
    set_pixel(m, bin, pr.x(), pr.y(), 0.1, 0.8);
    const auto c = graspkit::candidates_from_maps(m);
    ASSERT_EQ(c.size(), 1u) << bin;
    EXPECT_NEAR(c[0].theta, bin * kPi / 8, 1e-12);
    EXPECT_EQ(c[0].score, 0.8);
    const Eigen::Vector2d back = to_rotated(Eigen::Vector2d(c[0].u, c[0].v), bin, w, h);
    EXPECT_NEAR(back.x(), pr.x(), 1e-9) << bin;
    EXPECT_NEAR(back.y(), pr.y(), 1e-9) << bin;
  }
  // Bin 4 (θ = π/2) on an odd square-ish frame: an exact pixel permutation.
  Maps m = empty_maps(w, h);
  set_pixel(m, 4, 20, 15, 0, 1);  // the rotation centre maps to itself
  const auto c = graspkit::candidates_from_maps(m);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].u, 20.0);
  EXPECT_EQ(c[0].v, 15.0);
}

TEST(CandidatesFromMaps, PaddingIsSkipped) {
  const int w = 60, h = 20;
  Maps m = empty_maps(w, h);
  // In bin 4 (a quarter turn of a wide image) the rotated pixel (0, 0) comes from outside.
  set_pixel(m, 4, 0, 0, 0, 0.9);
  set_pixel(m, 0, 5, 5, 0, 0.5);
  const auto c = graspkit::candidates_from_maps(m);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].score, 0.5);
}

TEST(CandidatesFromMaps, NonMaximumSuppressionAndScores) {
  const int w = 50, h = 40;
  Maps m = empty_maps(w, h);
  // Place each grasp by its ORIGINAL pixel: map k holds it at its rotated position.
  auto put = [&](int bin, double u, double v, double neg, double pos) {
    const Eigen::Vector2d r = to_rotated(Eigen::Vector2d(u, v), bin, w, h);
    set_pixel(m, bin, static_cast<int>(std::lround(r.x())), static_cast<int>(std::lround(r.y())),
              neg, pos);
  };
  put(0, 10, 10, 0.05, 0.9);
  put(0, 14, 10, 0.05, 0.8);   // 4 px away, same bin: suppressed
  put(8, 10, 10, 0.05, 0.7);   // bin 8 = the same grasp at the same place: suppressed
  put(1, 11, 10, 0.05, 0.65);  // neighbouring bin (π/8), ~1 px away: suppressed by default
  put(4, 25, 15, 0.0, 0.6);    // 16 px away: kept
  put(0, 40, 30, 0.5, 0.55);   // far away: kept
  graspkit::CandidateOptions<double> o;
  auto c = graspkit::candidates_from_maps(m, o);
  ASSERT_EQ(c.size(), 3u);
  EXPECT_EQ(c[0].score, 0.9);
  EXPECT_EQ(c[1].score, 0.6);
  EXPECT_EQ(c[2].score, 0.55);
  o.nms_angle = 0.1;  // neighbouring bins no longer suppressed
  c = graspkit::candidates_from_maps(m, o);
  ASSERT_EQ(c.size(), 4u);
  EXPECT_EQ(c[1].score, 0.65);
  o.nms_radius = 0;  // only identical positions and angles
  c = graspkit::candidates_from_maps(m, o);
  EXPECT_EQ(c.size(), 5u);  // bin 8 at the same pixel is the same grasp
  o.max_candidates = 2;
  EXPECT_EQ(graspkit::candidates_from_maps(m, o).size(), 2u);
  // Ratio score: 0.55 / (0.5 + ε) ≈ 1.1 < 0.6 / ε: order by p_pos / p_neg.
  graspkit::CandidateOptions<double> r;
  r.score = graspkit::CandidateScore::kRatio;
  r.ratio_epsilon = 1e-3;
  c = graspkit::candidates_from_maps(m, r);
  ASSERT_EQ(c.size(), 3u);
  EXPECT_NEAR(c[0].score, 0.6 / 1e-3, 1e-9);
  EXPECT_NEAR(c[1].score, 0.9 / (0.05 + 1e-3), 1e-9);
  EXPECT_NEAR(c[2].score, 0.55 / (0.5 + 1e-3), 1e-9);
  // Ties: the lower bin first.
  Maps t = empty_maps(w, h);
  set_pixel(t, 3, 10, 10, 0, 0.5);
  set_pixel(t, 2, 30, 30, 0, 0.5);
  c = graspkit::candidates_from_maps(t);
  ASSERT_EQ(c.size(), 2u);
  EXPECT_NEAR(c[0].theta, 2 * kPi / 8, 1e-12);
}

// Property test on random maps: sorted, pairwise non-suppressing, and every pixel that passes
// the threshold but was not returned is suppressed by a returned candidate of higher or equal
// score (unless the top-k limit was hit).
TEST(CandidatesFromMaps, RandomMapsSatisfyNmsProperties) {
  std::mt19937 rng{kSeed};
  std::uniform_real_distribution<double> p(0, 1);
  const int w = 24, h = 18;
  Maps m(16, graspkit::ImageX<double>(h, 3 * w));
  for (auto& x : m) {
    for (int v = 0; v < h; ++v) {
      for (int u = 0; u < w; ++u) {
        const double a = p(rng), b = p(rng) * (1 - a);
        x(v, 3 * u) = b;
        x(v, 3 * u + 1) = a;
        x(v, 3 * u + 2) = 1 - a - b;
      }
    }
  }
  graspkit::CandidateOptions<double> o;
  o.max_candidates = 1000;
  o.min_score = 0.9;
  o.nms_radius = 3;
  const auto c = graspkit::candidates_from_maps(m, o);
  ASSERT_GT(c.size(), 5u);
  auto suppresses = [&](const graspkit::GraspCandidate<double>& a, double u, double v, double t) {
    return std::hypot(a.u - u, a.v - v) <= o.nms_radius &&
           std::abs(std::remainder(a.theta - t, kPi)) <= o.nms_angle + 1e-9;
  };
  for (std::size_t i = 0; i < c.size(); ++i) {
    if (i > 0) {
      EXPECT_GE(c[i - 1].score, c[i].score);
    }
    for (std::size_t j = 0; j < i; ++j) {
      EXPECT_FALSE(suppresses(c[j], c[i].u, c[i].v, c[i].theta));
    }
  }
  int checked = 0;
  for (int k = 0; k < 16; ++k) {
    const double t = k * kPi / 8, cs = std::cos(t), sn = std::sin(t);
    for (int v = 0; v < h; ++v) {
      for (int u = 0; u < w; ++u) {
        const double s = m[k](v, 3 * u + 1);
        if (!(s > o.min_score)) continue;
        const double du = u - 0.5 * (w - 1), dv = v - 0.5 * (h - 1);
        const double ou = 0.5 * (w - 1) + cs * du - sn * dv, ov = 0.5 * (h - 1) + sn * du + cs * dv;
        if (!(ou >= -0.5 && ou < w - 0.5 && ov >= -0.5 && ov < h - 0.5)) continue;
        bool returned = false, covered = false;
        for (const auto& a : c) {
          if (std::abs(a.u - ou) < 1e-9 && std::abs(a.v - ov) < 1e-9 &&
              std::abs(a.theta - t) < 1e-12) {
            returned = true;
          }
          if (a.score >= s && suppresses(a, ou, ov, t)) covered = true;
        }
        EXPECT_TRUE(returned || covered) << k << " " << u << " " << v;
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, static_cast<int>(c.size()));
}

TEST(CandidatesFromMaps, BadInputs) {
  Maps m = empty_maps(8, 6);
  Maps fifteen(m.begin(), m.end() - 1);
  expect_invalid(
      [&] { (void)graspkit::candidates_from_maps(fifteen); },
      "graspkit::candidates_from_maps: expected 16 maps (one per orientation bin), got 15");
  Maps odd = m;
  odd[5] = graspkit::ImageX<double>::Zero(6, 21);
  expect_invalid([&] { (void)graspkit::candidates_from_maps(odd); },
                 "map 5 is 6 x 21, expected 6 x 24 like map 0");
  Maps not3(16, graspkit::ImageX<double>::Zero(6, 20));
  expect_invalid([&] { (void)graspkit::candidates_from_maps(not3); },
                 "maps must be H x 3W (3 interleaved channels), got 20 columns");
  Maps empty(16, graspkit::ImageX<double>(0, 0));
  expect_invalid([&] { (void)graspkit::candidates_from_maps(empty); }, "map 0 must not be empty");
  Maps nan = m;
  nan[7](2, 3 * 4 + 1) = std::nan("");
  expect_invalid([&] { (void)graspkit::candidates_from_maps(nan); },
                 "map 7 has a non-finite positive entry nan at (u, v) = (4, 2)");
  Maps neg = m;
  neg[3](1, 3 * 2) = -0.5;
  graspkit::CandidateOptions<double> r;
  r.score = graspkit::CandidateScore::kRatio;
  expect_invalid(
      [&] { (void)graspkit::candidates_from_maps(neg, r); },
      "map 3 has a negative-class entry that is not finite >= 0: -0.5 at (u, v) = (2, 1)");
  graspkit::CandidateOptions<double> o;
  o.max_candidates = 0;
  expect_invalid([&] { (void)graspkit::candidates_from_maps(m, o); },
                 "max_candidates must be >= 1, got 0");
  o = {};
  o.ratio_epsilon = 0;
  expect_invalid([&] { (void)graspkit::candidates_from_maps(m, o); },
                 "ratio_epsilon must be finite and > 0, got 0");
  o = {};
  o.nms_angle = 2;
  expect_invalid([&] { (void)graspkit::candidates_from_maps(m, o); },
                 "nms_angle must be in [0, pi/2] radians, got 2");
  o = {};
  o.nms_radius = -1;
  expect_invalid([&] { (void)graspkit::candidates_from_maps(m, o); },
                 "nms_radius must be finite and >= 0, got -1");
}

// ---- analytic affordance ---------------------------------------------------------------

struct SmallScene {
  syn::Camera cam;
  syn::Scene scene;
  graspkit::ImageX<double> depth;
  graspkit::CameraIntrinsics<double> k;
};

SmallScene small_box_scene(double yaw) {
  SmallScene s;
  s.cam = syn::centred_camera(121, 101, 400);  // principal point (60, 50)
  s.scene.table_depth = 0.5;
  s.scene.boxes.push_back({Eigen::Vector2d(0.002, 0.001), yaw, Eigen::Vector2d(0.015, 0.03), 0.04});
  s.depth = syn::render_depth<double>(s.scene, s.cam);
  s.k = syn::intrinsics_of<double>(s.cam);
  return s;
}

TEST(AnalyticAffordance, MapsAgreeWithTheAntipodalTestAndAreProbabilities) {
  const SmallScene s = small_box_scene(0.0);
  graspkit::AnalyticAffordanceOptions<double> o;
  o.antipodal.background_depth = 0.5;
  const auto a = graspkit::analytic_affordance(s.k, s.depth, {}, o);
  ASSERT_EQ(a.maps.size(), 16u);
  ASSERT_EQ(a.status.size(), 16u);
  EXPECT_TRUE(a.epsilon.empty());
  std::mt19937 rng{kSeed};
  std::uniform_int_distribution<int> du(0, s.cam.width - 1), dv(0, s.cam.height - 1);
  for (int k = 0; k < 16; ++k) {
    const auto& m = a.maps[k];
    for (int v = 0; v < s.cam.height; ++v) {
      for (int u = 0; u < s.cam.width; ++u) {
        const double n = m(v, 3 * u), p = m(v, 3 * u + 1), b = m(v, 3 * u + 2);
        ASSERT_NEAR(n + p + b, 1.0, 1e-12);
        ASSERT_TRUE(n >= 0 && p >= 0 && b >= 0);
      }
    }
    for (int i = 0; i < 40; ++i) {
      const int u = du(rng), v = dv(rng);
      const Eigen::Vector2d p = graspkit::rotated_to_original(Eigen::Vector2d(u, v), k * kPi / 8,
                                                              s.cam.width, s.cam.height);
      const auto g =
          graspkit::evaluate_grasp(s.k, s.depth, {p.x(), p.y(), k * kPi / 8, 0.0}, {}, o.antipodal);
      EXPECT_EQ(a.status[k](v, u), static_cast<std::uint8_t>(g.status));
      // Accepted: the friction-cone margin; rejected: 0.
      const double cmu = 1 / std::sqrt(1 + 0.25);
      const double margin = (std::min(g.cone_cosines[0], g.cone_cosines[1]) - cmu) / (1 - cmu);
      EXPECT_NEAR(m(v, 3 * u + 1), g.status == GraspStatus::kAccepted ? margin : 0.0, 1e-12);
    }
  }
  // At the box centre: bins 0 and 8 (across the 3 cm faces) accepted, bin 4 (across the 6 cm
  // faces, 6 cm < 8.5 cm) accepted, bin 2 (45°, corners) rejected.
  const Eigen::Vector2d c = syn::project(s.cam, Eigen::Vector3d(0.002, 0.001, 0.46));
  const int cu = static_cast<int>(std::round(c.x())), cv = static_cast<int>(std::round(c.y()));
  for (const int k : {0, 4, 8}) {
    const Eigen::Vector2d r = to_rotated(Eigen::Vector2d(cu, cv), k, s.cam.width, s.cam.height);
    const int ru = static_cast<int>(std::round(r.x())), rv = static_cast<int>(std::round(r.y()));
    EXPECT_NEAR(a.maps[k](rv, 3 * ru + 1), 1.0, 1e-9) << k;  // normals on the axis: margin 1
  }
  // Table pixels are background in every bin.
  for (int k = 0; k < 16; ++k) EXPECT_EQ(a.maps[k](2, 3 * 2 + 2), 1.0);
  // Deterministic.
  const auto again = graspkit::analytic_affordance(s.k, s.depth, {}, o);
  for (int k = 0; k < 16; ++k) EXPECT_EQ(again.maps[k], a.maps[k]);
}

TEST(AnalyticAffordance, StrideCopiesTheEvaluatedPixel) {
  const SmallScene s = small_box_scene(0.4);
  graspkit::AnalyticAffordanceOptions<double> o;
  o.antipodal.background_depth = 0.5;
  const auto full = graspkit::analytic_affordance(s.k, s.depth, {}, o);
  o.stride = 3;
  const auto coarse = graspkit::analytic_affordance(s.k, s.depth, {}, o);
  for (int k = 0; k < 16; ++k) {
    for (int v = 0; v < s.cam.height; ++v) {
      for (int u = 0; u < s.cam.width; ++u) {
        const int u0 = u - u % 3, v0 = v - v % 3;
        ASSERT_EQ(coarse.maps[k](v, 3 * u + 1), full.maps[k](v0, 3 * u0 + 1));
        ASSERT_EQ(coarse.status[k](v, u), full.status[k](v0, u0));
      }
    }
  }
}

// ε of the map equals Ferrari–Canny of the analytic two-contact grasp across the box faces.
TEST(AnalyticAffordance, FerrariCannyEpsilonMatchesTheAnalyticGrasp) {
  const SmallScene s = small_box_scene(0.0);
  graspkit::AnalyticAffordanceOptions<double> o;
  o.antipodal.background_depth = 0.5;
  o.score = graspkit::AffordanceScore::kFerrariCanny;
  o.stride = 2;
  const graspkit::GripperModel<double> grip;
  const auto a = graspkit::analytic_affordance(s.k, s.depth, grip, o);
  ASSERT_EQ(a.epsilon.size(), 16u);
  EXPECT_GT(a.max_epsilon, 0);
  double max_pos = 0;
  for (int k = 0; k < 16; ++k) {
    for (int v = 0; v < s.cam.height; ++v) {
      for (int u = 0; u < s.cam.width; ++u) max_pos = std::max(max_pos, a.maps[k](v, 3 * u + 1));
    }
  }
  EXPECT_NEAR(max_pos, 1.0, 1e-12);
  // Analytic grasp through the box centre along u: contacts (x0 ∓ a, y0, top), normals ±x.
  const double x0 = 0.002, y0 = 0.001, top = 0.46, half = 0.015;
  Eigen::Matrix<double, 3, 2> p, n;
  p.col(0) = Eigen::Vector3d(x0 - half, y0, top);
  p.col(1) = Eigen::Vector3d(x0 + half, y0, top);
  n.col(0) = Eigen::Vector3d(1, 0, 0);
  n.col(1) = Eigen::Vector3d(-1, 0, 0);
  graspkit::ContactModel<double> model;
  model.type = graspkit::ContactType::kSoftFinger;
  model.friction = 0.5;
  model.torsional_coefficient = 2.0 / 3.0 * 0.5 * grip.finger_width / 2;
  graspkit::TorqueOptions<double> torque;
  torque.reference_point = Eigen::Vector3d(x0, y0, top);
  torque.torque_scale = grip.max_opening / 2;
  const double expect =
      graspkit::ferrari_canny(graspkit::contact_wrenches(p, n, model, torque)).epsilon;
  ASSERT_GT(expect, 0);
  // The box centre pixel in bin 0 (identity frame), on the stride grid.
  const Eigen::Vector2d c = syn::project(s.cam, Eigen::Vector3d(x0, y0, top));
  const int cu = 2 * static_cast<int>(std::round(c.x() / 2));
  const int cv = 2 * static_cast<int>(std::round(c.y() / 2));
  EXPECT_NEAR(a.epsilon[0](cv, cu), expect, 0.05 * expect);
  EXPECT_EQ(a.status[0](cv, cu), static_cast<std::uint8_t>(GraspStatus::kAccepted));
}

// The whole chain without a network: analytic maps → candidates (NMS) → refinement → grasp.
TEST(AnalyticAffordance, ExecutionChainFindsTheAntipodalGrasp) {
  const double yaw = 0.3;
  const SmallScene s = small_box_scene(yaw);
  graspkit::AnalyticAffordanceOptions<double> o;
  o.antipodal.background_depth = 0.5;
  const auto a = graspkit::analytic_affordance(s.k, s.depth, {}, o);
  graspkit::CandidateOptions<double> co;
  co.max_candidates = 20;
  co.nms_radius = 3;
  const auto cands = graspkit::candidates_from_maps(a.maps, co);
  ASSERT_FALSE(cands.empty());
  const auto res = graspkit::refine_grasps(s.k, s.depth, cands, {}, o.antipodal);
  ASSERT_EQ(res.selection, graspkit::GraspSelection::kAccepted);
  const auto& g = res.best;
  EXPECT_EQ(g.status, GraspStatus::kAccepted);
  // Across the 3 cm faces (axis = yaw) or the 6 cm faces (axis = yaw + π/2).
  const double e0 = std::abs(std::remainder(g.theta - yaw, kPi));
  const double e1 = std::abs(std::remainder(g.theta - yaw - kPi / 2, kPi));
  EXPECT_LT(std::min(e0, e1), 4 * kPi / 180);
  EXPECT_NEAR(g.width_m, e0 < e1 ? 0.03 : 0.06, 2.5e-3);
}

TEST(AnalyticAffordance, BadInputs) {
  const SmallScene s = small_box_scene(0.0);
  graspkit::AnalyticAffordanceOptions<double> o;
  o.stride = 0;
  expect_invalid([&] { (void)graspkit::analytic_affordance(s.k, s.depth, {}, o); },
                 "graspkit::analytic_affordance: stride must be >= 1, got 0");
  o = {};
  o.num_edges = 2;
  expect_invalid([&] { (void)graspkit::analytic_affordance(s.k, s.depth, {}, o); },
                 "num_edges must be >= 3, got 2");
  o = {};
  o.torque_length = -1.0;
  expect_invalid([&] { (void)graspkit::analytic_affordance(s.k, s.depth, {}, o); },
                 "torque_length must be finite and > 0, got -1");
  o = {};
  o.antipodal.friction = -1;
  expect_invalid([&] { (void)graspkit::analytic_affordance(s.k, s.depth, {}, o); },
                 "graspkit::analytic_affordance: friction mu must be finite and >= 0, got -1");
  graspkit::ImageX<double> wrong(10, 10);
  wrong.setConstant(0.5);
  expect_invalid([&] { (void)graspkit::analytic_affordance(s.k, wrong, {}, {}); },
                 "depth image is 10 x 10 (rows x cols), expected 101 x 121");
}

}  // namespace
