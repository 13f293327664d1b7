/* builder.h -- assembling a scene: grains and bonds by temporary ids, then
 * ordered for the engine (mobile grains first, by x then y, fixed ones last)
 * and copied into a Sim.  Every scene (the PST, the virtual laboratory rigs)
 * is made through it, so ordering and bond bookkeeping live in one place.
 */
#ifndef SNOWDEM_BUILDER_H
#define SNOWDEM_BUILDER_H

#include "core/sim.h"

typedef struct {
    int n, cap;
    double *x, *y, *r, *rho;
    uint8_t *layer, *fixed;
    int nb, cap_b;
    int *bi, *bj;
    uint8_t *bkind;
    int *rank;              /* after commit: engine index of builder grain k */
} Builder;

void builder_init(Builder *b);
void builder_free(Builder *b);
int builder_grain(Builder *b, double x, double y, double r, double rho, int layer, int fixed);
void builder_bond(Builder *b, int a, int c, int kind);
/* Order, copy into s->g and s->b (bond kinds must already be in s->b.kp). */
void builder_commit(Builder *b, Sim *s, const int breakable[N_BOND_KINDS]);

#endif
