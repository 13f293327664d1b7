/* streams.h -- owns a PST run's output state: the files streamed while the
 * run goes (timeseries.csv, markers.csv; the analyses' analysis.csv), what
 * is due next, and the run's bookkeeping (steps, wall times, checkpoints).
 *
 * run.c drives it and checkpoint.c saves and restores it; neither calls the
 * other for it (run.c calls checkpoint_write, checkpoint.c calls nothing of
 * run.c).  Rows are written as they are made, under temporary names
 * (atomic.h), and committed together at the end of the run.
 */
#ifndef SNOWDEM_STREAMS_H
#define SNOWDEM_STREAMS_H

#include "analysis/insitu.h"
#include "analysis/markers.h"
#include "core/sim.h"
#include "io/atomic.h"
#include "run/frames.h"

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

/* The streamed files' names in the run directory. */
#define STREAM_TIMESERIES "timeseries.csv"
#define STREAM_MARKERS "markers.csv"

/* Markers, analyses and frames of a settled scene (no files opened). */
void run_streams_init(Sim *s, RunStreams *st);
/* The streamed files opened in dir with their headers (a new run). */
void run_streams_open(RunStreams *st, const char *dir);
/* The rows and frames due at the state's time s->t. */
void run_streams_write_due(RunStreams *st, Sim *s, const char *dir);
/* timeseries.csv and markers.csv committed; 0 on success. */
int run_streams_commit(RunStreams *st);
void run_streams_free(RunStreams *st);

#endif
