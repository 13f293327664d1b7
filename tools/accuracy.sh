#!/bin/bash
# accuracy.sh -- `make accuracy` (SPEC section 8, "show what accuracy costs in
# time"): what each numerical choice does to the answers (a_c, c, l*, sigma_xx^m)
# and what it costs in wall time.  Runs everything from scratch into
# runs/accuracy/ (removed first), writes plots/accuracy_cost.csv and draws
# plots/accuracy_cost.png with plots/accuracy_cost.gp.  docs/ACCURACY.md has
# the results and what they recommend.
#
# One numerical choice is varied at a time, the others at their defaults, on two
# scenes: "default" (params/pst_default.ini) and "stiff" (the same with
# slab.density = 300, slab.youngs_modulus = 50e6).
#   dt_factor     run.dt_factor = 0.05 0.1 0.25 0.5 0.75 1.0 (1.0 = the stable bound)
#   grain_radius  slab.grain_radius = $R_VALUES m (was 0.02 0.01 0.0076923: 0.2/26, 13 rows, so D
#                 stays 0.2 m), D_wl = 0.04 m, WL bond constants recalibrated for
#                 each radius with `pst calibrate weak-layer` (README: rerun it when
#                 the grain radius changes).  r = 0.005 m cannot be run with
#                 D_wl = 0.04 m: the script checks that and writes why to
#                 runs/accuracy/<scene>/r0.005_check.txt (docs/ACCURACY.md).
#   interval      analysis.interval = 1 10 100 steps
#   saw           saw.mode = blade | cut
#   a_c           in-run onset detection (a default run) | `pst critical-length`
#                 (bisection on the saw's stop, tolerance 1 cm)
#   noise         not a numerical choice: the noise floor.  The default run with
#                 the saw's start shifted by 0, 1, 2, 3 micrometres (saw.start_x =
#                 -0.2 m - value): a physically irrelevant perturbation, so what
#                 it changes is the run's sensitivity to its initial state (chaos),
#                 the best agreement any other choice can show.
# Every run: --threads 1, run.t_end = ACCURACY_T_END (0.4 s: onset at 0.11 s,
# slab fracture at 0.17 s), no VTK, snapshots or PNGs (output cost out of the
# wall time).  The wall time is summary.json's wall_time_s (settling included);
# for critical-length, the elapsed time of the command.
#
# Deviations (CSV columns dev_*) are relative, (x - x_ref) / |x_ref|, from the
# most accurate setting of the same choice on the same scene: the smallest
# dt_factor, the smallest r, N = 1, blade for the saw (the cut row carries the
# difference cut - blade), the bisection for a_c, no shift for noise.  NaN where a quantity is not
# measured.  l* is NaN when the outcome is END (no slab fracture); dev_l_star is
# then 0 if the reference's outcome is END too and 1 (100 %) if the outcomes
# differ.
#
# Environment:
#   ACCURACY_OUT    run directory (runs/accuracy; removed and rebuilt)
#   ACCURACY_JOBS   runs side by side (2)
#   ACCURACY_T_END  simulated time after settling (0.4 s)
#   ACCURACY_R_VALUES  slab grain radii of the resolution study ("0.02 0.01")
#   ACCURACY_CSV    CSV written (plots/accuracy_cost.csv)
#   ACCURACY_PNG    picture drawn (plots/accuracy_cost.png)
# Without make:  make bin/pst && tools/accuracy.sh     (about 6 minutes on 2 cores)
set -u
SELF="$(cd "$(dirname "$0")" && pwd)/$(basename "$0")"
cd "$(dirname "$0")/.." || exit 1
OUT=${ACCURACY_OUT:-runs/accuracy}
JOBS=${ACCURACY_JOBS:-2}
T_END=${ACCURACY_T_END:-0.4}
CSV=${ACCURACY_CSV:-plots/accuracy_cost.csv}
PNG=${ACCURACY_PNG:-plots/accuracy_cost.png}
SCENE=params/pst_default.ini
SCENES="default stiff"
DT_VALUES="0.05 0.1 0.25 0.5 0.75 1.0"
# r < 0.01 m: the compliant weak layer (8e3 N/m) cannot be calibrated there (sigma_t^WL
# stops at 146-167 Pa for r = 0.0077-0.0087 m: the Lambda forms keep pitch 6 r at D_wl
# = 4 cm); ACCURACY_R_VALUES overrides the list
R_VALUES=${ACCURACY_R_VALUES:-"0.02 0.01"}
R_BAD=0.005
N_VALUES="1 10 100"
SAW_VALUES="blade cut"
NOISE_VALUES="0 1e-6 2e-6 3e-6"
PST="$OUT/pst"
NOOUT="--set output.plots=off --set output.vtk_times= --set output.snapshot_times="

scene_args() {
    case $1 in
    default) ;;
    stiff) echo "--set slab.density=300 --set slab.youngs_modulus=50e6" ;;
    *) echo "accuracy: unknown scene $1" >&2; return 1 ;;
    esac
}

# calibration constant KEY from a calibration.json
calib() { sed -n "s/^  \"$2\": \([^,]*\),*$/\1/p" "$1/calibration.json"; }
now() { date +%s.%N; }

# ---- one job: "scene:choice:value" (run by xargs, in parallel) ---------------
if [ "${1:-}" = "--job" ]; then
    IFS=: read -r scene choice value <<EOF
$2
EOF
    sargs=$(scene_args "$scene") || exit 1
    dir="$OUT/$scene/${choice}_$value"
    rm -rf "$dir"; mkdir -p "$dir"
    case $choice in
    dt_factor)    cargs="--set run.dt_factor=$value" ;;
    grain_radius) cal="$OUT/$scene/calib_r$value"
                  cargs="--set slab.grain_radius=$value --set weak_layer.thickness=0.04"
                  cargs="$cargs --set weak_layer.bond_tension_per_pa=$(calib "$cal" bond_tension_per_pa)"
                  cargs="$cargs --set weak_layer.bond_shear_per_pa=$(calib "$cal" bond_shear_per_pa)" ;;
    interval)     cargs="--set analysis.interval=$value" ;;
    saw)          cargs="--set saw.mode=$value" ;;
    a_c)          cargs= ;;
    noise)        cargs="--set saw.start_x=$(awk -v d="$value" 'BEGIN { printf "%.9f", -0.2 - d }')" ;;
    *) echo "accuracy: unknown choice $choice" >&2; exit 1 ;;
    esac
    if [ "$choice:$value" = "a_c:bisection" ]; then
        t0=$(now)
        # shellcheck disable=SC2086
        "$PST" critical-length "$SCENE" --threads 1 $sargs >"$dir/critical.json" 2>"$dir/stderr.txt" </dev/null
        rc=$?
        t1=$(now)
        awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.3f\n", b - a }' >"$dir/wall_s"
    else
        # shellcheck disable=SC2086
        "$PST" run "$SCENE" --out "$dir" --threads 1 --quiet --set run.t_end="$T_END" $NOOUT $sargs $cargs \
            </dev/null 2>"$dir/stderr.txt"
        rc=$?
    fi
    if [ $rc -ne 0 ]; then
        echo "accuracy: job $2 failed (status $rc):" >&2; cat "$dir/stderr.txt" >&2
        exit 255  # stops xargs
    fi
    echo "accuracy: done $2" >&2
    exit 0
fi

# ---- the study ------------------------------------------------------------------
t_start=$(now)
[ -x bin/pst ] || { echo "accuracy: no bin/pst (run make bin/pst first)" >&2; exit 1; }
rm -rf "$OUT"; mkdir -p "$OUT" || exit 1
# A private copy: others may relink bin/pst while the study runs.
cp bin/pst "$PST" || exit 1
echo "accuracy: $(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg 2>/dev/null), $JOBS runs side by side, t_end = $T_END s"

# 1. weak-layer calibration for every grain radius, and the r = 0.005 m check
for scene in $SCENES; do
    sargs=$(scene_args "$scene") || exit 1
    for r in $R_VALUES; do
        cal="$OUT/$scene/calib_r$r"; mkdir -p "$cal"
        # shellcheck disable=SC2086
        "$PST" calibrate weak-layer "$SCENE" --out "$cal" --set slab.grain_radius=$r --set weak_layer.thickness=0.04 \
            $sargs >"$cal/stdout.txt" 2>&1 </dev/null
        if [ "$(calib "$cal" converged)" != true ]; then
            echo "accuracy: weak-layer calibration at r = $r m did not converge (see $cal/stdout.txt)" >&2; exit 1
        fi
    done
    # r = 0.005 m: calibration and a 10-step settling, expected to fail (see the file)
    chk="$OUT/$scene/r${R_BAD}_check"; mkdir -p "$chk/calib" "$chk/settle"
    # shellcheck disable=SC2086
    "$PST" calibrate weak-layer "$SCENE" --out "$chk/calib" --set slab.grain_radius=$R_BAD $sargs \
        >"$chk/calib/stdout.txt" 2>&1 </dev/null
    # shellcheck disable=SC2086
    "$PST" run "$SCENE" --out "$chk/settle" --threads 1 --quiet $NOOUT $sargs --set slab.grain_radius=$R_BAD \
        --set effects.saw=off --set run.settle_time=3e-5 --set run.t_end=1e-5 >/dev/null 2>&1 </dev/null
    {
        echo "r = $R_BAD m, D_wl = 0.04 m, scene $scene"
        echo "calibrate weak-layer: converged = $(calib "$chk/calib" converged)," \
             "compressive strength $(calib "$chk/calib" compressive_strength_pa) Pa (target 750)," \
             "tensile $(calib "$chk/calib" tensile_strength_pa) Pa (target 600)"
        echo "30 us of settling and 10 us of run, saw off:" \
             "$(sed -n 's/^  "bonds_broken_weak_layer": \([0-9]*\),*$/\1/p' "$chk/settle/summary.json") weak-layer bonds broken" \
             "of $(sed -n 's/^  "bonds_initial": \([0-9]*\),*$/\1/p' "$chk/settle/summary.json") bonds, $(grep -c '^-0.000030,' "$chk/settle/breaks.csv" ||
             true) of them at the first step (t = -30 us)"
        echo "first breaks (t_s,bond,i,j,kind,mode,x_m,y_m):"
        sed -n 2,4p "$chk/settle/breaks.csv"
    } >"$OUT/$scene/r${R_BAD}_check.txt"
    sed 's/^/  /' "$OUT/$scene/r${R_BAD}_check.txt"
done

# 2. the runs, longest first so that the two lanes finish together
jobs_list() {
    for scene in $SCENES; do echo "$scene:dt_factor:0.05"; done
    for scene in $SCENES; do echo "$scene:a_c:bisection"; done
    for scene in $SCENES; do echo "$scene:dt_factor:0.1"; done
    for scene in $SCENES; do
        echo "$scene:dt_factor:0.25"; echo "$scene:interval:1"
        echo "$scene:dt_factor:0.5"; echo "$scene:interval:10"
        echo "$scene:saw:blade"; echo "$scene:saw:cut"; echo "$scene:a_c:inrun"
        echo "$scene:interval:100"; echo "$scene:dt_factor:0.75"; echo "$scene:dt_factor:1.0"
        for r in $R_VALUES; do echo "$scene:grain_radius:$r"; done
        for v in $NOISE_VALUES; do echo "$scene:noise:$v"; done
    done
}
t_runs=$(now)
jobs_list | xargs -P "$JOBS" -n 1 bash "$SELF" --job || { echo "accuracy: a run failed" >&2; exit 1; }
t_runs_end=$(now)

# 3. the table
# raw.tsv: scene choice value a_c c l_star sigma wall outcome
num() { v=$(sed -n "/^  \"analysis\": {/,/^  }/s/^    \"$2\": \([^,]*\),*$/\1/p" "$1/summary.json" | head -n 1)
        case $v in ""|null|\"*) echo NaN ;; *) echo "$v" ;; esac; }
outcome() { sed -n '/^  "analysis": {/,/^  }/s/^    "outcome": "\([A-Z]*\)",*$/\1/p' "$1/summary.json" | head -n 1; }
raw="$OUT/raw.tsv"; : >"$raw"
for scene in $SCENES; do
    for choice in dt_factor grain_radius interval saw a_c noise; do
        case $choice in
        dt_factor) vals=$DT_VALUES ;; grain_radius) vals=$R_VALUES ;; interval) vals=$N_VALUES ;;
        saw) vals=$SAW_VALUES ;; a_c) vals="bisection inrun" ;; noise) vals=$NOISE_VALUES ;;
        esac
        for v in $vals; do
            d="$OUT/$scene/${choice}_$v"
            if [ "$choice:$v" = a_c:bisection ]; then
                ac=$(sed -n 's/^  "critical_length_bisection_m": \([^,]*\),*$/\1/p' "$d/critical.json")
                [ "$ac" = null ] && ac=NaN
                printf '%s\t%s\t%s\t%s\tNaN\tNaN\tNaN\t%s\t-\n' "$scene" "$choice" "$v" "$ac" "$(cat "$d/wall_s")" >>"$raw"
            elif [ "$choice" = a_c ]; then
                printf '%s\t%s\t%s\t%s\tNaN\tNaN\tNaN\t%s\t-\n' "$scene" "$choice" "$v" "$(num "$d" critical_length_m)" \
                    "$(sed -n 's/^  "wall_time_s": \([^,]*\),*$/\1/p' "$d/summary.json")" >>"$raw"
            else
                printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$scene" "$choice" "$v" "$(num "$d" critical_length_m)" \
                    "$(num "$d" crack_speed_mps)" "$(num "$d" propagation_distance_m)" "$(num "$d" sigma_xx_max_pa)" \
                    "$(sed -n 's/^  "wall_time_s": \([^,]*\),*$/\1/p' "$d/summary.json")" "$(outcome "$d")" >>"$raw"
            fi
        done
    done
done
mkdir -p "$(dirname "$CSV")"
awk -F'\t' -v OFS=, '
function isnan(x) { return x == "NaN" || x == "" }
function dev(x, r) { if (isnan(x) || isnan(r) || r + 0 == 0) return "NaN"; return sprintf("%.4g", (x - r) / (r < 0 ? -r : r)) }
function refval(c, v) {  # is value v the reference of choice c?
    if (c == "saw") return v == "blade"
    if (c == "a_c") return v == "bisection"
    return 0
}
{ n++; for (k = 1; k <= 9; k++) f[n, k] = $k
  key = $1 SUBSEP $2
  if ($2 == "saw" || $2 == "a_c") { if (refval($2, $3)) ref[key] = n }
  else if (!(key in ref) || $3 + 0 < f[ref[key], 3] + 0) ref[key] = n }
END {
    print "scene,choice,value,a_c_m,c_mps,l_star_m,sigma_xx_max_pa,wall_s,dev_a_c,dev_c,dev_l_star,dev_sigma"
    for (i = 1; i <= n; i++) {
        q = ref[f[i, 1], f[i, 2]]
        dl = dev(f[i, 6], f[q, 6])
        if (f[i, 9] != "-" && f[q, 9] != "-" && (isnan(f[i, 6]) || isnan(f[q, 6])))
            dl = f[i, 9] == f[q, 9] ? 0 : 1   # END: compare the outcomes
        print f[i, 1], f[i, 2], f[i, 3], f[i, 4], f[i, 5], f[i, 6], f[i, 7], f[i, 8],
              dev(f[i, 4], f[q, 4]), dev(f[i, 5], f[q, 5]), dl, dev(f[i, 7], f[q, 7])
    }
}' "$raw" >"$CSV.tmp" && mv "$CSV.tmp" "$CSV" || exit 1
# outcomes beside the CSV, for the docs
awk -F'\t' '{ print $1, $2, $3, $9 }' "$raw" >"$OUT/outcomes.txt"

# 4. the picture
if command -v gnuplot >/dev/null 2>&1; then
    gnuplot -e "infile='$CSV'; outfile='$PNG'" plots/accuracy_cost.gp 2>"$OUT/plots.log" ||
        { echo "accuracy: gnuplot failed (see $OUT/plots.log)" >&2; exit 1; }
else
    echo "accuracy: gnuplot not found: $PNG not drawn" >&2
fi

t_end=$(now)
column -s, -t "$CSV" 2>/dev/null || cat "$CSV"
awk -v a="$t_start" -v b="$t_runs" -v c="$t_runs_end" -v d="$t_end" -v l="$(cut -d' ' -f1-3 /proc/loadavg 2>/dev/null)" 'BEGIN {
    printf "accuracy: total %.0f s (calibrations and checks %.0f s, runs %.0f s); load average at the end %s\n", d - a, b - a, c - b, l }'
echo "accuracy: wrote $CSV and $PNG (runs in $OUT)"
