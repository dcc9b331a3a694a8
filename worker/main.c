/* rubble-worker: serves jobs from stdin (one JSON object per line) or runs one job
 * file by hand; see worker/README.md for the protocol, files and exit codes. */
#define _GNU_SOURCE
#include <errno.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include "h5util.h"
#include "job.h"
#include "protocol.h"
#include "scene.h"
#include "validate.h"

static volatile sig_atomic_t term_flag;

static void on_term(int sig)
{
  (void)sig;
  term_flag = 1;
}

static void install_signals(void)
{
  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_term; /* no SA_RESTART: a blocked read returns EINTR */
  sigemptyset(&sa.sa_mask);
  sigaction(SIGTERM, &sa, NULL);
  sigaction(SIGINT, &sa, NULL);
  signal(SIGPIPE, SIG_IGN); /* a closed stdout shows up as a write error */
}

static void usage(FILE *f)
{
  fprintf(f, "usage: rubble-worker [--packings DIR]            serve jobs on stdin\n"
             "       rubble-worker run JOB.json [--packings DIR] run one job file\n"
             "Protocol, files and exit codes: worker/README.md. The pile cache directory\n"
             "defaults to $RUBBLE_PACKINGS or ./packings.\n");
}

/* Validation failure: one error line naming every wrong field. */
static void report_bad(const wrk_job *job, const wrk_errlist *errs)
{
  char *msg = wrk_errlist_message(errs);
  wrk_proto_error(job->id[0] ? job->id : NULL, WRK_ERR_BAD_INPUT, msg ? msg : "invalid job",
                  errs->items);
  fprintf(stderr, "rubble-worker: bad job%s%s: %s\n", job->id[0] ? " " : "", job->id,
          msg ? msg : "");
  free(msg);
}

static int run_exit_code(wrk_job_rc rc)
{
  switch (rc) {
  case WRK_JOB_OK: return WRK_EXIT_OK;
  case WRK_JOB_FAILED: return WRK_EXIT_BADINPUT;
  case WRK_JOB_STOPPED:
  case WRK_JOB_TIMEOUT: return WRK_EXIT_TEMPFAIL;
  case WRK_JOB_IO: return WRK_EXIT_IO;
  case WRK_JOB_INTERNAL: return WRK_EXIT_INTERNAL;
  }
  return WRK_EXIT_INTERNAL;
}

/* Reads a job file: a regular file of at most WRK_MAX_JSON_BYTES (a device or a FIFO
 * could be endless). NULL with a message in err. */
static char *read_job_file(const char *path, size_t *len, char *err, size_t errlen)
{
  int fd = open(path, O_RDONLY | O_NOCTTY | O_NONBLOCK);
  struct stat st;
  if (fd < 0 || fstat(fd, &st) != 0) {
    snprintf(err, errlen, "%s: %s", path, strerror(errno));
    if (fd >= 0) close(fd);
    return NULL;
  }
  char *text = NULL;
  if (!S_ISREG(st.st_mode))
    snprintf(err, errlen, "%s: not a regular file (a job file is a JSON file)", path);
  else if (st.st_size > WRK_MAX_JSON_BYTES)
    snprintf(err, errlen, "%s: %lld bytes, more than the %d bytes a job file may have", path,
             (long long)st.st_size, WRK_MAX_JSON_BYTES);
  else if (!(text = malloc((size_t)st.st_size + 1)))
    snprintf(err, errlen, "%s: out of memory", path);
  size_t n = 0;
  while (text && n < (size_t)st.st_size) {
    ssize_t r = read(fd, text + n, (size_t)st.st_size - n);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) break;
    n += (size_t)r;
  }
  if (text && n < (size_t)st.st_size) {
    snprintf(err, errlen, "%s: %s", path, errno ? strerror(errno) : "shorter than its size");
    free(text);
    text = NULL;
  }
  close(fd);
  if (text) text[n] = '\0';
  *len = n;
  return text;
}

static int run_file(const char *path, wrk_ctx *ctx)
{
  char msg[4300];
  size_t len = 0;
  char *text = read_job_file(path, &len, msg, sizeof msg);
  if (!text) {
    wrk_proto_error(NULL, WRK_ERR_BAD_INPUT, msg, NULL);
    fprintf(stderr, "rubble-worker: %s\n", msg);
    return WRK_EXIT_NOINPUT;
  }
  wrk_job job;
  wrk_errlist errs;
  wrk_errlist_init(&errs);
  int rc;
  if (wrk_job_parse(text, len, &job, &errs) != 0) {
    report_bad(&job, &errs);
    rc = WRK_EXIT_BADINPUT;
  } else {
    rc = run_exit_code(wrk_scene_run(&job, ctx));
  }
  wrk_errlist_free(&errs);
  wrk_job_free(&job);
  free(text);
  return rc;
}

/* One request line of len bytes; returns -1 to keep serving, else the exit code. */
static int serve_line(const char *line, size_t len, wrk_ctx *ctx)
{
  wrk_errlist perr;
  wrk_errlist_init(&perr);
  cJSON *j = wrk_json_parse_strict(line, len, &perr);
  const cJSON *type = j ? cJSON_GetObjectItemCaseSensitive(j, "type") : NULL;
  int rc = -1;
  if (!j || !cJSON_IsObject(j)) {
    char *m = wrk_errlist_message(&perr);
    char msg[700];
    snprintf(msg, sizeof msg, "not a JSON object: %.600s", m && *m ? m : "another JSON value");
    free(m);
    wrk_proto_error(NULL, WRK_ERR_BAD_INPUT, msg, NULL);
  } else if (cJSON_IsString(type) && strcmp(type->valuestring, "shutdown") == 0) {
    rc = WRK_EXIT_OK;
  } else if (cJSON_IsString(type) && strcmp(type->valuestring, "job") == 0) {
    wrk_job job;
    wrk_errlist errs;
    wrk_errlist_init(&errs);
    if (wrk_job_from_json(j, &job, &errs) != 0) {
      report_bad(&job, &errs);
    } else {
      wrk_job_rc jr = wrk_scene_run(&job, ctx);
      if (jr == WRK_JOB_STOPPED) rc = WRK_EXIT_TEMPFAIL;
    }
    wrk_errlist_free(&errs);
    wrk_job_free(&job);
  } else {
    char got[96] = "nothing";
    if (type) wrk_json_describe(type, got, sizeof got);
    char msg[200];
    snprintf(msg, sizeof msg, "type: must be one of \"job\", \"shutdown\", got %s", got);
    wrk_proto_error(NULL, WRK_ERR_BAD_INPUT, msg, NULL);
  }
  cJSON_Delete(j);
  wrk_errlist_free(&perr);
  return rc;
}

static int serve(wrk_ctx *ctx)
{
  wrk_input in;
  wrk_input_init(&in, STDIN_FILENO);
  ctx->in = &in;
  int rc = WRK_EXIT_OK;
  for (;;) {
    if (term_flag) break; /* idle: nothing to checkpoint */
    char *line;
    int r = wrk_input_next(&in, &line);
    if (r == -2) continue;
    if (r == -3) {
      char msg[160];
      snprintf(msg, sizeof msg, "a request line longer than %d bytes: dropped", WRK_MAX_JSON_BYTES);
      wrk_proto_error(NULL, WRK_ERR_BAD_INPUT, msg, NULL);
      continue;
    }
    if (r == 0) break;
    if (r < 0) {
      fprintf(stderr, "rubble-worker: stdin: %s\n", strerror(errno));
      rc = WRK_EXIT_IO;
      break;
    }
    if (in.line_len == strspn(line, " \t\r")) continue;
    int lr = serve_line(line, in.line_len, ctx);
    if (lr >= 0) {
      rc = lr;
      break;
    }
    if (ferror(stdout)) {
      fprintf(stderr, "rubble-worker: stdout closed\n");
      rc = WRK_EXIT_IO;
      break;
    }
  }
  wrk_input_free(&in);
  return rc;
}

int main(int argc, char **argv)
{
  wrk_ctx ctx = {
      .in = NULL, .packings = getenv("RUBBLE_PACKINGS"), .term = &term_flag, .heartbeat = 1.0};
  if (!ctx.packings || !ctx.packings[0]) ctx.packings = "packings";
  const char *job_file = NULL;
  int run_mode = 0;
  for (int i = 1; i < argc; i++) {
    if (strcmp(argv[i], "--packings") == 0 && i + 1 < argc)
      ctx.packings = argv[++i];
    else if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
      usage(stdout);
      return 0;
    } else if (strcmp(argv[i], "--version") == 0) {
      printf("rubble-worker %s (%s, physics %s)\n", RUBBLE_VERSION, RUBBLE_BUILD_ID,
             ENG_PHYSICS_VERSION);
      return 0;
    } else if (strcmp(argv[i], "run") == 0 && !run_mode && i + 1 < argc) {
      run_mode = 1;
      job_file = argv[++i];
    } else {
      usage(stderr);
      return WRK_EXIT_BADINPUT;
    }
  }
  install_signals();
  if (!wrk_job_schema()) {
    fprintf(stderr, "rubble-worker: embedded job schema does not parse\n");
    return WRK_EXIT_INTERNAL;
  }
  return run_mode ? run_file(job_file, &ctx) : serve(&ctx);
}
