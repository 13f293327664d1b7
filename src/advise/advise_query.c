/* advise_query.c -- owns the question put to the table: bracketing of each
 * axis, the corners of the enclosing cell, their multilinear weights, the
 * regime (SF, END, BOUNDARY) and the column lengths.
 *
 * Interpolation is a weighted sum over the corners of the enclosing cell
 * (weights: products of the 1D linear weights), i.e. bilinear in (rho, D) at
 * each bracketing slope and then linear in psi.  It is written out rather
 * than taken from gsl_interp2d because the rules need the corners anyway
 * (their outcomes decide the regime, any non-finite corner voids a
 * quantity, and the corners are printed), and gsl_interp2d knows neither
 * NaN corners nor a third axis.
 */
#include "advise_internal.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- the query ------------------------------------------------------------ */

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

/* Weighted sum of one quantity over the corners; NaN if any corner lacks it. */
static double interpolate(const Advice *a, const double *weight, size_t offset)
{
    double sum = 0.0;
    for (int k = 0; k < a->n_corner; k++) {
        double v = *(const double *)((const char *)&a->corner[k] + offset);
        if (!isfinite(v)) return NAN;
        sum += weight[k] * v;
    }
    return sum;
}

/* The column the corners were simulated in: their shortest, else the meta. */
static double simulated_column(const AdviseTable *t, const Advice *a)
{
    double L = INFINITY;
    for (int k = 0; k < a->n_corner; k++)
        if (isfinite(a->corner[k].column_length_m)) L = fmin(L, a->corner[k].column_length_m);
    return isfinite(L) ? L : t->column_length_m;
}

static void set_regime(const AdviseTable *t, Advice *a, const double *weight)
{
    double l_max = NAN;
    for (int k = 0; k < a->n_corner; k++)
        if (a->corner[k].outcome == ADVISE_SF) l_max = isnan(l_max) ? a->corner[k].l_star_m : fmax(l_max, a->corner[k].l_star_m);
    a->recommended_column_length_m = a->longer_than_m = NAN;
    if (a->n_corner_sf == a->n_corner) {
        a->regime = ADVISE_SF;
        a->l_star_m = a->min_column_length_m = interpolate(a, weight, offsetof(AdvisePoint, l_star_m));
        a->recommended_column_length_m = advise_recommended_column_length(a->l_star_m);
        return;
    }
    a->regime = a->n_corner_sf == 0 ? ADVISE_END : ADVISE_BOUNDARY;
    a->longer_than_m = simulated_column(t, a);
    a->l_star_m = l_max;
    a->min_column_length_m = a->regime == ADVISE_END ? a->longer_than_m : l_max;
}

int advise_query(const AdviseTable *t, double rho, double D, double psi_deg, Advice *out, char *err,
                 size_t errlen)
{
    if (check_range(t, "--density", rho, t->density_kg_m3, t->n_rho, "kg/m^3", err, errlen)
        || check_range(t, "--thickness", D, t->thickness_m, t->n_d, "m", err, errlen)
        || check_range(t, "--slope", psi_deg, t->slope_deg, t->n_slope, "deg", err, errlen))
        return 1;
    Advice a;
    memset(&a, 0, sizeof a);
    a.density_kg_m3 = rho;
    a.thickness_m = D;
    a.slope_deg = psi_deg;
    Bracket bs = bracket(t->slope_deg, t->n_slope, psi_deg), br = bracket(t->density_kg_m3, t->n_rho, rho),
            bd = bracket(t->thickness_m, t->n_d, D);
    double weight[8];
    for (int s = 0; s < bs.n; s++)
        for (int i = 0; i < br.n; i++)
            for (int j = 0; j < bd.n; j++) {
                const AdvisePoint *p = &t->point[adv_slot(t, bs.i[s], br.i[i], bd.i[j])];
                weight[a.n_corner] = bs.w[s] * br.w[i] * bd.w[j];
                a.n_corner_sf += p->outcome == ADVISE_SF;
                a.corner[a.n_corner++] = *p;
            }
    memcpy(a.corner_weight, weight, sizeof weight);
    a.crack_speed_mps = interpolate(&a, weight, offsetof(AdvisePoint, crack_speed_mps));
    a.critical_length_m = interpolate(&a, weight, offsetof(AdvisePoint, critical_length_m));
    set_regime(t, &a, weight);
    *out = a;
    return 0;
}

double advise_recommended_column_length(double l_star_m)
{
    double margin_m = fmax(0.3, 0.25 * l_star_m);
    /* up to the next 0.1 m; the 1e-9 keeps 1.2 from becoming 1.3 by rounding */
    return ceil((l_star_m + margin_m) * 10.0 - 1e-9) / 10.0;
}
