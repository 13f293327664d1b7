/* variants.h -- a kernel specialised on three literal 0/1 flags:
 * STAGE_VARIANTS3(selector, kernel) defines the eight stage functions
 * kernel_abc(s) = kernel(s, a, b, c) and `StageFn selector(int a, int b, int c)`
 * returning the one for the flags a scene names.  The compiler specialises
 * each copy, so a flag that is off costs nothing inside the loop. */
#ifndef SNOWDEM_VARIANTS_H
#define SNOWDEM_VARIANTS_H

#include "core/sim.h"
#include "core/simd.h"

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

/* The same eight variants once per kernel path of simd.h: kernel(s, SIMD,
 * a, b, c) with SIMD = 0 for the scalar path, compiled with each path's
 * target attribute; the selector returns the variant of simd_path().  A
 * build without x86 vector paths runs the scalar one for all three. */
#define STAGE_VARIANT_P_(attr, kernel, path, simd, a, b, c) \
    attr static void kernel##_##path##_##a##b##c(Sim *s) { kernel(s, simd, a, b, c); }
#define STAGE_PATH_(attr, kernel, path, simd)                                                             \
    STAGE_VARIANT_P_(attr, kernel, path, simd, 0, 0, 0) STAGE_VARIANT_P_(attr, kernel, path, simd, 0, 0, 1) \
    STAGE_VARIANT_P_(attr, kernel, path, simd, 0, 1, 0) STAGE_VARIANT_P_(attr, kernel, path, simd, 0, 1, 1) \
    STAGE_VARIANT_P_(attr, kernel, path, simd, 1, 0, 0) STAGE_VARIANT_P_(attr, kernel, path, simd, 1, 0, 1) \
    STAGE_VARIANT_P_(attr, kernel, path, simd, 1, 1, 0) STAGE_VARIANT_P_(attr, kernel, path, simd, 1, 1, 1) \
    static const StageFn kernel##_##path[8] = {kernel##_##path##_000, kernel##_##path##_001, kernel##_##path##_010, \
                                               kernel##_##path##_011, kernel##_##path##_100, kernel##_##path##_101, \
                                               kernel##_##path##_110, kernel##_##path##_111};
#if SIMD_HAVE_X86
#define STAGE_PATHS_X86_(kernel) STAGE_PATH_(SIMD_TARGET_AVX2, kernel, avx2, 1) STAGE_PATH_(SIMD_TARGET_AVX512, kernel, avx512, 1)
#define STAGE_TABLES_(kernel) {kernel##_scalar, kernel##_avx2, kernel##_avx512}
#else
#define STAGE_PATHS_X86_(kernel)
#define STAGE_TABLES_(kernel) {kernel##_scalar, kernel##_scalar, kernel##_scalar}
#endif
#define STAGE_VARIANTS3_SIMD(selector, kernel)                                                    \
    STAGE_PATH_(, kernel, scalar, 0) STAGE_PATHS_X86_(kernel)     \
    StageFn selector(int a, int b, int c)                                                         \
    {                                                                                             \
        static const StageFn *const paths[N_SIMD_PATHS] = STAGE_TABLES_(kernel);                  \
        return paths[simd_path()][4 * (a != 0) + 2 * (b != 0) + (c != 0)];                        \
    }

/* A block of terms of a deterministic sum (grains.h, det_sum_blocks),
 * body(ctx, lo, hi, out, SIMD), compiled once per kernel path; `name` is the
 * TermsFn that runs the one of simd_path(). */
#define TERMS_PATH_(attr, body, name, path, simd) \
    attr static void name##_##path(const void *c, int lo, int hi, double *o) { body(c, lo, hi, o, simd); }
#if SIMD_HAVE_X86
#define TERMS_PATHS_X86_(body, name) TERMS_PATH_(SIMD_TARGET_AVX2, body, name, avx2, 1) TERMS_PATH_(SIMD_TARGET_AVX512, body, name, avx512, 1)
#define TERMS_TABLE_(name) {name##_scalar, name##_avx2, name##_avx512}
#else
#define TERMS_PATHS_X86_(body, name)
#define TERMS_TABLE_(name) {name##_scalar, name##_scalar, name##_scalar}
#endif
#define TERMS_PATHS(name, body)                                                                   \
    TERMS_PATH_(, body, name, scalar, 0) TERMS_PATHS_X86_(body, name)                             \
    static void name(const void *c, int lo, int hi, double *o)                                    \
    {                                                                                             \
        static void (*const paths[N_SIMD_PATHS])(const void *, int, int, double *) = TERMS_TABLE_(name); \
        paths[simd_path()](c, lo, hi, o);                                                         \
    }

#endif
