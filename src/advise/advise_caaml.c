/* advise_caaml.c -- owns turning a CAAML v6 profile's PSTs into questions
 * (pst advise --caaml) and into a scene (pst run --caaml), and printing the
 * observation beside the prediction.  The profile is read by src/io/caaml.c. */
#include "advise/advise_internal.h"

#include "core/error.h"
#include "core/params.h"
#include "core/snow.h"
#include "core/text.h"
#include "io/caaml.h"
#include "io/jsonio.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>


/* Test k (0-based) of the profile as a question. */
static int case_of(const CaamlProfile *p, int k, double fill, double psi, AdviseCase *c, char *err, size_t len)
{
    const CaamlPst *t = &p->pst[k];
    double rho;
    if (caaml_slab_density(p, t->depth_top_m, fill, &rho, err, len)) return 1;
    c->q.density_kg_m3 = rho;
    c->q.slope_deg = psi;
    c->q.thickness_m = t->depth_top_m * cos(snow_rad(psi)); /* vertical depth to slope-normal thickness */
    c->q.cut_length_m = t->cut_length_m;
    c->q.column_length_m = t->column_length_m;
    c->test = k + 1;
    c->observed = t->outcome;
    c->wl_thickness_m = t->wl_thickness_m;
    return 0;
}

int advise_cases_from_caaml(const char *path, int test, double fill_density, double slope_fallback,
                            AdviseCase **cases, int *n, char *err, size_t len)
{
    CaamlProfile p;
    if (caaml_read(path, &p, err, len)) return 1;
    const double psi = isnan(p.slope_deg) ? slope_fallback : p.slope_deg;
    int bad = 0;
    if (isnan(psi))
        bad = cli_fail(err, len, "%s: the profile gives no slope angle (locRef/validSlopeAngle): give --slope PSI", path);
    else if (test > p.n_pst)
        bad = cli_fail(err, len, "--test %d: %s has %d PropSawTest%s", test, path, p.n_pst, p.n_pst == 1 ? "" : "s");
    else if (test > 0 && !p.pst[test - 1].failed)
        bad = cli_fail(err, len, "%s:%d: element PropSawTest: test %d has noFailure: no result to predict", path,
                       p.pst[test - 1].line, test);
    *cases = dem_calloc((size_t)p.n_pst, sizeof **cases);
    *n = 0;
    for (int k = 0; !bad && k < p.n_pst; k++)
        if ((test == 0 && p.pst[k].failed) || k == test - 1) bad = case_of(&p, k, fill_density, psi, &(*cases)[(*n)++], err, len);
    if (!bad && *n == 0) bad = cli_fail(err, len, "%s: every PropSawTest has noFailure: no result to predict", path);
    caaml_free(&p);
    if (bad) {
        free(*cases);
        *cases = NULL;
    }
    return bad;
}

void adv_set_num(char *buf, const char *key, double x)
{
    char v[40];
    format_exact(v, sizeof v, x);
    snprintf(buf, 96, "%s=%s", key, v);
}

int adv_question_sets(const AdviseQuestion *q, char set[][96])
{
    int n = 0;
    adv_set_num(set[n++], "slab.density", q->density_kg_m3);
    adv_set_num(set[n++], "slab.thickness", q->thickness_m);
    adv_set_num(set[n++], "geometry.slope_deg", q->slope_deg);
    adv_set_num(set[n++], "slab.youngs_modulus", snow_youngs_modulus(q->density_kg_m3));
    adv_set_num(set[n++], "slab.tensile_strength", snow_tensile_strength(q->density_kg_m3));
    adv_set_num(set[n++], "geometry.column_length", q->column_length_m);
    return n;
}

int advise_caaml_run_sets(const char *path, int test, double fill_density, int have_strength,
                          char set[ADVISE_RUN_SETS][96], char *err, size_t len)
{
    AdviseCase *cases;
    int n_cases;
    if (advise_cases_from_caaml(path, test, fill_density, NAN, &cases, &n_cases, err, len)) return -1;
    if (n_cases > 1) {
        free(cases);
        cli_fail(err, len, "%s has %d PSTs: choose one with --test N", path, n_cases);
        return -1;
    }
    const AdviseQuestion *q = &cases[0].q;
    int n = adv_question_sets(q, set);
    if (!isnan(cases[0].wl_thickness_m)) adv_set_num(set[n++], "weak_layer.thickness", cases[0].wl_thickness_m);
    if (!have_strength) {
        AdviseTable t;
        Advice a;
        memset(&t, 0, sizeof t);
        const int bad = advise_read_default_table(NULL, &t, err, len) || advise_query(&t, q, &a, err, len);
        if (!bad) adv_set_num(set[n++], PARAM_KEY(weak_layer, compressive_strength), a.wl_compressive_strength_pa);
        if (t.point) advise_table_free(&t);
        if (bad) {
            free(cases);
            char why[1536];
            snprintf(why, sizeof why, "%.1400s", err);
            cli_fail(err, len, "%s (the weak layer's strength for the cut length; or give --set %s=PA)", why,
                     PARAM_KEY(weak_layer, compressive_strength));
            return -1;
        }
    }
    free(cases);
    return n;
}

/* ---- the observation beside the prediction ---------------------------------- */

void advise_print_observed(FILE *f, const AdviseCase *k, const Advice *a)
{
    const int agree = k->observed == a->outcome;
    fprintf(f, "  observed (CAAML test %d): %s -- the prediction %s\n", k->test, outcome_name(k->observed),
            agree ? "agrees" : "disagrees");
}

void advise_json_observed(json_t *o, const AdviseCase *k)
{
    json_t *obs = jo_object();
    jo_int(obs, "test", k->test);
    jo_str(obs, "outcome", outcome_name(k->observed));
    jo_num(obs, "weak_layer_thickness_m", k->wl_thickness_m);
    jo_set(o, "observed", obs);
    jo_bool(o, "agrees_with_observation", !strcmp(outcome_name(k->observed), json_string_value(json_object_get(o, "outcome"))));
}
