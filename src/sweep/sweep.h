/* sweep.h -- parametric sweeps as data: parse a sweep file, expand it into
 * runs, run them as child processes of bin/pst, collect results.csv.
 *
 * A sweep file (params/sweeps/NAME.ini, documented in params/sweeps/README.md)
 * is an INI file:
 *
 *   [sweep]   name     = 10a                 ; [A-Za-z0-9_.-]+, prefix of run ids
 *             base     = params/pst_default.ini  ; scene of every run (relative
 *                                            ; to the repository root, or absolute)
 *             title    = crack speed vs E    ; free text (optional)
 *             figure   = 10a                 ; the paper's figure (optional)
 *             measure  = crack_speed_mps     ; the quantity plotted (one of the
 *                                            ; results.csv quantities, optional)
 *             quick_stride = 2               ; --quick: every k-th value (default 1)
 *             quick_t_end  = 0.4             ; --quick: run.t_end (s, default 0.4)
 *             calibrate_critical_length = 0.15  ; Table 3 '*': a_c target (m) of
 *                                            ; a calibration of sigma_c^WL per run
 *             calibrate_tolerance = 0.02     ; its relative bracket width (default 0.02)
 *             calibrate_ignore = key, ...    ; keys left out of the calibrations
 *   [set]     section.key = value ...        ; fixed overrides of every run
 *   [vary]    section.key = v1, v2, ...      ; one or two keys; two make a grid
 *                                            ; (first key outer, second inner)
 *   [derive]  from_density = scapozza_sigrist  ; E and sigma_t from slab.density
 *                                            ; (Eqs. 5-6); "scapozza": E only
 *             thickness_table = 100:0.30, 150:0.40, ...  ; slab.thickness from
 *                                            ; slab.density (linear in between)
 *             wl_strength_over_load = K      ; weak_layer.compressive_strength =
 *                                            ; K rho g D cos(psi), g = 9.81 m/s^2
 *             wl_strength_for_cut = a1, a2, ...  ; one run per value (an innermost
 *                                            ; axis): sigma_c^WL = q (1 + a / l)^2, the
 *                                            ; Winkler stress criterion's strength for a
 *                                            ; critical cut a (analysis/foundation.h),
 *                                            ; q = rho g D cos(psi), l = (4 E D^3/12 / k)^(1/4)
 *             wl_foundation_stiffness = k    ; its k (Pa/m, pst calibrate weak-layer)
 *             wl_collapse_over_load = K0     ; optional (default 1): sigma_c^WL / q at a
 *                                            ; = 0, the layer's collapse under the slab (on
 *                                            ; a slope the shear lowers it: K0 > 1);
 *                                            ; sigma_c^WL = q (K0 - 1 + (1 + a / l)^2)
 *
 * Every [set] and [vary] value is checked against the parameter table when the
 * file is read (unknown key, value out of range: file, line and key named);
 * cross-key checks are left to bin/pst, whose failure is then a failed run.
 *
 * Expansion: run k (0-based, in the order of the full grid; a
 * wl_strength_for_cut list is the innermost axis: k = (i0 n1 + i1) n_cut + i_cut) has the id
 * "<name>-<kkk>" (three digits at least) and the --set list
 *     [set] entries, the varied values, the derived values, quick's run.t_end,
 *     pst sweep's own --set options,
 * in that order (later wins in bin/pst; the derived values are computed from
 * the list with the --set options applied).  Quick mode keeps, on every axis,
 * the indices 0, k, 2k, ... and the last one (k = quick_stride); ids stay
 * those of the full expansion.  The run's key is FNV-1a 64 of the base
 * scene's path and contents, the --set list, and the size and modification
 * time of bin/pst (a rebuilt program makes every result stale).
 *
 * Running: results go to DIR (default runs/sweeps/<name>, or
 * runs/sweeps/<name>-quick).  Run k is skipped when DIR/<id>/summary.json
 * exists and DIR/<id>/key.txt holds its key; otherwise its old summary and
 * key are removed and
 *     bin/pst run BASE --out DIR/<id> --threads 1 --quiet --set ...
 * is started (stdout and stderr to DIR/<id>/pst.log), at most `jobs` at once.
 * With calibrate_critical_length = A, each distinct list (minus the
 * calibrate_ignore keys) is first calibrated by
 *     bin/pst calibrate critical-length BASE --target A --tolerance T --threads 1 --set ...
 * (stdout to DIR/calibration/<key>.json, stderr to <key>.log; skipped when the
 * .json exists) and weak_layer.compressive_strength=<its value> is appended to
 * the runs' lists before their keys are made.  Calibrations share the `jobs`
 * slots with the runs and start first; a run waits only for its own.  A failed
 * calibration fails its runs (with its message), not the others.
 * key.txt is written only after the child exited 0.  A failed run is reported
 * on stderr (id, exit status, the last line of its log) and does not stop the
 * others.  Then DIR/results.csv (atomically) has one row per run: id, the
 * varied values, the derived values, the quantities of summary.json's
 * "analysis" object ("nan" when null or missing), a status (ok, skipped,
 * failed, missing), the weak layer's strength used (wl_compressive_strength_pa)
 * and a message (why it failed); DIR/plan.txt lists every calibration's and
 * run's key and command.
 * SIGINT stops launching, waits for the running children and still writes
 * results.csv; sweep_run then returns 130.
 */
#ifndef SNOWDEM_SWEEP_H
#define SNOWDEM_SWEEP_H

#include <stddef.h>
#include <stdint.h>

#define SWEEP_MAX_AXES 2
#define SWEEP_MAX_VALUES 64
#define SWEEP_MAX_SETS 48
#define SWEEP_MAX_TABLE 32
#define SWEEP_MAX_DERIVED 4
#define SWEEP_MAX_EXTRA 16                  /* --set options of pst sweep */
/* [set] + varied + derived + quick + --set */
#define SWEEP_MAX_ARGS (SWEEP_MAX_SETS + SWEEP_MAX_AXES + SWEEP_MAX_DERIVED + 1 + SWEEP_MAX_EXTRA)
#define SWEEP_TEXT 160
#define SWEEP_MAX_IGNORE 8
#define PATH_MAX_SWEEP 4096

enum { SWEEP_DERIVE_NONE = 0, SWEEP_DERIVE_E = 1, SWEEP_DERIVE_E_SIGMA_T = 2 };

typedef struct {
    char key[64];                           /* section.key */
    int n;
    char value[SWEEP_MAX_VALUES][48];       /* as written */
} SweepAxis;

typedef struct {
    char path[1024];                        /* the sweep file */
    char base_path[PATH_MAX_SWEEP];         /* base resolved against the root */
    char name[64], base[1024], title[256], figure[32], measure[64];
    int quick_stride;                       /* >= 1 */
    double quick_t_end;                     /* s */
    double calibrate_critical_length;       /* m; NaN when not given */
    double calibrate_tolerance;             /* relative width on sigma_c^WL (default 0.02) */
    int n_cal_ignore;                       /* calibrate_ignore: keys left out of */
    char cal_ignore[SWEEP_MAX_IGNORE][64];  /* a calibration's list and key */
    int n_set;
    char set[SWEEP_MAX_SETS][SWEEP_TEXT];   /* "section.key=value" */
    int n_axes;
    SweepAxis axis[SWEEP_MAX_AXES];
    int from_density;                       /* SWEEP_DERIVE_* */
    int n_table;                            /* thickness_table, ascending in rho */
    double table_rho[SWEEP_MAX_TABLE], table_d[SWEEP_MAX_TABLE];
    double wl_strength_over_load;           /* K of [derive] wl_strength_over_load; NaN: none */
    int n_cut;                              /* [derive] wl_strength_for_cut: 0 (none) or its values */
    double cut[SWEEP_MAX_VALUES];           /* m */
    double wl_foundation_stiffness;         /* Pa/m; NaN: not given */
    double wl_collapse_over_load;           /* K0 of wl_strength_for_cut (default 1) */
    int n_extra;                            /* pst sweep --set, see sweep_add_set() */
    char extra[SWEEP_MAX_EXTRA][SWEEP_TEXT];
} Sweep;

typedef struct {
    char id[96];
    int index;                              /* in the full expansion */
    int n_args;
    char arg[SWEEP_MAX_ARGS][SWEEP_TEXT];   /* "section.key=value", in order */
    char varied[SWEEP_MAX_AXES][48];        /* this run's value of each axis */
    int n_derived;
    char derived_key[SWEEP_MAX_DERIVED][32];
    char derived[SWEEP_MAX_DERIVED][32];
    uint64_t key;                           /* 0 until sweep_keys() */
} SweepRun;

typedef struct {
    int n;
    SweepRun *run;                          /* malloc'd */
} SweepPlan;

/* What sweep_run does with the plan (SweepOptions.mode). */
enum { SWEEP_RUN = 0,        /* run every job here, `jobs` at once */
       SWEEP_EMIT_PARALLEL,  /* write out_dir/jobs.txt for GNU parallel */
       SWEEP_EMIT_SLURM,     /* write out_dir/slurm/: sbatch job arrays and submit.sh */
       SWEEP_GATHER,         /* write results.csv from what is on disk */
       SWEEP_JOB };          /* run the one job SweepOptions.job */

typedef struct {
    const char *out_dir;  /* NULL: runs/sweeps/<name>[-quick] (relative to the cwd) */
    const char *pst;      /* NULL: "pst" next to the running executable (/proc/self/exe) */
    const char *root;     /* NULL: parent of the directory holding pst (the repository) */
    int jobs;             /* children at once; <= 0: 2 */
    int quick;
    int progress;         /* 0: a line per finished run when stderr is a terminal;
                           * > 0: always; < 0: never */
    const char *calibrator; /* NULL: pst; the program run as `CALIBRATOR calibrate critical-length ...`
                             * for calibrate_critical_length (a hook for tests: a fake calibration) */
    int n_sets;           /* --set section.key=value, appended to every run's list */
    const char *const *sets;
    int mode;             /* SWEEP_RUN, ... */
    const char *job;      /* SWEEP_JOB: a run id, or calibration-<key> */
} SweepOptions;

/* Reads a sweep file.  Relative base paths are checked against root (NULL:
 * the cwd).  On error writes one message (file:line: key ...) to err and
 * returns nonzero. */
int sweep_parse(Sweep *s, const char *path, const char *root, char *err, size_t errlen);

/* Adds one `pst sweep --set section.key=value` to a parsed sweep: checked
 * against the parameter table like a [set] entry, and refused for a key the
 * sweep varies or derives.  Nonzero with a message naming the option. */
int sweep_add_set(Sweep *s, const char *assignment, char *err, size_t errlen);

/* Expands a parsed sweep into its runs (keys left 0); quick as above.
 * Returns nonzero with a message (e.g. a density outside thickness_table). */
int sweep_expand(const Sweep *s, int quick, SweepPlan *plan, char *err, size_t errlen);
void sweep_plan_free(SweepPlan *plan);

/* FNV-1a 64 of n bytes, continuing from h (start with SWEEP_FNV_OFFSET). */
#define SWEEP_FNV_OFFSET 0xcbf29ce484222325ULL
uint64_t sweep_fnv1a(uint64_t h, const void *data, size_t n);

/* Fills every run's key from the base scene file (resolved path), the run's
 * arguments and the pst binary's size and mtime; nonzero with a message if
 * a file cannot be read. */
int sweep_keys(const Sweep *s, SweepPlan *plan, const char *base_path, const char *pst_path,
               char *err, size_t errlen);

/* Parses, expands, runs and collects one sweep file.  Returns 0 if every run
 * is done, 1 if some failed, 2 for bad input (nothing run), 3 for a run-time
 * failure of the runner itself, 130 when interrupted. */
int sweep_run(const char *file, const SweepOptions *o);

/* `pst sweep FILE... [--jobs N] [--out DIR] [--quick] [--set K=V]...` (argv[1] == "sweep"):
 * with several files and --out, sweep NAME goes to DIR/NAME.  Returns the
 * exit status (the worst over the files). */
int sweep_main(int argc, char **argv);

#endif
