/* Snapshots snap_NNNN.h5 (GADGET/SWIFT-like layout, schemas/protocol.md "Files") and
 * their XDMF sidecars. */
#ifndef RUBBLE_WRK_SNAPSHOT_H
#define RUBBLE_WRK_SNAPSHOT_H

#include <stddef.h>
#include <stdint.h>
#include "engine.h"

typedef struct wrk_snapinfo {
  double time;               /* simulation (orbit) time, s */
  long step;                 /* engine step count */
  double planet_pos[3];      /* planet centre in the frame riding the orbit (-R(t)), m */
  const char *job_json;      /* the job as given (canonical), for /Parameters */
  const char *resolved_json; /* the job with defaults filled, for /Parameters */
} wrk_snapinfo;

/* Writes the particles (in increasing id) to path atomically (temporary name, rename).
 * clump_ids (indexed like p, may be NULL: -1) labels each particle's clump.
 * Returns 0, or -1 with a sentence in err. */
int wrk_snapshot_write(const char *path, const eng_particles *p, const int64_t *clump_ids,
                       const wrk_snapinfo *info, char *err, size_t errlen);

/* dir/snap_NNNN.xmf for the snapshot dir/snap_NNNN.h5 of n particles at time t. */
int wrk_xdmf_snapshot(const char *dir, int index, size_t n, double t, char *err, size_t errlen);
/* dir/series.xmf: a temporal collection over dir/snap_0000.h5 .. snap_<count-1>.h5
 * (times and sizes read from their headers). Written atomically. */
int wrk_xdmf_series(const char *dir, int count, char *err, size_t errlen);

#endif
