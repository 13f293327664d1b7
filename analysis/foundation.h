/* foundation.h -- closed forms for a slab as an Euler-Bernoulli beam: the
 * cantilever under its own weight, and the sawn PST on an elastic (Winkler)
 * foundation (docs/MODEL.md section 15).  Per unit width
 * (depth) of the slab; SI units.  w is the deflection toward the substratum.
 *
 *   cantilever, clamped at x = 0, free at l, load q:
 *     w(x) = q x^2 (6 l^2 - 4 l x + x^2) / (24 EI),  w(l) = q l^4 / (8 EI)
 *     surface stress sigma_xx(x) = 6 M / D^2 = 3 q (l - x)^2 / D^2
 *   sawn PST: free end at x = 0, no support over the cut [0, a), a Winkler
 *   foundation of stiffness k (Pa/m) beyond; lambda = (k / (4 EI))^(1/4):
 *     x >= a:  w = q/k + e^(-lambda s) (A cos lambda s + B sin lambda s), s = x - a
 *              B = -q a^2 / (4 EI lambda^2),  A = q a / (2 EI lambda^3) - B
 *     x <  a:  w = q x^4 / (24 EI) + C1 x + C0 (continuous w, w' at a)
 *   and the foundation stress at the saw's tip k w(a) = q (1 + lambda a)^2.
 */
#ifndef SNOWDEM_FOUNDATION_H
#define SNOWDEM_FOUNDATION_H

#include "core/snow.h" /* slab_rigidity, winkler_length, winkler_tip_stress */


double cantilever_deflection(double q, double EI, double l, double x);
double cantilever_surface_stress(double q, double D, double l, double x);

/* Deflection (m) at x of the sawn slab on the foundation (cut length a). */
double winkler_sawn_deflection(double q, double EI, double k, double a, double x);
/* Drop (m) of the free end below the uncut rest deflection q/k, as the
 * markers measure it: A (1 + lambda a) - lambda B a + q a^4 / (8 EI). */
double winkler_sawn_drop(double q, double EI, double k, double a);
/* Largest hogging moment (N m per m, tension at the top) of the sawn slab:
 * in the supported part at lambda (x - a) = atan(1 / (1 + lambda a)), slightly
 * beyond the cut's end; it exceeds the clamped root's q a^2 / 2. */
double winkler_max_moment(double q, double EI, double k, double a);
/* The cut a (m) at which the free end has dropped by hc (the slab touches
 * the collapsed layer: Eq. 8's l_0 on a compliant foundation; GSL Brent);
 * 0 and *a, or 1 (*a = NAN) for non-positive inputs. */
int winkler_touchdown(double q, double EI, double k, double hc, double *a);
/* Cut length (m) at which the tip stress reaches sigma_c (stress criterion);
 * 0 when the uncut layer is already overloaded (q >= sigma_c). */
double winkler_critical_cut(double q, double EI, double k, double sigma_c);

#endif
