/* test_caaml.c -- the CAAML v6 snow-profile reader (src/io/caaml.c) and the
 * questions made from a profile's PSTs (src/advise/advise_caaml.c).
 *
 * On the two profiles of tests/data/caaml/, written from the schema's
 * documentation:
 *   - two_tests.xml (prefixed caaml: form, uom cm, a densityProfile, an ECT
 *     to skip, three PSTs of which one noFailure): slope 20 deg, the slab
 *     density over the top 40 cm (150 and 250 kg/m^3 over 20 cm each) 200,
 *     thickness 0.40 cos 20 = 0.37588 m, test 1 SF r_c 0.25 of 1.5 m with a
 *     3 cm failure layer, test 2 End r_c 0.20 of 2.0 m;
 *   - default_ns.xml (default namespace, uom m, densities in stratProfile):
 *     slope 10 deg, test 1 at 0.50 m: density (180 0.30 + 220 0.20) / 0.50 =
 *     196, Arr, r_c 0.30 of 1.20 m; test 2 at 0.30 m: 180, End;
 *   - the scene of `pst run --caaml` for test 1: its --set list (density,
 *     thickness, slope, E and sigma_t from density, column, weak-layer
 *     thickness);
 *   - malformed variants of two_tests.xml, each refused with the element (or
 *     the XML error's line) named: not XML, another namespace (CAAML 5),
 *     another root, no PST, a missing cutLength, a negative thickness, an
 *     absurd density, a length unit of inches, a cut longer than its column,
 *     an unknown result, a slope of 95 deg, a bottom-up profile; a layer above
 *     the failure layer without density (refused, then filled by --density),
 *     and a gap in the density profile;
 *   - `pst run SCENE --caaml default_ns.xml --test 1` (a few steps): the run's
 *     parameters are the profile's (density 196, thickness 0.50 cos 10, slope
 *     10, column 1.2 m, failure layer 2 cm), a --set on the command line wins;
 *     a profile that is not CAAML v6 exits 2 before anything is written;
 *   - the README's worked example, params/examples/field_profile.xml: slope
 *     15 deg, two PSTs at 45 cm, the slab (160 0.25 + 230 0.20) / 0.45 =
 *     191.1 kg/m^3 and 0.45 cos 15 = 0.4347 m thick, test 1 SF r_c 0.20 of
 *     1.5 m, test 2 End r_c 0.22 of 1.0 m, a 2 cm failure layer; and the
 *     README's text of its answer is what `pst advise --caaml` prints from
 *     the shipped table (rebuilding the table means updating the README).
 * Tolerances: the profile's numbers are exact decimals: 1e-12.
 */
#include "testutil.h"

#include "advise/advise.h"
#include "io/caaml.h"

#include <math.h>

#define PATH_LEN 4096
#include "fsutil.h"
#include "child.h"
#include "jsontest.h"

#define ERRLEN 2048

static char g_root[PATH_LEN - 128];
static char *g_dir;
static char *g_two;   /* the text of two_tests.xml */

static void data_path(char *buf, size_t n, const char *name)
{
    snprintf(buf, n, "%s/tests/data/caaml/%s", g_root, name);
}

static void test_prefixed_cm(void **state)
{
    (void)state;
    char path[PATH_LEN], err[ERRLEN];
    data_path(path, sizeof path, "two_tests.xml");
    CaamlProfile p;
    if (caaml_read(path, &p, err, sizeof err)) fail_msg("%s", err);
    tu_assert_close(p.slope_deg, 20, 0, 0);
    assert_int_equal(p.n_pst, 3);
    assert_int_equal(p.n_density, 2);
    assert_int_equal(p.n_layer, 3);
    tu_assert_close(p.pst[0].cut_length_m, 0.25, 1e-12, 0);
    tu_assert_close(p.pst[0].column_length_m, 1.5, 1e-12, 0);
    tu_assert_close(p.pst[0].wl_thickness_m, 0.03, 1e-12, 0);
    assert_int_equal(p.pst[0].outcome, OUTCOME_SF);
    assert_int_equal(p.pst[1].outcome, OUTCOME_END);
    assert_true(isnan(p.pst[1].wl_thickness_m));
    assert_int_equal(p.pst[2].failed, 0);
    double rho;
    assert_int_equal(caaml_slab_density(&p, 0.40, NAN, &rho, err, sizeof err), 0);
    tu_assert_close(rho, 200, 1e-12, 0);
    caaml_free(&p);

    AdviseCase *c;
    int n;
    if (advise_cases_from_caaml(path, 0, NAN, NAN, &c, &n, err, sizeof err)) fail_msg("%s", err);
    assert_int_equal(n, 2);
    tu_assert_close(c[0].q.thickness_m, 0.40 * cos(20 * M_PI / 180), 1e-12, 0);
    tu_assert_close(c[0].q.density_kg_m3, 200, 1e-12, 0);
    assert_int_equal(c[0].test, 1);
    assert_int_equal(c[1].test, 2);
    tu_assert_close(c[1].q.column_length_m, 2.0, 1e-12, 0);
    assert_int_equal(c[1].observed, OUTCOME_END);
    free(c);
}

static void test_default_namespace_m(void **state)
{
    (void)state;
    char path[PATH_LEN], err[ERRLEN];
    data_path(path, sizeof path, "default_ns.xml");
    AdviseCase *c;
    int n;
    if (advise_cases_from_caaml(path, 0, NAN, NAN, &c, &n, err, sizeof err)) fail_msg("%s", err);
    assert_int_equal(n, 2);
    tu_assert_close(c[0].q.density_kg_m3, 196, 1e-12, 0);
    tu_assert_close(c[0].q.thickness_m, 0.50 * cos(10 * M_PI / 180), 1e-12, 0);
    tu_assert_close(c[0].q.cut_length_m, 0.30, 1e-12, 0);
    tu_assert_close(c[0].q.column_length_m, 1.20, 1e-12, 0);
    tu_assert_close(c[0].wl_thickness_m, 0.02, 1e-12, 0);
    assert_int_equal(c[0].observed, OUTCOME_ARR);
    tu_assert_close(c[1].q.density_kg_m3, 180, 1e-12, 0);
    free(c);
    if (advise_cases_from_caaml(path, 2, NAN, NAN, &c, &n, err, sizeof err)) fail_msg("%s", err);
    assert_int_equal(n, 1);
    assert_int_equal(c[0].test, 2);
    free(c);
}

/* pst run --caaml: the scene's --set list of test 1 (strength given: no table). */
static void test_run_sets(void **state)
{
    (void)state;
    char path[PATH_LEN], err[ERRLEN], set[ADVISE_RUN_SETS][96];
    data_path(path, sizeof path, "two_tests.xml");
    assert_int_equal(advise_caaml_run_sets(path, 0, NAN, 1, set, err, sizeof err), -1);
    tu_assert_contains(err, "has 2 PSTs: choose one with --test N");
    const int n = advise_caaml_run_sets(path, 1, NAN, 1, set, err, sizeof err);
    if (n < 0) fail_msg("%s", err);
    assert_int_equal(n, 7);
    assert_string_equal(set[0], "slab.density=200");
    tu_assert_contains(set[1], "slab.thickness=0.3758");
    assert_string_equal(set[2], "geometry.slope_deg=20");
    tu_assert_contains(set[3], "slab.youngs_modulus=");
    tu_assert_contains(set[4], "slab.tensile_strength=");
    assert_string_equal(set[5], "geometry.column_length=1.5");
    assert_string_equal(set[6], "weak_layer.thickness=0.03");
}

/* two_tests.xml with `from` replaced by `to`, read: status and message. */
static int read_variant(const char *name, const char *from, const char *to, char *err)
{
    char *path = tu_write_variant(g_dir, name, g_two, from, to);
    CaamlProfile p;
    const int st = caaml_read(path, &p, err, ERRLEN);
    if (!st) caaml_free(&p);
    free(path);
    return st;
}

static void test_malformed(void **state)
{
    (void)state;
    static const struct {
        const char *name, *from, *to, *want[2];
    } cases[] = {
        { "truncated.xml", "</caaml:SnowProfile>", "", { "truncated.xml:", "not XML" } },
        { "v5.xml", "http://caaml.org/Schemas/SnowProfileIACS/v6.0.3", "http://caaml.org/Schemas/V5.0/Profiles/SnowProfileIACS",
          { "element SnowProfile: not a CAAML v6 snow profile", "V5.0" } },
        { "mismatched.xml", "<caaml:stbTests>", "<caaml:stbTestsX>", { "mismatched.xml:", "not XML" } },
        { "no_cut.xml", "<caaml:cutLength uom=\"cm\">25</caaml:cutLength>", "", { "element Results: has no cutLength", "" } },
        { "negative.xml", "<caaml:thickness uom=\"cm\">20</caaml:thickness>", "<caaml:thickness uom=\"cm\">-20</caaml:thickness>",
          { "element thickness: -20 cm is not a length in (0, 50 m", "" } },
        { "absurd.xml", "<caaml:density uom=\"kgm-3\">150</caaml:density>", "<caaml:density uom=\"kgm-3\">2000</caaml:density>",
          { "element density: 2000 kg/m^3 is not a snow density", "" } },
        { "inches.xml", "<caaml:cutLength uom=\"cm\">25", "<caaml:cutLength uom=\"in\">10",
          { "element cutLength: uom 'in' is not a length unit (allowed cm, m, mm)", "" } },
        { "longcut.xml", "<caaml:cutLength uom=\"cm\">25", "<caaml:cutLength uom=\"cm\">250",
          { "element cutLength: 2.5 m is not shorter than the columnLength 1.5 m", "" } },
        { "result.xml", ">SF</caaml:fracturePropagation>", ">Maybe</caaml:fracturePropagation>",
          { "element fracturePropagation: 'Maybe' is not a PST result (allowed End, SF, Arr)", "" } },
        { "steep.xml", "<caaml:position>20</caaml:position>", "<caaml:position>95</caaml:position>",
          { "element position: 95 deg is not a slope angle in [0, 90)", "" } },
        { "bottom_up.xml", "dir=\"top down\"", "dir=\"bottom up\"", { "element SnowProfileMeasurements: dir = 'bottom up'", "" } },
        { "nan.xml", "<caaml:columnLength uom=\"cm\">150", "<caaml:columnLength uom=\"cm\">lots",
          { "element columnLength: 'lots' is not a number", "" } },
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        char err[ERRLEN] = "";
        assert_int_not_equal(read_variant(cases[k].name, cases[k].from, cases[k].to, err), 0);
        for (int m = 0; m < 2; m++) tu_assert_contains(err, cases[k].want[m]);
    }
    /* another root element in the right namespace; a profile without any PropSawTest */
    char err[ERRLEN];
    assert_int_not_equal(read_variant("root.xml", "<caaml:SnowProfile xmlns", "<caaml:Avalanche xmlns", err), 0);
    tu_assert_contains(err, "not XML"); /* the closing tag no longer matches */
    char *path = tu_write_temp(g_dir, "wrong_root.xml",
                               "<?xml version=\"1.0\"?>\n<Avalanche xmlns=\"http://caaml.org/Schemas/SnowProfileIACS/v6.0.3\"/>\n");
    CaamlProfile p;
    assert_int_not_equal(caaml_read(path, &p, err, sizeof err), 0);
    tu_assert_contains(err, "wrong_root.xml:2: element Avalanche: not a CAAML v6 snow profile");
    free(path);
    const char *pst = strstr(g_two, "<caaml:stbTests>"), *end = strstr(g_two, "</caaml:stbTests>");
    char *text = malloc(strlen(g_two) + 1);
    assert_non_null(text);
    snprintf(text, strlen(g_two) + 1, "%.*s<caaml:stbTests>%s", (int)(pst - g_two), g_two, end);
    path = tu_write_temp(g_dir, "no_tests.xml", text);
    assert_int_not_equal(caaml_read(path, &p, err, sizeof err), 0);
    tu_assert_contains(err, "element stbTests: has no PropSawTest");
    free(path);
    free(text);
}

/* A slab layer without density: refused naming it, filled by --density; a gap. */
static void test_missing_density(void **state)
{
    (void)state;
    char path[PATH_LEN], err[ERRLEN];
    data_path(path, sizeof path, "default_ns.xml");
    char *text = slurp_file(path);
    assert_non_null(text);
    char *at = strstr(text, "<density uom=\"kgm-3\">220</density>");
    assert_non_null(at);
    memset(at, ' ', strlen("<density uom=\"kgm-3\">220</density>"));
    char *variant = tu_write_temp(g_dir, "no_density.xml", text);
    AdviseCase *c;
    int n;
    assert_int_not_equal(advise_cases_from_caaml(variant, 1, NAN, NAN, &c, &n, err, sizeof err), 0);
    tu_assert_contains(err, "no_density.xml:23: element Layer: the layer at depth 0.3 m above the failure layer");
    tu_assert_contains(err, "--density RHO");
    if (advise_cases_from_caaml(variant, 1, 200, NAN, &c, &n, err, sizeof err)) fail_msg("%s", err);
    tu_assert_close(c[0].q.density_kg_m3, (180 * 0.3 + 200 * 0.2) / 0.5, 1e-12, 0);
    free(c);
    /* a layer missing altogether: 0.20 m of the 0.50 m above test 1 uncovered */
    at = strstr(text, "<depthTop uom=\"m\">0.30</depthTop>");
    assert_non_null(at);
    memcpy(at, "<depthTop uom=\"m\">0.60</depthTop>", strlen("<depthTop uom=\"m\">0.60</depthTop>"));
    free(variant);
    variant = tu_write_temp(g_dir, "gap.xml", text);
    assert_int_not_equal(advise_cases_from_caaml(variant, 1, NAN, NAN, &c, &n, err, sizeof err), 0);
    tu_assert_contains(err, "the stratProfile layers cover 0.3 m of the 0.5 m above the failure layer");
    free(variant);
    free(text);
}

/* pst run --caaml: the scene gets the profile's slab, slope, column and weak
 * layer (a few steps of the run; the strength given, so no table needed). */
static void test_pst_run_caaml(void **state)
{
    (void)state;
    char scene[PATH_LEN], profile[PATH_LEN], out[PATH_LEN + 16], path[PATH_LEN + 64], pst[PATH_LEN];
    snprintf(pst, sizeof pst, "%s/bin/pst", g_root);
    snprintf(scene, sizeof scene, "%s/params/pst_default.ini", g_root);
    data_path(profile, sizeof profile, "default_ns.xml");
    snprintf(out, sizeof out, "%s/run", g_dir);
    Result r = run_child(pst, ARGS("run", scene, "--caaml", profile, "--test", "1", "--out", out, "--quiet", "--threads", "1",
                                   "--set", "weak_layer.compressive_strength=900", "--set", "run.t_end=0.0005", "--set",
                                   "run.settle_time=0.0005", "--set", "output.plots=off"),
                         g_dir, 120, "pst run --caaml");
    if (r.status) print_error("%s\n", r.err);
    assert_int_equal(r.status, 0);
    tu_assert_contains(r.err, "--caaml");
    tu_assert_contains(r.err, "--set weak_layer.thickness=0.02");
    result_free(&r);
    snprintf(path, sizeof path, "%s/summary.json", out);
    char *json = slurp_file(path);
    assert_non_null(json);
    tu_assert_close(json_get_number(json, "parameters.slab.density"), 196, 1e-12, 0);
    tu_assert_close(json_get_number(json, "parameters.slab.thickness"), 0.5 * cos(10 * M_PI / 180), 1e-12, 0);
    tu_assert_close(json_get_number(json, "parameters.geometry.slope_deg"), 10, 0, 0);
    tu_assert_close(json_get_number(json, "parameters.geometry.column_length"), 1.2, 1e-12, 0);
    tu_assert_close(json_get_number(json, "parameters.weak_layer.thickness"), 0.02, 1e-12, 0);
    tu_assert_close(json_get_number(json, "parameters.weak_layer.compressive_strength"), 900, 0, 0); /* --set wins */
    free(json);
    /* a profile the reader refuses: exit 2 before anything is written */
    char *bad = tu_write_temp(g_dir, "bad.xml", "<?xml version=\"1.0\"?><SnowProfile/>\n");
    snprintf(out, sizeof out, "%s/run_bad", g_dir);
    r = run_child(pst, ARGS("run", scene, "--caaml", bad, "--out", out), g_dir, 60, "pst run --caaml");
    assert_int_equal(r.status, 2);
    tu_assert_contains(r.err, "element SnowProfile: not a CAAML v6 snow profile");
    assert_false(exists(out));
    result_free(&r);
    free(bad);
}

/* The shipped example of README.md, "From your field book to a prediction". */
static void test_shipped_example(void **state)
{
    (void)state;
    char path[PATH_LEN], err[ERRLEN];
    snprintf(path, sizeof path, "%s/params/examples/field_profile.xml", g_root);
    AdviseCase *c;
    int n;
    if (advise_cases_from_caaml(path, 0, NAN, NAN, &c, &n, err, sizeof err)) fail_msg("%s", err);
    assert_int_equal(n, 2);
    for (int k = 0; k < 2; k++) {
        tu_assert_close(c[k].q.slope_deg, 15, 0, 0);
        tu_assert_close(c[k].q.density_kg_m3, (160 * 0.25 + 230 * 0.20) / 0.45, 1e-12, 0);
        tu_assert_close(c[k].q.thickness_m, 0.45 * cos(15 * M_PI / 180), 1e-12, 0);
        tu_assert_close(c[k].wl_thickness_m, 0.02, 1e-12, 0);
    }
    tu_assert_close(c[0].q.cut_length_m, 0.20, 1e-12, 0);
    tu_assert_close(c[0].q.column_length_m, 1.5, 1e-12, 0);
    assert_int_equal(c[0].observed, OUTCOME_SF);
    tu_assert_close(c[1].q.cut_length_m, 0.22, 1e-12, 0);
    tu_assert_close(c[1].q.column_length_m, 1.0, 1e-12, 0);
    assert_int_equal(c[1].observed, OUTCOME_END);
    free(c);
}

/* README.md's block between the worked-example comments, its 4-space indent
 * removed (malloc'd). */
static char *readme_example(void)
{
    char path[PATH_LEN];
    snprintf(path, sizeof path, "%s/README.md", g_root);
    char *readme = slurp_file(path);
    if (!readme) fail_msg("cannot read %s", path);
    const char *open = "<!-- worked example: bin/pst advise --caaml params/examples/field_profile.xml -->\n\n";
    const char *from = strstr(readme, open), *to = strstr(readme, "\n<!-- end of the worked example -->");
    if (!from || !to || to < from) fail_msg("%s: no worked-example block", path);
    from += strlen(open);
    char *text = malloc((size_t)(to - from) + 1), *w = text;
    assert_non_null(text);
    for (const char *line = from; line < to;) {
        const char *nl = memchr(line, '\n', (size_t)(to - line));
        const char *end = nl ? nl + 1 : to;
        if (!strncmp(line, "    ", 4)) line += 4;
        memcpy(w, line, (size_t)(end - line));
        w += end - line;
        line = end;
    }
    *w = '\0';
    free(readme);
    return text;
}

static void test_readme_example_current(void **state)
{
    (void)state;
    char pst[PATH_LEN], cwd[PATH_LEN];
    snprintf(pst, sizeof pst, "%s/bin/pst", g_root);
    assert_non_null(getcwd(cwd, sizeof cwd));
    assert_int_equal(chdir(g_root), 0);
    Result r = run_child(pst, ARGS("advise", "--caaml", "params/examples/field_profile.xml"), g_dir, 60, "pst advise --caaml");
    assert_int_equal(chdir(cwd), 0);
    if (r.status) print_error("%s\n", r.err);
    assert_int_equal(r.status, 0);
    char *want = readme_example();
    if (strcmp(r.out, want))
        fail_msg("README.md's worked example is stale: put the output of `bin/pst advise --caaml "
                 "params/examples/field_profile.xml` (4-space indented) between its comments; the program prints:\n%s", r.out);
    free(want);
    result_free(&r);
}

int main(void)
{
    char pst[PATH_LEN], path[PATH_LEN];
    if (find_pst("test_caaml", 1, g_root, sizeof g_root, pst, sizeof pst)) return 1;
    data_path(path, sizeof path, "two_tests.xml");
    g_two = slurp_file(path);
    g_dir = make_temp_dir("caaml");
    if (!g_dir || !g_two) return 1;
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_prefixed_cm),
        cmocka_unit_test(test_default_namespace_m),
        cmocka_unit_test(test_run_sets),
        cmocka_unit_test(test_malformed),
        cmocka_unit_test(test_missing_density),
        cmocka_unit_test(test_pst_run_caaml),
        cmocka_unit_test(test_shipped_example),
        cmocka_unit_test(test_readme_example_current),
    };
    int failed = cmocka_run_group_tests_name("caaml", tests, NULL, NULL);
    remove_tree(g_dir);
    free(g_two);
    return failed;
}
