// Sweep of seeded near-degenerate families against Qhull and the tolerance checker (a
// diagnostics tool, not a test: it finds new defects; docs/known_hull_bugs.md, "Session-16
// sweep"). Built with -DGRASPKIT_BUILD_DIAGNOSTICS=ON.
//
//   hull_sweep <family> <first seed> <end seed> [dim noise points]
//
// Families:
//   cube    4-D (or dim) cube corners, then `points` face points with uniform face noise
//           `noise`, one set per seed (std::mt19937(seed)); defaults 4, 1e-13, 80
//   nd      d = 3..6, face noise 1e-13 .. 1e-7, with and without the 2^d corners
//   ndf     nd in float, noise scaled by 1e8
//   ndrot   nd under a random rotation
//   grid    rotated grids, 3..5 values per axis, Gaussian noise 0, 1e-13, 1e-11
//   d3      3-D: rotated grids of 4, 6, 8 values per axis and rotated cube surfaces of 300
//           and 2000 points, with Gaussian noise 0 .. 1e-12; a rotated 16-gon prism
//   grasp   random_grasp() streams 9000 + seed, 40 grasps each, in double, float-rounded
//           double and float
// Every case is held to the checker without the ridge rule (docs/quickhull.md, "Structure
// guarantees") and to compare_with_qhull() in its tolerant mode (distance 2 tol, volume and
// ε to 1e-6; where only the volume differs, Qhull's triangulated `Qt` volume decides, since
// its merged-facet volume is wrong on some of these sets); ridge-rule failures are only
// counted. Failures print the case tag and the first
// lines of each report. With SWEEP_DUMP=<tag> the case with that tag is written to
// sweep_case.bin (int32 rows, cols, is_float; then the doubles, column-major).

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>

#include "graspkit/geometry/quickhull.hpp"
#include "support/hull_checker.hpp"
#include "support/hull_compare.hpp"
#include "support/point_sets.hpp"
#include "support/qhull_oracle.hpp"
#include "support/quickhull_diff.hpp"

namespace {

using graspkit::HullStatus;
using graspkit::quickhull;
namespace gt = graspkit::test;

struct Counts {
  int cases = 0;
  int failed = 0;        // checker (without the ridge rule) or Qhull comparison
  int ridge_only = 0;    // only the ridge rule
  int qhull_failed = 0;  // Qhull stopped with an error
  int qhull_volume = 0;  // only Qhull's merged-facet volume differed (its Qt volume agrees)
};

std::string first_lines(const char* text, int lines) {
  std::string out;
  int seen = 0;
  for (const char* c = text; *c; ++c) {
    if (*c == '\n' && ++seen >= lines) break;
    out += *c;
  }
  return out;
}

/// p plus `noise` times draws of `gauss` in every coordinate (column by column).
void dump_case(const Eigen::MatrixXd& p, bool is_float) {
  FILE* f = std::fopen("sweep_case.bin", "wb");
  if (!f) return;
  const int header[3] = {static_cast<int>(p.rows()), static_cast<int>(p.cols()), is_float};
  std::fwrite(header, sizeof(int), 3, f);
  std::fwrite(p.data(), sizeof(double), static_cast<std::size_t>(p.size()), f);
  std::fclose(f);
}

template <typename Scalar, int Dim>
void run(const Eigen::MatrixXd& in, const std::string& tag, Counts* counts) {
  constexpr bool kFloat = std::is_same<Scalar, float>::value;
  const Eigen::Matrix<Scalar, Dim, Eigen::Dynamic> p = in.cast<Scalar>();
  const Eigen::MatrixXd pd = p.template cast<double>();
  ++counts->cases;
  if (const char* want = std::getenv("SWEEP_DUMP"); want && tag == want) {
    dump_case(pd, kFloat);
    std::printf("%s: written to sweep_case.bin\n", tag.c_str());
  }
  const auto hull = quickhull<Scalar, Dim>(p);
  const gt::QhullHull q = gt::qhull_hull(pd);
  if (!q.ok()) {
    ++counts->qhull_failed;
    return;
  }
  if (hull.status() != HullStatus::kOk) {
    // (float rank-5 grasp sets: Qhull builds a sliver hull of the rounded values, graspkit's
    // float tolerance calls them lower-dimensional; see expect_lower_dimensional)
    ++counts->failed;
    std::printf("%s: status %d, affine rank %d\n", tag.c_str(), static_cast<int>(hull.status()),
                hull.affine_rank());
    return;
  }
  gt::HullCheckOptions c = gt::checker_options_for(pd, hull);
  c.check_ridges = false;
  const auto checked = gt::check_hull_object(pd, hull, c);
  gt::HullCompareOptions o = kFloat ? gt::float_compare_options() : gt::HullCompareOptions{};
  o.exact_structure = false;
  o.volume_tolerance = std::max(o.volume_tolerance, 1e-6);
  o.epsilon_tolerance = std::max(o.epsilon_tolerance, 1e-6);
  o.distance_tolerance = 2.0 * static_cast<double>(hull.tolerance());
  auto compared = gt::compare_with_qhull(pd, hull, q, o);
  if (!compared && std::strstr(compared.message(), "volume differs")) {
    // Qhull's total volume of merged facets (FA) is wrong on some of these sets: 7.911 for a
    // rotated grid of [-1, 1]^3 with noise 2e-14, whose hull has volume 8. Its triangulated
    // output (Qt FA) gives 8.000000000, as graspkit does; that volume decides instead.
    gt::QhullOptions triangulated;
    triangulated.triangulate = true;
    const gt::QhullHull qt = gt::qhull_hull(pd, triangulated);
    if (qt.ok()) {
      gt::QhullHull with_qt_volume = q;
      with_qt_volume.volume = qt.volume;
      compared = gt::compare_with_qhull(pd, hull, with_qt_volume, o);
      if (compared) ++counts->qhull_volume;
    }
  }
  if (!checked || !compared) {
    ++counts->failed;
    std::printf("%s: %d facets\n", tag.c_str(), static_cast<int>(hull.num_facets()));
    if (!checked) std::printf("  checker: %s\n", first_lines(checked.message(), 4).c_str());
    if (!compared) std::printf("  qhull: %s\n", first_lines(compared.message(), 4).c_str());
    return;
  }
  c.check_ridges = true;
  if (!gt::check_hull_object(pd, hull, c)) ++counts->ridge_only;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(
        stderr,
        "usage: %s cube|nd|ndf|ndrot|grid|d3|grasp first_seed end_seed [dim noise points]\n",
        argv[0]);
    return 2;
  }
  const std::string family = argv[1];
  const int first = std::atoi(argv[2]), end = std::atoi(argv[3]);
  Counts counts;
  for (int s = first; s < end; ++s) {
    std::mt19937 rng(static_cast<unsigned>(s));
    if (family == "cube") {
      const int d = argc > 4 ? std::atoi(argv[4]) : 4;
      const double noise = argc > 5 ? std::atof(argv[5]) : 1e-13;
      const int n = argc > 6 ? std::atoi(argv[6]) : 80;
      run<double, Eigen::Dynamic>(gt::cube_with_noisy_faces(d, n, rng, noise),
                                  "cube seed " + std::to_string(s), &counts);
    } else if (family == "nd" || family == "ndf" || family == "ndrot") {
      const bool is_float = family == "ndf";
      for (int d = 3; d <= 6; ++d)
        for (double noise : {1e-13, 1e-12, 1e-11, 1e-10, 1e-9, 1e-7}) {
          if (is_float) noise *= 1e8;  // the same scale relative to the float tolerance
          for (int corners = 0; corners < 2; ++corners) {
            const int n = d <= 4 ? 80 : d == 5 ? 120 : 160;
            Eigen::MatrixXd p = gt::cube_with_noisy_faces(d, n, rng, noise, corners != 0);
            if (family == "ndrot") p = gt::random_rotation(d, rng) * p;
            char tag[160];
            std::snprintf(tag, sizeof tag, "%s s%d d%d noise %.0e corners %d", family.c_str(), s, d,
                          noise, corners);
            if (is_float)
              run<float, Eigen::Dynamic>(p, tag, &counts);
            else
              run<double, Eigen::Dynamic>(p, tag, &counts);
          }
        }
    } else if (family == "grid") {
      std::normal_distribution<double> gauss(0, 1);
      for (int d = 2; d <= 5; ++d) {
        const Eigen::MatrixXd g = gt::grid_points(d, d <= 3 ? 5 : 3);
        for (const double noise : {0.0, 1e-13, 1e-11}) {
          const Eigen::MatrixXd p =
              gt::with_gaussian_noise(gt::random_rotation(d, rng) * g, noise, gauss, rng);
          char tag[120];
          std::snprintf(tag, sizeof tag, "grid s%d d%d noise %.0e", s, d, noise);
          run<double, Eigen::Dynamic>(p, tag, &counts);
        }
      }
    } else if (family == "d3") {
      // 3-D surfaces with noise about the tolerance (exact 3-D build, docs/quickhull.md)
      std::normal_distribution<double> gauss(0, 1);
      char tag[120];
      for (const int k : {4, 6, 8})
        for (const double noise : {0.0, 2e-14, 5e-14, 1e-13, 3e-13, 1e-12}) {
          const Eigen::MatrixXd p = gt::with_gaussian_noise(
              gt::random_rotation(3, rng) * gt::grid_points(3, k), noise, gauss, rng);
          std::snprintf(tag, sizeof tag, "d3 s%d grid %d noise %.0e", s, k, noise);
          run<double, 3>(p, tag, &counts);
        }
      for (const int n : {300, 2000})
        for (const double noise : {1e-14, 5e-14, 1e-13, 1e-12}) {
          const Eigen::MatrixXd p =
              gt::random_rotation(3, rng) * gt::noisy_cube_surface_points(n, noise, rng);
          std::snprintf(tag, sizeof tag, "d3 s%d cube %d noise %.0e", s, n, noise);
          run<double, 3>(p, tag, &counts);
        }
      // a 16-gon prism: 13 points along each of its 16 side edges
      for (const double noise : {0.0, 5e-14, 1e-13}) {
        Eigen::MatrixXd p(3, 16 * 13);
        for (int a = 0; a < 16; ++a)
          for (int h = 0; h < 13; ++h) {
            const double t = 2 * gt::kPi * a / 16;
            p.col(a * 13 + h) << std::cos(t), std::sin(t), -1.0 + 2.0 * h / 12;
          }
        p = gt::with_gaussian_noise(gt::random_rotation(3, rng) * p, noise, gauss, rng);
        std::snprintf(tag, sizeof tag, "d3 s%d prism noise %.0e", s, noise);
        run<double, 3>(p, tag, &counts);
      }
    } else if (family == "grasp") {
      std::mt19937 stream(static_cast<unsigned>(9000 + s));
      for (int i = 0; i < 40; ++i) {
        const gt::TestGrasp g = gt::random_grasp(stream);
        const std::string tag =
            "grasp " + std::to_string(9000 + s) + " #" + std::to_string(i) + " " + g.description;
        run<double, 6>(g.wrenches, tag, &counts);
        run<double, 6>(g.wrenches.cast<float>().cast<double>(), tag + " B7", &counts);
        run<float, 6>(g.wrenches, tag + " float", &counts);
      }
    } else {
      std::fprintf(stderr, "unknown family %s\n", family.c_str());
      return 2;
    }
  }
  std::printf(
      "%s seeds %d..%d: %d cases, %d failed, %d only the ridge rule, Qhull failed on %d, Qhull's "
      "merged-facet volume wrong on %d\n",
      family.c_str(), first, end, counts.cases, counts.failed, counts.ridge_only,
      counts.qhull_failed, counts.qhull_volume);
  return 0;
}
