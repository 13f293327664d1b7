/* sweep_keys.c -- owns the keys that decide whether a run or a calibration is up
 * to date (FNV-1a 64 of the base scene, the arguments and the program's size
 * and mtime), the up-to-date check and key.txt (sweep.h, "Running"). */
#include "sweep/sweep_internal.h"

#include "core/text.h"
#include "io/atomic.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

/* ---- keys ----------------------------------------------------------------- */

uint64_t sweep_fnv1a(uint64_t h, const void *data, size_t n)
{
    const unsigned char *p = data;
    for (size_t k = 0; k < n; k++) {
        h ^= p[k];
        h *= 0x100000001b3ULL;
    }
    return h;
}

uint64_t sw_fnv_str(uint64_t h, const char *s) { return sweep_fnv1a(h, s, strlen(s) + 1); }

/* Hash of a whole file, or nonzero status. */
static int hash_file(const char *path, uint64_t *h)
{
    FILE *f = fopen(path, "rb");
    if (!f) return 1;
    unsigned char buf[8192];
    size_t n;
    while ((n = fread(buf, 1, sizeof buf, f)) > 0) *h = sweep_fnv1a(*h, buf, n);
    int bad = ferror(f);
    fclose(f);
    return bad;
}


/* What every key of one kind shares: a tag naming the command, the base
 * scene's path and contents, and the size and mtime of the program run (a
 * rebuilt program makes every result stale). */
int sw_key_prefix(const char *tag, const Sweep *s, const char *base_path, const char *prog, uint64_t *h,
                      Msg *m)
{
    *h = sw_fnv_str(sw_fnv_str(SWEEP_FNV_OFFSET, tag), s->base);
    if (hash_file(base_path, h)) {
        sw_msg_add(m, "cannot read scene file '%s': %s", base_path, strerror(errno));
        return 1;
    }
    struct stat st;
    if (stat(prog, &st) != 0) {
        sw_msg_add(m, "cannot stat '%s': %s", prog, strerror(errno));
        return 1;
    }
    char stamp[96];
    snprintf(stamp, sizeof stamp, "%lld %lld.%09ld", (long long)st.st_size, (long long)st.st_mtim.tv_sec,
             (long)st.st_mtim.tv_nsec);
    *h = sw_fnv_str(*h, stamp);
    return 0;
}

uint64_t sw_run_key(uint64_t prefix, const SweepRun *run)
{
    for (int a = 0; a < run->n_args; a++) prefix = sw_fnv_str(prefix, run->arg[a]);
    return prefix;
}

int sweep_keys(const Sweep *s, SweepPlan *plan, const char *base_path, const char *pst_path,
               char *err, size_t errlen)
{
    Msg m = sw_msg_begin(err, errlen);
    uint64_t h;
    if (sw_key_prefix(SW_RUN_KEY_TAG, s, base_path, pst_path, &h, &m)) return 1;
    for (int r = 0; r < plan->n; r++) plan->run[r].key = sw_run_key(h, &plan->run[r]);
    return 0;
}

void sw_key_text(uint64_t key, char *buf, size_t n) { snprintf(buf, n, "%016llx", (unsigned long long)key); }


int sw_file_exists(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0;
}


int sw_up_to_date(const char *run_dir, uint64_t key)
{
    char path[PATHLEN + 32], want[32], got[64] = "";
    sw_path_join(path, sizeof path, run_dir, "summary.json");
    if (!sw_file_exists(path)) return 0;
    sw_path_join(path, sizeof path, run_dir, "key.txt");
    FILE *f = fopen(path, "r");
    if (!f) return 0;
    if (!fgets(got, sizeof got, f)) got[0] = '\0';
    fclose(f);
    sw_key_text(key, want, sizeof want);
    return !strcmp(text_trim(got), want);
}


int sw_write_key(const char *run_dir, uint64_t key)
{
    char text[32];
    sw_key_text(key, text, sizeof text);
    AtomicFile af;
    FILE *f = atomic_open(&af, run_dir, "key.txt");
    fprintf(f, "%s\n", text);
    return atomic_commit(&af);
}

int sw_write_marker(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    if (!f) return 1;
    fprintf(f, "%s\n", text);
    return fclose(f) != 0;
}

int sw_read_marker(const char *path, char *out, size_t n)
{
    FILE *f = fopen(path, "r");
    if (!f) return 1;
    if (!fgets(out, (int)n, f)) out[0] = '\0';
    fclose(f);
    text_trim(out);
    return 0;
}
