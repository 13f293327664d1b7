/* test_claims.c -- README claims that no other test holds (tests/README.md
 * maps every claim to its test).
 *
 *   - "a run's memory does not grow with its length" (README, Outputs): the
 *     peak resident memory of a small PST run 10 times longer is the same
 *     within 5 % (output rows stream to disk; make bench's table 5 measures
 *     the bytes per grain at L = 10 m);
 *   - "Otherwise they stop and print the exact command to run" (README, Two
 *     commands): tools/deps.sh with packages missing, not root and no
 *     password-less sudo (a PATH whose dpkg-query, id and sudo say so) exits
 *     1 and prints `sudo apt-get update && sudo apt-get install -y` with the
 *     missing packages; with every package installed it exits 0 silently.
 */
#include "testutil.h"

#include <sys/stat.h>

#define PATH_LEN 4096
#include "fsutil.h"
#include "child.h"

static char g_root[PATH_LEN - 128], g_pst[PATH_LEN], g_scene[PATH_LEN];
static char *g_dir;

static long peak_kb(const char *t_end, const char *name)
{
    char out[PATH_LEN + 64], set[64];
    snprintf(out, sizeof out, "%s/%s", g_dir, name);
    snprintf(set, sizeof set, "run.t_end=%s", t_end);
    Result r = run_child(g_pst,
                         ARGS("run", g_scene, "--out", out, "--threads", "1", "--quiet", "--set", "geometry.column_length=0.5",
                              "--set", "run.settle_time=0.01", "--set", set, "--set", "run.dt_factor=0.5", "--set",
                              "output.plots=off", "--set", "output.vtk_times=", "--set", "output.snapshot_times="),
                         g_dir, 300.0, "pst run");
    assert_int_equal(r.status, 0);
    const long kb = r.maxrss_kb;
    print_message("    t_end = %s s: %ld kB peak, %.2f s CPU\n", t_end, kb, r.cpu_s);
    result_free(&r);
    return kb;
}

static void test_memory_flat(void **state)
{
    (void)state;
    const long short_run = peak_kb("0.05", "short"), long_run = peak_kb("0.5", "long");
    assert_true(short_run > 0);
    assert_true(long_run <= 1.05 * short_run);
}

static void write_script(const char *dir, const char *name, const char *text)
{
    char path[PATH_LEN + 64];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(text, f);
    assert_int_equal(fclose(f), 0);
    assert_int_equal(chmod(path, 0755), 0);
}

/* tools/deps.sh under a PATH of fakes; its status, stderr into *err. */
static int deps_with(const char *installed, char **err)
{
    char bin[PATH_LEN + 16], path[2 * PATH_LEN], script[PATH_LEN + 32], dpkg[256];
    snprintf(bin, sizeof bin, "%s/fakebin", g_dir);
    mkdir(bin, 0700);
    snprintf(dpkg, sizeof dpkg, "#!/bin/sh\nprintf '%s'\n", installed);
    write_script(bin, "dpkg-query", dpkg);
    write_script(bin, "id", "#!/bin/sh\necho 1000\n");
    write_script(bin, "sudo", "#!/bin/sh\nexit 1\n");
    const char *old = getenv("PATH");
    char *saved = old ? strdup(old) : NULL;
    snprintf(path, sizeof path, "%s:/usr/bin:/bin", bin);
    setenv("PATH", path, 1);
    snprintf(script, sizeof script, "%s/tools/deps.sh", g_root);
    Result r = run_child("/bin/sh", ARGS(script), g_dir, 60.0, "tools/deps.sh");
    if (saved) setenv("PATH", saved, 1);
    free(saved);
    *err = r.err;
    r.err = NULL;
    const int st = r.status;
    result_free(&r);
    return st;
}

static void test_deps_message(void **state)
{
    (void)state;
    char *err;
    assert_int_equal(deps_with("not installed", &err), 1);
    print_message("    %s", err);
    tu_assert_contains(err, "snowdem: run:  sudo apt-get update && sudo apt-get install -y build-essential libgsl-dev");
    tu_assert_contains(err, "libxml2-dev");
    free(err);
    assert_int_equal(deps_with("install ok installed", &err), 0);
    assert_string_equal(err, "");
    free(err);
}

int main(void)
{
    if (find_pst("test_claims", 1, g_root, sizeof g_root, g_pst, sizeof g_pst)) return 1;
    snprintf(g_scene, sizeof g_scene, "%s/params/pst_default.ini", g_root);
    g_dir = make_temp_dir("claims");
    if (!g_dir) return 1;
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_memory_flat),
        cmocka_unit_test(test_deps_message),
    };
    const int failed = cmocka_run_group_tests_name("claims", tests, NULL, NULL);
    remove_tree(g_dir);
    return failed;
}
