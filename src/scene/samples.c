/* samples.c -- the virtual laboratory's samples, built with the PST's own
 * lattice code (layout.h) so that a sample is exactly a piece of a PST. */
#include <math.h>
#include <stdlib.h>

#include "core/error.h"
#include "scene/layout.h"
#include "scene/micro.h"
#include "scene/scene.h"
#include "wall/rig.h"

static int *plate_column(const SlabLattice *lt, int ix)
{
    int *g = dem_malloc((size_t)lt->ny * sizeof(int));
    for (int iy = 0; iy < lt->ny; iy++) g[iy] = lt->grain[iy * lt->nx + ix];
    return g;
}

/* Remove the bond between builder grains a and c (the notch), keeping the
 * others in order. */
static void drop_bond(Builder *bl, int a, int c)
{
    int m = 0;
    for (int k = 0; k < bl->nb; k++) {
        const int hit = (bl->bi[k] == a && bl->bj[k] == c) || (bl->bi[k] == c && bl->bj[k] == a);
        if (hit) continue;
        bl->bi[m] = bl->bi[k];
        bl->bj[m] = bl->bj[k];
        bl->bkind[m++] = bl->bkind[k];
    }
    bl->nb = m;
}

/* The notch: the horizontal bonds of the middle bond column (between grain
 * columns c and c + 1, c = (nx - 2) / 2) in the top notch_rows rows. */
static void cut_notch(Builder *bl, const PstLayout *lay, int notch_rows)
{
    const int c = (lay->nx - 2) / 2;
    for (int iy = lay->ny - notch_rows; iy < lay->ny; iy++)
        drop_bond(bl, lay->slab_id[iy * lay->nx + c], lay->slab_id[iy * lay->nx + c + 1]);
}

void scene_build_slab_sample(Sim *s, int nx, int ny) { scene_build_slab_notched(s, nx, ny, 0); }

void scene_build_slab_notched(Sim *s, int nx, int ny, int notch_rows)
{
    DEM_CHECK(nx >= 4 && notch_rows >= 0 && notch_rows < ny, "slab sample %d x %d: notch of %d rows", nx, ny, notch_rows);
    scene_set_materials(s);
    PstLayout lay = {0};
    lay.r = s->p.slab_grain_radius;
    lay.rw = 0.5 * lay.r;
    lay.nx = nx;
    lay.ny = ny;
    lay.L = 2.0 * lay.r * nx;
    lay.slab_rig = SLAB_RIG_ENDS;
    Builder bl;
    builder_init(&bl);
    build_slab(&bl, &lay, micro_slab_grain_density(&s->p));
    cut_notch(&bl, &lay, notch_rows);
    scene_commit(s, &bl);
    lattice_build(&s->lattice, &s->b, &lay, bl.rank);
    builder_free(&bl);
    free(lay.slab_id);
    s->column_length = lay.L;
    s->slab_thickness = 2.0 * lay.r * ny;
    s->slab_y0 = 0.0;
    s->slab_y1 = s->slab_thickness;
    s->porosity_slab = 1.0 - M_PI / 4.0;
    scene_finish(s, -2.0 * lay.r, lay.L + 2.0 * lay.r, -2.0 * lay.r, s->slab_y1 + 2.0 * lay.r);
    for (int side = 0; side < 2; side++) {
        int *col = plate_column(&s->lattice, side ? nx - 1 : 0);
        rig_add(s, col, ny, 0.0, 0.0);
        free(col);
    }
}

void scene_build_cantilever(Sim *s, int nx, int ny)
{
    scene_set_materials(s);
    PstLayout lay = {0};
    lay.r = s->p.slab_grain_radius;
    lay.rw = 0.5 * lay.r;
    lay.nx = nx;
    lay.ny = ny;
    lay.L = 2.0 * lay.r * nx;
    lay.slab_rig = SLAB_RIG_FIRST;
    Builder bl;
    builder_init(&bl);
    build_slab(&bl, &lay, micro_slab_grain_density(&s->p));
    scene_commit(s, &bl);
    lattice_build(&s->lattice, &s->b, &lay, bl.rank);
    builder_free(&bl);
    free(lay.slab_id);
    s->column_length = lay.L;
    s->slab_thickness = 2.0 * lay.r * ny;
    s->slab_y0 = 0.0;
    s->slab_y1 = s->slab_thickness;
    s->porosity_slab = 1.0 - M_PI / 4.0;
    /* room below for the tip to deflect */
    scene_finish(s, -2.0 * lay.r, lay.L + 2.0 * lay.r, -0.5 * lay.L, s->slab_y1 + 2.0 * lay.r);
    int *col = plate_column(&s->lattice, 0);
    rig_add(s, col, ny, 0.0, 0.0);
    free(col);
}

void scene_build_wl_sample(Sim *s, int n_tri)
{
    scene_set_materials(s);
    PstLayout lay = {0};
    lay.r = s->p.slab_grain_radius;
    DEM_CHECK(wl_template(&lay.wl, &s->p, lay.r) == 0, "weak layer: no form fits (checked by params_check)");
    lay.rw = lay.wl.rw;
    lay.dwl = s->p.weak_layer_thickness;
    lay.n_forms = n_tri;
    lay.nx = (int)floor(n_tri * lay.wl.pitch / (2.0 * lay.r) + 0.5);
    lay.ny = 1;
    lay.L = 2.0 * lay.r * lay.nx;
    lay.slab_rig = SLAB_RIG_ALL;
    lay.sub_margin = 2;
    Builder bl;
    builder_init(&bl);
    build_substratum(&bl, &lay);
    build_slab(&bl, &lay, micro_slab_grain_density(&s->p));
    double solid;
    build_weak_layer(&bl, &lay, s->p.weak_layer_grain_density, &solid);
    scene_commit(s, &bl);
    lattice_build(&s->lattice, &s->b, &lay, bl.rank);
    builder_free(&bl);
    free(lay.slab_id);
    free(lay.sub_id);
    /* stresses are forces over the forms' tributary length, not the plate's */
    s->column_length = n_tri * lay.wl.pitch;
    s->wl_y0 = 0.0;
    s->wl_y1 = lay.dwl;
    s->slab_y0 = lay.dwl;
    s->slab_y1 = lay.dwl + 2.0 * lay.r;
    s->porosity_wl = 1.0 - solid / (s->column_length * lay.dwl);
    s->wl_pitch = lay.wl.pitch;
    s->wl_x0 = lay.wl.x_first - 0.5 * lay.wl.pitch;
    s->wl_n_forms = n_tri;
    s->wl_aligned = lay.wl.aligned;
    scene_finish(s, -4.0 * lay.r, lay.L + 4.0 * lay.r, -2.0 * lay.r, s->slab_y1 + 2.0 * lay.r);
    int *plate = dem_malloc((size_t)lay.nx * sizeof(int));
    for (int ix = 0; ix < lay.nx; ix++) plate[ix] = s->lattice.grain[ix];
    rig_add(s, plate, lay.nx, 0.0, 0.0);
    free(plate);
}
