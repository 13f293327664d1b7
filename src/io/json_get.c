/* json_get.c -- see json_get.h.  A scanner, not a parser: it walks past
 * values it does not need and trusts the writer (record.c) for the rest. */
#include "json_get.h"

#include "error.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *skip_ws(const char *p)
{
    while (*p && isspace((unsigned char)*p)) p++;
    return p;
}

/* p at '"': just past the closing quote, or NULL. */
static const char *skip_string(const char *p)
{
    for (p++; *p; p++) {
        if (*p == '\\' && p[1]) p++;
        else if (*p == '"') return p + 1;
    }
    return NULL;
}

/* An object or array at p: just past its closing bracket, or NULL. */
static const char *skip_nested(const char *p)
{
    int depth = 0;
    while (*p) {
        if (*p == '"') {
            p = skip_string(p);
            if (!p) return NULL;
            continue;
        }
        if (*p == '{' || *p == '[') depth++;
        else if ((*p == '}' || *p == ']') && --depth == 0) return p + 1;
        p++;
    }
    return NULL;
}

/* Past one value at p, or NULL if malformed. */
static const char *skip_value(const char *p)
{
    p = skip_ws(p);
    if (*p == '"') return skip_string(p);
    if (*p == '{' || *p == '[') return skip_nested(p);
    const char *q = p;
    while (*q && *q != ',' && *q != '}' && *q != ']' && !isspace((unsigned char)*q)) q++;
    return q == p ? NULL : q;
}

/* obj at '{': the value of member name[n] at this level, or NULL. */
static const char *member(const char *obj, const char *name, size_t n)
{
    const char *p = skip_ws(obj);
    if (*p != '{') return NULL;
    for (p = skip_ws(p + 1); *p == '"';) {
        const char *key = p + 1, *end = skip_string(p);
        if (!end) return NULL;
        size_t len = (size_t)(end - 1 - key);
        p = skip_ws(end);
        if (*p != ':') return NULL;
        p = skip_ws(p + 1);
        if (len == n && !strncmp(key, name, n)) return p;
        p = skip_value(p);
        if (!p) return NULL;
        p = skip_ws(p);
        if (*p != ',') return NULL;
        p = skip_ws(p + 1);
    }
    return NULL;
}

/* The value at a dotted path below the document's top object, or NULL. */
static const char *lookup(const char *text, const char *path)
{
    const char *v = text;
    for (const char *seg = path; v;) {
        const char *dot = strchr(seg, '.');
        size_t len = dot ? (size_t)(dot - seg) : strlen(seg);
        v = member(v, seg, len);
        if (!dot) break;
        seg = dot + 1;
    }
    return v;
}

double json_get_number(const char *text, const char *path)
{
    const char *v = text ? lookup(text, path) : NULL;
    if (!v || *v == '"' || *v == 'n') return NAN;
    char *end;
    double x = strtod(v, &end);
    return end == v ? NAN : x;
}

int json_get_string(const char *text, const char *path, char *out, size_t n)
{
    if (n) out[0] = '\0';
    const char *v = text ? lookup(text, path) : NULL;
    const char *end = v && *v == '"' ? skip_string(v) : NULL;
    if (!end) return 1;
    size_t len = (size_t)(end - 1 - (v + 1));
    if (len >= n) len = n ? n - 1 : 0;
    if (n) {
        memcpy(out, v + 1, len);
        out[len] = '\0';
    }
    return 0;
}

char *json_read_file(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    size_t cap = 1 << 16, n = 0;
    char *text = dem_malloc(cap);
    for (;;) {
        n += fread(text + n, 1, cap - n - 1, f);
        if (n < cap - 1) break;
        cap *= 2;
        text = dem_realloc(text, cap);
    }
    text[n] = '\0';
    fclose(f);
    return text;
}
