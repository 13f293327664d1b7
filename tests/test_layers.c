/* test_layers.c -- the house's floors (docs/ARCHITECTURE.md) on the built
 * objects: which room may call which, and no call circle between objects.
 *
 * tools/circles.sh reads the objects with nm (A -> B when A uses a symbol B
 * defines):
 *   - every call between two folders of src/ and analysis/ goes the way
 *     FLOORS below allows (core/params.o's JSON through io/jsonio.o is the one
 *     call from core into io); a new call up a floor fails, naming the
 *     objects and symbols;
 *   - no call circle between objects, but the two left to other issues
 *     (KNOWN_CIRCLES); one of those gone makes the test fail too, until its
 *     entry is removed, so the list cannot outlive the circle.
 * Reads build/ (the objects make builds before the tests) and runs in about
 * a second.
 */
#include "testutil.h"

#include <dirent.h>
#include <string.h>

#include "fsutil.h"
#include "child.h"

static char g_root[PATH_LEN - 64], g_pst[PATH_LEN];
static char *g_dir, *g_objs[128];

static int g_n_objs;

/* The folders a folder's objects may call (besides its own). */
static const struct {
    const char *from, *to;
} FLOORS[] = {
    {"core", "io"}, /* params.c: params_json through jsonio (checked apart below) */
    {"io", "core"},
    {"bond", "core"},
    {"contact", "core"},
    {"neigh", "core"},
    {"wall", "core bond neigh"},
    {"integrate", "core io bond contact"},
    {"engine", "core bond contact integrate neigh wall"},
    {"scene", "core bond neigh wall"},
    {"analysis", "core io"},
    {"run", "core io analysis bond contact engine integrate neigh scene wall"},
    {"lab", "core io engine integrate scene wall"},
    {"sweep", "core io integrate run scene"},
    {"advise", "core io analysis run sweep"},
};

/* Circles other issues break (issue 19: the advisor's files; issue 21's,
 * run <-> checkpoint, is gone: src/run/streams.c), by the objects in them. */
static const char *const KNOWN_CIRCLES[] = {
    "advise/advise_caaml.o advise/advise_cli.o advise/advise_sim.o",
};
#define N_KNOWN (sizeof KNOWN_CIRCLES / sizeof KNOWN_CIRCLES[0])

/* The folder of an object path (build/src/core/params.o -> core, build/analysis/x.o -> analysis). */
static void folder_of(const char *obj, char *out, size_t n)
{
    const char *p = strstr(obj, "build/");
    p = p ? p + 6 : obj;
    if (!strncmp(p, "src/", 4)) p += 4;
    snprintf(out, n, "%.*s", (int)strcspn(p, "/"), p);
}

static int word_in(const char *words, const char *w)
{
    const size_t n = strlen(w);
    for (const char *p = words; (p = strstr(p, w)) != NULL; p += n)
        if ((p == words || p[-1] == ' ') && (p[n] == '\0' || p[n] == ' ')) return 1;
    return 0;
}

static int allowed(const char *from, const char *to)
{
    for (size_t k = 0; k < sizeof FLOORS / sizeof FLOORS[0]; k++)
        if (!strcmp(FLOORS[k].from, from)) return word_in(FLOORS[k].to, to);
    return 0;
}

/* The object of every source in dir (ROOT/dir/X.c -> ROOT/build/dir/X.o):
 * the library as the Makefile builds it, without stale objects of moved files. */
static void add_objects(const char *dir)
{
    char path[PATH_LEN];
    snprintf(path, sizeof path, "%s/%s", g_root, dir);
    DIR *d = opendir(path);
    if (!d) return;
    for (struct dirent *e; (e = readdir(d)) != NULL;) {
        const size_t n = strlen(e->d_name);
        if (n > 2 && !strcmp(e->d_name + n - 2, ".c") && g_n_objs < 128) {
            snprintf(path, sizeof path, "%s/build/%s/%.*s.o", g_root, dir, (int)(n - 2), e->d_name);
            g_objs[g_n_objs++] = strdup(path);
        }
    }
    closedir(d);
}

static int setup(void **state)
{
    (void)state;
    if (find_pst("test_layers", 1, g_root, sizeof g_root, g_pst, sizeof g_pst)) return -1;
    static const char *const dirs[] = {"src/advise", "src/bond",  "src/contact", "src/core", "src/engine",
                                       "src/integrate", "src/io", "src/lab", "src/neigh", "src/run",
                                       "src/scene", "src/sweep", "src/wall", "analysis"};
    for (size_t k = 0; k < sizeof dirs / sizeof dirs[0]; k++) add_objects(dirs[k]);
    return g_n_objs > 40 ? 0 : -1;
}

/* tools/circles.sh [--edges] on the objects; its stdout (malloc'd) and
 * exit status (through the shell: more arguments than child.h takes). */
static char *circles(int edges, int *status)
{
    size_t len = 0;
    char *cmd = NULL;
    FILE *c = open_memstream(&cmd, &len);
    assert_non_null(c);
    fprintf(c, "'%s/tools/circles.sh'%s", g_root, edges ? " --edges" : "");
    for (int k = 0; k < g_n_objs; k++) fprintf(c, " '%s'", g_objs[k]);
    fclose(c);
    FILE *p = popen(cmd, "r");
    assert_non_null(p);
    size_t n = 0, cap = 1 << 16;
    char *out = malloc(cap);
    assert_non_null(out);
    for (size_t got; (got = fread(out + n, 1, cap - n - 1, p)) > 0;) {
        n += got;
        if (n + 1 == cap && !(out = realloc(out, cap *= 2))) abort();
    }
    out[n] = '\0';
    const int w = pclose(p);
    *status = WIFEXITED(w) ? WEXITSTATUS(w) : -1;
    free(cmd);
    return out;
}

static void test_floors(void **state)
{
    (void)state;
    int status, n = 0, bad = 0;
    char *edges = circles(1, &status);
    assert_int_equal(status, 0);
    for (char *line = strtok(edges, "\n"); line; line = strtok(NULL, "\n")) {
        char a[PATH_LEN], b[PATH_LEN], sym[256], fa[64], fb[64];
        if (sscanf(line, "%4095s %4095s %255s", a, b, sym) != 3) continue;
        folder_of(a, fa, sizeof fa);
        folder_of(b, fb, sizeof fb);
        n++;
        if (!strcmp(fa, fb)) continue;
        int ok = allowed(fa, fb);
        if (ok && !strcmp(fa, "core") && !strcmp(fb, "io")) ok = strstr(a, "core/params.o") && strstr(b, "io/jsonio.o");
        if (!ok) {
            print_error("a call up a floor: %s uses %s of %s\n", a, sym, b);
            bad++;
        }
    }
    print_message("  %d calls between objects, %d against the floors\n", n, bad);
    assert_true(n > 300);
    assert_int_equal(bad, 0);
    free(edges);
}

static void test_no_new_circle(void **state)
{
    (void)state;
    int status, found[N_KNOWN] = {0}, circles_seen = 0, unknown = 0;
    char *out = circles(0, &status);
    char members[4096] = "";
    for (char *line = strtok(out, "\n");; line = strtok(NULL, "\n")) {
        const int end = !line || !strncmp(line, "call circle ", 12) || strstr(line, "circle(s)") || strstr(line, "no call circle");
        if (end && members[0]) { /* the circle just read: inside one known circle? */
            size_t k = 0;
            for (; k < N_KNOWN; k++) {
                int inside = 1;
                char copy[4096];
                snprintf(copy, sizeof copy, "%s", members);
                for (char *save, *w = strtok_r(copy, " ", &save); w; w = strtok_r(NULL, " ", &save))
                    inside &= word_in(KNOWN_CIRCLES[k], w);
                if (inside) break;
            }
            if (k < N_KNOWN) found[k] = 1;
            else {
                print_error("a call circle between:%s\n", members);
                unknown++;
            }
            circles_seen++;
            members[0] = '\0';
        }
        if (!line) break;
        char a[PATH_LEN], b[PATH_LEN];
        if (sscanf(line, " %4095s -> %4095[^:]:", a, b) == 2) {
            for (char *o = a; o; o = o == a ? b : NULL) {
                const char *rel = strstr(o, "build/src/") ? strstr(o, "build/src/") + 10 : strstr(o, "build/") ? strstr(o, "build/") + 6 : o;
                if (!word_in(members, rel) && strlen(members) + strlen(rel) + 2 < sizeof members)
                    strcat(strcat(members, " "), rel);
            }
        }
    }
    print_message("  %d call circle(s), %d of them known\n", circles_seen, circles_seen - unknown);
    assert_int_equal(unknown, 0);
    for (size_t k = 0; k < N_KNOWN; k++)
        if (!found[k]) fail_msg("the circle %s is gone: remove it from KNOWN_CIRCLES", KNOWN_CIRCLES[k]);
    free(out);
}

int main(void)
{
    g_dir = make_temp_dir("layers");
    if (!g_dir) return 1;
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_floors),
        cmocka_unit_test(test_no_new_circle),
    };
    const int failed = cmocka_run_group_tests_name("layers", tests, setup, NULL);
    for (int k = 0; k < g_n_objs; k++) free(g_objs[k]);
    remove_tree(g_dir);
    return failed;
}
