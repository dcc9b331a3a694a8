/* Pieces every subcommand shares: the database path, the worker path, output helpers. */
#define _GNU_SOURCE
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <unistd.h>

#include "sch.h"

int sch_snprintf(char *dst, size_t n, const char *fmt, ...)
{
  va_list ap;
  va_start(ap, fmt);
  int r = vsnprintf(dst, n, fmt, ap);
  va_end(ap);
  return r;
}

const char *sch_default_db(void)
{
  const char *e = getenv("RUBBLE_DB");
  return e && *e ? e : "rubble.db";
}

static int executable(const char *p) { return access(p, X_OK) == 0; }

int sch_find_worker(const char *given, char *out, size_t outlen, char *err, size_t errlen)
{
  const char *env = getenv("RUBBLE_WORKER");
  const char *pick = given && *given ? given : env && *env ? env : NULL;
  if (pick) {
    if (!executable(pick)) {
      snprintf(err, errlen, "%s %s: not an executable file",
               given && *given ? "--worker" : "RUBBLE_WORKER", pick);
      return -1;
    }
    snprintf(out, outlen, "%s", pick);
    return 0;
  }
  char self[PATH_MAX];
  ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
  if (n > 0) {
    self[n] = '\0';
    char *slash = strrchr(self, '/');
    if (slash) {
      *slash = '\0';
      char cand[PATH_MAX + 64];
      /* build tree: build/scheduler/rubble beside build/worker/rubble-worker */
      snprintf(cand, sizeof cand, "%s/../worker/rubble-worker", self);
      if (executable(cand)) {
        snprintf(out, outlen, "%s", cand);
        return 0;
      }
      /* installed: bin/rubble beside bin/rubble-worker */
      snprintf(cand, sizeof cand, "%s/rubble-worker", self);
      if (executable(cand)) {
        snprintf(out, outlen, "%s", cand);
        return 0;
      }
    }
  }
  const char *path = getenv("PATH");
  if (path) {
    char *dup = strdup(path), *save = NULL;
    for (char *d = strtok_r(dup, ":", &save); d; d = strtok_r(NULL, ":", &save)) {
      char cand[PATH_MAX + 32];
      snprintf(cand, sizeof cand, "%s/rubble-worker", d);
      if (executable(cand)) {
        snprintf(out, outlen, "%s", cand);
        free(dup);
        return 0;
      }
    }
    free(dup);
  }
  snprintf(err, errlen, "no rubble-worker found (give --worker PATH or set RUBBLE_WORKER)");
  return -1;
}

int sch_open_db(const char *path, int mode, db **d)
{
  char err[512];
  if (db_open(d, path, mode, err, sizeof err)) {
    fprintf(stderr, "rubble: %s\n", err);
    return -1;
  }
  return 0;
}

void sch_json_print(const cJSON *v)
{
  char *s = cJSON_Print(v);
  if (s) {
    fputs(s, stdout);
    fputc('\n', stdout);
  }
  free(s);
}

const char *sch_cell(const char *v, int type, char *buf, size_t buflen)
{
  if (type == DB_NULL || !v) return "-";
  if (type == DB_REAL) {
    double x = strtod(v, NULL);
    snprintf(buf, buflen, "%.6g", x);
    return buf;
  }
  return v;
}

int sch_lock_db(const char *dbp, const char *who)
{
  /* the lock is beside the file itself: a symlink or another spelling of the path to the
   * same database takes the same lock */
  char real[PATH_MAX], p[PATH_MAX + 8];
  if (!realpath(dbp, real)) {
    fprintf(stderr, "%s: %s: %s\n", who, dbp, strerror(errno));
    return -1;
  }
  snprintf(p, sizeof p, "%s.lock", real);
  int fd = open(p, O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) {
    fprintf(stderr, "%s: %s: %s\n", who, p, strerror(errno));
    return -1;
  }
  /* one writer of job states per database; the kernel drops the lock when it dies, even by -9 */
  if (flock(fd, LOCK_EX | LOCK_NB)) {
    fprintf(stderr, "%s: a `rubble run` is using %s\n", who, real);
    close(fd);
    return -1;
  }
  return fd;
}

typedef struct left_ud {
  long long n;
} left_ud;

static int add_left(void *ud, const db_campaign_info *c)
{
  ((left_ud *)ud)->n += c->n_pending + c->n_running;
  return 0;
}

int sch_jobs_left(const char *dbp, const char *campaign, long long *n)
{
  db *d;
  char err[512];
  left_ud u = {0};
  *n = 0;
  if (db_open(&d, dbp, DB_READ, err, sizeof err)) return -1;
  int rc = db_campaigns(d, campaign, add_left, &u, err, sizeof err);
  db_close(d);
  *n = u.n;
  return rc ? -1 : 0;
}
