/* vtk.h -- legacy VTK polydata of grains and bonds for ParaView, and grain
 * snapshots as CSV for gnuplot (paper Fig. 7).  All written atomically. */
#ifndef SNOWDEM_VTK_H
#define SNOWDEM_VTK_H

#include "sim.h"

/* DIR/NAME: points = grain centres; point data radius (m), layer, velocity
 * (m/s), displacement from the rest position (m), angular velocity (rad/s). */
void vtk_write_grains(const Sim *s, const char *dir, const char *name);
/* DIR/NAME: one line cell per bond (broken ones included); cell data intact
 * (1/0), break mode, kind (0 slab, 1 WL), normal force fn (N), shear force (N),
 * moment (N m). */
void vtk_write_bonds(const Sim *s, const char *dir, const char *name);
/* DIR/NAME: CSV header "x_m,y_m,r_m,layer,dx_m,dy_m", one row per grain,
 * dx, dy = position - rest position. */
void snapshot_write(const Sim *s, const char *dir, const char *name);

#endif
