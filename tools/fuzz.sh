#!/usr/bin/env bash
# Runs each reader's libFuzzer harness (tests/fuzz) for SECONDS (default 30) from its
# seed corpus tests/fuzz/corpus/NAME, under ASan+UBSan; builds build-sanitize/ first if
# the harnesses are missing (tools/test.sh --sanitize). New inputs go to a scratch
# directory, not to the kept corpus; a crash leaves its input in fuzz-findings/ and fails.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-30}
harnesses=(gps xyz data dump cycle_json ensemble_json)
for name in "${harnesses[@]}"; do
  [ -x "build-sanitize/tests/fuzz/fuzz_$name" ] || { echo "fuzz.sh: build-sanitize lacks fuzz_$name: run bash tools/test.sh --sanitize" >&2; exit 1; }
done
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
mkdir -p fuzz-findings
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1}
for name in "${harnesses[@]}"; do
  echo "fuzz.sh: fuzz_$name for $seconds s from tests/fuzz/corpus/$name"
  mkdir -p "$scratch/$name"
  "build-sanitize/tests/fuzz/fuzz_$name" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
    -max_len=65536 -print_final_stats=1 -artifact_prefix="fuzz-findings/$name-" \
    "$scratch/$name" "tests/fuzz/corpus/$name" 2> "$scratch/$name.log" \
    || { tail -n 40 "$scratch/$name.log" >&2; echo "fuzz.sh: fuzz_$name found a failure (input in fuzz-findings/)" >&2; exit 1; }
  grep -E "stat::number_of_executed_units|stat::peak_rss_mb" "$scratch/$name.log" | sed "s/^/  /"
done
rmdir fuzz-findings 2> /dev/null || true
echo "fuzz.sh: no failure in ${#harnesses[@]} harnesses x $seconds s"
