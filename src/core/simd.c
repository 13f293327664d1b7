/* simd.c -- which kernel path this process runs.  See simd.h. */
#include "core/simd.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *const NAMES[N_SIMD_PATHS] = {"scalar", "avx2", "avx512"};
static int chosen = -1;

const char *simd_path_name(int path) { return path >= 0 && path < N_SIMD_PATHS ? NAMES[path] : "?"; }

int simd_lanes(int path)
{
    static const int lanes[N_SIMD_PATHS] = {1, 4, 8};
    return path >= 0 && path < N_SIMD_PATHS ? lanes[path] : 1;
}

int simd_supported(int path)
{
    switch (path) {
    case SIMD_SCALAR: return 1;
#if SIMD_HAVE_X86
    case SIMD_AVX2:
        return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") && __builtin_cpu_supports("bmi2");
    case SIMD_AVX512:
        return simd_supported(SIMD_AVX2) && __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl")
               && __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512bw");
#endif
    default: return 0;
    }
}

static int widest(void)
{
    for (int p = N_SIMD_PATHS - 1; p > 0; p--)
        if (simd_supported(p)) return p;
    return SIMD_SCALAR;
}

int simd_path(void)
{
    if (chosen >= 0) return chosen;
    const char *env = getenv("SNOWDEM_SIMD");
    chosen = widest();
    if (env && *env && strcmp(env, "auto")) {
        int p = 0;
        while (p < N_SIMD_PATHS && strcmp(env, NAMES[p])) p++;
        if (p < N_SIMD_PATHS && simd_supported(p)) chosen = p;
        else fprintf(stderr, "pst: warning: SNOWDEM_SIMD=%s is not a path this CPU runs (scalar%s); using %s\n",
                     env, widest() >= SIMD_AVX512 ? ", avx2, avx512" : widest() >= SIMD_AVX2 ? ", avx2" : "",
                     NAMES[chosen]);
    }
    return chosen;
}

int simd_set_path(int path)
{
    if (!simd_supported(path)) return 0;
    chosen = path;
    return 1;
}
