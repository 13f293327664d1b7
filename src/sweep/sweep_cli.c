/* sweep_cli.c -- owns the `pst sweep` command line (sweep_main): options,
 * several files, usage. */
#include "sweep/sweep_internal.h"

#include "core/cli.h"
#include "core/error.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- the command line ----------------------------------------------------- */

static void sweep_usage(FILE *f)
{
    fprintf(f,
            "usage: pst sweep FILE.ini... [--jobs N] [--out DIR] [--quick] [--set section.key=value]...\n"
            "       pst sweep FILE.ini --emit parallel|slurm DIR [--jobs N] [--quick] [--set ...]...\n"
            "       pst sweep FILE.ini --gather [--out DIR] [--quick] [--set ...]...\n"
            "       pst sweep FILE.ini --job ID [--out DIR] [--quick] [--set ...]...\n\n"
            "Runs a parametric sweep described by a sweep file (params/sweeps/README.md): one\n"
            "`pst run` per value (or grid point), N at once (default 2), each on one thread.\n"
            "Results go to DIR (default runs/sweeps/NAME, with --quick runs/sweeps/NAME-quick;\n"
            "with several files DIR/NAME): DIR/<id>/ per run, DIR/results.csv, DIR/plan.txt.\n"
            "Runs whose results are up to date (same key) are skipped.  --quick takes every\n"
            "quick_stride-th value and shorter runs (run.t_end = quick_t_end, default 0.4 s).\n"
            "--set adds a key to every run's list, last (after --quick's run.t_end); it is part\n"
            "of each run's key, and may not name a key the sweep varies or derives.\n"
            "A sweep with calibrate_critical_length first runs `pst calibrate critical-length`\n"
            "per distinct list (cached in DIR/calibration/) and passes its strength on.\n"
            "--emit runs nothing: it writes the jobs that are not up to date for another engine,\n"
            "outputs under DIR: `parallel` DIR/jobs.txt (cd DIR && parallel < jobs.txt), `slurm`\n"
            "DIR/slurm/*.sbatch job arrays (--jobs N: the %% throttle) and DIR/slurm/submit.sh.\n"
            "--gather writes DIR/results.csv from whatever ran and lists missing and failed runs.\n"
            "--job ID runs one emitted job (a run id, or calibration-KEY) in this process's turn.\n"
            "Exit status: 0 all runs done, 1 some failed (or, for --gather, failed or missing),\n"
            "2 bad input, 3 run-time failure, 130 interrupted.\n");
}

enum { O_JOBS = 256, O_OUT, O_QUICK, O_SET, O_EMIT, O_GATHER, O_JOB, O_CALIBRATOR };

static const struct option OPTIONS[] = {
    {"help", no_argument, NULL, CLI_HELP},        {"jobs", required_argument, NULL, O_JOBS},
    {"out", required_argument, NULL, O_OUT},      {"quick", no_argument, NULL, O_QUICK},
    {"set", required_argument, NULL, O_SET},      {"emit", required_argument, NULL, O_EMIT},
    {"gather", no_argument, NULL, O_GATHER},      {"job", required_argument, NULL, O_JOB},
    {"calibrator", required_argument, NULL, O_CALIBRATOR}, /* tests: a fake `pst calibrate` */
    {NULL, 0, NULL, 0}};

typedef struct {
    SweepOptions o;
    const char *files[256], *sets[SWEEP_MAX_EXTRA];
    int n_files, emit_dir_next, help;
} SweepCli;

/* One option (id) with its value v; 1 with a message in err. */
static int sweep_option(SweepCli *c, int id, const char *v, char *err, size_t len)
{
    long n;
    switch (id) {
    case CLI_HELP: c->help = 1; return 0;
    case O_JOBS:
        if (cli_long(v, 1, 256, &n)) return cli_fail(err, len, "--jobs %s: allowed 1 .. 256", v);
        c->o.jobs = (int)n;
        return 0;
    case O_OUT: c->o.out_dir = v; return 0;
    case O_QUICK: c->o.quick = 1; return 0;
    case O_SET:
        if (c->o.n_sets == SWEEP_MAX_EXTRA) return cli_fail(err, len, "--set %s: more than %d --set options", v, SWEEP_MAX_EXTRA);
        c->sets[c->o.n_sets++] = v;
        return 0;
    case O_EMIT:
        if (strcmp(v, "parallel") && strcmp(v, "slurm"))
            return cli_fail(err, len, "--emit %s: allowed parallel or slurm, then the directory (--emit slurm DIR)", v);
        c->o.mode = strcmp(v, "parallel") ? SWEEP_EMIT_SLURM : SWEEP_EMIT_PARALLEL;
        c->emit_dir_next = 1;
        return 0;
    case O_GATHER: c->o.mode = SWEEP_GATHER; return 0;
    case O_JOB: c->o.mode = SWEEP_JOB; c->o.job = v; return 0;
    case O_CALIBRATOR: c->o.calibrator = v; return 0;
    }
    return cli_fail(err, len, "unknown option (see pst sweep --help)");
}

static int sweep_parse_cli(int argc, char **argv, SweepCli *c, char *err, size_t len)
{
    memset(c, 0, sizeof *c);
    c->o.sets = c->sets;
    CliParser cp;
    cli_begin(&cp, argc, argv, 2, OPTIONS, "pst sweep --help");
    for (int id; (id = cli_next(&cp, err, len)) != CLI_END;) {
        if (id == CLI_ERROR) return 1;
        if (id == O_SET && cli_assignment(&cp, cp.arg, err, len)) return 1;
        if (id != CLI_POSITIONAL) {
            if (sweep_option(c, id, cp.arg, err, len)) return 1;
        } else if (c->emit_dir_next) {
            c->o.out_dir = cp.arg; /* --emit KIND DIR: the jobs' output directory */
            c->emit_dir_next = 0;
        } else if (c->n_files == 256) {
            return cli_fail(err, len, "too many sweep files (256 at most)");
        } else {
            c->files[c->n_files++] = cp.arg;
        }
    }
    if (c->help) return 0;
    if (c->emit_dir_next) return cli_fail(err, len, "--emit needs a directory (e.g. --emit slurm runs/sweeps/NAME)");
    if (c->n_files == 0) return cli_fail(err, len, "pst sweep needs a sweep file (see pst sweep --help)");
    if (c->o.mode != SWEEP_RUN && c->n_files > 1)
        return cli_fail(err, len, "--emit, --gather and --job take one sweep file (%d given)", c->n_files);
    return 0;
}

int sweep_main(int argc, char **argv)
{
    static SweepCli cli;
    char err[2048];
    if (sweep_parse_cli(argc, argv, &cli, err, sizeof err)) {
        fprintf(stderr, "pst: error: %s\n", err);
        return DEM_EXIT_BADINPUT;
    }
    if (cli.help) {
        sweep_usage(stdout);
        return DEM_EXIT_OK;
    }
    const SweepOptions o = cli.o;
    const char *const *files = cli.files;
    const int n_files = cli.n_files;
    if (o.mode != SWEEP_RUN) return sweep_run(files[0], &o);
    int worst = DEM_EXIT_OK;
    const char *parent = n_files > 1 ? o.out_dir : NULL;
    for (int f = 0; f < n_files && worst != 130; f++) {
        SweepOptions one = o;
        char dir[PATHLEN];
        if (parent) {
            /* The name is needed for DIR/NAME: read the file once more. */
            char pst[PATHLEN], root[PATHLEN];
            Sweep *s = dem_malloc(sizeof *s);
            if (sw_find_pst(&o, pst, sizeof pst) == 0) {
                snprintf(root, sizeof root, "%s", pst);
                sw_parent_dir(root);
                sw_parent_dir(root);
            } else {
                root[0] = '\0';
            }
            if (sweep_parse(s, files[f], root, err, sizeof err)) {
                fprintf(stderr, "pst: error: %s\n", err);
                free(s);
                if (worst < DEM_EXIT_BADINPUT) worst = DEM_EXIT_BADINPUT;
                continue;
            }
            snprintf(dir, sizeof dir, "%.3000s/%s%s", parent, s->name, o.quick ? "-quick" : "");
            one.out_dir = dir;
            free(s);
        }
        int st = sweep_run(files[f], &one);
        if (st == DEM_EXIT_INTERRUPTED || st > worst) worst = st;
    }
    return worst;
}
