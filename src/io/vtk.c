/* vtk.c -- owns the visual outputs of one frame of a run: VTK XML PolyData of
 * the grains and of the bonds (for ParaView), the .pvd collections that make
 * them one animated data set, and the grain snapshots as CSV (for gnuplot,
 * paper Fig. 7).  See vtk.h for the contents of each file.
 *
 * Format: VTK XML PolyData, version 1.0, header_type UInt64, every array in
 * one raw appended block (format="appended", encoding="raw"): each array is
 * a UInt64 byte count followed by its values, in the machine's byte order
 * (stated in byte_order).  Float64 for every real number, Int32 for codes,
 * Int64 for the cell topology; z = 0 (the model is 2D).  A raw block is not
 * valid XML text, but it is what VTK's own writers emit by default and what
 * its readers read fastest; the XML part before it is well formed and says
 * where each array starts (offset, in bytes after the block's "_").
 *
 * Names and units: every array's name ends in its SI unit (radius_m,
 * normal_force_n, ...); the int codes of layer, bond state and bond kind,
 * the sign of dy and the units are spelled out in the file itself, as
 * FieldData strings (ParaView: Information panel) and in an XML comment.
 */
#include "io/vtk.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "io/atomic.h"
#include "io/outputs.h"

Frame frame_of_sim(const Sim *s, const double *sxx, const double *syy, const double *sxy)
{
    const Grains *g = &s->g;
    const Bonds *b = &s->b;
    const Frame f = {s->t, s->step, g->x, g->y, g->vx, g->vy, g->om, sxx, syy, sxy,
                     b->intact, b->mode, b->fn, b->fs, b->mom};
    return f;
}

/* ---- the legends written into every file ------------------------------------ */

static const char LEGEND_LAYER[] = "layer: 0 substratum (fixed), 1 weak layer, 2 slab, 3 test rig";
static const char LEGEND_STATE[] = "state: 0 intact, 1 broken in tension, 2 broken in shear, 3 broken in bending, 4 cut by the saw";
static const char LEGEND_KIND[] = "kind: 0 slab, 1 weak layer, 2 slab to weak layer or weak layer to substratum";
static const char LEGEND_SIGN[] = "dy_m > 0: the grain moved toward the substratum (the slab dropped), slope-normal, "
                                  "as markers.csv; dx_m along the column; both from the rest position after settling";
static const char LEGEND_UNITS[] = "SI units; each array's name ends in its unit (m, m_s = m/s, rad_s, pa, n, n_m, s)";

/* ---- arrays of the appended block ----------------------------------------------- */

enum { VT_F64, VT_I32, VT_I64, VT_STR };
static const char *const VT_NAME[] = {"Float64", "Int32", "Int64", "String"};

typedef struct {
    const char *name;
    int type, ncomp;
    size_t ntuples, bytes;
    const char *comp_names; /* space-separated, or NULL */
    void *data;
} VtkArray;

#define VTK_MAX_ARRAYS 24

/* A file's arrays in the order they are listed, and so stored. */
typedef struct {
    VtkArray a[VTK_MAX_ARRAYS];
    int n;
} VtkArrays;

static size_t vt_size(int type) { return type == VT_STR ? 1 : type == VT_I32 ? 4 : 8; }

/* A new array of `bytes` bytes holding ntuples x ncomp values (zeroed). */
static void *arr_new(VtkArrays *v, const char *name, int type, int ncomp, size_t ntuples, size_t bytes)
{
    DEM_CHECK(v->n < VTK_MAX_ARRAYS, "vtk: too many arrays");
    VtkArray *a = &v->a[v->n++];
    *a = (VtkArray){name, type, ncomp, ntuples, bytes, NULL, dem_calloc(bytes ? bytes : 1, 1)};
    return a->data;
}

static void *arr_add(VtkArrays *v, const char *name, int type, int ncomp, size_t ntuples)
{
    return arr_new(v, name, type, ncomp, ntuples, ntuples * (size_t)ncomp * vt_size(type));
}

/* A one-tuple string array (FieldData): the text and its NUL. */
static void arr_add_text(VtkArrays *v, const char *name, const char *text)
{
    const size_t n = strlen(text) + 1;
    memcpy(arr_new(v, name, VT_STR, 1, 1, n), text, n);
}

static void arrs_free(VtkArrays *v)
{
    for (int k = 0; k < v->n; k++) free(v->a[k].data);
    v->n = 0;
}

/* The DataArray element of array k, whose data start at *offset in the block
 * (field: a FieldData array). */
static void arr_tag(FILE *f, const VtkArrays *v, int k, size_t *offset, const char *indent, int field)
{
    const VtkArray *a = &v->a[k];
    fprintf(f, "%s<DataArray type=\"%s\" Name=\"%s\" NumberOfComponents=\"%d\"", indent, VT_NAME[a->type], a->name,
            a->ncomp);
    if (field) fprintf(f, " NumberOfTuples=\"%zu\"", a->ntuples); /* field data: no piece gives the count */
    if (a->comp_names) {
        char buf[128];
        snprintf(buf, sizeof buf, "%s", a->comp_names);
        int c = 0;
        for (char *save = NULL, *w = strtok_r(buf, " ", &save); w; w = strtok_r(NULL, " ", &save))
            fprintf(f, " ComponentName%d=\"%s\"", c++, w);
    }
    fprintf(f, " format=\"appended\" offset=\"%zu\"/>\n", *offset);
    *offset += sizeof(uint64_t) + a->bytes;
}

/* The arrays [k0, k1) as the DataArray elements of one section. */
static void arr_tags(FILE *f, const VtkArrays *v, int k0, int k1, size_t *offset, const char *indent, int field)
{
    for (int k = k0; k < k1; k++) arr_tag(f, v, k, offset, indent, field);
}

/* The appended block: "_" then, per array, its byte count and its bytes. */
static void arr_block(FILE *f, const VtkArrays *v)
{
    fputs("  <AppendedData encoding=\"raw\">\n   _", f);
    for (int k = 0; k < v->n; k++) {
        const uint64_t nb = v->a[k].bytes;
        fwrite(&nb, sizeof nb, 1, f);
        if (nb) fwrite(v->a[k].data, 1, (size_t)nb, f);
    }
    fputs("\n  </AppendedData>\n</VTKFile>\n", f);
}

static int little_endian(void)
{
    const uint16_t one = 1;
    unsigned char c;
    memcpy(&c, &one, 1);
    return c == 1;
}

/* From <?xml to <PolyData>, with the legends as a comment. */
static void file_head(FILE *f, const Frame *fr, const char *what)
{
    fprintf(f, "<?xml version=\"1.0\"?>\n<!-- snowdem %s at t = %.9g s (step %ld).\n     %s\n     %s\n     %s\n     %s\n"
               "     %s -->\n",
            what, fr->t, fr->step, LEGEND_UNITS, LEGEND_SIGN, LEGEND_LAYER, LEGEND_STATE, LEGEND_KIND);
    fprintf(f, "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"%s\" header_type=\"UInt64\">\n  <PolyData>\n",
            little_endian() ? "LittleEndian" : "BigEndian");
}

/* FieldData arrays: the time and the legends (the file's first arrays). */
static int field_arrays(VtkArrays *v, const Frame *fr)
{
    double *t = arr_add(v, "TimeValue", VT_F64, 1, 1);
    t[0] = fr->t;
    arr_add_text(v, "units", LEGEND_UNITS);
    arr_add_text(v, "dy_sign", LEGEND_SIGN);
    arr_add_text(v, "layer_codes", LEGEND_LAYER);
    arr_add_text(v, "bond_state_codes", LEGEND_STATE);
    arr_add_text(v, "bond_kind_codes", LEGEND_KIND);
    return v->n;
}

/* Points: the grain centres, z = 0. */
static void point_array(VtkArrays *v, const Sim *s, const Frame *fr)
{
    const int n = s->g.n;
    double *p = arr_add(v, "Points", VT_F64, 3, (size_t)n);
    for (int k = 0; k < n; k++) {
        p[3 * k] = fr->x[k];
        p[3 * k + 1] = fr->y[k];
    }
}

/* Cell topology: n cells of `per` points each, point ids from ids (NULL: k). */
static void cell_arrays(VtkArrays *v, int n, int per, const int *ia, const int *ib)
{
    int64_t *c = arr_add(v, "connectivity", VT_I64, 1, (size_t)n * (size_t)per);
    int64_t *o = arr_add(v, "offsets", VT_I64, 1, (size_t)n);
    for (int k = 0; k < n; k++) {
        if (per == 1) c[k] = k;
        else c[2 * k] = ia[k], c[2 * k + 1] = ib[k];
        o[k] = (int64_t)(k + 1) * per;
    }
}

/* One section element (PointData, CellData, ...) listing arrays [k0, k1). */
static void section(FILE *f, const char *tag, const char *attrs, const VtkArrays *v, int k0, int k1, size_t *off)
{
    fprintf(f, "      <%s%s>\n", tag, attrs);
    arr_tags(f, v, k0, k1, off, "        ", 0);
    fprintf(f, "      </%s>\n", tag);
}

/* Header, FieldData, the piece's sections in order, the block: the sections
 * are [cut[i], cut[i+1]) of the arrays after the field data. */
typedef struct {
    const char *tag, *attrs;
} Section;

static void write_polydata(FILE *f, const Frame *fr, const char *what, const VtkArrays *v, int n_field, const char *piece,
                           const Section *sec, const int *cut, int n_sec)
{
    size_t off = 0;
    file_head(f, fr, what);
    fputs("    <FieldData>\n", f);
    arr_tags(f, v, 0, n_field, &off, "      ", 1);
    fputs("    </FieldData>\n", f);
    fprintf(f, "    <Piece %s>\n", piece);
    for (int k = 0; k < n_sec; k++) section(f, sec[k].tag, sec[k].attrs, v, cut[k], cut[k + 1], &off);
    fputs("    </Piece>\n  </PolyData>\n", f);
    arr_block(f, v);
}

/* ---- grains ---------------------------------------------------------------------- */

/* Point data of the grains (see vtk.h). */
static void grain_arrays(VtkArrays *v, const Sim *s, const Frame *fr)
{
    const Grains *g = &s->g;
    const size_t n = (size_t)g->n;
    int32_t *id = arr_add(v, "id", VT_I32, 1, n);
    double *r = arr_add(v, "radius_m", VT_F64, 1, n);
    int32_t *layer = arr_add(v, "layer", VT_I32, 1, n);
    double *vel = arr_add(v, "velocity_m_s", VT_F64, 3, n);
    double *om = arr_add(v, "angular_velocity_rad_s", VT_F64, 1, n);
    double *dx = arr_add(v, "dx_m", VT_F64, 1, n);
    double *dy = arr_add(v, "dy_m", VT_F64, 1, n);
    for (size_t k = 0; k < n; k++) {
        id[k] = (int32_t)k;
        r[k] = g->r[k];
        layer[k] = g->layer[k];
        vel[3 * k] = fr->vx[k];
        vel[3 * k + 1] = fr->vy[k];
        om[k] = fr->om[k];
        dx[k] = fr->x[k] - g->x_ref[k];
        dy[k] = g->y_ref[k] - fr->y[k];
    }
    if (!fr->sxx) return;
    double *st = arr_add(v, "love_stress_pa", VT_F64, 6, n);
    v->a[v->n - 1].comp_names = "XX YY ZZ XY YZ XZ";
    for (size_t k = 0; k < n; k++) {
        st[6 * k] = fr->sxx[k];
        st[6 * k + 1] = fr->syy[k];
        st[6 * k + 3] = fr->sxy[k];
    }
}

/* One file: the field data, the piece's data arrays (fill, tagged data_tag
 * with data_attrs), the points, and `cells` cells of `per` points (ia, ib:
 * the two points of a line; NULL for one vertex per point). */
typedef void (*DataArrays)(VtkArrays *v, const Sim *s, const Frame *fr);

static void write_piece(const Sim *s, const Frame *fr, const char *dir, const char *name, const char *what,
                        DataArrays fill, const char *data_tag, const char *data_attrs, int cells, int per,
                        const int *ia, const int *ib)
{
    VtkArrays v = {.n = 0};
    const int n_field = field_arrays(&v, fr);
    fill(&v, s, fr);
    const int n_data = v.n;
    point_array(&v, s, fr);
    cell_arrays(&v, cells, per, ia, ib);
    char piece[200];
    snprintf(piece, sizeof piece, "NumberOfPoints=\"%d\" NumberOfVerts=\"%d\" NumberOfLines=\"%d\" NumberOfStrips=\"0\" "
             "NumberOfPolys=\"0\"", s->g.n, per == 1 ? cells : 0, per == 2 ? cells : 0);
    const Section sec[] = {{data_tag, data_attrs}, {"Points", ""}, {per == 1 ? "Verts" : "Lines", ""}};
    const int cut[] = {n_field, n_data, n_data + 1, v.n};
    AtomicFile a;
    FILE *f = atomic_open(&a, dir, name);
    write_polydata(f, fr, what, &v, n_field, piece, sec, cut, 3);
    atomic_commit(&a);
    arrs_free(&v);
}

void vtk_write_grains(const Sim *s, const Frame *fr, const char *dir, const char *name)
{
    char attrs[96];
    snprintf(attrs, sizeof attrs, " Scalars=\"dy_m\" Vectors=\"velocity_m_s\"%s", fr->sxx ? " Tensors=\"love_stress_pa\"" : "");
    write_piece(s, fr, dir, name, "grains", grain_arrays, "PointData", attrs, s->g.n, 1, NULL, NULL);
}

/* ---- bonds ----------------------------------------------------------------------- */

/* Cell data of the bonds (see vtk.h). */
static void bond_arrays(VtkArrays *v, const Sim *s, const Frame *fr)
{
    const Bonds *b = &s->b;
    const size_t n = (size_t)b->n;
    int32_t *state = arr_add(v, "state", VT_I32, 1, n);
    int32_t *kind = arr_add(v, "kind", VT_I32, 1, n);
    double *fn = arr_add(v, "normal_force_n", VT_F64, 1, n);
    double *fs = arr_add(v, "shear_force_n", VT_F64, 1, n);
    double *mom = arr_add(v, "moment_n_m", VT_F64, 1, n);
    double *tb = arr_add(v, "break_time_s", VT_F64, 1, n);
    for (size_t k = 0; k < n; k++) {
        state[k] = fr->intact[k] ? 0 : fr->mode[k];
        kind[k] = b->kind[k];
        fn[k] = fr->fn[k];
        fs[k] = fr->fs[k];
        mom[k] = fr->mom[k];
        tb[k] = fr->intact[k] ? NAN : b->t_break[k];
    }
}

void vtk_write_bonds(const Sim *s, const Frame *fr, const char *dir, const char *name)
{
    write_piece(s, fr, dir, name, "bonds", bond_arrays, "CellData", " Scalars=\"state\"", s->b.n, 2, s->b.i, s->b.j);
}

/* ---- collections and snapshots ------------------------------------------------------- */

void vtk_write_collection(const char *dir, const char *name, const double *t, const char *const *files, int n)
{
    AtomicFile af;
    FILE *f = atomic_open(&af, dir, name);
    fprintf(f, "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n");
    for (int k = 0; k < n; k++) fprintf(f, "    <DataSet timestep=\"%.9g\" part=\"0\" file=\"%s\"/>\n", t[k], files[k]);
    fprintf(f, "  </Collection>\n</VTKFile>\n");
    atomic_commit(&af);
}

void snapshot_write(const Sim *s, const Frame *fr, const char *dir, const char *name)
{
    const Grains *g = &s->g;
    AtomicFile a;
    FILE *f = atomic_open(&a, dir, name);
    out_csv_header(f, OG_snapshot);
    for (int k = 0; k < g->n; k++)
        fprintf(f, "%.9g,%.9g,%.9g,%d,%.9g,%.9g\n", fr->x[k], fr->y[k], g->r[k], (int)g->layer[k], fr->x[k] - g->x_ref[k],
                g->y_ref[k] - fr->y[k]);
    atomic_commit(&a);
}
