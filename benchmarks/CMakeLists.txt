find_package(benchmark REQUIRED)
find_package(Qhull REQUIRED)  # peer baseline
find_package(OpenCV QUIET COMPONENTS core imgproc photo)

file(GLOB GRASPKIT_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_benchmark.cpp)
foreach(src ${GRASPKIT_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(${name} PRIVATE graspkit::graspkit graspkit::parallel benchmark::benchmark
                        Qhull::qhull_r)
  if(OpenCV_FOUND)
    target_link_libraries(${name} PRIVATE ${OpenCV_LIBS})
    target_include_directories(${name} PRIVATE ${OpenCV_INCLUDE_DIRS})
    target_compile_definitions(${name} PRIVATE GRASPKIT_HAVE_OPENCV=1)
  endif()
  target_compile_definitions(${name} PRIVATE GRASPKIT_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
  graspkit_own_target_flags(${name})
endforeach()
