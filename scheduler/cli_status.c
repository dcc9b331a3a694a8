/* rubble status: job counts per campaign and the failed jobs with their reasons. */
#define _GNU_SOURCE
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sch.h"

static void help(FILE *f)
{
  fprintf(f, "usage: rubble status [--db FILE] [--campaign NAME] [--json]\n\n"
             "Pending, running, done and failed jobs per campaign; per backend (local, slurm) the\n"
             "jobs running (Slurm: queued or running) and done with their mean and longest run\n"
             "time; then each failed job with the reason of its last attempt.\n");
}

typedef struct st_ud {
  int json;
  cJSON *arr;
  cJSON *backends; /* the current campaign's, JSON */
  char line[512];  /* the current backend's text line */
  char backend[16];
  db *d;
} st_ud;

static void backend_flush(st_ud *s)
{
  if (*s->line) printf("  %-8s%s\n", s->backend, s->line);
  s->line[0] = '\0';
}

/* One db_backends row: campaign, backend, state, jobs, mean_run_s, max_run_s. */
static int backend_row(void *ud, int ncol, const char *const *names, const char *const *vals,
                       const int *types)
{
  st_ud *s = ud;
  (void)names;
  (void)types;
  if (ncol < 6) return 1;
  const char *be = vals[1], *state = vals[2];
  long long n = atoll(vals[3]);
  if (s->json) {
    cJSON *b = cJSON_GetObjectItemCaseSensitive(s->backends, be);
    if (!b) b = cJSON_AddObjectToObject(s->backends, be);
    cJSON_AddNumberToObject(b, state, (double)n);
    if (vals[4] && !strcmp(state, "done")) {
      cJSON_AddNumberToObject(b, "mean_run_s", atof(vals[4]));
      cJSON_AddNumberToObject(b, "max_run_s", atof(vals[5]));
    }
    return 0;
  }
  if (strcmp(s->backend, be)) {
    backend_flush(s);
    snprintf(s->backend, sizeof s->backend, "%s", be);
  }
  size_t l = strlen(s->line);
  if (vals[4] && !strcmp(state, "done"))
    snprintf(s->line + l, sizeof s->line - l, "%s%lld done (run time mean %.1f s, max %.1f s)",
             l ? ", " : "", n, atof(vals[4]), atof(vals[5]));
  else
    snprintf(s->line + l, sizeof s->line - l, "%s%lld %s", l ? ", " : "", n, state);
  return 0;
}

static int one(void *ud, const db_campaign_info *c)
{
  st_ud *s = ud;
  if (s->json) {
    cJSON *o = cJSON_CreateObject();
    cJSON_AddStringToObject(o, "campaign", c->name);
    cJSON_AddNumberToObject(o, "jobs", (double)c->n_jobs);
    cJSON_AddNumberToObject(o, "pending", (double)c->n_pending);
    cJSON_AddNumberToObject(o, "running", (double)c->n_running);
    cJSON_AddNumberToObject(o, "done", (double)c->n_done);
    cJSON_AddNumberToObject(o, "failed", (double)c->n_failed);
    cJSON_AddItemToObject(o, "axes", cJSON_Parse(c->axes));
    s->backends = cJSON_AddObjectToObject(o, "backends");
    cJSON_AddItemToArray(s->arr, o);
  } else {
    printf("%-20s %6lld jobs: %lld pending, %lld running, %lld done, %lld failed   axes %s\n",
           c->name, c->n_jobs, c->n_pending, c->n_running, c->n_done, c->n_failed, c->axes);
    s->backend[0] = s->line[0] = '\0';
  }
  char err[512];
  if (db_backends(s->d, c->name, backend_row, s, err, sizeof err)) {
    fprintf(stderr, "rubble status: %s\n", err);
    return 1;
  }
  if (!s->json) backend_flush(s);
  return 0;
}

int sch_cli_status(int argc, char **argv)
{
  static const struct option opts[] = {{"db", required_argument, NULL, 'd'},
                                       {"campaign", required_argument, NULL, 'c'},
                                       {"json", no_argument, NULL, 'j'},
                                       {"help", no_argument, NULL, 'h'},
                                       {0, 0, 0, 0}};
  const char *dbp = sch_default_db(), *camp = NULL;
  int c, json = 0;
  while ((c = getopt_long(argc, argv, "hd:c:", opts, NULL)) != -1) {
    switch (c) {
    case 'd': dbp = optarg; break;
    case 'c': camp = optarg; break;
    case 'j': json = 1; break;
    case 'h': help(stdout); return 0;
    default: help(stderr); return 2;
    }
  }
  db *d;
  if (sch_open_db(dbp, DB_READ, &d)) return 1;
  char err[1024];
  st_ud s = {.json = json, .arr = cJSON_CreateArray(), .d = d};
  int rc = db_campaigns(d, camp, one, &s, err, sizeof err);
  if (rc) {
    /* reported below */
  } else if (json) {
    cJSON *o = cJSON_CreateObject(), *fa = cJSON_CreateArray();
    cJSON_AddItemToObject(o, "campaigns", s.arr);
    s.arr = NULL;
    cJSON_AddItemToObject(o, "failed", fa);
    rc = db_failed(d, camp, sch_row_json, fa, err, sizeof err);
    if (!rc) sch_json_print(o);
    cJSON_Delete(o);
  } else {
    sch_table *t = sch_table_new(SCH_FMT_TABLE, stdout);
    rc = db_failed(d, camp, sch_table_row, t, err, sizeof err);
    if (!rc && sch_table_rows(t)) {
      printf("\nfailed jobs:\n");
      sch_table_end(t);
    }
    sch_table_free(t);
  }
  if (rc) fprintf(stderr, "rubble status: %s\n", err);
  cJSON_Delete(s.arr);
  db_close(d);
  return rc ? 1 : 0;
}
