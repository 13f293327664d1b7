/* cli.h -- the one option convention of every pst command (src/main.c, pst
 * sweep, pst advise): GNU getopt_long over the words after the command.
 *
 * Owns: the option loop and its errors, and the number parsers options use.
 *  - long options only, "--name VALUE" or "--name=VALUE" (getopt_long also
 *    takes an unambiguous prefix, "--thr 2"); "-h" is "--help";
 *  - positional arguments are returned in order among the options (the
 *    optstring starts with '-': no permutation), so "pst run --out D S.ini"
 *    and "pst run S.ini --out D" mean the same;
 *  - an unknown option or one without its value gives one message,
 *    "unknown or incomplete option '--x' (see HINT)", and the caller exits 2.
 * Each command keeps its own table of `struct option` with its own ids.
 */
#ifndef SNOWDEM_CLI_H
#define SNOWDEM_CLI_H

#include <getopt.h>
#include <stddef.h>

enum { CLI_END = -1, CLI_ERROR = -2, CLI_POSITIONAL = -3, CLI_HELP = 'h' };

typedef struct {
    int argc;
    char **argv;
    const struct option *opts;
    const char *hint;       /* where the options are documented, e.g. "pst sweep --help" */
    const char *arg;        /* the value of the option (or the positional argument) just returned */
    const char *name;       /* the option word as given, for messages */
} CliParser;

/* Parse argv[first..argc-1] (argv[first - 1] is the command word). */
void cli_begin(CliParser *p, int argc, char **argv, int first, const struct option *opts, const char *hint);
/* The next option's id (the `val` of its struct option), CLI_POSITIONAL,
 * CLI_HELP, CLI_END, or CLI_ERROR with a message in err. */
int cli_next(CliParser *p, char *err, size_t len);

/* Writes a message to err[len]; returns 1 (for `return cli_fail(...)`). */
__attribute__((format(printf, 3, 4))) int cli_fail(char *err, size_t len, const char *fmt, ...);

/* Whole-string numbers: 0, or 1 when text is not one or is outside [lo, hi]. */
int cli_long(const char *text, long lo, long hi, long *v);
int cli_double(const char *text, double lo, double hi, double *v);

#endif
