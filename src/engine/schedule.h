/* schedule.h -- the size of the time step's thread team at run time.
 *
 * On a busy machine a thread of the team can be descheduled for a whole time
 * slice while its partner waits at a barrier: two threads then run far slower
 * than one.  TeamPlan measures the wall time per step of both team sizes as
 * the run goes and keeps the faster (schedule.c); the step loop
 * (engine/step.c) runs the segments it plans.  The shares and result cells
 * the threads of a team use are core/team.h's.
 */
#ifndef SNOWDEM_SCHEDULE_H
#define SNOWDEM_SCHEDULE_H

#include "core/team.h"

/* Cost per step of the two team sizes and the plan for the next segment. */
typedef struct {
    int max_threads;        /* the team size asked for (--threads, OMP_NUM_THREADS) */
    int threads;            /* size of the current segment */
    double cost[2];         /* wall time per step (s) last measured with 1 and with max_threads */
    int measured[2];
    int best;               /* 0: one thread, 1: max_threads */
    int since, backoff;     /* segments since the last probe of the other size, and before the next */
    double wall_cap;        /* the current segment ends once it has taken this long (s) */
    double rate_cap;        /* ... or once its steps cost more than this each, on average (s; INFINITY: no cap) */
    long segments, segments_multi; /* segments run, and how many with max_threads */
    long steps, steps_multi;       /* likewise in steps */
    double cut[TEAM_MAX + 1];      /* share cuts of the max_threads team (team_set_cuts) */
    int mode;               /* SNOWDEM_TEAM, read once by team_plan_init: adaptive, fixed or alternate */
    int trace;              /* SNOWDEM_TEAM_TRACE set: every segment printed on stderr */
} TeamPlan;

/* A plan for a run asked to use max_threads (1: always one thread); reads
 * SNOWDEM_TEAM and SNOWDEM_TEAM_TRACE (schedule.c), once. */
void team_plan_init(TeamPlan *tp, int max_threads);
/* Team size and step budget of the next segment (steps >= 1); tp->wall_cap
 * is its wall-time budget. */
int team_plan_next(TeamPlan *tp, long *steps);
/* Whether a segment of `steps` steps that has taken `wall` seconds so far
 * should end now (its budgets, tp->wall_cap and tp->rate_cap, exceeded). */
int team_segment_over(const TeamPlan *tp, long steps, double wall);
/* A segment of `threads` (= max_threads) threads just ran `steps` steps, in
 * which thread r worked work[r] seconds (waits at barriers and the serial
 * output left out): the cuts of the next one give each thread a share in
 * proportion to its measured speed (moving halfway there; no share below a
 * quarter of the even one). */
void team_plan_balance(TeamPlan *tp, int threads, long steps, const double *work);
/* Record the segment just run: its size, steps and wall time (the time the
 * serial output took left out: it costs the same with either size). */
void team_plan_record(TeamPlan *tp, int threads, long steps, double wall);

#endif
