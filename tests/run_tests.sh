#!/bin/sh
# run_tests.sh -- run every test binary given, then print one closing line
# "N passed, N failed, N expected failures" counting test cases (cmocka's own
# summaries are kept).  An expected failure is a cmocka SKIPPED test
# (testutil.h's tu_expected_failure, with its reason and issue): it counts
# neither as passed nor as failed.
#
# Load: libgomp's idle threads spin for a long time before they sleep, which
# on a busy machine steals the core a partner thread needs.  Unless a policy
# was chosen, the suite runs with OMP_WAIT_POLICY=passive (src/core/ompwait.h
# has the measurements); the test binaries that start teams set it too when
# run on their own, and set their thread counts themselves.
set -u
if [ -z "${GOMP_SPINCOUNT:-}" ] && [ -z "${OMP_WAIT_POLICY:-}" ]; then
    OMP_WAIT_POLICY=passive
    export OMP_WAIT_POLICY
fi
# Binaries run side by side, TEST_JOBS at a time (default: the number of
# cores); each one's output is kept apart and printed in the order given.
jobs=${TEST_JOBS:-$(nproc 2>/dev/null || echo 1)}
tmp=$(mktemp -d "${TMPDIR:-/tmp}/snowdem-tests.XXXXXX") || exit 1
trap 'rm -rf "$tmp"' EXIT
i=0
for t in "$@"; do i=$((i + 1)); printf '%s %s\n' "$i" "$t"; done |
    xargs -P "$jobs" -L 1 sh -c '"$2" >"$0/$1.out" 2>&1; echo $? >"$0/$1.rc"' "$tmp"
passed=0; failed=0; xfail=0; bad_bins=""
i=0
for t in "$@"; do
    i=$((i + 1))
    out=$(cat "$tmp/$i.out" 2>/dev/null); status=$(cat "$tmp/$i.rc" 2>/dev/null || echo 1)
    printf '%s\n' "$out"
    p=$(printf '%s\n' "$out" | sed -n 's/^\[  PASSED  \] \([0-9][0-9]*\) test.*/\1/p' | tail -n 1)
    f=$(printf '%s\n' "$out" | sed -n 's/^\[  FAILED  \] \([0-9][0-9]*\) test.*/\1/p' | tail -n 1)
    x=$(printf '%s\n' "$out" | sed -n 's/^\[  SKIPPED \] \([0-9][0-9]*\) test(s), listed below.*/\1/p' | tail -n 1)
    passed=$((passed + ${p:-0})); failed=$((failed + ${f:-0})); xfail=$((xfail + ${x:-0}))
    if [ "$status" -ne 0 ] && [ -z "$f" ]; then failed=$((failed + 1)); bad_bins="$bad_bins $t"; fi
done
[ -n "$bad_bins" ] && echo "crashed or failed without a summary:$bad_bins"
echo "$passed passed, $failed failed, $xfail expected failures"
[ "$failed" -eq 0 ]
