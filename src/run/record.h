/* record.h -- the run record: summary.json (parameters, derived constants,
 * time step, counts, timers, analysis results) and breaks.csv (one row per
 * bond breakage).  Both written atomically. */
#ifndef SNOWDEM_RECORD_H
#define SNOWDEM_RECORD_H

#include <jansson.h>

#include "core/sim.h"
#include "integrate/timestep.h"

typedef struct {
    const char *scene_path;
    double wall_time_s, settle_wall_s;
    long steps_run;
    int interrupted;
    json_t *analysis;       /* the "analysis" object (the in-situ analyses fill it), or NULL for {} */
} RunRecord;

int record_write_summary(const Sim *s, const TimestepReport *tr, const RunRecord *rec, const char *dir);
int record_write_breaks(const Sim *s, const char *dir);
/* summary.json read back (jsonio.h's strict parser), checked to be a run
 * record: an object with "program": "snowdem pst", an "analysis" object and,
 * if present, analysis.outcome "SF" or "END".  NULL with a message naming
 * the file (and line and column for a syntax error) otherwise. */
json_t *record_read_summary(const char *path, char *err, size_t len);
/* Counts of grains with a non-finite state and of grains outside the domain. */
void record_health(const Sim *s, int *nonfinite, int *outside);
/* Names of the effects switched on, as a JSON array body ("gravity", ...). */
void record_effects(const Params *p, char *buf, size_t len);

#endif
