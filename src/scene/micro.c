/* micro.c -- see micro.h for the relations and their derivation. */
#include "scene/micro.h"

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

/* A lattice bond across a crack owns 2 r d of its surface; softening to zero
 * at u_f times its peak stretch 2 r sigma_t / E it takes u_f r sigma_t^2 / E
 * per unit area, so u_f = l / r gives G_f = l sigma_t^2 / E at any r. */
double micro_slab_bond_softening(const Params *p)
{
    return fmax(1.0, p->slab_fracture_length / p->slab_grain_radius);
}

double micro_slab_fracture_energy(const Params *p)
{
    const double st = p->slab_tensile_strength;
    return isinf(st) ? INFINITY : micro_slab_bond_softening(p) * p->slab_grain_radius * st * st / p->slab_youngs_modulus;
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
