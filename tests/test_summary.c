/* test_summary.c -- summary.json's "analysis" object on a constructed run
 * whose every answer is known (analysis/summary.c, summary_analysis).
 *
 * The default PST scene on a 0.9 m column is built at rest, unloaded (no
 * settling: every bond at its rest length, so the Love stress is zero).  The
 * run is then written by hand, the way the engine's stages would leave it,
 * and fed to the analyses through their public calls (insitu_sample,
 * summary_analysis).  With P the form pitch and N the forms (6 cm and 15 with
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
 *   - the three outcomes' third, ARR (analysis/outcome.h): the same front
 *     stopping after 8 forms (0.48 m) with the slab intact, 30 samples of 2 ms
 *     following (60 ms, more than analysis.arrest_wait = 50 ms): ARR at the
 *     stop, where and when; a slab crack 25 ms after the stop makes it SF (the
 *     crack stopped as the slab broke), one 55 ms after it stays ARR with
 *     slab_fracture_after_arrest; only 20 samples after the stop (40 ms): no
 *     result yet (NONE); a front that never leaves the saw tip (no onset):
 *     NONE, even with a slab crack;
 *   - beam theory from the closed forms at the scene's numbers (rho = 250,
 *     E = 7.8 MPa, D = 0.2 m, sigma_t = 10 kPa, psi = 0) and h_c = 20 mm:
 *     l_0 = (2 E D^2 h_c / (3 rho g))^(1/4) = 1.1412 m, sigma_xx(l_0) =
 *     3 rho g l_0^2 / D, l* = (sigma_t D / (3 rho g))^(1/2) = 0.52138 m;
 *     c_e = (E / rho)^(1/2) = 176.64 m/s.
 */
#include "testutil.h"

#include "fsutil.h"
#include "analysis/insitu.h"
#include "analysis/marker_rows.h"
#include "analysis/summary.h"
#include "jsontest.h"
#include "run/run.h"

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
    double x_stop, t_stop;  /* where and when the front took its last value */
    int crack_gap;
} Expected;

/* How the constructed front ends: it runs to the far end (the default), stops
 * after `stop_forms` forms (ARR cases), or never leaves the saw (no onset);
 * `tail` samples of 2 ms follow its last advance. */
typedef struct {
    int stop_forms;         /* 0: to the far end */
    int no_onset;
    int tail;
    int stall;              /* > 0: the front waits this many 2 ms samples at the
                             * slab crack's form, then every form fails at once */
    double crack_x;         /* > 0: the slab crack at the column gap nearest this x (m);
                             * 0: the middle gap */
} Scenario;

static Sim s;
static Insitu ana;
static Scenario g_case = {0, 0, 30, 0, 0.0};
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
    assert_true(ana.n_forms >= 8); /* enough forms for a front after the onset */
    tu_assert_close(ana.n_forms * ana.pitch, s.column_length, 1e-9, 0.0);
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

/* No onset: the front follows the saw tip (floor(tip / P) forms) to the far
 * end, as a cut that never runs away. */
static void run_attached(void)
{
    const double P = ana.pitch, L = s.column_length;
    int k = 0;
    for (; 0.01 * k <= L + 1e-9; k++) sample(0.005 * k, 0.01 * k, (int)floor(0.01 * k / P + 1e-9));
    known.a_c = known.t_onset = known.front_speed = known.t_front_end = NAN;
    known.t_last = 0.005 * (k - 1);
    known.x_stop = s.wl_x0 + ana.n_forms * P;
    known.t_stop = NAN;
}

/* The timeline at the top, its answers into known. */
static void run_timeline(void)
{
    const double P = ana.pitch, L = s.column_length;
    int k = 0;
    if (g_case.no_onset) {
        run_attached();
        known.crack_gap = s.lattice.nx / 2;
        known.x_crack = s.lattice.x0 + (known.crack_gap + 0.5) * s.lattice.pitch;
        return;
    }
    for (; 0.01 * k < P + 0.01 - 1e-9; k++) sample(0.005 * k, 0.01 * k, (int)floor(0.01 * k / P + 1e-9));
    sample(0.005 * k, 0.01 * k, (int)floor(0.01 * k / P + 1e-9)); /* tip 1 cm past the first form */
    known.a_c = 0.01 * k;
    known.t_onset = 0.005 * (k + 1);
    const double tip_on = 0.01 * (k + 1);
    const int m0 = (int)floor((tip_on + ONSET_GAP) / P) + 1; /* more than the gap ahead */
    const int m_end = g_case.stop_forms > 0 ? g_case.stop_forms : ana.n_forms;
    known.crack_gap = g_case.crack_x > 0.0 ? (int)floor((g_case.crack_x - s.lattice.x0) / s.lattice.pitch) : s.lattice.nx / 2;
    known.x_crack = s.lattice.x0 + (known.crack_gap + 0.5) * s.lattice.pitch;
    /* with a stall: run up to the form under the slab crack, wait, then all at once */
    const int m_run = g_case.stall > 0 ? (int)floor((known.x_crack - s.wl_x0) / P) : m_end;
    int j = 0;
    for (; m0 + j <= m_run; j++) sample(known.t_onset + 0.002 * j, tip_on + 0.004 * j, m0 + j);
    known.front_speed = P / 0.002;
    known.t_front_end = g_case.stop_forms > 0 ? NAN
                        : known.t_onset + 0.002 * fmax(0.0, ceil((L - ONSET_GAP) / P - 1e-9) - m0);
    if (g_case.stall > 0) {
        for (int q = 0; q < g_case.stall; q++, j++) sample(known.t_onset + 0.002 * j, tip_on + 0.004 * j, m_run);
        /* the block falls in two samples: half its forms, then the rest */
        sample(known.t_onset + 0.002 * j, tip_on + 0.004 * j, (m_run + m_end) / 2);
        j++;
        sample(known.t_onset + 0.002 * j, tip_on + 0.004 * j, m_end);
        known.t_front_end = known.t_onset + 0.002 * j++;
    }
    known.x_stop = s.wl_x0 + m_end * P;
    known.t_stop = known.t_onset + 0.002 * (j - 1);
    for (int q = 0; q < g_case.tail; q++, j++) sample(known.t_onset + 0.002 * j, tip_on + 0.004 * j, m_end);
    known.t_last = known.t_onset + 0.002 * (j - 1);
    print_message("    forms of %.3g m, %d; a_c %.3g m, onset %.3g s, front %.3g m/s to the end at %.3g s; crack at %.3g m\n",
                  P, ana.n_forms, known.a_c, known.t_onset, known.front_speed, known.t_front_end, known.x_crack);
}

/* Markers every 5 cm, sampled every 0.5 ms to the last sample, dropping by
 * H_C when a front at C_MARKERS passes (from x = 0 at the onset), rise time 1 ms. */
static void marker_tracks(void)
{
    const int n = (int)floor(s.column_length / 0.05);
    if (g_case.no_onset) { /* nothing ran away: the markers stay put */
        for (double t = 0.0; t <= known.t_last + 1e-12; t += 5e-4)
            for (int j = 0; j < n; j++) tracks_add(&tracks, 0.025 + 0.05 * j, t, 0.0);
        return;
    }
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

/* When the slab cracks in each case (s after the timeline is known):
 * while the front runs (half-way from the onset to its end, or to its stop),
 * 20 ms after it reached the far end, in settling, none, and, for a front
 * that stops, half the arrest wait after its stop (it broke as the crack
 * stopped) or 5 ms more than the wait (after the arrest). */
enum { CRACK_BEFORE_ARRIVAL, CRACK_AFTER_ARRIVAL, CRACK_IN_SETTLING, CRACK_NONE, CRACK_AS_IT_STOPS, CRACK_AFTER_ARREST,
       CRACK_AT_ONSET };
#define ARREST_WAIT 0.05 /* analysis.arrest_wait of the defaults (s) */

/* The tracks as a run's markers.csv in g_dir (summary_analysis reads it back). */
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
    const double t_end = !isnan(known.t_front_end) ? known.t_front_end : !isnan(known.t_stop) ? known.t_stop : known.t_last;
    const double t_start = isnan(known.t_onset) ? 0.0 : known.t_onset;
    *t_crack = crack == CRACK_BEFORE_ARRIVAL ? 0.5 * (t_start + t_end)
               : crack == CRACK_AFTER_ARRIVAL ? known.t_front_end + 0.02
               : crack == CRACK_IN_SETTLING  ? -0.01
               : crack == CRACK_AS_IT_STOPS  ? known.t_stop + 0.5 * ARREST_WAIT
               : crack == CRACK_AFTER_ARREST ? known.t_stop + ARREST_WAIT + 0.005
               : crack == CRACK_AT_ONSET     ? known.t_onset
                                             : NAN;
    assert_true(isnan(*t_crack) || *t_crack <= known.t_last);
    if (!isnan(*t_crack)) slab_crack(*t_crack);
    s.t = known.t_last;
    write_markers();
    json_t *obj = jo_object();
    summary_analysis(&ana, &s, g_dir, obj);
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
    const double rho = 250.0, E = 7.8e6, D = 0.2, g = G_ACCEL, sig_t = 1e4;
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

/* The slab cracks ahead of the front at the onset (the stiff scene of
 * docs/ACCURACY.md); the front runs at P / 2 ms up to the crack's form, waits
 * there 20 ms and then the block beyond falls within 2 ms.  SF at the crack, and
 * the front's speed is the run up to the crack (more advances than beyond
 * it): the wait and the jump after it are left out of the fit (with them a line through all advances gives
 * another speed, checked below). */
static void test_front_speed_ends_at_slab_crack(void **state)
{
    (void)state;
    double tc;
    g_case.stall = 10;
    char *json = analysis_of(CRACK_AT_ONSET, &tc);
    want_string(json, "outcome", "SF");
    tu_assert_close(number(json, "propagation_distance_m"), known.x_crack, 1e-7, 0.0);
    tu_assert_close(number(json, "crack_speed_wl_front_mps"), known.front_speed, 1e-7, 0.0);
    free(json);
    /* the same front without the slab crack: END, and the fit runs through
     * the wait and the jump (to 90 % of the column), a different speed */
    json = analysis_of(CRACK_NONE, &tc);
    want_string(json, "outcome", "END");
    const double all = number(json, "crack_speed_wl_front_mps");
    if (!(fabs(all - known.front_speed) > 0.05 * known.front_speed))
        fail_msg("a fit through the wait gives %g m/s, within 5 %% of the run-up's %g m/s: the test shows nothing",
                 all, known.front_speed);
    free(json);
}

/* The slab cracks at the onset just ahead of the saw (0.15 m, the finer slabs
 * of docs/ACCURACY.md's resolution rows), and the front runs on under the
 * slab beyond it to the far end: SF at the crack, and the front's speed is
 * fitted beyond it, where all its advances are (none lie before it). */
static void test_front_speed_beyond_slab_crack(void **state)
{
    (void)state;
    double tc;
    g_case.crack_x = 0.15;
    char *json = analysis_of(CRACK_AT_ONSET, &tc);
    want_string(json, "outcome", "SF");
    tu_assert_close(number(json, "propagation_distance_m"), known.x_crack, 1e-7, 0.0);
    assert_true(known.x_crack < 0.2);
    tu_assert_close(number(json, "crack_speed_wl_front_mps"), known.front_speed, 1e-7, 0.0);
    free(json);
}

/* ---- ARR and no result (docs/MODEL.md section 13, analysis/outcome.h) -------- */

/* The front stops after half the forms, the slab intact: ARR at the stop. */
static void test_arrest_in_weak_layer(void **state)
{
    (void)state;
    double tc;
    g_case.stop_forms = 8; /* 0.48 m of 0.9: more than the onset gap short of the far end */
    char *json = analysis_of(CRACK_NONE, &tc);
    want_string(json, "outcome", "ARR");
    tu_assert_close(number(json, "arrest_distance_m"), known.x_stop, 1e-7, 0.0);
    tu_assert_close(number(json, "arrest_time_s"), known.t_stop, 1e-7, 0.0);
    tu_assert_close(number(json, "wl_front_max_m"), known.x_stop, 1e-7, 0.0);
    tu_assert_close(number(json, "critical_length_m"), known.a_c, 1e-7, 0.0);
    want_null(json, "propagation_distance_m");
    want_null(json, "wl_front_end_time_s");
    want_null(json, "slab_fracture_x_m");
    want_flag(json, "slab_fracture_after_arrest", 0);
    free(json);
}

/* The slab breaks 25 ms after the front stopped (within the wait): SF, the
 * slab crack ended the propagation. */
static void test_slab_breaks_as_crack_stops(void **state)
{
    (void)state;
    double tc;
    g_case.stop_forms = 8;
    char *json = analysis_of(CRACK_AS_IT_STOPS, &tc);
    want_string(json, "outcome", "SF");
    tu_assert_close(number(json, "propagation_distance_m"), known.x_crack, 1e-7, 0.0);
    want_null(json, "arrest_distance_m");
    tu_assert_close(number(json, "wl_front_at_slab_fracture_m"), known.x_stop, 1e-7, 0.0);
    free(json);
}

/* The slab breaks 55 ms after the front stopped: the crack had arrested in
 * the weak layer first (ARR), the later slab crack is flagged. */
static void test_slab_breaks_after_arrest(void **state)
{
    (void)state;
    double tc;
    g_case.stop_forms = 8;
    char *json = analysis_of(CRACK_AFTER_ARREST, &tc);
    want_string(json, "outcome", "ARR");
    tu_assert_close(number(json, "arrest_distance_m"), known.x_stop, 1e-7, 0.0);
    tu_assert_close(number(json, "slab_fracture_time_s"), tc, 1e-7, 0.0);
    want_flag(json, "slab_fracture_after_arrest", 1);
    want_null(json, "propagation_distance_m");
    free(json);
}

/* The run ends 40 ms after the front's last advance, short of the wait: no
 * result yet (NONE), however far the front got. */
static void test_front_still_moving(void **state)
{
    (void)state;
    double tc;
    g_case.stop_forms = 8;
    g_case.tail = 20;
    char *json = analysis_of(CRACK_NONE, &tc);
    want_string(json, "outcome", "NONE");
    want_null(json, "arrest_distance_m");
    want_null(json, "propagation_distance_m");
    free(json);
}

/* The saw cuts the whole column and the front never leaves it: no
 * self-propagation, no result, even with a slab crack (NONE, not SF or END). */
static void test_no_onset(void **state)
{
    (void)state;
    double tc;
    g_case.no_onset = 1;
    char *json = analysis_of(CRACK_BEFORE_ARRIVAL, &tc);
    want_string(json, "outcome", "NONE");
    want_null(json, "critical_length_m");
    want_null(json, "propagation_distance_m");
    want_null(json, "arrest_distance_m");
    tu_assert_close(number(json, "slab_fracture_x_m"), known.x_crack, 1e-7, 0.0);
    free(json);
}

static int teardown(void **state)
{
    (void)state;
    g_case = (Scenario){0, 0, 30, 0, 0.0};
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
        cmocka_unit_test_teardown(test_front_speed_ends_at_slab_crack, teardown),
        cmocka_unit_test_teardown(test_front_speed_beyond_slab_crack, teardown),
        cmocka_unit_test_teardown(test_arrest_in_weak_layer, teardown),
        cmocka_unit_test_teardown(test_slab_breaks_as_crack_stops, teardown),
        cmocka_unit_test_teardown(test_slab_breaks_after_arrest, teardown),
        cmocka_unit_test_teardown(test_front_still_moving, teardown),
        cmocka_unit_test_teardown(test_no_onset, teardown),
    };
    const int failed = cmocka_run_group_tests_name("summary", tests, NULL, NULL);
    remove_tree(g_dir);
    return failed;
}
