/* params.c -- scene parameters: table, INI reader, overrides, checks, writers.
 *
 * Owns everything params.h declares.  Knowledge of individual keys lives only
 * in params.def; this file knows the value types (DBL, DBLINF, INT, BOOL,
 * SAWMODE, WLFORM, TIMES, FRAMES) and how to read, check and print them.  User errors are
 * returned as one-line messages and never exit: the caller chooses the exit
 * status (DEM_EXIT_BADINPUT) and makes sure no output is written.
 */
#include "core/params.h"

#include "core/error.h"
#include "core/inifile.h"
#include "core/snow.h"
#include "core/text.h"
#include "io/jsonio.h"

#include <ini.h>

#include <ctype.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/types.h>


/* ---- the table ------------------------------------------------------------ */

typedef enum { T_DBL, T_DBLINF, T_INT, T_BOOL, T_SAWMODE, T_WLFORM, T_TIMES, T_FRAMES } ParamType;

typedef struct {
    const char *section;
    const char *key;
    ParamType type;
    const char *def;
    double lo, hi;
    const char *unit;
    const char *doc;
    size_t offset; /* of the field in Params */
} ParamInfo;

static const ParamInfo TABLE[] = {
#define PARAM(sec, key, type, def, lo, hi, unit, doc) \
    { #sec, #key, T_##type, def, lo, hi, unit, doc, offsetof(Params, sec##_##key) },
#include "core/params.def"
#undef PARAM
};
#define N_PARAMS (sizeof TABLE / sizeof TABLE[0])

typedef struct {
    const char *word;
    int value;
} Word;

static const Word BOOL_WORDS[] = {
    { "on", 1 }, { "off", 0 }, { "yes", 1 }, { "no", 0 },
    { "true", 1 }, { "false", 0 }, { "1", 1 }, { "0", 0 },
};
static const char BOOL_ALLOWED[] = "on/off, yes/no, true/false, 1/0";

static const Word SAWMODE_WORDS[] = { { "blade", SAW_BLADE }, { "cut", SAW_CUT } };
static const char SAWMODE_ALLOWED[] = "blade, cut";

static const Word WLFORM_WORDS[] = { { "lambda", WL_FORM_LAMBDA }, { "triangle", WL_FORM_TRIANGLE } };
static const char WLFORM_ALLOWED[] = "lambda, triangle";

/* A parsed value before it is stored, so a failed parse changes nothing. */
typedef struct {
    double d;
    int i;
    TimeList t;
} Value;

/* ---- messages ------------------------------------------------------------- */

/* Appends to a caller's fixed buffer, truncating silently: a long list of
 * known keys must never overflow err. */
typedef struct {
    char *buf;
    size_t cap;
    size_t len;
} Msg;

static Msg msg_begin(char *buf, size_t cap)
{
    if (buf && cap) buf[0] = '\0';
    return (Msg){ buf, buf ? cap : 0, 0 };
}

static void msg_clear(Msg *m)
{
    m->len = 0;
    if (m->cap) m->buf[0] = '\0';
}

__attribute__((format(printf, 2, 0)))
static void msg_vadd(Msg *m, const char *fmt, va_list ap)
{
    if (m->len + 1 >= m->cap) return;
    int n = vsnprintf(m->buf + m->len, m->cap - m->len, fmt, ap);
    if (n < 0) return;
    m->len += (size_t)n;
    if (m->len > m->cap - 1) m->len = m->cap - 1;
}

__attribute__((format(printf, 2, 3)))
static void msg_add(Msg *m, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    msg_vadd(m, fmt, ap);
    va_end(ap);
}

/* Where a value came from: a scene file line or one --set argument. */
typedef struct {
    const char *file;
    int line;
    const char *set;
} Where;

static void msg_where(Msg *m, const Where *w)
{
    if (w->set) msg_add(m, "--set %s: ", w->set);
    else msg_add(m, "%s:%d: ", w->file, w->line);
}

static int has_unit(const ParamInfo *pi) { return strcmp(pi->unit, "-") != 0; }

/* "20 .. 900 kg/m^3", "0 .. 1e+07 Pa or inf"; dimensionless keys get no unit. */
static void msg_range(Msg *m, const ParamInfo *pi, int with_unit)
{
    msg_add(m, "%g .. %g", pi->lo, pi->hi);
    if (with_unit && has_unit(pi)) msg_add(m, " %s", pi->unit);
    if (pi->type == T_DBLINF) msg_add(m, " or inf");
}

static void msg_not(Msg *why, const ParamInfo *pi, const char *what)
{
    msg_add(why, " is not %s (allowed ", what);
    msg_range(why, pi, 1);
    msg_add(why, ")");
}

static void msg_out_of_range(Msg *why, const ParamInfo *pi)
{
    msg_add(why, " is out of range: allowed ");
    msg_range(why, pi, 1);
}

/* ---- table lookups -------------------------------------------------------- */

static int section_known_n(const char *name, size_t n)
{
    for (size_t i = 0; i < N_PARAMS; i++)
        if (strlen(TABLE[i].section) == n && strncmp(TABLE[i].section, name, n) == 0) return 1;
    return 0;
}

static int section_known(const char *name) { return section_known_n(name, strlen(name)); }

static const ParamInfo *find_param(const char *section, const char *key)
{
    for (size_t i = 0; i < N_PARAMS; i++)
        if (strcmp(TABLE[i].section, section) == 0 && strcmp(TABLE[i].key, key) == 0) return &TABLE[i];
    return NULL;
}

int params_has_key(const char *name)
{
    const char *dot = strchr(name, '.');
    if (!dot) return 0;
    for (size_t i = 0; i < N_PARAMS; i++)
        if (strlen(TABLE[i].section) == (size_t)(dot - name) && !strncmp(TABLE[i].section, name, (size_t)(dot - name)) &&
            !strcmp(TABLE[i].key, dot + 1))
            return 1;
    return 0;
}

/* Sections are listed in the order they first appear in the table; this does
 * not rely on params.def keeping each section's rows together. */
static int first_of_section(size_t i)
{
    for (size_t j = 0; j < i; j++)
        if (strcmp(TABLE[j].section, TABLE[i].section) == 0) return 0;
    return 1;
}

static void msg_known_sections(Msg *m)
{
    const char *sep = "";
    for (size_t i = 0; i < N_PARAMS; i++) {
        if (!first_of_section(i)) continue;
        msg_add(m, "%s%s", sep, TABLE[i].section);
        sep = ", ";
    }
}

static void msg_known_keys(Msg *m, const char *section)
{
    const char *sep = "";
    for (size_t i = 0; i < N_PARAMS; i++) {
        if (strcmp(TABLE[i].section, section) != 0) continue;
        msg_add(m, "%s%s", sep, TABLE[i].key);
        sep = ", ";
    }
}

static void *field_of(Params *p, const ParamInfo *pi) { return (char *)p + pi->offset; }

static const void *field_of_const(const Params *p, const ParamInfo *pi)
{
    return (const char *)p + pi->offset;
}

/* ---- value parsers: on failure each appends to why the reason, starting with
 * its own separator (" is not ...", ": entry 2 ..."), to follow "key = value". */

enum { NUM_OK, NUM_BAD, NUM_NONFINITE };

/* The whole string must be one number; strtod's "inf"/"nan" and overflow to
 * HUGE_VAL come back as NUM_NONFINITE so DBL keys can say why. */
static int parse_number(const char *s, double *x)
{
    char *end;
    *x = strtod(s, &end);
    if (end == s || *end != '\0') return NUM_BAD;
    return isfinite(*x) ? NUM_OK : NUM_NONFINITE;
}

static int in_range(const ParamInfo *pi, double x) { return x >= pi->lo && x <= pi->hi; }

static int parse_dbl(const ParamInfo *pi, const char *text, Value *v, Msg *why)
{
    int r = parse_number(text, &v->d);
    if (r != NUM_OK) {
        msg_not(why, pi, r == NUM_BAD ? "a number" : "a finite number");
        return 1;
    }
    if (!in_range(pi, v->d)) {
        msg_out_of_range(why, pi);
        return 1;
    }
    return 0;
}

/* Only the word "inf" means infinity: "-inf", "nan" or an overflowing literal
 * are rejected rather than silently becoming a limit. */
static int parse_dblinf(const ParamInfo *pi, const char *text, Value *v, Msg *why)
{
    if (strcasecmp(text, "inf") == 0) {
        v->d = INFINITY;
        return 0;
    }
    return parse_dbl(pi, text, v, why);
}

static int parse_int(const ParamInfo *pi, const char *text, Value *v, Msg *why)
{
    char *end;
    errno = 0;
    long x = strtol(text, &end, 10);
    if (end == text || *end != '\0') {
        msg_not(why, pi, "an integer");
        return 1;
    }
    if (errno == ERANGE || x < INT_MIN || x > INT_MAX || !in_range(pi, (double)x)) {
        msg_out_of_range(why, pi);
        return 1;
    }
    v->i = (int)x;
    return 0;
}

static int parse_word(const Word *words, size_t n, const char *text, const char *what,
                      const char *allowed, Value *v, Msg *why)
{
    for (size_t k = 0; k < n; k++) {
        if (strcasecmp(text, words[k].word) == 0) {
            v->i = words[k].value;
            return 0;
        }
    }
    msg_add(why, " is not %s (allowed %s)", what, allowed);
    return 1;
}

/* Length of one comma-separated entry with surrounding blanks removed, for
 * quoting it in a message; *start is moved past the leading blanks. */
static int entry_len(const char **start)
{
    const char *s = *start + strspn(*start, " \t");
    size_t n = strcspn(s, ",");
    while (n > 0 && isspace((unsigned char)s[n - 1])) n--;
    *start = s;
    return (int)n;
}

/* One entry of a TIMES list at s; sets *next to the text after its comma
 * (NULL at the end of the list). */
static int parse_time_entry(const ParamInfo *pi, const char *s, int index, double *x,
                            const char **next, Msg *why)
{
    char *end;
    *x = strtod(s, &end);
    const char *after = end + strspn(end, " \t");
    const char *quote = s;
    int qlen = entry_len(&quote);
    if (end == s || (*after != ',' && *after != '\0') || !isfinite(*x)) {
        msg_add(why, ": entry %d '%.*s' is not a number (allowed ", index, qlen, quote);
        msg_range(why, pi, 1);
        msg_add(why, ")");
        return 1;
    }
    if (!in_range(pi, *x)) {
        msg_add(why, ": entry %d = %.*s is out of range: allowed ", index, qlen, quote);
        msg_range(why, pi, 1);
        return 1;
    }
    *next = *after == ',' ? after + 1 : NULL;
    return 0;
}

/* Strictly ascending: a repeated time would only repeat an output. */
static int parse_times(const ParamInfo *pi, const char *text, Value *v, Msg *why)
{
    TimeList *tl = &v->t;
    memset(tl, 0, sizeof *tl);
    const char *s = text + strspn(text, " \t");
    if (*s == '\0') return 0;
    while (s) {
        if (tl->n == PARAM_MAX_TIMES) {
            msg_add(why, " has more than %d entries (allowed at most %d times, each ",
                    PARAM_MAX_TIMES, PARAM_MAX_TIMES);
            msg_range(why, pi, 1);
            msg_add(why, ")");
            return 1;
        }
        double x;
        if (parse_time_entry(pi, s, tl->n + 1, &x, &s, why) != 0) return 1;
        if (tl->n > 0 && !(x > tl->t[tl->n - 1])) {
            msg_add(why, " is not strictly ascending: entry %d = %g follows %g (allowed ascending "
                    "times, each ", tl->n + 1, x, tl->t[tl->n - 1]);
            msg_range(why, pi, 1);
            msg_add(why, ")");
            return 1;
        }
        tl->t[tl->n++] = x;
    }
    return 0;
}

/* FRAMES: "auto" (the run's own events, src/run/frames.h) or a TIMES list. */
static int parse_frames(const ParamInfo *pi, const char *text, Value *v, Msg *why)
{
    const char *s = text + strspn(text, " \t");
    size_t n = strlen(s);
    while (n > 0 && isspace((unsigned char)s[n - 1])) n--;
    if (n == 4 && !strncmp(s, "auto", 4)) {
        memset(&v->t, 0, sizeof v->t);
        v->t.automatic = 1;
        return 0;
    }
    if (parse_times(pi, text, v, why) == 0) return 0;
    msg_add(why, "; or auto (the run's own events)");
    return 1;
}

static int parse_value(const ParamInfo *pi, const char *text, Value *v, Msg *why)
{
    switch (pi->type) {
    case T_DBL: return parse_dbl(pi, text, v, why);
    case T_DBLINF: return parse_dblinf(pi, text, v, why);
    case T_INT: return parse_int(pi, text, v, why);
    case T_BOOL:
        return parse_word(BOOL_WORDS, sizeof BOOL_WORDS / sizeof BOOL_WORDS[0], text,
                          "a boolean", BOOL_ALLOWED, v, why);
    case T_SAWMODE:
        return parse_word(SAWMODE_WORDS, sizeof SAWMODE_WORDS / sizeof SAWMODE_WORDS[0], text,
                          "a saw mode", SAWMODE_ALLOWED, v, why);
    case T_WLFORM:
        return parse_word(WLFORM_WORDS, sizeof WLFORM_WORDS / sizeof WLFORM_WORDS[0], text,
                          "a weak-layer form", WLFORM_ALLOWED, v, why);
    case T_TIMES: return parse_times(pi, text, v, why);
    case T_FRAMES: return parse_frames(pi, text, v, why);
    }
    return 1;
}

static void store_value(Params *p, const ParamInfo *pi, const Value *v)
{
    void *f = field_of(p, pi);
    switch (pi->type) {
    case T_DBL:
    case T_DBLINF: *(double *)f = v->d; break;
    case T_INT:
    case T_BOOL:
    case T_SAWMODE:
    case T_WLFORM: *(int *)f = v->i; break;
    case T_TIMES:
    case T_FRAMES: *(TimeList *)f = v->t; break;
    }
}

/* ---- assigning one key ---------------------------------------------------- */

static int assign(Params *p, const ParamInfo *pi, const char *text, const Where *w, Msg *m)
{
    Value v;
    char why_buf[512];
    Msg why = msg_begin(why_buf, sizeof why_buf);
    if (parse_value(pi, text, &v, &why) != 0) {
        msg_where(m, w);
        msg_add(m, "%s.%s = %s%s", pi->section, pi->key, text[0] ? text : "(empty)", why_buf);
        return 1;
    }
    store_value(p, pi, &v);
    return 0;
}

static int set_entry(Params *p, const char *section, const char *key, const char *value,
                     const Where *w, Msg *m)
{
    if (!section_known(section)) {
        msg_where(m, w);
        msg_add(m, "unknown section [%s]; known sections: ", section);
        msg_known_sections(m);
        return 1;
    }
    const ParamInfo *pi = find_param(section, key);
    if (!pi) {
        msg_where(m, w);
        msg_add(m, "unknown key '%s' in section [%s]; known keys: ", key, section);
        msg_known_keys(m, section);
        return 1;
    }
    return assign(p, pi, value, w, m);
}

/* ---- defaults ------------------------------------------------------------- */

void params_defaults(Params *p)
{
    memset(p, 0, sizeof *p);
    for (size_t i = 0; i < N_PARAMS; i++) {
        char err[1024];
        Msg m = msg_begin(err, sizeof err);
        Where w = { "params.def", 0, NULL };
        /* A default that fails its own range is a bug in params.def, not a
         * user error, hence fatal. */
        if (assign(p, &TABLE[i], TABLE[i].def, &w, &m) != 0) dem_fatal("bad default: %s", err);
    }
}

/* ---- scene files ---------------------------------------------------------- */

/* State shared by the line reader and the inih handler (lines counted by
 * inifile.h's layer). */
typedef struct {
    IniLines in;
    const char *path;
    Params *p;
    Msg *m;
    int failed;    /* a message is in m; feed no more lines */
    int fail_line; /* line of that message */
} SceneReader;

static void reader_fail(SceneReader *r)
{
    r->failed = 1;
    r->fail_line = r->in.line;
}

/* inih calls the handler only for keys, so a misspelt section without keys
 * would pass unnoticed, and a misspelt one with keys would be reported at a
 * key line; the reader checks the header itself.  A header without ']' is left
 * to inih's syntax error. */
static void check_section_header(SceneReader *r, const char *s)
{
    const char *close = strchr(s, ']');
    if (!close) return;
    size_t n = (size_t)(close - (s + 1));
    if (section_known_n(s + 1, n)) return;
    msg_add(r->m, "%s:%d: unknown section [%.*s]; known sections: ", r->path, r->in.line, (int)n,
            s + 1);
    msg_known_sections(r->m);
    reader_fail(r);
}

static char *read_line(char *str, int num, void *stream)
{
    SceneReader *r = stream;
    if (r->failed) return NULL;
    const int got = ini_next_line(&r->in, str, num);
    if (got == INI_TOO_LONG) msg_add(r->m, "%s:%d: line is longer than %d characters", r->path, r->in.line, num - 2);
    if (got == INI_NUL) msg_add(r->m, "%s:%d: the line holds a NUL byte (a scene is a text file)", r->path, r->in.line);
    if (got == INI_DUPLICATE)
        msg_add(r->m, "%s:%d: %s is given twice (first at line %d); give each %s once", r->path, r->in.line, r->in.dup,
                r->in.dup_line, r->in.dup[0] == '[' ? "section" : "key");
    if (got < 0) reader_fail(r);
    if (got != INI_LINE) return NULL;
    if (str[0] == '[') check_section_header(r, str);
    return r->failed ? NULL : str;
}

/* A key given twice in a file never gets here: the line layer refuses it
 * (IniLines.unique_keys); a --set after the file does replace it. */
static int on_entry(void *user, const char *section, const char *name, const char *value)
{
    SceneReader *r = user;
    Where w = { r->path, r->in.line, NULL };
    if (section[0] == '\0') {
        msg_add(r->m, "%s:%d: key outside any section: '%s' comes before the first [section] header",
                r->path, r->in.line, name);
        reader_fail(r);
        return 0;
    }
    if (set_entry(r->p, section, name, value, &w, r->m) != 0) {
        reader_fail(r);
        return 0;
    }
    return 1;
}

/* inih only reports the number of a line it could not parse; quote that line
 * so the user sees what was wrong with it. */
static void msg_syntax_error(SceneReader *r, int line)
{
    char text[1024];
    ini_syntax_error(r->in.f, r->path, line, text, sizeof text);
    msg_clear(r->m);
    msg_add(r->m, "%s", text);
}

/* inih keeps going after a line it cannot parse and returns the first such
 * line; our own errors stop the reading.  Report whichever came first. */
static int finish_read(SceneReader *r, int ret)
{
    if (ret > 0 && (!r->failed || ret < r->fail_line)) {
        msg_syntax_error(r, ret);
        return 1;
    }
    if (r->failed) return 1;
    if (r->in.read_errno) {
        msg_add(r->m, "cannot read scene file '%s': %s", r->path, strerror(r->in.read_errno));
        return 1;
    }
    if (ret != 0) {
        msg_add(r->m, "%s: out of memory while parsing", r->path);
        return 1;
    }
    return 0;
}

int params_read_file(Params *p, const char *path, char *err, size_t errlen)
{
    Msg m = msg_begin(err, errlen);
    FILE *f = fopen(path, "r");
    if (!f) {
        msg_add(&m, "cannot open scene file '%s': %s", path, strerror(errno));
        return 1;
    }
    /* Parse into a copy so a bad file leaves *p untouched. */
    Params work = *p;
    SceneReader r = { .in = { .f = f, .unique_keys = 1 }, .path = path, .p = &work, .m = &m };
    int ret = ini_parse_stream(read_line, &r, on_entry, &r);
    int status = finish_read(&r, ret);
    ini_lines_free(&r.in);
    fclose(f);
    if (status == 0) *p = work;
    return status;
}

/* ---- --set overrides ------------------------------------------------------ */

/* Splits "section.key=value" in place (the key ends at the first '=', the
 * section at the first '.' before it); 0 if the text has not that form. */
static int split_assignment(char *s, char **section, char **key, char **value)
{
    char *eq = strchr(s, '=');
    char *dot = eq ? memchr(s, '.', (size_t)(eq - s)) : NULL;
    if (!dot) return 0;
    *eq = '\0';
    *dot = '\0';
    *section = text_trim(s);
    *key = text_trim(dot + 1);
    *value = text_trim(eq + 1);
    return (*section)[0] != '\0' && (*key)[0] != '\0';
}

int params_set(Params *p, const char *assignment, char *err, size_t errlen)
{
    Msg m = msg_begin(err, errlen);
    Where w = { NULL, 0, assignment };
    size_t n = strlen(assignment);
    char *copy = dem_malloc(n + 1);
    memcpy(copy, assignment, n + 1);
    char *section, *key, *value;
    int status = 1;
    if (split_assignment(copy, &section, &key, &value)) {
        status = set_entry(p, section, key, value, &w, &m);
    } else {
        msg_where(&m, &w);
        msg_add(&m, "expected the form section.key=value");
    }
    free(copy);
    return status;
}

/* ---- a Params struct from elsewhere (a checkpoint) ------------------------ */

/* One word-valued field holds one of its words' values. */
static int word_value_ok(const Word *words, size_t n, int v)
{
    for (size_t k = 0; k < n; k++)
        if (words[k].value == v) return 1;
    return 0;
}

/* Field pi of p holds a value its key could have been given; 0 if so, else
 * the reason appended to why. */
static int field_invalid(const Params *p, const ParamInfo *pi, Msg *why)
{
    const void *f = field_of_const(p, pi);
    double d;
    int i;
    switch (pi->type) {
    case T_DBL:
    case T_DBLINF:
        memcpy(&d, f, sizeof d);
        if (pi->type == T_DBLINF && d == INFINITY) return 0;
        if (isfinite(d) && in_range(pi, d)) return 0;
        msg_add(why, " = %g", d);
        msg_not(why, pi, "a value in range");
        return 1;
    case T_INT:
        memcpy(&i, f, sizeof i);
        if (in_range(pi, (double)i)) return 0;
        msg_add(why, " = %d", i);
        msg_out_of_range(why, pi);
        return 1;
    case T_BOOL:
    case T_SAWMODE:
    case T_WLFORM: {
        memcpy(&i, f, sizeof i);
        const Word *w = pi->type == T_BOOL ? BOOL_WORDS : pi->type == T_SAWMODE ? SAWMODE_WORDS : WLFORM_WORDS;
        const size_t n = pi->type == T_BOOL ? sizeof BOOL_WORDS / sizeof BOOL_WORDS[0]
                         : pi->type == T_SAWMODE ? sizeof SAWMODE_WORDS / sizeof SAWMODE_WORDS[0]
                                                 : sizeof WLFORM_WORDS / sizeof WLFORM_WORDS[0];
        if (word_value_ok(w, n, i)) return 0;
        msg_add(why, " = %d is none of its words' values", i);
        return 1;
    }
    case T_TIMES:
    case T_FRAMES: {
        TimeList tl;
        memcpy(&tl, f, sizeof tl);
        if (tl.automatic != 0 && !(pi->type == T_FRAMES && tl.automatic == 1 && tl.n == 0)) {
            msg_add(why, " is marked auto (%d) with %d times: not a value it could be given", tl.automatic, tl.n);
            return 1;
        }
        if (tl.n < 0 || tl.n > PARAM_MAX_TIMES) {
            msg_add(why, " has %d entries (allowed 0 .. %d)", tl.n, PARAM_MAX_TIMES);
            return 1;
        }
        for (int k = 0; k < tl.n; k++)
            if (!(isfinite(tl.t[k]) && in_range(pi, tl.t[k]) && (k == 0 || tl.t[k] > tl.t[k - 1]))) {
                msg_add(why, ": entry %d = %g is not an ascending time in ", k + 1, tl.t[k]);
                msg_range(why, pi, 1);
                return 1;
            }
        return 0;
    }
    }
    return 1;
}

int params_validate(const Params *p, char *err, size_t errlen)
{
    Msg m = msg_begin(err, errlen);
    for (size_t k = 0; k < N_PARAMS; k++) {
        char why_buf[512];
        Msg why = msg_begin(why_buf, sizeof why_buf);
        if (!field_invalid(p, &TABLE[k], &why)) continue;
        msg_add(&m, "%s.%s%s", TABLE[k].section, TABLE[k].key, why_buf);
        return 1;
    }
    return params_check(p, err, errlen);
}

/* ---- cross-key checks ----------------------------------------------------- */

__attribute__((format(printf, 2, 3)))
static int check_failed(Msg *m, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    msg_vadd(m, fmt, ap);
    va_end(ap);
    return 1;
}

/* A listed output time the run never reaches (the lists are ascending: the
 * last entry decides); refused before the run rather than missing after it. */
static int frames_beyond_end(Msg *m, const char *key, const TimeList *tl, double t_end)
{
    if (tl->n == 0 || tl->t[tl->n - 1] <= t_end) return 0;
    return check_failed(m, "%s: entry %d = %g s is after run.t_end = %g s, so the run never reaches it (allowed: "
                        "times up to run.t_end; or auto, the run's own events)", key, tl->n, tl->t[tl->n - 1], t_end);
}

/* Conditions are written as !(holds) so that a NaN fails them too. */
int params_check(const Params *p, char *err, size_t errlen)
{
    Msg m = msg_begin(err, errlen);
    double r = p->slab_grain_radius;
    /* the contact spring scales with the slice depth pi r from the reference
     * depth pi x 1 cm (src/scene/micro.c), so its modulus does not depend on r */
    double e_min = p->contact_normal_stiffness / (M_PI * 0.01);
    const double rw = p->weak_layer_grain_radius > 0.0 ? p->weak_layer_grain_radius : 0.5 * r;
    if (p->weak_layer_present && !(p->weak_layer_thickness >= (2.0 + sqrt(3.0)) * rw * (1.0 - 1e-9)))
        return check_failed(&m, "weak_layer.thickness = %g m must be >= (2 + sqrt 3) * r_wl = %g m "
                            "(two lattice rows of weak-layer grains of radius r_wl = %g m; "
                            "see weak_layer.grain_radius)", p->weak_layer_thickness, (2.0 + sqrt(3.0)) * rw, rw);
    if (p->weak_layer_present && !(p->weak_layer_form_width >= 2.0 * rw * (1.0 - 1e-9)))
        return check_failed(&m, "weak_layer.form_width = %g m must be >= 2 * r_wl = %g m (one grain)",
                            p->weak_layer_form_width, 2.0 * rw);
    if (!(p->slab_youngs_modulus > e_min))
        return check_failed(&m, "slab.youngs_modulus = %g Pa must be > contact.normal_stiffness / "
                            "(pi * 0.01 m) = %g Pa, the contacts' own modulus (else the slab bond "
                            "stiffness E pi r - k_n is not positive)", p->slab_youngs_modulus, e_min);
    if (!(p->slab_thickness >= 4 * r))
        return check_failed(&m, "slab.thickness = %g m must be >= 4 * slab.grain_radius = %g m "
                            "(at least two grain rows)", p->slab_thickness, 4 * r);
    if (!(p->geometry_column_length >= 20 * r))
        return check_failed(&m, "geometry.column_length = %g m must be >= 20 * slab.grain_radius = "
                            "%g m (at least ten slab grains)", p->geometry_column_length, 20 * r);
    if (p->analysis_energy && p->run_damping > 0.0)
        return check_failed(&m, "analysis.energy = on needs run.damping = 0 (the energy accounting books the dashpots, "
                            "friction and breakage, not local damping; run.damping = %g)", p->run_damping);
    if (p->run_stop_at_outcome && !(p->analysis_crack && p->analysis_arrest))
        return check_failed(&m, "run.stop_at_outcome = on needs analysis.crack and analysis.arrest on (they decide the "
                            "outcome: the weak-layer front and the slab fracture)");
    if (frames_beyond_end(&m, "output.snapshot_times", &p->output_snapshot_times, p->run_t_end)
        || frames_beyond_end(&m, "output.vtk_times", &p->output_vtk_times, p->run_t_end))
        return 1;
    if (!(p->saw_thickness < 2.0 * rw))
        return check_failed(&m, "saw.thickness = %g m must be < 2 * r_wl = %g m "
                            "(the weak-layer grain diameter)", p->saw_thickness, 2.0 * rw);
    return 0;
}

/* ---- JSON ----------------------------------------------------------------- */

/* JSON has no infinity; "inf" is written as a string, as the scene file
 * spells it (jsonio.h). */
static json_t *json_value(const Params *p, const ParamInfo *pi)
{
    const void *v = field_of_const(p, pi);
    switch (pi->type) {
    case T_INT: return json_integer(*(const int *)v);
    case T_BOOL: return json_boolean(*(const int *)v);
    case T_SAWMODE: return json_string(*(const int *)v == SAW_CUT ? "cut" : "blade");
    case T_WLFORM: return json_string(*(const int *)v == WL_FORM_TRIANGLE ? "triangle" : "lambda");
    case T_TIMES:
    case T_FRAMES: {
        const TimeList *tl = v;
        if (tl->automatic) return json_string("auto");
        json_t *a = jo_array();
        for (int k = 0; k < tl->n; k++) jo_append(a, jo_number(tl->t[k]));
        return a;
    }
    default: return jo_number_inf(*(const double *)v); /* T_DBL, T_DBLINF */
    }
}

json_t *params_json(const Params *p)
{
    json_t *o = jo_object(), *sec = NULL;
    for (size_t i = 0; i < N_PARAMS; i++) {
        if (first_of_section(i)) {
            sec = jo_object();
            jo_set(o, TABLE[i].section, sec);
        }
        jo_set(sec, TABLE[i].key, json_value(p, &TABLE[i]));
    }
    return o;
}

/* ---- Markdown ------------------------------------------------------------- */

/* A '|' in a doc string would end the table cell. */
static void write_md_cell(FILE *f, const char *s)
{
    for (; *s; s++) {
        if (*s == '|') fputc('\\', f);
        fputc(*s, f);
    }
}

static void write_md_allowed(FILE *f, const ParamInfo *pi)
{
    char buf[160];
    Msg m = msg_begin(buf, sizeof buf);
    switch (pi->type) {
    case T_DBL:
    case T_DBLINF: msg_range(&m, pi, 0); break;
    case T_INT:
        msg_add(&m, "integer ");
        msg_range(&m, pi, 0);
        break;
    case T_BOOL: msg_add(&m, "%s", BOOL_ALLOWED); break;
    case T_SAWMODE: msg_add(&m, "%s", SAWMODE_ALLOWED); break;
    case T_WLFORM: msg_add(&m, "%s", WLFORM_ALLOWED); break;
    case T_TIMES:
    case T_FRAMES:
        if (pi->type == T_FRAMES) msg_add(&m, "auto (the run's events), or ");
        msg_add(&m, "up to %d ascending times, each ", PARAM_MAX_TIMES);
        msg_range(&m, pi, 0);
        msg_add(&m, "; empty: none");
        break;
    }
    fputs(buf, f);
}

static void write_md_row(FILE *f, const ParamInfo *pi)
{
    fprintf(f, "| `%s` | ", pi->key);
    if (pi->def[0]) fprintf(f, "`%s`", pi->def);
    else fputs("(empty)", f);
    fputs(" | ", f);
    write_md_allowed(f, pi);
    fprintf(f, " | %s | ", pi->unit);
    write_md_cell(f, pi->doc);
    fputs(" |\n", f);
}

void params_write_markdown(FILE *f)
{
    for (size_t i = 0; i < N_PARAMS; i++) {
        if (!first_of_section(i)) continue;
        const char *section = TABLE[i].section;
        fprintf(f, "## [%s]\n\n", section);
        fputs("| key | default | allowed | unit | meaning |\n", f);
        fputs("|-----|---------|---------|------|---------|\n", f);
        for (size_t j = i; j < N_PARAMS; j++)
            if (strcmp(TABLE[j].section, section) == 0) write_md_row(f, &TABLE[j]);
        fputc('\n', f);
    }
}
