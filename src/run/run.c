/* run.c -- see run.h. */
#include "run.h"

#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "atomic.h"
#include "clock.h"
#include "bond.h"
#include "checkpoint.h"
#include "contact.h"
#include "energy.h"
#include "grains.h"
#include "insitu.h"
#include "integrate.h"
#include "jsonio.h"
#include "markers.h"
#include "micro.h"
#include "neigh.h"
#include "plot.h"
#include "record.h"
#include "saw.h"
#include "scene.h"
#include "step.h"
#include "vtk.h"

volatile int run_interrupted = 0;

/* Below this many mobile grains a second thread is not even tried: the team
 * plan (team.h) would find it slower, after a trial that costs more than the
 * run itself in the tests' tiny scenes. */
#define RUN_PARALLEL_MIN_GRAINS 1000

int run_team_size(const Sim *s)
{
#ifdef _OPENMP
    return s->g.n_mobile >= RUN_PARALLEL_MIN_GRAINS ? omp_get_max_threads() : 1;
#else
    (void)s;
    return 1;
#endif
}

int run_prepare(Sim *s, TimestepReport *tr, char *err, size_t errlen)
{
    const Params *p = &s->p;
    if (p->effects_saw && p->saw_mode == SAW_BLADE && !p->effects_contacts) {
        snprintf(err, errlen, "saw.mode = blade needs effects.contacts = on (the blade acts through the contact law); "
                              "use saw.mode = cut or switch contacts on");
        return 1;
    }
    if (p->effects_saw && !p->weak_layer_present) {
        snprintf(err, errlen, "effects.saw = on needs weak_layer.present = on (the saw cuts the weak layer)");
        return 1;
    }
    scene_build_pst(s);
    *tr = timestep_bound(s);
    if (p->run_dt_factor > 1.0) {
        snprintf(err, errlen,
                 "run.dt_factor = %g exceeds the stable bound: dt = %.4g s > dt_crit = %.4g s "
                 "(translation %.4g s, rotation %.4g s, damping factor %.3f); allowed 0.001 .. 1",
                 p->run_dt_factor, p->run_dt_factor * tr->dt_crit, tr->dt_crit, tr->dt_trans, tr->dt_rot,
                 tr->damping_factor);
        return 1;
    }
    s->dt_crit = tr->dt_crit;
    s->dt = p->run_dt_factor * tr->dt_crit;
    s->threads = run_team_size(s);
    return 0;
}

/* Settling: gravity rises linearly over the first SETTLE_RAMP of the
 * settling time, then holds; a load applied at once would overshoot its
 * static value by up to 2x and could break the weak layer before the saw. */
#define SETTLE_RAMP 0.6

void run_settle(Sim *s)
{
    const long n = (long)ceil(s->p.run_settle_time / s->dt);
    s->local_damping = s->p.run_settle_damping;
    s->t = -(double)n * s->dt;
    step_assemble(s, 1);
    if (n > 0) {
        step_set_ramp(s, s->t, SETTLE_RAMP * s->p.run_settle_time); /* before any force */
        s->gx = s->gy = 0.0;
    }
    step_prime(s);
    step_run(s, INFINITY, n, NULL, &run_interrupted);
    Grains *g = &s->g;
    for (int q = 0; q < g->n_mobile; q++) g->vx[q] = g->vy[q] = g->om[q] = 0.0;
    grains_set_reference(g);
    s->t = 0.0;
    s->local_damping = s->p.run_damping;
    s->gx = s->gx_full;
    s->gy = s->gy_full;
    s->energy.on = s->p.analysis_energy;
    step_assemble(s, 0);
    step_prime(s);
    energy_begin(s);
}

/* The analyses' results: summary.json's "analysis" object. */
static json_t *analysis_results(RunStreams *st, const Sim *s, const char *dir)
{
    json_t *o = jo_object();
    if (st->ana.any) insitu_finish(&st->ana, s, dir, o);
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

static void draw_plots(const Sim *s, const RunStreams *st, const char *dir)
{
    char vars[4096], one[256];
    plot_run(dir, "", "fig8_markers.gp");
    const TimeList *sn = &s->p.output_snapshot_times;
    if (sn->n > 0) {
        char files[2048] = "", times[1024] = "";
        for (int k = 0; k < sn->n; k++) {
            snprintf(one, sizeof one, "%ssnap_%.3f.csv", k ? " " : "", sn->t[k]);
            strncat(files, one, sizeof files - strlen(files) - 1);
            snprintf(one, sizeof one, "%s%.3f", k ? " " : "", sn->t[k]);
            strncat(times, one, sizeof times - strlen(times) - 1);
        }
        snprintf(vars, sizeof vars, "files='%s'; times='%s'", files, times);
        plot_run(dir, vars, "fig7_snapshots.gp");
    }
    if (st->ana.crack) plot_run(dir, "", "figA1_speed.gp");
    for (int k = 0; st->ana.stress && k < sn->n; k++) {
        const double xt = series_front_at(&st->ana.ser, sn->t[k]);
        snprintf(vars, sizeof vars, "file='stress_%.3f.csv'; t=%.3f; xtip=%.4f", sn->t[k], sn->t[k], isfinite(xt) ? xt : NAN);
        if (!isfinite(xt)) snprintf(vars, sizeof vars, "file='stress_%.3f.csv'; t=%.3f", sn->t[k], sn->t[k]);
        plot_run(dir, vars, "fig14_stress.gp");
    }
    if (st->ana.any) {
        if (isfinite(s->p.slab_tensile_strength)) snprintf(vars, sizeof vars, "sigma_t=%.6g", s->p.slab_tensile_strength);
        else vars[0] = '\0';
        plot_run(dir, vars, "fig_analysis.gp");
    }
}

/* The step loop's observer for run_until: the analyses at their interval
 * and when the hooks ask, then after_step. */
typedef struct {
    Insitu *ana;
    const RunHooks *h;
} UntilCtx;

static int until_due(const Sim *s, void *ctx)
{
    const UntilCtx *u = ctx;
    const RunHooks *h = u->h;
    int due = 0;
    if (u->ana && u->ana->any && ((s->step + 1) % u->ana->interval == 0 || (h->sample_now && h->sample_now(s, h->ctx))))
        due |= OBSERVE_SAMPLE;
    if (!h->due || h->due(s, h->ctx)) due |= OBSERVE_SERIAL;
    return due;
}

static void until_sample(Sim *s, void *ctx) { insitu_sample(((UntilCtx *)ctx)->ana, s); }

static int until_serial(Sim *s, void *ctx)
{
    const RunHooks *h = ((UntilCtx *)ctx)->h;
    return h->after_step ? h->after_step(s, h->ctx) : 0;
}

void run_until(Sim *s, double t_end, Insitu *ana, const RunHooks *h)
{
    UntilCtx u = {ana, h};
    const StepObserver obs = {until_due, until_sample, until_serial, &u};
    step_run(s, t_end, -1, &obs, &run_interrupted);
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

static int pst_sample_now(const Sim *s, void *ctx) { return run_streams_snapshot_due(((PstHook *)ctx)->st, s, s->t + s->dt); }

/* Whether pst_after_step writes anything after the step that ends at
 * s->t + s->dt (the conditions of write_outputs_due and of the checkpoint).
 * The progress bar is drawn at the steps that write. */
static int pst_due(const Sim *s, void *ctx)
{
    RunStreams *st = ((PstHook *)ctx)->st;
    const double t = s->t + s->dt, eps = 0.5 * s->dt;
    return t + eps >= st->next_out || t + eps >= vtk_schedule_next(&st->vtk, &s->p, eps, 0) || run_streams_snapshot_due(st, s, t)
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
    RunHooks hooks = {pst_sample_now, pst_after_step, &hk, pst_due};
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
    vtk_write_collections(&s->p, dir, s->t, 0.5 * s->dt);
    json_decref(analysis);
    if (s->p.output_plots && !run_interrupted) draw_plots(s, st, dir);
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
    if (run_interrupted) return 130;
    return ok && !hk.checkpoint_failed ? 0 : 3;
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
