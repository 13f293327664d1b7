/* wl_forms.c -- the weak layer's collapsible forms, at physical scale.
 *
 * Owns the geometry of the weak layer (docs/MODEL.md section 5).  One form is
 * a shape given in metres (weak_layer.form, form_width, thickness,
 * top_width), built of grains of radius r_wl:
 *  - triangle: the filled triangle rasterised on a triangular (hexagonal)
 *    lattice, every pair of lattice neighbours bonded;
 *  - lambda: two legs, straight chains of grains from the feet to the apex.
 * The forms repeat along the column at a pitch set by the target porosity, on
 * a substratum row of fixed grains of the same radius; each foot grain is
 * bonded to the substratum grain below it, each top grain to the slab grain
 * above it.  The form's size follows D_wl and form_width, not the slab's
 * grain radius, so the slab and the weak-layer grains can be refined apart.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "scene/layout.h"

static int template_site(WlTemplate *t, double u, double y)
{
    DEM_CHECK(t->n < WL_MAX_SITES, "weak-layer form has more than %d grains", WL_MAX_SITES);
    t->u[t->n] = u;
    t->y[t->n] = y;
    t->foot[t->n] = t->top[t->n] = 0;
    return t->n++;
}

static void template_bond(WlTemplate *t, int a, int c)
{
    DEM_CHECK(t->nb < WL_MAX_BONDS, "weak-layer form has more than %d bonds", WL_MAX_BONDS);
    t->bi[t->nb] = a;
    t->bj[t->nb] = c;
    t->nb++;
}

/* ---- shapes on a lattice ----------------------------------------------- */

/* Whether lattice site u of row k (of `rows`) lies inside the triangle. */
static int in_shape(const WlTemplate *t, double u, int k, int rows)
{
    const double tol = 1e-9 * t->rw, B = t->half_base, f = (double)k / (rows - 1);
    return fabs(u) <= B + f * (fmin(t->half_top, B) - B) + tol;
}

/* The shape rasterised on a triangular lattice whose rows are no closer than
 * a close-packed lattice's sqrt(3) r_wl (diagonal neighbours touch, or are
 * bridged by their bond, never overlap); lattice neighbours are bonded. */
static void lattice_form(WlTemplate *t)
{
    const double rw = t->rw, span = t->dwl - 2.0 * rw, tol = 1e-9 * rw;
    const int rows = (int)floor(span / (sqrt(3.0) * rw) + 1e-9) + 1;
    const double h = span / (rows - 1), nb = fmax(2.0 * rw, hypot(rw, h)) * (1.0 + 1e-6);
    int row_of[WL_MAX_SITES];
    for (int k = 0; k < rows; k++) {
        const double y = rw + k * h, o = ((rows - 1 - k) % 2) * rw;
        for (int j = -(int)ceil(t->half_base / (2.0 * rw)) - 1; j <= (int)ceil(t->half_base / (2.0 * rw)) + 1; j++) {
            const double u = o + 2.0 * rw * j;
            if (!in_shape(t, u, k, rows)) continue;
            row_of[t->n] = k;
            const int a = template_site(t, u, y);
            t->foot[a] = k == 0;
            t->top[a] = k == rows - 1;
        }
    }
    for (int a = 0; a < t->n; a++)
        for (int c = a + 1; c < t->n; c++)
            if (abs(row_of[a] - row_of[c]) <= 1 && hypot(t->u[a] - t->u[c], t->y[a] - t->y[c]) <= nb + tol) template_bond(t, a, c);
}

/* ---- chains: lambda and A --------------------------------------------- */

/* Grains on the segment from site a to site c, ends excluded, evenly spaced
 * no closer than 2 r_wl, bonded in a chain from a to c. */
static void chain(WlTemplate *t, int a, int c)
{
    const double du = t->u[c] - t->u[a], dy = t->y[c] - t->y[a];
    int nseg = (int)floor(hypot(du, dy) / (2.0 * t->rw) * (1.0 + 1e-12));
    if (nseg < 1) nseg = 1;
    int prev = a;
    for (int k = 1; k < nseg; k++) {
        const double f = (double)k / nseg;
        const int id = template_site(t, t->u[a] + f * du, t->y[a] + f * dy);
        template_bond(t, prev, id);
        prev = id;
    }
    template_bond(t, prev, c);
}

static void chain_form(WlTemplate *t)
{
    const double rw = t->rw, ytop = t->dwl - rw, B = t->half_base;
    const int apex = template_site(t, 0.0, ytop);
    t->top[apex] = 1;
    int feet[2];
    for (int side = 0; side < 2; side++) {
        const double sgn = side ? 1.0 : -1.0;
        feet[side] = template_site(t, sgn * B, rw);
        t->foot[feet[side]] = 1;
        chain(t, feet[side], apex);
    }
}

/* Smallest common multiple of steps a and b (m) within 64 of either, or 0. */
static double common_step(double a, double b)
{
    for (int n = 1; n <= 64; n++) {
        const double m = n * a, q = m / b;
        if (fabs(q - floor(q + 0.5)) < 1e-6) return m;
    }
    return 0.0;
}

int wl_template(WlTemplate *t, const Params *p, double slab_r)
{
    memset(t, 0, sizeof *t);
    t->form = p->weak_layer_form;
    t->rw = p->weak_layer_grain_radius > 0.0 ? p->weak_layer_grain_radius : 0.5 * slab_r;
    t->dwl = p->weak_layer_thickness;
    const double rw = t->rw;
    if (t->dwl < (2.0 + sqrt(3.0)) * rw * (1.0 - 1e-9)) return 1;
    /* feet on substratum grains: a whole number of r_wl from the centre line */
    t->half_base = rw * fmax(0.0, floor((0.5 * p->weak_layer_form_width - rw) / rw + 0.5));
    if (t->form == WL_FORM_LAMBDA) {
        chain_form(t);
    } else {
        /* lattice forms: the bottom row is shifted by rw when the row count is even */
        const int rows = (int)floor((t->dwl - 2.0 * rw) / (sqrt(3.0) * rw) + 1e-9) + 1;
        const double o = ((rows - 1) % 2) * rw;
        t->half_base = o + 2.0 * rw * floor((t->half_base - o) / (2.0 * rw) + 0.5);
        t->half_top = fmax(0.0, 0.5 * p->weak_layer_top_width - rw);
        lattice_form(t);
    }
    /* pitch from the target porosity, in steps that hold a whole number of
     * substratum grains (so one substratum row serves every foot) and of slab
     * grains (so every top grain sits right below a slab grain and its bond
     * to the slab is normal to the interface); forms never touch.  Without
     * such a step (or with a pitch asked for that is none) the top grains
     * bond to the nearest slab grain, at a slant. */
    const double step = common_step(2.0 * rw, 2.0 * slab_r);
    const double solid = t->n * M_PI * rw * rw;
    const double min_pitch = 2.0 * t->half_base + 4.0 * rw;
    if (p->weak_layer_form_pitch > 0.0) {
        /* a pitch asked for: whole substratum grains; aligned with the slab
         * only if it also holds whole slab grains */
        t->pitch = 2.0 * rw * fmax(ceil(min_pitch / (2.0 * rw) - 1e-9), floor(p->weak_layer_form_pitch / (2.0 * rw) + 0.5));
        t->aligned = step > 0.0 && fabs(t->pitch / step - floor(t->pitch / step + 0.5)) < 1e-6;
    } else {
        t->aligned = step > 0.0;
        const double grid = t->aligned ? step : 2.0 * rw;
        const double want = solid / ((1.0 - p->weak_layer_porosity) * t->dwl);
        t->pitch = grid * fmax(ceil(min_pitch / grid - 1e-9), floor(want / grid + 0.5));
    }
    /* the first form's centre line: under the slab grain nearest half a
     * pitch when aligned (then every form's top grain is), else half a pitch */
    t->x_first = t->aligned ? slab_r + 2.0 * slab_r * floor((0.5 * t->pitch - slab_r) / (2.0 * slab_r) + 0.5) : 0.5 * t->pitch;
    t->sub_align = t->x_first + t->half_base;
    t->porosity = 1.0 - solid / (t->pitch * t->dwl);
    return 0;
}

/* ---- placing forms ----------------------------------------------------- */

/* Builder id of the substratum grain at x, or -1. */
static int substratum_at(const PstLayout *lay, double x)
{
    const long j = lround((x - lay->sub_x0) / lay->sub_step);
    return j >= 0 && j < lay->n_sub && fabs(lay->sub_x0 + j * lay->sub_step - x) < 1e-6 * lay->sub_step ? lay->sub_id[j] : -1;
}

void build_substratum(Builder *bl, PstLayout *lay)
{
    const double lo = -lay->sub_margin * lay->r, hi = lay->L + lay->sub_margin * lay->r;
    const double rs = lay->wl.n > 0 ? lay->wl.rw : 0.5 * lay->r;
    lay->sub_step = 2.0 * rs;
    /* aligned with the feet: form m's feet sit at x_first + m pitch +- half_base */
    const double align = lay->wl.n > 0 ? lay->wl.sub_align : 0.0;
    lay->sub_x0 = align - lay->sub_step * ceil((align - lo) / lay->sub_step);
    lay->n_sub = (int)floor((hi - lay->sub_x0) / lay->sub_step) + 1;
    lay->sub_id = dem_malloc((size_t)lay->n_sub * sizeof(int));
    for (int j = 0; j < lay->n_sub; j++)
        lay->sub_id[j] = builder_grain(bl, lay->sub_x0 + j * lay->sub_step, -rs, rs, 1000.0, LAYER_SUBSTRATUM, 1);
}

/* Slab bottom-row grain nearest to x (its builder id). */
static int slab_above(const PstLayout *lay, double x)
{
    long ix = lround((x - lay->r) / (2.0 * lay->r));
    if (ix < 0) ix = 0;
    if (ix > lay->nx - 1) ix = lay->nx - 1;
    return lay->slab_id[ix];
}

/* One form centred at xm: its grains, internal bonds, feet bonded to the
 * substratum grain below, top grains bonded to the slab grain above. */
static void build_form(Builder *bl, const PstLayout *lay, double xm, double rho)
{
    const WlTemplate *t = &lay->wl;
    int id[WL_MAX_SITES];
    for (int a = 0; a < t->n; a++) id[a] = builder_grain(bl, xm + t->u[a], t->y[a], t->rw, rho, LAYER_WL, 0);
    for (int e = 0; e < t->nb; e++) builder_bond(bl, id[t->bi[e]], id[t->bj[e]], BOND_WL);
    for (int a = 0; a < t->n; a++) {
        if (t->foot[a]) {
            const int sub = substratum_at(lay, xm + t->u[a]);
            DEM_CHECK(sub >= 0, "weak-layer foot at x = %g m has no substratum grain", xm + t->u[a]);
            builder_bond(bl, id[a], sub, BOND_WL);
        }
        if (t->top[a]) builder_bond(bl, id[a], slab_above(lay, xm + t->u[a]), BOND_INTERFACE);
    }
}

void build_weak_layer(Builder *bl, const PstLayout *lay, double rho, double *solid_area)
{
    *solid_area = 0.0;
    for (int m = 0; m < lay->n_forms; m++) {
        build_form(bl, lay, lay->wl.x_first + m * lay->wl.pitch, rho);
        *solid_area += lay->wl.n * M_PI * lay->wl.rw * lay->wl.rw;
    }
}
