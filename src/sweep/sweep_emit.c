/* sweep_emit.c -- owns `pst sweep FILE --emit parallel|slurm DIR`: the sweep's
 * jobs written for an existing engine instead of run here.
 *
 * Every job is one line `pst sweep FILE --out DIR --job ID [--quick] [--set
 * ...]`, which runs that one calibration or run exactly as the local pool
 * would (skip if up to date, key.txt, failed.txt), so results are the same
 * wherever they ran and `pst sweep FILE --gather` collects them.  Only jobs
 * that are not up to date are emitted; a resubmission redoes what is missing.
 *  - parallel: DIR/jobs.txt, calibrations first (`cd DIR && parallel <
 *    jobs.txt`).  A run whose calibration is not done yet computes it under a
 *    lock, so the order of the lines is an optimisation, not a requirement.
 *  - slurm: DIR/slurm/calibrations.sbatch and runs.sbatch, one job array each
 *    (one task per job, --array ranges of the pending tasks, `%` throttle =
 *    --jobs, default EMIT_THROTTLE, --time and --mem the largest estimate of its tasks, logs in
 *    DIR/slurm/logs/), task k runs line k+1 of calibrations.txt / runs.txt
 *    (every job of the sweep, so indices stay put across resubmissions), and
 *    DIR/slurm/submit.sh submitting the runs with --dependency=afterok on the
 *    calibrations.
 * Estimates (from the scene, built once per job): steps = settle_time/dt +
 * t_end/dt with dt from the time-step bound, time = EST_OVERHEAD_S +
 * steps x mobile grains / EST_PPS, a calibration EST_CAL_TRIALS runs;
 * memory = EST_MEM_BASE_MB + grains x EST_MEM_PER_GRAIN_KB.  EST_PPS is 3.5x
 * slower than the measured 1.7e7 particle-steps/s of one core (README
 * "What the default scene shows today"), for slower or shared cluster cores.
 */
#define _DEFAULT_SOURCE /* realpath */
#include "sweep/sweep_internal.h"

#include "core/error.h"
#include "core/text.h"
#include "integrate/timestep.h"
#include "io/atomic.h"
#include "scene/scene.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#define EMIT_THROTTLE 32          /* array tasks at once without --jobs */
#define EST_PPS 5e6               /* particle-steps per second assumed */
#define EST_OVERHEAD_S 120.0      /* start-up, scene, plots, file system */
#define EST_CAL_TRIALS 16         /* runs of one critical-length calibration */
#define EST_MEM_BASE_MB 64.0
#define EST_MEM_PER_GRAIN_KB 4.0  /* measured < 1 KiB (make bench, table 3): 4x margin */

/* The shell word for text: single-quoted, ' as '\''. */
static void shell_word(FILE *f, const char *text)
{
    fputc('\'', f);
    for (const char *c = text; *c; c++) {
        if (*c == '\'') fputs("'\\''", f);
        else fputc(*c, f);
    }
    fputc('\'', f);
}

/* The sweep's command with every option that shapes its plan: pst sweep
 * FILE --out OUT [--quick] [--set ...] [--calibrator ...]; the jobs add
 * --job ID, the hint to collect them --gather (the same plan: a --gather
 * without --quick would gather the full sweep's runs). */
static void sweep_command(FILE *f, const Runner *R, const SweepOptions *o, const char *file_abs, const char *out_abs)
{
    shell_word(f, R->pst);
    fputs(" sweep ", f);
    shell_word(f, file_abs);
    fputs(" --out ", f);
    shell_word(f, out_abs);
    if (o->quick) fputs(" --quick", f);
    for (int k = 0; k < o->n_sets; k++) {
        fputs(" --set ", f);
        shell_word(f, o->sets[k]);
    }
    if (o->calibrator) {
        fputs(" --calibrator ", f);
        shell_word(f, R->calibrator);
    }
}

static void job_prefix(FILE *f, const Runner *R, const SweepOptions *o, const char *file_abs, const char *out_abs)
{
    sweep_command(f, R, o, file_abs, out_abs);
    fputs(" --job", f);
}

/* "...; then COMMAND --gather)" on stderr, after the emitter's message. */
static void gather_hint(const Runner *R, const SweepOptions *o, const char *file_abs, const char *out_abs)
{
    fputs("; then ", stderr);
    sweep_command(stderr, R, o, file_abs, out_abs);
    fputs(" --gather)\n", stderr);
}

static int pending(int state) { return state != RS_SKIPPED; }

static void calibration_id(const Calibration *c, char *out, size_t n)
{
    char key[32];
    sw_key_text(c->key, key, sizeof key);
    snprintf(out, n, "calibration-%s", key);
}

static int emit_parallel(const Runner *R, const SweepOptions *o, const char *file_abs, const char *out_abs)
{
    AtomicFile af;
    FILE *f = atomic_open(&af, R->out, "jobs.txt");
    char id[64];
    int n = 0;
    for (int k = 0; k < R->n_cal; k++) {
        if (!pending(R->cal[k].state)) continue;
        calibration_id(&R->cal[k], id, sizeof id);
        job_prefix(f, R, o, file_abs, out_abs);
        fprintf(f, " %s\n", id);
        n++;
    }
    for (int r = 0; r < R->plan->n; r++) {
        if (!pending(R->state[r])) continue;
        job_prefix(f, R, o, file_abs, out_abs);
        fprintf(f, " %s\n", R->plan->run[r].id);
        n++;
    }
    if (atomic_commit(&af)) return DEM_EXIT_RUNTIME;
    fprintf(stderr, "sweep %s: %d jobs not up to date -> %s/jobs.txt (run: cd %s && parallel < jobs.txt", R->s->name, n,
            R->out, R->out);
    gather_hint(R, o, file_abs, out_abs);
    return 0;
}

/* ---- estimates ------------------------------------------------------------ */

typedef struct {
    double seconds, mem_mb;
} Estimate;

/* The cost of run r's scene, built once (bad parameters: nothing known, 0). */
static Estimate estimate_run(const Runner *R, int r)
{
    static Sim sim; /* large: static, one at a time */
    Estimate e = { EST_OVERHEAD_S, EST_MEM_BASE_MB };
    char err[1024];
    memset(&sim, 0, sizeof sim);
    params_defaults(&sim.p);
    int bad = params_read_file(&sim.p, R->base, err, sizeof err);
    const SweepRun *run = &R->plan->run[r];
    for (int k = 0; !bad && k < run->n_args; k++) bad = params_set(&sim.p, run->arg[k], err, sizeof err);
    if (bad || params_check(&sim.p, err, sizeof err)) return e;
    scene_build_pst(&sim);
    const TimestepReport tr = timestep_bound(&sim);
    const double dt = sim.p.run_dt_factor * tr.dt_crit;
    if (dt > 0.0) {
        const double steps = ceil(sim.p.run_settle_time / dt) + sim.p.run_t_end / dt;
        e.seconds += steps * sim.g.n_mobile / EST_PPS;
    }
    e.mem_mb += sim.g.n * EST_MEM_PER_GRAIN_KB / 1024.0;
    sim_free(&sim);
    return e;
}

/* "D-HH:MM:SS" for sbatch --time (whole minutes, rounded up). */
static void slurm_time(double seconds, char *out, size_t n)
{
    long m = (long)ceil(seconds / 60.0);
    snprintf(out, n, "%ld-%02ld:%02ld:00", m / 1440, (m / 60) % 24, m % 60);
}

/* ---- slurm ---------------------------------------------------------------- */

/* "0-3,5,7-9" of the pending indices of state[0..n-1]; 0 if none. */
static int array_ranges(const int *state, int n, char *out, size_t len)
{
    Msg m = sw_msg_begin(out, len);
    int count = 0;
    for (int k = 0; k < n; k++) {
        if (!pending(state[k])) continue;
        int end = k;
        while (end + 1 < n && pending(state[end + 1])) end++;
        if (end > k) sw_msg_add(&m, "%s%d-%d", count ? "," : "", k, end);
        else sw_msg_add(&m, "%s%d", count ? "," : "", k);
        count += end - k + 1;
        k = end;
    }
    return count;
}

typedef struct {
    const char *kind;       /* "calibrations" or "runs" */
    int n;                  /* every job of the kind */
    const int *state;       /* their states (RS_SKIPPED: up to date) */
    Estimate worst;         /* the largest estimate of the pending ones */
} ArrayJob;

/* DIR/slurm/KIND.sbatch: a job array over the pending lines of KIND.txt. */
static int write_sbatch(const Runner *R, const SweepOptions *o, const ArrayJob *a, const char *file_abs,
                        const char *out_abs, const char *slurm_dir, int *n_pending)
{
    char ranges[8192], name[64], when[32], list[PATHLEN + 64];
    *n_pending = array_ranges(a->state, a->n, ranges, sizeof ranges);
    snprintf(name, sizeof name, "%s.sbatch", a->kind);
    snprintf(list, sizeof list, "%s/%s.txt", slurm_dir, a->kind);
    if (*n_pending == 0) {
        char stale[PATHLEN + 64];
        snprintf(stale, sizeof stale, "%s/%s", slurm_dir, name);
        unlink(stale); /* of an earlier emit: submit.sh no longer names it */
        return 0;
    }
    slurm_time(a->worst.seconds, when, sizeof when);
    AtomicFile af;
    FILE *f = atomic_open(&af, slurm_dir, name);
    fprintf(f, "#!/bin/sh\n# sweep %s: its %s, one per array task (pst sweep --emit slurm; estimates from the scene)\n",
            R->s->name, a->kind);
    fprintf(f, "#SBATCH --job-name=%s-%s\n#SBATCH --array=%s", R->s->name, a->kind, ranges);
    fprintf(f, "%%%d", o->jobs > 0 ? o->jobs : EMIT_THROTTLE);
    fprintf(f, "\n#SBATCH --ntasks=1\n#SBATCH --cpus-per-task=1\n#SBATCH --time=%s\n#SBATCH --mem=%.0fM\n", when,
            32.0 * ceil(a->worst.mem_mb / 32.0));
    fprintf(f, "#SBATCH --output=%s/logs/%s-%%a.log\n", slurm_dir, a->kind);
    fprintf(f, "export OMP_NUM_THREADS=1\nid=$(sed -n \"$((SLURM_ARRAY_TASK_ID + 1))p\" ");
    shell_word(f, list);
    fprintf(f, ")\nexec ");
    job_prefix(f, R, o, file_abs, out_abs);
    fprintf(f, " \"$id\"\n");
    return atomic_commit(&af);
}

/* DIR/slurm/KIND.txt: every job id of the kind, one a line. */
static int write_ids(const Runner *R, const char *slurm_dir, int calibrations)
{
    AtomicFile af;
    FILE *f = atomic_open(&af, slurm_dir, calibrations ? "calibrations.txt" : "runs.txt");
    char id[64];
    const int n = calibrations ? R->n_cal : R->plan->n;
    for (int k = 0; k < n; k++) {
        if (calibrations) calibration_id(&R->cal[k], id, sizeof id);
        fprintf(f, "%s\n", calibrations ? id : R->plan->run[k].id);
    }
    return atomic_commit(&af);
}

static int write_submit(const char *slurm_dir, int n_cal, int n_runs)
{
    AtomicFile af;
    FILE *f = atomic_open(&af, slurm_dir, "submit.sh");
    fprintf(f, "#!/bin/sh\n# Submits the sweep's pending jobs: the calibrations, then the runs once every\n"
               "# calibration has succeeded (afterok).  Prints the job ids.\nset -eu\ncd \"$(dirname \"$0\")\"\n");
    if (n_cal > 0) fprintf(f, "cal=$(sbatch --parsable calibrations.sbatch)\ncal=${cal%%%%;*}\necho \"$cal\"\n");
    if (n_runs > 0) fprintf(f, "sbatch --parsable %sruns.sbatch\n", n_cal > 0 ? "--dependency=afterok:\"$cal\" " : "");
    if (n_cal == 0 && n_runs == 0) fprintf(f, "echo 'nothing to submit: every job is up to date' >&2\n");
    int bad = atomic_commit(&af);
    char path[PATHLEN + 32];
    snprintf(path, sizeof path, "%s/submit.sh", slurm_dir);
    return bad || chmod(path, 0755) != 0;
}

static int emit_slurm(const Runner *R, const SweepOptions *o, const char *file_abs, const char *out_abs)
{
    char slurm_dir[PATHLEN + 16], logs[PATHLEN + 32];
    snprintf(slurm_dir, sizeof slurm_dir, "%s/slurm", out_abs);
    snprintf(logs, sizeof logs, "%s/logs", slurm_dir);
    if (make_dirs(logs) != 0) {
        fprintf(stderr, "pst: error: cannot create '%s': %s\n", logs, strerror(errno));
        return DEM_EXIT_RUNTIME;
    }
    int *cal_state = dem_calloc((size_t)R->n_cal + 1, sizeof *cal_state);
    ArrayJob cal = { "calibrations", R->n_cal, cal_state, { 0, 0 } }, runs = { "runs", R->plan->n, R->state, { 0, 0 } };
    for (int r = 0; r < R->plan->n; r++) {
        const int k = R->cal_of[r];
        if (!pending(R->state[r]) && (k < 0 || !pending(R->cal[k].state))) continue;
        const Estimate e = estimate_run(R, r);
        runs.worst.seconds = fmax(runs.worst.seconds, e.seconds);
        runs.worst.mem_mb = fmax(runs.worst.mem_mb, e.mem_mb);
        if (k >= 0 && pending(R->cal[k].state)) {
            cal.worst.seconds = fmax(cal.worst.seconds, EST_CAL_TRIALS * e.seconds);
            cal.worst.mem_mb = fmax(cal.worst.mem_mb, e.mem_mb);
        }
    }
    for (int k = 0; k < R->n_cal; k++) cal_state[k] = R->cal[k].state;
    int n_cal = 0, n_runs = 0;
    int bad = write_ids(R, slurm_dir, 1) || write_ids(R, slurm_dir, 0) ||
              write_sbatch(R, o, &cal, file_abs, out_abs, slurm_dir, &n_cal) ||
              write_sbatch(R, o, &runs, file_abs, out_abs, slurm_dir, &n_runs) || write_submit(slurm_dir, n_cal, n_runs);
    free(cal_state);
    if (bad) return DEM_EXIT_RUNTIME;
    fprintf(stderr, "sweep %s: %d calibrations and %d runs not up to date -> %s/ (submit: sh %s/submit.sh", R->s->name,
            n_cal, n_runs, slurm_dir, slurm_dir);
    gather_hint(R, o, file_abs, out_abs);
    return 0;
}

int sw_emit(Runner *R, const SweepOptions *o, const char *file, char *err, size_t errlen)
{
    char file_abs[PATH_MAX], out_abs[PATH_MAX];
    if (!realpath(file, file_abs) || !realpath(R->out, out_abs)) {
        snprintf(err, errlen, "cannot resolve '%s' or '%s': %s", file, R->out, strerror(errno));
        return DEM_EXIT_RUNTIME;
    }
    sw_scan(R);
    sw_plan_write(R, o->quick);
    return o->mode == SWEEP_EMIT_SLURM ? emit_slurm(R, o, file_abs, out_abs) : emit_parallel(R, o, file_abs, out_abs);
}
