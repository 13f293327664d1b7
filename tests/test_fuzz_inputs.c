/* test_fuzz_inputs.c -- every seed of the fuzz campaigns and every crash or
 * hang they ever found, through the same reader entry points as the AFL++
 * harness (fuzz/readers.h), in `make test` (and, under `make test-asan`,
 * with the sanitizers on).
 *
 * Each input runs in a child process: a crash, a sanitizer report, a hang
 * (over 30 s) or an exit status other than 0 fails the test, naming the
 * reader and the file.  The seeds of fuzz/seeds/ must also be accepted
 * (they are the campaigns' starting points; a seed the reader refuses
 * explores nothing), except the checkpoint seeds, whose layout follows the
 * build (make fuzz writes them afresh; the committed ones may be refused by
 * a later build, never crash it).  The inputs of fuzz/crashes/ need only
 * leave the reader standing: accepted or refused with a message.
 */
#include "testutil.h"

#include <dirent.h>
#include <signal.h>
#include <sys/stat.h>

#define PATH_LEN 4096
#include "fsutil.h"
#include "child.h"
#include "fuzz/readers.h"

#define INPUT_TIMEOUT_S 30
#define REFUSED 10 /* the child's status for a refused input (a sanitizer report exits 1) */

/* Under make test-asan: an undefined-behaviour report ends the child, so
 * that it fails here (read by the sanitizer runtime; unused otherwise). */
const char *__ubsan_default_options(void);
const char *__ubsan_default_options(void) { return "halt_on_error=1:print_stacktrace=1"; }

static char g_root[PATH_LEN];

/* Runs reader on path in a child: 0 accepted, REFUSED, else the failure
 * (128 + signal for a crash or a hang). */
static int run_input(const char *reader, const char *path)
{
    fflush(NULL);
    const pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        if (!freopen("/dev/null", "w", stdout) || !freopen("/dev/null", "w", stderr)) _exit(126);
        alarm(INPUT_TIMEOUT_S);
        const int r = fuzz_reader(reader, path);
        _exit(r == 0 ? 0 : r == 1 ? REFUSED : 125);
    }
    int w;
    assert_int_equal(waitpid(pid, &w, 0), pid);
    return decode_status(w);
}

/* Every file of dir through reader; the count into *n. */
static void run_dir(const char *reader, const char *dir, int must_accept, int *n)
{
    DIR *d = opendir(dir);
    if (!d) return;
    for (struct dirent *e; (e = readdir(d)) != NULL;) {
        if (e->d_name[0] == '.') continue;
        char path[2 * PATH_LEN];
        snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
        const int st = run_input(reader, path);
        (*n)++;
        if (st == 0 || (st == REFUSED && !must_accept)) continue;
        print_error("fuzz input %s (reader %s): %s\n", path, reader,
                    st == REFUSED ? "refused, but a seed must be accepted"
                    : st == 128 + SIGALRM ? "did not finish within 30 s"
                    : st > 128 ? "crashed" : "failed (a sanitizer report?)");
        closedir(d);
        fail();
    }
    closedir(d);
}

static void test_reader(const char *reader)
{
    char seeds[PATH_LEN + 64], crashes[PATH_LEN + 64];
    snprintf(seeds, sizeof seeds, "%s/fuzz/seeds/%s", g_root, reader);
    snprintf(crashes, sizeof crashes, "%s/fuzz/crashes/%s", g_root, reader);
    int n_seeds = 0, n_crashes = 0;
    run_dir(reader, seeds, strcmp(reader, "checkpoint") != 0, &n_seeds);
    run_dir(reader, crashes, 0, &n_crashes);
    print_message("    %-10s %d seeds, %d crash and hang inputs\n", reader, n_seeds, n_crashes);
    assert_true(n_seeds > 0);
}

static void test_scene(void **state) { (void)state; test_reader("scene"); }
static void test_sweep(void **state) { (void)state; test_reader("sweep"); }
static void test_markers(void **state) { (void)state; test_reader("markers"); }
static void test_caaml(void **state) { (void)state; test_reader("caaml"); }
static void test_json(void **state) { (void)state; test_reader("json"); }
static void test_checkpoint(void **state) { (void)state; test_reader("checkpoint"); }

/* Every reader the harness has is tested here. */
static void test_all_readers(void **state)
{
    (void)state;
    static const char *const tested[] = { "scene", "sweep", "markers", "caaml", "json", "checkpoint", NULL };
    int n = 0;
    for (; FUZZ_READERS[n]; n++) {
        int found = 0;
        for (int k = 0; tested[k]; k++) found |= !strcmp(tested[k], FUZZ_READERS[n]);
        if (!found) fail_msg("reader %s of fuzz/readers.c has no test here", FUZZ_READERS[n]);
    }
    assert_int_equal(n, 6);
}

int main(void)
{
    const char *env = getenv("SNOWDEM_ROOT");
    if (!env || !env[0]) env = ".";
    if (env[0] == '/') snprintf(g_root, sizeof g_root, "%s", env);
    else {
        char cwd[PATH_LEN / 2];
        if (!getcwd(cwd, sizeof cwd)) return 1;
        snprintf(g_root, sizeof g_root, "%s/%s", cwd, env);
    }
    setenv("FUZZ_ROOT", g_root, 1);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_all_readers), cmocka_unit_test(test_scene), cmocka_unit_test(test_sweep),
        cmocka_unit_test(test_markers),     cmocka_unit_test(test_caaml), cmocka_unit_test(test_json),
        cmocka_unit_test(test_checkpoint),
    };
    return cmocka_run_group_tests_name("fuzz_inputs", tests, tu_setup_one_thread, NULL);
}
