/* integrate.h -- gathering pair forces onto grains and the explicit time integration.
 *
 * Velocity Verlet (kick-drift-kick) for translation and rotation:
 *   v += a dt/2;  x += v dt;  [forces at x_{n+1}, with half-step velocities];  v += a dt/2
 * Fixed grains are never integrated.  Gravity enters as a body acceleration.
 * During settling a local non-viscous damping (Cundall; PFC's "local damping")
 * reduces each force component by alpha |F| sign(v), so the packing comes to
 * rest under gravity without touching the contact law.
 */
#ifndef SNOWDEM_INTEGRATE_H
#define SNOWDEM_INTEGRATE_H

#include "sim.h"

/* Stage: sum bond and contact pair forces per grain in a fixed order. */
void gather_forces(Sim *s);
void gather_forces_bonds_only(Sim *s);
void gather_forces_contacts_only(Sim *s);
void gather_forces_none(Sim *s);
/* First half kick and drift (before the forces). */
void integrate_kick_drift(Sim *s);
/* Second half kick (after the forces), with or without gravity / local damping. */
void integrate_kick(Sim *s);
void integrate_kick_gravity(Sim *s);
void integrate_kick_gravity_damped(Sim *s);
void integrate_kick_damped(Sim *s);

double kinetic_energy(const Sim *s);
/* Gravitational potential energy relative to y = 0 along the rotated gravity (J). */
double gravity_potential(const Sim *s);

#endif
