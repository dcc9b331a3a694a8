/* Set-up shared by the contact tests, on the one test harness (tests/common/check.h):
 * allocation, sim creation and stepping that bail out on failure, lookup by id, a
 * normal-only material. Header-only so that each test stays one program. */
#ifndef RUBBLE_TC_H
#define RUBBLE_TC_H

#include "../common/check.h"

/* the contact tests' random inputs: one stream, seeded once (splitmix64) */
static uint64_t tc_rng_state = 0x1234567887654321ull;
__attribute__((unused)) static double tc_uniform(void) { return check_uniform(&tc_rng_state); }

__attribute__((unused)) static void tc_alloc(eng_particles *p, size_t n)
{
  char err[256];
  if (eng_particles_alloc(p, n, err, sizeof err) != ENG_OK) check_bail("alloc: %s", err);
}

__attribute__((unused)) static eng_sim *tc_new(const eng_config *cfg, const eng_particles *p)
{
  char err[512];
  eng_sim *sim = NULL;
  eng_status st = eng_sim_new(&sim, cfg, p, err, sizeof err);
  if (st != ENG_OK) check_bail("eng_sim_new: %s: %s", eng_status_name(st), err);
  return sim;
}

__attribute__((unused)) static void tc_run(eng_sim *sim, long n)
{
  char err[512];
  eng_status st = eng_sim_run(sim, n, NULL, 0, NULL, err, sizeof err);
  if (st != ENG_OK) check_bail("eng_sim_run: %s: %s", eng_status_name(st), err);
}

/* index of the particle with this id in the sim's (re-sorted) order */
__attribute__((unused)) static size_t tc_find(const eng_particles *p, uint64_t id)
{
  for (size_t i = 0; i < p->n; i++)
    if (p->id[i] == id) return i;
  check_bail("id %llu not found", (unsigned long long)id);
}

/* A material with everything but the normal spring-dashpot off. */
__attribute__((unused)) static void tc_material_normal_only(eng_material *m, double k_n, double eps)
{
  eng_material_default(m);
  m->k_n = k_n;
  m->k_s = 2.0 / 7.0 * k_n;
  m->eps_n = m->eps_s = eps;
  m->mu_s = m->mu_r = m->mu_t = 0;
  m->beta = 0;
}

#endif
