/* snow.c -- constants and snow relations.  See snow.h.  Each product is
 * written in one order (rho g D cos psi), so that every caller rounds alike. */
#include "core/snow.h"

#include <math.h>

double snow_rad(double deg) { return deg * M_PI / 180.0; }

double snow_youngs_modulus(double rho) { return 1.873e5 * exp(0.0149 * rho); }

double snow_tensile_strength(double rho) { return 2.4e5 * pow(rho / 917.0, 2.44); }

double snow_slab_load(double rho, double d, double psi_rad) { return rho * G_ACCEL * d * cos(psi_rad); }

double snow_wl_strength(double k, double rho, double d, double psi_rad) { return k * rho * G_ACCEL * d * cos(psi_rad); }

double snow_wl_load_ratio(double sigma_c, double rho, double d, double psi_rad)
{
    return sigma_c / snow_slab_load(rho, d, psi_rad);
}

double slab_rigidity(double E, double D) { return E * D * D * D / 12.0; }

double winkler_length(double EI, double k) { return pow(4.0 * EI / k, 0.25); }

double winkler_tip_stress(double q, double EI, double k, double a)
{
    const double la = a / winkler_length(EI, k);
    return q * (1.0 + la) * (1.0 + la);
}

double snow_wl_strength_for_cut(double a, double E, double k, double k0, double rho, double d, double psi_rad)
{
    const double q = snow_slab_load(rho, d, psi_rad);
    return (k0 - 1.0) * q + winkler_tip_stress(q, slab_rigidity(E, d), k, a);
}
