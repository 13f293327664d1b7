/* micro.c -- see micro.h for the relations and their derivation. */
#include "scene/micro.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_roots.h>
#include <math.h>

#include "contact/contact.h"

double micro_depth(const Params *p) { return M_PI * p->slab_grain_radius; }

/* Springs are given for the paper's slice (r = 1 cm, depth pi cm) and scale
 * with the slice's depth: per unit depth the contacts and the weak layer stay
 * the same material whatever the slab's grain radius. */
#define REFERENCE_DEPTH (M_PI * 0.01)
double micro_spring_scale(const Params *p) { return micro_depth(p) / REFERENCE_DEPTH; }

double micro_contact_stiffness(const Params *p) { return p->contact_normal_stiffness * micro_spring_scale(p); }

double micro_slab_grain_density(const Params *p) { return p->slab_density / (M_PI / 4.0); }

double micro_slab_bond_stiffness(const Params *p)
{
    return p->slab_youngs_modulus * micro_depth(p) - micro_contact_stiffness(p);
}

double micro_youngs_modulus(double kn, double kbar_n, double r) { return (kn + kbar_n) / (M_PI * r); }

/* Common part: stiffnesses and section of a bond of radius rb. */
static BondKindParams bond_kind(const Params *p, double kbar_n, double rb)
{
    BondKindParams k;
    const double d = micro_depth(p);
    k.kn = kbar_n;
    k.ks = kbar_n / p->contact_stiffness_ratio;
    k.rb = rb;
    k.area = 2.0 * rb * d;
    k.inertia = 2.0 * d * rb * rb * rb / 3.0;
    k.km = kbar_n * k.inertia / k.area;
    k.kcn = micro_contact_stiffness(p);
    k.kcs = k.kcn / p->contact_stiffness_ratio;
    k.u_fail = 1.0;
    return k;
}

/* A lattice bond across a crack owns 2 r d of its surface; at its peak it
 * carries sigma_t 2 r d after a stretch 2 r sigma_t / E, and softening to
 * zero at u_f times that stretch takes the triangle u_f r sigma_t^2 / E per
 * unit area -- in pure tension.  A crack through the lattice takes less:
 * at its tip the faces rotate, the rim stress counts the moment
 * (|M| r_b / I), and the bonds reach u_f having stretched less; the local
 * snap of each break, damped, adds some back.  `pst calibrate slab`'s
 * notched fracture test (src/lab/lab.c, docs/MODEL.md section 12) measures
 * the crack's energy as the efficiency k(u_f) = G_f E / (u_f r sigma_t^2):
 *     k(u) = 1 - SLAB_CRACK_A u^-SLAB_CRACK_P          (u_f = 3 ... 12)
 * (the rotation's share falls as the process zone spans more grains; k -> 1
 * is the continuum limit, assumed), and below u_f = 3 a floor, G_f =
 * SLAB_LATTICE_FLOOR r sigma_t^2 / E whatever u_f (every break snaps: the
 * lattice cannot be more brittle than that).  All three are fitted.  So u_f
 * solves u_f k(u_f) = l / r, which gives G_f = l sigma_t^2 / E wherever
 * l >= floor x r; a coarser lattice keeps the paper's brittle bonds (u_f =
 * 1: the same G_f, the floor). */
#define SLAB_CRACK_A 0.46
#define SLAB_CRACK_P 0.24
#define SLAB_LATTICE_FLOOR 2.0

/* u k(u) - l/r: increasing on u >= 1 (its slope 1 - A (1 - P) u^-P > 0). */
static double crack_energy_gap(double u, void *l_over_r)
{
    return u - SLAB_CRACK_A * pow(u, 1.0 - SLAB_CRACK_P) - *(const double *)l_over_r;
}

double micro_slab_bond_softening(const Params *p)
{
    double lr = p->slab_fracture_length / p->slab_grain_radius;
    if (!(lr >= SLAB_LATTICE_FLOOR)) return 1.0;
    /* bracketed by u k(u) >= (1 - A) u: u <= (l/r) / (1 - A) */
    gsl_function F = {crack_energy_gap, &lr};
    gsl_root_fsolver *slv = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
    gsl_root_fsolver_set(slv, &F, 1.0, lr / (1.0 - SLAB_CRACK_A));
    int status = GSL_CONTINUE;
    for (int it = 0; it < 100 && status == GSL_CONTINUE; it++) {
        gsl_root_fsolver_iterate(slv);
        status = gsl_root_test_interval(gsl_root_fsolver_x_lower(slv), gsl_root_fsolver_x_upper(slv), 0.0, 1e-12);
    }
    const double u = gsl_root_fsolver_root(slv);
    gsl_root_fsolver_free(slv);
    return u;
}

double micro_slab_fracture_energy(const Params *p)
{
    const double st = p->slab_tensile_strength, l = fmax(p->slab_fracture_length, SLAB_LATTICE_FLOOR * p->slab_grain_radius);
    return isinf(st) ? INFINITY : l * st * st / p->slab_youngs_modulus;
}

BondKindParams micro_slab_bond(const Params *p)
{
    const double kbar = micro_slab_bond_stiffness(p);
    BondKindParams k = bond_kind(p, kbar, p->slab_grain_radius);
    const double share = kbar / (kbar + micro_contact_stiffness(p)); /* the bond's part of the chain force */
    k.sig_t = isinf(p->slab_tensile_strength) ? INFINITY : p->slab_tensile_strength * share;
    k.sig_s = k.sig_t / p->slab_strength_ratio;
    k.u_fail = micro_slab_bond_softening(p);
    return k;
}

/* The WL's bond strengths scale with its macroscopic strengths through the two
 * constants found by the virtual mixed-mode tests (src/lab/calibrate.c): the
 * triangles fail in tension at their legs (tensile strength of the bonds) and
 * in compression at their feet (shear strength of the bonds). */
double micro_wl_grain_radius(const Params *p)
{
    return p->weak_layer_grain_radius > 0.0 ? p->weak_layer_grain_radius : 0.5 * p->slab_grain_radius;
}

BondKindParams micro_wl_bond(const Params *p)
{
    const double rb = micro_wl_grain_radius(p);
    BondKindParams k = bond_kind(p, p->weak_layer_bond_stiffness * micro_spring_scale(p), rb);
    k.u_fail = p->weak_layer_bond_softening;
    const double sc = p->weak_layer_compressive_strength;
    k.sig_t = isinf(sc) ? INFINITY : p->weak_layer_bond_tension_per_pa * p->weak_layer_tension_compression_ratio * sc;
    k.sig_s = isinf(sc) ? INFINITY : p->weak_layer_bond_shear_per_pa * sc;
    return k;
}

/* The weak layer's top grains are bonded to the slab with the weak layer's
 * own bond (its section that of a weak-layer grain whatever the slab's grain
 * size, so that refining the slab leaves the layer as it is); a kind of its
 * own only so that breakage at the interface is logged apart. */
BondKindParams micro_interface_bond(const Params *p) { return micro_wl_bond(p); }

ContactLaw micro_contact_law(const Params *p)
{
    ContactLaw law;
    law.kn = micro_contact_stiffness(p);
    law.ks = law.kn / p->contact_stiffness_ratio;
    law.mu = p->contact_friction;
    law.damp_ratio = contact_damping_ratio(p->contact_restitution);
    return law;
}
