#!/bin/bash
# accuracy.sh -- `make accuracy` (docs/ACCURACY.md, "show what accuracy costs in
# time"): what each numerical choice does to the answers (a_c, c, l*, sigma_xx^m)
# and what it costs in wall time.  Runs everything from scratch into
# runs/accuracy/ (removed first), writes plots/accuracy_cost.csv and draws
# plots/accuracy_cost.png with plots/accuracy_cost.gp.  docs/ACCURACY.md has
# the results and what they recommend.
#
# One numerical choice is varied at a time, the others at their defaults, on two
# scenes: "default" (params/pst_default.ini) and "stiff" (the same with
# slab.density = 300, slab.youngs_modulus = 50e6).
#   dt_factor     run.dt_factor = 0.0125 0.025 0.05 0.1 0.25 0.5 0.75 1.0 (1.0 = the stable bound)
#   grain_radius  the slab's resolution: slab.grain_radius = $R_VALUES m (and
#                 $R_FINE m on the default scene), the weak layer the same at every r
#                 (5 mm grains, forms 5 cm wide every weak_layer.form_pitch = 0.06 m,
#                 a whole number of slab grains at r = 10, 6, 5 and 2.5 mm, so every
#                 top grain sits right under a slab grain; at r = 7 mm, the
#                 issue's middle value, run too, the tops bond at a slant and the
#                 layer's post-peak work changes by half, measured: that row
#                 measures the interface's geometry as much as the resolution),
#                 springs scaled with the
#                 slice's depth (src/scene/micro.c), the WL bond constants
#                 recalibrated for each radius with `pst calibrate weak-layer`
#                 (the interface bonds change with r: README, rerun it when the
#                 grain radius changes).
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
#   ACCURACY_R_VALUES  slab grain radii of the resolution study, both scenes ("0.01 0.007 0.006 0.005")
#   ACCURACY_R_FINE    finer radii on the default scene only ("0.0025": 64 times the cost of r = 1 cm)
#   ACCURACY_CSV    CSV written (plots/accuracy_cost.csv)
#   ACCURACY_PNG    picture drawn (plots/accuracy_cost.png)
# Without make:  make bin/pst && tools/accuracy.sh     (about 30 minutes on 2 cores, most of it r = 2.5 mm)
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
DT_VALUES="0.0125 0.025 0.05 0.1 0.25 0.5 0.75 1.0"
R_VALUES=${ACCURACY_R_VALUES:-"0.01 0.007 0.006 0.005"}
R_FINE=${ACCURACY_R_FINE:-"0.0025"}
WL_FIXED="--set weak_layer.form_pitch=0.06 --set weak_layer.grain_radius=0.005"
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
                  cargs="--set slab.grain_radius=$value $WL_FIXED"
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

# radii of a scene's resolution study
radii() { if [ "$1" = default ]; then echo "$R_VALUES $R_FINE"; else echo "$R_VALUES"; fi; }

# 1. weak-layer calibration for every grain radius
for scene in $SCENES; do
    sargs=$(scene_args "$scene") || exit 1
    for r in $(radii "$scene"); do
        cal="$OUT/$scene/calib_r$r"; mkdir -p "$cal"
        # shellcheck disable=SC2086
        "$PST" calibrate weak-layer "$SCENE" --out "$cal" --set slab.grain_radius=$r $WL_FIXED \
            $sargs >"$cal/stdout.txt" 2>&1 </dev/null
        if [ "$(calib "$cal" converged)" != true ]; then
            echo "accuracy: weak-layer calibration at r = $r m did not converge (see $cal/stdout.txt)" >&2; exit 1
        fi
    done
done

# 2. the runs, longest first so that the two lanes finish together
jobs_list() {
    for r in $R_FINE; do echo "default:grain_radius:$r"; done
    for scene in $SCENES; do echo "$scene:dt_factor:0.0125"; done
    for scene in $SCENES; do echo "$scene:dt_factor:0.025"; done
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
# raw.tsv: scene choice value a_c c l_star sigma wall outcome front h_c
num() { v=$(sed -n "/^  \"analysis\": {/,/^  }/s/^    \"$2\": \([^,]*\),*$/\1/p" "$1/summary.json" | head -n 1)
        case $v in ""|null|\"*) echo NaN ;; *) echo "$v" ;; esac; }
outcome() { sed -n '/^  "analysis": {/,/^  }/s/^    "outcome": "\([A-Z]*\)",*$/\1/p' "$1/summary.json" | head -n 1; }
raw="$OUT/raw.tsv"; : >"$raw"
for scene in $SCENES; do
    for choice in dt_factor grain_radius interval saw a_c noise; do
        case $choice in
        dt_factor) vals=$DT_VALUES ;; grain_radius) vals=$(radii "$scene") ;; interval) vals=$N_VALUES ;;
        saw) vals=$SAW_VALUES ;; a_c) vals="bisection inrun" ;; noise) vals=$NOISE_VALUES ;;
        esac
        for v in $vals; do
            d="$OUT/$scene/${choice}_$v"
            if [ "$choice:$v" = a_c:bisection ]; then
                ac=$(sed -n 's/^  "critical_length_bisection_m": \([^,]*\),*$/\1/p' "$d/critical.json")
                [ "$ac" = null ] && ac=NaN
                printf '%s\t%s\t%s\t%s\tNaN\tNaN\tNaN\t%s\t-\tNaN\tNaN\n' "$scene" "$choice" "$v" "$ac" "$(cat "$d/wall_s")" >>"$raw"
            elif [ "$choice" = a_c ]; then
                printf '%s\t%s\t%s\t%s\tNaN\tNaN\tNaN\t%s\t-\tNaN\tNaN\n' "$scene" "$choice" "$v" "$(num "$d" critical_length_m)" \
                    "$(sed -n 's/^  "wall_time_s": \([^,]*\),*$/\1/p' "$d/summary.json")" >>"$raw"
            else
                printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$scene" "$choice" "$v" "$(num "$d" critical_length_m)" \
                    "$(num "$d" crack_speed_mps)" "$(num "$d" propagation_distance_m)" "$(num "$d" sigma_xx_max_pa)" \
                    "$(sed -n 's/^  "wall_time_s": \([^,]*\),*$/\1/p' "$d/summary.json")" "$(outcome "$d")" \
                    "$(num "$d" crack_speed_wl_front_mps)" "$(num "$d" collapse_height_m)" >>"$raw"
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
{ n++; for (k = 1; k <= 11; k++) f[n, k] = $k
  key = $1 SUBSEP $2
  if ($2 == "saw" || $2 == "a_c") { if (refval($2, $3)) ref[key] = n }
  else if (!(key in ref) || $3 + 0 < f[ref[key], 3] + 0) ref[key] = n }
END {
    print "scene,choice,value,a_c_m,c_mps,l_star_m,sigma_xx_max_pa,wall_s,dev_a_c,dev_c,dev_l_star,dev_sigma,front_mps,h_c_m,dev_front,dev_h_c"
    for (i = 1; i <= n; i++) {
        q = ref[f[i, 1], f[i, 2]]
        dl = dev(f[i, 6], f[q, 6])
        if (f[i, 9] != "-" && f[q, 9] != "-" && (isnan(f[i, 6]) || isnan(f[q, 6])))
            dl = f[i, 9] == f[q, 9] ? 0 : 1   # END: compare the outcomes
        print f[i, 1], f[i, 2], f[i, 3], f[i, 4], f[i, 5], f[i, 6], f[i, 7], f[i, 8],
              dev(f[i, 4], f[q, 4]), dev(f[i, 5], f[q, 5]), dl, dev(f[i, 7], f[q, 7]),
              f[i, 10], f[i, 11], dev(f[i, 10], f[q, 10]), dev(f[i, 11], f[q, 11])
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
