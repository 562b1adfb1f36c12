#pragma once

/// @file
/// Seeded point-set generators for hull tests and benchmarks (Dim × N, one point per column,
/// double precision; cast for float). Every generator takes the engine by reference, so a
/// fixed-seed `std::mt19937 rng{kSeed}` reproduces the set.
///
/// Also a tiny, self-contained grasp-wrench builder (independent of graspkit's mechanics
/// module, so tests of the hull do not depend on it): L1 friction-cone edges
///   f_j = n + μ (cos(2πj/m) t1 + sin(2πj/m) t2),  j = 0..m−1,
/// with a deterministic tangent basis (t1 = unit(n × e_k) for the axis e_k least aligned with
/// n, t2 = n × t1), wrenches [f; (p − r) × f / ρ], and for soft fingers the two torsion
/// columns [0; ±c n].

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

namespace graspkit {
namespace test {

inline constexpr double kPi = 3.14159265358979323846;

/// `x` formatted with %g (for test-case descriptions: 1e-14, not 0.000000).
inline std::string sci(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", x);
  return buf;
}

/// `n` points uniform in the unit ball of R^dim (times `radius`).
template <typename Rng>
Eigen::MatrixXd ball_points(int dim, int n, Rng& rng, double radius = 1.0) {
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Eigen::MatrixXd p(dim, n);
  for (int j = 0; j < n; ++j) {
    Eigen::VectorXd x(dim);
    for (int i = 0; i < dim; ++i) x(i) = g(rng);
    const double r = radius * std::pow(u(rng), 1.0 / dim);
    p.col(j) = r * x.normalized();
  }
  return p;
}

/// `n` points uniform on the sphere S^{dim−1} of radius `radius` (all cospherical).
template <typename Rng>
Eigen::MatrixXd sphere_points(int dim, int n, Rng& rng, double radius = 1.0) {
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::MatrixXd p(dim, n);
  for (int j = 0; j < n; ++j) {
    Eigen::VectorXd x(dim);
    for (int i = 0; i < dim; ++i) x(i) = g(rng);
    p.col(j) = radius * x.normalized();
  }
  return p;
}

/// `n` points uniform in the cube [−1, 1]^dim.
template <typename Rng>
Eigen::MatrixXd cube_points(int dim, int n, Rng& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::MatrixXd p(dim, n);
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < dim; ++i) p(i, j) = u(rng);
  }
  return p;
}

/// `n` points on the surface of the cube [−1, 1]³, each on a face drawn uniformly, then moved by
/// Gaussian noise of standard deviation `noise` in every coordinate: nearly coplanar groups at
/// the scale of the hull tolerance (docs/known_hull_bugs.md, "noisy cube surface").
template <typename Rng>
Eigen::Matrix3Xd noisy_cube_surface_points(int n, double noise, Rng& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  std::normal_distribution<double> gauss(0, 1);
  Eigen::Matrix3Xd p(3, n);
  for (Eigen::Index j = 0; j < p.cols(); ++j) {
    const unsigned face = static_cast<unsigned>(rng() % 6);
    Eigen::Vector3d x(u(rng), u(rng), u(rng));
    x(face / 2) = face % 2 ? 1.0 : -1.0;
    for (int i = 0; i < 3; ++i) x(i) += noise * gauss(rng);
    p.col(j) = x;
  }
  return p;
}

/// The rims of a cylinder, the input on which Quickhull's farthest-point order is quadratic
/// (docs/quickhull.md, "Insertion order").
enum class CylinderRims {
  kRandom,   ///< every point at its own random angle
  kMatched,  ///< both rims at the angles 2πk/(n/2) (side rectangles: a mesh of a can)
  kTapered   ///< random angles, radius 0.5 at z = −1 (a truncated cone)
};

/// `n` points on two circles about the z axis, radius 1 at z = +1 (odd columns) and at
/// z = −1 (even columns; radius 0.5 for kTapered): n / 2 cocircular points per rim.
template <typename Rng>
Eigen::Matrix3Xd cylinder_rim_points(int n, CylinderRims rims, Rng& rng) {
  std::uniform_real_distribution<double> angle(0, 2 * kPi);
  Eigen::Matrix3Xd p(3, n);
  for (int j = 0; j < n; ++j) {
    const double t = rims == CylinderRims::kMatched ? 2 * kPi * (j / 2) / (n / 2) : angle(rng);
    const double r = rims == CylinderRims::kTapered && j % 2 == 0 ? 0.5 : 1.0;
    p.col(j) << r * std::cos(t), r * std::sin(t), j % 2 ? 1.0 : -1.0;
  }
  return p;
}

/// `n` points on the surface of [−1, 1]^dim (exactly coplanar in groups of ~n / 2dim), plus the
/// 2^dim corners first so that the hull is exactly the cube.
template <typename Rng>
Eigen::MatrixXd cube_surface_points(int dim, int n, Rng& rng, bool with_corners = true) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> axis(0, dim - 1);
  std::bernoulli_distribution sign(0.5);
  const int nc = with_corners ? (1 << dim) : 0;
  Eigen::MatrixXd p(dim, nc + n);
  for (int c = 0; c < nc; ++c) {
    for (int i = 0; i < dim; ++i) p(i, c) = ((c >> i) & 1) ? 1.0 : -1.0;
  }
  for (int j = nc; j < nc + n; ++j) {
    for (int i = 0; i < dim; ++i) p(i, j) = u(rng);
    p(axis(rng), j) = sign(rng) ? 1.0 : -1.0;
  }
  return p;
}

/// The regular grid {−1, −1 + h, ..., 1}^dim with `k` ≥ 2 values per axis (k^dim points).
inline Eigen::MatrixXd grid_points(int dim, int k) {
  int n = 1;
  for (int i = 0; i < dim; ++i) n *= k;
  Eigen::MatrixXd p(dim, n);
  for (int j = 0; j < n; ++j) {
    int r = j;
    for (int i = 0; i < dim; ++i) {
      p(i, j) = -1.0 + 2.0 * (r % k) / (k - 1);
      r /= k;
    }
  }
  return p;
}

/// `p` with Gaussian noise of deviation `noise` added to every coordinate, column by column
/// (the stream the sweeps and the degenerate tests replay).
template <typename Rng>
Eigen::MatrixXd with_gaussian_noise(Eigen::MatrixXd p, double noise,
                                    std::normal_distribution<double>& gauss, Rng& rng) {
  for (Eigen::Index j = 0; j < p.cols(); ++j)
    for (Eigen::Index i = 0; i < p.rows(); ++i) p(i, j) += noise * gauss(rng);
  return p;
}

/// `points` followed by `copies` exact duplicates of randomly chosen columns.
template <typename Rng>
Eigen::MatrixXd with_duplicates(const Eigen::MatrixXd& points, int copies, Rng& rng) {
  std::uniform_int_distribution<int> pick(0, static_cast<int>(points.cols()) - 1);
  Eigen::MatrixXd p(points.rows(), points.cols() + copies);
  p.leftCols(points.cols()) = points;
  for (int j = 0; j < copies; ++j) p.col(points.cols() + j) = points.col(pick(rng));
  return p;
}

/// Cube-surface points whose face coordinate is perturbed by uniform noise in [−noise, noise]
/// (nearly coplanar groups; noise 1e-12..1e-9 is below or near a hull's tolerance).
template <typename Rng>
Eigen::MatrixXd near_coplanar_points(int dim, int n, Rng& rng, double noise) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> axis(0, dim - 1);
  std::bernoulli_distribution sign(0.5);
  Eigen::MatrixXd p(dim, n);
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < dim; ++i) p(i, j) = u(rng);
    p(axis(rng), j) = (sign(rng) ? 1.0 : -1.0) + noise * u(rng);
  }
  return p;
}

/// The 2^dim corners of [−1, 1]^dim (unless `with_corners` is false), followed by
/// near_coplanar_points(dim, n, rng, noise): a cube whose faces carry points within `noise`
/// of them (the noisy-cube families of docs/known_hull_bugs.md). Draws from `rng` exactly as
/// those two calls in that order.
template <typename Rng>
Eigen::MatrixXd cube_with_noisy_faces(int dim, int n, Rng& rng, double noise,
                                      bool with_corners = true) {
  const Eigen::MatrixXd corners = cube_surface_points(dim, 0, rng, with_corners);
  const Eigen::MatrixXd cloud = near_coplanar_points(dim, n, rng, noise);
  Eigen::MatrixXd p(dim, corners.cols() + cloud.cols());
  p << corners, cloud;
  return p;
}

/// A random orthogonal dim × dim matrix (QR of a Gaussian matrix, sign-fixed).
template <typename Rng>
Eigen::MatrixXd random_rotation(int dim, Rng& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::MatrixXd a(dim, dim);
  for (int j = 0; j < dim; ++j) {
    for (int i = 0; i < dim; ++i) a(i, j) = g(rng);
  }
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(a);
  Eigen::MatrixXd q = qr.householderQ();
  for (int j = 0; j < dim; ++j) {
    if (qr.matrixQR()(j, j) < 0) q.col(j) = -q.col(j);
  }
  return q;
}

/// `n` points in a random affine subspace of R^dim of dimension `rank` (< dim): uniform in a
/// rank-ball, rotated and translated. Exactly rank-deficient up to rounding.
template <typename Rng>
Eigen::MatrixXd rank_deficient_points(int dim, int rank, int n, Rng& rng) {
  Eigen::MatrixXd low = Eigen::MatrixXd::Zero(dim, n);
  low.topRows(rank) = ball_points(rank, n, rng);
  const Eigen::MatrixXd q = random_rotation(dim, rng);
  const Eigen::VectorXd t = 0.3 * ball_points(dim, 1, rng).col(0);
  return (q * low).colwise() + t;
}

/// The 2·dim vertices ±e_i of the cross-polytope (plus the origin, an interior point).
inline Eigen::MatrixXd cross_polytope_points(int dim) {
  Eigen::MatrixXd p = Eigen::MatrixXd::Zero(dim, 2 * dim + 1);
  for (int i = 0; i < dim; ++i) {
    p(i, 2 * i) = 1;
    p(i, 2 * i + 1) = -1;
  }
  return p;
}

// ---------------------------------------------------------------------------------------------
// Grasp wrench sets

/// One contact: position p (object frame, metres) and unit inward normal n.
struct TestContact {
  Eigen::Vector3d position;
  Eigen::Vector3d normal;
};

/// Parameters of the local wrench builder.
struct TestWrenchParams {
  double friction = 0.5;                                ///< μ
  int num_edges = 8;                                    ///< m
  bool soft = false;                                    ///< add 2 torsion columns per contact
  double torsion = 0.1;                                 ///< c in [0; ±c n]
  double torque_length = 1.0;                           ///< ρ: τ = (p − r) × f / ρ
  Eigen::Vector3d reference = Eigen::Vector3d::Zero();  ///< r
};

/// Deterministic unit tangent t1 ⟂ n: unit(n × e_k), e_k the axis least aligned with n.
inline Eigen::Vector3d test_tangent(const Eigen::Vector3d& n) {
  Eigen::Index k = 0;
  n.cwiseAbs().minCoeff(&k);
  return n.cross(Eigen::Vector3d::Unit(k)).normalized();
}

/// 6 × (K·m [+ 2K]) wrench matrix [f; (p − r) × f / ρ] of the contacts (soft: torsion columns
/// [0; c n], [0; −c n] after each contact's m edges).
inline Eigen::Matrix<double, 6, Eigen::Dynamic> grasp_wrench_set(
    const std::vector<TestContact>& contacts, const TestWrenchParams& w) {
  const int m = w.num_edges;
  const int per = m + (w.soft ? 2 : 0);
  Eigen::Matrix<double, 6, Eigen::Dynamic> out(6, per * static_cast<int>(contacts.size()));
  int col = 0;
  for (const auto& c : contacts) {
    const Eigen::Vector3d n = c.normal.normalized();
    const Eigen::Vector3d t1 = test_tangent(n);
    const Eigen::Vector3d t2 = n.cross(t1);
    for (int j = 0; j < m; ++j) {
      const double a = 2.0 * kPi * j / m;
      const Eigen::Vector3d f = n + w.friction * (std::cos(a) * t1 + std::sin(a) * t2);
      out.col(col).head<3>() = f;
      out.col(col).tail<3>() = (c.position - w.reference).cross(f) / w.torque_length;
      ++col;
    }
    if (w.soft) {
      out.col(col).head<3>().setZero();
      out.col(col++).tail<3>() = w.torsion * n;
      out.col(col).head<3>().setZero();
      out.col(col++).tail<3>() = -w.torsion * n;
    }
  }
  return out;
}

/// `k` random contacts on a sphere of radius `radius` centred at the origin (inward normals).
template <typename Rng>
std::vector<TestContact> sphere_contacts(int k, Rng& rng, double radius = 1.0) {
  std::vector<TestContact> cs;
  const Eigen::MatrixXd u = sphere_points(3, k, rng);
  for (int i = 0; i < k; ++i) cs.push_back({radius * u.col(i), -u.col(i)});
  return cs;
}

/// `k` random contacts on the faces of an axis-aligned box with half extents `half` centred at
/// the origin (uniform face choice, uniform on the face, inward normals).
template <typename Rng>
std::vector<TestContact> box_contacts(int k, Rng& rng, const Eigen::Vector3d& half) {
  std::uniform_int_distribution<int> face(0, 5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<TestContact> cs;
  for (int i = 0; i < k; ++i) {
    const int f = face(rng);
    const int axis = f / 2;
    const double s = (f % 2) ? 1.0 : -1.0;
    Eigen::Vector3d p(u(rng) * half.x(), u(rng) * half.y(), u(rng) * half.z());
    p(axis) = s * half(axis);
    Eigen::Vector3d n = Eigen::Vector3d::Zero();
    n(axis) = -s;
    cs.push_back({p, n});
  }
  return cs;
}

/// A described random grasp wrench set.
struct TestGrasp {
  std::string description;
  Eigen::Matrix<double, 6, Eigen::Dynamic> wrenches;
};

/// A random grasp: sphere (radius 0.05) or box (half extents 0.03 × 0.02 × 0.05), 2–8 contacts,
/// μ in [0.1, 1], 4–16 edges, hard or soft (torsion 0.1 μ), ρ = the object's size.
template <typename Rng>
TestGrasp random_grasp(Rng& rng) {
  std::uniform_int_distribution<int> contacts(2, 8);
  std::uniform_int_distribution<int> edges(4, 16);
  std::uniform_real_distribution<double> mu(0.1, 1.0);
  std::bernoulli_distribution coin(0.5);
  TestWrenchParams w;
  const bool sphere = coin(rng);
  const int k = contacts(rng);
  w.num_edges = edges(rng);
  w.friction = mu(rng);
  w.soft = coin(rng);
  w.torsion = 0.1 * w.friction;
  std::vector<TestContact> cs;
  if (sphere) {
    cs = sphere_contacts(k, rng, 0.05);
    w.torque_length = 0.05;
  } else {
    cs = box_contacts(k, rng, Eigen::Vector3d(0.03, 0.02, 0.05));
    w.torque_length = 0.05;
  }
  TestGrasp g;
  g.description = std::string(sphere ? "sphere" : "box") + " k=" + std::to_string(k) +
                  " m=" + std::to_string(w.num_edges) + " mu=" + std::to_string(w.friction) +
                  (w.soft ? " soft" : " hard");
  g.wrenches = grasp_wrench_set(cs, w);
  return g;
}

/// Two hard fingers at ±r x on a sphere (antipodal): the wrenches have no x-torque, rank 5.
inline Eigen::Matrix<double, 6, Eigen::Dynamic> two_hard_finger_rank5(double mu = 0.5, int m = 8) {
  TestWrenchParams w;
  w.friction = mu;
  w.num_edges = m;
  w.torque_length = 0.05;
  std::vector<TestContact> cs = {{Eigen::Vector3d(0.05, 0, 0), Eigen::Vector3d(-1, 0, 0)},
                                 {Eigen::Vector3d(-0.05, 0, 0), Eigen::Vector3d(1, 0, 0)}};
  return grasp_wrench_set(cs, w);
}

/// The Dex-Net box case: two soft contacts at x = ±0.025 m with inward normals ∓x, μ 0.5,
/// 8 edges, torsion columns ±π r² μ n · s (r = 0.005 m, torque scaling s = 1000), torques
/// multiplied by s (ρ = 1/s). 20 wrenches.
inline Eigen::Matrix<double, 6, Eigen::Dynamic> dexnet_two_soft_fingers() {
  TestWrenchParams w;
  w.friction = 0.5;
  w.num_edges = 8;
  w.soft = true;
  const double s = 1000.0;
  const double r = 0.005;
  w.torsion = kPi * r * r * w.friction * s;
  w.torque_length = 1.0 / s;
  std::vector<TestContact> cs = {{Eigen::Vector3d(0.025, 0, 0), Eigen::Vector3d(-1, 0, 0)},
                                 {Eigen::Vector3d(-0.025, 0, 0), Eigen::Vector3d(1, 0, 0)}};
  return grasp_wrench_set(cs, w);
}

/// `k` hard contacts evenly spaced on the equator of a sphere of radius 0.05 (μ, m edges).
inline Eigen::Matrix<double, 6, Eigen::Dynamic> equator_grasp(int k, double mu = 0.5, int m = 8) {
  TestWrenchParams w;
  w.friction = mu;
  w.num_edges = m;
  w.torque_length = 0.05;
  std::vector<TestContact> cs;
  for (int i = 0; i < k; ++i) {
    const double a = 2.0 * kPi * i / k;
    const Eigen::Vector3d u(std::cos(a), std::sin(a), 0.0);
    cs.push_back({0.05 * u, -u});
  }
  return grasp_wrench_set(cs, w);
}

}  // namespace test
}  // namespace graspkit
