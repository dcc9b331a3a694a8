/* Content-hash job ids (docs/design.md section 2: job identity is content): the identity fields
 * of a job in canonical JSON (worker/canon.c) plus the physics version, XXH3-128. */
#define _GNU_SOURCE
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "canon.h"
#include "engine.h"
#include "job.h"
#include "sch.h"

/* The one canonical printer (worker/canon.c); a job description is a few kB, so running
 * out of memory there is not recovered from. */
char *sch_canon_json(const cJSON *v)
{
  char *s = wrk_canon_print(v);
  if (!s) abort();
  return s;
}

/* body.carve at its packing's own rule and body.spin_about at its default (worker/job.h)
 * are the job without them: the fields came after jobs that ran by those rules, whose ids
 * stay. */
static void drop_default_body(cJSON *j)
{
  cJSON *b = cJSON_GetObjectItemCaseSensitive(j, "body");
  const cJSON *c = cJSON_GetObjectItemCaseSensitive(b, "carve");
  const cJSON *p = cJSON_GetObjectItemCaseSensitive(b, "packing");
  const cJSON *s = cJSON_GetObjectItemCaseSensitive(b, "spin_about");
  const char *carve = wrk_default_carve(cJSON_IsString(p) ? p->valuestring : NULL);
  if (cJSON_IsString(c) && !strcmp(c->valuestring, carve))
    cJSON_DeleteItemFromObjectCaseSensitive(b, "carve");
  if (cJSON_IsString(s) && !strcmp(s->valuestring, WRK_DEF_SPIN_ABOUT))
    cJSON_DeleteItemFromObjectCaseSensitive(b, "spin_about");
}

cJSON *sch_job_identity(const cJSON *job)
{
  cJSON *j = cJSON_Duplicate(job, 1);
  if (!j) return NULL;
  drop_default_body(j);
  cJSON_DeleteItemFromObjectCaseSensitive(j, "id");
  cJSON_DeleteItemFromObjectCaseSensitive(j, "type");
  for (cJSON *g = j->child, *gn; g; g = gn) {
    gn = g->next;
    if (!cJSON_IsObject(g)) continue;
    for (cJSON *f = g->child, *fn; f; f = fn) {
      fn = f->next;
      char path[256];
      snprintf(path, sizeof path, "%s.%s", g->string, f->string);
      const sch_field *fd = sch_field_find(path);
      if (fd && !fd->identity) cJSON_Delete(cJSON_DetachItemViaPointer(g, f));
    }
    if (!g->child) cJSON_Delete(cJSON_DetachItemViaPointer(j, g));
  }
  return j;
}

void sch_job_id(const cJSON *job, char out[33])
{
  cJSON *ident = sch_job_identity(job);
  char *canon = sch_canon_json(ident);
  cJSON_Delete(ident);
  size_t n = strlen(canon);
  const char *tail = "\nphysics=" ENG_PHYSICS_VERSION;
  char *msg = malloc(n + strlen(tail) + 1);
  if (!msg) abort();
  memcpy(msg, canon, n);
  strcpy(msg + n, tail);
  wrk_hash128_hex(msg, strlen(msg), out);
  free(msg);
  free(canon);
}
