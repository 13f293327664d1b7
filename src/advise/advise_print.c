/* advise_print.c -- owns the printed answer of pst advise: text and JSON. */
#include "advise_internal.h"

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

static void json_number(FILE *f, double v)
{
    if (isfinite(v)) fprintf(f, "%.8g", v);
    else fputs("null", f);
}

static void json_string(FILE *f, const char *s)
{
    fputc('"', f);
    for (; *s; s++) {
        unsigned char c = (unsigned char)*s;
        if (c == '"' || c == '\\') fprintf(f, "\\%c", c);
        else if (c < 0x20) fprintf(f, "\\u%04x", c);
        else fputc(c, f);
    }
    fputc('"', f);
}

/* "name": value, -- the members of the answer, in order. */
static void json_member_number(FILE *f, const char *indent, const char *name, double v)
{
    fprintf(f, "%s\"%s\": ", indent, name);
    json_number(f, v);
    fputs(",\n", f);
}

static void json_corners(FILE *f, const Advice *a)
{
    fputs("  \"corners\": [", f);
    for (int k = 0; k < a->n_corner; k++) {
        const AdvisePoint *p = &a->corner[k];
        fprintf(f, "%s\n    {\"slope_deg\": %.8g, \"density_kg_m3\": %.8g, \"thickness_m\": %.8g, \"outcome\": \"%s\", "
                   "\"propagation_distance_m\": ", k ? "," : "", p->slope_deg, p->density_kg_m3, p->thickness_m,
                adv_regime_name(p->outcome));
        json_number(f, p->l_star_m);
        fputs(", \"crack_speed_mps\": ", f);
        json_number(f, p->crack_speed_mps);
        fputs(", \"critical_length_m\": ", f);
        json_number(f, p->critical_length_m);
        fputs(", \"column_length_m\": ", f);
        json_number(f, p->column_length_m);
        fprintf(f, ", \"weight\": %.8g, \"line\": %d}", a->corner_weight[k], p->line);
    }
    fputs(a->n_corner ? "\n  ],\n" : "],\n", f);
}

static void json_range(FILE *f, const char *name, const double *x, int n, const char *sep)
{
    fprintf(f, "\"%s\": [%.8g, %.8g]%s", name, x[0], x[n - 1], sep);
}

static void json_source(FILE *f, const AdviseSource *src)
{
    const AdviseTable *t = src->table;
    if (t) {
        fputs("  \"source\": \"table\",\n  \"table\": {\"path\": ", f);
        json_string(f, t->path);
        fputs(", \"base\": ", f);
        if (t->base[0]) json_string(f, t->base);
        else fputs("null", f);
        fputs(", \"wl_strength_over_load\": ", f);
        json_number(f, t->wl_strength_over_load);
        fputs(", \"column_length_m\": ", f);
        json_number(f, t->column_length_m);
        fputs(",\n            \"valid_ranges\": {", f);
        json_range(f, "density_kg_m3", t->density_kg_m3, t->n_rho, ", ");
        json_range(f, "thickness_m", t->thickness_m, t->n_d, ", ");
        json_range(f, "slope_deg", t->slope_deg, t->n_slope, "}},\n");
        fputs("  \"simulation\": null\n", f);
        return;
    }
    fputs("  \"source\": \"simulation\",\n  \"table\": null,\n  \"simulation\": {\"run_dir\": ", f);
    json_string(f, src->run_dir);
    fputs(", \"column_length_m\": ", f);
    json_number(f, src->column_length_m);
    fprintf(f, ", \"reran_at_double_length\": %s}\n", src->reran_longer ? "true" : "false");
}

void advise_print_json(FILE *f, const Advice *a, const AdviseSource *src)
{
    fprintf(f, "{\n  \"inputs\": {\"density_kg_m3\": %.8g, \"thickness_m\": %.8g, \"slope_deg\": %.8g},\n",
            a->density_kg_m3, a->thickness_m, a->slope_deg);
    fprintf(f, "  \"regime\": \"%s\",\n", adv_regime_name(a->regime));
    json_member_number(f, "  ", "l_star_m", a->l_star_m);
    json_member_number(f, "  ", "recommended_column_length_m", a->recommended_column_length_m);
    json_member_number(f, "  ", "min_column_length_m", a->min_column_length_m);
    json_member_number(f, "  ", "column_length_must_exceed_m", a->longer_than_m);
    json_member_number(f, "  ", "crack_speed_mps", a->crack_speed_mps);
    json_member_number(f, "  ", "critical_length_m", a->critical_length_m);
    fprintf(f, "  \"corners_sf\": %d,\n", a->n_corner_sf);
    json_corners(f, a);
    json_source(f, src);
    fputs("}\n", f);
}
