/* drive.h -- a PST scene on the engine, without outputs: built and its time
 * step bounded, settled under gravity, then stepped with the in-situ
 * analyses sampled.  What `pst run` (run.c), `pst critical-length`
 * (critical.c) and the tests that run a scene in-process share; the outputs
 * of a run are run.h's.
 *
 * Settling: the scene is built unstressed, gravity is switched on and the
 * packing relaxes with local damping (run.settle_damping) for run.settle_time;
 * velocities are then zeroed, the rest positions recorded (displacements are
 * measured from them, as the field uses the marker positions before
 * movement), and the clock starts at t = 0 with the saw approaching.
 */
#ifndef SNOWDEM_DRIVE_H
#define SNOWDEM_DRIVE_H

#include <stddef.h>

#include "analysis/insitu.h"
#include "core/sim.h"
#include "integrate/timestep.h"

/* Build the scene and compute the time step; returns 0 or writes a message
 * to err and returns nonzero (bad input: nothing is written). */
int run_prepare(Sim *s, TimestepReport *tr, char *err, size_t errlen);
/* Most threads the run loop will use: all, but 1 for tiny scenes; the loop
 * runs 1 or this many, whichever is faster as it goes (engine/schedule.h). */
int run_team_size(const Sim *s);
/* Settle the scene under gravity (t goes from -settle_time to 0). */
void run_settle(Sim *s);

/* Hooks of run_until.  sample_now and due are read-only and evaluated by
 * every thread before a step ends, on shared state, so that all decide
 * alike: s->t and s->step are the step's start, the step ends at s->t +
 * s->dt.  sample_now asks for an analysis sample of the step's end state
 * (besides every analysis.interval steps); due says whether after_step has
 * anything to do after it (NULL: after every step).  after_step runs in one
 * thread after the steps it is due for, after every step that breaks a bond,
 * after every analysis sample and after the last step; returns 1 to stop. */
typedef struct {
    int (*sample_now)(const Sim *s, void *ctx);
    int (*after_step)(Sim *s, void *ctx);
    void *ctx;
    int (*due)(const Sim *s, void *ctx);
} RunHooks;

/* Step from the current time to t_end (engine/step.h's step_run), sampling
 * the analyses (may be NULL) at their interval. */
void run_until(Sim *s, double t_end, Insitu *ana, const RunHooks *h);

/* Set by SIGINT/SIGTERM: the run stops at the next step and commits its outputs. */
extern volatile int run_interrupted;

#endif
