/* test_summary.c -- summary.json's "analysis" object on a constructed run
 * whose every answer is known (analysis/insitu.c, insitu_finish).
 *
 * The default PST scene on a 0.9 m column (15 Lambda forms of pitch 6 cm,
 * 45 slab columns of pitch 2 cm) is built at rest, unloaded (no settling:
 * every bond at its rest length, so the Love stress is zero).  The run is
 * then written by hand, the way the engine's stages would leave it, and fed
 * to the analyses through their public calls (insitu_sample, insitu_finish):
 *   - the saw tip at 2 m/s, sampled every 5 ms; the weak-layer front (forms
 *     failed from the saw's end, by bond_break on one bond per form) follows
 *     the tip, floor(tip / 6 cm) forms, up to t = 35 ms (tip 7 cm); at 40 ms
 *     it jumps to 4 forms (0.24 m: 16 cm ahead of the tip, more than
 *     analysis.onset_gap = 0.1 m), then runs one form per 2 ms sample, 30
 *     m/s, to the far end at 62 ms.  Known answers: a_c = 0.07 m (the tip at
 *     the last attached sample), onset 0.040 s, WL front speed 30 m/s (one
 *     point per advance, exactly on a line), front within 0.1 m of the end
 *     (0.84 m) at 0.060 s;
 *   - marker tracks every 5 cm dropping by h = 20 mm, a smooth step of 1 ms
 *     rise passing at 30 m/s: c = 30 m/s (within the 1 % that
 *     test_crack_speed.c shows on clean fronts), h_c = 20 mm;
 *   - a slab crack through every row at the column gap 20, l* = x0 + 20.5 x
 *     2 cm = 0.42 m, at a chosen time: 50 ms (before the front's arrival:
 *     SF, l* = 0.42 m), 80 ms (after it: END, the crack reported with
 *     slab_fracture_after_collapse), -10 ms (in settling: flagged), or none
 *     (END, no crack).  These outcomes come from the construction, not from
 *     the times the run reports (docs/MODEL.md section 13's rule);
 *   - beam theory from the closed forms at the scene's numbers (rho = 250,
 *     E = 7.8 MPa, D = 0.2 m, sigma_t = 10 kPa, psi = 0) and h_c = 20 mm:
 *     l_0 = (2 E D^2 h_c / (3 rho g))^(1/4) = 1.1412 m, sigma_xx(l_0) =
 *     3 rho g l_0^2 / D, l* = (sigma_t D / (3 rho g))^(1/2) = 0.52138 m;
 *     c_e = (E / rho)^(1/2) = 176.64 m/s.
 */
#include "testutil.h"

#include "fsutil.h"
#include "insitu.h"
#include "json_get.h"
#include "run.h"

#ifdef _OPENMP
#include <omp.h>
#endif

#define ERRLEN 2048
#define COLUMN 0.9
#define FORM_PITCH 0.06     /* 6 r */
#define CRACK_GAP 20        /* column gap of the slab crack */
#define H_C 0.02            /* marker drop (m) */
#define C_MARKERS 30.0      /* marker front speed (m/s) */

static Sim s;
static Insitu ana;
static MarkerTracks tracks;
static char *g_dir;

static void build(void)
{
    char err[ERRLEN] = "";
    memset(&s, 0, sizeof s);
    params_defaults(&s.p);
    s.p.geometry_column_length = COLUMN;
    s.p.run_settle_time = 0.0; /* no step: the scene stays at rest, references set */
    s.p.output_plots = 0;
    assert_int_equal(params_check(&s.p, err, sizeof err), 0);
    TimestepReport tr;
    if (run_prepare(&s, &tr, err, sizeof err)) fail_msg("%s", err);
    run_settle(&s);
    assert_true(fabs(s.column_length - COLUMN) < 1e-9);
    assert_int_equal(s.lattice.nx, 45);
    tracks_init(&tracks);
    insitu_init(&ana, &s, &tracks);
    assert_int_equal(ana.n_tri, 15);
    tu_assert_close(ana.pitch, FORM_PITCH, 1e-12, 0.0);
}

/* One weak-layer bond of each form below `forms` broken (form m spans
 * [m, m+1) x 6 cm of the column by its bonds' rest midpoints). */
static void fail_forms(int forms)
{
    for (int k = 0; k < s.b.n; k++) {
        if (s.b.kind[k] == BOND_SLAB || !s.b.intact[k]) continue;
        const double xm = 0.5 * (s.g.x_ref[s.b.i[k]] + s.g.x_ref[s.b.j[k]]);
        const int m = (int)floor(xm / FORM_PITCH);
        int done = 0;
        for (int q = 0; q < k && !done; q++) /* this form already has a broken bond */
            done = s.b.kind[q] != BOND_SLAB && !s.b.intact[q] &&
                   (int)floor(0.5 * (s.g.x_ref[s.b.i[q]] + s.g.x_ref[s.b.j[q]]) / FORM_PITCH) == m;
        if (m >= 0 && m < forms && !done) bond_break(&s, k, BREAK_TENSION);
    }
}

/* The analyses' sample at time t with the saw tip at tip and `forms` failed. */
static void sample(double t, double tip, int forms)
{
    s.t = t - s.dt; /* bond_break stamps t + dt, the state's time */
    fail_forms(forms);
    s.t = t;
    s.saw.x_tip = tip;
    insitu_sample(&ana, &s);
}

/* The timeline at the top; returns the time of the last sample. */
static double run_timeline(void)
{
    for (int k = 0; k <= 7; k++) sample(0.005 * k, 0.01 * k, (int)floor(0.01 * k / FORM_PITCH + 1e-9));
    for (int j = 0; j <= 11; j++) sample(0.040 + 0.002 * j, 0.08 + 0.004 * j, 4 + j);
    for (int k = 1; k <= 19; k++) sample(0.062 + 0.002 * k, 0.124 + 0.004 * k, 15);
    return 0.1;
}

/* Markers every 5 cm, sampled every 0.5 ms to t_end, dropping by H_C when a
 * front at C_MARKERS passes (from x = 0 at 40 ms), rise time 1 ms. */
static void marker_tracks(double t_end)
{
    for (double t = 0.0; t <= t_end + 1e-12; t += 5e-4)
        for (int j = 0; j < 18; j++) {
            const double x = 0.025 + 0.05 * j, t_arr = 0.040 + x / C_MARKERS;
            tracks_add(&tracks, x, t, 0.5 * H_C * (1.0 + tanh((t - t_arr) / 1e-3)));
        }
}

/* Every horizontal slab bond of column gap CRACK_GAP broken at time t. */
static void slab_crack(double t)
{
    const SlabLattice *lt = &s.lattice;
    for (int iy = 0; iy < lt->ny; iy++) {
        const int k = lt->hbond[iy * (lt->nx - 1) + CRACK_GAP];
        assert_true(k >= 0);
        s.t = t - s.dt;
        bond_break(&s, k, BREAK_TENSION);
    }
}

/* The analysis object of the constructed run, crack at t_crack (NAN: none);
 * malloc'd. */
static char *analysis_of(double t_crack)
{
    build();
    const double t_end = run_timeline();
    marker_tracks(t_end);
    if (!isnan(t_crack)) slab_crack(t_crack);
    s.t = t_end;
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    assert_non_null(f);
    insitu_finish(&ana, &s, g_dir, f);
    fclose(f);
    insitu_free(&ana);
    tracks_free(&tracks);
    sim_free(&s);
    return buf;
}

static double number(const char *json, const char *key)
{
    const double v = json_get_number(json, key);
    if (isnan(v)) print_error("\"%s\" missing or null in\n%s\n", key, json);
    assert_false(isnan(v));
    return v;
}

static void want_null(const char *json, const char *key)
{
    char tok[8];
    assert_true(isnan(json_get_number(json, key)));
    assert_int_not_equal(json_get_string(json, key, tok, sizeof tok), 0); /* not a string either */
    char pat[128];
    snprintf(pat, sizeof pat, "\"%s\": null", key);
    tu_assert_contains(json, pat);
}

static void want_string(const char *json, const char *key, const char *want)
{
    char got[64];
    assert_int_equal(json_get_string(json, key, got, sizeof got), 0);
    assert_string_equal(got, want);
}

static void want_flag(const char *json, const char *key, int want)
{
    char pat[128];
    snprintf(pat, sizeof pat, "\"%s\": %s", key, want ? "true" : "false");
    tu_assert_contains(json, pat);
}

/* The answers that do not depend on the slab crack. */
static void check_common(const char *json)
{
    const double rho = 250.0, E = 7.8e6, D = 0.2, g = 9.81, sig_t = 1e4;
    tu_assert_close(number(json, "critical_length_m"), 0.07, 1e-12, 0.0);
    tu_assert_close(number(json, "onset_time_s"), 0.040, 1e-12, 0.0);
    tu_assert_close(number(json, "crack_speed_mps"), C_MARKERS, 0.01, 0.0);
    want_flag(json, "crack_speed_valid", 1);
    tu_assert_close(number(json, "crack_speed_wl_front_mps"), 30.0, 1e-7, 0.0);
    tu_assert_close(number(json, "wl_front_end_time_s"), 0.060, 1e-12, 0.0);
    tu_assert_close(number(json, "collapse_height_m"), H_C, 1e-9, 0.0);
    tu_assert_close(number(json, "sigma_xx_max_pa"), 0.0, 0.0, 1e-9); /* at rest: no bond force */
    /* the analysis prints 8 significant digits: 5e-8 relative at most */
    tu_assert_close(number(json, "elastic_wave_speed_mps"), sqrt(E / rho), 1e-7, 0.0);
    const double l0 = pow(2.0 * E * D * D * H_C / (3.0 * rho * g), 0.25);
    tu_assert_close(l0, 1.1412, 1e-4, 0.0);
    tu_assert_close(number(json, "beam_theory.l0_m"), l0, 1e-6, 0.0);
    tu_assert_close(number(json, "beam_theory.sigma_xx_max_pa"), 3.0 * rho * g * l0 * l0 / D, 1e-6, 0.0);
    tu_assert_close(number(json, "beam_theory.propagation_distance_m"), sqrt(sig_t * D / (3.0 * rho * g)), 1e-6, 0.0);
    tu_assert_close(sqrt(sig_t * D / (3.0 * rho * g)), 0.52138, 1e-4, 0.0);
}

static void test_arrest_before_arrival(void **state)
{
    (void)state;
    char *json = analysis_of(0.050);
    check_common(json);
    want_string(json, "outcome", "SF");
    tu_assert_close(number(json, "propagation_distance_m"), 0.42, 1e-12, 0.0);
    tu_assert_close(number(json, "slab_fracture_x_m"), 0.42, 1e-12, 0.0);
    tu_assert_close(number(json, "slab_fracture_time_s"), 0.050, 1e-12, 0.0);
    want_flag(json, "slab_fracture_after_collapse", 0);
    want_flag(json, "slab_broke_in_settling", 0);
    tu_assert_close(number(json, "slab_cracks"), 1.0, 0.0, 0.0);
    free(json);
}

static void test_crack_after_collapse(void **state)
{
    (void)state;
    char *json = analysis_of(0.080);
    check_common(json);
    want_string(json, "outcome", "END");
    want_null(json, "propagation_distance_m");
    tu_assert_close(number(json, "slab_fracture_x_m"), 0.42, 1e-12, 0.0);
    tu_assert_close(number(json, "slab_fracture_time_s"), 0.080, 1e-12, 0.0);
    want_flag(json, "slab_fracture_after_collapse", 1);
    want_flag(json, "slab_broke_in_settling", 0);
    free(json);
}

static void test_no_crack(void **state)
{
    (void)state;
    char *json = analysis_of(NAN);
    check_common(json);
    want_string(json, "outcome", "END");
    want_null(json, "propagation_distance_m");
    want_null(json, "slab_fracture_x_m");
    want_null(json, "slab_fracture_time_s");
    want_flag(json, "slab_fracture_after_collapse", 0);
    tu_assert_close(number(json, "slab_cracks"), 0.0, 0.0, 0.0);
    free(json);
}

static void test_broke_in_settling(void **state)
{
    (void)state;
    char *json = analysis_of(-0.010);
    want_string(json, "outcome", "SF");
    want_flag(json, "slab_broke_in_settling", 1);
    tu_assert_close(number(json, "slab_fracture_time_s"), -0.010, 1e-12, 0.0);
    free(json);
}

static int teardown(void **state)
{
    (void)state;
    insitu_free(&ana);
    tracks_free(&tracks);
    sim_free(&s);
    return 0;
}

int main(void)
{
#ifdef _OPENMP
    omp_set_num_threads(1); /* a small scene, stepped by hand */
#endif
    g_dir = make_temp_dir("summary");
    if (!g_dir) return 1;
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_teardown(test_arrest_before_arrival, teardown),
        cmocka_unit_test_teardown(test_crack_after_collapse, teardown),
        cmocka_unit_test_teardown(test_no_crack, teardown),
        cmocka_unit_test_teardown(test_broke_in_settling, teardown),
    };
    const int failed = cmocka_run_group_tests_name("summary", tests, NULL, NULL);
    remove_tree(g_dir);
    return failed;
}
