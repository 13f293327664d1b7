/* saw.h -- the saw: a rigid blade pushing grains, or an idealised cut.
 *
 * The kerf is the band y in [y_c - h/2, y_c + h/2], y_c = saw.height_fraction * D_wl.
 * Its tip moves as x_tip(t) = start_x + v t for t >= 0, until saw.stop_x.
 *  - blade: a rigid rectangle [x_tip - blade_length, x_tip] x kerf acting on
 *    weak-layer grains through the contact law (src/contact/contact.h); the
 *    force the grains exert on it is recorded.  Slab grains are not sawn: once
 *    the WL has collapsed the slab bottom sinks to the kerf height, and a
 *    blade that kept ploughing through it would fracture the slab from below,
 *    which a field saw (drawn along the WL, its teeth never in the slab) does not.
 *  - cut:   every weak-layer bond whose rest segment crosses the kerf is
 *    removed (BREAK_SAW) when the tip passes its crossing point; no forces.
 */
#ifndef SNOWDEM_SAW_H
#define SNOWDEM_SAW_H

#include "core/sim.h"

void saw_init(Sim *s);
/* The observer stops sawing and withdraws the saw (saw.stop_at_onset): the
 * tip stays where it is, a blade no longer touches any grain (its contact
 * springs' energy counts as dissipated), a cut removes no more bonds. */
void saw_withdraw(Sim *s);
void saw_free(Saw *w);
/* Serial parts of the step (one thread, src/engine/step.c): the blade's
 * contacts of this step, left in bfx/bfy/btq/bhit for the gather; the cut up
 * to the tip's position at t + dt (bonds it passes break); whether the cut
 * reaches a bond in the step that starts at t. */
void saw_blade(Sim *s);
void saw_cut(Sim *s);
int saw_cut_due(const Sim *s, double t);
/* Tip position at time t (s), m. */
double saw_tip(const Sim *s, double t);

#endif
