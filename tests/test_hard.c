/* test_hard.c -- the hard cases of params/hard/ stay numerically stable (issue #6).
 *
 * Each scene runs at reduced duration (settling 0.02 s, then 0.04 s with the
 * saw starting at the column's end, so that every case cuts, breaks or slides
 * within the test) at run.dt_factor 0.5, on one thread (set in main: the
 * cases are about stability; thread counts are test_determinism.c's).
 * Checked, for every case:
 *   - no NaN or Inf in any grain's state, and no grain outside the domain
 *     (record_health);
 *   - kinetic energy bounded, at every check (every 250 steps):
 *     KE <= E_mech(0) + W_gravity + W_saw, which holds when the dissipation
 *     is non-negative and the elastic energy too (energy.h), to 1 % of the work;
 *   - the energy balance closed within 1 % of the work done: at the end, and
 *     at every check within 1 % of the final work (early on the work done is
 *     tiny, and a relative error of it says nothing).  docs/MODEL.md section 14:
 *     the balance error is of first order in dt, 0.2 % at the default
 *     dt_factor 0.1, hence 1 % at 0.5 (measured: fast_saw -0.89 %, the others
 *     within 0.36 %); fast_saw, the worst, is also run at 0.1 against 0.2 %.
 * dt_beyond.ini must be refused before the run, with the bound in the
 * message.  `make test-hard` (tools/hard.sh) runs the same scenes in full.
 */
#include "testutil.h"

#include "integrate/energy.h"
#include "run/record.h"
#include "run/run.h"

#ifdef _OPENMP
#include <omp.h>
#endif

/* run.dt_factor of the stability runs, and the balance tolerance there:
 * 0.2 % at the default 0.1, first order in dt (docs/MODEL.md section 14) */
#define HARD_DT_FACTOR 0.5
#define HARD_BALANCE_TOL 0.01

typedef struct {
    double ke_excess_max;   /* max of KE - (E0 + W) over the checks (J) */
    double imbalance_max;   /* max |imbalance| over the checks (J) */
    int checks;
} Watch;

static int watch_after_step(Sim *s, void *ctx)
{
    Watch *w = ctx;
    if (s->step % 250) return 0;
    const EnergyReport e = energy_report(s);
    const double bound = s->energy.e0 + e.work_gravity + e.work_saw;
    if (e.kinetic - bound > w->ke_excess_max) w->ke_excess_max = e.kinetic - bound;
    const double imbalance = e.balance_error * (fabs(e.work_gravity) + fabs(e.work_saw));
    if (isfinite(imbalance) && fabs(imbalance) > w->imbalance_max) w->imbalance_max = fabs(imbalance);
    w->checks++;
    return 0;
}

static void load_case(Params *p, const char *name, double dt_factor)
{
    char path[512], err[1024];
    const char *root = getenv("SNOWDEM_ROOT");
    snprintf(path, sizeof path, "%s/params/hard/%s.ini", root ? root : ".", name);
    params_defaults(p);
    if (params_read_file(p, path, err, sizeof err)) fail_msg("%s", err);
    if (params_check(p, err, sizeof err)) fail_msg("%s", err);
    /* 0.5, five times the accuracy default: a coarser step is the harder test
     * of stability, and keeps `make test` short (dt_beyond keeps its 1.5) */
    if (p->run_dt_factor <= 1.0) p->run_dt_factor = dt_factor;
    p->run_settle_time = 0.02;
    p->run_t_end = 0.04;
    p->saw_start_x = -0.005;
    p->analysis_energy = 1;
}

static void run_case(const char *name, double dt_factor, double tol)
{
    static Sim s;
    memset(&s, 0, sizeof s);
    load_case(&s.p, name, dt_factor);
    TimestepReport tr;
    char err[1024];
    if (run_prepare(&s, &tr, err, sizeof err)) fail_msg("%s: %s", name, err);
    assert_int_equal(run_team_size(&s), 1);
    run_settle(&s);
    Watch w = {-INFINITY, 0.0, 0};
    RunHooks hooks = {NULL, watch_after_step, &w, NULL};
    run_until(&s, s.p.run_t_end, NULL, &hooks);
    int nonfinite, outside;
    record_health(&s, &nonfinite, &outside);
    const EnergyReport e = energy_report(&s);
    print_message("    %-14s dt_factor %.2g, %5d grains, %4d bonds broken: energy error %+.2e (largest imbalance %.2e J over %d checks), "
                  "W_g %.4g J, W_saw %.4g J, D %.4g J, KE - bound %.2e J\n",
                  name, dt_factor, s.g.n, s.b.n_broken[BOND_SLAB] + bonds_broken_weak_layer(&s.b), e.balance_error, w.imbalance_max, w.checks,
                  e.work_gravity, e.work_saw, e.dissipated, w.ke_excess_max);
    assert_int_equal(nonfinite, 0);
    assert_int_equal(outside, 0);
    assert_true(w.checks > 0);
    assert_true(isfinite(e.balance_error));
    assert_true(fabs(e.balance_error) < tol);
    const double work = fabs(e.work_gravity) + fabs(e.work_saw);
    assert_true(w.imbalance_max < tol * work);
    /* KE within the work done (a tolerance of 1 % of that work, as for the balance) */
    assert_true(w.ke_excess_max <= 0.01 * work);
    sim_free(&s);
}

#define HARD_CASE(name) \
    static void test_##name(void **state) { (void)state; run_case(#name, HARD_DT_FACTOR, HARD_BALANCE_TOL); }
HARD_CASE(stiff_light)
HARD_CASE(soft_heavy)
HARD_CASE(slope_45)
HARD_CASE(slope_60)
HARD_CASE(thick_slab)
HARD_CASE(thick_wl)
HARD_CASE(long_column)
HARD_CASE(no_strength)
HARD_CASE(weak_collapse)
HARD_CASE(fast_saw)

/* The worst case at the default step, against MODEL.md's 0.2 % (measured -0.17 %). */
static void test_fast_saw_default_dt(void **state)
{
    (void)state;
    run_case("fast_saw", 0.1, 0.002);
}

static void test_dt_beyond(void **state)
{
    (void)state;
    static Sim s;
    memset(&s, 0, sizeof s);
    load_case(&s.p, "dt_beyond", HARD_DT_FACTOR);
    TimestepReport tr;
    char err[1024] = "";
    assert_int_not_equal(run_prepare(&s, &tr, err, sizeof err), 0);
    tu_assert_contains(err, "run.dt_factor = 1.5");
    tu_assert_contains(err, "stable bound");
    tu_assert_contains(err, "dt_crit =");
    print_message("    dt_beyond refused: %s\n", err);
    sim_free(&s);
}

int main(void)
{
#ifdef _OPENMP
    omp_set_num_threads(1); /* see the top: every case on one thread, whatever the machine */
#endif
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_stiff_light), cmocka_unit_test(test_soft_heavy), cmocka_unit_test(test_slope_45),
        cmocka_unit_test(test_slope_60),    cmocka_unit_test(test_thick_slab), cmocka_unit_test(test_thick_wl),
        cmocka_unit_test(test_long_column), cmocka_unit_test(test_no_strength), cmocka_unit_test(test_weak_collapse),
        cmocka_unit_test(test_fast_saw),    cmocka_unit_test(test_fast_saw_default_dt),
        cmocka_unit_test(test_dt_beyond),
    };
    return cmocka_run_group_tests_name("hard cases", tests, NULL, NULL);
}
