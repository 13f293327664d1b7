/* outputs.c -- the output table and its setters, readers and printer.  See outputs.h. */
#include "io/outputs.h"

#include <ctype.h>
#include <string.h>

#include "core/error.h"
#include "io/jsonio.h"

const OutputGroupInfo OUTPUT_GROUPS[N_OUTPUT_GROUPS] = {
#define OUTPUT_GROUP(id, file, parent, members, doc) {#id, file, parent, members, doc},
#define OUTPUT(group, key, type, unit, doc)
#include "io/outputs.def"
#undef OUTPUT_GROUP
#undef OUTPUT
};

const OutputInfo OUTPUTS[N_OUTPUTS] = {
#define OUTPUT_GROUP(id, file, parent, members, doc)
#define OUTPUT(group, key, type, unit, doc) {OG_##group, #key, unit, doc, OT_##type},
#include "io/outputs.def"
#undef OUTPUT_GROUP
#undef OUTPUT
};

const char *out_type_name(OutputType t)
{
    static const char *const names[] = {"number", "number or \"inf\"", "integer", "boolean", "string",
                                        "END, SF, ARR or NONE", "object", "list of objects", "list of strings",
                                        "object (pst --list-keys)"};
    return t >= 0 && t <= OT_PARAMS ? names[t] : "?";
}

/* A setter used on a row of another type: the writer and the table disagree. */
static const OutputInfo *row_of(OutputId id, OutputType a, OutputType b)
{
    DEM_CHECK(id >= 0 && id < N_OUTPUTS, "output id %d outside the table", (int)id);
    const OutputInfo *o = &OUTPUTS[id];
    DEM_CHECK(o->type == a || o->type == b, "output %s.%s is a %s in src/io/outputs.def, written as a %s",
              OUTPUT_GROUPS[o->group].name, o->key, out_type_name(o->type), out_type_name(a));
    return o;
}

void out_num(json_t *obj, OutputId id, double v)
{
    const OutputInfo *o = row_of(id, OT_NUM, OT_NUMINF);
    if (o->type == OT_NUMINF) jo_num_inf(obj, o->key, v);
    else jo_num(obj, o->key, v);
}

void out_int(json_t *obj, OutputId id, long long v) { jo_int(obj, row_of(id, OT_INT, OT_INT)->key, v); }

void out_bool(json_t *obj, OutputId id, int v) { jo_bool(obj, row_of(id, OT_BOOL, OT_BOOL)->key, v); }

void out_str(json_t *obj, OutputId id, const char *s) { jo_str(obj, row_of(id, OT_STR, OT_OUTCOME)->key, s); }

void out_set(json_t *obj, OutputId id, json_t *value)
{
    const OutputInfo *o = &OUTPUTS[id];
    if (o->type == OT_NAMES || o->type == OT_PARAMS) row_of(id, o->type, o->type);
    else row_of(id, OT_OBJ, OT_LIST);
    jo_set(obj, o->key, value);
}

void out_csv_header(FILE *f, OutputGroup g)
{
    int first = 1;
    for (int k = 0; k < N_OUTPUTS; k++)
        if (OUTPUTS[k].group == g) {
            fprintf(f, "%s%s", first ? "" : ",", OUTPUTS[k].key);
            first = 0;
        }
    fputc('\n', f);
}

/* ---- paths ---------------------------------------------------------------- */

static int group_by_name(const char *name)
{
    for (int g = 0; g < N_OUTPUT_GROUPS; g++)
        if (!strcmp(OUTPUT_GROUPS[g].name, name)) return g;
    return -1;
}

/* Whether `key` is one of the space-separated words of `members`. */
static int is_member(const char *members, const char *key)
{
    const size_t n = strlen(key);
    for (const char *p = members; (p = strstr(p, key)) != NULL; p += n)
        if ((p == members || p[-1] == ' ') && (p[n] == '\0' || p[n] == ' ')) return 1;
    return 0;
}

int out_child_group(OutputGroup parent, const char *key)
{
    for (int g = 0; g < N_OUTPUT_GROUPS; g++)
        if (!strcmp(OUTPUT_GROUPS[g].parent, OUTPUT_GROUPS[parent].name) && is_member(OUTPUT_GROUPS[g].members, key))
            return g;
    return -1;
}

/* The dotted path of group g in summary.json into buf (used bytes), "" for
 * the top level; -1 for a CSV file's group. */
static int group_path(int g, char *buf, size_t len)
{
    const OutputGroupInfo *gi = &OUTPUT_GROUPS[g];
    if (strcmp(gi->file, "summary.json")) return -1;
    if (!gi->parent[0]) {
        buf[0] = '\0';
        return 0;
    }
    const int used = group_path(group_by_name(gi->parent), buf, len);
    const int word = (int)strcspn(gi->members, " ");
    return used + snprintf(buf + used, len - (size_t)used, "%s%.*s", used ? "." : "", word, gi->members);
}

int out_path(OutputId id, char *buf, size_t len)
{
    const int used = group_path(OUTPUTS[id].group, buf, len);
    if (used < 0) return 1;
    snprintf(buf + used, len - (size_t)used, "%s%s", used ? "." : "", OUTPUTS[id].key);
    return 0;
}

int out_find(const char *path)
{
    char p[256];
    for (int k = 0; k < N_OUTPUTS; k++)
        if (out_path((OutputId)k, p, sizeof p) == 0 && !strcmp(p, path)) return k;
    return -1;
}

int out_number(const json_t *doc, OutputId id, double *x, const char *name, char *err, size_t len)
{
    char path[256];
    const OutputInfo *o = row_of(id, OT_NUM, OT_NUMINF);
    out_path(id, path, sizeof path);
    return ji_number(doc, path, o->type == OT_NUMINF, x, name, err, len);
}

int out_string(const json_t *doc, OutputId id, char *out, size_t n, const char *name, char *err, size_t len)
{
    char path[256];
    row_of(id, OT_STR, OT_OUTCOME);
    out_path(id, path, sizeof path);
    return ji_string(doc, path, out, n, name, err, len);
}

/* ---- the table as Markdown ------------------------------------------------- */

static void write_md_group(FILE *f, int g)
{
    const OutputGroupInfo *gi = &OUTPUT_GROUPS[g];
    char path[256] = "";
    const char *more = strchr(gi->members, ' ');
    fprintf(f, "\n## %s", gi->file);
    if (group_path(g, path, sizeof path) > 0) fprintf(f, ": %s", path);
    if (more) fprintf(f, " (the same members at %s)", more + 1);
    fprintf(f, "\n\n%c%s.\n\n", toupper((unsigned char)gi->doc[0]), gi->doc + 1);
    fprintf(f, "| %s | type | unit | meaning |\n|---|---|---|---|\n", strcmp(gi->file, "summary.json") ? "column" : "key");
    for (int k = 0; k < N_OUTPUTS; k++) {
        const OutputInfo *o = &OUTPUTS[k];
        if ((int)o->group != g) continue;
        fprintf(f, "| `%s` | %s | %s | ", o->key, out_type_name(o->type), o->unit);
        for (const char *c = o->doc; *c; c++) {
            if (*c == '|') fputc('\\', f);
            fputc(*c, f);
        }
        fputs(" |\n", f);
    }
}

void out_write_markdown(FILE *f)
{
    fprintf(f, "# Outputs of a run\n\n"
               "Every member of summary.json and every column of a run's CSV files, from the table\n"
               "src/io/outputs.def (`bin/pst --list-outputs` prints this page; tests/test_outputs.c\n"
               "checks that it is current and that a run writes only what the table names).\n");
    for (int g = 0; g < N_OUTPUT_GROUPS; g++) write_md_group(f, g);
}
