/* `rubble init` checks every enumerated job with the worker's own validator
 * (wrk_job_check, worker/job.c): the schema's ranges and the rules across fields are
 * defined once, there, and a campaign the worker would refuse never reaches the
 * database. */
#define _GNU_SOURCE
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "job.h"
#include "sch.h"
#include "validate.h"

int sch_job_check(const cJSON *job, char *err, size_t errlen)
{
  wrk_job j;
  wrk_errlist e;
  wrk_errlist_init(&e);
  int rc = wrk_job_check(job, &j, &e);
  if (rc == 0 && j.out_dir && j.out_dir[0] == '/') {
    wrk_errlist_add(
        &e, "output.dir",
        "must be relative (files stay in the run tree beside the database), got \"%.60s\"",
        j.out_dir);
    rc = -1;
  }
  if (rc != 0) {
    char *m = wrk_errlist_message(&e);
    snprintf(err, errlen, "%s", m ? m : "invalid job");
    free(m);
  }
  wrk_job_free(&j);
  wrk_errlist_free(&e);
  return rc ? -1 : 0;
}
