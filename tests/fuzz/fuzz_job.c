/* libFuzzer: the worker's job parser and validator (wrk_job_parse: JSON, schema, field
 * rules, defaults) on arbitrary bytes. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "job.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
  if (size > 65536) return 0;
  char *text = malloc(size + 1);
  if (!text) return 0;
  memcpy(text, data, size);
  text[size] = '\0';
  wrk_job job;
  wrk_errlist errs;
  wrk_errlist_init(&errs);
  if (wrk_job_parse(text, size, &job, &errs) != 0) free(wrk_errlist_message(&errs));
  wrk_errlist_free(&errs);
  wrk_job_free(&job);
  free(text);
  return 0;
}
