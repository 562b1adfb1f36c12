// Builds the hulls of one family of noisy sets of the sweeps (tests/diagnostics/hull_sweep.cpp)
// with one workspace, for instruction counts of step 6's repairs under valgrind
// (docs/performance.md, session 24). Not a test: it asserts nothing. Built only with
// -DGRASPKIT_BUILD_DIAGNOSTICS=ON:
//   valgrind --tool=callgrind build/<dir>/tests/noisy_hull_cost <family> <sets>
//  - family: grid4 / grid5 (rotated grids of 3^d points, Gaussian noise 1e-13), cube4 /
//    cube5 (cube corners plus 80 / 120 face points with face noise 5e-14);
//  - sets: seeds 0 .. sets-1, each set drawn from std::mt19937(seed);
//  - prints the total facet count (compare it between builds: the outputs may differ).

#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>

#include "graspkit/geometry/quickhull.hpp"
#include "support/point_sets.hpp"

int main(int argc, char** argv) {
  namespace gt = graspkit::test;
  if (argc < 3) {
    std::fprintf(stderr, "usage: noisy_hull_cost <grid4|grid5|cube4|cube5> <sets>\n");
    return 2;
  }
  const std::string family = argv[1];
  const int sets = std::atoi(argv[2]);
  const bool grid = family == "grid4" || family == "grid5";
  const bool cube = family == "cube4" || family == "cube5";
  if ((!grid && !cube) || sets < 1) {
    std::fprintf(stderr, "noisy_hull_cost: bad arguments\n");
    return 2;
  }
  const int d = family.back() - '0';
  graspkit::QuickhullWorkspace<double, Eigen::Dynamic> workspace;
  long facets = 0;
  for (int seed = 0; seed < sets; ++seed) {
    std::mt19937 rng(static_cast<unsigned>(seed));
    Eigen::MatrixXd p;
    if (grid) {
      std::normal_distribution<double> gauss(0, 1);
      p = gt::with_gaussian_noise(gt::random_rotation(d, rng) * gt::grid_points(d, 3), 1e-13, gauss,
                                  rng);
    } else {
      p = gt::cube_with_noisy_faces(d, d == 4 ? 80 : 120, rng, 5e-14);
    }
    facets += workspace.compute(p).num_facets();
  }
  std::printf("%s: %d sets, %ld facets\n", family.c_str(), sets, facets);
  return 0;
}
