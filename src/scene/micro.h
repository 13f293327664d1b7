/* micro.h -- macroscopic inputs to microscopic (grain and bond) parameters.
 *
 * The 2D model is a slice of depth d = pi r (r: slab grain radius).  For the
 * square packing a chain of pitch 2r carries stress sigma on the section 2r d
 * and strains by delta/(2r), so  E = k_tot / d = (k_n + kbar_n) / (pi r)
 * (paper Eq. 4).  Bonds have the rectangular section A = 2 rb d, I = 2 d rb^3/3,
 * so a chain in uniaxial tension breaks when the bond's share of the chain
 * force, kbar_n / k_tot, reaches sigma_t^b A:
 *     sigma_t^b = sigma_t * kbar_n / k_tot,   sigma_s^b = sigma_t^b / ratio.
 * Bending stiffness k_m = kbar_n I / A = kbar_n rb^2 / 3 (PFC's kbar I with
 * kbar per unit area).  Derivation and verification: docs/MODEL.md.
 */
#ifndef SNOWDEM_MICRO_H
#define SNOWDEM_MICRO_H

#include "core/sim.h"

double micro_depth(const Params *p);                 /* m */
/* Springs (contact k_n, the WL bond) are given at the reference depth pi x
 * 0.01 m and scaled by depth / reference depth. */
double micro_spring_scale(const Params *p);
double micro_contact_stiffness(const Params *p);     /* k_n of this slice, N/m */
double micro_slab_grain_density(const Params *p);    /* kg/m^3 */
double micro_slab_bond_stiffness(const Params *p);   /* kbar_n, N/m */
double micro_wl_grain_radius(const Params *p);       /* r_wl, m */
/* The slab's fracture energy (slab.fracture_length l): its bonds soften to
 * zero at u_f times their peak stretch, u_f solving u_f k(u_f) = l / r with
 * the crack efficiency k measured in the virtual laboratory (micro.c), when
 * l >= 2 r (else u_f = 1, brittle); a crack through the lattice then takes
 * G_f = max(l, 2 r) sigma_t^2 / E (J/m^2; INFINITY for an unbreakable slab). */
double micro_slab_bond_softening(const Params *p);
double micro_slab_fracture_energy(const Params *p);
/* Bond-kind constants for the slab and the weak layer. */
BondKindParams micro_slab_bond(const Params *p);
BondKindParams micro_wl_bond(const Params *p);
BondKindParams micro_interface_bond(const Params *p);
/* Macroscopic Young's modulus implied by a slab bond stiffness (Eq. 4), Pa. */
double micro_youngs_modulus(double kn, double kbar_n, double r);
ContactLaw micro_contact_law(const Params *p);

#endif
