#!/bin/sh
# test_paraview.sh -- make test-paraview: a short PST's grains.pvd and
# bonds.pvd opened with ParaView's own reader (tests/paraview_check.py under
# pvbatch, offscreen), every time step checked against the run's snapshots.
# Needs Debian's paraview and python3-paraview (tools/deps.sh paraview,
# about 1 GB; 4.4 min to install on the development machine).
set -eu
cd "$(dirname "$0")/.."
PVBATCH=${PVBATCH:-pvbatch3.11}
command -v "$PVBATCH" >/dev/null 2>&1 || PVBATCH=pvbatch
OUT=$(mktemp -d /tmp/snowdem-paraview-XXXXXX)
# 0.6 m of column to 0.3 s: the four frames of the run's events (the onset
# at 0.11 s, the front at the far end at 0.13 s) and a dump every 50 ms
bin/pst run params/pst_default.ini --out "$OUT/run" --quiet --threads 1 \
    --set geometry.column_length=0.6 --set run.t_end=0.3 --set saw.start_x=-0.05 \
    --set output.vtk_interval=0.05 --set output.plots=off
status=0
"$PVBATCH" --force-offscreen-rendering tests/paraview_check.py "$OUT/run" >"$OUT/paraview.log" 2>&1 || status=$?
grep -v '^$' "$OUT/paraview.log" | tail -n 20
if [ "$status" -eq 0 ]; then
    echo "test-paraview: ok"
    rm -rf "$OUT"
else
    echo "test-paraview: FAILED (status $status; outputs kept in $OUT)"
fi
exit "$status"
