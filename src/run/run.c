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

static void timeseries_header(FILE *f)
{
    fprintf(f, "t_s,saw_x_m,kinetic_j,bond_elastic_j,contact_elastic_j,gravity_potential_j,"
               "broken_slab,broken_wl,contacts,saw_force_n,work_gravity_j,work_saw_j,dissipated_j,energy_balance_error\n");
}

static void timeseries_row(const Sim *s, FILE *f)
{
    fprintf(f, "%.6f,%.6f,%.9g,%.9g,%.9g,%.9g,%d,%d,%d,%.9g", s->t, s->saw.x_tip, kinetic_energy(s),
            bond_elastic_energy(s), s->p.effects_contacts ? contact_elastic_energy(s) : 0.0, gravity_potential(s),
            s->b.n_broken[BOND_SLAB], bonds_broken_weak_layer(&s->b), s->c.n, s->saw.fx_total);
    if (s->energy.on) {
        const EnergyReport e = energy_report(s);
        fprintf(f, ",%.9g,%.9g,%.9g,%.6e\n", e.work_gravity, e.work_saw, e.dissipated, e.balance_error);
    } else {
        fprintf(f, ",nan,nan,nan,nan\n");
    }
}

static void write_outputs_due(Sim *s, RunStreams *st, const char *dir)
{
    const double eps = 0.5 * s->dt;
    if (s->t + eps >= st->next_out) {
        timeseries_row(s, st->ts.f);
        markers_write(&st->markers, s, st->mk.f, NULL); /* streamed: the analysis reads the file back */
        st->next_out += s->p.output_interval;
    }
    frames_write_due(&st->frames, s, &st->ana, dir);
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
} PstHook;

/* Whether pst_after_step writes anything after the step that ends at
 * s->t + s->dt (the conditions of write_outputs_due and of the checkpoint).
 * The progress bar is drawn at the steps that write. */
static int pst_due(const Sim *s, void *ctx)
{
    RunStreams *st = ((PstHook *)ctx)->st;
    const double t = s->t + s->dt, eps = 0.5 * s->dt;
    return t + eps >= st->next_out || frames_due(&st->frames, s, t)
           || (st->checkpoint_every > 0.0 && t + eps >= st->next_checkpoint);
}

static int pst_after_step(Sim *s, void *ctx)
{
    PstHook *h = ctx;
    RunStreams *st = h->st;
    double t0 = wall_clock();
    /* the crack runs on its own: the observer stops sawing and pulls the saw out */
    if (s->p.saw_stop_at_onset && st->ana.onset_found && !s->saw.withdrawn) saw_withdraw(s);
    write_outputs_due(s, st, h->dir);
    /* a map of many runs needs the outcome, not the time after it */
    const int settled = s->p.run_stop_at_outcome && s->step % st->ana.interval == 0 && insitu_settled(&st->ana, s);
    if (st->checkpoint_every > 0.0 && s->t + 0.5 * s->dt >= st->next_checkpoint) {
        /* the next one first: a run resumed from this checkpoint goes on from there */
        while (st->next_checkpoint <= s->t + 0.5 * s->dt) st->next_checkpoint += st->checkpoint_every;
        st->wall_before += wall_clock() - h->seg0;
        h->seg0 = wall_clock();
        h->checkpoint_failed |= checkpoint_write(h->dir, s, st) != 0;
    }
    s->timer[T_OUTPUT] += wall_clock() - t0;
    if (h->opt->progress && wall_clock() - h->last_bar > 0.25) {
        progress_bar(s, h->t_end, h->wall0, 0);
        h->last_bar = wall_clock();
    }
    return settled;
}

void run_streams_init(Sim *s, RunStreams *st)
{
    markers_init(&st->markers, s);
    insitu_init(&st->ana, s);
    frames_init(&st->frames, s);
}

void run_streams_free(RunStreams *st)
{
    markers_free(&st->markers);
    insitu_free(&st->ana);
    frames_free(&st->frames);
}

/* From the current state to t_end, then every output committed; the exit status. */
static int run_to_end(Sim *s, const TimestepReport *tr, const RunOptions *opt, RunStreams *st)
{
    const char *dir = opt->out_dir;
    const double t_end = s->p.run_t_end;
    signal(SIGINT, on_signal);
    signal(SIGTERM, on_signal);
    PstHook hk = {st, dir, opt, wall_clock(), 0.0, t_end, wall_clock(), 0};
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
    int ok = atomic_commit(&st->ts) == 0;
    ok &= atomic_commit(&st->mk) == 0;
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
    insitu_open(&st.ana, dir);
    timeseries_header(atomic_open(&st.ts, dir, "timeseries.csv"));
    markers_write_header(atomic_open(&st.mk, dir, "markers.csv"));
    write_outputs_due(s, &st, dir);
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
