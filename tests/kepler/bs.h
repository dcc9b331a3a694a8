/* Gragg-Bulirsch-Stoer integrator for the tests: an independent, high-accuracy reference
 * for y' = f(t, y) in long double (64-bit mantissa, ~1e-19 unit round-off), so that its
 * own error stays far below the 1e-9 / 1e-8 checks made against it.
 *
 * One step H: modified-midpoint solutions with n_k = 2k substeps (k = 1..KMAX),
 * Aitken-Neville extrapolation in (H/n)^2 (the midpoint error has an h^2 expansion:
 * Gragg 1965); accepted when two successive diagonal entries agree to tol (relative to
 * the size of each 3-vector block of y); otherwise H is halved. Header-only, static functions: include once per test. */
#ifndef RUBBLE_TEST_BS_H
#define RUBBLE_TEST_BS_H
#include <math.h>
#include <string.h>

#define BS_MAXDIM 6
#define BS_KMAX   10

typedef void (*bs_rhs)(long double t, const long double *y, long double *dy, void *user);

static void bs_midpoint(bs_rhs f, void *u, int dim, long double t, const long double *y,
                        long double H, int n, long double *out)
{
  long double h = H / n, z0[BS_MAXDIM], z1[BS_MAXDIM], dy[BS_MAXDIM];
  f(t, y, dy, u);
  for (int i = 0; i < dim; i++) {
    z0[i] = y[i];
    z1[i] = y[i] + h * dy[i];
  }
  for (int m = 1; m < n; m++) {
    f(t + m * h, z1, dy, u);
    for (int i = 0; i < dim; i++) {
      long double z2 = z0[i] + 2.0L * h * dy[i];
      z0[i] = z1[i];
      z1[i] = z2;
    }
  }
  f(t + H, z1, dy, u);
  for (int i = 0; i < dim; i++) out[i] = 0.5L * (z0[i] + z1[i] + h * dy[i]);
}

/* One extrapolated step; returns 1 and writes y(t+H) into yout when converged. */
static int bs_step(bs_rhs f, void *u, int dim, long double t, const long double *y, long double H,
                   long double tol, long double *yout)
{
  long double T[BS_KMAX][BS_MAXDIM];
  /* error relative to the size of each 3-vector (position, velocity), so that neither
   * block's accuracy depends on the units of the other */
  long double scale[BS_MAXDIM / 3 + 1] = {0.0L};
  for (int i = 0; i < dim; i++) scale[i / 3] = fmaxl(scale[i / 3], fabsl(y[i]));
  for (int b = 0; b <= BS_MAXDIM / 3; b++)
    if (scale[b] == 0.0L) scale[b] = 1.0L;
  for (int k = 0; k < BS_KMAX; k++) {
    int nk = 2 * (k + 1);
    bs_midpoint(f, u, dim, t, y, H, nk, T[k]);
    /* Neville: T[k-j] <- T[k-j+1] + (T[k-j+1] - T[k-j]) / ((n_k/n_{k-j})^2 - 1), in place */
    for (int j = k - 1; j >= 0; j--) {
      long double r = (long double)nk / (2 * (j + 1));
      for (int i = 0; i < dim; i++)
        T[j][i] = T[j + 1][i] + (T[j + 1][i] - T[j][i]) / (r * r - 1.0L);
    }
    if (k >= 2) {
      long double errk = 0.0L;
      for (int i = 0; i < dim; i++) errk = fmaxl(errk, fabsl(T[0][i] - T[1][i]) / scale[i / 3]);
      if (errk <= tol) {
        memcpy(yout, T[0], (size_t)dim * sizeof *yout);
        return 1;
      }
    }
  }
  return 0;
}

/* Integrates from t0 to t1 (either direction) with relative tolerance tol per step,
 * starting with step guess *H (updated). Returns the number of steps, -1 on failure. */
static long bs_integrate(bs_rhs f, void *u, int dim, long double t0, long double t1, long double *y,
                         long double *H, long double tol)
{
  long double t = t0, dir = (t1 >= t0) ? 1.0L : -1.0L, h = fabsl(*H);
  long steps = 0;
  while (dir * (t1 - t) > 0.0L) {
    long double hs = fminl(h, dir * (t1 - t)), yn[BS_MAXDIM];
    if (bs_step(f, u, dim, t, y, dir * hs, tol, yn)) {
      t = (hs == dir * (t1 - t)) ? t1 : t + dir * hs;
      memcpy(y, yn, (size_t)dim * sizeof *y);
      steps++;
      if (hs == h) h *= 1.3L;
    } else {
      h = 0.5L * hs;
      if (h < 1e-12L * fabsl(t1 - t0)) return -1;
    }
  }
  *H = h;
  return steps;
}

#endif
