/* text.c -- see text.h. */
#include "core/text.h"

#include "core/error.h"

#include <ctype.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void format_exact(char *buf, size_t n, double x)
{
    for (int prec = 15; prec < 17; prec++) {
        snprintf(buf, n, "%.*g", prec, x);
        if (strtod(buf, NULL) == x) return;
    }
    snprintf(buf, n, "%.17g", x);
}

char *text_trim(char *s)
{
    s += strspn(s, " \t");
    size_t n = strlen(s);
    while (n > 0 && isspace((unsigned char)s[n - 1])) s[--n] = '\0';
    return s;
}

char *text_read_file(const char *path)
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

int text_vappend_error(char *err, size_t len, int at, const char *fmt, va_list ap)
{
    if (at >= 0 && (size_t)at < len) vsnprintf(err + at, len - (size_t)at, fmt, ap);
    return 1;
}

int text_error(char *err, size_t len, const char *fmt, ...)
{
    if (!err || len == 0) return 1;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err, len, fmt, ap);
    va_end(ap);
    return 1;
}
