/* rubble report: the particle figures of the snapshot and velocityevolution presets, read
 * from the runs' snapshots (runs/<job>/snap_*.h5 beside the database, as the SL9 figure):
 * - ZM20 Fig. snapshot: each run's particles projected on the orbit plane at five moments
 *   (the start, periapse, 1 h and 4 h after it, the end), about the pile's centre of mass,
 *   the spheres of the progenitor's surface (at the start) yellow and the interior green, a
 *   red line towards the planet;
 * - ZM20 Fig. velocityevolution: the particles of the cross-section through the centre of
 *   mass parallel to the orbit plane (|z - z_com| below the particle's radius), each with a
 *   short line along its velocity relative to the centre of mass, coloured by speed, at
 *   four stages (1 h before periapse, 15 min and 1.5 h after, the end), in a window of
 *   +-2.5 body radii, the fastest line 0.6 radii long.
 * The moments are relative to the periapse time of the run's own job (its snapshots'
 * /Parameters job, the orbit of eng_encounter_setup); each panel shows the snapshot
 * nearest to its moment and says its time. */
#define _GNU_SOURCE
#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <hdf5.h>

#include "engine.h"
#include "job.h"
#include "sch.h"

typedef struct snap {
  double t, planet[3]; /* s; planet position in the frame, m */
  long n;
  double *x, *v, *s; /* 3n positions (m), 3n velocities (m/s), n radii (m) */
  double *m;         /* n masses, kg */
} snap;

static void snap_free(snap *s)
{
  free(s->x), free(s->v), free(s->s), free(s->m);
  memset(s, 0, sizeof *s);
}

/* The snapshot numbers of runs/<job>, ascending; the count (0 when none or no folder). */
static int snap_numbers(const char *rundir, const char *job, int *k, int max)
{
  char dir[4400];
  snprintf(dir, sizeof dir, "%s/%s", rundir, job);
  DIR *dp = opendir(dir);
  if (!dp) return 0;
  int n = 0;
  for (struct dirent *e; (e = readdir(dp));) {
    int i;
    char tail[8];
    if (sscanf(e->d_name, "snap_%d.%7s", &i, tail) == 2 && !strcmp(tail, "h5") && n < max)
      k[n++] = i;
  }
  closedir(dp);
  for (int a = 1; a < n; a++) /* insertion sort: a few hundred at most */
    for (int b = a; b > 0 && k[b - 1] > k[b]; b--) {
      int t = k[b];
      k[b] = k[b - 1], k[b - 1] = t;
    }
  return n;
}

static int read_ds(hid_t f, const char *name, double *out)
{
  hid_t d = H5Dopen2(f, name, H5P_DEFAULT);
  int r = d >= 0 && H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, out) >= 0 ? 0 : -1;
  if (d >= 0) H5Dclose(d);
  return r;
}

static int read_attr(hid_t g, const char *name, double *v)
{
  hid_t a = H5Aopen(g, name, H5P_DEFAULT);
  int r = a >= 0 && H5Aread(a, H5T_NATIVE_DOUBLE, v) >= 0 ? 0 : -1;
  if (a >= 0) H5Aclose(a);
  return r;
}

/* The job text of /Parameters (malloc'd), or NULL. */
static char *read_job(hid_t f)
{
  hid_t a = H5Aopen_by_name(f, "Parameters", "job", H5P_DEFAULT, H5P_DEFAULT);
  if (a < 0) return NULL;
  hid_t t = H5Aget_type(a), mt = H5Tcopy(H5T_C_S1);
  H5Tset_size(mt, H5T_VARIABLE);
  H5Tset_cset(mt, H5T_CSET_UTF8);
  char *s = NULL, *out = NULL;
  if (H5Tis_variable_str(t) > 0 && H5Aread(a, mt, &s) >= 0 && s) out = strdup(s);
  if (s) H5free_memory(s);
  H5Tclose(mt);
  H5Tclose(t);
  H5Aclose(a);
  return out;
}

/* runs/<job>/snap_<k>.h5 into s (job: its /Parameters job text, when asked). */
static int snap_read(const char *rundir, const char *job, int k, snap *s, char **jobtext)
{
  char path[4800];
  snprintf(path, sizeof path, "%s/%s/snap_%04d.h5", rundir, job, k);
  memset(s, 0, sizeof *s);
  H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
  hid_t f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) return -1;
  hid_t g = H5Gopen2(f, "Header", H5P_DEFAULT);
  double n = 0;
  int r =
      g >= 0 && read_attr(g, "Time", &s->t) == 0 && read_attr(g, "PlanetPosition", s->planet) == 0
          ? 0
          : -1;
  hid_t na = g >= 0 ? H5Aopen(g, "N", H5P_DEFAULT) : -1;
  if (na < 0 || H5Aread(na, H5T_NATIVE_DOUBLE, &n) < 0) r = -1;
  if (na >= 0) H5Aclose(na);
  if (g >= 0) H5Gclose(g);
  s->n = r == 0 && n >= 1 && n < 1e9 ? (long)n : 0;
  if (s->n) {
    s->x = malloc((size_t)s->n * 3 * sizeof *s->x), s->v = malloc((size_t)s->n * 3 * sizeof *s->v);
    s->s = malloc((size_t)s->n * sizeof *s->s), s->m = malloc((size_t)s->n * sizeof *s->m);
    if (!s->x || !s->v || !s->s || !s->m || read_ds(f, "Coordinates", s->x) ||
        read_ds(f, "Velocities", s->v) || read_ds(f, "Radii", s->s) || read_ds(f, "Masses", s->m))
      r = -1;
  } else
    r = -1;
  if (r == 0 && jobtext) *jobtext = read_job(f);
  H5Fclose(f);
  if (r) snap_free(s);
  return r;
}

/* Centre of mass position and velocity of every particle. */
static void com_of(const snap *s, double c[3], double u[3])
{
  double M = 0;
  for (int a = 0; a < 3; a++) c[a] = u[a] = 0;
  for (long i = 0; i < s->n; i++) {
    M += s->m[i];
    for (int a = 0; a < 3; a++)
      c[a] += s->m[i] * s->x[3 * i + a], u[a] += s->m[i] * s->v[3 * i + a];
  }
  for (int a = 0; a < 3; a++) c[a] /= M, u[a] /= M;
}

static int cmp_d(const void *a, const void *b)
{
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* The pile's centre for the cross-sections: the centre of mass and velocity of the
 * particles within 2.5 R of the particles' median position (the median lies in the pile
 * while it holds most of the mass, so particles shed far away do not shift it); all of
 * them when none is that close. */
static void pile_centre(const snap *s, double R, double c[3], double u[3])
{
  double *t = malloc((size_t)s->n * sizeof *t), med[3] = {0, 0, 0};
  for (int a = 0; t && a < 3; a++) {
    for (long i = 0; i < s->n; i++) t[i] = s->x[3 * i + a];
    qsort(t, (size_t)s->n, sizeof *t, cmp_d);
    med[a] = t[s->n / 2];
  }
  free(t);
  double M = 0, cc[3] = {0, 0, 0}, uu[3] = {0, 0, 0};
  for (long i = 0; i < s->n; i++) {
    double d2 = 0;
    for (int a = 0; a < 3; a++) d2 += pow(s->x[3 * i + a] - med[a], 2);
    if (d2 > 6.25 * R * R) continue;
    M += s->m[i];
    for (int a = 0; a < 3; a++)
      cc[a] += s->m[i] * s->x[3 * i + a], uu[a] += s->m[i] * s->v[3 * i + a];
  }
  if (!(M > 0)) {
    com_of(s, c, u);
    return;
  }
  for (int a = 0; a < 3; a++) c[a] = cc[a] / M, u[a] = uu[a] / M;
}

/* What a run's figures need from its job: periapse time, planet and body radii. */
typedef struct runinfo {
  int nk, k[4096];
  double t_peri, r_planet, r_body;
  char note[512];
} runinfo;

static int run_info(const char *rundir, const char *job, runinfo *ri)
{
  memset(ri, 0, sizeof *ri);
  ri->nk = snap_numbers(rundir, job, ri->k, 4096);
  if (ri->nk == 0) {
    snprintf(ri->note, sizeof ri->note, "%.100s: no snapshot on this host", job);
    return -1;
  }
  snap s;
  char *jt = NULL;
  if (snap_read(rundir, job, ri->k[0], &s, &jt)) {
    snprintf(ri->note, sizeof ri->note, "%.100s: snapshot %d unreadable", job, ri->k[0]);
    return -1;
  }
  snap_free(&s);
  wrk_job wj;
  wrk_errlist e;
  wrk_errlist_init(&e);
  eng_encounter enc;
  char err[256];
  int ok = jt && wrk_job_parse(jt, strlen(jt), &wj, &e) == 0 &&
           eng_encounter_setup(&wj.enc, &enc, err, sizeof err) == ENG_OK;
  if (ok) {
    ri->t_peri = enc.t_to_peri;
    ri->r_planet = wj.enc.planet.radius;
    ri->r_body = wj.body.radius;
  }
  if (jt) wrk_job_free(&wj);
  wrk_errlist_free(&e);
  free(jt);
  if (!ok) snprintf(ri->note, sizeof ri->note, "%.100s: the snapshot's job cannot be read", job);
  return ok ? 0 : -1;
}

/* The snapshot nearest to t_peri + dt (dt NAN: the first; INFINITY: the last), by reading
 * the times of the snapshots (their Header); -1 when none. */
static int nearest(const char *rundir, const char *job, const runinfo *ri, double dt, double *t_got)
{
  if (isnan(dt) || isinf(dt)) {
    int k = isnan(dt) ? ri->k[0] : ri->k[ri->nk - 1];
    snap s;
    if (snap_read(rundir, job, k, &s, NULL)) return -1;
    *t_got = s.t;
    snap_free(&s);
    return k;
  }
  /* every snapshot's Header time (a few hundred small reads at most) */
  int best = -1;
  double bd = INFINITY;
  for (int i = 0; i < ri->nk; i++) {
    char path[4800];
    snprintf(path, sizeof path, "%s/%s/snap_%04d.h5", rundir, job, ri->k[i]);
    hid_t f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
    hid_t g = f >= 0 ? H5Gopen2(f, "Header", H5P_DEFAULT) : -1;
    double t;
    if (g >= 0 && read_attr(g, "Time", &t) == 0 && fabs(t - ri->t_peri - dt) < bd)
      bd = fabs(t - ri->t_peri - dt), best = ri->k[i], *t_got = t;
    if (g >= 0) H5Gclose(g);
    if (f >= 0) H5Fclose(f);
  }
  return best;
}

static void add_note(char *buf, size_t len, size_t *o, const char *text)
{
  *o += (size_t)snprintf(buf + *o, len - *o, "%s%s", *o ? "; " : "", text);
  if (*o >= len) *o = len - 1;
}

/* Writes the figure (freed here), and says how many of the n runs it lacks. */
static int save_fig(sch_fig *fg, const char *dir, sch_rep_fig *f, size_t nd, size_t n, size_t *mo,
                    char *err, size_t errlen)
{
  char base[4200];
  snprintf(base, sizeof base, "%s/%s", dir, f->base);
  int rc = sch_fig_save(fg, base, &f->width, &f->height, err, errlen);
  sch_fig_free(fg);
  if (rc) return -1;
  f->drawn = 1;
  if (nd < n) {
    char line[128];
    snprintf(line, sizeof line, "%zu of %zu runs not done", n - nd, n);
    add_note(f->missing, sizeof f->missing, mo, line);
  }
  return 0;
}

static const sch_run *done_runs(const sch_runs *rs, const sch_run **out, size_t max, size_t *n)
{
  *n = 0;
  for (size_t i = 0; i < rs->n && *n < max; i++)
    if (!strcmp(rs->r[i].state, "done")) out[(*n)++] = &rs->r[i];
  return *n ? out[0] : NULL;
}

/* ---- Fig. snapshot ---- */

enum { SNAP_COLS = 5, SNAP_ROWS_MAX = 8 };

/* Surface spheres of the first snapshot (within a particle diameter of the outermost),
 * by index into the id-ordered arrays (snapshots hold particles in increasing id). */
static unsigned char *surface_of(const snap *s)
{
  unsigned char *f = calloc((size_t)s->n, 1);
  double c[3], u[3], rmax = 0, smean = 0;
  if (!f) return NULL;
  com_of(s, c, u);
  for (long i = 0; i < s->n; i++) {
    double d = sqrt(pow(s->x[3 * i] - c[0], 2) + pow(s->x[3 * i + 1] - c[1], 2) +
                    pow(s->x[3 * i + 2] - c[2], 2));
    rmax = fmax(rmax, d + s->s[i]);
    smean += s->s[i] / (double)s->n;
  }
  for (long i = 0; i < s->n; i++) {
    double d = sqrt(pow(s->x[3 * i] - c[0], 2) + pow(s->x[3 * i + 1] - c[1], 2) +
                    pow(s->x[3 * i + 2] - c[2], 2));
    f[i] = d + s->s[i] > rmax - 2 * smean;
  }
  return f;
}

static void snap_panel(sch_fig *fg, int panel, const snap *s, const unsigned char *surf,
                       const runinfo *ri, const char *label)
{
  double c[3], u[3];
  com_of(s, c, u);
  double *px = malloc((size_t)s->n * sizeof *px), *py = malloc((size_t)s->n * sizeof *py);
  double ext = 0;
  for (int want = 0; px && py && want < 2; want++) {
    size_t k = 0;
    for (long i = 0; i < s->n; i++)
      if ((surf && surf[i]) == want) {
        px[k] = (s->x[3 * i] - c[0]) / 1e3, py[k] = (s->x[3 * i + 1] - c[1]) / 1e3;
        ext = fmax(ext, fmax(fabs(px[k]), fabs(py[k])));
        k++;
      }
    sch_fig_add(fg, panel, px, py, k, want ? 8 : 2, SCH_FIG_POINTS | SCH_FIG_TINY,
                panel == 0 ? (want ? "surface at the start" : "interior") : NULL);
  }
  /* towards the planet: PlanetPosition - com, drawn from the centre of mass */
  double dx = s->planet[0] - c[0], dy = s->planet[1] - c[1], dd = hypot(dx, dy);
  if (dd > 0 && ext > 0) {
    double lx[2] = {0, 0.8 * ext * dx / dd}, ly[2] = {0, 0.8 * ext * dy / dd};
    sch_fig_add(fg, panel, lx, ly, 2, 3, SCH_FIG_LINE, panel == 0 ? "towards the planet" : NULL);
  }
  free(px);
  free(py);
  char t[320];
  double dist =
      sqrt(pow(s->planet[0] - c[0], 2) + pow(s->planet[1] - c[1], 2) + pow(s->planet[2] - c[2], 2));
  snprintf(t, sizeof t, "%s%st - t_peri = %+.2f h, d = %.2f R_p", label, label[0] ? ": " : "",
           (s->t - ri->t_peri) / 3600.0, ri->r_planet > 0 ? dist / ri->r_planet : NAN);
  sch_fig_panel(fg, panel, t, "x (km)", "y (km)", SCH_FIG_EQUAL);
}

int sch_rep_snapshots(db *d, const sch_runs *rs, const char *rundir, const char *dir,
                      sch_rep_fig *f, char *err, size_t errlen)
{
  (void)d;
  const sch_run *done[SNAP_ROWS_MAX];
  size_t nd;
  done_runs(rs, done, SNAP_ROWS_MAX, &nd);
  snprintf(f->base, sizeof f->base, "snapshots_%s", rs->campaign);
  snprintf(f->title, sizeof f->title,
           "particles on the orbit plane (km, about the centre of mass): %s (ZM20 Fig. snapshot)",
           rs->campaign);
  sch_fig *fg = sch_fig_new(SNAP_COLS, nd ? (int)nd : 1, f->title);
  static const double when[SNAP_COLS] = {NAN, 0, 3600, 4 * 3600, INFINITY};
  size_t mo = 0, no = 0;
  for (size_t r = 0; r < nd; r++) {
    char label[128];
    sch_run_label(rs, (size_t)(done[r] - rs->r), label, sizeof label);
    runinfo *ri = malloc(sizeof *ri);
    if (!ri || run_info(rundir, done[r]->job, ri)) {
      for (int c = 0; c < SNAP_COLS; c++) {
        sch_fig_panel(fg, (int)r * SNAP_COLS + c, c ? "" : label, "x (km)", "y (km)", 0);
        sch_fig_note(fg, (int)r * SNAP_COLS + c, "snapshot not on this host");
      }
      add_note(f->missing, sizeof f->missing, &mo, ri ? ri->note : "out of memory");
      free(ri);
      continue;
    }
    snap s0;
    unsigned char *surf =
        snap_read(rundir, done[r]->job, ri->k[0], &s0, NULL) ? NULL : surface_of(&s0);
    if (surf) snap_free(&s0);
    int last = -1;
    for (int c = 0; c < SNAP_COLS; c++) {
      int panel = (int)r * SNAP_COLS + c;
      double tg;
      int k = nearest(rundir, done[r]->job, ri, when[c], &tg);
      snap s;
      if (k < 0 || k == last || snap_read(rundir, done[r]->job, k, &s, NULL)) {
        sch_fig_panel(fg, panel, c ? "" : label, "x (km)", "y (km)", 0);
        sch_fig_note(fg, panel, k == last ? "(the snapshot of the panel before)" : "no snapshot");
        continue;
      }
      last = k;
      snap_panel(fg, panel, &s, surf, ri, c ? "" : label);
      snap_free(&s);
    }
    char line[256];
    snprintf(line, sizeof line, "%s: %d snapshots", label, ri->nk);
    add_note(f->notes, sizeof f->notes, &no, line);
    free(surf);
    free(ri);
  }
  sch_fig_caption(fg, "columns: the start, periapse, 1 h and 4 h after it, the end (the nearest "
                      "snapshot to each); yellow: the progenitor's surface spheres; red: towards "
                      "the planet");
  return save_fig(fg, dir, f, nd, rs->n, &mo, err, errlen);
}

/* ---- Fig. velocityevolution ---- */

enum { VEL_ROWS = 4, VEL_COLS_MAX = 4, VEL_BINS = 5 };

/* One panel: the cross-section's particles and their velocity lines, binned by speed on
 * [0, umax] (umax common to the figure, so colours compare across panels). */
static void vel_panel(sch_fig *fg, int panel, const snap *s, const runinfo *ri, double umax,
                      const char *title)
{
  static const int colour[VEL_BINS] = {0, 9, 2, 8, 3}; /* slow blue ... fast red */
  double c[3], u[3], R = ri->r_body > 0 ? ri->r_body : 1000, len = 0.6 * R; /* the fastest */
  pile_centre(s, R, c, u);
  size_t cap = (size_t)s->n * 3 + 1;
  double *px = malloc((size_t)s->n * sizeof *px), *py = malloc((size_t)s->n * sizeof *py);
  double *lx = malloc(cap * sizeof *lx), *ly = malloc(cap * sizeof *ly);
  size_t np = 0;
  for (long i = 0; px && py && i < s->n; i++)
    if (fabs(s->x[3 * i + 2] - c[2]) < s->s[i])
      px[np] = s->x[3 * i] - c[0], py[np++] = s->x[3 * i + 1] - c[1];
  sch_fig_add(fg, panel, px, py, np, 7, SCH_FIG_POINTS | SCH_FIG_TINY, NULL);
  for (int b = 0; lx && ly && b < VEL_BINS; b++) {
    size_t k = 0;
    for (long i = 0; i < s->n; i++) {
      if (!(fabs(s->x[3 * i + 2] - c[2]) < s->s[i])) continue;
      double ux = s->v[3 * i] - u[0], uy = s->v[3 * i + 1] - u[1], uz = s->v[3 * i + 2] - u[2];
      double sp = sqrt(ux * ux + uy * uy + uz * uz);
      int bin = umax > 0 ? (int)fmin(VEL_BINS - 1, floor(sp / umax * VEL_BINS)) : 0;
      if (bin != b) continue;
      double x0 = s->x[3 * i] - c[0], y0 = s->x[3 * i + 1] - c[1];
      double sc = umax > 0 ? len / umax : 0;
      lx[k] = x0, ly[k++] = y0;
      lx[k] = x0 + ux * sc, ly[k++] = y0 + uy * sc;
      lx[k] = NAN, ly[k++] = NAN; /* the pen lifts */
    }
    char lab[96];
    snprintf(lab, sizeof lab, "|u| %.3g-%.3g m/s", umax * b / VEL_BINS, umax * (b + 1) / VEL_BINS);
    sch_fig_add(fg, panel, lx, ly, k, colour[b], SCH_FIG_LINE | SCH_FIG_THIN, lab);
  }
  free(px), free(py), free(lx), free(ly);
  sch_fig_panel(fg, panel, title, "x (m)", "y (m)", SCH_FIG_EQUAL);
  sch_fig_range(fg, panel, -2.5 * R, 2.5 * R, -2.5 * R, 2.5 * R);
}

/* The largest speed about the centre of mass in the cross-section of a snapshot. */
static double max_speed(const snap *s, double R)
{
  double c[3], u[3], m = 0;
  pile_centre(s, R, c, u);
  for (long i = 0; i < s->n; i++)
    if (fabs(s->x[3 * i + 2] - c[2]) < s->s[i])
      m = fmax(m, sqrt(pow(s->v[3 * i] - u[0], 2) + pow(s->v[3 * i + 1] - u[1], 2) +
                       pow(s->v[3 * i + 2] - u[2], 2)));
  return m;
}

int sch_rep_velocity(db *d, const sch_runs *rs, const char *rundir, const char *dir, sch_rep_fig *f,
                     char *err, size_t errlen)
{
  (void)d;
  const sch_run *done[VEL_COLS_MAX];
  size_t nd;
  done_runs(rs, done, VEL_COLS_MAX, &nd);
  snprintf(f->base, sizeof f->base, "velocity_%s", rs->campaign);
  snprintf(f->title, sizeof f->title,
           "velocities in the cross-section through the centre of mass: %s (ZM20 Fig. "
           "velocityevolution)",
           rs->campaign);
  int cols = nd ? (int)nd : 1;
  sch_fig *fg = sch_fig_new(cols, VEL_ROWS, f->title);
  static const double when[VEL_ROWS] = {-3600, 900, 5400, INFINITY};
  static const char *const stage[VEL_ROWS] = {"a", "b", "c", "d"};
  snap s[VEL_COLS_MAX][VEL_ROWS];
  memset(s, 0, sizeof s);
  runinfo *ri = calloc(VEL_COLS_MAX, sizeof *ri);
  double umax = 0;
  size_t mo = 0, no = 0;
  for (size_t c = 0; ri && c < nd; c++) {
    if (run_info(rundir, done[c]->job, &ri[c])) {
      add_note(f->missing, sizeof f->missing, &mo, ri[c].note);
      continue;
    }
    for (int r = 0; r < VEL_ROWS; r++) {
      double tg;
      int k = nearest(rundir, done[c]->job, &ri[c], when[r], &tg);
      if (k >= 0 && snap_read(rundir, done[c]->job, k, &s[c][r], NULL) == 0)
        umax = fmax(umax, max_speed(&s[c][r], ri[c].r_body > 0 ? ri[c].r_body : 1000));
    }
  }
  for (size_t c = 0; c < nd; c++) {
    char label[128];
    sch_run_label(rs, (size_t)(done[c] - rs->r), label, sizeof label);
    for (int r = 0; r < VEL_ROWS; r++) {
      int panel = r * cols + (int)c;
      char t[200];
      if (!s[c][r].n) {
        snprintf(t, sizeof t, "%s%d %s", stage[r], (int)c + 1, label);
        sch_fig_panel(fg, panel, t, "x (m)", "y (m)", 0);
        sch_fig_note(fg, panel, "snapshot not on this host");
        continue;
      }
      snprintf(t, sizeof t, "%s%d %s: t - t_peri = %+.2f h", stage[r], (int)c + 1, label,
               (s[c][r].t - ri[c].t_peri) / 3600.0);
      vel_panel(fg, panel, &s[c][r], &ri[c], umax, t);
    }
    char line[200];
    snprintf(line, sizeof line, "%s: the fastest particle of its cross-sections %.3g m/s", label,
             umax);
    if (c == 0) add_note(f->notes, sizeof f->notes, &no, line);
  }
  sch_fig_caption(fg, "rows: 1 h before periapse, 15 min and 1.5 h after it, the end (the nearest "
                      "snapshot); lines: velocity about the pile's centre of mass (the particles "
                      "within 2.5 R of their median), the "
                      "fastest 0.6 R long; grey: the particles of the cross-section");
  for (size_t c = 0; c < VEL_COLS_MAX; c++)
    for (int r = 0; r < VEL_ROWS; r++) snap_free(&s[c][r]);
  free(ri);
  return save_fig(fg, dir, f, nd, rs->n, &mo, err, errlen);
}
