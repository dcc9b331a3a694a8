/* rubble slurm-task MANIFEST [TASK]: one Slurm array task (scheduler/slurm.c submits it).
 * It runs in the campaign's run directory, reads its slice of the frozen manifest (jobs
 * TASK*M .. TASK*M+M-1) and runs `rubble-worker run jobs/<id>.json` for each, one after
 * another, then publishes results/<id>.json atomically (temporary file, fsync, rename).
 * It never opens the database: only the submitting host's scheduler does.
 *
 * results/<id>.json is two lines: the worker's last protocol line (result or error) or
 * an "interrupted" line, then a note {"task","run_s","exit"} for the scheduler.
 * A worker silent for longer than its job's heartbeat_s is killed (a failed attempt).
 * SIGTERM (scancel, the time limit, preemption) is passed to the worker, which
 * checkpoints; the job and those of the slice not yet started are published as
 * interrupted, so the scheduler requeues them without counting a failure. */
#define _GNU_SOURCE
#include <errno.h>
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "sch.h"

#define TAIL 1024

static volatile sig_atomic_t g_term;
static volatile pid_t g_child;

static void on_term(int sig)
{
  g_term = 1;
  if (g_child > 0) kill(g_child, sig == SIGINT ? SIGINT : SIGTERM);
}

static double mono(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int sch_write_atomic(const char *path, const char *text, char *err, size_t errlen)
{
  char tmp[4200];
  sch_snprintf(tmp, sizeof tmp, "%s.tmp.%ld", path, (long)getpid());
  int fd = open(tmp, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    sch_snprintf(err, errlen, "%s: %s", tmp, strerror(errno));
    return -1;
  }
  size_t n = strlen(text), off = 0;
  while (off < n) {
    ssize_t w = write(fd, text + off, n - off);
    if (w < 0 && errno == EINTR) continue;
    if (w < 0) break;
    off += (size_t)w;
  }
  int bad = off < n || fsync(fd) != 0;
  if (close(fd) != 0) bad = 1;
  if (bad || rename(tmp, path) != 0) {
    sch_snprintf(err, errlen, "%s: %s", path, strerror(errno));
    unlink(tmp);
    return -1;
  }
  /* the rename itself is durable only once the directory is synced */
  char dir[4200];
  snprintf(dir, sizeof dir, "%s", path);
  char *slash = strrchr(dir, '/');
  if (slash) *slash = '\0';
  int dfd = open(slash ? dir : ".", O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    fsync(dfd);
    close(dfd);
  }
  return 0;
}

typedef struct outcome {
  char *line;      /* last result or error line, or NULL */
  double silent_s; /* > 0: killed after this long without a line (heartbeat) */
  char tail[TAIL]; /* the end of the worker's stderr */
  size_t tn;
} outcome;

static void keep_tail(outcome *o, const char *buf, size_t n)
{
  for (size_t i = 0; i < n; i++) {
    if (o->tn == TAIL - 1) {
      memmove(o->tail, o->tail + 1, TAIL - 2);
      o->tn--;
    }
    o->tail[o->tn++] = buf[i];
  }
  o->tail[o->tn] = '\0';
}

static void take_line(outcome *o, const char *line)
{
  if (strstr(line, "\"type\":\"result\"") || strstr(line, "\"type\":\"error\"")) {
    free(o->line);
    o->line = strdup(line);
  }
}

/* Reads the worker's stdout (protocol lines) and stderr (copied to ours, its tail kept)
 * until both close. Any stdout line is a heartbeat: a worker silent for longer than hb_s
 * (> 0) is killed, as the local pool does. */
static void pump(int out, int errfd, pid_t pid, double hb_s, outcome *o)
{
  char buf[8192], *acc = NULL;
  size_t an = 0, acap = 0;
  double seen = mono();
  struct pollfd p[2] = {{.fd = out, .events = POLLIN}, {.fd = errfd, .events = POLLIN}};
  while (p[0].fd >= 0 || p[1].fd >= 0) {
    int r = poll(p, 2, hb_s > 0 && !o->silent_s ? 250 : -1);
    if (r < 0) {
      if (errno == EINTR) continue;
      break;
    }
    if (hb_s > 0 && !o->silent_s && mono() - seen > hb_s) {
      o->silent_s = mono() - seen;
      kill(pid, SIGKILL);
    }
    for (int k = 0; k < 2; k++) {
      if (p[k].fd < 0 || !(p[k].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      ssize_t n = read(p[k].fd, buf, sizeof buf);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        close(p[k].fd);
        p[k].fd = -1;
        continue;
      }
      if (k == 1) {
        if (write(STDERR_FILENO, buf, (size_t)n) < 0) { /* the log is best effort */
        }
        keep_tail(o, buf, (size_t)n);
        continue;
      }
      for (ssize_t i = 0; i < n; i++) {
        if (an + 2 > acap) {
          acap = acap * 2 + 4096;
          acc = realloc(acc, acap);
          if (!acc) abort();
        }
        if (buf[i] != '\n') {
          acc[an++] = buf[i];
          continue;
        }
        acc[an] = '\0';
        take_line(o, acc);
        seen = mono();
        an = 0;
      }
    }
  }
  free(acc);
}

/* The last stderr line, for a crash's reason. */
static void last_line(const outcome *o, char *out, size_t outlen)
{
  const char *e = o->tail + o->tn;
  while (e > o->tail && (e[-1] == '\n' || e[-1] == '\r')) e--;
  const char *b = e;
  while (b > o->tail && b[-1] != '\n') b--;
  snprintf(out, outlen, "%.*s", (int)(e - b), b);
}

static int publish(const char *id, const char *line, const char *task, double run_s, int status,
                   char *err, size_t errlen)
{
  char path[256];
  size_t n = strlen(line) + 256;
  char *text = malloc(n);
  if (!text) abort();
  snprintf(text, n, "%s\n{\"task\":\"%s\",\"run_s\":%.6f,\"exit\":%d}\n", line, task, run_s,
           status);
  snprintf(path, sizeof path, "results/%s.json", id);
  int rc = sch_write_atomic(path, text, err, errlen);
  free(text);
  return rc;
}

static char *interrupted_line(const char *id, const char *why)
{
  cJSON *m = cJSON_CreateObject();
  cJSON_AddStringToObject(m, "type", "interrupted");
  cJSON_AddStringToObject(m, "job", id);
  cJSON_AddStringToObject(m, "message", why);
  char *s = cJSON_PrintUnformatted(m);
  cJSON_Delete(m);
  return s;
}

static char *error_line(const char *id, const char *kind, const char *why)
{
  cJSON *m = cJSON_CreateObject();
  cJSON_AddStringToObject(m, "type", "error");
  cJSON_AddStringToObject(m, "job", id);
  cJSON_AddStringToObject(m, "kind", kind);
  cJSON_AddStringToObject(m, "message", why);
  char *s = cJSON_PrintUnformatted(m);
  cJSON_Delete(m);
  return s;
}

/* One job: 0 done (published), 1 interrupted (published), -1 could not publish. */
static int run_one(const char *worker, const char *id, double hb_s, const char *task, char *err,
                   size_t errlen)
{
  char jobpath[256];
  int po[2], pe[2];
  snprintf(jobpath, sizeof jobpath, "jobs/%s.json", id);
  if (pipe2(po, O_CLOEXEC) || pipe2(pe, O_CLOEXEC)) {
    sch_snprintf(err, errlen, "pipe: %s", strerror(errno));
    return -1;
  }
  double t0 = mono();
  pid_t pid = fork();
  if (pid == 0) {
    int nul = open("/dev/null", O_RDONLY);
    if (nul >= 0) dup2(nul, STDIN_FILENO);
    dup2(po[1], STDOUT_FILENO);
    dup2(pe[1], STDERR_FILENO);
    signal(SIGTERM, SIG_DFL);
    signal(SIGINT, SIG_DFL);
    prctl(PR_SET_PDEATHSIG, SIGTERM); /* this task killed: the worker checkpoints and ends */
    if (getppid() == 1) _exit(127);
    execl(worker, worker, "run", jobpath, (char *)NULL);
    fprintf(stderr, "rubble slurm-task: cannot run %s: %s\n", worker, strerror(errno));
    _exit(127);
  }
  close(po[1]);
  close(pe[1]);
  if (pid < 0) {
    sch_snprintf(err, errlen, "fork: %s", strerror(errno));
    close(po[0]);
    close(pe[0]);
    return -1;
  }
  g_child = pid;
  if (g_term) kill(pid, SIGTERM); /* a signal that came before the child was known */
  outcome o = {0};
  pump(po[0], pe[0], pid, hb_s, &o);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {}
  g_child = 0;
  double run_s = mono() - t0;
  int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  char *line = o.line;
  int stopped = 0;
  if (!line) {
    char why[1400], tail[1100];
    last_line(&o, tail, sizeof tail);
    if (o.silent_s > 0) {
      sch_snprintf(why, sizeof why,
                   "no message from the worker for %.1f s (heartbeat timeout %g s): killed%s%s",
                   o.silent_s, hb_s, *tail ? "; stderr: " : "", tail);
      line = error_line(id, "crash", why);
    } else if (g_term || code == 75) {
      stopped = 1;
      sch_snprintf(why, sizeof why,
                   "task stopped (scancel, time limit or preemption); worker exit %d%s%s", code,
                   *tail ? "; stderr: " : "", tail);
      line = interrupted_line(id, why);
    } else {
      if (WIFSIGNALED(status))
        sch_snprintf(why, sizeof why, "worker killed by signal %d (%s)%s%s", WTERMSIG(status),
                     strsignal(WTERMSIG(status)), *tail ? "; stderr: " : "", tail);
      else
        sch_snprintf(why, sizeof why, "worker exited with status %d and no result%s%s", code,
                     *tail ? "; stderr: " : "", tail);
      line = error_line(id, code == 65 ? "bad_input" : "crash", why);
    }
  }
  int rc = publish(id, line, task, run_s, code, err, errlen);
  free(line);
  if (rc) return -1;
  return stopped || g_term ? 1 : 0;
}

/* A result already published for this job (a task that Slurm requeued): nothing to do. */
static int published(const char *id)
{
  char path[256], head[64] = "";
  snprintf(path, sizeof path, "results/%s.json", id);
  FILE *f = fopen(path, "r");
  if (!f) return 0;
  size_t n = fread(head, 1, sizeof head - 1, f);
  fclose(f);
  head[n] = '\0';
  return strstr(head, "\"type\":\"result\"") != NULL;
}

static cJSON *load_manifest(const char *path, char *err, size_t errlen)
{
  FILE *f = fopen(path, "r");
  if (!f) {
    sch_snprintf(err, errlen, "%s: %s", path, strerror(errno));
    return NULL;
  }
  char *text = NULL;
  size_t cap = 0, n = 0, r;
  do {
    if (n + 4096 + 1 > cap) {
      cap = 2 * cap + 8192;
      text = realloc(text, cap);
      if (!text) abort();
    }
    r = fread(text + n, 1, 4096, f);
    n += r;
  } while (r > 0);
  fclose(f);
  text[n] = '\0';
  cJSON *m = cJSON_Parse(text);
  free(text);
  if (!cJSON_IsObject(m)) sch_snprintf(err, errlen, "%s: not a JSON object", path);
  return m;
}

int sch_cli_slurm_task(int argc, char **argv)
{
  char err[1024];
  if (argc < 2 || argc > 3 || !strcmp(argv[1], "--help")) {
    fprintf(argc < 2 ? stderr : stdout,
            "usage: rubble slurm-task MANIFEST [TASK]\n\n"
            "One Slurm array task, as `rubble run --backend slurm` submits it: runs jobs\n"
            "TASK*M .. TASK*M+M-1 of the manifest (TASK: $SLURM_ARRAY_TASK_ID) with\n"
            "`rubble-worker run jobs/<id>.json` in the run directory and publishes\n"
            "results/<id>.json. Never opens the database.\n");
    return argc < 2 ? 2 : 0;
  }
  const char *ts = argc == 3 ? argv[2] : getenv("SLURM_ARRAY_TASK_ID");
  char *end;
  long t = ts ? strtol(ts, &end, 10) : -1;
  if (!ts || *end || t < 0) {
    fprintf(
        stderr,
        "rubble slurm-task: TASK: expected an array index >= 0 (or $SLURM_ARRAY_TASK_ID), got %s\n",
        ts ? ts : "nothing");
    return 2;
  }
  cJSON *m = load_manifest(argv[1], err, sizeof err);
  const cJSON *jobs = cJSON_GetObjectItemCaseSensitive(m, "jobs");
  const cJSON *wk = cJSON_GetObjectItemCaseSensitive(m, "worker");
  const cJSON *per = cJSON_GetObjectItemCaseSensitive(m, "jobs_per_task");
  const cJSON *hbs = cJSON_GetObjectItemCaseSensitive(m, "heartbeat_s"); /* one per job */
  if (!m || !cJSON_IsArray(jobs) || !cJSON_IsString(wk) || !cJSON_IsNumber(per) ||
      per->valueint < 1) {
    fprintf(stderr, "rubble slurm-task: %s\n",
            m ? "manifest: needs jobs, worker, jobs_per_task" : err);
    cJSON_Delete(m);
    return 66;
  }
  struct sigaction sa = {0};
  sa.sa_handler = on_term;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGTERM, &sa, NULL);
  sigaction(SIGINT, &sa, NULL);
  const char *array = getenv("SLURM_ARRAY_JOB_ID");
  char task[96];
  snprintf(task, sizeof task, "%s_%ld", array ? array : "local", t);
  mkdir("results", 0755);
  int n = cJSON_GetArraySize(jobs), rc = 0;
  for (long i = t * per->valueint; i < (t + 1) * per->valueint && i < n; i++) {
    const cJSON *id = cJSON_GetArrayItem(jobs, (int)i);
    if (!cJSON_IsString(id) || strlen(id->valuestring) > 64 || strchr(id->valuestring, '/'))
      continue;
    if (published(id->valuestring)) continue;
    int r;
    if (g_term) {
      char *line = interrupted_line(id->valuestring, "not started: the task was stopped before it");
      r = publish(id->valuestring, line, task, 0, 0, err, sizeof err) ? -1 : 1;
      free(line);
    } else {
      const cJSON *hb = cJSON_GetArrayItem(hbs, (int)i);
      r = run_one(wk->valuestring, id->valuestring, cJSON_IsNumber(hb) ? hb->valuedouble : 0, task,
                  err, sizeof err);
    }
    if (r < 0) {
      fprintf(stderr, "rubble slurm-task: job %s: %s\n", id->valuestring, err);
      rc = 74;
    }
  }
  cJSON_Delete(m);
  return rc ? rc : g_term ? 75 : 0;
}
