/* params.h -- scene parameters: struct, parsing, validation, printing.
 *
 * Owns: the Params struct generated from params.def, reading an INI scene
 * (inih), command-line overrides (--set section.key=value), range checks and
 * the errors they raise (file, line, key, allowed range), and writing the
 * parameters back out (JSON run record, --list-keys documentation).
 */
#ifndef SNOWDEM_PARAMS_H
#define SNOWDEM_PARAMS_H

#include <jansson.h>
#include <stdio.h>

enum { SAW_BLADE = 0, SAW_CUT = 1 };
enum { WL_FORM_LAMBDA = 0, WL_FORM_TRIANGLE = 1 };
#define PARAM_MAX_TIMES 32

typedef struct {
    int n;
    int automatic;          /* FRAMES "auto": the run's own events pick the times (n = 0) */
    double t[PARAM_MAX_TIMES];
} TimeList;

#define PT_DBL double
#define PT_DBLINF double
#define PT_INT int
#define PT_BOOL int
#define PT_SAWMODE int
#define PT_WLFORM int
#define PT_TIMES TimeList
#define PT_FRAMES TimeList

typedef struct {
#define PARAM(sec, key, type, def, lo, hi, unit, doc) PT_##type sec##_##key;
#include "core/params.def"
#undef PARAM
} Params;

/* The row of every key, and the key's "section.key" text for code that names
 * a key (a --set it writes): PARAM_KEY(slab, density) does not compile for a
 * key the table lacks. */
enum {
#define PARAM(sec, key, type, def, lo, hi, unit, doc) P_##sec##_##key,
#include "core/params.def"
#undef PARAM
    N_PARAMS
};
#define PARAM_KEY(sec, key) (#sec "." #key + 0 * sizeof(char[1 + P_##sec##_##key]))

/* Set every field to its table default. */
void params_defaults(Params *p);

/* Read an INI scene over the current values.  On error writes one message to
 * err (file:line: key ... allowed ...) and returns nonzero. */
int params_read_file(Params *p, const char *path, char *err, size_t errlen);

/* Apply one "section.key=value" override; on error fills err, returns nonzero. */
int params_set(Params *p, const char *assignment, char *err, size_t errlen);

/* Whether "section.key" names a scene key of the table. */
int params_has_key(const char *name);

/* A Params struct read raw (a checkpoint): every field a value its key
 * allows (range, finite, word, ascending times), then params_check; nonzero
 * with "section.key = value is not ..." in err. */
int params_validate(const Params *p, char *err, size_t errlen);

/* Cross-key consistency checks that need no scene (e.g. D_wl >= 2 r). */
int params_check(const Params *p, char *err, size_t errlen);

/* JSON object of all parameters ("section": {"key": value, ...}; jsonio.h). */
json_t *params_json(const Params *p);

/* Markdown table of every key: section, key, default, allowed range, unit, doc. */
void params_write_markdown(FILE *f);

#endif
