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
#include "analysis/crack_speed.h"

#include "core/error.h"
#include "core/sorted.h"
#include "io/jsonio.h"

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
    char *buf;          /* getline's line */
    size_t cap;
    int have_header, rows;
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

static int csv_row(CsvReader *r, char *line, double v[N_REQUIRED])
{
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

/* The next data row of f into v: 1, 0 at the end of the file, -1 with the
 * message set (r->line counts lines; the header is read on the way). */
static int csv_next(CsvReader *r, FILE *f, double v[N_REQUIRED])
{
    while (getline(&r->buf, &r->cap, f) >= 0) {
        r->line++;
        if (r->line == 1) drop_bom(r->buf);
        if (skip_line(r->buf)) continue;
        if (!r->have_header) {
            if (csv_header(r, r->buf)) return -1;
            r->have_header = 1;
            continue;
        }
        if (csv_row(r, r->buf, v)) return -1;
        r->rows++;
        return 1;
    }
    if (ferror(f)) {
        set_err(r->err, r->errlen, "cannot read '%s': %s", r->path, strerror(errno));
        return -1;
    }
    if (!r->have_header) {
        set_err(r->err, r->errlen, "%s: no header line (need x_m, t_s, dy_m)", r->path);
        return -1;
    }
    if (r->rows == 0) {
        set_err(r->err, r->errlen, "%s: no data rows after the header", r->path);
        return -1;
    }
    return 0;
}

/* Reads every line of f into m; 0 or 1 with the message set. */
static int csv_lines(CsvReader *r, FILE *f, MarkerTracks *m)
{
    double v[N_REQUIRED] = { 0 };
    int got;
    while ((got = csv_next(r, f, v)) == 1) tracks_add(m, v[COL_X], v[COL_T], v[COL_DY]);
    return got < 0;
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
    free(r.buf);
    fclose(f);
    if (status) m->n = n0;
    return status;
}

/* ---- marker rows by sample time -------------------------------------------- */

/* The data seen as a grid: the distinct marker positions x_j, and for each
 * distinct sample time t_k (ascending) a row of dy at every x_j (NAN where
 * no row).  Every computation below walks the rows in time order, holding
 * the current row and the one before: from tracks in memory (the grid is
 * built, any row order), or streamed from a CSV whose times never decrease
 * (a run's markers.csv), with memory for two rows whatever its length. */
struct MarkerRows {
    int nx;
    double *x;              /* distinct marker positions, ascending */
    double t, t_prev;       /* times of the current and the previous row */
    const double *row, *prev; /* dy of the current and the previous row (prev NULL at the first) */
    /* in memory */
    int nt, k;
    double *gt, *gdy;       /* distinct times; dy[k * nx + j] */
    /* streamed */
    FILE *f;
    CsvReader rd;
    double *buf[2];
    int have_next, ended;
    double next[N_REQUIRED]; /* the row read ahead (of the next time) */
};

static MarkerRows *rows_alloc(void) { return dem_calloc(1, sizeof(MarkerRows)); }

MarkerRows *rows_from_tracks(const MarkerTracks *m)
{
    MarkerRows *r = rows_alloc();
    r->gt = sorted_distinct(m->t, m->n, &r->nt);
    r->x = sorted_distinct(m->x, m->n, &r->nx);
    size_t cells = (size_t)r->nt * (size_t)r->nx;
    r->gdy = dem_malloc((cells ? cells : 1) * sizeof *r->gdy);
    for (size_t c = 0; c < cells; c++) r->gdy[c] = NAN;
    for (int i = 0; i < m->n; i++) { /* rows with a non-finite x or t are left out */
        int k = sorted_index(r->gt, r->nt, m->t[i]), j = sorted_index(r->x, r->nx, m->x[i]);
        if (k >= 0 && j >= 0) r->gdy[(size_t)k * (size_t)r->nx + (size_t)j] = m->dy[i];
    }
    r->k = -1;
    return r;
}

void rows_free(MarkerRows *r)
{
    if (!r) return;
    if (r->f) fclose(r->f);
    free(r->rd.buf);
    free(r->x);
    free(r->gt);
    free(r->gdy);
    free(r->buf[0]);
    free(r->buf[1]);
    free(r);
}

/* Adds x to the ascending distinct set r->x (capacity *cap). */
static void distinct_insert(MarkerRows *r, int *cap, double x)
{
    int lo = 0, hi = r->nx;
    while (lo < hi) {
        const int mid = (lo + hi) / 2;
        if (r->x[mid] < x) lo = mid + 1;
        else hi = mid;
    }
    if (lo < r->nx && r->x[lo] == x) return;
    if (r->nx == *cap) {
        *cap = *cap ? 2 * *cap : 64;
        r->x = dem_realloc(r->x, (size_t)*cap * sizeof *r->x);
    }
    memmove(r->x + lo + 1, r->x + lo, (size_t)(r->nx - lo) * sizeof *r->x);
    r->x[lo] = x;
    r->nx++;
}

static void rows_rewind(MarkerRows *r)
{
    r->row = r->prev = NULL;
    if (!r->f) {
        r->k = -1;
        return;
    }
    rewind(r->f);
    r->rd.line = r->rd.rows = r->rd.have_header = 0;
    r->have_next = r->ended = 0;
}

/* The next data row of the stream with a finite x and t (the grid's rule). */
static int stream_read(MarkerRows *r, double v[N_REQUIRED])
{
    int got;
    while ((got = csv_next(&r->rd, r->f, v)) == 1)
        if (isfinite(v[COL_X]) && isfinite(v[COL_T])) return 1;
    return got;
}

/* Advances to the next row; 0 after the last. */
static int rows_next(MarkerRows *r)
{
    r->prev = r->row;
    r->t_prev = r->t;
    if (!r->f) {
        if (++r->k >= r->nt) return 0;
        r->t = r->gt[r->k];
        r->row = r->gdy + (size_t)r->k * (size_t)r->nx;
        return 1;
    }
    if (!r->have_next && (r->ended || stream_read(r, r->next) != 1)) {
        r->ended = 1;
        return 0;
    }
    double *row = r->buf[r->row == r->buf[0]]; /* not the one prev now points at */
    for (int j = 0; j < r->nx; j++) row[j] = NAN;
    r->t = r->next[COL_T];
    do { /* a (x, t) given twice keeps the later row, as in the grid */
        const int j = sorted_index(r->x, r->nx, r->next[COL_X]);
        if (j >= 0) row[j] = r->next[COL_DY];
        r->have_next = stream_read(r, r->next) == 1;
    } while (r->have_next && r->next[COL_T] == r->t);
    r->ended = !r->have_next;
    r->row = row;
    return 1;
}

MarkerRows *rows_from_csv(const char *path, char *err, size_t errlen)
{
    set_err(err, errlen, "%s", "");
    MarkerRows *r = rows_alloc();
    r->f = fopen(path, "r");
    if (!r->f) {
        set_err(err, errlen, "cannot open '%s': %s", path, strerror(errno));
        rows_free(r);
        return NULL;
    }
    r->rd = (CsvReader){ .path = path, .err = err, .errlen = errlen };
    /* first pass: the markers, and whether the times never decrease */
    double v[N_REQUIRED] = { 0 }, t_last = -INFINITY;
    int cap = 0, got, ordered = 1;
    while ((got = stream_read(r, v)) == 1) {
        distinct_insert(r, &cap, v[COL_X]);
        ordered &= v[COL_T] >= t_last;
        t_last = v[COL_T];
    }
    if (got < 0) {
        rows_free(r);
        return NULL;
    }
    if (ordered) {
        r->buf[0] = dem_malloc(((size_t)r->nx + 1) * sizeof(double));
        r->buf[1] = dem_malloc(((size_t)r->nx + 1) * sizeof(double));
        rows_rewind(r);
        return r;
    }
    /* rows in any order (a field file): the whole grid in memory */
    rows_free(r);
    MarkerTracks m;
    tracks_init(&m);
    if (tracks_read_csv(path, &m, err, errlen)) {
        tracks_free(&m);
        return NULL;
    }
    r = rows_from_tracks(&m);
    tracks_free(&m);
    return r;
}

/* x_s of the current row: the largest x_j with dy > s, NAN when none. */
static double row_tip(const MarkerRows *r, double s)
{
    for (int j = r->nx - 1; j >= 0; j--)
        if (r->row[j] > s) return r->x[j];
    return NAN;
}

/* Number of rows (one pass). */
static int rows_count(MarkerRows *r)
{
    int n = 0;
    for (rows_rewind(r); rows_next(r);) n++;
    return n;
}

void crack_tip_series(const MarkerTracks *m, double s, double **times, double **tips, int *n)
{
    MarkerRows *r = rows_from_tracks(m);
    *n = rows_count(r);
    *times = dem_malloc(((size_t)*n + 1) * sizeof **times);
    *tips = dem_malloc(((size_t)*n + 1) * sizeof **tips);
    int k = 0;
    for (rows_rewind(r); rows_next(r); k++) {
        (*times)[k] = r->t;
        (*tips)[k] = row_tip(r, s);
    }
    rows_free(r);
}

void rows_write_tips(MarkerRows *r, const double *thr, int n_thr, FILE *f)
{
    for (int i = 0; i < n_thr; i++)
        for (rows_rewind(r); rows_next(r);) {
            const double x = row_tip(r, thr[i]);
            if (isfinite(x)) fprintf(f, "%.6g,%.6g,%.6g\n", r->t, thr[i], x);
        }
}

void crack_default_thresholds(double s_min, double s_max, int n, double *thr)
{
    for (int i = 0; i < n; i++) thr[i] = n > 1 ? s_min + (s_max - s_min) * i / (n - 1) : s_min;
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
        const double tip = row_tip(r, s);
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

static double max_dy(MarkerRows *r)
{
    double mx = -INFINITY;
    for (rows_rewind(r); rows_next(r);)
        for (int j = 0; j < r->nx; j++)
            if (r->row[j] > mx) mx = r->row[j];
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

int rows_crack_speed(MarkerRows *g, const double *thr, int n_thr, CrackSpeed *out, char *err, size_t errlen)
{
    set_err(err, errlen, "%s", "");
    result_clear(out, thr, n_thr);
    if (check_thresholds(thr, n_thr, err, errlen)) return 1;
    const int nt = rows_count(g);
    if (g->nx < 2 || nt < 2) {
        set_err(err, errlen, "crack speed: need at least 2 markers and 2 sample times (have %d and %d)",
                g->nx, nt);
        return 1;
    }
    double dx = marker_spacing(g);
    double *ta = dem_malloc((size_t)g->nx * sizeof *ta);
    int usable = 0;
    for (int i = 0; i < n_thr; i++) usable += speed_for_threshold(g, thr[i], dx, ta, out, i);
    free(ta);
    if (usable == 0) {
        set_err(err, errlen,
                "crack speed: no threshold gives a usable fit (no straight run of %d marker "
                "arrivals in the middle of the tip's reach); largest dy %.3g m, thresholds %.3g to %.3g m",
                CS_MIN_FIT, max_dy(g), thr[0], thr[n_thr - 1]);
        return 1;
    }
    plateau_stats(out);
    return 0;
}

int crack_speed(const MarkerTracks *m, const double *thr, int n_thr, CrackSpeed *out, char *err, size_t errlen)
{
    MarkerRows *r = rows_from_tracks(m);
    const int st = rows_crack_speed(r, thr, n_thr, out, err, errlen);
    rows_free(r);
    return st;
}

/* ---- collapse height ---------------------------------------------------- */

static int cmp_dbl(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* The final displacement of each marker (its latest finite sample), NAN
 * where it has none. */
static void rows_final(MarkerRows *g, double *last)
{
    for (int j = 0; j < g->nx; j++) last[j] = NAN;
    for (rows_rewind(g); rows_next(g);)
        for (int j = 0; j < g->nx; j++)
            if (isfinite(g->row[j])) last[j] = g->row[j];
}

/* The markers that collapsed: final dy above a quarter of the 75th percentile
 * of all final dy (a quarter of the *largest* was the first rule: slab ends
 * that fall off the column then became the reference and h_c came out at
 * 9.5 cm for a 4 cm layer).  Sets collapsed[j]; returns the median final dy
 * of those markers (NAN if none). */
static double rows_collapsed(MarkerRows *g, const double *last, int *collapsed)
{
    double *v = dem_malloc((size_t)(g->nx ? g->nx : 1) * sizeof(double));
    int n_fin = 0;
    for (int j = 0; j < g->nx; j++)
        if (isfinite(last[j])) v[n_fin++] = last[j];
    qsort(v, (size_t)n_fin, sizeof(double), cmp_dbl);
    const double ref = n_fin ? v[(3 * (n_fin - 1)) / 4] : NAN;
    int n = 0;
    for (int j = 0; j < g->nx; j++) {
        collapsed[j] = ref > 0.0 && isfinite(last[j]) && last[j] > 0.25 * ref;
        if (collapsed[j]) v[n++] = last[j];
    }
    qsort(v, (size_t)n, sizeof(double), cmp_dbl);
    const double h = n == 0 ? NAN : n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
    free(v);
    return h;
}

static double median_in_place(double *v, int n)
{
    qsort(v, (size_t)n, sizeof(double), cmp_dbl);
    return n == 0 ? NAN : n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/* h_c, read as the paper reads Fig. 8: the displacement at which the slab
 * rests once the whole layer has collapsed ("after 0.32 s, the entire WL has
 * collapsed leading to a constant vertical displacement of the slab
 * approximately equal to 1.8 cm"), not the last sample of the run, while the
 * debris goes on compacting under an undamped slab (2.03 cm at 0.32-0.35 s,
 * 2.34 cm at 0.6 s on issue 10's default scene).  The slab is down once every
 * collapsed marker has passed half of their median final dy (t_down); each
 * marker's plateau is its mean dy over CS_LANDING_WINDOW from CS_LANDING_DELAY
 * after t_down (the fall's end and first bounce skipped), or its last sample
 * if the run ended before; h_c is the median of the plateaus. */
double rows_collapse_height(MarkerRows *g)
{
    if (g->nx == 0) return NAN;
    double *last = dem_malloc((size_t)g->nx * sizeof(double)), *sum = dem_calloc((size_t)g->nx, sizeof(double));
    int *collapsed = dem_malloc((size_t)g->nx * sizeof(int)), *cnt = dem_calloc((size_t)g->nx, sizeof(int));
    rows_final(g, last);
    const double h_final = rows_collapsed(g, last, collapsed);
    /* t_down: the latest first passage of h_final / 2 */
    double t_down = -INFINITY;
    int *passed = dem_calloc((size_t)g->nx, sizeof(int));
    for (rows_rewind(g); isfinite(h_final) && rows_next(g);)
        for (int j = 0; j < g->nx; j++)
            if (collapsed[j] && !passed[j] && g->row[j] >= 0.5 * h_final) passed[j] = 1, t_down = g->t;
    const double t0 = t_down + CS_LANDING_DELAY, t1 = t0 + CS_LANDING_WINDOW;
    for (rows_rewind(g); isfinite(h_final) && rows_next(g) && g->t <= t1;)
        for (int j = 0; j < g->nx; j++)
            if (collapsed[j] && isfinite(g->row[j]) && g->t >= t0) sum[j] += g->row[j], cnt[j]++;
    int n = 0;
    for (int j = 0; j < g->nx; j++)
        if (collapsed[j]) last[n++] = cnt[j] ? sum[j] / cnt[j] : last[j];
    const double h = median_in_place(last, n);
    free(last);
    free(sum);
    free(collapsed);
    free(cnt);
    free(passed);
    return h;
}

Rebound rows_rebound(MarkerRows *g, double hc)
{
    Rebound out = {0.0, NAN, NAN};
    if (g->nx == 0 || !(hc > 0.0)) return out;
    /* per marker: the highest dy since it first reached 0.9 h_c, and the
     * largest fall below it after that */
    double *top = dem_malloc((size_t)g->nx * sizeof(double));
    for (int j = 0; j < g->nx; j++) top[j] = NAN;
    for (rows_rewind(g); rows_next(g);)
        for (int j = 0; j < g->nx; j++) {
            const double dy = g->row[j];
            if (!isfinite(dy)) continue;
            if (isnan(top[j])) {
                if (dy >= 0.9 * hc) top[j] = dy;
                continue;
            }
            top[j] = fmax(top[j], dy);
            if (top[j] - dy > out.drop_m) {
                out.drop_m = top[j] - dy;
                out.x_m = g->x[j];
                out.t_s = g->t;
            }
        }
    free(top);
    return out;
}

Suspension rows_suspension(MarkerRows *g, double hc, double (*front_at)(double t, void *ctx), void *ctx, double x_end)
{
    Suspension out = {NAN, NAN, NAN, 0};
    double sum = 0.0;
    for (rows_rewind(g); hc > 0.0 && rows_next(g);) {
        const double front = front_at(g->t, ctx);
        if (!(front > 0.0)) continue;
        /* touchdown: the furthest marker behind the front lying on the layer */
        double x_td = NAN;
        for (int j = 0; j < g->nx && g->x[j] < front; j++)
            if (isfinite(g->row[j]) && g->row[j] >= 0.9 * hc) x_td = g->x[j];
        if (isnan(x_td)) continue;
        if (isnan(out.t_touchdown_s)) {
            out.t_touchdown_s = g->t;
            out.crack_at_touchdown_m = front;
        }
        if (front >= x_end) break; /* the front has reached the far end: no longer a running crack */
        sum += front - x_td;
        out.n_rows++;
    }
    out.suspended_mean_m = out.n_rows ? sum / out.n_rows : NAN;
    return out;
}

double tracks_collapse_height(const MarkerTracks *m)
{
    MarkerRows *r = rows_from_tracks(m);
    const double h = rows_collapse_height(r);
    rows_free(r);
    return h;
}

int rows_auto_thresholds(MarkerRows *r, double *thr)
{
    const double h = rows_collapse_height(r);
    if (!(h >= CS_MIN_COLLAPSE)) return 0; /* elastic deflection only: no crack to time */
    crack_default_thresholds(0.1 * h, 0.8 * h, CS_AUTO_THRESHOLDS, thr);
    return CS_AUTO_THRESHOLDS;
}

int crack_auto_thresholds(const MarkerTracks *m, double *thr)
{
    MarkerRows *r = rows_from_tracks(m);
    const int n = rows_auto_thresholds(r, thr);
    rows_free(r);
    return n;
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
