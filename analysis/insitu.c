/* insitu.c -- scheduling and bookkeeping of the in-situ analyses.  See insitu.h. */
#include "analysis/insitu.h"

#include <gsl/gsl_fit.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "analysis/arrest.h"
#include "analysis/beam.h"
#include "analysis/love.h"
#include "analysis/outcome.h"
#include "core/error.h"
#include "io/atomic.h"
#include "io/jsonio.h"

/* ---- set-up ------------------------------------------------------------- */

/* Lambda of each weak-layer bond, from its rest midpoint: form m spans
 * [m pitch, (m+1) pitch) of the column (src/scene/pst.c). */
static void map_bonds_to_lambdas(Insitu *a, const Sim *s)
{
    const Bonds *b = &s->b;
    const Grains *g = &s->g;
    a->bond_tri = dem_malloc((size_t)(b->n ? b->n : 1) * sizeof(int));
    for (int k = 0; k < b->n; k++) {
        a->bond_tri[k] = -1;
        if (b->kind[k] == BOND_SLAB || a->pitch <= 0.0) continue;
        const double xm = 0.5 * (g->x_ref[b->i[k]] + g->x_ref[b->j[k]]);
        const int m = (int)floor((xm - s->wl_x0) / a->pitch);
        if (m >= 0 && m < a->n_tri) a->bond_tri[k] = m;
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
    a->n_tri = s->wl_n_forms;
    a->tri_failed = dem_calloc((size_t)(a->n_tri ? a->n_tri : 1), 1);
    map_bonds_to_lambdas(a, s);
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
    free(a->bond_tri);
    free(a->tri_failed);
    free(a->sxx);
    free(a->syy);
    free(a->sxy);
    series_free(&a->ser);
    memset(a, 0, sizeof *a);
}

/* ---- sampling ----------------------------------------------------------- */

/* New breakages since the last sample mark their Lambda failed; the front
 * is the end of the run of failed forms starting at the saw's end (x = 0). */
static double wl_front(Insitu *a, const Sim *s)
{
    const Bonds *b = &s->b;
    for (; a->log_seen < b->n_log; a->log_seen++) {
        const int m = a->bond_tri[b->log[a->log_seen].bond];
        if (m >= 0) a->tri_failed[m] = 1;
    }
    while (a->n_contig < a->n_tri && a->tri_failed[a->n_contig]) a->n_contig++;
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

/* ---- results ------------------------------------------------------------ */

/* Speed of the WL front: least squares over the samples after the onset
 * while the front is between 10 % and 90 % of the column, one point per
 * advance of the front (series.h keeps them), on one side of x_split (m):
 * the side with more points, the nearer one on a tie. */
static double front_speed(const Insitu *a, double x_split)
{
    const Points *f = &a->ser.fit;
    int n_below = 0;
    for (int k = 0; k < f->n; k++) n_below += f->x[k] < x_split;
    const int below = n_below >= f->n - n_below;
    double *t = dem_malloc((size_t)(f->n > 0 ? f->n : 1) * sizeof(double));
    double *x = dem_malloc((size_t)(f->n > 0 ? f->n : 1) * sizeof(double));
    size_t n = 0;
    for (int k = 0; k < f->n; k++)
        if ((f->x[k] < x_split) == below) t[n] = f->t[k], x[n++] = f->x[k];
    double c0, c1 = NAN, v00, v01, v11, ss;
    if (n < 3 || gsl_fit_linear(t, 1, x, 1, n, &c0, &c1, &v00, &v01, &v11, &ss) != 0) c1 = NAN;
    free(t);
    free(x);
    return c1;
}

static void write_speed_files(const CrackSpeed *cs, MarkerRows *m, const char *dir)
{
    AtomicFile af;
    FILE *f = atomic_open(&af, dir, "crack_speed.csv");
    fprintf(f, "threshold_m,speed_mps,r2,n_fit,plateau\n");
    for (int k = 0; k < cs->n_thr; k++)
        fprintf(f, "%.6g,%.6g,%.6g,%d,%d\n", cs->thr[k], cs->speed[k], cs->r2[k], cs->n_fit[k],
                k >= cs->plateau_lo && k <= cs->plateau_hi && cs->plateau_lo >= 0);
    atomic_commit(&af);
    f = atomic_open(&af, dir, "crack_tip.csv");
    fprintf(f, "t_s,threshold_m,x_m\n");
    rows_write_tips(m, cs->thr, cs->n_thr, f);
    atomic_commit(&af);
}

/* fit_split: the slab crack that splits the front-speed fit (m; front_fit_split). */
static void finish_crack(Insitu *a, const Sim *s, MarkerRows *m, double fit_split, const char *dir, json_t *json)
{
    const Params *p = &s->p;
    double thr[CS_MAX_THRESHOLDS];
    int n_thr = p->analysis_thresholds.n;
    if (n_thr > 0) memcpy(thr, p->analysis_thresholds.t, (size_t)n_thr * sizeof(double));
    else n_thr = rows_auto_thresholds(m, thr);
    CrackSpeed cs;
    char err[512] = "";
    memset(&cs, 0, sizeof cs);
    cs.speed_mean = NAN;
    if (n_thr > 0 && rows_crack_speed(m, thr, n_thr, &cs, err, sizeof err) == 0) write_speed_files(&cs, m, dir);
    jo_num(json, "critical_length_m", a->a_c);
    jo_num(json, "onset_time_s", a->t_onset);
    crack_speed_json(json, &cs);
    if (n_thr == 0) snprintf(err, sizeof err, "no collapse (h_c below %g m): no crack speed", CS_MIN_COLLAPSE);
    const double ce = sqrt(p->slab_youngs_modulus / p->slab_density);
    /* a front faster than the slab's elastic waves is not a crack running
     * under a bending slab (near-simultaneous collapse, broken slab): flag it */
    if (!err[0] && cs.speed_mean > ce)
        snprintf(err, sizeof err, "c = %.0f m/s exceeds the elastic wave speed %.0f m/s: the markers did not see a crack-like "
                 "front (simultaneous collapse or broken slab); use crack_speed_wl_front_mps", cs.speed_mean, ce);
    jo_bool(json, "crack_speed_valid", !err[0] && isfinite(cs.speed_mean));
    if (err[0]) jo_str(json, "crack_speed_note", err);
    jo_num(json, "crack_speed_wl_front_mps", front_speed(a, fit_split));
}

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
typedef struct {
    Arrest r;
    OutcomeInput in;
    Outcome o;
} Decision;

static Decision decide_outcome(const Insitu *a, const Sim *s)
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
    const Decision d = decide_outcome(a, s);
    return outcome_settled(&d.in, &d.o);
}

/* END, SF or ARR (docs/MODEL.md section 13, analysis/outcome.h), with where
 * and when; the slab crack is reported whether or not it stopped the crack. */
static void finish_outcome(const Insitu *a, const Decision *d, json_t *json)
{
    const Arrest *r = &d->r;
    const OutcomeInput *in = &d->in;
    const Outcome *o = &d->o;
    jo_str(json, "outcome", outcome_name(o->outcome));
    jo_str(json, "outcome_reason", o->why);
    jo_num(json, "propagation_distance_m", o->l_star_m);
    jo_num(json, "arrest_distance_m", o->arrest_x_m);
    jo_num(json, "arrest_time_s", o->arrest_time_s);
    jo_num(json, "wl_front_end_time_s", in->t_front_end);
    jo_num(json, "wl_front_max_m", in->front_x);
    jo_num(json, "wl_front_stop_time_s", in->t_front_stop);
    jo_num(json, "slab_fracture_x_m", r->l_star);
    jo_num(json, "slab_fracture_time_s", r->t_fracture);
    /* where the front was when the slab broke: in a column shorter than that
     * the crack would have reached the end first (pst advise --column-length) */
    jo_num(json, "wl_front_at_slab_fracture_m", isfinite(r->t_fracture) ? series_front_at(&a->ser, r->t_fracture) : NAN);
    jo_bool(json, "slab_fracture_after_collapse", o->slab_after_end);
    jo_bool(json, "slab_fracture_after_arrest", o->slab_after_arrest);
    jo_bool(json, "slab_fracture_before_onset", r->outcome == ARREST_SF && a->onset_found && r->t_fracture < a->t_onset);
    jo_bool(json, "slab_broke_in_settling", r->outcome == ARREST_SF && r->t_fracture < 0.0);
    jo_int(json, "slab_cracks", r->n_cracks);
}

/* In an SF run the slab crack splits the slab in two beams, and the front's
 * speed is fitted under one of them: the stretch with more of the front's
 * advances.  Across the crack the front passes from one beam to the other, or
 * waits at the crack while the block beyond falls, a wait that jumps by tens
 * of ms under micrometre shifts of the saw (docs/ACCURACY.md, stiff scene).
 * d: NULL without the arrest analysis. */
static double front_fit_split(const Decision *d)
{
    return d && d->o.outcome == OUTCOME_SF ? d->o.l_star_m : INFINITY;
}

static void finish_stress(const Insitu *a, json_t *json)
{
    jo_num(json, "sigma_xx_max_pa", a->ser.sxx_best);
    jo_num(json, "sigma_xx_max_x_m", a->ser.sxx_best_x);
    jo_num(json, "sigma_xx_max_time_s", a->ser.sxx_best_t);
}

static double series_front(double t, void *ctx) { return series_front_at(ctx, t); }

/* The slab behind the running crack against Eq. 8 (SPEC section 9): the
 * crack length when the slab first touches the collapsed layer, and the
 * suspended length behind the front after that. */
static void finish_suspended(Insitu *a, const Sim *s, MarkerRows *m, double hc, double l0, json_t *json)
{
    const Suspension sp = rows_suspension(m, hc, series_front, &a->ser, s->column_length - a->onset_gap_m);
    jo_num(json, "touchdown_time_s", sp.t_touchdown_s);
    jo_num(json, "crack_length_at_touchdown_m", sp.crack_at_touchdown_m);
    jo_num(json, "crack_length_at_touchdown_over_l0", sp.crack_at_touchdown_m / l0);
    jo_num(json, "suspended_length_m", sp.suspended_mean_m);
    jo_num(json, "suspended_length_over_l0", sp.suspended_mean_m / l0);
    jo_int(json, "suspended_length_samples", sp.n_rows);
}

double insitu_foundation_stiffness(const Sim *s)
{
    const SlabLattice *lt = &s->lattice;
    if (!lt->grain || lt->nx == 0) return NAN;
    double sink = 0.0;
    for (int ix = 0; ix < lt->nx; ix++) sink += lt->y0 - s->g.y_ref[lt->grain[ix]];
    sink /= lt->nx;
    const double q = s->p.slab_density * G_ACCEL * s->slab_thickness * cos(s->p.geometry_slope_deg * M_PI / 180.0);
    return sink > 0.0 ? q / sink : NAN;
}

static void finish_beam(const Sim *s, double hc, json_t *json)
{
    const Params *p = &s->p;
    const double psi = p->geometry_slope_deg * M_PI / 180.0, D = s->slab_thickness, rho = p->slab_density;
    const double l0 = beam_touchdown_length(p->slab_youngs_modulus, D, hc, rho, psi);
    double lstar = NAN;
    const int none = beam_propagation_distance(rho, D, psi, p->slab_tensile_strength, 1e3, &lstar);
    json_t *beam = jo_object();
    jo_num(beam, "l0_m", l0);
    jo_num(beam, "sigma_xx_max_pa", beam_sigma_xx(rho, D, psi, l0));
    /* "inf": no fracture within 1 km (sigma_t above any cantilever stress) */
    jo_num_inf(beam, "propagation_distance_m", none == 1 ? INFINITY : none == 0 ? lstar : NAN);
    /* the same slab on the layer's measured stiffness instead of a clamp */
    const double k = insitu_foundation_stiffness(s);
    double l_touch;
    const double sc = beam_compliant_sigma_xx(rho, D, psi, p->slab_youngs_modulus, k, hc, &l_touch);
    jo_num(beam, "foundation_stiffness_pa_per_m", k);
    jo_num(beam, "compliant_touchdown_length_m", l_touch);
    jo_num(beam, "compliant_sigma_xx_max_pa", sc);
    jo_set(json, "beam_theory", beam);
}

void insitu_finish(Insitu *a, const Sim *s, const char *dir, json_t *json)
{
    series_commit(&a->ser);
    char path[4200], err[1024];
    snprintf(path, sizeof path, "%s/markers.csv", dir);
    MarkerRows *m = rows_from_csv(path, err, sizeof err); /* streamed: the run's memory stays flat */
    if (!m) dem_fatal("in-situ analysis: %s", err);
    const double hc = rows_collapse_height(m);
    Decision d;
    const Decision *dp = NULL; /* decided once: the outcome and the front-speed fit use it */
    if (a->arrest) d = decide_outcome(a, s), dp = &d;
    if (a->crack) finish_crack(a, s, m, front_fit_split(dp), dir, json);
    if (dp) finish_outcome(a, dp, json);
    if (a->stress) finish_stress(a, json);
    if (a->beam) finish_beam(s, hc, json);
    if (a->crack) {
        const Params *p = &s->p;
        const double l0 = beam_touchdown_length(p->slab_youngs_modulus, s->slab_thickness, hc, p->slab_density,
                                                p->geometry_slope_deg * M_PI / 180.0);
        finish_suspended(a, s, m, hc, l0, json);
        const Rebound rb = rows_rebound(m, hc);
        jo_num(json, "rebound_m", rb.drop_m);
        jo_num(json, "rebound_over_hc", rb.drop_m / hc);
        jo_num(json, "rebound_x_m", rb.x_m);
        jo_num(json, "rebound_time_s", rb.t_s);
        jo_num(json, "max_height_above_surface_m", a->rise_max);
        jo_num(json, "max_height_above_surface_x_m", a->rise_x);
        jo_num(json, "max_height_above_surface_time_s", a->rise_t);
    }
    jo_num(json, "collapse_height_m", hc);
    jo_num(json, "elastic_wave_speed_mps", sqrt(s->p.slab_youngs_modulus / s->p.slab_density));
    rows_free(m);
}
