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
passed=0; failed=0; xfail=0; bad_bins=""
for t in "$@"; do
    out=$("$t" 2>&1); status=$?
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
