/* contact.c -- grain-grain contact forces over the potential-contact list.
 *
 * Each potential pair (i < j) gets its force and torques written into the
 * pair arrays (computed once per pair: Newton's third law is exact); grains
 * gather them later (src/integrate/gather.c).  Pairs that do not overlap get
 * zero force and lose their tangential history.
 */
#include "contact.h"

#include "variants.h"

static inline void contact_pairs(Sim *s, const int FRICTION, const int DAMPING, const int ENERGY)
{
    const Grains *g = &s->g;
    Contacts *c = &s->c;
    const ContactLaw *law = &s->law;
    const double dt = s->dt;
#pragma omp for schedule(static)
    for (int k = 0; k < c->n; k++) {
        const int i = c->i[k], j = c->j[k];
        const double dx = g->x[j] - g->x[i], dy = g->y[j] - g->y[i];
        const double rs = g->r[i] + g->r[j];
        const double L2 = dx * dx + dy * dy;
        if (L2 >= rs * rs) {
            /* the pair opened: its tangential spring energy is released */
            if (ENERGY) {
                c->diss[k] += 0.5 * c->ft[k] * c->ft[k] / law->ks;
                c->fdp[k] = 0.0;
            }
            c->ft[k] = 0.0;
            c->px[k] = c->py[k] = c->ti[k] = c->tj[k] = 0.0;
            continue;
        }
        const double L = sqrt(L2), nx = dx / L, ny = dy / L, tx = -ny, ty = nx;
        const double overlap = rs - L;
        const double ai = g->r[i] - 0.5 * overlap, aj = g->r[j] - 0.5 * overlap;
        const double dvx = g->vx[j] - g->vx[i], dvy = g->vy[j] - g->vy[i];
        const double vn = dvx * nx + dvy * ny;
        const double vt = dvx * tx + dvy * ty - g->om[j] * aj - g->om[i] * ai;
        const double m_eff = 1.0 / (g->inv_m[i] + g->inv_m[j]);
        const double fn = contact_force(law, overlap, vn, vt, m_eff, dt, &c->ft[k], ENERGY ? &c->diss[k] : NULL,
                                        ENERGY ? &c->fdp[k] : NULL, FRICTION, DAMPING, ENERGY);
        const double ft = c->ft[k];
        c->px[k] = -fn * nx + ft * tx;
        c->py[k] = -fn * ny + ft * ty;
        c->ti[k] = ai * ft;
        c->tj[k] = aj * ft;
    }
}

STAGE_VARIANTS3(contact_stage, contact_pairs)

typedef struct { const Sim *s; } EnergyCtx;

static double contact_energy_term(const void *ctx, int k)
{
    const Sim *s = ((const EnergyCtx *)ctx)->s;
    const Grains *g = &s->g;
    const Contacts *c = &s->c;
    const int i = c->i[k], j = c->j[k];
    const double dx = g->x[j] - g->x[i], dy = g->y[j] - g->y[i];
    const double overlap = g->r[i] + g->r[j] - sqrt(dx * dx + dy * dy);
    if (overlap <= 0.0) return 0.0;
    return 0.5 * s->law.kn * overlap * overlap + 0.5 * c->ft[k] * c->ft[k] / s->law.ks;
}

double contact_elastic_energy(const Sim *s)
{
    EnergyCtx ctx = {s};
    return det_sum(s->c.n, contact_energy_term, &ctx);
}
