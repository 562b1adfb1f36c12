// Heap use of the reusable workspaces in a hot loop (docs/quickhull.md, docs/quality.md): once
// warmed up, QuickhullWorkspace::compute allocates nothing but its two Eigen output arrays, and
// only for a new facet count; QualityWorkspace allocates nothing unless it builds the full hull.
//
// Two counters: every form of the global operator new is replaced by a counting one (standard
// containers, shared_ptr), and Eigen's own heap check (EIGEN_RUNTIME_NO_MALLOC, which routes
// every Eigen heap allocation through eigen_assert) is redirected to a counter. Both must be
// set up before any Eigen header, so this file uses neither the tests' precompiled header nor
// their explicit template instances (tests/CMakeLists.txt, the "_alloc_test" rule): every
// graspkit template it calls is compiled here, with the check.

#define EIGEN_RUNTIME_NO_MALLOC
#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <new>

namespace alloc_count {
inline std::atomic<long> eigen_heap{0};    // Eigen allocations while forbidden
inline std::atomic<long> new_calls{0};     // operator new calls while counting
inline std::atomic<bool> counting{false};  // count operator new now
inline void eigen_check(bool ok) {
  if (!ok) eigen_heap.fetch_add(1);
}
}  // namespace alloc_count

#define eigen_assert(x) ::alloc_count::eigen_check(static_cast<bool>(x))

// The replacements below free with std::free what they allocated with std::malloc; GCC cannot
// see that pairing through the replaced operators.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif

namespace {
void* counted_alloc(std::size_t n) {
  if (alloc_count::counting.load(std::memory_order_relaxed)) alloc_count::new_calls.fetch_add(1);
  return std::malloc(n ? n : 1);
}
void* counted_aligned_alloc(std::size_t n, std::size_t align) {
  if (alloc_count::counting.load(std::memory_order_relaxed)) alloc_count::new_calls.fetch_add(1);
  void* p = nullptr;
  if (posix_memalign(&p, align < sizeof(void*) ? sizeof(void*) : align, n ? n : 1) != 0)
    return nullptr;
  return p;
}
}  // namespace

void* operator new(std::size_t n) {
  void* p = counted_alloc(n);
  if (!p) throw std::bad_alloc();
  return p;
}
void* operator new[](std::size_t n) {
  void* p = counted_alloc(n);
  if (!p) throw std::bad_alloc();
  return p;
}
void* operator new(std::size_t n, const std::nothrow_t&) noexcept { return counted_alloc(n); }
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept { return counted_alloc(n); }
void* operator new(std::size_t n, std::align_val_t a) {
  void* p = counted_aligned_alloc(n, static_cast<std::size_t>(a));
  if (!p) throw std::bad_alloc();
  return p;
}
void* operator new[](std::size_t n, std::align_val_t a) {
  void* p = counted_aligned_alloc(n, static_cast<std::size_t>(a));
  if (!p) throw std::bad_alloc();
  return p;
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <random>
#include <string>
#include <vector>

#include "graspkit/geometry/quickhull.hpp"
#include "graspkit/quality/quality_workspace.hpp"
#include "support/point_sets.hpp"

namespace {

/// Heap events of one stretch of code: operator new calls and forbidden Eigen allocations.
struct HeapEvents {
  long news = 0;
  long eigen = 0;
};

/// Runs f() with both counters on.
template <typename F>
HeapEvents count_heap(F&& f) {
  const long n0 = alloc_count::new_calls.load();
  const long e0 = alloc_count::eigen_heap.load();
  alloc_count::counting = true;
  Eigen::internal::set_is_malloc_allowed(false);
  f();
  Eigen::internal::set_is_malloc_allowed(true);
  alloc_count::counting = false;
  return {alloc_count::new_calls.load() - n0, alloc_count::eigen_heap.load() - e0};
}

constexpr unsigned kSeed = 1221;
/// Eigen arrays resized when a hull switches between full-dimensional and flat: the hull's
/// basis, and the subspace hull's normals, offsets, basis and origin and those of the
/// workspace that builds it.
constexpr long kFlatSwitchBound = 12;

/// The Eigen arrays a quality evaluation may resize: none without a hull, the two output
/// arrays of a full-dimensional one, a flat hull's (see kFlatSwitchBound).
long eigen_bound(const graspkit::FerrariCannyResult<double>& r) {
  if (r.status == graspkit::QualityStatus::kLowerDimensional) return kFlatSwitchBound;
  return r.num_facets > 0 ? 2 : 0;
}

std::vector<graspkit::Matrix6X<double>> grasp_sets() {
  std::mt19937 rng{kSeed};
  std::vector<graspkit::Matrix6X<double>> out;
  for (int i = 0; i < 16; ++i) {
    auto g = graspkit::test::random_grasp(rng);
    while (g.wrenches.cols() > 72) g = graspkit::test::random_grasp(rng);  // keeps ASan fast
    out.push_back(g.wrenches);
    if (i % 5 == 2) out.push_back(graspkit::test::two_hard_finger_rank5(0.4, 6 + i));
    if (i % 5 == 4) out.push_back(out.front().leftCols(4));
  }
  out.push_back(graspkit::test::dexnet_two_soft_fingers());
  return out;
}

TEST(WorkspaceAlloc, CountersSeeAllocations) {
  // The instruments themselves: a vector push_back and an Eigen resize are counted.
  const HeapEvents e = count_heap([] {
    std::vector<int> v;
    v.push_back(1);
    Eigen::MatrixXd m;
    m.resize(3, 3);
    // (keeps GCC's -fallocation-dce from removing the new/delete pair)
    asm volatile("" : : "g"(v.data()), "g"(m.data()) : "memory");
  });
  EXPECT_EQ(e.news, 1);
  EXPECT_EQ(e.eigen, 1);
}

TEST(WorkspaceAlloc, QuickhullWorkspaceReusesItsBuffers) {
  const auto sets = grasp_sets();
  graspkit::QuickhullWorkspace<double, 6> ws;
  for (int warm = 0; warm < 2; ++warm)
    for (const auto& w : sets) (void)ws.compute(w);
  int facets_before = -1;
  bool flat_before = false;
  for (std::size_t i = 0; i < sets.size(); ++i) {
    int facets = 0;
    bool flat = false;
    const HeapEvents e = count_heap([&] {
      const auto& hull = ws.compute(sets[i]);
      facets = hull.num_facets();
      flat = hull.status() != graspkit::HullStatus::kOk;
    });
    EXPECT_EQ(e.news, 0) << "set " << i;
    // Between full-dimensional hulls the normals and offsets arrays are resized only for a new
    // facet count. A flat set's affine basis and subspace hull (and the switch back) resize a
    // few small arrays: a bound independent of the set's size.
    const long bound = flat || flat_before ? kFlatSwitchBound : facets == facets_before ? 0 : 2;
    EXPECT_LE(e.eigen, bound) << "set " << i;
    facets_before = facets;
    flat_before = flat;
    // The same set again: no heap at all (subspace hulls of flat sets included).
    const HeapEvents again = count_heap([&] { (void)ws.compute(sets[i]); });
    EXPECT_EQ(again.news, 0) << "set " << i;
    EXPECT_EQ(again.eigen, 0) << "set " << i;
  }
}

TEST(WorkspaceAlloc, QuickhullWorkspaceIn3DAndFloat) {
  std::mt19937 rng{kSeed + 1};
  const Eigen::Matrix3Xd ball = graspkit::test::ball_points(3, 2000, rng);
  const Eigen::Matrix3Xd sphere = graspkit::test::sphere_points(3, 500, rng);
  graspkit::QuickhullWorkspace<double, 3> ws3;
  for (int warm = 0; warm < 2; ++warm) {
    (void)ws3.compute(ball);
    (void)ws3.compute(sphere);
  }
  const HeapEvents e = count_heap([&] { (void)ws3.compute(sphere); });
  EXPECT_EQ(e.news, 0);
  EXPECT_EQ(e.eigen, 0);
  const auto sets = grasp_sets();
  graspkit::QuickhullWorkspace<float, 6> wsf;
  for (int warm = 0; warm < 2; ++warm)
    for (const auto& w : sets) (void)wsf.compute(w.cast<float>().eval());
  for (std::size_t i = 0; i < sets.size(); ++i) {
    const graspkit::Matrix6X<float> wf = sets[i].cast<float>();
    (void)wsf.compute(wf);
    const HeapEvents f = count_heap([&] { (void)wsf.compute(wf); });
    EXPECT_EQ(f.news, 0) << "set " << i;
    EXPECT_EQ(f.eigen, 0) << "set " << i;
  }
}

TEST(WorkspaceAlloc, QuickhullWorkspaceInMortonOrder) {
  // 3-D inputs of 10^4 points and more are built in Morton order (docs/quickhull.md, "Point
  // order of large 3-D inputs"): the order's buffers are kept too, for full-dimensional and
  // flat inputs, and switching to a small (unordered) set and back allocates nothing
  std::mt19937 rng{kSeed + 2};
  const Eigen::Matrix3Xd ball = graspkit::test::ball_points(3, 12000, rng);
  const Eigen::Matrix3Xd flat = graspkit::test::rank_deficient_points(3, 2, 11000, rng);
  const Eigen::Matrix3Xd small = graspkit::test::ball_points(3, 300, rng);
  graspkit::QuickhullWorkspace<double, 3> ws;
  for (int warm = 0; warm < 2; ++warm)
    for (const auto* p : {&ball, &flat, &small}) (void)ws.compute(*p);
  for (const auto* p : {&ball, &small, &ball}) {
    (void)ws.compute(*p);
    const HeapEvents e = count_heap([&] { (void)ws.compute(*p); });
    EXPECT_EQ(e.news, 0) << p->cols() << " points";
    EXPECT_EQ(e.eigen, 0) << p->cols() << " points";
  }
  (void)ws.compute(flat);
  const HeapEvents f = count_heap([&] { (void)ws.compute(flat); });
  EXPECT_EQ(f.news, 0);
  EXPECT_EQ(f.eigen, 0);
}

TEST(WorkspaceAlloc, QualityWorkspaceAllocatesOnlyForFullHulls) {
  const auto sets = grasp_sets();
  for (auto alg : {graspkit::QualityAlgorithm::kAuto, graspkit::QualityAlgorithm::kExpansion,
                   graspkit::QualityAlgorithm::kFullHull}) {
    graspkit::QualityOptions<double> o;
    o.algorithm = alg;
    graspkit::QualityWorkspace<> ws;
    for (int warm = 0; warm < 2; ++warm) {
      for (const auto& w : sets) {
        (void)ws.ferrari_canny(w, o);
        (void)ws.is_force_closure(w, o);
      }
    }
    int no_hull = 0;
    for (std::size_t i = 0; i < sets.size(); ++i) {
      const std::string what =
          "set " + std::to_string(i) + " algorithm " + std::to_string(static_cast<int>(alg));
      graspkit::FerrariCannyResult<double> r;
      const HeapEvents e = count_heap([&] { r = ws.ferrari_canny(sets[i], o); });
      EXPECT_EQ(e.news, 0) << what;
      EXPECT_LE(e.eigen, eigen_bound(r)) << what;
      no_hull += r.num_facets == 0 && r.status != graspkit::QualityStatus::kLowerDimensional;
      const HeapEvents v = count_heap([&] { (void)ws.is_force_closure(sets[i], o); });
      EXPECT_EQ(v.news, 0) << what;
      EXPECT_LE(v.eigen, eigen_bound(r)) << what;
    }
    // kAuto decides most sets, failed ones included, without any hull: no heap at all.
    if (alg == graspkit::QualityAlgorithm::kAuto) {
      EXPECT_GT(no_hull, static_cast<int>(sets.size()) / 2);
    }
  }
}

TEST(WorkspaceAlloc, QualityWorkspaceDynamicRowsAndFloat) {
  const auto sets = grasp_sets();
  graspkit::QualityWorkspace<Eigen::Dynamic> dyn;
  graspkit::QualityWorkspace<6> ws;
  std::vector<Eigen::MatrixXd> reduced;
  std::vector<graspkit::Matrix6X<float>> floats;
  for (const auto& w : sets) {
    reduced.push_back(w.topRows(4));
    floats.push_back(w.cast<float>());
  }
  for (int warm = 0; warm < 2; ++warm) {
    for (std::size_t i = 0; i < sets.size(); ++i) {
      (void)dyn.ferrari_canny(reduced[i]);
      (void)ws.ferrari_canny(floats[i]);
    }
  }
  for (std::size_t i = 0; i < sets.size(); ++i) {
    graspkit::FerrariCannyResult<double> r4;
    graspkit::FerrariCannyResult<float> rf;
    const HeapEvents e4 = count_heap([&] { r4 = dyn.ferrari_canny(reduced[i]); });
    const HeapEvents ef = count_heap([&] { rf = ws.ferrari_canny(floats[i]); });
    EXPECT_EQ(e4.news, 0) << "set " << i;
    EXPECT_LE(e4.eigen, eigen_bound(r4)) << "set " << i;
    EXPECT_EQ(ef.news, 0) << "set " << i;
    graspkit::FerrariCannyResult<double> rfd;
    rfd.status = rf.status;
    rfd.num_facets = rf.num_facets;
    EXPECT_LE(ef.eigen, eigen_bound(rfd)) << "set " << i;
  }
}

}  // namespace
