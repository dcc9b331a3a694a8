/* libFuzzer: the worker's protocol line reader (wrk_input_next / wrk_input_poll on a
 * descriptor, the shutdown-before-EOF check), then each line as a request: JSON, type,
 * and a job line through wrk_job_from_json. */
#define _GNU_SOURCE
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <unistd.h>

#include "job.h"
#include "protocol.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static void request(const char *line)
{
  cJSON *j = cJSON_Parse(line);
  const cJSON *t = j ? cJSON_GetObjectItemCaseSensitive(j, "type") : NULL;
  if (cJSON_IsString(t) && strcmp(t->valuestring, "job") == 0) {
    wrk_job job;
    wrk_errlist errs;
    wrk_errlist_init(&errs);
    wrk_job_from_json(j, &job, &errs);
    wrk_errlist_free(&errs);
    wrk_job_free(&job);
  }
  cJSON_Delete(j);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
  if (size > 1 << 20) return 0;
  int fd = memfd_create("fuzz_protocol", MFD_CLOEXEC);
  if (fd < 0) return 0;
  if (size && write(fd, data, size) != (ssize_t)size) {
    close(fd);
    return 0;
  }
  lseek(fd, 0, SEEK_SET);
  wrk_input in;
  wrk_input_init(&in, fd);
  char *line;
  for (int k = 0; k < 100000; k++) {
    if (k % 3 == 0) wrk_input_poll(&in); /* as a running job does between lines */
    int r = wrk_input_next(&in, &line);
    if (r <= 0 && r != -2) break;
    if (r == 1) request(line);
  }
  wrk_input_free(&in);
  close(fd);
  return 0;
}
