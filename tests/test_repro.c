/* test_repro.c -- the reproduction pipeline (tools/reproduce.sh) end to end on
 * a reduced case #1 sweep.
 *
 * Runs, as a child process from the repository root ($SNOWDEM_ROOT, default "."),
 *     JOBS=1 tools/reproduce.sh --sweeps fig15=tests/data/case1_reduced.ini
 *                               --plots TMP/plots --out TMP/runs
 * i.e. exactly the pipeline of `make reproduce` (bin/pst sweep, results table,
 * front table, provenance, gnuplot figure scripts), with the reduced sweep in
 * the place of fig15.ini (case #1 on a purely elastic slab, whose crack speeds
 * plots/repro_case1.gp draws as Fig. 12b): three densities (100, 200, 300
 * kg/m^3) at a coarse resolution (run.dt_factor 0.5, t_end 0.35 s; about 5 s
 * in all on one core).  Then checks:
 *   - gnuplot is there (reproduce.sh's $GNUPLOT, default gnuplot in PATH):
 *     without it the figures cannot be drawn, and the test says so;
 *   - the pipeline exits 0; provenance.csv records the sweep with exit status
 *     0; results.csv has the three runs, each "ok" with its key.txt (written
 *     only after the run exited 0) and summary.json (when only the figures
 *     failed, the tables are still checked by the next test);
 *   - the crack speed rises strictly with density: the weak-layer front speed
 *     crack_speed_wl_front_mps at all three densities, and the marker speed
 *     crack_speed_mps (Appendix A) over the runs where crack_speed_valid
 *     (from NAME_front.csv; at least two of them); each speed finite, > 0 and
 *     below the slab's elastic wave speed sqrt(E / rho), computed from the
 *     table's own E and rho (and equal to its elastic_wave_speed_mps);
 *   - the figures were drawn: TMP/plots/case1.png and fig15.png exist, are
 *     not empty and start with the PNG signature.
 * Deterministic: no assertion on wall time (the child only has a generous
 * time-out against hangs).  The temporary directory is removed when every
 * test passed and kept (its path printed) otherwise.
 */
#include "testutil.h"

#include <math.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#define PATH_LEN 4096
#include "fsutil.h"

#define SWEEP_FILE "tests/data/case1_reduced.ini"
#define TABLE "fig15"            /* the table name the figure scripts read */
#define NRUNS 3
#define TIMEOUT_S 900.0          /* against a hang only */

static char g_root[PATH_LEN / 2]; /* repository root (absolute) */
static char g_dir[PATH_LEN / 4];  /* mkdtemp directory */
static int g_ran;                 /* the pipeline ran and exited 0 */

/* ---- helpers -------------------------------------------------------------- */

/* The gnuplot reproduce.sh would run ($GNUPLOT or gnuplot in PATH), as a path
 * in out; 0 if there is none. */
static int find_gnuplot(char *out, size_t n)
{
    const char *g = getenv("GNUPLOT");
    if (!g || !g[0]) g = "gnuplot";
    if (strchr(g, '/')) {
        snprintf(out, n, "%s", g);
        return access(out, X_OK) == 0;
    }
    const char *path = getenv("PATH");
    if (!path) return 0;
    while (*path) {
        const char *end = strchr(path, ':');
        size_t len = end ? (size_t)(end - path) : strlen(path);
        snprintf(out, n, "%.*s/%s", (int)len, len ? path : ".", g);
        if (access(out, X_OK) == 0) return 1;
        path += len + (end ? 1 : 0);
    }
    return 0;
}

/* A CSV file as rows of fields (no quoting: the pipeline's tables have none). */
typedef struct {
    int nrow, ncol;      /* rows without the header */
    char **head;         /* ncol names */
    char ***cell;        /* nrow x ncol */
    char *text;
} Csv;

static int csv_read(Csv *c, const char *path)
{
    memset(c, 0, sizeof *c);
    c->text = slurp_file(path);
    if (!c->text) return 0;
    char *lines[64];
    int nl = 0;
    for (char *save = NULL, *l = strtok_r(c->text, "\n", &save); l && nl < 64; l = strtok_r(NULL, "\n", &save)) {
        size_t k = strlen(l);
        if (k && l[k - 1] == '\r') l[k - 1] = '\0';
        if (l[0]) lines[nl++] = l;
    }
    if (nl < 1) return 0;
    char ***rows = calloc((size_t)nl, sizeof *rows);
    assert_non_null(rows);
    for (int r = 0; r < nl; r++) {
        int nf = 1;
        for (const char *p = lines[r]; *p; p++) nf += *p == ',';
        rows[r] = calloc((size_t)nf + 1, sizeof **rows);
        assert_non_null(rows[r]);
        int f = 0;
        char *p = lines[r];
        rows[r][f++] = p;
        for (; *p; p++)
            if (*p == ',') { *p = '\0'; rows[r][f++] = p + 1; }
        if (r == 0) c->ncol = nf;
        else if (nf != c->ncol) {
            print_error("%s: row %d has %d fields, the header %d\n", path, r, nf, c->ncol);
            fail();
        }
    }
    c->head = rows[0];
    c->cell = rows + 1;
    c->nrow = nl - 1;
    return 1;
}

static void csv_free(Csv *c)
{
    if (c->head) {
        char ***rows = c->cell - 1;
        for (int r = 0; r <= c->nrow; r++) free(rows[r]);
        free(rows);
    }
    free(c->text);
    memset(c, 0, sizeof *c);
}

/* Column index of name; fails the test if absent. */
static int csv_col(const Csv *c, const char *name)
{
    for (int k = 0; k < c->ncol; k++)
        if (!strcmp(c->head[k], name)) return k;
    print_error("no column '%s' in the table\n", name);
    fail();
    return -1;
}

static double csv_num(const Csv *c, int row, int col)
{
    char *end;
    const char *s = c->cell[row][col];
    double v = strtod(s, &end);
    return (end == s || *end) ? NAN : v;
}

static void path_of(char *out, size_t n, const char *rel) { snprintf(out, n, "%s/%s", g_dir, rel); }

static void print_log_tail(void)
{
    char log[PATH_LEN];
    path_of(log, sizeof log, "reproduce.log");
    char *t = slurp_file(log);
    if (!t) return;
    size_t n = strlen(t);
    print_error("--- tail of %s ---\n%s\n", log, n > 3000 ? t + n - 3000 : t);
    free(t);
}

static void require_pipeline(void)
{
    if (!g_ran) {
        print_error("the reproduction pipeline did not run successfully (see test_pipeline_runs)\n");
        fail();
    }
}

/* ---- tests ------------------------------------------------------------------ */

static void test_gnuplot_available(void **state)
{
    (void)state;
    char gp[PATH_LEN];
    if (!find_gnuplot(gp, sizeof gp)) {
        const char *g = getenv("GNUPLOT");
        print_error("gnuplot not found (%s%s): tools/reproduce.sh cannot draw the figures; "
                    "install it (e.g. apt-get install gnuplot-nox) or set GNUPLOT\n",
                    g && g[0] ? "GNUPLOT=" : "no gnuplot in PATH", g && g[0] ? g : "");
        fail();
    }
}

static void test_pipeline_runs(void **state)
{
    (void)state;
    char plots[PATH_LEN], runs[PATH_LEN], log[PATH_LEN];
    path_of(plots, sizeof plots, "plots");
    path_of(runs, sizeof runs, "runs");
    path_of(log, sizeof log, "reproduce.log");
    char pst[PATH_LEN];
    snprintf(pst, sizeof pst, "%s/bin/pst", g_root);
    if (access(pst, X_OK) != 0) {
        print_error("%s not found (build it with make bin/pst, or set SNOWDEM_ROOT)\n", pst);
        fail();
    }
    fflush(NULL);
    pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        if (chdir(g_root) != 0) _exit(126);
        if (!freopen("/dev/null", "r", stdin) || !freopen(log, "w", stdout) || dup2(1, 2) < 0) _exit(126);
        setenv("JOBS", "1", 1);
        execlp("bash", "bash", "tools/reproduce.sh", "--sweeps", TABLE "=" SWEEP_FILE, "--plots", plots,
               "--out", runs, (char *)NULL);
        _exit(127);
    }
    const double t0 = now_s();
    int wstatus = 0, status = -1;
    for (;;) {
        pid_t got = waitpid(pid, &wstatus, WNOHANG);
        assert_true(got == 0 || got == pid);
        if (got == pid) break;
        if (now_s() - t0 > TIMEOUT_S) {
            kill(pid, SIGKILL);
            waitpid(pid, &wstatus, 0);
            print_log_tail();
            print_error("tools/reproduce.sh did not finish within %.0f s (hang?)\n", TIMEOUT_S);
            fail();
        }
        sleep_ms(50);
    }
    status = WIFEXITED(wstatus) ? WEXITSTATUS(wstatus) : 128 + (WIFSIGNALED(wstatus) ? WTERMSIG(wstatus) : 0);
    if (status != 0) {
        print_log_tail();
        print_error("tools/reproduce.sh exit status %d%s\n", status,
                    status == 127 ? " (could not run bash)" : "");
    }
    if (status == 126 || status == 127 || status >= 128) fail();

    /* provenance: this sweep, exit status 0 */
    char path[PATH_LEN + 64];
    snprintf(path, sizeof path, "%s/provenance.csv", plots);
    Csv p;
    assert_true(csv_read(&p, path));
    assert_int_equal(p.nrow, 1);
    assert_string_equal(p.cell[0][csv_col(&p, "sweep")], TABLE);
    assert_string_equal(p.cell[0][csv_col(&p, "exit_status")], "0");
    assert_string_equal(p.cell[0][csv_col(&p, "sweep_file")], SWEEP_FILE);
    csv_free(&p);

    /* every run: status ok, key.txt (only after exit 0), summary.json */
    snprintf(path, sizeof path, "%s/" TABLE ".csv", plots);
    Csv r;
    assert_true(csv_read(&r, path));
    assert_int_equal(r.nrow, NRUNS);
    const int cid = csv_col(&r, "id"), cst = csv_col(&r, "status");
    for (int k = 0; k < r.nrow; k++) {
        if (strcmp(r.cell[k][cst], "ok")) print_error("run %s: status %s\n", r.cell[k][cid], r.cell[k][cst]);
        assert_string_equal(r.cell[k][cst], "ok");
        snprintf(path, sizeof path, "%s/" TABLE "/%s/key.txt", runs, r.cell[k][cid]);
        if (!exists(path)) print_error("%s missing: run %s did not exit 0\n", path, r.cell[k][cid]);
        assert_true(exists(path));
        snprintf(path, sizeof path, "%s/" TABLE "/%s/summary.json", runs, r.cell[k][cid]);
        assert_true(exists(path));
    }
    csv_free(&r);
    g_ran = 1; /* the tables are there: the next tests can look at them */
    assert_int_equal(status, 0);
}

/* A crack speed c of run id: finite, > 0, below the elastic wave speed ce. */
static void check_speed(const char *what, const char *id, double rho, double c, double ce)
{
    if (!(isfinite(c) && c > 0.0 && c < ce))
        print_error("run %s (rho = %g): %s = %g m/s, not finite in (0, c_e = %g m/s)\n", id, rho, what, c, ce);
    assert_true(isfinite(c));
    assert_true(c > 0.0);
    assert_true(c < ce);
}

static void test_speed_rises_with_density(void **state)
{
    (void)state;
    require_pipeline();
    char path[PATH_LEN];
    Csv r, f;
    path_of(path, sizeof path, "plots/" TABLE ".csv");
    assert_true(csv_read(&r, path));
    path_of(path, sizeof path, "plots/" TABLE "_front.csv");
    assert_true(csv_read(&f, path));
    assert_int_equal(r.nrow, NRUNS);
    assert_int_equal(f.nrow, NRUNS);
    const int cid = csv_col(&r, "id"), crho = csv_col(&r, "slab.density"), cE = csv_col(&r, "slab.youngs_modulus");
    const int cwl = csv_col(&r, "crack_speed_wl_front_mps"), cm = csv_col(&r, "crack_speed_mps");
    const int cce = csv_col(&r, "elastic_wave_speed_mps");
    const int fid = csv_col(&f, "id"), fvalid = csv_col(&f, "crack_speed_valid");

    double rho_prev = -INFINITY, wl_prev = -INFINITY, m_prev = -INFINITY;
    const char *m_prev_id = NULL;
    int nvalid = 0;
    for (int k = 0; k < NRUNS; k++) {
        const char *id = r.cell[k][cid];
        assert_string_equal(f.cell[k][fid], id); /* the tables are row by row */
        const double rho = csv_num(&r, k, crho), E = csv_num(&r, k, cE);
        assert_true(isfinite(rho) && rho > rho_prev);
        assert_true(isfinite(E) && E > 0.0);
        const double ce = sqrt(E / rho);
        assert_true(fabs(csv_num(&r, k, cce) - ce) <= 1e-6 * ce);

        const double wl = csv_num(&r, k, cwl);
        check_speed("crack_speed_wl_front_mps", id, rho, wl, ce);
        if (!(wl > wl_prev))
            print_error("crack_speed_wl_front_mps does not rise with density: %g m/s at rho = %g, then %g m/s at rho = %g\n",
                        wl_prev, rho_prev, wl, rho);
        assert_true(wl > wl_prev);

        if (!strcmp(f.cell[k][fvalid], "1")) {
            const double m = csv_num(&r, k, cm);
            check_speed("crack_speed_mps", id, rho, m, ce);
            if (!(m > m_prev))
                print_error("crack_speed_mps does not rise with density: %g m/s (%s), then %g m/s (%s, rho = %g)\n",
                            m_prev, m_prev_id, m, id, rho);
            assert_true(m > m_prev);
            m_prev = m;
            m_prev_id = id;
            nvalid++;
        }
        rho_prev = rho;
        wl_prev = wl;
    }
    if (nvalid < 2) print_error("only %d runs with crack_speed_valid: the marker speed cannot be compared\n", nvalid);
    assert_true(nvalid >= 2);
    csv_free(&r);
    csv_free(&f);
}

static void check_png(const char *name)
{
    char path[PATH_LEN];
    path_of(path, sizeof path, name);
    FILE *fp = fopen(path, "rb");
    if (!fp) print_error("%s was not drawn\n", path);
    assert_non_null(fp);
    unsigned char sig[8] = { 0 };
    const size_t n = fread(sig, 1, sizeof sig, fp);
    fclose(fp);
    static const unsigned char png[8] = { 0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n' };
    if (n != 8 || memcmp(sig, png, 8)) print_error("%s is empty or not a PNG (%zu bytes read)\n", path, n);
    assert_int_equal(n, 8);
    assert_memory_equal(sig, png, 8);
}

static void test_figure_drawn(void **state)
{
    (void)state;
    require_pipeline();
    check_png("plots/case1.png"); /* Fig. 12b: c vs density */
    check_png("plots/fig15.png");
}

/* tools/repro_report.sh on the pipeline's tables: the measured section of
 * REPRODUCTION.md, printed (a DIR argument leaves the page alone), carries the
 * reduced sweep's speeds and the Fig. 15 row. */
static void test_report_measured(void **state)
{
    (void)state;
    require_pipeline();
    char plots[PATH_LEN], cmd[2 * PATH_LEN];
    path_of(plots, sizeof plots, "plots");
    snprintf(cmd, sizeof cmd, "cd '%s' && sh tools/repro_report.sh '%s'", g_root, plots);
    FILE *p = popen(cmd, "r");
    assert_non_null(p);
    static char out[1 << 16];
    const size_t n = fread(out, 1, sizeof out - 1, p);
    out[n] = '\0';
    const int status = pclose(p);
    if (status != 0) print_error("repro_report.sh: status %d, output:\n%s\n", status, out);
    assert_int_equal(status, 0);
    tu_assert_contains(out, "<!-- BEGIN MEASURED (tools/repro_report.sh) -->");
    tu_assert_contains(out, "<!-- END MEASURED -->");
    const char *row = strstr(out, "| case #1 c at ρ = 100 / 300, WL front |");
    if (!row) print_error("no case #1 speed row in:\n%s\n", out);
    assert_non_null(row);
    const char *eol = strchr(row, '\n');
    assert_non_null(eol);
    const char *na = strstr(row, "n/a");
    assert_true(!na || na > eol); /* both densities of the reduced sweep were measured */
    tu_assert_contains(out, "| 15 σxx^m / beam theory vs ρ | 100: ");
}

/* ---- main ------------------------------------------------------------------- */

int main(void)
{
    const char *root = getenv("SNOWDEM_ROOT");
    char cwd[PATH_LEN / 4];
    if (!getcwd(cwd, sizeof cwd)) return 1;
    if (!root || !root[0]) root = ".";
    if (root[0] == '/') snprintf(g_root, sizeof g_root, "%s", root);
    else snprintf(g_root, sizeof g_root, "%s/%s", cwd, root);
    snprintf(g_dir, sizeof g_dir, "/tmp/snowdem-test-repro-XXXXXX");
    if (!mkdtemp(g_dir)) {
        perror("mkdtemp");
        return 1;
    }
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_gnuplot_available),
        cmocka_unit_test(test_pipeline_runs),
        cmocka_unit_test(test_speed_rises_with_density),
        cmocka_unit_test(test_figure_drawn),
        cmocka_unit_test(test_report_measured),
    };
    int failed = cmocka_run_group_tests_name("repro", tests, NULL, NULL);
    if (failed) fprintf(stderr, "test_repro: outputs kept in %s\n", g_dir);
    else remove_tree(g_dir);
    return failed;
}
