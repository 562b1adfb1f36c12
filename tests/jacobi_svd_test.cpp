// One-sided Jacobi singular values and vectors (geometry/detail/hull_linalg.hpp) and the grasp
// matrix metrics built on it, against Eigen's JacobiSVD (test-only oracle) on random, graded,
// rank-deficient and extreme-scale matrices.

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "graspkit/geometry/detail/hull_linalg.hpp"
#include "graspkit/quality/grasp_matrix_metrics.hpp"

namespace graspkit {
namespace test {
namespace {

/// A d x d matrix U·diag(sigma)·Vᵀ with random orthogonal U, V (QR of Gaussian matrices).
template <typename T>
Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic> with_singular_values(
    const std::vector<double>& sigma, std::mt19937& rng) {
  const int d = static_cast<int>(sigma.size());
  std::normal_distribution<double> nd;
  Eigen::MatrixXd a(d, d), b(d, d);
  for (int i = 0; i < d * d; ++i) {
    a.data()[i] = nd(rng);
    b.data()[i] = nd(rng);
  }
  const Eigen::MatrixXd u = Eigen::HouseholderQR<Eigen::MatrixXd>(a).householderQ();
  const Eigen::MatrixXd v = Eigen::HouseholderQR<Eigen::MatrixXd>(b).householderQ();
  Eigen::VectorXd s(d);
  for (int i = 0; i < d; ++i) s(i) = sigma[static_cast<std::size_t>(i)];
  return (u * s.asDiagonal() * v.transpose()).cast<T>();
}

template <typename T>
void check_matrix(const Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>& m, double rel,
                  const std::string& what) {
  const int d = static_cast<int>(m.rows());
  T sv[detail::kHullMaxDim];
  detail::singular_values(m.data(), d, sv);
  std::vector<T> ours(sv, sv + d);
  std::sort(ours.rbegin(), ours.rend());
  const Eigen::JacobiSVD<Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>> svd(m,
                                                                               Eigen::ComputeFullV);
  const T smax = svd.singularValues()(0);
  for (int i = 0; i < d; ++i)
    EXPECT_NEAR(static_cast<double>(ours[static_cast<std::size_t>(i)]),
                static_cast<double>(svd.singularValues()(i)), rel * static_cast<double>(smax))
        << what << " sigma_" << i;
  // the smallest right singular vector: unit, and ‖m v‖ = σ_min (any vector of a multiple
  // singular value qualifies, so the test is on the residual, not on v itself)
  T v[detail::kHullMaxDim];
  detail::smallest_right_singular_vector(m.data(), d, v);
  const Eigen::Map<const Eigen::Matrix<T, Eigen::Dynamic, 1>> vm(v, d);
  EXPECT_NEAR(static_cast<double>(vm.norm()), 1.0, 1e-12) << what;
  EXPECT_NEAR(static_cast<double>((m * vm).norm()),
              static_cast<double>(svd.singularValues()(d - 1)), rel * static_cast<double>(smax))
      << what << ": residual of the smallest singular vector";
  // with a clear gap below σ_{d-2}, v is Eigen's vector up to sign
  if (d >= 2 && svd.singularValues()(d - 1) < 1e-3 * svd.singularValues()(d - 2)) {
    const auto ve = svd.matrixV().col(d - 1);
    EXPECT_NEAR(std::abs(static_cast<double>(vm.dot(ve))), 1.0, 1e-9) << what;
  }
}

TEST(JacobiSvd, MatchesEigenOnRandomGradedAndSingularMatrices) {
  std::mt19937 rng{71};
  std::uniform_real_distribution<double> u(0.1, 10);
  for (int d = 1; d <= detail::kHullMaxDim; ++d) {
    for (int trial = 0; trial < 20; ++trial) {
      std::vector<double> sigma(static_cast<std::size_t>(d));
      for (double& s : sigma) s = u(rng);
      const std::string w = "d=" + std::to_string(d) + " trial " + std::to_string(trial);
      check_matrix<double>(with_singular_values<double>(sigma, rng), 1e-13, w);
      check_matrix<long double>(with_singular_values<long double>(sigma, rng), 1e-13, w + " LD");
      // graded: σ_min = 1e-12 σ_max (a near-flat point set's fit)
      sigma[0] = 1e-12;
      check_matrix<double>(with_singular_values<double>(sigma, rng), 1e-13, w + " graded");
      // exactly rank-deficient: a zero column
      Eigen::MatrixXd m = with_singular_values<double>(sigma, rng);
      m.col(trial % d).setZero();
      check_matrix<double>(m, 1e-13, w + " singular");
    }
  }
  // the zero and the identity matrix
  check_matrix<double>(Eigen::MatrixXd::Zero(4, 4), 1e-15, "zero");
  check_matrix<double>(Eigen::MatrixXd::Identity(6, 6), 1e-15, "identity");
}

TEST(JacobiSvd, GraspMatrixMetricsMatchEigen) {
  std::mt19937 rng{72};
  std::normal_distribution<double> nd;
  for (const int rows : {3, 6, 8})
    for (const int cols : {1, 3, 6, 12, 40}) {
      Eigen::MatrixXd g(rows, cols);
      for (int i = 0; i < g.size(); ++i) g.data()[i] = nd(rng);
      if (cols > 2) g.col(2) = g.col(0) + g.col(1);  // a dependent column
      const Eigen::VectorXd ours = grasp_singular_values(g);
      const Eigen::JacobiSVD<Eigen::MatrixXd> svd(g);
      ASSERT_EQ(ours.size(), rows);
      const int k = std::min(rows, cols);
      for (int i = 0; i < rows; ++i) {
        const double ref = i < k ? svd.singularValues()(i) : 0.0;
        EXPECT_NEAR(ours(i), ref, 1e-13 * svd.singularValues()(0)) << rows << "x" << cols;
      }
      for (int i = k; i < rows; ++i) EXPECT_EQ(ours(i), 0.0) << "padding";
      for (int i = 1; i < rows; ++i) EXPECT_GE(ours(i - 1), ours(i)) << "decreasing";
      // the same at extreme scales: homogeneous (no overflow in the squared norms)
      for (const double s : {1e-300, 1e300}) {
        const Eigen::VectorXd scaled = grasp_singular_values(Eigen::MatrixXd(g * s));
        for (int i = 0; i < rows; ++i)
          EXPECT_NEAR(scaled(i) / s, ours(i), 1e-12 * ours(0)) << "scale " << s;
      }
      const Eigen::MatrixXf gf = g.cast<float>();
      EXPECT_NEAR(grasp_sigma_min(gf), static_cast<float>(ours(rows - 1)), 1e-5f * ours(0));
    }
}

}  // namespace
}  // namespace test
}  // namespace graspkit
