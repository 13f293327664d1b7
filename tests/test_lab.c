/* test_lab.c -- acceptance tests of the calibration (src/lab/, docs/MODEL.md section 12).
 *
 * Verifies, with numbers measured by the virtual laboratory:
 *   - slab, through `pst calibrate slab`'s own function (calibrate_slab, on
 *     its 20 x 10 grain sample, into a temporary directory): at the scene's
 *     E and across the paper's range kbar_n = 1e3 ... 1.5e6 N/m, the measured
 *     Young's modulus in tension and in compression equals Eq. 4, E = (k_n +
 *     kbar_n) / (pi r), within 0.45 % and the tensile strength equals
 *     slab.tensile_strength within 0.35 %, README's figures (measured: E
 *     -0.44 % in tension at the default 7.8 MPa, at most -0.38 % across the
 *     range; sigma_t -0.02 % at the default, -0.31 % at 1.5e6 N/m); the default
 *     sample did fail (its tension curve ends below half its peak); a purely
 *     elastic slab reports an infinite strength and stays linear up to strain
 *     1e-3 (stress there E x strain within 0.45 %);
 *   - the slab's fracture energy (lab_slab_fracture, docs/MODEL.md section
 *     12): a 0.4 x 0.2 m sample, a fifth of its rows notched, pulled to
 *     complete separation under closed-loop control of the opening across
 *     the notch.  At slab.fracture_length l = 0.03 m and r = 10 and 5 mm
 *     (l >= 2 r: the lattice resolves l) G_f is l sigma_t^2 / E within 6 %
 *     and the two radii agree within 5 % (measured -1.4 % and -1.9 %, 0.4 %
 *     apart; MODEL's table: -4.3 ... +4.5 % over r = 10 ... 3.5 mm and
 *     l = 0.01, 0.03 m); the crack is one straight column through the
 *     ligament, nothing else broken or damaged, the energy left at the end
 *     below 5 % of the work (measured 3 %), the bonds' share of G_f above
 *     80 % (90-93 %).  At the defaults (l = r = 1 cm < 2 r, brittle bonds)
 *     calibrate_slab's G_f is the lattice's floor 2 r sigma_t^2 / E within
 *     10 % (measured -2.2 %), with the same straight crack;
 *   - the GSL search of the calibrations (calibrate_root) on functions with a
 *     known root: the bracket grows up and down to it, Brent lands within the
 *     relative tolerance asked, and a function without a root is reported;
 *   - the weak-layer calibration (calibrate_weak_layer) on a rig of one form,
 *     started from constants 10 % low: it reports convergence, meets the
 *     compressive target within CALIBRATE_ROOT_REL_TOL and the tensile one
 *     within twice it (calibrate.h), and the constants it writes give those
 *     strengths when tested again.  Only the solver's contract is asserted:
 *     the weak layer's numbers are being redesigned (issue 10);
 *   - weak layer, default (calibrated) constants, 6 Lambda triangles: the
 *     compressive strength (loading angle 0) is within 5 % of 750 Pa and the
 *     tensile strength (angle 180) within 5 % of 0.8 x 750 = 600 Pa; at 30,
 *     45 and 60 degrees the shear stress at failure is below half the
 *     compressive strength; the shear at failure falls as the normal stress
 *     at failure approaches the compressive strength (shear at 15 degrees <
 *     shear at 60 degrees); the envelope is linear in the strength: doubling
 *     weak_layer.compressive_strength doubles the peaks at 0, 90 and 180
 *     degrees within 3 %;
 *   - stability of the weak layer under the slab's weight: the default PST
 *     scene with no saw, a purely elastic slab and a 0.6 m column (the weak
 *     layer is uniform, so a short column is representative), with slab
 *     density such that rho g D = 650 Pa < sigma_c^WL = 750 Pa, breaks no
 *     weak-layer or interface bond while settling nor in the following 1 s
 *     of simulated time; the counter-check at rho g D = 850 Pa > 750 Pa must
 *     break weak-layer bonds (so the first check can fail).  Measured once
 *     while writing this test, not asserted: with the default settling
 *     (0.1 s, gravity ramped over 0.06 s) 670 Pa holds and 700 Pa fails, by
 *     shear at the Lambda feet next to the column's free ends, where the
 *     slab's weight plus the layer's own weight (36 Pa) comes within 2-6 %
 *     of the rig's sigma_c.  With 0.05 s of settling even 600 Pa failed: the
 *     compliant layer (kbar_n = 8e3 N/m; slab on it: period ~40 ms) is then
 *     loaded dynamically.
 * Why: the PST's outcome hangs on the slab's stiffness and strength and on
 * the weak layer's envelope; the user gives macroscopic values and trusts
 * the program's micro parameters to deliver them.
 *
 * Everything runs on one OpenMP thread (as `pst calibrate` does); step_once
 * is called outside a parallel region, where the stages' orphaned
 * work-sharing loops run serially.  Run time about 14 s on one core
 * (calibrate_slab 2.5 s, the fracture energy 3 s, the weak-layer
 * calibration 1.5 s, two 1 s stability runs 2-5 s each).
 */
#include "testutil.h"

#include <time.h>

#include "lab/calibrate.h"
#include "jsontest.h"
#include "core/params.h"
#include "lab/lab.h"
#include "run/run.h"
#include "scene/micro.h"

#include "fsutil.h"
#include "child.h"

#ifdef _OPENMP
#include <omp.h>
#endif

#define SLAB_NX 20       /* slab sample, grains along the load */
#define SLAB_NY 10       /* slab sample, grains across */
#define WL_TRIANGLES 6   /* weak-layer sample, as pst calibrate weak-layer */
#define G G_ACCEL          /* m/s^2 (core/snow.h) */
#define ERRLEN 2048
/* README's figures for `pst calibrate slab` (measured: see the top) */
#define SLAB_E_TOL 0.0045
#define SLAB_SIGMA_T_TOL 0.0035
/* the slab's fracture energy against l sigma_t^2 / E where l >= 2 r, and the
 * lattice's floor 2 r sigma_t^2 / E below (measured: see the top) */
#define SLAB_GF_TOL 0.06
#define SLAB_GF_CONVERGENCE_TOL 0.05
/* the calibrated constants of params.def, to their 6 digits (docs/MODEL.md section 12) */
#define WL_STRENGTH_TOL 0.001

static char *g_dir; /* mkdtemp directory for the calibrations' outputs */


/* ---- slab ------------------------------------------------------------------ */

/* Eq. 4 written out here (not micro_youngs_modulus): E = (k_n + kbar_n)/(pi r). */
static double eq4(double kn, double kbar, double r) { return (kn + kbar) / (M_PI * r); }

/* One measured entry of calibration.json (the top level or one of "range"):
 * E in tension and compression against Eq. 4 at kbar, sigma_t against its target. */
static void check_slab_entry(const char *obj, const char *e_key, const char *ec_key, const char *st_key, double kbar,
                             const Params *p)
{
    const double E = eq4(p->contact_normal_stiffness, kbar, p->slab_grain_radius);
    const double et = json_get_number(obj, e_key), ec = json_get_number(obj, ec_key), st = json_get_number(obj, st_key);
    print_message("slab kbar_n = %-8.3g N/m: E Eq.4 %.6g Pa, tension %+.3f %%, compression %+.3f %%, sigma_t %+.3f %%\n", kbar, E,
                  100.0 * (et / E - 1.0), 100.0 * (ec / E - 1.0), 100.0 * (st / p->slab_tensile_strength - 1.0));
    tu_assert_close(et, E, SLAB_E_TOL, 0.0);
    tu_assert_close(ec, E, SLAB_E_TOL, 0.0);
    tu_assert_close(st, p->slab_tensile_strength, SLAB_SIGMA_T_TOL, 0.0);
}

/* Hillerborg's l sigma_t^2 / E, written out here. */
static double hillerborg(const Params *p)
{
    return p->slab_fracture_length * p->slab_tensile_strength * p->slab_tensile_strength / p->slab_youngs_modulus;
}

/* The fracture test of calibration.json at the defaults (l = 2 cm = 2 r: the
 * finest l the default lattice resolves, where l sigma_t^2 / E meets the
 * lattice's floor 2 r sigma_t^2 / E; the bonds soften with the mapped u_f):
 * the measured G_f, the two references, one straight crack through the
 * ligament and nothing else broken. */
static void check_slab_fracture_entry(const char *json, const Params *p)
{
    const double floor_j = 2.0 * p->slab_grain_radius * p->slab_tensile_strength * p->slab_tensile_strength / p->slab_youngs_modulus;
    const double g = json_get_number(json, "fracture_energy_measured_j_m2");
    print_message("slab fracture at the defaults (l = %g m, r = %g m): G_f %.5g J/m^2, l sigma_t^2/E %.5g, floor 2 r sigma_t^2/E %.5g "
                  "(%+.2f %%)\n", p->slab_fracture_length, p->slab_grain_radius, g, hillerborg(p), floor_j, 100.0 * (g / floor_j - 1.0));
    tu_assert_close(p->slab_fracture_length, 2.0 * p->slab_grain_radius, 1e-12, 0.0);
    tu_assert_close(json_get_number(json, "fracture_energy_target_j_m2"), hillerborg(p), 1e-12, 0.0);
    tu_assert_close(json_get_number(json, "fracture_energy_lattice_j_m2"), floor_j, 1e-12, 0.0);
    tu_assert_close(json_get_number(json, "fracture.fracture_energy_j_m2"), g, 1e-15, 0.0);
    tu_assert_close(json_get_number(json, "fracture.bond_softening"), micro_slab_bond_softening(p), 1e-12, 0.0);
    tu_assert_close(g, hillerborg(p), SLAB_GF_TOL, 0.0);
    assert_true(json_true_at(json, "fracture.complete"));
    tu_assert_close(json_get_number(json, "fracture.notch_rows"), 2.0, 0.0, 0.0);
    tu_assert_close(json_get_number(json, "fracture.broken_notch_column"), SLAB_NY - 2.0, 0.0, 0.0);
    tu_assert_close(json_get_number(json, "fracture.broken_other_horizontal"), 0.0, 0.0, 0.0);
    tu_assert_close(json_get_number(json, "fracture.broken_vertical"), 0.0, 0.0, 0.0);
    tu_assert_close(json_get_number(json, "fracture.damaged_intact"), 0.0, 0.0, 0.0);
}

/* calibrate_slab's outputs into g_dir/NAME (its gnuplot warning silenced: the
 * plot scripts are not next to the test binary); calibration.json, malloc'd. */
static char *run_calibration(const Params *p, const CalibrateOptions *o, int wl, const char *name)
{
    char dir[PATH_LEN], path[PATH_LEN + 32];
    snprintf(dir, sizeof dir, "%s/%s", g_dir, name);
    assert_int_equal(mkdir(dir, 0700), 0);
    const int saved = stderr_to("/dev/null");
    const int status = wl ? calibrate_weak_layer(p, o, dir) : calibrate_slab(p, o, dir);
    stderr_restore(saved);
    assert_int_equal(status, 0);
    snprintf(path, sizeof path, "%s/calibration.json", dir);
    char *json = slurp_file(path);
    assert_non_null(json);
    return json;
}

static void test_calibrate_slab(void **state)
{
    (void)state;
    Params p;
    params_defaults(&p);
    CalibrateOptions o;
    calibrate_defaults(&o);
    assert_int_equal(o.slab_nx, SLAB_NX);
    assert_int_equal(o.slab_ny, SLAB_NY);
    char *json = run_calibration(&p, &o, 0, "slab");
    const double kbar = json_get_number(json, "kbar_n_n_per_m");
    tu_assert_close(kbar, M_PI * p.slab_grain_radius * p.slab_youngs_modulus - p.contact_normal_stiffness, 1e-7, 0.0);
    check_slab_entry(json, "youngs_modulus_measured_pa", "youngs_modulus_compression_pa", "tensile_strength_measured_pa", kbar, &p);
    check_slab_fracture_entry(json, &p);
    /* the "range" entries, flat objects in one array */
    static const double range[] = {1e3, 1e4, 1e5, 1e6, 1.5e6};
    const char *q = strstr(json, "\"range\": [");
    assert_non_null(q);
    for (size_t k = 0; k < sizeof range / sizeof range[0]; k++) {
        q = strchr(q, '{');
        assert_non_null(q);
        const char *end = strchr(q, '}');
        assert_non_null(end);
        char entry[1024];
        assert_true(end - q + 1 < (long)sizeof entry);
        snprintf(entry, sizeof entry, "%.*s", (int)(end - q + 1), q);
        tu_assert_close(json_get_number(entry, "kbar_n_n_per_m"), range[k], 1e-6, 0.0);
        check_slab_entry(entry, "youngs_modulus_measured_pa", "youngs_modulus_compression_pa", "tensile_strength_measured_pa",
                         range[k], &p);
        q = end;
    }
    free(json);
}

static void test_slab_tensile_strength(void **state)
{
    (void)state;
    Params p;
    params_defaults(&p);
    SlabTest t;
    assert_int_equal(lab_slab_test(&p, SLAB_NX, SLAB_NY, &t), 0);
    print_message("slab %dx%d at the default E = %.4g Pa: tensile strength %.5g Pa, target %.5g Pa (%+.2f %%); "
                  "E tension %.5g Pa, compression %.5g Pa\n",
                  SLAB_NX, SLAB_NY, p.slab_youngs_modulus, t.tensile_measured, p.slab_tensile_strength,
                  100.0 * (t.tensile_measured / p.slab_tensile_strength - 1.0), t.youngs_tension, t.youngs_compression);
    assert_true(isfinite(t.tensile_measured));
    tu_assert_close(t.tensile_measured, p.slab_tensile_strength, SLAB_SIGMA_T_TOL, 0.0);
    /* the sample did fail: the tension curve ends well below its peak */
    assert_true(t.tension.n > 10);
    assert_true(fabs(t.tension.stress[t.tension.n - 1]) < 0.5 * t.tensile_measured);
    curve_free(&t.tension);
    curve_free(&t.compression);
}

static void test_slab_elastic(void **state)
{
    (void)state;
    Params p;
    params_defaults(&p);
    p.slab_tensile_strength = INFINITY;
    SlabTest t;
    assert_int_equal(lab_slab_test(&p, SLAB_NX, SLAB_NY, &t), 0);
    const Curve *c = &t.tension;
    assert_true(c->n > 10);
    const double eps_end = c->strain[c->n - 1], sig_end = c->stress[c->n - 1];
    print_message("elastic slab %dx%d: tensile strength %g; tension to strain %.4g, stress there %.5g Pa "
                  "(E x strain = %.5g Pa); E tension %.5g Pa, compression %.5g Pa (target %.5g)\n",
                  SLAB_NX, SLAB_NY, t.tensile_measured, eps_end, sig_end, p.slab_youngs_modulus * eps_end,
                  t.youngs_tension, t.youngs_compression, p.slab_youngs_modulus);
    assert_true(isinf(t.tensile_measured) && t.tensile_measured > 0.0);
    assert_true(isinf(t.tensile_target));
    /* pulled to strain 1e-3 (the last sample within a step of it) without
     * breaking: still linear at the end, within the relation's 0.45 % */
    tu_assert_close(eps_end, 1e-3, 0.005, 0.0);
    tu_assert_close(sig_end, p.slab_youngs_modulus * eps_end, SLAB_E_TOL, 0.0);
    tu_assert_close(t.youngs_tension, p.slab_youngs_modulus, SLAB_E_TOL, 0.0);
    tu_assert_close(t.youngs_compression, p.slab_youngs_modulus, SLAB_E_TOL, 0.0);
    curve_free(&t.tension);
    curve_free(&t.compression);
}

/* The fracture test of a 0.4 x 0.2 m sample at grain radius r (rows and
 * columns from the sample's size in metres), a fifth of its rows notched. */
static SlabFracture slab_fracture_at(double r, double l)
{
    Params p;
    params_defaults(&p);
    p.slab_grain_radius = r;
    p.slab_fracture_length = l;
    const int nx = (int)lround(0.4 / (2.0 * r)), ny = (int)lround(0.2 / (2.0 * r));
    FractureOptions o;
    fracture_defaults(&o);
    o.record = 0;
    SlabFracture f;
    assert_int_equal(lab_slab_fracture(&p, nx, ny, lab_notch_rows(ny), &o, &f), 0);
    const double g_bonds = f.bonds_j / f.area_m2;
    print_message("slab fracture r = %g mm, l = %g m (%d x %d grains, %d rows notched, u_f = %.4g): G_f %.5g J/m^2 = %.4f x "
                  "l sigma_t^2/E (%.5g); gauge work %.5g, bonds %.5g, left %.2f %% of the work; crack %d + %d + %d bonds, %d damaged; "
                  "peak %.0f Pa; %ld steps, %.1f s\n",
                  1e3 * r, l, nx, ny, f.notch_rows, f.softening, f.fracture_energy_j_m2, f.fracture_energy_j_m2 / hillerborg(&p),
                  hillerborg(&p), f.gauge_energy_j_m2, g_bonds, 100.0 * (f.elastic_end_j + f.kinetic_end_j) / f.work_j, f.broken_notch, f.broken_horizontal_off,
                  f.broken_vertical, f.damaged_intact, f.peak_pa, f.steps, f.wall_s);
    /* one straight crack through the ligament, to complete separation */
    assert_true(f.complete);
    assert_int_equal(f.broken_notch, ny - f.notch_rows);
    assert_int_equal(f.broken_horizontal_off + f.broken_vertical + f.damaged_intact, 0);
    tu_assert_close(f.crack_length_m, f.ligament_m, 1e-12, 0.0);
    /* what the test books: the work went into the crack (the bonds' share
     * of it at least 80 %), the energy left at the end (the halves still
     * ringing: 2-4 %, measured) is small */
    assert_true(f.elastic_end_j + f.kinetic_end_j < 0.05 * f.work_j);
    assert_true(g_bonds > 0.8 * f.fracture_energy_j_m2 && g_bonds <= f.fracture_energy_j_m2);
    return f;
}

/* G_f = l sigma_t^2 / E within 6 % where the lattice resolves l (l >= 2 r),
 * the same at r = 10 and 5 mm within 5 % (docs/MODEL.md section 12; measured
 * at l = 0.03 m: -1.4 % and -1.9 %, 0.4 % apart; over r = 10 ... 3.5 mm and
 * l = 0.01, 0.03 m: -4.3 % ... +4.5 %). */
static void test_slab_fracture_energy(void **state)
{
    (void)state;
    const double l = 0.03, target = l * 1e4 * 1e4 / 7.8e6;
    const SlabFracture coarse = slab_fracture_at(0.01, l), fine = slab_fracture_at(0.005, l);
    tu_assert_close(coarse.expected_j_m2, target, 1e-12, 0.0);
    tu_assert_close(coarse.fracture_energy_j_m2, target, SLAB_GF_TOL, 0.0);
    tu_assert_close(fine.fracture_energy_j_m2, target, SLAB_GF_TOL, 0.0);
    tu_assert_close(fine.fracture_energy_j_m2, coarse.fracture_energy_j_m2, SLAB_GF_CONVERGENCE_TOL, 0.0);
}

/* ---- the calibration searches ------------------------------------------------- */

typedef struct { double root; int calls; } Cubic;

/* (x/root)^3 - 1: increasing on x > 0, root known. */
static double cubic(double x, void *ctx)
{
    Cubic *c = ctx;
    c->calls++;
    const double u = x / c->root;
    return u * u * u - 1.0;
}

static double no_root(double x, void *ctx)
{
    (void)ctx;
    return x * x + 1.0;
}

/* The bracket grows from the guess toward the root (x 1.6 up, x 0.6 down)
 * and Brent narrows it to the relative width asked. */
static void test_calibrate_root(void **state)
{
    (void)state;
    /* at, below and above the root, and near the ends of the reach: 12
     * growths take the bracket to [0.7 x 0.6^12, 1.4 x 1.6^12] = [1.5e-3, 394]
     * times the guess */
    static const double guesses[] = {2.0, 0.05, 40.0, 2.0 / 300.0, 2.0 / 2e-3};
    for (size_t k = 0; k < sizeof guesses / sizeof guesses[0]; k++) {
        for (double tol = 1e-3; tol >= 1e-9; tol *= 1e-3) {
            Cubic c = {2.0, 0};
            double x = NAN;
            assert_int_equal(calibrate_root(cubic, &c, guesses[k], tol, &x), 0);
            print_message("    guess %g, tolerance %g: root %.12g after %d evaluations\n", guesses[k], tol, x, c.calls);
            tu_assert_close(x, 2.0, tol, 0.0);
        }
    }
    double x = NAN;
    Cubic beyond = {2.0, 0};
    assert_int_equal(calibrate_root(cubic, &beyond, 2.0 / 500.0, 1e-6, &x), 1); /* out of reach, both ways */
    assert_int_equal(calibrate_root(cubic, &beyond, 2.0 / 1e-3, 1e-6, &x), 1);
    assert_int_equal(calibrate_root(no_root, NULL, 1.0, 1e-6, &x), 1);
}

/* `pst calibrate weak-layer` on one form, from constants 10 % below the
 * defaults, meets its targets within its stated tolerance.  (From a shear
 * constant 30 % low it does not converge on today's layer: the tensile test
 * then fails in shear and no longer depends on the tension constant.) */
static void test_calibrate_weak_layer_contract(void **state)
{
    (void)state;
    Params p;
    params_defaults(&p);
    p.weak_layer_bond_tension_per_pa *= 0.9;
    p.weak_layer_bond_shear_per_pa *= 0.9;
    CalibrateOptions o;
    calibrate_defaults(&o);
    o.wl_forms = 1;
    char *json = run_calibration(&p, &o, 1, "weak_layer");
    assert_true(json_true_at(json, "converged"));
    const double ec = json_get_number(json, "compressive_strength_rel_error");
    const double et = json_get_number(json, "tensile_strength_rel_error");
    print_message("    weak layer on 1 form: compressive %+.2e, tensile %+.2e (tolerance %g), %g root evaluations\n", ec, et,
                  CALIBRATE_ROOT_REL_TOL, json_get_number(json, "root_evaluations"));
    tu_assert_close(ec, 0.0, 0.0, CALIBRATE_ROOT_REL_TOL);
    tu_assert_close(et, 0.0, 0.0, 2.0 * CALIBRATE_ROOT_REL_TOL);
    /* the constants it found, tested again */
    Params q = p;
    q.weak_layer_bond_tension_per_pa = json_get_number(json, "bond_tension_per_pa");
    q.weak_layer_bond_shear_per_pa = json_get_number(json, "bond_shear_per_pa");
    free(json);
    EnvelopePoint c, t;
    assert_int_equal(lab_wl_test(&q, 0.0, 1, &c, NULL), 0);
    assert_int_equal(lab_wl_test(&q, 180.0, 1, &t, NULL), 0);
    const double sc = p.weak_layer_compressive_strength, st = p.weak_layer_tension_compression_ratio * sc;
    tu_assert_close(c.peak_pa, sc, CALIBRATE_ROOT_REL_TOL, 0.0);
    tu_assert_close(t.peak_pa, st, 2.0 * CALIBRATE_ROOT_REL_TOL, 0.0);
}

/* ---- weak layer -------------------------------------------------------------- */

static EnvelopePoint wl_point(const Params *p, double angle)
{
    EnvelopePoint e;
    assert_int_equal(lab_wl_test(p, angle, WL_TRIANGLES, &e, NULL), 0);
    print_message("WL sigma_c = %g Pa, angle %5.1f: normal %8.2f Pa, shear %7.2f Pa, peak %8.2f Pa at %.3g m "
                  "(porosity %.3f, %ld steps)\n",
                  p->weak_layer_compressive_strength, angle, e.normal_pa, e.shear_pa, e.peak_pa, e.disp_at_peak_m,
                  e.porosity, e.steps);
    return e;
}

/* The calibrated defaults meet the targets within the precision of the
 * constants written to params.def (6 digits: 750.0 and 600.2 Pa measured). */
static void test_wl_compressive_tensile(void **state)
{
    (void)state;
    Params p;
    params_defaults(&p);
    assert_true(p.weak_layer_compressive_strength == 750.0);
    assert_true(p.weak_layer_tension_compression_ratio == 0.8);
    const EnvelopePoint c = wl_point(&p, 0.0), t = wl_point(&p, 180.0);
    print_message("WL compressive strength %.2f Pa (target 750, %+.3f %%), tensile strength %.2f Pa (target 600, %+.3f %%)\n",
                  c.peak_pa, 100.0 * (c.peak_pa / 750.0 - 1.0), t.peak_pa, 100.0 * (t.peak_pa / 600.0 - 1.0));
    tu_assert_close(c.peak_pa, 750.0, WL_STRENGTH_TOL, 0.0);
    tu_assert_close(c.normal_pa, 750.0, WL_STRENGTH_TOL, 0.0); /* pure compression: all normal */
    tu_assert_close(t.peak_pa, 600.0, WL_STRENGTH_TOL, 0.0);
    tu_assert_close(t.normal_pa, -600.0, WL_STRENGTH_TOL, 0.0); /* pure tension: normal < 0 */
}

/* Weaker in shear than in compression, and the shear at failure falls away
 * as the normal stress approaches sigma_c (docs/MODEL.md section 12). */
static void test_wl_shear_envelope(void **state)
{
    (void)state;
    Params p;
    params_defaults(&p);
    const double sig_c = wl_point(&p, 0.0).peak_pa;
    const EnvelopePoint e15 = wl_point(&p, 15.0), e30 = wl_point(&p, 30.0), e60 = wl_point(&p, 60.0), e90 = wl_point(&p, 90.0);
    print_message("  shear at failure: 15 deg %.1f Pa (normal %.1f), 30 deg %.1f (%.1f), 60 deg %.1f (%.1f), 90 deg %.1f (%.1f); "
                  "sigma_c %.1f Pa\n", e15.shear_pa, e15.normal_pa, e30.shear_pa, e30.normal_pa, e60.shear_pa, e60.normal_pa,
                  e90.shear_pa, e90.normal_pa, sig_c);
    /* shear strength (90 degrees) between a fifth and a third of sigma_c (measured 0.27) */
    assert_true(e90.shear_pa > 0.2 * sig_c && e90.shear_pa < 1.0 / 3.0 * sig_c);
    assert_true(fabs(e90.normal_pa) < 0.01 * sig_c);
    /* near compression the forms fail with almost no shear, in the
     * shear-compression quadrant the shear stays below half of sigma_c */
    assert_true(fabs(e15.shear_pa) < 0.1 * sig_c && fabs(e30.shear_pa) < 0.1 * sig_c);
    assert_true(e60.shear_pa > 0.25 * sig_c && e60.shear_pa < 0.5 * sig_c);
    assert_true(e15.normal_pa > e30.normal_pa && e30.normal_pa > e60.normal_pa && e60.normal_pa > 0.0);
}

/* Doubling or halving weak_layer.compressive_strength scales the strengths
 * (docs/MODEL.md section 12: sigma_c within 3.5 %, sigma_t within 14 %, the
 * shear strength within 3.5 %; the softening bonds' longer travel makes the
 * layer's response not quite self-similar). */
static void test_wl_linearity(void **state)
{
    (void)state;
    Params p;
    params_defaults(&p);
    static const double angles[] = {0.0, 90.0, 180.0}, tol[] = {0.035, 0.035, 0.14};
    const EnvelopePoint ref[] = {wl_point(&p, 0.0), wl_point(&p, 90.0), wl_point(&p, 180.0)};
    for (int f = 0; f < 2; f++) {
        Params q = p;
        const double scale = f ? 2.0 : 0.5;
        q.weak_layer_compressive_strength = scale * p.weak_layer_compressive_strength;
        for (int k = 0; k < 3; k++) {
            const EnvelopePoint b = wl_point(&q, angles[k]);
            print_message("  angle %g: peak %.2f Pa at sigma_c^WL = %g, %.2f Pa at %g: ratio %.4f (scale %g)\n", angles[k],
                          ref[k].peak_pa, p.weak_layer_compressive_strength, b.peak_pa, q.weak_layer_compressive_strength,
                          b.peak_pa / ref[k].peak_pa, scale);
            tu_assert_close(b.peak_pa, scale * ref[k].peak_pa, tol[k], 0.0);
        }
    }
}

/* The layer's own numbers of calibration.json against the curve they come
 * from, computed here independently: the stiffness as the least-squares
 * slope of the points between 10 % and 50 % of the peak before it, the
 * fracture energy as the trapezoid area under the whole curve; and the
 * figures docs/MODEL.md gives for the default layer. */
static void check_curve_numbers(const EnvelopePoint *e, const Curve *c, double k_doc, double g_doc, double dpk_doc)
{
    double sx = 0, sy = 0, sxx = 0, sxy = 0, area = 0;
    int m = 0, past = 0;
    for (int i = 0; i < c->n; i++) {
        if (i > 0) area += 0.5 * (c->stress[i] + c->stress[i - 1]) * (c->strain[i] - c->strain[i - 1]);
        past |= c->strain[i] > e->disp_at_peak_m;
        if (past || c->stress[i] < 0.1 * e->peak_pa || c->stress[i] > 0.5 * e->peak_pa) continue;
        sx += c->strain[i];
        sy += c->stress[i];
        sxx += c->strain[i] * c->strain[i];
        sxy += c->strain[i] * c->stress[i];
        m++;
    }
    assert_true(m >= 3);
    const double slope = (m * sxy - sx * sy) / (m * sxx - sx * sx);
    print_message("  angle %g: stiffness %.5g Pa/m (hand %.5g), fracture energy %.5g J/m^2 (hand %.5g), peak at %.4g m, "
                  "test to %.4g m, complete %d\n", e->angle_deg, e->stiffness_pa_per_m, slope, e->fracture_energy_j_per_m2, area,
                  e->disp_at_peak_m, e->end_disp_m, e->complete);
    tu_assert_close(e->stiffness_pa_per_m, slope, 1e-9, 0.0);
    tu_assert_close(e->fracture_energy_j_per_m2, area, 1e-12, 1e-15);
    tu_assert_close(e->stiffness_pa_per_m, k_doc, 0.02, 0.0);
    tu_assert_close(e->fracture_energy_j_per_m2, g_doc, 0.03, 0.0);
    tu_assert_close(e->disp_at_peak_m, dpk_doc, 0.03, 0.0);
    assert_true(e->complete); /* the resistance fell below 5 % of the peak: the layer failed */
}

static void test_wl_layer_numbers(void **state)
{
    (void)state;
    Params p;
    params_defaults(&p);
    EnvelopePoint e;
    Curve c = {0};
    assert_int_equal(lab_wl_run(&p, 0.0, WL_TRIANGLES, 1, 1.0, &e, &c), 0);
    check_curve_numbers(&e, &c, 2.23e6, 1.07, 3.81e-4);
    curve_free(&c);
    assert_int_equal(lab_wl_run(&p, 90.0, WL_TRIANGLES, 1, 1.0, &e, &c), 0);
    check_curve_numbers(&e, &c, 7.02e5, 0.451, 2.93e-4);
    curve_free(&c);
    assert_int_equal(lab_wl_run(&p, 180.0, WL_TRIANGLES, 1, 1.0, &e, &c), 0);
    check_curve_numbers(&e, &c, 2.26e6, 3.84, 1.41e-3);
    curve_free(&c);
}

/* The plate speed (0.1 D_wl per second) is quasi-static: four times slower
 * moves the compressive strength by less than 1 % (src/lab/lab.c). */
static void test_wl_rate(void **state)
{
    (void)state;
    Params p;
    params_defaults(&p);
    EnvelopePoint fast, slow;
    assert_int_equal(lab_wl_run(&p, 0.0, WL_TRIANGLES, 0, 1.0, &fast, NULL), 0);
    assert_int_equal(lab_wl_run(&p, 0.0, WL_TRIANGLES, 0, 0.25, &slow, NULL), 0);
    print_message("  compressive strength %.3f Pa at the plate speed, %.3f Pa four times slower\n", fast.peak_pa, slow.peak_pa);
    tu_assert_close(slow.peak_pa, fast.peak_pa, 0.01, 0.0);
}

/* ---- stability under the slab's weight ------------------------------------- */

/* Default PST, no saw, elastic slab, 0.6 m column, slab load rho g D = load_pa.
 * Returns the weak-layer + interface bonds broken after settling and 1 s. */
static int wl_breaks_under(double load_pa)
{
    static Sim s;
    char err[ERRLEN] = "";
    memset(&s, 0, sizeof s);
    s.threads = 1;
    Params *p = &s.p;
    params_defaults(p);
    p->effects_saw = 0;
    p->slab_tensile_strength = INFINITY;
    p->geometry_column_length = 0.6;
    p->output_plots = 0;
    p->slab_density = load_pa / (G * p->slab_thickness);
    int status = params_check(p, err, sizeof err);
    if (status) print_error("params_check: %s\n", err);
    assert_int_equal(status, 0);
    TimestepReport tr;
    status = run_prepare(&s, &tr, err, sizeof err);
    if (status) print_error("run_prepare: %s\n", err);
    assert_int_equal(status, 0);
    assert_true(fabs(s.slab_thickness - p->slab_thickness) < 1e-12); /* 10 whole rows: D = 0.2 m */
    /* the load the weak layer carries, from the slab grains' masses */
    double m_slab = 0.0, m_wl = 0.0;
    for (int q = 0; q < s.g.n; q++) {
        if (s.g.layer[q] == LAYER_SLAB) m_slab += s.g.m[q];
        if (s.g.layer[q] == LAYER_WL) m_wl += s.g.m[q];
    }
    const double load = m_slab * G / (s.column_length * s.depth), load_wl = m_wl * G / (s.column_length * s.depth);
    const double t0 = now_s();
    run_settle(&s);
    const int after_settle = bonds_broken_weak_layer(&s.b);
    const long n = (long)ceil(1.0 / s.dt);
    for (long k = 0; k < n; k++) step_once(&s);
    const int broken = bonds_broken_weak_layer(&s.b);
    print_message("stability, rho g D = %.0f Pa (rho = %.2f kg/m^3, slab weight / area %.2f Pa, WL own weight %.2f Pa, column %.2f m, "
                  "%d grains, %d bonds): WL+interface bonds broken %d after settling, %d after t = %.3f s "
                  "(slab %d); dt %.3g s, %ld steps, %.2f s wall\n",
                  load_pa, p->slab_density, load, load_wl, s.column_length, s.g.n, s.b.n, after_settle, broken, s.t,
                  s.b.n_broken[BOND_SLAB], s.dt, n, now_s() - t0);
    tu_assert_close(load, load_pa, 1e-6, 0.0);
    assert_true(s.t >= 1.0 - 1e-9);
    assert_int_equal(s.b.n_broken[BOND_SLAB], 0); /* elastic slab */
    sim_free(&s);
    return broken;
}

/* In the PST the layer carries the slab up to its laboratory strength: it
 * holds rho g D = 710 Pa (plus 36 Pa of its own weight: 746 Pa, sigma_c
 * -0.5 %) and fails at 720 Pa (measured); asserted at 700 and 740 Pa, 3 %
 * either side of the measured capacity. */
static void test_wl_stable_under_700(void **state)
{
    (void)state;
    assert_int_equal(wl_breaks_under(700.0), 0);
}

static void test_wl_breaks_under_740(void **state)
{
    (void)state;
    assert_true(wl_breaks_under(740.0) > 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_calibrate_slab),
        cmocka_unit_test(test_slab_tensile_strength),
        cmocka_unit_test(test_slab_elastic),
        cmocka_unit_test(test_slab_fracture_energy),
        cmocka_unit_test(test_calibrate_root),
        cmocka_unit_test(test_calibrate_weak_layer_contract),
        cmocka_unit_test(test_wl_compressive_tensile),
        cmocka_unit_test(test_wl_shear_envelope),
        cmocka_unit_test(test_wl_linearity),
        cmocka_unit_test(test_wl_layer_numbers),
        cmocka_unit_test(test_wl_rate),
        cmocka_unit_test(test_wl_stable_under_700),
        cmocka_unit_test(test_wl_breaks_under_740),
    };
    g_dir = make_temp_dir("lab");
    if (!g_dir) return 1;
    const int failed = cmocka_run_group_tests(tests, tu_setup_one_thread, NULL);
    if (!failed) remove_tree(g_dir);
    else fprintf(stderr, "test_lab: outputs kept in %s\n", g_dir);
    return failed;
}
