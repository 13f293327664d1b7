/* contact.c -- grain-grain contact forces over the potential-contact list.
 *
 * Each potential pair (i < j) gets its force and torques written into the
 * pair arrays (computed once per pair: Newton's third law is exact); grains
 * gather them later (src/integrate/integrate.c).  Pairs that do not overlap get
 * zero force and lose their tangential history.
 */
#include "contact/contact.h"

#include "core/simd.h"
#include "core/team.h"
#include "core/variants.h"

/* The arrays one contact lane reads and writes. */
typedef struct {
    const int *restrict ci, *restrict cj;
    const double *restrict x, *restrict y, *restrict vx, *restrict vy, *restrict om, *restrict r, *restrict inv_m;
    double *restrict ft, *restrict diss, *restrict fdp;
    double *restrict px, *restrict py, *restrict ti, *restrict tj;
} ContactArrays;

/* One potential contact: straight-line code with selects, so that the loop
 * vectorises; an open pair (no overlap) computes the touching case too and
 * keeps none of it.  Formulas and their order are those of the branch-wise
 * version (git history), so the bits are the same. */
SIMD_INLINE void contact_lane(const ContactArrays *a, const ContactLaw *law, double dt, int k, const int FRICTION,
                              const int DAMPING, const int ENERGY)
{
    const int i = a->ci[k], j = a->cj[k];
    const double dx = a->x[j] - a->x[i], dy = a->y[j] - a->y[i];
    const double rs = a->r[i] + a->r[j];
    const double L2 = dx * dx + dy * dy;
    const int open = L2 >= rs * rs;
    const double L = sqrt(L2), nx = dx / L, ny = dy / L, tx = -ny, ty = nx;
    const double overlap = rs - L;
    const double ai = a->r[i] - 0.5 * overlap, aj = a->r[j] - 0.5 * overlap;
    const double dvx = a->vx[j] - a->vx[i], dvy = a->vy[j] - a->vy[i];
    const double vn = dvx * nx + dvy * ny;
    const double vt = dvx * tx + dvy * ty - a->om[j] * aj - a->om[i] * ai;
    const double m_eff = 1.0 / (a->inv_m[i] + a->inv_m[j]);
    const double ft_old = a->ft[k], diss_old = ENERGY ? a->diss[k] : 0.0, fdp_old = ENERGY ? a->fdp[k] : 0.0;
    double ft = ft_old, diss = diss_old, fdp = fdp_old;
    const double fn = contact_force(law, overlap, vn, vt, m_eff, dt, &ft, &diss, &fdp, FRICTION, DAMPING, ENERGY);
    if (ENERGY) {
        /* an opening pair releases its tangential spring energy */
        a->diss[k] = open ? diss_old + 0.5 * ft_old * ft_old / law->ks : diss;
        a->fdp[k] = open ? 0.0 : fdp;
    }
    a->ft[k] = open ? 0.0 : ft;
    a->px[k] = open ? 0.0 : -fn * nx + ft * tx;
    a->py[k] = open ? 0.0 : -fn * ny + ft * ty;
    a->ti[k] = open ? 0.0 : ai * ft;
    a->tj[k] = open ? 0.0 : aj * ft;
}

/* Each thread runs its static share (team.h) as one vector loop; SIMD = 0
 * is the scalar path (simd.h).  No barrier at the end. */
SIMD_INLINE void contact_pairs(Sim *s, const int SIMD, const int FRICTION, const int DAMPING, const int ENERGY)
{
    const Grains *g = &s->g;
    Contacts *c = &s->c;
    const ContactLaw law = s->law;
    const double dt = s->dt;
    const ContactArrays a = {c->i, c->j, g->x, g->y, g->vx, g->vy, g->om, g->r, g->inv_m,
                             c->ft, c->diss, c->fdp, c->px, c->py, c->ti, c->tj};
    int lo, hi;
    team_share(0, c->n, &lo, &hi);
    SIMD_FOR(SIMD, k, lo, hi, , contact_lane(&a, &law, dt, k, FRICTION, DAMPING, ENERGY));
}

STAGE_VARIANTS3_SIMD(contact_stage, contact_pairs)

/* Elastic energy of the contact springs, terms [lo, hi) (TERMS_PATHS). */
SIMD_INLINE void contact_energy_block(const void *ctx, int lo, int hi, double *out, const int SIMD)
{
    const Sim *s = ctx;
    const Grains *g = &s->g;
    const Contacts *c = &s->c;
    const double kn = s->law.kn, ks = s->law.ks;
    const int *restrict ci = c->i, *restrict cj = c->j;
    const double *restrict x = g->x, *restrict y = g->y, *restrict r = g->r, *restrict ft = c->ft;
    SIMD_FOR(SIMD, k, lo, hi, , const int i = ci[k]; const int j = cj[k];
             const double dx = x[j] - x[i]; const double dy = y[j] - y[i];
             const double overlap = r[i] + r[j] - sqrt(dx * dx + dy * dy);
             out[k - lo] = overlap <= 0.0 ? 0.0 : 0.5 * kn * overlap * overlap + 0.5 * ft[k] * ft[k] / ks);
}
TERMS_PATHS(contact_energy_terms, contact_energy_block)

double contact_elastic_energy(const Sim *s) { return det_sum_blocks(s->c.n, contact_energy_terms, s); }
