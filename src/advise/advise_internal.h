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

#include "advise/advise.h"
#include "core/cli.h" /* cli_fail: a message, then 1 */

#include <stddef.h>

/* Index of slab (slope s, density i, thickness j) among the table's slabs;
 * its strengths are AdviseTable.point[cell * n_level + 0 .. n_level - 1]. */
static inline size_t adv_cell(const AdviseTable *t, int s, int i, int j) { return ((size_t)s * t->n_rho + i) * t->n_d + j; }
static inline const AdvisePoint *adv_strengths(const AdviseTable *t, size_t cell) { return &t->point[cell * (size_t)t->n_level]; }

/* "key=value" into buf[96], the value as the shortest exact text. */
void adv_set_num(char *buf, const char *key, double x);
/* The --set entries of a question's slab, slope and column (density,
 * thickness, slope, E and sigma_t from density by Eqs. 5-6 (core/snow.h), column length);
 * returns their number, ADV_QUESTION_SETS. */
#define ADV_QUESTION_SETS 6
int adv_question_sets(const AdviseQuestion *q, char set[][96]);
/* Splits line at commas into at most max trimmed fields; -1 if more. */
int adv_split_fields(char *line, char **field, int max);

#endif
