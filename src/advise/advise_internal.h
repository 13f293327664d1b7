/* advise_internal.h -- what the files of src/advise/ share, and only they.
 *
 * pst advise is split by concern (advise.h says what it answers):
 *   advise_table.c  the table reader and its grid
 *   advise_query.c  the query: bracketing, corners, multilinear weights, regime
 *   advise_print.c  the answer as text and as JSON
 *   advise_cli.c    the command line, the table answer and --simulate
 */
#ifndef SNOWDEM_ADVISE_INTERNAL_H
#define SNOWDEM_ADVISE_INTERNAL_H

#include "advise.h"
#include "cli.h" /* cli_fail: a message, then 1 */

#include <stddef.h>

/* Index of grid point (slope s, density i, thickness j) in AdviseTable.point. */
static inline size_t adv_slot(const AdviseTable *t, int s, int i, int j) { return ((size_t)s * t->n_rho + i) * t->n_d + j; }
/* "SF", "END" or "BOUNDARY". */
const char *adv_regime_name(int regime);

#endif
