#!/bin/sh
# bench.sh -- `make bench`: particle-steps per second of bin/pst on the default
# PST and on a long column, with 1 and 2 threads, and the cost of naming slab
# fracture.  A benchmark, not a test: it asserts nothing about speed.
# Particle-steps = mobile grains x time steps (settling included), over the
# wall time of settling + run (scene building and plots excluded).
set -u
cd "$(dirname "$0")/.." || exit 1
OUT=${BENCH_OUT:-runs/bench}
T_END=${BENCH_T_END:-0.3}
mkdir -p "$OUT"
field() { sed -n "s/^  \"$2\": \([^,]*\),*$/\1/p" "$1/summary.json"; }
run_case() { # name threads extra-args...
    name=$1; th=$2; shift 2
    dir="$OUT/$name-$th"
    bin/pst run params/pst_default.ini --out "$dir" --threads "$th" --quiet \
        --set output.plots=off --set output.vtk_times= --set output.snapshot_times= "$@" 2>/dev/null || {
        echo "bench: run $name failed" >&2; return 1; }
    printf '%-34s %7s %8s %9s %9s %12.3e\n' "$name" "$th" "$(field "$dir" particles_mobile)" \
        "$(field "$dir" steps)" "$(field "$dir" wall_time_s | cut -c1-6)" "$(field "$dir" particle_steps_per_second)"
}
echo "snowdem benchmark ($(nproc) cores; t_end = $T_END s of simulated time after settling)"
printf '%-34s %7s %8s %9s %9s %12s\n' scene threads grains steps wall_s pps
for th in 1 2; do run_case "default (case #1, L=2 m)" "$th" --set run.t_end="$T_END"; done
for th in 1 2; do run_case "long column (L=10 m, D=0.5 m)" "$th" --set run.t_end="$T_END" \
    --set geometry.column_length=10 --set slab.thickness=0.5; done
for th in 1 2; do run_case "default, slab fracture not named" "$th" --set run.t_end="$T_END" \
    --set effects.slab_fracture=off; done
for th in 1 2; do run_case "default, no saw (settle + rest)" "$th" --set run.t_end="$T_END" \
    --set effects.saw=off; done
for n in 1 10 100; do run_case "default, analyses every $n steps" 1 --set run.t_end="$T_END" \
    --set analysis.interval=$n; done
run_case "default, no analysis named" 1 --set run.t_end="$T_END" --set analysis.crack=off \
    --set analysis.stress=off --set analysis.arrest=off --set analysis.beam=off
s1=$(field "$OUT/long column (L=10 m, D=0.5 m)-1" particle_steps_per_second)
s2=$(field "$OUT/long column (L=10 m, D=0.5 m)-2" particle_steps_per_second)
awk -v a="$s1" -v b="$s2" 'BEGIN { if (a > 0) printf "2-thread speed-up on the long column: %.2f\n", b / a }'
