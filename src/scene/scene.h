/* scene.h -- building simulations from parameters.
 *
 * The PST (paper Fig. 4): a rigid substratum of fixed grains, a weak layer of
 * collapsible triangles, a square-packed slab; gravity rotated by the slope;
 * the saw.  Geometry in docs/MODEL.md ("Weak-layer triangles").
 */
#ifndef SNOWDEM_SCENE_H
#define SNOWDEM_SCENE_H

#include "core/sim.h"

/* Build the PST described by s->p into s (s->p must be validated). */
void scene_build_pst(Sim *s);
/* Depth, contact law and bond kinds from s->p (micro.h). */
void scene_set_materials(Sim *s);
/* Shared tail of every scene: cells, skin, gravity, first contact list. */
void scene_finish(Sim *s, double x0, double x1, double y0, double y1);
void sim_free(Sim *s);

/* Virtual-laboratory samples (src/scene/samples.c), from the scene's slab and
 * weak-layer parameters, gravity as the effects say:
 *  - slab: nx x ny square packing whose end columns are plates (rig 0 left,
 *    rig 1 right); the lattice is in s->lattice;
 *  - weak layer: n_tri triangles between the substratum and a rigid top plate
 *    (rig 0) of slab-size grains bonded to the apexes. */
void scene_build_slab_sample(Sim *s, int nx, int ny);
/* The same sample with an edge notch: the horizontal bonds of its middle bond
 * column, between grain columns (nx - 2) / 2 and nx / 2, removed in the top
 * notch_rows rows (0: scene_build_slab_sample). */
void scene_build_slab_notched(Sim *s, int nx, int ny, int notch_rows);
/* A cantilever for closed-form checks: an nx x ny slab whose first column is
 * a fixed plate (rig 0), free elsewhere; gravity as the effects say. */
void scene_build_cantilever(Sim *s, int nx, int ny);
void scene_build_wl_sample(Sim *s, int n_tri);

#endif
