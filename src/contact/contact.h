/* contact.h -- the linear spring-dashpot contact law with Coulomb friction (paper Table 1).
 *
 * One place for the contact physics: grain-grain contacts and grain-blade
 * contacts (src/wall/saw.c) call the same kernel, so the two cannot drift apart.
 *
 *   normal:     F_n = k_n delta - c v_n   (while delta > 0)
 *               c = 2 xi sqrt(m_eff k_n),  xi = -ln e / sqrt(pi^2 + ln^2 e)
 *   tangential: F_t += k_s v_t dt (incremental spring, kept per contact),
 *               |F_t| <= mu max(F_n, 0) (sliding dissipates the excess)
 * delta is the overlap (m), v_n = (v_j - v_i).n and v_t the tangential
 * relative velocity of the contact points (m/s).  With this xi a binary
 * collision rebounds with restitution e exactly (tests/test_contact.c).  F_n
 * is not clamped at zero: clamping ends the contact early (when k delta = c v)
 * and gives a restitution of 0.253 instead of e = 0.1 (measured), so the
 * dashpot may pull briefly at the end of a contact, as in Cundall & Strack's
 * linear model; friction never acts on a pulling contact.
 */
#ifndef SNOWDEM_CONTACT_H
#define SNOWDEM_CONTACT_H

#include <math.h>

#include "core/grains.h"
#include "core/sim.h"

/* Damping ratio xi from the restitution coefficient e (0 < e <= 1). */
static inline double contact_damping_ratio(double e)
{
    double l = log(e);
    return -l / sqrt(M_PI * M_PI + l * l);
}

/* Normal and tangential force magnitudes of one contact.  `ft` is the
 * tangential history (in/out).  Returns the normal force (N, repulsive > 0).
 * FRICTION and DAMPING are literal 0/1 at every call site, so the compiler
 * emits one specialised copy per combination (core/variants.h). */
/* Energy accounting (ENERGY = 1, diss and fd_prev non-NULL): the work of a
 * force over the drift of one step is the mean of the forces of the two kicks
 * around it (velocity Verlet), so the dashpot dissipates (f_d,prev + f_d) v_n dt / 2
 * (fd_prev keeps the last dashpot force) and friction (f_old + f)/2 times the
 * slip (f_trial - f)/k_s.  With this pairing the balance error is of second
 * order in dt; the first version, with c v_n^2 dt and the spring energy above
 * the cap, was of first order (1.4 % at dt_factor 0.5 on the default PST). */
static inline __attribute__((always_inline)) double contact_force(const ContactLaw *law, double overlap, double vn, double vt,
                                   double m_eff, double dt, double *ft, double *diss, double *fd_prev,
                                   const int FRICTION, const int DAMPING, const int ENERGY)
{
    double fn = law->kn * overlap;
    if (DAMPING) {
        const double fd = 2.0 * law->damp_ratio * sqrt(m_eff * law->kn) * vn;
        fn -= fd;
        if (ENERGY) {
            *diss += 0.5 * (*fd_prev + fd) * vn * dt;
            *fd_prev = fd;
        }
    }
    if (FRICTION) {
        const double f_old = *ft, f_trial = *ft + law->ks * vt * dt;
        const double cap = law->mu * (fn > 0.0 ? fn : 0.0);
        const double f = f_trial > cap ? cap : (f_trial < -cap ? -cap : f_trial);
        /* sliding: the slip is the part of the displacement the spring did not take */
        if (ENERGY) *diss += 0.5 * (f_old + f) * (f_trial - f) / law->ks;
        *ft = f;
    } else {
        *ft = 0.0;
    }
    return fn;
}

/* The grain-grain contact stage for the named effects (friction, damping,
 * energy accounting): one of eight compiled variants of one kernel, for the
 * kernel path of this process (simd.h).  Each thread of the team computes
 * its share of the pairs; no barrier at the end. */
StageFn contact_stage(int friction, int damping, int energy);

/* Elastic energy stored in the contact springs (J). */
double contact_elastic_energy(const Sim *s);

#endif
