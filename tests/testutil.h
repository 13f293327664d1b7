/* testutil.h -- shared helpers for the cmocka unit tests.
 *
 * Owns: the headers cmocka needs, included in the order it requires them
 * (cmocka.h uses va_list, size_t, jmp_buf and uintptr_t without including
 * their headers), and small file helpers for tests that read input files.
 */
#ifndef SNOWDEM_TESTUTIL_H
#define SNOWDEM_TESTUTIL_H

#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Writes text to dir/name (replacing any old file) and returns the path,
 * malloc'd; the test frees it.  Any failure fails the current test. */
static inline char *tu_write_temp(const char *dir, const char *name, const char *text)
{
    size_t n = strlen(dir) + strlen(name) + 2;
    char *path = malloc(n);
    assert_non_null(path);
    snprintf(path, n, "%s/%s", dir, name);
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    assert_true(fputs(text, f) >= 0);
    assert_int_equal(fclose(f), 0);
    return path;
}

/* Fails the test, showing both strings, unless needle occurs in text. */
#define tu_assert_contains(text, needle) tu_assert_contains_((text), (needle), __FILE__, __LINE__)

static inline void tu_assert_contains_(const char *text, const char *needle, const char *file,
                                       int line)
{
    if (text && needle && strstr(text, needle)) return;
    print_error("'%s'\n    does not contain '%s'\n", text ? text : "(null)",
                needle ? needle : "(null)");
    _fail(file, line);
}

#endif
