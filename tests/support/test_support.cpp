// Non-template test helpers, compiled once into the graspkit_test_support library (see
// tests/CMakeLists.txt) instead of in every test that includes their headers. The heavy class
// templates come from graspkit_test_instances, as in the tests themselves.

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "quickhull_test_util.hpp"
#include "support/extern_templates.hpp"
#include "support/hull_checker.hpp"
#include "support/quickhull_diff.hpp"

namespace graspkit {
namespace test {
namespace detail {

std::string format_set(const std::vector<int>& s) {
  std::ostringstream os;
  os << "{";
  for (std::size_t i = 0; i < s.size(); ++i) os << (i ? " " : "") << s[i];
  os << "}";
  return os.str();
}

/// Singular values of the centred columns of `y` (k × m), descending.
Eigen::VectorXd centred_singular_values(const Eigen::MatrixXd& y) {
  if (y.cols() < 2) return Eigen::VectorXd::Zero(0);
  const Eigen::MatrixXd d = y.rightCols(y.cols() - 1).colwise() - y.col(0);
  return Eigen::JacobiSVD<Eigen::MatrixXd>(d).singularValues();
}

bool is_subset(const std::vector<int>& small, const std::vector<int>& big) {
  return std::includes(big.begin(), big.end(), small.begin(), small.end());
}

long long binomial(long long n, long long k) {
  if (k < 0 || k > n) return 0;
  long long r = 1;
  for (long long i = 1; i <= k; ++i) {
    r = r * (n - k + i) / i;
    if (r > (1LL << 50)) return r;
  }
  return r;
}

/// Ridges of conv(y) for points y (k × m) in R^k, k ≥ 1: sets of column indices lying on a
/// supporting (k−1)-plane that is spanned by k affinely independent columns.
std::set<std::vector<int>> enumerate_ridges(const Eigen::MatrixXd& y, double tol) {
  std::set<std::vector<int>> ridges;
  const int k = static_cast<int>(y.rows());
  const int m = static_cast<int>(y.cols());
  std::vector<int> idx(static_cast<std::size_t>(k));
  for (int i = 0; i < k; ++i) idx[static_cast<std::size_t>(i)] = i;
  if (k > m) return ridges;
  while (true) {
    Eigen::VectorXd normal(k);
    bool independent = true;
    if (k == 1) {
      normal(0) = 1;
    } else {
      Eigen::MatrixXd d(k, k - 1);
      for (int i = 1; i < k; ++i) d.col(i - 1) = y.col(idx[i]) - y.col(idx[0]);
      Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(d);
      independent = std::fabs(qr.matrixR()(k - 2, k - 2)) > tol;
      normal = qr.householderQ() * Eigen::VectorXd::Unit(k, k - 1);
    }
    if (independent) {
      const double c = normal.dot(y.col(idx[0]));
      const Eigen::VectorXd s = (normal.transpose() * y).transpose().array() - c;
      if (s.maxCoeff() <= tol || s.minCoeff() >= -tol) {
        std::vector<int> on;
        for (int i = 0; i < m; ++i) {
          if (std::fabs(s(i)) <= tol) on.push_back(i);
        }
        ridges.insert(on);
      }
    }
    // next combination
    int i = k - 1;
    while (i >= 0 && idx[static_cast<std::size_t>(i)] == m - k + i) --i;
    if (i < 0) break;
    ++idx[static_cast<std::size_t>(i)];
    for (int j = i + 1; j < k; ++j)
      idx[static_cast<std::size_t>(j)] = idx[static_cast<std::size_t>(j - 1)] + 1;
  }
  return ridges;
}

::testing::AssertionResult check_hull_double(const Eigen::MatrixXd& points,
                                             const Eigen::MatrixXd& normals,
                                             const Eigen::VectorXd& offsets,
                                             const std::vector<std::vector<int>>& facet_vertices,
                                             const std::vector<std::vector<int>>& facet_neighbors,
                                             const std::vector<int>& vertices,
                                             const HullCheckOptions& opt) {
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
    for (int f = 0; f < nf && opt.check_ridges; ++f) {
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

}  // namespace detail

void random_grasps_vs_qhull(unsigned seed, int begin, int end) {
  std::mt19937 rng{seed};
  for (int i = 0; i < end; ++i) {
    const TestGrasp g = random_grasp(rng);
    if (i < begin || !run_case(i)) continue;
    expect_grasp_matches_qhull<double>(g.wrenches, g.description + " #" + std::to_string(i), {});
  }
}

std::vector<BruteFacet> brute_force_facets(const Eigen::MatrixXd& points, double tol) {
  const int d = static_cast<int>(points.rows());
  const int n = static_cast<int>(points.cols());
  std::vector<BruteFacet> out;
  std::vector<int> idx(static_cast<std::size_t>(d));
  std::function<void(int, int)> rec = [&](int start, int depth) {
    if (depth == d) {
      Eigen::MatrixXd e(d, d - 1);
      for (int k = 1; k < d; ++k) e.col(k - 1) = points.col(idx[k]) - points.col(idx[0]);
      Eigen::JacobiSVD<Eigen::MatrixXd> svd(e.transpose(), Eigen::ComputeFullV);
      const Eigen::VectorXd sv = svd.singularValues();
      if (d > 1 && sv(d - 2) <= 1e-9 * std::max(1.0, sv(0))) return;
      Eigen::VectorXd nrm = svd.matrixV().col(d - 1);
      double b = nrm.dot(points.col(idx[0]));
      const Eigen::VectorXd dist = (nrm.transpose() * points).transpose().array() - b;
      if (dist.maxCoeff() > tol) {
        if (dist.minCoeff() < -tol) return;
        nrm = -nrm;
        b = -b;
      }
      for (const auto& f : out)
        if ((f.normal - nrm).norm() < 1e-7 && std::abs(f.offset - b) < 1e-7) return;
      BruteFacet f;
      f.normal = nrm;
      f.offset = b;
      for (int j = 0; j < n; ++j)
        if (std::abs(nrm.dot(points.col(j)) - b) <= tol) f.on_plane.push_back(j);
      out.push_back(f);
      return;
    }
    for (int i = start; i < n; ++i) {
      idx[static_cast<std::size_t>(depth)] = i;
      rec(i + 1, depth + 1);
    }
  };
  rec(0, 0);
  return out;
}

}  // namespace test
}  // namespace graspkit
