/* sorted.h -- sorted sets of doubles: the axes of a grid read from rows
 * (marker tracks, the advise table).  Comparisons are exact: a grid value is
 * found only if it is bit-for-bit one of the rows' values. */
#ifndef SNOWDEM_SORTED_H
#define SNOWDEM_SORTED_H

/* qsort/bsearch order of doubles (no NaN: callers pass finite values). */
int sorted_cmp_double(const void *a, const void *b);

/* The distinct finite values of v[0..n-1], ascending, malloc'd (at least one
 * slot); their count in *out_n. */
double *sorted_distinct(const double *v, int n, int *out_n);

/* Index of x in the ascending distinct values v[n], or -1. */
int sorted_index(const double *v, int n, double x);

#endif
