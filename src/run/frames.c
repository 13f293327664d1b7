/* frames.c -- the frames of a run: their schedule, the copy kept before the
 * onset, the files of each, and their lists.  See frames.h. */
#include "run/frames.h"

#include <gsl/gsl_sort.h>
#include <gsl/gsl_statistics_double.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "analysis/love.h"
#include "core/error.h"
#include "io/atomic.h"
#include "io/outputs.h"
#include "io/vtk.h"

static const char *const EVENT_NAME[N_FRAME_EVENTS] = {"time", "before_onset", "onset", "slab_fracture",
                                                       "front_end", "arrest", "end"};

const char *frame_event_name(int event) { return event >= 0 && event < N_FRAME_EVENTS ? EVENT_NAME[event] : "?"; }

/* ---- set-up ----------------------------------------------------------------------- */

static void hold_alloc(FrameHold *h, const Sim *s, int stress)
{
    const size_t n = (size_t)(s->g.n ? s->g.n : 1), nb = (size_t)(s->b.n ? s->b.n : 1);
    h->x = dem_malloc(n * sizeof(double));
    h->y = dem_malloc(n * sizeof(double));
    h->vx = dem_malloc(n * sizeof(double));
    h->vy = dem_malloc(n * sizeof(double));
    h->om = dem_malloc(n * sizeof(double));
    if (stress) {
        h->sxx = dem_malloc(n * sizeof(double));
        h->syy = dem_malloc(n * sizeof(double));
        h->sxy = dem_malloc(n * sizeof(double));
    }
    h->intact = dem_malloc(nb);
    h->mode = dem_malloc(nb);
    h->fn = dem_malloc(nb * sizeof(double));
    h->fs = dem_malloc(nb * sizeof(double));
    h->mom = dem_malloc(nb * sizeof(double));
}

static void hold_free(FrameHold *h)
{
    double *d[] = {h->x, h->y, h->vx, h->vy, h->om, h->sxx, h->syy, h->sxy, h->fn, h->fs, h->mom};
    for (size_t k = 0; k < sizeof d / sizeof d[0]; k++) free(d[k]);
    free(h->intact);
    free(h->mode);
    memset(h, 0, sizeof *h);
}

void frames_init(Frames *fr, const Sim *s)
{
    const Params *p = &s->p;
    memset(fr, 0, sizeof *fr);
    fr->snap_auto = p->output_snapshot_times.automatic;
    fr->vtk_auto = p->output_vtk_times.automatic;
    fr->on = fr->snap_auto || fr->vtk_auto || p->output_snapshot_times.n > 0 || p->output_vtk_times.n > 0
             || p->output_vtk_interval > 0.0;
    if (!fr->on) return;
    fr->stress = p->analysis_stress;
    const size_t n = (size_t)(s->g.n ? s->g.n : 1);
    if (fr->stress) {
        fr->sxx = dem_malloc(n * sizeof(double));
        fr->syy = dem_malloc(n * sizeof(double));
        fr->sxy = dem_malloc(n * sizeof(double));
    }
    fr->next_hold = INFINITY;
    /* the copies before the onset: only when the events pick the frames and
     * the analysis that finds the onset runs */
    if ((fr->snap_auto || fr->vtk_auto) && p->analysis_crack) {
        fr->hold_period = 0.5 * p->analysis_onset_gap / p->saw_speed;
        fr->next_hold = 0.0;
        hold_alloc(&fr->hold_a, s, fr->stress);
        hold_alloc(&fr->hold_b, s, fr->stress);
    }
}

void frames_free(Frames *fr)
{
    hold_free(&fr->hold_a);
    hold_free(&fr->hold_b);
    free(fr->sxx);
    free(fr->syy);
    free(fr->sxy);
    memset(fr, 0, sizeof *fr);
}

/* ---- names ------------------------------------------------------------------------- */

/* Decimals that print x exactly enough to tell frames apart: 3 to 9. */
static int decimals_for(double x)
{
    int d = 3;
    while (d < 9 && fabs(x * pow(10.0, d) - round(x * pow(10.0, d))) > 1e-6 * fmax(1.0, fabs(x) * pow(10.0, d))) d++;
    return d;
}

/* Decimals of the timed VTK names: 3, or what the interval and the listed
 * times need (0.0005 -> 4), so that no two dumps share a name. */
static int vtk_decimals(const Params *p)
{
    int d = p->output_vtk_interval > 0.0 ? decimals_for(p->output_vtk_interval) : 3;
    for (int k = 0; k < p->output_vtk_times.n; k++) {
        const int dk = decimals_for(p->output_vtk_times.t[k]);
        if (dk > d) d = dk;
    }
    return d;
}

static void frame_name(char *buf, size_t n, const char *what, int decimals, double t, const char *ext)
{
    snprintf(buf, n, "%s_%.*f.%s", what, decimals, t, ext);
}

/* ---- the timed VTK schedule: output.vtk_times merged with the interval ------------------ */

/* The next timed VTK time not before the schedule's position (INFINITY when
 * none is left up to t_end); advance = 1 moves past it (a time given both
 * ways, equal within half a step, is one dump). */
static double vtk_next(int *next_vtk, long *next_tick, const Params *p, double half_dt, int advance)
{
    const TimeList *vt = &p->output_vtk_times;
    const double dt_i = p->output_vtk_interval;
    const double a = *next_vtk < vt->n ? vt->t[*next_vtk] : INFINITY;
    double b = dt_i > 0.0 ? (double)*next_tick * dt_i : INFINITY;
    if (b > p->run_t_end + half_dt) b = INFINITY;
    const double t = fmin(a, b);
    if (advance && isfinite(t)) {
        if (a <= t + half_dt) ++*next_vtk;
        if (b <= t + half_dt) ++*next_tick;
    }
    return t;
}

/* Whether a timed VTK frame (a listed time, an interval tick) of another
 * step has the name an event frame at t would get with d decimals: one of
 * the same step (within half_dt) writes the same file, and is no clash. */
static int timed_vtk_named(const Params *p, double t, int d, double half_dt)
{
    const int dv = vtk_decimals(p);
    char name[96], other[96];
    frame_name(name, sizeof name, "grains", d, t, "vtp");
    for (int k = 0; k < p->output_vtk_times.n; k++) {
        const double tk = p->output_vtk_times.t[k];
        frame_name(other, sizeof other, "grains", dv, tk, "vtp");
        if (!strcmp(other, name) && fabs(tk - t) > half_dt) return 1;
    }
    const double dt_i = p->output_vtk_interval;
    const long k0 = dt_i > 0.0 ? lround(t / dt_i) : 0;
    for (long k = k0 - 1; dt_i > 0.0 && k <= k0 + 1; k++) {
        const double tk = (double)k * dt_i;
        if (k < 0 || tk > p->run_t_end + half_dt) continue; /* as vtk_next */
        frame_name(other, sizeof other, "grains", dv, tk, "vtp");
        if (!strcmp(other, name) && fabs(tk - t) > half_dt) return 1;
    }
    return 0;
}

/* Decimals for an event frame at t: the fewest (3 or more) that give it a
 * name no earlier frame of its kinds has, nor a timed VTK frame. */
static int event_decimals(const Frames *fr, const Params *p, double t, int what, double half_dt)
{
    char name[96], other[96];
    for (int d = 3;; d++) {
        frame_name(name, sizeof name, "grains", d, t, "vtp");
        int clash = d < 9 && (what & FRAME_VTK) && timed_vtk_named(p, t, d, half_dt);
        for (int k = 0; k < fr->n && !clash && d < 9; k++) {
            frame_name(other, sizeof other, "grains", fr->rec[k].decimals, fr->rec[k].t, "vtp");
            clash = (fr->rec[k].what & what) && !strcmp(name, other);
        }
        if (!clash) return d;
    }
}

/* ---- one frame ------------------------------------------------------------------------ */

/* Love stress of the current state by this thread alone, in a team of one
 * of its own: love_stress is a work-shared loop, and the caller may be the
 * one thread of the step loop's team doing the serial part. */
static void frame_love(const Sim *s, double *sxx, double *syy, double *sxy)
{
#pragma omp parallel num_threads(1)
    love_stress(s, sxx, syy, sxy);
}

/* The q-quantiles (lo, hi) of v over the slab's grains; NaN without any. */
static void slab_quantiles(const Sim *s, const double *v, double q_lo, double q_hi, double *lo, double *hi,
                           double (*value)(const Sim *s, const double *v, int k))
{
    const Grains *g = &s->g;
    double *a = dem_malloc((size_t)(g->n ? g->n : 1) * sizeof(double));
    size_t n = 0;
    for (int k = 0; k < g->n; k++)
        if (g->layer[k] == LAYER_SLAB) a[n++] = value(s, v, k);
    *lo = *hi = NAN;
    if (n > 0) {
        gsl_sort(a, 1, n);
        *lo = gsl_stats_quantile_from_sorted_data(a, 1, n, q_lo);
        *hi = gsl_stats_quantile_from_sorted_data(a, 1, n, q_hi);
    }
    free(a);
}

static double drop_of(const Sim *s, const double *y, int k) { return s->g.y_ref[k] - y[k]; }
static double value_of(const Sim *s, const double *v, int k)
{
    (void)s;
    return v[k];
}

/* The files of frame f (event, listed or not), and its record. */
static void frame_write(Frames *fr, const Sim *s, const Frame *f, int event, double t, int what, double saw_x,
                        double front_x, const char *dir)
{
    const Params *p = &s->p;
    DEM_CHECK(fr->n < FRAMES_MAX, "frames: more than %d frames", FRAMES_MAX);
    FrameRecord *r = &fr->rec[fr->n];
    *r = (FrameRecord){t, saw_x, front_x, NAN, NAN, NAN, NAN, event, what, 3, 0};
    r->decimals = event == FE_LISTED ? decimals_for(t) : event_decimals(fr, p, t, what, 0.5 * s->dt);
    char name[96];
    if (what & FRAME_SNAPSHOT) {
        frame_name(name, sizeof name, "snap", r->decimals, t, "csv");
        snapshot_write(s, f, dir, name);
        slab_quantiles(s, f->y, 0.05, 0.95, &r->dy_lo, &r->dy_hi, drop_of);
        if (f->sxx && s->lattice.grain) {
            frame_name(name, sizeof name, "stress", r->decimals, t, "csv");
            love_write_map(s, f->sxx, p->analysis_map_spacing, dir, name);
            slab_quantiles(s, f->sxx, 0.01, 0.99, &r->sxx_lo, &r->sxx_hi, value_of);
        }
    }
    if (what & FRAME_VTK) {
        frame_name(name, sizeof name, "grains", r->decimals, t, "vtp");
        vtk_write_grains(s, f, dir, name);
        frame_name(name, sizeof name, "bonds", r->decimals, t, "vtp");
        vtk_write_bonds(s, f, dir, name);
    }
    fr->n++;
}

/* The saw tip and the weak-layer front now (NaN when not measured). */
static double saw_now(const Sim *s) { return s->p.effects_saw ? s->saw.x_tip : NAN; }
static double front_now(const Insitu *ana) { return ana && ana->crack ? ana->ser.front_last : NAN; }

/* A frame of the live state. */
static void frame_now(Frames *fr, const Sim *s, const Insitu *ana, int event, double t, int what, const char *dir)
{
    if (fr->stress) frame_love(s, fr->sxx, fr->syy, fr->sxy);
    const Frame f = frame_of_sim(s, fr->stress ? fr->sxx : NULL, fr->syy, fr->sxy);
    frame_write(fr, s, &f, event, t, what, saw_now(s), front_now(ana), dir);
}

/* What an event frame writes: the outputs whose times are auto. */
static int auto_what(const Frames *fr) { return (fr->snap_auto ? FRAME_SNAPSHOT : 0) | (fr->vtk_auto ? FRAME_VTK : 0); }

/* ---- the copies before the onset ------------------------------------------------------------ */

/* The state now into the older copy (or an unused one). */
static void hold_capture(Frames *fr, const Sim *s, const Insitu *ana)
{
    FrameHold *h = !fr->hold_a.valid || (fr->hold_b.valid && fr->hold_a.t <= fr->hold_b.t) ? &fr->hold_a : &fr->hold_b;
    const size_t n = (size_t)s->g.n, nb = (size_t)s->b.n;
    const Grains *g = &s->g;
    const Bonds *b = &s->b;
    memcpy(h->x, g->x, n * sizeof(double));
    memcpy(h->y, g->y, n * sizeof(double));
    memcpy(h->vx, g->vx, n * sizeof(double));
    memcpy(h->vy, g->vy, n * sizeof(double));
    memcpy(h->om, g->om, n * sizeof(double));
    if (h->sxx) frame_love(s, h->sxx, h->syy, h->sxy);
    memcpy(h->intact, b->intact, nb);
    memcpy(h->mode, b->mode, nb);
    memcpy(h->fn, b->fn, nb * sizeof(double));
    memcpy(h->fs, b->fs, nb * sizeof(double));
    memcpy(h->mom, b->mom, nb * sizeof(double));
    h->t = s->t;
    h->step = s->step;
    h->saw_x = saw_now(s);
    h->front_x = front_now(ana);
    h->valid = 1;
}

/* The before_onset frame at the onset: the older copy, at least P before. */
static void hold_write(Frames *fr, const Sim *s, double t_onset, const char *dir)
{
    const FrameHold *a = &fr->hold_a, *b = &fr->hold_b, *h = NULL;
    const int a_ok = a->valid && a->t < t_onset, b_ok = b->valid && b->t < t_onset;
    if (a_ok && b_ok) h = a->t <= b->t ? a : b;
    else h = a_ok ? a : b_ok ? b : NULL;
    if (h) {
        const Frame f = {h->t, h->step, h->x, h->y, h->vx, h->vy, h->om, h->sxx, h->syy, h->sxy,
                         h->intact, h->mode, h->fn, h->fs, h->mom};
        frame_write(fr, s, &f, FE_BEFORE_ONSET, h->t, auto_what(fr), h->saw_x, h->front_x, dir);
    }
    fr->hold_a.valid = fr->hold_b.valid = 0;
    fr->next_hold = INFINITY;
}

/* ---- events ----------------------------------------------------------------------------------- */

static int taken(const Frames *fr, int event) { return (fr->taken >> event) & 1; }

/* The event after the onset that ends the crack's run, if one happened
 * since the last check: a slab crack, the front at the far end, or the
 * front standing still (frames.h); FE_LISTED when none. */
static int run_ending_event(Frames *fr, const Sim *s, const Insitu *a)
{
    const int broken = s->b.n_broken[BOND_SLAB];
    if (a->arrest && broken != fr->slab_broken_seen) { /* a pass over the slab's bonds only when one broke */
        fr->slab_broken_seen = broken;
        if (insitu_slab_crack(s).outcome == ARREST_SF) return FE_SLAB_FRACTURE;
    }
    if (!isnan(a->ser.t_front_end)) return FE_FRONT_END;
    const Points *adv = &a->ser.advances;
    const double t_last = adv->n > 0 ? adv->t[adv->n - 1] : a->t_onset;
    if (s->t - t_last >= s->p.analysis_arrest_wait) return FE_ARREST;
    return FE_LISTED;
}

/* The event frames due at this analysis sample. */
static void event_frames(Frames *fr, const Sim *s, const Insitu *a, const char *dir)
{
    if (!a || !a->crack || !a->onset_found) return;
    if (!taken(fr, FE_ONSET)) {
        hold_write(fr, s, a->t_onset, dir);
        frame_now(fr, s, a, FE_ONSET, s->t, auto_what(fr), dir);
        fr->taken |= 1 << FE_BEFORE_ONSET | 1 << FE_ONSET;
        fr->slab_broken_seen = -1; /* a crack older than the onset counts at the first check */
        return;
    }
    if (taken(fr, FE_SLAB_FRACTURE)) return; /* (the bit stands for the whole group) */
    const int e = run_ending_event(fr, s, a);
    if (e == FE_LISTED) return;
    frame_now(fr, s, a, e, s->t, auto_what(fr), dir);
    fr->taken |= 1 << FE_SLAB_FRACTURE | 1 << FE_FRONT_END | 1 << FE_ARREST;
}

/* ---- the schedule ------------------------------------------------------------------------------ */

int frames_due(const Frames *fr, const Sim *s, double t)
{
    if (!fr->on) return 0;
    const Params *p = &s->p;
    const double eps = 0.5 * s->dt;
    const TimeList *sn = &p->output_snapshot_times;
    int nv = fr->next_vtk;
    long nt = fr->next_tick;
    return t + eps >= fr->next_hold || (fr->next_snap < sn->n && t + eps >= sn->t[fr->next_snap])
           || t + eps >= vtk_next(&nv, &nt, p, eps, 0);
}

void frames_write_due(Frames *fr, const Sim *s, const Insitu *ana, const char *dir)
{
    if (!fr->on) return;
    const Params *p = &s->p;
    const double eps = 0.5 * s->dt;
    if ((fr->snap_auto || fr->vtk_auto) && ana && ana->any && s->step % ana->interval == 0) event_frames(fr, s, ana, dir);
    if (s->t + eps >= fr->next_hold) {
        hold_capture(fr, s, ana);
        while (fr->next_hold <= s->t + eps) fr->next_hold += fr->hold_period;
    }
    const TimeList *sn = &p->output_snapshot_times;
    for (; fr->next_snap < sn->n && s->t + eps >= sn->t[fr->next_snap]; fr->next_snap++)
        frame_now(fr, s, ana, FE_LISTED, sn->t[fr->next_snap], FRAME_SNAPSHOT, dir);
    const int d = vtk_decimals(p);
    char name[96];
    for (double tv; s->t + eps >= (tv = vtk_next(&fr->next_vtk, &fr->next_tick, p, eps, 0));) {
        if (fr->stress) frame_love(s, fr->sxx, fr->syy, fr->sxy);
        const Frame f = frame_of_sim(s, fr->stress ? fr->sxx : NULL, fr->syy, fr->sxy);
        frame_name(name, sizeof name, "grains", d, tv, "vtp");
        vtk_write_grains(s, &f, dir, name);
        frame_name(name, sizeof name, "bonds", d, tv, "vtp");
        vtk_write_bonds(s, &f, dir, name);
        vtk_next(&fr->next_vtk, &fr->next_tick, p, eps, 1);
    }
}

/* ---- the lists ------------------------------------------------------------------------------------ */

/* snapshots.csv: the snapshot frames in time order. */
static void write_snapshot_list(const Frames *fr, const char *dir)
{
    int order[FRAMES_MAX], n = 0;
    for (int k = 0; k < fr->n; k++)
        if (fr->rec[k].what & FRAME_SNAPSHOT) order[n++] = k;
    for (int a = 1; a < n; a++) /* insertion sort: a handful of rows, the copy before the onset out of place */
        for (int b = a; b > 0 && fr->rec[order[b]].t < fr->rec[order[b - 1]].t; b--) {
            const int tmp = order[b];
            order[b] = order[b - 1];
            order[b - 1] = tmp;
        }
    AtomicFile af;
    FILE *f = atomic_open(&af, dir, "snapshots.csv");
    out_csv_header(f, OG_snapshots);
    for (int k = 0; k < n; k++) {
        const FrameRecord *r = &fr->rec[order[k]];
        fprintf(f, "%.9g,%s,%.*f,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n", r->t, frame_event_name(r->event), r->decimals, r->t,
                r->saw_x, r->front_x, r->dy_lo, r->dy_hi, r->sxx_lo, r->sxx_hi);
    }
    atomic_commit(&af);
}

/* grains.pvd and bonds.pvd: the event frames and the timed dumps up to
 * t_last, in time order, each name once. */
static void write_collections(const Frames *fr, const Params *p, const char *dir, double t_last, double half_dt)
{
    int cap = fr->n + 16, n = 0, nv = 0;
    long nt = 0;
    double *t = dem_malloc((size_t)cap * sizeof(double));
    int *dec = dem_malloc((size_t)cap * sizeof(int));
    for (int k = 0; k < fr->n; k++)
        if (fr->rec[k].what & FRAME_VTK) t[n] = fr->rec[k].t, dec[n++] = fr->rec[k].decimals;
    for (double tv; (tv = vtk_next(&nv, &nt, p, half_dt, 1)) <= t_last + half_dt;) {
        if (n == cap) {
            cap *= 2;
            t = dem_realloc(t, (size_t)cap * sizeof(double));
            dec = dem_realloc(dec, (size_t)cap * sizeof(int));
        }
        t[n] = tv, dec[n++] = vtk_decimals(p);
    }
    if (n > 0) {
        size_t *idx = dem_malloc((size_t)n * sizeof(size_t));
        gsl_sort_index(idx, t, 1, (size_t)n);
        double *ts = dem_malloc((size_t)n * sizeof(double));
        char **names = dem_malloc((size_t)n * sizeof(char *));
        const char *const what[2] = {"grains", "bonds"};
        for (int w = 0; w < 2; w++) {
            int m = 0;
            for (int k = 0; k < n; k++) {
                char name[96];
                frame_name(name, sizeof name, what[w], dec[idx[k]], t[idx[k]], "vtp");
                if (m > 0 && !strcmp(name, names[m - 1])) continue;
                names[m] = dem_malloc(strlen(name) + 1);
                strcpy(names[m], name);
                ts[m++] = t[idx[k]];
            }
            char pvd[32];
            snprintf(pvd, sizeof pvd, "%s.pvd", what[w]);
            vtk_write_collection(dir, pvd, ts, (const char *const *)names, m);
            for (int k = 0; k < m; k++) free(names[k]);
        }
        free(idx);
        free(ts);
        free(names);
    }
    free(t);
    free(dec);
}

void frames_finish(Frames *fr, const Sim *s, const Insitu *ana, const char *dir, int interrupted)
{
    if (!fr->on) return;
    if (!interrupted && (fr->snap_auto || fr->vtk_auto) && !taken(fr, FE_END)) {
        frame_now(fr, s, ana, FE_END, s->t, auto_what(fr), dir);
        fr->taken |= 1 << FE_END;
    }
    int snaps = 0;
    for (int k = 0; k < fr->n; k++) snaps += (fr->rec[k].what & FRAME_SNAPSHOT) != 0;
    if (snaps > 0) write_snapshot_list(fr, dir);
    write_collections(fr, &s->p, dir, s->t, 0.5 * s->dt);
}
