/* snap_NNNN.h5: Header attributes (SI units), particle datasets, /Parameters (the job)
 * and /Code (version, build) -- the layout SWIFT and GADGET readers expect. */
#define _GNU_SOURCE
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "h5util.h"
#include "snapshot.h"

static const uint64_t *sort_ids;
static int cmp_by_id(const void *a, const void *b)
{
  uint64_t x = sort_ids[*(const size_t *)a], y = sort_ids[*(const size_t *)b];
  return (x > y) - (x < y);
}

/* Permutation putting p in increasing id (ParaView and readers follow ids across files). */
static size_t *id_order(const eng_particles *p)
{
  size_t *ord = malloc((p->n ? p->n : 1) * sizeof *ord);
  if (!ord) return NULL;
  for (size_t i = 0; i < p->n; i++) ord[i] = i;
  sort_ids = p->id;
  qsort(ord, p->n, sizeof *ord, cmp_by_id);
  return ord;
}

static int write_vec3_perm(hid_t f, const char *name, const double *x, const double *y,
                           const double *z, const size_t *ord, size_t n, const char *units)
{
  double *b = malloc((n ? n : 1) * 3 * sizeof *b);
  if (!b) return -1;
  for (size_t i = 0; i < n; i++) {
    size_t k = ord[i];
    b[3 * i] = x[k];
    b[3 * i + 1] = y[k];
    b[3 * i + 2] = z[k];
  }
  int r = wrk_h5_write(f, name, H5T_NATIVE_DOUBLE, b, n, 3, 1, units);
  free(b);
  return r;
}

static int write_scalar_perm(hid_t f, const char *name, hid_t type, const void *src, size_t size,
                             const size_t *ord, size_t n, const char *units)
{
  char *b = malloc((n ? n : 1) * size);
  if (!b) return -1;
  for (size_t i = 0; i < n; i++) memcpy(b + i * size, (const char *)src + ord[i] * size, size);
  int r = wrk_h5_write(f, name, type, b, n, 1, 1, units);
  free(b);
  return r;
}

static int write_header(hid_t f, const eng_particles *p, const wrk_snapinfo *info)
{
  hid_t g = H5Gcreate2(f, "Header", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  if (g < 0) return -1;
  double d = 0;
  for (int k = 0; k < 3; k++) d += info->planet_pos[k] * info->planet_pos[k];
  int64_t npart[1] = {(int64_t)p->n};
  int r = wrk_h5_attr_double(g, "Time", info->time) | wrk_h5_attr_i64(g, "N", (int64_t)p->n) |
          wrk_h5_attr_i64(g, "NumPart_Total", npart[0]) | wrk_h5_attr_i64(g, "Dimension", 3) |
          wrk_h5_attr_i64(g, "Step", info->step) |
          wrk_h5_attr_doubles(g, "PlanetPosition", info->planet_pos, 3) |
          wrk_h5_attr_double(g, "PlanetDistance", __builtin_sqrt(d)) |
          wrk_h5_attr_str(g, "Units", "SI: m, kg, s (velocities m/s, spins rad/s)") |
          wrk_h5_attr_double(g, "Unit_length_in_SI", 1.0) |
          wrk_h5_attr_double(g, "Unit_mass_in_SI", 1.0) |
          wrk_h5_attr_double(g, "Unit_time_in_SI", 1.0) |
          wrk_h5_attr_str(g, "Frame",
                          "local frame riding the Kepler orbit; orbit in x-y, periapse on +x");
  H5Gclose(g);
  return r ? -1 : 0;
}

static int write_meta(hid_t f, const wrk_snapinfo *info)
{
  hid_t g = H5Gcreate2(f, "Parameters", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  if (g < 0) return -1;
  int r = wrk_h5_attr_str(g, "job", info->job_json ? info->job_json : "{}") |
          wrk_h5_attr_str(g, "resolved", info->resolved_json ? info->resolved_json : "{}");
  H5Gclose(g);
  g = H5Gcreate2(f, "Code", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  if (g < 0) return -1;
  unsigned maj, min, rel;
  char hv[32];
  H5get_libversion(&maj, &min, &rel);
  snprintf(hv, sizeof hv, "%u.%u.%u", maj, min, rel);
  r |= wrk_h5_attr_str(g, "Code", "rubble") | wrk_h5_attr_str(g, "version", RUBBLE_VERSION) |
       wrk_h5_attr_str(g, "build_id", RUBBLE_BUILD_ID) |
       wrk_h5_attr_str(g, "physics_version", ENG_PHYSICS_VERSION) |
       wrk_h5_attr_str(g, "compiler", "gcc " __VERSION__) | wrk_h5_attr_str(g, "hdf5_version", hv);
  H5Gclose(g);
  return r ? -1 : 0;
}

int wrk_snapshot_write(const char *path, const eng_particles *p, const int64_t *clump_ids,
                       const wrk_snapinfo *info, char *err, size_t errlen)
{
  char tmp[4200];
  snprintf(tmp, sizeof tmp, "%s.tmp", path);
  size_t *ord = id_order(p);
  int64_t *cl = malloc((p->n ? p->n : 1) * sizeof *cl);
  if (!ord || !cl) {
    free(ord);
    free(cl);
    snprintf(err, errlen, "%s: out of memory for %zu particles", path, p->n);
    return -1;
  }
  for (size_t i = 0; i < p->n; i++) cl[i] = clump_ids ? clump_ids[i] : -1;
  wrk_h5_quiet();
  hid_t f = H5Fcreate(tmp, H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  int r = f < 0 ? -1 : 0;
  if (r == 0) {
    size_t n = p->n;
    r = write_header(f, p, info) | write_meta(f, info) |
        write_vec3_perm(f, "Coordinates", p->x, p->y, p->z, ord, n, "m") |
        write_vec3_perm(f, "Velocities", p->vx, p->vy, p->vz, ord, n, "m/s") |
        write_vec3_perm(f, "Spins", p->wx, p->wy, p->wz, ord, n, "rad/s") |
        write_scalar_perm(f, "Masses", H5T_NATIVE_DOUBLE, p->m, sizeof(double), ord, n, "kg") |
        write_scalar_perm(f, "Radii", H5T_NATIVE_DOUBLE, p->s, sizeof(double), ord, n, "m") |
        write_scalar_perm(f, "ParticleIDs", H5T_NATIVE_UINT64, p->id, sizeof(uint64_t), ord, n,
                          "1") |
        write_scalar_perm(f, "ClumpIDs", H5T_NATIVE_INT64, cl, sizeof(int64_t), ord, n,
                          "1 (0 = largest remnant, -1 = not analysed)");
    if (H5Fclose(f) < 0) r = -1;
  }
  free(ord);
  free(cl);
  if (r == 0 && rename(tmp, path) != 0) r = -1;
  if (r != 0) {
    remove(tmp);
    snprintf(err, errlen, "%s: cannot write the snapshot (HDF5 or file system error)", path);
  }
  return r;
}
