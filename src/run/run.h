/* run.h -- one PST from parameters to outputs: build, settle, run, record.
 *
 * Settling: the scene is built unstressed, gravity is switched on and the
 * packing relaxes with local damping (run.settle_damping) for run.settle_time;
 * velocities are then zeroed, the rest positions recorded (displacements are
 * measured from them, as the field uses the marker positions before
 * movement), and the clock starts at t = 0 with the saw approaching.
 */
#ifndef SNOWDEM_RUN_H
#define SNOWDEM_RUN_H

#include "atomic.h"
#include "insitu.h"
#include "markers.h"
#include "sim.h"
#include "timestep.h"
#include "frames.h"

typedef struct {
    const char *scene_path;
    const char *out_dir;
    int progress;           /* 1: progress bar on stderr */
    double checkpoint_every; /* s of simulated time between checkpoints (checkpoint.h); 0: none */
} RunOptions;

/* A run's output state: the files streamed during the run (committed
 * together at the end), what is due next, and the run's bookkeeping; all of
 * it goes into a checkpoint (checkpoint.h). */
typedef struct {
    AtomicFile ts, mk;      /* timeseries.csv, markers.csv */
    Markers markers;
    Insitu ana;
    Frames frames;          /* snapshots and VTK dumps (frames.h) */
    double next_out;        /* time of the next timeseries/markers row (s) */
    long step0;             /* step at t = 0, the end of the settling */
    double settle_wall;     /* wall time of the settling (s) */
    double wall_before;     /* wall time of the run before its last resume (s) */
    double checkpoint_every; /* s; 0: no checkpoints */
    double next_checkpoint; /* simulated time of the next checkpoint (s) */
    char scene[1024];       /* the scene's path, for the record */
} RunStreams;

/* Markers and analyses of a settled scene (no files opened). */
void run_streams_init(Sim *s, RunStreams *st);
void run_streams_free(RunStreams *st);

/* Build the scene and compute the time step; returns 0 or writes a message
 * to err and returns nonzero (bad input: nothing is written). */
int run_prepare(Sim *s, TimestepReport *tr, char *err, size_t errlen);
/* Most threads the run loop will use: all, but 1 for tiny scenes; the loop
 * runs 1 or this many, whichever is faster as it goes (team.h). */
int run_team_size(const Sim *s);
/* Settle the scene under gravity (t goes from -settle_time to 0). */
void run_settle(Sim *s);
/* The whole run with outputs in opt->out_dir.  Returns the exit status. */
int run_pst(Sim *s, const TimestepReport *tr, const RunOptions *opt);
/* The rest of a run restored from a checkpoint (checkpoint_restore filled s
 * and st); opt->checkpoint_every > 0 replaces the saved interval. */
int run_resume(Sim *s, const TimestepReport *tr, const RunOptions *opt, RunStreams *st);

/* Hooks of run_until.  sample_now and due are read-only and evaluated by
 * every thread before a step ends, on shared state, so that all decide
 * alike: s->t and s->step are the step's start, the step ends at s->t +
 * s->dt.  sample_now asks for an analysis sample of the step's end state
 * (besides every analysis.interval steps); due says whether after_step has
 * anything to do after it (NULL: after every step).  after_step runs in one
 * thread after the steps it is due for, after every step that breaks a bond,
 * after every analysis sample and after the last step; returns 1 to stop. */
struct Insitu;
typedef struct {
    int (*sample_now)(const Sim *s, void *ctx);
    int (*after_step)(Sim *s, void *ctx);
    void *ctx;
    int (*due)(const Sim *s, void *ctx);
} RunHooks;

/* Step from the current time to t_end inside one parallel region, sampling
 * the analyses (may be NULL) at their interval. */
void run_until(Sim *s, double t_end, struct Insitu *ana, const RunHooks *h);

/* Set by SIGINT/SIGTERM: the run stops at the next step and commits its outputs. */
extern volatile int run_interrupted;

#endif
