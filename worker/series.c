/* series.h5 writer: extendible, chunked one-dimensional datasets, one per quantity,
 * appended in place. Beside it, series.h5.rows journals the same rows append-only (one
 * record of WRK_SERIES_COLUMNS doubles each), so that a series.h5 a full disk or a kill
 * left half-written is rebuilt on resume from the journal's first rows (the checkpoint's
 * row count): the series is as recoverable as the checkpoint. */
#define _GNU_SOURCE
#include <errno.h>
#include <math.h>
#include <fcntl.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include "h5util.h"
#include "series.h"

/* integer: a count, stored as int64; else a double */
static const struct {
  const char *name, *units;
  size_t off;
  int integer;
} cols[WRK_SERIES_COLUMNS] = {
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
    if (d < 0) {
      H5Fclose(f);
      return -1;
    }
  }
  wrk_h5_attr_str(f, "Description",
                  "time series of the largest clump at each output (Eps ... KineticEnergy) and, "
                  "written at the run's end, of the bound particles, the particles of the final "
                  "largest remnant (Bound*; NaN at rows without their record)");
  return f;
}

#define REC (WRK_SERIES_COLUMNS * sizeof(double))

static void journal_path(const char *path, char *out, size_t n)
{
  snprintf(out, n, "%s.rows", path);
}

/* One record at the journal's end (a short write is cut off again on resume). */
static int journal_append(const char *path, const wrk_series_row *row, char *err, size_t errlen)
{
  char jp[4200];
  double rec[WRK_SERIES_COLUMNS];
  for (int c = 0; c < WRK_SERIES_COLUMNS; c++)
    memcpy(&rec[c], (const char *)row + cols[c].off, sizeof(double)); /* int64 bits as they are */
  journal_path(path, jp, sizeof jp);
  int fd = open(jp, O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0644);
  ssize_t w = fd < 0 ? -1 : write(fd, rec, REC);
  int e = errno;
  if (fd >= 0 && close(fd) != 0 && w == (ssize_t)REC) w = -1, e = errno;
  if (w != (ssize_t)REC) {
    snprintf(err, errlen, "%s: cannot append a row (%s)", jp, w < 0 ? strerror(e) : "short write");
    return -1;
  }
  return 0;
}

static int append_h5(const char *path, const wrk_series_row *row, char *err, size_t errlen)
{
  hid_t fa = fapl_nolock();
  hid_t f = access(path, F_OK) == 0 ? H5Fopen(path, H5F_ACC_RDWR, fa) : create(path);
  H5Pclose(fa);
  if (f < 0) {
    snprintf(err, errlen, "%s: cannot open the series file", path);
    return -1;
  }
  int r = 0;
  for (int c = 0; c < WRK_SERIES_COLUMNS && r == 0; c++) {
    hid_t d = H5Dopen2(f, cols[c].name, H5P_DEFAULT);
    if (d < 0) {
      r = -1;
      break;
    }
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

int wrk_series_append(const char *path, const wrk_series_row *row, char *err, size_t errlen)
{
  wrk_h5_quiet();
  /* journal first: a row the checkpoint counts is always in the journal */
  if (journal_append(path, row, err, errlen) != 0) return -1;
  return append_h5(path, row, err, errlen);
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

/* Cuts series.h5 in place: -1 when it cannot (unreadable, fewer rows, a failed write). */
static int truncate_h5(const char *path, long rows)
{
  hid_t fa = fapl_nolock();
  hid_t f = H5Fopen(path, H5F_ACC_RDWR, fa);
  H5Pclose(fa);
  int r = f < 0 ? -1 : 0;
  for (int c = 0; c < WRK_SERIES_COLUMNS && r == 0; c++) {
    hid_t d = H5Dopen2(f, cols[c].name, H5P_DEFAULT);
    hsize_t n = (hsize_t)rows;
    if (d < 0 || wrk_h5_rows(f, cols[c].name) < rows || H5Dset_extent(d, &n) < 0) r = -1;
    if (d >= 0) H5Dclose(d);
  }
  if (f >= 0 && H5Fclose(f) < 0) r = -1;
  return r;
}

/* series.h5 anew from the journal's first `rows` records: written beside, renamed over. */
static int rebuild_h5(const char *path, FILE *jf, long rows, char *err, size_t errlen)
{
  double *v = malloc(((size_t)rows * REC) + 1);
  double *colv = malloc(((size_t)rows * sizeof(double)) + 1);
  char tmp[4200];
  snprintf(tmp, sizeof tmp, "%s.tmp", path);
  int r =
      v && colv && fseek(jf, 0, SEEK_SET) == 0 && fread(v, REC, (size_t)rows, jf) == (size_t)rows
          ? 0
          : -1;
  hid_t f = r == 0 ? create(tmp) : -1;
  if (f < 0) r = -1;
  for (int c = 0; c < WRK_SERIES_COLUMNS && r == 0 && rows > 0; c++) {
    for (long i = 0; i < rows; i++) colv[i] = v[(size_t)i * WRK_SERIES_COLUMNS + (size_t)c];
    hid_t d = H5Dopen2(f, cols[c].name, H5P_DEFAULT);
    hsize_t nn = (hsize_t)rows;
    /* the journal holds an integer column's int64 bits (journal_append): write them as such,
     * not as a double converted to an integer (which made every Step and NumberLR 0) */
    hid_t mt = cols[c].integer ? H5T_NATIVE_INT64 : H5T_NATIVE_DOUBLE;
    if (d < 0 || H5Dset_extent(d, &nn) < 0 || H5Dwrite(d, mt, H5S_ALL, H5S_ALL, H5P_DEFAULT, colv) < 0)
      r = -1;
    if (d >= 0) H5Dclose(d);
  }
  if (f >= 0 && H5Fclose(f) < 0) r = -1;
  if (r == 0 && rename(tmp, path) != 0) r = -1;
  if (r) {
    unlink(tmp);
    snprintf(err, errlen, "%s: cannot rebuild the series file from its journal", path);
  }
  free(v);
  free(colv);
  return r;
}

int wrk_series_truncate(const char *path, long rows, char *err, size_t errlen)
{
  wrk_h5_quiet();
  char jp[4200];
  journal_path(path, jp, sizeof jp);
  FILE *jf = fopen(jp, "r+b");
  long have = 0;
  if (jf && fseek(jf, 0, SEEK_END) == 0) have = ftell(jf) / (long)REC; /* whole records only */
  if (!jf || have < rows) {
    /* no journal for these rows (a file of an older worker): cut series.h5 alone */
    if (jf) fclose(jf);
    if (rows == 0) {
      unlink(jp);
      unlink(path);
      return 0;
    }
    if (access(path, F_OK) == 0 && truncate_h5(path, rows) == 0) return 0;
    snprintf(err, errlen, "%s: cannot truncate to %ld rows, and its journal %s holds %ld", path,
             rows, jp, have);
    return -1;
  }
  int r = 0;
  if (ftruncate(fileno(jf), (off_t)rows * (off_t)REC) != 0) {
    snprintf(err, errlen, "%s: %s", jp, strerror(errno));
    r = -1;
  }
  if (r == 0 && (access(path, F_OK) != 0 || truncate_h5(path, rows) != 0)) {
    fprintf(stderr, "rubble-worker: %s: unreadable or short, rebuilt from %s (%ld rows)\n", path,
            jp, rows);
    r = rebuild_h5(path, jf, rows, err, errlen);
  }
  fclose(jf);
  return r;
}

_Static_assert(sizeof(int64_t) == sizeof(double), "series columns are read through one buffer");

long wrk_series_read(const char *path, wrk_series_row **rows)
{
  *rows = NULL;
  if (access(path, F_OK) != 0) return 0;
  wrk_h5_quiet();
  hid_t f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) return -1;
  long n = wrk_h5_rows(f, "Time");
  double *col = n > 0 ? malloc((size_t)n * sizeof(double)) : NULL;
  wrk_series_row *out = n > 0 ? calloc((size_t)n, sizeof *out) : NULL;
  int r = n < 0 || (n > 0 && (!col || !out)) ? -1 : 0;
  for (int c = 0; c < WRK_SERIES_COLUMNS && r == 0 && n > 0; c++) {
    hid_t mt = cols[c].integer ? H5T_NATIVE_INT64 : H5T_NATIVE_DOUBLE;
    if (wrk_h5_rows(f, cols[c].name) != n || wrk_h5_read(f, cols[c].name, mt, col, (size_t)n, 1))
      r = -1;
    for (long i = 0; r == 0 && i < n; i++) /* int64 and double are both 8 bytes */
      memcpy((char *)&out[i] + cols[c].off, &col[i], sizeof(double));
  }
  H5Fclose(f);
  free(col);
  if (r) {
    free(out);
    return -1;
  }
  *rows = out;
  return n;
}

/* The Bound* datasets (worker/bound.h), replaced when an earlier attempt's end wrote them. */
int wrk_series_write_bound(const char *path, const wrk_bound_row *b, long n, char *err, size_t errlen)
{
  static const struct {
    const char *name, *units;
    size_t off;
  } bc[] = {{"BoundEps", "1", offsetof(wrk_bound_row, eps)},
            {"BoundAlpha1", "1", offsetof(wrk_bound_row, alpha1)},
            {"BoundAlpha2", "1", offsetof(wrk_bound_row, alpha2)},
            {"BoundPeriod", "s", offsetof(wrk_bound_row, period)},
            {"BoundOmegaHat", "1", offsetof(wrk_bound_row, omega_hat)},
            {"BoundDistance", "m", offsetof(wrk_bound_row, distance)}};
  wrk_h5_quiet();
  hid_t fa = fapl_nolock();
  hid_t f = H5Fopen(path, H5F_ACC_RDWR, fa);
  H5Pclose(fa);
  double *col = malloc(((size_t)n + 1) * sizeof *col);
  int r = f < 0 || !col ? -1 : 0;
  for (size_t c = 0; r == 0 && c < sizeof bc / sizeof bc[0]; c++) {
    for (long i = 0; i < n; i++)
      col[i] = b[i].have ? *(const double *)((const char *)&b[i] + bc[c].off) : NAN;
    if (H5Lexists(f, bc[c].name, H5P_DEFAULT) > 0 && H5Ldelete(f, bc[c].name, H5P_DEFAULT) < 0) r = -1;
    if (r == 0 && wrk_h5_write(f, bc[c].name, H5T_NATIVE_DOUBLE, col, (size_t)n, 1, 0, bc[c].units))
      r = -1;
  }
  if (f >= 0 && H5Fclose(f) < 0) r = -1;
  free(col);
  if (r) snprintf(err, errlen, "%s: cannot write the bound-particle columns", path);
  return r;
}
