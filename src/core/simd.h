/* simd.h -- the instruction sets the pair kernels are compiled for, and the one a process uses.
 *
 * The bond and contact kernels (src/bond/bond.c, src/contact/contact.c) are
 * loops over pairs with no dependence between iterations.  Each is compiled
 * once per path of enum SimdPath:
 *   scalar  one pair at a time (`omp simd safelen(1)`: never vectorised), for
 *           the build's own target: the portable fallback;
 *   avx2    x86-64-v3's vector ISA, 4 doubles in ymm registers;
 *   avx512  x86-64-v4's, 8 doubles in zmm registers
 * (the last two in x86-64 GCC/clang builds only).  Without gathers (SSE,
 * NEON) GCC 12 does not vectorise these loops: the grain data of a pair is
 * read through its indices i and j.  simd_path() is the widest path this CPU
 * runs, unless the environment variable SNOWDEM_SIMD names one (scalar, avx2,
 * avx512, or auto).
 *
 * The kernel files are compiled with -fno-tree-sink (Makefile): GCC's sinking
 * pass otherwise moves a broken pair's arithmetic under `if (intact)`, which
 * the vectoriser then cannot convert back into selects.
 *
 * All paths give the same bits.  The kernels use only IEEE-754 +, -, *, /,
 * sqrt, fabs, compares and selects, each correctly rounded lane by lane;
 * -ffp-contract=off forbids fused multiply-adds on AVX2/AVX-512, nothing is
 * reassociated (no -ffast-math), and every reduction in them is of integers.
 * -fno-trapping-math lets the compiler evaluate both arms of a select (it
 * changes no value: traps are off anyway).  tests/test_determinism.c
 * (test_paths_and_team) compares the outputs and states of every path this
 * CPU runs bit for bit.
 */
#ifndef SNOWDEM_SIMD_H
#define SNOWDEM_SIMD_H

enum SimdPath { SIMD_SCALAR = 0, SIMD_AVX2 = 1, SIMD_AVX512 = 2, N_SIMD_PATHS = 3 };

/* The path of this process (chosen once: environment, else the widest the CPU runs). */
int simd_path(void);
/* 1 if this build and CPU can run the path. */
int simd_supported(int path);
/* Use this path from now on (tests); returns 0 and changes nothing if unsupported.
 * Stages are picked at step_assemble: call it before. */
int simd_set_path(int path);
const char *simd_path_name(int path);
/* Doubles per vector register of the path (1 for scalar). */
int simd_lanes(int path);

/* Function attributes that compile a kernel variant for each path. */
#if (defined(__GNUC__) || defined(__clang__)) && defined(__x86_64__)
#define SIMD_HAVE_X86 1
#define SIMD_TARGET_AVX2 __attribute__((target("avx2,fma,bmi,bmi2,lzcnt,movbe,f16c")))
#ifdef __clang__
#define SIMD_TARGET_AVX512 \
    __attribute__((target("avx2,fma,bmi,bmi2,lzcnt,movbe,f16c,avx512f,avx512vl,avx512dq,avx512bw,avx512cd"), \
                   min_vector_width(512)))
#else
#define SIMD_TARGET_AVX512 \
    __attribute__((target("avx2,fma,bmi,bmi2,lzcnt,movbe,f16c,avx512f,avx512vl,avx512dq,avx512bw,avx512cd,prefer-vector-width=512")))
#endif
#else
#define SIMD_HAVE_X86 0
#endif

/* Kernel helpers are inlined into every variant, whatever its target. */
#define SIMD_INLINE static inline __attribute__((always_inline))

/* for (int k = lo; k < hi; k++) { body }: one vector loop if SIMD (a literal
 * 1), else one element at a time (the scalar path: safelen(1) forbids the
 * vectoriser).  `clauses` are more omp simd clauses (a reduction), or empty. */
#define SIMD_PRAGMA_(x) _Pragma(#x)
#define SIMD_FOR(SIMD, k, lo, hi, clauses, ...)                                                  \
    do {                                                                                      \
        if (SIMD) {                                                                           \
            SIMD_PRAGMA_(omp simd clauses)                                                    \
            for (int k = (lo); k < (hi); k++) { __VA_ARGS__; }                                \
        } else {                                                                              \
            SIMD_PRAGMA_(omp simd safelen(1) clauses)                                         \
            for (int k = (lo); k < (hi); k++) { __VA_ARGS__; }                                \
        }                                                                                     \
    } while (0)

#endif
