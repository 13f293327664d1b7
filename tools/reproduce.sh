#!/usr/bin/env bash
# tools/reproduce.sh [--quick] : run every parametric sweep of the paper
# (params/sweeps/*.ini) and draw every reproduction figure into plots/repro/.
#
#   tools/reproduce.sh           full sweeps  -> runs/reproduce/NAME/
#   tools/reproduce.sh --quick   quick sweeps -> runs/reproduce-quick/NAME/
#                                (every quick_stride-th value, t_end = quick_t_end)
#
# Each sweep is `bin/pst sweep FILE --jobs $JOBS [--quick] --out DIR/NAME`
# (NAME = the sweep file's basename, e.g. fig10a).  Runs already up to date are
# skipped by the runner (key = scene + --set list + bin/pst), so a second call
# only redraws.  Each sweep's results.csv is copied to plots/repro/NAME.csv,
# then every plots/repro_*.gp is run with gnuplot from the repository root.
# plots/repro/provenance.csv records the variant, exit status and wall time of
# each sweep of the last call; plots/repro/NAME_front.csv how far and when the
# weak-layer front went in each run (from the runs' analysis.csv, see front_table).
#
# Environment: JOBS (default 2), SWEEPS (space-separated basenames, default all),
# PST (default bin/pst), GNUPLOT (default gnuplot).
set -u
cd "$(dirname "$0")/.."

quick=""
variant=full
outroot=runs/reproduce
for a in "$@"; do
  case "$a" in
    --quick) quick="--quick"; variant=quick; outroot=runs/reproduce-quick ;;
    -h|--help) sed -n '2,20p' "$0"; exit 0 ;;
    *) echo "reproduce.sh: unknown argument '$a'" >&2; exit 2 ;;
  esac
done

JOBS=${JOBS:-2}
PST=${PST:-bin/pst}
GNUPLOT=${GNUPLOT:-gnuplot}
# headline sweeps first, so that an interrupted call still has them
order="fig10a fig15 case1 fig10c fig11d case2 fig10b_D fig10b_Dwl fig10d fig10e
       fig11e fig11f fig11a fig11b fig11c"
if [ -z "${SWEEPS:-}" ]; then
  SWEEPS=$order
  # any sweep file not in the list above is run at the end
  for f in params/sweeps/*.ini; do
    n=$(basename "$f" .ini)
    case " $(echo $SWEEPS) " in *" $n "*) ;; *) SWEEPS="$SWEEPS $n" ;; esac
  done
fi

# front_table DIR OUT: per run of a sweep, when and how far the weak-layer front
# went, from the run's own analysis.csv and summary.json (no new simulation):
# one row per row of results.csv: id, column_length_m, onset_time_s, wl_front_max_m, t_front_max_s,
# slab_fracture_time_s, front_reached_end (1 when the front got within 0.1 m of
# the column's far end, i.e. no arrest in the paper's sense), sf_after_front_end
# (1 when the first slab fracture came after the front had reached the end),
# crack_speed_valid (summary.json: 0 when the layer collapsed at once, a_c = 0).
front_table() {
  local dir=$1 out=$2 d id
  printf 'id,column_length_m,onset_time_s,wl_front_max_m,t_front_max_s,slab_fracture_time_s,front_reached_end,sf_after_front_end,crack_speed_valid\n' > "$out.tmp"
  # one row per row of results.csv, in its order (so that `paste -d,` joins them)
  for id in $(awk -F, 'NR > 1 { print $1 }' "$dir/results.csv"); do
    d=$dir/$id
    if [ ! -f "$d/summary.json" ] || [ ! -f "$d/analysis.csv" ]; then
      printf '%s,nan,nan,nan,nan,nan,nan,nan,nan\n' "$id" >> "$out.tmp"; continue
    fi
    awk -F, -v id="$id" -v sj="$d/summary.json" '
      BEGIN {
        L = "nan"; on = "nan"; sf = "nan"; cv = "nan"
        while ((getline line < sj) > 0) {
          if (L == "nan" && match(line, /"column_length_m": *[-0-9.eE+]+/)) { s = substr(line, RSTART, RLENGTH); sub(/.*: */, "", s); L = s }
          if (match(line, /"onset_time_s": *[-0-9.eE+a-z]+/)) { s = substr(line, RSTART, RLENGTH); sub(/.*: */, "", s); on = (s == "null" ? "nan" : s) }
          if (match(line, /"crack_speed_valid": *[a-z]+/)) { s = substr(line, RSTART, RLENGTH); sub(/.*: */, "", s); cv = (s == "true" ? 1 : 0) }
          if (match(line, /"slab_fracture_time_s": *[-0-9.eE+a-z]+/)) { s = substr(line, RSTART, RLENGTH); sub(/.*: */, "", s); sf = (s == "null" ? "nan" : s) }
        }
        close(sj); fmax = -1; tmax = "nan"; tend = "nan"
      }
      NR == 1 { for (i = 1; i <= NF; i++) { if ($i == "t_s") ct = i; if ($i == "wl_front_x_m") cf = i }; next }
      cf && $cf + 0 > fmax { fmax = $cf + 0; tmax = $ct }
      cf && L != "nan" && tend == "nan" && $cf + 0 >= L - 0.1 { tend = $ct }
      END {
        if (!cf) exit
        reached = (tend != "nan") ? 1 : 0
        after = (reached && sf != "nan" && sf + 0 > tend + 0) ? 1 : 0
        printf "%s,%s,%s,%g,%s,%s,%d,%d,%s\n", id, L, on, fmax, tmax, sf, reached, after, cv
      }' "$d/analysis.csv" >> "$out.tmp"
  done
  mv "$out.tmp" "$out"
}

if [ ! -x "$PST" ]; then
  echo "reproduce.sh: $PST missing: run 'make bin/pst' first" >&2; exit 2
fi
mkdir -p plots/repro "$outroot"

nsw=$(echo $SWEEPS | wc -w)
i=0 nfail=0
t_all0=$(date +%s)
prov=plots/repro/provenance.csv
pst_stamp=$(stat -c '%s bytes %y' "$PST" | cut -c1-40)
printf 'sweep,variant,exit_status,wall_s,out_dir,pst_binary\n' > "$prov.tmp"
for n in $SWEEPS; do
  i=$((i+1))
  f=params/sweeps/$n.ini
  if [ ! -f "$f" ]; then echo "[$i/$nsw] $n: no $f" >&2; nfail=$((nfail+1)); continue; fi
  echo "[$i/$nsw] $n ($variant): $PST sweep $f --jobs $JOBS $quick --out $outroot/$n" >&2
  t0=$(date +%s)
  "$PST" sweep "$f" --jobs "$JOBS" $quick --out "$outroot/$n"
  rc=$?
  t1=$(date +%s)
  printf '%s,%s,%d,%d,%s,%s\n' "$n" "$variant" "$rc" "$((t1-t0))" "$outroot/$n" "$pst_stamp" >> "$prov.tmp"
  if [ "$rc" -eq 130 ]; then echo "reproduce.sh: interrupted" >&2; mv "$prov.tmp" "$prov"; exit 130; fi
  [ "$rc" -ne 0 ] && { echo "[$i/$nsw] $n: pst sweep exit status $rc" >&2; nfail=$((nfail+1)); }
  if [ -f "$outroot/$n/results.csv" ]; then
    cp "$outroot/$n/results.csv" "plots/repro/$n.csv"
    front_table "$outroot/$n" "plots/repro/${n}_front.csv"
  fi
done
mv "$prov.tmp" "$prov"
t_all1=$(date +%s)
echo "reproduce.sh: $nsw sweeps ($variant), $nfail with failures, wall $((t_all1-t_all0)) s" >&2

# figures
nfig=0 nfigfail=0
for g in plots/repro_*.gp; do
  [ -f "$g" ] || continue
  nfig=$((nfig+1))
  if ! "$GNUPLOT" "$g" 2> "/tmp/reproduce.$$.gp.err"; then
    echo "reproduce.sh: gnuplot $g failed:" >&2; tail -3 "/tmp/reproduce.$$.gp.err" >&2
    nfigfail=$((nfigfail+1))
  fi
done
rm -f "/tmp/reproduce.$$.gp.err"
echo "reproduce.sh: $nfig figure scripts, $nfigfail failed -> plots/repro/*.png" >&2
[ "$nfail" -eq 0 ] && [ "$nfigfail" -eq 0 ]
