#pragma once

/// @file
/// Differential comparison of a graspkit hull (any object with ConvexHull's accessors) with a
/// Qhull hull of the same points (support/qhull_oracle.hpp): facet hyperplanes matched by
/// normal and offset, vertex sets, min offset ε, force-closure verdict, volume. With
/// `exact_structure = false` (float, near-degenerate input) facets and vertices may differ
/// where the two tolerances disagree; then every unmatched vertex must lie within the
/// tolerance of the other hull's boundary and both hulls must contain each other's vertices.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "support/qhull_oracle.hpp"

namespace graspkit {
namespace test {

/// Tolerances of compare_with_qhull(); distances are relative to scale = max|x_ij|.
struct HullCompareOptions {
  double normal_tolerance = 1e-7;   ///< |n_g − n_q| for matched facets
  double offset_tolerance = 1e-9;   ///< |b_g − b_q| / scale for matched facets
  double epsilon_tolerance = 1e-9;  ///< |min b_g − min b_q| / scale
  double volume_tolerance = 1e-9;   ///< relative volume difference
  double verdict_margin = 1e-9;     ///< force closure iff ε > verdict_margin·scale
  bool exact_structure = true;      ///< require identical facet planes and vertex sets
  double distance_tolerance = 0;    ///< for the tolerant mode (absolute); 0: 1e-9·scale
  /// Accept Qhull-only vertices that lie on graspkit's boundary (Qhull's merged facets can keep
  /// non-extreme points as vertices, e.g. face centres of the 6-D grid {−1,0,1}^6); they are
  /// then ignored in the facet vertex-set comparison.
  bool allow_extra_qhull_vertices = false;
};

namespace detail {

/// max over facets of nᵀx − b (≤ 0 inside, ≈ 0 on the boundary).
inline double hull_signed_excess(const Eigen::MatrixXd& normals, const Eigen::VectorXd& offsets,
                                 const Eigen::VectorXd& x) {
  return ((normals.transpose() * x) - offsets).maxCoeff();
}

/// max over facets and over the columns of `points` of nᵀx − b (≤ tol when the hull contains
/// every point within tol).
inline double hull_max_excess(const Eigen::MatrixXd& normals, const Eigen::VectorXd& offsets,
                              const Eigen::MatrixXd& points) {
  return ((normals.transpose() * points).colwise() - offsets).maxCoeff();
}

inline std::string set_text(const std::vector<int>& s, std::size_t max_items = 20) {
  std::ostringstream os;
  os << "{";
  for (std::size_t i = 0; i < s.size() && i < max_items; ++i) os << (i ? " " : "") << s[i];
  if (s.size() > max_items) os << " ... (" << s.size() << ")";
  os << "}";
  return os.str();
}

/// For each column, the smallest index of a column with identical coordinates (exact
/// duplicates are interchangeable as hull vertices: Qhull keeps the first copy).
inline std::vector<int> duplicate_representatives(const Eigen::MatrixXd& points) {
  const int n = static_cast<int>(points.cols());
  std::vector<int> order(static_cast<std::size_t>(n));
  for (int j = 0; j < n; ++j) order[j] = j;
  auto less = [&](int a, int b) {
    for (Eigen::Index i = 0; i < points.rows(); ++i) {
      if (points(i, a) != points(i, b)) return points(i, a) < points(i, b);
    }
    return a < b;
  };
  std::sort(order.begin(), order.end(), less);
  std::vector<int> rep(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    const int j = order[k];
    rep[j] = (k > 0 && points.col(j) == points.col(order[k - 1])) ? rep[order[k - 1]] : j;
  }
  return rep;
}

inline std::vector<int> canonical(const std::vector<int>& s, const std::vector<int>& rep) {
  std::vector<int> r;
  r.reserve(s.size());
  for (int v : s) r.push_back(rep[static_cast<std::size_t>(v)]);
  std::sort(r.begin(), r.end());
  r.erase(std::unique(r.begin(), r.end()), r.end());
  return r;
}

/// The facet vertex lists made canonical() (duplicates identified), as a set: hulls that pick
/// different copies of a duplicated point compare equal.
inline std::set<std::vector<int>> canonical_facet_sets(const std::vector<std::vector<int>>& fv,
                                                       const std::vector<int>& rep) {
  std::set<std::vector<int>> out;
  for (const auto& f : fv) out.insert(canonical(f, rep));
  return out;
}

}  // namespace detail

/// Compares graspkit's `hull` of `points` (Dim × N, double, the exact values graspkit saw) with
/// Qhull's `q` of the same points. Both must be full-dimensional.
template <typename Hull>
[[nodiscard]] ::testing::AssertionResult compare_with_qhull(const Eigen::MatrixXd& points,
                                                            const Hull& hull, const QhullHull& q,
                                                            const HullCompareOptions& o = {}) {
  const double scale = std::max(points.cwiseAbs().maxCoeff(), 1e-300);
  if (!q.ok()) return ::testing::AssertionFailure() << "Qhull failed: " << q.message;
  if (static_cast<int>(hull.num_facets()) == 0) {
    return ::testing::AssertionFailure()
           << "graspkit hull has no facets (status " << static_cast<int>(hull.status()) << ")";
  }
  const Eigen::MatrixXd gn = hull.normals().template cast<double>();
  const Eigen::VectorXd gb = hull.offsets().template cast<double>();
  std::ostringstream err;
  int errors = 0;
  auto add = [&]() -> std::ostringstream& {
    ++errors;
    err << "\n  - ";
    return err;
  };

  // epsilon and verdict
  const double eg = gb.minCoeff();
  const double eq = q.origin_margin();
  if (!(std::fabs(eg - eq) <= o.epsilon_tolerance * scale)) {
    add() << "min offset differs: graspkit " << eg << " vs Qhull " << eq << " (diff " << eg - eq
          << ", allowed " << o.epsilon_tolerance * scale << ")";
  }
  const double vm = o.verdict_margin * scale;
  const bool fc_g = eg > vm;
  const bool fc_q = eq > vm;
  if (fc_g != fc_q && std::fabs(eq) > 2 * vm) {
    add() << "force-closure verdict differs: graspkit " << fc_g << " (eps " << eg << ") vs Qhull "
          << fc_q << " (eps " << eq << ")";
  }
  // volume
  if (q.volume > 0) {
    const double vg = static_cast<double>(hull.volume());
    if (!(std::fabs(vg - q.volume) <= o.volume_tolerance * q.volume)) {
      add() << "volume differs: graspkit " << vg << " vs Qhull " << q.volume << " (rel "
            << (vg - q.volume) / q.volume << ")";
    }
  }

  // Vertex indices modulo exact duplicates.
  const std::vector<int> rep = detail::duplicate_representatives(points);
  const std::vector<int> g_vertices = detail::canonical(hull.vertices(), rep);
  const std::vector<int> q_vertices = detail::canonical(q.vertices, rep);
  if (o.exact_structure) {
    // facet planes: sort graspkit facets by n(0) and search a window
    const int fg = static_cast<int>(gb.size());
    const int fq = q.num_facets();
    std::vector<int> order(static_cast<std::size_t>(fg));
    for (int f = 0; f < fg; ++f) order[f] = f;
    std::sort(order.begin(), order.end(), [&](int a, int b) { return gn(0, a) < gn(0, b); });
    std::vector<double> key(static_cast<std::size_t>(fg));
    for (int i = 0; i < fg; ++i) key[i] = gn(0, order[i]);
    std::vector<int> extra_q;  // Qhull-only vertices accepted as non-extreme
    if (o.allow_extra_qhull_vertices) {
      std::set_difference(q_vertices.begin(), q_vertices.end(), g_vertices.begin(),
                          g_vertices.end(), std::back_inserter(extra_q));
      for (int v : extra_q) {
        const double e = detail::hull_signed_excess(gn, gb, points.col(v));
        if (std::fabs(e) > 1e-9 * scale) {
          add() << "Qhull-only vertex " << v << " is not on graspkit's boundary (" << e << ")";
        }
      }
    }
    auto without_extra = [&](const std::vector<int>& s) {
      std::vector<int> r;
      std::set_difference(s.begin(), s.end(), extra_q.begin(), extra_q.end(),
                          std::back_inserter(r));
      return r;
    };
    std::vector<int> matched_g(static_cast<std::size_t>(fg), 0);
    std::vector<int> unmatched_q;
    // 1. combinatorial identity: same vertex set (modulo duplicates and accepted extras)
    std::map<std::vector<int>, int> g_by_vertices;
    for (int g = 0; g < fg; ++g)
      g_by_vertices[detail::canonical(hull.facet_vertices()[g], rep)] = g;
    std::vector<int> pending;
    for (int f = 0; f < fq; ++f) {
      const auto it =
          g_by_vertices.find(without_extra(detail::canonical(q.facet_vertices[f], rep)));
      if (it == g_by_vertices.end()) {
        pending.push_back(f);
        continue;
      }
      const int g = it->second;
      ++matched_g[g];
      if (!((gn.col(g) - q.normals.col(f)).norm() <= o.normal_tolerance &&
            std::fabs(gb(g) - q.offsets(f)) <= o.offset_tolerance * scale)) {
        add() << "facets with the same vertices (graspkit " << g << ", Qhull " << f
              << ") have different planes: |dn| = " << (gn.col(g) - q.normals.col(f)).norm()
              << ", db = " << gb(g) - q.offsets(f);
      }
    }
    // 2. the rest by the closest plane among unmatched graspkit facets
    for (int f : pending) {
      const double k0 = q.normals(0, f);
      auto lo = std::lower_bound(key.begin(), key.end(), k0 - o.normal_tolerance);
      int best = -1;
      double best_err = HUGE_VAL;
      for (auto it = lo; it != key.end() && *it <= k0 + o.normal_tolerance; ++it) {
        const int g = order[static_cast<std::size_t>(it - key.begin())];
        if (matched_g[g]) continue;
        const double dn = (gn.col(g) - q.normals.col(f)).norm();
        const double db = std::fabs(gb(g) - q.offsets(f)) / scale;
        if (dn <= o.normal_tolerance && db <= o.offset_tolerance && dn + db < best_err) {
          best = g;
          best_err = dn + db;
        }
      }
      if (best < 0) {
        unmatched_q.push_back(f);
        continue;
      }
      ++matched_g[best];
      add() << "facet plane matches (graspkit " << best << ", Qhull " << f
            << ") but vertex sets differ: " << detail::set_text(hull.facet_vertices()[best])
            << " vs " << detail::set_text(q.facet_vertices[f]);
    }
    std::vector<int> unmatched_g;
    for (int g = 0; g < fg; ++g) {
      if (matched_g[g] != 1) unmatched_g.push_back(g);
    }
    if (!unmatched_q.empty() || !unmatched_g.empty() || fg != fq) {
      add() << "facets differ: graspkit " << fg << ", Qhull " << fq << "; unmatched Qhull facets "
            << detail::set_text(unmatched_q) << ", unmatched/multiply matched graspkit facets "
            << detail::set_text(unmatched_g);
      for (std::size_t i = 0; i < unmatched_q.size() && i < 3; ++i) {
        const int f = unmatched_q[i];
        add() << "Qhull facet " << f << ": n = " << q.normals.col(f).transpose()
              << ", b = " << q.offsets(f) << ", vertices " << detail::set_text(q.facet_vertices[f]);
      }
      for (std::size_t i = 0; i < unmatched_g.size() && i < 3; ++i) {
        const int g = unmatched_g[i];
        add() << "graspkit facet " << g << ": n = " << gn.col(g).transpose() << ", b = " << gb(g)
              << ", vertices " << detail::set_text(hull.facet_vertices()[g]);
      }
    }
    if (g_vertices != without_extra(q_vertices)) {
      std::vector<int> only_g;
      std::vector<int> only_q;
      std::set_difference(g_vertices.begin(), g_vertices.end(), q_vertices.begin(),
                          q_vertices.end(), std::back_inserter(only_g));
      std::set_difference(q_vertices.begin(), q_vertices.end(), g_vertices.begin(),
                          g_vertices.end(), std::back_inserter(only_q));
      add() << "vertex sets differ: only graspkit " << detail::set_text(only_g) << ", only Qhull "
            << detail::set_text(only_q);
    }
  } else {
    const double dt = o.distance_tolerance > 0 ? o.distance_tolerance : 1e-9 * scale;
    // Each hull contains the other's vertices (within dt); unmatched vertices are on the
    // other's boundary (within dt).
    for (int v : q_vertices) {
      const double e = detail::hull_signed_excess(gn, gb, points.col(v));
      const bool shared = std::binary_search(g_vertices.begin(), g_vertices.end(), v);
      if (e > dt) add() << "Qhull vertex " << v << " is outside graspkit's hull by " << e;
      if (!shared && e < -dt) {
        add() << "Qhull vertex " << v << " is not a graspkit vertex and lies " << -e
              << " inside graspkit's hull";
      }
    }
    for (int v : g_vertices) {
      const double e = detail::hull_signed_excess(q.normals, q.offsets, points.col(v));
      const bool shared = std::binary_search(q_vertices.begin(), q_vertices.end(), v);
      if (e > dt) add() << "graspkit vertex " << v << " is outside Qhull's hull by " << e;
      if (!shared && e < -dt) {
        add() << "graspkit vertex " << v << " is not a Qhull vertex and lies " << -e
              << " inside Qhull's hull";
      }
    }
  }
  if (errors) {
    return ::testing::AssertionFailure()
           << "graspkit vs Qhull (" << points.rows() << "-D, " << points.cols() << " points, "
           << gb.size() << " vs " << q.num_facets() << " facets, scale " << scale
           << "):" << err.str();
  }
  return ::testing::AssertionSuccess();
}

}  // namespace test
}  // namespace graspkit
