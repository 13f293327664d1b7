/* advise.c -- see advise.h.
 *
 * Sections: messages; the table reader (lines, meta, header, rows); the grid
 * (unique axis values, one slot per point); the query (bracketing, corners,
 * multilinear weights, regime); printing (text, JSON); --simulate (child
 * `pst run`, summary.json); the command line.
 *
 * Interpolation is a weighted sum over the corners of the enclosing cell
 * (weights: products of the 1D linear weights), i.e. bilinear in (rho, D) at
 * each bracketing slope and then linear in psi.  It is written out rather
 * than taken from gsl_interp2d because the rules need the corners anyway
 * (their outcomes decide the regime, any non-finite corner voids a
 * quantity, and the corners are printed), and gsl_interp2d knows neither
 * NaN corners nor a third axis.
 */
#include "advise.h"

#include "error.h"
#include "json_get.h"
#include "sim.h"
#include "sorted.h"
#include "sweep.h"
#include "text.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#define DEFAULT_TABLE "params/advise/arrest_table.csv"
#define DEFAULT_BASE "params/advise/base.ini"
#define REGIME_SWEEP "params/sweeps/regime_psi0.ini" /* builds the table: its K when there is no table */
#define MAX_FIELDS 128
#define PATHLEN 4096

/* ---- messages ------------------------------------------------------------- */

__attribute__((format(printf, 3, 4)))
static int fail(char *err, size_t len, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err, len, fmt, ap);
    va_end(ap);
    return 1;
}

/* Where the reader is, for "FILE:LINE: " messages. */
typedef struct {
    const char *path;
    int line;
    char *err;
    size_t errlen;
} Where;

__attribute__((format(printf, 2, 3)))
static int fail_at(const Where *w, const char *fmt, ...)
{
    int n = snprintf(w->err, w->errlen, "%s:%d: ", w->path, w->line);
    if (n < 0 || (size_t)n >= w->errlen) return 1;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(w->err + n, w->errlen - (size_t)n, fmt, ap);
    va_end(ap);
    return 1;
}

static const char *regime_name(int regime)
{
    return regime == ADVISE_SF ? "SF" : regime == ADVISE_END ? "END" : "BOUNDARY";
}

/* ---- the table reader ----------------------------------------------------- */

enum { C_SLOPE, C_RHO, C_D, C_OUTCOME, C_LSTAR, C_FRONT, C_SPEED, C_AC, C_L, C_SIGC, N_COLS };

static const struct {
    const char *name;
    int required;
} COLUMN[N_COLS] = {
    { "slope_deg", 1 },          { "density_kg_m3", 1 },   { "thickness_m", 1 },
    { "outcome", 1 },            { "propagation_distance_m", 1 },
    { "wl_front_max_m", 0 },     { "crack_speed_mps", 1 }, { "critical_length_m", 1 },
    { "column_length_m", 1 },    { "wl_compressive_strength_pa", 0 },
};

typedef struct {
    Where w;
    AdviseTable *t;
    int have_header, n_fields;
    int col[N_COLS];            /* field index of each column, -1 if absent */
    AdvisePoint *row;
    int n_row, cap_row;
} Reader;

/* Splits line at commas into at most MAX_FIELDS trimmed fields; -1 if more. */
static int split_fields(char *line, char *field[MAX_FIELDS])
{
    int n = 0;
    for (char *p = line;; n++) {
        if (n == MAX_FIELDS) return -1;
        char *comma = strchr(p, ',');
        if (comma) *comma = '\0';
        field[n] = text_trim(p);
        if (!comma) return n + 1;
        p = comma + 1;
    }
}

/* A number or nan; finite_only also refuses nan. */
static int parse_number(const Where *w, int col, const char *text, int finite_only, double *x)
{
    char *end;
    errno = 0;
    *x = strtod(text, &end);
    if (end == text || *end) return fail_at(w, "column %s: '%s' is not a number", COLUMN[col].name, text);
    if (isinf(*x) || (finite_only && isnan(*x)))
        return fail_at(w, "column %s: %s must be a finite number%s", COLUMN[col].name, text,
                       finite_only ? "" : " or nan");
    return 0;
}

static int parse_positive(const Where *w, const char *key, const char *text, double *x)
{
    char *end;
    *x = strtod(text, &end);
    if (end == text || *end || !(*x > 0.0) || isinf(*x))
        return fail_at(w, "meta %s = %s: expected a positive number", key, text);
    return 0;
}

/* "# meta: key = value"; other comments are free text. */
static int read_meta(Reader *r, char *comment)
{
    char *s = text_trim(comment);
    if (strncmp(s, "meta:", 5) != 0) return 0;
    char *eq = strchr(s + 5, '=');
    if (!eq) return fail_at(&r->w, "meta line needs 'key = value'");
    *eq = '\0';
    char *key = text_trim(s + 5), *value = text_trim(eq + 1);
    AdviseTable *t = r->t;
    if (!strcmp(key, "base")) {
        if (!*value || strlen(value) >= sizeof t->base) return fail_at(&r->w, "meta base: expected a scene path");
        memcpy(t->base, value, strlen(value) + 1);
        return 0;
    }
    if (!strcmp(key, "wl_strength_over_load")) return parse_positive(&r->w, key, value, &t->wl_strength_over_load);
    if (!strcmp(key, "column_length_m")) return parse_positive(&r->w, key, value, &t->column_length_m);
    return 0; /* a generator's own record (date, sweep): not ours to judge */
}

static int read_header(Reader *r, char **field, int n)
{
    for (int c = 0; c < N_COLS; c++) r->col[c] = -1;
    for (int k = 0; k < n; k++)
        for (int c = 0; c < N_COLS; c++) {
            if (strcmp(field[k], COLUMN[c].name) != 0) continue;
            if (r->col[c] >= 0) return fail_at(&r->w, "column %s appears twice in the header", COLUMN[c].name);
            r->col[c] = k;
        }
    for (int c = 0; c < N_COLS; c++)
        if (COLUMN[c].required && r->col[c] < 0)
            return fail_at(&r->w, "column %s: missing from the header (required: slope_deg, density_kg_m3, "
                           "thickness_m, outcome, propagation_distance_m, crack_speed_mps, critical_length_m, "
                           "column_length_m)", COLUMN[c].name);
    r->have_header = 1;
    r->n_fields = n;
    return 0;
}

static int parse_outcome(const Where *w, const char *text, int *outcome)
{
    if (!strcmp(text, "SF")) *outcome = ADVISE_SF;
    else if (!strcmp(text, "END")) *outcome = ADVISE_END;
    else return fail_at(w, "column outcome: '%s' is not an outcome (allowed SF, END)", text);
    return 0;
}

/* l* must agree with the outcome: the arrest has a place, a run to the end none. */
static int check_l_star(const Where *w, const AdvisePoint *p)
{
    if (p->outcome == ADVISE_SF && !(p->l_star_m > 0.0))
        return fail_at(w, "column propagation_distance_m: outcome SF needs a positive l* (m), not %g", p->l_star_m);
    if (p->outcome == ADVISE_END && !isnan(p->l_star_m))
        return fail_at(w, "column propagation_distance_m: outcome END has no l*: expected nan, not %g", p->l_star_m);
    return 0;
}

static double *point_field(AdvisePoint *p, int col)
{
    switch (col) {
    case C_SLOPE: return &p->slope_deg;
    case C_RHO: return &p->density_kg_m3;
    case C_D: return &p->thickness_m;
    case C_LSTAR: return &p->l_star_m;
    case C_FRONT: return &p->wl_front_max_m;
    case C_SPEED: return &p->crack_speed_mps;
    case C_AC: return &p->critical_length_m;
    case C_L: return &p->column_length_m;
    case C_SIGC: return &p->wl_compressive_strength_pa;
    default: return NULL;
    }
}

static int read_row(Reader *r, char **field, int n)
{
    if (n != r->n_fields)
        return fail_at(&r->w, "%d fields, the header has %d", n, r->n_fields);
    AdvisePoint p;
    p.line = r->w.line;
    for (int c = 0; c < N_COLS; c++) {
        double *x = point_field(&p, c);
        if (x) *x = NAN;
        if (r->col[c] < 0) continue;
        const char *text = field[r->col[c]];
        int coordinate = c == C_SLOPE || c == C_RHO || c == C_D;
        if (c == C_OUTCOME ? parse_outcome(&r->w, text, &p.outcome) : parse_number(&r->w, c, text, coordinate, x))
            return 1;
    }
    if (check_l_star(&r->w, &p)) return 1;
    if (r->n_row == r->cap_row) {
        r->cap_row = r->cap_row ? 2 * r->cap_row : 64;
        r->row = dem_realloc(r->row, (size_t)r->cap_row * sizeof *r->row);
    }
    r->row[r->n_row++] = p;
    return 0;
}

static int read_line(Reader *r, char *line)
{
    char *s = text_trim(line);
    if (!*s) return 0;
    if (*s == '#') return read_meta(r, s + 1);
    char *field[MAX_FIELDS];
    int n = split_fields(s, field);
    if (n < 0) return fail_at(&r->w, "more than %d fields", MAX_FIELDS);
    return r->have_header ? read_row(r, field, n) : read_header(r, field, n);
}

static int read_lines(Reader *r, FILE *f)
{
    char *line = NULL;
    size_t cap = 0;
    int bad = 0;
    while (!bad && getline(&line, &cap, f) >= 0) {
        r->w.line++;
        bad = read_line(r, line);
    }
    if (!bad && ferror(f)) bad = fail(r->w.err, r->w.errlen, "%s: cannot read: %s", r->w.path, strerror(errno));
    free(line);
    return bad;
}

/* ---- the grid ------------------------------------------------------------- */

/* The distinct values of one coordinate of the rows, ascending (malloc'd;
 * the reader has checked they are finite). */
static double *axis_values(const AdvisePoint *row, int n_row, size_t offset, int *n_out)
{
    double *v = dem_malloc((size_t)(n_row > 0 ? n_row : 1) * sizeof *v);
    for (int k = 0; k < n_row; k++) v[k] = *(const double *)((const char *)&row[k] + offset);
    double *axis = sorted_distinct(v, n_row, n_out);
    free(v);
    return axis;
}


static size_t slot(const AdviseTable *t, int s, int i, int j) { return ((size_t)s * t->n_rho + i) * t->n_d + j; }

/* Every row into its grid slot; a duplicate names both lines. */
static int fill_grid(const Reader *r, AdviseTable *t)
{
    Where w = r->w;
    for (int k = 0; k < r->n_row; k++) {
        const AdvisePoint *p = &r->row[k];
        size_t q = slot(t, sorted_index(t->slope_deg, t->n_slope, p->slope_deg),
                        sorted_index(t->density_kg_m3, t->n_rho, p->density_kg_m3),
                        sorted_index(t->thickness_m, t->n_d, p->thickness_m));
        w.line = p->line;
        if (t->point[q].line)
            return fail_at(&w, "duplicate point slope_deg = %g, density_kg_m3 = %g, thickness_m = %g "
                           "(first at line %d)", p->slope_deg, p->density_kg_m3, p->thickness_m, t->point[q].line);
        t->point[q] = *p;
    }
    return 0;
}

/* The first empty slot, named by its coordinates (it has no line). */
static int check_complete(const AdviseTable *t, char *err, size_t len)
{
    for (int s = 0; s < t->n_slope; s++)
        for (int i = 0; i < t->n_rho; i++)
            for (int j = 0; j < t->n_d; j++)
                if (!t->point[slot(t, s, i, j)].line)
                    return fail(err, len, "%s: grid incomplete: no row for slope_deg = %g, density_kg_m3 = %g, "
                                "thickness_m = %g (every slope needs all %d densities x %d thicknesses)",
                                t->path, t->slope_deg[s], t->density_kg_m3[i], t->thickness_m[j], t->n_rho, t->n_d);
    return 0;
}

static int build_grid(const Reader *r, AdviseTable *t, char *err, size_t len)
{
    if (r->n_row == 0) return fail(err, len, "%s: no data rows (a header and one row per simulated PST)", t->path);
    t->slope_deg = axis_values(r->row, r->n_row, offsetof(AdvisePoint, slope_deg), &t->n_slope);
    t->density_kg_m3 = axis_values(r->row, r->n_row, offsetof(AdvisePoint, density_kg_m3), &t->n_rho);
    t->thickness_m = axis_values(r->row, r->n_row, offsetof(AdvisePoint, thickness_m), &t->n_d);
    t->point = dem_calloc((size_t)t->n_slope * t->n_rho * t->n_d, sizeof *t->point);
    return fill_grid(r, t) || check_complete(t, err, len);
}

void advise_table_free(AdviseTable *t)
{
    free(t->slope_deg);
    free(t->density_kg_m3);
    free(t->thickness_m);
    free(t->point);
    t->slope_deg = t->density_kg_m3 = t->thickness_m = NULL;
    t->point = NULL;
}

int advise_table_read(const char *path, AdviseTable *t, char *err, size_t errlen)
{
    memset(t, 0, sizeof *t);
    t->wl_strength_over_load = t->column_length_m = NAN;
    snprintf(t->path, sizeof t->path, "%s", path);
    FILE *f = fopen(path, "r");
    if (!f) return fail(err, errlen, "%s: cannot open the advise table: %s", path, strerror(errno));
    Reader r = { .w = { t->path, 0, err, errlen }, .t = t };
    int bad = read_lines(&r, f);
    fclose(f);
    if (!bad && !r.have_header) bad = fail(err, errlen, "%s: no header line (column names)", path);
    if (!bad) bad = build_grid(&r, t, err, errlen);
    free(r.row);
    if (bad) advise_table_free(t);
    return bad;
}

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
    return fail(err, len, "%s %g: outside the table %s: allowed %g .. %g %s (no extrapolation; "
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
                const AdvisePoint *p = &t->point[slot(t, bs.i[s], br.i[i], bd.i[j])];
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

/* ---- printing ------------------------------------------------------------- */

/* Why the margin: l* is chaotic (0.12 -> 0.36 m under micrometre saw shifts). */
static const char MARGIN_WHY[] = "l* + max(0.3 m, 0.25 l*) rounded up to 0.1 m, a margin for the scatter of l*";

static void print_regime_text(FILE *f, const Advice *a)
{
    if (a->regime == ADVISE_SF) {
        fprintf(f, "  regime SF: the crack arrests; the slab fractures at l* = %.2f m from the left end\n", a->l_star_m);
        fprintf(f, "  column length: at least %.2f m to see the arrest (a shorter column looks like END);\n"
                   "                 recommended %.1f m (%s)\n", a->min_column_length_m, a->recommended_column_length_m,
                MARGIN_WHY);
        return;
    }
    if (a->regime == ADVISE_END)
        fprintf(f, "  regime END: no arrest within the simulated column of %g m: the crack runs to the end\n",
                a->longer_than_m);
    else
        fprintf(f, "  regime BOUNDARY: near the SF/END boundary, arrest uncertain: %d of %d neighbouring PSTs\n"
                   "                   arrested, the largest l* among them %.2f m\n", a->n_corner_sf, a->n_corner,
                a->l_star_m);
    fprintf(f, "  column length: longer than %g m needed to say (a longer column, or --simulate --column-length L)\n",
            a->longer_than_m);
}

static void print_quantities_text(FILE *f, const Advice *a)
{
    fprintf(f, "  crack speed c = "); /* the weak-layer front's, the robust one (docs/ACCURACY.md) */
    fprintf(f, isfinite(a->crack_speed_mps) ? "%.1f m/s (weak-layer front)" : "unknown", a->crack_speed_mps);
    fprintf(f, ", critical cut length a_c = ");
    fprintf(f, isfinite(a->critical_length_m) ? "%.3f m\n" : "unknown\n", a->critical_length_m);
}

static void print_corners_text(FILE *f, const Advice *a)
{
    fprintf(f, "    slope_deg  density_kg_m3  thickness_m  outcome  l*_m   weight  line\n");
    for (int k = 0; k < a->n_corner; k++) {
        const AdvisePoint *p = &a->corner[k];
        fprintf(f, "    %9g  %13g  %11g  %-7s  %5.2f  %6.4f  %d\n", p->slope_deg, p->density_kg_m3, p->thickness_m,
                regime_name(p->outcome), p->l_star_m, a->corner_weight[k], p->line);
    }
}

static void print_source_text(FILE *f, const Advice *a, const AdviseSource *src)
{
    const AdviseTable *t = src->table;
    if (t) {
        fprintf(f, "  from the table %s (valid: density %g .. %g kg/m^3, thickness %g .. %g m, slope %g .. %g deg),\n"
                   "  %d simulated PSTs around the point:\n", t->path, t->density_kg_m3[0],
                t->density_kg_m3[t->n_rho - 1], t->thickness_m[0], t->thickness_m[t->n_d - 1], t->slope_deg[0],
                t->slope_deg[t->n_slope - 1], a->n_corner);
        print_corners_text(f, a);
        return;
    }
    if (src->reran_longer)
        fprintf(f, "  from a simulation: END at L = %g m, so rerun once at L = %g m: %s\n", src->column_length_m / 2,
                src->column_length_m, src->run_dir);
    else fprintf(f, "  from a simulation at L = %g m: %s\n", src->column_length_m, src->run_dir);
}

void advise_print_text(FILE *f, const Advice *a, const AdviseSource *src)
{
    fprintf(f, "pst advise: density %g kg/m^3, thickness %g m, slope %g deg\n", a->density_kg_m3, a->thickness_m,
            a->slope_deg);
    print_regime_text(f, a);
    print_quantities_text(f, a);
    print_source_text(f, a, src);
}

static void json_number(FILE *f, double v)
{
    if (isfinite(v)) fprintf(f, "%.8g", v);
    else fputs("null", f);
}

static void json_string(FILE *f, const char *s)
{
    fputc('"', f);
    for (; *s; s++) {
        unsigned char c = (unsigned char)*s;
        if (c == '"' || c == '\\') fprintf(f, "\\%c", c);
        else if (c < 0x20) fprintf(f, "\\u%04x", c);
        else fputc(c, f);
    }
    fputc('"', f);
}

/* "name": value, -- the members of the answer, in order. */
static void json_member_number(FILE *f, const char *indent, const char *name, double v)
{
    fprintf(f, "%s\"%s\": ", indent, name);
    json_number(f, v);
    fputs(",\n", f);
}

static void json_corners(FILE *f, const Advice *a)
{
    fputs("  \"corners\": [", f);
    for (int k = 0; k < a->n_corner; k++) {
        const AdvisePoint *p = &a->corner[k];
        fprintf(f, "%s\n    {\"slope_deg\": %.8g, \"density_kg_m3\": %.8g, \"thickness_m\": %.8g, \"outcome\": \"%s\", "
                   "\"propagation_distance_m\": ", k ? "," : "", p->slope_deg, p->density_kg_m3, p->thickness_m,
                regime_name(p->outcome));
        json_number(f, p->l_star_m);
        fputs(", \"crack_speed_mps\": ", f);
        json_number(f, p->crack_speed_mps);
        fputs(", \"critical_length_m\": ", f);
        json_number(f, p->critical_length_m);
        fputs(", \"column_length_m\": ", f);
        json_number(f, p->column_length_m);
        fprintf(f, ", \"weight\": %.8g, \"line\": %d}", a->corner_weight[k], p->line);
    }
    fputs(a->n_corner ? "\n  ],\n" : "],\n", f);
}

static void json_range(FILE *f, const char *name, const double *x, int n, const char *sep)
{
    fprintf(f, "\"%s\": [%.8g, %.8g]%s", name, x[0], x[n - 1], sep);
}

static void json_source(FILE *f, const AdviseSource *src)
{
    const AdviseTable *t = src->table;
    if (t) {
        fputs("  \"source\": \"table\",\n  \"table\": {\"path\": ", f);
        json_string(f, t->path);
        fputs(", \"base\": ", f);
        if (t->base[0]) json_string(f, t->base);
        else fputs("null", f);
        fputs(", \"wl_strength_over_load\": ", f);
        json_number(f, t->wl_strength_over_load);
        fputs(", \"column_length_m\": ", f);
        json_number(f, t->column_length_m);
        fputs(",\n            \"valid_ranges\": {", f);
        json_range(f, "density_kg_m3", t->density_kg_m3, t->n_rho, ", ");
        json_range(f, "thickness_m", t->thickness_m, t->n_d, ", ");
        json_range(f, "slope_deg", t->slope_deg, t->n_slope, "}},\n");
        fputs("  \"simulation\": null\n", f);
        return;
    }
    fputs("  \"source\": \"simulation\",\n  \"table\": null,\n  \"simulation\": {\"run_dir\": ", f);
    json_string(f, src->run_dir);
    fputs(", \"column_length_m\": ", f);
    json_number(f, src->column_length_m);
    fprintf(f, ", \"reran_at_double_length\": %s}\n", src->reran_longer ? "true" : "false");
}

void advise_print_json(FILE *f, const Advice *a, const AdviseSource *src)
{
    fprintf(f, "{\n  \"inputs\": {\"density_kg_m3\": %.8g, \"thickness_m\": %.8g, \"slope_deg\": %.8g},\n",
            a->density_kg_m3, a->thickness_m, a->slope_deg);
    fprintf(f, "  \"regime\": \"%s\",\n", regime_name(a->regime));
    json_member_number(f, "  ", "l_star_m", a->l_star_m);
    json_member_number(f, "  ", "recommended_column_length_m", a->recommended_column_length_m);
    json_member_number(f, "  ", "min_column_length_m", a->min_column_length_m);
    json_member_number(f, "  ", "column_length_must_exceed_m", a->longer_than_m);
    json_member_number(f, "  ", "crack_speed_mps", a->crack_speed_mps);
    json_member_number(f, "  ", "critical_length_m", a->critical_length_m);
    fprintf(f, "  \"corners_sf\": %d,\n", a->n_corner_sf);
    json_corners(f, a);
    json_source(f, src);
    fputs("}\n", f);
}

/* ---- the command line: options -------------------------------------------- */

typedef struct {
    double rho, D, psi;         /* kg/m^3, m, deg */
    int have_rho, have_D;
    const char *table;          /* NULL: DEFAULT_TABLE */
    int json, simulate;
    double column_length_m;     /* --simulate: NaN keeps the base scene's */
    const char *out;            /* --simulate: NULL gives runs/advise/... */
    int threads;
    int help;
} Cli;

static void usage(FILE *f)
{
    fprintf(f,
            "usage: pst advise --density RHO --thickness D [--slope PSI] [--table FILE] [--json]\n"
            "                  [--simulate [--column-length L] [--out DIR] [--threads N]]\n\n"
            "Will a propagation saw test on this slab show fracture arrest (SF: the slab breaks at\n"
            "l*) or run to the end (END), and which column length shows it?  RHO in kg/m^3, D in m,\n"
            "PSI in deg (default 0).  Answered from a table of simulated PSTs (default\n"
            DEFAULT_TABLE ", made by `make advise-table`; format in params/advise/README.md),\n"
            "interpolated inside the table and never extrapolated.  --simulate runs `pst run` at the\n"
            "point instead, with the table's convention (base scene, E and sigma_t from density,\n"
            "sigma_c^WL = K rho g D cos psi); an END without --column-length is rerun once at twice the\n"
            "column length.  Exit status: 0 answered, 2 bad input, 3 run-time failure.\n");
}

static int parse_real(const char *option, const char *text, const char *unit, double *x, char *err, size_t len)
{
    char *end;
    *x = strtod(text, &end);
    if (end == text || *end || !isfinite(*x)) return fail(err, len, "%s %s: not a number (%s)", option, text, unit);
    return 0;
}

static int parse_threads(const char *text, int *threads, char *err, size_t len)
{
    char *end;
    long v = strtol(text, &end, 10);
    if (end == text || *end || v < 1 || v > 256) return fail(err, len, "--threads %s: allowed 1 .. 256", text);
    *threads = (int)v;
    return 0;
}

/* One option at argv[*k] (its value, if any, at argv[*k + 1]). */
static int parse_option(Cli *c, int argc, char **argv, int *k, char *err, size_t len)
{
    const char *a = argv[*k];
    const char *v = *k + 1 < argc ? argv[*k + 1] : NULL;
    if (!strcmp(a, "--help") || !strcmp(a, "-h")) c->help = 1;
    else if (!strcmp(a, "--json")) c->json = 1;
    else if (!strcmp(a, "--simulate")) c->simulate = 1;
    else if (!v) return fail(err, len, "unknown or incomplete option '%s' (see pst advise --help)", a);
    else {
        ++*k;
        if (!strcmp(a, "--density")) {
            c->have_rho = 1;
            return parse_real(a, v, "kg/m^3", &c->rho, err, len);
        }
        if (!strcmp(a, "--thickness")) {
            c->have_D = 1;
            return parse_real(a, v, "m", &c->D, err, len);
        }
        if (!strcmp(a, "--slope")) return parse_real(a, v, "deg", &c->psi, err, len);
        if (!strcmp(a, "--column-length")) {
            if (parse_real(a, v, "m", &c->column_length_m, err, len)) return 1;
            if (!(c->column_length_m > 0.0)) return fail(err, len, "--column-length %s: must be > 0 m", v);
            return 0;
        }
        if (!strcmp(a, "--table")) c->table = v;
        else if (!strcmp(a, "--out")) c->out = v;
        else if (!strcmp(a, "--threads")) return parse_threads(v, &c->threads, err, len);
        else return fail(err, len, "unknown option '%s' (see pst advise --help)", a);
    }
    return 0;
}

/* Options from argv[2] on (argv[1] == "advise"). */
static int parse_cli(int argc, char **argv, Cli *c, char *err, size_t len)
{
    memset(c, 0, sizeof *c);
    c->column_length_m = NAN;
    c->threads = 1;
    int have_sim_only = 0;
    for (int k = 2; k < argc; k++) {
        const char *a = argv[k];
        have_sim_only |= !strcmp(a, "--column-length") || !strcmp(a, "--out") || !strcmp(a, "--threads");
        if (a[0] != '-') return fail(err, len, "unexpected argument '%s' (see pst advise --help)", a);
        if (parse_option(c, argc, argv, &k, err, len)) return 1;
    }
    if (c->help) return 0;
    if (!c->have_rho || !c->have_D)
        return fail(err, len, "pst advise needs --density RHO (kg/m^3) and --thickness D (m) (see pst advise --help)");
    if (have_sim_only && !c->simulate)
        return fail(err, len, "--column-length, --out and --threads belong to --simulate (the table needs no run)");
    return 0;
}

/* ---- the table answer ----------------------------------------------------- */

static int bad_input(const char *msg)
{
    fprintf(stderr, "pst: error: %s\n", msg);
    return DEM_EXIT_BADINPUT;
}

static int file_exists(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0;
}

static int read_table(const Cli *c, AdviseTable *t, char *err, size_t len)
{
    if (!c->table && !file_exists(DEFAULT_TABLE))
        return fail(err, len, "%s: no advise table here: generate it with `make advise-table` (from the repository "
                    "root), or give --table FILE, or use --simulate", DEFAULT_TABLE);
    return advise_table_read(c->table ? c->table : DEFAULT_TABLE, t, err, len);
}

static void print_answer(FILE *out, const Cli *c, const Advice *a, const AdviseSource *src)
{
    if (c->json) advise_print_json(out, a, src);
    else advise_print_text(out, a, src);
}

static int answer_from_table(const Cli *c, FILE *out)
{
    char err[2048];
    AdviseTable t;
    Advice a;
    if (read_table(c, &t, err, sizeof err)) return bad_input(err);
    int bad = advise_query(&t, c->rho, c->D, c->psi, &a, err, sizeof err);
    if (!bad) {
        AdviseSource src = { &t, NULL, NAN, 0 };
        print_answer(out, c, &a, &src);
    }
    advise_table_free(&t);
    return bad ? bad_input(err) : 0;
}

/* ---- --simulate ----------------------------------------------------------- */

/* The table's convention: base scene and K (defaults without a table). */
typedef struct {
    char base[1024];
    double K;                   /* sigma_c^WL / (rho g D cos psi) */
} Convention;

static int read_convention(const Cli *c, Convention *cv, char *err, size_t len)
{
    snprintf(cv->base, sizeof cv->base, "%s", DEFAULT_BASE);
    if (!c->table && !file_exists(DEFAULT_TABLE)) {
        /* no table: the convention of the sweep that would build it, not a copy of its K */
        static Sweep sw;
        if (sweep_parse(&sw, REGIME_SWEEP, NULL, err, len)) return 1;
        cv->K = sw.wl_strength_over_load;
        return 0;
    }
    AdviseTable t;
    if (read_table(c, &t, err, len)) return 1;
    if (t.base[0]) snprintf(cv->base, sizeof cv->base, "%s", t.base);
    if (isfinite(t.wl_strength_over_load)) cv->K = t.wl_strength_over_load;
    advise_table_free(&t);
    return 0;
}

static void set_arg(char *buf, size_t n, const char *key, double x)
{
    char v[40];
    format_exact(v, sizeof v, x);
    snprintf(buf, n, "%s=%s", key, v);
}

/* The --set list of one point: slab and WL from the table's convention,
 * the column length L (m) when given (NaN: the base scene's).  Returns the
 * number of entries. */
#define N_SETS 7
static int point_sets(const Cli *c, const Convention *cv, double L, char set[N_SETS][96])
{
    set_arg(set[0], 96, "slab.density", c->rho);
    set_arg(set[1], 96, "slab.thickness", c->D);
    set_arg(set[2], 96, "geometry.slope_deg", c->psi);
    set_arg(set[3], 96, "slab.youngs_modulus", sweep_youngs_from_density(c->rho));
    set_arg(set[4], 96, "slab.tensile_strength", sweep_tensile_from_density(c->rho));
    set_arg(set[5], 96, "weak_layer.compressive_strength", sweep_wl_strength_over_load(cv->K, c->rho, c->D, c->psi));
    if (isnan(L)) return N_SETS - 1;
    set_arg(set[6], 96, "geometry.column_length", L);
    return N_SETS;
}

static int decode_status(int w)
{
    if (WIFEXITED(w)) return WEXITSTATUS(w);
    if (WIFSIGNALED(w)) return 128 + WTERMSIG(w);
    return -1;
}

/* `pst run BASE --out DIR ...` as a child; its stdout joins our stderr so
 * that --json output stays one object, its error messages reach the user.
 * Returns its exit status (127: could not be started). */
static int run_child(const char *pst, const Convention *cv, const char *dir, const Cli *c, double L)
{
    char set[N_SETS][96], threads[16];
    int n_sets = point_sets(c, cv, L, set);
    snprintf(threads, sizeof threads, "%d", c->threads);
    const char *argv[10 + 2 * N_SETS];
    int n = 0;
    argv[n++] = pst;
    argv[n++] = "run";
    argv[n++] = cv->base;
    argv[n++] = "--out";
    argv[n++] = dir;
    argv[n++] = "--threads";
    argv[n++] = threads;
    argv[n++] = "--quiet";
    for (int k = 0; k < n_sets; k++) {
        argv[n++] = "--set";
        argv[n++] = set[k];
    }
    argv[n] = NULL;
    fflush(NULL);
    pid_t pid = fork();
    if (pid < 0) return 127;
    if (pid == 0) {
        dup2(2, 1);
        execv(pst, (char *const *)argv);
        fprintf(stderr, "pst advise: cannot execute '%s': %s\n", pst, strerror(errno));
        _exit(127);
    }
    int w;
    while (waitpid(pid, &w, 0) < 0)
        if (errno != EINTR) return 127;
    return decode_status(w);
}

/* The answer of one run from DIR/summary.json; L_m is that run's column. */
static int advice_from_run(const char *dir, const Cli *c, Advice *a, double *L_m, char *err, size_t len)
{
    char path[PATHLEN + 16], outcome[16];
    snprintf(path, sizeof path, "%s/summary.json", dir);
    char *text = json_read_file(path);
    if (!text) return fail(err, len, "%s: cannot read: %s", path, strerror(errno));
    memset(a, 0, sizeof *a);
    a->density_kg_m3 = c->rho;
    a->thickness_m = c->D;
    a->slope_deg = c->psi;
    json_get_string(text, "analysis.outcome", outcome, sizeof outcome);
    a->l_star_m = json_get_number(text, "analysis.propagation_distance_m");
    /* the table's speed is the weak-layer front's (robust, docs/ACCURACY.md): the same here */
    a->crack_speed_mps = json_get_number(text, "analysis.crack_speed_wl_front_mps");
    a->critical_length_m = json_get_number(text, "analysis.critical_length_m");
    *L_m = json_get_number(text, "geometry.column_length_m");
    free(text);
    a->recommended_column_length_m = a->longer_than_m = NAN;
    if (!strcmp(outcome, "SF") && a->l_star_m > 0.0) {
        a->regime = ADVISE_SF;
        a->min_column_length_m = a->l_star_m;
        a->recommended_column_length_m = advise_recommended_column_length(a->l_star_m);
    } else if (!strcmp(outcome, "END")) {
        a->regime = ADVISE_END;
        a->l_star_m = NAN;
        a->min_column_length_m = a->longer_than_m = *L_m;
    } else {
        return fail(err, len, "%s: analysis.outcome '%s' with l* = %g m is neither SF nor END (is analysis.arrest "
                    "on in the base scene?)", path, outcome, a->l_star_m);
    }
    return 0;
}

/* One run at column L (NaN: the base's) into dir, and its answer. */
static int simulate_once(const char *pst, const Convention *cv, const Cli *c, const char *dir, double L,
                         Advice *a, double *L_run)
{
    char err[2048];
    fprintf(stderr, "pst advise: simulating density %g kg/m^3, thickness %g m, slope %g deg", c->rho, c->D, c->psi);
    if (!isnan(L)) fprintf(stderr, ", column %g m", L);
    fprintf(stderr, " (%s -> %s; about half a minute for a 3 m column on one thread)\n", cv->base, dir);
    int status = run_child(pst, cv, dir, c, L);
    if (status == DEM_EXIT_BADINPUT) {
        fprintf(stderr, "pst: error: the point is outside what a scene allows (message of pst run above)\n");
        return DEM_EXIT_BADINPUT;
    }
    if (status != 0) {
        fprintf(stderr, "pst: error: pst run failed with exit status %d (%s)\n", status, dir);
        return DEM_EXIT_RUNTIME;
    }
    if (advice_from_run(dir, c, a, L_run, err, sizeof err)) {
        fprintf(stderr, "pst: error: %s\n", err);
        return DEM_EXIT_RUNTIME;
    }
    return 0;
}

static int find_self(char *buf, size_t n)
{
    ssize_t k = readlink("/proc/self/exe", buf, n - 1);
    if (k < 0) return 1;
    buf[k] = '\0';
    return 0;
}

static int answer_by_simulation(const Cli *c, FILE *out, const char *pst)
{
    char err[2048], self[PATHLEN], dir[PATHLEN], longer[PATHLEN + 8];
    Convention cv;
    if (read_convention(c, &cv, err, sizeof err)) return bad_input(err);
    if (!pst) {
        if (find_self(self, sizeof self)) return bad_input("--simulate: cannot find this program (/proc/self/exe)");
        pst = self;
    }
    if (c->out) snprintf(dir, sizeof dir, "%s", c->out);
    else snprintf(dir, sizeof dir, "runs/advise/rho%g-D%g-psi%g", c->rho, c->D, c->psi);
    Advice a;
    double L_run;
    int status = simulate_once(pst, &cv, c, dir, c->column_length_m, &a, &L_run);
    AdviseSource src = { NULL, dir, L_run, 0 };
    if (!status && a.regime == ADVISE_END && isnan(c->column_length_m) && L_run > 0.0) {
        /* END says only "longer than L": one rerun at 2 L may show the arrest */
        snprintf(longer, sizeof longer, "%s-long", dir);
        status = simulate_once(pst, &cv, c, longer, 2.0 * L_run, &a, &L_run);
        src = (AdviseSource){ NULL, longer, L_run, 1 };
    }
    if (!status) print_answer(out, c, &a, &src);
    return status;
}

/* ---- entry points ---------------------------------------------------------- */

int advise_run(int argc, char **argv, FILE *out, const char *pst)
{
    char err[2048];
    Cli c;
    if (parse_cli(argc, argv, &c, err, sizeof err)) return bad_input(err);
    if (c.help) {
        usage(out);
        return 0;
    }
    return c.simulate ? answer_by_simulation(&c, out, pst) : answer_from_table(&c, out);
}

int advise_main(int argc, char **argv) { return advise_run(argc, argv, stdout, NULL); }
