#!/usr/bin/env bash
# Sets up a Debian 12 machine for gnep-cosim and builds it:
#   1. installs every Debian package the project needs (skipped when all are
#      already installed; otherwise apt-get, non-interactive);
#   2. configures CMake in build/ and builds the programs, gnep-cosim and
#      gnep-car-sim (2 parallel jobs, the size of the machines this project
#      targets); with --tests, every target: the test executables and the
#      benchmarks too.
# Safe to run again: both steps are idempotent.
#   tools/setup.sh [--tests] [--packages-only]
# --tests: also build the tests (the README's test command; ctest needs them).
# --packages-only: step 1 alone (.ci/run starts the sanitizer build after it,
# beside the build and the suite).
set -euo pipefail
packages_only=0
tests=0
for arg in "$@"; do
  case "$arg" in
    --tests) tests=1 ;;
    --packages-only) packages_only=1 ;;
    -h|--help) sed -n '2,13p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "setup: unknown option '$arg' (try --help)" >&2; exit 2 ;;
  esac
done
start_s=$SECONDS
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"

packages=(
  build-essential cmake ninja-build pkg-config git
  sumo sumo-tools                      # libsumocpp, libtracicpp, netconvert, sumo-gui
  libeigen3-dev                        # linear algebra (planner, tracker)
  coinor-libipopt-dev                  # NMPC (18) and Bonmin's NLP solver
  coinor-libbonmin-dev                 # reference MIQP solver (B-BB)
  libopencv-dev                        # Kalman filter (ViL), video
  googletest libgtest-dev libgmock-dev # tests
  nlohmann-json3-dev                   # summary.json, instance files
  libyaml-cpp-dev                      # scenario files
  libgps-dev gpsd gpsd-clients         # ViL pose source; gpsfake for its test
  libssl-dev                           # HMAC-SHA256 of the ViL messages (libcrypto)
  python3-matplotlib                   # figures (run under /usr/bin/python3)
  clang-14 libclang-rt-14-dev          # the sanitizer build and libFuzzer harnesses of CI (tools/sanitizer_build.sh)
  clang-format-14                      # the layout check (tools/check_format.sh, test project.format)
  xvfb xauth                           # a display for the sumo-gui test
  munge slurmctld slurmd slurm-client  # sweep --engine slurm; its tests' private cluster
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${#missing[@]} Debian packages: ${missing[*]}"
  sudo_cmd=""
  [ "$(id -u)" -eq 0 ] || sudo_cmd="sudo"
  $sudo_cmd apt-get update -q
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -q "${missing[@]}"
else
  echo "setup: all ${#packages[@]} Debian packages are installed"
fi

[ "$packages_only" = 1 ] && exit 0

echo "setup: configuring and building in build/"
# No debug information by default: RelWithDebInfo's -O2 -DNDEBUG without
# -g. GCC's code does not depend on -g, so the tests run the same program;
# the cold 2-core build takes about a third less compile time (measured on
# mpc_controller.cpp: 8.9 s -> 6.5 s; branch_and_bound.cpp: 4.0 s -> 2.8 s).
# GNEP_DEBUG_INFO=1 keeps -g, for a debugger.
flags=("-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O2 -DNDEBUG")
if [ "${GNEP_DEBUG_INFO:-0}" = 1 ]; then flags=("-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O2 -g -DNDEBUG"); fi
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo "${flags[@]}" \
  -DGNEP_FOLDERS="core;planner;tracker;cosim;vil_bridge" >/dev/null
# The programs alone unless --tests: the test executables are 110-116 s on
# top of the programs' 139-147 s (fresh clones, 2 cores), which a user who
# runs scenarios does not need.
if [ "$tests" = 1 ]; then
  cmake --build build -j 2
  echo "setup: done in $((SECONDS - start_s)) s; the program is build/gnep-cosim, the tests run with ctest --test-dir build"
else
  cmake --build build -j 2 --target gnep-cosim gnep-car-sim
  echo "setup: done in $((SECONDS - start_s)) s; the program is build/gnep-cosim (tools/setup.sh --tests also builds the tests)"
fi
# .ci/run asks for the wall time, to report it apart from the test suite's.
if [ -n "${GNEP_SETUP_SECONDS_FILE:-}" ]; then echo $((SECONDS - start_s)) > "$GNEP_SETUP_SECONDS_FILE"; fi
