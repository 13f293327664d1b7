/* integrate.h -- gathering pair forces onto grains and the explicit time integration.
 *
 * Velocity Verlet (kick-drift-kick) for translation and rotation:
 *   v += a dt/2;  x += v dt;  [forces at x_{n+1}, with half-step velocities];  v += a dt/2
 * Fixed grains are never integrated.  Gravity enters as a body acceleration.
 * During settling a local non-viscous damping (Cundall; PFC's "local damping")
 * reduces each force component by alpha |F| sign(v), so the packing comes to
 * rest under gravity without touching the contact law.
 *
 * One pass over the grains does any run of these in order, grain by grain
 * (integrate_pass): gather the pair forces, add the blade, gravity and local
 * damping, the second half kick of a step, the first half kick of the next,
 * the drift and the displacement since the last neighbour rebuild.  Between
 * two steps whose end nobody looks at, the step loop (src/engine/step.c) does all
 * of it in one pass: v += a dt/2 twice in a row, with the same a, is exactly
 * the two separate kicks of velocity Verlet, so the bits do not change; only
 * the grain arrays are read once instead of twice.
 */
#ifndef SNOWDEM_INTEGRATE_H
#define SNOWDEM_INTEGRATE_H

#include "core/sim.h"

/* What one pass does to each grain of the thread's share, in this order. */
enum {
    PASS_GATHER = 1,  /* f = bond and contact pair forces + blade, + m g, local damping; kept in fx, fy, tq */
    PASS_KICK2 = 2,   /* v += f/m dt/2: the end of the step */
    PASS_KICK1 = 4,   /* v += f/m dt/2: the start of the next */
    PASS_DRIFT = 8,   /* x += v dt */
    PASS_MEASURE = 16 /* largest |x - x_build|^2 into the thread's CELL_MAX_MOVE2 (team.h) */
};
/* Run by every thread of the team on its static share of the mobile grains
 * (no barrier at the end); the plan (s->plan) says which forces act. */
void integrate_pass(Sim *s, unsigned what);

/* Stage: sum bond and contact pair forces per grain in a fixed order (no
 * gravity, no kick: for tests of the pair kernels). */
void gather_forces(Sim *s);
void gather_forces_bonds_only(Sim *s);

double kinetic_energy(const Sim *s);
/* Gravitational potential energy relative to y = 0 along the rotated gravity (J). */
double gravity_potential(const Sim *s);

#endif
