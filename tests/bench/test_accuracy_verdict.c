/* The accuracy benchmark's verdict (tools/bench/accuracy_report.c) on constructed
 * ensembles of 10 runs, where the answer follows from the rule (docs/performance.md):
 * - a candidate whose mean differs from the reference's by 0.002 with the reference's
 *   spread (sd 0.0044): half-width t_0.975(18) 0.0044 sqrt(2/10) = 0.0041, so
 *   (0.002 + 0.0041)/0.02 = 0.31: inside;
 * - a cheaper one with a difference of 0.012 (below the tolerance 0.02) but a spread of
 *   0.0175: half-width ~ 2.2 sqrt(0.0175^2 + 0.0044^2)/sqrt(10) ~ 0.0126, so 0.012 + 0.0126 >
 *   0.02: outside (a bias below the tolerance is not enough: the interval must be inside);
 * - the control, 0.1 off: outside, so control_detected=yes; chosen: the first candidate.
 * - the disruption: a candidate whose LR masses are shifted by 3 sd is rejected
 *   (Anderson-Darling, 10 vs 10 disjoint runs: p = 2/C(20,10) ~ 1e-5 < 0.05/7).
 * Then the control made exact: control_detected=no, within_tolerance=no. */
#include "../common/check.h"
#include <unistd.h>
#include "accuracy.h"

static const double Z[10] = {-1.5, -1, -0.6, -0.3, -0.1, 0.1, 0.3, 0.6, 1, 1.5}; /* sd 0.877 */

static cJSON *result(double m, double eps, double p, double fmass)
{
  cJSON *r = cJSON_CreateObject();
  cJSON_AddNumberToObject(r, "m_lr_over_m0", m);
  cJSON_AddNumberToObject(r, "eps_lr", eps);
  cJSON_AddNumberToObject(r, "p_lr_over_p0", p);
  cJSON_AddNumberToObject(r, "n_fragments", 2);
  cJSON_AddNumberToObject(r, "t_end_s", 36000);
  cJSON_AddStringToObject(r, "outcome_class", "shedding");
  cJSON_AddNumberToObject(cJSON_AddObjectToObject(r, "settings"), "t_peri_s", 18000);
  cJSON *fr = cJSON_AddArrayToObject(r, "fragments");
  for (int i = 0; i < 2; i++) {
    cJSON *f = cJSON_CreateObject();
    cJSON_AddNumberToObject(f, "mass_frac", i ? fmass : m);
    cJSON_AddNumberToObject(f, "v_rel_lr_ms", i ? 0.5 + fmass : 0);
    cJSON_AddNumberToObject(f, "v_rel_nearest_ms", i ? 0.5 + fmass : 0);
    cJSON_AddItemToArray(fr, f);
  }
  return r;
}

/* Fills setting s at encounter e: means (m, eps, p) + sd * Z[k], cost cpu per run. */
static void fill(acc_bench *b, int e, int s, double m, double eps, double p, double sd, double cpu)
{
  for (int k = 0; k < 10; k++) {
    acc_run *r = acc_at(b, e, s, k);
    cJSON_Delete(r->result);
    double d = sd * Z[k];
    r->result = result(m + d, eps + d, p + d, 0.02 + 0.001 * k + (m < 0.5 ? 0 : d));
    r->ok = 1;
    r->cpu = cpu;
  }
}

/* acc_report's last line (stdout goes to a file meanwhile: TAP owns stdout). */
static void verdict(const acc_bench *b, char *line, size_t len)
{
  char path[] = "/tmp/rubble-accv-XXXXXX";
  int fd = mkstemp(path);
  fflush(stdout);
  int saved = dup(1);
  dup2(fd, 1);
  acc_report(b);
  fflush(stdout);
  dup2(saved, 1);
  close(saved);
  FILE *f = fdopen(fd, "r");
  rewind(f);
  char buf[512];
  line[0] = 0;
  while (fgets(buf, sizeof buf, f))
    if (!strncmp(buf, "bench accuracy", 14)) snprintf(line, len, "%s", buf);
  fclose(f);
  unlink(path);
  line[strcspn(line, "\n")] = 0;
}

int main(void)
{
  static const acc_enc enc[] = {{"shed", "rcp", 6, 1.6, 0}, {"disrupt", "rcp", 2, 1.3, 1}};
  acc_setting set[] = {
      {"converged", "ref", 50, 1, 0.3, 0, 0, 1, ACC_CONVERGED, -1},
      {"control", "control", 12, 100, 0.3, 0, 0, 1, ACC_CONTROL, 0},
      {"good", "inside", 30, 20, 0.7, 0, 0, 1, ACC_CAND, 0},
      {"wide", "too wide", 20, 20, 0.7, 0, 0, 1, ACC_CAND, 0},
      {"shifted", "disruption shifted", 20, 50, 0.7, 0, 0, 1, ACC_CAND, 0},
  };
  char dir[] = "/tmp/rubble-accd-XXXXXX";
  if (!mkdtemp(dir)) check_bail("mkdtemp");
  acc_bench b;
  memset(&b, 0, sizeof b);
  b.out = dir;
  b.mode = "test";
  b.radius = 140;
  b.end_h = 24;
  b.nruns = 10;
  b.enc = enc;
  b.nenc = 2;
  b.set = set;
  b.nset = 5;
  snprintf(b.version, sizeof b.version, "test");
  b.R = calloc(2 * 5 * 10, sizeof *b.R);
  const double sd = 0.005; /* sd of the draws: 0.005 * 0.877 = 0.0044 */
  for (int e = 0; e < 2; e++) {
    double m = e ? 0.3 : 0.95;
    fill(&b, e, 0, m, 0.6, 1.7, sd, 10);
    fill(&b, e, 1, m + 0.1, 0.7, 1.8, sd, 1);
    fill(&b, e, 2, m, e ? 0.6 : 0.602, 1.7, sd, 2); /* the disruption: the same distribution */
    fill(&b, e, 3, m, 0.612, 1.7, 4 * sd, 1.5);
    fill(&b, e, 4, e ? m + 3 * sd * 0.877 * 3 : m, 0.6, 1.7, sd, 0.5);
  }
  char line[600];
  verdict(&b, line, sizeof line);
  check_note("%s", line);
  CHECK(strstr(line, "control_detected=yes") && strstr(line, "within_tolerance=yes"),
        "the control detected, a candidate inside");
  /* cost: reference 20 s per set of encounters, good 4 s: speedup 5 */
  CHECK(strstr(line, "speedup=5 "),
        "chosen: 'good' (speedup 5), not the cheaper 'wide' or 'shifted'");
  /* good's worst: (0.002 + 0.0041) / 0.02 = 0.31 (at the disruption D = 0) */
  CHECK(strstr(line, "worst_ci_over_tol=0.3"), "worst ratio 0.3 (0.002 + 0.0041 over 0.02)");
  char md[600];
  snprintf(md, sizeof md, "%s/accuracy.md", dir);
  FILE *f = fopen(md, "r");
  char buf[4096];
  int wide_out = 0, shifted_out = 0;
  while (f && fgets(buf, sizeof buf, f)) {
    if (!strncmp(buf, "| wide | too wide", 17)) wide_out = strstr(buf, "| no |") != NULL;
    if (!strncmp(buf, "| shifted | disruption shifted", 30))
      shifted_out = strstr(buf, "| no |") != NULL;
  }
  if (f) fclose(f);
  CHECK(wide_out, "'wide' (bias 0.012 < tol, interval not inside) is outside");
  CHECK(shifted_out,
        "'shifted' (the disruption's LR masses 3 sd off) is outside by Anderson-Darling");
  /* the control made exact: the verdict cannot detect it, so it is void */
  fill(&b, 0, 1, 0.95, 0.6, 1.7, sd, 1);
  fill(&b, 1, 1, 0.3, 0.6, 1.7, sd, 1);
  verdict(&b, line, sizeof line);
  check_note("%s", line);
  CHECK(strstr(line, "control_detected=no") && strstr(line, "within_tolerance=no"),
        "an undetected control voids the verdict");
  for (int i = 0; i < 100; i++) cJSON_Delete(b.R[i].result);
  free(b.R);
  char cmd[700];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
  if (system(cmd) != 0) check_note("cannot remove %s", dir);
  return check_done();
}
