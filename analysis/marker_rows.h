/* marker_rows.h -- marker tracks: the container, its CSV reader, and the
 * view of the tracks by sample time that every marker analysis walks.
 *
 * Tracks are rows (x, t, dy) in long format, one per marker per time: the
 * marker's position along the column (m), the time (s) and its displacement
 * toward the substratum (m, positive when the slab drops), from a run's
 * markers.csv (analysis/markers.h) or from a field video.
 *
 * Reader.  A header line names the columns (x_m, t_s, dy_m required, in any
 * order; other columns ignored; a UTF-8 BOM and CRLF endings accepted); blank
 * lines and lines starting with '#' are skipped anywhere; every data line must
 * have the header's number of fields and finite numbers in the required ones.
 * Errors are one line, "FILE:LINE: ...".
 *
 * Rows by sample time.  The data seen as a grid: the distinct marker
 * positions x_j (exact values, sorted), and for each distinct sample time t_k
 * (ascending) a row of dy at every x_j.  A (x, t) pair given twice keeps the
 * later row; a pair with no row is NAN (it counts as "not exceeding" any
 * threshold), as is a non-finite dy; rows with a non-finite x or t are left
 * out.  The rows come from tracks in memory (rows_from_tracks: the grid is
 * built, any row order) or are streamed from a CSV whose times never
 * decrease (rows_from_csv on a run's markers.csv: memory for two rows
 * however long the run, issue #12; a file in any other order is loaded
 * whole).  Results are the same either way.
 */
#ifndef SNOWDEM_MARKER_ROWS_H
#define SNOWDEM_MARKER_ROWS_H

#include <stddef.h>

typedef struct {
    int n, cap;
    double *x, *t, *dy;     /* m, s, m (positive toward the substratum) */
} MarkerTracks;

void tracks_init(MarkerTracks *m);
void tracks_free(MarkerTracks *m);
void tracks_add(MarkerTracks *m, double x, double t, double dy);
/* Read a CSV with a header line naming x_m, t_s, dy_m (any order; other
 * columns ignored) and append its rows to m.  Returns 0, or nonzero with a
 * message (file, line); m then keeps only the rows it had before. */
int tracks_read_csv(const char *path, MarkerTracks *m, char *err, size_t errlen);

/* The view: after rows_rewind, each rows_next makes the next sample time
 * current (0 after the last).  The members are read-only for the analyses. */
typedef struct MarkerRows {
    int nx;
    double *x;                /* distinct marker positions, ascending (m) */
    double t, t_prev;         /* times of the current and the previous row (s) */
    const double *row, *prev; /* dy of the current and the previous row (m; prev NULL at the first) */
    struct RowSource *src;    /* where the rows come from (marker_rows.c) */
} MarkerRows;

MarkerRows *rows_from_tracks(const MarkerTracks *m);
/* NULL with the message of tracks_read_csv (file, line) on a bad file. */
MarkerRows *rows_from_csv(const char *path, char *err, size_t errlen);
void rows_free(MarkerRows *r);
void rows_rewind(MarkerRows *r);
int rows_next(MarkerRows *r);
/* Number of rows (one pass). */
int rows_count(MarkerRows *r);
/* The tip x_s of the current row: the largest x_j whose dy exceeds s
 * (strictly), NAN when none does. */
double rows_tip(const MarkerRows *r, double s);
/* The largest dy of any row (-inf when there is none). */
double rows_max_dy(MarkerRows *r);

#endif
