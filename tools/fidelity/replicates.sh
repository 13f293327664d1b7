#!/usr/bin/env bash
# replicates.sh -- the default scene of chosen designs again with the saw's
# start shifted by 1 and 2 micrometres (a physically irrelevant change of the
# initial state; docs/ACCURACY.md "noise"), so that the training score is
# compared as a mean over three runs rather than one (issue 18).
#
#   tools/fidelity/replicates.sh DOE_OUTDIR OUTDIR ID...
#
# Each ID is a design of a finished tools/fidelity/doe.sh run: its keys are
# read from DOE_OUTDIR/ID/default.ini (the [set] block) and its calibration
# from DOE_OUTDIR/ID/calibration/.  Rows go to OUTDIR/replicates.csv through
# tools/fidelity/collect.py's score.
set -euo pipefail
cd "$(dirname "$0")/../.."
doe=${1:?usage: replicates.sh DOE_OUTDIR OUTDIR ID...}
out=${2:?usage: replicates.sh DOE_OUTDIR OUTDIR ID...}
shift 2
pst=${PST:-bin/pst}
mkdir -p "$out"
for id in "$@"; do
    sets=()
    while IFS= read -r line; do
        case "$line" in *=*) k=${line%%=*}; v=${line#*=}; sets+=(--set "$(echo "$k" | tr -d ' ')=$(echo "$v" | sed 's/^ *//')");; esac
    done < <(sed -n '/^\[set\]/,/^\[vary\]/p' "$doe/$id/default.ini" | grep -v '^\[')
    for shift_um in 1 2; do
        x=$(awk -v s="$shift_um" 'BEGIN { printf "%.7f", -0.2 - s * 1e-6 }')
        d="$out/$id-shift$shift_um"
        [ -s "$d/summary.json" ] || "$pst" run params/pst_default.ini --out "$d" --threads 1 --quiet "${sets[@]}" \
            --set saw.start_x="$x" > "$d.log" 2>&1 || echo "$id shift $shift_um: failed (see $d.log)" >&2
    done
done
python3 tools/fidelity/collect.py --replicates "$doe" "$out" "$@"
