/* sweep_pool.c -- owns the local job pool: calibrations and runs as children of
 * this process (at most `jobs` at once, calibrations first, a run waiting
 * only for its own calibration), their outcomes, SIGINT, and sweep_run. */
#define _DEFAULT_SOURCE /* flock */
#include "sweep/sweep_internal.h"

#include "core/error.h"
#include "core/text.h"
#include "io/atomic.h"
#include "io/jsonio.h"
#include "io/outdir.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

/* ---- the runner ----------------------------------------------------------- */

static volatile sig_atomic_t g_interrupted;

static void on_sigint(int sig)
{
    (void)sig;
    g_interrupted = 1;
}

double sw_now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* ---- calibrations as jobs ------------------------------------------------- */

/* 1 if a child was started; 0 if the calibration is up to date. */
static int start_calibration(Runner *R, Calibration *c, pid_t *pid)
{
    char json[PATHLEN + 64], part[PATHLEN + 64], log[PATHLEN + 64];
    sw_calibration_path(R, c, ".json", json, sizeof json);
    const int got = sw_read_calibration(json, c->value, sizeof c->value, c->message, sizeof c->message);
    if (got != SW_CAL_MISSING) {
        c->state = got == SW_CAL_OK ? RS_SKIPPED : RS_FAILED;
        if (got == SW_CAL_OK) R->cal_skipped++;
        else sw_bad_document(R, c->message);
        return 0;
    }
    sw_calibration_path(R, c, ".json.part", part, sizeof part);
    sw_calibration_path(R, c, ".log", log, sizeof log);
    sw_calibration_path(R, c, ".failed", json, sizeof json);
    unlink(json);
    Command cmd;
    sw_calibration_command(&cmd, R->calibrator, R->base, R->s, &R->plan->run[c->run]);
    *pid = make_dirs(R->cal_dir) == 0 ? sw_spawn(&cmd, part, log) : -1;
    if (*pid < 0) {
        snprintf(c->message, sizeof c->message, "cannot start in '%.200s': %s", R->cal_dir, strerror(errno));
        c->state = RS_FAILED;
        R->cal_failed++;
        R->runtime_error = 1;
        return 0;
    }
    c->state = RS_RUNNING;
    return 1;
}

static void finish_calibration(Runner *R, Calibration *c, int code, double dt)
{
    char key[32], json[PATHLEN + 64], part[PATHLEN + 64], log[PATHLEN + 64];
    sw_key_text(c->key, key, sizeof key);
    sw_calibration_path(R, c, ".json", json, sizeof json);
    sw_calibration_path(R, c, ".json.part", part, sizeof part);
    sw_calibration_path(R, c, ".log", log, sizeof log);
    char why[sizeof c->message];
    if (code == 0 && sw_read_calibration(part, c->value, sizeof c->value, why, sizeof why) == SW_CAL_OK &&
        rename(part, json) == 0) {
        c->state = RS_OK;
        if (R->progress)
            fprintf(stderr, "pst sweep: calibration %s (%d run%s) done in %.1f s: %s = %s Pa\n", key, c->n_runs,
                    c->n_runs == 1 ? "" : "s", dt, WL_STRENGTH, c->value);
        return;
    }
    char last[sizeof c->message - 64];
    sw_last_line(log, last, sizeof last);
    if (code == 0 && !last[0]) snprintf(last, sizeof last, "no compressive_strength_pa in its output");
    snprintf(c->message, sizeof c->message, "exit status %d%s%s", code, last[0] ? ": " : "", last);
    unlink(part);
    c->state = RS_FAILED;
    R->cal_failed++;
    sw_calibration_path(R, c, ".failed", json, sizeof json);
    sw_write_marker(json, c->message); /* for --gather and the other engines' jobs */
    fprintf(stderr, "pst sweep: calibration %s (for %s and %d more) failed (%s) (log: %s)\n", key,
            R->plan->run[c->run].id, c->n_runs - 1, c->message, log);
}

/* ---- runs as jobs --------------------------------------------------------- */

/* 1 if a child was started; 0 if the run is up to date or failed at once. */
static int start_run(Runner *R, int r, pid_t *pid)
{
    SweepRun *run = &R->plan->run[r];
    const Calibration *c = sw_calibration_of(R, r);
    if (c && c->state == RS_FAILED) {
        char key[32];
        sw_key_text(c->key, key, sizeof key);
        sw_run_failed(R, r, "calibration %s failed: %s", key, c->message);
        fprintf(stderr, "pst sweep: [%d/%d] run %s failed: %s\n", R->n_done, R->plan->n, run->id, R->message[r]);
        return 0;
    }
    if (c) {
        sw_add_arg(run, WL_STRENGTH, c->value);
        run->key = sw_run_key(R->run_prefix, run);
    }
    char run_dir[PATHLEN + 128], path[PATHLEN + 160], log[PATHLEN + 160];
    sw_path_join(run_dir, sizeof run_dir, R->out, run->id);
    if (sw_up_to_date(run_dir, run->key)) {
        R->state[r] = RS_SKIPPED;
        R->n_skipped++;
        R->n_done++;
        return 0;
    }
    if (make_dirs(run_dir) != 0) {
        sw_run_failed(R, r, "cannot create '%s': %s", run_dir, strerror(errno));
        fprintf(stderr, "pst sweep: run %s: %s\n", run->id, R->message[r]);
        return 0;
    }
    sw_path_join(path, sizeof path, run_dir, "key.txt");
    unlink(path);
    sw_path_join(path, sizeof path, run_dir, "summary.json");
    unlink(path);
    sw_path_join(path, sizeof path, run_dir, SW_FAILED_FILE);
    unlink(path);
    sw_path_join(log, sizeof log, run_dir, "pst.log");
    Command cmd;
    sw_run_command(&cmd, R->pst, R->base, run_dir, run);
    *pid = sw_spawn(&cmd, log, log);
    if (*pid < 0) {
        sw_run_failed(R, r, "cannot fork: %s", strerror(errno));
        fprintf(stderr, "pst sweep: run %s: %s\n", run->id, R->message[r]);
        R->runtime_error = 1;
        return 0;
    }
    R->state[r] = RS_RUNNING;
    return 1;
}

static void finish_run(Runner *R, int r, int code, double dt)
{
    const SweepRun *run = &R->plan->run[r];
    char run_dir[PATHLEN + 128];
    sw_path_join(run_dir, sizeof run_dir, R->out, run->id);
    if (code == 0 && sw_write_key(run_dir, run->key) == 0) {
        R->state[r] = RS_OK;
        R->n_done++;
        if (R->progress) fprintf(stderr, "pst sweep: [%d/%d] %s done in %.1f s\n", R->n_done, R->plan->n, run->id, dt);
        return;
    }
    char log[PATHLEN + 160], last[MESSAGE_LEN - 32];
    sw_path_join(log, sizeof log, run_dir, "pst.log");
    sw_last_line(log, last, sizeof last);
    const char *what = g_interrupted && code == DEM_EXIT_INTERRUPTED ? "interrupted" : "failed";
    sw_run_failed(R, r, "%s (exit status %d)%s%s", what, code, last[0] ? ": " : "", last);
    sw_path_join(log, sizeof log, run_dir, SW_FAILED_FILE);
    sw_write_marker(log, R->message[r]); /* for --gather */
    sw_path_join(log, sizeof log, run_dir, "pst.log");
    fprintf(stderr, "pst sweep: [%d/%d] run %s %s (exit status %d)%s%s (log: %s)\n", R->n_done, R->plan->n, run->id,
            what, code, last[0] ? ": " : "", last, log);
}

/* ---- the job pool --------------------------------------------------------- */

/* Jobs 0 .. n_cal-1 are the calibrations, then the runs. */
static int job_ready(const Runner *R, int j)
{
    if (j < R->n_cal) return R->cal[j].state == RS_PENDING;
    const int r = j - R->n_cal;
    const Calibration *c = sw_calibration_of(R, r);
    return R->state[r] == RS_PENDING && (!c || (c->state != RS_PENDING && c->state != RS_RUNNING));
}

/* The first job ready to start, or -1.  Calibrations come first, so that
 * the runs waiting for them start as early as possible. */
static int next_job(const Runner *R)
{
    for (int j = 0; j < R->n_cal + R->plan->n; j++)
        if (job_ready(R, j)) return j;
    return -1;
}

static int start_job(Runner *R, int j, pid_t *pid)
{
    return j < R->n_cal ? start_calibration(R, &R->cal[j], pid) : start_run(R, j - R->n_cal, pid);
}

static void finish_job(Runner *R, int j, int code, double dt)
{
    if (j < R->n_cal) finish_calibration(R, &R->cal[j], code, dt);
    else finish_run(R, j - R->n_cal, code, dt);
}

typedef struct {
    pid_t pid;
    int job;
    double t0;
} Child;

/* Runs every job, at most R->jobs children at once, until all are done or
 * SIGINT (then the running children are waited for). */
static void run_jobs(Runner *R)
{
    Child *child = dem_calloc((size_t)R->jobs, sizeof *child);
    int n_running = 0;
    for (;;) {
        int j;
        while (!g_interrupted && n_running < R->jobs && (j = next_job(R)) >= 0) {
            pid_t pid;
            if (!start_job(R, j, &pid)) continue;
            int slot = 0;
            while (child[slot].pid != 0) slot++;
            child[slot] = (Child){ pid, j, sw_now_s() };
            n_running++;
        }
        if (n_running == 0) break;
        int w;
        pid_t pid = waitpid(-1, &w, 0);
        if (pid < 0) {
            if (errno == EINTR) continue;
            fprintf(stderr, "pst sweep: waitpid: %s\n", strerror(errno));
            R->runtime_error = 1;
            break;
        }
        int slot = 0;
        while (slot < R->jobs && child[slot].pid != pid) slot++;
        if (slot == R->jobs) continue; /* not one of ours */
        child[slot].pid = 0;
        n_running--;
        finish_job(R, child[slot].job, sw_decode_status(w), sw_now_s() - child[slot].t0);
    }
    free(child);
}

/* ---- sweep_run ------------------------------------------------------------ */

/* The pst binary (o->pst, or next to the running executable), as an
 * absolute path. */
int sw_find_pst(const SweepOptions *o, char *pst, size_t n)
{
    char exe[PATHLEN];
    if (o->pst) {
        if (o->pst[0] == '/') {
            sw_copy_text(pst, n, o->pst);
            return 0;
        }
        char cwd[PATHLEN];
        if (!getcwd(cwd, sizeof cwd)) return 1;
        return sw_path_join(pst, n, cwd, o->pst);
    }
    ssize_t len = readlink("/proc/self/exe", exe, sizeof exe - 1);
    if (len <= 0) return 1;
    exe[len] = '\0';
    char *slash = strrchr(exe, '/');
    if (!slash) return 1;
    *slash = '\0';
    return sw_path_join(pst, n, exe, "pst");
}

void sw_parent_dir(char *path)
{
    char *slash = strrchr(path, '/');
    if (slash && slash != path) *slash = '\0';
    else if (slash) slash[1] = '\0';
}

static int add_sets(Sweep *s, const SweepOptions *o, char *err, size_t errlen)
{
    for (int k = 0; k < o->n_sets; k++)
        if (sweep_add_set(s, o->sets[k], err, errlen)) return 1;
    return 0;
}

void sw_runner_free(Runner *R)
{
    free(R->cal);
    free(R->cal_of);
    free(R->state);
    free(R->message);
    free((Params *)R->scene);
}

/* Everything but the jobs themselves: bad input (2) or a run-time failure (3)
 * with a message in err, or 0. */
static int runner_prepare(Runner *R, const char *file, const SweepOptions *o, Sweep *s, char *paths, char *err,
                          size_t errlen)
{
    char *pst = paths, *calibrator = paths + PATHLEN, *root = paths + 2 * PATHLEN, *out = paths + 3 * PATHLEN;
    Msg m = sw_msg_begin(err, errlen);
    if (sw_find_pst(o, pst, PATHLEN) || access(pst, X_OK) != 0) {
        sw_msg_add(&m, "cannot find the pst program (looked for '%s')", o->pst ? o->pst : pst);
        return DEM_EXIT_RUNTIME;
    }
    sw_copy_text(calibrator, PATHLEN, o->calibrator ? o->calibrator : pst);
    if (o->root) sw_copy_text(root, PATHLEN, o->root);
    else {
        sw_copy_text(root, PATHLEN, pst);
        sw_parent_dir(root);
        sw_parent_dir(root);
    }
    if (sweep_parse(s, file, root, err, errlen) || add_sets(s, o, err, errlen) ||
        sweep_expand(s, o->quick, R->plan, err, errlen))
        return DEM_EXIT_BADINPUT;
    const char *base = s->base_path;
    Params *scene = sw_read_scene(s, &m);
    if (!scene) return DEM_EXIT_BADINPUT;
    char why[1024];
    if (o->out_dir && outdir_check(o->out_dir, OUTDIR_SWEEP, why, sizeof why)) { /* as given: a copy could cut it */
        sw_msg_add(&m, "%s", why);
        return DEM_EXIT_BADINPUT;
    }
    if (o->out_dir) sw_copy_text(out, PATHLEN, o->out_dir);
    else snprintf(out, PATHLEN, "runs/sweeps/%.200s%s", s->name, o->quick ? "-quick" : "");
    *R = (Runner){ .s = s, .plan = R->plan, .pst = pst, .calibrator = calibrator, .base = base, .out = out,
                   .scene = scene, .jobs = o->jobs > 0 ? o->jobs : 2,
                   .progress = o->progress > 0 || (o->progress == 0 && isatty(2)) };
    sw_path_join(R->cal_dir, sizeof R->cal_dir, out, "calibration");
    R->state = dem_calloc((size_t)R->plan->n + 1, sizeof *R->state);
    R->message = dem_calloc((size_t)R->plan->n + 1, sizeof *R->message);
    if (sweep_keys(s, R->plan, base, pst, err, errlen) || sw_key_prefix(SW_RUN_KEY_TAG, s, base, pst, &R->run_prefix, &m) ||
        sw_plan_calibrations(R, err, errlen))
        return DEM_EXIT_RUNTIME;
    if (outdir_prepare(out, OUTDIR_SWEEP, why, sizeof why)) {
        sw_msg_add(&m, "%s", why);
        return DEM_EXIT_BADINPUT;
    }
    return 0;
}

/* ---- one job (SWEEP_JOB) -------------------------------------------------- */

/* Job j here and now: started, waited for, its outcome recorded. */
static void run_now(Runner *R, int j)
{
    pid_t pid;
    const double t0 = sw_now_s();
    if (!start_job(R, j, &pid)) return;
    int w;
    while (waitpid(pid, &w, 0) < 0)
        if (errno != EINTR) {
            w = -1;
            break;
        }
    finish_job(R, j, w == -1 ? 127 : sw_decode_status(w), sw_now_s() - t0);
}

/* Calibration k under an exclusive lock on its cal_dir/KEY.lock: jobs that
 * run side by side (GNU parallel, Slurm) and need the same calibration wait
 * for the one computing it, then find it up to date. */
static void calibrate_locked(Runner *R, int k)
{
    char lock[PATHLEN + 64];
    sw_calibration_path(R, &R->cal[k], ".lock", lock, sizeof lock);
    const int fd = make_dirs(R->cal_dir) == 0 ? open(lock, O_CREAT | O_RDWR, 0666) : -1;
    while (fd >= 0 && flock(fd, LOCK_EX) != 0 && errno == EINTR) {}
    run_now(R, k);
    if (fd >= 0) close(fd); /* releases the lock */
}

/* SWEEP_JOB: a run id, or calibration-KEY.  A run's calibration is computed
 * first if no job has done it yet.  0 done or up to date, 1 failed, 2 no
 * such job. */
static int run_single(Runner *R, const char *id)
{
    char key[32];
    for (int k = 0; k < R->n_cal; k++) {
        sw_key_text(R->cal[k].key, key, sizeof key);
        if (!strncmp(id, "calibration-", 12) && !strcmp(id + 12, key)) {
            calibrate_locked(R, k);
            return R->cal[k].state == RS_FAILED;
        }
    }
    for (int r = 0; r < R->plan->n; r++) {
        if (strcmp(R->plan->run[r].id, id)) continue;
        if (R->cal_of[r] >= 0) calibrate_locked(R, R->cal_of[r]);
        run_now(R, R->n_cal + r);
        return R->state[r] == RS_FAILED;
    }
    fprintf(stderr, "pst: error: %s: no job '%s' in this sweep (ids: see plan.txt)\n", R->s->path, id);
    return DEM_EXIT_BADINPUT;
}

/* The local pool over every job; the exit status. */
static int run_pool(Runner *R, int quick)
{
    const Sweep *s = R->s;
    sw_plan_write(R, quick);
    const double t_start = sw_now_s();
    g_interrupted = 0;
    struct sigaction sa, old_sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_sigint;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old_sa);
    run_jobs(R);
    sigaction(SIGINT, &old_sa, NULL);
    for (int r = 0; r < R->plan->n; r++)
        if (R->state[r] == RS_PENDING) R->state[r] = RS_NOTRUN;
    const int bad_csv = sw_csv_write(R);
    const int bad_plan = sw_plan_write(R, quick);
    const int interrupted = g_interrupted != 0;
    if (R->n_cal > 0)
        fprintf(stderr, "sweep %s: %d calibrations, %d skipped (up to date), %d failed -> %s/\n", s->name, R->n_cal,
                R->cal_skipped, R->cal_failed, R->cal_dir);
    fprintf(stderr, "sweep %s: %d runs, %d skipped (up to date), %d failed, wall %.1f s%s -> %s/results.csv\n",
            s->name, R->plan->n, R->n_skipped, R->n_failed, sw_now_s() - t_start, interrupted ? " (interrupted)" : "",
            R->out);
    if (interrupted) return DEM_EXIT_INTERRUPTED;
    if (bad_csv == DEM_EXIT_BADINPUT || R->bad_input) return DEM_EXIT_BADINPUT;
    /* results.csv or plan.txt not written is a run-time failure, not bad input */
    return R->runtime_error || bad_csv || bad_plan ? DEM_EXIT_RUNTIME : R->n_failed ? DEM_EXIT_FAILED : DEM_EXIT_OK;
}

int sweep_run(const char *file, const SweepOptions *o)
{
    char err[2048];
    char *paths = dem_malloc(4 * PATHLEN);
    Sweep *s = dem_malloc(sizeof *s);
    SweepPlan plan = { 0, NULL };
    Runner R = { .plan = &plan };
    int status = runner_prepare(&R, file, o, s, paths, err, sizeof err);
    if (status == 0) {
        switch (o->mode) {
        case SWEEP_JOB: status = run_single(&R, o->job); break;
        case SWEEP_GATHER: status = sw_gather(&R); break;
        case SWEEP_EMIT_PARALLEL:
        case SWEEP_EMIT_SLURM: status = sw_emit(&R, o, file, err, sizeof err); break;
        default: status = run_pool(&R, o->quick);
        }
        if (status == DEM_EXIT_BADINPUT && o->mode != SWEEP_JOB) fprintf(stderr, "pst: error: %s\n", err);
    } else {
        fprintf(stderr, "pst: error: %s\n", err);
    }
    sw_runner_free(&R);
    sweep_plan_free(&plan);
    free(s);
    free(paths);
    return status;
}
