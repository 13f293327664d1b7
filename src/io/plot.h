/* plot.h -- calling the gnuplot scripts in plots/ (found beside the binary:
 * bin/../plots).  A failed plot is a warning in DIR/plots.log, never an error
 * of the run.  Each script writes its figure as PNG and PDF (docs/GALLERY.md). */
#ifndef SNOWDEM_PLOT_H
#define SNOWDEM_PLOT_H

#include <jansson.h>
#include <stddef.h>

/* gnuplot -e "dir='DIR'; VARS" plots/SCRIPT; vars may be "" (no quotes inside
 * values other than single quotes).  Returns 0 on success. */
int plot_run(const char *dir, const char *vars, const char *script);

/* The gnuplot variables of a run's figures from summary.json's "analysis"
 * object (may be NULL) and the slab's tensile strength (Pa, inf: none):
 * sigma_t, outcome ('END', 'SF', 'ARR', 'NONE'), t_onset, a_c, l_star,
 * t_fracture, x_fracture, h_c, each only when the run measured it. */
void plot_vars_analysis(char *buf, size_t n, const json_t *analysis, double sigma_t);

#endif
