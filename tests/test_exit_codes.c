/* test_exit_codes.c -- the exit-status contract of every pst subcommand
 * (README, pst --help): 0 done, 1 some runs failed (pst sweep), 2 bad input
 * (nothing written), 3 run-time failure, 130 interrupted.
 *
 * For each of run, resume, calibrate slab, calibrate weak-layer, calibrate
 * critical-length, critical-length, speed, sweep, advise, validate, and the
 * command word itself (--help, --list-keys, none, unknown), on tiny scenes:
 *   - 0 for a call that works;
 *   - 2 for bad input, with every unusable --out of issue 21 for each
 *     command that writes (an existing file, a path under a file, "",
 *     /proc/self, a 100 kB path, /, a non-empty directory that holds no
 *     output of the command): each refused before anything is written (the
 *     directory given is left as it was);
 *   - 3 for a run-time failure: the output files cannot be written (the
 *     child runs under RLIMIT_FSIZE of a few kilobytes, SIGXFSZ ignored, so
 *     a write fails as on a full disk); pst speed on tracks where no marker
 *     moved;
 *   - 1 for a sweep of which one run fails;
 *   - 130 for SIGINT: pst run and pst resume stopped deterministically
 *     after their first checkpoint (SNOWDEM_STOP_AT_CHECKPOINT), the longer
 *     commands (calibrate weak-layer, a sweep) signalled once they are
 *     under way.
 * About 25 s of CPU time.
 */
#include "testutil.h"

#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>

#define PATH_LEN 4096
#include "fsutil.h"
#include "child.h"

static char g_root[PATH_LEN - 128], g_pst[PATH_LEN], g_scene[PATH_LEN];
static char *g_dir;

/* A tiny complete run (about 0.1 s). */
#define TINY "--set", "geometry.column_length=0.3", "--set", "slab.thickness=0.04", "--set", "run.t_end=0.002", \
             "--set", "run.settle_time=0.001", "--set", "output.plots=off", "--set", "output.vtk_times=",           \
             "--set", "output.snapshot_times=", "--quiet", "--threads", "1"

static char *path_in(const char *name)
{
    static char buf[8][PATH_LEN + 64];
    static int k;
    k = (k + 1) % 8;
    snprintf(buf[k], sizeof buf[k], "%s/%s", g_dir, name);
    return buf[k];
}

/* prog args in g_dir; its exit status (stderr kept in *err when given). */
static int status_of(const char *const *args, char **err)
{
    Result r = run_child(g_pst, args, g_dir, 300.0, args[0]);
    const int st = r.status;
    if (err) *err = r.err, r.err = NULL;
    result_free(&r);
    return st;
}

#define EXPECT(want, ...) expect_status(want, __LINE__, ARGS(__VA_ARGS__))

static void expect_status(int want, int line, const char *const *args)
{
    char *err = NULL;
    const int st = status_of(args, &err);
    if (st != want) {
        print_error("line %d: pst", line);
        for (int k = 0; args[k]; k++) print_error(" %s", args[k]);
        print_error(": exit %d, expected %d\n%s\n", st, want, err ? err : "");
    }
    free(err);
    assert_int_equal(st, want);
}

/* prog args with writes limited to fsize bytes a file (a full disk). */
static int status_limited(const char *const *args, long fsize)
{
    const char *argv[64];
    int n = 0;
    argv[n++] = g_pst;
    for (int k = 0; args[k]; k++) argv[n++] = args[k];
    argv[n] = NULL;
    fflush(NULL);
    const pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        if (!freopen("/dev/null", "w", stdout) || !freopen("/dev/null", "w", stderr)) _exit(126);
        struct rlimit rl = { (rlim_t)fsize, (rlim_t)fsize };
        signal(SIGXFSZ, SIG_IGN); /* write() fails with EFBIG instead */
        if (setrlimit(RLIMIT_FSIZE, &rl) != 0) _exit(126);
        execv(g_pst, (char *const *)argv);
        _exit(127);
    }
    return wait_child(pid, 300.0, "a limited child");
}

/* prog args, sent SIGINT after delay_s (the command is under way by then). */
static int status_interrupted(const char *const *args, double delay_s)
{
    char o[PATH_LEN + 16], e[PATH_LEN + 16];
    snprintf(o, sizeof o, "%s/int.out", g_dir);
    snprintf(e, sizeof e, "%s/int.err", g_dir);
    const pid_t pid = spawn_child(g_pst, args, o, e);
    sleep_ms((long)(1000 * delay_s));
    kill(pid, SIGINT);
    return wait_child(pid, 300.0, "an interrupted child");
}

/* As status_interrupted, for a run with checkpoints: SIGINT once it has
 * stopped itself after its first checkpoint. */
static int status_stopped(const char *const *args)
{
    char o[PATH_LEN + 16], e[PATH_LEN + 16];
    snprintf(o, sizeof o, "%s/stop.out", g_dir);
    snprintf(e, sizeof e, "%s/stop.err", g_dir);
    setenv("SNOWDEM_STOP_AT_CHECKPOINT", "1", 1);
    const pid_t pid = spawn_child(g_pst, args, o, e);
    unsetenv("SNOWDEM_STOP_AT_CHECKPOINT");
    int w;
    assert_int_equal(waitpid(pid, &w, WUNTRACED), pid);
    if (!WIFSTOPPED(w)) fail_msg("the run ended (status %d) before its first checkpoint", decode_status(w));
    kill(pid, SIGINT);
    kill(pid, SIGCONT);
    return wait_child(pid, 300.0, "a stopped run");
}

/* ---- unusable output directories ------------------------------------------------ */

static char g_file[PATH_LEN + 64], g_under[PATH_LEN + 64], g_stranger[PATH_LEN + 64], g_long[100001];

static void make_bad_outs(void)
{
    snprintf(g_file, sizeof g_file, "%s/a_file", g_dir);
    FILE *f = fopen(g_file, "w");
    assert_non_null(f);
    fputs("not a directory\n", f);
    fclose(f);
    snprintf(g_under, sizeof g_under, "%s/a_file/run", g_dir);
    snprintf(g_stranger, sizeof g_stranger, "%s/stranger", g_dir);
    mkdir(g_stranger, 0700);
    f = fopen(path_in("stranger/notes.txt"), "w");
    assert_non_null(f);
    fputs("someone's notes\n", f);
    fclose(f);
    memset(g_long, 'd', sizeof g_long - 1);
    g_long[sizeof g_long - 1] = '\0';
}

/* The command `args` + --out BAD exits 2 for every unusable BAD, and the
 * stranger's directory keeps its one file. */
static void expect_bad_outs(const char *const *args)
{
    const char *bad[] = { g_file, g_under, "", "/proc/self", g_long, "/", g_stranger };
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        const char *argv[64];
        int n = 0;
        for (; args[n]; n++) argv[n] = args[n];
        argv[n++] = "--out";
        argv[n++] = bad[k];
        argv[n] = NULL;
        char *err = NULL;
        const int st = status_of(argv, &err);
        if (st != 2) print_error("pst %s --out %.60s: exit %d\n%s\n", args[0], bad[k], st, err);
        assert_int_equal(st, 2);
        tu_assert_contains(err, "--out");
        free(err);
    }
    char *text = slurp_file(g_file);
    assert_string_equal(text, "not a directory\n");
    free(text);
    int entries = 0;
    DIR *d = opendir(g_stranger);
    for (struct dirent *e; d && (e = readdir(d)) != NULL;) entries += e->d_name[0] != '.';
    if (d) closedir(d);
    assert_int_equal(entries, 1);
}

/* ---- the commands ------------------------------------------------------------------ */

static void test_command_word(void **state)
{
    (void)state;
    EXPECT(0, "--help");
    EXPECT(0, "--list-keys");
    EXPECT(2, "no-such-command");
    const char *none[] = { NULL };
    Result r = run_child(g_pst, none, g_dir, 60.0, "pst");
    assert_int_equal(r.status, 2);
    result_free(&r);
}

static void test_run(void **state)
{
    (void)state;
    EXPECT(0, "run", g_scene, "--out", path_in("run_ok"), TINY);
    EXPECT(0, "run", g_scene, "--out", path_in("run_ok"), TINY); /* its own directory again */
    EXPECT(2, "run", g_scene, "--out", path_in("run_bad"), TINY, "--set", "slab.density=2000");
    EXPECT(2, "run", path_in("no_such.ini"), "--out", path_in("run_bad"));
    EXPECT(2, "run", g_scene, "--bogus");
    assert_false(exists(path_in("run_bad")));
    expect_bad_outs(ARGS("run", g_scene, TINY));
    assert_int_equal(status_limited(ARGS("run", g_scene, "--out", path_in("run_full"), TINY), 4096), 3);
    assert_int_equal(status_stopped(ARGS("run", g_scene, "--out", path_in("run_int"), TINY, "--set", "run.t_end=0.02",
                                         "--checkpoint-every", "0.005")),
                     130);
}

static void test_resume(void **state)
{
    (void)state;
    const char *run = path_in("resume_run");
    assert_int_equal(status_stopped(ARGS("run", g_scene, "--out", run, TINY, "--set", "run.t_end=0.03", "--checkpoint-every",
                                         "0.005")),
                     130);
    /* interrupted again after its next checkpoint, then finished */
    assert_int_equal(status_stopped(ARGS("resume", run, "--quiet", "--threads", "1", "--checkpoint-every", "0.005")), 130);
    EXPECT(0, "resume", run, "--quiet", "--threads", "1");
    EXPECT(2, "resume", run, "--quiet"); /* finished: no checkpoint */
    EXPECT(2, "resume", path_in("no_such_run"));
    EXPECT(2, "resume", run, "--out", path_in("x"));
    /* a full disk while it resumes */
    const char *full = path_in("resume_full");
    assert_int_equal(status_stopped(ARGS("run", g_scene, "--out", full, TINY, "--set", "run.t_end=0.03", "--checkpoint-every",
                                         "0.005")),
                     130);
    assert_int_equal(status_limited(ARGS("resume", full, "--quiet", "--threads", "1"), 4096), 3);
}

static void test_calibrate(void **state)
{
    (void)state;
    EXPECT(0, "calibrate", "slab", g_scene, "--out", path_in("cal_slab"));
    EXPECT(2, "calibrate", "slab", g_scene, "--out", path_in("cal_bad"), "--set", "slab.density=-3");
    EXPECT(2, "calibrate", "sideways", g_scene);
    expect_bad_outs(ARGS("calibrate", "slab", g_scene));
    assert_int_equal(status_limited(ARGS("calibrate", "slab", g_scene, "--out", path_in("cal_full")), 2048), 3);
    EXPECT(0, "calibrate", "weak-layer", g_scene, "--out", path_in("cal_wl"), "--forms", "1");
    expect_bad_outs(ARGS("calibrate", "weak-layer", g_scene, "--forms", "1"));
    assert_int_equal(status_interrupted(ARGS("calibrate", "weak-layer", g_scene, "--out", path_in("cal_int")), 0.5), 130);
}

/* a scene whose crack runs from a saw stopped within its half column (a 10 cm
 * slab does not, with run.damping = 0.15: exit 3, no critical length) */
#define SMALL_PST "--set", "geometry.column_length=0.5", "--set", "run.settle_time=0.02"

static void test_critical_length(void **state)
{
    (void)state;
    EXPECT(0, "critical-length", g_scene, SMALL_PST);
    EXPECT(2, "critical-length", g_scene, "--tolerance", "0.1", SMALL_PST);
    EXPECT(2, "critical-length", path_in("no_such.ini"));
    EXPECT(0, "calibrate", "critical-length", g_scene, "--target", "0.1", "--tolerance", "0.5", SMALL_PST);
    EXPECT(2, "calibrate", "critical-length", g_scene, SMALL_PST); /* no --target */
    EXPECT(2, "calibrate", "critical-length", g_scene, "--target", "-1", SMALL_PST);
}

static void test_speed(void **state)
{
    (void)state;
    /* the tracks of the tiny run of test_run, or its own */
    const char *run = path_in("speed_run");
    EXPECT(0, "run", g_scene, "--out", run, TINY, "--set", "run.t_end=0.05", "--set", "saw.start_x=-0.01",
           "--set", "saw.speed=10", "--set", "weak_layer.compressive_strength=100");
    char markers[PATH_LEN + 64];
    snprintf(markers, sizeof markers, "%s/markers.csv", run);
    char *err = NULL;
    const int st = status_of(ARGS("speed", markers), &err);
    /* the layer collapses at once: a front to time, or (no marker moved) a run-time failure */
    if (st != 0 && st != 3) fail_msg("pst speed: exit %d\n%s", st, err);
    free(err);
    char *still = tu_write_temp(g_dir, "still.csv", "x_m,t_s,dy_m\n0.1,0,0\n0.1,0.01,0\n0.2,0,0\n0.2,0.01,0\n");
    EXPECT(3, "speed", still); /* no marker moved: no speed */
    free(still);
    /* a front at 10 m/s: each marker drops 2 cm at t = x / 10 */
    char moving_text[8192] = "x_m,t_s,dy_m\n";
    for (int m = 1; m <= 6; m++)
        for (int k = 0; k <= 40; k++) {
            const double x = 0.1 * m, t = 0.002 * k;
            char row[64];
            snprintf(row, sizeof row, "%.2f,%.3f,%.3f\n", x, t, t >= x / 10 ? 0.02 : 0.0);
            strncat(moving_text, row, sizeof moving_text - strlen(moving_text) - 1);
        }
    char *moving = tu_write_temp(g_dir, "moving.csv", moving_text);
    EXPECT(0, "speed", moving);
    free(moving);
    char *bad = tu_write_temp(g_dir, "bad.csv", "x_m,t_s\n0.1,0\n");
    EXPECT(2, "speed", bad);
    free(bad);
    EXPECT(2, "speed", path_in("no_such.csv"));
    EXPECT(2, "speed");
}

#define SWEEP_HEAD "[sweep]\nname = ec\nbase = params/pst_default.ini\n"
#define SWEEP_TINY                                                                                                   \
    "[set]\ngeometry.column_length = 0.3\nslab.thickness = 0.04\nrun.t_end = 0.002\nrun.settle_time = 0.001\n"     \
    "output.plots = off\noutput.vtk_times =\noutput.snapshot_times =\n"

static void test_sweep(void **state)
{
    (void)state;
    char *ok = tu_write_temp(g_dir, "ok.ini", SWEEP_HEAD SWEEP_TINY "[vary]\nslab.density = 200, 250\n");
    char *one_fails = tu_write_temp(g_dir, "fails.ini", SWEEP_HEAD SWEEP_TINY "[vary]\nslab.youngs_modulus = 2e5, 7.8e6\n");
    char *bad = tu_write_temp(g_dir, "bad.ini", SWEEP_HEAD "[vary]\nslab.density = 200, 250\n[vary]\nslab.density = 300\n");
    char *slow = tu_write_temp(g_dir, "slow.ini", SWEEP_HEAD "[set]\nrun.t_end = 0.3\noutput.plots = off\n"
                               "[vary]\nslab.density = 200, 210, 220, 230\n");
    char cwd[PATH_LEN];
    assert_non_null(getcwd(cwd, sizeof cwd));
    assert_int_equal(chdir(g_root), 0); /* base = params/pst_default.ini */
    EXPECT(0, "sweep", ok, "--out", path_in("sweep_ok"), "--jobs", "1");
    EXPECT(1, "sweep", one_fails, "--out", path_in("sweep_fails"), "--jobs", "1");
    EXPECT(2, "sweep", bad, "--out", path_in("sweep_bad"));
    EXPECT(2, "sweep", ok, "--jobs", "0", "--out", path_in("sweep_bad"));
    expect_bad_outs(ARGS("sweep", ok, "--jobs", "1"));
    /* its runs done, the sweep cannot write its own files: a run-time failure
     * (with the runs failing under the limit it would be 1) */
    EXPECT(0, "sweep", ok, "--out", path_in("sweep_full"), "--jobs", "1");
    assert_int_equal(status_limited(ARGS("sweep", ok, "--out", path_in("sweep_full"), "--jobs", "1"), 64), 3);
    assert_int_equal(status_limited(ARGS("sweep", ok, "--out", path_in("sweep_limit"), "--jobs", "1"), 1024), 1);
    assert_int_equal(status_interrupted(ARGS("sweep", slow, "--out", path_in("sweep_int"), "--jobs", "1"), 0.5), 130);
    assert_int_equal(chdir(cwd), 0);
    free(ok);
    free(one_fails);
    free(bad);
    free(slow);
}

static void test_advise_validate(void **state)
{
    (void)state;
    char table[PATH_LEN + 64], field[PATH_LEN + 64];
    snprintf(table, sizeof table, "%s/tests/data/advise_small.csv", g_root);
    snprintf(field, sizeof field, "%s/tests/data/field_small.csv", g_root);
    char *err = NULL;
    const int st = status_of(ARGS("advise", "--density", "200", "--thickness", "0.4", "--slope", "0", "--cut-length", "0.2",
                                  "--column-length", "1.5", "--table", table), &err);
    /* the small table answers or refuses this point; a refusal is a 2 */
    if (st != 0 && st != 2) fail_msg("pst advise: exit %d\n%s", st, err);
    free(err);
    EXPECT(2, "advise", "--density", "2000", "--thickness", "0.4", "--cut-length", "0.2", "--column-length", "1.5");
    EXPECT(2, "advise", "--bogus");
    EXPECT(2, "advise", "--caaml", path_in("no_such.xml"));
    expect_bad_outs(ARGS("advise", "--density", "200", "--thickness", "0.4", "--slope", "0", "--cut-length", "0.2",
                         "--column-length", "1.5", "--simulate"));
    EXPECT(0, "validate", field, "--table", table, "--out", path_in("val_ok"));
    EXPECT(2, "validate", path_in("no_such.csv"), "--table", table);
    expect_bad_outs(ARGS("validate", field, "--table", table));
    assert_int_equal(status_limited(ARGS("validate", field, "--table", table, "--out", path_in("val_full")), 256), 3);
}

int main(void)
{
    if (find_pst("test_exit_codes", 1, g_root, sizeof g_root, g_pst, sizeof g_pst)) return 1;
    snprintf(g_scene, sizeof g_scene, "%s/params/pst_default.ini", g_root);
    g_dir = make_temp_dir("exit-codes");
    if (!g_dir) return 1;
    make_bad_outs();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_command_word), cmocka_unit_test(test_run),   cmocka_unit_test(test_resume),
        cmocka_unit_test(test_calibrate),    cmocka_unit_test(test_critical_length), cmocka_unit_test(test_speed),
        cmocka_unit_test(test_sweep),        cmocka_unit_test(test_advise_validate),
    };
    const int failed = cmocka_run_group_tests_name("exit_codes", tests, NULL, NULL);
    remove_tree(g_dir);
    return failed;
}
