#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "graspkit/image/antipodal.hpp"
#include "support/expect_invalid.hpp"
#include "support/synthetic_scenes.hpp"

namespace {

using graspkit::GraspStatus;
namespace syn = graspkit::synthetic;
constexpr unsigned kSeed = 424242;
constexpr double kPi = 3.14159265358979323846;

using graspkit::test::expect_invalid;

template <typename Scalar>
class Antipodal : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(Antipodal, Scalars);

// A box centred under the camera, grasped across its faces along u and along v, at three
// camera heights: contacts within 1 px of the projected top edges, widths within 1 mm.
TYPED_TEST(Antipodal, BoxAcrossFacesHasAnalyticContactsAndWidth) {
  using S = TypeParam;
  for (const double table : {0.45, 0.6, 0.8}) {
    const syn::Camera cam = syn::camera_for(table);
    syn::Scene scene;
    scene.table_depth = table;
    const double a = 0.021, b = 0.0315, height = 0.04;
    scene.boxes.push_back({Eigen::Vector2d(0.001, -0.002), 0.0, Eigen::Vector2d(a, b), height});
    const auto depth = syn::render_depth<S>(scene, cam);
    const auto k = syn::intrinsics_of<S>(cam);
    const double top = table - height;
    const Eigen::Vector2d centre_px = syn::project(cam, Eigen::Vector3d(0.001, -0.002, top));
    graspkit::AntipodalOptions<S> opt;
    opt.background_depth = static_cast<S>(table);
    for (const int axis : {0, 1}) {
      graspkit::GraspCandidate<S> c{static_cast<S>(std::round(centre_px.x())),
                                    static_cast<S>(std::round(centre_px.y())),
                                    static_cast<S>(axis * kPi / 2), S(1)};
      const auto g = graspkit::evaluate_grasp(k, depth, c, {}, opt);
      ASSERT_EQ(g.status, GraspStatus::kAccepted) << table << " axis " << axis;
      const double half = axis == 0 ? a : b;
      for (int i = 0; i < 2; ++i) {
        Eigen::Vector3d edge(0.001, -0.002, top);
        edge[axis] += (i == 0 ? -half : half);
        const Eigen::Vector2d expect = syn::project(cam, edge);
        EXPECT_NEAR(g.contacts_px[i][axis], expect[axis], 1.0) << table << " axis " << axis;
        EXPECT_NEAR(g.contacts[i].z(), top, 1e-6);
        EXPECT_NEAR(g.cone_cosines[i], 1.0, 1e-6);
      }
      EXPECT_NEAR(g.width_m, 2 * half, 1e-3) << table << " axis " << axis;
      EXPECT_NEAR(g.closing_depth, top, 1e-6);
      EXPECT_NEAR(std::abs(g.axis_3d[axis]), 1.0, 1e-6);
      EXPECT_NEAR(g.centre_3d.x(), 0.001, 1e-3);
      EXPECT_NEAR(g.centre_3d.y(), -0.002, 1e-3);
    }
  }
}

// Friction-cone verdicts equal the analytic answer: a long box grasped through its centre at
// angle phi to its short axis meets the long faces with the normal phi off the axis, accepted iff
// phi <= atan(mu). The box is yawed, so the silhouette normals come from staircase edges.
TYPED_TEST(Antipodal, FrictionConeVerdictMatchesAnalyticAngle) {
  using S = TypeParam;
  const syn::Camera cam = syn::camera_for(0.6);
  for (const double yaw : {0.0, 0.35}) {
    syn::Scene scene;
    scene.table_depth = 0.6;
    scene.boxes.push_back({Eigen::Vector2d(0, 0), yaw, Eigen::Vector2d(0.015, 0.07), 0.05});
    const auto depth = syn::render_depth<S>(scene, cam);
    const auto k = syn::intrinsics_of<S>(cam);
    const auto map = graspkit::depth_gradient_normals(depth);
    graspkit::AntipodalOptions<S> opt;
    opt.background_depth = S(0.6);
    int checked = 0;
    for (const double phi_deg : {0.0, 10.0, 18.0, 35.0, 45.0, 55.0}) {
      for (const double mu : {0.2, 0.5, 1.2}) {
        const double phi = phi_deg * kPi / 180;
        const double margin = std::abs(phi - std::atan(mu));
        if (margin < 5 * kPi / 180) continue;  // staircase normals are a few degrees off
        opt.friction = static_cast<S>(mu);
        graspkit::GraspCandidate<S> c{S(319.5), S(239.5), static_cast<S>(yaw + phi), S(1)};
        const auto g = graspkit::evaluate_grasp(k, depth, c, {}, opt);
        ASSERT_TRUE(g.contacts_found) << phi_deg << " " << mu;
        const bool analytic = phi <= std::atan(mu);
        EXPECT_EQ(g.status == GraspStatus::kAccepted, analytic)
            << "yaw " << yaw << " phi " << phi_deg << " mu " << mu;
        EXPECT_EQ(g.status == GraspStatus::kOutsideFrictionCone, !analytic);
        // The contact normals are the gradient-normal map's at the contact pixels (bit-equal).
        for (int i = 0; i < 2; ++i) {
          const Eigen::Vector2i px = g.contact_pixels[i];
          ASSERT_EQ(map.valid(px.y(), px.x()), 1);
          EXPECT_EQ(g.normals_px[i].x(), map.normal_u(px.y(), px.x()));
          EXPECT_EQ(g.normals_px[i].y(), map.normal_v(px.y(), px.x()));
          EXPECT_LE((g.contacts_px[i] - px.template cast<S>()).template lpNorm<Eigen::Infinity>(),
                    S(0.5) + S(1e-4));
        }
        // The width along the slanted axis is the chord 2 a / cos(phi).
        EXPECT_NEAR(g.width_m, 2 * 0.015 / std::cos(phi), 1.5e-3);
        ++checked;
      }
    }
    EXPECT_GE(checked, 14);
  }
}

// A standing cylinder: any chord through the centre is antipodal; a chord at offset delta from
// the centre meets normals asin(delta / r) off the axis.
TYPED_TEST(Antipodal, CylinderChords) {
  using S = TypeParam;
  const syn::Camera cam = syn::camera_for(0.55);
  syn::Scene scene;
  scene.table_depth = 0.55;
  const double r = 0.03, height = 0.06, top = 0.55 - height;
  scene.cylinders.push_back({Eigen::Vector2d(0, 0), r, height});
  const auto depth = syn::render_depth<S>(scene, cam);
  const auto k = syn::intrinsics_of<S>(cam);
  graspkit::AntipodalOptions<S> opt;
  opt.background_depth = S(0.55);
  opt.friction = S(0.3);
  for (int bin = 0; bin < 16; ++bin) {
    const double theta = bin * kPi / 8;
    const auto g = graspkit::evaluate_grasp(
        k, depth, graspkit::GraspCandidate<S>{S(319.5), S(239.5), static_cast<S>(theta), S(0)}, {},
        opt);
    EXPECT_EQ(g.status, GraspStatus::kAccepted) << bin;
    EXPECT_NEAR(g.width_m, 2 * r, 1e-3) << bin;
    EXPECT_NEAR(g.theta, std::fmod(theta, kPi), 1e-6);
  }
  opt.friction = S(0.5);  // 26.6 degrees
  for (const double delta : {0.004, 0.008, 0.02, 0.024}) {
    const double off = std::asin(delta / r);
    for (const double theta : {0.0, 0.7}) {
      // Centre displaced by delta perpendicular to the axis (pixel = metric / 0.8 mm * z ratio).
      const double px = delta * cam.fx / top;
      graspkit::GraspCandidate<S> c{static_cast<S>(319.5 - px * std::sin(theta)),
                                    static_cast<S>(239.5 + px * std::cos(theta)),
                                    static_cast<S>(theta), S(0)};
      const auto g = graspkit::evaluate_grasp(k, depth, c, {}, opt);
      ASSERT_TRUE(g.contacts_found);
      EXPECT_EQ(g.status == GraspStatus::kAccepted, off <= std::atan(0.5)) << delta << " " << theta;
      EXPECT_NEAR(g.width_m, 2 * std::sqrt(r * r - delta * delta), 1.2e-3);
    }
  }
}

// A sphere's silhouette is its occluding contour: width 2 r sqrt(1 − r²/D²) at distance D. The
// contact pixel's depth lies up to a few mm in front of the contour (the surface is grazing
// there), which shortens the back-projected width by up to ~0.5 mm on top of the ±0.5 px
// quantisation: tolerance 1.5 mm.
TYPED_TEST(Antipodal, SphereOccludingContourWidth) {
  using S = TypeParam;
  const syn::Camera cam = syn::camera_for(0.5);
  syn::Scene scene;
  scene.table_depth = 0.5;
  const double r = 0.025, dist = 0.5 - r;
  scene.spheres.push_back({Eigen::Vector2d(0, 0), r});
  const auto depth = syn::render_depth<S>(scene, cam);
  graspkit::AntipodalOptions<S> opt;
  opt.background_depth = S(0.5);
  opt.friction = S(0.2);
  for (const double theta : {0.0, 0.4, 1.3, 2.9}) {
    const auto g = graspkit::evaluate_grasp(
        syn::intrinsics_of<S>(cam), depth,
        graspkit::GraspCandidate<S>{S(319.5), S(239.5), static_cast<S>(theta), S(0)}, {}, opt);
    EXPECT_EQ(g.status, GraspStatus::kAccepted);
    EXPECT_NEAR(g.width_m, 2 * r * std::sqrt(1 - r * r / (dist * dist)), 1.5e-3) << theta;
  }
}

// Refinement turns the axis to the contact normals, recentres, converges and is idempotent.
TYPED_TEST(Antipodal, RefinementFindsTheFaceNormalAndIsIdempotent) {
  using S = TypeParam;
  const syn::Camera cam = syn::camera_for(0.6);
  const auto k = syn::intrinsics_of<S>(cam);
  graspkit::AntipodalOptions<S> opt;
  opt.background_depth = S(0.6);
  opt.friction = S(0.5);
  for (const double yaw : {0.17, -0.3, 1.2}) {
    syn::Scene scene;
    scene.table_depth = 0.6;
    scene.boxes.push_back({Eigen::Vector2d(0.003, 0.002), yaw, Eigen::Vector2d(0.02, 0.05), 0.05});
    const auto depth = syn::render_depth<S>(scene, cam);
    // Start 45 degrees off the face normal: rejected before refinement.
    graspkit::GraspCandidate<S> c{S(322), S(242), static_cast<S>(yaw + kPi / 4), S(0.7)};
    EXPECT_EQ(graspkit::evaluate_grasp(k, depth, c, {}, opt).status,
              GraspStatus::kOutsideFrictionCone);
    const auto g = graspkit::refine_grasp(k, depth, c, {}, opt);
    ASSERT_EQ(g.status, GraspStatus::kAccepted) << yaw;
    EXPECT_TRUE(g.converged);
    EXPECT_GT(g.iterations, 0);
    const double err = std::remainder(static_cast<double>(g.theta) - yaw, kPi);
    EXPECT_LT(std::abs(err), 3 * kPi / 180) << yaw;
    EXPECT_NEAR(g.width_m, 0.04, 1.5e-3);
    // Idempotent: refining the result returns it unchanged.
    const graspkit::GraspCandidate<S> again{g.centre.x(), g.centre.y(), g.theta, g.score};
    const auto h = graspkit::refine_grasp(k, depth, again, {}, opt);
    EXPECT_EQ(h.iterations, 0);
    EXPECT_TRUE(h.converged);
    EXPECT_EQ(h.theta, g.theta);
    EXPECT_EQ(h.centre, g.centre);
    EXPECT_EQ(h.contacts_px[0], g.contacts_px[0]);
    EXPECT_EQ(h.contacts_px[1], g.contacts_px[1]);
    EXPECT_EQ(h.width_m, g.width_m);
  }
}

// NormalOptions::window = kBox reaches the contact normals: each contact's 2-D normal is the
// kBox map's normal at its contact pixel (bit for bit), and a wide box is still accepted.
TYPED_TEST(Antipodal, BoxWindowContactNormalsAreTheBoxMapNormals) {
  using S = TypeParam;
  const syn::Camera cam = syn::camera_for(0.6);
  const auto k = syn::intrinsics_of<S>(cam);
  syn::Scene scene;
  scene.table_depth = 0.6;
  scene.boxes.push_back({Eigen::Vector2d(0.003, 0.002), 0.4, Eigen::Vector2d(0.02, 0.05), 0.05});
  auto depth = syn::render_depth<S>(scene, cam);
  std::mt19937 rng{kSeed};
  syn::add_noise(depth, rng, 0.0005);
  graspkit::AntipodalOptions<S> opt;
  opt.background_depth = S(0.6);
  opt.normals.window = graspkit::NormalWindow::kBox;
  const auto map = graspkit::depth_gradient_normals(depth, opt.normals);
  const graspkit::GraspCandidate<S> c{S(322), S(242), S(0.4), S(1)};
  const auto g = graspkit::refine_grasp(k, depth, c, {}, opt);
  ASSERT_TRUE(g.contacts_found);
  EXPECT_EQ(g.status, GraspStatus::kAccepted);
  for (int i = 0; i < 2; ++i) {
    const int u = g.contact_pixels[i].x(), v = g.contact_pixels[i].y();
    ASSERT_EQ(map.valid(v, u), 1);
    EXPECT_EQ(g.normals_px[i].x(), map.normal_u(v, u));
    EXPECT_EQ(g.normals_px[i].y(), map.normal_v(v, u));
  }
}

TYPED_TEST(Antipodal, WidthLimitAndStatuses) {
  using S = TypeParam;
  const syn::Camera cam = syn::camera_for(0.6);
  const auto k = syn::intrinsics_of<S>(cam);
  syn::Scene scene;
  scene.table_depth = 0.6;
  // 8.0 cm fits the 8.5 cm gripper, 9.0 cm does not (the jaw would start on the box).
  scene.boxes.push_back({Eigen::Vector2d(0, 0), 0.0, Eigen::Vector2d(0.040, 0.045), 0.05});
  const auto depth = syn::render_depth<S>(scene, cam);
  graspkit::AntipodalOptions<S> opt;
  opt.background_depth = S(0.6);
  auto eval = [&](double u, double v, double theta, const graspkit::GripperModel<S>& grip = {}) {
    return graspkit::evaluate_grasp(
        k, depth,
        graspkit::GraspCandidate<S>{static_cast<S>(u), static_cast<S>(v), static_cast<S>(theta),
                                    S(0)},
        grip, opt);
  };
  EXPECT_EQ(eval(319.5, 239.5, 0).status, GraspStatus::kAccepted);
  EXPECT_NEAR(eval(319.5, 239.5, 0).width_m, 0.08, 1e-3);
  EXPECT_EQ(eval(319.5, 239.5, kPi / 2).status, GraspStatus::kTooWide);
  graspkit::GripperModel<S> small;
  small.max_opening = S(0.0805);  // the jaws start outside, but the contacts are 8.0x cm apart
  const auto narrow = eval(319.5, 239.5, 0, small);
  EXPECT_TRUE(narrow.status == GraspStatus::kTooWide || narrow.status == GraspStatus::kAccepted);
  small.max_opening = S(0.079);
  EXPECT_EQ(eval(319.5, 239.5, 0, small).status, GraspStatus::kTooWide);
  EXPECT_STREQ(graspkit::to_string(eval(-3, 239.5, 0).status), "kOutsideImage");
  EXPECT_STREQ(graspkit::to_string(GraspStatus::kOutsideFrictionCone), "kOutsideFrictionCone");
  EXPECT_EQ(eval(-3, 239.5, 0).status, GraspStatus::kOutsideImage);
  EXPECT_EQ(eval(100, 1000, 0).status, GraspStatus::kOutsideImage);
  EXPECT_EQ(eval(50, 50, 0).status, GraspStatus::kCentreOffObject);
  opt.require_centre_on_object = false;
  EXPECT_EQ(eval(50, 50, 0).status, GraspStatus::kNoContact);
  // A fallback grasp still carries a 3-D frame at the centre's depth.
  EXPECT_NEAR(eval(50, 50, 0).closing_depth, 0.6, 1e-6);
}

// Holes (missing depth, 0 or NaN) and the image border never yield a contact: a table with holes
// and noise gives kNoContact / kOnMissingDepth for every candidate.
TYPED_TEST(Antipodal, HolesNoiseAndBorderNeverYieldAContact) {
  using S = TypeParam;
  std::mt19937 rng{kSeed};
  const syn::Camera cam = syn::camera_for(0.6);
  syn::Scene scene;
  scene.table_depth = 0.6;
  auto depth = syn::render_depth<S>(scene, cam);
  syn::add_noise(depth, rng, 0.001);
  syn::add_holes<S>(depth, rng, 40, 6, S(0));
  syn::add_holes<S>(depth, rng, 40, 4, std::numeric_limits<S>::quiet_NaN());
  graspkit::AntipodalOptions<S> opt;
  opt.background_depth = S(0.6);
  opt.require_centre_on_object = false;
  std::uniform_real_distribution<double> uu(0, cam.width - 1), vv(0, cam.height - 1), tt(0, kPi);
  std::vector<graspkit::GraspCandidate<S>> cands;
  for (int i = 0; i < 400; ++i) {
    cands.push_back(
        {static_cast<S>(uu(rng)), static_cast<S>(vv(rng)), static_cast<S>(tt(rng)), S(i)});
  }
  // Border candidates whose jaws start outside the image.
  cands.push_back({S(0), S(0), S(0.3), S(-1)});
  cands.push_back({S(639), S(479), S(2.0), S(-1)});
  const auto res = graspkit::refine_grasps(syn::intrinsics_of<S>(cam), depth, cands, {}, opt);
  ASSERT_EQ(res.grasps.size(), cands.size());
  int missing = 0;
  for (std::size_t i = 0; i < cands.size(); ++i) {
    const auto s = res.grasps[i].status;
    EXPECT_TRUE(s == GraspStatus::kNoContact || s == GraspStatus::kOnMissingDepth) << i;
    missing += s == GraspStatus::kOnMissingDepth;
  }
  EXPECT_GT(missing, 0);
  EXPECT_EQ(res.selection, graspkit::GraspSelection::kFallback);
  EXPECT_EQ(res.best_index, 399u);
}

// A hole in the table right next to a box does not move the contact; an object cut by the image
// border gives kNoContact on that side.
TYPED_TEST(Antipodal, HoleBesideObjectAndObjectCutByBorder) {
  using S = TypeParam;
  const syn::Camera cam = syn::camera_for(0.6);
  const auto k = syn::intrinsics_of<S>(cam);
  syn::Scene scene;
  scene.table_depth = 0.6;
  scene.boxes.push_back({Eigen::Vector2d(0, 0), 0.0, Eigen::Vector2d(0.02, 0.02), 0.05});
  scene.boxes.push_back({Eigen::Vector2d(0.25, 0), 0.0, Eigen::Vector2d(0.04, 0.02), 0.05});
  auto depth = syn::render_depth<S>(scene, cam);
  graspkit::AntipodalOptions<S> opt;
  opt.background_depth = S(0.6);
  const graspkit::GraspCandidate<S> c{S(319.5), S(239.5), S(0), S(0)};
  const auto clean = graspkit::evaluate_grasp(k, depth, c, {}, opt);
  ASSERT_EQ(clean.status, GraspStatus::kAccepted);
  const int left = static_cast<int>(std::floor(clean.contacts_px[0].x()));  // last table pixel
  for (int u = left - 12; u <= left; ++u) depth(239, u) = depth(240, u) = 0;
  const auto holed = graspkit::evaluate_grasp(k, depth, c, {}, opt);
  EXPECT_TRUE(holed.contacts_found);
  EXPECT_NEAR(holed.contacts_px[0].x(), clean.contacts_px[0].x(), 1e-6);
  // The second box reaches past the right border: a centre inside the image on it.
  const Eigen::Vector2d c2 = syn::project(cam, Eigen::Vector3d(0.22, 0, 0.55));
  ASSERT_LT(c2.x(), cam.width - 10);
  const auto cut = graspkit::evaluate_grasp(
      k, depth, graspkit::GraspCandidate<S>{static_cast<S>(c2.x()), S(239.5), S(0), S(0)}, {}, opt);
  EXPECT_EQ(cut.status, GraspStatus::kNoContact);
}

TEST(AntipodalSelection, BestAcceptedFallbackAndEmpty) {
  const syn::Camera cam = syn::camera_for(0.6);
  const auto k = syn::intrinsics_of<double>(cam);
  syn::Scene scene;
  scene.table_depth = 0.6;
  scene.boxes.push_back({Eigen::Vector2d(0, 0), 0.0, Eigen::Vector2d(0.02, 0.05), 0.05});
  const auto depth = syn::render_depth<double>(scene, cam);
  graspkit::AntipodalOptions<double> opt;
  opt.background_depth = 0.6;
  std::vector<graspkit::GraspCandidate<double>> cands = {
      {319.5, 239.5, 0.0, 0.5},      // accepted
      {50, 50, 0.0, 0.9},            // off object (highest score)
      {319.5, 239.5, kPi / 2, 0.8},  // too wide (10 cm)
      {325, 245, 0.1, 0.6},          // accepted after refinement
  };
  auto res = graspkit::refine_grasps(k, depth, cands, {}, opt);
  ASSERT_EQ(res.grasps.size(), 4u);
  EXPECT_EQ(res.grasps[0].status, GraspStatus::kAccepted);
  EXPECT_EQ(res.grasps[1].status, GraspStatus::kCentreOffObject);
  EXPECT_EQ(res.grasps[2].status, GraspStatus::kTooWide);
  EXPECT_EQ(res.grasps[3].status, GraspStatus::kAccepted);
  EXPECT_EQ(res.selection, graspkit::GraspSelection::kAccepted);
  EXPECT_EQ(res.best_index, 3u);
  EXPECT_EQ(res.best.score, 0.6);
  cands.erase(cands.begin());
  cands.erase(cands.begin() + 2);
  res = graspkit::refine_grasps(k, depth, cands, {}, opt);
  EXPECT_EQ(res.selection, graspkit::GraspSelection::kFallback);
  EXPECT_EQ(res.best_index, 0u);
  EXPECT_EQ(res.best.theta, 0.0);
  EXPECT_EQ(res.best.centre, Eigen::Vector2d(50, 50));
  EXPECT_EQ(res.best.status, GraspStatus::kCentreOffObject);
  res = graspkit::refine_grasps(k, depth, {}, {}, opt);
  EXPECT_EQ(res.selection, graspkit::GraspSelection::kNoCandidates);
  EXPECT_TRUE(res.grasps.empty());
  // Without an explicit background the table depth is estimated (mode of the depths).
  opt.background_depth.reset();
  EXPECT_EQ(graspkit::refine_grasps(k, depth, {{319.5, 239.5, 0.0, 1.0}}, {}, opt).selection,
            graspkit::GraspSelection::kAccepted);
}

TEST(AntipodalBadInput, ThrowsNamingTheValue) {
  const graspkit::CameraIntrinsics<double> k{500, 500, 3.5, 2.5, 8, 6};
  graspkit::ImageX<double> depth = graspkit::ImageX<double>::Constant(6, 8, 0.5);
  const graspkit::GraspCandidate<double> c{3, 2, 0.5, 1};
  EXPECT_NO_THROW((void)graspkit::evaluate_grasp(k, depth, c));
  graspkit::ImageX<double> wrong(5, 8);
  wrong.setConstant(0.5);
  expect_invalid([&] { (void)graspkit::evaluate_grasp(k, wrong, c); },
                 "graspkit::evaluate_grasp: depth image is 5 x 8 (rows x cols), expected 6 x 8");
  graspkit::ImageX<double> empty(0, 0);
  expect_invalid([&] { (void)graspkit::evaluate_grasp(k, empty, c); },
                 "graspkit::evaluate_grasp: depth image must not be empty, got 0 x 0");
  auto k0 = k;
  k0.width = 0;
  expect_invalid([&] { (void)graspkit::evaluate_grasp(k0, empty, c); }, "width must be > 0, got 0");
  auto kf = k;
  kf.fy = 0;
  expect_invalid([&] { (void)graspkit::refine_grasp(kf, depth, c); },
                 "graspkit::refine_grasp: focal length fy must be finite and > 0, got 0");
  auto bad = c;
  bad.u = std::nan("");
  expect_invalid([&] { (void)graspkit::evaluate_grasp(k, depth, bad); },
                 "candidate 0 has a non-finite u = nan");
  bad = c;
  bad.theta = 10;
  expect_invalid([&] { (void)graspkit::evaluate_grasp(k, depth, bad); },
                 "angle theta must be finite with |theta| <= 2 pi (radians), got 10");
  bad = c;
  bad.score = std::numeric_limits<double>::infinity();
  expect_invalid(
      [&] {
        (void)graspkit::refine_grasps(k, depth, std::vector{c, c, bad});
      },
      "graspkit::refine_grasps: candidate 2 has a non-finite score = inf");
  graspkit::AntipodalOptions<double> o;
  o.friction = -0.1;
  expect_invalid([&] { (void)graspkit::evaluate_grasp(k, depth, c, {}, o); },
                 "friction mu must be finite and >= 0, got -0.10000000000000001");
  o = {};
  o.background_depth = -1.0;
  expect_invalid([&] { (void)graspkit::evaluate_grasp(k, depth, c, {}, o); },
                 "background_depth must be finite and > 0, got -1");
  o = {};
  o.step = 0;
  expect_invalid([&] { (void)graspkit::evaluate_grasp(k, depth, c, {}, o); },
                 "step must be in (0, 8] pixels, got 0");
  o = {};
  o.contact_threshold = 0;
  expect_invalid([&] { (void)graspkit::evaluate_grasp(k, depth, c, {}, o); },
                 "contact_threshold must be finite and > 0, got 0");
  o = {};
  o.max_iterations = -1;
  expect_invalid([&] { (void)graspkit::refine_grasp(k, depth, c, {}, o); },
                 "max_iterations must be >= 0, got -1");
  graspkit::GripperModel<double> g;
  g.max_opening = 0;
  expect_invalid([&] { (void)graspkit::evaluate_grasp(k, depth, c, g); },
                 "gripper max_opening must be finite and > 0, got 0");
  g = {};
  g.finger_width = -0.01;
  expect_invalid([&] { (void)graspkit::evaluate_grasp(k, depth, c, g); },
                 "gripper finger_width must be finite and > 0, got -0.01");
}

}  // namespace
