/* variants.h -- a kernel specialised on three literal 0/1 flags (STYLE 12):
 * STAGE_VARIANTS3(selector, kernel) defines the eight stage functions
 * kernel_abc(s) = kernel(s, a, b, c) and `StageFn selector(int a, int b, int c)`
 * returning the one for the flags a scene names.  The compiler specialises
 * each copy, so a flag that is off costs nothing inside the loop. */
#ifndef SNOWDEM_VARIANTS_H
#define SNOWDEM_VARIANTS_H

#include "sim.h"

#define STAGE_VARIANT_(kernel, a, b, c) \
    static void kernel##_##a##b##c(Sim *s) { kernel(s, a, b, c); }
#define STAGE_VARIANTS3(selector, kernel)                                                          \
    STAGE_VARIANT_(kernel, 0, 0, 0) STAGE_VARIANT_(kernel, 0, 0, 1) STAGE_VARIANT_(kernel, 0, 1, 0) \
    STAGE_VARIANT_(kernel, 0, 1, 1) STAGE_VARIANT_(kernel, 1, 0, 0) STAGE_VARIANT_(kernel, 1, 0, 1) \
    STAGE_VARIANT_(kernel, 1, 1, 0) STAGE_VARIANT_(kernel, 1, 1, 1)                                 \
    StageFn selector(int a, int b, int c)                                                          \
    {                                                                                              \
        static const StageFn table[2][2][2] = {{{kernel##_000, kernel##_001}, {kernel##_010, kernel##_011}}, \
                                               {{kernel##_100, kernel##_101}, {kernel##_110, kernel##_111}}}; \
        return table[a != 0][b != 0][c != 0];                                                      \
    }

#endif
