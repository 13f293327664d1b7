/* outputs.h -- the table of a run's outputs (outputs.def): keys, types,
 * units and meanings, and the calls that write and read them.
 *
 * Owns: the OutputId of every summary.json member and CSV column, the JSON
 * setters that take their key and check their type from the table, the
 * readers that find a member by the table's path, CSV headers from the
 * table, and `pst --list-outputs` (docs/OUTPUTS.md).  Writing a member the
 * table types otherwise (out_num on an INT row) is a programming error and
 * stops the program; the golden run and the table's tests find it.
 *
 * Adding an output: one row in outputs.def, then one call where it is
 * computed (out_num(obj, O_analysis_my_key_m, value)); readers name the same
 * id.  OUT_KEY(group, key) is the key's text, for tables of names that must
 * stay outputs (it does not compile for a key the table lacks).
 */
#ifndef SNOWDEM_OUTPUTS_H
#define SNOWDEM_OUTPUTS_H

#include <jansson.h>
#include <stddef.h>
#include <stdio.h>

typedef enum {
#define OUTPUT_GROUP(id, file, parent, members, doc) OG_##id,
#define OUTPUT(group, key, type, unit, doc)
#include "io/outputs.def"
#undef OUTPUT_GROUP
#undef OUTPUT
    N_OUTPUT_GROUPS
} OutputGroup;

typedef enum {
#define OUTPUT_GROUP(id, file, parent, members, doc)
#define OUTPUT(group, key, type, unit, doc) O_##group##_##key,
#include "io/outputs.def"
#undef OUTPUT_GROUP
#undef OUTPUT
    N_OUTPUTS
} OutputId;

typedef enum { OT_NUM, OT_NUMINF, OT_INT, OT_BOOL, OT_STR, OT_OUTCOME, OT_OBJ, OT_LIST, OT_NAMES, OT_PARAMS } OutputType;

typedef struct {
    OutputGroup group;
    const char *key, *unit, *doc;
    OutputType type;
} OutputInfo;

typedef struct {
    const char *name, *file, *parent, *members, *doc;
} OutputGroupInfo;

extern const OutputInfo OUTPUTS[N_OUTPUTS];
extern const OutputGroupInfo OUTPUT_GROUPS[N_OUTPUT_GROUPS];

#define OUT_KEY(group, key) (#key + 0 * sizeof(char[1 + O_##group##_##key]))

/* ---- writing (jsonio.h's conventions) ---- */
void out_num(json_t *obj, OutputId id, double v);     /* NUM (null when not finite) or NUMINF */
void out_int(json_t *obj, OutputId id, long long v);  /* INT */
void out_bool(json_t *obj, OutputId id, int v);       /* BOOL */
void out_str(json_t *obj, OutputId id, const char *s); /* STR, OUTCOME */
void out_set(json_t *obj, OutputId id, json_t *value); /* OBJ, LIST, NAMES, PARAMS; takes value over */
/* A CSV file's header: its group's columns in table order, then a newline. */
void out_csv_header(FILE *f, OutputGroup g);

/* ---- reading ---- */
/* The member's dotted path in summary.json ("analysis.beam_theory.l0_m"; a
 * group standing at several members: the first) into buf; 0, or nonzero
 * for a CSV column. */
int out_path(OutputId id, char *buf, size_t len);
/* The number at the member of a summary (NUM, NUMINF: jsonio.h's ji_number,
 * "inf" accepted where the table says so) or its string (STR, OUTCOME). */
int out_number(const json_t *doc, OutputId id, double *x, const char *name, char *err, size_t len);
int out_string(const json_t *doc, OutputId id, char *out, size_t n, const char *name, char *err, size_t len);
/* The summary member whose dotted path is `path`, or -1. */
int out_find(const char *path);

/* ---- the table itself ---- */
const char *out_type_name(OutputType t);
/* The group standing at member `key` of group `parent`, or -1. */
int out_child_group(OutputGroup parent, const char *key);
/* Markdown of the whole table, file by file (pst --list-outputs). */
void out_write_markdown(FILE *f);

#endif
