/* jsonio.c -- see jsonio.h. */
#include "io/jsonio.h"

#include <ctype.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "core/text.h"
#include "io/atomic.h"

/* jansson returns NULL only when out of memory (or for a NaN real, which
 * jo_number never passes): fail loudly rather than drop a key. */
static json_t *checked(json_t *v)
{
    if (!v) dem_fatal("out of memory building a JSON document");
    return v;
}

json_t *jo_object(void) { return checked(json_object()); }
json_t *jo_array(void) { return checked(json_array()); }

void jo_set(json_t *obj, const char *key, json_t *value)
{
    if (json_object_set_new(obj, key, checked(value)) != 0) dem_fatal("cannot set JSON member '%s'", key);
}

json_t *jo_number(double v) { return checked(isfinite(v) ? json_real(v) : json_null()); }
void jo_num(json_t *obj, const char *key, double v) { jo_set(obj, key, jo_number(v)); }

json_t *jo_number_inf(double v) { return isinf(v) ? checked(json_string(v > 0 ? "inf" : "-inf")) : jo_number(v); }
void jo_num_inf(json_t *obj, const char *key, double v) { jo_set(obj, key, jo_number_inf(v)); }

void jo_int(json_t *obj, const char *key, long long v) { jo_set(obj, key, json_integer(v)); }
void jo_bool(json_t *obj, const char *key, int v) { jo_set(obj, key, json_boolean(v)); }
void jo_str(json_t *obj, const char *key, const char *s) { jo_set(obj, key, json_string(s ? s : "")); }

void jo_append(json_t *array, json_t *value)
{
    if (json_array_append_new(array, checked(value)) != 0) dem_fatal("cannot append to a JSON array");
}

/* Length of the number token at p (jansson's own output: -?digits[.digits][e[+-]digits]). */
static size_t number_length(const char *p)
{
    size_t n = 0;
    if (p[n] == '-') n++;
    while (isdigit((unsigned char)p[n]) || p[n] == '.' || p[n] == 'e' || p[n] == 'E' ||
           ((p[n] == '+' || p[n] == '-') && (p[n - 1] == 'e' || p[n - 1] == 'E')))
        n++;
    return n;
}

/* Rewrites every number outside strings shortest-exact (format_exact):
 * jansson's %.17g reads back exactly, so the value is unchanged. */
static char *shorten_numbers(const char *in)
{
    const size_t len = strlen(in);
    char *out = dem_malloc(2 * len + 2), *o = out;
    for (const char *p = in; *p;) {
        if (*p == '"') { /* copy the string with its escapes */
            *o++ = *p++;
            while (*p && *p != '"') {
                if (*p == '\\' && p[1]) *o++ = *p++;
                *o++ = *p++;
            }
            if (*p) *o++ = *p++;
        } else if (*p == '-' || isdigit((unsigned char)*p)) {
            const size_t n = number_length(p);
            char tok[64];
            const int real = memchr(p, '.', n) || memchr(p, 'e', n) || memchr(p, 'E', n);
            if (real && n < sizeof tok) {
                memcpy(tok, p, n);
                tok[n] = '\0';
                format_exact(o, 40, strtod(tok, NULL));
                o += strlen(o);
            } else {
                memcpy(o, p, n); /* an integer: as it is */
                o += n;
            }
            p += n;
        } else {
            *o++ = *p++;
        }
    }
    *o = '\0';
    return out;
}

char *jo_dumps(const json_t *doc)
{
    char *raw = json_dumps(doc, JSON_INDENT(2) | JSON_REAL_PRECISION(17));
    if (!raw) dem_fatal("out of memory writing a JSON document");
    char *text = shorten_numbers(raw);
    free(raw);
    const size_t n = strlen(text);
    text[n] = '\n';
    text[n + 1] = '\0';
    return text;
}

int jo_print(FILE *f, const json_t *doc)
{
    char *text = jo_dumps(doc);
    const int bad = fputs(text, f) < 0;
    free(text);
    return bad;
}

int jo_write(const json_t *doc, const char *dir, const char *name)
{
    AtomicFile af;
    FILE *f = atomic_open(&af, dir, name);
    if (jo_print(f, doc)) {
        atomic_abort(&af);
        return -1;
    }
    return atomic_commit(&af);
}

/* ---- reading ---------------------------------------------------------------- */

static json_t *load_failed(const json_error_t *e, const char *name, char *err, size_t len)
{
    if (e->line > 0) snprintf(err, len, "%s: line %d, column %d: %s", name, e->line, e->column, e->text);
    else snprintf(err, len, "%s: %s", name, e->text);
    return NULL;
}

json_t *ji_load(const char *path, char *err, size_t len)
{
    json_error_t e;
    json_t *doc = json_load_file(path, JSON_REJECT_DUPLICATES, &e);
    return doc ? doc : load_failed(&e, path, err, len);
}

json_t *ji_loads(const char *text, const char *name, char *err, size_t len)
{
    json_error_t e;
    json_t *doc = json_loads(text, JSON_REJECT_DUPLICATES, &e);
    return doc ? doc : load_failed(&e, name, err, len);
}

json_t *ji_path(const json_t *doc, const char *path)
{
    const json_t *v = doc;
    char key[256];
    for (const char *seg = path; v;) {
        const char *dot = strchr(seg, '.');
        const size_t n = dot ? (size_t)(dot - seg) : strlen(seg);
        if (!json_is_object(v) || n >= sizeof key) return NULL;
        memcpy(key, seg, n);
        key[n] = '\0';
        v = json_object_get(v, key);
        if (!dot) break;
        seg = dot + 1;
    }
    return (json_t *)v;
}

static const char *type_name(const json_t *v)
{
    switch (json_typeof(v)) {
    case JSON_OBJECT: return "an object";
    case JSON_ARRAY: return "an array";
    case JSON_STRING: return "a string";
    case JSON_INTEGER:
    case JSON_REAL: return "a number";
    case JSON_TRUE:
    case JSON_FALSE: return "a boolean";
    default: return "null";
    }
}

int ji_number(const json_t *doc, const char *path, int inf_ok, double *x, const char *name, char *err, size_t len)
{
    const json_t *v = ji_path(doc, path);
    *x = NAN;
    if (!v || json_is_null(v)) return 0;
    if (json_is_number(v)) {
        *x = json_number_value(v);
        return 0;
    }
    const char *s = json_is_string(v) ? json_string_value(v) : NULL;
    if (inf_ok && s && (!strcmp(s, "inf") || !strcmp(s, "-inf"))) {
        *x = s[0] == '-' ? -INFINITY : INFINITY;
        return 0;
    }
    snprintf(err, len, "%s: %s: expected a number%s, found %s%s%.40s%s", name, path, inf_ok ? ", \"inf\" or null" : " or null",
             type_name(v), s ? " \"" : "", s ? s : "", s ? "\"" : "");
    return 1;
}

int ji_string(const json_t *doc, const char *path, char *out, size_t n, const char *name, char *err, size_t len)
{
    const json_t *v = ji_path(doc, path);
    out[0] = '\0';
    if (!v || json_is_null(v)) return 0;
    if (!json_is_string(v)) {
        snprintf(err, len, "%s: %s: expected a string, found %s", name, path, type_name(v));
        return 1;
    }
    const char *s = json_string_value(v);
    if (strlen(s) >= n) {
        snprintf(err, len, "%s: %s: string longer than %zu characters", name, path, n - 1);
        return 1;
    }
    memcpy(out, s, strlen(s) + 1);
    return 0;
}
