/* The result line (schemas/result.schema.json) from the engine's outcome analysis. */
#ifndef RUBBLE_WRK_RESULT_H
#define RUBBLE_WRK_RESULT_H

#include <cjson/cJSON.h>
#include "engine.h"
#include "bound.h"
#include "series.h"

typedef struct wrk_run_stats {
  double t_end; /* s */
  long steps;
  double wall;             /* s, this job incl. earlier (checkpointed) attempts */
  double energy_err;       /* relative, NAN when not defined */
  double angmom_err;       /* relative, NAN when not defined */
  double max_overlap_frac; /* max overlap / smaller radius */
  double m0;               /* kg */
  size_t n0;
  char state_hash[33]; /* XXH3-128 of the final state in id order */
  double cpu;          /* s, CPU time of the worker process on this job, earlier attempts incl. */
  const eng_shape *progenitor;  /* the settled pile before the encounter; NULL when unknown */
  const wrk_series_row *series; /* series.h5's rows (NULL, 0: none) */
  long n_series;
  const wrk_bound_row *bound; /* n_series rows of the bound particles (NULL: none) */
  long bound_every;           /* rows with a bound record: every bound_every-th and the last */
} wrk_run_stats;

/* Rows of the series in a result line at most: a longer series.h5 is thinned evenly (its
 * last row kept), so that the line stays far below the protocol's 1 MiB (~280 bytes a row). */
#define WRK_RESULT_SERIES_MAX 1500

/* {"type":"result","job":..., the flat scalars, "fragments":[...]}; settings is added
 * as is (ownership passes to the result). */
cJSON *wrk_result_build(const char *job_id, const eng_outcome *o, const wrk_run_stats *st,
                        cJSON *settings);
/* XXH3-128 hex of positions, velocities and spins in increasing id: equal hashes mean a
 * bit-identical state. */
void wrk_state_hash(const eng_particles *p, char out[33]);

#endif
