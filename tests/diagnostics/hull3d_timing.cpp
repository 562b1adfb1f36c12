// Times (or, under valgrind, counts the instructions of) graspkit's 3-D hull of one of the
// Hull3D benchmark sets, for before/after comparisons of the 3-D path (docs/performance.md).
// Not a test: it asserts nothing. Built only with -DGRASPKIT_BUILD_DIAGNOSTICS=ON:
//   build/<dir>/tests/hull3d_timing <kind> <n> <reps> [one-shot] [morton] [order-min]
//  - kind: 0 ball, 1 sphere, 2 cube, 3 noisy cube surface (noise 1e-13); n: 10^3, 10^4, 10^5
//    or 10^6 points, drawn with the seeds of quickhull_benchmark's Hull3D rows;
//  - reps hulls, each timed; a reused QuickhullWorkspace, or quickhull() (a fresh workspace
//    per hull) when one-shot is 1;
//  - morton 1: the points put in Morton order on the caller's side before timing
//    (detail::morton_order3, the sort is not timed); the experiment of docs/performance.md,
//    session 24, which used 21-bit keys and std::sort, when combined with order-min above n;
//  - order-min: QuickhullOptions::spatial_order_min_points (default 10^4; a value above n,
//    e.g. 1000000000, keeps the input order, the behaviour before session 25);
//  - prints the facet count and the minimum and median time per hull.
// Instructions: valgrind --tool=callgrind hull3d_timing <kind> <n> 1 (includes the points).

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

#include "graspkit/geometry/detail/spatial_order.hpp"
#include "graspkit/geometry/quickhull.hpp"
#include "support/point_sets.hpp"

int main(int argc, char** argv) {
  namespace gt = graspkit::test;
  if (argc < 4) {
    std::fprintf(stderr,
                 "usage: hull3d_timing <kind 0-3> <n 1000|10000|100000|1000000> <reps> [one-shot] "
                 "[morton] [order-min]\n");
    return 2;
  }
  const int kind = std::atoi(argv[1]), n = std::atoi(argv[2]), reps = std::atoi(argv[3]);
  const bool one_shot = argc > 4 && std::atoi(argv[4]) != 0;
  const bool morton = argc > 5 && std::atoi(argv[5]) != 0;
  graspkit::QuickhullOptions<double> options;
  if (argc > 6) options.spatial_order_min_points = std::atoi(argv[6]);
  const int size_index = n == 1000 ? 0 : n == 10000 ? 1 : n == 100000 ? 2 : n == 1000000 ? 3 : -1;
  if (kind < 0 || kind > 3 || size_index < 0 || reps < 1 || options.spatial_order_min_points < 0) {
    std::fprintf(stderr, "hull3d_timing: bad arguments\n");
    return 2;
  }
  // the benchmark's seeds (10^6 came later, with seeds of its own)
  std::mt19937 rng{size_index < 3 ? 777u + static_cast<unsigned>(kind * 3 + size_index)
                                  : 789u + static_cast<unsigned>(kind)};
  Eigen::Matrix3Xd p = kind == 0   ? Eigen::Matrix3Xd(gt::ball_points(3, n, rng))
                       : kind == 1 ? Eigen::Matrix3Xd(gt::sphere_points(3, n, rng))
                       : kind == 2 ? Eigen::Matrix3Xd(gt::cube_points(3, n, rng))
                                   : gt::noisy_cube_surface_points(n, 1e-13, rng);
  if (morton) {
    std::vector<int> order;
    graspkit::detail::MortonBuffers buffers;
    graspkit::detail::morton_order3(p.data(), n, order, buffers);
    Eigen::Matrix3Xd sorted(3, p.cols());
    for (int j = 0; j < n; ++j) sorted.col(j) = p.col(order[static_cast<std::size_t>(j)]);
    p = sorted;
  }
  graspkit::QuickhullWorkspace<double, 3> workspace;
  std::vector<double> ms;
  int facets = 0;
  for (int r = 0; r < reps; ++r) {
    const auto start = std::chrono::steady_clock::now();
    facets = one_shot ? graspkit::quickhull<double, 3>(p, options).num_facets()
                      : workspace.compute(p, options).num_facets();
    const auto stop = std::chrono::steady_clock::now();
    ms.push_back(std::chrono::duration<double, std::milli>(stop - start).count());
  }
  std::sort(ms.begin(), ms.end());
  std::printf("%d facets, min %.3f ms, median %.3f ms over %d hulls\n", facets, ms.front(),
              ms[ms.size() / 2], reps);
  return 0;
}
