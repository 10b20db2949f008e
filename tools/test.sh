#!/usr/bin/env bash
# Set up, build, and run the test suite (doctest units + CLI tests) with ctest.
#   bash tools/test.sh                         Release build in build/ (tools/setup.sh), the
#                                              whole suite
#   bash tools/test.sh --sanitize [CTEST_ARG]  clang -O1 build with AddressSanitizer and
#                                              UndefinedBehaviorSanitizer in build-sanitize/
#                                              (with the libFuzzer harnesses of tests/fuzz),
#                                              then ctest there with CTEST_ARG (none: the
#                                              whole suite; CI: -L sanitize, the labelled
#                                              subset of tests/CMakeLists.txt)
# ctest prints each test's time; a failing test prints its output.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc 2>/dev/null || echo 2)
# Packages only some tests use (they skip without them): installed here, before ctest, so
# that no test spends its time, or waits on another's dpkg lock, installing them.
test_packages=(slurm-wlm munge lammps openmpi-bin)

if [ "${1:-}" != "--sanitize" ]; then
  bash tools/setup.sh
  bash tools/apt_install.sh "${test_packages[@]}" ||
    echo "test.sh: the Slurm and LAMMPS tests will skip (their packages are missing)" >&2
  cd build
  ctest --output-on-failure -j "$jobs" --timeout 900
  exit
fi
shift

bash tools/setup.sh > /dev/null
# clang and its sanitizer and libFuzzer runtimes (Debian 12: clang 14).
bash tools/apt_install.sh clang libclang-rt-14-dev
bash tools/apt_install.sh "${test_packages[@]}" ||
  echo "test.sh: the Slurm and LAMMPS tests will skip (their packages are missing)" >&2

# -O1 keeps the instrumented suite fast enough, -gline-tables-only gives the reports their
# file:line at a fraction of -g's compile and link time; no OpenMP (clang's runtime is
# another package, and the threaded loop is checked in the Release suite); no Python module
# (CMakeLists.txt, GRANPACK_PYTHON: Debian's python3 cannot load it instrumented).
# EIGEN_NO_DEBUG drops Eigen's own index assertions (the Debug build type keeps them), which
# ASan's bounds checks overlap: the Newton cases ran 4 times slower with them and with
# libFuzzer's coverage on the whole library (43 CPU s against 171 for "newton: a compression
# step closes new contacts"); our own checks are exceptions and stay. The coverage is on
# the readers' sources only (CMakeLists.txt, GRANPACK_FUZZED_SOURCES).
flags="-O1 -gline-tables-only -fno-omit-frame-pointer -fsanitize=address,undefined -fno-sanitize-recover=all -DEIGEN_NO_DEBUG"
launcher=()
command -v ccache > /dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
cmake -S . -B build-sanitize -DCMAKE_BUILD_TYPE=Debug -DCMAKE_C_COMPILER=clang \
  -DCMAKE_CXX_COMPILER=clang++ "${launcher[@]}" -DGRANPACK_OPENMP=OFF -DGRANPACK_PYTHON=OFF \
  -DGRANPACK_FUZZ=ON -DCMAKE_CXX_FLAGS_DEBUG="$flags" >&2
cmake --build build-sanitize -j "$jobs" >&2
cd build-sanitize
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
ctest --output-on-failure -j "$jobs" --timeout 1800 "$@"
