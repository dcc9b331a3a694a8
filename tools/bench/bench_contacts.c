/* bench_contacts: the SSDEM contact engine on the paper's scene.
 * 10,000 equal spheres (r = 40 m, particle density 3.85 g/cm^3), k_N = 3.9e9 N/m,
 * eps = 0.55, mu_S = 0.2, beta = 0.3, mu_R = 1.05, mu_T = 1.3, h = 0.03 s, full model on,
 * in a dense random packing held together by a central pull (no walls, no gravity tree).
 * Preparation (untimed): random sequential placement at packing ~0.3, frictionless
 * dissipative collapse under a pull of 0.1 m/s^2 (eps = 0.1), then the reference
 * material under the same pull until settled (keeping the pull avoids the elastic
 * rebound of a sudden unloading). Timed: >= 2000 steps.
 * usage: bench_contacts [N] [timed_steps] [skin/r (0.1)] */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include "engine.h"

static uint64_t rng = 0x9E3779B97F4A7C15ull;
static double uni(void)
{
  uint64_t z = (rng += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return (double)((z ^ (z >> 31)) >> 11) * (1.0 / 9007199254740992.0);
}

static double now(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* CPU time of this thread: the machine is shared, so wall time overstates the cost when
 * other jobs hold the cores; both are printed, the last line uses the CPU time. */
static double cpu_now(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void die(const char *what, eng_status st, const char *err)
{
  fprintf(stderr, "bench_contacts: %s: %s: %s\n", what, eng_status_name(st), err);
  exit(1);
}

/* random sequential placement in a sphere, no overlaps, with a cell hash for speed */
static void place(eng_particles *p, size_t n, double r, double phi)
{
  double R = r * cbrt((double)n / phi);
  for (size_t i = 0; i < n; i++) {
    for (;;) {
      double x = R * (2 * uni() - 1), y = R * (2 * uni() - 1), z = R * (2 * uni() - 1);
      if (x * x + y * y + z * z > (R - r) * (R - r)) continue;
      int ok = 1;
      for (size_t j = 0; j < i && ok; j++) {
        double dx = p->x[j] - x, dy = p->y[j] - y, dz = p->z[j] - z;
        ok = dx * dx + dy * dy + dz * dz >= 4 * r * r;
      }
      if (!ok) continue;
      p->x[i] = x;
      p->y[i] = y;
      p->z[i] = z;
      break;
    }
  }
}

static eng_sim *stage(const eng_config *cfg, const eng_particles *p, long steps)
{
  char err[512];
  eng_sim *sim;
  eng_status st = eng_sim_new(&sim, cfg, p, err, sizeof err);
  if (st) die("eng_sim_new", st, err);
  st = eng_sim_run(sim, steps, NULL, 0, NULL, err, sizeof err);
  if (st) die("eng_sim_run", st, err);
  return sim;
}

static void copy_state(eng_particles *dst, const eng_particles *src)
{
  size_t b = src->n * sizeof(double);
  memcpy(dst->x, src->x, b);
  memcpy(dst->y, src->y, b);
  memcpy(dst->z, src->z, b);
  memcpy(dst->vx, src->vx, b);
  memcpy(dst->vy, src->vy, b);
  memcpy(dst->vz, src->vz, b);
  memcpy(dst->wx, src->wx, b);
  memcpy(dst->wy, src->wy, b);
  memcpy(dst->wz, src->wz, b);
  memcpy(dst->id, src->id, src->n * sizeof *src->id);
}

int main(int argc, char **argv)
{
  size_t n = argc > 1 ? (size_t)atol(argv[1]) : 10000;
  long timed = argc > 2 ? atol(argv[2]) : 2000;
  if (timed < 2000) timed = 2000;
  double skin_r = argc > 3 ? atof(argv[3]) : 0.1;
  const double r = 40, rho = 3850, m = 4.0 / 3.0 * M_PI * r * r * r * rho;
  eng_particles p;
  char err[512];
  eng_status st = eng_particles_alloc(&p, n, err, sizeof err);
  if (st) die("alloc", st, err);
  for (size_t i = 0; i < n; i++) {
    p.s[i] = r;
    p.m[i] = m;
  }
  double t0 = now();
  place(&p, n, r, 0.3);

  eng_config cfg;
  eng_config_default(&cfg);
  cfg.h = 0.03;
  cfg.skin = skin_r * r;
  /* collapse: frictionless, strongly damped */
  cfg.mat.eps_n = cfg.mat.eps_s = 0.1;
  cfg.mat.mu_s = cfg.mat.mu_r = cfg.mat.mu_t = 0;
  cfg.central_pull = 0.1;
  eng_sim *sim = stage(&cfg, &p, 3000);
  copy_state(&p, eng_sim_particles(sim));
  eng_sim_free(sim);
  /* the reference material, gentle pull, settle */
  eng_material_default(&cfg.mat);
  sim = stage(&cfg, &p, 2000);
  double t_prep = now() - t0;

  eng_energy e;
  eng_sim_energy(sim, &e);
  const eng_particles *q = eng_sim_particles(sim);
  double rmax = 0;
  for (size_t i = 0; i < n; i++)
    rmax = fmax(rmax, sqrt(q->x[i] * q->x[i] + q->y[i] * q->y[i] + q->z[i] * q->z[i]));
  double rin = 0.7 * rmax;
  size_t nin = 0;
  for (size_t i = 0; i < n; i++)
    nin += q->x[i] * q->x[i] + q->y[i] * q->y[i] + q->z[i] * q->z[i] < rin * rin;
  double phi = (double)nin * r * r * r / (rin * rin * rin);
  double ke_before = (e.kin_trans + e.kin_rot) / (double)n;

  double nb0, ct0, in0;
  eng_sim_timers(sim, &nb0, &ct0, &in0);
  long rb0 = eng_sim_rebuilds(sim);
  double csum = 0;
  double w0 = now(), c0 = cpu_now();
  for (long k = 0; k < timed; k += 100) {
    st = eng_sim_run(sim, 100, NULL, 0, NULL, err, sizeof err);
    if (st) die("eng_sim_run (timed)", st, err);
    csum += (double)eng_sim_contact_count(sim);
  }
  double wall = now() - w0, cpu = cpu_now() - c0;
  double nb1, ct1, in1;
  eng_sim_timers(sim, &nb1, &ct1, &in1);
  double pairs = csum / (double)(timed / 100);
  double pss = (double)n * (double)timed / cpu, pss_wall = (double)n * (double)timed / wall;
  double nspc = cpu / (double)timed / pairs * 1e9, nspc_wall = wall / (double)timed / pairs * 1e9;
  double cpp = 2 * pairs / (double)n;
  eng_sim_energy(sim, &e);

  printf("bench_contacts: %zu spheres r = %.0f m, k_N = %.2g N/m, h = %.3g s, full model, "
         "skin %.2f r\n",
         n, r, cfg.mat.k_n, cfg.h, skin_r);
  printf("  preparation (untimed)        %8.1f s\n", t_prep);
  printf("  packing fraction (r < 0.7 R) %8.3f\n", phi);
  printf("  kinetic energy / particle    %8.3g J before, %.3g J after (settled)\n", ke_before,
         (e.kin_trans + e.kin_rot) / (double)n);
  printf("  max overlap / radius         %8.4f\n", eng_sim_max_overlap(sim));
  printf("  timed steps                  %8ld (%ld list rebuilds)\n", timed,
         eng_sim_rebuilds(sim) - rb0);
  printf("  wall, CPU                    %8.3f s, %.3f s\n", wall, cpu);
  printf("  particle-steps / s           %8.3g   (target >= 8e6; %.3g by wall time)\n", pss,
         pss_wall);
  printf("  contact pairs / particle     %8.3f   (coordination %.3f)\n", pairs / (double)n, cpp);
  printf("  ns / contact / step          %8.1f   (target <= 45; %.1f by wall time)\n", nspc,
         nspc_wall);
  printf("  time split: neighbours %.1f %%, contacts %.1f %%, integration %.1f %%\n",
         100 * (nb1 - nb0) / wall, 100 * (ct1 - ct0) / wall, 100 * (in1 - in0) / wall);
  printf(
      "bench contacts particle_steps_per_s=%.4g ns_per_contact=%.2f contacts_per_particle=%.3f\n",
      pss, nspc, cpp);
  eng_sim_free(sim);
  eng_particles_free(&p);
  return 0;
}
