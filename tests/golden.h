/* golden.h -- the default scene's golden run: what tests/golden/default/
 * holds, and how a run is compared with it byte for byte.
 *
 * The run: `bin/pst run params/pst_default.ini GOLDEN_RUN_OPTIONS` (one
 * thread; plots, VTK and snapshots off, the energy accounting on: the
 * options of test_default.c, which runs it once and compares it here).
 * Every file the run writes is compared:
 *  - summary.json less the members that measure the run rather than the
 *    model (GOLDEN_RUN_MEASURES: wall times, rate, timers, threads, what the
 *    team did, the kernel path) and the scene's path; the rest is compared
 *    as text, after checking that the file is exactly jsonio's dump of its
 *    own content (so the text compared is the file's own bytes, less those
 *    members);
 *  - files up to GOLDEN_FULL_MAX bytes (breaks.csv, crack_speed.csv) kept
 *    whole, compared byte for byte, the first differing line reported;
 *  - larger ones (markers.csv, timeseries.csv, analysis.csv, crack_tip.csv,
 *    megabytes) as a manifest NAME.manifest: line and byte counts and an
 *    FNV-1a 64 hash of every block of GOLDEN_BLOCK_LINES lines, so that a
 *    difference is found byte for byte (up to a 2^-64 chance per block) and
 *    reported by line range, in a few kilobytes of repository;
 *  - the set of files itself (a file more or less is a difference).
 * `make golden` (tests/golden_tool.c) reruns the scene and rewrites the
 * directory: a commit that changes the outputs on purpose regenerates it in
 * the same commit, and `git diff tests/golden` shows what moved.
 *
 * No cmocka here: test_default.c and the tool both use it.
 */
#ifndef SNOWDEM_GOLDEN_H
#define SNOWDEM_GOLDEN_H

#include <dirent.h>
#include <stdarg.h>
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/atomic.h" /* make_dirs */
#include "io/jsonio.h"
#include "sweep/sweep.h" /* sweep_fnv1a */

#define GOLDEN_DIR "tests/golden/default"
#define GOLDEN_SCENE "params/pst_default.ini"
/* after "run SCENE --out DIR" */
#define GOLDEN_RUN_OPTIONS                                                                                              \
    "--threads", "1", "--quiet", "--set", "output.plots=off", "--set", "output.vtk_times=", "--set",                   \
        "output.snapshot_times=", "--set", "analysis.energy=on"
#define GOLDEN_FULL_MAX 32768
#define GOLDEN_BLOCK_LINES 500
#define GOLDEN_MAX_FILES 64

/* Top-level summary.json members that measure the run, not the model
 * (parameters.run.threads, deeper, stays), and the scene's path (absolute
 * in the tests). */
static const char *const GOLDEN_RUN_MEASURES[] = {"scene",   "wall_time_s", "settle_wall_time_s", "particle_steps_per_second",
                                                  "threads", "timers_s",    "team",               "kernel_path"};

/* Appends printf text to a malloc'd string *s of length *n. */
__attribute__((format(printf, 3, 4))) static inline void golden_cat(char **s, size_t *n, const char *fmt, ...)
{
    va_list ap, aq;
    va_start(ap, fmt);
    va_copy(aq, ap);
    const int add = vsnprintf(NULL, 0, fmt, ap);
    va_end(ap);
    char *t = realloc(*s, *n + (size_t)add + 1);
    if (!t) abort();
    vsnprintf(t + *n, (size_t)add + 1, fmt, aq);
    va_end(aq);
    *s = t;
    *n += (size_t)add;
}

/* summary.json's text less GOLDEN_RUN_MEASURES (malloc'd), or NULL with a
 * message: not JSON, or not exactly jsonio's dump of its content. */
static inline char *golden_summary(const char *raw, char *err, size_t len)
{
    json_t *doc = ji_loads(raw, "summary.json", err, len);
    if (!doc) return NULL;
    char *again = jo_dumps(doc);
    const int same = !strcmp(again, raw);
    free(again);
    if (!same) {
        snprintf(err, len, "summary.json is not jsonio's dump of its own content (formatting changed?)");
        json_decref(doc);
        return NULL;
    }
    for (size_t k = 0; k < sizeof GOLDEN_RUN_MEASURES / sizeof GOLDEN_RUN_MEASURES[0]; k++)
        json_object_del(doc, GOLDEN_RUN_MEASURES[k]);
    char *text = jo_dumps(doc);
    json_decref(doc);
    return text;
}

/* The manifest of a large file's text: its counts, its first line (a CSV's
 * header), one line per block, and the whole file's hash last (so that the first differing line of two
 * manifests names the counts or the block). */
static inline char *golden_manifest(const char *name, const char *text)
{
    size_t n = 0, lines = 0;
    char *m = NULL;
    const size_t bytes = strlen(text);
    for (const char *p = text; *p; p++) lines += *p == '\n';
    golden_cat(&m, &n, "%s: %zu lines, %zu bytes\nheader: %.*s\n", name, lines, bytes, (int)strcspn(text, "\n"), text);
    const char *p = text;
    for (size_t first = 1; *p; first += GOLDEN_BLOCK_LINES) {
        const char *q = p;
        size_t k = 0;
        while (*q && k < GOLDEN_BLOCK_LINES) k += *q++ == '\n';
        golden_cat(&m, &n, "lines %zu-%zu fnv1a64 %016" PRIx64 "\n", first, first + k - (q[-1] == '\n'),
                   sweep_fnv1a(SWEEP_FNV_OFFSET, p, (size_t)(q - p)));
        p = q;
    }
    golden_cat(&m, &n, "whole file fnv1a64 %016" PRIx64 "\n", sweep_fnv1a(SWEEP_FNV_OFFSET, text, bytes));
    return m;
}

/* What the golden directory keeps of the run's file `name` (text read from
 * it), under the name put in stored[len]; malloc'd, or NULL with err. */
static inline char *golden_entry(const char *name, const char *text, char *stored, size_t len, char *err, size_t elen)
{
    snprintf(stored, len, "%s", name);
    if (!strcmp(name, "summary.json")) return golden_summary(text, err, elen);
    if (strlen(text) <= GOLDEN_FULL_MAX) return strdup(text);
    snprintf(stored, len, "%s.manifest", name);
    return golden_manifest(name, text);
}

static inline int golden_by_name(const void *a, const void *b)
{
    return strcmp(*(const char *const *)a, *(const char *const *)b);
}

/* The plain files of dir, sorted (malloc'd names, *n of them; at most
 * GOLDEN_MAX_FILES); -1 if dir cannot be read. */
static inline int golden_list(const char *dir, char **names, int *n)
{
    DIR *d = opendir(dir);
    if (!d) return -1;
    *n = 0;
    for (struct dirent *e; (e = readdir(d)) != NULL;)
        if (e->d_name[0] != '.' && *n < GOLDEN_MAX_FILES) names[(*n)++] = strdup(e->d_name);
    closedir(d);
    qsort(names, (size_t)*n, sizeof names[0], golden_by_name);
    return 0;
}

static inline void golden_list_free(char **names, int n)
{
    for (int k = 0; k < n; k++) free(names[k]);
}

static inline char *golden_read(const char *dir, const char *name)
{
    char path[8192];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    char *text = NULL;
    size_t n = 0;
    char buf[65536];
    for (size_t got; (got = fread(buf, 1, sizeof buf, f)) > 0;) {
        char *t = realloc(text, n + got + 1);
        if (!t) abort();
        memcpy(t + n, buf, got);
        text = t;
        n += got;
    }
    fclose(f);
    if (!text && !(text = calloc(1, 1))) abort();
    text[n] = '\0';
    return text;
}

/* Where two texts first differ: "line N: golden '...' / run '...'". */
static inline void golden_first_difference(const char *want, const char *got, char *out, size_t len)
{
    size_t line = 1;
    const char *a = want, *b = got, *la = want, *lb = got;
    for (; *a && *a == *b; a++, b++)
        if (*a == '\n') line++, la = a + 1, lb = b + 1;
    const int wa = (int)strcspn(la, "\n"), wb = (int)strcspn(lb, "\n");
    snprintf(out, len, "line %zu: golden '%.*s', run '%.*s'", line, wa > 160 ? 160 : wa, la, wb > 160 ? 160 : wb, lb);
}

/* The run in run_dir against golden_dir: 0, or the number of files that
 * differ with one line per difference in report[len]. */
static inline int golden_compare(const char *run_dir, const char *golden_dir, char *report, size_t len)
{
    char *run[GOLDEN_MAX_FILES], *gold[GOLDEN_MAX_FILES];
    int nr = 0, ng = 0, bad = 0;
    size_t used = 0;
    report[0] = '\0';
#define GOLDEN_SAY(...) (bad++, used += (size_t)snprintf(report + used, used < len ? len - used : 0, __VA_ARGS__))
    if (golden_list(run_dir, run, &nr) || golden_list(golden_dir, gold, &ng)) {
        snprintf(report, len, "cannot list %s or %s\n", run_dir, golden_dir);
        return 1;
    }
    int *matched = calloc((size_t)ng + 1, sizeof(int));
    if (!matched) abort();
    for (int k = 0; k < nr && used < len; k++) {
        char stored[512], err[512], diff[512];
        char *text = golden_read(run_dir, run[k]);
        char *want = text ? golden_entry(run[k], text, stored, sizeof stored, err, sizeof err) : NULL;
        int g = 0;
        while (g < ng && strcmp(gold[g], stored)) g++;
        char *have = g < ng ? golden_read(golden_dir, gold[g]) : NULL;
        if (!text || !want) GOLDEN_SAY("%s: %s\n", run[k], text ? err : "cannot read the run's file");
        else if (g == ng) GOLDEN_SAY("%s: written by the run, not in %s\n", run[k], golden_dir);
        else if (strcmp(want, have)) {
            golden_first_difference(have, want, diff, sizeof diff);
            GOLDEN_SAY("%s differs from %s/%s, %s\n", run[k], golden_dir, stored, diff);
        }
        if (g < ng) matched[g] = 1;
        free(text);
        free(want);
        free(have);
    }
    for (int g = 0; g < ng; g++)
        if (!matched[g]) GOLDEN_SAY("%s/%s: not written by the run\n", golden_dir, gold[g]);
#undef GOLDEN_SAY
    free(matched);
    golden_list_free(run, nr);
    golden_list_free(gold, ng);
    return bad;
}

/* golden_dir's files replaced by what it keeps of run_dir's; 0, or -1 with
 * a message on stderr. */
static inline int golden_write(const char *run_dir, const char *golden_dir)
{
    char *run[GOLDEN_MAX_FILES], *old[GOLDEN_MAX_FILES];
    int nr = 0, no = 0, bad = 0;
    if (golden_list(run_dir, run, &nr) || make_dirs(golden_dir)) return -1;
    if (golden_list(golden_dir, old, &no) == 0)
        for (int k = 0; k < no; k++) {
            char path[8192];
            snprintf(path, sizeof path, "%s/%s", golden_dir, old[k]);
            remove(path);
        }
    golden_list_free(old, no);
    for (int k = 0; k < nr && !bad; k++) {
        char stored[512], err[512], path[8192];
        char *text = golden_read(run_dir, run[k]);
        char *keep = text ? golden_entry(run[k], text, stored, sizeof stored, err, sizeof err) : NULL;
        snprintf(path, sizeof path, "%s/%s", golden_dir, stored);
        FILE *f = keep ? fopen(path, "wb") : NULL;
        bad = !f || fputs(keep, f) < 0;
        if (f) bad |= fclose(f) != 0;
        if (bad) fprintf(stderr, "golden: %s: %s\n", run[k], !text ? "cannot read" : !keep ? err : "cannot write");
        free(text);
        free(keep);
    }
    golden_list_free(run, nr);
    return bad ? -1 : 0;
}

#endif
