/* test_determinism.c -- the result does not depend on the number of threads.
 *
 * Verifies, in-process against the library, that a PST run through the real
 * run loop (run_prepare, then run_pst: run_settle and run_until with every
 * analysis named and the energy accounting on) gives the same outputs with 1
 * and with 2 OpenMP threads:
 *   - every file the run writes, byte for byte (summary.json without the
 *     members that measure the run rather than the model: wall times, the
 *     rate, the stage timers and the thread count);
 *   - the final state bitwise: grain positions, rotations, velocities and
 *     forces, every bond history (fn, fs, mom, cfs, intact, mode, t_break,
 *     the dissipation sums), the contact list with its tangential histories
 *     and dissipation, the break log, the saw and the energy accounts.
 * The scene is the default PST on a 4.2 m column under a 0.4 m slab: 4690
 * mobile grains, above the 1000 below which run_team_size keeps one thread
 * (src/run/drive.c), so the 2-thread runs really share the work (asserted).
 * Its weak layer (compressive_strength = 0.3 x the slab load) fails at once,
 * so breakage, contacts and the stress maps are exercised; both saw modes
 * (blade and cut) are checked.  About 3 s on an idle 2-core machine.
 *
 * Below 1000 mobile grains the run keeps one thread, settling and energy
 * sums included (README "Threads"): a small PST run with 2 threads allowed
 * leaves the process with its one thread (libgomp starts its workers at the
 * first team of two and keeps them), checked first, before any team forms.
 *
 * The same comparisons cover what else must not change the bits: the kernel
 * path (scalar, AVX2 and AVX-512 vector code, src/core/simd.h) against the
 * widest one, and a team that switches between 1 and 2 threads every 7
 * steps (SNOWDEM_TEAM=alternate, src/engine/schedule.c), which also mixes the
 * step loop's fused and unfused steps (src/engine/step.c), against 1 thread.
 * The alternating team also splits the work unevenly, 30/70 and 70/30 by
 * turns (the cuts of team.h that balance a slow core), which must not
 * change the bits either.
 *
 * A watchdog (alarm) ends the binary with a message if one test takes longer
 * than $SNOWDEM_TEST_TIMEOUT seconds (default 600, well over 10x the idle
 * time): a team of threads that meets different work-sharing constructs
 * deadlocks instead of failing.
 */
#include "testutil.h"

#include "io/jsonio.h"

#include "fsutil.h"
#include "core/ompwait.h"
#include "core/params.h"
#include "core/sim.h"
#include "core/simd.h"
#include "run/run.h"
#include "scene/scene.h"

#include <signal.h>
#include <unistd.h>

#ifdef _OPENMP
#include <omp.h>
#endif

#define ERRLEN 2048
#define MIN_PARALLEL_GRAINS 1000 /* RUN_PARALLEL_MIN_GRAINS of src/run/drive.c */

/* Two states compared directly; zeroed before every build. */
static Sim g_sims[2];
static char *g_dir; /* mkdtemp directory: one output directory per run */

/* Overrides of the defaults: the big short scene described at the top. */
static const char *const SCENE_SETS[] = {
    "geometry.column_length=4.2", "slab.thickness=0.4",     "saw.start_x=-0.01",
    "run.settle_time=0.005",      "run.t_end=0.03",         "run.dt_factor=0.5",
    "analysis.energy=on",         "output.plots=off",       "output.vtk_times=0.02",
    "output.snapshot_times=0.02",
};

/* The PST of main.c's `pst run` with the overrides, run with `threads`
 * threads into g_dir/NAME; the state is left in s for comparison. */
static void build_and_run(Sim *s, int threads, int saw_mode, const char *name, char *out, size_t out_len)
{
    char err[ERRLEN] = "";
    memset(s, 0, sizeof *s);
#ifdef _OPENMP
    omp_set_num_threads(threads);
#endif
    Params *p = &s->p;
    params_defaults(p);
    for (size_t k = 0; k < sizeof SCENE_SETS / sizeof SCENE_SETS[0]; k++)
        if (params_set(p, SCENE_SETS[k], err, sizeof err)) fail_msg("%s: %s", SCENE_SETS[k], err);
    p->saw_mode = saw_mode;
    p->weak_layer_compressive_strength = 0.3 * p->slab_density * G_ACCEL * p->slab_thickness;
    int status = params_check(p, err, sizeof err);
    if (status) print_error("params_check: %s\n", err);
    assert_int_equal(status, 0);
    TimestepReport tr;
    status = run_prepare(s, &tr, err, sizeof err);
    if (status) print_error("run_prepare: %s\n", err);
    assert_int_equal(status, 0);
    assert_true(s->g.n_mobile >= MIN_PARALLEL_GRAINS);
#ifdef _OPENMP
    assert_int_equal(run_team_size(s), threads); /* the run loop's team */
#endif
    snprintf(out, out_len, "%s/%s", g_dir, name);
    assert_int_equal(mkdir(out, 0700), 0);
    RunOptions opt = {"determinism", out, 0, 0.0};
    assert_int_equal(run_pst(s, &tr, &opt), 0);
}

/* ---- the final state ---------------------------------------------------------- */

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

#define SAME_VALUE(a, b) assert_memory_equal(&(a), &(b), sizeof(a))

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
    SAME_VALUE(a->t, b->t);
    SAME_VALUE(a->dt, b->dt);
    assert_int_equal(a->n_rebuilds, b->n_rebuilds);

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
    SAME_ARRAY("bond diss", ba->diss, bb->diss, ba->n);
    for (int k = 0; k < N_BOND_KINDS; k++) assert_int_equal(ba->n_broken[k], bb->n_broken[k]);
    same_log(ba, bb);

    const Contacts *ca = &a->c, *cb = &b->c;
    assert_int_equal(ca->n, cb->n);
    SAME_ARRAY("contact i", ca->i, cb->i, ca->n);
    SAME_ARRAY("contact j", ca->j, cb->j, ca->n);
    SAME_ARRAY("contact ft", ca->ft, cb->ft, ca->n);
    SAME_ARRAY("contact diss", ca->diss, cb->diss, ca->n);

    SAME_VALUE(a->saw.x_tip, b->saw.x_tip);
    SAME_VALUE(a->saw.fx_total, b->saw.fx_total);
    SAME_VALUE(a->saw.work, b->saw.work);
    SAME_VALUE(a->saw.diss, b->saw.diss);
    SAME_VALUE(a->energy.e0, b->energy.e0);
    SAME_VALUE(a->energy.broken, b->energy.broken);
    SAME_VALUE(a->energy.contacts_folded, b->energy.contacts_folded);
}

/* ---- the output files --------------------------------------------------------- */

/* Top-level summary.json members that measure the run, not the model
 * (parameters.run.threads, deeper, stays); "team" is what the team did, by
 * the wall clock (src/engine/schedule.h), "kernel_path" the vector code used. */
static const char *const RUN_MEASURES[] = {"wall_time_s", "settle_wall_time_s", "particle_steps_per_second", "threads",
                                           "timers_s", "team", "kernel_path"};
#define N_RUN_MEASURES ((int)(sizeof RUN_MEASURES / sizeof RUN_MEASURES[0]))

/* The summary as a JSON document without the members that measure the run;
 * how many it had goes to *dropped. */
static json_t *summary_model(const char *text, int *dropped)
{
    char err[256];
    json_t *doc = ji_loads(text, "summary.json", err, sizeof err);
    if (!doc) fail_msg("%s", err);
    *dropped = 0;
    for (size_t k = 0; k < sizeof RUN_MEASURES / sizeof RUN_MEASURES[0]; k++)
        *dropped += json_object_del(doc, RUN_MEASURES[k]) == 0;
    return doc;
}

/* Sorted names of the files in dir. */
typedef struct {
    int n;
    char name[128][64];
} FileList;

static int by_name(const void *a, const void *b) { return strcmp(a, b); }

static void list_files(const char *dir, FileList *l)
{
    DIR *d = opendir(dir);
    assert_non_null(d);
    l->n = 0;
    struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        if (e->d_name[0] == '.') continue;
        const size_t len = strlen(e->d_name);
        assert_true(l->n < 128 && len < sizeof l->name[0]);
        memcpy(l->name[l->n++], e->d_name, len + 1);
    }
    closedir(d);
    qsort(l->name, (size_t)l->n, sizeof l->name[0], by_name);
}

static int has_file(const FileList *l, const char *name)
{
    return bsearch(name, l->name, (size_t)l->n, sizeof l->name[0], by_name) != NULL;
}

/* Every file of dir_a equals its namesake in dir_b, and both hold the same names. */
static void compare_outputs(const char *dir_a, const char *dir_b)
{
    static FileList la, lb;
    list_files(dir_a, &la);
    list_files(dir_b, &lb);
    assert_int_equal(la.n, lb.n);
    /* the run wrote what its analyses and outputs name */
    static const char *const expected[] = {"summary.json", "timeseries.csv", "markers.csv", "breaks.csv", "analysis.csv",
                                           "stress_0.020.csv", "snap_0.020.csv", "grains_0.020.vtp", "bonds_0.020.vtp"};
    for (size_t k = 0; k < sizeof expected / sizeof expected[0]; k++) {
        if (!has_file(&la, expected[k])) print_error("%s/%s was not written\n", dir_a, expected[k]);
        assert_true(has_file(&la, expected[k]));
    }
    for (int k = 0; k < la.n; k++) {
        assert_string_equal(la.name[k], lb.name[k]);
        char pa[PATH_LEN + 80], pb[PATH_LEN + 80];
        snprintf(pa, sizeof pa, "%s/%s", dir_a, la.name[k]);
        snprintf(pb, sizeof pb, "%s/%s", dir_b, lb.name[k]);
        char *a = slurp_file(pa), *b = slurp_file(pb);
        assert_non_null(a);
        assert_non_null(b);
        if (!strcmp(la.name[k], "summary.json")) {
            /* every value but the run's measures, exactly (jansson compares the numbers as doubles) */
            int da, db;
            json_t *ja = summary_model(a, &da), *jb = summary_model(b, &db);
            assert_int_equal(da, N_RUN_MEASURES);
            assert_int_equal(db, N_RUN_MEASURES);
            if (!json_equal(ja, jb)) print_error("summary.json differs between 1 and 2 threads\n%s\n%s\n", a, b);
            assert_true(json_equal(ja, jb));
            json_decref(ja);
            json_decref(jb);
        } else {
            if (strcmp(a, b)) print_error("%s differs between 1 and 2 threads\n", la.name[k]);
            assert_string_equal(a, b);
        }
        free(a);
        free(b);
    }
    print_message("    %d output files identical\n", la.n);
}

/* ---- tests -------------------------------------------------------------------- */

/* other's run equals ref's (state and outputs); other is freed. */
static void same_run(const Sim *ref, const char *out_ref, Sim *other, const char *out)
{
    compare_states(ref, other);
    compare_outputs(out_ref, out);
    sim_free(other);
    memset(other, 0, sizeof *other);
}

/* One run with 1 thread, then N_TWO runs with 2 threads, each compared with
 * it (a race shows up in some runs only). */
#define N_TWO 2

static void check_mode(int saw_mode)
{
    Sim *one = &g_sims[0], *two = &g_sims[1];
    const char *mode = saw_mode == SAW_CUT ? "cut" : "blade";
    char name[64], out_one[PATH_LEN], out_two[PATH_LEN];
    snprintf(name, sizeof name, "%s_1", mode);
    build_and_run(one, 1, saw_mode, name, out_one, sizeof out_one);
    print_message("    %s: %d grains (%d mobile), %ld steps, %d breaks (%d weak layer), %d contacts\n", mode, one->g.n,
                  one->g.n_mobile, one->step, one->b.n_log, bonds_broken_weak_layer(&one->b), one->c.n);
    /* the run exercises breakage and contacts */
    assert_true(one->b.n_broken[BOND_WL] > 0);
    assert_true(one->c.n > 0);
    assert_true(one->energy.on);
    /* SNOWDEM_TEAM=fixed: both threads at every step (the adaptive team may
     * keep one thread for most of a run on a busy machine: 112 of 1985 steps
     * on two in one measured run), asserted from the run's team record */
    setenv("SNOWDEM_TEAM", "fixed", 1);
    for (int r = 0; r < N_TWO; r++) {
        snprintf(name, sizeof name, "%s_2_%d", mode, r);
        build_and_run(two, 2, saw_mode, name, out_two, sizeof out_two);
        print_message("    %s, 2 threads: %ld of %ld steps on two threads\n", name, two->team.steps_multi, two->team.steps);
        assert_true(two->team.steps > 0 && two->team.steps_multi == two->team.steps);
        same_run(one, out_one, two, out_two);
    }
    unsetenv("SNOWDEM_TEAM");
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

/* Every other kernel path this CPU runs, and a team switching size every 7
 * steps, against one thread on the widest path (blade mode). */
static void test_paths_and_team(void **state)
{
    (void)state;
    Sim *ref = &g_sims[0], *other = &g_sims[1];
    char out_ref[PATH_LEN], out[PATH_LEN], name[64];
    const int path = simd_path();
    build_and_run(ref, 1, SAW_BLADE, "path_ref", out_ref, sizeof out_ref);
    for (int p = SIMD_SCALAR; p < N_SIMD_PATHS; p++) {
        if (p == path) continue;
        if (!simd_set_path(p)) {
            print_message("    kernel path %s: not on this CPU\n", simd_path_name(p));
            continue;
        }
        snprintf(name, sizeof name, "path_%s", simd_path_name(p));
        build_and_run(other, 1, SAW_BLADE, name, out, sizeof out);
        assert_true(simd_set_path(path));
        print_message("    kernel path %s (%d doubles a vector) = %s:\n", simd_path_name(p), simd_lanes(p),
                      simd_path_name(path));
        same_run(ref, out_ref, other, out);
    }
    setenv("SNOWDEM_TEAM", "alternate", 1);
    build_and_run(other, 2, SAW_BLADE, "team_alternate", out, sizeof out);
    unsetenv("SNOWDEM_TEAM");
    print_message("    team switched between 1 and 2 threads %ld times (%ld of %ld steps on 2) = 1 thread:\n",
                  other->team.segments, other->team.steps_multi, other->team.steps);
    assert_true(other->team.segments > other->team.steps / 8 && other->team.steps_multi > 0);
    same_run(ref, out_ref, other, out);
    sim_free(ref);
    memset(ref, 0, sizeof *ref);
}

/* Threads of this process (entries of /proc/self/task). */
static int process_threads(void)
{
    DIR *d = opendir("/proc/self/task");
    assert_non_null(d);
    int n = 0;
    for (struct dirent *e; (e = readdir(d)) != NULL;) n += e->d_name[0] != '.';
    closedir(d);
    return n;
}

/* The default scene on a 0.6 m column (under 1000 mobile grains), settled
 * and run with 2 threads allowed: no second thread is ever started. */
static void test_small_scene_one_thread(void **state)
{
    (void)state;
#ifdef _OPENMP
    omp_set_num_threads(2);
#endif
    assert_int_equal(process_threads(), 1);
    Sim *s = &g_sims[0];
    memset(s, 0, sizeof *s);
    char err[ERRLEN] = "", out[PATH_LEN];
    params_defaults(&s->p);
    static const char *const sets[] = {"geometry.column_length=0.6", "run.settle_time=0.01", "run.t_end=0.005",
                                       "analysis.energy=on", "output.plots=off", "output.vtk_times=",
                                       "output.snapshot_times=0.004"};
    for (size_t k = 0; k < sizeof sets / sizeof sets[0]; k++)
        if (params_set(&s->p, sets[k], err, sizeof err)) fail_msg("%s: %s", sets[k], err);
    TimestepReport tr;
    if (run_prepare(s, &tr, err, sizeof err)) fail_msg("%s", err);
    assert_true(s->g.n_mobile < MIN_PARALLEL_GRAINS);
    assert_int_equal(run_team_size(s), 1);
    snprintf(out, sizeof out, "%s/small", g_dir);
    assert_int_equal(mkdir(out, 0700), 0);
    RunOptions opt = {"determinism", out, 0, 0.0};
    assert_int_equal(run_pst(s, &tr, &opt), 0);
    print_message("    %d mobile grains, %ld steps: %d thread(s) in the process\n", s->g.n_mobile, s->step, process_threads());
    assert_int_equal(process_threads(), 1);
    sim_free(s);
    memset(s, 0, sizeof *s);
}

/* The members of summary.json that measure the run are dropped, and only those. */
static void test_summary_filter(void **state)
{
    (void)state;
    const char *text = "{\"steps\": 12, \"wall_time_s\": 1.5, \"threads\": 2, \"timers_s\": {\"a\": 1},"
                       " \"parameters\": {\"threads\": 0}, \"settle_wall_time_s\": 0.1, \"particle_steps_per_second\": 3,"
                       " \"team\": {\"segments\": 4}, \"kernel_path\": \"avx512\"}";
    int dropped;
    json_t *doc = summary_model(text, &dropped), *want = json_loads("{\"steps\": 12, \"parameters\": {\"threads\": 0}}", 0, NULL);
    assert_int_equal(dropped, N_RUN_MEASURES);
    assert_true(json_equal(doc, want));
    json_decref(doc);
    json_decref(want);
}

/* ---- watchdog --------------------------------------------------------------- */

static char g_timeout_msg[256];
static unsigned g_timeout_s = 600;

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
             "\ntest_determinism: %s did not finish within %u s (over 10x its time on an idle machine): the "
             "threads are probably deadlocked (work-sharing constructs met in different orders)\n",
             name, g_timeout_s);
    *state = NULL;
    signal(SIGALRM, on_alarm);
    alarm(g_timeout_s);
    return 0;
}

/* Releases whatever a failed test left allocated. */
static int teardown(void **state)
{
    (void)state;
    unsetenv("SNOWDEM_TEAM");
    alarm(0);
    for (int k = 0; k < 2; k++) sim_free(&g_sims[k]);
    memset(g_sims, 0, sizeof g_sims);
    return 0;
}

int main(int argc, char **argv)
{
    (void)argc;
    ompwait_passive(argv); /* 2-thread teams on a machine that may be busy (ompwait.h) */
    const char *t = getenv("SNOWDEM_TEST_TIMEOUT");
    if (t && atoi(t) > 0) g_timeout_s = (unsigned)atoi(t);
    g_dir = make_temp_dir("determinism");
    if (!g_dir) return 1;
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_small_scene_one_thread), /* first: before any team of two */
        cmocka_unit_test(test_summary_filter),
        cmocka_unit_test_prestate_setup_teardown(test_threads_blade, setup, teardown, "test_threads_blade"),
        cmocka_unit_test_prestate_setup_teardown(test_threads_cut, setup, teardown, "test_threads_cut"),
        cmocka_unit_test_prestate_setup_teardown(test_paths_and_team, setup, teardown, "test_paths_and_team"),
    };
    const int failed = cmocka_run_group_tests_name("determinism", tests, NULL, NULL);
    if (!failed) remove_tree(g_dir);
    else fprintf(stderr, "test_determinism: outputs kept in %s\n", g_dir);
    return failed;
}
