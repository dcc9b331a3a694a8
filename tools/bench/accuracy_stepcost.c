/* Step cost at the paper's size (docs/performance.md): CPU time per step of an HCP
 * body (eng_pack_hcp with the paper's parameters: N ~ 1e4, s = 40 m) spinning rigidly
 * with P = 4.3 h under self-gravity (tree), for a given K, theta and h = t_c/n, and the
 * split between neighbour search, contacts and the rest (gravity, kicks, drift).
 * Multiply by the steps an encounter needs (docs/performance.md) for its run time.
 * usage: accuracy_stepcost K THETA N_PER_CONTACT STEPS */
#define _GNU_SOURCE
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>
#include "engine.h"

static double cpu(void)
{
  struct timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

int main(int argc, char **argv)
{
  if (argc < 5) {
    fprintf(stderr, "usage: accuracy_stepcost K THETA N_PER_CONTACT STEPS\n");
    return 2;
  }
  int K = atoi(argv[1]), spc = atoi(argv[3]);
  double th = atof(argv[2]);
  long n = atol(argv[4]);
  eng_pile_params pp;
  eng_pile_default(&pp, ENG_PACK_HCP);
  eng_particles p;
  char err[512];
  if (eng_pack_hcp(&pp, &p, err, sizeof err)) {
    fprintf(stderr, "%s\n", err);
    return 1;
  }
  double w = 2 * M_PI / (4.3 * 3600);
  for (size_t i = 0; i < p.n; i++) {
    p.vx[i] = -w * p.y[i];
    p.vy[i] = w * p.x[i];
    p.wz[i] = w;
  }
  eng_config c;
  eng_config_default(&c);
  c.gravity = ENG_GRAVITY_TREE;
  c.theta = th;
  c.grav_every = K;
  c.h = eng_contact_time(&c.mat, &p) / spc;
  eng_sim *s;
  if (eng_sim_new(&s, &c, &p, err, sizeof err)) {
    fprintf(stderr, "%s\n", err);
    return 1;
  }
  eng_sim_run(s, 50, NULL, 0, NULL, err, sizeof err); /* settle the lists */
  double nb0, ct0, in0, nb, ct, in;
  eng_sim_timers(s, &nb0, &ct0, &in0);
  double t0 = cpu();
  eng_status st = eng_sim_run(s, n, NULL, 0, NULL, err, sizeof err);
  double t1 = cpu();
  eng_sim_timers(s, &nb, &ct, &in);
  double tot = (nb - nb0) + (ct - ct0) + (in - in0);
  printf("N=%zu K=%d theta=%.1f h=t_c/%d: %.4g s CPU/step, %.3g s/particle-step (%s); "
         "neighbours %.0f%%, contacts %.0f%%, gravity+integration %.0f%%\n",
         p.n, K, th, spc, (t1 - t0) / (double)n, (t1 - t0) / (double)n / (double)p.n,
         eng_status_name(st), 100 * (nb - nb0) / tot, 100 * (ct - ct0) / tot,
         100 * (in - in0) / tot);
  eng_sim_free(s);
  eng_particles_free(&p);
  return st == ENG_OK ? 0 : 1;
}
