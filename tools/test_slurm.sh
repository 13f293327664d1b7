#!/bin/sh
# test_slurm.sh -- `make test-slurm`: the emitted Slurm job arrays of a small
# sweep (tests/data/sweep_engines.ini: one calibration, two runs) run on a
# throwaway one-node Slurm cluster started here, and the gathered results.csv
# must equal the one `pst sweep` writes locally, byte for byte.
#
# Everything lives in one temporary directory: a munge key, socket and log; a
# generated slurm.conf (SlurmUser root, non-default ports, state, spool, pid
# and log files there); munged, slurmctld and slurmd run in the foreground as
# children of this script, so each is ended by its own pid (and waited for) at
# exit, after any job of ours still queued is cancelled.  Needs root (munged
# and slurmd as root) and Debian's slurm-wlm and munge (tools/deps.sh slurm).
# Prints its wall time; exits 0 on success.  SLURM_TEST_KEEP=1 keeps the
# directory for a post-mortem.
set -u
cd "$(dirname "$0")/.." || exit 1
ROOT=$(pwd)
T0=$(date +%s)
tools/deps.sh slurm || exit 1
PST="$ROOT/bin/pst"
SWEEP="$ROOT/tests/data/sweep_engines.ini"
[ -x "$PST" ] || { echo "test-slurm: no bin/pst (make bin/pst)" >&2; exit 1; }
[ "$(id -u)" = 0 ] || { echo "test-slurm: needs root (munged and slurmd run as root here)" >&2; exit 1; }
T=$(mktemp -d /tmp/snowdem-slurm.XXXXXX) || exit 1
MUNGE_PID= CTLD_PID= SLURMD_PID= JOBS=
# the job steps' processes (slurmstepd) are slurmd's: let them finish first
steps_gone() { n=0; while [ $n -lt 40 ] && scontrol listpids 2>/dev/null | grep -q '^[0-9]'; do sleep 0.25; n=$((n + 1)); done; }
stop() { # end each daemon by its own pid, then wait for it
    [ -n "$SLURMD_PID" ] && steps_gone
    for p in $SLURMD_PID $CTLD_PID $MUNGE_PID; do kill "$p" 2>/dev/null; done
    for p in $SLURMD_PID $CTLD_PID $MUNGE_PID; do wait "$p" 2>/dev/null; done
}
cleanup() {
    [ -n "$JOBS" ] && [ -n "$CTLD_PID" ] && scancel $JOBS 2>/dev/null
    # a cancelled job's steps end with slurmd's help: give them a moment
    n=0; while [ -n "$JOBS" ] && [ $n -lt 20 ] && [ -n "$(squeue -h -j "$(echo $JOBS | tr ' ' ,)" 2>/dev/null)" ]; do
        sleep 0.5; n=$((n + 1)); done
    stop
    if [ "${SLURM_TEST_KEEP:-0}" = 1 ]; then echo "test-slurm: kept $T" >&2; else rm -rf "$T"; fi
}
trap cleanup EXIT
trap 'exit 130' INT TERM
fail() { echo "test-slurm: FAILED: $*" >&2; for f in "$T"/slurmctld.log "$T"/slurmd.log; do
    [ -f "$f" ] && { echo "--- tail of $f" >&2; tail -n 15 "$f" >&2; }; done; exit 1; }

# ---- munge ------------------------------------------------------------------------
dd if=/dev/urandom of="$T/munge.key" bs=1024 count=1 2>/dev/null && chmod 400 "$T/munge.key"
munged -F -f --key-file="$T/munge.key" --socket="$T/munge.socket" --pid-file="$T/munged.pid" \
    --log-file="$T/munged.log" --seed-file="$T/munge.seed" >"$T/munged.out" 2>&1 &
MUNGE_PID=$!
n=0; until [ -S "$T/munge.socket" ]; do sleep 0.1; n=$((n + 1)); [ $n -gt 100 ] && fail "munged did not start"; done

# ---- slurm.conf ---------------------------------------------------------------------
HOST=$(hostname -s)
MEM_MB=$(awk '/^MemTotal:/ { printf "%d", $2 / 1024 - 512 }' /proc/meminfo)
PORT=$((20000 + $$ % 20000))
mkdir -p "$T/state" "$T/spool"
cat >"$T/slurm.conf" <<CONF
ClusterName=snowdemtest
SlurmctldHost=$HOST(127.0.0.1)
SlurmUser=root
SlurmdUser=root
SlurmctldPort=$PORT
SlurmdPort=$((PORT + 1))
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$T/munge.socket
StateSaveLocation=$T/state
SlurmdSpoolDir=$T/spool
SlurmctldPidFile=$T/slurmctld.pid
SlurmdPidFile=$T/slurmd.pid
SlurmctldLogFile=$T/slurmctld.log
SlurmdLogFile=$T/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
MpiDefault=none
ReturnToService=2
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
SchedulerType=sched/backfill
NodeName=$HOST NodeAddr=127.0.0.1 CPUs=$(nproc) RealMemory=$MEM_MB State=UNKNOWN
PartitionName=test Nodes=ALL Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$T/slurm.conf"
slurmctld -D -i -f "$SLURM_CONF" >"$T/slurmctld.out" 2>&1 &
CTLD_PID=$!
slurmd -D -f "$SLURM_CONF" >"$T/slurmd.out" 2>&1 &
SLURMD_PID=$!
n=0; until sinfo -h -o %T 2>/dev/null | grep -q idle; do
    sleep 0.5; n=$((n + 1)); [ $n -gt 60 ] && fail "the node did not come up idle ($(sinfo -h -o %T 2>&1))"; done
echo "test-slurm: one-node cluster up in $(( $(date +%s) - T0 )) s ($HOST, $(nproc) CPUs)"

# ---- the sweep: locally, then through Slurm -------------------------------------------
"$PST" sweep "$SWEEP" --out "$T/local" 2>"$T/local.err" || { cat "$T/local.err" >&2; fail "local sweep"; }
"$PST" sweep "$SWEEP" --emit slurm "$T/slurm-out" --jobs 2 2>"$T/emit.err" || { cat "$T/emit.err" >&2; fail "emit"; }
grep -q -- '--dependency=afterok' "$T/slurm-out/slurm/submit.sh" || fail "submit.sh has no afterok dependency"
JOBS=$(sh "$T/slurm-out/slurm/submit.sh" 2>"$T/submit.err" | tr '\n' ' ') || { cat "$T/submit.err" >&2; fail "sbatch"; }
[ -n "$JOBS" ] || fail "no job submitted"
echo "test-slurm: submitted jobs $JOBS"
n=0; while [ -n "$(squeue -h -j "$(echo $JOBS | tr ' ' ,)" 2>/dev/null)" ]; do
    sleep 1; n=$((n + 1)); [ $n -gt 240 ] && fail "jobs still queued after 240 s: $(squeue -h 2>&1)"; done
JOBS=
"$PST" sweep "$SWEEP" --gather --out "$T/slurm-out" 2>"$T/gather.err" || { cat "$T/gather.err" "$T"/slurm-out/slurm/logs/* >&2; fail "gather"; }
cmp "$T/local/results.csv" "$T/slurm-out/results.csv" || { diff "$T/local/results.csv" "$T/slurm-out/results.csv" >&2; fail "results.csv differ"; }
# a second gather is idempotent, and a re-emit finds nothing to do
"$PST" sweep "$SWEEP" --gather --out "$T/slurm-out" 2>/dev/null && cmp -s "$T/local/results.csv" "$T/slurm-out/results.csv" || fail "second gather"
"$PST" sweep "$SWEEP" --emit slurm "$T/slurm-out" 2>/dev/null && grep -q 'nothing to submit' "$T/slurm-out/slurm/submit.sh" || fail "re-emit"
echo "test-slurm: PASSED: results.csv from Slurm equals the local one byte for byte ($(( $(date +%s) - T0 )) s in all)"
