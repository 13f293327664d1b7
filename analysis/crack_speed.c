/* crack_speed.c -- crack-tip tracking and propagation speed from marker tracks
 * (Gaume et al. 2015, Appendix A; van Herwijnen and Jamieson 2005).
 *
 * Owns everything crack_speed.h declares: the MarkerTracks container, its CSV
 * reader, the tip series x_s(t), the default thresholds and the speed c(s)
 * with its plateau mean.  The same code serves the in-run module and
 * `pst speed MARKERS.csv` on field tracks.
 *
 * Reader.  A header line names the columns (x_m, t_s, dy_m required, in any
 * order; other columns ignored; a UTF-8 BOM and CRLF endings accepted); blank
 * lines and lines starting with '#' are skipped anywhere; every data line must
 * have the header's number of fields and finite numbers in the required ones.
 * Errors are one line, "FILE:LINE: ...".  Rows are appended to the tracks;
 * after an error the tracks keep only the rows they had before.
 *
 * Data.  Rows (x, t, dy) in any order are put on a grid: the distinct marker
 * positions x_j and the distinct sample times t_k (exact values, sorted); a
 * (x, t) pair given twice keeps the later row; a pair with no row counts as
 * "not exceeding", as does a non-finite dy; rows with a non-finite x or t
 * are ignored.  dy is positive toward the substratum.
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
#include "crack_speed.h"

#include "error.h"
#include "jsonio.h"
#include "sorted.h"

#include <gsl/gsl_fit.h>
#include <gsl/gsl_statistics_double.h>

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>

#define CS_MIN_FIT 4                  /* fewest arrival points in a fit */
static const double CS_TRIM = 0.10;   /* fraction of the reach dropped at each end */
static const double CS_STRAIGHT = 0.5; /* allowed residual, in marker spacings */
static const double CS_PLATEAU_TOL = 0.02; /* spread tolerance for wider plateaus */
#define CS_PLATEAU_MIN 3

__attribute__((format(printf, 3, 4)))
static void set_err(char *err, size_t errlen, const char *fmt, ...)
{
    if (!err || errlen == 0) return;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err, errlen, fmt, ap);
    va_end(ap);
}

/* ---- tracks --------------------------------------------------------------- */

void tracks_init(MarkerTracks *m)
{
    m->n = m->cap = 0;
    m->x = m->t = m->dy = NULL;
}

void tracks_free(MarkerTracks *m)
{
    free(m->x);
    free(m->t);
    free(m->dy);
    tracks_init(m);
}

void tracks_add(MarkerTracks *m, double x, double t, double dy)
{
    if (m->n == m->cap) {
        int cap = m->cap ? 2 * m->cap : 256;
        m->x = dem_realloc(m->x, (size_t)cap * sizeof *m->x);
        m->t = dem_realloc(m->t, (size_t)cap * sizeof *m->t);
        m->dy = dem_realloc(m->dy, (size_t)cap * sizeof *m->dy);
        m->cap = cap;
    }
    m->x[m->n] = x;
    m->t[m->n] = t;
    m->dy[m->n] = dy;
    m->n++;
}

/* ---- CSV reader ----------------------------------------------------------- */

enum { COL_X, COL_T, COL_DY, N_REQUIRED };
static const char *const REQUIRED[N_REQUIRED] = { "x_m", "t_s", "dy_m" };

typedef struct {
    const char *path;
    int line;
    int n_cols;
    int col[N_REQUIRED]; /* field index of each required column, -1 if absent */
    char *err;
    size_t errlen;
} CsvReader;

/* Strips leading and trailing blanks (and the CR of CRLF files) in place. */
static char *trim(char *s)
{
    s += strspn(s, " \t");
    size_t n = strlen(s);
    while (n > 0 && strchr(" \t\r\n", s[n - 1])) s[--n] = '\0';
    return s;
}

/* Splits s at the next comma: returns the field (trimmed), *rest the text
 * after the comma or NULL after the last field. */
static char *next_field(char *s, char **rest)
{
    char *comma = strchr(s, ',');
    if (comma) {
        *comma = '\0';
        *rest = comma + 1;
    } else {
        *rest = NULL;
    }
    return trim(s);
}

static int csv_header(CsvReader *r, char *line)
{
    for (int c = 0; c < N_REQUIRED; c++) r->col[c] = -1;
    r->n_cols = 0;
    for (char *rest = line; rest; r->n_cols++) {
        char *name = next_field(rest, &rest);
        for (int c = 0; c < N_REQUIRED; c++) {
            if (strcmp(name, REQUIRED[c]) != 0) continue;
            if (r->col[c] >= 0) {
                set_err(r->err, r->errlen, "%s:%d: column '%s' appears twice in the header",
                        r->path, r->line, name);
                return 1;
            }
            r->col[c] = r->n_cols;
        }
    }
    for (int c = 0; c < N_REQUIRED; c++) {
        if (r->col[c] >= 0) continue;
        set_err(r->err, r->errlen, "%s:%d: header has no column '%s' (need x_m, t_s, dy_m)",
                r->path, r->line, REQUIRED[c]);
        return 1;
    }
    return 0;
}

static int parse_number(CsvReader *r, const char *text, const char *column, double *v)
{
    char *end;
    errno = 0;
    *v = strtod(text, &end);
    if (text[0] == '\0' || *end != '\0') {
        set_err(r->err, r->errlen, "%s:%d: column '%s': not a number: '%s'", r->path, r->line,
                column, text);
        return 1;
    }
    if (!isfinite(*v) || errno == ERANGE) {
        set_err(r->err, r->errlen, "%s:%d: column '%s': not a finite number: '%s'", r->path,
                r->line, column, text);
        return 1;
    }
    return 0;
}

static int csv_row(CsvReader *r, char *line, MarkerTracks *m)
{
    double v[N_REQUIRED] = { 0 };
    int k = 0;
    for (char *rest = line; rest; k++) {
        char *field = next_field(rest, &rest);
        for (int c = 0; c < N_REQUIRED; c++)
            if (k == r->col[c] && parse_number(r, field, REQUIRED[c], &v[c])) return 1;
    }
    if (k != r->n_cols) {
        set_err(r->err, r->errlen, "%s:%d: %d columns, but the header has %d", r->path, r->line,
                k, r->n_cols);
        return 1;
    }
    tracks_add(m, v[COL_X], v[COL_T], v[COL_DY]);
    return 0;
}

/* Blank lines and lines whose first non-blank character is '#'. */
static int skip_line(const char *s)
{
    s += strspn(s, " \t\r\n");
    return *s == '\0' || *s == '#';
}

static void drop_bom(char *s)
{
    size_t n = strlen(s);
    if (n >= 3 && strncmp(s, "\xEF\xBB\xBF", 3) == 0) memmove(s, s + 3, n - 2);
}

/* Reads every line of f; 0 or 1 with the message set. */
static int csv_lines(CsvReader *r, FILE *f, MarkerTracks *m)
{
    char *line = NULL;
    size_t cap = 0;
    int have_header = 0, status = 0, rows = 0;
    while (status == 0 && getline(&line, &cap, f) >= 0) {
        r->line++;
        if (r->line == 1) drop_bom(line);
        if (skip_line(line)) continue;
        if (!have_header) {
            status = csv_header(r, line);
            have_header = 1;
        } else {
            status = csv_row(r, line, m);
            rows++;
        }
    }
    if (status == 0 && ferror(f)) {
        set_err(r->err, r->errlen, "cannot read '%s': %s", r->path, strerror(errno));
        status = 1;
    } else if (status == 0 && !have_header) {
        set_err(r->err, r->errlen, "%s: no header line (need x_m, t_s, dy_m)", r->path);
        status = 1;
    } else if (status == 0 && rows == 0) {
        set_err(r->err, r->errlen, "%s: no data rows after the header", r->path);
        status = 1;
    }
    free(line);
    return status;
}

/* Rows are appended to m (initialised by the caller); on error m keeps the
 * rows it had before. */
int tracks_read_csv(const char *path, MarkerTracks *m, char *err, size_t errlen)
{
    set_err(err, errlen, "%s", "");
    FILE *f = fopen(path, "r");
    if (!f) {
        set_err(err, errlen, "cannot open '%s': %s", path, strerror(errno));
        return 1;
    }
    CsvReader r = { .path = path, .err = err, .errlen = errlen };
    int n0 = m->n;
    int status = csv_lines(&r, f, m);
    fclose(f);
    if (status) m->n = n0;
    return status;
}

/* ---- grid of marker x by sample time -------------------------------------- */

typedef struct {
    int nt, nx;
    double *t;  /* distinct sample times, ascending */
    double *x;  /* distinct marker positions, ascending */
    double *dy; /* dy[k * nx + j] at (t[k], x[j]); NAN where no row */
} Grid;


/* Rows with a non-finite x or t are left out. */
static void grid_build(const MarkerTracks *m, Grid *g)
{
    g->t = sorted_distinct(m->t, m->n, &g->nt);
    g->x = sorted_distinct(m->x, m->n, &g->nx);
    size_t cells = (size_t)g->nt * (size_t)g->nx;
    g->dy = dem_malloc(cells * sizeof *g->dy);
    for (size_t c = 0; c < cells; c++) g->dy[c] = NAN;
    for (int i = 0; i < m->n; i++) {
        int k = sorted_index(g->t, g->nt, m->t[i]), j = sorted_index(g->x, g->nx, m->x[i]);
        if (k >= 0 && j >= 0) g->dy[(size_t)k * (size_t)g->nx + (size_t)j] = m->dy[i];
    }
}

static void grid_free(Grid *g)
{
    free(g->t);
    free(g->x);
    free(g->dy);
}

static double grid_dy(const Grid *g, int k, int j) { return g->dy[(size_t)k * (size_t)g->nx + (size_t)j]; }

/* x_s(t_k) for every sample time into tips[0..nt-1]. */
static void grid_tips(const Grid *g, double s, double *tips)
{
    for (int k = 0; k < g->nt; k++) {
        tips[k] = NAN;
        for (int j = g->nx - 1; j >= 0; j--) {
            if (grid_dy(g, k, j) > s) {
                tips[k] = g->x[j];
                break;
            }
        }
    }
}

void crack_tip_series(const MarkerTracks *m, double s, double **times, double **tips, int *n)
{
    Grid g;
    grid_build(m, &g);
    *times = g.t;
    *tips = dem_malloc((size_t)g.nt * sizeof **tips);
    grid_tips(&g, s, *tips);
    *n = g.nt;
    free(g.x);
    free(g.dy);
}

void crack_default_thresholds(double s_min, double s_max, int n, double *thr)
{
    for (int i = 0; i < n; i++) thr[i] = n > 1 ? s_min + (s_max - s_min) * i / (n - 1) : s_min;
}

/* ---- arrival points ------------------------------------------------------- */

/* Time at which the tip reaches marker j, first seen at sample k. */
static double refined_arrival(const Grid *g, int k, int j, double s)
{
    if (k == 0) return g->t[0];
    double a = grid_dy(g, k - 1, j), b = grid_dy(g, k, j);
    if (!(a <= s && b > s)) return g->t[k];
    return g->t[k - 1] + (s - a) / (b - a) * (g->t[k] - g->t[k - 1]);
}

/* One arrival time ta[j] per marker j up to the reach; returns how many
 * (markers 0..n-1, in ascending x).  0 when the tip never appears. */
static int arrivals(const Grid *g, const double *tips, double s, double *ta)
{
    int n = 0, k = 0;
    double reach = -INFINITY; /* running maximum of x_s up to sample k */
    for (int j = 0; j < g->nx; j++) {
        /* k: first sample whose running maximum of x_s reaches x_j */
        while (k < g->nt && !(reach >= g->x[j])) {
            if (tips[k] > reach) reach = tips[k];
            if (!(reach >= g->x[j])) k++;
        }
        if (k == g->nt) break;
        ta[n++] = refined_arrival(g, k, j, s);
    }
    return n;
}

/* Median gap between neighbouring marker positions (nx >= 2). */
static double marker_spacing(const Grid *g)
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
static int speed_for_threshold(const Grid *g, double s, double dx, double *tips, double *ta,
                               CrackSpeed *out, int i)
{
    grid_tips(g, s, tips);
    int n = arrivals(g, tips, s, ta), lo, hi;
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
        set_err(err, errlen, "crack speed: %d thresholds given, need 1 to %d", n_thr,
                CS_MAX_THRESHOLDS);
        return 1;
    }
    for (int i = 0; i < n_thr; i++) {
        if (!(thr[i] > 0.0) || !isfinite(thr[i])) {
            set_err(err, errlen, "crack speed: threshold %d is %g m; thresholds must be positive",
                    i + 1, thr[i]);
            return 1;
        }
        if (i > 0 && !(thr[i] > thr[i - 1])) {
            set_err(err, errlen, "crack speed: thresholds must be ascending (%g m after %g m)",
                    thr[i], thr[i - 1]);
            return 1;
        }
    }
    return 0;
}

static double max_dy(const MarkerTracks *m)
{
    double mx = -INFINITY;
    for (int i = 0; i < m->n; i++)
        if (m->dy[i] > mx) mx = m->dy[i];
    return mx;
}

static void plateau_stats(CrackSpeed *out)
{
    plateau_select(out->speed, out->n_thr, &out->plateau_lo, &out->plateau_hi);
    size_t w = (size_t)(out->plateau_hi - out->plateau_lo + 1);
    const double *v = out->speed + out->plateau_lo;
    out->speed_mean = gsl_stats_mean(v, 1, w);
    out->speed_std = w > 1 ? gsl_stats_sd(v, 1, w) : 0.0;
}

int crack_speed(const MarkerTracks *m, const double *thr, int n_thr, CrackSpeed *out, char *err,
                size_t errlen)
{
    set_err(err, errlen, "%s", "");
    result_clear(out, thr, n_thr);
    if (check_thresholds(thr, n_thr, err, errlen)) return 1;
    Grid g;
    grid_build(m, &g);
    if (g.nx < 2 || g.nt < 2) {
        set_err(err, errlen, "crack speed: need at least 2 markers and 2 sample times (have %d and %d)",
                g.nx, g.nt);
        grid_free(&g);
        return 1;
    }
    double dx = marker_spacing(&g);
    double *tips = dem_malloc((size_t)g.nt * sizeof *tips);
    double *ta = dem_malloc((size_t)g.nx * sizeof *ta);
    int usable = 0;
    for (int i = 0; i < n_thr; i++) usable += speed_for_threshold(&g, thr[i], dx, tips, ta, out, i);
    free(tips);
    free(ta);
    grid_free(&g);
    if (usable == 0) {
        set_err(err, errlen,
                "crack speed: no threshold gives a usable fit (no straight run of %d marker "
                "arrivals in the middle of the tip's reach); largest dy %.3g m, thresholds %.3g to %.3g m",
                CS_MIN_FIT, max_dy(m), thr[0], thr[n_thr - 1]);
        return 1;
    }
    plateau_stats(out);
    return 0;
}

/* ---- collapse height ---------------------------------------------------- */

static int cmp_dbl(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* h_c: the median final displacement of the markers that collapsed, those
 * whose final dy exceeds a quarter of the 75th percentile of all final dy.
 * (A quarter of the *largest* was the first rule: slab ends that fall off the
 * column then became the reference and h_c came out at 9.5 cm for a 4 cm
 * layer.)  The final displacement is the one at each marker's latest sample. */
double tracks_collapse_height(const MarkerTracks *m)
{
    Grid g;
    grid_build(m, &g);
    if (g.nx == 0 || g.nt == 0) {
        grid_free(&g);
        return NAN;
    }
    double *last = dem_malloc((size_t)g.nx * sizeof(double));
    int n_fin = 0;
    for (int j = 0; j < g.nx; j++) {
        double v = NAN;
        for (int k = g.nt - 1; k >= 0 && isnan(v); k--)
            if (isfinite(grid_dy(&g, k, j))) v = grid_dy(&g, k, j);
        if (isfinite(v)) last[n_fin++] = v;
    }
    qsort(last, (size_t)n_fin, sizeof(double), cmp_dbl);
    const double ref = n_fin ? last[(3 * (n_fin - 1)) / 4] : NAN;
    int n = 0;
    for (int j = 0; j < n_fin; j++)
        if (ref > 0.0 && last[j] > 0.25 * ref) last[n++] = last[j];
    double h = NAN;
    if (n > 0) {
        qsort(last, (size_t)n, sizeof(double), cmp_dbl);
        h = n % 2 ? last[n / 2] : 0.5 * (last[n / 2 - 1] + last[n / 2]);
    }
    free(last);
    grid_free(&g);
    return h;
}

int crack_auto_thresholds(const MarkerTracks *m, double *thr)
{
    const double h = tracks_collapse_height(m);
    if (!(h >= CS_MIN_COLLAPSE)) return 0; /* elastic deflection only: no crack to time */
    crack_default_thresholds(0.1 * h, 0.8 * h, CS_AUTO_THRESHOLDS, thr);
    return CS_AUTO_THRESHOLDS;
}

/* ---- JSON --------------------------------------------------------------- */

void crack_speed_json(json_t *obj, const CrackSpeed *cs)
{
    jo_num(obj, "crack_speed_mps", cs->speed_mean);
    jo_num(obj, "crack_speed_std_mps", cs->speed_std);
    json_t *list = jo_array();
    for (int k = 0; k < cs->n_thr; k++) {
        json_t *one = jo_object();
        jo_num(one, "threshold_m", cs->thr[k]);
        jo_num(one, "speed_mps", cs->speed[k]);
        jo_num(one, "r2", cs->r2[k]);
        jo_int(one, "points", cs->n_fit[k]);
        jo_bool(one, "plateau", cs->plateau_lo >= 0 && k >= cs->plateau_lo && k <= cs->plateau_hi);
        jo_append(list, one);
    }
    jo_set(obj, "crack_speed_by_threshold", list);
}
