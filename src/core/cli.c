/* cli.c -- see cli.h. */
#include "core/cli.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

void cli_begin(CliParser *p, int argc, char **argv, int first, const struct option *opts, const char *hint)
{
    /* getopt starts at index 1: the command word stands in for argv[0] */
    p->argc = argc - first + 1;
    p->argv = argv + first - 1;
    p->opts = opts;
    p->hint = hint;
    p->arg = p->name = NULL;
    optind = 0; /* 0, not 1: GNU getopt then also resets its internal state */
    opterr = 0; /* our own messages */
}

int cli_next(CliParser *p, char *err, size_t len)
{
    if (p->argc < 2) return CLI_END;
    const int c = getopt_long(p->argc, p->argv, "-:h", p->opts, NULL);
    p->arg = optarg;
    p->name = optind > 0 && optind <= p->argc ? p->argv[optind - 1] : "";
    if (c == -1) return CLI_END;
    if (c == 1) return CLI_POSITIONAL;
    if (c == '?' || c == ':') {
        snprintf(err, len, "unknown or incomplete option '%s' (see %s)", p->name, p->hint);
        return CLI_ERROR;
    }
    return c;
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
