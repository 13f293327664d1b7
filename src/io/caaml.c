/* caaml.c -- see caaml.h.  A libxml2 tree walk: the root checked, then the
 * few elements we need found by local name in the document's namespace. */
#include "io/caaml.h"

#include <libxml/parser.h>
#include <libxml/tree.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "analysis/outcome.h"
#include "core/cli.h"
#include "core/error.h"
#include "core/text.h"

#define CAAML_NS_PREFIX "http://caaml.org/Schemas/SnowProfileIACS/v6"
#define CAAML_MAX_LENGTH_M 50.0

typedef struct {
    const char *path;
    const xmlChar *ns;      /* the root's namespace href */
    char *err;
    size_t len;
} Doc;

__attribute__((format(printf, 3, 4)))
static int fail_at(const Doc *d, const xmlNode *n, const char *fmt, ...)
{
    int k = snprintf(d->err, d->len, "%s:%ld: element %s: ", d->path, n ? xmlGetLineNo(n) : 0L,
                     n ? (const char *)n->name : "?");
    va_list ap;
    va_start(ap, fmt);
    text_vappend_error(d->err, d->len, k, fmt, ap);
    va_end(ap);
    return 1;
}

/* An element of the CAAML namespace with this local name. */
static int is(const Doc *d, const xmlNode *n, const char *name)
{
    return n && n->type == XML_ELEMENT_NODE && n->ns && xmlStrEqual(n->ns->href, d->ns) &&
           xmlStrEqual(n->name, (const xmlChar *)name);
}

/* The first child of n with that name, or NULL. */
static xmlNode *child(const Doc *d, const xmlNode *n, const char *name)
{
    for (xmlNode *c = n ? n->children : NULL; c; c = c->next)
        if (is(d, c, name)) return c;
    return NULL;
}

/* The element at a path of names below n ("a/b/c"), or NULL. */
static xmlNode *descend(const Doc *d, const xmlNode *n, const char *path)
{
    char buf[256], *save = NULL;
    snprintf(buf, sizeof buf, "%s", path);
    xmlNode *at = (xmlNode *)n;
    for (char *name = strtok_r(buf, "/", &save); name && at; name = strtok_r(NULL, "/", &save)) at = child(d, at, name);
    return at;
}

/* The element's text as a number; nonzero with a message. */
static int number_of(const Doc *d, const xmlNode *n, double *x)
{
    xmlChar *text = xmlNodeGetContent(n);
    char buf[128];
    snprintf(buf, sizeof buf, "%s", text ? (const char *)text : "");
    xmlFree(text);
    char *s = text_trim(buf), *end;
    *x = strtod(s, &end);
    if (end == s || *end || !isfinite(*x)) return fail_at(d, n, "'%s' is not a number", s);
    return 0;
}

/* The uom attribute (or "" when absent). */
static void uom_of(const xmlNode *n, char *buf, size_t len)
{
    xmlChar *u = xmlGetProp(n, (const xmlChar *)"uom");
    snprintf(buf, len, "%s", u ? (const char *)u : "");
    xmlFree(u);
}

/* A length in m from a value with uom cm, m or mm; `zero_ok` admits 0
 * (depths).  Nonzero with a message. */
static int length_of(const Doc *d, const xmlNode *n, int zero_ok, double *m)
{
    char uom[32];
    double x;
    if (number_of(d, n, &x)) return 1;
    uom_of(n, uom, sizeof uom);
    const double scale = !strcmp(uom, "cm") ? 0.01 : !strcmp(uom, "m") ? 1.0 : !strcmp(uom, "mm") ? 0.001 : NAN;
    if (isnan(scale))
        return fail_at(d, n, "uom '%s' is not a length unit (allowed cm, m, mm)", uom[0] ? uom : "(missing)");
    *m = x * scale;
    if (!(zero_ok ? *m >= 0.0 : *m > 0.0) || *m > CAAML_MAX_LENGTH_M)
        return fail_at(d, n, "%g %s is not a length in %s%g m", x, uom, zero_ok ? "[0, " : "(0, ", CAAML_MAX_LENGTH_M);
    return 0;
}

/* A required length child of n. */
static int need_length(const Doc *d, const xmlNode *n, const char *name, int zero_ok, double *m)
{
    const xmlNode *c = child(d, n, name);
    if (!c) return fail_at(d, n, "has no %s (a length with uom cm or m)", name);
    return length_of(d, c, zero_ok, m);
}

static int density_of(const Doc *d, const xmlNode *n, double *rho)
{
    char uom[32];
    if (number_of(d, n, rho)) return 1;
    uom_of(n, uom, sizeof uom);
    if (strcmp(uom, "kgm-3")) return fail_at(d, n, "uom '%s' is not kgm-3", uom[0] ? uom : "(missing)");
    if (!(*rho > 0.0 && *rho <= 917.0)) return fail_at(d, n, "%g kg/m^3 is not a snow density in (0, 917]", *rho);
    return 0;
}

/* One Layer: depthTop and thickness required, density optional (needed). */
static int read_layer(const Doc *d, const xmlNode *n, int need_density, CaamlLayer *l)
{
    l->line = (int)xmlGetLineNo(n);
    l->density_kg_m3 = NAN;
    if (need_length(d, n, "depthTop", 1, &l->depth_top_m) || need_length(d, n, "thickness", 0, &l->thickness_m))
        return 1;
    const xmlNode *rho = child(d, n, "density");
    if (rho) return density_of(d, rho, &l->density_kg_m3);
    return need_density ? fail_at(d, n, "has no density (kgm-3)") : 0;
}

/* The Layer children of a profile element (stratProfile, densityProfile). */
static int read_layers(const Doc *d, const xmlNode *prof, int need_density, CaamlLayer **out, int *n_out)
{
    int n = 0;
    for (xmlNode *c = prof ? prof->children : NULL; c; c = c->next) n += is(d, c, "Layer");
    *out = dem_calloc((size_t)(n ? n : 1), sizeof **out);
    *n_out = 0;
    for (xmlNode *c = prof ? prof->children : NULL; c; c = c->next)
        if (is(d, c, "Layer") && read_layer(d, c, need_density, &(*out)[(*n_out)++])) return 1;
    return 0;
}

static int outcome_of(const Doc *d, const xmlNode *n, int *outcome)
{
    xmlChar *t = xmlNodeGetContent(n);
    char buf[64];
    snprintf(buf, sizeof buf, "%s", t ? (const char *)t : "");
    xmlFree(t);
    const char *s = text_trim(buf);
    *outcome = !strcmp(s, "End") ? OUTCOME_END : !strcmp(s, "SF") ? OUTCOME_SF : !strcmp(s, "Arr") ? OUTCOME_ARR : -1;
    if (*outcome < 0) return fail_at(d, n, "'%s' is not a PST result (allowed End, SF, Arr)", s);
    return 0;
}

/* One PropSawTest: noFailure, or failedOn with its layer and results. */
static int read_pst(const Doc *d, const xmlNode *n, CaamlPst *t)
{
    t->line = (int)xmlGetLineNo(n);
    t->wl_thickness_m = t->depth_top_m = t->cut_length_m = t->column_length_m = NAN;
    t->outcome = -1;
    const xmlNode *on = child(d, n, "failedOn");
    if (!on) {
        if (child(d, n, "noFailure")) return 0;
        return fail_at(d, n, "has neither failedOn nor noFailure");
    }
    t->failed = 1;
    const xmlNode *layer = child(d, on, "Layer"), *res = child(d, on, "Results");
    if (!layer) return fail_at(d, on, "has no Layer (the failure layer's depthTop)");
    if (!res) return fail_at(d, on, "has no Results (fracturePropagation, cutLength, columnLength)");
    if (need_length(d, layer, "depthTop", 0, &t->depth_top_m)) return 1;
    const xmlNode *th = child(d, layer, "thickness");
    if (th && length_of(d, th, 0, &t->wl_thickness_m)) return 1;
    const xmlNode *prop = child(d, res, "fracturePropagation");
    if (!prop) return fail_at(d, res, "has no fracturePropagation (End, SF or Arr)");
    if (outcome_of(d, prop, &t->outcome) || need_length(d, res, "cutLength", 0, &t->cut_length_m) ||
        need_length(d, res, "columnLength", 0, &t->column_length_m))
        return 1;
    if (!(t->cut_length_m < t->column_length_m))
        return fail_at(d, child(d, res, "cutLength"), "%g m is not shorter than the columnLength %g m", t->cut_length_m,
                       t->column_length_m);
    return 0;
}

static int read_tests(const Doc *d, const xmlNode *meas, CaamlProfile *p)
{
    const xmlNode *tests = child(d, meas, "stbTests");
    int n = 0;
    for (xmlNode *c = tests ? tests->children : NULL; c; c = c->next) n += is(d, c, "PropSawTest");
    p->pst = dem_calloc((size_t)(n ? n : 1), sizeof *p->pst);
    for (xmlNode *c = tests ? tests->children : NULL; c; c = c->next)
        if (is(d, c, "PropSawTest") && read_pst(d, c, &p->pst[p->n_pst++])) return 1;
    if (n == 0) return fail_at(d, tests ? tests : meas, "has no PropSawTest (stbTests/PropSawTest)");
    return 0;
}

static int read_slope(const Doc *d, const xmlNode *root, CaamlProfile *p)
{
    p->slope_deg = NAN;
    const xmlNode *pos = descend(d, root, "locRef/validSlopeAngle/SlopeAnglePosition");
    if (!pos) return 0;
    const xmlNode *v = child(d, pos, "position");
    char uom[32];
    uom_of(pos, uom, sizeof uom);
    if (!v) return fail_at(d, pos, "has no position (the slope angle)");
    if (uom[0] && strcmp(uom, "deg")) return fail_at(d, pos, "uom '%s' is not deg", uom);
    if (number_of(d, v, &p->slope_deg)) return 1;
    if (!(p->slope_deg >= 0.0 && p->slope_deg < 90.0))
        return fail_at(d, v, "%g deg is not a slope angle in [0, 90)", p->slope_deg);
    return 0;
}

/* The measurements: top down only, layers, densities, tests. */
static int read_measurements(const Doc *d, const xmlNode *root, CaamlProfile *p)
{
    const xmlNode *meas = descend(d, root, "snowProfileResultsOf/SnowProfileMeasurements");
    if (!meas) return fail_at(d, root, "has no snowProfileResultsOf/SnowProfileMeasurements");
    xmlChar *dir = xmlGetProp(meas, (const xmlChar *)"dir");
    const int top_down = !dir || xmlStrEqual(dir, (const xmlChar *)"top down");
    char dir_text[64];
    snprintf(dir_text, sizeof dir_text, "%s", dir ? (const char *)dir : "");
    xmlFree(dir);
    if (!top_down) return fail_at(d, meas, "dir = '%s': only top-down profiles (depths from the surface) are read", dir_text);
    return read_layers(d, child(d, meas, "stratProfile"), 0, &p->layer, &p->n_layer) ||
           read_layers(d, child(d, meas, "densityProfile"), 1, &p->density, &p->n_density) || read_tests(d, meas, p);
}

/* The root: a SnowProfile in a CAAML v6 namespace. */
static int check_root(Doc *d, const xmlNode *root)
{
    if (!root) return cli_fail(d->err, d->len, "%s: empty XML document (expected a CAAML v6 SnowProfile)", d->path);
    const char *href = root->ns ? (const char *)root->ns->href : "";
    if (!xmlStrEqual(root->name, (const xmlChar *)"SnowProfile") || strncmp(href, CAAML_NS_PREFIX, strlen(CAAML_NS_PREFIX)))
        return cli_fail(d->err, d->len, "%s:%ld: element %s: not a CAAML v6 snow profile (expected SnowProfile in the "
                        "namespace %s.x, found namespace '%s')", d->path, xmlGetLineNo(root), (const char *)root->name,
                        CAAML_NS_PREFIX, href);
    d->ns = root->ns->href;
    return 0;
}

/* The document, or NULL with libxml2's first error (line and message). */
static xmlDoc *parse_file(const char *path, char *err, size_t len)
{
    xmlParserCtxt *ctxt = xmlNewParserCtxt();
    if (!ctxt) dem_fatal("libxml2: out of memory");
    /* no network, no entity substitution (no XXE), quiet: the error is ours to report */
    xmlDoc *doc = xmlCtxtReadFile(ctxt, path, NULL, XML_PARSE_NONET | XML_PARSE_NOERROR | XML_PARSE_NOWARNING);
    if (!doc) {
        const xmlError *e = xmlCtxtGetLastError(ctxt);
        char msg[512];
        snprintf(msg, sizeof msg, "%s", e && e->message ? e->message : "cannot be read");
        text_trim(msg);
        if (e && e->line > 0) cli_fail(err, len, "%s:%d: not XML: %s", path, e->line, msg);
        else cli_fail(err, len, "%s: not XML: %s", path, msg);
    }
    xmlFreeParserCtxt(ctxt);
    return doc;
}

int caaml_read(const char *path, CaamlProfile *p, char *err, size_t len)
{
    memset(p, 0, sizeof *p);
    p->slope_deg = NAN;
    snprintf(p->path, sizeof p->path, "%s", path);
    FILE *f = fopen(path, "r");
    if (!f) return cli_fail(err, len, "%s: cannot open the snow profile", path);
    fclose(f);
    xmlDoc *doc = parse_file(path, err, len);
    if (!doc) return 1;
    Doc d = {p->path, NULL, err, len};
    const xmlNode *root = xmlDocGetRootElement(doc);
    const int bad = check_root(&d, root) || read_slope(&d, root, p) || read_measurements(&d, root, p);
    xmlFreeDoc(doc);
    if (bad) caaml_free(p);
    return bad;
}

void caaml_free(CaamlProfile *p)
{
    free(p->layer);
    free(p->density);
    free(p->pst);
    p->layer = p->density = NULL;
    p->pst = NULL;
    p->n_layer = p->n_density = p->n_pst = 0;
}

/* Density-weighted length and covered length of the layers over [0, depth);
 * the first layer without a density inside, when no fill (its index). */
static int cover(const CaamlLayer *l, int n, double depth, double fill, double *mass, double *covered)
{
    *mass = *covered = 0.0;
    for (int k = 0; k < n; k++) {
        const double top = l[k].depth_top_m, bottom = fmin(top + l[k].thickness_m, depth);
        if (!(bottom > top)) continue;
        const double rho = isnan(l[k].density_kg_m3) ? fill : l[k].density_kg_m3;
        if (isnan(rho)) return k;
        *mass += rho * (bottom - top);
        *covered += bottom - top;
    }
    return -1;
}

int caaml_slab_density(const CaamlProfile *p, double depth, double fill, double *rho, char *err, size_t len)
{
    const int dens = p->n_density > 0;
    const CaamlLayer *l = dens ? p->density : p->layer;
    const int n = dens ? p->n_density : p->n_layer;
    double mass, covered;
    const int missing = cover(l, n, depth, fill, &mass, &covered);
    if (missing >= 0)
        return cli_fail(err, len, "%s:%d: element Layer: the layer at depth %g m above the failure layer (%g m) has no "
                        "density: give the profile's densities (densityProfile) or --density RHO for the layers "
                        "without one", p->path, l[missing].line, l[missing].depth_top_m, depth);
    /* a gap in the layers: the fill covers it, or it is refused */
    const double gap = depth - covered;
    if (gap > 1e-6 && isnan(fill))
        return cli_fail(err, len, "%s: the %s layers cover %g m of the %g m above the failure layer: %g m of slab have no "
                        "density (give --density RHO for them)", p->path, dens ? "densityProfile" : "stratProfile",
                        covered, depth, gap);
    if (gap > 1e-6) {
        mass += fill * gap;
        covered = depth;
    }
    *rho = mass / covered;
    return 0;
}

int caaml_test_option(const char *text, int *test, char *err, size_t len)
{
    long n;
    if (cli_long(text, 1, 1000, &n)) return cli_fail(err, len, "--test %s: allowed 1 .. 1000 (the PST's number in the profile)", text);
    *test = (int)n;
    return 0;
}
