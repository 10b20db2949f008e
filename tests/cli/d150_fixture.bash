# Sourced by the CLI tests that run on the D packing of tests/data (n = 150, 10 kPa),
# with the granpack binary as $1 (not a test itself: tests/CMakeLists.txt runs cli/*.sh).
# Sets gp (the binary, made absolute), in (the state), tmp (a directory removed at exit)
# and fail (message on stderr, exit 1).
set -euo pipefail
gp=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
in="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/../data/D-n150-seed4-10kPa.gps"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
