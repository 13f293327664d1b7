/* team.h -- how the threads of a team share the work: static shares of index
 * ranges and per-thread result cells (the kernels' side of the team; its
 * size at run time is the engine's: src/engine/schedule.h).
 *
 * Shares.  team_share() splits [lo, hi) into one contiguous piece per thread,
 * in thread order, with piece boundaries on multiples of 8 indices (a cache
 * line of doubles, a zmm register): two threads never write the same line, and
 * the same range always splits the same way while the cuts stay (they change
 * only between two teams), so consecutive loops over the grains can run
 * without a barrier between them (each thread touches only the grains it owns
 * in both).  Results never depend on the split: every pair and every grain is
 * computed by itself.  The cuts are even unless team_set_cuts() moved them:
 * on this 2-core virtual machine one core has run the same share up to 40 %
 * slower than the other for a whole run (the host's doing: which core is slow
 * changes from run to run), and the fast thread then waits at every barrier;
 * the step loop measures each thread's working time and gives the slower
 * thread less (team_plan_balance).
 *
 * Cells.  A thread writes its partial result (a count, a maximum) into its own
 * cache-line-sized cell; after the next barrier every thread reads all cells
 * and combines them in thread order.  Integer sums and maxima are exact, so
 * every thread takes the same decision whatever the team size, without
 * atomics, `omp single` or a reduction's extra barrier.
 *
 */
#ifndef SNOWDEM_TEAM_H
#define SNOWDEM_TEAM_H

#ifdef _OPENMP
#include <omp.h>
#endif

#define TEAM_MAX 64        /* threads with a cell of their own */
#define TEAM_ALIGN 8       /* share boundaries fall on multiples of this */

static inline int team_rank(void)
{
#ifdef _OPENMP
    return omp_get_thread_num();
#else
    return 0;
#endif
}

static inline int team_size(void)
{
#ifdef _OPENMP
    return omp_get_num_threads();
#else
    return 1;
#endif
}

/* Thread r's share of a range of n indices starts near team_cut[r] n, for a
 * team of team_cut_size threads (another size: even shares). */
extern int team_cut_size;
extern double team_cut[TEAM_MAX + 1];
/* Cuts for a team of t threads (cut[0] = 0 < cut[1] < ... < cut[t] = 1), or
 * even shares (cut NULL); only between two teams, by the thread that forks them. */
void team_set_cuts(int t, const double *cut);

/* This thread's share [*a, *b) of [lo, hi). */
static inline void team_share(int lo, int hi, int *a, int *b)
{
    const int n = hi - lo, t = team_size(), r = team_rank();
    if (t == 1 || n <= 0) {
        *a = lo;
        *b = r == 0 && n > 0 ? hi : lo;
        return;
    }
    if (t == team_cut_size) {
        const long s = lo + (long)((double)n * team_cut[r]) / TEAM_ALIGN * TEAM_ALIGN;
        const long e = r == t - 1 ? hi : lo + (long)((double)n * team_cut[r + 1]) / TEAM_ALIGN * TEAM_ALIGN;
        *a = s < hi ? (int)s : hi;
        *b = e < hi ? (int)e : hi;
        return;
    }
    int chunk = (n + t - 1) / t;
    chunk = (chunk + TEAM_ALIGN - 1) / TEAM_ALIGN * TEAM_ALIGN;
    const long s = (long)lo + (long)r * chunk, e = s + chunk;
    *a = s < hi ? (int)s : hi;
    *b = e < hi ? (int)e : hi;
}

/* Result cells: one per thread and kind of result. */
enum TeamCell { CELL_FAILING, CELL_MAX_MOVE2, CELL_STOP, N_TEAM_CELLS };
void team_put(int cell, double v);
/* Combined over the team, in thread order (call after a barrier that follows every put). */
double team_sum(int cell);
double team_max(int cell);
/* Cell of the primary thread only. */
double team_get0(int cell);

#endif
