/* test_beam.c -- unit tests of analysis/beam.c (paper Eqs. 7, 8; docs/MODEL.md section 13).
 *
 * Covers: sigma_xx^th on flat ground and on a slope against numbers worked
 * out by hand, the touchdown length l_0 of case #1 at rho = 250, the Brent
 * root of sigma_xx^th(l) = sigma_t against the closed forms (flat: l* =
 * sqrt(sigma_t D / (3 rho g)); sloped: the positive root of the quadratic),
 * the edge cases (no root within l_max, sigma_t = 0 and infinite, infinite
 * l_max, root exactly at l_max) and invalid input, and the elastic wave speeds
 * quoted in README.  g = 9.81 m/s^2 (G_ACCEL of core/snow.h).
 */
#include "testutil.h"

#include "analysis/beam.h"

#include <math.h>

#define DEG (M_PI / 180.0)

/* rho = 250, D = 0.2, psi = 0, l = 0.5: only the bending term,
 * 3 * 250 * 9.81 * 0.5^2 / 0.2 = 7357.5 * 0.25 / 0.2 = 9196.875 Pa. */
static void test_sigma_flat(void **state)
{
    (void)state;
    tu_assert_close(beam_sigma_xx(250.0, 0.2, 0.0, 0.5), 9196.875, 1e-12, 0.0);
    assert_true(beam_sigma_xx(250.0, 0.2, 0.0, 0.0) == 0.0);
    /* l^2 scaling: twice the length, four times the stress. */
    tu_assert_close(beam_sigma_xx(250.0, 0.2, 0.0, 1.0), 4.0 * 9196.875, 1e-12, 0.0);
}

/* rho = 200, D = 0.5, psi = 30 deg, l = 1:
 *   slope term   200 * 9.81 * 1 * sin 30 = 981 Pa,
 *   bending term 3 * 200 * 9.81 * cos 30 * 1 / 0.5 = 11772 * sqrt(3)/2 = 5886 sqrt(3)
 *                = 10194.851053350... Pa,
 *   sum 11175.851053350... Pa. */
static void test_sigma_slope(void **state)
{
    (void)state;
    double s = beam_sigma_xx(200.0, 0.5, 30.0 * DEG, 1.0);
    tu_assert_close(s, 981.0 + 5886.0 * sqrt(3.0), 1e-12, 0.0);
    tu_assert_close(s, 11175.85105335041, 1e-12, 0.0);
    /* Downslope (psi < 0) the weight term changes sign. */
    tu_assert_close(beam_sigma_xx(200.0, 0.5, -30.0 * DEG, 1.0), 5886.0 * sqrt(3.0) - 981.0, 1e-12, 0.0);
}

/* Case #1 at rho = 250: E = 7.8 MPa, D = 0.2, h_c = 0.018, psi = 0:
 *   2 E D^2 h_c = 2 * 7.8e6 * 0.04 * 0.018 = 11232,
 *   3 rho g     = 3 * 250 * 9.81          = 7357.5,
 *   ratio 11232 / 7357.5 = 1.526605504587156 m^4,
 *   l_0 = 1.526605504587156^(1/4) = sqrt(1.2355587...) = 1.1115569181682596 m. */
static void test_touchdown_length(void **state)
{
    (void)state;
    double l0 = beam_touchdown_length(7.8e6, 0.2, 0.018, 250.0, 0.0);
    tu_assert_close(l0, 1.1115569181682596, 1e-12, 0.0);
    tu_assert_close(l0 * l0 * l0 * l0, 11232.0 / 7357.5, 1e-12, 0.0);
    /* On a slope only cos psi enters: psi = 60 deg doubles l_0^4. */
    double l60 = beam_touchdown_length(7.8e6, 0.2, 0.018, 250.0, 60.0 * DEG);
    tu_assert_close(l60, l0 * pow(2.0, 0.25), 1e-12, 0.0);
    assert_true(beam_touchdown_length(7.8e6, 0.2, 0.0, 250.0, 0.0) == 0.0);
}

/* psi = 0: sigma_xx^th(l) = 3 rho g l^2 / D = sigma_t, so l* = sqrt(sigma_t D / (3 rho g)).
 * E.g. sigma_t = 1e4, rho = 250, D = 0.2: sqrt(2000 / 7357.5) = sqrt(0.271831...) = 0.52137... m. */
static void test_root_flat(void **state)
{
    (void)state;
    const double sig[] = {100.0, 1e3, 2e3, 1e4, 4e4};
    for (size_t k = 0; k < sizeof sig / sizeof sig[0]; k++) {
        double l = -1.0;
        assert_int_equal(beam_propagation_distance(250.0, 0.2, 0.0, sig[k], 10.0, &l), 0);
        tu_assert_close(l, sqrt(sig[k] * 0.2 / (3.0 * 250.0 * 9.81)), 1e-10, 0.0);
        tu_assert_close(beam_sigma_xx(250.0, 0.2, 0.0, l), sig[k], 1e-10, 0.0);
    }
}

/* sigma_xx^th(l) = a l + c l^2 with a = rho g sin psi, c = 3 rho g cos psi / D;
 * positive root of c l^2 + a l - sigma_t = 0, l = 2 sigma_t / (a + sqrt(a^2 + 4 c sigma_t))
 * (the cancellation-free form of (-a + sqrt(a^2 + 4 c sigma_t)) / (2c)).
 * rho = 250, D = 0.2, psi = 30 deg: a = 1226.25 Pa/m, c = 36787.5 cos 30 = 31858.8... Pa/m^2. */
static double quadratic_root(double rho, double D, double psi, double sigma_t)
{
    double a = rho * 9.81 * sin(psi), c = 3.0 * rho * 9.81 * cos(psi) / D;
    return 2.0 * sigma_t / (a + sqrt(a * a + 4.0 * c * sigma_t));
}

static void test_root_slope(void **state)
{
    (void)state;
    const double sig[] = {1e3, 4e3, 1e4};
    const double psi[] = {30.0 * DEG, -30.0 * DEG, 45.0 * DEG};
    for (size_t k = 0; k < sizeof sig / sizeof sig[0]; k++)
        for (size_t j = 0; j < sizeof psi / sizeof psi[0]; j++) {
            double l = -1.0;
            assert_int_equal(beam_propagation_distance(250.0, 0.2, psi[j], sig[k], 10.0, &l), 0);
            tu_assert_close(l, quadratic_root(250.0, 0.2, psi[j], sig[k]), 1e-10, 0.0);
        }
    /* At l ~ 0.5 m, psi = 30 deg lowers the bending term (x cos 30 = 0.866) by more
     * than the weight term adds (1226 l vs 0.134 * 36787.5 l^2), so l* grows with
     * the slope, as the paper's l* does (Sect. 3.2.2). */
    double l30, l0;
    assert_int_equal(beam_propagation_distance(250.0, 0.2, 30.0 * DEG, 1e4, 10.0, &l30), 0);
    assert_int_equal(beam_propagation_distance(250.0, 0.2, 0.0, 1e4, 10.0, &l0), 0);
    assert_true(l30 > l0);
}

/* sigma_xx^th(0.5) = 9196.875 Pa (see test_sigma_flat): with l_max = 0.5 a
 * strength of 1e4 Pa is never reached, 9196.875 Pa is reached exactly at l_max. */
static void test_root_edges(void **state)
{
    (void)state;
    double l = 0.0;
    assert_int_equal(beam_propagation_distance(250.0, 0.2, 0.0, 1e4, 0.5, &l), 1);
    assert_true(isinf(l) && l > 0.0);
    l = 0.0;
    assert_int_equal(beam_propagation_distance(250.0, 0.2, 0.0, INFINITY, 10.0, &l), 1);
    assert_true(isinf(l) && l > 0.0);
    l = 0.0;
    assert_int_equal(beam_propagation_distance(250.0, 0.2, 0.0, INFINITY, INFINITY, &l), 1);
    assert_true(isinf(l) && l > 0.0);
    l = -1.0;
    assert_int_equal(beam_propagation_distance(250.0, 0.2, 0.0, 0.0, 10.0, &l), 0);
    assert_true(l == 0.0);
    assert_int_equal(beam_propagation_distance(250.0, 0.2, 0.0, 9196.875, 0.5, &l), 0);
    tu_assert_close(l, 0.5, 1e-12, 0.0);
    assert_int_equal(beam_propagation_distance(250.0, 0.2, 0.0, 1e4, 0.0, &l), 1);
    assert_true(isinf(l));
}

/* An infinite (or huge) l_max gives the same root as a finite bracket. */
static void test_root_unbounded(void **state)
{
    (void)state;
    double lf, li, lh;
    assert_int_equal(beam_propagation_distance(250.0, 0.2, -30.0 * DEG, 1e4, 10.0, &lf), 0);
    assert_int_equal(beam_propagation_distance(250.0, 0.2, -30.0 * DEG, 1e4, INFINITY, &li), 0);
    assert_int_equal(beam_propagation_distance(250.0, 0.2, -30.0 * DEG, 1e4, 1e300, &lh), 0);
    tu_assert_close(li, lf, 1e-10, 0.0);
    tu_assert_close(lh, lf, 1e-10, 0.0);
    tu_assert_close(li, quadratic_root(250.0, 0.2, -30.0 * DEG, 1e4), 1e-10, 0.0);
}

/* Invalid input: NAN from the functions, -1 and *l = NAN from the root. */
static void test_invalid(void **state)
{
    (void)state;
    assert_true(isnan(beam_sigma_xx(250.0, 0.0, 0.0, 0.5)));
    assert_true(isnan(beam_sigma_xx(0.0, 0.2, 0.0, 0.5)));
    assert_true(isnan(beam_sigma_xx(250.0, 0.2, M_PI, 0.5)));
    assert_true(isnan(beam_sigma_xx(250.0, 0.2, 0.0, -0.5)));
    assert_true(isnan(beam_sigma_xx(NAN, 0.2, 0.0, 0.5)));
    assert_true(isnan(beam_touchdown_length(7.8e6, -0.2, 0.018, 250.0, 0.0)));
    assert_true(isnan(beam_touchdown_length(-1.0, 0.2, 0.018, 250.0, 0.0)));
    assert_true(isnan(beam_touchdown_length(7.8e6, 0.2, -0.018, 250.0, 0.0)));
    assert_true(isnan(beam_touchdown_length(7.8e6, 0.2, 0.018, 250.0, 100.0 * DEG)));
    assert_true(isnan(elastic_wave_speed(1e6, 0.0)));
    assert_true(isnan(elastic_wave_speed(-1e6, 100.0)));
    double l = 0.0;
    assert_int_equal(beam_propagation_distance(250.0, 0.2, 0.0, -1.0, 10.0, &l), -1);
    assert_true(isnan(l));
    l = 0.0;
    assert_int_equal(beam_propagation_distance(250.0, 0.0, 0.0, 1e4, 10.0, &l), -1);
    assert_true(isnan(l));
    l = 0.0;
    assert_int_equal(beam_propagation_distance(250.0, 0.2, 0.0, 1e4, NAN, &l), -1);
    assert_true(isnan(l));
    assert_int_equal(beam_propagation_distance(250.0, 0.2, 0.0, 1e4, 10.0, NULL), -1);
}

/* c^e = sqrt(E / rho): sqrt(0.83e6 / 100) = sqrt(8300) = 91.104... m/s (about 90),
 * sqrt(16e6 / 300) = sqrt(53333.3) = 230.940... m/s (about 230). */
static void test_wave_speed(void **state)
{
    (void)state;
    double c1 = elastic_wave_speed(0.83e6, 100.0), c2 = elastic_wave_speed(16e6, 300.0);
    tu_assert_close(c1, 91.10433579144299, 1e-12, 0.0);
    tu_assert_close(c2, 230.9401076758503, 1e-12, 0.0);
    tu_assert_close(c1, 91.0, 0.0, 0.5);
    tu_assert_close(c2, 231.0, 0.0, 0.5);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sigma_flat),     cmocka_unit_test(test_sigma_slope),
        cmocka_unit_test(test_touchdown_length), cmocka_unit_test(test_root_flat),
        cmocka_unit_test(test_root_slope),     cmocka_unit_test(test_root_edges),
        cmocka_unit_test(test_root_unbounded), cmocka_unit_test(test_invalid),
        cmocka_unit_test(test_wave_speed),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
