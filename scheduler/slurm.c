/* The Slurm backend of `rubble run` (docs/design.md section 6): the job JSON and its
 * result line are the unit of work, files in the run directory (the database's
 * directory, on a file system the nodes share) carry them:
 *   jobs/<id>.json         the job, as a worker reads it
 *   slurm/sub-NNNNNN.json  a frozen manifest per submission: array index -> job ids
 *   slurm/task.sh          the array script (fixed text; its arguments come via argv)
 *   slurm/logs/<A>_<a>.*   each task's stdout and stderr
 *   results/<id>.json      published by the task (slurm_task.c), ingested here
 * A submitted job is 'running' in the database with worker "slurm:<array job>_<task>"
 * and note (worker_start) "queued" or "running" as squeue last said. The loop polls
 * squeue and the result files; results go through the same db/ calls as the local
 * pool's. The database stays on this host: tasks never open it. */
#define _GNU_SOURCE
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <math.h>
#include <poll.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "sch.h"

#define MAX_ARRAY 1000 /* tasks per submission: Slurm's default MaxArraySize is 1001 */

static const char task_script[] =
    "#!/bin/sh\n"
    "# rubble Slurm array task (written by `rubble run --backend slurm`).\n"
    "# $1: the rubble binary, $2: this submission's manifest.\n"
    "exec \"$1\" slurm-task \"$2\" \"$SLURM_ARRAY_TASK_ID\"\n";

/* ---- options ---- */
int sch_slurm_opt(sch_slurm_opts *so, const char *name, const char *arg, char *err, size_t errlen)
{
  char *end;
  long v = 0;
  int is_int = !strcmp(name, "cpus-per-task") || !strcmp(name, "array-limit") ||
               !strcmp(name, "jobs-per-task");
  if (is_int) {
    v = strtol(arg, &end, 10);
    if (*end || !*arg || v < 1 || v > 1000000) {
      sch_snprintf(err, errlen, "--%s %s: expected an integer >= 1", name, arg);
      return -1;
    }
  }
  if (!*arg) {
    sch_snprintf(err, errlen, "--%s: must not be empty", name);
    return -1;
  }
  if (!strcmp(name, "partition"))
    so->partition = arg;
  else if (!strcmp(name, "account"))
    so->account = arg;
  else if (!strcmp(name, "cpus-per-task"))
    so->cpus_per_task = (int)v;
  else if (!strcmp(name, "array-limit"))
    so->array_limit = (int)v;
  else if (!strcmp(name, "jobs-per-task"))
    so->jobs_per_task = (int)v;
  else if (!strcmp(name, "time")) {
    if (strspn(arg, "0123456789:-") != strlen(arg) || !strpbrk(arg, "0123456789")) {
      sch_snprintf(err, errlen,
                   "--time %s: expected a Slurm time limit such as HH:MM:SS, MM or D-HH:MM:SS",
                   arg);
      return -1;
    }
    so->time = arg;
  } else if (!strcmp(name, "sbatch-arg")) {
    if (arg[0] != '-' || so->n_extra >= SCH_SLURM_EXTRA) {
      sch_snprintf(err, errlen,
                   "--sbatch-arg %s: expected an sbatch option (starting with '-'), at most %d",
                   arg, SCH_SLURM_EXTRA);
      return -1;
    }
    so->extra[so->n_extra++] = arg;
  } else if (!strcmp(name, "poll")) {
    so->poll_s = strtod(arg, &end);
    if (*end || !(so->poll_s > 0) || so->poll_s > 3600) {
      sch_snprintf(err, errlen, "--poll %s: expected seconds in (0, 3600]", arg);
      return -1;
    }
  } else {
    sch_snprintf(err, errlen, "--%s: not a Slurm option", name);
    return -1;
  }
  return 0;
}

/* ---- running a Slurm command (argv, no shell) ---- */
typedef struct buf {
  char *s;
  size_t n, cap;
} buf;

static void buf_add(buf *b, const char *s, size_t n)
{
  if (b->n + n + 1 > b->cap) {
    b->cap = 2 * b->cap + n + 4096;
    b->s = realloc(b->s, b->cap);
    if (!b->s) abort();
  }
  memcpy(b->s + b->n, s, n);
  b->n += n;
  b->s[b->n] = '\0';
}

/* Runs argv; stdout and stderr into out and errout (caller frees .s). Returns the exit
 * status, or -1 if it could not run (errout says why). */
static int capture(char *const argv[], buf *out, buf *errout)
{
  int po[2], pe[2];
  memset(out, 0, sizeof *out);
  memset(errout, 0, sizeof *errout);
  buf_add(out, "", 0);
  buf_add(errout, "", 0);
  if (pipe2(po, O_CLOEXEC)) return -1;
  if (pipe2(pe, O_CLOEXEC)) {
    close(po[0]);
    close(po[1]);
    return -1;
  }
  pid_t pid = fork();
  if (pid == 0) {
    int nul = open("/dev/null", O_RDONLY);
    if (nul >= 0) dup2(nul, STDIN_FILENO);
    dup2(po[1], STDOUT_FILENO);
    dup2(pe[1], STDERR_FILENO);
    signal(SIGINT, SIG_IGN); /* Ctrl-C of the scheduler must not cut an sbatch short */
    execvp(argv[0], argv);
    fprintf(stderr, "cannot run %s: %s", argv[0], strerror(errno));
    _exit(127);
  }
  close(po[1]);
  close(pe[1]);
  if (pid < 0) {
    close(po[0]);
    close(pe[0]);
    return -1;
  }
  struct pollfd p[2] = {{.fd = po[0], .events = POLLIN}, {.fd = pe[0], .events = POLLIN}};
  char tmp[8192];
  while (p[0].fd >= 0 || p[1].fd >= 0) {
    if (poll(p, 2, -1) < 0) {
      if (errno == EINTR) continue;
      break;
    }
    for (int k = 0; k < 2; k++) {
      if (p[k].fd < 0 || !(p[k].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      ssize_t n = read(p[k].fd, tmp, sizeof tmp);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        close(p[k].fd);
        p[k].fd = -1;
      } else {
        buf_add(k ? errout : out, tmp, (size_t)n);
      }
    }
  }
  int status;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

static void chomp(char *s)
{
  size_t n = strlen(s);
  while (n && (s[n - 1] == '\n' || s[n - 1] == '\r' || s[n - 1] == ' ')) s[--n] = '\0';
}

/* ---- the queue as squeue shows it ---- */
typedef struct qtask {
  char task[64];    /* "<array job>_<index>" */
  char state[24];   /* PENDING, RUNNING, ... */
  char comment[32]; /* "sub-NNNNNN": which manifest */
} qtask;

typedef struct snapshot {
  qtask *t;
  size_t n;
  int ok; /* 0: squeue failed; nothing is known to have left the queue */
} snapshot;

static int qtask_cmp(const void *a, const void *b)
{
  return strcmp(((const qtask *)a)->task, ((const qtask *)b)->task);
}

static const qtask *snap_find(const snapshot *s, const char *task)
{
  qtask key;
  if (!s->ok || !s->n) return NULL;
  snprintf(key.task, sizeof key.task, "%s", task);
  return bsearch(&key, s->t, s->n, sizeof *s->t, qtask_cmp);
}

static void snap_free(snapshot *s)
{
  free(s->t);
  memset(s, 0, sizeof *s);
}

static void squeue(const char *name, snapshot *s, char *why, size_t whylen)
{
  char nm[128];
  snprintf(nm, sizeof nm, "--name=%s", name);
  char *argv[] = {"squeue", "--noheader", "--array", nm, "--format=%i|%T|%k", NULL};
  buf out, er;
  memset(s, 0, sizeof *s);
  int rc = capture(argv, &out, &er);
  if (rc != 0) {
    chomp(er.s);
    sch_snprintf(why, whylen, "squeue %s: %s", rc < 0 ? "cannot run" : "failed", er.s);
  } else {
    size_t cap = 0;
    for (char *line = strtok(out.s, "\n"); line; line = strtok(NULL, "\n")) {
      char *a = strchr(line, '|'), *b = a ? strchr(a + 1, '|') : NULL;
      if (!b) continue;
      if (s->n == cap) {
        cap = 2 * cap + 64;
        s->t = realloc(s->t, cap * sizeof *s->t);
        if (!s->t) abort();
      }
      qtask *q = &s->t[s->n++];
      snprintf(q->task, sizeof q->task, "%.*s", (int)(a - line), line);
      snprintf(q->state, sizeof q->state, "%.*s", (int)(b - a - 1), a + 1);
      snprintf(q->comment, sizeof q->comment, "%s", b + 1);
    }
    if (s->n) qsort(s->t, s->n, sizeof *s->t, qtask_cmp);
    s->ok = 1;
  }
  free(out.s);
  free(er.s);
}

/* ---- the run ---- */
typedef struct slurm_run {
  db *d;
  const sch_run_opts *o;
  const sch_slurm_opts *so;
  sch_run_stats *st;
  char dir[PATH_MAX];    /* run directory */
  char rubble[PATH_MAX]; /* this binary, for the task script */
  char worker[PATH_MAX];
  char name[32]; /* Slurm job name: rubble-<hash of the database path> */
  int next_sub;
  snapshot prev; /* the previous poll's queue */
  int squeue_warned;
} slurm_run;

static volatile sig_atomic_t g_stop;
static void on_stop(int sig)
{
  (void)sig;
  g_stop++;
}

static double mono(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int mkdirs(const slurm_run *r, char *err, size_t errlen)
{
  static const char *const sub[] = {"jobs", "results", "slurm", "slurm/logs"};
  for (size_t i = 0; i < sizeof sub / sizeof *sub; i++) {
    char p[PATH_MAX + 16];
    sch_snprintf(p, sizeof p, "%s/%s", r->dir, sub[i]);
    if (mkdir(p, 0755) && errno != EEXIST) {
      sch_snprintf(err, errlen, "%s: %s", p, strerror(errno));
      return -1;
    }
  }
  return 0;
}

static int next_submission(const slurm_run *r)
{
  char p[PATH_MAX + 16];
  int max = 0;
  sch_snprintf(p, sizeof p, "%s/slurm", r->dir);
  DIR *dh = opendir(p);
  if (!dh) return 1;
  struct dirent *e;
  while ((e = readdir(dh))) {
    int k;
    if (sscanf(e->d_name, "sub-%d.json", &k) == 1 && k > max) max = k;
  }
  closedir(dh);
  return max + 1;
}

static char *slurp(const char *path)
{
  FILE *f = fopen(path, "r");
  if (!f) return NULL;
  buf b = {0};
  char tmp[8192];
  size_t n;
  buf_add(&b, "", 0);
  while ((n = fread(tmp, 1, sizeof tmp, f)) > 0) buf_add(&b, tmp, n);
  fclose(f);
  return b.s;
}

static int write_job_file(const slurm_run *r, const db_queued *q, char *err, size_t errlen)
{
  char p[PATH_MAX + 64];
  struct stat sb;
  sch_snprintf(p, sizeof p, "%s/jobs/%s.json", r->dir, q->id);
  if (stat(p, &sb) == 0) return 0; /* the same id is the same content */
  cJSON *job = cJSON_Parse(q->params);
  if (!job) {
    sch_snprintf(err, errlen, "job %s: stored parameters are not JSON", q->id);
    return -1;
  }
  cJSON_AddStringToObject(job, "type", "job");
  cJSON_AddStringToObject(job, "id", q->id);
  char *text = cJSON_PrintUnformatted(job);
  cJSON_Delete(job);
  size_t n = strlen(text);
  char *t2 = realloc(text, n + 2);
  if (!t2) abort();
  memcpy(t2 + n, "\n", 2);
  int rc = sch_write_atomic(p, t2, err, errlen);
  free(t2);
  return rc;
}

static int write_manifest(const slurm_run *r, int sub, const db_queued *q, size_t n, char *path,
                          size_t pathlen, char *err, size_t errlen)
{
  cJSON *m = cJSON_CreateObject();
  cJSON_AddNumberToObject(m, "submission", sub);
  cJSON_AddStringToObject(m, "job_name", r->name);
  cJSON_AddNumberToObject(m, "jobs_per_task", r->so->jobs_per_task);
  cJSON_AddStringToObject(m, "worker", r->worker);
  cJSON_AddNumberToObject(m, "created", (double)time(NULL));
  cJSON *ids = cJSON_AddArrayToObject(m, "jobs"), *hb = cJSON_AddArrayToObject(m, "heartbeat_s");
  for (size_t i = 0; i < n; i++) {
    cJSON_AddItemToArray(ids, cJSON_CreateString(q[i].id));
    double h = r->o->heartbeat_s > 0 ? r->o->heartbeat_s : q[i].heartbeat_s;
    cJSON_AddItemToArray(hb, cJSON_CreateNumber(h));
  }
  char *text = cJSON_Print(m);
  cJSON_Delete(m);
  sch_snprintf(path, pathlen, "%s/slurm/sub-%06d.json", r->dir, sub);
  int rc = sch_write_atomic(path, text, err, errlen);
  free(text);
  return rc;
}

/* sbatch's argument vector: each option one element, values never seen by a shell. */
typedef struct args {
  const char *v[24 + SCH_SLURM_EXTRA];
  char store[16][PATH_MAX + 64];
  int n, ns;
} args;

static void arg_fmt(args *a, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void arg_fmt(args *a, const char *fmt, ...)
{
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(a->store[a->ns], sizeof a->store[a->ns], fmt, ap);
  va_end(ap);
  a->v[a->n++] = a->store[a->ns++];
}

static void sbatch_args(const slurm_run *r, int sub, size_t ntask, const char *script,
                        const char *manifest, args *a)
{
  const sch_slurm_opts *so = r->so;
  a->n = a->ns = 0;
  a->v[a->n++] = "sbatch";
  a->v[a->n++] = "--parsable";
  arg_fmt(a, "--job-name=%s", r->name);
  arg_fmt(a, "--comment=sub-%06d", sub);
  if (so->array_limit > 0)
    arg_fmt(a, "--array=0-%zu%%%d", ntask - 1, so->array_limit);
  else
    arg_fmt(a, "--array=0-%zu", ntask - 1);
  arg_fmt(a, "--chdir=%s", r->dir);
  arg_fmt(a, "--output=%s/slurm/logs/%%A_%%a.out", r->dir);
  arg_fmt(a, "--error=%s/slurm/logs/%%A_%%a.err", r->dir);
  if (so->partition) arg_fmt(a, "--partition=%s", so->partition);
  if (so->account) arg_fmt(a, "--account=%s", so->account);
  if (so->time) arg_fmt(a, "--time=%s", so->time);
  if (so->cpus_per_task > 0) arg_fmt(a, "--cpus-per-task=%d", so->cpus_per_task);
  for (int i = 0; i < so->n_extra; i++) a->v[a->n++] = so->extra[i];
  a->v[a->n++] = script;
  a->v[a->n++] = r->rubble;
  a->v[a->n++] = manifest;
  a->v[a->n] = NULL;
}

/* Runs sbatch; the array job's id, or 0 with err set. */
static long long sbatch(const args *a, char *err, size_t errlen)
{
  buf out, er;
  int rc = capture((char *const *)a->v, &out, &er);
  long long array = rc == 0 ? strtoll(out.s, NULL, 10) : 0;
  if (array <= 0) {
    chomp(er.s);
    chomp(out.s);
    sch_snprintf(err, errlen, "sbatch %s (exit %d): %s", rc < 0 ? "could not run" : "failed", rc,
                 *er.s ? er.s : out.s);
    array = 0;
  }
  free(out.s);
  free(er.s);
  return array;
}

/* One sbatch array for jobs q[0..n-1] (n <= MAX_ARRAY * jobs_per_task); the jobs are
 * marked running under their tasks in the transaction that holds the submission, so a
 * failed sbatch leaves them pending. */
static int submit(slurm_run *r, const db_queued *q, size_t n, char *err, size_t errlen)
{
  int per = r->so->jobs_per_task, sub = r->next_sub;
  size_t ntask = (n + (size_t)per - 1) / (size_t)per;
  char manifest[PATH_MAX + 64], script[PATH_MAX + 32];
  for (size_t i = 0; i < n; i++)
    if (write_job_file(r, &q[i], err, errlen)) return -1;
  if (write_manifest(r, sub, q, n, manifest, sizeof manifest, err, errlen)) return -1;
  sch_snprintf(script, sizeof script, "%s/slurm/task.sh", r->dir);
  if (sch_write_atomic(script, task_script, err, errlen)) return -1;
  if (chmod(script, 0755)) {
    sch_snprintf(err, errlen, "%s: %s", script, strerror(errno));
    return -1;
  }
  args a;
  sbatch_args(r, sub, ntask, script, manifest, &a);
  if (db_tx_begin(r->d, err, errlen)) return -1;
  long long array = sbatch(&a, err, errlen);
  if (!array) {
    db_tx_rollback(r->d);
    unlink(manifest); /* nothing was submitted under it */
    return -1;
  }
  r->next_sub++;
  int rc = 0;
  for (size_t i = 0; i < n && !rc; i++) {
    char label[96];
    snprintf(label, sizeof label, "slurm:%lld_%zu", array, i / (size_t)per);
    rc = db_job_start(r->d, q[i].id, label, 0, "queued", err, errlen);
    if (rc == DB_ERR_NOTFOUND) rc = 0; /* changed meanwhile: its task's result is ignored */
  }
  if (!rc) rc = db_tx_commit(r->d, err, errlen);
  if (rc) {
    db_tx_rollback(r->d);
    return -1;
  }
  fprintf(stderr,
          "rubble run: submitted %zu job(s) as Slurm array %lld (%zu task(s), manifest "
          "slurm/sub-%06d.json)\n",
          n, array, ntask, sub);
  return 0;
}

/* Jobs still pending whose task is in the queue (a scheduler stopped between sbatch and
 * its commit): marked running under that task again, by the manifest the task names. */
static int adopt(slurm_run *r, const snapshot *s, char *err, size_t errlen)
{
  if (!s->ok) return 0;
  int rc = 0;
  for (size_t i = 0; i < s->n && !rc; i++) {
    int sub, idx;
    char *us = strrchr(s->t[i].task, '_');
    if (!us || sscanf(s->t[i].comment, "sub-%d", &sub) != 1 || sscanf(us + 1, "%d", &idx) != 1)
      continue;
    char p[PATH_MAX + 48];
    sch_snprintf(p, sizeof p, "%s/slurm/sub-%06d.json", r->dir, sub);
    char *text = slurp(p);
    cJSON *m = text ? cJSON_Parse(text) : NULL;
    free(text);
    const cJSON *jobs = cJSON_GetObjectItemCaseSensitive(m, "jobs");
    const cJSON *per = cJSON_GetObjectItemCaseSensitive(m, "jobs_per_task");
    if (cJSON_IsArray(jobs) && cJSON_IsNumber(per) && per->valueint >= 1) {
      char label[96];
      snprintf(label, sizeof label, "slurm:%s", s->t[i].task);
      for (int j = idx * per->valueint; j < (idx + 1) * per->valueint && !rc; j++) {
        const cJSON *id = cJSON_GetArrayItem(jobs, j);
        if (!cJSON_IsString(id)) continue;
        rc = db_job_start(r->d, id->valuestring, label, 0, "queued", err, errlen);
        if (rc == DB_ERR_NOTFOUND)
          rc = 0; /* not pending: nothing to adopt */
        else if (!rc)
          fprintf(stderr, "rubble run: job %s found in Slurm task %s\n", id->valuestring,
                  s->t[i].task);
      }
    }
    cJSON_Delete(m);
  }
  return rc ? -1 : 0;
}

/* The reason a task left the queue without a result: sacct (when accounting exists) and
 * the last line of its stderr file. */
static void vanished_reason(const slurm_run *r, const char *task, char *out, size_t outlen)
{
  char acct[200] = "", tail[600] = "", p[PATH_MAX + 96];
  char jarg[80];
  snprintf(jarg, sizeof jarg, "--jobs=%s", task);
  char *argv[] = {
      "sacct", "--noheader", "--parsable2", "--allocations", jarg, "--format=State,ExitCode", NULL};
  buf o, e;
  if (capture(argv, &o, &e) == 0) {
    chomp(o.s);
    char *bar = strchr(o.s, '|');
    if (bar && !strchr(o.s, '\n')) {
      *bar = '\0';
      sch_snprintf(acct, sizeof acct, "; sacct: %s, exit code %s", o.s, bar + 1);
    }
  }
  free(o.s);
  free(e.s);
  sch_snprintf(p, sizeof p, "%s/slurm/logs/%s.err", r->dir, task);
  char *text = slurp(p);
  if (text) {
    chomp(text);
    char *b = strrchr(text, '\n');
    if (*text) sch_snprintf(tail, sizeof tail, "; stderr: %s", b ? b + 1 : text);
    free(text);
  }
  sch_snprintf(out, outlen, "Slurm task %s left the queue without a result%s%s", task, acct,
               *tail ? tail : "; no stderr");
}

/* A published file: its first line (protocol) and the note's task and run time. */
typedef struct published {
  char *line;
  char type[16], kind[32];
  char *message;
  double run_s;
} published;

static int read_result(const slurm_run *r, const char *id, const char *task, published *pb)
{
  char p[PATH_MAX + 64];
  memset(pb, 0, sizeof *pb);
  sch_snprintf(p, sizeof p, "%s/results/%s.json", r->dir, id);
  char *text = slurp(p);
  if (!text) return 0;
  char *nl = strchr(text, '\n');
  cJSON *note = nl ? cJSON_Parse(nl + 1) : NULL;
  const cJSON *t = cJSON_GetObjectItemCaseSensitive(note, "task");
  /* a file from an earlier attempt (another task) is not this attempt's outcome */
  if (!cJSON_IsString(t) || strcmp(t->valuestring, task)) {
    cJSON_Delete(note);
    free(text);
    return 0;
  }
  const cJSON *rs = cJSON_GetObjectItemCaseSensitive(note, "run_s");
  pb->run_s = cJSON_IsNumber(rs) ? rs->valuedouble : 0;
  cJSON_Delete(note);
  *nl = '\0';
  cJSON *m = cJSON_Parse(text);
  const cJSON *ty = cJSON_GetObjectItemCaseSensitive(m, "type");
  const cJSON *kd = cJSON_GetObjectItemCaseSensitive(m, "kind");
  const cJSON *ms = cJSON_GetObjectItemCaseSensitive(m, "message");
  if (!cJSON_IsString(ty)) {
    cJSON_Delete(m);
    free(text);
    return 0;
  }
  snprintf(pb->type, sizeof pb->type, "%s", ty->valuestring);
  snprintf(pb->kind, sizeof pb->kind, "%s", cJSON_IsString(kd) ? kd->valuestring : "internal");
  pb->message = strdup(cJSON_IsString(ms) ? ms->valuestring : "(no message)");
  cJSON_Delete(m);
  pb->line = text;
  return 1;
}

static void published_free(published *pb)
{
  free(pb->line);
  free(pb->message);
}

/* The names in results/, sorted: one directory read per poll instead of a file open per
 * held job (cheaper on a network file system). */
typedef struct listing {
  char **name;
  size_t n;
} listing;

static int str_cmp(const void *a, const void *b)
{
  return strcmp(*(char *const *)a, *(char *const *)b);
}

static void list_results(const slurm_run *r, listing *l)
{
  char p[PATH_MAX + 16];
  size_t cap = 0;
  memset(l, 0, sizeof *l);
  sch_snprintf(p, sizeof p, "%s/results", r->dir);
  DIR *dh = opendir(p);
  if (!dh) return;
  struct dirent *e;
  while ((e = readdir(dh))) {
    size_t len = strlen(e->d_name);
    if (len < 6 || strcmp(e->d_name + len - 5, ".json")) continue;
    if (l->n == cap) {
      cap = 2 * cap + 64;
      l->name = realloc(l->name, cap * sizeof *l->name);
      if (!l->name) abort();
    }
    l->name[l->n++] = strdup(e->d_name);
  }
  closedir(dh);
  if (l->n) qsort(l->name, l->n, sizeof *l->name, str_cmp);
}

static int listed(const listing *l, const char *id)
{
  char key[128], *k = key;
  snprintf(key, sizeof key, "%s.json", id);
  return l->n && bsearch(&k, l->name, l->n, sizeof *l->name, str_cmp) != NULL;
}

static void listing_free(listing *l)
{
  for (size_t i = 0; i < l->n; i++) free(l->name[i]);
  free(l->name);
}

typedef struct counts {
  long long held, queued, running;
} counts;

/* One job held by Slurm: its result, its failure, or its queue state. Inside the poll's
 * transaction. *ingested: its results file may go once committed. */
static int poll_job(slurm_run *r, const db_queued *q, const snapshot *s, const listing *l,
                    counts *c, int *ingested, char *err, size_t errlen)
{
  const char *task = q->worker + 6; /* after "slurm:" */
  const qtask *in = snap_find(s, task);
  published pb;
  int have = listed(l, q->id) && read_result(r, q->id, task, &pb);
  int rc = 0, retries = r->o->retries >= 0 ? r->o->retries : q->retries;
  *ingested = 0;
  if (have && !strcmp(pb.type, "result")) {
    int recorded = 0;
    rc = db_job_done(r->d, q->id, pb.line, pb.run_s, &recorded, err, errlen);
    if (!rc && recorded) r->st->done++;
    *ingested = !rc;
    published_free(&pb);
    return rc;
  }
  /* a failure counts once the task has left the queue: Slurm may requeue a task */
  if (!in && s->ok && (have || !snap_find(&r->prev, task))) {
    char reason[2048];
    if (have && !strcmp(pb.type, "interrupted")) {
      sch_snprintf(reason, sizeof reason, "Slurm task %s: %s", task, pb.message);
      rc = db_job_requeue(r->d, q->id, reason, err, errlen);
      if (!rc) r->st->requeued++;
    } else {
      const char *ns = "failed";
      int permanent = 0;
      if (have) {
        sch_snprintf(reason, sizeof reason, "Slurm task %s: worker error (%s): %s", task, pb.kind,
                     pb.message);
        permanent = sch_error_permanent(pb.kind);
      } else {
        vanished_reason(r, task, reason, sizeof reason);
      }
      rc = db_job_fail(r->d, q->id, reason, retries, permanent, &ns, err, errlen);
      if (!rc) {
        if (!strcmp(ns, "pending"))
          r->st->retried++;
        else
          r->st->failed++;
        fprintf(stderr, "rubble run: job %s: %s\n", q->id, reason);
      }
    }
    *ingested = have && !rc;
    if (have) published_free(&pb);
    return rc;
  }
  if (have) published_free(&pb);
  c->held++;
  const char *note = in && strcmp(in->state, "PENDING") ? "running" : "queued";
  if (in && strcmp(note, q->note ? q->note : "")) {
    rc = db_job_relabel(r->d, q->id, q->worker, note, err, errlen);
  }
  if (!strcmp(note, "running"))
    c->running++;
  else
    c->queued++;
  return rc;
}

static int poll_once(slurm_run *r, counts *c, char *err, size_t errlen)
{
  snapshot s;
  char why[1024] = "";
  memset(c, 0, sizeof *c);
  squeue(r->name, &s, why, sizeof why);
  if (!s.ok && !r->squeue_warned++) fprintf(stderr, "rubble run: %s (will retry)\n", why);
  if (s.ok) r->squeue_warned = 0;
  db_queued *q;
  size_t n;
  if (db_queue_held(r->d, r->o->campaign, "slurm:", &q, &n, err, errlen)) {
    snap_free(&s);
    return -1;
  }
  listing l;
  list_results(r, &l); /* after squeue: a task gone from it has published already */
  int rc = n ? db_tx_begin(r->d, err, errlen) : 0;
  char **gone = calloc(n + 1, sizeof *gone);
  size_t ng = 0;
  for (size_t i = 0; i < n && !rc; i++) {
    int ingested;
    rc = poll_job(r, &q[i], &s, &l, c, &ingested, err, errlen);
    if (ingested) gone[ng++] = q[i].id;
  }
  if (n && !rc) rc = db_tx_commit(r->d, err, errlen);
  if (n && rc) db_tx_rollback(r->d);
  for (size_t i = 0; i < ng && !rc; i++) { /* committed: the files have done their work */
    char p[PATH_MAX + 64];
    sch_snprintf(p, sizeof p, "%s/results/%s.json", r->dir, gone[i]);
    unlink(p);
  }
  free(gone);
  listing_free(&l);
  db_queued_free(q, n);
  if (s.ok) {
    snap_free(&r->prev);
    r->prev = s;
  } else {
    snap_free(&s);
  }
  return rc ? -1 : 0;
}

/* Submits every pending job; *submitted: how many, *left: pending and not sent (Ctrl-C). */
static int submit_pending(slurm_run *r, long long *submitted, long long *left, char *err,
                          size_t errlen)
{
  db_queued *q;
  size_t n, i;
  *submitted = *left = 0;
  if (db_queue_pending(r->d, r->o->campaign, &q, &n, err, errlen)) return -1;
  size_t chunk = (size_t)MAX_ARRAY * (size_t)r->so->jobs_per_task;
  int rc = 0;
  for (i = 0; i < n && !rc && !g_stop; i += chunk) {
    size_t k = n - i < chunk ? n - i : chunk;
    rc = submit(r, q + i, k, err, errlen);
    if (!rc) *submitted += (long long)k;
  }
  *left = (long long)n - *submitted;
  db_queued_free(q, n);
  return rc;
}

static int setup(slurm_run *r, char *err, size_t errlen)
{
  char *dbdup = strdup(r->o->db_path), *slash = strrchr(dbdup, '/');
  if (slash) *slash = '\0';
  if (!realpath(slash ? (*dbdup ? dbdup : "/") : ".", r->dir)) {
    sch_snprintf(err, errlen, "database directory: %s", strerror(errno));
    free(dbdup);
    return -1;
  }
  free(dbdup);
  if (!realpath(r->o->worker, r->worker)) {
    sch_snprintf(err, errlen, "worker %s: %s", r->o->worker, strerror(errno));
    return -1;
  }
  if (!realpath("/proc/self/exe", r->rubble)) {
    sch_snprintf(err, errlen, "/proc/self/exe: %s", strerror(errno));
    return -1;
  }
  /* the name ties the Slurm jobs to this database, so a rerun finds its own */
  char dbreal[PATH_MAX];
  const char *base = strrchr(r->o->db_path, '/');
  sch_snprintf(dbreal, sizeof dbreal, "%s/%s", r->dir, base ? base + 1 : r->o->db_path);
  unsigned long long h = 1469598103934665603ULL;
  for (const char *p = dbreal; *p; p++) h = (h ^ (unsigned char)*p) * 1099511628211ULL;
  snprintf(r->name, sizeof r->name, "rubble-%08llx", h & 0xffffffffULL);
  if (mkdirs(r, err, errlen)) return -1;
  r->next_sub = next_submission(r);
  return 0;
}

static void nap(double s)
{
  double end = mono() + s;
  while (!g_stop && mono() < end) usleep(20000);
}

int sch_slurm_run(db *d, const sch_run_opts *o, const sch_slurm_opts *so, sch_run_stats *st,
                  char *err, size_t errlen)
{
  slurm_run r = {0};
  memset(st, 0, sizeof *st);
  r.d = d;
  r.o = o;
  r.so = so;
  r.st = st;
  double t0 = mono();
  if (setup(&r, err, errlen)) return -1;
  g_stop = 0;
  struct sigaction sa = {0}, old_int, old_term;
  sa.sa_handler = on_stop;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, &old_int);
  sigaction(SIGTERM, &sa, &old_term);
  snapshot s0;
  char why[1024] = "";
  squeue(r.name, &s0, why, sizeof why);
  int rc = 0;
  if (!s0.ok) {
    sch_snprintf(err, errlen, "%s", why);
    rc = -1;
  } else {
    rc = adopt(&r, &s0, err, errlen);
  }
  snap_free(&s0);
  sch_progress *prog = NULL;
  counts c = {0};
  long long pending = 0, submitted = 0;
  while (!rc) {
    if ((rc = poll_once(&r, &c, err, errlen))) break;
    if (!g_stop && (rc = submit_pending(&r, &submitted, &pending, err, errlen))) break;
    if (!prog) {
      db_queued *q;
      size_t n;
      if ((rc = db_queue_held(d, o->campaign, "slurm:", &q, &n, err, errlen))) break;
      db_queued_free(q, n);
      st->total = (long long)n + st->done + st->failed;
      prog = sch_progress_new(st->total, o->json);
    }
    /* done when nothing is held and nothing was pending (retries are sent again above) */
    if (g_stop || (c.held == 0 && submitted == 0)) break;
    sch_progress_update(prog, st->done, c.running, st->failed, c.queued, 0, 0);
    nap(so->poll_s > 0 ? so->poll_s : 5);
  }
  if (g_stop) {
    st->interrupted = 1;
    fprintf(stderr,
            "\nrubble run: stopped; %lld job(s) stay queued or running on Slurm: "
            "`rubble run --backend slurm` again collects them\n",
            c.held);
  }
  if (prog) {
    sch_progress_update(prog, st->done, c.running, st->failed, c.queued + pending, 0, 1);
    sch_progress_finish(prog);
    sch_progress_free(prog);
  }
  snap_free(&r.prev);
  sigaction(SIGINT, &old_int, NULL);
  sigaction(SIGTERM, &old_term, NULL);
  st->wall_s = mono() - t0;
  return rc;
}
