/* critical.h -- the critical cut length a_c, the slow exact way, and the weak
 * layer's strength for a target a_c (paper case #2 and Table 3's * rows).
 *
 * A trial cut of length a: the saw stops at x = a (saw.stop_x) and the run
 * goes on until the crack has had time to cross the column.  The cut
 * "propagates" when the weak-layer front (analysis/insitu.h) gets more than
 * 3 analysis.onset_gap beyond the stopped saw, or reaches the column's end.
 * a_c is found by bisection on [0, L/2] to within `tol` (whole runs, so it is
 * the reference the in-run onset detection is compared against).
 * calibrate: bisection on log(weak_layer.compressive_strength) until the in-run
 * a_c equals the target (a_c grows with the WL strength).
 */
#ifndef SNOWDEM_CRITICAL_H
#define SNOWDEM_CRITICAL_H

#include "core/params.h"

/* One trial cut; returns 1 if the crack propagates, 0 if not.  *front: the WL
 * front at the end (m); *ac_inrun: the in-run onset estimate (NAN if none). */
int critical_trial(const Params *p, double cut, double *front, double *ac_inrun);
/* Bisection; returns a_c (m), NAN if even L/2 does not propagate; *runs counts
 * trials; *ac_inrun (may be NULL): the in-run a_c of the first (L/2) trial. */
double critical_bisect(const Params *p, double tol, int *runs, double *ac_inrun);
int critical_bisect_cmd(const Params *p, const char *scene);
/* Prints JSON with "compressive_strength_pa" on stdout; the bisection stops
 * when the bracket's relative width hi/lo - 1 is at most rel_tol (in (0, 0.5]).
 * Returns 0, or 3 when the start bracket does not contain the target. */
#define CRITICAL_DEFAULT_REL_TOL 0.01
int critical_calibrate(const Params *p, const char *scene, double target, double rel_tol);

#endif
