/* text.h -- small text helpers shared by the scene reader (params.c), the
 * marker reader (analysis/), the sweep (src/sweep/) and the advisor
 * (src/advise/). */
#ifndef SNOWDEM_TEXT_H
#define SNOWDEM_TEXT_H

#include <stdarg.h>
#include <stddef.h>

/* Shortest %g text that reads back to the same double (%.17g always does, but
 * prints 0.2 as 0.20000000000000001): keeps --set values and JSON exact. */
void format_exact(char *buf, size_t n, double x);

/* Strips leading blanks (' ', '\t') and trailing white space (isspace) in
 * place; returns the first kept character. */
char *text_trim(char *s);

/* Whole file as a malloc'd NUL-terminated string, or NULL (errno set). */
char *text_read_file(const char *path);

/* For error messages with a location prefix: err[len] already holds `at`
 * characters (snprintf's return); appends fmt with ap after them when they fit
 * (a truncated prefix stays as it is).  Returns 1, for `return ...`. */
int text_vappend_error(char *err, size_t len, int at, const char *fmt, va_list ap);
/* The message fmt into err[len] (nothing when err is NULL or len 0); returns 1. */
__attribute__((format(printf, 3, 4))) int text_error(char *err, size_t len, const char *fmt, ...);

#endif
