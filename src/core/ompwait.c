/* ompwait.c -- see ompwait.h. */
#include "ompwait.h"

#include <stdlib.h>
#include <unistd.h>

void ompwait_short_spin(char **argv)
{
#ifdef _OPENMP
    if (getenv("GOMP_SPINCOUNT") || getenv("OMP_WAIT_POLICY")) return;
    setenv("GOMP_SPINCOUNT", OMPWAIT_SPINCOUNT, 1);
    execv("/proc/self/exe", argv); /* on failure: go on with the default */
#else
    (void)argv;
#endif
}
