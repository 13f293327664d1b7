/* neigh.h -- cell-linked neighbour search and the potential-contact (Verlet) list.
 *
 * The list holds every unbonded pair with centre distance below
 * r_i + r_j + skin, sorted by i then j (i < j).  It is rebuilt only when some
 * grain has moved more than skin/2 since the last build (then no pair can
 * have come into contact unseen), or when a bond broke (its pair joins the
 * list).  Tangential contact history is carried over by pair at each rebuild
 * (sorted partner lists, merged at the rebuild).
 */
#ifndef SNOWDEM_NEIGH_H
#define SNOWDEM_NEIGH_H

#include "core/sim.h"

/* Set up the cell grid for the domain [x0,x1] x [y0,y1] (m) with margin. */
void cells_init(Cells *c, double x0, double x1, double y0, double y1, double size);
void cells_free(Cells *c);
void cells_bin(Cells *c, const Grains *g);
/* Cell index of a point, clamped into the grid. */
int cells_index(const Cells *c, double x, double y);

void contacts_free(Contacts *c);
/* Room for n_pairs pairs and the per-grain index (a restored checkpoint fills them). */
void contacts_reserve(Contacts *c, int n_pairs, int n_grains);
/* Rebuild the potential-contact list (cells binned first). */
void neigh_rebuild(Sim *s);
/* A rebuild is due: a bond broke (need_rebuild) or some grain moved more
 * than skin/2 (max_move2: the largest squared displacement since the last build). */
int neigh_rebuild_due(const Sim *s, int need_rebuild, double max_move2);
/* Measure the displacements and rebuild if due (the step loop measures
 * them in its drift pass instead, src/engine/step.c). */
void neigh_update(Sim *s);
/* Brute-force list of the same pairs, for tests: returns count, fills pairs (2 ints each). */
int neigh_brute_force(const Sim *s, int *pairs, int cap);

#endif
