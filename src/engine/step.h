/* step.h -- the time step assembled from the effects a scene names, and the loop of steps.
 *
 * step_assemble() picks, once before the run, the specialised kernels the
 * scene needs (contacts with or without friction and damping, bonds with or
 * without failure checks, for the kernel path of the CPU: simd.h) and the
 * optional parts (saw as blade or cut, plates, gravity, local damping while
 * settling).  A part that is not named costs nothing per step.
 *
 * One step, run by every thread of the team (velocity Verlet, integrate.h):
 *   A  kick (dt/2) and drift of the grains; plates moved      | barrier 1
 *      neighbour list rebuilt if needed; saw cut if it reaches a bond (+ barrier)
 *   C  blade contacts and gravity ramp (one thread, serial), contact and
 *      bond kernels (pair forces and failure checks)           | barrier 2
 *   D  gather of the pair forces, gravity, damping, kick (dt/2)
 *   S  breaks, time and step advanced, outputs (one thread)
 * A step whose end nobody looks at (no bond failed, no output, analysis or
 * stop due, which every thread knows after barrier 2) skips S and does D and
 * the next step's A in one pass over the grains, with no barrier between
 * them: each thread handles the same grains in both (team.h).  Such a step
 * has 2 barriers; a step with S has 4 (D | S | A), plus those of an analysis
 * sample; a neighbour rebuild (every few hundred steps) or a saw cut adds its own.
 *
 * Results are bitwise the same whatever the thread count, the team size
 * chosen for each segment of the run, and the kernel path: every pair and
 * every grain is computed by itself from the same inputs, gathered in a
 * fixed order, and the decisions of the team are integers or maxima.
 */
#ifndef SNOWDEM_STEP_H
#define SNOWDEM_STEP_H

#include "core/sim.h"

/* settling = 1: no saw, local damping on, gravity ramped (step_set_ramp). */
void step_assemble(Sim *s, int settling);
/* While settling: gravity rises linearly from 0 at t0 to full at t0 + ramp (s). */
void step_set_ramp(Sim *s, double t0, double ramp);
/* Evaluate forces at the current state without moving (fills fx, fy, tq). */
void step_prime(Sim *s);
/* One whole step (velocities complete at its end), by every thread of a
 * team or serially: the loop of step_run for one step, so that a step has one
 * definition of its phases. */
void step_once(Sim *s);
/* Comma-separated names of the assembled parts (for the run record). */
void step_describe(const Sim *s, char *buf, size_t len);

/* What the step loop asks its caller about the end of a step. */
enum { OBSERVE_SAMPLE = 1, OBSERVE_SERIAL = 2 };
typedef struct {
    /* Evaluated by every thread before the step ends, on state no thread
     * changes meanwhile: s->t and s->step are those of the step's start, so
     * the step ends at s->t + s->dt.  Returns OBSERVE_SAMPLE if sample() must
     * see the end state, OBSERVE_SERIAL if serial() must; NULL: both, always. */
    int (*due)(const Sim *s, void *ctx);
    void (*sample)(Sim *s, void *ctx);  /* by every thread (its loops may be shared) */
    int (*serial)(Sim *s, void *ctx);   /* by one thread; returns 1 to stop the loop */
    void *ctx;
} StepObserver;

/* Steps from the current state until t >= t_end - dt/2, or max_steps steps
 * (< 0: no limit), or *interrupt becomes nonzero, or serial() returns 1.
 * serial() also runs at every step that breaks a bond and at the last one.
 * The run is cut into segments, each run by a team of 1 or s->threads
 * threads, whichever costs less per step as measured so far (schedule.h).
 * Returns the steps done. */
long step_run(Sim *s, double t_end, long max_steps, const StepObserver *obs, volatile int *interrupt);

#endif
