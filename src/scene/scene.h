/* scene.h -- building simulations from parameters.
 *
 * The PST (paper Fig. 4): a rigid substratum of fixed grains, a weak layer of
 * collapsible triangles, a square-packed slab; gravity rotated by the slope;
 * the saw.  Geometry in docs/MODEL.md ("Weak-layer triangles").
 */
#ifndef SNOWDEM_SCENE_H
#define SNOWDEM_SCENE_H

#include "sim.h"

/* Build the PST described by s->p into s (s->p must be validated). */
void scene_build_pst(Sim *s);
/* Depth, contact law and bond kinds from s->p (micro.h). */
void scene_set_materials(Sim *s);
/* Shared tail of every scene: cells, skin, gravity, first contact list. */
void scene_finish(Sim *s, double x0, double x1, double y0, double y1);
void sim_free(Sim *s);

#endif
