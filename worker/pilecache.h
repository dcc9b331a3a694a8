/* The settled progenitor cache (docs/design.md section 3.5): packings/<key>.h5, keyed by the
 * XXH3-128 of the canonical JSON of the pile's parameters, written atomically and
 * shared by every job with the same pile. */
#ifndef RUBBLE_WRK_PILECACHE_H
#define RUBBLE_WRK_PILECACHE_H

#include <cjson/cJSON.h>
#include "engine.h"
#include "job.h"

/* The parameters that determine the settled pile, in canonical form (caller frees
 * with cJSON_Delete). */
cJSON *wrk_pile_params(const wrk_job *job);
/* key = XXH3-128 hex of the canonical text of wrk_pile_params(job). 0 or -1. */
int wrk_pile_key(const wrk_job *job, char key[33]);

/* Loads dir/<key>.h5 into p (allocated here). Returns 1 on a hit, 0 when absent, -1
 * when present but unusable (err says why; the caller rebuilds). */
int wrk_pile_load(const char *dir, const char *key, eng_particles *p, char *err, size_t errlen);
/* Stores p as dir/<key>.h5 (temporary file, fsync, rename). params_json is recorded in
 * the file so that a reader can tell what it is. 0 or -1 with err. */
int wrk_pile_store(const char *dir, const char *key, const char *params_json,
                   const eng_particles *p, char *err, size_t errlen);

struct wrk_pile_info;

/* Health-check cache (pile.h wrk_pile_health): dir/<pile key>.health-<key>.json, so that
 * the jobs sharing pile and numerics do not repeat the check. key = XXH3-128 of the
 * canonical text naming the pile key, the engine's physics and pile versions, nsteps and
 * every field of cfg that the check uses (doubles in %a: exact bits). 0 or -1. */
int wrk_health_key(const char *pile_key, const eng_config *cfg, long nsteps, char key[33]);
/* 1 and info's health fields filled on a hit (numbers round-trip exactly, so a hit gives
 * the bits of a recomputation); 0 when absent or unusable (the caller recomputes). */
int wrk_health_load(const char *dir, const char *pile_key, const char *key,
                    struct wrk_pile_info *info);
/* Atomic store (temporary file, fsync, rename). 0 or -1 with err. */
int wrk_health_store(const char *dir, const char *pile_key, const char *key,
                     const struct wrk_pile_info *info, char *err, size_t errlen);

#endif
