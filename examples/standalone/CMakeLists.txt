# Builds an example against an installed graspkit: cmake -S examples/standalone -DCMAKE_PREFIX_PATH=<prefix>
cmake_minimum_required(VERSION 3.21)
project(graspkit_standalone_example LANGUAGES CXX)
find_package(graspkit 0.1 CONFIG REQUIRED)
add_executable(01_force_closure ${CMAKE_CURRENT_SOURCE_DIR}/../01_force_closure.cpp)
target_link_libraries(01_force_closure PRIVATE graspkit::graspkit)
