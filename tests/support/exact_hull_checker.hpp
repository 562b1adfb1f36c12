#pragma once

/// @file
/// Exact validity checker for a hull whose facets claim to be the exact facets of the input's
/// convex hull (QuickhullOptions::exact_facets). Every decision is an exact orientation sign
/// (graspkit::detail::ExactOrientation, itself tested against an integer oracle in
/// quickhull_exact_nd_test); no tolerance and no hull code. For each facet f with vertex
/// list V_f it checks:
///  1. V_f has at least Dim points, sorted and unique, and Dim of them span a hyperplane H_f;
///  2. every vertex of V_f lies exactly on H_f, every input point on H_f or on the side of an
///     input point strictly off it (containment), and the reported unit normal points away
///     from the points off H_f and reproduces the offset at V_f (double, within `plane_tol`);
///  3. V_f is exactly the set of polytope vertices on H_f: a point is a vertex of the polytope
///     iff no other point lies on every facet hyperplane through it (the facets through a
///     point in the relative interior of a face of dimension >= 1 all contain that face's
///     vertices); vertices() is the union of the V_f;
///  4. ridges: every (Dim-2)-face of conv(V_f) — a (Dim-1)-subset of V_f spanning a
///     (Dim-2)-flat inside H_f with all of V_f on one side of it, decided by orientations
///     with a point off H_f as apex — is contained in the vertex list of exactly one
///     neighbour, and every neighbour contains one; adjacency is symmetric without self-loops;
///  5. adjacent facets are not coplanar: some vertex of g lies strictly off H_f.
/// Cost: O(F · N) orientations for 2 and 3 and C(|V_f|, Dim-1) · |V_f| for 4.

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <vector>

namespace graspkit {
namespace test {

/// Checks facet vertex lists, adjacency and vertices exactly (see the file comment);
/// `plane_tol` bounds |n_fᵀv − b_f| for v in V_f and the unit-length error of n_f.
::testing::AssertionResult check_exact_hull(const Eigen::MatrixXd& points,
                                            const Eigen::MatrixXd& normals,
                                            const Eigen::VectorXd& offsets,
                                            const std::vector<std::vector<int>>& facet_vertices,
                                            const std::vector<std::vector<int>>& facet_neighbors,
                                            const std::vector<int>& vertices, double plane_tol,
                                            int max_messages = 8);

/// check_exact_hull() on a ConvexHull; plane_tol = 64 · eps(Scalar) · Dim · max|x|.
template <typename Hull>
::testing::AssertionResult check_exact_hull_object(const Eigen::MatrixXd& points,
                                                   const Hull& hull) {
  using Scalar = typename std::decay_t<decltype(hull.offsets())>::Scalar;
  const double scale = points.size() ? points.cwiseAbs().maxCoeff() : 1.0;
  const double tol = 64.0 * static_cast<double>(std::numeric_limits<Scalar>::epsilon()) *
                     static_cast<double>(points.rows()) * (scale > 0 ? scale : 1.0);
  return check_exact_hull(points, hull.normals().template cast<double>(),
                          hull.offsets().template cast<double>(), hull.facet_vertices(),
                          hull.facet_neighbors(), hull.vertices(), tol);
}

}  // namespace test
}  // namespace graspkit
