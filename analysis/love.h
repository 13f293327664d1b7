/* love.h -- Love-homogenised stress of each grain and maps of sigma_xx (paper Fig. 14).
 *
 *   sigma_ij(q) = (1/V_q) sum_c f_i^c l_j^c
 * over the bonds and contacts of grain q: f^c the force the pair exerts on q
 * (N), l^c the branch vector from q's centre to the contact point (m).  V_q
 * is the grain's share of the packing volume: pi r_q^2 d / (1 - n_layer) with
 * n_layer the porosity of its layer (for the slab's square packing this is
 * the lattice cell (2r)^2 d).  Tension positive.
 */
#ifndef SNOWDEM_LOVE_H
#define SNOWDEM_LOVE_H

#include "core/sim.h"

/* Per-grain stress (Pa) of the mobile grains [0, n_mobile); arrays sized n.
 * May be called by every thread of a parallel region (orphaned omp for). */
void love_stress(const Sim *s, double *sxx, double *syy, double *sxy);

/* sigma_xx (Pa) at the slab's top surface above lattice column ix:
 * extrapolated linearly through the two top rows (love.c says why). */
double love_surface_sxx(const SlabLattice *lt, const double *sxx, int ix);
/* Maximum surface sigma_xx (love_surface_sxx) over the lattice columns with
 * x >= x_from; returns the value (Pa) and its x (m). */
double love_surface_max(const Sim *s, const double *sxx, double x_from, double *x_at);

/* sigma_xx of the slab on a regular grid (nx_grid x ny_grid points spanning
 * the slab's reference lattice), linearly interpolated between grains on
 * their lattice (GSL interp2d, bilinear); written as CSV x_m,y_m,sxx_pa to
 * DIR/NAME atomically. */
void love_write_map(const Sim *s, const double *sxx, double dx_grid, const char *dir, const char *name);

#endif
