/* rubble show JOB: one job's parameters, state, result, fragments, events and files. */
#define _GNU_SOURCE
#include <dirent.h>
#include <getopt.h>
#include <libgen.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "sch.h"

static void help(FILE *f)
{
  fprintf(f, "usage: rubble show JOB [--db FILE] [--json]\n\n"
             "JOB is a job id or a unique prefix of one. Prints the job's parameters (canonical\n"
             "job JSON), state, attempts and last error, its result and fragments, its history\n"
             "and the files under runs/JOB/ beside the database. Times are ISO 8601 UTC.\n");
}

typedef struct show {
  cJSON *job, *result, *frags, *events;
} show;

static int job_row(void *ud, int ncol, const char *const *names, const char *const *vals,
                   const int *types)
{
  show *s = ud;
  s->job = sch_row_object(ncol, names, vals, types);
  cJSON *p = cJSON_GetObjectItemCaseSensitive(s->job, "params");
  if (cJSON_IsString(p)) {
    cJSON *parsed = cJSON_Parse(p->valuestring);
    if (parsed) cJSON_ReplaceItemInObjectCaseSensitive(s->job, "params", parsed);
  }
  return 0;
}

static int result_row(void *ud, int ncol, const char *const *names, const char *const *vals,
                      const int *types)
{
  show *s = ud;
  s->result = sch_row_object(ncol, names, vals, types);
  cJSON_DeleteItemFromObjectCaseSensitive(s->result, "raw");
  cJSON *p = cJSON_GetObjectItemCaseSensitive(s->result, "settings");
  if (cJSON_IsString(p)) {
    cJSON *parsed = cJSON_Parse(p->valuestring);
    if (parsed) cJSON_ReplaceItemInObjectCaseSensitive(s->result, "settings", parsed);
  }
  return 0;
}

static int frag_row(void *ud, int ncol, const char *const *names, const char *const *vals,
                    const int *types)
{
  return sch_row_json(((show *)ud)->frags, ncol, names, vals, types);
}

static int event_row(void *ud, int ncol, const char *const *names, const char *const *vals,
                     const int *types)
{
  return sch_row_json(((show *)ud)->events, ncol, names, vals, types);
}

/* obj.key, Unix seconds in the database, as ISO 8601 UTC to the millisecond. */
static void iso_utc(cJSON *obj, const char *key)
{
  cJSON *v = cJSON_GetObjectItemCaseSensitive(obj, key);
  if (!cJSON_IsNumber(v) || !isfinite(v->valuedouble)) return;
  double t = floor(v->valuedouble * 1e3 + 0.5) / 1e3;
  time_t s = (time_t)floor(t);
  struct tm tm;
  char b[64];
  if (!gmtime_r(&s, &tm) || !strftime(b, 32, "%Y-%m-%dT%H:%M:%S", &tm)) return;
  snprintf(b + strlen(b), sizeof b - strlen(b), ".%03dZ",
           (int)((t - (double)s) * 1e3 + 0.5) % 1000);
  cJSON_ReplaceItemInObjectCaseSensitive(obj, key, cJSON_CreateString(b));
}

static cJSON *list_files(const char *dbp, const char *id, char *dir, size_t dirlen)
{
  char *dup = strdup(dbp);
  snprintf(dir, dirlen, "%s/runs/%s", dirname(dup), id);
  free(dup);
  cJSON *arr = cJSON_CreateArray();
  DIR *dd = opendir(dir);
  if (!dd) return arr;
  for (struct dirent *e; (e = readdir(dd));)
    if (e->d_name[0] != '.') cJSON_AddItemToArray(arr, cJSON_CreateString(e->d_name));
  closedir(dd);
  return arr;
}

int sch_cli_show(int argc, char **argv)
{
  static const struct option opts[] = {{"db", required_argument, NULL, 'd'},
                                       {"json", no_argument, NULL, 'j'},
                                       {"help", no_argument, NULL, 'h'},
                                       {0, 0, 0, 0}};
  const char *dbp = sch_default_db();
  int c, json = 0;
  while ((c = getopt_long(argc, argv, "hd:", opts, NULL)) != -1) {
    switch (c) {
    case 'd': dbp = optarg; break;
    case 'j': json = 1; break;
    case 'h': help(stdout); return 0;
    default: help(stderr); return 2;
    }
  }
  if (optind + 1 != argc) {
    fprintf(stderr, "rubble show: give one JOB id\n");
    return 2;
  }
  db *d;
  if (sch_open_db(dbp, DB_READ, &d)) return 1;
  char err[1024];
  show s = {NULL, NULL, cJSON_CreateArray(), cJSON_CreateArray()};
  int rc =
      db_job_show(d, argv[optind], job_row, result_row, frag_row, event_row, &s, err, sizeof err);
  db_close(d);
  if (rc) {
    fprintf(stderr, "rubble show: %s\n", err);
    cJSON_Delete(s.frags);
    cJSON_Delete(s.events);
    return 1;
  }
  cJSON *o = s.job;
  iso_utc(o, "started_at");
  iso_utc(o, "finished_at");
  for (cJSON *e = s.events->child; e; e = e->next) iso_utc(e, "at");
  const cJSON *id = cJSON_GetObjectItemCaseSensitive(o, "id");
  char dir[4096];
  cJSON *files = list_files(dbp, cJSON_IsString(id) ? id->valuestring : "", dir, sizeof dir);
  if (s.result)
    cJSON_AddItemToObject(o, "result", s.result);
  else
    cJSON_AddNullToObject(o, "result");
  cJSON_AddItemToObject(o, "fragments", s.frags);
  cJSON_AddItemToObject(o, "events", s.events);
  cJSON_AddStringToObject(o, "files_dir", dir);
  cJSON_AddItemToObject(o, "files", files);
  if (json) {
    sch_json_print(o);
  } else {
    static const char *const keys[] = {"id",          "campaigns",  "state",    "attempts",
                                       "failures",    "last_error", "worker",   "started_at",
                                       "finished_at", "run_s",      "progress", NULL};
    for (const char *const *k = keys; *k; k++) {
      cJSON *v = cJSON_GetObjectItemCaseSensitive(o, *k);
      char *t = v && !cJSON_IsNull(v)
                    ? (cJSON_IsString(v) ? strdup(v->valuestring) : cJSON_PrintUnformatted(v))
                    : NULL;
      printf("%-12s %s\n", *k, t ? t : "-");
      free(t);
    }
    char *p = cJSON_Print(cJSON_GetObjectItemCaseSensitive(o, "params"));
    printf("params       %s\n", p ? p : "-");
    free(p);
    if (s.result) {
      printf("result:\n");
      for (cJSON *r = s.result->child; r; r = r->next) {
        char *t = cJSON_IsString(r) ? strdup(r->valuestring) : cJSON_PrintUnformatted(r);
        printf("  %-18s %s\n", r->string, t ? t : "-");
        free(t);
      }
    }
    printf("fragments    %d\n", cJSON_GetArraySize(s.frags));
    for (cJSON *e = s.events->child; e; e = e->next) {
      cJSON *k = cJSON_GetObjectItemCaseSensitive(e, "kind"),
            *m = cJSON_GetObjectItemCaseSensitive(e, "message");
      cJSON *at = cJSON_GetObjectItemCaseSensitive(e, "at");
      printf("event        %s %s: %s\n", cJSON_IsString(at) ? at->valuestring : "-",
             cJSON_IsString(k) ? k->valuestring : "?", cJSON_IsString(m) ? m->valuestring : "");
    }
    printf("files        %s/", dir);
    for (cJSON *f = files->child; f; f = f->next) printf(" %s", f->valuestring);
    printf("\n");
  }
  cJSON_Delete(o);
  return 0;
}
