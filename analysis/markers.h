/* markers.h -- the numerical twin of the field markers (paper Sect. 2.1, Fig. 3).
 *
 * Slab-surface grains chosen every output.marker_spacing of x (the top-row
 * grain nearest to (k + 1/2) spacing); at each output time their displacement
 * from the rest position after settling is appended to markers.csv:
 *     x_m,t_s,dy_m,dx_m
 * x_m: the marker's rest x (identifies the marker), dy_m: displacement toward
 * the substratum (positive when the slab drops, the field convention),
 * dx_m: displacement along x.  This long format is the one `pst speed`
 * (issue #4) reads from field videos: marker position, time, displacement.
 */
#ifndef SNOWDEM_MARKERS_H
#define SNOWDEM_MARKERS_H

#include <stdio.h>

#include "core/sim.h"

typedef struct {
    int n;
    int *grain;
} Markers;

void markers_init(Markers *mk, const Sim *s);
void markers_free(Markers *mk);
void markers_write_header(FILE *f);
/* Append the current displacements to f (the analyses read them back, as
 * written, so that `pst speed markers.csv` repeats the in-run result exactly). */
void markers_write(const Markers *mk, const Sim *s, FILE *f);

#endif
