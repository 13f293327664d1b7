/* bond.c -- parallel-bond table, bond force kernel, two-phase breakage.  See bond.h. */
#include "bond/bond.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "core/grains.h"
#include "core/simd.h"
#include "core/team.h"
#include "core/variants.h"

void bonds_alloc(Bonds *b, int cap)
{
    memset(b, 0, sizeof *b);
    size_t n = (size_t)(cap > 0 ? cap : 1);
    b->i = dem_calloc(n, sizeof(int));
    b->j = dem_calloc(n, sizeof(int));
    b->kind = dem_calloc(n, 1);
    b->intact = dem_calloc(n, 1);
    b->mode = dem_calloc(n, 1);
    b->handover = dem_calloc(n, 1);
    b->lane = dem_calloc(n, sizeof(int));
    double **dbl[] = {&b->L0, &b->fn, &b->fs, &b->mom, &b->cfs, &b->umax, &b->t_break, &b->px, &b->py, &b->ti, &b->tj, &b->diss, &b->fdp};
    for (size_t k = 0; k < sizeof dbl / sizeof dbl[0]; k++) *dbl[k] = dem_calloc(n, sizeof(double));
}

void bonds_free(Bonds *b)
{
    void *all[] = {b->i, b->j, b->kind, b->intact, b->mode, b->handover, b->L0, b->fn, b->fs,
                   b->mom, b->cfs, b->umax, b->t_break, b->px, b->py, b->ti, b->tj, b->log, b->diss, b->fdp, b->lane, b->cdamp};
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
    b->lane[k] = kind;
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
    for (int k = 0; k < n; k++) b->lane[k] = b->intact[k] ? b->kind[k] : -1;
    free(perm); free(ii); free(jj); free(kk); free(ll);
    incidence_build(&b->inc, n_grains, n, b->i, b->j);
}

/* Energy (J) of the springs the glue holds, undamaged: the bond's own springs
 * and the contact springs in tension and shear. */
SIMD_INLINE double glue_energy(const BondKindParams *kp, double fn, double fs, double mom, double cfs, double stretch)
{
    double e = fn * fn / kp->kn + fs * fs / kp->ks + mom * mom / kp->km;
    e += (stretch > 0.0 ? kp->kcn * stretch * stretch : 0.0) + cfs * cfs / kp->kcs;
    return 0.5 * e;
}

/* Rim utilisations of the undamaged springs: normal us = sigma / sigma_t^b,
 * shear ut = tau / sigma_s^b.  One expression for the kernel and the break
 * pass, so that both see the same bits. */
SIMD_INLINE void bond_utilisation(const BondKindParams *kp, double fn, double fs, double mom, double *us, double *ut)
{
    *us = (fn / kp->area + fabs(mom) * kp->rb / kp->inertia) / kp->sig_t;
    *ut = fabs(fs) / kp->area / kp->sig_s;
}

/* fmax(a, b) as compares and selects: the larger, or the number if one is
 * NaN (a == a is false only for NaN).  Signed zeros never reach it: the
 * utilisations are >= +0 or negative.  GCC 12 vectorises this form only. */
SIMD_INLINE double max_num(double a, double b) { return a < b ? b : (a == a ? a : b); }

/* The bond kinds' constants as one array per field, so that a vector lane
 * takes its kind's value by compares and selects: no gather, no table in
 * memory the compiler must reload.  Copied from b->kp at every stage call. */
typedef struct {
    double kn[N_BOND_KINDS], ks[N_BOND_KINDS], km[N_BOND_KINDS], kcn[N_BOND_KINDS], kcs[N_BOND_KINDS];
    double rb[N_BOND_KINDS], area[N_BOND_KINDS], inertia[N_BOND_KINDS];
    double sig_t[N_BOND_KINDS], sig_s[N_BOND_KINDS], u_fail[N_BOND_KINDS];
} KindTable;

static void kind_table(const Bonds *b, KindTable *t)
{
    for (int m = 0; m < N_BOND_KINDS; m++) {
        const BondKindParams *k = &b->kp[m];
        t->kn[m] = k->kn, t->ks[m] = k->ks, t->km[m] = k->km, t->kcn[m] = k->kcn, t->kcs[m] = k->kcs;
        t->rb[m] = k->rb, t->area[m] = k->area, t->inertia[m] = k->inertia;
        t->sig_t[m] = k->sig_t, t->sig_s[m] = k->sig_s, t->u_fail[m] = k->u_fail;
    }
}

SIMD_INLINE double kind_pick(const double *v, int kind)
{
    double x = v[0];
    for (int m = 1; m < N_BOND_KINDS; m++) x = kind == m ? v[m] : x;
    return x;
}

SIMD_INLINE BondKindParams kind_params(const KindTable *t, int kind)
{
    BondKindParams p;
    p.kn = kind_pick(t->kn, kind), p.ks = kind_pick(t->ks, kind), p.km = kind_pick(t->km, kind);
    p.kcn = kind_pick(t->kcn, kind), p.kcs = kind_pick(t->kcs, kind);
    p.rb = kind_pick(t->rb, kind), p.area = kind_pick(t->area, kind), p.inertia = kind_pick(t->inertia, kind);
    p.sig_t = kind_pick(t->sig_t, kind), p.sig_s = kind_pick(t->sig_s, kind), p.u_fail = kind_pick(t->u_fail, kind);
    return p;
}

void bonds_prepare(Bonds *b, const Grains *g, const ContactLaw *law)
{
    if (b->cap_prep < b->n) {
        b->cap_prep = b->n;
        b->cdamp = dem_realloc(b->cdamp, (size_t)b->n * sizeof(double));
    }
    for (int k = 0; k < b->n; k++) {
        const int i = b->i[k], j = b->j[k];
        b->lane[k] = b->intact[k] ? b->kind[k] : -1; /* a restored checkpoint brings intact only */
        /* the kernel's 2 xi sqrt(m_eff kcn) vn, with its factors in the same order */
        const double m_eff = 1.0 / (g->inv_m[i] + g->inv_m[j]);
        b->cdamp[k] = 2.0 * law->damp_ratio * sqrt(m_eff * b->kp[b->kind[k]].kcn);
    }
}

/* The arrays one bond lane reads and writes. */
typedef struct {
    const int *restrict bi, *restrict bj, *restrict lane;
    const double *restrict x, *restrict y, *restrict vx, *restrict vy, *restrict om, *restrict r;
    const double *restrict L0, *restrict cdamp;
    double *restrict fn, *restrict fs, *restrict mom, *restrict cfs, *restrict umax, *restrict diss, *restrict fdp;
    double *restrict px, *restrict py, *restrict ti, *restrict tj;
} BondArrays;

/* One bonded pair: updates the history, writes the pair force and torques;
 * returns 1 if the bond has reached its failure point (it breaks in the
 * serial pass after the step).  Straight-line code with selects in place of
 * branches, so that the loop vectorises: a broken bond computes garbage and
 * stores none of it (its history stays as bond_break left it, its force is
 * 0).  Every formula and its order of evaluation is the one of the
 * branch-wise version (git history of this file), so the bits are the same.
 * CHECK, DAMPING and ENERGY are literal at each call site (core/variants.h). */
SIMD_INLINE int bond_lane(const BondArrays *a, const KindTable *kt, double dt, int k, const int CHECK,
                          const int DAMPING, const int ENERGY)
{
    const int code = a->lane[k], on = code >= 0;
    const BondKindParams kp = kind_params(kt, on ? code : 0);
    const int i = a->bi[k], j = a->bj[k];
    const double dx = a->x[j] - a->x[i], dy = a->y[j] - a->y[i];
    const double L = sqrt(dx * dx + dy * dy), nx = dx / L, ny = dy / L, tx = -ny, ty = nx;
    /* contact point splits the centre distance by the radii, so a_i + a_j = L
     * and angular momentum is conserved */
    const double ai = L * a->r[i] / (a->r[i] + a->r[j]), aj = L - ai;
    const double dvx = a->vx[j] - a->vx[i], dvy = a->vy[j] - a->vy[i];
    const double vt = dvx * tx + dvy * ty - a->om[j] * aj - a->om[i] * ai;
    const double stretch = L - a->L0[k];
    const double fs_old = a->fs[k], mom_old = a->mom[k], cfs_old = a->cfs[k];
    const double fn = kp.kn * stretch;
    const double fs = fs_old + kp.ks * vt * dt;
    const double mom = mom_old + kp.km * (a->om[j] - a->om[i]) * dt;
    /* the contact springs in parallel, glued: they hold in tension and shear
     * too, and soften with the bond; in compression the contact presses */
    const double cfs = cfs_old + kp.kcs * vt * dt;
    double diss = ENERGY ? a->diss[k] : 0.0;
    /* failure and softening from the undamaged springs' rim stresses */
    double keep = 1.0;
    int fail = 0;
    if (CHECK) {
        double us, ut;
        bond_utilisation(&kp, fn, fs, mom, &us, &ut);
        const double u_old = a->umax[k], u_max = max_num(u_old, max_num(us, ut));
        fail = u_max >= kp.u_fail ? 1 : 0;
        keep = bond_keep(u_max, kp.u_fail);
        if (ENERGY) { /* the glue's share of the stored energy let go: trapezoid over the step */
            const double fn_old = a->fn[k];
            const double e_old = glue_energy(&kp, fn_old, fs_old, mom_old, cfs_old, fn_old / kp.kn);
            const double e_new = glue_energy(&kp, fn, fs, mom, cfs, stretch);
            diss = u_max > u_old ? diss + (bond_keep(u_old, kp.u_fail) - keep) * 0.5 * (e_old + e_new) : diss;
        }
        a->umax[k] = on ? u_max : u_old;
    }
    double f_normal = keep * fn + kp.kcn * (stretch > 0.0 ? keep * stretch : stretch);
    if (DAMPING) {
        const double vn = dvx * nx + dvy * ny;
        const double fd = a->cdamp[k] * vn;
        f_normal += fd;
        if (ENERGY) { /* mean of the two kicks' forces over the drift (contact.h) */
            const double fdp = a->fdp[k];
            diss = diss + 0.5 * (fdp + fd) * vn * dt;
            a->fdp[k] = on ? fd : fdp;
        }
    }
    if (ENERGY) a->diss[k] = on ? diss : a->diss[k];
    const double f_shear = keep * (fs + cfs);
    if (on) a->fn[k] = fn; /* a masked store: the old value is not read */
    a->fs[k] = on ? fs : fs_old;
    a->mom[k] = on ? mom : mom_old;
    a->cfs[k] = on ? cfs : cfs_old;
    a->px[k] = on ? f_normal * nx + f_shear * tx : 0.0;
    a->py[k] = on ? f_normal * ny + f_shear * ty : 0.0;
    a->ti[k] = on ? ai * f_shear + keep * mom : 0.0;
    a->tj[k] = on ? aj * f_shear - keep * mom : 0.0;
    return on ? fail : 0;
}

/* CHECK selects the range: the breakable bonds [n_stable, n) with failure
 * checks, or the unbreakable ones [0, n_stable) without.  Each thread runs
 * its static share (team.h) as one vector loop; SIMD = 0 is the scalar path
 * (simd.h).  The count of failing bonds goes to the thread's cell. */
SIMD_INLINE void bond_range(Sim *s, const int SIMD, const int CHECK, const int DAMPING, const int ENERGY)
{
    Bonds *b = &s->b;
    const Grains *g = &s->g;
    int lo, hi, failing = 0;
    team_share(CHECK ? b->n_stable : 0, CHECK ? b->n : b->n_stable, &lo, &hi);
    KindTable kt;
    kind_table(b, &kt);
    const BondArrays a = {b->i, b->j, b->lane, g->x, g->y, g->vx, g->vy, g->om, g->r, b->L0, b->cdamp,
                          b->fn, b->fs, b->mom, b->cfs, b->umax, b->diss, b->fdp, b->px, b->py, b->ti, b->tj};
    const double dt = s->dt;
    SIMD_FOR(SIMD, k, lo, hi, reduction(+ : failing), failing += bond_lane(&a, &kt, dt, k, CHECK, DAMPING, ENERGY));
    if (CHECK) team_put(CELL_FAILING, failing);
}

STAGE_VARIANTS3_SIMD(bond_stage, bond_range)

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
SIMD_INLINE double pair_energy(const BondKindParams *kp, double fn, double fs, double mom, double cfs, double umax)
{
    const double stretch = fn / kp->kn;
    const double pressed = stretch < 0.0 ? 0.5 * kp->kcn * stretch * stretch : 0.0;
    return bond_keep(umax, kp->u_fail) * glue_energy(kp, fn, fs, mom, cfs, stretch) + pressed;
}

static double bonded_pair_energy(const Bonds *b, int k)
{
    return pair_energy(&b->kp[b->kind[k]], b->fn[k], b->fs[k], b->mom[k], b->cfs[k], b->umax[k]);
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
    b->lane[k] = -1;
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

/* Serial, in bond-id order: the bonds the kernel found at their failure
 * point (umax >= u_fail; an intact bond gets there only in the step that
 * breaks it), with the mode from the same rim stresses. */
void bond_apply_breaks_serial(Sim *s)
{
    Bonds *b = &s->b;
    for (int k = b->n_stable; k < b->n; k++) {
        const BondKindParams *kp = &b->kp[b->kind[k]];
        if (!b->intact[k] || !(b->umax[k] >= kp->u_fail)) continue;
        double us, ut;
        bond_utilisation(kp, b->fn[k], b->fs[k], b->mom[k], &us, &ut);
        bond_break(s, k, us >= ut ? (b->fn[k] > 0.0 ? BREAK_TENSION : BREAK_BENDING) : BREAK_SHEAR);
    }
}

/* Run by one thread of the team. */
void bond_apply_breaks(Sim *s)
{
#pragma omp single
    bond_apply_breaks_serial(s);
}

/* Terms [lo, hi) of the sums over bonds, as vector loops (TERMS_PATHS). */
SIMD_INLINE void bond_energy_block(const void *ctx, int lo, int hi, double *out, const int SIMD)
{
    const Bonds *b = ctx;
    KindTable kt;
    kind_table(b, &kt);
    const int *restrict lane = b->lane;
    const double *restrict fn = b->fn, *restrict fs = b->fs, *restrict mom = b->mom, *restrict cfs = b->cfs,
                           *restrict umax = b->umax;
    SIMD_FOR(SIMD, k, lo, hi, , const int code = lane[k]; const BondKindParams kp = kind_params(&kt, code >= 0 ? code : 0);
             const double e = pair_energy(&kp, fn[k], fs[k], mom[k], cfs[k], umax[k]); out[k - lo] = code >= 0 ? e : 0.0);
}
TERMS_PATHS(bond_energy_terms, bond_energy_block)

static void bond_diss_terms(const void *ctx, int lo, int hi, double *out)
{
    const Bonds *b = ctx;
    memcpy(out, b->diss + lo, (size_t)(hi - lo) * sizeof(double));
}

double bond_dissipated(const Sim *s) { return det_sum_blocks(s->b.n, bond_diss_terms, &s->b); }

double bond_elastic_energy(const Sim *s) { return det_sum_blocks(s->b.n, bond_energy_terms, &s->b); }

int bonds_intact(const Bonds *b)
{
    int n = 0;
    for (int k = 0; k < b->n; k++) n += b->intact[k];
    return n;
}
