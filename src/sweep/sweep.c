/* sweep.c -- see sweep.h.
 *
 * Sections: messages; the sweep-file reader (inih, over the line layer of
 * src/core/inifile.h shared with the scene reader); expansion into runs; keys; the runner
 * (fork/execv of bin/pst, at most `jobs` children); the summary.json reader
 * and results.csv; the `pst sweep` command line.
 */
#include "sweep.h"

#include "atomic.h"
#include "error.h"
#include "inifile.h"
#include "json_get.h"
#include "params.h"
#include "text.h"

#include <ini.h>

#include <ctype.h>
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <math.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#define PATHLEN 4096

/* ---- messages ------------------------------------------------------------- */

typedef struct {
    char *buf;
    size_t cap, len;
} Msg;

static Msg msg_begin(char *buf, size_t cap)
{
    if (buf && cap) buf[0] = '\0';
    return (Msg){ buf, buf ? cap : 0, 0 };
}

__attribute__((format(printf, 2, 3)))
static void msg_add(Msg *m, const char *fmt, ...)
{
    if (m->len + 1 >= m->cap) return;
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(m->buf + m->len, m->cap - m->len, fmt, ap);
    va_end(ap);
    if (n < 0) return;
    m->len += (size_t)n;
    if (m->len > m->cap - 1) m->len = m->cap - 1;
}

static void msg_clear(Msg *m)
{
    m->len = 0;
    if (m->cap) m->buf[0] = '\0';
}

/* dir/name into out; an empty string (and 1) if it does not fit. */
static int path_join(char *out, size_t n, const char *dir, const char *name)
{
    size_t a = strlen(dir), b = strlen(name);
    if (a + b + 2 > n) {
        if (n) out[0] = '\0';
        return 1;
    }
    memcpy(out, dir, a);
    out[a] = '/';
    memcpy(out + a + 1, name, b + 1);
    return 0;
}

/* Copies src into dst[n] (truncating). */
static void copy_text(char *dst, size_t n, const char *src)
{
    size_t k = strlen(src);
    if (k >= n) k = n - 1;
    memcpy(dst, src, k);
    dst[k] = '\0';
}

/* ---- empirical relations (SPEC 5) ----------------------------------------- */

double sweep_youngs_from_density(double rho) { return 1.873e5 * exp(0.0149 * rho); }

double sweep_tensile_from_density(double rho) { return 2.4e5 * pow(rho / 917.0, 2.44); }

double sweep_wl_strength_over_load(double k, double rho, double d, double psi_deg)
{
    return k * rho * SWEEP_G * d * cos(psi_deg * 3.14159265358979323846 / 180.0);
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
static const char WL_STRENGTH[] = "weak_layer.compressive_strength"; /* what a calibration gives */
static const char KNOWN_DERIVE_KEYS[] = "from_density, thickness_table, wl_strength_over_load";

/* Quantities read from summary.json's "analysis" object (a dot descends). */
static const char *const QUANTITIES[] = {
    "critical_length_m", "crack_speed_mps", "crack_speed_wl_front_mps", "outcome",
    "propagation_distance_m", "sigma_xx_max_pa", "beam_theory.sigma_xx_max_pa",
    "beam_theory.propagation_distance_m", "collapse_height_m", "elastic_wave_speed_mps",
    "wl_front_end_time_s", "slab_fracture_x_m", "slab_fracture_time_s",
};
#define N_QUANTITIES (sizeof QUANTITIES / sizeof QUANTITIES[0])

typedef struct {
    IniLines in;            /* the lines, counted (inifile.h) */
    const char *path;
    Sweep *s;
    Msg *m;
    int failed, fail_line;
    /* lines where things were given, for later messages (0: not given) */
    int line_name, line_base, line_measure, line_from_density, line_table, line_over_load;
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
    msg_add(r->m, "%s:%d: ", r->path, r->in.line);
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
    if (got == INI_TOO_LONG) {
        msg_add(r->m, "%s:%d: line is longer than %d characters (split the list over two sweep files, "
                "or shorten the numbers)", r->path, r->in.line, num - 3);
        reader_fail(r);
    }
    if (got != INI_LINE) return NULL;
    if (str[0] == '[') {
        const char *close = strchr(str, ']');
        if (close && section_index(str + 1, (size_t)(close - str - 1)) < 0) {
            msg_add(r->m, "%s:%d: unknown section [%.*s]; known sections: %s", r->path, r->in.line,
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
        copy_text(s->cal_ignore[s->n_cal_ignore++], sizeof s->cal_ignore[0], key);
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
        for (size_t q = 0; q < N_QUANTITIES; q++)
            if (!strcmp(value, QUANTITIES[q])) return store_text(r, s->measure, sizeof s->measure, name, value);
        char known[512];
        Msg m = msg_begin(known, sizeof known);
        for (size_t q = 0; q < N_QUANTITIES; q++) msg_add(&m, "%s%s", q ? ", " : "", QUANTITIES[q]);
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
    copy_text(a + n + 1, sizeof a - n - 1, value);
    if (!check_assignment(r, a, "")) return 0;
    r->line_set[s->n_set] = r->in.line;
    copy_text(s->set[s->n_set++], SWEEP_TEXT, a);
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
    if (!strcmp(name, "wl_strength_over_load")) {
        if (r->line_over_load)
            return fail_here(r, "derive.wl_strength_over_load is given twice (first at line %d)", r->line_over_load);
        r->line_over_load = r->in.line;
        char *end;
        s->wl_strength_over_load = strtod(value, &end);
        if (end == value || *end != '\0' || !(s->wl_strength_over_load >= 1e-3 && s->wl_strength_over_load <= 1e3))
            return fail_here(r, "derive.wl_strength_over_load = %s is not a number in 0.001 .. 1000 (the ratio "
                             "sigma_c^WL / (rho g D cos psi))", value[0] ? value : "(empty)");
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
    msg_clear(r->m);
    msg_add(r->m, "%s", text);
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

enum { DERIVE_BY_RULE, DERIVE_BY_TABLE, DERIVE_BY_LOAD }; /* from_density, thickness_table, wl_strength_over_load */

/* The keys [derive] adds to every run, in the order they are added, and the
 * [derive] entry adding each; returns their number. */
static int derived_keys(const Sweep *s, const char *key[SWEEP_MAX_DERIVED], int rule[SWEEP_MAX_DERIVED])
{
    int n = 0;
    if (s->from_density != SWEEP_DERIVE_NONE) { key[n] = "slab.youngs_modulus"; rule[n++] = DERIVE_BY_RULE; }
    if (s->from_density == SWEEP_DERIVE_E_SIGMA_T) { key[n] = "slab.tensile_strength"; rule[n++] = DERIVE_BY_RULE; }
    if (s->n_table > 0) { key[n] = "slab.thickness"; rule[n++] = DERIVE_BY_TABLE; }
    if (isfinite(s->wl_strength_over_load)) { key[n] = WL_STRENGTH; rule[n++] = DERIVE_BY_LOAD; }
    return n;
}

static void resolve_base(const Sweep *s, const char *root, char *out, size_t n)
{
    if (s->base[0] == '/' || !root || !root[0]) copy_text(out, n, s->base);
    else path_join(out, n, root, s->base);
}

/* Checks that need the whole file. */
static int finish_checks(Reader *r, const char *root)
{
    Sweep *s = r->s;
    Msg *m = r->m;
    if (!r->line_name) { msg_add(m, "%s: [sweep] has no 'name' (the prefix of run ids and output directory)", r->path); return 1; }
    if (!r->line_base) { msg_add(m, "%s: [sweep] has no 'base' (the scene file of every run, e.g. params/pst_default.ini)", r->path); return 1; }
    if (s->n_axes == 0) { msg_add(m, "%s: no [vary] key: a sweep varies one or two keys (e.g. slab.density = 100, 200, 300)", r->path); return 1; }
    for (int a = 0; a < s->n_axes; a++) {
        int k = set_index(s, s->axis[a].key);
        if (k >= 0) {
            msg_add(m, "%s:%d: %s is both varied (line %d) and fixed in [set]", r->path, r->line_set[k],
                    s->axis[a].key, r->line_axis[a]);
            return 1;
        }
    }
    const char *derived[SWEEP_MAX_DERIVED];
    int rule[SWEEP_MAX_DERIVED], lines[SWEEP_MAX_DERIVED];
    const int nd = derived_keys(s, derived, rule);
    const int line_of_rule[] = { r->line_from_density, r->line_table, r->line_over_load };
    for (int d = 0; d < nd; d++) lines[d] = line_of_rule[rule[d]];
    /* the density rules need a density of the sweep's own; the load's may come from the scene */
    if (nd > 0 && rule[0] != DERIVE_BY_LOAD && axis_index(s, "slab.density") < 0 && set_index(s, "slab.density") < 0) {
        msg_add(m, "%s:%d: [derive] needs slab.density in [vary] or [set]", r->path, lines[0]);
        return 1;
    }
    if (r->line_over_load && isfinite(s->calibrate_critical_length)) {
        msg_add(m, "%s:%d: derive.wl_strength_over_load and sweep.calibrate_critical_length (line %d) both give %s",
                r->path, r->line_over_load, r->line_sweep_key[SK_CALIBRATE], WL_STRENGTH);
        return 1;
    }
    for (int d = 0; d < nd; d++) {
        int k = set_index(s, derived[d]), a = axis_index(s, derived[d]);
        if (k >= 0 || a >= 0) {
            msg_add(m, "%s:%d: %s is derived from %s (line %d) and also %s (line %d)", r->path, lines[d],
                    derived[d], rule[d] == DERIVE_BY_LOAD ? "the slab's load" : "slab.density", lines[d], k >= 0 ? "fixed in [set]" : "varied in [vary]",
                    k >= 0 ? r->line_set[k] : r->line_axis[a]);
            return 1;
        }
    }
    if (isfinite(s->calibrate_critical_length)) {
        int k = set_index(s, WL_STRENGTH), a = axis_index(s, WL_STRENGTH);
        if (k >= 0 || a >= 0) {
            msg_add(m, "%s:%d: %s is calibrated (sweep.calibrate_critical_length, line %d) and also %s", r->path,
                    k >= 0 ? r->line_set[k] : r->line_axis[a], WL_STRENGTH, r->line_sweep_key[SK_CALIBRATE],
                    k >= 0 ? "fixed in [set]" : "varied in [vary]");
            return 1;
        }
    }
    resolve_base(s, root, s->base_path, sizeof s->base_path);
    FILE *f = fopen(s->base_path, "r");
    if (!f) {
        msg_add(m, "%s:%d: sweep.base = %s: cannot open scene file '%s': %s", r->path, r->line_base, s->base,
                s->base_path, strerror(errno));
        return 1;
    }
    fclose(f);
    return 0;
}

int sweep_parse(Sweep *s, const char *path, const char *root, char *err, size_t errlen)
{
    Msg m = msg_begin(err, errlen);
    memset(s, 0, sizeof *s);
    s->quick_stride = 1;
    s->quick_t_end = 0.4;
    s->calibrate_critical_length = NAN;
    s->wl_strength_over_load = NAN;
    s->calibrate_tolerance = 0.02; /* looser than pst calibrate's 0.01: a sweep calibrates many times */
    snprintf(s->path, sizeof s->path, "%s", path);
    FILE *f = fopen(path, "r");
    if (!f) {
        msg_add(&m, "cannot open sweep file '%s': %s", path, strerror(errno));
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
        msg_add(&m, "cannot read sweep file '%s': %s", path, strerror(r->in.read_errno));
        status = 1;
    } else if (ret != 0) {
        msg_add(&m, "%s: out of memory while parsing", path);
        status = 1;
    } else {
        status = finish_checks(r, root);
    }
    fclose(f);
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
    Msg m = msg_begin(err, errlen);
    const char *eq = strchr(assignment, '=');
    char text[SWEEP_TEXT];
    snprintf(text, sizeof text, "%.*s", eq ? (int)(eq - assignment) : 0, assignment);
    const char *key = text_trim(text);
    if (!eq || !valid_param_name(key)) {
        msg_add(&m, "--set %s: expected section.key=value (e.g. --set run.t_end=0.2)", assignment);
        return 1;
    }
    if (strlen(assignment) >= SWEEP_TEXT) {
        msg_add(&m, "--set %s: longer than %d characters", assignment, SWEEP_TEXT - 1);
        return 1;
    }
    if (s->n_extra == SWEEP_MAX_EXTRA) {
        msg_add(&m, "--set %s: more than %d --set options", assignment, SWEEP_MAX_EXTRA);
        return 1;
    }
    static Params scratch; /* static: Params is large */
    params_defaults(&scratch);
    if (params_set(&scratch, assignment, err, errlen)) return 1; /* "--set A: why" */
    const char *why = owned_by_sweep(s, key);
    if (why) {
        msg_add(&m, "--set %s: %s is %s of %s (pst sweep --set may change only keys the sweep does not vary "
                "or derive)", assignment, key, why, s->path);
        return 1;
    }
    copy_text(s->extra[s->n_extra++], SWEEP_TEXT, assignment);
    return 0;
}

/* ---- expansion ------------------------------------------------------------ */

static int selected(const SweepAxis *ax, int i, int quick, int stride)
{
    return !quick || i % stride == 0 || i == ax->n - 1;
}

/* The value text of key in assignment "key=value", or NULL. */
static const char *assigned_value(const char *assignment, const char *key)
{
    size_t n = strlen(key);
    return !strncmp(assignment, key, n) && assignment[n] == '=' ? assignment + n + 1 : NULL;
}

/* This run's value of key as bin/pst will see it: the last of the run's
 * list so far and the sweep's --set options (which come last); NULL when
 * neither gives it. */
static const char *run_value(const Sweep *s, const SweepRun *run, const char *key)
{
    for (int k = s->n_extra - 1; k >= 0; k--) {
        const char *v = assigned_value(s->extra[k], key);
        if (v) return v;
    }
    for (int k = run->n_args - 1; k >= 0; k--) {
        const char *v = assigned_value(run->arg[k], key);
        if (v) return v;
    }
    return NULL;
}

/* slab.density of this run (kg/m^3), NaN when not given. */
static double run_density(const Sweep *s, const SweepRun *run)
{
    const char *v = run_value(s, run, "slab.density");
    return v ? strtod(v, NULL) : NAN;
}

static int add_arg(SweepRun *run, const char *key, const char *value)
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
    return add_arg(run, key, v);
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
    const char *v = run_value(s, run, key);
    return v ? strtod(v, NULL) : scene_value;
}

/* [derive] wl_strength_over_load for this run: K rho g D cos(psi) (Pa). */
static double run_wl_strength(const Sweep *s, const SweepRun *run, const Params *scene)
{
    const double rho = run_number(s, run, "slab.density", scene->slab_density);
    const double d = run_number(s, run, "slab.thickness", scene->slab_thickness);
    const double psi = run_number(s, run, "geometry.slope_deg", scene->geometry_slope_deg);
    return sweep_wl_strength_over_load(s->wl_strength_over_load, rho, d, psi);
}

/* The base scene (defaults, then the file), for the values no run gives;
 * NULL with a message if it cannot be read. */
static Params *read_scene(const Sweep *s, Msg *m)
{
    Params *scene = dem_malloc(sizeof *scene);
    char why[1024];
    params_defaults(scene);
    if (params_read_file(scene, s->base_path, why, sizeof why) == 0) return scene;
    msg_add(m, "%s: sweep.base: %s", s->path, why);
    free(scene);
    return NULL;
}

int sweep_expand(const Sweep *s, int quick, SweepPlan *plan, char *err, size_t errlen)
{
    Msg m = msg_begin(err, errlen);
    plan->n = 0;
    plan->run = NULL;
    int n0 = s->n_axes > 0 ? s->axis[0].n : 1;
    int n1 = s->n_axes > 1 ? s->axis[1].n : 1;
    Params *scene = NULL;
    if (isfinite(s->wl_strength_over_load) && !(scene = read_scene(s, &m))) return 1;
    plan->run = dem_calloc((size_t)(n0 * n1), sizeof *plan->run);
    int stride = s->quick_stride > 0 ? s->quick_stride : 1;
    for (int i0 = 0; i0 < n0; i0++) {
        if (s->n_axes > 0 && !selected(&s->axis[0], i0, quick, stride)) continue;
        for (int i1 = 0; i1 < n1; i1++) {
            if (s->n_axes > 1 && !selected(&s->axis[1], i1, quick, stride)) continue;
            SweepRun *run = &plan->run[plan->n++];
            run->index = i0 * n1 + i1;
            snprintf(run->id, sizeof run->id, "%s-%03d", s->name, run->index);
            for (int k = 0; k < s->n_set; k++) snprintf(run->arg[run->n_args++], SWEEP_TEXT, "%s", s->set[k]);
            const int idx[2] = { i0, i1 };
            for (int a = 0; a < s->n_axes; a++) {
                snprintf(run->varied[a], sizeof run->varied[0], "%s", s->axis[a].value[idx[a]]);
                add_arg(run, s->axis[a].key, s->axis[a].value[idx[a]]);
            }
            double rho = run_density(s, run);
            if (s->from_density != SWEEP_DERIVE_NONE) add_derived(run, "slab.youngs_modulus", sweep_youngs_from_density(rho));
            if (s->from_density == SWEEP_DERIVE_E_SIGMA_T)
                add_derived(run, "slab.tensile_strength", sweep_tensile_from_density(rho));
            if (s->n_table > 0) {
                double d;
                if (table_thickness(s, rho, &d)) {
                    msg_add(&m, "%s: run %s: slab.density = %g is outside derive.thickness_table (%g .. %g kg/m^3)",
                            s->path, run->id, rho, s->table_rho[0], s->table_rho[s->n_table - 1]);
                    sweep_plan_free(plan);
                    free(scene);
                    return 1;
                }
                add_derived(run, "slab.thickness", d);
            }
            if (scene) add_derived(run, WL_STRENGTH, run_wl_strength(s, run, scene));
            if (quick) {
                char v[32];
                format_exact(v, sizeof v, s->quick_t_end);
                add_arg(run, "run.t_end", v);
            }
            for (int k = 0; k < s->n_extra; k++) snprintf(run->arg[run->n_args++], SWEEP_TEXT, "%s", s->extra[k]);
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

/* ---- keys ----------------------------------------------------------------- */

uint64_t sweep_fnv1a(uint64_t h, const void *data, size_t n)
{
    const unsigned char *p = data;
    for (size_t k = 0; k < n; k++) {
        h ^= p[k];
        h *= 0x100000001b3ULL;
    }
    return h;
}

static uint64_t fnv_str(uint64_t h, const char *s) { return sweep_fnv1a(h, s, strlen(s) + 1); }

/* Hash of a whole file, or nonzero status. */
static int hash_file(const char *path, uint64_t *h)
{
    FILE *f = fopen(path, "rb");
    if (!f) return 1;
    unsigned char buf[8192];
    size_t n;
    while ((n = fread(buf, 1, sizeof buf, f)) > 0) *h = sweep_fnv1a(*h, buf, n);
    int bad = ferror(f);
    fclose(f);
    return bad;
}

static const char RUN_KEY_TAG[] = "snowdem sweep key 1: pst run BASE --threads 1 --quiet";
static const char CALIBRATION_KEY_TAG[] =
    "snowdem calibration key 1: pst calibrate critical-length BASE --threads 1";

/* What every key of one kind shares: a tag naming the command, the base
 * scene's path and contents, and the size and mtime of the program run (a
 * rebuilt program makes every result stale). */
static int key_prefix(const char *tag, const Sweep *s, const char *base_path, const char *prog, uint64_t *h,
                      Msg *m)
{
    *h = fnv_str(fnv_str(SWEEP_FNV_OFFSET, tag), s->base);
    if (hash_file(base_path, h)) {
        msg_add(m, "cannot read scene file '%s': %s", base_path, strerror(errno));
        return 1;
    }
    struct stat st;
    if (stat(prog, &st) != 0) {
        msg_add(m, "cannot stat '%s': %s", prog, strerror(errno));
        return 1;
    }
    char stamp[96];
    snprintf(stamp, sizeof stamp, "%lld %lld.%09ld", (long long)st.st_size, (long long)st.st_mtim.tv_sec,
             (long)st.st_mtim.tv_nsec);
    *h = fnv_str(*h, stamp);
    return 0;
}

static uint64_t run_key(uint64_t prefix, const SweepRun *run)
{
    for (int a = 0; a < run->n_args; a++) prefix = fnv_str(prefix, run->arg[a]);
    return prefix;
}

int sweep_keys(const Sweep *s, SweepPlan *plan, const char *base_path, const char *pst_path,
               char *err, size_t errlen)
{
    Msg m = msg_begin(err, errlen);
    uint64_t h;
    if (key_prefix(RUN_KEY_TAG, s, base_path, pst_path, &h, &m)) return 1;
    for (int r = 0; r < plan->n; r++) plan->run[r].key = run_key(h, &plan->run[r]);
    return 0;
}

/* ---- summary.json --------------------------------------------------------- */

/* The value at a dotted path of a JSON text (json_get.h) as results.csv text:
 * a string as written (commas, quotes and line breaks blanked), a number with
 * %.8g, "inf" / "-inf", and "nan" for null, an empty string or a missing
 * member. */
static void json_csv_value(const char *text, const char *path, char *out, size_t n)
{
    if (!json_get_string(text, path, out, n) && out[0]) {
        for (char *c = out; *c; c++)
            if (*c == ',' || *c == '\n' || *c == '"') *c = ' ';
        return;
    }
    const double x = json_get_number(text, path);
    if (isfinite(x)) snprintf(out, n, "%.8g", x);
    else snprintf(out, n, isinf(x) ? (x > 0 ? "inf" : "-inf") : "nan");
}

/* ---- the runner ----------------------------------------------------------- */

enum { RS_PENDING, RS_SKIPPED, RS_RUNNING, RS_OK, RS_FAILED, RS_NOTRUN };
static const char *const STATUS_NAME[] = { "missing", "skipped", "missing", "ok", "failed", "missing" };

static volatile sig_atomic_t g_interrupted;

static void on_sigint(int sig)
{
    (void)sig;
    g_interrupted = 1;
}

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int file_exists(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0;
}

static void key_text(uint64_t key, char *buf, size_t n) { snprintf(buf, n, "%016llx", (unsigned long long)key); }

static int up_to_date(const char *run_dir, uint64_t key)
{
    char path[PATHLEN + 32], want[32], got[64] = "";
    path_join(path, sizeof path, run_dir, "summary.json");
    if (!file_exists(path)) return 0;
    path_join(path, sizeof path, run_dir, "key.txt");
    FILE *f = fopen(path, "r");
    if (!f) return 0;
    if (!fgets(got, sizeof got, f)) got[0] = '\0';
    fclose(f);
    key_text(key, want, sizeof want);
    return !strcmp(text_trim(got), want);
}

/* Last non-empty line of a log file, for a failure report. */
static void last_line(const char *path, char *out, size_t n)
{
    out[0] = '\0';
    char *text = json_read_file(path); /* any text file, read whole */
    if (!text) return;
    char *t = text_trim(text);
    char *nl = strrchr(t, '\n');
    snprintf(out, n, "%s", nl ? text_trim(nl + 1) : t);
    free(text);
}

/* ---- commands of the children --------------------------------------------- */

/* An argv for execv; the texts it points to outlive it. */
typedef struct {
    int n;
    const char *v[2 * SWEEP_MAX_ARGS + 24];
    char target[32], tolerance[32];
} Command;

static void command_add(Command *c, const char *arg)
{
    c->v[c->n++] = arg;
    c->v[c->n] = NULL;
}

static void command_set(Command *c, const char *assignment)
{
    command_add(c, "--set");
    command_add(c, assignment);
}

/* bin/pst run BASE --out RUN_DIR --threads 1 --quiet --set ... */
static void run_command(Command *c, const char *pst, const char *base, const char *run_dir, const SweepRun *run)
{
    c->n = 0;
    const char *head[] = { pst, "run", base, "--out", run_dir, "--threads", "1", "--quiet" };
    for (size_t k = 0; k < sizeof head / sizeof head[0]; k++) command_add(c, head[k]);
    for (int k = 0; k < run->n_args; k++) command_set(c, run->arg[k]);
}

/* calibrate_ignore keys, and the calibrated strength itself (appended to a
 * run's list once known). */
static int ignored_by_calibration(const Sweep *s, const char *assignment)
{
    if (assigned_value(assignment, WL_STRENGTH)) return 1;
    for (int k = 0; k < s->n_cal_ignore; k++)
        if (assigned_value(assignment, s->cal_ignore[k])) return 1;
    return 0;
}

/* bin/pst calibrate critical-length BASE --target A --tolerance T --threads 1
 * --set ...: the run's list without the calibrate_ignore keys. */
static void calibration_command(Command *c, const char *pst, const char *base, const Sweep *s, const SweepRun *run)
{
    c->n = 0;
    format_exact(c->target, sizeof c->target, s->calibrate_critical_length);
    format_exact(c->tolerance, sizeof c->tolerance, s->calibrate_tolerance);
    const char *head[] = { pst, "calibrate", "critical-length", base, "--target", c->target,
                           "--tolerance", c->tolerance, "--threads", "1" };
    for (size_t k = 0; k < sizeof head / sizeof head[0]; k++) command_add(c, head[k]);
    for (int k = 0; k < run->n_args; k++)
        if (!ignored_by_calibration(s, run->arg[k])) command_set(c, run->arg[k]);
}

/* The command as a shell line (--set values quoted). */
static void command_print(FILE *f, const Command *c)
{
    for (int k = 0; k < c->n; k++) {
        const int quoted = k > 0 && !strcmp(c->v[k - 1], "--set");
        fprintf(f, quoted ? " '%s'" : k ? " %s" : "%s", c->v[k]);
    }
}

static uint64_t command_key(uint64_t prefix, const Command *c, int first)
{
    for (int k = first; k < c->n; k++) prefix = fnv_str(prefix, c->v[k]);
    return prefix;
}

/* Starts c with stdout to out_path and stderr to err_path (the same file if
 * equal); the child's SIGINT is the default one.  Returns its pid or -1. */
static pid_t spawn(const Command *c, const char *out_path, const char *err_path)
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
    _exit(127);
}

static int decode_status(int w)
{
    if (WIFEXITED(w)) return WEXITSTATUS(w);
    if (WIFSIGNALED(w)) return 128 + WTERMSIG(w);
    return -1;
}

static int write_key(const char *run_dir, uint64_t key)
{
    char text[32];
    key_text(key, text, sizeof text);
    AtomicFile af;
    FILE *f = atomic_open(&af, run_dir, "key.txt");
    fprintf(f, "%s\n", text);
    return atomic_commit(&af);
}

/* ---- the runner's state --------------------------------------------------- */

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
} Runner;

static Calibration *calibration_of(const Runner *R, int r) { return R->cal_of[r] >= 0 ? &R->cal[R->cal_of[r]] : NULL; }

static void calibration_path(const Runner *R, const Calibration *c, const char *ext, char *out, size_t n)
{
    char name[64];
    key_text(c->key, name, sizeof name);
    snprintf(name + strlen(name), sizeof name - strlen(name), "%s", ext);
    path_join(out, n, R->cal_dir, name);
}

/* One calibration per distinct list (minus calibrate_ignore); runs of a
 * sweep without calibrate_critical_length have none. */
static int plan_calibrations(Runner *R, char *err, size_t errlen)
{
    Msg m = msg_begin(err, errlen);
    const Sweep *s = R->s;
    R->cal = dem_calloc((size_t)R->plan->n + 1, sizeof *R->cal);
    R->cal_of = dem_malloc(((size_t)R->plan->n + 1) * sizeof *R->cal_of);
    uint64_t prefix = 0;
    const int calibrating = isfinite(s->calibrate_critical_length);
    if (calibrating && key_prefix(CALIBRATION_KEY_TAG, s, R->base, R->calibrator, &prefix, &m)) return 1;
    for (int r = 0; r < R->plan->n; r++) {
        R->cal_of[r] = -1;
        if (!calibrating) continue;
        Command c;
        calibration_command(&c, R->calibrator, R->base, s, &R->plan->run[r]);
        const uint64_t key = command_key(prefix, &c, 4); /* from --target on */
        int k = 0;
        while (k < R->n_cal && R->cal[k].key != key) k++;
        if (k == R->n_cal) R->cal[R->n_cal++] = (Calibration){ .key = key, .run = r, .state = RS_PENDING };
        R->cal[k].n_runs++;
        R->cal_of[r] = k;
    }
    return 0;
}

/* compressive_strength_pa of a calibration's JSON output, as text; nonzero
 * if the file has none (or not a positive number). */
static int read_calibration(const char *path, char *value, size_t n)
{
    char *text = json_read_file(path);
    if (!text) return 1;
    json_csv_value(text, "compressive_strength_pa", value, n);
    free(text);
    const double x = strtod(value, NULL);
    return !(isfinite(x) && x > 0.0);
}

/* results.csv's text: no commas, quotes or line breaks. */
static void csv_clean(char *text)
{
    for (char *c = text; *c; c++)
        if (*c == ',' || *c == '\n' || *c == '\r' || *c == '"') *c = ' ';
}

__attribute__((format(printf, 3, 4)))
static void run_failed(Runner *R, int r, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(R->message[r], MESSAGE_LEN, fmt, ap);
    va_end(ap);
    csv_clean(R->message[r]);
    R->state[r] = RS_FAILED;
    R->n_failed++;
    R->n_done++;
}

/* ---- calibrations as jobs ------------------------------------------------- */

/* 1 if a child was started; 0 if the calibration is up to date. */
static int start_calibration(Runner *R, Calibration *c, pid_t *pid)
{
    char json[PATHLEN + 64], part[PATHLEN + 64], log[PATHLEN + 64];
    calibration_path(R, c, ".json", json, sizeof json);
    if (read_calibration(json, c->value, sizeof c->value) == 0) {
        c->state = RS_SKIPPED;
        R->cal_skipped++;
        return 0;
    }
    calibration_path(R, c, ".json.part", part, sizeof part);
    calibration_path(R, c, ".log", log, sizeof log);
    Command cmd;
    calibration_command(&cmd, R->calibrator, R->base, R->s, &R->plan->run[c->run]);
    *pid = make_dirs(R->cal_dir) == 0 ? spawn(&cmd, part, log) : -1;
    if (*pid < 0) {
        snprintf(c->message, sizeof c->message, "cannot start in '%.200s': %s", R->cal_dir, strerror(errno));
        c->state = RS_FAILED;
        R->cal_failed++;
        R->runtime_error = 1;
        return 0;
    }
    c->state = RS_RUNNING;
    return 1;
}

static void finish_calibration(Runner *R, Calibration *c, int code, double dt)
{
    char key[32], json[PATHLEN + 64], part[PATHLEN + 64], log[PATHLEN + 64];
    key_text(c->key, key, sizeof key);
    calibration_path(R, c, ".json", json, sizeof json);
    calibration_path(R, c, ".json.part", part, sizeof part);
    calibration_path(R, c, ".log", log, sizeof log);
    if (code == 0 && read_calibration(part, c->value, sizeof c->value) == 0 && rename(part, json) == 0) {
        c->state = RS_OK;
        if (R->progress)
            fprintf(stderr, "pst sweep: calibration %s (%d run%s) done in %.1f s: %s = %s Pa\n", key, c->n_runs,
                    c->n_runs == 1 ? "" : "s", dt, WL_STRENGTH, c->value);
        return;
    }
    char last[sizeof c->message - 64];
    last_line(log, last, sizeof last);
    if (code == 0 && !last[0]) snprintf(last, sizeof last, "no compressive_strength_pa in its output");
    snprintf(c->message, sizeof c->message, "exit status %d%s%s", code, last[0] ? ": " : "", last);
    unlink(part);
    c->state = RS_FAILED;
    R->cal_failed++;
    fprintf(stderr, "pst sweep: calibration %s (for %s and %d more) failed (%s) (log: %s)\n", key,
            R->plan->run[c->run].id, c->n_runs - 1, c->message, log);
}

/* ---- runs as jobs --------------------------------------------------------- */

/* 1 if a child was started; 0 if the run is up to date or failed at once. */
static int start_run(Runner *R, int r, pid_t *pid)
{
    SweepRun *run = &R->plan->run[r];
    const Calibration *c = calibration_of(R, r);
    if (c && c->state == RS_FAILED) {
        char key[32];
        key_text(c->key, key, sizeof key);
        run_failed(R, r, "calibration %s failed: %s", key, c->message);
        fprintf(stderr, "pst sweep: [%d/%d] run %s failed: %s\n", R->n_done, R->plan->n, run->id, R->message[r]);
        return 0;
    }
    if (c) {
        add_arg(run, WL_STRENGTH, c->value);
        run->key = run_key(R->run_prefix, run);
    }
    char run_dir[PATHLEN + 128], path[PATHLEN + 160], log[PATHLEN + 160];
    path_join(run_dir, sizeof run_dir, R->out, run->id);
    if (up_to_date(run_dir, run->key)) {
        R->state[r] = RS_SKIPPED;
        R->n_skipped++;
        R->n_done++;
        return 0;
    }
    if (make_dirs(run_dir) != 0) {
        run_failed(R, r, "cannot create '%s': %s", run_dir, strerror(errno));
        fprintf(stderr, "pst sweep: run %s: %s\n", run->id, R->message[r]);
        return 0;
    }
    path_join(path, sizeof path, run_dir, "key.txt");
    unlink(path);
    path_join(path, sizeof path, run_dir, "summary.json");
    unlink(path);
    path_join(log, sizeof log, run_dir, "pst.log");
    Command cmd;
    run_command(&cmd, R->pst, R->base, run_dir, run);
    *pid = spawn(&cmd, log, log);
    if (*pid < 0) {
        run_failed(R, r, "cannot fork: %s", strerror(errno));
        fprintf(stderr, "pst sweep: run %s: %s\n", run->id, R->message[r]);
        R->runtime_error = 1;
        return 0;
    }
    R->state[r] = RS_RUNNING;
    return 1;
}

static void finish_run(Runner *R, int r, int code, double dt)
{
    const SweepRun *run = &R->plan->run[r];
    char run_dir[PATHLEN + 128];
    path_join(run_dir, sizeof run_dir, R->out, run->id);
    if (code == 0 && write_key(run_dir, run->key) == 0) {
        R->state[r] = RS_OK;
        R->n_done++;
        if (R->progress) fprintf(stderr, "pst sweep: [%d/%d] %s done in %.1f s\n", R->n_done, R->plan->n, run->id, dt);
        return;
    }
    char log[PATHLEN + 160], last[MESSAGE_LEN - 32];
    path_join(log, sizeof log, run_dir, "pst.log");
    last_line(log, last, sizeof last);
    const char *what = g_interrupted && code == 130 ? "interrupted" : "failed";
    run_failed(R, r, "%s (exit status %d)%s%s", what, code, last[0] ? ": " : "", last);
    fprintf(stderr, "pst sweep: [%d/%d] run %s %s (exit status %d)%s%s (log: %s)\n", R->n_done, R->plan->n, run->id,
            what, code, last[0] ? ": " : "", last, log);
}

/* ---- the job pool --------------------------------------------------------- */

/* Jobs 0 .. n_cal-1 are the calibrations, then the runs. */
static int job_ready(const Runner *R, int j)
{
    if (j < R->n_cal) return R->cal[j].state == RS_PENDING;
    const int r = j - R->n_cal;
    const Calibration *c = calibration_of(R, r);
    return R->state[r] == RS_PENDING && (!c || (c->state != RS_PENDING && c->state != RS_RUNNING));
}

/* The first job ready to start, or -1.  Calibrations come first, so that
 * the runs waiting for them start as early as possible. */
static int next_job(const Runner *R)
{
    for (int j = 0; j < R->n_cal + R->plan->n; j++)
        if (job_ready(R, j)) return j;
    return -1;
}

static int start_job(Runner *R, int j, pid_t *pid)
{
    return j < R->n_cal ? start_calibration(R, &R->cal[j], pid) : start_run(R, j - R->n_cal, pid);
}

static void finish_job(Runner *R, int j, int code, double dt)
{
    if (j < R->n_cal) finish_calibration(R, &R->cal[j], code, dt);
    else finish_run(R, j - R->n_cal, code, dt);
}

typedef struct {
    pid_t pid;
    int job;
    double t0;
} Child;

/* Runs every job, at most R->jobs children at once, until all are done or
 * SIGINT (then the running children are waited for). */
static void run_jobs(Runner *R)
{
    Child *child = dem_calloc((size_t)R->jobs, sizeof *child);
    int n_running = 0;
    for (;;) {
        int j;
        while (!g_interrupted && n_running < R->jobs && (j = next_job(R)) >= 0) {
            pid_t pid;
            if (!start_job(R, j, &pid)) continue;
            int slot = 0;
            while (child[slot].pid != 0) slot++;
            child[slot] = (Child){ pid, j, now_s() };
            n_running++;
        }
        if (n_running == 0) break;
        int w;
        pid_t pid = waitpid(-1, &w, 0);
        if (pid < 0) {
            if (errno == EINTR) continue;
            fprintf(stderr, "pst sweep: waitpid: %s\n", strerror(errno));
            R->runtime_error = 1;
            break;
        }
        int slot = 0;
        while (slot < R->jobs && child[slot].pid != pid) slot++;
        if (slot == R->jobs) continue; /* not one of ours */
        child[slot].pid = 0;
        n_running--;
        finish_job(R, child[slot].job, decode_status(w), now_s() - child[slot].t0);
    }
    free(child);
}

/* ---- results.csv and plan.txt --------------------------------------------- */

/* The weak layer's strength the run used (Pa): its calibration's value, the
 * last in its list, or the base scene's; nan when its calibration failed. */
static void used_wl_strength(const Runner *R, int r, char *out, size_t n)
{
    const Calibration *c = calibration_of(R, r);
    const char *v = run_value(R->s, &R->plan->run[r], WL_STRENGTH);
    if (c) snprintf(out, n, "%s", c->state == RS_OK || c->state == RS_SKIPPED ? c->value : "nan");
    else if (v) snprintf(out, n, "%s", v);
    else format_exact(out, n, R->scene->weak_layer_compressive_strength);
}

static void csv_write(const Runner *R)
{
    const Sweep *s = R->s;
    const SweepPlan *plan = R->plan;
    AtomicFile af;
    FILE *f = atomic_open(&af, R->out, "results.csv");
    fprintf(f, "id");
    for (int a = 0; a < s->n_axes; a++) fprintf(f, ",%s", s->axis[a].key);
    if (plan->n > 0)
        for (int d = 0; d < plan->run[0].n_derived; d++) fprintf(f, ",%s", plan->run[0].derived_key[d]);
    for (size_t q = 0; q < N_QUANTITIES; q++) fprintf(f, ",%s", QUANTITIES[q]);
    fprintf(f, ",status,wl_compressive_strength_pa,message\n");
    for (int r = 0; r < plan->n; r++) {
        const SweepRun *run = &plan->run[r];
        const int st = R->state[r];
        fprintf(f, "%s", run->id);
        for (int a = 0; a < s->n_axes; a++) fprintf(f, ",%s", run->varied[a]);
        for (int d = 0; d < run->n_derived; d++) fprintf(f, ",%s", run->derived[d]);
        char run_dir[PATHLEN + 128], path[PATHLEN + 160], wl[64];
        path_join(run_dir, sizeof run_dir, R->out, run->id);
        path_join(path, sizeof path, run_dir, "summary.json");
        char *text = st == RS_OK || st == RS_SKIPPED || st == RS_FAILED ? json_read_file(path) : NULL;
        for (size_t q = 0; q < N_QUANTITIES; q++) {
            char v[64] = "nan", key[64];
            snprintf(key, sizeof key, "analysis.%s", QUANTITIES[q]);
            if (text) json_csv_value(text, key, v, sizeof v);
            fprintf(f, ",%s", v);
        }
        used_wl_strength(R, r, wl, sizeof wl);
        fprintf(f, ",%s,%s,%s\n", STATUS_NAME[st], wl, R->message[r]);
        free(text);
    }
    atomic_commit(&af);
}

static void plan_write(const Runner *R, int quick)
{
    const Sweep *s = R->s;
    AtomicFile af;
    FILE *f = atomic_open(&af, R->out, "plan.txt");
    fprintf(f, "# sweep %s (%s)\n# file: %s\n# title: %s\n# figure: %s\n# measure: %s\n# base: %s\n",
            s->name, quick ? "quick" : "full", s->path, s->title, s->figure, s->measure, s->base);
    if (R->n_cal > 0)
        fprintf(f, "# calibrate_critical_length = %g m (tolerance %g, %d ignored keys): %d calibrations in %s\n"
                "# calibration-key command\n", s->calibrate_critical_length, s->calibrate_tolerance,
                s->n_cal_ignore, R->n_cal, R->cal_dir);
    Command c;
    char key[32], pending[96];
    for (int k = 0; k < R->n_cal; k++) {
        key_text(R->cal[k].key, key, sizeof key);
        calibration_command(&c, R->calibrator, R->base, s, &R->plan->run[R->cal[k].run]);
        fprintf(f, "# %s ", key);
        command_print(f, &c);
        fprintf(f, "\n");
    }
    fprintf(f, "# id key command\n");
    for (int r = 0; r < R->plan->n; r++) {
        const SweepRun *run = &R->plan->run[r];
        const Calibration *cal = calibration_of(R, r);
        char run_dir[PATHLEN + 128];
        path_join(run_dir, sizeof run_dir, R->out, run->id);
        run_command(&c, R->pst, R->base, run_dir, run);
        const int waiting = cal && !run_value(s, run, WL_STRENGTH); /* strength not appended yet */
        if (waiting) {
            key_text(cal->key, key, sizeof key);
            snprintf(pending, sizeof pending, "%s=<calibration %s>", WL_STRENGTH, key);
            command_set(&c, pending);
        }
        key_text(run->key, key, sizeof key);
        fprintf(f, "%s %s ", run->id, waiting ? "pending" : key);
        command_print(f, &c);
        fprintf(f, "\n");
    }
    atomic_commit(&af);
}

/* ---- sweep_run ------------------------------------------------------------ */

/* The pst binary (o->pst, or next to the running executable), as an
 * absolute path. */
static int find_pst(const SweepOptions *o, char *pst, size_t n)
{
    char exe[PATHLEN];
    if (o->pst) {
        if (o->pst[0] == '/') {
            copy_text(pst, n, o->pst);
            return 0;
        }
        char cwd[PATHLEN];
        if (!getcwd(cwd, sizeof cwd)) return 1;
        return path_join(pst, n, cwd, o->pst);
    }
    ssize_t len = readlink("/proc/self/exe", exe, sizeof exe - 1);
    if (len <= 0) return 1;
    exe[len] = '\0';
    char *slash = strrchr(exe, '/');
    if (!slash) return 1;
    *slash = '\0';
    return path_join(pst, n, exe, "pst");
}

static void parent_dir(char *path)
{
    char *slash = strrchr(path, '/');
    if (slash && slash != path) *slash = '\0';
    else if (slash) slash[1] = '\0';
}

static int add_sets(Sweep *s, const SweepOptions *o, char *err, size_t errlen)
{
    for (int k = 0; k < o->n_sets; k++)
        if (sweep_add_set(s, o->sets[k], err, errlen)) return 1;
    return 0;
}

static void runner_free(Runner *R)
{
    free(R->cal);
    free(R->cal_of);
    free(R->state);
    free(R->message);
    free((Params *)R->scene);
}

/* Everything but the jobs themselves: bad input (2) or a run-time failure (3)
 * with a message in err, or 0. */
static int runner_prepare(Runner *R, const char *file, const SweepOptions *o, Sweep *s, char *paths, char *err,
                          size_t errlen)
{
    char *pst = paths, *calibrator = paths + PATHLEN, *root = paths + 2 * PATHLEN, *out = paths + 3 * PATHLEN;
    Msg m = msg_begin(err, errlen);
    if (find_pst(o, pst, PATHLEN) || access(pst, X_OK) != 0) {
        msg_add(&m, "cannot find the pst program (looked for '%s')", o->pst ? o->pst : pst);
        return DEM_EXIT_RUNTIME;
    }
    copy_text(calibrator, PATHLEN, o->calibrator ? o->calibrator : pst);
    if (o->root) copy_text(root, PATHLEN, o->root);
    else {
        copy_text(root, PATHLEN, pst);
        parent_dir(root);
        parent_dir(root);
    }
    if (sweep_parse(s, file, root, err, errlen) || add_sets(s, o, err, errlen) ||
        sweep_expand(s, o->quick, R->plan, err, errlen))
        return DEM_EXIT_BADINPUT;
    const char *base = s->base_path;
    Params *scene = read_scene(s, &m);
    if (!scene) return DEM_EXIT_BADINPUT;
    if (o->out_dir) copy_text(out, PATHLEN, o->out_dir);
    else snprintf(out, PATHLEN, "runs/sweeps/%.200s%s", s->name, o->quick ? "-quick" : "");
    *R = (Runner){ .s = s, .plan = R->plan, .pst = pst, .calibrator = calibrator, .base = base, .out = out,
                   .scene = scene, .jobs = o->jobs > 0 ? o->jobs : 2,
                   .progress = o->progress > 0 || (o->progress == 0 && isatty(2)) };
    path_join(R->cal_dir, sizeof R->cal_dir, out, "calibration");
    R->state = dem_calloc((size_t)R->plan->n + 1, sizeof *R->state);
    R->message = dem_calloc((size_t)R->plan->n + 1, sizeof *R->message);
    if (sweep_keys(s, R->plan, base, pst, err, errlen) || key_prefix(RUN_KEY_TAG, s, base, pst, &R->run_prefix, &m) ||
        plan_calibrations(R, err, errlen))
        return DEM_EXIT_RUNTIME;
    if (make_dirs(out) != 0) {
        msg_add(&m, "cannot create output directory '%s': %s", out, strerror(errno));
        return DEM_EXIT_RUNTIME;
    }
    return 0;
}

int sweep_run(const char *file, const SweepOptions *o)
{
    char err[2048];
    char *paths = dem_malloc(4 * PATHLEN);
    Sweep *s = dem_malloc(sizeof *s);
    SweepPlan plan = { 0, NULL };
    Runner R = { .plan = &plan };
    int status = runner_prepare(&R, file, o, s, paths, err, sizeof err);
    if (status == 0) {
        plan_write(&R, o->quick);
        const double t_start = now_s();
        g_interrupted = 0;
        struct sigaction sa, old_sa;
        memset(&sa, 0, sizeof sa);
        sa.sa_handler = on_sigint;
        sigemptyset(&sa.sa_mask);
        sigaction(SIGINT, &sa, &old_sa);
        run_jobs(&R);
        sigaction(SIGINT, &old_sa, NULL);
        for (int r = 0; r < plan.n; r++)
            if (R.state[r] == RS_PENDING) R.state[r] = RS_NOTRUN;
        csv_write(&R);
        plan_write(&R, o->quick);
        const int interrupted = g_interrupted != 0;
        if (R.n_cal > 0)
            fprintf(stderr, "sweep %s: %d calibrations, %d skipped (up to date), %d failed -> %s/\n", s->name, R.n_cal,
                    R.cal_skipped, R.cal_failed, R.cal_dir);
        fprintf(stderr, "sweep %s: %d runs, %d skipped (up to date), %d failed, wall %.1f s%s -> %s/results.csv\n",
                s->name, plan.n, R.n_skipped, R.n_failed, now_s() - t_start, interrupted ? " (interrupted)" : "",
                R.out);
        status = interrupted ? 130 : R.runtime_error ? DEM_EXIT_RUNTIME : R.n_failed ? 1 : 0;
    } else {
        fprintf(stderr, "pst: error: %s\n", err);
    }
    runner_free(&R);
    sweep_plan_free(&plan);
    free(s);
    free(paths);
    return status;
}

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
            if (find_pst(&o, pst, sizeof pst) == 0) {
                snprintf(root, sizeof root, "%s", pst);
                parent_dir(root);
                parent_dir(root);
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
