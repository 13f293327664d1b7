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
# each sweep of the last call.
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
