/* validate.c -- owns `pst validate FIELD.csv`: the table's predictions for a
 * set of field PSTs against what the field saw (params/advise/README.md,
 * "pst validate").
 *
 * FIELD.csv: '#' comments and blank lines skipped, a header, one row per
 * test; columns by name, in any order, others ignored:
 *   density_kg_m3      the slab's mean density
 *   slab_thickness_m   slope-normal, to the top of the failure layer
 *   slope_deg
 *   column_length_m    the column cut
 *   cut_length_m       the critical cut length measured (r_c)
 *   wl_thickness_m     the failure layer's thickness (reported: the table's layer is 4 cm)
 *   observed           END, SF or ARR (CAAML's End and Arr too)
 *   slab_fracture_m    SF: where the slab broke, from the cut end (l*); else empty or nan
 *   id                 optional, a name for the row
 * Every row is put to advise_query; a row the table cannot answer (outside
 * it, or a cut length no strength reaches) counts as "no answer", with the
 * reason.  Printed: the confusion matrix (observed rows x predicted
 * columns), the agreement over the answered rows and over all, the trivial
 * baselines ("always END", "always SF", "always ARR" on the same rows, the
 * best of them being the majority class), and the l* errors of the SF rows
 * predicted SF (mean, mean absolute, RMS of predicted - observed).  Written
 * to DIR (--out, default runs/validate/<name>): validation.csv (a row per
 * test), confusion.csv, validation.json, validation.png (plots/validate.gp).
 */
#include "advise/advise_internal.h"

#include "core/error.h"
#include "core/text.h"
#include "io/atomic.h"
#include "io/jsonio.h"
#include "io/outdir.h"
#include "io/plot.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#define V_FIELDS 64
#define N_PRED 4 /* END, SF, ARR, no answer */

enum { F_RHO, F_D, F_PSI, F_L, F_RC, F_WL, F_OBS, F_LSTAR, F_ID, N_F };
static const char *const F_NAME[N_F] = {"density_kg_m3", "slab_thickness_m", "slope_deg", "column_length_m",
                                        "cut_length_m", "wl_thickness_m", "observed", "slab_fracture_m", "id"};

typedef struct {
    char id[64];
    int line;
    AdviseQuestion q;
    double wl_thickness_m, l_obs;
    int observed;               /* OUTCOME_END, _SF, _ARR */
    int predicted;              /* OUTCOME_* or -1: no answer */
    double l_pred, certainty;
    char why[256];              /* no answer: the table's reason */
} Row;

typedef struct {
    int n, cap;
    Row *row;
} Rows;

/* ---- reading FIELD.csv ----------------------------------------------------- */

static int observed_of(const char *s)
{
    if (!strcmp(s, "END") || !strcmp(s, "End")) return OUTCOME_END;
    if (!strcmp(s, "SF")) return OUTCOME_SF;
    if (!strcmp(s, "ARR") || !strcmp(s, "Arr")) return OUTCOME_ARR;
    return -1;
}

static int number(const char *path, int line, int f, const char *s, int blank_nan, double *x, char *err, size_t len)
{
    char *end;
    if (blank_nan && (!*s || !strcmp(s, "nan"))) {
        *x = NAN;
        return 0;
    }
    *x = strtod(s, &end);
    if (end == s || *end || !isfinite(*x)) return cli_fail(err, len, "%s:%d: column %s: '%s' is not a number", path, line, F_NAME[f], s);
    return 0;
}

static int read_row(const char *path, int line, char **field, const int *col, Row *r, char *err, size_t len)
{
    memset(r, 0, sizeof *r);
    r->line = line;
    double *num[] = {&r->q.density_kg_m3, &r->q.thickness_m, &r->q.slope_deg, &r->q.column_length_m,
                     &r->q.cut_length_m, &r->wl_thickness_m};
    for (int f = F_RHO; f <= F_WL; f++)
        if (number(path, line, f, field[col[f]], f == F_WL, num[f], err, len)) return 1;
    r->observed = observed_of(field[col[F_OBS]]);
    if (r->observed < 0)
        return cli_fail(err, len, "%s:%d: column observed: '%s' is not a PST result (allowed END, SF, ARR)", path, line,
                        field[col[F_OBS]]);
    if (number(path, line, F_LSTAR, col[F_LSTAR] >= 0 ? field[col[F_LSTAR]] : "", 1, &r->l_obs, err, len)) return 1;
    if (r->observed == OUTCOME_SF && col[F_LSTAR] >= 0 && !(r->l_obs > 0.0 || isnan(r->l_obs)))
        return cli_fail(err, len, "%s:%d: column slab_fracture_m: %g is not a positive distance", path, line, r->l_obs);
    snprintf(r->id, sizeof r->id, "%s", col[F_ID] >= 0 ? field[col[F_ID]] : "");
    if (!r->id[0]) snprintf(r->id, sizeof r->id, "line %d", line);
    return 0;
}

static int read_header(const char *path, int line, char **field, int n, int *col, char *err, size_t len)
{
    for (int f = 0; f < N_F; f++) col[f] = -1;
    for (int k = 0; k < n; k++)
        for (int f = 0; f < N_F; f++)
            if (!strcmp(field[k], F_NAME[f])) col[f] = k;
    for (int f = F_RHO; f <= F_OBS; f++)
        if (col[f] < 0)
            return cli_fail(err, len, "%s:%d: column %s: missing from the header (required: density_kg_m3, "
                            "slab_thickness_m, slope_deg, column_length_m, cut_length_m, wl_thickness_m, observed; "
                            "optional slab_fracture_m, id)", path, line, F_NAME[f]);
    return 0;
}

static int read_field(const char *path, Rows *rows, char *err, size_t len)
{
    FILE *f = fopen(path, "r");
    if (!f) return cli_fail(err, len, "%s: cannot open: %s", path, strerror(errno));
    char *line = NULL, *field[V_FIELDS];
    size_t cap = 0;
    int col[N_F], have_header = 0, n_head = 0, bad = 0;
    for (int ln = 1; !bad && getline(&line, &cap, f) >= 0; ln++) {
        char *s = text_trim(line);
        if (!*s || *s == '#') continue;
        const int n = adv_split_fields(s, field, V_FIELDS);
        if (n < 0) bad = cli_fail(err, len, "%s:%d: more than %d fields", path, ln, V_FIELDS);
        else if (!have_header) {
            bad = read_header(path, ln, field, n, col, err, len);
            have_header = 1;
            n_head = n;
        } else if (n != n_head) bad = cli_fail(err, len, "%s:%d: %d fields, the header has %d", path, ln, n, n_head);
        else {
            if (rows->n == rows->cap) {
                rows->cap = rows->cap ? 2 * rows->cap : 64;
                rows->row = dem_realloc(rows->row, (size_t)rows->cap * sizeof *rows->row);
            }
            bad = read_row(path, ln, field, col, &rows->row[rows->n++], err, len);
        }
    }
    free(line);
    fclose(f);
    if (!bad && rows->n == 0) bad = cli_fail(err, len, "%s: no field tests (a header and one row per PST)", path);
    return bad;
}

/* ---- predictions and scores ------------------------------------------------ */

typedef struct {
    int matrix[3][N_PRED];      /* [observed END/SF/ARR][predicted END/SF/ARR/none] */
    int n, n_answered, n_correct;
    int n_obs[3], n_obs_answered[3];
    int n_lstar;
    double lstar_mean, lstar_mae, lstar_rms;
} Scores;

/* Index 0..2 of END, SF, ARR; 3 for no answer. */
static int slot(int outcome) { return outcome == OUTCOME_END ? 0 : outcome == OUTCOME_SF ? 1 : outcome == OUTCOME_ARR ? 2 : 3; }
static const char *const SLOT_NAME[N_PRED] = {"END", "SF", "ARR", "no answer"};

static void predict(const AdviseTable *t, Row *r)
{
    Advice a;
    r->predicted = -1;
    r->l_pred = r->certainty = NAN;
    if (advise_query(t, &r->q, &a, r->why, sizeof r->why)) return;
    r->predicted = a.outcome == OUTCOME_NONE ? -1 : a.outcome;
    if (r->predicted < 0) snprintf(r->why, sizeof r->why, "the simulated PSTs around it did not settle");
    r->l_pred = a.l_star_m;
    r->certainty = a.certainty;
}

static void score(const Rows *rows, Scores *s)
{
    memset(s, 0, sizeof *s);
    double se = 0.0, sa = 0.0, s2 = 0.0;
    for (int k = 0; k < rows->n; k++) {
        const Row *r = &rows->row[k];
        const int o = slot(r->observed), p = slot(r->predicted);
        s->matrix[o][p]++;
        s->n++;
        s->n_obs[o]++;
        if (p == 3) continue;
        s->n_answered++;
        s->n_obs_answered[o]++;
        s->n_correct += o == p;
        if (o == 1 && p == 1 && isfinite(r->l_obs) && isfinite(r->l_pred)) {
            const double e = r->l_pred - r->l_obs;
            se += e;
            sa += fabs(e);
            s2 += e * e;
            s->n_lstar++;
        }
    }
    s->lstar_mean = s->n_lstar ? se / s->n_lstar : NAN;
    s->lstar_mae = s->n_lstar ? sa / s->n_lstar : NAN;
    s->lstar_rms = s->n_lstar ? sqrt(s2 / s->n_lstar) : NAN;
}

static double ratio(int a, int b) { return b > 0 ? (double)a / b : NAN; }

/* ---- output ---------------------------------------------------------------- */

static void print_text(FILE *f, const char *path, const Rows *rows, const Scores *s)
{
    fprintf(f, "pst validate: %s, %d field PSTs, %d answered by the table\n\n", path, s->n, s->n_answered);
    fprintf(f, "  observed \\ predicted   END    SF   ARR  no answer\n");
    for (int o = 0; o < 3; o++)
        fprintf(f, "  %-20s %4d  %4d  %4d  %9d\n", SLOT_NAME[o], s->matrix[o][0], s->matrix[o][1], s->matrix[o][2],
                s->matrix[o][3]);
    fprintf(f, "\n  agreement: %d of %d answered (%.0f %%), %d of all %d (%.0f %%)\n", s->n_correct, s->n_answered,
            100 * ratio(s->n_correct, s->n_answered), s->n_correct, s->n, 100 * ratio(s->n_correct, s->n));
    fprintf(f, "  trivial baselines on the answered rows (and on all):\n");
    for (int o = 0; o < 3; o++)
        fprintf(f, "    always %-3s  %5.0f %%  (%5.0f %%)\n", SLOT_NAME[o], 100 * ratio(s->n_obs_answered[o], s->n_answered),
                100 * ratio(s->n_obs[o], s->n));
    if (s->n_lstar)
        fprintf(f, "  l* of the %d SF tests predicted SF: predicted - observed mean %+.2f m, mean |error| %.2f m, RMS %.2f m\n",
                s->n_lstar, s->lstar_mean, s->lstar_mae, s->lstar_rms);
    else fprintf(f, "  l*: no SF test with an observed slab fracture distance was predicted SF\n");
    for (int k = 0; k < rows->n; k++)
        if (rows->row[k].predicted < 0) fprintf(f, "  no answer for %s: %s\n", rows->row[k].id, rows->row[k].why);
}

static json_t *scores_json(const Scores *s)
{
    json_t *o = jo_object(), *m = jo_object(), *base = jo_object();
    for (int r = 0; r < 3; r++) {
        json_t *row = jo_object();
        for (int c = 0; c < N_PRED; c++) jo_int(row, SLOT_NAME[c], s->matrix[r][c]);
        jo_set(m, SLOT_NAME[r], row);
    }
    jo_set(o, "confusion_observed_by_predicted", m);
    jo_int(o, "tests", s->n);
    jo_int(o, "answered", s->n_answered);
    jo_int(o, "agreeing", s->n_correct);
    jo_num(o, "agreement_answered", ratio(s->n_correct, s->n_answered));
    jo_num(o, "agreement_all", ratio(s->n_correct, s->n));
    for (int r = 0; r < 3; r++) {
        char key[32];
        snprintf(key, sizeof key, "always_%s", SLOT_NAME[r]);
        jo_num(base, key, ratio(s->n_obs_answered[r], s->n_answered));
    }
    jo_set(o, "baselines_answered", base);
    jo_int(o, "lstar_tests", s->n_lstar);
    jo_num(o, "lstar_error_mean_m", s->lstar_mean);
    jo_num(o, "lstar_error_abs_mean_m", s->lstar_mae);
    jo_num(o, "lstar_error_rms_m", s->lstar_rms);
    return o;
}

static int write_files(const char *dir, const Rows *rows, const Scores *s, json_t *summary)
{
    AtomicFile af;
    FILE *f = atomic_open(&af, dir, "validation.csv");
    fprintf(f, "id,line,density_kg_m3,slab_thickness_m,slope_deg,column_length_m,cut_length_m,wl_thickness_m,observed,"
               "predicted,certainty,slab_fracture_m,predicted_l_star_m,why\n");
    for (int k = 0; k < rows->n; k++) {
        const Row *r = &rows->row[k];
        char why[256];
        snprintf(why, sizeof why, "%s", r->why);
        for (char *c = why; *c; c++) if (*c == ',') *c = ' ';
        fprintf(f, "%s,%d,%g,%g,%g,%g,%g,%g,%s,%s,%.3g,%g,%g,%s\n", r->id, r->line, r->q.density_kg_m3, r->q.thickness_m,
                r->q.slope_deg, r->q.column_length_m, r->q.cut_length_m, r->wl_thickness_m, outcome_name(r->observed),
                r->predicted < 0 ? "none" : outcome_name(r->predicted), r->certainty, r->l_obs, r->l_pred, why);
    }
    int bad = atomic_commit(&af);
    f = atomic_open(&af, dir, "confusion.csv");
    fprintf(f, "observed,predicted,count\n");
    for (int o = 0; o < 3; o++)
        for (int p = 0; p < N_PRED; p++) fprintf(f, "%s,%s,%d\n", SLOT_NAME[o], p == 3 ? "none" : SLOT_NAME[p], s->matrix[o][p]);
    bad |= atomic_commit(&af);
    f = atomic_open(&af, dir, "validation.json");
    jo_print(f, summary);
    bad |= atomic_commit(&af);
    return bad;
}

/* ---- the command ----------------------------------------------------------- */

enum { V_TABLE = 256, V_OUT, V_JSON };

int validate_main(int argc, char **argv)
{
    static const struct option opts[] = {{"table", required_argument, NULL, V_TABLE}, {"out", required_argument, NULL, V_OUT},
                                         {"json", no_argument, NULL, V_JSON}, {NULL, 0, NULL, 0}};
    char err[2048], dir[4096];
    const char *field = NULL, *table = NULL, *out = NULL;
    int json = 0;
    CliParser cp;
    cli_begin(&cp, argc, argv, 2, opts, "pst validate --help");
    for (int id; (id = cli_next(&cp, err, sizeof err)) != CLI_END;) {
        if (id == CLI_ERROR) return fprintf(stderr, "pst: error: %s\n", err), DEM_EXIT_BADINPUT;
        if (id == CLI_HELP)
            return printf("usage: pst validate FIELD.csv [--table FILE] [--out DIR] [--json]\n"
                          "The table's predictions against field PSTs: confusion matrix, agreement beside the trivial\n"
                          "baselines, l* errors, validation.png in DIR (params/advise/README.md).\n"), DEM_EXIT_OK;
        if (id == V_TABLE) table = cp.arg;
        else if (id == V_OUT) out = cp.arg;
        else if (id == V_JSON) json = 1;
        else if (id == CLI_POSITIONAL && !field) field = cp.arg;
        else return fprintf(stderr, "pst: error: unexpected '%s' (pst validate FIELD.csv [--table FILE] [--out DIR] [--json])\n",
                            cp.arg ? cp.arg : cp.name), DEM_EXIT_BADINPUT;
    }
    if (!field) return fprintf(stderr, "pst: error: pst validate needs a table of field PSTs (FIELD.csv)\n"), DEM_EXIT_BADINPUT;
    Rows rows = {0, 0, NULL};
    AdviseTable t;
    if (read_field(field, &rows, err, sizeof err) || advise_read_default_table(table, &t, err, sizeof err)) {
        free(rows.row);
        return fprintf(stderr, "pst: error: %s\n", err), DEM_EXIT_BADINPUT;
    }
    for (int k = 0; k < rows.n; k++) predict(&t, &rows.row[k]);
    Scores s;
    score(&rows, &s);
    const char *base = strrchr(field, '/');
    base = base ? base + 1 : field;
    if (out) snprintf(dir, sizeof dir, "%s", out);
    else snprintf(dir, sizeof dir, "runs/validate/%.*s", (int)strcspn(base, "."), base);
    if (outdir_check(dir, OUTDIR_VALIDATION, err, sizeof err)) {
        free(rows.row);
        advise_table_free(&t);
        return fprintf(stderr, "pst: error: %s\n", err), DEM_EXIT_BADINPUT;
    }
    json_t *summary = scores_json(&s);
    jo_str(summary, "field_file", field);
    jo_str(summary, "table", t.path);
    int status = make_dirs(dir) != 0 || write_files(dir, &rows, &s, summary) ? DEM_EXIT_RUNTIME : DEM_EXIT_OK;
    if (status) fprintf(stderr, "pst: error: cannot write the results to '%s'\n", dir);
    if (!status) plot_run(dir, "", "validate.gp");
    if (json) jo_print(stdout, summary);
    else if (!status) {
        print_text(stdout, field, &rows, &s);
        printf("  -> %s/validation.csv, confusion.csv, validation.json, validation.png\n", dir);
    }
    json_decref(summary);
    advise_table_free(&t);
    free(rows.row);
    return status;
}
