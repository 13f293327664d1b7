/* advise_cli.c -- owns the `pst advise` command line: options, the answer from
 * the table, and --simulate (a child `pst run` of the point, read back from
 * its summary.json). */
#include "advise_internal.h"

#include "cli.h"
#include "error.h"
#include "jsonio.h"
#include "record.h"
#include "sim.h"
#include "sweep.h"
#include "text.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#define DEFAULT_TABLE "params/advise/arrest_table.csv"
#define DEFAULT_BASE "params/advise/base.ini"
#define REGIME_SWEEP "params/sweeps/regime_psi0.ini" /* builds the table: its K when there is no table */
#define PATHLEN 4096

/* ---- the command line: options -------------------------------------------- */

typedef struct {
    double rho, D, psi;         /* kg/m^3, m, deg */
    int have_rho, have_D;
    const char *table;          /* NULL: DEFAULT_TABLE */
    int json, simulate;
    double column_length_m;     /* --simulate: NaN keeps the base scene's */
    const char *out;            /* --simulate: NULL gives runs/advise/... */
    int threads;
    int help;
} Cli;

static void usage(FILE *f)
{
    fprintf(f,
            "usage: pst advise --density RHO --thickness D [--slope PSI] [--table FILE] [--json]\n"
            "                  [--simulate [--column-length L] [--out DIR] [--threads N]]\n\n"
            "Will a propagation saw test on this slab show fracture arrest (SF: the slab breaks at\n"
            "l*) or run to the end (END), and which column length shows it?  RHO in kg/m^3, D in m,\n"
            "PSI in deg (default 0).  Answered from a table of simulated PSTs (default\n"
            DEFAULT_TABLE ", made by `make advise-table`; format in params/advise/README.md),\n"
            "interpolated inside the table and never extrapolated.  --simulate runs `pst run` at the\n"
            "point instead, with the table's convention (base scene, E and sigma_t from density,\n"
            "sigma_c^WL = K rho g D cos psi); an END without --column-length is rerun once at twice the\n"
            "column length.  Exit status: 0 answered, 2 bad input, 3 run-time failure.\n");
}

static int parse_real(const char *option, const char *text, const char *unit, double *x, char *err, size_t len)
{
    char *end;
    *x = strtod(text, &end);
    if (end == text || *end || !isfinite(*x)) return cli_fail(err, len, "%s %s: not a number (%s)", option, text, unit);
    return 0;
}

static int parse_threads(const char *text, int *threads, char *err, size_t len)
{
    char *end;
    long v = strtol(text, &end, 10);
    if (end == text || *end || v < 1 || v > 256) return cli_fail(err, len, "--threads %s: allowed 1 .. 256", text);
    *threads = (int)v;
    return 0;
}

enum { O_JSON = 256, O_SIMULATE, O_DENSITY, O_THICKNESS, O_SLOPE, O_COLUMN, O_TABLE, O_OUT, O_THREADS };

static const struct option OPTIONS[] = {
    {"help", no_argument, NULL, CLI_HELP},          {"json", no_argument, NULL, O_JSON},
    {"simulate", no_argument, NULL, O_SIMULATE},    {"density", required_argument, NULL, O_DENSITY},
    {"thickness", required_argument, NULL, O_THICKNESS}, {"slope", required_argument, NULL, O_SLOPE},
    {"column-length", required_argument, NULL, O_COLUMN}, {"table", required_argument, NULL, O_TABLE},
    {"out", required_argument, NULL, O_OUT},        {"threads", required_argument, NULL, O_THREADS},
    {NULL, 0, NULL, 0}};

/* One option (id) with its value v. */
static int parse_option(Cli *c, int id, const char *v, char *err, size_t len)
{
    switch (id) {
    case CLI_HELP: c->help = 1; return 0;
    case O_JSON: c->json = 1; return 0;
    case O_SIMULATE: c->simulate = 1; return 0;
    case O_DENSITY: c->have_rho = 1; return parse_real("--density", v, "kg/m^3", &c->rho, err, len);
    case O_THICKNESS: c->have_D = 1; return parse_real("--thickness", v, "m", &c->D, err, len);
    case O_SLOPE: return parse_real("--slope", v, "deg", &c->psi, err, len);
    case O_COLUMN:
        if (parse_real("--column-length", v, "m", &c->column_length_m, err, len)) return 1;
        if (!(c->column_length_m > 0.0)) return cli_fail(err, len, "--column-length %s: must be > 0 m", v);
        return 0;
    case O_TABLE: c->table = v; return 0;
    case O_OUT: c->out = v; return 0;
    case O_THREADS: return parse_threads(v, &c->threads, err, len);
    }
    return cli_fail(err, len, "unknown option (see pst advise --help)");
}

/* Options from argv[2] on (argv[1] == "advise"). */
static int parse_cli(int argc, char **argv, Cli *c, char *err, size_t len)
{
    memset(c, 0, sizeof *c);
    c->column_length_m = NAN;
    c->threads = 1;
    int have_sim_only = 0;
    CliParser cp;
    cli_begin(&cp, argc, argv, 2, OPTIONS, "pst advise --help");
    for (int id; (id = cli_next(&cp, err, len)) != CLI_END;) {
        if (id == CLI_ERROR) return 1;
        if (id == CLI_POSITIONAL) return cli_fail(err, len, "unexpected argument '%s' (see pst advise --help)", cp.arg);
        have_sim_only |= id == O_COLUMN || id == O_OUT || id == O_THREADS;
        if (parse_option(c, id, cp.arg, err, len)) return 1;
    }
    if (c->help) return 0;
    if (!c->have_rho || !c->have_D)
        return cli_fail(err, len, "pst advise needs --density RHO (kg/m^3) and --thickness D (m) (see pst advise --help)");
    if (have_sim_only && !c->simulate)
        return cli_fail(err, len, "--column-length, --out and --threads belong to --simulate (the table needs no run)");
    return 0;
}

/* ---- the table answer ----------------------------------------------------- */

static int bad_input(const char *msg)
{
    fprintf(stderr, "pst: error: %s\n", msg);
    return DEM_EXIT_BADINPUT;
}

static int file_exists(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0;
}

static int read_table(const Cli *c, AdviseTable *t, char *err, size_t len)
{
    if (!c->table && !file_exists(DEFAULT_TABLE))
        return cli_fail(err, len, "%s: no advise table here: generate it with `make advise-table` (from the repository "
                    "root), or give --table FILE, or use --simulate", DEFAULT_TABLE);
    return advise_table_read(c->table ? c->table : DEFAULT_TABLE, t, err, len);
}

static void print_answer(FILE *out, const Cli *c, const Advice *a, const AdviseSource *src)
{
    if (c->json) advise_print_json(out, a, src);
    else advise_print_text(out, a, src);
}

static int answer_from_table(const Cli *c, FILE *out)
{
    char err[2048];
    AdviseTable t;
    Advice a;
    if (read_table(c, &t, err, sizeof err)) return bad_input(err);
    int bad = advise_query(&t, c->rho, c->D, c->psi, &a, err, sizeof err);
    if (!bad) {
        AdviseSource src = { &t, NULL, NAN, 0 };
        print_answer(out, c, &a, &src);
    }
    advise_table_free(&t);
    return bad ? bad_input(err) : 0;
}

/* ---- --simulate ----------------------------------------------------------- */

/* The table's convention: base scene and K (defaults without a table). */
typedef struct {
    char base[1024];
    double K;                   /* sigma_c^WL / (rho g D cos psi) */
} Convention;

static int read_convention(const Cli *c, Convention *cv, char *err, size_t len)
{
    snprintf(cv->base, sizeof cv->base, "%s", DEFAULT_BASE);
    if (!c->table && !file_exists(DEFAULT_TABLE)) {
        /* no table: the convention of the sweep that would build it, not a copy of its K */
        static Sweep sw;
        if (sweep_parse(&sw, REGIME_SWEEP, NULL, err, len)) return 1;
        cv->K = sw.wl_strength_over_load;
        return 0;
    }
    AdviseTable t;
    if (read_table(c, &t, err, len)) return 1;
    if (t.base[0]) snprintf(cv->base, sizeof cv->base, "%s", t.base);
    if (isfinite(t.wl_strength_over_load)) cv->K = t.wl_strength_over_load;
    advise_table_free(&t);
    return 0;
}

static void set_arg(char *buf, size_t n, const char *key, double x)
{
    char v[40];
    format_exact(v, sizeof v, x);
    snprintf(buf, n, "%s=%s", key, v);
}

/* The --set list of one point: slab and WL from the table's convention,
 * the column length L (m) when given (NaN: the base scene's).  Returns the
 * number of entries. */
#define N_SETS 7
static int point_sets(const Cli *c, const Convention *cv, double L, char set[N_SETS][96])
{
    set_arg(set[0], 96, "slab.density", c->rho);
    set_arg(set[1], 96, "slab.thickness", c->D);
    set_arg(set[2], 96, "geometry.slope_deg", c->psi);
    set_arg(set[3], 96, "slab.youngs_modulus", sweep_youngs_from_density(c->rho));
    set_arg(set[4], 96, "slab.tensile_strength", sweep_tensile_from_density(c->rho));
    set_arg(set[5], 96, "weak_layer.compressive_strength", sweep_wl_strength_over_load(cv->K, c->rho, c->D, c->psi));
    if (isnan(L)) return N_SETS - 1;
    set_arg(set[6], 96, "geometry.column_length", L);
    return N_SETS;
}

static int decode_status(int w)
{
    if (WIFEXITED(w)) return WEXITSTATUS(w);
    if (WIFSIGNALED(w)) return 128 + WTERMSIG(w);
    return -1;
}

/* `pst run BASE --out DIR ...` as a child; its stdout joins our stderr so
 * that --json output stays one object, its error messages reach the user.
 * Returns its exit status (127: could not be started). */
static int run_child(const char *pst, const Convention *cv, const char *dir, const Cli *c, double L)
{
    char set[N_SETS][96], threads[16];
    int n_sets = point_sets(c, cv, L, set);
    snprintf(threads, sizeof threads, "%d", c->threads);
    const char *argv[10 + 2 * N_SETS];
    int n = 0;
    argv[n++] = pst;
    argv[n++] = "run";
    argv[n++] = cv->base;
    argv[n++] = "--out";
    argv[n++] = dir;
    argv[n++] = "--threads";
    argv[n++] = threads;
    argv[n++] = "--quiet";
    for (int k = 0; k < n_sets; k++) {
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
        _exit(127);
    }
    int w;
    while (waitpid(pid, &w, 0) < 0)
        if (errno != EINTR) return 127;
    return decode_status(w);
}

/* The answer of one run from DIR/summary.json; L_m is that run's column. */
static int advice_from_run(const char *dir, const Cli *c, Advice *a, double *L_m, char *err, size_t len)
{
    char path[PATHLEN + 16], outcome[16];
    snprintf(path, sizeof path, "%s/summary.json", dir);
    json_t *doc = record_read_summary(path, err, len);
    if (!doc) return DEM_EXIT_BADINPUT;
    memset(a, 0, sizeof *a);
    a->density_kg_m3 = c->rho;
    a->thickness_m = c->D;
    a->slope_deg = c->psi;
    /* the table's speed is the weak-layer front's (robust, docs/ACCURACY.md): the same here */
    const int bad = ji_string(doc, "analysis.outcome", outcome, sizeof outcome, path, err, len) ||
                    ji_number(doc, "analysis.propagation_distance_m", 0, &a->l_star_m, path, err, len) ||
                    ji_number(doc, "analysis.crack_speed_wl_front_mps", 0, &a->crack_speed_mps, path, err, len) ||
                    ji_number(doc, "analysis.critical_length_m", 0, &a->critical_length_m, path, err, len) ||
                    ji_number(doc, "geometry.column_length_m", 0, L_m, path, err, len);
    json_decref(doc);
    if (bad) return DEM_EXIT_BADINPUT;
    a->recommended_column_length_m = a->longer_than_m = NAN;
    if (!strcmp(outcome, "SF") && a->l_star_m > 0.0) {
        a->regime = ADVISE_SF;
        a->min_column_length_m = a->l_star_m;
        a->recommended_column_length_m = advise_recommended_column_length(a->l_star_m);
    } else if (!strcmp(outcome, "END")) {
        a->regime = ADVISE_END;
        a->l_star_m = NAN;
        a->min_column_length_m = a->longer_than_m = *L_m;
    } else {
        cli_fail(err, len, "%s: analysis.outcome '%s' with l* = %g m is neither SF nor END (is analysis.arrest "
                 "on in the base scene?)", path, outcome, a->l_star_m);
        return DEM_EXIT_RUNTIME;
    }
    return 0;
}

/* One run at column L (NaN: the base's) into dir, and its answer. */
static int simulate_once(const char *pst, const Convention *cv, const Cli *c, const char *dir, double L,
                         Advice *a, double *L_run)
{
    char err[2048];
    fprintf(stderr, "pst advise: simulating density %g kg/m^3, thickness %g m, slope %g deg", c->rho, c->D, c->psi);
    if (!isnan(L)) fprintf(stderr, ", column %g m", L);
    fprintf(stderr, " (%s -> %s; about half a minute for a 3 m column on one thread)\n", cv->base, dir);
    int status = run_child(pst, cv, dir, c, L);
    if (status == DEM_EXIT_BADINPUT) {
        fprintf(stderr, "pst: error: the point is outside what a scene allows (message of pst run above)\n");
        return DEM_EXIT_BADINPUT;
    }
    if (status != 0) {
        fprintf(stderr, "pst: error: pst run failed with exit status %d (%s)\n", status, dir);
        return DEM_EXIT_RUNTIME;
    }
    const int st = advice_from_run(dir, c, a, L_run, err, sizeof err);
    if (st) fprintf(stderr, "pst: error: %s\n", err);
    return st;
}

static int find_self(char *buf, size_t n)
{
    ssize_t k = readlink("/proc/self/exe", buf, n - 1);
    if (k < 0) return 1;
    buf[k] = '\0';
    return 0;
}

static int answer_by_simulation(const Cli *c, FILE *out, const char *pst)
{
    char err[2048], self[PATHLEN], dir[PATHLEN], longer[PATHLEN + 8];
    Convention cv;
    if (read_convention(c, &cv, err, sizeof err)) return bad_input(err);
    if (!pst) {
        if (find_self(self, sizeof self)) return bad_input("--simulate: cannot find this program (/proc/self/exe)");
        pst = self;
    }
    if (c->out) snprintf(dir, sizeof dir, "%s", c->out);
    else snprintf(dir, sizeof dir, "runs/advise/rho%g-D%g-psi%g", c->rho, c->D, c->psi);
    Advice a;
    double L_run;
    int status = simulate_once(pst, &cv, c, dir, c->column_length_m, &a, &L_run);
    AdviseSource src = { NULL, dir, L_run, 0 };
    if (!status && a.regime == ADVISE_END && isnan(c->column_length_m) && L_run > 0.0) {
        /* END says only "longer than L": one rerun at 2 L may show the arrest */
        snprintf(longer, sizeof longer, "%s-long", dir);
        status = simulate_once(pst, &cv, c, longer, 2.0 * L_run, &a, &L_run);
        src = (AdviseSource){ NULL, longer, L_run, 1 };
    }
    if (!status) print_answer(out, c, &a, &src);
    return status;
}

/* ---- entry points ---------------------------------------------------------- */

int advise_run(int argc, char **argv, FILE *out, const char *pst)
{
    char err[2048];
    Cli c;
    if (parse_cli(argc, argv, &c, err, sizeof err)) return bad_input(err);
    if (c.help) {
        usage(out);
        return 0;
    }
    return c.simulate ? answer_by_simulation(&c, out, pst) : answer_from_table(&c, out);
}

int advise_main(int argc, char **argv) { return advise_run(argc, argv, stdout, NULL); }
