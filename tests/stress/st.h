/* Set-up shared by the stress and skip tests, on the one test harness
 * (tests/common/check.h). Header-only so that each test stays one program. */
#ifndef RUBBLE_ST_H
#define RUBBLE_ST_H

#include "../common/check.h"

/* n particles at rest at the origin, m = s = 1, ids 0..n-1: the caller places them
 * (and frees them with eng_particles_free or check_particles_free) */
__attribute__((unused)) static void st_alloc(eng_particles *p, size_t n)
{
  *p = check_particles(n);
  for (size_t i = 0; i < n; i++) p->m[i] = p->s[i] = 1;
}

/* eng_sim_new or bail out */
__attribute__((unused)) static eng_sim *st_new(const eng_config *cfg, const eng_particles *p)
{
  char err[512];
  eng_sim *sim = NULL;
  eng_status st = eng_sim_new(&sim, cfg, p, err, sizeof err);
  if (st != ENG_OK) check_bail("eng_sim_new: %s: %s", eng_status_name(st), err);
  return sim;
}

/* index of the particle with this id in the sim's (re-sorted) order, or bail out */
__attribute__((unused)) static size_t st_find(const eng_particles *p, uint64_t id)
{
  for (size_t i = 0; i < p->n; i++)
    if (p->id[i] == id) return i;
  check_bail("id %llu not found", (unsigned long long)id);
}

#endif
