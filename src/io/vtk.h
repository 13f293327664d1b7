/* vtk.h -- the visual outputs of one moment of a run (a Frame): VTK XML
 * PolyData of the grains and of the bonds for ParaView, their .pvd
 * collections, and the grain snapshot CSV for gnuplot (paper Fig. 7).
 * All written atomically (atomic.h).
 *
 * Sign convention, the same in every file and figure of a run: dy is the
 * displacement toward the substratum (slope-normal), positive when the slab
 * drops, as markers.csv and the field measure it; dx is the displacement
 * along the column (+x, downslope on a slope).  Both from the rest position
 * after settling.
 */
#ifndef SNOWDEM_VTK_H
#define SNOWDEM_VTK_H

#include <stddef.h>
#include <stdint.h>

#include "core/sim.h"

/* The state a frame's files show, at time t: the live arrays of the Sim or a
 * copy taken earlier (src/run/frames.h).  The static data (radii, layers,
 * rest positions, bond pairs and kinds, break times) come from the Sim. */
typedef struct {
    double t;               /* s */
    long step;
    const double *x, *y, *vx, *vy, *om;       /* grains: m, m/s, rad/s */
    const double *sxx, *syy, *sxy;            /* Love stress per grain (Pa, tension > 0); NULL: not measured */
    const uint8_t *intact, *mode;             /* bonds: 1/0, enum BreakMode */
    const double *fn, *fs, *mom;              /* bond forces (N) and moment (N m) */
} Frame;

/* The Sim's current state as a frame; stress arrays may be NULL. */
Frame frame_of_sim(const Sim *s, const double *sxx, const double *syy, const double *sxy);

/* DIR/NAME (.vtp): one vertex per grain at its centre.  Point data: id,
 * radius_m, layer (codes in the file), velocity_m_s, angular_velocity_rad_s,
 * dx_m, dy_m (the convention above), love_stress_pa (symmetric tensor XX YY
 * ZZ XY YZ XZ, in-plane only: ZZ = YZ = XZ = 0; absent without stress). */
void vtk_write_grains(const Sim *s, const Frame *f, const char *dir, const char *name);
/* DIR/NAME (.vtp): the grain centres as points, one line cell per bond
 * (broken ones included).  Cell data: state (0 intact, else the break mode;
 * codes in the file), kind (codes in the file), normal_force_n (tension > 0),
 * shear_force_n, moment_n_m, break_time_s (NaN while intact). */
void vtk_write_bonds(const Sim *s, const Frame *f, const char *dir, const char *name);
/* DIR/NAME (.pvd): a ParaView collection of n datasets (files[k] at times t[k],
 * ascending), one animated data set. */
void vtk_write_collection(const char *dir, const char *name, const double *t, const char *const *files, int n);
/* DIR/NAME: CSV header "x_m,y_m,r_m,layer,dx_m,dy_m", one row per grain
 * (layer: enum Layer; dx, dy: the convention above). */
void snapshot_write(const Sim *s, const Frame *f, const char *dir, const char *name);

#endif
