/* sweep_cli.c -- owns the `pst sweep` command line (sweep_main): options,
 * several files, usage. */
#include "sweep_internal.h"

#include "error.h"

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
            "usage: pst sweep FILE.ini... [--jobs N] [--out DIR] [--quick] [--set section.key=value]...\n\n"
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
            "Exit status: 0 all runs done, 1 some failed, 2 bad input, 3 run-time failure,\n"
            "130 interrupted.\n");
}

int sweep_main(int argc, char **argv)
{
    SweepOptions o;
    memset(&o, 0, sizeof o);
    const char *files[256], *sets[SWEEP_MAX_EXTRA];
    int n_files = 0, n_sets = 0;
    o.sets = sets;
    for (int k = 2; k < argc; k++) {
        const char *a = argv[k];
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
            sweep_usage(stdout);
            return 0;
        } else if (!strcmp(a, "--jobs") && k + 1 < argc) {
            char *end;
            long v = strtol(argv[++k], &end, 10);
            if (*end || end == argv[k] || v < 1 || v > 256) {
                fprintf(stderr, "pst: error: --jobs %s: allowed 1 .. 256\n", argv[k]);
                return DEM_EXIT_BADINPUT;
            }
            o.jobs = (int)v;
        } else if (!strcmp(a, "--out") && k + 1 < argc) {
            o.out_dir = argv[++k];
        } else if (!strcmp(a, "--quick")) {
            o.quick = 1;
        } else if (!strcmp(a, "--set") && k + 1 < argc) {
            if (n_sets == SWEEP_MAX_EXTRA) {
                fprintf(stderr, "pst: error: --set %s: more than %d --set options\n", argv[k + 1], SWEEP_MAX_EXTRA);
                return DEM_EXIT_BADINPUT;
            }
            sets[n_sets++] = argv[++k];
        } else if (a[0] == '-') {
            fprintf(stderr, "pst: error: unknown or incomplete option '%s' (see pst sweep --help)\n", a);
            return DEM_EXIT_BADINPUT;
        } else if (n_files == 256) {
            fprintf(stderr, "pst: error: too many sweep files (256 at most)\n");
            return DEM_EXIT_BADINPUT;
        } else {
            files[n_files++] = a;
        }
    }
    if (n_files == 0) {
        fprintf(stderr, "pst: error: pst sweep needs a sweep file (see pst sweep --help)\n");
        return DEM_EXIT_BADINPUT;
    }
    o.n_sets = n_sets;
    int worst = 0;
    const char *parent = n_files > 1 ? o.out_dir : NULL;
    for (int f = 0; f < n_files && worst != 130; f++) {
        SweepOptions one = o;
        char dir[PATHLEN];
        if (parent) {
            /* The name is needed for DIR/NAME: read the file once more. */
            char pst[PATHLEN], root[PATHLEN], err[2048];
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
        if (st == 130 || st > worst) worst = st;
    }
    return worst;
}
