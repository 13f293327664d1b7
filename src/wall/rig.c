/* rig.c -- see rig.h. */
#include "wall/rig.h"

#include <stdlib.h>
#include <string.h>

#include "core/error.h"

int rig_add(Sim *s, const int *grains, int n, double vx, double vy)
{
    DEM_CHECK(s->n_rigs < MAX_RIGS, "at most %d plates", MAX_RIGS);
    Rig *r = &s->rig[s->n_rigs];
    r->n = n;
    r->grain = dem_malloc((size_t)(n ? n : 1) * sizeof(int));
    memcpy(r->grain, grains, (size_t)n * sizeof(int));
    for (int k = 0; k < n; k++) DEM_CHECK(grains[k] >= s->g.n_mobile, "plate grain %d is not fixed", grains[k]);
    r->vx = vx;
    r->vy = vy;
    return s->n_rigs++;
}

void rig_free(Sim *s)
{
    for (int k = 0; k < s->n_rigs; k++) free(s->rig[k].grain);
    memset(s->rig, 0, sizeof s->rig);
    s->n_rigs = 0;
}

void rig_move(Sim *s)
{
    for (int k = 0; k < s->n_rigs; k++) {
        const Rig *r = &s->rig[k];
        for (int m = 0; m < r->n; m++) {
            const int q = r->grain[m];
            s->g.vx[q] = r->vx; /* the pair kernels see the plate's velocity */
            s->g.vy[q] = r->vy;
            s->g.x[q] += r->vx * s->dt;
            s->g.y[q] += r->vy * s->dt;
        }
    }
}

/* Sum of one incidence list's pair forces on grain q (side decides the sign). */
static void add_incident(const Incidence *inc, const double *px, const double *py, int q, double *fx, double *fy)
{
    if (!inc->off) return;
    for (int e = inc->off[q]; e < inc->off[q + 1]; e++) {
        const int k = inc->ent[e] >> 1, sign = (inc->ent[e] & 1) ? -1 : 1;
        *fx += sign * px[k];
        *fy += sign * py[k];
    }
}

void rig_force(const Sim *s, int k, double *fx, double *fy)
{
    *fx = *fy = 0.0;
    const Rig *r = &s->rig[k];
    for (int m = 0; m < r->n; m++) {
        add_incident(&s->b.inc, s->b.px, s->b.py, r->grain[m], fx, fy);
        add_incident(&s->c.inc, s->c.px, s->c.py, r->grain[m], fx, fy);
    }
}
