/* advise_print.c -- owns the printed answer of pst advise: text and JSON. */
#include "advise_internal.h"

#include "jsonio.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

const char *adv_regime_name(int regime)
{
    return regime == ADVISE_SF ? "SF" : regime == ADVISE_END ? "END" : "BOUNDARY";
}

/* ---- printing ------------------------------------------------------------- */

/* Why the margin: l* is chaotic (0.12 -> 0.36 m under micrometre saw shifts). */
static const char MARGIN_WHY[] = "l* + max(0.3 m, 0.25 l*) rounded up to 0.1 m, a margin for the scatter of l*";

static void print_regime_text(FILE *f, const Advice *a)
{
    if (a->regime == ADVISE_SF) {
        fprintf(f, "  regime SF: the crack arrests; the slab fractures at l* = %.2f m from the left end\n", a->l_star_m);
        fprintf(f, "  column length: at least %.2f m to see the arrest (a shorter column looks like END);\n"
                   "                 recommended %.1f m (%s)\n", a->min_column_length_m, a->recommended_column_length_m,
                MARGIN_WHY);
        return;
    }
    if (a->regime == ADVISE_END)
        fprintf(f, "  regime END: no arrest within the simulated column of %g m: the crack runs to the end\n",
                a->longer_than_m);
    else
        fprintf(f, "  regime BOUNDARY: near the SF/END boundary, arrest uncertain: %d of %d neighbouring PSTs\n"
                   "                   arrested, the largest l* among them %.2f m\n", a->n_corner_sf, a->n_corner,
                a->l_star_m);
    fprintf(f, "  column length: longer than %g m needed to say (a longer column, or --simulate --column-length L)\n",
            a->longer_than_m);
}

static void print_quantities_text(FILE *f, const Advice *a)
{
    fprintf(f, "  crack speed c = "); /* the weak-layer front's, the robust one (docs/ACCURACY.md) */
    fprintf(f, isfinite(a->crack_speed_mps) ? "%.1f m/s (weak-layer front)" : "unknown", a->crack_speed_mps);
    fprintf(f, ", critical cut length a_c = ");
    fprintf(f, isfinite(a->critical_length_m) ? "%.3f m\n" : "unknown\n", a->critical_length_m);
}

static void print_corners_text(FILE *f, const Advice *a)
{
    fprintf(f, "    slope_deg  density_kg_m3  thickness_m  outcome  l*_m   weight  line\n");
    for (int k = 0; k < a->n_corner; k++) {
        const AdvisePoint *p = &a->corner[k];
        fprintf(f, "    %9g  %13g  %11g  %-7s  %5.2f  %6.4f  %d\n", p->slope_deg, p->density_kg_m3, p->thickness_m,
                adv_regime_name(p->outcome), p->l_star_m, a->corner_weight[k], p->line);
    }
}

static void print_source_text(FILE *f, const Advice *a, const AdviseSource *src)
{
    const AdviseTable *t = src->table;
    if (t) {
        fprintf(f, "  from the table %s (valid: density %g .. %g kg/m^3, thickness %g .. %g m, slope %g .. %g deg),\n"
                   "  %d simulated PSTs around the point:\n", t->path, t->density_kg_m3[0],
                t->density_kg_m3[t->n_rho - 1], t->thickness_m[0], t->thickness_m[t->n_d - 1], t->slope_deg[0],
                t->slope_deg[t->n_slope - 1], a->n_corner);
        print_corners_text(f, a);
        return;
    }
    if (src->reran_longer)
        fprintf(f, "  from a simulation: END at L = %g m, so rerun once at L = %g m: %s\n", src->column_length_m / 2,
                src->column_length_m, src->run_dir);
    else fprintf(f, "  from a simulation at L = %g m: %s\n", src->column_length_m, src->run_dir);
}

void advise_print_text(FILE *f, const Advice *a, const AdviseSource *src)
{
    fprintf(f, "pst advise: density %g kg/m^3, thickness %g m, slope %g deg\n", a->density_kg_m3, a->thickness_m,
            a->slope_deg);
    print_regime_text(f, a);
    print_quantities_text(f, a);
    print_source_text(f, a, src);
}

static json_t *corner_json(const AdvisePoint *p, double weight)
{
    json_t *o = jo_object();
    jo_num(o, "slope_deg", p->slope_deg);
    jo_num(o, "density_kg_m3", p->density_kg_m3);
    jo_num(o, "thickness_m", p->thickness_m);
    jo_str(o, "outcome", adv_regime_name(p->outcome));
    jo_num(o, "propagation_distance_m", p->l_star_m);
    jo_num(o, "crack_speed_mps", p->crack_speed_mps);
    jo_num(o, "critical_length_m", p->critical_length_m);
    jo_num(o, "column_length_m", p->column_length_m);
    jo_num(o, "weight", weight);
    jo_int(o, "line", p->line);
    return o;
}

/* [first, last] of an ascending axis. */
static json_t *range_json(const double *x, int n)
{
    json_t *a = jo_array();
    jo_append(a, jo_number(x[0]));
    jo_append(a, jo_number(x[n - 1]));
    return a;
}

static void source_json(json_t *o, const AdviseSource *src)
{
    const AdviseTable *t = src->table;
    jo_str(o, "source", t ? "table" : "simulation");
    if (t) {
        json_t *tab = jo_object(), *ranges = jo_object();
        jo_str(tab, "path", t->path);
        jo_set(tab, "base", t->base[0] ? json_string(t->base) : json_null());
        jo_num(tab, "wl_strength_over_load", t->wl_strength_over_load);
        jo_num(tab, "column_length_m", t->column_length_m);
        jo_set(ranges, "density_kg_m3", range_json(t->density_kg_m3, t->n_rho));
        jo_set(ranges, "thickness_m", range_json(t->thickness_m, t->n_d));
        jo_set(ranges, "slope_deg", range_json(t->slope_deg, t->n_slope));
        jo_set(tab, "valid_ranges", ranges);
        jo_set(o, "table", tab);
        jo_set(o, "simulation", json_null());
        return;
    }
    json_t *sim = jo_object();
    jo_str(sim, "run_dir", src->run_dir);
    jo_num(sim, "column_length_m", src->column_length_m);
    jo_bool(sim, "reran_at_double_length", src->reran_longer);
    jo_set(o, "table", json_null());
    jo_set(o, "simulation", sim);
}

void advise_print_json(FILE *f, const Advice *a, const AdviseSource *src)
{
    json_t *o = jo_object(), *in = jo_object(), *corners = jo_array();
    jo_num(in, "density_kg_m3", a->density_kg_m3);
    jo_num(in, "thickness_m", a->thickness_m);
    jo_num(in, "slope_deg", a->slope_deg);
    jo_set(o, "inputs", in);
    jo_str(o, "regime", adv_regime_name(a->regime));
    jo_num(o, "l_star_m", a->l_star_m);
    jo_num(o, "recommended_column_length_m", a->recommended_column_length_m);
    jo_num(o, "min_column_length_m", a->min_column_length_m);
    jo_num(o, "column_length_must_exceed_m", a->longer_than_m);
    jo_num(o, "crack_speed_mps", a->crack_speed_mps);
    jo_num(o, "critical_length_m", a->critical_length_m);
    jo_int(o, "corners_sf", a->n_corner_sf);
    for (int k = 0; k < a->n_corner; k++) jo_append(corners, corner_json(&a->corner[k], a->corner_weight[k]));
    jo_set(o, "corners", corners);
    source_json(o, src);
    jo_print(f, o);
    json_decref(o);
}
