/* atomic.c -- see atomic.h. */
#include "io/atomic.h"

#include <errno.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "core/error.h"

FILE *atomic_open(AtomicFile *a, const char *dir, const char *name)
{
    snprintf(a->path, sizeof a->path, "%s/%s", dir, name);
    snprintf(a->tmp, sizeof a->tmp, "%s/.%s.tmp", dir, name);
    a->hash = 0xcbf29ce484222325ULL; /* FNV-1a 64 offset basis: nothing hashed yet */
    a->hashed = 0;
    a->f = fopen(a->tmp, "w");
    if (!a->f) dem_fatal("cannot write '%s': %s", a->tmp, strerror(errno));
    return a->f;
}

int atomic_commit(AtomicFile *a)
{
    if (!a->f) return -1;
    int bad = ferror(a->f) | fflush(a->f);
    bad |= fsync(fileno(a->f));
    bad |= fclose(a->f);
    a->f = NULL;
    if (bad || rename(a->tmp, a->path) != 0) {
        fprintf(stderr, "pst: error: could not write '%s': %s\n", a->path, strerror(errno));
        unlink(a->tmp);
        return -1;
    }
    return 0;
}

void atomic_abort(AtomicFile *a)
{
    if (a->f) fclose(a->f);
    a->f = NULL;
    unlink(a->tmp);
}

int make_dirs(const char *path)
{
    char buf[4096];
    snprintf(buf, sizeof buf, "%s", path);
    for (char *p = buf + 1; *p; p++) {
        if (*p != '/') continue;
        *p = '\0';
        if (mkdir(buf, 0777) != 0 && errno != EEXIST) return -1;
        *p = '/';
    }
    if (mkdir(buf, 0777) != 0 && errno != EEXIST) return -1;
    return 0;
}
