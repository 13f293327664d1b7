/* caaml.c -- see caaml.h.  The file read whole (bounded), parsed by libxml2
 * from memory (no decompression, no network, no entity substitution, its
 * errors collected, not printed), the root checked, then the few elements
 * we need found by local name in the document's namespace and their text
 * read in full (bounded; never cut) and parsed strictly. */
#include "io/caaml.h"

#include <float.h>
#include <libxml/parser.h>
#include <libxml/tree.h>
#include <libxml/xmlerror.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "analysis/outcome.h"
#include "core/cli.h"
#include "core/error.h"
#include "core/text.h"

#define CAAML_NS_PREFIX "http://caaml.org/Schemas/SnowProfileIACS/v6.0."
#define CAAML_MAX_LENGTH_M 50.0
/* Depths and thicknesses that differ by less than this are equal (m): a
 * profile written in cm with two decimals, read back through binary doubles. */
#define CAAML_DEPTH_EPS 1e-6

typedef struct {
    const char *path;
    const xmlChar *ns;      /* the root's namespace href; NULL: no namespace (caaml.h) */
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

/* An element of the CAAML namespace (or of none, for a root in none) with this local name. */
static int is(const Doc *d, const xmlNode *n, const char *name)
{
    if (!n || n->type != XML_ELEMENT_NODE || !xmlStrEqual(n->name, (const xmlChar *)name)) return 0;
    return d->ns ? n->ns && xmlStrEqual(n->ns->href, d->ns) : !n->ns;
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

/* ---- text and numbers ---------------------------------------------------------------- */

/* The text of element n (its text and CDATA children, whitespace of XML
 * trimmed) into buf[cap]; refused when it holds markup (an element, an
 * entity reference) or does not fit: text is never cut. */
static int text_of(const Doc *d, const xmlNode *n, char *buf, size_t cap)
{
    size_t len = 0;
    for (const xmlNode *c = n->children; c; c = c->next) {
        if (c->type == XML_COMMENT_NODE || c->type == XML_PI_NODE) continue;
        if (c->type != XML_TEXT_NODE && c->type != XML_CDATA_SECTION_NODE)
            return fail_at(d, n, "its value holds %s, not only text", c->type == XML_ENTITY_REF_NODE ? "an entity reference" : "markup");
        const size_t add = c->content ? strlen((const char *)c->content) : 0;
        if (add >= cap - len) return fail_at(d, n, "its text is longer than %zu characters: not a value this reader takes", cap - 1);
        memcpy(buf + len, c->content, add);
        len += add;
    }
    buf[len] = '\0';
    size_t a = strspn(buf, " \t\r\n");
    while (len > a && strchr(" \t\r\n", buf[len - 1])) len--;
    buf[len] = '\0';
    if (a) memmove(buf, buf + a, len - a + 1);
    return 0;
}

/* A non-negative decimal number, the whole text: digits with an optional
 * fraction and exponent ("25", "0.45", "4.5e1"); no sign, no hexadecimal, no
 * inf or nan, nothing after it.  Nonzero when s is not one. */
static int not_decimal(const char *s)
{
    const char *p = s;
    size_t int_digits = strspn(p, "0123456789");
    p += int_digits;
    size_t frac_digits = 0;
    if (*p == '.') {
        frac_digits = strspn(p + 1, "0123456789");
        p += 1 + frac_digits;
    }
    if (int_digits + frac_digits == 0) return 1;
    if (*p == 'e' || *p == 'E') {
        p++;
        if (*p == '+' || *p == '-') p++;
        const size_t exp_digits = strspn(p, "0123456789");
        if (!exp_digits) return 1;
        p += exp_digits;
    }
    return *p != '\0';
}

/* text for a message: whole if short, else its start and its length. */
static const char *shown(const char *text, char *out, size_t n)
{
    const size_t len = strlen(text);
    if (len <= 40) snprintf(out, n, "'%s'", text);
    else snprintf(out, n, "'%.32s...' (%zu characters)", text, len);
    return out;
}

/* The element's text as a number (>= 0); nonzero with a message. */
static int number_of(const Doc *d, const xmlNode *n, double *x)
{
    char buf[CAAML_MAX_TEXT], q[80];
    if (text_of(d, n, buf, sizeof buf)) return 1;
    if (not_decimal(buf)) return fail_at(d, n, "%s is not a number (a plain decimal >= 0, e.g. 25 or 0.45)", shown(buf, q, sizeof q));
    *x = strtod(buf, NULL);
    if (!isfinite(*x) || (*x != 0.0 && *x < DBL_MIN)) return fail_at(d, n, "%s is not a number of a measurement", shown(buf, q, sizeof q));
    return 0;
}

/* The uom attribute (or "" when absent), whole. */
static int uom_of(const Doc *d, const xmlNode *n, char *buf, size_t len)
{
    xmlChar *u = xmlGetProp(n, (const xmlChar *)"uom");
    const size_t ulen = u ? strlen((const char *)u) : 0;
    if (ulen >= len) {
        xmlFree(u);
        return fail_at(d, n, "its uom is %zu characters long: no unit this reader knows", ulen);
    }
    memcpy(buf, u ? (const char *)u : "", ulen + 1);
    xmlFree(u);
    return 0;
}

/* A length in m from a value with uom cm, m or mm; `zero_ok` admits 0
 * (depths).  Nonzero with a message. */
static int length_of(const Doc *d, const xmlNode *n, int zero_ok, double *m)
{
    char uom[32];
    double x;
    if (number_of(d, n, &x) || uom_of(d, n, uom, sizeof uom)) return 1;
    const double scale = !strcmp(uom, "cm") ? 0.01 : !strcmp(uom, "m") ? 1.0 : !strcmp(uom, "mm") ? 0.001 : NAN;
    if (isnan(scale))
        return fail_at(d, n, "uom '%s' is not a length unit (allowed cm, m, mm)", uom[0] ? uom : "(missing)");
    *m = x * scale;
    if (!(zero_ok ? *m >= 0.0 : *m > 0.0) || *m > CAAML_MAX_LENGTH_M)
        return fail_at(d, n, "%g %s is not a length in %s%g m]", x, uom, zero_ok ? "[0, " : "(0, ", CAAML_MAX_LENGTH_M);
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
    if (number_of(d, n, rho) || uom_of(d, n, uom, sizeof uom)) return 1;
    if (strcmp(uom, "kgm-3")) return fail_at(d, n, "uom '%s' is not kgm-3", uom[0] ? uom : "(missing)");
    if (!(*rho > 0.0 && *rho <= 917.0)) return fail_at(d, n, "%g kg/m^3 is not a snow density in (0, 917]", *rho);
    return 0;
}

/* ---- layers ------------------------------------------------------------------------------ */

/* One Layer: depthTop required; thickness required (in a densityProfile it
 * may be absent: a sample at one depth); density optional (needed). */
static int read_layer(const Doc *d, const xmlNode *n, int sample, CaamlLayer *l)
{
    l->line = (int)xmlGetLineNo(n);
    l->density_kg_m3 = NAN;
    l->thickness_m = 0.0;
    if (need_length(d, n, "depthTop", 1, &l->depth_top_m)) return 1;
    const xmlNode *th = child(d, n, "thickness");
    if (th || !sample) {
        if (need_length(d, n, "thickness", 0, &l->thickness_m)) return 1;
    }
    const xmlNode *rho = child(d, n, "density");
    if (rho) return density_of(d, rho, &l->density_kg_m3);
    return sample ? fail_at(d, n, "has no density (kgm-3)") : 0;
}

static int by_depth(const void *a, const void *b)
{
    const CaamlLayer *x = a, *y = b;
    return (x->depth_top_m > y->depth_top_m) - (x->depth_top_m < y->depth_top_m);
}

/* Layers sorted top down: none overlaps another; in the stratigraphy (not
 * the density samples) none leaves a gap below the one above. */
static int check_layers(const Doc *d, const char *what, CaamlLayer *l, int n, int gaps_ok)
{
    qsort(l, (size_t)n, sizeof *l, by_depth);
    for (int k = 1; k < n; k++) {
        const double above = l[k - 1].depth_top_m + l[k - 1].thickness_m, top = l[k].depth_top_m;
        if (top < above - CAAML_DEPTH_EPS)
            return cli_fail(d->err, d->len, "%s:%d: element Layer: the %s layer %g .. %g m overlaps the layer %g .. %g m "
                            "(line %d)", d->path, l[k].line, what, top, top + l[k].thickness_m, l[k - 1].depth_top_m, above,
                            l[k - 1].line);
        if (!gaps_ok && top > above + CAAML_DEPTH_EPS)
            return cli_fail(d->err, d->len, "%s:%d: element Layer: the %s leaves %g .. %g m out: the layer above (line %d) "
                            "ends at %g m, this one starts at %g m", d->path, l[k].line, what, above, top, l[k - 1].line,
                            above, top);
    }
    return 0;
}

/* The Layer children of a profile element (stratProfile, densityProfile). */
static int read_layers(const Doc *d, const xmlNode *prof, int sample, CaamlLayer **out, int *n_out)
{
    int n = 0;
    for (xmlNode *c = prof ? prof->children : NULL; c; c = c->next) n += is(d, c, "Layer");
    *out = dem_calloc((size_t)(n ? n : 1), sizeof **out);
    *n_out = 0;
    for (xmlNode *c = prof ? prof->children : NULL; c; c = c->next)
        if (is(d, c, "Layer") && read_layer(d, c, sample, &(*out)[(*n_out)++])) return 1;
    return check_layers(d, sample ? "densityProfile" : "stratProfile", *out, *n_out, sample);
}

/* ---- tests ------------------------------------------------------------------------------ */

static int outcome_of(const Doc *d, const xmlNode *n, int *outcome)
{
    char s[CAAML_MAX_TEXT], q[80];
    if (text_of(d, n, s, sizeof s)) return 1;
    *outcome = !strcmp(s, "End") ? OUTCOME_END : !strcmp(s, "SF") ? OUTCOME_SF : !strcmp(s, "Arr") ? OUTCOME_ARR : -1;
    if (*outcome < 0) return fail_at(d, n, "%s is not a PST result (allowed End, SF, Arr)", shown(s, q, sizeof q));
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
    if (uom_of(d, pos, uom, sizeof uom)) return 1;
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
    snprintf(dir_text, sizeof dir_text, "%.60s", dir ? (const char *)dir : "");
    xmlFree(dir);
    if (!top_down) return fail_at(d, meas, "dir = '%s': only top-down profiles (depths from the surface) are read", dir_text);
    return read_layers(d, child(d, meas, "stratProfile"), 0, &p->layer, &p->n_layer) ||
           read_layers(d, child(d, meas, "densityProfile"), 1, &p->density, &p->n_density) || read_tests(d, meas, p);
}

/* ---- the document ------------------------------------------------------------------------- */

/* A CAAML v6 IACS namespace: the prefix, then the patch version's digits, and nothing else. */
static int caaml_namespace(const char *href)
{
    const size_t n = strlen(CAAML_NS_PREFIX);
    if (strncmp(href, CAAML_NS_PREFIX, n)) return 0;
    const size_t digits = strspn(href + n, "0123456789");
    return digits > 0 && digits <= 3 && href[n + digits] == '\0';
}

/* The namespace the prefix "caaml" is bound to on n, or NULL. */
static const xmlChar *caaml_prefix_on(const xmlNode *n)
{
    for (const xmlNs *ns = n->nsDef; ns; ns = ns->next)
        if (ns->prefix && xmlStrEqual(ns->prefix, (const xmlChar *)"caaml")) return ns->href;
    return NULL;
}

/* The root: a SnowProfile in a CAAML v6 namespace, or (as some SnowPilot
 * exports write it) in none, with the caaml prefix bound to one. */
static int check_root(Doc *d, const xmlNode *root)
{
    if (!root) return cli_fail(d->err, d->len, "%s: empty XML document (expected a CAAML v6 SnowProfile)", d->path);
    const char *href = root->ns ? (const char *)root->ns->href : "";
    const xmlChar *declared = caaml_prefix_on(root);
    const int in_none = !root->ns && declared && caaml_namespace((const char *)declared);
    if (!xmlStrEqual(root->name, (const xmlChar *)"SnowProfile") || !(caaml_namespace(href) || in_none))
        return cli_fail(d->err, d->len, "%s:%ld: element %s: not a CAAML v6 snow profile (expected SnowProfile in the "
                        "namespace %sN, found namespace '%.200s')", d->path, xmlGetLineNo(root), (const char *)root->name,
                        CAAML_NS_PREFIX, href);
    d->ns = root->ns ? root->ns->href : NULL;
    return 0;
}

/* libxml2's errors while parsing: the first is kept, none is printed. */
typedef struct {
    int line;
    char msg[512];
} FirstError;

static void keep_first(void *ctx, xmlErrorPtr e)
{
    FirstError *f = ctx;
    if (f->msg[0] || !e || e->level < XML_ERR_ERROR) return;
    f->line = e->line;
    snprintf(f->msg, sizeof f->msg, "%s", e->message ? e->message : "cannot be parsed");
    text_trim(f->msg);
}

__attribute__((format(printf, 2, 3))) static void quiet(void *ctx, const char *fmt, ...)
{
    (void)ctx;
    (void)fmt;
}

/* The file, whole, if it is a plain (not compressed) file of at most
 * CAAML_MAX_BYTES: libxml2 would decompress a gzip file without a bound. */
static char *read_bounded(const char *path, size_t *n, char *err, size_t len)
{
    FILE *f = fopen(path, "rb");
    struct stat sb;
    if (!f || fstat(fileno(f), &sb) != 0 || !S_ISREG(sb.st_mode)) {
        if (f) fclose(f);
        cli_fail(err, len, "%s: cannot open the snow profile%s", path, f ? " (not a regular file)" : "");
        return NULL;
    }
    if (sb.st_size > CAAML_MAX_BYTES) {
        fclose(f);
        cli_fail(err, len, "%s: %lld bytes: larger than any snow profile (%d at most)", path, (long long)sb.st_size,
                 CAAML_MAX_BYTES);
        return NULL;
    }
    char *buf = dem_malloc((size_t)sb.st_size + 1);
    *n = fread(buf, 1, (size_t)sb.st_size, f);
    fclose(f);
    buf[*n] = '\0';
    static const struct {
        const char *magic, *name;
        size_t n;
    } packed[] = { { "\x1f\x8b", "gzip", 2 }, { "\xfd" "7zXZ", "xz", 5 }, { "BZh", "bzip2", 3 }, { "\x28\xb5\x2f\xfd", "zstd", 4 },
                   { "PK\x03\x04", "zip", 4 } };
    for (size_t k = 0; k < sizeof packed / sizeof packed[0]; k++)
        if (*n >= packed[k].n && !memcmp(buf, packed[k].magic, packed[k].n)) {
            cli_fail(err, len, "%s: a %s-compressed file: decompress it first (compressed profiles are not read)", path,
                     packed[k].name);
            free(buf);
            return NULL;
        }
    return buf;
}

/* The document, or NULL with libxml2's first error (line and message). */
static xmlDoc *parse_buffer(const char *path, const char *buf, size_t n, char *err, size_t len)
{
    if (n > (size_t)INT32_MAX) {
        cli_fail(err, len, "%s: too large", path);
        return NULL;
    }
    xmlParserCtxt *ctxt = xmlNewParserCtxt();
    if (!ctxt) dem_fatal("libxml2: out of memory");
    FirstError first = { 0, "" };
    xmlSetStructuredErrorFunc(&first, keep_first);
    xmlSetGenericErrorFunc(NULL, quiet);
    /* no network, no DTD loading, no entity substitution (no XXE, no
     * expansion), libxml2's own limits on depth and text kept (no HUGE) */
    xmlDoc *doc = xmlCtxtReadMemory(ctxt, buf, (int)n, path, NULL, XML_PARSE_NONET | XML_PARSE_NOERROR | XML_PARSE_NOWARNING);
    xmlSetStructuredErrorFunc(NULL, NULL);
    xmlSetGenericErrorFunc(NULL, NULL);
    if (!doc) {
        const xmlError *e = xmlCtxtGetLastError(ctxt);
        if (!first.msg[0]) {
            snprintf(first.msg, sizeof first.msg, "%s", e && e->message ? e->message : "cannot be parsed");
            text_trim(first.msg);
            first.line = e ? e->line : 0;
        }
        if (first.line > 0) cli_fail(err, len, "%s:%d: not XML: %s", path, first.line, first.msg);
        else cli_fail(err, len, "%s: not XML: %s", path, first.msg);
    } else if (doc->intSubset || doc->extSubset) {
        cli_fail(err, len, "%s: has a DOCTYPE: a CAAML v6 profile has none (document type declarations and their entities "
                 "are not read)", path);
        xmlFreeDoc(doc);
        doc = NULL;
    }
    xmlFreeParserCtxt(ctxt);
    return doc;
}

int caaml_read(const char *path, CaamlProfile *p, char *err, size_t len)
{
    memset(p, 0, sizeof *p);
    p->slope_deg = NAN;
    snprintf(p->path, sizeof p->path, "%s", path);
    size_t n;
    char *buf = read_bounded(path, &n, err, len);
    if (!buf) return 1;
    xmlDoc *doc = parse_buffer(p->path, buf, n, err, len);
    free(buf);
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

/* ---- the slab's density ------------------------------------------------------------------- */

/* Integral of the density profile over [a, b] (kg/m^2): constant within a
 * sample, linear from one sample's bottom to the next one's top, the first
 * sample's above it and the last one's below it.  The lengths measured,
 * interpolated and extrapolated are added to d. */
static double integral(const CaamlLayer *s, int n, double a, double b, CaamlDensity *d)
{
    double mass = 0.0;
    for (int k = -1; k < n; k++) {
        /* piece k: sample k (k >= 0), then the stretch after it to sample k + 1 */
        if (k >= 0) {
            const double lo = fmax(a, s[k].depth_top_m), hi = fmin(b, s[k].depth_top_m + s[k].thickness_m);
            if (hi > lo) {
                mass += s[k].density_kg_m3 * (hi - lo);
                d->measured_m += hi - lo;
            }
        }
        const double from = k >= 0 ? s[k].depth_top_m + s[k].thickness_m : -INFINITY;
        const double to = k + 1 < n ? s[k + 1].depth_top_m : INFINITY;
        const double lo = fmax(a, from), hi = fmin(b, to);
        if (!(hi > lo)) continue;
        if (k < 0 || k + 1 >= n) { /* above the first, below the last */
            mass += s[k < 0 ? 0 : k].density_kg_m3 * (hi - lo);
            d->extrapolated_m += hi - lo;
            continue;
        }
        const double r0 = s[k].density_kg_m3, r1 = s[k + 1].density_kg_m3, w = to - from;
        const double mid = 0.5 * (lo + hi);
        mass += (r0 + (r1 - r0) * (mid - from) / w) * (hi - lo); /* linear: exact at the midpoint */
        d->interpolated_m += hi - lo;
    }
    return mass;
}

int caaml_slab_density_info(const CaamlProfile *p, double depth, double fill, CaamlDensity *d, char *err, size_t len)
{
    memset(d, 0, sizeof *d);
    d->rho = NAN;
    if (!(depth > 0.0)) return cli_fail(err, len, "%s: a failure layer at depth %g m has no slab above it", p->path, depth);
    /* the samples: the densityProfile's, else the stratigraphy's layers that have a density */
    CaamlLayer *s = dem_calloc((size_t)(p->n_density + p->n_layer + 1), sizeof *s);
    int n = 0;
    if (p->n_density > 0) {
        for (int k = 0; k < p->n_density; k++) s[n++] = p->density[k];
        d->source = "densityProfile";
    } else {
        for (int k = 0; k < p->n_layer; k++)
            if (!isnan(p->layer[k].density_kg_m3)) s[n++] = p->layer[k];
        d->source = "stratProfile";
    }
    d->n_samples = n;
    if (n == 0 && isnan(fill)) {
        free(s);
        return cli_fail(err, len, "%s: the profile gives no density (no densityProfile, no layer with a density): give "
                        "--density RHO for the slab", p->path);
    }
    if (n == 0) {
        d->rho = fill;
        d->source = "--density";
        d->extrapolated_m = depth;
        free(s);
        return 0;
    }
    d->rho = integral(s, n, 0.0, depth, d) / depth;
    free(s);
    return 0;
}

int caaml_slab_density(const CaamlProfile *p, double depth, double fill, double *rho, char *err, size_t len)
{
    CaamlDensity d;
    const int bad = caaml_slab_density_info(p, depth, fill, &d, err, len);
    *rho = d.rho;
    return bad;
}

int caaml_test_option(const char *text, int *test, char *err, size_t len)
{
    long n;
    if (cli_long(text, 1, 1000, &n)) return cli_fail(err, len, "--test %s: allowed 1 .. 1000 (the PST's number in the profile)", text);
    *test = (int)n;
    return 0;
}
