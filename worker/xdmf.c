/* XDMF sidecars: each snapshot as a Polyvertex grid, and series.xmf as a temporal
 * collection, so that ParaView opens a run directly (XDMF 3 reader). */
#define _GNU_SOURCE
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "h5util.h"
#include "snapshot.h"

static void item(FILE *f, const char *h5, const char *ds, size_t n, int cols, const char *ntype)
{
  if (cols > 1)
    fprintf(f, "        <DataItem Dimensions=\"%zu %d\"", n, cols);
  else
    fprintf(f, "        <DataItem Dimensions=\"%zu\"", n);
  fprintf(f, " NumberType=\"%s\" Precision=\"8\" Format=\"HDF\">%s:/%s</DataItem>\n", ntype, h5,
          ds);
}

static void attribute(FILE *f, const char *h5, const char *ds, size_t n, int cols,
                      const char *ntype)
{
  fprintf(f, "      <Attribute Name=\"%s\" AttributeType=\"%s\" Center=\"Node\">\n", ds,
          cols == 3 ? "Vector" : "Scalar");
  item(f, h5, ds, n, cols, ntype);
  fprintf(f, "      </Attribute>\n");
}

/* One particle grid referring to snapshot file h5 (a name relative to the .xmf). */
static void grid(FILE *f, const char *name, const char *h5, size_t n, double t)
{
  fprintf(f, "    <Grid Name=\"%s\" GridType=\"Uniform\">\n", name);
  fprintf(f, "      <Time Value=\"%.17g\"/>\n", t);
  fprintf(f,
          "      <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"%zu\" "
          "NodesPerElement=\"1\"/>\n",
          n);
  fprintf(f, "      <Geometry GeometryType=\"XYZ\">\n");
  item(f, h5, "Coordinates", n, 3, "Float");
  fprintf(f, "      </Geometry>\n");
  attribute(f, h5, "Velocities", n, 3, "Float");
  attribute(f, h5, "Spins", n, 3, "Float");
  attribute(f, h5, "Masses", n, 1, "Float");
  attribute(f, h5, "Radii", n, 1, "Float");
  attribute(f, h5, "ParticleIDs", n, 1, "UInt");
  attribute(f, h5, "ClumpIDs", n, 1, "Int");
  fprintf(f, "    </Grid>\n");
}

static FILE *open_tmp(const char *path, char *tmp, size_t len)
{
  snprintf(tmp, len, "%s.tmp", path);
  return fopen(tmp, "w");
}

static int finish(FILE *f, const char *tmp, const char *path, char *err, size_t errlen)
{
  int bad = ferror(f);
  if (fclose(f) != 0 || bad || rename(tmp, path) != 0) {
    remove(tmp);
    snprintf(err, errlen, "%s: cannot write the XDMF file", path);
    return -1;
  }
  return 0;
}

static const char *head =
    "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
    "<Xdmf Version=\"3.0\" xmlns:xi=\"http://www.w3.org/2001/XInclude\">\n  <Domain>\n";

int wrk_xdmf_snapshot(const char *dir, int index, size_t n, double t, char *err, size_t errlen)
{
  char path[4200], tmp[4300], h5[32], name[32];
  snprintf(path, sizeof path, "%s/snap_%04d.xmf", dir, index);
  snprintf(h5, sizeof h5, "snap_%04d.h5", index);
  snprintf(name, sizeof name, "snap_%04d", index);
  FILE *f = open_tmp(path, tmp, sizeof tmp);
  if (!f) {
    snprintf(err, errlen, "%s: cannot create", path);
    return -1;
  }
  fputs(head, f);
  grid(f, name, h5, n, t);
  fputs("  </Domain>\n</Xdmf>\n", f);
  return finish(f, tmp, path, err, errlen);
}

int wrk_xdmf_series(const char *dir, int count, char *err, size_t errlen)
{
  char path[4200], tmp[4300];
  snprintf(path, sizeof path, "%s/series.xmf", dir);
  FILE *f = open_tmp(path, tmp, sizeof tmp);
  if (!f) {
    snprintf(err, errlen, "%s: cannot create", path);
    return -1;
  }
  fputs(head, f);
  fputs("    <Grid Name=\"run\" GridType=\"Collection\" CollectionType=\"Temporal\">\n", f);
  wrk_h5_quiet();
  for (int k = 0; k < count; k++) {
    char h5[32], full[4300], name[32];
    snprintf(h5, sizeof h5, "snap_%04d.h5", k);
    snprintf(name, sizeof name, "snap_%04d", k);
    snprintf(full, sizeof full, "%s/%s", dir, h5);
    hid_t s = H5Fopen(full, H5F_ACC_RDONLY, H5P_DEFAULT);
    if (s < 0) continue; /* a missing snapshot is left out, not fatal */
    double t = 0;
    int64_t n = 0;
    hid_t g = H5Gopen2(s, "Header", H5P_DEFAULT);
    int ok = g >= 0 && wrk_h5_attr_read_double(g, "Time", &t) == 0 &&
             wrk_h5_attr_read_i64(g, "N", &n) == 0;
    if (g >= 0) H5Gclose(g);
    H5Fclose(s);
    if (ok) grid(f, name, h5, (size_t)n, t);
  }
  fputs("    </Grid>\n  </Domain>\n</Xdmf>\n", f);
  return finish(f, tmp, path, err, errlen);
}
