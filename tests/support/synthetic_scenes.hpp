#pragma once

/// @file
/// Analytic depth scenes for tests and benchmarks: boxes, vertical cylinders and spheres standing
/// on a table plane, ray-cast exactly by a pinhole camera looking straight down at the table.
///
/// Frames: the scene is given in the camera frame (x right, y down, z forward = toward the table,
/// metres). The table is the plane z = table_depth; an object of height h stands on it, so its top
/// is at z = table_depth − h. The depth of pixel (u, v) (pixel centres at integer coordinates) is
/// the z of the first surface hit by the ray t · ((u − cx)/fx, (v − cy)/fy, 1), t > 0; rays that
/// miss every object hit the table (the table is infinite).
///
/// ray_cast() also returns the object id and the OUTWARD unit surface normal of the hit, so tests
/// can compare estimated normals and contacts with the analytic ones. Holes (missing depth) and
/// Gaussian noise are added with a caller-provided, seeded RNG.

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "graspkit/core/types.hpp"
#include "graspkit/image/camera.hpp"

namespace graspkit {
namespace synthetic {

/// Pinhole camera of a synthetic scene (pixels; principal point in pixel-centre coordinates).
struct Camera {
  double fx = 600;
  double fy = 600;
  double cx = 319.5;
  double cy = 239.5;
  int width = 640;
  int height = 480;
};

/// Box with vertical sides: footprint centre (x, y), rotated by `yaw` about the optical axis
/// (radians, from +x toward +y, i.e. the image angle convention), half extents (a, b) along its
/// rotated x and y axes, standing on the table with height `height`.
struct Box {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  double yaw = 0;
  Eigen::Vector2d half_extents = Eigen::Vector2d(0.02, 0.03);
  double height = 0.05;
};

/// Vertical cylinder (axis parallel to the optical axis) standing on the table.
struct Cylinder {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  double radius = 0.02;
  double height = 0.05;
};

/// Sphere resting on the table: centre (x, y, table_depth − radius).
struct Sphere {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  double radius = 0.02;
};

/// A table plane at z = table_depth (metres from the camera) with objects on it.
struct Scene {
  double table_depth = 0.5;
  std::vector<Box> boxes;
  std::vector<Cylinder> cylinders;
  std::vector<Sphere> spheres;
};

/// First hit of a camera ray.
struct Hit {
  double t = std::numeric_limits<double>::infinity();  ///< ray parameter = depth z (d_z = 1)
  int object = -1;  ///< -1 table; boxes 0.., then cylinders, then spheres (in scene order)
  Eigen::Vector3d normal = Eigen::Vector3d(0, 0, -1);  ///< outward unit surface normal
};

/// Camera ray direction of pixel (u, v): ((u − cx)/fx, (v − cy)/fy, 1).
inline Eigen::Vector3d ray_direction(const Camera& cam, double u, double v) {
  return Eigen::Vector3d((u - cam.cx) / cam.fx, (v - cam.cy) / cam.fy, 1.0);
}

/// Pixel of a camera-frame point.
inline Eigen::Vector2d project(const Camera& cam, const Eigen::Vector3d& p) {
  return Eigen::Vector2d(cam.fx * p.x() / p.z() + cam.cx, cam.fy * p.y() / p.z() + cam.cy);
}

namespace detail {

inline void consider(Hit& best, double t, int object, const Eigen::Vector3d& n) {
  if (t > 0 && t < best.t) {
    best.t = t;
    best.object = object;
    best.normal = n;
  }
}

inline void hit_box(const Box& b, double table, const Eigen::Vector3d& d, int id, Hit& best) {
  const double c = std::cos(b.yaw), s = std::sin(b.yaw);
  // Ray in the box frame (origin at the footprint centre, axes rotated by yaw).
  const Eigen::Vector2d o(-b.centre.x(), -b.centre.y());
  const double ox = c * o.x() + s * o.y(), oy = -s * o.x() + c * o.y();
  const double dx = c * d.x() + s * d.y(), dy = -s * d.x() + c * d.y();
  double t_in = table - b.height, t_out = table;  // z slab (d_z = 1, origin z = 0)
  int axis_in = 2;
  double sign_in = -1;
  const double org[2] = {ox, oy}, dir[2] = {dx, dy},
               half[2] = {b.half_extents.x(), b.half_extents.y()};
  for (int i = 0; i < 2; ++i) {
    if (std::abs(dir[i]) < 1e-300) {
      if (std::abs(org[i]) > half[i]) return;
      continue;
    }
    double t0 = (-half[i] - org[i]) / dir[i], t1 = (half[i] - org[i]) / dir[i];
    double sg = -1;  // entering through the −half face
    if (t0 > t1) {
      std::swap(t0, t1);
      sg = 1;
    }
    if (t0 > t_in) {
      t_in = t0;
      axis_in = i;
      sign_in = sg;
    }
    t_out = std::min(t_out, t1);
  }
  if (t_in > t_out) return;
  Eigen::Vector3d n(0, 0, -1);
  if (axis_in == 0) n = Eigen::Vector3d(sign_in * c, sign_in * s, 0);
  if (axis_in == 1) n = Eigen::Vector3d(-sign_in * s, sign_in * c, 0);
  consider(best, t_in, id, n);
}

inline void hit_cylinder(const Cylinder& cy, double table, const Eigen::Vector3d& d, int id,
                         Hit& best) {
  const double px = -cy.centre.x(), py = -cy.centre.y();  // origin relative to the axis
  const double a = d.x() * d.x() + d.y() * d.y();
  const double bq = 2 * (px * d.x() + py * d.y());
  const double cq = px * px + py * py - cy.radius * cy.radius;
  double t1 = -std::numeric_limits<double>::infinity(), t2 = -t1;
  if (a > 1e-300) {
    const double disc = bq * bq - 4 * a * cq;
    if (disc < 0) return;
    const double sq = std::sqrt(disc);
    t1 = (-bq - sq) / (2 * a);
    t2 = (-bq + sq) / (2 * a);
  } else if (cq > 0) {
    return;
  }
  const double top = table - cy.height;
  const double t_in = std::max(t1, top), t_out = std::min(t2, table);
  if (t_in > t_out) return;
  Eigen::Vector3d n(0, 0, -1);
  if (t_in > top) {
    n = Eigen::Vector3d(px + t_in * d.x(), py + t_in * d.y(), 0).normalized();
  }
  consider(best, t_in, id, n);
}

inline void hit_sphere(const Sphere& sp, double table, const Eigen::Vector3d& d, int id,
                       Hit& best) {
  const Eigen::Vector3d c(sp.centre.x(), sp.centre.y(), table - sp.radius);
  const double a = d.squaredNorm(), bq = -2 * d.dot(c),
               cq = c.squaredNorm() - sp.radius * sp.radius;
  const double disc = bq * bq - 4 * a * cq;
  if (disc < 0) return;
  const double t = (-bq - std::sqrt(disc)) / (2 * a);
  consider(best, t, id, (t * d - c).normalized());
}

}  // namespace detail

/// First hit of the ray through pixel (u, v) (table if no object).
inline Hit ray_cast(const Scene& scene, const Camera& cam, double u, double v) {
  const Eigen::Vector3d d = ray_direction(cam, u, v);
  Hit best;
  best.t = scene.table_depth;  // table plane z = table_depth, normal toward the camera
  int id = 0;
  for (const Box& b : scene.boxes) detail::hit_box(b, scene.table_depth, d, id++, best);
  for (const Cylinder& c : scene.cylinders) {
    detail::hit_cylinder(c, scene.table_depth, d, id++, best);
  }
  for (const Sphere& s : scene.spheres) detail::hit_sphere(s, scene.table_depth, d, id++, best);
  return best;
}

/// Renders the H × W depth image (metres, the z of the first hit) of `scene`.
template <typename Scalar = float>
ImageX<Scalar> render_depth(const Scene& scene, const Camera& cam) {
  ImageX<Scalar> depth(cam.height, cam.width);
  for (int v = 0; v < cam.height; ++v) {
    for (int u = 0; u < cam.width; ++u) {
      depth(v, u) = static_cast<Scalar>(ray_cast(scene, cam, u, v).t);
    }
  }
  return depth;
}

/// Renders the H × W object-id image (-1 = table), see Hit::object.
inline ImageX<int> render_ids(const Scene& scene, const Camera& cam) {
  ImageX<int> ids(cam.height, cam.width);
  for (int v = 0; v < cam.height; ++v) {
    for (int u = 0; u < cam.width; ++u) ids(v, u) = ray_cast(scene, cam, u, v).object;
  }
  return ids;
}

/// Sets the pixels within `radius` of `centre` (u, v) to `value`.
template <typename Scalar>
void fill_disc(ImageX<Scalar>& depth, const Eigen::Vector2i& centre, int radius, Scalar value) {
  for (int v = centre.y() - radius; v <= centre.y() + radius; ++v) {
    for (int u = centre.x() - radius; u <= centre.x() + radius; ++u) {
      if (u < 0 || v < 0 || u >= depth.cols() || v >= depth.rows()) continue;
      const int du = u - centre.x(), dv = v - centre.y();
      if (du * du + dv * dv <= radius * radius) depth(v, u) = value;
    }
  }
}

/// Sets `count` discs of radius `radius` pixels at uniformly drawn centres to `value` (0 or NaN:
/// missing depth). Returns the centres (u, v).
template <typename Scalar, typename Urbg>
std::vector<Eigen::Vector2i> add_holes(ImageX<Scalar>& depth, Urbg& rng, int count, int radius,
                                       Scalar value = Scalar(0)) {
  std::uniform_int_distribution<int> du(0, static_cast<int>(depth.cols()) - 1);
  std::uniform_int_distribution<int> dv(0, static_cast<int>(depth.rows()) - 1);
  std::vector<Eigen::Vector2i> centres;
  for (int i = 0; i < count; ++i) {
    const Eigen::Vector2i c(du(rng), dv(rng));
    centres.push_back(c);
    fill_disc(depth, c, radius, value);
  }
  return centres;
}

/// Adds zero-mean Gaussian noise of standard deviation `sigma` (metres) to every valid pixel.
template <typename Scalar, typename Urbg>
void add_noise(ImageX<Scalar>& depth, Urbg& rng, double sigma) {
  std::normal_distribution<double> n(0.0, sigma);
  for (Eigen::Index i = 0; i < depth.size(); ++i) {
    Scalar& z = depth.data()[i];
    const double e = n(rng);
    if (z > 0 && std::isfinite(static_cast<double>(z))) z = static_cast<Scalar>(z + e);
  }
}

/// The graspkit intrinsics of a synthetic camera, in Scalar.
template <typename Scalar>
CameraIntrinsics<Scalar> intrinsics_of(const Camera& c) {
  return {static_cast<Scalar>(c.fx),
          static_cast<Scalar>(c.fy),
          static_cast<Scalar>(c.cx),
          static_cast<Scalar>(c.cy),
          c.width,
          c.height};
}

/// A width × height camera with focal length f (pixels) and the principal point at the image
/// centre ((width − 1)/2, (height − 1)/2).
inline Camera centred_camera(int width, int height, double f) {
  Camera c;
  c.width = width;
  c.height = height;
  c.cx = 0.5 * (width - 1);
  c.cy = 0.5 * (height - 1);
  c.fx = c.fy = f;
  return c;
}

/// A camera looking down from `table` metres whose pixel footprint at the table is `footprint`
/// metres (default 0.8 mm: the ±0.5 px contact quantisation stays below 1 mm in width);
/// 640 × 480, principal point (319.5, 239.5).
inline Camera camera_for(double table, double footprint = 0.0008) {
  Camera cam;
  cam.fx = cam.fy = table / footprint;
  return cam;
}

/// A cluttered table at 0.6 m seen by `cam`: 3 rotated boxes, 2 cylinders and a sphere spread
/// over the view (positions relative to the half view at the table).
inline Scene cluttered_table(const Camera& cam) {
  Scene s;
  s.table_depth = 0.6;
  const double sx = 0.6 * 0.5 * cam.width / cam.fx, sy = 0.6 * 0.5 * cam.height / cam.fy;
  s.boxes.push_back({Eigen::Vector2d(-0.5 * sx, -0.4 * sy), 0.3, {0.02, 0.035}, 0.05});
  s.boxes.push_back({Eigen::Vector2d(0.1 * sx, 0.5 * sy), -0.7, {0.015, 0.05}, 0.04});
  s.boxes.push_back({Eigen::Vector2d(0.55 * sx, -0.2 * sy), 1.1, {0.03, 0.03}, 0.06});
  s.cylinders.push_back({Eigen::Vector2d(0.0, -0.3 * sy), 0.025, 0.07});
  s.cylinders.push_back({Eigen::Vector2d(-0.55 * sx, 0.45 * sy), 0.035, 0.05});
  s.spheres.push_back({Eigen::Vector2d(0.5 * sx, 0.5 * sy), 0.03});
  return s;
}

}  // namespace synthetic
}  // namespace graspkit
