#pragma once

// Test helpers of the Quickhull tests (hull engineer): a brute-force facet oracle and small
// wrench-set builders (the generic point sets are in support/point_sets.hpp). Independent of
// graspkit's hull code.

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <functional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "support/point_sets.hpp"

namespace graspkit {
namespace test {

/// A supporting hyperplane nᵀx ≤ b found by brute force, with the points lying on it.
struct BruteFacet {
  Eigen::VectorXd normal;
  double offset = 0;
  std::vector<int> on_plane;
};

/// All facet hyperplanes of conv(points) by enumerating every Dim-subset: a subset spanning a
/// (Dim−1)-flat whose hyperplane has every point on one side (within tol) gives a facet plane.
/// Duplicate planes are removed. Cost C(N, Dim)·N·Dim.
/// (Defined in tests/support/test_support.cpp, compiled once.)
std::vector<BruteFacet> brute_force_facets(const Eigen::MatrixXd& points, double tol);

/// Every hull facet matches one brute-force plane (normal and offset within `plane_tol`) and
/// the facet counts agree; facet vertices lie on the matched plane.
template <typename Hull>
::testing::AssertionResult matches_brute_force(const Eigen::MatrixXd& points, const Hull& hull,
                                               double tol, double plane_tol) {
  const auto brute = brute_force_facets(points, tol);
  std::ostringstream err;
  if (static_cast<int>(brute.size()) != hull.num_facets())
    err << "facet count " << hull.num_facets() << " vs brute force " << brute.size() << "; ";
  std::vector<int> used(brute.size(), 0);
  for (int f = 0; f < hull.num_facets(); ++f) {
    const Eigen::VectorXd nf = hull.normals().col(f).template cast<double>();
    const double bf = static_cast<double>(hull.offsets()(f));
    int match = -1;
    for (std::size_t k = 0; k < brute.size(); ++k)
      if ((brute[k].normal - nf).norm() < plane_tol && std::abs(brute[k].offset - bf) < plane_tol)
        match = static_cast<int>(k);
    if (match < 0) {
      err << "facet " << f << " (b=" << bf << ") matches no brute-force plane; ";
      continue;
    }
    ++used[static_cast<std::size_t>(match)];
    for (const int v : hull.facet_vertices()[static_cast<std::size_t>(f)]) {
      const auto& on = brute[static_cast<std::size_t>(match)].on_plane;
      if (!std::binary_search(on.begin(), on.end(), v))
        err << "vertex " << v << " of facet " << f << " is off its plane; ";
    }
  }
  for (std::size_t k = 0; k < brute.size(); ++k)
    if (used[k] != 1) err << "brute plane " << k << " matched " << used[k] << " times; ";
  if (err.str().empty()) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << err.str();
}

/// The 6-D primitive wrenches of contacts (positions p_i, inward normals n_i): m cone edges
/// f_j = n + mu (cos t1 + sin t2), wrench [f; s · p × f], plus [0; ±c n] when c > 0.
inline Eigen::MatrixXd wrench_set(const std::vector<Eigen::Vector3d>& pos,
                                  const std::vector<Eigen::Vector3d>& nrm, double mu, int m,
                                  double torsion, double torque_scale) {
  const int per = m + (torsion > 0 ? 2 : 0);
  Eigen::MatrixXd w(6, per * static_cast<int>(pos.size()));
  int col = 0;
  const double pi = 3.14159265358979323846;
  for (std::size_t i = 0; i < pos.size(); ++i) {
    const Eigen::Vector3d n = nrm[i].normalized();
    Eigen::Index k = 0;
    n.cwiseAbs().minCoeff(&k);
    const Eigen::Vector3d t1 = n.cross(Eigen::Vector3d::Unit(k)).normalized();
    const Eigen::Vector3d t2 = n.cross(t1);
    for (int j = 0; j < m; ++j) {
      const double a = 2 * pi * j / m;
      const Eigen::Vector3d f = n + mu * (std::cos(a) * t1 + std::sin(a) * t2);
      w.col(col).head<3>() = f;
      w.col(col).tail<3>() = torque_scale * pos[i].cross(f);
      ++col;
    }
    if (torsion > 0) {
      w.col(col).head<3>().setZero();
      w.col(col++).tail<3>() = torsion * n;
      w.col(col).head<3>().setZero();
      w.col(col++).tail<3>() = -torsion * n;
    }
  }
  return w;
}

/// k random contacts on the unit sphere with inward normals.
template <typename Rng>
Eigen::MatrixXd sphere_grasp(int k, Rng& rng, double mu, int m, double torsion) {
  std::normal_distribution<double> g;
  std::vector<Eigen::Vector3d> pos, nrm;
  for (int i = 0; i < k; ++i) {
    Eigen::Vector3d u(g(rng), g(rng), g(rng));
    u.normalize();
    pos.push_back(u);
    nrm.push_back(-u);
  }
  return wrench_set(pos, nrm, mu, m, torsion, 1.0);
}

}  // namespace test
}  // namespace graspkit
