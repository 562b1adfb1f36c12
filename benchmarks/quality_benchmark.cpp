// Ferrari–Canny ε and force-closure verdicts: graspkit vs Qhull (tests/support/qhull_oracle.hpp)
// on the same wrench matrices, plus batch throughput over 1 and 2 threads.
//   ./quality_benchmark --benchmark_min_time=0.2
#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <random>
#include <string>
#include <vector>

#include "graspkit/mechanics/contact_wrenches.hpp"
#include "graspkit/quality/batch.hpp"
#include "graspkit/quality/ferrari_canny.hpp"
#include "graspkit/quality/force_closure.hpp"
#include "support/grasp_sets.hpp"
#include "support/point_sets.hpp"
#include "support/qhull_oracle.hpp"

namespace {

constexpr unsigned kSeed = 2026;

// Case 0: the Dex-Net 2-soft-finger set (2 × (8 edges + 2 torsion) = 20 wrenches).
// Cases 3, 4, 5: that many hard contacts × 8 edges on a sphere (radius 5 cm; a force-closure
// grasp drawn with a fixed seed).
// Cases 32, 64: that many random points on the unit sphere of R^6 (every point a hull vertex).
graspkit::Matrix6X<double> make_case(int c) {
  if (c == 32 || c == 64) {
    std::mt19937 rng{kSeed + static_cast<unsigned>(c)};
    return graspkit::test::sphere_points(6, c, rng);
  }
  if (c == 0) return graspkit::test::dexnet_two_finger_wrenches();
  std::mt19937 rng{kSeed + static_cast<unsigned>(c)};
  graspkit::ContactModel<double> model;
  graspkit::TorqueOptions<double> torque;
  torque.torque_scale = 0.05;
  for (;;) {
    const auto cs = graspkit::test::sphere_contacts(c, rng, 0.05);
    Eigen::Matrix3Xd p(3, c), n(3, c);
    for (int i = 0; i < c; ++i) {
      p.col(i) = cs[static_cast<std::size_t>(i)].position;
      n.col(i) = cs[static_cast<std::size_t>(i)].normal;
    }
    auto W = graspkit::contact_wrenches(p, n, model, torque);
    if (graspkit::is_force_closure(W)) return W;
  }
}

std::string case_label(int c) {
  if (c == 0) return "dexnet_2soft_x8";
  if (c >= 32) return "sphere6d_" + std::to_string(c);
  return std::to_string(c) + "hard_x8";
}

void BM_FerrariCanny_Graspkit(benchmark::State& state) {
  const auto W = make_case(static_cast<int>(state.range(0)));
  graspkit::QualityOptions<double> o;
  o.algorithm = static_cast<graspkit::QualityAlgorithm>(state.range(1));
  for (auto _ : state) {
    auto r = graspkit::ferrari_canny(W, o);
    benchmark::DoNotOptimize(r);
  }
  state.SetLabel(case_label(static_cast<int>(state.range(0))) + " " +
                 graspkit::to_string(o.algorithm));
}

void BM_ForceClosure_Graspkit(benchmark::State& state) {
  const auto W = make_case(static_cast<int>(state.range(0)));
  graspkit::QualityOptions<double> o;
  o.algorithm = static_cast<graspkit::QualityAlgorithm>(state.range(1));
  for (auto _ : state) {
    bool fc = graspkit::is_force_closure(W, o);
    benchmark::DoNotOptimize(fc);
  }
  state.SetLabel(case_label(static_cast<int>(state.range(0))) + " " +
                 graspkit::to_string(o.algorithm));
}

// Qhull: ε = min(−offset) read from the facet list (also what a verdict needs).
void BM_FerrariCanny_Qhull(benchmark::State& state) {
  const auto W = make_case(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    auto m = graspkit::test::qhull_origin_margin(W);
    benchmark::DoNotOptimize(m);
  }
  state.SetLabel(case_label(static_cast<int>(state.range(0))));
}

void BM_ForceClosure_Qhull(benchmark::State& state) {
  const auto W = make_case(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    auto m = graspkit::test::qhull_origin_margin(W);
    bool fc = m.has_value() && *m > 1e-9 * W.colwise().norm().maxCoeff();
    benchmark::DoNotOptimize(fc);
  }
  state.SetLabel(case_label(static_cast<int>(state.range(0))));
}

// alg: 0 = kAuto (default: the origin query of geometry/origin_query.hpp, falling back to the
// full hull only when the query cannot prove its answer), 1 = kFullHull, 2 = kExpansion (= kAuto).
void cases(benchmark::internal::Benchmark* b) {
  for (int c : {0, 3, 4, 5, 32, 64})
    for (int alg : {0, 1, 2}) b->Args({c, alg});
}
void qhull_cases(benchmark::internal::Benchmark* b) {
  for (int c : {0, 3, 4, 5, 32, 64}) b->Args({c});
}

BENCHMARK(BM_FerrariCanny_Graspkit)->Apply(cases)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_FerrariCanny_Qhull)->Apply(qhull_cases)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ForceClosure_Graspkit)->Apply(cases)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ForceClosure_Qhull)->Apply(qhull_cases)->Unit(benchmark::kMicrosecond);

// Batch: 64 random grasps (2–8 contacts, hard/soft, test-support builder), ε of each.
void BM_FerrariCannyBatch(benchmark::State& state) {
  std::mt19937 rng{kSeed};
  std::vector<graspkit::Matrix6X<double>> sets;
  while (sets.size() < 64) {
    auto g = graspkit::test::random_grasp(rng);
    if (g.wrenches.cols() <= 48) sets.push_back(g.wrenches);
  }
  graspkit::BatchOptions b;
  b.num_threads = static_cast<int>(state.range(0));
  for (auto _ : state) {
    auto r = graspkit::ferrari_canny_batch(sets, {}, b);
    benchmark::DoNotOptimize(r);
  }
  state.counters["grasps_per_s"] = benchmark::Counter(
      static_cast<double>(state.iterations() * sets.size()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_FerrariCannyBatch)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
