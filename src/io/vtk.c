/* vtk.c -- owns the visual outputs of a run: legacy VTK polydata of the grains
 * and of the bonds (for ParaView), and the grain snapshots as CSV (for gnuplot,
 * paper Fig. 7).  See vtk.h for the contents of each file.
 *
 * Format: VTK legacy ASCII, version 3.0, DATASET POLYDATA; every number is
 * printed with %.9g and z = 0 (the model is 2D).  Every file goes through
 * atomic_open()/atomic_commit(), so a reader never sees a half-written file.
 */
#include "io/vtk.h"

#include <math.h>

#include <stdio.h>

#include "io/atomic.h"
#include "io/outputs.h"

/* Header and POINTS block shared by both polydata files: the grain centres. */
static void write_header_points(FILE *f, const Sim *s, const char *what)
{
    const Grains *g = &s->g;
    fprintf(f, "# vtk DataFile Version 3.0\n");
    fprintf(f, "snowdem %s t=%.9g s step=%ld\n", what, s->t, s->step);
    fprintf(f, "ASCII\n");
    fprintf(f, "DATASET POLYDATA\n");
    fprintf(f, "POINTS %d double\n", g->n);
    for (int k = 0; k < g->n; k++) fprintf(f, "%.9g %.9g 0\n", g->x[k], g->y[k]);
}

void vtk_write_grains(const Sim *s, const char *dir, const char *name)
{
    const Grains *g = &s->g;
    const int n = g->n;
    AtomicFile a;
    FILE *f = atomic_open(&a, dir, name);

    write_header_points(f, s, "grains");
    if (n > 0) {
        /* one vertex cell per grain, so ParaView renders the points */
        fprintf(f, "VERTICES %d %d\n", n, 2 * n);
        for (int k = 0; k < n; k++) fprintf(f, "1 %d\n", k);

        fprintf(f, "POINT_DATA %d\n", n);
        fprintf(f, "SCALARS radius double 1\nLOOKUP_TABLE default\n");
        for (int k = 0; k < n; k++) fprintf(f, "%.9g\n", g->r[k]);
        fprintf(f, "SCALARS layer int 1\nLOOKUP_TABLE default\n");
        for (int k = 0; k < n; k++) fprintf(f, "%d\n", (int)g->layer[k]);
        fprintf(f, "SCALARS omega double 1\nLOOKUP_TABLE default\n");
        for (int k = 0; k < n; k++) fprintf(f, "%.9g\n", g->om[k]);
        fprintf(f, "VECTORS velocity double\n");
        for (int k = 0; k < n; k++) fprintf(f, "%.9g %.9g 0\n", g->vx[k], g->vy[k]);
        fprintf(f, "VECTORS displacement double\n");
        for (int k = 0; k < n; k++)
            fprintf(f, "%.9g %.9g 0\n", g->x[k] - g->x_ref[k], g->y[k] - g->y_ref[k]);
    }
    atomic_commit(&a);
}

void vtk_write_bonds(const Sim *s, const char *dir, const char *name)
{
    const Bonds *b = &s->b;
    const int nb = b->n;
    AtomicFile a;
    FILE *f = atomic_open(&a, dir, name);

    write_header_points(f, s, "bonds");
    if (nb > 0) {
        /* one line cell per bond, broken ones included */
        fprintf(f, "LINES %d %d\n", nb, 3 * nb);
        for (int k = 0; k < nb; k++) fprintf(f, "2 %d %d\n", b->i[k], b->j[k]);

        fprintf(f, "CELL_DATA %d\n", nb);
        fprintf(f, "SCALARS intact int 1\nLOOKUP_TABLE default\n");
        for (int k = 0; k < nb; k++) fprintf(f, "%d\n", b->intact[k] ? 1 : 0);
        fprintf(f, "SCALARS mode int 1\nLOOKUP_TABLE default\n");
        for (int k = 0; k < nb; k++) fprintf(f, "%d\n", (int)b->mode[k]);
        fprintf(f, "SCALARS kind int 1\nLOOKUP_TABLE default\n");
        for (int k = 0; k < nb; k++) fprintf(f, "%d\n", (int)b->kind[k]);
        fprintf(f, "SCALARS fn double 1\nLOOKUP_TABLE default\n");
        for (int k = 0; k < nb; k++) fprintf(f, "%.9g\n", b->fn[k]);
        fprintf(f, "SCALARS fs double 1\nLOOKUP_TABLE default\n");
        for (int k = 0; k < nb; k++) fprintf(f, "%.9g\n", b->fs[k]);
        fprintf(f, "SCALARS moment double 1\nLOOKUP_TABLE default\n");
        for (int k = 0; k < nb; k++) fprintf(f, "%.9g\n", b->mom[k]);
    }
    atomic_commit(&a);
}

void snapshot_write(const Sim *s, const char *dir, const char *name)
{
    const Grains *g = &s->g;
    AtomicFile a;
    FILE *f = atomic_open(&a, dir, name);

    out_csv_header(f, OG_snapshot);
    for (int k = 0; k < g->n; k++)
        fprintf(f, "%.9g,%.9g,%.9g,%d,%.9g,%.9g\n", g->x[k], g->y[k], g->r[k], (int)g->layer[k],
                g->x[k] - g->x_ref[k], g->y[k] - g->y_ref[k]);
    atomic_commit(&a);
}

/* ---- the dump schedule and the ParaView collections ----------------------- */

double vtk_schedule_next(VtkSchedule *v, const Params *p, double half_dt, int advance)
{
    const TimeList *vt = &p->output_vtk_times;
    const double dt_i = p->output_vtk_interval;
    const double a = v->next_time < vt->n ? vt->t[v->next_time] : INFINITY;
    double b = dt_i > 0.0 ? (double)v->next_tick * dt_i : INFINITY;
    if (b > p->run_t_end + half_dt) b = INFINITY;
    const double t = fmin(a, b);
    if (advance && isfinite(t)) {
        if (a <= t + half_dt) v->next_time++; /* equal within half a step: one dump */
        if (b <= t + half_dt) v->next_tick++;
    }
    return t;
}

/* Decimals that print x exactly enough to tell dumps apart: 3 to 9. */
static int decimals_for(double x)
{
    int d = 3;
    while (d < 9 && fabs(x * pow(10.0, d) - round(x * pow(10.0, d))) > 1e-6 * fmax(1.0, fabs(x) * pow(10.0, d))) d++;
    return d;
}

/* Decimals of the names: 3, or what the interval and the listed times need
 * (0.0005 -> 4), so that no two dumps share a name. */
static int name_decimals(const Params *p)
{
    int d = p->output_vtk_interval > 0.0 ? decimals_for(p->output_vtk_interval) : 3;
    for (int k = 0; k < p->output_vtk_times.n; k++) {
        const int dk = decimals_for(p->output_vtk_times.t[k]);
        if (dk > d) d = dk;
    }
    return d;
}

void vtk_dump_name(char *buf, size_t n, const Params *p, const char *what, double t)
{
    snprintf(buf, n, "%s_%.*f.vtk", what, name_decimals(p), t);
}

void vtk_write_dump(const Sim *s, const char *dir, double t)
{
    char name[96];
    vtk_dump_name(name, sizeof name, &s->p, "grains", t);
    vtk_write_grains(s, dir, name);
    vtk_dump_name(name, sizeof name, &s->p, "bonds", t);
    vtk_write_bonds(s, dir, name);
}

void vtk_write_collections(const Params *p, const char *dir, double t_last, double half_dt)
{
    static const char *const what[2] = { "grains", "bonds" };
    for (int k = 0; k < 2; k++) {
        VtkSchedule v = { 0, 0 };
        double t = vtk_schedule_next(&v, p, half_dt, 0);
        if (!(t <= t_last + half_dt)) return; /* no dump yet */
        char pvd[32], name[96];
        snprintf(pvd, sizeof pvd, "%s.pvd", what[k]);
        AtomicFile af;
        FILE *f = atomic_open(&af, dir, pvd);
        fprintf(f, "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n");
        for (; t <= t_last + half_dt; t = vtk_schedule_next(&v, p, half_dt, 0)) {
            vtk_dump_name(name, sizeof name, p, what[k], t);
            fprintf(f, "    <DataSet timestep=\"%.9g\" part=\"0\" file=\"%s\"/>\n", t, name);
            vtk_schedule_next(&v, p, half_dt, 1);
        }
        fprintf(f, "  </Collection>\n</VTKFile>\n");
        atomic_commit(&af);
    }
}
