/* sweep_child.c -- owns the commands of the sweep's children: the argv of a
 * run and of a calibration, their shell text (plan.txt), their keys, and
 * fork/exec with the output redirected. */
#include "sweep/sweep_internal.h"

#include "core/error.h"
#include "core/text.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

/* ---- commands of the children --------------------------------------------- */

void sw_command_add(Command *c, const char *arg)
{
    c->v[c->n++] = arg;
    c->v[c->n] = NULL;
}

void sw_command_set(Command *c, const char *assignment)
{
    sw_command_add(c, "--set");
    sw_command_add(c, assignment);
}

/* bin/pst run BASE --out RUN_DIR --threads 1 --quiet --set ... */
void sw_run_command(Command *c, const char *pst, const char *base, const char *run_dir, const SweepRun *run)
{
    c->n = 0;
    const char *head[] = { pst, "run", base, "--out", run_dir, "--threads", "1", "--quiet" };
    for (size_t k = 0; k < sizeof head / sizeof head[0]; k++) sw_command_add(c, head[k]);
    for (int k = 0; k < run->n_args; k++) sw_command_set(c, run->arg[k]);
}

/* calibrate_ignore keys, and the calibrated strength itself (appended to a
 * run's list once known). */
static int ignored_by_calibration(const Sweep *s, const char *assignment)
{
    if (sw_assigned_value(assignment, WL_STRENGTH)) return 1;
    for (int k = 0; k < s->n_cal_ignore; k++)
        if (sw_assigned_value(assignment, s->cal_ignore[k])) return 1;
    return 0;
}

/* bin/pst calibrate critical-length BASE --target A --tolerance T --threads 1
 * --set ...: the run's list without the calibrate_ignore keys. */
void sw_calibration_command(Command *c, const char *pst, const char *base, const Sweep *s, const SweepRun *run)
{
    c->n = 0;
    format_exact(c->target, sizeof c->target, s->calibrate_critical_length);
    format_exact(c->tolerance, sizeof c->tolerance, s->calibrate_tolerance);
    const char *head[] = { pst, "calibrate", "critical-length", base, "--target", c->target,
                           "--tolerance", c->tolerance, "--threads", "1" };
    for (size_t k = 0; k < sizeof head / sizeof head[0]; k++) sw_command_add(c, head[k]);
    for (int k = 0; k < run->n_args; k++)
        if (!ignored_by_calibration(s, run->arg[k])) sw_command_set(c, run->arg[k]);
}

/* The command as a shell line (--set values quoted). */
void sw_command_print(FILE *f, const Command *c)
{
    for (int k = 0; k < c->n; k++) {
        const int quoted = k > 0 && !strcmp(c->v[k - 1], "--set");
        fprintf(f, quoted ? " '%s'" : k ? " %s" : "%s", c->v[k]);
    }
}

uint64_t sw_command_key(uint64_t prefix, const Command *c, int first)
{
    for (int k = first; k < c->n; k++) prefix = sw_fnv_str(prefix, c->v[k]);
    return prefix;
}

/* Starts c with stdout to out_path and stderr to err_path (the same file if
 * equal); the child's SIGINT is the default one.  Returns its pid or -1. */
pid_t sw_spawn(const Command *c, const char *out_path, const char *err_path)
{
    fflush(NULL);
    pid_t pid = fork();
    if (pid != 0) return pid;
    int out = open(out_path, O_WRONLY | O_CREAT | O_TRUNC, 0666);
    int err = strcmp(out_path, err_path) ? open(err_path, O_WRONLY | O_CREAT | O_TRUNC, 0666) : out;
    if (out >= 0) dup2(out, 1);
    if (err >= 0) dup2(err, 2);
    signal(SIGINT, SIG_DFL);
    execv(c->v[0], (char *const *)c->v);
    fprintf(stderr, "pst sweep: cannot execute '%s': %s\n", c->v[0], strerror(errno));
    _exit(DEM_EXIT_NOEXEC);
}

int sw_decode_status(int w)
{
    if (WIFEXITED(w)) return WEXITSTATUS(w);
    if (WIFSIGNALED(w)) return 128 + WTERMSIG(w);
    return -1;
}


/* Last non-empty line of a log file, for a failure report. */
void sw_last_line(const char *path, char *out, size_t n)
{
    out[0] = '\0';
    char *text = text_read_file(path);
    if (!text) return;
    char *t = text_trim(text);
    char *nl = strrchr(t, '\n');
    snprintf(out, n, "%s", nl ? text_trim(nl + 1) : t);
    free(text);
}
