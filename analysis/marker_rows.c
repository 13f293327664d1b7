/* marker_rows.c -- marker tracks, their CSV reader and the rows by sample
 * time.  See marker_rows.h. */
#include "analysis/marker_rows.h"

#include "core/error.h"
#include "core/sorted.h"
#include "core/text.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>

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
    return text_trim(s); /* blanks, and the CR of CRLF files */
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
                text_error(r->err, r->errlen, "%s:%d: column '%s' appears twice in the header",
                        r->path, r->line, name);
                return 1;
            }
            r->col[c] = r->n_cols;
        }
    }
    for (int c = 0; c < N_REQUIRED; c++) {
        if (r->col[c] >= 0) continue;
        text_error(r->err, r->errlen, "%s:%d: header has no column '%s' (need x_m, t_s, dy_m)",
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
        text_error(r->err, r->errlen, "%s:%d: column '%s': not a number: '%s'", r->path, r->line,
                column, text);
        return 1;
    }
    if (!isfinite(*v) || errno == ERANGE) {
        text_error(r->err, r->errlen, "%s:%d: column '%s': not a finite number: '%s'", r->path,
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
        text_error(r->err, r->errlen, "%s:%d: %d columns, but the header has %d", r->path, r->line,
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
        text_error(r->err, r->errlen, "cannot read '%s': %s", r->path, strerror(errno));
        return -1;
    }
    if (!r->have_header) {
        text_error(r->err, r->errlen, "%s: no header line (need x_m, t_s, dy_m)", r->path);
        return -1;
    }
    if (r->rows == 0) {
        text_error(r->err, r->errlen, "%s: no data rows after the header", r->path);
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
    text_error(err, errlen, "%s", "");
    FILE *f = fopen(path, "r");
    if (!f) {
        text_error(err, errlen, "cannot open '%s': %s", path, strerror(errno));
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

/* ---- rows by sample time ------------------------------------------------- */

/* Where the rows come from: the grid in memory (any row order), or a CSV
 * stream whose times never decrease, read a sample time at a time. */
struct RowSource {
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

static MarkerRows *rows_alloc(void)
{
    MarkerRows *r = dem_calloc(1, sizeof(MarkerRows));
    r->src = dem_calloc(1, sizeof(struct RowSource));
    return r;
}

MarkerRows *rows_from_tracks(const MarkerTracks *m)
{
    MarkerRows *r = rows_alloc();
    struct RowSource *g = r->src;
    g->gt = sorted_distinct(m->t, m->n, &g->nt);
    r->x = sorted_distinct(m->x, m->n, &r->nx);
    size_t cells = (size_t)g->nt * (size_t)r->nx;
    g->gdy = dem_malloc((cells ? cells : 1) * sizeof *g->gdy);
    for (size_t c = 0; c < cells; c++) g->gdy[c] = NAN;
    for (int i = 0; i < m->n; i++) { /* rows with a non-finite x or t are left out */
        int k = sorted_index(g->gt, g->nt, m->t[i]), j = sorted_index(r->x, r->nx, m->x[i]);
        if (k >= 0 && j >= 0) g->gdy[(size_t)k * (size_t)r->nx + (size_t)j] = m->dy[i];
    }
    g->k = -1;
    return r;
}

void rows_free(MarkerRows *r)
{
    if (!r) return;
    struct RowSource *g = r->src;
    if (g->f) fclose(g->f);
    free(g->rd.buf);
    free(g->gt);
    free(g->gdy);
    free(g->buf[0]);
    free(g->buf[1]);
    free(g);
    free(r->x);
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

void rows_rewind(MarkerRows *r)
{
    struct RowSource *g = r->src;
    r->row = r->prev = NULL;
    if (!g->f) {
        g->k = -1;
        return;
    }
    rewind(g->f);
    g->rd.line = g->rd.rows = g->rd.have_header = 0;
    g->have_next = g->ended = 0;
}

/* The next data row of the stream with a finite x and t (the grid's rule). */
static int stream_read(struct RowSource *g, double v[N_REQUIRED])
{
    int got;
    while ((got = csv_next(&g->rd, g->f, v)) == 1)
        if (isfinite(v[COL_X]) && isfinite(v[COL_T])) return 1;
    return got;
}

int rows_next(MarkerRows *r)
{
    struct RowSource *g = r->src;
    r->prev = r->row;
    r->t_prev = r->t;
    if (!g->f) {
        if (++g->k >= g->nt) return 0;
        r->t = g->gt[g->k];
        r->row = g->gdy + (size_t)g->k * (size_t)r->nx;
        return 1;
    }
    if (!g->have_next && (g->ended || stream_read(g, g->next) != 1)) {
        g->ended = 1;
        return 0;
    }
    double *row = g->buf[r->row == g->buf[0]]; /* not the one prev now points at */
    for (int j = 0; j < r->nx; j++) row[j] = NAN;
    r->t = g->next[COL_T];
    do { /* a (x, t) given twice keeps the later row, as in the grid */
        const int j = sorted_index(r->x, r->nx, g->next[COL_X]);
        if (j >= 0) row[j] = g->next[COL_DY];
        g->have_next = stream_read(g, g->next) == 1;
    } while (g->have_next && g->next[COL_T] == r->t);
    g->ended = !g->have_next;
    r->row = row;
    return 1;
}

MarkerRows *rows_from_csv(const char *path, char *err, size_t errlen)
{
    text_error(err, errlen, "%s", "");
    MarkerRows *r = rows_alloc();
    struct RowSource *g = r->src;
    g->f = fopen(path, "r");
    if (!g->f) {
        text_error(err, errlen, "cannot open '%s': %s", path, strerror(errno));
        rows_free(r);
        return NULL;
    }
    g->rd = (CsvReader){ .path = path, .err = err, .errlen = errlen };
    /* first pass: the markers, and whether the times never decrease */
    double v[N_REQUIRED] = { 0 }, t_last = -INFINITY;
    int cap = 0, got, ordered = 1;
    while ((got = stream_read(g, v)) == 1) {
        distinct_insert(r, &cap, v[COL_X]);
        ordered &= v[COL_T] >= t_last;
        t_last = v[COL_T];
    }
    if (got < 0) {
        rows_free(r);
        return NULL;
    }
    if (ordered) {
        g->buf[0] = dem_malloc(((size_t)r->nx + 1) * sizeof(double));
        g->buf[1] = dem_malloc(((size_t)r->nx + 1) * sizeof(double));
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

double rows_tip(const MarkerRows *r, double s)
{
    for (int j = r->nx - 1; j >= 0; j--)
        if (r->row[j] > s) return r->x[j];
    return NAN;
}

int rows_count(MarkerRows *r)
{
    int n = 0;
    for (rows_rewind(r); rows_next(r);) n++;
    return n;
}

double rows_max_dy(MarkerRows *r)
{
    double mx = -INFINITY;
    for (rows_rewind(r); rows_next(r);)
        for (int j = 0; j < r->nx; j++)
            if (r->row[j] > mx) mx = r->row[j];
    return mx;
}
