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
 *   - a binary head-on collision: the measured restitution equals e, the
 *     contact lasts half a damped period pi / w_d (w_d from Table 1's
 *     numbers, worked out by hand), and the clamped dashpot's restitution
 *     (0.2527: the engine once clamped) is checked against an independent
 *     integration of the contact's equation of motion;
 *   - dissipation bookkeeping (src/integrate/energy.c, the kernels' diss
 *     arrays): the collision dissipates exactly (1 - e^2) of the normal
 *     kinetic energy, and the recorded dissipation closes the balance;
 *     friction sliding dissipates mu F_n times the slip, and a contact that
 *     opens releases its tangential spring energy F_t^2 / 2 k_s.
 * Why: every grain-grain and grain-blade interaction goes through this one
 * kernel; sign or lever-arm mistakes here would bias every run silently.
 *
 * Conventions checked (src/contact/contact.c): pair arrays px, py are the force
 * on grain i (j gets minus that), ti / tj the torques on i / j; n points from
 * i to j, t = perp(n) = (-n_y, n_x); v_n = (v_j - v_i).n (< 0 approaching).
 */
#include "testutil.h"

#include "scene/micro.h"

#define R 0.01 /* slab grain radius of the defaults (m) */
/* Hand values of the defaults, independent of the engine's formulas:
 * grain density rho / (pi/4) = 1000/pi kg/m^3, depth d = pi r, so
 * m = (1000/pi) pi r^2 (pi r) = pi 1e-3 kg;  Table 1: k_n = 1e4 N/m, mu = 0.5,
 * e = 0.1, hence xi = -ln e / sqrt(pi^2 + ln^2 e) = 0.5911550338. */
#define M_GRAIN (M_PI * 1e-3)
#define KN_TABLE1 1e4
#define XI_E01 0.5911550338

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
    assert_true(s.law.kn == KN_TABLE1);
    const double fn = 1.0; /* by hand: F_n = k_n delta = 1e4 N/m x 1e-4 m; delta rounding 1e-12 */
    /* force on i: -F_n n (pushed away from j), on j: +F_n n */
    tu_assert_close(s.c.px[0], -fn * cos(a), 1e-11, 0.0);
    tu_assert_close(s.c.py[0], -fn * sin(a), 1e-11, 0.0);
    assert_true(s.c.ti[0] == 0.0 && s.c.tj[0] == 0.0);
    assert_true(s.c.ft[0] == 0.0);
    /* gathered onto the grains */
    tu_assert_close(s.g.fx[0], -fn * cos(a), 1e-11, 0.0);
    tu_assert_close(s.g.fy[0], -fn * sin(a), 1e-11, 0.0);
    tu_assert_close(s.g.fx[1], fn * cos(a), 1e-11, 0.0);
    tu_assert_close(s.g.fy[1], fn * sin(a), 1e-11, 0.0);
    assert_true(s.g.tq[0] == 0.0 && s.g.tq[1] == 0.0);
    /* repulsive: the force on i points away from j */
    assert_true(s.g.fx[0] * q.nx + s.g.fy[0] * q.ny < 0.0);
    tu_assert_close(contact_elastic_energy(&s), 0.5e-4, 1e-11, 0.0); /* k_n delta^2 / 2 = 1e4 1e-8 / 2 J */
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

/* The same contact integrated numerically (RK4 in units w = 1, v0 = 1):
 * x'' = -x - 2 xi x', from x = 0, x' = 1, until the force x + 2 xi x'
 * vanishes (clamped) or the overlap x does (unclamped); returns -x' there,
 * the restitution, end point located by linear interpolation in the step. */
static double restitution_integrated(double xi, int clamped)
{
    const double h = 1e-4;
    double x = 0.0, v = 1.0;
    for (int n = 0; n < 100000; n++) {
        const double k1x = v, k1v = -x - 2.0 * xi * v;
        const double k2x = v + 0.5 * h * k1v, k2v = -(x + 0.5 * h * k1x) - 2.0 * xi * k2x;
        const double k3x = v + 0.5 * h * k2v, k3v = -(x + 0.5 * h * k2x) - 2.0 * xi * k3x;
        const double k4x = v + h * k3v, k4v = -(x + h * k3x) - 2.0 * xi * k4x;
        const double xn = x + h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
        const double vn = v + h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
        const double g0 = clamped ? x + 2.0 * xi * v : x, g1 = clamped ? xn + 2.0 * xi * vn : xn;
        if (n > 0 && g0 > 0.0 && g1 <= 0.0) {
            const double f = g0 / (g0 - g1);
            return -(v + f * (vn - v));
        }
        x = xn;
        v = vn;
    }
    return NAN;
}

/* Two slab grains approaching head-on at v each, from a gap of 1e-5 m, with
 * damping (and the energy accounting on); stepped until they separate.
 * Returns the steps in contact. */
static int collide(double v, double dt)
{
    make_pair(2.0 * R + 1e-5, 0.0, 1, 0, dt);
    s.g.vx[0] = v;
    s.g.vx[1] = -v;
    tu_energy_start(&s);
    int touched = 0, in_contact = 0, steps = 0;
    for (; steps < 200000; steps++) {
        step_once(&s);
        const double L = s.g.x[1] - s.g.x[0];
        if (L < 2.0 * R) { touched = 1; in_contact++; }
        if (touched && L > 2.0 * R) break;
    }
    assert_true(touched && steps < 200000);
    return in_contact;
}

static void test_binary_collision(void **state)
{
    (void)state;
    const double v = 0.1, dt = 2.5e-8;
    const int n_contact = collide(v, dt);
    const double v_in = -2.0 * v, v_out = s.g.vx[1] - s.g.vx[0];
    const double e_meas = -v_out / v_in;
    const double e = s.p.contact_restitution;
    tu_assert_close(s.g.m[0], M_GRAIN, 1e-12, 0.0);
    /* contact time: half a damped period, by hand m_eff = m/2 = 1.5708e-3 kg,
     * w = sqrt(k_n/m_eff) = 2523.13 rad/s, w_d = w sqrt(1 - xi^2) = 2035.0 rad/s,
     * pi / w_d = 1.5437 ms; the steps resolve touch-down and lift-off to dt each */
    const double w_d = sqrt(KN_TABLE1 / (0.5 * M_GRAIN)) * sqrt(1.0 - XI_E01 * XI_E01);
    print_message("    restitution: measured %.9f, parameter e = %.3g; contact %.6g ms (pi/w_d = %.6g ms), %d steps\n",
                  e_meas, e, 1e3 * n_contact * dt, 1e3 * M_PI / w_d, n_contact);
    tu_assert_close(n_contact * dt, M_PI / w_d, 0.0, 2.0 * dt);
    /* The normal force is not clamped (contact.h): the contact lasts until the
     * overlap is zero again and the rebound is the linear dashpot's e.  A
     * clamped F_n >= 0 would end it early and give 0.2527 (the engine did
     * that first; this test found it).  Tolerance 2e-4 from the time grid:
     * the dashpot force jumps from 0 to c |v_n| at touch-down, which the steps
     * resolve only to within dt, an impulse error up to c dt / m_eff = 2 xi w dt
     * = 7.5e-5 relative at dt = 2.5e-8 s; the Verlet error of the smooth part
     * is O((w dt)^2) ~ 4e-9. */
    tu_assert_close(e_meas, e, 2e-4, 0.0);
    /* momentum of the head-on collision is conserved exactly (equal masses) */
    tu_assert_close(s.g.vx[0] + s.g.vx[1], 0.0, 0.0, 1e-15);
    assert_true(s.g.vy[0] == 0.0 && s.g.vy[1] == 0.0 && s.g.om[0] == 0.0 && s.g.om[1] == 0.0);
    sim_free(&s);
}

/* The restitution formulas above against the integrated equation of motion
 * (RK4 at h = 1e-4 / w, end point interpolated linearly in the step: error
 * ~ h^2 = 1e-8, measured 1.2e-9). */
static void test_restitution_theory(void **state)
{
    (void)state;
    tu_assert_close(restitution_integrated(XI_E01, 0), 0.1, 1e-8, 0.0);
    tu_assert_close(restitution_integrated(XI_E01, 1), restitution_clamped(XI_E01), 1e-8, 0.0);
    print_message("    clamped dashpot, xi = %.10f: e = %.10f (closed form), %.10f (integrated)\n", XI_E01,
                  restitution_clamped(XI_E01), restitution_integrated(XI_E01, 1));
    assert_true(restitution_clamped(XI_E01) > 0.25); /* the clamp's e, 2.5 x the parameter */
}

/* ---- (g) dissipation bookkeeping ------------------------------------------ */

/* The collision dissipates (1 - e^2) of the normal kinetic energy, and the
 * kernels record that dissipation.  KE_in = 2 (m/2) v^2 = pi 1e-5 J at
 * v = 0.1 m/s, all of it normal (head-on, centre-of-mass frame), so
 * D = (1 - 0.01) pi 1e-5 = 3.1102e-5 J.  Two time-grid errors, both of first
 * order in dt, with eps = c dt / m_eff = 2 xi w dt (3.0e-4 at dt = 1e-7 s):
 *   - the rebound: e itself is resolved to eps (see test_binary_collision),
 *     so the energy kept, e^2 KE_in, to 2 e eps KE_in;
 *   - the record: the dashpot's work is the mean of the kick forces over each
 *     drift (contact.h), which is what the kicks do to the kinetic energy
 *     while the pair touches; but the step in which the pair opens records
 *     nothing, and the last dashpot force c v_out still acted over half of
 *     that drift: e^2 eps KE_in is missed (docs/MODEL.md section 14).
 * So |D - (1 - e^2) KE_in| <= (2 e + e^2) eps KE_in, and the recorded D
 * closes the balance to e^2 eps KE_in (measured: 2.98e-6 KE_in, that term). */
static void test_collision_dissipation(void **state)
{
    (void)state;
    const double v = 0.1, dt = 1e-7, ke_in = M_PI * 1e-5, e = 0.1;
    collide(v, dt);
    const EnergyReport r = energy_report(&s);
    const double d_theory = (1.0 - e * e) * ke_in;
    const double eps = 2.0 * XI_E01 * sqrt(KN_TABLE1 / (0.5 * M_GRAIN)) * dt;
    const double imbalance = r.kinetic + r.elastic - s.energy.e0 + r.dissipated;
    print_message("    KE in %.8g J, out %.8g J, dissipated %.8g J (theory %.8g J: %+.2e of KE in), imbalance %.2e of KE in "
                  "(missed at lift-off, e^2 eps: %.2e)\n",
                  ke_in, r.kinetic, r.diss_contacts, d_theory, (r.diss_contacts - d_theory) / ke_in, imbalance / ke_in,
                  e * e * eps);
    tu_assert_close(s.energy.e0, ke_in, 1e-12, 0.0);
    assert_true(r.elastic == 0.0 && r.diss_bonds == 0.0 && r.broken == 0.0 && r.diss_blade == 0.0);
    tu_assert_close(r.diss_contacts, d_theory, 0.0, (2.0 * e + e * e) * eps * ke_in);
    tu_assert_close(imbalance, 0.0, 0.0, 1.5 * e * e * eps * ke_in); /* margin: the last v_n is v_out to ~eps */
    sim_free(&s);
}

/* Friction: a contact pressed to F_n = k_n delta = 1 N (delta = 1e-4 m),
 * both grains spinning at -1 rad/s, so the contact points slide at
 * v_t = L x 1 rad/s with L = 2R - delta = 0.0199 m.  After 1000 steps of
 * dt = 1e-5 s the tangential displacement is u = 1000 x 0.0199 x 1e-5 =
 * 1.99e-4 m, of which the spring holds mu F_n / k_s = 0.5 / 5000 = 1e-4 m:
 * the slip is 0.99e-4 m, and friction dissipates mu F_n slip = 4.95e-5 J
 * (the step that reaches the cap is a trapezoid, off by at most
 * (k_s v_t dt)^2 / 2 k_s = 1e-10 J).  Pulled apart, the contact then releases
 * its spring's (mu F_n)^2 / 2 k_s = 2.5e-5 J. */
static void test_friction_dissipation(void **state)
{
    (void)state;
    const double dt = 1e-5;
    make_pair(2.0 * R - 1e-4, 0.6, 0, 1, dt);
    tu_energy_start(&s);
    for (int n = 0; n < 1000; n++) {
        for (int g = 0; g < 2; g++) tu_prescribe(&s, g, 0.0, 0.0, -1.0); /* prescribed: no drift of the centres */
        step_once(&s);
    }
    tu_assert_close(fabs(s.c.ft[0]), 0.5, 1e-12, 0.0); /* at the Coulomb cap */
    EnergyReport r = energy_report(&s);
    print_message("    sliding: dissipated %.10g J (hand 4.95e-5 J)\n", r.diss_contacts);
    tu_assert_close(r.diss_contacts, 4.95e-5, 0.0, 2e-10);
    /* pull j away: the pair opens and its tangential spring's energy goes to D */
    s.g.x[1] += 2e-4 * cos(0.6);
    s.g.y[1] += 2e-4 * sin(0.6);
    for (int g = 0; g < 2; g++) tu_prescribe(&s, g, 0.0, 0.0, 0.0);
    step_once(&s);
    assert_true(s.c.ft[0] == 0.0);
    r = energy_report(&s);
    print_message("    opened: dissipated %.10g J (hand 7.45e-5 J)\n", r.diss_contacts);
    tu_assert_close(r.diss_contacts, 4.95e-5 + 2.5e-5, 0.0, 2e-10);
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
        cmocka_unit_test_teardown(test_restitution_theory, teardown),
        cmocka_unit_test_teardown(test_collision_dissipation, teardown),
        cmocka_unit_test_teardown(test_friction_dissipation, teardown),
    };
    return cmocka_run_group_tests_name("contact", tests, NULL, NULL);
}
