/* step.h -- the time step assembled from the effects a scene names.
 *
 * step_assemble() picks, once before the run, the specialised stage
 * functions the scene needs (contacts with or without friction and damping,
 * bonds with or without failure checks, the saw as blade or cut, gravity,
 * local damping while settling).  A stage that is not named is not in the
 * list: it costs nothing (no per-step `if`).  Order of one step:
 *   kick+drift | neighbours | saw cut | contacts | bonds | gather | blade | kick | breaks
 */
#ifndef SNOWDEM_STEP_H
#define SNOWDEM_STEP_H

#include "sim.h"

/* settling = 1: no saw, local damping on.  Rigs may append stages of their own. */
void step_assemble(Sim *s, int settling);
void step_add(Sim *s, const char *name, StageFn fn, int timer);
void step_prepend(Sim *s, const char *name, StageFn fn, int timer);
/* Evaluate forces at the current state without moving (fills fx, fy, tq). */
void step_prime(Sim *s);
void step_once(Sim *s);
/* Comma-separated names of the assembled stages (for the run record). */
void step_describe(const Sim *s, char *buf, size_t len);

#endif
