/* neigh.c -- cell list and potential-contact list with history merge.  See neigh.h. */
#include "neigh/neigh.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "core/grains.h"

void cells_init(Cells *c, double x0, double x1, double y0, double y1, double size)
{
    memset(c, 0, sizeof *c);
    c->x0 = x0;
    c->y0 = y0;
    c->size = size;
    c->nx = (int)ceil((x1 - x0) / size) + 1;
    c->ny = (int)ceil((y1 - y0) / size) + 1;
    size_t nc = (size_t)c->nx * (size_t)c->ny;
    c->start = dem_calloc(nc + 1, sizeof(int));
    c->count = dem_calloc(nc, sizeof(int));
}

void cells_free(Cells *c)
{
    free(c->start);
    free(c->count);
    free(c->idx);
    free(c->cell_of);
    memset(c, 0, sizeof *c);
}

int cells_index(const Cells *c, double x, double y)
{
    /* clamping keeps escaped grains searchable: it never separates neighbours;
     * done in floating point, so that a grain flung far (or a blown-up,
     * non-finite position) never converts out of int's range */
    const double fx = floor((x - c->x0) / c->size), fy = floor((y - c->y0) / c->size);
    const int cx = !(fx > 0.0) ? 0 : fx >= c->nx - 1 ? c->nx - 1 : (int)fx;
    const int cy = !(fy > 0.0) ? 0 : fy >= c->ny - 1 ? c->ny - 1 : (int)fy;
    return cy * c->nx + cx;
}

/* Counting sort of grains into cells, in grain order (deterministic). */
void cells_bin(Cells *c, const Grains *g)
{
    size_t nc = (size_t)c->nx * (size_t)c->ny;
    if (!c->idx) {
        c->idx = dem_malloc((size_t)g->n * sizeof(int));
        c->cell_of = dem_malloc((size_t)g->n * sizeof(int));
    }
    memset(c->count, 0, nc * sizeof(int));
    for (int k = 0; k < g->n; k++) {
        c->cell_of[k] = cells_index(c, g->x[k], g->y[k]);
        c->count[c->cell_of[k]]++;
    }
    c->start[0] = 0;
    for (size_t q = 0; q < nc; q++) c->start[q + 1] = c->start[q] + c->count[q];
    memset(c->count, 0, nc * sizeof(int));
    for (int k = 0; k < g->n; k++) {
        int q = c->cell_of[k];
        c->idx[c->start[q] + c->count[q]++] = k;
    }
}

void contacts_free(Contacts *c)
{
    void *all[] = {c->i, c->j, c->ft, c->px, c->py, c->ti, c->tj, c->first, c->tmp, c->tmp_n,
                   c->old_first, c->old_j, c->old_ft, c->diss, c->fdp, c->old_fdp};
    for (size_t k = 0; k < sizeof all / sizeof all[0]; k++) free(all[k]);
    incidence_free(&c->inc);
    memset(c, 0, sizeof *c);
}

/* Bond between a and b that is intact (excluded from contacts), or broken
 * with history to hand over (*handover_ft set).  Returns 1 if intact. */
static int bonded_pair(const Bonds *b, int a, int other, double *handover_ft, int *has_handover)
{
    if (!b->inc.off) return 0;
    for (int e = b->inc.off[a]; e < b->inc.off[a + 1]; e++) {
        int k = b->inc.ent[e] >> 1;
        int partner = b->i[k] == a ? b->j[k] : b->i[k];
        if (partner != other) continue;
        if (b->intact[k]) return 1;
        if (b->handover[k] && handover_ft) {
            *handover_ft = b->cfs[k];
            *has_handover = 1;
        }
    }
    return 0;
}

/* Candidate partners j > i of grain i within r_i + r_j + skin; returns count,
 * or -1 if more than cap. */
static int collect_partners(const Sim *s, int i, int *out, int cap)
{
    const Grains *g = &s->g;
    const Cells *cl = &s->cells;
    int q = cl->cell_of[i], cx = q % cl->nx, cy = q / cl->nx, n = 0;
    for (int oy = -1; oy <= 1; oy++) {
        int yy = cy + oy;
        if (yy < 0 || yy >= cl->ny) continue;
        for (int ox = -1; ox <= 1; ox++) {
            int xx = cx + ox;
            if (xx < 0 || xx >= cl->nx) continue;
            int c = yy * cl->nx + xx;
            for (int m = cl->start[c]; m < cl->start[c + 1]; m++) {
                int j = cl->idx[m];
                if (j <= i || (i >= g->n_mobile && j >= g->n_mobile)) continue;
                double dx = g->x[j] - g->x[i], dy = g->y[j] - g->y[i], cut = g->r[i] + g->r[j] + s->skin;
                if (dx * dx + dy * dy >= cut * cut) continue;
                if (bonded_pair(&s->b, i, j, NULL, NULL)) continue;
                if (n == cap) return -1;
                out[n++] = j;
            }
        }
    }
    for (int a = 1; a < n; a++) /* insertion sort: lists are short */
        for (int z = a; z > 0 && out[z - 1] > out[z]; z--) { int t = out[z]; out[z] = out[z - 1]; out[z - 1] = t; }
    return n;
}

/* Shared flags of the orphaned work-sharing loops below (one team at a time). */
static int overflow_shared, rebuild_shared;
static double max2_shared;

static void gather_candidates(Sim *s)
{
    Contacts *c = &s->c;
    const int n = s->g.n;
#pragma omp single
    if (!c->tmp_n) {
        c->tmp_cap = 8;
        c->tmp_n = dem_malloc((size_t)n * sizeof(int));
        c->tmp = dem_malloc((size_t)n * (size_t)c->tmp_cap * sizeof(int));
    }
    for (;;) {
#pragma omp single
        overflow_shared = 0;
#pragma omp for schedule(static) reduction(|| : overflow_shared)
        for (int i = 0; i < n; i++) {
            c->tmp_n[i] = collect_partners(s, i, c->tmp + (size_t)i * (size_t)c->tmp_cap, c->tmp_cap);
            if (c->tmp_n[i] < 0) overflow_shared = 1;
        }
        if (!overflow_shared) return;
#pragma omp barrier
#pragma omp single
        {
            c->tmp_cap = c->tmp_cap * 6 / 5 + 2; /* grow by 1.2 and retry */
            c->tmp = dem_realloc(c->tmp, (size_t)n * (size_t)c->tmp_cap * sizeof(int));
        }
    }
}

/* Keep the old list (j and ft by first[]) for the history merge. */
static void save_old_list(Contacts *c, int n_grains)
{
    if (c->old_cap < c->n) {
        c->old_cap = c->n + c->n / 4 + 16;
        c->old_j = dem_realloc(c->old_j, (size_t)c->old_cap * sizeof(int));
        c->old_ft = dem_realloc(c->old_ft, (size_t)c->old_cap * sizeof(double));
        c->old_fdp = dem_realloc(c->old_fdp, (size_t)c->old_cap * sizeof(double));
    }
    if (!c->old_first) c->old_first = dem_calloc((size_t)n_grains + 1, sizeof(int));
    if (c->first) memcpy(c->old_first, c->first, ((size_t)n_grains + 1) * sizeof(int));
    else memset(c->old_first, 0, ((size_t)n_grains + 1) * sizeof(int));
    if (c->n) {
        memcpy(c->old_j, c->j, (size_t)c->n * sizeof(int));
        memcpy(c->old_ft, c->ft, (size_t)c->n * sizeof(double));
        memcpy(c->old_fdp, c->fdp, (size_t)c->n * sizeof(double));
    }
}

static void ensure_capacity(Contacts *c, int n_pairs, int n_grains)
{
    if (!c->first) c->first = dem_calloc((size_t)n_grains + 1, sizeof(int));
    if (n_pairs <= c->cap) return;
    c->cap = n_pairs + n_pairs / 4 + 64;
    int **iv[] = {&c->i, &c->j};
    for (int k = 0; k < 2; k++) *iv[k] = dem_realloc(*iv[k], (size_t)c->cap * sizeof(int));
    double **dv[] = {&c->ft, &c->px, &c->py, &c->ti, &c->tj, &c->diss, &c->fdp};
    for (int k = 0; k < 7; k++) *dv[k] = dem_realloc(*dv[k], (size_t)c->cap * sizeof(double));
}

void contacts_reserve(Contacts *c, int n_pairs, int n_grains) { ensure_capacity(c, n_pairs, n_grains); }

/* History of pair (i, j): from the old list (two sorted lists merged by j),
 * else from a freshly broken bond, else zero. */
static void fill_pairs_of(Sim *s, int i)
{
    Contacts *c = &s->c;
    const int *cand = c->tmp + (size_t)i * (size_t)c->tmp_cap;
    int o = c->old_first[i], o_end = c->old_first[i + 1], base = c->first[i];
    for (int a = 0; a < c->tmp_n[i]; a++) {
        int j = cand[a], k = base + a;
        while (o < o_end && c->old_j[o] < j) o++;
        double ft = 0.0, fdp = 0.0;
        int handed = 0;
        if (o < o_end && c->old_j[o] == j) {
            ft = c->old_ft[o];
            fdp = c->old_fdp[o];
        } else {
            bonded_pair(&s->b, i, j, &ft, &handed);
        }
        c->i[k] = i;
        c->j[k] = j;
        c->ft[k] = ft;
        c->diss[k] = 0.0;
        c->fdp[k] = fdp;
        c->px[k] = c->py[k] = c->ti[k] = c->tj[k] = 0.0;
    }
}

/* Callable inside or outside a parallel region: loops are orphaned
 * work-sharing constructs, serial parts run in `single`. */
void neigh_rebuild(Sim *s)
{
    Grains *g = &s->g;
    Contacts *c = &s->c;
    const int n = g->n;
#pragma omp single
    cells_bin(&s->cells, g);
    gather_candidates(s);
#pragma omp single
    {
        /* energy accounting: the pairs' dissipation so far, summed in pair order */
        for (int k = 0; s->energy.on && k < c->n; k++) s->energy.contacts_folded += c->diss[k];
        save_old_list(c, n);
        int total = 0;
        for (int i = 0; i < n; i++) total += c->tmp_n[i];
        ensure_capacity(c, total, n);
        c->first[0] = 0;
        for (int i = 0; i < n; i++) c->first[i + 1] = c->first[i] + c->tmp_n[i];
        c->n = total;
    }
#pragma omp for schedule(static)
    for (int i = 0; i < n; i++) fill_pairs_of(s, i);
#pragma omp single
    {
        /* broken bonds have handed their contact history over (or lost it) */
        if (s->b.handover) memset(s->b.handover, 0, (size_t)s->b.n);
        incidence_build(&c->inc, n, c->n, c->i, c->j);
        memcpy(g->x_build, g->x, (size_t)n * sizeof(double));
        memcpy(g->y_build, g->y, (size_t)n * sizeof(double));
        s->need_rebuild = 0;
        s->n_rebuilds++;
    }
}

int neigh_rebuild_due(const Sim *s, int need_rebuild, double max_move2)
{
    const double half = 0.5 * s->skin;
    return need_rebuild || max_move2 > half * half;
}

void neigh_update(Sim *s)
{
    const Grains *g = &s->g;
#pragma omp single
    max2_shared = 0.0;
    /* all grains: rig plates (fixed grains) move too */
#pragma omp for schedule(static) reduction(max : max2_shared)
    for (int k = 0; k < g->n; k++) {
        double dx = g->x[k] - g->x_build[k], dy = g->y[k] - g->y_build[k];
        double d2 = dx * dx + dy * dy;
        if (d2 > max2_shared) max2_shared = d2;
    }
    /* one decision for the team, taken before any thread moves on: a later
     * stage (the saw's cut) may set need_rebuild while others still read it */
#pragma omp single
    rebuild_shared = neigh_rebuild_due(s, s->need_rebuild, max2_shared);
    if (rebuild_shared) neigh_rebuild(s);
}

int neigh_brute_force(const Sim *s, int *pairs, int cap)
{
    const Grains *g = &s->g;
    int n = 0;
    for (int i = 0; i < g->n; i++)
        for (int j = i + 1; j < g->n; j++) {
            if (i >= g->n_mobile && j >= g->n_mobile) continue;
            double dx = g->x[j] - g->x[i], dy = g->y[j] - g->y[i], cut = g->r[i] + g->r[j] + s->skin;
            if (dx * dx + dy * dy >= cut * cut) continue;
            if (bonded_pair(&s->b, i, j, NULL, NULL)) continue;
            if (n < cap) { pairs[2 * n] = i; pairs[2 * n + 1] = j; }
            n++;
        }
    return n;
}
