/* Test helper: alters a checkpoint.h5 the way another build would have written it.
 *   ckpt_tool attr PATH NAME VALUE  the string attribute NAME (build_id,
 *                              physics_version) becomes VALUE (the checksum, which covers
 *                              the state, stays valid)
 *   ckpt_tool shrink PATH BLOB the engine block BLOB loses 8 bytes, written back with a
 *                              valid checksum (another layout of the same format)
 * Exit 0 on success, 1 otherwise. */
#define _GNU_SOURCE
#include <hdf5.h>
#include <stdio.h>
#include <string.h>
#include "checkpoint.h"
#include "h5util.h"

static int set_attr(const char *path, const char *name, const char *value)
{
  wrk_h5_quiet();
  hid_t f = H5Fopen(path, H5F_ACC_RDWR, H5P_DEFAULT);
  if (f < 0) return 1;
  int bad = H5Adelete(f, name) < 0 || wrk_h5_attr_str(f, name, value) != 0;
  return (H5Fclose(f) < 0 || bad) ? 1 : 0;
}

static int shrink(const char *path, const char *blob)
{
  wrk_ckpt c;
  char err[600] = "no such block of 8 bytes or more";
  if (wrk_ckpt_read(path, &c, err, sizeof err) != 0) {
    fprintf(stderr, "%s\n", err);
    return 1;
  }
  int rc = 1;
  for (size_t b = 0; b < c.nblobs; b++)
    if (strcmp(c.blob[b].name, blob) == 0 && c.blob[b].size >= 8) {
      c.blob[b].size -= 8;
      rc = wrk_ckpt_write(path, &c, err, sizeof err) != 0;
    }
  if (rc) fprintf(stderr, "shrink %s: %s\n", blob, err);
  wrk_ckpt_free(&c);
  return rc;
}

int main(int argc, char **argv)
{
  if (argc == 5 && strcmp(argv[1], "attr") == 0) return set_attr(argv[2], argv[3], argv[4]);
  if (argc == 4 && strcmp(argv[1], "shrink") == 0) return shrink(argv[2], argv[3]);
  fprintf(stderr, "usage: ckpt_tool attr PATH NAME VALUE | shrink PATH BLOB\n");
  return 1;
}
