/* integrate.c -- force gather and velocity-Verlet integration.  See integrate.h. */
#include "integrate/integrate.h"

#include <math.h>

#include "core/error.h"
#include "core/grains.h"
#include "core/simd.h"
#include "core/team.h"
#include "core/variants.h"

/* Sum of the pair results incident to grain q, in incidence order.  The
 * side bit of an entry picks the sign and the torque: f - p is f + (-p) in
 * IEEE arithmetic, so this is the branch-wise sum bit for bit, without its
 * unpredictable branch. */
static inline void gather_set(const Incidence *inc, const double *px, const double *py, const double *ti,
                              const double *tj, int q, double *fx, double *fy, double *tq)
{
    for (int e = inc->off[q]; e < inc->off[q + 1]; e++) {
        const int k = inc->ent[e] >> 1, side = inc->ent[e] & 1; /* side 1: the grain is pair.j, reaction */
        const double sign = side ? -1.0 : 1.0;
        *fx += sign * px[k];
        *fy += sign * py[k];
        *tq += side ? tj[k] : ti[k];
    }
}

static void gather_range(Sim *s, const int BONDS, const int CONTACTS)
{
    Grains *g = &s->g;
    const Bonds *b = &s->b;
    const Contacts *c = &s->c;
    int lo, hi;
    team_share(0, g->n_mobile, &lo, &hi);
    for (int q = lo; q < hi; q++) {
        double fx = 0.0, fy = 0.0, tq = 0.0;
        if (BONDS) gather_set(&b->inc, b->px, b->py, b->ti, b->tj, q, &fx, &fy, &tq);
        if (CONTACTS) gather_set(&c->inc, c->px, c->py, c->ti, c->tj, q, &fx, &fy, &tq);
        g->fx[q] = fx;
        g->fy[q] = fy;
        g->tq[q] = tq;
    }
#pragma omp barrier
}

void gather_forces(Sim *s) { gather_range(s, s->b.inc.off != NULL, s->c.inc.off != NULL); }
void gather_forces_bonds_only(Sim *s) { gather_range(s, 1, 0); }

/* Local damping of one force component against the velocity it drives
 * (selects, so that the grain loop vectorises). */
static inline __attribute__((always_inline)) double damp_local(double f, double v, double alpha)
{
    const double d = alpha * fabs(f);
    return v > 0.0 ? f - d : (v < 0.0 ? f + d : f);
}

/* The grain arrays a pass reads and writes. */
typedef struct {
    double *restrict x, *restrict y, *restrict th, *restrict vx, *restrict vy, *restrict om;
    double *restrict fx, *restrict fy, *restrict tq;
    const double *restrict m, *restrict inv_m, *restrict inv_moi, *restrict x_build, *restrict y_build;
    double *restrict dfx, *restrict dfy, *restrict dtq, *restrict ddiss; /* local damping's accounts (EDAMP) */
} GrainArrays;

/* Grains per block of a pass: the block's arrays stay in L1 between its
 * gather loop and its vector loop. */
#define PASS_BLOCK 256

/* Pair forces (and the blade) of grains [lo, hi) into f[0..2][q - lo]:
 * scalar, each grain's incidence list in order. */
static void gather_block(Sim *s, double (*f)[PASS_BLOCK], int lo, int hi)
{
    const Bonds *b = &s->b;
    const Contacts *c = &s->c;
    Saw *w = &s->saw;
    const int bonds = b->n > 0 && b->inc.off, contacts = s->plan.neighbours && c->inc.off;
    uint8_t *hit = s->plan.blade ? w->bhit : NULL;
    for (int q = lo; q < hi; q++) {
        double fx = 0.0, fy = 0.0, tq = 0.0;
        if (bonds) gather_set(&b->inc, b->px, b->py, b->ti, b->tj, q, &fx, &fy, &tq);
        if (contacts) gather_set(&c->inc, c->px, c->py, c->ti, c->tj, q, &fx, &fy, &tq);
        if (hit && hit[q]) { /* the blade acts after the pairs, as it did as a stage of its own */
            fx += w->bfx[q];
            fy += w->bfy[q];
            tq += w->btq[q];
            hit[q] = 0;
        }
        f[0][q - lo] = fx;
        f[1][q - lo] = fy;
        f[2][q - lo] = tq;
    }
}

/* The work the local damping did over the drift that brought grain q here
 * (J, < 0): the drift ran at the current, half-step velocities, and, as for
 * every force of velocity Verlet, the force over a drift is the mean of its
 * values at the two kicks around it: the last kick's (stored) and this one's. */
static inline __attribute__((always_inline)) double damping_work(const GrainArrays *a, int q, double dt, double dx,
                                                                 double dy, double dt_)
{
    return 0.5 * dt * ((a->dfx[q] + dx) * a->vx[q] + (a->dfy[q] + dy) * a->vy[q] + (a->dtq[q] + dt_) * a->om[q]);
}

/* The rest of the pass over [lo, hi), for literal WHAT, as one vector loop:
 * gravity and damping (with PASS_GATHER), kicks, drift, displacement.
 * GRAVITY, DAMPED and EDAMP (the damping's energy accounts) are literal (a
 * test inside would keep the loop from vectorising).  Returns the largest
 * squared displacement. */
SIMD_INLINE double kick_grain(const GrainArrays *a, double (*f)[PASS_BLOCK], int lo, int q, double h, double dt,
                              double gx, double gy, double alpha, const int GRAVITY, const int DAMPED, const int EDAMP,
                              const unsigned WHAT)
{
    const int kicks = ((WHAT & PASS_KICK2) != 0) + ((WHAT & PASS_KICK1) != 0);
    double move2 = 0.0;
    {
        double fx, fy, tq;
        if (WHAT & PASS_GATHER) {
            fx = f[0][q - lo], fy = f[1][q - lo], tq = f[2][q - lo];
            if (GRAVITY) {
                fx += a->m[q] * gx;
                fy += a->m[q] * gy;
            }
            if (DAMPED) {
                const double ux = fx, uy = fy, ut = tq;
                fx = damp_local(fx, a->vx[q], alpha);
                fy = damp_local(fy, a->vy[q], alpha);
                tq = damp_local(tq, a->om[q], alpha);
                if (EDAMP) {
                    const double dx = fx - ux, dy = fy - uy, dtq = tq - ut;
                    a->ddiss[q] -= damping_work(a, q, dt, dx, dy, dtq);
                    a->dfx[q] = dx;
                    a->dfy[q] = dy;
                    a->dtq[q] = dtq;
                }
            }
            if (!(WHAT & PASS_KICK1)) { /* kept for a first half kick in a later pass, and for observers */
                a->fx[q] = fx;
                a->fy[q] = fy;
                a->tq[q] = tq;
            }
        } else {
            fx = a->fx[q], fy = a->fy[q], tq = a->tq[q];
        }
        double vx = a->vx[q], vy = a->vy[q], om = a->om[q];
        for (int k = 0; k < kicks; k++) { /* the same kick twice: the end of a step and the start of the next */
            vx += h * fx * a->inv_m[q];
            vy += h * fy * a->inv_m[q];
            om += h * tq * a->inv_moi[q];
        }
        if (kicks) {
            a->vx[q] = vx;
            a->vy[q] = vy;
            a->om[q] = om;
        }
        if (WHAT & PASS_DRIFT) {
            a->x[q] += dt * vx;
            a->y[q] += dt * vy;
            a->th[q] += dt * om;
        }
        if (WHAT & PASS_MEASURE) {
            const double dx = a->x[q] - a->x_build[q], dy = a->y[q] - a->y_build[q];
            move2 = dx * dx + dy * dy;
        }
    }
    return move2;
}

SIMD_INLINE double kick_block(const GrainArrays *a, double (*f)[PASS_BLOCK], int lo, int hi, double h, double dt,
                              double gx, double gy, double alpha, const int SIMD, const int GRAVITY, const int DAMPED,
                              const int EDAMP, const unsigned WHAT)
{
    double move2 = 0.0;
    SIMD_FOR(SIMD, q, lo, hi, reduction(max : move2),
             const double d2 = kick_grain(a, f, lo, q, h, dt, gx, gy, alpha, GRAVITY, DAMPED, EDAMP, WHAT);
             move2 = d2 > move2 ? d2 : move2);
    return move2;
}

/* The pass over [lo, hi) block by block.  The gathered forces of a block
 * go through a buffer on the stack; a pass that also opens the next step
 * (PASS_KICK1) does not store them in fx, fy, tq: nobody reads those before
 * the next gather, and the grain arrays are what limits this pass. */
SIMD_INLINE double grain_pass(Sim *s, int lo, int hi, const int SIMD, const unsigned WHAT)
{
    Grains *g = &s->g;
    const GrainArrays a = {g->x, g->y, g->th, g->vx, g->vy, g->om, g->fx, g->fy, g->tq,
                           g->m, g->inv_m, g->inv_moi, g->x_build, g->y_build,
                           g->damp_fx, g->damp_fy, g->damp_tq, g->damp_diss};
    const double h = 0.5 * s->dt, dt = s->dt, alpha = s->local_damping, gx = s->gx, gy = s->gy;
    const int gravity = s->plan.gravity, damped = s->plan.damped, edamp = damped && s->energy.on && g->damp_diss;
    double move2 = 0.0, f[3][PASS_BLOCK];
    for (int b0 = lo; b0 < hi; b0 += PASS_BLOCK) {
        const int b1 = b0 + PASS_BLOCK < hi ? b0 + PASS_BLOCK : hi;
        if (WHAT & PASS_GATHER) gather_block(s, f, b0, b1);
        double m2;
        if (!(WHAT & PASS_GATHER)) m2 = kick_block(&a, f, b0, b1, h, dt, gx, gy, alpha, SIMD, 0, 0, 0, WHAT);
        else if (gravity && edamp) m2 = kick_block(&a, f, b0, b1, h, dt, gx, gy, alpha, SIMD, 1, 1, 1, WHAT);
        else if (gravity) m2 = damped ? kick_block(&a, f, b0, b1, h, dt, gx, gy, alpha, SIMD, 1, 1, 0, WHAT)
                                      : kick_block(&a, f, b0, b1, h, dt, gx, gy, alpha, SIMD, 1, 0, 0, WHAT);
        else if (edamp) m2 = kick_block(&a, f, b0, b1, h, dt, gx, gy, alpha, SIMD, 0, 1, 1, WHAT);
        else m2 = damped ? kick_block(&a, f, b0, b1, h, dt, gx, gy, alpha, SIMD, 0, 1, 0, WHAT)
                         : kick_block(&a, f, b0, b1, h, dt, gx, gy, alpha, SIMD, 0, 0, 0, WHAT);
        move2 = m2 > move2 ? m2 : move2;
    }
    return move2;
}

/* integrate_pass for one kernel path (simd.h): the combinations of what the
 * step uses, each compiled with literal flags. */
#define PASS_PATH(attr, path, simd)                                                                      \
    attr static double pass_##path(Sim *s, int lo, int hi, unsigned what)                               \
    {                                                                                                   \
        switch (what) {                                                                                 \
        case PASS_GATHER | PASS_KICK2 | PASS_KICK1 | PASS_DRIFT | PASS_MEASURE:                          \
            return grain_pass(s, lo, hi, simd, PASS_GATHER | PASS_KICK2 | PASS_KICK1 | PASS_DRIFT | PASS_MEASURE); \
        case PASS_GATHER | PASS_KICK2: return grain_pass(s, lo, hi, simd, PASS_GATHER | PASS_KICK2);            \
        case PASS_KICK1 | PASS_DRIFT | PASS_MEASURE:                                                    \
            return grain_pass(s, lo, hi, simd, PASS_KICK1 | PASS_DRIFT | PASS_MEASURE);                 \
        case PASS_MEASURE: return grain_pass(s, lo, hi, simd, PASS_MEASURE);                            \
        default: DEM_CHECK(0, "integrate_pass: no variant for %#x", what); return 0.0;                  \
        }                                                                                               \
    }
PASS_PATH(, scalar, 0)
#if SIMD_HAVE_X86
PASS_PATH(SIMD_TARGET_AVX2, avx2, 1)
PASS_PATH(SIMD_TARGET_AVX512, avx512, 1)
#endif

void integrate_pass(Sim *s, unsigned what)
{
#if SIMD_HAVE_X86
    static double (*const paths[N_SIMD_PATHS])(Sim *, int, int, unsigned) = {pass_scalar, pass_avx2, pass_avx512};
#else
    static double (*const paths[N_SIMD_PATHS])(Sim *, int, int, unsigned) = {pass_scalar, pass_scalar, pass_scalar};
#endif
    int lo, hi;
    team_share(0, s->g.n_mobile, &lo, &hi);
    const double move2 = paths[simd_path()](s, lo, hi, what);
    if (what & PASS_MEASURE) team_put(CELL_MAX_MOVE2, move2);
}

/* Kinetic and potential energy of the mobile grains, terms [lo, hi) (TERMS_PATHS). */
SIMD_INLINE void kinetic_block(const void *ctx, int lo, int hi, double *out, const int SIMD)
{
    const Grains *g = ctx;
    const double *restrict m = g->m, *restrict moi = g->moi, *restrict vx = g->vx, *restrict vy = g->vy, *restrict om = g->om;
    SIMD_FOR(SIMD, q, lo, hi, , out[q - lo] = 0.5 * (m[q] * (vx[q] * vx[q] + vy[q] * vy[q]) + moi[q] * om[q] * om[q]));
}
TERMS_PATHS(kinetic_terms, kinetic_block)

double kinetic_energy(const Sim *s) { return det_sum_blocks(s->g.n_mobile, kinetic_terms, &s->g); }

typedef struct { const Grains *g; double gx, gy; } PotCtx;

SIMD_INLINE void potential_block(const void *ctx, int lo, int hi, double *out, const int SIMD)
{
    const PotCtx *c = ctx;
    const double gx = c->gx, gy = c->gy;
    const double *restrict m = c->g->m, *restrict x = c->g->x, *restrict y = c->g->y;
    SIMD_FOR(SIMD, q, lo, hi, , out[q - lo] = -m[q] * (gx * x[q] + gy * y[q]));
}
TERMS_PATHS(potential_terms, potential_block)

double gravity_potential(const Sim *s)
{
    PotCtx c = {&s->g, s->gx, s->gy};
    return det_sum_blocks(s->g.n_mobile, potential_terms, &c);
}
