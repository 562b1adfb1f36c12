#pragma once

/// @file
/// Test/benchmark oracle: a thin, header-only wrapper of Qhull's reentrant C library
/// (libqhull_r, Debian libqhull-dev 2020.2). Link `Qhull::qhull_r`.
///
/// Conventions returned to graspkit code: unit facet normals as the columns of a `Dim × F`
/// matrix and offsets `b` with `nᵀx ≤ b` inside (Qhull stores `n·x + offset ≤ 0`, so
/// `b = −offset`). Qhull's errors (QH6154 "initial simplex is flat", precision errors, ...) are
/// returned as a status with the message text and the QH number, never as a crash or exit.
///
/// Default options are Qhull's own defaults for `qhull` (merged, non-simplicial facets; Qhull
/// switches on `Qx` exact pre-merges itself from 5-D up). `QhullOptions::triangulate` adds `Qt`
/// (triangulated output; the triangles keep the merged facet's hyperplane).
///
/// Qhull's messages are written to a memory stream (captured in `QhullHull::message`) or to
/// /dev/null (`capture_messages = false`, used by benchmarks): nothing reaches stderr.
///
/// Thread safety: every call owns its own `qhT`; calls may run concurrently.
///
/// NOTE: include CGAL (or other) headers BEFORE this header: libqhull_r defines the macros
/// `True`, `False`, `boolT`, `coordT`, `realT`, `pointT`, `flagT`.

#include <Eigen/Core>
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

namespace graspkit {
namespace test {

/// Outcome of a Qhull run.
enum class QhullStatus {
  kOk,              ///< hull computed
  kFlatSimplex,     ///< qh_ERRsingular (QH6154 and friends): input not full-dimensional
  kPrecisionError,  ///< qh_ERRprec / qh_ERRtopology / qh_ERRwide (e.g. QH6271 dupridge)
  kInputError,      ///< qh_ERRinput (too few points, bad option, ...)
  kOtherError       ///< memory, internal or other Qhull error
};

/// Human-readable name of a QhullStatus.
inline const char* to_string(QhullStatus s) {
  switch (s) {
    case QhullStatus::kOk:
      return "kOk";
    case QhullStatus::kFlatSimplex:
      return "kFlatSimplex";
    case QhullStatus::kPrecisionError:
      return "kPrecisionError";
    case QhullStatus::kInputError:
      return "kInputError";
    case QhullStatus::kOtherError:
      return "kOtherError";
  }
  return "?";
}

/// Options for qhull_hull().
struct QhullOptions {
  bool triangulate = false;      ///< add `Qt`
  bool compute_volume = true;    ///< add `FA` (total area and volume)
  bool capture_messages = true;  ///< keep Qhull's message text (else it goes to /dev/null)
  std::string extra_flags;       ///< appended verbatim, e.g. "Qx", "C-0", "QJ" (never for metrics)
};

/// A convex hull as Qhull computed it, in graspkit's conventions.
struct QhullHull {
  QhullStatus status = QhullStatus::kOtherError;
  int exit_code = -1;   ///< qh_new_qhull's return value (qh_ERRnone = 0, ...)
  int error_id = 0;     ///< first "QHnnnn" number found in the message text (6154, 6271, ...)
  std::string message;  ///< Qhull's message text (empty when capture_messages is false)
  std::string command;  ///< the full Qhull command line used
  int dim = 0;
  Eigen::MatrixXd normals;                        ///< dim × F, unit columns
  Eigen::VectorXd offsets;                        ///< F, nᵀx ≤ b inside
  std::vector<std::vector<int>> facet_vertices;   ///< per facet, sorted input indices
  std::vector<std::vector<int>> facet_neighbors;  ///< per facet, indices into the facet list
  std::vector<int> vertices;                      ///< sorted input indices of hull vertices
  double volume = 0;                              ///< total volume (FA), 0 unless computed
  double area = 0;                                ///< total facet area (FA)
  double max_outside = 0;                         ///< Qhull's qh->max_outside (facet thickness)
  double min_vertex = 0;                          ///< Qhull's qh->min_vertex

  [[nodiscard]] bool ok() const { return status == QhullStatus::kOk; }
  [[nodiscard]] int num_facets() const { return static_cast<int>(offsets.size()); }
  /// Signed margin of the origin: min_f b_f (> 0 iff the origin is strictly inside).
  [[nodiscard]] double origin_margin() const {
    return offsets.size() ? offsets.minCoeff() : -std::numeric_limits<double>::infinity();
  }
};

namespace detail {

/// Process-wide /dev/null stream used when messages are not captured (opened once).
inline FILE* qhull_null_file() {
  static FILE* f = std::fopen("/dev/null", "w");
  return f;
}

inline QhullStatus qhull_status_from_exit(int code) {
  switch (code) {
    case qh_ERRnone:
      return QhullStatus::kOk;
    case qh_ERRsingular:
      return QhullStatus::kFlatSimplex;
    case qh_ERRprec:
    case qh_ERRtopology:
    case qh_ERRwide:
      return QhullStatus::kPrecisionError;
    case qh_ERRinput:
      return QhullStatus::kInputError;
    default:
      return QhullStatus::kOtherError;
  }
}

inline int first_qh_number(const std::string& text) {
  for (std::size_t p = text.find("QH"); p != std::string::npos; p = text.find("QH", p + 2)) {
    std::size_t q = p + 2;
    int v = 0;
    int digits = 0;
    while (q < text.size() && text[q] >= '0' && text[q] <= '9' && digits < 5) {
      v = v * 10 + (text[q] - '0');
      ++q;
      ++digits;
    }
    if (digits == 4) return v;
  }
  return 0;
}

/// RAII owner of a qhT plus an optional memory stream for messages.
class QhullRun {
 public:
  explicit QhullRun(bool capture) {
    if (capture) mem_ = open_memstream(&buf_, &len_);
    err_ = mem_ ? mem_ : qhull_null_file();
    qh_zero(&qh_, err_);
  }
  QhullRun(const QhullRun&) = delete;
  QhullRun& operator=(const QhullRun&) = delete;
  ~QhullRun() {
    qh_freeqhull(&qh_, 0);  // !qh_ALL: also free the short memory below
    int curlong = 0;
    int totlong = 0;
    qh_memfreeshort(&qh_, &curlong, &totlong);
    if (mem_) std::fclose(mem_);
    std::free(buf_);
  }
  /// Runs `qhull <flags>` on `n` points of dimension `dim` stored contiguously in `coords`.
  int run(int dim, int n, double* coords, const std::string& command) {
    std::vector<char> cmd(command.begin(), command.end());
    cmd.push_back('\0');
    return qh_new_qhull(&qh_, dim, n, coords, 0 /* ismalloc */, cmd.data(), nullptr, err_);
  }
  qhT* qh() { return &qh_; }
  std::string message() {
    if (!mem_) return {};
    std::fflush(mem_);
    return std::string(buf_ ? buf_ : "", len_);
  }

 private:
  qhT qh_;
  FILE* mem_ = nullptr;
  FILE* err_ = nullptr;
  char* buf_ = nullptr;
  std::size_t len_ = 0;
};

template <typename Derived>
std::vector<double> qhull_coordinates(const Eigen::MatrixBase<Derived>& points) {
  std::vector<double> coords(static_cast<std::size_t>(points.rows() * points.cols()));
  std::size_t k = 0;
  for (Eigen::Index j = 0; j < points.cols(); ++j) {
    for (Eigen::Index i = 0; i < points.rows(); ++i)
      coords[k++] = static_cast<double>(points(i, j));
  }
  return coords;
}

inline std::string qhull_command(const QhullOptions& options) {
  std::string cmd = "qhull";
  if (options.triangulate) cmd += " Qt";
  if (options.compute_volume) cmd += " FA";
  if (!options.extra_flags.empty()) cmd += " " + options.extra_flags;
  return cmd;
}

}  // namespace detail

/// Convex hull of the columns of `points` (Dim × N, any scalar) computed by Qhull.
/// @return a QhullHull; on a Qhull error `status != kOk` and the facet data are empty.
template <typename Derived>
[[nodiscard]] QhullHull qhull_hull(const Eigen::MatrixBase<Derived>& points,
                                   const QhullOptions& options = {}) {
  QhullHull out;
  out.dim = static_cast<int>(points.rows());
  out.command = detail::qhull_command(options);
  std::vector<double> coords = detail::qhull_coordinates(points);
  detail::QhullRun run(options.capture_messages);
  out.exit_code = run.run(out.dim, static_cast<int>(points.cols()), coords.data(), out.command);
  out.status = detail::qhull_status_from_exit(out.exit_code);
  out.message = run.message();
  out.error_id = detail::first_qh_number(out.message);
  if (out.status != QhullStatus::kOk) return out;

  qhT* qh = run.qh();
  std::unordered_map<unsigned, int> index_of;
  int nf = 0;
  for (facetT* f = qh->facet_list; f && f->next; f = f->next) index_of[f->id] = nf++;
  out.normals.resize(out.dim, nf);
  out.offsets.resize(nf);
  out.facet_vertices.resize(static_cast<std::size_t>(nf));
  out.facet_neighbors.resize(static_cast<std::size_t>(nf));
  int k = 0;
  for (facetT* f = qh->facet_list; f && f->next; f = f->next, ++k) {
    for (int i = 0; i < out.dim; ++i) out.normals(i, k) = f->normal[i];
    out.offsets(k) = -f->offset;
    auto& fv = out.facet_vertices[static_cast<std::size_t>(k)];
    if (f->vertices) {
      for (int i = 0; i < qh_setsize(qh, f->vertices); ++i) {
        auto* v = static_cast<vertexT*>(f->vertices->e[i].p);
        fv.push_back(qh_pointid(qh, v->point));
      }
    }
    std::sort(fv.begin(), fv.end());
    auto& fn = out.facet_neighbors[static_cast<std::size_t>(k)];
    if (f->neighbors) {
      for (int i = 0; i < qh_setsize(qh, f->neighbors); ++i) {
        auto* g = static_cast<facetT*>(f->neighbors->e[i].p);
        auto it = index_of.find(g->id);
        if (it != index_of.end()) fn.push_back(it->second);
      }
    }
    std::sort(fn.begin(), fn.end());
  }
  for (vertexT* v = qh->vertex_list; v && v->next; v = v->next) {
    out.vertices.push_back(qh_pointid(qh, v->point));
  }
  std::sort(out.vertices.begin(), out.vertices.end());
  if (options.compute_volume) {
    out.volume = qh->totvol;
    out.area = qh->totarea;
  }
  out.max_outside = qh->max_outside;
  out.min_vertex = qh->min_vertex;
  return out;
}

/// Signed origin margin of the hull of `points` as Qhull computes it: min_f b_f = min_f
/// (−offset_f), read directly from Qhull's facet list (no result object is built; the way a
/// careful C++ caller of libqhull_r would compute Ferrari–Canny ε).
/// @return std::nullopt when Qhull fails (e.g. QH6154 for a rank-deficient set).
template <typename Derived>
[[nodiscard]] std::optional<double> qhull_origin_margin(const Eigen::MatrixBase<Derived>& points,
                                                        const std::string& extra_flags = {}) {
  std::vector<double> coords = detail::qhull_coordinates(points);
  detail::QhullRun run(false);
  const std::string cmd = extra_flags.empty() ? std::string("qhull") : "qhull " + extra_flags;
  const int code =
      run.run(static_cast<int>(points.rows()), static_cast<int>(points.cols()), coords.data(), cmd);
  if (code != qh_ERRnone) return std::nullopt;
  double margin = std::numeric_limits<double>::infinity();
  for (facetT* f = run.qh()->facet_list; f && f->next; f = f->next) {
    margin = std::min(margin, -f->offset);
  }
  return margin;
}

}  // namespace test
}  // namespace graspkit
