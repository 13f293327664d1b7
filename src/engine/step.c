/* step.c -- the phases of one time step, the loop of steps and its team.  See step.h.
 *
 * Sharing rules that make the barriers of step.h sufficient:
 *  - A thread's share of the grains is the same in every pass (team_share),
 *    so D of a step and A of the next need no barrier between them.
 *  - Anything the whole team decides on is either computed by every thread
 *    from state nobody writes at that moment (the plan, s->t and s->step
 *    during C, the observer's due()), or combined from per-thread cells after
 *    a barrier (failing bonds, largest displacement, the primary thread's
 *    stop request): no thread can take a different branch.
 *  - Shared scalars are written by the primary thread only where no other
 *    thread reads them: s->gx/gy (gravity ramp) in C, read in D; s->t and
 *    s->step at the end of a fused D+A pass, read after barrier 1.  Between
 *    barrier 2 and barrier 1 threads use a private copy of the time (tl).
 *  - The primary thread's stop request (an interrupt, the segment's budget
 *    spent: team.h) goes to its cell before barrier 1 and is read by every
 *    thread before barrier 2, the earliest the primary thread writes the
 *    next one.
 */
#include "engine/step.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/clock.h"

#include "bond/bond.h"
#include "contact/contact.h"
#include "core/error.h"
#include "core/team.h"
#include "integrate/integrate.h"
#include "neigh/neigh.h"
#include "wall/rig.h"
#include "wall/saw.h"

void step_assemble(Sim *s, int settling)
{
    const Params *p = &s->p;
    StepPlan *pl = &s->plan;
    const int damp = p->effects_damping, energy = s->energy.on && !settling;
    const int saw = p->effects_saw && !settling;
    memset(pl, 0, sizeof *pl);
    bonds_prepare(&s->b, &s->g, &s->law);
    pl->neighbours = p->effects_contacts;
    pl->contacts = p->effects_contacts ? contact_stage(p->effects_friction, damp, energy) : NULL;
    pl->bonds_stable = s->b.n_stable > 0 ? bond_stage(0, damp, energy) : NULL;
    pl->bonds_breakable = s->b.n_stable < s->b.n ? bond_stage(1, damp, energy) : NULL;
    pl->blade = saw && s->saw.mode == SAW_BLADE;
    pl->cut = saw && s->saw.mode == SAW_CUT;
    pl->rigs = s->n_rigs > 0;
    pl->gravity = p->effects_gravity;
    pl->damped = settling || s->local_damping > 0.0;
}

void step_set_ramp(Sim *s, double t0, double ramp)
{
    s->plan.settling = 1;
    s->plan.ramp_t0 = t0;
    s->plan.ramp_time = ramp;
}

void step_describe(const Sim *s, char *buf, size_t len)
{
    const StepPlan *pl = &s->plan;
    const char *part[] = {pl->rigs ? "rig" : NULL, pl->settling ? "gravity_ramp" : NULL,
                          pl->neighbours ? "neighbours" : NULL, pl->cut ? "saw_cut" : NULL,
                          pl->blade ? "saw_blade" : NULL, pl->contacts ? "contacts" : NULL,
                          pl->bonds_stable ? "bonds" : NULL, pl->bonds_breakable ? "bonds_breakable" : NULL,
                          "gather+kick+drift", pl->bonds_breakable ? "breaks" : NULL};
    size_t used = 0;
    buf[0] = '\0';
    for (size_t k = 0; k < sizeof part / sizeof part[0] && used < len; k++)
        if (part[k]) used += (size_t)snprintf(buf + used, len - used, "%s%s", used ? "," : "", part[k]);
}

/* ---- the phases ------------------------------------------------------------------ */

#ifdef _OPENMP
#define ON_PRIMARY (omp_get_thread_num() == 0)
#else
#define ON_PRIMARY 1
#endif

/* Decisions each thread takes privately before barrier 1, from state that
 * nobody writes between the last barrier and barrier 1. */
typedef struct {
    int need_rebuild;       /* a bond broke with contact history to hand over */
    int cut_due;            /* the saw cut reaches a bond in this step */
    double t;               /* time at the start of this step */
    double clock;           /* primary thread: wall clock at the last timer mark */
    double mark;            /* working since (loop_barrier), or -1 */
} Private;

/* The primary thread's time since the last mark goes to `timer` (< 0: to
 * none, e.g. the observer's, which times its output itself). */
static void timer_mark(Sim *s, Private *pv, int timer)
{
    if (!ON_PRIMARY) return;
    const double now = wall_clock();
    if (timer >= 0) s->timer[timer] += now - pv->clock;
    pv->clock = now;
}

/* End of A (each thread): what the step needs to know before barrier 1.  The
 * primary thread also moves the plates, whose grains no pass touches. */
static void close_positions(Sim *s, Private *pv)
{
    const StepPlan *pl = &s->plan;
    pv->need_rebuild = s->need_rebuild;
    pv->cut_due = pl->cut && saw_cut_due(s, pv->t);
    if (pl->rigs && ON_PRIMARY) {
        rig_move(s);
        /* the plates' displacement counts for the neighbour list too */
        const Grains *g = &s->g;
        double move2 = team_get0(CELL_MAX_MOVE2);
        for (int k = 0; k < s->n_rigs; k++)
            for (int m = 0; m < s->rig[k].n; m++) {
                const int q = s->rig[k].grain[m];
                const double dx = g->x[q] - g->x_build[q], dy = g->y[q] - g->y_build[q], d2 = dx * dx + dy * dy;
                move2 = d2 > move2 ? d2 : move2;
            }
        team_put(CELL_MAX_MOVE2, move2);
    }
}

/* After barrier 1: the neighbour list and the saw cut, before any pair force. */
static void before_forces(Sim *s, Private *pv)
{
    const StepPlan *pl = &s->plan;
    if (pl->neighbours) {
        if (neigh_rebuild_due(s, pv->need_rebuild, team_max(CELL_MAX_MOVE2))) neigh_rebuild(s);
        timer_mark(s, pv, T_NEIGH);
    }
    if (pv->cut_due) {
#pragma omp single
        saw_cut(s);
        timer_mark(s, pv, T_SAW);
    } else if (pl->cut && ON_PRIMARY) {
        s->saw.x_tip = saw_tip(s, pv->t + s->dt); /* read only after the step */
    }
}

/* C: the serial parts on the primary thread, then every thread's share of
 * the pair kernels.  No barrier at the end (the caller has it). */
static void pair_forces(Sim *s, Private *pv)
{
    const StepPlan *pl = &s->plan;
    if (ON_PRIMARY) {
        if (pl->settling) { /* gravity in force at t + dt; read in D only */
            const double ramp = pl->ramp_time;
            const double f = ramp > 0.0 ? fmin(1.0, (s->t + s->dt - pl->ramp_t0) / ramp) : 1.0;
            s->gx = f * s->gx_full;
            s->gy = f * s->gy_full;
        }
        if (pl->blade) {
            saw_blade(s);
            timer_mark(s, pv, T_SAW);
        }
    }
    if (pl->contacts) {
        pl->contacts(s);
        timer_mark(s, pv, T_CONTACT);
    }
    if (pl->bonds_stable) pl->bonds_stable(s);
    if (pl->bonds_breakable) pl->bonds_breakable(s);
    timer_mark(s, pv, T_BOND);
}

/* S: the serial end of a step (one thread): breaks, then the clock. */
static void close_step(Sim *s, int failing, int advance)
{
    if (failing) {
        bond_apply_breaks_serial(s);
    }
    if (advance) {
        s->step++;
        s->t += s->dt;
    }
}

static void private_init(Sim *s, Private *pv)
{
    pv->t = s->t;
    pv->clock = wall_clock();
    pv->mark = pv->clock;
    (void)s;
}

/* After barrier 2: bonds at their failure point, over the team. */
static int failing_bonds(const Sim *s) { return s->plan.bonds_breakable ? team_sum(CELL_FAILING) > 0.0 : 0; }

/* From barrier 1 to the end of D (velocities complete), by every thread;
 * returns whether bonds failed (S breaks them). */
static int forces_and_kick(Sim *s, Private *pv)
{
#pragma omp barrier
    before_forces(s, pv);
    pair_forces(s, pv);
#pragma omp barrier
    const int failing = failing_bonds(s);
    integrate_pass(s, PASS_GATHER | PASS_KICK2);
    timer_mark(s, pv, T_GATHER);
#pragma omp barrier
    return failing;
}

void step_prime(Sim *s)
{
    double dt = s->dt;
    s->dt = 0.0; /* no history increments, no velocity change: forces only */
    Private pv;
    private_init(s, &pv);
    integrate_pass(s, PASS_MEASURE);
    close_positions(s, &pv);
    const int failing = forces_and_kick(s, &pv);
#pragma omp single
    close_step(s, failing, 0);
    s->dt = dt;
}

/* ---- the loop ----------------------------------------------------------------- */

typedef struct {
    double t_end;
    long max_steps;         /* steps of this segment */
    double wall0;           /* the segment started at wall0 */
    double out0;            /* s->timer[T_OUTPUT] at wall0 */
    const TeamPlan *tp;     /* its budgets (team_segment_over); NULL: none (step_once) */
    const StepObserver *obs;
    volatile int *interrupt;
    int stopped;            /* shared: the observer stopped the run (written by the primary thread) */
} Segment;

/* Each thread's working time in a segment (for the balance of the shares,
 * team_plan_balance) and its waits at barriers 1 and 2 (SNOWDEM_TEAM_TRACE
 * prints them): the time from leaving one barrier of the loop to reaching
 * the next counts as work, but for the serial end of a step (S and the
 * observer) which one thread does while the others wait. */
typedef struct {
    _Alignas(64) double work, wait[2];
} Account;
static Account account[TEAM_MAX];

/* The loop's barrier `slot` (0: barrier 1, 1: barrier 2, 2: before S), timed
 * when the team has more than one thread; pv->mark < 0: not working since. */
static void loop_barrier(Private *pv, int slot)
{
    const int r = team_rank();
    if (team_size() == 1 || r >= TEAM_MAX) {
#pragma omp barrier
        return;
    }
    const double a = wall_clock();
    if (pv->mark >= 0.0) account[r].work += a - pv->mark;
#pragma omp barrier
    const double b = wall_clock();
    if (slot < 2) account[r].wait[slot] += b - a;
    pv->mark = slot < 2 ? b : -1.0;
}

/* One segment: every thread of the team runs this; returns the steps done. */
static long segment_steps(Sim *s, Segment *sg)
{
    const StepObserver *obs = sg->obs;
    Private pv;
    private_init(s, &pv);
    long k = 0;
    int opened = 0; /* the last pass already did this step's A */
    for (;;) {
        if (!opened) {
            integrate_pass(s, PASS_KICK1 | PASS_DRIFT | PASS_MEASURE);
            close_positions(s, &pv);
            timer_mark(s, &pv, T_INTEGRATE);
        }
        if (ON_PRIMARY) { /* an interrupt, or the segment's budget is spent: one decision, read after barrier 1 */
            const double spent = pv.clock - sg->wall0 - (s->timer[T_OUTPUT] - sg->out0);
            team_put(CELL_STOP, (sg->interrupt && *sg->interrupt) || (sg->tp && team_segment_over(sg->tp, k, spent)));
        }
        loop_barrier(&pv, 0);
        /* read before barrier 2: the primary thread writes the next one after it */
        const int stop_asked = team_get0(CELL_STOP) != 0.0;
        before_forces(s, &pv);
        /* what the end of this step needs, decided on settled state: every
         * thread the same (step.h) */
        const double t_next = pv.t + s->dt;
        const int last = k + 1 >= sg->max_steps || !(t_next < sg->t_end - 0.5 * s->dt);
        const int due = obs ? (obs->due ? obs->due(s, obs->ctx) : OBSERVE_SAMPLE | OBSERVE_SERIAL) : 0;
        const int stop = last || stop_asked;
        pair_forces(s, &pv);
        loop_barrier(&pv, 1);
        const int failing = failing_bonds(s);
        k++;
        if (!failing && !stop && !due) {
            /* nobody looks at the end of this step: close it and open the next in one pass */
            integrate_pass(s, PASS_GATHER | PASS_KICK2 | PASS_KICK1 | PASS_DRIFT | PASS_MEASURE);
            pv.t = t_next;
            if (ON_PRIMARY) { /* nobody reads them before barrier 1 */
                s->step++;
                s->t = t_next;
            }
            close_positions(s, &pv);
            timer_mark(s, &pv, T_GATHER);
            opened = 1;
            continue;
        }
        integrate_pass(s, PASS_GATHER | PASS_KICK2);
        timer_mark(s, &pv, T_GATHER);
        loop_barrier(&pv, 2);
        /* S on the primary thread; the observer's serial part with it unless
         * an analysis sample (all threads) must come first */
        const int sample = due & OBSERVE_SAMPLE;
        if (ON_PRIMARY) {
            close_step(s, failing, 1);
            timer_mark(s, &pv, T_BREAK);
            if (obs && !sample) sg->stopped |= obs->serial(s, obs->ctx);
        }
#pragma omp barrier
        if (sample) {
            obs->sample(s, obs->ctx);
            if (ON_PRIMARY) sg->stopped |= obs->serial(s, obs->ctx);
#pragma omp barrier
        }
        timer_mark(s, &pv, -1);
        pv.mark = wall_clock(); /* working again: the next A */
        const int halt = stop || sg->stopped;
        pv.t = t_next;
        if (halt) break;
        opened = 0;
    }
    return k;
}

/* One step is a segment of one step, with no observer and no budget: the
 * same phases as every step of step_run, by whatever team calls it. */
void step_once(Sim *s)
{
    Segment sg = {INFINITY, 1, wall_clock(), s->timer[T_OUTPUT], NULL, NULL, NULL, 0};
    segment_steps(s, &sg);
}

long step_run(Sim *s, double t_end, long max_steps, const StepObserver *obs, volatile int *interrupt)
{
    TeamPlan *tp = &s->team;
    if (tp->max_threads != (s->threads > 1 ? s->threads : 1)) team_plan_init(tp, s->threads);
    long done = 0;
    Segment sg = {t_end, 0, 0.0, 0.0, tp, obs, interrupt, 0};
    while ((max_steps < 0 || done < max_steps) && s->t < t_end - 0.5 * s->dt && !(interrupt && *interrupt) && !sg.stopped) {
        long n;
        const int threads = team_plan_next(tp, &n);
        if (max_steps >= 0 && n > max_steps - done) n = max_steps - done;
        sg.max_steps = n;
        long steps = 0;
        const double w0 = wall_clock();
        sg.wall0 = w0;
        sg.out0 = s->timer[T_OUTPUT];
#pragma omp parallel num_threads(threads) if (threads > 1) shared(sg, steps)
        {
            const long k = segment_steps(s, &sg);
#pragma omp master
            steps = k;
        }
        team_plan_record(tp, threads, steps, wall_clock() - w0 - (s->timer[T_OUTPUT] - sg.out0));
        if (threads > 1) {
            double work[TEAM_MAX];
            for (int r = 0; r < threads && r < TEAM_MAX; r++) work[r] = account[r].work;
            if (tp->trace) {
                fprintf(stderr, "   work, waits at barriers 1 and 2 (s), share:");
                for (int r = 0; r < threads && r < TEAM_MAX; r++)
                    fprintf(stderr, "  thread %d %.4f %.4f %.4f %.3f", r, account[r].work, account[r].wait[0],
                            account[r].wait[1], team_cut_size == threads ? team_cut[r + 1] - team_cut[r] : 1.0 / threads);
                fputc('\n', stderr);
            }
            team_plan_balance(tp, threads, steps, work);
            memset(account, 0, sizeof account);
        }
        done += steps;
    }
    return done;
}
