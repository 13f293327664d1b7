/* test_vtk.c -- the frames of a run (src/run/frames.c) and their files,
 * read back without ParaView (src/io/vtk.c; make test-paraview opens the same
 * files with ParaView's own reader).
 *
 * One short PST (0.6 m of column to 0.3 s, the default scene otherwise, a VTK
 * dump every 0.1 s besides the frames at the run's events) is run by bin/pst,
 * and the same scene once more with every frame off.  Checks:
 *   - the frames change no number: markers.csv, breaks.csv and
 *     timeseries.csv byte-identical, summary.json's analysis object equal;
 *   - the events (snapshots.csv): before_onset between P and 2P before the
 *     onset (P = onset_gap / (2 saw.speed)), onset at summary.json's
 *     onset_time_s, front_end at wl_front_end_time_s, end at t_end;
 *   - grains.pvd and bonds.pvd (parsed with libxml2) list every frame in
 *     time order, each file present;
 *   - every .vtp: its XML part parsed with libxml2 (PolyData 1.0, UInt64
 *     headers, the byte order of this machine), every DataArray appended with
 *     the offset where the previous one ended, its UInt64 byte count equal to
 *     tuples x components x size (tuples: the piece's points, vertices or
 *     lines, or the FieldData's NumberOfTuples), the block ending exactly
 *     after the last one; the arrays the README lists, with their components;
 *   - values: points, radius_m, layer, dx_m, dy_m equal the frame's
 *     snap_T.csv (9 printed digits); dy_m of the slab's top row at t_end
 *     equals markers.csv's dy_m of the same grains (one sign convention, the
 *     markers': positive when the slab drops) and is positive; the Love
 *     stress's XX equals the frame's sigma_xx map at each slab grain's rest
 *     position (a grid node: the map is the same stress), ZZ, YZ, XZ are 0;
 *     bond states are codes 0..4, a bond has a break time exactly when it is
 *     broken, and the end frame has summary.json's bonds_broken;
 *   - a listed snapshot time after run.t_end is refused before the run
 *     (exit 2, one message naming the key and t_end, no output directory).
 */
#include "testutil.h"

#include <libxml/parser.h>
#include <libxml/tree.h>
#include <math.h>

#define PATH_LEN 4096
#include "fsutil.h"
#include "child.h"
#include "jsontest.h"

static char g_pst[PATH_LEN], g_root[PATH_LEN - 64], g_scene[PATH_LEN];
static char *g_dir;
static char g_run[PATH_LEN], g_off[PATH_LEN];
static char *g_summary;

#define RUN_SETS                                                                                           \
    "--quiet", "--threads", "1", "--set", "geometry.column_length=0.6", "--set", "run.t_end=0.3", "--set", \
        "saw.start_x=-0.05", "--set", "output.plots=off"

static void run_ok(const char *const *args, const char *what)
{
    Result r = run_child(g_pst, args, g_dir, 300.0, what);
    if (r.status != 0) print_error("%s: status %d: %s\n", what, r.status, r.err);
    assert_int_equal(r.status, 0);
    result_free(&r);
}

static int setup(void **state)
{
    (void)state;
    if (find_pst("test_vtk", 1, g_root, sizeof g_root, g_pst, sizeof g_pst) != 0) return -1;
    snprintf(g_scene, sizeof g_scene, "%s/params/pst_default.ini", g_root);
    char tmpl[] = "/tmp/snowdem-test-vtk-XXXXXX";
    g_dir = strdup(mkdtemp(tmpl));
    snprintf(g_run, sizeof g_run, "%s/frames", g_dir);
    snprintf(g_off, sizeof g_off, "%s/none", g_dir);
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    remove_tree(g_dir);
    free(g_dir);
    free(g_summary);
    return 0;
}

/* The two runs, once. */
static void ensure_runs(void)
{
    if (g_summary) return;
    run_ok(ARGS("run", g_scene, "--out", g_run, RUN_SETS, "--set", "output.vtk_interval=0.1"), "the run with frames");
    run_ok(ARGS("run", g_scene, "--out", g_off, RUN_SETS, "--set", "output.snapshot_times=", "--set",
                "output.vtk_times="),
           "the run without frames");
    char path[2 * PATH_LEN];
    snprintf(path, sizeof path, "%s/summary.json", g_run);
    g_summary = slurp_file(path);
    assert_non_null(g_summary);
}

/* ---- files ---------------------------------------------------------------------- */

typedef struct {
    unsigned char *d;
    size_t n;
} Bytes;

static Bytes read_bytes(const char *dir, const char *name)
{
    char path[2 * PATH_LEN];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    FILE *f = fopen(path, "rb");
    if (!f) fail_msg("cannot open %s", path);
    Bytes b = {NULL, 0};
    fseek(f, 0, SEEK_END);
    b.n = (size_t)ftell(f);
    fseek(f, 0, SEEK_SET);
    b.d = malloc(b.n + 1);
    assert_non_null(b.d);
    assert_int_equal(fread(b.d, 1, b.n, f), b.n);
    b.d[b.n] = '\0';
    fclose(f);
    return b;
}

static int same_bytes(const char *name)
{
    Bytes a = read_bytes(g_run, name), b = read_bytes(g_off, name);
    const int same = a.n == b.n && !memcmp(a.d, b.d, a.n);
    free(a.d);
    free(b.d);
    return same;
}

/* A CSV file as rows of numbers (non-numeric fields: NaN; names in cols[]). */
typedef struct {
    int n_rows, n_cols;
    double *v;
    char cols[16][32];
    char (*text)[32]; /* the second column's text per row (snapshots.csv's event) */
} Csv;

static Csv read_csv(const char *dir, const char *name)
{
    Bytes b = read_bytes(dir, name);
    Csv c = {0, 0, NULL, {{0}}, NULL};
    char *save = NULL, *line = strtok_r((char *)b.d, "\n", &save);
    assert_non_null(line);
    for (char *s2 = NULL, *w = strtok_r(line, ",", &s2); w && c.n_cols < 16; w = strtok_r(NULL, ",", &s2))
        snprintf(c.cols[c.n_cols++], sizeof c.cols[0], "%s", w);
    int cap = 64;
    c.v = malloc((size_t)cap * (size_t)c.n_cols * sizeof(double));
    c.text = malloc((size_t)cap * sizeof *c.text);
    for (line = strtok_r(NULL, "\n", &save); line; line = strtok_r(NULL, "\n", &save)) {
        if (!line[0]) continue;
        if (c.n_rows == cap) {
            cap *= 2;
            c.v = realloc(c.v, (size_t)cap * (size_t)c.n_cols * sizeof(double));
            c.text = realloc(c.text, (size_t)cap * sizeof *c.text);
        }
        int k = 0;
        for (char *p = line; k < c.n_cols; k++) {
            char *end;
            const double x = strtod(p, &end);
            c.v[(size_t)c.n_rows * c.n_cols + k] = end == p ? NAN : x;
            char *comma = strchr(p, ',');
            if (k == 1) snprintf(c.text[c.n_rows], sizeof c.text[0], "%.*s", comma ? (int)(comma - p) : (int)strlen(p), p);
            if (!comma) break;
            p = comma + 1;
        }
        c.n_rows++;
    }
    free(b.d);
    return c;
}

static int col(const Csv *c, const char *name)
{
    for (int k = 0; k < c->n_cols; k++)
        if (!strcmp(c->cols[k], name)) return k;
    fail_msg("no column %s", name);
    return -1;
}

static double at(const Csv *c, int row, const char *name) { return c->v[(size_t)row * c->n_cols + col(c, name)]; }

static void csv_free(Csv *c)
{
    free(c->v);
    free(c->text);
}

/* Printed with %.9g: equal to 9 digits. */
static int close9(double a, double b)
{
    const int ok = fabs(a - b) <= 5.1e-9 * fmax(fabs(a), fabs(b)) + 1e-15; /* half the 9th digit */
    if (!ok) print_error("%.17g and %.17g differ beyond 9 digits\n", a, b);
    return ok;
}

/* ---- the numbers do not depend on the frames ------------------------------------------ */

static void test_frames_change_nothing(void **state)
{
    (void)state;
    ensure_runs();
    assert_true(same_bytes("markers.csv"));
    assert_true(same_bytes("breaks.csv"));
    assert_true(same_bytes("timeseries.csv"));
    char path[2 * PATH_LEN], err[256];
    snprintf(path, sizeof path, "%s/summary.json", g_off);
    char *off = slurp_file(path);
    json_t *a = ji_loads(g_summary, "frames", err, sizeof err), *b = ji_loads(off, "none", err, sizeof err);
    assert_non_null(a);
    assert_non_null(b);
    assert_true(json_equal(json_object_get(a, "analysis"), json_object_get(b, "analysis")));
    json_decref(a);
    json_decref(b);
    free(off);
}

/* ---- the events ----------------------------------------------------------------------------- */

static void test_event_times(void **state)
{
    (void)state;
    ensure_runs();
    Csv s = read_csv(g_run, "snapshots.csv");
    const double t_onset = json_get_number(g_summary, "analysis.onset_time_s");
    const double t_front = json_get_number(g_summary, "analysis.wl_front_end_time_s");
    const double dt = json_get_number(g_summary, "dt_s");
    const double P = 0.5 * 0.1 / 2.0; /* analysis.onset_gap, saw.speed of the defaults */
    static const char *const want[] = {"before_onset", "onset", "front_end", "end"};
    assert_int_equal(s.n_rows, 4);
    for (int k = 0; k < 4; k++) assert_string_equal(s.text[k], want[k]);
    print_message("frames at %.4f, %.4f, %.4f, %.4f s; onset %.4f s, front at the end %.4f s\n", at(&s, 0, "t_s"),
                  at(&s, 1, "t_s"), at(&s, 2, "t_s"), at(&s, 3, "t_s"), t_onset, t_front);
    assert_true(at(&s, 0, "t_s") >= t_onset - 2 * P - dt && at(&s, 0, "t_s") <= t_onset - P + dt);
    assert_true(close9(at(&s, 1, "t_s"), t_onset));
    assert_true(close9(at(&s, 2, "t_s"), t_front));
    assert_true(fabs(at(&s, 3, "t_s") - 0.3) <= dt);
    csv_free(&s);
}

/* ---- the collections --------------------------------------------------------------------------- */

#define MAX_FRAMES 32

typedef struct {
    int n;
    double t[MAX_FRAMES];
    char file[MAX_FRAMES][64];
} Collection;

static Collection read_pvd(const char *name)
{
    char path[2 * PATH_LEN];
    snprintf(path, sizeof path, "%s/%s", g_run, name);
    xmlDocPtr doc = xmlReadFile(path, NULL, XML_PARSE_NONET);
    if (!doc) fail_msg("%s is not well-formed XML", path);
    xmlNodePtr root = xmlDocGetRootElement(doc);
    assert_string_equal((const char *)root->name, "VTKFile");
    xmlChar *type = xmlGetProp(root, BAD_CAST "type");
    assert_string_equal((const char *)type, "Collection");
    xmlFree(type);
    Collection c = {0, {0}, {{0}}};
    for (xmlNodePtr col = root->children; col; col = col->next)
        for (xmlNodePtr d = col->children; d && col->type == XML_ELEMENT_NODE; d = d->next) {
            if (d->type != XML_ELEMENT_NODE || strcmp((const char *)d->name, "DataSet")) continue;
            assert_true(c.n < MAX_FRAMES);
            xmlChar *t = xmlGetProp(d, BAD_CAST "timestep"), *f = xmlGetProp(d, BAD_CAST "file");
            c.t[c.n] = strtod((const char *)t, NULL);
            snprintf(c.file[c.n++], sizeof c.file[0], "%s", (const char *)f);
            xmlFree(t);
            xmlFree(f);
        }
    xmlFreeDoc(doc);
    return c;
}

static void test_collections(void **state)
{
    (void)state;
    ensure_runs();
    const Collection g = read_pvd("grains.pvd"), b = read_pvd("bonds.pvd");
    /* 4 events and the dumps at 0, 0.1, 0.2, 0.3 s (the end is the 0.3 s dump's step: one file) */
    print_message("%d VTK frames\n", g.n);
    assert_int_equal(g.n, 7);
    assert_int_equal(b.n, g.n);
    for (int k = 0; k < g.n; k++) {
        assert_true(k == 0 || g.t[k] > g.t[k - 1]);
        assert_true(b.t[k] == g.t[k]);
        assert_int_equal(strncmp(g.file[k], "grains_", 7), 0);
        assert_string_equal(b.file[k] + 6, g.file[k] + 7); /* bonds_T.vtp beside grains_T.vtp */
        Bytes f = read_bytes(g_run, g.file[k]);
        free(f.d);
    }
}

/* ---- one .vtp file -------------------------------------------------------------------------------- */

typedef struct {
    char name[48], type[16];
    int ncomp;
    size_t ntuples, offset;
    const unsigned char *data; /* after the byte count */
    uint64_t bytes;
    char comp0[8];
} Arr;

typedef struct {
    Bytes raw;
    xmlDocPtr doc;
    int n_points, n_verts, n_lines;
    Arr a[32];
    int n;
} Vtp;

static long long prop_ll(xmlNodePtr n, const char *key)
{
    xmlChar *v = xmlGetProp(n, BAD_CAST key);
    if (!v) fail_msg("<%s> has no %s", (const char *)n->name, key);
    const long long x = strtoll((const char *)v, NULL, 10);
    xmlFree(v);
    return x;
}

static int is(xmlNodePtr n, const char *name) { return n->type == XML_ELEMENT_NODE && !strcmp((const char *)n->name, name); }

static size_t elem_size(const char *type)
{
    return !strcmp(type, "Float64") || !strcmp(type, "Int64") ? 8 : !strcmp(type, "Int32") ? 4 : 1;
}

/* The DataArrays of one section, whose tuples are `tuples` (0: per array,
 * FieldData); a cell section's connectivity has `per` of them per cell. */
static void read_section(Vtp *v, xmlNodePtr sec, size_t tuples, int per, const unsigned char *block, size_t block_len)
{
    for (xmlNodePtr d = sec->children; d; d = d->next) {
        if (!is(d, "DataArray")) continue;
        assert_true(v->n < 32);
        Arr *a = &v->a[v->n++];
        xmlChar *name = xmlGetProp(d, BAD_CAST "Name"), *type = xmlGetProp(d, BAD_CAST "type"),
                *fmt = xmlGetProp(d, BAD_CAST "format"), *c0 = xmlGetProp(d, BAD_CAST "ComponentName0");
        snprintf(a->name, sizeof a->name, "%s", (const char *)name);
        snprintf(a->type, sizeof a->type, "%s", (const char *)type);
        snprintf(a->comp0, sizeof a->comp0, "%s", c0 ? (const char *)c0 : "");
        assert_string_equal((const char *)fmt, "appended");
        xmlFree(name);
        xmlFree(type);
        xmlFree(fmt);
        xmlFree(c0);
        a->ncomp = (int)prop_ll(d, "NumberOfComponents");
        a->ntuples = tuples ? tuples : (size_t)prop_ll(d, "NumberOfTuples");
        if (!strcmp(a->name, "connectivity")) a->ntuples *= (size_t)per;
        a->offset = (size_t)prop_ll(d, "offset");
        assert_true(a->offset + 8 <= block_len);
        memcpy(&a->bytes, block + a->offset, 8);
        a->data = block + a->offset + 8;
        if (strcmp(a->type, "String"))
            assert_true(a->bytes == a->ntuples * (size_t)a->ncomp * elem_size(a->type));
        assert_true(a->offset + 8 + a->bytes <= block_len);
    }
}

static Vtp read_vtp(const char *name)
{
    Vtp v;
    memset(&v, 0, sizeof v);
    v.raw = read_bytes(g_run, name);
    const char *mark = "<AppendedData encoding=\"raw\">";
    char *app = strstr((char *)v.raw.d, mark);
    if (!app) fail_msg("%s: no raw AppendedData", name);
    const unsigned char *block = (const unsigned char *)strchr(app, '_');
    assert_non_null(block);
    block++;
    const char *tail = "\n  </AppendedData>\n</VTKFile>\n";
    assert_true(v.raw.n > strlen(tail));
    const size_t block_len = (size_t)(v.raw.d + v.raw.n - block) - strlen(tail);
    assert_memory_equal(v.raw.d + v.raw.n - strlen(tail), tail, strlen(tail));
    /* the XML before the block, closed, parsed as a document */
    const size_t head = (size_t)(app - (char *)v.raw.d);
    char *xml = malloc(head + 16);
    memcpy(xml, v.raw.d, head);
    strcpy(xml + head, "</VTKFile>\n");
    v.doc = xmlReadMemory(xml, (int)strlen(xml), name, NULL, XML_PARSE_NONET);
    free(xml);
    if (!v.doc) fail_msg("%s: the XML part is not well-formed", name);
    xmlNodePtr root = xmlDocGetRootElement(v.doc);
    assert_true(is(root, "VTKFile"));
    xmlChar *type = xmlGetProp(root, BAD_CAST "type"), *ver = xmlGetProp(root, BAD_CAST "version"),
            *ht = xmlGetProp(root, BAD_CAST "header_type"), *bo = xmlGetProp(root, BAD_CAST "byte_order");
    assert_string_equal((const char *)type, "PolyData");
    assert_string_equal((const char *)ver, "1.0");
    assert_string_equal((const char *)ht, "UInt64");
    const uint16_t one = 1;
    assert_string_equal((const char *)bo, *(const unsigned char *)&one ? "LittleEndian" : "BigEndian");
    xmlFree(type);
    xmlFree(ver);
    xmlFree(ht);
    xmlFree(bo);
    xmlNodePtr pd = root->children;
    while (pd && !is(pd, "PolyData")) pd = pd->next;
    assert_non_null(pd);
    for (xmlNodePtr s = pd->children; s; s = s->next) {
        if (is(s, "FieldData")) read_section(&v, s, 0, 1, block, block_len);
        if (!is(s, "Piece")) continue;
        v.n_points = (int)prop_ll(s, "NumberOfPoints");
        v.n_verts = (int)prop_ll(s, "NumberOfVerts");
        v.n_lines = (int)prop_ll(s, "NumberOfLines");
        const int per = v.n_lines ? 2 : 1, cells = v.n_lines ? v.n_lines : v.n_verts;
        for (xmlNodePtr q = s->children; q; q = q->next) {
            if (is(q, "PointData") || is(q, "Points")) read_section(&v, q, (size_t)v.n_points, 1, block, block_len);
            if (is(q, "CellData")) read_section(&v, q, (size_t)cells, 1, block, block_len);
            if (is(q, "Verts") || is(q, "Lines")) {
                const int k0 = v.n;
                read_section(&v, q, (size_t)cells, per, block, block_len);
                assert_int_equal(v.n - k0, 2);
                assert_string_equal(v.a[k0].name, "connectivity");
                assert_string_equal(v.a[k0 + 1].name, "offsets");
            }
        }
    }
    /* the arrays tile the block in the order listed */
    size_t end = 0;
    for (int k = 0; k < v.n; k++) {
        assert_true(v.a[k].offset == end);
        end = v.a[k].offset + 8 + v.a[k].bytes;
    }
    assert_true(end == block_len);
    return v;
}

static void vtp_free(Vtp *v)
{
    xmlFreeDoc(v->doc);
    free(v->raw.d);
}

static const Arr *arr(const Vtp *v, const char *name, int ncomp)
{
    for (int k = 0; k < v->n; k++)
        if (!strcmp(v->a[k].name, name)) {
            assert_int_equal(v->a[k].ncomp, ncomp);
            return &v->a[k];
        }
    fail_msg("no array %s", name);
    return NULL;
}

static double f64(const Arr *a, size_t i)
{
    double x;
    memcpy(&x, a->data + 8 * i, 8);
    return x;
}

static int32_t i32(const Arr *a, size_t i)
{
    int32_t x;
    memcpy(&x, a->data + 4 * i, 4);
    return x;
}

static int64_t i64(const Arr *a, size_t i)
{
    int64_t x;
    memcpy(&x, a->data + 8 * i, 8);
    return x;
}

/* ---- grains --------------------------------------------------------------------------------------------- */

/* The sigma_xx map's value at its node nearest to (x, y): a grain's own
 * lattice node (the map places each grain at its lattice position, a few mm
 * from where it settled); NAN when no node is within 4 mm. */
static double map_at(const Csv *m, double x, double y)
{
    double best = 4e-3, v = NAN;
    for (int r = 0; r < m->n_rows; r++) {
        const double d = hypot(at(m, r, "x_m") - x, at(m, r, "y_m") - y);
        if (d < best) best = d, v = at(m, r, "sxx_pa");
    }
    return v;
}

static void check_grain_frame(const char *stem, double t_pvd, int n)
{
    char name[96];
    snprintf(name, sizeof name, "grains_%s.vtp", stem);
    Vtp v = read_vtp(name);
    assert_int_equal(v.n_points, n);
    assert_int_equal(v.n_verts, n);
    assert_int_equal(v.n_lines, 0);
    const Arr *pts = arr(&v, "Points", 3), *r = arr(&v, "radius_m", 1), *layer = arr(&v, "layer", 1);
    const Arr *dx = arr(&v, "dx_m", 1), *dy = arr(&v, "dy_m", 1), *st = arr(&v, "love_stress_pa", 6);
    arr(&v, "id", 1);
    arr(&v, "velocity_m_s", 3);
    arr(&v, "angular_velocity_rad_s", 1);
    assert_string_equal(st->comp0, "XX");
    const Arr *tv = arr(&v, "TimeValue", 1);
    assert_true(fabs(f64(tv, 0) - t_pvd) <= 0.5 * json_get_number(g_summary, "dt_s"));
    const Arr *lc = arr(&v, "layer_codes", 1), *sign = arr(&v, "dy_sign", 1);
    assert_non_null(strstr((const char *)lc->data, "2 slab"));
    assert_non_null(strstr((const char *)sign->data, "toward the substratum"));
    /* against the frame's snapshot and stress map */
    char snap[96], map[96];
    snprintf(snap, sizeof snap, "snap_%s.csv", stem);
    snprintf(map, sizeof map, "stress_%s.csv", stem);
    Csv s = read_csv(g_run, snap), m = read_csv(g_run, map);
    assert_int_equal(s.n_rows, n);
    int n_slab = 0, n_map = 0;
    for (int q = 0; q < n; q++) {
        assert_true(close9(f64(pts, 3 * (size_t)q), at(&s, q, "x_m")));
        assert_true(close9(f64(pts, 3 * (size_t)q + 1), at(&s, q, "y_m")));
        assert_true(f64(pts, 3 * (size_t)q + 2) == 0.0);
        assert_true(close9(f64(r, q), at(&s, q, "r_m")));
        assert_int_equal(i32(layer, q), (int)at(&s, q, "layer"));
        assert_true(close9(f64(dx, q), at(&s, q, "dx_m")));
        assert_true(close9(f64(dy, q), at(&s, q, "dy_m")));
        for (int c = 2; c < 6; c += c == 3 ? 1 : 2) assert_true(f64(st, 6 * (size_t)q + c) == 0.0); /* ZZ, YZ, XZ */
        if (i32(layer, q) != LAYER_SLAB) continue;
        n_slab++;
        /* the rest position: y_rest = y + dy (dy toward the substratum) */
        const double v_map = map_at(&m, f64(pts, 3 * (size_t)q) - f64(dx, q), f64(pts, 3 * (size_t)q + 1) + f64(dy, q));
        if (isnan(v_map)) continue;
        n_map++;
        assert_true(fabs(v_map - f64(st, 6 * (size_t)q)) <= 5.1e-9 * fabs(v_map) + 1e-6);
    }
    assert_true(n_slab > 0);
    assert_int_equal(n_map, n_slab); /* every slab grain sits on a node of its map */
    csv_free(&s);
    csv_free(&m);
    vtp_free(&v);
}

static void test_grain_files(void **state)
{
    (void)state;
    ensure_runs();
    const int n = (int)json_get_number(g_summary, "particles");
    Csv s = read_csv(g_run, "snapshots.csv");
    const Collection g = read_pvd("grains.pvd");
    for (int k = 0; k < s.n_rows; k++) {
        char stem[32];
        snprintf(stem, sizeof stem, "%.*f", 4, at(&s, k, "name")); /* the name as printed, found below */
        int hit = -1;
        for (int j = 0; j < g.n; j++)
            if (fabs(strtod(g.file[j] + 7, NULL) - at(&s, k, "name")) < 1e-9) hit = j;
        assert_true(hit >= 0);
        snprintf(stem, sizeof stem, "%.*s", (int)(strlen(g.file[hit]) - 11), g.file[hit] + 7);
        check_grain_frame(stem, g.t[hit], n);
    }
    /* the timed dumps are well formed too */
    for (int j = 0; j < g.n; j++) {
        Vtp v = read_vtp(g.file[j]);
        assert_int_equal(v.n_points, n);
        vtp_free(&v);
    }
    csv_free(&s);
}

/* The end frame's top row against markers.csv at t_end: the same dy_m. */
static void test_dy_sign_as_markers(void **state)
{
    (void)state;
    ensure_runs();
    Csv mk = read_csv(g_run, "markers.csv"), s = read_csv(g_run, "snap_0.300.csv");
    double y_top = -INFINITY;
    for (int q = 0; q < s.n_rows; q++)
        if ((int)at(&s, q, "layer") == LAYER_SLAB) y_top = fmax(y_top, at(&s, q, "y_m") + at(&s, q, "dy_m"));
    int matched = 0;
    double mean = 0.0;
    for (int r = 0; r < mk.n_rows; r++) {
        if (fabs(at(&mk, r, "t_s") - 0.3) > 1e-6) continue;
        for (int q = 0; q < s.n_rows; q++) {
            const double x_rest = at(&s, q, "x_m") - at(&s, q, "dx_m"), y_rest = at(&s, q, "y_m") + at(&s, q, "dy_m");
            if ((int)at(&s, q, "layer") != LAYER_SLAB || fabs(y_rest - y_top) > 1e-6 || fabs(x_rest - at(&mk, r, "x_m")) > 2e-6)
                continue;
            assert_true(close9(at(&s, q, "dy_m"), at(&mk, r, "dy_m")));
            mean += at(&mk, r, "dy_m");
            matched++;
        }
    }
    print_message("%d markers at t_end: the snapshot's dy_m is theirs, mean %.4f m\n", matched, matched ? mean / matched : NAN);
    assert_true(matched >= 10);
    assert_true(mean / matched > 0.005); /* the slab has dropped: positive */
    csv_free(&mk);
    csv_free(&s);
}

/* ---- bonds ---------------------------------------------------------------------------------------------- */

static void test_bond_files(void **state)
{
    (void)state;
    ensure_runs();
    const int n = (int)json_get_number(g_summary, "particles"), nb = (int)json_get_number(g_summary, "bonds_initial");
    const Collection b = read_pvd("bonds.pvd");
    for (int k = 0; k < b.n; k++) {
        Vtp v = read_vtp(b.file[k]);
        assert_int_equal(v.n_points, n);
        assert_int_equal(v.n_lines, nb);
        assert_int_equal(v.n_verts, 0);
        const Arr *state_a = arr(&v, "state", 1), *kind = arr(&v, "kind", 1), *tb = arr(&v, "break_time_s", 1);
        const Arr *con = arr(&v, "connectivity", 1), *off = arr(&v, "offsets", 1);
        arr(&v, "normal_force_n", 1);
        arr(&v, "shear_force_n", 1);
        arr(&v, "moment_n_m", 1);
        assert_non_null(strstr((const char *)arr(&v, "bond_state_codes", 1)->data, "1 broken in tension"));
        int broken = 0;
        for (int q = 0; q < nb; q++) {
            const int s = i32(state_a, q);
            assert_true(s >= 0 && s <= 4);
            assert_true(i32(kind, q) >= 0 && i32(kind, q) <= 2);
            assert_true((s == 0) == isnan(f64(tb, q)));
            assert_true(isnan(f64(tb, q)) || f64(tb, q) <= b.t[k] + 1e-9);
            assert_true(i64(con, 2 * (size_t)q) >= 0 && i64(con, 2 * (size_t)q) < n);
            assert_true(i64(con, 2 * (size_t)q + 1) >= 0 && i64(con, 2 * (size_t)q + 1) < n);
            assert_true(i64(off, q) == 2 * (int64_t)(q + 1));
            broken += s != 0;
        }
        if (k == b.n - 1) assert_int_equal(broken, (int)json_get_number(g_summary, "bonds_broken"));
        vtp_free(&v);
    }
}

/* ---- refusal ---------------------------------------------------------------------------------------------- */

static void test_snapshot_after_t_end_refused(void **state)
{
    (void)state;
    char out[PATH_LEN + 16];
    snprintf(out, sizeof out, "%s/refused", g_dir);
    Result r = run_child(g_pst, ARGS("run", g_scene, "--out", out, RUN_SETS, "--set", "output.snapshot_times=0.1,0.45"),
                         g_dir, 60.0, "bin/pst");
    assert_int_equal(r.status, 2);
    tu_assert_contains(r.err, "output.snapshot_times: entry 2 = 0.45 s is after run.t_end = 0.3 s");
    assert_true(strchr(r.err, '\n') == r.err + strlen(r.err) - 1); /* one message */
    assert_false(exists(out));
    result_free(&r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_frames_change_nothing), cmocka_unit_test(test_event_times),
        cmocka_unit_test(test_collections),           cmocka_unit_test(test_grain_files),
        cmocka_unit_test(test_dy_sign_as_markers),    cmocka_unit_test(test_bond_files),
        cmocka_unit_test(test_snapshot_after_t_end_refused),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
