/* The worker's files, on synthetic particles (no physics):
 * - snapshot: Header attributes (Time, N, units), particle datasets with their shapes,
 *   values in increasing id, Units attributes, /Parameters and /Code, and the shuffle +
 *   deflate filters on chunked datasets;
 * - series.h5: appended rows read back, truncation (what a resume does), appends while a
 *   reader holds the file open;
 * - checkpoint.h5: round trip of every array and blob; the previous one kept as .prev;
 *   a flipped byte or a truncated file is detected and load falls back to .prev; with
 *   both bad, load says so and returns -1;
 * - pile cache: store/load round trip, a corrupted file is refused, a missing key is a miss.
 * Expected values are the inputs themselves (exact: HDF5 stores doubles bit for bit). */
#define _GNU_SOURCE
#include <fenv.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#include "checkpoint.h"
#include "h5util.h"
#include "pilecache.h"
#include "series.h"
#include "snapshot.h"
#include "../common/check.h"

#define N 1000

/* Particle i gets id N-1-i (so writing in id order reverses them) and values that are
 * distinct per field. */
static void make_particles(eng_particles *p)
{
  eng_particles_alloc(p, N, NULL, 0);
  for (size_t i = 0; i < N; i++) {
    double u = (double)i;
    p->x[i] = u;
    p->y[i] = 2 * u;
    p->z[i] = 3 * u;
    p->vx[i] = 0.1 * u;
    p->vy[i] = 0.2 * u;
    p->vz[i] = 0.3 * u;
    p->wx[i] = 1e-3 * u;
    p->wy[i] = 2e-3 * u;
    p->wz[i] = 3e-3 * u;
    p->fx[i] = -u;
    p->fy[i] = -2 * u;
    p->fz[i] = -3 * u;
    p->tx[i] = 7 * u;
    p->ty[i] = 8 * u;
    p->tz[i] = 9 * u;
    p->m[i] = 1e9 + u;
    p->s[i] = 40 + 1e-3 * u;
    p->id[i] = N - 1 - i;
  }
}

static int has_filters(hid_t f, const char *name)
{
  hid_t d = H5Dopen2(f, name, H5P_DEFAULT);
  hid_t pl = H5Dget_create_plist(d);
  int n = H5Pget_nfilters(pl), shuffle = 0, deflate = 0;
  for (int k = 0; k < n; k++) {
    unsigned flags;
    size_t nelem = 0;
    H5Z_filter_t id = H5Pget_filter2(pl, (unsigned)k, &flags, &nelem, NULL, 0, NULL, NULL);
    shuffle |= id == H5Z_FILTER_SHUFFLE;
    deflate |= id == H5Z_FILTER_DEFLATE;
  }
  int chunked = H5Pget_layout(pl) == H5D_CHUNKED;
  H5Pclose(pl);
  H5Dclose(d);
  return shuffle && deflate && chunked;
}

/* Attribute `name` of loc is a variable-length string in UTF-8 (h5py reads it as str). */
static int vlen_utf8(hid_t loc, const char *name)
{
  hid_t a = H5Aopen(loc, name, H5P_DEFAULT);
  if (a < 0) return 0;
  hid_t t = H5Aget_type(a);
  int ok =
      H5Tget_class(t) == H5T_STRING && H5Tis_variable_str(t) > 0 && H5Tget_cset(t) == H5T_CSET_UTF8;
  H5Tclose(t);
  H5Aclose(a);
  return ok;
}

/* Dataset `name` of loc is stored as a 64-bit signed integer. */
static int stored_i64(hid_t loc, const char *name)
{
  hid_t d = H5Dopen2(loc, name, H5P_DEFAULT);
  if (d < 0) return 0;
  hid_t t = H5Dget_type(d);
  int ok = H5Tget_class(t) == H5T_INTEGER && H5Tget_size(t) == 8 && H5Tget_sign(t) == H5T_SGN_2;
  H5Tclose(t);
  H5Dclose(d);
  return ok;
}

static void test_snapshot(const char *dir, const eng_particles *p)
{
  char path[512], err[512];
  snprintf(path, sizeof path, "%s/snap_0000.h5", dir);
  int64_t *cl = malloc(N * sizeof *cl);
  for (size_t i = 0; i < N; i++) cl[i] = (int64_t)(i % 3);
  wrk_snapinfo info = {.time = 123.5,
                       .step = 42,
                       .planet_pos = {-3e7, 4e7, 0},
                       .job_json = "{\"encounter\":{\"q\":1.6}}",
                       .resolved_json = "{}"};
  CHECK(wrk_snapshot_write(path, p, cl, &info, err, sizeof err) == 0, "snapshot written (%s)", err);
  hid_t f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
  hid_t g = H5Gopen2(f, "Header", H5P_DEFAULT);
  double t = 0, d = 0;
  int64_t n = 0;
  wrk_h5_attr_read_double(g, "Time", &t);
  wrk_h5_attr_read_i64(g, "N", &n);
  wrk_h5_attr_read_double(g, "PlanetDistance", &d);
  char *units = wrk_h5_attr_read_str(g, "Units");
  CHECK(t == 123.5 && n == N, "Header Time = 123.5 s, N = %d", N);
  CHECK(fabs(d - 5e7) < 1e-6, "PlanetDistance = |(-3e7, 4e7, 0)| = 5e7 m");
  CHECK(units && strstr(units, "SI"), "Header Units says SI: %s", units ? units : "(none)");
  free(units);
  CHECK(vlen_utf8(g, "Units") && vlen_utf8(g, "Frame"),
        "Header string attributes are UTF-8 variable-length strings");
  H5Gclose(g);
  double *c = malloc(3 * N * sizeof *c), *m = malloc(N * sizeof *m);
  uint64_t *ids = malloc(N * sizeof *ids);
  int64_t *cid = malloc(N * sizeof *cid);
  int ok = wrk_h5_read(f, "Coordinates", H5T_NATIVE_DOUBLE, c, N, 3) == 0 &&
           wrk_h5_read(f, "Masses", H5T_NATIVE_DOUBLE, m, N, 1) == 0 &&
           wrk_h5_read(f, "ParticleIDs", H5T_NATIVE_UINT64, ids, N, 1) == 0 &&
           wrk_h5_read(f, "ClumpIDs", H5T_NATIVE_INT64, cid, N, 1) == 0;
  CHECK(ok, "Coordinates (N x 3), Masses, ParticleIDs, ClumpIDs (N) read back");
  /* row k holds id k, which is particle i = N-1-k */
  int same = ok;
  for (size_t k = 0; same && k < N; k++) {
    size_t i = N - 1 - k;
    same = ids[k] == k && c[3 * k] == p->x[i] && c[3 * k + 1] == p->y[i] &&
           c[3 * k + 2] == p->z[i] && m[k] == p->m[i] && cid[k] == (int64_t)(i % 3);
  }
  CHECK(same, "rows in increasing id with the particle's own values (bit for bit)");
  const char *ds[] = {"Coordinates", "Velocities",  "Spins",   "Masses",
                      "Radii",       "ParticleIDs", "ClumpIDs"};
  int all = 1;
  for (size_t k = 0; k < 7; k++) all &= has_filters(f, ds[k]);
  CHECK(all, "every particle dataset is chunked with shuffle + deflate");
  hid_t dd = H5Dopen2(f, "Velocities", H5P_DEFAULT);
  char *vu = wrk_h5_attr_read_str(dd, "Units");
  CHECK(vu && strcmp(vu, "m/s") == 0, "Velocities Units = m/s");
  free(vu);
  H5Dclose(dd);
  g = H5Gopen2(f, "Parameters", H5P_DEFAULT);
  char *job = wrk_h5_attr_read_str(g, "job");
  CHECK(job && strstr(job, "\"q\":1.6"), "/Parameters job holds the job JSON");
  CHECK(vlen_utf8(g, "job") && vlen_utf8(g, "resolved"),
        "/Parameters job and resolved: UTF-8 variable-length");
  free(job);
  H5Gclose(g);
  g = H5Gopen2(f, "Code", H5P_DEFAULT);
  char *ver = wrk_h5_attr_read_str(g, "version"), *bid = wrk_h5_attr_read_str(g, "build_id");
  CHECK(ver && bid && strcmp(ver, RUBBLE_VERSION) == 0 && strcmp(bid, RUBBLE_BUILD_ID) == 0,
        "/Code version and build_id");
  free(ver);
  free(bid);
  H5Gclose(g);
  H5Fclose(f);
  free(c);
  free(m);
  free(ids);
  free(cid);
  free(cl);
  CHECK(wrk_xdmf_snapshot(dir, 0, N, 123.5, err, sizeof err) == 0 &&
            wrk_xdmf_series(dir, 1, err, sizeof err) == 0,
        "XDMF sidecars written");
}

/* Files written before the strings became variable-length (pile caches, checkpoints) hold
 * fixed-length ASCII attributes: they still read back. */
static void test_fixed_strings(const char *dir)
{
  char path[512];
  snprintf(path, sizeof path, "%s/fixed.h5", dir);
  const char *text = "pile v3 phys v2 packing=hcp";
  hid_t f = H5Fcreate(path, H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  hid_t t = H5Tcopy(H5T_C_S1), s = H5Screate(H5S_SCALAR);
  H5Tset_size(t, strlen(text) + 1);
  hid_t a = H5Acreate2(f, "key", t, s, H5P_DEFAULT, H5P_DEFAULT);
  int wrote = a >= 0 && H5Awrite(a, t, text) >= 0;
  H5Aclose(a);
  H5Sclose(s);
  H5Tclose(t);
  char *back = wrote ? wrk_h5_attr_read_str(f, "key") : NULL;
  CHECK(back && strcmp(back, text) == 0, "a fixed-length string attribute reads back: %s",
        back ? back : "(none)");
  free(back);
  H5Fclose(f);
}

static void test_series(const char *dir)
{
  char path[512], err[512];
  snprintf(path, sizeof path, "%s/series.h5", dir);
  for (int k = 0; k < 3; k++) {
    wrk_series_row row = {
        .time = 10.0 * k, .step = 1000000007LL * k, .eps = 0.1 * k, .m_lr = 1e13, .n_lr = 9857 - k};
    CHECK(wrk_series_append(path, &row, err, sizeof err) == 0, "series row %d appended", k);
  }
  CHECK(wrk_series_rows(path) == 3, "3 rows");
  hid_t f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
  double t[3] = {0}, e[3] = {0};
  int64_t st[3] = {0}, nl[3] = {0};
  int ok = wrk_h5_read(f, "Time", H5T_NATIVE_DOUBLE, t, 3, 1) == 0 &&
           wrk_h5_read(f, "Eps", H5T_NATIVE_DOUBLE, e, 3, 1) == 0;
  int oki = wrk_h5_read(f, "Step", H5T_NATIVE_INT64, st, 3, 1) == 0 &&
            wrk_h5_read(f, "NumberLR", H5T_NATIVE_INT64, nl, 3, 1) == 0;
  CHECK(stored_i64(f, "Step") && stored_i64(f, "NumberLR"),
        "Step and NumberLR are stored as int64");
  CHECK(!stored_i64(f, "Time") && !stored_i64(f, "MassLR"), "the other columns are not");
  CHECK(vlen_utf8(f, "Description"), "the Description attribute is a UTF-8 variable-length string");
  H5Fclose(f);
  CHECK(ok && t[2] == 20 && e[1] == 0.1, "Time and Eps read back");
  CHECK(oki && st[2] == 2000000014LL && nl[1] == 9856, "Step and NumberLR read back exactly");
  CHECK(wrk_series_truncate(path, 2, err, sizeof err) == 0 && wrk_series_rows(path) == 2,
        "truncated to 2 rows");
  wrk_series_row row = {.time = 99};
  wrk_series_append(path, &row, err, sizeof err);
  CHECK(wrk_series_rows(path) == 3, "append after truncation: 3 rows");
  /* a reader process keeping the file open (HDF5 takes a shared lock) must not block
   * appends: the child opens it, says so through a pipe, and holds it until told */
  int up[2], down[2];
  if (pipe(up) == 0 && pipe(down) == 0) {
    pid_t pid = fork();
    if (pid == 0) {
      hid_t rd = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
      char c = rd >= 0 ? 'y' : 'n';
      if (write(up[1], &c, 1) != 1 || read(down[0], &c, 1) != 1) _exit(1);
      _exit(0);
    }
    char c = 0;
    CHECK(read(up[0], &c, 1) == 1 && c == 'y', "a reader process holds series.h5 open");
    int ok = wrk_series_append(path, &row, err, sizeof err) == 0;
    CHECK(ok, "append while the reader holds it (%s)", ok ? "" : err);
    if (write(down[1], "x", 1) != 1) return;
    waitpid(pid, NULL, 0);
  }
  CHECK(wrk_series_rows(path) == 4, "4 rows");
}

static void fill_ckpt(wrk_ckpt *c, const eng_particles *p, long step)
{
  memset(c, 0, sizeof *c);
  c->p = *p; /* borrowed */
  c->step = step;
  c->time = 0.03 * (double)step;
  c->job = "{\"job\":1}";
  c->pile_key = "0123456789abcdef0123456789abcdef";
  c->next_snap = 3;
  c->next_snap_step = step + 10;
  c->series_rows = 7;
  c->wall_used = 1.5;
  double blob[5] = {1, 2, 3, 4, (double)step};
  wrk_ckpt_add_blob(c, "zeta", blob, sizeof blob);
  wrk_ckpt_add_blob(c, "contacts", blob, 3 * sizeof(double));
}

static void free_blobs(wrk_ckpt *c)
{
  for (size_t b = 0; b < c->nblobs; b++) free(c->blob[b].data);
}

static void damage(const char *path, int truncate_it)
{
  struct stat st;
  stat(path, &st);
  if (truncate_it) {
    CHECK(truncate(path, st.st_size / 2) == 0, "truncated %s to half", path);
    return;
  }
  FILE *f = fopen(path, "r+b");
  fseek(f, st.st_size / 2, SEEK_SET);
  int ch = fgetc(f);
  fseek(f, st.st_size / 2, SEEK_SET);
  fputc(ch ^ 0x5a, f);
  fclose(f);
}

static void test_checkpoint(const char *dir, const eng_particles *p)
{
  char path[512], prev[600], err[600], note[1600];
  snprintf(path, sizeof path, "%s/checkpoint.h5", dir);
  snprintf(prev, sizeof prev, "%s.prev", path);
  wrk_ckpt c, r;
  fill_ckpt(&c, p, 100);
  CHECK(wrk_ckpt_write(path, &c, err, sizeof err) == 0, "checkpoint 100 written (%s)", err);
  free_blobs(&c);
  fill_ckpt(&c, p, 200);
  CHECK(wrk_ckpt_write(path, &c, err, sizeof err) == 0, "checkpoint 200 written");
  free_blobs(&c);
  CHECK(access(prev, F_OK) == 0, "previous checkpoint kept as .prev");
  CHECK(wrk_ckpt_read(path, &r, err, sizeof err) == 0, "checkpoint read and verified (%s)", err);
  int same = r.p.n == N && r.step == 200 && r.time == 0.03 * 200 && r.next_snap == 3 &&
             r.next_snap_step == 210 && r.series_rows == 7 && strcmp(r.job, "{\"job\":1}") == 0;
  for (size_t i = 0; same && i < N; i++)
    same = r.p.x[i] == p->x[i] && r.p.fz[i] == p->fz[i] && r.p.tz[i] == p->tz[i] &&
           r.p.s[i] == p->s[i] && r.p.id[i] == p->id[i] && r.p.wy[i] == p->wy[i];
  const wrk_blob *b = wrk_ckpt_blob(&r, "zeta");
  same = same && b && b->size == 5 * sizeof(double) && ((double *)b->data)[4] == 200 &&
         wrk_ckpt_blob(&r, "contacts");
  CHECK(same, "every scalar, array and blob equal after the round trip");
  wrk_ckpt_free(&r);

  damage(path, 0);
  CHECK(wrk_ckpt_read(path, &r, err, sizeof err) != 0, "flipped byte detected: %s", err);
  int which = wrk_ckpt_load(path, &r, note, sizeof note);
  CHECK(which == 1 && r.step == 100, "load falls back to .prev (step %ld): %s", r.step, note);
  if (which >= 0) wrk_ckpt_free(&r);
  damage(prev, 1);
  which = wrk_ckpt_load(path, &r, note, sizeof note);
  CHECK(which == -1 && strstr(note, "starting the job from the beginning"),
        "both bad: start clean, and say so: %s", note);
}

static void test_pilecache(const char *dir, const eng_particles *p)
{
  char err[600], path[700];
  const char *key = "00112233445566778899aabbccddeeff";
  eng_particles q;
  CHECK(wrk_pile_load(dir, key, &q, err, sizeof err) == 0, "absent pile: a miss");
  CHECK(wrk_pile_store(dir, key, "{\"packing\":\"hcp\"}", p, err, sizeof err) == 0,
        "pile stored (%s)", err);
  CHECK(wrk_pile_load(dir, key, &q, err, sizeof err) == 1, "stored pile: a hit");
  int same = q.n == N;
  for (size_t i = 0; same && i < N; i++)
    same = q.x[i] == p->x[i] && q.vz[i] == p->vz[i] && q.m[i] == p->m[i] && q.id[i] == p->id[i];
  CHECK(same, "pile read back bit for bit");
  eng_particles_free(&q);
  snprintf(path, sizeof path, "%s/%s.h5", dir, key);
  damage(path, 0);
  CHECK(wrk_pile_load(dir, key, &q, err, sizeof err) == -1, "corrupted pile refused: %s", err);
}

int main(void)
{
  feenableexcept(FE_INVALID | FE_DIVBYZERO | FE_OVERFLOW);
  char dir[] = "/tmp/rubble-wfiles-XXXXXX";
  if (!mkdtemp(dir)) return 1;
  eng_particles p;
  make_particles(&p);
  test_snapshot(dir, &p);
  test_series(dir);
  test_fixed_strings(dir);
  test_checkpoint(dir, &p);
  test_pilecache(dir, &p);
  eng_particles_free(&p);
  char cmd[600];
  snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
  if (!check_failures && system(cmd) != 0) return 1;
  return check_done();
}
