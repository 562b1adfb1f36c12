// quickhull<Scalar, 3> on real object meshes (the YCB objects and small test meshes of
// ../shared/meshes: the stable-pose and collision input of later issues) against Qhull facet by
// facet, with the hull checker on every hull; invariance under rotation, translation and scale
// (1e-6 and 1e6); float. Skipped, with a message, when the shared meshes are absent.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <fstream>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "graspkit/geometry/quickhull.hpp"
#include "support/exact_hull_checker.hpp"
#include "support/obj_vertices.hpp"
#include "support/point_sets.hpp"
#include "support/quickhull_diff.hpp"

namespace graspkit {
namespace test {
namespace {

// Simplified YCB meshes (~7.9k vertices, curved and box-like), their V-HACD pieces' union, and
// trimesh's small test models (a bottle, a knot, a non-convex block, a tube, a box).
const char* const kMeshes[] = {"ycb/banana.obj",
                               "ycb/cracker_box.obj",
                               "ycb/foam_brick.obj",
                               "ycb/gelatin_box.obj",
                               "ycb/master_chef_can.obj",
                               "ycb/mustard_bottle.obj",
                               "ycb/potted_meat_can.obj",
                               "ycb/power_drill.obj",
                               "ycb/scissors.obj",
                               "ycb/tomato_soup_can.obj",
                               "ycb/mustard_bottle_vhacd.obj",
                               "ycb/power_drill_vhacd.obj",
                               "misc/fuze.obj",
                               "misc/quadknot.obj",
                               "misc/not_convex.obj",
                               "misc/tube.obj",
                               "misc/box.obj",
                               "misc/rabbit.obj"};

bool meshes_present() { return file_exists(shared_mesh_dir() + "/ycb/banana.obj"); }

// The brute-force checker costs O(facets x points): under the sanitizers only the meshes of at
// most 2000 vertices run (the V-HACD pieces and the small models).
bool run_mesh(const Eigen::MatrixXd& p) { return !kSanitizedBuild || p.cols() <= 2000; }

Eigen::MatrixXd mesh_points(const std::string& name) {
  return read_obj_vertices(shared_mesh_dir() + "/" + name);
}

TEST(QuickhullMeshes, MatchQhull) {
  if (!meshes_present()) GTEST_SKIP() << "shared meshes not found in '" << shared_mesh_dir() << "'";
  for (const char* name : kMeshes) {
    const Eigen::MatrixXd p = mesh_points(name);
    ASSERT_GE(p.cols(), 4) << name;
    if (run_mesh(p)) expect_matches_qhull<double, 3>(p, name);
  }
}

// The meshes in Morton order (spatial_order_min_points = 0: by default only 3-D inputs of 10^4
// points or more are ordered, and these have at most 7.9k vertices): Qhull and the checker
// agree as in input order, with the same vertices and facets as the input-order hull up to
// the copy taken of a duplicated vertex (the OBJ files repeat vertices along seams, and
// not_convex and tube get other copies in Morton order).
TEST(QuickhullMeshes, MatchQhullInMortonOrder) {
  if (!meshes_present()) GTEST_SKIP() << "shared meshes not found in '" << shared_mesh_dir() << "'";
  QuickhullOptions<double> o;
  o.spatial_order_min_points = 0;
  for (const char* name : kMeshes) {
    const Eigen::MatrixXd p = mesh_points(name);
    if (!run_mesh(p)) continue;
    const auto hull = quickhull<double, 3>(Eigen::Matrix3Xd(p), o);
    ASSERT_EQ(hull.status(), HullStatus::kOk) << name;
    const QhullHull q = qhull_hull(p);
    ASSERT_TRUE(q.ok()) << name << ": Qhull failed: " << q.message;
    EXPECT_TRUE(check_hull_object(p, hull, checker_options_for(p, hull))) << name;
    HullCompareOptions c;
    c.distance_tolerance = 2.0 * hull.tolerance();
    EXPECT_TRUE(compare_with_qhull(p, hull, q, c)) << name;
    const auto input_order = quickhull<double, 3>(Eigen::Matrix3Xd(p));
    const std::vector<int> rep = detail::duplicate_representatives(p);
    EXPECT_EQ(detail::canonical(hull.vertices(), rep),
              detail::canonical(input_order.vertices(), rep))
        << name;
    EXPECT_EQ(hull.num_facets(), input_order.num_facets()) << name;
    EXPECT_EQ(detail::canonical_facet_sets(hull.facet_vertices(), rep),
              detail::canonical_facet_sets(input_order.facet_vertices(), rep))
        << name;
  }
}

// Same vertices, facet count and volume (times s^3) after x -> s R x + t; the checker and Qhull
// on the hull at scale 1e6.
TEST(QuickhullMeshes, InvariantUnderRotationTranslationAndScale) {
  if (!meshes_present()) GTEST_SKIP() << "shared meshes not found in '" << shared_mesh_dir() << "'";
  std::mt19937 rng(31);
  for (const char* name : {"ycb/mustard_bottle.obj", "ycb/cracker_box.obj", "misc/fuze.obj"}) {
    const Eigen::MatrixXd p = mesh_points(name);
    if (!run_mesh(p)) continue;
    const auto h0 = quickhull<double, 3>(Eigen::Matrix3Xd(p));
    ASSERT_EQ(h0.status(), HullStatus::kOk) << name;
    for (const double s : {1.0, 1e-6, 1e6}) {
      const Eigen::Matrix3d r = random_rotation(3, rng);
      const Eigen::Vector3d t = s * Eigen::Vector3d(0.3, -0.2, 0.1);
      const Eigen::MatrixXd q = ((s * r) * p).colwise() + t;
      const std::string what = std::string(name) + " scale " + sci(s);
      const auto h = quickhull<double, 3>(Eigen::Matrix3Xd(q));
      ASSERT_EQ(h.status(), HullStatus::kOk) << what;
      EXPECT_EQ(h.vertices(), h0.vertices()) << what;
      EXPECT_EQ(h.num_facets(), h0.num_facets()) << what;
      EXPECT_NEAR(h.volume() / (s * s * s), h0.volume(), 1e-9 * h0.volume()) << what;
      if (s > 1) expect_matches_qhull<double, 3>(q, what);
    }
  }
}

// Float hulls of the meshes: planes, volume, ε-free comparison to Qhull within float rounding,
// and the checker. The banana's float hull has one notch vertex (bug B9, docs/known_hull_bugs.md):
// no grouping within tol meets the checker's ridge rule there (docs/quickhull.md, "Structure
// guarantees"), so it is checked without that rule.
TEST(QuickhullMeshes, FloatMatchesQhull) {
  if (!meshes_present()) GTEST_SKIP() << "shared meshes not found in '" << shared_mesh_dir() << "'";
  for (const char* name : kMeshes) {
    const Eigen::MatrixXd p = mesh_points(name);
    if (!run_mesh(p)) continue;
    const bool thin = std::string(name) == "ycb/banana.obj";
    expect_matches_qhull<float, 3>(p, std::string(name) + " (float)", float_compare_options(),
                                   /*check_ridges=*/!thin);
  }
}

// The banana's float hull with exact_facets: the exact checker, ridge rule included, accepts
// it; it keeps the facets that are coplanar only within tol apart.
TEST(QuickhullMeshes, BananaFloatExactFacets) {
  if (!meshes_present()) GTEST_SKIP() << "shared meshes not found in '" << shared_mesh_dir() << "'";
  const Eigen::MatrixXd p = mesh_points("ycb/banana.obj");
  if (!run_mesh(p)) GTEST_SKIP() << "7866 vertices: Release only";
  const Eigen::Matrix<float, 3, Eigen::Dynamic> pf = p.cast<float>();
  QuickhullOptions<float> o;
  o.exact_facets = true;
  const auto hull = quickhull<float, 3>(pf, o);
  const auto tolerance_hull = quickhull<float, 3>(pf);
  ASSERT_EQ(hull.status(), HullStatus::kOk);
  EXPECT_TRUE(check_exact_hull_object(pf.cast<double>(), hull));
  EXPECT_GE(hull.num_facets(), tolerance_hull.num_facets());
  EXPECT_NEAR(hull.volume(), tolerance_hull.volume(), 1e-5f * tolerance_hull.volume());
}

TEST(QuickhullMeshes, ReaderRejectsMalformedVertexLine) {
  const std::string path = ::testing::TempDir() + "graspkit_bad_vertex.obj";
  {
    std::ofstream out(path);
    out << "# test\nv 0 0 0\nv 1 x 0\n";
  }
  EXPECT_THROW((void)read_obj_vertices(path), std::runtime_error);
  EXPECT_EQ(read_obj_vertices(path + ".missing").cols(), 0);
}

}  // namespace
}  // namespace test
}  // namespace graspkit
