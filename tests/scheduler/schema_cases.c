/* Test helper: for every field of the embedded job schema (libwrkjob), one value just
 * outside its range, as lines "group.field<TAB>JSON value": below a minimum (by 1 for
 * integers, else by a relative 1e-6 or 1e-9), at an exclusive minimum, above a maximum,
 * a string outside an enum, a string longer than maxLength, the empty string below
 * minLength. A field with no bound gets no line. With "fields": every field path. */
#define _GNU_SOURCE
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "job.h"

static double below(double m, int integer)
{
  return integer ? m - 1 : m - fmax(fabs(m) * 1e-6, 1e-9);
}
static double above(double m, int integer)
{
  return integer ? m + 1 : m + fmax(fabs(m) * 1e-6, 1e-9);
}

static void field(const char *path, const cJSON *s, int list)
{
  if (list) {
    printf("%s\n", path);
    return;
  }
  const cJSON *t = cJSON_GetObjectItem(s, "type"), *k;
  int integer = cJSON_IsString(t) && strcmp(t->valuestring, "integer") == 0;
  if ((k = cJSON_GetObjectItem(s, "minimum")))
    printf("%s\t%.17g\n", path, below(k->valuedouble, integer));
  if ((k = cJSON_GetObjectItem(s, "exclusiveMinimum"))) printf("%s\t%.17g\n", path, k->valuedouble);
  if ((k = cJSON_GetObjectItem(s, "maximum")))
    printf("%s\t%.17g\n", path, above(k->valuedouble, integer));
  if (cJSON_GetObjectItem(s, "enum")) printf("%s\t\"not-a-choice\"\n", path);
  if ((k = cJSON_GetObjectItem(s, "maxLength"))) {
    printf("%s\t\"", path);
    for (int i = 0; i <= k->valueint; i++) putchar('a');
    printf("\"\n");
  }
  if ((k = cJSON_GetObjectItem(s, "minLength")) && k->valueint > 0) printf("%s\t\"\"\n", path);
}

int main(int argc, char **argv)
{
  int list = argc > 1 && strcmp(argv[1], "fields") == 0;
  const cJSON *props = cJSON_GetObjectItem(wrk_job_schema(), "properties"), *g, *f;
  if (!props) return 1;
  cJSON_ArrayForEach(g, props)
  {
    const cJSON *gp = cJSON_GetObjectItem(g, "properties");
    if (!gp) continue; /* "type", "id": set by the scheduler, not by a spec */
    cJSON_ArrayForEach(f, gp)
    {
      char path[128];
      snprintf(path, sizeof path, "%s.%s", g->string, f->string);
      field(path, f, list);
    }
  }
  return 0;
}
