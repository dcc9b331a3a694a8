/* Thin HDF5 helpers shared by the snapshot, series, checkpoint and pile-cache writers, and
 * the worker's few plain-file helpers.
 * All return 0 on success and -1 on failure (HDF5's own error printing is turned off by
 * wrk_h5_quiet; callers write their own message). */
#ifndef RUBBLE_WRK_H5UTIL_H
#define RUBBLE_WRK_H5UTIL_H

#include <stddef.h>
#include <stdint.h>
#include <hdf5.h>

void wrk_h5_quiet(void);
int wrk_h5_attr_double(hid_t loc, const char *name, double v);
int wrk_h5_attr_doubles(hid_t loc, const char *name, const double *v, size_t n);
int wrk_h5_attr_i64(hid_t loc, const char *name, int64_t v);
int wrk_h5_attr_str(hid_t loc, const char *name, const char *s);
int wrk_h5_attr_read_double(hid_t loc, const char *name, double *v);
int wrk_h5_attr_read_i64(hid_t loc, const char *name, int64_t *v);
/* malloc'd string, NULL when absent or unreadable. */
char *wrk_h5_attr_read_str(hid_t loc, const char *name);

/* A rows x cols dataset (cols = 1: one-dimensional) of memtype; compressed with shuffle +
 * deflate in chunks when compress != 0 and rows > 0. units (may be NULL) becomes the
 * dataset's "Units" attribute. */
int wrk_h5_write(hid_t loc, const char *name, hid_t memtype, const void *data, size_t rows,
                 size_t cols, int compress, const char *units);
/* Three arrays interleaved as an N x 3 dataset. */
int wrk_h5_write_vec3(hid_t loc, const char *name, const double *x, const double *y,
                      const double *z, size_t n, int compress, const char *units);
/* Reads a dataset whose shape must be rows x cols. */
int wrk_h5_read(hid_t loc, const char *name, hid_t memtype, void *data, size_t rows, size_t cols);
int wrk_h5_read_vec3(hid_t loc, const char *name, double *x, double *y, double *z, size_t n);
/* Rows of a dataset (its first dimension), or -1. */
long wrk_h5_rows(hid_t loc, const char *name);

/* fsync a file or directory by path. */
int wrk_fsync_path(const char *path);
/* mkdir -p. */
int wrk_mkdirs(const char *path);
/* malloc'd contents of a text file, NULL if it cannot be read. */
char *wrk_read_text(const char *path);

#endif
