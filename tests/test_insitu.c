/* test_insitu.c -- the in-situ analyses (analysis/insitu.c) end to end, through bin/pst.
 *
 * Runs bin/pst (found under $SNOWDEM_ROOT, default ".") as a child process in
 * a mkdtemp directory, on the default scene shortened to a 0.9 m column and
 * 0.35 s (the default weak layer propagates almost at once), and checks:
 *   - summary.json's "analysis" object has every documented member
 *     (critical_length_m, crack_speed_mps, crack_speed_by_threshold,
 *     crack_speed_wl_front_mps, outcome, propagation_distance_m,
 *     sigma_xx_max_pa, sigma_xx_max_x_m, collapse_height_m, beam_theory with
 *     l0_m / sigma_xx_max_pa / propagation_distance_m, elastic_wave_speed_mps),
 *     with the values this run's inputs decide: the elastic wave speed
 *     sqrt(E / rho) = 176.64 m/s, beam theory's l* = sqrt(sigma_t D / (3 rho
 *     g)) = 0.52138 m, its l_0 from Eq. 8 with the run's own h_c and
 *     sigma_xx there from Eq. 7, a_c in [0, L]; stress_0.200.csv exists with
 *     header x_m,y_m,sxx_pa and data rows; the stable bound 3.53e-5 s; the
 *     saw pulled out at the onset (saw.withdrawn, tip >= a_c).  (The default
 *     scene's own numbers are test_default.c's);
 *   - the field twin: `pst speed OUT/markers.csv --json` gives exactly the
 *     summary's crack_speed_mps and the same per-threshold speeds (same
 *     printed numbers, equal as doubles);
 *   - `pst speed` errors: a missing file and a file without the dy_m column
 *     exit with status 2 naming the file / the column;
 *   - `pst critical-length` on the same scene: the stopped-saw a_c is a
 *     static property (the saw stopped 1.5 cm short of it leaves the layer
 *     standing, 1.5 cm beyond it lets the crack run through the column), and
 *     the in-run a_c of the moving saw is larger;
 *   - an elastic slab on an unbreakable weak layer does not propagate:
 *     critical_length_m is null and the outcome is "NONE" (no result); with
 *     run.stop_at_outcome the run ends 0.2 s after the saw stopped;
 *   - the default scene with a weaker slab (sigma_t = 6 kPa) breaks at 0.9 m
 *     as the crack starts, the front stopping there: outcome SF with l* the
 *     crack's x (the rule itself, with constructed times, is
 *     test_summary.c's); the same run with run.stop_at_outcome ends
 *     analysis.arrest_wait after that crack opened (to one analysis
 *     interval), with the same outcome, l* and a_c.
 * JSON is read with a tiny scanner below (member lookup at one object's top
 * level, then strtod, keeping the printed digits) and, for dotted paths,
 * with jsontest.h (jansson).  Every child runs with --threads 1:
 * at 686 grains one thread is as fast as two, and a 2-thread team on a
 * machine whose cores are busy with other jobs spends a scheduler quantum at
 * each barrier (measured: 1.9 s -> 125 s for the short run).  About 12 s in
 * all on an idle 2-core machine.
 */
#include "testutil.h"

#include "analysis/marker_metrics.h"
#include "jsontest.h"

#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#define PATH_LEN 4096
#include "fsutil.h"
#include "child.h"
#define CHILD_TIMEOUT_S 300.0 /* generous: the machine may be shared */

static char g_pst[PATH_LEN];       /* the binary under test */
static char g_root[PATH_LEN - 64]; /* repository root */
static char g_scene[PATH_LEN];     /* params/pst_default.ini */
static char *g_dir;                /* mkdtemp directory of this test binary */

/* The short scene of every run here. */
#define COLUMN_LENGTH 0.9
#define FORM_PITCH 0.06 /* m: the default forms' pitch (summary.json geometry.weak_layer_form_pitch_m) */
#define SHORT_SETS                                                                            \
    "--set", "geometry.column_length=0.9", "--set", "run.t_end=0.35", "--set", "output.plots=off", \
        "--set", "run.dt_factor=0.5", /* these are checks of the plumbing, not of accuracy */ \
        "--set", "output.vtk_times=", "--set", "output.snapshot_times=0.2"

/* ---- running bin/pst --------------------------------------------------------- */

/* bin/pst args... (child.h's run_child): killed (and the test failed) after
 * CHILD_TIMEOUT_S. */
static Result run_pst(const char *const *args)
{
    char what[64];
    snprintf(what, sizeof what, "bin/pst %s", args[0]);
    return run_child(g_pst, args, g_dir, CHILD_TIMEOUT_S, what);
}

/* `pst run` of the scene into g_dir/name with the --set arguments sets
 * (NULL-terminated), one thread, quiet; fails unless it exited 0.  Returns
 * its summary.json text (malloc'd). */
static char *run_summary(const char *name, const char *const *sets)
{
    char out[PATH_LEN + 32], path[2 * PATH_LEN];
    snprintf(out, sizeof out, "%s/%s", g_dir, name);
    const char *argv[64] = {"run", g_scene, "--out", out, "--threads", "1", "--quiet"};
    int n = 7;
    for (int k = 0; sets[k]; k++) {
        assert_true(n < 63);
        argv[n++] = sets[k];
    }
    argv[n] = NULL;
    Result r = run_pst(argv);
    if (r.status != 0) print_error("pst run (%s): status %d, stderr: %s\n", name, r.status, r.err);
    assert_int_equal(r.status, 0);
    print_message("%s run: %.1f s wall\n", name, r.wall_s);
    result_free(&r);
    snprintf(path, sizeof path, "%s/summary.json", out);
    char *json = slurp_file(path);
    if (!json) print_error("cannot read %s\n", path);
    assert_non_null(json);
    return json;
}

/* ---- minimal JSON scanning --------------------------------------------------- */

static const char *skip_ws(const char *p)
{
    while (*p == ' ' || *p == '\t' || *p == '\n' || *p == '\r') p++;
    return p;
}

/* End of the string starting at p ('"'): the character after its closing quote. */
static const char *skip_string(const char *p)
{
    for (p++; *p && *p != '"'; p++)
        if (*p == '\\' && p[1]) p++;
    return *p ? p + 1 : p;
}

/* The character after the JSON value starting at p. */
static const char *skip_value(const char *p)
{
    p = skip_ws(p);
    if (*p == '"') return skip_string(p);
    if (*p == '{' || *p == '[') {
        int depth = 0;
        for (; *p; p++) {
            if (*p == '"') { p = skip_string(p) - 1; continue; }
            if (*p == '{' || *p == '[') depth++;
            else if (*p == '}' || *p == ']') {
                if (--depth == 0) return p + 1;
            }
        }
        return p;
    }
    while (*p && *p != ',' && *p != '}' && *p != ']' && *p != ' ' && *p != '\n') p++;
    return p;
}

/* The value of member `key` at the top level of the object at obj ('{'), or NULL. */
static const char *json_member(const char *obj, const char *key)
{
    const char *p = skip_ws(obj);
    if (*p != '{') return NULL;
    const size_t n = strlen(key);
    p++;
    for (;;) {
        p = skip_ws(p);
        if (*p != '"') return NULL; /* '}' (end) or malformed */
        const char *name = p + 1, *end = skip_string(p);
        p = skip_ws(end);
        if (*p != ':') return NULL;
        const char *value = skip_ws(p + 1);
        if ((size_t)(end - 1 - name) == n && !strncmp(name, key, n)) return value;
        p = skip_ws(skip_value(value));
        if (*p != ',') return NULL;
        p++;
    }
}

/* Fails the test unless obj has member key; returns its value. */
static const char *need_member(const char *obj, const char *key)
{
    const char *v = json_member(obj, key);
    if (!v) print_error("no member \"%s\" in\n%.2000s\n", key, obj);
    assert_non_null(v);
    return v;
}

/* A number value: returns 1 and *v (with its text in tok, if given), 0 for null, fails otherwise. */
static int json_number(const char *value, double *v, char *tok, size_t toklen)
{
    if (!strncmp(value, "null", 4)) {
        *v = NAN;
        if (tok) snprintf(tok, toklen, "null");
        return 0;
    }
    char *end;
    *v = strtod(value, &end);
    if (end == value) print_error("not a JSON number: %.60s\n", value);
    assert_true(end != value);
    if (tok) snprintf(tok, toklen, "%.*s", (int)(end - value), value);
    return 1;
}

/* Number member key of obj (must be present and a number, not null). */
static double need_number(const char *obj, const char *key)
{
    double v;
    if (!json_number(need_member(obj, key), &v, NULL, 0)) print_error("\"%s\" is null\n", key);
    assert_true(isfinite(v));
    return v;
}

/* crack_speed_by_threshold as lists of threshold and speed texts. */
#define MAX_THR 64
typedef struct {
    int n;
    char thr[MAX_THR][48], speed[MAX_THR][48];
    double thr_v[MAX_THR], speed_v[MAX_THR];
} ThresholdList;

static void read_thresholds(const char *obj, ThresholdList *l)
{
    const char *p = need_member(obj, "crack_speed_by_threshold");
    assert_int_equal(*p, '[');
    l->n = 0;
    p = skip_ws(p + 1);
    while (*p == '{') {
        assert_true(l->n < MAX_THR);
        assert_int_equal(json_number(need_member(p, "threshold_m"), &l->thr_v[l->n], l->thr[l->n], 48), 1);
        json_number(need_member(p, "speed_mps"), &l->speed_v[l->n], l->speed[l->n], 48);
        l->n++;
        p = skip_ws(skip_value(p));
        if (*p == ',') p = skip_ws(p + 1);
    }
    assert_int_equal(*p, ']');
}

/* ---- the short run, shared by the tests -------------------------------------- */

static char g_out[PATH_LEN + 16]; /* its output directory */
static int g_short_status = -1;   /* -1: not run yet */

/* Runs the short PST once; fails unless it exited 0. */
static void short_run(void)
{
    if (g_short_status < 0) {
        snprintf(g_out, sizeof g_out, "%s/short", g_dir);
        Result r = run_pst(ARGS("run", g_scene, "--out", g_out, "--threads", "1", "--quiet", SHORT_SETS));
        g_short_status = r.status;
        if (r.status != 0) print_error("pst run: status %d, stderr: %s\n", r.status, r.err);
        else print_message("short run: %.1f s wall\n", r.wall_s);
        result_free(&r);
    }
    assert_int_equal(g_short_status, 0);
}

/* summary.json of the short run (malloc'd) and its "analysis" object inside it. */
static char *short_summary(const char **analysis)
{
    short_run();
    char path[2 * PATH_LEN];
    snprintf(path, sizeof path, "%s/summary.json", g_out);
    char *json = slurp_file(path);
    if (!json) print_error("cannot read %s\n", path);
    assert_non_null(json);
    *analysis = json_member(json, "analysis");
    if (!*analysis) print_error("summary.json has no \"analysis\" member:\n%s\n", json);
    assert_non_null(*analysis);
    assert_int_equal(**analysis, '{');
    return json;
}

/* ---- tests ------------------------------------------------------------------- */

static void test_summary_analysis(void **state)
{
    (void)state;
    const char *a;
    char *json = short_summary(&a);
    static const char *const keys[] = { "critical_length_m",  "crack_speed_mps",  "crack_speed_by_threshold",
                                        "crack_speed_wl_front_mps", "outcome", "propagation_distance_m",
                                        "sigma_xx_max_pa", "sigma_xx_max_x_m", "collapse_height_m",
                                        "beam_theory",        "elastic_wave_speed_mps" };
    for (size_t k = 0; k < sizeof keys / sizeof keys[0]; k++) need_member(a, keys[k]);
    const char *beam = need_member(a, "beam_theory");
    assert_int_equal(*beam, '{');
    static const char *const beam_keys[] = { "l0_m", "sigma_xx_max_pa", "propagation_distance_m" };
    for (size_t k = 0; k < sizeof beam_keys / sizeof beam_keys[0]; k++) need_member(beam, beam_keys[k]);

    const double ac = need_number(a, "critical_length_m");
    print_message("a_c (in run) = %.4f m\n", ac);
    if (!(ac >= 0.0 && ac <= COLUMN_LENGTH)) print_error("critical_length_m = %g outside [0, %g]\n", ac, COLUMN_LENGTH);
    assert_true(ac >= 0.0 && ac <= COLUMN_LENGTH);

    /* saw.stop_at_onset (default): the blade was pulled out once the crack ran,
     * at most one analysis sample after the tip passed a_c */
    assert_true(json_true_at(json, "saw.withdrawn"));
    const double tip = json_get_number(json, "saw.tip_m"), onset = need_number(a, "onset_time_s");
    print_message("saw pulled out at %.4f m (a_c %.4f m, onset %.4f s)\n", tip, ac, onset);
    assert_true(tip >= ac && tip < 0.5 * COLUMN_LENGTH);

    /* the stable bound of the default scene (docs/MODEL.md section 8): 3.53e-5 s,
     * set by the slab's translation rows, not by the weak layer's bonds */
    const double dt_crit = json_get_number(json, "dt_crit_s");
    print_message("dt_crit %.4e s (translation %.4e s, rotation %.4e s)\n", dt_crit, json_get_number(json, "dt_translation_bound_s"),
                  json_get_number(json, "dt_rotation_bound_s"));
    tu_assert_close(dt_crit, 3.53e-5, 0.002, 0.0);
    assert_true(json_get_number(json, "dt_translation_bound_s") < json_get_number(json, "dt_rotation_bound_s"));

    const char *outcome = need_member(a, "outcome");
    if (strncmp(outcome, "\"SF\"", 4) && strncmp(outcome, "\"END\"", 5)) print_error("outcome: %.20s\n", outcome);
    assert_true(!strncmp(outcome, "\"SF\"", 4) || !strncmp(outcome, "\"END\"", 5));

    /* closed forms at the defaults (rho 250, E 7.8 MPa, D 0.2 m, sigma_t 10 kPa,
     * psi 0); the JSON carries 8 significant digits */
    const double rho = 250.0, E = 7.8e6, D = 0.2, g = G_ACCEL, sig_t = 1e4;
    tu_assert_close(need_number(a, "elastic_wave_speed_mps"), sqrt(E / rho), 1e-7, 0.0);
    tu_assert_close(need_number(beam, "propagation_distance_m"), sqrt(sig_t * D / (3.0 * rho * g)), 1e-7, 0.0);
    const double hc = need_number(a, "collapse_height_m"), l0 = pow(2.0 * E * D * D * hc / (3.0 * rho * g), 0.25);
    tu_assert_close(need_number(beam, "l0_m"), l0, 1e-6, 0.0);
    tu_assert_close(need_number(beam, "sigma_xx_max_pa"), 3.0 * rho * g * l0 * l0 / D, 1e-6, 0.0);
    /* the simulated stress is a number here (the slab bends under the cut) */
    need_number(a, "sigma_xx_max_pa");
    need_number(a, "sigma_xx_max_x_m");
    free(json);

    char path[2 * PATH_LEN];
    snprintf(path, sizeof path, "%s/stress_0.200.csv", g_out);
    char *map = slurp_file(path);
    if (!map) print_error("no stress map %s\n", path);
    assert_non_null(map);
    assert_int_equal(strncmp(map, "x_m,y_m,sxx_pa\n", 15), 0);
    double x, y, sxx;
    assert_int_equal(sscanf(map + 15, "%lf,%lf,%lf", &x, &y, &sxx), 3);
    free(map);
}

/* `pst speed markers.csv` repeats the in-run crack speed exactly. */
static void test_speed_twin(void **state)
{
    (void)state;
    const char *a;
    char *json = short_summary(&a);
    char markers[2 * PATH_LEN];
    snprintf(markers, sizeof markers, "%s/markers.csv", g_out);
    Result r = run_pst(ARGS("speed", markers, "--json"));
    if (r.status != 0) print_error("pst speed: status %d, stderr: %s\n", r.status, r.err);
    assert_int_equal(r.status, 0);

    char tok_run[48], tok_cli[48];
    double v_run, v_cli;
    const int num_run = json_number(need_member(a, "crack_speed_mps"), &v_run, tok_run, sizeof tok_run);
    const int num_cli = json_number(need_member(r.out, "crack_speed_mps"), &v_cli, tok_cli, sizeof tok_cli);
    print_message("crack speed: in run %s m/s, pst speed %s m/s\n", tok_run, tok_cli);
    assert_int_equal(num_run, 1); /* this scene does propagate */
    assert_int_equal(num_cli, 1);
    assert_string_equal(tok_cli, tok_run);
    assert_true(v_cli == v_run);

    static ThresholdList lr, lc;
    read_thresholds(a, &lr);
    read_thresholds(r.out, &lc);
    assert_true(lr.n > 0);
    assert_int_equal(lc.n, lr.n);
    for (int k = 0; k < lr.n; k++) {
        assert_string_equal(lc.thr[k], lr.thr[k]);
        assert_true(lc.thr_v[k] == lr.thr_v[k]);
        assert_string_equal(lc.speed[k], lr.speed[k]);
        assert_true(isnan(lr.speed_v[k]) ? isnan(lc.speed_v[k]) : lc.speed_v[k] == lr.speed_v[k]);
    }
    result_free(&r);
    free(json);
}

static void test_speed_errors(void **state)
{
    (void)state;
    char missing[PATH_LEN + 32];
    snprintf(missing, sizeof missing, "%s/no_such_markers.csv", g_dir);
    Result r = run_pst(ARGS("speed", missing, "--json"));
    if (r.status != 2) print_error("status %d, stderr: %s\n", r.status, r.err);
    assert_int_equal(r.status, 2);
    tu_assert_contains(r.err, "pst: error: ");
    tu_assert_contains(r.err, missing);
    result_free(&r);

    char *nody = tu_write_temp(g_dir, "no_dy.csv", "x_m,t_s,dx_m\n0.03,0,0\n0.03,0.001,0.0001\n");
    r = run_pst(ARGS("speed", nody));
    if (r.status != 2) print_error("status %d, stderr: %s\n", r.status, r.err);
    assert_int_equal(r.status, 2);
    tu_assert_contains(r.err, "pst: error: ");
    tu_assert_contains(r.err, nody);
    tu_assert_contains(r.err, "'dy_m'");
    result_free(&r);
    free(nody);
}

/* The WL front of a run whose saw stops at x = stop (m) ran on by the
 * bisection's own criterion, three onset gaps (0.3 m) beyond the stopped saw
 * or to the far end.  With run.damping a crack started this way may arrest
 * before the far end of the 0.9 m column. */
static int runs_on(double stop, const char *name)
{
    char set[64];
    snprintf(set, sizeof set, "saw.stop_x=%.4f", stop);
    char *json = run_summary(name, ARGS(SHORT_SETS, "--set", set, "--set", "run.t_end=0.6"));
    const double front = json_get_number(json, "analysis.wl_front_max_m");
    print_message("    saw stopped at %.4f m: WL front to %.3f m\n", stop, front);
    free(json);
    return front >= stop + 0.3 || front >= COLUMN_LENGTH - 0.1;
}

/* The stopped-saw critical length (bisection, 1 cm) is a static property at
 * the resolution of a form: the saw stopped a tolerance and a half short of it
 * leaves the layer standing, and one form pitch (6 cm) and a half tolerance
 * beyond it lets the crack run on.  In between, where the blade stops between
 * or past the feet of the next form decides, and propagation is not monotonic
 * in the stop (measured with run.damping = 0.15: bisection 0.077 m; stops at
 * 0.082, 0.092, 0.102, 0.122, 0.152 m: runs, stands, stands, runs, runs).  The
 * in-run a_c of the 2 m/s saw is larger: the saw cuts on while the crack
 * gathers speed (docs/MODEL.md section 13). */
static void test_critical_length(void **state)
{
    (void)state;
    Result r = run_pst(ARGS("critical-length", g_scene, "--threads", "1", SHORT_SETS));
    if (r.status != 0) print_error("pst critical-length: status %d, stderr: %s\n", r.status, r.err);
    assert_int_equal(r.status, 0);
    const double bis = need_number(r.out, "critical_length_bisection_m");
    const double inrun = need_number(r.out, "critical_length_inrun_m");
    print_message("a_c: bisection %.4f m, in run %.4f m (%.1f s wall)\n", bis, inrun, r.wall_s);
    result_free(&r);
    assert_true(bis > 0.0 && bis <= 0.5 * COLUMN_LENGTH);
    assert_true(inrun > bis);
    assert_false(runs_on(bis - 0.015, "short_of_ac"));
    assert_true(runs_on(bis + FORM_PITCH + 0.005, "beyond_ac"));
}

/* Elastic slab on an unbreakable weak layer: no onset, no slab fracture. */
/* A weak layer that collapses in settling (params/hard/weak_collapse.ini:
 * 50 Pa under 490 Pa of slab) lowers the whole slab before the analyses
 * start: the markers still sit on the slab's top row (they were looked up at
 * the nominal height and missed: markers.csv had no rows and the analysis
 * failed), and the run reports the collapse as a_c = 0. */
static void test_collapse_in_settling(void **state)
{
    (void)state;
    char *json = run_summary("collapse", ARGS(SHORT_SETS, "--set", "weak_layer.compressive_strength=50", "--set",
                                              "run.t_end=0.05", "--set", "output.snapshot_times="));
    const char *a = need_member(json, "analysis");
    const double ac = need_number(a, "critical_length_m"), hc = need_number(a, "collapse_height_m");
    print_message("collapse in settling: a_c = %g m, h_c = %g m\n", ac, hc);
    assert_true(ac == 0.0);
    /* markers.csv read here, not by the analysis's code: a row for every
     * marker at every output time, and the slab going down evenly, so that
     * h_c (whatever sample of the tracks it is taken from) is their common
     * final drop, within the markers' spread */
    char path[2 * PATH_LEN];
    snprintf(path, sizeof path, "%s/collapse/markers.csv", g_dir);
    char *text = slurp_file(path);
    assert_non_null(text);
    enum { MAX_MARKERS = 64 };
    double xs[MAX_MARKERS], final[MAX_MARKERS];
    int rows_of[MAX_MARKERS] = { 0 }, n_x = 0, rows = 0;
    for (char *line = strchr(text, '\n'); line && line[1]; line = strchr(line + 1, '\n')) {
        double x, t, dy;
        if (sscanf(line + 1, "%lf,%lf,%lf", &x, &t, &dy) != 3) continue;
        int k = 0;
        while (k < n_x && xs[k] != x) k++;
        if (k == n_x) {
            assert_true(n_x < MAX_MARKERS);
            xs[n_x] = x, rows_of[n_x++] = 0;
        }
        final[k] = dy;
        rows_of[k]++;
        rows++;
    }
    free(text);
    double lo = INFINITY, hi = -INFINITY;
    for (int k = 0; k < n_x; k++) {
        lo = fmin(lo, final[k]);
        hi = fmax(hi, final[k]);
        assert_int_equal(rows_of[k], rows_of[0]);
    }
    print_message("collapse in settling: %d markers x %d rows, final drops %.6g .. %.6g m\n", n_x, rows_of[0], lo, hi);
    assert_true(n_x >= 15 && rows == n_x * rows_of[0]);
    assert_true(hc >= lo - 1e-4 && hc <= hi + 1e-4);
    free(json);
}

static void test_no_propagation(void **state)
{
    (void)state;
    char *json = run_summary("elastic", ARGS(SHORT_SETS, "--set", "weak_layer.compressive_strength=inf", "--set",
                                             "slab.tensile_strength=inf"));
    const char *a = need_member(json, "analysis");
    double ac;
    if (json_number(need_member(a, "critical_length_m"), &ac, NULL, 0))
        print_error("critical_length_m = %g, expected null (no propagation)\n", ac);
    assert_true(isnan(ac));
    const char *outcome = need_member(a, "outcome");
    if (strncmp(outcome, "\"NONE\"", 6)) print_error("outcome: %.20s, expected \"NONE\"\n", outcome);
    assert_int_equal(strncmp(outcome, "\"NONE\"", 6), 0); /* no self-propagation: no PST result */
    free(json);
    /* run.stop_at_outcome: NONE settles 4 analysis.arrest_wait after the saw stopped
     * (at 0.02 m, from -0.2 m at 2 m/s: 0.11 s), so at 0.31 s of the 0.35 */
    json = run_summary("elastic_early", ARGS(SHORT_SETS, "--set", "weak_layer.compressive_strength=inf", "--set",
                                             "slab.tensile_strength=inf", "--set", "run.stop_at_outcome=on", "--set",
                                             "saw.stop_x=0.02"));
    const double t_end = need_number(json, "t_end_s"), dt = need_number(json, "dt_s");
    print_message("stop_at_outcome without an onset: ended at %g s\n", t_end);
    assert_true(t_end >= 0.31 - 1e-9 && t_end <= 0.31 + 10 * dt + 1e-9);
    assert_int_equal(strncmp(need_member(need_member(json, "analysis"), "outcome"), "\"NONE\"", 6), 0);
    free(json);
}

/* The default scene with a weaker slab (sigma_t = 6 kPa): the slab breaks at
 * 0.9 m as the crack starts to run, and the weak-layer front stops there: SF,
 * l* = that crack's x, not a fallen slab's. */
#define WEAK_SLAB_SETS                                                                                          \
    "--set", "run.dt_factor=0.5", "--set", "run.t_end=0.35", "--set", "output.plots=off", "--set",          \
        "output.vtk_times=", "--set", "output.snapshot_times=", "--set", "analysis.stress=off", "--set",      \
        "slab.tensile_strength=6000"

static void test_outcome_rule(void **state)
{
    (void)state;
    char *json = run_summary("outcome_weak", ARGS(WEAK_SLAB_SETS));
    const char *a = need_member(json, "analysis");
    double t_end, lstar;
    const double t_frac = need_number(a, "slab_fracture_time_s"), x_frac = need_number(a, "slab_fracture_x_m");
    const int has_end = json_number(need_member(a, "wl_front_end_time_s"), &t_end, NULL, 0);
    const int has_l = json_number(need_member(a, "propagation_distance_m"), &lstar, NULL, 0);
    const int sf = !strncmp(need_member(a, "outcome"), "\"SF\"", 4);
    print_message("outcome %s, slab crack at x = %g m, t = %g s; WL front at the end at %g s\n", sf ? "SF" : "END", x_frac,
                  t_frac, t_end);
    assert_true(sf);
    assert_true(has_l);
    tu_assert_close(lstar, x_frac, 0.0, 0.0);
    assert_true(!has_end || t_frac < t_end);
    assert_int_equal(strncmp(need_member(a, "slab_fracture_after_collapse"), "false", 5), 0);
    /* run.stop_at_outcome: the same answers, the run ended once SF was settled */
    char *early = run_summary("outcome_weak_early", ARGS(WEAK_SLAB_SETS, "--set", "run.stop_at_outcome=on"));
    const char *b = need_member(early, "analysis");
    assert_int_equal(strncmp(need_member(b, "outcome"), "\"SF\"", 4), 0);
    tu_assert_close(need_number(b, "propagation_distance_m"), lstar, 0.0, 0.0);
    tu_assert_close(need_number(b, "critical_length_m"), need_number(a, "critical_length_m"), 0.0, 0.0);
    const double t_stop = need_number(early, "t_end_s"), wait = 0.05, dt = need_number(early, "dt_s");
    print_message("stop_at_outcome: ended at %g s, the crack at %g s (full run to 0.35 s)\n", t_stop, t_frac);
    assert_true(t_stop >= t_frac + wait - 1e-9 && t_stop <= t_frac + wait + 10 * dt + 1e-9);
    free(early);
    free(json);
}

/* ---- main -------------------------------------------------------------------- */

static int setup(void **state)
{
    (void)state;
    if (find_pst("test_insitu", 0, g_root, sizeof g_root, g_pst, sizeof g_pst)) return -1;
    snprintf(g_scene, sizeof g_scene, "%s/params/pst_default.ini", g_root);
    if (!exists(g_scene)) {
        fprintf(stderr, "test_insitu: %s not found\n", g_scene);
        return -1;
    }
    return 0;
}

int main(void)
{
    g_dir = make_temp_dir("insitu");
    if (!g_dir) return 1;
    const double t0 = now_s();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_summary_analysis),
        cmocka_unit_test(test_speed_twin),
        cmocka_unit_test(test_speed_errors),
        cmocka_unit_test(test_critical_length),
        cmocka_unit_test(test_collapse_in_settling),
        cmocka_unit_test(test_no_propagation),
        cmocka_unit_test(test_outcome_rule),
    };
    int failed = cmocka_run_group_tests_name("insitu", tests, setup, NULL);
    fprintf(stderr, "test_insitu: %.1f s wall in all\n", now_s() - t0);
    remove_tree(g_dir);
    return failed;
}
