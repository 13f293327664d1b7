/* checkpoint_checks.c -- see checkpoint_checks.h. */
#include "run/checkpoint_checks.h"

#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

__attribute__((format(printf, 2, 3))) static int refuse(const CkCtx *c, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(c->why, c->len, fmt, ap);
    va_end(ap);
    return 1;
}

static double dbl_at(const void *data, long k) { return ((const double *)data)[k]; }
static int int_at(const void *data, long k) { return ((const int *)data)[k]; }
static long long_at(const void *data) { return *(const long *)data; }

/* Element index in a message: "[k]" for arrays, nothing for one value. */
static const char *at(long n, long k, char *buf, size_t len)
{
    if (n == 1) buf[0] = '\0';
    else snprintf(buf, len, "[%ld]", k);
    return buf;
}

/* A count v of elements of elem bytes each: in [0, hi], and no more than the
 * bytes left in the file could hold (checked before anything is allocated). */
static int count_ok(const CkCtx *c, long v, long hi, size_t elem, const char *what)
{
    if (v < 0) return refuse(c, " = %ld: a negative count of %s", v, what);
    if (v > hi) return refuse(c, " = %ld %s: more than this scene can have (%ld)", v, what, hi);
    if ((unsigned long)v > c->left / elem)
        return refuse(c, " = %ld %s: more than the %zu bytes left in the file hold", v, what, c->left);
    return 0;
}

/* ---- values ---------------------------------------------------------------------- */

int ck_finite(const CkCtx *c, const void *data, long n)
{
    char b[32];
    for (long k = 0; k < n; k++)
        if (!isfinite(dbl_at(data, k))) return refuse(c, "%s = %g is not finite", at(n, k, b, sizeof b), dbl_at(data, k));
    return 0;
}

int ck_measure(const CkCtx *c, const void *data, long n)
{
    char b[32];
    for (long k = 0; k < n; k++)
        if (isinf(dbl_at(data, k))) return refuse(c, "%s = %g is neither a number nor NaN (not measured)", at(n, k, b, sizeof b), dbl_at(data, k));
    return 0;
}

int ck_nonneg(const CkCtx *c, const void *data, long n)
{
    char b[32];
    for (long k = 0; k < n; k++)
        if (!(isfinite(dbl_at(data, k)) && dbl_at(data, k) >= 0.0))
            return refuse(c, "%s = %g is not a finite number >= 0", at(n, k, b, sizeof b), dbl_at(data, k));
    return 0;
}

int ck_flag(const CkCtx *c, const void *data, long n)
{
    char b[32];
    for (long k = 0; k < n; k++)
        if (int_at(data, k) != 0 && int_at(data, k) != 1) return refuse(c, "%s = %d is not 0 or 1", at(n, k, b, sizeof b), int_at(data, k));
    return 0;
}

int ck_time(const CkCtx *c, const void *data, long n)
{
    (void)n;
    const Sim *s = c->s;
    const double t = dbl_at(data, 0);
    if (!(isfinite(t) && t >= 0.0)) return refuse(c, " = %g is not a time of the run (finite, >= 0 s after the settling)", t);
    if (!(t + 0.5 * s->dt < s->p.run_t_end))
        return refuse(c, " = %g s: the run had finished (run.t_end = %g s): nothing to resume", t, s->p.run_t_end);
    return 0;
}

int ck_step(const CkCtx *c, const void *data, long n)
{
    (void)n;
    const long step = long_at(data);
    if (step < 0) return refuse(c, " = %ld is not a step count (>= 0)", step);
    return 0;
}

static int gravity_is(const CkCtx *c, double g, double full)
{
    if (g != full) return refuse(c, " = %g is not the scene's gravity after settling (%g m/s^2)", g, full);
    return 0;
}

int ck_gravity_x(const CkCtx *c, const void *data, long n)
{
    (void)n;
    return gravity_is(c, dbl_at(data, 0), c->s->gx_full);
}

int ck_gravity_y(const CkCtx *c, const void *data, long n)
{
    (void)n;
    return gravity_is(c, dbl_at(data, 0), c->s->gy_full);
}

int ck_damping(const CkCtx *c, const void *data, long n)
{
    (void)n;
    if (dbl_at(data, 0) != c->s->p.run_damping)
        return refuse(c, " = %g is not the run's damping (run.damping = %g)", dbl_at(data, 0), c->s->p.run_damping);
    return 0;
}

int ck_rebuilds(const CkCtx *c, const void *data, long n)
{
    (void)n;
    const long v = long_at(data);
    if (v < 0 || v > c->s->step + 1) return refuse(c, " = %ld is not a count of rebuilds in %ld steps", v, c->s->step);
    return 0;
}

int ck_energy(const CkCtx *c, const void *data, long n)
{
    (void)n;
    const Energy *e = data;
    if (e->on != c->s->p.analysis_energy)
        return refuse(c, ".on = %d, but analysis.energy = %d", e->on, c->s->p.analysis_energy);
    if (!(isfinite(e->contacts_folded) && isfinite(e->broken) && isfinite(e->e0)))
        return refuse(c, ": an energy sum is not finite (%g, %g, %g)", e->contacts_folded, e->broken, e->e0);
    return 0;
}

int ck_saw_tip(const CkCtx *c, const void *data, long n)
{
    (void)n;
    const double x = dbl_at(data, 0);
    if (!(isfinite(x) && fabs(x) <= CK_MAX_COORD_M)) return refuse(c, " = %g is not a position near the column", x);
    return 0;
}

int ck_saw_stop(const CkCtx *c, const void *data, long n)
{
    return dbl_at(data, 0) == INFINITY ? 0 : ck_saw_tip(c, data, n);
}

int ck_next_cut(const CkCtx *c, const void *data, long n)
{
    (void)n;
    const int v = int_at(data, 0), n_cut = ((const Saw *)c->owner)->n_cut;
    if (v < 0 || v > n_cut) return refuse(c, " = %d is not an index of the cut's %d bonds (0 .. %d)", v, n_cut, n_cut);
    return 0;
}

/* Bonds of kind k (all kinds: k < 0) that are broken. */
static long broken_bonds(const Bonds *b, int kind)
{
    long n = 0;
    for (int q = 0; q < b->n; q++) n += !b->intact[q] && (kind < 0 || b->kind[q] == kind);
    return n;
}

int ck_n_broken(const CkCtx *c, const void *data, long n)
{
    (void)n;
    const Bonds *b = c->owner;
    for (int k = 0; k < N_BOND_KINDS; k++) {
        const long want = broken_bonds(b, k);
        if (int_at(data, k) != want) return refuse(c, "[%d] = %d, but %ld bonds of that kind are broken", k, int_at(data, k), want);
    }
    return 0;
}

int ck_n_log(const CkCtx *c, const void *data, long n)
{
    (void)n;
    const Bonds *b = c->owner;
    const int v = int_at(data, 0);
    if (count_ok(c, v, b->n, 3 * sizeof(double), "breaks")) return 1; /* an entry: three doubles and more */
    const long want = broken_bonds(b, -1);
    if (v != want) return refuse(c, " = %d breaks logged, but %ld bonds are broken", v, want);
    return 0;
}

int ck_n_contacts(const CkCtx *c, const void *data, long n)
{
    (void)n;
    return count_ok(c, int_at(data, 0), (long)c->s->g.n * CK_MAX_CONTACTS_PER_GRAIN, sizeof(int), "contacts");
}

int ck_n_contig(const CkCtx *c, const void *data, long n)
{
    (void)n;
    const int v = int_at(data, 0), n_forms = ((const Insitu *)c->owner)->n_forms;
    if (v < 0 || v > n_forms) return refuse(c, " = %d is not a count of the %d weak-layer forms", v, n_forms);
    return 0;
}

int ck_log_seen(const CkCtx *c, const void *data, long n)
{
    (void)n;
    const int v = int_at(data, 0), n_log = c->s->b.n_log;
    if (v < 0 || v > n_log) return refuse(c, " = %d is not a count of the %d breaks logged", v, n_log);
    return 0;
}

int ck_rise_max(const CkCtx *c, const void *data, long n)
{
    (void)n;
    const double v = dbl_at(data, 0);
    if (!(isfinite(v) || v == -INFINITY)) return refuse(c, " = %g is not a height (or -inf before any)", v);
    return 0;
}

int ck_n_samples(const CkCtx *c, const void *data, long n)
{
    (void)n;
    const long v = long_at(data), most = c->s->step + 1;
    if (v < 0 || v > most) return refuse(c, " = %ld is not a count of samples in %ld steps", v, c->s->step);
    return 0;
}

int ck_n_points(const CkCtx *c, const void *data, long n)
{
    (void)n;
    return count_ok(c, int_at(data, 0), c->st->ana.ser.n, 2 * sizeof(double), "points");
}

/* Entries of a time list before t - dt, and up to t + dt: an output due
 * within a step of the state's time may or may not be written yet. */
static void times_around(const TimeList *tl, double t, double dt, int *done, int *due)
{
    *done = *due = 0;
    for (int k = 0; k < tl->n; k++) {
        *done += tl->t[k] < t - dt;
        *due += tl->t[k] <= t + dt;
    }
}

/* A list index: the outputs of the entries before t - dt done, none after t + dt. */
static int list_index_ok(const CkCtx *c, int v, const TimeList *tl, const char *what)
{
    int done, due;
    times_around(tl, c->s->t, c->s->dt, &done, &due);
    if (v < done || v > due) return refuse(c, " = %d: at t = %g s the %s done are %d .. %d", v, c->s->t, what, done, due);
    return 0;
}

int ck_next_snap(const CkCtx *c, const void *data, long n)
{
    (void)n;
    return list_index_ok(c, int_at(data, 0), &c->s->p.output_snapshot_times, "snapshots of output.snapshot_times");
}

int ck_next_vtk(const CkCtx *c, const void *data, long n)
{
    (void)n;
    return list_index_ok(c, int_at(data, 0), &c->s->p.output_vtk_times, "dumps of output.vtk_times");
}

int ck_next_tick(const CkCtx *c, const void *data, long n)
{
    (void)n;
    const long v = long_at(data);
    const double t = c->s->t, dt = c->s->dt, every = c->s->p.output_vtk_interval;
    /* ticks k every: those at or before t - dt are done, none after t + dt */
    long lo = every > 0.0 ? (long)floor((t - dt) / every) + 1 : 0;
    const long hi = every > 0.0 ? (long)floor((t + dt) / every) + 1 : 0;
    lo = lo > 0 ? lo : 0;
    if (v < lo || v > hi) return refuse(c, " = %ld: at t = %g s the next dump of output.vtk_interval is %ld .. %ld", v, t, lo, hi);
    return 0;
}

int ck_taken(const CkCtx *c, const void *data, long n)
{
    (void)n;
    const int v = int_at(data, 0);
    if (v < 0 || v >= 1 << N_FRAME_EVENTS) return refuse(c, " = %#x is not a set of the %d frame events", (unsigned)v, N_FRAME_EVENTS);
    return 0;
}

int ck_slab_broken_seen(const CkCtx *c, const void *data, long n)
{
    (void)n;
    const int v = int_at(data, 0), broken = c->s->b.n_broken[BOND_SLAB];
    if (v < 0 || v > broken) return refuse(c, " = %d is not a count of the %d slab bonds broken", v, broken);
    return 0;
}

int ck_next_hold(const CkCtx *c, const void *data, long n)
{
    (void)n;
    const Frames *fr = c->owner;
    const double v = dbl_at(data, 0), period = fr->hold_period, t = c->s->t, dt = c->s->dt;
    /* no frames: not read; infinity: no (more) copies; else the next is due
     * within a period (the catching-up loop must end) */
    if (!fr->on || v == INFINITY) return 0;
    if (!(isfinite(v) && period > 0.0 && v >= t - period - dt && v <= t + period + dt))
        return refuse(c, " = %g s is not within one period (%g s) of t = %g s", v, period, t);
    return 0;
}

int ck_n_frames(const CkCtx *c, const void *data, long n)
{
    (void)n;
    const int v = int_at(data, 0);
    if (v < 0 || v > FRAMES_MAX) return refuse(c, " = %d is not a count of frames (0 .. %d)", v, FRAMES_MAX);
    return 0;
}

int ck_frame_records(const CkCtx *c, const void *data, long n)
{
    (void)n;
    const FrameRecord *r = data;
    const int count = ((const Frames *)c->owner)->n;
    const double t = c->s->t, dt = c->s->dt;
    for (int k = 0; k < count; k++) {
        if (!(isfinite(r[k].t) && r[k].t >= -dt && r[k].t <= t + dt))
            return refuse(c, "[%d].t = %g s is not a time of the run up to %g s", k, r[k].t, t);
        if (r[k].event < 0 || r[k].event >= N_FRAME_EVENTS) return refuse(c, "[%d].event = %d is no frame event", k, r[k].event);
        if (r[k].what < 1 || r[k].what > (FRAME_SNAPSHOT | FRAME_VTK)) return refuse(c, "[%d].what = %d is no kind of frame", k, r[k].what);
        if (r[k].decimals < 3 || r[k].decimals > 9) return refuse(c, "[%d].decimals = %d is not 3 .. 9", k, r[k].decimals);
        const double m[] = { r[k].saw_x, r[k].front_x, r[k].dy_lo, r[k].dy_hi, r[k].sxx_lo, r[k].sxx_hi };
        for (size_t q = 0; q < sizeof m / sizeof m[0]; q++)
            if (isinf(m[q])) return refuse(c, "[%d]: a value of %g is neither a number nor NaN", k, m[q]);
    }
    return 0;
}

/* A copy of the state that is not valid (none taken yet) carries nothing:
 * its arrays are not read, so not checked. */
static int hold_unused(const CkCtx *c) { return !((const FrameHold *)c->owner)->valid; }

int ck_hold_coords(const CkCtx *c, const void *data, long n) { return hold_unused(c) ? 0 : ck_coords(c, data, n); }
int ck_hold_speeds(const CkCtx *c, const void *data, long n) { return hold_unused(c) ? 0 : ck_speeds(c, data, n); }
int ck_hold_finite(const CkCtx *c, const void *data, long n) { return hold_unused(c) ? 0 : ck_finite(c, data, n); }
int ck_hold_flags(const CkCtx *c, const void *data, long n) { return hold_unused(c) ? 0 : ck_flags8(c, data, n); }

int ck_hold_time(const CkCtx *c, const void *data, long n)
{
    (void)n;
    if (hold_unused(c)) return 0;
    const double v = dbl_at(data, 0);
    if (!(isfinite(v) && v >= -c->s->dt && v <= c->s->t + c->s->dt)) return refuse(c, " = %g s is not a time of the run up to %g s", v, c->s->t);
    return 0;
}

int ck_hold_step(const CkCtx *c, const void *data, long n)
{
    (void)n;
    if (hold_unused(c)) return 0;
    const long v = long_at(data);
    if (v < 0 || v > c->s->step) return refuse(c, " = %ld is not a step up to the state's %ld", v, c->s->step);
    return 0;
}

int ck_hold_modes(const CkCtx *c, const void *data, long n)
{
    if (hold_unused(c)) return 0;
    const uint8_t *mode = data, *intact = ((const FrameHold *)c->owner)->intact;
    for (long k = 0; k < n; k++) {
        if (intact[k] && mode[k] != BREAK_NONE) return refuse(c, "[%ld] = %d on an intact bond", k, mode[k]);
        if (!intact[k] && !(mode[k] >= BREAK_TENSION && mode[k] <= BREAK_SAW))
            return refuse(c, "[%ld] = %d is not a break mode (%d .. %d)", k, mode[k], BREAK_TENSION, BREAK_SAW);
    }
    return 0;
}

int ck_timers(const CkCtx *c, const void *data, long n)
{
    (void)n;
    return ck_nonneg(c, data, N_TIMERS);
}

int ck_next_out(const CkCtx *c, const void *data, long n)
{
    (void)n;
    const double v = dbl_at(data, 0), t = c->s->t, every = c->s->p.output_interval;
    /* the next row is due at most one interval after t (a row per step at most: it may lag) */
    if (!(isfinite(v) && v >= 0.0 && v <= t + every + c->s->dt))
        return refuse(c, " = %g s is not the next output after t = %g s (output.interval %g s)", v, t, every);
    return 0;
}

int ck_step0(const CkCtx *c, const void *data, long n)
{
    (void)n;
    const Sim *s = c->s;
    const long step0 = long_at(data);
    if (step0 < 0 || step0 > s->step) return refuse(c, " = %ld is not a step before the state's (%ld)", step0, s->step);
    /* t is the sum of the steps after the settling: rounding of that many sums, no more */
    const double steps = (double)(s->step - step0), t_steps = steps * s->dt;
    if (!(fabs(s->t - t_steps) <= 1e-9 * t_steps + 1e-3 * s->dt))
        return refuse(c, " = %ld: sim.t = %.17g s is not %ld steps of dt = %g s", step0, s->t, s->step - step0, s->dt);
    return 0;
}

int ck_every(const CkCtx *c, const void *data, long n)
{
    (void)n;
    const double v = dbl_at(data, 0);
    if (!(v == 0.0 || (v >= 1e-6 && v <= 1e3))) return refuse(c, " = %g is not 0 or an interval in 1e-6 .. 1000 s", v);
    return 0;
}

int ck_next_checkpoint(const CkCtx *c, const void *data, long n)
{
    (void)n;
    const double v = dbl_at(data, 0), every = c->st->checkpoint_every, t = c->s->t, dt = c->s->dt;
    if (!isfinite(v)) return refuse(c, " = %g s is not a time", v);
    /* the next one is due within one interval after t (else the catching-up loop would not end) */
    if (every > 0.0 && !(v >= t - every - dt && v <= t + every + dt))
        return refuse(c, " = %g s is not within one interval (%g s) of t = %g s", v, every, t);
    return 0;
}

int ck_scene(const CkCtx *c, const void *data, long n)
{
    (void)n;
    const size_t cap = sizeof c->st->scene;
    if (!memchr(data, '\0', cap)) return refuse(c, ": the path is not terminated within its %zu bytes", cap);
    return 0;
}

/* ---- arrays ---------------------------------------------------------------------- */

int ck_coords(const CkCtx *c, const void *data, long n)
{
    for (long k = 0; k < n; k++) {
        const double x = dbl_at(data, k);
        if (!(isfinite(x) && fabs(x) <= CK_MAX_COORD_M))
            return refuse(c, "[%ld] = %g is not a position within %g m of the column", k, x, CK_MAX_COORD_M);
    }
    return 0;
}

int ck_speeds(const CkCtx *c, const void *data, long n)
{
    for (long k = 0; k < n; k++) {
        const double v = dbl_at(data, k);
        if (!(isfinite(v) && fabs(v) <= CK_MAX_SPEED_MPS))
            return refuse(c, "[%ld] = %g m/s is not a grain's speed (at most %g m/s)", k, v, CK_MAX_SPEED_MPS);
    }
    return 0;
}

int ck_flags8(const CkCtx *c, const void *data, long n)
{
    const uint8_t *v = data;
    for (long k = 0; k < n; k++)
        if (v[k] > 1) return refuse(c, "[%ld] = %d is not 0 or 1", k, v[k]);
    return 0;
}

int ck_bond_modes(const CkCtx *c, const void *data, long n)
{
    const uint8_t *mode = data, *intact = ((const Bonds *)c->owner)->intact;
    for (long k = 0; k < n; k++) {
        if (intact[k] && mode[k] != BREAK_NONE) return refuse(c, "[%ld] = %d on an intact bond", k, mode[k]);
        if (!intact[k] && !(mode[k] >= BREAK_TENSION && mode[k] <= BREAK_SAW))
            return refuse(c, "[%ld] = %d is not a break mode (%d .. %d)", k, mode[k], BREAK_TENSION, BREAK_SAW);
    }
    return 0;
}

int ck_handovers(const CkCtx *c, const void *data, long n)
{
    const uint8_t *h = data, *intact = ((const Bonds *)c->owner)->intact;
    for (long k = 0; k < n; k++)
        if (h[k] > 1 || (h[k] && intact[k])) return refuse(c, "[%ld] = %d: only a broken bond hands over (0 or 1)", k, h[k]);
    return 0;
}

int ck_break_log(const CkCtx *c, const void *data, long n)
{
    const BreakEvent *e = data;
    const Bonds *b = c->owner;
    for (long k = 0; k < n; k++) {
        const int q = e[k].bond;
        if (q < 0 || q >= b->n) return refuse(c, "[%ld].bond = %d is not a bond of the scene (0 .. %d)", k, q, b->n - 1);
        if (b->intact[q] || e[k].i != b->i[q] || e[k].j != b->j[q] || e[k].kind != b->kind[q] || e[k].mode != b->mode[q])
            return refuse(c, "[%ld]: bond %d is not broken as the entry says", k, q);
        if (!(isfinite(e[k].t) && e[k].t == b->t_break[q] && isfinite(e[k].x) && isfinite(e[k].y)))
            return refuse(c, "[%ld]: bond %d's time or place is not its break's", k, q);
    }
    return 0;
}

static int grain_ok(const CkCtx *c, const char *side, long k, int v)
{
    if (v < 0 || v >= c->s->g.n) return refuse(c, "[%ld] = %d is not a grain of the scene (0 .. %d)%s", k, v, c->s->g.n - 1, side);
    return 0;
}

int ck_contact_i(const CkCtx *c, const void *data, long n)
{
    for (long k = 0; k < n; k++) {
        if (grain_ok(c, "", k, int_at(data, k))) return 1;
        if (k > 0 && int_at(data, k) < int_at(data, k - 1)) return refuse(c, "[%ld]: the pairs are not sorted by their first grain", k);
    }
    return 0;
}

int ck_contact_j(const CkCtx *c, const void *data, long n)
{
    const int *ci = ((const Contacts *)c->owner)->i;
    for (long k = 0; k < n; k++) {
        const int j = int_at(data, k);
        if (grain_ok(c, "", k, j)) return 1;
        if (j <= ci[k]) return refuse(c, "[%ld] = %d is not after the pair's first grain %d", k, j, ci[k]);
        if (k > 0 && ci[k] == ci[k - 1] && j <= int_at(data, k - 1))
            return refuse(c, "[%ld]: the pairs of grain %d are not sorted by their second grain", k, ci[k]);
    }
    return 0;
}

int ck_contact_first(const CkCtx *c, const void *data, long n)
{
    const Contacts *ct = c->owner;
    /* first[g] = the pairs whose first grain is below g (the pairs are sorted) */
    long below = 0;
    for (long g = 0; g < n; g++) {
        while (below < ct->n && ct->i[below] < g) below++;
        if (int_at(data, g) != below) return refuse(c, "[%ld] = %d, but %ld pairs come before grain %ld", g, int_at(data, g), below, g);
    }
    return 0;
}

/* ---- streams ------------------------------------------------------------------------ */

int ck_stream_mark(const CkCtx *c, const CheckpointStream *m, const char *name, int required)
{
    if (!memchr(m->name, '\0', sizeof m->name)) return refuse(c, ": the stream's name is not terminated within its %zu bytes", sizeof m->name);
    if (strchr(m->name, '/') || strstr(m->name, ".."))
        return refuse(c, ": the stream name '%.64s' leaves the run directory", m->name);
    if (m->offset == -1 && m->name[0] == '\0' && !required) return 0;
    if (strcmp(m->name, name)) return refuse(c, ": the stream is named '%.64s', not %s", m->name, name);
    if (m->offset < 0) return refuse(c, ": %s at offset %lld: not a length", name, (long long)m->offset);
    return 0;
}
