/* fsutil.h -- small file-system and timing helpers shared by the tests that
 * write files or run bin/pst as a child (test_cli.c, test_insitu.c,
 * test_advise.c, test_sweep.c, test_repro.c); running the child is child.h. */
#ifndef SNOWDEM_FSUTIL_H
#define SNOWDEM_FSUTIL_H

#include <dirent.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#ifndef PATH_LEN
#define PATH_LEN 4096
#endif

static inline void sleep_ms(long ms)
{
    struct timespec ts = { ms / 1000, (ms % 1000) * 1000000L };
    while (nanosleep(&ts, &ts) != 0 && errno == EINTR) {}
}

static inline double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static inline int exists(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0;
}

/* Whole file as a malloc'd string (NULL if it cannot be read). */
static inline char *slurp_file(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    size_t cap = 4096, n = 0;
    char *text = malloc(cap);
    if (!text) abort();
    for (;;) {
        n += fread(text + n, 1, cap - n - 1, f);
        if (n < cap - 1) break;
        cap *= 2;
        text = realloc(text, cap);
        if (!text) abort();
    }
    text[n] = '\0';
    fclose(f);
    return text;
}

/* mkdtemp of /tmp/snowdem-test-NAME-XXXXXX, its path in a static buffer;
 * NULL after perror("mkdtemp"). */
static inline char *make_temp_dir(const char *name)
{
    static char dir[PATH_LEN];
    snprintf(dir, sizeof dir, "/tmp/snowdem-test-%s-XXXXXX", name);
    char *d = mkdtemp(dir);
    if (!d) perror("mkdtemp");
    return d;
}

/* rm -rf of what the tests create (plain files and directories). */
static inline void remove_tree(const char *path)
{
    struct stat st;
    if (lstat(path, &st) != 0) return;
    if (S_ISDIR(st.st_mode)) {
        DIR *d = opendir(path);
        if (d) {
            struct dirent *e;
            while ((e = readdir(d)) != NULL) {
                if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, "..")) continue;
                const size_t n = strlen(path) + strlen(e->d_name) + 2;
                char *sub = malloc(n);
                if (!sub) abort();
                snprintf(sub, n, "%s/%s", path, e->d_name);
                remove_tree(sub);
                free(sub);
            }
            closedir(d);
        }
        rmdir(path);
    } else {
        unlink(path);
    }
}

#endif
