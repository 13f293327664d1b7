/* advise_cli.c -- owns the `pst advise` command line: options, the questions
 * (from the options or from a CAAML profile's tests), and the answers from
 * the table or by simulation (advise_sim.c), printed with the observation
 * beside them when a profile gave one. */
#include "advise/advise_internal.h"

#include "core/cli.h"
#include "core/error.h"
#include "io/caaml.h"
#include "io/jsonio.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

/* ---- the command line: options -------------------------------------------- */

typedef struct {
    AdviseQuestion q;
    int have_rho, have_D, have_psi, have_rc, have_L;
    const char *table;          /* NULL: ADVISE_DEFAULT_TABLE */
    const char *caaml;          /* a CAAML v6 profile instead of the slab options */
    int test;                   /* --test N (1-based), 0: every PST of the profile */
    int json, simulate;
    const char *out;            /* --simulate: NULL gives runs/advise/... */
    int threads;
    int help;
} Cli;

static void usage(FILE *f)
{
    fprintf(f,
            "usage: pst advise --density RHO --thickness D [--slope PSI] --cut-length RC --column-length L\n"
            "                  [--table FILE] [--json] [--simulate [--out DIR] [--threads N]]\n"
            "       pst advise --caaml PROFILE.xml [--test N] [--density RHO] [--slope PSI] [--table FILE] [--json]\n"
            "                  [--simulate ...]\n\n"
            "What will a propagation saw test on this slab show, with the critical cut length RC you measured\n"
            "and the column length L you cut: END (the crack reaches the far end), SF (the slab fractures at\n"
            "l*) or ARR (the crack stops in the weak layer)?  RHO in kg/m^3, D (slab thickness, slope-normal)\n"
            "in m, PSI in deg (default 0), RC and L in m.  RC fixes the weak layer's strength; the answer comes\n"
            "from a table of simulated PSTs (default " ADVISE_DEFAULT_TABLE ", made by `make advise-table`,\n"
            "params/advise/README.md), interpolated and never extrapolated, with how certain it is there.\n"
            "--simulate runs your test instead: trial runs find the weak layer whose a_c is RC, in your column.\n"
            "--caaml reads the slab, the slope and each PST (failure depth, cut and column length, result)\n"
            "from a CAAML v6 snow profile and prints the prediction beside the observation; --density then\n"
            "fills layers above the failure layer that give no density, --slope a profile without one.\n"
            "Exit status: 0 answered, 2 bad input (or a question the table cannot answer), 3 run-time failure.\n");
}

static int parse_length(const char *option, const char *text, double *x, char *err, size_t len)
{
    if (cli_double(text, -INFINITY, INFINITY, x)) return cli_fail(err, len, "%s %s: not a number (m)", option, text);
    if (!(*x > 0.0)) return cli_fail(err, len, "%s %s: must be > 0 m", option, text);
    return 0;
}

enum { O_JSON = 256, O_SIMULATE, O_DENSITY, O_THICKNESS, O_SLOPE, O_CUT, O_COLUMN, O_TABLE, O_OUT, O_THREADS,
       O_CAAML, O_TEST };

static const struct option OPTIONS[] = {
    {"help", no_argument, NULL, CLI_HELP},          {"json", no_argument, NULL, O_JSON},
    {"simulate", no_argument, NULL, O_SIMULATE},    {"density", required_argument, NULL, O_DENSITY},
    {"thickness", required_argument, NULL, O_THICKNESS}, {"slope", required_argument, NULL, O_SLOPE},
    {"cut-length", required_argument, NULL, O_CUT}, {"column-length", required_argument, NULL, O_COLUMN},
    {"table", required_argument, NULL, O_TABLE},    {"out", required_argument, NULL, O_OUT},
    {"threads", required_argument, NULL, O_THREADS}, {"caaml", required_argument, NULL, O_CAAML},
    {"test", required_argument, NULL, O_TEST},      {NULL, 0, NULL, 0}};

/* One option (id) with its value v. */
static int parse_option(Cli *c, int id, const char *v, char *err, size_t len)
{
    long n;
    switch (id) {
    case CLI_HELP: c->help = 1; return 0;
    case O_JSON: c->json = 1; return 0;
    case O_SIMULATE: c->simulate = 1; return 0;
    case O_DENSITY:
        c->have_rho = 1;
        if (cli_double(v, -INFINITY, INFINITY, &c->q.density_kg_m3))
            return cli_fail(err, len, "--density %s: not a number (kg/m^3)", v);
        return 0;
    case O_THICKNESS: c->have_D = 1; return parse_length("--thickness", v, &c->q.thickness_m, err, len);
    case O_SLOPE:
        c->have_psi = 1;
        if (cli_double(v, -INFINITY, INFINITY, &c->q.slope_deg)) return cli_fail(err, len, "--slope %s: not a number (deg)", v);
        return 0;
    case O_CUT: c->have_rc = 1; return parse_length("--cut-length", v, &c->q.cut_length_m, err, len);
    case O_COLUMN: c->have_L = 1; return parse_length("--column-length", v, &c->q.column_length_m, err, len);
    case O_TABLE: c->table = v; return 0;
    case O_OUT: c->out = v; return 0;
    case O_CAAML: c->caaml = v; return 0;
    case O_TEST: return caaml_test_option(v, &c->test, err, len);
    case O_THREADS:
        if (cli_long(v, 1, 256, &n)) return cli_fail(err, len, "--threads %s: allowed 1 .. 256", v);
        c->threads = (int)n;
        return 0;
    }
    return cli_fail(err, len, "unknown option (see pst advise --help)");
}

/* What the options must say together. */
static int check_cli(const Cli *c, int have_sim_only, char *err, size_t len)
{
    if (c->caaml) {
        if (c->have_D || c->have_rc || c->have_L)
            return cli_fail(err, len, "--caaml: the profile's test gives the slab thickness, the cut length and the "
                            "column length (no --thickness, --cut-length, --column-length)");
    } else {
        if (c->test) return cli_fail(err, len, "--test N belongs to --caaml (a PST of the profile)");
        if (!c->have_rho || !c->have_D)
            return cli_fail(err, len, "pst advise needs --density RHO (kg/m^3) and --thickness D (m), or --caaml "
                            "PROFILE.xml (see pst advise --help)");
        if (!c->have_rc || !c->have_L)
            return cli_fail(err, len, "pst advise needs --cut-length RC (the critical cut length you measured, m) and "
                            "--column-length L (the column you cut, m): the weak layer's strength follows from RC, "
                            "the outcome depends on L");
    }
    if (have_sim_only && !c->simulate)
        return cli_fail(err, len, "--out and --threads belong to --simulate (the table needs no run)");
    return 0;
}

/* Options from argv[2] on (argv[1] == "advise"). */
static int parse_cli(int argc, char **argv, Cli *c, char *err, size_t len)
{
    memset(c, 0, sizeof *c);
    c->threads = 1;
    int have_sim_only = 0;
    CliParser cp;
    cli_begin(&cp, argc, argv, 2, OPTIONS, "pst advise --help");
    for (int id; (id = cli_next(&cp, err, len)) != CLI_END;) {
        if (id == CLI_ERROR) return 1;
        if (id == CLI_POSITIONAL) return cli_fail(err, len, "unexpected argument '%s' (see pst advise --help)", cp.arg);
        have_sim_only |= id == O_OUT || id == O_THREADS;
        if (parse_option(c, id, cp.arg, err, len)) return 1;
    }
    if (c->help) return 0;
    return check_cli(c, have_sim_only, err, len);
}

/* ---- answers -------------------------------------------------------------- */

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

int advise_read_default_table(const char *path, AdviseTable *t, char *err, size_t len)
{
    if (!path && !file_exists(ADVISE_DEFAULT_TABLE))
        return cli_fail(err, len, "%s: no advise table here: generate it with `make advise-table` (from the repository "
                        "root), or give --table FILE, or use --simulate", ADVISE_DEFAULT_TABLE);
    return advise_table_read(path ? path : ADVISE_DEFAULT_TABLE, t, err, len);
}

/* One answer: from the table or by simulation; its JSON (a new reference)
 * or the text printed; the exit status. */
static int answer_one(const Cli *c, const AdviseTable *t, const AdviseCase *k, FILE *out, json_t **json)
{
    char err[2048];
    Advice a;
    AdviseSource src;
    memset(&src, 0, sizeof src);
    int st;
    if (c->simulate) st = advise_simulate(&k->q, t, c->out, c->threads, k->test, &a, &src);
    else if (advise_query(t, &k->q, &a, err, sizeof err)) {
        if (k->test > 0) fprintf(stderr, "pst: error: CAAML test %d: %s\n", k->test, err);
        st = k->test > 0 ? DEM_EXIT_BADINPUT : bad_input(err);
    } else {
        st = 0;
        src.table = t;
    }
    if (st) return st;
    if (c->json) {
        *json = advise_json(&a, &src);
        if (k->test > 0) advise_json_observed(*json, k);
    } else {
        advise_print_text(out, &a, &src);
        if (k->test > 0) advise_print_observed(out, k, &a);
    }
    return 0;
}

/* Every question (one, or a profile's tests), answered in turn; with --json
 * one object, or an array for several tests.  A test that cannot be answered
 * is refused on stderr and the others are still answered (the array holds
 * the answered ones); the status is the first refusal's. */
static int answer_all(const Cli *c, const AdviseCase *cases, int n, FILE *out)
{
    char err[2048];
    AdviseTable t;
    const int have_table = !c->simulate || c->table || file_exists(ADVISE_DEFAULT_TABLE);
    if (have_table && advise_read_default_table(c->table, &t, err, sizeof err)) return bad_input(err);
    json_t *all = jo_array();
    int status = 0;
    for (int k = 0; k < n; k++) {
        json_t *one = NULL;
        const int st = answer_one(c, have_table ? &t : NULL, &cases[k], out, &one);
        if (!status) status = st;
        if (one) jo_append(all, one);
        if (!c->json && n > 1 && k + 1 < n) fputc('\n', out);
    }
    if (c->json && (n > 1 || !status)) jo_print(out, n == 1 ? json_array_get(all, 0) : all);
    json_decref(all);
    if (have_table) advise_table_free(&t);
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
    advise_set_program(pst);
    AdviseCase one = {c.q, 0, -1, NAN}, *cases = &one;
    int n = 1;
    if (c.caaml && advise_cases_from_caaml(c.caaml, c.test, c.have_rho ? c.q.density_kg_m3 : NAN,
                                           c.have_psi ? c.q.slope_deg : NAN, &cases, &n, err, sizeof err))
        return bad_input(err);
    const int status = answer_all(&c, cases, n, out);
    if (cases != &one) free(cases);
    return status;
}

int advise_main(int argc, char **argv) { return advise_run(argc, argv, stdout, NULL); }
