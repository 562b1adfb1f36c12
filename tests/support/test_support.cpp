// Non-template test helpers, compiled once into the graspkit_test_support library (see
// tests/CMakeLists.txt) instead of in every test that includes their headers. The heavy class
// templates come from graspkit_test_instances, as in the tests themselves.

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "support/extern_templates.hpp"
#include "support/hull_checker.hpp"
#include "support/quickhull_diff.hpp"

namespace graspkit {
namespace test {
namespace detail {

std::string format_set(const std::vector<int>& s) {
  std::ostringstream os;
  os << "{";
  for (std::size_t i = 0; i < s.size(); ++i) os << (i ? " " : "") << s[i];
  os << "}";
  return os.str();
}

/// Singular values of the centred columns of `y` (k × m), descending.
Eigen::VectorXd centred_singular_values(const Eigen::MatrixXd& y) {
  if (y.cols() < 2) return Eigen::VectorXd::Zero(0);
  const Eigen::MatrixXd d = y.rightCols(y.cols() - 1).colwise() - y.col(0);
  return Eigen::JacobiSVD<Eigen::MatrixXd>(d).singularValues();
}

bool is_subset(const std::vector<int>& small, const std::vector<int>& big) {
  return std::includes(big.begin(), big.end(), small.begin(), small.end());
}

long long binomial(long long n, long long k) {
  if (k < 0 || k > n) return 0;
  long long r = 1;
  for (long long i = 1; i <= k; ++i) {
    r = r * (n - k + i) / i;
    if (r > (1LL << 50)) return r;
  }
  return r;
}

/// Ridges of conv(y) for points y (k × m) in R^k, k ≥ 1: sets of column indices lying on a
/// supporting (k−1)-plane that is spanned by k affinely independent columns.
std::set<std::vector<int>> enumerate_ridges(const Eigen::MatrixXd& y, double tol) {
  std::set<std::vector<int>> ridges;
  const int k = static_cast<int>(y.rows());
  const int m = static_cast<int>(y.cols());
  std::vector<int> idx(static_cast<std::size_t>(k));
  for (int i = 0; i < k; ++i) idx[static_cast<std::size_t>(i)] = i;
  if (k > m) return ridges;
  while (true) {
    Eigen::VectorXd normal(k);
    bool independent = true;
    if (k == 1) {
      normal(0) = 1;
    } else {
      Eigen::MatrixXd d(k, k - 1);
      for (int i = 1; i < k; ++i) d.col(i - 1) = y.col(idx[i]) - y.col(idx[0]);
      Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(d);
      independent = std::fabs(qr.matrixR()(k - 2, k - 2)) > tol;
      normal = qr.householderQ() * Eigen::VectorXd::Unit(k, k - 1);
    }
    if (independent) {
      const double c = normal.dot(y.col(idx[0]));
      const Eigen::VectorXd s = (normal.transpose() * y).transpose().array() - c;
      if (s.maxCoeff() <= tol || s.minCoeff() >= -tol) {
        std::vector<int> on;
        for (int i = 0; i < m; ++i) {
          if (std::fabs(s(i)) <= tol) on.push_back(i);
        }
        ridges.insert(on);
      }
    }
    // next combination
    int i = k - 1;
    while (i >= 0 && idx[static_cast<std::size_t>(i)] == m - k + i) --i;
    if (i < 0) break;
    ++idx[static_cast<std::size_t>(i)];
    for (int j = i + 1; j < k; ++j)
      idx[static_cast<std::size_t>(j)] = idx[static_cast<std::size_t>(j - 1)] + 1;
  }
  return ridges;
}

}  // namespace detail

void random_grasps_vs_qhull(unsigned seed, int begin, int end) {
  std::mt19937 rng{seed};
  for (int i = 0; i < end; ++i) {
    const TestGrasp g = random_grasp(rng);
    if (i < begin || !run_case(i)) continue;
    expect_grasp_matches_qhull<double>(g.wrenches, g.description + " #" + std::to_string(i), {});
  }
}

}  // namespace test
}  // namespace graspkit
