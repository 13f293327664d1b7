/* energy.h -- the energy balance of a run (analysis.energy).
 *
 * From t = 0 (after settling) on:
 *   E_mech(t) - E_mech(0) = W_gravity + W_saw - D
 * E_mech = kinetic + elastic (bonds, contacts, blade contacts); W_gravity =
 * -(change of the potential energy); W_saw = work of the blade on the grains;
 * D = dissipated by the contact and bond dashpots, by friction (sliding and
 * opening contacts), by local damping (run.damping: per grain, in the kick;
 * integrate.c), and released when bonds broke.  The kernels keep the
 * dissipation per pair (variants compiled with the ENERGY flag, so a scene
 * without analysis.energy pays nothing); sums are taken in pair order.
 * balance_error = (E_mech(t) - E_mech(0) - W_gravity - W_saw + D) / (|W_gravity| + |W_saw|).
 */
#ifndef SNOWDEM_ENERGY_H
#define SNOWDEM_ENERGY_H

#include <stdio.h>

#include <jansson.h>

#include "core/sim.h"

typedef struct {
    double kinetic, elastic, potential;      /* J, now */
    double work_gravity, work_saw;           /* J since t = 0 */
    double diss_contacts, diss_bonds, broken, diss_blade, diss_damping, dissipated; /* J since t = 0 */
    double balance_error;                    /* relative to the work done; NAN if none */
} EnergyReport;

/* Start the accounting at the current state (call after step_prime at t = 0). */
void energy_begin(Sim *s);
EnergyReport energy_report(const Sim *s);
/* The "energy" member of summary.json (an object), indented by two spaces. */
json_t *energy_json(const EnergyReport *e); /* the report as a JSON object (jsonio.h) */

#endif
