/* rubble init --accuracy reference: the campaign at the paper-faithful accuracy (docs/design.md 3.7).
 * The spec is rewritten before it is parsed: name + "-reference", base.numerics.accuracy =
 * "reference" and the numerics the reference fixes left out (the worker then uses
 * h = t_c/50, theta 0.3, gravity every step, no skips, fixed end). A spec that sweeps one
 * of those fields is refused: its points would all be the same reference job. */
#define _GNU_SOURCE
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sch.h"

static const char *const fixed[] = {"numerics.h",
                                    "numerics.steps_per_contact",
                                    "numerics.theta",
                                    "numerics.gravity_every",
                                    "numerics.approach_f",
                                    "numerics.approach_dlimit",
                                    "numerics.departure_f",
                                    "numerics.accuracy",
                                    "run.end",
                                    NULL};

static int is_fixed(const char *path)
{
  for (int i = 0; fixed[i]; i++)
    if (!strcmp(fixed[i], path)) return 1;
  return 0;
}

static int refuse_swept(const cJSON *axes, char *err, size_t errlen)
{
  int i = 0;
  for (const cJSON *a = cJSON_IsArray(axes) ? axes->child : NULL; a; a = a->next, i++) {
    const cJSON *f = cJSON_GetObjectItemCaseSensitive(a, "field");
    if (cJSON_IsString(f) && is_fixed(f->valuestring)) {
      snprintf(err, errlen, "axes[%d].field: %s is fixed by --accuracy reference; drop the axis", i,
               f->valuestring);
      return -1;
    }
    const cJSON *cases = cJSON_GetObjectItemCaseSensitive(a, "cases");
    int k = 0;
    for (const cJSON *c = cJSON_IsArray(cases) ? cases->child : NULL; c; c = c->next, k++)
      for (const cJSON *g = cJSON_IsObject(c) ? c->child : NULL; g; g = g->next)
        if (is_fixed(g->string)) {
          snprintf(err, errlen, "axes[%d].cases[%d].%s: fixed by --accuracy reference; drop it", i,
                   k, g->string);
          return -1;
        }
  }
  return 0;
}

int sch_spec_reference(cJSON *root, char *err, size_t errlen)
{
  if (!cJSON_IsObject(root)) return 0; /* the parser names what is wrong */
  if (refuse_swept(cJSON_GetObjectItemCaseSensitive(root, "axes"), err, errlen)) return -1;
  cJSON *name = cJSON_GetObjectItemCaseSensitive(root, "name");
  if (cJSON_IsString(name)) {
    char *n = NULL;
    if (asprintf(&n, "%s-reference", name->valuestring) < 0) return -1;
    cJSON_ReplaceItemInObjectCaseSensitive(root, "name", cJSON_CreateString(n));
    free(n);
  }
  cJSON *base = cJSON_GetObjectItemCaseSensitive(root, "base");
  if (!base) base = cJSON_AddObjectToObject(root, "base");
  if (!cJSON_IsObject(base)) return 0;
  for (int i = 0; fixed[i]; i++) {
    char group[32];
    const char *dot = strchr(fixed[i], '.');
    snprintf(group, sizeof group, "%.*s", (int)(dot - fixed[i]), fixed[i]);
    cJSON *g = cJSON_GetObjectItemCaseSensitive(base, group);
    if (cJSON_IsObject(g)) cJSON_DeleteItemFromObjectCaseSensitive(g, dot + 1);
  }
  cJSON *num = cJSON_GetObjectItemCaseSensitive(base, "numerics");
  if (!num) num = cJSON_AddObjectToObject(base, "numerics");
  if (cJSON_IsObject(num)) cJSON_AddStringToObject(num, "accuracy", "reference");
  return 0;
}
