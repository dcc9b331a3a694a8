/* Shared helpers of the stress and skip tests: the contact tests' traps,
 * checks and set-up (tests/contact/tc.h), and a zero-filled particle set.
 * Header-only so that each test stays one program. */
#ifndef RUBBLE_ST_H
#define RUBBLE_ST_H

#include "../contact/tc.h"

/* n particles at rest at the origin, m = s = 1, ids 0..n-1: the caller places them */
__attribute__((unused)) static void st_alloc(eng_particles *p, size_t n)
{
  tc_alloc(p, n);
  p->n = n;
  for (size_t i = 0; i < n; i++) {
    p->x[i] = p->y[i] = p->z[i] = p->vx[i] = p->vy[i] = p->vz[i] = 0;
    p->wx[i] = p->wy[i] = p->wz[i] = p->fx[i] = p->fy[i] = p->fz[i] = 0;
    p->tx[i] = p->ty[i] = p->tz[i] = 0;
    p->m[i] = 1;
    p->s[i] = 1;
    p->fixed[i] = 0;
    p->id[i] = i;
  }
}

#endif
