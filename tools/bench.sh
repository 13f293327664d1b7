#!/bin/sh
# bench.sh -- `make bench`: how fast bin/pst runs.  A benchmark, not a test: it
# asserts nothing about speed and exits 0 unless a run fails.
#
# Particle-steps = mobile grains x time steps (settling included), over the
# wall time of settling + run (scene building and plots excluded); the numbers
# are particle_steps_per_second, steps, wall_time_s and timers_s of each run's
# summary.json.  Tables:
#   1. the peer-comparison scene params/bench/slab_500x20.ini (issue #6) with
#      1 and 2 threads, the 2-thread speed-up, and the same scene naming fewer
#      effects;  1b. where its time goes (timers_s per stage);
#   2. cost per particle-step against the column length L (grain count), with
#      the same particle-step count in every run (t_end = BENCH_SLAB_T x 10 m / L);
#   3. memory: peak resident set size per grain (all grains, fixed included);
#   4. the default PST (1 and 2 threads, slab fracture named or not, no saw,
#      analyses every 1/10/100 steps or none) and a long column;
#   5. flat memory: peak RSS per grain of the default PST at L = 10 m with
#      t_end = 0.6 s and 6 s (every output row streams to disk; target: within
#      10 %), at run.dt_factor BENCH_MEM_DT_FACTOR;
#   6. issue #13's targets side by side: the bench scene on 1 and 2 threads
#      (and LAMMPS on 2 MPI ranks, when `lmp` and `mpirun` are installed:
#      tools/lammps_slab.in), the default PST as shipped on 1 thread (and the
#      same with BENCH_REF, an older pst, for the ratio), the cost per
#      particle-step at L = 2, 10, 20 m, and params/hard/long_column.ini with
#      1 and 2 threads while a competing CPU-bound process (started here, and
#      ended by its pid on every exit path) keeps a core busy.
# Scenes under 1000 mobile grains run on one thread whatever --threads says
# (README "Threads"): the "used" column is the team size the run reports.
# Timings are distorted by anything else running: the load average is printed
# before and after (the benchmark's own runs count in it), and a time whose run
# shared the machine with other processes (> 1/4 core on average, from
# /proc/stat less the run's own CPU time) carries a '*'.
#
# Environment:
#   BENCH_OUT      output directory (runs/bench)
#   BENCH_T_END    simulated time of the default-scene runs after settling (0.3 s)
#   BENCH_DT_FACTOR  run.dt_factor of the default-scene runs (0.5, the value the
#                  table was first measured with, so the step count and the run
#                  time stay put when the scene's own dt_factor changes; empty:
#                  the scene's own)
#   BENCH_SLAB_T   simulated time of the slab_500x20 runs at L = 10 m (0.2 s)
#   BENCH_REPEAT   runs per row, the fastest kept (1; use 3 on a noisy machine)
#   BENCH_TABLES   which tables to run, e.g. "1 2 3" (all: "1 2 3 4 5 6")
#   BENCH_MEM_DT_FACTOR  run.dt_factor of table 5 (0.5: about 2.5 min for the 6 s run)
#   BENCH_RSS      auto | time (/usr/bin/time -f %M) | proc (poll VmHWM) | off
#   BENCH_REF      an older bin/pst: table 6 also runs the default PST with it
#   BENCH_LOAD_T   t_end of the long-column runs under load in table 6 (0.15 s)
#   BENCH_LAMMPS   auto | off (table 6's LAMMPS run)
#   BENCH_SHIPPED_SET  extra --set arguments of table 6's default PST (none: as shipped)
# Two threads are the team pst runs by default, 1 or 2 per segment of the run
# as measured (src/engine/schedule.h); the summary's team.steps_multi says how many
# steps the 2-thread team ran ("2-thr share" columns).
set -u
cd "$(dirname "$0")/.." || exit 1
OUT=${BENCH_OUT:-runs/bench}
T_END=${BENCH_T_END:-0.3}
DT_FACTOR=${BENCH_DT_FACTOR-0.5}
SLAB_T=${BENCH_SLAB_T:-0.2}
REPEAT=${BENCH_REPEAT:-1}
TABLES=${BENCH_TABLES:-1 2 3 4 5 6}
MEM_DT_FACTOR=${BENCH_MEM_DT_FACTOR:-0.5}
RSS=${BENCH_RSS:-auto}
REF=${BENCH_REF:-}
LOAD_T=${BENCH_LOAD_T:-0.15}
LAMMPS=${BENCH_LAMMPS:-auto}
SLAB=params/bench/slab_500x20.ini
DEFAULT=params/pst_default.ini
NOOUT="--set output.plots=off --set output.vtk_times= --set output.snapshot_times="
mkdir -p "$OUT"
status=0
# Run a private copy: others may relink bin/pst while the benchmark runs.
PST="$OUT/pst"
cp bin/pst "$PST" || { echo "bench: no bin/pst (make bin/pst)" >&2; exit 1; }

if [ "$RSS" = auto ]; then
    if [ -x /usr/bin/time ] && /usr/bin/time -f %M true >/dev/null 2>&1; then RSS="time"
    elif [ -r /proc/self/status ] && grep -q '^VmHWM:' /proc/self/status; then RSS=proc
    else RSS=off; fi
fi

want() { case " $TABLES " in *" $1 "*) return 0 ;; esac; return 1; }
field() { sed -n "s/^  \"$2\": \([^,]*\),*$/\1/p" "$1/summary.json"; }
timer() { sed -n '/^  "timers_s": {/,/^  }/p' "$1/summary.json" | sed -n "s/^    \"$2\": *\([0-9.eE+-]*\).*/\1/p"; }
loadavg() { cut -d' ' -f1-3 /proc/loadavg 2>/dev/null || uptime | sed 's/.*load average: //'; }
# '*' after a time: other processes used more than a quarter of a core on
# average during that run (measured, see measure), so the time is suspect.
busy() { awk -v o="$(cat "$1/others" 2>/dev/null)" 'BEGIN { print (o != "" && o > 0.25 ? "*" : " ") }'; }
HZ=$(getconf CLK_TCK 2>/dev/null || echo 100)
# busy CPU seconds of the whole machine (all cores) and the uptime, for measure
cpu_snap() {
    awk -v hz="$HZ" 'NR == 1 { printf "%.2f ", ($2 + $3 + $4 + $7 + $8 + $9) / hz }' /proc/stat 2>/dev/null
    cut -d' ' -f1 /proc/uptime 2>/dev/null
}
# children's user + system seconds from the output of the `times` builtin
child_cpu() { sed -n 2p "$1" | awk '{ t = 0; for (k = 1; k <= 2; k++) { split($k, a, "m"); t += 60 * a[1] + a[2] } print t }'; }

# Run "$@" with the peak RSS (kB) written to $RSS_FILE (empty if not measured)
# and, in $OTHERS_FILE, the cores other processes kept busy meanwhile on
# average: (busy CPU time of the machine - CPU time of the run) / wall time.
measure() {
    c0=$(cpu_snap); times >"$OTHERS_FILE.t0"
    measure_rss "$@"; rc=$?
    times >"$OTHERS_FILE.t1"; c1=$(cpu_snap)
    echo "$c0 $c1 $(child_cpu "$OTHERS_FILE.t0") $(child_cpu "$OTHERS_FILE.t1")" |
        awk '$4 > $2 { o = ($3 - $1 - ($6 - $5)) / ($4 - $2); printf "%.2f\n", (o > 0 ? o : 0) }' >"$OTHERS_FILE"
    rm -f "$OTHERS_FILE.t0" "$OTHERS_FILE.t1"
    return $rc
}
measure_rss() {
    case $RSS in
    time)
        /usr/bin/time -f %M -o "$RSS_FILE" "$@"; rc=$?
        tail -n 1 "$RSS_FILE" | grep -q '^[0-9][0-9]*$' || : >"$RSS_FILE"
        return $rc ;;
    proc) # poll VmHWM (the kernel's peak RSS) until the process exits
        "$@" & pid=$!
        hwm=
        while st=$(sed -n 's/^State:[[:space:]]*\(.\).*/\1/p' "/proc/$pid/status" 2>/dev/null) &&
              [ -n "$st" ] && [ "$st" != Z ]; do
            v=$(sed -n 's/^VmHWM:[[:space:]]*\([0-9]*\) kB/\1/p' "/proc/$pid/status" 2>/dev/null)
            [ -n "$v" ] && hwm=$v
            sleep 0.1
        done
        wait "$pid"; rc=$?
        echo "$hwm" >"$RSS_FILE"
        return $rc ;;
    *)  : >"$RSS_FILE"; "$@" ;;
    esac
}

# bench_run DIR SCENE THREADS extra-args...: BENCH_REPEAT runs of the scene,
# the one with the most particle-steps per second left in DIR.
bench_run() {
    dir=$1; scene=$2; th=$3; shift 3
    rm -rf "$dir"
    r=0
    while [ "$r" -lt "$REPEAT" ]; do
        r=$((r + 1))
        try="$dir.try"
        rm -rf "$try"; mkdir -p "$try"
        RSS_FILE="$try.rss"; OTHERS_FILE="$try.others"
        # shellcheck disable=SC2086
        measure "$PST" run "$scene" --out "$try" --threads "$th" --quiet ${RUN_OUTS-$NOOUT} "$@" </dev/null 2>"$try.err" || {
            echo "bench: run $dir failed:" >&2; cat "$try.err" >&2; status=1
            rm -rf "$try" "$try.err" "$RSS_FILE" "$OTHERS_FILE"; return 1; }
        mv "$try.err" "$try/stderr.txt"; mv "$RSS_FILE" "$try/rss_kb"; mv "$OTHERS_FILE" "$try/others"
        if [ ! -f "$dir/summary.json" ] ||
           awk -v a="$(field "$try" particle_steps_per_second)" -v b="$(field "$dir" particle_steps_per_second)" \
               'BEGIN { exit !(a > b) }'; then
            rm -rf "$dir"; mv "$try" "$dir"
        else
            rm -rf "$try"
        fi
    done
}
pps() { field "$1" particle_steps_per_second; }
stages() { sed -n 's/^  "stages": "\(.*\)",*$/\1/p' "$1/summary.json"; }
ok() { [ -f "$1/summary.json" ]; }

echo "snowdem benchmark: $(nproc) cores ($(sed -n 's/^model name[[:space:]]*: //p' /proc/cpuinfo 2>/dev/null | head -n 1))"
echo "load average at start: $(loadavg); best of $REPEAT run(s) per row; peak RSS: $RSS"
echo "(* after a time: other processes kept more than 1/4 core busy during that run; its timing is suspect)"

# ---- 1. peer-comparison scene -------------------------------------------------
# case|extra args (effects.damping also selects the undamped bond kernel)
SLAB_ROWS="full|
contacts=off|--set effects.contacts=off
friction=off|--set effects.friction=off
damping=off|--set effects.damping=off
gravity=off|--set effects.gravity=off
bonds only, undamped|--set effects.contacts=off --set effects.damping=off --set effects.gravity=off"
if want 1 || want 2; then
    for th in 1 2; do bench_run "$OUT/slab-full-$th" "$SLAB" "$th" --set run.t_end="$SLAB_T"; done
fi
if want 1; then
    echo
    echo "== 1. slab_500x20 ($(field "$OUT/slab-full-1" particles_mobile) mobile grains, $(field "$OUT/slab-full-1" bonds_initial)" \
        "bonds), t_end = $SLAB_T s: effects named, 1 and 2 threads"
    printf '%-22s %-38s %6s %8s %10s %8s %10s %8s\n' case stages steps wall1_s pps_1thr wall2_s pps_2thr speedup
    while IFS='|' read -r name args; do
        tag=$(echo "$name" | tr -c 'a-z0-9\n' '_')
        if [ "$name" != full ]; then
            # shellcheck disable=SC2086
            for th in 1 2; do bench_run "$OUT/slab-$tag-$th" "$SLAB" "$th" --set run.t_end="$SLAB_T" $args; done
        fi
        d1="$OUT/slab-$tag-1"; d2="$OUT/slab-$tag-2"
        if ! ok "$d1" || ! ok "$d2"; then continue; fi
        printf '%-22s %-38s %6s %7.2f%s %10.3e %7.2f%s %10.3e %8.2f\n' "$name" "$(stages "$d1")" "$(field "$d1" steps)" \
            "$(field "$d1" wall_time_s)" "$(busy "$d1")" "$(pps "$d1")" "$(field "$d2" wall_time_s)" "$(busy "$d2")" \
            "$(pps "$d2")" "$(awk -v a="$(pps "$d1")" -v b="$(pps "$d2")" 'BEGIN { print (a > 0 ? b / a : 0) }')"
    done <<ROWS
$SLAB_ROWS
ROWS
    echo "   targets (issue #6, full physics): >= 1.6e7 pps on 1 thread, >= 3.0e7 on 2, speed-up >= 1.8"

    echo
    echo "== 1b. slab_500x20 full physics: time per stage (timers_s; ns per particle-step; 2 threads: primary thread, barrier waits included)"
    printf '%-8s' threads
    for st in neighbours contacts bonds gather integrate output; do printf ' %16s' "$st"; done
    printf ' %10s\n' "sum ns/ps"
    for th in 1 2; do
        d="$OUT/slab-full-$th"; ok "$d" || continue
        ps=$(awk -v n="$(field "$d" particles_mobile)" -v s="$(field "$d" steps)" 'BEGIN { print n * s }')
        printf '%-8s' "$th"
        tot=0
        for st in neighbours contacts bonds gather integrate output; do
            t=$(timer "$d" "$st"); t=${t:-0}
            printf ' %7.3fs %5.1fns' "$t" "$(awk -v t="$t" -v p="$ps" 'BEGIN { print 1e9 * t / p }')"
            tot=$(awk -v a="$tot" -v t="$t" 'BEGIN { print a + t }')
        done
        printf ' %10.1f\n' "$(awk -v t="$tot" -v p="$ps" 'BEGIN { print 1e9 * t / p }')"
    done
fi

# ---- 2. cost against grain count ------------------------------------------------
LS="2 5 10 20"
if want 2; then
    for L in $LS; do
        [ "$L" = 10 ] && continue # the table-1 runs
        t=$(awk -v L="$L" -v T="$SLAB_T" 'BEGIN { printf "%.6g", T * 10 / L }')
        for th in 1 2; do
            bench_run "$OUT/slab-L$L-$th" "$SLAB" "$th" --set geometry.column_length="$L" --set run.t_end="$t"
        done
    done
fi
Ldir() { if [ "$1" = 10 ]; then echo "$OUT/slab-full-$2"; else echo "$OUT/slab-L$1-$2"; fi; }
nsps() { awk -v p="$(pps "$1")" 'BEGIN { if (p > 0) printf "%.2f", 1e9 / p; else print 0 }'; }
if want 2; then
    echo
    echo "== 2. slab_500x20: cost per particle-step against column length (same particle-steps per run: t_end = $SLAB_T s x 10 m / L)"
    echo "   ('used': the team size asked for; under 1000 mobile grains pst runs one thread)"
    printf '%6s %8s %7s | %11s %7s | %4s %11s %7s\n' L_m grains steps ns/ps_1thr vs_L10 used ns/ps_2thr vs_L10
    r1=$(nsps "$(Ldir 10 1)"); r2=$(nsps "$(Ldir 10 2)")
    for L in $LS; do
        d1=$(Ldir "$L" 1); d2=$(Ldir "$L" 2)
        if ! ok "$d1" || ! ok "$d2"; then continue; fi
        a=$(nsps "$d1"); b=$(nsps "$d2")
        printf '%6s %8s %7s | %10s%s %7.3f | %4s %10s%s %7.3f\n' "$L" "$(field "$d1" particles_mobile)" "$(field "$d1" steps)" \
            "$a" "$(busy "$d1")" "$(awk -v a="$a" -v r="$r1" 'BEGIN { print (r > 0 ? a / r : 0) }')" \
            "$(field "$d2" threads)" "$b" "$(busy "$d2")" "$(awk -v a="$b" -v r="$r2" 'BEGIN { print (r > 0 ? a / r : 0) }')"
    done
    echo "   target (issue #6): flat within 15 % (0.85 .. 1.15 of L = 10 m) from L = 2 to 20 m; issue #13: L = 20 m within 10 % of L = 2 m (table 6)"
fi

# ---- 3. memory per grain --------------------------------------------------------
# Short runs (t_end = 0.01 s): the peak is the simulation state (output rows
# stream to disk and do not add to it: table 5).
MEM_T=0.01
if want 3; then
    echo
    if [ "$RSS" = off ]; then
        echo "== 3. memory per grain: skipped (BENCH_RSS=off, or neither /usr/bin/time nor /proc/PID/status VmHWM available)"
    else
        for L in $LS; do bench_run "$OUT/mem-L$L" "$SLAB" 1 --set geometry.column_length="$L" --set run.t_end="$MEM_T"; done
        echo "== 3. slab_500x20: peak resident set size per grain (all grains incl. fixed; RSS by $RSS; 1 thread, t_end = $MEM_T s)"
        printf '%6s %8s %8s %10s %14s %18s\n' L_m grains bonds peak_kB bytes/grain marginal_B/grain
        pk=; pn=
        for L in $LS; do
            d="$OUT/mem-L$L"; ok "$d" || continue
            n=$(field "$d" particles); kb=$(cat "$d/rss_kb" 2>/dev/null)
            [ -n "$kb" ] || continue
            marg=$(awk -v k="$kb" -v n="$n" -v pk="$pk" -v pn="$pn" \
                'BEGIN { if (pk != "" && n > pn) printf "%.0f", 1024 * (k - pk) / (n - pn); else print "-" }')
            printf '%6s %8s %8s %10s %14.0f %18s\n' "$L" "$n" "$(field "$d" bonds_initial)" "$kb" \
                "$(awk -v k="$kb" -v n="$n" 'BEGIN { print 1024 * k / n }')" "$marg"
            pk=$kb; pn=$n
        done
        echo "   target: < 1 KiB (1024 B) per grain; marginal = growth of the peak RSS from the previous row per added grain"
        d="$OUT/slab-full-1"; d0="$OUT/mem-L10"
        if ok "$d" && ok "$d0" && [ -s "$d/rss_kb" ] && [ -s "$d0/rss_kb" ] &&
           awk -v a="$SLAB_T" -v b="$MEM_T" 'BEGIN { exit !(a > b) }'; then
            echo "   the L = 10 m run of table 1 (t_end = $SLAB_T s) peaks at $(cat "$d/rss_kb") kB:" \
                "$(( $(cat "$d/rss_kb") - $(cat "$d0/rss_kb") )) kB more (the contact list and buffers of a longer run; output rows stream to disk: table 5)"
        fi
    fi
fi

# ---- 4. default scene -----------------------------------------------------------
run_case() { # name threads extra-args...
    name=$1; th=$2; shift 2
    dir="$OUT/$name-$th"
    if [ -n "$DT_FACTOR" ]; then set -- --set run.dt_factor="$DT_FACTOR" "$@"; fi
    bench_run "$dir" "$DEFAULT" "$th" "$@" || return 1
    printf '%-34s %7s %4s %8s %9s %8.2f%s %12.3e\n' "$name" "$th" "$(field "$dir" threads)" "$(field "$dir" particles_mobile)" \
        "$(field "$dir" steps)" "$(field "$dir" wall_time_s)" "$(busy "$dir")" "$(pps "$dir")"
}
if want 4; then
    echo
    echo "== 4. default PST (case #1) and a long column: t_end = $T_END s of simulated time after 0.05 s of settling;" \
        "run.dt_factor = ${DT_FACTOR:-as in the scene}"
    printf '%-34s %7s %4s %8s %9s %9s %12s\n' scene threads used grains run_steps wall_s pps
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
    d1="$OUT/long column (L=10 m, D=0.5 m)-1"; d2="$OUT/long column (L=10 m, D=0.5 m)-2"
    ok "$d1" && ok "$d2" && awk -v a="$(pps "$d1")" -v b="$(pps "$d2")" \
        'BEGIN { if (a > 0) printf "2-thread speed-up on the long column: %.2f\n", b / a }'
fi

# ---- 5. flat memory -------------------------------------------------------------
if want 5; then
    echo
    if [ "$RSS" = off ]; then
        echo "== 5. flat memory: skipped (no peak RSS measurement)"
    else
        echo "== 5. flat memory: default PST at L = 10 m, peak RSS per grain against simulated time" \
            "(1 thread, run.dt_factor = $MEM_DT_FACTOR; outputs stream to disk)"
        printf '%8s %8s %9s %10s %12s %10s\n' t_end_s grains steps peak_kB bytes/grain vs_0.6s
        ref=
        for te in 0.6 6; do
            d="$OUT/flat-t$te"
            bench_run "$d" "$DEFAULT" 1 --set geometry.column_length=10 --set run.t_end="$te" \
                --set run.dt_factor="$MEM_DT_FACTOR" || continue
            n=$(field "$d" particles); kb=$(cat "$d/rss_kb" 2>/dev/null)
            [ -n "$kb" ] || continue
            bpg=$(awk -v k="$kb" -v n="$n" 'BEGIN { printf "%.0f", 1024 * k / n }')
            [ -n "$ref" ] || ref=$bpg
            printf '%8s %8s %9s %10s %12s %10s\n' "$te" "$n" "$(field "$d" steps)" "$kb" "$bpg" \
                "$(awk -v a="$bpg" -v b="$ref" 'BEGIN { printf "%.3f", a / b }')"
        done
        echo "   target: the 6 s run within 10 % of the 0.6 s run (vs_0.6s <= 1.10)"
    fi
fi

# ---- 6. issue #13: the targets side by side ---------------------------------------
COMP_PID=
stop_competitor() {
    if [ -n "$COMP_PID" ]; then kill "$COMP_PID" 2>/dev/null; wait "$COMP_PID" 2>/dev/null; COMP_PID=; fi
}
trap 'stop_competitor' EXIT
trap 'stop_competitor; exit 130' INT TERM
# ratio A B: A / B with 3 decimals (0 if B is not positive)
ratio() { awk -v a="$1" -v b="$2" 'BEGIN { if (b > 0) printf "%.3f", a / b; else print 0 }'; }
share() { sed -n '/"team": {/,/}/p' "$1/summary.json" | awk -F': ' '/"steps":/ { s = $2 + 0 } /"steps_multi":/ { m = $2 + 0 }
          END { if (s > 0) printf "%.2f", m / s; else print "-" }'; }
lammps_pps() { # steps dt: particle-steps per second of LAMMPS on 2 ranks, or empty
    [ "$LAMMPS" != off ] && command -v lmp >/dev/null 2>&1 && command -v mpirun >/dev/null 2>&1 || return 0
    awk -f tools/lammps_slab_data.awk >"$OUT/lammps_slab.data" || return 0
    OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 mpirun -np 2 lmp -in tools/lammps_slab.in -log none \
        -var data "$OUT/lammps_slab.data" -var dt "$2" -var steps "$1" >"$OUT/lammps.out" 2>&1 </dev/null || return 0
    sed -n 's/^Loop time of \([0-9.eE+-]*\) on .* for \([0-9]*\) steps.*/\1 \2/p' "$OUT/lammps.out" |
        awk '{ if ($1 > 0) printf "%.4g", 10000 * $2 / $1 }'
}
if want 6; then
    for th in 1 2; do ok "$OUT/slab-full-$th" || bench_run "$OUT/slab-full-$th" "$SLAB" "$th" --set run.t_end="$SLAB_T"; done
    for L in 2 20; do
        t=$(awk -v L="$L" -v T="$SLAB_T" 'BEGIN { printf "%.6g", T * 10 / L }')
        for th in 1 2; do ok "$(Ldir "$L" "$th")" || bench_run "$(Ldir "$L" "$th")" "$SLAB" "$th" \
            --set geometry.column_length="$L" --set run.t_end="$t"; done
    done
    # as shipped: every output but the plots (gnuplot runs after the timed part anyway)
    RUN_OUTS="--set output.plots=off"
    # shellcheck disable=SC2086
    bench_run "$OUT/pst-default-1" "$DEFAULT" 1 ${BENCH_SHIPPED_SET:-}
    # shellcheck disable=SC2086
    [ -n "$REF" ] && [ -x "$REF" ] && { cp "$REF" "$OUT/pst-ref"; PST_SAVE=$PST; PST="$OUT/pst-ref"
        bench_run "$OUT/pst-default-ref" "$DEFAULT" 1 ${BENCH_SHIPPED_SET:-}; PST=$PST_SAVE; }
    unset RUN_OUTS
    d1="$OUT/slab-full-1"; d2="$OUT/slab-full-2"
    lp=$(ok "$d1" && lammps_pps "$(field "$d1" steps)" "$(field "$d1" dt_s)")
    # under load: the competitor runs from before the first run to after the last
    sh -c 'while :; do :; done' </dev/null >/dev/null 2>&1 &
    COMP_PID=$!
    sleep 1
    for th in 1 2; do bench_run "$OUT/load-long-$th" params/hard/long_column.ini "$th" --set run.t_end="$LOAD_T"; done
    stop_competitor
    echo
    echo "== 6. issue #13 targets, one run ($(field "$d1" particles_mobile) mobile grains in the bench scene; kernel path $(sed -n 's/^  "kernel_path": "\(.*\)",*$/\1/p' "$d1/summary.json"))"
    printf '%-58s %12s %12s %9s %s\n' "" "1 thread" "2 threads" ratio target
    if ok "$d1" && ok "$d2"; then
        printf '%-58s %11.3e%s %11.3e%s %9s %s\n' "bench scene slab_500x20, t_end = $SLAB_T s: particle-steps/s" \
            "$(pps "$d1")" "$(busy "$d1")" "$(pps "$d2")" "$(busy "$d2")" "$(ratio "$(pps "$d2")" "$(pps "$d1")")" \
            ">= 1.85 (2-thr share $(share "$d2"))"
        printf '%-58s %11.2fs %11.2fs\n' "   wall time" "$(field "$d1" wall_time_s)" "$(field "$d2" wall_time_s)"
        if [ -n "$lp" ]; then
            printf '%-58s %12s %11.3e  %9s %s\n' "LAMMPS, 2 MPI ranks (harmonic bonds + gran/hooke/history)" "" "$lp" \
                "$(ratio "$(pps "$d2")" "$lp")" ">= 3 (snowdem 2 threads / LAMMPS)"
        else
            echo "LAMMPS: not run (BENCH_LAMMPS=off, or no lmp/mpirun: apt-get install lammps openmpi-bin)"
        fi
    fi
    d="$OUT/pst-default-1"
    if ok "$d"; then
        printf '%-58s %11.2fs%s\n' "default PST as shipped ($DEFAULT, $(field "$d" steps) steps): wall" \
            "$(field "$d" wall_time_s)" "$(busy "$d")"
        dr="$OUT/pst-default-ref"
        ok "$dr" && printf '%-58s %11.2fs%s %9s %s\n' "   the same with BENCH_REF ($REF)" "$(field "$dr" wall_time_s)" \
            "$(busy "$dr")" "$(ratio "$(field "$d" wall_time_s)" "$(field "$dr" wall_time_s)")" "<= 0.60 (new / ref)"
    fi
    for th in 1 2; do
        a=$(nsps "$(Ldir 2 "$th")"); b=$(nsps "$(Ldir 10 "$th")"); c=$(nsps "$(Ldir 20 "$th")")
        printf '%-58s %s\n' "ns per particle-step, $th thread(s): L = 2 / 10 / 20 m" \
            "$a / $b / $c   L20/L2 = $(ratio "$c" "$a")   (target 0.90 .. 1.10)"
    done
    l1="$OUT/load-long-1"; l2="$OUT/load-long-2"
    if ok "$l1" && ok "$l2"; then
        printf '%-58s %11.2fs %11.2fs %9s %s\n' "long_column.ini (t_end $LOAD_T s), one competing process: wall" \
            "$(field "$l1" wall_time_s)" "$(field "$l2" wall_time_s)" "$(ratio "$(field "$l2" wall_time_s)" "$(field "$l1" wall_time_s)")" \
            "<= 1.15 (2-thr share $(share "$l2"))"
    fi
    echo "   (the busy '*' flag is expected on the loaded rows)"
fi

echo
echo "load average at end: $(loadavg)"
exit $status
