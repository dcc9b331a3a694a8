/* Building the progenitor for a job: the packing, spin-up and settling of the engine
 * (eng_pack.h) behind one call, plus the cache lookup (pilecache.h). */
#ifndef RUBBLE_WRK_PILE_H
#define RUBBLE_WRK_PILE_H

#include "engine.h"
#include "job.h"
#include "protocol.h"

typedef struct wrk_pile_info {
  char key[33];                  /* cache key */
  int cache_hit;                 /* 1: loaded from the cache */
  char builder[128];             /* what built it, for the result's settings */
  double energy_err;             /* relative energy error of the settle phase (NAN: not known) */
  double angmom_err;             /* relative angular-momentum error of the settle phase (NAN) */
  double energy_dissipated_frac; /* (E_0 - E_end)/|E_0| over the same check (NAN) */
  long health_steps;             /* steps of that check (0: not run) */
} wrk_pile_info;

/* Steps of the isolated health check (docs/design.md 3.6 "numerical health"). The energy error of
 * kick-drift-kick on the contact springs oscillates with the contact time t_c, which is
 * 30-50 steps at the allowed h: 2000 steps sample ~40-65 contact periods, enough to see
 * the bounded oscillation's largest excursion, for ~0.1-1 % of a flyby's steps
 * (~1e5-1.7e6; at N = 1e4 about 5 s of the run's hour). A fixed count (not a fraction of
 * the dynamical time, ~2500 s = 8e4 steps) keeps the cost bounded and the check the same
 * for every job that shares pile and numerics. */
#define WRK_HEALTH_STEPS 2000L

/* The engine builder's parameters for this job (eng_pack.h defaults for the numerics). */
void wrk_pile_engine_params(const wrk_job *job, eng_pile_params *pp);
/* Fetches the settled, spun-up pile for job from packings_dir (or builds it with
 * eng_pile_build, cb/user its progress callback, and stores it). p is allocated here.
 * Returns 0, or -1 with err and *kind a wrk_err (WRK_ERR_PHYSICAL: the body does not hold
 * P0; WRK_ERR_STOPPED: the callback asked to stop). */
int wrk_pile_get(const wrk_job *job, const char *packings_dir, eng_particles *p,
                 wrk_pile_info *info, eng_pile_progress_fn cb, void *user, wrk_err *kind, char *err,
                 size_t errlen);

/* Numerical health of the settled pile p under the job's own numerics cfg (h, material,
 * gravity, theta, K, skin; the tide, uniform field and central pull are switched off and
 * t0 = 0): nsteps steps (rounded up to a multiple of K) on a private copy, sampling
 * eng_sim_energy after every K-block. Fills info->angmom_err = |L_end - L_0|/|L_0| (about
 * the centre of mass, orbital + spin), info->energy_err = the largest rise of E_total above
 * its running minimum / |E_0| (0 when monotone: with eps < 1 the energy may only fall),
 * info->energy_dissipated_frac = (E_0 - E_end)/|E_0| and info->health_steps. Deterministic
 * (same bits for the same pile and numerics). Returns 0, or -1 with err (info unchanged). */
int wrk_pile_health(const eng_config *cfg, const eng_particles *p, long nsteps, wrk_pile_info *info,
                    char *err, size_t errlen);
/* Polled every step: heartbeats and stop requests; nonzero stops (-1, "stopped on request"). */
typedef int (*wrk_poll_fn)(void *user);
/* The same, polling poll (may be NULL) after every step. */
int wrk_pile_health_poll(const eng_config *cfg, const eng_particles *p, long nsteps,
                         wrk_poll_fn poll, void *user, wrk_pile_info *info, char *err,
                         size_t errlen);
/* The same, through the health cache of packings_dir (pilecache.h) under info->key:
 * computed and stored on a miss, read back on a hit (same bits). Sets *hit. A store that
 * fails only costs a recomputation next time (said on stderr). 0 or -1 with err. */
int wrk_pile_health_cached(const eng_config *cfg, const eng_particles *p, long nsteps,
                           const char *packings_dir, wrk_pile_info *info, int *hit,
                           wrk_poll_fn poll, void *user, char *err, size_t errlen);

#endif
