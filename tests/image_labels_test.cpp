// Tests of graspkit/image/labels.hpp: the Gaussian profile (peak, σ, extent) checked against the
// closed form, thickness, max-compositing, centre-only labels, quality normalisation and the
// threshold / tie rule, class counts.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "graspkit/image/labels.hpp"

namespace {

using graspkit::ClassLabel;
using graspkit::ImageGrasp;
using graspkit::ImageX;
using graspkit::LabelOptions;
using graspkit::LabelProfile;
using graspkit::QualityNormalization;
using graspkit::VectorX;

constexpr double kPi = 3.14159265358979323846;

template <typename T>
class LabelsTyped : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(LabelsTyped, Scalars);

template <typename S>
double tol() {
  return std::is_same_v<S, float> ? 2e-6 : 1e-13;
}

template <typename S>
ImageGrasp<S> grasp(double cu, double cv, double angle, double width) {
  ImageGrasp<S> g;
  g.center = Eigen::Matrix<S, 2, 1>(static_cast<S>(cu), static_cast<S>(cv));
  g.angle = static_cast<S>(angle);
  g.width = static_cast<S>(width);
  return g;
}

template <typename S>
VectorX<S> vec(std::initializer_list<double> v) {
  VectorX<S> out(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double x : v) out(i++) = static_cast<S>(x);
  return out;
}

ImageX<std::uint8_t> full_mask(int w, int h) { return ImageX<std::uint8_t>::Ones(h, w); }

int cls(const ImageX<std::uint8_t>& m, int v, int u) { return m(v, u); }

// The rotated frame of angle a, computed here independently of rotation.hpp.
Eigen::Vector2d to_rotated(const Eigen::Vector2d& p, double a, int w, int h) {
  const Eigen::Vector2d c(0.5 * (w - 1), 0.5 * (h - 1));
  const Eigen::Vector2d d = p - c;
  return c + Eigen::Vector2d(std::cos(a) * d.x() + std::sin(a) * d.y(),
                             -std::sin(a) * d.x() + std::cos(a) * d.y());
}

TYPED_TEST(LabelsTyped, HorizontalProfileMatchesClosedForm) {
  using S = TypeParam;
  const int w = 64, h = 48;
  const double q = 0.7;
  // Contacts (10, 20) and (50, 20): centre column 30, half-length 20.
  const std::vector<ImageGrasp<S>> gs = {
      ImageGrasp<S>::from_contacts({S(10), S(20)}, {S(50), S(20)})};
  LabelOptions<S> opt;
  opt.normalization = QualityNormalization::kNone;
  const auto maps = graspkit::make_label_maps(gs, vec<S>({q}), w, h, full_mask(w, h), opt);
  ASSERT_EQ(maps.values.size(), 16u);
  ASSERT_EQ(maps.classes.size(), 16u);
  const double sigma = 1.0 / std::sqrt(2.0 * std::log(100.0));
  EXPECT_NEAR(graspkit::kDefaultLabelSigma, sigma, 1e-16);
  const auto& m = maps.values[0];
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const double x = (u - 30) / 20.0;
      const double expected =
          (v == 20 && std::abs(x) <= 1) ? q * std::exp(-x * x / (2 * sigma * sigma)) : 0;
      ASSERT_NEAR(static_cast<double>(m(v, u)), expected, tol<S>()) << "u=" << u << " v=" << v;
    }
  }
  // Peak = quality exactly at the centre pixel; about 1 % at the contacts.
  EXPECT_EQ(m(20, 30), static_cast<S>(q));
  EXPECT_NEAR(static_cast<double>(m(20, 10)), 0.01 * q, 1e-7);
  EXPECT_NEAR(static_cast<double>(m(20, 50)), 0.01 * q, 1e-7);
  // σ: at x = σ the profile is exp(−½) of the peak (interpolate between pixels at x = ±σ).
  const double u_sigma = 30 + 20 * sigma;
  const int ul = static_cast<int>(std::floor(u_sigma));
  const double a = u_sigma - ul;
  const double lin =
      (1 - a) * static_cast<double>(m(20, ul)) + a * static_cast<double>(m(20, ul + 1));
  EXPECT_NEAR(lin / q, std::exp(-0.5), 2e-3);
  // Pixels just outside the contacts are not labelled: object pixels there are ignore.
  EXPECT_EQ(cls(maps.classes[0], 20, 9), static_cast<int>(ClassLabel::kIgnore));
  EXPECT_EQ(cls(maps.classes[0], 20, 51), static_cast<int>(ClassLabel::kIgnore));
  EXPECT_EQ(cls(maps.classes[0], 19, 30), static_cast<int>(ClassLabel::kIgnore));
}

TYPED_TEST(LabelsTyped, SigmaParameterAndFractionalCentre) {
  using S = TypeParam;
  const int w = 80, h = 40;
  // Centre (30.3, 20.2) → centre pixel column 30, row 20; half-length 17.5.
  const std::vector<ImageGrasp<S>> gs = {grasp<S>(30.3, 20.2, 0.0, 35.0)};
  LabelOptions<S> opt;
  opt.normalization = QualityNormalization::kNone;
  opt.sigma = S(0.5);
  const auto maps = graspkit::make_label_maps(gs, vec<S>({0.9}), w, h, full_mask(w, h), opt);
  const auto& m = maps.values[0];
  for (int u = 0; u < w; ++u) {
    const double d = u - 30;
    const double x = d / 17.5;
    const double expected = std::abs(d) <= 17.5 ? 0.9 * std::exp(-x * x / (2 * 0.25)) : 0.0;
    EXPECT_NEAR(static_cast<double>(m(20, u)), expected, tol<S>()) << "u=" << u;
    EXPECT_EQ(m(19, u), S(0));
    EXPECT_EQ(m(21, u), S(0));
  }
}

TYPED_TEST(LabelsTyped, RotatedBinProfileMatchesClosedForm) {
  using S = TypeParam;
  const int w = 101, h = 90;
  // Bin 3 (θ_3 = 3π/8); the grasp is 0.1 rad off the bin angle.
  const double theta = 3 * kPi / 8 + 0.1;
  const double width = 40;
  const Eigen::Vector2d c(47.3, 41.8);
  const std::vector<ImageGrasp<S>> gs = {grasp<S>(c.x(), c.y(), theta, width)};
  LabelOptions<S> opt;
  opt.normalization = QualityNormalization::kNone;
  const auto maps = graspkit::make_label_maps(gs, vec<S>({0.6}), w, h, full_mask(w, h), opt);
  EXPECT_EQ(maps.bins[0], 3);
  const Eigen::Vector2d cr = to_rotated(c, 3 * kPi / 8, w, h);
  const int u0 = static_cast<int>(std::floor(cr.x() + 0.5));
  const int v0 = static_cast<int>(std::floor(cr.y() + 0.5));
  const double half = 0.5 * width * std::cos(0.1);  // projection onto the bin direction
  const double sigma = graspkit::kDefaultLabelSigma;
  const auto& m = maps.values[3];
  int labelled = 0;
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const double d = u - u0;
      const double x = d / half;
      const double expected =
          (v == v0 && std::abs(d) <= half) ? 0.6 * std::exp(-x * x / (2 * sigma * sigma)) : 0.0;
      ASSERT_NEAR(static_cast<double>(m(v, u)), expected, 1e-5) << "u=" << u << " v=" << v;
      labelled += maps.classes[3](v, u) <= static_cast<int>(ClassLabel::kPositive);
    }
  }
  EXPECT_EQ(labelled, 2 * static_cast<int>(std::floor(half)) + 1);
  // The grasp appears only in bins 3 and 11.
  for (int k = 0; k < 16; ++k) {
    if (k == 3 || k == 11) continue;
    EXPECT_EQ(maps.values[static_cast<std::size_t>(k)].maxCoeff(), S(0)) << "bin " << k;
  }
}

TYPED_TEST(LabelsTyped, ThicknessAddsRowsWithTheSameProfile) {
  using S = TypeParam;
  const int w = 50, h = 30;
  for (int t : {1, 2, 3, 4}) {
    LabelOptions<S> opt;
    opt.thickness = t;
    opt.normalization = QualityNormalization::kNone;
    const std::vector<ImageGrasp<S>> gs = {grasp<S>(25, 14.3, 0.0, 20)};
    const auto maps = graspkit::make_label_maps(gs, vec<S>({1.0}), w, h, full_mask(w, h), opt);
    // rows floor(14.3 − (t − 1)/2 + ½) ... + t − 1
    const int first = static_cast<int>(std::floor(14.3 - 0.5 * (t - 1) + 0.5));
    for (int v = 0; v < h; ++v) {
      const bool in = v >= first && v < first + t;
      for (int u = 0; u < w; ++u) {
        if (in) {
          ASSERT_EQ(maps.values[0](v, u), maps.values[0](first, u)) << "t=" << t;
        } else {
          ASSERT_EQ(maps.values[0](v, u), S(0)) << "t=" << t << " v=" << v;
        }
      }
    }
    EXPECT_EQ(maps.values[0](first, 25), S(1));
  }
}

TYPED_TEST(LabelsTyped, OverlappingGraspsKeepTheMaximum) {
  using S = TypeParam;
  const int w = 60, h = 60;
  std::mt19937 rng{20240601};
  std::uniform_real_distribution<double> pos(10, 50), ang(-kPi, kPi), wid(4, 30), qd(0, 1);
  LabelOptions<S> opt;
  opt.normalization = QualityNormalization::kNone;
  opt.threshold = S(0.5);
  for (int trial = 0; trial < 10; ++trial) {
    std::vector<ImageGrasp<S>> all;
    std::vector<double> qs;
    for (int i = 0; i < 6; ++i) {
      all.push_back(grasp<S>(pos(rng), pos(rng), ang(rng), wid(rng)));
      qs.push_back(qd(rng));
    }
    VectorX<S> qa(6);
    for (int i = 0; i < 6; ++i) qa(i) = static_cast<S>(qs[static_cast<std::size_t>(i)]);
    const auto together = graspkit::make_label_maps(all, qa, w, h, full_mask(w, h), opt);
    std::vector<ImageX<S>> expected(16, ImageX<S>::Zero(h, w));
    std::vector<ImageX<int>> labelled(16, ImageX<int>::Zero(h, w));
    for (int i = 0; i < 6; ++i) {
      const auto one = graspkit::make_label_maps(
          std::vector<ImageGrasp<S>>{all[static_cast<std::size_t>(i)]},
          vec<S>({qs[static_cast<std::size_t>(i)]}), w, h, full_mask(w, h), opt);
      for (std::size_t k = 0; k < 16; ++k) {
        expected[k] = expected[k].cwiseMax(one.values[k]);
        labelled[k] += (one.classes[k].array() <= 1).template cast<int>().matrix();
      }
    }
    for (std::size_t k = 0; k < 16; ++k) {
      ASSERT_TRUE(together.values[k] == expected[k]) << "trial " << trial << " bin " << k;
      for (int v = 0; v < h; ++v) {
        for (int u = 0; u < w; ++u) {
          const double x = static_cast<double>(together.values[k](v, u));
          if (cls(together.classes[k], v, u) == 2) {  // rotation padding
            ASSERT_EQ(x, 0.0);
            continue;
          }
          const int want = labelled[k](v, u) == 0 ? 3 : (x >= 0.5 ? 1 : 0);
          ASSERT_EQ(cls(together.classes[k], v, u), want);
        }
      }
    }
  }
}

TYPED_TEST(LabelsTyped, CenterPixelLabelsOnlyTheCentre) {
  using S = TypeParam;
  const int w = 70, h = 50;
  std::mt19937 rng{77};
  std::uniform_real_distribution<double> pu(5, 65), pv(5, 45), ang(-4, 4), wid(5, 40), qd(0, 1);
  std::vector<ImageGrasp<S>> gs;
  VectorX<S> qs(12);
  for (int i = 0; i < 12; ++i) {
    gs.push_back(grasp<S>(pu(rng), pv(rng), ang(rng), wid(rng)));
    qs(i) = static_cast<S>(qd(rng));
  }
  LabelOptions<S> opt;
  opt.profile = LabelProfile::kCenterPixel;
  const auto c = graspkit::make_label_maps(gs, qs, w, h, full_mask(w, h), opt);
  opt.profile = LabelProfile::kGaussian;
  const auto g = graspkit::make_label_maps(gs, qs, w, h, full_mask(w, h), opt);
  ASSERT_TRUE(c.threshold.has_value());
  EXPECT_EQ(*c.threshold, *g.threshold);
  for (std::size_t i = 0; i < gs.size(); ++i) {
    const int b = c.bins[i] % 8;
    const double theta_b = b * kPi / 8;
    const Eigen::Vector2d cr = to_rotated(gs[i].center.template cast<double>(), theta_b, w, h);
    const int u0 = static_cast<int>(std::floor(cr.x() + 0.5));
    const int v0 = static_cast<int>(std::floor(cr.y() + 0.5));
    const S qn = c.normalized_qualities(static_cast<Eigen::Index>(i));
    if (u0 < 0 || u0 >= w || v0 < 0 || v0 >= h) continue;
    if (c.classes[static_cast<std::size_t>(b)](v0, u0) == 2) continue;  // rotation padding
    // The centre pixel holds at least the grasp's own quality, in both variants.
    EXPECT_GE(c.values[static_cast<std::size_t>(b)](v0, u0), qn);
    EXPECT_GE(g.values[static_cast<std::size_t>(b)](v0, u0), qn);
  }
  // Centre-only: labelled pixel count ≤ grasps per bin pair, and every labelled pixel of the
  // centre map has the same value in the Gaussian map or less (the Gaussian only adds pixels).
  int labelled = 0;
  for (std::size_t k = 0; k < 16; ++k) {
    for (int v = 0; v < h; ++v) {
      for (int u = 0; u < w; ++u) {
        if (c.classes[k](v, u) > 1) continue;
        ++labelled;
        EXPECT_LE(c.values[k](v, u), g.values[k](v, u));
        EXPECT_LE(g.classes[k](v, u), 1);
      }
    }
  }
  EXPECT_LE(labelled, 2 * 12);
  EXPECT_GE(labelled, 2);
}

TYPED_TEST(LabelsTyped, NormalizationModes) {
  using S = TypeParam;
  const VectorX<S> q = vec<S>({0.2, 0.6, 0.4, 0.2});
  const VectorX<S> mm = graspkit::normalize_qualities(q, QualityNormalization::kMinMax);
  EXPECT_NEAR(static_cast<double>(mm(0)), 0.0, tol<S>());
  EXPECT_NEAR(static_cast<double>(mm(1)), 1.0, tol<S>());
  EXPECT_NEAR(static_cast<double>(mm(2)), 0.5, 1e-6);
  EXPECT_NEAR(static_cast<double>(mm(3)), 0.0, tol<S>());
  const VectorX<S> dm = graspkit::normalize_qualities(q, QualityNormalization::kDivideByMax);
  EXPECT_NEAR(static_cast<double>(dm(0)), 1.0 / 3, 1e-6);
  EXPECT_NEAR(static_cast<double>(dm(1)), 1.0, tol<S>());
  const VectorX<S> none = graspkit::normalize_qualities(q, QualityNormalization::kNone);
  EXPECT_TRUE(none == q);
  // Default is min-max.
  EXPECT_TRUE(graspkit::normalize_qualities(q) == mm);
  // All equal: 1 when positive (equally good), 0 when all are 0 (no force closure).
  EXPECT_TRUE(graspkit::normalize_qualities(vec<S>({0.3, 0.3, 0.3})) == VectorX<S>::Ones(3));
  EXPECT_TRUE(graspkit::normalize_qualities(vec<S>({0.0, 0.0})) == VectorX<S>::Zero(2));
  EXPECT_TRUE(graspkit::normalize_qualities(
                  vec<S>({0.0, 0.0}), QualityNormalization::kDivideByMax) == VectorX<S>::Zero(2));
  EXPECT_EQ(graspkit::normalize_qualities(VectorX<S>(0)).size(), 0);
}

TYPED_TEST(LabelsTyped, ThresholdIsTheLowerMedian) {
  using S = TypeParam;
  EXPECT_EQ(graspkit::label_threshold(vec<S>({0.1, 0.5, 0.3})), S(0.3));
  EXPECT_EQ(graspkit::label_threshold(vec<S>({0.9, 0.1, 0.8, 0.2})), S(0.2));  // lower middle
  EXPECT_EQ(graspkit::label_threshold(vec<S>({0.4})), S(0.4));
  EXPECT_EQ(graspkit::label_threshold(vec<S>({0.5, 0.5, 0.5, 1.0})), S(0.5));
}

TYPED_TEST(LabelsTyped, TieRuleMakesTheMedianGraspPositive) {
  using S = TypeParam;
  const int w = 60, h = 40;
  // Four horizontal grasps in separate rows; qualities 0.1, 0.2, 0.8, 0.9 (kNone): threshold
  // = 0.2 (lower middle). The 0.2 grasp is positive exactly at its centre pixel.
  std::vector<ImageGrasp<S>> gs = {grasp<S>(30, 5, 0, 20), grasp<S>(30, 15, 0, 20),
                                   grasp<S>(30, 25, 0, 20), grasp<S>(30, 35, 0, 20)};
  LabelOptions<S> opt;
  opt.normalization = QualityNormalization::kNone;
  const auto m =
      graspkit::make_label_maps(gs, vec<S>({0.1, 0.2, 0.8, 0.9}), w, h, full_mask(w, h), opt);
  ASSERT_TRUE(m.threshold.has_value());
  EXPECT_EQ(*m.threshold, S(0.2));
  const auto& c = m.classes[0];
  EXPECT_EQ(cls(c, 15, 30), static_cast<int>(ClassLabel::kPositive));
  EXPECT_EQ(cls(c, 15, 29), static_cast<int>(ClassLabel::kNegative));
  EXPECT_EQ(cls(c, 15, 31), static_cast<int>(ClassLabel::kNegative));
  for (int u = 20; u <= 40; ++u) EXPECT_EQ(cls(c, 5, u), static_cast<int>(ClassLabel::kNegative));
  // For the 0.9 grasp: positive where 0.9 exp(−x²/2σ²) ≥ 0.2, i.e. |x| ≤ σ sqrt(2 ln 4.5).
  const double sigma = graspkit::kDefaultLabelSigma;
  const double xmax = sigma * std::sqrt(2 * std::log(0.9 / 0.2));
  int positives = 0;
  for (int u = 0; u < w; ++u) {
    const double x = (u - 30) / 10.0;
    const int want = std::abs(x) > 1 ? 3 : (std::abs(x) <= xmax ? 1 : 0);
    EXPECT_EQ(cls(c, 35, u), want) << "u=" << u;
    positives += cls(c, 35, u) == 1;
  }
  EXPECT_EQ(positives, 2 * static_cast<int>(std::floor(10 * xmax)) + 1);
}

TYPED_TEST(LabelsTyped, ZeroValueIsNeverPositive) {
  using S = TypeParam;
  const int w = 40, h = 20;
  // Min-max maps {0, 0, 0, 0.5} to {0, 0, 0, 1}; the lower median is 0, but value-0 pixels
  // (the zero-quality grasps) stay negative; the good grasp is positive over its whole segment.
  std::vector<ImageGrasp<S>> gs = {grasp<S>(10, 3, 0, 6), grasp<S>(10, 8, 0, 6),
                                   grasp<S>(10, 13, 0, 6), grasp<S>(25, 17, 0, 10)};
  const auto m = graspkit::make_label_maps(gs, vec<S>({0, 0, 0, 0.5}), w, h, full_mask(w, h));
  EXPECT_EQ(*m.threshold, S(0));
  for (int u = 7; u <= 13; ++u) {
    EXPECT_EQ(cls(m.classes[0], 3, u), 0);
    EXPECT_EQ(cls(m.classes[0], 8, u), 0);
  }
  for (int u = 20; u <= 30; ++u) EXPECT_EQ(cls(m.classes[0], 17, u), 1);
}

TYPED_TEST(LabelsTyped, ClassCountsOnARectangleObject) {
  using S = TypeParam;
  const int w = 40, h = 30;
  ImageX<std::uint8_t> mask = ImageX<std::uint8_t>::Zero(h, w);
  mask.block(10, 5, 10, 30).setOnes();  // rows 10..19, columns 5..34: 300 object pixels
  // Horizontal grasp across the object, contacts at columns 5 and 34 (centre 19.5 → column 20,
  // half-length 14.5): columns 6..34 labelled (|u − 20| ≤ 14.5).
  std::vector<ImageGrasp<S>> gs = {ImageGrasp<S>::from_contacts({S(5), S(15)}, {S(34), S(15)})};
  LabelOptions<S> opt;
  opt.normalization = QualityNormalization::kNone;
  opt.threshold = S(0.25);
  const auto m = graspkit::make_label_maps(gs, vec<S>({0.5}), w, h, mask, opt);
  const auto cw = graspkit::class_weights(m.classes[0]);
  const double sigma = graspkit::kDefaultLabelSigma;
  int pos = 0, neg = 0;
  for (int u = 6; u <= 34; ++u) {
    const double x = (u - 20) / 14.5;
    (0.5 * std::exp(-x * x / (2 * sigma * sigma)) >= 0.25 ? pos : neg)++;
  }
  EXPECT_EQ(cw.counts[0], neg);
  EXPECT_EQ(cw.counts[1], pos);
  EXPECT_EQ(cw.counts[2], w * h - 300);
  EXPECT_EQ(cw.counts[3], 300 - pos - neg);
  const double total = static_cast<double>(neg + pos + w * h - 300);
  EXPECT_DOUBLE_EQ(cw.weights[0], total / neg);
  EXPECT_DOUBLE_EQ(cw.weights[1], total / pos);
  EXPECT_DOUBLE_EQ(cw.weights[2], total / (w * h - 300));
  EXPECT_EQ(cw.weights[3], 0.0);
  // A grasp in the background: its pixels are background, never labelled.
  std::vector<ImageGrasp<S>> off = {grasp<S>(20, 3, 0, 20)};
  const auto mo = graspkit::make_label_maps(off, vec<S>({0.5}), w, h, mask, opt);
  for (int u = 0; u < w; ++u) {
    EXPECT_EQ(cls(mo.classes[0], 3, u), 2);
    EXPECT_EQ(mo.values[0](3, u), S(0));
  }
}

TYPED_TEST(LabelsTyped, NoGraspsGivesIgnoreAndBackgroundOnly) {
  using S = TypeParam;
  const int w = 20, h = 10;
  ImageX<std::uint8_t> mask = ImageX<std::uint8_t>::Zero(h, w);
  mask.block(2, 2, 5, 5).setConstant(255);
  const auto m = graspkit::make_label_maps(std::vector<ImageGrasp<S>>{}, VectorX<S>(0), w, h, mask);
  EXPECT_FALSE(m.threshold.has_value());
  EXPECT_TRUE(m.bins.empty());
  const auto cw = graspkit::class_weights(m.classes);
  EXPECT_EQ(cw.counts[0] + cw.counts[1], 0);
  EXPECT_EQ(cw.counts[2] + cw.counts[3], 16 * w * h);
  // Bins 0 and 8 are exact pixel permutations of the mask.
  EXPECT_EQ(graspkit::class_weights(m.classes[0]).counts[3], 25);
  EXPECT_EQ(graspkit::class_weights(m.classes[8]).counts[3], 25);
  EXPECT_EQ(cw.weights[0], 0.0);
  EXPECT_EQ(cw.weights[1], 0.0);
  EXPECT_DOUBLE_EQ(cw.weights[2], 1.0);
}

TYPED_TEST(LabelsTyped, FromContactsAndContactsRoundTrip) {
  using S = TypeParam;
  const Eigen::Matrix<S, 2, 1> p1(S(3), S(4)), p2(S(9), S(12));
  const auto g = ImageGrasp<S>::from_contacts(p1, p2);
  EXPECT_NEAR(static_cast<double>(g.width), 10.0, 1e-6);
  EXPECT_NEAR(static_cast<double>(g.center.x()), 6.0, 1e-6);
  EXPECT_NEAR(static_cast<double>(g.center.y()), 8.0, 1e-6);
  EXPECT_NEAR(static_cast<double>(g.angle), std::atan2(8.0, 6.0), 1e-6);
  EXPECT_NEAR(static_cast<double>((g.contact(0) - p1).norm()), 0.0, 1e-5);
  EXPECT_NEAR(static_cast<double>((g.contact(1) - p2).norm()), 0.0, 1e-5);
}

}  // namespace
