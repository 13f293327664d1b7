/* test_conservation.c -- conservation laws of the assembled time step (src/engine/step.c).
 *
 * Verifies on a free 6 x 6 square-packed cluster of slab grains (every grain
 * bonded to its 4 neighbours, no damping, no fracture, contacts on), given
 * seeded random velocities and spins, over 1e4 velocity-Verlet steps:
 *   - energy: kinetic_energy + bond_elastic_energy + contact_elastic_energy
 *     (+ gravity_potential with gravity) has no secular drift;
 *   - linear momentum sum m v is conserved (with gravity: P0 + M g t);
 *   - angular momentum about the origin, sum m (x v_y - y v_x) + I omega, is
 *     conserved (with gravity: changed by exactly the torque of gravity);
 *   - with loose grains striking the cluster (frictionless contacts) the
 *     energy is still conserved;
 *   - at 0.9 dt_crit, with weak-layer bonds to grains of radius r/2 (the
 *     stiffest rows of the Gershgorin bound, translation and rotation), the
 *     run stays bounded and conserves energy: the bound is really stable.
 * Why: these are the properties an explicit DEM code can silently lose (a
 * force/torque pair that is not equal and opposite, a lever arm that does
 * not sum to the centre distance, a half kick in the wrong place, an energy
 * function that is not the potential of the force); and the time-step bound
 * is the engine's only protection against a run blowing up.
 *
 * How energy is measured.  The energy at full steps of velocity Verlet
 * fluctuates by O((omega dt)^2) -- several per cent for the highest modes at
 * dt = 0.5 dt_crit -- without drifting; the scheme conserves instead a
 * nearby "shadow" energy.  For a linear system it is exactly
 *     E~ = sum 1/2 m v_{n-1/2}.v_{n+1/2} + 1/2 I omega_{n-1/2} omega_{n+1/2} + U(x_n)
 *        = E - sum (dt/2)^2 (|F|^2 / 2m + tau^2 / 2I),
 * computed here from the stored forces.  The tests assert
 *   (1) the drift of E: mean over the last 1000 steps minus mean over the
 *       first 1000, relative to the initial internal energy;
 *   (2) the largest deviation of E~ over the whole run, relative to the same;
 *   (3) that E stays within its expected fluctuation (bounded).
 * The bonded cluster is only weakly nonlinear (rotation of the bond frames),
 * so E~ is conserved to ~1e-5 at these amplitudes.
 */
#include "testutil.h"

#include "core/grains.h"
#include "scene/micro.h"

#ifdef _OPENMP
#include <omp.h>
#endif

#define R 0.01     /* slab grain radius of the defaults (m) */
#define X0 0.05    /* lower left corner of the cluster (m) */
#define Y0 0.05
#define NSIDE 6
#define NSTEPS 10000
#define WINDOW 1000

static Sim s;

/* The cluster: NSIDE x NSIDE slab grains, 4-neighbour slab bonds.  With wl,
 * a chain of 11 grains of radius R/2 under the bottom row (touching it),
 * chain-bonded and every other one bonded to the slab grain above, all with
 * the weak-layer kind.  n_loose unbonded slab grains wait left of the cluster
 * (rows 0, 2, 4).  Random velocities of amplitude v (m/s) and spins v/r. */
static void make_cluster(int wl, int n_loose, double v, uint64_t seed)
{
    s.p.effects_slab_fracture = 0;
    s.p.effects_wl_fracture = 0;
    Builder bl;
    builder_init(&bl);
    const double rho = micro_slab_grain_density(&s.p);
    int id[NSIDE][NSIDE];
    for (int iy = 0; iy < NSIDE; iy++)
        for (int ix = 0; ix < NSIDE; ix++)
            id[iy][ix] = builder_grain(&bl, X0 + R + 2.0 * R * ix, Y0 + R + 2.0 * R * iy, R, rho, LAYER_SLAB, 0);
    for (int iy = 0; iy < NSIDE; iy++)
        for (int ix = 0; ix < NSIDE; ix++) {
            if (ix + 1 < NSIDE) builder_bond(&bl, id[iy][ix], id[iy][ix + 1], BOND_SLAB);
            if (iy + 1 < NSIDE) builder_bond(&bl, id[iy][ix], id[iy + 1][ix], BOND_SLAB);
        }
    if (wl) {
        int prev = -1;
        for (int k = 0; k < 2 * NSIDE - 1; k++) {
            const int q = builder_grain(&bl, X0 + R + R * k, Y0 - 0.5 * R, 0.5 * R, s.p.weak_layer_grain_density,
                                        LAYER_WL, 0);
            if (prev >= 0) builder_bond(&bl, prev, q, BOND_WL);
            if (k % 2 == 0) builder_bond(&bl, q, id[0][k / 2], BOND_WL);
            prev = q;
        }
    }
    for (int k = 0; k < n_loose; k++)
        builder_grain(&bl, X0 - R - 1e-3 * (k + 1), Y0 + R + 4.0 * R * k, R, rho, LAYER_SLAB, 0);
    tu_sim_commit(&s, &bl, 0.0, 0.3, -0.1, 0.3);
    uint64_t rng = seed;
    for (int q = 0; q < s.g.n_mobile; q++) {
        if (s.g.x[q] < X0) { /* a loose grain: heads for the cluster */
            s.g.vx[q] = 0.05;
            s.g.vy[q] = 0.01 * (2.0 * tu_uniform(&rng) - 1.0);
            continue;
        }
        s.g.vx[q] = v * (2.0 * tu_uniform(&rng) - 1.0);
        s.g.vy[q] = v * (2.0 * tu_uniform(&rng) - 1.0);
        s.g.om[q] = v / s.g.r[q] * (2.0 * tu_uniform(&rng) - 1.0);
    }
}

static double total_energy(void)
{
    return kinetic_energy(&s) + bond_elastic_energy(&s) + contact_elastic_energy(&s) + gravity_potential(&s);
}

/* E - sum (dt/2)^2 (|F|^2/2m + tau^2/2I): the leapfrog's shadow energy (see top). */
static double shadow_energy(void)
{
    const Grains *g = &s.g;
    const double h2 = 0.25 * s.dt * s.dt;
    double c = 0.0;
    for (int q = 0; q < g->n_mobile; q++)
        c += 0.5 * h2 * ((g->fx[q] * g->fx[q] + g->fy[q] * g->fy[q]) * g->inv_m[q] + g->tq[q] * g->tq[q] * g->inv_moi[q]);
    return total_energy() - c;
}

typedef struct { double px, py, L, L_scale, mass, mx, my; } Moments;

/* Momentum, angular momentum about the origin, sum of |terms| of the latter,
 * total mass and first moment of mass. */
static Moments moments(void)
{
    const Grains *g = &s.g;
    Moments m = {0};
    for (int q = 0; q < g->n_mobile; q++) {
        const double lq = g->m[q] * (g->x[q] * g->vy[q] - g->y[q] * g->vx[q]), sq = g->moi[q] * g->om[q];
        m.px += g->m[q] * g->vx[q];
        m.py += g->m[q] * g->vy[q];
        m.L += lq + sq;
        m.L_scale += fabs(lq) + fabs(sq);
        m.mass += g->m[q];
        m.mx += g->m[q] * g->x[q];
        m.my += g->m[q] * g->y[q];
    }
    return m;
}

typedef struct {
    double e_int0;      /* initial internal energy: kinetic + elastic (J) */
    double drift;       /* window drift of E / e_int0 */
    double dev_plain;   /* max |E - E0| / e_int0 */
    double dev_shadow;  /* max |E~ - E~0| / e_int0 */
    double dp, dL;      /* max momentum errors, relative to |P0| and |L0| */
    double max_contact; /* largest contact elastic energy seen (J) */
} RunReport;

/* Step NSTEPS times, measuring everything.  With gravity, momentum and
 * angular momentum are compared with P0 + M g t and L0 + the impulse of the
 * gravity torque, summed as the two half kicks apply it:
 * dL = (dt/2) (tau_g(x_n) + tau_g(x_{n+1})), tau_g = g_y sum m x - g_x sum m y. */
static RunReport run(void)
{
    RunReport rep = {0};
    const double e0 = total_energy(), es0 = shadow_energy();
    rep.e_int0 = e0 - gravity_potential(&s);
    const Moments m0 = moments();
    double px_ref = m0.px, py_ref = m0.py, L_ref = m0.L;
    double tau_prev = s.gy * m0.mx - s.gx * m0.my;
    double sum_first = 0.0, sum_last = 0.0, p0 = hypot(m0.px, m0.py);
    for (int n = 1; n <= NSTEPS; n++) {
        step_once(&s);
        const double e = total_energy(), es = shadow_energy();
        if (n <= WINDOW) sum_first += e;
        if (n > NSTEPS - WINDOW) sum_last += e;
        rep.dev_plain = fmax(rep.dev_plain, fabs(e - e0) / rep.e_int0);
        rep.dev_shadow = fmax(rep.dev_shadow, fabs(es - es0) / rep.e_int0);
        rep.max_contact = fmax(rep.max_contact, contact_elastic_energy(&s));
        const Moments m = moments();
        px_ref += s.dt * m0.mass * s.gx;
        py_ref += s.dt * m0.mass * s.gy;
        const double tau = s.gy * m.mx - s.gx * m.my;
        L_ref += 0.5 * s.dt * (tau_prev + tau);
        tau_prev = tau;
        const double p_scale = fmax(p0, hypot(px_ref, py_ref));
        rep.dp = fmax(rep.dp, hypot(m.px - px_ref, m.py - py_ref) / p_scale);
        rep.dL = fmax(rep.dL, fabs(m.L - L_ref) / fmax(fabs(m0.L), fabs(L_ref)));
    }
    rep.drift = (sum_last - sum_first) / WINDOW / rep.e_int0;
    return rep;
}

static void print_report(const char *what, const RunReport *r)
{
    print_message("    %s: dt = %.4g s (dt_crit %.4g s), %d steps, internal energy %.4g J\n"
                  "      energy drift %.3g, shadow-energy max deviation %.3g, full-step energy max "
                  "fluctuation %.3g\n      momentum error %.3g, angular momentum error %.3g (relative), "
                  "max contact energy %.3g J\n",
                  what, s.dt, s.dt_crit, NSTEPS, r->e_int0, r->drift, r->dev_shadow, r->dev_plain, r->dp, r->dL,
                  r->max_contact);
}

/* Momentum: every pair force is applied to its two grains with opposite
 * signs from one stored value, so sum m v changes only by the rounding of
 * m (v + dt F/m): ~eps per step, 1e-14 relative after 1e4 steps; 1e-12.
 * Angular momentum: the pair torques cancel sum r x F only up to the rounding
 * of products of positions (~0.1 m) and forces, eps |x| |F| dt per pair and
 * step, which the cluster's small |L0| (random spins largely cancel) turns
 * into a larger relative error; 1e-9 leaves room for that (measured ~1e-13). */
static void assert_momenta(const RunReport *r)
{
    tu_assert_close(r->dp, 0.0, 0.0, 1e-12);
    tu_assert_close(r->dL, 0.0, 0.0, 1e-9);
}

/* (a) free cluster, contacts on (the square packing forms none: diagonal
 * neighbours are 2.83 r apart, beyond r_i + r_j + skin). */
static void test_free_cluster(void **state)
{
    (void)state;
    tu_sim_defaults(&s); /* gravity, damping and saw off */
    assert_int_equal(s.p.effects_contacts, 1);
    make_cluster(0, 0, 0.01, 7);
    tu_sim_start(&s, 0.0); /* dt = 0.5 dt_crit */
    assert_true(s.dt == 0.5 * s.dt_crit);
    const RunReport r = run();
    print_report("free cluster", &r);
    tu_assert_close(r.drift, 0.0, 0.0, 1e-4);
    tu_assert_close(r.dev_shadow, 0.0, 0.0, 1e-4);
    /* bounded: the top modes have omega dt < 1, fluctuation <~ (omega dt)^2/4 of their share */
    assert_true(r.dev_plain < 0.1);
    assert_momenta(&r);
    sim_free(&s);
}

/* (a') loose grains strike the cluster: frictionless, undamped contacts are
 * elastic, so the energy is conserved through the impacts.  (With friction a
 * contact that opens drops its tangential spring energy; with damping the
 * dashpot dissipates: neither conserves energy by design.)  The shadow
 * energy is exact only for linear forces; a contact switching on or off is
 * a kink in the force, so its tolerance is looser (1e-3). */
static void test_cluster_impacts(void **state)
{
    (void)state;
    tu_sim_defaults(&s);
    s.p.effects_friction = 0;
    make_cluster(0, 3, 0.01, 8);
    tu_sim_start(&s, 0.0);
    const RunReport r = run();
    print_report("cluster with impacts", &r);
    assert_true(r.max_contact > 0.0); /* the impacts happened */
    tu_assert_close(r.drift, 0.0, 0.0, 1e-4);
    tu_assert_close(r.dev_shadow, 0.0, 0.0, 1e-3);
    assert_true(r.dev_plain < 0.1);
    assert_momenta(&r);
    sim_free(&s);
}

/* (b) the same cluster falling under gravity on a 30 degree slope (g has both
 * components): kinetic + elastic + gravity_potential.  Errors are still
 * taken relative to the internal energy (1e-5 of the total here, which the
 * fall dominates), the stricter measure. */
static void test_falling_cluster(void **state)
{
    (void)state;
    tu_sim_defaults(&s);
    s.p.effects_gravity = 1;
    s.p.geometry_slope_deg = 30.0;
    make_cluster(0, 0, 0.01, 9);
    tu_sim_start(&s, 0.0);
    tu_assert_close(s.gx, -G_ACCEL * 0.5, 1e-12, 0.0);
    tu_assert_close(s.gy, -G_ACCEL * sqrt(3.0) / 2.0, 1e-12, 0.0);
    const RunReport r = run();
    print_report("falling cluster", &r);
    tu_assert_close(r.drift, 0.0, 0.0, 1e-4);
    tu_assert_close(r.dev_shadow, 0.0, 0.0, 1e-4);
    assert_true(r.dev_plain < 0.1);
    assert_momenta(&r);
    /* it did fall: v_cm ~ g t (0.27 s: 2.3 m/s normal to the slope) */
    const Moments m = moments();
    assert_true(m.py / m.mass < 0.5 * s.gy * s.t && m.px / m.mass < 0.5 * s.gx * s.t);
    sim_free(&s);
}

/* (c) dt = 0.9 dt_crit with a stiff weak-layer chain: its bonds (kbar_n = 8e5 N/m,
 * the N/m reading of Table 2, 100x the default; set here because it makes the bound bind)
 * on grains of a quarter the mass) set the bound.  Stable: the energy stays
 * bounded and does not drift (1e-3). */
static void test_bound_is_stable(void **state)
{
    (void)state;
    tu_sim_defaults(&s);
    make_cluster(0, 0, 0.01, 10);
    const TimestepReport slab_only = timestep_bound(&s);
    sim_free(&s);
    tu_sim_defaults(&s);
    s.p.weak_layer_bond_stiffness = 8e5;
    make_cluster(1, 0, 0.01, 10);
    const TimestepReport tr = timestep_bound(&s);
    assert_true(tr.dt_crit < 0.5 * slab_only.dt_crit); /* the WL bonds do bind */
    tu_sim_start(&s, 0.9 * tr.dt_crit);
    print_message("    bound: slab only %.4g s; with WL chain %.4g s (translation %.4g s, rotation %.4g s)\n",
                  slab_only.dt_crit, tr.dt_crit, tr.dt_trans, tr.dt_rot);
    const RunReport r = run();
    print_report("cluster + WL chain at 0.9 dt_crit", &r);
    tu_assert_close(r.drift, 0.0, 0.0, 1e-3);
    tu_assert_close(r.dev_shadow, 0.0, 0.0, 1e-3);
    assert_true(r.dev_plain < 0.3); /* omega dt < 1.8 */
    assert_momenta(&r);
    sim_free(&s);
}

/* (d) local damping (run.damping) in the energy accounting: a lone grain
 * falling under gravity with alpha = 0.3 feels the constant force (1 - alpha)
 * m g, which velocity Verlet integrates exactly, so the damping took exactly
 * alpha m g |dy| and the balance closes but for the scheme's one term at the
 * start, where the force changed from m g to (1 - alpha) m g; the vibrating cluster
 * (no dashpots, no gravity) loses its internal energy to the damping alone
 * (the first drift ran with the damping at half strength, from rest):
 * kinetic + elastic + dissipated stays at its start within the scheme's
 * O((omega dt)^2) full-step fluctuation, and the same run repeated gives the
 * same bits. */
static void test_damping_accounted(void **state)
{
    (void)state;
    const double alpha = 0.3;
    tu_sim_defaults(&s);
    s.p.effects_gravity = 1;
    s.p.run_damping = alpha;
    Builder bl;
    builder_init(&bl);
    builder_grain(&bl, 0.5, 0.5, R, micro_slab_grain_density(&s.p), LAYER_SLAB, 0);
    tu_sim_commit(&s, &bl, 0.0, 1.0, 0.0, 1.0);
    grains_alloc_damping(&s.g);
    s.local_damping = alpha;
    tu_sim_start(&s, 1e-4);
    tu_energy_start(&s);
    const double y0 = s.g.y[0];
    step_once(&s);
    /* the first drift ran at rest's half kick (no damping at v = 0 yet): the
     * damping acted at half strength over it */
    const double first = y0 - s.g.y[0];
    for (int n = 1; n < 1000; n++) step_once(&s);
    const EnergyReport e = energy_report(&s);
    const double drop = y0 - s.g.y[0];
    tu_assert_close(e.diss_damping, alpha * s.g.m[0] * G_ACCEL * (drop - 0.5 * first), 1e-12, 0.0);
    /* the one term velocity Verlet leaves when a force changes between two
     * kicks: (dt^2 / 8 m) (F_1^2 - F_0^2), here from m g to (1 - alpha) m g */
    const double scheme = s.dt * s.dt * G_ACCEL * (1.0 - (1.0 - alpha) * (1.0 - alpha)) / (8.0 * drop);
    tu_assert_close(fabs(e.balance_error), scheme, 0.01, 0.0);
    print_message("    falling grain, alpha %.2f: fell %.4g m, damping took %.6g J (alpha m g dy %.6g J), balance %.2g\n",
                  alpha, drop, e.diss_damping, alpha * s.g.m[0] * G_ACCEL * drop, e.balance_error);
    sim_free(&s);

    double bits[2];
    for (int rep = 0; rep < 2; rep++) {
        tu_sim_defaults(&s);
        s.p.run_damping = 0.2;
        make_cluster(0, 0, 0.01, 11);
        grains_alloc_damping(&s.g);
        s.local_damping = 0.2;
        tu_sim_start(&s, 0.05 * timestep_bound(&s).dt_crit);
        tu_energy_start(&s);
        const double e0 = kinetic_energy(&s) + bond_elastic_energy(&s);
        for (int n = 0; n < 4000; n++) step_once(&s);
        const EnergyReport r = energy_report(&s);
        const double e1 = kinetic_energy(&s) + bond_elastic_energy(&s);
        print_message("    damped cluster: internal energy %.4g -> %.4g J, damping took %.4g J, balance %.3g of e0\n",
                      e0, e1, r.diss_damping, (e1 + r.diss_damping - e0) / e0);
        assert_true(r.diss_damping > 0.3 * e0); /* it did damp */
        tu_assert_close(e1 + r.diss_damping, e0, 1e-6, 0.0); /* measured 2e-9 */
        bits[rep] = r.diss_damping;
        sim_free(&s);
    }
    assert_true(bits[0] == bits[1]);
}

static int teardown(void **state)
{
    (void)state;
    sim_free(&s);
    return 0;
}

int main(void)
{
#ifdef _OPENMP
    omp_set_num_threads(1); /* 36-47 grains: threads would only add overhead to the per-step sums */
#endif
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_teardown(test_free_cluster, teardown),
        cmocka_unit_test_teardown(test_cluster_impacts, teardown),
        cmocka_unit_test_teardown(test_falling_cluster, teardown),
        cmocka_unit_test_teardown(test_bound_is_stable, teardown),
        cmocka_unit_test_teardown(test_damping_accounted, teardown),
    };
    return cmocka_run_group_tests_name("conservation", tests, NULL, NULL);
}
