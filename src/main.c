/* main.c -- the `pst` command line: parse, validate, then hand over to run/.
 *
 * Every input error is found before anything is written: the scene is read,
 * overrides applied, parameters cross-checked, the scene built and the time
 * step bounded; only then is the output directory created.  Bad input exits
 * with status 2 and one message naming file, line, key and allowed range.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "atomic.h"
#include "error.h"
#include "params.h"
#include "run.h"
#include "scene.h"

static void usage(FILE *f)
{
    fprintf(f,
            "usage: pst run SCENE.ini [--out DIR] [--threads N] [--set section.key=value]... [--quiet]\n"
            "       pst --list-keys      all scene keys with defaults, ranges and units (Markdown)\n"
            "       pst --help\n\n"
            "Runs a numerical propagation saw test (2D DEM after Gaume et al. 2015) described by\n"
            "an INI scene (see params/README.md).  Outputs go to DIR (default runs/<scene name>):\n"
            "summary.json, timeseries.csv, markers.csv, breaks.csv, VTK files, snapshots and PNGs.\n"
            "Exit status: 0 success, 2 bad input (nothing written), 3 run-time failure, 130 interrupted.\n");
}

static int bad_input(const char *msg)
{
    fprintf(stderr, "pst: error: %s\n", msg);
    return DEM_EXIT_BADINPUT;
}

typedef struct {
    const char *scene, *out;
    int threads, quiet;
    const char *sets[256];
    int n_sets;
} Cli;

static int parse_cli(int argc, char **argv, Cli *cli, char *err, size_t len)
{
    memset(cli, 0, sizeof *cli);
    cli->threads = -1;
    for (int k = 2; k < argc; k++) {
        const char *a = argv[k];
        int has_value = k + 1 < argc;
        if (!strcmp(a, "--out") && has_value) cli->out = argv[++k];
        else if (!strcmp(a, "--threads") && has_value) {
            char *end;
            long v = strtol(argv[++k], &end, 10);
            if (*end || v < 1 || v > 256) {
                snprintf(err, len, "--threads %s: allowed 1 .. 256", argv[k]);
                return 1;
            }
            cli->threads = (int)v;
        } else if (!strcmp(a, "--set") && has_value) {
            if (cli->n_sets == 256) { snprintf(err, len, "too many --set options (256 at most)"); return 1; }
            cli->sets[cli->n_sets++] = argv[++k];
        } else if (!strcmp(a, "--quiet")) cli->quiet = 1;
        else if (a[0] == '-' ) {
            snprintf(err, len, "unknown or incomplete option '%s' (see pst --help)", a);
            return 1;
        } else if (!cli->scene) cli->scene = a;
        else {
            snprintf(err, len, "unexpected argument '%s' (one scene file per run)", a);
            return 1;
        }
    }
    if (!cli->scene) { snprintf(err, len, "pst run needs a scene file (see pst --help)"); return 1; }
    return 0;
}

static void default_out_dir(const char *scene, char *buf, size_t len)
{
    const char *base = strrchr(scene, '/');
    base = base ? base + 1 : scene;
    size_t n = strcspn(base, ".");
    snprintf(buf, len, "runs/%.*s", (int)n, base);
}

static int cmd_run(int argc, char **argv)
{
    Cli cli;
    char err[2048], out[4096];
    if (parse_cli(argc, argv, &cli, err, sizeof err)) return bad_input(err);
    static Sim sim;
    Params *p = &sim.p;
    params_defaults(p);
    if (params_read_file(p, cli.scene, err, sizeof err)) return bad_input(err);
    for (int k = 0; k < cli.n_sets; k++)
        if (params_set(p, cli.sets[k], err, sizeof err)) return bad_input(err);
    if (params_check(p, err, sizeof err)) return bad_input(err);
    int threads = cli.threads > 0 ? cli.threads : p->run_threads;
#ifdef _OPENMP
    if (threads > 0) omp_set_num_threads(threads);
    sim.threads = omp_get_max_threads();
#else
    sim.threads = 1;
#endif
    TimestepReport tr;
    if (run_prepare(&sim, &tr, err, sizeof err)) return bad_input(err);
    if (cli.out) snprintf(out, sizeof out, "%s", cli.out);
    else default_out_dir(cli.scene, out, sizeof out);
    if (make_dirs(out) != 0) {
        fprintf(stderr, "pst: error: cannot create output directory '%s'\n", out);
        return DEM_EXIT_RUNTIME;
    }
    RunOptions opt = {cli.scene, out, !cli.quiet && isatty(2)};
    int status = run_pst(&sim, &tr, &opt);
    sim_free(&sim);
    return status;
}

int main(int argc, char **argv)
{
    if (argc < 2 || !strcmp(argv[1], "--help") || !strcmp(argv[1], "-h")) {
        usage(argc < 2 ? stderr : stdout);
        return argc < 2 ? DEM_EXIT_BADINPUT : 0;
    }
    if (!strcmp(argv[1], "--list-keys")) {
        params_write_markdown(stdout);
        return 0;
    }
    if (!strcmp(argv[1], "run")) return cmd_run(argc, argv);
    fprintf(stderr, "pst: error: unknown command '%s' (see pst --help)\n", argv[1]);
    return DEM_EXIT_BADINPUT;
}
