/* timestep.c -- Gershgorin bound of the highest frequency.  See timestep.h. */
#include "integrate/timestep.h"

#include <math.h>
#include <stdlib.h>

#include "core/error.h"

#define Z_MAX_CONTACTS 6

typedef struct { double kN, kS, km, c; } PairStiffness;

/* Row-sum contributions of one pair to grain q (partner p, lever arms aq, ap). */
static void add_pair_rows(const Grains *g, int q, int p, double aq, double ap, PairStiffness k,
                          double *row_t, double *row_r, double *row_c)
{
    const double iq = g->inv_m[q], ip = g->inv_m[p], jq = g->inv_moi[q], jp = g->inv_moi[p];
    *row_t += (k.kN + k.kS) * (iq + sqrt(iq * ip)) + k.kS * (aq * sqrt(iq * jq) + ap * sqrt(iq * jp));
    *row_r += (k.kS * aq * aq + k.km) * jq + fabs(k.kS * aq * ap - k.km) * sqrt(jq * jp)
              + M_SQRT2 * k.kS * aq * (sqrt(jq * iq) + sqrt(jq * ip));
    *row_c += k.c * (iq + sqrt(iq * ip));
}

static double damping_coefficient(const Sim *s, double m_eff, double k)
{
    return s->p.effects_damping ? 2.0 * s->law.damp_ratio * sqrt(m_eff * k) : 0.0;
}

TimestepReport timestep_bound(const Sim *s)
{
    const Grains *g = &s->g;
    const Bonds *b = &s->b;
    double lam_t = 0.0, lam_r = 0.0, lam_c = 0.0, paper = INFINITY;
    for (int q = 0; q < g->n_mobile; q++) {
        double rt = 0.0, rr = 0.0, rc = 0.0;
        int nb = 0;
        for (int e = b->inc.off[q]; e < b->inc.off[q + 1]; e++) {
            const int k = b->inc.ent[e] >> 1, p = b->i[k] == q ? b->j[k] : b->i[k];
            const BondKindParams *kp = &b->kp[b->kind[k]];
            const double L = b->L0[k], aq = L * g->r[q] / (g->r[q] + g->r[p]);
            const double m_eff = 1.0 / (g->inv_m[q] + g->inv_m[p]);
            PairStiffness ps = {kp->kn + kp->kcn, kp->ks + kp->kcs, kp->km, damping_coefficient(s, m_eff, kp->kcn)};
            add_pair_rows(g, q, p, aq, L - aq, ps, &rt, &rr, &rc);
            paper = fmin(paper, sqrt(g->m[q] / ps.kN));
            nb++;
        }
        if (s->p.effects_contacts)
            for (int z = nb; z < Z_MAX_CONTACTS; z++) {
                PairStiffness ps = {s->law.kn, s->law.ks, 0.0, damping_coefficient(s, 0.5 * g->m[q], s->law.kn)};
                add_pair_rows(g, q, q, g->r[q], g->r[q], ps, &rt, &rr, &rc);
            }
        lam_t = fmax(lam_t, rt);
        lam_r = fmax(lam_r, rr);
        lam_c = fmax(lam_c, rc);
    }
    TimestepReport tr;
    tr.dt_trans = lam_t > 0.0 ? 2.0 / sqrt(lam_t) : INFINITY;
    tr.dt_rot = lam_r > 0.0 ? 2.0 / sqrt(lam_r) : INFINITY;
    const double omega = sqrt(fmax(lam_t, lam_r));
    const double xi = omega > 0.0 ? lam_c / (2.0 * omega) : 0.0;
    tr.damping_factor = sqrt(1.0 + xi * xi) - xi;
    tr.dt_crit = fmin(tr.dt_trans, tr.dt_rot) * tr.damping_factor;
    tr.dt_paper = paper;
    DEM_CHECK(isfinite(tr.dt_crit) && tr.dt_crit > 0.0, "no stiffness in the scene: cannot bound the time step");
    return tr;
}
