/* outcome.c -- see outcome.h: END, SF, ARR or NONE from the times of the
 * front and of the slab crack. */
#include "analysis/outcome.h"

#include <math.h>
#include <string.h>

static Outcome outcome_of(int kind, const char *why)
{
    Outcome o = {kind, NAN, NAN, NAN, 0, 0, why};
    return o;
}

/* The slab crack stopped the crack: it opened before the front reached the
 * end, and no later than `wait` after the front last moved (NaN-safe: a
 * front that never reached the end or never stopped does not bound it). */
static int slab_stopped_it(const OutcomeInput *in)
{
    if (!in->slab_crack || !isfinite(in->t_slab)) return 0;
    if (in->t_slab >= in->t_front_end) return 0;
    return !(in->t_slab > in->t_front_stop + in->wait);
}

Outcome outcome_decide(const OutcomeInput *in)
{
    if (!in->onset) return outcome_of(OUTCOME_NONE, "no self-propagation: the crack never ran ahead of the saw");
    if (slab_stopped_it(in)) {
        Outcome o = outcome_of(OUTCOME_SF, "a slab fracture opened while the weak-layer crack was running");
        o.l_star_m = in->x_slab;
        return o;
    }
    if (isfinite(in->t_front_end)) {
        Outcome o = outcome_of(OUTCOME_END, "the weak-layer crack reached the far end");
        o.slab_after_end = in->slab_crack && isfinite(in->t_slab);
        return o;
    }
    if (in->t_now - in->t_front_stop >= in->wait) {
        Outcome o = outcome_of(OUTCOME_ARR, "the weak-layer crack stopped with the slab intact");
        o.arrest_x_m = in->front_x;
        o.arrest_time_s = in->t_front_stop;
        o.slab_after_arrest = in->slab_crack && isfinite(in->t_slab);
        return o;
    }
    return outcome_of(OUTCOME_NONE, "the run ended while the weak-layer crack was still running (run.t_end too short)");
}

const char *outcome_name(int outcome)
{
    switch (outcome) {
    case OUTCOME_END: return "END";
    case OUTCOME_SF: return "SF";
    case OUTCOME_ARR: return "ARR";
    default: return "NONE";
    }
}

int outcome_from_name(const char *name)
{
    for (int k = OUTCOME_NONE; k <= OUTCOME_ARR; k++)
        if (!strcmp(name, outcome_name(k))) return k;
    return -1;
}

int outcome_settled(const OutcomeInput *in, const Outcome *o)
{
    double t_event = NAN;
    if (o->outcome == OUTCOME_SF) t_event = in->t_slab;
    else if (o->outcome == OUTCOME_END) t_event = in->t_front_end;
    else if (o->outcome == OUTCOME_ARR) t_event = in->t_front_stop;
    else if (!in->onset) return in->t_now - in->t_saw_done >= OUTCOME_NONE_WAITS * in->wait;
    return isfinite(t_event) && in->t_now - t_event >= in->wait;
}
