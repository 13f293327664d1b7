/* bond.c -- parallel-bond table, bond force kernel, two-phase breakage.  See bond.h. */
#include "bond.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "error.h"
#include "grains.h"
#include "variants.h"

void bonds_alloc(Bonds *b, int cap)
{
    memset(b, 0, sizeof *b);
    size_t n = (size_t)(cap > 0 ? cap : 1);
    b->i = dem_calloc(n, sizeof(int));
    b->j = dem_calloc(n, sizeof(int));
    b->kind = dem_calloc(n, 1);
    b->intact = dem_calloc(n, 1);
    b->mode = dem_calloc(n, 1);
    b->flag = dem_calloc(n, 1);
    b->handover = dem_calloc(n, 1);
    double **dbl[] = {&b->L0, &b->fn, &b->fs, &b->mom, &b->cfs, &b->umax, &b->t_break, &b->px, &b->py, &b->ti, &b->tj, &b->diss, &b->fdp};
    for (size_t k = 0; k < sizeof dbl / sizeof dbl[0]; k++) *dbl[k] = dem_calloc(n, sizeof(double));
}

void bonds_free(Bonds *b)
{
    void *all[] = {b->i, b->j, b->kind, b->intact, b->mode, b->flag, b->handover, b->L0, b->fn, b->fs,
                   b->mom, b->cfs, b->umax, b->t_break, b->px, b->py, b->ti, b->tj, b->log, b->diss, b->fdp};
    for (size_t k = 0; k < sizeof all / sizeof all[0]; k++) free(all[k]);
    incidence_free(&b->inc);
    memset(b, 0, sizeof *b);
}

int bonds_add(Bonds *b, const Grains *g, int a, int c, int kind)
{
    int k = b->n++;
    int lo = a < c ? a : c, hi = a < c ? c : a;
    b->i[k] = lo;
    b->j[k] = hi;
    b->kind[k] = (uint8_t)kind;
    b->intact[k] = 1;
    b->L0[k] = hypot(g->x[hi] - g->x[lo], g->y[hi] - g->y[lo]);
    return k;
}

static const Bonds *order_ctx;
static const int *order_breakable;

/* Unbreakable kinds first; inside each part by (i, j): a thread's share of
 * bonds then touches mostly the grains it gathers, so little data crosses
 * between cores. */
static int by_group_then_pair(const void *pa, const void *pb)
{
    const Bonds *b = order_ctx;
    int p = *(const int *)pa, q = *(const int *)pb;
    int gp = order_breakable[b->kind[p]] != 0, gq = order_breakable[b->kind[q]] != 0;
    if (gp != gq) return gp - gq;
    if (b->i[p] != b->i[q]) return b->i[p] - b->i[q];
    if (b->j[p] != b->j[q]) return b->j[p] - b->j[q];
    return p - q;
}

void bonds_finalize(Bonds *b, int n_grains, const int breakable[N_BOND_KINDS])
{
    int n = b->n, *perm = dem_malloc((size_t)(n ? n : 1) * sizeof(int));
    for (int k = 0; k < n; k++) perm[k] = k;
    order_ctx = b;
    order_breakable = breakable;
    qsort(perm, (size_t)n, sizeof(int), by_group_then_pair);
    b->n_stable = 0;
    for (int k = 0; k < n; k++) b->n_stable += !breakable[b->kind[k]];
    int *ii = dem_malloc((size_t)(n ? n : 1) * sizeof(int)), *jj = dem_malloc((size_t)(n ? n : 1) * sizeof(int));
    uint8_t *kk = dem_malloc((size_t)(n ? n : 1));
    double *ll = dem_malloc((size_t)(n ? n : 1) * sizeof(double));
    for (int k = 0; k < n; k++) {
        ii[k] = b->i[perm[k]];
        jj[k] = b->j[perm[k]];
        kk[k] = b->kind[perm[k]];
        ll[k] = b->L0[perm[k]];
    }
    memcpy(b->i, ii, (size_t)n * sizeof(int));
    memcpy(b->j, jj, (size_t)n * sizeof(int));
    memcpy(b->kind, kk, (size_t)n);
    memcpy(b->L0, ll, (size_t)n * sizeof(double));
    free(perm); free(ii); free(jj); free(kk); free(ll);
    incidence_build(&b->inc, n_grains, n, b->i, b->j);
}

/* Energy (J) of the springs the glue holds, undamaged: the bond's own springs
 * and the contact springs in tension and shear. */
static inline double glue_energy(const BondKindParams *kp, double fn, double fs, double mom, double cfs, double stretch)
{
    double e = fn * fn / kp->kn + fs * fs / kp->ks + mom * mom / kp->km;
    e += (stretch > 0.0 ? kp->kcn * stretch * stretch : 0.0) + cfs * cfs / kp->kcs;
    return 0.5 * e;
}

/* One bonded pair: updates the history, writes the pair force and torques,
 * and with CHECK raises the failure flag.  CHECK and DAMPING are literal at
 * each call site (STYLE 12). */
static inline void bond_pair(Sim *s, int k, const int CHECK, const int DAMPING, const int ENERGY)
{
    Bonds *b = &s->b;
    const Grains *g = &s->g;
    if (!b->intact[k]) {
        b->px[k] = b->py[k] = b->ti[k] = b->tj[k] = 0.0;
        return;
    }
    const BondKindParams *kp = &b->kp[b->kind[k]];
    const int i = b->i[k], j = b->j[k];
    const double dt = s->dt;
    const double dx = g->x[j] - g->x[i], dy = g->y[j] - g->y[i];
    const double L = sqrt(dx * dx + dy * dy), nx = dx / L, ny = dy / L, tx = -ny, ty = nx;
    /* contact point splits the centre distance by the radii, so a_i + a_j = L
     * and angular momentum is conserved */
    const double ai = L * g->r[i] / (g->r[i] + g->r[j]), aj = L - ai;
    const double dvx = g->vx[j] - g->vx[i], dvy = g->vy[j] - g->vy[i];
    const double vt = dvx * tx + dvy * ty - g->om[j] * aj - g->om[i] * ai;
    const double stretch = L - b->L0[k];
    const double fn = kp->kn * stretch;
    const double fs = b->fs[k] + kp->ks * vt * dt;
    const double mom = b->mom[k] + kp->km * (g->om[j] - g->om[i]) * dt;
    /* failure and softening from the undamaged springs' rim stresses */
    double keep = 1.0;
    if (CHECK) {
        const double us = (fn / kp->area + fabs(mom) * kp->rb / kp->inertia) / kp->sig_t;
        const double ut = fabs(fs) / kp->area / kp->sig_s;
        const double u_old = b->umax[k], u_max = fmax(u_old, fmax(us, ut));
        if (u_max >= kp->u_fail) b->flag[k] = us >= ut ? (fn > 0.0 ? BREAK_TENSION : BREAK_BENDING) : BREAK_SHEAR;
        keep = bond_keep(u_max, kp->u_fail);
        if (ENERGY && u_max > u_old) { /* the glue's share of the stored energy let go: trapezoid over the step */
            const double e_old = glue_energy(kp, b->fn[k], b->fs[k], b->mom[k], b->cfs[k], b->fn[k] / kp->kn);
            const double e_new = glue_energy(kp, fn, fs, mom, b->cfs[k] + kp->kcs * vt * dt, stretch);
            b->diss[k] += (bond_keep(u_old, kp->u_fail) - keep) * 0.5 * (e_old + e_new);
        }
        b->umax[k] = u_max;
    }
    /* the contact springs in parallel, glued: they hold in tension and shear
     * too, and soften with the bond; in compression the contact presses */
    const double cfs = b->cfs[k] + kp->kcs * vt * dt;
    double f_normal = keep * fn + kp->kcn * (stretch > 0.0 ? keep * stretch : stretch);
    if (DAMPING) {
        const double vn = dvx * nx + dvy * ny;
        const double m_eff = 1.0 / (g->inv_m[i] + g->inv_m[j]);
        const double fd = 2.0 * s->law.damp_ratio * sqrt(m_eff * kp->kcn) * vn;
        f_normal += fd;
        if (ENERGY) { /* mean of the two kicks' forces over the drift (contact.h) */
            b->diss[k] += 0.5 * (b->fdp[k] + fd) * vn * dt;
            b->fdp[k] = fd;
        }
    }
    const double f_shear = keep * (fs + cfs);
    b->fn[k] = fn;
    b->fs[k] = fs;
    b->mom[k] = mom;
    b->cfs[k] = cfs;
    b->px[k] = f_normal * nx + f_shear * tx;
    b->py[k] = f_normal * ny + f_shear * ty;
    b->ti[k] = ai * f_shear + keep * mom;
    b->tj[k] = aj * f_shear - keep * mom;
}

/* CHECK selects the range: the breakable bonds [n_stable, n) with failure
 * checks, or the unbreakable ones [0, n_stable) without. */
static inline void bond_range(Sim *s, const int CHECK, const int DAMPING, const int ENERGY)
{
    const int lo = CHECK ? s->b.n_stable : 0, hi = CHECK ? s->b.n : s->b.n_stable;
#pragma omp for schedule(static)
    for (int k = lo; k < hi; k++) bond_pair(s, k, CHECK, DAMPING, ENERGY);
}

STAGE_VARIANTS3(bond_stage, bond_range)

static void bond_log(Bonds *b, const Grains *g, int k, double t)
{
    if (b->n_log == b->cap_log) {
        b->cap_log = b->cap_log ? 2 * b->cap_log : 256;
        b->log = dem_realloc(b->log, (size_t)b->cap_log * sizeof(BreakEvent));
    }
    BreakEvent *e = &b->log[b->n_log++];
    e->t = t;
    e->x = 0.5 * (g->x[b->i[k]] + g->x[b->j[k]]);
    e->y = 0.5 * (g->y[b->i[k]] + g->y[b->j[k]]);
    e->bond = k;
    e->i = b->i[k];
    e->j = b->j[k];
    e->mode = b->mode[k];
    e->kind = b->kind[k];
}

/* Elastic energy of an intact bonded pair: what the glue still holds of the
 * bond and glued contact springs, and the contact pressed in compression (J). */
static double bonded_pair_energy(const Bonds *b, int k)
{
    const BondKindParams *kp = &b->kp[b->kind[k]];
    const double stretch = b->fn[k] / kp->kn;
    const double pressed = stretch < 0.0 ? 0.5 * kp->kcn * stretch * stretch : 0.0;
    return bond_keep(b->umax[k], kp->u_fail) * glue_energy(kp, b->fn[k], b->fs[k], b->mom[k], b->cfs[k], stretch) + pressed;
}

/* Energy the pair keeps as an ordinary contact after breaking (J). */
static double contact_energy_after(const Sim *s, int k)
{
    const Grains *g = &s->g;
    const int i = s->b.i[k], j = s->b.j[k];
    const double overlap = g->r[i] + g->r[j] - hypot(g->x[j] - g->x[i], g->y[j] - g->y[i]);
    const double cf = s->b.cfs[k];
    return (overlap > 0.0 ? 0.5 * s->law.kn * overlap * overlap : 0.0) + 0.5 * cf * cf / s->law.ks;
}

void bond_break(Sim *s, int k, int mode)
{
    Bonds *b = &s->b;
    const Grains *g = &s->g;
    if (!b->intact[k]) return;
    const double e_before = s->energy.on ? bonded_pair_energy(b, k) : 0.0;
    b->intact[k] = 0;
    b->mode[k] = (uint8_t)mode;
    /* forces are evaluated in the state of time t + dt (step_once advances t after) */
    const double t_state = s->t + s->dt;
    b->t_break[k] = t_state;
    b->fn[k] = b->fs[k] = b->mom[k] = 0.0;
    b->px[k] = b->py[k] = b->ti[k] = b->tj[k] = 0.0;
    if (mode == BREAK_TENSION || mode == BREAK_SAW) {
        b->cfs[k] = 0.0;
    } else {
        /* the contact goes on: its tangential force, capped by friction */
        const int i = b->i[k], j = b->j[k];
        const double overlap = g->r[i] + g->r[j] - hypot(g->x[j] - g->x[i], g->y[j] - g->y[i]);
        const double cap = s->law.mu * (overlap > 0.0 ? s->law.kn * overlap : 0.0);
        b->cfs[k] = fmax(-cap, fmin(cap, b->cfs[k]));
    }
    if (s->energy.on) s->energy.broken += e_before - contact_energy_after(s, k);
    b->handover[k] = 1;
    b->n_broken[b->kind[k]]++;
    s->need_rebuild = 1;
    bond_log(b, g, k, t_state);
}

/* Serial, in bond-id order (run by one thread of the team). */
void bond_apply_breaks(Sim *s)
{
#pragma omp single
    {
        Bonds *b = &s->b;
        for (int k = b->n_stable; k < b->n; k++) {
            if (!b->flag[k]) continue;
            int mode = b->flag[k];
            b->flag[k] = 0;
            bond_break(s, k, mode);
        }
    }
}

typedef struct { const Sim *s; } BondCtx;

static double bond_energy_term(const void *ctx, int k)
{
    const Bonds *b = &((const BondCtx *)ctx)->s->b;
    return b->intact[k] ? bonded_pair_energy(b, k) : 0.0;
}

static double bond_diss_term(const void *ctx, int k) { return ((const BondCtx *)ctx)->s->b.diss[k]; }

double bond_dissipated(const Sim *s)
{
    BondCtx ctx = {s};
    return det_sum(s->b.n, bond_diss_term, &ctx);
}

double bond_elastic_energy(const Sim *s)
{
    BondCtx ctx = {s};
    return det_sum(s->b.n, bond_energy_term, &ctx);
}

int bonds_intact(const Bonds *b)
{
    int n = 0;
    for (int k = 0; k < b->n; k++) n += b->intact[k];
    return n;
}
