/* test_checkpoint.c -- exact checkpoint and restart (src/run/checkpoint.c).
 *
 * Covers:
 *   - every member of every struct the checkpoint walks (Sim, Grains, Bonds,
 *     Contacts, Saw, RunStreams, Insitu, Series, Points) is in its table:
 *     the listed members tile the struct (a new member that is not listed
 *     leaves a gap and fails here, naming the struct and the bytes);
 *   - bin/pst run --checkpoint-every killed (SIGKILL) after a checkpoint and
 *     `pst resume`d: every output file (summary.json less wall times,
 *     markers.csv, timeseries.csv, breaks.csv, analysis.csv, the VTK dumps
 *     and their .pvd, snapshots, stress maps, crack files) byte-identical to
 *     an uninterrupted run's, and the final states equal field by field
 *     (both runs keep a final checkpoint: SNOWDEM_KEEP_FINAL_CHECKPOINT);
 *   - the same after SIGINT (exit 130, a checkpoint at the stop), and with 2
 *     threads on a scene large enough to use them (L = 7 m);
 *   - refused with exit 2 and a message: no checkpoint, a truncated one, a
 *     corrupted one, one written by another build of pst.
 */
#include "testutil.h"

#include "io/jsonio.h"
#include "run/checkpoint.h"

#include <dirent.h>
#include <signal.h>
#include <stdint.h>
#include <sys/stat.h>
#include <unistd.h>

#define PATH_LEN 4096
#include "fsutil.h"
#include "child.h"

static char g_root[PATH_LEN - 128], g_pst[PATH_LEN], g_scene[PATH_LEN];
static char *g_dir;

/* A short PST whose saw reaches the weak layer early: bonds break and
 * contacts change after the checkpoints; VTK dumps and snapshots before and
 * after them. */
#define RUN_SETS                                                                                           \
    "--set", "run.settle_time=0.01", "--set", "run.t_end=0.05", "--set", "run.dt_factor=0.5", "--set",       \
        "saw.start_x=-0.01", "--set",                                                                        \
        "saw.speed=5", "--set", "output.plots=off", "--set", "output.vtk_times=0.005,0.02", "--set",        \
        "output.vtk_interval=0.02", "--set", "output.snapshot_times=0.005,0.02", "--quiet"

/* ---- layouts ------------------------------------------------------------------- */

static void test_every_member_listed(void **state)
{
    (void)state;
    static CheckpointLayout l[16];
    const int n = checkpoint_layouts(l, 16);
    assert_true(n >= 9);
    for (int k = 0; k < n; k++) {
        /* members in offset order, then no gap wider than alignment padding */
        CheckpointMember *m = l[k].member;
        for (int a = 1; a < l[k].n; a++)
            for (int z = a; z > 0 && m[z - 1].offset > m[z].offset; z--) {
                CheckpointMember t = m[z];
                m[z] = m[z - 1];
                m[z - 1] = t;
            }
        size_t end = 0;
        for (int q = 0; q < l[k].n; q++) {
            const size_t align = m[q].size < 8 ? m[q].size : 8;
            if (m[q].offset < end || m[q].offset - end >= align) {
                print_error("%s: bytes %zu .. %zu are not in the checkpoint table (before %s): a new member? list it "
                            "in src/run/checkpoint.c (saved, or rebuilt and by what)\n",
                            l[k].name, end, m[q].offset, m[q].name);
                fail();
            }
            end = m[q].offset + m[q].size;
        }
        if (l[k].size - end >= 8) {
            print_error("%s: its last %zu bytes are not in the checkpoint table\n", l[k].name, l[k].size - end);
            fail();
        }
    }
}

/* ---- runs ---------------------------------------------------------------------- */

static void set_keep(void) { setenv("SNOWDEM_KEEP_FINAL_CHECKPOINT", "1", 1); }

static void run_ok(const char *const *args, const char *what)
{
    Result r = run_child(g_pst, args, g_dir, 300.0, what);
    if (r.status != 0) print_error("%s: status %d: %s\n", what, r.status, r.err);
    assert_int_equal(r.status, 0);
    result_free(&r);
}

/* Starts `pst run` with checkpoints and stops it with sig once its first
 * checkpoint is written; returns its exit status. */
static int run_and_stop(const char *const *args, const char *out, int sig)
{
    char ck[PATH_LEN + 32], o[PATH_LEN + 16], e[PATH_LEN + 16];
    snprintf(ck, sizeof ck, "%s/checkpoint.bin", out);
    snprintf(o, sizeof o, "%s/stop.out", g_dir);
    snprintf(e, sizeof e, "%s/stop.err", g_dir);
    pid_t pid = spawn_child(g_pst, args, o, e);
    const double t0 = now_s();
    while (!exists(ck)) {
        int w;
        if (waitpid(pid, &w, WNOHANG) == pid) fail_msg("the run ended before its first checkpoint");
        if (now_s() - t0 > 300) {
            kill(pid, SIGKILL);
            fail_msg("no checkpoint within 300 s");
        }
        sleep_ms(5);
    }
    kill(pid, sig);
    const int status = wait_child(pid, 300.0, "the stopped run");
    unlink(o);
    unlink(e);
    return status;
}

/* summary.json of dir without its wall times (they may differ), and
 * without what the team did (team sizes follow the measured wall time). */
static json_t *summary_less_wall(const char *dir)
{
    char path[PATH_LEN + 32], err[1024];
    snprintf(path, sizeof path, "%s/summary.json", dir);
    json_t *doc = ji_load(path, err, sizeof err);
    if (!doc) fail_msg("%s", err);
    static const char *const wall[] = { "wall_time_s", "settle_wall_time_s", "particle_steps_per_second", "timers_s", "team" };
    for (size_t k = 0; k < sizeof wall / sizeof wall[0]; k++) assert_int_equal(json_object_del(doc, wall[k]), 0);
    return doc;
}

/* Every file of a in b, byte-identical (summary.json less wall times), and
 * the final states equal field by field. */
static void assert_same_run(const char *a, const char *b)
{
    DIR *d = opendir(a);
    assert_non_null(d);
    struct dirent *e;
    int files = 0;
    while ((e = readdir(d)) != NULL) {
        if (e->d_name[0] == '.' || !strcmp(e->d_name, "checkpoint.bin")) continue;
        char pa[PATH_LEN + 300], pb[PATH_LEN + 300];
        snprintf(pa, sizeof pa, "%s/%s", a, e->d_name);
        snprintf(pb, sizeof pb, "%s/%s", b, e->d_name);
        files++;
        if (!strcmp(e->d_name, "summary.json")) {
            json_t *ja = summary_less_wall(a), *jb = summary_less_wall(b);
            if (!json_equal(ja, jb)) fail_msg("summary.json differs (less wall times): %s", e->d_name);
            json_decref(ja);
            json_decref(jb);
            continue;
        }
        char *ta = slurp_file(pa), *tb = slurp_file(pb);
        if (!tb) fail_msg("%s is missing after the resume", pb);
        if (strcmp(ta, tb)) fail_msg("%s differs after the resume", e->d_name);
        free(ta);
        free(tb);
    }
    closedir(d);
    assert_true(files >= 15);
    char diff[512];
    /* wall times, and when the runs took checkpoints (not part of the simulated state) */
    static const char *const skip[] = { "sim.timer", "run.settle_wall", "run.wall_before", "run.checkpoint_every",
                                        "run.next_checkpoint", NULL };
    const int st = checkpoint_compare(a, b, skip, diff, sizeof diff);
    if (st) fail_msg("final states differ: %s", diff);
}

/* The uninterrupted run (ref, made once per thread count and length) against
 * one stopped by sig and resumed. */
static void kill_resume(const char *name, int sig, const char *threads, const char *length, const char *t_end)
{
    char ref[PATH_LEN], run[PATH_LEN], ref_summary[PATH_LEN + 32];
    snprintf(ref, sizeof ref, "%s/ref-%s-%s-%s", g_dir, threads, length, t_end);
    snprintf(run, sizeof run, "%s/%s-run", g_dir, name);
    snprintf(ref_summary, sizeof ref_summary, "%s/summary.json", ref);
    set_keep();
    if (!exists(ref_summary))
        run_ok(ARGS("run", g_scene, "--out", ref, "--threads", threads, RUN_SETS, "--set", length, "--set", t_end),
               "the reference run");
    const int st = run_and_stop(ARGS("run", g_scene, "--out", run, "--threads", threads, RUN_SETS, "--set", length,
                                     "--set", t_end,
                                     "--checkpoint-every", "0.005"), run, sig);
    assert_int_equal(st, sig == SIGINT ? 130 : 128 + SIGKILL);
    run_ok(ARGS("resume", run, "--threads", threads, "--quiet"), "pst resume");
    assert_same_run(ref, run);
    remove_tree(run);
}

static void test_kill_and_resume(void **state)
{
    (void)state;
    kill_resume("kill", SIGKILL, "1", "geometry.column_length=2", "run.t_end=0.05");
}

static void test_sigint_and_resume(void **state)
{
    (void)state;
    kill_resume("sigint", SIGINT, "1", "geometry.column_length=2", "run.t_end=0.05");
}

/* 4300 mobile grains: the run loop uses both threads (RUN_PARALLEL_MIN_GRAINS). */
static void test_two_threads(void **state)
{
    (void)state;
    kill_resume("threads2", SIGKILL, "2", "geometry.column_length=7", "run.t_end=0.025");
}

/* Frames at the run's events (src/run/frames.h): the copies of the state
 * kept before the onset (every 10 ms at 5 m/s), the onset frame and the end
 * frame across checkpoints every 5 ms. */
static void test_auto_frames(void **state)
{
    (void)state;
    kill_resume("auto", SIGKILL, "1", "output.snapshot_times=auto", "run.t_end=0.08");
}

/* ---- refusals ------------------------------------------------------------------- */

static void expect_refused(const char *prog, const char *dir, const char *frag)
{
    Result r = run_child(prog, ARGS("resume", dir, "--quiet"), g_dir, 60.0, "pst resume");
    if (r.status != 2 || !strstr(r.err, frag)) print_error("status %d, stderr: %s\n", r.status, r.err);
    assert_int_equal(r.status, 2);
    tu_assert_contains(r.err, frag);
    result_free(&r);
}

static void copy_file(const char *from, const char *to, long keep_bytes, long flip_at)
{
    FILE *in = fopen(from, "rb"), *out = fopen(to, "wb");
    assert_non_null(in);
    assert_non_null(out);
    int c;
    for (long k = 0; (c = fgetc(in)) != EOF && (keep_bytes < 0 || k < keep_bytes); k++)
        fputc(k == flip_at ? c ^ 0x40 : c, out);
    fclose(in);
    assert_int_equal(fclose(out), 0);
}

static void test_refusals(void **state)
{
    (void)state;
    char run[PATH_LEN], ck[PATH_LEN + 32], saved[PATH_LEN + 32], other[PATH_LEN + 32];
    snprintf(run, sizeof run, "%s/refused", g_dir);
    expect_refused(g_pst, run, "no checkpoint to resume");
    unsetenv("SNOWDEM_KEEP_FINAL_CHECKPOINT");
    const int st = run_and_stop(ARGS("run", g_scene, "--out", run, RUN_SETS, "--checkpoint-every", "0.005"), run, SIGINT);
    assert_int_equal(st, 130);
    snprintf(ck, sizeof ck, "%s/checkpoint.bin", run);
    snprintf(saved, sizeof saved, "%s/saved.bin", g_dir);
    copy_file(ck, saved, -1, -1);
    struct stat sb;
    assert_int_equal(stat(saved, &sb), 0);
    copy_file(saved, ck, (long)sb.st_size / 2, -1);
    expect_refused(g_pst, run, "truncated");
    copy_file(saved, ck, -1, (long)sb.st_size - 100);
    expect_refused(g_pst, run, "corrupted");
    copy_file(saved, ck, -1, 3);
    expect_refused(g_pst, run, "not a snowdem checkpoint");
    /* another build: the same program with one more byte */
    snprintf(other, sizeof other, "%s/pst-other", g_dir);
    copy_file(g_pst, other, -1, -1);
    FILE *f = fopen(other, "ab");
    assert_non_null(f);
    fputc(0, f);
    fclose(f);
    assert_int_equal(chmod(other, 0755), 0);
    copy_file(saved, ck, -1, -1);
    expect_refused(other, run, "written by another build of pst");
    unlink(other);
    unlink(saved);
    remove_tree(run);
}

int main(void)
{
    if (find_pst("test_checkpoint", 1, g_root, sizeof g_root, g_pst, sizeof g_pst)) return 1;
    snprintf(g_scene, sizeof g_scene, "%s/params/pst_default.ini", g_root);
    g_dir = make_temp_dir("checkpoint");
    if (!g_dir) return 1;
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_every_member_listed), cmocka_unit_test(test_kill_and_resume),
        cmocka_unit_test(test_sigint_and_resume), cmocka_unit_test(test_two_threads),
        cmocka_unit_test(test_auto_frames),
        cmocka_unit_test(test_refusals),
    };
    const int failed = cmocka_run_group_tests(tests, NULL, NULL);
    remove_tree(g_dir); /* a static buffer (fsutil.h) */
    return failed;
}
