/* plot.c -- see plot.h. */
#include "io/plot.h"

#include <math.h>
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

/* "; name=value" for a finite number of the object. */
static void add_number(char *buf, size_t n, const json_t *o, const char *key, const char *name)
{
    const json_t *v = o ? json_object_get(o, key) : NULL;
    if (!json_is_number(v) || !isfinite(json_number_value(v))) return;
    const size_t len = strlen(buf);
    snprintf(buf + len, n - len, "%s%s=%.9g", len ? "; " : "", name, json_number_value(v));
}

void plot_vars_analysis(char *buf, size_t n, const json_t *analysis, double sigma_t)
{
    buf[0] = '\0';
    if (isfinite(sigma_t)) snprintf(buf, n, "sigma_t=%.9g", sigma_t);
    const json_t *out = analysis ? json_object_get(analysis, "outcome") : NULL;
    if (json_is_string(out)) {
        const size_t len = strlen(buf);
        snprintf(buf + len, n - len, "%soutcome='%s'", len ? "; " : "", json_string_value(out));
    }
    add_number(buf, n, analysis, "onset_time_s", "t_onset");
    add_number(buf, n, analysis, "critical_length_m", "a_c");
    add_number(buf, n, analysis, "propagation_distance_m", "l_star");
    add_number(buf, n, analysis, "slab_fracture_time_s", "t_fracture");
    add_number(buf, n, analysis, "slab_fracture_x_m", "x_fracture");
    add_number(buf, n, analysis, "collapse_height_m", "h_c");
}
