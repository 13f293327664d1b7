/* marker_metrics.c -- what the marker rows say besides the crack speed: the
 * collapse height, the rebound after it, the slab suspended behind the
 * running crack.  See marker_metrics.h. */
#include "analysis/marker_metrics.h"

#include "core/error.h"
#include "core/sorted.h"

#include <math.h>
#include <stdlib.h>

/* The final displacement of each marker (its latest finite sample), NAN
 * where it has none. */
static void final_displacements(MarkerRows *g, double *last)
{
    for (int j = 0; j < g->nx; j++) last[j] = NAN;
    for (rows_rewind(g); rows_next(g);)
        for (int j = 0; j < g->nx; j++)
            if (isfinite(g->row[j])) last[j] = g->row[j];
}

/* The markers that collapsed: final dy above a quarter of the 75th percentile
 * of all final dy (a quarter of the *largest* was the first rule: slab ends
 * that fall off the column then became the reference and h_c came out at
 * 9.5 cm for a 4 cm layer).  Sets collapsed[j]; returns the median final dy
 * of those markers (NAN if none). */
static double collapsed_markers(MarkerRows *g, const double *last, int *collapsed)
{
    double *v = dem_malloc((size_t)(g->nx ? g->nx : 1) * sizeof(double));
    int n_fin = 0;
    for (int j = 0; j < g->nx; j++)
        if (isfinite(last[j])) v[n_fin++] = last[j];
    qsort(v, (size_t)n_fin, sizeof(double), sorted_cmp_double);
    const double ref = n_fin ? v[(3 * (n_fin - 1)) / 4] : NAN;
    int n = 0;
    for (int j = 0; j < g->nx; j++) {
        collapsed[j] = ref > 0.0 && isfinite(last[j]) && last[j] > 0.25 * ref;
        if (collapsed[j]) v[n++] = last[j];
    }
    qsort(v, (size_t)n, sizeof(double), sorted_cmp_double);
    const double h = n == 0 ? NAN : n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
    free(v);
    return h;
}

static double median_in_place(double *v, int n)
{
    qsort(v, (size_t)n, sizeof(double), sorted_cmp_double);
    return n == 0 ? NAN : n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/* h_c, read as the paper reads Fig. 8: the displacement at which the slab
 * rests once the whole layer has collapsed ("after 0.32 s, the entire WL has
 * collapsed leading to a constant vertical displacement of the slab
 * approximately equal to 1.8 cm"), not the last sample of the run, while the
 * debris goes on compacting under an undamped slab (2.03 cm at 0.32-0.35 s,
 * 2.34 cm at 0.6 s on issue 10's default scene).  The slab is down once every
 * collapsed marker has passed half of their median final dy (t_down); each
 * marker's plateau is its mean dy over CS_LANDING_WINDOW from CS_LANDING_DELAY
 * after t_down (the fall's end and first bounce skipped), or its last sample
 * if the run ended before; h_c is the median of the plateaus. */
double marker_collapse_height(MarkerRows *g)
{
    if (g->nx == 0) return NAN;
    double *last = dem_malloc((size_t)g->nx * sizeof(double)), *sum = dem_calloc((size_t)g->nx, sizeof(double));
    int *collapsed = dem_malloc((size_t)g->nx * sizeof(int)), *cnt = dem_calloc((size_t)g->nx, sizeof(int));
    final_displacements(g, last);
    const double h_final = collapsed_markers(g, last, collapsed);
    /* t_down: the latest first passage of h_final / 2 */
    double t_down = -INFINITY;
    int *passed = dem_calloc((size_t)g->nx, sizeof(int));
    for (rows_rewind(g); isfinite(h_final) && rows_next(g);)
        for (int j = 0; j < g->nx; j++)
            if (collapsed[j] && !passed[j] && g->row[j] >= 0.5 * h_final) passed[j] = 1, t_down = g->t;
    const double t0 = t_down + CS_LANDING_DELAY, t1 = t0 + CS_LANDING_WINDOW;
    for (rows_rewind(g); isfinite(h_final) && rows_next(g) && g->t <= t1;)
        for (int j = 0; j < g->nx; j++)
            if (collapsed[j] && isfinite(g->row[j]) && g->t >= t0) sum[j] += g->row[j], cnt[j]++;
    int n = 0;
    for (int j = 0; j < g->nx; j++)
        if (collapsed[j]) last[n++] = cnt[j] ? sum[j] / cnt[j] : last[j];
    const double h = median_in_place(last, n);
    free(last);
    free(sum);
    free(collapsed);
    free(cnt);
    free(passed);
    return h;
}

Rebound marker_rebound(MarkerRows *g, double hc)
{
    Rebound out = {0.0, NAN, NAN};
    if (g->nx == 0 || !(hc > 0.0)) return out;
    /* per marker: the highest dy since it first reached 0.9 h_c, and the
     * largest fall below it after that */
    double *top = dem_malloc((size_t)g->nx * sizeof(double));
    for (int j = 0; j < g->nx; j++) top[j] = NAN;
    for (rows_rewind(g); rows_next(g);)
        for (int j = 0; j < g->nx; j++) {
            const double dy = g->row[j];
            if (!isfinite(dy)) continue;
            if (isnan(top[j])) {
                if (dy >= 0.9 * hc) top[j] = dy;
                continue;
            }
            top[j] = fmax(top[j], dy);
            if (top[j] - dy > out.drop_m) {
                out.drop_m = top[j] - dy;
                out.x_m = g->x[j];
                out.t_s = g->t;
            }
        }
    free(top);
    return out;
}

Suspension marker_suspension(MarkerRows *g, double hc, double (*front_at)(double t, void *ctx), void *ctx, double x_end)
{
    Suspension out = {NAN, NAN, NAN, 0};
    double sum = 0.0;
    for (rows_rewind(g); hc > 0.0 && rows_next(g);) {
        const double front = front_at(g->t, ctx);
        if (!(front > 0.0)) continue;
        /* touchdown: the furthest marker behind the front lying on the layer */
        double x_td = NAN;
        for (int j = 0; j < g->nx && g->x[j] < front; j++)
            if (isfinite(g->row[j]) && g->row[j] >= 0.9 * hc) x_td = g->x[j];
        if (isnan(x_td)) continue;
        if (isnan(out.t_touchdown_s)) {
            out.t_touchdown_s = g->t;
            out.crack_at_touchdown_m = front;
        }
        if (front >= x_end) break; /* the front has reached the far end: no longer a running crack */
        sum += front - x_td;
        out.n_rows++;
    }
    out.suspended_mean_m = out.n_rows ? sum / out.n_rows : NAN;
    return out;
}
