/* Test helper for the protocol tests: validates protocol lines against a JSON schema
 * (the worker's own validator, the keyword subset of worker/validate.h) and reads fields.
 *   jtool validate SCHEMA FILE TYPE   every line of FILE with "type" TYPE must validate
 *   jtool lines FILE                  every line is a JSON object of a protocol type
 *   jtool count FILE TYPE             lines of that type
 *   jtool get FILE TYPE PATH          a field (a.b.c) of the last line of that type */
#define _GNU_SOURCE
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "validate.h"

static char *slurp(const char *path)
{
  FILE *f = fopen(path, "rb");
  if (!f) {
    perror(path);
    exit(2);
  }
  fseek(f, 0, SEEK_END);
  long n = ftell(f);
  fseek(f, 0, SEEK_SET);
  char *b = malloc((size_t)n + 1);
  if (fread(b, 1, (size_t)n, f) != (size_t)n) {
    perror(path);
    exit(2);
  }
  b[n] = '\0';
  fclose(f);
  return b;
}

static const char *type_of(const cJSON *j)
{
  const cJSON *t = cJSON_GetObjectItemCaseSensitive(j, "type");
  return cJSON_IsString(t) ? t->valuestring : "";
}

int main(int argc, char **argv)
{
  if (argc < 3) {
    fprintf(stderr, "usage: see jtool.c\n");
    return 2;
  }
  const char *cmd = argv[1];
  int validate = strcmp(cmd, "validate") == 0;
  cJSON *schema = NULL;
  if (validate) {
    if (argc != 5) return 2;
    char *s = slurp(argv[2]);
    schema = cJSON_Parse(s);
    free(s);
    if (!schema) {
      fprintf(stderr, "jtool: %s: not JSON\n", argv[2]);
      return 2;
    }
  }
  const char *file = validate ? argv[3] : argv[2];
  const char *want = validate ? argv[4] : argc > 3 ? argv[3] : "";
  char *text = slurp(file);
  int bad = 0, count = 0;
  cJSON *last = NULL;
  for (char *line = strtok(text, "\n"); line; line = strtok(NULL, "\n")) {
    cJSON *j = cJSON_Parse(line);
    if (strcmp(cmd, "lines") == 0) {
      const char *t = j ? type_of(j) : "";
      if (!cJSON_IsObject(j) ||
          (strcmp(t, "progress") && strcmp(t, "result") && strcmp(t, "error"))) {
        printf("not a protocol line: %.200s\n", line);
        bad = 1;
      }
      count++;
      cJSON_Delete(j);
      continue;
    }
    if (!j || strcmp(type_of(j), want) != 0) {
      cJSON_Delete(j);
      continue;
    }
    count++;
    if (validate) {
      wrk_errlist e;
      wrk_errlist_init(&e);
      if (wrk_schema_validate(schema, j, &e) > 0) {
        char *m = wrk_errlist_message(&e);
        printf("invalid %s line: %s\n", want, m);
        free(m);
        bad = 1;
      }
      wrk_errlist_free(&e);
    }
    cJSON_Delete(last);
    last = j;
  }
  int rc = bad;
  if (strcmp(cmd, "count") == 0)
    printf("%d\n", count);
  else if (validate && count == 0) {
    printf("no %s line\n", want);
    rc = 1;
  } else if (strcmp(cmd, "lines") == 0 && count == 0) {
    printf("no lines\n");
    rc = 1;
  } else if (strcmp(cmd, "get") == 0) {
    if (argc != 5 || !last) return 1;
    const cJSON *v = last;
    char *path = strdup(argv[4]);
    for (char *k = strtok(path, "."); k && v; k = strtok(NULL, "."))
      v = cJSON_GetObjectItemCaseSensitive(v, k);
    free(path);
    if (!v) return 1;
    if (cJSON_IsString(v))
      printf("%s\n", v->valuestring);
    else if (cJSON_IsNumber(v))
      printf("%.17g\n", v->valuedouble);
    else {
      char *s = cJSON_PrintUnformatted(v);
      printf("%s\n", s);
      free(s);
    }
  }
  cJSON_Delete(last);
  cJSON_Delete(schema);
  free(text);
  return rc;
}
