/* Outcome maps of scattered points with their spread: one tile per grid point of the
 * outcome_stats view (its replicas' mean), the tiles a Voronoi tessellation in picture
 * coordinates over continuous axes, so a refined (non-uniform) set of points is drawn as
 * it was sampled and a uniform grid as equal cells (the Voronoi tiles of a rectangular
 * lattice are its cells, bounded at the midpoints). A fourth panel gives the majority
 * outcome class; where the replicas of a point disagree on the class, that tile is
 * hatched there and ringed in every panel. `--sd` draws the standard deviations instead
 * of the means. Used by `rubble map` when a campaign has replicas or is not a full grid
 * (`--cells auto`), or always with `--cells voronoi`. */
#define _GNU_SOURCE
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cairo.h>
#include <cairo-svg.h>

#include "map_int.h"
#include "sch.h"

/* layout, pixels (sch_map_spread_size is the contract the tests check) */
enum {
  NQ = 3,
  NP = NQ + 1,
  MAXG = 64,
  MAXV = 64 /* vertices of a tile: a convex polygon cut from a rectangle */
};

void sch_map_spread_size(int rows, int *width, int *height)
{
  *width = NP * CW + 20;
  *height = TOP + rows * RH + CB;
}

typedef struct mpt {
  double q, v;
  double val[NQ], sd[NQ];
  double frac[3];                /* deformation, shedding, disruption */
  int n, n_jobs, n_classes, cls; /* cls: majority class 0..2, -1 none */
  size_t g;
} mpt;

typedef struct spread {
  size_t ngroup_axes;
  const char *const *axes;
  char *groups[MAXG];
  size_t ng;
  double dl[MAXG];      /* each row's d_limit line, planet radii; NAN: none */
  char note[MAXG][256]; /* and what the row label says of it */
  mpt *p;
  size_t n, cap;
  int overflow;
} spread;

static const char *const classes[3] = {"deformation", "shedding", "disruption"};

static double num(const char *v, int type) { return type == DB_NULL ? NAN : strtod(v, NULL); }

/* Rows: group axes..., q, v_inf, n, n_jobs, n_classes, outcome_class, 3 means, 3 sds,
 * 3 fractions. */
static int row_cb(void *ud, int ncol, const char *const *names, const char *const *vals,
                  const int *types)
{
  spread *s = ud;
  (void)names;
  size_t g0 = s->ngroup_axes;
  if ((size_t)ncol < g0 + 15 || types[g0] == DB_NULL || types[g0 + 1] == DB_NULL) return 0;
  char key[512] = "";
  size_t o = 0;
  for (size_t i = 0; i < g0 && o + 1 < sizeof key; i++) {
    char buf[64];
    o += (size_t)snprintf(key + o, sizeof key - o, "%s%s=%s", i ? "  " : "", s->axes[i],
                          sch_cell(vals[i], types[i], buf, sizeof buf));
  }
  size_t gi;
  for (gi = 0; gi < s->ng && strcmp(s->groups[gi], key); gi++) {}
  if (gi == s->ng) {
    if (s->ng == MAXG) {
      s->overflow = 1;
      return 1;
    }
    s->groups[s->ng++] = strdup(key);
  }
  if (s->n == s->cap) {
    s->cap = s->cap ? 2 * s->cap : 256;
    mpt *np = realloc(s->p, s->cap * sizeof *np);
    if (!np) {
      s->overflow = 1;
      return 1;
    }
    s->p = np;
  }
  mpt *p = &s->p[s->n++];
  const char *const *v = vals + g0;
  const int *t = types + g0;
  p->g = gi;
  p->q = num(v[0], t[0]);
  p->v = num(v[1], t[1]);
  p->n = atoi(v[2] ? v[2] : "0");
  p->n_jobs = atoi(v[3] ? v[3] : "0");
  p->n_classes = atoi(v[4] ? v[4] : "0");
  p->cls = -1;
  for (int k = 0; k < 3 && t[5] != DB_NULL; k++)
    if (!strcmp(v[5], classes[k])) p->cls = k;
  for (int k = 0; k < NQ; k++) {
    p->val[k] = num(v[6 + k], t[6 + k]);
    p->sd[k] = num(v[9 + k], t[9 + k]);
    p->frac[k] = num(v[12 + k], t[12 + k]);
  }
  return 0;
}

static int load(db *d, const char *campaign, spread *s, char *name, size_t namelen, char *err,
                size_t errlen)
{
  cJSON *axes;
  const char *cols[96];
  size_t nc;
  if (sch_map_campaign(d, campaign, name, namelen, &axes, cols, 64, &nc, err, errlen)) return -1;
  static const char *const tail[] = {"q",
                                     "v_inf",
                                     "n",
                                     "n_jobs",
                                     "n_classes",
                                     "outcome_class",
                                     "m_lr_over_m0_mean",
                                     "eps_lr_mean",
                                     "p_lr_over_p0_mean",
                                     "m_lr_over_m0_sd",
                                     "eps_lr_sd",
                                     "p_lr_over_p0_sd",
                                     "frac_deformation",
                                     "frac_shedding",
                                     "frac_disruption"};
  for (size_t i = 0; i < 15; i++) cols[nc + i] = tail[i];
  s->axes = cols;
  s->ngroup_axes = nc;
  int rc = db_outcome_stats(d, name, cols, nc + 15, NULL, 0, NULL, 0, row_cb, s, err, errlen);
  /* the group keys were formatted while cols was alive; the names are not kept */
  s->axes = NULL;
  cJSON_Delete(axes);
  if (rc) return -1;
  if (s->overflow) {
    snprintf(err, errlen, "the map holds at most %d panel rows", MAXG);
    return -1;
  }
  if (!s->n) {
    snprintf(err, errlen, "campaign %s has no jobs with q and v_inf", name);
    return -1;
  }
  return 0;
}

static int dcmp(const void *a, const void *b)
{
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

static size_t distinct(double *x, size_t n)
{
  qsort(x, n, sizeof *x, dcmp);
  size_t k = 0;
  for (size_t i = 0; i < n; i++) k += i == 0 || x[i] != x[i - 1];
  return k;
}

/* auto: points are drawn as tiles when some point has replicas or a group's points are
 * not the full product of its q and V_inf values (a refined campaign). O(n log n). */
static int wants_tiles(const spread *s)
{
  for (size_t i = 0; i < s->n; i++)
    if (s->p[i].n_jobs > 1) return 1;
  double *q = malloc((s->n + 1) * sizeof *q), *v = malloc((s->n + 1) * sizeof *v);
  int tiles = !q || !v;
  for (size_t g = 0; g < s->ng && !tiles; g++) {
    size_t n = 0;
    for (size_t i = 0; i < s->n; i++)
      if (s->p[i].g == g) q[n] = s->p[i].q, v[n++] = s->p[i].v;
    tiles = n != distinct(q, n) * distinct(v, n);
  }
  free(q);
  free(v);
  return tiles;
}

/* ---- geometry: a tile is the panel rectangle cut by the bisector of each other point ---- */
typedef struct poly {
  double x[MAXV], y[MAXV];
  int n;
} poly;

/* Keeps the part of p where (x - mx) * nx + (y - my) * ny <= 0 (Sutherland-Hodgman). */
static void clip(poly *p, double mx, double my, double nx, double ny)
{
  poly o = {.n = 0};
  for (int i = 0; i < p->n; i++) {
    int j = (i + 1) % p->n;
    double si = (p->x[i] - mx) * nx + (p->y[i] - my) * ny;
    double sj = (p->x[j] - mx) * nx + (p->y[j] - my) * ny;
    if (si <= 0 && o.n < MAXV) {
      o.x[o.n] = p->x[i];
      o.y[o.n++] = p->y[i];
    }
    if ((si < 0) != (sj < 0) && si != sj && o.n < MAXV) {
      double t = si / (si - sj);
      o.x[o.n] = p->x[i] + t * (p->x[j] - p->x[i]);
      o.y[o.n++] = p->y[i] + t * (p->y[j] - p->y[i]);
    }
  }
  *p = o;
}

typedef struct frame {
  double x0, y0, vlo, vhi, qlo, qhi;
} frame;

static double px(const frame *f, double v) { return f->x0 + (v - f->vlo) / (f->vhi - f->vlo) * PW; }
static double py(const frame *f, double q)
{
  return f->y0 + PH - (q - f->qlo) / (f->qhi - f->qlo) * PH;
}

static void tile(const spread *s, size_t i, const frame *f, poly *t)
{
  *t = (poly){.x = {f->x0, f->x0 + PW, f->x0 + PW, f->x0},
              .y = {f->y0, f->y0, f->y0 + PH, f->y0 + PH},
              .n = 4};
  double xi = px(f, s->p[i].v), yi = py(f, s->p[i].q);
  for (size_t j = 0; j < s->n && t->n; j++) {
    if (j == i || s->p[j].g != s->p[i].g) continue;
    double xj = px(f, s->p[j].v), yj = py(f, s->p[j].q);
    if (xj == xi && yj == yi) continue;
    clip(t, (xi + xj) / 2, (yi + yj) / 2, xj - xi, yj - yi);
  }
}

static void path(cairo_t *cr, const poly *t)
{
  cairo_new_path(cr);
  for (int k = 0; k < t->n; k++) (k ? cairo_line_to : cairo_move_to)(cr, t->x[k], t->y[k]);
  cairo_close_path(cr);
}

static void hatch_poly(cairo_t *cr, const poly *t, double r, double g, double b)
{
  cairo_save(cr);
  path(cr, t);
  cairo_clip(cr);
  cairo_set_source_rgb(cr, r, g, b);
  cairo_set_line_width(cr, 1.2);
  double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
  for (int k = 0; k < t->n; k++) {
    x0 = fmin(x0, t->x[k]), x1 = fmax(x1, t->x[k]);
    y0 = fmin(y0, t->y[k]), y1 = fmax(y1, t->y[k]);
  }
  /* lines on a fixed diagonal lattice, so hatching lines up across tiles */
  for (double d = floor((x0 - y1) / 6) * 6; d < x1 - y0; d += 6) {
    cairo_move_to(cr, d + y0, y0);
    cairo_line_to(cr, d + y1, y1);
  }
  cairo_stroke(cr);
  cairo_restore(cr);
}

static void axes(cairo_t *cr, const frame *f, double d_limit)
{
  char buf[32];
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 1);
  cairo_rectangle(cr, f->x0, f->y0, PW, PH);
  cairo_stroke(cr);
  double st = sch_tick_step(f->vlo, f->vhi, 5);
  for (double v = ceil(f->vlo / st) * st; v <= f->vhi + 1e-9 * st; v += st) {
    snprintf(buf, sizeof buf, "%g", fabs(v) < 1e-9 * st ? 0.0 : v);
    sch_map_text(cr, px(f, v), f->y0 + PH + 13, 10, 0.5, buf);
  }
  st = sch_tick_step(f->qlo, f->qhi, 5);
  for (double q = ceil(f->qlo / st) * st; q <= f->qhi + 1e-9 * st; q += st) {
    snprintf(buf, sizeof buf, "%g", q);
    sch_map_text(cr, f->x0 - 4, py(f, q) + 4, 10, 1.0, buf);
  }
  sch_map_text(cr, f->x0 + PW / 2.0, f->y0 + PH + 30, 11, 0.5, "V_inf (km/s)");
  cairo_save(cr);
  cairo_translate(cr, f->x0 - 42, f->y0 + PH / 2.0);
  cairo_rotate(cr, -M_PI / 2);
  sch_map_text(cr, 0, 0, 11, 0.5, "q (planet radii)");
  cairo_restore(cr);
  if (d_limit > f->qlo && d_limit < f->qhi) {
    double y = py(f, d_limit);
    sch_map_d_limit_line(cr, f->x0, f->x0 + PW, y);
    sch_map_text(cr, f->x0 + PW - 4, y - 4, 10, 1.0, "d_limit");
  }
}

/* class colours: deformation, shedding, disruption */
static const double ccol[3][3] = {{0.62, 0.79, 0.88}, {0.99, 0.68, 0.38}, {0.70, 0.09, 0.17}};

static void panel(cairo_t *cr, const spread *s, size_t g, int k, const frame *f, double lo,
                  double hi, int sd)
{
  poly t;
  for (size_t i = 0; i < s->n; i++) {
    const mpt *p = &s->p[i];
    if (p->g != g) continue;
    tile(s, i, f, &t);
    if (t.n < 3) continue;
    path(cr, &t);
    double val = k < NQ ? (sd ? p->sd[k] : p->val[k]) : NAN;
    if (p->n == 0 || (k < NQ && !isfinite(val)) || (k == NQ && p->cls < 0)) {
      cairo_set_source_rgb(cr, 0.85, 0.85, 0.85);
      cairo_fill(cr);
      hatch_poly(cr, &t, 0.55, 0.55, 0.55);
      continue;
    }
    double r, gg, b;
    if (k < NQ)
      sch_map_colour(hi > lo ? (val - lo) / (hi - lo) : 0.5, &r, &gg, &b);
    else
      r = ccol[p->cls][0], gg = ccol[p->cls][1], b = ccol[p->cls][2];
    cairo_set_source_rgb(cr, r, gg, b);
    cairo_fill_preserve(cr);
    cairo_set_source_rgba(cr, 1, 1, 1, 0.35);
    cairo_set_line_width(cr, 0.5);
    cairo_stroke(cr);
    if (k == NQ && p->n_classes > 1) hatch_poly(cr, &t, 0, 0, 0);
  }
  for (size_t i = 0; i < s->n; i++) {
    const mpt *p = &s->p[i];
    if (p->g != g) continue;
    double x = px(f, p->v), y = py(f, p->q);
    cairo_new_path(cr);
    if (p->n_classes > 1) { /* the replicas disagree on the class: a ring */
      cairo_arc(cr, x, y, 4, 0, 2 * M_PI);
      cairo_set_source_rgb(cr, 1, 1, 1);
      cairo_set_line_width(cr, 2.5);
      cairo_stroke_preserve(cr);
      cairo_set_source_rgb(cr, 0, 0, 0);
      cairo_set_line_width(cr, 1);
      cairo_stroke(cr);
    } else { /* where a point was run */
      cairo_arc(cr, x, y, 0.9, 0, 2 * M_PI);
      cairo_set_source_rgba(cr, 0, 0, 0, 0.6);
      cairo_fill(cr);
    }
  }
}

static void class_legend(cairo_t *cr, double x0, double y0)
{
  for (int k = 0; k < 3; k++) {
    double x = x0 + k * 88;
    cairo_set_source_rgb(cr, ccol[k][0], ccol[k][1], ccol[k][2]);
    cairo_rectangle(cr, x, y0, 14, 14);
    cairo_fill(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    sch_map_text(cr, x + 18, y0 + 11, 10, 0, classes[k]);
  }
  sch_map_text(cr, x0, y0 + 32, 10, 0, "hatched / ringed: the replicas disagree");
}

/* Data ranges: M_lr/M0 on [0, 1] as the paper draws it (means), the rest on the data, the
 * means' P_lr/P0 up to SCH_MAP_P_CAP (returns 1 when it cut the range there). */
static int ranges(const spread *s, int sd, double *lo, double *hi)
{
  for (int k = 0; k < NQ; k++) {
    lo[k] = INFINITY;
    hi[k] = -INFINITY;
    for (size_t i = 0; i < s->n; i++) {
      double v = sd ? s->p[i].sd[k] : s->p[i].val[k];
      if (s->p[i].n && isfinite(v)) lo[k] = fmin(lo[k], v), hi[k] = fmax(hi[k], v);
    }
    if (!isfinite(lo[k])) lo[k] = 0, hi[k] = 1;
    if (sd) lo[k] = 0;
    if (!sd && k == 0) lo[k] = 0, hi[k] = 1;
    if (!(hi[k] > lo[k])) hi[k] = lo[k] + (sd ? 1e-3 : 1);
  }
  int clipped = !sd && hi[2] > SCH_MAP_P_CAP && lo[2] < SCH_MAP_P_CAP;
  if (clipped) hi[2] = SCH_MAP_P_CAP;
  return clipped;
}

/* The axes' extent: the points' range and half the outermost spacing beyond it. */
static void extent(const spread *s, int q, double *lo, double *hi)
{
  double a = INFINITY, b = -INFINITY, a2 = INFINITY, b2 = -INFINITY;
  for (size_t i = 0; i < s->n; i++) {
    double x = q ? s->p[i].q : s->p[i].v;
    a = fmin(a, x), b = fmax(b, x);
  }
  for (size_t i = 0; i < s->n; i++) {
    double x = q ? s->p[i].q : s->p[i].v;
    if (x > a) a2 = fmin(a2, x);
    if (x < b) b2 = fmax(b2, x);
  }
  double ma = isfinite(a2) ? (a2 - a) / 2 : 0.5, mb = isfinite(b2) ? (b - b2) / 2 : 0.5;
  *lo = a - ma;
  *hi = b + mb;
}

static int draw(const spread *s, const sch_map_opts *o, const char *campaign, sch_map_info *info,
                char *err, size_t errlen)
{
  static const char *const titles[2][NP] = {
      {"M_lr / M0 (mean)", "eps_lr (mean)", "P_lr / P0 (mean)", "outcome class (majority)"},
      {"M_lr / M0 (sd)", "eps_lr (sd)", "P_lr / P0 (sd)", "outcome class (majority)"}};
  int W, H, rows = (int)s->ng;
  sch_map_spread_size(rows, &W, &H);
  size_t len = strlen(o->out);
  int svg = len > 4 && !strcmp(o->out + len - 4, ".svg");
  cairo_surface_t *sf = svg ? cairo_svg_surface_create(o->out, W, H)
                            : cairo_image_surface_create(CAIRO_FORMAT_RGB24, W, H);
  cairo_t *cr = cairo_create(sf);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_set_source_rgb(cr, 0, 0, 0);
  char title[512];
  snprintf(title, sizeof title,
           "rubble outcome map: campaign %s (%d points, %d with a result, %d with replicas "
           "that disagree)",
           campaign, info->points, info->points - info->missing, info->mixed);
  sch_map_text(cr, 20, 24, 14, 0, title);
  double lo[NQ], hi[NQ];
  int p_clipped = ranges(s, o->sd, lo, hi);
  frame f;
  extent(s, 0, &f.vlo, &f.vhi);
  extent(s, 1, &f.qlo, &f.qhi);
  for (int k = 0; k < NP; k++)
    sch_map_text(cr, 20 + k * CW + ML + PW / 2.0, TOP - 12, 13, 0.5, titles[o->sd][k]);
  for (int g = 0; g < rows; g++) {
    double y0 = TOP + g * RH;
    cairo_set_source_rgb(cr, 0, 0, 0);
    char label[1024];
    snprintf(label, sizeof label, "%s%s%s%s", s->groups[g],
             *s->groups[g] && s->note[g][0] ? "   " : "", s->note[g],
             isfinite(s->dl[g]) && (s->dl[g] < f.qlo || s->dl[g] > f.qhi)
                 ? ": outside the q range, no line"
                 : "");
    info->d_limit[g] = s->dl[g];
    sch_map_text(cr, 20, y0 + 16, 12, 0, label);
    for (int k = 0; k < NP; k++) {
      f.x0 = 20 + k * CW + ML;
      f.y0 = y0 + RL;
      panel(cr, s, (size_t)g, k, &f, k < NQ ? lo[k] : 0, k < NQ ? hi[k] : 1, o->sd);
      axes(cr, &f, s->dl[g]);
    }
  }
  char ptitle[96];
  snprintf(ptitle, sizeof ptitle, SCH_MAP_P_CAP_TITLE " (mean)", SCH_MAP_P_CAP);
  for (int k = 0; k < NQ; k++)
    sch_map_colour_bar(cr, 20 + k * CW + ML, TOP + rows * RH + 8, lo[k], hi[k],
                       k == 2 && p_clipped ? ptitle : titles[o->sd][k]);
  info->p_lo = lo[2], info->p_hi = hi[2];
  class_legend(cr, 20 + NQ * CW + ML, TOP + rows * RH + 8);
  if (sch_map_finish(cr, sf, svg, o->out, err, errlen)) return -1;
  info->width = W;
  info->height = H;
  info->rows = rows;
  info->cols = NP;
  info->panels = rows * NP;
  return 0;
}

/* Rows in the order of their keys, as map.c orders its rows (insertion sort: <= 64 rows). */
static void sort_rows(spread *s)
{
  size_t ord[MAXG], rank[MAXG];
  for (size_t i = 0; i < s->ng; i++) ord[i] = i;
  for (size_t i = 1; i < s->ng; i++)
    for (size_t j = i; j > 0 && strcmp(s->groups[ord[j - 1]], s->groups[ord[j]]) > 0; j--) {
      size_t t = ord[j];
      ord[j] = ord[j - 1];
      ord[j - 1] = t;
    }
  char *g[MAXG];
  for (size_t k = 0; k < s->ng; k++) g[k] = s->groups[ord[k]], rank[ord[k]] = k;
  for (size_t k = 0; k < s->ng; k++) s->groups[k] = g[k];
  for (size_t i = 0; i < s->n; i++) s->p[i].g = rank[s->p[i].g];
}

int sch_map_spread(db *d, const sch_map_opts *o, sch_map_info *info, int *handled, char *err,
                   size_t errlen)
{
  *handled = 0;
  if (o->cells == SCH_MAP_GRID && !o->sd) return 0;
  spread s = {0};
  char name[256];
  int rc = load(d, o->campaign, &s, name, sizeof name, err, errlen);
  if (!rc) sort_rows(&s);
  if (!rc && (o->cells == SCH_MAP_VORONOI || o->sd || wants_tiles(&s))) {
    *handled = 1;
    info->points = (int)s.n;
    info->missing = info->mixed = 0;
    for (size_t i = 0; i < s.n; i++) {
      info->missing += s.p[i].n == 0;
      info->mixed += s.p[i].n_classes > 1;
    }
    /* a row without a d_limit (no done run, unknown material) is drawn without its line */
    char e2[256];
    if (sch_map_row_limits(d, o, s.groups, s.ng, s.dl, s.note, e2, sizeof e2))
      for (size_t g = 0; g < s.ng; g++) s.dl[g] = NAN, s.note[g][0] = '\0';
    rc = draw(&s, o, name, info, err, errlen);
  }
  /* auto on a full grid without replicas: map.c's cells; its own errors are its own */
  if (rc && !*handled && o->cells == SCH_MAP_AUTO) rc = 0;
  for (size_t i = 0; i < s.ng; i++) free(s.groups[i]);
  free(s.p);
  return rc;
}
