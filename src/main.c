/* main.c -- the `pst` command line: parse, validate, then hand over to run/.
 *
 * Every input error is found before anything is written: the scene is read,
 * overrides applied, parameters cross-checked, the scene built and the time
 * step bounded; only then is the output directory created.  Bad input exits
 * with status 2 and one message naming file, line, key and allowed range.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "advise/advise.h"
#include "analysis/crack_speed.h"
#include "core/cli.h"
#include "core/error.h"
#include "core/ompwait.h"
#include "core/params.h"
#include "io/atomic.h"
#include "io/caaml.h"
#include "io/jsonio.h"
#include "lab/calibrate.h"
#include "run/checkpoint.h"
#include "run/critical.h"
#include "run/run.h"
#include "scene/scene.h"
#include "sweep/sweep.h"

static void usage(FILE *f)
{
    fprintf(f,
            "usage: pst run SCENE.ini [--out DIR] [--threads N] [--set section.key=value]... [--quiet]\n"
            "               [--checkpoint-every T]   a checkpoint every T s of simulated time, and on Ctrl-C\n"
            "       pst run [SCENE.ini] --caaml PROFILE.xml [--test N] [--density RHO] [--set ...]...\n"
            "                            the slab, slope, column and weak layer of PST N of a CAAML v6 profile\n"
            "                            (SCENE default " ADVISE_DEFAULT_BASE "; README, field book)\n"
            "       pst resume DIR [--threads N] [--quiet] [--checkpoint-every T]   continue an interrupted run\n"
            "       pst calibrate slab SCENE.ini [--out DIR] [--set ...]...\n"
            "       pst calibrate weak-layer SCENE.ini [--out DIR] [--triangles N] [--set ...]...\n"
            "       pst speed MARKERS.csv [--json] [--thresholds S1,S2,...]\n"
            "       pst critical-length SCENE.ini [--set ...]...      a_c by bisection on the saw's stop\n"
            "       pst calibrate critical-length SCENE.ini --target A_C [--tolerance REL] [--set ...]...\n"
            "                            sigma_c^WL for a target a_c (m); bisection to a relative\n"
            "                            bracket width REL on sigma_c (default 0.01, allowed (0, 0.5])\n"
            "       pst sweep FILE.ini... [--jobs N] [--out DIR] [--quick] [--set section.key=value]...\n"
            "                            parametric sweeps (params/sweeps/README.md)\n"
            "       pst advise --density RHO --thickness D [--slope PSI] --cut-length RC --column-length L\n"
            "                  [--table FILE] [--json] [--simulate ...]   or   pst advise --caaml PROFILE.xml [--test N]\n"
            "                            END, SF (l*) or ARR for your measured cut length and column (params/advise/README.md)\n"
            "       pst validate FIELD.csv [--table FILE] [--out DIR] [--json]\n"
            "                            the table's predictions against field PSTs: confusion matrix, agreement\n"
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
    double target;
    double tolerance; /* relative, calibrate critical-length; 0: not given */
    double checkpoint_every; /* s of simulated time between checkpoints; 0: none */
    const char *sets[256];
    int n_sets;
    const char *caaml;       /* pst run --caaml PROFILE.xml */
    int test;                /* --test N (0: the profile's only PST) */
    double fill_density;     /* --density: layers without one (NaN: none given) */
} Cli;

enum { OPT_OUT = 256, OPT_THREADS, OPT_SET, OPT_TRIANGLES, OPT_TARGET, OPT_TOLERANCE, OPT_QUIET, OPT_CHECKPOINT,
       OPT_JSON, OPT_THRESHOLDS, OPT_CAAML, OPT_TEST, OPT_DENSITY };

static const struct option RUN_OPTIONS[] = {
    {"out", required_argument, NULL, OPT_OUT},
    {"threads", required_argument, NULL, OPT_THREADS},
    {"set", required_argument, NULL, OPT_SET},
    {"triangles", required_argument, NULL, OPT_TRIANGLES},
    {"target", required_argument, NULL, OPT_TARGET},
    {"tolerance", required_argument, NULL, OPT_TOLERANCE},
    {"quiet", no_argument, NULL, OPT_QUIET},
    {"checkpoint-every", required_argument, NULL, OPT_CHECKPOINT},
    {"caaml", required_argument, NULL, OPT_CAAML},
    {"test", required_argument, NULL, OPT_TEST},
    {"density", required_argument, NULL, OPT_DENSITY},
    {"help", no_argument, NULL, CLI_HELP},
    {NULL, 0, NULL, 0}};

/* One option of parse_cli with its value v. */
static int cli_option(Cli *cli, int id, const char *v, char *err, size_t len)
{
    long n;
    switch (id) {
    case OPT_OUT: cli->out = v; return 0;
    case OPT_QUIET: cli->quiet = 1; return 0;
    case OPT_THREADS:
        if (cli_long(v, 1, 256, &n)) return cli_fail(err, len, "--threads %s: allowed 1 .. 256", v);
        cli->threads = (int)n;
        return 0;
    case OPT_SET:
        if (cli->n_sets == 256) return cli_fail(err, len, "too many --set options (256 at most)");
        cli->sets[cli->n_sets++] = v;
        return 0;
    case OPT_TRIANGLES:
        if (cli_long(v, 1, 100, &n)) return cli_fail(err, len, "--triangles %s: allowed 1 .. 100", v);
        cli->triangles = (int)n;
        return 0;
    case OPT_TARGET:
        if (cli_double(v, 0.0, 50.0, &cli->target) || !(cli->target > 0.0 && cli->target < 50.0))
            return cli_fail(err, len, "--target %s: allowed 0 .. 50 m", v);
        return 0;
    case OPT_TOLERANCE:
        if (cli_double(v, 0.0, 0.5, &cli->tolerance) || !(cli->tolerance > 0.0))
            return cli_fail(err, len, "--tolerance %s: allowed a relative width in (0, 0.5], e.g. 0.01", v);
        return 0;
    case OPT_CAAML: cli->caaml = v; return 0;
    case OPT_TEST: return caaml_test_option(v, &cli->test, err, len);
    case OPT_DENSITY:
        if (cli_double(v, 1.0, 917.0, &cli->fill_density))
            return cli_fail(err, len, "--density %s: allowed 1 .. 917 kg/m^3", v);
        return 0;
    case OPT_CHECKPOINT:
        if (cli_double(v, 1e-6, 1e3, &cli->checkpoint_every))
            return cli_fail(err, len, "--checkpoint-every %s: allowed 1e-6 .. 1000 s of simulated time", v);
        return 0;
    }
    return cli_fail(err, len, "unknown or incomplete option (see pst --help)");
}

/* Options from argv[first] on. */
static int parse_cli(int argc, char **argv, int first, Cli *cli, char *err, size_t len)
{
    memset(cli, 0, sizeof *cli);
    cli->threads = -1;
    cli->triangles = 6;
    cli->fill_density = NAN;
    CliParser cp;
    cli_begin(&cp, argc, argv, first, RUN_OPTIONS, "pst --help");
    for (int id; (id = cli_next(&cp, err, len)) != CLI_END;) {
        if (id == CLI_ERROR) return 1;
        if (id == CLI_HELP) {
            snprintf(err, len, "unknown or incomplete option '%s' (see pst --help)", cp.name);
            return 1;
        }
        if (id != CLI_POSITIONAL) {
            if (cli_option(cli, id, cp.arg, err, len)) return 1;
        } else if (!cli->scene) {
            cli->scene = cp.arg;
        } else {
            snprintf(err, len, "unexpected argument '%s' (one scene file per run)", cp.arg);
            return 1;
        }
    }
    if (!cli->scene && cli->caaml) cli->scene = ADVISE_DEFAULT_BASE; /* the table's field PST */
    if (!cli->scene) { snprintf(err, len, "pst run needs a scene file (see pst --help)"); return 1; }
    if (!cli->caaml && (cli->test || !isnan(cli->fill_density)))
        return cli_fail(err, len, "--test and --density belong to --caaml (a PST of a snow profile)");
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

/* A --set of the command line gives the weak layer's strength. */
static int sets_strength(const Cli *cli)
{
    for (int k = 0; k < cli->n_sets; k++)
        if (!strncmp(cli->sets[k], "weak_layer.compressive_strength=", 32)) return 1;
    return 0;
}

/* --caaml: the profile's test as overrides, before the command line's own. */
static int apply_caaml(const Cli *cli, Params *p, char *err, size_t len)
{
    char set[ADVISE_RUN_SETS][96];
    const int n = advise_caaml_run_sets(cli->caaml, cli->test, cli->fill_density, sets_strength(cli), set, err, len);
    if (n < 0) return 1;
    for (int k = 0; k < n; k++) {
        fprintf(stderr, "pst: --caaml %s: --set %s\n", cli->caaml, set[k]);
        if (params_set(p, set[k], err, len)) return 1;
    }
    return 0;
}

/* Defaults, then the scene file, then a profile's test, then the overrides,
 * then the cross checks. */
static int load_params(const Cli *cli, Params *p, char *err, size_t len)
{
    params_defaults(p);
    if (params_read_file(p, cli->scene, err, len)) return 1;
    if (cli->caaml && apply_caaml(cli, p, err, len)) return 1;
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
    if (!slab && !wl) return bad_input("pst calibrate needs 'slab', 'weak-layer' or 'critical-length' (see pst --help)");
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

/* Thresholds "a,b,c" (m), ascending and positive. */
static int parse_thresholds(const char *text, double *thr, int *n, char *err, size_t len)
{
    *n = 0;
    const char *p = text;
    while (*p) {
        char *end;
        double v = strtod(p, &end);
        if (end == p || !(v > 0.0) || (*n > 0 && v <= thr[*n - 1]) || *n == CS_MAX_THRESHOLDS) {
            snprintf(err, len, "--thresholds %s: expected up to %d ascending positive numbers (m), e.g. 0.002,0.004,0.008",
                     text, CS_MAX_THRESHOLDS);
            return 1;
        }
        thr[(*n)++] = v;
        p = *end == ',' ? end + 1 : end;
        if (*end && *end != ',') { snprintf(err, len, "--thresholds %s: '%s' is not a number", text, end); return 1; }
    }
    return 0;
}

static void print_speed_text(const char *path, const CrackSpeed *cs, double hc)
{
    printf("%s: crack speed c = %.2f m/s (std %.2f over the plateau thresholds), collapse height %.4g m\n", path,
           cs->speed_mean, cs->speed_std, hc);
    printf("  threshold_mm  c(s)_m/s      r2  points plateau\n");
    for (int k = 0; k < cs->n_thr; k++)
        printf("  %11.3f  %8.2f  %6.4f  %6d  %s\n", 1e3 * cs->thr[k], cs->speed[k], cs->r2[k], cs->n_fit[k],
               cs->plateau_lo >= 0 && k >= cs->plateau_lo && k <= cs->plateau_hi ? "yes" : "");
}

/* pst speed: the in-run crack-speed method on marker tracks from a file. */
static int cmd_speed(int argc, char **argv)
{
    char err[1024];
    const char *path = NULL;
    int json = 0, n_thr = 0;
    double thr[CS_MAX_THRESHOLDS];
    static const struct option opts[] = {{"json", no_argument, NULL, OPT_JSON},
                                         {"thresholds", required_argument, NULL, OPT_THRESHOLDS},
                                         {NULL, 0, NULL, 0}};
    CliParser cp;
    cli_begin(&cp, argc, argv, 2, opts, "pst --help");
    for (int id; (id = cli_next(&cp, err, sizeof err)) != CLI_END;) {
        if (id == CLI_ERROR) return bad_input(err);
        if (id == OPT_JSON) json = 1;
        else if (id == OPT_THRESHOLDS) {
            if (parse_thresholds(cp.arg, thr, &n_thr, err, sizeof err)) return bad_input(err);
        } else if (id == CLI_POSITIONAL && !path) path = cp.arg;
        else if (id == CLI_POSITIONAL) return bad_input("pst speed takes one marker file");
        else {
            snprintf(err, sizeof err, "unknown or incomplete option '%s' (see pst --help)", cp.name);
            return bad_input(err);
        }
    }
    if (!path) return bad_input("pst speed needs a marker file (columns x_m, t_s, dy_m; see README)");
    MarkerTracks m;
    tracks_init(&m);
    if (tracks_read_csv(path, &m, err, sizeof err)) {
        tracks_free(&m);
        return bad_input(err);
    }
    const double hc = tracks_collapse_height(&m);
    if (n_thr == 0) n_thr = crack_auto_thresholds(&m, thr);
    CrackSpeed cs;
    memset(&cs, 0, sizeof cs);
    cs.speed_mean = cs.speed_std = NAN;
    int bad = n_thr == 0 || crack_speed(&m, thr, n_thr, &cs, err, sizeof err);
    if (n_thr == 0) snprintf(err, sizeof err, "%s: no marker moved: no thresholds, no speed", path);
    if (json) {
        json_t *o = jo_object();
        crack_speed_json(o, &cs);
        jo_num(o, "collapse_height_m", hc);
        jo_str(o, "markers_file", path);
        jo_print(stdout, o);
        json_decref(o);
    } else if (!bad) print_speed_text(path, &cs, hc);
    if (bad) fprintf(stderr, "pst: %s\n", err);
    tracks_free(&m);
    return bad ? DEM_EXIT_RUNTIME : 0;
}

static int cmd_critical(int argc, char **argv, int calibrate)
{
    Cli cli;
    char err[2048];
    if (parse_cli(argc, argv, calibrate ? 3 : 2, &cli, err, sizeof err)) return bad_input(err);
    static Params p;
    if (load_params(&cli, &p, err, sizeof err)) return bad_input(err);
    if (calibrate && !(cli.target > 0.0)) return bad_input("pst calibrate critical-length needs --target A_C (m), e.g. --target 0.15");
    if (cli.threads > 0) {
#ifdef _OPENMP
        omp_set_num_threads(cli.threads);
#endif
    }
    if (!calibrate && cli.tolerance > 0.0)
        return bad_input("--tolerance is an option of pst calibrate critical-length (pst critical-length bisects to 1 cm)");
    if (!calibrate) return critical_bisect_cmd(&p, cli.scene);
    const double tol = cli.tolerance > 0.0 ? cli.tolerance : CRITICAL_DEFAULT_REL_TOL;
    return critical_calibrate(&p, cli.scene, cli.target, tol);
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
    RunOptions opt = {cli.scene, out, !cli.quiet && isatty(2), cli.checkpoint_every};
    int status = run_pst(&sim, &tr, &opt);
    sim_free(&sim);
    return status;
}

/* pst resume DIR [--threads N] [--quiet] [--checkpoint-every T]: the run of
 * DIR/checkpoint.bin continued (checkpoint.h); its parameters are the run's own. */
static int cmd_resume(int argc, char **argv)
{
    Cli cli;
    char err[4200];
    if (parse_cli(argc, argv, 2, &cli, err, sizeof err)) {
        if (strstr(err, "needs a scene file")) snprintf(err, sizeof err, "pst resume needs a run directory (see pst --help)");
        return bad_input(err);
    }
    if (cli.n_sets || cli.out) return bad_input("pst resume takes the run's own parameters and directory: no --set, no --out");
    const char *dir = cli.scene;
    static Sim sim;
    static RunStreams st;
    Checkpoint ck;
    if (checkpoint_load(dir, &ck, err, sizeof err) || checkpoint_params(&ck, &sim.p, err, sizeof err)) {
        checkpoint_free(&ck);
        return bad_input(err);
    }
    int threads = cli.threads > 0 ? cli.threads : sim.p.run_threads;
#ifdef _OPENMP
    if (threads > 0) omp_set_num_threads(threads);
#endif
    TimestepReport tr;
    const int bad = run_prepare(&sim, &tr, err, sizeof err) || checkpoint_restore(&ck, &sim, &st, dir, err, sizeof err);
    checkpoint_free(&ck);
    if (bad) return bad_input(err);
    fprintf(stderr, "pst: resuming %s at t = %.6f s (step %ld)\n", dir, sim.t, sim.step);
    RunOptions opt = {st.scene, dir, !cli.quiet && isatty(2), cli.checkpoint_every};
    const int status = run_resume(&sim, &tr, &opt, &st);
    sim_free(&sim);
    return status;
}

int main(int argc, char **argv)
{
    ompwait_short_spin(argv); /* src/core/ompwait.h: a busy machine */
    if (argc < 2 || !strcmp(argv[1], "--help") || !strcmp(argv[1], "-h")) {
        usage(argc < 2 ? stderr : stdout);
        return argc < 2 ? DEM_EXIT_BADINPUT : 0;
    }
    if (!strcmp(argv[1], "--list-keys")) {
        params_write_markdown(stdout);
        return 0;
    }
    if (!strcmp(argv[1], "run")) return cmd_run(argc, argv);
    if (!strcmp(argv[1], "resume")) return cmd_resume(argc, argv);
    if (!strcmp(argv[1], "calibrate")) {
        if (argc > 2 && !strcmp(argv[2], "critical-length")) return cmd_critical(argc, argv, 1);
        return cmd_calibrate(argc, argv);
    }
    if (!strcmp(argv[1], "speed")) return cmd_speed(argc, argv);
    if (!strcmp(argv[1], "sweep")) return sweep_main(argc, argv);
    if (!strcmp(argv[1], "advise")) return advise_main(argc, argv);
    if (!strcmp(argv[1], "validate")) return validate_main(argc, argv);
    if (!strcmp(argv[1], "critical-length")) return cmd_critical(argc, argv, 0);
    fprintf(stderr, "pst: error: unknown command '%s' (see pst --help)\n", argv[1]);
    return DEM_EXIT_BADINPUT;
}
