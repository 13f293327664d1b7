#!/bin/sh
# hard.sh -- `make test-hard`: the hard cases of params/hard/ in full (t_end of
# the defaults, 0.6 s), one thread each, two at a time; prints per case the
# energy-balance error, the grains out of the domain or not finite, and fails
# if any case breaks the rules of tests/test_hard.c with the balance error at
# the default dt_factor, |error| < 0.2 % (docs/MODEL.md section 14; test_hard.c
# runs at 0.5, where the first-order error allows 1 %).
set -u
cd "$(dirname "$0")/.." || exit 1
OUT=${HARD_OUT:-runs/hard}
mkdir -p "$OUT"
field() { sed -n "s/^  \"$2\": \([^,]*\),*$/\1/p" "$1/summary.json"; }
energy() { sed -n 's/^ *"balance_error": \([^,]*\),*$/\1/p' "$1/summary.json"; }
for f in params/hard/*.ini; do
    name=$(basename "$f" .ini)
    [ "$name" = dt_beyond ] && continue
    echo "$f $OUT/$name"
done | xargs -P 2 -n 2 sh -c 'bin/pst run "$0" --out "$1" --threads 1 --quiet --set output.plots=off \
    --set output.vtk_times= --set output.snapshot_times= 2>"$1.log" || echo "run $0 failed (see $1.log)"'
status=0
printf '%-16s %8s %9s %12s %9s %9s %8s\n' case grains wall_s energy_err nonfinite outside verdict
for f in params/hard/*.ini; do
    name=$(basename "$f" .ini)
    if [ "$name" = dt_beyond ]; then
        if bin/pst run "$f" --out "$OUT/$name" 2>"$OUT/$name.log"; then v=FAIL; status=1; else
            grep -q "dt_crit =" "$OUT/$name.log" && v="refused" || { v=FAIL; status=1; }; fi
        printf '%-16s %8s %9s %12s %9s %9s %8s\n' "$name" - - - - - "$v"
        continue
    fi
    d="$OUT/$name"
    e=$(energy "$d"); nf=$(field "$d" grains_nonfinite); no=$(field "$d" grains_outside_domain)
    v=$(awk -v e="$e" -v a="$nf" -v b="$no" 'BEGIN { print (e != "" && e+0 < 0.002 && e+0 > -0.002 && a == 0 && b == 0) ? "ok" : "FAIL" }')
    [ "$v" = ok ] || status=1
    printf '%-16s %8s %9s %12s %9s %9s %8s\n' "$name" "$(field "$d" particles)" "$(field "$d" wall_time_s | cut -c1-7)" \
        "$e" "$nf" "$no" "$v"
done
exit $status
