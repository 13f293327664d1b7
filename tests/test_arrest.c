/* test_arrest.c -- unit tests of analysis/arrest.c (slab fracture, l*, END).
 *
 * Covers, on constructed grids of bond break times (nx = 100 columns, so 99
 * gaps per row, ny = 10 rows, x0 = 0.01 m, pitch 0.02 m unless stated): a
 * straight vertical crack, zig-zag and diagonal cracks (steps of one column)
 * and a step of two columns (no path), a crack stopping short of the depth
 * (and the ceil rule for the rows needed), a crack from the bottom that misses
 * the surface, no broken bonds, two cracks (the first to open is reported),
 * equal opening times, 10 % random breakage (END, checked against a brute
 * force depth-first search), random grids of higher density compared crack by
 * crack with that search, degenerate sizes and invalid arguments.
 */
#include "testutil.h"

#include "analysis/arrest.h"

#include <math.h>

#define NX 100
#define NY 10
#define NG (NX - 1)
#define X0 0.01
#define PITCH 0.02

static double g_t[NG * NY]; /* the grid under test, INFINITY = intact */

static void grid_clear(void)
{
    for (int k = 0; k < NG * NY; k++) g_t[k] = INFINITY;
}

static void grid_break(int ix, int iy, double t) { g_t[iy * NG + ix] = t; }

/* A crack through rows iy_top down to iy_bot (inclusive) at gap ix_of(row),
 * opening at t_top at the surface row and 1 ms later per row below. */
static void grid_crack(const int *ix_of_row, int iy_bot, int iy_top, double t_top)
{
    for (int iy = iy_top; iy >= iy_bot; iy--) grid_break(ix_of_row[iy], iy, t_top + 1e-3 * (iy_top - iy));
}

static void expect_end(Arrest a)
{
    assert_int_equal(a.outcome, ARREST_END);
    assert_int_equal(a.column, -1);
    assert_int_equal(a.n_cracks, 0);
    assert_true(isnan(a.l_star));
    assert_true(isnan(a.t_fracture));
}

static void expect_sf(Arrest a, int column, double t, int n_cracks)
{
    assert_int_equal(a.outcome, ARREST_SF);
    assert_int_equal(a.column, column);
    assert_int_equal(a.n_cracks, n_cracks);
    assert_true(a.t_fracture == t);
    assert_true(a.l_star == X0 + (column + 0.5) * PITCH); /* the same expression, bit for bit */
}

/* Gap 40 in every row: l* = 0.01 + 40.5 * 0.02 = 0.01 + 0.81 = 0.82 m, t from the top bond. */
static void test_vertical(void **state)
{
    (void)state;
    int col[NY];
    for (int iy = 0; iy < NY; iy++) col[iy] = 40;
    grid_clear();
    grid_crack(col, 0, NY - 1, 0.3);
    Arrest a = arrest_detect(g_t, NX, NY, X0, PITCH, 0.8);
    expect_sf(a, 40, 0.3, 1);
    tu_assert_close(a.l_star, 0.82, 0.0, 1e-15);
}

/* Top-down gaps 40, 41, 40, 41, ... (+-1 each row) and 40, 41, ..., 49 (diagonal). */
static void test_zigzag_and_diagonal(void **state)
{
    (void)state;
    int zig[NY], diag[NY];
    for (int iy = 0; iy < NY; iy++) {
        zig[iy] = 40 + (NY - 1 - iy) % 2;
        diag[iy] = 40 + (NY - 1 - iy);
    }
    grid_clear();
    grid_crack(zig, 0, NY - 1, 0.25);
    expect_sf(arrest_detect(g_t, NX, NY, X0, PITCH, 1.0), 40, 0.25, 1);
    grid_clear();
    grid_crack(diag, 0, NY - 1, 0.25);
    expect_sf(arrest_detect(g_t, NX, NY, X0, PITCH, 1.0), 40, 0.25, 1);
}

/* Gaps 40 in the top five rows, 42 below: a two-column step is no path
 * (five rows < 8 needed), but five rows are enough for depth_fraction 0.5. */
static void test_two_column_step(void **state)
{
    (void)state;
    int col[NY];
    for (int iy = 0; iy < NY; iy++) col[iy] = iy >= 5 ? 40 : 42;
    grid_clear();
    grid_crack(col, 0, NY - 1, 0.2);
    expect_end(arrest_detect(g_t, NX, NY, X0, PITCH, 0.8));
    expect_sf(arrest_detect(g_t, NX, NY, X0, PITCH, 0.5), 40, 0.2, 1);
}

/* Top 4 of 10 rows broken at gap 40.  Rows needed: ceil(0.8 * 10) = 8 -> END;
 * ceil(0.4 * 10) = 4 -> SF; ceil(0.41 * 10) = 5 -> END; 0 -> the top bond only -> SF. */
static void test_stops_halfway(void **state)
{
    (void)state;
    int col[NY];
    for (int iy = 0; iy < NY; iy++) col[iy] = 40;
    grid_clear();
    grid_crack(col, NY - 4, NY - 1, 0.3);
    expect_end(arrest_detect(g_t, NX, NY, X0, PITCH, 0.8));
    expect_sf(arrest_detect(g_t, NX, NY, X0, PITCH, 0.4), 40, 0.3, 1);
    expect_end(arrest_detect(g_t, NX, NY, X0, PITCH, 0.41));
    expect_sf(arrest_detect(g_t, NX, NY, X0, PITCH, 0.0), 40, 0.3, 1);
}

/* Every row but row 0 broken: depth_fraction 1 needs all 10 rows -> END, 0.9 needs 9 -> SF. */
static void test_full_depth(void **state)
{
    (void)state;
    int col[NY];
    for (int iy = 0; iy < NY; iy++) col[iy] = 60;
    grid_clear();
    grid_crack(col, 1, NY - 1, 0.5);
    expect_end(arrest_detect(g_t, NX, NY, X0, PITCH, 1.0));
    expect_sf(arrest_detect(g_t, NX, NY, X0, PITCH, 0.9), 60, 0.5, 1);
}

/* A crack from the bottom through rows 0..8 that never reaches the surface row 9. */
static void test_bottom_crack(void **state)
{
    (void)state;
    int col[NY];
    for (int iy = 0; iy < NY; iy++) col[iy] = 40;
    grid_clear();
    grid_crack(col, 0, NY - 2, 0.3);
    expect_end(arrest_detect(g_t, NX, NY, X0, PITCH, 0.8));
    /* A broken surface bond two gaps away does not connect to it either. */
    grid_break(42, NY - 1, 0.35);
    expect_end(arrest_detect(g_t, NX, NY, X0, PITCH, 0.8));
}

static void test_intact(void **state)
{
    (void)state;
    grid_clear();
    expect_end(arrest_detect(g_t, NX, NY, X0, PITCH, 0.8));
    expect_end(arrest_detect(g_t, NX, NY, X0, PITCH, 0.0));
}

/* Crack A at gap 70 opens at 0.25 s, crack B at gap 30 (further left) at 0.40 s:
 * A is reported, l* = 0.01 + 70.5 * 0.02 = 1.42 m, and both count. */
static void test_two_cracks(void **state)
{
    (void)state;
    int a_col[NY], b_col[NY];
    for (int iy = 0; iy < NY; iy++) {
        a_col[iy] = 70;
        b_col[iy] = 30 + (NY - 1 - iy) % 2; /* zig-zag, 30 at the top */
    }
    grid_clear();
    grid_crack(a_col, 0, NY - 1, 0.25);
    grid_crack(b_col, 0, NY - 1, 0.40);
    Arrest a = arrest_detect(g_t, NX, NY, X0, PITCH, 0.8);
    expect_sf(a, 70, 0.25, 2);
    tu_assert_close(a.l_star, 1.42, 0.0, 1e-14);
    /* Equal opening times: the smaller column wins. */
    grid_crack(a_col, 0, NY - 1, 0.40);
    expect_sf(arrest_detect(g_t, NX, NY, X0, PITCH, 0.8), 30, 0.40, 2);
}

/* ---- a brute-force reference: depth-first search from each top bond ----------- */

static int ref_path(const double *t, int ng, int iy, int ix, int iy_stop)
{
    if (ix < 0 || ix >= ng || !isfinite(t[iy * ng + ix])) return 0;
    if (iy == iy_stop) return 1;
    for (int d = -1; d <= 1; d++)
        if (ref_path(t, ng, iy - 1, ix + d, iy_stop)) return 1;
    return 0;
}

/* Number of top bonds with a path down to row iy_stop, and the first to break. */
static int ref_cracks(const double *t, int ng, int ny, int iy_stop, int *first)
{
    int n = 0;
    *first = -1;
    const double *top = t + (ny - 1) * ng;
    for (int ix = 0; ix < ng; ix++) {
        if (!ref_path(t, ng, ny - 1, ix, iy_stop)) continue;
        if (n++ == 0 || top[ix] < top[*first]) *first = ix;
    }
    return n;
}

static void grid_random(uint64_t *seed, double p_break)
{
    for (int k = 0; k < NG * NY; k++) {
        double u = tu_uniform(seed), t = tu_uniform(seed);
        g_t[k] = u < p_break ? t : INFINITY;
    }
}

/* 10 % of the bonds broken at random times (seeded LCG): scattered breaks, no
 * connected path through 8 rows (the reference search agrees), END. */
static void test_random_sparse(void **state)
{
    (void)state;
    uint64_t seed = 20150101u;
    grid_random(&seed, 0.10);
    int n_broken = 0, first;
    for (int k = 0; k < NG * NY; k++) n_broken += isfinite(g_t[k]);
    assert_in_range(n_broken, 60, 140); /* about 99 of 990 */
    assert_int_equal(ref_cracks(g_t, NG, NY, NY - 8, &first), 0);
    expect_end(arrest_detect(g_t, NX, NY, X0, PITCH, 0.8));
}

/* Denser random grids (30 .. 60 % broken), where cracks do occur: the count,
 * column, time and l* match the reference search for several depth fractions. */
static void test_random_dense_vs_reference(void **state)
{
    (void)state;
    uint64_t seed = 12345u;
    const double frac[] = {0.0, 0.3, 0.8, 1.0};
    const int rows[] = {1, 3, 8, 10};
    int n_sf = 0;
    for (int trial = 0; trial < 40; trial++) {
        grid_random(&seed, 0.3 + 0.3 * (trial % 4) / 3.0);
        for (int j = 0; j < 4; j++) {
            int first, n = ref_cracks(g_t, NG, NY, NY - rows[j], &first);
            Arrest a = arrest_detect(g_t, NX, NY, X0, PITCH, frac[j]);
            if (n == 0) { expect_end(a); continue; }
            expect_sf(a, first, g_t[(NY - 1) * NG + first], n);
            n_sf++;
        }
    }
    assert_true(n_sf > 40); /* the comparison did see cracks */
}

/* ny = 1: the surface row is all there is; nx = 2: one gap per row; nx = 1: no gaps. */
static void test_degenerate(void **state)
{
    (void)state;
    double one = INFINITY;
    expect_end(arrest_detect(&one, 2, 1, X0, PITCH, 0.8));
    one = 0.125;
    Arrest a = arrest_detect(&one, 2, 1, X0, PITCH, 0.8);
    expect_sf(a, 0, 0.125, 1);
    tu_assert_close(a.l_star, 0.02, 0.0, 1e-15); /* 0.01 + 0.5 * 0.02 */
    double col[3] = {0.3, INFINITY, 0.1};          /* nx = 2, ny = 3, rows 0..2 */
    expect_end(arrest_detect(col, 2, 3, X0, PITCH, 1.0));
    expect_sf(arrest_detect(col, 2, 3, X0, PITCH, 0.3), 0, 0.1, 1);
    col[1] = 0.2;
    expect_sf(arrest_detect(col, 2, 3, X0, PITCH, 1.0), 0, 0.1, 1);
    expect_end(arrest_detect(NULL, 1, 10, X0, PITCH, 0.8));
    double top[3] = {INFINITY, 0.2, 0.1}; /* nx = 4, ny = 1 */
    expect_sf(arrest_detect(top, 4, 1, X0, PITCH, 1.0), 2, 0.1, 2);
}

static void expect_invalid(Arrest a)
{
    assert_int_equal(a.outcome, ARREST_END);
    assert_int_equal(a.column, -1);
    assert_int_equal(a.n_cracks, -1);
    assert_true(isnan(a.l_star) && isnan(a.t_fracture));
}

static void test_invalid(void **state)
{
    (void)state;
    grid_clear();
    expect_invalid(arrest_detect(g_t, 0, NY, X0, PITCH, 0.8));
    expect_invalid(arrest_detect(g_t, NX, 0, X0, PITCH, 0.8));
    expect_invalid(arrest_detect(NULL, NX, NY, X0, PITCH, 0.8));
    expect_invalid(arrest_detect(g_t, NX, NY, X0, PITCH, 1.5));
    expect_invalid(arrest_detect(g_t, NX, NY, X0, PITCH, -0.1));
    expect_invalid(arrest_detect(g_t, NX, NY, X0, PITCH, NAN));
    expect_invalid(arrest_detect(g_t, NX, NY, X0, 0.0, 0.8));
    expect_invalid(arrest_detect(g_t, NX, NY, NAN, PITCH, 0.8));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_vertical),      cmocka_unit_test(test_zigzag_and_diagonal),
        cmocka_unit_test(test_two_column_step), cmocka_unit_test(test_stops_halfway),
        cmocka_unit_test(test_full_depth),    cmocka_unit_test(test_bottom_crack),
        cmocka_unit_test(test_intact),        cmocka_unit_test(test_two_cracks),
        cmocka_unit_test(test_random_sparse), cmocka_unit_test(test_random_dense_vs_reference),
        cmocka_unit_test(test_degenerate),    cmocka_unit_test(test_invalid),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
