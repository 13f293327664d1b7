/* streams.c -- see streams.h. */
#include "run/streams.h"

#include <stdio.h>

#include "bond/bond.h"
#include "contact/contact.h"
#include "integrate/energy.h"
#include "integrate/integrate.h"
#include "run/record.h"

static void timeseries_header(FILE *f)
{
    fprintf(f, "t_s,saw_x_m,kinetic_j,bond_elastic_j,contact_elastic_j,gravity_potential_j,"
               "broken_slab,broken_wl,contacts,saw_force_n,work_gravity_j,work_saw_j,dissipated_j,energy_balance_error\n");
}

static void timeseries_row(const Sim *s, FILE *f)
{
    fprintf(f, "%.6f,%.6f,%.9g,%.9g,%.9g,%.9g,%d,%d,%d,%.9g", s->t, s->saw.x_tip, kinetic_energy(s),
            bond_elastic_energy(s), s->p.effects_contacts ? contact_elastic_energy(s) : 0.0, gravity_potential(s),
            s->b.n_broken[BOND_SLAB], bonds_broken_weak_layer(&s->b), s->c.n, s->saw.fx_total);
    if (s->energy.on) {
        const EnergyReport e = energy_report(s);
        fprintf(f, ",%.9g,%.9g,%.9g,%.6e\n", e.work_gravity, e.work_saw, e.dissipated, e.balance_error);
    } else {
        fprintf(f, ",nan,nan,nan,nan\n");
    }
}

void run_streams_init(Sim *s, RunStreams *st)
{
    markers_init(&st->markers, s);
    insitu_init(&st->ana, s);
}

void run_streams_open(RunStreams *st, const char *dir)
{
    insitu_open(&st->ana, dir);
    timeseries_header(atomic_open(&st->ts, dir, STREAM_TIMESERIES));
    markers_write_header(atomic_open(&st->mk, dir, STREAM_MARKERS));
}

void run_streams_write_due(RunStreams *st, Sim *s, const char *dir)
{
    const double eps = 0.5 * s->dt;
    char name[64];
    if (s->t + eps >= st->next_out) {
        timeseries_row(s, st->ts.f);
        markers_write(&st->markers, s, st->mk.f, NULL); /* streamed: the analysis reads the file back */
        st->next_out += s->p.output_interval;
    }
    const TimeList *sn = &s->p.output_snapshot_times;
    for (double tv; s->t + eps >= (tv = vtk_schedule_next(&st->vtk, &s->p, eps, 0));) {
        vtk_write_dump(s, dir, tv);
        vtk_schedule_next(&st->vtk, &s->p, eps, 1);
    }
    while (st->next_snap < sn->n && s->t + eps >= sn->t[st->next_snap]) {
        snprintf(name, sizeof name, "snap_%.3f.csv", sn->t[st->next_snap]);
        snapshot_write(s, dir, name);
        insitu_stress_map(&st->ana, s, dir, sn->t[st->next_snap]);
        st->next_snap++;
    }
}

int run_streams_snapshot_due(const RunStreams *st, const Sim *s, double t)
{
    const TimeList *sn = &s->p.output_snapshot_times;
    return st->next_snap < sn->n && t + 0.5 * s->dt >= sn->t[st->next_snap];
}

int run_streams_commit(RunStreams *st)
{
    int ok = atomic_commit(&st->ts) == 0;
    ok &= atomic_commit(&st->mk) == 0;
    return ok ? 0 : -1;
}

void run_streams_free(RunStreams *st)
{
    markers_free(&st->markers);
    insitu_free(&st->ana);
}
