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
#define GRASPKIT_TEST_INSTANCES_QUICKHULL(KW)                             \
  KW template class graspkit::detail::QuickhullEngine<Eigen::Dynamic>;    \
  KW template class graspkit::detail::QuickhullEngine<6>;                 \
  KW template class graspkit::detail::QuickhullEngine<3>;                 \
  KW template class graspkit::QuickhullWorkspace<double, Eigen::Dynamic>; \
  KW template class graspkit::QuickhullWorkspace<double, 6>;              \
  KW template class graspkit::QuickhullWorkspace<double, 3>;              \
  KW template class graspkit::QuickhullWorkspace<float, Eigen::Dynamic>;  \
  KW template class graspkit::ConvexHull<double, Eigen::Dynamic>;         \
  KW template class graspkit::ConvexHull<double, 6>;
#define GRASPKIT_TEST_INSTANCES_ORIGIN_QUERY(KW)                         \
  KW template class graspkit::detail::OriginQueryEngine<6>;              \
  KW template class graspkit::detail::OriginQueryEngine<Eigen::Dynamic>; \
  KW template class graspkit::OriginQueryWorkspace<double, 6>;           \
  KW template class graspkit::OriginQueryWorkspace<double, Eigen::Dynamic>;
#define GRASPKIT_TEST_INSTANCES_QUALITY(KW)                \
  KW template class graspkit::detail::QualityEvaluator<6>; \
  KW template class graspkit::detail::QualityEvaluator<Eigen::Dynamic>;

#ifndef GRASPKIT_TEST_DEFINE_INSTANCES
GRASPKIT_TEST_INSTANCES_QUICKHULL(extern)
GRASPKIT_TEST_INSTANCES_ORIGIN_QUERY(extern)
GRASPKIT_TEST_INSTANCES_QUALITY(extern)
#endif
