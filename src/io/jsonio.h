/* jsonio.h -- every JSON document pst reads or writes goes through jansson
 * (Debian libjansson-dev) and these few helpers.
 *
 * Owns: the house layout of written JSON and the checks on JSON read back.
 *
 * Writing.  Build a document with jo_object() and the jo_* setters, then
 * jo_write() it (atomically, DIR/NAME) or jo_print() it.  Conventions:
 *   - a non-finite number is null (jo_num), or "inf" / "-inf" where a key
 *     documents infinity (jo_num_inf: the scene file spells it that way);
 *   - numbers are printed exactly and shortest (0.2, not 0.20000000000000001:
 *     jansson prints %.17g, which the dump then shortens to the shortest
 *     text that reads back to the same double, text.h's format_exact);
 *   - two-space indent, one member per line, keys in insertion order.
 * A run's outputs are written through the output table (outputs.h), which
 * calls these with the table's keys.
 *
 * Reading.  ji_load() parses strictly (RFC 8259, duplicate keys refused, no
 * trailing text, numbers that overflow refused) and names the file, line
 * and column of the first error.  Values are then looked up by dotted path
 * ("analysis.outcome") with their expected type checked, so a document that
 * was edited, truncated or written by something else is refused with a
 * message instead of being misread.
 */
#ifndef SNOWDEM_JSONIO_H
#define SNOWDEM_JSONIO_H

#include <jansson.h>
#include <stddef.h>
#include <stdio.h>

/* ---- writing ---- */
json_t *jo_object(void);
json_t *jo_array(void);
void jo_set(json_t *obj, const char *key, json_t *value); /* takes value over */
void jo_num(json_t *obj, const char *key, double v);      /* null when not finite */
void jo_num_inf(json_t *obj, const char *key, double v);  /* "inf"/"-inf"; null for NaN */
void jo_int(json_t *obj, const char *key, long long v);
void jo_bool(json_t *obj, const char *key, int v);
void jo_str(json_t *obj, const char *key, const char *s);
json_t *jo_number(double v);                              /* for arrays: null when not finite */
json_t *jo_number_inf(double v);                          /* "inf"/"-inf"; null for NaN */
void jo_append(json_t *array, json_t *value);             /* takes value over */
/* The document as text in the house layout, with a final newline (malloc'd). */
char *jo_dumps(const json_t *doc);
/* Atomically to DIR/NAME; 0 on success. */
int jo_write(const json_t *doc, const char *dir, const char *name);
int jo_print(FILE *f, const json_t *doc);

/* ---- reading ---- */
/* The parsed file, or NULL with "PATH: line L, column C: WHY" in err. */
json_t *ji_load(const char *path, char *err, size_t len);
/* The same for a text in memory (name for messages). */
json_t *ji_loads(const char *text, const char *name, char *err, size_t len);
/* The value at a dotted path below an object, or NULL when a member is missing. */
json_t *ji_path(const json_t *doc, const char *path);
/* A number (or null, or "inf"/"-inf" when inf_ok) at path into *x; NAN when
 * missing or null.  Nonzero with "NAME: PATH: ..." in err for another type. */
int ji_number(const json_t *doc, const char *path, int inf_ok, double *x, const char *name, char *err, size_t len);
/* The string at path into out[n] (0), "" when missing or null (0); nonzero
 * with a message for another type or a string that does not fit. */
int ji_string(const json_t *doc, const char *path, char *out, size_t n, const char *name, char *err, size_t len);

#endif
