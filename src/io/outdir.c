/* outdir.c -- see outdir.h. */
#include "io/outdir.h"

#include <dirent.h>
#include <errno.h>
#include <limits.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "io/atomic.h"
#include "core/cli.h"

#ifndef NAME_MAX
#define NAME_MAX 255
#endif

/* The files that show a directory holds the kind's own earlier output. */
static const char *const *own_files(OutdirKind kind)
{
    /* a run's files, and those pst sweep puts beside them before the run (its log, its key) */
    static const char *const run[] = { "summary.json", "checkpoint.bin", "timeseries.csv", "markers.csv",
                                       ".timeseries.csv.tmp", ".markers.csv.tmp", "pst.log", "key.txt", NULL };
    static const char *const calibration[] = { "calibration.json", "stress_strain.csv", "envelope.csv", NULL };
    static const char *const sweep[] = { "plan.txt", "results.csv", NULL };
    static const char *const validation[] = { "validation.csv", NULL };
    static const char *const simulation[] = { "trial-0", NULL };
    switch (kind) {
    case OUTDIR_RUN: return run;
    case OUTDIR_CALIBRATION: return calibration;
    case OUTDIR_SWEEP: return sweep;
    case OUTDIR_VALIDATION: return validation;
    case OUTDIR_SIMULATION: return simulation;
    }
    return run;
}

static const char *kind_name(OutdirKind kind)
{
    static const char *const names[] = { "pst run", "calibration", "sweep", "validation", "simulation" };
    return names[kind];
}

/* dir (an existing directory) is empty, or holds one of the kind's files. */
static int dir_usable(const char *dir, OutdirKind kind, int *empty)
{
    DIR *d = opendir(dir);
    if (!d) return 0;
    int own = 0, n = 0;
    const char *const *f = own_files(kind);
    for (struct dirent *e; (e = readdir(d)) != NULL;) {
        if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, "..")) continue;
        n++;
        for (int k = 0; f[k]; k++) own |= !strcmp(e->d_name, f[k]);
    }
    closedir(d);
    *empty = n == 0;
    return n == 0 || own;
}

/* Every existing prefix of path is a directory; the deepest existing one
 * into *deep. */
static int prefixes_ok(const char *path, char *deep, size_t n, char *err, size_t len)
{
    char buf[OUTDIR_MAX + 1];
    snprintf(buf, sizeof buf, "%s", path);
    snprintf(deep, n, "%s", path[0] == '/' ? "/" : ".");
    for (char *p = buf + 1;; p++) {
        if (*p != '/' && *p != '\0') continue;
        const char c = *p;
        *p = '\0';
        struct stat sb;
        if (stat(buf, &sb) == 0) {
            if (!S_ISDIR(sb.st_mode))
                return cli_fail(err, len, "--out %s: %s is a file, not a directory%s", path, buf, c ? " (the path goes under it)" : "");
            snprintf(deep, n, "%s", buf);
        } else if (errno != ENOENT) {
            return cli_fail(err, len, "--out %s: %s: %s", path, buf, strerror(errno));
        }
        *p = c;
        if (!c) break;
    }
    return 0;
}

int outdir_check(const char *path, OutdirKind kind, char *err, size_t len)
{
    if (!path || !path[0]) return cli_fail(err, len, "--out \"\": an empty path is no directory");
    if (strlen(path) > OUTDIR_MAX)
        return cli_fail(err, len, "--out %.60s...: %zu bytes, longer than a directory path may be (%d)", path, strlen(path), OUTDIR_MAX);
    for (const char *c = path; *c;) {
        const size_t k = strcspn(c, "/");
        if (k > NAME_MAX) return cli_fail(err, len, "--out %.60s...: a name of %zu bytes in it (at most %d)", path, k, NAME_MAX);
        c += k;
        c += *c == '/';
    }
    char deep[OUTDIR_MAX + 1];
    if (prefixes_ok(path, deep, sizeof deep, err, len)) return 1;
    if (access(deep, W_OK | X_OK) != 0)
        return cli_fail(err, len, "--out %s: %s cannot be written (%s)", path, deep, strerror(errno));
    struct stat sb;
    int empty = 1;
    if (stat(path, &sb) == 0 && !dir_usable(path, kind, &empty))
        return cli_fail(err, len, "--out %s: the directory is not empty and holds no %s output (%s...): give a new or an "
                        "empty directory", path, kind_name(kind), own_files(kind)[0]);
    return 0;
}

int outdir_prepare(const char *path, OutdirKind kind, char *err, size_t len)
{
    if (outdir_check(path, kind, err, len)) return 1;
    if (make_dirs(path) != 0) return cli_fail(err, len, "--out %s: cannot create the directory (%s)", path, strerror(errno));
    return 0;
}
