/* crack_speed.h -- the crack speed from marker tracks (paper Appendix A, van
 * Herwijnen and Jamieson 2005): the crack-tip series x_s(t) for each
 * displacement threshold s, the speed c(s) fitted to the tip's arrival at
 * the markers over the dynamic phase, and the mean of c(s) over the plateau
 * thresholds (where c(s) is stable).  crack_speed.c states the rules.  The
 * same functions serve the in-run analysis and `pst speed MARKERS.csv` on
 * field tracks; the rows are marker_rows.h's.
 */
#ifndef SNOWDEM_CRACK_SPEED_H
#define SNOWDEM_CRACK_SPEED_H

#include <jansson.h>
#include <stddef.h>
#include <stdio.h>

#include "analysis/marker_rows.h"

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

/* Default thresholds: n evenly spaced from s_min to s_max (m). */
void crack_default_thresholds(double s_min, double s_max, int n, double *thr);
/* The automatic thresholds, CS_AUTO_THRESHOLDS from 0.1 h_c to 0.8 h_c
 * (marker_metrics.h's h_c), the same for the in-run analysis and `pst
 * speed`; returns their count (0 if h_c is below CS_MIN_COLLAPSE: then there
 * is no collapse front to time). */
#define CS_AUTO_THRESHOLDS 8
#define CS_MIN_COLLAPSE 1e-3 /* m: below this h_c nothing collapsed (field marker noise is ~0.1 mm) */
int crack_auto_thresholds(MarkerRows *r, double *thr);

/* c(s) for every threshold and the plateau mean.  Returns 0, or nonzero with
 * a message when no threshold gives a usable fit (out then holds NANs). */
int crack_speed(MarkerRows *r, const double *thr, int n_thr, CrackSpeed *out, char *err, size_t errlen);

/* crack_tip.csv's rows "t,threshold,x" for every threshold, then every time
 * (finite x only). */
void crack_tips_write(MarkerRows *r, const double *thr, int n_thr, FILE *f);

/* The members crack_speed_mps, crack_speed_std_mps and crack_speed_by_threshold
 * (a list) added to obj (jsonio.h); NAN -> null. */
void crack_speed_json(json_t *obj, const CrackSpeed *cs);

#endif
