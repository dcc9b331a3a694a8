/* rubble export: outcomes (every column) or fragments, as CSV or JSON. */
#define _GNU_SOURCE
#include <errno.h>
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sch.h"

static void help(FILE *f)
{
  fprintf(f, "usage: rubble export [--db FILE] [--campaign NAME] [--what outcomes|fragments]\n"
             "                     [--format csv|json] [--where ...] [-o FILE]\n\n"
             "Every column of the outcomes view (or every fragment row with its campaign and job)\n"
             "for pandas, R or a spreadsheet. Default: outcomes as CSV on stdout.\n");
}

int sch_cli_export(int argc, char **argv)
{
  static const struct option opts[] = {{"db", required_argument, NULL, 'd'},
                                       {"campaign", required_argument, NULL, 'c'},
                                       {"what", required_argument, NULL, 'W'},
                                       {"format", required_argument, NULL, 'f'},
                                       {"where", required_argument, NULL, 'w'},
                                       {"output", required_argument, NULL, 'o'},
                                       {"json", no_argument, NULL, 'j'},
                                       {"help", no_argument, NULL, 'h'},
                                       {0, 0, 0, 0}};
  const char *dbp = sch_default_db(), *camp = NULL, *what = "outcomes", *outp = NULL;
  sch_fmt fmt = SCH_FMT_CSV;
  sch_where w = {0};
  char err[1024];
  int c, rc = 1;
  while ((c = getopt_long(argc, argv, "hd:c:W:f:w:o:", opts, NULL)) != -1) {
    switch (c) {
    case 'd': dbp = optarg; break;
    case 'c': camp = optarg; break;
    case 'W': what = optarg; break;
    case 'o': outp = optarg; break;
    case 'j': fmt = SCH_FMT_JSON; break;
    case 'f':
      if (sch_parse_format(optarg, &fmt) || fmt == SCH_FMT_TABLE) {
        fprintf(stderr, "rubble export: --format %s: expected csv or json\n", optarg);
        goto out;
      }
      break;
    case 'w':
      if (sch_where_add(&w, optarg, err, sizeof err)) {
        fprintf(stderr, "rubble export: %s\n", err);
        goto out;
      }
      break;
    case 'h': help(stdout); return 0;
    default: help(stderr); return 2;
    }
  }
  if (strcmp(what, "outcomes") && strcmp(what, "fragments")) {
    fprintf(stderr, "rubble export: --what %s: expected outcomes or fragments\n", what);
    goto out;
  }
  db *d;
  if (sch_open_db(dbp, DB_READ, &d)) goto out;
  FILE *f = outp ? fopen(outp, "w") : stdout;
  if (!f) {
    fprintf(stderr, "rubble export: %s: %s\n", outp, strerror(errno));
    db_close(d);
    goto out;
  }
  sch_table *t = sch_table_new(fmt, f);
  int e = !strcmp(what, "outcomes")
              ? db_outcomes(d, camp, NULL, 0, w.f, w.n, NULL, 0, sch_table_row, t, err, sizeof err)
              : db_fragments(d, camp, w.f, w.n, sch_table_row, t, err, sizeof err);
  if (e) {
    fprintf(stderr, "rubble export: %s\n", err);
  } else {
    sch_table_end(t);
    rc = 0;
  }
  sch_table_free(t);
  if (outp && fclose(f)) {
    fprintf(stderr, "rubble export: %s: %s\n", outp, strerror(errno));
    rc = 1;
  }
  db_close(d);
out:
  sch_where_free(&w);
  return rc;
}
