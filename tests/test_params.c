/* test_params.c -- unit tests of src/core/params.c.
 *
 * Covers: defaults from params.def, reading scene files (valid and each kind
 * of bad input, with the file, line, key and allowed range in the message),
 * the value types, --set overrides, the cross-key checks and the JSON and
 * Markdown writers.  Scene files go to a mkdtemp directory under /tmp.
 */
#include "testutil.h"
#include "fsutil.h"

#include "core/params.h"
#include "io/jsonio.h"

#include <errno.h>
#include <math.h>
#include <unistd.h>

#define ERRLEN 1024

static char *g_dir; /* temporary directory for scene files */

/* Every key assigned its own default, as a --set argument. */
static const char *const DEFAULT_SETS[] = {
#define PARAM(sec, key, type, def, lo, hi, unit, doc) #sec "." #key "=" def,
#include "core/params.def"
#undef PARAM
};
#define N_KEYS (sizeof DEFAULT_SETS / sizeof DEFAULT_SETS[0])

/* Writes text as scene file name, reads it over *p, removes it again. */
static int read_scene(Params *p, const char *name, const char *text, char *err)
{
    char *path = tu_write_temp(g_dir, name, text);
    int status = params_read_file(p, path, err, ERRLEN);
    unlink(path);
    free(path);
    return status;
}

/* The scene must fail at name:line with every given fragment in the message,
 * leaving the parameters as they were. */
static void expect_scene_error(const char *name, const char *text, int line, const char *frag1,
                               const char *frag2)
{
    Params p, before;
    char err[ERRLEN], where[128];
    params_defaults(&p);
    memcpy(&before, &p, sizeof p);
    assert_int_not_equal(read_scene(&p, name, text, err), 0);
    snprintf(where, sizeof where, "%s:%d: ", name, line);
    tu_assert_contains(err, g_dir);
    tu_assert_contains(err, where);
    if (frag1) tu_assert_contains(err, frag1);
    if (frag2) tu_assert_contains(err, frag2);
    assert_null(strchr(err, '\n'));
    assert_memory_equal(&p, &before, sizeof p);
}

static void expect_set_error(const char *assignment, const char *frag1, const char *frag2)
{
    Params p, before;
    char err[ERRLEN], where[256];
    params_defaults(&p);
    memcpy(&before, &p, sizeof p);
    assert_int_not_equal(params_set(&p, assignment, err, sizeof err), 0);
    snprintf(where, sizeof where, "--set %s: ", assignment);
    tu_assert_contains(err, where);
    if (frag1) tu_assert_contains(err, frag1);
    if (frag2) tu_assert_contains(err, frag2);
    assert_memory_equal(&p, &before, sizeof p);
}

static Params set_ok(const char *assignment)
{
    Params p;
    char err[ERRLEN] = "";
    params_defaults(&p);
    int status = params_set(&p, assignment, err, sizeof err);
    if (status) print_error("%s\n", err);
    assert_int_equal(status, 0);
    return p;
}

/* Everything written to f so far, as a malloc'd string; closes f.  (A
 * tmpfile rather than open_memstream, which trips gcc's -Wdangling-pointer.) */
static char *slurp(FILE *f)
{
    long n = ftell(f);
    assert_true(n >= 0);
    char *text = malloc((size_t)n + 1);
    assert_non_null(text);
    rewind(f);
    assert_int_equal(fread(text, 1, (size_t)n, f), (size_t)n);
    text[n] = '\0';
    fclose(f);
    return text;
}

/* params_json in the house layout (jsonio.h). */
static char *capture_json(const Params *p)
{
    json_t *o = params_json(p);
    char *text = jo_dumps(o);
    json_decref(o);
    return text;
}

static char *capture_markdown(void)
{
    FILE *f = tmpfile();
    assert_non_null(f);
    params_write_markdown(f);
    return slurp(f);
}

/* ---- defaults ------------------------------------------------------------- */

static void test_defaults_match_table(void **state)
{
    (void)state;
    Params p;
    params_defaults(&p);
    assert_true(p.slab_density == 250);
    assert_true(p.slab_youngs_modulus == 7.8e6);
    assert_true(isfinite(p.slab_tensile_strength));
    assert_true(p.slab_tensile_strength == 1e4);
    assert_true(p.weak_layer_thickness == 0.04);
    assert_true(p.contact_normal_stiffness == 1e4);
    assert_true(p.saw_start_x == -0.2);
    assert_true(isinf(p.saw_stop_x) && p.saw_stop_x > 0);
    assert_int_equal(p.saw_mode, SAW_BLADE);
    assert_int_equal(p.run_threads, 0);
    assert_int_equal(p.effects_gravity, 1);
    assert_int_equal(p.output_plots, 1);
    /* snapshots and VTK dumps at the run's own events (src/run/frames.h) */
    assert_int_equal(p.output_vtk_times.n, 0);
    assert_int_equal(p.output_vtk_times.automatic, 1);
    assert_int_equal(p.output_snapshot_times.n, 0);
    assert_int_equal(p.output_snapshot_times.automatic, 1);
}

static void test_defaults_pass_check(void **state)
{
    (void)state;
    Params p;
    char err[ERRLEN] = "";
    params_defaults(&p);
    int status = params_check(&p, err, sizeof err);
    if (status) print_error("%s\n", err);
    assert_int_equal(status, 0);
}

/* Every key of the table is reachable through --set with its own default. */
static void test_every_key_settable(void **state)
{
    (void)state;
    Params a, b;
    char err[ERRLEN] = "";
    params_defaults(&a);
    memcpy(&b, &a, sizeof a);
    for (size_t i = 0; i < N_KEYS; i++) {
        int status = params_set(&b, DEFAULT_SETS[i], err, sizeof err);
        if (status) print_error("%s\n", err);
        assert_int_equal(status, 0);
    }
    assert_memory_equal(&a, &b, sizeof a);
}

/* ---- valid files ---------------------------------------------------------- */

static void test_read_valid_file(void **state)
{
    (void)state;
    static const char scene[] =
        "# a scene\n"
        "; another comment\n"
        "[slab]\n"
        "density = 300\n"
        "  thickness = 0.3   ; indented, inline comment\n"
        "tensile_strength = INF\n"
        "\n"
        "[saw]\n"
        "mode = cut\n"
        "stop_x = 1.5\n"
        "[run]\n"
        "threads: 4\n"
        "[effects]\n"
        "gravity = off\n"
        "\tfriction = No\n"
        "[output]\n"
        "vtk_times =\n"
        "snapshot_times = 0.1, 0.2,0.5\n";
    Params p;
    char err[ERRLEN] = "";
    params_defaults(&p);
    int status = read_scene(&p, "valid.ini", scene, err);
    if (status) print_error("%s\n", err);
    assert_int_equal(status, 0);
    assert_true(p.slab_density == 300); /* a key given twice is refused: test_file_duplicates */
    assert_true(p.slab_thickness == 0.3);
    assert_true(isinf(p.slab_tensile_strength));
    assert_int_equal(p.saw_mode, SAW_CUT);
    assert_true(p.saw_stop_x == 1.5);
    assert_int_equal(p.run_threads, 4);
    assert_int_equal(p.effects_gravity, 0);
    assert_int_equal(p.effects_friction, 0);
    assert_int_equal(p.effects_bonds, 1);
    assert_int_equal(p.output_vtk_times.n, 0);
    assert_int_equal(p.output_snapshot_times.n, 3);
    assert_true(p.output_snapshot_times.t[1] == 0.2);
    assert_true(p.slab_grain_radius == 0.01); /* untouched keys keep defaults */
}

static void test_read_crlf_and_bom(void **state)
{
    (void)state;
    Params p;
    char err[ERRLEN] = "";
    params_defaults(&p);
    int status = read_scene(&p, "crlf.ini", "\xEF\xBB\xBF[slab]\r\ndensity = 310\r\n", err);
    if (status) print_error("%s\n", err);
    assert_int_equal(status, 0);
    assert_true(p.slab_density == 310);
}

/* ---- bad files ------------------------------------------------------------ */

static void test_file_out_of_range(void **state)
{
    (void)state;
    Params p;
    char err[ERRLEN], expected[ERRLEN];
    params_defaults(&p);
    assert_int_not_equal(read_scene(&p, "range.ini", "# c\n[slab]\ndensity = 2000\n", err), 0);
    snprintf(expected, sizeof expected,
             "%s/range.ini:3: slab.density = 2000 is out of range: allowed 20 .. 900 kg/m^3",
             g_dir);
    assert_string_equal(err, expected);
    expect_scene_error("range2.ini", "[saw]\nspeed = 2\nthickness = 0\n", 3, "saw.thickness",
                       "allowed 0.0001 .. 0.05 m");
}

static void test_file_not_a_number(void **state)
{
    (void)state;
    expect_scene_error("nan.ini", "[slab]\n\ndensity = abc\n", 3,
                       "slab.density = abc is not a number", "(allowed 20 .. 900 kg/m^3)");
    expect_scene_error("unit.ini", "[slab]\ndensity = 250 kg/m^3\n", 2, "slab.density",
                       "is not a number (allowed 20 .. 900 kg/m^3)");
    expect_scene_error("empty.ini", "[geometry]\ncolumn_length =\n", 2, "geometry.column_length",
                       "allowed 0.1 .. 50 m");
}

static void test_file_unknown_key(void **state)
{
    (void)state;
    expect_scene_error("key.ini", "[slab]\ndensity = 300\nfoo = 1\n", 3,
                       "unknown key 'foo' in section [slab]",
                       "; known keys: density, youngs_modulus, tensile_strength");
}

static void test_file_unknown_section(void **state)
{
    (void)state;
    static const char known[] =
        "known sections: slab, weak_layer, contact, geometry, saw, run, effects, output";
    /* reported at the header line, even when the section holds no keys */
    expect_scene_error("sec.ini", "[slab]\ndensity = 300\n\n[foo]\nx = 1\n", 4,
                       "unknown section [foo]", known);
    expect_scene_error("sec2.ini", "[slab]\n[efects]\n", 2, "unknown section [efects]", known);
}

static void test_file_key_outside_section(void **state)
{
    (void)state;
    expect_scene_error("outside.ini", "# header\ndensity = 300\n[slab]\n", 2,
                       "key outside any section", "'density'");
}

static void test_file_syntax_error(void **state)
{
    (void)state;
    expect_scene_error("syn.ini", "[slab]\ndensity 300\n", 2, "syntax error", "'density 300'");
    expect_scene_error("syn2.ini", "[slab]\ndensity = 300\n[saw\n", 3, "syntax error",
                       "'[saw' has no closing ']'");
    /* a syntax error before a bad value is the one reported */
    expect_scene_error("syn3.ini", "[slab]\nfoo\ndensity = abc\n", 2, "syntax error", "'foo'");
}

static void test_file_long_line(void **state)
{
    (void)state;
    char scene[600];
    snprintf(scene, sizeof scene, "[slab]\ndensity = %0400d\n", 250);
    expect_scene_error("long.ini", scene, 2, "line is longer than", NULL);
}

static void test_file_duplicates(void **state)
{
    (void)state;
    /* the later value used to win unnoticed */
    expect_scene_error("dupkey.ini", "[slab]\ndensity = 300\nthickness = 0.3\ndensity = 200\n", 4,
                       "slab.density is given twice (first at line 2)", NULL);
    expect_scene_error("dupkey2.ini", "[slab]\ndensity = 300\n  density: 200\n", 3, "slab.density is given twice", NULL);
    expect_scene_error("dupsec.ini", "[slab]\ndensity = 300\n[saw]\nspeed = 1\n[slab]\nthickness = 0.3\n", 5,
                       "[slab] is given twice (first at line 1)", "give each section once");
    /* one key name in two sections is two keys */
    Params p;
    char err[ERRLEN] = "";
    params_defaults(&p);
    const int st = read_scene(&p, "twosec.ini", "[slab]\nthickness = 0.3\n[weak_layer]\nthickness = 0.05\n", err);
    if (st) print_error("%s\n", err);
    assert_int_equal(st, 0);
    assert_true(p.slab_thickness == 0.3 && p.weak_layer_thickness == 0.05);
}

/* A NUL byte is reported as such (it used to read as an overlong line). */
static void test_file_nul_byte(void **state)
{
    (void)state;
    static const char text[] = "[slab]\ndensity = 3\0000\n";
    char path[512], err[ERRLEN];
    snprintf(path, sizeof path, "%s/nul.ini", g_dir);
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(text, 1, sizeof text - 1, f), sizeof text - 1);
    assert_int_equal(fclose(f), 0);
    Params p;
    params_defaults(&p);
    assert_int_not_equal(params_read_file(&p, path, err, sizeof err), 0);
    tu_assert_contains(err, "nul.ini:2: the line holds a NUL byte");
    unlink(path);
}

/* A Params struct from elsewhere (a checkpoint) is checked field by field. */
static void test_validate_raw(void **state)
{
    (void)state;
    Params p;
    char err[ERRLEN];
    params_defaults(&p);
    assert_int_equal(params_validate(&p, err, sizeof err), 0);
    p.slab_density = NAN;
    assert_int_not_equal(params_validate(&p, err, sizeof err), 0);
    tu_assert_contains(err, "slab.density = nan");
    params_defaults(&p);
    p.slab_tensile_strength = INFINITY; /* DBLINF */
    assert_int_equal(params_validate(&p, err, sizeof err), 0);
    p.slab_density = INFINITY;
    assert_int_not_equal(params_validate(&p, err, sizeof err), 0);
    params_defaults(&p);
    p.effects_saw = 7;
    assert_int_not_equal(params_validate(&p, err, sizeof err), 0);
    tu_assert_contains(err, "effects.saw = 7");
    params_defaults(&p);
    p.output_snapshot_times.automatic = 0; /* the default is auto */
    p.output_snapshot_times.n = PARAM_MAX_TIMES + 1;
    assert_int_not_equal(params_validate(&p, err, sizeof err), 0);
    tu_assert_contains(err, "output.snapshot_times has 33 entries");
    params_defaults(&p);
    p.output_snapshot_times.automatic = 0;
    p.output_snapshot_times.n = 2;
    p.output_snapshot_times.t[0] = 0.2;
    p.output_snapshot_times.t[1] = 0.1;
    assert_int_not_equal(params_validate(&p, err, sizeof err), 0);
    tu_assert_contains(err, "entry 2 = 0.1 is not an ascending time");
    params_defaults(&p);
    p.run_t_end = -1.0;
    assert_int_not_equal(params_validate(&p, err, sizeof err), 0);
    tu_assert_contains(err, "run.t_end = -1");
}

static void test_file_missing(void **state)
{
    (void)state;
    Params p;
    char err[ERRLEN], path[512], expected[ERRLEN];
    params_defaults(&p);
    snprintf(path, sizeof path, "%s/does-not-exist.ini", g_dir);
    assert_int_not_equal(params_read_file(&p, path, err, sizeof err), 0);
    snprintf(expected, sizeof expected, "cannot open scene file '%s': %s", path, strerror(ENOENT));
    assert_string_equal(err, expected);
}

static void test_file_error_keeps_params(void **state)
{
    (void)state;
    expect_scene_error("keep.ini", "[slab]\ndensity = 300\nthickness = 99\n", 3, "slab.thickness",
                       "allowed 0.02 .. 3 m");
}

/* ---- value types ---------------------------------------------------------- */

static void test_inf_only_for_dblinf(void **state)
{
    (void)state;
    Params p;
    char err[ERRLEN] = "";
    params_defaults(&p);
    int status = read_scene(&p, "inf.ini",
                            "[slab]\ntensile_strength = inf\n[weak_layer]\n"
                            "compressive_strength = Inf\n[saw]\nstop_x = 2\n",
                            err);
    if (status) print_error("%s\n", err);
    assert_int_equal(status, 0);
    assert_true(isinf(p.slab_tensile_strength));
    assert_true(isinf(p.weak_layer_compressive_strength));
    assert_true(p.saw_stop_x == 2);
    p = set_ok("saw.stop_x=INF");
    assert_true(isinf(p.saw_stop_x));
    expect_scene_error("inf2.ini", "[slab]\ndensity = inf\n", 2, "slab.density = inf",
                       "is not a finite number (allowed 20 .. 900 kg/m^3)");
    expect_set_error("saw.speed=inf", "saw.speed = inf", "allowed 0.01 .. 100 m/s");
    expect_set_error("saw.stop_x=-inf", "saw.stop_x", "allowed 0 .. 50 m or inf");
    expect_set_error("saw.stop_x=nan", "saw.stop_x", "allowed 0 .. 50 m or inf");
    expect_set_error("saw.stop_x=60", "is out of range: allowed 0 .. 50 m or inf", NULL);
}

static void test_range_is_closed(void **state)
{
    (void)state;
    assert_true(set_ok("slab.density=20").slab_density == 20);
    assert_true(set_ok("slab.density=900").slab_density == 900);
    expect_set_error("slab.density=19.999", "is out of range", "20 .. 900 kg/m^3");
    expect_set_error("slab.density=1e999", "slab.density", "20 .. 900 kg/m^3");
}

static void test_bool_words(void **state)
{
    (void)state;
    static const char *const on[] = { "on", "yes", "true", "1", "ON", "Yes", "TRUE" };
    static const char *const off[] = { "off", "no", "false", "0", "Off", "NO", "False" };
    char a[64], err[ERRLEN];
    for (size_t i = 0; i < sizeof on / sizeof on[0]; i++) {
        Params p = set_ok("output.plots=off"); /* default is on: start from off */
        snprintf(a, sizeof a, "output.plots=%s", on[i]);
        assert_int_equal(params_set(&p, a, err, sizeof err), 0);
        assert_int_equal(p.output_plots, 1);
        snprintf(a, sizeof a, "output.plots=%s", off[i]);
        assert_int_equal(params_set(&p, a, err, sizeof err), 0);
        assert_int_equal(p.output_plots, 0);
    }
    expect_set_error("effects.gravity=maybe", "effects.gravity = maybe is not a boolean",
                     "(allowed on/off, yes/no, true/false, 1/0)");
    expect_set_error("effects.gravity=2", "effects.gravity", "on/off, yes/no, true/false, 1/0");
    expect_scene_error("bool.ini", "[effects]\nsaw = enabled\n", 2, "effects.saw",
                       "on/off, yes/no, true/false, 1/0");
}

static void test_sawmode_words(void **state)
{
    (void)state;
    assert_int_equal(set_ok("saw.mode=cut").saw_mode, SAW_CUT);
    assert_int_equal(set_ok("saw.mode=Blade").saw_mode, SAW_BLADE);
    expect_set_error("saw.mode=laser", "saw.mode = laser is not a saw mode", "(allowed blade, cut)");
}

static void test_int_values(void **state)
{
    (void)state;
    assert_int_equal(set_ok("run.threads=8").run_threads, 8);
    expect_set_error("run.threads=2.5", "run.threads = 2.5 is not an integer", "allowed 0 .. 256");
    expect_set_error("run.threads=300", "is out of range: allowed 0 .. 256", NULL);
    expect_set_error("run.threads=99999999999999999999", "is out of range", "0 .. 256");
}

static void test_times_parsing(void **state)
{
    (void)state;
    Params p = set_ok("output.vtk_times=");
    assert_int_equal(p.output_vtk_times.n, 0);
    p = set_ok("output.vtk_times=  ");
    assert_int_equal(p.output_vtk_times.n, 0);
    p = set_ok("output.vtk_times=0, 0.5 ,100");
    assert_int_equal(p.output_vtk_times.n, 3);
    assert_true(p.output_vtk_times.t[0] == 0 && p.output_vtk_times.t[1] == 0.5);
    assert_true(p.output_vtk_times.t[2] == 100);
    expect_set_error("output.vtk_times=0.3,0.1", "is not strictly ascending",
                     "entry 2 = 0.1 follows 0.3");
    expect_set_error("output.vtk_times=0.1,0.1", "is not strictly ascending", "0 .. 100 s");
    expect_set_error("output.vtk_times=0.1,200", "entry 2 = 200 is out of range",
                     "allowed 0 .. 100 s");
    expect_set_error("output.vtk_times=0.1,x", "entry 2 'x' is not a number", "0 .. 100 s");
    expect_set_error("output.vtk_times=0.1,,0.2", "entry 2 '' is not a number", NULL);
    expect_set_error("output.vtk_times=0.1,", "entry 2 '' is not a number", NULL);
    expect_scene_error("times.ini", "[output]\nsnapshot_times = 0.2, 0.1\n", 2,
                       "output.snapshot_times", "0 .. 100 s");
}

/* output.snapshot_times and output.vtk_times also take "auto" (the run's own
 * events, src/run/frames.h); analysis.thresholds, a TIMES list, does not. */
static void test_frames_auto(void **state)
{
    (void)state;
    Params p = set_ok("output.snapshot_times= auto ");
    assert_int_equal(p.output_snapshot_times.automatic, 1);
    assert_int_equal(p.output_snapshot_times.n, 0);
    p = set_ok("output.snapshot_times=0.1,0.2");
    assert_int_equal(p.output_snapshot_times.automatic, 0);
    assert_int_equal(p.output_snapshot_times.n, 2);
    p = set_ok("output.vtk_times=");
    assert_int_equal(p.output_vtk_times.automatic, 0);
    assert_int_equal(p.output_vtk_times.n, 0);
    expect_set_error("output.vtk_times=automatic", "entry 1 'automatic' is not a number", "or auto (the run's own events)");
    expect_set_error("output.snapshot_times=auto,0.1", "is not a number", "or auto");
    expect_set_error("analysis.thresholds=auto", "entry 1 'auto' is not a number", "allowed");
}

static void expect_check_error(Params *p, const char *frag1, const char *frag2, const char *frag3);

/* A listed time after run.t_end would never be reached: refused before the
 * run, naming the key, the entry and t_end (the old runs drew their figures
 * without the missing snapshots and warned six times after the run). */
static void test_frames_beyond_t_end(void **state)
{
    (void)state;
    Params p;
    char err[ERRLEN];
    params_defaults(&p);
    p.run_t_end = 0.3;
    assert_int_equal(params_check(&p, err, sizeof err), 0); /* auto: whatever t_end */
    p = set_ok("output.snapshot_times=0.1,0.26,0.28,0.45");
    p.run_t_end = 0.3;
    expect_check_error(&p, "output.snapshot_times: entry 4 = 0.45 s is after run.t_end = 0.3 s", "never reaches it",
                       "or auto");
    p.run_t_end = 0.45;
    assert_int_equal(params_check(&p, err, sizeof err), 0); /* the last time is t_end itself */
    p = set_ok("output.vtk_times=0.7");
    expect_check_error(&p, "output.vtk_times: entry 1 = 0.7 s", "run.t_end = 0.6 s", "allowed: times up to run.t_end");
}

static void test_times_at_most_max(void **state)
{
    (void)state;
    char a[512];
    int n = snprintf(a, sizeof a, "output.vtk_times=");
    for (int k = 1; k <= PARAM_MAX_TIMES; k++)
        n += snprintf(a + n, sizeof a - (size_t)n, "%s%d", k > 1 ? "," : "", k);
    Params p = set_ok(a);
    assert_int_equal(p.output_vtk_times.n, PARAM_MAX_TIMES);
    assert_true(p.output_vtk_times.t[PARAM_MAX_TIMES - 1] == PARAM_MAX_TIMES);
    snprintf(a + n, sizeof a - (size_t)n, ",%d", PARAM_MAX_TIMES + 1);
    expect_set_error(a, "has more than 32 entries", "0 .. 100 s");
}

/* ---- --set ---------------------------------------------------------------- */

static void test_set_overrides(void **state)
{
    (void)state;
    assert_true(set_ok("slab.density=300").slab_density == 300);
    assert_true(set_ok(" geometry.slope_deg = 35 ").geometry_slope_deg == 35);
    Params p;
    char err[ERRLEN], expected[ERRLEN];
    params_defaults(&p);
    assert_int_not_equal(params_set(&p, "slab.density=2000", err, sizeof err), 0);
    snprintf(expected, sizeof expected, "--set slab.density=2000: slab.density = 2000 is out of "
             "range: allowed 20 .. 900 kg/m^3");
    assert_string_equal(err, expected);
}

static void test_set_errors(void **state)
{
    (void)state;
    expect_set_error("slab.density", "expected the form section.key=value", NULL);
    expect_set_error("density=300", "expected the form section.key=value", NULL);
    expect_set_error(".density=300", "expected the form section.key=value", NULL);
    expect_set_error("slab.=300", "expected the form section.key=value", NULL);
    expect_set_error("slab.foo=1", "unknown key 'foo' in section [slab]", "known keys: density");
    expect_set_error("slabs.density=1", "unknown section [slabs]", "known sections: slab, ");
    expect_set_error("slab.density=abc", "slab.density = abc is not a number",
                     "(allowed 20 .. 900 kg/m^3)");
}

/* A too small message buffer truncates, never overflows. */
static void test_small_error_buffer(void **state)
{
    (void)state;
    Params p;
    char err[8];
    params_defaults(&p);
    assert_int_not_equal(params_set(&p, "slab.foo=1", err, sizeof err), 0);
    assert_int_equal(strlen(err), sizeof err - 1);
    assert_int_not_equal(params_set(&p, "slab.foo=1", NULL, 0), 0);
}

/* ---- cross-key checks ----------------------------------------------------- */

static void expect_check_error(Params *p, const char *frag1, const char *frag2, const char *frag3)
{
    char err[ERRLEN];
    assert_int_not_equal(params_check(p, err, sizeof err), 0);
    tu_assert_contains(err, frag1);
    tu_assert_contains(err, frag2);
    tu_assert_contains(err, frag3);
}

static void test_check_relations(void **state)
{
    (void)state;
    Params p;
    char err[ERRLEN];

    params_defaults(&p);
    p.weak_layer_thickness = 0.015; /* (2 + sqrt 3) r_wl = 0.018660 m for r_wl = 5 mm */
    expect_check_error(&p, "weak_layer.thickness = 0.015 m", ">= (2 + sqrt 3) * r_wl = 0.0186603 m",
                       "two lattice rows");
    p.weak_layer_thickness = (2.0 + sqrt(3.0)) * 0.005; /* the bound itself is allowed */
    assert_int_equal(params_check(&p, err, sizeof err), 0);

    params_defaults(&p);
    p.weak_layer_form_width = 0.008;
    expect_check_error(&p, "weak_layer.form_width = 0.008 m", ">= 2 * r_wl = 0.01 m", "one grain");

    params_defaults(&p);
    p.slab_youngs_modulus = 2e5; /* k_n / (pi 0.01 m) = 1e4 / (pi 0.01) = 318310 Pa, whatever r */
    expect_check_error(&p, "slab.youngs_modulus = 200000 Pa", "contact.normal_stiffness / (pi * 0.01 m)", "= 318310 Pa");
    p.slab_grain_radius = 0.005; /* the contact spring scales with the depth: the same bound */
    expect_check_error(&p, "slab.youngs_modulus = 200000 Pa", "contact.normal_stiffness / (pi * 0.01 m)", "= 318310 Pa");

    params_defaults(&p);
    p.slab_thickness = 0.03;
    expect_check_error(&p, "slab.thickness = 0.03 m", ">= 4 * slab.grain_radius = 0.04 m", "rows");

    params_defaults(&p);
    p.geometry_column_length = 0.15;
    expect_check_error(&p, "geometry.column_length = 0.15 m",
                       ">= 20 * slab.grain_radius = 0.2 m", "ten");

    params_defaults(&p);
    p.saw_thickness = 0.01;
    expect_check_error(&p, "saw.thickness = 0.01 m", "< 2 * r_wl = 0.01 m", "weak-layer grain diameter");

    params_defaults(&p);
    p.analysis_energy = 1;
    p.run_damping = 0.3;
    expect_check_error(&p, "analysis.energy = on needs run.damping = 0", "local damping", "0.3");

    /* the first violated relation is the one reported */
    params_defaults(&p);
    p.saw_thickness = 0.01;
    p.weak_layer_thickness = 0.015;
    expect_check_error(&p, "weak_layer.thickness", "r_wl", "0.015");
}

/* ---- writers -------------------------------------------------------------- */

static void test_json_defaults(void **state)
{
    (void)state;
    Params p;
    params_defaults(&p);
    char *json = capture_json(&p);
    tu_assert_contains(json, "\"slab\": {");
    tu_assert_contains(json, "\"density\": 250,");
    tu_assert_contains(json, "\"youngs_modulus\": 7800000,");
    tu_assert_contains(json, "\"tensile_strength\": 10000,");
    tu_assert_contains(json, "\"thickness\": 0.2,");
    tu_assert_contains(json, "\"stop_x\": \"inf\"");
    tu_assert_contains(json, "\"mode\": \"blade\"");
    tu_assert_contains(json, "\"threads\": 0");
    tu_assert_contains(json, "\"gravity\": true");
    tu_assert_contains(json, "\"vtk_times\": \"auto\"");
    tu_assert_contains(json, "\"snapshot_times\": \"auto\"");
    assert_int_equal(strncmp(json, "{\n  \"slab\": {\n", 14), 0);
    free(json);
}

static void test_json_values_round_trip(void **state)
{
    (void)state;
    Params p = set_ok("slab.tensile_strength=0.1");
    char err[ERRLEN];
    assert_int_equal(params_set(&p, "effects.saw=off", err, sizeof err), 0);
    assert_int_equal(params_set(&p, "saw.mode=cut", err, sizeof err), 0);
    assert_int_equal(params_set(&p, "output.snapshot_times=", err, sizeof err), 0);
    assert_int_equal(params_set(&p, "slab.density=123.456789012345678", err, sizeof err), 0);
    char *json = capture_json(&p);
    tu_assert_contains(json, "\"tensile_strength\": 0.1,");
    tu_assert_contains(json, "\"saw\": false");
    tu_assert_contains(json, "\"mode\": \"cut\"");
    tu_assert_contains(json, "\"snapshot_times\": []");
    /* every number reads back to the same double (shortest exact text) */
    json_t *doc = ji_loads(json, "params", err, sizeof err);
    assert_non_null(doc);
    assert_true(json_number_value(ji_path(doc, "slab.density")) == p.slab_density);
    assert_true(json_number_value(ji_path(doc, "slab.tensile_strength")) == 0.1);
    json_decref(doc);
    free(json);
}

static void test_markdown_tables(void **state)
{
    (void)state;
    char *md = capture_markdown();
    tu_assert_contains(md, "## [slab]\n");
    tu_assert_contains(md, "## [output]\n");
    tu_assert_contains(md, "| key | default | allowed | unit | meaning |");
    tu_assert_contains(md, "| `density` | `250` | 20 .. 900 | kg/m^3 |");
    tu_assert_contains(md, "| `stop_x` | `inf` | 0 .. 50 or inf | m |");
    size_t rows = 0;
    for (const char *s = strstr(md, "\n| `"); s; s = strstr(s + 1, "\n| `")) rows++;
    assert_int_equal(rows, N_KEYS);
    free(md);
}

/* params/README.md's key tables are params_write_markdown()'s output, so the
 * shipped documentation cannot drift from the table (it once did). */
static void test_readme_tables_current(void **state)
{
    (void)state;
    const char *root = getenv("SNOWDEM_ROOT");
    char path[1024];
    snprintf(path, sizeof path, "%s/params/README.md", root ? root : ".");
    char *readme = slurp_file(path), *md = capture_markdown();
    if (!readme) fail_msg("cannot read %s", path);
    const char *tables = strstr(readme, "## [slab]\n");
    if (!tables) fail_msg("%s: no '## [slab]' section", path);
    if (strcmp(tables, md) != 0)
        fail_msg("%s is stale: regenerate its tables from '## [slab]' on with bin/pst --list-keys", path);
    free(readme);
    free(md);
}

int main(void)
{
    char tmpl[] = "/tmp/snowdem-test-params-XXXXXX";
    g_dir = mkdtemp(tmpl);
    if (!g_dir) {
        perror("mkdtemp");
        return 1;
    }
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_defaults_match_table),
        cmocka_unit_test(test_defaults_pass_check),
        cmocka_unit_test(test_every_key_settable),
        cmocka_unit_test(test_read_valid_file),
        cmocka_unit_test(test_read_crlf_and_bom),
        cmocka_unit_test(test_file_out_of_range),
        cmocka_unit_test(test_file_not_a_number),
        cmocka_unit_test(test_file_unknown_key),
        cmocka_unit_test(test_file_unknown_section),
        cmocka_unit_test(test_file_key_outside_section),
        cmocka_unit_test(test_file_syntax_error),
        cmocka_unit_test(test_file_long_line),
        cmocka_unit_test(test_file_duplicates),
        cmocka_unit_test(test_file_nul_byte),
        cmocka_unit_test(test_validate_raw),
        cmocka_unit_test(test_file_missing),
        cmocka_unit_test(test_file_error_keeps_params),
        cmocka_unit_test(test_inf_only_for_dblinf),
        cmocka_unit_test(test_range_is_closed),
        cmocka_unit_test(test_bool_words),
        cmocka_unit_test(test_sawmode_words),
        cmocka_unit_test(test_int_values),
        cmocka_unit_test(test_times_parsing),
        cmocka_unit_test(test_frames_auto),
        cmocka_unit_test(test_frames_beyond_t_end),
        cmocka_unit_test(test_times_at_most_max),
        cmocka_unit_test(test_set_overrides),
        cmocka_unit_test(test_set_errors),
        cmocka_unit_test(test_small_error_buffer),
        cmocka_unit_test(test_check_relations),
        cmocka_unit_test(test_json_defaults),
        cmocka_unit_test(test_json_values_round_trip),
        cmocka_unit_test(test_markdown_tables),
        cmocka_unit_test(test_readme_tables_current),
    };
    int failed = cmocka_run_group_tests_name("params", tests, NULL, NULL);
    rmdir(g_dir);
    return failed;
}
