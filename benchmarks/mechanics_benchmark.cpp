// Contact-mechanics benchmarks: building primitive wrench matrices and wrench spaces.
// There is no direct peer for building W; as a scale reference the Qhull hull of the same W
// (what a Ferrari–Canny evaluation does next) is a sibling benchmark.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

#include "graspkit/mechanics/contact_wrenches.hpp"
#include "graspkit/mechanics/grasp_matrix.hpp"
#include "graspkit/mechanics/wrench_space.hpp"
#include "support/qhull_oracle.hpp"

namespace {

constexpr unsigned kSeed = 12345;

void random_contacts(int k_count, Eigen::Matrix3Xd& p, Eigen::Matrix3Xd& n) {
  std::mt19937 rng{kSeed};
  std::normal_distribution<double> g(0.0, 1.0);
  p.resize(3, k_count);
  n.resize(3, k_count);
  for (int k = 0; k < k_count; ++k) {
    const Eigen::Vector3d d = Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
    p.col(k) = 0.05 * d;
    n.col(k) = -d;  // inward normals on a sphere of radius 5 cm
  }
}

graspkit::ContactModel<double> model_of(int which) {
  graspkit::ContactModel<double> m;
  if (which == 1) {
    m.type = graspkit::ContactType::kSoftFinger;
  } else if (which == 2) {
    m.type = graspkit::ContactType::kSoftFinger;
    m.soft_model = graspkit::SoftFingerModel::kDexNet;
  }
  return m;
}

// Args: {K, model}: model 0 = hard, 1 = soft elliptic, 2 = soft Dex-Net.
void BM_ContactWrenches(benchmark::State& state) {
  Eigen::Matrix3Xd p, n;
  random_contacts(static_cast<int>(state.range(0)), p, n);
  const graspkit::ContactModel<double> m = model_of(static_cast<int>(state.range(1)));
  graspkit::TorqueOptions<double> t;
  t.torque_scale = 0.05;
  for (auto _ : state) {
    auto w = graspkit::contact_wrenches(p, n, m, t);
    benchmark::DoNotOptimize(w.data());
  }
  state.counters["columns"] = static_cast<double>(p.cols() * graspkit::num_wrench_columns(m));
}
BENCHMARK(BM_ContactWrenches)->Args({2, 2})->Args({3, 0})->Args({4, 1})->Args({16, 0});

void BM_GraspMatrix(benchmark::State& state) {
  Eigen::Matrix3Xd p, n;
  random_contacts(static_cast<int>(state.range(0)), p, n);
  for (auto _ : state) {
    auto g = graspkit::grasp_matrix(p, n, graspkit::ContactType::kSoftFinger);
    benchmark::DoNotOptimize(g.data());
  }
}
BENCHMARK(BM_GraspMatrix)->Arg(4)->Arg(16);

void BM_LinfWrenchSpace(benchmark::State& state) {
  Eigen::Matrix3Xd p, n;
  random_contacts(static_cast<int>(state.range(0)), p, n);
  const graspkit::ContactModel<double> m;
  const Eigen::Matrix<double, 6, Eigen::Dynamic> w = graspkit::contact_wrenches(p, n, m);
  std::vector<int> begin;
  for (int k = 0; k <= p.cols(); ++k) begin.push_back(8 * k);
  for (auto _ : state) {
    auto ws = graspkit::linf_wrench_space(w, begin);
    benchmark::DoNotOptimize(ws.wrenches.data());
  }
  state.counters["points"] = std::pow(8.0, static_cast<double>(p.cols()));
}
BENCHMARK(BM_LinfWrenchSpace)->Arg(3)->Arg(4)->Arg(5);

// Scale reference: Qhull hull (and origin margin) of the same L1 W.
void BM_QhullOfW(benchmark::State& state) {
  Eigen::Matrix3Xd p, n;
  random_contacts(static_cast<int>(state.range(0)), p, n);
  const graspkit::ContactModel<double> m = model_of(static_cast<int>(state.range(1)));
  graspkit::TorqueOptions<double> t;
  t.torque_scale = 0.05;
  const Eigen::Matrix<double, 6, Eigen::Dynamic> w = graspkit::contact_wrenches(p, n, m, t);
  for (auto _ : state) {
    auto margin = graspkit::test::qhull_origin_margin(w);
    benchmark::DoNotOptimize(margin);
  }
}
BENCHMARK(BM_QhullOfW)->Args({2, 2})->Args({3, 0})->Args({4, 1})->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
