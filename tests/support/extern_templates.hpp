// Build-time helper (not part of any test's logic): the heavy hull / origin-query / quality
// class templates are instantiated once, in tests/support/explicit_instances_*.cpp, instead of
// again in every test translation unit. Every non-CGAL test gets this header through its
// precompiled header (support/test_pch.hpp, see tests/CMakeLists.txt) and links the static
// library built from those files. The code under test is the same header code, compiled with
// the same flags; only where it is compiled changes. Keep the list in sync with
// GRASPKIT_TEST_INSTANCES below when a class template's name or parameters change.
#pragma once

#include <Eigen/Core>

#include "graspkit/geometry/origin_query.hpp"
#include "graspkit/geometry/quickhull.hpp"
#include "graspkit/quality/ferrari_canny.hpp"

// KW is `extern` (declaration, in every test) or empty (definition, in explicit_instances_*.cpp).
#define GRASPKIT_TEST_INSTANCES_QUICKHULL_DIM(D, KW)         \
  KW template class graspkit::detail::QuickhullEngine<D>;    \
  KW template class graspkit::QuickhullWorkspace<double, D>; \
  KW template class graspkit::QuickhullWorkspace<float, D>;  \
  KW template class graspkit::ConvexHull<double, D>;         \
  KW template class graspkit::ConvexHull<float, D>;
// One group per file of explicit definitions (explicit_instances_quickhull*.cpp), so that the
// engines of different dimensions compile in parallel.
#define GRASPKIT_TEST_INSTANCES_QUICKHULL(KW)               \
  GRASPKIT_TEST_INSTANCES_QUICKHULL_DIM(Eigen::Dynamic, KW) \
  GRASPKIT_TEST_INSTANCES_QUICKHULL_DIM(6, KW)
#define GRASPKIT_TEST_INSTANCES_QUICKHULL_23(KW) \
  GRASPKIT_TEST_INSTANCES_QUICKHULL_DIM(2, KW)   \
  GRASPKIT_TEST_INSTANCES_QUICKHULL_DIM(3, KW)
#define GRASPKIT_TEST_INSTANCES_QUICKHULL_45(KW) \
  GRASPKIT_TEST_INSTANCES_QUICKHULL_DIM(4, KW)   \
  GRASPKIT_TEST_INSTANCES_QUICKHULL_DIM(5, KW)
#define GRASPKIT_TEST_INSTANCES_ORIGIN_QUERY(KW)                         \
  KW template class graspkit::detail::OriginQueryEngine<6>;              \
  KW template class graspkit::detail::OriginQueryEngine<Eigen::Dynamic>; \
  KW template class graspkit::OriginQueryWorkspace<double, 6>;           \
  KW template class graspkit::OriginQueryWorkspace<double, Eigen::Dynamic>;
#define GRASPKIT_TEST_INSTANCES_MIN_NORM(S, D, KW)                                            \
  KW template graspkit::MinNormPointResult<S, D> graspkit::detail::min_norm_point_impl<S, D>( \
      const Eigen::Matrix<S, D, Eigen::Dynamic>&, const graspkit::MinNormPointOptions<S>&);
#define GRASPKIT_TEST_INSTANCES_QUALITY(KW)                             \
  KW template class graspkit::detail::QualityEvaluator<6>;              \
  KW template class graspkit::detail::QualityEvaluator<Eigen::Dynamic>; \
  GRASPKIT_TEST_INSTANCES_MIN_NORM(double, 6, KW)                       \
  GRASPKIT_TEST_INSTANCES_MIN_NORM(double, Eigen::Dynamic, KW)

#ifndef GRASPKIT_TEST_DEFINE_INSTANCES
GRASPKIT_TEST_INSTANCES_QUICKHULL(extern)
GRASPKIT_TEST_INSTANCES_QUICKHULL_23(extern)
GRASPKIT_TEST_INSTANCES_QUICKHULL_45(extern)
GRASPKIT_TEST_INSTANCES_ORIGIN_QUERY(extern)
GRASPKIT_TEST_INSTANCES_QUALITY(extern)
#endif
