/* sweep_internal.h -- what the files of src/sweep/ share, and only they.
 *
 * The sweep is split by concern (sweep.h says what a sweep does):
 *   sweep_text.c     messages and path helpers
 *   sweep_file.c     the sweep-file reader, --set options and the expansion into runs
 *   sweep_keys.c     run and calibration keys, up-to-date checks, key.txt
 *   sweep_child.c    the commands of the children (argv, shell text, fork/exec)
 *   sweep_pool.c     the local job pool: calibrations and runs as children, sweep_run
 *   sweep_results.c  summary.json values, results.csv and plan.txt
 *   sweep_cli.c      the `pst sweep` command line
 */
#ifndef SNOWDEM_SWEEP_INTERNAL_H
#define SNOWDEM_SWEEP_INTERNAL_H

#include "core/params.h"
#include "io/outputs.h"
#include "sweep/sweep.h"

#include <stdint.h>
#include <stdio.h>
#include <sys/types.h>

#define PATHLEN 4096
#define WL_STRENGTH PARAM_KEY(weak_layer, compressive_strength) /* what a calibration gives */
#define MESSAGE_LEN 512

/* ---- sweep_text.c: messages, paths */
typedef struct {
    char *buf;
    size_t cap, len;
} Msg;

Msg sw_msg_begin(char *buf, size_t cap);
__attribute__((format(printf, 2, 3))) void sw_msg_add(Msg *m, const char *fmt, ...);
void sw_msg_clear(Msg *m);
/* dir/name into out; an empty string (and 1) if it does not fit. */
int sw_path_join(char *out, size_t n, const char *dir, const char *name);
/* Copies src into dst[n] (truncating). */
void sw_copy_text(char *dst, size_t n, const char *src);

/* ---- sweep_file.c: expansion helpers */
/* Quantities of results.csv, read from summary.json's "analysis" object
 * through the output table, and their column names (the path below
 * "analysis": "beam_theory.l0_m"). */
extern const OutputId SW_QUANTITIES[];
extern const size_t SW_N_QUANTITIES;
const char *sw_quantity_name(size_t q);
/* The value text of key in assignment "key=value", or NULL. */
const char *sw_assigned_value(const char *assignment, const char *key);
/* This run's value of key as bin/pst will see it (its list, then the sweep's --set); NULL if none. */
const char *sw_run_value(const Sweep *s, const SweepRun *run, const char *key);
int sw_add_arg(SweepRun *run, const char *key, const char *value);
/* The base scene (defaults, then the file); NULL with a message if it cannot be read. */
Params *sw_read_scene(const Sweep *s, Msg *m);

/* ---- sweep_keys.c */
#define SW_RUN_KEY_TAG "snowdem sweep key 1: pst run BASE --threads 1 --quiet"
#define SW_CALIBRATION_KEY_TAG "snowdem calibration key 1: pst calibrate critical-length BASE --threads 1"
uint64_t sw_fnv_str(uint64_t h, const char *s);
/* What every key of one kind shares: the tag, the base scene's path and
 * contents, the size and mtime of the program run. */
int sw_key_prefix(const char *tag, const Sweep *s, const char *base_path, const char *prog, uint64_t *h, Msg *m);
uint64_t sw_run_key(uint64_t prefix, const SweepRun *run);
void sw_key_text(uint64_t key, char *buf, size_t n);
int sw_file_exists(const char *path);
/* DIR/summary.json exists and DIR/key.txt holds key. */
int sw_up_to_date(const char *run_dir, uint64_t key);
int sw_write_key(const char *run_dir, uint64_t key);
/* A failed job leaves its message in RUN_DIR/failed.txt (a calibration in
 * calibration/KEY.failed), so that --gather reports it wherever it ran. */
#define SW_FAILED_FILE "failed.txt"
int sw_write_marker(const char *path, const char *text);
/* The marker's text into out[n]; nonzero when there is none. */
int sw_read_marker(const char *path, char *out, size_t n);

/* ---- sweep_child.c */
/* An argv for execv; the texts it points to outlive it. */
typedef struct {
    int n;
    const char *v[2 * SWEEP_MAX_ARGS + 24];
    char target[32], tolerance[32];
} Command;

void sw_command_add(Command *c, const char *arg);
void sw_command_set(Command *c, const char *assignment);
/* bin/pst run BASE --out RUN_DIR --threads 1 --quiet --set ... */
void sw_run_command(Command *c, const char *pst, const char *base, const char *run_dir, const SweepRun *run);
/* bin/pst calibrate critical-length BASE --target A --tolerance T --threads 1 --set ... */
void sw_calibration_command(Command *c, const char *pst, const char *base, const Sweep *s, const SweepRun *run);
/* The command as a shell line (--set values quoted). */
void sw_command_print(FILE *f, const Command *c);
uint64_t sw_command_key(uint64_t prefix, const Command *c, int first);
/* Starts c with stdout to out_path and stderr to err_path; returns its pid or -1. */
pid_t sw_spawn(const Command *c, const char *out_path, const char *err_path);
int sw_decode_status(int w);
/* Last non-empty line of a log file, for a failure report. */
void sw_last_line(const char *path, char *out, size_t n);

/* ---- sweep_runner.c: the runner's state (the pool, the scan and the emitters share it) */
enum { RS_PENDING, RS_SKIPPED, RS_RUNNING, RS_OK, RS_FAILED, RS_NOTRUN };
/* One distinct calibration of a calibrating sweep: its input is the list of
 * its first run minus the calibrate_ignore keys, shared by every run with
 * the same list. */
typedef struct {
    uint64_t key;
    int run;                /* the first run using it */
    int n_runs;
    int state;              /* RS_* */
    char value[32];         /* compressive_strength_pa (Pa) as printed, once known */
    char message[400];      /* why it failed */
} Calibration;

#define MESSAGE_LEN 512

typedef struct {
    const Sweep *s;
    SweepPlan *plan;
    const char *pst, *calibrator, *base, *out;
    const Params *scene;    /* the base scene: values no run sets */
    uint64_t run_prefix;
    char cal_dir[PATHLEN + 16];
    int n_cal;
    Calibration *cal;
    int *cal_of;            /* run -> its calibration, or -1 */
    int *state;             /* run -> RS_* */
    char (*message)[MESSAGE_LEN]; /* run -> why it failed */
    int jobs, progress;
    int n_done, n_skipped, n_failed, runtime_error;
    int cal_skipped, cal_failed;
    int bad_input;          /* a calibration file was refused: exit 2 */
} Runner;

/* One calibration per distinct list (minus calibrate_ignore); nonzero with a
 * message when the base scene cannot be read for the keys. */
int sw_plan_calibrations(Runner *R, char *err, size_t errlen);
Calibration *sw_calibration_of(const Runner *R, int r);
void sw_calibration_path(const Runner *R, const Calibration *c, const char *ext, char *out, size_t n);
/* compressive_strength_pa of a calibration's JSON output (jsonio.h), as %.8g
 * text: SW_CAL_OK, SW_CAL_MISSING (no file), or SW_CAL_BAD with a message
 * (not JSON, not an object, not a positive number). */
enum { SW_CAL_OK = 0, SW_CAL_MISSING = 1, SW_CAL_BAD = 2 };
int sw_read_calibration(const char *path, char *value, size_t n, char *err, size_t len);
/* Reports a refused document (stderr) and makes the sweep exit 2. */
void sw_bad_document(Runner *R, const char *msg);
/* results.csv's text: commas, quotes and line breaks become blanks. */
void sw_csv_clean(char *text);
/* Run r failed with this message (results.csv's text). */
__attribute__((format(printf, 3, 4))) void sw_run_failed(Runner *R, int r, const char *fmt, ...);
/* ---- sweep_pool.c: the local pool */
double sw_now_s(void);
/* The pst binary (o->pst, or next to the running executable), as an absolute path. */
int sw_find_pst(const SweepOptions *o, char *pst, size_t n);
void sw_parent_dir(char *path);

/* ---- sweep_results.c */
/* results.csv (atomically); DEM_EXIT_BADINPUT, and no file, when a done
 * run's summary.json is not a sound run record (message on stderr). */
int sw_csv_write(const Runner *R);
int sw_plan_write(const Runner *R, int quick); /* 0, or DEM_EXIT_RUNTIME when it cannot be written */
/* Every job's state from what is on disk: calibrations RS_SKIPPED (done, value
 * read), RS_FAILED (marker) or RS_NOTRUN; runs likewise, with the calibrated
 * strength appended and the key made once the calibration is done. */
void sw_scan(Runner *R);
/* --gather: sw_scan, then results.csv; missing and failed jobs on stderr.
 * 0 when every run is done, else 1. */
int sw_gather(Runner *R);

/* ---- sweep_emit.c */
/* --emit parallel|slurm (o->mode): the jobs that are not up to date, for the engine. */
int sw_emit(Runner *R, const SweepOptions *o, const char *file, char *err, size_t errlen);

#endif
