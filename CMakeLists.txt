cmake_minimum_required(VERSION 3.21)
project(graspkit VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Header-only grasp analysis on Eigen: friction cones, wrench spaces, Quickhull, Ferrari-Canny, depth-image grasping")

if(PROJECT_IS_TOP_LEVEL)
  set(_gk_top ON)
else()
  set(_gk_top OFF)
endif()
option(GRASPKIT_BUILD_TESTS "Build graspkit's tests" ${_gk_top})
option(GRASPKIT_BUILD_BENCHMARKS "Build graspkit's benchmarks" ${_gk_top})
option(GRASPKIT_BUILD_EXAMPLES "Build graspkit's examples" ${_gk_top})
option(GRASPKIT_INSTALL "Generate graspkit's install rules" ${_gk_top})
option(GRASPKIT_WARNINGS_AS_ERRORS "Treat warnings as errors on graspkit's own targets" OFF)
option(GRASPKIT_SANITIZE "Build tests with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(GRASPKIT_BUILD_DIAGNOSTICS "Build tests/diagnostics (hull structure report; not run by CI)" OFF)

include(GNUInstallDirs)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

# Core: Eigen only.
add_library(graspkit INTERFACE)
add_library(graspkit::graspkit ALIAS graspkit)
target_compile_features(graspkit INTERFACE cxx_std_17)
target_include_directories(graspkit INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(graspkit INTERFACE Eigen3::Eigen)

# Threads for the batch API (graspkit/quality/batch.hpp).
find_package(Threads REQUIRED)
add_library(graspkit_parallel INTERFACE)
add_library(graspkit::parallel ALIAS graspkit_parallel)
set_target_properties(graspkit_parallel PROPERTIES EXPORT_NAME parallel)
target_link_libraries(graspkit_parallel INTERFACE graspkit Threads::Threads)

# Collision headers (graspkit/collision/...): add libccd.
find_package(ccd CONFIG QUIET)
if(ccd_FOUND AND TARGET ccd)
  set(_gk_ccd ccd)
else()
  find_package(PkgConfig QUIET)
  if(PkgConfig_FOUND)
    pkg_check_modules(CCD QUIET IMPORTED_TARGET ccd)
  endif()
  if(CCD_FOUND)
    set(_gk_ccd PkgConfig::CCD)
  endif()
endif()
if(NOT _gk_ccd)
  message(FATAL_ERROR "graspkit::collision needs libccd (Debian: apt-get install libccd-dev)")
endif()
add_library(graspkit_collision INTERFACE)
add_library(graspkit::collision ALIAS graspkit_collision)
set_target_properties(graspkit_collision PROPERTIES EXPORT_NAME collision)
target_link_libraries(graspkit_collision INTERFACE graspkit ${_gk_ccd})

# PNG output (graspkit/io/png.hpp): stb_image_write from Debian's libstb.
find_path(GRASPKIT_STB_INCLUDE_DIR stb_image_write.h PATH_SUFFIXES stb)
find_library(GRASPKIT_STB_LIBRARY stb)
if(GRASPKIT_STB_INCLUDE_DIR AND GRASPKIT_STB_LIBRARY)
  add_library(graspkit_io INTERFACE)
  add_library(graspkit::io ALIAS graspkit_io)
  set_target_properties(graspkit_io PROPERTIES EXPORT_NAME io)
  target_link_libraries(graspkit_io INTERFACE graspkit ${GRASPKIT_STB_LIBRARY})
  target_include_directories(graspkit_io INTERFACE $<BUILD_INTERFACE:${GRASPKIT_STB_INCLUDE_DIR}>)
  set(GRASPKIT_HAVE_IO ON)
else()
  message(STATUS "graspkit: libstb not found, graspkit::io (PNG output) disabled")
  set(GRASPKIT_HAVE_IO OFF)
endif()

# Flags for graspkit's own targets only (never forced on consumers).
function(graspkit_own_target_flags tgt)
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(${tgt} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                          -Wno-sign-conversion)
    if(GRASPKIT_WARNINGS_AS_ERRORS)
      target_compile_options(${tgt} PRIVATE -Werror)
    endif()
    if(GRASPKIT_SANITIZE)
      target_compile_options(${tgt} PRIVATE -fsanitize=address,undefined -fno-sanitize-recover=all
                                            -fno-omit-frame-pointer)
      target_link_options(${tgt} PRIVATE -fsanitize=address,undefined -fno-sanitize-recover=all)
      # the hull's shortcuts checked against their plain versions (docs/quickhull.md)
      target_compile_definitions(${tgt} PRIVATE GRASPKIT_QUICKHULL_SELF_CHECK=1)
    endif()
  endif()
endfunction()

if(GRASPKIT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(GRASPKIT_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(GRASPKIT_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()

if(GRASPKIT_INSTALL)
  include(CMakePackageConfigHelpers)
  set(_gk_targets graspkit graspkit_parallel graspkit_collision)
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(TARGETS ${_gk_targets} EXPORT graspkitTargets)
  if(GRASPKIT_HAVE_IO)
    install(TARGETS graspkit_io EXPORT graspkitTargets)
  endif()
  set(GRASPKIT_CMAKE_DIR ${CMAKE_INSTALL_DATADIR}/cmake/graspkit)
  install(EXPORT graspkitTargets NAMESPACE graspkit:: DESTINATION ${GRASPKIT_CMAKE_DIR})
  configure_package_config_file(cmake/graspkitConfig.cmake.in
    ${CMAKE_CURRENT_BINARY_DIR}/graspkitConfig.cmake INSTALL_DESTINATION ${GRASPKIT_CMAKE_DIR})
  write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/graspkitConfigVersion.cmake
    COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/graspkitConfig.cmake
                ${CMAKE_CURRENT_BINARY_DIR}/graspkitConfigVersion.cmake
          DESTINATION ${GRASPKIT_CMAKE_DIR})
endif()
