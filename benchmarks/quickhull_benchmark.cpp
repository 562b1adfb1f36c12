// graspkit's Quickhull (and the quality API built on it) against Qhull 2020.2 (reentrant
// libqhull_r) in the same binary. Qhull is called the way a careful C++ user would: one qhT per
// call, default options ("qhull": merged facets, Qx from 5-D), messages to /dev/null, facet
// offsets read directly from the facet list (no output structures built). Inputs are built once,
// outside the timed loops, with fixed seeds (tests/support/point_sets.hpp).
//
//   build-oracle/benchmarks/quickhull_benchmark --benchmark_min_time=0.2
//
// Families (the argument indexes the input table, the label names it):
//   Eps_*      : Ferrari–Canny ε (min facet offset) and force-closure verdict of 6-D sets
//                (Quickhull, origin_query exact ε and early-exit verdict, quality API)
//   Hull3D_*   : full 3-D hull of 10^3..10^6 points (ball, sphere, cube, and a cube surface
//                with Gaussian noise 1e-13, nearly coplanar at the hull tolerance, bug B8 of
//                docs/known_hull_bugs.md); Hull3D_Graspkit reuses a workspace,
//                Hull3D_GraspkitOneShot calls quickhull() (a fresh one per hull),
//                Hull3D_GraspkitInputOrder keeps the input order (no Morton order)
//   HullMesh_* : full 3-D hull of the vertices of five YCB meshes (../shared/meshes; skipped
//                with an error message when absent)
//   HullCylinder_* : full 3-D hull of two rims of N/2 cocircular points each, at random
//                angles (seed 3), at the same angles (a prism, as a mesh of a can), or at
//                random angles under a rotation; the input on which the Quickhull order is
//                quadratic (docs/quickhull.md, "Insertion order"); Qhull only up to 8000
//                points (it takes 8.6 s on 2·10^4)

#include <benchmark/benchmark.h>

#include <cmath>
#include <iterator>
#include <limits>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "graspkit/geometry/origin_query.hpp"
#include "graspkit/geometry/quickhull.hpp"
#include "graspkit/quality/ferrari_canny.hpp"
#include "graspkit/quality/force_closure.hpp"
#include "graspkit/quality/quality_workspace.hpp"
#include "support/obj_vertices.hpp"
#include "support/point_sets.hpp"
#include "support/qhull_oracle.hpp"

namespace {

using graspkit::test::ball_points;
using graspkit::test::cube_points;
using graspkit::test::noisy_cube_surface_points;
using graspkit::test::sphere_points;
using Wrenches = Eigen::Matrix<double, 6, Eigen::Dynamic>;

struct Case {
  std::string name;
  Wrenches w;
};

const std::vector<Case>& wrench_cases() {
  static const std::vector<Case> cases = [] {
    std::vector<Case> c;
    c.push_back({"dexnet_2soft_x8_20w", graspkit::test::dexnet_two_soft_fingers()});
    std::mt19937 rng{12345};
    graspkit::test::TestWrenchParams p;
    p.torque_length = 0.05;
    for (int k : {3, 4, 5}) {
      // random hard contacts on a sphere (radius 5 cm, mu 0.5, 8 edges)
      c.push_back(
          {std::to_string(k) + "hard_x8_" + std::to_string(8 * k) + "w",
           graspkit::test::grasp_wrench_set(graspkit::test::sphere_contacts(k, rng, 0.05), p)});
    }
    c.push_back({"sphere6d_32", sphere_points(6, 32, rng)});
    c.push_back({"sphere6d_64", sphere_points(6, 64, rng)});
    return c;
  }();
  return cases;
}

const Case& wrench_case(benchmark::State& state) {
  const Case& c = wrench_cases()[static_cast<std::size_t>(state.range(0))];
  state.SetLabel(c.name);
  return c;
}

// --- 6-D: ε and verdict ------------------------------------------------------------------------

void Eps_Qhull(benchmark::State& state) {
  const Case& c = wrench_case(state);
  for (auto _ : state) {
    auto m = graspkit::test::qhull_origin_margin(c.w);
    benchmark::DoNotOptimize(m);
  }
}

/// ε from graspkit's full hull of the wrench case, built with `options`.
void eps_full_hull(benchmark::State& state, const graspkit::QuickhullOptions<double>& options) {
  const Case& c = wrench_case(state);
  graspkit::QuickhullWorkspace<double, 6> ws;
  int facets = 0;
  for (auto _ : state) {
    const auto& h = ws.compute(c.w, options);
    double e = h.min_offset();
    benchmark::DoNotOptimize(e);
    facets = h.num_facets();
  }
  state.counters["facets"] = facets;
}

void Eps_GraspkitQuickhull(benchmark::State& state) { eps_full_hull(state, {}); }

// The exact construction forced (QuickhullOptions::exact_construction): its cost on grasp sets,
// whose default path never needs it.
void Eps_GraspkitQuickhullExact(benchmark::State& state) {
  graspkit::QuickhullOptions<double> exact;
  exact.exact_construction = true;
  eps_full_hull(state, exact);
}

// The exact facet structure (QuickhullOptions::exact_facets): exact construction, exactly
// coplanar merge, exact vertex rule.
void Eps_GraspkitQuickhullExactFacets(benchmark::State& state) {
  graspkit::QuickhullOptions<double> exact;
  exact.exact_facets = true;
  eps_full_hull(state, exact);
}

void Eps_GraspkitFerrariCanny(benchmark::State& state) {
  const Case& c = wrench_case(state);
  for (auto _ : state) {
    auto r = graspkit::ferrari_canny(c.w);
    benchmark::DoNotOptimize(r);
  }
}

void Eps_GraspkitIsForceClosure(benchmark::State& state) {
  const Case& c = wrench_case(state);
  for (auto _ : state) {
    bool fc = graspkit::is_force_closure(c.w);
    benchmark::DoNotOptimize(fc);
  }
}

// The same two calls through a QualityWorkspace kept across iterations, as a planner's inner
// loop would: no per-call set-up and, once warmed up, no heap (docs/quality.md).
template <typename Call>
void eps_with_workspace(benchmark::State& state, Call call) {
  const Case& c = wrench_case(state);
  graspkit::QualityWorkspace<> ws;
  for (auto _ : state) {
    auto r = call(ws, c.w);
    benchmark::DoNotOptimize(r);
  }
}

void Eps_GraspkitWorkspaceFerrariCanny(benchmark::State& state) {
  eps_with_workspace(state, [](auto& ws, const auto& w) { return ws.ferrari_canny(w); });
}

void Eps_GraspkitWorkspaceIsForceClosure(benchmark::State& state) {
  eps_with_workspace(state, [](auto& ws, const auto& w) { return ws.is_force_closure(w); });
}

void Eps_GraspkitOriginQuery(benchmark::State& state) {
  const Case& c = wrench_case(state);
  graspkit::OriginQueryWorkspace<double, 6> ws;
  for (auto _ : state) {
    auto r = ws.query(c.w);
    benchmark::DoNotOptimize(r);
  }
}

void Eps_GraspkitOriginQueryVerdict(benchmark::State& state) {
  const Case& c = wrench_case(state);
  graspkit::OriginQueryWorkspace<double, 6> ws;
  graspkit::OriginQueryOptions<double> early;
  early.early_exit = true;
  for (auto _ : state) {
    auto r = ws.query(c.w, early);
    benchmark::DoNotOptimize(r);
  }
}

void Eps_QhullTriangulated(benchmark::State& state) {
  const Case& c = wrench_case(state);
  for (auto _ : state) {
    auto m = graspkit::test::qhull_origin_margin(c.w, "Qt");
    benchmark::DoNotOptimize(m);
  }
}

void wrench_args(benchmark::internal::Benchmark* b) {
  for (int i = 0; i < 6; ++i) b->Arg(i);
  b->Unit(benchmark::kMicrosecond);
}

BENCHMARK(Eps_Qhull)->Apply(wrench_args);
BENCHMARK(Eps_QhullTriangulated)->Apply(wrench_args);
BENCHMARK(Eps_GraspkitQuickhull)->Apply(wrench_args);
BENCHMARK(Eps_GraspkitQuickhullExact)->Apply(wrench_args);
BENCHMARK(Eps_GraspkitQuickhullExactFacets)->Apply(wrench_args);
BENCHMARK(Eps_GraspkitOriginQuery)->Apply(wrench_args);
BENCHMARK(Eps_GraspkitOriginQueryVerdict)->Apply(wrench_args);
BENCHMARK(Eps_GraspkitFerrariCanny)->Apply(wrench_args);
BENCHMARK(Eps_GraspkitIsForceClosure)->Apply(wrench_args);
BENCHMARK(Eps_GraspkitWorkspaceFerrariCanny)->Apply(wrench_args);
BENCHMARK(Eps_GraspkitWorkspaceIsForceClosure)->Apply(wrench_args);

// --- 3-D hulls ---------------------------------------------------------------------------------

struct Case3 {
  std::string name;
  Eigen::Matrix<double, 3, Eigen::Dynamic> p;
};

const Case3& case3(benchmark::State& state) {
  static std::vector<Case3> cache(16);
  const int kind = static_cast<int>(state.range(0));  // 0 ball, 1 sphere, 2 cube, 3 noisy cube
  const int n = static_cast<int>(state.range(1));
  const int size_index = n == 1000 ? 0 : n == 10000 ? 1 : n == 100000 ? 2 : 3;
  const int slot = kind * 4 + size_index;
  // (the seeds of 10^3..10^5 are those of earlier sessions; 10^6 came later)
  const unsigned seed = size_index < 3 ? 777u + static_cast<unsigned>(kind * 3 + size_index)
                                       : 789u + static_cast<unsigned>(kind);
  Case3& c = cache[static_cast<std::size_t>(slot)];
  if (c.p.cols() != n) {
    std::mt19937 rng{seed};
    const char* names[] = {"ball", "sphere", "cube", "noisy_cube_surface"};
    c.name = std::string(names[kind]) + "_" + std::to_string(n);
    c.p = kind == 0   ? Eigen::Matrix3Xd(ball_points(3, n, rng))
          : kind == 1 ? Eigen::Matrix3Xd(sphere_points(3, n, rng))
          : kind == 2 ? Eigen::Matrix3Xd(cube_points(3, n, rng))
                      : noisy_cube_surface_points(n, 1e-13, rng);
  }
  state.SetLabel(c.name);
  return c;
}

/// Qhull's default hull of the columns of p (copied into Qhull's layout inside the timed
/// region, as a caller holding an Eigen matrix would); returns its facet count.
template <typename Derived>
int qhull_facet_count(const Eigen::MatrixBase<Derived>& p) {
  std::vector<double> coords(p.derived().data(), p.derived().data() + p.size());
  graspkit::test::detail::QhullRun run(false);
  run.run(static_cast<int>(p.rows()), static_cast<int>(p.cols()), coords.data(), "qhull");
  return run.qh()->num_facets;
}

/// Times `hull()` (which builds one hull and returns its facet count) and reports the count.
template <typename Hull>
void time_hull(benchmark::State& state, Hull&& hull) {
  int facets = 0;
  for (auto _ : state) {
    facets = hull();
    benchmark::DoNotOptimize(facets);
  }
  state.counters["facets"] = facets;
}

void Hull3D_Qhull(benchmark::State& state) {
  const Case3& c = case3(state);
  time_hull(state, [&] { return qhull_facet_count(c.p); });
  state.SetComplexityN(c.p.cols());
}

void Hull3D_Graspkit(benchmark::State& state) {
  const Case3& c = case3(state);
  graspkit::QuickhullWorkspace<double, 3> ws;
  time_hull(state, [&] { return ws.compute(c.p).num_facets(); });
  state.SetComplexityN(c.p.cols());
}

/// The free function quickhull(), as a caller with one hull to build (a mesh's stable poses)
/// writes it: a fresh workspace per hull, so every buffer and output list is allocated.
void Hull3D_GraspkitOneShot(benchmark::State& state) {
  const Case3& c = case3(state);
  time_hull(state, [&] { return graspkit::quickhull<double, 3>(c.p).num_facets(); });
  state.SetComplexityN(c.p.cols());
}

/// Hull3D_Graspkit with the points kept in input order (spatial_order_min_points above N;
/// the behaviour before session 25), for the gain of the Morton order from one run.
void Hull3D_GraspkitInputOrder(benchmark::State& state) {
  const Case3& c = case3(state);
  graspkit::QuickhullWorkspace<double, 3> ws;
  graspkit::QuickhullOptions<double> o;
  o.spatial_order_min_points = std::numeric_limits<int>::max();
  time_hull(state, [&] { return ws.compute(c.p, o).num_facets(); });
  state.SetComplexityN(c.p.cols());
}

void hull3_args(benchmark::internal::Benchmark* b) {
  for (int kind = 0; kind < 4; ++kind) {
    for (int n : {1000, 10000, 100000, 1000000}) b->Args({kind, n});
  }
  b->Unit(benchmark::kMillisecond);
}

BENCHMARK(Hull3D_Qhull)->Apply(hull3_args);
BENCHMARK(Hull3D_Graspkit)->Apply(hull3_args);
BENCHMARK(Hull3D_GraspkitOneShot)->Apply(hull3_args);
BENCHMARK(Hull3D_GraspkitInputOrder)->Apply(hull3_args);

// --- cylinders: two rims of cocircular points --------------------------------------------------

/// Kind 0: random rims, 1: rims at matched angles (a prism), 2: the random rims under a
/// random rotation (seed 4), whose caps are coplanar only up to rounding.
const Eigen::Matrix3Xd& cylinder_case(benchmark::State& state) {
  static std::vector<std::pair<std::pair<int, int>, Eigen::Matrix3Xd>> cache;
  const int kind = static_cast<int>(state.range(0)), n = static_cast<int>(state.range(1));
  const char* names[] = {"random_rims_", "prism_", "rotated_random_rims_"};
  state.SetLabel(names[kind] + std::to_string(n));
  for (const auto& c : cache)
    if (c.first == std::make_pair(kind, n)) return c.second;
  std::mt19937 rng{3};
  Eigen::Matrix3Xd p = graspkit::test::cylinder_rim_points(
      n, kind == 1 ? graspkit::test::CylinderRims::kMatched : graspkit::test::CylinderRims::kRandom,
      rng);
  if (kind == 2) {
    std::mt19937 rot{4};
    p = graspkit::test::random_rotation(3, rot) * p;
  }
  cache.emplace_back(std::make_pair(kind, n), std::move(p));
  return cache.back().second;
}

void HullCylinder_Qhull(benchmark::State& state) {
  const Eigen::Matrix3Xd& p = cylinder_case(state);
  time_hull(state, [&] { return qhull_facet_count(p); });
}

void HullCylinder_Graspkit(benchmark::State& state) {
  const Eigen::Matrix3Xd& p = cylinder_case(state);
  graspkit::QuickhullWorkspace<double, 3> ws;
  time_hull(state, [&] { return ws.compute(p).num_facets(); });
}

void cylinder_args(benchmark::internal::Benchmark* b, bool large) {
  for (int kind = 0; kind < 3; ++kind) {
    b->Args({kind, 2000});
    b->Args({kind, 8000});
    if (large) b->Args({kind, 100000});
  }
  b->Unit(benchmark::kMillisecond);
}

BENCHMARK(HullCylinder_Qhull)->Apply([](benchmark::internal::Benchmark* b) {
  cylinder_args(b, false);
});
BENCHMARK(HullCylinder_Graspkit)->Apply([](benchmark::internal::Benchmark* b) {
  cylinder_args(b, true);
});

// --- 4-D to 6-D noisy cube surfaces (bug B10's family) ----------------------------------------
// Points on the surface of [-1, 1]^d with noise 1e-13 (~3 tol): the tolerance-based build stops
// at its first merged insertion and the exact construction in d dimensions takes over (4-D,
// 5-D); the 6-D set completes on the fast path.

struct CaseNd {
  std::string name;
  Eigen::MatrixXd p;
};

const CaseNd& case_nd(benchmark::State& state) {
  static std::vector<CaseNd> cache(3);
  const int which = static_cast<int>(state.range(0));
  CaseNd& c = cache[static_cast<std::size_t>(which)];
  if (c.p.cols() == 0) {
    const int dims[] = {4, 5, 6}, sizes[] = {1000, 300, 120};
    std::mt19937 rng{3};
    c.p = graspkit::test::near_coplanar_points(dims[which], sizes[which], rng, 1e-13);
    c.name =
        "noisy_cube_surface_" + std::to_string(dims[which]) + "d_" + std::to_string(sizes[which]);
  }
  state.SetLabel(c.name);
  return c;
}

void HullNoisyNd_Qhull(benchmark::State& state) {
  const CaseNd& c = case_nd(state);
  time_hull(state, [&] { return qhull_facet_count(c.p); });
}

void HullNoisyNd_Graspkit(benchmark::State& state) {
  const CaseNd& c = case_nd(state);
  graspkit::QuickhullWorkspace<double, Eigen::Dynamic> ws;
  time_hull(state, [&] { return ws.compute(c.p).num_facets(); });
}

/// The same hulls with the dimension fixed at compile time (QuickhullWorkspace<double, 4 / 5 /
/// 6>), as a caller with a known dimension would build them: identical hulls, unrolled loops.
void HullNoisyNd_GraspkitFixedDim(benchmark::State& state) {
  const CaseNd& c = case_nd(state);
  if (c.p.rows() == 4) {
    graspkit::QuickhullWorkspace<double, 4> ws;
    time_hull(state, [&] { return ws.compute(c.p).num_facets(); });
  } else if (c.p.rows() == 5) {
    graspkit::QuickhullWorkspace<double, 5> ws;
    time_hull(state, [&] { return ws.compute(c.p).num_facets(); });
  } else {
    graspkit::QuickhullWorkspace<double, 6> ws;
    time_hull(state, [&] { return ws.compute(c.p).num_facets(); });
  }
}

BENCHMARK(HullNoisyNd_Qhull)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);
BENCHMARK(HullNoisyNd_Graspkit)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);
BENCHMARK(HullNoisyNd_GraspkitFixedDim)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);

void HullNoisyNd_GraspkitExactFacets(benchmark::State& state) {
  const CaseNd& c = case_nd(state);
  graspkit::QuickhullWorkspace<double, Eigen::Dynamic> ws;
  graspkit::QuickhullOptions<double> exact;
  exact.exact_facets = true;
  time_hull(state, [&] { return ws.compute(c.p, exact).num_facets(); });
}
BENCHMARK(HullNoisyNd_GraspkitExactFacets)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);

// --- 3-D hulls of real meshes (../shared/meshes; skipped when absent) -------------------------

const char* const kMeshNames[] = {"mustard_bottle", "power_drill", "banana", "cracker_box",
                                  "tomato_soup_can"};

/// The vertices of YCB mesh `state.range(0)`, or nullptr (and the benchmark skipped).
const Case3* mesh_case(benchmark::State& state) {
  static std::vector<Case3> cache(std::size(kMeshNames));
  const auto i = static_cast<std::size_t>(state.range(0));
  Case3& c = cache[i];
  if (c.p.cols() == 0) {
    c.name = kMeshNames[i];
    c.p = graspkit::test::read_obj_vertices(graspkit::test::shared_mesh_dir() + "/ycb/" + c.name +
                                            ".obj");
  }
  if (c.p.cols() < 4) {
    state.SkipWithError("shared meshes not found");
    return nullptr;
  }
  state.SetLabel(c.name + "_" + std::to_string(c.p.cols()));
  return &c;
}

void HullMesh_Qhull(benchmark::State& state) {
  const Case3* c = mesh_case(state);
  if (!c) return;
  time_hull(state, [&] { return qhull_facet_count(c->p); });
}

void HullMesh_Graspkit(benchmark::State& state) {
  const Case3* c = mesh_case(state);
  if (!c) return;
  graspkit::QuickhullWorkspace<double, 3> ws;
  time_hull(state, [&] { return ws.compute(c->p).num_facets(); });
}

BENCHMARK(HullMesh_Qhull)->DenseRange(0, 4)->Unit(benchmark::kMillisecond);
BENCHMARK(HullMesh_Graspkit)->DenseRange(0, 4)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
