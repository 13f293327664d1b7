/* pst.c -- the numerical propagation saw test scene.
 *
 * Coordinates: x along the slope (pointing upslope; the saw enters at x = 0,
 * the downslope end), y slope-normal; the substratum surface is y = 0.
 *  - substratum and weak layer (src/scene/wl_forms.c): a row of fixed grains
 *    of the weak layer's radius at y = -r_wl, under collapsible forms of
 *    physical size (weak_layer.form, form_width, form_pitch) whose feet are
 *    bonded to the substratum and whose top grains to the slab grain above;
 *  - slab, y in [D_wl, D_wl + D]: square packing, bonds to the 4 neighbours.
 */
#include "scene/scene.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "bond/bond.h"
#include "core/error.h"
#include "core/grains.h"
#include "neigh/neigh.h"
#include "scene/builder.h"
#include "scene/layout.h"
#include "scene/micro.h"
#include "wall/rig.h"
#include "wall/saw.h"


/* Rig grains (rigid plates) are fixed grains of layer LAYER_RIG moved by
 * the rig stage; bonds between two of them would carry nothing and are skipped. */
static int slab_is_rig(const PstLayout *lay, int ix)
{
    return lay->slab_rig == SLAB_RIG_ALL || (lay->slab_rig == SLAB_RIG_ENDS && (ix == 0 || ix == lay->nx - 1))
           || (lay->slab_rig == SLAB_RIG_FIRST && ix == 0);
}

void build_slab(Builder *bl, PstLayout *lay, double rho_p)
{
    lay->slab_id = dem_malloc((size_t)lay->nx * (size_t)lay->ny * sizeof(int));
    for (int iy = 0; iy < lay->ny; iy++)
        for (int ix = 0; ix < lay->nx; ix++) {
            const int rig = slab_is_rig(lay, ix);
            lay->slab_id[iy * lay->nx + ix] = builder_grain(bl, lay->r + 2.0 * lay->r * ix, lay->dwl + lay->r + 2.0 * lay->r * iy,
                                                            lay->r, rho_p, rig ? LAYER_RIG : LAYER_SLAB, rig);
        }
    for (int iy = 0; iy < lay->ny; iy++)
        for (int ix = 0; ix < lay->nx; ix++) {
            int id = lay->slab_id[iy * lay->nx + ix];
            if (ix + 1 < lay->nx && !(slab_is_rig(lay, ix) && slab_is_rig(lay, ix + 1)))
                builder_bond(bl, id, lay->slab_id[iy * lay->nx + ix + 1], BOND_SLAB);
            if (iy + 1 < lay->ny && !slab_is_rig(lay, ix))
                builder_bond(bl, id, lay->slab_id[(iy + 1) * lay->nx + ix], BOND_SLAB);
        }
}

/* Engine indices of the slab lattice and of its horizontal bonds. */
void lattice_build(SlabLattice *lt, const Bonds *b, const PstLayout *lay, const int *rank)
{
    lt->nx = lay->nx;
    lt->ny = lay->ny;
    lt->pitch = 2.0 * lay->r;
    lt->x0 = lay->r;
    lt->y0 = lay->dwl + lay->r;
    lt->grain = dem_malloc((size_t)lt->nx * (size_t)lt->ny * sizeof(int));
    lt->hbond = dem_malloc((size_t)(lt->nx > 1 ? lt->nx - 1 : 1) * (size_t)lt->ny * sizeof(int));
    for (int k = 0; k < lt->nx * lt->ny; k++) lt->grain[k] = rank[lay->slab_id[k]];
    for (int k = 0; k < (lt->nx - 1) * lt->ny; k++) lt->hbond[k] = -1;
    for (int iy = 0; iy < lt->ny; iy++)
        for (int ix = 0; ix + 1 < lt->nx; ix++) {
            const int a = lt->grain[iy * lt->nx + ix], c = lt->grain[iy * lt->nx + ix + 1];
            for (int e = b->inc.off[a]; b->inc.off && e < b->inc.off[a + 1]; e++) {
                const int k = b->inc.ent[e] >> 1;
                if ((b->i[k] == a && b->j[k] == c) || (b->i[k] == c && b->j[k] == a)) lt->hbond[iy * (lt->nx - 1) + ix] = k;
            }
        }
}

void scene_set_materials(Sim *s)
{
    s->depth = micro_depth(&s->p);
    s->law = micro_contact_law(&s->p);
    s->b.kp[BOND_SLAB] = micro_slab_bond(&s->p);
    s->b.kp[BOND_WL] = micro_wl_bond(&s->p);
    s->b.kp[BOND_INTERFACE] = micro_interface_bond(&s->p);
}

void scene_build_pst(Sim *s)
{
    const Params *p = &s->p;
    scene_set_materials(s);
    PstLayout lay = {0};
    lay.r = p->slab_grain_radius;
    /* a released slab may slide downslope: give it ground to slide on, half a
     * column plus the frictionless sliding distance g sin(psi) t_end^2 / 2
     * beyond each end (on 45 degrees the slab slid 1.5 m in 0.6 s) */
    const double slide = 0.5 * G_ACCEL * sin(p->geometry_slope_deg * M_PI / 180.0) * p->run_t_end * p->run_t_end;
    lay.sub_margin = SUB_MARGIN + (int)ceil((0.5 * p->geometry_column_length + slide) / lay.r);
    const int wl = p->weak_layer_present;
    if (wl) DEM_CHECK(wl_template(&lay.wl, p, lay.r) == 0, "weak layer: no form fits (checked by params_check)");
    lay.rw = wl ? lay.wl.rw : 0.5 * lay.r;
    lay.dwl = wl ? p->weak_layer_thickness : 0.0;
    /* whole forms: the end forms then carry the same tributary length as the
     * others (a partial pitch at one end overloaded its form); the slab is
     * the whole number of grains nearest to that length */
    lay.n_forms = wl ? (int)floor(p->geometry_column_length / lay.wl.pitch + 0.5) : 0;
    if (wl && lay.n_forms < 1) lay.n_forms = 1;
    const double L_want = wl ? lay.n_forms * lay.wl.pitch : p->geometry_column_length;
    lay.nx = (int)floor(L_want / (2.0 * lay.r) + 0.5);
    if (lay.nx < 3) lay.nx = 3;
    lay.ny = (int)floor(p->slab_thickness / (2.0 * lay.r) + 0.5);
    lay.L = 2.0 * lay.r * lay.nx;
    Builder bl;
    builder_init(&bl);
    build_substratum(&bl, &lay);
    build_slab(&bl, &lay, micro_slab_grain_density(p));
    double wl_solid = 0.0;
    if (wl) build_weak_layer(&bl, &lay, p->weak_layer_grain_density, &wl_solid);
    scene_commit(s, &bl);
    lattice_build(&s->lattice, &s->b, &lay, bl.rank);
    builder_free(&bl);
    s->column_length = lay.L;
    s->slab_thickness = 2.0 * lay.r * lay.ny;
    s->wl_y0 = 0.0;
    s->wl_y1 = lay.dwl;
    s->slab_y0 = lay.dwl;
    s->slab_y1 = lay.dwl + s->slab_thickness;
    s->porosity_slab = 1.0 - (lay.nx * lay.ny * M_PI * lay.r * lay.r) / (lay.L * s->slab_thickness);
    s->porosity_wl = wl ? 1.0 - wl_solid / (lay.n_forms * lay.wl.pitch * lay.dwl) : NAN;
    s->wl_pitch = wl ? lay.wl.pitch : 0.0;
    s->wl_x0 = wl ? lay.wl.x_first - 0.5 * lay.wl.pitch : 0.0;
    s->wl_n_forms = lay.n_forms;
    s->wl_aligned = wl && lay.wl.aligned;
    free(lay.slab_id);
    free(lay.sub_id);
    const double margin = (lay.sub_margin + 2) * lay.r;
    double x0 = fmin(-margin, p->saw_start_x - 2.0 * lay.r);
    scene_finish(s, x0, lay.L + margin, -2.0 * lay.r, s->slab_y1 + 2.0 * lay.r);
    saw_init(s);
}

void scene_commit(Sim *s, Builder *bl)
{
    const Params *p = &s->p;
    int breakable[N_BOND_KINDS] = {
        p->effects_bonds && p->effects_slab_fracture && !isinf(s->b.kp[BOND_SLAB].sig_t),
        p->effects_bonds && p->effects_wl_fracture && !isinf(s->b.kp[BOND_WL].sig_t),
        p->effects_bonds && p->effects_wl_fracture && !isinf(s->b.kp[BOND_INTERFACE].sig_t)};
    if (!p->effects_bonds) bl->nb = 0;
    builder_commit(bl, s, breakable);
}

void scene_finish(Sim *s, double x0, double x1, double y0, double y1)
{
    const Grains *g = &s->g;
    double rmin = INFINITY, rmax = 0.0;
    for (int k = 0; k < g->n; k++) {
        rmin = fmin(rmin, g->r[k]);
        rmax = fmax(rmax, g->r[k]);
    }
    s->skin = s->p.run_skin * rmin;
    s->x_min = x0;
    s->x_max = x1;
    /* margin: grains may rise or fall somewhat; farther ones are clamped */
    double pad = 0.5 * (y1 - y0);
    cells_init(&s->cells, x0, x1, y0 - pad, y1 + pad, 2.0 * rmax + s->skin);
    const double psi = s->p.geometry_slope_deg * M_PI / 180.0;
    s->gx = s->p.effects_gravity ? -G_ACCEL * sin(psi) : 0.0; /* downslope is -x */
    s->gy = s->p.effects_gravity ? -G_ACCEL * cos(psi) : 0.0;
    s->gx_full = s->gx;
    s->gy_full = s->gy;
    if (s->p.effects_contacts) neigh_rebuild(s);
}

void sim_free(Sim *s)
{
    grains_free(&s->g);
    bonds_free(&s->b);
    contacts_free(&s->c);
    cells_free(&s->cells);
    saw_free(&s->saw);
    rig_free(s);
    free(s->lattice.grain);
    free(s->lattice.hbond);
    memset(&s->lattice, 0, sizeof s->lattice);
}
