/* builder.c -- see builder.h. */
#include "scene/builder.h"

#include <stdlib.h>
#include <string.h>

#include "bond/bond.h"
#include "core/error.h"
#include "core/grains.h"

void builder_init(Builder *b) { memset(b, 0, sizeof *b); }

void builder_free(Builder *b)
{
    void *all[] = {b->x, b->y, b->r, b->rho, b->layer, b->fixed, b->bi, b->bj, b->bkind, b->rank};
    for (size_t k = 0; k < sizeof all / sizeof all[0]; k++) free(all[k]);
    memset(b, 0, sizeof *b);
}

int builder_grain(Builder *b, double x, double y, double r, double rho, int layer, int fixed)
{
    if (b->n == b->cap) {
        b->cap = b->cap ? 2 * b->cap : 1024;
        size_t c = (size_t)b->cap;
        b->x = dem_realloc(b->x, c * sizeof(double));
        b->y = dem_realloc(b->y, c * sizeof(double));
        b->r = dem_realloc(b->r, c * sizeof(double));
        b->rho = dem_realloc(b->rho, c * sizeof(double));
        b->layer = dem_realloc(b->layer, c);
        b->fixed = dem_realloc(b->fixed, c);
    }
    int k = b->n++;
    b->x[k] = x; b->y[k] = y; b->r[k] = r; b->rho[k] = rho;
    b->layer[k] = (uint8_t)layer;
    b->fixed[k] = (uint8_t)(fixed != 0);
    return k;
}

void builder_bond(Builder *b, int a, int c, int kind)
{
    DEM_CHECK(a != c && a >= 0 && c >= 0 && a < b->n && c < b->n, "bad bond %d-%d", a, c);
    if (b->nb == b->cap_b) {
        b->cap_b = b->cap_b ? 2 * b->cap_b : 1024;
        b->bi = dem_realloc(b->bi, (size_t)b->cap_b * sizeof(int));
        b->bj = dem_realloc(b->bj, (size_t)b->cap_b * sizeof(int));
        b->bkind = dem_realloc(b->bkind, (size_t)b->cap_b);
    }
    b->bi[b->nb] = a;
    b->bj[b->nb] = c;
    b->bkind[b->nb++] = (uint8_t)kind;
}

static const Builder *sort_ctx;

/* Mobile before fixed; then by x, then y: neighbours stay close in memory. */
static int by_position(const void *pa, const void *pb)
{
    const Builder *b = sort_ctx;
    int a = *(const int *)pa, c = *(const int *)pb;
    if (b->fixed[a] != b->fixed[c]) return b->fixed[a] - b->fixed[c];
    if (b->x[a] != b->x[c]) return b->x[a] < b->x[c] ? -1 : 1;
    if (b->y[a] != b->y[c]) return b->y[a] < b->y[c] ? -1 : 1;
    return a - c;
}

void builder_commit(Builder *b, Sim *s, const int breakable[N_BOND_KINDS])
{
    int n = b->n, *order = dem_malloc((size_t)n * sizeof(int)), *rank = dem_malloc((size_t)n * sizeof(int));
    for (int k = 0; k < n; k++) order[k] = k;
    sort_ctx = b;
    qsort(order, (size_t)n, sizeof(int), by_position);
    grains_alloc(&s->g, n);
    s->g.n_mobile = 0;
    for (int q = 0; q < n; q++) {
        int k = order[q];
        rank[k] = q;
        grains_set(&s->g, q, b->x[k], b->y[k], b->r[k], b->rho[k], s->depth, b->layer[k], b->fixed[k]);
        s->g.n_mobile += !b->fixed[k];
    }
    BondKindParams kp[N_BOND_KINDS];
    memcpy(kp, s->b.kp, sizeof kp);
    bonds_alloc(&s->b, b->nb);
    memcpy(s->b.kp, kp, sizeof kp);
    for (int e = 0; e < b->nb; e++) bonds_add(&s->b, &s->g, rank[b->bi[e]], rank[b->bj[e]], b->bkind[e]);
    bonds_finalize(&s->b, n, breakable);
    free(order);
    b->rank = rank;
}
