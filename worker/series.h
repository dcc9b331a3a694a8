/* series.h5: one row per output of the largest clump's shape and spin (at that output:
 * not the paper's bound particles, which series.h5 gains at the run's end as the Bound*
 * columns, worker/bound.h). Each append
 * opens, extends and closes the file, so readers can open it between appends while the
 * run goes on (the "close after each append" alternative to SWMR). */
#ifndef RUBBLE_WRK_SERIES_H
#define RUBBLE_WRK_SERIES_H

#include <stdint.h>
#include "bound.h"

typedef struct wrk_series_row {
  double time;      /* simulation time, s */
  int64_t step;     /* engine step count */
  double distance;  /* distance of the largest clump's centre of mass to the planet, m */
  double eps;       /* elongation 1 - (alpha1 + alpha2)/2 */
  double alpha1;    /* c/a */
  double alpha2;    /* b/a */
  double period;    /* spin period, s (inf when not spinning) */
  double omega_hat; /* |w| / sqrt(4 pi rho G / 3) */
  double m_lr;      /* mass of the largest clump at this output, kg */
  int64_t n_lr;     /* their number */
  double kinetic;   /* its kinetic energy about its centre of mass (incl. spins), J */
} wrk_series_row;

#define WRK_SERIES_COLUMNS 11

/* Appends one row (creating the file if needed). Returns 0, or -1 with err. */
int wrk_series_append(const char *path, const wrk_series_row *row, char *err, size_t errlen);
/* Every row of the file into *rows (malloc'd; NULL when none): the row count, 0 when
 * the file does not exist, -1 when it is unreadable. */
long wrk_series_read(const char *path, wrk_series_row **rows);
/* Rows in the file (0 when it does not exist, -1 when unreadable). */
long wrk_series_rows(const char *path);
/* Drops rows beyond `rows` (a resumed run rewrites what followed its checkpoint), in
 * series.h5 and its journal series.h5.rows; a series.h5 that cannot be cut (left
 * half-written by a full disk or a kill) is rebuilt from the journal. rows = 0 removes
 * both (a fresh start). */
int wrk_series_truncate(const char *path, long rows, char *err, size_t errlen);

/* Writes the bound-particle columns Bound* (n rows, NaN where b[i].have = 0) into the
 * series file at the run's end, replacing earlier ones. 0, or -1 with err. */
int wrk_series_write_bound(const char *path, const wrk_bound_row *b, long n, char *err, size_t errlen);

#endif
