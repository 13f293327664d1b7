/* contact.h -- the linear spring-dashpot contact law with Coulomb friction (paper Table 1).
 *
 * One place for the contact physics: grain-grain contacts and grain-blade
 * contacts (src/wall/saw.c) call the same kernel (STYLE 13).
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

#include "grains.h"
#include "sim.h"

/* Damping ratio xi from the restitution coefficient e (0 < e <= 1). */
static inline double contact_damping_ratio(double e)
{
    double l = log(e);
    return -l / sqrt(M_PI * M_PI + l * l);
}

/* Normal and tangential force magnitudes of one contact.  `ft` is the
 * tangential history (in/out).  Returns the normal force (N, repulsive > 0).
 * FRICTION and DAMPING are literal 0/1 at every call site, so the compiler
 * emits one specialised copy per combination (STYLE 12). */
static inline double contact_force(const ContactLaw *law, double overlap, double vn, double vt,
                                   double m_eff, double dt, double *ft,
                                   const int FRICTION, const int DAMPING)
{
    double fn = law->kn * overlap;
    if (DAMPING) fn -= 2.0 * law->damp_ratio * sqrt(m_eff * law->kn) * vn;
    if (FRICTION) {
        double f = *ft + law->ks * vt * dt;
        double cap = law->mu * (fn > 0.0 ? fn : 0.0);
        if (f > cap) f = cap;
        else if (f < -cap) f = -cap;
        *ft = f;
    } else {
        *ft = 0.0;
    }
    return fn;
}

/* Grain-grain contact forces of all potential pairs in s->c (pair-indexed). */
void contact_forces(Sim *s);
void contact_forces_frictionless(Sim *s);
void contact_forces_undamped(Sim *s);
void contact_forces_frictionless_undamped(Sim *s);

/* Elastic energy stored in the contact springs (J). */
double contact_elastic_energy(const Sim *s);

#endif
