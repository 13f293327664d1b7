#!/usr/bin/env bash
# resolution.sh -- the model's answers against the grain radius (issue 18 item 4;
# docs/ACCURACY.md "Resolution").
#
#   tools/fidelity/resolution.sh OUTDIR [RADII]      (RADII default "0.01 0.007 0.005 0.0035")
#
# For each slab grain radius r the weak layer is refined with the slab
# (weak_layer.grain_radius = 0: r / 2; RES_WL_RADIUS = R keeps its grains at R
# metres instead) while its forms keep their size in metres (form width and
# pitch), `pst calibrate weak-layer` finds the layer's two strength constants
# again at that r, and two scenes run:
#   default  the default scene (case #1, rho = 250 kg/m^3, sigma_t = 10 kPa);
#   sf       case #1 at rho = RES_SF_DENSITY (default 175 kg/m^3), an arrest
#            scene: l* and the outcome;
# with the contact and weak-layer springs scaled with the slice (micro.c) and
# dt from the stable bound at each r.  Rows go to OUTDIR/resolution.csv (one
# per r and scene: the answers and the wall time).  Extra --set options for
# every run may follow in RES_SETS (e.g. "--set run.damping=0.2").
set -euo pipefail
cd "$(dirname "$0")/../.."
out=${1:?usage: resolution.sh OUTDIR [RADII]}
radii=${2:-0.01 0.007 0.005 0.0035}
pst=${PST:-bin/pst}
sfrho=${RES_SF_DENSITY:-175}
read -r -a extra <<< "${RES_SETS:-}"
mkdir -p "$out"
E() { awk -v r="$1" 'BEGIN { printf "%.10g", 1.873e5 * exp(0.0149 * r) }'; }
ST() { awk -v r="$1" 'BEGIN { printf "%.10g", 2.4e5 * (r / 917) ^ 2.44 }'; }
for r in $radii; do
    d="$out/r$r"
    mkdir -p "$d"
    base=(--set slab.grain_radius="$r" --set weak_layer.grain_radius="${RES_WL_RADIUS:-0}" "${extra[@]}")
    if [ ! -s "$d/calibration/calibration.json" ]; then
        "$pst" calibrate weak-layer params/pst_default.ini --out "$d/calibration" "${base[@]}" > "$d/calibration.txt" 2>&1 \
            || { echo "r = $r: calibration failed (see $d/calibration.txt)" >&2; continue; }
    fi
    ct=$(sed -n 's/.*"bond_tension_per_pa": *\([-0-9.eE+]*\).*/\1/p' "$d/calibration/calibration.json" | head -n 1)
    cs=$(sed -n 's/.*"bond_shear_per_pa": *\([-0-9.eE+]*\).*/\1/p' "$d/calibration/calibration.json" | head -n 1)
    cal=(--set weak_layer.bond_tension_per_pa="$ct" --set weak_layer.bond_shear_per_pa="$cs")
    quiet=(--set output.vtk_times= --set output.snapshot_times= --set output.plots=off --threads "${RES_THREADS:-1}" --quiet)
    [ -s "$d/default/summary.json" ] || "$pst" run params/pst_default.ini --out "$d/default" "${base[@]}" "${cal[@]}" "${quiet[@]}" \
        > "$d/default.log" 2>&1 || echo "r = $r: default scene failed" >&2
    [ -s "$d/sf/summary.json" ] || "$pst" run params/pst_default.ini --out "$d/sf" "${base[@]}" "${cal[@]}" "${quiet[@]}" \
        --set slab.density="$sfrho" --set slab.youngs_modulus="$(E "$sfrho")" --set slab.tensile_strength="$(ST "$sfrho")" \
        --set saw.mode=cut > "$d/sf.log" 2>&1 || echo "r = $r: arrest scene failed" >&2
done
python3 tools/fidelity/collect_resolution.py "$out" $radii
