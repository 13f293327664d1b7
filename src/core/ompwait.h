/* ompwait.h -- a short OpenMP spin, so that idle threads sleep on a busy machine.
 *
 * libgomp's idle threads spin for a long while (GOMP_SPINCOUNT 300000) before
 * sleeping: on a busy machine (another run, the test suite) a spinning thread
 * steals the core the other one needs, and a 4 s run took 160 s (measured with
 * one competing process: 16.3 s by default, 3.5 s with a spin count of 1e4,
 * 1.3 s on one thread).  The runtime reads the policy only at start-up, so it
 * is set by re-executing the program once.  bin/pst and the test binaries
 * that start thread teams call this first thing in main().
 */
#ifndef SNOWDEM_OMPWAIT_H
#define SNOWDEM_OMPWAIT_H

/* The spin count bin/pst sets when the user chose no policy. */
#define OMPWAIT_SPINCOUNT "10000"

/* Unless GOMP_SPINCOUNT or OMP_WAIT_POLICY is set, sets name=value and
 * re-executes /proc/self/exe with argv (returns only if that fails, or
 * without OpenMP, or when a policy was already chosen). */
void ompwait_set(char **argv, const char *name, const char *value);
/* bin/pst's choice: GOMP_SPINCOUNT=OMPWAIT_SPINCOUNT. */
void ompwait_short_spin(char **argv);
/* The tests' choice, OMP_WAIT_POLICY=passive: idle threads sleep at once.  A
 * 2-thread test with a competing process on each core took 28 s so, 100 s
 * with the short spin (tests/test_determinism.c, load average 10). */
void ompwait_passive(char **argv);

#endif
