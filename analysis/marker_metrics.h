/* marker_metrics.h -- metrics of the marker rows (marker_rows.h) besides
 * the crack speed: the collapse height h_c, the rebound after the collapse
 * (Fig. 8) and the slab suspended behind the running crack (Fig. 15a), the
 * same for a run's markers.csv (the in-run analyses) and for field tracks. */
#ifndef SNOWDEM_MARKER_METRICS_H
#define SNOWDEM_MARKER_METRICS_H

#include "analysis/marker_rows.h"

/* Collapse height h_c (m), the plateau of Fig. 8 once the whole layer has
 * collapsed: over the markers that collapsed (final dy above a quarter of the
 * 75th percentile of final dy), the median of each one's mean dy over
 * CS_LANDING_WINDOW starting CS_LANDING_DELAY after the last of them first
 * passed half their median final dy (its last dy if the run ended before);
 * NAN if none moved. */
#define CS_LANDING_DELAY 0.025  /* s: the end of the fall and the first bounce, skipped */
#define CS_LANDING_WINDOW 0.05  /* s: the plateau read (Fig. 8 reads it over 0.32 .. 0.45 s) */
double marker_collapse_height(MarkerRows *r);
/* Rebound after the collapse (Fig. 8): the largest fall of a marker below
 * the highest dy it reached since it first reached 0.9 h_c, with its x and t. */
typedef struct { double drop_m, x_m, t_s; } Rebound;
Rebound marker_rebound(MarkerRows *r, double hc);
/* The slab behind the running crack (paper Fig. 15a).  Touchdown at a row:
 * the furthest marker behind the WL front (front_at(t)) whose dy reached
 * 0.9 h_c (the slab lies on the collapsed layer there).  The crack length at
 * the first touchdown (Eq. 8's l_0 in the simulation), its time, and the mean
 * suspended length front - touchdown over the rows after it while the front
 * is short of x_end (NAN, 0 rows: the slab touched down only after the front
 * had run through the column). */
typedef struct { double crack_at_touchdown_m, t_touchdown_s, suspended_mean_m; int n_rows; } Suspension;
Suspension marker_suspension(MarkerRows *r, double hc, double (*front_at)(double t, void *ctx), void *ctx, double x_end);

#endif
