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
 *
 * The layer also refuses what inih would take silently: a NUL byte in a line
 * (inih's C strings would end there; a binary file is not a scene), a
 * section header given twice, and (for a reader that asks, the scene
 * reader) a key given twice in one section: inih passes each to the handler,
 * and the later value would win unnoticed.  Keys are found as inih finds
 * them: the text before the first '=' or ':' of a line that is neither a
 * comment (';', '#') nor a section header, trailing blanks removed.
 */
#ifndef SNOWDEM_INIFILE_H
#define SNOWDEM_INIFILE_H

#include <stddef.h>
#include <stdio.h>

typedef struct {
    char *name;     /* "section" or "section]key" (']' cannot be in a section name) */
    int line;
} IniSeen;

typedef struct {
    FILE *f;
    int line;       /* number of the last line read (1-based) */
    int read_errno; /* errno of a read error, else 0 */
    int unique_keys; /* set by the reader: a key given twice in a section is INI_DUPLICATE */
    /* what was seen, for INI_DUPLICATE */
    char section[256];
    IniSeen *seen;
    int n_seen, cap_seen;
    int dup_line;   /* INI_DUPLICATE: the line that first gave it */
    char dup[300];  /* INI_DUPLICATE: "[section]" or "section.key" */
} IniLines;

enum { INI_END = 0, INI_LINE = 1, INI_TOO_LONG = -1, INI_NUL = -2, INI_DUPLICATE = -3 };

/* Reads the next line into str[num]: INI_LINE, INI_END at end of file or on a
 * read error (read_errno set), INI_TOO_LONG when it does not fit, INI_NUL
 * when it holds a NUL byte, INI_DUPLICATE when it gives a section (or, with
 * unique_keys, a key) again (dup, dup_line); the line is counted either way. */
int ini_next_line(IniLines *in, char *str, int num);
/* Releases what ini_next_line kept. */
void ini_lines_free(IniLines *in);

/* "PATH:LINE: syntax error: ..." quoting line `line` of f (it is re-read from
 * the start), for a line inih could not parse. */
void ini_syntax_error(FILE *f, const char *path, int line, char *out, size_t n);

#endif
