/* record.c -- see record.h. */
#include "core/simd.h"
#include "run/record.h"

#include "analysis/outcome.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "bond/bond.h"
#include "engine/step.h"
#include "integrate/energy.h"
#include "io/atomic.h"
#include "io/jsonio.h"
#include "scene/micro.h"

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

static json_t *bond_kind_json(const BondKindParams *k)
{
    json_t *o = jo_object();
    jo_num(o, "kbar_n_n_per_m", k->kn);
    jo_num(o, "kbar_s_n_per_m", k->ks);
    jo_num(o, "k_m_nm_per_rad", k->km);
    jo_num(o, "radius_m", k->rb);
    jo_num(o, "area_m2", k->area);
    jo_num(o, "inertia_m4", k->inertia);
    jo_num_inf(o, "tensile_strength_pa", k->sig_t);
    jo_num_inf(o, "shear_strength_pa", isinf(k->sig_t) ? INFINITY : k->sig_s);
    return o;
}

static json_t *timers_json(const Sim *s)
{
    static const char *names[N_TIMERS] = {"neighbours", "contacts", "bonds", "saw", "gather", "integrate", "breaks", "output"};
    json_t *o = jo_object();
    for (int k = 0; k < N_TIMERS; k++) jo_num(o, names[k], s->timer[k]);
    return o;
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

/* The effects switched on, as names ("gravity", ...). */
static json_t *effects_json(const Params *p)
{
    char buf[1024];
    record_effects(p, buf, sizeof buf);
    json_t *a = jo_array();
    for (char *q = buf; (q = strchr(q, '"')) != NULL;) {
        char *end = strchr(q + 1, '"');
        *end = '\0';
        jo_append(a, json_string(q + 1));
        q = end + 1;
    }
    return a;
}

static json_t *micro_json(const Sim *s)
{
    json_t *o = jo_object();
    jo_num(o, "slab_grain_density_kg_m3", micro_slab_grain_density(&s->p));
    jo_num(o, "contact_kn_n_per_m", s->law.kn);
    jo_num(o, "contact_damping_ratio", s->law.damp_ratio);
    jo_num(o, "slab_fracture_energy_j_m2", micro_slab_fracture_energy(&s->p));
    jo_set(o, "slab_bond", bond_kind_json(&s->b.kp[BOND_SLAB]));
    jo_set(o, "wl_bond", bond_kind_json(&s->b.kp[BOND_WL]));
    jo_set(o, "interface_bond", bond_kind_json(&s->b.kp[BOND_INTERFACE]));
    return o;
}

static json_t *geometry_json(const Sim *s)
{
    json_t *o = jo_object();
    jo_num(o, "column_length_m", s->column_length);
    jo_num(o, "slab_thickness_m", s->slab_thickness);
    jo_num(o, "weak_layer_thickness_m", s->wl_y1 - s->wl_y0);
    jo_int(o, "weak_layer_forms", s->wl_n_forms);
    jo_num(o, "weak_layer_form_pitch_m", s->wl_pitch);
    jo_bool(o, "weak_layer_tops_under_slab_grains", s->wl_aligned);
    jo_num(o, "depth_m", s->depth);
    return o;
}

/* Counts, time step, cost: the members before the scene's. */
static void summary_run(json_t *o, const Sim *s, const TimestepReport *tr, const RunRecord *rec)
{
    const Params *p = &s->p;
    jo_str(o, "program", "snowdem pst");
    jo_str(o, "scene", rec->scene_path);
    jo_bool(o, "interrupted", rec->interrupted);
    jo_int(o, "particles", s->g.n);
    jo_int(o, "particles_mobile", s->g.n_mobile);
    jo_int(o, "bonds_initial", s->b.n);
    jo_int(o, "bonds_broken", s->b.n_broken[BOND_SLAB] + bonds_broken_weak_layer(&s->b));
    jo_int(o, "bonds_broken_slab", s->b.n_broken[BOND_SLAB]);
    jo_int(o, "bonds_broken_weak_layer", bonds_broken_weak_layer(&s->b));
    jo_int(o, "steps", rec->steps_run);
    jo_num(o, "dt_s", s->dt);
    jo_num_inf(o, "dt_crit_s", tr->dt_crit);
    jo_num_inf(o, "dt_translation_bound_s", tr->dt_trans);
    jo_num_inf(o, "dt_rotation_bound_s", tr->dt_rot);
    jo_num(o, "dt_damping_factor", tr->damping_factor);
    jo_num_inf(o, "dt_paper_estimate_s", tr->dt_paper);
    jo_num(o, "t_end_s", s->t);
    jo_num(o, "settle_time_s", p->run_settle_time);
    jo_num(o, "wall_time_s", rec->wall_time_s);
    jo_num(o, "settle_wall_time_s", rec->settle_wall_s);
    jo_num(o, "particle_steps_per_second",
           rec->wall_time_s > 0 ? (double)s->g.n_mobile * (double)s->step / rec->wall_time_s : 0.0);
    jo_int(o, "threads", s->threads);
    /* what the team did (team.h): steps run by s->threads threads, the rest by one */
    const TeamPlan *tp = &s->team;
    json_t *team = jo_object();
    jo_int(team, "segments", tp->segments);
    jo_int(team, "steps", tp->steps);
    jo_int(team, "steps_multi", tp->steps_multi);
    jo_num(team, "cost_per_step_1_s", tp->measured[0] ? tp->cost[0] : NAN);
    jo_num(team, "cost_per_step_multi_s", tp->measured[1] ? tp->cost[1] : NAN);
    jo_set(o, "team", team);
    jo_str(o, "kernel_path", simd_path_name(simd_path()));
}

int record_write_summary(const Sim *s, const TimestepReport *tr, const RunRecord *rec, const char *dir)
{
    const Params *p = &s->p;
    char buf[1024];
    json_t *o = jo_object();
    summary_run(o, s, tr, rec);
    jo_set(o, "effects", effects_json(p));
    step_describe(s, buf, sizeof buf);
    jo_str(o, "stages", buf);
    jo_int(o, "neighbour_rebuilds", s->n_rebuilds);
    int nonfinite, outside;
    record_health(s, &nonfinite, &outside);
    jo_int(o, "grains_nonfinite", nonfinite);
    jo_int(o, "grains_outside_domain", outside);
    json_t *por = jo_object();
    jo_num(por, "slab", s->porosity_slab);
    jo_num(por, "weak_layer", s->porosity_wl);
    jo_set(o, "porosity", por);
    jo_set(o, "geometry", geometry_json(s));
    if (p->effects_saw) {
        /* where the saw ended: at saw.stop_x, or pulled out at the onset (saw.stop_at_onset) */
        json_t *w = jo_object();
        jo_num(w, "tip_m", s->saw.x_tip);
        jo_bool(w, "withdrawn", s->saw.withdrawn);
        jo_set(o, "saw", w);
    }
    jo_set(o, "micro", micro_json(s));
    jo_num(o, "elastic_wave_speed_mps", sqrt(p->slab_youngs_modulus / p->slab_density));
    jo_set(o, "timers_s", timers_json(s));
    if (s->energy.on) {
        const EnergyReport e = energy_report(s);
        jo_set(o, "energy", energy_json(&e));
    }
    jo_set(o, "parameters", params_json(p));
    jo_set(o, "analysis", rec->analysis ? json_incref(rec->analysis) : jo_object());
    const int status = jo_write(o, dir, "summary.json");
    json_decref(o);
    return status;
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

json_t *record_read_summary(const char *path, char *err, size_t len)
{
    json_t *doc = ji_load(path, err, len);
    if (!doc) return NULL;
    const json_t *program = ji_path(doc, "program"), *analysis = ji_path(doc, "analysis");
    const json_t *outcome = ji_path(doc, "analysis.outcome");
    const char *why = NULL;
    if (!json_is_object(doc)) why = "not a JSON object";
    else if (!json_is_string(program) || strcmp(json_string_value(program), "snowdem pst"))
        why = "no \"program\": \"snowdem pst\" (not a run record of pst)";
    else if (!json_is_object(analysis)) why = "\"analysis\" is not an object";
    else if (outcome && !(json_is_string(outcome) && outcome_from_name(json_string_value(outcome)) >= 0))
        why = "analysis.outcome is none of \"END\", \"SF\", \"ARR\", \"NONE\" (docs/MODEL.md section 13)";
    if (!why) return doc;
    snprintf(err, len, "%s: %s", path, why);
    json_decref(doc);
    return NULL;
}
