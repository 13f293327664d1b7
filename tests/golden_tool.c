/* golden_tool.c -- `make golden`: rerun the default scene as test_default.c
 * runs it and rewrite tests/golden/default/ from its outputs (golden.h).
 *
 *   build/tests/golden_tool            run bin/pst into runs/golden, then write
 *   build/tests/golden_tool RUN_DIR    write from a run made with GOLDEN_RUN_OPTIONS
 *   build/tests/golden_tool --check RUN_DIR   compare only (exit 1 on a difference)
 *
 * Run from the repository's root.  A commit that changes the default scene's
 * outputs on purpose (physics, analyses) runs it and commits the directory
 * with the change.
 */
#include <sys/wait.h>
#include <unistd.h>

#include "golden.h"

#define RUN_DIR "runs/golden"

static int run_scene(void)
{
    const char *argv[] = {"bin/pst", "run", GOLDEN_SCENE, "--out", RUN_DIR, GOLDEN_RUN_OPTIONS, NULL};
    fprintf(stderr, "golden: bin/pst run %s --out %s (about 20 s)\n", GOLDEN_SCENE, RUN_DIR);
    fflush(NULL);
    const pid_t pid = fork();
    if (pid < 0) return -1;
    if (pid == 0) {
        execv(argv[0], (char *const *)argv);
        perror("golden: bin/pst");
        _exit(127);
    }
    int status;
    if (waitpid(pid, &status, 0) != pid || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        fprintf(stderr, "golden: the run failed\n");
        return -1;
    }
    return 0;
}

int main(int argc, char **argv)
{
    const int check = argc > 1 && !strcmp(argv[1], "--check");
    const char *dir = argc > 1 + check ? argv[1 + check] : RUN_DIR;
    if (argc > 2 + check || (check && argc < 3)) {
        fprintf(stderr, "usage: golden_tool [--check] [RUN_DIR]\n");
        return 2;
    }
    if (argc == 1 && run_scene()) return 1;
    if (check) {
        static char report[16384];
        const int bad = golden_compare(dir, GOLDEN_DIR, report, sizeof report);
        fputs(bad ? report : "golden: the run matches " GOLDEN_DIR "\n", stderr);
        return bad ? 1 : 0;
    }
    if (golden_write(dir, GOLDEN_DIR)) return 1;
    fprintf(stderr, "golden: %s rewritten from %s (git diff %s shows what moved)\n", GOLDEN_DIR, dir, GOLDEN_DIR);
    return 0;
}
