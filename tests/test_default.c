/* test_default.c -- the default scene as README.md ("What the default scene
 * shows today") and docs/MODEL.md section 16 describe it, run as shipped.
 *
 * Two runs of params/pst_default.ini, side by side (one thread each):
 *   - shipped: `bin/pst run params/pst_default.ini` as `make run` runs it
 *     (plots and the frames at the run's events on, the energy accounting
 *     off, its default), --threads 1 --quiet being the only options: every documented
 *     number of the default scene is held on this run, and every output the
 *     README's table lists is there;
 *   - golden: the same scene with the energy accounting on and the pictures,
 *     snapshots and VTK dumps off (GOLDEN_RUN_OPTIONS, golden.h): its energy
 *     balance is held at the documented figure, and every output file is
 *     compared byte for byte with tests/golden/default/ (test_golden).
 * The two are compared: the accounting and the extra outputs change nothing
 * of the physics (docs/MODEL.md sections 8 and 14): markers.csv, breaks.csv,
 * crack_speed.csv and crack_tip.csv byte for byte, and summary.json's whole
 * "analysis" object value for value.
 *
 * Every tolerance is the band the documentation states (README: "in
 * brackets: how far each number moves when the saw's start is shifted by 1,
 * 2 or 3 um", docs/ACCURACY.md "noise"), or its printed digits where it
 * states none; counts are exact.  The figures follow the analysis
 * definitions of issue 18 (the lead's; README and this file change together:
 * DOC below names each figure's place in the README).  About 16 s of CPU.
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

static char g_pst[PATH_LEN], g_root[PATH_LEN - 64], g_shipped[PATH_LEN], g_golden[PATH_LEN];
static char *g_dir, *g_summary, *g_summary_golden;

static char *read_summary(const char *dir)
{
    char path[2 * PATH_LEN];
    snprintf(path, sizeof path, "%s/summary.json", dir);
    return slurp_file(path);
}

/* Both runs, side by side: their summary.json texts. */
static int run_default(void **state)
{
    (void)state;
    if (find_pst("test_default", 0, g_root, sizeof g_root, g_pst, sizeof g_pst)) return -1;
    char scene[PATH_LEN], out[2][PATH_LEN + 16], err[2][PATH_LEN + 16];
    snprintf(scene, sizeof scene, "%s/params/pst_default.ini", g_root);
    snprintf(g_shipped, sizeof g_shipped, "%s/shipped", g_dir);
    snprintf(g_golden, sizeof g_golden, "%s/golden", g_dir);
    for (int k = 0; k < 2; k++) {
        snprintf(out[k], sizeof out[k], "%s/run%d.out", g_dir, k);
        snprintf(err[k], sizeof err[k], "%s/run%d.err", g_dir, k);
    }
    const double t0 = now_s();
    const pid_t shipped = spawn_child(g_pst, ARGS("run", scene, "--out", g_shipped, "--threads", "1", "--quiet"), out[0], err[0]);
    const pid_t golden = spawn_child(g_pst, ARGS("run", scene, "--out", g_golden, GOLDEN_RUN_OPTIONS), out[1], err[1]);
    const int st_shipped = wait_child(shipped, CHILD_TIMEOUT_S, "bin/pst run (default scene, as shipped)");
    const int st_golden = wait_child(golden, CHILD_TIMEOUT_S, "bin/pst run (default scene, golden options)");
    fprintf(stderr, "test_default: default scene twice, status %d and %d, %.1f s wall\n", st_shipped, st_golden, now_s() - t0);
    for (int k = 0; k < 2; k++) {
        char *text = slurp_file(err[k]);
        if ((k ? st_golden : st_shipped) != 0 && text) fprintf(stderr, "%s\n", text);
        free(text);
    }
    if (st_shipped != 0 || st_golden != 0) return -1;
    g_summary = read_summary(g_shipped);
    g_summary_golden = read_summary(g_golden);
    return g_summary && g_summary_golden ? 0 : -1;
}

static double num_in(const char *summary, const char *path)
{
    const double v = json_get_number(summary, path);
    if (isnan(v)) print_error("summary.json: %s is not a number\n", path);
    assert_false(isnan(v));
    return v;
}

static double num(const char *path) { return num_in(g_summary, path); }

/* value at path within rel of the documented figure (README: where). */
static void near(const char *path, double documented, double rel, const char *where)
{
    const double v = num(path);
    print_message("  %-44s %-12.6g documented %-10g (%+.2f %%, allowed %.1f %%; %s)\n", path, v, documented,
                  100.0 * (v - documented) / documented, 100.0 * rel, where);
    tu_assert_close(v, documented, rel, 0.0);
}

/* value at path in [lo, hi] (a documented range). */
static void within(const char *path, double lo, double hi, const char *where)
{
    const double v = num(path);
    print_message("  %-44s %-12.6g documented %g .. %g (%s)\n", path, v, lo, hi, where);
    assert_true(v >= lo && v <= hi);
}

/* The first `max` names (column "name") of the shipped run's snapshots.csv,
 * and its events into events[k] when given; their count. */
static int frame_names_events(char names[][32], char events[][32], int max)
{
    char path[PATH_LEN + 64];
    snprintf(path, sizeof path, "%s/snapshots.csv", g_shipped);
    char *text = slurp_file(path);
    assert_non_null(text);
    int n = 0;
    for (char *line = strchr(text, '\n'); line && line[1] && n < max; line = strchr(line + 1, '\n')) {
        char event[32], name[32];
        double t;
        if (sscanf(line + 1, "%lf,%31[^,],%31[^,]", &t, event, name) != 3) continue;
        snprintf(names[n], 32, "%s", name);
        if (events) snprintf(events[n], 32, "%s", event);
        n++;
    }
    free(text);
    return n;
}

static int frame_names(char *first, int max)
{
    char names[8][32];
    const int n = frame_names_events(names, NULL, max < 8 ? max : 8);
    if (n > 0) snprintf(first, 32, "%s", names[0]);
    return n;
}

/* Grains of each layer in a snapshot (column "layer" of snap_T.csv). */
static void count_layers(const char *path, int count[4])
{
    char *text = slurp_file(path);
    assert_non_null(text);
    count[0] = count[1] = count[2] = count[3] = 0;
    for (char *line = strchr(text, '\n'); line && line[1]; line = strchr(line + 1, '\n')) {
        double x, y, r;
        int layer;
        if (sscanf(line + 1, "%lf,%lf,%lf,%d", &x, &y, &r, &layer) == 4 && layer >= 0 && layer < 4) count[layer]++;
    }
    free(text);
}

/* The scene (README's first paragraph): 1660 grains, 2168 bonds, 1221 mobile
 * (a 99 x 10 slab and 33 forms of 7 grains) and 439 fixed, dt 3.53 us = 0.1
 * of the bound 35.3 us, 170 140 steps of 0.1 s settling and 0.6 s. */
static void test_scene_counts(void **state)
{
    (void)state;
    assert_int_equal((int)num("particles"), 1660);
    assert_int_equal((int)num("bonds_initial"), 2168);
    assert_int_equal((int)num("particles_mobile"), 1221);
    assert_int_equal((int)num("geometry.weak_layer_forms"), 33);
    char name[32], snap[PATH_LEN + 64];
    assert_int_equal(frame_names(name, 1), 1); /* the first snapshot frame */
    snprintf(snap, sizeof snap, "%s/snap_%s.csv", g_shipped, name);
    int layer[4];
    count_layers(snap, layer);
    print_message("  grains: %d slab, %d weak layer, %d substratum\n", layer[2], layer[1], layer[0]);
    assert_int_equal(layer[2], 99 * 10);
    assert_int_equal(layer[1], 33 * 7);
    assert_int_equal(layer[0], 439);
    assert_int_equal((int)num("steps"), 170140);
    near("dt_s", 3.53e-6, 0.0015, "3.53 us, printed digits");
    near("dt_crit_s", 3.53e-5, 0.0015, "35.3 us, printed digits");
    tu_assert_close(num("dt_s") / num("dt_crit_s"), 0.1, 1e-12, 0);
    near("settle_time_s", 0.1, 1e-12, "0.1 s of settling");
    tu_assert_close(num("t_end_s"), 0.6, 0, num("dt_s")); /* then 0.6 s: the run ends on the step past it */
    near("porosity.weak_layer", 0.771, 0.001, "MODEL section 16");
}

/* The sequence (issue 18's model: run.damping = 0.15): the saw at the column
 * at 0.1 s, onset after a_c 0.28 m at 0.243 s, the saw pulled out, the front
 * at 21.4 m/s, the markers' 21.8 m/s, the far end at 0.32 s.  The bands are
 * the scatter of 1 and 2 um saw shifts (plots/fidelity/replicates.csv, d10:
 * a_c 0.280 / 0.314 / 0.334 m, onset 0.243 / 0.257 / 0.271 s, markers 21.8 /
 * 23.5 / 21.1 m/s): no documented digit is finer. */
static void test_onset_and_speeds(void **state)
{
    (void)state;
    const double start = num("parameters.saw.start_x"), speed = num("parameters.saw.speed");
    print_message("  the saw reaches the column at %.4g s (documented 0.1 s)\n", -start / speed);
    tu_assert_close(-start / speed, 0.1, 1e-12, 0);
    within("analysis.critical_length_m", 0.27, 0.34, "a_c = 0.28 m (0.28 .. 0.33 under um shifts)");
    within("analysis.onset_time_s", 0.24, 0.28, "onset 0.243 s (0.24 .. 0.27 under um shifts)");
    assert_true(json_true_at(g_summary, "saw.withdrawn"));
    within("analysis.crack_speed_wl_front_mps", 20.5, 24.0, "front 21.4 m/s (20.7 .. 22.9 under um shifts)");
    within("analysis.crack_speed_mps", 20.5, 24.0, "markers 21.8 m/s (21.1 .. 23.5 under um shifts)");
    within("analysis.wl_front_end_time_s", 0.31, 0.33, "the far end at 0.32 s");
}

/* The slab: the collapse h_c (2.22 cm; 2.19 .. 2.22 under um shifts), where
 * it first lies on the collapsed layer, the length hanging behind the front =
 * front speed x the free-fall time of h_c (within 6 %), sigma_xx^m at the
 * surface (8.5 kPa; 7.3 .. 8.4 under um shifts) and beam theory's. */
static void test_slab_response(void **state)
{
    (void)state;
    near("analysis.collapse_height_m", 0.0222, 0.02, "h_c 2.22 cm, the plateau once the layer is down (+-2 %)");
    within("analysis.crack_length_at_touchdown_m", 1.5, 1.9, "touchdown 1.56 m, read at 0.9 h_c (1.56 .. 1.86 under um shifts)");
    within("analysis.suspended_length_m", 1.4, 1.7, "suspended length 1.51 m");
    within("analysis.sigma_xx_max_pa", 7.2e3, 8.7e3, "sigma_xx^m 8.5 kPa at the surface (7.3 .. 8.4 under um shifts)");
    near("analysis.beam_theory.sigma_xx_max_pa", 50.5e3, 0.02, "beam theory, Eq. 7-8 with the plateau h_c: 50.5 kPa");
    /* the slab falls nearly freely behind the front (docs/MODEL.md section 16) */
    const double hc = num("analysis.collapse_height_m"), c = num("analysis.crack_speed_wl_front_mps");
    const double free_fall = c * sqrt(2.0 * hc / 9.81);
    print_message("  suspended length %.4g m, front speed x sqrt(2 h_c / g) = %.4g m (documented within 6 %%)\n",
                  num("analysis.suspended_length_m"), free_fall);
    tu_assert_close(num("analysis.suspended_length_m"), free_fall, 0.06, 0.0);
}

/* After the front's arrival: the largest rebound 0.24 h_c (0.17 .. 0.39
 * under um shifts), no grain more than 6 mm above the surface, 2 slab cracks
 * (2 .. 7 under um shifts), the first 1.28 m from the left end, after the
 * collapse: END (END / END / SF under the shifts). */
static void test_after_arrival(void **state)
{
    (void)state;
    within("analysis.rebound_over_hc", 0.15, 0.40, "the largest rebound 0.24 h_c (0.17 .. 0.39 under um shifts)");
    within("analysis.max_height_above_surface_m", 0.0, 0.006, "no grain more than 6 mm above the surface");
    within("analysis.slab_cracks", 2, 7, "2 cracks (2 .. 7 under um shifts)");
    within("analysis.slab_fracture_x_m", 1.27, 1.29, "the first crack 1.28 m from the left end (half a grain)");
    char outcome[8] = "";
    assert_int_equal(json_string_at(g_summary, "analysis.outcome", outcome, sizeof outcome), 0);
    print_message("  outcome %s (documented END with the default start)\n", outcome);
    assert_string_equal(outcome, "END");
    assert_true(json_true_at(g_summary, "analysis.slab_fracture_after_collapse"));
}

/* The energy balance of the whole run (docs/MODEL.md sections 8 and 14:
 * -0.009 % of the work at dt_factor 0.1, "within 0.01 %"), on the run with
 * the accounting on. */
static void test_energy_balance(void **state)
{
    (void)state;
    const double e = num_in(g_summary_golden, "energy.balance_error");
    print_message("  energy balance error %.3g of the work (documented: -0.009 %%, within 1e-4)\n", e);
    assert_true(fabs(e) <= 1e-4);
    assert_true(json_true_at(g_summary_golden, "parameters.analysis.energy"));
    assert_false(json_true_at(g_summary, "parameters.analysis.energy")); /* the shipped scene keeps it off */
}

/* The accounting on and the pictures off change no bit of the physics. */
static void test_energy_on_off(void **state)
{
    (void)state;
    static const char *const same[] = { "markers.csv", "breaks.csv", "crack_speed.csv", "crack_tip.csv" };
    for (size_t k = 0; k < sizeof same / sizeof same[0]; k++) {
        char a[PATH_LEN + 64], b[PATH_LEN + 64];
        snprintf(a, sizeof a, "%s/%s", g_shipped, same[k]);
        snprintf(b, sizeof b, "%s/%s", g_golden, same[k]);
        char *ta = slurp_file(a), *tb = slurp_file(b);
        assert_non_null(ta);
        assert_non_null(tb);
        if (strcmp(ta, tb)) fail_msg("%s differs between the energy accounting off (shipped) and on", same[k]);
        print_message("  %-16s identical with the accounting off and on (%zu bytes)\n", same[k], strlen(ta));
        free(ta);
        free(tb);
    }
    char err[256];
    json_t *a = ji_loads(g_summary, "shipped summary.json", err, sizeof err), *b = ji_loads(g_summary_golden, "golden", err, sizeof err);
    assert_non_null(a);
    assert_non_null(b);
    if (!json_equal(json_object_get(a, "analysis"), json_object_get(b, "analysis")))
        fail_msg("summary.json's analysis differs between the energy accounting off (shipped) and on");
    json_decref(a);
    json_decref(b);
}

/* The outputs of README's table, as shipped: the figures (with their PDFs),
 * the frames at the run's events (output.snapshot_times = vtk_times = auto:
 * before the onset, at the onset, the front at the far end or the slab
 * fracture, the end) as snapshots, stress maps and VTK files, and their lists. */
static void test_shipped_outputs(void **state)
{
    (void)state;
    static const char *const files[] = {
        "summary.json", "timeseries.csv", "markers.csv", "breaks.csv", "analysis.csv", "crack_speed.csv",
        "crack_tip.csv", "snapshots.csv", "grains.pvd", "bonds.pvd",
        "fig7_snapshots.png", "fig7_snapshots.pdf", "fig14_stress.png", "fig14_stress.pdf", "fig8_markers.png",
        "fig8_markers.pdf", "figA1_speed.png", "figA1_speed.pdf", "fig_analysis.png", "fig_analysis.pdf",
    };
    char path[PATH_LEN + 64];
    struct stat sb;
    for (size_t k = 0; k < sizeof files / sizeof files[0]; k++) {
        snprintf(path, sizeof path, "%s/%s", g_shipped, files[k]);
        if (stat(path, &sb) != 0 || sb.st_size == 0) fail_msg("the shipped run wrote no %s", files[k]);
    }
    char names[8][32], events[8][32];
    const int n = frame_names_events(names, events, 8);
    print_message("  %d frames:", n);
    for (int k = 0; k < n; k++) print_message(" %s (%s)", events[k], names[k]);
    print_message("\n");
    static const char *const want[] = { "before_onset", "onset", "front_end", "end" };
    assert_int_equal(n, 4);
    for (int k = 0; k < n; k++) {
        if (strcmp(events[k], want[k]) && !(k == 2 && !strcmp(events[k], "slab_fracture")))
            fail_msg("frame %d is %s, README lists %s", k, events[k], want[k]);
        static const char *const per_frame[] = { "snap_%s.csv", "stress_%s.csv", "grains_%s.vtp", "bonds_%s.vtp" };
        for (size_t q = 0; q < sizeof per_frame / sizeof per_frame[0]; q++) {
            char name[64];
            snprintf(name, sizeof name, per_frame[q], names[k]);
            snprintf(path, sizeof path, "%s/%s", g_shipped, name);
            if (stat(path, &sb) != 0 || sb.st_size == 0) fail_msg("the shipped run wrote no %s", name);
        }
    }
}

/* Every output of the golden run byte for byte as tests/golden/default/ has
 * it (golden.h: summary.json less wall times, rate, timers, threads; `make
 * golden` regenerates it when a change moves the outputs on purpose). */
static void test_golden(void **state)
{
    (void)state;
    char golden[PATH_LEN + 64];
    static char report[16384];
    snprintf(golden, sizeof golden, "%s/%s", g_root, GOLDEN_DIR);
    const int bad = golden_compare(g_golden, golden, report, sizeof report);
    if (bad) print_error("%d file(s) differ from the golden run (make golden regenerates it):\n%s", bad, report);
    assert_int_equal(bad, 0);
}

int main(void)
{
    g_dir = make_temp_dir("default");
    if (!g_dir) return 1;
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_scene_counts),  cmocka_unit_test(test_onset_and_speeds), cmocka_unit_test(test_slab_response),
        cmocka_unit_test(test_after_arrival), cmocka_unit_test(test_energy_balance),   cmocka_unit_test(test_energy_on_off),
        cmocka_unit_test(test_shipped_outputs), cmocka_unit_test(test_golden),
    };
    const int failed = cmocka_run_group_tests_name("default_scene", tests, run_default, NULL);
    free(g_summary);
    free(g_summary_golden);
    remove_tree(g_dir);
    return failed;
}
