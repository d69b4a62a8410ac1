#!/usr/bin/env bash
# The sanitizer build of CI (.ci/run), in build-sanitize/: clang with
# AddressSanitizer and UndefinedBehaviorSanitizer (undefined behaviour
# fatal), and, when clang's libFuzzer runtime is there, coverage
# instrumentation and the fuzz harnesses of tests/fuzz/ (GNEP_FUZZ in the
# top CMakeLists.txt). Builds only what the sanitizer tests and the fuzz
# label run: the unit tests, the SUMO test program, the harnesses.
#   tools/sanitizer_build.sh [extra cmake configure arguments]
# Then tools/sanitizer_tests.sh runs them.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"

cxx=$(command -v clang++-14 || command -v clang++ || true)
[ -n "$cxx" ] || { echo "sanitizer_build: clang++ not found (tools/setup.sh installs clang-14)" >&2; exit 2; }

# -O1: what the sanitizers' authors advise (fast enough, and stack traces
# still match the source); -g1: line tables for the reports, a fraction of
# the size and link time of full debug information. Debug (no NDEBUG), so
# that every assert, Eigen's size checks among them, is on. All of it at
# -O1: the test code at -O0 compiled 40 % faster but made the tests up to
# four times slower (the linker keeps one copy of each inline function and
# template, and the library's calls went to the test code's -O0 copies).
# One test file per translation unit (no unity build of the tests): here a
# test file that compiles only through another's includes fails to build.
cmake -S . -B build-sanitize -G Ninja -DCMAKE_BUILD_TYPE=Debug \
  -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g1" \
  -DGNEP_SANITIZE=ON -DGNEP_UNITY_TESTS=OFF -DGNEP_FOLDERS="core;planner;tracker;cosim;vil_bridge" "$@" >/dev/null
cmake --build build-sanitize -j 2 --target unit_tests test_cosim_sumo fuzz_harnesses
