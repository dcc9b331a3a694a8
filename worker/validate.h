/* JSON-schema validation (the subset of keywords our schemas use) with every error
 * collected, each with its JSON path and reason ("body.N: must be >= 2, got 0").
 *
 * Keywords: type (string or array; "integer" = a number with an integral value),
 * properties, required, additionalProperties (false or a schema), enum, const,
 * minimum, maximum, exclusiveMinimum, exclusiveMaximum (numbers, draft 6+),
 * minLength, maxLength, items (one schema), minItems, maxItems, oneOf.
 * Annotations (title, description, default, $schema, $id) are ignored. */
#ifndef RUBBLE_WRK_VALIDATE_H
#define RUBBLE_WRK_VALIDATE_H

#include <cjson/cJSON.h>

/* A list of (path, reason) pairs. */
typedef struct wrk_errlist {
  cJSON *items; /* array of {"path": ..., "reason": ...} */
  int count;
} wrk_errlist;

void wrk_errlist_init(wrk_errlist *e);
void wrk_errlist_free(wrk_errlist *e);
/* Adds one error; path "" means the document itself. */
void wrk_errlist_add(wrk_errlist *e, const char *path, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
/* "path: reason; path: reason" (malloc'd; "" when empty). */
char *wrk_errlist_message(const wrk_errlist *e);
/* True when some error's path equals `path`. */
int wrk_errlist_has(const wrk_errlist *e, const char *path);

/* Validates doc against schema, appending every violation to errs. Returns the number
 * of errors added. */
int wrk_schema_validate(const cJSON *schema, const cJSON *doc, wrk_errlist *errs);

/* The cap on one JSON text the worker reads: a job file or one protocol line (a job is
 * ~2 KB; README "Bounds"). */
#define WRK_MAX_JSON_BYTES (1 << 20)

/* Parses text[0..len) as exactly one JSON value: a NUL byte, a "\u0000" escape (a string
 * cut short), anything but white space after the value, or a key given twice in one
 * object is an error added to errs (path "" or the object's path). NULL on error. */
cJSON *wrk_json_parse_strict(const char *text, size_t len, wrk_errlist *errs);

/* Short human description of a JSON value for messages: 0, 2.5, "abc", an object... */
void wrk_json_describe(const cJSON *v, char *buf, size_t len);

#endif
