/* ompwait.c -- see ompwait.h. */
#include "core/ompwait.h"

#include <stdlib.h>
#include <unistd.h>

void ompwait_set(char **argv, const char *name, const char *value)
{
#ifdef _OPENMP
    if (getenv("GOMP_SPINCOUNT") || getenv("OMP_WAIT_POLICY")) return;
    setenv(name, value, 1);
    execv("/proc/self/exe", argv); /* on failure: go on with the default */
#else
    (void)argv;
    (void)name;
    (void)value;
#endif
}

void ompwait_short_spin(char **argv) { ompwait_set(argv, "GOMP_SPINCOUNT", OMPWAIT_SPINCOUNT); }

void ompwait_passive(char **argv) { ompwait_set(argv, "OMP_WAIT_POLICY", "passive"); }
