// Exact hull checker (see exact_hull_checker.hpp): orientation signs only.

#include "support/exact_hull_checker.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <set>
#include <string>
#include <vector>

#include "graspkit/geometry/detail/exact_orient_nd.hpp"
#include "support/hull_checker.hpp"

namespace graspkit {
namespace test {
namespace {

/// `count` indices of `v` (points of the d x N `p`) that span a (count-1)-flat when the points
/// do: greedy pivoting on the centred coordinates in long double (the exact test is the
/// caller's).
std::vector<int> greedy_basis(const Eigen::MatrixXd& p, const std::vector<int>& v, int count) {
  using LD = long double;
  const int d = static_cast<int>(p.rows());
  const int m = static_cast<int>(v.size());
  std::vector<int> chosen{v[0]};
  std::vector<std::vector<LD>> dirs;
  for (int k = 1; k < count; ++k) {
    int best = -1;
    LD best_norm = -1;
    std::vector<LD> best_r;
    for (int i = 1; i < m; ++i) {
      if (std::find(chosen.begin(), chosen.end(), v[i]) != chosen.end()) continue;
      std::vector<LD> r(static_cast<std::size_t>(d));
      for (int j = 0; j < d; ++j) r[j] = static_cast<LD>(p(j, v[i])) - static_cast<LD>(p(j, v[0]));
      for (const auto& q : dirs) {
        LD dot = 0;
        for (int j = 0; j < d; ++j) dot += r[j] * q[j];
        for (int j = 0; j < d; ++j) r[j] -= dot * q[j];
      }
      LD nn = 0;
      for (int j = 0; j < d; ++j) nn += r[j] * r[j];
      if (nn > best_norm) {
        best_norm = nn;
        best = v[i];
        best_r = r;
      }
    }
    if (best < 0) break;
    chosen.push_back(best);
    const LD nrm = std::sqrt(best_norm);
    if (nrm > 0)
      for (auto& x : best_r) x /= nrm;
    dirs.push_back(best_r);
  }
  return chosen;
}

}  // namespace

::testing::AssertionResult check_exact_hull(const Eigen::MatrixXd& points,
                                            const Eigen::MatrixXd& normals,
                                            const Eigen::VectorXd& offsets,
                                            const std::vector<std::vector<int>>& facet_vertices,
                                            const std::vector<std::vector<int>>& facet_neighbors,
                                            const std::vector<int>& vertices, double plane_tol,
                                            int max_messages) {
  const int d = static_cast<int>(points.rows());
  const int n = static_cast<int>(points.cols());
  const int nf = static_cast<int>(facet_vertices.size());
  detail::CheckLog log(max_messages);
  const auto fail = [&]() {
    return ::testing::AssertionFailure()
           << "exact hull check failed (" << log.count() << " errors; Dim " << d << ", " << n
           << " points, " << nf << " facets, " << vertices.size() << " vertices):" << log.text();
  };
  if (d < 2 || d > 8 || normals.rows() != d || normals.cols() != nf || offsets.size() != nf ||
      static_cast<int>(facet_neighbors.size()) != nf) {
    log.add() << "shapes: normals " << normals.rows() << "x" << normals.cols() << ", offsets "
              << offsets.size() << ", neighbour lists " << facet_neighbors.size();
    return fail();
  }
  graspkit::detail::ExactOrientation eo;
  const auto orient = [&](const std::vector<int>& idx, int x) {
    const double* rows[9];
    for (int k = 0; k < d; ++k) rows[k] = points.col(idx[static_cast<std::size_t>(k)]).data();
    rows[d] = points.col(x).data();
    return eo.sign(d, rows);
  };
  // representative of each point's exact coordinates (duplicates share one)
  std::vector<int> rep(static_cast<std::size_t>(n));
  {
    std::vector<int> order(static_cast<std::size_t>(n));
    std::iota(order.begin(), order.end(), 0);
    const auto less = [&](int a, int b) {
      for (int i = 0; i < d; ++i)
        if (points(i, a) != points(i, b)) return points(i, a) < points(i, b);
      return a < b;
    };
    std::sort(order.begin(), order.end(), less);
    for (std::size_t t = 0; t < order.size(); ++t) {
      const int j = order[t];
      rep[static_cast<std::size_t>(j)] =
          (t > 0 && points.col(j) == points.col(order[t - 1])) ? rep[order[t - 1]] : j;
    }
  }
  std::vector<std::vector<int>> basis(static_cast<std::size_t>(nf));
  std::vector<int> witness(static_cast<std::size_t>(nf), -1);
  std::vector<std::vector<int>> on(static_cast<std::size_t>(nf));  // points exactly on H_f
  std::vector<char> good(static_cast<std::size_t>(nf), 0);
  std::vector<double> pool;
  std::vector<int> sign(static_cast<std::size_t>(n));  // of each point against one H_f
  for (int f = 0; f < nf; ++f) {
    const auto& v = facet_vertices[f];
    bool ok = static_cast<int>(v.size()) >= d && std::is_sorted(v.begin(), v.end()) &&
              std::adjacent_find(v.begin(), v.end()) == v.end();
    for (const int x : v) ok = ok && x >= 0 && x < n;
    if (!ok) {
      log.add() << "facet " << f << " vertex list " << detail::format_set(v)
                << " is not a sorted, unique list of >= Dim input indices";
      continue;
    }
    basis[f] = greedy_basis(points, v, d);
    // every point against H_f: the cofactors of the basis rows once, then d + 1 scalings
    const double* brows[9];
    for (int k = 0; k < d; ++k) brows[k] = points.col(basis[f][static_cast<std::size_t>(k)]).data();
    pool.clear();
    eo.cofactors(d, brows, &pool);
    int s_in = 0;
    for (int x = 0; x < n; ++x) {
      brows[d] = points.col(x).data();
      int s = 0;  // (a row of the determinant itself: 0)
      if (std::find(basis[f].begin(), basis[f].end(), x) == basis[f].end()) {
        s = graspkit::detail::ExactOrientation::filtered_sign(d, brows);
        if (s == 0) s = eo.cofactor_sign(d, pool.data(), brows[d]);
      }
      sign[static_cast<std::size_t>(x)] = s;
      if (s != 0 && s_in == 0) {
        s_in = s;
        witness[f] = x;
      }
    }
    if (s_in == 0) {
      log.add() << "facet " << f << ": vertices " << detail::format_set(basis[f])
                << " do not span a hyperplane (exact)";
      continue;
    }
    good[f] = 1;
    for (int x = 0; x < n; ++x) {
      if (sign[static_cast<std::size_t>(x)] == 0) {
        on[f].push_back(x);
      } else if (sign[static_cast<std::size_t>(x)] != s_in) {
        log.add() << "point " << x << " lies strictly outside facet " << f << " (exact)";
      }
    }
    for (const int x : v)
      if (!std::binary_search(on[f].begin(), on[f].end(), x))
        log.add() << "vertex " << x << " of facet " << f << " is not on its hyperplane (exact)";
    // the reported plane
    const Eigen::VectorXd nrm = normals.col(f);
    if (!(std::abs(nrm.norm() - 1) <= 1e-6)) log.add() << "facet " << f << ": |n| = " << nrm.norm();
    for (const int x : v) {
      const double r = nrm.dot(points.col(x)) - offsets(f);
      if (!(std::abs(r) <= plane_tol))
        log.add() << "vertex " << x << " of facet " << f << " is " << r << " off its plane";
    }
    double deepest = 0;
    for (int x = 0; x < n; ++x) {
      const double r = nrm.dot(points.col(x)) - offsets(f);
      deepest = std::min(deepest, r);
      if (r > plane_tol) log.add() << "point " << x << " is " << r << " above facet " << f;
    }
    if (!(deepest < 0)) log.add() << "facet " << f << ": normal points inward or no depth";
  }
  // 3. vertices: no other point on every facet hyperplane through the point
  std::vector<std::vector<int>> through(static_cast<std::size_t>(n));
  for (int f = 0; f < nf; ++f)
    for (const int x : on[f]) through[static_cast<std::size_t>(x)].push_back(f);
  std::set<int> expected;  // representatives of the polytope's vertices
  for (int x = 0; x < n; ++x) {
    const auto& t = through[static_cast<std::size_t>(x)];
    if (t.empty() || rep[x] != x) continue;
    std::vector<int> common;
    for (const int y : on[t[0]])
      if (rep[y] != rep[x]) common.push_back(y);
    for (std::size_t i = 1; i < t.size() && !common.empty(); ++i) {
      std::vector<int> keep;
      for (const int y : common)
        if (std::binary_search(on[t[i]].begin(), on[t[i]].end(), y)) keep.push_back(y);
      common.swap(keep);
    }
    if (common.empty()) expected.insert(x);
  }
  std::set<int> listed;  // representatives of vertices()
  for (const int x : vertices) {
    if (x < 0 || x >= n) {
      log.add() << "vertex index " << x << " out of range";
      continue;
    }
    if (!listed.insert(rep[x]).second) log.add() << "vertex " << x << " listed twice (duplicate)";
    if (!expected.count(rep[x])) log.add() << "point " << x << " is listed but is no vertex";
  }
  for (const int x : expected)
    if (!listed.count(x)) log.add() << "point " << x << " is a vertex of the hull but not listed";
  std::set<int> in_facets;
  for (int f = 0; f < nf; ++f) {
    std::set<int> reps;
    for (const int x : facet_vertices[f]) {
      if (x < 0 || x >= n) continue;
      in_facets.insert(x);
      if (!reps.insert(rep[x]).second)
        log.add() << "facet " << f << " lists the coordinates of point " << x << " twice";
    }
    if (!good[f]) continue;
    for (const int x : on[f])
      if (expected.count(rep[x]) && !reps.count(rep[x]))
        log.add() << "vertex " << x << " lies on facet " << f << " but is not in its list";
    for (const int x : facet_vertices[f])
      if (!expected.count(rep[x]))
        log.add() << "point " << x << " of facet " << f << " is no vertex";
  }
  if (std::vector<int>(in_facets.begin(), in_facets.end()) != vertices)
    log.add() << "vertices() is not the union of the facet vertex lists";
  // 4./5. adjacency and ridges
  for (int f = 0; f < nf; ++f) {
    const auto& nb = facet_neighbors[f];
    if (!std::is_sorted(nb.begin(), nb.end()) ||
        std::adjacent_find(nb.begin(), nb.end()) != nb.end())
      log.add() << "neighbour list of facet " << f << " is not sorted and unique";
    for (const int g : nb) {
      if (g < 0 || g >= nf || g == f) {
        log.add() << "facet " << f << " has neighbour " << g;
        continue;
      }
      if (!std::binary_search(facet_neighbors[g].begin(), facet_neighbors[g].end(), f))
        log.add() << "adjacency not symmetric: " << g << " in neighbours of " << f;
      if (good[f] && good[g] && g > f) {
        bool off = false;
        for (const int x : facet_vertices[g])
          off = off || !std::binary_search(on[f].begin(), on[f].end(), x);
        if (!off) log.add() << "adjacent facets " << f << " and " << g << " are coplanar (exact)";
      }
    }
    if (!good[f]) continue;
    const auto& v = facet_vertices[f];
    const int m = static_cast<int>(v.size());
    if (detail::binomial(m, d - 1) > 1000) {
      // too many subsets: every neighbour shares a (Dim-2)-flat (Dim-1 of the shared points
      // and the apex span a hyperplane) and every vertex is on >= Dim-1 shared ridges
      std::vector<int> on_ridges(static_cast<std::size_t>(m), 0);
      for (const int g : nb) {
        if (g < 0 || g >= nf) continue;
        std::vector<int> shared;
        std::set_intersection(v.begin(), v.end(), facet_vertices[g].begin(),
                              facet_vertices[g].end(), std::back_inserter(shared));
        for (std::size_t i = 0; i < v.size(); ++i)
          on_ridges[i] += std::binary_search(shared.begin(), shared.end(), v[i]) ? 1 : 0;
        bool spans = false;
        if (static_cast<int>(shared.size()) >= d - 1) {
          std::vector<int> b = greedy_basis(points, shared, d - 1);
          b.push_back(witness[f]);
          for (std::size_t i = 0; i < v.size() && !spans && b.size() == std::size_t(d); ++i)
            spans = orient(b, v[i]) != 0;
        }
        if (!spans)
          log.add() << "neighbour " << g << " of facet " << f << " shares no (Dim-2)-flat (exact)";
      }
      for (std::size_t i = 0; i < v.size(); ++i)
        if (on_ridges[i] < d - 1)
          log.add() << "vertex " << v[i] << " of facet " << f << " is on " << on_ridges[i]
                    << " shared ridges, fewer than Dim-1";
      continue;
    }
    std::set<std::vector<int>> ridges;
    std::vector<int> pick(static_cast<std::size_t>(d - 1));
    std::iota(pick.begin(), pick.end(), 0);
    std::vector<int> rows(static_cast<std::size_t>(d));
    while (true) {
      for (int k = 0; k < d - 1; ++k) rows[k] = v[static_cast<std::size_t>(pick[k])];
      rows[d - 1] = witness[f];
      int pos = 0, neg = 0;
      std::vector<int> ridge;
      const double* rr[9];
      for (int k = 0; k < d; ++k) rr[k] = points.col(rows[static_cast<std::size_t>(k)]).data();
      bool have_cofactors = false;  // computed at the first undecided filter
      for (const int x : v) {
        rr[d] = points.col(x).data();
        // (a row of the determinant itself: 0)
        if (std::find(rows.begin(), rows.end() - 1, x) != rows.end() - 1) {
          ridge.push_back(x);
          continue;
        }
        int s = graspkit::detail::ExactOrientation::filtered_sign(d, rr);
        if (s == 0) {
          if (!have_cofactors) {
            pool.clear();
            eo.cofactors(d, rr, &pool);
            have_cofactors = true;
          }
          s = eo.cofactor_sign(d, pool.data(), rr[d]);
        }
        pos += s > 0;
        neg += s < 0;
        if (s == 0) ridge.push_back(x);
      }
      if ((pos == 0) != (neg == 0)) ridges.insert(ridge);
      int k = d - 2;
      while (k >= 0 && pick[k] == m - (d - 1) + k) --k;
      if (k < 0) break;
      ++pick[k];
      for (int j = k + 1; j < d - 1; ++j) pick[j] = pick[j - 1] + 1;
    }
    std::vector<int> hits(nb.size(), 0);
    for (const auto& r : ridges) {
      int count = 0;
      for (std::size_t k = 0; k < nb.size(); ++k) {
        const int g = nb[k];
        if (g < 0 || g >= nf) continue;
        if (std::includes(facet_vertices[g].begin(), facet_vertices[g].end(), r.begin(), r.end())) {
          ++count;
          ++hits[k];
        }
      }
      if (count != 1)
        log.add() << "ridge " << detail::format_set(r) << " of facet " << f << " is in " << count
                  << " neighbours (exact; expected exactly 1)";
    }
    for (std::size_t k = 0; k < nb.size(); ++k)
      if (!hits[k]) log.add() << "neighbour " << nb[k] << " of facet " << f << " shares no ridge";
  }
  if (log.count()) return fail();
  return ::testing::AssertionSuccess();
}

}  // namespace test
}  // namespace graspkit
