/* outdir.h -- owns deciding whether a path can be a command's output
 * directory (--out), and creating it; every writing command asks before it
 * writes anything.
 *
 * Refused (bad input, exit 2, nothing written): an empty path; a path longer
 * than OUTDIR_MAX (the file names under it need room) or with a component
 * longer than NAME_MAX; an existing file; a path under a file; a directory
 * that cannot be written; a directory that is not empty and holds none of
 * the command's own files (e.g. `/`, `/proc/self`, a home directory: a run
 * never writes into a stranger's directory); a directory that cannot be
 * created.  A directory of the command's own earlier output is reused (its
 * files are replaced), as a new or an empty one is.
 */
#ifndef SNOWDEM_OUTDIR_H
#define SNOWDEM_OUTDIR_H

#include <stddef.h>

#define OUTDIR_MAX 3800 /* bytes of a directory path: 4096 less room for the names under it */

/* What writes there; each kind knows its own files. */
typedef enum { OUTDIR_RUN, OUTDIR_CALIBRATION, OUTDIR_SWEEP, OUTDIR_VALIDATION, OUTDIR_SIMULATION } OutdirKind;

/* Checks path for kind and creates it (mkdir -p): 0, or nonzero with
 * "--out PATH: why" in err. */
int outdir_prepare(const char *path, OutdirKind kind, char *err, size_t len);
/* The check alone (nothing created). */
int outdir_check(const char *path, OutdirKind kind, char *err, size_t len);

#endif
