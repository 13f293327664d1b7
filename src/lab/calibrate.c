/* calibrate.c -- see calibrate.h. */
#include "lab/calibrate.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_roots.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/clock.h"
#include "core/error.h"
#include "io/atomic.h"
#include "io/jsonio.h"
#include "io/plot.h"
#include "lab/lab.h"
#include "scene/micro.h"

#define ROOT_REL_TOL CALIBRATE_ROOT_REL_TOL
#define ROOT_MAX_ITER 40
#define ROOT_MAX_GROW 12


void calibrate_defaults(CalibrateOptions *o)
{
    o->slab_nx = 20;
    o->slab_ny = 10;
    o->wl_forms = 6;
    o->angle_step_deg = 15.0;
    o->range = 1;
    o->scene_path = "";
}

static double rel_err(double measured, double target) { return measured / target - 1.0; }



/* ---- slab ------------------------------------------------------------- */

static void write_curve(FILE *f, const char *name, const Curve *c)
{
    for (int k = 0; k < c->n; k++) fprintf(f, "%s,%.9g,%.9g\n", name, c->strain[k], c->stress[k]);
}

/* The fracture test's numbers: the crack energy measured from the curve
 * beside Hillerborg's l sigma_t^2 / E and what the lattice can give
 * (micro_slab_fracture_energy), the crack's path, the energy's split. */
static double hillerborg_energy(const Params *p)
{
    return p->slab_fracture_length * p->slab_tensile_strength * p->slab_tensile_strength / p->slab_youngs_modulus;
}

static json_t *fracture_json(const SlabFracture *f, const Params *p)
{
    const double l = p->slab_fracture_length, target = hillerborg_energy(p);
    json_t *o = jo_object();
    jo_str(o, "test", "edge-notched sample in tension to complete separation, the plate driven so that the mean opening across "
                      "the notched section grows at a constant rate; G_f = (work of the plate - energy left) / ligament area");
    jo_int(o, "notch_rows", f->notch_rows);
    jo_num(o, "ligament_m", f->ligament_m);
    jo_num(o, "fracture_length_m", l);
    jo_num(o, "bond_softening", f->softening);
    jo_num(o, "peak_stress_pa", f->peak_pa);
    jo_num(o, "fracture_energy_j_m2", f->fracture_energy_j_m2);
    jo_num(o, "hillerborg_j_m2", target);
    jo_num(o, "lattice_j_m2", f->expected_j_m2);
    jo_num(o, "rel_error", rel_err(f->fracture_energy_j_m2, target));
    jo_num(o, "gauge_work_j_m2", f->gauge_energy_j_m2);
    jo_num(o, "bonds_j_m2", f->bonds_j / f->area_m2);
    jo_num(o, "elastic_left_j_m2", f->elastic_end_j / f->area_m2);
    jo_bool(o, "complete", f->complete);
    jo_int(o, "broken_notch_column", f->broken_notch);
    jo_int(o, "broken_other_horizontal", f->broken_horizontal_off);
    jo_int(o, "broken_vertical", f->broken_vertical);
    jo_int(o, "damaged_intact", f->damaged_intact);
    jo_num(o, "crack_length_m", f->crack_length_m);
    jo_num(o, "wall_time_s", f->wall_s);
    return o;
}

static int write_fracture_curve(const char *dir, const Curve *c)
{
    AtomicFile af;
    FILE *f = atomic_open(&af, dir, "fracture.csv");
    fprintf(f, "plate_travel_m,stress_pa,gauge_opening_m\n");
    for (int k = 0; k < c->n; k++) fprintf(f, "%.9g,%.9g,%.9g\n", c->strain[k], c->stress[k], c->normal[k]);
    return atomic_commit(&af);
}

int calibrate_slab(const Params *p, const CalibrateOptions *o, const char *dir)
{
    const double t0 = wall_clock();
    SlabTest main_test;
    int bad = lab_slab_test(p, o->slab_nx, o->slab_ny, &main_test);
    const int fracture = isfinite(p->slab_tensile_strength) && p->effects_slab_fracture;
    SlabFracture frac = {0};
    if (fracture) {
        FractureOptions fo;
        fracture_defaults(&fo);
        bad |= lab_slab_fracture(p, o->slab_nx, o->slab_ny, lab_notch_rows(o->slab_ny), &fo, &frac);
        bad |= write_fracture_curve(dir, &frac.curve);
        curve_free(&frac.curve);
    }
    AtomicFile cf;
    FILE *f = atomic_open(&cf, dir, "stress_strain.csv");
    fprintf(f, "test,strain,stress_pa\n");
    write_curve(f, "tension", &main_test.tension);
    write_curve(f, "compression", &main_test.compression);
    bad |= atomic_commit(&cf);
    static const double range_kbar[] = {1e3, 1e4, 1e5, 1e6, 1.5e6};
    const int n_range = o->range ? (int)(sizeof range_kbar / sizeof range_kbar[0]) : 0;
    SlabTest rt[5];
    for (int k = 0; k < n_range; k++) {
        Params q = *p;
        q.slab_youngs_modulus = micro_youngs_modulus(micro_contact_stiffness(p), range_kbar[k], p->slab_grain_radius);
        bad |= lab_slab_test(&q, o->slab_nx, o->slab_ny, &rt[k]);
    }
    const double wall = wall_clock() - t0;
    json_t *doc = jo_object();
    jo_str(doc, "test", "slab uniaxial tension and compression along x");
    jo_str(doc, "scene", o->scene_path);
    json_t *grains = jo_array();
    jo_append(grains, json_integer(o->slab_nx));
    jo_append(grains, json_integer(o->slab_ny));
    jo_set(doc, "sample_grains", grains);
    jo_str(doc, "relation", "E = (k_n + kbar_n) / (pi r); sigma_t^b = sigma_t kbar_n / (k_n + kbar_n)");
    jo_num(doc, "kbar_n_n_per_m", main_test.kbar_n);
    jo_num(doc, "youngs_modulus_target_pa", main_test.youngs_target);
    jo_num(doc, "youngs_modulus_measured_pa", main_test.youngs_tension);
    jo_num(doc, "youngs_modulus_compression_pa", main_test.youngs_compression);
    jo_num(doc, "youngs_modulus_rel_error", rel_err(main_test.youngs_tension, main_test.youngs_target));
    jo_num(doc, "youngs_modulus_compression_rel_error", rel_err(main_test.youngs_compression, main_test.youngs_target));
    jo_num_inf(doc, "tensile_strength_target_pa", main_test.tensile_target);
    jo_num_inf(doc, "tensile_strength_measured_pa", main_test.tensile_measured);
    jo_num(doc, "tensile_strength_rel_error",
           isinf(main_test.tensile_target) ? 0.0 : rel_err(main_test.tensile_measured, main_test.tensile_target));
    if (fracture) {
        jo_num(doc, "fracture_energy_target_j_m2", hillerborg_energy(p));
        jo_num(doc, "fracture_energy_lattice_j_m2", frac.expected_j_m2);
        jo_num(doc, "fracture_energy_measured_j_m2", frac.fracture_energy_j_m2);
        jo_num(doc, "fracture_energy_rel_error", rel_err(frac.fracture_energy_j_m2, hillerborg_energy(p)));
        jo_set(doc, "fracture", fracture_json(&frac, p));
    }
    json_t *range = jo_array();
    for (int k = 0; k < n_range; k++) {
        json_t *e = jo_object();
        jo_num(e, "kbar_n_n_per_m", range_kbar[k]);
        jo_num(e, "youngs_modulus_target_pa", rt[k].youngs_target);
        jo_num(e, "youngs_modulus_measured_pa", rt[k].youngs_tension);
        jo_num(e, "youngs_modulus_compression_pa", rt[k].youngs_compression);
        jo_num(e, "rel_error", rel_err(rt[k].youngs_tension, rt[k].youngs_target));
        jo_num_inf(e, "tensile_strength_measured_pa", rt[k].tensile_measured);
        jo_append(range, e);
    }
    jo_set(doc, "range", range);
    jo_num(doc, "wall_time_s", wall);
    bad |= jo_write(doc, dir, "calibration.json") != 0;
    json_decref(doc);
    printf("slab calibration (%d x %d grains, %.1f s)\n", o->slab_nx, o->slab_ny, wall);
    printf("  E target %.4g Pa   tension %.4g Pa (%+.2f %%)   compression %.4g Pa (%+.2f %%)\n", main_test.youngs_target,
           main_test.youngs_tension, 100 * rel_err(main_test.youngs_tension, main_test.youngs_target), main_test.youngs_compression,
           100 * rel_err(main_test.youngs_compression, main_test.youngs_target));
    if (isfinite(main_test.tensile_target))
        printf("  sigma_t target %.4g Pa   measured %.4g Pa (%+.2f %%)\n", main_test.tensile_target, main_test.tensile_measured,
               100 * rel_err(main_test.tensile_measured, main_test.tensile_target));
    if (fracture) {
        printf("  G_f (notched, %d of %d rows cut, l = %g m, u_f = %.3g): %.4g J/m^2; l sigma_t^2/E %.4g J/m^2 (%+.1f %%)%s\n",
               frac.notch_rows, frac.ny, p->slab_fracture_length, frac.softening, frac.fracture_energy_j_m2, hillerborg_energy(p),
               100 * rel_err(frac.fracture_energy_j_m2, hillerborg_energy(p)), frac.complete ? "" : "  -- INCOMPLETE");
        if (frac.expected_j_m2 > hillerborg_energy(p))
            printf("      l < 2 r: below the lattice's floor, 2 r sigma_t^2/E = %.4g J/m^2 (%+.1f %%)\n", frac.expected_j_m2,
                   100 * rel_err(frac.fracture_energy_j_m2, frac.expected_j_m2));
        printf("      crack: %d bonds of the notched column, %d other horizontal, %d vertical; %d intact bonds damaged\n",
               frac.broken_notch, frac.broken_horizontal_off, frac.broken_vertical, frac.damaged_intact);
    }
    for (int k = 0; k < n_range; k++)
        printf("  kbar_n = %-7.3g N/m: E target %.4g Pa, measured %.4g Pa (%+.2f %%)\n", range_kbar[k], rt[k].youngs_target,
               rt[k].youngs_tension, 100 * rel_err(rt[k].youngs_tension, rt[k].youngs_target));
    curve_free(&main_test.tension);
    curve_free(&main_test.compression);
    for (int k = 0; k < n_range; k++) {
        curve_free(&rt[k].tension);
        curve_free(&rt[k].compression);
    }
    plot_run(dir, "", "calib_slab.gp");
    return bad ? DEM_EXIT_RUNTIME : DEM_EXIT_OK;
}

/* ---- weak layer ------------------------------------------------------- */

/* One calibration constant against one target strength at one angle. */
typedef struct {
    Params p;
    int n_forms;
    double angle, target;
    int shear_constant;     /* 0: vary bond_tension_per_pa, 1: bond_shear_per_pa */
    int evaluations;
} StrengthProblem;

static double strength_at(double x, void *ctx)
{
    StrengthProblem *sp = ctx;
    Params q = sp->p;
    if (sp->shear_constant) q.weak_layer_bond_shear_per_pa = x;
    else q.weak_layer_bond_tension_per_pa = x;
    EnvelopePoint e;
    lab_wl_test(&q, sp->angle, sp->n_forms, &e, NULL);
    sp->evaluations++;
    return e.peak_pa - sp->target;
}

int calibrate_root(double (*f)(double x, void *ctx), void *ctx, double x_guess, double rel_tol, double *x_out)
{
    double lo = 0.7 * x_guess, hi = 1.4 * x_guess, flo = f(lo, ctx), fhi = f(hi, ctx);
    for (int k = 0; k < ROOT_MAX_GROW && flo * fhi > 0.0; k++) {
        if (flo > 0.0) { hi = lo; fhi = flo; lo *= 0.6; flo = f(lo, ctx); }
        else { lo = hi; flo = fhi; hi *= 1.6; fhi = f(hi, ctx); }
    }
    if (flo * fhi > 0.0) return 1;
    gsl_function F = {f, ctx};
    gsl_root_fsolver *slv = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
    gsl_root_fsolver_set(slv, &F, lo, hi);
    int status = GSL_CONTINUE;
    for (int it = 0; it < ROOT_MAX_ITER && status == GSL_CONTINUE; it++) {
        gsl_root_fsolver_iterate(slv);
        status = gsl_root_test_interval(gsl_root_fsolver_x_lower(slv), gsl_root_fsolver_x_upper(slv), 0.0, rel_tol);
    }
    *x_out = gsl_root_fsolver_root(slv);
    gsl_root_fsolver_free(slv);
    return status != GSL_SUCCESS;
}

/* The constant whose strength meets the target, from the linear guess. */
static int solve_strength(StrengthProblem *sp, double x_guess, double *x_out)
{
    return calibrate_root(strength_at, sp, x_guess, ROOT_REL_TOL, x_out);
}

/* Solve the constant in *x so that the strength at `angle` meets `target`,
 * starting from the proportional guess (strengths scale with the bonds). */
static int solve_constant(StrengthProblem *sp, int shear_constant, double angle, double target, double *x)
{
    sp->shear_constant = shear_constant;
    sp->angle = angle;
    sp->target = target;
    const double now = strength_at(*x, sp) + target;
    int fail = solve_strength(sp, *x * target / now, x);
    if (shear_constant) sp->p.weak_layer_bond_shear_per_pa = *x;
    else sp->p.weak_layer_bond_tension_per_pa = *x;
    return fail;
}

static int envelope(const Params *p, int n_forms, double step, EnvelopePoint *pts, FILE *curves)
{
    int n = 0;
    for (double a = 0.0; a <= 180.0 + 1e-9; a += step, n++) {
        Curve c = {0};
        lab_wl_run(p, a, n_forms, 1, 1.0, &pts[n], curves ? &c : NULL);
        for (int k = 0; curves && k < c.n; k++)
            fprintf(curves, "%g,%.6e,%.6g,%.6g,%.6g\n", a, c.strain[k], c.stress[k], c.normal[k], c.shear[k]);
        curve_free(&c);
    }
    return n;
}

static json_t *envelope_json(const EnvelopePoint *e, int n)
{
    json_t *arr = jo_array();
    for (int k = 0; k < n; k++) {
        json_t *o = jo_object();
        jo_num(o, "angle_deg", e[k].angle_deg);
        jo_num(o, "normal_pa", e[k].normal_pa);
        jo_num(o, "shear_pa", e[k].shear_pa);
        jo_num(o, "peak_pa", e[k].peak_pa);
        jo_num(o, "displacement_at_peak_m", e[k].disp_at_peak_m);
        jo_num(o, "stiffness_pa_per_m", e[k].stiffness_pa_per_m);
        jo_num(o, "fracture_energy_j_per_m2", e[k].fracture_energy_j_per_m2);
        jo_num(o, "end_displacement_m", e[k].end_disp_m);
        jo_bool(o, "complete", e[k].complete);
        jo_append(arr, o);
    }
    return arr;
}

/* The envelope point at `angle` (the envelope is sampled every `step`). */
static const EnvelopePoint *at_angle(const EnvelopePoint *e, int n, double angle)
{
    for (int k = 0; k < n; k++)
        if (fabs(e[k].angle_deg - angle) < 1e-9) return &e[k];
    return NULL;
}

/* The layer's own numbers: stiffness, displacement at the peak and fracture
 * energy in compression (0), shear (90) and tension (180 degrees), and what
 * one bond does: its spring per unit of its section and the opening at which
 * it breaks (or starts to soften). */
static void layer_numbers(json_t *doc, const Params *q, const EnvelopePoint *e, int n)
{
    static const struct { double angle; const char *name; } modes[] = {{0.0, "compression"}, {90.0, "shear"}, {180.0, "tension"}};
    for (size_t m = 0; m < sizeof modes / sizeof modes[0]; m++) {
        const EnvelopePoint *pt = at_angle(e, n, modes[m].angle);
        if (!pt) continue;
        json_t *o = jo_object();
        jo_num(o, "strength_pa", pt->peak_pa);
        jo_num(o, "stiffness_pa_per_m", pt->stiffness_pa_per_m);
        jo_num(o, "displacement_at_peak_m", pt->disp_at_peak_m);
        jo_num(o, "fracture_energy_j_per_m2", pt->fracture_energy_j_per_m2);
        jo_bool(o, "complete", pt->complete);
        jo_set(doc, modes[m].name, o);
    }
    const BondKindParams b = micro_wl_bond(q);
    const double per_area = b.kn / b.area;
    json_t *o = jo_object();
    jo_num(o, "spring_n_per_m", b.kn);
    jo_num(o, "section_m2", b.area);
    jo_num(o, "stiffness_per_area_pa_per_m", per_area);
    jo_num(o, "tensile_strength_pa", b.sig_t);
    jo_num(o, "shear_strength_pa", b.sig_s);
    jo_num(o, "opening_at_peak_m", b.sig_t / per_area);
    jo_num(o, "slip_at_peak_m", b.sig_s / (b.ks / b.area));
    jo_num(o, "softening", b.u_fail);
    jo_set(doc, "bond", o);
}

int calibrate_weak_layer(const Params *p, const CalibrateOptions *o, const char *dir)
{
    const double t0 = wall_clock();
    const double sc_target = p->weak_layer_compressive_strength;
    const double st_target = p->weak_layer_tension_compression_ratio * sc_target;
    StrengthProblem sp = {*p, o->wl_forms, 0.0, 0.0, 0, 0};
    double bt = p->weak_layer_bond_tension_per_pa, bs = p->weak_layer_bond_shear_per_pa;
    int fail = !isfinite(sc_target);
    /* tension fails the legs (bond tensile strength), compression the feet
     * (bond shear strength): solve each in turn until neither moves */
    for (int round = 0; round < 4 && !fail; round++) {
        const double bt_old = bt, bs_old = bs;
        fail |= solve_constant(&sp, 0, 180.0, st_target, &bt);
        fail |= solve_constant(&sp, 1, 0.0, sc_target, &bs);
        if (fabs(bt / bt_old - 1.0) < ROOT_REL_TOL && fabs(bs / bs_old - 1.0) < ROOT_REL_TOL) break;
    }
    Params q = sp.p;
    EnvelopePoint env[32], env2[32];
    AtomicFile cf;
    FILE *curves = atomic_open(&cf, dir, "curves.csv");
    fprintf(curves, "angle_deg,displacement_m,resisting_pa,normal_pa,shear_pa\n");
    const double step = fmin(15.0, o->angle_step_deg);
    const int n = envelope(&q, o->wl_forms, step, env, curves);
    fail |= atomic_commit(&cf);
    /* linearity: doubling sigma_c^WL (both bond strengths) must double the envelope */
    Params q2 = q;
    q2.weak_layer_compressive_strength = 2.0 * sc_target;
    envelope(&q2, o->wl_forms, 45.0, env2, NULL);
    double lin_max = 0.0;
    for (int k = 0; k * 45.0 <= 180.0; k++) {
        const int j = (int)(k * 45.0 / step + 0.5);
        lin_max = fmax(lin_max, fabs(env2[k].peak_pa / (2.0 * env[j].peak_pa) - 1.0));
    }
    const double sig_c = env[0].peak_pa, sig_t = env[n - 1].peak_pa, wall = wall_clock() - t0;
    AtomicFile ef;
    FILE *f = atomic_open(&ef, dir, "envelope.csv");
    fprintf(f, "angle_deg,normal_pa,shear_pa,peak_pa,displacement_at_peak_m,stiffness_pa_per_m,fracture_energy_j_per_m2\n");
    for (int k = 0; k < n; k++)
        fprintf(f, "%g,%.6g,%.6g,%.6g,%.4g,%.5g,%.5g\n", env[k].angle_deg, env[k].normal_pa, env[k].shear_pa, env[k].peak_pa,
                env[k].disp_at_peak_m, env[k].stiffness_pa_per_m, env[k].fracture_energy_j_per_m2);
    fail |= atomic_commit(&ef);
    json_t *doc = jo_object();
    jo_str(doc, "test", "weak layer mixed-mode loading, rigid top plate, angles 0 (compression) .. 180 (tension)");
    jo_str(doc, "scene", o->scene_path);
    jo_int(doc, "forms", o->wl_forms);
    jo_num(doc, "compressive_strength_target_pa", sc_target);
    jo_num(doc, "compressive_strength_pa", sig_c);
    jo_num(doc, "compressive_strength_rel_error", rel_err(sig_c, sc_target));
    jo_num(doc, "tensile_strength_target_pa", st_target);
    jo_num(doc, "tensile_strength_pa", sig_t);
    jo_num(doc, "tensile_strength_rel_error", rel_err(sig_t, st_target));
    jo_num(doc, "bond_tension_per_pa", bt);
    jo_num(doc, "bond_shear_per_pa", bs);
    jo_num(doc, "bond_tensile_strength_pa", micro_wl_bond(&q).sig_t);
    jo_num(doc, "bond_shear_strength_pa", micro_wl_bond(&q).sig_s);
    jo_num(doc, "bond_strength_ratio", micro_wl_bond(&q).sig_t / micro_wl_bond(&q).sig_s);
    jo_num(doc, "porosity", env[0].porosity);
    jo_num(doc, "linearity_max_rel_deviation", lin_max);
    jo_int(doc, "root_evaluations", sp.evaluations);
    jo_bool(doc, "converged", !fail);
    layer_numbers(doc, &q, env, n);
    jo_set(doc, "envelope", envelope_json(env, n));
    jo_num(doc, "wall_time_s", wall);
    fail |= jo_write(doc, dir, "calibration.json") != 0;
    json_decref(doc);
    printf("weak-layer calibration (%d forms, %d test runs, %.1f s)%s\n", o->wl_forms, sp.evaluations + n + 5, wall,
           fail ? "  -- NOT CONVERGED" : "");
    printf("  compressive strength %.1f Pa (target %.0f, %+.2f %%)   tensile strength %.1f Pa (target %.0f, %+.2f %%)\n", sig_c,
           sc_target, 100 * rel_err(sig_c, sc_target), sig_t, st_target, 100 * rel_err(sig_t, st_target));
    printf("  found: weak_layer.bond_tension_per_pa = %.6g   weak_layer.bond_shear_per_pa = %.6g\n", bt, bs);
    printf("         (bond strengths %.5g Pa in tension, %.5g Pa in shear: ratio %.3f)\n", micro_wl_bond(&q).sig_t,
           micro_wl_bond(&q).sig_s, micro_wl_bond(&q).sig_t / micro_wl_bond(&q).sig_s);
    printf("  envelope (angle, normal Pa, shear Pa):\n");
    for (int k = 0; k < n; k++) printf("    %5.1f  %8.1f  %8.1f\n", env[k].angle_deg, env[k].normal_pa, env[k].shear_pa);
    const EnvelopePoint *ec = at_angle(env, n, 0.0), *es = at_angle(env, n, 90.0), *et = at_angle(env, n, 180.0);
    if (ec && es && et)
        printf("  stiffness (Pa/m): compression %.3g  shear %.3g  tension %.3g\n"
               "  displacement at peak (mm): compression %.3f  shear %.3f  tension %.3f\n"
               "  fracture energy (J/m^2): compression %.3g  shear %.3g  tension %.3g\n",
               ec->stiffness_pa_per_m, es->stiffness_pa_per_m, et->stiffness_pa_per_m, 1e3 * ec->disp_at_peak_m,
               1e3 * es->disp_at_peak_m, 1e3 * et->disp_at_peak_m, ec->fracture_energy_j_per_m2, es->fracture_energy_j_per_m2,
               et->fracture_energy_j_per_m2);
    printf("  linearity (sigma_c^WL x2): max deviation %.2f %%\n", 100 * lin_max);
    plot_run(dir, "", "calib_envelope.gp");
    return fail ? DEM_EXIT_RUNTIME : DEM_EXIT_OK;
}
