/* run.h -- one PST from parameters to outputs: the scene driven as drive.h
 * says (built, settled, stepped), with the outputs streamed while it runs and
 * the run record written at the end (record.h). */
#ifndef SNOWDEM_RUN_H
#define SNOWDEM_RUN_H

#include "analysis/insitu.h"
#include "analysis/markers.h"
#include "core/sim.h"
#include "integrate/timestep.h"
#include "io/atomic.h"
#include "run/drive.h"
#include "run/frames.h"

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

/* The whole run with outputs in opt->out_dir.  Returns the exit status. */
int run_pst(Sim *s, const TimestepReport *tr, const RunOptions *opt);
/* The rest of a run restored from a checkpoint (checkpoint_restore filled s
 * and st); opt->checkpoint_every > 0 replaces the saved interval. */
int run_resume(Sim *s, const TimestepReport *tr, const RunOptions *opt, RunStreams *st);

#endif
