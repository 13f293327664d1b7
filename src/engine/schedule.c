/* schedule.c -- the run-time choice of the team's size.  See schedule.h. */
#include "engine/schedule.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The run is cut into segments, each run by one team (an `omp parallel`
 * region: starting and ending one costs a few microseconds).  After a first
 * short trial of each size, segments of about SEG_WALL seconds run the size
 * that cost less per step, and one short probe of PROBE_WALL seconds runs the
 * other after `backoff` segments: 1 at first, doubling each time the probe
 * confirms the verdict, up to MAX_BACKOFF.  Every segment, probe or not,
 * updates the cost of its size, so a size that slows down (a competing
 * process appears) loses at the next segment boundary, and a segment that
 * takes WALL_CAP times its budget ends early (step.c ends it at the next
 * step).  The other size takes over only if it is SWITCH_GAIN cheaper: under
 * a fluctuating load one lucky probe does not flip the team.
 *
 * A segment also ends early once its first RATE_MIN_STEPS steps (or more)
 * have cost RATE_CAP times the cost per step it was planned with: a probe
 * that caught a quiet moment (a competing process off the CPU for a few
 * milliseconds) makes the next segment run the other size, and that segment,
 * if the moment has passed, stops after a few steps instead of running its
 * 0.15 s cap at three or four times the cost.  The wall time of the serial
 * output (T_OUTPUT: files, the same with either size) is left out of both
 * the costs and the caps, so that an output step does not end a segment.
 *
 * Cost of being wrong, with one competing CPU-bound process on a 2-core
 * machine, where a 2-thread step can cost ten times a 1-thread one: a probe
 * ends after at most WALL_CAP PROBE_WALL, and once the verdict holds at most
 * one segment in MAX_BACKOFF + 1 is a probe: well under 1 % of the run.  On a
 * quiet machine a 1-thread probe costs (c1/c2 - 1) PROBE_WALL, as little.
 * SNOWDEM_TEAM_TRACE=1 prints every segment on stderr.
 *
 * SNOWDEM_TEAM=fixed keeps the size asked for (benchmarks of the raw 2-thread
 * speed); SNOWDEM_TEAM=alternate switches size every 7 steps (tests: results
 * must not change when the team does). */
#define SEG_WALL 0.1
#define PROBE_WALL 0.01
#define WALL_CAP 1.5
#define SWITCH_GAIN 0.85
#define TRIAL_STEPS 32
#define MAX_BACKOFF 64
#define MIN_STEPS 8
#define ALTERNATE_STEPS 7
#define RATE_MIN_STEPS 16
#define RATE_CAP 2.0

enum { MODE_ADAPTIVE, MODE_FIXED, MODE_ALTERNATE };

static int mode_from_env(void)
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
    tp->best = tp->max_threads > 1;
    tp->backoff = 1;
    tp->mode = mode_from_env();
    tp->trace = getenv("SNOWDEM_TEAM_TRACE") != NULL;
    const int t = tp->max_threads < TEAM_MAX ? tp->max_threads : TEAM_MAX;
    for (int r = 0; r <= t; r++) tp->cut[r] = (double)r / t;
}

#define BALANCE_MIN_STEPS 16

void team_plan_balance(TeamPlan *tp, int threads, long steps, const double *work)
{
    if (threads != tp->max_threads || threads < 2 || threads > TEAM_MAX || steps < BALANCE_MIN_STEPS) return;
    double speed[TEAM_MAX], total = 0.0;
    for (int r = 0; r < threads; r++) {
        if (!(work[r] > 0.0)) return;
        speed[r] = (tp->cut[r + 1] - tp->cut[r]) / work[r];
        total += speed[r];
    }
    double c = 0.0, floor_share = 0.25 / threads, share[TEAM_MAX], norm = 0.0;
    for (int r = 0; r < threads; r++) {
        const double old = tp->cut[r + 1] - tp->cut[r];
        share[r] = fmax(floor_share, 0.5 * old + 0.5 * speed[r] / total);
        norm += share[r];
    }
    for (int r = 0; r < threads; r++) {
        tp->cut[r] = c;
        c += share[r] / norm;
    }
    tp->cut[threads] = 1.0;
}

/* Steps that take about `wall` seconds at the cost last measured for size s. */
static long steps_for(const TeamPlan *tp, int s, double wall)
{
    if (!tp->measured[s] || !(tp->cost[s] > 0.0)) return TRIAL_STEPS;
    const double n = wall / tp->cost[s];
    return n < MIN_STEPS ? MIN_STEPS : (n > 1e9 ? 1000000000L : (long)n);
}

/* Run size s (0 or 1) for `wall` seconds. */
static int plan(TeamPlan *tp, int s, double wall, long *steps)
{
    tp->threads = s ? tp->max_threads : 1;
    team_set_cuts(tp->threads, tp->cut);
    *steps = steps_for(tp, s, wall);
    tp->wall_cap = WALL_CAP * wall;
    tp->rate_cap = tp->measured[s] && tp->cost[s] > 0.0 ? RATE_CAP * tp->cost[s] : INFINITY;
    return tp->threads;
}

int team_segment_over(const TeamPlan *tp, long steps, double wall)
{
    return wall > tp->wall_cap || (steps >= RATE_MIN_STEPS && wall > tp->rate_cap * (double)steps);
}

int team_plan_next(TeamPlan *tp, long *steps)
{
    const int mode = tp->mode;
    if (tp->max_threads == 1 || mode == MODE_FIXED) return plan(tp, tp->max_threads > 1, SEG_WALL, steps);
    if (mode == MODE_ALTERNATE) { /* and uneven shares, 30/70 and 70/30 by turns: the results must not change */
        tp->threads = tp->segments % 2 ? 1 : tp->max_threads;
        double skew[TEAM_MAX + 1];
        for (int r = 0; r <= tp->max_threads && r <= TEAM_MAX; r++) skew[r] = (double)r / tp->max_threads;
        skew[1] = tp->segments % 4 ? 0.7 / tp->max_threads * 2.0 : 0.3 / tp->max_threads * 2.0;
        if (tp->max_threads > 2) skew[1] = 0.5 * (skew[0] + skew[2]);
        team_set_cuts(tp->threads, skew);
        *steps = ALTERNATE_STEPS;
        tp->wall_cap = tp->rate_cap = INFINITY;
        return tp->threads;
    }
    for (int s = 1; s >= 0; s--) /* a first trial of each size */
        if (!tp->measured[s]) {
            plan(tp, s, SEG_WALL, steps);
            *steps = TRIAL_STEPS;
            tp->rate_cap = INFINITY;
            return tp->threads;
        }
    if (tp->since >= tp->backoff) { /* probe the other size */
        tp->since = -1;
        return plan(tp, !tp->best, PROBE_WALL, steps);
    }
    return plan(tp, tp->best, SEG_WALL, steps);
}

void team_plan_record(TeamPlan *tp, int threads, long steps, double wall)
{
    if (steps <= 0) return;
    const int s = threads > 1 && tp->max_threads > 1;
    tp->cost[s] = wall / (double)steps;
    tp->measured[s] = 1;
    tp->segments++;
    tp->segments_multi += s;
    tp->steps += steps;
    tp->steps_multi += s ? steps : 0;
    if (tp->trace)
        fprintf(stderr, "team segment %ld: %d thread(s), %ld steps, %.4f s, %.3g s/step (costs: 1 thread %.3g, %d threads %.3g)\n",
                tp->segments, threads, steps, wall, tp->cost[s], tp->cost[0], tp->max_threads, tp->cost[1]);
    if (!tp->measured[0] || !tp->measured[1]) return;
    if (tp->segments == 2) { /* the trials: the cheaper one */
        tp->best = tp->cost[1] < tp->cost[0];
        return;
    }
    const int best = tp->cost[!tp->best] < SWITCH_GAIN * tp->cost[tp->best] ? !tp->best : tp->best;
    if (tp->since < 0) /* that was a probe: the verdict held, or it changes */
        tp->backoff = best == tp->best ? (tp->backoff < MAX_BACKOFF ? 2 * tp->backoff : MAX_BACKOFF) : 1;
    tp->since++;
    tp->best = best;
}
