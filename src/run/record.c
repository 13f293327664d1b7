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
#include "io/outputs.h"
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
    out_num(o, O_bond_kbar_n_n_per_m, k->kn);
    out_num(o, O_bond_kbar_s_n_per_m, k->ks);
    out_num(o, O_bond_k_m_nm_per_rad, k->km);
    out_num(o, O_bond_radius_m, k->rb);
    out_num(o, O_bond_area_m2, k->area);
    out_num(o, O_bond_inertia_m4, k->inertia);
    out_num(o, O_bond_tensile_strength_pa, k->sig_t);
    out_num(o, O_bond_shear_strength_pa, isinf(k->sig_t) ? INFINITY : k->sig_s);
    return o;
}

/* The timers in enum Timer's order, which is the table's. */
_Static_assert(O_timers_output - O_timers_neighbours == N_TIMERS - 1 && T_NEIGH == 0, "timers: enum Timer and outputs.def");

static json_t *timers_json(const Sim *s)
{
    json_t *o = jo_object();
    for (int k = 0; k < N_TIMERS; k++) out_num(o, (OutputId)(O_timers_neighbours + k), s->timer[k]);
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
    out_num(o, O_micro_slab_grain_density_kg_m3, micro_slab_grain_density(&s->p));
    out_num(o, O_micro_contact_kn_n_per_m, s->law.kn);
    out_num(o, O_micro_contact_damping_ratio, s->law.damp_ratio);
    out_num(o, O_micro_slab_fracture_energy_j_m2, micro_slab_fracture_energy(&s->p));
    out_set(o, O_micro_slab_bond, bond_kind_json(&s->b.kp[BOND_SLAB]));
    out_set(o, O_micro_wl_bond, bond_kind_json(&s->b.kp[BOND_WL]));
    out_set(o, O_micro_interface_bond, bond_kind_json(&s->b.kp[BOND_INTERFACE]));
    return o;
}

static json_t *geometry_json(const Sim *s)
{
    json_t *o = jo_object();
    out_num(o, O_geometry_column_length_m, s->column_length);
    out_num(o, O_geometry_slab_thickness_m, s->slab_thickness);
    out_num(o, O_geometry_weak_layer_thickness_m, s->wl_y1 - s->wl_y0);
    out_int(o, O_geometry_weak_layer_forms, s->wl_n_forms);
    out_num(o, O_geometry_weak_layer_form_pitch_m, s->wl_pitch);
    out_bool(o, O_geometry_weak_layer_tops_under_slab_grains, s->wl_aligned);
    out_num(o, O_geometry_depth_m, s->depth);
    return o;
}

/* Counts, time step, cost: the members before the scene's. */
static void summary_run(json_t *o, const Sim *s, const TimestepReport *tr, const RunRecord *rec)
{
    const Params *p = &s->p;
    out_str(o, O_run_program, "snowdem pst");
    out_str(o, O_run_scene, rec->scene_path);
    out_bool(o, O_run_interrupted, rec->interrupted);
    out_int(o, O_run_particles, s->g.n);
    out_int(o, O_run_particles_mobile, s->g.n_mobile);
    out_int(o, O_run_bonds_initial, s->b.n);
    out_int(o, O_run_bonds_broken, s->b.n_broken[BOND_SLAB] + bonds_broken_weak_layer(&s->b));
    out_int(o, O_run_bonds_broken_slab, s->b.n_broken[BOND_SLAB]);
    out_int(o, O_run_bonds_broken_weak_layer, bonds_broken_weak_layer(&s->b));
    out_int(o, O_run_steps, rec->steps_run);
    out_num(o, O_run_dt_s, s->dt);
    out_num(o, O_run_dt_crit_s, tr->dt_crit);
    out_num(o, O_run_dt_translation_bound_s, tr->dt_trans);
    out_num(o, O_run_dt_rotation_bound_s, tr->dt_rot);
    out_num(o, O_run_dt_damping_factor, tr->damping_factor);
    out_num(o, O_run_dt_paper_estimate_s, tr->dt_paper);
    out_num(o, O_run_t_end_s, s->t);
    out_num(o, O_run_settle_time_s, p->run_settle_time);
    out_num(o, O_run_wall_time_s, rec->wall_time_s);
    out_num(o, O_run_settle_wall_time_s, rec->settle_wall_s);
    out_num(o, O_run_particle_steps_per_second,
           rec->wall_time_s > 0 ? (double)s->g.n_mobile * (double)s->step / rec->wall_time_s : 0.0);
    out_int(o, O_run_threads, s->threads);
    /* what the team did (team.h): steps run by s->threads threads, the rest by one */
    const TeamPlan *tp = &s->team;
    json_t *team = jo_object();
    out_int(team, O_team_segments, tp->segments);
    out_int(team, O_team_steps, tp->steps);
    out_int(team, O_team_steps_multi, tp->steps_multi);
    out_num(team, O_team_cost_per_step_1_s, tp->measured[0] ? tp->cost[0] : NAN);
    out_num(team, O_team_cost_per_step_multi_s, tp->measured[1] ? tp->cost[1] : NAN);
    out_set(o, O_run_team, team);
    out_str(o, O_run_kernel_path, simd_path_name(simd_path()));
}

int record_write_summary(const Sim *s, const TimestepReport *tr, const RunRecord *rec, const char *dir)
{
    const Params *p = &s->p;
    char buf[1024];
    json_t *o = jo_object();
    summary_run(o, s, tr, rec);
    out_set(o, O_run_effects, effects_json(p));
    step_describe(s, buf, sizeof buf);
    out_str(o, O_run_stages, buf);
    out_int(o, O_run_neighbour_rebuilds, s->n_rebuilds);
    int nonfinite, outside;
    record_health(s, &nonfinite, &outside);
    out_int(o, O_run_grains_nonfinite, nonfinite);
    out_int(o, O_run_grains_outside_domain, outside);
    json_t *por = jo_object();
    out_num(por, O_porosity_slab, s->porosity_slab);
    out_num(por, O_porosity_weak_layer, s->porosity_wl);
    out_set(o, O_run_porosity, por);
    out_set(o, O_run_geometry, geometry_json(s));
    if (p->effects_saw) {
        /* where the saw ended: at saw.stop_x, or pulled out at the onset (saw.stop_at_onset) */
        json_t *w = jo_object();
        out_num(w, O_saw_tip_m, s->saw.x_tip);
        out_bool(w, O_saw_withdrawn, s->saw.withdrawn);
        out_set(o, O_run_saw, w);
    }
    out_set(o, O_run_micro, micro_json(s));
    out_num(o, O_run_elastic_wave_speed_mps, sqrt(p->slab_youngs_modulus / p->slab_density));
    out_set(o, O_run_timers_s, timers_json(s));
    if (s->energy.on) {
        const EnergyReport e = energy_report(s);
        out_set(o, O_run_energy, energy_json(&e));
    }
    out_set(o, O_run_parameters, params_json(p));
    out_set(o, O_run_analysis, rec->analysis ? json_incref(rec->analysis) : jo_object());
    const int status = jo_write(o, dir, "summary.json");
    json_decref(o);
    return status;
}

int record_write_breaks(const Sim *s, const char *dir)
{
    AtomicFile af;
    FILE *f = atomic_open(&af, dir, "breaks.csv");
    out_csv_header(f, OG_breaks);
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
    char where[128];
    out_path(O_analysis_outcome, where, sizeof where);
    const json_t *program = json_object_get(doc, OUT_KEY(run, program));
    const json_t *analysis = json_object_get(doc, OUT_KEY(run, analysis)), *outcome = ji_path(doc, where);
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
