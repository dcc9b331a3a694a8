/* series.h5 writer: extendible, chunked one-dimensional datasets, one per quantity. Every
 * change writes the whole file anew and renames it into place (a few kB per hundred
 * rows), so the file on disk is always complete: a full disk or a kill mid-append
 * leaves the previous rows, which a resumed run cuts to its checkpoint's count. */
#define _GNU_SOURCE
#include <errno.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include "h5util.h"
#include "series.h"

static const struct { const char *name, *units; size_t off; } cols[WRK_SERIES_COLUMNS] = {
  {"Time", "s", offsetof(wrk_series_row, time)},
  {"Step", "1", offsetof(wrk_series_row, step)},
  {"Distance", "m", offsetof(wrk_series_row, distance)},
  {"Eps", "1", offsetof(wrk_series_row, eps)},
  {"Alpha1", "1", offsetof(wrk_series_row, alpha1)},
  {"Alpha2", "1", offsetof(wrk_series_row, alpha2)},
  {"Period", "s", offsetof(wrk_series_row, period)},
  {"OmegaHat", "1", offsetof(wrk_series_row, omega_hat)},
  {"MassLR", "kg", offsetof(wrk_series_row, m_lr)},
  {"NumberLR", "1", offsetof(wrk_series_row, n_lr)},
  {"KineticEnergy", "J", offsetof(wrk_series_row, kinetic)},
};

/* No file locking: a reader that keeps series.h5 open (ParaView, h5py) must not make the
 * next append fail; each append is short and leaves the file closed and consistent. */
static hid_t fapl_nolock(void)
{
  hid_t fa = H5Pcreate(H5P_FILE_ACCESS);
  H5Pset_file_locking(fa, 0, 1);
  return fa;
}

static hid_t create(const char *path)
{
  hid_t fa = fapl_nolock();
  hid_t f = H5Fcreate(path, H5F_ACC_TRUNC, H5P_DEFAULT, fa);
  H5Pclose(fa);
  if (f < 0) return f;
  hsize_t dim = 0, maxdim = H5S_UNLIMITED, chunk = 256;
  for (int c = 0; c < WRK_SERIES_COLUMNS; c++) {
    hid_t s = H5Screate_simple(1, &dim, &maxdim);
    hid_t p = H5Pcreate(H5P_DATASET_CREATE);
    H5Pset_chunk(p, 1, &chunk);
    hid_t d = H5Dcreate2(f, cols[c].name, H5T_NATIVE_DOUBLE, s, H5P_DEFAULT, p, H5P_DEFAULT);
    if (d >= 0) {
      wrk_h5_attr_str(d, "Units", cols[c].units);
      H5Dclose(d);
    }
    H5Pclose(p);
    H5Sclose(s);
    if (d < 0) { H5Fclose(f); return -1; }
  }
  wrk_h5_attr_str(f, "Description", "time series of the bound particles (the largest remnant at each output)");
  return f;
}

/* The rows of an existing file, column by column (cols[c] gets n doubles; free cols[0]). */
static int read_all(const char *path, long *n_out, double **data, char *err, size_t errlen)
{
  *data = NULL;
  *n_out = 0;
  if (access(path, F_OK) != 0) return 0;
  hid_t fa = fapl_nolock();
  hid_t f = H5Fopen(path, H5F_ACC_RDONLY, fa);
  H5Pclose(fa);
  long n = f < 0 ? -1 : wrk_h5_rows(f, cols[0].name);
  double *v = n >= 0 ? malloc(((size_t)n * WRK_SERIES_COLUMNS + 1) * sizeof *v) : NULL;
  int r = v ? 0 : -1;
  for (int c = 0; c < WRK_SERIES_COLUMNS && r == 0; c++)
    r = wrk_h5_read(f, cols[c].name, H5T_NATIVE_DOUBLE, v + (size_t)c * (size_t)n, (size_t)n, 1);
  if (f >= 0) H5Fclose(f);
  if (r) {
    free(v);
    snprintf(err, errlen, "%s: not a readable series file (%s)", path,
             n < 0 ? "cannot open it" : "a column is missing or of another length");
    return -1;
  }
  *data = v;
  *n_out = n;
  return 0;
}

/* A complete file of n rows written beside path, synced, then renamed over it: a full
 * disk or a kill leaves the previous file whole (the checkpoint's way). */
static int write_all(const char *path, const double *v, long n, char *err, size_t errlen)
{
  char tmp[4200];
  snprintf(tmp, sizeof tmp, "%s.tmp", path);
  hid_t f = create(tmp);
  int r = f < 0 ? -1 : 0;
  for (int c = 0; c < WRK_SERIES_COLUMNS && r == 0 && n > 0; c++) {
    hid_t d = H5Dopen2(f, cols[c].name, H5P_DEFAULT);
    hsize_t nn = (hsize_t)n;
    if (d < 0 || H5Dset_extent(d, &nn) < 0 ||
        H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v + (size_t)c * (size_t)n) < 0)
      r = -1;
    if (d >= 0) H5Dclose(d);
  }
  if (f >= 0 && H5Fclose(f) < 0) r = -1;
  if (r == 0 && wrk_fsync_path(tmp) != 0) r = -1;
  if (r == 0 && rename(tmp, path) != 0) r = -1;
  if (r) {
    snprintf(err, errlen, "%s: cannot write the series file (%s)", path,
             errno ? strerror(errno) : "HDF5 write failed");
    unlink(tmp);
  }
  return r;
}

int wrk_series_append(const char *path, const wrk_series_row *row, char *err, size_t errlen)
{
  wrk_h5_quiet();
  long n;
  double *old;
  if (read_all(path, &n, &old, err, errlen)) return -1;
  double *v = malloc(((size_t)(n + 1) * WRK_SERIES_COLUMNS) * sizeof *v);
  if (!v) {
    free(old);
    snprintf(err, errlen, "%s: out of memory", path);
    return -1;
  }
  for (int c = 0; c < WRK_SERIES_COLUMNS; c++) {
    if (n) memcpy(v + (size_t)c * (size_t)(n + 1), old + (size_t)c * (size_t)n, (size_t)n * sizeof *v);
    v[(size_t)c * (size_t)(n + 1) + (size_t)n] = *(const double *)((const char *)row + cols[c].off);
  }
  free(old);
  errno = 0;
  int r = write_all(path, v, n + 1, err, errlen);
  free(v);
  return r;
}

long wrk_series_rows(const char *path)
{
  if (access(path, F_OK) != 0) return 0;
  wrk_h5_quiet();
  hid_t f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) return -1;
  long n = wrk_h5_rows(f, "Time");
  H5Fclose(f);
  return n;
}

int wrk_series_truncate(const char *path, long rows, char *err, size_t errlen)
{
  wrk_h5_quiet();
  long n;
  double *v;
  if (read_all(path, &n, &v, err, errlen)) return -1;
  if (n < rows) {
    free(v);
    snprintf(err, errlen, "%s: %ld rows, fewer than the checkpoint's %ld", path, n, rows);
    return -1;
  }
  int r = 0;
  if (n > rows) {
    /* columns are stored one after another: keep the first `rows` of each */
    for (int c = 1; c < WRK_SERIES_COLUMNS; c++)
      memmove(v + (size_t)c * (size_t)rows, v + (size_t)c * (size_t)n, (size_t)rows * sizeof *v);
    errno = 0;
    r = write_all(path, v, rows, err, errlen);
  }
  free(v);
  return r;
}
