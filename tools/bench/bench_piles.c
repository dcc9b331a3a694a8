/* bench_piles: time to build the paper's progenitors (RCP N ~ 10,000 and HCP r = 40 m, both
 * spun up to P0 = 4.3 h and settled) and FoF + full outcome analysis at N = 1e4 and 1e5.
 * Build times in the last line are process CPU seconds (the shared machine's wall clock
 * depends on its load; both are printed in the table).
 * usage: bench_piles [analysis]   ("analysis" skips the two builds)
 * Last line: bench piles rcp_build_s=... hcp_build_s=... analysis_ms_1e4=... analysis_ms_1e5=... */
#define _GNU_SOURCE
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include "engine.h"

static double now(void)
{
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static double cpu(void)
{
  struct timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static double t_start;
static int progress(const char *stage, double f, void *user)
{
  static const char *last;
  static double shown;
  (void)user;
  if (stage != last || now() - shown > 10) {
    fprintf(stderr, "  [%6.1f s] %s %3.0f %%\n", now() - t_start, stage, 100 * f);
    last = stage;
    shown = now();
  }
  return 0;
}

static double build(eng_packing packing, eng_particles *p, eng_pile_report *rep)
{
  eng_pile_params pp;
  eng_pile_default(&pp, packing);
  char err[512];
  t_start = now();
  double c0 = cpu();
  eng_status st = eng_pile_build(&pp, p, rep, progress, NULL, err, sizeof err);
  double dt = now() - t_start, dc = cpu() - c0;
  if (st != ENG_OK) {
    fprintf(stderr, "bench_piles: %s build failed: %s\n", packing == ENG_PACK_RCP ? "RCP" : "HCP",
            err);
    exit(1);
  }
  printf("%-4s N = %6zu  packing %.4f  particle %.3f bulk %.3f g/cm^3  collapse %6.0f s  "
         "settle %5.0f s  steps %7ld  P = %.4f h  eps = %.4f  Omega_hat = %.3f  build %7.1f s "
         "wall, %7.1f s cpu\n",
         packing == ENG_PACK_RCP ? "RCP" : "HCP", rep->n, rep->packing_fraction,
         rep->particle_density / 1000, rep->bulk_density / 1000, rep->collapse_time,
         rep->settle_time, rep->steps, rep->shape.period / 3600, rep->shape.eps,
         rep->shape.omega_hat, dt, dc);
  return dc;
}

static int cmp_d(const void *a, const void *b)
{
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* median wall time of 5 full analyses (clumps, every clump's shape, fragments), ms */
static double analysis_ms(const eng_particles *p, size_t *nclumps)
{
  eng_analysis_params ap;
  eng_analysis_default(&ap);
  double t[5];
  char err[256];
  for (int k = 0; k < 5; k++) {
    eng_outcome o;
    double t0 = now();
    if (eng_outcome_compute(p, &ap, &o, err, sizeof err) != ENG_OK) {
      fprintf(stderr, "bench_piles: analysis failed: %s\n", err);
      exit(1);
    }
    t[k] = 1e3 * (now() - t0);
    *nclumps = o.clumps.nclumps;
    eng_outcome_free(&o);
  }
  qsort(t, 5, sizeof t[0], cmp_d);
  return t[2];
}

/* An HCP ball of ~n spheres with a third of it broken into 200 fragments strewn over
 * 1e4 km, as after a disruption: exercises the hashed grid over a huge box. */
static void scattered(size_t n, eng_particles *p)
{
  eng_pile_params pp;
  eng_pile_default(&pp, ENG_PACK_HCP);
  pp.particle_radius = 40.0 * cbrt(10269.0 / (double)n);
  char err[256];
  if (eng_pack_hcp(&pp, p, err, sizeof err) != ENG_OK) {
    fprintf(stderr, "bench_piles: %s\n", err);
    exit(1);
  }
  eng_rng rng;
  eng_rng_seed(&rng, 5);
  double off[200][3];
  for (int k = 0; k < 200; k++) {
    for (int d = 0; d < 3; d++) off[k][d] = (eng_rng_uniform(&rng) - 0.5) * 1e7;
  }
  for (size_t i = 0; i < p->n; i++) {
    if (p->x[i] < 0.3 * pp.body_radius) continue;
    int k =
        (int)((p->y[i] / pp.body_radius + 1) * 10) * 10 + (int)((p->z[i] / pp.body_radius + 1) * 5);
    k = k < 0 ? 0 : k > 199 ? 199 : k;
    p->x[i] += off[k][0];
    p->y[i] += off[k][1];
    p->z[i] += off[k][2];
  }
}

int main(int argc, char **argv)
{
  int builds = !(argc > 1 && strcmp(argv[1], "analysis") == 0);
  double rcp_s = NAN, hcp_s = NAN;
  eng_particles rcp = {0}, hcp = {0};
  eng_pile_report rep;
  if (builds) {
    rcp_s = build(ENG_PACK_RCP, &rcp, &rep);
    hcp_s = build(ENG_PACK_HCP, &hcp, &rep);
  }
  eng_particles p4, p5;
  size_t c4, c5;
  scattered(10000, &p4);
  scattered(100000, &p5);
  double a4 = analysis_ms(&p4, &c4), a5 = analysis_ms(&p5, &c5);
  printf("analysis (FoF + all clumps' shapes + outcome), median of 5:\n");
  printf("  N = %6zu  clumps %4zu  %8.2f ms\n", p4.n, c4, a4);
  printf("  N = %6zu  clumps %4zu  %8.2f ms\n", p5.n, c5, a5);
  if (builds) {
    size_t cr;
    printf("  RCP progenitor N = %zu: %.2f ms\n", rcp.n, analysis_ms(&rcp, &cr));
  }
  printf(
      "bench piles rcp_build_s=%.1f hcp_build_s=%.1f analysis_ms_1e4=%.2f analysis_ms_1e5=%.2f\n",
      rcp_s, hcp_s, a4, a5);
  eng_particles_free(&p4);
  eng_particles_free(&p5);
  if (builds) {
    eng_particles_free(&rcp);
    eng_particles_free(&hcp);
  }
  return 0;
}
