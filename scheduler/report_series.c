/* rubble report: the largest remnant's elongation, spin period and Omega_hat against time
 * from periapse (ZM20 Figs. tidalprocess_*, rollingfriction v10/v6) and its path in the
 * (alpha1, Omega_hat) plane (Fig. spin_path), from the database's series table. Drawn, as
 * the paper computes them, for the "bound particles" (the particles of the final LR
 * followed back through the run: the series' bound_* columns, schema 8); the largest
 * clump at each output (the columns before them) is drawn dashed beside them, and alone
 * for results of older workers, which the figure's notes then say. */
#define _GNU_SOURCE
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "engine.h"
#include "sch.h"

enum { C_T, C_EPS, C_A1, C_P, C_W, C_BEPS, C_BA1, C_BP, C_BW, NCOLV };

typedef struct jser {
  char job[40];
  double *v[NCOLV];
  size_t n;
  size_t nb; /* rows with the bound particles' values */
} jser;

typedef struct serset {
  jser *j;
  size_t n;
} serset;

/* Rows: job, idx, t_peri_s, eps, alpha1, alpha2, period_h, omega_hat, m_lr_over_m0,
 * bound_eps, bound_alpha1, bound_alpha2, bound_period_h, bound_omega_hat (db_series). */
static int ser_cb(void *ud, int ncol, const char *const *names, const char *const *vals,
                  const int *types)
{
  serset *s = ud;
  (void)names;
  if (ncol < 14 || !vals[0]) return 0;
  if (s->n == 0 || strcmp(s->j[s->n - 1].job, vals[0])) {
    jser *nj = realloc(s->j, (s->n + 1) * sizeof *nj);
    if (!nj) return 1;
    s->j = nj;
    memset(&s->j[s->n], 0, sizeof *s->j);
    snprintf(s->j[s->n].job, sizeof s->j[s->n].job, "%s", vals[0]);
    s->n++;
  }
  jser *j = &s->j[s->n - 1];
  static const int col[NCOLV] = {2, 3, 4, 6, 7, 9, 10, 12, 13};
  for (int k = 0; k < NCOLV; k++) {
    double *a = realloc(j->v[k], (j->n + 1) * sizeof *a);
    if (!a) return 1;
    j->v[k] = a;
    a[j->n] = types[col[k]] == DB_NULL ? NAN : strtod(vals[col[k]], NULL);
  }
  j->v[C_T][j->n] /= 3600.0; /* hours from periapse */
  j->nb += isfinite(j->v[C_BEPS][j->n]);
  j->n++;
  return 0;
}

static void serset_free(serset *s)
{
  for (size_t i = 0; i < s->n; i++)
    for (int k = 0; k < NCOLV; k++) free(s->j[i].v[k]);
  free(s->j);
}

/* The most common value of a field among the done runs with series. */
static double mode_of(const sch_runs *rs, size_t off)
{
  double best = NAN;
  size_t bn = 0;
  for (size_t i = 0; i < rs->n; i++) {
    double v = *(const double *)((const char *)&rs->r[i] + off);
    size_t c = 0;
    for (size_t k = 0; k < rs->n; k++) c += *(const double *)((const char *)&rs->r[k] + off) == v;
    if (c > bn) bn = c, best = v;
  }
  return best;
}

/* Column of run r in a split figure, or -1 when it belongs to none. */
static int column_of(const sch_runs *rs, const sch_run *r, int split, double mb, double mm,
                     int *ncols)
{
  if (split == 1) {
    int packs = 0;
    for (size_t i = 0; i < rs->n; i++) packs |= strcmp(rs->r[i].packing, rs->r[0].packing) != 0;
    *ncols = packs ? 2 : 1;
    return packs && !strcmp(r->packing, "hcp") ? 1 : 0;
  }
  if (split == 2) {
    *ncols = 2;
    return r->beta == mb ? 0 : r->mu_s == mm ? 1 : -1;
  }
  *ncols = 1;
  return 0;
}

int sch_rep_timeseries(db *d, const sch_runs *rs, int split, const char *dir, sch_rep_fig *f,
                       char *err, size_t errlen)
{
  serset s = {0};
  if (db_series(d, rs->campaign, ser_cb, &s, err, errlen)) {
    serset_free(&s);
    return -1;
  }
  snprintf(f->base, sizeof f->base, "series_%s", rs->campaign);
  snprintf(f->title, sizeof f->title, "largest remnant against time from periapse: %s", rs->campaign);
  double mb = mode_of(rs, offsetof(sch_run, beta)), mm = mode_of(rs, offsetof(sch_run, mu_s));
  int ncols = 1;
  if (rs->n) column_of(rs, &rs->r[0], split, mb, mm, &ncols);
  sch_fig *fg = sch_fig_new(ncols, 3, f->title);
  static const char *const yl[3] = {"eps (elongation)", "spin period (h)", "Omega_hat"};
  for (int c = 0; c < ncols; c++) {
    char t[128];
    if (split == 2)
      snprintf(t, sizeof t, c ? "mu_S = %g, beta varies" : "beta = %g, mu_S varies", c ? mm : mb);
    else
      snprintf(t, sizeof t, "%s", ncols == 2 ? (c ? "HCP" : "RCP") : rs->campaign);
    for (int k = 0; k < 3; k++)
      sch_fig_panel(fg, k * ncols + c, k == 0 ? t : "", "time from periapse (h)", yl[k], 0);
  }
  size_t with = 0, bound = 0;
  double epsmax = 0;
  char epsjob[128] = "";
  for (size_t i = 0; i < s.n; i++) {
    long ri = sch_runs_find(rs, s.j[i].job);
    if (ri < 0) continue;
    int nc, c = column_of(rs, &rs->r[ri], split, mb, mm, &nc);
    if (c < 0) continue;
    char label[128];
    sch_run_label(rs, (size_t)ri, label, sizeof label);
    static const int yk[3] = {C_EPS, C_P, C_W}, yb[3] = {C_BEPS, C_BP, C_BW};
    int hb = s.j[i].nb > 0; /* the bound particles, with the largest clump dashed */
    /* the run both series share (beta = mb and mu_S = mm) goes into both columns */
    int also = split == 2 && c == 0 && rs->r[ri].mu_s == mm;
    for (int cc = c; cc <= (also ? 1 : c); cc++)
      for (int k = 0; k < 3; k++) {
        if (hb)
          sch_fig_add(fg, k * ncols + cc, s.j[i].v[C_T], s.j[i].v[yb[k]], s.j[i].n, (int)ri,
                      SCH_FIG_LINE, k == 0 ? label : NULL);
        sch_fig_add(fg, k * ncols + cc, s.j[i].v[C_T], s.j[i].v[yk[k]], s.j[i].n, (int)ri,
                    hb ? SCH_FIG_DASHED | SCH_FIG_THIN : SCH_FIG_LINE, k == 0 && !hb ? label : NULL);
      }
    int ke = hb ? C_BEPS : C_EPS;
    for (size_t q = 0; q < s.j[i].n; q++)
      if (s.j[i].v[ke][q] > epsmax) {
        epsmax = s.j[i].v[ke][q];
        snprintf(epsjob, sizeof epsjob, "%s", label);
      }
    with++;
    bound += hb;
  }
  char base[4200];
  snprintf(base, sizeof base, "%s/%s", dir, f->base);
  int rc = sch_fig_save(fg, base, &f->width, &f->height, err, errlen);
  sch_fig_free(fg);
  serset_free(&s);
  if (rc) return -1;
  f->drawn = 1;
  if (with < rs->n)
    snprintf(f->missing, sizeof f->missing, "%zu of %zu runs have no series in the database (not "
                                            "done, or run before schema 6)", rs->n - with, rs->n);
  if (with)
    snprintf(f->notes, sizeof f->notes,
             "solid: the bound particles (the final LR's particles at each output, as ZM20 3.1 "
             "computes them) for %zu of %zu runs, dashed: the largest clump at each output%s; "
             "largest elongation of the bound particles along any series: %.3f (%s)",
             bound, with, bound < with ? " (alone, solid, for runs of workers before schema 8)" : "",
             epsmax, epsjob);
  return 0;
}

static void limits(sch_fig *fg, double a1)
{
  static const double phis[] = {18, 27, 32};
  static const int styles[] = {SCH_FIG_LINE, SCH_FIG_DASHED, SCH_FIG_THIN};
  enum { N = 200 };
  for (int k = 0; k < 3; k++) {
    double x[N], lo[N], hi[N];
    for (int i = 0; i < N; i++) {
      x[i] = a1 + (1 - a1) * i / (N - 1.0);
      char e[128];
      if (eng_theory_spin_limits(phis[k], x[i], x[i], &lo[i], &hi[i], e, sizeof e) != ENG_OK)
        lo[i] = hi[i] = NAN;
    }
    char label[64];
    snprintf(label, sizeof label, "limits phi = %g deg", phis[k]);
    sch_fig_add(fg, 0, x, lo, N, -1, styles[k], NULL);
    sch_fig_add(fg, 0, x, hi, N, -1, styles[k], label);
  }
}

int sch_rep_spin_path(db *d, const sch_runs *rs, const char *dir, sch_rep_fig *f, char *err,
                      size_t errlen)
{
  serset s = {0};
  if (db_series(d, rs->campaign, ser_cb, &s, err, errlen)) {
    serset_free(&s);
    return -1;
  }
  snprintf(f->base, sizeof f->base, "spin_path_%s", rs->campaign);
  snprintf(f->title, sizeof f->title, "spin path in the (alpha1, Omega_hat) plane: %s (ZM20 Fig. spin_path)",
           rs->campaign);
  sch_fig *fg = sch_fig_new(1, 1, f->title);
  sch_fig_panel(fg, 0, "", "alpha1 = c/a", "Omega_hat (own bulk density)", 0);
  double amin = 1;
  size_t o = 0, with = 0;
  for (size_t i = 0; i < s.n; i++) {
    long ri = sch_runs_find(rs, s.j[i].job);
    if (ri < 0 || s.j[i].n == 0) continue;
    char label[128];
    sch_run_label(rs, (size_t)ri, label, sizeof label);
    /* the paper's path is the bound particles' (ZM20 4.4); the largest clump's for older results */
    int hb = s.j[i].nb > 0, ka = hb ? C_BA1 : C_A1, kw = hb ? C_BW : C_W;
    const double *a1 = s.j[i].v[ka], *w = s.j[i].v[kw];
    sch_fig_add(fg, 0, a1, w, s.j[i].n, (int)ri, SCH_FIG_LINE, label);
    size_t last = s.j[i].n - 1;
    sch_fig_add(fg, 0, &a1[last], &w[last], 1, 3, SCH_FIG_POINTS | SCH_FIG_BIG, NULL);
    double jmin = 1;
    for (size_t q = 0; q < s.j[i].n; q++)
      if (isfinite(a1[q])) jmin = fmin(jmin, a1[q]);
    amin = fmin(amin, jmin);
    o += (size_t)snprintf(f->notes + o, sizeof f->notes - o, "%s%s%s: alpha1 %.3f -> %.3f (min %.3f), "
                          "Omega_hat %.3f -> %.3f", with ? "; " : "", label,
                          hb ? "" : " (largest clump: no bound-particle series)", a1[0], a1[last],
                          jmin, w[0], w[last]);
    if (o >= sizeof f->notes) o = sizeof f->notes - 1;
    with++;
  }
  double a1 = fmax(0.05, floor(amin * 20) / 20);
  limits(fg, a1);
  sch_fig_range(fg, 0, a1, 1, 0, 1.0);
  sch_fig_caption(fg, "the final LR's particles; red dots: the ends; grey: Holsapple's prolate "
                      "limits (permitted between a phi's two)");
  char base[4200];
  snprintf(base, sizeof base, "%s/%s", dir, f->base);
  int rc = sch_fig_save(fg, base, &f->width, &f->height, err, errlen);
  sch_fig_free(fg);
  serset_free(&s);
  if (rc) return -1;
  f->drawn = 1;
  if (with < rs->n)
    snprintf(f->missing, sizeof f->missing, "%zu of %zu runs have no series in the database",
             rs->n - with, rs->n);
  return 0;
}
