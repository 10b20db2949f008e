#!/usr/bin/env bash
# Set up, build, and run the whole test suite (doctest units + CLI tests) with ctest.
#   bash tools/test.sh              Release build in build/ (tools/setup.sh), whole suite
#   bash tools/test.sh --sanitize   clang build with AddressSanitizer and
#                                   UndefinedBehaviorSanitizer in build-sanitize/ (and the
#                                   libFuzzer harnesses of tests/fuzz), whole suite there
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc 2>/dev/null || echo 2)

if [ "${1:-}" != "--sanitize" ]; then
  bash tools/setup.sh
  cd build
  ctest --output-on-failure -j "$jobs" --timeout 900
  exit
fi

bash tools/setup.sh > /dev/null
# clang and its sanitizer and libFuzzer runtimes (Debian 12: clang 14).
sanitizer_packages=(clang libclang-rt-14-dev)
missing=()
for p in "${sanitizer_packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "test.sh: installing ${missing[*]}" >&2
  if [ "$(id -u)" -ne 0 ]; then sudo=sudo; else sudo=; fi
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
fi

# -O1 keeps the instrumented suite fast enough; no OpenMP (clang's runtime is another
# package, and the threaded loop is checked in the Release suite).
flags="-O1 -g -fno-omit-frame-pointer -fsanitize=address,undefined -fno-sanitize-recover=all"
launcher=()
command -v ccache > /dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
cmake -S . -B build-sanitize -DCMAKE_BUILD_TYPE=Debug -DCMAKE_C_COMPILER=clang \
  -DCMAKE_CXX_COMPILER=clang++ "${launcher[@]}" -DGRANPACK_OPENMP=OFF -DGRANPACK_FUZZ=ON \
  -DCMAKE_CXX_FLAGS_DEBUG="$flags -fsanitize=fuzzer-no-link" >&2
cmake --build build-sanitize -j "$jobs" >&2
cd build-sanitize
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
ctest --output-on-failure -j "$jobs" --timeout 1800
