/* snow.h -- the one home of the physical constants and the empirical snow
 * relations the derivations use (the paper's Eqs. 5 and 6; docs/MODEL.md
 * section 15).
 *
 * Owns: g and pi; the slab's Young's modulus and tensile strength from its
 * density (Scapozza 2004, Eq. 5; Sigrist 2006, Eq. 6); the slab's load on the
 * weak layer q = rho g D cos psi; the weak layer's strength as a multiple K
 * of that load and back (sigma_c^WL = K q); and the strength at which a
 * critical cut a is expected from the Winkler stress criterion (the slab as
 * a beam of rigidity E D^3 / 12 on a foundation of stiffness k: tip stress
 * q (1 + a / l)^2, l = (4 EI / k)^(1/4)).  Used by the scene (g), the beam
 * theory and the analyses, `pst sweep`'s derived keys, `pst advise`, `pst
 * critical-length` and the tests; a relation written anywhere else is a
 * copy to remove.  SI units; angles in radians (snow_rad converts degrees).
 */
#ifndef SNOWDEM_SNOW_H
#define SNOWDEM_SNOW_H

#define G_ACCEL 9.81 /* m/s^2 */
#ifndef M_PI         /* not part of C11 or plain POSIX */
#define M_PI 3.14159265358979323846
#endif
#ifndef M_SQRT2
#define M_SQRT2 1.41421356237309504880
#endif

/* Degrees to radians: deg pi / 180. */
double snow_rad(double deg);

/* E(rho) = 1.873e5 exp(0.0149 rho) Pa (Eq. 5): 0.83 MPa at 100 kg/m^3,
 * 7.8 MPa at 250, 16 MPa at 300. */
double snow_youngs_modulus(double rho);
/* sigma_t(rho) = 2.4e5 (rho / 917)^2.44 Pa (Eq. 6): 10 kPa at 250 kg/m^3. */
double snow_tensile_strength(double rho);

/* The slab's normal load on the weak layer, rho g D cos psi (Pa), for a slab
 * of density rho (kg/m^3) and slope-normal thickness D (m) on a slope psi. */
double snow_slab_load(double rho, double d, double psi_rad);
/* The weak layer's compressive strength at K times that load (Pa), and the
 * K of a strength sigma_c. */
double snow_wl_strength(double k, double rho, double d, double psi_rad);
double snow_wl_load_ratio(double sigma_c, double rho, double d, double psi_rad);

/* Flexural rigidity per unit width of a slab of thickness D: E D^3 / 12 (N m).
 * The square packing has no Poisson coupling (nu = 0), so no plane-strain factor. */
double slab_rigidity(double E, double D);
/* Characteristic length 1/lambda = (4 EI / k)^(1/4) of the beam on a
 * foundation of stiffness k (Pa/m), m. */
double winkler_length(double EI, double k);
/* Foundation stress (Pa) at the saw's tip after a cut a, q (1 + lambda a)^2. */
double winkler_tip_stress(double q, double EI, double k, double a);
/* The weak layer's strength (Pa) at which the stress criterion puts the
 * critical cut at a (m): q (K0 - 1) + q (1 + a / l)^2, for a slab of modulus
 * E (Pa) on a foundation of stiffness k (Pa/m), K0 the strength over the
 * load at which the uncut layer would collapse (1 on the flat). */
double snow_wl_strength_for_cut(double a, double E, double k, double k0, double rho, double d, double psi_rad);

#endif
