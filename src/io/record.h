/* record.h -- the run record: summary.json (parameters, derived constants,
 * time step, counts, timers, analysis results) and breaks.csv (one row per
 * bond breakage).  Both written atomically. */
#ifndef SNOWDEM_RECORD_H
#define SNOWDEM_RECORD_H

#include "sim.h"
#include "timestep.h"

typedef struct {
    const char *scene_path;
    double wall_time_s, settle_wall_s;
    long steps_run;
    int interrupted;
    const char *analysis_json; /* body of "analysis" (an object), or NULL for {} */
} RunRecord;

int record_write_summary(const Sim *s, const TimestepReport *tr, const RunRecord *rec, const char *dir);
int record_write_breaks(const Sim *s, const char *dir);
/* Counts of grains with a non-finite state and of grains outside the domain. */
void record_health(const Sim *s, int *nonfinite, int *outside);
/* Names of the effects switched on, as a JSON array body ("gravity", ...). */
void record_effects(const Params *p, char *buf, size_t len);

#endif
