/* cli.h -- the one option grammar of every pst command (src/main.c, pst
 * sweep, pst advise, pst validate): GNU getopt_long over the words after the
 * command, with each command's own table of options.
 *
 * Owns: the option loop and its errors, and the number parsers options use.
 *  - long options only, "--name VALUE" or "--name=VALUE", written in full:
 *    an abbreviation ("--thr 2", which getopt_long alone would take for
 *    --threads) is refused, naming the option it abbreviates;
 *  - "--help" and "-h" on every command (added to its table when missing):
 *    cli_next returns CLI_HELP and the command prints its usage, exit 0;
 *  - positional arguments are returned in order among the options (the
 *    optstring starts with '-': no permutation), so "pst run --out D S.ini"
 *    and "pst run S.ini --out D" mean the same;
 *  - an option the command does not take gives one message naming the
 *    command's options, a missing value says so, and the caller exits 2
 *    (DEM_EXIT_BADINPUT) with nothing written.
 */
#ifndef SNOWDEM_CLI_H
#define SNOWDEM_CLI_H

#include <getopt.h>
#include <stddef.h>

enum { CLI_END = -1, CLI_ERROR = -2, CLI_POSITIONAL = -3, CLI_HELP = 'h' };

#define CLI_MAX_OPTIONS 40

typedef struct {
    int argc;
    char **argv;
    struct option opts[CLI_MAX_OPTIONS + 2]; /* the command's, --help added */
    const char *hint;       /* where the options are documented, e.g. "pst sweep --help" */
    const char *arg;        /* the value of the option (or the positional argument) just returned */
    const char *name;       /* the word just read ("--thread", "--out=D", "S.ini"), for messages */
} CliParser;

/* Parse argv[first..argc-1] (argv[first - 1] is the command word) with the
 * options opts (NULL-terminated; at most CLI_MAX_OPTIONS). */
void cli_begin(CliParser *p, int argc, char **argv, int first, const struct option *opts, const char *hint);
/* The next option's id (the `val` of its struct option), CLI_POSITIONAL,
 * CLI_HELP, CLI_END, or CLI_ERROR with a message in err. */
int cli_next(CliParser *p, char *err, size_t len);
/* The word after the one just read, or NULL (for hints: "--set a.b 300"). */
const char *cli_peek(const CliParser *p);
/* A --set value without its '=' followed by a word that looks like the
 * value ("--set a.b 300"): 1 with a message that shows the '='; else 0 (the
 * scene reader judges the assignment). */
int cli_assignment(const CliParser *p, const char *v, char *err, size_t len);

/* Writes a message to err[len]; returns 1 (for `return cli_fail(...)`). */
__attribute__((format(printf, 3, 4))) int cli_fail(char *err, size_t len, const char *fmt, ...);

/* Whole-string numbers: 0, or 1 when text is not one or is outside [lo, hi]. */
int cli_long(const char *text, long lo, long hi, long *v);
int cli_double(const char *text, double lo, double hi, double *v);

#endif
