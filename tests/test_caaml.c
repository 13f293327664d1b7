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
 *     an unknown result, a slope of 95 deg, a bottom-up profile; a layer
 *     above the failure layer without density (its neighbours' density), a
 *     profile without any (refused, then filled by --density), and a gap in
 *     the stratigraphy (refused);
 *   - issue 19's profiles as SnowPilot writes them: density samples 4 cm
 *     every 10 cm (interpolated: by hand 95.9 / 0.52 kg/m^3 over 0.52 m, with
 *     the lengths measured, interpolated and extrapolated), three PSTs with
 *     failure depths as depthTop in cm and m, the same file in SnowPilot's
 *     unprefixed form (root in no namespace, caaml prefix declared), point
 *     samples without thickness, a stratigraphy layer without density
 *     between two with;
 *   - issue 21's hostile files, through bin/pst advise --caaml: exit 2 with
 *     one line on stderr (libxml2 prints nothing), within 1 s of CPU and 100
 *     MB: a 100 kB entity used 20,000 times, billion laughs, an external
 *     entity, a gzip file, a file over 1 MiB, the most nodes 1 MiB holds, a
 *     directory, text after a
 *     number or a result (it used to be cut off), -0, 0x1p4, +25, 1e-320,
 *     inf, nan, "", "25 25", "25,5", markup inside a value, overlapping
 *     layers, namespaces that only begin like CAAML v6's; and a 300-digit
 *     number read whole (30 cm, not 300), one beyond CAAML_MAX_TEXT refused;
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
          { "element thickness: '-20' is not a number", "" } },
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

/* Layers without a density take it from their neighbours (flat below the
 * last); a profile with no density at all is refused, then filled by
 * --density; a gap in the stratigraphy is refused. */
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
    /* 0.30 .. 0.50 m below the only sample (180 over 0 .. 0.30 m): its density */
    if (advise_cases_from_caaml(variant, 1, NAN, NAN, &c, &n, err, sizeof err)) fail_msg("%s", err);
    tu_assert_close(c[0].q.density_kg_m3, 180, 1e-12, 0);
    free(c);
    CaamlProfile p;
    CaamlDensity d;
    if (caaml_read(variant, &p, err, sizeof err)) fail_msg("%s", err);
    assert_int_equal(caaml_slab_density_info(&p, 0.5, 250, &d, err, sizeof err), 0);
    assert_string_equal(d.source, "stratProfile");
    assert_int_equal(d.n_samples, 1);
    tu_assert_close(d.rho, 180, 1e-12, 0); /* the file has a density: --density is not used */
    tu_assert_close(d.measured_m, 0.3, 1e-12, 0);
    tu_assert_close(d.extrapolated_m, 0.2, 1e-12, 0);
    caaml_free(&p);
    free(variant);
    /* no density anywhere: refused, then --density */
    at = strstr(text, "<density uom=\"kgm-3\">180</density>");
    assert_non_null(at);
    memset(at, ' ', strlen("<density uom=\"kgm-3\">180</density>"));
    variant = tu_write_temp(g_dir, "none.xml", text);
    assert_int_not_equal(advise_cases_from_caaml(variant, 1, NAN, NAN, &c, &n, err, sizeof err), 0);
    tu_assert_contains(err, "none.xml: the profile gives no density");
    tu_assert_contains(err, "--density RHO");
    if (advise_cases_from_caaml(variant, 1, 200, NAN, &c, &n, err, sizeof err)) fail_msg("%s", err);
    tu_assert_close(c[0].q.density_kg_m3, 200, 1e-12, 0);
    free(c);
    free(variant);
    /* a layer moved: the stratigraphy leaves 0.30 .. 0.50 m out */
    at = strstr(text, "<depthTop uom=\"m\">0.30</depthTop>");
    assert_non_null(at);
    memcpy(at, "<depthTop uom=\"m\">0.60</depthTop>", strlen("<depthTop uom=\"m\">0.60</depthTop>"));
    variant = tu_write_temp(g_dir, "gap.xml", text);
    assert_int_not_equal(advise_cases_from_caaml(variant, 1, NAN, NAN, &c, &n, err, sizeof err), 0);
    tu_assert_contains(err, "gap.xml:29: element Layer: the stratProfile leaves 0.3 .. 0.5 m out");
    free(variant);
    free(text);
}

/* ---- profiles as SnowPilot and niViz write them (issue 19) ----------------------------- */

/* A profile: root element open tag, then the measurements' inner XML. */
static char *profile_text(const char *root_open, const char *root_close, const char *p, const char *inner)
{
    const char *fmt = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n%s\n"
                      "<%slocRef><%svalidSlopeAngle><%sSlopeAnglePosition uom=\"deg\"><%sposition>30</%sposition>"
                      "</%sSlopeAnglePosition></%svalidSlopeAngle></%slocRef>\n"
                      "<%ssnowProfileResultsOf><%sSnowProfileMeasurements dir=\"top down\">\n%s\n"
                      "</%sSnowProfileMeasurements></%ssnowProfileResultsOf>\n%s\n";
    const size_t n = strlen(fmt) + strlen(root_open) + strlen(root_close) + 16 * strlen(p) + strlen(inner) + 1;
    char *text = malloc(n);
    assert_non_null(text);
    snprintf(text, n, fmt, root_open, p, p, p, p, p, p, p, p, p, p, inner, p, p, root_close);
    return text;
}

#define NS_V6 "http://caaml.org/Schemas/SnowProfileIACS/v6.0.3"
#define PREFIXED "<caaml:SnowProfile xmlns:caaml=\"" NS_V6 "\" xmlns:gml=\"http://www.opengis.net/gml\">"

/* SnowPilot's density samples, 4 cm every 10 cm above a failure at 52 cm,
 * and three PSTs on it (depths in cm and in m). */
static const char SAMPLES[] =
    "<caaml:stratProfile>"
    "<caaml:Layer><caaml:depthTop uom=\"cm\">0</caaml:depthTop><caaml:thickness uom=\"cm\">30</caaml:thickness></caaml:Layer>"
    "<caaml:Layer><caaml:depthTop uom=\"cm\">30</caaml:depthTop><caaml:thickness uom=\"cm\">22</caaml:thickness></caaml:Layer>"
    "<caaml:Layer><caaml:depthTop uom=\"cm\">52</caaml:depthTop><caaml:thickness uom=\"cm\">3</caaml:thickness></caaml:Layer>"
    "</caaml:stratProfile>\n<caaml:densityProfile>"
    "<caaml:Layer><caaml:depthTop uom=\"cm\">0</caaml:depthTop><caaml:thickness uom=\"cm\">4</caaml:thickness><caaml:density uom=\"kgm-3\">120</caaml:density></caaml:Layer>"
    "<caaml:Layer><caaml:depthTop uom=\"cm\">10</caaml:depthTop><caaml:thickness uom=\"cm\">4</caaml:thickness><caaml:density uom=\"kgm-3\">150</caaml:density></caaml:Layer>"
    "<caaml:Layer><caaml:depthTop uom=\"cm\">20</caaml:depthTop><caaml:thickness uom=\"cm\">4</caaml:thickness><caaml:density uom=\"kgm-3\">180</caaml:density></caaml:Layer>"
    "<caaml:Layer><caaml:depthTop uom=\"cm\">30</caaml:depthTop><caaml:thickness uom=\"cm\">4</caaml:thickness><caaml:density uom=\"kgm-3\">200</caaml:density></caaml:Layer>"
    "<caaml:Layer><caaml:depthTop uom=\"cm\">40</caaml:depthTop><caaml:thickness uom=\"cm\">4</caaml:thickness><caaml:density uom=\"kgm-3\">230</caaml:density></caaml:Layer>"
    "</caaml:densityProfile>\n<caaml:stbTests>"
    "<caaml:PropSawTest><caaml:failedOn><caaml:Layer><caaml:depthTop uom=\"cm\">52</caaml:depthTop></caaml:Layer>"
    "<caaml:Results><caaml:fracturePropagation>SF</caaml:fracturePropagation><caaml:cutLength uom=\"cm\">28</caaml:cutLength>"
    "<caaml:columnLength uom=\"cm\">150</caaml:columnLength></caaml:Results></caaml:failedOn></caaml:PropSawTest>"
    "<caaml:PropSawTest><caaml:failedOn><caaml:Layer><caaml:depthTop uom=\"m\">0.52</caaml:depthTop></caaml:Layer>"
    "<caaml:Results><caaml:fracturePropagation>End</caaml:fracturePropagation><caaml:cutLength uom=\"m\">0.31</caaml:cutLength>"
    "<caaml:columnLength uom=\"m\">1.0</caaml:columnLength></caaml:Results></caaml:failedOn></caaml:PropSawTest>"
    "<caaml:PropSawTest><caaml:failedOn><caaml:Layer><caaml:depthTop uom=\"cm\">30</caaml:depthTop></caaml:Layer>"
    "<caaml:Results><caaml:fracturePropagation>Arr</caaml:fracturePropagation><caaml:cutLength uom=\"cm\">40</caaml:cutLength>"
    "<caaml:columnLength uom=\"cm\">120</caaml:columnLength></caaml:Results></caaml:failedOn></caaml:PropSawTest>"
    "</caaml:stbTests>";

/* By hand: inside the samples 0.04 (120 + 150 + 180 + 200 + 230) = 35.2,
 * between them 0.06 (135 + 165 + 190 + 215) = 42.3, below the last 0.08 230
 * = 18.4 kg/m^2: 95.9 / 0.52 kg/m^3 over the 0.52 m slab. */
static void check_samples(const char *path)
{
    char err[ERRLEN];
    CaamlProfile p;
    if (caaml_read(path, &p, err, sizeof err)) fail_msg("%s", err);
    assert_int_equal(p.n_pst, 3);
    assert_int_equal(p.n_density, 5);
    CaamlDensity d;
    assert_int_equal(caaml_slab_density_info(&p, 0.52, NAN, &d, err, sizeof err), 0);
    assert_string_equal(d.source, "densityProfile");
    assert_int_equal(d.n_samples, 5);
    tu_assert_close(d.rho, 95.9 / 0.52, 1e-12, 0);
    tu_assert_close(d.measured_m, 0.20, 1e-12, 0);
    tu_assert_close(d.interpolated_m, 0.24, 1e-12, 0);
    tu_assert_close(d.extrapolated_m, 0.08, 1e-12, 0);
    /* above 0.30 m: 0.04 (120 + 150 + 180) + 0.06 (135 + 165 + 190) = 47.4 kg/m^2 */
    assert_int_equal(caaml_slab_density_info(&p, 0.30, NAN, &d, err, sizeof err), 0);
    tu_assert_close(d.rho, 47.4 / 0.30, 1e-12, 0);
    caaml_free(&p);
    AdviseCase *c;
    int n;
    if (advise_cases_from_caaml(path, 0, NAN, NAN, &c, &n, err, sizeof err)) fail_msg("%s", err);
    assert_int_equal(n, 3);
    for (int k = 0; k < 2; k++) {
        tu_assert_close(c[k].q.density_kg_m3, 95.9 / 0.52, 1e-12, 0);
        tu_assert_close(c[k].q.thickness_m, 0.52 * cos(30 * M_PI / 180), 1e-12, 0);
    }
    tu_assert_close(c[0].q.cut_length_m, 0.28, 1e-12, 0);
    tu_assert_close(c[1].q.cut_length_m, 0.31, 1e-12, 0);
    tu_assert_close(c[1].q.column_length_m, 1.0, 1e-12, 0);
    assert_int_equal(c[0].observed, OUTCOME_SF);
    assert_int_equal(c[1].observed, OUTCOME_END);
    assert_int_equal(c[2].observed, OUTCOME_ARR);
    tu_assert_close(c[2].q.density_kg_m3, 47.4 / 0.30, 1e-12, 0);
    free(c);
}

static void test_density_samples(void **state)
{
    (void)state;
    char *text = profile_text(PREFIXED, "</caaml:SnowProfile>", "caaml:", SAMPLES);
    char *path = tu_write_temp(g_dir, "samples.xml", text);
    check_samples(path);
    free(path);
    free(text);
    /* as some SnowPilot exports write it: the root in no namespace, the
     * caaml prefix declared on it, every element unprefixed */
    char *plain = malloc(sizeof SAMPLES);
    assert_non_null(plain);
    size_t w = 0;
    for (const char *r = SAMPLES; *r;) {
        if (!strncmp(r, "caaml:", 6)) r += 6;
        else plain[w++] = *r++;
    }
    plain[w] = '\0';
    text = profile_text("<SnowProfile xmlns:caaml=\"" NS_V6 "\">", "</SnowProfile>", "", plain);
    path = tu_write_temp(g_dir, "snowpilot_plain.xml", text);
    check_samples(path);
    free(path);
    free(text);
    free(plain);
}

/* Point samples (no thickness) and a stratigraphy whose middle layer has no
 * density: linear between the neighbours. */
static void test_density_points(void **state)
{
    (void)state;
    static const char inner[] =
        "<caaml:stratProfile>"
        "<caaml:Layer><caaml:depthTop uom=\"cm\">0</caaml:depthTop><caaml:thickness uom=\"cm\">10</caaml:thickness><caaml:density uom=\"kgm-3\">100</caaml:density></caaml:Layer>"
        "<caaml:Layer><caaml:depthTop uom=\"cm\">10</caaml:depthTop><caaml:thickness uom=\"cm\">20</caaml:thickness></caaml:Layer>"
        "<caaml:Layer><caaml:depthTop uom=\"cm\">30</caaml:depthTop><caaml:thickness uom=\"cm\">10</caaml:thickness><caaml:density uom=\"kgm-3\">300</caaml:density></caaml:Layer>"
        "</caaml:stratProfile><caaml:stbTests><caaml:PropSawTest><caaml:failedOn><caaml:Layer><caaml:depthTop uom=\"cm\">40</caaml:depthTop>"
        "</caaml:Layer><caaml:Results><caaml:fracturePropagation>End</caaml:fracturePropagation><caaml:cutLength uom=\"cm\">30</caaml:cutLength>"
        "<caaml:columnLength uom=\"cm\">100</caaml:columnLength></caaml:Results></caaml:failedOn></caaml:PropSawTest></caaml:stbTests>";
    char *text = profile_text(PREFIXED, "</caaml:SnowProfile>", "caaml:", inner);
    char *path = tu_write_temp(g_dir, "middle.xml", text);
    char err[ERRLEN];
    CaamlProfile p;
    CaamlDensity d;
    if (caaml_read(path, &p, err, sizeof err)) fail_msg("%s", err);
    /* 0.1 100 + 0.2 (100 + 300) / 2 + 0.1 300 = 80 kg/m^2 over 0.4 m */
    assert_int_equal(caaml_slab_density_info(&p, 0.40, NAN, &d, err, sizeof err), 0);
    tu_assert_close(d.rho, 200, 1e-12, 0);
    tu_assert_close(d.interpolated_m, 0.2, 1e-12, 0);
    /* above 0.20 m: 0.1 100 + 0.1 150 (the mean of 100 .. 200) = 25 kg/m^2 */
    assert_int_equal(caaml_slab_density_info(&p, 0.20, NAN, &d, err, sizeof err), 0);
    tu_assert_close(d.rho, 125, 1e-12, 0);
    caaml_free(&p);
    free(path);
    free(text);
    static const char points[] =
        "<caaml:densityProfile>"
        "<caaml:Layer><caaml:depthTop uom=\"cm\">10</caaml:depthTop><caaml:density uom=\"kgm-3\">100</caaml:density></caaml:Layer>"
        "<caaml:Layer><caaml:depthTop uom=\"cm\">30</caaml:depthTop><caaml:density uom=\"kgm-3\">200</caaml:density></caaml:Layer>"
        "</caaml:densityProfile><caaml:stbTests><caaml:PropSawTest><caaml:noFailure/></caaml:PropSawTest></caaml:stbTests>";
    text = profile_text(PREFIXED, "</caaml:SnowProfile>", "caaml:", points);
    path = tu_write_temp(g_dir, "points.xml", text);
    if (caaml_read(path, &p, err, sizeof err)) fail_msg("%s", err);
    /* 0.1 100 + 0.2 150 + 0.1 200 = 60 kg/m^2 over 0.4 m */
    assert_int_equal(caaml_slab_density_info(&p, 0.40, NAN, &d, err, sizeof err), 0);
    tu_assert_close(d.rho, 150, 1e-12, 0);
    tu_assert_close(d.measured_m, 0, 0, 1e-15);
    caaml_free(&p);
    free(path);
    free(text);
}

/* ---- hostile files (issue 21) ------------------------------------------------------ */

/* pst advise --caaml path: exit 2, one line on stderr (libxml2 prints
 * nothing of its own) holding frag, within 1 s of CPU and 100 MB. */
static void expect_refused_profile(const char *path, const char *what, const char *frag)
{
    char pst[PATH_LEN];
    snprintf(pst, sizeof pst, "%s/bin/pst", g_root);
    Result r = run_child(pst, ARGS("advise", "--caaml", path), g_dir, 60, "pst advise --caaml");
    print_message("    %-40s exit %d, %.3f s CPU, %ld kB: %s", what, r.status, r.cpu_s, r.maxrss_kb, r.err);
    if (r.status != 2) print_error("%s: status %d\n%s%s\n", what, r.status, r.out, r.err);
    assert_int_equal(r.status, 2);
    tu_assert_contains(r.err, frag);
    const char *nl = strchr(r.err, '\n');
    if (!nl || nl[1]) fail_msg("%s: more than one line on stderr:\n%s", what, r.err);
    assert_true(r.cpu_s < 1.0);
    assert_true(r.maxrss_kb < TU_MEMORY_SCALE * 100L * 1024L);
    result_free(&r);
}

/* two_tests.xml with its first `from` replaced by `to`, refused. */
static void refused_variant(const char *name, const char *from, const char *to, const char *frag)
{
    char *path = tu_write_variant(g_dir, name, g_two, from, to);
    expect_refused_profile(path, name, frag);
    free(path);
}

static char *repeat(const char *unit, int n)
{
    const size_t u = strlen(unit);
    char *t = malloc(u * (size_t)n + 1);
    assert_non_null(t);
    for (int k = 0; k < n; k++) memcpy(t + u * (size_t)k, unit, u);
    t[u * (size_t)n] = '\0';
    return t;
}

static void test_hostile_profiles(void **state)
{
    (void)state;
    /* one 100 kB entity used 20,000 times in one element (14.6 s and 1.96 GB before) */
    char *big = repeat("x", 100000), *refs = repeat("&e;", 20000);
    const size_t n = strlen(g_two) + strlen(big) + strlen(refs) + 256;
    char *text = malloc(n), *at = strstr(g_two, "<caaml:SnowProfile");
    assert_non_null(text);
    snprintf(text, n, "<?xml version=\"1.0\"?>\n<!DOCTYPE caaml:SnowProfile [<!ENTITY e \"%s\">]>\n%s", big, at);
    char *bomb = malloc(strlen(text) + strlen(refs) + 64);
    assert_non_null(bomb);
    at = strstr(text, "<caaml:name>test observer");
    snprintf(bomb, strlen(text) + strlen(refs) + 64, "%.*s<caaml:name>%s%s", (int)(at - text), text, refs,
             at + strlen("<caaml:name>"));
    char *path = tu_write_temp(g_dir, "entity_20000.xml", bomb);
    expect_refused_profile(path, "an entity of 100 kB used 20,000 times", "has a DOCTYPE");
    free(path);
    free(bomb);
    free(text);
    free(big);
    free(refs);
    /* billion laughs; an external entity (XXE) */
    path = tu_write_temp(g_dir, "laughs.xml", "<?xml version=\"1.0\"?>\n<!DOCTYPE a [<!ENTITY a \"aaaaaaaaaa\"><!ENTITY b "
                         "\"&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;\"><!ENTITY c \"&b;&b;&b;&b;&b;&b;&b;&b;&b;&b;\"><!ENTITY d \"&c;&c;&c;&c;&c;"
                         "&c;&c;&c;&c;&c;\">]>\n<a>&d;&d;&d;&d;&d;&d;&d;&d;&d;&d;</a>\n");
    expect_refused_profile(path, "billion laughs", "laughs.xml"); /* libxml2 stops it, or the DOCTYPE */
    free(path);
    path = tu_write_temp(g_dir, "xxe.xml", "<?xml version=\"1.0\"?>\n<!DOCTYPE a [<!ENTITY x SYSTEM \"file:///etc/passwd\">]>\n"
                         "<a>&x;</a>\n");
    expect_refused_profile(path, "an external entity", "has a DOCTYPE");
    free(path);
    /* a gzip file (a 1 MB one of 1 GB took 8.3 s and 1.05 GB before: libxml2
     * inflated it; refused by its magic, whatever it holds) */
    char gz[PATH_LEN + 32], cmd[2 * PATH_LEN + 128];
    snprintf(gz, sizeof gz, "%s/profile.xml.gz", g_dir);
    snprintf(cmd, sizeof cmd, "(cat tests/data/caaml/two_tests.xml; head -c 10000000 /dev/zero) | gzip -c > '%s'", gz);
    char cwd[PATH_LEN];
    assert_non_null(getcwd(cwd, sizeof cwd));
    assert_int_equal(chdir(g_root), 0);
    assert_int_equal(system(cmd), 0);
    assert_int_equal(chdir(cwd), 0);
    expect_refused_profile(gz, "a gzip file", "a gzip-compressed file: decompress it first");
    /* larger than any profile; a tree of a million nodes within the bound
     * (143 MB and 1 s at a 4 MiB bound); not a file */
    char *huge = repeat("<!-- padding -->", 70000);
    path = tu_write_temp(g_dir, "huge.xml", huge);
    expect_refused_profile(path, "a 1.1 MB file", "larger than any snow profile");
    free(path);
    free(huge);
    char *nodes = repeat("<a/>x", (CAAML_MAX_BYTES - 200) / 5);
    const size_t nn = strlen(nodes) + 256;
    char *doc = malloc(nn);
    assert_non_null(doc);
    snprintf(doc, nn, "<?xml version=\"1.0\"?>\n<caaml:SnowProfile xmlns:caaml=\"" NS_V6 "\">%s</caaml:SnowProfile>\n", nodes);
    path = tu_write_temp(g_dir, "nodes.xml", doc);
    expect_refused_profile(path, "420,000 elements and texts in 1 MiB", "has no snowProfileResultsOf");
    free(path);
    free(doc);
    free(nodes);
    expect_refused_profile(g_dir, "a directory", "not a regular file");
    /* text cut before parsing used to hide what followed */
    char *spaces = repeat(" ", 200), to[512];
    snprintf(to, sizeof to, "<caaml:cutLength uom=\"cm\">20%sgarbage</caaml:cutLength>", spaces);
    refused_variant("garbage.xml", "<caaml:cutLength uom=\"cm\">25</caaml:cutLength>", to, "is not a number");
    snprintf(to, sizeof to, ">End%sNOT-A-RESULT</caaml:fracturePropagation>", spaces);
    refused_variant("result_tail.xml", ">SF</caaml:fracturePropagation>", to, "is not a PST result");
    free(spaces);
    static const struct { const char *name, *value; } numbers[] = {
        { "minus_zero.xml", "-0" }, { "hex.xml", "0x1p4" }, { "plus.xml", "+25" }, { "subnormal.xml", "1e-320" },
        { "inf.xml", "inf" }, { "nan.xml", "nan" }, { "empty_value.xml", "" }, { "two.xml", "25 25" }, { "comma.xml", "25,5" },
    };
    for (size_t k = 0; k < sizeof numbers / sizeof numbers[0]; k++) {
        snprintf(to, sizeof to, "<caaml:cutLength uom=\"cm\">%s</caaml:cutLength>", numbers[k].value);
        refused_variant(numbers[k].name, "<caaml:cutLength uom=\"cm\">25</caaml:cutLength>", to, "element cutLength:");
    }
    refused_variant("markup.xml", "<caaml:cutLength uom=\"cm\">25</caaml:cutLength>",
                    "<caaml:cutLength uom=\"cm\">2<caaml:b/>5</caaml:cutLength>", "its value holds markup");
    /* overlapping layers (0-25 and 0-45 cm were averaged over 0.70 m) */
    refused_variant("overlap.xml", "<caaml:depthTop uom=\"cm\">20</caaml:depthTop>\n          <caaml:thickness uom=\"cm\">20</caaml:thickness>\n          <caaml:density",
                    "<caaml:depthTop uom=\"cm\">0</caaml:depthTop>\n          <caaml:thickness uom=\"cm\">45</caaml:thickness>\n          <caaml:density",
                    "overlaps the layer 0 .. 0.2 m");
    /* the namespace matched exactly, not by its prefix */
    refused_variant("evil_ns.xml", NS_V6, "http://caaml.org/Schemas/SnowProfileIACS/v6-evil.example", "not a CAAML v6 snow profile");
    refused_variant("ns_tail.xml", NS_V6, NS_V6 "x", "not a CAAML v6 snow profile");
    refused_variant("ns_v7.xml", NS_V6, "http://caaml.org/Schemas/SnowProfileIACS/v7.0.0", "not a CAAML v6 snow profile");
}

/* A number cut at 128 bytes used to read 300.000...e-1 (30) as 300. */
static void test_long_number(void **state)
{
    (void)state;
    char *zeros = repeat("0", 300), to[512], err[ERRLEN];
    snprintf(to, sizeof to, "<caaml:cutLength uom=\"cm\">3%se-299</caaml:cutLength>", zeros);
    char *path = tu_write_variant(g_dir, "long_number.xml", g_two, "<caaml:cutLength uom=\"cm\">25</caaml:cutLength>", to);
    CaamlProfile p;
    if (caaml_read(path, &p, err, sizeof err)) fail_msg("%s", err);
    tu_assert_close(p.pst[0].cut_length_m, 0.30, 1e-12, 0); /* 3e300 x 1e-299 cm = 30 cm */
    caaml_free(&p);
    free(path);
    free(zeros);
    /* beyond CAAML_MAX_TEXT: refused, not cut */
    char *long_text = repeat("1", CAAML_MAX_TEXT + 10), *value = malloc(CAAML_MAX_TEXT + 200);
    assert_non_null(value);
    snprintf(value, CAAML_MAX_TEXT + 200, "<caaml:cutLength uom=\"cm\">%s</caaml:cutLength>", long_text);
    path = tu_write_variant(g_dir, "longer.xml", g_two, "<caaml:cutLength uom=\"cm\">25</caaml:cutLength>", value);
    assert_int_not_equal(caaml_read(path, &p, err, sizeof err), 0);
    tu_assert_contains(err, "its text is longer than 1023 characters");
    free(path);
    free(value);
    free(long_text);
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
        cmocka_unit_test(test_density_samples),
        cmocka_unit_test(test_density_points),
        cmocka_unit_test(test_hostile_profiles),
        cmocka_unit_test(test_long_number),
        cmocka_unit_test(test_pst_run_caaml),
        cmocka_unit_test(test_shipped_example),
        cmocka_unit_test(test_readme_example_current),
    };
    int failed = cmocka_run_group_tests_name("caaml", tests, NULL, NULL);
    remove_tree(g_dir);
    free(g_two);
    return failed;
}
