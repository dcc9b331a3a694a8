/* tools/bench.sh accuracy: run time versus error of the numerical settings (docs/design.md 3.7).
 *
 * A fixed set of encounters covering the three outcome classes (RCP, phi = 18 deg
 * material, Earth: (V_inf, q) = (2 km/s, 1.3 R_E) disruption, (6, 1.6) shedding,
 * (10, 1.9) deformation, plus HCP at (6, 1.6) in the full mode) at reduced N, each run
 * through rubble-worker with the paper-faithful reference settings (h = t_c/50, gravity
 * every step at theta = 0.3, full SSDEM from 10 d_limit, fixed end) and with candidate
 * settings. The reference's own chaotic spread comes from more reference runs: a
 * different pile seed, and round-off draws, a displacement of particle id 0 by
 * body.perturb_m = 1e-12 m (and -1e-12, +-2e-12 m in --full: one draw is a poor estimate
 * of a distribution's width).
 * Error of a candidate per encounter: |d M_lr/M0|, |d eps_lr|, |d P_lr/P0| against the
 * reference and whether the outcome class is one no reference variant reached. Tolerance
 * per quantity and encounter:
 * 0.02 or the reference spread there, whichever is larger (the table says which).
 * One run against one run cannot tell a candidate's error from chaos: two reference runs
 * 1e-12 m apart differ by the spread, and a run from an exact candidate is a further draw
 * that lands outside the largest of five earlier ones with probability 1/6 per quantity.
 * So --full also runs ensembles: the control (the reference's own settings, five fresh
 * round-off draws) and the fast combinations, five runs each; an ensemble's error is the
 * difference of its mean from the mean of the reference's five runs (its bias), against
 * the same tolerance. The control shows the test passes exact settings; one-run results
 * are still tabled beside it.
 * Cost: CPU time of the worker process (user + sys from wait4: the machine is shared,
 * so wall time would count other people's work), summed over the encounters.
 *
 * Output: a table on stdout and in OUT/accuracy.md, OUT/accuracy.csv, OUT/accuracy.png
 * (cost against error, tolerance drawn), and the last line
 *   bench accuracy speedup=... max_err_mlr=... max_err_eps=... max_err_p=... within_tolerance=yes|no
 * for the cheapest candidate inside the tolerance on every encounter (speedup = reference
 * cost / its cost); when none is inside, the candidate with the smallest worst error
 * relative to its tolerance, and within_tolerance=no.
 * Results are cached per job in OUT/runs/NAME.result.json next to the job file, so an
 * interrupted benchmark resumes; a run whose job text changed is run again.
 *
 * --large: the four encounters at particle radius 110 m (N ~ 470, twice the full mode's, where
 * the tree's share of the reference step is larger), the reference and its four draws (no
 * second seed: time), and the ensembles of the defaults and of the same at t_c/20.
 * usage: accuracy_driver WORKER [--quick|--full|--large|--smoke] [--out DIR] [-j N]
 *                        [--radius M] [--end H] [--packings DIR] [--only ENCOUNTER] [--runs N]
 * --runs N (--large only, 2-10, default 5): runs per ensemble and of the reference (itself
 * and N - 1 round-off draws), to halve the noise on a bias at the tolerance's edge.
 * --only runs the encounters whose name contains the text (the rest from the cache, or
 * marked not run): a long benchmark in pieces on a shared machine.
 */
#define _GNU_SOURCE
#include <cjson/cJSON.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <stdint.h>
#include <unistd.h>
#ifdef HAVE_CAIRO
#include <cairo.h>
#endif
#include "engine.h"
#include "eng_pack.h"

/* a cached run counts only for the physics and piles it was computed with */
#define CACHE_VERSION "physics " ENG_PHYSICS_VERSION ", pile " ENG_PILE_VERSION

typedef struct enc {
  const char *name, *packing;
  double v_inf, q; /* km/s, R_E */
} enc;

typedef struct setting {
  char label[64];
  int spc; /* steps per contact: h = t_c/spc */
  int K;   /* gravity every K steps */
  double theta;
  double f;    /* approach_fraction, 0 = off */
  double dep;  /* departure_f, 0 = off */
  int settled; /* run.end = "settled" */
  int role;    /* ROLE_* */
  double pert; /* body.perturb_m, m (0: none) */
  int parent;  /* ROLE_DRAW: the setting it is a draw of */
  int ndraw;   /* runs of an ensemble: itself and its draws (1: no ensemble) */
} setting;

/* A chaotic outcome is a random variable: one run of a candidate against one run of the
 * reference differs by the chaotic spread even when the settings are exact. An ensemble
 * candidate is therefore also run as round-off draws (perturb_m), and its ensemble mean
 * is compared with the mean of the reference's draws; the control is the reference's own
 * settings with draws the reference does not use, which must come out inside. */
enum { ROLE_CAND, ROLE_REF, ROLE_SEED, ROLE_PERT, ROLE_DRAW, ROLE_CONTROL };

typedef struct res {
  int ok;
  double m, eps, p, cpu, wall;
  char cls[32];
  char err[256];
} res;

static enc ENCS[] = {
    {"disrupt_v2_q1.3", "rcp", 2, 1.3},
    {"shed_v6_q1.6", "rcp", 6, 1.6},
    {"deform_v10_q1.9", "rcp", 10, 1.9},
    {"hcp_v6_q1.6", "hcp", 6, 1.6},
};

static setting *SETS;
static int NSETS;
static int NDRAW = 4; /* round-off draws per ensemble and of the reference (--runs N: N - 1) */

static void add(const char *label, int spc, int K, double theta, double f, int settled, int role)
{
  SETS = realloc(SETS, (size_t)(NSETS + 1) * sizeof *SETS);
  setting *s = &SETS[NSETS++];
  snprintf(s->label, sizeof s->label, "%s", label);
  s->spc = spc;
  s->K = K;
  s->theta = theta;
  s->f = f;
  s->dep = 0;
  s->settled = settled;
  s->role = role;
  s->pert = 0;
  s->parent = -1;
  s->ndraw = 1;
}

/* the round-off draws, m: the reference uses the first four (--full), the control the rest */
static const double PERTS[] = {1e-12, -1e-12, 2e-12, -2e-12, 3e-12, -3e-12, 4e-12, -4e-12, 5e-12};

/* Adds draws of setting base: perturb_m = PERTS[first .. first + n - 1]. */
static void add_draws(int base, int first, int n)
{
  SETS[base].ndraw = n + 1;
  for (int k = 0; k < n; k++) {
    setting d = SETS[base];
    snprintf(d.label, sizeof d.label, "%.50s_d%d", SETS[base].label, k + 2);
    d.role = ROLE_DRAW;
    d.pert = PERTS[first + k];
    d.parent = base;
    d.ndraw = 1;
    SETS = realloc(SETS, (size_t)(NSETS + 1) * sizeof *SETS);
    SETS[NSETS++] = d;
  }
}

/* The ensembles (--full): the control (the reference's settings with five draws it does not
 * use: its first run is perturbed too, so that it is not the reference itself) and the
 * fast combinations, each as five runs, itself and four round-off draws. */
static void ensembles(void)
{
  add("control", 50, 1, 0.3, 0, 0, ROLE_CONTROL);
  SETS[NSETS - 1].pert = PERTS[4];
  add_draws(NSETS - 1, 5, 4);
  static const struct {
    const char *l;
    int n, K;
    double th, f, dep;
  } E[] = {
      {"n30_K10_th0.5_f0.01_set", 30, 10, 0.5, 0.01, 0},
      {"n30_K20_th0.7_f0.01_set", 30, 20, 0.7, 0.01, 0},
      {"n30_K10_th0.7_f0.01_set", 30, 10, 0.7, 0.01, 0},
      {"n20_K10_th0.5_f0.01_set", 20, 10, 0.5, 0.01, 0},
      {"n20_K20_th0.7_f0.01_set", 20, 20, 0.7, 0.01, 0},
      {"n20_K20_th0.7_f0.03_set", 20, 20, 0.7, 0.03, 0},
      {"n20_K50_th0.7_f0.03_set", 20, 50, 0.7, 0.03, 0},
      {"n30_K20_th0.7_f0.01_dep0.01_set", 30, 20, 0.7, 0.01, 0.01},
  };
  for (size_t i = 0; i < sizeof E / sizeof E[0]; i++) {
    int found = -1;
    for (int s = 0; s < NSETS; s++)
      if (!strcmp(SETS[s].label, E[i].l)) found = s;
    if (found < 0) {
      add(E[i].l, E[i].n, E[i].K, E[i].th, E[i].f, 1, ROLE_CAND);
      found = NSETS - 1;
      SETS[found].dep = E[i].dep;
    }
    add_draws(found, 0, 4);
  }
}

/* The setting matrix: the reference and its spread; each knob swept alone from the
 * reference (what it costs on its own); then combinations towards the defaults. */
static void matrix(int mode)
{
  add("reference", 50, 1, 0.3, 0, 0, ROLE_REF);
  if (mode != 3) add("ref_seed2", 50, 1, 0.3, 0, 0, ROLE_SEED); /* --large: no second seed (time) */
  /* the round-off draws on particle id 0; a chaotic outcome's spread needs more than one
   * (--full, --large: +-1e-12 m, +-2e-12 m) */
  for (int k = 0; k < (mode >= 2 ? NDRAW : 1); k++) {
    char lb[32];
    snprintf(lb, sizeof lb, k ? "ref_perturb%d" : "ref_perturb", k + 1);
    add(lb, 50, 1, 0.3, 0, 0, ROLE_PERT);
    SETS[NSETS - 1].pert = PERTS[k];
  }
  if (mode == 3) { /* large: the defaults, the same at t_c/20 and at K 10, as ensembles */
    add("n30_K20_th0.7_f0.01_set", 30, 20, 0.7, 0.01, 1, ROLE_CAND);
    add_draws(NSETS - 1, 0, NDRAW);
    add("n20_K20_th0.7_f0.01_set", 20, 20, 0.7, 0.01, 1, ROLE_CAND);
    add_draws(NSETS - 1, 0, NDRAW);
    add("n30_K10_th0.7_f0.01_set", 30, 10, 0.7, 0.01, 1, ROLE_CAND);
    add_draws(NSETS - 1, 0, NDRAW);
    add("n30_K20_th0.7_f0.01_dep0.01_set", 30, 20, 0.7, 0.01, 1, ROLE_CAND); /* + departure */
    SETS[NSETS - 1].dep = 0.01;
    add_draws(NSETS - 1, 0, NDRAW);
    return;
  }
  if (mode == 0) { /* smoke: proves the plumbing only */
    add("n20_K10_th0.7", 20, 10, 0.7, 0, 0, ROLE_CAND);
    return;
  }
  char b[64];
  const int ns[] = {20, 30};
  const int Ks[] = {2, 5, 10, 20, 50};
  const double ths[] = {0.5, 0.7};
  const double fs[] = {0.001, 0.003, 0.01, 0.03};
  if (mode == 2) {
    /* the combinations (the candidates for the defaults) run before the single-knob
     * sweeps, so that a benchmark cut short still answers the question */
    for (int i = 0; i < 2; i++) {
      snprintf(b, sizeof b, "n%d", ns[i]);
      add(b, ns[i], 1, 0.3, 0, 0, ROLE_CAND);
    }
    add("n30_th0.5", 30, 1, 0.5, 0, 0, ROLE_CAND); /* an earlier default */
    add("n30_th0.5_set", 30, 1, 0.5, 0, 1, ROLE_CAND);
    add("n30_th0.7_set", 30, 1, 0.7, 0, 1, ROLE_CAND);
    add("n30_K2_th0.5_set", 30, 2, 0.5, 0, 1, ROLE_CAND);
    add("n30_K5_th0.5_f0.003_set", 30, 5, 0.5, 0.003, 1, ROLE_CAND);
    add("n30_K5_th0.5_f0.01_set", 30, 5, 0.5, 0.01, 1,
        ROLE_CAND); /* examples/job-paper-shedding-fast.json's */
    add("n30_K10_th0.5_f0.01_set", 30, 10, 0.5, 0.01, 1, ROLE_CAND);
    add("n30_K20_th0.7_f0.01_set", 30, 20, 0.7, 0.01, 1, ROLE_CAND); /* the defaults now */
    add("n20_K10_th0.5_f0.01_set", 20, 10, 0.5, 0.01, 1, ROLE_CAND);
    add("n20_K50_th0.7_f0.03_set", 20, 50, 0.7, 0.03, 1, ROLE_CAND);
    add("settled", 50, 1, 0.3, 0, 1, ROLE_CAND);
    ensembles();
    for (int i = 0; i < 5; i++) {
      snprintf(b, sizeof b, "K%d", Ks[i]);
      add(b, 50, Ks[i], 0.3, 0, 0, ROLE_CAND);
    }
    for (int i = 0; i < 2; i++) {
      snprintf(b, sizeof b, "theta%.1f", ths[i]);
      add(b, 50, 1, ths[i], 0, 0, ROLE_CAND);
    }
    for (int i = 0; i < 4; i++) {
      snprintf(b, sizeof b, "f%g", fs[i]);
      add(b, 50, 1, 0.3, fs[i], 0, ROLE_CAND);
    }
  } else { /* quick */
    add("n30", 30, 1, 0.3, 0, 0, ROLE_CAND);
    add("K10", 50, 10, 0.3, 0, 0, ROLE_CAND);
    add("theta0.7", 50, 1, 0.7, 0, 0, ROLE_CAND);
    add("f0.01", 50, 1, 0.3, 0.01, 0, ROLE_CAND);
    add("settled", 50, 1, 0.3, 0, 1, ROLE_CAND);
    add("n30_K10_th0.5_f0.01_set", 30, 10, 0.5, 0.01, 1, ROLE_CAND);
  }
}

static char *job_text(const enc *e, const setting *s, double radius, double end_h, const char *dir)
{
  char *t = NULL;
  int seed = s->role == ROLE_SEED ? 2 : 1;
  /* the references and the control (and its draws) name the reference computation */
  int refnum =
      s->role != ROLE_CAND && (s->role != ROLE_DRAW || SETS[s->parent].role == ROLE_CONTROL);
  char body[256], num[256], run[256], pert[64] = "";
  if (s->pert != 0) snprintf(pert, sizeof pert, ",\"perturb_m\":%g", s->pert);
  snprintf(body, sizeof body, "{\"packing\":\"%s\",\"particle_radius\":%g,\"seed\":%d%s}",
           e->packing, radius, seed, pert);
  /* a candidate names every knob (defaults change); the reference fixes them itself */
  char fa[64] = "";
  if (!refnum) snprintf(fa, sizeof fa, ",\"approach_f\":%g,\"departure_f\":%g", s->f, s->dep);
  snprintf(num, sizeof num,
           "{\"steps_per_contact\":%d,\"theta\":%g,\"gravity\":\"tree\",\"gravity_every\":%d%s%s}",
           s->spc, s->theta, s->K, refnum ? ",\"accuracy\":\"reference\"" : "", fa);
  snprintf(run, sizeof run, "{\"end_after_periapse\":%g,\"snapshot_every\":0%s}", end_h,
           s->settled ? ",\"end\":\"settled\""
                      : ",\"end\":\"fixed\""); /* explicit: defaults change */
  char *core = NULL;
  if (asprintf(&core,
               "\"planet\":{\"name\":\"earth\"},"
               "\"encounter\":{\"q\":%g,\"v_inf\":%g},\"body\":%s,"
               "\"material\":{\"preset\":\"phi18\"},\"numerics\":%s,\"run\":%s,"
               "\"output\":{\"dir\":\"%s\"}}\n",
               e->q, e->v_inf, body, num, run, dir) < 0)
    return NULL;
  /* the id carries a hash of the job, so that a changed job never resumes an old
   * checkpoint of the same name */
  uint64_t hsh = 1469598103934665603ull;
  for (const char *c = core; *c; c++) hsh = (hsh ^ (unsigned char)*c) * 1099511628211ull;
  if (asprintf(&t, "{\"id\":\"acc_%s_%s_%08llx\",%s", e->name, s->label,
               (unsigned long long)(hsh & 0xffffffffu), core) < 0)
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
  char *b = malloc((size_t)n + 1);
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

/* Parses the worker's stdout (protocol lines) plus our cpu line into r. */
static void parse(const char *out, double cpu, res *r)
{
  memset(r, 0, sizeof *r);
  r->cpu = cpu;
  snprintf(r->err, sizeof r->err, "no result line");
  const char *line = out;
  while (line && *line) {
    const char *nl = strchr(line, '\n');
    size_t len = nl ? (size_t)(nl - line) : strlen(line);
    char *l = strndup(line, len);
    cJSON *j = cJSON_Parse(l);
    free(l);
    const cJSON *ty = j ? cJSON_GetObjectItem(j, "type") : NULL;
    if (cJSON_IsString(ty) && strcmp(ty->valuestring, "result") == 0) {
      const cJSON *m = cJSON_GetObjectItem(j, "m_lr_over_m0"),
                  *e = cJSON_GetObjectItem(j, "eps_lr"),
                  *p = cJSON_GetObjectItem(j, "p_lr_over_p0"),
                  *c = cJSON_GetObjectItem(j, "outcome_class"),
                  *w = cJSON_GetObjectItem(j, "wall_s");
      if (cJSON_IsNumber(m) && cJSON_IsNumber(e) && cJSON_IsNumber(p) && cJSON_IsString(c)) {
        r->ok = 1;
        r->m = m->valuedouble;
        r->eps = e->valuedouble;
        r->p = p->valuedouble;
        r->wall = cJSON_IsNumber(w) ? w->valuedouble : NAN;
        snprintf(r->cls, sizeof r->cls, "%s", c->valuestring);
        r->err[0] = 0;
      } else {
        snprintf(r->err, sizeof r->err,
                 "result line without m_lr_over_m0/eps_lr/p_lr_over_p0/outcome_class");
      }
    } else if (cJSON_IsString(ty) && strcmp(ty->valuestring, "error") == 0) {
      const cJSON *msg = cJSON_GetObjectItem(j, "message");
      snprintf(r->err, sizeof r->err, "worker error: %.230s",
               cJSON_IsString(msg) ? msg->valuestring : "?");
    }
    cJSON_Delete(j);
    line = nl ? nl + 1 : NULL;
  }
}

typedef struct task {
  int e, s;
  char job[4096], out[4096], cache[4096];
  char *text;
  pid_t pid;
} task;

static const char *WORKER, *PACKINGS, *RUNS, *ONLY;

static pid_t spawn(task *t)
{
  pid_t pid = fork();
  if (pid == 0) {
    FILE *o = freopen(t->out, "wb", stdout);
    if (!o) _exit(74);
    char err[4200];
    snprintf(err, sizeof err, "%s.stderr", t->out);
    if (!freopen(err, "wb", stderr)) _exit(74);
    execl(WORKER, WORKER, "run", t->job, "--packings", PACKINGS, (char *)NULL);
    _exit(127);
  }
  return pid;
}

static void finish_task(task *t, double cpu, res *r)
{
  char *out = slurp(t->out);
  parse(out ? out : "", cpu, r);
  free(out);
  cJSON *c = cJSON_CreateObject();
  cJSON_AddStringToObject(c, "job", t->text);
  cJSON_AddStringToObject(c, "version", CACHE_VERSION);
  cJSON_AddBoolToObject(c, "ok", r->ok);
  cJSON_AddNumberToObject(c, "m", r->m);
  cJSON_AddNumberToObject(c, "eps", r->eps);
  cJSON_AddNumberToObject(c, "p", r->p);
  cJSON_AddNumberToObject(c, "cpu", r->cpu);
  cJSON_AddNumberToObject(c, "wall", isfinite(r->wall) ? r->wall : -1);
  cJSON_AddStringToObject(c, "cls", r->cls);
  cJSON_AddStringToObject(c, "err", r->err);
  char *s = cJSON_Print(c);
  if (s) spit(t->cache, s);
  free(s);
  cJSON_Delete(c);
}

static int cached(task *t, res *r)
{
  char *s = slurp(t->cache);
  if (!s) return 0;
  cJSON *c = cJSON_Parse(s);
  free(s);
  const cJSON *job = c ? cJSON_GetObjectItem(c, "job") : NULL;
  const cJSON *ver = c ? cJSON_GetObjectItem(c, "version") : NULL;
  int hit = cJSON_IsString(job) && strcmp(job->valuestring, t->text) == 0 && cJSON_IsString(ver) &&
            strcmp(ver->valuestring, CACHE_VERSION) == 0 &&
            cJSON_IsTrue(cJSON_GetObjectItem(c, "ok"));
  if (hit) {
    memset(r, 0, sizeof *r);
    r->ok = 1;
    r->m = cJSON_GetObjectItem(c, "m")->valuedouble;
    r->eps = cJSON_GetObjectItem(c, "eps")->valuedouble;
    r->p = cJSON_GetObjectItem(c, "p")->valuedouble;
    r->cpu = cJSON_GetObjectItem(c, "cpu")->valuedouble;
    r->wall = cJSON_GetObjectItem(c, "wall")->valuedouble;
    snprintf(r->cls, sizeof r->cls, "%s", cJSON_GetObjectItem(c, "cls")->valuestring);
  }
  cJSON_Delete(c);
  return hit;
}

static void run_all(task *tasks, int nt, res *R, int jobs)
{
  int next = 0, running = 0, done = 0;
  while (done < nt) {
    while (running < jobs && next < nt) {
      task *t = &tasks[next];
      if (cached(t, &R[t->e * NSETS + t->s])) {
        fprintf(stderr, "accuracy: %s/%s cached\n", ENCS[t->e].name, SETS[t->s].label);
        next++;
        done++;
        continue;
      }
      if (ONLY && !strstr(ENCS[t->e].name, ONLY)) {
        res *r = &R[t->e * NSETS + t->s];
        memset(r, 0, sizeof *r);
        snprintf(r->err, sizeof r->err, "not run (--only %.100s) and not cached", ONLY);
        next++;
        done++;
        continue;
      }
      if (spit(t->job, t->text) != 0) {
        res *r = &R[t->e * NSETS + t->s];
        memset(r, 0, sizeof *r);
        snprintf(r->err, sizeof r->err, "cannot write %.200s", t->job);
        next++;
        done++;
        continue;
      }
      {
        cJSON *jj = cJSON_Parse(t->text);
        const cJSON *id = jj ? cJSON_GetObjectItem(jj, "id") : NULL;
        if (cJSON_IsString(id)) {
          char cmd[4400];
          snprintf(cmd, sizeof cmd, "rm -rf '%.1800s/%.200s'", RUNS, id->valuestring);
          if (system(cmd) != 0) fprintf(stderr, "accuracy: cannot clear %s\n", id->valuestring);
        }
        cJSON_Delete(jj);
      }
      t->pid = spawn(t);
      fprintf(stderr, "accuracy: %s/%s started\n", ENCS[t->e].name, SETS[t->s].label);
      next++;
      running++;
    }
    if (running == 0) continue;
    int status;
    struct rusage ru;
    pid_t pid = wait4(-1, &status, 0, &ru);
    if (pid < 0) {
      if (errno == EINTR) continue;
      break;
    }
    for (int k = 0; k < nt; k++)
      if (tasks[k].pid == pid) {
        double cpu = (double)ru.ru_utime.tv_sec + 1e-6 * (double)ru.ru_utime.tv_usec +
                     (double)ru.ru_stime.tv_sec + 1e-6 * (double)ru.ru_stime.tv_usec;
        res *r = &R[tasks[k].e * NSETS + tasks[k].s];
        finish_task(&tasks[k], cpu, r);
        tasks[k].pid = 0;
        fprintf(stderr, "accuracy: %s/%s %s (%.1f s cpu)%s%s\n", ENCS[tasks[k].e].name,
                SETS[tasks[k].s].label, r->ok ? "done" : "FAILED", cpu, r->ok ? "" : ": ", r->err);
        running--;
        done++;
      }
  }
}

typedef struct score {
  /* one run (the setting's first) against the reference run */
  double cost, err[3], rel; /* rel: worst error / tolerance over encounters and quantities */
  int complete, cls_bad;
  /* ensembles: the mean of the setting's runs against the mean of the reference's
   * (the reference and its round-off draws; the other pile seed is a different body) */
  int ens, ecomplete, ecls_bad, single_in, worst_e, worst_q; /* worst_*: where erel is */
  double ecost, bias[3], erel, espread[3];
} score;

static int inside1(const score *c) { return c->complete && c->rel <= 1 && !c->cls_bad; }
static int inside_ens(const score *c)
{
  return c->ens && c->ecomplete && c->erel <= 1 && !c->ecls_bad;
}
static int is_variant(int s) { return SETS[s].role == ROLE_SEED || SETS[s].role == ROLE_PERT; }
static int is_ref_draw(int s) { return SETS[s].role == ROLE_REF || SETS[s].role == ROLE_PERT; }
/* whether setting v is one of the runs of ensemble base: base itself or one of its draws */
static int run_of(int v, int base)
{
  return v == base || (SETS[v].role == ROLE_DRAW && SETS[v].parent == base);
}
static double qty(const res *r, int q) { return q == 0 ? r->m : q == 1 ? r->eps : r->p; }

/* the class must be one the reference or its variants (seed, round-off) reached: where
 * they disagree, the class is inside the chaotic spread */
static int class_seen(int e, const res *R, const char *cls)
{
  for (int v = 0; v < NSETS; v++)
    if ((v == 0 || is_variant(v)) && R[e * NSETS + v].ok && !strcmp(cls, R[e * NSETS + v].cls))
      return 1;
  return 0;
}

/* tolerances: 0.02 or the reference spread (the largest difference of a variant from the
 * reference run), per encounter and quantity; returns whether every reference ran */
static int tolerances(int nenc, const res *R, double tol[][3], double spread[][3], double *ref_cost)
{
  int ok = 1;
  *ref_cost = 0;
  for (int e = 0; e < nenc; e++) {
    const res *r0 = &R[e * NSETS + 0];
    ok &= r0->ok;
    *ref_cost += r0->cpu;
    for (int q = 0; q < 3; q++) {
      spread[e][q] = 0;
      for (int s = 1; s < NSETS; s++) {
        const res *r = &R[e * NSETS + s];
        if (is_variant(s) && r->ok && r0->ok)
          spread[e][q] = fmax(spread[e][q], fabs(qty(r, q) - qty(r0, q)));
      }
      tol[e][q] = fmax(0.02, spread[e][q]);
    }
  }
  return ok;
}

static void score_one(int s, int nenc, const res *R, double tol[][3], int ref_ok, score *o)
{
  o->complete = ref_ok;
  for (int e = 0; e < nenc; e++) {
    const res *r = &R[e * NSETS + s], *r0 = &R[e * NSETS + 0];
    if (!r->ok || !r0->ok) {
      o->complete = 0;
      continue;
    }
    o->cost += r->cpu;
    for (int q = 0; q < 3; q++) {
      double d = fabs(qty(r, q) - qty(r0, q));
      o->err[q] = fmax(o->err[q], d);
      o->rel = fmax(o->rel, d / tol[e][q]);
    }
    o->cls_bad += !class_seen(e, R, r->cls);
  }
}

/* mean over the runs of setting base (itself and its draws), or over the reference's draws
 * (base < 0); returns the count of runs, 0 when one failed */
static int ens_mean(int base, int e, const res *R, double mean[3], double lo[3], double hi[3],
                    double *cpu)
{
  int n = 0;
  for (int q = 0; q < 3; q++) mean[q] = 0, lo[q] = INFINITY, hi[q] = -INFINITY;
  *cpu = 0;
  for (int s = 0; s < NSETS; s++) {
    int mine = base < 0 ? is_ref_draw(s) : run_of(s, base);
    if (!mine) continue;
    const res *r = &R[e * NSETS + s];
    if (!r->ok) return 0;
    for (int q = 0; q < 3; q++) {
      mean[q] += qty(r, q);
      lo[q] = fmin(lo[q], qty(r, q));
      hi[q] = fmax(hi[q], qty(r, q));
    }
    *cpu += r->cpu;
    n++;
  }
  for (int q = 0; q < 3 && n; q++) mean[q] /= n;
  *cpu /= n ? n : 1;
  return n;
}

static void score_ensemble(int s, int nenc, const res *R, double tol[][3], score *o)
{
  o->ens = 1;
  o->ecomplete = 1;
  for (int e = 0; e < nenc; e++) {
    double mc[3], mr[3], lo[3], hi[3], lr[3], hr[3], cpu, rcpu;
    if (!ens_mean(s, e, R, mc, lo, hi, &cpu) || !ens_mean(-1, e, R, mr, lr, hr, &rcpu)) {
      o->ecomplete = 0;
      continue;
    }
    o->ecost += cpu;
    for (int q = 0; q < 3; q++) {
      double d = fabs(mc[q] - mr[q]);
      o->bias[q] = fmax(o->bias[q], d);
      if (d / tol[e][q] > o->erel) o->erel = d / tol[e][q], o->worst_e = e, o->worst_q = q;
      o->espread[q] = fmax(o->espread[q], hi[q] - lo[q]);
    }
    for (int v = 0; v < NSETS; v++)
      if (run_of(v, s)) {
        const res *r = &R[e * NSETS + v];
        o->ecls_bad += !class_seen(e, R, r->cls);
      }
  }
}

/* the mean cost of the reference's draws, what an ensemble's cost is set against */
static double ref_draw_cost(int nenc, const res *R)
{
  double c = 0, m[3], lo[3], hi[3], cpu;
  for (int e = 0; e < nenc; e++)
    if (ens_mean(-1, e, R, m, lo, hi, &cpu)) c += cpu;
  return c;
}

#ifdef HAVE_CAIRO
/* whether the plot shows setting s as one run (en = 0) or as its ensemble's mean (en = 1) */
static int shown(const score *sc, int s, int en)
{
  return en ? sc[s].ens && sc[s].ecomplete : sc[s].complete && SETS[s].role == ROLE_CAND;
}

/* one point per setting: circles for one run, squares for an ensemble's mean */
static void plot(const char *path, const score *sc, double ref_cost)
{
  const int W = 900, H = 600, L = 80, B = 60, T = 30, Rm = 200;
  cairo_surface_t *surf = cairo_image_surface_create(CAIRO_FORMAT_RGB24, W, H);
  cairo_t *cr = cairo_create(surf);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  /* the error axis is the worst error over encounters and quantities in units of its
   * tolerance (0.02 or the reference spread there): inside the tolerance is below 1 */
  double cmin = INFINITY, cmax = 0, emin = 0.1, emax = 2;
  for (int s = 0; s < NSETS; s++)
    for (int en = 0; en < 2; en++) {
      if (!shown(sc, s, en)) continue;
      double c = en ? sc[s].ecost : sc[s].cost, e = en ? sc[s].erel : sc[s].rel;
      cmin = fmin(cmin, c);
      cmax = fmax(cmax, c);
      if (e > 0) emin = fmin(emin, e);
      emax = fmax(emax, e);
    }
  cmax = fmax(cmax, ref_cost);
  if (!isfinite(cmin)) cmin = ref_cost / 10;
  double lx0 = log10(cmin) - 0.2, lx1 = log10(cmax) + 0.2, ly0 = log10(emin) - 0.2,
         ly1 = log10(emax) + 0.2;
#define PX(c) (L + (log10(c) - lx0) / (lx1 - lx0) * (W - L - Rm))
#define PY(e) (H - B - (log10(e) - ly0) / (ly1 - ly0) * (H - B - T))
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 1);
  cairo_rectangle(cr, L, T, W - L - Rm, H - B - T);
  cairo_stroke(cr);
  cairo_select_font_face(cr, "sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, 12);
  for (int d = (int)floor(lx0); d <= (int)ceil(lx1); d++) {
    if (d < lx0 || d > lx1) continue;
    char b[32];
    snprintf(b, sizeof b, "1e%d", d);
    cairo_move_to(cr, PX(pow(10, d)) - 10, H - B + 18);
    cairo_show_text(cr, b);
  }
  for (int d = (int)floor(ly0); d <= (int)ceil(ly1); d++) {
    if (d < ly0 || d > ly1) continue;
    char b[32];
    snprintf(b, sizeof b, "1e%d", d);
    cairo_move_to(cr, L - 40, PY(pow(10, d)) + 4);
    cairo_show_text(cr, b);
  }
  cairo_move_to(cr, L + 150, H - 15);
  cairo_show_text(cr, "worker CPU time over the encounter set, s (log)");
  cairo_move_to(cr, 10, T - 10);
  cairo_show_text(
      cr,
      "worst |error| / tolerance of M_lr/M0, eps_lr, P_lr/P0 (log); o one run, [] ensemble mean");
  /* the tolerance */
  cairo_set_source_rgb(cr, 0.8, 0, 0);
  double dash[] = {6, 4};
  cairo_set_dash(cr, dash, 2, 0);
  cairo_move_to(cr, L, PY(1.0));
  cairo_line_to(cr, W - Rm, PY(1.0));
  cairo_stroke(cr);
  cairo_move_to(cr, W - Rm + 5, PY(1.0) + 4);
  cairo_show_text(cr, "tolerance: 0.02 or");
  cairo_move_to(cr, W - Rm + 5, PY(1.0) + 18);
  cairo_show_text(cr, "the reference spread");
  /* reference cost */
  cairo_set_source_rgb(cr, 0, 0, 0.8);
  cairo_move_to(cr, PX(ref_cost), T);
  cairo_line_to(cr, PX(ref_cost), H - B);
  cairo_stroke(cr);
  cairo_set_dash(cr, NULL, 0, 0);
  cairo_move_to(cr, PX(ref_cost) + 3, T + 12);
  cairo_show_text(cr, "reference");
  cairo_set_font_size(cr, 10);
  for (int s = 0; s < NSETS; s++)
    for (int en = 0; en < 2; en++) {
      if (!shown(sc, s, en)) continue;
      double e = fmax(en ? sc[s].erel : sc[s].rel, pow(10, ly0 + 0.05));
      double x = PX(en ? sc[s].ecost : sc[s].cost), y = PY(e);
      int in = en ? inside_ens(&sc[s]) : inside1(&sc[s]);
      cairo_set_source_rgb(cr, in ? 0 : 0.85, in ? 0.6 : 0, 0);
      if (en)
        cairo_rectangle(cr, x - 4, y - 4, 8, 8);
      else
        cairo_arc(cr, x, y, 4, 0, 2 * M_PI);
      cairo_fill(cr);
      char lb[80];
      snprintf(lb, sizeof lb, en ? "%s [%d]" : "%s", SETS[s].label, SETS[s].ndraw);
      cairo_move_to(cr, x + 6, y - 3);
      cairo_show_text(cr, lb);
    }
#undef PX
#undef PY
  cairo_surface_write_to_png(surf, path);
  cairo_destroy(cr);
  cairo_surface_destroy(surf);
}
#endif

typedef struct report {
  int mode, nenc;
  double radius, end_h, ref_cost, ref_ecost;
  const res *R;
  double (*tol)[3], (*spread)[3];
  const score *sc;
} report;

static void table_runs(FILE *f, const report *p)
{
  fprintf(f,
          "accuracy benchmark: %s mode, particle radius %g m, end %g h after periapse, %d "
          "encounter(s)\n\n",
          p->mode == 3   ? "large"
          : p->mode == 2 ? "full"
          : p->mode == 1 ? "quick"
                         : "smoke",
          p->radius, p->end_h, p->nenc);
  fprintf(f, "| encounter | run | M_lr/M0 | eps_lr | P_lr/P0 | class | cpu s | wall s "
             "|\n|---|---|---|---|---|---|---|---|\n");
  for (int e = 0; e < p->nenc; e++)
    for (int s = 0; s < NSETS; s++) {
      const res *r = &p->R[e * NSETS + s];
      if (r->ok)
        fprintf(f, "| %s | %s | %.4f | %.4f | %.4f | %s | %.1f | %.1f |\n", ENCS[e].name,
                SETS[s].label, r->m, r->eps, r->p, r->cls, r->cpu, r->wall);
      else
        fprintf(f, "| %s | %s | - | - | - | failed: %s | %.1f | - |\n", ENCS[e].name, SETS[s].label,
                r->err, r->cpu);
    }
  fprintf(f, "\nTolerance per encounter (0.02 or the reference spread, the larger: the largest "
             "difference from the reference of its variants: seed 2 (not in --large) and the "
             "round-off draws perturb_m = +-1e-12 m (and +-2e-12 m in --full and --large)):\n\n");
  fprintf(f, "| encounter | spread M | spread eps | spread P | tol M | tol eps | tol P "
             "|\n|---|---|---|---|---|---|---|\n");
  for (int e = 0; e < p->nenc; e++) {
    fprintf(f, "| %s", ENCS[e].name);
    for (int q = 0; q < 3; q++) fprintf(f, " | %.4f", p->spread[e][q]);
    for (int q = 0; q < 3; q++)
      fprintf(f, " | %.4f%s", p->tol[e][q], p->spread[e][q] > 0.02 ? " (spread)" : "");
    fprintf(f, " |\n");
  }
}

static void table_settings(FILE *f, const report *p)
{
  fprintf(f, "\nOne run of each setting against the reference run:\n\n"
             "| setting | h | K | theta | approach f | end | cpu s | speedup | max err M | max err "
             "eps | max err P | class diffs | worst err/tol | inside |\n"
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (int s = 0; s < NSETS; s++) {
    const setting *g = &SETS[s];
    const score *c = &p->sc[s];
    if (is_variant(s) || g->role == ROLE_DRAW) continue;
    fprintf(f, "| %s | t_c/%d | %d | %.1f | %g | %s", g->label, g->spc, g->K, g->theta, g->f,
            !g->settled  ? "fixed"
            : g->dep > 0 ? "settled, departure"
                         : "settled");
    if (!c->complete)
      fprintf(f, " | - | - | - | - | - | - | - | incomplete |\n");
    else
      fprintf(f, " | %.1f | %.2f | %.4f | %.4f | %.4f | %d | %.2f | %s |\n", c->cost,
              p->ref_cost / c->cost, c->err[0], c->err[1], c->err[2], c->cls_bad, c->rel,
              inside1(c) ? "yes" : "no");
  }
}

static void table_ensembles(FILE *f, const report *p)
{
  int any = 0;
  for (int s = 0; s < NSETS; s++) any |= p->sc[s].ens;
  if (!any) return;
  fprintf(
      f,
      "\nEnsembles: the mean of each setting's runs (itself and its round-off draws) against the "
      "mean of the reference's %s; speedup against the reference draws' mean cost (%.1f s); bias = "
      "|mean difference|, the largest over the encounters; spread = the largest range of the "
      "setting's own runs; one-run inside = how many of its runs pass the one-run test above:\n\n"
      "| setting | runs | cpu s (mean) | speedup | bias M | bias eps | bias P | spread M | spread "
      "eps | spread P | class diffs | worst bias/tol | worst at | inside | one-run inside |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n",
      NDRAW == 4 ? "five runs (the reference and its four draws)"
                 : "runs (the reference and its draws)",
      p->ref_ecost);
  for (int s = 0; s < NSETS; s++) {
    const score *c = &p->sc[s];
    if (!c->ens) continue;
    if (!c->ecomplete) {
      fprintf(f, "| %s | %d | - | - | - | - | - | - | - | - | - | - | - | incomplete | - |\n",
              SETS[s].label, SETS[s].ndraw);
      continue;
    }
    static const char *QN[] = {"M", "eps", "P"};
    fprintf(f,
            "| %s | %d | %.1f | %.2f | %.4f | %.4f | %.4f | %.4f | %.4f | %.4f | %d | %.2f | %s %s "
            "| %s | %d of %d |\n",
            SETS[s].label, SETS[s].ndraw, c->ecost, p->ref_ecost / c->ecost, c->bias[0], c->bias[1],
            c->bias[2], c->espread[0], c->espread[1], c->espread[2], c->ecls_bad, c->erel,
            ENCS[c->worst_e].name, QN[c->worst_q], inside_ens(c) ? "yes" : "no", c->single_in,
            SETS[s].ndraw);
  }
}

/* The verdict: the cheapest candidate inside the tolerance, judged by its ensemble where it
 * has one, else by its one run; when none is inside, the closest. */
static int verdict(const report *p, int *by_ens, int *inside)
{
  int best = -1, closest = -1;
  double bc = INFINITY, cr = INFINITY;
  for (int s = 0; s < NSETS; s++) {
    const score *c = &p->sc[s];
    if (SETS[s].role != ROLE_CAND) continue;
    int en = c->ens && c->ecomplete;
    if (!en && !c->complete) continue;
    double cost = en ? c->ecost * p->ref_cost / p->ref_ecost : c->cost;
    int in = en ? inside_ens(c) : inside1(c);
    double rel = en ? c->erel + c->ecls_bad : c->rel + c->cls_bad;
    if (in && cost < bc) bc = cost, best = s;
    if (rel < cr) cr = rel, closest = s;
  }
  int pick = best >= 0 ? best : closest;
  *inside = best >= 0;
  *by_ens = pick >= 0 && p->sc[pick].ens && p->sc[pick].ecomplete;
  return pick;
}

/* returns the chosen setting, -1 when none is complete */
static int write_verdict(FILE **outs, const report *p)
{
  int by_ens, in;
  int pick = verdict(p, &by_ens, &in);
  if (pick < 0) {
    printf("\nno complete candidate\n");
    for (int o = 0; o < 2; o++)
      if (outs[o])
        fprintf(outs[o], "bench accuracy speedup=0 max_err_mlr=nan max_err_eps=nan max_err_p=nan "
                         "within_tolerance=no\n");
    return -1;
  }
  const score *c = &p->sc[pick];
  const double *err = by_ens ? c->bias : c->err;
  double speedup = by_ens ? p->ref_ecost / c->ecost : p->ref_cost / c->cost;
  for (int o = 0; o < 2; o++) {
    if (!outs[o]) continue;
    fprintf(outs[o], "\nchosen: %s (%s; %s)\n%s", SETS[pick].label,
            in ? "cheapest inside the tolerance" : "closest; none inside",
            by_ens ? "judged by its ensemble mean, errors are biases" : "judged by one run",
            o ? "\n" : "");
    fprintf(outs[o],
            "bench accuracy speedup=%.3g max_err_mlr=%.4g max_err_eps=%.4g max_err_p=%.4g "
            "within_tolerance=%s\n",
            speedup, err[0], err[1], err[2], in ? "yes" : "no");
  }
  return pick;
}

static void write_csv(const char *path, const report *p)
{
  FILE *csv = fopen(path, "w");
  if (!csv) return;
  fprintf(csv,
          "encounter,run,ok,m_lr_over_m0,eps_lr,p_lr_over_p0,outcome_class,cpu_s,wall_s,error\n");
  for (int e = 0; e < p->nenc; e++)
    for (int s = 0; s < NSETS; s++) {
      const res *r = &p->R[e * NSETS + s];
      fprintf(csv, "%s,%s,%d,%.6g,%.6g,%.6g,%s,%.3f,%.3f,\"%s\"\n", ENCS[e].name, SETS[s].label,
              r->ok, r->m, r->eps, r->p, r->cls, r->cpu, r->wall, r->err);
    }
  fclose(csv);
}

/* Builds every pile first (one short job per packing and seed, cut by max_wall), so that
 * no timed run pays for building its progenitor. */
static int warm_piles(int nenc, double radius, const char *runs)
{
  for (int e = 0; e < nenc; e++) {
    int dup = 0;
    for (int e2 = 0; e2 < e; e2++) dup |= strcmp(ENCS[e2].packing, ENCS[e].packing) == 0;
    if (dup) continue;
    int seeds = 1;
    for (int v = 0; v < NSETS; v++)
      if (SETS[v].role == ROLE_SEED) seeds = 2;
    for (int sd = 1; sd <= seeds; sd++) {
      char job[4200], out[4200], *text = NULL, cmd[9000];
      snprintf(job, sizeof job, "%.1800s/warm_%s_%d.job.json", runs, ENCS[e].packing, sd);
      snprintf(out, sizeof out, "%.1800s/warm_%s_%d.out", runs, ENCS[e].packing, sd);
      if (asprintf(&text,
                   "{\"id\":\"warm_%s_%d_%g\",\"planet\":{\"name\":\"earth\"},\"encounter\":{\"q\":"
                   "1.6,\"v_inf\":6},"
                   "\"body\":{\"packing\":\"%s\",\"particle_radius\":%g,\"seed\":%d},"
                   "\"material\":{\"preset\":\"phi18\"},\"run\":{\"end_after_periapse\":0.1,"
                   "\"snapshot_every\":0,\"max_wall\":1},\"output\":{\"dir\":\"%s\"}}\n",
                   ENCS[e].packing, sd, radius, ENCS[e].packing, radius, sd, runs) < 0)
        return -1;
      int bad = spit(job, text);
      free(text);
      if (bad) continue;
      snprintf(cmd, sizeof cmd, "'%s' run '%s' --packings '%s' > '%s' 2>&1", WORKER, job, PACKINGS,
               out);
      fprintf(stderr, "accuracy: pile %s seed %d\n", ENCS[e].packing, sd);
      if (system(cmd) == -1) fprintf(stderr, "accuracy: cannot run %s\n", WORKER);
    }
  }
  return 0;
}

/* the order the runs start in: references (the longest: with -j > 1 they overlap the
 * candidates), then the candidates and their draws, then the control */
static int run_pass(int s)
{
  int r = SETS[s].role == ROLE_DRAW ? SETS[SETS[s].parent].role : SETS[s].role;
  return r == ROLE_CAND ? 1 : r == ROLE_CONTROL ? 2 : 0;
}

static task *make_tasks(int nenc, double radius, double end_h, const char *runs, int *nt)
{
  *nt = nenc * NSETS;
  task *tasks = calloc((size_t)*nt, sizeof *tasks);
  int k = 0;
  for (int pass = 0; pass < 3; pass++)
    for (int s = 0; s < NSETS; s++)
      for (int e = 0; e < nenc; e++) {
        if (run_pass(s) != pass) continue;
        task *t = &tasks[k++];
        t->e = e;
        t->s = s;
        snprintf(t->job, sizeof t->job, "%.1800s/%s_%s.job.json", runs, ENCS[e].name,
                 SETS[s].label);
        snprintf(t->out, sizeof t->out, "%.1800s/%s_%s.out", runs, ENCS[e].name, SETS[s].label);
        snprintf(t->cache, sizeof t->cache, "%.1800s/%s_%s.result.json", runs, ENCS[e].name,
                 SETS[s].label);
        t->text = job_text(&ENCS[e], &SETS[s], radius, end_h, runs);
      }
  return tasks;
}

static score *score_all(int nenc, const res *R, double tol[][3], int ref_ok)
{
  score *sc = calloc((size_t)NSETS, sizeof *sc);
  for (int s = 0; s < NSETS; s++) score_one(s, nenc, R, tol, ref_ok, &sc[s]);
  for (int s = 0; s < NSETS; s++) {
    if (SETS[s].ndraw < 2 || !ref_ok) continue;
    score_ensemble(s, nenc, R, tol, &sc[s]);
    for (int v = 0; v < NSETS; v++) sc[s].single_in += run_of(v, s) && inside1(&sc[v]);
  }
  return sc;
}

int main(int argc, char **argv)
{
  if (argc < 2) {
    fprintf(stderr,
            "usage: accuracy_driver WORKER [--quick|--full|--large|--smoke] [--out DIR] [-j N] "
            "[--radius M] [--end H] [--packings DIR] [--only ENCOUNTER] [--runs N]\n");
    return 2;
  }
  WORKER = argv[1];
  int mode = 1, jobs = 1;
  const char *outdir = "build-bench/accuracy";
  double radius = -1, end_h = -1;
  PACKINGS = NULL;
  for (int i = 2; i < argc; i++) {
    if (!strcmp(argv[i], "--quick"))
      mode = 1;
    else if (!strcmp(argv[i], "--full"))
      mode = 2;
    else if (!strcmp(argv[i], "--smoke"))
      mode = 0;
    else if (!strcmp(argv[i], "--large"))
      mode = 3;
    else if (!strcmp(argv[i], "--out") && i + 1 < argc)
      outdir = argv[++i];
    else if (!strcmp(argv[i], "-j") && i + 1 < argc)
      jobs = atoi(argv[++i]);
    else if (!strcmp(argv[i], "--radius") && i + 1 < argc)
      radius = atof(argv[++i]);
    else if (!strcmp(argv[i], "--end") && i + 1 < argc)
      end_h = atof(argv[++i]);
    else if (!strcmp(argv[i], "--packings") && i + 1 < argc)
      PACKINGS = argv[++i];
    else if (!strcmp(argv[i], "--only") && i + 1 < argc)
      ONLY = argv[++i];
    else if (!strcmp(argv[i], "--runs") && i + 1 < argc)
      NDRAW = atoi(argv[++i]) - 1;
    else {
      fprintf(stderr, "accuracy_driver: unknown argument %s\n", argv[i]);
      return 2;
    }
  }
  if (jobs < 1) jobs = 1;
  /* the draws are PERTS[0 ..]; --full's control takes PERTS[4 ..], so only --large may go
   * past five runs */
  int maxdraw = mode == 3 ? (int)(sizeof PERTS / sizeof PERTS[0]) : 4;
  if (NDRAW < 1 || NDRAW > maxdraw) {
    fprintf(stderr, "accuracy_driver: --runs: must be 2 .. %d in this mode, got %d\n", maxdraw + 1,
            NDRAW + 1);
    return 2;
  }
  /* reduced N: particle radius 170 m (N ~ 130) quick, 140 m (N ~ 230) full, 250 m smoke;
   * end 6 h / 24 h / 0.5 h after periapse (the paper: 48 h; an hour of this machine's
   * two shared cores does not reach it with the references included) */
  if (radius <= 0) radius = mode == 3 ? 110 : mode == 2 ? 140 : mode == 1 ? 170 : 250;
  if (end_h <= 0) end_h = mode >= 2 ? 24 : mode == 1 ? 6 : 0.5;
  int nenc = mode >= 2 ? 4 : mode == 1 ? 3 : 1;
  if (mode == 0) ENCS[0] = ENCS[1];
  matrix(mode);
  char runs[4096], packs[4096];
  snprintf(runs, sizeof runs, "%s/runs", outdir);
  snprintf(packs, sizeof packs, "%s/packings", outdir);
  mkdir(outdir, 0777);
  mkdir(runs, 0777);
  RUNS = runs;
  if (!PACKINGS) {
    mkdir(packs, 0777);
    PACKINGS = packs;
  }
  int nt;
  task *tasks = make_tasks(nenc, radius, end_h, runs, &nt);
  res *R = calloc((size_t)nt, sizeof *R);
  if (warm_piles(nenc, radius, runs) != 0) return 1;
  run_all(tasks, nt, R, jobs);

  double tol[4][3], spread[4][3], ref_cost;
  int ref_ok = tolerances(nenc, R, tol, spread, &ref_cost);
  score *sc = score_all(nenc, R, tol, ref_ok);
  report rp = {mode, nenc, radius, end_h, ref_cost, ref_draw_cost(nenc, R), R, tol, spread, sc};
  char path[4200];
  snprintf(path, sizeof path, "%s/accuracy.md", outdir);
  FILE *md = fopen(path, "w");
  FILE *outs[2] = {stdout, md};
  for (int o = 0; o < 2; o++)
    if (outs[o]) {
      table_runs(outs[o], &rp);
      table_settings(outs[o], &rp);
      table_ensembles(outs[o], &rp);
    }
  snprintf(path, sizeof path, "%s/accuracy.csv", outdir);
  write_csv(path, &rp);
#ifdef HAVE_CAIRO
  snprintf(path, sizeof path, "%s/accuracy.png", outdir);
  if (ref_ok) plot(path, sc, ref_cost);
  printf("\nplot: %s\n", ref_ok ? path : "(none: a reference run failed)");
#endif
  int pick = write_verdict(outs, &rp);
  if (md) fclose(md);
  for (int t = 0; t < nt; t++) free(tasks[t].text);
  free(tasks);
  free(R);
  free(sc);
  free(SETS);
  return pick >= 0 ? 0 : 1;
}
