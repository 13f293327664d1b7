/* plot.c -- see plot.h. */
#include "io/plot.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static int plots_dir(char *buf, size_t len)
{
    char exe[4096];
    ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
    if (n <= 0) return -1;
    exe[n] = '\0';
    char *slash = strrchr(exe, '/');
    if (slash) *slash = '\0';
    snprintf(buf, len, "%.4000s/../plots", exe);
    return 0;
}

int plot_run(const char *dir, const char *vars, const char *script)
{
    char where[4200], cmd[16384];
    if (plots_dir(where, sizeof where) != 0) return -1;
    snprintf(cmd, sizeof cmd, "gnuplot -e \"dir='%s'%s%s\" '%s/%s' >>'%s/plots.log' 2>&1", dir, vars[0] ? "; " : "", vars, where,
             script, dir);
    if (system(cmd) == 0) return 0;
    fprintf(stderr, "pst: warning: gnuplot failed for %s (see %s/plots.log)\n", script, dir);
    return -1;
}
