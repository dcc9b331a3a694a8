/* tools/bench.sh accuracy: is a faster numerical setting as accurate as the converged
 * computation? (docs/performance.md, "Accuracy benchmark", states the rule before any
 * measurement; docs/design.md 3.7 the skips.)
 *
 * Encounters (RCP, phi = 18 deg material, Earth): (V_inf, q) = (10 km/s, 1.9 R_E)
 * deformation, (6, 1.6) shedding, (2, 1.3) disruption. Each setting runs as an ensemble of
 * --runs N (default 10) round-off draws, body.perturb_m = +-1e-12, +-2e-12, ... m applied
 * when the tide starts to act (body.perturb_at = "tide"), through rubble-worker.
 * Settings: "converged_fixed" (h = t_c/50, gravity every step, theta 0.3, no skips, fixed
 * end: the converged computation), "converged" (the same with the settled end: judged
 * against converged_fixed, the settled end is a knob of its own), and, judged against
 * "converged" (the same end rule: like against like), the paper's scheme (t_c/39, the
 * accuracy "paper" preset), today's defaults with and without the departure skip, the
 * defaults with one knob back at its converged value, and the negative control (t_c/12
 * with gravity every 100 steps), which must come out outside.
 * Verdict (accuracy_report.c): deformation and shedding, a setting is inside when the
 * Welch 95 % interval of its ensemble-mean difference lies inside the fixed tolerance
 * (|d M_lr/M0| <= 0.02, |d eps_lr| <= 0.02, |d P_lr/P0| <= 0.05) for each quantity;
 * disruption, when no two-sample Kolmogorov-Smirnov test (the LR's M, eps, P; the pooled
 * fragment masses, speeds relative to the LR and to the nearest fragment; n_fragments) rejects
 * at the family level 0.05 (Bonferroni: 0.05/7 each).
 * Cost: CPU time of the worker processes (user + sys from wait4: the machine is shared).
 * Modes: (none) N ~ 230 (particle radius 140 m), end 24 h after periapse, the three
 * encounters; --n1250 (80 m) and --n2900 (60 m): deformation and shedding, converged,
 * control, defaults, the defaults without the approach skip and without the departure
 * skip, in that order, resumable from the run cache across sessions; --n10000 (40 m):
 * the paper's size, to be run through the Slurm backend (--emit-jobs DIR writes the job
 * files, docs/performance.md says how); --smoke: the plumbing at N ~ 50, 3 runs (no
 * verdict).
 * Output: OUT/accuracy.md, OUT/accuracy.csv (every run), stdout, and the last line
 *   bench accuracy speedup=... worst_ci_over_tol=... control_detected=yes|no within_tolerance=yes|no
 * usage: accuracy_driver WORKER [--smoke|--n1250|--n2900|--n10000] [--out DIR] [-j N]
 *        [--runs N] [--radius M] [--end H] [--packings DIR] [--only ENCOUNTER]
 *        [--emit-jobs DIR] [--import RUNS_DIR] [--report] [--encounters N|NAMES]
 *        [--settings NAMES]
 * --report: the tables of what the run cache holds, running nothing (a partial verdict
 * while a benchmark still runs, or after a session cut it short); --encounters N: only the
 * mode's first N encounters (deformation, shedding, disruption in that order), or those
 * named (comma-separated); --settings NAMES: only those of the mode's settings (each with
 * the setting it is judged against), e.g. more runs of a few on one encounter.
 * --import RUNS_DIR: the results of the --emit-jobs campaign, run elsewhere (the database
 * directory's runs/), into the run cache first (matched by content; their CPU time is
 * the result's wall_s). */
#define _GNU_SOURCE
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include "accuracy.h"

static const acc_enc ENCS[] = {
    {"deform_v10_q1.9", "rcp", 10, 1.9, 0},
    {"shed_v6_q1.6", "rcp", 6, 1.6, 0},
    {"disrupt_v2_q1.3", "rcp", 2, 1.3, 1},
};

/* The settings (a mode picks some, in the order they run: main()). */
static const acc_setting SETTINGS[] = {
    {"converged_fixed", "h = t_c/50, K 1, theta 0.3, no skips, fixed end", 50, 1, 0.3, 0, 0, 0,
     ACC_FIXED, -1},
    {"converged", "h = t_c/50, K 1, theta 0.3, no skips, settled end", 50, 1, 0.3, 0, 0, 1,
     ACC_CONVERGED, 0},
    {"control", "negative control: t_c/12, K 100, theta 0.3, no skips, settled end", 12, 100, 0.3,
     0, 0, 1, ACC_CONTROL, 1},
    {"defaults",
     "today's defaults: t_c/30, K 20, theta 0.7, approach and departure f 0.01, settled end", 30,
     20, 0.7, 0.01, 0.01, 1, ACC_CAND, 1},
    /* the defaults with one knob back at its converged value: which knob a bias comes
     * from, and the candidates for the cheapest setting inside */
    {"dflt_K1", "the defaults with gravity every step", 30, 1, 0.7, 0.01, 0.01, 1, ACC_CAND, 1},
    {"dflt_th0.3", "the defaults with theta 0.3", 30, 20, 0.3, 0.01, 0.01, 1, ACC_CAND, 1},
    {"dflt_n50", "the defaults with h = t_c/50", 50, 20, 0.7, 0.01, 0.01, 1, ACC_CAND, 1},
    {"dflt_f0", "the defaults without the approach skip", 30, 20, 0.7, 0, 0.01, 1, ACC_CAND, 1},
    /* the rigid approach hands the tide over as a step of chi = f (the pile never felt the
     * tide's slow rise below it): a ten times smaller step, 2.15x farther out */
    {"dflt_f0.001", "the defaults with the approach switch at chi = 0.001", 30, 20, 0.7, 0.001,
     0.01, 1, ACC_CAND, 1},
    {"defaults_nodep", "t_c/30, K 20, theta 0.7, approach f 0.01, no departure skip, settled end",
     30, 20, 0.7, 0.01, 0, 1, ACC_CAND, 1},
    {"paper", "the paper's scheme: t_c/39, K 1, theta 0.3, no skips, settled end", 39, 1, 0.3, 0, 0,
     1, ACC_CAND, 1},
};
#define NSETTINGS (int)(sizeof SETTINGS / sizeof SETTINGS[0])

/* Copies the settings a mode runs, renumbering the references they are judged against. */
static void pick_settings(acc_bench *b, const char *const *labels, int n)
{
  b->set = calloc((size_t)n, sizeof *b->set);
  int map[NSETTINGS];
  for (int i = 0; i < NSETTINGS; i++) map[i] = -1;
  b->nset = 0;
  for (int j = 0; j < n; j++) /* in the order given: the order they run */
    for (int i = 0; i < NSETTINGS; i++)
      if (!strcmp(SETTINGS[i].label, labels[j])) {
        map[i] = b->nset;
        b->set[b->nset++] = SETTINGS[i];
      }
  for (int s = 0; s < b->nset; s++)
    for (int i = 0; i < NSETTINGS; i++)
      if (!strcmp(SETTINGS[i].label, b->set[s].label))
        b->set[s].vs = SETTINGS[i].vs >= 0 ? map[SETTINGS[i].vs] : -1;
}

/* NAME is one of the comma-separated names of LIST. */
static int listed(const char *list, const char *name)
{
  size_t n = strlen(name);
  for (const char *p = list; *p;) {
    size_t k = strcspn(p, ",");
    if (k == n && !strncmp(p, name, n)) return 1;
    p += k + (p[k] == ',');
  }
  return 0;
}

static int count_names(const char *list)
{
  int n = *list != 0;
  for (const char *p = list; *p; p++) n += *p == ',';
  return n;
}

static int has_fixed(const acc_bench *b)
{
  for (int s = 0; s < b->nset; s++)
    if (b->set[s].role == ACC_FIXED) return 1;
  return 0;
}

/* One case of the campaign spec: the fields run k of setting s at encounter e varies. */
static cJSON *one_case(const acc_bench *b, int e, int s, int k)
{
  const acc_setting *g = &b->set[s];
  cJSON *c = cJSON_CreateObject();
  cJSON_AddNumberToObject(c, "encounter.q", b->enc[e].q);
  cJSON_AddNumberToObject(c, "encounter.v_inf", b->enc[e].v_inf);
  cJSON_AddStringToObject(c, "body.packing", b->enc[e].packing);
  cJSON_AddNumberToObject(c, "body.perturb_m", acc_perturb(k));
  cJSON_AddNumberToObject(c, "numerics.steps_per_contact", g->spc);
  cJSON_AddNumberToObject(c, "numerics.theta", g->theta);
  cJSON_AddNumberToObject(c, "numerics.gravity_every", g->K);
  cJSON_AddNumberToObject(c, "numerics.approach_f", g->f);
  cJSON_AddNumberToObject(c, "numerics.departure_f", g->dep);
  cJSON_AddStringToObject(c, "run.end", g->settled ? "settled" : "fixed");
  return c;
}

/* --emit-jobs DIR: the job files, and DIR/campaign.json, the same runs as a campaign spec
 * (one case each) for rubble init + rubble run --backend slurm; --import reads them back. */
static int emit_jobs(const acc_bench *b, const char *dir)
{
  mkdir(dir, 0777);
  int n = 0;
  cJSON *spec = cJSON_CreateObject(), *cases = cJSON_CreateArray();
  char name[128];
  snprintf(name, sizeof name, "accuracy-%s", b->mode);
  cJSON_AddStringToObject(spec, "name", name);
  cJSON_AddStringToObject(spec, "description",
                          "tools/bench.sh accuracy: every run of the mode, one case each");
  cJSON *base = cJSON_AddObjectToObject(spec, "base");
  cJSON_AddStringToObject(cJSON_AddObjectToObject(base, "planet"), "name", "earth");
  cJSON *body = cJSON_AddObjectToObject(base, "body");
  cJSON_AddNumberToObject(body, "particle_radius", b->radius);
  cJSON_AddNumberToObject(body, "seed", 1);
  cJSON_AddStringToObject(body, "perturb_at", "tide");
  cJSON_AddStringToObject(cJSON_AddObjectToObject(base, "material"), "preset", "phi18");
  cJSON_AddStringToObject(cJSON_AddObjectToObject(base, "numerics"), "gravity", "tree");
  cJSON *run = cJSON_AddObjectToObject(base, "run");
  cJSON_AddNumberToObject(run, "end_after_periapse", b->end_h);
  cJSON_AddNumberToObject(run, "snapshot_every", 0);
  cJSON *axis = cJSON_CreateObject();
  cJSON_AddItemToObject(axis, "cases", cases);
  cJSON *axes = cJSON_AddArrayToObject(spec, "axes");
  cJSON_AddItemToArray(axes, axis);
  for (int e = 0; e < b->nenc; e++)
    for (int s = 0; s < b->nset; s++)
      for (int k = 0; k < b->nruns; k++) {
        char path[4400], *t = acc_job_text(b, e, s, k);
        snprintf(path, sizeof path, "%.4000s/%s_%s_%d.job.json", dir, b->enc[e].name,
                 b->set[s].label, k);
        FILE *f = fopen(path, "w");
        if (!f || !t || fputs(t, f) < 0) {
          fprintf(stderr, "accuracy: cannot write %s\n", path);
          free(t);
          if (f) fclose(f);
          cJSON_Delete(spec);
          return 1;
        }
        fclose(f);
        free(t);
        cJSON_AddItemToArray(cases, one_case(b, e, s, k));
        n++;
      }
  char path[4400], *text = cJSON_Print(spec);
  snprintf(path, sizeof path, "%.4000s/campaign.json", dir);
  FILE *f = fopen(path, "w");
  int bad = !f || !text || fputs(text, f) < 0 || fputs("\n", f) < 0;
  if (f) fclose(f);
  free(text);
  cJSON_Delete(spec);
  if (bad) {
    fprintf(stderr, "accuracy: cannot write %s\n", path);
    return 1;
  }
  fprintf(stderr, "accuracy: %d job files and campaign.json in %s\n", n, dir);
  return 0;
}

static int worker_version(acc_bench *b)
{
  char cmd[4200];
  snprintf(cmd, sizeof cmd, "'%.4000s' --version", b->worker);
  FILE *p = popen(cmd, "r");
  if (!p || !fgets(b->version, sizeof b->version, p)) {
    if (p) pclose(p);
    fprintf(stderr, "accuracy: %s --version failed\n", b->worker);
    return -1;
  }
  pclose(p);
  b->version[strcspn(b->version, "\n")] = 0;
  return 0;
}

int main(int argc, char **argv)
{
  if (argc < 2) {
    fprintf(stderr, "usage: accuracy_driver WORKER [--smoke|--n1250|--n2900|--n10000] [--out DIR] "
                    "[-j N] [--runs N] [--radius M] [--end H] [--packings DIR] [--only ENCOUNTER] "
                    "[--emit-jobs DIR] [--import RUNS_DIR] [--report] [--encounters N|NAMES] "
                    "[--settings NAMES]\n");
    return 2;
  }
  acc_bench b;
  memset(&b, 0, sizeof b);
  b.worker = argv[1];
  b.mode = "n230";
  b.out = NULL;
  b.jobs = 1;
  b.nruns = 10;
  double radius = -1, end_h = -1;
  const char *packings = NULL, *emit = NULL, *import = NULL;
  int report_only = 0, max_enc = 0;
  const char *enc_names = NULL, *set_names = NULL;
  for (int i = 2; i < argc; i++) {
    const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
    if (!strcmp(a, "--smoke") || !strcmp(a, "--n1250") || !strcmp(a, "--n2900") ||
        !strcmp(a, "--n10000"))
      b.mode = a + 2;
    else if (!strcmp(a, "--out") && v)
      b.out = argv[++i];
    else if (!strcmp(a, "-j") && v)
      b.jobs = atoi(argv[++i]);
    else if (!strcmp(a, "--runs") && v)
      b.nruns = atoi(argv[++i]);
    else if (!strcmp(a, "--radius") && v)
      radius = atof(argv[++i]);
    else if (!strcmp(a, "--end") && v)
      end_h = atof(argv[++i]);
    else if (!strcmp(a, "--packings") && v)
      packings = argv[++i];
    else if (!strcmp(a, "--only") && v)
      b.only = argv[++i];
    else if (!strcmp(a, "--emit-jobs") && v)
      emit = argv[++i];
    else if (!strcmp(a, "--import") && v)
      import = argv[++i];
    else if (!strcmp(a, "--report"))
      report_only = 1;
    else if (!strcmp(a, "--encounters") && v && strspn(v, "0123456789") == strlen(v))
      max_enc = atoi(argv[++i]);
    else if (!strcmp(a, "--encounters") && v)
      enc_names = argv[++i];
    else if (!strcmp(a, "--settings") && v)
      set_names = argv[++i];
    else {
      fprintf(stderr, "accuracy_driver: unknown argument %s\n", a);
      return 2;
    }
  }
  if (b.jobs < 1) b.jobs = 1;
  int smoke = !strcmp(b.mode, "smoke"),
      hi = !strcmp(b.mode, "n1250") || !strcmp(b.mode, "n2900") || !strcmp(b.mode, "n10000");
  if (b.nruns < 2 || b.nruns > 40) {
    fprintf(stderr, "accuracy_driver: --runs: must be 2 .. 40, got %d\n", b.nruns);
    return 2;
  }
  if (smoke && b.nruns == 10) b.nruns = 3;
  /* particle radius: N ~ 0.641 (1000 m / r)^3 */
  b.radius = radius > 0                  ? radius
             : smoke                     ? 250
             : !strcmp(b.mode, "n1250")  ? 80
             : !strcmp(b.mode, "n2900")  ? 60
             : !strcmp(b.mode, "n10000") ? 40
                                         : 140;
  b.end_h = end_h > 0 ? end_h : smoke ? 0.5 : 24;
  b.enc = ENCS;
  b.nenc = smoke ? 1 : hi ? 2 : 3;
  if (smoke) b.enc = &ENCS[1];
  if (max_enc > 0 && max_enc < b.nenc) b.nenc = max_enc; /* the first ones only */
  static acc_enc chosen[sizeof ENCS / sizeof ENCS[0]];
  if (enc_names) { /* the mode's encounters named in the list, in the mode's order */
    int n = 0;
    for (int e = 0; e < b.nenc; e++)
      if (listed(enc_names, b.enc[e].name)) chosen[n++] = b.enc[e];
    if (!n || n != count_names(enc_names)) {
      fprintf(stderr, "accuracy_driver: --encounters: '%s' names an encounter not in mode %s\n",
              enc_names, b.mode);
      return 2;
    }
    b.enc = chosen, b.nenc = n;
  }
  /* the run order: what the verdict on the defaults needs first (a session cut short still
   * answers it), then the settled end's own reference, then the other candidates */
  static const char *const all[] = {"converged",  "control",        "defaults",   "dflt_K1",
                                    "dflt_th0.3", "dflt_n50",       "dflt_f0",    "converged_fixed",
                                    "paper",      "defaults_nodep", "dflt_f0.001"};
  /* N ~ 230 found the approach skip the largest part of the defaults' bias and the
   * departure skip none of it: the defaults without the approach skip come before it */
  static const char *const few[] = {"converged", "control", "defaults", "dflt_f0",
                                    "defaults_nodep"};
  static const char *const tiny[] = {"converged", "control", "defaults"};
  const char *const *mine = smoke ? tiny : hi ? few : all;
  int nmine = smoke ? (int)(sizeof tiny / sizeof tiny[0])
              : hi  ? (int)(sizeof few / sizeof few[0])
                    : (int)(sizeof all / sizeof all[0]);
  const char *keep[NSETTINGS];
  int nkeep = 0;
  for (int i = 0; i < nmine; i++)
    if (!set_names || listed(set_names, mine[i])) keep[nkeep++] = mine[i];
  if (set_names && nkeep != count_names(set_names)) {
    fprintf(stderr, "accuracy_driver: --settings: '%s' names a setting not in mode %s\n", set_names,
            b.mode);
    return 2;
  }
  pick_settings(&b, keep, nkeep);
  for (int s = 0; s < b.nset; s++) /* a setting is judged against its reference: both run */
    if (b.set[s].vs < 0 && b.set[s].role != ACC_FIXED &&
        !(b.set[s].role == ACC_CONVERGED && !has_fixed(&b))) {
      fprintf(stderr, "accuracy_driver: --settings: %s is judged against a setting not listed\n",
              b.set[s].label);
      return 2;
    }
  char outdef[256];
  snprintf(outdef, sizeof outdef, "build-bench/accuracy-%s", b.mode);
  if (!b.out) b.out = outdef;
  snprintf(b.runs, sizeof b.runs, "%s/runs", b.out);
  snprintf(b.packings, sizeof b.packings, "%s", packings ? packings : "");
  if (!packings) snprintf(b.packings, sizeof b.packings, "%s/packings", b.out);
  if (emit) return emit_jobs(&b, emit);
  mkdir(b.out, 0777);
  mkdir(b.runs, 0777);
  mkdir(b.packings, 0777);
  if (worker_version(&b) != 0) return 2;
  if (import && acc_import(&b, import) != 0) return 1;
  b.no_run = import != NULL || report_only;
  b.R = calloc((size_t)b.nenc * (size_t)b.nset * (size_t)b.nruns, sizeof *b.R);
  if (!b.R || acc_run_all(&b) != 0) return 1;
  int rc = acc_report(&b);
  for (size_t i = 0; i < (size_t)b.nenc * (size_t)b.nset * (size_t)b.nruns; i++)
    cJSON_Delete(b.R[i].result);
  free(b.R);
  free(b.set);
  return rc;
}
