/* test_bond.c -- unit tests of the parallel bond (src/bond/) and its failure modes.
 *
 * Verifies, against hand calculations written out below:
 *   - the bond-kind constants derived in src/scene/micro.c (kbar_n = E pi r - k_n,
 *     kbar_s = kbar_n / 2, k_m = kbar_n rb^2 / 3, A = 2 rb d, I = 2 d rb^3 / 3,
 *     sigma_t^b = sigma_t kbar_n / (k_n + kbar_n), sigma_s^b = sigma_t^b / 2);
 *   - the normal force of an intact bond, (kbar_n + k_n) (L - L0), in tension
 *     and compression (the contact spring acts with the bond while glued);
 *   - the incremental shear force (kbar_s + k_s) v_t dt and its torques
 *     a_i F_s, a_j F_s with a_i = L r_i / (r_i + r_j);
 *   - the bending moment M = k_m (omega_j - omega_i) dt, +M on i and -M on j;
 *   - failure: tension (sigma = fn/A + |M| rb/I >= sigma_t^b, fn > 0), shear
 *     (|fs|/A >= sigma_s^b) and bending (sigma >= sigma_t^b with fn <= 0), each
 *     at the first step where the hand-computed stress reaches the strength,
 *     with the break logged and the contact history handed to the contact
 *     list (zeroed for tension, friction-capped for shear);
 *   - unbreakable kinds never break, however loaded;
 *   - Newton's third law and the balance of angular momentum of a bonded pair
 *     for random states (sum of r x F + torques = 0);
 *   - a softening slab bond (slab.fracture_length): u_f from the crack
 *     efficiency of src/scene/micro.c by hand, brittle below l = 2 r; the
 *     pair's force law from the macroscopic peak sigma_t 2 r d at the stretch
 *     2 r sigma_t / E, and its work to break, F_p u_f delta_p / 2;
 *   - energy released by a break (src/integrate/energy.c's `broken`): the
 *     whole stored energy for a tension break, the stored energy less what
 *     the pair keeps as a contact for a shear break, and, broken by the step
 *     itself, the energy stored at the breaking stretch sigma_t A / k_tot,
 *     all against hand-computed energies.
 * Why: the bonds carry the slab and the weak layer; their stiffness sets the
 * wave speeds and their strengths decide where and when the PST fractures.
 *
 * Loading is prescribed kinematically: before each step_once the grains get
 * the chosen velocities and zero stored forces (tu_prescribe), so the step
 * evaluates the forces at x + dt v with exactly those velocities.
 */
#include "testutil.h"

#include "scene/micro.h"

#define R 0.01 /* slab grain radius of the defaults (m) */

static Sim s;

/* Grain i (radius R) at the origin and grain j (radius rj) at distance L0
 * along angle a (|a| < pi/2, so i = 0 and j = 1 after the commit), bonded
 * with the given kind; then j is moved by `move` along the line of centres
 * (positive: stretch).  Started with time step dt. */
static void make_bonded_pair(double rj, double a, int kind, double move, double dt)
{
    Builder bl;
    builder_init(&bl);
    const double rho = micro_slab_grain_density(&s.p), L0 = R + rj;
    builder_grain(&bl, 0.0, 0.0, R, rho, LAYER_SLAB, 0);
    builder_grain(&bl, L0 * cos(a), L0 * sin(a), rj, rho, kind == BOND_SLAB ? LAYER_SLAB : LAYER_WL, 0);
    builder_bond(&bl, 0, 1, kind);
    tu_sim_commit(&s, &bl, -0.05, 0.05, -0.05, 0.05);
    assert_int_equal(s.g.n, 2);
    assert_true(s.g.x[0] == 0.0 && s.g.y[0] == 0.0);
    assert_int_equal(s.b.n, 1);
    assert_int_equal(s.b.i[0], 0);
    assert_int_equal(s.b.j[0], 1);
    assert_int_equal(s.c.n, 0); /* a bonded pair is no potential contact */
    s.g.x[1] += move * cos(a);
    s.g.y[1] += move * sin(a);
    tu_sim_start(&s, dt);
}

/* Quiet baseline for bond tests: no gravity, damping or saw; fracture as given;
 * the slab's bonds elastic-brittle (PFC's parallel bond, slab.fracture_length =
 * 0; the softening slab bond has its own test below). */
static void bond_defaults(int fracture)
{
    tu_sim_defaults(&s);
    s.p.slab_fracture_length = 0.0;
    s.p.effects_slab_fracture = fracture;
    s.p.effects_wl_fracture = fracture;
}

/* Unit normal i -> j and length from positions. */
static double pair_dir(double xi, double yi, double xj, double yj, double *nx, double *ny)
{
    const double dx = xj - xi, dy = yj - yi, L = sqrt(dx * dx + dy * dy);
    *nx = dx / L;
    *ny = dy / L;
    return L;
}

/* ---- constants ------------------------------------------------------------ */

static void test_kind_constants(void **state)
{
    (void)state;
    bond_defaults(1);
    scene_set_materials(&s);
    const BondKindParams *k = &s.b.kp[BOND_SLAB];
    const double d = M_PI * R;                  /* depth 0.0314159 m */
    const double kbar = 7.8e6 * M_PI * R - 1e4; /* E pi r - k_n = 235044.2 N/m */
    tu_assert_close(s.depth, d, 1e-15, 0.0);
    tu_assert_close(k->kn, kbar, 1e-12, 0.0);
    tu_assert_close(k->kn, 235044.2270, 0.0, 1e-4);
    tu_assert_close(k->ks, kbar / 2.0, 1e-12, 0.0);
    tu_assert_close(k->rb, R, 1e-15, 0.0);
    tu_assert_close(k->area, 2.0 * R * d, 1e-12, 0.0);
    tu_assert_close(k->inertia, 2.0 * d * R * R * R / 3.0, 1e-12, 0.0);
    tu_assert_close(k->km, kbar * R * R / 3.0, 1e-12, 0.0); /* 7.83481 N m/rad */
    tu_assert_close(k->kcn, 1e4, 1e-15, 0.0);
    tu_assert_close(k->kcs, 5e3, 1e-15, 0.0);
    /* the bond's share kbar_n / k_tot of the chain force reaches sigma_t^b A
     * when the chain stress reaches sigma_t (micro.h) */
    tu_assert_close(k->sig_t, 1e4 * kbar / (kbar + 1e4), 1e-12, 0.0); /* 9591.91 Pa */
    tu_assert_close(k->sig_s, k->sig_t / 2.0, 1e-12, 0.0);
    /* Eq. 4 round trip */
    tu_assert_close(micro_youngs_modulus(1e4, kbar, R), 7.8e6, 1e-12, 0.0);
    const BondKindParams *w = &s.b.kp[BOND_WL];
    /* default 8e3 N/m: Table 2's 8e5 Pa/m times PFC2D's bond area 2 r_wl x 1 m = 0.01 m^2 */
    tu_assert_close(s.p.weak_layer_bond_stiffness, 8e5 * (2.0 * 0.5 * R * 1.0), 1e-12, 0.0);
    tu_assert_close(w->kn, 8e3, 1e-15, 0.0);
    tu_assert_close(w->rb, 0.5 * R, 1e-15, 0.0);
    tu_assert_close(w->km, 8e3 * 0.25 * R * R / 3.0, 1e-12, 0.0);
    /* WL strengths from the macroscopic ones and the calibrated constants:
     * sigma_t^b = c_t * (sigma_t^WL / sigma_c^WL) * sigma_c^WL, sigma_s^b = c_s * sigma_c^WL */
    const double sc = s.p.weak_layer_compressive_strength;
    tu_assert_close(w->sig_t, s.p.weak_layer_bond_tension_per_pa * s.p.weak_layer_tension_compression_ratio * sc, 1e-15, 0.0);
    tu_assert_close(w->sig_s, s.p.weak_layer_bond_shear_per_pa * sc, 1e-15, 0.0);
    /* the interface bonds (apex to slab) are WL bonds */
    assert_memory_equal(&s.b.kp[BOND_INTERFACE], w, sizeof *w);
}

/* ---- (a) normal force ----------------------------------------------------- */

static void check_normal_force(int fracture, double move)
{
    bond_defaults(fracture);
    const double a = 0.35;
    make_bonded_pair(R, a, BOND_SLAB, move, 1e-6);
    const BondKindParams *k = &s.b.kp[BOND_SLAB];
    assert_int_equal(s.b.n_stable, fracture ? 0 : 1);
    double nx, ny;
    const double L = pair_dir(s.g.x[0], s.g.y[0], s.g.x[1], s.g.y[1], &nx, &ny);
    const double stretch = L - 2.0 * R;
    tu_assert_close(stretch, move, 1e-9, 0.0); /* rounding of x_j: eps 2R/|move| */
    /* F = (kbar_n + k_n) (L - L0), tension > 0, pulls i towards j */
    const double F = (k->kn + k->kcn) * stretch;
    tu_assert_close(s.b.fn[0], k->kn * stretch, 1e-12, 0.0);
    tu_assert_close(s.b.px[0], F * nx, 1e-12, 0.0);
    tu_assert_close(s.b.py[0], F * ny, 1e-12, 0.0);
    tu_assert_close(s.g.fx[0], F * nx, 1e-12, 0.0);
    tu_assert_close(s.g.fy[0], F * ny, 1e-12, 0.0);
    tu_assert_close(s.g.fx[1], -F * nx, 1e-12, 0.0);
    tu_assert_close(s.g.fy[1], -F * ny, 1e-12, 0.0);
    assert_true(s.b.ti[0] == 0.0 && s.b.tj[0] == 0.0);
    tu_assert_close(bond_elastic_energy(&s), 0.5 * (k->kn + k->kcn) * stretch * stretch, 1e-12, 0.0);
    assert_int_equal(bonds_intact(&s.b), 1);
    sim_free(&s);
}

static void test_normal_force(void **state)
{
    (void)state;
    /* 1e-6 m: F = 245044 * 1e-6 = 0.245 N; sigma = 0.235 / 6.28e-4 = 374 Pa, far below 9592 Pa */
    check_normal_force(0, 1e-6);
    check_normal_force(1, 1e-6);
    check_normal_force(0, -2e-6); /* compression: pushes i away from j */
    check_normal_force(1, -2e-6);
}

/* ---- (b) shear ------------------------------------------------------------ */

static void test_shear_force(void **state)
{
    (void)state;
    bond_defaults(0);
    const double a = -0.5, v = 0.01, dt = 1e-6;
    make_bonded_pair(R, a, BOND_SLAB, 0.0, dt);
    const BondKindParams *k = &s.b.kp[BOND_SLAB];
    /* j moves along t = (-sin a, cos a) at v for one step, i at rest */
    const double vx = -v * sin(a), vy = v * cos(a);
    tu_prescribe(&s, 0, 0.0, 0.0, 0.0);
    tu_prescribe(&s, 1, vx, vy, 0.0);
    const double xj = s.g.x[1] + dt * vx, yj = s.g.y[1] + dt * vy; /* drift */
    double nx, ny;
    const double L = pair_dir(0.0, 0.0, xj, yj, &nx, &ny), tx = -ny, ty = nx;
    const double vt = vx * tx + vy * ty; /* = v cos(v dt / L): t tilts with the bond */
    const double fs = k->ks * vt * dt, cfs = k->kcs * vt * dt;
    const double fsh = (k->ks + k->kcs) * vt * dt; /* (kbar_s + k_s) v_t dt = 122522 * 1e-8 = 1.2e-3 N */
    const double stretch = L - 2.0 * R;            /* (v dt)^2 / (2 L) = 2.5e-15 m */
    const double F = (k->kn + k->kcn) * stretch;
    const double ai = L * R / (2.0 * R), aj = L - ai;
    step_once(&s);
    tu_assert_close(s.g.x[1], xj, 1e-15, 0.0);
    tu_assert_close(s.b.fs[0], fs, 1e-12, 0.0);
    tu_assert_close(s.b.cfs[0], cfs, 1e-12, 0.0);
    /* by hand: (kbar_s + k_s) v dt = (235044.227 / 2 + 5000) N/m x 0.01 m/s x 1e-6 s
     * = 1.2252211e-3 N; v_t = v cos(v dt / L) differs from v by 1e-13 */
    tu_assert_close(s.b.fs[0] + s.b.cfs[0], 1.225221135e-3, 1e-9, 0.0);
    tu_assert_close(s.b.px[0], F * nx + fsh * tx, 1e-12, 0.0);
    tu_assert_close(s.b.py[0], F * ny + fsh * ty, 1e-12, 0.0);
    tu_assert_close(s.b.ti[0], ai * fsh, 1e-12, 0.0);
    tu_assert_close(s.b.tj[0], aj * fsh, 1e-12, 0.0);
    tu_assert_close(s.b.mom[0], 0.0, 0.0, 0.0);
    tu_assert_close(s.g.tq[0], ai * fsh, 1e-12, 0.0);
    tu_assert_close(s.g.tq[1], aj * fsh, 1e-12, 0.0);
    /* the force on i drags it along with j */
    assert_true(s.g.fx[0] * tx + s.g.fy[0] * ty > 0.0);
    sim_free(&s);

    /* unequal radii (a WL grain of radius R/2 bonded to a slab grain), spins
     * only, frozen state: v_t = -omega_j a_j - omega_i a_i with a_i = L r_i / (r_i + r_j) */
    bond_defaults(0);
    make_bonded_pair(0.5 * R, 0.2, BOND_WL, 0.0, dt);
    const BondKindParams *w = &s.b.kp[BOND_WL];
    s.g.om[0] = 3.0;
    s.g.om[1] = -7.0;
    const double Lw = s.b.L0[0], ai_w = Lw * R / (1.5 * R), aj_w = Lw - ai_w;
    tu_assert_close(ai_w, R, 1e-12, 0.0); /* contact point on the rims: a_i = r_i when L = r_i + r_j */
    const double vt_w = -s.g.om[1] * aj_w - s.g.om[0] * ai_w;
    const double fsh_w = (w->ks + w->kcs) * vt_w * dt;
    const double mom_w = w->km * (s.g.om[1] - s.g.om[0]) * dt;
    bond_stage(0, 0, 0)(&s);
    tu_assert_close(s.b.ti[0], ai_w * fsh_w + mom_w, 1e-12, 0.0);
    tu_assert_close(s.b.tj[0], aj_w * fsh_w - mom_w, 1e-12, 0.0);
    tu_assert_close(s.b.mom[0], mom_w, 1e-12, 0.0);
    sim_free(&s);
}

/* ---- (c) bending ---------------------------------------------------------- */

static void test_bending_moment(void **state)
{
    (void)state;
    bond_defaults(0);
    const double w = 2.0, dt = 1e-6;
    make_bonded_pair(R, 0.9, BOND_SLAB, 0.0, dt);
    const BondKindParams *k = &s.b.kp[BOND_SLAB];
    tu_assert_close(k->km, k->kn * R * R / 3.0, 1e-12, 0.0);
    /* opposite spins of equal size: the contact points do not slide (v_t = 0),
     * the relative rotation grows by w dt per step */
    for (int n = 1; n <= 10; n++) {
        tu_prescribe(&s, 0, 0.0, 0.0, -0.5 * w);
        tu_prescribe(&s, 1, 0.0, 0.0, 0.5 * w);
        step_once(&s);
        const double M = k->km * n * w * dt; /* k_m dtheta = 7.83 * n * 2e-6 N m */
        tu_assert_close(s.b.mom[0], M, 1e-12, 0.0);
        /* f_shear is rounding only (a_i and a_j differ by an ulp at most) */
        tu_assert_close(s.b.ti[0], M, 1e-12, 0.0);
        tu_assert_close(s.b.tj[0], -M, 1e-12, 0.0);
        tu_assert_close(s.g.tq[0], M, 1e-12, 0.0);  /* restoring: slows i's negative spin */
        tu_assert_close(s.g.tq[1], -M, 1e-12, 0.0);
        tu_assert_close(s.b.px[0], 0.0, 0.0, 1e-15);
        tu_assert_close(s.b.py[0], 0.0, 0.0, 1e-15);
    }
    tu_assert_close(bond_elastic_energy(&s), 0.5 * s.b.mom[0] * s.b.mom[0] / k->km, 1e-9, 0.0);
    sim_free(&s);
}

/* ---- (d) failure ---------------------------------------------------------- */

/* Hand-computed rim stresses of the state the next step evaluates. */
typedef struct { double fn, mom, fs, sigma, tau; } HandStress;

/* Pull the pair apart along the bond at +-v, checking the hand stress every
 * step; returns the first step (1-based) whose hand stress reaches sigma_t^b
 * (where a breakable bond must break, and not before), or -1. */
static int pull_until_break(double v, double dt, int max_steps, int breakable, double *sigma_break)
{
    const BondKindParams *k = &s.b.kp[BOND_SLAB];
    double nx, ny;
    pair_dir(s.g.x[0], s.g.y[0], s.g.x[1], s.g.y[1], &nx, &ny);
    for (int n = 1; n <= max_steps; n++) {
        tu_prescribe(&s, 0, -v * nx, -v * ny, 0.0);
        tu_prescribe(&s, 1, v * nx, v * ny, 0.0);
        const double xi = s.g.x[0] + dt * (-v * nx), yi = s.g.y[0] + dt * (-v * ny);
        const double xj = s.g.x[1] + dt * (v * nx), yj = s.g.y[1] + dt * (v * ny);
        double mx, my;
        const double L = pair_dir(xi, yi, xj, yj, &mx, &my);
        const double fn = k->kn * (L - s.b.L0[0]);
        const double sigma = fn / k->area; /* M = 0 */
        step_once(&s);
        if (breakable && sigma >= k->sig_t) {
            assert_int_equal(s.b.intact[0], 0);
            *sigma_break = sigma;
            return n;
        }
        assert_int_equal(s.b.intact[0], 1);
        tu_assert_close(s.b.fn[0], fn, 1e-12, 0.0);
        *sigma_break = sigma;
    }
    return -1;
}

static void test_break_tension(void **state)
{
    (void)state;
    bond_defaults(1);
    const double dt = 1e-6, v = 0.05;
    make_bonded_pair(R, 0.25, BOND_SLAB, 0.0, dt);
    const BondKindParams *k = &s.b.kp[BOND_SLAB];
    /* breaking stretch sigma_t^b A / kbar_n = 9591.9 * 6.283e-4 / 235044 = 2.564e-5 m,
     * at 2 v dt = 1e-7 m per step: step 257 */
    double sigma = 0.0;
    const int n = pull_until_break(v, dt, 1000, 1, &sigma);
    print_message("    tension break at step %d, sigma = %.6g Pa >= sigma_t^b = %.6g Pa\n", n, sigma, k->sig_t);
    assert_int_equal(n, (int)ceil(k->sig_t * k->area / k->kn / (2.0 * v * dt) - 1e-9));
    assert_int_equal(s.b.mode[0], BREAK_TENSION);
    assert_int_equal(s.b.n_log, 1);
    assert_int_equal(s.b.log[0].mode, BREAK_TENSION);
    assert_int_equal(s.b.log[0].kind, BOND_SLAB);
    assert_int_equal(s.b.log[0].bond, 0);
    assert_int_equal(s.b.log[0].i, 0);
    assert_int_equal(s.b.log[0].j, 1);
    tu_assert_close(s.b.log[0].x, 0.5 * (s.g.x[0] + s.g.x[1]), 1e-12, 0.0);
    tu_assert_close(s.b.log[0].y, 0.5 * (s.g.y[0] + s.g.y[1]), 1e-12, 0.0);
    assert_int_equal(s.b.n_broken[BOND_SLAB], 1);
    assert_int_equal(s.b.n_broken[BOND_WL], 0);
    assert_true(s.b.cfs[0] == 0.0 && s.b.fn[0] == 0.0 && s.b.fs[0] == 0.0 && s.b.mom[0] == 0.0);
    assert_int_equal(bonds_intact(&s.b), 0);
    assert_int_equal(s.need_rebuild, 1);
    /* next step: the pair joins the contact list with zero history; it is
     * open (gap 2.8e-5 m < skin), so no force at all */
    const long rebuilds = s.n_rebuilds;
    tu_prescribe(&s, 0, 0.0, 0.0, 0.0);
    tu_prescribe(&s, 1, 0.0, 0.0, 0.0);
    step_once(&s);
    assert_true(s.n_rebuilds == rebuilds + 1);
    const int c = tu_contact_of(&s, 0, 1);
    assert_int_equal(c, 0);
    assert_true(s.c.ft[0] == 0.0);
    assert_true(s.g.fx[0] == 0.0 && s.g.fy[0] == 0.0 && s.g.tq[0] == 0.0);
    assert_true(s.b.px[0] == 0.0 && s.b.handover[0] == 0);
    sim_free(&s);
}

/* A softening bonded pair (made by the caller) pulled apart along its line
 * at v each side until it breaks: the stretch at the break, the largest
 * deviation of the pair's normal force from the law -- k_tot x stretch up
 * to the peak stretch sp, then falling linearly from fp = k_tot sp to zero
 * at uf sp -- relative to fp, and the steps taken. */
typedef struct { double stretch, worst; int steps; } PullResult;

static PullResult pull_softening_pair(double ktot, double sp, double uf, double v, double dt)
{
    const double fp = ktot * sp;
    double nx, ny;
    pair_dir(s.g.x[0], s.g.y[0], s.g.x[1], s.g.y[1], &nx, &ny);
    PullResult out = {0.0, 0.0, 0};
    for (; out.steps < 2000000 && s.b.intact[0]; out.steps++) {
        tu_prescribe(&s, 0, -v * nx, -v * ny, 0.0);
        tu_prescribe(&s, 1, v * nx, v * ny, 0.0);
        step_once(&s);
        if (!s.b.intact[0]) break;
        out.stretch = hypot(s.g.x[1] - s.g.x[0], s.g.y[1] - s.g.y[0]) - s.b.L0[0];
        const double u = out.stretch / sp, want = u <= 1.0 ? ktot * out.stretch : fp * (uf - u) / (uf - 1.0);
        const double f = s.b.px[0] * nx + s.b.py[0] * ny; /* the pair's force on i along the bond */
        out.worst = fmax(out.worst, fabs(f - want) / fp);
    }
    return out;
}

/* A softening weak-layer bond pulled apart (docs/MODEL.md section 3): the
 * pair's normal force -- bond spring plus the glued contact spring in
 * tension, both scaled by keep(u) -- follows (k_n + kbar_n) x stretch up to
 * the peak stretch s_p = sigma_t^b A / kbar_n, then falls linearly to zero
 * at u_f s_p, where the bond breaks; the energy accounting books the area
 * under that curve, F_p u_f s_p / 2, as dissipated (tension break: nothing
 * left to release). */
static void test_softening_bond(void **state)
{
    (void)state;
    bond_defaults(1);
    const double uf = 10.0, dt = 2e-7, v = 0.05;
    s.p.weak_layer_bond_softening = uf;
    make_bonded_pair(0.5 * R, 0.3, BOND_WL, 0.0, dt);
    tu_energy_start(&s);
    const BondKindParams *k = &s.b.kp[BOND_WL];
    const double ktot = k->kn + k->kcn, sp = k->sig_t * k->area / k->kn, fp = ktot * sp;
    const PullResult pr = pull_softening_pair(ktot, sp, uf, v, dt);
    const double e_hand = 0.5 * fp * uf * sp;
    const EnergyReport e = energy_report(&s);
    print_message("    softening bond (u_f = %g): peak %.5g N at %.4g m, broke at %.4g m (u_f s_p = %.4g m) after %d steps; "
                  "largest force deviation %.2e of the peak; dissipated %.6g J, area F_p u_f s_p / 2 = %.6g J\n",
                  uf, fp, sp, pr.stretch, uf * sp, pr.steps, pr.worst, e.dissipated, e_hand);
    assert_int_equal(s.b.intact[0], 0);
    assert_int_equal(s.b.mode[0], BREAK_TENSION);
    /* broken within one step of u_f s_p (each step stretches by 2 v dt) */
    tu_assert_close(pr.stretch, uf * sp, 0.0, 2.0 * v * dt);
    assert_true(pr.worst < 1e-6);
    /* the area under a curve sampled at 2 v dt: within one step's strip */
    tu_assert_close(e.dissipated, e_hand, 0.0, fp * 2.0 * v * dt);
    sim_free(&s);
}

/* The slab's softening (slab.fracture_length l, src/scene/micro.c), by hand
 * from the macroscopic numbers: u_f solves u (1 - 0.46 u^-0.24) = l / r (the
 * crack efficiency the virtual laboratory measured, docs/MODEL.md section
 * 12) when l >= 2 r, else 1; a slab pair peaks at the force sigma_t 2 r d
 * (d = pi r) after the stretch 2 r sigma_t / E, falls to zero at u_f times
 * that and takes the work F_p u_f s_p / 2 = u_f r sigma_t^2 / E x 2 r d to
 * break; the lattice's G_f is max(l, 2 r) sigma_t^2 / E. */
static void test_slab_softening_bond(void **state)
{
    (void)state;
    bond_defaults(1);
    const double l = 0.05, E = 7.8e6, st = 1e4, d = M_PI * R, dt = 2e-7, v = 0.05;
    s.p.slab_fracture_length = l;
    const double uf = micro_slab_bond_softening(&s.p);
    print_message("    slab u_f at l = %g m, r = %g m: %.6f; u_f (1 - 0.46 u_f^-0.24) = %.9f, l / r = %g\n", l, R, uf,
                  uf * (1.0 - 0.46 * pow(uf, -0.24)), l / R);
    tu_assert_close(uf * (1.0 - 0.46 * pow(uf, -0.24)), l / R, 1e-9, 0.0);
    tu_assert_close(micro_slab_fracture_energy(&s.p), l * st * st / E, 1e-12, 0.0);
    /* below l = 2 r: brittle, and the lattice's floor 2 r sigma_t^2 / E */
    Params q = s.p;
    q.slab_fracture_length = 1.99 * R;
    assert_true(micro_slab_bond_softening(&q) == 1.0);
    tu_assert_close(micro_slab_fracture_energy(&q), 2.0 * R * st * st / E, 1e-12, 0.0);
    q.slab_tensile_strength = INFINITY;
    assert_true(isinf(micro_slab_fracture_energy(&q)));
    make_bonded_pair(R, -0.2, BOND_SLAB, 0.0, dt);
    tu_energy_start(&s);
    const BondKindParams *k = &s.b.kp[BOND_SLAB];
    tu_assert_close(k->u_fail, uf, 1e-15, 0.0);
    const double fp = st * 2.0 * R * d, sp = 2.0 * R * st / E; /* 6.283 N, 2.564e-5 m */
    const PullResult pr = pull_softening_pair(E * d, sp, uf, v, dt);
    const double e_hand = 0.5 * fp * uf * sp, g_hand = uf * R * st * st / E;
    const EnergyReport e = energy_report(&s);
    print_message("    slab softening bond (u_f = %.4f): peak %.5g N at %.5g m, broke at %.5g m (u_f s_p = %.5g m) after %d steps; "
                  "largest force deviation %.2e of the peak; dissipated %.6g J, F_p u_f s_p / 2 = %.6g J = %.5g J/m^2 x 2 r d\n",
                  uf, fp, sp, pr.stretch, uf * sp, pr.steps, pr.worst, e.dissipated, e_hand, g_hand);
    assert_int_equal(s.b.intact[0], 0);
    assert_int_equal(s.b.mode[0], BREAK_TENSION);
    tu_assert_close(pr.stretch, uf * sp, 0.0, 2.0 * v * dt);
    assert_true(pr.worst < 1e-6);
    tu_assert_close(e.dissipated, e_hand, 0.0, fp * 2.0 * v * dt);
    tu_assert_close(e_hand, g_hand * 2.0 * R * d, 1e-12, 0.0);
    sim_free(&s);
}

/* The break is logged with the time of the state whose stress broke the
 * bond.  A step moves the grains from t to t + dt before the forces and the
 * failure check, so that time is t + dt (the saw's cut uses saw_tip(t + dt)
 * in the same stage list). */
static void test_break_time_stamp(void **state)
{
    (void)state;
    bond_defaults(1);
    const double dt = 1e-6;
    make_bonded_pair(R, 0.0, BOND_SLAB, 0.0, dt);
    double sigma;
    const int n = pull_until_break(0.05, dt, 1000, 1, &sigma);
    assert_true(n > 0);
    assert_int_equal(s.step, n);
    /* the break is stamped with the time of the state it happened in, n dt
     * (bond_break once stamped s->t, one step early; this test found it) */
    tu_assert_close(s.b.log[0].t, s.t, 1e-12, 0.0);
    tu_assert_close(s.b.t_break[0], s.t, 1e-12, 0.0);
    sim_free(&s);
}

static void test_break_shear(void **state)
{
    (void)state;
    bond_defaults(1);
    const double dt = 1e-5, w = 1.0, delta = 1e-5;
    make_bonded_pair(R, 0.6, BOND_SLAB, -delta, dt); /* compressed by 1e-5 m */
    const BondKindParams *k = &s.b.kp[BOND_SLAB];
    double nx, ny;
    const double L = pair_dir(s.g.x[0], s.g.y[0], s.g.x[1], s.g.y[1], &nx, &ny);
    const double overlap = 2.0 * R - L;
    const double fn = k->kn * (L - s.b.L0[0]); /* -2.35 N: sigma = -3741 Pa, no tension failure */
    assert_true(fn < 0.0 && fn / k->area < k->sig_t);
    /* equal spins -w: the grains turn as one, the contact points slide at
     * v_t = w (a_i + a_j) = w L, no relative rotation (M = 0), no motion of the centres */
    double fs = 0.0, cfs = 0.0;
    int broke = 0;
    for (int n = 1; n <= 1000 && !broke; n++) {
        tu_prescribe(&s, 0, 0.0, 0.0, -w);
        tu_prescribe(&s, 1, 0.0, 0.0, -w);
        const double ai = L * R / (2.0 * R), aj = L - ai, vt = w * aj + w * ai;
        fs += k->ks * vt * dt; /* 117522 * 1 * 0.01999 * 1e-5 = 0.0235 N per step */
        cfs += k->kcs * vt * dt;
        const double tau = fabs(fs) / k->area;
        step_once(&s);
        if (tau >= k->sig_s) {
            broke = n;
            print_message("    shear break at step %d, tau = %.6g Pa >= sigma_s^b = %.6g Pa\n", n, tau, k->sig_s);
            break;
        }
        assert_int_equal(s.b.intact[0], 1);
        tu_assert_close(s.b.fs[0], fs, 1e-12, 0.0);
        tu_assert_close(s.b.cfs[0], cfs, 1e-12, 0.0);
        tu_assert_close(s.b.fn[0], fn, 1e-12, 0.0);
    }
    /* sigma_s^b A / (kbar_s w L dt) = 4796.0 * 6.283e-4 / 0.02349 = 128.3: step 129 */
    assert_int_equal(broke, (int)ceil(k->sig_s * k->area / (k->ks * w * L * dt) - 1e-9));
    assert_int_equal(s.b.intact[0], 0);
    assert_int_equal(s.b.mode[0], BREAK_SHEAR);
    assert_int_equal(s.b.n_log, 1);
    assert_int_equal(s.b.log[0].mode, BREAK_SHEAR);
    /* the contact goes on with the bond's contact shear force, capped at
     * mu k_n overlap = 0.5 * 1e4 * 1e-5 = 0.05 N (it was 5000 * 129 * 2e-4 = 0.129 N) */
    const double cap = s.law.mu * s.law.kn * overlap;
    assert_true(cfs > cap);
    tu_assert_close(s.b.cfs[0], cap, 1e-12, 0.0);
    /* next step (still shearing): the pair is a contact, its tangential force
     * at the Coulomb limit mu F_n, F_n = k_n overlap (no damping) */
    tu_prescribe(&s, 0, 0.0, 0.0, -w);
    tu_prescribe(&s, 1, 0.0, 0.0, -w);
    step_once(&s);
    const int c = tu_contact_of(&s, 0, 1);
    assert_int_equal(c, 0);
    tu_assert_close(s.c.ft[c], cap, 1e-12, 0.0);
    const double Fn = s.law.kn * overlap;
    tu_assert_close(s.c.px[c], -Fn * nx + cap * -ny, 1e-12, 0.0);
    tu_assert_close(s.c.py[c], -Fn * ny + cap * nx, 1e-12, 0.0);
    tu_assert_close(s.c.ti[c], (R - 0.5 * overlap) * cap, 1e-12, 0.0);
    assert_true(s.b.px[0] == 0.0 && s.b.ti[0] == 0.0);
    sim_free(&s);
}

static void test_break_bending(void **state)
{
    (void)state;
    bond_defaults(1);
    const double dt = 1e-5, w = 50.0;
    make_bonded_pair(R, -0.3, BOND_SLAB, -1e-6, dt); /* slightly compressed: fn < 0 */
    const BondKindParams *k = &s.b.kp[BOND_SLAB];
    double nx, ny;
    const double L = pair_dir(s.g.x[0], s.g.y[0], s.g.x[1], s.g.y[1], &nx, &ny);
    const double fn = k->kn * (L - s.b.L0[0]); /* -0.235 N */
    assert_true(fn < 0.0);
    double M = 0.0;
    int broke = 0;
    for (int n = 1; n <= 1000; n++) {
        tu_prescribe(&s, 0, 0.0, 0.0, -0.5 * w);
        tu_prescribe(&s, 1, 0.0, 0.0, 0.5 * w);
        M += k->km * w * dt; /* 7.835 * 50 * 1e-5 = 3.9e-3 N m per step */
        const double sigma = fn / k->area + fabs(M) * k->rb / k->inertia;
        step_once(&s);
        if (sigma >= k->sig_t) {
            broke = n;
            print_message("    bending break at step %d, sigma = %.6g Pa >= sigma_t^b = %.6g Pa\n", n, sigma, k->sig_t);
            break;
        }
        assert_int_equal(s.b.intact[0], 1);
        tu_assert_close(s.b.mom[0], M, 1e-12, 0.0);
    }
    /* |M| rb / I = sigma_t^b - fn/A: M = (9592 + 374) * 2.094e-8 / 0.01 = 0.02087 N m: step 6 */
    assert_int_equal(broke, (int)ceil((k->sig_t - fn / k->area) * k->inertia / k->rb / (k->km * w * dt) - 1e-9));
    assert_int_equal(s.b.mode[0], BREAK_BENDING);
    assert_int_equal(s.b.log[0].mode, BREAK_BENDING);
    /* the contact goes on: no shear was carried, so its history is zero */
    assert_true(s.b.cfs[0] == 0.0 || fabs(s.b.cfs[0]) < 1e-15);
    tu_prescribe(&s, 0, 0.0, 0.0, 0.0);
    tu_prescribe(&s, 1, 0.0, 0.0, 0.0);
    step_once(&s);
    const int c = tu_contact_of(&s, 0, 1);
    assert_int_equal(c, 0);
    const double Fn = s.law.kn * (2.0 * R - L); /* compressed contact: 1e4 * 1e-6 = 0.01 N */
    tu_assert_close(s.c.px[c], -Fn * nx, 1e-9, 1e-15);
    tu_assert_close(s.c.py[c], -Fn * ny, 1e-9, 1e-15);
    sim_free(&s);
}

/* Stretch to 60 % of the tensile strength, then bend: the rim stress
 * fn/A + |M| rb/I reaches sigma_t^b with fn > 0, which is a TENSION failure. */
static void test_break_combined(void **state)
{
    (void)state;
    bond_defaults(1);
    const double dt = 1e-5, w = 50.0;
    scene_set_materials(&s); /* constants needed for the pre-stretch */
    const BondKindParams k0 = micro_slab_bond(&s.p);
    const double stretch = 0.6 * k0.sig_t * k0.area / k0.kn;
    make_bonded_pair(R, 0.1, BOND_SLAB, stretch, dt);
    const BondKindParams *k = &s.b.kp[BOND_SLAB];
    double nx, ny;
    const double L = pair_dir(s.g.x[0], s.g.y[0], s.g.x[1], s.g.y[1], &nx, &ny);
    const double fn = k->kn * (L - s.b.L0[0]);
    tu_assert_close(fn / k->area, 0.6 * k->sig_t, 1e-9, 0.0);
    double M = 0.0;
    int broke = 0;
    for (int n = 1; n <= 1000; n++) {
        tu_prescribe(&s, 0, 0.0, 0.0, 0.5 * w);
        tu_prescribe(&s, 1, 0.0, 0.0, -0.5 * w);
        M -= k->km * w * dt;
        const double sigma = fn / k->area + fabs(M) * k->rb / k->inertia;
        step_once(&s);
        if (sigma >= k->sig_t) { broke = n; break; }
        assert_int_equal(s.b.intact[0], 1);
        tu_assert_close(s.b.mom[0], M, 1e-12, 0.0);
    }
    /* |M| = 0.4 sigma_t^b I / rb = 8.03e-3 N m: step 3 (3.9e-3 per step) */
    assert_int_equal(broke, (int)ceil(0.4 * k->sig_t * k->inertia / k->rb / (k->km * w * dt) - 1e-9));
    assert_int_equal(s.b.mode[0], BREAK_TENSION);
    sim_free(&s);
}

/* ---- (e) unbreakable kinds ------------------------------------------------ */

static void check_unbreakable(void)
{
    const double dt = 1e-6, v = 0.05;
    make_bonded_pair(R, 0.25, BOND_SLAB, 0.0, dt);
    const BondKindParams *k = &s.b.kp[BOND_SLAB];
    Params d;
    params_defaults(&d);
    const BondKindParams ref = micro_slab_bond(&d); /* the default (finite) strengths */
    assert_int_equal(s.b.n_stable, 1);
    char stages[256];
    step_describe(&s, stages, sizeof stages);
    assert_null(strstr(stages, "breaks"));
    double sigma = 0.0;
    assert_int_equal(pull_until_break(v, dt, 2000, 0, &sigma), -1); /* 7 x the breaking stretch */
    assert_true(sigma > 5.0 * ref.sig_t);
    /* and sheared and bent well beyond the strengths */
    for (int n = 0; n < 200; n++) {
        tu_prescribe(&s, 0, 0.0, 0.0, -1000.0);
        tu_prescribe(&s, 1, 0.0, 0.0, 1000.0 - 2000.0 * (n % 2));
        step_once(&s);
    }
    assert_true(fabs(s.b.fs[0]) / k->area > ref.sig_s || fabs(s.b.mom[0]) * k->rb / k->inertia > ref.sig_t);
    assert_int_equal(s.b.intact[0], 1);
    assert_int_equal(s.b.n_log, 0);
    assert_int_equal(s.b.n_broken[BOND_SLAB], 0);
    sim_free(&s);
}

static void test_unbreakable(void **state)
{
    (void)state;
    bond_defaults(0); /* effects.slab_fracture = off */
    check_unbreakable();
    bond_defaults(1);
    s.p.slab_tensile_strength = INFINITY; /* purely elastic slab */
    check_unbreakable();
}

/* ---- (f) Newton's third law and angular momentum -------------------------- */

static void check_balance_random(double rj, int kind, double x_off, uint64_t seed)
{
    bond_defaults(0);
    s.p.effects_damping = 1; /* the dashpot too */
    make_bonded_pair(rj, 0.0, kind, 0.0, 1e-6);
    uint64_t rng = seed;
    const int i = s.b.i[0], j = s.b.j[0];
    double worst = 0.0;
    for (int trial = 0; trial < 2000; trial++) {
        const double ang = 2.0 * M_PI * tu_uniform(&rng);
        const double L = s.b.L0[0] * (1.0 + 2e-3 * (tu_uniform(&rng) - 0.5));
        s.g.x[i] = x_off + 0.1 * (tu_uniform(&rng) - 0.5);
        s.g.y[i] = -x_off + 0.1 * (tu_uniform(&rng) - 0.5);
        s.g.x[j] = s.g.x[i] + L * cos(ang);
        s.g.y[j] = s.g.y[i] + L * sin(ang);
        for (int q = 0; q < 2; q++) {
            s.g.vx[q] = 0.2 * (tu_uniform(&rng) - 0.5);
            s.g.vy[q] = 0.2 * (tu_uniform(&rng) - 0.5);
            s.g.om[q] = 20.0 * (tu_uniform(&rng) - 0.5);
        }
        s.b.fs[0] = 2.0 * (tu_uniform(&rng) - 0.5);
        s.b.cfs[0] = 0.2 * (tu_uniform(&rng) - 0.5);
        s.b.mom[0] = 0.02 * (tu_uniform(&rng) - 0.5);
        bond_stage(0, 1, 0)(&s);
        gather_forces_bonds_only(&s);
        /* third law: F_j = -F_i exactly (one pair result, gathered with both signs) */
        assert_true(s.g.fx[j] == -s.g.fx[i] && s.g.fy[j] == -s.g.fy[i]);
        /* angular momentum about the origin: sum x_q x F_q + tau_q = 0, because
         * a_i + a_j = L puts the shear force's lever arms on one point */
        const double terms[4] = {s.g.x[i] * s.g.fy[i] - s.g.y[i] * s.g.fx[i],
                                 s.g.x[j] * s.g.fy[j] - s.g.y[j] * s.g.fx[j], s.g.tq[i], s.g.tq[j]};
        double sum = 0.0, mag = 0.0;
        for (int t = 0; t < 4; t++) { sum += terms[t]; mag += fabs(terms[t]); }
        assert_true(mag > 0.0);
        if (fabs(sum) / mag > worst) worst = fabs(sum) / mag;
        tu_assert_close(sum / mag, 0.0, 0.0, 1e-12);
    }
    print_message("    kind %d, r_j/r_i = %.2g, offset %g m: worst |sum r x F + tau| / sum |terms| = %.2g\n",
                  kind, rj / R, x_off, worst);
    sim_free(&s);
}

static void test_momentum_balance(void **state)
{
    (void)state;
    check_balance_random(R, BOND_SLAB, 0.0, 1);
    check_balance_random(0.5 * R, BOND_WL, 0.0, 2);
    check_balance_random(0.5 * R, BOND_WL, 1.0, 3); /* 1 m from the origin: larger r x F terms */
}

/* ---- (g) energy released by a break --------------------------------------- */

/* Hand values of the default slab bond (E = 7.8 MPa, r = 0.01 m, d = pi r):
 * k_tot = E pi r = 245044.227 N/m = kbar_n + k_n; kbar_s = 117522.1135 N/m;
 * k_m = kbar_n r^2 / 3 = 7.834807567 N m/rad; A = 2 r d = 6.283185307e-4 m^2. */
#define KTOT_HAND 245044.2270
#define KBAR_S_HAND 117522.1135
#define KM_HAND 7.834807567
#define AREA_HAND 6.283185307e-4

/* A tension break releases all the pair's energy: stretched by u = 1e-5 m
 * (sigma = kbar_n u / A = 3741 Pa < sigma_t^b), it stores k_tot u^2 / 2 =
 * 1.225221135e-5 J; the pair is not in contact (gap u), so nothing is kept. */
static void test_break_energy_tension(void **state)
{
    (void)state;
    bond_defaults(1);
    make_bonded_pair(R, 0.4, BOND_SLAB, 1e-5, 1e-6);
    tu_energy_start(&s);
    tu_assert_close(s.energy.e0, 1.225221135e-5, 1e-8, 0.0);
    bond_break(&s, 0, BREAK_TENSION);
    const EnergyReport r = energy_report(&s);
    tu_assert_close(r.broken, 1.225221135e-5, 1e-8, 0.0);
    assert_true(r.elastic == 0.0 && r.kinetic == 0.0);
    tu_assert_close(r.kinetic + r.elastic - s.energy.e0 + r.dissipated, 0.0, 0.0, 1e-20);
    sim_free(&s);
}

/* A shear break keeps the contact: compressed by delta = 1e-5 m with shear
 * histories fs = 0.1 N (bond), cfs = 0.08 N (its contact spring) and a moment
 * M = 1e-3 N m, the pair stores
 *   k_tot delta^2/2 + fs^2/(2 kbar_s) + cfs^2/(2 k_s) + M^2/(2 k_m)
 *   = 1.225221135e-5 + 4.254517e-8 + 6.4e-7 + 6.381778e-8 J = 1.299858e-5 J;
 * the contact keeps k_n delta^2/2 = 5e-7 J and its shear force capped at
 * mu k_n delta = 0.05 N, 0.05^2/(2 k_s) = 2.5e-7 J: the break releases
 * 1.224858e-5 J.  A step later the pair is a contact holding those 7.5e-7 J
 * and the balance closes. */
static void test_break_energy_shear(void **state)
{
    (void)state;
    bond_defaults(1);
    make_bonded_pair(R, -0.2, BOND_SLAB, -1e-5, 1e-6);
    s.b.fs[0] = 0.1;
    s.b.cfs[0] = 0.08;
    s.b.mom[0] = 1e-3;
    tu_energy_start(&s); /* priming at dt = 0 keeps the histories */
    const double stored = 0.5 * KTOT_HAND * 1e-10 + 0.5 * 0.01 / KBAR_S_HAND + 0.5 * 0.0064 / 5e3 + 0.5 * 1e-6 / KM_HAND;
    const double kept = 0.5 * 1e4 * 1e-10 + 0.5 * 0.0025 / 5e3;
    tu_assert_close(s.energy.e0, stored, 1e-8, 0.0);
    bond_break(&s, 0, BREAK_SHEAR);
    EnergyReport r = energy_report(&s);
    print_message("    shear break: stored %.10g J, released %.10g J (hand %.10g J)\n", s.energy.e0, r.broken, stored - kept);
    tu_assert_close(r.broken, stored - kept, 1e-8, 0.0);
    tu_prescribe(&s, 0, 0.0, 0.0, 0.0);
    tu_prescribe(&s, 1, 0.0, 0.0, 0.0);
    step_once(&s);
    assert_int_equal(tu_contact_of(&s, 0, 1), 0);
    r = energy_report(&s);
    tu_assert_close(r.elastic, kept, 1e-8, 0.0);
    /* the step's second half kick adds (dt F)^2 / 8m ~ 1e-12 J of kinetic energy */
    tu_assert_close(r.kinetic + r.elastic - s.energy.e0 + r.dissipated, 0.0, 0.0, 1e-11);
    sim_free(&s);
}

/* Broken by the step itself: pre-stretched by 2e-5 m and pulled apart at
 * 0.2 m/s each, the free pair (no damping; it would reach 3.78e-5 m) passes
 * the breaking stretch u_b = sigma_t A / k_tot = 1e4 x 6.2832e-4 / 245044.2
 * = 2.56410e-5 m (chain force F_b = sigma_t A = 6.2832 N) and breaks in the
 * first step that reaches it, within one step's stretch 2 v dt = 4e-8 m of
 * u_b: the energy released lies in [k_tot u_b^2 / 2, k_tot (u_b + 2 v dt)^2 / 2]
 * = [8.05537e-5, 8.08052e-5] J.  The balance holds at the breaking step to
 * the Verlet error (w dt)^2 E_0 (w = sqrt(k_tot / m_eff) = 12490 rad/s), but
 * the next step's first half kick still applies the bond's last force, which
 * no energy pays for: F_b v dt per grain, 2 F_b v dt (2.5e-7 J) in all
 * (first order in dt, as at a contact's lift-off, docs/MODEL.md section 14). */
static void test_break_energy_dynamic(void **state)
{
    (void)state;
    bond_defaults(1);
    const double dt = 1e-7, v = 0.2, ub = 1e4 * AREA_HAND / KTOT_HAND;
    make_bonded_pair(R, 0.0, BOND_SLAB, 2e-5, dt);
    s.g.vx[0] = -v;
    s.g.vx[1] = v;
    tu_energy_start(&s);
    int n = 0;
    while (s.b.intact[0] && n < 100000) { step_once(&s); n++; }
    assert_int_equal(s.b.intact[0], 0);
    assert_int_equal(s.b.mode[0], BREAK_TENSION);
    EnergyReport r = energy_report(&s);
    const double lo = 0.5 * KTOT_HAND * ub * ub, hi = 0.5 * KTOT_HAND * (ub + 2.0 * v * dt) * (ub + 2.0 * v * dt);
    const double at_break = r.kinetic + r.elastic - s.energy.e0 + r.dissipated, w = sqrt(KTOT_HAND / (0.5 * M_PI * 1e-3));
    assert_true(r.broken >= lo && r.broken <= hi);
    tu_assert_close(at_break, 0.0, 0.0, w * dt * w * dt * s.energy.e0);
    step_once(&s);
    r = energy_report(&s);
    const double after = r.kinetic + r.elastic - s.energy.e0 + r.dissipated;
    print_message("    broke at step %d: released %.8g J in [%.8g, %.8g] J; imbalance %.3g J, a step later %.3g J\n", n,
                  r.broken, lo, hi, at_break, after);
    tu_assert_close(after, 0.0, 0.0, 2.0 * 1e4 * AREA_HAND * v * dt);
    sim_free(&s);
}

/* Frees the scene even when an assertion ended the test early (sim_free of a
 * freed or empty Sim is a no-op). */
static int teardown(void **state)
{
    (void)state;
    sim_free(&s);
    return 0;
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_teardown(test_kind_constants, teardown),
        cmocka_unit_test_teardown(test_normal_force, teardown),
        cmocka_unit_test_teardown(test_shear_force, teardown),
        cmocka_unit_test_teardown(test_bending_moment, teardown),
        cmocka_unit_test_teardown(test_break_tension, teardown),
        cmocka_unit_test_teardown(test_softening_bond, teardown),
        cmocka_unit_test_teardown(test_slab_softening_bond, teardown),
        cmocka_unit_test_teardown(test_break_time_stamp, teardown),
        cmocka_unit_test_teardown(test_break_shear, teardown),
        cmocka_unit_test_teardown(test_break_bending, teardown),
        cmocka_unit_test_teardown(test_break_combined, teardown),
        cmocka_unit_test_teardown(test_unbreakable, teardown),
        cmocka_unit_test_teardown(test_momentum_balance, teardown),
        cmocka_unit_test_teardown(test_break_energy_tension, teardown),
        cmocka_unit_test_teardown(test_break_energy_shear, teardown),
        cmocka_unit_test_teardown(test_break_energy_dynamic, teardown),
    };
    return cmocka_run_group_tests_name("bond", tests, NULL, NULL);
}
