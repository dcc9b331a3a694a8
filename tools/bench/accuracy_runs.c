/* The accuracy benchmark's runs: one rubble-worker process per run, its result cached in
 * OUT/runs/NAME.result.json beside the job file (valid for the same job text and the same
 * worker version only), so that an interrupted benchmark resumes where it stopped. */
#define _GNU_SOURCE
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <dirent.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>
#include "accuracy.h"

double acc_perturb(int k) { return (k % 2 ? -1 : 1) * (double)(k / 2 + 1) * 1e-12; }

char *acc_job_text(const acc_bench *b, int e, int s, int k)
{
  const acc_enc *en = &b->enc[e];
  const acc_setting *g = &b->set[s];
  char *core = NULL, *t = NULL;
  /* every knob named (defaults change); the perturbation is applied when the tide starts
   * to act (body.perturb_at), where the chaotic spread is made, not damped */
  if (asprintf(&core,
               "\"planet\":{\"name\":\"earth\"},\"encounter\":{\"q\":%g,\"v_inf\":%g},"
               "\"body\":{\"packing\":\"%s\",\"particle_radius\":%g,\"seed\":1,"
               "\"perturb_m\":%g,\"perturb_at\":\"tide\"},"
               "\"material\":{\"preset\":\"phi18\"},"
               "\"numerics\":{\"steps_per_contact\":%d,\"theta\":%g,\"gravity\":\"tree\","
               "\"gravity_every\":%d,\"approach_f\":%g,\"departure_f\":%g},"
               "\"run\":{\"end_after_periapse\":%g,\"snapshot_every\":0,\"end\":\"%s\"},"
               "\"output\":{\"dir\":\"%s\"}}\n",
               en->q, en->v_inf, en->packing, b->radius, acc_perturb(k), g->spc, g->theta, g->K,
               g->f, g->dep, b->end_h, g->settled ? "settled" : "fixed", b->runs) < 0)
    return NULL;
  /* the id carries a hash of the job, so that a changed job never resumes an old
   * checkpoint of the same name (FNV-1a) */
  uint64_t h = 1469598103934665603ull;
  for (const char *c = core; *c; c++) h = (h ^ (unsigned char)*c) * 1099511628211ull;
  if (asprintf(&t, "{\"id\":\"acc_%s_%s_%d_%08llx\",%s", en->name, g->label, k,
               (unsigned long long)(h & 0xffffffffu), core) < 0)
    t = NULL;
  free(core);
  return t;
}

static char *slurp(const char *path)
{
  FILE *f = fopen(path, "rb");
  if (!f) return NULL;
  fseek(f, 0, SEEK_END);
  long n = ftell(f);
  fseek(f, 0, SEEK_SET);
  char *b = n >= 0 ? malloc((size_t)n + 1) : NULL;
  if (b && fread(b, 1, (size_t)n, f) != (size_t)n) {
    free(b);
    b = NULL;
  }
  if (b) b[n] = 0;
  fclose(f);
  return b;
}

static int spit(const char *path, const char *text)
{
  FILE *f = fopen(path, "wb");
  if (!f) return -1;
  int bad = fputs(text, f) < 0;
  return fclose(f) || bad ? -1 : 0;
}

typedef struct task {
  int e, s, k;
  char job[4400], out[4400], cache[4400];
  char *text;
  pid_t pid;
} task;

/* The result line of the worker's stdout (protocol lines) into r. */
static void parse(const char *out, double cpu, acc_run *r)
{
  r->ok = 0;
  r->cpu = cpu;
  snprintf(r->err, sizeof r->err, "no result line");
  for (const char *line = out; line && *line;) {
    const char *nl = strchr(line, '\n');
    char *l = strndup(line, nl ? (size_t)(nl - line) : strlen(line));
    cJSON *j = l ? cJSON_Parse(l) : NULL;
    free(l);
    const cJSON *ty = cJSON_GetObjectItem(j, "type");
    if (cJSON_IsString(ty) && !strcmp(ty->valuestring, "result")) {
      if (cJSON_IsNumber(cJSON_GetObjectItem(j, "m_lr_over_m0")) &&
          cJSON_IsNumber(cJSON_GetObjectItem(j, "eps_lr")) &&
          cJSON_IsNumber(cJSON_GetObjectItem(j, "p_lr_over_p0")) &&
          cJSON_IsArray(cJSON_GetObjectItem(j, "fragments"))) {
        cJSON_Delete(r->result);
        r->result = j;
        j = NULL;
        r->ok = 1;
        r->err[0] = 0;
      } else {
        snprintf(r->err, sizeof r->err, "result line without M_lr, eps_lr, P_lr or fragments");
      }
    } else if (cJSON_IsString(ty) && !strcmp(ty->valuestring, "error")) {
      const cJSON *m = cJSON_GetObjectItem(j, "message");
      snprintf(r->err, sizeof r->err, "worker error: %.230s",
               cJSON_IsString(m) ? m->valuestring : "?");
    }
    cJSON_Delete(j);
    line = nl ? nl + 1 : NULL;
  }
}

static void store(const acc_bench *b, const task *t, const acc_run *r)
{
  cJSON *c = cJSON_CreateObject();
  cJSON_AddStringToObject(c, "job", t->text);
  cJSON_AddStringToObject(c, "version", b->version);
  cJSON_AddBoolToObject(c, "ok", r->ok);
  cJSON_AddNumberToObject(c, "cpu", r->cpu);
  cJSON_AddStringToObject(c, "err", r->err);
  if (r->result) cJSON_AddItemToObject(c, "result", cJSON_Duplicate(r->result, 1));
  char *s = cJSON_Print(c);
  if (s && spit(t->cache, s) != 0) fprintf(stderr, "accuracy: cannot write %s\n", t->cache);
  free(s);
  cJSON_Delete(c);
}

/* Two job texts ask for the same run: equal but for output.dir (where the run directory
 * goes) and the id (which hashes it), so that runs kept in git (tools/bench/accuracy-runs)
 * count in any checkout. */
static int same_run(const char *a, const char *b)
{
  cJSON *x = cJSON_Parse(a), *y = cJSON_Parse(b);
  cJSON_DeleteItemFromObject(x, "output"), cJSON_DeleteItemFromObject(x, "id");
  cJSON_DeleteItemFromObject(y, "output"), cJSON_DeleteItemFromObject(y, "id");
  int same = x && y && cJSON_Compare(x, y, 1);
  cJSON_Delete(x);
  cJSON_Delete(y);
  return same;
}

/* A cached result of this job text from this worker version; failures are run again. */
static int cached(const acc_bench *b, const task *t, acc_run *r)
{
  char *s = slurp(t->cache);
  cJSON *c = s ? cJSON_Parse(s) : NULL;
  free(s);
  const cJSON *job = cJSON_GetObjectItem(c, "job"), *ver = cJSON_GetObjectItem(c, "version"),
              *res = cJSON_GetObjectItem(c, "result"), *cpu = cJSON_GetObjectItem(c, "cpu");
  int hit = cJSON_IsString(job) && same_run(job->valuestring, t->text) && cJSON_IsString(ver) &&
            !strcmp(ver->valuestring, b->version) && cJSON_IsTrue(cJSON_GetObjectItem(c, "ok")) &&
            cJSON_IsObject(res) && cJSON_IsNumber(cpu);
  if (hit) {
    r->ok = 1;
    r->cpu = cpu->valuedouble;
    r->result = cJSON_Duplicate(res, 1);
    r->err[0] = 0;
  }
  cJSON_Delete(c);
  return hit;
}

static pid_t spawn(const acc_bench *b, const task *t)
{
  pid_t pid = fork();
  if (pid == 0) {
    if (!freopen(t->out, "wb", stdout)) _exit(74);
    char err[4500];
    snprintf(err, sizeof err, "%s.stderr", t->out);
    if (!freopen(err, "wb", stderr)) _exit(74);
    execl(b->worker, b->worker, "run", t->job, "--packings", b->packings, (char *)NULL);
    _exit(127);
  }
  return pid;
}

/* Builds every pile first (one short job per packing, cut by max_wall), so that no timed
 * run pays for building its progenitor. */
static void warm_piles(const acc_bench *b)
{
  for (int e = 0; e < b->nenc; e++) {
    int dup = 0;
    for (int e2 = 0; e2 < e; e2++) dup |= !strcmp(b->enc[e2].packing, b->enc[e].packing);
    if (dup) continue;
    char job[4400], cmd[20000], *text = NULL;
    snprintf(job, sizeof job, "%.4000s/warm_%s.job.json", b->runs, b->enc[e].packing);
    if (asprintf(&text,
                 "{\"id\":\"warm_%s_%g\",\"planet\":{\"name\":\"earth\"},\"encounter\":{\"q\":1.6,"
                 "\"v_inf\":6},\"body\":{\"packing\":\"%s\",\"particle_radius\":%g,\"seed\":1},"
                 "\"material\":{\"preset\":\"phi18\"},\"run\":{\"end_after_periapse\":0.1,"
                 "\"snapshot_every\":0,\"max_wall\":1},\"output\":{\"dir\":\"%s\"}}\n",
                 b->enc[e].packing, b->radius, b->enc[e].packing, b->radius, b->runs) < 0)
      continue;
    int bad = spit(job, text);
    free(text);
    if (bad) continue;
    snprintf(cmd, sizeof cmd, "'%s' run '%s' --packings '%s' > '%s.out' 2>&1", b->worker, job,
             b->packings, job);
    fprintf(stderr, "accuracy: pile %s at r = %g m\n", b->enc[e].packing, b->radius);
    if (system(cmd) == -1) fprintf(stderr, "accuracy: cannot run %s\n", b->worker);
  }
}

/* The order the runs start in: the encounters judged by Welch intervals first, then the
 * disruptions (a session cut short still has whole verdicts); within each, the settings in
 * their order (the references first), the encounters interleaved. */
static task *make_tasks(const acc_bench *b, int *nt)
{
  *nt = b->nenc * b->nset * b->nruns;
  task *ts = calloc((size_t)*nt, sizeof *ts);
  if (!ts) return NULL;
  int n = 0;
  for (int pass = 0; pass < 2; pass++)
    for (int s = 0; s < b->nset; s++)
      for (int k = 0; k < b->nruns; k++)
        for (int e = 0; e < b->nenc; e++) {
          if (b->enc[e].disrupt != pass) continue;
          task *t = &ts[n++];
          t->e = e, t->s = s, t->k = k;
          const char *base = b->runs;
          snprintf(t->job, sizeof t->job, "%.4000s/%s_%s_%d.job.json", base, b->enc[e].name,
                   b->set[s].label, k);
          snprintf(t->out, sizeof t->out, "%.4000s/%s_%s_%d.out", base, b->enc[e].name,
                   b->set[s].label, k);
          snprintf(t->cache, sizeof t->cache, "%.4000s/%s_%s_%d.result.json", base, b->enc[e].name,
                   b->set[s].label, k);
          t->text = acc_job_text(b, e, s, k);
        }
  return ts;
}

/* A converged run with the settled end that reached its cap unsettled went through the
 * very steps of the fixed-end run (the settled test only reads the series rows): the
 * fixed-end run's result is that one, taken over instead of run again (marked so in the
 * cache: "derived_from"). Returns 1 when it did. */
static int derive_fixed(acc_bench *b, const task *t, acc_run *r)
{
  if (b->set[t->s].role != ACC_FIXED) return 0;
  for (int c = 0; c < b->nset; c++) {
    if (b->set[c].role != ACC_CONVERGED || b->set[c].vs != t->s) continue;
    const acc_setting *x = &b->set[c], *y = &b->set[t->s];
    if (x->spc != y->spc || x->K != y->K || x->theta != y->theta || x->f != y->f ||
        x->dep != y->dep)
      return 0;
    const acc_run *src = acc_at(b, t->e, c, t->k);
    const cJSON *ec =
        cJSON_GetObjectItem(cJSON_GetObjectItem(src->result, "settings"), "end_criterion");
    if (!src->ok || !cJSON_IsString(ec) ||
        (strcmp(ec->valuestring, "settled_not_reached_cap") &&
         strcmp(ec->valuestring, "fixed_time_after_periapse")))
      return 0;
    r->ok = 1;
    r->cpu = src->cpu;
    r->err[0] = 0;
    cJSON_Delete(r->result);
    r->result = cJSON_Duplicate(src->result, 1);
    cJSON_AddStringToObject(r->result, "derived_from", x->label);
    store(b, t, r);
    fprintf(stderr, "accuracy: %s/%s/%d taken from %s (it reached the cap unsettled)\n",
            b->enc[t->e].name, y->label, t->k, x->label);
    return 1;
  }
  return 0;
}

/* Starts task t unless it is cached or left out (--only); returns 1 when it started. */
static int start(acc_bench *b, task *t)
{
  acc_run *r = acc_at(b, t->e, t->s, t->k);
  const char *name = b->enc[t->e].name, *label = b->set[t->s].label;
  if (!t->text) {
    snprintf(r->err, sizeof r->err, "out of memory");
    return 0;
  }
  if (cached(b, t, r)) return 0;
  if (derive_fixed(b, t, r)) return 0;
  if (b->no_run) {
    snprintf(r->err, sizeof r->err, "not run (--import, --report: nothing runs)");
    return 0;
  }
  if (b->only && !strstr(name, b->only)) {
    snprintf(r->err, sizeof r->err, "not run (--only %.100s) and not cached", b->only);
    return 0;
  }
  if (spit(t->job, t->text) != 0) {
    snprintf(r->err, sizeof r->err, "cannot write %.200s", t->job);
    return 0;
  }
  /* a run directory of an earlier attempt of this id would resume it: the run cache is
   * the only resume point (a half-run job starts over) */
  cJSON *jj = cJSON_Parse(t->text);
  const cJSON *id = cJSON_GetObjectItem(jj, "id");
  if (cJSON_IsString(id)) {
    char cmd[4600];
    snprintf(cmd, sizeof cmd, "rm -rf '%.4000s/%.200s'", b->runs, id->valuestring);
    if (system(cmd) != 0) fprintf(stderr, "accuracy: cannot clear %s\n", id->valuestring);
  }
  cJSON_Delete(jj);
  t->pid = spawn(b, t);
  fprintf(stderr, "accuracy: %s/%s/%d started\n", name, label, t->k);
  return 1;
}

int acc_run_all(acc_bench *b)
{
  int nt;
  task *ts = make_tasks(b, &nt);
  if (!ts) return -1;
  if (!b->no_run) warm_piles(b);
  int next = 0, running = 0;
  while (next < nt || running > 0) {
    while (running < b->jobs && next < nt) running += start(b, &ts[next++]);
    if (running == 0) continue;
    int status;
    struct rusage ru;
    pid_t pid = wait4(-1, &status, 0, &ru);
    if (pid < 0) {
      if (errno == EINTR) continue;
      break;
    }
    for (int i = 0; i < nt; i++) {
      task *t = &ts[i];
      if (t->pid != pid) continue;
      double cpu = (double)ru.ru_utime.tv_sec + 1e-6 * (double)ru.ru_utime.tv_usec +
                   (double)ru.ru_stime.tv_sec + 1e-6 * (double)ru.ru_stime.tv_usec;
      acc_run *r = acc_at(b, t->e, t->s, t->k);
      char *out = slurp(t->out);
      parse(out ? out : "", cpu, r);
      free(out);
      store(b, t, r);
      t->pid = 0;
      running--;
      fprintf(stderr, "accuracy: %s/%s/%d %s (%.1f s cpu)%s%s\n", b->enc[t->e].name,
              b->set[t->s].label, t->k, r->ok ? "done" : "FAILED", cpu, r->ok ? "" : ": ", r->err);
    }
  }
  for (int i = 0; i < nt; i++) free(ts[i].text);
  free(ts);
  return 0;
}

/* ---- runs made elsewhere (the Slurm backend): matched by content, not by id ---- */

static double jnum(const cJSON *j, const char *g, const char *k, double def)
{
  const cJSON *v = cJSON_GetObjectItem(cJSON_GetObjectItem(j, g), k);
  return cJSON_IsNumber(v) ? v->valuedouble : def;
}

static const char *jstr(const cJSON *j, const char *g, const char *k, const char *def)
{
  const cJSON *v = cJSON_GetObjectItem(cJSON_GetObjectItem(j, g), k);
  return cJSON_IsString(v) ? v->valuestring : def;
}

/* What identifies a run of this benchmark in a job: every field acc_job_text varies. */
static void run_key(const cJSON *j, char *key, size_t len)
{
  snprintf(key, len, "%.9g|%.9g|%s|%.9g|%.9g|%.9g|%.9g|%.9g|%.9g|%.9g|%.9g|%s",
           jnum(j, "encounter", "q", NAN), jnum(j, "encounter", "v_inf", NAN),
           jstr(j, "body", "packing", "?"), jnum(j, "body", "particle_radius", NAN),
           jnum(j, "body", "perturb_m", 0), jnum(j, "numerics", "steps_per_contact", NAN),
           jnum(j, "numerics", "theta", NAN), jnum(j, "numerics", "gravity_every", NAN),
           jnum(j, "numerics", "approach_f", NAN), jnum(j, "numerics", "departure_f", NAN),
           jnum(j, "run", "end_after_periapse", NAN), jstr(j, "run", "end", "?"));
}

/* "physics N" of a --version line or "physics.N" of a result's engine_version. */
static int physics_of(const char *v)
{
  const char *p = v ? strstr(v, "physics") : NULL;
  return p ? atoi(p + 8) : -1;
}

int acc_import(acc_bench *b, const char *dir)
{
  int nt, got = 0, seen = 0;
  task *ts = make_tasks(b, &nt);
  if (!ts) return -1;
  char(*keys)[512] = calloc((size_t)nt, sizeof *keys);
  for (int i = 0; i < nt && keys; i++) {
    cJSON *j = ts[i].text ? cJSON_Parse(ts[i].text) : NULL;
    run_key(j, keys[i], sizeof keys[i]);
    cJSON_Delete(j);
  }
  DIR *d = keys ? opendir(dir) : NULL;
  for (struct dirent *de; d && (de = readdir(d));) {
    if (de->d_name[0] == '.') continue;
    char jp[4400], rp[4400];
    snprintf(jp, sizeof jp, "%.4000s/%.300s/job.json", dir, de->d_name);
    snprintf(rp, sizeof rp, "%.4000s/%.300s/result.json", dir, de->d_name);
    char *jt = slurp(jp), *rt = slurp(rp);
    cJSON *j = jt ? cJSON_Parse(jt) : NULL, *r = rt ? cJSON_Parse(rt) : NULL;
    free(jt), free(rt);
    if (j && r) {
      seen++;
      char key[512];
      run_key(j, key, sizeof key);
      const cJSON *ev = cJSON_GetObjectItem(r, "engine_version");
      int phys = physics_of(cJSON_IsString(ev) ? ev->valuestring : NULL);
      for (int i = 0; i < nt; i++) {
        if (strcmp(key, keys[i]) != 0) continue;
        if (phys != physics_of(b->version)) {
          fprintf(stderr, "accuracy: %s: physics %d, this worker's %d: not imported\n", rp, phys,
                  physics_of(b->version));
          break;
        }
        acc_run run = {.ok = 1, .cpu = NAN, .result = r};
        /* the CPU of a cluster task is not known here: the result's wall time stands in */
        run.cpu = jnum(r, "settings", "cpu_s", NAN);
        if (!isfinite(run.cpu)) run.cpu = cJSON_GetNumberValue(cJSON_GetObjectItem(r, "wall_s"));
        store(b, &ts[i], &run);
        got++;
        break;
      }
    }
    cJSON_Delete(j);
    cJSON_Delete(r);
  }
  if (d) closedir(d);
  fprintf(stderr, "accuracy: imported %d of %d runs (%d results in %s)\n", got, nt, seen, dir);
  for (int i = 0; i < nt; i++) free(ts[i].text);
  free(ts);
  free(keys);
  return 0;
}
