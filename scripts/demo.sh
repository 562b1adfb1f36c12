#!/usr/bin/env bash
# The main demonstration: builds graspkit's examples and runs the grasp-quality table.
set -euo pipefail
cd "$(dirname "$0")/.."
GRASPKIT_WITH_OPENCV=0 bash scripts/install_deps.sh
cmake -S . -B build/demo -DCMAKE_BUILD_TYPE=Release -DGRASPKIT_BUILD_TESTS=OFF \
      -DGRASPKIT_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build build/demo -j "${GRASPKIT_JOBS:-2}" --target 00_demo
./build/demo/examples/00_demo "$@"
