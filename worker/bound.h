/* The bound-particle series (ZM20 section 3.1: "the values of the elongation and spin
 * period were calculated using a clump of particles that eventually form the largest
 * remnant", the paper's "bound particles"). The set is known only at the run's end, so
 * the run keeps, at series rows, every particle's state in a scratch file bound.rows
 * (positions and velocities about the largest clump's centre of mass, and spins, as
 * float32, in increasing id); at the end the final LR's particles are picked out of each
 * record and their shape and spin computed (engine/track.c, eng_shape_compute). The file
 * goes once the result is written.
 *
 * Cost: 36 bytes per particle per record plus 56 per record, at most WRK_BOUND_MAX_RECORDS
 * records (every bound_every-th series row): 540 MB at N = 10,000, 10 MB at N = 190, on
 * disk while the run lasts; the end's pass is O(records x N), far below one step's cost per
 * record. float32 offsets keep positions to ~1e-7 of a particle's distance from the
 * largest clump (6e-5 m for a 1 km body), below every quantity's printed digits. */
#ifndef RUBBLE_WRK_BOUND_H
#define RUBBLE_WRK_BOUND_H

#include <stdint.h>
#include "engine.h"

#define WRK_BOUND_MAX_RECORDS 1500 /* = the result's series rows (WRK_RESULT_SERIES_MAX) */

/* One series row of the bound particles; have = 0 where the row has no record. */
typedef struct wrk_bound_row {
  int have;
  double eps, alpha1, alpha2, period, omega_hat; /* as in wrk_series_row */
  double com[3];   /* their centre of mass, sim frame, m */
  double distance; /* of that centre to the planet, m (filled by the caller) */
} wrk_bound_row;

/* Appends the record of series row `row` (the state p, ref = the largest clump's centre of
 * mass position and velocity), creating the file with its id list on the first. */
int wrk_bound_append(const char *path, const eng_particles *p, const double ref[6], int64_t row,
                     char *err, size_t errlen);
/* Keeps the records of rows < rows (a resume rewrites what followed its checkpoint);
 * rows = 0 removes the file. */
int wrk_bound_truncate(const char *path, long rows, char *err, size_t errlen);
/* Shape and spin of the particles of clump 0 of cl (found on the final state fin) in each
 * record, into out[row] for row < nrows (out zeroed first: have = 0 elsewhere). Returns the
 * rows filled, 0 when the file does not exist, -1 with err. */
long wrk_bound_series(const char *path, const eng_particles *fin, const eng_clumps *cl,
                      const eng_analysis_params *ap, wrk_bound_row *out, long nrows, char *err,
                      size_t errlen);

#endif
