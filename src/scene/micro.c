/* micro.c -- see micro.h for the relations and their derivation. */
#include "micro.h"

#include <math.h>

#include "contact.h"

double micro_depth(const Params *p) { return M_PI * p->slab_grain_radius; }

double micro_slab_grain_density(const Params *p) { return p->slab_density / (M_PI / 4.0); }

double micro_slab_bond_stiffness(const Params *p)
{
    return p->slab_youngs_modulus * micro_depth(p) - p->contact_normal_stiffness;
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
    k.kcn = p->contact_normal_stiffness;
    k.kcs = p->contact_normal_stiffness / p->contact_stiffness_ratio;
    return k;
}

BondKindParams micro_slab_bond(const Params *p)
{
    const double kbar = micro_slab_bond_stiffness(p);
    BondKindParams k = bond_kind(p, kbar, p->slab_grain_radius);
    const double share = kbar / (kbar + p->contact_normal_stiffness); /* the bond's part of the chain force */
    k.sig_t = isinf(p->slab_tensile_strength) ? INFINITY : p->slab_tensile_strength * share;
    k.sig_s = k.sig_t / p->slab_strength_ratio;
    return k;
}

BondKindParams micro_wl_bond(const Params *p)
{
    BondKindParams k = bond_kind(p, p->weak_layer_bond_stiffness, 0.5 * p->slab_grain_radius);
    k.sig_t = p->weak_layer_bond_tensile_strength;
    k.sig_s = k.sig_t / p->weak_layer_strength_ratio;
    return k;
}

BondKindParams micro_interface_bond(const Params *p)
{
    BondKindParams k = micro_wl_bond(p);
    k.sig_t *= p->weak_layer_interface_strength_factor;
    k.sig_s *= p->weak_layer_interface_strength_factor;
    return k;
}

ContactLaw micro_contact_law(const Params *p)
{
    ContactLaw law;
    law.kn = p->contact_normal_stiffness;
    law.ks = p->contact_normal_stiffness / p->contact_stiffness_ratio;
    law.mu = p->contact_friction;
    law.damp_ratio = contact_damping_ratio(p->contact_restitution);
    return law;
}
