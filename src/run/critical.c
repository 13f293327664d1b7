/* critical.c -- see critical.h. */
#include "run/critical.h"

#include "io/jsonio.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "analysis/insitu.h"
#include "core/error.h"
#include "core/snow.h"
#include "run/drive.h"
#include "scene/scene.h"

#define CRIT_SPEED_MIN 10.0  /* m/s: the slowest crack we wait for to cross the column */

typedef struct {
    Insitu *ana;
    double cut, lead, L;
} TrialHook;

/* Stop as soon as the answer is known: the front has run away. */
static int trial_after_step(Sim *s, void *ctx)
{
    (void)s;
    const TrialHook *h = ctx;
    const Series *r = &h->ana->ser;
    if (r->n == 0) return 0;
    const double front = r->front_last;
    return front > h->cut + h->lead || front >= h->L - 1e-9;
}

/* The answer changes only with the analysis samples, after which
 * trial_after_step runs anyway. */
static int trial_due(const Sim *s, void *ctx)
{
    (void)s;
    (void)ctx;
    return 0;
}

int critical_trial(const Params *p, double cut, double *front, double *ac_inrun)
{
    static Sim s;
    memset(&s, 0, sizeof s);
    s.p = *p;
    s.p.saw_stop_x = cut;
    s.p.analysis_crack = 1;
    s.p.analysis_stress = s.p.analysis_arrest = s.p.analysis_beam = 0;
    TimestepReport tr;
    char err[1024];
    if (run_prepare(&s, &tr, err, sizeof err)) {
        fprintf(stderr, "pst: error: %s\n", err);
        sim_free(&s);
        return -1;
    }
    run_settle(&s);
    static Insitu ana;
    insitu_init(&ana, &s);
    TrialHook h = {&ana, cut, 3.0 * p->analysis_onset_gap, s.column_length};
    RunHooks hooks = {NULL, trial_after_step, &h, trial_due};
    const double t_saw = (cut - p->saw_start_x) / p->saw_speed;
    run_until(&s, t_saw + s.column_length / CRIT_SPEED_MIN + 0.05, &ana, &hooks);
    *front = ana.ser.front_last;
    *ac_inrun = ana.a_c;
    const int propagates = *front > cut + h.lead || *front >= s.column_length - 1e-9;
    insitu_free(&ana);
    sim_free(&s);
    return propagates;
}

double critical_bisect(const Params *p, double tol, int *runs, double *ac_inrun)
{
    double front, ac, lo = 0.0, hi = 0.5 * p->geometry_column_length;
    *runs = 0;
    int r = critical_trial(p, hi, &front, &ac);
    (*runs)++;
    if (ac_inrun) *ac_inrun = ac; /* the L/2 trial is a full saw pass: its in-run a_c */
    if (r <= 0) return NAN;
    while (hi - lo > tol) {
        const double mid = 0.5 * (lo + hi);
        r = critical_trial(p, mid, &front, &ac);
        (*runs)++;
        if (r < 0) return NAN;
        if (r) hi = mid;
        else lo = mid;
    }
    return hi;
}

/* x as printed with fmt and read back: the JSON carries the value a user
 * is told to set (e.g. %.6g Pa), not more digits than it was decided to. */
static double rounded(const char *fmt, double x)
{
    char buf[64];
    snprintf(buf, sizeof buf, fmt, x);
    return isfinite(x) ? strtod(buf, NULL) : x;
}

int critical_bisect_cmd(const Params *p, const char *scene)
{
    int runs;
    double ac_inrun = NAN;
    const double ac = critical_bisect(p, 0.01, &runs, &ac_inrun);
    json_t *o = jo_object();
    jo_str(o, "scene", scene);
    jo_num(o, "critical_length_bisection_m", rounded("%.4f", ac));
    jo_num(o, "bisection_tolerance_m", 0.01);
    jo_int(o, "trial_runs", runs);
    jo_num(o, "critical_length_inrun_m", rounded("%.4f", ac_inrun));
    jo_print(stdout, o);
    json_decref(o);
    return isfinite(ac) ? DEM_EXIT_OK : DEM_EXIT_RUNTIME;
}

/* In-run a_c of one full saw pass at WL strength sc (Pa). */
static double inrun_ac(const Params *p, double sc)
{
    Params q = *p;
    q.weak_layer_compressive_strength = sc;
    double front, ac;
    critical_trial(&q, 0.5 * q.geometry_column_length, &front, &ac);
    return ac;
}

int critical_calibrate(const Params *p, const char *scene, double target, double rel_tol)
{
    /* The bracket follows the slab's weight per area as well as the scene's
     * strength: a layer at its overburden collapses (a_c = 0), one at 10x it
     * holds; 0.2x..5x of 750 Pa alone misses heavy slabs (2.2 kPa at 0.8 m). */
    const double sc0 = p->weak_layer_compressive_strength;
    const double load = snow_slab_load(p->slab_density, p->slab_thickness, 0.0); /* the weight per area: a bracket */
    double lo = fmin(0.2 * sc0, load), hi = fmax(5.0 * sc0, 10.0 * load);
    double a_lo = inrun_ac(p, lo), a_hi = inrun_ac(p, hi);
    int runs = 2;
    /* a layer still too weak at the top (taller Lambda forms are weaker than
     * their nominal sigma_c): widen upward, the old top becoming the bottom */
    for (int widen = 0; widen < 3 && a_hi < target && a_lo <= target; widen++, runs++) {
        lo = hi;
        a_lo = a_hi;
        hi *= 4.0;
        a_hi = inrun_ac(p, hi);
    }
    if (!(a_lo <= target) || !(isnan(a_hi) || a_hi >= target)) {
        fprintf(stderr, "pst: error: %s: a_c = %.3f m at sigma_c^WL = %.0f Pa and %.3f m at %.0f Pa do not bracket the "
                        "target %.3f m\n", scene, a_lo, lo, a_hi, hi, target);
        return DEM_EXIT_RUNTIME;
    }
    for (; runs < 40 && hi / lo - 1.0 > rel_tol; runs++) {
        const double mid = sqrt(lo * hi), a = inrun_ac(p, mid);
        if (isnan(a) || a >= target) {
            hi = mid;
            a_hi = a;
        }
        else {
            lo = mid;
            a_lo = a;
        }
    }
    /* a_c jumps with sigma_c (the crack starts after a whole number of forms):
     * the target is usually inside a jump, so answer the end nearer to it */
    const int use_hi = isfinite(a_hi) && fabs(a_hi - target) < fabs(a_lo - target);
    const double sc = use_hi ? hi : lo, a_found = use_hi ? a_hi : a_lo;
    json_t *o = jo_object(), *bracket = jo_array(), *bracket_ac = jo_array();
    jo_str(o, "scene", scene);
    jo_num(o, "target_critical_length_m", rounded("%.4f", target));
    jo_num(o, "compressive_strength_pa", rounded("%.6g", sc));
    jo_num(o, "critical_length_m", rounded("%.4f", a_found));
    jo_append(bracket, jo_number(rounded("%.6g", lo)));
    jo_append(bracket, jo_number(rounded("%.6g", hi)));
    jo_set(o, "bracket_pa", bracket);
    jo_append(bracket_ac, jo_number(rounded("%.4f", a_lo)));
    jo_append(bracket_ac, jo_number(rounded("%.4f", a_hi)));
    jo_set(o, "bracket_critical_length_m", bracket_ac);
    jo_num(o, "relative_tolerance", rel_tol);
    jo_int(o, "runs", runs);
    jo_print(stdout, o);
    json_decref(o);
    fprintf(stderr, "pst: set weak_layer.compressive_strength = %.6g (a_c = %.3f m, target %.3f m)\n", sc, a_found, target);
    return DEM_EXIT_OK;
}
