// Tests of graspkit/image/labels.hpp across orientation bins: exact half-turn symmetry of bins k
// and k + 8, nearest-bin selection (never bin 16), rotation padding never labelled, background
// equal to the nearest-neighbour rotation of the mask (rotate_image), alignment with the
// rotated frame.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "graspkit/image/labels.hpp"
#include "graspkit/image/rotation.hpp"

namespace {

using graspkit::ImageGrasp;
using graspkit::ImageX;
using graspkit::LabelOptions;
using graspkit::VectorX;

constexpr double kPi = 3.14159265358979323846;
constexpr unsigned kSeed = 123456u;

template <typename T>
class LabelBinsTyped : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(LabelBinsTyped, Scalars);

template <typename S>
ImageGrasp<S> grasp(double cu, double cv, double angle, double width) {
  ImageGrasp<S> g;
  g.center = Eigen::Matrix<S, 2, 1>(static_cast<S>(cu), static_cast<S>(cv));
  g.angle = static_cast<S>(angle);
  g.width = static_cast<S>(width);
  return g;
}

// A mask of random discs (object pixels = 1).
ImageX<std::uint8_t> blob_mask(int w, int h, std::mt19937& rng) {
  ImageX<std::uint8_t> m = ImageX<std::uint8_t>::Zero(h, w);
  std::uniform_real_distribution<double> pu(0, w - 1), pv(0, h - 1), pr(3, 0.25 * std::min(w, h));
  for (int i = 0; i < 6; ++i) {
    const double cu = pu(rng), cv = pv(rng), r = pr(rng);
    for (int v = 0; v < h; ++v) {
      for (int u = 0; u < w; ++u) {
        if ((u - cu) * (u - cu) + (v - cv) * (v - cv) <= r * r) m(v, u) = 1;
      }
    }
  }
  return m;
}

template <typename S>
struct Scene {
  std::vector<ImageGrasp<S>> grasps;
  VectorX<S> qualities;
};

template <typename S>
Scene<S> random_scene(int w, int h, int n, std::mt19937& rng) {
  std::uniform_real_distribution<double> pu(-5, w + 5), pv(-5, h + 5), ang(-7, 7), wid(1, 40),
      q(0, 1);
  Scene<S> s;
  s.qualities.resize(n);
  for (int i = 0; i < n; ++i) {
    s.grasps.push_back(grasp<S>(pu(rng), pv(rng), ang(rng), wid(rng)));
    s.qualities(i) = static_cast<S>(q(rng));
  }
  return s;
}

template <typename M>
M half_turn(const M& m) {
  return m.reverse();
}

TYPED_TEST(LabelBinsTyped, SymmetricBinsAreExactHalfTurns) {
  using S = TypeParam;
  std::mt19937 rng{kSeed};
  for (const auto& [w, h] : std::vector<std::pair<int, int>>{{61, 47}, {60, 45}, {32, 32}}) {
    const auto mask = blob_mask(w, h, rng);
    const auto scene = random_scene<S>(w, h, 80, rng);
    LabelOptions<S> opt;
    opt.thickness = 2;
    const auto m = graspkit::make_label_maps(scene.grasps, scene.qualities, w, h, mask, opt);
    for (std::size_t k = 0; k < 8; ++k) {
      EXPECT_TRUE(m.values[k + 8] == half_turn(m.values[k])) << w << "x" << h << " bin " << k;
      EXPECT_TRUE(m.classes[k + 8] == half_turn(m.classes[k])) << w << "x" << h << " bin " << k;
    }
  }
}

TYPED_TEST(LabelBinsTyped, NonSymmetricUsesOnlyTheNearestBin) {
  using S = TypeParam;
  const int w = 50, h = 40;
  const ImageX<std::uint8_t> mask = ImageX<std::uint8_t>::Ones(h, w);
  LabelOptions<S> opt;
  opt.symmetric = false;
  for (int b = 0; b < 16; ++b) {
    const double theta = b * kPi / 8 + 0.05;
    const std::vector<ImageGrasp<S>> g1 = {grasp<S>(24.3, 19.6, theta, 16)};
    const std::vector<ImageGrasp<S>> g2 = {grasp<S>(24.3, 19.6, theta + kPi, 16)};
    const VectorX<S> q = VectorX<S>::Constant(1, S(0.5));
    const auto m1 = graspkit::make_label_maps(g1, q, w, h, mask, opt);
    const auto m2 = graspkit::make_label_maps(g2, q, w, h, mask, opt);
    const std::size_t b2 = static_cast<std::size_t>((b + 8) % 16);
    EXPECT_EQ(m1.bins[0], b);
    EXPECT_EQ(m2.bins[0], static_cast<int>(b2));
    for (std::size_t k = 0; k < 16; ++k) {
      EXPECT_EQ(m1.values[k].maxCoeff() > 0, k == static_cast<std::size_t>(b))
          << "b " << b << " k " << k;
      EXPECT_EQ(m2.values[k].maxCoeff() > 0, k == b2) << "b " << b << " k " << k;
    }
    // θ + π in bin b + 8 is the half turn of θ in bin b.
    EXPECT_TRUE(m2.classes[b2] == half_turn(m1.classes[static_cast<std::size_t>(b)]));
    EXPECT_LE(
        (m2.values[b2] - half_turn(m1.values[static_cast<std::size_t>(b)])).cwiseAbs().maxCoeff(),
        S(1e-6));
    // Symmetric labels = the union of the two non-symmetric ones.
    LabelOptions<S> sym;
    const auto ms = graspkit::make_label_maps(g1, q, w, h, mask, sym);
    for (std::size_t k = 0; k < 16; ++k) {
      EXPECT_LE((ms.values[k] - m1.values[k].cwiseMax(m2.values[k])).cwiseAbs().maxCoeff(),
                S(1e-6));
    }
  }
}

TYPED_TEST(LabelBinsTyped, BinIndexWrapsAndIsNeverSixteen) {
  using S = TypeParam;
  const int w = 40, h = 40;
  const ImageX<std::uint8_t> mask = ImageX<std::uint8_t>::Ones(h, w);
  const double deg = kPi / 180;
  const std::vector<double> angles = {350 * deg,      349 * deg,           -0.01,
                                      2 * kPi,        6 * kPi + kPi / 8,   -kPi / 8,
                                      15.6 * kPi / 8, 168.75 * deg + 0.001};
  const std::vector<int> want = {0, 0, 0, 0, 1, 15, 0, 8};
  std::vector<ImageGrasp<S>> gs;
  for (double a : angles) gs.push_back(grasp<S>(20, 20, a, 10));
  const VectorX<S> q = VectorX<S>::Constant(static_cast<Eigen::Index>(gs.size()), S(0.5));
  const auto m = graspkit::make_label_maps(gs, q, w, h, mask);
  ASSERT_EQ(m.bins.size(), want.size());
  for (std::size_t i = 0; i < want.size(); ++i) {
    EXPECT_EQ(m.bins[i], want[i]) << "angle " << angles[i];
    EXPECT_GE(m.bins[i], 0);
    EXPECT_LT(m.bins[i], 16);
  }
  // A single grasp at 350° (MetaGrasp's round(θ / 22.5°) = 16 case) lands in bins 0 and 8.
  const auto one = graspkit::make_label_maps(std::vector<ImageGrasp<S>>{gs[0]},
                                             VectorX<S>::Constant(1, S(1)), w, h, mask);
  for (std::size_t k = 0; k < 16; ++k) {
    EXPECT_EQ(one.values[k].maxCoeff() > 0, k == 0 || k == 8) << "bin " << k;
  }
}

TYPED_TEST(LabelBinsTyped, PaddingNeverLeaksIntoLabels) {
  using S = TypeParam;
  std::mt19937 rng{kSeed + 1};
  const int w = 64, h = 48;
  const ImageX<std::uint8_t> mask = ImageX<std::uint8_t>::Ones(h, w);  // all object
  // Long grasps all over the image, including its corners, so bands cross the padding.
  std::uniform_real_distribution<double> pu(0, w - 1), pv(0, h - 1), ang(0, 2 * kPi);
  std::vector<ImageGrasp<S>> gs;
  for (int i = 0; i < 200; ++i) gs.push_back(grasp<S>(pu(rng), pv(rng), ang(rng), 60));
  gs.push_back(grasp<S>(0, 0, kPi / 4, 30));
  gs.push_back(grasp<S>(w - 1, h - 1, kPi / 4, 30));
  const VectorX<S> q = VectorX<S>::Constant(static_cast<Eigen::Index>(gs.size()), S(0.8));
  LabelOptions<S> opt;
  opt.thickness = 3;
  const auto m = graspkit::make_label_maps(gs, q, w, h, mask, opt);
  for (int k = 0; k < 16; ++k) {
    const auto rot = graspkit::rotate_image_to_bin<std::uint8_t>(
        mask, k % 8, graspkit::Interpolation::kNearest, 0);
    const ImageX<std::uint8_t> padded = k < 8 ? rot.padded : half_turn(rot.padded);
    const auto& c = m.classes[static_cast<std::size_t>(k)];
    const auto& val = m.values[static_cast<std::size_t>(k)];
    int n_padded = 0, n_labelled = 0;
    for (int v = 0; v < h; ++v) {
      for (int u = 0; u < w; ++u) {
        if (padded(v, u)) {
          ++n_padded;
          ASSERT_EQ(c(v, u), 2) << "bin " << k << " (" << u << ", " << v << ")";
          ASSERT_EQ(val(v, u), S(0));
        } else {
          ASSERT_NE(c(v, u), 2);  // the mask is all object
          n_labelled += c(v, u) <= 1;
        }
      }
    }
    if (k % 4 != 0) {
      EXPECT_GT(n_padded, 0) << "bin " << k;
    }
    EXPECT_GT(n_labelled, 0) << "bin " << k;
  }
}

TEST(LabelBins, BackgroundIsTheNearestRotationOfTheMask) {
  std::mt19937 rng{kSeed + 2};
  for (const auto& [w, h] : std::vector<std::pair<int, int>>{{64, 48}, {63, 48}, {50, 50}}) {
    const auto mask = blob_mask(w, h, rng);
    const auto scene = random_scene<double>(w, h, 30, rng);
    const auto m = graspkit::make_label_maps(scene.grasps, scene.qualities, w, h, mask);
    for (int k = 0; k < 16; ++k) {
      const auto rot = graspkit::rotate_image_to_bin<std::uint8_t>(
          mask, k, graspkit::Interpolation::kNearest, 0);
      const ImageX<std::uint8_t> bg = (rot.image.array() == 0).cast<std::uint8_t>();
      const ImageX<std::uint8_t> ours =
          (m.classes[static_cast<std::size_t>(k)].array() == 2).cast<std::uint8_t>();
      // Where they differ, the pixel's source position must be a rounding tie (half-way between
      // pixel centres up to rounding): bins k + 8 are defined as exact half turns of bins k, and
      // nearest rounding (half up) is not symmetric under a half turn.
      int differ = 0;
      for (int v = 0; v < h; ++v) {
        for (int u = 0; u < w; ++u) {
          if (ours(v, u) == bg(v, u)) continue;
          ++differ;
          ASSERT_GE(k, 8) << "bins 0..7 use rotate_image itself";
          const Eigen::Vector2d p =
              graspkit::rotated_to_original(Eigen::Vector2d(u, v), graspkit::bin_angle(k), w, h);
          const double tie_u = std::abs(p.x() - std::floor(p.x()) - 0.5);
          const double tie_v = std::abs(p.y() - std::floor(p.y()) - 0.5);
          EXPECT_LT(std::min(tie_u, tie_v), 1e-9)
              << w << "x" << h << " bin " << k << " pixel (" << u << ", " << v << ")";
        }
      }
      if ((w - h) % 2 == 0 && k % 4 == 0) {
        EXPECT_EQ(differ, 0) << "bin " << k << " is a pixel permutation";
      }
      EXPECT_LE(differ, w + h) << w << "x" << h << " bin " << k;
    }
  }
}

TEST(LabelBins, MaskRotationEqualsRotateImageOnManySizes) {
  std::mt19937 rng{kSeed + 5};
  std::bernoulli_distribution bit(0.6);
  std::vector<std::pair<int, int>> sizes;
  for (int w = 1; w <= 9; ++w) {
    for (int h = 1; h <= 9; ++h) sizes.emplace_back(w, h);
  }
  sizes.insert(sizes.end(), {{17, 40}, {40, 17}, {31, 31}, {100, 3}});
  for (const auto& [w, h] : sizes) {
    ImageX<std::uint8_t> mask(h, w);
    for (Eigen::Index i = 0; i < mask.size(); ++i) mask.data()[i] = bit(rng) ? 7 : 0;
    const auto m = graspkit::make_label_maps(std::vector<ImageGrasp<double>>{}, Eigen::VectorXd(0),
                                             w, h, mask);
    for (int k = 0; k < 8; ++k) {
      const auto rot = graspkit::rotate_image_to_bin<std::uint8_t>(
          mask, k, graspkit::Interpolation::kNearest, 0);
      const ImageX<std::uint8_t> want = (rot.image.array() == 0)
                                            .select(ImageX<std::uint8_t>::Constant(h, w, 2),
                                                    ImageX<std::uint8_t>::Constant(h, w, 3));
      ASSERT_TRUE(m.classes[static_cast<std::size_t>(k)] == want) << w << "x" << h << " bin " << k;
      ASSERT_TRUE(m.classes[static_cast<std::size_t>(k + 8)] == half_turn(want))
          << w << "x" << h << " bin " << k + 8;
    }
  }
}

TEST(LabelBins, StridedMaskViewAndReusedOutputGiveTheSameMaps) {
  std::mt19937 rng{kSeed + 4};
  const int w = 45, h = 38;
  const auto big = blob_mask(w + 10, h + 7, rng);
  const ImageX<std::uint8_t> mask = big.block(3, 4, h, w);
  const auto scene = random_scene<float>(w, h, 40, rng);
  const auto a = graspkit::make_label_maps(scene.grasps, scene.qualities, w, h, mask);
  const auto b =
      graspkit::make_label_maps(scene.grasps, scene.qualities, w, h, big.block(3, 4, h, w));
  // The reusing overload, called on an output holding another scene's maps.
  graspkit::LabelMaps<float> c;
  const auto other = random_scene<float>(w, h, 7, rng);
  graspkit::make_label_maps(other.grasps, other.qualities, w, h, mask, {}, c);
  graspkit::make_label_maps(scene.grasps, scene.qualities, w, h, mask, {}, c);
  for (std::size_t k = 0; k < 16; ++k) {
    EXPECT_TRUE(a.values[k] == b.values[k]) << k;
    EXPECT_TRUE(a.classes[k] == b.classes[k]) << k;
    EXPECT_TRUE(a.values[k] == c.values[k]) << k;
    EXPECT_TRUE(a.classes[k] == c.classes[k]) << k;
  }
  EXPECT_EQ(a.bins, c.bins);
  EXPECT_EQ(a.threshold, c.threshold);
  // No grasps after a scene with grasps: the threshold is reset.
  graspkit::make_label_maps(std::vector<ImageGrasp<float>>{}, Eigen::VectorXf(0), w, h, mask, {},
                            c);
  EXPECT_FALSE(c.threshold.has_value());
  EXPECT_EQ(c.values[3].maxCoeff(), 0.0f);
}

TEST(LabelBins, CentrePixelMapsBackToTheGraspCentre) {
  const int w = 90, h = 70;
  std::mt19937 rng{kSeed + 3};
  std::uniform_real_distribution<double> pu(30, 60), pv(25, 45), ang(-4, 4), wid(5, 30);
  const ImageX<std::uint8_t> mask = ImageX<std::uint8_t>::Ones(h, w);
  LabelOptions<double> opt;
  opt.profile = graspkit::LabelProfile::kCenterPixel;
  opt.symmetric = false;
  for (int i = 0; i < 50; ++i) {
    const auto g = grasp<double>(pu(rng), pv(rng), ang(rng), wid(rng));
    const auto m = graspkit::make_label_maps(std::vector<ImageGrasp<double>>{g},
                                             Eigen::VectorXd::Constant(1, 1.0), w, h, mask, opt);
    const int b = m.bins[0];
    const auto& val = m.values[static_cast<std::size_t>(b)];
    Eigen::Index vr = 0, ur = 0;
    EXPECT_EQ(val.maxCoeff(&vr, &ur), 1.0);
    EXPECT_EQ((val.array() > 0).count(), 1);
    const Eigen::Vector2d back = graspkit::rotated_to_original(
        Eigen::Vector2d(static_cast<double>(ur), static_cast<double>(vr)), graspkit::bin_angle(b),
        w, h);
    EXPECT_LE((back - g.center).norm(), std::sqrt(0.5) + 1e-9) << "grasp " << i;
  }
}

}  // namespace
