/* grains.c -- grain arrays, incidence lists, deterministic reductions.
 *
 * Owns the memory of the Grains struct of arrays and the Incidence lists
 * through which each grain gathers the forces of its pairs.
 */
#include "core/grains.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "core/error.h"

#define DS_CHUNK 1024
/* Fewer chunks are summed by the calling thread: a team forked for a few
 * thousand terms costs more than it saves, and far more when a core is busy
 * (the energies of small scenes are summed at every output row). */
#define DS_PARALLEL_MIN_CHUNKS 4

/* Whether a sum may fork a team of its own: only outside every parallel
 * region, inactive ones included.  The step loop runs its one-thread
 * segments in an inactive region (step.c); a sum forked there (the energies
 * of each output row) woke the idle second thread each time, and on a busy
 * machine waited a time slice for it: 1.2 s of output in a 12.9 s run of
 * params/hard/long_column.ini under one competing process, 0.08 s on one
 * thread.  Inside an active region nested teams are off anyway. */
static int ds_may_fork(void)
{
#ifdef _OPENMP
    return omp_get_level() == 0;
#else
    return 0;
#endif
}

void grains_alloc(Grains *g, int n)
{
    memset(g, 0, sizeof *g);
    g->n = n;
    double **dbl[] = {&g->x, &g->y, &g->vx, &g->vy, &g->th, &g->om, &g->fx, &g->fy, &g->tq,
                      &g->r, &g->m, &g->inv_m, &g->moi, &g->inv_moi, &g->x_ref, &g->y_ref,
                      &g->x_build, &g->y_build};
    for (size_t k = 0; k < sizeof dbl / sizeof dbl[0]; k++) *dbl[k] = dem_calloc((size_t)n, sizeof(double));
    g->layer = dem_calloc((size_t)n, 1);
}

void grains_alloc_damping(Grains *g)
{
    double **dbl[] = {&g->damp_fx, &g->damp_fy, &g->damp_tq, &g->damp_diss};
    for (size_t k = 0; k < sizeof dbl / sizeof dbl[0]; k++)
        if (!*dbl[k]) *dbl[k] = dem_calloc((size_t)(g->n ? g->n : 1), sizeof(double));
}

void grains_free(Grains *g)
{
    double *dbl[] = {g->x, g->y, g->vx, g->vy, g->th, g->om, g->fx, g->fy, g->tq, g->r, g->m,
                     g->inv_m, g->moi, g->inv_moi, g->x_ref, g->y_ref, g->x_build, g->y_build,
                     g->damp_fx, g->damp_fy, g->damp_tq, g->damp_diss};
    for (size_t k = 0; k < sizeof dbl / sizeof dbl[0]; k++) free(dbl[k]);
    free(g->layer);
    memset(g, 0, sizeof *g);
}

void grains_set(Grains *g, int k, double x, double y, double r, double rho, double depth, int layer, int fixed)
{
    g->x[k] = x;
    g->y[k] = y;
    g->r[k] = r;
    g->m[k] = rho * M_PI * r * r * depth;
    g->moi[k] = 0.5 * g->m[k] * r * r;
    g->inv_m[k] = fixed ? 0.0 : 1.0 / g->m[k];
    g->inv_moi[k] = fixed ? 0.0 : 1.0 / g->moi[k];
    g->layer[k] = (uint8_t)layer;
}

void grains_set_reference(Grains *g)
{
    memcpy(g->x_ref, g->x, (size_t)g->n * sizeof(double));
    memcpy(g->y_ref, g->y, (size_t)g->n * sizeof(double));
}

/* Counting sort by grain: serial and in pair order, hence deterministic. */
void incidence_build(Incidence *inc, int n_grains, int n_pairs, const int *pi, const int *pj)
{
    if (!inc->off) inc->off = dem_calloc((size_t)n_grains + 1, sizeof(int));
    if (2 * n_pairs > inc->cap_ent) {
        inc->cap_ent = 2 * n_pairs + n_pairs / 4 + 16;
        inc->ent = dem_realloc(inc->ent, (size_t)inc->cap_ent * sizeof(int));
    }
    int *off = inc->off;
    memset(off, 0, ((size_t)n_grains + 1) * sizeof(int));
    for (int k = 0; k < n_pairs; k++) {
        off[pi[k] + 1]++;
        off[pj[k] + 1]++;
    }
    for (int q = 0; q < n_grains; q++) off[q + 1] += off[q];
    int *fill = dem_malloc((size_t)n_grains * sizeof(int));
    memcpy(fill, off, (size_t)n_grains * sizeof(int));
    for (int k = 0; k < n_pairs; k++) {
        inc->ent[fill[pi[k]]++] = 2 * k;
        inc->ent[fill[pj[k]]++] = 2 * k + 1;
    }
    free(fill);
    inc->n_ent = 2 * n_pairs;
}

void incidence_free(Incidence *inc)
{
    free(inc->off);
    free(inc->ent);
    memset(inc, 0, sizeof *inc);
}

double det_sum_blocks(int n, TermsFn terms, const void *ctx)
{
    int nchunk = (n + DS_CHUNK - 1) / DS_CHUNK;
    if (nchunk == 0) return 0.0;
    double stack_part[64];
    double *part = nchunk <= 64 ? stack_part : dem_malloc((size_t)nchunk * sizeof(double));
#pragma omp parallel for schedule(static) if (nchunk >= DS_PARALLEL_MIN_CHUNKS && ds_may_fork())
    for (int c = 0; c < nchunk; c++) {
        int lo = c * DS_CHUNK, hi = lo + DS_CHUNK < n ? lo + DS_CHUNK : n;
        double buf[DS_CHUNK];
        terms(ctx, lo, hi, buf);
        double s = 0.0;
        for (int k = 0; k < hi - lo; k++) s += buf[k]; /* in index order: the bits of the term-by-term sum */
        part[c] = s;
    }
    double total = 0.0;
    for (int c = 0; c < nchunk; c++) total += part[c];
    if (part != stack_part) free(part);
    return total;
}

typedef struct {
    TermFn term;
    const void *ctx;
} OneByOne;

static void one_by_one(const void *ctx, int lo, int hi, double *out)
{
    const OneByOne *o = ctx;
    for (int k = lo; k < hi; k++) out[k - lo] = o->term(o->ctx, k);
}

double det_sum(int n, TermFn term, const void *ctx)
{
    const OneByOne o = {term, ctx};
    return det_sum_blocks(n, one_by_one, &o);
}
