/* summary.h -- the summary writer: the results of the in-situ analyses at
 * the end of a run (insitu.h sampled them), written as the members of
 * summary.json's "analysis" object and as the result files crack_speed.csv
 * and crack_tip.csv.  The crack analysis reads DIR/markers.csv back (it must
 * be complete: the run streams it), so the run's memory stays flat. */
#ifndef SNOWDEM_SUMMARY_H
#define SNOWDEM_SUMMARY_H

#include <jansson.h>

#include "analysis/insitu.h"
#include "core/sim.h"

/* The analyses' results: CSV files in dir, and the members of the
 * "analysis" object added to json. */
void summary_analysis(Insitu *a, const Sim *s, const char *dir, json_t *json);

#endif
