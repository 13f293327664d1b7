/* crack_speed.h -- crack-tip tracking and propagation speed from marker tracks
 * (paper Appendix A, van Herwijnen & Jamieson 2005).
 *
 * Input: marker tracks in long format (one row per marker per time: marker x
 * position, time, vertical displacement toward the substratum), from the
 * simulation's markers (analysis/markers.c) or from a field video.  For each
 * displacement threshold s the crack-tip position x_s(t) is the furthest
 * marker x whose displacement exceeds s at time t; a least-squares line
 * (GSL) through x_s(t) over the dynamic phase gives c(s); the reported speed
 * is the mean of c(s) over the plateau thresholds (where c(s) is stable).
 * The same functions serve the in-run module and `pst speed MARKERS.csv`.
 */
#ifndef SNOWDEM_CRACK_SPEED_H
#define SNOWDEM_CRACK_SPEED_H

#include <jansson.h>
#include <stddef.h>
#include <stdio.h>

typedef struct {
    int n, cap;
    double *x, *t, *dy;     /* m, s, m (positive toward the substratum) */
} MarkerTracks;

#define CS_MAX_THRESHOLDS 64

typedef struct {
    int n_thr;
    double thr[CS_MAX_THRESHOLDS];     /* thresholds s (m) */
    double speed[CS_MAX_THRESHOLDS];   /* c(s) (m/s); NAN where no fit */
    double r2[CS_MAX_THRESHOLDS];      /* coefficient of determination of each fit */
    int n_fit[CS_MAX_THRESHOLDS];      /* points used in each fit */
    double t_fit0[CS_MAX_THRESHOLDS], t_fit1[CS_MAX_THRESHOLDS]; /* time window of each fit (s) */
    int plateau_lo, plateau_hi;        /* plateau thresholds [lo, hi] (indices), -1 if none */
    double speed_mean;                 /* mean c(s) over the plateau (m/s); NAN if none */
    double speed_std;                  /* standard deviation over the plateau (m/s) */
} CrackSpeed;

void tracks_init(MarkerTracks *m);
void tracks_free(MarkerTracks *m);
void tracks_add(MarkerTracks *m, double x, double t, double dy);
/* Read a CSV with a header line naming x_m, t_s, dy_m (any order; other
 * columns ignored).  Returns 0, or nonzero with a message (file, line). */
int tracks_read_csv(const char *path, MarkerTracks *m, char *err, size_t errlen);

/* Tip position x_s(t) for threshold s at each distinct time of the tracks
 * (NAN before any marker exceeds s).  *times, *tips are malloc'd, length *n. */
void crack_tip_series(const MarkerTracks *m, double s, double **times, double **tips, int *n);

/* Default thresholds: n evenly spaced from s_min to s_max (m). */
void crack_default_thresholds(double s_min, double s_max, int n, double *thr);
/* c(s) for every threshold and the plateau mean.  Returns 0, or nonzero with
 * a message when no threshold gives a usable fit. */
int crack_speed(const MarkerTracks *m, const double *thr, int n_thr, CrackSpeed *out, char *err, size_t errlen);

/* Collapse height h_c (m), the plateau of Fig. 8 once the whole layer has
 * collapsed: over the markers that collapsed (final dy above a quarter of the
 * 75th percentile of final dy), the median of each one's mean dy over
 * CS_LANDING_WINDOW starting CS_LANDING_DELAY after the last of them first
 * passed half their median final dy (its last dy if the run ended before);
 * NAN if none moved. */
#define CS_LANDING_DELAY 0.025  /* s: the end of the fall and the first bounce, skipped */
#define CS_LANDING_WINDOW 0.05  /* s: the plateau read (Fig. 8 reads it over 0.32 .. 0.45 s) */
double tracks_collapse_height(const MarkerTracks *m);
/* The default thresholds, CS_AUTO_THRESHOLDS from 0.1 h_c to 0.8 h_c, the same
 * for the in-run module and `pst speed`; returns their count (0 if h_c is
 * below CS_MIN_COLLAPSE: then there is no collapse front to time). */
#define CS_AUTO_THRESHOLDS 8
#define CS_MIN_COLLAPSE 1e-3 /* m: below this h_c nothing collapsed (field marker noise is ~0.1 mm) */
int crack_auto_thresholds(const MarkerTracks *m, double *thr);
/* The same analysis over marker rows by sample time, which may be streamed:
 * rows_from_csv reads a file whose times never decrease (a run's
 * markers.csv) a row at a time, with memory for two rows however long the
 * run (flat memory, issue #12); a file in any other order is loaded whole.
 * rows_from_tracks views tracks in memory.  The functions on MarkerTracks
 * above are these on rows_from_tracks, so results are the same either way. */
typedef struct MarkerRows MarkerRows;
MarkerRows *rows_from_tracks(const MarkerTracks *m);
/* NULL with the message of tracks_read_csv (file, line) on a bad file. */
MarkerRows *rows_from_csv(const char *path, char *err, size_t errlen);
void rows_free(MarkerRows *r);
double rows_collapse_height(MarkerRows *r);
/* Rebound after the collapse (Fig. 8): the largest fall of a marker below
 * the highest dy it reached since it first reached 0.9 h_c, with its x and t. */
typedef struct { double drop_m, x_m, t_s; } Rebound;
Rebound rows_rebound(MarkerRows *r, double hc);
/* The slab behind the running crack (paper Fig. 15a).  Touchdown at a row:
 * the furthest marker behind the WL front (front_at(t)) whose dy reached
 * 0.9 h_c (the slab lies on the collapsed layer there).  The crack length at
 * the first touchdown (Eq. 8's l_0 in the simulation), its time, and the mean
 * suspended length front - touchdown over the rows after it while the front
 * is short of x_end (NAN, 0 rows: the slab touched down only after the front
 * had run through the column). */
typedef struct { double crack_at_touchdown_m, t_touchdown_s, suspended_mean_m; int n_rows; } Suspension;
Suspension rows_suspension(MarkerRows *r, double hc, double (*front_at)(double t, void *ctx), void *ctx, double x_end);
int rows_auto_thresholds(MarkerRows *r, double *thr);
int rows_crack_speed(MarkerRows *r, const double *thr, int n_thr, CrackSpeed *out, char *err, size_t errlen);
/* crack_tip.csv's rows "t,threshold,x" for every threshold, then every time (finite x only). */
void rows_write_tips(MarkerRows *r, const double *thr, int n_thr, FILE *f);

/* The members crack_speed_mps, crack_speed_std_mps and crack_speed_by_threshold
 * (a list) added to obj (jsonio.h); NAN -> null. */
void crack_speed_json(json_t *obj, const CrackSpeed *cs);

#endif
