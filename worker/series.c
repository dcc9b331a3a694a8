/* series.h5 writer: extendible, chunked one-dimensional datasets, one per quantity. */
#define _GNU_SOURCE
#include <stddef.h>
#include <stdio.h>
#include <unistd.h>
#include "h5util.h"
#include "series.h"

/* integer: a count, stored as int64; else a double */
static const struct { const char *name, *units; size_t off; int integer; } cols[WRK_SERIES_COLUMNS] = {
  {"Time", "s", offsetof(wrk_series_row, time), 0},
  {"Step", "1", offsetof(wrk_series_row, step), 1},
  {"Distance", "m", offsetof(wrk_series_row, distance), 0},
  {"Eps", "1", offsetof(wrk_series_row, eps), 0},
  {"Alpha1", "1", offsetof(wrk_series_row, alpha1), 0},
  {"Alpha2", "1", offsetof(wrk_series_row, alpha2), 0},
  {"Period", "s", offsetof(wrk_series_row, period), 0},
  {"OmegaHat", "1", offsetof(wrk_series_row, omega_hat), 0},
  {"MassLR", "kg", offsetof(wrk_series_row, m_lr), 0},
  {"NumberLR", "1", offsetof(wrk_series_row, n_lr), 1},
  {"KineticEnergy", "J", offsetof(wrk_series_row, kinetic), 0},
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
    hid_t d = H5Dcreate2(f, cols[c].name, cols[c].integer ? H5T_STD_I64LE : H5T_IEEE_F64LE, s,
                         H5P_DEFAULT, p, H5P_DEFAULT);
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

int wrk_series_append(const char *path, const wrk_series_row *row, char *err, size_t errlen)
{
  wrk_h5_quiet();
  hid_t fa = fapl_nolock();
  hid_t f = access(path, F_OK) == 0 ? H5Fopen(path, H5F_ACC_RDWR, fa) : create(path);
  H5Pclose(fa);
  if (f < 0) { snprintf(err, errlen, "%s: cannot open the series file", path); return -1; }
  int r = 0;
  for (int c = 0; c < WRK_SERIES_COLUMNS && r == 0; c++) {
    hid_t d = H5Dopen2(f, cols[c].name, H5P_DEFAULT);
    if (d < 0) { r = -1; break; }
    hid_t s = H5Dget_space(d);
    hsize_t n = 0, one = 1;
    H5Sget_simple_extent_dims(s, &n, NULL);
    H5Sclose(s);
    hsize_t nn = n + 1;
    if (H5Dset_extent(d, &nn) < 0) r = -1;
    hid_t fs = H5Dget_space(d), ms = H5Screate_simple(1, &one, NULL);
    H5Sselect_hyperslab(fs, H5S_SELECT_SET, &n, NULL, &one, NULL);
    const void *v = (const char *)row + cols[c].off;
    hid_t mt = cols[c].integer ? H5T_NATIVE_INT64 : H5T_NATIVE_DOUBLE;
    if (r == 0 && H5Dwrite(d, mt, ms, fs, H5P_DEFAULT, v) < 0) r = -1;
    H5Sclose(ms);
    H5Sclose(fs);
    H5Dclose(d);
  }
  if (H5Fclose(f) < 0) r = -1;
  if (r) snprintf(err, errlen, "%s: cannot append a row", path);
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
  if (access(path, F_OK) != 0) return 0;
  wrk_h5_quiet();
  hid_t f = H5Fopen(path, H5F_ACC_RDWR, H5P_DEFAULT);
  int r = f < 0 ? -1 : 0;
  for (int c = 0; c < WRK_SERIES_COLUMNS && r == 0; c++) {
    hid_t d = H5Dopen2(f, cols[c].name, H5P_DEFAULT);
    hsize_t n = (hsize_t)rows;
    if (d < 0 || H5Dset_extent(d, &n) < 0) r = -1;
    if (d >= 0) H5Dclose(d);
  }
  if (f >= 0 && H5Fclose(f) < 0) r = -1;
  if (r) snprintf(err, errlen, "%s: cannot truncate to %ld rows", path, rows);
  return r;
}
