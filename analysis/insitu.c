/* insitu.c -- the in-situ sampler: set-up, the samples, the outcome decided
 * from them.  See insitu.h. */
#include "analysis/insitu.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "analysis/arrest.h"
#include "analysis/beam.h"
#include "analysis/love.h"
#include "analysis/outcome.h"
#include "core/error.h"
#include "core/snow.h"

/* ---- set-up ------------------------------------------------------------- */

/* The form of each weak-layer bond, from its rest midpoint: form m spans
 * [m pitch, (m+1) pitch) of the column (src/scene/pst.c). */
static void map_bonds_to_forms(Insitu *a, const Sim *s)
{
    const Bonds *b = &s->b;
    const Grains *g = &s->g;
    a->bond_form = dem_malloc((size_t)(b->n ? b->n : 1) * sizeof(int));
    for (int k = 0; k < b->n; k++) {
        a->bond_form[k] = -1;
        if (b->kind[k] == BOND_SLAB || a->pitch <= 0.0) continue;
        const double xm = 0.5 * (g->x_ref[b->i[k]] + g->x_ref[b->j[k]]);
        const int m = (int)floor((xm - s->wl_x0) / a->pitch);
        if (m >= 0 && m < a->n_forms) a->bond_form[k] = m;
    }
}

void insitu_init(Insitu *a, const Sim *s)
{
    const Params *p = &s->p;
    memset(a, 0, sizeof *a);
    a->crack = p->analysis_crack;
    a->stress = p->analysis_stress;
    a->arrest = p->analysis_arrest;
    a->beam = p->analysis_beam;
    a->any = a->crack || a->stress || a->arrest || a->beam;
    a->interval = p->analysis_interval;
    a->onset_gap_m = p->analysis_onset_gap;
    series_init(&a->ser);
    a->pitch = s->wl_pitch;
    a->n_forms = s->wl_n_forms;
    a->form_failed = dem_calloc((size_t)(a->n_forms ? a->n_forms : 1), 1);
    map_bonds_to_forms(a, s);
    a->t_attached = a->saw_attached = a->t_onset = a->a_c = NAN;
    a->rise_max = -INFINITY;
    a->rise_x = a->rise_t = a->surface_y = NAN;
    if (a->stress) {
        a->sxx = dem_calloc((size_t)s->g.n, sizeof(double));
        a->syy = dem_calloc((size_t)s->g.n, sizeof(double));
        a->sxy = dem_calloc((size_t)s->g.n, sizeof(double));
    }
}

void insitu_open(Insitu *a, const char *dir)
{
    if (a->any) series_open(&a->ser, dir);
}

void insitu_free(Insitu *a)
{
    free(a->bond_form);
    free(a->form_failed);
    free(a->sxx);
    free(a->syy);
    free(a->sxy);
    series_free(&a->ser);
    memset(a, 0, sizeof *a);
}

/* ---- sampling ----------------------------------------------------------- */

/* New breakages since the last sample mark their form failed; the front
 * is the end of the run of failed forms starting at the saw's end (x = 0). */
static double wl_front(Insitu *a, const Sim *s)
{
    const Bonds *b = &s->b;
    for (; a->log_seen < b->n_log; a->log_seen++) {
        const int m = a->bond_form[b->log[a->log_seen].bond];
        if (m >= 0) a->form_failed[m] = 1;
    }
    while (a->n_contig < a->n_forms && a->form_failed[a->n_contig]) a->n_contig++;
    return s->wl_x0 + a->n_contig * a->pitch;
}

static void track_onset(Insitu *a, double t, double saw, double front)
{
    if (a->onset_found) return;
    const double tip = fmax(saw, 0.0), lead = front - tip;
    if (lead <= a->pitch) {
        a->t_attached = t;
        a->saw_attached = tip;
    } else if (lead > a->onset_gap_m) {
        a->onset_found = 1;
        a->t_onset = t;
        a->a_c = isnan(a->saw_attached) ? 0.0 : a->saw_attached;
    }
}

/* Grains thrown above the slab (Fig. 7): the highest any mobile grain's top
 * has been above the slab's surface at rest (the top of its top row). */
static void track_rise(Insitu *a, const Sim *s)
{
    const Grains *g = &s->g;
    const SlabLattice *lt = &s->lattice;
    if (isnan(a->surface_y)) {
        a->surface_y = -INFINITY;
        for (int ix = 0; ix < lt->nx && lt->ny > 0; ix++) {
            const int q = lt->grain[(lt->ny - 1) * lt->nx + ix];
            a->surface_y = fmax(a->surface_y, g->y_ref[q] + g->r[q]);
        }
    }
    for (int q = 0; q < g->n_mobile; q++) {
        const double up = g->y[q] + g->r[q] - a->surface_y;
        if (up > a->rise_max) {
            a->rise_max = up;
            a->rise_x = g->x[q];
            a->rise_t = s->t;
        }
    }
}

void insitu_sample(Insitu *a, const Sim *s)
{
    if (a->stress) love_stress(s, a->sxx, a->syy, a->sxy);
#pragma omp single
    {
        if (a->crack) track_rise(a, s);
        const Params *p = &s->p;
        const double front = wl_front(a, s);
        double smax = NAN, smax_x = NAN, sbeam = NAN;
        if (a->stress) smax = love_surface_max(s, a->sxx, front, &smax_x);
        if (a->beam) sbeam = beam_sigma_xx(p->slab_density, s->slab_thickness, p->geometry_slope_deg * M_PI / 180.0, front);
        if (a->crack) track_onset(a, s->t, s->saw.x_tip, front);
        const SeriesSample smp = {s->t, s->saw.x_tip, front, smax, smax_x, sbeam};
        series_add(&a->ser, &smp, a->onset_found && s->t >= a->t_onset, s->column_length, a->onset_gap_m);
    }
}

void insitu_stress_map(Insitu *a, const Sim *s, const char *dir, double t_snap)
{
    if (!a->stress) return;
    char name[64];
    snprintf(name, sizeof name, "stress_%.3f.csv", t_snap);
    love_write_map(s, a->sxx, s->p.analysis_map_spacing, dir, name);
}

/* ---- the outcome so far ------------------------------------------------- */

Arrest insitu_slab_crack(const Sim *s)
{
    const SlabLattice *lt = &s->lattice;
    const int nb = (lt->nx - 1) * lt->ny;
    double *tb = dem_malloc((size_t)(nb > 0 ? nb : 1) * sizeof(double));
    for (int k = 0; k < nb; k++) {
        const int bond = lt->hbond[k];
        tb[k] = bond >= 0 && !s->b.intact[bond] ? s->b.t_break[bond] : INFINITY;
    }
    Arrest r = arrest_detect(tb, lt->nx, lt->ny, lt->x0, lt->pitch, s->p.analysis_crack_depth);
    free(tb);
    return r;
}

/* When the saw reached its stop or the column's end (NaN before; the saw
 * runs at constant speed from saw.start_x, src/wall/saw.c); t = 0 without a saw. */
static double saw_done_time(const Sim *s)
{
    const Params *p = &s->p;
    if (!p->effects_saw) return 0.0;
    const double t = (fmin(p->saw_stop_x, s->column_length) - p->saw_start_x) / p->saw_speed;
    return s->t >= t ? t : NAN;
}

/* What outcome.h decides from: the onset, the front's end, farthest position
 * and last advance (analysis.csv's series), the slab crack r, the saw, and now. */
static OutcomeInput outcome_input(const Insitu *a, const Sim *s, const Arrest *r)
{
    const Points *adv = &a->ser.advances;
    const OutcomeInput in = {a->onset_found, a->ser.t_front_end, a->ser.front_last,
                             adv->n > 0 ? adv->t[adv->n - 1] : NAN, s->t, r->outcome == ARREST_SF, r->t_fracture,
                             r->l_star, saw_done_time(s), s->p.analysis_arrest_wait};
    return in;
}

/* The slab crack, the outcome's inputs and the outcome they decide, now. */
Decision insitu_decide(const Insitu *a, const Sim *s)
{
    Decision d;
    d.r = insitu_slab_crack(s);
    d.in = outcome_input(a, s, &d.r);
    d.o = outcome_decide(&d.in);
    return d;
}

int insitu_settled(const Insitu *a, const Sim *s)
{
    if (!a->crack || !a->arrest) return 0;
    const Decision d = insitu_decide(a, s);
    return outcome_settled(&d.in, &d.o);
}

double insitu_foundation_stiffness(const Sim *s)
{
    const SlabLattice *lt = &s->lattice;
    if (!lt->grain || lt->nx == 0) return NAN;
    double sink = 0.0;
    for (int ix = 0; ix < lt->nx; ix++) sink += lt->y0 - s->g.y_ref[lt->grain[ix]];
    sink /= lt->nx;
    const double q = snow_slab_load(s->p.slab_density, s->slab_thickness, snow_rad(s->p.geometry_slope_deg));
    return sink > 0.0 ? q / sink : NAN;
}
