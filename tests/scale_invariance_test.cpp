// Scale invariance of the hull, origin-query, min-norm-point and quality APIs under powers of two
// (docs/quickhull.md, "Scale"): the result for 2^k·P is the result for P with every length
// scaled by 2^k, bit for bit, for every k whose 2^k·P is exactly representable. Inputs far
// from unit magnitude (|x| ≥ 2^60 or < 2^-60) are normalised internally; before that, points
// of magnitude ~1e180 or ~1e-180 came out rank 0 (squared norms overflowed or underflowed), and
// 4-D–6-D hulls of magnitude ~1e45 lost the exact construction.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "graspkit/geometry/origin_query.hpp"
#include "graspkit/geometry/quickhull.hpp"
#include "graspkit/quality/batch.hpp"
#include "graspkit/quality/ferrari_canny.hpp"
#include "graspkit/quality/force_closure.hpp"
#include "graspkit/quality/min_norm_point.hpp"
#include "graspkit/quality/quality_workspace.hpp"
#include "graspkit/quality/two_contact.hpp"
#include "support/point_sets.hpp"

namespace graspkit {
namespace test {
namespace {

constexpr int kDoubleExponents[] = {-1000, -700, -300, -61, -60, -1, 1, 59, 60, 300, 700, 1000};
constexpr int kFloatExponents[] = {-100, -70, -61, -60, 60, 61, 90};
constexpr int kQualityExponents[] = {-1000, -300, -61, 60, 300, 1000};

/// 2^k · p, or false when that is not exact (a result subnormal, zero or infinite).
template <typename Scalar, int Rows>
bool exact_scaled(const Eigen::Matrix<Scalar, Rows, Eigen::Dynamic>& p, int k,
                  Eigen::Matrix<Scalar, Rows, Eigen::Dynamic>* out) {
  *out = p;
  for (Eigen::Index i = 0; i < p.size(); ++i) {
    const Scalar s = std::ldexp(p.data()[i], k);
    if (std::ldexp(s, -k) != p.data()[i] || !std::isfinite(s)) return false;
    out->data()[i] = s;
  }
  return true;
}

/// Calls check(k, q, label) with q = 2^k·p for each exponent k of ks whose scaling is exact, and
/// expects all but at most two of them to be exact (so that the property is really exercised).
template <typename Scalar, int Rows, std::size_t K, typename Check>
void for_each_exact_scaling(const Eigen::Matrix<Scalar, Rows, Eigen::Dynamic>& p,
                            const int (&ks)[K], const std::string& what, Check&& check) {
  int tested = 0;
  for (const int k : ks) {
    Eigen::Matrix<Scalar, Rows, Eigen::Dynamic> q;
    if (!exact_scaled(p, k, &q)) continue;
    ++tested;
    check(k, q, what + " at 2^" + std::to_string(k));
  }
  EXPECT_GE(tested, static_cast<int>(K) - 2) << what << ": too few exact scalings";
}

/// a scaled by 2^k, compared bit for bit (skipped where the scaled value is not a normal number:
/// then the true value is not representable, and b holds its rounding).
template <typename Scalar>
void expect_scaled_value(Scalar a, Scalar b, int k, const std::string& what) {
  const Scalar s = std::ldexp(a, k);
  if (s == 0 || std::isnormal(s) || std::isinf(a)) {
    EXPECT_EQ(b, s) << what << " (reference " << a << ")";
  }
}

/// Hull b (of 2^k·P) against hull a (of P): same structure and normals, lengths scaled.
template <typename Scalar, int Dim>
void expect_scaled_hull(const ConvexHull<Scalar, Dim>& a, const ConvexHull<Scalar, Dim>& b, int k,
                        const std::string& what) {
  ASSERT_EQ(a.status(), b.status()) << what;
  EXPECT_EQ(a.affine_rank(), b.affine_rank()) << what;
  EXPECT_EQ(a.num_simplices(), b.num_simplices()) << what;
  EXPECT_EQ(a.vertices(), b.vertices()) << what;
  EXPECT_EQ(a.facet_vertices(), b.facet_vertices()) << what;
  EXPECT_EQ(a.facet_neighbors(), b.facet_neighbors()) << what;
  ASSERT_EQ(a.num_facets(), b.num_facets()) << what;
  EXPECT_TRUE(a.normals() == b.normals()) << what << ": normals differ";
  EXPECT_TRUE(a.affine_basis() == b.affine_basis()) << what << ": affine basis differs";
  int wrong = 0;
  for (int f = 0; f < a.num_facets(); ++f)
    wrong += b.offsets()(f) == std::ldexp(a.offsets()(f), k) ? 0 : 1;
  EXPECT_EQ(wrong, 0) << what << ": offsets not scaled by 2^" << k;
  for (Eigen::Index i = 0; i < a.affine_origin().size(); ++i)
    expect_scaled_value(a.affine_origin()(i), b.affine_origin()(i), k, what + ": origin");
  expect_scaled_value(a.tolerance(), b.tolerance(), k, what + ": tolerance");
  const Scalar vol = std::ldexp(a.volume(), k * a.dimension());
  if (std::isnormal(vol)) {
    EXPECT_EQ(b.volume(), vol) << what << ": volume";
  } else if (std::isinf(vol)) {
    EXPECT_TRUE(std::isinf(b.volume())) << what << ": volume overflows";
  }
  ASSERT_EQ(a.subspace_hull() == nullptr, b.subspace_hull() == nullptr) << what;
  if (a.subspace_hull())
    expect_scaled_hull(*a.subspace_hull(), *b.subspace_hull(), k, what + " sub");
}

/// quickhull<Scalar, Dim> of P and of 2^k·P for every exponent k (exact ones only), compared.
template <typename Scalar, int Dim, std::size_t K>
void check_hull_scales(const Eigen::Matrix<Scalar, Dim, Eigen::Dynamic>& p, const int (&ks)[K],
                       const std::string& what) {
  const ConvexHull<Scalar, Dim> ref = quickhull<Scalar, Dim>(p);
  QuickhullWorkspace<Scalar, Dim> ws;  // the workspace path too (alternating scales)
  for_each_exact_scaling(p, ks, what, [&](int k, const auto& q, const std::string& w) {
    expect_scaled_hull(ref, quickhull<Scalar, Dim>(q), k, w);
    expect_scaled_hull(ref, ws.compute(q), k, w + " (workspace)");
    expect_scaled_hull(ref, ws.compute(p), 0, w + " (workspace, unscaled again)");
  });
}

TEST(ScaleInvariance, HullsOfGraspSets) {
  std::mt19937 rng{4242};
  for (int i = 0; i < 6; ++i) {
    const TestGrasp g = random_grasp(rng);
    check_hull_scales<double, 6>(g.wrenches, kDoubleExponents, g.description);
  }
  // rank 5: the subspace hull (its origin, offsets and volume) scales too
  check_hull_scales<double, 6>(two_hard_finger_rank5(), kDoubleExponents, "2 hard fingers");
}

TEST(ScaleInvariance, HullsOfNoisySurfaces) {
  // noise at the tolerance scale: the 4-D and 5-D sets take the exact construction, which
  // before normalisation was not allowed beyond |x| = 1e40
  std::mt19937 rng{3};
  const Eigen::MatrixXd p4 = near_coplanar_points(4, 200, rng, 1e-13);
  check_hull_scales<double, 4>(Eigen::Matrix4Xd(p4), kDoubleExponents, "noisy 4-D");
  const Eigen::MatrixXd p5 = near_coplanar_points(5, 120, rng, 1e-13);
  check_hull_scales<double, Eigen::Dynamic>(p5, kDoubleExponents, "noisy 5-D");
  check_hull_scales<double, 3>(noisy_cube_surface_points(1500, 1e-13, rng), kDoubleExponents,
                               "noisy 3-D cube surface");
  check_hull_scales<double, 3>(Eigen::Matrix3Xd(sphere_points(3, 800, rng)), kDoubleExponents,
                               "3-D sphere");
  check_hull_scales<double, 2>(Eigen::Matrix2Xd(ball_points(2, 300, rng)), kDoubleExponents,
                               "2-D disc");
  const Eigen::MatrixXd line = ball_points(1, 20, rng);
  check_hull_scales<double, Eigen::Dynamic>(line, kDoubleExponents, "1-D");
}

TEST(ScaleInvariance, UserAbsoluteTolerance) {
  // A coarse absolute tolerance (it merges more) scales with the points.
  std::mt19937 rng{4250};
  const TestGrasp g = random_grasp(rng);
  QuickhullOptions<double> o;
  o.absolute_tolerance = 1e-6;
  const ConvexHull<double, 6> ref = quickhull<double, 6>(g.wrenches, o);
  ASSERT_EQ(ref.tolerance(), 1e-6);
  OriginQueryOptions<double> oq;
  oq.absolute_tolerance = 1e-6;
  const auto qref = origin_query<double, 6>(g.wrenches, oq);
  for (const int k : {-700, -100, 100, 700}) {
    Matrix6X<double> q;
    ASSERT_TRUE(exact_scaled(g.wrenches, k, &q));
    QuickhullOptions<double> ok = o;
    ok.absolute_tolerance = std::ldexp(o.absolute_tolerance, k);
    expect_scaled_hull(ref, quickhull<double, 6>(q, ok), k, "2^" + std::to_string(k));
    OriginQueryOptions<double> oqk = oq;
    oqk.absolute_tolerance = std::ldexp(oq.absolute_tolerance, k);
    const auto r = origin_query<double, 6>(q, oqk);
    EXPECT_EQ(r.status, qref.status) << k;
    expect_scaled_value(qref.margin_upper, r.margin_upper, k, "margin_upper");
    expect_scaled_value(qref.tolerance, r.tolerance, k, "query tolerance");
  }
}

TEST(ScaleInvariance, FloatHulls) {
  std::mt19937 rng{4243};
  for (int i = 0; i < 3; ++i) {
    const TestGrasp g = random_grasp(rng);
    check_hull_scales<float, 6>(Eigen::Matrix<float, 6, Eigen::Dynamic>(g.wrenches.cast<float>()),
                                kFloatExponents, g.description + " (float)");
  }
  const Eigen::Matrix3Xf s = sphere_points(3, 500, rng).cast<float>();
  check_hull_scales<float, 3>(s, kFloatExponents, "3-D sphere (float)");
}

template <typename Scalar>
void expect_scaled_result(const FerrariCannyResult<Scalar>& a, const FerrariCannyResult<Scalar>& b,
                          int k, const std::string& what) {
  EXPECT_EQ(a.status, b.status) << what;
  EXPECT_EQ(a.force_closure, b.force_closure) << what;
  EXPECT_EQ(a.num_facets, b.num_facets) << what;
  EXPECT_EQ(a.affine_rank, b.affine_rank) << what;
  EXPECT_EQ(a.algorithm, b.algorithm) << what;
  expect_scaled_value(a.epsilon, b.epsilon, k, what + ": epsilon");
  expect_scaled_value(a.signed_margin, b.signed_margin, k, what + ": signed_margin");
  expect_scaled_value(a.distance_outside, b.distance_outside, k, what + ": distance_outside");
  expect_scaled_value(a.tolerance, b.tolerance, k, what + ": tolerance");
}

/// The quality APIs on W and 2^k·W.
template <typename Scalar, std::size_t K>
void check_quality_scales(const Matrix6X<Scalar>& W, const int (&ks)[K], const std::string& what) {
  QualityWorkspace<6> qws;
  for (const QualityAlgorithm alg : {QualityAlgorithm::kAuto, QualityAlgorithm::kFullHull}) {
    // (full hulls of the larger sets take ~100 ms each; the hull tests above cover them)
    if (alg == QualityAlgorithm::kFullHull && W.cols() > 48) continue;
    QualityOptions<Scalar> o;
    o.algorithm = alg;
    const FerrariCannyResult<Scalar> ref = ferrari_canny(W, o);
    const bool fc = is_force_closure(W, o);
    const std::string label = what + (alg == QualityAlgorithm::kAuto ? " (auto)" : " (full hull)");
    for_each_exact_scaling(W, ks, label, [&](int k, const auto& q, const std::string& w) {
      expect_scaled_result(ref, ferrari_canny(q, o), k, w);
      expect_scaled_result(ref, qws.ferrari_canny(q, o), k, w + " (workspace)");
      EXPECT_EQ(is_force_closure(q, o), fc) << w;
      EXPECT_EQ(qws.is_force_closure(q, o), fc) << w << " (workspace)";
    });
  }
}

TEST(ScaleInvariance, FerrariCannyAndForceClosure) {
  std::mt19937 rng{4244};
  for (int i = 0; i < 10; ++i) {
    const TestGrasp g = random_grasp(rng);
    check_quality_scales<double>(g.wrenches, kDoubleExponents, g.description);
  }
  check_quality_scales<double>(two_hard_finger_rank5(), kDoubleExponents, "2 hard fingers");
  check_quality_scales<double>(dexnet_two_soft_fingers(), kDoubleExponents, "Dex-Net box");
  check_quality_scales<double>(Matrix6X<double>(two_hard_finger_rank5().leftCols(5)),
                               kDoubleExponents, "too few wrenches");
  for (int i = 0; i < 2; ++i) {
    const TestGrasp g = random_grasp(rng);
    check_quality_scales<float>(g.wrenches.cast<float>(), kFloatExponents,
                                g.description + " (float)");
  }
}

TEST(ScaleInvariance, BatchMatchesSingleAtExtremeScales) {
  std::mt19937 rng{4245};
  std::vector<Matrix6X<double>> sets;
  for (int i = 0; i < 6; ++i) {
    Matrix6X<double> q;
    ASSERT_TRUE(exact_scaled(random_grasp(rng).wrenches, i % 2 ? 900 : -900, &q));
    sets.push_back(q);
  }
  BatchOptions b;
  b.num_threads = 2;
  const auto out = ferrari_canny_batch(sets, QualityOptions<double>{}, b);
  for (std::size_t i = 0; i < sets.size(); ++i)
    expect_scaled_result(ferrari_canny(sets[i]), out[i], 0, "grasp " + std::to_string(i));
}

TEST(ScaleInvariance, OriginQuery) {
  std::mt19937 rng{4246};
  for (int i = 0; i < 8; ++i) {
    const TestGrasp g = random_grasp(rng);
    OriginQueryOptions<double> o;
    o.early_exit = i % 2 == 1;
    o.threshold = 1e-3;
    const auto ref = origin_query<double, 6>(g.wrenches, o);
    for_each_exact_scaling(
        g.wrenches, kDoubleExponents, g.description,
        [&](int k, const auto& q, const std::string& w) {
          OriginQueryOptions<double> oq = o;
          oq.threshold = std::ldexp(o.threshold, k);
          const auto r = origin_query<double, 6>(q, oq);
          EXPECT_EQ(r.status, ref.status) << w;
          EXPECT_EQ(r.stop, ref.stop) << w;
          EXPECT_EQ(r.exact, ref.exact) << w;
          EXPECT_EQ(r.early_exit, ref.early_exit) << w;
          EXPECT_EQ(r.affine_rank, ref.affine_rank) << w;
          EXPECT_EQ(r.iterations, ref.iterations) << w;
          EXPECT_TRUE(r.normal == ref.normal) << w;
          expect_scaled_value(ref.margin_lower, r.margin_lower, k, w + ": margin_lower");
          expect_scaled_value(ref.margin_upper, r.margin_upper, k, w + ": margin_upper");
          expect_scaled_value(ref.tolerance, r.tolerance, k, w + ": tolerance");
        });
  }
}

template <typename Scalar, int Dim, std::size_t K>
void check_min_norm_scales(const Eigen::Matrix<Scalar, Dim, Eigen::Dynamic>& p, const int (&ks)[K],
                           const std::string& what) {
  const auto ref = min_norm_point(p);
  for_each_exact_scaling(p, ks, what, [&](int k, const auto& q, const std::string& w) {
    const auto r = min_norm_point(q);
    EXPECT_EQ(r.support, ref.support) << w;
    EXPECT_EQ(r.weights, ref.weights) << w;
    EXPECT_EQ(r.iterations, ref.iterations) << w;
    EXPECT_EQ(r.converged, ref.converged) << w;
    expect_scaled_value(ref.distance, r.distance, k, w + ": distance");
    for (Eigen::Index i = 0; i < p.rows(); ++i)
      expect_scaled_value(ref.point(i), r.point(i), k, w + ": point");
  });
}

TEST(ScaleInvariance, MinNormPoint) {
  std::mt19937 rng{4248};
  for (int i = 0; i < 4; ++i) {
    const TestGrasp g = random_grasp(rng);
    check_min_norm_scales<double, 6>(g.wrenches, kDoubleExponents, g.description);
    // the same set shifted off the origin: a nonzero nearest point
    const Matrix6X<double> shifted =
        g.wrenches.colwise() + Eigen::Matrix<double, 6, 1>::Constant(2);
    check_min_norm_scales<double, 6>(shifted, kDoubleExponents, g.description + " shifted");
    check_min_norm_scales<float, Eigen::Dynamic>(Eigen::MatrixXf(shifted.cast<float>()),
                                                 kFloatExponents, g.description + " (float)");
  }
}

TEST(ScaleInvariance, TwoContactForceClosure) {
  // Nguyen's test is homogeneous in the positions (together) and in each normal: scaling them
  // by independent powers of two keeps every verdict, also next to the cone boundary.
  std::mt19937 rng{4249};
  std::normal_distribution<double> nd;
  std::uniform_real_distribution<double> mu(0.05, 1.5);
  const int ks[] = {-1000, -300, -61, 0, 61, 300, 1000};
  int closures = 0, cases = 0;
  for (int i = 0; i < 300; ++i) {
    const Eigen::Vector3d p1(nd(rng), nd(rng), nd(rng));
    const Eigen::Vector3d p2(nd(rng), nd(rng), nd(rng));
    // inward normals near the contact axis (about half the cases force closure)
    const Eigen::Vector3d axis = (p2 - p1).normalized();
    const Eigen::Vector3d n1 = axis + 0.6 * Eigen::Vector3d(nd(rng), nd(rng), nd(rng));
    const Eigen::Vector3d n2 = -axis + 0.6 * Eigen::Vector3d(nd(rng), nd(rng), nd(rng));
    const double m = mu(rng);
    const bool ref = two_contact_force_closure(p1, n1, p2, n2, m);
    closures += ref ? 1 : 0;
    for (const int kp : ks)
      for (const int kn : {-1000, 0, 1000}) {
        const Eigen::Vector3d q1 = p1.unaryExpr([&](double x) { return std::ldexp(x, kp); });
        const Eigen::Vector3d q2 = p2.unaryExpr([&](double x) { return std::ldexp(x, kp); });
        const Eigen::Vector3d u1 = n1.unaryExpr([&](double x) { return std::ldexp(x, kn); });
        const Eigen::Vector3d u2 = n2.unaryExpr([&](double x) { return std::ldexp(x, -kn); });
        ++cases;
        EXPECT_EQ(two_contact_force_closure(q1, u1, q2, u2, m), ref)
            << "case " << i << " positions 2^" << kp << " normals 2^" << kn;
      }
  }
  EXPECT_GT(closures, 50);
  EXPECT_LT(closures, 250);
  // contacts 2e300 apart are not coincident, normals of size 1e-300 are not zero
  const Eigen::Vector3d far(1e300, 0, 0), tiny(-1e-300, 0, 0);
  EXPECT_TRUE(two_contact_force_closure(far, Eigen::Vector3d(-1e-300, 0, 0), Eigen::Vector3d(-far),
                                        Eigen::Vector3d(1e-300, 0, 0), 0.5));
  EXPECT_TRUE(two_contact_force_closure(Eigen::Vector3d(1e-300, 0, 0), tiny,
                                        Eigen::Vector3d(-1e-300, 0, 0), Eigen::Vector3d(-tiny),
                                        0.5));
  // the coincidence message reports the distance in the caller's units
  try {
    (void)two_contact_force_closure(far, tiny, far, Eigen::Vector3d(-tiny), 0.5);
    ADD_FAILURE() << "coincident contacts accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("contacts coincide"), std::string::npos) << e.what();
  }
}

TEST(ScaleInvariance, DecimalExtremeScales) {
  // Not powers of two (so not bit-exact): W·1e±300 was rank 0 before the normalisation.
  std::mt19937 rng{4247};
  const TestGrasp g = random_grasp(rng);
  const FerrariCannyResult<double> ref = ferrari_canny(g.wrenches);
  const ConvexHull<double, 6> href = quickhull<double, 6>(g.wrenches);
  for (const double s : {1e-300, 1e-200, 1e200, 1e300}) {
    const Matrix6X<double> q = g.wrenches * s;
    const FerrariCannyResult<double> r = ferrari_canny(q);
    EXPECT_EQ(r.status, ref.status) << s;
    EXPECT_EQ(r.affine_rank, 6) << s;
    EXPECT_NEAR(r.signed_margin / s, ref.signed_margin, 1e-9 * std::abs(ref.signed_margin)) << s;
    const ConvexHull<double, 6> h = quickhull<double, 6>(q);
    ASSERT_EQ(h.status(), HullStatus::kOk) << s;
    EXPECT_NEAR(h.min_offset() / s, href.min_offset(), 1e-9 * std::abs(href.min_offset())) << s;
    EXPECT_NEAR(h.tolerance() / s, href.tolerance(), 1e-9 * href.tolerance()) << s;
  }
}

}  // namespace
}  // namespace test
}  // namespace graspkit
