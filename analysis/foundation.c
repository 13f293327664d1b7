/* foundation.c -- see foundation.h for the formulas and their conventions. */
#include "analysis/foundation.h"

#include <math.h>

double slab_rigidity(double E, double D) { return E * D * D * D / 12.0; }

double cantilever_deflection(double q, double EI, double l, double x)
{
    return q * x * x * (6.0 * l * l - 4.0 * l * x + x * x) / (24.0 * EI);
}

double cantilever_surface_stress(double q, double D, double l, double x)
{
    const double arm = l - x;
    return 3.0 * q * arm * arm / (D * D);
}

double winkler_length(double EI, double k) { return pow(4.0 * EI / k, 0.25); }

double winkler_sawn_deflection(double q, double EI, double k, double a, double x)
{
    const double lam = 1.0 / winkler_length(EI, k);
    /* the overhang's moment q a^2/2 and shear q a at x = a fix the decaying part */
    const double B = -q * a * a / (4.0 * EI * lam * lam);
    const double A = q * a / (2.0 * EI * lam * lam * lam) - B;
    if (x >= a) {
        const double s = lam * (x - a);
        return q / k + exp(-s) * (A * cos(s) + B * sin(s));
    }
    /* the free overhang: w'' and w''' vanish at x = 0 */
    const double slope_a = lam * (B - A);
    const double C1 = slope_a - q * a * a * a / (6.0 * EI);
    const double C0 = q / k + A - q * a * a * a * a / (24.0 * EI) - C1 * a;
    return q * x * x * x * x / (24.0 * EI) + C1 * x + C0;
}

double winkler_tip_stress(double q, double EI, double k, double a)
{
    const double la = a / winkler_length(EI, k);
    return q * (1.0 + la) * (1.0 + la);
}

double winkler_critical_cut(double q, double EI, double k, double sigma_c)
{
    if (!(q < sigma_c)) return 0.0;
    return (sqrt(sigma_c / q) - 1.0) * winkler_length(EI, k);
}
