/* arrest.c -- see arrest.h.  Fracture arrest: finds the slab's tensile crack
 * in a grid of bond break times and reports the propagation distance l*
 * (paper Sect. 3.2.2, 3.4: l* from the left wall to where the tensile crack
 * opens at the slab surface; END when no slab fracture occurs).
 * Reads its input only; no simulation state.
 *
 * Grid: ng = nx - 1 column gaps per row, t_break[iy * ng + ix] the break time
 * of the horizontal bond between columns ix and ix+1 of row iy; row ny-1 is
 * the top surface, row 0 the bottom of the slab.
 *
 * Rules:
 *   broken     a bond is broken iff its break time is finite (INFINITY is
 *              intact; NaN is treated as intact).
 *   depth      a crack must run through n_need = ceil(depth_fraction * ny - 1e-9)
 *              rows counting the top row, clamped to [1, ny] (the 1e-9 keeps
 *              e.g. 0.8 of 10 rows at 8 despite rounding); it must therefore
 *              reach row ny - n_need.  depth_fraction = 0 needs the top bond only.
 *   path       from a broken top bond (ny-1, ix) a path takes one broken bond
 *              in each row ny-2, ny-3, ..., ny-n_need in turn, the column gap
 *              of each within one of the previous row's (|ix' - ix| <= 1).
 *              This is the depth-first search downward from the top bond; it
 *              is evaluated for all top bonds at once, row by row upward from
 *              row ny-n_need: reach(iy, ix) = broken(iy, ix) and (iy == ny-n_need
 *              or reach(iy-1, ix-1 .. ix+1)).  The break times below the top
 *              play no part, only whether the bonds broke.
 *   crack      a broken top bond with such a path.  n_cracks counts them; two
 *              adjacent broken top bonds over one path count as two.
 *   reported   the crack whose top bond broke first (ties: the smaller ix):
 *              column = its ix, l_star = x0 + (ix + 0.5) * pitch (the top
 *              bond's midpoint), t_fracture = its top break time; outcome SF.
 *   END        no crack: outcome END, l_star = t_fracture = NAN, column = -1,
 *              n_cracks = 0 (also for nx = 1: no gaps, no bonds).
 *   invalid    nx < 1, ny < 1, t_break NULL while there are bonds,
 *              depth_fraction outside [0, 1] or NaN, x0 not finite, pitch not
 *              finite and > 0: END as above but n_cracks = -1.
 * Cost O(nx ny) time, 2 (nx - 1) bytes of scratch.
 */
#include "analysis/arrest.h"

#include <math.h>
#include <stddef.h>
#include <stdlib.h>

#include "core/error.h"

#define ARREST_ROW_EPS 1e-9

static Arrest arrest_none(int n_cracks)
{
    Arrest a = {ARREST_END, NAN, NAN, -1, n_cracks};
    return a;
}

static int arrest_valid(const double *t_break, int nx, int ny, double x0, double pitch, double depth_fraction)
{
    if (nx < 1 || ny < 1) return 0;
    if (!t_break && nx > 1) return 0;
    if (!(depth_fraction >= 0.0 && depth_fraction <= 1.0)) return 0;
    return isfinite(x0) && isfinite(pitch) && pitch > 0.0;
}

static int arrest_rows_needed(int ny, double depth_fraction)
{
    double n = ceil(depth_fraction * ny - ARREST_ROW_EPS);
    if (n < 1.0) return 1;
    return n > ny ? ny : (int)n;
}

static unsigned char arrest_broken(const double *row, int ix) { return isfinite(row[ix]) ? 1 : 0; }

/* One row up: next[ix] = broken here and a reachable gap within one column below. */
static void arrest_step_up(const double *row, int ng, const unsigned char *below, unsigned char *next)
{
    for (int ix = 0; ix < ng; ix++) {
        int linked = below[ix] || (ix > 0 && below[ix - 1]) || (ix + 1 < ng && below[ix + 1]);
        next[ix] = (unsigned char)(linked && arrest_broken(row, ix));
    }
}

/* Marks in the returned buffer (one of a, b) the top-row gaps from which a
 * path of broken bonds reaches row ny - n_need. */
static unsigned char *arrest_reach(const double *t_break, int ng, int ny, int n_need, unsigned char *a,
                                   unsigned char *b)
{
    int iy0 = ny - n_need;
    const double *row = t_break + (size_t)iy0 * (size_t)ng;
    for (int ix = 0; ix < ng; ix++) a[ix] = arrest_broken(row, ix);
    for (int iy = iy0 + 1; iy < ny; iy++) {
        arrest_step_up(t_break + (size_t)iy * (size_t)ng, ng, a, b);
        unsigned char *tmp = a;
        a = b;
        b = tmp;
    }
    return a;
}

/* Among the marked top gaps: the count, and the first to break (ties: smallest ix). */
static Arrest arrest_pick(const double *top, const unsigned char *reach, int ng, double x0, double pitch)
{
    Arrest a = arrest_none(0);
    for (int ix = 0; ix < ng; ix++) {
        if (!reach[ix]) continue;
        if (a.n_cracks++ == 0 || top[ix] < a.t_fracture) {
            a.column = ix;
            a.t_fracture = top[ix];
        }
    }
    if (a.n_cracks == 0) return a;
    a.outcome = ARREST_SF;
    a.l_star = x0 + (a.column + 0.5) * pitch;
    return a;
}

Arrest arrest_detect(const double *t_break, int nx, int ny, double x0, double pitch, double depth_fraction)
{
    if (!arrest_valid(t_break, nx, ny, x0, pitch, depth_fraction)) return arrest_none(-1);
    int ng = nx - 1;
    if (ng == 0) return arrest_none(0);
    unsigned char *buf = dem_malloc(2 * (size_t)ng);
    int n_need = arrest_rows_needed(ny, depth_fraction);
    const unsigned char *reach = arrest_reach(t_break, ng, ny, n_need, buf, buf + ng);
    Arrest a = arrest_pick(t_break + (size_t)(ny - 1) * (size_t)ng, reach, ng, x0, pitch);
    free(buf);
    return a;
}
