/* inifile.h -- the line layer under inih, shared by the scene reader
 * (params.c) and the sweep-file reader (src/sweep/sweep_file.c).
 *
 * Both feed inih line by line through ini_parse_stream, for three reasons:
 * inih (as built by Debian) passes no line numbers to handlers, so the reader
 * counts them (inih asks once per line, so both counts agree); a line longer
 * than inih's buffer would be split by inih into bogus extra lines, so it is
 * refused; and an indented "key = value" would be taken by inih for a
 * continuation of the previous value, so indentation is dropped.  A UTF-8
 * byte-order mark on line 1 is dropped too; CRLF line ends are left to inih,
 * which strips trailing white space.
 */
#ifndef SNOWDEM_INIFILE_H
#define SNOWDEM_INIFILE_H

#include <stddef.h>
#include <stdio.h>

typedef struct {
    FILE *f;
    int line;       /* number of the last line read (1-based) */
    int read_errno; /* errno of a read error, else 0 */
} IniLines;

enum { INI_END = 0, INI_LINE = 1, INI_TOO_LONG = -1 };

/* Reads the next line into str[num]: INI_LINE, INI_END at end of file or on a
 * read error (read_errno set), INI_TOO_LONG when it does not fit (the line is
 * counted either way). */
int ini_next_line(IniLines *in, char *str, int num);

/* "PATH:LINE: syntax error: ..." quoting line `line` of f (it is re-read from
 * the start), for a line inih could not parse. */
void ini_syntax_error(FILE *f, const char *path, int line, char *out, size_t n);

#endif
