/* libFuzzer: ingestion of a worker's result line (db_job_done: every scalar to a column
 * with json_extract, the fragments array to rows) into an in-memory database, then the
 * job read back through the outcomes view. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "db.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static int count(void *ud, int ncol, const char *const *names, const char *const *vals,
                 const int *types)
{
  (void)names;
  (void)types;
  for (int i = 0; i < ncol; i++)
    if (vals[i]) *(size_t *)ud += strlen(vals[i]);
  return 0;
}

static db *g_db;

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
  if (size > 1 << 20) return 0;
  char *line = malloc(size + 1);
  if (!line) return 0;
  memcpy(line, data, size);
  line[size] = '\0';
  char err[512];
  if (!g_db && db_open(&g_db, ":memory:", DB_CREATE, err, sizeof err)) abort();
  db_job_new job = {"00112233445566778899aabbccddeeff", "{\"encounter\":{\"q\":1.5}}"};
  db_campaign_def c = {"fuzz", "{}", "[\"q\"]", 2, 120, "fuzz"};
  size_t n_new, n_linked, chars = 0, n_removed;
  int recorded = 0;
  if (db_campaign_upsert(g_db, &c, &job, 1, &n_new, &n_linked, err, sizeof err) ||
      db_job_start(g_db, job.id, "w0", 1, "", err, sizeof err))
    abort();
  if (db_job_done(g_db, job.id, line, 1.0, &recorded, err, sizeof err) == DB_OK && recorded) {
    if (db_outcomes(g_db, NULL, NULL, 0, NULL, 0, NULL, 0, count, &chars, err, sizeof err) ||
        db_fragments(g_db, NULL, NULL, 0, count, &chars, err, sizeof err))
      abort(); /* a stored result must read back */
  }
  /* the next input finds the database as this one did */
  const char *ns;
  if (!recorded && db_job_fail(g_db, job.id, "not stored", 0, 1, &ns, err, sizeof err)) abort();
  const char *const ids[] = {job.id};
  if (db_jobs_remove(g_db, ids, 1, &n_removed, err, sizeof err) || n_removed != 1) abort();
  free(line);
  return 0;
}
