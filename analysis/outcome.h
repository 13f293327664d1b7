/* outcome.h -- the outcome of a PST: END, SF or ARR (docs/MODEL.md section 13,
 * "Outcome"), decided from a few times and positions; no simulation state.
 *
 * A field PST ends one of three ways (CAAML's End, SF, Arr): the weak-layer
 * crack runs to the far end of the column (END), a slab fracture stops it
 * (SF, at the propagation distance l*), or it stops in the weak layer with
 * the slab intact (ARR, at the arrest distance).  All three need a crack that
 * ran on its own: without an onset of self-propagation the test has no result
 * (NONE), and so has a run that ends while the front is still moving.
 *
 * Inputs (times in s, positions in m from the column's left end, NaN where
 * there is none):
 *   onset        1 once the front led the saw by analysis.onset_gap
 *   t_front_end  first time the front came within the onset gap of the far end
 *   front_x      the front's farthest position, t_front_stop when it got there
 *                (the time of its last advance)
 *   t_now        the end of the observation (the run's last sample)
 *   slab_crack   1 when a slab fracture (analysis/arrest.h) formed, at t_slab, x_slab
 *   t_saw_done   when the saw stood at its stop (or past the column), NaN before
 *   wait         analysis.arrest_wait: how long a front must stand still to
 *                have stopped
 * Rules, in order:
 *   NONE  no onset;
 *   SF    a slab crack opened before the front reached the far end and no
 *         later than `wait` after the front's last advance (it stopped the
 *         crack, or broke as the crack stopped);
 *   END   the front reached the far end (a slab that broke afterwards did
 *         not stop the crack);
 *   ARR   the front has not advanced for at least `wait` (t_now - t_front_stop
 *         >= wait): it stopped at front_x, at t_front_stop; a slab crack
 *         that opened later is flagged, it did not stop the crack;
 *   NONE  otherwise: the observation ended while the front was still moving.
 */
#ifndef SNOWDEM_OUTCOME_H
#define SNOWDEM_OUTCOME_H

enum { OUTCOME_NONE = 0, OUTCOME_END, OUTCOME_SF, OUTCOME_ARR };

typedef struct {
    int onset;
    double t_front_end;
    double front_x, t_front_stop;
    double t_now;
    int slab_crack;
    double t_slab, x_slab;
    double t_saw_done;
    double wait;
} OutcomeInput;

typedef struct {
    int outcome;            /* OUTCOME_* */
    double l_star_m;        /* SF: x_slab; else NaN */
    double arrest_x_m;      /* ARR: where the front stopped; else NaN */
    double arrest_time_s;   /* ARR: when; else NaN */
    int slab_after_end;     /* END, and a slab crack opened after the front reached the end */
    int slab_after_arrest;  /* ARR, and a slab crack opened after the front stopped */
    const char *why;        /* one line: what decided it */
} Outcome;

Outcome outcome_decide(const OutcomeInput *in);
/* "END", "SF", "ARR", "NONE". */
const char *outcome_name(int outcome);
/* The OUTCOME_* of one of those names; -1 for any other text. */
int outcome_from_name(const char *name);
/* 1 when the answer is settled: SF, END or ARR, and `wait` has passed since
 * the event that decided it (t_slab, t_front_end, t_front_stop), so that a
 * slab crack still deepening or a front about to move would have shown; or
 * NONE without an onset, the saw done for OUTCOME_NONE_WAITS waits (a crack
 * starts within the slab's response time after the saw stops: 0.06 to
 * 0.12 s measured, docs/MODEL.md section 13).  run.stop_at_outcome ends a
 * run there. */
#define OUTCOME_NONE_WAITS 4
int outcome_settled(const OutcomeInput *in, const Outcome *o);

#endif
