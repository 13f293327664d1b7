/* energy.c -- see energy.h. */
#include "integrate/energy.h"

#include "io/jsonio.h"
#include "io/outputs.h"

#include <math.h>
#include <string.h>

#include "bond/bond.h"
#include "contact/contact.h"
#include "core/grains.h"
#include "integrate/integrate.h"

static double pot0; /* potential energy at t = 0 (J) */

static double contact_diss_term(const void *ctx, int k) { return ((const Sim *)ctx)->c.diss[k]; }

static double elastic_now(const Sim *s)
{
    return bond_elastic_energy(s) + (s->p.effects_contacts ? contact_elastic_energy(s) : 0.0) + s->saw.elastic;
}

void energy_begin(Sim *s)
{
    if (!s->energy.on) return;
    s->energy.contacts_folded = 0.0;
    s->energy.broken = 0.0;
    if (s->b.diss) memset(s->b.diss, 0, (size_t)s->b.n * sizeof(double));
    if (s->c.diss) memset(s->c.diss, 0, (size_t)s->c.n * sizeof(double));
    /* the dashpot forces of the last settling step are those of the state at t = 0 */
    s->saw.work = s->saw.diss = 0.0;
    pot0 = gravity_potential(s);
    s->energy.e0 = kinetic_energy(s) + elastic_now(s);
}

EnergyReport energy_report(const Sim *s)
{
    EnergyReport e;
    memset(&e, 0, sizeof e);
    e.kinetic = kinetic_energy(s);
    e.elastic = elastic_now(s);
    e.potential = gravity_potential(s);
    e.work_gravity = pot0 - e.potential;
    e.work_saw = s->saw.work;
    e.diss_contacts = s->energy.contacts_folded + det_sum(s->c.n, contact_diss_term, s);
    e.diss_bonds = bond_dissipated(s);
    e.broken = s->energy.broken;
    e.diss_blade = s->saw.diss;
    e.dissipated = e.diss_contacts + e.diss_bonds + e.broken + e.diss_blade;
    const double work = fabs(e.work_gravity) + fabs(e.work_saw);
    const double imbalance = e.kinetic + e.elastic - s->energy.e0 - e.work_gravity - e.work_saw + e.dissipated;
    e.balance_error = work > 0.0 ? imbalance / work : NAN;
    return e;
}

json_t *energy_json(const EnergyReport *e)
{
    json_t *o = jo_object();
    out_num(o, O_energy_kinetic_j, e->kinetic);
    out_num(o, O_energy_elastic_j, e->elastic);
    out_num(o, O_energy_work_gravity_j, e->work_gravity);
    out_num(o, O_energy_work_saw_j, e->work_saw);
    out_num(o, O_energy_dissipated_contacts_j, e->diss_contacts);
    out_num(o, O_energy_dissipated_bonds_j, e->diss_bonds);
    out_num(o, O_energy_broken_bonds_j, e->broken);
    out_num(o, O_energy_dissipated_blade_j, e->diss_blade);
    out_num(o, O_energy_dissipated_j, e->dissipated);
    out_num(o, O_energy_balance_error, e->balance_error);
    return o;
}
