/* test_gallery.c -- docs/GALLERY.md in step with what the programs draw.
 *
 * Reads the gallery's tables (one row per figure: `file` | `script` | what it
 * shows) and checks:
 *   - every gnuplot script in plots/ but the style file has its row, and every
 *     row names a script that exists;
 *   - a short PST with its figures on (0.6 m of column to 0.3 s, the default
 *     scene otherwise, bin/pst and the gnuplot of the machine) writes exactly
 *     the figures of the gallery's `make run` table, each as a PNG with a PDF
 *     beside it (signatures checked), with no failed gnuplot on stderr;
 *   - the `make reproduce` rows name plots/repro/NAME.png for repro_NAME.gp
 *     (plots/advise/ for the regime map), files that are in the repository.
 */
#include "testutil.h"

#include <dirent.h>

#define PATH_LEN 4096
#include "fsutil.h"
#include "child.h"

static char g_pst[PATH_LEN], g_root[PATH_LEN - 64];
static char *g_dir;

#define MAX_ROWS 64

typedef struct {
    char section[64];
    char file[96], script[64];
} Row;

static Row g_rows[MAX_ROWS];
static int g_n;

/* The text between the first pair of backticks of s (up to the next '|'). */
static int backticked(const char *s, char *out, size_t n)
{
    const char *a = strchr(s, '`'), *bar = strchr(s, '|');
    if (!a || (bar && bar < a)) return 0;
    const char *b = strchr(a + 1, '`');
    if (!b) return 0;
    snprintf(out, n, "%.*s", (int)(b - a - 1), a + 1);
    return 1;
}

static void read_gallery(void)
{
    char path[2 * PATH_LEN];
    snprintf(path, sizeof path, "%s/docs/GALLERY.md", g_root);
    char *text = slurp_file(path);
    if (!text) fail_msg("cannot read %s", path);
    char section[64] = "";
    g_n = 0;
    for (char *save = NULL, *line = strtok_r(text, "\n", &save); line; line = strtok_r(NULL, "\n", &save)) {
        if (!strncmp(line, "## ", 3)) snprintf(section, sizeof section, "%s", line + 3);
        if (strncmp(line, "| `", 3)) continue;
        assert_true(g_n < MAX_ROWS);
        Row *r = &g_rows[g_n];
        snprintf(r->section, sizeof r->section, "%s", section);
        const char *second = strchr(line + 1, '|');
        if (!backticked(line + 1, r->file, sizeof r->file) || !second || !backticked(second + 1, r->script, sizeof r->script))
            fail_msg("GALLERY.md: a row without `file` | `script`: %s", line);
        g_n++;
    }
    free(text);
    assert_true(g_n > 0);
}

static int setup(void **state)
{
    (void)state;
    if (find_pst("test_gallery", 1, g_root, sizeof g_root, g_pst, sizeof g_pst) != 0) return -1;
    char tmpl[] = "/tmp/snowdem-test-gallery-XXXXXX";
    g_dir = strdup(mkdtemp(tmpl));
    read_gallery();
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    remove_tree(g_dir);
    free(g_dir);
    return 0;
}

static int ends_with(const char *s, const char *tail)
{
    const size_t a = strlen(s), b = strlen(tail);
    return a >= b && !strcmp(s + a - b, tail);
}

static void test_every_script_listed(void **state)
{
    (void)state;
    char plots[PATH_LEN];
    snprintf(plots, sizeof plots, "%s/plots", g_root);
    DIR *d = opendir(plots);
    assert_non_null(d);
    int n_scripts = 0;
    for (struct dirent *e; (e = readdir(d)) != NULL;) {
        if (!ends_with(e->d_name, ".gp") || !strcmp(e->d_name, "style.gp")) continue;
        n_scripts++;
        int listed = 0;
        for (int k = 0; k < g_n; k++) listed |= !strcmp(g_rows[k].script, e->d_name);
        if (!listed) print_error("plots/%s draws a figure docs/GALLERY.md does not list\n", e->d_name);
        assert_true(listed);
    }
    closedir(d);
    for (int k = 0; k < g_n; k++) {
        char path[2 * PATH_LEN];
        snprintf(path, sizeof path, "%s/%s", plots, g_rows[k].script);
        if (!exists(path)) print_error("docs/GALLERY.md lists %s, which is not in plots/\n", g_rows[k].script);
        assert_true(exists(path));
    }
    print_message("%d scripts, %d gallery rows\n", n_scripts, g_n);
}

static int starts_with_bytes(const char *path, const char *magic, size_t n)
{
    FILE *f = fopen(path, "rb");
    if (!f) return 0;
    char buf[16] = {0};
    const size_t got = fread(buf, 1, n, f);
    fclose(f);
    return got == n && !memcmp(buf, magic, n);
}

static void test_run_figures(void **state)
{
    (void)state;
    char scene[PATH_LEN], out[PATH_LEN + 8];
    snprintf(scene, sizeof scene, "%s/params/pst_default.ini", g_root);
    snprintf(out, sizeof out, "%s/run", g_dir);
    Result r = run_child(g_pst, ARGS("run", scene, "--out", out, "--quiet", "--threads", "1", "--set",
                                     "geometry.column_length=0.6", "--set", "run.t_end=0.3", "--set", "saw.start_x=-0.05"),
                         g_dir, 300.0, "bin/pst");
    if (r.status != 0 || strstr(r.err, "gnuplot failed")) print_error("status %d, stderr: %s\n", r.status, r.err);
    assert_int_equal(r.status, 0);
    assert_null(strstr(r.err, "gnuplot failed"));
    result_free(&r);
    /* what the gallery lists for make run, each drawn as PNG and PDF */
    int n_run = 0;
    for (int k = 0; k < g_n; k++) {
        if (strncmp(g_rows[k].section, "`make run`", 10)) continue;
        n_run++;
        assert_true(ends_with(g_rows[k].file, ".png"));
        char png[2 * PATH_LEN], pdf[2 * PATH_LEN];
        snprintf(png, sizeof png, "%s/%s", out, g_rows[k].file);
        snprintf(pdf, sizeof pdf, "%.*s.pdf", (int)(strlen(png) - 4), png);
        if (!exists(png) || !exists(pdf)) print_error("the run did not draw %s and its PDF\n", g_rows[k].file);
        assert_true(starts_with_bytes(png, "\x89PNG", 4));
        assert_true(starts_with_bytes(pdf, "%PDF", 4));
    }
    assert_true(n_run >= 5);
    /* and nothing else */
    DIR *d = opendir(out);
    assert_non_null(d);
    for (struct dirent *e; (e = readdir(d)) != NULL;) {
        if (!ends_with(e->d_name, ".png") && !ends_with(e->d_name, ".pdf")) continue;
        char png[256];
        snprintf(png, sizeof png, "%.*s.png", (int)(strlen(e->d_name) - 4), e->d_name);
        int listed = 0;
        for (int k = 0; k < g_n; k++) listed |= !strncmp(g_rows[k].section, "`make run`", 10) && !strcmp(g_rows[k].file, png);
        if (!listed) print_error("the run drew %s, which docs/GALLERY.md's make run table does not list\n", e->d_name);
        assert_true(listed);
    }
    closedir(d);
}

static void test_reproduce_rows(void **state)
{
    (void)state;
    int n = 0;
    for (int k = 0; k < g_n; k++) {
        if (strncmp(g_rows[k].section, "`make reproduce`", 16)) continue;
        n++;
        char want[160], path[2 * PATH_LEN];
        const char *s = g_rows[k].script;
        if (!strncmp(s, "repro_", 6)) snprintf(want, sizeof want, "plots/repro/%.*s.png", (int)(strlen(s) - 9), s + 6);
        else snprintf(want, sizeof want, "plots/advise/%.*s.png", (int)(strlen(s) - 3), s);
        assert_string_equal(g_rows[k].file, want);
        snprintf(path, sizeof path, "%s/%s", g_root, want);
        assert_true(exists(path));
    }
    assert_true(n >= 15);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_every_script_listed),
        cmocka_unit_test(test_run_figures),
        cmocka_unit_test(test_reproduce_rows),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
