#!/usr/bin/env bash
# tools/reproduce.sh [--quick] [--sweeps [NAME=]FILE ...] [--plots DIR] [--out RUNDIR]
# Runs the paper's parametric sweeps (params/sweeps/*.ini) and draws every
# reproduction figure into plots/repro/.
#
#   tools/reproduce.sh           full sweeps  -> runs/reproduce/NAME/
#   tools/reproduce.sh --quick   quick sweeps -> runs/reproduce-quick/NAME/
#                                (every quick_stride-th value, t_end = quick_t_end)
#   --sweeps [NAME=]FILE ...     run these sweep files instead (until the next
#                                option); NAME is the table name the figure
#                                scripts read (default: FILE's basename), e.g.
#                                fig15=tests/data/case1_reduced.ini.  Only the
#                                figure scripts that read one of these tables
#                                (DIR/NAME.csv) are drawn.
#   --plots DIR                  tables, provenance and figures go to DIR
#                                (default plots/repro)
#   --out RUNDIR                 sweep run directories RUNDIR/NAME/
#
# Each sweep is `bin/pst sweep FILE --jobs $JOBS [--quick] --out RUNDIR/NAME`.
# Runs already up to date are skipped by the runner (key = scene + --set list +
# bin/pst), so a second call only redraws.  Each sweep's results.csv is copied
# to DIR/NAME.csv, DIR/NAME_front.csv gets how far and when the weak-layer
# front went in each run (see front_table), DIR/provenance.csv the variant,
# exit status, wall time and sweep file of each sweep of the last call; then
# the figure scripts plots/repro_*.gp are run with gnuplot from the repository
# root as `gnuplot -e "dir='DIR'" plots/repro_X.gp` (each script's default dir
# is plots/repro).  Relative paths are taken from the caller's directory.
#
# Environment: JOBS (default 2), SWEEPS (space-separated basenames of
# params/sweeps/, default all; ignored with --sweeps), PST (default bin/pst),
# GNUPLOT (default gnuplot).
# Exit status: 0 all sweeps and figures done, 1 a sweep or a figure failed,
# 2 bad arguments or no bin/pst, 130 interrupted.
set -u
here=$(pwd)
cd "$(dirname "$0")/.."
root=$(pwd)
# a path given by the caller, relative to the caller's directory
from_caller() {
  case "$1" in
    /*) printf '%s' "$1" ;;
    *) if [ "$here" = "$root" ]; then printf '%s' "$1"; else printf '%s/%s' "$here" "$1"; fi ;;
  esac
}
usage() { sed -n '2,33p' "$0" | sed 's/^# \{0,1\}//'; }

quick=""
variant=full
outroot=""
plotdir=plots/repro
entries=""      # NAME=FILE, one per line
given=0         # 1 with --sweeps
while [ $# -gt 0 ]; do
  case "$1" in
    --quick) quick="--quick"; variant=quick; shift ;;
    --plots|--out)
      if [ $# -lt 2 ] || [ -z "$2" ]; then echo "reproduce.sh: $1 needs a directory" >&2; exit 2; fi
      case "$2" in *"'"*) echo "reproduce.sh: $1 '$2': no quotes in the path, please" >&2; exit 2 ;; esac
      if [ "$1" = --plots ]; then plotdir=$(from_caller "$2"); else outroot=$(from_caller "$2"); fi
      shift 2 ;;
    --sweeps)
      given=1; shift
      while [ $# -gt 0 ]; do
        case "$1" in --*) break ;; esac
        case "$1" in
          *=*) n=${1%%=*}; f=${1#*=} ;;
          *)   f=$1; n=$(basename "$1" .ini) ;;
        esac
        case "$n" in ''|*[!A-Za-z0-9_.-]*) echo "reproduce.sh: bad table name '$n' in '$1'" >&2; exit 2 ;; esac
        entries="$entries$n=$(from_caller "$f")
"
        shift
      done
      [ -n "$entries" ] || { echo "reproduce.sh: --sweeps needs at least one sweep file" >&2; exit 2; } ;;
    -h|--help) usage; exit 0 ;;
    *) echo "reproduce.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
[ -n "$outroot" ] || { [ -n "$quick" ] && outroot=runs/reproduce-quick || outroot=runs/reproduce; }

JOBS=${JOBS:-2}
PST=${PST:-bin/pst}
GNUPLOT=${GNUPLOT:-gnuplot}
if [ "$given" -eq 0 ]; then
  # headline sweeps first, so that an interrupted call still has them
  order="fig10a fig15 case1 fig10c fig11d case2 fig10b_D fig10b_Dwl fig10d fig10e
         fig11e fig11f fig11a fig11b fig11c"
  if [ -z "${SWEEPS:-}" ]; then
    SWEEPS=$order
    # any sweep file not in the list above is run at the end, except the
    # regime maps, which tools/advise_table.sh runs (make advise-table)
    for f in params/sweeps/*.ini; do
      n=$(basename "$f" .ini)
      case $n in regime_*) continue ;; esac
      case " $(echo $SWEEPS) " in *" $n "*) ;; *) SWEEPS="$SWEEPS $n" ;; esac
    done
  fi
  for n in $SWEEPS; do entries="$entries$n=params/sweeps/$n.ini
"; done
fi

# front_table DIR OUT: per run of a sweep, when and how far the weak-layer front
# went, from the run's own summary.json and analysis.csv (no new simulation):
# one row per row of results.csv, in its order (so that `paste -d,` joins them):
# id, column_length_m, onset_time_s, wl_front_max_m and t_front_max_s (the
# farthest front of analysis.csv and when), slab_fracture_time_s (first slab
# fracture, also after the collapse), front_reached_end (1 when the front got
# within analysis.onset_gap of the far end: summary.json's wl_front_end_time_s
# is set, i.e. no arrest in the paper's sense), sf_after_front_end (summary.json's
# slab_fracture_after_collapse: the first slab fracture came after that),
# crack_speed_valid (0 when the layer collapsed at once, a_c = 0).
# nan where a file or a field is missing (e.g. a summary.json of an older bin/pst).
front_table() {
  local dir=$1 out=$2 d id a
  printf 'id,column_length_m,onset_time_s,wl_front_max_m,t_front_max_s,slab_fracture_time_s,front_reached_end,sf_after_front_end,crack_speed_valid\n' > "$out.tmp"
  for id in $(awk -F, 'NR > 1 { print $1 }' "$dir/results.csv"); do
    d=$dir/$id
    if [ ! -f "$d/summary.json" ]; then
      printf '%s,nan,nan,nan,nan,nan,nan,nan,nan\n' "$id" >> "$out.tmp"; continue
    fi
    a=$d/analysis.csv; [ -f "$a" ] || a=/dev/null
    awk -F, -v id="$id" -v sj="$d/summary.json" '
      # first value of "key": in summary.json, "" when absent
      function jv(key,   s) { return (key in J) ? J[key] : "" }
      function num(s) { return (s == "" || s == "null") ? "nan" : s }
      function flag(s) { return s == "true" ? 1 : (s == "false" ? 0 : "nan") }
      BEGIN {
        n = split("column_length_m onset_time_s slab_fracture_time_s wl_front_end_time_s slab_fracture_after_collapse crack_speed_valid", K, " ")
        while ((getline line < sj) > 0)
          for (i = 1; i <= n; i++)
            if (!(K[i] in J) && match(line, "\"" K[i] "\": *[^,}]+")) {
              s = substr(line, RSTART, RLENGTH); sub(/^[^:]*: */, "", s); J[K[i]] = s
            }
        close(sj); fmax = "nan"; tmax = "nan"
      }
      NR == 1 { for (i = 1; i <= NF; i++) { if ($i == "t_s") ct = i; if ($i == "wl_front_x_m") cf = i }; next }
      cf && ct && (fmax == "nan" || $cf + 0 > fmax + 0) { fmax = $cf + 0; tmax = $ct }
      END {
        te = jv("wl_front_end_time_s")
        printf "%s,%s,%s,%s,%s,%s,%s,%s,%s\n", id, num(jv("column_length_m")), num(jv("onset_time_s")),
               fmax, tmax, num(jv("slab_fracture_time_s")), (te == "" ? "nan" : (te == "null" ? 0 : 1)),
               flag(jv("slab_fracture_after_collapse")), flag(jv("crack_speed_valid"))
      }' "$a" >> "$out.tmp"
  done
  mv "$out.tmp" "$out"
}

if [ ! -x "$PST" ]; then
  echo "reproduce.sh: $PST missing: run 'make bin/pst' first" >&2; exit 2
fi
mkdir -p "$plotdir" "$outroot" || exit 2

nsw=$(printf '%s' "$entries" | grep -c .)
i=0 nfail=0
t_all0=$(date +%s)
prov=$plotdir/provenance.csv
pst_stamp=$(stat -c '%s bytes %y' "$PST" | cut -c1-40)
printf 'sweep,variant,exit_status,wall_s,out_dir,pst_binary,sweep_file\n' > "$prov.tmp"
names=""
while IFS= read -r e <&3; do
  [ -n "$e" ] || continue
  n=${e%%=*} f=${e#*=}
  i=$((i+1))
  names="$names $n"
  if [ ! -f "$f" ]; then echo "[$i/$nsw] $n: no $f" >&2; nfail=$((nfail+1)); continue; fi
  echo "[$i/$nsw] $n ($variant): $PST sweep $f --jobs $JOBS $quick --out $outroot/$n" >&2
  t0=$(date +%s)
  "$PST" sweep "$f" --jobs "$JOBS" $quick --out "$outroot/$n" < /dev/null
  rc=$?
  t1=$(date +%s)
  printf '%s,%s,%d,%d,%s,%s,%s\n' "$n" "$variant" "$rc" "$((t1-t0))" "$outroot/$n" "$pst_stamp" "$f" >> "$prov.tmp"
  if [ "$rc" -eq 130 ]; then echo "reproduce.sh: interrupted" >&2; mv "$prov.tmp" "$prov"; exit 130; fi
  [ "$rc" -ne 0 ] && { echo "[$i/$nsw] $n: pst sweep exit status $rc" >&2; nfail=$((nfail+1)); }
  if [ -f "$outroot/$n/results.csv" ]; then
    cp "$outroot/$n/results.csv" "$plotdir/$n.csv"
    front_table "$outroot/$n" "$plotdir/${n}_front.csv"
  fi
done 3<<EOF_ENTRIES
$entries
EOF_ENTRIES
mv "$prov.tmp" "$prov"
t_all1=$(date +%s)
echo "reproduce.sh: $nsw sweeps ($variant), $nfail with failures, wall $((t_all1-t_all0)) s" >&2

# figures: all of them, or with --sweeps those reading one of the tables made
nfig=0 nfigfail=0
gperr=$(mktemp "${TMPDIR:-/tmp}/reproduce.XXXXXX") || exit 2
for g in plots/repro_*.gp; do
  [ -f "$g" ] || continue
  if [ "$given" -eq 1 ]; then
    use=0
    for n in $names; do grep -qF "/$n.csv" "$g" && use=1; done
    [ "$use" -eq 1 ] || continue
  fi
  nfig=$((nfig+1))
  if ! "$GNUPLOT" -e "dir='$plotdir'" "$g" 2> "$gperr"; then
    echo "reproduce.sh: gnuplot $g failed:" >&2; tail -3 "$gperr" >&2
    nfigfail=$((nfigfail+1))
  fi
done
rm -f "$gperr"
echo "reproduce.sh: $nfig figure scripts, $nfigfail failed -> $plotdir/*.png" >&2
[ "$nfail" -eq 0 ] && [ "$nfigfail" -eq 0 ]
