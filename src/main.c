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
#include "analysis/marker_metrics.h"
#include "core/cli.h"
#include "core/error.h"
#include "core/ompwait.h"
#include "core/params.h"
#include "io/atomic.h"
#include "io/caaml.h"
#include "io/jsonio.h"
#include "io/outdir.h"
#include "io/outputs.h"
#include "lab/calibrate.h"
#include "run/checkpoint.h"
#include "run/critical.h"
#include "run/run.h"
#include "scene/scene.h"
#include "sweep/sweep.h"

#define PST_VERSION "1.0"

/* ---- the commands and their options ------------------------------------------ */

enum { OPT_OUT = 256, OPT_THREADS, OPT_SET, OPT_FORMS, OPT_TARGET, OPT_TOLERANCE, OPT_QUIET, OPT_CHECKPOINT,
       OPT_JSON, OPT_THRESHOLDS, OPT_CAAML, OPT_TEST, OPT_DENSITY };

#define O_OUT {"out", required_argument, NULL, OPT_OUT}
#define O_THREADS {"threads", required_argument, NULL, OPT_THREADS}
#define O_SET {"set", required_argument, NULL, OPT_SET}
#define O_QUIET {"quiet", no_argument, NULL, OPT_QUIET}
#define O_CHECKPOINT {"checkpoint-every", required_argument, NULL, OPT_CHECKPOINT}
#define O_END {NULL, 0, NULL, 0}

static const struct option RUN_OPTIONS[] = {O_OUT, O_THREADS, O_SET, O_QUIET, O_CHECKPOINT,
                                            {"caaml", required_argument, NULL, OPT_CAAML},
                                            {"test", required_argument, NULL, OPT_TEST},
                                            {"density", required_argument, NULL, OPT_DENSITY}, O_END};
static const struct option RESUME_OPTIONS[] = {O_THREADS, O_QUIET, O_CHECKPOINT, O_END};
static const struct option SLAB_OPTIONS[] = {O_OUT, O_SET, O_END};
static const struct option WL_OPTIONS[] = {O_OUT, O_SET, {"forms", required_argument, NULL, OPT_FORMS}, O_END};
static const struct option SPEED_OPTIONS[] = {{"json", no_argument, NULL, OPT_JSON},
                                              {"thresholds", required_argument, NULL, OPT_THRESHOLDS}, O_END};
static const struct option CRITICAL_OPTIONS[] = {O_SET, O_THREADS, O_END};
static const struct option CALIBRATE_CRITICAL_OPTIONS[] = {O_SET, O_THREADS,
                                                           {"target", required_argument, NULL, OPT_TARGET},
                                                           {"tolerance", required_argument, NULL, OPT_TOLERANCE}, O_END};

/* One command of pst: its words, its lines of the usage, what it does, its options. */
typedef struct {
    const char *name, *usage, *about;
    const struct option *opts; /* NULL: the command parses its own (sweep, advise, validate) */
} Command;

static const Command COMMANDS[] = {
    {"run",
     "pst run SCENE.ini [--out DIR] [--threads N] [--set section.key=value]... [--quiet]\n"
     "               [--checkpoint-every T]   a checkpoint every T s of simulated time, and on Ctrl-C\n"
     "       pst run [SCENE.ini] --caaml PROFILE.xml [--test N] [--density RHO] [--set ...]...\n"
     "                            the slab, slope, column and weak layer of PST N of a CAAML v6 profile\n"
     "                            (SCENE default " ADVISE_DEFAULT_BASE "; README, field book)\n",
     "Runs a numerical propagation saw test (2D DEM after Gaume et al. 2015) described by\n"
     "an INI scene (see params/README.md).  Outputs go to DIR (default runs/<scene name>):\n"
     "summary.json, timeseries.csv, markers.csv, breaks.csv, VTK files, snapshots and PNGs\n"
     "(every output: pst --list-outputs).  --threads N: at most N threads (the results do not\n"
     "depend on it); --set overrides a scene key (pst --list-keys); --quiet: no progress bar.\n",
     RUN_OPTIONS},
    {"resume", "pst resume DIR [--threads N] [--quiet] [--checkpoint-every T]   continue an interrupted run\n",
     "Continues the run of DIR from DIR/checkpoint.bin with its own parameters and directory\n"
     "(pst run --checkpoint-every T writes it); the outputs are those of a run never interrupted.\n",
     RESUME_OPTIONS},
    {"calibrate slab", "pst calibrate slab SCENE.ini [--out DIR] [--set ...]...\n",
     "The slab's Young's modulus and tensile strength measured on a sample of the scene's slab\n"
     "against what the scene asks for (README, \"Calibration\").  DIR: runs/calibrate-slab.\n",
     SLAB_OPTIONS},
    {"calibrate weak-layer", "pst calibrate weak-layer SCENE.ini [--out DIR] [--forms N] [--set ...]...\n",
     "The weak layer's failure envelope from loading tests on N forms (default 6) at angles\n"
     "0 to 180 deg, and the bond constants that give the scene's strengths.  DIR:\n"
     "runs/calibrate-weak-layer.\n",
     WL_OPTIONS},
    {"speed", "pst speed MARKERS.csv [--json] [--thresholds S1,S2,...]\n",
     "The crack speed of the paper's Appendix A from marker tracks (columns x_m, t_s, dy_m;\n"
     "a run's markers.csv or a field video's), the same code as the in-run analysis.\n",
     SPEED_OPTIONS},
    {"critical-length", "pst critical-length SCENE.ini [--threads N] [--set ...]...      a_c by bisection on the saw's stop\n",
     "The critical cut length by bisection to 1 cm on where the saw stops (JSON on stdout).\n",
     CRITICAL_OPTIONS},
    {"calibrate critical-length",
     "pst calibrate critical-length SCENE.ini --target A_C [--tolerance REL] [--threads N] [--set ...]...\n"
     "                            sigma_c^WL for a target a_c (m); bisection to a relative\n"
     "                            bracket width REL on sigma_c (default 0.01, allowed (0, 0.5])\n",
     "The weak layer's compressive strength whose in-run a_c is the target (JSON on stdout).\n",
     CALIBRATE_CRITICAL_OPTIONS},
    {"sweep",
     "pst sweep FILE.ini... [--jobs N] [--out DIR] [--quick] [--set section.key=value]...\n"
     "                            parametric sweeps (params/sweeps/README.md; pst sweep --help)\n",
     NULL, NULL},
    {"advise",
     "pst advise --density RHO --thickness D [--slope PSI] --cut-length RC --column-length L\n"
     "                  [--table FILE] [--json] [--simulate ...]   or   pst advise --caaml PROFILE.xml [--test N]\n"
     "                            END, SF (l*) or ARR for your measured cut length and column (params/advise/README.md)\n",
     NULL, NULL},
    {"validate",
     "pst validate FIELD.csv [--table FILE] [--out DIR] [--json]\n"
     "                            the table's predictions against field PSTs: confusion matrix, agreement\n",
     NULL, NULL},
};
#define N_COMMANDS ((int)(sizeof COMMANDS / sizeof COMMANDS[0]))

static const char EXIT_STATUS[] = "Exit status: 0 success, 1 some runs of a sweep failed, 2 bad input (nothing written),\n"
                                  "3 run-time failure, 130 interrupted.\n";

static void usage(FILE *f)
{
    fputs("usage: ", f);
    for (int k = 0; k < N_COMMANDS; k++) fprintf(f, "%s%s", k ? "       " : "", COMMANDS[k].usage);
    fprintf(f, "       pst --list-keys      all scene keys with defaults, ranges and units (Markdown)\n"
               "       pst --list-outputs   every member of summary.json and column of the run's CSV files, with\n"
               "                            type, unit and meaning (Markdown, docs/OUTPUTS.md)\n"
               "       pst help [COMMAND]   this text, or a command's (as pst COMMAND --help)\n"
               "       pst --version\n\n"
               "%s%s", COMMANDS[0].about, EXIT_STATUS);
}

static void command_usage(const Command *c, FILE *f)
{
    fprintf(f, "usage: %s\n%s%s", c->usage, c->about, EXIT_STATUS);
}

static const Command *command_named(const char *name)
{
    for (int k = 0; k < N_COMMANDS; k++)
        if (!strcmp(COMMANDS[k].name, name)) return &COMMANDS[k];
    return NULL;
}

/* An option another command takes: ", --x is an option of pst OTHER". */
static void foreign_hint(const Command *c, const char *word, char *err, size_t len)
{
    const int n = (int)strcspn(word, "=");
    if (strncmp(word, "--", 2) || n <= 2) return;
    for (int k = 0; k < N_COMMANDS; k++) {
        const struct option *o = COMMANDS[k].opts;
        for (int i = 0; o && &COMMANDS[k] != c && o[i].name; i++)
            if ((int)strlen(o[i].name) == n - 2 && !strncmp(o[i].name, word + 2, (size_t)n - 2)) {
                const size_t used = strlen(err);
                snprintf(err + used, len - used, "; --%s is an option of pst %s", o[i].name, COMMANDS[k].name);
                return;
            }
    }
}

static int bad_input(const char *msg)
{
    fprintf(stderr, "pst: error: %s\n", msg);
    return DEM_EXIT_BADINPUT;
}

typedef struct {
    const char *scene, *out;
    int threads, quiet, forms, help, json;
    const char *thresholds;  /* pst speed --thresholds S1,S2,... */
    double target;
    double tolerance; /* relative, calibrate critical-length; 0: not given */
    double checkpoint_every; /* s of simulated time between checkpoints; 0: none */
    const char *sets[256];
    int n_sets;
    const char *caaml;       /* pst run --caaml PROFILE.xml */
    int test;                /* --test N (0: the profile's only PST) */
    double fill_density;     /* --density: layers without one (NaN: none given) */
} Cli;

/* One option of parse_cli with its value v. */
static int cli_option(Cli *cli, int id, const char *v, char *err, size_t len)
{
    long n;
    switch (id) {
    case OPT_OUT: cli->out = v; return 0;
    case OPT_QUIET: cli->quiet = 1; return 0;
    case OPT_JSON: cli->json = 1; return 0;
    case OPT_THRESHOLDS: cli->thresholds = v; return 0;
    case OPT_THREADS:
        if (cli_long(v, 1, 256, &n)) return cli_fail(err, len, "--threads %s: allowed 1 .. 256", v);
        cli->threads = (int)n;
        return 0;
    case OPT_SET:
        if (cli->n_sets == 256) return cli_fail(err, len, "too many --set options (256 at most)");
        cli->sets[cli->n_sets++] = v;
        return 0;
    case OPT_FORMS:
        if (cli_long(v, 1, 100, &n)) return cli_fail(err, len, "--forms %s: allowed 1 .. 100", v);
        cli->forms = (int)n;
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
    return cli_fail(err, len, "option %d without a meaning (src/main.c)", id);
}

/* The options of command c from argv[first] on, and its one positional
 * argument (what: "a scene file", ...).  cli->help: --help was given (the
 * rest is not checked). */
static int parse_cli(int argc, char **argv, int first, const Command *c, const char *what, Cli *cli, char *err, size_t len)
{
    memset(cli, 0, sizeof *cli);
    cli->threads = -1;
    cli->forms = 6;
    cli->fill_density = NAN;
    char hint[64];
    snprintf(hint, sizeof hint, "pst %s --help", c->name);
    CliParser cp;
    cli_begin(&cp, argc, argv, first, c->opts, hint);
    for (int id; (id = cli_next(&cp, err, len)) != CLI_END;) {
        if (id == CLI_ERROR) {
            foreign_hint(c, cp.name, err, len);
            return 1;
        }
        if (id == CLI_HELP) {
            cli->help = 1;
            return 0;
        }
        if (id == OPT_SET && cli_assignment(&cp, cp.arg, err, len)) return 1;
        if (id != CLI_POSITIONAL) {
            if (cli_option(cli, id, cp.arg, err, len)) return 1;
        } else if (!cli->scene) {
            cli->scene = cp.arg;
        } else {
            return cli_fail(err, len, "unexpected argument '%s' (pst %s takes one: %s; see %s)", cp.arg, c->name, what, hint);
        }
    }
    if (!cli->scene && cli->caaml) cli->scene = ADVISE_DEFAULT_BASE; /* the table's field PST */
    if (!cli->scene) return cli_fail(err, len, "pst %s needs %s (see %s)", c->name, what, hint);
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
    const char *key = PARAM_KEY(weak_layer, compressive_strength);
    const size_t n = strlen(key);
    for (int k = 0; k < cli->n_sets; k++)
        if (!strncmp(cli->sets[k], key, n) && cli->sets[k][n] == '=') return 1;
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

/* Parse command c's words; 1 when the command is over with *status (its
 * usage printed for --help: 0; bad input reported: 2). */
static int parsed_or_done(int argc, char **argv, int first, const Command *c, const char *what, Cli *cli, int *status)
{
    char err[2048];
    if (parse_cli(argc, argv, first, c, what, cli, err, sizeof err)) {
        *status = bad_input(err);
        return 1;
    }
    if (cli->help) {
        command_usage(c, stdout);
        *status = DEM_EXIT_OK;
        return 1;
    }
    return 0;
}

static int cmd_calibrate(int argc, char **argv)
{
    Cli cli;
    char err[2048], out[4096];
    const char *what = argc > 2 ? argv[2] : "";
    int slab = !strcmp(what, "slab"), wl = !strcmp(what, "weak-layer"), status;
    if (!slab && !wl)
        return bad_input("pst calibrate needs 'slab', 'weak-layer' or 'critical-length' (see pst help calibrate slab, ...)");
    if (parsed_or_done(argc, argv, 3, command_named(slab ? "calibrate slab" : "calibrate weak-layer"), "a scene file",
                       &cli, &status))
        return status;
    static Params p;
    if (load_params(&cli, &p, err, sizeof err)) return bad_input(err);
    /* the path as given is checked (a copy could cut an overlong one) */
    if (cli.out && outdir_check(cli.out, OUTDIR_CALIBRATION, err, sizeof err)) return bad_input(err);
    if (cli.out) snprintf(out, sizeof out, "%s", cli.out);
    else snprintf(out, sizeof out, "runs/calibrate-%s", what);
    if (outdir_prepare(out, OUTDIR_CALIBRATION, err, sizeof err)) return bad_input(err);
#ifdef _OPENMP
    omp_set_num_threads(1); /* small samples: one thread is fastest */
#endif
    CalibrateOptions o;
    calibrate_defaults(&o);
    o.scene_path = cli.scene;
    o.wl_forms = cli.forms;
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
    Cli cli;
    char err[1024];
    int n_thr = 0, status;
    double thr[CS_MAX_THRESHOLDS];
    if (parsed_or_done(argc, argv, 2, command_named("speed"), "a marker file (columns x_m, t_s, dy_m; see README)", &cli,
                       &status))
        return status;
    if (cli.thresholds && parse_thresholds(cli.thresholds, thr, &n_thr, err, sizeof err)) return bad_input(err);
    const char *path = cli.scene;
    const int json = cli.json;
    MarkerRows *m = rows_from_csv(path, err, sizeof err);
    if (!m) return bad_input(err);
    const double hc = marker_collapse_height(m);
    if (n_thr == 0) n_thr = crack_auto_thresholds(m, thr);
    CrackSpeed cs;
    memset(&cs, 0, sizeof cs);
    cs.speed_mean = cs.speed_std = NAN;
    int bad = n_thr == 0 || crack_speed(m, thr, n_thr, &cs, err, sizeof err);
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
    rows_free(m);
    return bad ? DEM_EXIT_RUNTIME : DEM_EXIT_OK;
}

static int cmd_critical(int argc, char **argv, int calibrate)
{
    Cli cli;
    char err[2048];
    int status;
    const Command *c = command_named(calibrate ? "calibrate critical-length" : "critical-length");
    if (parsed_or_done(argc, argv, calibrate ? 3 : 2, c, "a scene file", &cli, &status)) return status;
    static Params p;
    if (load_params(&cli, &p, err, sizeof err)) return bad_input(err);
    if (calibrate && !(cli.target > 0.0)) return bad_input("pst calibrate critical-length needs --target A_C (m), e.g. --target 0.15");
    if (cli.threads > 0) {
#ifdef _OPENMP
        omp_set_num_threads(cli.threads);
#endif
    }
    if (!calibrate) return critical_bisect_cmd(&p, cli.scene);
    const double tol = cli.tolerance > 0.0 ? cli.tolerance : CRITICAL_DEFAULT_REL_TOL;
    return critical_calibrate(&p, cli.scene, cli.target, tol);
}

static int cmd_run(int argc, char **argv)
{
    Cli cli;
    char err[2048], out[4096];
    int status;
    if (parsed_or_done(argc, argv, 2, command_named("run"), "a scene file", &cli, &status)) return status;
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
    if (cli.out && outdir_check(cli.out, OUTDIR_RUN, err, sizeof err)) return bad_input(err);
    if (cli.out) snprintf(out, sizeof out, "%s", cli.out);
    else default_out_dir(cli.scene, out, sizeof out);
    if (outdir_prepare(out, OUTDIR_RUN, err, sizeof err)) return bad_input(err);
    RunOptions opt = {cli.scene, out, !cli.quiet && isatty(2), cli.checkpoint_every};
    status = run_pst(&sim, &tr, &opt);
    sim_free(&sim);
    return status;
}

/* pst resume DIR [--threads N] [--quiet] [--checkpoint-every T]: the run of
 * DIR/checkpoint.bin continued (checkpoint.h); its parameters are the run's own. */
static int cmd_resume(int argc, char **argv)
{
    Cli cli;
    char err[4200];
    int status;
    if (parsed_or_done(argc, argv, 2, command_named("resume"), "a run directory", &cli, &status)) return status;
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
    int bad = run_prepare(&sim, &tr, err, sizeof err);
    if (!bad) bad = checkpoint_restore(&ck, &sim, &st, dir, err, sizeof err);
    checkpoint_free(&ck);
    if (bad < 0) {
        fprintf(stderr, "pst: error: %s\n", err);
        return DEM_EXIT_RUNTIME;
    }
    if (bad) return bad_input(err);
    fprintf(stderr, "pst: resuming %s at t = %.6f s (step %ld)\n", dir, sim.t, sim.step);
    RunOptions opt = {st.scene, dir, !cli.quiet && isatty(2), cli.checkpoint_every};
    status = run_resume(&sim, &tr, &opt, &st);
    sim_free(&sim);
    return status;
}

/* The command named by argv[1] (and argv[2] for calibrate) run; 2 for none. */
static int dispatch(int argc, char **argv)
{
    const char *cmd = argv[1];
    if (!strcmp(cmd, "run")) return cmd_run(argc, argv);
    if (!strcmp(cmd, "resume")) return cmd_resume(argc, argv);
    if (!strcmp(cmd, "calibrate")) {
        if (argc > 2 && !strcmp(argv[2], "critical-length")) return cmd_critical(argc, argv, 1);
        return cmd_calibrate(argc, argv);
    }
    if (!strcmp(cmd, "speed")) return cmd_speed(argc, argv);
    if (!strcmp(cmd, "sweep")) return sweep_main(argc, argv);
    if (!strcmp(cmd, "advise")) return advise_main(argc, argv);
    if (!strcmp(cmd, "validate")) return validate_main(argc, argv);
    if (!strcmp(cmd, "critical-length")) return cmd_critical(argc, argv, 0);
    fprintf(stderr, "pst: error: unknown command '%s' (see pst --help)\n", cmd);
    return DEM_EXIT_BADINPUT;
}

/* pst help [COMMAND...]: the overview, or the command's --help. */
static int cmd_help(int argc, char **argv)
{
    if (argc < 3) {
        usage(stdout);
        return DEM_EXIT_OK;
    }
    char *words[4] = {argv[0], argv[2], argc > 3 ? argv[3] : NULL, NULL};
    int n = 2;
    if (!strcmp(argv[2], "calibrate") && argc > 3) n = 3;
    if (argc > n + 1) return bad_input("pst help takes one command, e.g. pst help run or pst help calibrate slab");
    if (!strcmp(argv[2], "calibrate") && n == 2)
        return bad_input("pst help calibrate needs slab, weak-layer or critical-length");
    char help[] = "--help";
    words[n] = help;
    return dispatch(n + 1, words);
}

int main(int argc, char **argv)
{
    ompwait_short_spin(argv); /* src/core/ompwait.h: a busy machine */
    if (argc < 2 || !strcmp(argv[1], "--help") || !strcmp(argv[1], "-h")) {
        usage(argc < 2 ? stderr : stdout);
        return argc < 2 ? DEM_EXIT_BADINPUT : DEM_EXIT_OK;
    }
    if (!strcmp(argv[1], "--list-keys")) {
        params_write_markdown(stdout);
        return DEM_EXIT_OK;
    }
    if (!strcmp(argv[1], "--list-outputs")) {
        out_write_markdown(stdout);
        return DEM_EXIT_OK;
    }
    if (!strcmp(argv[1], "--version")) {
        printf("pst (snowdem) " PST_VERSION "\n");
        return DEM_EXIT_OK;
    }
    if (!strcmp(argv[1], "help")) return cmd_help(argc, argv);
    return dispatch(argc, argv);
}
