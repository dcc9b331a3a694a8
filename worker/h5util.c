/* HDF5 helpers: attributes and (compressed) datasets, and the fsync/mkdir helpers for
 * atomic writes. */
#define _GNU_SOURCE
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include "h5util.h"

void wrk_h5_quiet(void) { H5Eset_auto2(H5E_DEFAULT, NULL, NULL); }

static int attr_write(hid_t loc, const char *name, hid_t type, hid_t space, const void *v)
{
  if (H5Aexists(loc, name) > 0) H5Adelete(loc, name);
  hid_t a = H5Acreate2(loc, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
  if (a < 0) return -1;
  herr_t r = H5Awrite(a, type, v);
  H5Aclose(a);
  return r < 0 ? -1 : 0;
}

int wrk_h5_attr_doubles(hid_t loc, const char *name, const double *v, size_t n)
{
  hsize_t dim = n;
  hid_t s = n == 1 ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, &dim, NULL);
  int r = attr_write(loc, name, H5T_NATIVE_DOUBLE, s, v);
  H5Sclose(s);
  return r;
}

int wrk_h5_attr_double(hid_t loc, const char *name, double v)
{
  return wrk_h5_attr_doubles(loc, name, &v, 1);
}

int wrk_h5_attr_i64(hid_t loc, const char *name, int64_t v)
{
  hid_t s = H5Screate(H5S_SCALAR);
  int r = attr_write(loc, name, H5T_NATIVE_INT64, s, &v);
  H5Sclose(s);
  return r;
}

/* UTF-8 variable-length: what h5py and ParaView read as text, not as bytes. */
static hid_t vlen_utf8(void)
{
  hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, H5T_VARIABLE);
  H5Tset_cset(t, H5T_CSET_UTF8);
  return t;
}

int wrk_h5_attr_str(hid_t loc, const char *name, const char *str)
{
  hid_t t = vlen_utf8();
  hid_t s = H5Screate(H5S_SCALAR);
  int r = attr_write(loc, name, t, s, &str);
  H5Sclose(s);
  H5Tclose(t);
  return r;
}

static int attr_read(hid_t loc, const char *name, hid_t type, void *v)
{
  if (H5Aexists(loc, name) <= 0) return -1;
  hid_t a = H5Aopen(loc, name, H5P_DEFAULT);
  if (a < 0) return -1;
  herr_t r = H5Aread(a, type, v);
  H5Aclose(a);
  return r < 0 ? -1 : 0;
}

int wrk_h5_attr_read_double(hid_t loc, const char *name, double *v)
{
  return attr_read(loc, name, H5T_NATIVE_DOUBLE, v);
}

int wrk_h5_attr_read_i64(hid_t loc, const char *name, int64_t *v)
{
  return attr_read(loc, name, H5T_NATIVE_INT64, v);
}

char *wrk_h5_attr_read_str(hid_t loc, const char *name)
{
  if (H5Aexists(loc, name) <= 0) return NULL;
  hid_t a = H5Aopen(loc, name, H5P_DEFAULT);
  if (a < 0) return NULL;
  hid_t ft = H5Aget_type(a);
  size_t n = H5Tget_size(ft);
  char *s = NULL;
  if (H5Tget_class(ft) == H5T_STRING && H5Tis_variable_str(ft) > 0) {
    hid_t t = vlen_utf8();
    char *v = NULL;
    if (H5Aread(a, t, &v) >= 0 && v) s = strdup(v);
    if (v) H5free_memory(v);
    H5Tclose(t);
  } else if (H5Tget_class(ft) == H5T_STRING && (s = calloc(n + 1, 1))) {
    /* fixed-length: files written before the strings became variable-length */
    hid_t t = H5Tcopy(H5T_C_S1);
    H5Tset_size(t, n);
    if (H5Aread(a, t, s) < 0) {
      free(s);
      s = NULL;
    }
    H5Tclose(t);
  }
  H5Tclose(ft);
  H5Aclose(a);
  return s;
}

int wrk_h5_write(hid_t loc, const char *name, hid_t memtype, const void *data, size_t rows,
                 size_t cols, int compress, const char *units)
{
  hsize_t dims[2] = {rows, cols};
  int rank = cols == 1 ? 1 : 2;
  hid_t space = H5Screate_simple(rank, dims, NULL);
  hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
  if (compress && rows > 0) {
    /* Chunks of up to 2^15 rows (256 KiB of doubles per column): big enough for
     * deflate to work well, small enough to stay in cache. */
    hsize_t chunk[2] = {rows < 32768 ? rows : 32768, cols};
    H5Pset_chunk(dcpl, rank, chunk);
    H5Pset_shuffle(dcpl);
    H5Pset_deflate(dcpl, 1);
  }
  hid_t d = H5Dcreate2(loc, name, memtype, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
  int r = -1;
  if (d >= 0) {
    r = (rows == 0 || H5Dwrite(d, memtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) >= 0) ? 0 : -1;
    if (r == 0 && units) r = wrk_h5_attr_str(d, "Units", units);
    H5Dclose(d);
  }
  H5Pclose(dcpl);
  H5Sclose(space);
  return r;
}

int wrk_h5_write_vec3(hid_t loc, const char *name, const double *x, const double *y,
                      const double *z, size_t n, int compress, const char *units)
{
  double *b = malloc((n ? n : 1) * 3 * sizeof *b);
  if (!b) return -1;
  for (size_t i = 0; i < n; i++) {
    b[3 * i] = x[i];
    b[3 * i + 1] = y[i];
    b[3 * i + 2] = z[i];
  }
  int r = wrk_h5_write(loc, name, H5T_NATIVE_DOUBLE, b, n, 3, compress, units);
  free(b);
  return r;
}

long wrk_h5_rows(hid_t loc, const char *name)
{
  if (H5Lexists(loc, name, H5P_DEFAULT) <= 0) return -1;
  hid_t d = H5Dopen2(loc, name, H5P_DEFAULT);
  if (d < 0) return -1;
  hid_t s = H5Dget_space(d);
  hsize_t dims[2] = {0, 0};
  int rank = H5Sget_simple_extent_dims(s, dims, NULL);
  H5Sclose(s);
  H5Dclose(d);
  return rank < 1 ? -1 : (long)dims[0];
}

int wrk_h5_read(hid_t loc, const char *name, hid_t memtype, void *data, size_t rows, size_t cols)
{
  if (H5Lexists(loc, name, H5P_DEFAULT) <= 0) return -1;
  hid_t d = H5Dopen2(loc, name, H5P_DEFAULT);
  if (d < 0) return -1;
  hid_t s = H5Dget_space(d);
  hsize_t dims[2] = {0, 1};
  int rank = H5Sget_simple_extent_dims(s, dims, NULL);
  int r = -1;
  if (rank >= 1 && rank <= 2 && dims[0] == rows && (rank == 1 ? 1 : dims[1]) == cols)
    r = (rows == 0 || H5Dread(d, memtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) >= 0) ? 0 : -1;
  H5Sclose(s);
  H5Dclose(d);
  return r;
}

int wrk_h5_read_vec3(hid_t loc, const char *name, double *x, double *y, double *z, size_t n)
{
  double *b = malloc((n ? n : 1) * 3 * sizeof *b);
  if (!b) return -1;
  int r = wrk_h5_read(loc, name, H5T_NATIVE_DOUBLE, b, n, 3);
  for (size_t i = 0; r == 0 && i < n; i++) {
    x[i] = b[3 * i];
    y[i] = b[3 * i + 1];
    z[i] = b[3 * i + 2];
  }
  free(b);
  return r;
}

int wrk_fsync_path(const char *path)
{
  int fd = open(path, O_RDONLY);
  if (fd < 0) return -1;
  int r = fsync(fd);
  close(fd);
  return r;
}

int wrk_mkdirs(const char *path)
{
  char buf[4096];
  size_t n = strlen(path);
  if (n == 0 || n >= sizeof buf) return -1;
  memcpy(buf, path, n + 1);
  for (size_t i = 1; i <= n; i++) {
    if (buf[i] == '/' || buf[i] == '\0') {
      char c = buf[i];
      buf[i] = '\0';
      if (mkdir(buf, 0777) != 0 && errno != EEXIST) return -1;
      buf[i] = c;
    }
  }
  return 0;
}

char *wrk_read_text(const char *path)
{
  FILE *f = fopen(path, "rb");
  if (!f) return NULL;
  size_t cap = 65536, len = 0;
  char *b = malloc(cap);
  size_t r;
  while (b && (r = fread(b + len, 1, cap - len - 1, f)) > 0) {
    len += r;
    if (cap - len < 2) {
      char *nb = realloc(b, cap *= 2);
      if (!nb) {
        free(b);
        b = NULL;
      } else
        b = nb;
    }
  }
  if (b) b[len] = '\0';
  fclose(f);
  return b;
}
