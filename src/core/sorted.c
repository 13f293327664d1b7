/* sorted.c -- see sorted.h. */
#include "core/sorted.h"

#include <math.h>
#include <stdlib.h>

#include "core/error.h"

int sorted_cmp_double(const void *a, const void *b)
{
    const double u = *(const double *)a, v = *(const double *)b;
    return (u > v) - (u < v);
}

double *sorted_distinct(const double *v, int n, int *out_n)
{
    double *u = dem_malloc((size_t)(n > 0 ? n : 1) * sizeof *u);
    int k = 0;
    for (int i = 0; i < n; i++)
        if (isfinite(v[i])) u[k++] = v[i];
    qsort(u, (size_t)k, sizeof *u, sorted_cmp_double);
    int d = 0;
    for (int i = 0; i < k; i++)
        if (d == 0 || u[i] != u[d - 1]) u[d++] = u[i];
    *out_n = d;
    return u;
}

int sorted_index(const double *v, int n, double x)
{
    const double *hit = bsearch(&x, v, (size_t)n, sizeof *v, sorted_cmp_double);
    return hit ? (int)(hit - v) : -1;
}
