/* layout.h -- the lattice geometry shared by the PST and the laboratory rigs
 * (internal to src/scene).  Sizes in grains; r is the slab grain radius. */
#ifndef SNOWDEM_LAYOUT_H
#define SNOWDEM_LAYOUT_H

#include "core/sim.h"
#include "scene/builder.h"

#define SUB_MARGIN 20       /* substratum grains beyond each column end, in slab grains */

enum { SLAB_RIG_NONE = 0, SLAB_RIG_ENDS = 1, SLAB_RIG_ALL = 2, SLAB_RIG_FIRST = 3 };

/* One weak-layer form (src/scene/wl_forms.c): grains at (u, y) relative to
 * the form's centre line (u along x), the bonds between them, which grains
 * are feet (bonded to the substratum below) and which are bonded to the slab. */
#define WL_MAX_SITES 1024
#define WL_MAX_BONDS 4096
typedef struct {
    int form;               /* WL_FORM_* */
    double rw, dwl;         /* grain radius, layer thickness (m) */
    double half_base;       /* centre of the outer foot grains from the centre line (m) */
    double half_top;        /* triangle: half-width of the flat top at grain centres (m) */
    double sub_align;       /* x of a foot (m): the substratum row is aligned with it */
    double pitch;           /* form spacing along x (m), a multiple of 2 rw (and of 2 r when aligned) */
    double x_first;         /* centre line of the first form (m) */
    int aligned;            /* top grains right below slab grains (pitch a multiple of 2 r and 2 rw) */
    double porosity;        /* achieved */
    int n, nb;              /* grains and internal bonds per form */
    double u[WL_MAX_SITES], y[WL_MAX_SITES];
    uint8_t foot[WL_MAX_SITES], top[WL_MAX_SITES];
    int bi[WL_MAX_BONDS], bj[WL_MAX_BONDS];
} WlTemplate;

typedef struct {
    double r, rw, dwl, L;
    int nx, ny;
    int slab_rig;           /* which slab grains are rig plates (SLAB_RIG_*) */
    int sub_margin;         /* substratum beyond the column ends, in units of r */
    int *slab_id;           /* builder id of slab grain (ix, iy) */
    int *sub_id;            /* builder id of substratum grain j at x = sub_x0 + j sub_step */
    int n_sub;
    double sub_x0, sub_step;
    WlTemplate wl;          /* the weak layer's form (wl.n = 0: no weak layer) */
    int n_forms;
} PstLayout;

/* The form of the scene's weak layer; nonzero if D_wl is below (2 + sqrt 3)
 * r_wl (two lattice rows). */
int wl_template(WlTemplate *t, const Params *p, double slab_r);
void build_substratum(Builder *bl, PstLayout *lay);
void build_slab(Builder *bl, PstLayout *lay, double rho_p);
void build_weak_layer(Builder *bl, const PstLayout *lay, double rho, double *solid_area);
void lattice_build(SlabLattice *lt, const Bonds *b, const PstLayout *lay, const int *rank);
/* Bond breakability from the effects and strengths, then builder_commit. */
void scene_commit(Sim *s, Builder *bl);

#endif
