/* Benchmark helper for tools/bench/bench_worker.sh: snapshot writing throughput.
 * usage: bench_worker_snapshot DIR [N [REPEATS]]
 * Writes REPEATS snapshots of N synthetic particles (a random ball of 1 km radius with
 * small random velocities and spins: as incompressible as a real DEM state) and prints
 * the median MB/s of particle payload (N x 104 bytes: 9 doubles for positions, velocities
 * and spins, mass, radius, id, clump id) and the median file size. */
#define _GNU_SOURCE
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include "snapshot.h"

static double clk(clockid_t id)
{
  struct timespec ts;
  clock_gettime(id, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int cmp(const void *a, const void *b)
{
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

int main(int argc, char **argv)
{
  if (argc < 2) {
    fprintf(stderr, "usage: bench_worker_snapshot DIR [N [REPEATS]]\n");
    return 2;
  }
  size_t n = argc > 2 ? (size_t)atol(argv[2]) : 10000;
  int reps = argc > 3 ? atoi(argv[3]) : 15;
  eng_particles p;
  if (eng_particles_alloc(&p, n, NULL, 0) != ENG_OK) return 1;
  srand48(1);
  for (size_t i = 0; i < n; i++) {
    double *v[9] = {&p.x[i],  &p.y[i],  &p.z[i],  &p.vx[i], &p.vy[i],
                    &p.vz[i], &p.wx[i], &p.wy[i], &p.wz[i]};
    double scale[9] = {1000, 1000, 1000, 0.5, 0.5, 0.5, 4e-4, 4e-4, 4e-4};
    for (int k = 0; k < 9; k++) *v[k] = scale[k] * (2 * drand48() - 1);
    p.m[i] = 1e9;
    p.s[i] = 40;
  }
  int64_t *cl = calloc(n, sizeof *cl);
  wrk_snapinfo info = {.time = 1.0, .step = 1, .job_json = "{}", .resolved_json = "{}"};
  char path[4096], err[512];
  snprintf(path, sizeof path, "%s/bench_snap.h5", argv[1]);
  /* wall time is what a run waits; CPU time is steadier on a shared machine */
  double *t = malloc((size_t)reps * sizeof *t), *c = malloc((size_t)reps * sizeof *c);
  for (int r = 0; r < reps; r++) {
    double t0 = clk(CLOCK_MONOTONIC), c0 = clk(CLOCK_PROCESS_CPUTIME_ID);
    if (wrk_snapshot_write(path, &p, cl, &info, err, sizeof err) != 0) {
      fprintf(stderr, "%s\n", err);
      return 1;
    }
    t[r] = clk(CLOCK_MONOTONIC) - t0;
    c[r] = clk(CLOCK_PROCESS_CPUTIME_ID) - c0;
  }
  struct stat st;
  stat(path, &st);
  qsort(t, (size_t)reps, sizeof *t, cmp);
  qsort(c, (size_t)reps, sizeof *c, cmp);
  double payload = (double)n * 104.0;
  printf("snapshot N=%zu payload_mb=%.3f file_mb=%.3f median_s=%.5f min_s=%.5f cpu_median_s=%.5f "
         "mb_per_s_cpu=%.1f mb_per_s=%.1f\n",
         n, payload / 1e6, (double)st.st_size / 1e6, t[reps / 2], t[0], c[reps / 2],
         payload / 1e6 / c[reps / 2], payload / 1e6 / t[reps / 2]);
  free(c);
  remove(path);
  free(t);
  free(cl);
  eng_particles_free(&p);
  return 0;
}
