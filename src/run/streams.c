/* streams.c -- see streams.h. */
#include "run/streams.h"

#include <stdio.h>

#include "bond/bond.h"
#include "contact/contact.h"
#include "integrate/energy.h"
#include "integrate/integrate.h"
#include "io/outputs.h"

static void timeseries_header(FILE *f) { out_csv_header(f, OG_timeseries); }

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
    frames_init(&st->frames, s);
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
    if (s->t + eps >= st->next_out) {
        timeseries_row(s, st->ts.f);
        markers_write(&st->markers, s, st->mk.f); /* streamed: the analysis reads the file back */
        st->next_out += s->p.output_interval;
    }
    frames_write_due(&st->frames, s, &st->ana, dir);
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
    frames_free(&st->frames);
}
