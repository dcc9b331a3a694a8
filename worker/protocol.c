/* Protocol lines out, request lines in. */
#define _GNU_SOURCE
#include <errno.h>
#include <math.h>
#include <poll.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include "protocol.h"
#include "validate.h"

int wrk_proto_emit(const cJSON *obj)
{
  char *s = cJSON_PrintUnformatted(obj);
  if (!s) return -1;
  int rc = (fputs(s, stdout) < 0 || fputc('\n', stdout) < 0 || fflush(stdout) != 0) ? -1 : 0;
  free(s);
  return rc;
}

int wrk_proto_progress(const char *job, double t, long step, double fraction, double eta_s,
                       const char *eta_kind)
{
  cJSON *o = cJSON_CreateObject();
  cJSON_AddStringToObject(o, "type", "progress");
  cJSON_AddStringToObject(o, "job", job);
  cJSON_AddNumberToObject(o, "t", t);
  cJSON_AddNumberToObject(o, "step", (double)step);
  cJSON_AddNumberToObject(o, "fraction", fraction < 0 ? 0 : fraction > 1 ? 1 : fraction);
  cJSON_AddNumberToObject(o, "eta_s", isfinite(eta_s) && eta_s > 0 ? eta_s : 0);
  cJSON_AddStringToObject(o, "eta_kind", eta_kind);
  int rc = wrk_proto_emit(o);
  cJSON_Delete(o);
  return rc;
}

const char *wrk_err_name(wrk_err e)
{
  switch (e) {
  case WRK_ERR_BAD_INPUT: return "bad_input";
  case WRK_ERR_NUMERICAL: return "numerical";
  case WRK_ERR_PHYSICAL: return "physical";
  case WRK_ERR_IO: return "io";
  case WRK_ERR_TIMEOUT: return "timeout";
  case WRK_ERR_INTERNAL: return "internal";
  case WRK_ERR_STOPPED: return "stopped";
  }
  return "unknown";
}

int wrk_proto_error(const char *job, wrk_err kind, const char *message, const cJSON *errors)
{
  cJSON *o = cJSON_CreateObject();
  cJSON_AddStringToObject(o, "type", "error");
  if (job)
    cJSON_AddStringToObject(o, "job", job);
  else
    cJSON_AddNullToObject(o, "job");
  cJSON_AddStringToObject(o, "kind", wrk_err_name(kind));
  cJSON_AddStringToObject(o, "message", message);
  if (errors) cJSON_AddItemToObject(o, "errors", cJSON_Duplicate(errors, 1));
  int rc = wrk_proto_emit(o);
  cJSON_Delete(o);
  return rc;
}

void wrk_input_init(wrk_input *in, int fd)
{
  memset(in, 0, sizeof *in);
  in->fd = fd;
}

void wrk_input_free(wrk_input *in)
{
  free(in->buf);
  memset(in, 0, sizeof *in);
}

/* A line longer than the cap is never held: its bytes are dropped as they come, up to
 * its newline (in->skip_from: where its continuation lands in the buffer). */
static void drop_overlong(wrk_input *in)
{
  size_t start = in->skipping ? in->skip_from : 0;
  while (start < in->len) {
    char *nl = memchr(in->buf + start, '\n', in->len - start);
    size_t end = nl ? (size_t)(nl - in->buf) : in->len;
    int skip = (in->skipping && start == in->skip_from) || end - start > WRK_MAX_JSON_BYTES;
    if (!skip) {
      if (!nl) return;
      start = end + 1;
      continue;
    }
    if (!nl) {
      in->len = in->skip_from = start;
      in->skipping = 1;
      return;
    }
    memmove(in->buf + start, nl + 1, in->len - end - 1);
    in->len -= end + 1 - start;
    in->skipping = 0;
    in->overlong++;
  }
}

/* One read() into the buffer: 1 data, 0 EOF, -1 error, -2 EINTR. */
static int fill(wrk_input *in)
{
  if (in->cap - in->len < 65536) {
    size_t cap = in->cap ? 2 * in->cap : 131072;
    char *b = realloc(in->buf, cap);
    if (!b) return -1;
    in->buf = b;
    in->cap = cap;
  }
  ssize_t r = read(in->fd, in->buf + in->len, in->cap - in->len - 1);
  if (r < 0) return errno == EINTR ? -2 : -1;
  if (r == 0) {
    in->eof = 1;
    if (in->skipping) {
      in->skipping = 0;
      in->overlong++;
    }
    return 0;
  }
  in->len += (size_t)r;
  drop_overlong(in);
  return 1;
}

int wrk_input_next(wrk_input *in, char **line)
{
  if (in->consumed) { /* drop the line handed out last time */
    memmove(in->buf, in->buf + in->consumed, in->len - in->consumed);
    in->len -= in->consumed;
    in->consumed = 0;
  }
  for (;;) {
    if (in->overlong) {
      in->overlong--;
      return -3;
    }
    size_t held = in->skipping ? in->skip_from : in->len; /* complete bytes */
    char *nl = in->buf ? memchr(in->buf, '\n', held) : NULL;
    if (nl) {
      *nl = '\0';
      in->consumed = (size_t)(nl - in->buf) + 1;
      in->line_len = (size_t)(nl - in->buf);
      *line = in->buf;
      return 1;
    }
    if (in->eof) {
      if (in->len == 0) return 0; /* (skipping ends at EOF, in fill) */
      in->buf[in->len] = '\0';
      in->consumed = in->line_len = in->len;
      *line = in->buf;
      return 1;
    }
    int r = fill(in);
    if (r < 0) return r;
  }
}

/* A "shutdown" request among the lines not yet handed out: the sender asked for the end
 * after the current job, so its EOF that follows does not stop that job. */
static int shutdown_queued(const wrk_input *in)
{
  const char *p = in->buf + in->consumed, *end = in->buf + in->len;
  while (p < end) {
    const char *nl = memchr(p, '\n', (size_t)(end - p));
    if (!nl) break; /* an unterminated last line is no request yet */
    cJSON *j = cJSON_ParseWithLength(p, (size_t)(nl - p));
    const cJSON *t = j ? cJSON_GetObjectItemCaseSensitive(j, "type") : NULL;
    int hit = cJSON_IsString(t) && strcmp(t->valuestring, "shutdown") == 0;
    cJSON_Delete(j);
    if (hit) return 1;
    p = nl + 1;
  }
  return 0;
}

int wrk_input_poll(wrk_input *in)
{
  if (in->drain) return 0;
  while (!in->eof) {
    struct pollfd pfd = {.fd = in->fd, .events = POLLIN};
    if (poll(&pfd, 1, 0) <= 0 || !(pfd.revents & (POLLIN | POLLHUP | POLLERR))) break;
    int r = fill(in);
    if (r < 0 && r != -2) {
      in->eof = 1;
      break;
    }
    if (r == 0) break;
  }
  if (in->eof && shutdown_queued(in)) in->drain = 1;
  return in->eof && !in->drain;
}
