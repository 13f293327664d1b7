/* lab.c -- quasi-static slab and weak-layer tests.  See lab.h. */
#include "lab/lab.h"

#include <gsl/gsl_fit.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/clock.h"
#include "core/error.h"
#include "engine/step.h"
#include "integrate/integrate.h"
#include "integrate/timestep.h"
#include "scene/micro.h"
#include "scene/scene.h"
#include "wall/rig.h"
#include "wall/saw.h"

#define SAMPLES_PER_TEST 400
#define LAB_DT_FACTOR 0.5
/* weak-layer plate speed per metre of layer thickness (1/s): 4 mm/s for 4 cm;
 * four times slower moves the peaks by < 1 % (docs/MODEL.md section 12) */
#define LAB_WL_RATE 0.1


void curve_free(Curve *c)
{
    free(c->strain);
    free(c->stress);
    free(c->normal);
    free(c->shear);
    memset(c, 0, sizeof *c);
}

static void curve_add(Curve *c, double strain, double stress, double normal, double shear)
{
    if (c->n == c->cap) {
        c->cap = c->cap ? 2 * c->cap : 512;
        c->strain = dem_realloc(c->strain, (size_t)c->cap * sizeof(double));
        c->stress = dem_realloc(c->stress, (size_t)c->cap * sizeof(double));
        c->normal = dem_realloc(c->normal, (size_t)c->cap * sizeof(double));
        c->shear = dem_realloc(c->shear, (size_t)c->cap * sizeof(double));
    }
    c->strain[c->n] = strain;
    c->stress[c->n] = stress;
    c->normal[c->n] = normal;
    c->shear[c->n] = shear;
    c->n++;
}

/* A rig scene from the user's parameters: no gravity, no saw, local damping. */
static void lab_prepare(Sim *s, const Params *p)
{
    memset(s, 0, sizeof *s);
    s->p = *p;
    s->p.effects_gravity = 0;
    s->p.effects_saw = 0;
}

static void lab_start(Sim *s)
{
    TimestepReport tr = timestep_bound(s);
    s->dt_crit = tr.dt_crit;
    /* quasi-static: inertia is damped out and the step needs stability, not
     * accuracy; a fixed factor keeps the calibration independent of the
     * scene's run.dt_factor (the constants in params.def were found with it) */
    s->dt = LAB_DT_FACTOR * tr.dt_crit;
    s->local_damping = s->p.run_settle_damping;
    saw_init(s);
    step_assemble(s, 1); /* quasi-static: local damping on, no saw */
    step_prime(s);
}

/* Slope of stress against strain over the first n points of the curve whose
 * |stress| lies in [lo, hi] (Pa): Young's modulus of a slab test, or the
 * stiffness (Pa/m) of a weak-layer test before its peak. */
static double fit_slope_first(const Curve *c, int n, double lo, double hi)
{
    double *x = dem_malloc((size_t)(n > 0 ? n : 1) * sizeof(double)), *y = dem_malloc((size_t)(n > 0 ? n : 1) * sizeof(double));
    size_t m = 0;
    for (int k = 0; k < n; k++)
        if (fabs(c->stress[k]) >= lo && fabs(c->stress[k]) <= hi) {
            x[m] = c->strain[k];
            y[m] = c->stress[k];
            m++;
        }
    double c0, c1, cov00, cov01, cov11, sumsq;
    double slope = NAN;
    if (m >= 3 && gsl_fit_linear(x, 1, y, 1, m, &c0, &c1, &cov00, &cov01, &cov11, &sumsq) == 0) slope = c1;
    free(x);
    free(y);
    return slope;
}

static double fit_slope(const Curve *c, double lo, double hi) { return fit_slope_first(c, c->n, lo, hi); }

/* Pull (sign +1) or push (-1) the right plate of a slab sample at a constant
 * strain rate until |strain| = eps_max or, in tension, the stress has fallen
 * below half its peak.  Returns the peak |stress| (Pa). */
static double slab_load(Sim *s, int sign, double eps_max, double eps_rate, Curve *c, long *steps)
{
    const SlabLattice *lt = &s->lattice;
    const double span = (lt->nx - 1) * lt->pitch, area = lt->ny * lt->pitch * s->depth;
    const int q0 = s->rig[1].grain[0];
    const double x0 = s->g.x[q0];
    s->rig[1].vx = sign * eps_rate * span;
    const long n_steps = (long)ceil(eps_max / eps_rate / s->dt);
    const long every = n_steps / SAMPLES_PER_TEST > 0 ? n_steps / SAMPLES_PER_TEST : 1;
    double peak = 0.0;
    for (long k = 1; k <= n_steps; k++) {
        step_once(s);
        if (k % every) continue;
        double fx, fy;
        rig_force(s, 1, &fx, &fy);
        const double stress = -fx / area, strain = (s->g.x[q0] - x0) / span;
        curve_add(c, strain, stress, 0.0, 0.0);
        peak = fmax(peak, fabs(stress));
        if (sign > 0 && fabs(stress) < 0.5 * peak && peak > 0.0) break;
    }
    *steps += n_steps;
    return peak;
}

int lab_slab_test(const Params *p, int nx, int ny, SlabTest *out)
{
    memset(out, 0, sizeof *out);
    const double t0 = wall_clock();
    const double E = p->slab_youngs_modulus, st = p->slab_tensile_strength;
    out->youngs_target = E;
    out->tensile_target = st;
    out->kbar_n = micro_slab_bond_stiffness(p);
    const double eps_t = isinf(st) ? 1e-3 : 1.5 * st / E;
    /* quasi-static: the loading lasts 200 elastic transit times of the sample */
    const double transit = (nx - 1) * 2.0 * p->slab_grain_radius / sqrt(E / p->slab_density);
    for (int sign = 1; sign >= -1; sign -= 2) {
        static Sim s;
        lab_prepare(&s, p);
        scene_build_slab_sample(&s, nx, ny);
        lab_start(&s);
        const double eps_max = sign > 0 ? eps_t : 1e-3;
        Curve *c = sign > 0 ? &out->tension : &out->compression;
        const double peak = slab_load(&s, sign, eps_max, eps_max / (200.0 * transit), c, &out->steps);
        if (sign > 0) {
            out->tensile_measured = isinf(st) ? INFINITY : peak;
            out->youngs_tension = fit_slope(c, 0.1 * peak, 0.5 * peak);
        } else {
            out->youngs_compression = fit_slope(c, 0.1 * peak, peak);
        }
        sim_free(&s);
    }
    out->wall_s = wall_clock() - t0;
    return isfinite(out->youngs_tension) && isfinite(out->youngs_compression) ? 0 : 1;
}

/* Work of the resisting stress along the displacement (J/m^2), trapezoids. */
static double curve_work(const Curve *c)
{
    double w = 0.0;
    for (int k = 1; k < c->n; k++) w += 0.5 * (c->stress[k] + c->stress[k - 1]) * (c->strain[k] - c->strain[k - 1]);
    return w;
}

int lab_wl_run(const Params *p, double angle_deg, int n_forms, int to_failure, double rate_scale, EnvelopePoint *out, Curve *curve)
{
    static Sim s;
    lab_prepare(&s, p);
    scene_build_wl_sample(&s, n_forms);
    lab_start(&s);
    const double th = angle_deg * M_PI / 180.0, ux = sin(th), uy = -cos(th);
    const double area = s.column_length * s.depth, speed = rate_scale * LAB_WL_RATE * p->weak_layer_thickness;
    s.rig[0].vx = speed * ux;
    s.rig[0].vy = speed * uy;
    /* the strength is the first peak: the largest resistance before it first
     * falls to half of it.  To failure: on until the resistance falls below
     * 5 % of the peak (complete failure), or until it rises again past half
     * the peak after having fallen below a quarter of it (the debris of the
     * failed forms compacting: no longer the layer's failure), or a plate
     * travel of D_wl */
    const double d_max = (to_failure ? 1.0 : 0.25) * p->weak_layer_thickness, stop = to_failure ? 0.05 : 0.5;
    int low = 0;
    const long n_max = (long)ceil(d_max / speed / s.dt);
    const long every = 20;
    double peak = -INFINITY;
    int i_peak = 0, past_peak = 0;
    Curve own = {0}, *c = curve ? curve : &own;
    memset(out, 0, sizeof *out);
    out->angle_deg = angle_deg;
    out->porosity = s.porosity_wl;
    for (long k = 1; k <= n_max; k++) {
        step_once(&s);
        if (k % every) continue;
        double fx, fy;
        rig_force(&s, 0, &fx, &fy);
        const double resist = -(fx * ux + fy * uy) / area, normal = fy / area, shear = -fx / area;
        const double disp = speed * (double)k * s.dt;
        curve_add(c, disp, resist, normal, shear);
        if (!past_peak && resist > peak) {
            peak = resist;
            i_peak = c->n;
            out->peak_pa = resist;
            out->normal_pa = normal;
            out->shear_pa = shear;
            out->disp_at_peak_m = disp;
        }
        out->steps = k;
        past_peak |= peak > 0.0 && resist < 0.5 * peak;
        low |= past_peak && resist < 0.25 * peak;
        if (low && resist > 0.5 * peak) break; /* compaction, not failure: the previous sample ends the test */
        out->end_disp_m = disp;
        if (past_peak && resist < stop * peak) {
            out->complete = 1;
            break;
        }
    }
    out->stiffness_pa_per_m = fit_slope_first(c, i_peak, 0.1 * peak, 0.5 * peak);
    if (low && c->n > 0 && c->strain[c->n - 1] > out->end_disp_m) c->n--; /* drop the compaction sample */
    out->fracture_energy_j_per_m2 = curve_work(c);
    if (!curve) curve_free(&own);
    sim_free(&s);
    return peak > 0.0 ? 0 : 1;
}

int lab_wl_test(const Params *p, double angle_deg, int n_forms, EnvelopePoint *out, Curve *curve)
{
    return lab_wl_run(p, angle_deg, n_forms, 0, 1.0, out, curve);
}
