#!/bin/sh
# fuzz.sh -- `make fuzz`: AFL++ campaigns on pst's file readers (fuzz/README.md).
#
#   tools/fuzz.sh [READER...]      default: scene sweep markers caaml json checkpoint
#
# Builds the library and fuzz/harness.c with afl-clang-fast, address and
# undefined-behaviour sanitizers on (AFL_USE_ASAN, AFL_USE_UBSAN: a sanitizer
# report is a crash), without OpenMP (the readers are serial), into
# build/afl/; makes the checkpoint seed again from a tiny run of bin/pst when
# this build refuses the committed one (a checkpoint's layout follows the
# build); then fuzzes each reader for
# FUZZ_SECONDS (default 25: the smoke run, six readers in about 3 minutes after the build)
# under nice, one at a time, and prints per reader the executions, the edges
# found and the crashes and hangs.  Campaign output goes to runs/fuzz/READER/.
# A crash or hang is copied to fuzz/crashes/READER/ (kept there as a
# regression input of `make test`, tests/test_fuzz_inputs.c) and the script
# exits 1.
set -u
cd "$(dirname "$0")/.." || exit 1
ROOT=$(pwd)
SECONDS_EACH=${FUZZ_SECONDS:-25}
READERS=${*:-scene sweep markers caaml json checkpoint}
OUT=$ROOT/runs/fuzz
BUILD=$ROOT/build/afl
NICE=${FUZZ_NICE:-10}
command -v afl-fuzz >/dev/null 2>&1 && command -v afl-clang-fast >/dev/null 2>&1 || {
    echo "fuzz: afl-fuzz and afl-clang-fast are needed (Debian afl++: tools/deps.sh fuzz)" >&2; exit 1; }

# ---- the instrumented harness ----
XML_CFLAGS=$(pkg-config --cflags libxml-2.0 2>/dev/null || echo -I/usr/include/libxml2)
INC="-Isrc -I. $XML_CFLAGS"
CFLAGS="-std=c11 -D_POSIX_C_SOURCE=200809L -O1 -g -ffp-contract=off -fno-math-errno -fno-trapping-math -fopenmp-simd -Wno-unknown-pragmas -Wno-pass-failed"
mkdir -p "$BUILD" "$OUT"
rm -f "$BUILD"/*.o # sources move between folders: no stale object may be linked
export AFL_USE_ASAN=1 AFL_USE_UBSAN=1 AFL_QUIET=1
SRCS=$(ls src/*/*.c analysis/*.c fuzz/readers.c fuzz/harness.c)
echo "fuzz: building the harness with afl-clang-fast (ASan + UBSan) in build/afl" >&2
# shellcheck disable=SC2086
printf '%s\n' $SRCS | xargs -P 2 -I{} sh -c \
    'afl-clang-fast $1 $2 -c "$3" -o "$0/$(echo "$3" | tr / _).o" || exit 255' "$BUILD" "$CFLAGS" "$INC" {} ||
    { echo "fuzz: build failed" >&2; exit 1; }
afl-clang-fast -fsanitize=address,undefined -o "$BUILD/fuzz_readers" "$BUILD"/*.o -linih -ljansson -lxml2 -lgsl -lgslcblas -lm ||
    { echo "fuzz: link failed" >&2; exit 1; }
unset AFL_USE_ASAN AFL_USE_UBSAN

# ---- seeds: the repository's; the checkpoint seed made again when this
# build refuses it (a checkpoint's layout follows the structs), in the
# repository, so that the crash inputs found from it replay in make test ----
export FUZZ_ROOT=$ROOT FUZZ_CHECKPOINT_DATA=$ROOT/fuzz/data/checkpoint TMPDIR=${TMPDIR:-/tmp}
make_checkpoint_seed() {
    run=$OUT/seedrun; rm -rf "$run"
    SNOWDEM_STOP_AT_CHECKPOINT=1 bin/pst run params/pst_default.ini --out "$run" --threads 1 --quiet \
        --set geometry.column_length=0.2 --set slab.thickness=0.1 --set run.settle_time=0.002 --set run.t_end=0.02 \
        --set run.dt_factor=0.5 --set saw.start_x=-0.01 --set saw.speed=10 --set output.plots=off \
        --set output.vtk_times= --set output.snapshot_times=0.005 --checkpoint-every 0.01 2>/dev/null &
    pid=$!
    for _ in $(seq 100); do
        state=$(ps -o stat= -p "$pid" 2>/dev/null | cut -c1)
        [ "$state" = T ] && break
        [ -z "$state" ] && break
        sleep 0.1
    done
    kill -INT "$pid" 2>/dev/null; kill -CONT "$pid" 2>/dev/null; wait "$pid"
    [ -f "$run/checkpoint.bin" ] || { echo "fuzz: no checkpoint seed (bin/pst built?)" >&2; return 1; }
    { printf '\003'; cat "$run/checkpoint.bin"; } >fuzz/seeds/checkpoint/tiny_sealed.bin
    { printf '\000'; cat "$run/checkpoint.bin"; } >fuzz/seeds/checkpoint/tiny_as_written.bin
    for f in timeseries.csv markers.csv analysis.csv; do cp "$run/$f" fuzz/data/checkpoint/; done
    echo "fuzz: the checkpoint seed and fuzz/data/checkpoint/ were made again for this build's layout: commit them" >&2
}
case " $READERS " in *" checkpoint "*)
    "$BUILD/fuzz_readers" checkpoint fuzz/seeds/checkpoint/tiny_sealed.bin >/dev/null 2>&1 || make_checkpoint_seed || exit 1 ;;
esac

# ---- the campaigns ----
export AFL_NO_UI=1 AFL_SKIP_CPUFREQ=1 AFL_I_DONT_CARE_ABOUT_MISSING_CRASHES=1 AFL_NO_AFFINITY=1
stat_of() { sed -n "s/^$1 *: *//p" "$2" | head -n 1; }
found=0
for r in $READERS; do
    rm -rf "${OUT:?}/$r"
    timeout=1000; [ "$r" = checkpoint ] && timeout=5000
    echo "fuzz: $r for $SECONDS_EACH s" >&2
    nice -n "$NICE" afl-fuzz -V "$SECONDS_EACH" -m none -t "$timeout" -i "fuzz/seeds/$r" -o "$OUT/$r" \
        -- "$BUILD/fuzz_readers" "$r" @@ >"$OUT/$r.log" 2>&1
    st=$OUT/$r/default/fuzzer_stats
    [ -f "$st" ] || { echo "fuzz: $r: afl-fuzz did not run (runs/fuzz/$r.log)" >&2; tail -5 "$OUT/$r.log" >&2; found=1; continue; }
    crashes=$(stat_of saved_crashes "$st"); hangs=$(stat_of saved_hangs "$st")
    printf 'fuzz: %-10s %8s execs (%s/s)  %5s edges (%s of the map)  %s crashes  %s hangs\n' "$r" \
        "$(stat_of execs_done "$st")" "$(stat_of execs_per_sec "$st")" "$(stat_of edges_found "$st")" \
        "$(stat_of bitmap_cvg "$st")" "$crashes" "$hangs"
    for kind in crashes hangs; do
        for f in "$OUT/$r/default/$kind"/id*; do
            [ -f "$f" ] || continue
            mkdir -p "fuzz/crashes/$r"
            cp "$f" "fuzz/crashes/$r/$(date +%Y%m%d)-$kind-$(basename "$f" | cut -c1-9 | tr : -)"
            found=1
        done
    done
done
[ "$found" = 0 ] || echo "fuzz: crashes or hangs copied to fuzz/crashes/ (regression inputs of make test): fix them" >&2
exit "$found"
