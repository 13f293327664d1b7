/* test_jsonio.c -- unit tests of src/io/jsonio.c (JSON through jansson) and of
 * record_read_summary (src/run/record.c).
 *
 * Covers:
 *   - writing: numbers shortest and exact (0.2, 250, 1e-05 read back equal,
 *     17-digit values kept), null for NaN, "inf" where allowed, insertion
 *     order, the two-space layout, strings escaped;
 *   - reading: a summary-like document by dotted path, numbers, null, "inf",
 *     strings; refused with a message naming file, line and column: a
 *     truncated document, trailing text, a duplicate key, an overflowing
 *     number, NaN; a value of the wrong type (named by its path);
 *   - record_read_summary: a sound record; not an object, no "program",
 *     another program, "analysis" not an object, an outcome that is neither
 *     SF nor END.
 */
#include "testutil.h"

#include "io/jsonio.h"
#include "run/record.h"

#include <math.h>
#include <unistd.h>

#define PATH_LEN 4096
#include "fsutil.h"

static char *g_dir;

static void test_write_numbers(void **state)
{
    (void)state;
    json_t *o = jo_object();
    const double vals[] = { 0.2, 250, 1e-5, 0.1 + 0.2, 4.806479282e7, -3.5, 1.0 / 3.0 };
    json_t *a = jo_array();
    for (size_t k = 0; k < sizeof vals / sizeof vals[0]; k++) jo_append(a, jo_number(vals[k]));
    jo_set(o, "values", a);
    jo_num(o, "nan", NAN);
    jo_num(o, "inf_as_null", INFINITY);
    jo_num_inf(o, "inf", INFINITY);
    jo_num_inf(o, "minus_inf", -INFINITY);
    jo_int(o, "count", 42);
    jo_bool(o, "flag", 1);
    jo_str(o, "text", "a \"quoted\"\nline");
    char *text = jo_dumps(o);
    json_decref(o);
    tu_assert_contains(text, "{\n  \"values\": [\n    0.2,\n    250,\n    1e-05,\n    0.30000000000000004,\n");
    tu_assert_contains(text, "    48064792.82,\n    -3.5,\n    0.3333333333333333\n  ],\n");
    tu_assert_contains(text, "  \"nan\": null,\n  \"inf_as_null\": null,\n  \"inf\": \"inf\",\n  \"minus_inf\": \"-inf\",\n");
    tu_assert_contains(text, "  \"count\": 42,\n  \"flag\": true,\n  \"text\": \"a \\\"quoted\\\"\\nline\"\n}\n");
    char err[512];
    json_t *back = ji_loads(text, "written", err, sizeof err);
    assert_non_null(back);
    for (size_t k = 0; k < sizeof vals / sizeof vals[0]; k++)
        assert_true(json_number_value(json_array_get(json_object_get(back, "values"), k)) == vals[k]);
    double x;
    assert_int_equal(ji_number(back, "inf", 1, &x, "written", err, sizeof err), 0);
    assert_true(isinf(x) && x > 0);
    assert_int_equal(ji_number(back, "nan", 0, &x, "written", err, sizeof err), 0);
    assert_true(isnan(x));
    json_decref(back);
    free(text);
}

static const char DOC[] = "{\n  \"program\": \"snowdem pst\",\n  \"analysis\": {\n    \"outcome\": \"SF\",\n"
                          "    \"critical_length_m\": 0.065,\n    \"crack_speed_mps\": null,\n"
                          "    \"beam_theory\": {\"propagation_distance_m\": \"inf\", \"l0_m\": 0.5}\n  },\n"
                          "  \"geometry\": {\"column_length_m\": 2}\n}\n";

static void test_read_paths(void **state)
{
    (void)state;
    char err[512] = "", s[16];
    json_t *doc = ji_loads(DOC, "doc", err, sizeof err);
    assert_non_null(doc);
    double x;
    assert_int_equal(ji_number(doc, "analysis.critical_length_m", 0, &x, "doc", err, sizeof err), 0);
    assert_true(x == 0.065);
    assert_int_equal(ji_number(doc, "analysis.crack_speed_mps", 0, &x, "doc", err, sizeof err), 0);
    assert_true(isnan(x));
    assert_int_equal(ji_number(doc, "analysis.missing", 0, &x, "doc", err, sizeof err), 0);
    assert_true(isnan(x));
    assert_int_equal(ji_number(doc, "analysis.beam_theory.propagation_distance_m", 1, &x, "doc", err, sizeof err), 0);
    assert_true(isinf(x));
    assert_int_equal(ji_number(doc, "geometry.column_length_m", 0, &x, "doc", err, sizeof err), 0);
    assert_true(x == 2.0);
    assert_int_equal(ji_string(doc, "analysis.outcome", s, sizeof s, "doc", err, sizeof err), 0);
    assert_string_equal(s, "SF");
    /* wrong types, named by path */
    assert_int_not_equal(ji_number(doc, "analysis.outcome", 0, &x, "doc", err, sizeof err), 0);
    tu_assert_contains(err, "doc: analysis.outcome: expected a number or null, found a string \"SF\"");
    assert_int_not_equal(ji_number(doc, "analysis.beam_theory.propagation_distance_m", 0, &x, "doc", err, sizeof err), 0);
    assert_int_not_equal(ji_number(doc, "analysis", 0, &x, "doc", err, sizeof err), 0);
    tu_assert_contains(err, "found an object");
    assert_int_not_equal(ji_string(doc, "analysis.critical_length_m", s, sizeof s, "doc", err, sizeof err), 0);
    assert_int_not_equal(ji_string(doc, "program", s, 4, "doc", err, sizeof err), 0); /* does not fit */
    json_decref(doc);
}

/* Each text is refused with the fragment in its message. */
static void test_refused_texts(void **state)
{
    (void)state;
    static const struct { const char *text, *frag; } bad[] = {
        { "{\n  \"a\": 1,\n  \"b\": [1, 2", "line 3" },            /* truncated */
        { "{\"a\": 1} trailing", "end of file expected" },
        { "{\"a\": 1, \"a\": 2}", "duplicate object key" },
        { "{\"a\": 1e400}", "real number overflow" },
        { "{\"a\": NaN}", "invalid token" },
        { "{\"a\": 1,}", "string or '}' expected" },
        { "", "end of file" },
    };
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        char err[512] = "";
        json_t *doc = ji_loads(bad[k].text, "f.json", err, sizeof err);
        if (doc) print_error("accepted: %s\n", bad[k].text);
        assert_null(doc);
        tu_assert_contains(err, "f.json: ");
        tu_assert_contains(err, bad[k].frag);
    }
}

static void test_record_read_summary(void **state)
{
    (void)state;
    static const struct { const char *text, *frag; } cases[] = {
        { DOC, NULL },
        { "[1, 2]", "not a JSON object" },
        { "{\"analysis\": {}}", "no \"program\": \"snowdem pst\"" },
        { "{\"program\": \"other\", \"analysis\": {}}", "not a run record of pst" },
        { "{\"program\": \"snowdem pst\", \"analysis\": 3}", "\"analysis\" is not an object" },
        { "{\"program\": \"snowdem pst\", \"analysis\": {\"outcome\": \"MAYBE\"}}", "none of \"END\", \"SF\", \"ARR\", \"NONE\"" },
        { "{\"program\": \"snowdem pst\", \"analysis\": {\"outcome\": 1}}", "none of \"END\", \"SF\", \"ARR\", \"NONE\"" },
        { "{\"program\": \"snowdem pst\", \"analysis\": {\"outc", "line 1, column" },
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        char *path = tu_write_temp(g_dir, "summary.json", cases[k].text), err[1024] = "";
        json_t *doc = record_read_summary(path, err, sizeof err);
        if (!cases[k].frag) {
            assert_non_null(doc);
        } else {
            assert_null(doc);
            tu_assert_contains(err, path);
            tu_assert_contains(err, cases[k].frag);
        }
        json_decref(doc);
        unlink(path);
        free(path);
    }
    char err[512];
    assert_null(record_read_summary("/nonexistent/summary.json", err, sizeof err));
    tu_assert_contains(err, "/nonexistent/summary.json");
}

int main(void)
{
    g_dir = make_temp_dir("jsonio");
    if (!g_dir) return 1;
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_write_numbers),
        cmocka_unit_test(test_read_paths),
        cmocka_unit_test(test_refused_texts),
        cmocka_unit_test(test_record_read_summary),
    };
    const int failed = cmocka_run_group_tests(tests, NULL, NULL);
    remove_tree(g_dir); /* a static buffer (fsutil.h) */
    return failed;
}
