/* HCP progenitor (docs/design.md section 7): hexagonal close-packed lattice of touching spheres,
 * dx = 2r, dy = sqrt(3) r, dz = (2/3) sqrt(6) r,
 * x = i dx + ((j + k) mod 2) dx/2, y = j dy + (k mod 2) dy/3, z = k dz,
 * site (0, 0, 0) at the body's centre, carved to a sphere of the body radius. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include "engine.h"
#include "pile_internal.h"

static int mod2(int a) { return ((a % 2) + 2) % 2; }

/* Visits every kept site; returns the count. xyz may be NULL (counting pass). */
static size_t hcp_sites(double R, double r, eng_carve carve, double *x, double *y, double *z)
{
  double dx = 2.0 * r, dy = sqrt(3.0) * r, dz = 2.0 / 3.0 * sqrt(6.0) * r;
  double lim = carve == ENG_CARVE_WHOLLY ? R - r : R, lim2 = lim * lim;
  int ni = (int)(R / dx) + 2, nj = (int)(R / dy) + 2, nk = (int)(R / dz) + 2;
  size_t n = 0;
  for (int k = -nk; k <= nk; k++) {
    for (int j = -nj; j <= nj; j++) {
      for (int i = -ni; i <= ni; i++) {
        double px = i * dx + mod2(j + k) * 0.5 * dx, py = j * dy + mod2(k) * dy / 3.0, pz = k * dz;
        if (px * px + py * py + pz * pz > lim2) continue;
        if (x) {
          x[n] = px;
          y[n] = py;
          z[n] = pz;
        }
        n++;
      }
    }
  }
  return n;
}

eng_status eng_pack_hcp(const eng_pile_params *pp, eng_particles *out, char *err, size_t errlen)
{
  eng_status st = eng_pile_check(pp, err, errlen);
  if (st != ENG_OK) return st;
  double R = pp->body_radius, r = pp->particle_radius;
  size_t n = hcp_sites(R, r, pp->carve, NULL, NULL, NULL);
  if (n == 0) {
    if (err) snprintf(err, errlen, "body.radius: %g m holds no sphere of radius %g m", R, r);
    return ENG_ERR_CONFIG;
  }
  st = eng_particles_alloc(out, n, err, errlen);
  if (st != ENG_OK) return st;
  hcp_sites(R, r, pp->carve, out->x, out->y, out->z);
  for (size_t i = 0; i < n; i++) out->s[i] = r;
  eng_pile_set_density(pp, out);
  eng_pile_recentre(out);
  return ENG_OK;
}
