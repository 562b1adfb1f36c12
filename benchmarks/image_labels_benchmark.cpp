// Benchmarks of graspkit/image/labels.hpp: the label maps of one scene (150 grasps, 16 bins,
// 300 × 300) — target < 5 ms on one core — with its parts (mask rotation, class weights) and an
// OpenCV sibling in the MetaGrasp style (cv::warpAffine of the mask per bin + row drawing).
#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "graspkit/image/labels.hpp"
#include "graspkit/image/rotation.hpp"

#if defined(GRASPKIT_HAVE_OPENCV)
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#endif

namespace {

constexpr unsigned kSeed = 20260613u;
constexpr int kSize = 300;
constexpr int kGrasps = 150;
constexpr double kPi = 3.14159265358979323846;

using graspkit::ImageX;

template <typename S>
struct Scene {
  ImageX<std::uint8_t> mask;
  std::vector<graspkit::ImageGrasp<S>> grasps;
  graspkit::VectorX<S> qualities;
};

// Eight elliptical objects (about a third of the image) and 150 grasps centred on object pixels.
template <typename S>
Scene<S> make_scene() {
  std::mt19937 rng{kSeed};
  Scene<S> s;
  s.mask = ImageX<std::uint8_t>::Zero(kSize, kSize);
  std::uniform_real_distribution<double> pos(40, kSize - 40), ax(15, 45), ang(0, kPi);
  for (int o = 0; o < 8; ++o) {
    const double cu = pos(rng), cv = pos(rng), a = ax(rng), b = ax(rng), t = ang(rng);
    for (int v = 0; v < kSize; ++v) {
      for (int u = 0; u < kSize; ++u) {
        const double du = u - cu, dv = v - cv;
        const double x = std::cos(t) * du + std::sin(t) * dv;
        const double y = -std::sin(t) * du + std::cos(t) * dv;
        if (x * x / (a * a) + y * y / (b * b) <= 1) s.mask(v, u) = 1;
      }
    }
  }
  std::uniform_int_distribution<int> pix(0, kSize - 1);
  std::uniform_real_distribution<double> theta(0, 2 * kPi), width(20, 70), q(0, 0.2);
  s.qualities.resize(kGrasps);
  for (int i = 0; i < kGrasps;) {
    const int u = pix(rng), v = pix(rng);
    if (!s.mask(v, u)) continue;
    graspkit::ImageGrasp<S> g;
    g.center = Eigen::Matrix<S, 2, 1>(static_cast<S>(u), static_cast<S>(v));
    g.angle = static_cast<S>(theta(rng));
    g.width = static_cast<S>(width(rng));
    s.grasps.push_back(g);
    s.qualities(i) = static_cast<S>(q(rng));
    ++i;
  }
  return s;
}

template <typename S>
void BM_LabelMaps(benchmark::State& state) {
  const Scene<S> s = make_scene<S>();
  graspkit::LabelOptions<S> opt;
  opt.profile = state.range(0) == 0 ? graspkit::LabelProfile::kGaussian
                                    : graspkit::LabelProfile::kCenterPixel;
  opt.thickness = static_cast<int>(state.range(1));
  for (auto _ : state) {
    auto maps = graspkit::make_label_maps(s.grasps, s.qualities, kSize, kSize, s.mask, opt);
    benchmark::DoNotOptimize(maps.values[15].data());
    benchmark::DoNotOptimize(maps.classes[15].data());
  }
  state.counters["grasps/s"] = benchmark::Counter(static_cast<double>(kGrasps),
                                                  benchmark::Counter::kIsIterationInvariantRate);
}
// Args: {profile (0 Gaussian, 1 centre pixel), thickness}.
BENCHMARK_TEMPLATE(BM_LabelMaps, float)
    ->Args({0, 1})
    ->Args({1, 1})
    ->Args({0, 3})
    ->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_LabelMaps, double)->Args({0, 1})->Unit(benchmark::kMillisecond);

// The buffer-reusing overload, as in a data-generation loop (no page faults after the first call).
template <typename S>
void BM_LabelMapsReuse(benchmark::State& state) {
  const Scene<S> s = make_scene<S>();
  graspkit::LabelOptions<S> opt;
  opt.profile = state.range(0) == 0 ? graspkit::LabelProfile::kGaussian
                                    : graspkit::LabelProfile::kCenterPixel;
  opt.thickness = static_cast<int>(state.range(1));
  graspkit::LabelMaps<S> maps;
  for (auto _ : state) {
    graspkit::make_label_maps(s.grasps, s.qualities, kSize, kSize, s.mask, opt, maps);
    benchmark::DoNotOptimize(maps.values[15].data());
    benchmark::DoNotOptimize(maps.classes[15].data());
    benchmark::ClobberMemory();
  }
  state.counters["grasps/s"] = benchmark::Counter(static_cast<double>(kGrasps),
                                                  benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK_TEMPLATE(BM_LabelMapsReuse, float)
    ->Args({0, 1})
    ->Args({1, 1})
    ->Args({0, 3})
    ->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_LabelMapsReuse, double)->Args({0, 1})->Unit(benchmark::kMillisecond);

// The part of make_label_maps spent on rotating the mask (8 rotations, bins 8..15 reuse them).
void BM_MaskRotations(benchmark::State& state) {
  const Scene<float> s = make_scene<float>();
  for (auto _ : state) {
    for (int k = 0; k < 8; ++k) {
      auto r = graspkit::rotate_image_to_bin<std::uint8_t>(s.mask, k,
                                                           graspkit::Interpolation::kNearest, 0);
      benchmark::DoNotOptimize(r.image.data());
    }
  }
}
BENCHMARK(BM_MaskRotations)->Unit(benchmark::kMillisecond);

void BM_ClassWeights(benchmark::State& state) {
  const Scene<float> s = make_scene<float>();
  const auto maps = graspkit::make_label_maps(s.grasps, s.qualities, kSize, kSize, s.mask);
  for (auto _ : state) {
    auto w = graspkit::class_weights(maps.classes);
    benchmark::DoNotOptimize(w.weights.data());
  }
}
BENCHMARK(BM_ClassWeights)->Unit(benchmark::kMillisecond);

#if defined(GRASPKIT_HAVE_OPENCV)
// MetaGrasp-style sibling with OpenCV: per bin, cv::warpAffine of the mask (INTER_NEAREST,
// constant border 0) about ((W−1)/2, (H−1)/2), then each grasp's rotated centre row is drawn with
// the Gaussian profile (max) and the classes are set with OpenCV mask operations.
void BM_LabelMapsOpenCV(benchmark::State& state) {
  const Scene<float> s = make_scene<float>();
  cv::Mat mask(kSize, kSize, CV_8U);
  cv::setNumThreads(1);  // one core, like graspkit
  for (int v = 0; v < kSize; ++v) {
    for (int u = 0; u < kSize; ++u) mask.at<std::uint8_t>(v, u) = s.mask(v, u);
  }
  const graspkit::VectorX<float> qn = graspkit::normalize_qualities(s.qualities);
  const float threshold = graspkit::label_threshold(qn);
  const double sigma = graspkit::kDefaultLabelSigma;
  const cv::Point2f centre(0.5f * (kSize - 1), 0.5f * (kSize - 1));
  // Buffers allocated once (like the reusing graspkit overload).
  std::vector<cv::Mat> values(16), classes(16);
  for (int k = 0; k < 16; ++k) {
    values[static_cast<std::size_t>(k)].create(kSize, kSize, CV_32F);
    classes[static_cast<std::size_t>(k)].create(kSize, kSize, CV_8U);
  }
  cv::Mat rmask(kSize, kSize, CV_8U), labelled(kSize, kSize, CV_8U), pos(kSize, kSize, CV_8U),
      bg(kSize, kSize, CV_8U);
  for (auto _ : state) {
    for (int k = 0; k < 16; ++k) {
      const double deg = k * 22.5;
      // warpAffine maps source to destination with M = getRotationMatrix2D(c, θ in degrees):
      // p_rot = c + R(−θ)(p − c) in (u, v) with v down, the graspkit convention.
      const cv::Mat a = cv::getRotationMatrix2D(centre, deg, 1.0);
      cv::warpAffine(mask, rmask, a, mask.size(), cv::INTER_NEAREST, cv::BORDER_CONSTANT, 0);
      cv::Mat& val = values[static_cast<std::size_t>(k)];
      val.setTo(-1);
      for (int i = 0; i < kGrasps; ++i) {
        const auto& g = s.grasps[static_cast<std::size_t>(i)];
        const int b = graspkit::angle_to_bin(static_cast<double>(g.angle));
        if (b % 8 != k % 8) continue;
        const double cu = g.center.x(), cv = g.center.y();
        const double ur = a.at<double>(0, 0) * cu + a.at<double>(0, 1) * cv + a.at<double>(0, 2);
        const double vr = a.at<double>(1, 0) * cu + a.at<double>(1, 1) * cv + a.at<double>(1, 2);
        const double h = 0.5 * g.width * std::abs(std::cos(g.angle - k * kPi / 8));
        const int row = static_cast<int>(std::floor(vr + 0.5));
        if (row < 0 || row >= kSize) continue;
        const double u0 = std::floor(ur + 0.5);
        float* p = val.ptr<float>(row);
        for (int u = std::max(0, static_cast<int>(u0 - std::floor(h)));
             u <= std::min(kSize - 1, static_cast<int>(u0 + std::floor(h))); ++u) {
          const double x = (u - u0) / h;
          p[u] = std::max(p[u], static_cast<float>(qn(i) * std::exp(-x * x / (2 * sigma * sigma))));
        }
      }
      cv::Mat& cls = classes[static_cast<std::size_t>(k)];
      cv::compare(val, 0, labelled, cv::CMP_GE);
      cv::compare(val, threshold, pos, cv::CMP_GE);
      cv::compare(rmask, 0, bg, cv::CMP_EQ);
      cls.setTo(3);
      cls.setTo(0, labelled);
      cls.setTo(1, pos);
      cls.setTo(2, bg);
      cv::bitwise_not(labelled, labelled);
      cv::bitwise_or(labelled, bg, labelled);
      val.setTo(0, labelled);
    }
    benchmark::DoNotOptimize(values[15].data);
    benchmark::DoNotOptimize(classes[15].data);
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_LabelMapsOpenCV)->Unit(benchmark::kMillisecond);
#endif

}  // namespace

BENCHMARK_MAIN();
