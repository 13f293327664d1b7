/* markers.c -- see markers.h.  Reads the state, never writes it. */
#include "analysis/markers.h"

#include <math.h>
#include <stdlib.h>

#include "core/error.h"
#include "io/outputs.h"

/* The grains of the slab's top lattice row (row ny - 1, whatever height it
 * settled at: a layer that collapses in settling lowers the whole row)
 * nearest to x = (k + 1/2) spacing, each once. */
void markers_init(Markers *mk, const Sim *s)
{
    const Grains *g = &s->g;
    const SlabLattice *lt = &s->lattice;
    const double spacing = s->p.output_marker_spacing;
    int cap = (int)(s->column_length / spacing) + 2;
    mk->grain = dem_malloc((size_t)cap * sizeof(int));
    mk->n = 0;
    const int *top = lt->nx > 0 && lt->ny > 0 ? lt->grain + (size_t)(lt->ny - 1) * lt->nx : NULL;
    for (int k = 0; top && k < cap; k++) {
        double xt = (k + 0.5) * spacing;
        if (xt > s->column_length) break;
        int best = -1;
        for (int ix = 0; ix < lt->nx; ix++) {
            const int q = top[ix];
            if (q < 0 || q >= g->n_mobile) continue;
            if (best < 0 || fabs(g->x_ref[q] - xt) < fabs(g->x_ref[best] - xt)) best = q;
        }
        if (best >= 0 && (mk->n == 0 || mk->grain[mk->n - 1] != best)) mk->grain[mk->n++] = best;
    }
}

void markers_free(Markers *mk)
{
    free(mk->grain);
    mk->grain = NULL;
    mk->n = 0;
}

void markers_write_header(FILE *f) { out_csv_header(f, OG_markers); }

void markers_write(const Markers *mk, const Sim *s, FILE *f)
{
    const Grains *g = &s->g;
    for (int m = 0; m < mk->n; m++) {
        int q = mk->grain[m];
        fprintf(f, "%.6f,%.6f,%.9g,%.9g\n", g->x_ref[q], s->t, g->y_ref[q] - g->y[q], g->x[q] - g->x_ref[q]);
    }
}
