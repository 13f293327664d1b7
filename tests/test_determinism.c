/* test_determinism.c -- the result does not depend on the number of threads.
 *
 * Verifies, in-process against the library, that a short propagation saw
 * test run with 1 and with 2 OpenMP threads gives bitwise identical states:
 * grain positions, rotations, velocities and angular velocities, every bond
 * history (fn, fs, mom, cfs, intact, mode, t_break), the contact list and its
 * tangential histories, and the break log (s.b.log, n_log).  The scene is
 * built exactly as src/main.c does (params_defaults, overrides, params_check,
 * run_prepare, run_settle) and stepped exactly as run_pst's loop does (one
 * parallel region, team-wide stop decision in `omp single`).  A weak layer
 * with weak bonds (weak_layer.compressive_strength = 150 Pa) collapses
 * under the saw, so breakage and contacts are exercised; both saw modes
 * (blade and cut) are checked.
 *
 * The same comparison also covers what else must not change the bits: the
 * kernel path (scalar, AVX2, AVX-512 vector code: src/core/simd.h), and the
 * step loop of run_until (steps nobody observes fused into one grain pass,
 * src/run/step.c) with the team switching between 1 and 2 threads every 7
 * steps (SNOWDEM_TEAM=alternate, src/core/team.c) against step_once on 1 thread.
 *
 * A watchdog (alarm) ends the binary with a message if one test takes longer
 * than $SNOWDEM_TEST_TIMEOUT seconds (default 120): a team of threads that
 * meets different work-sharing constructs deadlocks instead of failing.
 * Under valgrind, set OMP_WAIT_POLICY=passive (spinning threads are very
 * slow there) and a larger timeout if needed.
 */
#include "testutil.h"

#include "params.h"
#include "run.h"
#include "scene.h"
#include "sim.h"
#include "simd.h"
#include "step.h"

#include <signal.h>
#include <unistd.h>

#ifdef _OPENMP
#include <omp.h>
#endif

#define N_STEPS 3000L
#define N_STEPS_LOOP 1500L /* a step of each segment runs barriers of a new team: short */
#define ERRLEN 2048

/* Two states compared directly; zeroed before every build. */
static Sim g_sims[2];

/* How build_and_run steps: step_once in a parallel region, or the run loop. */
enum { BY_STEP_ONCE, BY_STEP_RUN };

/* The PST scene of main.c with a short column, built into s (zeroed). */
static void build_and_run_by(Sim *s, int threads, int saw_mode, int how, long n_steps)
{
    char err[ERRLEN] = "";
    memset(s, 0, sizeof *s);
#ifdef _OPENMP
    omp_set_num_threads(threads);
    s->threads = omp_get_max_threads();
    assert_int_equal(s->threads, threads);
#else
    (void)threads;
    s->threads = 1;
#endif
    Params *p = &s->p;
    params_defaults(p);
    p->geometry_column_length = 0.6;
    p->slab_thickness = 0.1;
    p->saw_start_x = -0.01;
    p->saw_speed = 2;
    p->saw_mode = saw_mode;
    p->weak_layer_compressive_strength = 150;
    p->run_settle_time = 0.005;
    p->output_plots = 0;
    int status = params_check(p, err, sizeof err);
    if (status) print_error("params_check: %s\n", err);
    assert_int_equal(status, 0);
    TimestepReport tr;
    status = run_prepare(s, &tr, err, sizeof err);
    if (status) print_error("run_prepare: %s\n", err);
    assert_int_equal(status, 0);
    run_settle(s);
    if (how == BY_STEP_RUN) {
        s->threads = threads; /* the scene is below run_team_size's threshold */
        step_run(s, INFINITY, n_steps, NULL, NULL);
        return;
    }

    /* the loop of run_pst, without outputs */
    int stop = 0;
#pragma omp parallel shared(stop)
    for (long k = 0;; k++) {
#pragma omp single
        stop = k >= n_steps || run_interrupted; /* one decision for the whole team */
        if (stop) break;
        step_once(s);
    }
}

static void build_and_run(Sim *s, int threads, int saw_mode) { build_and_run_by(s, threads, saw_mode, BY_STEP_ONCE, N_STEPS); }

/* Bitwise equality of two arrays, naming the array and the first index that differs. */
#define SAME_ARRAY(name, a, b, n) same_array_((name), (a), (b), sizeof *(a), (size_t)(n), __FILE__, __LINE__)

static void same_array_(const char *name, const void *a, const void *b, size_t size, size_t n,
                        const char *file, int line)
{
    if (n == 0) return;
    if (!a || !b) {
        print_error("%s: array missing (%p, %p)\n", name, a, b);
        _fail(file, line);
    }
    if (memcmp(a, b, size * n) == 0) return;
    for (size_t k = 0; k < n; k++) {
        if (memcmp((const char *)a + k * size, (const char *)b + k * size, size) != 0) {
            print_error("%s differs between 1 and 2 threads at index %zu of %zu\n", name, k, n);
            break;
        }
    }
    _fail(file, line);
}

/* Break events are compared field by field: the struct has padding bytes
 * whose contents are unspecified. */
static void same_log(const Bonds *a, const Bonds *b)
{
    assert_int_equal(a->n_log, b->n_log);
    for (int k = 0; k < a->n_log; k++) {
        const BreakEvent *ea = &a->log[k], *eb = &b->log[k];
        int same = memcmp(&ea->t, &eb->t, sizeof ea->t) == 0 && memcmp(&ea->x, &eb->x, sizeof ea->x) == 0 &&
                   memcmp(&ea->y, &eb->y, sizeof ea->y) == 0 && ea->bond == eb->bond && ea->i == eb->i &&
                   ea->j == eb->j && ea->mode == eb->mode && ea->kind == eb->kind;
        if (!same) {
            print_error("break log entry %d differs: bond %d (t = %.17g) vs bond %d (t = %.17g)\n", k,
                        ea->bond, ea->t, eb->bond, eb->t);
            fail();
        }
    }
}

static void compare_states(const Sim *a, const Sim *b)
{
    assert_int_equal(a->step, b->step);
    assert_memory_equal(&a->t, &b->t, sizeof a->t);
    assert_memory_equal(&a->dt, &b->dt, sizeof a->dt);

    const Grains *ga = &a->g, *gb = &b->g;
    assert_int_equal(ga->n, gb->n);
    assert_int_equal(ga->n_mobile, gb->n_mobile);
    SAME_ARRAY("grain x", ga->x, gb->x, ga->n);
    SAME_ARRAY("grain y", ga->y, gb->y, ga->n);
    SAME_ARRAY("grain vx", ga->vx, gb->vx, ga->n);
    SAME_ARRAY("grain vy", ga->vy, gb->vy, ga->n);
    SAME_ARRAY("grain th", ga->th, gb->th, ga->n);
    SAME_ARRAY("grain om", ga->om, gb->om, ga->n);
    SAME_ARRAY("grain fx", ga->fx, gb->fx, ga->n);
    SAME_ARRAY("grain fy", ga->fy, gb->fy, ga->n);
    SAME_ARRAY("grain tq", ga->tq, gb->tq, ga->n);

    const Bonds *ba = &a->b, *bb = &b->b;
    assert_int_equal(ba->n, bb->n);
    assert_int_equal(ba->n_stable, bb->n_stable);
    SAME_ARRAY("bond i", ba->i, bb->i, ba->n);
    SAME_ARRAY("bond j", ba->j, bb->j, ba->n);
    SAME_ARRAY("bond fn", ba->fn, bb->fn, ba->n);
    SAME_ARRAY("bond fs", ba->fs, bb->fs, ba->n);
    SAME_ARRAY("bond mom", ba->mom, bb->mom, ba->n);
    SAME_ARRAY("bond cfs", ba->cfs, bb->cfs, ba->n);
    SAME_ARRAY("bond intact", ba->intact, bb->intact, ba->n);
    SAME_ARRAY("bond mode", ba->mode, bb->mode, ba->n);
    SAME_ARRAY("bond t_break", ba->t_break, bb->t_break, ba->n);
    for (int k = 0; k < N_BOND_KINDS; k++) assert_int_equal(ba->n_broken[k], bb->n_broken[k]);
    same_log(ba, bb);

    const Contacts *ca = &a->c, *cb = &b->c;
    assert_int_equal(ca->n, cb->n);
    SAME_ARRAY("contact i", ca->i, cb->i, ca->n);
    SAME_ARRAY("contact j", ca->j, cb->j, ca->n);
    SAME_ARRAY("contact ft", ca->ft, cb->ft, ca->n);

    assert_memory_equal(&a->saw.x_tip, &b->saw.x_tip, sizeof a->saw.x_tip);
    assert_memory_equal(&a->saw.fx_total, &b->saw.fx_total, sizeof a->saw.fx_total);
}

/* Steps, breaks and rebuilds of both runs, printed when they disagree. */
static void report_counts(const Sim *a, const Sim *b)
{
    if (a->step == b->step && a->b.n_log == b->b.n_log && a->n_rebuilds == b->n_rebuilds) return;
    print_error("1 thread: %ld steps, %d breaks, %ld rebuilds, %d contacts; "
                "2 threads: %ld steps, %d breaks, %ld rebuilds, %d contacts\n",
                a->step, a->b.n_log, a->n_rebuilds, a->c.n, b->step, b->b.n_log, b->n_rebuilds, b->c.n);
}

/* One run with 1 thread, then N_TWO runs with 2 threads, each compared with
 * it (a race shows up in some runs only). */
#define N_TWO 2

static void check_mode(int saw_mode)
{
    Sim *one = &g_sims[0], *two = &g_sims[1];
    build_and_run(one, 1, saw_mode);
    assert_true(one->step >= N_STEPS);
    /* the run exercises breakage and contacts */
    if (one->b.n_log == 0) print_error("no bond broke in %ld steps\n", N_STEPS);
    assert_true(one->b.n_log > 0);
    assert_true(one->b.n_broken[BOND_WL] > 0);
    assert_true(one->c.n > 0);
    for (int r = 0; r < N_TWO; r++) {
        build_and_run(two, 2, saw_mode);
        report_counts(one, two);
        compare_states(one, two);
        sim_free(two);
        memset(two, 0, sizeof *two);
    }
    sim_free(one);
    memset(one, 0, sizeof *one);
}

static void test_threads_blade(void **state)
{
    (void)state;
    check_mode(SAW_BLADE);
}

/* This test found a race: neigh_update() read s->need_rebuild after its
 * `omp for` barrier while saw_cut(), the next stage, could already set it in
 * an `omp single`, so one thread rebuilt and the other did not.  The decision
 * is now taken once in an `omp single` (src/neigh/neigh.c). */
static void test_threads_cut(void **state)
{
    (void)state;
    check_mode(SAW_CUT);
}

/* Every kernel path this CPU runs against the scalar one (1 thread). */
static void test_kernel_paths(void **state)
{
    (void)state;
    Sim *ref = &g_sims[0], *other = &g_sims[1];
    const int path = simd_path();
    assert_true(simd_set_path(SIMD_SCALAR));
    build_and_run(ref, 1, SAW_BLADE);
    for (int p = SIMD_SCALAR + 1; p < N_SIMD_PATHS; p++) {
        if (!simd_set_path(p)) {
            print_message("    kernel path %s: not on this CPU, skipped\n", simd_path_name(p));
            continue;
        }
        build_and_run(other, 1, SAW_BLADE);
        print_message("    kernel path %s (%d lanes) = scalar: %ld steps, %d breaks\n", simd_path_name(p),
                      simd_lanes(p), other->step, other->b.n_log);
        report_counts(ref, other);
        compare_states(ref, other);
        sim_free(other);
        memset(other, 0, sizeof *other);
    }
    assert_true(simd_set_path(path));
}

/* The run loop (fused steps) with a team that changes size every 7 steps,
 * against step_once on 1 thread; energy accounting on, both saw modes. */
static void test_step_loop_team(void **state)
{
    (void)state;
    Sim *one = &g_sims[0], *loop = &g_sims[1];
    setenv("SNOWDEM_TEAM", "alternate", 1);
    for (int mode = SAW_BLADE; mode <= SAW_CUT; mode++) {
        build_and_run_by(one, 1, mode, BY_STEP_ONCE, N_STEPS_LOOP);
        build_and_run_by(loop, 2, mode, BY_STEP_RUN, N_STEPS_LOOP);
        print_message("    saw mode %d: step loop, team of 1/2 threads switched every 7 steps = step_once on 1 "
                      "thread: %ld steps, %d breaks, %ld team segments\n", mode, loop->step, loop->b.n_log,
                      loop->team.segments);
        assert_true(loop->team.segments > N_STEPS_LOOP / 7 && loop->team.segments_multi > 0);
        report_counts(one, loop);
        compare_states(one, loop);
        for (int k = 0; k < 2; k++) {
            sim_free(&g_sims[k]);
            memset(&g_sims[k], 0, sizeof g_sims[k]);
        }
    }
    unsetenv("SNOWDEM_TEAM");
}

/* ---- watchdog --------------------------------------------------------------- */

static char g_timeout_msg[256];
static unsigned g_timeout_s = 120;

static void on_alarm(int sig)
{
    (void)sig;
    ssize_t w = write(2, g_timeout_msg, strlen(g_timeout_msg));
    (void)w;
    _exit(1);
}

static int setup(void **state)
{
    const char *name = *state ? (const char *)*state : "a test";
    snprintf(g_timeout_msg, sizeof g_timeout_msg,
             "\ntest_determinism: %s did not finish within %u s: the threads are probably "
             "deadlocked (work-sharing constructs met in different orders)\n", name, g_timeout_s);
    *state = NULL;
    signal(SIGALRM, on_alarm);
    alarm(g_timeout_s);
    return 0;
}

/* Releases whatever a failed test left allocated. */
static int teardown(void **state)
{
    (void)state;
    alarm(0);
    for (int k = 0; k < 2; k++) sim_free(&g_sims[k]);
    memset(g_sims, 0, sizeof g_sims);
    return 0;
}

int main(void)
{
    const char *t = getenv("SNOWDEM_TEST_TIMEOUT");
    if (t && atoi(t) > 0) g_timeout_s = (unsigned)atoi(t);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_prestate_setup_teardown(test_threads_blade, setup, teardown, "test_threads_blade"),
        cmocka_unit_test_prestate_setup_teardown(test_threads_cut, setup, teardown, "test_threads_cut"),
        cmocka_unit_test_prestate_setup_teardown(test_kernel_paths, setup, teardown, "test_kernel_paths"),
        cmocka_unit_test_prestate_setup_teardown(test_step_loop_team, setup, teardown, "test_step_loop_team"),
    };
    return cmocka_run_group_tests_name("determinism", tests, NULL, NULL);
}
