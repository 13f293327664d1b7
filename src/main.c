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
#include "calibrate.h"
#include "error.h"
#include "params.h"
#include "run.h"
#include "scene.h"

static void usage(FILE *f)
{
    fprintf(f,
            "usage: pst run SCENE.ini [--out DIR] [--threads N] [--set section.key=value]... [--quiet]\n"
            "       pst calibrate slab SCENE.ini [--out DIR] [--set ...]...\n"
            "       pst calibrate weak-layer SCENE.ini [--out DIR] [--triangles N] [--set ...]...\n"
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
    int threads, quiet, triangles;
    const char *sets[256];
    int n_sets;
} Cli;

/* Options from argv[first] on. */
static int parse_cli(int argc, char **argv, int first, Cli *cli, char *err, size_t len)
{
    memset(cli, 0, sizeof *cli);
    cli->threads = -1;
    cli->triangles = 6;
    for (int k = first; k < argc; k++) {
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
        } else if (!strcmp(a, "--triangles") && has_value) {
            char *end;
            long v = strtol(argv[++k], &end, 10);
            if (*end || v < 1 || v > 100) {
                snprintf(err, len, "--triangles %s: allowed 1 .. 100", argv[k]);
                return 1;
            }
            cli->triangles = (int)v;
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

/* Cross-key errors concern the scene as a whole (keys from the file and from
 * --set): prefix the scene path. */
static int scene_error(const Cli *cli, char *err, size_t len)
{
    char msg[1536];
    snprintf(msg, sizeof msg, "%.1500s", err);
    snprintf(err, len, "%.400s: %s", cli->scene, msg);
    return 1;
}

/* Defaults, then the scene file, then the overrides, then the cross checks. */
static int load_params(const Cli *cli, Params *p, char *err, size_t len)
{
    params_defaults(p);
    if (params_read_file(p, cli->scene, err, len)) return 1;
    for (int k = 0; k < cli->n_sets; k++)
        if (params_set(p, cli->sets[k], err, len)) return 1;
    if (params_check(p, err, len)) return scene_error(cli, err, len);
    return 0;
}

static int cmd_calibrate(int argc, char **argv)
{
    Cli cli;
    char err[2048], out[4096];
    const char *what = argc > 2 ? argv[2] : "";
    int slab = !strcmp(what, "slab"), wl = !strcmp(what, "weak-layer");
    if (!slab && !wl) return bad_input("pst calibrate needs 'slab' or 'weak-layer' (see pst --help)");
    if (parse_cli(argc, argv, 3, &cli, err, sizeof err)) return bad_input(err);
    static Params p;
    if (load_params(&cli, &p, err, sizeof err)) return bad_input(err);
    if (cli.out) snprintf(out, sizeof out, "%s", cli.out);
    else snprintf(out, sizeof out, "runs/calibrate-%s", what);
    if (make_dirs(out) != 0) {
        fprintf(stderr, "pst: error: cannot create output directory '%s'\n", out);
        return DEM_EXIT_RUNTIME;
    }
#ifdef _OPENMP
    omp_set_num_threads(1); /* small samples: one thread is fastest */
#endif
    CalibrateOptions o;
    calibrate_defaults(&o);
    o.scene_path = cli.scene;
    o.wl_triangles = cli.triangles;
    return slab ? calibrate_slab(&p, &o, out) : calibrate_weak_layer(&p, &o, out);
}

static int cmd_run(int argc, char **argv)
{
    Cli cli;
    char err[2048], out[4096];
    if (parse_cli(argc, argv, 2, &cli, err, sizeof err)) return bad_input(err);
    static Sim sim;
    Params *p = &sim.p;
    if (load_params(&cli, p, err, sizeof err)) return bad_input(err);
    int threads = cli.threads > 0 ? cli.threads : p->run_threads;
#ifdef _OPENMP
    if (threads > 0) omp_set_num_threads(threads);
    sim.threads = omp_get_max_threads();
#else
    sim.threads = 1;
#endif
    TimestepReport tr;
    if (run_prepare(&sim, &tr, err, sizeof err)) {
        scene_error(&cli, err, sizeof err);
        return bad_input(err);
    }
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
    if (!strcmp(argv[1], "calibrate")) return cmd_calibrate(argc, argv);
    fprintf(stderr, "pst: error: unknown command '%s' (see pst --help)\n", argv[1]);
    return DEM_EXIT_BADINPUT;
}
