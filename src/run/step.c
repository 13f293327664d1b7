/* step.c -- stage list of one time step.  See step.h. */
#include "step.h"

#include <stdio.h>
#include <string.h>

#include "clock.h"

#include "bond.h"
#include "contact.h"
#include "error.h"
#include "integrate.h"
#include "neigh.h"
#include "rig.h"
#include "saw.h"

void step_add(Sim *s, const char *name, StageFn fn, int timer)
{
    DEM_CHECK(s->n_stages < MAX_STAGES, "too many stages");
    s->stage[s->n_stages++] = (Stage){name, fn, timer};
}

void step_prepend(Sim *s, const char *name, StageFn fn, int timer)
{
    DEM_CHECK(s->n_stages < MAX_STAGES, "too many stages");
    memmove(s->stage + 1, s->stage, (size_t)s->n_stages * sizeof(Stage));
    s->stage[0] = (Stage){name, fn, timer};
    s->n_stages++;
}

static StageFn pick_gather(int bonds, int contacts)
{
    if (bonds) return contacts ? gather_forces : gather_forces_bonds_only;
    return contacts ? gather_forces_contacts_only : gather_forces_none;
}

static StageFn pick_kick(int gravity, int settling)
{
    if (gravity) return settling ? integrate_kick_gravity_damped : integrate_kick_gravity;
    return settling ? integrate_kick_damped : integrate_kick;
}

void step_assemble(Sim *s, int settling)
{
    const Params *p = &s->p;
    const int contacts = p->effects_contacts, bonds = s->b.n > 0;
    const int saw = p->effects_saw && !settling, damp = p->effects_damping;
    s->n_stages = 0;
    if (s->n_rigs > 0) step_add(s, "rig", rig_move, T_SAW);
    if (contacts) step_add(s, "neighbours", neigh_update, T_NEIGH);
    if (saw && s->saw.mode == SAW_CUT) step_add(s, "saw_cut", saw_cut, T_SAW);
    const int energy = s->energy.on && !settling;
    if (contacts) step_add(s, "contacts", contact_stage(p->effects_friction, damp, energy), T_CONTACT);
    if (s->b.n_stable > 0) step_add(s, "bonds", bond_stage(0, damp, energy), T_BOND);
    if (s->b.n_stable < s->b.n) step_add(s, "bonds_breakable", bond_stage(1, damp, energy), T_BOND);
    step_add(s, "gather", pick_gather(bonds, contacts), T_GATHER);
    if (saw && s->saw.mode == SAW_BLADE)
        step_add(s, "saw_blade", p->effects_friction ? saw_blade : saw_blade_frictionless, T_SAW);
    step_add(s, "kick", pick_kick(p->effects_gravity, settling || s->local_damping > 0.0), T_INTEGRATE);
    if (s->b.n_stable < s->b.n) step_add(s, "breaks", bond_apply_breaks, T_BREAK);
}

/* Every thread of the team runs every stage; stages share out their loops
 * (orphaned `omp for`, implicit barrier at the end) and run serial parts in
 * `omp single`.  Timers are kept by the primary thread. */
static void run_stages(Sim *s)
{
    for (int k = 0; k < s->n_stages; k++) {
        double t0 = wall_clock();
        s->stage[k].fn(s);
#pragma omp master
        s->timer[s->stage[k].timer] += wall_clock() - t0;
    }
}

void step_prime(Sim *s)
{
    double dt = s->dt;
    s->dt = 0.0; /* no history increments, no velocity change: forces only */
    run_stages(s);
    s->dt = dt;
}

/* Call from every thread of a parallel region (or serially). */
void step_once(Sim *s)
{
    double t0 = wall_clock();
    integrate_kick_drift(s);
#pragma omp master
    s->timer[T_INTEGRATE] += wall_clock() - t0;
    run_stages(s);
#pragma omp single
    {
        s->step++;
        s->t += s->dt;
    }
}

void step_describe(const Sim *s, char *buf, size_t len)
{
    size_t used = 0;
    buf[0] = '\0';
    for (int k = 0; k < s->n_stages && used < len; k++)
        used += (size_t)snprintf(buf + used, len - used, "%s%s", k ? "," : "", s->stage[k].name);
}
