/* test_summary.c -- summary.json's "analysis" object on a constructed run
 * whose every answer is known (analysis/insitu.c, insitu_finish).
 *
 * The default PST scene on a 0.9 m column is built at rest, unloaded (no
 * settling: every bond at its rest length, so the Love stress is zero).  The
 * run is then written by hand, the way the engine's stages would leave it,
 * and fed to the analyses through their public calls (insitu_sample,
 * insitu_finish).  With P the form pitch and N the forms (6 cm and 15 with
 * today's weak layer; read from the analysis, so that a new layout keeps
 * the test):
 *   - the saw tip at 2 m/s, sampled every 5 ms; the weak-layer front (forms
 *     failed from the saw's end, by bond_break on one bond per form) follows
 *     the tip, floor(tip / P) forms, until the tip is 1 cm past the first
 *     form (7 cm); at the next sample it jumps more than analysis.onset_gap
 *     = 0.1 m ahead of the tip, then runs one form per 2 ms sample to the far
 *     end.  Known answers: a_c = the tip at the last attached sample (0.07 m),
 *     the onset time (40 ms), the WL front speed P / 2 ms (30 m/s; one point
 *     per advance, exactly on a line), the time the front comes within 0.1 m
 *     of the end (60 ms);
 *   - marker tracks every 5 cm dropping by h = 20 mm, a smooth step of 1 ms
 *     rise passing at 30 m/s from the onset: c = 30 m/s (within the 1 % that
 *     test_crack_speed.c shows on clean fronts), h_c = 20 mm;
 *   - a slab crack through every row at the middle column gap (l* = its x:
 *     0.46 m) at a chosen time: half-way between onset and the front's
 *     arrival (SF, l* reported), 20 ms after the arrival (END, the crack
 *     reported with slab_fracture_after_collapse), -10 ms (in settling:
 *     flagged), or none (END, no crack).  These outcomes come from the
 *     construction, not from the times the run reports (docs/MODEL.md
 *     section 13's rule);
 *   - beam theory from the closed forms at the scene's numbers (rho = 250,
 *     E = 7.8 MPa, D = 0.2 m, sigma_t = 10 kPa, psi = 0) and h_c = 20 mm:
 *     l_0 = (2 E D^2 h_c / (3 rho g))^(1/4) = 1.1412 m, sigma_xx(l_0) =
 *     3 rho g l_0^2 / D, l* = (sigma_t D / (3 rho g))^(1/2) = 0.52138 m;
 *     c_e = (E / rho)^(1/2) = 176.64 m/s.
 */
#include "testutil.h"

#include "fsutil.h"
#include "insitu.h"
#include "jsontest.h"
#include "run.h"

#ifdef _OPENMP
#include <omp.h>
#endif

#define ERRLEN 2048
#define COLUMN 0.9
#define H_C 0.02            /* marker drop (m) */
#define C_MARKERS 30.0      /* marker front speed (m/s) */
#define ONSET_GAP 0.1       /* analysis.onset_gap of the defaults (m) */

/* The constructed run's known answers (s, m, m/s). */
typedef struct {
    double a_c, t_onset, front_speed, t_front_end, t_last, x_crack;
    int crack_gap;
} Expected;

static Sim s;
static Insitu ana;
static MarkerTracks tracks;
static Expected known;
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
    assert_true(s.p.analysis_onset_gap == ONSET_GAP);
    tracks_init(&tracks);
    insitu_init(&ana, &s);
    assert_true(ana.n_tri >= 8); /* enough forms for a front after the onset */
    tu_assert_close(ana.n_tri * ana.pitch, s.column_length, 1e-9, 0.0);
}

/* Form of weak-layer bond k: form m spans [m, m+1) P of the column, by the
 * bond's rest midpoint (insitu.h); -1 for slab bonds. */
static int form_of(int k)
{
    if (s.b.kind[k] == BOND_SLAB) return -1;
    return (int)floor((0.5 * (s.g.x_ref[s.b.i[k]] + s.g.x_ref[s.b.j[k]]) - s.wl_x0) / ana.pitch);
}

/* One weak-layer bond of each form below `forms` broken. */
static void fail_forms(int forms)
{
    for (int k = 0; k < s.b.n; k++) {
        const int m = form_of(k);
        if (m < 0 || m >= forms || !s.b.intact[k]) continue;
        int done = 0;
        for (int q = 0; q < k && !done; q++) done = !s.b.intact[q] && form_of(q) == m;
        if (!done) bond_break(&s, k, BREAK_TENSION);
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

/* The timeline at the top, its answers into known. */
static void run_timeline(void)
{
    const double P = ana.pitch, L = s.column_length;
    int k = 0;
    for (; 0.01 * k < P + 0.01 - 1e-9; k++) sample(0.005 * k, 0.01 * k, (int)floor(0.01 * k / P + 1e-9));
    sample(0.005 * k, 0.01 * k, (int)floor(0.01 * k / P + 1e-9)); /* tip 1 cm past the first form */
    known.a_c = 0.01 * k;
    known.t_onset = 0.005 * (k + 1);
    const double tip_on = 0.01 * (k + 1);
    const int m0 = (int)floor((tip_on + ONSET_GAP) / P) + 1; /* more than the gap ahead */
    int j = 0;
    for (; m0 + j <= ana.n_tri; j++) sample(known.t_onset + 0.002 * j, tip_on + 0.004 * j, m0 + j);
    known.front_speed = P / 0.002;
    known.t_front_end = known.t_onset + 0.002 * fmax(0.0, ceil((L - ONSET_GAP) / P - 1e-9) - m0);
    for (int q = 0; q < 20; q++, j++) sample(known.t_onset + 0.002 * j, tip_on + 0.004 * j, ana.n_tri);
    known.t_last = known.t_onset + 0.002 * (j - 1);
    known.crack_gap = s.lattice.nx / 2;
    known.x_crack = s.lattice.x0 + (known.crack_gap + 0.5) * s.lattice.pitch;
    print_message("    forms of %.3g m, %d; a_c %.3g m, onset %.3g s, front %.3g m/s to the end at %.3g s; crack at %.3g m\n",
                  P, ana.n_tri, known.a_c, known.t_onset, known.front_speed, known.t_front_end, known.x_crack);
}

/* Markers every 5 cm, sampled every 0.5 ms to the last sample, dropping by
 * H_C when a front at C_MARKERS passes (from x = 0 at the onset), rise time 1 ms. */
static void marker_tracks(void)
{
    const int n = (int)floor(s.column_length / 0.05);
    for (double t = 0.0; t <= known.t_last + 1e-12; t += 5e-4)
        for (int j = 0; j < n; j++) {
            const double x = 0.025 + 0.05 * j, t_arr = known.t_onset + x / C_MARKERS;
            tracks_add(&tracks, x, t, 0.5 * H_C * (1.0 + tanh((t - t_arr) / 1e-3)));
        }
}

/* Every horizontal slab bond of the crack's column gap broken at time t. */
static void slab_crack(double t)
{
    const SlabLattice *lt = &s.lattice;
    for (int iy = 0; iy < lt->ny; iy++) {
        const int k = lt->hbond[iy * (lt->nx - 1) + known.crack_gap];
        assert_true(k >= 0);
        s.t = t - s.dt;
        bond_break(&s, k, BREAK_TENSION);
    }
}

/* When the slab cracks in each case (s after the timeline is known). */
enum { CRACK_BEFORE_ARRIVAL, CRACK_AFTER_ARRIVAL, CRACK_IN_SETTLING, CRACK_NONE };

/* The tracks as a run's markers.csv in g_dir (insitu_finish reads it back). */
static void write_markers(void)
{
    char path[4200];
    snprintf(path, sizeof path, "%s/markers.csv", g_dir);
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fprintf(f, "x_m,t_s,dy_m,dx_m\n");
    for (int k = 0; k < tracks.n; k++) fprintf(f, "%.6f,%.6f,%.17g,0\n", tracks.x[k], tracks.t[k], tracks.dy[k]);
    assert_int_equal(fclose(f), 0);
}

/* The analysis object of the constructed run with the given crack; malloc'd. */
static char *analysis_of(int crack, double *t_crack)
{
    build();
    run_timeline();
    marker_tracks();
    *t_crack = crack == CRACK_BEFORE_ARRIVAL ? 0.5 * (known.t_onset + known.t_front_end)
               : crack == CRACK_AFTER_ARRIVAL ? known.t_front_end + 0.02
               : crack == CRACK_IN_SETTLING  ? -0.01
                                             : NAN;
    if (!isnan(*t_crack)) slab_crack(*t_crack);
    s.t = known.t_last;
    write_markers();
    json_t *obj = jo_object();
    insitu_finish(&ana, &s, g_dir, obj);
    char *buf = jo_dumps(obj);
    json_decref(obj);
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
    assert_true(json_null_at(json, key));
}

static void want_string(const char *json, const char *key, const char *want)
{
    char got[64];
    assert_int_equal(json_string_at(json, key, got, sizeof got), 0);
    assert_string_equal(got, want);
}

static void want_flag(const char *json, const char *key, int want)
{
    assert_int_equal(json_true_at(json, key), want != 0);
    assert_false(json_null_at(json, key));
}

/* The answers that do not depend on the slab crack. */
static void check_common(const char *json)
{
    const double rho = 250.0, E = 7.8e6, D = 0.2, g = 9.81, sig_t = 1e4;
    tu_assert_close(number(json, "critical_length_m"), known.a_c, 1e-7, 0.0);
    tu_assert_close(number(json, "onset_time_s"), known.t_onset, 1e-7, 0.0);
    tu_assert_close(number(json, "crack_speed_mps"), C_MARKERS, 0.01, 0.0);
    want_flag(json, "crack_speed_valid", 1);
    tu_assert_close(number(json, "crack_speed_wl_front_mps"), known.front_speed, 1e-7, 0.0);
    tu_assert_close(number(json, "wl_front_end_time_s"), known.t_front_end, 1e-7, 0.0);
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
    double tc;
    char *json = analysis_of(CRACK_BEFORE_ARRIVAL, &tc);
    check_common(json);
    want_string(json, "outcome", "SF");
    tu_assert_close(number(json, "propagation_distance_m"), known.x_crack, 1e-7, 0.0);
    tu_assert_close(number(json, "slab_fracture_x_m"), known.x_crack, 1e-7, 0.0);
    tu_assert_close(number(json, "slab_fracture_time_s"), tc, 1e-7, 0.0);
    want_flag(json, "slab_fracture_after_collapse", 0);
    want_flag(json, "slab_broke_in_settling", 0);
    tu_assert_close(number(json, "slab_cracks"), 1.0, 0.0, 0.0);
    free(json);
}

static void test_crack_after_collapse(void **state)
{
    (void)state;
    double tc;
    char *json = analysis_of(CRACK_AFTER_ARRIVAL, &tc);
    check_common(json);
    want_string(json, "outcome", "END");
    want_null(json, "propagation_distance_m");
    tu_assert_close(number(json, "slab_fracture_x_m"), known.x_crack, 1e-7, 0.0);
    tu_assert_close(number(json, "slab_fracture_time_s"), tc, 1e-7, 0.0);
    want_flag(json, "slab_fracture_after_collapse", 1);
    want_flag(json, "slab_broke_in_settling", 0);
    free(json);
}

static void test_no_crack(void **state)
{
    (void)state;
    double tc;
    char *json = analysis_of(CRACK_NONE, &tc);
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
    double tc;
    char *json = analysis_of(CRACK_IN_SETTLING, &tc);
    want_string(json, "outcome", "SF");
    want_flag(json, "slab_broke_in_settling", 1);
    tu_assert_close(number(json, "slab_fracture_time_s"), -0.01, 1e-7, 0.0);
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
