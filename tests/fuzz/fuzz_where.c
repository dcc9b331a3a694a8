/* libFuzzer: the --where parser (sch_where_add, one filter per input line) and the query
 * it builds, run on an in-memory database with a few jobs. Values are only ever bound,
 * so whatever the text, the jobs table must still hold its rows afterwards. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "sch.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static db *g_db;

static int count(void *ud, int ncol, const char *const *names, const char *const *vals,
                 const int *types)
{
  (void)ncol;
  (void)names;
  (void)vals;
  (void)types;
  ++*(size_t *)ud;
  return 0;
}

static void setup(void)
{
  char err[512];
  if (db_open(&g_db, ":memory:", DB_CREATE, err, sizeof err)) abort();
  db_job_new jobs[3] = {
      {"0a", "{\"encounter\":{\"q\":1.2,\"v_inf\":1},\"body\":{\"packing\":\"hcp\"}}"},
      {"0b", "{\"encounter\":{\"q\":1.5,\"v_inf\":3},\"body\":{\"packing\":\"rcp\"}}"},
      {"0c", "{\"encounter\":{\"q\":2,\"v_inf\":5},\"body\":{\"packing\":\"hcp\"}}"}};
  db_campaign_def c = {"fuzz", "{}", "[\"q\",\"v_inf\"]", 2, 120, "fuzz"};
  size_t n_new, n_linked;
  if (db_campaign_upsert(g_db, &c, jobs, 3, &n_new, &n_linked, err, sizeof err)) abort();
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
  if (size > 8192) return 0;
  if (!g_db) setup();
  char *text = malloc(size + 1);
  if (!text) return 0;
  memcpy(text, data, size);
  text[size] = '\0';
  sch_where w = {0};
  char err[1024];
  int ok = 1;
  char *save = NULL;
  for (char *l = strtok_r(text, "\n", &save); l && ok; l = strtok_r(NULL, "\n", &save))
    ok = sch_where_add(&w, l, err, sizeof err) == 0;
  size_t rows = 0;
  if (ok) db_outcomes(g_db, NULL, NULL, 0, w.f, w.n, NULL, 0, count, &rows, err, sizeof err);
  sch_where_free(&w);
  rows = 0;
  if (db_outcomes(g_db, NULL, NULL, 0, NULL, 0, NULL, 0, count, &rows, err, sizeof err) ||
      rows != 3)
    abort(); /* the filter text changed the database */
  free(text);
  return 0;
}
