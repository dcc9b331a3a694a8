/* tools/bench.sh gravity: self-gravity cost and accuracy.
 *
 * Bodies: (1) N points uniform in a 1 km ball, radii s = R (0.64/N)^(1/3) (the radius
 * the particles would have at the packing fraction of a pile); (2) a stand-in for a
 * settled pile: an HCP lattice carved to a 1 km sphere (docs/design.md section 7 layout) with
 * touching spheres, built here because no settled pile exists in the engine yet.
 * For each theta: build, refit and walk times (medians), interactions per particle and
 * the RMS relative acceleration error against direct summation: all particles at
 * N ~ 1e4, a random subset of 2000 particles (exact softened sums over all N sources)
 * at N ~ 1e5. Then refit versus rebuild after the particles drift, and direct
 * summation at 1e4. One core, one thread; times are the thread's CPU time
 * (CLOCK_THREAD_CPUTIME_ID: the machine is shared, wall time would count other
 * people's work), medians of repeated evaluations.
 * usage: bench_gravity [quick]   (quick: 1e4 only) */
#define _GNU_SOURCE
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include "engine.h"

static double now(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int cmpd(const void *a, const void *b)
{
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

static double median(double *v, int n)
{
  qsort(v, (size_t)n, sizeof *v, cmpd);
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

static double urand(uint64_t *st)
{
  uint64_t z = (*st += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return (double)((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
}

static void alloc(eng_particles *p, size_t n)
{
  memset(p, 0, sizeof *p);
  p->x = calloc(n, sizeof(double));
  p->y = calloc(n, sizeof(double));
  p->z = calloc(n, sizeof(double));
  p->m = calloc(n, sizeof(double));
  p->s = calloc(n, sizeof(double));
  p->n = p->cap = n;
}

static void release(eng_particles *p)
{
  free(p->x);
  free(p->y);
  free(p->z);
  free(p->m);
  free(p->s);
}

static void uniform(eng_particles *p, size_t n, double R, uint64_t seed)
{
  alloc(p, n);
  double s = R * cbrt(0.64 / (double)n);
  for (size_t i = 0; i < n; i++) {
    double x, y, z;
    do {
      x = 2 * urand(&seed) - 1;
      y = 2 * urand(&seed) - 1;
      z = 2 * urand(&seed) - 1;
    } while (x * x + y * y + z * z > 1);
    p->x[i] = R * x;
    p->y[i] = R * y;
    p->z[i] = R * z;
    p->m[i] = 3340.0 * 4.0 / 3.0 * M_PI * s * s * s;
    p->s[i] = s;
  }
}

/* HCP spheres of radius r wholly inside radius R (docs/design.md section 7), the lattice
 * shifted off the centre (a lattice point at the centre would feel exactly zero force
 * by symmetry, and no real pile is centrally symmetric). */
static void hcp(eng_particles *p, double R, double r)
{
  double dx = 2 * r, dy = sqrt(3.0) * r, dz = 2.0 / 3.0 * sqrt(6.0) * r;
  const double ox = 0.31 * dx, oy = 0.17 * dy, oz = 0.23 * dz;
  int nx = (int)(R / dx) + 2, ny = (int)(R / dy) + 2, nz = (int)(R / dz) + 2;
  size_t cap = (size_t)(8 * (nx + 1) * (ny + 1) * (nz + 1)), n = 0;
  alloc(p, cap);
  for (int k = -nz; k <= nz; k++)
    for (int j = -ny; j <= ny; j++)
      for (int i = -nx; i <= nx; i++) {
        double x = i * dx + (((j + k) % 2 + 2) % 2) * dx / 2 + ox;
        double y = j * dy + ((k % 2 + 2) % 2) * dy / 3 + oy, z = k * dz + oz;
        if (sqrt(x * x + y * y + z * z) + r > R) continue;
        p->x[n] = x;
        p->y[n] = y;
        p->z[n] = z;
        p->m[n] = 3340.0 * 4.0 / 3.0 * M_PI * r * r * r;
        p->s[n] = r;
        n++;
      }
  p->n = n;
}

typedef struct ref {
  size_t k; /* reference particles */
  size_t *idx;
  double *ax, *ay, *az; /* exact accelerations of those */
} ref;

/* Exact softened sums for a subset (all of them when k == n). */
static void make_ref(ref *r, const eng_particles *p, size_t k, double *t_direct)
{
  size_t n = p->n;
  r->k = k;
  r->idx = malloc(k * sizeof *r->idx);
  r->ax = malloc(k * sizeof(double));
  r->ay = malloc(k * sizeof(double));
  r->az = malloc(k * sizeof(double));
  if (k == n) {
    double *ax = malloc(n * sizeof(double)), *ay = malloc(n * sizeof(double)),
           *az = malloc(n * sizeof(double));
    double t0 = now();
    eng_gravity_direct(p, ENG_G, ax, ay, az, NULL, NULL, 0);
    if (t_direct) *t_direct = now() - t0;
    for (size_t i = 0; i < n; i++) {
      r->idx[i] = i;
      r->ax[i] = ax[i];
      r->ay[i] = ay[i];
      r->az[i] = az[i];
    }
    free(ax);
    free(ay);
    free(az);
    return;
  }
  uint64_t st = 7;
  for (size_t q = 0; q < k; q++) {
    size_t i = (size_t)(urand(&st) * (double)n);
    double sx = 0, sy = 0, sz = 0;
    for (size_t j = 0; j < n; j++) {
      if (j == i) continue;
      double dx = p->x[j] - p->x[i], dy = p->y[j] - p->y[i], dz = p->z[j] - p->z[i];
      double fac, pot;
      eng_gravity_kernel(dx * dx + dy * dy + dz * dz, p->s[i] + p->s[j], &fac, &pot);
      sx += p->m[j] * fac * dx;
      sy += p->m[j] * fac * dy;
      sz += p->m[j] * fac * dz;
    }
    r->idx[q] = i;
    r->ax[q] = ENG_G * sx;
    r->ay[q] = ENG_G * sy;
    r->az[q] = ENG_G * sz;
  }
}

static double rms_err(const ref *r, const double *ax, const double *ay, const double *az)
{
  double s = 0;
  for (size_t q = 0; q < r->k; q++) {
    size_t i = r->idx[q];
    double dx = ax[i] - r->ax[q], dy = ay[i] - r->ay[q], dz = az[i] - r->az[q];
    s += (dx * dx + dy * dy + dz * dz) /
         (r->ax[q] * r->ax[q] + r->ay[q] * r->ay[q] + r->az[q] * r->az[q]);
  }
  return sqrt(s / (double)r->k);
}

static void free_ref(ref *r)
{
  free(r->idx);
  free(r->ax);
  free(r->ay);
  free(r->az);
}

typedef struct row {
  double walk_ms, err, p2p, m2p;
} row;

static row measure(eng_tree *t, const eng_particles *p, const ref *r, double theta, int reps,
                   double *ax, double *ay, double *az)
{
  double tw[32];
  for (int k = 0; k < reps; k++) {
    double t0 = now();
    eng_tree_accel(t, p, ENG_G, theta, ax, ay, az, NULL, NULL, 0);
    tw[k] = now() - t0;
  }
  row o;
  o.walk_ms = 1e3 * median(tw, reps);
  o.err = rms_err(r, ax, ay, az);
  eng_tree_stats ts;
  eng_tree_get_stats(t, &ts);
  o.p2p = ts.p2p_per_particle;
  o.m2p = ts.m2p_per_particle;
  return o;
}

static double time_build(eng_tree *t, const eng_particles *p, int reps, int refit)
{
  double tb[32];
  for (int k = 0; k < reps; k++) {
    double t0 = now();
    if (refit)
      eng_tree_refit(t, p, NULL, 0);
    else
      eng_tree_build(t, p, NULL, 0);
    tb[k] = now() - t0;
  }
  return 1e3 * median(tb, reps);
}

/* Returns walk ms at theta 0.5 (for the summary line through *err05). */
static double bench_body(const char *name, eng_particles *p, int exact, int reps, double *err05)
{
  size_t n = p->n;
  double *ax = malloc(n * sizeof(double)), *ay = malloc(n * sizeof(double)),
         *az = malloc(n * sizeof(double));
  ref r;
  double t_direct = 0;
  make_ref(&r, p, exact ? n : 2000, &t_direct);
  eng_tree *t;
  eng_tree_new(&t, NULL, 0);
  double tb = time_build(t, p, reps, 0), tr = time_build(t, p, reps, 1);
  eng_tree_build(t, p, NULL, 0);
  eng_tree_stats ts;
  eng_tree_get_stats(t, &ts);
  printf("\n%s: N = %zu, s = %.1f m, %zu cells, %zu leaves, %zu groups; build %.2f ms, "
         "refit %.2f ms; error vs %s\n",
         name, n, p->s[0], ts.cells, ts.leaves, ts.groups, tb, tr,
         exact ? "direct summation over all particles" : "exact sums for 2000 random particles");
  printf("%-6s %10s %10s %10s %12s %12s\n", "theta", "walk_ms", "total_ms", "p2p/part", "m2p/part",
         "rms_rel_err");
  const double thetas[] = {0.3, 0.5, 0.7, 0.9};
  double w05 = 0;
  for (int k = 0; k < 4; k++) {
    row o = measure(t, p, &r, thetas[k], reps, ax, ay, az);
    printf("%-6.1f %10.2f %10.2f %10.0f %12.0f %12.3e\n", thetas[k], o.walk_ms, o.walk_ms + tb,
           o.p2p, o.m2p, o.err);
    if (k == 1) {
      w05 = o.walk_ms + tb;
      *err05 = o.err;
    }
  }
  if (exact) printf("direct summation: %.1f ms (one evaluation)\n", 1e3 * t_direct);
  eng_tree_free(t);
  free_ref(&r);
  free(ax);
  free(ay);
  free(az);
  return w05;
}

/* Refit versus rebuild after the particles drift by a random walk of rms step dx. */
static void bench_refit(eng_particles *p, int reps)
{
  size_t n = p->n;
  double *ax = malloc(n * sizeof(double)), *ay = malloc(n * sizeof(double)),
         *az = malloc(n * sizeof(double));
  eng_tree *tref, *tnew;
  eng_tree_new(&tref, NULL, 0);
  eng_tree_new(&tnew, NULL, 0);
  eng_tree_build(tref, p, NULL, 0);
  printf("\nrefit versus rebuild (uniform N = %zu, theta 0.5): particles displaced by "
         "d (random, per axis uniform in [-d, d]) after the build\n",
         n);
  printf("%-8s %12s %12s %12s %12s %12s %12s\n", "d/s", "refit_ms", "walk_ms(rf)", "err(rf)",
         "build_ms", "walk_ms(rb)", "err(rb)");
  const double frac[] = {0.01, 0.1, 0.5, 1.0, 3.0};
  double *x0 = malloc(n * sizeof(double)), *y0 = malloc(n * sizeof(double)),
         *z0 = malloc(n * sizeof(double));
  memcpy(x0, p->x, n * sizeof(double));
  memcpy(y0, p->y, n * sizeof(double));
  memcpy(z0, p->z, n * sizeof(double));
  for (int f = 0; f < 5; f++) {
    memcpy(p->x, x0, n * sizeof(double));
    memcpy(p->y, y0, n * sizeof(double));
    memcpy(p->z, z0, n * sizeof(double));
    eng_tree_build(tref, p, NULL, 0); /* topology of the undisplaced state */
    uint64_t st = 11;
    double d = frac[f] * p->s[0];
    for (size_t i = 0; i < n; i++) {
      p->x[i] += d * (2 * urand(&st) - 1);
      p->y[i] += d * (2 * urand(&st) - 1);
      p->z[i] += d * (2 * urand(&st) - 1);
    }
    ref r;
    make_ref(&r, p, n, NULL);
    double trf = time_build(tref, p, reps, 1);
    row a = measure(tref, p, &r, 0.5, reps, ax, ay, az);
    double tbd = time_build(tnew, p, reps, 0);
    row b = measure(tnew, p, &r, 0.5, reps, ax, ay, az);
    printf("%-8.2f %12.2f %12.2f %12.3e %12.2f %12.2f %12.3e\n", frac[f], trf, a.walk_ms, a.err,
           tbd, b.walk_ms, b.err);
    free_ref(&r);
  }
  memcpy(p->x, x0, n * sizeof(double));
  memcpy(p->y, y0, n * sizeof(double));
  memcpy(p->z, z0, n * sizeof(double));
  free(x0);
  free(y0);
  free(z0);
  eng_tree_free(tref);
  eng_tree_free(tnew);
  free(ax);
  free(ay);
  free(az);
}

int main(int argc, char **argv)
{
  int quick = argc > 1 && strcmp(argv[1], "quick") == 0;
  eng_particles u4, h4;
  uniform(&u4, 10000, 1000.0, 1);
  double err_u4, err_h4, err;
  double ms_u4 = bench_body("uniform sphere", &u4, 1, 15, &err_u4);
  hcp(&h4, 1000.0, 40.0);
  double ms_h4 = bench_body("HCP sphere (settled-pile stand-in)", &h4, 1, 15, &err_h4);
  bench_refit(&u4, 9);
  if (!quick) {
    eng_particles u5, h5;
    uniform(&u5, 100000, 1000.0, 2);
    bench_body("uniform sphere", &u5, 0, 3, &err);
    hcp(&h5, 1000.0, 40.0 * cbrt(11577.0 / 100000.0));
    bench_body("HCP sphere (settled-pile stand-in)", &h5, 0, 3, &err);
    release(&u5);
    release(&h5);
  }
  printf("\nN = 1e4, theta 0.5, build + walk: uniform %.2f ms (rms err %.2e), HCP %.2f ms "
         "(rms err %.2e)\n",
         ms_u4, err_u4, ms_h4, err_h4);
  printf("bench gravity ms_per_eval_1e4=%.2f rms_err=%.2e theta=0.5\n", ms_u4, err_u4);
  release(&u4);
  release(&h4);
  return 0;
}
