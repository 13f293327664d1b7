/* sweep_text.c -- owns the sweep's message buffer (Msg: one-line errors built
 * piece by piece) and its path and text helpers (sweep_internal.h). */
#include "sweep/sweep_internal.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- messages ------------------------------------------------------------- */

Msg sw_msg_begin(char *buf, size_t cap)
{
    if (buf && cap) buf[0] = '\0';
    return (Msg){ buf, buf ? cap : 0, 0 };
}

__attribute__((format(printf, 2, 3)))
void sw_msg_add(Msg *m, const char *fmt, ...)
{
    if (m->len + 1 >= m->cap) return;
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(m->buf + m->len, m->cap - m->len, fmt, ap);
    va_end(ap);
    if (n < 0) return;
    m->len += (size_t)n;
    if (m->len > m->cap - 1) m->len = m->cap - 1;
}

void sw_msg_clear(Msg *m)
{
    m->len = 0;
    if (m->cap) m->buf[0] = '\0';
}

/* dir/name into out; an empty string (and 1) if it does not fit. */
int sw_path_join(char *out, size_t n, const char *dir, const char *name)
{
    size_t a = strlen(dir), b = strlen(name);
    if (a + b + 2 > n) {
        if (n) out[0] = '\0';
        return 1;
    }
    memcpy(out, dir, a);
    out[a] = '/';
    memcpy(out + a + 1, name, b + 1);
    return 0;
}

/* Copies src into dst[n] (truncating). */
void sw_copy_text(char *dst, size_t n, const char *src)
{
    size_t k = strlen(src);
    if (k >= n) k = n - 1;
    memcpy(dst, src, k);
    dst[k] = '\0';
}
