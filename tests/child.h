/* child.h -- finding bin/pst and running it as a child process, and catching
 * what in-process commands write to stderr: shared by the tests that run
 * bin/pst (test_cli.c, test_insitu.c, test_advise.c, test_sweep.c).
 *
 * Include after testutil.h (cmocka) and fsutil.h (now_s, sleep_ms,
 * slurp_file).  A failure to fork, to open a capture file or to read the
 * child's output fails the current test.
 */
#ifndef SNOWDEM_CHILD_H
#define SNOWDEM_CHILD_H

#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/time.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

/* $SNOWDEM_ROOT (default ".") into root[rn], made absolute (against the
 * working directory) when absolute is nonzero, and root/bin/pst into pst[pn].
 * Returns 0, or -1 after "TEST: PST not found (...)" on stderr when bin/pst
 * is not executable. */
static inline int find_pst(const char *test, int absolute, char *root, size_t rn, char *pst, size_t pn)
{
    const char *env = getenv("SNOWDEM_ROOT");
    if (!env || !env[0]) env = ".";
    if (absolute && env[0] != '/') {
        char cwd[PATH_LEN / 2];
        if (!getcwd(cwd, sizeof cwd)) return -1;
        snprintf(root, rn, "%s/%s", cwd, env);
    } else {
        snprintf(root, rn, "%s", env);
    }
    snprintf(pst, pn, "%s/bin/pst", root);
    if (access(pst, X_OK) != 0) {
        fprintf(stderr, "%s: %s not found (build it with make bin/pst, or set SNOWDEM_ROOT)\n", test, pst);
        return -1;
    }
    return 0;
}

/* ---- a child process -------------------------------------------------------- */

typedef struct {
    int status; /* exit status; 128 + signal if killed; -1 if not run */
    char *out, *err;
    double wall_s;
    double cpu_s;   /* user + system time of the child (and what it waited for) */
    long maxrss_kb; /* its peak resident memory */
} Result;

static inline void result_free(Result *r)
{
    free(r->out);
    free(r->err);
    r->out = r->err = NULL;
}

static inline int decode_status(int wstatus)
{
    if (WIFEXITED(wstatus)) return WEXITSTATUS(wstatus);
    if (WIFSIGNALED(wstatus)) return 128 + WTERMSIG(wstatus);
    return -1;
}

/* Starts prog args... (NULL-terminated, without argv[0]) with stdout and
 * stderr redirected to the given files. */
static inline pid_t spawn_child(const char *prog, const char *const *args, const char *out_path,
                                const char *err_path)
{
    const char *argv[64];
    int n = 0;
    argv[n++] = prog;
    for (int k = 0; args[k]; k++) {
        assert_true(n < 63);
        argv[n++] = args[k];
    }
    argv[n] = NULL;
    fflush(NULL);
    pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        if (!freopen(out_path, "w", stdout) || !freopen(err_path, "w", stderr)) _exit(126);
        execv(prog, (char *const *)argv);
        _exit(127);
    }
    return pid;
}

/* glibc's wait4 (BSD), hidden by _POSIX_C_SOURCE: the one wait that returns
 * the resource use of one child. */
extern pid_t wait4(pid_t pid, int *wstatus, int options, struct rusage *rusage);

/* Waits at most timeout_s for pid, then kills it and fails the test with
 * "WHAT did not finish within ... s"; the child's resource use into *ru
 * (may be NULL). */
static inline int wait_child_usage(pid_t pid, double timeout_s, const char *what, struct rusage *ru)
{
    double t0 = now_s();
    int wstatus;
    struct rusage own;
    for (;;) {
        pid_t got = wait4(pid, &wstatus, WNOHANG, ru ? ru : &own);
        if (got == pid) return decode_status(wstatus);
        assert_true(got == 0);
        if (now_s() - t0 > timeout_s) {
            kill(pid, SIGKILL);
            waitpid(pid, &wstatus, 0);
            print_error("%s did not finish within %.0f s\n", what, timeout_s);
            fail();
        }
        sleep_ms(10);
    }
}

static inline int wait_child(pid_t pid, double timeout_s, const char *what)
{
    return wait_child_usage(pid, timeout_s, what, NULL);
}

/* prog args... with stdout and stderr captured through dir/stdout.txt and
 * dir/stderr.txt (removed after); killed (and the test failed) after
 * timeout_s, and the test failed when prog could not be run (126, 127). */
static inline Result run_child(const char *prog, const char *const *args, const char *dir, double timeout_s,
                               const char *what)
{
    char out_path[PATH_LEN + 16], err_path[PATH_LEN + 16];
    snprintf(out_path, sizeof out_path, "%s/stdout.txt", dir);
    snprintf(err_path, sizeof err_path, "%s/stderr.txt", dir);
    const double t0 = now_s();
    pid_t pid = spawn_child(prog, args, out_path, err_path);
    struct rusage ru;
    memset(&ru, 0, sizeof ru);
    const int status = wait_child_usage(pid, timeout_s, what, &ru);
    const double cpu = (double)ru.ru_utime.tv_sec + 1e-6 * (double)ru.ru_utime.tv_usec + (double)ru.ru_stime.tv_sec +
                       1e-6 * (double)ru.ru_stime.tv_usec;
    Result r = { status, slurp_file(out_path), slurp_file(err_path), now_s() - t0, cpu, ru.ru_maxrss };
    assert_non_null(r.out);
    assert_non_null(r.err);
    unlink(out_path);
    unlink(err_path);
    if (r.status == 126 || r.status == 127) {
        print_error("could not run %s (status %d)\n", prog, r.status);
        fail();
    }
    return r;
}

#define ARGS(...) ((const char *const[]){ __VA_ARGS__, NULL })

/* ---- stderr of in-process commands -------------------------------------------- */

/* Points stderr (fd 2) at path, truncated ("/dev/null" to drop it); returns
 * the saved descriptor for stderr_restore. */
static inline int stderr_to(const char *path)
{
    fflush(stderr);
    int saved = dup(2);
    assert_true(saved >= 0);
    int fd = open(path, O_WRONLY | O_CREAT | O_TRUNC, 0600);
    assert_true(fd >= 0);
    dup2(fd, 2);
    close(fd);
    return saved;
}

static inline void stderr_restore(int saved)
{
    fflush(stderr);
    dup2(saved, 2);
    close(saved);
}

#endif
