/* run.c -- see run.h. */
#include "run/run.h"

#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "analysis/insitu.h"
#include "analysis/markers.h"
#include "analysis/summary.h"
#include "bond/bond.h"
#include "contact/contact.h"
#include "core/clock.h"
#include "core/error.h"
#include "integrate/energy.h"
#include "integrate/integrate.h"
#include "io/atomic.h"
#include "io/jsonio.h"
#include "io/outputs.h"
#include "io/plot.h"
#include "run/checkpoint.h"
#include "run/record.h"
#include "wall/saw.h"

/* The analyses' results: summary.json's "analysis" object. */
static json_t *analysis_results(RunStreams *st, const Sim *s, const char *dir)
{
    json_t *o = jo_object();
    if (st->ana.any) summary_analysis(&st->ana, s, dir, o);
    return o;
}

static void progress_bar(const Sim *s, double t_end, double wall0, int final)
{
    double frac = fmin(1.0, s->t / t_end), el = wall_clock() - wall0;
    double eta = frac > 0.0 ? el * (1.0 - frac) / frac : 0.0;
    char bar[41];
    int fill = (int)(40 * frac);
    for (int k = 0; k < 40; k++) bar[k] = k < fill ? '#' : '.';
    bar[40] = '\0';
    fprintf(stderr, "\r[%s] %3.0f%%  t = %.3f s  ETA %.0f s ", bar, 100 * frac, s->t, eta);
    if (final) fputc('\n', stderr);
}

static void on_signal(int sig)
{
    (void)sig;
    run_interrupted = 1;
}

/* The run's figures (docs/GALLERY.md), with what the analyses found as
 * gnuplot variables: the outcome, l*, a_c and the onset, the strength. */
static void draw_plots(const Sim *s, const RunStreams *st, const json_t *analysis, const char *dir)
{
    char vars[2048];
    plot_vars_analysis(vars, sizeof vars, analysis, s->p.slab_tensile_strength);
    plot_run(dir, vars, "fig8_markers.gp");
    if (st->frames.n > 0 && (s->p.output_snapshot_times.automatic || s->p.output_snapshot_times.n > 0)) {
        plot_run(dir, vars, "fig7_snapshots.gp");
        if (st->ana.stress) plot_run(dir, vars, "fig14_stress.gp");
    }
    if (st->ana.crack) plot_run(dir, vars, "figA1_speed.gp");
    if (st->ana.any) plot_run(dir, vars, "fig_analysis.gp");
}

/* The PST run's hooks: outputs, snapshots, checkpoints, progress. */
typedef struct {
    RunStreams *st;
    const char *dir;
    const RunOptions *opt;
    double wall0, last_bar, t_end;
    double seg0;            /* wall clock since which st->wall_before does not count */
    int checkpoint_failed;
    int stopped;            /* stop_for_test has stopped the process */
} PstHook;

/* Whether pst_after_step writes anything after the step that ends at
 * s->t + s->dt (the conditions of run_streams_write_due and of the checkpoint).
 * The progress bar is drawn at the steps that write. */
static int pst_due(const Sim *s, void *ctx)
{
    RunStreams *st = ((PstHook *)ctx)->st;
    const double t = s->t + s->dt, eps = 0.5 * s->dt;
    return t + eps >= st->next_out || frames_due(&st->frames, s, t)
           || (st->checkpoint_every > 0.0 && t + eps >= st->next_checkpoint);
}

/* SNOWDEM_STOP_AT_CHECKPOINT=1 (tests): the process stops itself (SIGSTOP)
 * once its first periodic checkpoint is on disk, so that a test can signal a
 * run at a known point whatever the machine's speed, then continue it. */
static void stop_for_test(PstHook *h)
{
    const char *e = getenv("SNOWDEM_STOP_AT_CHECKPOINT");
    if (h->stopped || !e || strcmp(e, "1")) return;
    h->stopped = 1;
    raise(SIGSTOP);
}

static int pst_after_step(Sim *s, void *ctx)
{
    PstHook *h = ctx;
    RunStreams *st = h->st;
    double t0 = wall_clock();
    /* the crack runs on its own: the observer stops sawing and pulls the saw out */
    if (s->p.saw_stop_at_onset && st->ana.onset_found && !s->saw.withdrawn) saw_withdraw(s);
    run_streams_write_due(st, s, h->dir);
    /* a map of many runs needs the outcome, not the time after it */
    const int settled = s->p.run_stop_at_outcome && s->step % st->ana.interval == 0 && insitu_settled(&st->ana, s);
    if (st->checkpoint_every > 0.0 && s->t + 0.5 * s->dt >= st->next_checkpoint) {
        /* the next one first: a run resumed from this checkpoint goes on from there */
        while (st->next_checkpoint <= s->t + 0.5 * s->dt) st->next_checkpoint += st->checkpoint_every;
        st->wall_before += wall_clock() - h->seg0;
        h->seg0 = wall_clock();
        h->checkpoint_failed |= checkpoint_write(h->dir, s, st) != 0;
        stop_for_test(h);
    }
    s->timer[T_OUTPUT] += wall_clock() - t0;
    if (h->opt->progress && wall_clock() - h->last_bar > 0.25) {
        progress_bar(s, h->t_end, h->wall0, 0);
        h->last_bar = wall_clock();
    }
    return settled;
}

/* From the current state to t_end, then every output committed; the exit status. */
static int run_to_end(Sim *s, const TimestepReport *tr, const RunOptions *opt, RunStreams *st)
{
    const char *dir = opt->out_dir;
    const double t_end = s->p.run_t_end;
    signal(SIGINT, on_signal);
    signal(SIGTERM, on_signal);
    PstHook hk = {st, dir, opt, wall_clock(), 0.0, t_end, wall_clock(), 0, 0};
    RunHooks hooks = {NULL, pst_after_step, &hk, pst_due}; /* frames add no analysis sample (frames.h) */
    run_until(s, t_end, &st->ana, &hooks);
    if (opt->progress) progress_bar(s, t_end, hk.wall0, 1);
    const double wall = st->wall_before + wall_clock() - hk.seg0;
    /* interrupted: a checkpoint at the stop, so that nothing is lost */
    const char *keep = getenv("SNOWDEM_KEEP_FINAL_CHECKPOINT"); /* tests: the final state, compared */
    const int keep_final = !run_interrupted && keep && !strcmp(keep, "1");
    if ((run_interrupted && st->checkpoint_every > 0.0) || keep_final) {
        st->wall_before = wall;
        hk.checkpoint_failed |= checkpoint_write(dir, s, st) != 0;
    }
    int ok = run_streams_commit(st) == 0;
    json_t *analysis = analysis_results(st, s, dir);
    RunRecord rec = {st->scene, wall, st->settle_wall, s->step - st->step0, run_interrupted, analysis};
    ok &= record_write_breaks(s, dir) == 0;
    ok &= record_write_summary(s, tr, &rec, dir) == 0;
    frames_finish(&st->frames, s, &st->ana, dir, run_interrupted);
    if (s->p.output_plots && !run_interrupted) draw_plots(s, st, analysis, dir);
    json_decref(analysis);
    run_streams_free(st);
    if (!run_interrupted && !keep_final && st->checkpoint_every > 0.0) { /* done: nothing to resume */
        char path[4200];
        snprintf(path, sizeof path, "%s/%s", dir, CHECKPOINT_FILE);
        unlink(path);
    }
    if (run_interrupted)
        fprintf(stderr, "pst: INTERRUPTED at t = %.4f s: outputs are complete up to that time%s\n", s->t,
                st->checkpoint_every > 0.0 ? "; pst resume DIR continues the run" : "");
    fprintf(stderr, "pst: %s %d grains, %d bonds (%d broken), %ld steps of %.3g s, %.1f s wall -> %s\n",
            run_interrupted ? "stopped:" : "done:", s->g.n, s->b.n,
            s->b.n_broken[BOND_SLAB] + bonds_broken_weak_layer(&s->b), s->step - st->step0, s->dt, rec.wall_time_s, dir);
    if (run_interrupted) return DEM_EXIT_INTERRUPTED;
    return ok && !hk.checkpoint_failed ? DEM_EXIT_OK : DEM_EXIT_RUNTIME;
}

int run_pst(Sim *s, const TimestepReport *tr, const RunOptions *opt)
{
    const char *dir = opt->out_dir;
    signal(SIGINT, on_signal);
    signal(SIGTERM, on_signal);
    double wall0 = wall_clock();
    run_settle(s);
    static RunStreams st;
    memset(&st, 0, sizeof st);
    st.settle_wall = wall_clock() - wall0;
    st.step0 = s->step;
    st.checkpoint_every = opt->checkpoint_every;
    st.next_checkpoint = opt->checkpoint_every;
    snprintf(st.scene, sizeof st.scene, "%s", opt->scene_path ? opt->scene_path : "");
    run_streams_init(s, &st);
    run_streams_open(&st, dir);
    run_streams_write_due(&st, s, dir);
    st.wall_before = wall_clock() - wall0;
    return run_to_end(s, tr, opt, &st);
}

int run_resume(Sim *s, const TimestepReport *tr, const RunOptions *opt, RunStreams *st)
{
    if (opt->checkpoint_every > 0.0) {
        st->checkpoint_every = opt->checkpoint_every;
        st->next_checkpoint = s->t + opt->checkpoint_every;
    }
    return run_to_end(s, tr, opt, st);
}
