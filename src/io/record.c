/* record.c -- see record.h. */
#include "record.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "atomic.h"
#include "bond.h"
#include "energy.h"
#include "micro.h"
#include "step.h"

static const char *bond_kind_name(int k)
{
    static const char *names[N_BOND_KINDS] = {"slab", "wl", "interface"};
    return k >= 0 && k < N_BOND_KINDS ? names[k] : "?";
}

static const char *break_mode_name(int m)
{
    static const char *names[] = {"none", "tension", "shear", "bending", "saw"};
    return m >= 0 && m <= BREAK_SAW ? names[m] : "?";
}

void record_effects(const Params *p, char *buf, size_t len)
{
    const struct { const char *name; int on; } fx[] = {
        {"gravity", p->effects_gravity}, {"contacts", p->effects_contacts}, {"friction", p->effects_friction},
        {"damping", p->effects_damping}, {"bonds", p->effects_bonds}, {"slab_fracture", p->effects_slab_fracture},
        {"wl_fracture", p->effects_wl_fracture}, {"saw", p->effects_saw}};
    size_t used = 0;
    buf[0] = '\0';
    for (size_t k = 0; k < sizeof fx / sizeof fx[0]; k++)
        if (fx[k].on && used < len)
            used += (size_t)snprintf(buf + used, len - used, "%s\"%s\"", used ? ", " : "", fx[k].name);
}

/* JSON number, or null when not finite. */
static void jnum(FILE *f, const char *key, double v, int last)
{
    if (isfinite(v)) fprintf(f, "  \"%s\": %.10g%s\n", key, v, last ? "" : ",");
    else fprintf(f, "  \"%s\": %s%s\n", key, isinf(v) ? "\"inf\"" : "null", last ? "" : ",");
}

static void write_bond_kind(FILE *f, const char *name, const BondKindParams *k, int last)
{
    fprintf(f, "    \"%s\": {\"kbar_n_n_per_m\": %.10g, \"kbar_s_n_per_m\": %.10g, \"k_m_nm_per_rad\": %.10g, "
               "\"radius_m\": %.10g, \"area_m2\": %.10g, \"inertia_m4\": %.10g, ",
            name, k->kn, k->ks, k->km, k->rb, k->area, k->inertia);
    if (isinf(k->sig_t)) fprintf(f, "\"tensile_strength_pa\": \"inf\", \"shear_strength_pa\": \"inf\"}%s\n", last ? "" : ",");
    else fprintf(f, "\"tensile_strength_pa\": %.10g, \"shear_strength_pa\": %.10g}%s\n", k->sig_t, k->sig_s, last ? "" : ",");
}

static void write_timers(FILE *f, const Sim *s)
{
    static const char *names[N_TIMERS] = {"neighbours", "contacts", "bonds", "saw", "gather", "integrate", "breaks", "output"};
    fprintf(f, "  \"timers_s\": {");
    for (int k = 0; k < N_TIMERS; k++) fprintf(f, "%s\"%s\": %.4f", k ? ", " : "", names[k], s->timer[k]);
    fprintf(f, "},\n");
}

/* Grains whose state is not finite, and grains outside the cell grid's box
 * (the domain: the column, the substratum margins, half the scene's height
 * above and below). */
void record_health(const Sim *s, int *nonfinite, int *outside)
{
    const Grains *g = &s->g;
    const Cells *c = &s->cells;
    const double x1 = c->x0 + c->nx * c->size, y1 = c->y0 + c->ny * c->size;
    *nonfinite = *outside = 0;
    for (int q = 0; q < g->n; q++) {
        if (!isfinite(g->x[q]) || !isfinite(g->y[q]) || !isfinite(g->vx[q]) || !isfinite(g->vy[q]) || !isfinite(g->om[q]))
            (*nonfinite)++;
        else if (g->x[q] < c->x0 || g->x[q] > x1 || g->y[q] < c->y0 || g->y[q] > y1)
            (*outside)++;
    }
}

int record_write_summary(const Sim *s, const TimestepReport *tr, const RunRecord *rec, const char *dir)
{
    AtomicFile af;
    FILE *f = atomic_open(&af, dir, "summary.json");
    const Params *p = &s->p;
    char buf[1024];
    fprintf(f, "{\n  \"program\": \"snowdem pst\",\n  \"scene\": \"%s\",\n", rec->scene_path ? rec->scene_path : "");
    fprintf(f, "  \"interrupted\": %s,\n", rec->interrupted ? "true" : "false");
    fprintf(f, "  \"particles\": %d,\n  \"particles_mobile\": %d,\n", s->g.n, s->g.n_mobile);
    fprintf(f, "  \"bonds_initial\": %d,\n  \"bonds_broken\": %d,\n", s->b.n, s->b.n_broken[BOND_SLAB] + bonds_broken_weak_layer(&s->b));
    fprintf(f, "  \"bonds_broken_slab\": %d,\n  \"bonds_broken_weak_layer\": %d,\n", s->b.n_broken[BOND_SLAB], bonds_broken_weak_layer(&s->b));
    fprintf(f, "  \"steps\": %ld,\n", rec->steps_run);
    jnum(f, "dt_s", s->dt, 0);
    jnum(f, "dt_crit_s", tr->dt_crit, 0);
    jnum(f, "dt_translation_bound_s", tr->dt_trans, 0);
    jnum(f, "dt_rotation_bound_s", tr->dt_rot, 0);
    jnum(f, "dt_damping_factor", tr->damping_factor, 0);
    jnum(f, "dt_paper_estimate_s", tr->dt_paper, 0);
    jnum(f, "t_end_s", s->t, 0);
    jnum(f, "settle_time_s", p->run_settle_time, 0);
    jnum(f, "wall_time_s", rec->wall_time_s, 0);
    jnum(f, "settle_wall_time_s", rec->settle_wall_s, 0);
    jnum(f, "particle_steps_per_second", rec->wall_time_s > 0 ? (double)s->g.n_mobile * (double)s->step / rec->wall_time_s : 0.0, 0);
    fprintf(f, "  \"threads\": %d,\n", s->threads);
    record_effects(p, buf, sizeof buf);
    fprintf(f, "  \"effects\": [%s],\n", buf);
    step_describe(s, buf, sizeof buf);
    fprintf(f, "  \"stages\": \"%s\",\n", buf);
    fprintf(f, "  \"neighbour_rebuilds\": %ld,\n", s->n_rebuilds);
    int nonfinite, outside;
    record_health(s, &nonfinite, &outside);
    fprintf(f, "  \"grains_nonfinite\": %d,\n  \"grains_outside_domain\": %d,\n", nonfinite, outside);
    fprintf(f, "  \"porosity\": {\"slab\": %.6f, \"weak_layer\": ", s->porosity_slab);
    fprintf(f, isfinite(s->porosity_wl) ? "%.6f},\n" : "null},\n", s->porosity_wl);
    fprintf(f, "  \"geometry\": {\"column_length_m\": %.6g, \"slab_thickness_m\": %.6g, \"weak_layer_thickness_m\": %.6g, "
               "\"depth_m\": %.6g},\n", s->column_length, s->slab_thickness, s->wl_y1 - s->wl_y0, s->depth);
    fprintf(f, "  \"micro\": {\n    \"slab_grain_density_kg_m3\": %.10g,\n    \"contact_kn_n_per_m\": %.10g,\n"
               "    \"contact_damping_ratio\": %.10g,\n", micro_slab_grain_density(p), s->law.kn, s->law.damp_ratio);
    write_bond_kind(f, "slab_bond", &s->b.kp[BOND_SLAB], 0);
    write_bond_kind(f, "wl_bond", &s->b.kp[BOND_WL], 0);
    write_bond_kind(f, "interface_bond", &s->b.kp[BOND_INTERFACE], 1);
    fprintf(f, "  },\n");
    jnum(f, "elastic_wave_speed_mps", sqrt(p->slab_youngs_modulus / p->slab_density), 0);
    write_timers(f, s);
    if (s->energy.on) {
        const EnergyReport e = energy_report(s);
        fprintf(f, "  \"energy\": ");
        energy_write_json(f, &e);
        fprintf(f, ",\n");
    }
    fprintf(f, "  \"parameters\": ");
    params_write_json(f, p, "  ");
    fprintf(f, ",\n  \"analysis\": %s\n}\n", rec->analysis_json ? rec->analysis_json : "{}");
    return atomic_commit(&af);
}

int record_write_breaks(const Sim *s, const char *dir)
{
    AtomicFile af;
    FILE *f = atomic_open(&af, dir, "breaks.csv");
    fprintf(f, "t_s,bond,i,j,kind,mode,x_m,y_m\n");
    for (int k = 0; k < s->b.n_log; k++) {
        const BreakEvent *e = &s->b.log[k];
        fprintf(f, "%.6f,%d,%d,%d,%s,%s,%.6f,%.6f\n", e->t, e->bond, e->i, e->j, bond_kind_name(e->kind),
                break_mode_name(e->mode), e->x, e->y);
    }
    return atomic_commit(&af);
}
