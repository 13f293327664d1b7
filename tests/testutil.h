/* testutil.h -- shared helpers for the cmocka unit tests.
 *
 * Owns: the headers cmocka needs, included in the order it requires them
 * (cmocka.h uses va_list, size_t, jmp_buf and uintptr_t without including
 * their headers), and small file helpers for tests that read input files.
 */
#ifndef SNOWDEM_TESTUTIL_H
#define SNOWDEM_TESTUTIL_H

#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#ifdef _OPENMP
#include <omp.h>
#endif

/* Peak memory bounds of children (the 100 MB of issue 21) are the build's:
 * under make test-asan the children carry ASan's redzones and shadow
 * memory, so the bound is TU_MEMORY_SCALE times larger there. */
#if defined(__SANITIZE_ADDRESS__)
#define TU_MEMORY_SCALE 4
#else
#define TU_MEMORY_SCALE 1
#endif

/* cmocka group setup: the tests of the group run on one thread (the suite
 * runs binaries side by side; tests/README.md). */
static inline int tu_setup_one_thread(void **state)
{
    (void)state;
#ifdef _OPENMP
    omp_set_num_threads(1);
#endif
    return 0;
}

/* Writes text to dir/name (replacing any old file) and returns the path,
 * malloc'd; the test frees it.  Any failure fails the current test. */
static inline char *tu_write_temp(const char *dir, const char *name, const char *text)
{
    size_t n = strlen(dir) + strlen(name) + 2;
    char *path = malloc(n);
    assert_non_null(path);
    snprintf(path, n, "%s/%s", dir, name);
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    assert_true(fputs(text, f) >= 0);
    assert_int_equal(fclose(f), 0);
    return path;
}

/* tu_write_temp of text with its first `from` replaced by `to` (the test
 * fails when text has no `from`): a variant of a good input file. */
static inline char *tu_write_variant(const char *dir, const char *name, const char *text, const char *from, const char *to)
{
    const char *at = strstr(text, from);
    if (!at) fail_msg("%s: '%s' not in the text it varies", name, from);
    const size_t n = strlen(text) + strlen(to) + 1;
    char *variant = malloc(n);
    assert_non_null(variant);
    snprintf(variant, n, "%.*s%s%s", (int)(at - text), text, to, at + strlen(from));
    char *path = tu_write_temp(dir, name, variant);
    free(variant);
    return path;
}

/* Fails the test, showing both strings, unless needle occurs in text. */
#define tu_assert_contains(text, needle) tu_assert_contains_((text), (needle), __FILE__, __LINE__)

static inline void tu_assert_contains_(const char *text, const char *needle, const char *file,
                                       int line)
{
    if (text && needle && strstr(text, needle)) return;
    print_error("'%s'\n    does not contain '%s'\n", text ? text : "(null)",
                needle ? needle : "(null)");
    _fail(file, line);
}


/* An expected failure: a documented figure the model misses today, kept in
 * the suite with the issue that will fix it.  While `holds` is false the test
 * is reported SKIPPED with the reason (tests/run_tests.sh counts it apart,
 * neither passed nor failed); once it holds the test fails, so that the mark
 * is removed and the figure tested again.  Use after printing the measured
 * value, e.g.
 *     tu_expected_failure(fabs(err) < 0.002, "issue 10", "a_c within 35 % of the in-run value"); */
#define tu_expected_failure(holds, issue, reason)                                                     \
    do {                                                                                             \
        if (holds) fail_msg("expected failure (%s: %s) now holds: remove the mark", (issue), (reason)); \
        print_message("    EXPECTED FAILURE, %s: %s\n", (issue), (reason));                         \
        skip();                                                                                      \
    } while (0)


/* ---- small simulations --------------------------------------------------------
 *
 * A scene for a unit test, in this order:
 *     static Sim s;  tu_sim_defaults(&s);      (quiet baseline, see below)
 *     s.p.<section_key> = ...;                 (adjust effects and materials)
 *     Builder bl; builder_init(&bl); builder_grain(&bl, ...); builder_bond(...);
 *     tu_sim_commit(&s, &bl, x0, x1, y0, y1);  (materials, commit, cells, saw)
 *     ... set velocities, change kp, ...
 *     tu_sim_start(&s, dt);                    (dt <= 0: 0.5 dt_crit; assemble, prime)
 *     step_once(&s) ...;  sim_free(&s);
 * Grain indices after the commit are re-ordered (mobile first, by x then y):
 * find grains with tu_grain_at.  step_once outside a parallel region runs
 * serially (the engine's loops are orphaned work-sharing constructs).
 */
#include <math.h>

#include "bond/bond.h"
#include "contact/contact.h"
#include "core/sim.h"
#include "engine/step.h"
#include "integrate/energy.h"
#include "integrate/integrate.h"
#include "integrate/timestep.h"
#include "neigh/neigh.h"
#include "scene/builder.h"
#include "scene/scene.h"
#include "wall/saw.h"

/* Zeroed Sim with the table defaults, then no gravity, no damping, no saw. */
static inline void tu_sim_defaults(Sim *s)
{
    memset(s, 0, sizeof *s);
    params_defaults(&s->p);
    s->p.effects_gravity = 0;
    s->p.effects_damping = 0;
    s->p.effects_saw = 0;
}

/* Which bond kinds are breakable, by the rule of the scenes (src/scene/pst.c):
 * bonds on, the kind's fracture effect on (slab_fracture for the slab kind,
 * wl_fracture for every weak-layer kind) and a finite strength. */
static inline void tu_breakable(const Sim *s, int breakable[N_BOND_KINDS])
{
    for (int k = 0; k < N_BOND_KINDS; k++)
        breakable[k] = s->p.effects_bonds && (k == BOND_SLAB ? s->p.effects_slab_fracture : s->p.effects_wl_fracture)
                       && !isinf(s->b.kp[k].sig_t);
}

/* Materials from s->p, builder committed (and freed; its bonds dropped when
 * effects.bonds is off, as the scenes do), cells and first contact list over
 * the box [x0,x1] x [y0,y1] (m), saw initialised. */
static inline void tu_sim_commit(Sim *s, Builder *bl, double x0, double x1, double y0, double y1)
{
    int breakable[N_BOND_KINDS];
    scene_set_materials(s);
    tu_breakable(s, breakable);
    if (!s->p.effects_bonds) bl->nb = 0;
    builder_commit(bl, s, breakable);
    builder_free(bl);
    scene_finish(s, x0, x1, y0, y1);
    saw_init(s);
}

/* Time step (dt <= 0: half the stable bound), stages, forces of the current state. */
static inline void tu_sim_start(Sim *s, double dt)
{
    s->dt_crit = timestep_bound(s).dt_crit;
    s->dt = dt > 0.0 ? dt : 0.5 * s->dt_crit;
    step_assemble(s, 0);
    step_prime(s);
}

/* Energy accounting from the current state on (after tu_sim_start): the
 * stages are re-assembled with the kernels that keep the dissipation. */
static inline void tu_energy_start(Sim *s)
{
    s->energy.on = 1;
    step_assemble(s, 0);
    step_prime(s);
    energy_begin(s);
}

/* Index of the grain whose centre is nearest to (x, y). */
static inline int tu_grain_at(const Sim *s, double x, double y)
{
    int best = -1;
    double d2best = INFINITY;
    for (int k = 0; k < s->g.n; k++) {
        double dx = s->g.x[k] - x, dy = s->g.y[k] - y, d2 = dx * dx + dy * dy;
        if (d2 < d2best) { d2best = d2; best = k; }
    }
    assert_true(best >= 0);
    return best;
}

/* Index of pair (a, b) in the contact list, or -1. */
static inline int tu_contact_of(const Sim *s, int a, int b)
{
    int i = a < b ? a : b, j = a < b ? b : a;
    for (int k = 0; k < s->c.n; k++)
        if (s->c.i[k] == i && s->c.j[k] == j) return k;
    return -1;
}

/* Index of the bond between a and b, or -1. */
static inline int tu_bond_of(const Sim *s, int a, int b)
{
    int i = a < b ? a : b, j = a < b ? b : a;
    for (int k = 0; k < s->b.n; k++)
        if (s->b.i[k] == i && s->b.j[k] == j) return k;
    return -1;
}

/* Prescribed kinematics for the next step_once: zeroing the stored forces
 * makes the first half kick a no-op, so the forces of that step are
 * evaluated at x + dt v with exactly the velocities set here. */
static inline void tu_prescribe(Sim *s, int q, double vx, double vy, double om)
{
    s->g.vx[q] = vx;
    s->g.vy[q] = vy;
    s->g.om[q] = om;
    s->g.fx[q] = s->g.fy[q] = s->g.tq[q] = 0.0;
}

/* ---- numbers ------------------------------------------------------------------ */

/* Fails unless |actual - expected| <= rel |expected| + abs, showing both. */
#define tu_assert_close(actual, expected, rel, abs) \
    tu_assert_close_((actual), (expected), (rel), (abs), #actual, __FILE__, __LINE__)

static inline void tu_assert_close_(double actual, double expected, double rel, double abs_tol,
                                    const char *what, const char *file, int line)
{
    double err = fabs(actual - expected);
    if (err <= rel * fabs(expected) + abs_tol) return;
    print_error("%s = %.17g, expected %.17g (error %.3g, relative %.3g; allowed rel %.3g + abs %.3g)\n",
                what, actual, expected, err, expected != 0.0 ? err / fabs(expected) : INFINITY, rel,
                abs_tol);
    _fail(file, line);
}

/* Deterministic uniform numbers in [0, 1) (64-bit LCG, Knuth's MMIX constants). */
static inline double tu_uniform(uint64_t *state)
{
    *state = *state * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(*state >> 11) * (1.0 / 9007199254740992.0);
}

#endif
