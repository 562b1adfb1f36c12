#pragma once

/// @file
/// Independent validity checker for a convex hull given as facet hyperplanes `nᵀx ≤ b` (unit
/// normals as columns), facet vertex sets, facet adjacency and a vertex set, against the input
/// points. It uses only Eigen and brute force (no hull code), so it can judge graspkit's
/// Quickhull and Qhull alike.
///
/// Checks (all with one absolute distance tolerance `tol`):
///  1. shapes and index ranges; sorted, duplicate-free vertex lists;
///  2. unit normals (|‖n‖ − 1| ≤ normal_tolerance);
///  3. containment: nᵀx ≤ b + tol for every input point and facet;
///  4. support: every facet vertex lies on its plane (|nᵀv − b| ≤ tol); a facet has ≥ Dim
///     vertices spanning a (Dim−1)-flat (Dim−1 singular values of the centred vertices > tol);
///     a point strictly inside each facet's half-space exists (the facet is not the whole hull);
///  5. closed adjacency: neighbour lists symmetric, no self-loops or duplicates; every ridge of
///     every facet — the (Dim−2)-faces of conv(facet vertices), enumerated by brute force inside
///     the facet's hyperplane — is contained in the vertex set of exactly one neighbour, and every
///     neighbour contains a ridge (this ridge part is skipped with `check_ridges = false`);
///  6. local convexity: for adjacent f, g some vertex of g lies strictly below f's plane by more
///     than coplanar_tolerance (not coplanar; "not reflex" is implied by 3);
///  7. vertex set = union of facet vertex sets; each vertex lies on ≥ Dim facets; non-vertex
///     points are inside (3.); no two facets share one hyperplane (for F ≤ 4000).
///
/// Ridge enumeration costs C(m, Dim−1)·m per facet with m vertices; facets above
/// `max_ridge_subsets` fall back to a weaker check (every neighbour shares a (Dim−2)-flat and
/// every facet vertex lies on ≥ Dim−1 of those shared ridges).

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace graspkit {
namespace test {

/// Tolerances and limits of check_hull().
struct HullCheckOptions {
  double tolerance = 1e-9;         ///< absolute distance tolerance (see default_check_tolerance)
  double normal_tolerance = 1e-6;  ///< allowed |‖n‖ − 1|
  double coplanar_tolerance = -1;  ///< < 0: use `tolerance`
  bool check_adjacency = true;     ///< checks 5 and 6 (needs facet_neighbors)
  /// The ridge part of check 5 (each ridge in exactly one neighbour, each neighbour shares a
  /// ridge). Off only for the tolerance-merged structure of inputs with features thinner than
  /// ~100 tol, where no grouping within tol meets it (docs/quickhull.md, "Structure
  /// guarantees"); those inputs are judged exactly with `exact_facets` instead.
  bool check_ridges = true;
  bool check_duplicate_planes = true;
  long long max_ridge_subsets = 500;
  int max_messages = 8;  ///< errors listed in the failure message
};

/// A tolerance that scales with the data: k · eps · √Dim · max|coordinate| (k = 1e4 double or
/// 1e3 float... callers pass eps of their scalar type).
template <typename Derived>
[[nodiscard]] double default_check_tolerance(const Eigen::MatrixBase<Derived>& points,
                                             double epsilon, double factor = 1e4) {
  const double scale = points.size() ? static_cast<double>(points.cwiseAbs().maxCoeff()) : 1.0;
  return factor * epsilon * std::sqrt(static_cast<double>(points.rows())) *
         (scale > 0 ? scale : 1.0);
}

namespace detail {

class CheckLog {
 public:
  explicit CheckLog(int max_messages) : max_(max_messages) {}
  std::ostringstream& add() {
    ++count_;
    if (count_ <= max_) {
      os_ << "\n  - ";
      return os_;
    }
    sink_.str("");
    return sink_;
  }
  int count() const { return count_; }
  std::string text() const {
    std::string s = os_.str();
    if (count_ > max_) s += "\n  ... and " + std::to_string(count_ - max_) + " more";
    return s;
  }

 private:
  int max_;
  int count_ = 0;
  std::ostringstream os_;
  std::ostringstream sink_;
};

// Defined once in support/test_support.cpp (compiled into the graspkit_test_support library,
// so the SVD / QR instantiations are not repeated in every test translation unit).
std::string format_set(const std::vector<int>& s);

/// Singular values of the centred columns of `y` (k × m), descending.
Eigen::VectorXd centred_singular_values(const Eigen::MatrixXd& y);

bool is_subset(const std::vector<int>& small, const std::vector<int>& big);

long long binomial(long long n, long long k);

/// Ridges of conv(y) for points y (k × m) in R^k, k ≥ 1: sets of column indices lying on a
/// supporting (k−1)-plane that is spanned by k affinely independent columns.
std::set<std::vector<int>> enumerate_ridges(const Eigen::MatrixXd& y, double tol);

/// check_hull() on double data (the implementation; see check_hull below).
::testing::AssertionResult check_hull_double(const Eigen::MatrixXd& points,
                                             const Eigen::MatrixXd& normals,
                                             const Eigen::VectorXd& offsets,
                                             const std::vector<std::vector<int>>& facet_vertices,
                                             const std::vector<std::vector<int>>& facet_neighbors,
                                             const std::vector<int>& vertices,
                                             const HullCheckOptions& opt);

}  // namespace detail

/// Checks a hull of the columns of `points` (Dim × N). Facet f is `normals.col(f)ᵀ x ≤
/// offsets(f)` with vertex set `facet_vertices[f]` (sorted input indices) and neighbours
/// `facet_neighbors[f]` (facet indices); `vertices` are the sorted hull vertex indices.
/// @return AssertionSuccess, or a failure naming every violated property (facet, point, value).
template <typename DP, typename DN, typename DB>
[[nodiscard]] ::testing::AssertionResult check_hull(
    const Eigen::MatrixBase<DP>& points, const Eigen::MatrixBase<DN>& normals,
    const Eigen::MatrixBase<DB>& offsets, const std::vector<std::vector<int>>& facet_vertices,
    const std::vector<std::vector<int>>& facet_neighbors, const std::vector<int>& vertices,
    const HullCheckOptions& opt = {}) {
  // Everything is checked in double, by one non-template function (tests/support/test_support.cpp).
  return detail::check_hull_double(points.template cast<double>(), normals.template cast<double>(),
                                   offsets.template cast<double>(), facet_vertices, facet_neighbors,
                                   vertices, opt);
}

/// check_hull() on any hull object with graspkit's ConvexHull accessors (normals(), offsets(),
/// facet_vertices(), facet_neighbors(), vertices()).
template <typename DP, typename Hull>
[[nodiscard]] ::testing::AssertionResult check_hull_object(const Eigen::MatrixBase<DP>& points,
                                                           const Hull& hull,
                                                           const HullCheckOptions& opt = {}) {
  return check_hull(points, hull.normals(), hull.offsets(), hull.facet_vertices(),
                    hull.facet_neighbors(), hull.vertices(), opt);
}

}  // namespace test
}  // namespace graspkit
