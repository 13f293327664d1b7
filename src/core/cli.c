/* cli.c -- see cli.h. */
#include "core/cli.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"

void cli_begin(CliParser *p, int argc, char **argv, int first, const struct option *opts, const char *hint)
{
    /* getopt starts at index 1: the command word stands in for argv[0] */
    p->argc = argc - first + 1;
    p->argv = argv + first - 1;
    int n = 0, help = 0;
    for (; opts[n].name; n++) {
        DEM_CHECK(n < CLI_MAX_OPTIONS, "cli: more than %d options", CLI_MAX_OPTIONS);
        p->opts[n] = opts[n];
        help |= !strcmp(opts[n].name, "help");
    }
    if (!help) p->opts[n++] = (struct option){"help", no_argument, NULL, CLI_HELP};
    p->opts[n] = (struct option){NULL, 0, NULL, 0};
    p->hint = hint;
    p->arg = p->name = NULL;
    optind = 0; /* 0, not 1: GNU getopt then also resets its internal state */
    opterr = 0; /* our own messages */
}

/* The command's options, "--a, --b, ..." into out[len]. */
static void option_list(const CliParser *p, char *out, size_t len)
{
    size_t used = 0;
    out[0] = '\0';
    for (int k = 0; p->opts[k].name && used < len; k++)
        used += (size_t)snprintf(out + used, len - used, "%s--%s", k ? ", " : "", p->opts[k].name);
}

/* The command's name from the hint ("pst sweep --help" -> "pst sweep"). */
static int command_len(const CliParser *p)
{
    const char *h = strstr(p->hint, " --help");
    return h ? (int)(h - p->hint) : (int)strlen(p->hint);
}

static int unknown_option(const CliParser *p, char *err, size_t len)
{
    char known[1024];
    option_list(p, known, sizeof known);
    const char *word = p->name ? p->name : "";
    const int n = (int)strcspn(word, "=");
    snprintf(err, len, "unknown option '%.*s' (%.*s takes %s; see %s)", n, word, command_len(p), p->hint, known, p->hint);
    return CLI_ERROR;
}

/* A long option written in full: "--threads" or "--threads=2", not "--thr". */
static int written_in_full(const char *word, const char *name)
{
    if (strncmp(word, "--", 2)) return 1; /* -h */
    const size_t n = strcspn(word + 2, "=");
    return n == strlen(name) && !strncmp(word + 2, name, n);
}

int cli_next(CliParser *p, char *err, size_t len)
{
    if (p->argc < 2) return CLI_END;
    const int at = optind > 0 ? optind : 1; /* the word getopt reads now (no permutation) */
    int index = -1;
    const int c = getopt_long(p->argc, p->argv, "-:h", p->opts, &index);
    p->arg = optarg;
    p->name = at < p->argc ? p->argv[at] : "";
    if (c == -1) return CLI_END;
    if (c == 1) return CLI_POSITIONAL;
    if (c == '?') return unknown_option(p, err, len);
    if (c == ':') {
        snprintf(err, len, "option '%s' needs a value (see %s)", p->name, p->hint);
        return CLI_ERROR;
    }
    if (index >= 0 && !written_in_full(p->name, p->opts[index].name)) {
        snprintf(err, len, "option '%.*s' abbreviates --%s: write it in full (see %s)", (int)strcspn(p->name, "="), p->name,
                 p->opts[index].name, p->hint);
        return CLI_ERROR;
    }
    return c;
}

const char *cli_peek(const CliParser *p) { return optind > 0 && optind < p->argc ? p->argv[optind] : NULL; }

int cli_assignment(const CliParser *p, const char *v, char *err, size_t len)
{
    const char *next = cli_peek(p);
    const size_t n = next ? strlen(next) : 0;
    if (strchr(v, '=') || !next || next[0] == '-' || (n > 4 && !strcmp(next + n - 4, ".ini"))) return 0;
    return cli_fail(err, len, "--set %s: expected the form section.key=value; did you mean --set %s=%s? (see %s)", v, v,
                    next, p->hint);
}

int cli_long(const char *text, long lo, long hi, long *v)
{
    char *end;
    errno = 0;
    *v = strtol(text, &end, 10);
    return end == text || *end || errno == ERANGE || *v < lo || *v > hi;
}

int cli_double(const char *text, double lo, double hi, double *v)
{
    char *end;
    *v = strtod(text, &end);
    return end == text || *end || !(*v >= lo && *v <= hi);
}

int cli_fail(char *err, size_t len, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err, len, fmt, ap);
    va_end(ap);
    return 1;
}
