/* error.h -- fail fast with location; checked allocation; the exit statuses.
 *
 * dem_fatal(): a failure the program cannot go on from (a file it cannot
 * write, memory, a writer and a table that disagree): a message with file and
 * line, exit status DEM_EXIT_RUNTIME.  Bad input is not fatal: the code that
 * reads it returns a message, and the command exits DEM_EXIT_BADINPUT before
 * anything is written.  DEM_CHECK is always on; assert() is kept for internal
 * invariants only.
 */
#ifndef SNOWDEM_ERROR_H
#define SNOWDEM_ERROR_H

#include <stddef.h>

/* The exit statuses of pst (README, "Exit status"; the same for every command). */
#define DEM_EXIT_OK 0          /* success */
#define DEM_EXIT_FAILED 1      /* pst sweep: some runs failed (the others are done) */
#define DEM_EXIT_BADINPUT 2    /* bad input: nothing written */
#define DEM_EXIT_RUNTIME 3     /* a run-time failure (a file not written, no answer found) */
#define DEM_EXIT_INTERRUPTED 130 /* stopped by SIGINT/SIGTERM, outputs complete up to then */
#define DEM_EXIT_NOEXEC 127    /* a child process whose program could not be started */

_Noreturn void dem_fatal_at(const char *file, int line, int status, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));

#define dem_fatal(...) dem_fatal_at(__FILE__, __LINE__, DEM_EXIT_RUNTIME, __VA_ARGS__)
#define DEM_CHECK(cond, ...) do { if (!(cond)) dem_fatal(__VA_ARGS__); } while (0)

void *dem_malloc(size_t n);             /* never returns NULL */
void *dem_calloc(size_t count, size_t size);
void *dem_realloc(void *p, size_t n);

#endif
