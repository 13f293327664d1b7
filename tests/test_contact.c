/* test_contact.c -- unit tests of the grain-grain contact law (src/contact/).
 *
 * Verifies, against hand calculations written out below, the linear
 * spring-dashpot law with Coulomb friction of paper Table 1 as the engine
 * applies it to one pair of slab grains:
 *   - static overlap: F_n = k_n delta along the line of centres, repulsive,
 *     no torque (after step_prime, i.e. through the whole stage list);
 *   - viscous damping: c = 2 xi sqrt(m_eff k_n), xi = -ln e / sqrt(pi^2 + ln^2 e),
 *     unclamped (a separating pair may pull briefly, see contact.h);
 *   - incremental tangential spring F_t = k_s v_t dt with the contact-point
 *     velocity (translation and spins), torques a_i F_t and a_j F_t with
 *     a = r - delta/2, both with the stage called on a frozen state and
 *     through one full step_once (hand-made kick-drift);
 *   - the Coulomb cap |F_t| <= mu F_n, and elastic unloading from it;
 *   - separated pairs: zero force and the tangential history dropped;
 *   - a binary head-on collision: the measured restitution equals e (the
 *     clamped dashpot's 0.2527 is computed beside it: the engine once clamped).
 * Why: every grain-grain and grain-blade interaction goes through this one
 * kernel; sign or lever-arm mistakes here would bias every run silently.
 *
 * Conventions checked (src/contact/contact.c): pair arrays px, py are the force
 * on grain i (j gets minus that), ti / tj the torques on i / j; n points from
 * i to j, t = perp(n) = (-n_y, n_x); v_n = (v_j - v_i).n (< 0 approaching).
 */
#include "testutil.h"

#include "micro.h"

#define R 0.01 /* slab grain radius of the defaults (m) */

static Sim s;

/* Two slab grains of radius R: i at the origin, j at distance L along angle a
 * (|a| < pi/2, so i sorts first by x: i = 0, j = 1).  The scene is started
 * (time step dt, or half the bound if dt = 0) and primed. */
static void make_pair(double L, double a, int damping, int friction, double dt)
{
    tu_sim_defaults(&s);
    s.p.effects_damping = damping;
    s.p.effects_friction = friction;
    s.p.effects_bonds = 0;
    Builder bl;
    builder_init(&bl);
    const double rho = micro_slab_grain_density(&s.p);
    builder_grain(&bl, 0.0, 0.0, R, rho, LAYER_SLAB, 0);
    builder_grain(&bl, L * cos(a), L * sin(a), R, rho, LAYER_SLAB, 0);
    tu_sim_commit(&s, &bl, -0.05, 0.05, -0.05, 0.05);
    assert_int_equal(s.g.n, 2);
    assert_true(s.g.x[0] == 0.0 && s.g.y[0] == 0.0);
    assert_int_equal(s.c.n, 1); /* the one potential pair */
    assert_int_equal(s.c.i[0], 0);
    assert_int_equal(s.c.j[0], 1);
    tu_sim_start(&s, dt);
}

/* Geometry of pair 0 from the stored positions (as the hand calculation uses it). */
typedef struct { double L, nx, ny, tx, ty, delta, ai, aj, m_eff; } PairGeom;

static PairGeom geom(void)
{
    PairGeom q;
    const double dx = s.g.x[1] - s.g.x[0], dy = s.g.y[1] - s.g.y[0];
    q.L = sqrt(dx * dx + dy * dy);
    q.nx = dx / q.L;
    q.ny = dy / q.L;
    q.tx = -q.ny;
    q.ty = q.nx;
    q.delta = s.g.r[0] + s.g.r[1] - q.L;
    q.ai = s.g.r[0] - 0.5 * q.delta; /* lever arms to the contact point */
    q.aj = s.g.r[1] - 0.5 * q.delta;
    q.m_eff = s.g.m[0] * s.g.m[1] / (s.g.m[0] + s.g.m[1]);
    return q;
}

/* Relative tangential velocity of the contact points:
 * v_t = (v_j - v_i).t - omega_j a_j - omega_i a_i. */
static double tangential_velocity(const PairGeom *q)
{
    const double dvx = s.g.vx[1] - s.g.vx[0], dvy = s.g.vy[1] - s.g.vy[0];
    return dvx * q->tx + dvy * q->ty - s.g.om[1] * q->aj - s.g.om[0] * q->ai;
}

/* ---- (a) static overlap --------------------------------------------------- */

static void test_static_overlap(void **state)
{
    (void)state;
    const double delta = 1e-4, a = 0.3;
    make_pair(2.0 * R - delta, a, 0, 1, 0.0);
    const PairGeom q = geom();
    /* delta recomputed from the stored positions differs from 1e-4 by the
     * rounding of x_j: ~eps 2R / delta ~ 1e-14 relative */
    tu_assert_close(q.delta, delta, 1e-12, 0.0);
    const double fn = s.law.kn * q.delta; /* F_n = k_n delta = 1e4 * 1e-4 = 1 N */
    tu_assert_close(fn, 1.0, 1e-12, 0.0);
    /* force on i: -F_n n (pushed away from j), on j: +F_n n */
    tu_assert_close(s.c.px[0], -fn * cos(a), 1e-12, 0.0);
    tu_assert_close(s.c.py[0], -fn * sin(a), 1e-12, 0.0);
    assert_true(s.c.ti[0] == 0.0 && s.c.tj[0] == 0.0);
    assert_true(s.c.ft[0] == 0.0);
    /* gathered onto the grains */
    tu_assert_close(s.g.fx[0], -fn * cos(a), 1e-12, 0.0);
    tu_assert_close(s.g.fy[0], -fn * sin(a), 1e-12, 0.0);
    tu_assert_close(s.g.fx[1], fn * cos(a), 1e-12, 0.0);
    tu_assert_close(s.g.fy[1], fn * sin(a), 1e-12, 0.0);
    assert_true(s.g.tq[0] == 0.0 && s.g.tq[1] == 0.0);
    /* repulsive: the force on i points away from j */
    assert_true(s.g.fx[0] * q.nx + s.g.fy[0] * q.ny < 0.0);
    tu_assert_close(contact_elastic_energy(&s), 0.5 * s.law.kn * q.delta * q.delta, 1e-12, 0.0);
    sim_free(&s);
}

/* ---- (b) normal damping --------------------------------------------------- */

static void test_damping_ratio_value(void **state)
{
    (void)state;
    /* xi = -ln 0.1 / sqrt(pi^2 + ln^2 0.1) = 2.302585093 / 3.895118... */
    tu_assert_close(contact_damping_ratio(0.1), 0.5911550338, 0.0, 1e-10);
    const double l = log(0.1);
    tu_assert_close(contact_damping_ratio(0.1), -l / sqrt(M_PI * M_PI + l * l), 1e-15, 0.0);
    assert_true(contact_damping_ratio(1.0) == 0.0); /* elastic: no damping */
    Params p;
    params_defaults(&p);
    tu_assert_close(micro_contact_law(&p).damp_ratio, contact_damping_ratio(p.contact_restitution), 1e-15, 0.0);
}

static void test_damping_force(void **state)
{
    (void)state;
    const double delta = 1e-4, a = -0.7, v = 0.05;
    make_pair(2.0 * R - delta, a, 1, 1, 0.0);
    const PairGeom q = geom();
    /* each grain moves toward the other at v along n: v_n = -2 v */
    s.g.vx[0] = v * q.nx;
    s.g.vy[0] = v * q.ny;
    s.g.vx[1] = -v * q.nx;
    s.g.vy[1] = -v * q.ny;
    step_prime(&s); /* dt = 0: forces of this state */
    const double xi = contact_damping_ratio(s.p.contact_restitution);
    const double c = 2.0 * xi * sqrt(q.m_eff * s.law.kn);
    /* F_n = k_n delta - c v_n = k_n delta + 2 c v   (m_eff = m/2 = 1.5708e-3 kg,
     * c = 2 * 0.59116 * sqrt(1.5708e-3 * 1e4) = 4.6856 N s/m, 2 c v = 0.46856 N) */
    const double fn = s.law.kn * q.delta + c * 2.0 * v;
    tu_assert_close(c, 2.0 * 0.5911550337988976 * sqrt(0.5 * s.g.m[0] * 1e4), 1e-12, 0.0);
    tu_assert_close(s.c.px[0], -fn * q.nx, 1e-12, 0.0);
    tu_assert_close(s.c.py[0], -fn * q.ny, 1e-12, 0.0);
    /* tangential motion is absent: no tangential force, no torque */
    tu_assert_close(s.c.ti[0], 0.0, 0.0, 1e-15);
    tu_assert_close(s.c.tj[0], 0.0, 0.0, 1e-15);

    /* separating at v: F_n = k_n delta - 2 c v = 1 - 0.46856 N > 0 */
    for (int g = 0; g < 2; g++) { s.g.vx[g] = -s.g.vx[g]; s.g.vy[g] = -s.g.vy[g]; }
    step_prime(&s);
    const double fn_sep = s.law.kn * q.delta - c * 2.0 * v;
    assert_true(fn_sep > 0.0);
    tu_assert_close(s.c.px[0], -fn_sep * q.nx, 1e-12, 0.0);
    tu_assert_close(s.c.py[0], -fn_sep * q.ny, 1e-12, 0.0);

    /* separating fast: k_n delta - c v_n < 0 is not clamped (contact.h: the
     * linear dashpot keeps the restitution e); the pair pulls briefly */
    const double vfast = 1.0; /* 2 c vfast = 9.37 N > 1 N */
    s.g.vx[0] = -vfast * q.nx;
    s.g.vy[0] = -vfast * q.ny;
    s.g.vx[1] = vfast * q.nx;
    s.g.vy[1] = vfast * q.ny;
    step_prime(&s);
    const double fn_fast = s.law.kn * q.delta - c * 2.0 * vfast;
    assert_true(fn_fast < 0.0);
    tu_assert_close(s.c.px[0], -fn_fast * q.nx, 1e-12, 0.0);
    tu_assert_close(s.c.py[0], -fn_fast * q.ny, 1e-12, 0.0);
    sim_free(&s);
}

/* ---- (c) tangential spring ------------------------------------------------ */

/* The contact stage on a frozen state: F_t = k_s v_t dt after one call. */
static void test_tangential_spring_stage(void **state)
{
    (void)state;
    const double delta = 2e-4, a = 1.1;
    make_pair(2.0 * R - delta, a, 0, 1, 0.0);
    const PairGeom q = geom();
    const double dt = 1e-5;
    s.dt = dt;
    /* translation with tangential and normal parts, and spins */
    s.g.vx[0] = 0.003; s.g.vy[0] = -0.001; s.g.om[0] = 0.4;
    s.g.vx[1] = -0.002; s.g.vy[1] = 0.002; s.g.om[1] = -0.9;
    const double vt = tangential_velocity(&q);
    const double ft = s.law.ks * vt * dt; /* k_s = k_n / 2 = 5000 N/m */
    assert_true(fabs(ft) < 0.1 * s.law.mu * s.law.kn * q.delta); /* far below the cap */
    contact_stage(1, 0, 0)(&s);
    tu_assert_close(s.c.ft[0], ft, 1e-12, 0.0);
    const double fn = s.law.kn * q.delta;
    tu_assert_close(s.c.px[0], -fn * q.nx + ft * q.tx, 1e-12, 0.0);
    tu_assert_close(s.c.py[0], -fn * q.ny + ft * q.ty, 1e-12, 0.0);
    tu_assert_close(s.c.ti[0], q.ai * ft, 1e-12, 0.0);
    tu_assert_close(s.c.tj[0], q.aj * ft, 1e-12, 0.0);
    /* a second call adds the same increment (incremental spring) */
    contact_stage(1, 0, 0)(&s);
    tu_assert_close(s.c.ft[0], 2.0 * ft, 1e-12, 0.0);
    tu_assert_close(contact_elastic_energy(&s),
                    0.5 * s.law.kn * q.delta * q.delta + 0.5 * 4.0 * ft * ft / s.law.ks, 1e-12, 0.0);
    sim_free(&s);
}

/* One full step_once from a primed state; the kick-drift is done by hand:
 *   v' = v + (dt/2) F/m,  x' = x + dt v'   (F: the primed normal force),
 * then F_t = k_s v_t' dt at x' with v'. */
static void test_tangential_spring_step(void **state)
{
    (void)state;
    const double delta = 1e-4, v = 0.02, dt = 1e-6;
    make_pair(2.0 * R - delta, 0.0, 0, 1, dt);
    assert_true(s.dt == dt);
    s.g.vy[1] = v; /* j slides along +y past i */
    const double m0 = s.g.m[0], m1 = s.g.m[1];
    const double fn0 = s.law.kn * (2.0 * R - (s.g.x[1] - s.g.x[0]));
    tu_assert_close(s.g.fx[1], fn0, 1e-12, 0.0);
    /* hand kick-drift */
    const double vx0 = 0.5 * dt * (-fn0) / m0, vx1 = 0.5 * dt * fn0 / m1;
    const double x0 = s.g.x[0] + dt * vx0, y0 = 0.0, x1 = s.g.x[1] + dt * vx1, y1 = s.g.y[1] + dt * v;
    const double dx = x1 - x0, dy = y1 - y0, L = sqrt(dx * dx + dy * dy);
    const double nx = dx / L, ny = dy / L, tx = -ny, ty = nx;
    const double d1 = 2.0 * R - L, ai = R - 0.5 * d1, aj = R - 0.5 * d1;
    const double vt = (vx1 - vx0) * tx + v * ty; /* no spins */
    const double ft = s.law.ks * vt * dt;       /* ~ 5000 * 0.02 * 1e-6 = 1e-4 N */
    const double fn = s.law.kn * d1;
    step_once(&s);
    tu_assert_close(s.g.x[1], x1, 1e-12, 0.0);
    tu_assert_close(s.g.y[1], y1, 1e-12, 0.0);
    tu_assert_close(s.c.ft[0], ft, 1e-12, 0.0);
    tu_assert_close(ft, s.law.ks * v * dt, 1e-6, 0.0); /* v_t = v up to the tilt of n (~1e-6) */
    tu_assert_close(s.c.px[0], -fn * nx + ft * tx, 1e-12, 0.0);
    tu_assert_close(s.c.py[0], -fn * ny + ft * ty, 1e-12, 0.0);
    tu_assert_close(s.c.ti[0], ai * ft, 1e-12, 0.0);
    tu_assert_close(s.c.tj[0], aj * ft, 1e-12, 0.0);
    /* gathered: the torques spin both grains the same way (+z for ft > 0) */
    tu_assert_close(s.g.tq[0], ai * ft, 1e-12, 0.0);
    tu_assert_close(s.g.tq[1], aj * ft, 1e-12, 0.0);
    assert_true(ft > 0.0);
    sim_free(&s);
}

/* ---- (d) friction limit --------------------------------------------------- */

static void test_friction_cap(void **state)
{
    (void)state;
    const double delta = 1e-4;
    make_pair(2.0 * R - delta, 0.4, 0, 1, 0.0);
    const PairGeom q = geom();
    const double dt = 1e-5;
    s.dt = dt;
    const double fn = s.law.kn * q.delta, cap = s.law.mu * fn; /* 0.5 * 1 N */
    /* spins only: v_t = -omega (a_i + a_j) = -omega L; k_s |v_t| dt = 5000 * 1 * 0.02 * 1e-5 = 1e-3 N per call */
    s.g.om[0] = s.g.om[1] = -1.0;
    const double inc = s.law.ks * tangential_velocity(&q) * dt;
    tu_assert_close(inc, s.law.ks * q.L * dt, 1e-12, 0.0);
    for (int k = 1; k <= 600; k++) { /* 600 increments of 1e-3 N: the cap 0.5 N is reached at 500 */
        contact_stage(1, 0, 0)(&s);
        const double expect = fmin(k * inc, cap);
        tu_assert_close(s.c.ft[0], expect, 1e-10, 0.0); /* sum of k increments: k eps relative */
    }
    tu_assert_close(s.c.ft[0], cap, 1e-15, 0.0); /* at the cap: exactly mu F_n */
    tu_assert_close(s.c.ti[0], q.ai * cap, 1e-12, 0.0);
    tu_assert_close(s.c.tj[0], q.aj * cap, 1e-12, 0.0);
    /* reversing: elastic unloading from the cap by one increment */
    s.g.om[0] = s.g.om[1] = 1.0;
    contact_stage(1, 0, 0)(&s);
    tu_assert_close(s.c.ft[0], cap - inc, 1e-12, 0.0);
    /* a huge increment the other way stops at -mu F_n */
    s.g.om[0] = s.g.om[1] = 1e4;
    contact_stage(1, 0, 0)(&s);
    tu_assert_close(s.c.ft[0], -cap, 1e-15, 0.0);
    tu_assert_close(s.c.px[0], -fn * q.nx - cap * q.tx, 1e-12, 0.0);
    tu_assert_close(s.c.py[0], -fn * q.ny - cap * q.ty, 1e-12, 0.0);
    /* with damping, the cap is mu times the damped normal force */
    const double v = 0.01;
    s.g.vx[0] = v * q.nx;
    s.g.vy[0] = v * q.ny; /* v_n = -v: approaching */
    contact_stage(1, 1, 0)(&s);
    const double fn_d = fn + 2.0 * s.law.damp_ratio * sqrt(q.m_eff * s.law.kn) * v;
    tu_assert_close(s.c.ft[0], -s.law.mu * fn_d, 1e-12, 0.0);
    sim_free(&s);
}

/* ---- (e) separated pair --------------------------------------------------- */

static void test_separated_pair(void **state)
{
    (void)state;
    make_pair(2.0 * R + 1e-3, 1.2, 0, 1, 0.0); /* gap 1 mm < skin 5 mm: in the list */
    assert_true(s.skin == 0.5 * R);
    s.dt = 1e-5;
    s.c.ft[0] = 0.123; /* stale history */
    s.g.om[0] = 3.0;
    contact_stage(1, 1, 0)(&s);
    assert_true(s.c.px[0] == 0.0 && s.c.py[0] == 0.0 && s.c.ti[0] == 0.0 && s.c.tj[0] == 0.0);
    assert_true(s.c.ft[0] == 0.0);
    assert_true(contact_elastic_energy(&s) == 0.0);
    sim_free(&s);

    /* a contact that opens: history built while touching, dropped at separation */
    make_pair(2.0 * R - 1e-5, 0.0, 0, 1, 1e-6);
    s.g.om[0] = s.g.om[1] = -1.0;
    step_once(&s);
    assert_true(s.c.ft[0] > 0.0);
    /* pull j away by 2e-5 and step: the pair no longer overlaps */
    s.g.x[1] += 2e-5;
    tu_prescribe(&s, 0, 0.0, 0.0, 0.0);
    tu_prescribe(&s, 1, 0.0, 0.0, 0.0);
    step_once(&s);
    assert_true(geom().delta < 0.0);
    assert_true(s.c.ft[0] == 0.0);
    assert_true(s.g.fx[0] == 0.0 && s.g.fx[1] == 0.0 && s.g.tq[0] == 0.0 && s.g.tq[1] == 0.0);
    sim_free(&s);
}

/* ---- (f) binary collision ------------------------------------------------- */

/* Restitution of the linear spring-dashpot with the no-attraction clamp.
 * With w = sqrt(k_n/m_eff), w_d = w sqrt(1 - xi^2), the overlap from touch-down
 * at speed v0 is delta = (v0/w_d) exp(-xi w t) sin(w_d t).  The force
 * k_n delta + c d(delta)/dt vanishes (and the clamp ends the contact) when
 *     tan(w_d t) = -2 xi sqrt(1 - xi^2) / (1 - 2 xi^2)        (xi < 1/sqrt 2)
 * i.e. phi = w_d t = pi - atan(2 xi s / (1 - 2 xi^2)), s = sqrt(1 - xi^2), and
 *     e_clamped = -delta'(t)/v0 = exp(-xi phi / s) ((xi/s) sin phi - cos phi).
 * Without the clamp the contact would end at phi = pi with e = exp(-pi xi/s),
 * which is the restitution the formula for xi was made for. */
static double restitution_clamped(double xi)
{
    const double sq = sqrt(1.0 - xi * xi);
    const double phi = M_PI - atan(2.0 * xi * sq / (1.0 - 2.0 * xi * xi));
    return exp(-xi * phi / sq) * ((xi / sq) * sin(phi) - cos(phi));
}

static void test_binary_collision(void **state)
{
    (void)state;
    const double v = 0.1, gap = 1e-5, dt = 2.5e-8;
    make_pair(2.0 * R + gap, 0.0, 1, 0, dt);
    s.g.vx[0] = v;
    s.g.vx[1] = -v;
    const double v_in = s.g.vx[1] - s.g.vx[0]; /* -0.2 m/s */
    /* w = sqrt(1e4 / 1.5708e-3) = 2523 rad/s: contact ~ 0.9 ms = 37000 steps; w dt = 6.3e-5 */
    int touched = 0, steps = 0;
    for (; steps < 100000; steps++) {
        step_once(&s);
        const double L = s.g.x[1] - s.g.x[0];
        if (L < 2.0 * R) touched = 1;
        if (touched && L > 2.0 * R) break;
    }
    assert_true(touched && steps < 100000);
    const double v_out = s.g.vx[1] - s.g.vx[0];
    const double e_meas = -v_out / v_in;
    const double e = s.p.contact_restitution, xi = s.law.damp_ratio;
    const double e_lin = exp(-M_PI * xi / sqrt(1.0 - xi * xi)); /* unclamped dashpot: = e exactly */
    const double e_cl = restitution_clamped(xi);
    print_message("    restitution: measured %.9f, clamped-dashpot theory %.9f, parameter e = %.3g "
                  "(unclamped theory %.9f); %d steps\n", e_meas, e_cl, e, e_lin, steps);
    tu_assert_close(e_lin, e, 1e-12, 0.0);
    /* The normal force is not clamped (contact.h): the contact lasts until the
     * overlap is zero again and the rebound is the linear dashpot's e.  A
     * clamped F_n >= 0 would end it early and give e_cl = 0.2527 (the engine
     * did that first; this test found it).  Tolerance 2e-4 from the time grid:
     * the dashpot force jumps from 0 to c |v_n| at touch-down, which the steps
     * resolve only to within dt, an impulse error up to c dt / m_eff = 2 xi w dt
     * = 7.5e-5 relative at dt = 2.5e-8 s; the Verlet error of the smooth part
     * is O((w dt)^2) ~ 4e-9. */
    tu_assert_close(e_meas, e, 2e-4, 0.0);
    tu_assert_close(e_cl, 0.2527293795876888, 1e-12, 0.0);
    /* momentum of the head-on collision is conserved exactly (equal masses) */
    tu_assert_close(s.g.vx[0] + s.g.vx[1], 0.0, 0.0, 1e-15);
    assert_true(s.g.vy[0] == 0.0 && s.g.vy[1] == 0.0 && s.g.om[0] == 0.0 && s.g.om[1] == 0.0);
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
        cmocka_unit_test_teardown(test_static_overlap, teardown),
        cmocka_unit_test_teardown(test_damping_ratio_value, teardown),
        cmocka_unit_test_teardown(test_damping_force, teardown),
        cmocka_unit_test_teardown(test_tangential_spring_stage, teardown),
        cmocka_unit_test_teardown(test_tangential_spring_step, teardown),
        cmocka_unit_test_teardown(test_friction_cap, teardown),
        cmocka_unit_test_teardown(test_separated_pair, teardown),
        cmocka_unit_test_teardown(test_binary_collision, teardown),
    };
    return cmocka_run_group_tests_name("contact", tests, NULL, NULL);
}
