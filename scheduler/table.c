/* Row output for query, export and status: an aligned text table, CSV (RFC 4180 quoting)
 * or a JSON array of objects with typed values. Used as a db_row_cb. */
#define _GNU_SOURCE
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sch.h"

struct sch_table {
  sch_fmt fmt;
  FILE *out;
  int ncol;
  char **names;
  char **cells; /* table: rows * ncol */
  size_t nrows, cap;
  cJSON *json;
};

sch_table *sch_table_new(sch_fmt fmt, FILE *out)
{
  sch_table *t = calloc(1, sizeof *t);
  if (!t) abort();
  t->fmt = fmt;
  t->out = out;
  if (fmt == SCH_FMT_JSON) t->json = cJSON_CreateArray();
  return t;
}

static void csv_field(FILE *f, const char *s)
{
  if (!s) return;
  if (!strpbrk(s, ",\"\n\r")) {
    fputs(s, f);
    return;
  }
  fputc('"', f);
  for (; *s; s++) {
    if (*s == '"') fputc('"', f);
    fputc(*s, f);
  }
  fputc('"', f);
}

static void set_names(sch_table *t, int ncol, const char *const *names)
{
  if (t->names) return;
  t->ncol = ncol;
  t->names = calloc((size_t)ncol + 1, sizeof *t->names);
  for (int i = 0; i < ncol; i++) t->names[i] = strdup(names[i]);
  if (t->fmt == SCH_FMT_CSV) {
    for (int i = 0; i < ncol; i++) {
      if (i) fputc(',', t->out);
      csv_field(t->out, names[i]);
    }
    fputc('\n', t->out);
  }
}

void sch_table_columns(sch_table *t, int ncol, const char *const *names)
{
  set_names(t, ncol, names);
}

cJSON *sch_row_object(int ncol, const char *const *names, const char *const *vals, const int *types)
{
  cJSON *o = cJSON_CreateObject();
  for (int i = 0; i < ncol; i++) {
    if (types[i] == DB_NULL)
      cJSON_AddNullToObject(o, names[i]);
    else if (types[i] == DB_INT || types[i] == DB_REAL)
      cJSON_AddNumberToObject(o, names[i], strtod(vals[i], NULL));
    else
      cJSON_AddStringToObject(o, names[i], vals[i]);
  }
  return o;
}

int sch_row_json(void *ud, int ncol, const char *const *names, const char *const *vals,
                 const int *types)
{
  cJSON_AddItemToArray((cJSON *)ud, sch_row_object(ncol, names, vals, types));
  return 0;
}

int sch_table_row(void *ud, int ncol, const char *const *names, const char *const *vals,
                  const int *types)
{
  sch_table *t = ud;
  char buf[64];
  set_names(t, ncol, names);
  t->nrows++;
  if (t->fmt == SCH_FMT_CSV) {
    for (int i = 0; i < ncol; i++) {
      if (i) fputc(',', t->out);
      if (types[i] != DB_NULL) csv_field(t->out, vals[i]);
    }
    fputc('\n', t->out);
  } else if (t->fmt == SCH_FMT_JSON) {
    cJSON_AddItemToArray(t->json, sch_row_object(ncol, names, vals, types));
  } else {
    if (t->nrows > t->cap) {
      t->cap = t->cap ? 2 * t->cap : 64;
      t->cells = realloc(t->cells, t->cap * (size_t)ncol * sizeof *t->cells);
      if (!t->cells) abort();
    }
    for (int i = 0; i < ncol; i++)
      t->cells[(t->nrows - 1) * (size_t)ncol + (size_t)i] =
          strdup(sch_cell(vals[i], types[i], buf, sizeof buf));
  }
  return 0;
}

size_t sch_table_rows(const sch_table *t) { return t->nrows; }

void sch_table_end(sch_table *t)
{
  if (t->fmt == SCH_FMT_JSON) {
    sch_json_print(t->json);
  } else if (t->fmt == SCH_FMT_TABLE && t->names) {
    size_t nc = (size_t)t->ncol;
    size_t *w = calloc(nc, sizeof *w);
    for (size_t i = 0; i < nc; i++) w[i] = strlen(t->names[i]);
    for (size_t r = 0; r < t->nrows; r++)
      for (size_t i = 0; i < nc; i++) {
        size_t l = strlen(t->cells[r * nc + i]);
        if (l > w[i]) w[i] = l;
      }
    /* the last column unpadded: no trailing blanks */
    for (size_t i = 0; i < nc; i++)
      fprintf(t->out, "%s%-*s", i ? "  " : "", i + 1 < nc ? (int)w[i] : 0, t->names[i]);
    fputc('\n', t->out);
    for (size_t r = 0; r < t->nrows; r++) {
      for (size_t i = 0; i < nc; i++)
        fprintf(t->out, "%s%-*s", i ? "  " : "", i + 1 < nc ? (int)w[i] : 0, t->cells[r * nc + i]);
      fputc('\n', t->out);
    }
    free(w);
  }
  fflush(t->out);
}

void sch_table_free(sch_table *t)
{
  if (!t) return;
  for (size_t r = 0; t->fmt == SCH_FMT_TABLE && r < t->nrows; r++)
    for (int i = 0; i < t->ncol; i++) free(t->cells[r * (size_t)t->ncol + (size_t)i]);
  free(t->cells);
  for (int i = 0; i < t->ncol; i++) free(t->names[i]);
  free(t->names);
  cJSON_Delete(t->json);
  free(t);
}

int sch_parse_format(const char *s, sch_fmt *f)
{
  if (!strcmp(s, "table"))
    *f = SCH_FMT_TABLE;
  else if (!strcmp(s, "csv"))
    *f = SCH_FMT_CSV;
  else if (!strcmp(s, "json"))
    *f = SCH_FMT_JSON;
  else
    return -1;
  return 0;
}
