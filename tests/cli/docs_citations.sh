#!/usr/bin/env bash
# The docs keep their house rules: every file under docs/bench and docs/figures is cited
# (by name) by a page of docs/, the README, or a script under tools/ or examples/; no
# .patch file is committed; no absolute path of one machine (/work, /root, /home, /tmp,
# /Users) appears in docs/ or tools/bench. Fails with the offending files listed.
# Usage: docs_citations.sh [PATH/TO/granpack]   (the binary is not used)
set -euo pipefail
cd "$(dirname "$0")/../.."
status=0
fail() { echo "FAIL: $*" >&2; status=1; }

# The text that may cite a file: the pages, the README, the scripts.
corpus=$(mktemp)
trap 'rm -f "$corpus"' EXIT
{
  find docs -name '*.md' -type f
  [ -f README.md ] && echo README.md
  find tools examples -type f \( -name '*.sh' -o -name '*.py' -o -name '*.cpp' -o -name '*.md' -o -name '*.txt' \) 2>/dev/null || true
} | sort -u > "$corpus"

uncited=()
while IFS= read -r f; do
  name=$(basename "$f")
  if ! xargs -d '\n' grep -qF -- "$name" < "$corpus"; then
    uncited+=("$f")
  fi
done < <(find docs/bench docs/figures -type f 2>/dev/null | sort)
if [ ${#uncited[@]} -gt 0 ]; then
  fail "cited by no page or script (cite them or git rm them):"
  printf '  %s\n' "${uncited[@]}" >&2
fi

patches=$(find . \( -name .git -o -name 'build*' \) -prune -o -name '*.patch' -type f -print)
if [ -n "$patches" ]; then
  fail "probe patches in the tree (history belongs in git): $patches"
fi

absolute=$(grep -rnE '(^|[^[:alnum:]_.~-])/(work|root|home|tmp|Users)/' docs tools/bench 2>/dev/null || true)
if [ -n "$absolute" ]; then
  fail "absolute paths of one machine (use paths relative to the checkout):"
  echo "$absolute" >&2
fi

[ $status -eq 0 ] && echo "docs citations: ok"
exit $status
