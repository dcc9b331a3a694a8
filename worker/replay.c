/* A job already finished in its run directory by this build is answered from the
 * directory: a scheduler killed between a result line and its commit sends the job again,
 * and hours of computation must not be redone for it (the line is the same bits anyway). */
#define _GNU_SOURCE
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "h5util.h"
#include "protocol.h"
#include "replay.h"

/* dir/job.json holds exactly this job's canonical text (written when it started) */
static int same_job(const wrk_job *job, const char *dir)
{
  char path[4200];
  snprintf(path, sizeof path, "%s/job.json", dir);
  char *t = wrk_read_text(path);
  if (!t) return 0;
  size_t n = strlen(t);
  if (n && t[n - 1] == '\n') t[--n] = '\0';
  int same = strcmp(t, job->canonical) == 0;
  free(t);
  return same;
}

int wrk_replay_result(const wrk_job *job, const char *dir)
{
  if (!same_job(job, dir)) return 0;
  char path[4200];
  snprintf(path, sizeof path, "%s/result.json", dir);
  char *t = wrk_read_text(path);
  cJSON *res = t ? cJSON_Parse(t) : NULL;
  free(t);
  const cJSON *ty = cJSON_GetObjectItemCaseSensitive(res, "type");
  const cJSON *id = cJSON_GetObjectItemCaseSensitive(res, "job");
  const cJSON *b = cJSON_GetObjectItemCaseSensitive(res, "build_id");
  int ok = cJSON_IsString(ty) && !strcmp(ty->valuestring, "result") && cJSON_IsString(id) &&
           !strcmp(id->valuestring, job->id) && cJSON_IsString(b) &&
           !strcmp(b->valuestring, RUBBLE_BUILD_ID);
  if (ok) {
    fprintf(stderr,
            "rubble-worker: job %s: finished before in %s by this build; its result line again\n",
            job->id, dir);
    wrk_proto_emit(res);
  }
  cJSON_Delete(res);
  return ok;
}
