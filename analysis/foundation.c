/* foundation.c -- see foundation.h for the formulas and their conventions. */
#include "analysis/foundation.h"

#include <math.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_roots.h>

double cantilever_deflection(double q, double EI, double l, double x)
{
    return q * x * x * (6.0 * l * l - 4.0 * l * x + x * x) / (24.0 * EI);
}

double cantilever_surface_stress(double q, double D, double l, double x)
{
    const double arm = l - x;
    return 3.0 * q * arm * arm / (D * D);
}

/* The decaying part's constants for a cut a: the overhang's moment q a^2/2
 * and shear q a at x = a fix them. */
static void winkler_constants(double q, double EI, double lam, double a, double *A, double *B)
{
    *B = -q * a * a / (4.0 * EI * lam * lam);
    *A = q * a / (2.0 * EI * lam * lam * lam) - *B;
}

double winkler_sawn_deflection(double q, double EI, double k, double a, double x)
{
    const double lam = 1.0 / winkler_length(EI, k);
    double A, B;
    winkler_constants(q, EI, lam, a, &A, &B);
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

double winkler_critical_cut(double q, double EI, double k, double sigma_c)
{
    if (!(q < sigma_c)) return 0.0;
    return (sqrt(sigma_c / q) - 1.0) * winkler_length(EI, k);
}

double winkler_sawn_drop(double q, double EI, double k, double a)
{
    return winkler_sawn_deflection(q, EI, k, a, 0.0) - q / k;
}

double winkler_max_moment(double q, double EI, double k, double a)
{
    const double lam = 1.0 / winkler_length(EI, k);
    double A, B;
    winkler_constants(q, EI, lam, a, &A, &B);
    /* EI w'' = 2 EI lam^2 e^-th (A sin th - B cos th) for th = lam (x - a) >= 0;
     * its maximum is where tan th = 1 / (1 + lam a) */
    const double th = atan(1.0 / (1.0 + lam * a));
    return 2.0 * EI * lam * lam * exp(-th) * (A * sin(th) - B * cos(th));
}

typedef struct { double q, EI, k, hc; } DropTarget;

static double drop_residual(double a, void *ctx)
{
    const DropTarget *t = ctx;
    return winkler_sawn_drop(t->q, t->EI, t->k, a) - t->hc;
}

int winkler_touchdown(double q, double EI, double k, double hc, double *a)
{
    *a = NAN;
    if (!(q > 0.0 && EI > 0.0 && k > 0.0 && hc > 0.0)) return 1;
    /* the drop grows with a and exceeds the clamped cantilever's q a^4/(8 EI):
     * the clamped touchdown length bounds the root from above */
    const double hi = pow(8.0 * EI * hc / q, 0.25);
    DropTarget t = {q, EI, k, hc};
    gsl_function F = {drop_residual, &t};
    gsl_root_fsolver *s = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
    if (!s) return 1;
    gsl_error_handler_t *old = gsl_set_error_handler_off();
    int st = gsl_root_fsolver_set(s, &F, 0.0, hi);
    for (int it = 0; st == GSL_SUCCESS && it < 200; it++) {
        st = gsl_root_fsolver_iterate(s);
        if (st != GSL_SUCCESS) break;
        if (gsl_root_test_interval(gsl_root_fsolver_x_lower(s), gsl_root_fsolver_x_upper(s), 1e-12, 1e-12) == GSL_SUCCESS) {
            *a = gsl_root_fsolver_root(s);
            break;
        }
    }
    gsl_set_error_handler(old);
    gsl_root_fsolver_free(s);
    return isnan(*a);
}
