/* advise_print.c -- owns the printed answer of pst advise: text and JSON. */
#include "advise/advise_internal.h"

#include "io/jsonio.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* ---- text ----------------------------------------------------------------- */

static void print_outcome_text(FILE *f, const Advice *a)
{
    const double L = a->q.column_length_m;
    switch (a->outcome) {
    case OUTCOME_SF:
        fprintf(f, "  prediction SF: the slab fractures at l* = %.2f m from the column's end where you cut\n", a->l_star_m);
        break;
    case OUTCOME_ARR:
        fprintf(f, "  prediction ARR: the crack stops in the weak layer, the slab intact, %.2f m from that end\n",
                a->arrest_m);
        break;
    case OUTCOME_END:
        fprintf(f, "  prediction END: the crack runs to the far end of your %.2f m column\n", L);
        break;
    default:
        fprintf(f, "  no prediction: the simulated PSTs around the point did not settle (NONE)\n");
    }
    fprintf(f, "  certainty %.2f: the share of the simulated PSTs' weight that agrees (END %.2f, SF %.2f, ARR %.2f",
            a->certainty, a->weight_of[OUTCOME_END], a->weight_of[OUTCOME_SF], a->weight_of[OUTCOME_ARR]);
    if (a->weight_of[OUTCOME_NONE] > 0.0) fprintf(f, ", unsettled %.2f", a->weight_of[OUTCOME_NONE]);
    fprintf(f, ")\n");
    if (isfinite(a->longer_column_m))
        fprintf(f, "  a column longer than %.2f m could show a slab fracture or an arrest that yours cannot\n",
                a->longer_column_m);
}

static void print_quantities_text(FILE *f, const Advice *a)
{
    fprintf(f, "  weak layer: sigma_c^WL = %.0f Pa, %.3g times the slab's normal load (the strength whose a_c is your r_c)\n",
            a->wl_compressive_strength_pa, a->strength_over_load);
    fprintf(f, "  crack speed c = "); /* the weak-layer front's, the robust one (docs/ACCURACY.md) */
    fprintf(f, isfinite(a->crack_speed_mps) ? "%.1f m/s (weak-layer front)\n" : "unknown\n", a->crack_speed_mps);
}

static void print_nodes_text(FILE *f, const Advice *a)
{
    fprintf(f, "    slope_deg  density  thickness_m  K      a_c_m   outcome  in_your_column  distance_m  weight  line\n");
    for (int k = 0; k < a->n_node; k++) {
        const AdviseNode *nd = &a->node[k];
        const AdvisePoint *p = &nd->p;
        fprintf(f, "    %9g  %7g  %11g  %-5.3g  %6.3f  %-7s  %-14s  %10.2f  %6.4f  %d\n", p->slope_deg, p->density_kg_m3,
                p->thickness_m, p->strength_over_load, p->critical_length_m, outcome_name(p->outcome),
                outcome_name(nd->outcome_in_column), nd->distance_in_column_m, nd->weight, p->line);
    }
}

static void print_source_text(FILE *f, const Advice *a, const AdviseSource *src)
{
    const AdviseTable *t = src->table;
    if (t) {
        fprintf(f, "  from the table %s (valid: density %g .. %g kg/m^3, thickness %g .. %g m, slope %g .. %g deg,\n"
                   "  columns up to %g m), %d simulated PSTs around the point:\n", t->path, t->density_kg_m3[0],
                t->density_kg_m3[t->n_rho - 1], t->thickness_m[0], t->thickness_m[t->n_d - 1], t->slope_deg[0],
                t->slope_deg[t->n_slope - 1], t->column_length_m, a->n_node);
        print_nodes_text(f, a);
        return;
    }
    fprintf(f, "  from a simulation of your test (%d trial run%s): %s\n", src->trials, src->trials == 1 ? "" : "s",
            src->run_dir);
    if (src->trials == 1) {
        fprintf(f, "  its a_c is within 1 cm of r_c (K = %.4g, a_c %.3f m, %s): no neighbouring trial to disagree\n",
                src->bracket_k[0], src->bracket_ac[0], outcome_name(src->bracket_outcome[0]));
        return;
    }
    fprintf(f, "  the strengths around r_c: K = %.4g (a_c %.3f m, %s) and K = %.4g (a_c %.3f m, %s)\n", src->bracket_k[0],
            src->bracket_ac[0], outcome_name(src->bracket_outcome[0]), src->bracket_k[1], src->bracket_ac[1],
            outcome_name(src->bracket_outcome[1]));
}

void advise_print_text(FILE *f, const Advice *a, const AdviseSource *src)
{
    fprintf(f, "pst advise: density %g kg/m^3, thickness %g m, slope %g deg; cut length r_c = %g m, column %g m\n",
            a->q.density_kg_m3, a->q.thickness_m, a->q.slope_deg, a->q.cut_length_m, a->q.column_length_m);
    print_outcome_text(f, a);
    print_quantities_text(f, a);
    print_source_text(f, a, src);
}

/* ---- JSON ----------------------------------------------------------------- */

static json_t *node_json(const AdviseNode *nd)
{
    const AdvisePoint *p = &nd->p;
    json_t *o = jo_object();
    jo_num(o, "slope_deg", p->slope_deg);
    jo_num(o, "density_kg_m3", p->density_kg_m3);
    jo_num(o, "thickness_m", p->thickness_m);
    jo_num(o, "wl_strength_over_load", p->strength_over_load);
    jo_num(o, "critical_length_m", p->critical_length_m);
    jo_str(o, "outcome", outcome_name(p->outcome));
    jo_num(o, "propagation_distance_m", p->l_star_m);
    jo_num(o, "arrest_distance_m", p->arrest_m);
    jo_num(o, "crack_speed_mps", p->crack_speed_mps);
    jo_str(o, "outcome_in_column", outcome_name(nd->outcome_in_column));
    jo_num(o, "distance_in_column_m", nd->distance_in_column_m);
    jo_num(o, "weight", nd->weight);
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

static json_t *table_json(const AdviseTable *t)
{
    json_t *tab = jo_object(), *ranges = jo_object();
    jo_str(tab, "path", t->path);
    jo_set(tab, "base", t->base[0] ? json_string(t->base) : json_null());
    jo_num(tab, "column_length_m", t->column_length_m);
    jo_num(tab, "max_cut_m", t->max_cut_m);
    jo_set(ranges, "density_kg_m3", range_json(t->density_kg_m3, t->n_rho));
    jo_set(ranges, "thickness_m", range_json(t->thickness_m, t->n_d));
    jo_set(ranges, "slope_deg", range_json(t->slope_deg, t->n_slope));
    jo_set(tab, "valid_ranges", ranges);
    return tab;
}

static json_t *simulation_json(const AdviseSource *src)
{
    json_t *sim = jo_object(), *k = jo_array(), *ac = jo_array(), *oc = jo_array();
    jo_str(sim, "run_dir", src->run_dir);
    jo_int(sim, "trial_runs", src->trials);
    for (int j = 0; j < 2; j++) {
        jo_append(k, jo_number(src->bracket_k[j]));
        jo_append(ac, jo_number(src->bracket_ac[j]));
        jo_append(oc, json_string(outcome_name(src->bracket_outcome[j])));
    }
    jo_set(sim, "bracket_wl_strength_over_load", k);
    jo_set(sim, "bracket_critical_length_m", ac);
    jo_set(sim, "bracket_outcome", oc);
    return sim;
}

json_t *advise_json(const Advice *a, const AdviseSource *src)
{
    json_t *o = jo_object(), *in = jo_object(), *nodes = jo_array(), *w = jo_object();
    jo_num(in, "density_kg_m3", a->q.density_kg_m3);
    jo_num(in, "thickness_m", a->q.thickness_m);
    jo_num(in, "slope_deg", a->q.slope_deg);
    jo_num(in, "cut_length_m", a->q.cut_length_m);
    jo_num(in, "column_length_m", a->q.column_length_m);
    jo_set(o, "inputs", in);
    jo_str(o, "outcome", outcome_name(a->outcome));
    jo_num(o, "certainty", a->certainty);
    for (int k = OUTCOME_NONE; k <= OUTCOME_ARR; k++) jo_num(w, outcome_name(k), a->weight_of[k]);
    jo_set(o, "weight_of_outcome", w);
    jo_num(o, "propagation_distance_m", a->l_star_m);
    jo_num(o, "arrest_distance_m", a->arrest_m);
    jo_num(o, "wl_strength_over_load", a->strength_over_load);
    jo_num(o, "wl_compressive_strength_pa", a->wl_compressive_strength_pa);
    jo_num(o, "crack_speed_mps", a->crack_speed_mps);
    jo_num(o, "longer_column_would_show_m", a->longer_column_m);
    for (int k = 0; k < a->n_node; k++) jo_append(nodes, node_json(&a->node[k]));
    jo_set(o, "simulated_psts", nodes);
    jo_str(o, "source", src->table ? "table" : "simulation");
    jo_set(o, "table", src->table ? table_json(src->table) : json_null());
    jo_set(o, "simulation", src->table ? json_null() : simulation_json(src));
    return o;
}

void advise_print_json(FILE *f, const Advice *a, const AdviseSource *src)
{
    json_t *o = advise_json(a, src);
    jo_print(f, o);
    json_decref(o);
}
