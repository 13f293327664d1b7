/* drive.c -- see drive.h. */
#include "run/drive.h"

#include <math.h>
#include <stdio.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "core/grains.h"
#include "engine/step.h"
#include "integrate/energy.h"
#include "scene/scene.h"

volatile int run_interrupted = 0;

/* Below this many mobile grains a second thread is not even tried: the team
 * plan (engine/schedule.h) would find it slower, after a trial that costs more than the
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
    if (p->analysis_energy && p->run_damping > 0.0) grains_alloc_damping(&s->g); /* before a checkpoint restores them */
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

