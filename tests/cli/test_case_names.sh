#!/usr/bin/env bash
# Every doctest case runs under ctest: doctest_discover_tests makes one ctest entry per
# TEST_CASE name, and CMake splits a name at each ';' into two entries whose --test-case
# filters match no case (each "passes" with 0 cases run). Fails naming the cases whose
# name has a ';'.
# Usage: test_case_names.sh [PATH/TO/granpack]   (the binary is not used)
set -euo pipefail
cd "$(dirname "$0")/../.."
if bad=$(grep -nE 'TEST_CASE\("[^"]*;' tests/*.cpp); then
  echo "FAIL: TEST_CASE names with a ';' (ctest would run none of them):" >&2
  echo "$bad" >&2
  exit 1
fi
echo "test_case_names: ok"
