/* frames.h -- owns when a run's pictures are taken and what each one holds.
 *
 * A frame is one moment of the run written out: as a grain snapshot
 * (snap_T.csv, Fig. 7) with its sigma_xx map (stress_T.csv, Fig. 14, with
 * analysis.stress), and/or as VTK XML files for ParaView (grains_T.vtp,
 * bonds_T.vtp, with the Love stress per grain).  snapshots.csv lists the
 * snapshot frames (time, event, saw tip, weak-layer front, robust colour
 * limits); grains.pvd and bonds.pvd list every VTK frame.
 *
 * When: output.snapshot_times and output.vtk_times are each "auto" (the
 * default), a list of times, or empty; output.vtk_interval adds a VTK frame
 * every so often.  "auto" takes the frames at the run's own events, as the
 * in-situ analyses find them during the run (analysis.crack; analysis.arrest
 * for the slab fracture):
 *   before_onset   the state between P and 2P before the onset is found,
 *                  P = analysis.onset_gap / (2 saw.speed) (25 ms by default):
 *                  a copy of the state is kept every P until then;
 *   onset          the analysis sample at which self-propagation is found
 *                  (summary.json's onset_time_s);
 *   slab_fracture  the first sample after the onset with a slab crack
 *                  (analysis/arrest.h), if it came before:
 *   front_end      the weak-layer front within the onset gap of the far end
 *                  (wl_front_end_time_s): the whole layer has failed; or
 *   arrest         the front standing still for analysis.arrest_wait;
 *   end            the last step of the run.
 * Only the first of slab_fracture, front_end and arrest is taken.  A run
 * without an onset has the end frame alone.  (The slab's touchdown on the
 * collapsed layer is found only at the end, from the markers and h_c, too
 * late for a frame: front_end follows it by (L - l_touchdown) / c.)
 *
 * Determinism and cost: every decision is taken in one thread on simulated
 * time and on the analyses' state at fixed steps; a frame's Love stress is
 * computed for it (analysis/love.c), so frames never add an analysis sample
 * and never write the state: a run's numbers do not depend on its frames.
 * With both lists empty and no interval nothing is allocated and frames_due
 * is a test of two flags.
 */
#ifndef SNOWDEM_FRAMES_H
#define SNOWDEM_FRAMES_H

#include <stdint.h>

#include "analysis/insitu.h"
#include "core/sim.h"

enum FrameEvent { FE_LISTED = 0, FE_BEFORE_ONSET, FE_ONSET, FE_SLAB_FRACTURE, FE_FRONT_END, FE_ARREST, FE_END, N_FRAME_EVENTS };
enum { FRAME_SNAPSHOT = 1, FRAME_VTK = 2 };

/* One frame written (snapshots.csv's rows, the VTK frames of the .pvd). */
typedef struct {
    double t;               /* the frame's time (s; a listed frame: the listed time) */
    double saw_x, front_x;  /* saw tip and weak-layer front then (m; NaN: not measured) */
    double dy_lo, dy_hi;    /* 5th and 95th percentiles of the slab grains' dy (m) */
    double sxx_lo, sxx_hi;  /* 1st and 99th percentiles of their sigma_xx (Pa; NaN without stress) */
    int event;              /* enum FrameEvent */
    int what;               /* FRAME_SNAPSHOT | FRAME_VTK */
    int decimals;           /* of T in the file names */
    int pad_;               /* (no padding bytes: the struct is checkpointed whole) */
} FrameRecord;

/* A copy of the state, written later as the before_onset frame. */
typedef struct {
    int valid;
    int pad_;
    double t, saw_x, front_x;
    long step;
    double *x, *y, *vx, *vy, *om, *sxx, *syy, *sxy; /* grains (stress: NULL without analysis.stress) */
    uint8_t *intact, *mode;                         /* bonds */
    double *fn, *fs, *mom;
} FrameHold;

#define FRAMES_MAX (2 * PARAM_MAX_TIMES + N_FRAME_EVENTS)

typedef struct {
    int on;                 /* any frame at all */
    int snap_auto, vtk_auto, stress;
    int next_snap;          /* index into output.snapshot_times */
    int next_vtk;           /* index into output.vtk_times */
    long next_tick;         /* next multiple of output.vtk_interval */
    int taken;              /* bit (1 << FrameEvent) of each event frame taken, or passed by */
    int slab_broken_seen;   /* slab bonds broken at the last slab-crack check */
    double hold_period;     /* P (s) */
    double next_hold;       /* time of the next copy (s) */
    FrameHold hold_a, hold_b;
    int n;
    FrameRecord rec[FRAMES_MAX];
    double *sxx, *syy, *sxy; /* the Love stress of a live frame (scratch) */
} Frames;

/* Set up from the parameters (nothing allocated when no frame is asked for). */
void frames_init(Frames *fr, const Sim *s);
void frames_free(Frames *fr);
/* Whether a timed frame (a listed time, an interval dump, a copy before the
 * onset) falls on the step that ends at t.  Read-only. */
int frames_due(const Frames *fr, const Sim *s, double t);
/* The frames due now (timed ones, and at analysis steps the events ana has
 * found), written to dir.  Serial: one thread, any team. */
void frames_write_due(Frames *fr, const Sim *s, const Insitu *ana, const char *dir);
/* The end frame (unless interrupted), then snapshots.csv and the .pvd
 * collections of every frame up to now. */
void frames_finish(Frames *fr, const Sim *s, const Insitu *ana, const char *dir, int interrupted);
/* "before_onset", "onset", ... ("time" for a listed one). */
const char *frame_event_name(int event);

#endif
