/* sweep_results.c -- owns what a sweep reports: the quantities read from each
 * run's summary.json, results.csv (one row per run, with its status) and
 * plan.txt (every key and command). */
#include "sweep/sweep_internal.h"

#include "core/error.h"
#include "core/text.h"
#include "io/atomic.h"
#include "io/jsonio.h"
#include "run/record.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *const STATUS_NAME[] = { "missing", "skipped", "missing", "ok", "failed", "missing" };

/* ---- summary.json --------------------------------------------------------- */

/* Quantity q of a run record as results.csv text: a number with %.8g,
 * "inf" / "-inf", "nan" for null or a missing member, the outcome as
 * written (record_read_summary checked it is one of outcome.h's). */
static int quantity_text(const json_t *doc, OutputId q, char *out, size_t n, const char *path, char *err, size_t len)
{
    if (OUTPUTS[q].type == OT_OUTCOME) {
        if (out_string(doc, q, out, n, path, err, len)) return 1;
        if (!out[0]) snprintf(out, n, "nan");
        return 0;
    }
    double x;
    if (out_number(doc, q, &x, path, err, len)) return 1;
    if (isfinite(x)) snprintf(out, n, "%.8g", x);
    else snprintf(out, n, isinf(x) ? (x > 0 ? "inf" : "-inf") : "nan");
    return 0;
}

/* The quantities of run r into v[q] ("nan" where not known); nonzero with a
 * message when a done run's summary.json is not a run record or a quantity
 * has the wrong type.  A failed run's record is used when it is sound. */
static int run_quantities(const Runner *R, int r, char v[][64], char *err, size_t len)
{
    for (size_t q = 0; q < SW_N_QUANTITIES; q++) snprintf(v[q], 64, "nan");
    const int st = R->state[r];
    if (st != RS_OK && st != RS_SKIPPED && st != RS_FAILED) return 0;
    char run_dir[PATHLEN + 128], path[PATHLEN + 160];
    sw_path_join(run_dir, sizeof run_dir, R->out, R->plan->run[r].id);
    sw_path_join(path, sizeof path, run_dir, "summary.json");
    if (st == RS_FAILED && !sw_file_exists(path)) return 0;
    json_t *doc = record_read_summary(path, err, len);
    int bad = !doc;
    for (size_t q = 0; !bad && q < SW_N_QUANTITIES; q++) bad = quantity_text(doc, SW_QUANTITIES[q], v[q], 64, path, err, len);
    json_decref(doc);
    if (bad && st == RS_FAILED) {
        for (size_t q = 0; q < SW_N_QUANTITIES; q++) snprintf(v[q], 64, "nan");
        return 0;
    }
    return bad;
}

/* ---- results.csv and plan.txt --------------------------------------------- */

/* The weak layer's strength the run used (Pa): its calibration's value, the
 * last in its list, or the base scene's; nan when its calibration failed. */
void sw_used_wl_strength(const Runner *R, int r, char *out, size_t n)
{
    const Calibration *c = sw_calibration_of(R, r);
    const char *v = sw_run_value(R->s, &R->plan->run[r], WL_STRENGTH);
    if (c) snprintf(out, n, "%s", c->state == RS_OK || c->state == RS_SKIPPED ? c->value : "nan");
    else if (v) snprintf(out, n, "%s", v);
    else format_exact(out, n, R->scene->weak_layer_compressive_strength);
}

int sw_csv_write(const Runner *R)
{
    const Sweep *s = R->s;
    const SweepPlan *plan = R->plan;
    AtomicFile af;
    char err[1024], (*v)[64] = dem_malloc(SW_N_QUANTITIES * sizeof *v);
    FILE *f = atomic_open(&af, R->out, "results.csv");
    fprintf(f, "id");
    for (int a = 0; a < s->n_axes; a++) fprintf(f, ",%s", s->axis[a].key);
    if (plan->n > 0)
        for (int d = 0; d < plan->run[0].n_derived; d++) fprintf(f, ",%s", plan->run[0].derived_key[d]);
    for (size_t q = 0; q < SW_N_QUANTITIES; q++) fprintf(f, ",%s", sw_quantity_name(q));
    fprintf(f, ",status,wl_compressive_strength_pa,message\n");
    int bad = 0;
    for (int r = 0; r < plan->n && !bad; r++) {
        const SweepRun *run = &plan->run[r];
        char wl[64];
        bad = run_quantities(R, r, v, err, sizeof err);
        fprintf(f, "%s", run->id);
        for (int a = 0; a < s->n_axes; a++) fprintf(f, ",%s", run->varied[a]);
        for (int d = 0; d < run->n_derived; d++) fprintf(f, ",%s", run->derived[d]);
        for (size_t q = 0; q < SW_N_QUANTITIES; q++) fprintf(f, ",%s", v[q]);
        sw_used_wl_strength(R, r, wl, sizeof wl);
        fprintf(f, ",%s,%s,%s\n", STATUS_NAME[R->state[r]], wl, R->message[r]);
    }
    free(v);
    if (bad) { /* never a results.csv that misreads a record */
        atomic_abort(&af);
        fprintf(stderr, "pst: error: %s (delete the run's directory to rerun it)\n", err);
        return DEM_EXIT_BADINPUT;
    }
    return atomic_commit(&af) ? DEM_EXIT_RUNTIME : DEM_EXIT_OK;
}

int sw_plan_write(const Runner *R, int quick)
{
    const Sweep *s = R->s;
    AtomicFile af;
    FILE *f = atomic_open(&af, R->out, "plan.txt");
    fprintf(f, "# sweep %s (%s)\n# file: %s\n# title: %s\n# figure: %s\n# measure: %s\n# base: %s\n",
            s->name, quick ? "quick" : "full", s->path, s->title, s->figure, s->measure, s->base);
    if (R->n_cal > 0)
        fprintf(f, "# calibrate_critical_length = %g m (tolerance %g, %d ignored keys): %d calibrations in %s\n"
                "# calibration-key command\n", s->calibrate_critical_length, s->calibrate_tolerance,
                s->n_cal_ignore, R->n_cal, R->cal_dir);
    Command c;
    char key[32], pending[96];
    for (int k = 0; k < R->n_cal; k++) {
        sw_key_text(R->cal[k].key, key, sizeof key);
        sw_calibration_command(&c, R->calibrator, R->base, s, &R->plan->run[R->cal[k].run]);
        fprintf(f, "# %s ", key);
        sw_command_print(f, &c);
        fprintf(f, "\n");
    }
    fprintf(f, "# id key command\n");
    for (int r = 0; r < R->plan->n; r++) {
        const SweepRun *run = &R->plan->run[r];
        const Calibration *cal = sw_calibration_of(R, r);
        char run_dir[PATHLEN + 128];
        sw_path_join(run_dir, sizeof run_dir, R->out, run->id);
        sw_run_command(&c, R->pst, R->base, run_dir, run);
        const int waiting = cal && !sw_run_value(s, run, WL_STRENGTH); /* strength not appended yet */
        if (waiting) {
            sw_key_text(cal->key, key, sizeof key);
            snprintf(pending, sizeof pending, "%s=<calibration %s>", WL_STRENGTH, key);
            sw_command_set(&c, pending);
        }
        sw_key_text(run->key, key, sizeof key);
        fprintf(f, "%s %s ", run->id, waiting ? "pending" : key);
        sw_command_print(f, &c);
        fprintf(f, "\n");
    }
    return atomic_commit(&af) ? DEM_EXIT_RUNTIME : 0;
}

/* ---- gathering ------------------------------------------------------------ */

/* A calibration's state from its files: done (value read), failed (marker) or not run. */
static void scan_calibration(Runner *R, Calibration *c)
{
    char path[PATHLEN + 64];
    sw_calibration_path(R, c, ".json", path, sizeof path);
    const int got = sw_read_calibration(path, c->value, sizeof c->value, c->message, sizeof c->message);
    if (got == SW_CAL_OK) {
        c->state = RS_SKIPPED;
        return;
    }
    if (got == SW_CAL_BAD) {
        sw_bad_document(R, c->message);
        c->state = RS_FAILED;
        return;
    }
    sw_calibration_path(R, c, ".failed", path, sizeof path);
    c->state = sw_read_marker(path, c->message, sizeof c->message) == 0 ? RS_FAILED : RS_NOTRUN;
}

static void scan_run(Runner *R, int r)
{
    SweepRun *run = &R->plan->run[r];
    const Calibration *c = sw_calibration_of(R, r);
    char key[32], run_dir[PATHLEN + 128], path[PATHLEN + 160];
    if (c && c->state == RS_FAILED) {
        sw_key_text(c->key, key, sizeof key);
        sw_run_failed(R, r, "calibration %s failed: %s", key, c->message);
        return;
    }
    R->state[r] = RS_NOTRUN;
    if (c && c->state != RS_SKIPPED) return; /* its key needs the calibrated strength */
    if (c) {
        sw_add_arg(run, WL_STRENGTH, c->value);
        run->key = sw_run_key(R->run_prefix, run);
    }
    sw_path_join(run_dir, sizeof run_dir, R->out, run->id);
    sw_path_join(path, sizeof path, run_dir, SW_FAILED_FILE);
    if (sw_up_to_date(run_dir, run->key)) R->state[r] = RS_SKIPPED;
    else if (sw_read_marker(path, R->message[r], MESSAGE_LEN) == 0) R->state[r] = RS_FAILED;
}

void sw_scan(Runner *R)
{
    for (int k = 0; k < R->n_cal; k++) scan_calibration(R, &R->cal[k]);
    for (int r = 0; r < R->plan->n; r++) scan_run(R, r);
}

/* "id id ..." of the runs in state st, at most n characters. */
static void ids_in_state(const Runner *R, int st, char *out, size_t n)
{
    Msg m = sw_msg_begin(out, n);
    for (int r = 0; r < R->plan->n; r++)
        if (R->state[r] == st) sw_msg_add(&m, "%s%s", m.len ? " " : "", R->plan->run[r].id);
}

int sw_gather(Runner *R)
{
    sw_scan(R);
    int n[RS_NOTRUN + 1] = { 0 };
    for (int r = 0; r < R->plan->n; r++) {
        if (R->state[r] == RS_SKIPPED) R->state[r] = RS_OK; /* done, wherever it ran */
        n[R->state[r]]++;
    }
    const int bad = sw_csv_write(R);
    if (bad == DEM_EXIT_BADINPUT || R->bad_input) return DEM_EXIT_BADINPUT;
    if (bad) return DEM_EXIT_RUNTIME;
    char ids[2048];
    fprintf(stderr, "sweep %s: gathered %d runs: %d done, %d failed, %d missing -> %s/results.csv\n", R->s->name,
            R->plan->n, n[RS_OK], n[RS_FAILED], n[RS_NOTRUN], R->out);
    if (n[RS_FAILED]) {
        ids_in_state(R, RS_FAILED, ids, sizeof ids);
        fprintf(stderr, "  failed: %s\n", ids);
    }
    if (n[RS_NOTRUN]) {
        ids_in_state(R, RS_NOTRUN, ids, sizeof ids);
        fprintf(stderr, "  missing: %s\n", ids);
    }
    return n[RS_OK] == R->plan->n ? DEM_EXIT_OK : DEM_EXIT_FAILED;
}
