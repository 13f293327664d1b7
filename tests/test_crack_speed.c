/* test_crack_speed.c -- unit tests of analysis/crack_speed.c, marker_rows.c
 * and marker_metrics.c's collapse height.
 *
 * Covers: the speed recovered from synthetic fronts with a known speed (clean,
 * noisy, with a slow saw-driven onset and an arrested end, fast), the plateau
 * choice (thresholds riding a faster precursor, thresholds above the collapse
 * height), the exact tip series of a hand-made example, the collapse height
 * h_c and the automatic thresholds on hand-made tracks whose answer is worked
 * out below (the markers' last values, the quarter rule, the median, no
 * collapse), the CSV reader (column
 * order, extra columns, comments, each kind of bad input) and the errors for
 * tracks without propagation and for bad thresholds.
 *
 * Synthetic fronts: markers every 5 cm on 0..2 m sampled every 1 ms; each
 * marker drops by a smooth step dy = h_c (1 + tanh((t - t_arr(x)) / tau)) / 2
 * (h_c = 18 mm, tau = 3 ms) when the front passes it.  Noise comes from a
 * seeded LCG (tu_uniform), summed 12 times for a Gaussian-like deviate.  Rows
 * are added in a shuffled order, so the code must sort them.
 */
#include "testutil.h"

#include "analysis/crack_speed.h"
#include "analysis/marker_metrics.h"

#include <math.h>
#include <unistd.h>

#define ERRLEN 1024

static const double HC = 0.018;   /* collapse height (m) */
static const double TAU = 0.003;  /* rise time of a marker's drop (s) */
static const double DX = 0.05;    /* marker spacing (m) */
static const double LEN = 2.0;    /* column length (m) */
static const double DT = 0.001;   /* sampling interval (s) */
static const double T_END = 0.5;  /* last sample time (s) */

static char *g_dir; /* temporary directory for CSV files */

/* The analyses walk marker rows (marker_rows.h): the test's tracks seen as rows. */
static int speed_of(const MarkerTracks *m, const double *thr, int n_thr, CrackSpeed *cs, char *err, size_t len)
{
    MarkerRows *r = rows_from_tracks(m);
    const int status = crack_speed(r, thr, n_thr, cs, err, len);
    rows_free(r);
    return status;
}

static double collapse_of(const MarkerTracks *m)
{
    MarkerRows *r = rows_from_tracks(m);
    const double h = marker_collapse_height(r);
    rows_free(r);
    return h;
}

static int auto_thresholds_of(const MarkerTracks *m, double *thr)
{
    MarkerRows *r = rows_from_tracks(m);
    const int n = crack_auto_thresholds(r, thr);
    rows_free(r);
    return n;
}

/* ---- synthetic fronts ------------------------------------------------------ */

typedef struct {
    double c0;           /* steady front speed (m/s) */
    double x_start;      /* where the front starts (m); markers behind drop at t_start */
    double t_start;      /* s */
    double creep_len;    /* slow onset: first creep_len metres ... */
    double creep_speed;  /* ... at this speed (m/s) */
    double x_stop;       /* the front stops here (m); beyond, markers only bend */
    double noise;        /* standard deviation of the dy noise (m) */
    double pre_frac;     /* fraction of h_c carried by a faster precursor (0: none) */
    double pre_speed;    /* precursor speed (m/s) */
    uint64_t seed;
} Front;

static Front front_default(double c0)
{
    return (Front){ .c0 = c0, .x_start = 0.3, .t_start = 0.2, .x_stop = LEN, .seed = 12345 };
}

/* Time at which the front passes x (x <= x_stop). */
static double arrival_time(const Front *f, double x)
{
    double d = x - f->x_start;
    if (d <= 0.0) return f->t_start;
    if (d <= f->creep_len) return f->t_start + d / f->creep_speed;
    double t_creep = f->creep_len > 0.0 ? f->creep_len / f->creep_speed : 0.0;
    return f->t_start + t_creep + (d - f->creep_len) / f->c0;
}

static double smooth_step(double t, double t_arr) { return 0.5 * (1.0 + tanh((t - t_arr) / TAU)); }

/* Approximately standard normal: sum of 12 uniforms minus 6. */
static double gauss(uint64_t *state)
{
    double s = -6.0;
    for (int i = 0; i < 12; i++) s += tu_uniform(state);
    return s;
}

static double front_dy(const Front *f, double x, double t, uint64_t *rng)
{
    double dy;
    if (x <= f->x_stop + 1e-12) {
        double main_part = (1.0 - f->pre_frac) * smooth_step(t, arrival_time(f, x));
        double pre_t = f->t_start + fmax(x - f->x_start, 0.0) / (f->pre_speed > 0 ? f->pre_speed : 1.0);
        dy = HC * (main_part + f->pre_frac * smooth_step(t, pre_t));
    } else {
        /* beyond the arrest the slab only bends, well below 0.1 h_c */
        double bend = 0.05 * HC * exp(-(x - f->x_stop) / 0.1);
        dy = bend * smooth_step(t, arrival_time(f, f->x_stop));
    }
    return f->noise > 0.0 ? dy + f->noise * gauss(rng) : dy;
}

/* All rows of the front, in a shuffled order. */
static void front_tracks(const Front *f, MarkerTracks *m)
{
    int nx = (int)lround(LEN / DX) + 1, nt = (int)lround(T_END / DT) + 1, n = nx * nt;
    double *x = malloc((size_t)n * sizeof *x), *t = malloc((size_t)n * sizeof *t);
    double *dy = malloc((size_t)n * sizeof *dy);
    assert_true(x && t && dy);
    uint64_t rng = f->seed;
    for (int k = 0; k < nt; k++)
        for (int j = 0; j < nx; j++) {
            int i = k * nx + j;
            x[i] = j * DX;
            t[i] = k * DT;
            dy[i] = front_dy(f, x[i], t[i], &rng);
        }
    int *order = malloc((size_t)n * sizeof *order);
    assert_non_null(order);
    for (int i = 0; i < n; i++) order[i] = i;
    for (int i = n - 1; i > 0; i--) {
        int r = (int)(tu_uniform(&rng) * (i + 1));
        int tmp = order[i];
        order[i] = order[r];
        order[r] = tmp;
    }
    tracks_init(m);
    for (int i = 0; i < n; i++) tracks_add(m, x[order[i]], t[order[i]], dy[order[i]]);
    free(order);
    free(x);
    free(t);
    free(dy);
}

static void print_result(const char *what, const CrackSpeed *cs)
{
    printf("    %s: c = %.4f +- %.4f m/s over thresholds %d..%d\n", what, cs->speed_mean,
           cs->speed_std, cs->plateau_lo, cs->plateau_hi);
    for (int i = 0; i < cs->n_thr; i++)
        printf("      s = %5.2f mm  c = %8.4f m/s  r2 = %.6f  n = %2d  t = %.4f..%.4f s%s\n",
               1e3 * cs->thr[i], cs->speed[i], cs->r2[i], cs->n_fit[i], cs->t_fit0[i],
               cs->t_fit1[i], i >= cs->plateau_lo && i <= cs->plateau_hi ? "  plateau" : "");
}

/* Runs crack_speed on the front with the default thresholds (8 from 0.1 h_c
 * to 0.8 h_c) and checks the plateau mean against the expected speed. */
static void expect_front_speed(const Front *f, const char *what, double expected, double rel)
{
    MarkerTracks m;
    front_tracks(f, &m);
    double thr[8];
    crack_default_thresholds(0.1 * HC, 0.8 * HC, 8, thr);
    CrackSpeed cs;
    char err[ERRLEN] = "";
    int status = speed_of(&m, thr, 8, &cs, err, sizeof err);
    if (status) print_error("%s\n", err);
    assert_int_equal(status, 0);
    print_result(what, &cs);
    tu_assert_close(cs.speed_mean, expected, rel, 0.0);
    assert_true(cs.plateau_lo >= 0 && cs.plateau_hi - cs.plateau_lo + 1 >= 3);
    for (int i = cs.plateau_lo; i <= cs.plateau_hi; i++) {
        tu_assert_close(cs.speed[i], expected, 2.0 * rel, 0.0);
        assert_true(cs.r2[i] > 0.99);
        assert_true(cs.n_fit[i] >= 4);
    }
    tracks_free(&m);
}

/* ---- speed of synthetic fronts -------------------------------------------- */

static void test_speed_clean_front_20mps_within_1pct(void **state)
{
    (void)state;
    Front f = front_default(20.0);
    expect_front_speed(&f, "clean front, 20 m/s", 20.0, 0.01);
}

static void test_speed_noisy_front_20mps_within_1pct(void **state)
{
    (void)state;
    Front f = front_default(20.0);
    f.noise = 0.0003;
    expect_front_speed(&f, "front with 0.3 mm noise, 20 m/s", 20.0, 0.01);
}

static void test_speed_ignores_slow_onset_and_arrest(void **state)
{
    (void)state;
    Front f = front_default(20.0);
    f.creep_len = 0.3;
    f.creep_speed = 2.0;
    f.x_stop = 1.8;
    expect_front_speed(&f, "creep 0.3 m at 2 m/s, stop at 1.8 m, 20 m/s", 20.0, 0.01);
}

static void test_speed_slow_onset_arrest_and_noise(void **state)
{
    (void)state;
    Front f = front_default(20.0);
    f.creep_len = 0.3;
    f.creep_speed = 2.0;
    f.x_stop = 1.8;
    f.noise = 0.0003;
    f.seed = 987654321;
    expect_front_speed(&f, "creep, stop at 1.8 m, 0.3 mm noise, 20 m/s", 20.0, 0.01);
}

static void test_speed_fast_front_45mps_within_1pct(void **state)
{
    (void)state;
    Front f = front_default(45.0);
    expect_front_speed(&f, "fast front, 45 m/s", 45.0, 0.01);
}

static void test_speed_fast_noisy_front_45mps_within_2pct(void **state)
{
    (void)state;
    Front f = front_default(45.0);
    f.noise = 0.0003;
    f.seed = 4242;
    expect_front_speed(&f, "fast front with 0.3 mm noise, 45 m/s", 45.0, 0.02);
}

/* ---- plateau --------------------------------------------------------------- */

/* A precursor carrying 25 % of h_c runs at 40 m/s ahead of the 20 m/s
 * collapse: thresholds 0.1 and 0.2 h_c see the precursor, the others the
 * collapse; the plateau must be the six upper thresholds. */
static void test_plateau_excludes_thresholds_on_faster_precursor(void **state)
{
    (void)state;
    Front f = front_default(20.0);
    f.pre_frac = 0.25;
    f.pre_speed = 40.0;
    MarkerTracks m;
    front_tracks(&f, &m);
    double thr[8];
    crack_default_thresholds(0.1 * HC, 0.8 * HC, 8, thr);
    CrackSpeed cs;
    char err[ERRLEN];
    assert_int_equal(speed_of(&m, thr, 8, &cs, err, sizeof err), 0);
    print_result("precursor 25 % at 40 m/s, collapse at 20 m/s", &cs);
    tu_assert_close(cs.speed[0], 40.0, 0.02, 0.0);
    assert_int_equal(cs.plateau_lo, 2);
    assert_int_equal(cs.plateau_hi, 7);
    tu_assert_close(cs.speed_mean, 20.0, 0.01, 0.0);
    tracks_free(&m);
}

/* Thresholds 0.2, 0.4, ... 1.2 h_c: the tanh step never reaches h_c, so the
 * two upper ones are never exceeded: NAN there, plateau among the others. */
static void test_plateau_skips_thresholds_above_collapse(void **state)
{
    (void)state;
    Front f = front_default(20.0);
    MarkerTracks m;
    front_tracks(&f, &m);
    double thr[6];
    crack_default_thresholds(0.2 * HC, 1.2 * HC, 6, thr);
    CrackSpeed cs;
    char err[ERRLEN];
    assert_int_equal(speed_of(&m, thr, 6, &cs, err, sizeof err), 0);
    print_result("thresholds 0.2..1.2 h_c", &cs);
    for (int i = 4; i < 6; i++) {
        assert_true(isnan(cs.speed[i]));
        assert_int_equal(cs.n_fit[i], 0);
    }
    assert_int_equal(cs.plateau_lo, 0);
    assert_int_equal(cs.plateau_hi, 3);
    tu_assert_close(cs.speed_mean, 20.0, 0.01, 0.0);
    tracks_free(&m);
}

static void test_default_thresholds_evenly_spaced(void **state)
{
    (void)state;
    double thr[8];
    crack_default_thresholds(0.0018, 0.0144, 8, thr);
    for (int i = 0; i < 8; i++) tu_assert_close(thr[i], 0.0018 + 0.0018 * i, 1e-12, 0.0);
    crack_default_thresholds(0.002, 0.009, 1, thr);
    assert_true(thr[0] == 0.002);
}

/* ---- collapse height and automatic thresholds ----------------------------- */

/* Tracks of markers 5 cm apart, four samples 1 ms apart, rows added in a
 * shuffled order: marker j falls to twice final[j] at the third sample and
 * comes back to final[j] at the last (h_c must use the last value); NAN in
 * final[j] leaves that marker's last sample out (its third one counts then). */
static void hand_tracks(MarkerTracks *m, const double *final, int n)
{
    tracks_init(m);
    const int rows = 4 * n;
    assert_true(n % 7 != 0); /* then 7 r mod 4n visits every row once */
    for (int r = 0; r < rows; r++) {
        const int q = (7 * r) % rows;
        const int j = q % n, k = q / n;
        const double f = isnan(final[j]) ? 0.01 : final[j];
        const double dy = k == 0 ? 0.0 : k == 1 ? 0.5 * f : k == 2 ? 2.0 * f : final[j];
        if (k == 3 && isnan(final[j])) continue;
        tracks_add(m, 0.05 * j, 1e-3 * k, dy);
    }
}

/* Eight markers: two only bent (1, 2 mm), five collapsed (17 to 20 mm) and
 * one 30 mm spike.  Sorted last values: 1, 2, 17, 18, 18, 19, 20, 30 mm; the
 * reference is the value at index (3 (n - 1)) / 4 = 5, 19 mm; markers above
 * a quarter of it (4.75 mm) are the six from 17 mm; their median, of an even
 * count, is (18 + 19) / 2 = 18.5 mm.  (The largest, 30 mm, or the mean of
 * all, 15.6 mm, would be wrong.)  The automatic thresholds are then 8 from
 * 0.1 h_c = 1.85 mm to 0.8 h_c = 14.8 mm, 1.85 mm apart. */
static void test_collapse_height_hand_made(void **state)
{
    (void)state;
    static const double final[] = {0.018, 0.001, 0.020, 0.017, 0.030, 0.002, 0.019, 0.018};
    MarkerTracks m;
    hand_tracks(&m, final, 8);
    assert_int_equal(m.n, 32);
    tu_assert_close(collapse_of(&m), 0.0185, 1e-12, 0.0);
    double thr[CS_MAX_THRESHOLDS];
    assert_int_equal(auto_thresholds_of(&m, thr), CS_AUTO_THRESHOLDS);
    assert_int_equal(CS_AUTO_THRESHOLDS, 8);
    for (int k = 0; k < 8; k++) tu_assert_close(thr[k], 0.00185 * (k + 1), 1e-12, 0.0);
    tracks_free(&m);

    /* odd count, a marker whose last sample is missing (its 2 x 10 mm = 20 mm
     * at the third sample counts), and the quarter rule's strict edge: last
     * values 5, 5.1, 19, 20 (missing), 21 mm; reference index (3 x 4) / 4 = 3:
     * 20 mm, quarter 5 mm: 5 mm is out, 5.1 in; median of 5.1, 19, 20, 21 mm
     * = (19 + 20) / 2 = 19.5 mm */
    static const double final2[] = {0.019, 0.005, NAN, 0.0051, 0.021};
    hand_tracks(&m, final2, 5);
    assert_int_equal(m.n, 19);
    tu_assert_close(collapse_of(&m), 0.0195, 1e-12, 0.0);
    tracks_free(&m);
    static const double final3[] = {0.019, 0.0051, 0.021};
    hand_tracks(&m, final3, 3); /* reference index 1: 19 mm; all three count; median 19 mm */
    tu_assert_close(collapse_of(&m), 0.019, 1e-12, 0.0);
    tracks_free(&m);
}

/* The plateau of Fig. 8, not the last sample: three markers land (A at 20 mm,
 * B at 18 mm after a bounce to 14 mm, C at 22 mm) and then creep by 6, 6 and
 * 5.5 mm from 0.2 s to 0.4 s, the debris compacting; D only bends (2 mm).
 * Finals 26, 24, 27.5, 2 mm: D is out, their median 26 mm, half 13 mm, first
 * passed at 0.116, 0.128, 0.132 s on the 4 ms grid: t_down = 0.132 s.  The
 * window [0.157, 0.207] s holds the samples 0.160 .. 0.204 s: 11 on the
 * plateau and one 0.004 s into the creep (+0.12, +0.12, +0.11 mm), so A's
 * mean is 20 + 0.12/12 mm, B's 18.01, C's 22.0092: h_c = 20.01 mm. */
static double plateau_dy(double t, double t0, double h, double creep)
{
    if (t <= t0) return 0.0;
    if (t < t0 + 0.02) return h * (t - t0) / 0.02;
    return t <= 0.2 ? h : h + creep * (t - 0.2) / 0.2;
}

static void test_collapse_height_plateau(void **state)
{
    (void)state;
    MarkerTracks m;
    tracks_init(&m);
    for (int k = 0; k <= 100; k++) {
        const double t = 0.004 * k;
        double b = plateau_dy(t, 0.11, 18e-3, 6e-3);
        if (t > 0.13 && t < 0.15) b = 14e-3; /* the bounce */
        tracks_add(&m, 0.00, t, plateau_dy(t, 0.10, 20e-3, 6e-3));
        tracks_add(&m, 0.05, t, b);
        tracks_add(&m, 0.10, t, plateau_dy(t, 0.12, 22e-3, 5.5e-3));
        tracks_add(&m, 0.15, t, 2e-3 * t / 0.4);
    }
    tu_assert_close(collapse_of(&m), 20e-3 + 0.12e-3 / 12.0, 1e-9, 0.0);
    tracks_free(&m);
}

/* No collapse: nothing moved (h_c NAN, no thresholds), a slab that rose
 * (negative displacements: NAN), empty tracks (NAN), and the 1 mm floor
 * (CS_MIN_COLLAPSE) on both sides. */
static void test_collapse_height_none(void **state)
{
    (void)state;
    double thr[CS_MAX_THRESHOLDS];
    MarkerTracks m;
    static const double still[] = {0.0, 0.0, 0.0}, rose[] = {-0.002, -0.001, -0.003};
    hand_tracks(&m, still, 3);
    assert_true(isnan(collapse_of(&m)));
    assert_int_equal(auto_thresholds_of(&m, thr), 0);
    tracks_free(&m);
    hand_tracks(&m, rose, 3);
    assert_true(isnan(collapse_of(&m)));
    tracks_free(&m);
    tracks_init(&m);
    assert_true(isnan(collapse_of(&m)));
    assert_int_equal(auto_thresholds_of(&m, thr), 0);
    static const double below[] = {0.00099, 0.00099, 0.00099}, at[] = {0.001, 0.001, 0.001};
    hand_tracks(&m, below, 3);
    tu_assert_close(collapse_of(&m), 0.00099, 1e-12, 0.0);
    assert_int_equal(auto_thresholds_of(&m, thr), 0);
    tracks_free(&m);
    hand_tracks(&m, at, 3);
    assert_int_equal(auto_thresholds_of(&m, thr), CS_AUTO_THRESHOLDS);
    tu_assert_close(thr[0], 1e-4, 1e-12, 0.0);
    tu_assert_close(thr[7], 8e-4, 1e-12, 0.0);
    tracks_free(&m);
}

/* ---- tip series ------------------------------------------------------------ */

/* Rebound (Fig. 8): marker A reaches h, rises on to 1.2 h, falls back to
 * 0.8 h and settles at h; marker B only rises.  The largest fall below a
 * marker's highest value after it first reached 0.9 h_c is A's 0.4 h, at
 * A's x and the time of its lowest point. */
static void test_rebound_hand_made(void **state)
{
    (void)state;
    const double h = 0.02;
    MarkerTracks m;
    tracks_init(&m);
    static const double ta[] = {0.0, 0.01, 0.02, 0.03, 0.04, 0.05, 0.06}, ya[] = {0.0, 0.5, 1.0, 1.2, 0.8, 1.0, 1.0};
    for (int k = 0; k < 7; k++) {
        tracks_add(&m, 0.3, ta[k], ya[k] * h);
        tracks_add(&m, 0.8, ta[k], fmin(1.0, ta[k] / 0.03) * h);
    }
    MarkerRows *r = rows_from_tracks(&m);
    const Rebound rb = marker_rebound(r, h);
    tu_assert_close(rb.drop_m, 0.4 * h, 1e-12, 0.0);
    tu_assert_close(rb.x_m, 0.3, 0.0, 0.0);
    tu_assert_close(rb.t_s, 0.04, 1e-12, 0.0);
    /* no marker reached 0.9 h_c: no rebound */
    assert_true(marker_rebound(r, 2.0 * h).drop_m == 0.0);
    rows_free(r);
    tracks_free(&m);
}

/* Suspended length (Fig. 15a): a front at c = 20 m/s from x = 0 at t = 0;
 * each marker (every 5 cm from 2.5 cm) drops to h_c tau = 50 ms after the
 * front has passed it, so the slab touches down c tau = 1 m behind the
 * front (to the marker spacing), first when the front is at 0.025 + 1 m. */
static double front_20mps(double t, void *ctx)
{
    (void)ctx;
    return 20.0 * t;
}

static void test_suspension_hand_made(void **state)
{
    (void)state;
    const double c = 20.0, tau = 0.05, hc = 0.02, dt = 5e-4;
    MarkerTracks m;
    tracks_init(&m);
    for (double t = 0.0; t <= 0.2 + 1e-12; t += dt)
        for (int j = 0; j < 60; j++) {
            const double x = 0.025 + 0.05 * j;
            tracks_add(&m, x, t, t >= x / c + tau - 1e-12 ? hc : 0.0);
        }
    MarkerRows *r = rows_from_tracks(&m);
    const Suspension sp = marker_suspension(r, hc, front_20mps, NULL, 2.9);
    print_message("    touchdown at %.4f s with the crack at %.4f m; suspended length %.4f m over %d rows\n", sp.t_touchdown_s,
                  sp.crack_at_touchdown_m, sp.suspended_mean_m, sp.n_rows);
    tu_assert_close(sp.t_touchdown_s, 0.025 / c + tau, 0.0, dt);
    tu_assert_close(sp.crack_at_touchdown_m, 0.025 + c * tau, 0.0, c * dt);
    tu_assert_close(sp.suspended_mean_m, c * tau, 0.0, 0.05);
    assert_true(sp.n_rows > 100);
    rows_free(r);
    tracks_free(&m);
}

/* Three markers, four times, rows shuffled.  s = 0.5: at t = 0 nothing
 * exceeds (NAN); at t = 1 marker 0 only; at t = 2 marker 0.2 exceeds while
 * 0.1 does not (furthest wins); at t = 3 marker 0.2 has come back and 0.1 is
 * exactly at s (not exceeding) with 0 above: tip 0. */
static void test_tip_series_hand_made_three_markers(void **state)
{
    (void)state;
    static const double rows[][3] = {
        { 0.2, 2.0, 0.7 }, { 0.0, 0.0, 0.1 }, { 0.1, 3.0, 0.5 }, { 0.0, 2.0, 0.9 },
        { 0.2, 0.0, 0.0 }, { 0.1, 1.0, 0.2 }, { 0.0, 3.0, 0.9 }, { 0.2, 1.0, 0.3 },
        { 0.1, 0.0, 0.0 }, { 0.0, 1.0, 0.6 }, { 0.2, 3.0, 0.4 }, { 0.1, 2.0, 0.4 },
    };
    MarkerTracks m;
    tracks_init(&m);
    for (size_t i = 0; i < sizeof rows / sizeof rows[0]; i++)
        tracks_add(&m, rows[i][0], rows[i][1], rows[i][2]);
    MarkerRows *r = rows_from_tracks(&m);
    double times[4], tips[4], tips_low[4];
    int n = 0;
    for (rows_rewind(r); rows_next(r); n++) {
        assert_true(n < 4);
        times[n] = r->t;
        tips[n] = rows_tip(r, 0.5);
        tips_low[n] = rows_tip(r, 0.05);
    }
    assert_int_equal(n, 4);
    assert_int_equal(rows_count(r), 4);
    for (int k = 0; k < 4; k++) assert_true(times[k] == (double)k);
    assert_true(isnan(tips[0]));
    assert_true(tips[1] == 0.0);
    assert_true(tips[2] == 0.2);
    assert_true(tips[3] == 0.0);
    assert_true(tips_low[0] == 0.0 && tips_low[1] == 0.2 && tips_low[2] == 0.2 && tips_low[3] == 0.2);
    rows_free(r);
    tracks_free(&m);
}

/* ---- CSV reader ------------------------------------------------------------ */

static int read_csv(const char *name, const char *text, MarkerTracks *m, char *err)
{
    char *path = tu_write_temp(g_dir, name, text);
    int status = tracks_read_csv(path, m, err, ERRLEN);
    unlink(path);
    free(path);
    return status;
}

/* The read must fail at name:line with the fragment in the message and add no rows. */
static void expect_csv_error(const char *name, const char *text, int line, const char *frag)
{
    MarkerTracks m;
    tracks_init(&m);
    tracks_add(&m, 9.0, 9.0, 9.0);
    char err[ERRLEN], where[128];
    assert_int_not_equal(read_csv(name, text, &m, err), 0);
    printf("    %s\n", err);
    if (line > 0) snprintf(where, sizeof where, "%s:%d: ", name, line);
    else snprintf(where, sizeof where, "%s", name);
    tu_assert_contains(err, g_dir);
    tu_assert_contains(err, where);
    tu_assert_contains(err, frag);
    assert_int_equal(m.n, 1);
    tracks_free(&m);
}

static void test_csv_permuted_columns_extra_column_comments(void **state)
{
    (void)state;
    const char *text = "# marker tracks from a field video\r\n"
                       "\n"
                       "dy_m, note ,t_s,x_m\r\n"
                       "0.001,a,0.5,0.1\r\n"
                       "  # a comment in the middle\n"
                       "\n"
                       "-2.5e-3 , b , 0.25 , 1.75\n"
                       "0.0125,,1,0\n";
    MarkerTracks m;
    tracks_init(&m);
    char err[ERRLEN];
    int status = read_csv("permuted.csv", text, &m, err);
    if (status) print_error("%s\n", err);
    assert_int_equal(status, 0);
    assert_int_equal(m.n, 3);
    static const double x[] = { 0.1, 1.75, 0.0 }, t[] = { 0.5, 0.25, 1.0 };
    static const double dy[] = { 0.001, -2.5e-3, 0.0125 };
    for (int i = 0; i < 3; i++) {
        assert_true(m.x[i] == x[i]);
        assert_true(m.t[i] == t[i]);
        assert_true(m.dy[i] == dy[i]);
    }
    tracks_free(&m);
}

/* A UTF-8 byte-order mark before the header is dropped; rows are appended. */
static void test_csv_bom_and_append(void **state)
{
    (void)state;
    MarkerTracks m;
    tracks_init(&m);
    tracks_add(&m, 1.0, 2.0, 3.0);
    char err[ERRLEN];
    assert_int_equal(read_csv("bom.csv", "\xEF\xBB\xBFx_m,t_s,dy_m\n0.5,0.25,0.125\n", &m, err), 0);
    assert_int_equal(m.n, 2);
    assert_true(m.x[0] == 1.0 && m.x[1] == 0.5 && m.t[1] == 0.25 && m.dy[1] == 0.125);
    tracks_free(&m);
}

static void test_csv_not_a_number_names_line(void **state)
{
    (void)state;
    expect_csv_error("nan.csv", "x_m,t_s,dy_m\n0,0,0\n# note\n0.05,0.001,abc\n", 4, "not a number");
    expect_csv_error("empty.csv", "x_m,t_s,dy_m\n0,,0\n", 2, "'t_s': not a number");
    expect_csv_error("junk.csv", "x_m,t_s,dy_m\n0,0,0.1x\n", 2, "'dy_m'");
    expect_csv_error("inf.csv", "x_m,t_s,dy_m\n0,0,inf\n", 2, "not a finite number");
}

static void test_csv_wrong_column_count_names_line(void **state)
{
    (void)state;
    expect_csv_error("few.csv", "x_m,t_s,dy_m,dx_m\n0,0,0,0\n0,0,0\n", 3, "3 columns, but the header has 4");
    expect_csv_error("many.csv", "x_m,t_s,dy_m\n\n0,0,0,7\n", 3, "4 columns");
}

static void test_csv_missing_column_is_error(void **state)
{
    (void)state;
    expect_csv_error("nody.csv", "x_m,t_s,dz_m\n0,0,0\n", 1, "no column 'dy_m'");
    expect_csv_error("twice.csv", "# c\nx_m,t_s,dy_m,x_m\n0,0,0,0\n", 2, "appears twice");
    expect_csv_error("header_only.csv", "x_m,t_s,dy_m\n", 0, "no data rows");
    expect_csv_error("blank.csv", "# nothing\n\n", 0, "no header");
}

static void test_csv_missing_file_is_error(void **state)
{
    (void)state;
    MarkerTracks m;
    tracks_init(&m);
    char err[ERRLEN];
    assert_int_not_equal(tracks_read_csv("/nonexistent/markers.csv", &m, err, sizeof err), 0);
    tu_assert_contains(err, "/nonexistent/markers.csv");
    assert_int_equal(m.n, 0);
    tracks_free(&m);
}

/* ---- errors ----------------------------------------------------------------- */

static void test_no_propagation_is_error_with_nan_speed(void **state)
{
    (void)state;
    Front f = front_default(20.0);
    f.x_start = f.x_stop = -0.001; /* every marker only bends, 0.05 h_c at most */
    MarkerTracks m;
    front_tracks(&f, &m);
    double thr[8];
    crack_default_thresholds(0.1 * HC, 0.8 * HC, 8, thr);
    CrackSpeed cs;
    char err[ERRLEN] = "";
    assert_int_not_equal(speed_of(&m, thr, 8, &cs, err, sizeof err), 0);
    printf("    %s\n", err);
    tu_assert_contains(err, "no threshold gives a usable fit");
    assert_true(isnan(cs.speed_mean));
    assert_int_equal(cs.plateau_lo, -1);
    for (int i = 0; i < 8; i++) assert_true(isnan(cs.speed[i]));
    tracks_free(&m);
}

static void test_bad_thresholds_are_errors(void **state)
{
    (void)state;
    Front f = front_default(20.0);
    MarkerTracks m;
    front_tracks(&f, &m);
    CrackSpeed cs;
    char err[ERRLEN];
    const double neg[] = { -0.001, 0.002 }, desc[] = { 0.003, 0.002 }, zero[] = { 0.0 };
    assert_int_not_equal(speed_of(&m, neg, 2, &cs, err, sizeof err), 0);
    tu_assert_contains(err, "positive");
    assert_int_not_equal(speed_of(&m, zero, 1, &cs, err, sizeof err), 0);
    tu_assert_contains(err, "positive");
    assert_int_not_equal(speed_of(&m, desc, 2, &cs, err, sizeof err), 0);
    tu_assert_contains(err, "ascending");
    assert_int_not_equal(speed_of(&m, desc, 0, &cs, err, sizeof err), 0);
    assert_int_not_equal(speed_of(&m, desc, CS_MAX_THRESHOLDS + 1, &cs, err, sizeof err), 0);
    assert_true(isnan(cs.speed_mean));
    tracks_free(&m);
}

static void test_empty_tracks_are_error(void **state)
{
    (void)state;
    MarkerTracks m;
    tracks_init(&m);
    CrackSpeed cs;
    char err[ERRLEN];
    const double thr[] = { 0.002 };
    assert_int_not_equal(speed_of(&m, thr, 1, &cs, err, sizeof err), 0);
    tu_assert_contains(err, "at least 2 markers");
    assert_true(isnan(cs.speed_mean));
}

int main(void)
{
    char tmpl[] = "/tmp/snowdem-test-crack-speed-XXXXXX";
    g_dir = mkdtemp(tmpl);
    if (!g_dir) {
        perror("mkdtemp");
        return 1;
    }
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_speed_clean_front_20mps_within_1pct),
        cmocka_unit_test(test_speed_noisy_front_20mps_within_1pct),
        cmocka_unit_test(test_speed_ignores_slow_onset_and_arrest),
        cmocka_unit_test(test_speed_slow_onset_arrest_and_noise),
        cmocka_unit_test(test_speed_fast_front_45mps_within_1pct),
        cmocka_unit_test(test_speed_fast_noisy_front_45mps_within_2pct),
        cmocka_unit_test(test_plateau_excludes_thresholds_on_faster_precursor),
        cmocka_unit_test(test_plateau_skips_thresholds_above_collapse),
        cmocka_unit_test(test_default_thresholds_evenly_spaced),
        cmocka_unit_test(test_tip_series_hand_made_three_markers),
        cmocka_unit_test(test_collapse_height_hand_made),
        cmocka_unit_test(test_collapse_height_plateau),
        cmocka_unit_test(test_rebound_hand_made),
        cmocka_unit_test(test_suspension_hand_made),
        cmocka_unit_test(test_collapse_height_none),
        cmocka_unit_test(test_csv_permuted_columns_extra_column_comments),
        cmocka_unit_test(test_csv_bom_and_append),
        cmocka_unit_test(test_csv_not_a_number_names_line),
        cmocka_unit_test(test_csv_wrong_column_count_names_line),
        cmocka_unit_test(test_csv_missing_column_is_error),
        cmocka_unit_test(test_csv_missing_file_is_error),
        cmocka_unit_test(test_no_propagation_is_error_with_nan_speed),
        cmocka_unit_test(test_bad_thresholds_are_errors),
        cmocka_unit_test(test_empty_tracks_are_error),
    };
    int failed = cmocka_run_group_tests_name("crack_speed", tests, NULL, NULL);
    rmdir(g_dir);
    return failed;
}
