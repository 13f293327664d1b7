/* test_sweep.c -- unit tests of src/sweep/ (parametric sweeps as data).
 *
 * Covers:
 *   - parsing and expansion: run count, ids, --set lists in order (fixed,
 *     varied, derived, quick's run.t_end), the two-key grid (first key outer),
 *     --quick's stride (indices 0, k, 2k, ... and the last; ids of the full
 *     expansion kept), the values derived from density (Eqs. 5-6: E and
 *     sigma_t at rho = 250, thickness_table with interpolation, a density
 *     outside the table), wl_strength_over_load from the list or the scene;
 *   - pst sweep --set: last in every run's list, seen by the derivations,
 *     refused for unknown keys, values out of range, varied or derived keys;
 *   - parse errors: each names the file, the line and the key;
 *   - FNV-1a 64 test vectors and run keys (same arguments: same key);
 *   - every shipped file params/sweeps/NAME.ini parses and expands;
 *   - the runner on tiny real runs of bin/pst (under $SNOWDEM_ROOT, default
 *     "."): results.csv with one row per run, up-to-date runs skipped, stale
 *     ones (deleted key.txt, changed value) rerun; a run that makes bin/pst
 *     exit 2 reported with its id and status while the others complete;
 *     pst sweep --set in the run keys, a bad one running nothing;
 *   - calibrate_critical_length: a real calibration on a tiny scene appended
 *     to the runs' lists, shared by runs differing in an ignored key, skipped
 *     when up to date; a fake calibrator (SweepOptions.calibrator, a shell
 *     script) for a failing calibration: its runs fail with its message, the
 *     others complete, and only it is retried;
 *   - `pst sweep` command-line errors (sweep_main);
 *   - other engines: tests/data/sweep_engines.ini emitted for GNU parallel,
 *     run by `parallel` for real and gathered, results.csv byte-identical to
 *     the local run's; --emit slurm's arrays, throttle and afterok chain;
 *     --job; --gather's missing and failed runs (failed.txt) and idempotence;
 *     a truncated or edited summary.json and a calibration file with a
 *     negative strength refused with exit 2 and the file named.
 */
#include "testutil.h"

#include "sweep/sweep.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <sys/stat.h>
#include <unistd.h>

#define PATH_LEN 4096
#include "fsutil.h"
#include "child.h"

#define ERRLEN 2048

static char g_root[PATH_LEN - 128]; /* repository root (absolute) */
static char g_pst[PATH_LEN];        /* bin/pst */
static char *g_dir;                 /* mkdtemp directory */

/* A tiny but complete run (about 0.1 s), as in test_cli.c. */
#define TINY_SET                               \
    "[set]\n"                                  \
    "geometry.column_length = 0.3\n"           \
    "slab.thickness = 0.04\n"                  \
    "run.t_end = 0.002\n"                      \
    "run.settle_time = 0.001\n"                \
    "output.plots = off\n"                     \
    "output.vtk_times =\n"                     \
    "output.snapshot_times =\n"

/* ---- helpers -------------------------------------------------------------- */

static char *write_sweep(const char *name, const char *text) { return tu_write_temp(g_dir, name, text); }

static int count_lines(const char *text)
{
    int n = 0;
    for (const char *p = text; *p; p++) n += *p == '\n';
    return n;
}

/* Line k (0-based) of text, copied into buf. */
static const char *line_of(const char *text, int k, char *buf, size_t n)
{
    const char *p = text;
    for (int i = 0; i < k && p; i++) {
        p = strchr(p, '\n');
        if (p) p++;
    }
    assert_non_null(p);
    size_t len = strcspn(p, "\n");
    if (len >= n) len = n - 1;
    memcpy(buf, p, len);
    buf[len] = '\0';
    return buf;
}

/* Parses text (written as file name) and expands it; asserts success. */
static void parse_expand(const char *name, const char *text, int quick, Sweep *s, SweepPlan *plan)
{
    char err[ERRLEN];
    char *path = write_sweep(name, text);
    int st = sweep_parse(s, path, g_root, err, sizeof err);
    if (st) print_error("%s\n", err);
    assert_int_equal(st, 0);
    st = sweep_expand(s, quick, plan, err, sizeof err);
    if (st) print_error("%s\n", err);
    assert_int_equal(st, 0);
    unlink(path);
    free(path);
}

/* The sweep must fail to parse at name:line (line 0: no line number) with
 * every fragment in its one-line message. */
static void expect_error(const char *name, const char *text, int line, const char *frag1, const char *frag2)
{
    Sweep *s = malloc(sizeof *s);
    assert_non_null(s);
    char err[ERRLEN], where[PATH_LEN + 32];
    char *path = write_sweep(name, text);
    int st = sweep_parse(s, path, g_root, err, sizeof err);
    if (st == 0) print_error("%s parsed without error\n", name);
    assert_int_not_equal(st, 0);
    if (line > 0) snprintf(where, sizeof where, "%s:%d: ", path, line);
    else snprintf(where, sizeof where, "%s: ", path);
    tu_assert_contains(err, where);
    if (frag1) tu_assert_contains(err, frag1);
    if (frag2) tu_assert_contains(err, frag2);
    assert_null(strchr(err, '\n'));
    unlink(path);
    free(path);
    free(s);
}

/* ---- parsing and expansion ------------------------------------------------ */

static void test_expand_one_key(void **state)
{
    (void)state;
    static Sweep s;
    SweepPlan plan;
    parse_expand("one.ini",
                 "; a comment\n"
                 "[sweep]\n"
                 "name = t1\n"
                 "base = params/pst_default.ini\n"
                 "title = crack speed vs E\n"
                 "figure = 10a\n"
                 "measure = crack_speed_mps\n"
                 "[set]\n"
                 "slab.density = 300\n"
                 "  slab.tensile_strength = inf   ; indented, inline comment\n"
                 "[vary]\n"
                 "slab.youngs_modulus = 0.5e6, 1e6 ,2e6\n",
                 0, &s, &plan);
    assert_string_equal(s.name, "t1");
    assert_string_equal(s.base, "params/pst_default.ini");
    assert_string_equal(s.title, "crack speed vs E");
    assert_string_equal(s.figure, "10a");
    assert_string_equal(s.measure, "crack_speed_mps");
    assert_int_equal(s.quick_stride, 1);
    assert_true(isnan(s.calibrate_critical_length));
    assert_int_equal(plan.n, 3);
    const char *ids[] = { "t1-000", "t1-001", "t1-002" };
    const char *e[] = { "0.5e6", "1e6", "2e6" };
    for (int r = 0; r < 3; r++) {
        char want[64];
        assert_string_equal(plan.run[r].id, ids[r]);
        assert_int_equal(plan.run[r].index, r);
        assert_int_equal(plan.run[r].n_args, 3);
        assert_string_equal(plan.run[r].arg[0], "slab.density=300");
        assert_string_equal(plan.run[r].arg[1], "slab.tensile_strength=inf");
        snprintf(want, sizeof want, "slab.youngs_modulus=%s", e[r]);
        assert_string_equal(plan.run[r].arg[2], want);
        assert_string_equal(plan.run[r].varied[0], e[r]);
        assert_int_equal(plan.run[r].n_derived, 0);
    }
    sweep_plan_free(&plan);
}

/* A UTF-8 byte-order mark and CRLF line ends are accepted. */
static void test_crlf_and_bom(void **state)
{
    (void)state;
    static Sweep s;
    SweepPlan plan;
    parse_expand("crlf.ini",
                 "\xEF\xBB\xBF[sweep]\r\nname = w\r\nbase = params/pst_default.ini\r\n"
                 "[vary]\r\nslab.density = 100, 200\r\n",
                 0, &s, &plan);
    assert_string_equal(s.name, "w");
    assert_int_equal(plan.n, 2);
    assert_string_equal(plan.run[1].arg[0], "slab.density=200");
    sweep_plan_free(&plan);
}

static const char GRID[] =
    "[sweep]\n"
    "name = g\n"
    "base = params/pst_default.ini\n"
    "quick_stride = 2\n"
    "quick_t_end = 0.3\n"
    "[vary]\n"
    "slab.tensile_strength = 500, 2000, 5000\n"
    "slab.youngs_modulus = 1e6, 2e6\n"
    "[set]\n"
    "slab.density = 300\n";

static void test_expand_grid(void **state)
{
    (void)state;
    static Sweep s;
    SweepPlan plan;
    parse_expand("grid.ini", GRID, 0, &s, &plan);
    assert_int_equal(plan.n, 6);
    const char *st[] = { "500", "2000", "5000" }, *e[] = { "1e6", "2e6" };
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 2; j++) {
            const SweepRun *run = &plan.run[2 * i + j];
            char want[64];
            snprintf(want, sizeof want, "g-%03d", 2 * i + j);
            assert_string_equal(run->id, want);
            assert_int_equal(run->n_args, 3);
            assert_string_equal(run->arg[0], "slab.density=300");
            snprintf(want, sizeof want, "slab.tensile_strength=%s", st[i]);
            assert_string_equal(run->arg[1], want);
            snprintf(want, sizeof want, "slab.youngs_modulus=%s", e[j]);
            assert_string_equal(run->arg[2], want);
        }
    }
    sweep_plan_free(&plan);

    /* quick: axis 0 keeps 0 and 2 (the last), axis 1 keeps 0 and 1 (the last) */
    parse_expand("grid.ini", GRID, 1, &s, &plan);
    assert_int_equal(plan.n, 4);
    const char *ids[] = { "g-000", "g-001", "g-004", "g-005" };
    for (int r = 0; r < 4; r++) {
        assert_string_equal(plan.run[r].id, ids[r]);
        assert_int_equal(plan.run[r].n_args, 4);
        assert_string_equal(plan.run[r].arg[3], "run.t_end=0.3");
    }
    assert_string_equal(plan.run[2].arg[1], "slab.tensile_strength=5000");
    sweep_plan_free(&plan);
}

static void test_quick_stride(void **state)
{
    (void)state;
    static Sweep s;
    SweepPlan plan;
    parse_expand("stride.ini",
                 "[sweep]\nname = q\nbase = params/pst_default.ini\nquick_stride = 3\n"
                 "[vary]\nslab.density = 100, 125, 150, 175, 200, 225, 250, 275\n",
                 1, &s, &plan);
    /* 0, 3, 6 and the last (7) */
    assert_int_equal(plan.n, 4);
    assert_string_equal(plan.run[0].id, "q-000");
    assert_string_equal(plan.run[1].id, "q-003");
    assert_string_equal(plan.run[2].id, "q-006");
    assert_string_equal(plan.run[3].id, "q-007");
    assert_string_equal(plan.run[3].arg[1], "run.t_end=0.4"); /* default quick_t_end */
    sweep_plan_free(&plan);
}

static void test_derive_from_density(void **state)
{
    (void)state;
    static Sweep s;
    SweepPlan plan;
    parse_expand("derive.ini",
                 "[sweep]\nname = c1\nbase = params/pst_default.ini\n"
                 "[set]\nslab.thickness = 0.2\n"
                 "[vary]\nslab.density = 100, 250\n"
                 "[derive]\nfrom_density = scapozza_sigrist\n",
                 0, &s, &plan);
    assert_int_equal(plan.n, 2);
    const SweepRun *run = &plan.run[1];
    assert_int_equal(run->n_args, 4);
    assert_string_equal(run->arg[0], "slab.thickness=0.2");
    assert_string_equal(run->arg[1], "slab.density=250");
    assert_int_equal(strncmp(run->arg[2], "slab.youngs_modulus=", 20), 0);
    assert_int_equal(strncmp(run->arg[3], "slab.tensile_strength=", 22), 0);
    const double e = strtod(run->arg[2] + 20, NULL), st = strtod(run->arg[3] + 22, NULL);
    tu_assert_close(e, 1.873e5 * exp(0.0149 * 250.0), 1e-9, 0.0);
    tu_assert_close(e, 7.76e6, 2e-3, 0.0); /* E(250) = 7.8 MPa (README, test_snow.c) */
    tu_assert_close(st, 2.4e5 * pow(250.0 / 917.0, 2.44), 1e-9, 0.0);
    /* sigma_t(250) = 10 kPa (the formula gives 10.07 kPa) */
    tu_assert_close(st, 10.07e3, 1e-3, 0.0);
    assert_int_equal(run->n_derived, 2);
    assert_string_equal(run->derived_key[0], "slab.youngs_modulus");
    assert_string_equal(run->derived_key[1], "slab.tensile_strength");
    tu_assert_close(strtod(plan.run[0].derived[0], NULL), 0.83e6, 5e-3, 0.0); /* E(100) = 0.83 MPa */
    tu_assert_close(snow_youngs_modulus(300.0), 16.3e6, 5e-3, 0.0);
    sweep_plan_free(&plan);

    /* E only (a purely elastic slab keeps its sigma_t = inf from [set]) */
    parse_expand("derive_e.ini",
                 "[sweep]\nname = f15\nbase = params/pst_default.ini\n"
                 "[set]\nslab.tensile_strength = inf\n"
                 "[vary]\nslab.density = 200\n"
                 "[derive]\nfrom_density = scapozza\n",
                 0, &s, &plan);
    assert_int_equal(plan.n, 1);
    assert_int_equal(plan.run[0].n_args, 3);
    assert_string_equal(plan.run[0].arg[0], "slab.tensile_strength=inf");
    tu_assert_close(strtod(plan.run[0].arg[2] + 20, NULL), 1.873e5 * exp(0.0149 * 200.0), 1e-9, 0.0);
    sweep_plan_free(&plan);
}

static const char CASE2[] =
    "[sweep]\nname = c2\nbase = params/pst_default.ini\ncalibrate_critical_length = 0.15\n"
    "[set]\ngeometry.slope_deg = 23\n"
    "[vary]\nslab.density = 100, 175, 300\n"
    "[derive]\nfrom_density = scapozza_sigrist\n"
    "thickness_table = 100:0.30, 150:0.40, 200:0.50, 250:0.65, 300:0.80\n";

static void test_derive_thickness_table(void **state)
{
    (void)state;
    static Sweep s;
    SweepPlan plan;
    parse_expand("case2.ini", CASE2, 0, &s, &plan);
    tu_assert_close(s.calibrate_critical_length, 0.15, 0.0, 0.0);
    assert_int_equal(s.n_table, 5);
    assert_int_equal(plan.n, 3);
    const double want[] = { 0.30, 0.45, 0.80 };
    for (int r = 0; r < 3; r++) {
        const SweepRun *run = &plan.run[r];
        assert_int_equal(run->n_args, 5);
        assert_int_equal(run->n_derived, 3);
        assert_string_equal(run->derived_key[2], "slab.thickness");
        assert_int_equal(strncmp(run->arg[4], "slab.thickness=", 15), 0);
        tu_assert_close(strtod(run->arg[4] + 15, NULL), want[r], 1e-12, 0.0);
    }
    sweep_plan_free(&plan);

    /* a density outside the table: expansion fails and names it */
    char err[ERRLEN];
    char *path = write_sweep("case2_out.ini",
                             "[sweep]\nname = c2\nbase = params/pst_default.ini\n"
                             "[vary]\nslab.density = 100, 350\n"
                             "[derive]\nthickness_table = 100:0.30, 300:0.80\n");
    assert_int_equal(sweep_parse(&s, path, g_root, err, sizeof err), 0);
    assert_int_not_equal(sweep_expand(&s, 0, &plan, err, sizeof err), 0);
    tu_assert_contains(err, path);
    tu_assert_contains(err, "c2-001");
    tu_assert_contains(err, "slab.density = 350 is outside derive.thickness_table (100 .. 300");
    assert_null(plan.run);
    unlink(path);
    free(path);
}

/* [derive] wl_strength_over_load = K: sigma_c^WL = K rho g D cos(psi), each
 * from the run's list (set, varied, derived by thickness_table) or else the
 * base scene; values computed by hand with g = 9.81 m/s^2. */
static void test_derive_wl_strength(void **state)
{
    (void)state;
    static Sweep s;
    SweepPlan plan;
    /* rho, psi set, D varied: 2 * 200 * 9.81 * D * cos(30 deg) */
    parse_expand("load1.ini",
                 "[sweep]\nname = l1\nbase = params/pst_default.ini\n"
                 "[set]\nslab.density = 200\ngeometry.slope_deg = 30\n"
                 "[vary]\nslab.thickness = 0.2, 0.5\n"
                 "[derive]\nwl_strength_over_load = 2\n",
                 0, &s, &plan);
    assert_int_equal(plan.n, 2);
    assert_int_equal(plan.run[0].n_derived, 1);
    assert_string_equal(plan.run[0].derived_key[0], "weak_layer.compressive_strength");
    assert_int_equal(strncmp(plan.run[0].arg[3], "weak_layer.compressive_strength=", 32), 0);
    tu_assert_close(strtod(plan.run[0].arg[3] + 32, NULL), 679.65673689, 1e-9, 0.0);
    tu_assert_close(strtod(plan.run[1].derived[0], NULL), 1699.14184223, 1e-9, 0.0);
    sweep_plan_free(&plan);

    /* D from thickness_table (rho = 150 -> 0.40 m), psi 23: 150 * 9.81 * 0.4 * cos(23 deg) */
    parse_expand("load2.ini",
                 "[sweep]\nname = l2\nbase = params/pst_default.ini\n"
                 "[set]\ngeometry.slope_deg = 23\n"
                 "[vary]\nslab.density = 150\n"
                 "[derive]\nthickness_table = 100:0.30, 200:0.50\nwl_strength_over_load = 1\n",
                 0, &s, &plan);
    assert_int_equal(plan.run[0].n_derived, 2);
    assert_string_equal(plan.run[0].derived_key[1], "weak_layer.compressive_strength");
    tu_assert_close(strtod(plan.run[0].derived[1], NULL), 541.80915674, 1e-9, 0.0);
    sweep_plan_free(&plan);

    /* rho from the run, D and psi from the base scene (D = 0.3 m, psi = 60 deg):
     * 1.5 * 100 * 9.81 * 0.3 * 0.5 = 220.725; and all three from the scene
     * (rho = 120): 264.87 */
    char *scene = tu_write_temp(g_dir, "load_scene.ini",
                                "[slab]\ndensity = 120\nthickness = 0.3\n[geometry]\nslope_deg = 60\n");
    char text[2 * PATH_LEN];
    snprintf(text, sizeof text, "[sweep]\nname = l3\nbase = %s\n[vary]\nslab.density = 100\n"
                                "[derive]\nwl_strength_over_load = 1.5\n", scene);
    parse_expand("load3.ini", text, 0, &s, &plan);
    tu_assert_close(strtod(plan.run[0].derived[0], NULL), 220.725, 1e-12, 0.0);
    sweep_plan_free(&plan);
    snprintf(text, sizeof text, "[sweep]\nname = l4\nbase = %s\n[vary]\nsaw.speed = 1, 2\n"
                                "[derive]\nwl_strength_over_load = 1.5\n", scene);
    parse_expand("load4.ini", text, 0, &s, &plan);
    assert_int_equal(plan.n, 2);
    tu_assert_close(strtod(plan.run[1].derived[0], NULL), 264.87, 1e-12, 0.0);
    tu_assert_close(snow_wl_strength(1.5, 120.0, 0.3, snow_rad(60.0)), 264.87, 1e-12, 0.0);
    sweep_plan_free(&plan);
    unlink(scene);
    free(scene);
}

/* pst sweep --set: after everything else (quick's run.t_end too), and seen
 * by the derivations (E from the density given by --set). */
static void test_extra_sets(void **state)
{
    (void)state;
    static Sweep s;
    SweepPlan plan;
    char err[ERRLEN];
    char *path = write_sweep("extra.ini", "[sweep]\nname = x\nbase = params/pst_default.ini\n"
                                          "[set]\nslab.density = 100\n"
                                          "[vary]\nslab.thickness = 0.2, 0.3\n"
                                          "[derive]\nfrom_density = scapozza\n");
    assert_int_equal(sweep_parse(&s, path, g_root, err, sizeof err), 0);
    assert_int_equal(sweep_add_set(&s, "run.t_end=0.2", err, sizeof err), 0);
    assert_int_equal(sweep_add_set(&s, "slab.density=250", err, sizeof err), 0);
    assert_int_equal(sweep_expand(&s, 1, &plan, err, sizeof err), 0);
    assert_int_equal(plan.n, 2);
    const SweepRun *run = &plan.run[1];
    assert_int_equal(run->n_args, 6);
    assert_string_equal(run->arg[0], "slab.density=100");
    assert_string_equal(run->arg[1], "slab.thickness=0.3");
    assert_int_equal(strncmp(run->arg[2], "slab.youngs_modulus=", 20), 0);
    tu_assert_close(strtod(run->arg[2] + 20, NULL), snow_youngs_modulus(250.0), 1e-12, 0.0);
    assert_string_equal(run->arg[3], "run.t_end=0.4");
    assert_string_equal(run->arg[4], "run.t_end=0.2");
    assert_string_equal(run->arg[5], "slab.density=250");
    sweep_plan_free(&plan);

    /* refused: unknown key, out of range, not key=value, a varied or derived key */
    const char *bad[][3] = {
        { "slab.densty=3", "--set slab.densty=3: ", "unknown key 'densty' in section [slab]" },
        { "slab.density=5000", "--set slab.density=5000: ", "slab.density = 5000 is out of range" },
        { "slab.density", "--set slab.density: ", "expected section.key=value" },
        { "slab.thickness=0.4", "--set slab.thickness=0.4: ", "slab.thickness is varied in [vary]" },
        { "slab.youngs_modulus=4e6", "--set slab.youngs_modulus=4e6: ", "is derived in [derive]" },
    };
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        assert_int_equal(sweep_parse(&s, path, g_root, err, sizeof err), 0);
        assert_int_not_equal(sweep_add_set(&s, bad[k][0], err, sizeof err), 0);
        tu_assert_contains(err, bad[k][1]);
        tu_assert_contains(err, bad[k][2]);
        assert_int_equal(s.n_extra, 0);
    }
    unlink(path);
    free(path);
}

/* calibrate_critical_length: the tolerance (default 0.02), the ignored keys,
 * and the calibrated key refused to --set. */
static void test_calibration_keys(void **state)
{
    (void)state;
    static Sweep s;
    char err[ERRLEN];
    char *path = write_sweep("calkeys.ini", "[sweep]\nname = ck\nbase = params/pst_default.ini\n"
                                            "calibrate_critical_length = 0.15\n"
                                            "calibrate_ignore = slab.tensile_strength , saw.speed\n"
                                            "[vary]\nslab.tensile_strength = 500, 2000\n");
    assert_int_equal(sweep_parse(&s, path, g_root, err, sizeof err), 0);
    tu_assert_close(s.calibrate_tolerance, 0.02, 0.0, 0.0);
    assert_int_equal(s.n_cal_ignore, 2);
    assert_string_equal(s.cal_ignore[0], "slab.tensile_strength");
    assert_string_equal(s.cal_ignore[1], "saw.speed");
    assert_int_not_equal(sweep_add_set(&s, "weak_layer.compressive_strength=700", err, sizeof err), 0);
    tu_assert_contains(err, "--set weak_layer.compressive_strength=700: weak_layer.compressive_strength is "
                            "calibrated (sweep.calibrate_critical_length)");
    unlink(path);
    free(path);
}

/* ---- parse errors --------------------------------------------------------- */

#define HEAD "[sweep]\nname = e\nbase = params/pst_default.ini\n"

static void test_parse_errors(void **state)
{
    (void)state;
    expect_error("e1.ini", HEAD "[vary]\nslab.density = 100\n[sweeps]\nx = 1\n", 6,
                 "unknown section [sweeps]", "known sections: sweep, set, vary, derive");
    expect_error("e2.ini", "[sweep]\nname = e\nnmae = x\n", 3, "unknown key 'nmae' in section [sweep]",
                 "known keys: name, base");
    expect_error("e3.ini", HEAD "[set]\nslab.density = 2000\n[vary]\nslab.thickness = 0.2\n", 5,
                 "slab.density = 2000 is out of range: allowed 20 .. 900 kg/m^3", NULL);
    expect_error("e4.ini", HEAD "[set]\nslab.densty = 200\n", 5, "unknown key 'densty' in section [slab]", NULL);
    expect_error("e5.ini", HEAD "[set]\ndensity = 200\n", 5, "[set] key 'density' is not of the form section.key",
                 NULL);
    expect_error("e6.ini", HEAD "\n[vary]\nslab.density = 100, 5000, 300\n", 6, "[vary] entry 2",
                 "slab.density = 5000 is out of range");
    expect_error("e7.ini", HEAD "[vary]\nslab.density = 100, abc\n", 5, "slab.density = abc is not a number", NULL);
    expect_error("e8.ini", HEAD "[vary]\nslab.density = 100\nslab.thickness = 0.2\ngeometry.slope_deg = 0, 10\n",
                 7, "geometry.slope_deg: at most 2 keys may vary", NULL);
    expect_error("e9.ini", HEAD "[vary]\nslab.density = 100,,200\n", 5, "slab.density: entry 2 is empty", NULL);
    expect_error("e10.ini", HEAD "[vary]\nslab.density = 100\n[derive]\nfrom_density = magic\n", 7,
                 "derive.from_density = magic is not a rule", NULL);
    expect_error("e11.ini", HEAD "[vary]\nslab.density = 100\n[derive]\nthickness_table = 100:0.3, 90:0.2\n", 7,
                 "derive.thickness_table: entry 2", "ascending");
    expect_error("e12.ini", HEAD "[vary]\nslab.density = 100\n[derive]\nsomething = 1\n", 7,
                 "unknown key 'something' in section [derive]", NULL);
    expect_error("e13.ini", "[sweep]\nbase = params/pst_default.ini\n[vary]\nslab.density = 100\n", 0,
                 "[sweep] has no 'name'", NULL);
    expect_error("e14.ini", "[sweep]\nname = e\n[vary]\nslab.density = 100\n", 0, "[sweep] has no 'base'", NULL);
    expect_error("e15.ini", HEAD "[set]\nslab.density = 100\n", 0, "no [vary] key", NULL);
    expect_error("e16.ini", HEAD "[vary]\nslab.density = 100\n[set]\nslab.density = 200\n", 7,
                 "slab.density is both varied (line 5) and fixed in [set]", NULL);
    expect_error("e17.ini", HEAD "[vary]\nslab.density = 100\n[derive]\nfrom_density = scapozza_sigrist\n[set]\n"
                 "slab.youngs_modulus = 4e6\n", 7, "slab.youngs_modulus is derived from slab.density",
                 "fixed in [set] (line 9)");
    expect_error("e18.ini", HEAD "[vary]\nslab.thickness = 0.2\n[derive]\nfrom_density = scapozza\n", 7,
                 "[derive] needs slab.density in [vary] or [set]", NULL);
    expect_error("e19.ini", "[sweep]\nname = e\nbase = params/no_such_scene.ini\n[vary]\nslab.density = 100\n", 3,
                 "sweep.base = params/no_such_scene.ini: cannot open scene file", NULL);
    expect_error("e20.ini", HEAD "measure = speed\n[vary]\nslab.density = 100\n", 4,
                 "sweep.measure = speed is not a quantity", "crack_speed_mps");
    expect_error("e21.ini", HEAD "quick_stride = 0\n[vary]\nslab.density = 100\n", 4,
                 "sweep.quick_stride = 0 is not an integer in 1 .. 64", NULL);
    expect_error("e22.ini", HEAD "[vary]\nslab.density = 100\nthis line is wrong\n", 6, "syntax error",
                 "'this line is wrong' is neither");
    expect_error("e23.ini", "[sweep]\nname = a/b\n", 2, "sweep.name = a/b is not a name", NULL);
    expect_error("e24.ini", HEAD "name = f\n[vary]\nslab.density = 100\n", 4,
                 "sweep.name is given twice (first at line 2)", NULL);
    expect_error("e25.ini", HEAD "[set]\nslab.density = 100\nslab.density = 200\n", 6,
                 "[set] slab.density is given twice (first at line 5)", NULL);
    expect_error("e26.ini", "slab.density = 100\n" HEAD, 1, "key outside any section", NULL);
    expect_error("e26b.ini", HEAD "[set]\nslab.density = 100\n[vary]\nslab.thickness = 0.2\n[set]\nslab.slope = 3\n", 8,
                 "section [set] is given twice (first at line 4)", NULL);
    expect_error("e29.ini", HEAD "calibrate_critical_length = 0.15\n[set]\nweak_layer.compressive_strength = 750\n"
                 "[vary]\nslab.density = 100\n", 6, "weak_layer.compressive_strength is calibrated "
                 "(sweep.calibrate_critical_length, line 4) and also fixed in [set]", NULL);
    expect_error("e30.ini", HEAD "calibrate_ignore = slab.tensile_strength, slab.tensile_strenght\n", 4,
                 "sweep.calibrate_ignore: 'slab.tensile_strenght' is not a scene key", NULL);
    expect_error("e32.ini", HEAD "[set]\nweak_layer.compressive_strength = 750\n[vary]\nslab.density = 100\n"
                 "[derive]\nwl_strength_over_load = 2\n", 9,
                 "weak_layer.compressive_strength is derived from the slab's load (line 9) and also fixed in [set] "
                 "(line 5)", NULL);
    expect_error("e33.ini", HEAD "calibrate_critical_length = 0.15\n[vary]\nslab.density = 100\n"
                 "[derive]\nwl_strength_over_load = 2\n", 8,
                 "derive.wl_strength_over_load and sweep.calibrate_critical_length (line 4) both give "
                 "weak_layer.compressive_strength", NULL);
    expect_error("e34.ini", HEAD "[vary]\nslab.density = 100\n[derive]\nwl_strength_over_load = -1\n", 7,
                 "derive.wl_strength_over_load = -1 is not a number in 0.001 .. 1000", NULL);
    expect_error("e31.ini", HEAD "calibrate_tolerance = 0.7\n", 4, "sweep.calibrate_tolerance = 0.7 is not a number in",
                 "0.5");
    expect_error("e27.ini", HEAD "[vary]\nslab.density = 100, 200, 100\n", 5, "entry 3 = 100 repeats entry 1", NULL);
    expect_error("e28.ini", HEAD "[vary]\nslab.tensile_strength = 1e4\nslab.density = inf\n", 6,
                 "slab.density = inf is not a finite number", NULL);
    /* a missing file */
    static Sweep s;
    char err[ERRLEN];
    assert_int_not_equal(sweep_parse(&s, "/nonexistent/sweep.ini", g_root, err, sizeof err), 0);
    tu_assert_contains(err, "cannot open sweep file '/nonexistent/sweep.ini'");
}

/* A long line is refused, not split by inih into bogus lines. */
/* [derive] wl_strength_for_cut: an innermost axis of strengths from the Winkler
 * stress criterion, sigma_c = q (K0 - 1 + (1 + a / l)^2), l = (4 E D^3 / 12 / k)^(1/4). */
static void test_derive_strength_for_cut(void **state)
{
    (void)state;
    static Sweep s;
    SweepPlan plan;
    parse_expand("cut.ini",
                 "[sweep]\nname = rc\nbase = params/pst_default.ini\n"
                 "[set]\ngeometry.slope_deg = 20\n"
                 "[vary]\nslab.density = 100, 200\nslab.thickness = 0.2, 0.5\n"
                 "[derive]\nfrom_density = scapozza_sigrist\nwl_strength_for_cut = 0.05, 0.1, 0.2\n"
                 "wl_foundation_stiffness = 2e6\nwl_collapse_over_load = 1.5\n",
                 0, &s, &plan);
    assert_int_equal(plan.n, 12);
    const SweepRun *run = &plan.run[7]; /* (i0 1, i1 0, i_cut 1): density 200, D 0.2, a = 0.1 */
    assert_string_equal(run->id, "rc-007");
    assert_int_equal(run->index, 7);
    assert_string_equal(run->varied[0], "200");
    assert_string_equal(run->varied[1], "0.2");
    assert_string_equal(run->derived_key[2], "weak_layer.compressive_strength");
    const double E = 1.873e5 * exp(0.0149 * 200.0), q = 200 * 9.81 * 0.2 * cos(20 * M_PI / 180);
    const double l = pow(4.0 * E * 0.2 * 0.2 * 0.2 / 12.0 / 2e6, 0.25);
    tu_assert_close(strtod(run->derived[2], NULL), q * (0.5 + (1 + 0.1 / l) * (1 + 0.1 / l)), 1e-12, 0.0);
    sweep_plan_free(&plan);
    /* --quick keeps the first and last cut (stride 2 of 3 values: 0, 2) */
    parse_expand("cut_quick.ini",
                 "[sweep]\nname = rq\nbase = params/pst_default.ini\nquick_stride = 2\n"
                 "[vary]\nslab.density = 100\n[derive]\nwl_strength_for_cut = 0.05, 0.1, 0.2\nwl_foundation_stiffness = 2e6\n",
                 1, &s, &plan);
    assert_int_equal(plan.n, 2);
    assert_string_equal(plan.run[1].id, "rq-002");
    sweep_plan_free(&plan);
    expect_error("cut_e1.ini", HEAD "[vary]\nslab.density = 100\n[derive]\nwl_strength_for_cut = 0.1\n", 7,
                 "derive.wl_strength_for_cut and derive.wl_foundation_stiffness go together", NULL);
    expect_error("cut_e2.ini", HEAD "[vary]\nslab.density = 100\n[derive]\nwl_strength_for_cut = 0.2, 0.1\n", 7,
                 "entry 2: 0.1 does not follow 0.2", NULL);
    expect_error("cut_e3.ini",
                 HEAD "[vary]\nslab.density = 100\n[derive]\nwl_strength_for_cut = 0.1\nwl_foundation_stiffness = 1e6\n"
                 "wl_strength_over_load = 2\n", 7, "derive.wl_strength_for_cut and derive.wl_strength_over_load (line 9)",
                 NULL);
    expect_error("cut_e4.ini", HEAD "[vary]\nslab.density = 100\n[derive]\nwl_foundation_stiffness = -1\n", 7,
                 "wl_foundation_stiffness = -1 is not a positive number", NULL);
}

static void test_parse_long_line(void **state)
{
    (void)state;
    char text[1024];
    int n = snprintf(text, sizeof text, HEAD "[vary]\nslab.density = 100");
    for (int k = 0; k < 60; k++) n += snprintf(text + n, sizeof text - (size_t)n, ", %d", 101 + k);
    snprintf(text + n, sizeof text - (size_t)n, "\n");
    expect_error("long.ini", text, 5, "line is longer than", NULL);
}

/* ---- keys ----------------------------------------------------------------- */

static void test_fnv_and_keys(void **state)
{
    (void)state;
    /* FNV-1a 64 reference vectors */
    assert_true(sweep_fnv1a(SWEEP_FNV_OFFSET, "", 0) == 0xcbf29ce484222325ULL);
    assert_true(sweep_fnv1a(SWEEP_FNV_OFFSET, "a", 1) == 0xaf63dc4c8601ec8cULL);
    assert_true(sweep_fnv1a(SWEEP_FNV_OFFSET, "foobar", 6) == 0x85944171f73967e8ULL);

    static Sweep s;
    SweepPlan plan;
    char err[ERRLEN], base[PATH_LEN];
    parse_expand("keys.ini",
                 "[sweep]\nname = k\nbase = params/pst_default.ini\n"
                 "[vary]\nslab.density = 100, 200, 100.0\n",
                 0, &s, &plan);
    snprintf(base, sizeof base, "%s/params/pst_default.ini", g_root);
    assert_int_equal(sweep_keys(&s, &plan, base, g_pst, err, sizeof err), 0);
    assert_true(plan.run[0].key != 0 && plan.run[0].key != plan.run[1].key);
    /* the key is of the text: 100 and 100.0 differ */
    assert_true(plan.run[0].key != plan.run[2].key);
    const uint64_t k0 = plan.run[0].key;
    assert_int_equal(sweep_keys(&s, &plan, base, g_pst, err, sizeof err), 0);
    assert_true(plan.run[0].key == k0);
    /* another scene file gives another key */
    char *other = tu_write_temp(g_dir, "other_scene.ini", "[slab]\ndensity = 250\n");
    assert_int_equal(sweep_keys(&s, &plan, other, g_pst, err, sizeof err), 0);
    assert_true(plan.run[0].key != k0);
    assert_int_not_equal(sweep_keys(&s, &plan, "/nonexistent.ini", g_pst, err, sizeof err), 0);
    tu_assert_contains(err, "/nonexistent.ini");
    unlink(other);
    free(other);
    sweep_plan_free(&plan);
}

/* Every shipped sweep file parses and expands (full and quick). */
static void test_shipped_files(void **state)
{
    (void)state;
    char dir[PATH_LEN];
    snprintf(dir, sizeof dir, "%s/params/sweeps", g_root);
    DIR *d = opendir(dir);
    assert_non_null(d);
    struct dirent *e;
    int files = 0;
    static Sweep s;
    while ((e = readdir(d)) != NULL) {
        size_t n = strlen(e->d_name);
        if (n < 5 || strcmp(e->d_name + n - 4, ".ini") != 0) continue;
        char path[2 * PATH_LEN], err[ERRLEN];
        snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
        int st = sweep_parse(&s, path, g_root, err, sizeof err);
        if (st) print_error("%s\n", err);
        assert_int_equal(st, 0);
        assert_true(s.measure[0] != '\0');
        for (int quick = 0; quick < 2; quick++) {
            SweepPlan plan;
            st = sweep_expand(&s, quick, &plan, err, sizeof err);
            if (st) print_error("%s\n", err);
            assert_int_equal(st, 0);
            assert_true(plan.n >= (quick ? 2 : 5));
            sweep_plan_free(&plan);
        }
        files++;
    }
    closedir(d);
    assert_true(files >= 15);
}

/* ---- the runner ----------------------------------------------------------- */

typedef struct {
    int status;
    char *err; /* what sweep_run wrote to stderr */
} Outcome;

/* sweep_run with stderr captured (o: the options besides bin/pst, the root
 * and the progress lines, which are set here). */
static Outcome run_sweep_opts(const char *file, SweepOptions o)
{
    char log[PATH_LEN];
    snprintf(log, sizeof log, "%s/stderr.txt", g_dir);
    const int saved = stderr_to(log);
    o.pst = g_pst;
    o.root = g_root;
    o.progress = 1;
    Outcome r;
    r.status = sweep_run(file, &o);
    stderr_restore(saved);
    r.err = slurp_file(log);
    assert_non_null(r.err);
    unlink(log);
    return r;
}

/* calibrator NULL: bin/pst. */
static Outcome run_sweep_with(const char *file, const char *out, int jobs, const char *const *sets, int n_sets,
                              const char *calibrator)
{
    SweepOptions o;
    memset(&o, 0, sizeof o);
    o.out_dir = out;
    o.jobs = jobs;
    o.sets = sets;
    o.n_sets = n_sets;
    o.calibrator = calibrator;
    return run_sweep_opts(file, o);
}

static Outcome run_sweep(const char *file, const char *out, int jobs) { return run_sweep_with(file, out, jobs, NULL, 0, NULL); }

/* Column col (0-based) of results.csv row `row` (0: the header). */
static void csv_cell(const char *csv, int row, int col, char *buf, size_t n)
{
    char line[2048];
    line_of(csv, row, line, sizeof line);
    const char *p = line;
    for (int c = 0; c < col; c++) {
        p = strchr(p, ',');
        assert_non_null(p);
        p++;
    }
    size_t len = strcspn(p, ",");
    if (len >= n) len = n - 1;
    memcpy(buf, p, len);
    buf[len] = '\0';
}

/* Index of the column named name in results.csv's header. */
static int csv_column(const char *csv, const char *name)
{
    char header[2048], cell[128];
    line_of(csv, 0, header, sizeof header);
    int cols = 1;
    for (const char *p = header; *p; p++) cols += *p == ',';
    for (int c = 0; c < cols; c++) {
        csv_cell(csv, 0, c, cell, sizeof cell);
        if (!strcmp(cell, name)) return c;
    }
    fail_msg("results.csv has no column %s", name);
    return -1;
}

/* Column `name` of every data row of DIR/results.csv, joined with spaces. */
static void csv_values(const char *out, const char *name, char *buf, size_t n)
{
    char path[PATH_LEN + 16];
    snprintf(path, sizeof path, "%s/results.csv", out);
    char *csv = slurp_file(path);
    assert_non_null(csv);
    buf[0] = '\0';
    const int rows = count_lines(csv), col = csv_column(csv, name);
    for (int r = 1; r < rows; r++) {
        char cell[512];
        csv_cell(csv, r, col, cell, sizeof cell);
        size_t len = strlen(buf);
        snprintf(buf + len, n - len, "%s%s", r > 1 ? " " : "", cell);
    }
    free(csv);
}

static void statuses(const char *out, char *buf, size_t n) { csv_values(out, "status", buf, n); }

static long mtime_ns(const char *path)
{
    struct stat st;
    if (stat(path, &st) != 0) return -1;
    return (long)st.st_mtim.tv_sec * 1000000000L + st.st_mtim.tv_nsec;
}

static void test_runner_skips_and_reruns(void **state)
{
    (void)state;
    char out[PATH_LEN], path[PATH_LEN + 64], st[256];
    snprintf(out, sizeof out, "%s/run_out", g_dir);
    remove_tree(out);
    char *file = write_sweep("tiny.ini", "[sweep]\nname = tiny\nbase = params/pst_default.ini\n"
                                         "measure = sigma_xx_max_pa\n" TINY_SET
                                         "[vary]\nslab.density = 200, 250, 300\n");
    Outcome r = run_sweep(file, out, 2);
    if (r.status) print_error("%s", r.err);
    assert_int_equal(r.status, 0);
    tu_assert_contains(r.err, "sweep tiny: 3 runs, 0 skipped (up to date), 0 failed, wall ");
    tu_assert_contains(r.err, "tiny-002 done in");
    free(r.err);

    snprintf(path, sizeof path, "%s/results.csv", out);
    char *csv = slurp_file(path);
    assert_non_null(csv);
    assert_int_equal(count_lines(csv), 4);
    char header[2048], cell[128];
    line_of(csv, 0, header, sizeof header);
    assert_string_equal(header,
                        "id,slab.density,critical_length_m,crack_speed_mps,crack_speed_wl_front_mps,outcome,"
                        "propagation_distance_m,sigma_xx_max_pa,beam_theory.sigma_xx_max_pa,"
                        "beam_theory.propagation_distance_m,collapse_height_m,elastic_wave_speed_mps,wl_front_end_time_s,"
                        "slab_fracture_x_m,slab_fracture_time_s,arrest_distance_m,arrest_time_s,wl_front_max_m,"
                        "wl_front_at_slab_fracture_m,status,"
                        "wl_compressive_strength_pa,message");
    csv_cell(csv, 2, 0, cell, sizeof cell);
    assert_string_equal(cell, "tiny-001");
    csv_cell(csv, 2, 1, cell, sizeof cell);
    assert_string_equal(cell, "250");
    csv_cell(csv, 2, 5, cell, sizeof cell);
    assert_true(!strcmp(cell, "END") || !strcmp(cell, "SF") || !strcmp(cell, "ARR") || !strcmp(cell, "NONE") ||
                !strcmp(cell, "nan"));
    /* elastic wave speed sqrt(E / rho) with the scene's E = 7.8 MPa */
    csv_cell(csv, 2, 11, cell, sizeof cell);
    tu_assert_close(strtod(cell, NULL), sqrt(7.8e6 / 250.0), 1e-6, 0.0);
    csv_cell(csv, 2, 8, cell, sizeof cell); /* beam theory, nested: not the top-level sigma_xx_max */
    char top[128];
    csv_cell(csv, 2, 7, top, sizeof top);
    assert_true(strtod(cell, NULL) > 0.0 && strcmp(cell, top) != 0);
    free(csv);
    statuses(out, st, sizeof st);
    assert_string_equal(st, "ok ok ok");
    snprintf(path, sizeof path, "%s/tiny-000/key.txt", out);
    char *key = slurp_file(path);
    assert_non_null(key);
    assert_int_equal(strlen(key), 17);
    free(key);
    snprintf(path, sizeof path, "%s/plan.txt", out);
    char *plan = slurp_file(path);
    assert_non_null(plan);
    tu_assert_contains(plan, "tiny-001 ");
    tu_assert_contains(plan, "--set 'slab.density=250'");
    free(plan);

    /* again: everything up to date */
    snprintf(path, sizeof path, "%s/tiny-001/summary.json", out);
    const long t1 = mtime_ns(path);
    r = run_sweep(file, out, 2);
    assert_int_equal(r.status, 0);
    tu_assert_contains(r.err, "sweep tiny: 3 runs, 3 skipped (up to date), 0 failed");
    free(r.err);
    assert_true(mtime_ns(path) == t1);
    statuses(out, st, sizeof st);
    assert_string_equal(st, "skipped skipped skipped");

    /* a deleted key.txt: that run only */
    snprintf(path, sizeof path, "%s/tiny-001/key.txt", out);
    assert_int_equal(unlink(path), 0);
    r = run_sweep(file, out, 2);
    assert_int_equal(r.status, 0);
    tu_assert_contains(r.err, "sweep tiny: 3 runs, 2 skipped (up to date), 0 failed");
    free(r.err);
    statuses(out, st, sizeof st);
    assert_string_equal(st, "skipped ok skipped");

    /* a changed value: that run only (same id, another key) */
    free(file);
    file = write_sweep("tiny.ini", "[sweep]\nname = tiny\nbase = params/pst_default.ini\n" TINY_SET
                                   "[vary]\nslab.density = 200, 250, 280\n");
    r = run_sweep(file, out, 2);
    assert_int_equal(r.status, 0);
    tu_assert_contains(r.err, "sweep tiny: 3 runs, 2 skipped (up to date), 0 failed");
    free(r.err);
    statuses(out, st, sizeof st);
    assert_string_equal(st, "skipped skipped ok");
    snprintf(path, sizeof path, "%s/results.csv", out);
    csv = slurp_file(path);
    csv_cell(csv, 3, 1, cell, sizeof cell);
    assert_string_equal(cell, "280");
    free(csv);
    /* a changed fixed value ([set]) makes every run stale */
    free(file);
    file = write_sweep("tiny.ini", "[sweep]\nname = tiny\nbase = params/pst_default.ini\n" TINY_SET
                                   "saw.speed = 3\n[vary]\nslab.density = 200, 250, 280\n");
    r = run_sweep(file, out, 3);
    assert_int_equal(r.status, 0);
    tu_assert_contains(r.err, "sweep tiny: 3 runs, 0 skipped (up to date), 0 failed");
    free(r.err);
    unlink(file);
    free(file);
    remove_tree(out);
}

static void test_runner_failed_run(void **state)
{
    (void)state;
    char out[PATH_LEN], path[PATH_LEN + 64], st[256];
    snprintf(out, sizeof out, "%s/fail_out", g_dir);
    remove_tree(out);
    /* E = 2e5 Pa is in the key's range but below k_n / (pi r): bin/pst exits 2 */
    char *file = write_sweep("fail.ini", "[sweep]\nname = bad\nbase = params/pst_default.ini\n" TINY_SET
                                         "[vary]\nslab.youngs_modulus = 2e5, 7.8e6, 8e6\n");
    Outcome r = run_sweep(file, out, 1);
    assert_int_equal(r.status, 1);
    tu_assert_contains(r.err, "run bad-000 failed (exit status 2)");
    tu_assert_contains(r.err, "slab.youngs_modulus");
    tu_assert_contains(r.err, "sweep bad: 3 runs, 0 skipped (up to date), 1 failed");
    free(r.err);
    statuses(out, st, sizeof st);
    assert_string_equal(st, "failed ok ok");
    snprintf(path, sizeof path, "%s/bad-000/key.txt", out);
    assert_int_equal(access(path, F_OK), -1);
    /* the failed run is retried, the others skipped */
    r = run_sweep(file, out, 2);
    assert_int_equal(r.status, 1);
    tu_assert_contains(r.err, "sweep bad: 3 runs, 2 skipped (up to date), 1 failed");
    free(r.err);
    statuses(out, st, sizeof st);
    assert_string_equal(st, "failed skipped skipped");
    unlink(file);
    free(file);
    remove_tree(out);
}

/* pst sweep --set is part of each run's key; a bad one runs nothing. */
static void test_runner_extra_sets(void **state)
{
    (void)state;
    char out[PATH_LEN], path[PATH_LEN + 64], st[256];
    snprintf(out, sizeof out, "%s/extra_out", g_dir);
    remove_tree(out);
    char *file = write_sweep("extra_run.ini", "[sweep]\nname = xs\nbase = params/pst_default.ini\n" TINY_SET
                                              "[vary]\nslab.density = 200, 250\n");
    const char *speed2[] = { "saw.speed=2" }, *speed3[] = { "saw.speed=3" }, *typo[] = { "saw.sped=3" };
    Outcome r = run_sweep_with(file, out, 2, speed2, 1, NULL);
    if (r.status) print_error("%s", r.err);
    assert_int_equal(r.status, 0);
    free(r.err);
    snprintf(path, sizeof path, "%s/plan.txt", out);
    char *plan = slurp_file(path);
    assert_non_null(plan);
    tu_assert_contains(plan, "--set 'slab.density=250' --set 'saw.speed=2'\n");
    free(plan);
    r = run_sweep_with(file, out, 2, speed2, 1, NULL);
    tu_assert_contains(r.err, "sweep xs: 2 runs, 2 skipped (up to date), 0 failed");
    free(r.err);
    /* another --set value: every run stale */
    r = run_sweep_with(file, out, 2, speed3, 1, NULL);
    assert_int_equal(r.status, 0);
    tu_assert_contains(r.err, "sweep xs: 2 runs, 0 skipped (up to date), 0 failed");
    free(r.err);
    statuses(out, st, sizeof st);
    assert_string_equal(st, "ok ok");
    /* an unknown key: exit 2 naming the option, nothing run */
    remove_tree(out);
    r = run_sweep_with(file, out, 2, typo, 1, NULL);
    assert_int_equal(r.status, 2);
    tu_assert_contains(r.err, "pst: error: --set saw.sped=3: unknown key 'sped' in section [saw]");
    free(r.err);
    assert_int_equal(access(out, F_OK), -1);
    unlink(file);
    free(file);
}

/* A real calibration on a tiny scene (saw at 5 m/s, tolerance 0.5: about 6
 * trial cuts, 2 s): its sigma_c^WL is appended to both runs' lists, which
 * differ only in an ignored key and so share it; run again, it is skipped. */
static void test_runner_calibration(void **state)
{
    (void)state;
    char out[PATH_LEN], path[PATH_LEN + 64], wl[256], want[256];
    snprintf(out, sizeof out, "%s/cal_out", g_dir);
    remove_tree(out);
    char *file = write_sweep("cal.ini", "[sweep]\nname = cal\nbase = params/pst_default.ini\n"
                                        "calibrate_critical_length = 0.05\ncalibrate_tolerance = 0.5\n"
                                        "calibrate_ignore = slab.tensile_strength\n" TINY_SET "saw.speed = 5\n"
                                        "[vary]\nslab.tensile_strength = inf, 1e4\n");
    Outcome r = run_sweep(file, out, 2);
    if (r.status) print_error("%s", r.err);
    assert_int_equal(r.status, 0);
    tu_assert_contains(r.err, "sweep cal: 1 calibrations, 0 skipped (up to date), 0 failed");
    tu_assert_contains(r.err, "sweep cal: 2 runs, 0 skipped (up to date), 0 failed");
    free(r.err);
    csv_values(out, "wl_compressive_strength_pa", wl, sizeof wl);
    const double sigma = strtod(wl, NULL);
    /* inside the start bracket [min(0.2 sigma_c, rho g D), max(5 sigma_c, 10 rho g D)]
     * (docs/MODEL.md section 13), rho g D of the 4 cm slab: 250 x 9.81 x 0.04 Pa */
    const double load = 250.0 * 9.81 * 0.04;
    assert_true(sigma >= fmin(0.2 * 750.0, load) && sigma <= fmax(5.0 * 750.0, 10.0 * load));
    char value[64];
    snprintf(value, sizeof value, "%.63s", wl);
    *strchr(value, ' ') = '\0';
    snprintf(want, sizeof want, "%s %s", value, value);
    assert_string_equal(wl, want);
    /* both runs got it, last in their list; the calibration saw neither sigma_t */
    snprintf(path, sizeof path, "%s/plan.txt", out);
    char *plan = slurp_file(path);
    assert_non_null(plan);
    snprintf(want, sizeof want, "--set 'saw.speed=5' --set 'slab.tensile_strength=inf' "
                                "--set 'weak_layer.compressive_strength=%s'\n", value);
    tu_assert_contains(plan, want);
    snprintf(want, sizeof want, "--set 'slab.tensile_strength=1e4' --set 'weak_layer.compressive_strength=%s'\n", value);
    tu_assert_contains(plan, want);
    tu_assert_contains(plan, "calibrate critical-length ");
    tu_assert_contains(plan, "--target 0.05 --tolerance 0.5 --threads 1 ");
    tu_assert_contains(plan, "--set 'saw.speed=5'\n# id key command\n");
    free(plan);
    /* again: the calibration and the runs are up to date */
    r = run_sweep(file, out, 2);
    assert_int_equal(r.status, 0);
    tu_assert_contains(r.err, "sweep cal: 1 calibrations, 1 skipped (up to date), 0 failed");
    tu_assert_contains(r.err, "sweep cal: 2 runs, 2 skipped (up to date), 0 failed");
    free(r.err);
    csv_values(out, "wl_compressive_strength_pa", wl, sizeof wl);
    snprintf(want, sizeof want, "%s %s", value, value);
    assert_string_equal(wl, want);
    unlink(file);
    free(file);
    remove_tree(out);
}

/* A fake `pst calibrate critical-length` (SweepOptions.calibrator): logs its
 * arguments to calls.txt beside it, fails as bin/pst does when the target is
 * not bracketed for slab.density = 300, else prints 812.5 Pa. */
static const char FAKE_CALIBRATOR[] =
    "#!/bin/sh\n"
    "echo \"$*\" >> \"$(dirname \"$0\")/calls.txt\"\n"
    "for a in \"$@\"; do\n"
    "  case \"$a\" in slab.density=300)\n"
    "    echo 'pst: error: fake: a_c = 0.400 m at sigma_c^WL = 150 Pa and 0.900 m at 3750 Pa do not bracket the target 0.150 m' >&2\n"
    "    exit 3;;\n"
    "  esac\n"
    "done\n"
    "printf '{\\n  \"compressive_strength_pa\": 812.5,\\n  \"runs\": 1\\n}\\n'\n";

static int file_lines(const char *path)
{
    char *text = slurp_file(path);
    int n = text ? count_lines(text) : 0;
    free(text);
    return n;
}

/* 6 runs, 3 calibrations (sigma_t ignored); the one for rho = 300 fails:
 * its 2 runs fail with its message, the 4 others complete. */
static void test_runner_failed_calibration(void **state)
{
    (void)state;
    char out[PATH_LEN], fake[PATH_LEN], calls[PATH_LEN], buf[2048];
    snprintf(out, sizeof out, "%s/fakecal_out", g_dir);
    remove_tree(out);
    snprintf(fake, sizeof fake, "%s/fakecal/pst", g_dir);
    snprintf(calls, sizeof calls, "%s/fakecal/calls.txt", g_dir);
    snprintf(buf, sizeof buf, "%s/fakecal", g_dir);
    mkdir(buf, 0777);
    unlink(calls);
    free(write_sweep("fakecal/pst", FAKE_CALIBRATOR));
    assert_int_equal(chmod(fake, 0755), 0);
    char *file = write_sweep("fakecal.ini", "[sweep]\nname = fc\nbase = params/pst_default.ini\n"
                                            "calibrate_critical_length = 0.15\n"
                                            "calibrate_ignore = slab.tensile_strength\n" TINY_SET
                                            "[vary]\nslab.density = 200, 300, 250\nslab.tensile_strength = inf, 1e4\n");
    for (int pass = 0; pass < 2; pass++) {
        Outcome r = run_sweep_with(file, out, 2, NULL, 0, fake);
        assert_int_equal(r.status, 1);
        tu_assert_contains(r.err, "sweep fc: 3 calibrations, ");
        tu_assert_contains(r.err, pass ? "2 skipped (up to date), 1 failed" : "0 skipped (up to date), 1 failed");
        free(r.err);
        /* first pass: 3 calibrations; second: only the failed one again */
        assert_int_equal(file_lines(calls), pass ? 4 : 3);
        statuses(out, buf, sizeof buf);
        assert_string_equal(buf, pass ? "skipped skipped failed failed skipped skipped" : "ok ok failed failed ok ok");
        csv_values(out, "wl_compressive_strength_pa", buf, sizeof buf);
        assert_string_equal(buf, "812.5 812.5 nan nan 812.5 812.5");
        csv_values(out, "message", buf, sizeof buf);
        tu_assert_contains(buf, "calibration ");
        tu_assert_contains(buf, " failed: exit status 3: pst: error: fake: a_c = 0.400 m at sigma_c^WL = 150 Pa "
                                "and 0.900 m at 3750 Pa do not bracket the target 0.150 m");
        assert_int_equal(buf[0], ' '); /* the first run (ok) has no message */
    }
    char *text = slurp_file(calls);
    tu_assert_contains(text, "calibrate critical-length ");
    tu_assert_contains(text, " --target 0.15 --tolerance 0.02 --threads 1 ");
    assert_null(strstr(text, "tensile_strength"));
    free(text);
    unlink(file);
    free(file);
    remove_tree(out);
}

static void test_runner_bad_input(void **state)
{
    (void)state;
    char out[PATH_LEN];
    snprintf(out, sizeof out, "%s/bad_out", g_dir);
    char *file = write_sweep("badin.ini", HEAD "[vary]\nslab.density = 5000\n");
    Outcome r = run_sweep(file, out, 1);
    assert_int_equal(r.status, 2);
    tu_assert_contains(r.err, "pst: error: ");
    tu_assert_contains(r.err, "slab.density = 5000 is out of range");
    free(r.err);
    assert_int_equal(access(out, F_OK), -1); /* nothing written */
    unlink(file);
    free(file);
}

static void test_cli_errors(void **state)
{
    (void)state;
    char *argv1[] = { "pst", "sweep", NULL };
    char *argv2[] = { "pst", "sweep", "x.ini", "--jobs", "0", NULL };
    char *argv3[] = { "pst", "sweep", "x.ini", "--bogus", NULL };
    char *argv4[] = { "pst", "sweep", "/nonexistent/x.ini", NULL };
    char *argv5[] = { "pst", "sweep", "x.ini", "--set", NULL };
    const int saved = stderr_to("/dev/null");
    const int s1 = sweep_main(2, argv1), s2 = sweep_main(5, argv2), s3 = sweep_main(4, argv3);
    const int s5 = sweep_main(4, argv5);
    stderr_restore(saved);
    assert_int_equal(s1, 2);
    assert_int_equal(s2, 2);
    assert_int_equal(s3, 2);
    assert_int_equal(s5, 2);
    (void)argv4; /* needs bin/pst next to the test binary: covered by sweep_run with o.pst */
}

/* ---- other engines: --emit, --job, --gather --------------------------------- */

/* sweep_run in mode (SWEEP_EMIT_PARALLEL, ...) on file, out as its directory. */
static Outcome run_mode(const char *file, const char *out, int mode, int jobs)
{
    SweepOptions o;
    memset(&o, 0, sizeof o);
    o.out_dir = out;
    o.jobs = jobs;
    o.mode = mode;
    return run_sweep_opts(file, o);
}

static char *read_in(const char *dir, const char *name)
{
    char path[PATH_LEN + 64];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    char *text = slurp_file(path);
    if (!text) fail_msg("%s is missing", path);
    return text;
}

/* The hint --emit prints to collect the jobs repeats every option that
 * shapes the plan (--quick, --set): a --gather without --quick would gather
 * the full sweep's runs into the results.csv of the quick ones.  Emitting
 * runs nothing (the calibration and both runs are pending). */
static void test_emit_hint(void **state)
{
    (void)state;
    char file[PATH_LEN], par[PATH_LEN];
    snprintf(file, sizeof file, "%s/tests/data/sweep_engines.ini", g_root);
    snprintf(par, sizeof par, "%s/engines_hint", g_dir);
    static const char *const sets[] = {"saw.speed=4"};
    SweepOptions o;
    memset(&o, 0, sizeof o);
    o.out_dir = par;
    o.mode = SWEEP_EMIT_PARALLEL;
    o.quick = 1;
    o.sets = sets;
    o.n_sets = 1;
    Outcome r = run_sweep_opts(file, o);
    assert_int_equal(r.status, 0);
    print_message("    %s", r.err);
    tu_assert_contains(r.err, "3 jobs not up to date");
    const char *then = strstr(r.err, "; then ");
    assert_non_null(then);
    tu_assert_contains(then, " --quick --set 'saw.speed=4' --gather)\n");
    tu_assert_contains(then, "/engines_hint' --quick"); /* --out DIR before them */
    char *jobs = read_in(par, "jobs.txt");
    tu_assert_contains(jobs, " --quick --set 'saw.speed=4' --job engines-000\n"); /* the jobs' own options */
    free(jobs);
    free(r.err);
    remove_tree(par);
}

/* tests/data/sweep_engines.ini (a real calibration and two runs): run here,
 * then emitted for GNU parallel, run by `parallel` for real and gathered:
 * results.csv is the same byte for byte.  Gathering again changes nothing, a
 * second emit finds nothing to do, and a gather of a directory where nothing
 * ran lists the missing runs (status 1). */
static void test_emit_parallel(void **state)
{
    (void)state;
    char file[PATH_LEN], local[PATH_LEN], par[PATH_LEN], cmd[3 * PATH_LEN];
    snprintf(file, sizeof file, "%s/tests/data/sweep_engines.ini", g_root);
    snprintf(local, sizeof local, "%s/engines_local", g_dir);
    snprintf(par, sizeof par, "%s/engines_parallel", g_dir);
    Outcome r = run_sweep(file, local, 2);
    if (r.status) print_error("%s", r.err);
    assert_int_equal(r.status, 0);
    free(r.err);
    r = run_mode(file, par, SWEEP_GATHER, 0);
    assert_int_equal(r.status, 1);
    tu_assert_contains(r.err, "gathered 2 runs: 0 done, 0 failed, 2 missing");
    tu_assert_contains(r.err, "missing: engines-000 engines-001");
    free(r.err);
    r = run_mode(file, par, SWEEP_EMIT_PARALLEL, 0);
    assert_int_equal(r.status, 0);
    tu_assert_contains(r.err, "3 jobs not up to date");
    free(r.err);
    char *jobs = read_in(par, "jobs.txt");
    assert_int_equal(count_lines(jobs), 3);
    tu_assert_contains(jobs, "--job calibration-"); /* first, then the runs */
    assert_true(strstr(jobs, "--job calibration-") < strstr(jobs, "--job engines-000\n"));
    free(jobs);
    snprintf(cmd, sizeof cmd, "cd '%s' && parallel --will-cite -j 2 < jobs.txt >parallel.log 2>&1", par);
    assert_int_equal(system(cmd), 0);
    for (int k = 0; k < 2; k++) {
        r = run_mode(file, par, SWEEP_GATHER, 0);
        assert_int_equal(r.status, 0);
        tu_assert_contains(r.err, "gathered 2 runs: 2 done, 0 failed, 0 missing");
        free(r.err);
        char *a = read_in(local, "results.csv"), *b = read_in(par, "results.csv");
        assert_string_equal(a, b);
        free(a);
        free(b);
    }
    r = run_mode(file, par, SWEEP_EMIT_PARALLEL, 0);
    tu_assert_contains(r.err, "0 jobs not up to date");
    free(r.err);
    remove_tree(local);
    remove_tree(par);
}

/* --emit slurm: the calibrations and the runs as two arrays with the throttle,
 * submit.sh chaining them with afterok; a run that failed (its failed.txt)
 * is reported by --gather with its message and emitted again alone. */
static void test_emit_slurm(void **state)
{
    (void)state;
    char file[PATH_LEN], out[PATH_LEN], slurm[PATH_LEN + 16], path[PATH_LEN + 64];
    snprintf(file, sizeof file, "%s/tests/data/sweep_engines.ini", g_root);
    snprintf(out, sizeof out, "%s/engines_slurm", g_dir);
    snprintf(slurm, sizeof slurm, "%s/slurm", out);
    Outcome r = run_mode(file, out, SWEEP_EMIT_SLURM, 3);
    assert_int_equal(r.status, 0);
    free(r.err);
    char *runs = read_in(slurm, "runs.sbatch"), *cal = read_in(slurm, "calibrations.sbatch");
    char *submit = read_in(slurm, "submit.sh"), *ids = read_in(slurm, "runs.txt");
    tu_assert_contains(runs, "#SBATCH --array=0-1%3\n");
    tu_assert_contains(cal, "#SBATCH --array=0%3\n");
    tu_assert_contains(runs, "#SBATCH --time=0-00:");
    tu_assert_contains(runs, "#SBATCH --mem=");
    tu_assert_contains(runs, "--job \"$id\"\n");
    tu_assert_contains(submit, "sbatch --parsable --dependency=afterok:\"$cal\" runs.sbatch\n");
    assert_string_equal(ids, "engines-000\nengines-001\n");
    free(runs);
    free(cal);
    free(submit);
    free(ids);
    /* the calibration done and run 0 failed elsewhere: only run 0 is pending */
    SweepOptions o;
    memset(&o, 0, sizeof o);
    o.out_dir = out;
    o.mode = SWEEP_JOB;
    o.job = "engines-001";
    r = run_sweep_opts(file, o);
    assert_int_equal(r.status, 0); /* computes the calibration it needs first */
    free(r.err);
    snprintf(path, sizeof path, "%s/engines-000", out);
    mkdir(path, 0777);
    free(tu_write_temp(path, "failed.txt", "failed (exit status 3): pst: something broke\n"));
    r = run_mode(file, out, SWEEP_GATHER, 0);
    assert_int_equal(r.status, 1);
    tu_assert_contains(r.err, "1 done, 1 failed, 0 missing");
    tu_assert_contains(r.err, "failed: engines-000");
    free(r.err);
    char *csv = read_in(out, "results.csv");
    tu_assert_contains(csv, ",failed,");
    tu_assert_contains(csv, "failed (exit status 3): pst: something broke");
    free(csv);
    r = run_mode(file, out, SWEEP_EMIT_SLURM, 0);
    free(r.err);
    runs = read_in(slurm, "runs.sbatch");
    tu_assert_contains(runs, "#SBATCH --array=0%32\n"); /* the default throttle */
    free(runs);
    snprintf(path, sizeof path, "%s/calibrations.sbatch", slurm);
    assert_int_equal(access(path, F_OK), -1); /* nothing left to calibrate */
    /* an edited or truncated record is refused (exit 2, the file named), never misread */
    char run1[PATH_LEN + 32];
    snprintf(run1, sizeof run1, "%s/engines-001", out);
    char *summary = read_in(run1, "summary.json");
    const size_t half = strlen(summary) / 2;
    summary[half] = '\0';
    free(tu_write_temp(run1, "summary.json", summary));
    r = run_mode(file, out, SWEEP_GATHER, 0);
    assert_int_equal(r.status, 2);
    tu_assert_contains(r.err, "engines-001/summary.json: line ");
    free(r.err);
    free(tu_write_temp(run1, "summary.json", "{\"program\": \"snowdem pst\", \"analysis\": {\"critical_length_m\": \"0.1\"}}"));
    r = run_mode(file, out, SWEEP_GATHER, 0);
    assert_int_equal(r.status, 2);
    tu_assert_contains(r.err, "analysis.critical_length_m: expected a number or null, found a string \"0.1\"");
    free(r.err);
    free(summary);
    /* a calibration file that is not one: refused, not recomputed over */
    snprintf(path, sizeof path, "%s/calibration", out);
    DIR *d = opendir(path);
    assert_non_null(d);
    struct dirent *e;
    char name[256] = "";
    while ((e = readdir(d)) != NULL)
        if (strstr(e->d_name, ".json")) snprintf(name, sizeof name, "%s", e->d_name);
    closedir(d);
    assert_true(name[0] != '\0');
    free(tu_write_temp(path, name, "{\"compressive_strength_pa\": -5}"));
    r = run_mode(file, out, SWEEP_GATHER, 0);
    assert_int_equal(r.status, 2);
    tu_assert_contains(r.err, "compressive_strength_pa: expected a positive number");
    free(r.err);
    r = run_sweep(file, out, 1);
    assert_int_equal(r.status, 2);
    tu_assert_contains(r.err, "(delete it to recompute)");
    free(r.err);
    remove_tree(out);
}

/* ---- main ----------------------------------------------------------------- */

int main(void)
{
    if (find_pst("test_sweep", 1, g_root, sizeof g_root, g_pst, sizeof g_pst)) return 1;
    g_dir = make_temp_dir("sweep");
    if (!g_dir) return 1;
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_expand_one_key),
        cmocka_unit_test(test_crlf_and_bom),
        cmocka_unit_test(test_expand_grid),
        cmocka_unit_test(test_quick_stride),
        cmocka_unit_test(test_derive_from_density),
        cmocka_unit_test(test_derive_thickness_table),
        cmocka_unit_test(test_derive_wl_strength),
        cmocka_unit_test(test_derive_strength_for_cut),
        cmocka_unit_test(test_extra_sets),
        cmocka_unit_test(test_calibration_keys),
        cmocka_unit_test(test_parse_errors),
        cmocka_unit_test(test_parse_long_line),
        cmocka_unit_test(test_fnv_and_keys),
        cmocka_unit_test(test_shipped_files),
        cmocka_unit_test(test_runner_skips_and_reruns),
        cmocka_unit_test(test_runner_failed_run),
        cmocka_unit_test(test_runner_extra_sets),
        cmocka_unit_test(test_runner_calibration),
        cmocka_unit_test(test_runner_failed_calibration),
        cmocka_unit_test(test_runner_bad_input),
        cmocka_unit_test(test_cli_errors),
        cmocka_unit_test(test_emit_hint),
        cmocka_unit_test(test_emit_parallel),
        cmocka_unit_test(test_emit_slurm),
    };
    int failed = cmocka_run_group_tests_name("sweep", tests, NULL, NULL);
    remove_tree(g_dir);
    return failed;
}
