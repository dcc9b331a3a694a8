/* Progenitor: cache lookup, else the engine's builder (eng_pile_build: HCP lattice or
 * RCP collapse, then spin-up and settling) and store. */
#define _GNU_SOURCE
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "canon.h"
#include "pile.h"
#include "pilecache.h"

void wrk_pile_engine_params(const wrk_job *job, eng_pile_params *pp)
{
  const wrk_body *b = &job->body;
  eng_pile_default(pp, b->packing == WRK_PACK_HCP ? ENG_PACK_HCP : ENG_PACK_RCP);
  pp->body_radius = b->radius;
  pp->particle_radius = b->particle_radius;
  pp->particle_density = b->particle_density; /* 0 when bulk_density is given */
  pp->bulk_density = b->bulk_density;
  pp->seed = b->seed;
  pp->mat = job->mat;
  pp->period = b->period;
  memcpy(pp->spin_axis, b->spin_axis, sizeof pp->spin_axis);
  pp->spin_principal = b->spin_principal;
  pp->carve = b->carve_centre ? ENG_CARVE_CENTRE : ENG_CARVE_WHOLLY; /* RCP: always centre */
}

int wrk_pile_get(const wrk_job *job, const char *packings_dir, eng_particles *p,
                 wrk_pile_info *info, eng_pile_progress_fn cb, void *user, wrk_err *kind, char *err,
                 size_t errlen)
{
  memset(info, 0, sizeof *info);
  info->energy_err = NAN;
  info->angmom_err = NAN;
  info->energy_dissipated_frac = NAN;
  *kind = WRK_ERR_INTERNAL;
  if (wrk_pile_key(job, info->key) != 0) {
    snprintf(err, errlen, "pile key: out of memory");
    return -1;
  }
  snprintf(info->builder, sizeof info->builder, "eng_pile_build %s (pile v%s), from the cache",
           job->body.packing == WRK_PACK_HCP ? "hcp" : "rcp", ENG_PILE_VERSION);
  char why[600];
  int hit = wrk_pile_load(packings_dir, info->key, p, why, sizeof why);
  if (hit == 1) {
    info->cache_hit = 1;
    return 0;
  }
  if (hit < 0) fprintf(stderr, "rubble-worker: %s; rebuilding it\n", why);
  eng_pile_params pp;
  wrk_pile_engine_params(job, &pp);
  eng_pile_report rep;
  memset(&rep, 0, sizeof rep);
  eng_status st = eng_pile_check(&pp, err, errlen);
  if (st == ENG_OK) st = eng_pile_build(&pp, p, &rep, cb, user, err, errlen);
  if (st != ENG_OK && st != ENG_STOPPED) {
    /* say which phase failed: the engine's sentence names step, particle and cause */
    char m[1024];
    snprintf(m, sizeof m, "building the progenitor pile (eng_pile_build %s): %.900s",
             job->body.packing == WRK_PACK_HCP ? "hcp" : "rcp", err);
    snprintf(err, errlen, "%s", m);
  }
  if (st != ENG_OK) {
    *kind = st == ENG_STOPPED         ? WRK_ERR_STOPPED
            : st == ENG_ERR_NUMERICAL ? WRK_ERR_NUMERICAL
            : st == ENG_ERR_PHYSICAL  ? WRK_ERR_PHYSICAL
            : st == ENG_ERR_NOMEM     ? WRK_ERR_INTERNAL
                                      : WRK_ERR_BAD_INPUT;
    return -1;
  }
  snprintf(
      info->builder, sizeof info->builder, "eng_pile_build %s (pile v%s): N = %zu, settled %.0f s",
      job->body.packing == WRK_PACK_HCP ? "hcp" : "rcp", ENG_PILE_VERSION, rep.n, rep.settle_time);
  cJSON *params = wrk_pile_params(job);
  char *canon = params ? wrk_canon_print(params) : NULL;
  cJSON_Delete(params);
  int r = wrk_pile_store(packings_dir, info->key, canon ? canon : "{}", p, err, errlen);
  free(canon);
  if (r != 0) {
    *kind = WRK_ERR_IO;
    eng_particles_free(p);
    return -1;
  }
  return 0;
}

/* The health check's running record, fed after every K-block (a synchronised state:
 * velocities fully kicked, the self-gravity potential of the positions just reached). */
typedef struct health_acc {
  double e0, emin, rise; /* J */
  double e_end;          /* J */
  long k;                /* sampled every k steps */
  wrk_poll_fn poll;      /* polled every step (heartbeats, stop requests); may be NULL */
  void *user;
} health_acc;

static int health_sample(const eng_sim *sim, void *user)
{
  health_acc *a = user;
  if (a->poll && a->poll(a->user)) return 1;
  if (eng_sim_step_count(sim) % a->k != 0) return 0;
  eng_energy e;
  eng_sim_energy(sim, &e);
  if (e.total < a->emin) a->emin = e.total;
  if (e.total - a->emin > a->rise) a->rise = e.total - a->emin;
  a->e_end = e.total;
  return 0;
}

int wrk_pile_health(const eng_config *cfg, const eng_particles *p, long nsteps, wrk_pile_info *info,
                    char *err, size_t errlen)
{
  return wrk_pile_health_poll(cfg, p, nsteps, NULL, NULL, info, err, errlen);
}

int wrk_pile_health_poll(const eng_config *cfg, const eng_particles *p, long nsteps,
                         wrk_poll_fn poll, void *user, wrk_pile_info *info, char *err,
                         size_t errlen)
{
  eng_config c = *cfg;
  c.tide = 0; /* isolated: the body alone, no planet, no drag, no external field */
  c.g[0] = c.g[1] = c.g[2] = 0;
  c.central_pull = 0;
  c.t0 = 0;
  long k = c.grav_every > 0 ? c.grav_every : 1;
  long n = (nsteps + k - 1) / k * k;
  eng_sim *sim = NULL;
  eng_status st = eng_config_check(&c, p, err, errlen);
  if (st == ENG_OK) st = eng_sim_new(&sim, &c, p, err, errlen);
  if (st != ENG_OK) return -1;
  eng_energy e0;
  eng_sim_energy(sim, &e0);
  health_acc a = {e0.total, e0.total, 0, e0.total, k, poll, user};
  st = eng_sim_run(sim, n, health_sample, 1, &a, err, errlen);
  if (st == ENG_STOPPED) snprintf(err, errlen, "stopped on request");
  eng_energy e1;
  eng_sim_energy(sim, &e1);
  eng_sim_free(sim);
  if (st != ENG_OK) return -1;
  double dl[3] = {e1.l_com[0] - e0.l_com[0], e1.l_com[1] - e0.l_com[1], e1.l_com[2] - e0.l_com[2]};
  double l0 =
      sqrt(e0.l_com[0] * e0.l_com[0] + e0.l_com[1] * e0.l_com[1] + e0.l_com[2] * e0.l_com[2]);
  double ae = fabs(a.e0);
  /* a body that does not spin has no angular momentum to compare with: not defined */
  info->angmom_err = l0 > 0 ? sqrt(dl[0] * dl[0] + dl[1] * dl[1] + dl[2] * dl[2]) / l0 : NAN;
  info->energy_err = ae > 0 ? a.rise / ae : NAN;
  info->energy_dissipated_frac = ae > 0 ? (a.e0 - a.e_end) / ae : NAN;
  info->health_steps = n;
  return 0;
}

int wrk_pile_health_cached(const eng_config *cfg, const eng_particles *p, long nsteps,
                           const char *packings_dir, wrk_pile_info *info, int *hit,
                           wrk_poll_fn poll, void *user, char *err, size_t errlen)
{
  char key[33];
  *hit = 0;
  if (wrk_health_key(info->key, cfg, nsteps, key) != 0) {
    snprintf(err, errlen, "health key: out of memory");
    return -1;
  }
  if (wrk_health_load(packings_dir, info->key, key, info) == 1) {
    *hit = 1;
    return 0;
  }
  if (wrk_pile_health_poll(cfg, p, nsteps, poll, user, info, err, errlen) != 0) return -1;
  char why[600];
  if (wrk_health_store(packings_dir, info->key, key, info, why, sizeof why) != 0)
    fprintf(stderr, "rubble-worker: %s\n", why);
  return 0;
}
