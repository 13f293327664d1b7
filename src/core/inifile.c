/* inifile.c -- see inifile.h. */
#include "core/inifile.h"

#include <ctype.h>
#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>

#include "error.h"

/* One line into str[num] (with its newline, if it fits), byte by byte: the
 * length is known, so a NUL byte is seen.  INI_END at end of file. */
static int read_raw(IniLines *in, char *str, int num, size_t *len, int *nul)
{
    size_t n = 0;
    int c = EOF;
    *nul = 0;
    while (n + 1 < (size_t)num && (c = getc(in->f)) != EOF) {
        *nul |= c == '\0';
        str[n++] = (char)c;
        if (c == '\n') break;
    }
    str[n] = '\0';
    *len = n;
    if (n == 0 && c == EOF) {
        if (ferror(in->f)) in->read_errno = errno;
        return INI_END;
    }
    if (n > 0 && str[n - 1] == '\n') return INI_LINE;
    /* stopped without a newline: end of file, or a line that does not fit */
    if (c == EOF) return INI_LINE;
    const int next = getc(in->f);
    if (next == EOF) return INI_LINE;
    ungetc(next, in->f);
    return INI_TOO_LONG;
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

/* name seen before: its line; else recorded at this line, 0. */
static int seen_before(IniLines *in, const char *name)
{
    for (int k = 0; k < in->n_seen; k++)
        if (!strcmp(in->seen[k].name, name)) return in->seen[k].line;
    if (in->n_seen == in->cap_seen) {
        in->cap_seen = in->cap_seen ? 2 * in->cap_seen : 32;
        in->seen = dem_realloc(in->seen, (size_t)in->cap_seen * sizeof *in->seen);
    }
    const size_t n = strlen(name) + 1;
    in->seen[in->n_seen].name = dem_malloc(n);
    memcpy(in->seen[in->n_seen].name, name, n);
    in->seen[in->n_seen++].line = in->line;
    return 0;
}

/* A section header or (unique_keys) a key line given before: INI_DUPLICATE. */
static int check_duplicate(IniLines *in, const char *s)
{
    char name[300];
    if (s[0] == ';' || s[0] == '#') return INI_LINE;
    if (s[0] == '[') {
        const char *close = strchr(s, ']');
        if (!close) return INI_LINE; /* inih's syntax error */
        snprintf(in->section, sizeof in->section, "%.*s", (int)(close - s - 1), s + 1);
        snprintf(name, sizeof name, "%s", in->section);
        snprintf(in->dup, sizeof in->dup, "[%s]", in->section);
    } else {
        const size_t k = strcspn(s, "=:");
        if (!in->unique_keys || !s[k]) return INI_LINE;
        size_t n = k;
        while (n > 0 && isspace((unsigned char)s[n - 1])) n--;
        snprintf(name, sizeof name, "%s]%.*s", in->section, (int)n, s);
        snprintf(in->dup, sizeof in->dup, "%s.%.*s", in->section, (int)n, s);
    }
    in->dup_line = seen_before(in, name);
    return in->dup_line ? INI_DUPLICATE : INI_LINE;
}

int ini_next_line(IniLines *in, char *str, int num)
{
    size_t len;
    int nul;
    const int got = read_raw(in, str, num, &len, &nul);
    if (got == INI_END) return INI_END;
    in->line++;
    if (nul) return INI_NUL;
    if (got == INI_TOO_LONG) return INI_TOO_LONG;
    if (in->line == 1) drop_bom(str);
    drop_indent(str);
    return check_duplicate(in, str);
}

void ini_lines_free(IniLines *in)
{
    for (int k = 0; k < in->n_seen; k++) free(in->seen[k].name);
    free(in->seen);
    in->seen = NULL;
    in->n_seen = in->cap_seen = 0;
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
