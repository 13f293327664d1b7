/* clock.h -- wall-clock time in seconds, for timers and run records. */
#ifndef SNOWDEM_CLOCK_H
#define SNOWDEM_CLOCK_H

#ifdef _OPENMP
#include <omp.h>
static inline double wall_clock(void) { return omp_get_wtime(); }
#else
#include <time.h>
static inline double wall_clock(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}
#endif

#endif
