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
///     neighbour contains a ridge;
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

}  // namespace detail

/// Checks a hull of the columns of `points` (Dim × N). Facet f is `normals.col(f)ᵀ x ≤
/// offsets(f)` with vertex set `facet_vertices[f]` (sorted input indices) and neighbours
/// `facet_neighbors[f]` (facet indices); `vertices` are the sorted hull vertex indices.
/// @return AssertionSuccess, or a failure naming every violated property (facet, point, value).
template <typename DP, typename DN, typename DB>
[[nodiscard]] ::testing::AssertionResult check_hull(
    const Eigen::MatrixBase<DP>& points_in, const Eigen::MatrixBase<DN>& normals_in,
    const Eigen::MatrixBase<DB>& offsets_in, const std::vector<std::vector<int>>& facet_vertices,
    const std::vector<std::vector<int>>& facet_neighbors, const std::vector<int>& vertices,
    const HullCheckOptions& opt = {}) {
  const Eigen::MatrixXd points = points_in.template cast<double>();
  const Eigen::MatrixXd normals = normals_in.template cast<double>();
  const Eigen::VectorXd offsets = offsets_in.template cast<double>();
  const int dim = static_cast<int>(points.rows());
  const int n = static_cast<int>(points.cols());
  const int nf = static_cast<int>(normals.cols());
  const double tol = opt.tolerance;
  const double ctol = opt.coplanar_tolerance < 0 ? tol : opt.coplanar_tolerance;
  detail::CheckLog log(opt.max_messages);
  auto fail = [&]() {
    return ::testing::AssertionFailure()
           << "hull check failed (" << log.count() << " errors; Dim " << dim << ", " << n
           << " points, " << nf << " facets, " << vertices.size() << " vertices, tol " << tol
           << "):" << log.text();
  };

  // 1. shapes and indices
  if (normals.rows() != dim)
    log.add() << "normals have " << normals.rows() << " rows, expected " << dim;
  if (offsets.size() != nf)
    log.add() << "offsets has " << offsets.size() << " entries, expected " << nf;
  if (static_cast<int>(facet_vertices.size()) != nf)
    log.add() << "facet_vertices has " << facet_vertices.size() << " entries, expected " << nf;
  if (opt.check_adjacency && static_cast<int>(facet_neighbors.size()) != nf)
    log.add() << "facet_neighbors has " << facet_neighbors.size() << " entries, expected " << nf;
  if (nf < dim + 1)
    log.add() << "only " << nf << " facets; a full-dimensional hull has >= Dim+1 = " << dim + 1;
  if (log.count()) return fail();
  auto valid_sorted = [&](const std::vector<int>& s, int limit, const char* what, int owner) {
    for (std::size_t i = 0; i < s.size(); ++i) {
      if (s[i] < 0 || s[i] >= limit) {
        log.add() << what << " " << owner << " has out-of-range index " << s[i];
        return false;
      }
      if (i && s[i] <= s[i - 1]) {
        log.add() << what << " " << owner << " is not sorted/unique: " << detail::format_set(s);
        return false;
      }
    }
    return true;
  };
  bool indices_ok = valid_sorted(vertices, n, "vertex list", 0);
  for (int f = 0; f < nf; ++f) {
    indices_ok &= valid_sorted(facet_vertices[f], n, "vertex set of facet", f);
    if (opt.check_adjacency)
      indices_ok &= valid_sorted(facet_neighbors[f], nf, "neighbour list of facet", f);
  }
  if (!indices_ok) return fail();

  // 2. unit normals
  for (int f = 0; f < nf; ++f) {
    const double len = normals.col(f).norm();
    if (!(std::fabs(len - 1) <= opt.normal_tolerance))
      log.add() << "facet " << f << " normal has length " << len;
  }
  if (!offsets.allFinite()) log.add() << "offsets contain a non-finite value";
  if (log.count()) return fail();

  // 3. containment
  const Eigen::MatrixXd dist = (normals.transpose() * points).colwise() - offsets;  // F × N
  for (int f = 0; f < nf; ++f) {
    Eigen::Index j = 0;
    const double worst = dist.row(f).maxCoeff(&j);
    if (worst > tol) {
      log.add() << "point " << j << " is outside facet " << f << " by " << worst
                << " (n = " << normals.col(f).transpose() << ", b = " << offsets(f) << ")";
    }
  }

  // 4. support and facet dimension
  std::vector<int> facets_per_vertex(static_cast<std::size_t>(n), 0);
  for (int f = 0; f < nf; ++f) {
    const auto& fv = facet_vertices[f];
    for (int v : fv) {
      ++facets_per_vertex[static_cast<std::size_t>(v)];
      if (std::fabs(dist(f, v)) > tol)
        log.add() << "vertex " << v << " of facet " << f << " is off its plane by " << dist(f, v);
    }
    if (static_cast<int>(fv.size()) < dim) {
      log.add() << "facet " << f << " has " << fv.size() << " vertices, fewer than Dim = " << dim
                << ": " << detail::format_set(fv);
      continue;
    }
    Eigen::MatrixXd y(dim, static_cast<Eigen::Index>(fv.size()));
    for (std::size_t i = 0; i < fv.size(); ++i)
      y.col(static_cast<Eigen::Index>(i)) = points.col(fv[i]);
    const Eigen::VectorXd sv = detail::centred_singular_values(y);
    if (dim >= 2 && (sv.size() < dim - 1 || !(sv(dim - 2) > tol))) {
      log.add() << "facet " << f << " vertices " << detail::format_set(fv)
                << " do not span a (Dim-1)-flat: singular values " << sv.transpose();
    }
    if (!(dist.row(f).minCoeff() < -tol))
      log.add() << "facet " << f << " has no input point strictly inside its half-space";
  }

  // 7. vertex set
  {
    std::vector<int> uni;
    for (const auto& fv : facet_vertices) uni.insert(uni.end(), fv.begin(), fv.end());
    std::sort(uni.begin(), uni.end());
    uni.erase(std::unique(uni.begin(), uni.end()), uni.end());
    if (uni != vertices) {
      std::vector<int> only_list;
      std::vector<int> only_facets;
      std::set_difference(vertices.begin(), vertices.end(), uni.begin(), uni.end(),
                          std::back_inserter(only_list));
      std::set_difference(uni.begin(), uni.end(), vertices.begin(), vertices.end(),
                          std::back_inserter(only_facets));
      log.add() << "vertex list != union of facet vertex sets; on no facet: "
                << detail::format_set(only_list)
                << ", missing from the list: " << detail::format_set(only_facets);
    }
    for (int v : vertices) {
      if (facets_per_vertex[static_cast<std::size_t>(v)] < dim)
        log.add() << "vertex " << v << " lies on " << facets_per_vertex[static_cast<std::size_t>(v)]
                  << " facets, fewer than Dim = " << dim;
    }
  }
  if (opt.check_duplicate_planes && nf <= 4000) {
    for (int f = 0; f < nf; ++f) {
      for (int g = f + 1; g < nf; ++g) {
        if (std::fabs(offsets(f) - offsets(g)) <= tol &&
            (normals.col(f) - normals.col(g)).norm() <= opt.normal_tolerance) {
          bool same = true;  // same plane means every vertex of g on f's plane
          for (int v : facet_vertices[g]) same &= std::fabs(dist(f, v)) <= tol;
          if (same) log.add() << "facets " << f << " and " << g << " lie on the same hyperplane";
        }
      }
    }
  }

  // 5./6. adjacency
  if (opt.check_adjacency) {
    for (int f = 0; f < nf; ++f) {
      for (int g : facet_neighbors[f]) {
        if (g == f) {
          log.add() << "facet " << f << " is its own neighbour";
          continue;
        }
        if (!std::binary_search(facet_neighbors[g].begin(), facet_neighbors[g].end(), f))
          log.add() << "adjacency not symmetric: " << g << " in neighbours of " << f
                    << " but not vice versa";
        if (g > f) {
          // 6. not coplanar: some vertex of g strictly below f's plane, and vice versa
          double below_g = 0;
          for (int v : facet_vertices[g]) below_g = std::max(below_g, -dist(f, v));
          double below_f = 0;
          for (int v : facet_vertices[f]) below_f = std::max(below_f, -dist(g, v));
          if (below_g <= ctol || below_f <= ctol)
            log.add() << "adjacent facets " << f << " and " << g << " are coplanar (max depth "
                      << std::min(below_g, below_f) << " <= " << ctol
                      << ", n_f.n_g = " << normals.col(f).dot(normals.col(g)) << ")";
        }
      }
    }
    for (int f = 0; f < nf; ++f) {
      const auto& fv = facet_vertices[f];
      const int m = static_cast<int>(fv.size());
      if (m < dim || dim < 2) continue;
      std::vector<std::vector<int>> shared;
      for (int g : facet_neighbors[f]) {
        std::vector<int> s;
        std::set_intersection(fv.begin(), fv.end(), facet_vertices[g].begin(),
                              facet_vertices[g].end(), std::back_inserter(s));
        shared.push_back(std::move(s));
      }
      // Coordinates inside the facet's hyperplane.
      const Eigen::VectorXd nrm = normals.col(f).normalized();
      const Eigen::MatrixXd q = nrm.householderQr().householderQ();
      const Eigen::MatrixXd basis = q.rightCols(dim - 1);
      Eigen::MatrixXd y(dim - 1, m);
      for (int i = 0; i < m; ++i)
        y.col(i) = basis.transpose() * (points.col(fv[i]) - points.col(fv[0]));
      if (detail::binomial(m, dim - 1) <= opt.max_ridge_subsets) {
        const auto ridges = detail::enumerate_ridges(y, tol);
        std::vector<int> hits(shared.size(), 0);
        for (const auto& r_local : ridges) {
          std::vector<int> r;
          for (int i : r_local) r.push_back(fv[static_cast<std::size_t>(i)]);
          int count = 0;
          for (std::size_t k = 0; k < shared.size(); ++k) {
            if (detail::is_subset(r, shared[k])) {
              ++count;
              ++hits[k];
            }
          }
          if (count != 1) {
            log.add() << "ridge " << detail::format_set(r) << " of facet " << f << " is in "
                      << count << " neighbours (expected exactly 1)";
          }
        }
        for (std::size_t k = 0; k < shared.size(); ++k) {
          if (!hits[k])
            log.add() << "neighbour " << facet_neighbors[f][k] << " of facet " << f
                      << " shares no ridge with it (shared " << detail::format_set(shared[k])
                      << ")";
        }
      } else {
        for (std::size_t k = 0; k < shared.size(); ++k) {
          bool ok = static_cast<int>(shared[k].size()) >= dim - 1;
          if (ok && dim >= 3) {
            Eigen::MatrixXd z(dim, static_cast<Eigen::Index>(shared[k].size()));
            for (std::size_t i = 0; i < shared[k].size(); ++i)
              z.col(static_cast<Eigen::Index>(i)) = points.col(shared[k][i]);
            const Eigen::VectorXd sv = detail::centred_singular_values(z);
            ok = sv.size() >= dim - 2 && sv(dim - 3) > tol;
          }
          if (!ok)
            log.add() << "neighbour " << facet_neighbors[f][k] << " of facet " << f
                      << " does not share a ridge (shared " << detail::format_set(shared[k]) << ")";
        }
        // A vertex of the (Dim-1)-polytope conv(V_f) lies on >= Dim-1 of its ridges.
        for (int v : fv) {
          int count = 0;
          for (const auto& sk : shared)
            count += std::binary_search(sk.begin(), sk.end(), v) ? 1 : 0;
          if (count < dim - 1)
            log.add() << "vertex " << v << " of facet " << f << " is on " << count
                      << " shared ridges, fewer than Dim-1 = " << dim - 1
                      << " (a ridge without neighbour?)";
        }
      }
    }
  }
  if (log.count()) return fail();
  return ::testing::AssertionSuccess();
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
