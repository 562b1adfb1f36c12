// Counts the hull checker's errors over fixed families of hard inputs, for work on the merged
// facet structure (docs/known_hull_bugs.md, docs/quickhull.md step 7). Not a test: it asserts
// nothing and prints counts. Built only with -DGRASPKIT_BUILD_DIAGNOSTICS=ON:
//   build/<dir>/tests/hull_structure_report [noisy|float|b7|all|exact|qhull]
//  - noisy: near_coplanar_points (cube surfaces, noise 1e-13 ≈ 3 tol) in 4-D–6-D;
//  - float: quickhull<float, 6> of six seeded random grasp streams (25 grasps each);
//  - b7:    quickhull<double, 6> of float-rounded grasps, seeds 8128–8133 (40 each).
// Errors are counted by kind (ridge in 0 / 2 neighbours, coplanar neighbours, ...).
// exact: the same three families with QuickhullOptions::exact_facets, judged by the exact
// checker (support/exact_hull_checker.hpp); prints the number of failing sets.
// qhull: the b7 family's facet vertex sets against Qhull's (docs/verification.md 4e).

#include <cstdio>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "graspkit/geometry/quickhull.hpp"
#include "support/exact_hull_checker.hpp"
#include "support/hull_checker.hpp"
#include "support/point_sets.hpp"
#include "support/quickhull_diff.hpp"

namespace {

using graspkit::HullStatus;
using graspkit::test::HullCheckOptions;

std::map<std::string, int> g_kinds;

std::string kind_of(const std::string& line) {
  if (line.find("in 2 neighbours") != std::string::npos) return "ridge in 2 neighbours";
  if (line.find("in 0 neighbours") != std::string::npos) return "ridge in 0 neighbours";
  if (line.find("shared ridges") != std::string::npos) return "vertex on too few shared ridges";
  if (line.find("shares no ridge") != std::string::npos) return "neighbour shares no ridge";
  if (line.find("does not share a ridge") != std::string::npos) return "neighbour shares no flat";
  if (line.find("coplanar") != std::string::npos) return "coplanar neighbours";
  if (line.find("same hyperplane") != std::string::npos) return "same hyperplane";
  return "other";
}

/// Checker errors of one hull (0 if it passes), tallied by kind.
template <typename Hull>
int count_errors(const Eigen::MatrixXd& points, const Hull& hull) {
  HullCheckOptions o = graspkit::test::checker_options_for(points, hull);
  o.max_messages = 1 << 30;
  const auto r = graspkit::test::check_hull_object(points, hull, o);
  if (r) return 0;
  std::istringstream in(r.message());
  std::string line;
  int count = 0;
  while (std::getline(in, line)) {
    if (line.rfind("  - ", 0) != 0) continue;
    ++count;
    ++g_kinds[kind_of(line)];
  }
  return count;
}

void report(const char* family, int sets, int failing, long errors) {
  std::printf("%s: %d of %d sets fail the checker, %ld errors\n", family, failing, sets, errors);
  for (const auto& [k, v] : g_kinds) std::printf("    %s: %d\n", k.c_str(), v);
  g_kinds.clear();
}

void noisy() {
  struct Case {
    int dim, n;
    unsigned seed;
  };
  int failing = 0;
  long errors = 0;
  for (const Case c :
       {Case{4, 200, 1}, Case{4, 1000, 3}, Case{5, 100, 1}, Case{5, 300, 3}, Case{6, 120, 3}}) {
    std::mt19937 rng(c.seed);
    const Eigen::MatrixXd p = graspkit::test::near_coplanar_points(c.dim, c.n, rng, 1e-13);
    const auto hull = graspkit::quickhull<double, Eigen::Dynamic>(p);
    const int e = count_errors(p, hull);
    std::printf("  %d-D, %d points: %d facets, %d errors\n", c.dim, c.n, hull.num_facets(), e);
    failing += e > 0;
    errors += e;
  }
  report("noisy cube surfaces", 5, failing, errors);
}

/// Grasps 0..count-1 of the random_grasp() streams seeded seed0..seed0+5: quickhull<float, 6>
/// of the float wrenches (`in_float`) or quickhull<double, 6> of the float-rounded ones.
void grasp_family(const char* family, unsigned seed0, int count, bool in_float) {
  int sets = 0, failing = 0;
  long errors = 0;
  for (unsigned seed = seed0; seed < seed0 + 6; ++seed) {
    std::mt19937 rng{seed};
    for (int i = 0; i < count; ++i) {
      const auto g = graspkit::test::random_grasp(rng);
      const Eigen::Matrix<float, 6, Eigen::Dynamic> wf = g.wrenches.cast<float>();
      const Eigen::Matrix<double, 6, Eigen::Dynamic> wd = wf.cast<double>();
      int e = -1;
      if (in_float) {
        const auto hull = graspkit::quickhull<float, 6>(wf);
        if (hull.status() == HullStatus::kOk) e = count_errors(wd, hull);
      } else {
        const auto hull = graspkit::quickhull<double, 6>(wd);
        if (hull.status() == HullStatus::kOk) e = count_errors(wd, hull);
      }
      if (e < 0) continue;  // lower-dimensional within the tolerance
      ++sets;
      if (e > 0 && in_float)
        std::printf("  seed %u #%d (%s): %d errors\n", seed, i, g.description.c_str(), e);
      failing += e > 0;
      errors += e;
    }
  }
  report(family, sets, failing, errors);
}

/// The three families with exact facets, against the exact checker.
void exact_families() {
  graspkit::QuickhullOptions<double> od;
  od.exact_facets = true;
  graspkit::QuickhullOptions<float> of;
  of.exact_facets = true;
  int sets = 0, failing = 0;
  const auto judge = [&](const Eigen::MatrixXd& p, const auto& hull, const std::string& what) {
    if (hull.status() != HullStatus::kOk) return;
    ++sets;
    const auto r = graspkit::test::check_exact_hull_object(p, hull);
    if (!r) {
      ++failing;
      std::printf("  %s: %s\n", what.c_str(), r.message());
    }
  };
  for (const auto& [dim, n, seed] :
       {std::tuple{4, 200, 1u}, std::tuple{4, 1000, 3u}, std::tuple{5, 100, 1u},
        std::tuple{5, 300, 3u}, std::tuple{6, 120, 3u}}) {
    std::mt19937 rng(seed);
    const Eigen::MatrixXd p = graspkit::test::near_coplanar_points(dim, n, rng, 1e-13);
    judge(p, graspkit::quickhull<double, Eigen::Dynamic>(p, od), "noisy " + std::to_string(dim));
  }
  for (unsigned seed = 8128; seed < 8135; ++seed) {
    std::mt19937 rng{seed};
    for (int i = 0; i < 40; ++i) {
      const auto g = graspkit::test::random_grasp(rng);
      const Eigen::Matrix<float, 6, Eigen::Dynamic> wf = g.wrenches.cast<float>();
      const Eigen::MatrixXd wd = wf.cast<double>();
      const std::string what = "seed " + std::to_string(seed) + " #" + std::to_string(i);
      if (seed < 8134) judge(wd, graspkit::quickhull<double, 6>(wd, od), what + " (B7)");
      if (seed > 8128 && i < 25)
        judge(wd, graspkit::quickhull<float, 6>(wf, of), what + " (float)");
    }
  }
  std::printf("exact facets: %d of %d sets fail the exact checker\n", failing, sets);
}

/// B7 against Qhull: facet vertex sets (duplicates identified) of quickhull<double, 6> and
/// Qhull's merged hull of the same float-rounded grasps, seeds 8128-8133.
void b7_vs_qhull() {
  int sets = 0, differing = 0;
  long facets = 0, only_ours = 0, only_qhull = 0;
  for (unsigned seed = 8128; seed < 8134; ++seed) {
    std::mt19937 rng{seed};
    for (int i = 0; i < 40; ++i) {
      const auto g = graspkit::test::random_grasp(rng);
      const Eigen::Matrix<double, 6, Eigen::Dynamic> w = g.wrenches.cast<float>().cast<double>();
      const Eigen::MatrixXd wd = w;
      const auto hull = graspkit::quickhull<double, 6>(w);
      const graspkit::test::QhullHull q = graspkit::test::qhull_hull(wd);
      if (hull.status() != HullStatus::kOk || !q.ok()) continue;
      ++sets;
      const std::vector<int> rep = graspkit::test::detail::duplicate_representatives(wd);
      const auto ours = graspkit::test::detail::canonical_facet_sets(hull.facet_vertices(), rep);
      const auto theirs = graspkit::test::detail::canonical_facet_sets(q.facet_vertices, rep);
      facets += static_cast<long>(ours.size());
      long a = 0, b = 0;
      for (const auto& f : ours) a += theirs.count(f) ? 0 : 1;
      for (const auto& f : theirs) b += ours.count(f) ? 0 : 1;
      only_ours += a;
      only_qhull += b;
      if (a || b) {
        ++differing;
        std::printf("  seed %u #%d: %ld facets only ours, %ld only Qhull's\n", seed, i, a, b);
      }
    }
  }
  std::printf("B7 vs Qhull: %d of %d sets differ; %ld facets, %ld only ours, %ld only Qhull's\n",
              differing, sets, facets, only_ours, only_qhull);
}

}  // namespace

int main(int argc, char** argv) {
  const std::string what = argc > 1 ? argv[1] : "all";
  if (what == "noisy" || what == "all") noisy();
  if (what == "float" || what == "all") grasp_family("float grasp hulls", 8129, 25, true);
  if (what == "b7" || what == "all")
    grasp_family("double hulls of float-rounded grasps (B7)", 8128, 40, false);
  if (what == "exact") exact_families();
  if (what == "qhull") b7_vs_qhull();
  return 0;
}
