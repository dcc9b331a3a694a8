/* rubble retry / rubble remove: failed jobs back to pending, jobs or campaigns out of the
 * database. They hold the database lock, so they never race a `rubble run`. */
#define _GNU_SOURCE
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "sch.h"

static void retry_help(FILE *f)
{
  fprintf(f, "usage: rubble retry [--db FILE] [--campaign NAME] --failed\n"
             "       rubble retry [--db FILE] JOB...\n\n"
             "Puts failed jobs back to pending with their failure count reset, so that the next\n"
             "`rubble run` tries them again (from their checkpoints). --failed: every failed job\n"
             "(of NAME); JOB: ids or unique id prefixes, each of which must be failed. An event\n"
             "'retry' is recorded per job.\n");
}

static void remove_help(FILE *f)
{
  fprintf(f, "usage: rubble remove [--db FILE] JOB...\n"
             "       rubble remove [--db FILE] --campaign NAME\n\n"
             "Removes jobs (ids or unique prefixes, not running) with their results from the\n"
             "database, from every campaign holding them; or a campaign with the jobs no other\n"
             "campaign holds (shared jobs stay). An event 'removed' (or 'unlinked') is recorded\n"
             "per job. Files under runs/<job-id>/ are left for you to delete.\n");
}

typedef struct edit_args {
  const char *dbp, *campaign;
  int failed, json;
} edit_args;

static int parse(int argc, char **argv, int retry, edit_args *a)
{
  static const struct option opts[] = {
      {"db", required_argument, NULL, 'd'}, {"campaign", required_argument, NULL, 'c'},
      {"failed", no_argument, NULL, 'F'},   {"json", no_argument, NULL, 'j'},
      {"help", no_argument, NULL, 'h'},     {0, 0, 0, 0}};
  void (*help)(FILE *) = retry ? retry_help : remove_help;
  int c;
  a->dbp = sch_default_db();
  while ((c = getopt_long(argc, argv, "hd:c:", opts, NULL)) != -1) {
    switch (c) {
    case 'd': a->dbp = optarg; break;
    case 'c': a->campaign = optarg; break;
    case 'F':
      if (!retry) {
        fprintf(stderr, "rubble remove: --failed: remove takes JOB ids or --campaign\n");
        return 2;
      }
      a->failed = 1;
      break;
    case 'j': a->json = 1; break;
    case 'h': help(stdout); return 0;
    default: help(stderr); return 2;
    }
  }
  int jobs = optind < argc;
  const char *who = retry ? "rubble retry" : "rubble remove";
  if (retry ? jobs == a->failed || (jobs && a->campaign) : jobs == !!a->campaign) {
    fprintf(stderr, "%s: give %s\n", who,
            retry ? "--failed (with or without --campaign) or JOB ids"
                  : "JOB ids or --campaign NAME");
    help(stderr);
    return 2;
  }
  return -1;
}

static void report(const edit_args *a, const char *verb, size_t n, size_t kept)
{
  if (a->json)
    printf("{\"%s\":%zu,\"kept\":%zu}\n", verb, n, kept);
  else if (kept)
    printf("%zu job(s) %s, %zu kept (held by other campaigns)\n", n, verb, kept);
  else
    printf("%zu job(s) %s\n", n, verb);
}

static int edit(int argc, char **argv, int retry)
{
  edit_args a = {0};
  int rc = parse(argc, argv, retry, &a);
  if (rc >= 0) return rc;
  const char *who = retry ? "rubble retry" : "rubble remove";
  db *d;
  if (sch_open_db(a.dbp, DB_WRITE, &d)) return 1;
  int lock = sch_lock_db(a.dbp, who);
  if (lock < 0) {
    db_close(d);
    return 1;
  }
  char err[1024];
  size_t n = 0, kept = 0;
  const char *const *ids = optind < argc ? (const char *const *)argv + optind : NULL;
  size_t nid = (size_t)(argc - optind);
  if (retry)
    rc = db_jobs_retry(d, a.campaign, ids, nid, &n, err, sizeof err);
  else if (a.campaign)
    rc = db_campaign_remove(d, a.campaign, &n, &kept, err, sizeof err);
  else
    rc = db_jobs_remove(d, ids, nid, &n, err, sizeof err);
  db_close(d);
  close(lock);
  if (rc) {
    fprintf(stderr, "%s: %s (nothing changed)\n", who, err);
    return 1;
  }
  report(&a, retry ? "reset" : "removed", n, kept);
  return 0;
}

int sch_cli_retry(int argc, char **argv) { return edit(argc, argv, 1); }

int sch_cli_remove(int argc, char **argv) { return edit(argc, argv, 0); }
