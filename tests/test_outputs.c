/* test_outputs.c -- the output table (src/io/outputs.def) against what runs
 * write and what the documentation says.
 *
 *   - a tiny run with every analysis, the energy accounting and a snapshot
 *     (bin/pst, about 1 s), and the default scene's golden summary
 *     (tests/golden/default, the run test_default.c holds byte for byte):
 *     every member of summary.json, at every depth, is a row of the table in
 *     its group, with the JSON type the row says (parameters: keys of
 *     params.def); every CSV file's header is its group's columns in table
 *     order; every file the run wrote is a file of the table (pictures and
 *     ParaView files aside);
 *   - docs/OUTPUTS.md is what `pst --list-outputs` prints (exit 0);
 *   - README's table of the in-situ analyses names only members of the
 *     analysis object, its row of summary.json only members of the record;
 *   - paths and lookups: out_path, out_find, OUT_KEY, the CSV header, and
 *     the setters' and readers' conventions by the row's type.
 */
#include "testutil.h"

#include <dirent.h>
#include <math.h>
#include <string.h>
#include <unistd.h>

#include "fsutil.h"
#include "child.h"

#include "analysis/outcome.h"
#include "core/params.h"
#include "io/jsonio.h"
#include "io/outputs.h"

#define CHILD_TIMEOUT_S 300.0

static char g_pst[PATH_LEN], g_root[PATH_LEN - 64], g_run[PATH_LEN];
static char *g_dir;

/* ---- summary.json against the table ------------------------------------------ */

static int row_of(int group, const char *key)
{
    for (int k = 0; k < N_OUTPUTS; k++)
        if ((int)OUTPUTS[k].group == group && !strcmp(OUTPUTS[k].key, key)) return k;
    return -1;
}

/* Whether v has the JSON type the row says (OBJ, LIST: the caller descends). */
static int type_fits(const OutputInfo *o, const json_t *v)
{
    const char *s = json_is_string(v) ? json_string_value(v) : NULL;
    switch (o->type) {
    case OT_NUM: return json_is_number(v) || json_is_null(v);
    case OT_NUMINF: return json_is_number(v) || json_is_null(v) || (s && (!strcmp(s, "inf") || !strcmp(s, "-inf")));
    case OT_INT: return json_is_integer(v);
    case OT_BOOL: return json_is_boolean(v);
    case OT_STR: return s != NULL;
    case OT_OUTCOME: return s && outcome_from_name(s) >= 0;
    case OT_OBJ:
    case OT_PARAMS: return json_is_object(v);
    case OT_LIST:
    case OT_NAMES: return json_is_array(v);
    }
    return 0;
}

/* The scene's parameters: sections of keys params.def has. */
static void check_parameters(const json_t *obj, const char *where)
{
    const char *sec, *key;
    json_t *keys, *v;
    json_object_foreach((json_t *)obj, sec, keys)
    {
        assert_true(json_is_object(keys));
        json_object_foreach(keys, key, v)
        {
            char name[256];
            snprintf(name, sizeof name, "%s.%s", sec, key);
            if (!params_has_key(name)) fail_msg("%s: parameters.%s is no key of params.def", where, name);
        }
    }
}

/* Every member of obj (group g) in the table with its type; counts them. */
static int check_group(const json_t *obj, int g, const char *where, const char *path)
{
    const char *key;
    json_t *v;
    int n = 0;
    json_object_foreach((json_t *)obj, key, v)
    {
        char at[512];
        snprintf(at, sizeof at, "%s%s%s", path, path[0] ? "." : "", key);
        const int k = row_of(g, key);
        if (k < 0) fail_msg("%s: %s is not in src/io/outputs.def (group %s)", where, at, OUTPUT_GROUPS[g].name);
        const OutputInfo *o = &OUTPUTS[k];
        if (!type_fits(o, v)) fail_msg("%s: %s is not of type %s as outputs.def says", where, at, out_type_name(o->type));
        n++;
        if (o->type == OT_PARAMS) check_parameters(v, where);
        if (o->type != OT_OBJ && o->type != OT_LIST) continue;
        const int child = out_child_group((OutputGroup)g, key);
        if (child < 0) fail_msg("%s: no group of outputs.def stands at %s", where, at);
        if (o->type == OT_OBJ) n += check_group(v, child, where, at);
        for (size_t e = 0; o->type == OT_LIST && e < json_array_size(v); e++) {
            assert_true(json_is_object(json_array_get(v, e)));
            n += check_group(json_array_get(v, e), child, where, at);
        }
    }
    return n;
}

static int check_summary_file(const char *path)
{
    char err[1024];
    json_t *doc = ji_load(path, err, sizeof err);
    if (!doc) fail_msg("%s", err);
    const int n = check_group(doc, OG_run, path, "");
    json_decref(doc);
    return n;
}

/* ---- the tiny run ------------------------------------------------------------ */

static int run_tiny(void **state)
{
    (void)state;
    if (find_pst("test_outputs", 0, g_root, sizeof g_root, g_pst, sizeof g_pst)) return -1;
    char scene[PATH_LEN];
    snprintf(scene, sizeof scene, "%s/params/pst_default.ini", g_root);
    snprintf(g_run, sizeof g_run, "%s/run", g_dir);
    Result r = run_child(g_pst,
                         ARGS("run", scene, "--out", g_run, "--threads", "1", "--quiet", "--set", "geometry.column_length=0.3",
                              "--set", "slab.thickness=0.04", "--set", "run.settle_time=0.001", "--set", "run.t_end=0.004",
                              "--set", "output.plots=off", "--set", "output.vtk_times=", "--set", "output.snapshot_times=0.002",
                              "--set", "analysis.energy=on"),
                         g_dir, CHILD_TIMEOUT_S, "bin/pst run (tiny scene)");
    if (r.status != 0) fprintf(stderr, "test_outputs: tiny run, status %d: %s\n", r.status, r.err);
    const int status = r.status;
    result_free(&r);
    return status == 0 ? 0 : -1;
}

/* The table's group for a file name: stress_0.002.csv is stress_T.csv. */
static int group_of_file(const char *name)
{
    for (int g = 0; g < N_OUTPUT_GROUPS; g++) {
        const char *f = OUTPUT_GROUPS[g].file, *t = strstr(f, "_T.");
        if (!strcmp(f, name)) return g;
        if (t && !strncmp(name, f, (size_t)(t - f) + 1) && !strcmp(name + strlen(name) - strlen(t + 2), t + 2)) return g;
    }
    return -1;
}

static int ends_with(const char *s, const char *tail)
{
    const size_t n = strlen(s), m = strlen(tail);
    return n >= m && !strcmp(s + n - m, tail);
}

/* The header line at `header` of file `name` is group g's columns. */
static void check_header(const char *name, const char *header, int g)
{
    char want[2048];
    FILE *m = fmemopen(want, sizeof want, "w");
    assert_non_null(m);
    out_csv_header(m, (OutputGroup)g);
    fclose(m);
    if (strncmp(header, want, strlen(want)))
        fail_msg("%s: header '%.*s' is not the table's '%s'", name, (int)strcspn(header, "\n"), header, want);
}

static void test_tiny_run_summary(void **state)
{
    (void)state;
    char path[PATH_LEN + 32];
    snprintf(path, sizeof path, "%s/summary.json", g_run);
    const int n = check_summary_file(path);
    print_message("  tiny run: %d members of summary.json, each in the table with its type\n", n);
    assert_true(n > 100);
}

static void test_tiny_run_files(void **state)
{
    (void)state;
    DIR *d = opendir(g_run);
    assert_non_null(d);
    int csv = 0;
    for (struct dirent *e; (e = readdir(d)) != NULL;) {
        const char *name = e->d_name;
        if (name[0] == '.' || ends_with(name, ".vtk") || ends_with(name, ".vtp") || ends_with(name, ".pvd") ||
            ends_with(name, ".png"))
            continue;
        const int g = group_of_file(name);
        if (g < 0) fail_msg("%s/%s: a file the output table does not name", g_run, name);
        if (!ends_with(name, ".csv")) continue;
        char file[PATH_LEN + 300];
        snprintf(file, sizeof file, "%s/%s", g_run, name);
        char *text = slurp_file(file);
        assert_non_null(text);
        check_header(name, text, g);
        free(text);
        csv++;
    }
    closedir(d);
    print_message("  tiny run: %d CSV files, each header the table's\n", csv);
    assert_true(csv >= 6); /* timeseries, markers, breaks, analysis, stress, snap (no collapse: no crack speed) */
}

/* The default scene's summary (the golden run, less the run measures). */
static void test_golden_summary(void **state)
{
    (void)state;
    char path[PATH_LEN + 64];
    snprintf(path, sizeof path, "%s/tests/golden/default/summary.json", g_root);
    const int n = check_summary_file(path);
    print_message("  default scene: %d members of summary.json, each in the table with its type\n", n);
    assert_true(n > 100);
}

/* The golden run's CSV files (kept whole, or as a manifest with the header
 * line): each header the table's; crack_speed.csv and crack_tip.csv are
 * there (the default scene collapses). */
static void test_golden_files(void **state)
{
    (void)state;
    char dir[PATH_LEN + 64];
    snprintf(dir, sizeof dir, "%s/tests/golden/default", g_root);
    DIR *d = opendir(dir);
    assert_non_null(d);
    int csv = 0;
    for (struct dirent *e; (e = readdir(d)) != NULL;) {
        char name[256], file[PATH_LEN + 400];
        snprintf(name, sizeof name, "%s", e->d_name);
        if (name[0] == '.') continue;
        const int manifest = ends_with(name, ".manifest");
        if (manifest) name[strlen(name) - strlen(".manifest")] = '\0';
        const int g = group_of_file(name);
        if (g < 0) fail_msg("%s/%s: a file the output table does not name", dir, e->d_name);
        if (!ends_with(name, ".csv")) continue;
        snprintf(file, sizeof file, "%s/%s", dir, e->d_name);
        char *text = slurp_file(file);
        assert_non_null(text);
        const char *header = manifest ? strstr(text, "\nheader: ") : text;
        assert_non_null(header);
        if (manifest) header += strlen("\nheader: ");
        check_header(e->d_name, header, g);
        free(text);
        csv++;
    }
    closedir(d);
    print_message("  default scene: %d CSV files, each header the table's\n", csv);
    assert_int_equal(csv, 6);
}

/* ---- documentation ------------------------------------------------------------- */

static void test_outputs_md_current(void **state)
{
    (void)state;
    char path[PATH_LEN + 32];
    snprintf(path, sizeof path, "%s/docs/OUTPUTS.md", g_root);
    char *doc = slurp_file(path), *md = NULL;
    size_t n = 0;
    if (!doc) fail_msg("cannot read %s", path);
    FILE *f = open_memstream(&md, &n);
    assert_non_null(f);
    out_write_markdown(f);
    fclose(f);
    if (strcmp(doc, md)) fail_msg("%s is stale: regenerate it with bin/pst --list-outputs > docs/OUTPUTS.md", path);
    Result r = run_child(g_pst, ARGS("--list-outputs"), g_dir, CHILD_TIMEOUT_S, "bin/pst --list-outputs");
    assert_int_equal(r.status, 0);
    assert_string_equal(r.err, "");
    assert_string_equal(r.out, doc);
    result_free(&r);
    free(doc);
    free(md);
}

/* The first column of README's "In-situ analyses" table: members of the
 * analysis object, each in backticks. */
static void test_readme_analysis_keys(void **state)
{
    (void)state;
    char path[PATH_LEN + 32];
    snprintf(path, sizeof path, "%s/README.md", g_root);
    char *readme = slurp_file(path);
    assert_non_null(readme);
    const char *sec = strstr(readme, "## In-situ analyses");
    assert_non_null(sec);
    const char *row = strstr(sec, "|---|---|");
    assert_non_null(row);
    int keys = 0;
    for (row = strchr(row, '\n') + 1; row[0] == '|'; row = strchr(row, '\n') + 1) {
        const char *end = strchr(row + 1, '|');
        for (const char *p = row; (p = strchr(p, '`')) != NULL && p < end;) {
            const char *q = strchr(p + 1, '`');
            char key[128];
            snprintf(key, sizeof key, "%.*s", (int)(q - p - 1), p + 1);
            if (row_of(OG_analysis, key) < 0) fail_msg("README.md, In-situ analyses: `%s` is no member of analysis", key);
            keys++;
            p = q + 1;
        }
    }
    print_message("  README names %d members of analysis, all in the table\n", keys);
    assert_true(keys >= 20);
    free(readme);
}

/* README's row of summary.json in its table of outputs names members of the
 * run record's top level only. */
static void test_readme_summary_keys(void **state)
{
    (void)state;
    char path[PATH_LEN + 32];
    snprintf(path, sizeof path, "%s/README.md", g_root);
    char *readme = slurp_file(path);
    assert_non_null(readme);
    const char *row = strstr(readme, "\n| `summary.json` | ");
    assert_non_null(row);
    row += strlen("\n| `summary.json` | ");
    const char *end = strchr(row, '\n');
    int keys = 0;
    for (const char *p = row; (p = strchr(p, '`')) != NULL && p < end;) {
        const char *q = strchr(p + 1, '`');
        char key[128];
        snprintf(key, sizeof key, "%.*s", (int)(q - p - 1), p + 1);
        if (row_of(OG_run, key) < 0) fail_msg("README.md, Outputs: `%s` is no member of summary.json", key);
        keys++;
        p = q + 1;
    }
    print_message("  README's summary.json row names %d members, all in the table\n", keys);
    assert_true(keys >= 10);
    free(readme);
}

/* ---- lookups ------------------------------------------------------------------- */

static void test_paths(void **state)
{
    (void)state;
    char p[256];
    assert_int_equal(out_path(O_beam_theory_l0_m, p, sizeof p), 0);
    assert_string_equal(p, "analysis.beam_theory.l0_m");
    assert_int_equal(out_path(O_run_particles, p, sizeof p), 0);
    assert_string_equal(p, "particles");
    assert_int_equal(out_path(O_bond_radius_m, p, sizeof p), 0);
    assert_string_equal(p, "micro.slab_bond.radius_m");
    assert_int_not_equal(out_path(O_markers_dy_m, p, sizeof p), 0); /* a CSV column */
    assert_int_equal(out_find("analysis.outcome"), O_analysis_outcome);
    assert_int_equal(out_find("analysis.nonexistent_m"), -1);
    assert_string_equal(OUT_KEY(analysis, critical_length_m), "critical_length_m");
    assert_int_equal(out_child_group(OG_micro, "interface_bond"), OG_bond);
    assert_int_equal(out_child_group(OG_run, "nonexistent"), -1);
    /* every id's path finds it again, and keys are unique in their group */
    for (int k = 0; k < N_OUTPUTS; k++) {
        if (out_path((OutputId)k, p, sizeof p)) continue;
        if (OUTPUTS[k].group == OG_bond) continue; /* three places, the path names the first */
        assert_int_equal(out_find(p), k);
    }
    char hdr[256];
    FILE *m = fmemopen(hdr, sizeof hdr, "w");
    out_csv_header(m, OG_markers);
    fclose(m);
    assert_string_equal(hdr, "x_m,t_s,dy_m,dx_m\n");
}

/* The setters write the table's key with its type's convention. */
static void test_setters(void **state)
{
    (void)state;
    json_t *o = jo_object();
    out_num(o, O_beam_theory_propagation_distance_m, INFINITY); /* NUMINF: "inf" */
    out_num(o, O_analysis_critical_length_m, INFINITY);         /* NUM: null */
    out_int(o, O_analysis_slab_cracks, 3);
    out_str(o, O_analysis_outcome, "SF");
    char *text = jo_dumps(o);
    tu_assert_contains(text, "\"propagation_distance_m\": \"inf\"");
    tu_assert_contains(text, "\"critical_length_m\": null");
    tu_assert_contains(text, "\"slab_cracks\": 3");
    double x;
    char err[256], s[16];
    json_t *doc = json_object();
    json_t *ana = json_object(), *beam = json_object();
    json_object_set_new(beam, "propagation_distance_m", json_string("inf"));
    json_object_set_new(ana, "beam_theory", beam);
    json_object_set_new(ana, "outcome", json_string("END"));
    json_object_set_new(ana, "arrest_distance_m", json_string("inf"));
    json_object_set_new(doc, "analysis", ana);
    assert_int_equal(out_number(doc, O_beam_theory_propagation_distance_m, &x, "t", err, sizeof err), 0);
    assert_true(isinf(x));
    assert_int_equal(out_string(doc, O_analysis_outcome, s, sizeof s, "t", err, sizeof err), 0);
    assert_string_equal(s, "END");
    /* "inf" where the table says NUM is refused, naming the path */
    assert_int_not_equal(out_number(doc, O_analysis_arrest_distance_m, &x, "t", err, sizeof err), 0);
    tu_assert_contains(err, "analysis.arrest_distance_m");
    /* missing: NaN, no error (an analysis that was off) */
    assert_int_equal(out_number(doc, O_analysis_critical_length_m, &x, "t", err, sizeof err), 0);
    assert_true(isnan(x));
    json_decref(doc);
    free(text);
    json_decref(o);
}

int main(void)
{
    g_dir = make_temp_dir("outputs");
    if (!g_dir) return 1;
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_tiny_run_summary), cmocka_unit_test(test_tiny_run_files),
        cmocka_unit_test(test_golden_summary),   cmocka_unit_test(test_golden_files),
        cmocka_unit_test(test_outputs_md_current),
        cmocka_unit_test(test_readme_analysis_keys), cmocka_unit_test(test_readme_summary_keys),
        cmocka_unit_test(test_paths),
        cmocka_unit_test(test_setters),
    };
    const int failed = cmocka_run_group_tests_name("outputs", tests, run_tiny, NULL);
    remove_tree(g_dir);
    return failed;
}
