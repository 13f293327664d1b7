/* summary.c -- the summary writer: the in-situ analyses' results at the end
 * of a run.  See summary.h. */
#include "analysis/summary.h"

#include <gsl/gsl_fit.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "analysis/beam.h"
#include "analysis/crack_speed.h"
#include "analysis/marker_metrics.h"
#include "core/error.h"
#include "io/atomic.h"
#include "io/jsonio.h"
#include "io/outputs.h"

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
    out_csv_header(f, OG_speeds);
    for (int k = 0; k < cs->n_thr; k++)
        fprintf(f, "%.6g,%.6g,%.6g,%d,%d\n", cs->thr[k], cs->speed[k], cs->r2[k], cs->n_fit[k],
                k >= cs->plateau_lo && k <= cs->plateau_hi && cs->plateau_lo >= 0);
    atomic_commit(&af);
    f = atomic_open(&af, dir, "crack_tip.csv");
    out_csv_header(f, OG_tips);
    crack_tips_write(m, cs->thr, cs->n_thr, f);
    atomic_commit(&af);
}

/* fit_split: the slab crack that splits the front-speed fit (m; front_fit_split). */
static void finish_crack(Insitu *a, const Sim *s, MarkerRows *m, double fit_split, const char *dir, json_t *json)
{
    const Params *p = &s->p;
    double thr[CS_MAX_THRESHOLDS];
    int n_thr = p->analysis_thresholds.n;
    if (n_thr > 0) memcpy(thr, p->analysis_thresholds.t, (size_t)n_thr * sizeof(double));
    else n_thr = crack_auto_thresholds(m, thr);
    CrackSpeed cs;
    char err[512] = "";
    memset(&cs, 0, sizeof cs);
    cs.speed_mean = NAN;
    if (n_thr > 0 && crack_speed(m, thr, n_thr, &cs, err, sizeof err) == 0) write_speed_files(&cs, m, dir);
    out_num(json, O_analysis_critical_length_m, a->a_c);
    out_num(json, O_analysis_onset_time_s, a->t_onset);
    crack_speed_json(json, &cs);
    if (n_thr == 0) snprintf(err, sizeof err, "no collapse (h_c below %g m): no crack speed", CS_MIN_COLLAPSE);
    const double ce = sqrt(p->slab_youngs_modulus / p->slab_density);
    /* a front faster than the slab's elastic waves is not a crack running
     * under a bending slab (near-simultaneous collapse, broken slab): flag it */
    if (!err[0] && cs.speed_mean > ce)
        snprintf(err, sizeof err, "c = %.0f m/s exceeds the elastic wave speed %.0f m/s: the markers did not see a crack-like "
                 "front (simultaneous collapse or broken slab); use crack_speed_wl_front_mps", cs.speed_mean, ce);
    out_bool(json, O_analysis_crack_speed_valid, !err[0] && isfinite(cs.speed_mean));
    if (err[0]) out_str(json, O_analysis_crack_speed_note, err);
    out_num(json, O_analysis_crack_speed_wl_front_mps, front_speed(a, fit_split));
}

/* END, SF or ARR (docs/MODEL.md section 13, analysis/outcome.h), with where
 * and when; the slab crack is reported whether or not it stopped the crack. */
static void finish_outcome(const Insitu *a, const Decision *d, json_t *json)
{
    const Arrest *r = &d->r;
    const OutcomeInput *in = &d->in;
    const Outcome *o = &d->o;
    out_str(json, O_analysis_outcome, outcome_name(o->outcome));
    out_str(json, O_analysis_outcome_reason, o->why);
    out_num(json, O_analysis_propagation_distance_m, o->l_star_m);
    out_num(json, O_analysis_arrest_distance_m, o->arrest_x_m);
    out_num(json, O_analysis_arrest_time_s, o->arrest_time_s);
    out_num(json, O_analysis_wl_front_end_time_s, in->t_front_end);
    out_num(json, O_analysis_wl_front_max_m, in->front_x);
    out_num(json, O_analysis_wl_front_stop_time_s, in->t_front_stop);
    out_num(json, O_analysis_slab_fracture_x_m, r->l_star);
    out_num(json, O_analysis_slab_fracture_time_s, r->t_fracture);
    /* where the front was when the slab broke: in a column shorter than that
     * the crack would have reached the end first (pst advise --column-length) */
    out_num(json, O_analysis_wl_front_at_slab_fracture_m, isfinite(r->t_fracture) ? series_front_at(&a->ser, r->t_fracture) : NAN);
    out_bool(json, O_analysis_slab_fracture_after_collapse, o->slab_after_end);
    out_bool(json, O_analysis_slab_fracture_after_arrest, o->slab_after_arrest);
    out_bool(json, O_analysis_slab_fracture_before_onset, r->outcome == ARREST_SF && a->onset_found && r->t_fracture < a->t_onset);
    out_bool(json, O_analysis_slab_broke_in_settling, r->outcome == ARREST_SF && r->t_fracture < 0.0);
    out_int(json, O_analysis_slab_cracks, r->n_cracks);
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
    out_num(json, O_analysis_sigma_xx_max_pa, a->ser.sxx_best);
    out_num(json, O_analysis_sigma_xx_max_x_m, a->ser.sxx_best_x);
    out_num(json, O_analysis_sigma_xx_max_time_s, a->ser.sxx_best_t);
}

static double series_front(double t, void *ctx) { return series_front_at(ctx, t); }

/* The slab behind the running crack against Eq. 8 (docs/MODEL.md section 13): the
 * crack length when the slab first touches the collapsed layer, and the
 * suspended length behind the front after that. */
static void finish_suspended(Insitu *a, const Sim *s, MarkerRows *m, double hc, double l0, json_t *json)
{
    const Suspension sp = marker_suspension(m, hc, series_front, &a->ser, s->column_length - a->onset_gap_m);
    out_num(json, O_analysis_touchdown_time_s, sp.t_touchdown_s);
    out_num(json, O_analysis_crack_length_at_touchdown_m, sp.crack_at_touchdown_m);
    out_num(json, O_analysis_crack_length_at_touchdown_over_l0, sp.crack_at_touchdown_m / l0);
    out_num(json, O_analysis_suspended_length_m, sp.suspended_mean_m);
    out_num(json, O_analysis_suspended_length_over_l0, sp.suspended_mean_m / l0);
    out_int(json, O_analysis_suspended_length_samples, sp.n_rows);
}

static void finish_beam(const Sim *s, double hc, json_t *json)
{
    const Params *p = &s->p;
    const double psi = p->geometry_slope_deg * M_PI / 180.0, D = s->slab_thickness, rho = p->slab_density;
    const double l0 = beam_touchdown_length(p->slab_youngs_modulus, D, hc, rho, psi);
    double lstar = NAN;
    const int none = beam_propagation_distance(rho, D, psi, p->slab_tensile_strength, 1e3, &lstar);
    json_t *beam = jo_object();
    out_num(beam, O_beam_theory_l0_m, l0);
    out_num(beam, O_beam_theory_sigma_xx_max_pa, beam_sigma_xx(rho, D, psi, l0));
    /* "inf": no fracture within 1 km (sigma_t above any cantilever stress) */
    out_num(beam, O_beam_theory_propagation_distance_m, none == 1 ? INFINITY : none == 0 ? lstar : NAN);
    /* the same slab on the layer's measured stiffness instead of a clamp */
    const double k = insitu_foundation_stiffness(s);
    double l_touch;
    const double sc = beam_compliant_sigma_xx(rho, D, psi, p->slab_youngs_modulus, k, hc, &l_touch);
    out_num(beam, O_beam_theory_foundation_stiffness_pa_per_m, k);
    out_num(beam, O_beam_theory_compliant_touchdown_length_m, l_touch);
    out_num(beam, O_beam_theory_compliant_sigma_xx_max_pa, sc);
    out_set(json, O_analysis_beam_theory, beam);
}

void summary_analysis(Insitu *a, const Sim *s, const char *dir, json_t *json)
{
    series_commit(&a->ser);
    char path[4200], err[1024];
    snprintf(path, sizeof path, "%s/markers.csv", dir);
    MarkerRows *m = rows_from_csv(path, err, sizeof err); /* streamed: the run's memory stays flat */
    if (!m) dem_fatal("in-situ analysis: %s", err);
    const double hc = marker_collapse_height(m);
    Decision d;
    const Decision *dp = NULL; /* decided once: the outcome and the front-speed fit use it */
    if (a->arrest) d = insitu_decide(a, s), dp = &d;
    if (a->crack) finish_crack(a, s, m, front_fit_split(dp), dir, json);
    if (dp) finish_outcome(a, dp, json);
    if (a->stress) finish_stress(a, json);
    if (a->beam) finish_beam(s, hc, json);
    if (a->crack) {
        const Params *p = &s->p;
        const double l0 = beam_touchdown_length(p->slab_youngs_modulus, s->slab_thickness, hc, p->slab_density,
                                                p->geometry_slope_deg * M_PI / 180.0);
        finish_suspended(a, s, m, hc, l0, json);
        const Rebound rb = marker_rebound(m, hc);
        out_num(json, O_analysis_rebound_m, rb.drop_m);
        out_num(json, O_analysis_rebound_over_hc, rb.drop_m / hc);
        out_num(json, O_analysis_rebound_x_m, rb.x_m);
        out_num(json, O_analysis_rebound_time_s, rb.t_s);
        out_num(json, O_analysis_max_height_above_surface_m, a->rise_max);
        out_num(json, O_analysis_max_height_above_surface_x_m, a->rise_x);
        out_num(json, O_analysis_max_height_above_surface_time_s, a->rise_t);
    }
    out_num(json, O_analysis_collapse_height_m, hc);
    out_num(json, O_analysis_elastic_wave_speed_mps, sqrt(s->p.slab_youngs_modulus / s->p.slab_density));
    rows_free(m);
}
