/* crack_speed.c -- crack-tip tracking and propagation speed from marker tracks
 * (Gaume et al. 2015, Appendix A; van Herwijnen and Jamieson 2005).
 *
 * Owns the Appendix-A method: the default and automatic thresholds, the
 * crack-tip series x_s(t), the speed c(s) with its plateau mean, and their
 * outputs (crack_tip.csv rows, the summary's members).  The same code serves
 * the in-run analysis and `pst speed MARKERS.csv` on field tracks; the rows
 * it walks are marker_rows.h's.
 *
 * Tip.  For threshold s, x_s(t_k) is the largest x_j with dy(x_j, t_k) > s
 * (strictly), NAN when no marker exceeds s at t_k.
 *
 * Arrival points.  The line is fitted, as in van Herwijnen and Jamieson (the
 * delay between the markers' onsets is proportional to their distance),
 * through the points where the tip reaches each marker: t_j is the first
 * sample time at which x_s >= x_j, refined between that sample and the one
 * before by linear interpolation of marker j's own dy across s (when dy_j
 * crosses s there; otherwise the sample time is kept).  Every marker up to the
 * furthest tip position (the reach) gets one point, so the end phase where
 * x_s(t) saturates at the column end or at arrest adds no points at all, and
 * the sub-sample times keep fast fronts (few samples per marker) from aliasing
 * with the sampling.
 *
 * Dynamic phase (the fit window), for each threshold:
 *   1. keep the arrival points whose x lies in the middle 80 % of the reach
 *      [x_first, x_reach] (drops the first markers, which all "arrive" when
 *      the tip first appears, and the last ones near the column end/arrest);
 *   2. among those, take the longest contiguous run of at least CS_MIN_FIT
 *      points that is straight: every point within half a marker spacing
 *      (median gap of the marker x) of the run's least-squares line, in x.
 *      Equal lengths: the smaller residual sum of squares.  The saw-driven
 *      creep at the onset lies far off the line of the fast phase, so it is
 *      excluded however many markers it covers, as long as the fast phase is
 *      the longer of the two.
 * c(s) is the slope of gsl_fit_linear(t_j -> x_j) over that run, r2 = 1 -
 * SS_res / SS_tot; a threshold without such a run (or with a non-positive
 * slope) has c(s) = NAN and n_fit = 0.
 *
 * Plateau.  Windows of consecutive thresholds that all have a fit, of width
 * at least 3 (or the longest such run when it is shorter); spread = (max -
 * min) / mean of c(s).  With sp_min the smallest spread of any window, the
 * plateau is the widest window whose spread is at most sp_min + 0.02 (two
 * points of relative spread), ties going to the smaller spread, then to the
 * lower thresholds.  speed_mean and speed_std (sample standard deviation, 0
 * for one threshold) are gsl_stats_mean / gsl_stats_sd over it.
 *
 * The straight-run search costs O(n^3) in the number of markers in the worst
 * case (nothing straight); n is a few tens for a PST.
 */
#include "analysis/crack_speed.h"

#include "analysis/marker_metrics.h"
#include "core/error.h"
#include "core/sorted.h"
#include "core/text.h"
#include "io/jsonio.h"
#include "io/outputs.h"

#include <gsl/gsl_fit.h>
#include <gsl/gsl_statistics_double.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define CS_MIN_FIT 4                  /* fewest arrival points in a fit */
static const double CS_TRIM = 0.10;   /* fraction of the reach dropped at each end */
static const double CS_STRAIGHT = 0.5; /* allowed residual, in marker spacings */
static const double CS_PLATEAU_TOL = 0.02; /* spread tolerance for wider plateaus */
#define CS_PLATEAU_MIN 3

/* ---- thresholds and tips --------------------------------------------------- */

void crack_tips_write(MarkerRows *r, const double *thr, int n_thr, FILE *f)
{
    for (int i = 0; i < n_thr; i++)
        for (rows_rewind(r); rows_next(r);) {
            const double x = rows_tip(r, thr[i]);
            if (isfinite(x)) fprintf(f, "%.6g,%.6g,%.6g\n", r->t, thr[i], x);
        }
}

void crack_default_thresholds(double s_min, double s_max, int n, double *thr)
{
    for (int i = 0; i < n; i++) thr[i] = n > 1 ? s_min + (s_max - s_min) * i / (n - 1) : s_min;
}

int crack_auto_thresholds(MarkerRows *r, double *thr)
{
    const double h = marker_collapse_height(r);
    if (!(h >= CS_MIN_COLLAPSE)) return 0; /* elastic deflection only: no crack to time */
    crack_default_thresholds(0.1 * h, 0.8 * h, CS_AUTO_THRESHOLDS, thr);
    return CS_AUTO_THRESHOLDS;
}

/* ---- arrival points ------------------------------------------------------- */

/* Time at which the tip reaches marker j, first seen at the current row. */
static double refined_arrival(const MarkerRows *r, int j, double s)
{
    if (!r->prev) return r->t;
    double a = r->prev[j], b = r->row[j];
    if (!(a <= s && b > s)) return r->t;
    return r->t_prev + (s - a) / (b - a) * (r->t - r->t_prev);
}

/* One arrival time ta[j] per marker j up to the reach; returns how many
 * (markers 0..n-1, in ascending x).  0 when the tip never appears.  Marker j
 * arrives at the first row whose running maximum of x_s reaches x_j. */
static int arrivals(MarkerRows *r, double s, double *ta)
{
    int n = 0;
    double reach = -INFINITY; /* running maximum of x_s up to the current row */
    for (rows_rewind(r); n < r->nx && rows_next(r);) {
        const double tip = rows_tip(r, s);
        if (tip > reach) reach = tip;
        for (; n < r->nx && reach >= r->x[n]; n++) ta[n] = refined_arrival(r, n, s);
    }
    return n;
}

/* Median gap between neighbouring marker positions (nx >= 2). */
static double marker_spacing(const MarkerRows *g)
{
    int n = g->nx - 1;
    double *gap = dem_malloc((size_t)n * sizeof *gap);
    for (int j = 0; j < n; j++) gap[j] = g->x[j + 1] - g->x[j];
    qsort(gap, (size_t)n, sizeof *gap, sorted_cmp_double);
    double med = n % 2 ? gap[n / 2] : 0.5 * (gap[n / 2 - 1] + gap[n / 2]);
    free(gap);
    return med;
}

/* ---- fit over the dynamic phase ------------------------------------------- */

typedef struct {
    int lo, hi;   /* arrival points lo..hi */
    double slope; /* m/s */
    double r2;    /* 1 - SS_res / SS_tot */
    double sumsq; /* SS_res (m^2) */
    double worst; /* largest |residual| in x (m) */
} LineFit;

static double sum_sq_dev(const double *v, int lo, int hi)
{
    double mean = gsl_stats_mean(v + lo, 1, (size_t)(hi - lo + 1)), ss = 0.0;
    for (int i = lo; i <= hi; i++) ss += (v[i] - mean) * (v[i] - mean);
    return ss;
}

/* Least-squares x = c0 + c1 t over points lo..hi; 0 if degenerate. */
static int fit_points(const double *t, const double *x, int lo, int hi, LineFit *f)
{
    int n = hi - lo + 1;
    if (n < 2 || !(t[hi] > t[lo])) return 0;
    double c0, c1, cov00, cov01, cov11, sumsq;
    gsl_fit_linear(t + lo, 1, x + lo, 1, (size_t)n, &c0, &c1, &cov00, &cov01, &cov11, &sumsq);
    if (!isfinite(c1)) return 0;
    double sstot = sum_sq_dev(x, lo, hi), worst = 0.0;
    for (int i = lo; i <= hi; i++) worst = fmax(worst, fabs(x[i] - (c0 + c1 * t[i])));
    *f = (LineFit){ lo, hi, c1, sstot > 0.0 ? 1.0 - sumsq / sstot : NAN, sumsq, worst };
    return 1;
}

/* Longest straight run of at least CS_MIN_FIT points within lo..hi (every
 * residual at most tol); equal lengths: the smaller SS_res. */
static int straight_run(const double *t, const double *x, int lo, int hi, double tol, LineFit *best)
{
    for (int len = hi - lo + 1; len >= CS_MIN_FIT; len--) {
        int found = 0;
        for (int a = lo; a + len - 1 <= hi; a++) {
            LineFit f;
            if (!fit_points(t, x, a, a + len - 1, &f) || f.worst > tol) continue;
            if (!found || f.sumsq < best->sumsq) *best = f;
            found = 1;
        }
        if (found) return 1;
    }
    return 0;
}

/* The points in the middle (1 - 2 CS_TRIM) of the reach, as lo..hi. */
static void trimmed_range(const double *x, int n, int *lo, int *hi)
{
    double span = x[n - 1] - x[0], eps = 1e-9 * fabs(span);
    double x0 = x[0] + CS_TRIM * span - eps, x1 = x[n - 1] - CS_TRIM * span + eps;
    *lo = 0;
    while (*lo < n && x[*lo] < x0) (*lo)++;
    *hi = n - 1;
    while (*hi >= 0 && x[*hi] > x1) (*hi)--;
}

/* c(s) and its fit for threshold index i into out; 1 if the fit is usable. */
static int speed_for_threshold(MarkerRows *g, double s, double dx, double *ta, CrackSpeed *out, int i)
{
    int n = arrivals(g, s, ta), lo, hi;
    if (n < CS_MIN_FIT) return 0;
    trimmed_range(g->x, n, &lo, &hi);
    LineFit f;
    if (hi - lo + 1 < CS_MIN_FIT || !straight_run(ta, g->x, lo, hi, CS_STRAIGHT * dx, &f)) return 0;
    if (!(f.slope > 0.0)) return 0;
    out->speed[i] = f.slope;
    out->r2[i] = f.r2;
    out->n_fit[i] = f.hi - f.lo + 1;
    out->t_fit0[i] = ta[f.lo];
    out->t_fit1[i] = ta[f.hi];
    return 1;
}

/* ---- plateau -------------------------------------------------------------- */

static double rel_spread(const double *v, int lo, int hi)
{
    double mn = v[lo], mx = v[lo], sum = 0.0;
    for (int i = lo; i <= hi; i++) {
        mn = fmin(mn, v[i]);
        mx = fmax(mx, v[i]);
        sum += v[i];
    }
    return (mx - mn) / (sum / (hi - lo + 1));
}

/* Length of the run of finite values starting at i. */
static int finite_run(const double *v, int n, int i)
{
    int k = i;
    while (k < n && isfinite(v[k])) k++;
    return k - i;
}

static int longest_finite_run(const double *v, int n)
{
    int best = 0;
    for (int i = 0; i < n; i++) {
        int r = finite_run(v, n, i);
        if (r > best) best = r;
    }
    return best;
}

/* Smallest spread of any window of width >= minw (all values finite). */
static double min_spread(const double *v, int n, int minw)
{
    double best = INFINITY;
    for (int lo = 0; lo < n; lo++)
        for (int hi = lo + minw - 1; hi < lo + finite_run(v, n, lo); hi++)
            best = fmin(best, rel_spread(v, lo, hi));
    return best;
}

static void plateau_select(const double *v, int n, int *plo, int *phi)
{
    *plo = *phi = -1;
    int longest = longest_finite_run(v, n);
    if (longest == 0) return;
    int minw = longest < CS_PLATEAU_MIN ? longest : CS_PLATEAU_MIN;
    double limit = min_spread(v, n, minw) + CS_PLATEAU_TOL, best_sp = INFINITY;
    int best_w = 0;
    for (int lo = 0; lo < n; lo++) {
        for (int hi = lo + minw - 1; hi < lo + finite_run(v, n, lo); hi++) {
            double sp = rel_spread(v, lo, hi);
            int w = hi - lo + 1;
            if (sp > limit || w < best_w || (w == best_w && sp >= best_sp)) continue;
            best_w = w;
            best_sp = sp;
            *plo = lo;
            *phi = hi;
        }
    }
}

/* ---- crack speed ---------------------------------------------------------- */

static void result_clear(CrackSpeed *out, const double *thr, int n_thr)
{
    memset(out, 0, sizeof *out);
    out->n_thr = n_thr > 0 && n_thr <= CS_MAX_THRESHOLDS ? n_thr : 0;
    for (int i = 0; i < CS_MAX_THRESHOLDS; i++) {
        out->thr[i] = i < out->n_thr ? thr[i] : NAN;
        out->speed[i] = out->r2[i] = out->t_fit0[i] = out->t_fit1[i] = NAN;
    }
    out->plateau_lo = out->plateau_hi = -1;
    out->speed_mean = out->speed_std = NAN;
}

static int check_thresholds(const double *thr, int n_thr, char *err, size_t errlen)
{
    if (n_thr < 1 || n_thr > CS_MAX_THRESHOLDS) {
        text_error(err, errlen, "crack speed: %d thresholds given, need 1 to %d", n_thr,
                CS_MAX_THRESHOLDS);
        return 1;
    }
    for (int i = 0; i < n_thr; i++) {
        if (!(thr[i] > 0.0) || !isfinite(thr[i])) {
            text_error(err, errlen, "crack speed: threshold %d is %g m; thresholds must be positive",
                    i + 1, thr[i]);
            return 1;
        }
        if (i > 0 && !(thr[i] > thr[i - 1])) {
            text_error(err, errlen, "crack speed: thresholds must be ascending (%g m after %g m)",
                    thr[i], thr[i - 1]);
            return 1;
        }
    }
    return 0;
}

static void plateau_stats(CrackSpeed *out)
{
    plateau_select(out->speed, out->n_thr, &out->plateau_lo, &out->plateau_hi);
    size_t w = (size_t)(out->plateau_hi - out->plateau_lo + 1);
    const double *v = out->speed + out->plateau_lo;
    out->speed_mean = gsl_stats_mean(v, 1, w);
    out->speed_std = w > 1 ? gsl_stats_sd(v, 1, w) : 0.0;
}

int crack_speed(MarkerRows *g, const double *thr, int n_thr, CrackSpeed *out, char *err, size_t errlen)
{
    text_error(err, errlen, "%s", "");
    result_clear(out, thr, n_thr);
    if (check_thresholds(thr, n_thr, err, errlen)) return 1;
    const int nt = rows_count(g);
    if (g->nx < 2 || nt < 2) {
        text_error(err, errlen, "crack speed: need at least 2 markers and 2 sample times (have %d and %d)",
                g->nx, nt);
        return 1;
    }
    double dx = marker_spacing(g);
    double *ta = dem_malloc((size_t)g->nx * sizeof *ta);
    int usable = 0;
    for (int i = 0; i < n_thr; i++) usable += speed_for_threshold(g, thr[i], dx, ta, out, i);
    free(ta);
    if (usable == 0) {
        text_error(err, errlen,
                "crack speed: no threshold gives a usable fit (no straight run of %d marker "
                "arrivals in the middle of the tip's reach); largest dy %.3g m, thresholds %.3g to %.3g m",
                CS_MIN_FIT, rows_max_dy(g), thr[0], thr[n_thr - 1]);
        return 1;
    }
    plateau_stats(out);
    return 0;
}

/* ---- JSON --------------------------------------------------------------- */

void crack_speed_json(json_t *obj, const CrackSpeed *cs)
{
    out_num(obj, O_analysis_crack_speed_mps, cs->speed_mean);
    out_num(obj, O_analysis_crack_speed_std_mps, cs->speed_std);
    json_t *list = jo_array();
    for (int k = 0; k < cs->n_thr; k++) {
        json_t *one = jo_object();
        out_num(one, O_threshold_threshold_m, cs->thr[k]);
        out_num(one, O_threshold_speed_mps, cs->speed[k]);
        out_num(one, O_threshold_r2, cs->r2[k]);
        out_int(one, O_threshold_points, cs->n_fit[k]);
        out_bool(one, O_threshold_plateau, cs->plateau_lo >= 0 && k >= cs->plateau_lo && k <= cs->plateau_hi);
        jo_append(list, one);
    }
    out_set(obj, O_analysis_crack_speed_by_threshold, list);
}
