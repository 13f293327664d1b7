/* test_cli.c -- the `pst` command line, run as a child process.
 *
 * Verifies src/main.c end to end by running bin/pst (found under
 * $SNOWDEM_ROOT, default ".") on scene files written to a mkdtemp directory:
 *   - bad input: exit status 2, exactly one message on stderr naming where
 *     the error is (scene path and line, or the --set argument), the key
 *     (section.key) and what is allowed (range, known names or the bound),
 *     and no output directory created.  Cases: unknown section, unknown key,
 *     value out of range, value not a number, missing scene file, --set out
 *     of range / malformed / unknown key, contradictory settings
 *     (weak_layer.thickness < 2 slab.grain_radius, slab.youngs_modulus too
 *     low for a positive bond stiffness, saw.mode = blade without contacts),
 *     run.dt_factor = 1.5 above the stable bound, unknown option, bad
 *     --threads, no scene argument, no command, unknown command;
 *   - --help and --list-keys exit 0 and print usage / one row per key;
 *     --help on every subcommand, pst help [COMMAND] and --version exit 0;
 *   - one option table per subcommand: a foreign option (naming the command
 *     it belongs to), an abbreviation and a --set without '=' refused, exit 2;
 *   - a tiny valid run exits 0 and commits summary.json (with its main keys),
 *     timeseries.csv, markers.csv and breaks.csv, leaving no temporaries;
 *   - output.vtk_interval with output.vtk_times, and the grains.pvd /
 *     bonds.pvd collections listing every dump;
 *   - SIGINT during a longer run: exit status 130, summary.json complete and
 *     marked "interrupted": true, timeseries.csv ending with a whole line.
 */
#include "testutil.h"

#include "jsontest.h"

#include <dirent.h>
#include <errno.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#define PATH_LEN 4096
#include "fsutil.h"
#include "child.h"

static char g_pst[PATH_LEN];  /* the binary under test */
static char g_root[PATH_LEN - 64]; /* repository root */
static char *g_dir;           /* mkdtemp directory of this test binary */

/* Number of keys in params.def, for the --list-keys row count. */
static const char *const ALL_KEYS[] = {
#define PARAM(sec, key, type, def, lo, hi, unit, doc) #sec "." #key,
#include "core/params.def"
#undef PARAM
};
#define N_KEYS (sizeof ALL_KEYS / sizeof ALL_KEYS[0])

/* Settings of a tiny but complete run (80 mobile grains, a few hundred steps). */
#define TINY_SETS                                                                           \
    "--set", "geometry.column_length=0.3", "--set", "slab.thickness=0.04", "--set",         \
        "run.settle_time=0.001", "--set", "output.plots=off", "--set", "output.vtk_times=", \
        "--set", "output.snapshot_times="

/* ---- small helpers -------------------------------------------------------- */

/* A fresh directory per test case: scene files go in, `out` must (not) appear. */
typedef struct {
    char dir[PATH_LEN], out[PATH_LEN + 8], scene[PATH_LEN + 16];
} Case;

static void case_init(Case *c, const char *name)
{
    snprintf(c->dir, sizeof c->dir, "%s/%s", g_dir, name);
    remove_tree(c->dir);
    assert_int_equal(mkdir(c->dir, 0700), 0);
    snprintf(c->out, sizeof c->out, "%s/out", c->dir);
    snprintf(c->scene, sizeof c->scene, "%s/scene.ini", c->dir);
}

static void case_scene(Case *c, const char *text)
{
    char *path = tu_write_temp(c->dir, "scene.ini", text);
    assert_string_equal(path, c->scene);
    free(path);
}

/* ---- running bin/pst ------------------------------------------------------- */

/* bin/pst args... (child.h's run_child: killed and failed after 60 s). */
static Result run_pst(const char *const *args) { return run_child(g_pst, args, g_dir, 60.0, "bin/pst"); }

/* Bad input: status 2, nothing on stdout, one line "pst: error: ..." on
 * stderr holding every fragment, and no output directory.  Returns the
 * result (freed by the caller) for further checks. */
static Result expect_bad_input_(const char *const *args, const char *out_dir,
                                const char *const *frags)
{
    Result r = run_pst(args);
    if (r.status != 2) print_error("stderr: %s\n", r.err);
    assert_int_equal(r.status, 2);
    assert_string_equal(r.out, "");
    assert_int_equal(strncmp(r.err, "pst: error: ", 12), 0);
    size_t n = strlen(r.err);
    assert_true(n > 12 && r.err[n - 1] == '\n');
    if (strchr(r.err, '\n') != r.err + n - 1) print_error("more than one line: %s", r.err);
    assert_true(strchr(r.err, '\n') == r.err + n - 1);
    for (; *frags; frags++) tu_assert_contains(r.err, *frags);
    if (out_dir && exists(out_dir)) print_error("output directory '%s' was created\n", out_dir);
    if (out_dir) assert_false(exists(out_dir));
    return r;
}

#define FRAGS(...) ((const char *const[]){ __VA_ARGS__, NULL })

static void expect_bad_input(const char *const *args, const char *out_dir, const char *const *frags)
{
    Result r = expect_bad_input_(args, out_dir, frags);
    result_free(&r);
}

/* file:line: prefix of a message about line `line` of the case's scene. */
static const char *where(const Case *c, int line)
{
    static char buf[PATH_LEN + 64];
    snprintf(buf, sizeof buf, "%s:%d: ", c->scene, line);
    return buf;
}

/* ---- bad scene files -------------------------------------------------------- */

static void test_unknown_section(void **state)
{
    (void)state;
    Case c;
    case_init(&c, "unknown_section");
    case_scene(&c, "[slab]\ndensity = 250\n\n[foo]\nx = 1\n");
    expect_bad_input(ARGS("run", c.scene, "--out", c.out), c.out,
                     FRAGS(where(&c, 4), "unknown section [foo]",
                           "known sections: slab, weak_layer, contact, geometry, saw, run, effects, output"));
}

static void test_unknown_key(void **state)
{
    (void)state;
    Case c;
    case_init(&c, "unknown_key");
    case_scene(&c, "[slab]\ndensity = 250\nfoo = 1\n");
    expect_bad_input(ARGS("run", c.scene, "--out", c.out), c.out,
                     FRAGS(where(&c, 3), "unknown key 'foo' in section [slab]",
                           "known keys: density, youngs_modulus, tensile_strength"));
}

static void test_out_of_range(void **state)
{
    (void)state;
    Case c;
    case_init(&c, "out_of_range");
    case_scene(&c, "# comment\n[slab]\n\ndensity = 2000\n");
    expect_bad_input(ARGS("run", c.scene, "--out", c.out), c.out,
                     FRAGS(where(&c, 4), "slab.density = 2000 is out of range: allowed 20 .. 900 kg/m^3"));
    /* an integer key and a key with "inf" allowed */
    case_scene(&c, "[run]\nthreads = 300\n");
    expect_bad_input(ARGS("run", c.scene, "--out", c.out), c.out,
                     FRAGS(where(&c, 2), "run.threads = 300", "allowed 0 .. 256"));
    case_scene(&c, "[saw]\nspeed = 2\nstop_x = 60\n");
    expect_bad_input(ARGS("run", c.scene, "--out", c.out), c.out,
                     FRAGS(where(&c, 3), "saw.stop_x = 60", "allowed 0 .. 50 m or inf"));
}

static void test_not_a_number(void **state)
{
    (void)state;
    Case c;
    case_init(&c, "not_a_number");
    case_scene(&c, "[geometry]\ncolumn_length = two\n");
    expect_bad_input(ARGS("run", c.scene, "--out", c.out), c.out,
                     FRAGS(where(&c, 2), "geometry.column_length = two is not a number",
                           "allowed 0.1 .. 50 m"));
    case_scene(&c, "[effects]\ngravity = maybe\n");
    expect_bad_input(ARGS("run", c.scene, "--out", c.out), c.out,
                     FRAGS(where(&c, 2), "effects.gravity = maybe", "allowed on/off"));
}

static void test_missing_scene(void **state)
{
    (void)state;
    Case c;
    case_init(&c, "missing_scene");
    char expected[2 * PATH_LEN];
    snprintf(expected, sizeof expected, "cannot open scene file '%s': %s", c.scene, strerror(ENOENT));
    expect_bad_input(ARGS("run", c.scene, "--out", c.out), c.out, FRAGS(expected));
}

/* ---- --set ------------------------------------------------------------------ */

/* A --set error names the --set argument (the source of the value) instead
 * of a file line. */
static void test_set_out_of_range(void **state)
{
    (void)state;
    Case c;
    case_init(&c, "set_out_of_range");
    case_scene(&c, "[slab]\ndensity = 250\n");
    expect_bad_input(ARGS("run", c.scene, "--out", c.out, "--set", "saw.speed=500"), c.out,
                     FRAGS("--set saw.speed=500: saw.speed = 500 is out of range: allowed 0.01 .. 100 m/s"));
    expect_bad_input(ARGS("run", c.scene, "--out", c.out, "--set", "slab.density=300", "--set",
                          "output.vtk_times=0.1,200"),
                     c.out, FRAGS("--set output.vtk_times=0.1,200: ", "output.vtk_times", "allowed 0 .. 100 s"));
}

static void test_set_malformed(void **state)
{
    (void)state;
    Case c;
    case_init(&c, "set_malformed");
    case_scene(&c, "[slab]\ndensity = 250\n");
    expect_bad_input(ARGS("run", c.scene, "--out", c.out, "--set", "slab.density"), c.out,
                     FRAGS("--set slab.density: expected the form section.key=value"));
    expect_bad_input(ARGS("run", c.scene, "--out", c.out, "--set", "density=300"), c.out,
                     FRAGS("--set density=300: expected the form section.key=value"));
    expect_bad_input(ARGS("run", c.scene, "--out", c.out, "--set", "slab.foo=1"), c.out,
                     FRAGS("--set slab.foo=1: ", "unknown key 'foo' in section [slab]", "known keys: density"));
    expect_bad_input(ARGS("run", c.scene, "--out", c.out, "--set", "slab.density=abc"), c.out,
                     FRAGS("--set slab.density=abc: ", "slab.density = abc is not a number",
                           "allowed 20 .. 900 kg/m^3"));
    /* --set without its argument */
    expect_bad_input(ARGS("run", c.scene, "--out", c.out, "--set"), c.out,
                     FRAGS("option '--set' needs a value", "pst run --help"));
    /* a value given as the next word: the '=' shown */
    expect_bad_input(ARGS("run", c.scene, "--out", c.out, "--set", "slab.density", "300"), c.out,
                     FRAGS("--set slab.density: expected the form section.key=value; did you mean --set slab.density=300?"));
}

/* ---- contradictory settings ---------------------------------------------------- */

/* The cross-key checks name the keys and the bound.  The values come from the
 * scene file (or --set), so the message also names the scene.  (Before main.c
 * prefixed cross-key and run_prepare() messages with the scene path, the
 * scene-path assertions below failed.) */
static void expect_contradiction(const Case *c, const char *const *frags)
{
    Result r = expect_bad_input_(ARGS("run", c->scene, "--out", c->out), c->out, frags);
    tu_assert_contains(r.err, c->scene);
    result_free(&r);
}

static void test_contradiction_wl_thickness(void **state)
{
    (void)state;
    Case c;
    case_init(&c, "contradiction_wl");
    case_scene(&c, "[slab]\ngrain_radius = 0.01\n[weak_layer]\nthickness = 0.015\n");
    expect_contradiction(&c, FRAGS("weak_layer.thickness = 0.015 m",
                                   "must be >= (2 + sqrt 3) * r_wl = 0.0186603 m"));
}

static void test_contradiction_youngs_modulus(void **state)
{
    (void)state;
    Case c;
    case_init(&c, "contradiction_e");
    case_scene(&c, "[slab]\nyoungs_modulus = 2e5\n");
    expect_contradiction(&c, FRAGS("slab.youngs_modulus = 200000 Pa",
                                   "must be > contact.normal_stiffness / (pi * 0.01 m) = 318310 Pa"));
}

static void test_contradiction_blade_without_contacts(void **state)
{
    (void)state;
    Case c;
    case_init(&c, "contradiction_blade");
    case_scene(&c, "[saw]\nmode = blade\n[effects]\ncontacts = off\n");
    expect_contradiction(&c, FRAGS("saw.mode = blade", "effects.contacts = on", "saw.mode = cut"));
}

static void test_dt_factor_above_bound(void **state)
{
    (void)state;
    Case c;
    case_init(&c, "dt_factor");
    case_scene(&c, "[geometry]\ncolumn_length = 0.3\n[run]\ndt_factor = 1.5\n");
    Result r = expect_bad_input_(ARGS("run", c.scene, "--out", c.out), c.out,
                                 FRAGS("run.dt_factor = 1.5", "stable bound", "dt_crit = ", "allowed 0.001 .. 1"));
    /* the bound is a number, and dt = 1.5 dt_crit exceeds it */
    const char *b = strstr(r.err, "dt_crit = ");
    char *end;
    double dt_crit = strtod(b + strlen("dt_crit = "), &end);
    assert_true(end != b + strlen("dt_crit = "));
    assert_true(dt_crit > 0 && dt_crit < 1e-2);
    const char *d = strstr(r.err, "dt = ");
    assert_non_null(d);
    double dt = strtod(d + strlen("dt = "), NULL);
    assert_true(dt > dt_crit);
    tu_assert_contains(r.err, c.scene);
    result_free(&r);
}

/* ---- the command line itself ---------------------------------------------------- */

static void test_unknown_option(void **state)
{
    (void)state;
    Case c;
    case_init(&c, "unknown_option");
    case_scene(&c, "[slab]\ndensity = 250\n");
    expect_bad_input(ARGS("run", c.scene, "--out", c.out, "--bogus"), c.out,
                     FRAGS("unknown option '--bogus'", "pst run takes --out, --threads, --set", "see pst run --help"));
    expect_bad_input(ARGS("run", c.scene, "--out", c.out, "--threads", "0"), c.out,
                     FRAGS("--threads 0: allowed 1 .. 256"));
    expect_bad_input(ARGS("run", c.scene, "--out", c.out, "--threads", "two"), c.out,
                     FRAGS("--threads two: allowed 1 .. 256"));
    expect_bad_input(ARGS("run", c.scene, c.scene, "--out", c.out), c.out,
                     FRAGS("unexpected argument"));
    /* pst calibrate critical-length --tolerance REL: REL in (0, 0.5] */
    const char *const bad_tol[] = { "0", "0.6", "abc", "-0.1" };
    for (size_t k = 0; k < sizeof bad_tol / sizeof bad_tol[0]; k++)
        expect_bad_input(ARGS("calibrate", "critical-length", c.scene, "--target", "0.15", "--tolerance", bad_tol[k]),
                         NULL, FRAGS("--tolerance ", bad_tol[k], ": allowed a relative width in (0, 0.5]"));
    expect_bad_input(ARGS("critical-length", c.scene, "--tolerance", "0.1"), NULL,
                     FRAGS("unknown option '--tolerance'", "--tolerance is an option of pst calibrate critical-length"));
}

static void test_no_scene(void **state)
{
    (void)state;
    Case c;
    case_init(&c, "no_scene");
    expect_bad_input(ARGS("run", "--out", c.out), c.out, FRAGS("needs a scene file"));
    expect_bad_input(ARGS("run"), NULL, FRAGS("needs a scene file"));
    expect_bad_input(ARGS("frobnicate"), NULL, FRAGS("unknown command 'frobnicate'"));
    /* no command at all: usage on stderr, status 2 */
    const char *const none[] = { NULL };
    Result r = run_pst(none);
    assert_int_equal(r.status, 2);
    tu_assert_contains(r.err, "usage: pst run SCENE.ini");
    assert_string_equal(r.out, "");
    result_free(&r);
}

static void test_help(void **state)
{
    (void)state;
    Result r = run_pst(ARGS("--help"));
    assert_int_equal(r.status, 0);
    tu_assert_contains(r.out, "usage: pst run SCENE.ini [--out DIR] [--threads N] [--set section.key=value]");
    tu_assert_contains(r.out, "--list-keys");
    tu_assert_contains(r.out, "Exit status");
    assert_string_equal(r.err, "");
    result_free(&r);
}

/* --help on every subcommand: its usage on stdout, exit 0; pst help [COMMAND]
 * the same; pst --version. */
static void test_help_everywhere(void **state)
{
    (void)state;
    const struct {
        const char *const *args;
        const char *usage;
    } cases[] = {
        {ARGS("run", "--help"), "usage: pst run SCENE.ini"},
        {ARGS("resume", "--help"), "usage: pst resume DIR"},
        {ARGS("calibrate", "slab", "--help"), "usage: pst calibrate slab SCENE.ini"},
        {ARGS("calibrate", "weak-layer", "-h"), "usage: pst calibrate weak-layer SCENE.ini"},
        {ARGS("calibrate", "critical-length", "--help"), "usage: pst calibrate critical-length SCENE.ini --target A_C"},
        {ARGS("critical-length", "--help"), "usage: pst critical-length SCENE.ini"},
        {ARGS("speed", "--help"), "usage: pst speed MARKERS.csv"},
        {ARGS("sweep", "--help"), "usage: pst sweep FILE.ini"},
        {ARGS("advise", "--help"), "usage: pst advise --density RHO"},
        {ARGS("validate", "--help"), "usage: pst validate FIELD.csv"},
        {ARGS("run", "scene-that-is-not-read.ini", "--help"), "usage: pst run SCENE.ini"},
        {ARGS("help", "run"), "usage: pst run SCENE.ini"},
        {ARGS("help", "calibrate", "slab"), "usage: pst calibrate slab SCENE.ini"},
        {ARGS("help", "sweep"), "usage: pst sweep FILE.ini"},
        {ARGS("help"), "usage: pst run SCENE.ini"},
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        Result r = run_pst(cases[k].args);
        if (r.status != 0 || !strstr(r.out, cases[k].usage))
            print_error("case %zu: status %d, stdout '%.200s', stderr '%.200s'\n", k, r.status, r.out, r.err);
        assert_int_equal(r.status, 0);
        tu_assert_contains(r.out, cases[k].usage);
        assert_string_equal(r.err, "");
        result_free(&r);
    }
    Result r = run_pst(ARGS("--version"));
    assert_int_equal(r.status, 0);
    tu_assert_contains(r.out, "pst (snowdem) ");
    result_free(&r);
    r = run_pst(ARGS("help", "frobnicate"));
    assert_int_equal(r.status, 2);
    tu_assert_contains(r.err, "unknown command 'frobnicate'");
    result_free(&r);
}

/* One option table per subcommand: an option of another command is refused
 * (exit 2, nothing written) naming the command's own options and the one it
 * belongs to; an abbreviation, which getopt alone would take, is refused
 * naming the option in full. */
static void test_option_grammar(void **state)
{
    (void)state;
    Case c;
    case_init(&c, "grammar");
    case_scene(&c, "[slab]\ndensity = 250\n");
    expect_bad_input(ARGS("run", c.scene, "--out", c.out, "--target", "0.1"), c.out,
                     FRAGS("unknown option '--target'", "see pst run --help",
                           "--target is an option of pst calibrate critical-length"));
    expect_bad_input(ARGS("run", c.scene, "--out", c.out, "--thread", "1"), c.out,
                     FRAGS("option '--thread' abbreviates --threads: write it in full", "pst run --help"));
    expect_bad_input(ARGS("run", c.scene, "--out", c.out, "--thr=1"), c.out,
                     FRAGS("option '--thr' abbreviates --threads"));
    expect_bad_input(ARGS("run", c.scene, "--out", c.out, "--forms", "3"), c.out,
                     FRAGS("unknown option '--forms'", "--forms is an option of pst calibrate weak-layer"));
    expect_bad_input(ARGS("resume", c.dir, "--set", "slab.density=300"), NULL,
                     FRAGS("unknown option '--set'", "pst resume takes --threads, --quiet, --checkpoint-every, --help"));
    expect_bad_input(ARGS("resume", c.dir, "--out", c.out), c.out, FRAGS("unknown option '--out'"));
    expect_bad_input(ARGS("calibrate", "slab", c.scene, "--out", c.out, "--threads", "2"), c.out,
                     FRAGS("unknown option '--threads'", "pst calibrate slab takes --out, --set, --help"));
    expect_bad_input(ARGS("speed", c.scene, "--out", c.out), c.out, FRAGS("unknown option '--out'", "pst speed takes --json"));
    expect_bad_input(ARGS("sweep", c.scene, "--thread", "2"), NULL, FRAGS("unknown option '--thread'", "pst sweep takes"));
    expect_bad_input(ARGS("sweep", c.scene, "--qui"), NULL, FRAGS("option '--qui' abbreviates --quick"));
    expect_bad_input(ARGS("sweep", c.scene, "--set", "slab.density", "300"), NULL,
                     FRAGS("did you mean --set slab.density=300?"));
    expect_bad_input(ARGS("advise", "--dens", "150"), NULL, FRAGS("option '--dens' abbreviates --density"));
    expect_bad_input(ARGS("validate", c.scene, "--tab", "x.csv"), NULL, FRAGS("option '--tab' abbreviates --table"));
}

static void test_list_keys(void **state)
{
    (void)state;
    Result r = run_pst(ARGS("--list-keys"));
    assert_int_equal(r.status, 0);
    assert_string_equal(r.err, "");
    tu_assert_contains(r.out, "## [slab]\n");
    tu_assert_contains(r.out, "## [output]\n");
    tu_assert_contains(r.out, "| key | default | allowed | unit | meaning |");
    tu_assert_contains(r.out, "| `density` | `250` | 20 .. 900 | kg/m^3 |");
    tu_assert_contains(r.out, "| `dt_factor` | `0.1` |");
    /* one row per key of params.def, each under its section */
    size_t rows = 0;
    for (const char *s = strstr(r.out, "\n| `"); s; s = strstr(s + 1, "\n| `")) rows++;
    assert_int_equal(rows, N_KEYS);
    for (size_t k = 0; k < N_KEYS; k++) {
        char head[64], row[80];
        const char *dot = strchr(ALL_KEYS[k], '.');
        snprintf(head, sizeof head, "## [%.*s]\n", (int)(dot - ALL_KEYS[k]), ALL_KEYS[k]);
        snprintf(row, sizeof row, "\n| `%s` | ", dot + 1);
        const char *h = strstr(r.out, head);
        assert_non_null(h);
        const char *next = strstr(h + 1, "## [");
        const char *w = strstr(h, row);
        if (!w || (next && w > next)) print_error("no row for %s\n", ALL_KEYS[k]);
        assert_true(w && (!next || w < next));
    }
    result_free(&r);
}

/* ---- runs ------------------------------------------------------------------------ */

/* No ".NAME.tmp" left in dir. */
static void assert_no_temporaries(const char *dir)
{
    DIR *d = opendir(dir);
    assert_non_null(d);
    struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        size_t n = strlen(e->d_name);
        int tmp = e->d_name[0] == '.' && n > 4 && !strcmp(e->d_name + n - 4, ".tmp");
        if (tmp) print_error("temporary file left in %s: %s\n", dir, e->d_name);
        assert_false(tmp);
    }
    closedir(d);
}

static char *read_output(const Case *c, const char *name)
{
    char path[2 * PATH_LEN];
    snprintf(path, sizeof path, "%s/%s", c->out, name);
    char *text = slurp_file(path);
    if (!text) print_error("cannot read %s\n", path);
    assert_non_null(text);
    return text;
}

static int ends_with(const char *s, const char *tail)
{
    size_t n = strlen(s), m = strlen(tail);
    return n >= m && !strcmp(s + n - m, tail);
}

static void test_tiny_run(void **state)
{
    (void)state;
    Case c;
    char scene[PATH_LEN + 32];
    case_init(&c, "tiny_run");
    snprintf(scene, sizeof scene, "%s/params/pst_default.ini", g_root);
    Result r = run_pst(ARGS("run", scene, "--out", c.out, "--threads", "2", "--quiet", TINY_SETS,
                            "--set", "run.t_end=0.002"));
    if (r.status != 0) print_error("stderr: %s\n", r.err);
    assert_int_equal(r.status, 0);
    tu_assert_contains(r.err, "pst: done:");
    result_free(&r);

    static const char *const files[] = { "summary.json", "timeseries.csv", "markers.csv", "breaks.csv" };
    for (size_t k = 0; k < sizeof files / sizeof files[0]; k++) {
        char *text = read_output(&c, files[k]);
        assert_true(strlen(text) > 0 && ends_with(text, "\n"));
        free(text);
    }
    assert_no_temporaries(c.out);

    char *json = read_output(&c, "summary.json");
    static const char *const keys[] = { "\"particles\"", "\"bonds_initial\"", "\"bonds_broken\"",
                                        "\"steps\"", "\"dt_s\"", "\"t_end_s\"", "\"wall_time_s\"",
                                        "\"threads\"", "\"effects\"", "\"porosity\"", "\"analysis\"" };
    for (size_t k = 0; k < sizeof keys / sizeof keys[0]; k++) tu_assert_contains(json, keys[k]);
    tu_assert_contains(json, "\"interrupted\": false");
    /* a scene this small runs on one thread whatever the machine has
     * (src/run/drive.c, RUN_PARALLEL_MIN_GRAINS), and the record says so */
    tu_assert_close(json_get_number(json, "threads"), 1.0, 0.0, 0.0);
    /* docs/MODEL.md section 1: the square packing's porosity is 1 - pi/4 */
    tu_assert_close(json_get_number(json, "porosity.slab"), 1.0 - M_PI / 4.0, 1e-12, 0.0);
    assert_int_equal(json[0], '{');
    assert_true(ends_with(json, "}\n"));
    free(json);

    char *ts = read_output(&c, "timeseries.csv");
    assert_int_equal(strncmp(ts, "t_s,", 4), 0);
    size_t lines = 0;
    for (const char *s = ts; (s = strchr(s, '\n')) != NULL; s++) lines++;
    assert_true(lines >= 3); /* header, t = 0, t = 0.001 s (output.interval) */
    free(ts);
    char *br = read_output(&c, "breaks.csv");
    assert_int_equal(strncmp(br, "t_s,bond,i,j,kind,mode,x_m,y_m\n", 31), 0);
    free(br);
}

/* output.vtk_interval beside output.vtk_times: a dump every 1 ms and at the
 * listed 2.5 ms and 3 ms (3 ms given both ways: dumped once), names with the
 * decimals the times need, and grains.pvd / bonds.pvd listing every dump
 * in time order, each file present. */
static void test_vtk_series(void **state)
{
    (void)state;
    Case c;
    char scene[PATH_LEN + 32];
    case_init(&c, "vtk_series");
    snprintf(scene, sizeof scene, "%s/params/pst_default.ini", g_root);
    Result r = run_pst(ARGS("run", scene, "--out", c.out, "--quiet", TINY_SETS, "--set", "run.t_end=0.004",
                            "--set", "output.vtk_interval=0.001", "--set", "output.vtk_times=0.0025,0.003"));
    if (r.status != 0) print_error("stderr: %s\n", r.err);
    assert_int_equal(r.status, 0);
    result_free(&r);
    static const char *const times[] = { "0.0000", "0.0010", "0.0020", "0.0025", "0.0030", "0.0040" };
    for (int what = 0; what < 2; what++) {
        char name[64];
        snprintf(name, sizeof name, "%s.pvd", what ? "bonds" : "grains");
        char *pvd = read_output(&c, name);
        tu_assert_contains(pvd, "<VTKFile type=\"Collection\"");
        int n = 0;
        const char *at = pvd;
        for (const char *d = pvd; (d = strstr(d, "<DataSet ")) != NULL; d++) n++;
        assert_int_equal(n, 6);
        for (size_t k = 0; k < sizeof times / sizeof times[0]; k++) {
            char want[96], vtk[64];
            snprintf(vtk, sizeof vtk, "%s_%s.vtp", what ? "bonds" : "grains", times[k]);
            snprintf(want, sizeof want, "file=\"%s\"", vtk);
            const char *hit = strstr(at, want);
            if (!hit) print_error("%s: no %s after the earlier dumps\n", name, want);
            assert_non_null(hit);
            at = hit;
            free(read_output(&c, vtk)); /* it exists */
        }
        free(pvd);
    }
    assert_no_temporaries(c.out);
}

static void test_interrupted_run(void **state)
{
    (void)state;
    Case c;
    char scene[PATH_LEN + 32], tmp[2 * PATH_LEN], out_path[PATH_LEN + 16], err_path[PATH_LEN + 16];
    case_init(&c, "interrupted");
    snprintf(scene, sizeof scene, "%s/params/pst_default.ini", g_root);
    snprintf(out_path, sizeof out_path, "%s/stdout.txt", c.dir);
    snprintf(err_path, sizeof err_path, "%s/stderr.txt", c.dir);
    double t0 = now_s();
    pid_t pid = spawn_child(g_pst,
                            ARGS("run", scene, "--out", c.out, "--threads", "2", "--quiet", TINY_SETS,
                                 "--set", "run.t_end=5"),
                            out_path, err_path);
    /* The streamed timeseries appears once run_pst has installed its signal
     * handlers and settled; interrupt ~1 s after the start, not before. */
    snprintf(tmp, sizeof tmp, "%s/.timeseries.csv.tmp", c.out);
    int running = 1;
    while (!exists(tmp) && now_s() - t0 < 30.0) {
        if (waitpid(pid, NULL, WNOHANG) == pid) { running = 0; break; }
        sleep_ms(10);
    }
    if (!running || !exists(tmp)) {
        if (running) { kill(pid, SIGKILL); waitpid(pid, NULL, 0); }
        print_error("the run did not start streaming %s\n", tmp);
        fail();
    }
    double waited = now_s() - t0;
    if (waited < 1.0) sleep_ms((long)(1000.0 * (1.0 - waited)));
    assert_int_equal(kill(pid, SIGINT), 0);
    int status = wait_child(pid, 30.0, "bin/pst");
    char *err = slurp_file(err_path);
    if (status != 130) print_error("stderr: %s\n", err ? err : "(none)");
    free(err);
    assert_int_equal(status, 130);

    char *json = read_output(&c, "summary.json");
    assert_int_equal(json[0], '{');
    assert_true(ends_with(json, "}\n"));
    tu_assert_contains(json, "\"interrupted\": true");
    tu_assert_contains(json, "\"analysis\"");
    /* stopped early: the clock is well short of t_end = 5 s */
    const char *te = strstr(json, "\"t_end_s\": ");
    assert_non_null(te);
    double t_end = strtod(te + strlen("\"t_end_s\": "), NULL);
    assert_true(t_end >= 0.0 && t_end < 5.0);
    free(json);

    char *ts = read_output(&c, "timeseries.csv");
    assert_int_equal(strncmp(ts, "t_s,", 4), 0);
    assert_true(ends_with(ts, "\n"));
    free(ts);
    assert_no_temporaries(c.out);
}

/* ---- main ------------------------------------------------------------------------ */

static int setup(void **state)
{
    (void)state;
    return find_pst("test_cli", 0, g_root, sizeof g_root, g_pst, sizeof g_pst);
}

int main(void)
{
    g_dir = make_temp_dir("cli");
    if (!g_dir) return 1;
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_unknown_section),
        cmocka_unit_test(test_unknown_key),
        cmocka_unit_test(test_out_of_range),
        cmocka_unit_test(test_not_a_number),
        cmocka_unit_test(test_missing_scene),
        cmocka_unit_test(test_set_out_of_range),
        cmocka_unit_test(test_set_malformed),
        cmocka_unit_test(test_contradiction_wl_thickness),
        cmocka_unit_test(test_contradiction_youngs_modulus),
        cmocka_unit_test(test_contradiction_blade_without_contacts),
        cmocka_unit_test(test_dt_factor_above_bound),
        cmocka_unit_test(test_unknown_option),
        cmocka_unit_test(test_no_scene),
        cmocka_unit_test(test_help),
        cmocka_unit_test(test_help_everywhere),
        cmocka_unit_test(test_option_grammar),
        cmocka_unit_test(test_list_keys),
        cmocka_unit_test(test_tiny_run),
        cmocka_unit_test(test_vtk_series),
        cmocka_unit_test(test_interrupted_run),
    };
    int failed = cmocka_run_group_tests_name("cli", tests, setup, NULL);
    remove_tree(g_dir);
    return failed;
}
