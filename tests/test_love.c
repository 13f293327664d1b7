/* test_love.c -- unit tests of the Love-homogenised stress and the sigma_xx
 * maps (analysis/love.c, paper Fig. 14).
 *
 * Verifies, against hand calculations written out below:
 *   - single pairs: a bond between grains of radii R and R/2 in tension and a
 *     contact between them in compression give sigma = f (x) a n / V with the
 *     arms a_i = L r_i/(r_i+r_j) (bond), a_i = r_i - delta/2 (contact), the
 *     layer's porosity in V, tension positive and compression negative;
 *   - a 20 x 10 bonded square packing under uniform eps_xx = 1e-4: interior
 *     grains carry sigma_xx = E eps (paper Eq. 4), with sigma_yy = sigma_xy = 0;
 *     the end columns carry half of it;
 *   - the same packing in pure shear: sigma_xy = (k_s + kbar_s) gamma / (2 d);
 *   - an identity that holds for any state, bonds and contacts mixed:
 *     sum_q V_q sigma_q = sum over pairs of f (x) (x_j - x_i), and the result
 *     is bitwise the same with 1 and 3 threads;
 *   - love_surface_max: top row only, x >= x_from, value and position;
 *   - love_write_map: header, pm3d block layout, grid covering the lattice,
 *     bilinear interpolation exact for a + b x + c y + e x y, interior values
 *     of the strained packing, a one-row lattice.
 * Why: sigma_xx^m at the slab surface decides when and where the slab
 * fractures (paper Sect. 3.4); Fig. 14 is drawn from these maps.
 *
 * Set TEST_LOVE_KEEP=1 to keep the map CSVs (their directory is printed),
 * e.g. to try plots/fig14_stress.gp on them.
 */
#include "testutil.h"

#include <unistd.h>

#include "analysis/love.h"
#include "scene/micro.h"

#define R 0.01        /* slab grain radius of the defaults (m) */
#define P (2.0 * R)   /* lattice pitch (m) */
#define NX 20
#define NY 10
#define X0 R          /* centre of lattice grain (0, 0), as in the PST scene (m) */
#define Y0 R
#define N_SQUARE (1.0 - M_PI / 4.0) /* porosity of the square packing */

static Sim s;
static double *sxx, *syy, *sxy;

/* ---- scenes ------------------------------------------------------------------ */

static void love_defaults(void)
{
    tu_sim_defaults(&s);
    s.p.effects_slab_fracture = 0;
    s.p.effects_wl_fracture = 0;
}

static void alloc_stress(void)
{
    sxx = calloc((size_t)s.g.n, sizeof(double));
    syy = calloc((size_t)s.g.n, sizeof(double));
    sxy = calloc((size_t)s.g.n, sizeof(double));
    assert_true(sxx && syy && sxy);
}

static void free_stress(void)
{
    free(sxx);
    free(syy);
    free(sxy);
    sxx = syy = sxy = NULL;
}

/* nx x ny slab grains of radius R, columns P apart, rows py apart; horizontal
 * neighbours bonded, vertical ones in every vb-th column (vb = 0: none).
 * Committed, with s.lattice filled as the PST scene does (rows of pitch P are
 * assumed by the map, so py != P only for tests that do not map). */
static void build_lattice(int nx, int ny, double py, int vb)
{
    Builder bl;
    builder_init(&bl);
    const double rho = micro_slab_grain_density(&s.p);
    for (int iy = 0; iy < ny; iy++)
        for (int ix = 0; ix < nx; ix++) builder_grain(&bl, X0 + ix * P, Y0 + iy * py, R, rho, LAYER_SLAB, 0);
    for (int iy = 0; iy < ny; iy++)
        for (int ix = 0; ix < nx; ix++) {
            if (ix + 1 < nx) builder_bond(&bl, iy * nx + ix, iy * nx + ix + 1, BOND_SLAB);
            if (vb && ix % vb == 0 && iy + 1 < ny) builder_bond(&bl, iy * nx + ix, (iy + 1) * nx + ix, BOND_SLAB);
        }
    tu_sim_commit(&s, &bl, -0.05, nx * P + 0.05, -0.05, ny * P + 0.05);
    SlabLattice *lt = &s.lattice;
    lt->nx = nx;
    lt->ny = ny;
    lt->x0 = X0;
    lt->y0 = Y0;
    lt->pitch = P;
    lt->grain = malloc((size_t)nx * (size_t)ny * sizeof(int));
    assert_non_null(lt->grain);
    for (int iy = 0; iy < ny; iy++)
        for (int ix = 0; ix < nx; ix++) lt->grain[iy * nx + ix] = tu_grain_at(&s, X0 + ix * P, Y0 + iy * py);
    s.porosity_slab = N_SQUARE;
    s.porosity_wl = 0.5;
    alloc_stress();
}

static int lat(int ix, int iy) { return s.lattice.grain[iy * s.lattice.nx + ix]; }

/* Young's modulus of the slab bonds' square packing (Eq. 4), Pa. */
static double slab_E(void)
{
    const BondKindParams *k = &s.b.kp[BOND_SLAB];
    return micro_youngs_modulus(k->kcn, k->kn, R);
}

/* The NX x NY packing stretched by x <- xc + (x - xc)(1 + eps) about its
 * centre xc, rest lengths L0 unchanged, forces evaluated (no motion). */
static void strained_packing(double eps)
{
    love_defaults();
    build_lattice(NX, NY, P, 1);
    const double xc = X0 + 0.5 * (NX - 1) * P;
    for (int q = 0; q < s.g.n; q++) s.g.x[q] = xc + (s.g.x[q] - xc) * (1.0 + eps);
    tu_sim_start(&s, 0.0);
    love_stress(&s, sxx, syy, sxy);
}

/* V_q = pi r^2 d / (1 - n_layer), by hand. */
static double volume_of(int q)
{
    const double n = s.g.layer[q] == LAYER_WL ? s.porosity_wl : s.porosity_slab;
    return M_PI * s.g.r[q] * s.g.r[q] * s.depth / (1.0 - n);
}

/* ---- single pairs ---------------------------------------------------------------- */

/* Grain 0: radius R, slab, at the origin; grain 1: radius R/2, weak layer, at
 * distance dist along angle a (|a| < pi/2 keeps the engine order 0, 1). */
static void make_pair(double a, double dist, int bonded)
{
    love_defaults();
    Builder bl;
    builder_init(&bl);
    builder_grain(&bl, 0.0, 0.0, R, 500.0, LAYER_SLAB, 0);
    builder_grain(&bl, dist * cos(a), dist * sin(a), 0.5 * R, 400.0, LAYER_WL, 0);
    if (bonded) builder_bond(&bl, 0, 1, BOND_WL);
    tu_sim_commit(&s, &bl, -0.05, 0.05, -0.05, 0.05);
    assert_int_equal(s.g.n, 2);
    assert_true(s.g.x[0] == 0.0 && s.g.y[0] == 0.0);
    s.porosity_slab = 0.3; /* distinct values: V must use the grain's own layer */
    s.porosity_wl = 0.6;
    alloc_stress();
}

/* sigma of grain q from a pair force f along +-n with arm a: f a n (x) n / V. */
static void check_pair_stress(int q, double f_along_n, double arm, double nx, double ny)
{
    const double c = f_along_n * arm / volume_of(q);
    tu_assert_close(sxx[q], c * nx * nx, 1e-9, 0.0);
    tu_assert_close(syy[q], c * ny * ny, 1e-9, 0.0);
    tu_assert_close(sxy[q], c * nx * ny, 1e-9, 0.0);
}

/* Bond in tension between R and R/2: the force on i is +F n (toward j),
 * l_i = +a_i n with a_i = L R / (1.5 R) = 2L/3; on j -F n and l_j = -a_j n,
 * a_j = L/3.  Both products are +F a n (x) n: tension positive. */
static void test_pair_bond(void **state)
{
    (void)state;
    const double a = 0.3, move = 1e-6;
    make_pair(a, 1.5 * R, 1);
    s.g.x[1] += move * cos(a);
    s.g.y[1] += move * sin(a);
    tu_sim_start(&s, 0.0);
    love_stress(&s, sxx, syy, sxy);
    const BondKindParams *k = &s.b.kp[BOND_WL];
    const double dx = s.g.x[1], dy = s.g.y[1], L = hypot(dx, dy), nx = dx / L, ny = dy / L;
    const double F = (k->kn + k->kcn) * (L - s.b.L0[0]); /* 8.1e5 N/m * 1e-6 m = 0.81 N */
    tu_assert_close(s.b.px[0], F * nx, 1e-9, 0.0);
    check_pair_stress(0, F, 2.0 * L / 3.0, nx, ny);
    check_pair_stress(1, F, L / 3.0, nx, ny);
    assert_true(sxx[0] > 0.0 && sxx[1] > 0.0);
    print_message("    bond in tension: sxx = %.6g Pa (R grain), %.6g Pa (R/2 grain)\n", sxx[0], sxx[1]);
}

/* Contact in compression, overlap delta = 1.5 R - L: the force on i is
 * -F n (pushed away from j), F = k_n delta; l_i = (R - delta/2) n, so
 * sigma_i = -F (R - delta/2) n (x) n / V_i < 0; grain j likewise with
 * arm R/2 - delta/2. */
static void test_pair_contact(void **state)
{
    (void)state;
    const double a = -0.7, delta = 2e-5;
    make_pair(a, 1.5 * R - delta, 0);
    tu_sim_start(&s, 0.0);
    assert_int_equal(s.c.n, 1);
    love_stress(&s, sxx, syy, sxy);
    const double dx = s.g.x[1], dy = s.g.y[1], L = hypot(dx, dy), nx = dx / L, ny = dy / L;
    const double ov = 1.5 * R - L, F = s.law.kn * ov; /* 1e4 N/m * 2e-5 m = 0.2 N */
    tu_assert_close(s.c.px[0], -F * nx, 1e-9, 0.0);
    check_pair_stress(0, -F, R - 0.5 * ov, nx, ny);
    check_pair_stress(1, -F, 0.5 * R - 0.5 * ov, nx, ny);
    assert_true(sxx[0] < 0.0 && syy[1] < 0.0);
    print_message("    contact in compression: sxx = %.6g Pa (R grain), %.6g Pa (R/2 grain)\n", sxx[0], sxx[1]);
}

/* ---- square packing ------------------------------------------------------------ */

/* Uniaxial strain eps along x, L0 unchanged.  Every horizontal bond is
 * stretched by eps P and pulls with F = (k_n + kbar_n) eps P; vertical bonds
 * keep their length and carry nothing.  An interior grain has two horizontal
 * bonds, each giving F * a with a = L/2 = R (1 + eps):
 *     sigma_xx = 2 F R (1 + eps) / V,  V = pi R^2 d / (pi/4) = 4 R^2 d
 *              = (k_n + kbar_n) eps (1 + eps) / d = E eps (1 + eps),
 * E = (k_n + kbar_n) / (pi R) (Eq. 4, d = pi R).  The end columns (ix = 0,
 * NX-1) have one horizontal bond only, and the grain's volume is the same,
 * so they show half: the Love average over one grain does not know that the
 * grain sits at a free end. */
static void test_uniaxial(void **state)
{
    (void)state;
    const double eps = 1e-4;
    strained_packing(eps);
    const double E = slab_E(), exact = E * eps * (1.0 + eps);
    tu_assert_close(E, 7.8e6, 1e-12, 0.0);
    for (int iy = 0; iy < NY; iy++)
        for (int ix = 0; ix < NX; ix++) {
            const int q = lat(ix, iy);
            const int end = ix == 0 || ix == NX - 1;
            tu_assert_close(sxx[q], end ? 0.5 * exact : exact, 1e-9, 0.0);
            if (!end) tu_assert_close(sxx[q], E * eps, 0.01, 0.0);
            tu_assert_close(syy[q], 0.0, 0.0, 1e-6 * E * eps);
            tu_assert_close(sxy[q], 0.0, 0.0, 1e-6 * E * eps);
        }
    print_message("    E eps = %.6g Pa; interior sxx = %.9g Pa (rel. %.2g), end column %.9g Pa\n", E * eps,
                  sxx[lat(NX / 2, NY / 2)], sxx[lat(NX / 2, NY / 2)] / (E * eps) - 1.0, sxx[lat(0, NY / 2)]);
}

/* Pure shear: over one step the grains move with v = (g/2dt)(y - yc, x - xc),
 * i.e. displacement (gamma/2)(y - yc, x - xc) (symmetric strain, no rotation).
 * The tangential springs are incremental (F_s += k_S v_t dt), so the shear
 * must be applied through velocities; a static position change would leave
 * them unloaded.  k_S = kbar_s + k_s (bond and its contact spring).
 *   horizontal bond i -> j: n = x, t = y, v_t = (g/2dt) P, so F_s = k_S g P/2
 *     along +y on i: with l_i = +(P/2) x, f_y l_x = k_S g P^2/4; grain j has
 *     -f and -l: the same.  Two horizontal bonds: sigma_yx V = k_S g P^2/2.
 *   vertical bond i -> j: n = y, t = -x, v_t = -(g/2dt) P, F_s = -k_S g P/2,
 *     f on i = F_s t = +k_S g P/2 x, l_i = (P/2) y: f_x l_y = k_S g P^2/4;
 *     two vertical bonds: sigma_xy V = k_S g P^2/2.
 * So sigma_xy = sigma_yx = k_S g P^2 / (2 V) = k_S g / (2 d) (V = P^2 d):
 * the shear modulus of the lattice is G = k_S / (2 d).  The torques cancel
 * (a F_s from the horizontal bonds, -a F_s from the vertical ones): interior
 * grains are in moment equilibrium without rotating, and the dyadic sum is
 * symmetric.  The tilt of the bonds changes L by P g^2/8, so sigma_xx,
 * sigma_yy are O(g) smaller than sigma_xy and sigma_xy has relative
 * corrections of at most O(g^2) = 1e-8.  Grains of the outer rows and columns miss
 * bonds and are not checked. */
static void test_pure_shear(void **state)
{
    (void)state;
    const double gamma = 1e-4;
    love_defaults();
    build_lattice(NX, NY, P, 1);
    tu_sim_start(&s, 0.0);
    const double rate = 0.5 * gamma / s.dt;
    const double xc = X0 + 0.5 * (NX - 1) * P, yc = Y0 + 0.5 * (NY - 1) * P;
    for (int q = 0; q < s.g.n; q++) tu_prescribe(&s, q, rate * (s.g.y[q] - yc), rate * (s.g.x[q] - xc), 0.0);
    step_once(&s);
    love_stress(&s, sxx, syy, sxy);
    const BondKindParams *k = &s.b.kp[BOND_SLAB];
    const double kS = k->ks + k->kcs, expect = kS * gamma / (2.0 * s.depth);
    for (int iy = 1; iy + 1 < NY; iy++)
        for (int ix = 1; ix + 1 < NX; ix++) {
            const int q = lat(ix, iy);
            tu_assert_close(sxy[q], expect, 1e-6, 0.0);
            tu_assert_close(sxx[q], 0.0, 0.0, gamma * expect);
            tu_assert_close(syy[q], 0.0, 0.0, gamma * expect);
            tu_assert_close(s.g.tq[q], 0.0, 0.0, 1e-6 * R * kS * gamma * P);
        }
    const int qc = lat(NX / 2, NY / 2);
    print_message("    k_S g / (2 d) = %.9g Pa; interior sxy = %.12g Pa (rel. %.2g), sxx = %.3g Pa\n", expect,
                  sxy[qc], sxy[qc] / expect - 1.0, sxx[qc]);
}

/* ---- identity over pairs, thread independence ------------------------------------ */

/* Sum over one pair table of f (x) d, d = x_j - x_i, f the force on i:
 * S[0] = xx, S[1] = sym xy, S[2] = yy; T: the same of |terms|. */
static void pair_sums(const int *pi, const int *pj, const double *px, const double *py, int n, double S[3],
                      double T[3])
{
    for (int k = 0; k < n; k++) {
        const double dx = s.g.x[pj[k]] - s.g.x[pi[k]], dy = s.g.y[pj[k]] - s.g.y[pi[k]];
        S[0] += px[k] * dx;
        S[1] += 0.5 * (px[k] * dy + py[k] * dx);
        S[2] += py[k] * dy;
        T[0] += fabs(px[k] * dx);
        T[1] += 0.5 * (fabs(px[k] * dy) + fabs(py[k] * dx));
        T[2] += fabs(py[k] * dy);
    }
}

/* Mixed bonds and contacts, jittered positions, random velocities and spins,
 * one step: shear forces, moments and friction all present. */
static void random_state(void)
{
    love_defaults();
    build_lattice(NX, NY, P * (1.0 - 1e-3), 2); /* unbonded vertical pairs overlap by 2e-5 m */
    uint64_t seed = 12345;
    for (int q = 0; q < s.g.n; q++) {
        s.g.x[q] += 4e-6 * (tu_uniform(&seed) - 0.5);
        s.g.y[q] += 4e-6 * (tu_uniform(&seed) - 0.5);
    }
    tu_sim_start(&s, 0.0);
    for (int q = 0; q < s.g.n; q++)
        tu_prescribe(&s, q, 2e-3 * (tu_uniform(&seed) - 0.5), 2e-3 * (tu_uniform(&seed) - 0.5),
                     0.2 * (tu_uniform(&seed) - 0.5));
    step_once(&s);
}

/* Each pair contributes f (x) a_i n to i and f (x) a_j n to j, and
 * a_i + a_j = L for bonds and contacts alike, so
 *     sum_q V_q sigma_q = sum_pairs f (x) (x_j - x_i)
 * exactly, whatever the state (all grains mobile here). */
static void test_pair_identity(void **state)
{
    (void)state;
    random_state();
    int open = 0;
    for (int k = 0; k < s.c.n; k++) open += s.c.px[k] != 0.0;
    assert_true(open > 50); /* the contacts take part */
    love_stress(&s, sxx, syy, sxy);
    double S[3] = {0, 0, 0}, T[3] = {0, 0, 0}, V[3] = {0, 0, 0};
    pair_sums(s.b.i, s.b.j, s.b.px, s.b.py, s.b.n, S, T);
    pair_sums(s.c.i, s.c.j, s.c.px, s.c.py, s.c.n, S, T);
    for (int q = 0; q < s.g.n; q++) {
        V[0] += volume_of(q) * sxx[q];
        V[1] += volume_of(q) * sxy[q];
        V[2] += volume_of(q) * syy[q];
    }
    for (int c = 0; c < 3; c++) tu_assert_close(V[c], S[c], 0.0, 1e-12 * T[c]);
    print_message("    %d contacts in force; sum V sigma - sum f (x) d, relative to sum |terms|: "
                  "xx %.2g, xy %.2g, yy %.2g\n",
                  open, fabs(V[0] - S[0]) / T[0], fabs(V[1] - S[1]) / T[1], fabs(V[2] - S[2]) / T[2]);
}

/* love_stress inside a team of 3 threads gives bitwise the serial result. */
static void test_threads(void **state)
{
    (void)state;
    random_state();
    love_stress(&s, sxx, syy, sxy);
    const size_t bytes = (size_t)s.g.n * sizeof(double);
    double *a = malloc(bytes), *b = malloc(bytes), *c = malloc(bytes);
    assert_true(a && b && c);
#pragma omp parallel num_threads(3)
    love_stress(&s, a, b, c);
    assert_memory_equal(a, sxx, bytes);
    assert_memory_equal(b, syy, bytes);
    assert_memory_equal(c, sxy, bytes);
    free(a);
    free(b);
    free(c);
}

/* ---- surface maximum ------------------------------------------------------------- */

/* Synthetic field: zero except 9 at top column 3, 5 at top column 7, 100 in
 * the row below the top at column 12.  The surface value extrapolates the two
 * top rows half a pitch beyond the top: 13.5 at column 3, 7.5 at column 7,
 * -50 at column 12.  From x_from just left of column 5 the answer is column 7;
 * from -inf column 3; beyond the last column nothing (NAN). */
static void test_surface_max_synthetic(void **state)
{
    (void)state;
    love_defaults();
    build_lattice(NX, NY, P, 1);
    sxx[lat(3, NY - 1)] = 9.0;
    sxx[lat(7, NY - 1)] = 5.0;
    sxx[lat(12, NY - 2)] = 100.0;
    double x;
    assert_true(love_surface_max(&s, sxx, X0 + 5 * P - 1e-9, &x) == 7.5);
    tu_assert_close(x, X0 + 7 * P, 1e-15, 0.0);
    assert_true(love_surface_max(&s, sxx, -INFINITY, &x) == 13.5);
    tu_assert_close(x, X0 + 3 * P, 1e-15, 0.0);
    assert_true(love_surface_sxx(&s.lattice, sxx, 12) == -50.0);
    assert_true(isnan(love_surface_max(&s, sxx, X0 + NX * P, &x)) && isnan(x));
    assert_true(love_surface_max(&s, sxx, X0 + 7 * P, NULL) == 7.5); /* x_from on a column counts it */
}

/* Pure bending: sigma_xx linear through the depth, zero at mid-depth, so that
 * each row's value is its centre's; the surface (half a pitch above the top
 * row's centres) reads the linear profile there: (ny / (ny - 1)) times the top
 * row for a lattice of ny rows. */
static void test_surface_linear_profile(void **state)
{
    (void)state;
    love_defaults();
    build_lattice(NX, NY, P, 1);
    const double slope = 3.0e5; /* Pa/m */
    for (int iy = 0; iy < NY; iy++)
        for (int ix = 0; ix < NX; ix++) sxx[lat(ix, iy)] = slope * (iy - 0.5 * (NY - 1)) * P;
    const double surface = slope * 0.5 * NY * P;
    tu_assert_close(love_surface_sxx(&s.lattice, sxx, 4), surface, 1e-12, 0.0);
    tu_assert_close(love_surface_sxx(&s.lattice, sxx, 4) / sxx[lat(4, NY - 1)], (double)NY / (NY - 1), 1e-12, 0.0);
}

/* The strained packing: the maximum is E eps, at an interior top grain. */
static void test_surface_max_strained(void **state)
{
    (void)state;
    const double eps = 1e-4;
    strained_packing(eps);
    const double E = slab_E();
    double x;
    const double m = love_surface_max(&s, sxx, -INFINITY, &x);
    tu_assert_close(m, E * eps, 0.01, 0.0);
    tu_assert_close(m, E * eps * (1.0 + eps), 1e-9, 0.0);
    assert_true(x >= X0 + P - 1e-12 && x <= X0 + (NX - 2) * P + 1e-12);
    const double m2 = love_surface_max(&s, sxx, X0 + 15.5 * P, &x);
    tu_assert_close(m2, E * eps * (1.0 + eps), 1e-9, 0.0);
    assert_true(x >= X0 + 15.5 * P);
    print_message("    surface max %.9g Pa at x = %.3f m (E eps = %.6g Pa)\n", m, x, E * eps);
}

/* ---- maps ---------------------------------------------------------------------- */

typedef struct {
    int n, blanks;           /* data rows; blank lines (block separators) */
    double *x, *y, *v;
    char header[128];
} MapFile;

static void map_read(const char *dir, const char *name, MapFile *m)
{
    char path[4096], line[256];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    FILE *f = fopen(path, "r");
    assert_non_null(f);
    memset(m, 0, sizeof *m);
    assert_non_null(fgets(m->header, sizeof m->header, f));
    int cap = 0;
    while (fgets(line, sizeof line, f)) {
        if (line[0] == '\n') { m->blanks++; continue; }
        if (m->n == cap) {
            cap = cap ? 2 * cap : 1024;
            m->x = realloc(m->x, (size_t)cap * sizeof(double));
            m->y = realloc(m->y, (size_t)cap * sizeof(double));
            m->v = realloc(m->v, (size_t)cap * sizeof(double));
            assert_true(m->x && m->y && m->v);
        }
        assert_int_equal(sscanf(line, "%lf,%lf,%lf", &m->x[m->n], &m->y[m->n], &m->v[m->n]), 3);
        m->n++;
    }
    fclose(f);
}

static void map_free(MapFile *m)
{
    free(m->x);
    free(m->y);
    free(m->v);
    memset(m, 0, sizeof *m);
}

static char map_dir[64];

static void map_dir_make(void)
{
    snprintf(map_dir, sizeof map_dir, "/tmp/test_love_XXXXXX");
    assert_non_null(mkdtemp(map_dir));
}

/* Removes the map and its directory unless TEST_LOVE_KEEP is set. */
static void map_dir_done(const char *name)
{
    char path[4096];
    if (getenv("TEST_LOVE_KEEP")) {
        print_message("    kept %s/%s\n", map_dir, name);
        return;
    }
    snprintf(path, sizeof path, "%s/%s", map_dir, name);
    assert_int_equal(unlink(path), 0);
    assert_int_equal(rmdir(map_dir), 0); /* also proves no temporary was left */
}

/* Rows: y outer, x inner, ngy blocks of ngx points separated by blank lines,
 * x increasing inside a block, y increasing between blocks, covering
 * [X0, X0 + (nx-1) P] x [Y0, Y0 + (ny-1) P] with spacing <= dx. */
static void check_layout(const MapFile *m, int nx, int ny, double dx)
{
    const int ngx = (int)ceil((nx - 1) * P / dx - 1e-9) + 1, ngy = ny > 1 ? (int)ceil((ny - 1) * P / dx - 1e-9) + 1 : 1;
    assert_string_equal(m->header, "x_m,y_m,sxx_pa\n");
    assert_int_equal(m->n, ngx * ngy);
    assert_int_equal(m->blanks, ngy - 1);
    for (int k = 0; k < m->n; k++) {
        const int jx = k % ngx, jy = k / ngx;
        if (jx) {
            assert_true(m->y[k] == m->y[k - 1] && m->x[k] > m->x[k - 1]);
            assert_true(m->x[k] - m->x[k - 1] <= dx * (1.0 + 1e-9));
        } else if (jy) {
            assert_true(m->y[k] > m->y[k - 1] && m->y[k] - m->y[k - 1] <= dx * (1.0 + 1e-9));
        }
    }
    tu_assert_close(m->x[0], X0, 0.0, 1e-12);
    tu_assert_close(m->y[0], Y0, 0.0, 1e-12);
    tu_assert_close(m->x[m->n - 1], X0 + (nx - 1) * P, 0.0, 1e-12);
    tu_assert_close(m->y[m->n - 1], Y0 + (ny - 1) * P, 0.0, 1e-12);
}

/* A bending-like field (tension on top toward large x, compression below),
 * in span{1, x, y, x y}, where bilinear interpolation is exact. */
static double bending_field(double x, double y)
{
    const double xs = (x - X0) / ((NX - 1) * P), ys = (y - (Y0 + 0.5 * (NY - 1) * P)) / (0.5 * (NY - 1) * P);
    return 8000.0 * xs * ys + 500.0 * xs - 200.0;
}

static void test_map_bilinear(void **state)
{
    (void)state;
    love_defaults();
    build_lattice(NX, NY, P, 1);
    for (int iy = 0; iy < NY; iy++)
        for (int ix = 0; ix < NX; ix++) sxx[lat(ix, iy)] = bending_field(X0 + ix * P, Y0 + iy * P);
    map_dir_make();
    const double dx = 0.005;
    love_write_map(&s, sxx, dx, map_dir, "stress_bending.csv");
    MapFile m;
    map_read(map_dir, "stress_bending.csv", &m);
    check_layout(&m, NX, NY, dx);
    double worst = 0.0;
    for (int k = 0; k < m.n; k++) worst = fmax(worst, fabs(m.v[k] - bending_field(m.x[k], m.y[k])));
    assert_true(worst <= 1e-6 * 8000.0);
    print_message("    %d x %d grid, %d rows: worst |map - field| = %.2g Pa (field up to 8300 Pa)\n",
                  m.n / (m.blanks + 1), m.blanks + 1, m.n, worst);
    map_free(&m);
    map_dir_done("stress_bending.csv");
}

/* Strained packing: inside the interior columns the map is E eps; at the end
 * columns it falls to half (the grains there, see test_uniaxial). */
static void test_map_strained(void **state)
{
    (void)state;
    const double eps = 1e-4;
    strained_packing(eps);
    const double E = slab_E();
    map_dir_make();
    love_write_map(&s, sxx, 0.01, map_dir, "stress_0.280.csv");
    MapFile m;
    map_read(map_dir, "stress_0.280.csv", &m);
    check_layout(&m, NX, NY, 0.01);
    int inner = 0;
    for (int k = 0; k < m.n; k++) {
        if (m.x[k] < X0 + P - 1e-9 || m.x[k] > X0 + (NX - 2) * P + 1e-9) continue;
        tu_assert_close(m.v[k], E * eps, 0.01, 0.0);
        inner++;
    }
    assert_int_equal(inner, (2 * (NX - 3) + 1) * (2 * (NY - 1) + 1));
    tu_assert_close(m.v[0], 0.5 * E * eps * (1.0 + eps), 1e-8, 0.0);
    print_message("    %d interior grid points within 1%% of E eps = %.6g Pa; corner %.6g Pa\n", inner, E * eps,
                  m.v[0]);
    map_free(&m);
    map_dir_done("stress_0.280.csv");
}

/* A slab of one row: the map is one block, exact along x. */
static void test_map_one_row(void **state)
{
    (void)state;
    love_defaults();
    build_lattice(5, 1, P, 1);
    for (int ix = 0; ix < 5; ix++) sxx[lat(ix, 0)] = 100.0 + 1e4 * ix * P;
    map_dir_make();
    love_write_map(&s, sxx, 0.005, map_dir, "row.csv");
    MapFile m;
    map_read(map_dir, "row.csv", &m);
    check_layout(&m, 5, 1, 0.005);
    for (int k = 0; k < m.n; k++) tu_assert_close(m.v[k], 100.0 + 1e4 * (m.x[k] - X0), 1e-9, 0.0);
    map_free(&m);
    map_dir_done("row.csv");
}

/* Frees the scene even when an assertion ended the test early. */
static int teardown(void **state)
{
    (void)state;
    sim_free(&s);
    free_stress();
    return 0;
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_teardown(test_pair_bond, teardown),
        cmocka_unit_test_teardown(test_pair_contact, teardown),
        cmocka_unit_test_teardown(test_uniaxial, teardown),
        cmocka_unit_test_teardown(test_pure_shear, teardown),
        cmocka_unit_test_teardown(test_pair_identity, teardown),
        cmocka_unit_test_teardown(test_threads, teardown),
        cmocka_unit_test_teardown(test_surface_max_synthetic, teardown),
        cmocka_unit_test_teardown(test_surface_linear_profile, teardown),
        cmocka_unit_test_teardown(test_surface_max_strained, teardown),
        cmocka_unit_test_teardown(test_map_bilinear, teardown),
        cmocka_unit_test_teardown(test_map_strained, teardown),
        cmocka_unit_test_teardown(test_map_one_row, teardown),
    };
    return cmocka_run_group_tests_name("love", tests, NULL, NULL);
}
