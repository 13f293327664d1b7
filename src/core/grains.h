/* grains.h -- allocation and filling of the grain arrays (struct of arrays). */
#ifndef SNOWDEM_GRAINS_H
#define SNOWDEM_GRAINS_H

#include "core/sim.h"

void grains_alloc(Grains *g, int n);
void grains_free(Grains *g);
/* Set grain k: a disc of radius r (m) and density rho (kg/m^3) of depth (m). */
void grains_set(Grains *g, int k, double x, double y, double r, double rho, double depth, int layer, int fixed);
/* Mark the current positions as the rest reference for displacements. */
void grains_set_reference(Grains *g);

/* Incidence lists (per-grain pair lists in pair order). */
void incidence_build(Incidence *inc, int n_grains, int n_pairs, const int *pi, const int *pj);
void incidence_free(Incidence *inc);

/* Deterministic sum: fixed chunks summed in parallel, chunk partials added in
 * index order, so the result is the same for any thread count. */
typedef double (*TermFn)(const void *ctx, int k);
double det_sum(int n, TermFn term, const void *ctx);
/* The same sum with the terms of [lo, hi) written by one call to out[0 ..
 * hi - lo), at most 1024 at a time, so that they can be computed in a vector
 * loop; the sum is the same, bit for bit, as det_sum's over the same terms. */
typedef void (*TermsFn)(const void *ctx, int lo, int hi, double *out);
double det_sum_blocks(int n, TermsFn terms, const void *ctx);

#endif
