/* timestep.h -- the stable time step of the explicit scheme, translation and rotation.
 *
 * Velocity Verlet is stable for dt < 2/omega_max.  omega_max^2 is bounded by
 * Gershgorin's theorem on the mass-scaled stiffness matrix M^-1/2 K M^-1/2,
 * row by row, over every bond (normal k_n + kbar_n, shear k_s + kbar_s,
 * bending k_m, shear-rotation coupling through the lever arms) and over the
 * contacts a grain may still form (up to 6 minus its bonds, same-size
 * partners).  Viscous damping shortens the bound by
 * (sqrt(1 + xi^2) - xi), xi = lambda_C / (2 omega_max).  docs/MODEL.md
 * gives the row sums.  dt = run.dt_factor * dt_crit; factors > 1 are refused.
 */
#ifndef SNOWDEM_TIMESTEP_H
#define SNOWDEM_TIMESTEP_H

#include "core/sim.h"

typedef struct {
    double dt_crit;         /* stable bound with damping (s) */
    double dt_trans;        /* translational rows alone (s) */
    double dt_rot;          /* rotational rows alone (s) */
    double damping_factor;  /* (sqrt(1+xi^2) - xi) */
    double dt_paper;        /* sqrt(m_min / k_max), the paper's estimate (s) */
} TimestepReport;

TimestepReport timestep_bound(const Sim *s);

#endif
