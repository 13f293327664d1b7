/* integrate.c -- force gather and velocity-Verlet integration.  See integrate.h. */
#include "integrate.h"

#include <math.h>

#include "grains.h"

/* Sum of the pair results incident to grain q, in incidence order. */
static inline void gather_set(const Incidence *inc, const double *px, const double *py, const double *ti,
                              const double *tj, int q, double *fx, double *fy, double *tq)
{
    for (int e = inc->off[q]; e < inc->off[q + 1]; e++) {
        const int k = inc->ent[e] >> 1;
        if (inc->ent[e] & 1) { /* grain is pair.j: reaction */
            *fx -= px[k];
            *fy -= py[k];
            *tq += tj[k];
        } else {
            *fx += px[k];
            *fy += py[k];
            *tq += ti[k];
        }
    }
}

static inline void gather(Sim *s, const int BONDS, const int CONTACTS)
{
    Grains *g = &s->g;
    const Bonds *b = &s->b;
    const Contacts *c = &s->c;
#pragma omp for schedule(static)
    for (int q = 0; q < g->n_mobile; q++) {
        double fx = 0.0, fy = 0.0, tq = 0.0;
        if (BONDS) gather_set(&b->inc, b->px, b->py, b->ti, b->tj, q, &fx, &fy, &tq);
        if (CONTACTS) gather_set(&c->inc, c->px, c->py, c->ti, c->tj, q, &fx, &fy, &tq);
        g->fx[q] = fx;
        g->fy[q] = fy;
        g->tq[q] = tq;
    }
}

void gather_forces(Sim *s) { gather(s, 1, 1); }
void gather_forces_bonds_only(Sim *s) { gather(s, 1, 0); }
void gather_forces_contacts_only(Sim *s) { gather(s, 0, 1); }
void gather_forces_none(Sim *s) { gather(s, 0, 0); }

void integrate_kick_drift(Sim *s)
{
    Grains *g = &s->g;
    const double h = 0.5 * s->dt, dt = s->dt;
    const double gx = s->gx, gy = s->gy;
#pragma omp for schedule(static)
    for (int q = 0; q < g->n_mobile; q++) {
        /* forces of the previous step are still in fx, fy, tq (gravity and
         * damping were folded in by the last integrate_kick*) */
        g->vx[q] += h * g->fx[q] * g->inv_m[q];
        g->vy[q] += h * g->fy[q] * g->inv_m[q];
        g->om[q] += h * g->tq[q] * g->inv_moi[q];
        g->x[q] += dt * g->vx[q];
        g->y[q] += dt * g->vy[q];
        g->th[q] += dt * g->om[q];
    }
    (void)gx; (void)gy;
}

/* Local damping of one force component against the velocity it drives. */
static inline double damp_local(double f, double v, double alpha)
{
    return v > 0.0 ? f - alpha * fabs(f) : (v < 0.0 ? f + alpha * fabs(f) : f);
}

static inline void kick(Sim *s, const int GRAVITY, const int LOCAL_DAMPING)
{
    Grains *g = &s->g;
    const double h = 0.5 * s->dt, alpha = s->local_damping;
#pragma omp for schedule(static)
    for (int q = 0; q < g->n_mobile; q++) {
        double fx = g->fx[q], fy = g->fy[q], tq = g->tq[q];
        if (GRAVITY) {
            fx += g->m[q] * s->gx;
            fy += g->m[q] * s->gy;
        }
        if (LOCAL_DAMPING) {
            fx = damp_local(fx, g->vx[q], alpha);
            fy = damp_local(fy, g->vy[q], alpha);
            tq = damp_local(tq, g->om[q], alpha);
        }
        g->fx[q] = fx; /* kept for the next first half kick */
        g->fy[q] = fy;
        g->tq[q] = tq;
        g->vx[q] += h * fx * g->inv_m[q];
        g->vy[q] += h * fy * g->inv_m[q];
        g->om[q] += h * tq * g->inv_moi[q];
    }
}

void integrate_kick(Sim *s) { kick(s, 0, 0); }
void integrate_kick_gravity(Sim *s) { kick(s, 1, 0); }
void integrate_kick_gravity_damped(Sim *s) { kick(s, 1, 1); }
void integrate_kick_damped(Sim *s) { kick(s, 0, 1); }

static double ke_term(const void *ctx, int q)
{
    const Grains *g = ctx;
    return 0.5 * (g->m[q] * (g->vx[q] * g->vx[q] + g->vy[q] * g->vy[q]) + g->moi[q] * g->om[q] * g->om[q]);
}

double kinetic_energy(const Sim *s) { return det_sum(s->g.n_mobile, ke_term, &s->g); }

typedef struct { const Grains *g; double gx, gy; } PotCtx;

static double pot_term(const void *ctx, int q)
{
    const PotCtx *c = ctx;
    return -c->g->m[q] * (c->gx * c->g->x[q] + c->gy * c->g->y[q]);
}

double gravity_potential(const Sim *s)
{
    PotCtx c = {&s->g, s->gx, s->gy};
    return det_sum(s->g.n_mobile, pot_term, &c);
}
