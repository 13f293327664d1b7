/* test_neigh.c -- unit tests of the cell list and the potential-contact (Verlet) list (src/neigh/).
 *
 * Verifies on seeded random packings (two radii, some grains fixed, some
 * pairs bonded) that
 *   - neigh_rebuild's list is exactly neigh_brute_force's: the same unbonded
 *     pairs (not both fixed) closer than r_i + r_j + skin, sorted by i then j,
 *     with first[] pointing at each grain's pairs; also when rebuilt by a
 *     team of threads;
 *   - the Verlet guarantee: after moves smaller than skin/2 and no rebuild
 *     (neigh_update must not rebuild), every overlapping unbonded pair is in
 *     the list;
 *   - a move larger than skin/2 (of a mobile or a fixed grain: rig plates are
 *     fixed grains that move), or a broken bond, makes neigh_update rebuild;
 *     the broken bond's pair joins the list with the handed-over history, and
 *     pairs present before and after keep their tangential history;
 *   - a dense cluster (far more partners per grain than the initial scratch
 *     capacity of 8) still matches brute force after the scratch grows.
 * Why: a missed pair is a contact that never acts (grains pass through each
 * other), silently; the list is rebuilt only occasionally, so the skin/2
 * criterion is what keeps it complete.
 */
#include "testutil.h"

#include "scene/micro.h"

#define R 0.01 /* slab grain radius of the defaults (m); WL grains have R/2 */

static Sim s;
static uint64_t rng;

static double urand(double lo, double hi) { return lo + (hi - lo) * tu_uniform(&rng); }

/* n grains of radius R or R/2 at random in [0, w] x [0, w]; every 5th fixed;
 * a third of the pairs closer than r_i + r_j + R/4 bonded.  Contacts on. */
static void make_packing(int n, double w, uint64_t seed)
{
    rng = seed;
    tu_sim_defaults(&s);
    scene_set_materials(&s); /* bond kinds are needed by the commit */
    Builder bl;
    builder_init(&bl);
    for (int k = 0; k < n; k++) {
        const double r = tu_uniform(&rng) < 0.5 ? R : 0.5 * R;
        builder_grain(&bl, urand(0.0, w), urand(0.0, w), r, 400.0, r == R ? LAYER_SLAB : LAYER_WL, k % 5 == 4);
    }
    for (int a = 0; a < n; a++)
        for (int b = a + 1; b < n; b++) {
            const double dx = bl.x[b] - bl.x[a], dy = bl.y[b] - bl.y[a], cut = bl.r[a] + bl.r[b] + 0.25 * R;
            if (dx * dx + dy * dy < cut * cut && tu_uniform(&rng) < 1.0 / 3.0)
                builder_bond(&bl, a, b, bl.r[a] == R && bl.r[b] == R ? BOND_SLAB : BOND_WL);
        }
    tu_sim_commit(&s, &bl, 0.0, w, 0.0, w);
}

/* The list must equal brute force exactly; returns the pair count. */
static int assert_list_is_brute_force(void)
{
    const int nb = neigh_brute_force(&s, NULL, 0);
    int *pairs = malloc((size_t)(2 * nb + 2) * sizeof(int));
    assert_non_null(pairs);
    assert_int_equal(neigh_brute_force(&s, pairs, nb), nb);
    assert_int_equal(s.c.n, nb);
    for (int k = 0; k < nb; k++) {
        if (s.c.i[k] != pairs[2 * k] || s.c.j[k] != pairs[2 * k + 1]) {
            print_error("pair %d: list (%d, %d), brute force (%d, %d)\n", k, s.c.i[k], s.c.j[k], pairs[2 * k],
                        pairs[2 * k + 1]);
            free(pairs);
            fail();
        }
    }
    free(pairs);
    /* sorted by i then j, i < j, and first[] brackets each grain's pairs */
    for (int k = 0; k < s.c.n; k++) {
        assert_true(s.c.i[k] < s.c.j[k]);
        if (k) assert_true(s.c.i[k - 1] < s.c.i[k] || (s.c.i[k - 1] == s.c.i[k] && s.c.j[k - 1] < s.c.j[k]));
    }
    assert_int_equal(s.c.first[0], 0);
    assert_int_equal(s.c.first[s.g.n], s.c.n);
    for (int g = 0; g < s.g.n; g++)
        for (int k = s.c.first[g]; k < s.c.first[g + 1]; k++) assert_int_equal(s.c.i[k], g);
    assert_int_equal(s.c.inc.n_ent, 2 * s.c.n);
    return nb;
}

/* Is there an intact bond between a and b? (independent of neigh.c) */
static int bonded(int a, int b)
{
    for (int k = 0; k < s.b.n; k++)
        if (s.b.intact[k] && ((s.b.i[k] == a && s.b.j[k] == b) || (s.b.i[k] == b && s.b.j[k] == a))) return 1;
    return 0;
}

/* Every overlapping unbonded pair (not both fixed) is in the list; returns their number. */
static int assert_overlaps_listed(void)
{
    const Grains *g = &s.g;
    int n_overlap = 0;
    for (int i = 0; i < g->n; i++)
        for (int j = i + 1; j < g->n; j++) {
            if (i >= g->n_mobile && j >= g->n_mobile) continue;
            const double dx = g->x[j] - g->x[i], dy = g->y[j] - g->y[i], rs = g->r[i] + g->r[j];
            if (dx * dx + dy * dy >= rs * rs || bonded(i, j)) continue;
            n_overlap++;
            if (tu_contact_of(&s, i, j) < 0) {
                print_error("overlapping pair (%d, %d) missing from the list\n", i, j);
                fail();
            }
        }
    return n_overlap;
}

static void test_rebuild_matches_brute_force(void **state)
{
    (void)state;
    for (uint64_t seed = 1; seed <= 5; seed++) {
        make_packing(300, 0.3, seed);
        assert_true(s.b.n > 20);
        const int n = assert_list_is_brute_force();
        assert_true(n > 200);
        print_message("    seed %d: %d grains (%d fixed), %d bonds, %d potential contacts\n", (int)seed, s.g.n,
                      s.g.n - s.g.n_mobile, s.b.n, n);
        sim_free(&s);
    }
}

/* The same list when the rebuild's loops are shared by a team of threads. */
static void test_rebuild_in_parallel(void **state)
{
    (void)state;
    make_packing(300, 0.3, 11);
    const int n0 = assert_list_is_brute_force();
    for (int k = 0; k < s.g.n_mobile; k++) s.g.x[k] += 0.3 * s.skin * (tu_uniform(&rng) - 0.5) * 4.0;
    #pragma omp parallel num_threads(3)
    neigh_rebuild(&s);
    const int n1 = assert_list_is_brute_force();
    print_message("    %d pairs before, %d after moving and rebuilding with 3 threads\n", n0, n1);
    sim_free(&s);
}

static void test_verlet_guarantee(void **state)
{
    (void)state;
    for (uint64_t seed = 21; seed <= 23; seed++) {
        make_packing(300, 0.3, seed);
        assert_list_is_brute_force();
        const long rebuilds = s.n_rebuilds;
        const double dmax = 0.999 * 0.5 * s.skin; /* below skin/2 = 1.25 mm */
        int before = assert_overlaps_listed();
        /* several rounds of random moves, each grain's total stays below skin/2 */
        for (int round = 0; round < 4; round++) {
            for (int k = 0; k < s.g.n_mobile; k++) {
                const double ang = urand(0.0, 2.0 * M_PI), d = urand(0.0, dmax);
                s.g.x[k] = s.g.x_build[k] + d * cos(ang);
                s.g.y[k] = s.g.y_build[k] + d * sin(ang);
            }
            neigh_update(&s);
            assert_true(s.n_rebuilds == rebuilds); /* no rebuild below skin/2 */
            const int n_overlap = assert_overlaps_listed();
            if (round == 3) print_message("    seed %d: %d overlapping pairs at build, %d after moves, all listed\n",
                                          (int)seed, before, n_overlap);
        }
        sim_free(&s);
    }
}

/* The worst case of the guarantee: two pairs whose grains run straight at
 * each other.  Pair A starts just inside the list (gap 0.998 skin), pair B
 * just outside (gap 1.002 skin).  Moving every grain by 0.4995 skin towards its
 * partner closes 0.999 skin: A overlaps (and is listed), B does not.  One
 * more such move passes skin/2 and must rebuild. */
static void test_verlet_worst_case(void **state)
{
    (void)state;
    tu_sim_defaults(&s);
    scene_set_materials(&s);
    const double skin = s.p.run_skin * 0.5 * R; /* the smallest radius sets it */
    Builder bl;
    builder_init(&bl);
    builder_grain(&bl, 0.00, 0.00, 0.5 * R, 400.0, LAYER_WL, 0);
    builder_grain(&bl, 1.5 * R + 0.998 * skin, 0.00, R, 400.0, LAYER_SLAB, 0);
    builder_grain(&bl, 0.10, 0.00, 0.5 * R, 400.0, LAYER_WL, 0);
    builder_grain(&bl, 0.10 + 1.5 * R + 1.002 * skin, 0.00, R, 400.0, LAYER_SLAB, 0);
    tu_sim_commit(&s, &bl, -0.05, 0.2, -0.05, 0.05);
    assert_true(s.skin == skin);
    assert_int_equal(s.c.n, 1);
    assert_true(s.c.i[0] == 0 && s.c.j[0] == 1);
    const long rebuilds = s.n_rebuilds;
    const double d = 0.4995 * skin;
    s.g.x[0] += d; s.g.x[1] -= d;
    s.g.x[2] += d; s.g.x[3] -= d;
    neigh_update(&s);
    assert_true(s.n_rebuilds == rebuilds);
    assert_true(s.g.x[1] - s.g.x[0] < 1.5 * R);        /* A overlaps ... */
    assert_int_equal(tu_contact_of(&s, 0, 1), 0);       /* ... and is listed */
    assert_true(s.g.x[3] - s.g.x[2] > 1.5 * R);        /* B is still apart */
    assert_overlaps_listed();
    s.g.x[2] += 0.002 * skin; /* grain 2 now 0.5015 skin from its build position */
    neigh_update(&s);
    assert_true(s.n_rebuilds == rebuilds + 1);
    assert_list_is_brute_force();
    assert_int_equal(s.c.n, 2);
    sim_free(&s);
}

static void test_large_move_rebuilds(void **state)
{
    (void)state;
    make_packing(300, 0.3, 31);
    const long rebuilds = s.n_rebuilds;
    neigh_update(&s);
    assert_true(s.n_rebuilds == rebuilds); /* nothing moved */
    /* one grain moves by 0.6 skin > skin/2 */
    const int q = s.g.n_mobile / 2;
    s.g.x[q] += 0.6 * s.skin;
    neigh_update(&s);
    assert_true(s.n_rebuilds == rebuilds + 1);
    assert_true(s.g.x_build[q] == s.g.x[q]);
    assert_list_is_brute_force();
    /* a big jump somewhere else: the list follows */
    s.g.x[q] = 0.15;
    s.g.y[q] = 0.15;
    neigh_update(&s);
    assert_true(s.n_rebuilds == rebuilds + 2);
    assert_list_is_brute_force();
    /* fixed grains count too (rig plates are fixed grains moved by a stage) */
    s.g.x[s.g.n - 1] += 0.6 * s.skin;
    neigh_update(&s);
    assert_true(s.n_rebuilds == rebuilds + 3);
    assert_list_is_brute_force();
    sim_free(&s);
}

/* History carried by pair over a rebuild; a broken bond's pair joins with its handed-over force. */
static void test_history_and_broken_bond(void **state)
{
    (void)state;
    make_packing(300, 0.3, 41);
    for (int k = 0; k < s.c.n; k++) s.c.ft[k] = 1e-3 * s.c.i[k] + 1e-7 * s.c.j[k]; /* a tag per pair */
    /* break one bond between two mobile grains whose centres are within reach */
    int kb = -1;
    for (int k = 0; k < s.b.n && kb < 0; k++) {
        const int i = s.b.i[k], j = s.b.j[k];
        const double L = hypot(s.g.x[j] - s.g.x[i], s.g.y[j] - s.g.y[i]);
        if (j < s.g.n_mobile && L < s.g.r[i] + s.g.r[j]) kb = k; /* mobile, overlapping */
    }
    assert_true(kb >= 0);
    const int bi = s.b.i[kb], bj = s.b.j[kb];
    assert_true(tu_contact_of(&s, bi, bj) < 0);
    s.b.cfs[kb] = 0.0123;
    s.t = 0.5;
    bond_break(&s, kb, BREAK_SHEAR); /* the contact goes on with cfs, capped at mu k_n overlap */
    const double handed = s.b.cfs[kb];
    assert_true(handed > 0.0);
    assert_int_equal(s.need_rebuild, 1);
    /* move a little (below skin/2) so that some pairs leave and some join */
    for (int k = 0; k < s.g.n_mobile; k++) s.g.x[k] += urand(-0.4, 0.4) * s.skin;
    const int n_old = s.c.n;
    int *old_i = malloc((size_t)n_old * sizeof(int)), *old_j = malloc((size_t)n_old * sizeof(int));
    assert_non_null(old_i);
    assert_non_null(old_j);
    memcpy(old_i, s.c.i, (size_t)n_old * sizeof(int));
    memcpy(old_j, s.c.j, (size_t)n_old * sizeof(int));
    const long rebuilds = s.n_rebuilds;
    neigh_update(&s);
    assert_true(s.n_rebuilds == rebuilds + 1); /* the broken bond alone forces it */
    assert_int_equal(s.need_rebuild, 0);
    assert_list_is_brute_force();
    int kept = 0;
    for (int k = 0; k < s.c.n; k++) {
        const int i = s.c.i[k], j = s.c.j[k];
        int was = 0;
        for (int o = 0; o < n_old; o++) if (old_i[o] == i && old_j[o] == j) { was = 1; break; }
        if (i == bi && j == bj) assert_true(s.c.ft[k] == handed);
        else if (was) { assert_true(s.c.ft[k] == 1e-3 * i + 1e-7 * j); kept++; }
        else assert_true(s.c.ft[k] == 0.0);
    }
    assert_true(kept > 0);
    assert_true(tu_contact_of(&s, bi, bj) >= 0);
    assert_int_equal(s.b.handover[kb], 0);
    free(old_i);
    free(old_j);
    sim_free(&s);
}

/* 80 grains within a 2 cm square: every pair is a potential contact, up to
 * 79 partners per grain against the initial scratch capacity of 8. */
static void test_dense_cluster_overflow(void **state)
{
    (void)state;
    make_packing(80, 0.02, 51);
    assert_true(s.c.tmp_cap > 8);
    const int n = assert_list_is_brute_force();
    int most = 0;
    for (int g = 0; g < s.g.n; g++) most = s.c.first[g + 1] - s.c.first[g] > most ? s.c.first[g + 1] - s.c.first[g] : most;
    print_message("    dense cluster: %d pairs, up to %d partners j > i per grain, scratch grew to %d\n", n, most,
                  s.c.tmp_cap);
    assert_true(most > 40);
    sim_free(&s);
}

static int teardown(void **state)
{
    (void)state;
    sim_free(&s);
    return 0;
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_teardown(test_rebuild_matches_brute_force, teardown),
        cmocka_unit_test_teardown(test_rebuild_in_parallel, teardown),
        cmocka_unit_test_teardown(test_verlet_guarantee, teardown),
        cmocka_unit_test_teardown(test_verlet_worst_case, teardown),
        cmocka_unit_test_teardown(test_large_move_rebuilds, teardown),
        cmocka_unit_test_teardown(test_history_and_broken_bond, teardown),
        cmocka_unit_test_teardown(test_dense_cluster_overflow, teardown),
    };
    return cmocka_run_group_tests_name("neigh", tests, NULL, NULL);
}
