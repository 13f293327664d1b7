/* test_snow.c -- the constants and snow relations of src/core/snow.h against
 * the figures the paper (Eqs. 5, 6) and core/snow.h state, and against each other.
 *
 *   - E(rho) = 1.873e5 exp(0.0149 rho): 0.83 MPa at 100 kg/m^3, 7.8 MPa at
 *     250, 16 MPa at 300 (two digits, so within half a unit of the
 *     last one); sigma_t(250) = 10 kPa (the formula gives 10.07 kPa);
 *   - the slab load rho g D cos psi by hand (250 x 9.81 x 0.2 = 490.5 Pa on
 *     the flat, half of it at 60 deg), K and sigma_c each other's inverse;
 *   - the strength for a cut a: the Winkler stress criterion's critical cut
 *     (analysis/foundation.h) of that strength is a again, and K0 adds
 *     (K0 - 1) q.
 */
#include "testutil.h"

#include <math.h>

#include "analysis/foundation.h"
#include "core/snow.h"

static void test_density_relations(void **state)
{
    (void)state;
    print_message("  E(100) = %.4g Pa, E(250) = %.4g Pa, E(300) = %.4g Pa, sigma_t(250) = %.4g Pa\n",
                  snow_youngs_modulus(100.0), snow_youngs_modulus(250.0), snow_youngs_modulus(300.0),
                  snow_tensile_strength(250.0));
    tu_assert_close(snow_youngs_modulus(100.0), 0.83e6, 0.005 / 0.83, 0.0);
    tu_assert_close(snow_youngs_modulus(250.0), 7.8e6, 0.05 / 7.8, 0.0);
    tu_assert_close(snow_youngs_modulus(300.0), 16e6, 0.5 / 16.0, 0.0);
    tu_assert_close(snow_tensile_strength(250.0), 10e3, 0.5 / 10.0, 0.0);
    tu_assert_close(snow_tensile_strength(250.0), 10.07e3, 1e-3, 0.0); /* the formula's figure, three digits */
    tu_assert_close(snow_tensile_strength(917.0), 2.4e5, 1e-15, 0.0); /* ice density: the prefactor */
}

static void test_slab_load(void **state)
{
    (void)state;
    tu_assert_close(G_ACCEL, 9.81, 0.0, 0.0);
    tu_assert_close(snow_rad(180.0), M_PI, 1e-15, 0.0);
    tu_assert_close(snow_slab_load(250.0, 0.2, 0.0), 490.5, 1e-15, 0.0);
    tu_assert_close(snow_slab_load(250.0, 0.2, snow_rad(60.0)), 245.25, 1e-12, 0.0);
    const double psi = snow_rad(23.0), q = snow_slab_load(180.0, 0.5, psi);
    tu_assert_close(snow_wl_strength(1.7, 180.0, 0.5, psi), 1.7 * q, 1e-15, 0.0);
    tu_assert_close(snow_wl_load_ratio(snow_wl_strength(1.7, 180.0, 0.5, psi), 180.0, 0.5, psi), 1.7, 1e-15, 0.0);
}

static void test_strength_for_cut(void **state)
{
    (void)state;
    const double E = 7.8e6, k = 2.2e6, rho = 250.0, D = 0.2, psi = snow_rad(10.0), q = snow_slab_load(rho, D, psi);
    const double EI = slab_rigidity(E, D);
    tu_assert_close(EI, 7.8e6 * 0.008 / 12.0, 1e-15, 0.0);
    for (double a = 0.05; a < 0.6; a += 0.1) {
        const double sc = snow_wl_strength_for_cut(a, E, k, 1.0, rho, D, psi);
        tu_assert_close(sc, winkler_tip_stress(q, EI, k, a), 1e-15, 0.0);
        tu_assert_close(winkler_critical_cut(q, EI, k, sc), a, 1e-12, 0.0);
        tu_assert_close(snow_wl_strength_for_cut(a, E, k, 1.4, rho, D, psi), sc + 0.4 * q, 1e-12, 0.0);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_density_relations),
        cmocka_unit_test(test_slab_load),
        cmocka_unit_test(test_strength_for_cut),
    };
    return cmocka_run_group_tests_name("snow", tests, NULL, NULL);
}
