/* text.h -- two small text helpers shared by the scene reader (params.c),
 * the sweep (src/sweep/) and the advisor (src/advise/). */
#ifndef SNOWDEM_TEXT_H
#define SNOWDEM_TEXT_H

#include <stddef.h>

/* Shortest %g text that reads back to the same double (%.17g always does, but
 * prints 0.2 as 0.20000000000000001): keeps --set values and JSON exact. */
void format_exact(char *buf, size_t n, double x);

/* Strips leading blanks (' ', '\t') and trailing white space (isspace) in
 * place; returns the first kept character. */
char *text_trim(char *s);

/* Whole file as a malloc'd NUL-terminated string, or NULL (errno set). */
char *text_read_file(const char *path);

#endif
