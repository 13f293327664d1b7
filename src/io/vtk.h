/* vtk.h -- legacy VTK polydata of grains and bonds for ParaView, and grain
 * snapshots as CSV for gnuplot (paper Fig. 7).  All written atomically. */
#ifndef SNOWDEM_VTK_H
#define SNOWDEM_VTK_H

#include "core/sim.h"

/* DIR/NAME: points = grain centres; point data radius (m), layer, velocity
 * (m/s), displacement from the rest position (m), angular velocity (rad/s). */
void vtk_write_grains(const Sim *s, const char *dir, const char *name);
/* DIR/NAME: one line cell per bond (broken ones included); cell data intact
 * (1/0), break mode, kind (0 slab, 1 WL), normal force fn (N), shear force (N),
 * moment (N m). */
void vtk_write_bonds(const Sim *s, const char *dir, const char *name);
/* The VTK dump schedule: output.vtk_times merged with every output.vtk_interval
 * from t = 0 (a time given both ways is dumped once), up to run.t_end.
 * Files are grains_T.vtk and bonds_T.vtk, T with 3 decimals, or as many as
 * the interval needs (up to 9).  Iterate with vtk_schedule_next. */
typedef struct {
    int next_time;          /* index into output.vtk_times */
    long next_tick;         /* next multiple of output.vtk_interval */
} VtkSchedule;
/* The next dump time not before the schedule's position (INFINITY when none
 * is left up to t_end); advance = 1 moves past it. */
double vtk_schedule_next(VtkSchedule *v, const Params *p, double half_dt, int advance);
/* "grains"/"bonds" + "_T.vtk" for dump time t. */
void vtk_dump_name(char *buf, size_t n, const Params *p, const char *what, double t);
/* Both dumps at time t (names from vtk_dump_name). */
void vtk_write_dump(const Sim *s, const char *dir, double t);
/* DIR/grains.pvd and DIR/bonds.pvd: ParaView collections of every dump up to
 * time t_last (one animated data set each); nothing when there is none. */
void vtk_write_collections(const Params *p, const char *dir, double t_last, double half_dt);
/* DIR/NAME: CSV header "x_m,y_m,r_m,layer,dx_m,dy_m", one row per grain,
 * dx, dy = position - rest position. */
void snapshot_write(const Sim *s, const char *dir, const char *name);

#endif
