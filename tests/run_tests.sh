#!/bin/sh
# run_tests.sh -- run every test binary given, then print one closing line
# "N passed, N failed" counting test cases (cmocka's own summaries are kept).
set -u
passed=0; failed=0; bad_bins=""
for t in "$@"; do
    out=$("$t" 2>&1); status=$?
    printf '%s\n' "$out"
    p=$(printf '%s\n' "$out" | sed -n 's/^\[  PASSED  \] \([0-9][0-9]*\) test.*/\1/p' | tail -n 1)
    f=$(printf '%s\n' "$out" | sed -n 's/^\[  FAILED  \] \([0-9][0-9]*\) test.*/\1/p' | tail -n 1)
    passed=$((passed + ${p:-0})); failed=$((failed + ${f:-0}))
    if [ "$status" -ne 0 ] && [ -z "$f" ]; then failed=$((failed + 1)); bad_bins="$bad_bins $t"; fi
done
[ -n "$bad_bins" ] && echo "crashed or failed without a summary:$bad_bins"
echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
