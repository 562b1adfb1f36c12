#pragma once

/// @file
/// GoogleTest comparison of Eigen matrices: `EXPECT_TRUE(graspkit::test::matrices_near(a, b,
/// tol))`. On failure the message shows both matrices, their difference and the worst entry.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <sstream>
#include <string>

namespace graspkit {
namespace test {

/// How matrices_near() measures the difference of two entries.
enum class Tolerance {
  kAbsolute,  ///< |a − b| ≤ tol
  kRelative   ///< |a − b| ≤ tol · max(1, |a|, |b|)
};

/// Entry-wise comparison of two Eigen expressions of the same shape (any scalar types).
/// NaN entries compare equal only to NaN (at the same position); ±Inf only to the same ±Inf.
/// @return success, or a failure listing `a`, `b`, `a − b` and the worst (row, col).
template <typename DA, typename DB>
[[nodiscard]] ::testing::AssertionResult matrices_near(const Eigen::MatrixBase<DA>& a,
                                                       const Eigen::MatrixBase<DB>& b, double tol,
                                                       Tolerance mode = Tolerance::kAbsolute) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) {
    return ::testing::AssertionFailure() << "shape mismatch: " << a.rows() << "x" << a.cols()
                                         << " vs " << b.rows() << "x" << b.cols();
  }
  double worst = 0;
  Eigen::Index wi = -1;
  Eigen::Index wj = -1;
  bool bad = false;
  Eigen::MatrixXd diff(a.rows(), a.cols());
  for (Eigen::Index j = 0; j < a.cols(); ++j) {
    for (Eigen::Index i = 0; i < a.rows(); ++i) {
      const double x = static_cast<double>(a(i, j));
      const double y = static_cast<double>(b(i, j));
      diff(i, j) = x - y;
      double excess = 0;
      if (std::isnan(x) || std::isnan(y)) {
        excess = (std::isnan(x) && std::isnan(y)) ? 0.0 : HUGE_VAL;
      } else if (std::isinf(x) || std::isinf(y)) {
        excess = (x == y) ? 0.0 : HUGE_VAL;
      } else {
        const double scale = mode == Tolerance::kRelative
                                 ? std::fmax(1.0, std::fmax(std::fabs(x), std::fabs(y)))
                                 : 1.0;
        excess = std::fabs(x - y) / scale;
      }
      if (excess > tol) bad = true;
      if (wi < 0 || excess > worst) {
        worst = excess;
        wi = i;
        wj = j;
      }
    }
  }
  if (!bad) return ::testing::AssertionSuccess();
  const Eigen::IOFormat fmt(Eigen::FullPrecision, 0, ", ", "\n", "  [", "]");
  std::ostringstream os;
  os.precision(17);
  os << "matrices differ by more than " << tol
     << (mode == Tolerance::kRelative ? " (relative)" : " (absolute)") << "\nworst entry (" << wi
     << ", " << wj << "): " << static_cast<double>(a(wi, wj)) << " vs "
     << static_cast<double>(b(wi, wj)) << " (error " << worst << ")\na =\n"
     << a.template cast<double>().format(fmt) << "\nb =\n"
     << b.template cast<double>().format(fmt) << "\na - b =\n"
     << diff.format(fmt);
  return ::testing::AssertionFailure() << os.str();
}

}  // namespace test
}  // namespace graspkit
