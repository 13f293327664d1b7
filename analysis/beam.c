/* beam.c -- see beam.h.  Static beam theory beside the simulation (Gaume et
 * al. 2015, Sect. 3.4, after Timoshenko and Goodier 1970).  Pure functions of
 * their arguments: no simulation state is read or written.
 *
 * Owns:
 *   beam_sigma_xx           Eq. 7, sigma_xx^th(l) = rho g l sin psi + 3 rho g cos psi l^2 / D,
 *                           the maximum tensile stress of a slab (thickness D,
 *                           density rho) cantilevered over a crack of length l
 *                           on a slope psi;
 *   beam_touchdown_length   Eq. 8, l_0 = (2 E D^2 h_c / (3 rho g cos psi))^(1/4),
 *                           the crack length at which the bent slab touches the
 *                           WL collapsed by h_c;
 *   beam_propagation_distance  the l* with sigma_xx^th(l*) = sigma_t, found by
 *                           GSL's Brent solver (gsl_root_fsolver_brent) to a
 *                           relative tolerance of 1e-12 on the bracket, at most
 *                           200 iterations;
 *   elastic_wave_speed      c^e = sqrt(E / rho);
 *   beam_compliant_sigma_xx the same slab on the layer as it is, a Winkler
 *                           foundation of stiffness k instead of Eq. 7's clamp
 *                           (foundation.h): the cut at which its free end has
 *                           dropped by h_c, and the largest surface stress then,
 *                           6 M_max / D^2 + rho g l sin psi.
 * g is G_ACCEL = 9.81 m/s^2 from core/snow.h.  Validity: a thin elastic cantilever
 * under its own weight, static, small deflection; |psi| < 90 degrees.
 *
 * Inputs and their checks (any failed check gives NAN; NaN arguments fail):
 *   rho > 0, D > 0, cos psi > 0 for every beam function;
 *   l >= 0 for beam_sigma_xx (l = INFINITY gives INFINITY);
 *   E >= 0 and h_c >= 0 for beam_touchdown_length;
 *   E >= 0 and rho > 0 for elastic_wave_speed.
 *
 * beam_propagation_distance, beyond the contract in beam.h:
 *   - invalid input (the checks above, sigma_t < 0, l_max < 0, a NaN, or l
 *     NULL) returns -1 and sets *l = NAN (when l is not NULL);
 *   - sigma_t = 0 returns 0 with *l = 0 (the root at the free end);
 *   - sigma_t = INFINITY returns 1 with *l = INFINITY (the slab never breaks);
 *   - sigma_xx^th(l_max) < sigma_t returns 1 with *l = INFINITY; l_max may be
 *     INFINITY (sigma_xx^th grows like l^2, so a root then always exists);
 *   - otherwise the root on [0, l_max] is returned with status 0.  On a slope
 *     psi > 0 sigma_xx^th rises monotonically; for psi < 0 it first dips below
 *     zero, and the single positive root is still the one found (f(0) < 0).
 *     The bracket's upper end is min(l_max, b) where b doubles from
 *     sqrt(sigma_t D / (3 rho g cos psi)) until sigma_xx^th(b) >= sigma_t, so
 *     it stays finite and tight even for huge or infinite l_max;
 *   - should the solver not converge in 200 iterations (or a function value
 *     not be finite), it returns -1 with *l = NAN rather than a rough value.
 */
#include "analysis/beam.h"

#include <math.h>
#include <stddef.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_roots.h>

#include "analysis/foundation.h"
#include "core/snow.h" /* G_ACCEL, snow_slab_load */

#define BEAM_REL_TOL 1e-12
#define BEAM_MAX_ITER 200
#define BEAM_MAX_DOUBLINGS 2100 /* more than the binary exponent range of a double */

/* The checks shared by every beam function: rho > 0, D > 0, cos psi > 0. */
static int beam_valid(double rho, double D, double psi_rad)
{
    return rho > 0.0 && D > 0.0 && cos(psi_rad) > 0.0;
}

double beam_sigma_xx(double rho, double D, double psi_rad, double l)
{
    if (!beam_valid(rho, D, psi_rad) || !(l >= 0.0)) return NAN;
    if (isinf(l)) return INFINITY; /* the l^2 term dominates any slope */
    return rho * G_ACCEL * l * sin(psi_rad) + 3.0 * rho * G_ACCEL * cos(psi_rad) * l * l / D;
}

double beam_touchdown_length(double E, double D, double hc, double rho, double psi_rad)
{
    if (!beam_valid(rho, D, psi_rad) || !(E >= 0.0) || !(hc >= 0.0)) return NAN;
    return pow(2.0 * E * D * D * hc / (3.0 * rho * G_ACCEL * cos(psi_rad)), 0.25);
}

double elastic_wave_speed(double E, double rho)
{
    if (!(E >= 0.0) || !(rho > 0.0)) return NAN;
    return sqrt(E / rho);
}

/* ---- the root of Eq. 7 = sigma_t ------------------------------------------------ */

typedef struct {
    double rho, D, psi, sigma_t;
} BeamRoot;

/* f(l) = sigma_xx^th(l) - sigma_t, in the form GSL calls. */
static double beam_excess(double l, void *params)
{
    const BeamRoot *br = params;
    return beam_sigma_xx(br->rho, br->D, br->psi, l) - br->sigma_t;
}

/* Upper end of the bracket: min(l_max, b), b from the flat-slope root doubled
 * until sigma_xx^th(b) >= sigma_t (needed only for psi < 0 or rounding). */
static double beam_bracket_end(BeamRoot *br, double l_max)
{
    double b = sqrt(br->sigma_t * br->D / (3.0 * br->rho * G_ACCEL * cos(br->psi)));
    if (!(b > 0.0) || isinf(b)) return l_max;
    for (int k = 0; k < BEAM_MAX_DOUBLINGS && b < l_max && beam_excess(b, br) < 0.0; k++) b *= 2.0;
    return b < l_max ? b : l_max;
}

/* Brent on [0, hi] with f(0) < 0 <= f(hi), both finite.  Returns 0 and sets
 * *root, or -1 when it does not converge within BEAM_MAX_ITER iterations. */
static int beam_brent(BeamRoot *br, double hi, double *root)
{
    gsl_function fn = {beam_excess, br};
    gsl_root_fsolver *solver = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
    if (!solver) return -1;
    int status = gsl_root_fsolver_set(solver, &fn, 0.0, hi), done = 0;
    for (int it = 0; status == GSL_SUCCESS && !done && it < BEAM_MAX_ITER; it++) {
        status = gsl_root_fsolver_iterate(solver);
        double lo = gsl_root_fsolver_x_lower(solver), up = gsl_root_fsolver_x_upper(solver);
        done = status == GSL_SUCCESS && gsl_root_test_interval(lo, up, 0.0, BEAM_REL_TOL) == GSL_SUCCESS;
    }
    if (done) *root = gsl_root_fsolver_root(solver);
    gsl_root_fsolver_free(solver);
    return done ? 0 : -1;
}

static int beam_propagation_valid(double rho, double D, double psi_rad, double sigma_t, double l_max)
{
    return beam_valid(rho, D, psi_rad) && sigma_t >= 0.0 && l_max >= 0.0;
}

int beam_propagation_distance(double rho, double D, double psi_rad, double sigma_t, double l_max, double *l)
{
    if (!l) return -1;
    *l = NAN;
    if (!beam_propagation_valid(rho, D, psi_rad, sigma_t, l_max)) return -1;
    if (sigma_t == 0.0) { *l = 0.0; return 0; }
    if (isinf(sigma_t) || beam_sigma_xx(rho, D, psi_rad, l_max) < sigma_t) { *l = INFINITY; return 1; }
    BeamRoot br = {rho, D, psi_rad, sigma_t};
    double hi = beam_bracket_end(&br, l_max);
    double f_hi = beam_excess(hi, &br);
    if (!isfinite(hi) || !isfinite(f_hi) || f_hi < 0.0) return -1; /* no valid bracket */
    double root;
    if (beam_brent(&br, hi, &root) != 0) return -1;
    *l = root;
    return 0;
}

double beam_compliant_sigma_xx(double rho, double D, double psi_rad, double E, double k, double hc, double *l_touch)
{
    if (l_touch) *l_touch = NAN;
    if (!beam_valid(rho, D, psi_rad) || !(E > 0.0 && k > 0.0 && hc > 0.0)) return NAN;
    const double q = snow_slab_load(rho, D, psi_rad), EI = slab_rigidity(E, D);
    double a;
    if (winkler_touchdown(q, EI, k, hc, &a)) return NAN;
    if (l_touch) *l_touch = a;
    return 6.0 * winkler_max_moment(q, EI, k, a) / (D * D) + rho * G_ACCEL * a * sin(psi_rad);
}
