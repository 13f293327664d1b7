#!/bin/sh
# advise_table.sh -- the outcome table behind `pst advise` and its regime map.
#
# Runs the two regime sweeps (params/sweeps/regime_psi0.ini, regime_psi23.ini:
# slab density x thickness x five weak-layer strengths at psi = 0 and 23 deg)
# with `bin/pst sweep` (up-to-date runs skipped), then writes
#   params/advise/arrest_table.csv   the table `pst advise` reads
#   plots/advise/regime_map.png      END / SF / ARR over r_c and slab, per density
# (with --quick: RUNDIR/arrest_table_quick.csv and plots/advise/regime_map_quick.png)
# Usage: tools/advise_table.sh [--quick] [--out RUNDIR] [--jobs N]
#   (default runs/reproduce, with --quick runs/reproduce-quick: the run directories
#   of make reproduce, so that its runs are reused; --jobs default 2)
set -eu
cd "$(dirname "$0")/.."
PST=bin/pst
quick="" out="" jobs=2
while [ $# -gt 0 ]; do
  case $1 in
    --quick) quick=--quick; shift ;;
    --out) out=$2; shift 2 ;;
    --jobs) jobs=$2; shift 2 ;;
    *) echo "advise_table.sh: unknown option '$1' (allowed: --quick, --out DIR, --jobs N)" >&2; exit 2 ;;
  esac
done
[ -n "$out" ] || { [ -n "$quick" ] && out=runs/reproduce-quick || out=runs/reproduce; }
[ -x "$PST" ] || { echo "advise_table.sh: $PST missing: run 'make bin/pst' first" >&2; exit 2; }
mkdir -p "$out" params/advise plots/advise
t0=$(date +%s)
status=0
"$PST" sweep params/sweeps/regime_psi0.ini params/sweeps/regime_psi23.ini --jobs "$jobs" --out "$out" $quick || status=$?

# base_num KEY: a key of the base scene (INI "key = value ; comment")
base_num() { sed -n "s/^$1 *= *\([0-9.eE+-]*\).*/\1/p" params/advise/base.ini | head -n 1; }

# --quick (a coarser grid) must not replace the shipped table: it writes beside its runs
if [ -n "$quick" ]; then table=$out/arrest_table_quick.csv png=plots/advise/regime_map_quick.png
else table=params/advise/arrest_table.csv png=plots/advise/regime_map.png; fi
{
  echo "# Outcome table for 'pst advise', written by tools/advise_table.sh ${quick:+(--quick)}"
  echo "# from runs in $out/ by $PST ($(stat -c '%s bytes, built %y' "$PST" | cut -c1-45)), $(date -u +%Y-%m-%dT%H:%MZ)"
  echo "# One simulated field PST per row (params/advise/base.ini): the saw at $(base_num speed) m/s pulled out at the onset;"
  echo "# critical_length_m is that run's a_c (nan: no crack ran on its own within the $(base_num stop_x) m cut);"
  echo "# outcome END / SF (propagation_distance_m = l*) / ARR (arrest_distance_m) / NONE (docs/MODEL.md section 13)."
  echo "# E, sigma_t from density (Eqs. 5-6); D_wl = 4 cm; wl_strength_over_load = sigma_c^WL / (rho g D cos psi);"
  echo "# crack_speed_mps is the weak-layer front's speed (docs/ACCURACY.md)."
  echo "# meta: base = params/advise/base.ini"
  echo "# meta: column_length_m = $(base_num column_length)"
  echo "# meta: max_cut_m = $(base_num stop_x)"
  echo "# meta: onset_gap_m = 0.1"
  echo "# meta: saw_speed_mps = $(base_num speed)"
  echo "slope_deg,density_kg_m3,thickness_m,wl_strength_over_load,outcome,critical_length_m,propagation_distance_m,arrest_distance_m,wl_front_at_slab_fracture_m,wl_front_max_m,crack_speed_mps,column_length_m,wl_compressive_strength_pa,status"
  for psi in 0 23; do
    d=$out/regime_psi$psi
    [ -f "$d/results.csv" ] || { echo "advise_table.sh: $d/results.csv missing" >&2; exit 3; }
    # results.csv columns by name (params/sweeps/README.md); K from the strength and the load
    awk -F, -v psi="$psi" -v L="$(base_num column_length)" '
      NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
      $c["status"] == "failed" || $c["status"] == "missing" { bad = 1; print "advise_table.sh: run " $1 " " $c["status"] > "/dev/stderr"; next }
      {
        rho = $c["slab.density"]; D = $c["slab.thickness"]; sc = $c["wl_compressive_strength_pa"]
        K = sc / (rho * 9.81 * D * cos(psi * 3.14159265358979 / 180))
        printf "%s,%s,%s,%.6g,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s\n", psi, rho, D, K, $c["outcome"], $c["critical_length_m"],
               $c["propagation_distance_m"], $c["arrest_distance_m"], $c["wl_front_at_slab_fracture_m"],
               $c["wl_front_max_m"], $c["crack_speed_wl_front_mps"], L, sc, $1
      }
      END { exit bad }' "$d/results.csv" || status=3
  done
} > "$table.tmp"
mv "$table.tmp" "$table"
gnuplot -e "table='$table'; png='$png'" plots/regime_map.gp
echo "advise_table.sh: $table, $png ($(( $(date +%s) - t0 )) s)"
exit $status
