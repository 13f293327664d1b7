/* run.h -- one PST from parameters to outputs: the scene driven as drive.h
 * says (built, settled, stepped), with the outputs streamed while it runs
 * (streams.h) and the run record written at the end (record.h). */
#ifndef SNOWDEM_RUN_H
#define SNOWDEM_RUN_H

#include "core/sim.h"
#include "integrate/timestep.h"
#include "run/drive.h"
#include "run/streams.h"

typedef struct {
    const char *scene_path;
    const char *out_dir;
    int progress;           /* 1: progress bar on stderr */
    double checkpoint_every; /* s of simulated time between checkpoints (checkpoint.h); 0: none */
} RunOptions;

/* The whole run with outputs in opt->out_dir.  Returns the exit status. */
int run_pst(Sim *s, const TimestepReport *tr, const RunOptions *opt);
/* The rest of a run restored from a checkpoint (checkpoint_restore filled s
 * and st); opt->checkpoint_every > 0 replaces the saved interval. */
int run_resume(Sim *s, const TimestepReport *tr, const RunOptions *opt, RunStreams *st);

#endif
