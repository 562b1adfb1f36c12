#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "graspkit/core/error.hpp"
#include "graspkit/core/types.hpp"
#include "graspkit/mechanics/contact_model.hpp"
#include "graspkit/mechanics/contact_wrenches.hpp"
#include "graspkit/quality/ferrari_canny.hpp"
#include "graspkit/quality/quality_options.hpp"

/// @file
/// Batch evaluation of many grasps over std::threads (link graspkit::parallel). Results are in
/// input order and bit-identical for every thread count: each grasp is evaluated by the same
/// sequential code, independently of the others; threads only decide who computes which grasp.

namespace graspkit {

/// Threading options of the batch API.
struct BatchOptions {
  /// Worker threads; 0 = std::thread::hardware_concurrency() (at least 1). Never more threads
  /// than grasps. Must be >= 0.
  int num_threads = 0;
};

namespace detail {

inline int batch_threads(int requested, std::size_t jobs, const char* fn) {
  require(requested >= 0, fn, "options.num_threads must be >= 0, got ", requested);
  int t = requested;
  if (t == 0) t = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  if (jobs < static_cast<std::size_t>(t)) t = std::max(1, static_cast<int>(jobs));
  return t;
}

/// Runs job(evaluator, i) for i in [0, n) on `threads` threads (dynamic scheduling through an
/// atomic counter). The first exception (lowest index) is rethrown after all threads joined,
/// wrapped as "<fn>: grasp <i>: <message>" for std::invalid_argument.
template <int Dim, typename Job>
void run_batch(std::size_t n, int threads, const char* fn, Job&& job) {
  std::vector<std::exception_ptr> errors(n);
  std::atomic<std::size_t> next{0};
  auto worker = [&]() {
    QualityEvaluator<Dim> ev;
    for (std::size_t i = next.fetch_add(1); i < n; i = next.fetch_add(1)) {
      try {
        job(ev, i);
      } catch (...) {
        errors[i] = std::current_exception();
      }
    }
  };
  if (threads <= 1) {
    worker();
  } else {
    std::vector<std::thread> pool;
    pool.reserve(static_cast<std::size_t>(threads));
    for (int t = 0; t < threads; ++t) pool.emplace_back(worker);
    for (auto& th : pool) th.join();
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!errors[i]) continue;
    try {
      std::rethrow_exception(errors[i]);
    } catch (const std::invalid_argument& e) {
      throw_invalid_argument(fn, cat("grasp ", i, ": ", e.what()));
    }
  }
}

}  // namespace detail

/// Ferrari–Canny results of many wrench matrices, `out[i] = ferrari_canny(wrench_sets[i],
/// options)`, evaluated on `batch.num_threads` threads. Output in input order; identical
/// (bit for bit) for any thread count.
/// @param wrench_sets Dim × N_i matrices (one wrench per column; Dim in 2..6).
/// @throws std::invalid_argument "graspkit::ferrari_canny_batch: grasp <i>: <reason>" for the
///         lowest-indexed bad wrench matrix (see ferrari_canny), or for num_threads < 0.
template <typename Scalar, int Dim>
[[nodiscard]] std::vector<FerrariCannyResult<Scalar>> ferrari_canny_batch(
    const std::vector<Eigen::Matrix<Scalar, Dim, Eigen::Dynamic>>& wrench_sets,
    const QualityOptions<Scalar>& options = {}, const BatchOptions& batch = {}) {
  static constexpr const char* kFn = "graspkit::ferrari_canny_batch";
  detail::check_quality_options(options, kFn);
  const int threads = detail::batch_threads(batch.num_threads, wrench_sets.size(), kFn);
  std::vector<FerrariCannyResult<Scalar>> out(wrench_sets.size());
  constexpr int kEvalDim = detail::evaluator_dim(Dim);
  detail::run_batch<kEvalDim>(wrench_sets.size(), threads, kFn,
                              [&](detail::QualityEvaluator<kEvalDim>& ev, std::size_t i) {
                                out[i] = detail::ferrari_canny_with(
                                    ev, wrench_sets[i], options, false, "graspkit::ferrari_canny");
                              });
  return out;
}

/// Force-closure verdicts of many wrench matrices (`is_force_closure` of each), in input order.
/// @throws std::invalid_argument as ferrari_canny_batch (function name
///         "graspkit::is_force_closure_batch").
template <typename Scalar, int Dim>
[[nodiscard]] std::vector<bool> is_force_closure_batch(
    const std::vector<Eigen::Matrix<Scalar, Dim, Eigen::Dynamic>>& wrench_sets,
    const QualityOptions<Scalar>& options = {}, const BatchOptions& batch = {}) {
  static constexpr const char* kFn = "graspkit::is_force_closure_batch";
  detail::check_quality_options(options, kFn);
  const int threads = detail::batch_threads(batch.num_threads, wrench_sets.size(), kFn);
  std::vector<unsigned char> flags(wrench_sets.size(), 0);  // one byte per grasp: no data race
  constexpr int kEvalDim = detail::evaluator_dim(Dim);
  detail::run_batch<kEvalDim>(
      wrench_sets.size(), threads, kFn, [&](detail::QualityEvaluator<kEvalDim>& ev, std::size_t i) {
        flags[i] = detail::ferrari_canny_with(ev, wrench_sets[i], options, true,
                                              "graspkit::is_force_closure")
                           .force_closure
                       ? 1
                       : 0;
      });
  return std::vector<bool>(flags.begin(), flags.end());
}

/// One grasp for the contact-based batch API: K contacts as positions and inward normals
/// (3 × K each, object frame, metres).
template <typename Scalar = double>
struct GraspContacts {
  Matrix3X<Scalar> positions;  ///< 3 × K contact points
  Matrix3X<Scalar> normals;    ///< 3 × K inward normals (normalised on use)
};

/// Ferrari–Canny results of many grasps given by contacts: for each grasp, W =
/// contact_wrenches(positions, normals, model, torque) and ferrari_canny(W, options); the wrench
/// matrices are built inside the workers. Output in input order, identical for any thread count.
/// @throws std::invalid_argument "graspkit::ferrari_canny_batch: grasp <i>: <reason>" for the
///         lowest-indexed bad grasp (see contact_wrenches and ferrari_canny), or for
///         num_threads < 0.
template <typename Scalar>
[[nodiscard]] std::vector<FerrariCannyResult<Scalar>> ferrari_canny_batch(
    const std::vector<GraspContacts<Scalar>>& grasps, const ContactModel<Scalar>& model,
    const TorqueOptions<Scalar>& torque = {}, const QualityOptions<Scalar>& options = {},
    const BatchOptions& batch = {}) {
  static constexpr const char* kFn = "graspkit::ferrari_canny_batch";
  detail::check_quality_options(options, kFn);
  validate_contact_model(model, kFn);
  const int threads = detail::batch_threads(batch.num_threads, grasps.size(), kFn);
  std::vector<FerrariCannyResult<Scalar>> out(grasps.size());
  detail::run_batch<6>(
      grasps.size(), threads, kFn, [&](detail::QualityEvaluator<6>& ev, std::size_t i) {
        const Matrix6X<Scalar> W =
            contact_wrenches(grasps[i].positions, grasps[i].normals, model, torque);
        out[i] = detail::ferrari_canny_with(ev, W, options, false, "graspkit::ferrari_canny");
      });
  return out;
}

}  // namespace graspkit
