#!/bin/sh
# advise_table.sh -- the fracture-arrest regime map behind `pst advise`.
#
# Runs the two regime sweeps (params/sweeps/regime_psi0.ini, regime_psi23.ini:
# slab density x thickness at psi = 0 and 23 deg) with `bin/pst sweep` (both
# cores, up-to-date runs skipped), then writes
#   params/advise/arrest_table.csv   the table `pst advise` interpolates
#   plots/advise/regime_map.png      SF / END over density and thickness
# (with --quick: RUNDIR/arrest_table_quick.csv and plots/advise/regime_map_quick.png)
# Usage: tools/advise_table.sh [--quick] [--out RUNDIR]
#   (default runs/reproduce, with --quick runs/reproduce-quick: the run directories
#   of make reproduce, so that its runs are reused)
set -eu
cd "$(dirname "$0")/.."
PST=bin/pst
quick="" out=""
while [ $# -gt 0 ]; do
  case $1 in
    --quick) quick=--quick; shift ;;
    --out) out=$2; shift 2 ;;
    *) echo "advise_table.sh: unknown option '$1' (allowed: --quick, --out DIR)" >&2; exit 2 ;;
  esac
done
[ -n "$out" ] || { [ -n "$quick" ] && out=runs/reproduce-quick || out=runs/reproduce; }
[ -x "$PST" ] || { echo "advise_table.sh: $PST missing: run 'make bin/pst' first" >&2; exit 2; }
mkdir -p "$out" params/advise plots/advise
t0=$(date +%s)
status=0
"$PST" sweep params/sweeps/regime_psi0.ini params/sweeps/regime_psi23.ini --jobs 2 --out "$out" $quick || status=$?

# summary_num FILE KEY: the first number (or null -> nan) of "KEY": in a summary.json
summary_num() {
  sed -n "s/.*\"$2\": *\([^,}]*\).*/\1/p" "$1" | head -n 1 | sed 's/null/nan/; s/"//g'
}
# front_max DIR: the farthest WL front of a run (analysis.csv column wl_front_x_m)
front_max() {
  awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "wl_front_x_m") c = i; next }
           c && $c + 0 > m { m = $c + 0 } END { printf "%g", c ? m : "nan" }' "$1/analysis.csv" 2>/dev/null || printf nan
}

# --quick (a 3 x 3 grid) must not replace the shipped table: it writes beside its runs
if [ -n "$quick" ]; then table=$out/arrest_table_quick.csv png=plots/advise/regime_map_quick.png
else table=params/advise/arrest_table.csv png=plots/advise/regime_map.png; fi
{
  echo "# Fracture-arrest table for 'pst advise', written by tools/advise_table.sh ${quick:+(--quick)}"
  echo "# from runs in $out/ by $PST ($(stat -c '%s bytes, built %y' "$PST" | cut -c1-45)), $(date -u +%Y-%m-%dT%H:%MZ)"
  echo "# SF: the slab's tensile crack opened before the weak-layer front reached the far end (l* from the left end);"
  echo "# END: no arrest within column_length_m. crack_speed_mps is the weak-layer front's speed (the robust one,"
  echo "# docs/ACCURACY.md). E, sigma_t from density (SPEC 5); D_wl = 4 cm;"
  echo "# sigma_c^WL = wl_strength_over_load * rho g D cos(psi) (params/sweeps/regime_psi*.ini)."
  echo "# meta: base = params/advise/base.ini"
  echo "# meta: wl_strength_over_load = $(sed -n 's/^wl_strength_over_load *= *\([0-9.eE+-]*\).*/\1/p' params/sweeps/regime_psi0.ini)"
  echo "# meta: column_length_m = $(sed -n 's/^column_length *= *\([0-9.]*\).*/\1/p' params/advise/base.ini)"
  echo "slope_deg,density_kg_m3,thickness_m,outcome,propagation_distance_m,wl_front_max_m,crack_speed_mps,critical_length_m,column_length_m,wl_compressive_strength_pa,slab_fracture_after_collapse,status"
  for psi in 0 23; do
    d=$out/regime_psi$psi
    [ -f "$d/results.csv" ] || { echo "advise_table.sh: $d/results.csv missing" >&2; exit 3; }
    for id in $(awk -F, 'NR > 1 { print $1 }' "$d/results.csv"); do
      s=$d/$id/summary.json
      if [ ! -f "$s" ]; then echo "advise_table.sh: $s missing (failed run?)" >&2; status=3; continue; fi
      printf '%s,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s\n' "$psi" \
        "$(summary_num "$s" density)" "$(summary_num "$s" slab_thickness_m)" \
        "$(summary_num "$s" outcome)" "$(summary_num "$s" propagation_distance_m)" "$(front_max "$d/$id")" \
        "$(summary_num "$s" crack_speed_wl_front_mps)" "$(summary_num "$s" critical_length_m)" \
        "$(summary_num "$s" column_length_m)" "$(summary_num "$s" compressive_strength)" \
        "$(summary_num "$s" slab_fracture_after_collapse)" "$id"
    done
  done
} > "$table.tmp"
mv "$table.tmp" "$table"
gnuplot -e "table='$table'; png='$png'" plots/regime_map.gp
echo "advise_table.sh: $table, $png ($(( $(date +%s) - t0 )) s)"
exit $status
