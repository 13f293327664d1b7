/* sweep_file.c -- owns the sweep file: the reader (inih, over the line layer of
 * src/core/inifile.h shared with the scene reader), the checks of every
 * [set]/[vary]/[derive] entry against the parameter table, pst sweep --set,
 * the empirical relations of core/snow.h, and the expansion into runs
 * (sweep_parse, sweep_add_set, sweep_expand; sweep.h). */
#include "sweep/sweep_internal.h"

#include "core/error.h"
#include "core/inifile.h"
#include "core/snow.h"
#include "core/text.h"

#include <ini.h>

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

/* Quantities of results.csv: members of summary.json's "analysis" object
 * (io/outputs.def), in column order. */
const OutputId SW_QUANTITIES[] = {
    O_analysis_critical_length_m, O_analysis_crack_speed_mps, O_analysis_crack_speed_wl_front_mps, O_analysis_outcome,
    O_analysis_propagation_distance_m, O_analysis_sigma_xx_max_pa, O_beam_theory_sigma_xx_max_pa,
    O_beam_theory_propagation_distance_m, O_analysis_collapse_height_m, O_analysis_elastic_wave_speed_mps,
    O_analysis_wl_front_end_time_s, O_analysis_slab_fracture_x_m, O_analysis_slab_fracture_time_s,
    O_analysis_arrest_distance_m, O_analysis_arrest_time_s, O_analysis_wl_front_max_m, O_analysis_wl_front_at_slab_fracture_m,
};
const size_t SW_N_QUANTITIES = sizeof SW_QUANTITIES / sizeof SW_QUANTITIES[0];

const char *sw_quantity_name(size_t q)
{
    static char name[sizeof SW_QUANTITIES / sizeof SW_QUANTITIES[0]][128];
    static const char below[] = "analysis.";
    if (!name[q][0]) {
        char path[128];
        out_path(SW_QUANTITIES[q], path, sizeof path);
        DEM_CHECK(!strncmp(path, below, sizeof below - 1), "sweep quantity %s is not below analysis", path);
        snprintf(name[q], sizeof name[q], "%s", path + sizeof below - 1);
    }
    return name[q];
}


/* ---- the reader ----------------------------------------------------------- */

static const char *const SECTIONS[] = { "sweep", "set", "vary", "derive" };
#define N_SECTIONS (sizeof SECTIONS / sizeof SECTIONS[0])
static const char KNOWN_SECTIONS[] = "sweep, set, vary, derive";
static const char KNOWN_SWEEP_KEYS[] =
    "name, base, title, figure, measure, quick_stride, quick_t_end, calibrate_critical_length, "
    "calibrate_tolerance, calibrate_ignore";
static const char *const SWEEP_KEYS[] = { "name", "base", "title", "figure", "measure", "quick_stride",
                                          "quick_t_end", "calibrate_critical_length", "calibrate_tolerance",
                                          "calibrate_ignore" };
#define N_SWEEP_KEYS (sizeof SWEEP_KEYS / sizeof SWEEP_KEYS[0])
enum { SK_CALIBRATE = 7 }; /* index of calibrate_critical_length in SWEEP_KEYS */
static const char KNOWN_DERIVE_KEYS[] =
    "from_density, thickness_table, wl_strength_over_load, wl_strength_for_cut, wl_foundation_stiffness, "
    "wl_collapse_over_load";

typedef struct {
    IniLines in;            /* the lines, counted (inifile.h) */
    const char *path;
    Sweep *s;
    Msg *m;
    int failed, fail_line;
    /* lines where things were given, for later messages (0: not given) */
    int line_name, line_base, line_measure, line_from_density, line_table, line_over_load, line_cut, line_stiffness;
    int line_collapse;
    int line_set[SWEEP_MAX_SETS], line_axis[SWEEP_MAX_AXES];
    int line_sweep_key[N_SWEEP_KEYS];
    Params scratch; /* for checking [set] and [vary] values */
} Reader;

static void reader_fail(Reader *r)
{
    if (r->failed) return;
    r->failed = 1;
    r->fail_line = r->in.line;
}

__attribute__((format(printf, 2, 3)))
static int fail_here(Reader *r, const char *fmt, ...)
{
    sw_msg_add(r->m, "%s:%d: ", r->path, r->in.line);
    if (r->m->len + 1 < r->m->cap) {
        va_list ap;
        va_start(ap, fmt);
        int n = vsnprintf(r->m->buf + r->m->len, r->m->cap - r->m->len, fmt, ap);
        va_end(ap);
        if (n > 0) r->m->len += (size_t)n;
        if (r->m->len > r->m->cap - 1) r->m->len = r->m->cap - 1;
    }
    reader_fail(r);
    return 0; /* inih: stop this handler with an error */
}

static int section_index(const char *name, size_t n)
{
    for (size_t k = 0; k < N_SECTIONS; k++)
        if (strlen(SECTIONS[k]) == n && strncmp(SECTIONS[k], name, n) == 0) return (int)k;
    return -1;
}

/* Lines are fed to inih one by one (inifile.h); section headers are checked
 * here, since inih reports only keys. */
static char *read_line(char *str, int num, void *stream)
{
    Reader *r = stream;
    if (r->failed) return NULL;
    const int got = ini_next_line(&r->in, str, num);
    if (got == INI_TOO_LONG)
        sw_msg_add(r->m, "%s:%d: line is longer than %d characters (split the list over two sweep files, "
                "or shorten the numbers)", r->path, r->in.line, num - 3);
    if (got == INI_NUL) sw_msg_add(r->m, "%s:%d: the line holds a NUL byte (a sweep file is a text file)", r->path, r->in.line);
    if (got == INI_DUPLICATE)
        sw_msg_add(r->m, "%s:%d: section %s is given twice (first at line %d); give each section once", r->path,
                   r->in.line, r->in.dup, r->in.dup_line);
    if (got < 0) reader_fail(r);
    if (got != INI_LINE) return NULL;
    if (str[0] == '[') {
        const char *close = strchr(str, ']');
        if (close && section_index(str + 1, (size_t)(close - str - 1)) < 0) {
            sw_msg_add(r->m, "%s:%d: unknown section [%.*s]; known sections: %s", r->path, r->in.line,
                    (int)(close - str - 1), str + 1, KNOWN_SECTIONS);
            reader_fail(r);
            return NULL;
        }
    }
    return str;
}

/* Checks "section.key=value" against the parameter table.  params_set's
 * message starts with "--set ASSIGNMENT: "; that part is replaced by
 * our own location. */
static int check_assignment(Reader *r, const char *assignment, const char *context)
{
    char err[1024];
    if (params_set(&r->scratch, assignment, err, sizeof err) == 0) return 1;
    const char *why = err;
    char prefix[SWEEP_TEXT + 16];
    snprintf(prefix, sizeof prefix, "--set %s: ", assignment);
    if (strncmp(err, prefix, strlen(prefix)) == 0) why += strlen(prefix);
    return fail_here(r, "%s%s", context, why);
}

static int valid_param_name(const char *name)
{
    const char *dot = strchr(name, '.');
    return dot && dot != name && dot[1] != '\0' && !strchr(dot + 1, '.');
}

static int store_text(Reader *r, char *dst, size_t cap, const char *key, const char *value)
{
    if (strlen(value) >= cap)
        return fail_here(r, "sweep.%s is longer than %zu characters", key, cap - 1);
    snprintf(dst, cap, "%s", value);
    return 1;
}

static int parse_positive(Reader *r, const char *key, const char *value, double lo, double hi,
                          double *x)
{
    char *end;
    *x = strtod(value, &end);
    if (end == value || *end != '\0' || !(*x >= lo && *x <= hi))
        return fail_here(r, "sweep.%s = %s is not a number in %g .. %g", key, value[0] ? value : "(empty)",
                         lo, hi);
    return 1;
}

/* "key1, key2" of scene keys left out of the calibrations. */
static int parse_ignore(Reader *r, const char *value)
{
    Sweep *s = r->s;
    char copy[1024];
    snprintf(copy, sizeof copy, "%s", value);
    char *save = NULL;
    for (char *t = strtok_r(copy, ",", &save); t; t = strtok_r(NULL, ",", &save)) {
        const char *key = text_trim(t);
        if (!params_has_key(key))
            return fail_here(r, "sweep.calibrate_ignore: '%s' is not a scene key (allowed section.key, "
                             "e.g. slab.tensile_strength; see pst --list-keys)", key);
        if (s->n_cal_ignore == SWEEP_MAX_IGNORE)
            return fail_here(r, "sweep.calibrate_ignore has more than %d keys", SWEEP_MAX_IGNORE);
        sw_copy_text(s->cal_ignore[s->n_cal_ignore++], sizeof s->cal_ignore[0], key);
    }
    return 1;
}

static int on_sweep_key(Reader *r, const char *name, const char *value)
{
    Sweep *s = r->s;
    int k = -1;
    for (int i = 0; i < (int)N_SWEEP_KEYS; i++)
        if (!strcmp(name, SWEEP_KEYS[i])) k = i;
    if (k < 0) return fail_here(r, "unknown key '%s' in section [sweep]; known keys: %s", name, KNOWN_SWEEP_KEYS);
    if (r->line_sweep_key[k])
        return fail_here(r, "sweep.%s is given twice (first at line %d)", name, r->line_sweep_key[k]);
    r->line_sweep_key[k] = r->in.line;
    switch (k) {
    case 0:
        r->line_name = r->in.line;
        if (!value[0] || value[0] == '.' || strspn(value, "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz"
                                                           "0123456789_.-") != strlen(value))
            return fail_here(r, "sweep.name = %s is not a name (allowed letters, digits, '_', '-', '.'; "
                             "not starting with '.')", value[0] ? value : "(empty)");
        return store_text(r, s->name, 40, name, value);
    case 1:
        r->line_base = r->in.line;
        if (!value[0]) return fail_here(r, "sweep.base = (empty) is not a scene file");
        return store_text(r, s->base, sizeof s->base, name, value);
    case 2: return store_text(r, s->title, sizeof s->title, name, value);
    case 3: return store_text(r, s->figure, sizeof s->figure, name, value);
    case 4: {
        r->line_measure = r->in.line;
        for (size_t q = 0; q < SW_N_QUANTITIES; q++)
            if (!strcmp(value, sw_quantity_name(q))) return store_text(r, s->measure, sizeof s->measure, name, value);
        char known[512];
        Msg m = sw_msg_begin(known, sizeof known);
        for (size_t q = 0; q < SW_N_QUANTITIES; q++) sw_msg_add(&m, "%s%s", q ? ", " : "", sw_quantity_name(q));
        return fail_here(r, "sweep.measure = %s is not a quantity of results.csv (allowed %s)",
                         value[0] ? value : "(empty)", known);
    }
    case 5: {
        char *end;
        long v = strtol(value, &end, 10);
        if (end == value || *end != '\0' || v < 1 || v > SWEEP_MAX_VALUES)
            return fail_here(r, "sweep.quick_stride = %s is not an integer in 1 .. %d", value[0] ? value : "(empty)",
                             SWEEP_MAX_VALUES);
        s->quick_stride = (int)v;
        return 1;
    }
    case 6: return parse_positive(r, name, value, 1e-5, 100, &s->quick_t_end);
    case SK_CALIBRATE: return parse_positive(r, name, value, 1e-4, 50, &s->calibrate_critical_length);
    case 8: return parse_positive(r, name, value, 1e-6, 0.5, &s->calibrate_tolerance);
    case 9: return parse_ignore(r, value);
    }
    return 1;
}

static int on_set_key(Reader *r, const char *name, const char *value)
{
    Sweep *s = r->s;
    if (!valid_param_name(name))
        return fail_here(r, "[set] key '%s' is not of the form section.key (e.g. slab.density)", name);
    size_t n = strlen(name);
    for (int k = 0; k < s->n_set; k++)
        if (!strncmp(s->set[k], name, n) && s->set[k][n] == '=')
            return fail_here(r, "[set] %s is given twice (first at line %d)", name, r->line_set[k]);
    if (s->n_set == SWEEP_MAX_SETS) return fail_here(r, "[set] has more than %d keys", SWEEP_MAX_SETS);
    if (n + strlen(value) + 2 > SWEEP_TEXT)
        return fail_here(r, "[set] %s = %s is longer than %d characters", name, value, SWEEP_TEXT - 2);
    char a[SWEEP_TEXT];
    memcpy(a, name, n);
    a[n] = '=';
    sw_copy_text(a + n + 1, sizeof a - n - 1, value);
    if (!check_assignment(r, a, "")) return 0;
    r->line_set[s->n_set] = r->in.line;
    sw_copy_text(s->set[s->n_set++], SWEEP_TEXT, a);
    return 1;
}

static int on_vary_key(Reader *r, const char *name, const char *value)
{
    Sweep *s = r->s;
    if (!valid_param_name(name))
        return fail_here(r, "[vary] key '%s' is not of the form section.key (e.g. slab.density)", name);
    for (int a = 0; a < s->n_axes; a++)
        if (!strcmp(s->axis[a].key, name))
            return fail_here(r, "[vary] %s is given twice (first at line %d)", name, r->line_axis[a]);
    if (s->n_axes == SWEEP_MAX_AXES)
        return fail_here(r, "[vary] %s: at most %d keys may vary (first at line %d, second at line %d)", name,
                         SWEEP_MAX_AXES, r->line_axis[0], r->line_axis[1]);
    if (strlen(name) >= sizeof s->axis[0].key) return fail_here(r, "[vary] key '%s' is too long", name);
    SweepAxis *ax = &s->axis[s->n_axes];
    memset(ax, 0, sizeof *ax);
    snprintf(ax->key, sizeof ax->key, "%s", name);
    char copy[1024];
    snprintf(copy, sizeof copy, "%s", value);
    char *p = copy;
    if (!text_trim(p)[0]) return fail_here(r, "[vary] %s has no values (allowed a comma list, e.g. 100, 200, 300)", name);
    for (int index = 1;; index++) {
        char *comma = strchr(p, ',');
        if (comma) *comma = '\0';
        char *v = text_trim(p);
        if (!v[0]) return fail_here(r, "[vary] %s: entry %d is empty", name, index);
        if (ax->n == SWEEP_MAX_VALUES) return fail_here(r, "[vary] %s has more than %d values", name, SWEEP_MAX_VALUES);
        if (strlen(v) >= sizeof ax->value[0]) return fail_here(r, "[vary] %s: entry %d is too long", name, index);
        for (int k = 0; k < ax->n; k++)
            if (!strcmp(ax->value[k], v))
                return fail_here(r, "[vary] %s: entry %d = %s repeats entry %d", name, index, v, k + 1);
        char a[SWEEP_TEXT], ctx[64];
        snprintf(a, sizeof a, "%s=%s", name, v);
        snprintf(ctx, sizeof ctx, "[vary] entry %d: ", index);
        if (!check_assignment(r, a, ctx)) return 0;
        snprintf(ax->value[ax->n++], sizeof ax->value[0], "%s", v);
        if (!comma) break;
        p = comma + 1;
    }
    r->line_axis[s->n_axes++] = r->in.line;
    return 1;
}

/* "rho:D, rho:D, ..." with rho strictly ascending; D checked as slab.thickness. */
static int parse_table(Reader *r, const char *value)
{
    Sweep *s = r->s;
    char copy[1024];
    snprintf(copy, sizeof copy, "%s", value);
    char *p = copy;
    s->n_table = 0;
    for (int index = 1;; index++) {
        char *comma = strchr(p, ',');
        if (comma) *comma = '\0';
        char *e = text_trim(p), *end;
        double rho = strtod(e, &end);
        char *colon = end + strspn(end, " \t");
        if (end == e || *colon != ':' || !isfinite(rho))
            return fail_here(r, "derive.thickness_table: entry %d '%s' is not density:thickness "
                             "(e.g. 100:0.30, 150:0.40)", index, e);
        char *dtext = text_trim(colon + 1);
        double d = strtod(dtext, &end);
        if (end == dtext || *end != '\0' || !isfinite(d))
            return fail_here(r, "derive.thickness_table: entry %d '%s' is not density:thickness "
                             "(e.g. 100:0.30, 150:0.40)", index, e);
        if (s->n_table == SWEEP_MAX_TABLE)
            return fail_here(r, "derive.thickness_table has more than %d entries", SWEEP_MAX_TABLE);
        if (s->n_table > 0 && !(rho > s->table_rho[s->n_table - 1]))
            return fail_here(r, "derive.thickness_table: entry %d: density %g does not follow %g "
                             "(allowed ascending densities)", index, rho, s->table_rho[s->n_table - 1]);
        char a[SWEEP_TEXT], ctx[64];
        snprintf(a, sizeof a, "slab.density=%.*s", (int)(colon - e), e);
        text_trim(a);
        snprintf(ctx, sizeof ctx, "derive.thickness_table entry %d: ", index);
        if (!check_assignment(r, a, ctx)) return 0;
        snprintf(a, sizeof a, "slab.thickness=%s", dtext);
        if (!check_assignment(r, a, ctx)) return 0;
        s->table_rho[s->n_table] = rho;
        s->table_d[s->n_table++] = d;
        if (!comma) break;
        p = comma + 1;
    }
    return 1;
}

/* "a1, a2, ...": critical cuts (m), positive and ascending, at most SWEEP_MAX_VALUES. */
static int parse_cuts(Reader *r, const char *value)
{
    Sweep *s = r->s;
    char copy[1024];
    snprintf(copy, sizeof copy, "%s", value);
    char *p = copy;
    for (int index = 1;; index++) {
        char *comma = strchr(p, ','), *end;
        if (comma) *comma = '\0';
        char *e = text_trim(p);
        const double a = strtod(e, &end);
        if (end == e || *end != '\0' || !(a > 0.0 && a < 100.0))
            return fail_here(r, "derive.wl_strength_for_cut: entry %d '%s' is not a cut length in (0, 100) m", index, e);
        if (s->n_cut == SWEEP_MAX_VALUES)
            return fail_here(r, "derive.wl_strength_for_cut has more than %d values", SWEEP_MAX_VALUES);
        if (s->n_cut > 0 && !(a > s->cut[s->n_cut - 1]))
            return fail_here(r, "derive.wl_strength_for_cut: entry %d: %g does not follow %g (allowed ascending cuts)",
                             index, a, s->cut[s->n_cut - 1]);
        s->cut[s->n_cut++] = a;
        if (!comma) break;
        p = comma + 1;
    }
    return 1;
}

static int on_derive_key(Reader *r, const char *name, const char *value)
{
    Sweep *s = r->s;
    if (!strcmp(name, "from_density")) {
        if (r->line_from_density)
            return fail_here(r, "derive.from_density is given twice (first at line %d)", r->line_from_density);
        r->line_from_density = r->in.line;
        if (!strcasecmp(value, "scapozza_sigrist")) s->from_density = SWEEP_DERIVE_E_SIGMA_T;
        else if (!strcasecmp(value, "scapozza")) s->from_density = SWEEP_DERIVE_E;
        else if (!strcasecmp(value, "none")) s->from_density = SWEEP_DERIVE_NONE;
        else
            return fail_here(r, "derive.from_density = %s is not a rule (allowed scapozza_sigrist: E and "
                             "sigma_t from slab.density; scapozza: E only; none)", value[0] ? value : "(empty)");
        return 1;
    }
    if (!strcmp(name, "thickness_table")) {
        if (r->line_table)
            return fail_here(r, "derive.thickness_table is given twice (first at line %d)", r->line_table);
        r->line_table = r->in.line;
        if (!value[0]) return fail_here(r, "derive.thickness_table = (empty): allowed density:thickness list");
        return parse_table(r, value);
    }
    if (!strcmp(name, "wl_strength_for_cut")) {
        if (r->line_cut)
            return fail_here(r, "derive.wl_strength_for_cut is given twice (first at line %d)", r->line_cut);
        r->line_cut = r->in.line;
        return parse_cuts(r, value);
    }
    static const struct {
        const char *name;
        double lo, hi;
        const char *what;
    } NUMBERS[] = {
        { "wl_strength_over_load", 1e-3, 1e3, "a number in 0.001 .. 1000 (the ratio sigma_c^WL / (rho g D cos psi))" },
        { "wl_foundation_stiffness", 1e-300, 1e300, "a positive number (Pa/m, the weak layer's compressive stiffness of "
                                                    "pst calibrate weak-layer)" },
        { "wl_collapse_over_load", 0.1, 100, "a number in 0.1 .. 100 (sigma_c^WL / (rho g D cos psi) at which the layer "
                                             "collapses)" },
    };
    double *field[] = { &s->wl_strength_over_load, &s->wl_foundation_stiffness, &s->wl_collapse_over_load };
    int *line[] = { &r->line_over_load, &r->line_stiffness, &r->line_collapse };
    for (size_t k = 0; k < sizeof NUMBERS / sizeof NUMBERS[0]; k++) {
        if (strcmp(name, NUMBERS[k].name)) continue;
        if (*line[k]) return fail_here(r, "derive.%s is given twice (first at line %d)", name, *line[k]);
        *line[k] = r->in.line;
        char *end;
        *field[k] = strtod(value, &end);
        if (end == value || *end != '\0' || !(*field[k] >= NUMBERS[k].lo && *field[k] <= NUMBERS[k].hi))
            return fail_here(r, "derive.%s = %s is not %s", name, value[0] ? value : "(empty)", NUMBERS[k].what);
        return 1;
    }
    return fail_here(r, "unknown key '%s' in section [derive]; known keys: %s", name, KNOWN_DERIVE_KEYS);
}

static int on_entry(void *user, const char *section, const char *name, const char *value)
{
    Reader *r = user;
    if (r->failed) return 0;
    if (!section[0])
        return fail_here(r, "key outside any section: '%s' comes before the first [section] header", name);
    if (!strcmp(section, "sweep")) return on_sweep_key(r, name, value);
    if (!strcmp(section, "set")) return on_set_key(r, name, value);
    if (!strcmp(section, "vary")) return on_vary_key(r, name, value);
    if (!strcmp(section, "derive")) return on_derive_key(r, name, value);
    return fail_here(r, "unknown section [%s]; known sections: %s", section, KNOWN_SECTIONS);
}

static void msg_syntax_error(Reader *r, int line)
{
    char text[1024];
    ini_syntax_error(r->in.f, r->path, line, text, sizeof text);
    sw_msg_clear(r->m);
    sw_msg_add(r->m, "%s", text);
}

/* Index of the [set] entry for key (section.key), or -1. */
static int set_index(const Sweep *s, const char *key)
{
    size_t n = strlen(key);
    for (int k = 0; k < s->n_set; k++)
        if (!strncmp(s->set[k], key, n) && s->set[k][n] == '=') return k;
    return -1;
}

static int axis_index(const Sweep *s, const char *key)
{
    for (int a = 0; a < s->n_axes; a++)
        if (!strcmp(s->axis[a].key, key)) return a;
    return -1;
}

/* from_density, thickness_table, wl_strength_over_load, wl_strength_for_cut */
enum { DERIVE_BY_RULE, DERIVE_BY_TABLE, DERIVE_BY_LOAD, DERIVE_BY_CUT };

/* The keys [derive] adds to every run, in the order they are added, and the
 * [derive] entry adding each; returns their number. */
static int derived_keys(const Sweep *s, const char *key[SWEEP_MAX_DERIVED], int rule[SWEEP_MAX_DERIVED])
{
    int n = 0;
    if (s->from_density != SWEEP_DERIVE_NONE) { key[n] = "slab.youngs_modulus"; rule[n++] = DERIVE_BY_RULE; }
    if (s->from_density == SWEEP_DERIVE_E_SIGMA_T) { key[n] = "slab.tensile_strength"; rule[n++] = DERIVE_BY_RULE; }
    if (s->n_table > 0) { key[n] = "slab.thickness"; rule[n++] = DERIVE_BY_TABLE; }
    if (isfinite(s->wl_strength_over_load)) { key[n] = WL_STRENGTH; rule[n++] = DERIVE_BY_LOAD; }
    if (s->n_cut > 0) { key[n] = WL_STRENGTH; rule[n++] = DERIVE_BY_CUT; }
    return n;
}

static void resolve_base(const Sweep *s, const char *root, char *out, size_t n)
{
    if (s->base[0] == '/' || !root || !root[0]) sw_copy_text(out, n, s->base);
    else sw_path_join(out, n, root, s->base);
}

/* wl_strength_for_cut needs its stiffness, and gives the strength alone. */
static int check_cut_rule(Reader *r)
{
    const Sweep *s = r->s;
    if (!r->line_cut && !r->line_stiffness && !r->line_collapse) return 0;
    if (!r->line_cut || !r->line_stiffness) {
        sw_msg_add(r->m, "%s:%d: derive.wl_strength_for_cut and derive.wl_foundation_stiffness go together (the "
                   "cuts need the foundation's stiffness k, Pa/m; wl_collapse_over_load belongs to them)", r->path,
                   r->line_cut ? r->line_cut : r->line_stiffness ? r->line_stiffness : r->line_collapse);
        return 1;
    }
    const int other = r->line_over_load ? r->line_over_load : isfinite(s->calibrate_critical_length)
                                                                  ? r->line_sweep_key[SK_CALIBRATE] : 0;
    if (other) {
        sw_msg_add(r->m, "%s:%d: derive.wl_strength_for_cut and %s (line %d) both give %s", r->path, r->line_cut,
                   r->line_over_load ? "derive.wl_strength_over_load" : "sweep.calibrate_critical_length", other,
                   WL_STRENGTH);
        return 1;
    }
    return 0;
}

/* Checks that need the whole file. */
static int finish_checks(Reader *r, const char *root)
{
    Sweep *s = r->s;
    Msg *m = r->m;
    if (!r->line_name) { sw_msg_add(m, "%s: [sweep] has no 'name' (the prefix of run ids and output directory)", r->path); return 1; }
    if (!r->line_base) { sw_msg_add(m, "%s: [sweep] has no 'base' (the scene file of every run, e.g. params/pst_default.ini)", r->path); return 1; }
    if (s->n_axes == 0) { sw_msg_add(m, "%s: no [vary] key: a sweep varies one or two keys (e.g. slab.density = 100, 200, 300)", r->path); return 1; }
    for (int a = 0; a < s->n_axes; a++) {
        int k = set_index(s, s->axis[a].key);
        if (k >= 0) {
            sw_msg_add(m, "%s:%d: %s is both varied (line %d) and fixed in [set]", r->path, r->line_set[k],
                    s->axis[a].key, r->line_axis[a]);
            return 1;
        }
    }
    const char *derived[SWEEP_MAX_DERIVED];
    int rule[SWEEP_MAX_DERIVED], lines[SWEEP_MAX_DERIVED];
    const int nd = derived_keys(s, derived, rule);
    const int line_of_rule[] = { r->line_from_density, r->line_table, r->line_over_load, r->line_cut };
    for (int d = 0; d < nd; d++) lines[d] = line_of_rule[rule[d]];
    /* the density rules need a density of the sweep's own; the load's may come from the scene */
    if (check_cut_rule(r)) return 1;
    if (nd > 0 && rule[0] != DERIVE_BY_LOAD && rule[0] != DERIVE_BY_CUT && axis_index(s, "slab.density") < 0 &&
        set_index(s, "slab.density") < 0) {
        sw_msg_add(m, "%s:%d: [derive] needs slab.density in [vary] or [set]", r->path, lines[0]);
        return 1;
    }
    if (r->line_over_load && isfinite(s->calibrate_critical_length)) {
        sw_msg_add(m, "%s:%d: derive.wl_strength_over_load and sweep.calibrate_critical_length (line %d) both give %s",
                r->path, r->line_over_load, r->line_sweep_key[SK_CALIBRATE], WL_STRENGTH);
        return 1;
    }
    for (int d = 0; d < nd; d++) {
        int k = set_index(s, derived[d]), a = axis_index(s, derived[d]);
        if (k >= 0 || a >= 0) {
            sw_msg_add(m, "%s:%d: %s is derived from %s (line %d) and also %s (line %d)", r->path, lines[d],
                    derived[d], rule[d] == DERIVE_BY_LOAD ? "the slab's load" : "slab.density", lines[d], k >= 0 ? "fixed in [set]" : "varied in [vary]",
                    k >= 0 ? r->line_set[k] : r->line_axis[a]);
            return 1;
        }
    }
    if (isfinite(s->calibrate_critical_length)) {
        int k = set_index(s, WL_STRENGTH), a = axis_index(s, WL_STRENGTH);
        if (k >= 0 || a >= 0) {
            sw_msg_add(m, "%s:%d: %s is calibrated (sweep.calibrate_critical_length, line %d) and also %s", r->path,
                    k >= 0 ? r->line_set[k] : r->line_axis[a], WL_STRENGTH, r->line_sweep_key[SK_CALIBRATE],
                    k >= 0 ? "fixed in [set]" : "varied in [vary]");
            return 1;
        }
    }
    resolve_base(s, root, s->base_path, sizeof s->base_path);
    FILE *f = fopen(s->base_path, "r");
    if (!f) {
        sw_msg_add(m, "%s:%d: sweep.base = %s: cannot open scene file '%s': %s", r->path, r->line_base, s->base,
                s->base_path, strerror(errno));
        return 1;
    }
    fclose(f);
    return 0;
}

int sweep_parse(Sweep *s, const char *path, const char *root, char *err, size_t errlen)
{
    Msg m = sw_msg_begin(err, errlen);
    memset(s, 0, sizeof *s);
    s->quick_stride = 1;
    s->quick_t_end = 0.4;
    s->calibrate_critical_length = NAN;
    s->wl_strength_over_load = NAN;
    s->wl_foundation_stiffness = NAN;
    s->wl_collapse_over_load = 1.0;
    s->calibrate_tolerance = 0.02; /* looser than pst calibrate's 0.01: a sweep calibrates many times */
    snprintf(s->path, sizeof s->path, "%s", path);
    FILE *f = fopen(path, "r");
    if (!f) {
        sw_msg_add(&m, "cannot open sweep file '%s': %s", path, strerror(errno));
        return 1;
    }
    Reader *r = dem_calloc(1, sizeof *r);
    r->in.f = f;
    r->path = path;
    r->s = s;
    r->m = &m;
    params_defaults(&r->scratch);
    int ret = ini_parse_stream(read_line, r, on_entry, r);
    int status = 0;
    if (ret > 0 && (!r->failed || ret < r->fail_line)) {
        msg_syntax_error(r, ret);
        status = 1;
    } else if (r->failed) {
        status = 1;
    } else if (r->in.read_errno) {
        sw_msg_add(&m, "cannot read sweep file '%s': %s", path, strerror(r->in.read_errno));
        status = 1;
    } else if (ret != 0) {
        sw_msg_add(&m, "%s: out of memory while parsing", path);
        status = 1;
    } else {
        status = finish_checks(r, root);
    }
    fclose(f);
    ini_lines_free(&r->in);
    free(r);
    return status;
}

/* Why the sweep itself owns key (varied or derived), or NULL. */
static const char *owned_by_sweep(const Sweep *s, const char *key)
{
    if (axis_index(s, key) >= 0) return "varied in [vary]";
    const char *derived[SWEEP_MAX_DERIVED];
    int rule[SWEEP_MAX_DERIVED];
    const int nd = derived_keys(s, derived, rule);
    for (int d = 0; d < nd; d++)
        if (!strcmp(derived[d], key)) return "derived in [derive]";
    if (isfinite(s->calibrate_critical_length) && !strcmp(key, WL_STRENGTH))
        return "calibrated (sweep.calibrate_critical_length)";
    return NULL;
}

int sweep_add_set(Sweep *s, const char *assignment, char *err, size_t errlen)
{
    Msg m = sw_msg_begin(err, errlen);
    const char *eq = strchr(assignment, '=');
    char text[SWEEP_TEXT];
    snprintf(text, sizeof text, "%.*s", eq ? (int)(eq - assignment) : 0, assignment);
    const char *key = text_trim(text);
    if (!eq || !valid_param_name(key)) {
        sw_msg_add(&m, "--set %s: expected section.key=value (e.g. --set run.t_end=0.2)", assignment);
        return 1;
    }
    if (strlen(assignment) >= SWEEP_TEXT) {
        sw_msg_add(&m, "--set %s: longer than %d characters", assignment, SWEEP_TEXT - 1);
        return 1;
    }
    if (s->n_extra == SWEEP_MAX_EXTRA) {
        sw_msg_add(&m, "--set %s: more than %d --set options", assignment, SWEEP_MAX_EXTRA);
        return 1;
    }
    static Params scratch; /* static: Params is large */
    params_defaults(&scratch);
    if (params_set(&scratch, assignment, err, errlen)) return 1; /* "--set A: why" */
    const char *why = owned_by_sweep(s, key);
    if (why) {
        sw_msg_add(&m, "--set %s: %s is %s of %s (pst sweep --set may change only keys the sweep does not vary "
                "or derive)", assignment, key, why, s->path);
        return 1;
    }
    sw_copy_text(s->extra[s->n_extra++], SWEEP_TEXT, assignment);
    return 0;
}

/* ---- expansion ------------------------------------------------------------ */

/* --quick keeps indices 0, stride, 2 stride, ... and the last of n. */
static int selected(int n, int i, int quick, int stride)
{
    return !quick || i % stride == 0 || i == n - 1;
}

/* The value text of key in assignment "key=value", or NULL. */
const char *sw_assigned_value(const char *assignment, const char *key)
{
    size_t n = strlen(key);
    return !strncmp(assignment, key, n) && assignment[n] == '=' ? assignment + n + 1 : NULL;
}

/* This run's value of key as bin/pst will see it: the last of the run's
 * list so far and the sweep's --set options (which come last); NULL when
 * neither gives it. */
const char *sw_run_value(const Sweep *s, const SweepRun *run, const char *key)
{
    for (int k = s->n_extra - 1; k >= 0; k--) {
        const char *v = sw_assigned_value(s->extra[k], key);
        if (v) return v;
    }
    for (int k = run->n_args - 1; k >= 0; k--) {
        const char *v = sw_assigned_value(run->arg[k], key);
        if (v) return v;
    }
    return NULL;
}

/* slab.density of this run (kg/m^3), NaN when not given. */
static double run_density(const Sweep *s, const SweepRun *run)
{
    const char *v = sw_run_value(s, run, "slab.density");
    return v ? strtod(v, NULL) : NAN;
}

int sw_add_arg(SweepRun *run, const char *key, const char *value)
{
    if (run->n_args == SWEEP_MAX_ARGS) return 1;
    snprintf(run->arg[run->n_args++], SWEEP_TEXT, "%s=%s", key, value);
    return 0;
}

static int add_derived(SweepRun *run, const char *key, double x)
{
    char v[32];
    format_exact(v, sizeof v, x);
    snprintf(run->derived_key[run->n_derived], sizeof run->derived_key[0], "%s", key);
    snprintf(run->derived[run->n_derived++], sizeof run->derived[0], "%s", v);
    return sw_add_arg(run, key, v);
}

static int table_thickness(const Sweep *s, double rho, double *d)
{
    int n = s->n_table;
    if (!(rho >= s->table_rho[0] - 1e-9 && rho <= s->table_rho[n - 1] + 1e-9)) return 1;
    for (int k = 0; k < n; k++)
        if (fabs(rho - s->table_rho[k]) <= 1e-9 * fabs(s->table_rho[k])) { *d = s->table_d[k]; return 0; }
    for (int k = 0; k + 1 < n; k++) {
        if (rho > s->table_rho[k] && rho < s->table_rho[k + 1]) {
            double w = (rho - s->table_rho[k]) / (s->table_rho[k + 1] - s->table_rho[k]);
            *d = s->table_d[k] + w * (s->table_d[k + 1] - s->table_d[k]);
            return 0;
        }
    }
    return 1;
}

/* This run's value of key (section.key) as a number: from its list, else
 * the base scene's. */
static double run_number(const Sweep *s, const SweepRun *run, const char *key, double scene_value)
{
    const char *v = sw_run_value(s, run, key);
    return v ? strtod(v, NULL) : scene_value;
}

/* [derive] wl_strength_over_load for this run: K rho g D cos(psi) (Pa). */
static double run_wl_strength(const Sweep *s, const SweepRun *run, const Params *scene)
{
    const double rho = run_number(s, run, "slab.density", scene->slab_density);
    const double d = run_number(s, run, "slab.thickness", scene->slab_thickness);
    const double psi = run_number(s, run, "geometry.slope_deg", scene->geometry_slope_deg);
    return snow_wl_strength(s->wl_strength_over_load, rho, d, snow_rad(psi));
}

/* [derive] wl_strength_for_cut, value i_cut, for this run (Pa): E is the
 * run's own (derived from density, set, varied) or the scene's. */
static double run_wl_strength_for_cut(const Sweep *s, const SweepRun *run, const Params *scene, int i_cut)
{
    const double rho = run_number(s, run, "slab.density", scene->slab_density);
    const double d = run_number(s, run, "slab.thickness", scene->slab_thickness);
    const double psi = run_number(s, run, "geometry.slope_deg", scene->geometry_slope_deg);
    const double E = run_number(s, run, "slab.youngs_modulus", scene->slab_youngs_modulus);
    return snow_wl_strength_for_cut(s->cut[i_cut], E, s->wl_foundation_stiffness, s->wl_collapse_over_load, rho, d,
                                    snow_rad(psi));
}

/* The base scene (defaults, then the file), for the values no run gives;
 * NULL with a message if it cannot be read. */
Params *sw_read_scene(const Sweep *s, Msg *m)
{
    Params *scene = dem_malloc(sizeof *scene);
    char why[1024];
    params_defaults(scene);
    if (params_read_file(scene, s->base_path, why, sizeof why) == 0) return scene;
    sw_msg_add(m, "%s: sweep.base: %s", s->path, why);
    free(scene);
    return NULL;
}

/* Run (i0, i1, i_cut)'s list: [set], the varied values, the derived ones,
 * quick's t_end, the --set options; nonzero with a message (a density
 * outside the thickness table). */
static int expand_run(const Sweep *s, const int idx[2], int i_cut, int quick, const Params *scene, SweepRun *run,
                      Msg *m)
{
    for (int k = 0; k < s->n_set; k++) snprintf(run->arg[run->n_args++], SWEEP_TEXT, "%s", s->set[k]);
    for (int a = 0; a < s->n_axes; a++) {
        snprintf(run->varied[a], sizeof run->varied[0], "%s", s->axis[a].value[idx[a]]);
        sw_add_arg(run, s->axis[a].key, s->axis[a].value[idx[a]]);
    }
    double rho = run_density(s, run);
    if (s->from_density != SWEEP_DERIVE_NONE) add_derived(run, "slab.youngs_modulus", snow_youngs_modulus(rho));
    if (s->from_density == SWEEP_DERIVE_E_SIGMA_T)
        add_derived(run, "slab.tensile_strength", snow_tensile_strength(rho));
    if (s->n_table > 0) {
        double d;
        if (table_thickness(s, rho, &d)) {
            sw_msg_add(m, "%s: run %s: slab.density = %g is outside derive.thickness_table (%g .. %g kg/m^3)", s->path,
                       run->id, rho, s->table_rho[0], s->table_rho[s->n_table - 1]);
            return 1;
        }
        add_derived(run, "slab.thickness", d);
    }
    if (isfinite(s->wl_strength_over_load)) add_derived(run, WL_STRENGTH, run_wl_strength(s, run, scene));
    if (s->n_cut > 0) add_derived(run, WL_STRENGTH, run_wl_strength_for_cut(s, run, scene, i_cut));
    if (quick) {
        char v[32];
        format_exact(v, sizeof v, s->quick_t_end);
        sw_add_arg(run, "run.t_end", v);
    }
    for (int k = 0; k < s->n_extra; k++) snprintf(run->arg[run->n_args++], SWEEP_TEXT, "%s", s->extra[k]);
    return 0;
}

int sweep_expand(const Sweep *s, int quick, SweepPlan *plan, char *err, size_t errlen)
{
    Msg m = sw_msg_begin(err, errlen);
    plan->n = 0;
    plan->run = NULL;
    const int n0 = s->n_axes > 0 ? s->axis[0].n : 1, n1 = s->n_axes > 1 ? s->axis[1].n : 1;
    const int n2 = s->n_cut > 0 ? s->n_cut : 1; /* wl_strength_for_cut: the innermost axis */
    Params *scene = NULL;
    if ((isfinite(s->wl_strength_over_load) || s->n_cut > 0) && !(scene = sw_read_scene(s, &m))) return 1;
    plan->run = dem_calloc((size_t)(n0 * n1 * n2), sizeof *plan->run);
    const int stride = s->quick_stride > 0 ? s->quick_stride : 1;
    for (int i0 = 0; i0 < n0; i0++) {
        if (s->n_axes > 0 && !selected(s->axis[0].n, i0, quick, stride)) continue;
        for (int i1 = 0; i1 < n1; i1++) {
            if (s->n_axes > 1 && !selected(s->axis[1].n, i1, quick, stride)) continue;
            for (int i2 = 0; i2 < n2; i2++) {
                if (!selected(n2, i2, quick, stride)) continue;
                SweepRun *run = &plan->run[plan->n++];
                run->index = (i0 * n1 + i1) * n2 + i2;
                snprintf(run->id, sizeof run->id, "%s-%03d", s->name, run->index);
                const int idx[2] = { i0, i1 };
                if (expand_run(s, idx, i2, quick, scene, run, &m)) {
                    sweep_plan_free(plan);
                    free(scene);
                    return 1;
                }
            }
        }
    }
    free(scene);
    return 0;
}

void sweep_plan_free(SweepPlan *plan)
{
    free(plan->run);
    plan->run = NULL;
    plan->n = 0;
}
