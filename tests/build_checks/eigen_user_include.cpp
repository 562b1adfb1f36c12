// Build check: the public API compiles without a warning (-Wall -Wextra -Werror -O2) when
// Eigen is a plain user include (`-I`, as `pkg-config --cflags eigen3` gives) instead of a
// system include (`-isystem`, as CMake's Eigen3::Eigen gives). GCC 12 reports
// -Wmaybe-uninitialized false positives inside Eigen's dynamic-size SVD and triangular
// products at -O2, so graspkit's own code avoids instantiating them (one-sided Jacobi in
// geometry/detail/hull_linalg.hpp and quality/grasp_matrix_metrics.hpp). The run checks that
// the calls also return sane values.

#include <cstdio>
#include <vector>

#include "graspkit/graspkit.hpp"

int main() {
  using namespace graspkit;
  int bad = 0;
  const auto expect = [&bad](bool ok, const char* what) {
    if (!ok) {
      std::fprintf(stderr, "eigen_user_include: %s failed\n", what);
      ++bad;
    }
  };
  Matrix6X<double> W = Matrix6X<double>::Random(6, 30);
  const Eigen::MatrixXd Wd = W;
  const Matrix6X<float> Wf = W.cast<float>();
  expect(ferrari_canny(W).affine_rank == 6, "ferrari_canny 6");
  expect(ferrari_canny(Wd).affine_rank == 6, "ferrari_canny dynamic");
  expect(ferrari_canny(Wf).affine_rank == 6, "ferrari_canny float");
  expect(is_force_closure(W) == is_force_closure(Wd), "is_force_closure");
  QualityWorkspace<6> q6;
  QualityWorkspace<Eigen::Dynamic> qd;
  expect(q6.ferrari_canny(W).epsilon == ferrari_canny(W).epsilon, "QualityWorkspace<6>");
  expect(qd.ferrari_canny(Wd).epsilon == ferrari_canny(Wd).epsilon, "QualityWorkspace<Dynamic>");
  const std::vector<Matrix6X<double>> sets(3, W);
  expect(ferrari_canny_batch(sets).size() == 3, "ferrari_canny_batch");
  expect(quickhull<double, 2>(Eigen::Matrix2Xd::Random(2, 50)).status() == HullStatus::kOk, "2-D");
  expect(quickhull<double, 3>(Eigen::Matrix3Xd::Random(3, 50)).status() == HullStatus::kOk, "3-D");
  expect(quickhull<float, 3>(Eigen::Matrix3Xf::Random(3, 50)).status() == HullStatus::kOk,
         "3-D float");
  expect(quickhull<double, 4>(Eigen::Matrix4Xd::Random(4, 50)).status() == HullStatus::kOk, "4-D");
  expect(quickhull<double, 5>(Eigen::MatrixXd::Random(5, 50)).status() == HullStatus::kOk, "5-D");
  expect(quickhull<double, 6>(W).status() == HullStatus::kOk, "6-D");
  expect(quickhull<float, 6>(Wf).status() == HullStatus::kOk, "6-D float");
  expect(quickhull<double, Eigen::Dynamic>(Wd).status() == HullStatus::kOk, "dynamic");
  expect(origin_query<double, 6>(W).affine_rank == 6, "origin_query 6");
  expect(origin_query<double, Eigen::Dynamic>(Wd).affine_rank == 6, "origin_query dynamic");
  expect(
      min_norm_point(W).converged && min_norm_point(Wd).converged && min_norm_point(Wf).converged,
      "min_norm_point");
  expect(grasp_sigma_min(W) > 0 && grasp_isotropy(Wd) > 0 && grasp_sigma_min(Wf) > 0,
         "grasp matrix metrics");
  expect(gws_volume(W) > 0, "gws_volume");
  return bad == 0 ? 0 : 1;
}
