/* advise_internal.h -- what the files of src/advise/ share, and only they.
 *
 * pst advise is split by concern (advise.h says what it answers):
 *   advise_table.c  the table reader and its grid
 *   advise_query.c  the query: bracketing, corners, multilinear weights, regime
 *   advise_print.c  the answer as text and as JSON
 *   advise_cli.c    the command line and the table answer
 *   advise_sim.c    --simulate: the weak layer found for r_c by trial runs, the answer of the best
 *   validate.c      pst validate: the table against a field data set
 */
#ifndef SNOWDEM_ADVISE_INTERNAL_H
#define SNOWDEM_ADVISE_INTERNAL_H

#include "advise.h"
#include "cli.h" /* cli_fail: a message, then 1 */

#include <stddef.h>

/* Index of slab (slope s, density i, thickness j) among the table's slabs;
 * its strengths are AdviseTable.point[cell * n_level + 0 .. n_level - 1]. */
static inline size_t adv_cell(const AdviseTable *t, int s, int i, int j) { return ((size_t)s * t->n_rho + i) * t->n_d + j; }
static inline const AdvisePoint *adv_strengths(const AdviseTable *t, size_t cell) { return &t->point[cell * (size_t)t->n_level]; }

#endif
