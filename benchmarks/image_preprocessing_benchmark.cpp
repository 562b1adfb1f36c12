// Depth-image pre-processing benchmarks (one core): jet encoding 640 x 480, 16 rotations of a
// 300 x 300 depth image (and label map), hole filling 640 x 480, grey dilation 640 x 480.
// With OpenCV (GRASPKIT_HAVE_OPENCV) the same work is timed with cv::applyColorMap,
// cv::warpAffine, cv::inpaint and cv::dilate (cv::setNumThreads(0): single thread), and the
// jet output is checked bit-exactly against cv::applyColorMap before timing.
//
// Run: build-*/benchmarks/image_preprocessing_benchmark --benchmark_min_time=0.2

#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <random>
#include <vector>

#include "graspkit/image/depth_jet.hpp"
#include "graspkit/image/hole_filling.hpp"
#include "graspkit/image/morphology.hpp"
#include "graspkit/image/rotation.hpp"

#ifdef GRASPKIT_HAVE_OPENCV
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/photo.hpp>
#endif

namespace {

using graspkit::ImageX;
constexpr unsigned kSeed = 20260617;

// Tabletop scene: table tilted by ~4.6 degrees at 0.75 m, three boxes, sensor noise; holes:
// speckle blobs, shadows right of each box, a 12-px band on the left and 8 rows at the bottom.
ImageX<float> tabletop(int w, int h, bool with_holes) {
  std::mt19937 rng{kSeed};
  std::normal_distribution<double> noise(0.0, 0.0005);
  const double f = 1.8 * w, cx = 0.5 * (w - 1), cy = 0.5 * (h - 1);
  const Eigen::Vector3d n = Eigen::Vector3d(0.0, -0.08, 1.0).normalized();
  const double boxes[3][5] = {{-0.08, -0.02, -0.05, 0.03, 0.05},
                              {0.02, 0.07, -0.06, -0.01, 0.08},
                              {0.01, 0.06, 0.02, 0.06, 0.03}};
  ImageX<float> d(h, w);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const Eigen::Vector3d ray((u - cx) / f, (v - cy) / f, 1.0);
      double z = (0.75 / n.dot(ray) * ray).z();
      for (const auto& b : boxes) {
        const Eigen::Vector3d p = (0.75 - b[4]) / n.dot(ray) * ray;
        if (p.x() > b[0] && p.x() < b[1] && p.y() > b[2] && p.y() < b[3]) z = std::min(z, p.z());
      }
      d(v, u) = static_cast<float>(z + noise(rng));
    }
  if (!with_holes) return d;
  ImageX<float> out = d;
  std::uniform_int_distribution<int> uu(0, w - 1), vv(0, h - 1), rr(0, 5);
  for (int b = 0; b < 400; ++b) {
    const int u0 = uu(rng), v0 = vv(rng), r = rr(rng);
    for (int v = std::max(0, v0 - r); v <= std::min(h - 1, v0 + r); ++v)
      for (int u = std::max(0, u0 - r); u <= std::min(w - 1, u0 + r); ++u) out(v, u) = 0;
  }
  for (int v = 0; v < h; ++v)
    for (int u = 1; u < w; ++u)
      if (d(v, u) > d(v, u - 1) + 0.02f)  // step down: box -> table, shadow of 6 px
        for (int k = u; k < std::min(w, u + 6); ++k) out(v, k) = 0;
  out.leftCols(12).setZero();
  out.bottomRows(8).setZero();
  return out;
}

const ImageX<float>& depth640() {
  static const ImageX<float> d = tabletop(640, 480, true);
  return d;
}
const ImageX<float>& depth300() {
  static const ImageX<float> d = tabletop(300, 300, false);
  return d;
}

// ------------------------------------------------------------------------------- jet
void BM_Jet_graspkit(benchmark::State& state) {
  const ImageX<float>& d = depth640();
  graspkit::JetOptions opt;
  opt.mode = static_cast<graspkit::JetMode>(state.range(0));
  opt.channel_order = graspkit::ChannelOrder::kBGR;
  for (auto _ : state) {
    ImageX<std::uint8_t> img = graspkit::depth_to_jet<float>(d, opt);
    benchmark::DoNotOptimize(img.data());
  }
  state.SetItemsProcessed(state.iterations() * d.size());
}
BENCHMARK(BM_Jet_graspkit)->Arg(0)->Arg(1)->Arg(2)->ArgName("mode(0=cv,1=mpl,2=cont)");

#ifdef GRASPKIT_HAVE_OPENCV
// Same work with OpenCV: range of valid depths, 8-bit quantisation, colormap, missing colour.
void BM_Jet_OpenCV(benchmark::State& state) {
  const ImageX<float>& d = depth640();
  const cv::Mat depth(static_cast<int>(d.rows()), static_cast<int>(d.cols()), CV_32F,
                      const_cast<float*>(d.data()));
  for (auto _ : state) {
    const cv::Mat valid = depth > 0;
    double lo = 0, hi = 0;
    cv::minMaxLoc(depth, &lo, &hi, nullptr, nullptr, valid);
    cv::Mat q, color;
    const double s = 255.0 / (hi - lo);
    depth.convertTo(q, CV_8U, -s, hi * s);
    cv::applyColorMap(q, color, cv::COLORMAP_JET);
    color.setTo(cv::Scalar(0, 0, 0), ~valid);
    benchmark::DoNotOptimize(color.data);
  }
  state.SetItemsProcessed(state.iterations() * d.size());
}
BENCHMARK(BM_Jet_OpenCV);

// The LUT step alone, on a precomputed 8-bit image.
void BM_Jet_OpenCV_ApplyColorMapOnly(benchmark::State& state) {
  cv::Mat q(480, 640, CV_8U);
  std::mt19937 rng{kSeed};
  for (int i = 0; i < q.rows * q.cols; ++i) q.data[i] = static_cast<std::uint8_t>(rng() & 255);
  for (auto _ : state) {
    cv::Mat color;
    cv::applyColorMap(q, color, cv::COLORMAP_JET);
    benchmark::DoNotOptimize(color.data);
  }
  state.SetItemsProcessed(state.iterations() * q.rows * q.cols);
}
BENCHMARK(BM_Jet_OpenCV_ApplyColorMapOnly);

// Bit-exactness check against cv::applyColorMap (all 256 levels and a real depth image).
bool jet_matches_opencv() {
  cv::Mat ramp(1, 256, CV_8U), color;
  for (int i = 0; i < 256; ++i) ramp.data[i] = static_cast<std::uint8_t>(i);
  cv::applyColorMap(ramp, color, cv::COLORMAP_JET);
  const graspkit::JetLut lut = graspkit::jet_lut(graspkit::JetMode::kOpenCV);
  for (int i = 0; i < 256; ++i)
    for (int c = 0; c < 3; ++c)
      if (color.data[3 * i + c] != lut[i][2 - c]) return false;
  // End to end: our 8-bit quantisation fed to OpenCV gives our colours.
  const ImageX<float>& d = depth640();
  graspkit::JetOptions opt;
  opt.channel_order = graspkit::ChannelOrder::kBGR;
  const ImageX<std::uint8_t> ours = graspkit::depth_to_jet<float>(d, opt);
  double lo = 1e9, hi = 0;
  for (Eigen::Index i = 0; i < d.size(); ++i)
    if (d.data()[i] > 0)
      lo = std::min(lo, double(d.data()[i])), hi = std::max(hi, double(d.data()[i]));
  cv::Mat q(static_cast<int>(d.rows()), static_cast<int>(d.cols()), CV_8U);
  for (Eigen::Index i = 0; i < d.size(); ++i)
    q.data[i] =
        static_cast<std::uint8_t>(std::nearbyint((hi - d.data()[i]) * (255.0 * (1.0 / (hi - lo)))));
  cv::applyColorMap(q, color, cv::COLORMAP_JET);
  for (Eigen::Index i = 0; i < d.size(); ++i) {
    if (!(d.data()[i] > 0)) continue;
    for (int c = 0; c < 3; ++c)
      if (color.data[3 * i + c] != ours.data()[3 * i + c]) return false;
  }
  return true;
}
#endif

// ------------------------------------------------------------------------------- rotation
void BM_Rotate16Bins_graspkit(benchmark::State& state) {
  const ImageX<float>& d = depth300();
  const float pad = static_cast<float>(graspkit::background_depth(d));
  for (auto _ : state) {
    for (int k = 0; k < graspkit::kNumOrientationBins; ++k) {
      auto r = graspkit::rotate_image_to_bin(d, k, graspkit::Interpolation::kBilinear, pad);
      benchmark::DoNotOptimize(r.image.data());
      benchmark::DoNotOptimize(r.padded.data());
    }
  }
  state.SetItemsProcessed(state.iterations() * 16 * d.size());
}
BENCHMARK(BM_Rotate16Bins_graspkit);

void BM_Rotate16BinsLabels_graspkit(benchmark::State& state) {
  ImageX<std::uint8_t> labels(300, 300);
  for (int v = 0; v < 300; ++v)
    for (int u = 0; u < 300; ++u) labels(v, u) = static_cast<std::uint8_t>((u / 10 + v / 7) % 3);
  for (auto _ : state) {
    for (int k = 0; k < graspkit::kNumOrientationBins; ++k) {
      auto r = graspkit::rotate_image_to_bin(labels, k, graspkit::Interpolation::kNearest,
                                             std::uint8_t{0});
      benchmark::DoNotOptimize(r.image.data());
    }
  }
  state.SetItemsProcessed(state.iterations() * 16 * labels.size());
}
BENCHMARK(BM_Rotate16BinsLabels_graspkit);

#ifdef GRASPKIT_HAVE_OPENCV
// cv::warpAffine with the same centre and angle (dst -> src map, WARP_INVERSE_MAP); no padded
// mask and no missing-aware interpolation.
void rotate16_opencv(benchmark::State& state, const cv::Mat& src, int interp, double pad) {
  const double cu = 0.5 * (src.cols - 1), cv_ = 0.5 * (src.rows - 1);
  for (auto _ : state) {
    for (int k = 0; k < 16; ++k) {
      const double t = graspkit::bin_angle(k), c = std::cos(t), s = std::sin(t);
      const cv::Matx23d m(c, -s, cu - c * cu + s * cv_, s, c, cv_ - s * cu - c * cv_);
      cv::Mat dst;
      cv::warpAffine(src, dst, m, src.size(), interp | cv::WARP_INVERSE_MAP, cv::BORDER_CONSTANT,
                     cv::Scalar(pad));
      benchmark::DoNotOptimize(dst.data);
    }
  }
  state.SetItemsProcessed(state.iterations() * 16 * src.rows * src.cols);
}
void BM_Rotate16Bins_OpenCV(benchmark::State& state) {
  const ImageX<float>& d = depth300();
  const cv::Mat src(300, 300, CV_32F, const_cast<float*>(d.data()));
  rotate16_opencv(state, src, cv::INTER_LINEAR, graspkit::background_depth(d));
}
BENCHMARK(BM_Rotate16Bins_OpenCV);
void BM_Rotate16BinsLabels_OpenCV(benchmark::State& state) {
  cv::Mat labels(300, 300, CV_8U);
  for (int v = 0; v < 300; ++v)
    for (int u = 0; u < 300; ++u)
      labels.at<std::uint8_t>(v, u) = static_cast<std::uint8_t>((u / 10 + v / 7) % 3);
  rotate16_opencv(state, labels, cv::INTER_NEAREST, 0);
}
BENCHMARK(BM_Rotate16BinsLabels_OpenCV);
#endif

// ------------------------------------------------------------------------------- hole filling
void BM_FillHoles_graspkit(benchmark::State& state) {
  const ImageX<float>& d = depth640();
  graspkit::HoleFillOptions opt;
  opt.method = static_cast<graspkit::HoleFillMethod>(state.range(0));
  Eigen::Index missing = 0;
  for (Eigen::Index i = 0; i < d.size(); ++i) missing += !(d.data()[i] > 0);
  for (auto _ : state) {
    auto r = graspkit::fill_holes(d, opt);
    benchmark::DoNotOptimize(r.depth.data());
  }
  state.counters["missing_px"] = static_cast<double>(missing);
  state.SetItemsProcessed(state.iterations() * d.size());
}
BENCHMARK(BM_FillHoles_graspkit)->Arg(0)->Arg(1)->ArgName("method(0=far,1=inv_dil)");

#ifdef GRASPKIT_HAVE_OPENCV
void BM_FillHoles_OpenCVInpaint(benchmark::State& state) {
  const ImageX<float>& d = depth640();
  const cv::Mat src(480, 640, CV_32F, const_cast<float*>(d.data()));
  const cv::Mat mask = src <= 0;
  for (auto _ : state) {
    cv::Mat dst;
    cv::inpaint(src, mask, dst, static_cast<double>(state.range(0)),
                state.range(1) == 0 ? cv::INPAINT_TELEA : cv::INPAINT_NS);
    benchmark::DoNotOptimize(dst.data);
  }
  state.SetItemsProcessed(state.iterations() * d.size());
}
BENCHMARK(BM_FillHoles_OpenCVInpaint)->Args({3, 0})->Args({3, 1})->ArgNames({"radius", "ns"});
#endif

// ------------------------------------------------------------------------------- morphology
void BM_Dilate_graspkit(benchmark::State& state) {
  const ImageX<float>& d = depth640();
  const int k = static_cast<int>(state.range(0));
  for (auto _ : state) {
    ImageX<float> r = graspkit::dilate<float>(d, k, k);
    benchmark::DoNotOptimize(r.data());
  }
  state.SetItemsProcessed(state.iterations() * d.size());
}
BENCHMARK(BM_Dilate_graspkit)->Arg(5)->Arg(15);

#ifdef GRASPKIT_HAVE_OPENCV
void BM_Dilate_OpenCV(benchmark::State& state) {
  const ImageX<float>& d = depth640();
  const cv::Mat src(480, 640, CV_32F, const_cast<float*>(d.data()));
  const int k = static_cast<int>(state.range(0));
  const cv::Mat se = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(k, k));
  for (auto _ : state) {
    cv::Mat dst;
    cv::dilate(src, dst, se);
    benchmark::DoNotOptimize(dst.data);
  }
  state.SetItemsProcessed(state.iterations() * d.size());
}
BENCHMARK(BM_Dilate_OpenCV)->Arg(5)->Arg(15);
#endif

}  // namespace

int main(int argc, char** argv) {
#ifdef GRASPKIT_HAVE_OPENCV
  cv::setNumThreads(0);  // one core, like graspkit
  const bool exact = jet_matches_opencv();
  std::printf("graspkit kOpenCV jet vs cv::applyColorMap: %s\n", exact ? "bit-exact" : "MISMATCH");
  if (!exact) return 1;
#endif
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
