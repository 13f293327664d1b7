/* saw.c -- see saw.h. */
#include "wall/saw.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "bond/bond.h"
#include "contact/contact.h"
#include "core/error.h"
#include "neigh/neigh.h"

double saw_tip(const Sim *s, double t)
{
    const Saw *w = &s->saw;
    double x = s->p.saw_start_x + w->speed * (t > 0.0 ? t : 0.0);
    return x < w->x_stop ? x : w->x_stop;
}

static const double *cut_sort_x;

static int by_cut_x(const void *a, const void *b)
{
    int p = *(const int *)a, q = *(const int *)b;
    if (cut_sort_x[p] != cut_sort_x[q]) return cut_sort_x[p] < cut_sort_x[q] ? -1 : 1;
    return p - q;
}

/* Weak-layer bonds whose segment meets the kerf, sorted by crossing x. */
static void saw_collect_cut_bonds(Sim *s)
{
    Saw *w = &s->saw;
    const Bonds *b = &s->b;
    const Grains *g = &s->g;
    double *xc = dem_malloc((size_t)(b->n ? b->n : 1) * sizeof(double));
    int *list = dem_malloc((size_t)(b->n ? b->n : 1) * sizeof(int)), n = 0;
    const double yc = 0.5 * (w->y_lo + w->y_hi);
    for (int k = 0; k < b->n; k++) {
        if (b->kind[k] == BOND_SLAB) continue;
        double xi = g->x[b->i[k]], yi = g->y[b->i[k]], xj = g->x[b->j[k]], yj = g->y[b->j[k]];
        if (fmax(yi, yj) < w->y_lo || fmin(yi, yj) > w->y_hi) continue;
        double f = fabs(yj - yi) > 1e-12 ? (yc - yi) / (yj - yi) : 0.5;
        f = fmin(1.0, fmax(0.0, f));
        xc[k] = xi + f * (xj - xi);
        list[n++] = k;
    }
    cut_sort_x = xc;
    qsort(list, (size_t)n, sizeof(int), by_cut_x);
    w->n_cut = n;
    w->next_cut = 0;
    w->cut_bond = list;
    w->cut_x = dem_malloc((size_t)(n ? n : 1) * sizeof(double));
    for (int m = 0; m < n; m++) w->cut_x[m] = xc[list[m]];
    free(xc);
}

void saw_init(Sim *s)
{
    Saw *w = &s->saw;
    const Params *p = &s->p;
    memset(w, 0, sizeof *w);
    w->mode = p->saw_mode;
    w->speed = p->saw_speed;
    w->x_stop = p->saw_stop_x;
    w->length = p->saw_blade_length;
    const double yc = p->saw_height_fraction * (s->wl_y1 - s->wl_y0) + s->wl_y0;
    w->y_lo = yc - 0.5 * p->saw_thickness;
    w->y_hi = yc + 0.5 * p->saw_thickness;
    w->x_tip = saw_tip(s, 0.0);
    if (!p->effects_saw) return;
    if (w->mode == SAW_BLADE) {
        double **dbl[] = {&w->ft, &w->fdp, &w->bfx, &w->bfy, &w->btq};
        for (size_t k = 0; k < sizeof dbl / sizeof dbl[0]; k++) *dbl[k] = dem_calloc((size_t)s->g.n, sizeof(double));
        w->bhit = dem_calloc((size_t)s->g.n, 1);
    }
    else saw_collect_cut_bonds(s);
}

void saw_free(Saw *w)
{
    void *all[] = {w->ft, w->fdp, w->bfx, w->bfy, w->btq, w->bhit};
    for (size_t k = 0; k < sizeof all / sizeof all[0]; k++) free(all[k]);
    free(w->cut_bond);
    free(w->cut_x);
    memset(w, 0, sizeof *w);
}

/* Closest point of the blade rectangle to (x, y); returns the overlap of a
 * grain of radius r there (<= 0: no contact) and the unit normal grain->blade. */
static double blade_overlap(const Saw *w, double x, double y, double r, double *nx, double *ny)
{
    const double xl = w->x_tip - w->length, xr = w->x_tip;
    const double cx = fmin(xr, fmax(xl, x)), cy = fmin(w->y_hi, fmax(w->y_lo, y));
    const double dx = cx - x, dy = cy - y, d = hypot(dx, dy);
    if (d > 0.0) {
        *nx = dx / d;
        *ny = dy / d;
        return r - d;
    }
    /* centre inside the blade: push out through the nearest face */
    const double pen[4] = {x - xl, xr - x, y - w->y_lo, w->y_hi - y};
    const double dir[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
    int best = 0;
    for (int k = 1; k < 4; k++) if (pen[k] < pen[best]) best = k;
    *nx = dir[best][0];
    *ny = dir[best][1];
    return r + pen[best];
}

/* Blade contact on grain q, force and torque left for the gather (which adds
 * them after the pair forces, as a kick would); returns the force on the
 * grain along x (N). */
static inline double blade_grain(Sim *s, int q, double v_wall, const int FRICTION, const int DAMPING)
{
    const Grains *g = &s->g;
    Saw *w = &s->saw;
    double nx, ny;
    const double overlap = blade_overlap(w, g->x[q], g->y[q], g->r[q], &nx, &ny);
    if (overlap <= 0.0) {
        w->diss += 0.5 * w->ft[q] * w->ft[q] / s->law.ks; /* released as the contact opens */
        w->ft[q] = w->fdp[q] = 0.0;
        return 0.0;
    }
    const double tx = -ny, ty = nx, ai = g->r[q] - 0.5 * overlap;
    const double dvx = v_wall - g->vx[q], dvy = -g->vy[q];
    const double vn = dvx * nx + dvy * ny, vt = dvx * tx + dvy * ty - g->om[q] * ai;
    /* the blade is serial and small: its energy terms are always kept */
    const double fn = contact_force(&s->law, overlap, vn, vt, g->m[q], s->dt, &w->ft[q], &w->diss, &w->fdp[q], FRICTION,
                                    DAMPING, 1);
    const double fx = -fn * nx + w->ft[q] * tx;
    w->elastic += 0.5 * s->law.kn * overlap * overlap + 0.5 * w->ft[q] * w->ft[q] / s->law.ks;
    w->bfx[q] = fx;
    w->bfy[q] = -fn * ny + w->ft[q] * ty;
    w->btq[q] = ai * w->ft[q];
    w->bhit[q] = 1;
    return fx;
}

/* Serial scan of the cells under the blade, in cell order: each grain once. */
static inline void blade_stage(Sim *s, const int FRICTION)
{
    Saw *w = &s->saw;
    const Cells *c = &s->cells;
    const Grains *g = &s->g;
    if (w->withdrawn) return;
    const double tip = saw_tip(s, s->t + s->dt), tip_old = w->x_tip;
    const double v_wall = tip < w->x_stop ? w->speed : 0.0;
    w->x_tip = tip;
    const double reach = c->size;
    const int c0 = cells_index(c, w->x_tip - w->length - reach, w->y_lo - reach);
    const int c1 = cells_index(c, w->x_tip + reach, w->y_hi + reach);
    const int x0 = c0 % c->nx, y0 = c0 / c->nx, x1 = c1 % c->nx, y1 = c1 / c->nx;
    double fx = 0.0;
    w->elastic = 0.0;
    for (int cy = y0; cy <= y1; cy++)
        for (int cx = x0; cx <= x1; cx++) {
            const int cell = cy * c->nx + cx;
            for (int m = c->start[cell]; m < c->start[cell + 1]; m++) {
                const int q = c->idx[m];
                if (q < g->n_mobile && g->layer[q] == LAYER_WL) fx += blade_grain(s, q, v_wall, FRICTION, s->p.effects_damping);
            }
        }
    /* work on the grains over the blade's step: trapezoid in the total force,
     * second order like the Verlet step (a rectangle rule is 1 % off at dt 0.5) */
    w->work += 0.5 * (w->fx_grains + fx) * (tip - tip_old);
    w->fx_grains = fx;
    w->fx_total = -fx;
}

void saw_withdraw(Sim *s)
{
    Saw *w = &s->saw;
    if (w->withdrawn) return;
    w->x_stop = w->x_tip;
    w->withdrawn = 1;
    if (w->mode != SAW_BLADE || !w->ft) return;
    /* the blade leaves the kerf: its contact springs let go of the grains */
    w->diss += w->elastic;
    w->elastic = w->fx_grains = w->fx_total = 0.0;
    for (int q = 0; q < s->g.n; q++) w->ft[q] = w->fdp[q] = 0.0;
}

/* The blade's contacts of this step (before the gather). */
void saw_blade(Sim *s)
{
    if (s->p.effects_friction) blade_stage(s, 1);
    else blade_stage(s, 0);
}

int saw_cut_due(const Sim *s, double t)
{
    const Saw *w = &s->saw;
    return w->next_cut < w->n_cut && w->cut_x[w->next_cut] <= saw_tip(s, t + s->dt);
}

void saw_cut(Sim *s)
{
    Saw *w = &s->saw;
    w->x_tip = saw_tip(s, s->t + s->dt);
    while (w->next_cut < w->n_cut && w->cut_x[w->next_cut] <= w->x_tip) {
        const int k = w->cut_bond[w->next_cut++];
        bond_break(s, k, BREAK_SAW);
    }
}
