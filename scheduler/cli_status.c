/* rubble status: job counts per campaign and the failed jobs with their reasons. */
#define _GNU_SOURCE
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sch.h"

static void help(FILE *f) {
  fprintf(f,
      "usage: rubble status [--db FILE] [--campaign NAME] [--json]\n\n"
      "Pending, running, done and failed jobs per campaign, then each failed job with the\n"
      "reason of its last attempt.\n");
}

typedef struct st_ud {
  int json;
  cJSON *arr;
} st_ud;

static int one(void *ud, const db_campaign_info *c) {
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
    cJSON_AddItemToArray(s->arr, o);
  } else {
    printf("%-20s %6lld jobs: %lld pending, %lld running, %lld done, %lld failed   axes %s\n",
           c->name, c->n_jobs, c->n_pending, c->n_running, c->n_done, c->n_failed, c->axes);
  }
  return 0;
}

int sch_cli_status(int argc, char **argv) {
  static const struct option opts[] = {{"db", required_argument, NULL, 'd'},
                                       {"campaign", required_argument, NULL, 'c'},
                                       {"json", no_argument, NULL, 'j'},
                                       {"help", no_argument, NULL, 'h'}, {0, 0, 0, 0}};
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
  st_ud s = {json, cJSON_CreateArray()};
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
