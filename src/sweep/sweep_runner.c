/* sweep_runner.c -- owns the runner's state that the pool, the scan of what
 * is on disk (sweep_results.c) and the emitters share: which calibration a
 * run uses and where its files are, the calibration's answer read back, and
 * how a failed run or a refused document is recorded.  Below the pool and
 * the results, so that neither calls back into the other. */
#include "sweep/sweep_internal.h"

#include "core/error.h"
#include "io/jsonio.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

Calibration *sw_calibration_of(const Runner *R, int r) { return R->cal_of[r] >= 0 ? &R->cal[R->cal_of[r]] : NULL; }

void sw_calibration_path(const Runner *R, const Calibration *c, const char *ext, char *out, size_t n)
{
    char name[64];
    sw_key_text(c->key, name, sizeof name);
    snprintf(name + strlen(name), sizeof name - strlen(name), "%s", ext);
    sw_path_join(out, n, R->cal_dir, name);
}

/* One calibration per distinct list (minus calibrate_ignore); runs of a
 * sweep without calibrate_critical_length have none. */
int sw_plan_calibrations(Runner *R, char *err, size_t errlen)
{
    Msg m = sw_msg_begin(err, errlen);
    const Sweep *s = R->s;
    R->cal = dem_calloc((size_t)R->plan->n + 1, sizeof *R->cal);
    R->cal_of = dem_malloc(((size_t)R->plan->n + 1) * sizeof *R->cal_of);
    uint64_t prefix = 0;
    const int calibrating = isfinite(s->calibrate_critical_length);
    if (calibrating && sw_key_prefix(SW_CALIBRATION_KEY_TAG, s, R->base, R->calibrator, &prefix, &m)) return 1;
    for (int r = 0; r < R->plan->n; r++) {
        R->cal_of[r] = -1;
        if (!calibrating) continue;
        Command c;
        sw_calibration_command(&c, R->calibrator, R->base, s, &R->plan->run[r]);
        const uint64_t key = sw_command_key(prefix, &c, 4); /* from --target on */
        int k = 0;
        while (k < R->n_cal && R->cal[k].key != key) k++;
        if (k == R->n_cal) R->cal[R->n_cal++] = (Calibration){ .key = key, .run = r, .state = RS_PENDING };
        R->cal[k].n_runs++;
        R->cal_of[r] = k;
    }
    return 0;
}

int sw_read_calibration(const char *path, char *value, size_t n, char *err, size_t len)
{
    if (access(path, F_OK) != 0) return SW_CAL_MISSING;
    json_t *doc = ji_load(path, err, len);
    double x = NAN;
    int bad = !doc || ji_number(doc, "compressive_strength_pa", 0, &x, path, err, len);
    if (!bad && !(json_is_object(doc) && isfinite(x) && x > 0.0)) {
        snprintf(err, len, "%s: compressive_strength_pa: expected a positive number (Pa) in a JSON object", path);
        bad = 1;
    }
    json_decref(doc);
    if (bad) return SW_CAL_BAD;
    snprintf(value, n, "%.8g", x);
    return SW_CAL_OK;
}

/* A calibration file that is there but not one (edited, truncated): refused,
 * its runs fail, and the sweep exits 2. */
void sw_bad_document(Runner *R, const char *msg)
{
    fprintf(stderr, "pst: error: %s (delete it to recompute)\n", msg);
    R->bad_input = 1;
}

/* results.csv's text: no commas, quotes or line breaks. */
void sw_csv_clean(char *text)
{
    for (char *c = text; *c; c++)
        if (*c == ',' || *c == '\n' || *c == '\r' || *c == '"') *c = ' ';
}

__attribute__((format(printf, 3, 4)))
void sw_run_failed(Runner *R, int r, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(R->message[r], MESSAGE_LEN, fmt, ap);
    va_end(ap);
    sw_csv_clean(R->message[r]);
    R->state[r] = RS_FAILED;
    R->n_failed++;
    R->n_done++;
}
