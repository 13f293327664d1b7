/* test_closedform.c -- the engine against closed-form beam theory (issue
 * 10 item 3; docs/MODEL.md section 15).
 *
 *   - analysis/foundation.c's formulas against numbers worked out by hand;
 *   - a slab clamped at one end (its first column is a fixed plate) under its
 *     own weight, relaxed with local damping, against Euler-Bernoulli: tip
 *     deflection q l^4 / (8 EI) and the surface stress 3 q (l - x)^2 / D^2
 *     over the middle of the span (from x = D/2, past the clamp's local
 *     disturbance, to l/2), within 5 %.  l / D = 10 (8 rows): the lattice's
 *     shear compliance, which Euler-Bernoulli leaves out, adds to the tip
 *     deflection (measured +3.75 % here; +9 % at l / D = 5 with 10 rows);
 *   - a PST with an unbreakable weak layer and an elastic slab, the saw (an
 *     idealised cut) stopped at a = 0.3 m, relaxed with local damping, against
 *     the beam on a Winkler foundation whose stiffness is the one the virtual
 *     laboratory measures (compression test, 2.23e6 Pa/m): the slab's added
 *     deflection over the column within 15 % of the largest (measured 11 %).
 * The suspended length behind a running crack against Eq. 8 is reported by
 * every run (summary.json, crack_length_at_touchdown_m); its computation is
 * tested on constructed tracks in test_summary.c.
 *
 * One thread; about 10 s (the cantilever 3 s, the sawn PST 7 s).
 */
#include "testutil.h"

#include "analysis/beam.h"
#include "analysis/foundation.h"
#include "analysis/insitu.h"
#include "analysis/love.h"
#include "engine/step.h"
#include "integrate/timestep.h"
#include "lab/lab.h"
#include "run/run.h"
#include "scene/micro.h"
#include "scene/scene.h"
#include "wall/rig.h"
#include "wall/saw.h"

#ifdef _OPENMP
#include <omp.h>
#endif

#define G G_ACCEL /* core/snow.h */


/* ---- the formulas ----------------------------------------------------------- */

static void test_formulas(void **state)
{
    (void)state;
    /* E = 7.8 MPa, D = 0.2 m: EI = 7.8e6 x 0.008 / 12 = 5200 N m; q = 490.5 Pa */
    const double EI = slab_rigidity(7.8e6, 0.2), q = 250.0 * G * 0.2;
    tu_assert_close(EI, 5200.0, 1e-12, 0.0);
    /* cantilever l = 1 m: tip 490.5 / (8 x 5200) = 1.17909e-2 m; root stress 3 x 490.5 / 0.04 = 36787.5 Pa */
    tu_assert_close(cantilever_deflection(q, EI, 1.0, 1.0), 490.5 / 41600.0, 1e-12, 0.0);
    tu_assert_close(cantilever_deflection(q, EI, 1.0, 0.5), 490.5 * 0.25 * (6.0 - 2.0 + 0.25) / (24.0 * 5200.0), 1e-12, 0.0);
    tu_assert_close(cantilever_surface_stress(q, 0.2, 1.0, 0.0), 36787.5, 1e-12, 0.0);
    /* Winkler k = 2.08e6 Pa/m: 1/lambda = (4 x 5200 / 2.08e6)^(1/4) = 0.01^(1/4) = 0.316228 m */
    const double k = 2.08e6, len = winkler_length(EI, k);
    tu_assert_close(len, sqrt(0.1), 1e-12, 0.0);
    /* far from the cut the slab sinks q / k; at the tip the stress is q (1 + a/len)^2 */
    tu_assert_close(winkler_sawn_deflection(q, EI, k, 0.3, 50.0), q / k, 1e-12, 0.0);
    tu_assert_close(winkler_tip_stress(q, EI, k, 0.3), q * pow(1.0 + 0.3 / sqrt(0.1), 2.0), 1e-12, 0.0);
    tu_assert_close(k * winkler_sawn_deflection(q, EI, k, 0.3, 0.3), winkler_tip_stress(q, EI, k, 0.3), 1e-12, 0.0);
    /* no cut: a uniformly supported slab */
    tu_assert_close(winkler_sawn_deflection(q, EI, k, 0.0, 0.0), q / k, 1e-12, 0.0);
    /* the overhang is continuous with the supported part in value and slope at x = a */
    const double a = 0.3, h = 1e-7, e = 1e-10;
    tu_assert_close(winkler_sawn_deflection(q, EI, k, a, a - e), winkler_sawn_deflection(q, EI, k, a, a), 1e-9, 0.0);
    const double sl = (winkler_sawn_deflection(q, EI, k, a, a - h) - winkler_sawn_deflection(q, EI, k, a, a - 2 * h)) / h;
    const double sr = (winkler_sawn_deflection(q, EI, k, a, a + 2 * h) - winkler_sawn_deflection(q, EI, k, a, a + h)) / h;
    tu_assert_close(sl, sr, 1e-4, 0.0);
    /* stress criterion: sigma_c = 750 Pa is reached after (sqrt(750 / 490.5) - 1) x 0.316228 m */
    tu_assert_close(winkler_critical_cut(q, EI, k, 750.0), (sqrt(750.0 / q) - 1.0) * sqrt(0.1), 1e-12, 0.0);
    assert_true(winkler_critical_cut(q, EI, k, 400.0) == 0.0); /* overloaded without a cut */
}

/* ---- cantilever --------------------------------------------------------------- */

/* The slab on a compliant layer at touchdown (issue 18 item 3): the drop of
 * the free end is the deflection formula's; the largest moment is the largest
 * EI w'' of the deflection (central differences on a 0.1 mm grid); a stiff
 * layer gives back Eq. 7-8's clamp, a soft one touches down at a shorter cut
 * with a lower stress. */
static void test_touchdown(void **state)
{
    (void)state;
    const double rho = 100.0, E = 0.83e6, D = 0.2, hc = 0.02, q = rho * G * D, EI = slab_rigidity(E, D);
    const double k = 2.0e6;
    double a;
    assert_int_equal(winkler_touchdown(q, EI, k, hc, &a), 0);
    tu_assert_close(winkler_sawn_drop(q, EI, k, a), hc, 1e-9, 0.0);
    tu_assert_close(winkler_sawn_deflection(q, EI, k, a, 0.0) - q / k, hc, 1e-9, 0.0);
    const double h = 1e-4;
    double m_fd = 0.0;
    for (double x = a + h; x < a + 2.0; x += h) {
        const double w2 = (winkler_sawn_deflection(q, EI, k, a, x + h) - 2.0 * winkler_sawn_deflection(q, EI, k, a, x) +
                           winkler_sawn_deflection(q, EI, k, a, x - h)) / (h * h);
        m_fd = fmax(m_fd, EI * w2);
    }
    const double m = winkler_max_moment(q, EI, k, a);
    tu_assert_close(m, m_fd, 1e-4, 0.0);
    assert_true(m > 0.5 * q * a * a);
    const double l0 = beam_touchdown_length(E, D, hc, rho, 0.0), clamp = beam_sigma_xx(rho, D, 0.0, l0);
    double lt;
    const double soft = beam_compliant_sigma_xx(rho, D, 0.0, E, k, hc, &lt);
    tu_assert_close(lt, a, 1e-12, 0.0);
    tu_assert_close(soft, 6.0 * m / (D * D), 1e-12, 0.0);
    assert_true(lt < l0 && soft < clamp);
    const double stiff = beam_compliant_sigma_xx(rho, D, 0.0, E, 1e16, hc, &lt); /* 1/lambda 0.7 mm */
    tu_assert_close(lt, l0, 2e-3, 0.0);
    tu_assert_close(stiff, clamp, 5e-3, 0.0);
    /* on a slope the downslope pull of the overhang adds rho g l sin psi */
    const double psi = 0.4, sl = beam_compliant_sigma_xx(rho, D, psi, E, k, hc, &lt);
    double a_psi;
    assert_int_equal(winkler_touchdown(q * cos(psi), EI, k, hc, &a_psi), 0);
    tu_assert_close(sl, 6.0 * winkler_max_moment(q * cos(psi), EI, k, a_psi) / (D * D) + rho * G * a_psi * sin(psi), 1e-12, 0.0);
    print_message("touchdown on k = %.3g Pa/m: cut %.3f m (clamped l0 %.3f m), surface stress %.4g Pa = %.3f of Eq. 7-8\n",
                  k, a, l0, soft, soft / clamp);
}

static void test_cantilever(void **state)
{
    (void)state;
    static Sim s;
    memset(&s, 0, sizeof s);
    params_defaults(&s.p);
    s.p.slab_tensile_strength = INFINITY;
    s.p.effects_saw = 0;
    s.p.weak_layer_present = 0;
    const int nx = 81, ny = 8; /* l = 1.6 m, D = 0.16 m */
    scene_build_cantilever(&s, nx, ny);
    const TimestepReport tr = timestep_bound(&s);
    s.dt_crit = tr.dt_crit;
    s.dt = 0.5 * tr.dt_crit;
    s.local_damping = 0.7;
    saw_init(&s);
    step_assemble(&s, 1); /* quasi-static: local damping on */
    step_prime(&s);
    const double D = s.slab_thickness, r = s.p.slab_grain_radius, l = 2.0 * r * (nx - 1);
    const double q = s.p.slab_density * G * D, EI = slab_rigidity(s.p.slab_youngs_modulus, D);
    /* five periods of the cantilever's first mode, damped: static within 0.1 % */
    const double f1 = 3.516 / (2.0 * M_PI * l * l) * sqrt(EI / (s.p.slab_density * D));
    const long n = (long)(5.0 / f1 / s.dt);
    for (long k = 0; k < n; k++) step_once(&s);
    const SlabLattice *lt = &s.lattice;
    double tip = 0.0;
    for (int iy = 0; iy < ny; iy++) tip += lt->y0 + iy * lt->pitch - s.g.y[lt->grain[iy * nx + nx - 1]];
    tip /= ny;
    /* the tip column's centre is at x = l - r: the beam's deflection there */
    const double w_tip = cantilever_deflection(q, EI, l, l - r);
    print_message("cantilever l = %.2f m, D = %.2f m: tip deflection %.5e m, Euler-Bernoulli %.5e m (%+.2f %%)\n", l, D, tip,
                  w_tip, 100.0 * (tip / w_tip - 1.0));
    tu_assert_close(tip, w_tip, 0.05, 0.0);
    double *sxx = calloc((size_t)s.g.n, sizeof(double)), *syy = calloc((size_t)s.g.n, sizeof(double)),
           *sxy = calloc((size_t)s.g.n, sizeof(double));
    assert_non_null(sxx);
    love_stress(&s, sxx, syy, sxy);
    double worst = 0.0;
    for (int ix = 0; ix < nx; ix++) {
        const double x = 2.0 * r * ix;
        if (x < 0.5 * D || x > 0.5 * l) continue;
        /* the top row's grains sit r below the surface: a grain's Love stress
         * is its cell's mean, so the surface value is extrapolated from the
         * two top rows (linear through the depth) */
        const double top = sxx[lt->grain[(ny - 1) * nx + ix]], below = sxx[lt->grain[(ny - 2) * nx + ix]];
        const double surface = top + 0.5 * (top - below), beam = cantilever_surface_stress(q, D, l, x);
        worst = fmax(worst, fabs(surface / beam - 1.0));
    }
    print_message("  surface stress over x = D/2 .. l/2: largest deviation from 3 q (l - x)^2 / D^2 %.2f %%\n", 100.0 * worst);
    assert_true(worst < 0.05);
    free(sxx);
    free(syy);
    free(sxy);
    sim_free(&s);
}

/* ---- the sawn PST on its foundation ----------------------------------------------- */

static void test_sawn_pst_on_foundation(void **state)
{
    (void)state;
    Params p;
    params_defaults(&p);
    /* the foundation's stiffness as the virtual laboratory measures it */
    EnvelopePoint e;
    assert_int_equal(lab_wl_test(&p, 0.0, 6, &e, NULL), 0);
    const double k = e.stiffness_pa_per_m;
    static Sim s;
    char err[2048] = "";
    memset(&s, 0, sizeof s);
    s.threads = 1;
    s.p = p;
    s.p.weak_layer_compressive_strength = INFINITY;
    s.p.slab_tensile_strength = INFINITY;
    s.p.saw_mode = SAW_CUT;
    s.p.saw_stop_x = 0.3;
    s.p.run_damping = 0.7; /* relax to the static state */
    s.p.output_plots = 0;
    assert_int_equal(params_check(&s.p, err, sizeof err), 0);
    TimestepReport tr;
    if (run_prepare(&s, &tr, err, sizeof err)) fail_msg("%s", err);
    run_settle(&s);
    /* the layer's stiffness as a run measures it, from the slab's sinking in
     * settling: the secant under the slab's load, against the lab's slope
     * between 10 and 50 % of the peak */
    const double k_run = insitu_foundation_stiffness(&s);
    print_message("foundation stiffness: lab %.4g Pa/m, settled run %.4g Pa/m (%+.1f %%)\n", k, k_run,
                  100.0 * (k_run / k - 1.0));
    assert_true(fabs(k_run / k - 1.0) < 0.05);
    /* the saw reaches its stop at 0.25 s; 0.2 s more of damped relaxation
     * (five periods of the slab on the layer: the profile moves < 1 % after) */
    const long n = (long)ceil(0.45 / s.dt);
    for (long j = 0; j < n; j++) step_once(&s);
    const SlabLattice *lt = &s.lattice;
    const double D = s.slab_thickness, q = p.slab_density * G * D, EI = slab_rigidity(p.slab_youngs_modulus, D);
    const double a = s.saw.x_tip;
    double w_max = 0.0, diff_max = 0.0;
    for (int ix = 0; ix < lt->nx; ix++) {
        const int g = lt->grain[(lt->ny - 1) * lt->nx + ix];
        const double x = s.g.x_ref[g];
        /* displacements are measured from the settled state, already q / k down */
        const double dem = s.g.y_ref[g] - s.g.y[g], theory = winkler_sawn_deflection(q, EI, k, a, x) - q / k;
        w_max = fmax(w_max, fabs(theory));
        diff_max = fmax(diff_max, fabs(dem - theory));
    }
    print_message("sawn PST, a = %.3f m, k = %.4g Pa/m (1/lambda = %.3f m): largest added deflection %.4e m, largest "
                  "difference from the beam on the foundation %.4e m (%.1f %%)\n",
                  a, k, winkler_length(EI, k), w_max, diff_max, 100.0 * diff_max / w_max);
    assert_true(diff_max < 0.15 * w_max);
    sim_free(&s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_formulas),
        cmocka_unit_test(test_touchdown),
        cmocka_unit_test(test_cantilever),
        cmocka_unit_test(test_sawn_pst_on_foundation),
    };
    return cmocka_run_group_tests_name("closedform", tests, tu_setup_one_thread, NULL);
}
