/* advise_table.c -- owns the arrest table: the CSV reader (lines, meta, header,
 * rows; one "FILE:LINE: column NAME: ..." message per error) and the grid it
 * fills (unique slab values, the strengths of each slab in ascending K, one
 * slot per point, completeness); advise.h documents the format. */
#include "advise/advise_internal.h"

#include "core/cli.h"

#include "core/error.h"
#include "core/sorted.h"
#include "core/text.h"
#include "io/outputs.h"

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
    va_list ap;
    va_start(ap, fmt);
    text_vappend_error(w->err, w->errlen, n, fmt, ap);
    va_end(ap);
    return 1;
}

/* ---- the table reader ----------------------------------------------------- */

enum { C_SLOPE, C_RHO, C_D, C_K, C_OUTCOME, C_AC, C_LSTAR, C_ARREST, C_SPEED, C_FRONT_SF, C_FRONT, C_L, C_SIGC, N_COLS };

static const struct {
    const char *name;
    int required;
} COLUMN[N_COLS] = {
    { "slope_deg", 1 },          { "density_kg_m3", 1 },     { "thickness_m", 1 },
    { "wl_strength_over_load", 1 }, { OUT_KEY(analysis, outcome), 1 }, { OUT_KEY(analysis, critical_length_m), 1 },
    { OUT_KEY(analysis, propagation_distance_m), 1 }, { OUT_KEY(analysis, arrest_distance_m), 1 },
    { "crack_speed_mps", 1 }, /* the table's: the weak-layer front's speed (tools/advise_table.sh) */
    { OUT_KEY(analysis, wl_front_at_slab_fracture_m), 0 }, { OUT_KEY(analysis, wl_front_max_m), 0 }, { "column_length_m", 0 },
    { "wl_compressive_strength_pa", 0 },
};
static const char REQUIRED[] = "slope_deg, density_kg_m3, thickness_m, wl_strength_over_load, outcome, "
                               "critical_length_m, propagation_distance_m, arrest_distance_m, crack_speed_mps";

typedef struct {
    Where w;
    AdviseTable *t;
    int have_header, n_fields;
    int col[N_COLS];            /* field index of each column, -1 if absent */
    AdvisePoint *row;
    int n_row, cap_row;
} Reader;

int adv_split_fields(char *line, char **field, int max)
{
    int n = 0;
    for (char *p = line;; n++) {
        if (n == max) return -1;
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
    if (!strcmp(key, "column_length_m")) return parse_positive(&r->w, key, value, &t->column_length_m);
    if (!strcmp(key, "max_cut_m")) return parse_positive(&r->w, key, value, &t->max_cut_m);
    if (!strcmp(key, "onset_gap_m")) return parse_positive(&r->w, key, value, &t->onset_gap_m);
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
            return fail_at(&r->w, "column %s: missing from the header (required: %s)", COLUMN[c].name, REQUIRED);
    r->have_header = 1;
    r->n_fields = n;
    return 0;
}

static int parse_outcome(const Where *w, const char *text, int *outcome)
{
    *outcome = outcome_from_name(text);
    if (*outcome < 0) return fail_at(w, "column outcome: '%s' is not an outcome (allowed END, SF, ARR, NONE)", text);
    return 0;
}

/* The distances must agree with the outcome: SF has its l*, ARR its arrest
 * distance, and neither has the other's. */
static int check_distances(const Where *w, const AdvisePoint *p)
{
    if (p->outcome == OUTCOME_SF && !(p->l_star_m > 0.0))
        return fail_at(w, "column propagation_distance_m: outcome SF needs a positive l* (m), not %g", p->l_star_m);
    if (p->outcome != OUTCOME_SF && !isnan(p->l_star_m))
        return fail_at(w, "column propagation_distance_m: outcome %s has no l*: expected nan, not %g",
                       outcome_name(p->outcome), p->l_star_m);
    if (p->outcome == OUTCOME_ARR && !(p->arrest_m > 0.0))
        return fail_at(w, "column arrest_distance_m: outcome ARR needs a positive arrest distance (m), not %g",
                       p->arrest_m);
    if (p->outcome != OUTCOME_ARR && !isnan(p->arrest_m))
        return fail_at(w, "column arrest_distance_m: outcome %s has no arrest distance: expected nan, not %g",
                       outcome_name(p->outcome), p->arrest_m);
    if (!(p->strength_over_load > 0.0))
        return fail_at(w, "column wl_strength_over_load: %g is not a positive ratio", p->strength_over_load);
    return 0;
}

static double *point_field(AdvisePoint *p, int col)
{
    switch (col) {
    case C_SLOPE: return &p->slope_deg;
    case C_RHO: return &p->density_kg_m3;
    case C_D: return &p->thickness_m;
    case C_K: return &p->strength_over_load;
    case C_AC: return &p->critical_length_m;
    case C_LSTAR: return &p->l_star_m;
    case C_ARREST: return &p->arrest_m;
    case C_SPEED: return &p->crack_speed_mps;
    case C_FRONT_SF: return &p->front_at_fracture_m;
    case C_FRONT: return &p->front_max_m;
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
        int coordinate = c == C_SLOPE || c == C_RHO || c == C_D || c == C_K;
        if (c == C_OUTCOME ? parse_outcome(&r->w, text, &p.outcome) : parse_number(&r->w, c, text, coordinate, x))
            return 1;
    }
    if (check_distances(&r->w, &p)) return 1;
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
    int n = adv_split_fields(s, field, MAX_FIELDS);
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



/* Slab cell of each row (advise_internal.h's adv_cell). */
static size_t row_cell(const AdviseTable *t, const AdvisePoint *p)
{
    return adv_cell(t, sorted_index(t->slope_deg, t->n_slope, p->slope_deg),
                    sorted_index(t->density_kg_m3, t->n_rho, p->density_kg_m3),
                    sorted_index(t->thickness_m, t->n_d, p->thickness_m));
}

/* Every slab needs the same number (>= 2) of strengths; an empty cell is
 * named by its coordinates (it has no line). */
static int count_levels(const Reader *r, AdviseTable *t, int *count, char *err, size_t len)
{
    for (int k = 0; k < r->n_row; k++) count[row_cell(t, &r->row[k])]++;
    t->n_level = count[0];
    for (int s = 0; s < t->n_slope; s++)
        for (int i = 0; i < t->n_rho; i++)
            for (int j = 0; j < t->n_d; j++) {
                const int c = count[adv_cell(t, s, i, j)];
                if (c == 0)
                    return cli_fail(err, len, "%s: grid incomplete: no row for slope_deg = %g, density_kg_m3 = %g, "
                                    "thickness_m = %g (every slope needs all %d densities x %d thicknesses)",
                                    t->path, t->slope_deg[s], t->density_kg_m3[i], t->thickness_m[j], t->n_rho, t->n_d);
                if (c != t->n_level || c < 2)
                    return cli_fail(err, len, "%s: slope_deg = %g, density_kg_m3 = %g, thickness_m = %g has %d "
                                    "strengths (wl_strength_over_load values), the first slab %d: every slab needs the "
                                    "same number, at least 2", t->path, t->slope_deg[s], t->density_kg_m3[i],
                                    t->thickness_m[j], c, t->n_level);
            }
    return 0;
}

/* Rows into their slots, each slab's strengths in ascending K (insertion: a
 * handful per slab); a strength given twice names both lines. */
static int fill_grid(const Reader *r, AdviseTable *t, int *count)
{
    Where w = r->w;
    memset(count, 0, (size_t)t->n_slope * t->n_rho * t->n_d * sizeof *count);
    for (int k = 0; k < r->n_row; k++) {
        const AdvisePoint *p = &r->row[k];
        const size_t cell = row_cell(t, p);
        AdvisePoint *col = &t->point[cell * (size_t)t->n_level];
        int m = count[cell]++;
        w.line = p->line;
        for (int q = 0; q < m; q++)
            if (col[q].strength_over_load == p->strength_over_load)
                return fail_at(&w, "duplicate point slope_deg = %g, density_kg_m3 = %g, thickness_m = %g, "
                               "wl_strength_over_load = %g (first at line %d)", p->slope_deg, p->density_kg_m3,
                               p->thickness_m, p->strength_over_load, col[q].line);
        for (; m > 0 && col[m - 1].strength_over_load > p->strength_over_load; m--) col[m] = col[m - 1];
        col[m] = *p;
    }
    return 0;
}

static int build_grid(const Reader *r, AdviseTable *t, char *err, size_t len)
{
    if (r->n_row == 0) return cli_fail(err, len, "%s: no data rows (a header and one row per simulated PST)", t->path);
    t->slope_deg = axis_values(r->row, r->n_row, offsetof(AdvisePoint, slope_deg), &t->n_slope);
    t->density_kg_m3 = axis_values(r->row, r->n_row, offsetof(AdvisePoint, density_kg_m3), &t->n_rho);
    t->thickness_m = axis_values(r->row, r->n_row, offsetof(AdvisePoint, thickness_m), &t->n_d);
    const size_t n_cell = (size_t)t->n_slope * t->n_rho * t->n_d;
    int *count = dem_calloc(n_cell, sizeof *count);
    int bad = count_levels(r, t, count, err, len);
    if (!bad) {
        t->point = dem_calloc(n_cell * (size_t)t->n_level, sizeof *t->point);
        bad = fill_grid(r, t, count);
    }
    free(count);
    return bad;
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
    t->column_length_m = t->max_cut_m = NAN;
    t->onset_gap_m = 0.1; /* analysis.onset_gap's default */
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
