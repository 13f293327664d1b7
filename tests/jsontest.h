/* jsontest.h -- reading numbers out of a JSON text in the tests, through
 * the same jansson reader as pst (src/io/jsonio.h). */
#ifndef SNOWDEM_JSONTEST_H
#define SNOWDEM_JSONTEST_H

#include <math.h>
#include <stdio.h>

#include "io/jsonio.h"

/* The number at a dotted path of a JSON text (element k of an array there when
 * k >= 0); NAN for null, a missing member or text that is not JSON. */
static inline double json_number_at(const char *text, const char *path, int k)
{
    char err[256];
    json_t *doc = ji_loads(text, "output", err, sizeof err), *v = doc ? ji_path(doc, path) : NULL;
    if (v && k >= 0) v = json_array_get(v, (size_t)k);
    const double x = json_is_number(v) ? json_number_value(v) : NAN;
    json_decref(doc);
    return x;
}
#define json_get_number(text, path) json_number_at(text, path, -1)

/* 1 if the member at path is the JSON literal true, 0 otherwise. */
static inline int json_true_at(const char *text, const char *path)
{
    char err[256];
    json_t *doc = ji_loads(text, "output", err, sizeof err), *v = doc ? ji_path(doc, path) : NULL;
    const int t = json_is_true(v);
    json_decref(doc);
    return t;
}

/* The string at path copied to out (n bytes); 0 when it is a string, 1 otherwise. */
static inline int json_string_at(const char *text, const char *path, char *out, size_t n)
{
    char err[256];
    json_t *doc = ji_loads(text, "output", err, sizeof err), *v = doc ? ji_path(doc, path) : NULL;
    const int ok = json_is_string(v);
    if (ok) snprintf(out, n, "%s", json_string_value(v));
    json_decref(doc);
    return !ok;
}

/* 1 if the member at path exists and is null. */
static inline int json_null_at(const char *text, const char *path)
{
    char err[256];
    json_t *doc = ji_loads(text, "output", err, sizeof err), *v = doc ? ji_path(doc, path) : NULL;
    const int z = json_is_null(v);
    json_decref(doc);
    return z;
}

#endif
