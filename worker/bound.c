/* bound.rows (worker/bound.h): a header (magic, particle count n, the n ids increasing)
 * then fixed-size records (row, the reference centre of mass and velocity, n x 9
 * float32: position and velocity about the reference, spin), so a resume cuts it by
 * seeking, as the series journal. */
#define _GNU_SOURCE
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include "bound.h"

static const char MAGIC[8] = {'R', 'B', 'B', 'O', 'U', 'N', 'D', '1'};

typedef struct rec_head {
  int64_t row;
  double ref[6];
} rec_head;

static long head_size(int64_t n) { return (long)(sizeof MAGIC + sizeof(int64_t) + (size_t)n * 8); }
static long rec_size(int64_t n) { return (long)(sizeof(rec_head) + (size_t)n * 9 * sizeof(float)); }

static int read_head(FILE *f, int64_t *n, uint64_t **ids)
{
  char m[8];
  if (fread(m, 1, 8, f) != 8 || memcmp(m, MAGIC, 8) || fread(n, sizeof *n, 1, f) != 1 || *n <= 0 ||
      *n > (int64_t)1 << 32)
    return -1;
  if (!ids) return 0;
  *ids = malloc((size_t)*n * sizeof **ids);
  if (!*ids || fread(*ids, sizeof **ids, (size_t)*n, f) != (size_t)*n) {
    free(*ids);
    *ids = NULL;
    return -1;
  }
  return 0;
}

int wrk_bound_append(const char *path, const eng_particles *p, const double ref[6], int64_t row,
                     char *err, size_t errlen)
{
  eng_id_index *ix = eng_id_index_build(p);
  float *v = malloc((p->n ? p->n : 1) * 9 * sizeof *v);
  FILE *f = fopen(path, "ab");
  int r = ix && v && f ? 0 : -1;
  int64_t n = (int64_t)p->n;
  if (r == 0 && ftell(f) == 0) { /* a new file: its header */
    r = fwrite(MAGIC, 1, 8, f) == 8 && fwrite(&n, sizeof n, 1, f) == 1 ? 0 : -1;
    for (size_t k = 0; r == 0 && k < p->n; k++)
      if (fwrite(&ix[k].id, sizeof ix[k].id, 1, f) != 1) r = -1;
  }
  for (size_t k = 0; r == 0 && k < p->n; k++) {
    size_t i = ix[k].idx;
    float *o = v + 9 * k;
    o[0] = (float)(p->x[i] - ref[0]), o[1] = (float)(p->y[i] - ref[1]), o[2] = (float)(p->z[i] - ref[2]);
    o[3] = (float)(p->vx[i] - ref[3]), o[4] = (float)(p->vy[i] - ref[4]), o[5] = (float)(p->vz[i] - ref[5]);
    o[6] = (float)p->wx[i], o[7] = (float)p->wy[i], o[8] = (float)p->wz[i];
  }
  rec_head h = {row, {ref[0], ref[1], ref[2], ref[3], ref[4], ref[5]}};
  if (r == 0 && (fwrite(&h, sizeof h, 1, f) != 1 || fwrite(v, sizeof *v, 9 * p->n, f) != 9 * p->n))
    r = -1;
  int e = errno;
  if (f && fclose(f) != 0) r = -1, e = errno;
  free(ix);
  free(v);
  if (r) snprintf(err, errlen, "%s: cannot append a record (%s)", path, strerror(e));
  return r;
}

int wrk_bound_truncate(const char *path, long rows, char *err, size_t errlen)
{
  if (rows <= 0) {
    if (unlink(path) != 0 && errno != ENOENT) {
      snprintf(err, errlen, "%s: %s", path, strerror(errno));
      return -1;
    }
    return 0;
  }
  FILE *f = fopen(path, "r+b");
  if (!f) return 0; /* none: the rows before have no records (the bound columns stay null) */
  int64_t n;
  long keep = 0;
  int r = read_head(f, &n, NULL);
  if (r == 0) {
    long hs = head_size(n), rs = rec_size(n);
    rec_head h;
    keep = hs;
    while (fseek(f, keep, SEEK_SET) == 0 && fread(&h, sizeof h, 1, f) == 1 && h.row < rows &&
           fseek(f, rs - (long)sizeof h, SEEK_CUR) == 0 && ftell(f) == keep + rs)
      keep += rs; /* whole records only: a short one at the end goes too */
    if (fflush(f) != 0 || ftruncate(fileno(f), keep) != 0) r = -1;
  }
  fclose(f);
  if (r) snprintf(err, errlen, "%s: cannot cut to the records of %ld rows", path, rows);
  return r;
}

static long find_u64(const uint64_t *a, size_t n, uint64_t x)
{
  size_t lo = 0, hi = n;
  while (lo < hi) {
    size_t mid = lo + (hi - lo) / 2;
    if (a[mid] == x) return (long)mid;
    if (a[mid] < x) lo = mid + 1; else hi = mid;
  }
  return -1;
}

/* The tracked set's particles (positions in the file's id order: slot[j] for the j-th of
 * the set, which is id-sorted) with the masses and radii of the final state. */
static int tracked_set(const uint64_t *ids, size_t n, const eng_particles *fin,
                       const eng_clumps *cl, eng_particles *q, long *slot, char *err,
                       size_t errlen)
{
  size_t ns = cl->start[1] - cl->start[0];
  if (eng_particles_alloc(q, ns, err, errlen) != ENG_OK) return -1;
  q->n = ns;
  for (size_t j = 0; j < ns; j++) { /* members are id-sorted: q is too */
    size_t i = cl->member[cl->start[0] + j];
    q->m[j] = fin->m[i], q->s[j] = fin->s[i], q->id[j] = fin->id[i], q->fixed[j] = 0;
    slot[j] = find_u64(ids, n, fin->id[i]);
    if (slot[j] < 0) {
      snprintf(err, errlen, "bound.rows does not hold particle id %llu of the final LR",
               (unsigned long long)fin->id[i]);
      return -1;
    }
  }
  return 0;
}

long wrk_bound_series(const char *path, const eng_particles *fin, const eng_clumps *cl,
                      const eng_analysis_params *ap, wrk_bound_row *out, long nrows, char *err,
                      size_t errlen)
{
  memset(out, 0, (size_t)(nrows > 0 ? nrows : 0) * sizeof *out);
  FILE *f = fopen(path, "rb");
  if (!f) return 0;
  int64_t n = 0;
  uint64_t *ids = NULL;
  eng_particles q = {0};
  size_t ns = cl->start[1] - cl->start[0];
  long *slot = malloc((ns ? ns : 1) * sizeof *slot), filled = 0;
  float *v = NULL;
  int r = slot && read_head(f, &n, &ids) == 0 ? 0 : -1;
  if (r) snprintf(err, errlen, "%s: unreadable header", path);
  if (r == 0) {
    v = malloc((size_t)n * 9 * sizeof *v);
    r = v ? tracked_set(ids, (size_t)n, fin, cl, &q, slot, err, errlen) : -1;
  }
  rec_head h;
  while (r == 0 && fread(&h, sizeof h, 1, f) == 1) {
    if (fread(v, sizeof *v, (size_t)n * 9, f) != (size_t)n * 9) break; /* a short last record */
    if (h.row < 0 || h.row >= nrows) continue;
    for (size_t j = 0; j < ns; j++) {
      const float *o = v + 9 * slot[j];
      q.x[j] = h.ref[0] + o[0], q.y[j] = h.ref[1] + o[1], q.z[j] = h.ref[2] + o[2];
      q.vx[j] = h.ref[3] + o[3], q.vy[j] = h.ref[4] + o[4], q.vz[j] = h.ref[5] + o[5];
      q.wx[j] = o[6], q.wy[j] = o[7], q.wz[j] = o[8];
    }
    eng_shape sh;
    if (eng_shape_compute(&q, NULL, ns, ap, &sh, err, errlen) != ENG_OK) {
      r = -1;
      break;
    }
    wrk_bound_row *b = &out[h.row];
    *b = (wrk_bound_row){1, sh.eps, sh.alpha1, sh.alpha2, sh.period, sh.omega_hat,
                         {sh.com[0], sh.com[1], sh.com[2]}, 0};
    filled++;
  }
  fclose(f);
  eng_particles_free(&q);
  free(ids);
  free(slot);
  free(v);
  return r ? -1 : filled;
}
