#!/usr/bin/env bash
# The whole test suite: warnings-as-errors build + ctest, install + standalone example,
# benchmark smoke run, then the tests again under AddressSanitizer + UndefinedBehaviorSanitizer.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
jobs=${GRASPKIT_JOBS:-2}
start=$(date +%s)
stage_start=$start
times=()
stage_done() {  # records the elapsed seconds of the stage that just finished
  local now
  now=$(date +%s)
  times+=("$1: $((now - stage_start)) s")
  stage_start=$now
}

echo "=== [1/4] Release build (-Werror) + ctest"
cmake -S . -B build/release -DCMAKE_BUILD_TYPE=Release -DGRASPKIT_WARNINGS_AS_ERRORS=ON \
      -DCMAKE_INSTALL_PREFIX="$PWD/build/prefix" >/dev/null
cmake --build build/release -j "$jobs"
stage_done "[1/4] Release build"
ctest --test-dir build/release -j "$jobs" --output-on-failure --timeout 900
stage_done "[1/4] Release ctest"

echo "=== [2/4] install + example built against the installed package"
cmake --install build/release >/dev/null
# No build type (no optimisation): this stage checks that the installed package is usable;
# the same example is already built optimised, with -Werror, in the Release tree.
cmake -S examples/standalone -B build/standalone -DCMAKE_PREFIX_PATH="$PWD/build/prefix" \
      -DCMAKE_BUILD_TYPE= >/dev/null
cmake --build build/standalone -j "$jobs"
./build/standalone/01_force_closure >/dev/null
stage_done "[2/4] install + standalone example"

echo "=== [3/4] benchmark smoke run"
for b in build/release/benchmarks/*_benchmark; do
  [[ -x "$b" ]] || continue
  echo "--- $b"
  "$b" --benchmark_min_time=0.001 >/dev/null
done
stage_done "[3/4] benchmark smoke run"

echo "=== [4/4] ASan + UBSan build + ctest"
# -g1 (line tables only): sanitizer reports still show file:line for every frame, and the build
# is about a quarter faster than with full debug info (-g). -Og instead of -O1: with both
# sanitizers GCC's -O1 inlining multiplies the instrumented code; -Og compiled the test files
# in 0.6-0.9x the CPU time, and the tests run 1.1-1.6x longer (docs/performance.md, CI time).
cmake -S . -B build/asan -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-Og -g1" \
      -DGRASPKIT_SANITIZE=ON -DGRASPKIT_WARNINGS_AS_ERRORS=ON -DGRASPKIT_BUILD_BENCHMARKS=OFF \
      -DGRASPKIT_BUILD_EXAMPLES=OFF -DGRASPKIT_INSTALL=OFF >/dev/null
cmake --build build/asan -j "$jobs"
stage_done "[4/4] ASan + UBSan build"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build/asan -j "$jobs" --output-on-failure --timeout 1800

stage_done "[4/4] ASan + UBSan ctest"

printf '%s\n' "${times[@]}"
echo "=== all green in $(( $(date +%s) - start )) s"
