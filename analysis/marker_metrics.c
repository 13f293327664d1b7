/* marker_metrics.c -- what the marker rows say besides the crack speed: the
 * collapse height, the rebound after it, the slab suspended behind the
 * running crack.  See marker_metrics.h. */
#include "analysis/marker_metrics.h"

#include "core/error.h"
#include "core/sorted.h"

#include <math.h>
#include <stdlib.h>

/* h_c: the median final displacement of the markers that collapsed, those
 * whose final dy exceeds a quarter of the 75th percentile of all final dy.
 * (A quarter of the *largest* was the first rule: slab ends that fall off the
 * column then became the reference and h_c came out at 9.5 cm for a 4 cm
 * layer.)  The final displacement is the one at each marker's latest sample. */
double marker_collapse_height(MarkerRows *g)
{
    if (g->nx == 0) return NAN;
    double *last = dem_malloc((size_t)g->nx * sizeof(double));
    for (int j = 0; j < g->nx; j++) last[j] = NAN;
    int any = 0;
    for (rows_rewind(g); rows_next(g); any = 1)
        for (int j = 0; j < g->nx; j++)
            if (isfinite(g->row[j])) last[j] = g->row[j];
    int n_fin = 0;
    for (int j = 0; any && j < g->nx; j++)
        if (isfinite(last[j])) last[n_fin++] = last[j];
    qsort(last, (size_t)n_fin, sizeof(double), sorted_cmp_double);
    const double ref = n_fin ? last[(3 * (n_fin - 1)) / 4] : NAN;
    int n = 0;
    for (int j = 0; j < n_fin; j++)
        if (ref > 0.0 && last[j] > 0.25 * ref) last[n++] = last[j];
    double h = NAN;
    if (n > 0) {
        qsort(last, (size_t)n, sizeof(double), sorted_cmp_double);
        h = n % 2 ? last[n / 2] : 0.5 * (last[n / 2 - 1] + last[n / 2]);
    }
    free(last);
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
