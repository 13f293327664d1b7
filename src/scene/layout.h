/* layout.h -- the lattice geometry shared by the PST and the laboratory rigs
 * (internal to src/scene).  Sizes in grains; r is the slab grain radius. */
#ifndef SNOWDEM_LAYOUT_H
#define SNOWDEM_LAYOUT_H

#include "builder.h"
#include "sim.h"

#define SUB_MARGIN 20       /* substratum grains beyond each column end, in slab grains */

enum { SLAB_RIG_NONE = 0, SLAB_RIG_ENDS = 1, SLAB_RIG_ALL = 2 };

typedef struct {
    double r, rw, dwl, L;
    int nx, ny;
    int slab_rig;           /* which slab grains are rig plates (SLAB_RIG_*) */
    int sub_margin;         /* substratum beyond the column ends, in units of r */
    int *slab_id;           /* builder id of slab grain (ix, iy) */
    int *sub_id;            /* builder id of substratum grain k at x = k r */
    int n_sub;
} PstLayout;

void build_substratum(Builder *bl, PstLayout *lay);
void build_slab(Builder *bl, PstLayout *lay, double rho_p);
void build_weak_layer(Builder *bl, const PstLayout *lay, double rho, double *solid_area);
void lattice_build(SlabLattice *lt, const Bonds *b, const PstLayout *lay, const int *rank);
/* Bond breakability from the effects and strengths, then builder_commit. */
void scene_commit(Sim *s, Builder *bl);

#endif
