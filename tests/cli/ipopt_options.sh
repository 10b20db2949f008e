#!/usr/bin/env bash
# CLI: Ipopt reads no ./ipopt.opt (a stray options file must not change the force bounds)
# unless GRANPACK_IPOPT_OPTIONS names one; a file it cannot read is an error that says so.
source "$(dirname "$0")/d150_fixture.bash" "$1"
cd "$tmp"
printf "output_file ipopt.out\nfile_print_level 3\n" > ipopt.opt

"$gp" analyze "$in" --force-bounds 1 -q > plain.txt
[ -e ipopt.out ] && fail "Ipopt read ./ipopt.opt without GRANPACK_IPOPT_OPTIONS"
GRANPACK_IPOPT_OPTIONS=ipopt.opt "$gp" analyze "$in" --force-bounds 1 -q > opted.txt
[ -s ipopt.out ] || fail "GRANPACK_IPOPT_OPTIONS=ipopt.opt was not read"
# The file's output options change nothing of the bounds.
diff <(grep -A1 "^force bounds" plain.txt | tail -1) <(grep -A1 "^force bounds" opted.txt | tail -1) \
  || fail "the bounds differ with an output-only options file"
status=0
GRANPACK_IPOPT_OPTIONS=missing.opt "$gp" analyze "$in" --force-bounds 1 -q > /dev/null 2> err.txt || status=$?
[ $status -eq 1 ] || fail "an unreadable GRANPACK_IPOPT_OPTIONS must exit 1, got $status"
grep -q "GRANPACK_IPOPT_OPTIONS names missing.opt" err.txt || fail "message: $(cat err.txt)"
echo "ipopt_options: ok"
