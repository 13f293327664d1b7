/* test_lab.c -- acceptance tests of the calibration (src/lab/, SPEC section 3).
 *
 * Verifies, with numbers measured by the virtual laboratory:
 *   - slab: the uniaxial test (src/lab/lab.c, lab_slab_test) on a 20 x 10
 *     grain sample (the size `pst calibrate slab` uses) recovers the
 *     micro->macro relation E = (k_n + kbar_n) / (pi r) (paper Eq. 4) at the
 *     bond stiffnesses kbar_n = 1e3, 1e5 and 1.5e6 N/m (both ends and the
 *     middle of the paper's range), in tension and in compression, within 2 %;
 *     the measured tensile strength at the default E is within 5 % of
 *     slab.tensile_strength; a purely elastic slab (tensile strength inf)
 *     reports an infinite strength and stays linear up to strain 1e-3;
 *   - weak layer, default (calibrated) constants, 6 Lambda triangles: the
 *     compressive strength (loading angle 0) is within 5 % of 750 Pa and the
 *     tensile strength (angle 180) within 5 % of 0.8 x 750 = 600 Pa; at 30,
 *     45 and 60 degrees the shear stress at failure is below half the
 *     compressive strength; the shear at failure falls as the normal stress
 *     at failure approaches the compressive strength (shear at 15 degrees <
 *     shear at 60 degrees); the envelope is linear in the strength: doubling
 *     weak_layer.compressive_strength doubles the peaks at 0, 90 and 180
 *     degrees within 3 %;
 *   - stability of the weak layer under the slab's weight: the default PST
 *     scene with no saw, a purely elastic slab and a 0.6 m column (the weak
 *     layer is uniform, so a short column is representative), with slab
 *     density such that rho g D = 650 Pa < sigma_c^WL = 750 Pa, breaks no
 *     weak-layer or interface bond while settling nor in the following 1 s
 *     of simulated time; the counter-check at rho g D = 850 Pa > 750 Pa must
 *     break weak-layer bonds (so the first check can fail).  Measured once
 *     while writing this test, not asserted: with the default settling
 *     (0.1 s, gravity ramped over 0.06 s) 670 Pa holds and 700 Pa fails, by
 *     shear at the Lambda feet next to the column's free ends, where the
 *     slab's weight plus the layer's own weight (36 Pa) comes within 2-6 %
 *     of the rig's sigma_c.  With 0.05 s of settling even 600 Pa failed: the
 *     compliant layer (kbar_n = 8e3 N/m; slab on it: period ~40 ms) is then
 *     loaded dynamically.
 * Why: the PST's outcome hangs on the slab's stiffness and strength and on
 * the weak layer's envelope; the user gives macroscopic values and trusts
 * the program's micro parameters to deliver them.
 *
 * Everything runs on one OpenMP thread (as `pst calibrate` does); step_once
 * is called outside a parallel region, where the stages' orphaned
 * work-sharing loops run serially.  Run time about 5.5 s on one core
 * (slab tests 2.4 s, weak-layer tests 0.3 s, two 1 s stability runs 1.8 s
 * each).
 */
#include "testutil.h"

#include <time.h>

#include "lab.h"
#include "micro.h"
#include "params.h"
#include "run.h"

#ifdef _OPENMP
#include <omp.h>
#endif

#define SLAB_NX 20       /* slab sample, grains along the load */
#define SLAB_NY 10       /* slab sample, grains across */
#define WL_TRIANGLES 6   /* weak-layer sample, as pst calibrate weak-layer */
#define G 9.81           /* m/s^2, as the engine */
#define ERRLEN 2048

static double wall_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int setup_threads(void **state)
{
    (void)state;
#ifdef _OPENMP
    omp_set_num_threads(1);
#endif
    return 0;
}

/* ---- slab ------------------------------------------------------------------ */

/* Eq. 4 written out here (not micro_youngs_modulus): E = (k_n + kbar_n)/(pi r). */
static double eq4(double kn, double kbar, double r) { return (kn + kbar) / (M_PI * r); }

static void check_slab_modulus(double kbar)
{
    Params p;
    params_defaults(&p);
    p.slab_youngs_modulus = micro_youngs_modulus(p.contact_normal_stiffness, kbar, p.slab_grain_radius);
    const double E = eq4(p.contact_normal_stiffness, kbar, p.slab_grain_radius);
    tu_assert_close(p.slab_youngs_modulus, E, 1e-12, 0.0);
    SlabTest t;
    assert_int_equal(lab_slab_test(&p, SLAB_NX, SLAB_NY, &t), 0);
    print_message("slab %dx%d, kbar_n = %.3g N/m (derived back %.6g): E Eq.4 = %.5g Pa, tension %.5g Pa (%+.2f %%), "
                  "compression %.5g Pa (%+.2f %%), sigma_t %.5g Pa (target %.5g), %ld steps, %.2f s\n",
                  SLAB_NX, SLAB_NY, kbar, t.kbar_n, E, t.youngs_tension, 100.0 * (t.youngs_tension / E - 1.0),
                  t.youngs_compression, 100.0 * (t.youngs_compression / E - 1.0), t.tensile_measured, t.tensile_target,
                  t.steps, t.wall_s);
    tu_assert_close(t.kbar_n, kbar, 1e-9, 0.0); /* the scene inverts Eq. 4 */
    tu_assert_close(t.youngs_tension, E, 0.02, 0.0);
    tu_assert_close(t.youngs_compression, E, 0.02, 0.0);
    curve_free(&t.tension);
    curve_free(&t.compression);
}

static void test_slab_modulus_soft(void **state)
{
    (void)state;
    check_slab_modulus(1e3);
}

static void test_slab_modulus_mid(void **state)
{
    (void)state;
    check_slab_modulus(1e5);
}

static void test_slab_modulus_stiff(void **state)
{
    (void)state;
    check_slab_modulus(1.5e6);
}

static void test_slab_tensile_strength(void **state)
{
    (void)state;
    Params p;
    params_defaults(&p);
    SlabTest t;
    assert_int_equal(lab_slab_test(&p, SLAB_NX, SLAB_NY, &t), 0);
    print_message("slab %dx%d at the default E = %.4g Pa: tensile strength %.5g Pa, target %.5g Pa (%+.2f %%); "
                  "E tension %.5g Pa, compression %.5g Pa\n",
                  SLAB_NX, SLAB_NY, p.slab_youngs_modulus, t.tensile_measured, p.slab_tensile_strength,
                  100.0 * (t.tensile_measured / p.slab_tensile_strength - 1.0), t.youngs_tension, t.youngs_compression);
    assert_true(isfinite(t.tensile_measured));
    tu_assert_close(t.tensile_measured, p.slab_tensile_strength, 0.05, 0.0);
    /* the sample did fail: the tension curve ends well below its peak */
    assert_true(t.tension.n > 10);
    assert_true(fabs(t.tension.stress[t.tension.n - 1]) < 0.5 * t.tensile_measured);
    curve_free(&t.tension);
    curve_free(&t.compression);
}

static void test_slab_elastic(void **state)
{
    (void)state;
    Params p;
    params_defaults(&p);
    p.slab_tensile_strength = INFINITY;
    SlabTest t;
    assert_int_equal(lab_slab_test(&p, SLAB_NX, SLAB_NY, &t), 0);
    const Curve *c = &t.tension;
    assert_true(c->n > 10);
    const double eps_end = c->strain[c->n - 1], sig_end = c->stress[c->n - 1];
    print_message("elastic slab %dx%d: tensile strength %g; tension to strain %.4g, stress there %.5g Pa "
                  "(E x strain = %.5g Pa); E tension %.5g Pa, compression %.5g Pa (target %.5g)\n",
                  SLAB_NX, SLAB_NY, t.tensile_measured, eps_end, sig_end, p.slab_youngs_modulus * eps_end,
                  t.youngs_tension, t.youngs_compression, p.slab_youngs_modulus);
    assert_true(isinf(t.tensile_measured) && t.tensile_measured > 0.0);
    assert_true(isinf(t.tensile_target));
    /* pulled to strain 1e-3 without breaking: still linear at the end */
    tu_assert_close(eps_end, 1e-3, 0.02, 0.0);
    tu_assert_close(sig_end, p.slab_youngs_modulus * eps_end, 0.03, 0.0);
    tu_assert_close(t.youngs_tension, p.slab_youngs_modulus, 0.02, 0.0);
    curve_free(&t.tension);
    curve_free(&t.compression);
}

/* ---- weak layer -------------------------------------------------------------- */

static EnvelopePoint wl_point(const Params *p, double angle)
{
    EnvelopePoint e;
    assert_int_equal(lab_wl_test(p, angle, WL_TRIANGLES, &e, NULL), 0);
    print_message("WL sigma_c = %g Pa, angle %5.1f: normal %8.2f Pa, shear %7.2f Pa, peak %8.2f Pa at %.3g m "
                  "(porosity %.3f, %ld steps)\n",
                  p->weak_layer_compressive_strength, angle, e.normal_pa, e.shear_pa, e.peak_pa, e.disp_at_peak_m,
                  e.porosity, e.steps);
    return e;
}

static void test_wl_compressive_tensile(void **state)
{
    (void)state;
    Params p;
    params_defaults(&p);
    assert_true(p.weak_layer_compressive_strength == 750.0);
    assert_true(p.weak_layer_tension_compression_ratio == 0.8);
    const EnvelopePoint c = wl_point(&p, 0.0), t = wl_point(&p, 180.0);
    print_message("WL compressive strength %.2f Pa (target 750, %+.2f %%), tensile strength %.2f Pa (target 600, %+.2f %%)\n",
                  c.peak_pa, 100.0 * (c.peak_pa / 750.0 - 1.0), t.peak_pa, 100.0 * (t.peak_pa / 600.0 - 1.0));
    tu_assert_close(c.peak_pa, 750.0, 0.05, 0.0);
    tu_assert_close(c.normal_pa, 750.0, 0.05, 0.0); /* pure compression: all normal */
    tu_assert_close(t.peak_pa, 600.0, 0.05, 0.0);
    tu_assert_close(t.normal_pa, -600.0, 0.05, 0.0); /* pure tension: normal < 0 */
}

static void test_wl_shear_envelope(void **state)
{
    (void)state;
    Params p;
    params_defaults(&p);
    const double sig_c = wl_point(&p, 0.0).peak_pa;
    const double angles[] = {30.0, 45.0, 60.0};
    for (int k = 0; k < 3; k++) {
        const EnvelopePoint e = wl_point(&p, angles[k]);
        print_message("  angle %g: shear at failure %.2f Pa vs sigma_c / 2 = %.2f Pa (normal %.2f Pa)\n", angles[k],
                      e.shear_pa, 0.5 * sig_c, e.normal_pa);
        assert_true(e.shear_pa > 0.0);
        assert_true(e.normal_pa > 0.0 && e.normal_pa < sig_c); /* shear-compression quadrant */
        assert_true(e.shear_pa < 0.5 * sig_c);
    }
    /* the shear strength falls as the normal stress nears sigma_c */
    const EnvelopePoint e15 = wl_point(&p, 15.0), e60 = wl_point(&p, 60.0);
    print_message("  shear at failure: 15 deg %.2f Pa (normal %.2f Pa) < 60 deg %.2f Pa (normal %.2f Pa)\n",
                  e15.shear_pa, e15.normal_pa, e60.shear_pa, e60.normal_pa);
    assert_true(e15.normal_pa > e60.normal_pa);
    assert_true(e15.shear_pa < e60.shear_pa);
}

static void test_wl_linearity(void **state)
{
    (void)state;
    Params p;
    params_defaults(&p);
    Params q = p;
    q.weak_layer_compressive_strength = 2.0 * p.weak_layer_compressive_strength;
    const double angles[] = {0.0, 90.0, 180.0};
    for (int k = 0; k < 3; k++) {
        const EnvelopePoint a = wl_point(&p, angles[k]), b = wl_point(&q, angles[k]);
        print_message("  angle %g: peak %.2f Pa at sigma_c^WL = %g, %.2f Pa at %g: ratio %.4f\n", angles[k], a.peak_pa,
                      p.weak_layer_compressive_strength, b.peak_pa, q.weak_layer_compressive_strength,
                      b.peak_pa / a.peak_pa);
        tu_assert_close(b.peak_pa, 2.0 * a.peak_pa, 0.03, 0.0);
    }
}

/* ---- stability under the slab's weight ------------------------------------- */

/* Default PST, no saw, elastic slab, 0.6 m column, slab load rho g D = load_pa.
 * Returns the weak-layer + interface bonds broken after settling and 1 s. */
static int wl_breaks_under(double load_pa)
{
    static Sim s;
    char err[ERRLEN] = "";
    memset(&s, 0, sizeof s);
    s.threads = 1;
    Params *p = &s.p;
    params_defaults(p);
    p->effects_saw = 0;
    p->slab_tensile_strength = INFINITY;
    p->geometry_column_length = 0.6;
    p->output_plots = 0;
    p->slab_density = load_pa / (G * p->slab_thickness);
    int status = params_check(p, err, sizeof err);
    if (status) print_error("params_check: %s\n", err);
    assert_int_equal(status, 0);
    TimestepReport tr;
    status = run_prepare(&s, &tr, err, sizeof err);
    if (status) print_error("run_prepare: %s\n", err);
    assert_int_equal(status, 0);
    assert_true(fabs(s.slab_thickness - p->slab_thickness) < 1e-12); /* 10 whole rows: D = 0.2 m */
    /* the load the weak layer carries, from the slab grains' masses */
    double m_slab = 0.0, m_wl = 0.0;
    for (int q = 0; q < s.g.n; q++) {
        if (s.g.layer[q] == LAYER_SLAB) m_slab += s.g.m[q];
        if (s.g.layer[q] == LAYER_WL) m_wl += s.g.m[q];
    }
    const double load = m_slab * G / (s.column_length * s.depth), load_wl = m_wl * G / (s.column_length * s.depth);
    const double t0 = wall_now();
    run_settle(&s);
    const int after_settle = bonds_broken_weak_layer(&s.b);
    const long n = (long)ceil(1.0 / s.dt);
    for (long k = 0; k < n; k++) step_once(&s);
    const int broken = bonds_broken_weak_layer(&s.b);
    print_message("stability, rho g D = %.0f Pa (rho = %.2f kg/m^3, slab weight / area %.2f Pa, WL own weight %.2f Pa, column %.2f m, "
                  "%d grains, %d bonds): WL+interface bonds broken %d after settling, %d after t = %.3f s "
                  "(slab %d); dt %.3g s, %ld steps, %.2f s wall\n",
                  load_pa, p->slab_density, load, load_wl, s.column_length, s.g.n, s.b.n, after_settle, broken, s.t,
                  s.b.n_broken[BOND_SLAB], s.dt, n, wall_now() - t0);
    tu_assert_close(load, load_pa, 1e-6, 0.0);
    assert_true(s.t >= 1.0 - 1e-9);
    assert_int_equal(s.b.n_broken[BOND_SLAB], 0); /* elastic slab */
    sim_free(&s);
    return broken;
}

static void test_wl_stable_under_650(void **state)
{
    (void)state;
    assert_int_equal(wl_breaks_under(650.0), 0);
}

static void test_wl_breaks_under_850(void **state)
{
    (void)state;
    assert_true(wl_breaks_under(850.0) > 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_slab_modulus_soft),
        cmocka_unit_test(test_slab_modulus_mid),
        cmocka_unit_test(test_slab_modulus_stiff),
        cmocka_unit_test(test_slab_tensile_strength),
        cmocka_unit_test(test_slab_elastic),
        cmocka_unit_test(test_wl_compressive_tensile),
        cmocka_unit_test(test_wl_shear_envelope),
        cmocka_unit_test(test_wl_linearity),
        cmocka_unit_test(test_wl_stable_under_650),
        cmocka_unit_test(test_wl_breaks_under_850),
    };
    return cmocka_run_group_tests(tests, setup_threads, NULL);
}
