find_package(GTest REQUIRED)
find_package(Qhull REQUIRED)  # test-only oracle (Debian libqhull-dev)
include(GoogleTest)

# Every tests/*_test.cpp is one executable; files ending in _cgal_test.cpp also need CGAL + GMP.
file(GLOB GRASPKIT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
set(CGAL_DO_NOT_WARN_ABOUT_CMAKE_BUILD_TYPE TRUE)
find_package(CGAL QUIET)

# Compile time (CI runs every test twice, Release and ASan+UBSan, on 2 cores):
# * Release tests build at -O1 instead of -O3 (benchmarks stay -O3; the test run takes seconds,
#   and the library's SIMD kernels are explicit intrinsics, so no code path depends on -O2/-O3);
# * the heavy hull / origin-query / quality class templates are compiled once, in
#   graspkit_test_instances, and declared `extern template` in every test through the
#   precompiled header below (support/test_pch.hpp includes support/extern_templates.hpp).
#   The _cgal_test files keep plain implicit instantiation because CGAL adds its own
#   floating-point flags.
function(graspkit_test_opt_level tgt)
  target_compile_options(${tgt} PRIVATE $<$<CONFIG:Release>:-O1>)
endfunction()
add_library(graspkit_test_instances STATIC
            support/explicit_instances_quickhull.cpp
            support/explicit_instances_quickhull_23.cpp
            support/explicit_instances_quickhull_45.cpp
            support/explicit_instances_origin_query.cpp
            support/explicit_instances_quality.cpp)
target_include_directories(graspkit_test_instances PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(graspkit_test_instances PRIVATE graspkit::graspkit)
graspkit_own_target_flags(graspkit_test_instances)
graspkit_test_opt_level(graspkit_test_instances)
# The non-template helpers of tests/support (hull checker, differential drivers), compiled once
# instead of in every test that includes their headers; linked by every test.
add_library(graspkit_test_support STATIC support/test_support.cpp support/exact_hull_checker.cpp)
target_include_directories(graspkit_test_support PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(graspkit_test_support PRIVATE graspkit::graspkit GTest::gtest GTest::gmock
                      Qhull::qhull_r)
target_link_libraries(graspkit_test_support PUBLIC graspkit_test_instances)
graspkit_own_target_flags(graspkit_test_support)
graspkit_test_opt_level(graspkit_test_support)

# One precompiled header for every non-CGAL test: GoogleTest, Eigen and the extern-template
# declarations (support/test_pch.hpp). Parsing those costs ~2.5 s per test file; the .gch is
# built once, by graspkit_test_pch, whose flags and definitions are those of the tests
# (GCC uses a .gch only when they match; -Winvalid-pch with -Werror turns a mismatch into an
# error instead of a silent slow build).
set(GRASPKIT_TEST_DEFINITIONS
    GRASPKIT_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared"
    GRASPKIT_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
add_library(graspkit_test_pch OBJECT support/test_pch.cpp)
target_include_directories(graspkit_test_pch PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(graspkit_test_pch PRIVATE graspkit::graspkit graspkit::parallel GTest::gtest
                      GTest::gmock Qhull::qhull_r)
if(TARGET graspkit::io)
  target_link_libraries(graspkit_test_pch PRIVATE graspkit::io)
endif()
target_compile_definitions(graspkit_test_pch PRIVATE ${GRASPKIT_TEST_DEFINITIONS})
graspkit_own_target_flags(graspkit_test_pch)
graspkit_test_opt_level(graspkit_test_pch)
target_precompile_headers(graspkit_test_pch PRIVATE support/test_pch.hpp)

foreach(src ${GRASPKIT_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  if(name MATCHES "_cgal_test$" AND NOT CGAL_FOUND)
    message(STATUS "graspkit: CGAL not found, skipping ${name}")
    continue()
  endif()
  add_executable(${name} ${src})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  if(name MATCHES "_alloc_test$")
    # Heap-use tests replace the global operator new and compile Eigen with its run-time heap
    # check, before any other include: no precompiled header, no shared template instances
    # (which were compiled without the check), no test support library.
    target_link_libraries(${name} PRIVATE graspkit::graspkit GTest::gtest GTest::gtest_main)
    graspkit_own_target_flags(${name})
    graspkit_test_opt_level(${name})
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
    continue()
  endif()
  target_link_libraries(${name} PRIVATE graspkit::graspkit graspkit::parallel graspkit_test_support
                        GTest::gtest GTest::gmock GTest::gtest_main Qhull::qhull_r)
  if(TARGET graspkit::io)
    target_link_libraries(${name} PRIVATE graspkit::io)
  endif()
  if(name MATCHES "collision")
    target_link_libraries(${name} PRIVATE graspkit::collision)
  endif()
  if(name MATCHES "_cgal_test$")
    target_link_libraries(${name} PRIVATE CGAL::CGAL)
  else()
    # The precompiled header also brings the extern-template declarations.
    target_precompile_headers(${name} REUSE_FROM graspkit_test_pch)
    target_link_libraries(${name} PRIVATE graspkit_test_instances)
  endif()
  target_compile_definitions(${name} PRIVATE ${GRASPKIT_TEST_DEFINITIONS})
  graspkit_own_target_flags(${name})
  graspkit_test_opt_level(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endforeach()

# Diagnostics for work on the hull's merged structure (prints checker error counts; asserts
# nothing, so it is no test): -DGRASPKIT_BUILD_DIAGNOSTICS=ON.
if(GRASPKIT_BUILD_DIAGNOSTICS)
  add_executable(hull_structure_report diagnostics/hull_structure_report.cpp)
  target_include_directories(hull_structure_report PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(hull_structure_report PRIVATE graspkit::graspkit graspkit_test_support
                        GTest::gtest Qhull::qhull_r)
  graspkit_own_target_flags(hull_structure_report)
  # seeded near-degenerate families against Qhull and the checker (docs/known_hull_bugs.md)
  add_executable(hull_sweep diagnostics/hull_sweep.cpp)
  target_include_directories(hull_sweep PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(hull_sweep PRIVATE graspkit::graspkit graspkit_test_support GTest::gtest
                        Qhull::qhull_r)
  graspkit_own_target_flags(hull_sweep)
  # time or instruction count of one Hull3D benchmark set (docs/performance.md)
  add_executable(hull3d_timing diagnostics/hull3d_timing.cpp)
  target_include_directories(hull3d_timing PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(hull3d_timing PRIVATE graspkit::graspkit graspkit_test_support)
  graspkit_own_target_flags(hull3d_timing)
  # instruction count of step 6's repairs on noisy sets (docs/performance.md)
  add_executable(noisy_hull_cost diagnostics/noisy_hull_cost.cpp)
  target_include_directories(noisy_hull_cost PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(noisy_hull_cost PRIVATE graspkit::graspkit graspkit_test_support)
  graspkit_own_target_flags(noisy_hull_cost)
endif()

# Every public header compiles on its own (a compile-time check: built in the Release stage,
# not again in the sanitizer build, where it would run nothing).
if(NOT GRASPKIT_SANITIZE)
  file(GLOB_RECURSE GRASPKIT_PUBLIC_HEADERS CONFIGURE_DEPENDS
       RELATIVE ${PROJECT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/include/graspkit/*.hpp)
  set(_gk_hdr_srcs)
  foreach(hdr ${GRASPKIT_PUBLIC_HEADERS})
    if(hdr MATCHES "/detail/")
      continue()
    endif()
    string(MAKE_C_IDENTIFIER ${hdr} hid)
    set(tu ${CMAKE_CURRENT_BINARY_DIR}/header_tu/${hid}.cpp)
    file(CONFIGURE OUTPUT ${tu} CONTENT "#include <${hdr}>\n#include <${hdr}>\n")
    list(APPEND _gk_hdr_srcs ${tu})
  endforeach()
  file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/header_tu/main.cpp CONTENT "int main() { return 0; }\n")
  add_executable(header_self_contained ${_gk_hdr_srcs} ${CMAKE_CURRENT_BINARY_DIR}/header_tu/main.cpp)
  target_link_libraries(header_self_contained PRIVATE graspkit::graspkit graspkit::parallel graspkit::collision)
  if(TARGET graspkit::io)
    target_link_libraries(header_self_contained PRIVATE graspkit::io)
  endif()
  graspkit_own_target_flags(header_self_contained)
  add_test(NAME header_self_contained COMMAND header_self_contained)

  # The public API compiles warning-free with Eigen as a plain -I include (pkg-config style),
  # not only as CMake's -isystem: the include directories are given directly, without linking
  # Eigen3::Eigen (GCC ignores -I for a directory that is also -isystem).
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    get_target_property(_gk_eigen_inc Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
    add_executable(eigen_user_include build_checks/eigen_user_include.cpp)
    target_include_directories(eigen_user_include PRIVATE ${PROJECT_SOURCE_DIR}/include
                                                          ${_gk_eigen_inc})
    target_compile_features(eigen_user_include PRIVATE cxx_std_17)
    target_compile_options(eigen_user_include PRIVATE -O2 -Wall -Wextra -Werror)
    target_link_libraries(eigen_user_include PRIVATE Threads::Threads)
    add_test(NAME eigen_user_include COMMAND eigen_user_include)
  endif()
endif()
