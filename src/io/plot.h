/* plot.h -- calling the gnuplot scripts in plots/ (found beside the binary:
 * bin/../plots).  A failed plot is a warning in DIR/plots.log, never an error
 * of the run. */
#ifndef SNOWDEM_PLOT_H
#define SNOWDEM_PLOT_H

/* gnuplot -e "dir='DIR'; VARS" plots/SCRIPT; vars may be "" (no quotes inside
 * values other than single quotes).  Returns 0 on success. */
int plot_run(const char *dir, const char *vars, const char *script);

#endif
