/* test_advise.c -- unit tests of src/advise/ (`pst advise`).
 *
 * Covers, on the synthetic table tests/data/advise_small.csv (slopes 0 and
 * 20 deg, densities 100, 200, 300 kg/m^3, thicknesses 0.2, 0.4 m, three
 * strengths K = 1.2, 1.5, 2 per slab with a_c = 0.1, 0.2, 0.4 m; outcomes and
 * distances chosen for hand calculation, the file's header lists them):
 *   - reading: grid sizes, levels sorted by K, meta lines, columns found by
 *     name in another order, an extra column ignored;
 *   - the query: r_c between two strengths (the strength and l* interpolated
 *     in a_c), at a tabulated a_c, at a cell centre (a tie SF / ARR: SF, its
 *     certainty 0.5), between two slopes; an ARR at 3/4 of the weight
 *     (certainty 0.75); the user's column: an ARR beyond L - gap is END there
 *     (and the column that would show it), an SF whose front was within the
 *     gap of L's end is END, one short of it stays SF, and one whose front ran
 *     on to the far end of the simulated column is END in any column;
 *   - every refusal (exit 2 and why): density, thickness, slope outside the
 *     table; r_c below every tabulated a_c ("no tabulated strength reaches
 *     it"), r_c between a strength and one that ran no crack; r_c leaving
 *     less than the onset gap of column; a column longer than the simulated
 *     one;
 *   - malformed tables: a missing slab, different numbers of strengths, a
 *     strength twice, a bad outcome, a missing column, non-numbers, K <= 0,
 *     l* or an arrest distance against the outcome, bad meta, no file;
 *   - the command line in-process (advise_run with a FILE* for the answer):
 *     text and JSON answers, the old slab-only question refused (it needs
 *     --cut-length and --column-length), option errors, a missing default
 *     table naming `make advise-table`;
 *   - --caaml: the profiles of tests/data/caaml/ answered test by test with
 *     the observation beside the prediction (the profile's numbers: see
 *     test_caaml.c), --test N, a profile refused with the element named; a
 *     test the table cannot answer (r_c 2 cm) refused naming the test, the
 *     other still answered (text and JSON), exit 2;
 *   - --simulate against a fake `pst` (a shell script whose a_c is
 *     0.5 (K - 1) and whose outcome is SF below K = 1.62, ARR above): the
 *     search starts at K = 1.5 (a_c 0.25 m), steps up to 1.95 (no crack
 *     within the saw's stop at 0.45 m), halves the bracket geometrically
 *     (1.710, a_c 0.355 m, ARR) and lands by regula falsi on K = 1.6 (a_c
 *     0.3 m, SF) in four trials, certainty 0.5 (the trial above is ARR);
 *     the --set values reach the trials (E, sigma_t from density, sigma_c^WL
 *     = K rho g D cos psi, the user's column, the saw's stop r_c + 0.15 m);
 *     a scene that never cracks is refused (exit 2), and a point pst run
 *     refuses exits 2.
 */
#include "testutil.h"

#include "advise/advise.h"
#include "io/jsonio.h"
#include "sweep/sweep.h"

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

static AdviseQuestion question(double rho, double D, double psi, double rc, double L)
{
    AdviseQuestion q = { rho, D, psi, rc, L };
    return q;
}

static Advice query_ok(double rho, double D, double psi, double rc, double L)
{
    AdviseTable t;
    Advice a;
    char err[ERRLEN] = "";
    read_small(&t);
    const AdviseQuestion q = question(rho, D, psi, rc, L);
    int st = advise_query(&t, &q, &a, err, sizeof err);
    if (st) print_error("%s\n", err);
    assert_int_equal(st, 0);
    advise_table_free(&t);
    return a;
}

/* The refusal of a question: its message (static). */
static const char *query_refused(double rho, double D, double psi, double rc, double L)
{
    static char err[ERRLEN];
    AdviseTable t;
    Advice a;
    read_small(&t);
    const AdviseQuestion q = question(rho, D, psi, rc, L);
    assert_int_not_equal(advise_query(&t, &q, &a, err, sizeof err), 0);
    advise_table_free(&t);
    return err;
}

/* A table text read back: advise_table_read's status and its message in err. */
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

#define HEADER                                                                                                     \
    "slope_deg,density_kg_m3,thickness_m,wl_strength_over_load,outcome,critical_length_m,propagation_distance_m,"  \
    "arrest_distance_m,crack_speed_mps\n"
#define TWO_LEVELS "0,100,0.2,1.2,SF,0.1,0.4,nan,10\n0,100,0.2,1.5,END,0.2,nan,nan,10\n"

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

static int count_args(char **argv)
{
    int n = 0;
    while (argv[n]) n++;
    return n;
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
    assert_int_equal(t.n_level, 3);
    tu_assert_close(t.column_length_m, 3, 0, 0);
    tu_assert_close(t.max_cut_m, 0.6, 0, 0);
    tu_assert_close(t.onset_gap_m, 0.1, 0, 0);
    assert_string_equal(t.base, "params/advise/base.ini");
    for (int c = 0; c < t.n_slope * t.n_rho * t.n_d; c++)
        for (int k = 0; k + 1 < t.n_level; k++)
            assert_true(t.point[c * t.n_level + k].strength_over_load < t.point[c * t.n_level + k + 1].strength_over_load);
    advise_table_free(&t);
}

/* ---- the query ------------------------------------------------------------ */

/* r_c = 0.15 m halfway between a_c 0.1 and 0.2: SF at 0.55 m, K 1.35. */
static void test_between_strengths(void **state)
{
    (void)state;
    Advice a = query_ok(100, 0.2, 0, 0.15, 2.0);
    assert_int_equal(a.outcome, OUTCOME_SF);
    tu_assert_close(a.certainty, 1.0, 0, 1e-12);
    tu_assert_close(a.l_star_m, 0.55, 0, 1e-12);
    tu_assert_close(a.strength_over_load, 1.35, 0, 1e-12);
    tu_assert_close(a.wl_compressive_strength_pa, 1.35 * 100 * 9.81 * 0.2, 1e-12, 0);
    tu_assert_close(a.crack_speed_mps, 10, 0, 1e-12);
    assert_int_equal(a.n_node, 2);
    assert_true(isnan(a.longer_column_m));
}

/* r_c at a tabulated a_c: that strength alone carries the weight. */
static void test_tabulated_ac(void **state)
{
    (void)state;
    Advice a = query_ok(100, 0.2, 0, 0.2, 2.0);
    assert_int_equal(a.outcome, OUTCOME_SF);
    tu_assert_close(a.l_star_m, 0.6, 0, 1e-12);
    tu_assert_close(a.strength_over_load, 1.5, 0, 1e-12);
}

/* Density 200, r_c 0.25: ARR (1.2 m) at 3/4, END at 1/4; in a 1.2 m column the ARR is END. */
static void test_arrest_and_column(void **state)
{
    (void)state;
    Advice a = query_ok(200, 0.2, 0, 0.25, 2.0);
    assert_int_equal(a.outcome, OUTCOME_ARR);
    tu_assert_close(a.certainty, 0.75, 0, 1e-12);
    tu_assert_close(a.arrest_m, 1.2, 0, 1e-12);
    tu_assert_close(a.weight_of[OUTCOME_END], 0.25, 0, 1e-12);
    tu_assert_close(a.strength_over_load, 1.625, 0, 1e-12);
    assert_true(isnan(a.l_star_m));
    Advice b = query_ok(200, 0.2, 0, 0.25, 1.2);
    assert_int_equal(b.outcome, OUTCOME_END);
    tu_assert_close(b.certainty, 1.0, 0, 1e-12);
    tu_assert_close(b.longer_column_m, 1.3, 0, 1e-12); /* the arrest at 1.2 m + the 0.1 m gap */
}

/* l* 0.8 m with the front at 0.7 m when the slab broke: SF in 0.85 m, END in 0.8 m. */
static void test_sf_and_column(void **state)
{
    (void)state;
    Advice a = query_ok(100, 0.4, 0, 0.1, 0.85);
    assert_int_equal(a.outcome, OUTCOME_SF);
    tu_assert_close(a.l_star_m, 0.8, 0, 1e-12);
    Advice b = query_ok(100, 0.4, 0, 0.1, 0.8);
    assert_int_equal(b.outcome, OUTCOME_END);
    tu_assert_close(b.longer_column_m, 0.8, 0, 1e-12); /* max(front + gap, l*) */
}

/* Density 200, D 0.4, r_c 0.1: the tabulated SF (l* 1.0 m) whose front ran on to
 * the far end of the 3 m column is END in any column, with no longer column to show it. */
static void test_sf_ran_to_end(void **state)
{
    (void)state;
    Advice a = query_ok(200, 0.4, 0, 0.1, 2.5);
    assert_int_equal(a.outcome, OUTCOME_END);
    tu_assert_close(a.certainty, 1.0, 0, 1e-12);
    assert_true(isnan(a.longer_column_m));
    assert_int_equal(a.node[0].p.outcome, OUTCOME_SF);
}

/* Density 150 between SF (100) and ARR (200) at r_c 0.2: a tie, answered SF. */
static void test_cell_centre_tie(void **state)
{
    (void)state;
    Advice a = query_ok(150, 0.2, 0, 0.2, 2.0);
    assert_int_equal(a.outcome, OUTCOME_SF);
    tu_assert_close(a.certainty, 0.5, 0, 1e-12);
    tu_assert_close(a.l_star_m, 0.6, 0, 1e-12);
    tu_assert_close(a.weight_of[OUTCOME_ARR], 0.5, 0, 1e-12);
    tu_assert_close(a.crack_speed_mps, 15, 0, 1e-12);
}

/* Slope 10, halfway: l* (0.5 + 0.6 + 0.7 + 0.8) / 4, speed (10 + 15) / 2. */
static void test_between_slopes(void **state)
{
    (void)state;
    Advice a = query_ok(100, 0.2, 10, 0.15, 2.0);
    assert_int_equal(a.outcome, OUTCOME_SF);
    assert_int_equal(a.n_node, 4);
    tu_assert_close(a.l_star_m, 0.65, 0, 1e-12);
    tu_assert_close(a.crack_speed_mps, 12.5, 0, 1e-12);
}

static void test_refusals(void **state)
{
    (void)state;
    const char *e = query_refused(350, 0.2, 0, 0.2, 2.0);
    tu_assert_contains(e, "--density 350: outside the table");
    tu_assert_contains(e, "allowed 100 .. 300 kg/m^3");
    tu_assert_contains(query_refused(100, 0.1, 0, 0.2, 2.0), "--thickness 0.1: outside the table");
    tu_assert_contains(query_refused(100, 0.2, 25, 0.2, 2.0), "--slope 25: outside the table");
    e = query_refused(100, 0.2, 0, 0.05, 2.0);
    tu_assert_contains(e, "a cut length no tabulated strength reaches");
    tu_assert_contains(e, "K = 1.2 .. 2 give a_c = 0.100 .. 0.400 m");
    e = query_refused(300, 0.4, 20, 0.3, 2.0);
    tu_assert_contains(e, "K = 1.5 gives a_c = 0.200 m, K = 2 ran no crack within the 0.6 m cut");
    e = query_refused(100, 0.2, 0, 1.95, 2.0);
    tu_assert_contains(e, "--cut-length 1.95 m: the cut must end at least 0.1 m before the column's end");
    e = query_refused(100, 0.2, 0, 0.2, 3.5);
    tu_assert_contains(e, "--column-length 3.5 m: longer than the table's simulated column of 3 m");
    tu_assert_contains(query_refused(100, 0.2, 0, 2.5, 2.0), "the cut must end");
}

/* ---- malformed tables ----------------------------------------------------- */

static void test_malformed(void **state)
{
    (void)state;
    static const struct {
        const char *name, *text, *want[3];
    } cases[] = {
        { "missing.csv", HEADER TWO_LEVELS "0,200,0.4,1.2,SF,0.1,0.4,nan,10\n0,200,0.4,1.5,SF,0.2,0.4,nan,10\n",
          { "missing.csv: grid incomplete", "no row for slope_deg = 0, density_kg_m3 = 100, thickness_m = 0.4", "" } },
        { "levels.csv", HEADER TWO_LEVELS "0,200,0.2,1.2,SF,0.1,0.4,nan,10\n",
          { "levels.csv: slope_deg = 0, density_kg_m3 = 200", "has 1 strengths", "the first slab 2" } },
        { "one_level.csv", HEADER "0,100,0.2,1.2,SF,0.1,0.4,nan,10\n", { "has 1 strengths", "at least 2", "" } },
        { "duplicate.csv", "# comment\n" HEADER TWO_LEVELS "0,100,0.2,1.2,END,0.1,nan,nan,10\n",
          { "duplicate.csv:5: ", "wl_strength_over_load = 1.2 (first at line 3)", "" } },
        { "outcome.csv", HEADER "0,100,0.2,1.2,ARREST,0.1,nan,nan,10\n",
          { "outcome.csv:2: ", "column outcome", "'ARREST' is not an outcome (allowed END, SF, ARR, NONE)" } },
        { "nocolumn.csv", "slope_deg,density_kg_m3,thickness_m,outcome\n0,100,0.2,SF\n",
          { "nocolumn.csv:1: ", "column wl_strength_over_load: missing from the header", "" } },
        { "number.csv", HEADER "0,1OO,0.2,1.2,SF,0.1,0.4,nan,10\n",
          { "number.csv:2: ", "column density_kg_m3", "'1OO' is not a number" } },
        { "number_nan.csv", HEADER "0,100,0.2,nan,SF,0.1,0.4,nan,10\n",
          { "number_nan.csv:2: ", "column wl_strength_over_load", "finite" } },
        { "k_negative.csv", HEADER "0,100,0.2,-1,SF,0.1,0.4,nan,10\n",
          { "k_negative.csv:2: ", "wl_strength_over_load: -1 is not a positive ratio", "" } },
        { "fields.csv", HEADER "0,100,0.2,1.2,SF,0.1,0.4,nan\n", { "fields.csv:2: ", "8 fields, the header has 9", "" } },
        { "sf_nan.csv", HEADER "0,100,0.2,1.2,SF,0.1,nan,nan,10\n",
          { "sf_nan.csv:2: ", "column propagation_distance_m", "SF needs a positive l*" } },
        { "end_lstar.csv", HEADER "0,100,0.2,1.2,END,0.1,0.5,nan,10\n",
          { "end_lstar.csv:2: ", "outcome END has no l*", "" } },
        { "arr_nan.csv", HEADER "0,100,0.2,1.2,ARR,0.1,nan,nan,10\n",
          { "arr_nan.csv:2: ", "column arrest_distance_m", "ARR needs a positive arrest distance" } },
        { "sf_arrest.csv", HEADER "0,100,0.2,1.2,SF,0.1,0.4,0.5,10\n",
          { "sf_arrest.csv:2: ", "outcome SF has no arrest distance", "" } },
        { "meta.csv", "# meta: column_length_m = -1\n" HEADER TWO_LEVELS,
          { "meta.csv:1: ", "meta column_length_m = -1", "positive number" } },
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

/* ---- the command line ----------------------------------------------------- */

static void test_cli_answers(void **state)
{
    (void)state;
    static char out[16384], errout[16384];
    char *text_argv[] = { "pst", "advise", "--density", "200", "--thickness", "0.2", "--cut-length", "0.25",
                          "--column-length", "2", "--table", g_table, NULL };
    assert_int_equal(run_cli(count_args(text_argv), text_argv, NULL, out, errout), 0);
    tu_assert_contains(out, "prediction ARR: the crack stops in the weak layer, the slab intact, 1.20 m");
    tu_assert_contains(out, "certainty 0.75");
    tu_assert_contains(out, "2 simulated PSTs around the point");
    assert_string_equal(errout, "");

    char *json_argv[] = { "pst", "advise", "--density", "150", "--thickness", "0.2", "--cut-length", "0.2",
                          "--column-length", "2", "--table", g_table, "--json", NULL };
    assert_int_equal(run_cli(count_args(json_argv), json_argv, NULL, out, errout), 0);
    tu_assert_contains(out, "\"outcome\": \"SF\"");
    tu_assert_close(json_get_number(out, "certainty"), 0.5, 0, 1e-12);
    tu_assert_close(json_get_number(out, "propagation_distance_m"), 0.6, 0, 1e-12);
    tu_assert_close(json_get_number(out, "weight_of_outcome.ARR"), 0.5, 0, 1e-12);
    tu_assert_close(json_get_number(out, "inputs.cut_length_m"), 0.2, 0, 0);
    tu_assert_close(json_number_at(out, "table.valid_ranges.density_kg_m3", 1), 300, 0, 0);
    assert_true(json_null_at(out, "simulation"));
    assert_true(json_null_at(out, "arrest_distance_m"));

    char *help_argv[] = { "pst", "advise", "--help", NULL };
    assert_int_equal(run_cli(3, help_argv, NULL, out, errout), 0);
    tu_assert_contains(out, "usage: pst advise --density RHO --thickness D");
    tu_assert_contains(out, "--caaml PROFILE.xml");
}

static void test_cli_errors(void **state)
{
    (void)state;
    static char out[16384], errout[16384];
    static const struct {
        const char *args[12];
        const char *want;
    } cases[] = {
        { { "--density", "150", "--thickness", "0.3", NULL }, "needs --cut-length RC" },
        { { "--density", "150", "--cut-length", "0.2", "--column-length", "2", NULL }, "needs --density RHO" },
        { { "--density", "abc", "--thickness", "0.3", NULL }, "--density abc: not a number (kg/m^3)" },
        { { "--density", "150", "--thickness", "0.3x", NULL }, "--thickness 0.3x: not a number (m)" },
        { { "--density", "150", "--thickness", "-0.3", NULL }, "--thickness -0.3: must be > 0 m" },
        { { "--density", "150", "--thickness", "0.3", "--cut-length", "0", NULL }, "--cut-length 0: must be > 0 m" },
        { { "--density", "350", "--thickness", "0.3", "--cut-length", "0.2", "--column-length", "2", NULL },
          "--density 350: outside the table" },
        { { "--density", "150", "--thickness", "0.3", "--cut-length", "2", "--column-length", "1.5", NULL },
          "the cut must end at least 0.1 m before the column's end" },
        { { "--density", "150", "--thickness", "0.3", "--cut-length", "0.02", "--column-length", "2", NULL },
          "no tabulated strength reaches" },
        { { "--density", "150", "--thickness", "0.3", "--frobnicate", NULL }, "unknown option '--frobnicate'" },
        { { "--density", "150", "--thickness", "0.3", "--out", "x", "--cut-length", "0.2", "--column-length", "2", NULL },
          "belong to --simulate" },
        { { "--density", "150", "--thickness", "0.3", "extra", NULL }, "unexpected argument 'extra'" },
        { { "--density", "150", "--thickness", "0.3", "--test", "2", NULL }, "--test N belongs to --caaml" },
        { { "--caaml", "x.xml", "--thickness", "0.3", NULL }, "the profile's test gives the slab thickness" },
        { { "--caaml", "/nonexistent.xml", NULL }, "/nonexistent.xml: cannot open the snow profile" },
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        char *argv[20] = { "pst", "advise", "--table", g_table };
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
    char *argv[] = { "pst", "advise", "--density", "150", "--thickness", "0.3", "--cut-length", "0.2",
                     "--column-length", "2", NULL };
    int st = run_cli(count_args(argv), argv, NULL, out, errout);
    assert_int_equal(chdir(cwd), 0);
    assert_int_equal(st, 2);
    tu_assert_contains(errout, "params/advise/arrest_table.csv: no advise table here");
    tu_assert_contains(errout, "make advise-table");
}

/* ---- --caaml -------------------------------------------------------------- */

/* tests/data/caaml/two_tests.xml (test_caaml.c: slope 20, densities 150 and
 * 250 over 20 + 20 cm, PST 1 failing at 40 cm, r_c 25 cm of 150, SF; PST 2
 * at 40 cm, r_c 20 cm of 200, End; PST 3 noFailure): both failed tests, each
 * beside its observation.  The slab (200 kg/m^3, 0.40 cos 20 = 0.376 m) is
 * inside the table. */
static void test_caaml_cli(void **state)
{
    (void)state;
    static char out[16384], errout[16384];
    char profile[PATH_LEN + 64];
    snprintf(profile, sizeof profile, "%s/tests/data/caaml/two_tests.xml", g_root);
    char *argv[] = { "pst", "advise", "--caaml", profile, "--table", g_table, NULL };
    int st = run_cli(count_args(argv), argv, NULL, out, errout);
    if (st) print_error("%s\n", errout);
    assert_int_equal(st, 0);
    tu_assert_contains(out, "density 200 kg/m^3, thickness 0.375877 m, slope 20 deg; cut length r_c = 0.25 m, column 1.5 m");
    tu_assert_contains(out, "observed (CAAML test 1): SF");
    tu_assert_contains(out, "observed (CAAML test 2): END");
    assert_null(strstr(out, "CAAML test 3"));

    char *json_argv[] = { "pst", "advise", "--caaml", profile, "--test", "2", "--table", g_table, "--json", NULL };
    st = run_cli(count_args(json_argv), json_argv, NULL, out, errout);
    if (st) print_error("%s\n", errout);
    assert_int_equal(st, 0);
    tu_assert_close(json_get_number(out, "observed.test"), 2, 0, 0);
    tu_assert_close(json_get_number(out, "inputs.column_length_m"), 2.0, 0, 1e-12);
    tu_assert_close(json_get_number(out, "inputs.cut_length_m"), 0.2, 0, 1e-12);
    char s[32];
    assert_int_equal(json_string_at(out, "observed.outcome", s, sizeof s), 0);
    assert_string_equal(s, "END");

    char *t3[] = { "pst", "advise", "--caaml", profile, "--test", "3", "--table", g_table, NULL };
    assert_int_equal(run_cli(count_args(t3), t3, NULL, out, errout), 2);
    tu_assert_contains(errout, "element PropSawTest: test 3 has noFailure");
    char *t9[] = { "pst", "advise", "--caaml", profile, "--test", "9", "--table", g_table, NULL };
    assert_int_equal(run_cli(count_args(t9), t9, NULL, out, errout), 2);
    tu_assert_contains(errout, "--test 9: ");
    tu_assert_contains(errout, "has 3 PropSawTests");

    /* test 2 cut at 2 cm, below every tabulated a_c: refused, test 1 answered */
    char *text = slurp_file(profile);
    assert_non_null(text);
    char *variant = tu_write_variant(g_dir, "one_refused.xml", text, "<caaml:cutLength uom=\"cm\">20<",
                                     "<caaml:cutLength uom=\"cm\">2<");
    char *v_argv[] = { "pst", "advise", "--caaml", variant, "--table", g_table, NULL };
    assert_int_equal(run_cli(count_args(v_argv), v_argv, NULL, out, errout), 2);
    tu_assert_contains(out, "observed (CAAML test 1): SF");
    tu_assert_contains(errout, "pst: error: CAAML test 2: --cut-length 0.02 m: a cut length no tabulated strength reaches");
    char *vj_argv[] = { "pst", "advise", "--caaml", variant, "--table", g_table, "--json", NULL };
    assert_int_equal(run_cli(count_args(vj_argv), vj_argv, NULL, out, errout), 2);
    char jerr[256];
    json_t *doc = ji_loads(out, "output", jerr, sizeof jerr);
    if (!doc) fail_msg("%s", jerr);
    assert_true(json_is_array(doc));
    assert_int_equal(json_array_size(doc), 1); /* the answered test only */
    tu_assert_close(json_number_value(ji_path(json_array_get(doc, 0), "observed.test")), 1, 0, 0);
    json_decref(doc);
    tu_assert_contains(errout, "CAAML test 2: ");
    free(variant);
    free(text);
}

/* ---- --simulate ----------------------------------------------------------- */

/* A fake pst: `FAKE run BASE --out DIR ... --set k=v ...` writes DIR/args.txt
 * and DIR/summary.json with a_c = 0.5 (K - 1) (null beyond the saw's stop),
 * SF (l* 1.0 m) below K = 1.62, ARR (1.5 m) above; `mode` "never" gives no
 * crack at all, "refuse" exits 2 as pst run does for a point out of range. */
static char *write_fake_pst(const char *name, const char *mode)
{
    char text[4096];
    snprintf(text, sizeof text,
             "#!/bin/sh\n"
             "out=''; rho=''; D=''; psi=0; sc=''; stop=''\n"
             "[ '%s' = refuse ] && { echo 'pst: error: slab.density = 5 is out of range: allowed 20 .. 900 kg/m^3' >&2; exit 2; }\n"
             "while [ $# -gt 0 ]; do\n"
             "  case $1 in\n"
             "    --out) out=$2; shift 2 ;;\n"
             "    --set) case $2 in\n"
             "        slab.density=*) rho=${2#*=} ;; slab.thickness=*) D=${2#*=} ;; geometry.slope_deg=*) psi=${2#*=} ;;\n"
             "        weak_layer.compressive_strength=*) sc=${2#*=} ;; saw.stop_x=*) stop=${2#*=} ;;\n"
             "      esac; echo \"$2\" >> \"$out.args\"; shift 2 ;;\n"
             "    *) shift ;;\n"
             "  esac\n"
             "done\n"
             "mkdir -p \"$out\" && mv \"$out.args\" \"$out/args.txt\"\n"
             "awk -v rho=\"$rho\" -v D=\"$D\" -v psi=\"$psi\" -v sc=\"$sc\" -v stop=\"$stop\" -v mode='%s' 'BEGIN {\n"
             "  K = sc / (rho * 9.81 * D * cos(psi * 3.14159265358979 / 180)); ac = 0.5 * (K - 1)\n"
             "  if (mode == \"never\" || ac > stop) { o = \"NONE\"; a = \"null\"; l = \"null\"; r = \"null\" }\n"
             "  else if (K < 1.62) { o = \"SF\"; a = ac; l = 1.0; r = \"null\" } else { o = \"ARR\"; a = ac; l = \"null\"; r = 1.5 }\n"
             "  printf \"{\\\"program\\\": \\\"snowdem pst\\\", \\\"analysis\\\": {\\\"outcome\\\": \\\"%%s\\\", \\\"critical_length_m\\\": %%s, "
             "\\\"propagation_distance_m\\\": %%s, \\\"arrest_distance_m\\\": %%s, \\\"crack_speed_wl_front_mps\\\": 20}}\\n\", o, a, l, r\n"
             "}' > \"$out/summary.json\"\n",
             mode, mode);
    char *path = tu_write_temp(g_dir, name, text);
    assert_int_equal(chmod(path, 0755), 0);
    return path;
}

/* A table without the question's slab (so the search starts at K = 1.5)
 * whose base is a scene file the search reads the saw from. */
static void write_sim_table(char *table, size_t n)
{
    char *base = tu_write_temp(g_dir, "sim_base.ini", "[saw]\nspeed = 0.5\nstart_x = -0.01\n");
    char text[PATH_LEN + 512];
    snprintf(text, sizeof text, "# meta: base = %s\n# meta: column_length_m = 3\n" HEADER
             "0,100,0.2,1.2,SF,0.1,0.4,nan,10\n0,100,0.2,1.5,SF,0.2,0.4,nan,10\n", base);
    char *path = tu_write_temp(g_dir, "sim_table.csv", text);
    snprintf(table, n, "%s", path);
    free(path);
    free(base);
}

static void test_simulate_search(void **state)
{
    (void)state;
    static char out[16384], errout[16384];
    char table[PATH_LEN], dir[PATH_LEN + 16], path[PATH_LEN + 64];
    write_sim_table(table, sizeof table);
    char *fake = write_fake_pst("fake_pst.sh", "linear");
    snprintf(dir, sizeof dir, "%s/sim1", g_dir);
    char *argv[] = { "pst", "advise", "--simulate", "--density", "250", "--thickness", "0.4", "--slope", "30",
                     "--cut-length", "0.3", "--column-length", "2", "--table", table, "--out", dir, "--json", NULL };
    int st = run_cli(count_args(argv), argv, fake, out, errout);
    if (st) print_error("%s\n", errout);
    assert_int_equal(st, 0);
    tu_assert_contains(out, "\"source\": \"simulation\"");
    tu_assert_contains(out, "\"outcome\": \"SF\"");
    /* the fake prints a_c to 6 digits, so regula falsi lands within 1e-5 of 1.6 */
    tu_assert_close(json_get_number(out, "wl_strength_over_load"), 1.6, 1e-5, 0);
    tu_assert_close(json_get_number(out, "propagation_distance_m"), 1.0, 0, 0);
    tu_assert_close(json_get_number(out, "certainty"), 0.5, 0, 0);
    tu_assert_close(json_get_number(out, "simulation.trial_runs"), 4, 0, 0);
    tu_assert_close(json_number_at(out, "simulation.bracket_wl_strength_over_load", 1), sqrt(1.5 * 1.95), 1e-9, 0);
    /* the trials' --set values: E and sigma_t from density, K rho g D cos psi, the column, the saw's stop */
    snprintf(path, sizeof path, "%s/trial-3/args.txt", dir);
    char *args = slurp_file(path);
    assert_non_null(args);
    const char *e = strstr(args, "slab.youngs_modulus="), *sc = strstr(args, "weak_layer.compressive_strength=");
    assert_non_null(e);
    assert_non_null(sc);
    tu_assert_close(strtod(e + 20, NULL), snow_youngs_modulus(250), 1e-12, 0);
    tu_assert_close(strtod(sc + 32, NULL), json_get_number(out, "wl_compressive_strength_pa"), 1e-12, 0);
    tu_assert_close(strtod(sc + 32, NULL), 1.6 * 250 * 9.81 * 0.4 * cos(30 * M_PI / 180), 1e-5, 0);
    tu_assert_contains(args, "slab.tensile_strength=");
    tu_assert_contains(args, "geometry.column_length=2\n");
    const char *stop = strstr(args, "saw.stop_x="), *t_end = strstr(args, "run.t_end=");
    assert_non_null(stop);
    assert_non_null(t_end);
    tu_assert_close(strtod(stop + 11, NULL), 0.45, 1e-12, 0);             /* r_c + 0.15 m */
    tu_assert_close(strtod(t_end + 10, NULL), 0.46 / 0.5 + 0.3, 1e-12, 0); /* the saw's travel, then 0.3 s */
    tu_assert_contains(args, "geometry.slope_deg=30\n");
    free(args);
    free(fake);
}

static void test_simulate_refusals(void **state)
{
    (void)state;
    static char out[16384], errout[16384];
    char table[PATH_LEN], dir[PATH_LEN + 16];
    write_sim_table(table, sizeof table);
    char *never = write_fake_pst("never_pst.sh", "never"), *refuse = write_fake_pst("refuse_pst.sh", "refuse");
    snprintf(dir, sizeof dir, "%s/sim2", g_dir);
    char *argv[] = { "pst", "advise", "--simulate", "--density", "250", "--thickness", "0.4", "--cut-length", "0.3",
                     "--column-length", "2", "--table", table, "--out", dir, NULL };
    assert_int_equal(run_cli(count_args(argv), argv, never, out, errout), 2);
    tu_assert_contains(errout, "no trial strength gave a crack that ran on its own");
    assert_string_equal(out, "");
    assert_int_equal(run_cli(count_args(argv), argv, refuse, out, errout), 2);
    tu_assert_contains(errout, "allowed 20 .. 900");
    tu_assert_contains(errout, "outside what a scene allows");
    free(never);
    free(refuse);
}

/* ---- main ----------------------------------------------------------------- */

int main(void)
{
    char pst[PATH_LEN];
    if (find_pst("test_advise", 1, g_root, sizeof g_root, pst, sizeof pst)) return 1;
    snprintf(g_table, sizeof g_table, "%s/tests/data/advise_small.csv", g_root);
    g_dir = make_temp_dir("advise");
    if (!g_dir) return 1;
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_read_small),
        cmocka_unit_test(test_between_strengths),
        cmocka_unit_test(test_tabulated_ac),
        cmocka_unit_test(test_arrest_and_column),
        cmocka_unit_test(test_sf_and_column),
        cmocka_unit_test(test_sf_ran_to_end),
        cmocka_unit_test(test_cell_centre_tie),
        cmocka_unit_test(test_between_slopes),
        cmocka_unit_test(test_refusals),
        cmocka_unit_test(test_malformed),
        cmocka_unit_test(test_cli_answers),
        cmocka_unit_test(test_cli_errors),
        cmocka_unit_test(test_caaml_cli),
        cmocka_unit_test(test_simulate_search),
        cmocka_unit_test(test_simulate_refusals),
    };
    int failed = cmocka_run_group_tests_name("advise", tests, NULL, NULL);
    remove_tree(g_dir);
    return failed;
}
