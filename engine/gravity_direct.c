/* Direct O(N^2) self-gravity with the spline softening of gravity_kernel.h: the
 * reference the tree is tested and benchmarked against (STYLE: keep the simple version
 * next to the fast one). Each pair is visited once and both partners get their share,
 * so sum m a = 0 to round-off. */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "engine.h"
#include "gravity_kernel.h"

eng_status eng_gravity_direct(const eng_particles *p, double G, double *ax, double *ay, double *az,
                              double *pot, char *err, size_t errlen)
{
  if (!(isfinite(G) && G > 0.0)) {
    if (err) snprintf(err, errlen, "G: must be > 0 and finite, got %g", G);
    return ENG_ERR_CONFIG;
  }
  eng_status st = eng_gravity_check_particles(p, err, errlen);
  if (st != ENG_OK) return st;
  size_t n = p->n;
  memset(ax, 0, n * sizeof *ax);
  memset(ay, 0, n * sizeof *ay);
  memset(az, 0, n * sizeof *az);
  double w = 0.0;
  for (size_t i = 0; i < n; i++) {
    double xi = p->x[i], yi = p->y[i], zi = p->z[i], mi = p->m[i], si = p->s[i];
    double axi = 0.0, ayi = 0.0, azi = 0.0, wi = 0.0;
    for (size_t j = i + 1; j < n; j++) {
      double dx = p->x[j] - xi, dy = p->y[j] - yi, dz = p->z[j] - zi;
      double r2 = dx * dx + dy * dy + dz * dz, fac, ph;
      eng_grav_pair(r2, si + p->s[j], &fac, &ph);
      double mj = p->m[j];
      axi += mj * fac * dx;
      ayi += mj * fac * dy;
      azi += mj * fac * dz;
      ax[j] -= mi * fac * dx;
      ay[j] -= mi * fac * dy;
      az[j] -= mi * fac * dz;
      wi += mj * ph;
    }
    ax[i] += axi;
    ay[i] += ayi;
    az[i] += azi;
    w += mi * wi;
  }
  for (size_t i = 0; i < n; i++) {
    ax[i] *= G;
    ay[i] *= G;
    az[i] *= G;
  }
  if (pot) *pot = G * w;
  return ENG_OK;
}
