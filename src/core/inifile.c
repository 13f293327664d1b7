/* inifile.c -- see inifile.h. */
#include "core/inifile.h"

#include <ctype.h>
#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>

/* fgets stopped without a newline: either end of file or a line that does not
 * fit the buffer. */
static int line_complete(const char *s, FILE *f)
{
    size_t n = strlen(s);
    if (n > 0 && s[n - 1] == '\n') return 1;
    int c = getc(f);
    if (c == EOF) return 1;
    ungetc(c, f);
    return 0;
}

static void drop_bom(char *s)
{
    static const char bom[] = "\xEF\xBB\xBF";
    size_t n = strlen(s);
    if (n >= 3 && memcmp(s, bom, 3) == 0) memmove(s, s + 3, n - 2);
}

static void drop_indent(char *s)
{
    size_t k = strspn(s, " \t");
    if (k) memmove(s, s + k, strlen(s + k) + 1);
}

int ini_next_line(IniLines *in, char *str, int num)
{
    if (!fgets(str, num, in->f)) {
        if (ferror(in->f)) in->read_errno = errno;
        return INI_END;
    }
    in->line++;
    if (!line_complete(str, in->f)) return INI_TOO_LONG;
    if (in->line == 1) drop_bom(str);
    drop_indent(str);
    return INI_LINE;
}

void ini_syntax_error(FILE *f, const char *path, int line, char *out, size_t n)
{
    char *text = NULL;
    size_t cap = 0;
    ssize_t got = -1;
    rewind(f);
    for (int i = 0; i < line; i++)
        if ((got = getline(&text, &cap, f)) < 0) break;
    const char *shown = "";
    if (got >= 0) {
        size_t len = strlen(text);
        while (len > 0 && isspace((unsigned char)text[len - 1])) text[--len] = '\0';
        shown = text + strspn(text, " \t");
    }
    if (shown[0] == '[') snprintf(out, n, "%s:%d: syntax error: '%s' has no closing ']'", path, line, shown);
    else snprintf(out, n, "%s:%d: syntax error: '%s' is neither a [section] header nor key = value", path, line, shown);
    free(text);
}
