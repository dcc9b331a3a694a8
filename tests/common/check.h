/* The one harness of the C tests: TAP output, floating-point traps, a deterministic
 * random generator and a particle allocator. Header-only, so each test stays one
 * program; register it with `protocol: 'tap'`.
 *
 *   check_traps();                         NaN, division by zero, overflow stop the test
 *   CHECK(x == 2, "x = %d", x);            "ok 1 - x = 2" or "not ok 1 - x = 2"
 *   if (!check(ok, "...")) ...             the same as a function, returning ok
 *   check_note("t_c = %g s", tc);          "# t_c = ... s": anything else a test says
 *   check_bail("cannot set up: %s", err);  "Bail out! ...", exit 1
 *   return check_done();                   the plan "1..N"; 0 when every check passed
 *   eng_particles p = check_particles(n);  zeroed, ids 0..n-1; check_particles_free(&p)
 *
 * Everything a test writes on stdout must be one of these lines: TAP readers (meson)
 * reject anything else. The expected values of the checks come from the physics,
 * derived in each test's comment, never from a previous run. */
#ifndef RUBBLE_TEST_CHECK_H
#define RUBBLE_TEST_CHECK_H

#define _GNU_SOURCE
#include <fenv.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "engine.h"

/* ---- TAP ---- */

static int check_count, check_failures;

__attribute__((format(printf, 2, 3), unused)) static int check(int ok, const char *fmt, ...)
{
  va_list ap;
  va_start(ap, fmt);
  printf("%s %d - ", ok ? "ok" : "not ok", ++check_count);
  vprintf(fmt, ap);
  printf("\n");
  va_end(ap);
  fflush(stdout);
  check_failures += !ok;
  return ok;
}

#define CHECK(cond, ...) check((cond) != 0, __VA_ARGS__)

__attribute__((format(printf, 1, 2), unused)) static void check_note(const char *fmt, ...)
{
  va_list ap;
  va_start(ap, fmt);
  printf("# ");
  vprintf(fmt, ap);
  printf("\n");
  va_end(ap);
  fflush(stdout);
}

__attribute__((format(printf, 1, 2), noreturn, unused)) static void check_bail(const char *fmt, ...)
{
  va_list ap;
  va_start(ap, fmt);
  printf("Bail out! ");
  vprintf(fmt, ap);
  printf("\n");
  va_end(ap);
  exit(1);
}

__attribute__((unused)) static int check_done(void)
{
  printf("1..%d\n", check_count);
  return check_failures ? 1 : 0;
}

/* ---- floating-point traps: a NaN stops the test where it is born ---- */

__attribute__((unused)) static void check_traps(void)
{
  feenableexcept(FE_INVALID | FE_DIVBYZERO | FE_OVERFLOW);
}

/* ---- random numbers: splitmix64 (Steele, Lea & Flood 2014), deterministic and the same
 * on every platform; the test's inputs, never the engine's own generator ---- */

__attribute__((unused)) static uint64_t check_rand(uint64_t *state)
{
  uint64_t z = (*state += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

/* [0, 1), 53 random bits */
__attribute__((unused)) static double check_uniform(uint64_t *state)
{
  return (double)(check_rand(state) >> 11) * 0x1.0p-53;
}

/* ---- particles: allocated here with calloc, so that a test depends on nothing of the
 * engine but what it tests (eng_particles_free frees them too) ---- */

/* n particles, every value 0, ids 0..n-1. Out of memory bails out. */
__attribute__((unused)) static eng_particles check_particles(size_t n)
{
  eng_particles q, *p = &q;
  memset(p, 0, sizeof *p);
  size_t c = n ? n : 1;
  double **d[] = {&p->x,  &p->y,  &p->z,  &p->vx, &p->vy, &p->vz, &p->wx, &p->wy, &p->wz,
                  &p->fx, &p->fy, &p->fz, &p->tx, &p->ty, &p->tz, &p->m,  &p->s};
  for (size_t k = 0; k < sizeof d / sizeof d[0]; k++)
    if (!(*d[k] = calloc(c, sizeof(double)))) check_bail("out of memory for %zu particles", n);
  p->fixed = calloc(c, 1);
  p->id = calloc(c, sizeof *p->id);
  if (!p->fixed || !p->id) check_bail("out of memory for %zu particles", n);
  for (size_t i = 0; i < n; i++) p->id[i] = i;
  p->n = n;
  p->cap = c;
  return q;
}

__attribute__((unused)) static void check_particles_free(eng_particles *p)
{
  double *d[] = {p->x,  p->y,  p->z,  p->vx, p->vy, p->vz, p->wx, p->wy, p->wz,
                 p->fx, p->fy, p->fz, p->tx, p->ty, p->tz, p->m,  p->s};
  for (size_t k = 0; k < sizeof d / sizeof d[0]; k++) free(d[k]);
  free(p->fixed);
  free(p->id);
  memset(p, 0, sizeof *p);
}

/* Swaps particles i and j in every array (order-independence tests). */
__attribute__((unused)) static void check_particles_swap(eng_particles *p, size_t i, size_t j)
{
  double *d[] = {p->x,  p->y,  p->z,  p->vx, p->vy, p->vz, p->wx, p->wy, p->wz,
                 p->fx, p->fy, p->fz, p->tx, p->ty, p->tz, p->m,  p->s};
  for (size_t k = 0; k < sizeof d / sizeof d[0]; k++) {
    double t = d[k][i];
    d[k][i] = d[k][j];
    d[k][j] = t;
  }
  uint64_t t = p->id[i];
  p->id[i] = p->id[j];
  p->id[j] = t;
  uint8_t f = p->fixed[i];
  p->fixed[i] = p->fixed[j];
  p->fixed[j] = f;
}

/* A random permutation of the particles (Fisher-Yates), deterministic in seed. */
__attribute__((unused)) static void check_particles_shuffle(eng_particles *p, uint64_t seed)
{
  for (size_t i = p->n; i > 1; i--) {
    size_t j = (size_t)(check_uniform(&seed) * (double)i);
    check_particles_swap(p, i - 1, j);
  }
}

/* n points uniform in a ball of radius R (rejection from the cube), total mass M,
 * radius s each, at rest; p is allocated here. */
__attribute__((unused)) static void check_uniform_ball(eng_particles *p, size_t n, double R,
                                                       double M, double s, uint64_t seed)
{
  *p = check_particles(n);
  uint64_t st = seed;
  for (size_t i = 0; i < n; i++) {
    double x, y, z;
    do {
      x = 2.0 * check_uniform(&st) - 1.0;
      y = 2.0 * check_uniform(&st) - 1.0;
      z = 2.0 * check_uniform(&st) - 1.0;
    } while (x * x + y * y + z * z > 1.0);
    p->x[i] = R * x;
    p->y[i] = R * y;
    p->z[i] = R * z;
    p->m[i] = M / (double)n;
    p->s[i] = s;
  }
}

/* Total mass, kg. */
__attribute__((unused)) static double check_total_mass(const eng_particles *p)
{
  double m = 0;
  for (size_t i = 0; i < p->n; i++) m += p->m[i];
  return m;
}

/* Largest overlap / smaller radius over all pairs (O(N^2) with a cut on x). */
__attribute__((unused)) static double check_max_overlap(const eng_particles *p)
{
  double worst = 0.0;
  for (size_t i = 0; i < p->n; i++) {
    for (size_t j = i + 1; j < p->n; j++) {
      double dx = p->x[i] - p->x[j];
      if (fabs(dx) > p->s[i] + p->s[j]) continue;
      double dy = p->y[i] - p->y[j], dz = p->z[i] - p->z[j];
      double d = sqrt(dx * dx + dy * dy + dz * dz), x = p->s[i] + p->s[j] - d;
      if (x / fmin(p->s[i], p->s[j]) > worst) worst = x / fmin(p->s[i], p->s[j]);
    }
  }
  return worst;
}

/* sqrt(mean_i |a_i - b_i|^2 / |b_i|^2) of two fields of 3-vectors. */
__attribute__((unused)) static double check_rms_rel(size_t n, const double *ax, const double *ay,
                                                    const double *az, const double *bx,
                                                    const double *by, const double *bz)
{
  double s = 0.0;
  for (size_t i = 0; i < n; i++) {
    double dx = ax[i] - bx[i], dy = ay[i] - by[i], dz = az[i] - bz[i];
    s += (dx * dx + dy * dy + dz * dz) / (bx[i] * bx[i] + by[i] * by[i] + bz[i] * bz[i]);
  }
  return sqrt(s / (double)n);
}

#endif
