// Benchmarks of graspkit/image/{normals,antipodal,affordance}.hpp on analytic synthetic scenes
// (tests/support/synthetic_scenes.hpp), one core. Peer: OpenCV's cv::Sobel (+ cv::boxFilter for
// r = 3) for the gradient normals (GRASPKIT_HAVE_OPENCV), compared with the buffer-reusing
// graspkit overloads (the siblings reuse their cv::Mat outputs too).
//
//   taskset -c 1 build-image/benchmarks/image_antipodal_benchmark --benchmark_min_time=0.2
//     --benchmark_repetitions=3 --benchmark_report_aggregates_only=true   (one command line)

#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <cmath>
#include <random>
#include <vector>

#include "graspkit/image/affordance.hpp"
#include "graspkit/image/antipodal.hpp"
#include "graspkit/image/normals.hpp"
#include "support/synthetic_scenes.hpp"

#if defined(GRASPKIT_HAVE_OPENCV)
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#endif

namespace {

namespace syn = graspkit::synthetic;
constexpr unsigned kSeed = 12345;

struct Scene {
  syn::Camera cam;
  syn::Scene scene;
  graspkit::ImageX<float> depth;
  graspkit::ImageX<int> ids;
  graspkit::CameraIntrinsics<float> k;
};

// The cluttered table of synthetic_scenes.hpp (3 boxes, 2 cylinders, a sphere at 0.6 m); 1 mm
// noise and 20 holes.
Scene make_scene(int width, int height, double f) {
  Scene s;
  s.cam = syn::centred_camera(width, height, f);
  s.scene = syn::cluttered_table(s.cam);
  s.depth = syn::render_depth<float>(s.scene, s.cam);
  s.ids = syn::render_ids(s.scene, s.cam);
  std::mt19937 rng{kSeed};
  syn::add_noise(s.depth, rng, 0.001);
  syn::add_holes<float>(s.depth, rng, 20, 3, 0.0f);
  s.k = syn::intrinsics_of<float>(s.cam);
  return s;
}

const Scene& vga() {
  static const Scene s = make_scene(640, 480, 600);
  return s;
}

const Scene& small() {
  static const Scene s = make_scene(300, 300, 300);
  return s;
}

std::vector<graspkit::GraspCandidate<float>> object_candidates(const Scene& s, int n) {
  std::mt19937 rng{kSeed};
  std::uniform_int_distribution<int> du(0, s.cam.width - 1), dv(0, s.cam.height - 1);
  std::uniform_real_distribution<float> dt(0.0f, 3.14159265f);
  std::vector<graspkit::GraspCandidate<float>> c;
  while (static_cast<int>(c.size()) < n) {
    const int u = du(rng), v = dv(rng);
    if (s.ids(v, u) < 0) continue;
    c.push_back({static_cast<float>(u), static_cast<float>(v), dt(rng), 1.0f});
  }
  return c;
}

graspkit::AntipodalOptions<float> options() {
  graspkit::AntipodalOptions<float> o;
  o.background_depth = 0.6f;
  return o;
}

void BM_GradientNormals640x480(benchmark::State& state) {
  const Scene& s = vga();
  graspkit::NormalOptions<float> o;
  o.smoothing_radius = static_cast<int>(state.range(0));
  for (auto _ : state) {
    auto g = graspkit::depth_gradient_normals(s.depth, o);
    benchmark::DoNotOptimize(g.normal_u.data());
  }
  state.SetItemsProcessed(state.iterations() * s.depth.size());
}
BENCHMARK(BM_GradientNormals640x480)->Arg(0)->Arg(3)->Unit(benchmark::kMillisecond);

// Same, reusing the output buffers (no allocation / page faults in the timed loop): the
// like-for-like comparison with the OpenCV siblings below (which reuse their cv::Mat outputs).
// Args: radius, window (0 = kCoherent, 1 = kBox: the same work as Sobel + boxFilter).
void BM_GradientNormalsReuse640x480(benchmark::State& state) {
  const Scene& s = vga();
  graspkit::NormalOptions<float> o;
  o.smoothing_radius = static_cast<int>(state.range(0));
  o.window = static_cast<graspkit::NormalWindow>(state.range(1));
  graspkit::GradientNormals<float> out;
  graspkit::depth_gradient_normals(s.depth, o, out);
  for (auto _ : state) {
    graspkit::depth_gradient_normals(s.depth, o, out);
    benchmark::DoNotOptimize(out.normal_u.data());
  }
  state.SetItemsProcessed(state.iterations() * s.depth.size());
}
BENCHMARK(BM_GradientNormalsReuse640x480)
    ->Args({0, 0})
    ->Args({1, 0})
    ->Args({3, 0})
    ->Args({3, 1})
    ->ArgNames({"r", "box"})
    ->Unit(benchmark::kMillisecond);

void BM_NormalMap3d640x480(benchmark::State& state) {
  const Scene& s = vga();
  for (auto _ : state) {
    auto m = graspkit::normal_map(s.k, s.depth);
    benchmark::DoNotOptimize(m.normals.data());
  }
  state.SetItemsProcessed(state.iterations() * s.depth.size());
}
BENCHMARK(BM_NormalMap3d640x480)->Unit(benchmark::kMillisecond);

// Same, reusing the output buffers (normal_map(..., out)): no allocation / page faults.
void BM_NormalMap3dReuse640x480(benchmark::State& state) {
  const Scene& s = vga();
  graspkit::NormalMap<float> m;
  graspkit::normal_map(s.k, s.depth, {}, m);
  for (auto _ : state) {
    graspkit::normal_map(s.k, s.depth, {}, m);
    benchmark::DoNotOptimize(m.normals.data());
  }
  state.SetItemsProcessed(state.iterations() * s.depth.size());
}
BENCHMARK(BM_NormalMap3dReuse640x480)->Unit(benchmark::kMillisecond);

#if defined(GRASPKIT_HAVE_OPENCV)
// Peer: cv::Sobel (3×3, CV_32F) for ∂z/∂u and ∂z/∂v, then n = −g/|g| with cv::magnitude and
// cv::divide. No missing-depth handling (holes read as depth 0 and create false gradients).
void BM_OpenCvSobelNormals640x480(benchmark::State& state) {
  const Scene& s = vga();
  cv::Mat depth(s.cam.height, s.cam.width, CV_32F, const_cast<float*>(s.depth.data()));
  cv::Mat gu, gv, mag, nu, nv;
  for (auto _ : state) {
    cv::Sobel(depth, gu, CV_32F, 1, 0, 3, 1.0 / 8);
    cv::Sobel(depth, gv, CV_32F, 0, 1, 3, 1.0 / 8);
    cv::magnitude(gu, gv, mag);
    cv::divide(gu, mag, nu, -1.0);
    cv::divide(gv, mag, nv, -1.0);
    benchmark::DoNotOptimize(nu.data);
    benchmark::DoNotOptimize(nv.data);
  }
  state.SetItemsProcessed(state.iterations() * s.depth.size());
}
BENCHMARK(BM_OpenCvSobelNormals640x480)->Unit(benchmark::kMillisecond);

// Peer with the same 7×7 coherent smoothing replaced by a 7×7 box filter of the gradients.
void BM_OpenCvSobelBox7Normals640x480(benchmark::State& state) {
  const Scene& s = vga();
  cv::Mat depth(s.cam.height, s.cam.width, CV_32F, const_cast<float*>(s.depth.data()));
  cv::Mat gu, gv, mag, nu, nv;
  for (auto _ : state) {
    cv::Sobel(depth, gu, CV_32F, 1, 0, 3, 1.0 / 8);
    cv::Sobel(depth, gv, CV_32F, 0, 1, 3, 1.0 / 8);
    cv::boxFilter(gu, gu, -1, cv::Size(7, 7), cv::Point(-1, -1), false);
    cv::boxFilter(gv, gv, -1, cv::Size(7, 7), cv::Point(-1, -1), false);
    cv::magnitude(gu, gv, mag);
    cv::divide(gu, mag, nu, -1.0);
    cv::divide(gv, mag, nv, -1.0);
    benchmark::DoNotOptimize(nu.data);
  }
  state.SetItemsProcessed(state.iterations() * s.depth.size());
}
BENCHMARK(BM_OpenCvSobelBox7Normals640x480)->Unit(benchmark::kMillisecond);
#endif

// One candidate's contact search + tests (evaluate_grasp, no refinement), 640×480.
void BM_ContactSearchPerCandidate(benchmark::State& state) {
  const Scene& s = vga();
  const auto cands = object_candidates(s, 1024);
  const auto o = options();
  std::size_t i = 0;
  for (auto _ : state) {
    auto g = graspkit::evaluate_grasp(s.k, s.depth, cands[i++ & 1023], {}, o);
    benchmark::DoNotOptimize(g.width_m);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ContactSearchPerCandidate);

// Refinement of 1,000 candidates (refine_grasps, default options, background given). The time
// INCLUDES the contact normals: refine_grasps computes each contact pixel's 2-D normal once per
// call, lazily (no normal map is precomputed or passed in; the full coherent map would cost
// several times the whole refinement, see BM_GradientNormalsReuse640x480/r:3/box:0).
// Args: max_iterations, smoothing_radius.
void BM_Refine1000Candidates(benchmark::State& state) {
  const Scene& s = vga();
  const auto cands = object_candidates(s, 1000);
  auto o = options();
  o.max_iterations = static_cast<int>(state.range(0));
  o.normals.smoothing_radius = static_cast<int>(state.range(1));
  for (auto _ : state) {
    auto r = graspkit::refine_grasps(s.k, s.depth, cands, {}, o);
    benchmark::DoNotOptimize(r.best.width_m);
  }
  state.SetItemsProcessed(state.iterations() * 1000);
}
BENCHMARK(BM_Refine1000Candidates)
    ->Args({8, 3})
    ->Args({0, 3})
    ->Args({8, 1})
    ->Unit(benchmark::kMillisecond);

// The analytic affordance (16 maps) of a 300×300 scene; arg 0 = stride.
void BM_AnalyticAffordance300(benchmark::State& state) {
  const Scene& s = small();
  graspkit::AnalyticAffordanceOptions<float> o;
  o.antipodal = options();
  o.stride = static_cast<int>(state.range(0));
  for (auto _ : state) {
    auto a = graspkit::analytic_affordance(s.k, s.depth, {}, o);
    benchmark::DoNotOptimize(a.maps[0].data());
  }
}
BENCHMARK(BM_AnalyticAffordance300)->Arg(1)->Arg(2)->Arg(4)->Unit(benchmark::kMillisecond);

void BM_AnalyticAffordanceFerrariCanny300(benchmark::State& state) {
  const Scene& s = small();
  graspkit::AnalyticAffordanceOptions<float> o;
  o.antipodal = options();
  o.score = graspkit::AffordanceScore::kFerrariCanny;
  o.stride = static_cast<int>(state.range(0));
  for (auto _ : state) {
    auto a = graspkit::analytic_affordance(s.k, s.depth, {}, o);
    benchmark::DoNotOptimize(a.maps[0].data());
  }
}
BENCHMARK(BM_AnalyticAffordanceFerrariCanny300)->Arg(4)->Unit(benchmark::kMillisecond);

// Top-10 candidates with NMS from the 16 analytic maps of the 300×300 scene.
void BM_CandidatesFromMaps300(benchmark::State& state) {
  const Scene& s = small();
  graspkit::AnalyticAffordanceOptions<float> o;
  o.antipodal = options();
  const auto a = graspkit::analytic_affordance(s.k, s.depth, {}, o);
  for (auto _ : state) {
    auto c = graspkit::candidates_from_maps(a.maps);
    benchmark::DoNotOptimize(c.data());
  }
}
BENCHMARK(BM_CandidatesFromMaps300)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
