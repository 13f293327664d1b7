/* test_validate.c -- `pst validate` (src/advise/validate.c) through bin/pst on
 * a constructed table of field PSTs whose answers are known by hand:
 * tests/data/field_small.csv against tests/data/advise_small.csv (its note
 * column gives each row's prediction and why).
 *   - the confusion matrix, observed x predicted (END, SF, ARR, no answer):
 *     END 3 1 0 1, SF 0 3 1 1, ARR 1 0 1 0;
 *   - agreement 7 of 10 answered (0.7), 7 of 12 (0.58333); the baselines on
 *     the answered rows: always END 0.4, SF 0.4, ARR 0.2;
 *   - l* of the three SF tests predicted SF: errors +0.05, -0.10, 0 m: mean
 *     -0.016667, mean absolute 0.05, RMS 0.064550 m;
 *   - the files: validation.csv (a row per test, "none" for no answer with
 *     the reason), confusion.csv, validation.json, validation.png;
 *   - refusals (exit 2): a missing column, a bad outcome, a non-number.
 * Tolerances 1e-9 (printed with 17 digits).
 */
#include "testutil.h"

#include <math.h>
#include <unistd.h>

#define PATH_LEN 4096
#include "fsutil.h"
#include "child.h"
#include "jsontest.h"

static char g_root[PATH_LEN - 128], g_pst[PATH_LEN];
static char *g_dir;

static Result validate(const char *field, const char *out, int json)
{
    char table[PATH_LEN];
    snprintf(table, sizeof table, "%s/tests/data/advise_small.csv", g_root);
    if (json) return run_child(g_pst, ARGS("validate", field, "--table", table, "--out", out, "--json"), g_dir, 60, "pst validate");
    return run_child(g_pst, ARGS("validate", field, "--table", table, "--out", out), g_dir, 60, "pst validate");
}

static void test_confusion(void **state)
{
    (void)state;
    char field[PATH_LEN], out[PATH_LEN], path[PATH_LEN + 32];
    snprintf(field, sizeof field, "%s/tests/data/field_small.csv", g_root);
    snprintf(out, sizeof out, "%s/v", g_dir);
    Result r = validate(field, out, 1);
    if (r.status) print_error("%s\n", r.err);
    assert_int_equal(r.status, 0);
    static const char *const obs[3] = {"END", "SF", "ARR"}, *const pred[4] = {"END", "SF", "ARR", "no answer"};
    static const int want[3][4] = {{3, 1, 0, 1}, {0, 3, 1, 1}, {1, 0, 1, 0}};
    for (int o = 0; o < 3; o++)
        for (int p = 0; p < 4; p++) {
            char key[96];
            snprintf(key, sizeof key, "confusion_observed_by_predicted.%s.%s", obs[o], pred[p]);
            tu_assert_close(json_get_number(r.out, key), want[o][p], 0, 0);
        }
    tu_assert_close(json_get_number(r.out, "agreement_answered"), 0.7, 1e-9, 0);
    tu_assert_close(json_get_number(r.out, "agreement_all"), 7.0 / 12.0, 1e-9, 0);
    tu_assert_close(json_get_number(r.out, "baselines_answered.always_END"), 0.4, 1e-9, 0);
    tu_assert_close(json_get_number(r.out, "baselines_answered.always_SF"), 0.4, 1e-9, 0);
    tu_assert_close(json_get_number(r.out, "baselines_answered.always_ARR"), 0.2, 1e-9, 0);
    tu_assert_close(json_get_number(r.out, "lstar_tests"), 3, 0, 0);
    tu_assert_close(json_get_number(r.out, "lstar_error_mean_m"), -0.05 / 3, 1e-9, 1e-12);
    tu_assert_close(json_get_number(r.out, "lstar_error_abs_mean_m"), 0.05, 1e-9, 0);
    tu_assert_close(json_get_number(r.out, "lstar_error_rms_m"), sqrt(0.0125 / 3), 1e-9, 0);
    result_free(&r);
    const char *files[] = {"validation.csv", "confusion.csv", "validation.json", "validation.png"};
    for (int k = 0; k < 4; k++) {
        snprintf(path, sizeof path, "%s/%s", out, files[k]);
        if (!exists(path)) fail_msg("%s missing", path);
    }
    snprintf(path, sizeof path, "%s/validation.csv", out);
    char *csv = slurp_file(path);
    tu_assert_contains(csv, "f09,");
    tu_assert_contains(csv, ",none,");
    tu_assert_contains(csv, "no tabulated strength reaches");
    free(csv);

    r = validate(field, out, 0); /* the text form */
    assert_int_equal(r.status, 0);
    tu_assert_contains(r.out, "agreement: 7 of 10 answered (70 %), 7 of all 12 (58 %)");
    tu_assert_contains(r.out, "always END     40 %");
    tu_assert_contains(r.out, "mean -0.02 m, mean |error| 0.05 m, RMS 0.06 m");
    result_free(&r);
}

static void test_refusals(void **state)
{
    (void)state;
    static const struct {
        const char *name, *text, *want;
    } cases[] = {
        {"nocol.csv", "density_kg_m3,slab_thickness_m,slope_deg,column_length_m,cut_length_m,observed\n1,2,3,4,5,END\n",
         "nocol.csv:1: column wl_thickness_m: missing from the header"},
        {"outcome.csv", "density_kg_m3,slab_thickness_m,slope_deg,column_length_m,cut_length_m,wl_thickness_m,observed\n"
                        "100,0.2,0,2,0.2,0.04,ECTP\n", "outcome.csv:2: column observed: 'ECTP' is not a PST result"},
        {"number.csv", "density_kg_m3,slab_thickness_m,slope_deg,column_length_m,cut_length_m,wl_thickness_m,observed\n"
                       "1OO,0.2,0,2,0.2,0.04,SF\n", "number.csv:2: column density_kg_m3: '1OO' is not a number"},
    };
    char out[PATH_LEN];
    snprintf(out, sizeof out, "%s/bad", g_dir);
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        char *path = tu_write_temp(g_dir, cases[k].name, cases[k].text);
        Result r = validate(path, out, 0);
        assert_int_equal(r.status, 2);
        tu_assert_contains(r.err, cases[k].want);
        result_free(&r);
        free(path);
    }
}

int main(void)
{
    if (find_pst("test_validate", 1, g_root, sizeof g_root, g_pst, sizeof g_pst)) return 1;
    g_dir = make_temp_dir("validate");
    if (!g_dir) return 1;
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_confusion),
        cmocka_unit_test(test_refusals),
    };
    int failed = cmocka_run_group_tests_name("validate", tests, NULL, NULL);
    remove_tree(g_dir);
    return failed;
}
