/* test_default.c -- the default scene as README.md ("What the default scene
 * shows today") and docs/MODEL.md section 16 describe it.
 *
 * Runs `bin/pst run params/pst_default.ini` unchanged (one thread; plots, VTK
 * and snapshots off and the energy accounting on, which do not touch the
 * physics: the same markers.csv and breaks.csv, byte for byte) and holds each number
 * the documentation gives for it.  Counts and the step are exact.  The
 * weak layer's answers are held within the scatter that shifting the saw's
 * start by 1, 2 and 3 micrometres gives (docs/ACCURACY.md, "noise"): a
 * physically irrelevant change of the initial state, so no documented digit
 * is finer than that.  Measured (0 / 1 / 2 / 3 um): a_c 0.2254 / 0.2258 /
 * 0.2261 / 0.2215 m, front 23.96 / 24.05 / 24.14 / 24.16 m/s, markers 24.24 /
 * 24.13 / 23.54 / 24.37 m/s, h_c 2.340 / 2.299 / 2.326 / 2.374 cm, sigma_xx^m
 * 8005 / 7974 / 7819 / 7772 Pa, rebound 0.63 / 1.24 / 0.95 / 0.54 h_c,
 * outcome END / END / SF 0.88 m / SF 0.98 m.  The outcome sits on the SF / END boundary: END with a
 * slab broken after the collapse, or SF with l* near the far end.
 * test_golden holds every output file of the same run byte for byte against
 * tests/golden/default/ (golden.h; `make golden` regenerates it).
 * About 22 s of CPU time.
 */
#include "testutil.h"

#include "jsontest.h"

#include <math.h>
#include <string.h>
#include <unistd.h>

#define PATH_LEN 4096
#include "fsutil.h"
#include "child.h"
#include "golden.h"
#define CHILD_TIMEOUT_S 900.0 /* 40x the idle time: the machine may be shared */

static char g_pst[PATH_LEN], g_root[PATH_LEN - 64], g_out[PATH_LEN];
static char *g_dir, *g_summary;

/* The run, once: its summary.json text. */
static int run_default(void **state)
{
    (void)state;
    if (find_pst("test_default", 0, g_root, sizeof g_root, g_pst, sizeof g_pst)) return -1;
    char scene[PATH_LEN];
    snprintf(scene, sizeof scene, "%s/params/pst_default.ini", g_root);
    snprintf(g_out, sizeof g_out, "%s/default", g_dir);
    Result r = run_child(g_pst, ARGS("run", scene, "--out", g_out, GOLDEN_RUN_OPTIONS), g_dir, CHILD_TIMEOUT_S,
                         "bin/pst run (default scene)");
    fprintf(stderr, "test_default: default scene, status %d, %.1f s wall\n", r.status, r.wall_s);
    if (r.status != 0) fprintf(stderr, "%s\n", r.err);
    const int status = r.status;
    result_free(&r);
    if (status != 0) return -1;
    char path[2 * PATH_LEN];
    snprintf(path, sizeof path, "%s/summary.json", g_out);
    g_summary = slurp_file(path);
    return g_summary ? 0 : -1;
}

static double num(const char *path)
{
    const double v = json_get_number(g_summary, path);
    if (isnan(v)) print_error("summary.json: %s is not a number\n", path);
    assert_false(isnan(v));
    return v;
}

/* value at path within rel of the documented figure */
static void near(const char *path, double documented, double rel)
{
    const double v = num(path);
    print_message("  %-44s %-12.6g documented %-10g (%+.2f %%, allowed %.1f %%)\n", path, v, documented,
                  100.0 * (v - documented) / documented, 100.0 * rel);
    tu_assert_close(v, documented, rel, 0.0);
}

/* Counts and the time step (README): exact. */
static void test_scene_counts(void **state)
{
    (void)state;
    assert_int_equal((int)num("particles"), 1660);
    assert_int_equal((int)num("bonds_initial"), 2168);
    assert_int_equal((int)num("steps"), 170140);
    assert_int_equal((int)num("geometry.weak_layer_forms"), 33);
    near("dt_s", 3.53e-6, 0.002);
    near("dt_crit_s", 3.53e-5, 0.002);
    near("porosity.weak_layer", 0.771, 0.001);
}

/* Onset and propagation (README; docs/MODEL.md section 16). */
static void test_onset_and_speeds(void **state)
{
    (void)state;
    near("analysis.critical_length_m", 0.225, 0.02);
    near("analysis.onset_time_s", 0.215, 0.02);
    near("analysis.crack_speed_wl_front_mps", 24.0, 0.01);
    near("analysis.crack_speed_mps", 24.2, 0.03);
    assert_true(json_true_at(g_summary, "saw.withdrawn"));
}

/* The slab: collapse, touchdown, stress, rebound. */
static void test_slab_response(void **state)
{
    (void)state;
    near("analysis.collapse_height_m", 0.0216, 0.02); /* the plateau once the layer is down (Fig. 8), issue 18 */
    near("analysis.crack_length_at_touchdown_m", 1.56, 0.02);
    near("analysis.suspended_length_m", 1.51, 0.01);
    near("analysis.sigma_xx_max_pa", 8.99e3, 0.02); /* at the surface, issue 18 */
    near("analysis.beam_theory.sigma_xx_max_pa", 49.8e3, 0.02);
    /* the rebound is chaotic: 0.54 .. 1.24 h_c under the shifts */
    const double rebound = num("analysis.rebound_over_hc");
    print_message("  largest rebound %.3g h_c (documented 0.5 .. 1.3 h_c)\n", rebound);
    assert_true(rebound >= 0.5 && rebound <= 1.3);
    const double rise = num("analysis.max_height_above_surface_m");
    print_message("  highest grain above the surface: %.4g m (documented: below one slab grain diameter, 2 cm)\n", rise);
    assert_true(rise < 0.02);
    /* the slab falls nearly freely behind the front (docs/MODEL.md section 16):
     * suspended length = front speed x free-fall time of h_c */
    const double hc = num("analysis.collapse_height_m"), c = num("analysis.crack_speed_wl_front_mps");
    const double free_fall = c * sqrt(2.0 * hc / 9.81);
    print_message("  suspended length %.4g m, front speed x sqrt(2 h_c / g) = %.4g m\n", num("analysis.suspended_length_m"),
                  free_fall);
    tu_assert_close(num("analysis.suspended_length_m"), free_fall, 0.06, 0.0); /* -5 % with the plateau h_c */
}

/* The energy balance of the whole run (docs/MODEL.md sections 8 and 14:
 * -0.009 % of the work at dt_factor 0.1, "within 0.01 %"). */
static void test_energy_balance(void **state)
{
    (void)state;
    const double e = num("energy.balance_error");
    print_message("  energy balance error %.3g of the work (documented: within 1e-4)\n", e);
    assert_true(fabs(e) <= 1e-4);
}

/* Outcome: END with the fallen slab broken after the collapse, or (the same
 * scene within micrometres) SF with l* near the far end. */
static void test_outcome(void **state)
{
    (void)state;
    char outcome[8] = "";
    assert_int_equal(json_string_at(g_summary, "analysis.outcome", outcome, sizeof outcome), 0);
    const double x = num("analysis.slab_fracture_x_m");
    print_message("  outcome %s, first slab crack at %.3g m, %d cracks\n", outcome, x, (int)num("analysis.slab_cracks"));
    if (!strcmp(outcome, "END")) {
        assert_true(json_true_at(g_summary, "analysis.slab_fracture_after_collapse"));
    } else {
        assert_string_equal(outcome, "SF");
        assert_true(num("analysis.propagation_distance_m") > 0.85);
    }
}

/* Every output of the run byte for byte as tests/golden/default/ has it
 * (golden.h: summary.json less wall times, rate, timers, threads; `make
 * golden` regenerates it when a change moves the outputs on purpose). */
static void test_golden(void **state)
{
    (void)state;
    char golden[PATH_LEN + 64];
    static char report[16384];
    snprintf(golden, sizeof golden, "%s/%s", g_root, GOLDEN_DIR);
    const int bad = golden_compare(g_out, golden, report, sizeof report);
    if (bad) print_error("%d file(s) differ from the golden run (make golden regenerates it):\n%s", bad, report);
    assert_int_equal(bad, 0);
}

int main(void)
{
    g_dir = make_temp_dir("default");
    if (!g_dir) return 1;
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_scene_counts),
        cmocka_unit_test(test_onset_and_speeds),
        cmocka_unit_test(test_slab_response),
        cmocka_unit_test(test_energy_balance),
        cmocka_unit_test(test_outcome),
        cmocka_unit_test(test_golden),
    };
    const int failed = cmocka_run_group_tests_name("default_scene", tests, run_default, NULL);
    free(g_summary);
    remove_tree(g_dir);
    return failed;
}
