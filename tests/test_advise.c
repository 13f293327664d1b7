/* test_advise.c -- unit tests of src/advise/ (`pst advise`).
 *
 * Covers, on the synthetic table tests/data/advise_small.csv (slopes 0 and
 * 20 deg, densities 100, 200, 300 kg/m^3, thicknesses 0.2, 0.4 m; l* chosen
 * for hand calculation, crack speed = rho/10 (+5 m/s at 20 deg)):
 *   - reading: grid sizes, meta lines, columns found by name in another
 *     order, an extra column ignored;
 *   - the query: l* at a grid point (one corner even next to an END point),
 *     at a cell centre, off centre, between two slopes, against hand-computed
 *     values; crack speed and a_c interpolated, a_c void where a corner has
 *     nan; regimes END and BOUNDARY with the simulated column;
 *   - the recommended column length l* + max(0.3 m, 0.25 l*), rounded up to
 *     0.1 m;
 *   - every out-of-range input (density, thickness, slope, below and above,
 *     and NaN): the option, the value and the range named, no answer;
 *   - malformed tables (missing point, duplicate, bad outcome, missing
 *     column, non-number, field count, l* against outcome, bad meta, no
 *     file): one message naming file and line;
 *   - the command line in-process (advise_run with a FILE* for the answer):
 *     text and JSON answers, bad input with exit status 2, a missing default
 *     table naming `make advise-table`;
 *   - --simulate on tiny real runs of bin/pst ($SNOWDEM_ROOT, default "."):
 *     the --set values of the table's convention reach the run (E, sigma_t
 *     from density, sigma_c^WL = K rho g D cos psi), an END without
 *     --column-length is rerun once at twice the column, a point the scene
 *     refuses exits 2.
 */
#include "testutil.h"

#include "advise.h"
#include "jsonio.h"
#include "sweep.h"

#include <fcntl.h>
#include <math.h>
#include <sys/stat.h>
#include <unistd.h>

#include "jsontest.h"

#define PATH_LEN 4096
#include "fsutil.h"
#include "child.h"

#define ERRLEN 2048

static char g_root[PATH_LEN - 128]; /* repository root (absolute) */
static char g_pst[PATH_LEN];        /* bin/pst */
static char g_table[PATH_LEN];      /* tests/data/advise_small.csv */
static char *g_dir;                 /* mkdtemp directory */

/* ---- helpers -------------------------------------------------------------- */

static void read_small(AdviseTable *t)
{
    char err[ERRLEN] = "";
    int st = advise_table_read(g_table, t, err, sizeof err);
    if (st) print_error("%s\n", err);
    assert_int_equal(st, 0);
}

static Advice query_ok(double rho, double D, double psi)
{
    AdviseTable t;
    Advice a;
    char err[ERRLEN] = "";
    read_small(&t);
    int st = advise_query(&t, rho, D, psi, &a, err, sizeof err);
    if (st) print_error("%s\n", err);
    assert_int_equal(st, 0);
    advise_table_free(&t);
    return a;
}

/* A table text from the documented header and the given rows, read back:
 * returns advise_table_read's status and its message in err. */
static int read_text(const char *name, const char *text, char *err)
{
    char *path = tu_write_temp(g_dir, name, text);
    AdviseTable t;
    err[0] = '\0';
    int st = advise_table_read(path, &t, err, ERRLEN);
    if (!st) advise_table_free(&t);
    free(path);
    return st;
}

#define HEADER \
    "slope_deg,density_kg_m3,thickness_m,outcome,propagation_distance_m,crack_speed_mps,critical_length_m,column_length_m\n"

/* Runs advise_run on argv (argv[1] = "advise"); the answer and stderr go to
 * out[] and errout[] (each at least 16 kB, NUL-terminated). */
static int run_cli(int argc, char **argv, const char *pst, char *out, char *errout)
{
    FILE *f = tmpfile();
    assert_non_null(f);
    char errpath[PATH_LEN + 16];
    snprintf(errpath, sizeof errpath, "%s/stderr.txt", g_dir);
    int saved = stderr_to(errpath);
    int status = advise_run(argc, argv, f, pst);
    stderr_restore(saved);
    rewind(f);
    size_t n = fread(out, 1, 16383, f);
    out[n] = '\0';
    fclose(f);
    char *e = slurp_file(errpath);
    assert_non_null(e);
    snprintf(errout, 16384, "%s", e);
    free(e);
    return status;
}

/* ---- reading -------------------------------------------------------------- */

static void test_read_small(void **state)
{
    (void)state;
    AdviseTable t;
    read_small(&t);
    assert_int_equal(t.n_slope, 2);
    assert_int_equal(t.n_rho, 3);
    assert_int_equal(t.n_d, 2);
    assert_true(t.slope_deg[0] == 0.0 && t.slope_deg[1] == 20.0);
    assert_true(t.density_kg_m3[0] == 100.0 && t.density_kg_m3[2] == 300.0);
    assert_true(t.thickness_m[0] == 0.2 && t.thickness_m[1] == 0.4);
    assert_string_equal(t.base, "params/advise/base.ini");
    assert_true(t.wl_strength_over_load == 2.96);
    assert_true(t.column_length_m == 3.0);
    advise_table_free(&t);
}

/* ---- the query ------------------------------------------------------------ */

static void test_grid_point(void **state)
{
    (void)state;
    /* (200, 0.4, 0) is SF next to the END point (300, 0.4, 0): one corner */
    Advice a = query_ok(200, 0.4, 0);
    assert_int_equal(a.regime, ADVISE_SF);
    assert_int_equal(a.n_corner, 1);
    tu_assert_close(a.l_star_m, 1.6, 0, 1e-12);
    tu_assert_close(a.min_column_length_m, 1.6, 0, 1e-12);
    tu_assert_close(a.recommended_column_length_m, 2.0, 0, 1e-12); /* 1.6 + 0.4 */
    tu_assert_close(a.crack_speed_mps, 20.0, 0, 1e-12);
    assert_true(isnan(a.longer_than_m));
}

static void test_cell_centre(void **state)
{
    (void)state;
    Advice a = query_ok(150, 0.3, 0);
    assert_int_equal(a.regime, ADVISE_SF);
    assert_int_equal(a.n_corner, 4);
    tu_assert_close(a.l_star_m, (0.4 + 0.8 + 0.6 + 1.6) / 4, 0, 1e-12); /* 0.85 */
    tu_assert_close(a.recommended_column_length_m, 1.2, 0, 1e-12);     /* 0.85 + 0.3 = 1.15 */
    tu_assert_close(a.crack_speed_mps, 15.0, 0, 1e-12);
    tu_assert_close(a.critical_length_m, 0.1, 0, 1e-12);
    for (int k = 0; k < 4; k++) tu_assert_close(a.corner_weight[k], 0.25, 0, 1e-12);
}

static void test_off_centre(void **state)
{
    (void)state;
    /* rho 125: 3/4 of 100, 1/4 of 200; D 0.35: 1/4 of 0.2, 3/4 of 0.4 */
    Advice a = query_ok(125, 0.35, 0);
    double want = 0.4 * 0.1875 + 0.8 * 0.5625 + 0.6 * 0.0625 + 1.6 * 0.1875; /* 0.8625 */
    tu_assert_close(a.l_star_m, want, 0, 1e-12);
    tu_assert_close(a.l_star_m, 0.8625, 0, 1e-12);
    tu_assert_close(a.crack_speed_mps, 12.5, 0, 1e-12);
    tu_assert_close(a.recommended_column_length_m, 1.2, 0, 1e-12); /* 1.1625 */
}

static void test_between_slopes(void **state)
{
    (void)state;
    /* centre l* 0.85 at 0 deg, (0.6 + 1.0 + 0.8 + 2.0) / 4 = 1.1 at 20 deg; psi 5: 1/4 of the way */
    Advice a = query_ok(150, 0.3, 5);
    assert_int_equal(a.regime, ADVISE_SF);
    assert_int_equal(a.n_corner, 8);
    tu_assert_close(a.l_star_m, 0.75 * 0.85 + 0.25 * 1.1, 0, 1e-12); /* 0.9125 */
    tu_assert_close(a.crack_speed_mps, 15.0 + 0.25 * 5.0, 0, 1e-12);
    tu_assert_close(a.recommended_column_length_m, 1.3, 0, 1e-12); /* 1.2125 */
    double sum = 0.0;
    for (int k = 0; k < a.n_corner; k++) sum += a.corner_weight[k];
    tu_assert_close(sum, 1.0, 0, 1e-12);
}

static void test_regime_end(void **state)
{
    (void)state;
    Advice a = query_ok(300, 0.3, 20); /* both corners END */
    assert_int_equal(a.regime, ADVISE_END);
    assert_int_equal(a.n_corner, 2);
    assert_int_equal(a.n_corner_sf, 0);
    assert_true(isnan(a.l_star_m));
    assert_true(isnan(a.recommended_column_length_m));
    tu_assert_close(a.longer_than_m, 3.0, 0, 0);
    tu_assert_close(a.crack_speed_mps, 35.0, 0, 1e-12);
}

static void test_regime_boundary(void **state)
{
    (void)state;
    Advice a = query_ok(250, 0.3, 0); /* 200/0.2, 200/0.4, 300/0.2 SF; 300/0.4 END */
    assert_int_equal(a.regime, ADVISE_BOUNDARY);
    assert_int_equal(a.n_corner, 4);
    assert_int_equal(a.n_corner_sf, 3);
    tu_assert_close(a.l_star_m, 1.6, 0, 1e-12); /* the largest l* of the SF corners */
    tu_assert_close(a.longer_than_m, 3.0, 0, 0);
    assert_true(isnan(a.recommended_column_length_m));
    assert_true(isnan(a.critical_length_m)); /* nan at the END corner */
    tu_assert_close(a.crack_speed_mps, 25.0, 0, 1e-12);
}

static void test_recommended_rounding(void **state)
{
    (void)state;
    static const double cases[][2] = {
        { 0.4, 0.7 },   /* 0.4 + 0.3 is 0.70000000000000007: must stay 0.7 */
        { 0.05, 0.4 },  /* 0.35 up to 0.4 */
        { 1.2, 1.5 },   /* 0.25 l* = 0.3: both margins agree */
        { 1.21, 1.6 },  /* 1.5125 up */
        { 1.6, 2.0 },
        { 2.0, 2.5 },
        { 0.91, 1.3 },  /* 1.21 up */
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++)
        tu_assert_close(advise_recommended_column_length(cases[k][0]), cases[k][1], 0, 1e-12);
}

static void test_out_of_range(void **state)
{
    (void)state;
    static const struct {
        double rho, D, psi;
        const char *want[3];
    } cases[] = {
        { 99, 0.3, 0, { "--density 99", "100 .. 300 kg/m^3", "advise_small.csv" } },
        { 301, 0.3, 0, { "--density 301", "100 .. 300 kg/m^3", "no extrapolation" } },
        { 150, 0.19, 0, { "--thickness 0.19", "0.2 .. 0.4 m", "advise_small.csv" } },
        { 150, 0.41, 0, { "--thickness 0.41", "0.2 .. 0.4 m", "advise_small.csv" } },
        { 150, 0.3, -1, { "--slope -1", "0 .. 20 deg", "advise_small.csv" } },
        { 150, 0.3, 21, { "--slope 21", "0 .. 20 deg", "advise_small.csv" } },
        { NAN, 0.3, 0, { "--density nan", "100 .. 300 kg/m^3", "advise_small.csv" } },
    };
    AdviseTable t;
    read_small(&t);
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        Advice a;
        a.regime = -7;
        char err[ERRLEN] = "";
        assert_int_not_equal(advise_query(&t, cases[k].rho, cases[k].D, cases[k].psi, &a, err, sizeof err), 0);
        for (int m = 0; m < 3; m++) tu_assert_contains(err, cases[k].want[m]);
        assert_int_equal(a.regime, -7); /* no answer written */
    }
    advise_table_free(&t);
}

/* ---- malformed tables ----------------------------------------------------- */

static void test_malformed(void **state)
{
    (void)state;
    static const struct {
        const char *name, *text, *want[3];
    } cases[] = {
        { "missing.csv",
          HEADER "0,100,0.2,SF,0.4,10,0.1,3\n0,100,0.4,SF,0.8,10,0.1,3\n0,200,0.2,SF,0.6,20,0.1,3\n",
          { "missing.csv: grid incomplete", "no row for slope_deg = 0, density_kg_m3 = 200, thickness_m = 0.4", "" } },
        { "missing_slope.csv",
          HEADER "0,100,0.2,SF,0.4,10,0.1,3\n0,100,0.4,SF,0.8,10,0.1,3\n20,100,0.2,SF,0.6,20,0.1,3\n",
          { "missing_slope.csv: grid incomplete", "slope_deg = 20, density_kg_m3 = 100, thickness_m = 0.4", "" } },
        { "duplicate.csv",
          "# comment\n" HEADER "0,100,0.2,SF,0.4,10,0.1,3\n0,100,0.4,SF,0.8,10,0.1,3\n0,100,0.2,END,nan,10,0.1,3\n",
          { "duplicate.csv:5: ", "duplicate point slope_deg = 0, density_kg_m3 = 100, thickness_m = 0.2", "first at line 3" } },
        { "outcome.csv", HEADER "0,100,0.2,SF,0.4,10,0.1,3\n0,100,0.4,ARREST,0.8,10,0.1,3\n",
          { "outcome.csv:3: ", "column outcome", "'ARREST' is not an outcome (allowed SF, END)" } },
        { "nocolumn.csv",
          "# meta: column_length_m = 3\n"
          "slope_deg,density_kg_m3,thickness_m,propagation_distance_m,crack_speed_mps,critical_length_m,column_length_m\n"
          "0,100,0.2,0.4,10,0.1,3\n",
          { "nocolumn.csv:2: ", "column outcome: missing from the header", "" } },
        { "number.csv", HEADER "0,100,0.2,SF,0.4,10,0.1,3\n0,1OO,0.4,SF,0.8,10,0.1,3\n",
          { "number.csv:3: ", "column density_kg_m3", "'1OO' is not a number" } },
        { "number_nan.csv", HEADER "0,nan,0.2,SF,0.4,10,0.1,3\n",
          { "number_nan.csv:2: ", "column density_kg_m3", "finite" } },
        { "number_speed.csv", HEADER "0,100,0.2,SF,0.4,fast,0.1,3\n",
          { "number_speed.csv:2: ", "column crack_speed_mps", "'fast' is not a number" } },
        { "fields.csv", HEADER "0,100,0.2,SF,0.4,10,0.1\n",
          { "fields.csv:2: ", "7 fields, the header has 8", "" } },
        { "sf_nan.csv", HEADER "0,100,0.2,SF,nan,10,0.1,3\n",
          { "sf_nan.csv:2: ", "column propagation_distance_m", "SF needs a positive l*" } },
        { "end_lstar.csv", HEADER "0,100,0.2,END,0.5,10,0.1,3\n",
          { "end_lstar.csv:2: ", "column propagation_distance_m", "END has no l*" } },
        { "meta.csv", "# meta: wl_strength_over_load = -1\n" HEADER "0,100,0.2,SF,0.4,10,0.1,3\n",
          { "meta.csv:1: ", "meta wl_strength_over_load = -1", "positive number" } },
        { "twice.csv", "slope_deg,slope_deg\n", { "twice.csv:1: ", "column slope_deg appears twice", "" } },
        { "empty.csv", "# nothing\n", { "empty.csv: no header line", "", "" } },
        { "norows.csv", HEADER, { "norows.csv: no data rows", "", "" } },
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        char err[ERRLEN];
        assert_int_not_equal(read_text(cases[k].name, cases[k].text, err), 0);
        for (int m = 0; m < 3; m++) tu_assert_contains(err, cases[k].want[m]);
    }
    AdviseTable t;
    char err[ERRLEN];
    assert_int_not_equal(advise_table_read("/nonexistent/table.csv", &t, err, sizeof err), 0);
    tu_assert_contains(err, "/nonexistent/table.csv: cannot open");
}

/* Order-free columns, CRLF line ends and a single slope are fine. */
static void test_minimal_table(void **state)
{
    (void)state;
    char err[ERRLEN];
    const char *text = "outcome,thickness_m,density_kg_m3,slope_deg,critical_length_m,crack_speed_mps,"
                       "column_length_m,propagation_distance_m\r\n"
                       "SF,0.2,100,10,0.1,10,2,0.5\r\nSF,0.4,100,10,0.1,10,2,0.7\r\n"
                       "END,0.2,200,10,0.1,20,2,nan\r\nEND,0.4,200,10,0.1,20,2,nan\r\n";
    char *path = tu_write_temp(g_dir, "minimal.csv", text);
    AdviseTable t;
    int st = advise_table_read(path, &t, err, sizeof err);
    if (st) print_error("%s\n", err);
    assert_int_equal(st, 0);
    Advice a;
    assert_int_equal(advise_query(&t, 100, 0.3, 10, &a, err, sizeof err), 0);
    tu_assert_close(a.l_star_m, 0.6, 0, 1e-12);
    assert_int_not_equal(advise_query(&t, 100, 0.3, 10.5, &a, err, sizeof err), 0);
    tu_assert_contains(err, "--slope 10.5: outside the table");
    tu_assert_contains(err, "allowed 10 .. 10 deg");
    assert_int_equal(advise_query(&t, 200, 0.3, 10, &a, err, sizeof err), 0);
    assert_int_equal(a.regime, ADVISE_END);
    tu_assert_close(a.longer_than_m, 2.0, 0, 0); /* no meta: the rows' column */
    advise_table_free(&t);
    free(path);
}

/* ---- the command line ----------------------------------------------------- */

static void test_cli_answers(void **state)
{
    (void)state;
    static char out[16384], errout[16384];
    char *text_argv[] = { "pst", "advise", "--density", "150", "--thickness", "0.3", "--slope", "5", "--table", g_table, NULL };
    assert_int_equal(run_cli(10, text_argv, NULL, out, errout), 0);
    tu_assert_contains(out, "regime SF");
    tu_assert_contains(out, "l* = 0.91 m");
    tu_assert_contains(out, "recommended 1.3 m");
    tu_assert_contains(out, "8 simulated PSTs");
    assert_string_equal(errout, "");

    char *json_argv[] = { "pst", "advise", "--density", "250", "--thickness", "0.3", "--table", g_table, "--json", NULL };
    assert_int_equal(run_cli(9, json_argv, NULL, out, errout), 0);
    tu_assert_contains(out, "\"regime\": \"BOUNDARY\"");
    tu_assert_contains(out, "\"l_star_m\": 1.6");
    tu_assert_contains(out, "\"recommended_column_length_m\": null");
    tu_assert_contains(out, "\"column_length_must_exceed_m\": 3");
    tu_assert_contains(out, "\"critical_length_m\": null");
    const double ranges[3][2] = { { 100, 300 }, { 0.2, 0.4 }, { 0, 20 } };
    const char *const axes[3] = { "table.valid_ranges.density_kg_m3", "table.valid_ranges.thickness_m",
                                  "table.valid_ranges.slope_deg" };
    for (int a = 0; a < 3; a++)
        for (int k = 0; k < 2; k++) tu_assert_close(json_number_at(out, axes[a], k), ranges[a][k], 0, 0);
    tu_assert_contains(out, "\"outcome\": \"END\"");
    assert_true(isnan(json_get_number(out, "simulation")));
    tu_assert_close(json_get_number(out, "inputs.density_kg_m3"), 250, 0, 0);

    char *help_argv[] = { "pst", "advise", "--help", NULL };
    assert_int_equal(run_cli(3, help_argv, NULL, out, errout), 0);
    tu_assert_contains(out, "usage: pst advise --density RHO --thickness D");
}

static void test_cli_errors(void **state)
{
    (void)state;
    static char out[16384], errout[16384];
    static const struct {
        const char *args[8];
        const char *want;
    } cases[] = {
        { { "--density", "150", NULL }, "needs --density RHO (kg/m^3) and --thickness D (m)" },
        { { "--thickness", "0.3", NULL }, "needs --density RHO" },
        { { "--density", "abc", "--thickness", "0.3", NULL }, "--density abc: not a number (kg/m^3)" },
        { { "--density", "150", "--thickness", "0.3x", NULL }, "--thickness 0.3x: not a number (m)" },
        { { "--density", "150", "--thickness", "0.3", "--slope", "inf", NULL }, "--slope inf: not a number (deg)" },
        { { "--density", "350", "--thickness", "0.3", NULL }, "--density 350: outside the table" },
        { { "--density", "150", "--thickness", "0.3", "--slope", "30", NULL }, "allowed 0 .. 20 deg" },
        { { "--density", "150", "--thickness", "0.3", "--frobnicate", NULL }, "unknown or incomplete option '--frobnicate'" },
        { { "--density", "150", "--thickness", "0.3", "--out", "x", NULL }, "belong to --simulate" },
        { { "--density", "150", "--thickness", "0.3", "--density", NULL }, "incomplete option '--density'" },
        { { "--density", "150", "--thickness", "0.3", "extra", NULL }, "unexpected argument 'extra'" },
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        char *argv[16] = { "pst", "advise", "--table", g_table };
        int argc = 4;
        for (int m = 0; cases[k].args[m]; m++) argv[argc++] = (char *)cases[k].args[m];
        argv[argc] = NULL;
        assert_int_equal(run_cli(argc, argv, NULL, out, errout), 2);
        tu_assert_contains(errout, "pst: error: ");
        tu_assert_contains(errout, cases[k].want);
        assert_string_equal(out, "");
    }
    /* Without --table in a directory without params/advise/arrest_table.csv. */
    char cwd[PATH_LEN];
    assert_non_null(getcwd(cwd, sizeof cwd));
    assert_int_equal(chdir(g_dir), 0);
    char *argv[] = { "pst", "advise", "--density", "150", "--thickness", "0.3", NULL };
    int st = run_cli(6, argv, NULL, out, errout);
    assert_int_equal(chdir(cwd), 0);
    assert_int_equal(st, 2);
    tu_assert_contains(errout, "params/advise/arrest_table.csv: no advise table here");
    tu_assert_contains(errout, "make advise-table");
}

/* ---- --simulate ----------------------------------------------------------- */

/* A tiny base scene (a few ms of a 0.3 m column; nothing breaks: END) and a
 * table whose meta names it, with K = 2. */
static void write_tiny_convention(char *table, size_t n)
{
    char *base = tu_write_temp(g_dir, "tiny.ini",
                               "[geometry]\ncolumn_length = 0.3\n[run]\nt_end = 0.002\nsettle_time = 0.001\n"
                               "[output]\nplots = off\nvtk_times =\nsnapshot_times =\n");
    char text[PATH_LEN + 512];
    snprintf(text, sizeof text, "# meta: base = %s\n# meta: wl_strength_over_load = 2\n" HEADER
             "0,100,0.04,SF,0.4,10,0.1,3\n", base);
    char *path = tu_write_temp(g_dir, "tiny_table.csv", text);
    snprintf(table, n, "%s", path);
    free(path);
    free(base);
}

static void test_simulate(void **state)
{
    (void)state;
    static char out[16384], errout[16384];
    char table[PATH_LEN], dir[PATH_LEN + 16], path[PATH_LEN + 64];
    write_tiny_convention(table, sizeof table);
    snprintf(dir, sizeof dir, "%s/sim1", g_dir);
    char *argv[] = { "pst", "advise", "--simulate", "--density", "250", "--thickness", "0.04", "--slope", "30",
                     "--table", table, "--out", dir, "--column-length", "0.3", "--json", NULL };
    int st = run_cli(16, argv, g_pst, out, errout);
    if (st) print_error("%s\n", errout);
    assert_int_equal(st, 0);
    tu_assert_contains(out, "\"source\": \"simulation\"");
    tu_assert_contains(out, "\"regime\": \"END\"");
    tu_assert_contains(out, "\"reran_at_double_length\": false");
    tu_assert_close(json_get_number(out, "column_length_must_exceed_m"), 0.3, 0, 0.011); /* whole grains */
    snprintf(path, sizeof path, "%s/summary.json", dir);
    char *summary = slurp_file(path);
    assert_non_null(summary);
    tu_assert_close(json_get_number(summary, "parameters.slab.youngs_modulus"), sweep_youngs_from_density(250), 1e-6, 0);
    tu_assert_close(json_get_number(summary, "parameters.slab.tensile_strength"), sweep_tensile_from_density(250), 1e-6, 0);
    tu_assert_close(json_get_number(summary, "parameters.weak_layer.compressive_strength"),
                    2 * 250 * 9.81 * 0.04 * cos(30 * M_PI / 180), 1e-6, 0);
    tu_assert_close(json_get_number(summary, "parameters.geometry.slope_deg"), 30, 0, 0);
    free(summary);
}

static void test_simulate_rerun_and_refusal(void **state)
{
    (void)state;
    static char out[16384], errout[16384];
    char table[PATH_LEN], dir[PATH_LEN + 16], path[PATH_LEN + 64];
    write_tiny_convention(table, sizeof table);
    snprintf(dir, sizeof dir, "%s/sim2", g_dir);
    char *argv[] = { "pst", "advise", "--simulate", "--density", "250", "--thickness", "0.04",
                     "--table", table, "--out", dir, NULL };
    int st = run_cli(11, argv, g_pst, out, errout);
    if (st) print_error("%s\n", errout);
    assert_int_equal(st, 0);
    tu_assert_contains(out, "regime END");
    tu_assert_contains(out, "END at L = 0.3 m, so rerun once at L = 0.6 m");
    snprintf(path, sizeof path, "%s-long/summary.json", dir);
    assert_true(exists(path));

    /* density 5 kg/m^3 is outside what a scene allows: pst run's own message, exit 2 */
    snprintf(dir, sizeof dir, "%s/sim3", g_dir);
    char *bad[] = { "pst", "advise", "--simulate", "--density", "5", "--thickness", "0.04",
                    "--table", table, "--out", dir, NULL };
    assert_int_equal(run_cli(11, bad, g_pst, out, errout), 2);
    tu_assert_contains(errout, "slab.density");
    tu_assert_contains(errout, "20 .. 900");
    assert_false(exists(dir));
    assert_string_equal(out, "");
}

/* ---- main ----------------------------------------------------------------- */

int main(void)
{
    if (find_pst("test_advise", 1, g_root, sizeof g_root, g_pst, sizeof g_pst)) return 1;
    snprintf(g_table, sizeof g_table, "%s/tests/data/advise_small.csv", g_root);
    g_dir = make_temp_dir("advise");
    if (!g_dir) return 1;
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_read_small),
        cmocka_unit_test(test_grid_point),
        cmocka_unit_test(test_cell_centre),
        cmocka_unit_test(test_off_centre),
        cmocka_unit_test(test_between_slopes),
        cmocka_unit_test(test_regime_end),
        cmocka_unit_test(test_regime_boundary),
        cmocka_unit_test(test_recommended_rounding),
        cmocka_unit_test(test_out_of_range),
        cmocka_unit_test(test_malformed),
        cmocka_unit_test(test_minimal_table),
        cmocka_unit_test(test_cli_answers),
        cmocka_unit_test(test_cli_errors),
        cmocka_unit_test(test_simulate),
        cmocka_unit_test(test_simulate_rerun_and_refusal),
    };
    int failed = cmocka_run_group_tests_name("advise", tests, NULL, NULL);
    remove_tree(g_dir);
    return failed;
}
