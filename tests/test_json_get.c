/* test_json_get.c -- unit tests of src/io/json_get.c (one value by a dotted
 * path), the reader of summary.json behind `pst advise` and `pst sweep`.
 *
 * Covers, on one document in the layout record.c writes:
 *   - numbers (integer, fraction, exponent, negative) at the top level and
 *     at nested paths ("analysis.beam_theory.sigma_xx_max_pa");
 *   - null, a string, true, an object and a missing member are NaN for
 *     json_get_number; a missing member below a number ("a.b") too;
 *   - strings without their quotes, escapes kept, truncated to the buffer;
 *     a number, null or missing member is "" with a nonzero status;
 *   - arrays (with objects and strings holding ',', '}' and ']') skipped,
 *     not indexed: the member after them is found, a member inside them not;
 *   - a key that is a prefix of another, a NULL text, a top level that is
 *     not an object;
 *   - json_read_file: a whole file, and NULL for a missing one.
 */
#include "testutil.h"

#include "json_get.h"

#include <math.h>
#include <unistd.h>

static const char DOC[] =
    "{\n"
    "  \"version\": 3,\n"
    "  \"list\": [1, 2, {\"inner\": 7}, \"a,b}]\", [8, 9]],\n"
    "  \"after_list\": 0.25,\n"
    "  \"name\": \"SF\",\n"
    "  \"escaped\": \"say \\\"hi\\\"\",\n"
    "  \"empty\": \"\",\n"
    "  \"nothing\": null,\n"
    "  \"flag\": true,\n"
    "  \"analysis\": {\n"
    "    \"critical_length_m\": null,\n"
    "    \"crack_speed_mps\": -1.5e+01,\n"
    "    \"outcome\": \"END\",\n"
    "    \"beam_theory\": { \"l0_m\": 0.031, \"sigma_xx_max_pa\": 12345.678 }\n"
    "  },\n"
    "  \"analysis_extra\": 5\n"
    "}\n";

static void test_numbers(void **state)
{
    (void)state;
    assert_true(json_get_number(DOC, "version") == 3.0);
    assert_true(json_get_number(DOC, "after_list") == 0.25);
    assert_true(json_get_number(DOC, "analysis.crack_speed_mps") == -15.0);
    assert_true(json_get_number(DOC, "analysis.beam_theory.l0_m") == 0.031);
    assert_true(json_get_number(DOC, "analysis.beam_theory.sigma_xx_max_pa") == 12345.678);
    assert_true(json_get_number(DOC, "analysis_extra") == 5.0); /* not taken for "analysis" */
}

static void test_not_numbers(void **state)
{
    (void)state;
    assert_true(isnan(json_get_number(DOC, "nothing")));
    assert_true(isnan(json_get_number(DOC, "analysis.critical_length_m")));
    assert_true(isnan(json_get_number(DOC, "name")));
    assert_true(isnan(json_get_number(DOC, "flag")));
    assert_true(isnan(json_get_number(DOC, "analysis")));
    assert_true(isnan(json_get_number(DOC, "missing")));
    assert_true(isnan(json_get_number(DOC, "analysis.missing")));
    assert_true(isnan(json_get_number(DOC, "version.sub")));
    assert_true(isnan(json_get_number(DOC, "analysi")));
    assert_true(isnan(json_get_number(NULL, "version")));
    assert_true(isnan(json_get_number("[1, 2]", "version")));
}

static void test_strings(void **state)
{
    (void)state;
    char out[64];
    assert_int_equal(json_get_string(DOC, "name", out, sizeof out), 0);
    assert_string_equal(out, "SF");
    assert_int_equal(json_get_string(DOC, "analysis.outcome", out, sizeof out), 0);
    assert_string_equal(out, "END");
    assert_int_equal(json_get_string(DOC, "escaped", out, sizeof out), 0);
    assert_string_equal(out, "say \\\"hi\\\""); /* escapes kept as written */
    assert_int_equal(json_get_string(DOC, "empty", out, sizeof out), 0);
    assert_string_equal(out, "");
    char small[3];
    assert_int_equal(json_get_string(DOC, "analysis.outcome", small, sizeof small), 0);
    assert_string_equal(small, "EN");
    const char *not_strings[] = { "version", "nothing", "flag", "analysis", "missing", "analysis.nope", "list" };
    for (size_t k = 0; k < sizeof not_strings / sizeof not_strings[0]; k++) {
        snprintf(out, sizeof out, "junk");
        assert_int_not_equal(json_get_string(DOC, not_strings[k], out, sizeof out), 0);
        assert_string_equal(out, "");
    }
    assert_int_not_equal(json_get_string(NULL, "name", out, sizeof out), 0);
    assert_string_equal(out, "");
}

static void test_arrays_skipped(void **state)
{
    (void)state;
    char out[16];
    assert_true(json_get_number(DOC, "after_list") == 0.25); /* past the array's ',', '}' and ']' */
    assert_true(isnan(json_get_number(DOC, "list")));
    assert_true(isnan(json_get_number(DOC, "list.inner")));
    assert_true(isnan(json_get_number(DOC, "list.0")));
    assert_int_not_equal(json_get_string(DOC, "list", out, sizeof out), 0);
}

static void test_read_file(void **state)
{
    (void)state;
    char dir[] = "/tmp/snowdem-test-json-get-XXXXXX";
    assert_non_null(mkdtemp(dir));
    char *path = tu_write_temp(dir, "summary.json", DOC);
    char *text = json_read_file(path);
    assert_non_null(text);
    assert_string_equal(text, DOC);
    assert_true(json_get_number(text, "analysis.beam_theory.l0_m") == 0.031);
    free(text);
    unlink(path);
    free(path);
    char missing[sizeof dir + 16];
    snprintf(missing, sizeof missing, "%s/none.json", dir);
    assert_null(json_read_file(missing));
    rmdir(dir);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_numbers),
        cmocka_unit_test(test_not_numbers),
        cmocka_unit_test(test_strings),
        cmocka_unit_test(test_arrays_skipped),
        cmocka_unit_test(test_read_file),
    };
    return cmocka_run_group_tests_name("json_get", tests, NULL, NULL);
}
