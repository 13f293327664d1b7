/* bond.h -- the parallel bond (Potyondy & Cundall 2004, as used in PFC2D; paper Eqs. 1-3).
 *
 * A bond glues two grains.  While intact, the pair carries
 *   - the bond: normal force fn = kbar_n (L - L0) (tension > 0), shear force
 *     fs += kbar_s v_t dt (incremental), moment M += k_m (omega_j - omega_i) dt;
 *   - the contact springs in parallel (k_tot = k_n + kbar_n, Eq. 3), acting in
 *     tension too while glued, plus the contact dashpot when damping is named.
 * Rim stresses (tension > 0):  sigma = fn/A + |M| rb/I,  tau = |fs|/A, with
 * A = 2 rb d and I = 2 d rb^3 / 3 (rectangular section of the 2D slice of depth d).
 * Failure (checked only on breakable bonds, detected in the force loop and
 * applied serially in bond-id order after it):
 *   sigma >= sigma_t^b and fn > 0      -> TENSION: contact forces reset to zero
 *   sigma >= sigma_t^b and fn <= 0     -> BENDING (|M| rb/I >= sigma_t^b): contact goes on
 *   tau >= sigma_s^b                   -> SHEAR: contact goes on, friction-capped
 */
#ifndef SNOWDEM_BOND_H
#define SNOWDEM_BOND_H

#include "core/sim.h"

/* Softening: once a bond's peak utilisation u = max(sigma / sigma_t^b,
 * tau / sigma_s^b) has passed 1, its springs carry the fraction
 * keep(u) = (u_f - u) / (u (u_f - 1)) of their undamaged forces, so the force
 * falls linearly from its peak to zero at u_f times the peak's deformation;
 * it breaks there.  u_f = 1 is PFC's elastic-brittle bond. */
static inline __attribute__((always_inline)) double bond_keep(double u_max, double u_fail)
{
    if (u_max <= 1.0 || u_fail <= 1.0) return 1.0; /* elastic; a brittle bond holds in full until it breaks */
    return u_max >= u_fail ? 0.0 : (u_fail - u_max) / (u_max * (u_fail - 1.0));
}

void bonds_alloc(Bonds *b, int cap);
void bonds_free(Bonds *b);
/* Append a bond between grains a and b of the given kind; rest length from
 * the current positions.  Returns its index. */
int bonds_add(Bonds *b, const Grains *g, int a, int c, int kind);
/* Order bonds so that unbreakable kinds come first (breakable[kind] = 0/1),
 * then build the per-grain incidence list. */
void bonds_finalize(Bonds *b, int n_grains, const int breakable[N_BOND_KINDS]);

/* Kernel constants of every bond (Bonds lane, cdamp) from the bond table,
 * the masses and the contact law: step_assemble calls it. */
void bonds_prepare(Bonds *b, const Grains *g, const ContactLaw *law);
/* The bond stage for one range (breakable: [n_stable, n) with failure checks,
 * else [0, n_stable) without), with or without the dashpot and the energy
 * accounting: one of eight compiled variants of one kernel, for the kernel
 * path of this process (simd.h).  The breakable stage leaves the number of
 * bonds at their failure point in each thread's CELL_FAILING (team.h). */
StageFn bond_stage(int breakable, int damping, int energy);
/* Dashpot dissipation of all bonds so far (J, energy accounting). */
double bond_dissipated(const Sim *s);
/* Break, in bond-id order, the bonds the kernel found at their failure point,
 * and log them: by one thread of the team (omp single), or by the caller. */
void bond_apply_breaks(Sim *s);
void bond_apply_breaks_serial(Sim *s);
/* Break bond k now (the saw's cut uses it too). */
void bond_break(Sim *s, int k, int mode);

double bond_elastic_energy(const Sim *s);
/* Broken bonds of the weak layer, its interfaces included. */
static inline int bonds_broken_weak_layer(const Bonds *b) { return b->n_broken[BOND_WL] + b->n_broken[BOND_INTERFACE]; }
int bonds_intact(const Bonds *b);

#endif
