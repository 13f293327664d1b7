/* love.c -- Love-homogenised stress per grain, the slab's surface maximum of
 * sigma_xx and maps of sigma_xx on a grid (paper Sect. 3.4, Fig. 14;
 * docs/MODEL.md section 13).  See love.h for the API.
 *
 * Owns: the per-grain stress formula, the choice of the grain volume, the
 * surface maximum, and the map file (CSV x_m,y_m,sxx_pa).  Reads the Sim and
 * never writes it.
 *
 * Formula (Love / Weber, Cambou and Jean 2001), for grain q:
 *     sigma_ab(q) = (1/V_q) sum_c f_a^c l_b^c,      a, b in {x, y}
 * over the bonds and contacts incident to q.  f^c is the pair's force on q:
 * the stored pair force (px, py) when q is pair.i, its opposite when q is
 * pair.j.  l^c is the branch vector from q's centre to the contact point,
 * +a_i n for pair.i and -a_j n for pair.j, with n the unit vector from i to j
 * recomputed from the current positions and
 *     bonds:    a_i = L r_i / (r_i + r_j),  a_j = L - a_i   (src/bond/bond.c)
 *     contacts: a_i = r_i - delta/2,        a_j = r_j - delta/2
 * (L centre distance, delta = r_i + r_j - L the overlap; src/contact/contact.c).
 * The two signs cancel, so either side contributes f_pair (x) a_side n.
 * Intact bonds carry their contact springs in their own pair force and are
 * never in the contact list, so nothing is counted twice.
 *
 * Sign: tension positive.  A bond stretched along x pulls pair.i toward j,
 * f = +F x, l = +a_i x, so f_x l_x > 0.
 *
 * Symmetry: the dyadic sum is not symmetric when the grain is not in moment
 * equilibrium (bond moments, shear forces during dynamics); we report the
 * symmetric part sxy = (sigma_xy + sigma_yx) / 2.
 *
 * Volume: V_q = pi r_q^2 d / (1 - n_layer), the grain's share of the bulk of
 * its layer; n_layer is s->porosity_wl for weak-layer grains and
 * s->porosity_slab for all others (slab; mobile rig grains).  For the slab's
 * square packing, n = 1 - pi/4 and V_q = (2 r)^2 d, the lattice cell.  Grains
 * near free surfaces or cracks have fewer neighbours and show less stress
 * (edge grains of a uniaxially strained bar: half the interior value).
 *
 * Determinism: each grain is summed by one thread in its incidence order
 * (orphaned `omp for`, no atomics), so the result does not depend on the
 * number of threads.
 *
 * Maps: the per-grain sigma_xx of the slab lattice grains, placed at their
 * reference lattice positions (x0 + ix pitch, y0 + iy pitch), is interpolated
 * bilinearly (GSL interp2d) on a regular grid spanning the lattice.
 */
#include "analysis/love.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include <gsl/gsl_interp2d.h>

#include "core/error.h"
#include "io/atomic.h"
#include "io/outputs.h"

/* ---- per-grain stress -------------------------------------------------------- */

/* Porosity of the layer of grain q. */
static double love_porosity(const Sim *s, int q)
{
    return s->g.layer[q] == LAYER_WL ? s->porosity_wl : s->porosity_slab;
}

/* V_q = pi r^2 d / (1 - n_layer) (m^3). */
static double love_volume(const Sim *s, int q)
{
    const double r = s->g.r[q];
    return M_PI * r * r * s->depth / (1.0 - love_porosity(s, q));
}

/* Distance from the centre of the grain on SIDE (0: pair.i, 1: pair.j) to
 * the contact point; BOND literal at each call site (core/variants.h). */
static inline double love_arm(const Grains *g, int i, int j, double L, int side, const int BOND)
{
    if (BOND) {
        const double ai = L * g->r[i] / (g->r[i] + g->r[j]);
        return side ? L - ai : ai;
    }
    const double half_overlap = 0.5 * (g->r[i] + g->r[j] - L);
    return (side ? g->r[j] : g->r[i]) - half_overlap;
}

/* Adds sum f (x) l of the pairs incident to q (one pair table) to m[xx, xy, yx, yy]. */
static inline void love_pairs(const Grains *g, const Incidence *inc, const int *pi, const int *pj,
                              const double *px, const double *py, int q, const int BOND, double m[4])
{
    if (!inc->off) return;
    for (int e = inc->off[q]; e < inc->off[q + 1]; e++) {
        const int k = inc->ent[e] >> 1, side = inc->ent[e] & 1;
        const double fx = px[k], fy = py[k];
        if (fx == 0.0 && fy == 0.0) continue; /* broken bond, open contact */
        const int i = pi[k], j = pj[k];
        const double dx = g->x[j] - g->x[i], dy = g->y[j] - g->y[i];
        const double L = sqrt(dx * dx + dy * dy);
        /* (+-f) (x) (+-a n): the side signs cancel */
        const double a = love_arm(g, i, j, L, side, BOND) / L;
        m[0] += fx * a * dx;
        m[1] += fx * a * dy;
        m[2] += fy * a * dx;
        m[3] += fy * a * dy;
    }
}

void love_stress(const Sim *s, double *sxx, double *syy, double *sxy)
{
    const Grains *g = &s->g;
    const Bonds *b = &s->b;
    const Contacts *c = &s->c;
#pragma omp for schedule(static)
    for (int q = 0; q < g->n; q++) {
        double m[4] = {0.0, 0.0, 0.0, 0.0};
        if (q < g->n_mobile) { /* fixed grains: reported as 0 */
            love_pairs(g, &b->inc, b->i, b->j, b->px, b->py, q, 1, m);
            love_pairs(g, &c->inc, c->i, c->j, c->px, c->py, q, 0, m);
        }
        const double inv_v = 1.0 / love_volume(s, q);
        sxx[q] = m[0] * inv_v;
        syy[q] = m[3] * inv_v;
        sxy[q] = 0.5 * (m[1] + m[2]) * inv_v;
    }
}

/* ---- surface maximum ---------------------------------------------------------- */

/* sigma_xx at the slab's surface above lattice column ix: the top row's grain
 * centres lie r below the surface and a grain's Love stress is the mean over
 * its cell, so the surface value is extrapolated linearly through the two top
 * rows (half a row pitch beyond the top row).  The paper reads sigma_xx^m "at
 * the top surface of the slab" (Sect. 3.4); for pure bending of a D = 20 cm
 * slab of r = 1 cm grains the top row alone reads 0.9 of it.  A slab of one
 * row has no gradient to extrapolate: its row is its surface. */
double love_surface_sxx(const SlabLattice *lt, const double *sxx, int ix)
{
    const double top = sxx[lt->grain[(lt->ny - 1) * lt->nx + ix]];
    if (lt->ny < 2) return top;
    const double below = sxx[lt->grain[(lt->ny - 2) * lt->nx + ix]];
    return top + 0.5 * (top - below);
}

/* x is the column's reference lattice x, the coordinate of markers and crack
 * tips.  Ties: the smallest x wins.  NAN (and *x_at = NAN) when no column
 * qualifies or the scene has no lattice. */
double love_surface_max(const Sim *s, const double *sxx, double x_from, double *x_at)
{
    const SlabLattice *lt = &s->lattice;
    double best = NAN, x_best = NAN;
    for (int ix = 0; lt->grain && ix < lt->nx; ix++) {
        const double x = lt->x0 + ix * lt->pitch;
        if (x < x_from) continue;
        const double v = love_surface_sxx(lt, sxx, ix);
        if (!(isnan(best) || v > best)) continue;
        best = v;
        x_best = x;
    }
    if (x_at) *x_at = x_best;
    return best;
}

/* ---- maps ------------------------------------------------------------------------ */

/* One axis of the interpolation table: the n lattice coordinates, or for a
 * single row/column two nodes pitch/2 either side (constant across it). */
static int love_axis(double origin, double pitch, int n, double *a)
{
    if (n == 1) {
        a[0] = origin - 0.5 * pitch;
        a[1] = origin + 0.5 * pitch;
        return 2;
    }
    for (int k = 0; k < n; k++) a[k] = origin + k * pitch;
    return n;
}

/* Bilinear interpolant of sxx over the lattice; axes and table in *xa, *ya, *za. */
static gsl_interp2d *love_table(const SlabLattice *lt, const double *sxx, double **xa, double **ya, double **za,
                                int *nxa, int *nya)
{
    *xa = dem_malloc((size_t)(lt->nx + 1) * sizeof(double));
    *ya = dem_malloc((size_t)(lt->ny + 1) * sizeof(double));
    *nxa = love_axis(lt->x0, lt->pitch, lt->nx, *xa);
    *nya = love_axis(lt->y0, lt->pitch, lt->ny, *ya);
    *za = dem_malloc((size_t)*nxa * (size_t)*nya * sizeof(double));
    gsl_interp2d *ip = gsl_interp2d_alloc(gsl_interp2d_bilinear, (size_t)*nxa, (size_t)*nya);
    DEM_CHECK(ip, "love: cannot allocate the interpolation table");
    for (int iy = 0; iy < *nya; iy++)
        for (int ix = 0; ix < *nxa; ix++) {
            const int lx = ix < lt->nx ? ix : lt->nx - 1, ly = iy < lt->ny ? iy : lt->ny - 1;
            gsl_interp2d_set(ip, *za, (size_t)ix, (size_t)iy, sxx[lt->grain[ly * lt->nx + lx]]);
        }
    gsl_interp2d_init(ip, *xa, *ya, *za, (size_t)*nxa, (size_t)*nya);
    return ip;
}

/* Points of a grid axis over [origin, origin + span]: spacing <= dx, both ends on it. */
static int love_grid_count(double span, double dx)
{
    return span > 0.0 ? (int)ceil(span / dx - 1e-9) + 1 : 1;
}

static double love_grid_coord(double origin, double span, int n, int k)
{
    return n > 1 ? origin + span * k / (n - 1) : origin;
}

/* Rows with y outer, x inner: one block per grid row (x increasing), blocks
 * (y increasing) separated by one blank line, as gnuplot's pm3d reads them. */
static void love_rows(FILE *f, const SlabLattice *lt, gsl_interp2d *ip, const double *xa, const double *ya,
                      const double *za, double dx_grid)
{
    const double span_x = (lt->nx - 1) * lt->pitch, span_y = (lt->ny - 1) * lt->pitch;
    const int ngx = love_grid_count(span_x, dx_grid), ngy = love_grid_count(span_y, dx_grid);
    gsl_interp_accel *ax = gsl_interp_accel_alloc(), *ay = gsl_interp_accel_alloc();
    DEM_CHECK(ax && ay, "love: cannot allocate interpolation accelerators");
    out_csv_header(f, OG_stress_map);
    for (int jy = 0; jy < ngy; jy++) {
        const double y = love_grid_coord(lt->y0, span_y, ngy, jy);
        if (jy) fputc('\n', f);
        for (int jx = 0; jx < ngx; jx++) {
            const double x = love_grid_coord(lt->x0, span_x, ngx, jx);
            const double v = gsl_interp2d_eval_extrap(ip, xa, ya, za, x, y, ax, ay);
            fprintf(f, "%.9g,%.9g,%.9g\n", x, y, v);
        }
    }
    gsl_interp_accel_free(ax);
    gsl_interp_accel_free(ay);
}

void love_write_map(const Sim *s, const double *sxx, double dx_grid, const char *dir, const char *name)
{
    const SlabLattice *lt = &s->lattice;
    DEM_CHECK(lt->grain && lt->nx > 0 && lt->ny > 0, "love: the scene has no slab lattice to map");
    DEM_CHECK(dx_grid > 0.0, "love: map grid spacing must be > 0 (got %g)", dx_grid);
    double *xa, *ya, *za;
    int nxa, nya;
    gsl_interp2d *ip = love_table(lt, sxx, &xa, &ya, &za, &nxa, &nya);
    DEM_CHECK(make_dirs(dir) == 0, "love: cannot create directory '%s'", dir);
    AtomicFile af;
    FILE *f = atomic_open(&af, dir, name);
    love_rows(f, lt, ip, xa, ya, za, dx_grid);
    atomic_commit(&af);
    gsl_interp2d_free(ip);
    free(xa);
    free(ya);
    free(za);
}
