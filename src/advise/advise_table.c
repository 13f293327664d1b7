/* advise_table.c -- owns the arrest table: the CSV reader (lines, meta, header,
 * rows; one "FILE:LINE: column NAME: ..." message per error) and the grid it
 * fills (unique axis values, one slot per point, completeness); advise.h
 * documents the format. */
#include "advise_internal.h"

#include "cli.h"

#include "error.h"
#include "sorted.h"
#include "text.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAX_FIELDS 128

/* ---- messages ------------------------------------------------------------- */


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
    if (!bad && ferror(f)) bad = cli_fail(r->w.err, r->w.errlen, "%s: cannot read: %s", r->w.path, strerror(errno));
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



/* Every row into its grid slot; a duplicate names both lines. */
static int fill_grid(const Reader *r, AdviseTable *t)
{
    Where w = r->w;
    for (int k = 0; k < r->n_row; k++) {
        const AdvisePoint *p = &r->row[k];
        size_t q = adv_slot(t, sorted_index(t->slope_deg, t->n_slope, p->slope_deg),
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
                if (!t->point[adv_slot(t, s, i, j)].line)
                    return cli_fail(err, len, "%s: grid incomplete: no row for slope_deg = %g, density_kg_m3 = %g, "
                                "thickness_m = %g (every slope needs all %d densities x %d thicknesses)",
                                t->path, t->slope_deg[s], t->density_kg_m3[i], t->thickness_m[j], t->n_rho, t->n_d);
    return 0;
}

static int build_grid(const Reader *r, AdviseTable *t, char *err, size_t len)
{
    if (r->n_row == 0) return cli_fail(err, len, "%s: no data rows (a header and one row per simulated PST)", t->path);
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
    if (!f) return cli_fail(err, errlen, "%s: cannot open the advise table: %s", path, strerror(errno));
    Reader r = { .w = { t->path, 0, err, errlen }, .t = t };
    int bad = read_lines(&r, f);
    fclose(f);
    if (!bad && !r.have_header) bad = cli_fail(err, errlen, "%s: no header line (column names)", path);
    if (!bad) bad = build_grid(&r, t, err, errlen);
    free(r.row);
    if (bad) advise_table_free(t);
    return bad;
}
