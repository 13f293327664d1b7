/* error.c -- see error.h. */
#include "core/error.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

void dem_fatal_at(const char *file, int line, int status, const char *fmt, ...)
{
    va_list ap;
    fprintf(stderr, "pst: error: ");
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fprintf(stderr, " [%s:%d]\n", file, line);
    exit(status);
}

static void *checked(void *p, size_t n)
{
    if (!p && n) dem_fatal("out of memory allocating %zu bytes", n);
    return p;
}

void *dem_malloc(size_t n) { return checked(malloc(n ? n : 1), n); }
void *dem_calloc(size_t count, size_t size) { return checked(calloc(count ? count : 1, size ? size : 1), count * size); }
void *dem_realloc(void *p, size_t n) { return checked(realloc(p, n ? n : 1), n); }
