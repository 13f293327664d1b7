/* rig.h -- rigid plates of the virtual laboratory (src/lab/).
 *
 * A plate is a set of fixed grains moved together at a prescribed velocity;
 * rig_move advances them from x_n to x_{n+1} at the start of the
 * force evaluation (the mobile grains drift in the same step), and
 * rig_force() sums the pair forces the sample exerts on a plate.
 */
#ifndef SNOWDEM_RIG_H
#define SNOWDEM_RIG_H

#include "core/sim.h"

/* Add a plate made of the given grains (they must be fixed); returns its index. */
int rig_add(Sim *s, const int *grains, int n, double vx, double vy);
void rig_free(Sim *s);
/* Move every plate by v dt (one thread: plates are small). */
void rig_move(Sim *s);
/* Force (N) the bonds and contacts exert on plate k, from the last step. */
void rig_force(const Sim *s, int k, double *fx, double *fy);

#endif
