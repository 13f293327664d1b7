/* series.c -- see series.h. */
#include "analysis/series.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "io/outputs.h"

static void points_add(Points *p, double t, double x)
{
    if (p->n == p->cap) {
        p->cap = p->cap ? 2 * p->cap : 64;
        p->t = dem_realloc(p->t, (size_t)p->cap * sizeof *p->t);
        p->x = dem_realloc(p->x, (size_t)p->cap * sizeof *p->x);
    }
    p->t[p->n] = t;
    p->x[p->n++] = x;
}

static void points_free(Points *p)
{
    free(p->t);
    free(p->x);
    memset(p, 0, sizeof *p);
}

void series_init(Series *r)
{
    memset(r, 0, sizeof *r);
    r->sxx_best = r->sxx_best_x = r->sxx_best_t = NAN;
    r->t_front_end = NAN;
}

void series_open(Series *r, const char *dir)
{
    FILE *f = atomic_open(&r->out, dir, "analysis.csv");
    out_csv_header(f, OG_series);
}

void series_add(Series *r, const SeriesSample *s, int after_onset, double L, double end_gap)
{
    if (r->out.f)
        fprintf(r->out.f, "%.6f,%.6f,%.6f,%.6g,%.6g,%.6g\n", s->t, s->saw_x, s->front_x, s->sxx_max, s->sxx_max_x,
                s->sxx_beam);
    if (r->advances.n == 0 || r->advances.x[r->advances.n - 1] != s->front_x) points_add(&r->advances, s->t, s->front_x);
    /* the fit: after the onset, 10 % .. 90 % of the column, one point per advance */
    if (after_onset && s->front_x > 0.1 * L && s->front_x < 0.9 * L &&
        (r->fit.n == 0 || r->fit.x[r->fit.n - 1] != s->front_x))
        points_add(&r->fit, s->t, s->front_x);
    if (isfinite(s->sxx_max) && !(s->sxx_max <= r->sxx_best)) {
        r->sxx_best = s->sxx_max;
        r->sxx_best_x = s->sxx_max_x;
        r->sxx_best_t = s->t;
    }
    if (isnan(r->t_front_end) && s->front_x >= L - end_gap) r->t_front_end = s->t;
    r->front_last = s->front_x;
    r->n++;
}

double series_front_at(const Series *r, double t)
{
    double x = NAN;
    for (int k = 0; k < r->advances.n && r->advances.t[k] <= t + 1e-12; k++) x = r->advances.x[k];
    return x;
}

int series_commit(Series *r) { return r->out.f ? atomic_commit(&r->out) : 0; }

void series_free(Series *r)
{
    if (r->out.f) atomic_abort(&r->out);
    points_free(&r->advances);
    points_free(&r->fit);
    series_init(r);
}
