/* series.h -- the time series of the in-situ analyses, streamed.
 *
 * Owns analysis.csv (one row per analysis sample: t, saw tip, WL front,
 * sigma_xx^m with its x, beam theory's sigma_xx) and the little the results
 * need from it, kept as the samples pass instead of every row in memory
 * (a run's memory stays flat however long it runs, issue #12):
 *   - the latest WL front (critical.c stops a trial on it);
 *   - the front's advances (a front only grows: at most one per weak-layer form),
 *     for the front's position at any time (snapshot plots) and its speed;
 *   - the points of the front-speed fit: samples at or after the onset with
 *     the front between 10 % and 90 % of the column, one per front value;
 *   - the largest sigma_xx^m (the first sample reaching it), and the first
 *     time the front came within the onset gap of the far end.
 * The file is written only when series_open named a directory (a trial of
 * pst critical-length keeps no file).
 */
#ifndef SNOWDEM_SERIES_H
#define SNOWDEM_SERIES_H

#include "io/atomic.h"

typedef struct {
    double *t, *x;
    int n, cap;
} Points;

typedef struct {
    AtomicFile out;         /* analysis.csv while open (out.f != NULL) */
    long n;                 /* samples so far */
    double front_last;      /* WL front of the latest sample (m), 0 before any */
    Points advances;        /* (t, x) where the front took a new value */
    Points fit;             /* the front-speed fit's points */
    double sxx_best, sxx_best_x, sxx_best_t; /* the largest sigma_xx^m, NAN before any */
    double t_front_end;     /* first time the front reached L - onset gap; NAN */
} Series;

/* One sample: time, saw tip, front, sigma_xx^m and its x, beam theory (NAN: not measured). */
typedef struct {
    double t, saw_x, front_x, sxx_max, sxx_max_x, sxx_beam;
} SeriesSample;

void series_init(Series *r);
/* Stream the rows to DIR/analysis.csv (atomically at series_commit). */
void series_open(Series *r, const char *dir);
/* Add a sample.  after_onset: the sample is at or after the onset of
 * self-propagation; L: the column length; end_gap: analysis.onset_gap. */
void series_add(Series *r, const SeriesSample *s, int after_onset, double L, double end_gap);
/* The front at time t: that of the last sample at or before t (NAN before any). */
double series_front_at(const Series *r, double t);
/* Commit analysis.csv (when open); 0 on success. */
int series_commit(Series *r);
void series_free(Series *r);

#endif
