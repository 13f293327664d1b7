/* advise_query.c -- owns the question put to the table: bracketing of the
 * slab axes, the corners of the enclosing cell, the strength at each corner
 * for the measured cut length, the outcomes seen in the user's column, their
 * weights and the answer.
 *
 * The answer is a weighted vote.  Each corner (slope, density, thickness) of
 * the cell around the question has its strengths K_1 < ... < K_n with their
 * simulated a_c; the first pair with a_c(K_m) <= r_c <= a_c(K_m+1) brackets
 * the strength, linearly in a_c (weights 1 - f and f).  The two PSTs get the
 * corner's weight times theirs (corner weights: products of the 1D linear
 * weights in density, thickness and slope, as the old table's l*).  Each PST's
 * outcome is the one its column length L would show (advise_outcome_in_column):
 * the answer is the outcome with the most weight, its certainty that weight's
 * share; l*, the arrest distance and the crack speed are weighted means over
 * the PSTs that have them, and K is the weighted mean of the corners' K at r_c.
 * It is written out rather than taken from gsl_interp2d because the rules
 * need the corners anyway (their outcomes vote, NaN a_c bounds the strength
 * axis, and every PST used is printed).
 */
#include "advise/advise_internal.h"

#include "core/snow.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>


/* The grid values bracketing v: one (weight 1) at a tabulated value, else
 * two with linear weights. */
typedef struct {
    int n, i[2];
    double w[2];
} Bracket;

static Bracket bracket(const double *x, int n, double v)
{
    Bracket b = { 1, { 0, 0 }, { 1.0, 0.0 } };
    int k = 0;
    while (k + 1 < n && x[k + 1] <= v) k++;
    b.i[0] = k;
    if (x[k] == v) return b;
    double f = (v - x[k]) / (x[k + 1] - x[k]);
    return (Bracket){ 2, { k, k + 1 }, { 1.0 - f, f } };
}

static int check_range(const AdviseTable *t, const char *option, double v, const double *x, int n,
                       const char *unit, char *err, size_t len)
{
    if (v >= x[0] && v <= x[n - 1]) return 0;
    return cli_fail(err, len, "%s %g: outside the table %s: allowed %g .. %g %s (no extrapolation; "
                "--simulate runs this point instead)", option, v, t->path, x[0], x[n - 1], unit);
}

/* The lengths: a cut shorter than the column by the onset gap, a column no
 * longer than the simulated one. */
static int check_lengths(const AdviseTable *t, const AdviseQuestion *q, char *err, size_t len)
{
    const double gap = t->onset_gap_m, L = q->column_length_m, rc = q->cut_length_m;
    if (!(rc > 0.0)) return cli_fail(err, len, "--cut-length %g: must be > 0 m", rc);
    if (!(L > 0.0)) return cli_fail(err, len, "--column-length %g: must be > 0 m", L);
    if (!(rc < L - gap))
        return cli_fail(err, len, "--cut-length %g m: the cut must end at least %g m before the column's end "
                        "(--column-length %g m): a crack counts as running on its own once it leads the saw by that "
                        "(analysis.onset_gap), which this column leaves no room for", rc, gap, L);
    if (isfinite(t->column_length_m) && L > t->column_length_m + 1e-9)
        return cli_fail(err, len, "--column-length %g m: longer than the table's simulated column of %g m (a longer "
                        "column may show an arrest the table cannot; --simulate runs your column)", L,
                        t->column_length_m);
    return 0;
}

/* a_c of a tabulated strength for the bracketing: NaN (no crack within the
 * table's longest cut) is above every cut asked. */
static double level_ac(const AdvisePoint *p) { return isnan(p->critical_length_m) ? INFINITY : p->critical_length_m; }

/* The strengths of one slab around r_c: levels m, m+1 and the weight f of
 * m+1; nonzero with a message when no pair brackets it. */
static int bracket_strength(const AdviseTable *t, const AdvisePoint *col, double rc, int *m, double *f, char *err,
                            size_t len)
{
    const int n = t->n_level;
    for (int k = 0; k + 1 < n; k++) {
        const double lo = level_ac(&col[k]), hi = level_ac(&col[k + 1]);
        if (!(lo <= rc && rc <= hi)) continue;
        if (isinf(hi) && rc > lo)
            return cli_fail(err, len, "--cut-length %g m: no tabulated strength reaches it at slope_deg = %g, "
                            "density_kg_m3 = %g, thickness_m = %g of %s: K = %g gives a_c = %.3f m, K = %g ran no crack "
                            "within the %g m cut (r_c between is not resolved; --simulate runs it)", rc, col[0].slope_deg,
                            col[0].density_kg_m3, col[0].thickness_m, t->path, col[k].strength_over_load, lo,
                            col[k + 1].strength_over_load, t->max_cut_m);
        *m = k;
        *f = hi > lo ? (rc - lo) / (hi - lo) : 0.0;
        return 0;
    }
    double lo = INFINITY, hi = -INFINITY;
    for (int k = 0; k < n; k++)
        if (isfinite(col[k].critical_length_m)) {
            lo = fmin(lo, col[k].critical_length_m);
            hi = fmax(hi, col[k].critical_length_m);
        }
    if (!isfinite(lo))
        return cli_fail(err, len, "--cut-length %g m: at slope_deg = %g, density_kg_m3 = %g, thickness_m = %g of %s no "
                        "tabulated strength ran a crack within the %g m cut (--simulate runs it)", rc,
                        col[0].slope_deg, col[0].density_kg_m3, col[0].thickness_m, t->path, t->max_cut_m);
    return cli_fail(err, len, "--cut-length %g m: a cut length no tabulated strength reaches at slope_deg = %g, "
                    "density_kg_m3 = %g, thickness_m = %g of %s: its strengths K = %g .. %g give a_c = %.3f .. %.3f m "
                    "(a weaker layer collapses under the slab, a stronger one needs a longer cut; --simulate runs it)",
                    rc, col[0].slope_deg, col[0].density_kg_m3, col[0].thickness_m, t->path,
                    col[0].strength_over_load, col[n - 1].strength_over_load, lo, hi);
}

/* The model's SF counts a slab that broke while the crack ran on to the far
 * end (docs/MODEL.md section 13); the field records End once the crack
 * reached the end, and it reaches the end of any shorter column too. */
static int sf_ran_to_end(const AdvisePoint *p, double gap)
{
    return p->outcome == OUTCOME_SF && p->front_max_m >= p->column_length_m - gap;
}

int advise_outcome_in_column(const AdvisePoint *p, double L, double gap, double *distance)
{
    *distance = NAN;
    if (sf_ran_to_end(p, gap)) return OUTCOME_END;
    if (p->outcome == OUTCOME_SF) {
        /* the front within the gap of this column's end when the slab broke: END here */
        const double front = isnan(p->front_at_fracture_m) ? p->l_star_m : p->front_at_fracture_m;
        if (!(front < L - gap && p->l_star_m < L)) return OUTCOME_END;
        *distance = p->l_star_m;
        return OUTCOME_SF;
    }
    if (p->outcome == OUTCOME_ARR) {
        if (!(p->arrest_m < L - gap)) return OUTCOME_END;
        *distance = p->arrest_m;
        return OUTCOME_ARR;
    }
    return p->outcome;
}

static void add_node(Advice *a, const AdvisePoint *p, double weight, const AdviseQuestion *q, double gap)
{
    AdviseNode *nd = &a->node[a->n_node++];
    nd->p = *p;
    nd->weight = weight;
    nd->outcome_in_column = advise_outcome_in_column(p, q->column_length_m, gap, &nd->distance_in_column_m);
}

/* Weighted mean of the nodes' distance among those with outcome o (NaN: none). */
static double mean_distance(const Advice *a, int o)
{
    double sw = 0.0, sx = 0.0;
    for (int k = 0; k < a->n_node; k++)
        if (a->node[k].outcome_in_column == o && a->node[k].weight > 0.0) {
            sw += a->node[k].weight;
            sx += a->node[k].weight * a->node[k].distance_in_column_m;
        }
    return sw > 0.0 ? sx / sw : NAN;
}

/* The column an SF or ARR needs (m): its front must stop, or the slab break,
 * more than the onset gap before the far end. */
static double column_needed(const AdvisePoint *p, double gap)
{
    if (p->outcome == OUTCOME_ARR) return p->arrest_m + gap;
    const double front = isnan(p->front_at_fracture_m) ? p->l_star_m : p->front_at_fracture_m;
    return fmax(front + gap, p->l_star_m);
}

/* The vote, the distances, the speed, and the column that would show an
 * SF or ARR the user's column is too short for. */
static void tally(Advice *a, double gap)
{
    double sw = 0.0, sv = 0.0, total = 0.0;
    a->longer_column_m = NAN;
    for (int k = 0; k < a->n_node; k++) {
        const AdviseNode *nd = &a->node[k];
        a->weight_of[nd->outcome_in_column] += nd->weight;
        total += nd->weight;
        if (isfinite(nd->p.crack_speed_mps) && nd->weight > 0.0) {
            sw += nd->weight;
            sv += nd->weight * nd->p.crack_speed_mps;
        }
        if (nd->weight > 0.0 && nd->outcome_in_column == OUTCOME_END && !sf_ran_to_end(&nd->p, gap) &&
            (nd->p.outcome == OUTCOME_SF || nd->p.outcome == OUTCOME_ARR)) {
            const double need = column_needed(&nd->p, gap);
            a->longer_column_m = isnan(a->longer_column_m) ? need : fmax(a->longer_column_m, need);
        }
    }
    /* ties go to the outcome a longer test would still show: SF, then ARR, then END */
    static const int order[] = { OUTCOME_SF, OUTCOME_ARR, OUTCOME_END, OUTCOME_NONE };
    a->outcome = order[0];
    for (int k = 1; k < 4; k++)
        if (a->weight_of[order[k]] > a->weight_of[a->outcome]) a->outcome = order[k];
    a->certainty = total > 0.0 ? a->weight_of[a->outcome] / total : NAN;
    a->l_star_m = a->outcome == OUTCOME_SF ? mean_distance(a, OUTCOME_SF) : NAN;
    a->arrest_m = a->outcome == OUTCOME_ARR ? mean_distance(a, OUTCOME_ARR) : NAN;
    a->crack_speed_mps = sw > 0.0 ? sv / sw : NAN;
}

int advise_query(const AdviseTable *t, const AdviseQuestion *q, Advice *out, char *err, size_t errlen)
{
    if (check_range(t, "--density", q->density_kg_m3, t->density_kg_m3, t->n_rho, "kg/m^3", err, errlen)
        || check_range(t, "--thickness", q->thickness_m, t->thickness_m, t->n_d, "m", err, errlen)
        || check_range(t, "--slope", q->slope_deg, t->slope_deg, t->n_slope, "deg", err, errlen)
        || check_lengths(t, q, err, errlen))
        return 1;
    Advice a;
    memset(&a, 0, sizeof a);
    a.q = *q;
    const Bracket bs = bracket(t->slope_deg, t->n_slope, q->slope_deg),
                  br = bracket(t->density_kg_m3, t->n_rho, q->density_kg_m3),
                  bd = bracket(t->thickness_m, t->n_d, q->thickness_m);
    double k_sum = 0.0;
    for (int s = 0; s < bs.n; s++)
        for (int i = 0; i < br.n; i++)
            for (int j = 0; j < bd.n; j++) {
                const AdvisePoint *col = adv_strengths(t, adv_cell(t, bs.i[s], br.i[i], bd.i[j]));
                const double w = bs.w[s] * br.w[i] * bd.w[j];
                int m = 0;
                double f = 0.0;
                if (bracket_strength(t, col, q->cut_length_m, &m, &f, err, errlen)) return 1;
                add_node(&a, &col[m], w * (1.0 - f), q, t->onset_gap_m);
                add_node(&a, &col[m + 1], w * f, q, t->onset_gap_m);
                k_sum += w * ((1.0 - f) * col[m].strength_over_load + f * col[m + 1].strength_over_load);
            }
    a.strength_over_load = k_sum;
    a.wl_compressive_strength_pa = snow_wl_strength(k_sum, q->density_kg_m3, q->thickness_m, snow_rad(q->slope_deg));
    tally(&a, t->onset_gap_m);
    *out = a;
    return 0;
}
