/* atomic.h -- files that appear whole or not at all.
 *
 * Writes go to DIR/.NAME.tmp; atomic_commit() flushes, closes and renames it
 * to DIR/NAME, so a crash or an interrupted run never leaves a half-written
 * output under its final name.
 */
#ifndef SNOWDEM_ATOMIC_H
#define SNOWDEM_ATOMIC_H

#include <stdio.h>

#include <stdint.h>

typedef struct {
    FILE *f;
    char tmp[4096], path[4096];
    uint64_t hash;          /* FNV-1a 64 of the first `hashed` bytes written (kept by checkpoints) */
    long hashed;
} AtomicFile;

/* Open DIR/NAME for writing through a temporary; exits with a message on failure. */
FILE *atomic_open(AtomicFile *a, const char *dir, const char *name);
/* Close and rename into place; returns 0 on success. */
int atomic_commit(AtomicFile *a);
/* Close and delete the temporary. */
void atomic_abort(AtomicFile *a);
/* mkdir -p; returns 0 on success. */
int make_dirs(const char *path);

#endif
