/* Private: the softened pair kernel shared by direct summation and the tree's exact
 * particle-particle sum (see eng_gravity.h for the kernel and its support).
 *
 * Cubic-spline softening, GADGET-2 form (Springel 2005, eqs. A1-A2 of Springel,
 * Yoshida & White 2001) with support hs (= s_i + s_j) and u = r/hs:
 *   u < 1/2:      fac = hs^-3 (32/3 + u^2 (32 u - 192/5))
 *                 pot = hs^-1 (-14/5 + u^2 (16/3 + u^2 (32/5 u - 48/5)))
 *   1/2 <= u < 1: fac = hs^-3 (64/3 - 48 u + 192/5 u^2 - 32/3 u^3) - 1/(15 r^3)
 *                 pot = hs^-1 (-16/5 + u^2 (32/3 + u (-16 + u (48/5 - 32/15 u)))) + 1/(15 r)
 *   u >= 1:       fac = 1/r^3, pot = -1/r   (exactly Newtonian).
 * Both pieces join continuously at u = 1/2 and u = 1 (fac = 1/r^3, pot = -1/r at u = 1). */
#ifndef RUBBLE_GRAVITY_KERNEL_H
#define RUBBLE_GRAVITY_KERNEL_H

#include <math.h>
#include "engine.h"

/* r2 > 0 required when r2 >= hs^2 (never called on a particle with itself). */
static inline void eng_grav_pair(double r2, double hs, double *fac, double *pot)
{
  if (r2 >= hs * hs) {
    double rinv = 1.0 / sqrt(r2);
    *fac = rinv * rinv * rinv;
    *pot = -rinv;
    return;
  }
  double hinv = 1.0 / hs, r = sqrt(r2), u = r * hinv, u2 = u * u;
  double h3 = hinv * hinv * hinv;
  if (u < 0.5) {
    *fac = h3 * (32.0 / 3.0 + u2 * (32.0 * u - 192.0 / 5.0));
    *pot = hinv * (-14.0 / 5.0 + u2 * (16.0 / 3.0 + u2 * (32.0 / 5.0 * u - 48.0 / 5.0)));
  } else {
    double rinv = 1.0 / r;
    *fac = h3 * (64.0 / 3.0 - 48.0 * u + 192.0 / 5.0 * u2 - 32.0 / 3.0 * u2 * u) -
           rinv * rinv * rinv / 15.0;
    *pot = hinv * (-16.0 / 5.0 +
                   u2 * (32.0 / 3.0 + u * (-16.0 + u * (48.0 / 5.0 - 32.0 / 15.0 * u)))) +
           rinv / 15.0;
  }
}

/* gravity.c: positions, masses and radii finite, m >= 0, s > 0; names the first bad
 * particle and field. */
eng_status eng_gravity_check_particles(const eng_particles *p, char *err, size_t errlen);

#endif
