/* The planet's tide in the frame that rides the Kepler orbit (docs/design.md section 3.4).
 *
 * a_i = -GM (R + r)/s^3 + GM R/R^3 with s = |R + r| is exact, but for |r| << |R| the two
 * terms agree to ~|r|/|R| ~ 1e-5 and the difference would lose five digits. Rewrite:
 *
 *   a_i = -GM [ r/s^3 + R (1/s^3 - 1/R^3) ],
 *   1/s^3 - 1/R^3 = (R^3 - s^3)/(s^3 R^3) = (R - s)(R^2 + R s + s^2)/(s^3 R^3),
 *   R - s = (R^2 - s^2)/(R + s) = -(2 R.r + r.r)/(R + s),
 *
 * so that only 2 R.r + r.r, formed from the small offsets directly, carries the
 * difference: the result is accurate to round-off relative to the tidal term itself. */
#include <math.h>
#include "engine.h"

void eng_tide_accel(const eng_orbit *o, double t, const eng_particles *p, double *ax, double *ay,
                    double *az)
{
  double R[3];
  eng_orbit_state(o, t, R, NULL);
  double R2 = R[0] * R[0] + R[1] * R[1] + R[2] * R[2];
  double Rm = sqrt(R2), R3 = R2 * Rm, gm = o->gm;
  for (size_t i = 0; i < p->n; i++) {
    double x = p->x[i], y = p->y[i], z = p->z[i];
    double sx = R[0] + x, sy = R[1] + y, sz = R[2] + z;
    double s2 = sx * sx + sy * sy + sz * sz, s = sqrt(s2), s3 = s2 * s;
    double w = 2.0 * (R[0] * x + R[1] * y + R[2] * z) + (x * x + y * y + z * z);
    /* 1/s^3 - 1/R^3 */
    double d = -w * (R2 + Rm * s + s2) / ((Rm + s) * s3 * R3);
    double is3 = 1.0 / s3;
    ax[i] -= gm * (x * is3 + R[0] * d);
    ay[i] -= gm * (y * is3 + R[1] * d);
    az[i] -= gm * (z * is3 + R[2] * d);
  }
}
