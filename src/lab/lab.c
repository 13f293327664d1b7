/* lab.c -- quasi-static slab and weak-layer tests.  See lab.h. */
#include "lab/lab.h"

#include <gsl/gsl_fit.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/clock.h"
#include "core/error.h"
#include "engine/step.h"
#include "integrate/energy.h"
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

static void lab_start(Sim *s, int energy)
{
    TimestepReport tr = timestep_bound(s);
    s->dt_crit = tr.dt_crit;
    /* quasi-static: inertia is damped out and the step needs stability, not
     * accuracy; a fixed factor keeps the calibration independent of the
     * scene's run.dt_factor (the constants in params.def were found with it) */
    s->dt = LAB_DT_FACTOR * tr.dt_crit;
    s->local_damping = s->p.run_settle_damping;
    saw_init(s);
    /* quasi-static: local damping on, no saw; the energy accounting, if
     * asked, books what the bonds dissipate (not the local damping) */
    s->energy.on = energy;
    step_assemble(s, !energy);
    step_prime(s);
    energy_begin(s);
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

/* The points up to the largest |stress| (after it a softening slab's curve
 * comes down through the same stresses). */
static int up_to_peak(const Curve *c)
{
    int k_peak = 0;
    for (int k = 1; k < c->n; k++)
        if (fabs(c->stress[k]) > fabs(c->stress[k_peak])) k_peak = k;
    return k_peak + 1;
}

static double fit_slope(const Curve *c, double lo, double hi) { return fit_slope_first(c, up_to_peak(c), lo, hi); }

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
        lab_start(&s, 0);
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

/* ---- slab fracture ---------------------------------------------------- */

/* The gauge loop (gauge_loop): its rates and time constant, in elastic
 * transit times of the sample; halving both rates moves G_f by -2 to -6 %
 * (docs/MODEL.md section 12). */
#define FRACTURE_PRE_PEAK_TRANSITS 100.0
#define FRACTURE_POST_PEAK_TRANSITS 200.0
#define FRACTURE_LOOP_TRANSITS 2.0
#define FRACTURE_SAMPLES 2000
/* the travel (in peak stretches) the gauge is given to break brittle bonds:
 * the notched rows open by more than the ligament's bonds stretch */
#define FRACTURE_MIN_TRAVEL 4.0

void fracture_defaults(FractureOptions *o)
{
    o->rate_scale = 1.0;
    o->loop_transits = FRACTURE_LOOP_TRANSITS;
    o->record = 1;
}

int lab_notch_rows(int ny)
{
    const int n = (int)lround(0.2 * ny);
    return n > 0 ? n : 1;
}

/* Mean opening (m) across bond column c: the x distance of the grains either
 * side, less the pitch, averaged over the rows in row order. */
static double gauge_opening(const Sim *s, int c)
{
    const SlabLattice *lt = &s->lattice;
    double sum = 0.0;
    for (int iy = 0; iy < lt->ny; iy++)
        sum += s->g.x[lt->grain[iy * lt->nx + c + 1]] - s->g.x[lt->grain[iy * lt->nx + c]] - lt->pitch;
    return sum / lt->ny;
}

/* Where the crack went: the broken slab bonds by direction and column, the
 * intact ones past their peak. */
static void crack_census(const Sim *s, int c, SlabFracture *out)
{
    const SlabLattice *lt = &s->lattice;
    const Bonds *b = &s->b;
    for (int k = 0; k < b->n; k++) {
        if (b->intact[k]) {
            out->damaged_intact += b->umax[k] > 1.0;
            continue;
        }
        const int vertical = fabs(s->g.x[b->i[k]] - s->g.x[b->j[k]]) < 0.5 * lt->pitch;
        if (vertical) out->broken_vertical++;
        else out->broken_horizontal_off++;
    }
    for (int iy = 0; iy < lt->ny; iy++) {
        const int k = lt->hbond[iy * (lt->nx - 1) + c];
        if (k >= 0 && !b->intact[k]) {
            out->broken_notch++;
            out->broken_horizontal_off--;
        }
    }
    out->crack_length_m = lt->pitch * (out->broken_notch + out->broken_horizontal_off + out->broken_vertical);
}

/* Are the plates still joined by a path of intact bonds?  (A search from
 * the left plate's grains; the contacts carry no tension.) */
static int plates_joined(const Sim *s)
{
    const Bonds *b = &s->b;
    const int n = s->g.n;
    int *stack = dem_malloc((size_t)n * sizeof(int)), top = 0, joined = 0;
    char *seen = dem_calloc((size_t)n, 1);
    for (int m = 0; m < s->rig[0].n; m++) seen[stack[top++] = s->rig[0].grain[m]] = 1;
    char *right = dem_calloc((size_t)n, 1);
    for (int m = 0; m < s->rig[1].n; m++) right[s->rig[1].grain[m]] = 1;
    while (top > 0 && !joined) {
        const int q = stack[--top];
        joined = right[q];
        for (int e = b->inc.off[q]; e < b->inc.off[q + 1]; e++) {
            const int k = b->inc.ent[e] >> 1, o = b->i[k] == q ? b->j[k] : b->i[k];
            if (b->intact[k] && !seen[o]) seen[stack[top++] = o] = 1;
        }
    }
    free(stack);
    free(seen);
    free(right);
    return joined;
}

/* Has a bond passed its peak? */
static int any_softening(const Bonds *b)
{
    for (int k = b->n_stable; k < b->n; k++)
        if (b->umax[k] > 1.0) return 1;
    return 0;
}

/* The plate's force on the sample along +x (N): minus the sample's on it. */
static double plate_pull(const Sim *s)
{
    double fx, fy;
    rig_force(s, 1, &fx, &fy);
    return -fx;
}

/* The closed loop: the gauge's target opens at `rate` until a bond
 * softens, then at `rate_post`; the plate moves at gain x (target - gauge),
 * plus, before any softening, the speed that opens an intact sample's gauge
 * at the rate (its nx - 1 pairs in series share the plate's travel).  The
 * gain is that of a cracked section, whose gauge opens with the plate one to
 * one; with the transit's delay in the loop, a higher gain oscillates.
 * The plate does not move back while the sample pushes it. */
typedef struct {
    double rate, rate_post;   /* m/s */
    double gain, feed;        /* 1/s, m/s */
    double target;            /* m */
    int softening;
} GaugeLoop;

static double gauge_loop_speed(GaugeLoop *c, double gauge, double pull, double dt)
{
    c->target += (c->softening ? c->rate_post : c->rate) * dt;
    const double v = c->gain * (c->target - gauge) + (c->softening ? 0.0 : c->feed);
    /* never back into a sample that pushes: the faces of a crack open by
     * rotation close on each other, and compressing them is no test */
    return pull < 0.0 && v < 0.0 ? 0.0 : v;
}

/* The loop's rates for this sample: the gauge opens by a pair's peak stretch
 * over FRACTURE_PRE_PEAK_TRANSITS elastic transit times of the sample, then
 * by the bonds' softening travel (at least FRACTURE_MIN_TRAVEL peak
 * stretches) over FRACTURE_POST_PEAK_TRANSITS, so that the crack crosses the
 * section in about as many transit times at every grain radius. */
static GaugeLoop gauge_loop(const Params *p, const FractureOptions *o, const SlabFracture *f, double *travel)
{
    const double transit = (f->nx - 1) * 2.0 * p->slab_grain_radius / sqrt(p->slab_youngs_modulus / p->slab_density);
    GaugeLoop c = {0};
    *travel = fmax(f->softening, FRACTURE_MIN_TRAVEL) * f->peak_stretch_m;
    c.rate = o->rate_scale * f->peak_stretch_m / (FRACTURE_PRE_PEAK_TRANSITS * transit);
    c.rate_post = o->rate_scale * *travel / (FRACTURE_POST_PEAK_TRANSITS * transit);
    c.gain = 1.0 / (o->loop_transits * transit);
    c.feed = (f->nx - 1) * c.rate;
    return c;
}

/* The sample's geometry and what the micro relations promise. */
static void fracture_start(const Params *p, int nx, int ny, int notch_rows, double depth, SlabFracture *out)
{
    const double r = p->slab_grain_radius;
    out->nx = nx, out->ny = ny, out->notch_rows = notch_rows;
    out->ligament_m = 2.0 * r * (ny - notch_rows);
    out->area_m2 = out->ligament_m * depth;
    out->peak_stretch_m = 2.0 * r * p->slab_tensile_strength / p->slab_youngs_modulus;
    out->softening = micro_slab_bond_softening(p);
    out->expected_j_m2 = micro_slab_fracture_energy(p);
}

/* The energy left at the end and where the crack went. */
static void fracture_finish(const Sim *s, int c, double peak, double f_end, double g_end, SlabFracture *out)
{
    const EnergyReport e = energy_report(s);
    out->peak_pa = peak / out->area_m2;
    out->elastic_end_j = e.elastic;
    out->kinetic_end_j = e.kinetic;
    out->bonds_j = e.diss_bonds + e.broken;
    out->fracture_energy_j_m2 = (out->work_j - e.elastic - e.kinetic) / out->area_m2;
    out->end_force_ratio = f_end / peak;
    out->gauge_end_m = g_end;
    crack_census(s, c, out);
}

int lab_slab_fracture(const Params *p, int nx, int ny, int notch_rows, const FractureOptions *o, SlabFracture *out)
{
    memset(out, 0, sizeof *out);
    const double t0 = wall_clock();
    static Sim s;
    lab_prepare(&s, p);
    scene_build_slab_notched(&s, nx, ny, notch_rows);
    lab_start(&s, 1);
    fracture_start(p, nx, ny, notch_rows, s.depth, out);
    double travel;
    GaugeLoop loop = gauge_loop(p, o, out, &travel);
    /* to complete separation, or (a crack the gauge does not see) a gauge
     * opening of three times the softening travel */
    const long n_max = (long)ceil((out->peak_stretch_m / loop.rate + 3.0 * travel / loop.rate_post) / s.dt);
    const long every = n_max / FRACTURE_SAMPLES > 0 ? n_max / FRACTURE_SAMPLES : 1;
    const int c = (nx - 2) / 2, q0 = s.rig[1].grain[0];
    const double x0 = s.g.x[q0], g0 = gauge_opening(&s, c);
    double f_old = plate_pull(&s), x_old = x0, peak = 0.0, g = 0.0;
    int past_peak = 0;
    for (out->steps = 1; out->steps <= n_max; out->steps++) {
        s.rig[1].vx = gauge_loop_speed(&loop, g, f_old, s.dt);
        step_once(&s);
        loop.softening = loop.softening || any_softening(&s.b);
        const double f = plate_pull(&s), x = s.g.x[q0], g_new = gauge_opening(&s, c) - g0;
        out->work_j += 0.5 * (f + f_old) * (x - x_old);
        out->gauge_energy_j_m2 += 0.5 * (f + f_old) * (g_new - g) / out->area_m2;
        g = g_new, f_old = f, x_old = x;
        peak = fmax(peak, f);
        past_peak |= f < 0.5 * peak;
        if (past_peak) out->gauge_lag_max_m = fmax(out->gauge_lag_max_m, fabs(loop.target - g));
        /* the end: the sample in two, the force gone */
        out->complete = past_peak && fabs(f) <= FRACTURE_END_RATIO * peak && !plates_joined(&s);
        if (o->record && (out->steps % every == 0 || out->complete)) curve_add(&out->curve, x - x0, f / out->area_m2, g, 0.0);
        if (out->complete) break;
    }
    out->steps = out->steps < n_max ? out->steps : n_max;
    fracture_finish(&s, c, peak, f_old, g, out);
    sim_free(&s);
    out->wall_s = wall_clock() - t0;
    return peak > 0.0 && isfinite(out->fracture_energy_j_m2) ? 0 : 1;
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
    lab_start(&s, 0);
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
