/* The accuracy benchmark's verdict and tables (the rule: docs/performance.md, "Accuracy
 * benchmark"; stated before any measurement and fixed here, never fitted to a result).
 * Deformation and shedding: a setting is inside when, for each of M_lr/M0, eps_lr and
 * P_lr/P0, the Welch 95 % interval of the difference of its ensemble mean from the
 * reference's lies inside the tolerance. Disruption (the LR itself chaotic): inside when
 * no two-sample Anderson-Darling test, its p-value by relabelling whole runs, rejects at the
 * family level 0.05 (Holm over the ACC_NDT tests: none rejected exactly when the smallest p
 * exceeds 0.05 / ACC_NDT). A setting is inside when it is inside on every encounter. */
#define _GNU_SOURCE
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "accuracy.h"
#include "accuracy_stats.h"

static const double TOL[3] = {0.02, 0.02, 0.05}; /* M_lr/M0, eps_lr, P_lr/P0 */
#define LEVEL        0.95
#define FAMILY       0.05
#define ACC_MIN_RUNS 10 /* runs a side for a verdict */
enum { DT_M, DT_EPS, DT_P, DT_NFRAG, DT_FMASS, DT_VLR, DT_VNN, ACC_NDT };
static const char *const DTN[ACC_NDT] = {"M_lr/M0",           "eps_lr",        "P_lr/P0",
                                         "n_fragments",       "fragment mass", "speed rel. LR",
                                         "speed rel. nearest"};
#define DT_ALPHA    (FAMILY / ACC_NDT) /* Holm's first (smallest-p) level */
#define PERM_DRAWS  19999L             /* random relabellings when they are too many to count */
#define SHIFT_DRAWS 1999L              /* the same, for the detectable shift's bisection */

/* One ensemble (one setting at one encounter): its runs' values. */
typedef struct ens {
  int n, complete;  /* runs that succeeded; all of them did */
  int usable;       /* at least 2 runs: a partial comparison can be shown */
  double q[3][64];  /* M, eps, P per run */
  double nfrag[64]; /* n_fragments (clumps above 1 % of M0, the LR included) */
  double *frag[3];  /* pooled over the runs, the LR left out: mass/M0, v_rel_lr,
                            v_rel_nearest (m/s) */
  int *frun;        /* the run (0 .. n - 1) of each pooled fragment */
  int nf;
  double mean[3], sd[3], cpu, t_end_h;
  char classes[64];
} ens;

/* One comparison: setting s against its reference at encounter e. */
typedef struct cmp {
  int complete, usable; /* both ensembles whole; both with >= 2 runs (shown, not judged) */
  int paired;           /* the paired interval (shared trajectories), else Welch's */
  acc_welch w[3];
  double ratio[3];      /* (|diff| + half) / tol */
  acc_perm ad[ACC_NDT]; /* the disruption's tests */
  int rej[ACC_NDT];     /* rejected by Holm's procedure */
  int inside;
  int biased;   /* shown outside: a whole interval beyond the tolerance, or a rejection */
  double worst; /* the largest ratio (Welch), or (0.05 / ACC_NDT) / (the smallest p) */
} cmp;

static double num(const cJSON *o, const char *k)
{
  const cJSON *v = cJSON_GetObjectItem(o, k);
  return cJSON_IsNumber(v) ? v->valuedouble : NAN;
}

static void collect(const acc_bench *b, int e, int s, ens *E)
{
  memset(E, 0, sizeof *E);
  E->complete = 1;
  int cap = 0;
  for (int k = 0; k < b->nruns && k < 64; k++) {
    const acc_run *r = acc_at(b, e, s, k);
    if (!r->ok || !r->result) {
      E->complete = 0;
      continue;
    }
    const cJSON *res = r->result;
    E->q[0][E->n] = num(res, "m_lr_over_m0");
    E->q[1][E->n] = num(res, "eps_lr");
    E->q[2][E->n] = num(res, "p_lr_over_p0");
    E->nfrag[E->n] = num(res, "n_fragments");
    E->cpu += r->cpu;
    E->t_end_h += num(res, "t_end_s") / 3600.0 -
                  num(cJSON_GetObjectItem(res, "settings"), "t_peri_s") / 3600.0;
    const cJSON *cl = cJSON_GetObjectItem(res, "outcome_class");
    if (cJSON_IsString(cl) && strlen(E->classes) + 2 < sizeof E->classes) {
      char c[2] = {
          cl->valuestring[0] == 'd' && cl->valuestring[1] == 'i' ? 'D' : cl->valuestring[0], 0};
      strcat(E->classes, c); /* d(eformation), s(hedding), D(isruption) */
    }
    const cJSON *fr = cJSON_GetObjectItem(res, "fragments");
    int nfr = cJSON_GetArraySize(fr);
    for (int i = 1; i < nfr; i++) { /* fragments[0] is the LR */
      const cJSON *f = cJSON_GetArrayItem(fr, i);
      if (E->nf == cap) {
        cap = cap ? 2 * cap : 64;
        for (int j = 0; j < 3; j++) E->frag[j] = realloc(E->frag[j], (size_t)cap * sizeof(double));
        E->frun = realloc(E->frun, (size_t)cap * sizeof *E->frun);
      }
      E->frun[E->nf] = E->n;
      E->frag[0][E->nf] = num(f, "mass_frac");
      E->frag[1][E->nf] = num(f, "v_rel_lr_ms");
      E->frag[2][E->nf] = num(f, "v_rel_nearest_ms");
      E->nf++;
    }
    E->n++;
  }
  for (int j = 0; j < 3; j++) acc_mean_sd(E->q[j], E->n, &E->mean[j], &E->sd[j]);
  if (E->n) E->cpu /= E->n, E->t_end_h /= E->n;
  E->usable = E->n >= 2;
  E->complete = E->complete && E->usable;
}

static void ens_free(ens *E)
{
  for (int j = 0; j < 3; j++) free(E->frag[j]);
  free(E->frun);
}

/* The permutation Anderson-Darling test of ensemble a (na runs) against b (nb runs): value
 * i of a side belongs to run ua[i] (ub[i]); with ua = ub = NULL, one value per run. */
static acc_perm perm_test(const double *xa, const int *ua, int ma, int na, const double *xb,
                          const int *ub, int mb, int nb, long draws, unsigned long long seed)
{
  int N = ma + mb;
  double *v = malloc((size_t)(N ? N : 1) * sizeof *v);
  int *u = malloc((size_t)(N ? N : 1) * sizeof *u);
  for (int i = 0; i < ma; i++) v[i] = xa[i], u[i] = ua ? ua[i] : i;
  for (int i = 0; i < mb; i++) v[ma + i] = xb[i], u[ma + i] = na + (ub ? ub[i] : i);
  acc_perm r = acc_perm_ad(v, u, N, na + nb, na, draws, seed);
  free(v);
  free(u);
  return r;
}

/* Two settings whose runs share their trajectories: the same numerics and draws, the end
 * rule alone differing (it acts only once they part). */
static int paired(const acc_setting *a, const acc_setting *b)
{
  return a->spc == b->spc && a->K == b->K && a->theta == b->theta && a->f == b->f &&
         a->dep == b->dep;
}

static void compare(const ens *ref, const ens *E, int disrupt, int pair, cmp *c)
{
  memset(c, 0, sizeof *c);
  c->complete = ref->complete && E->complete;
  c->usable = ref->usable && E->usable;
  if (!c->usable) return;
  c->inside = 1;
  c->paired = pair && c->complete && ref->n == E->n; /* run k with run k */
  for (int q = 0; q < 3; q++) {
    c->w[q] = c->paired ? acc_paired_ci(ref->q[q], E->q[q], E->n, LEVEL)
                        : acc_welch_ci(ref->mean[q], ref->sd[q], ref->n, E->mean[q], E->sd[q], E->n,
                                       LEVEL);
    c->ratio[q] = (fabs(c->w[q].diff) + c->w[q].half) / TOL[q];
    if (!disrupt) {
      c->worst = fmax(c->worst, c->ratio[q]);
      c->inside &= c->ratio[q] <= 1;
      c->biased |= fabs(c->w[q].diff) - c->w[q].half > TOL[q];
    }
  }
  if (!disrupt) return;
  /* one seed per test: the same p-values at every --report */
  for (int q = 0; q < 3; q++)
    c->ad[q] = perm_test(ref->q[q], NULL, ref->n, ref->n, E->q[q], NULL, E->n, E->n, PERM_DRAWS,
                         0x5eed0000ULL + (unsigned long long)q);
  c->ad[DT_NFRAG] = perm_test(ref->nfrag, NULL, ref->n, ref->n, E->nfrag, NULL, E->n, E->n,
                              PERM_DRAWS, 0x5eed0003ULL);
  for (int j = 0; j < 3; j++)
    c->ad[DT_FMASS + j] = perm_test(ref->frag[j], ref->frun, ref->nf, ref->n, E->frag[j], E->frun,
                                    E->nf, E->n, PERM_DRAWS, 0x5eed0004ULL + (unsigned long long)j);
  double p[ACC_NDT], pmin = 1;
  for (int t = 0; t < ACC_NDT; t++) p[t] = c->ad[t].p, pmin = fmin(pmin, p[t]);
  acc_holm(p, ACC_NDT, FAMILY, c->rej);
  for (int t = 0; t < ACC_NDT; t++) {
    c->inside &= !c->rej[t];
    c->biased |= c->rej[t];
  }
  c->worst = fmax(c->worst, DT_ALPHA / pmin);
}

/* Everything the tables need, computed once. */
typedef struct verdict {
  ens *E;                   /* [e * nset + s] */
  cmp *C;                   /* [e * nset + s]: s against b->set[s].vs */
  int *inside, *complete;   /* per setting, over the encounters */
  int *biased;              /* per setting: shown outside on some encounter */
  double *worst, *cost;     /* worst ratio over the encounters; summed mean CPU per run */
  int fixed, conv, control; /* the settings' indices (-1: not in this mode) */
} verdict;

static void score(const acc_bench *b, verdict *v)
{
  int ns = b->nset, ne = b->nenc;
  v->E = calloc((size_t)(ne * ns), sizeof *v->E);
  v->C = calloc((size_t)(ne * ns), sizeof *v->C);
  v->inside = calloc((size_t)ns, sizeof *v->inside);
  v->biased = calloc((size_t)ns, sizeof *v->biased);
  v->complete = calloc((size_t)ns, sizeof *v->complete);
  v->worst = calloc((size_t)ns, sizeof *v->worst);
  v->cost = calloc((size_t)ns, sizeof *v->cost);
  v->fixed = v->conv = v->control = -1;
  for (int s = 0; s < ns; s++) {
    int r = b->set[s].role;
    if (r == ACC_FIXED) v->fixed = s;
    if (r == ACC_CONVERGED) v->conv = s;
    if (r == ACC_CONTROL) v->control = s;
    for (int e = 0; e < ne; e++) collect(b, e, s, &v->E[e * ns + s]);
  }
  for (int s = 0; s < ns; s++) {
    v->inside[s] = v->complete[s] = 1;
    for (int e = 0; e < ne; e++) {
      const ens *E = &v->E[e * ns + s];
      v->complete[s] &= E->complete;
      v->cost[s] += E->cpu;
      int ref = b->set[s].vs;
      if (ref < 0) continue;
      cmp *c = &v->C[e * ns + s];
      compare(&v->E[e * ns + ref], E, b->enc[e].disrupt, paired(&b->set[ref], &b->set[s]), c);
      v->complete[s] &= c->complete;
      v->inside[s] &= c->complete && c->inside;
      v->biased[s] |= c->complete && c->biased;
      v->worst[s] = fmax(v->worst[s], c->worst);
    }
    if (b->set[s].vs < 0) v->inside[s] = 0;
  }
}

static void verdict_free(const acc_bench *b, verdict *v)
{
  for (int i = 0; i < b->nenc * b->nset; i++) ens_free(&v->E[i]);
  free(v->E), free(v->C), free(v->inside), free(v->biased), free(v->complete), free(v->worst),
      free(v->cost);
}

static void table_ensembles(FILE *f, const acc_bench *b, const verdict *v)
{
  fprintf(f, "\nEnsembles (mean (standard deviation) over the runs; classes d/s/D = deformation/"
             "shedding/disruption per run; end = mean end time after periapse):\n\n"
             "| encounter | setting | runs | M_lr/M0 | eps_lr | P_lr/P0 | n_fragments (mean) | "
             "classes | end h | CPU s per run |\n|---|---|---|---|---|---|---|---|---|---|\n");
  for (int e = 0; e < b->nenc; e++)
    for (int s = 0; s < b->nset; s++) {
      const ens *E = &v->E[e * b->nset + s];
      double nf = 0;
      for (int k = 0; k < E->n; k++) nf += E->nfrag[k] / E->n;
      fprintf(f, "| %s | %s | %d of %d", b->enc[e].name, b->set[s].label, E->n, b->nruns);
      if (!E->n) {
        fprintf(f, " | - | - | - | - | - | - | - |\n");
        continue;
      }
      for (int q = 0; q < 3; q++) fprintf(f, " | %.4f (%.4f)", E->mean[q], E->sd[q]);
      fprintf(f, " | %.2f | %s | %.1f | %.1f |\n", nf, E->classes, E->t_end_h, E->cpu);
    }
}

/* The smallest shift delta of the reference's own runs (a candidate = the reference's runs
 * + delta) that the permutation Anderson-Darling test rejects at 0.05 / ACC_NDT, by
 * bisection on delta (p falls as the two copies part; 24 halvings of the span). NAN when
 * even two disjoint copies are not rejected (too few runs). */
static double detectable_shift(const double *x, int n)
{
  double lo = 0, mn = INFINITY, mx = -INFINITY, *y = malloc((size_t)n * sizeof *y);
  for (int i = 0; i < n; i++) mn = fmin(mn, x[i]), mx = fmax(mx, x[i]);
  double hi = 1.01 * (mx - mn) + 1e-12; /* disjoint copies: the smallest p there is */
  for (int it = -1; it < 24; it++) {
    double d = it < 0 ? hi : 0.5 * (lo + hi);
    for (int i = 0; i < n; i++) y[i] = x[i] + d;
    int rej = perm_test(x, NULL, n, n, y, NULL, n, n, SHIFT_DRAWS, 0x5eed0100ULL).p <= DT_ALPHA;
    if (it < 0 && !rej) {
      free(y);
      return NAN;
    }
    if (it >= 0) *(rej ? &hi : &lo) = d;
  }
  free(y);
  return hi;
}

/* The smallest bias each encounter's ensembles can resolve: the Welch half-width for a
 * candidate with the reference's own spread (t_0.975(2n - 2) s sqrt(2/n)); a bias is called
 * inside only when |bias| <= tol - that. For the disruption: detectable_shift. */
static void table_resolution(FILE *f, const acc_bench *b, const verdict *v)
{
  int ref = v->conv >= 0 ? v->conv : 0;
  fprintf(f,
          "\nSmallest detectable bias against %s (%d runs a side): the 95 %% half-width of "
          "a candidate with the reference's spread; tolerances %.2f, %.2f, %.2f:\n\n"
          "| encounter | test | M_lr/M0 | eps_lr | P_lr/P0 |\n|---|---|---|---|---|\n",
          b->set[ref].label, b->nruns, TOL[0], TOL[1], TOL[2]);
  for (int e = 0; e < b->nenc; e++) {
    const ens *E = &v->E[e * b->nset + ref];
    if (!E->usable) {
      fprintf(f, "| %s | - | - | - | - |\n", b->enc[e].name);
      continue;
    }
    int n = b->nruns; /* the ensembles' size; the spread from the runs there are */
    char part[64] = "";
    if (!E->complete) snprintf(part, sizeof part, " (sd from %d runs so far)", E->n);
    if (!b->enc[e].disrupt) {
      double t = acc_t_quantile(0.5 + LEVEL / 2, 2.0 * n - 2);
      fprintf(f, "| %s | Welch 95 %%%s", b->enc[e].name, part);
      for (int q = 0; q < 3; q++) fprintf(f, " | %.4f", t * E->sd[q] * sqrt(2.0 / n));
    } else {
      fprintf(f,
              "| %s | Anderson-Darling (runs relabelled) at %.4f: the shift of the "
              "reference's own runs it rejects%s",
              b->enc[e].name, DT_ALPHA, part);
      for (int q = 0; q < 3; q++) fprintf(f, " | %.4f", detectable_shift(E->q[q], E->n));
    }
    fprintf(f, " |\n");
  }
}

static void table_welch(FILE *f, const acc_bench *b, const verdict *v)
{
  fprintf(f, "\nDifferences of the ensemble means from the reference, Welch 95 %% intervals "
             "(diff +- half-width); ratio = (|diff| + half) / tol, inside when every ratio <= 1 "
             "(disruption: shown, not judged by it); paired: the two ensembles share their "
             "runs' trajectories (the same numerics and draws, the end rule alone differs), "
             "so the interval of the mean of the run-by-run differences; biased: an interval "
             "wholly beyond the "
             "tolerance; undecided: an interval across its edge (more runs would tell):\n\n"
             "| setting | against | encounter | d M_lr/M0 | d eps_lr | d P_lr/P0 | worst ratio | "
             "inside |\n|---|---|---|---|---|---|---|---|\n");
  for (int s = 0; s < b->nset; s++) {
    if (b->set[s].vs < 0) continue;
    for (int e = 0; e < b->nenc; e++) {
      const cmp *c = &v->C[e * b->nset + s];
      fprintf(f, "| %s | %s | %s", b->set[s].label, b->set[b->set[s].vs].label, b->enc[e].name);
      if (!c->usable) {
        fprintf(f, " | - | - | - | - | incomplete |\n");
        continue;
      }
      double worst = 0;
      for (int q = 0; q < 3; q++) {
        fprintf(f, " | %+.4f +- %.4f (%.2f)", c->w[q].diff, c->w[q].half, c->ratio[q]);
        worst = fmax(worst, c->ratio[q]);
      }
      fprintf(f, " | %.2f%s | %s%s |\n", worst, c->paired ? " (paired)" : "",
              c->complete ? "" : "partial, not judged: ",
              b->enc[e].disrupt ? "(Anderson-Darling below)"
              : c->inside       ? "yes"
              : c->biased       ? "no: biased"
                                : "no: undecided");
    }
  }
}

static void table_disrupt(FILE *f, const acc_bench *b, const verdict *v)
{
  int any = 0;
  for (int e = 0; e < b->nenc; e++) any |= b->enc[e].disrupt;
  if (!any) return;
  fprintf(f,
          "\nDisruption: two-sample Anderson-Darling tests against the reference (Scholz & "
          "Stephens' A2_akN), A2 (p); p by relabelling whole runs between the two ensembles "
          "(%ld seeded random relabellings, or all of them when there are fewer), so "
          "the fragments of one run count as one draw; rejected (*) by Holm's procedure at the "
          "family level %.2f over %d tests (the smallest p against %.4f). The fragments (clumps "
          "above 1 %% of M0 other than the LR) are pooled over the runs; speeds in m/s:\n\n"
          "| setting | encounter",
          PERM_DRAWS, FAMILY, ACC_NDT, DT_ALPHA);
  for (int t = 0; t < ACC_NDT; t++) fprintf(f, " | %s", DTN[t]);
  fprintf(f, " | fragments (ref / this) | inside |\n|---|---");
  for (int t = 0; t < ACC_NDT + 2; t++) fprintf(f, "|---");
  fprintf(f, "|\n");
  for (int s = 0; s < b->nset; s++) {
    if (b->set[s].vs < 0) continue;
    for (int e = 0; e < b->nenc; e++) {
      if (!b->enc[e].disrupt) continue;
      const cmp *c = &v->C[e * b->nset + s];
      fprintf(f, "| %s | %s", b->set[s].label, b->enc[e].name);
      if (!c->usable) {
        for (int t = 0; t < ACC_NDT + 1; t++) fprintf(f, " | -");
        fprintf(f, " | incomplete |\n");
        continue;
      }
      for (int t = 0; t < ACC_NDT; t++)
        fprintf(f, " | %.2f (%.3g)%s", c->ad[t].stat, c->ad[t].p, c->rej[t] ? " *" : "");
      fprintf(f, " | %d / %d | %s%s |\n", v->E[e * b->nset + b->set[s].vs].nf,
              v->E[e * b->nset + s].nf,
              c->complete ? "" : "partial, not judged: ", c->inside ? "yes" : "no");
    }
  }
}

/* The settled end is judged like any knob; a candidate with it is inside only when the
 * settled end is inside too (where this mode measures it). */
static int inside_total(const acc_bench *b, const verdict *v, int s, double *worst)
{
  *worst = v->worst[s];
  int in = v->inside[s];
  if (b->set[s].settled && v->conv >= 0 && b->set[v->conv].vs >= 0 && s != v->conv) {
    in &= v->inside[v->conv];
    *worst = fmax(*worst, v->worst[v->conv]);
  }
  return in;
}

static double base_cost(const acc_bench *b, const verdict *v)
{
  (void)b;
  return v->fixed >= 0 ? v->cost[v->fixed] : v->conv >= 0 ? v->cost[v->conv] : NAN;
}

static const char *status(const verdict *v, int s)
{
  return v->inside[s] ? "yes" : v->biased[s] ? "no: biased" : "no: undecided";
}

static void table_verdict(FILE *f, const acc_bench *b, const verdict *v)
{
  int base = v->fixed >= 0 ? v->fixed : v->conv;
  fprintf(f,
          "\nVerdict per setting (cost: mean CPU s per run, summed over the encounters; "
          "speedup against %s; numerics: against its reference on every encounter; "
          "inside: also the settled end inside, for a setting that uses it%s; worst: the "
          "largest ratio of those comparisons):\n\n"
          "| setting | what | cost s | speedup | numerics | worst | inside |\n"
          "|---|---|---|---|---|---|---|\n",
          base >= 0 ? b->set[base].label : "-",
          v->fixed >= 0 ? "" : " (not measured in this mode)");
  for (int s = 0; s < b->nset; s++) {
    double worst;
    int in = inside_total(b, v, s, &worst);
    fprintf(f, "| %s | %s | %.1f | %.2f", b->set[s].label, b->set[s].what, v->cost[s],
            base_cost(b, v) / v->cost[s]);
    if (b->set[s].vs < 0)
      fprintf(f, " | - | - | (reference) |\n");
    else if (!v->complete[s])
      fprintf(f, " | incomplete | - | - |\n");
    else if (b->set[s].role == ACC_CONTROL)
      fprintf(f, " | %s | %.2f | %s |\n", status(v, s), worst,
              v->inside[s] ? "yes: NOT DETECTED" : "no: detected");
    else
      fprintf(f, " | %s | %.2f | %s |\n", status(v, s), worst,
              in                     ? "yes"
              : !v->inside[s]        ? "no"
              : v->complete[v->conv] ? "no (the settled end)"
                                     : "not yet (the settled end incomplete)");
  }
}

static void last_line(FILE *f, const acc_bench *b, const verdict *v)
{
  int pick = -1, dflt = -1;
  double best = INFINITY, worst = NAN;
  for (int s = 0; s < b->nset; s++) {
    if (!strcmp(b->set[s].label, "defaults")) dflt = s;
    double w;
    if (b->set[s].role != ACC_CAND || !v->complete[s] || !inside_total(b, v, s, &w)) continue;
    if (v->cost[s] < best) best = v->cost[s], pick = s;
  }
  int in = pick >= 0;
  if (!in) pick = dflt;
  int detected = v->control >= 0 && v->complete[v->control] && !v->inside[v->control];
  double speed = NAN;
  if (pick >= 0 && v->complete[pick]) {
    inside_total(b, v, pick, &worst);
    speed = base_cost(b, v) / v->cost[pick];
  }
  int enough = b->nruns >= ACC_MIN_RUNS;
  fprintf(f, "\nchosen: %s (%s)%s%s\n", pick >= 0 ? b->set[pick].label : "none",
          in ? "the cheapest setting inside" : "none inside: the defaults shown",
          detected ? "" : "; the negative control was not detected: the verdict is void",
          enough ? "" : "; fewer than 10 runs a side: no verdict");
  if (f != stdout) fprintf(f, "\n");
  fprintf(f,
          "bench accuracy speedup=%.3g worst_ci_over_tol=%.3g control_detected=%s "
          "within_tolerance=%s\n",
          speed, worst, detected ? "yes" : "no", in && detected && enough ? "yes" : "no");
}

static void write_csv(const acc_bench *b)
{
  char path[4200];
  snprintf(path, sizeof path, "%.4000s/accuracy.csv", b->out);
  FILE *f = fopen(path, "w");
  if (!f) return;
  fprintf(f, "encounter,setting,run,perturb_m,ok,m_lr_over_m0,eps_lr,p_lr_over_p0,n_fragments,"
             "outcome_class,t_end_after_peri_h,end_criterion,cpu_s,error\n");
  for (int e = 0; e < b->nenc; e++)
    for (int s = 0; s < b->nset; s++)
      for (int k = 0; k < b->nruns; k++) {
        const acc_run *r = acc_at(b, e, s, k);
        const cJSON *res = r->result, *st = cJSON_GetObjectItem(res, "settings");
        const cJSON *cl = cJSON_GetObjectItem(res, "outcome_class"),
                    *ec = cJSON_GetObjectItem(st, "end_criterion");
        fprintf(f, "%s,%s,%d,%g,%d,%.6g,%.6g,%.6g,%.0f,%s,%.3f,%s,%.2f,\"%s\"\n", b->enc[e].name,
                b->set[s].label, k, acc_perturb(k), r->ok, num(res, "m_lr_over_m0"),
                num(res, "eps_lr"), num(res, "p_lr_over_p0"), num(res, "n_fragments"),
                cJSON_IsString(cl) ? cl->valuestring : "",
                (num(res, "t_end_s") - num(st, "t_peri_s")) / 3600,
                cJSON_IsString(ec) ? ec->valuestring : "", r->cpu, r->err);
      }
  fclose(f);
}

int acc_report(const acc_bench *b)
{
  verdict v;
  score(b, &v);
  char path[4200];
  snprintf(path, sizeof path, "%.4000s/accuracy.md", b->out);
  FILE *md = fopen(path, "w");
  FILE *outs[2] = {stdout, md};
  for (int o = 0; o < 2; o++) {
    FILE *f = outs[o];
    if (!f) continue;
    fprintf(f,
            "accuracy benchmark, mode %s: particle radius %g m (N ~ %.0f), end %g h after "
            "periapse (the settled end's cap), %d runs per ensemble (body.perturb_m = +-1e-12, "
            "+-2e-12, ... m at the tide), worker %s\n",
            b->mode, b->radius, 0.641 * pow(1000 / b->radius, 3), b->end_h, b->nruns, b->version);
    table_ensembles(f, b, &v);
    table_resolution(f, b, &v);
    table_welch(f, b, &v);
    table_disrupt(f, b, &v);
    table_verdict(f, b, &v);
    last_line(f, b, &v);
  }
  if (md) fclose(md);
  write_csv(b);
  int ok = v.conv >= 0 && v.complete[v.conv];
  verdict_free(b, &v);
  return ok ? 0 : 1;
}
