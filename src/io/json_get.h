/* json_get.h -- read one value out of a JSON document by a dotted path.
 *
 * Enough JSON to read what `pst run` writes (summary.json): objects are
 * searched member by member at each level of the path ("analysis.outcome",
 * "parameters.geometry.column_length"); arrays are skipped, not indexed.
 * Strings are returned as written between the quotes (escapes kept), which
 * is all the keys and enum-like values of summary.json need.
 */
#ifndef SNOWDEM_JSON_GET_H
#define SNOWDEM_JSON_GET_H

#include <stddef.h>

/* The number at path; NaN when the member is missing, null, a string or
 * malformed (summary.json writes non-finite numbers as null). */
double json_get_number(const char *text, const char *path);

/* The string at path copied into out[n] (truncated); returns 0, or nonzero
 * with out = "" when the member is missing or not a string. */
int json_get_string(const char *text, const char *path, char *out, size_t n);

/* Whole file as a malloc'd NUL-terminated string, or NULL (errno set). */
char *json_read_file(const char *path);

#endif
