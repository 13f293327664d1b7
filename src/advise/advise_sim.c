/* advise_sim.c -- owns pst advise --simulate: the user's test run, with the
 * weak layer found for the measured cut length by trial runs.
 *
 * Each trial is `pst run BASE` (the table's base scene: the saw at its field
 * speed, pulled out at the onset, the run ended once its outcome settles) of
 * the user's slab in the user's column, with the saw stopped 0.15 m past r_c:
 * a trial whose crack ran on its own before that gives a_c, one without
 * shows a_c > r_c + 0.15 m.  The strength K = sigma_c^WL / (rho g D cos psi)
 * is searched as a_c(K) rises with it: from the table's K at r_c when the
 * table covers the point (else 1.5), by factors of 1.3 until r_c is
 * bracketed, then by regula falsi in a_c (a geometric mean while the upper
 * end has no a_c), until a trial's a_c is within 1 cm of r_c, the bracket is
 * 1 % wide, or 8 trials ran.  The trial with a_c nearest r_c answers with
 * its own outcome in the user's column; its certainty is 1 when the trials
 * around r_c agree with it, 1/2 when they do not.
 *
 * Not `pst calibrate critical-length`: its trials saw to L/2 and need a run
 * of their own for the outcome; here the trial is the answer.
 */
#include "advise/advise_internal.h"

#include "core/error.h"
#include "core/params.h"
#include "core/snow.h"
#include "io/jsonio.h"
#include "io/outdir.h"
#include "io/outputs.h"
#include "run/record.h"
#include "sweep/sweep.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#define PATHLEN 4096
#define SIM_PAST_CUT 0.15     /* m: the trial's saw stops this far past r_c */
#define SIM_TOL_AC 0.01       /* m */
#define SIM_TOL_K 0.01        /* relative bracket width */
#define SIM_MAX_TRIALS 8
#define SIM_STEP 1.3          /* bracketing factor on K */
#define SIM_NONE_WAIT 0.3     /* s after the saw stops: a late onset (outcome.h waits 0.2 s) */

static const char *g_program; /* NULL: /proc/self/exe */

void advise_set_program(const char *pst) { g_program = pst; }

typedef struct {
    double K, a_c;             /* a_c NaN: no crack ran by the saw's stop */
    int outcome;
    double l_star, arrest, speed, sigma_c;
    char dir[PATHLEN + 32];
} Trial;

/* ---- one trial run -------------------------------------------------------- */

static int decode_status(int w)
{
    if (WIFEXITED(w)) return WEXITSTATUS(w);
    if (WIFSIGNALED(w)) return 128 + WTERMSIG(w);
    return -1;
}

/* `pst run BASE --out DIR --threads N --quiet --set ...` as a child, its
 * stdout joined to our stderr (a --json answer stays one object). */
static int run_child(const char *pst, const char *base, const char *dir, int threads, char set[][96], int n_set)
{
    char th[16];
    snprintf(th, sizeof th, "%d", threads);
    const char *argv[16 + 2 * 16];
    int n = 0;
    argv[n++] = pst;
    argv[n++] = "run";
    argv[n++] = base;
    argv[n++] = "--out";
    argv[n++] = dir;
    argv[n++] = "--threads";
    argv[n++] = th;
    argv[n++] = "--quiet";
    for (int k = 0; k < n_set && k < 16; k++) {
        argv[n++] = "--set";
        argv[n++] = set[k];
    }
    argv[n] = NULL;
    fflush(NULL);
    pid_t pid = fork();
    if (pid < 0) return 127;
    if (pid == 0) {
        dup2(2, 1);
        execv(pst, (char *const *)argv);
        fprintf(stderr, "pst advise: cannot execute '%s': %s\n", pst, strerror(errno));
        _exit(DEM_EXIT_NOEXEC);
    }
    int w;
    while (waitpid(pid, &w, 0) < 0)
        if (errno != EINTR) return 127;
    return decode_status(w);
}

/* The --set list of a trial at strength K: the slab from density (Eqs. 5-6),
 * the column, the saw's stop and the end of the run. */
static int trial_sets(const AdviseQuestion *q, const Params *base, double K, char set[][96])
{
    const double q_n = snow_slab_load(q->density_kg_m3, q->thickness_m, snow_rad(q->slope_deg));
    const double stop = fmin(q->cut_length_m + SIM_PAST_CUT, q->column_length_m - base->analysis_onset_gap);
    int n = adv_question_sets(q, set);
    adv_set_num(set[n++], PARAM_KEY(weak_layer, compressive_strength), K * q_n);
    adv_set_num(set[n++], "saw.stop_x", stop);
    adv_set_num(set[n++], "run.t_end", (stop - base->saw_start_x) / base->saw_speed + SIM_NONE_WAIT);
    return n;
}

/* A trial's answers from DIR/summary.json. */
static int read_trial(Trial *t, char *err, size_t len)
{
    char path[PATHLEN + 16], outcome[16];
    snprintf(path, sizeof path, "%s/summary.json", t->dir);
    json_t *doc = record_read_summary(path, err, len);
    if (!doc) return 1;
    const int bad = out_string(doc, O_analysis_outcome, outcome, sizeof outcome, path, err, len) ||
                    out_number(doc, O_analysis_critical_length_m, &t->a_c, path, err, len) ||
                    out_number(doc, O_analysis_propagation_distance_m, &t->l_star, path, err, len) ||
                    out_number(doc, O_analysis_arrest_distance_m, &t->arrest, path, err, len) ||
                    out_number(doc, O_analysis_crack_speed_wl_front_mps, &t->speed, path, err, len);
    json_decref(doc);
    if (bad) return 1;
    t->outcome = outcome_from_name(outcome);
    return 0;
}

static int run_trial(const char *pst, const char *base_path, const Params *base, const AdviseQuestion *q,
                     const char *dir, int threads, int k, double K, Trial *t)
{
    char set[16][96], err[2048];
    memset(t, 0, sizeof *t);
    t->K = K;
    t->sigma_c = snow_wl_strength(K, q->density_kg_m3, q->thickness_m, snow_rad(q->slope_deg));
    snprintf(t->dir, sizeof t->dir, "%s/trial-%d", dir, k);
    const int n = trial_sets(q, base, K, set);
    fprintf(stderr, "pst advise: trial %d: sigma_c^WL = %.0f Pa (K = %.4g) -> %s\n", k, t->sigma_c, K, t->dir);
    const int status = run_child(pst, base_path, t->dir, threads, set, n);
    if (status == DEM_EXIT_BADINPUT) {
        fprintf(stderr, "pst: error: the point is outside what a scene allows (message of pst run above)\n");
        return DEM_EXIT_BADINPUT;
    }
    if (status != 0) {
        fprintf(stderr, "pst: error: pst run failed with exit status %d (%s)\n", status, t->dir);
        return DEM_EXIT_RUNTIME;
    }
    if (read_trial(t, err, sizeof err)) {
        fprintf(stderr, "pst: error: %s\n", err);
        return DEM_EXIT_RUNTIME;
    }
    fprintf(stderr, "pst advise: trial %d: a_c = %.3f m, %s\n", k, t->a_c, outcome_name(t->outcome));
    return 0;
}

/* ---- the search ----------------------------------------------------------- */

/* The next K from the bracket [lo, hi] (NULL ends missing). */
static double next_k(const Trial *lo, const Trial *hi, double rc)
{
    if (!lo) return hi->K / SIM_STEP;
    if (!hi) return lo->K * SIM_STEP;
    if (isnan(hi->a_c) || !(hi->a_c > lo->a_c)) return sqrt(lo->K * hi->K);
    const double f = (rc - lo->a_c) / (hi->a_c - lo->a_c);
    return lo->K + fmin(0.9, fmax(0.1, f)) * (hi->K - lo->K); /* kept inside: a_c(K) is a staircase */
}

/* The first K: the table's at r_c when it answers, else 1.5 (a layer half as
 * strong again as its load: a_c of some 0.1 m on the default slab). */
static double first_k(const AdviseTable *t, const AdviseQuestion *q)
{
    char err[2048];
    Advice a;
    if (t && advise_query(t, q, &a, err, sizeof err) == 0) return a.strength_over_load;
    return 1.5;
}

static void answer_of(const Trial *best, const Trial *lo, const Trial *hi, const AdviseQuestion *q, Advice *a)
{
    memset(a, 0, sizeof *a);
    a->q = *q;
    a->outcome = best->outcome;
    a->l_star_m = best->l_star;
    a->arrest_m = best->arrest;
    a->crack_speed_mps = best->speed;
    a->strength_over_load = best->K;
    a->wl_compressive_strength_pa = best->sigma_c;
    a->longer_column_m = NAN;
    const int agree = (!lo || lo->outcome == best->outcome) && (!hi || hi->outcome == best->outcome);
    a->certainty = agree ? 1.0 : 0.5;
    a->weight_of[best->outcome] = a->certainty;
    if (!agree) {
        const Trial *other = lo && lo->outcome != best->outcome ? lo : hi;
        a->weight_of[other->outcome] += 0.5;
    }
}

static int find_self(char *buf, size_t n)
{
    ssize_t k = readlink("/proc/self/exe", buf, n - 1);
    if (k < 0) return 1;
    buf[k] = '\0';
    return 0;
}

int advise_simulate(const AdviseQuestion *q, const AdviseTable *t, const char *out_dir, int threads, int test,
                    Advice *a, AdviseSource *src)
{
    static char self[PATHLEN], dir[PATHLEN], base_path[1024];
    char err[2048];
    const char *pst = g_program;
    if (!pst) {
        if (find_self(self, sizeof self)) return fprintf(stderr, "pst: error: --simulate: cannot find this program\n"), DEM_EXIT_BADINPUT;
        pst = self;
    }
    snprintf(base_path, sizeof base_path, "%s", t && t->base[0] ? t->base : ADVISE_DEFAULT_BASE);
    static Params base;
    params_defaults(&base);
    if (params_read_file(&base, base_path, err, sizeof err)) return fprintf(stderr, "pst: error: %s\n", err), DEM_EXIT_BADINPUT;
    if (!(q->cut_length_m < q->column_length_m - base.analysis_onset_gap))
        return fprintf(stderr, "pst: error: --cut-length %g m: the cut must end at least %g m (analysis.onset_gap) before "
                       "the column's end (%g m)\n", q->cut_length_m, base.analysis_onset_gap, q->column_length_m),
               DEM_EXIT_BADINPUT;
    if (out_dir) snprintf(dir, sizeof dir, "%s", out_dir);
    else snprintf(dir, sizeof dir, "runs/advise/rho%g-D%g-psi%g-rc%g-L%g%s%.0d", q->density_kg_m3, q->thickness_m,
                  q->slope_deg, q->cut_length_m, q->column_length_m, test ? "-test" : "", test);
    char why[1024];
    if (outdir_check(dir, OUTDIR_SIMULATION, why, sizeof why))
        return fprintf(stderr, "pst: error: %s\n", why), DEM_EXIT_BADINPUT;
    static Trial trial[SIM_MAX_TRIALS];
    const Trial *lo = NULL, *hi = NULL, *best = NULL;
    double K = first_k(t, q);
    int n = 0;
    for (; n < SIM_MAX_TRIALS; n++) {
        const int st = run_trial(pst, base_path, &base, q, dir, threads, n, K, &trial[n]);
        if (st) return st;
        const Trial *tr = &trial[n];
        if (!best || (isfinite(tr->a_c) && !(fabs(tr->a_c - q->cut_length_m) >= fabs(best->a_c - q->cut_length_m)))) best = tr;
        if (isfinite(tr->a_c) && tr->a_c <= q->cut_length_m) lo = !lo || tr->K > lo->K ? tr : lo;
        else hi = !hi || tr->K < hi->K ? tr : hi;
        if (isfinite(tr->a_c) && fabs(tr->a_c - q->cut_length_m) <= SIM_TOL_AC) break;
        if (lo && hi && hi->K / lo->K - 1.0 <= SIM_TOL_K) break;
        K = next_k(lo, hi, q->cut_length_m);
    }
    if (!best || !isfinite(best->a_c)) {
        fprintf(stderr, "pst: error: --cut-length %g m: no trial strength gave a crack that ran on its own (the weakest, "
                "K = %.3g, none within %g m): a cut length the simulation does not reach\n", q->cut_length_m,
                lo ? lo->K : hi->K, SIM_PAST_CUT);
        return DEM_EXIT_BADINPUT;
    }
    answer_of(best, lo, hi, q, a);
    memset(src, 0, sizeof *src);
    src->run_dir = best->dir;
    src->trials = n < SIM_MAX_TRIALS ? n + 1 : n;
    const Trial *b[2] = {lo ? lo : best, hi ? hi : best};
    for (int j = 0; j < 2; j++) {
        src->bracket_k[j] = b[j]->K;
        src->bracket_ac[j] = b[j]->a_c;
        src->bracket_outcome[j] = b[j]->outcome;
    }
    return 0;
}
