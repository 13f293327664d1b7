/* team.c -- result cells of the team and the run-time choice of its size.  See team.h. */
#include "team.h"

#include <stdlib.h>
#include <string.h>

/* One cache line per thread: cells written by different threads never share a line. */
typedef struct {
    _Alignas(64) double v[N_TEAM_CELLS];
} Cells64;
static Cells64 cells[TEAM_MAX];

void team_put(int cell, double v)
{
    const int r = team_rank();
    if (r < TEAM_MAX) cells[r].v[cell] = v;
}

double team_sum(int cell)
{
    const int t = team_size() < TEAM_MAX ? team_size() : TEAM_MAX;
    double s = 0.0;
    for (int r = 0; r < t; r++) s += cells[r].v[cell];
    return s;
}

double team_max(int cell)
{
    const int t = team_size() < TEAM_MAX ? team_size() : TEAM_MAX;
    double m = cells[0].v[cell];
    for (int r = 1; r < t; r++) m = cells[r].v[cell] > m ? cells[r].v[cell] : m;
    return m;
}

double team_get0(int cell) { return cells[0].v[cell]; }

/* ---- team size ------------------------------------------------------------------
 *
 * The run is cut into segments of about SEG_WALL seconds, each run by one
 * team (an `omp parallel` region: its start and end cost a few microseconds).
 * After a first short trial of each size, the cheaper one per step runs the
 * segments, and the other is tried again for one short segment (PROBE_WALL)
 * after 1, 2, 4, ... up to MAX_BACKOFF segments in which it kept losing.  On a
 * machine with a competing process a 2-thread step can cost ten times a
 * 1-thread one: a probe then wastes at most about PROBE_WALL, and at most 1 in
 * MAX_BACKOFF segments is a probe once the verdict is settled.  On a quiet
 * machine the 1-thread probe costs (1 - c2/c1) PROBE_WALL.  A change of load
 * is seen at the next probe (at most MAX_BACKOFF * SEG_WALL later) or, when
 * the running size itself slows down, at once, because every segment updates
 * the cost of its own size.
 *
 * SNOWDEM_TEAM=fixed keeps the size asked for (benchmarks of the raw 2-thread
 * speed); SNOWDEM_TEAM=alternate switches size every 7 steps (tests: results
 * must not change when the team does). */
#define SEG_WALL 0.25
#define PROBE_WALL 0.02
#define MAX_BACKOFF 32
#define PROBE_STEPS_MIN 8
#define ALTERNATE_STEPS 7

enum { MODE_ADAPTIVE, MODE_FIXED, MODE_ALTERNATE };

static int team_mode(void)
{
    const char *e = getenv("SNOWDEM_TEAM");
    if (e && !strcmp(e, "fixed")) return MODE_FIXED;
    if (e && !strcmp(e, "alternate")) return MODE_ALTERNATE;
    return MODE_ADAPTIVE;
}

void team_plan_init(TeamPlan *tp, int max_threads)
{
    memset(tp, 0, sizeof *tp);
    tp->max_threads = max_threads > 1 ? max_threads : 1;
    tp->threads = tp->max_threads;
    tp->seg_wall = SEG_WALL;
}

/* Steps that take about `wall` seconds at the cost last measured for size slot s. */
static long steps_for(const TeamPlan *tp, int s, double wall)
{
    if (!tp->measured[s] || !(tp->cost[s] > 0.0)) return PROBE_STEPS_MIN;
    const double n = wall / tp->cost[s];
    return n < PROBE_STEPS_MIN ? PROBE_STEPS_MIN : (n > 1e9 ? 1000000000L : (long)n);
}

int team_plan_next(TeamPlan *tp, long *steps)
{
    const int multi = tp->max_threads;
    if (multi == 1 || team_mode() == MODE_FIXED) {
        tp->threads = multi;
        *steps = steps_for(tp, multi > 1, tp->seg_wall);
        return multi;
    }
    if (team_mode() == MODE_ALTERNATE) {
        tp->threads = tp->segments % 2 ? 1 : multi;
        *steps = ALTERNATE_STEPS;
        return tp->threads;
    }
    /* first a trial of each size */
    for (int s = 1; s >= 0; s--)
        if (!tp->measured[s]) {
            tp->threads = s ? multi : 1;
            *steps = PROBE_STEPS_MIN * 4;
            return tp->threads;
        }
    const int best = tp->cost[1] < tp->cost[0];
    const long backoff = 1L << (tp->streak < 5 ? tp->streak : 5);
    const int probe = tp->streak > 0 && tp->segments % (backoff < MAX_BACKOFF ? backoff + 1 : MAX_BACKOFF + 1) == 0;
    const int s = probe ? !best : best;
    tp->threads = s ? multi : 1;
    *steps = steps_for(tp, s, probe ? PROBE_WALL : tp->seg_wall);
    return tp->threads;
}

void team_plan_record(TeamPlan *tp, int threads, long steps, double wall)
{
    if (steps <= 0) return;
    const int s = threads > 1;
    const int best_before = tp->measured[0] && tp->measured[1] ? tp->cost[1] < tp->cost[0] : -1;
    tp->cost[s] = wall / (double)steps;
    tp->measured[s] = 1;
    tp->segments++;
    tp->segments_multi += s;
    if (tp->measured[0] && tp->measured[1]) {
        const int best = tp->cost[1] < tp->cost[0];
        tp->streak = best == best_before ? tp->streak + 1 : 0;
    }
}
