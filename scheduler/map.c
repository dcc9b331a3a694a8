/* Outcome maps with cairo: the paper's figure of M_lr/M0, eps_lr and P_lr/P0 over
 * (V_inf, q), with the outcome class beside them, one row of panels per combination of
 * the other swept parameters. The axes are continuous: each grid value owns the cell
 * between the midpoints to its neighbours, so an uneven grid keeps its geometry and the
 * d_limit line sits at its value. Only the campaign's own points are drawn; those without
 * a done result are hatched grey; replicas are averaged (the class: the most frequent). */
#define _GNU_SOURCE
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cairo.h>
#include <cairo-svg.h>
#ifdef SCH_HAVE_FONTCONFIG
#include <fontconfig/fontconfig.h>
#endif

#include "map_int.h"
#include "engine.h"
#include "sch.h"

/* layout, pixels (sch_map_size is the contract the tests check) */
enum {
  NQ = 4, /* M_lr/M0, eps_lr, P_lr/P0 and the outcome class */
  NV = 3  /* of which continuous values */
};

void sch_map_size(int rows, int cols, int *width, int *height)
{
  *width = cols * CW + 20;
  *height = TOP + rows * RH + CB;
}

static const char *const q_titles[NQ] = {"M_lr / M0", "eps_lr (elongation)", "P_lr / P0",
                                         "outcome class"};
static const char *const class_names[3] = {"deformation", "shedding", "disruption"};

typedef struct cell {
  double sum[NV];
  int n;
  int cls[3]; /* runs per outcome class */
  int exists; /* the campaign holds this point (done or not) */
} cell;

/* What a row's d_limit line needs: the material, the measured density, spin and planet. */
typedef struct rowinfo {
  char packing[16];
  double mu_s, beta, period, planet_mass, planet_radius;
  double rho_sum; /* M0 / body volume summed over done runs, g/cm^3 */
  int rho_n;
} rowinfo;

typedef struct mapdata {
  const char *const *axes; /* group axes (not q, v_inf, seed) */
  size_t ngroup_axes;
  double qs[512], vs[512];
  size_t nq, nv;
  char *groups[64];
  size_t ng;
  cell *cells; /* ng * nq * nv, allocated after the first pass */
  rowinfo row[64];
  int pass;
  int overflow;
} mapdata;

static size_t add_val(double *arr, size_t *n, double x)
{
  for (size_t i = 0; i < *n; i++)
    if (fabs(arr[i] - x) <= 1e-9 * fabs(x) + 1e-12) return i;
  if (*n >= 512) return (size_t)-1;
  arr[*n] = x;
  return (*n)++;
}

static int dbl_cmp(const void *a, const void *b)
{
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

static int str_cmp(const void *a, const void *b)
{
  return strcmp(*(char *const *)a, *(char *const *)b);
}

static void group_key(const mapdata *m, const char *const *vals, const int *types, char *key,
                      size_t keylen)
{
  size_t o = 0;
  key[0] = '\0';
  for (size_t i = 0; i < m->ngroup_axes && o + 1 < keylen; i++) {
    char buf[64];
    o += (size_t)snprintf(key + o, keylen - o, "%s%s=%s", i ? "  " : "", m->axes[i],
                          sch_cell(vals[i], types[i], buf, sizeof buf));
  }
}

static void row_note(rowinfo *ri, const char *const *vals, const int *types, size_t t)
{
  if (!ri->packing[0] && types[t] == DB_TEXT)
    snprintf(ri->packing, sizeof ri->packing, "%s", vals[t]);
  double *f[] = {&ri->mu_s, &ri->beta, &ri->period, &ri->planet_mass, &ri->planet_radius};
  for (int k = 0; k < 5; k++)
    if (types[t + 1 + k] != DB_NULL) *f[k] = strtod(vals[t + 1 + k], NULL);
  /* the body's bulk density M0 / ((4 pi/3) R^3): the extent ellipsoid of a coarse pile
   * (progenitor_bulk_density) is larger than the body, its density ~20 % low at N ~ 200 */
  if (types[t + 6] != DB_NULL && types[t + 7] != DB_NULL) {
    double r = strtod(vals[t + 7], NULL);
    ri->rho_sum += strtod(vals[t + 6], NULL) / (4.0 / 3.0 * M_PI * r * r * r) / 1e3;
    ri->rho_n++;
  }
}

static int class_index(const char *s)
{
  for (int k = 0; k < 3; k++)
    if (s && !strcmp(s, class_names[k])) return k;
  return -1;
}

/* Rows come as: group axes..., q, v_inf, state, m_lr_over_m0, eps_lr, p_lr_over_p0,
 * outcome_class, then the row facts (MAP_TAIL). */
static int row_cb(void *ud, int ncol, const char *const *names, const char *const *vals,
                  const int *types)
{
  mapdata *m = ud;
  (void)names;
  size_t g0 = m->ngroup_axes;
  if ((size_t)ncol < g0 + 15 || types[g0] == DB_NULL || types[g0 + 1] == DB_NULL) return 0;
  double q = strtod(vals[g0], NULL), v = strtod(vals[g0 + 1], NULL);
  char key[512];
  group_key(m, vals, types, key, sizeof key);
  if (m->pass == 0) {
    if (add_val(m->qs, &m->nq, q) == (size_t)-1 || add_val(m->vs, &m->nv, v) == (size_t)-1)
      m->overflow = 1;
    size_t i;
    for (i = 0; i < m->ng && strcmp(m->groups[i], key); i++) {}
    if (i == m->ng) {
      if (m->ng < 64)
        m->groups[m->ng++] = strdup(key);
      else
        m->overflow = 1;
    }
    return 0;
  }
  size_t gi, qi, vi;
  for (gi = 0; gi < m->ng && strcmp(m->groups[gi], key); gi++) {}
  for (qi = 0; qi < m->nq && fabs(m->qs[qi] - q) > 1e-9 * fabs(q) + 1e-12; qi++) {}
  for (vi = 0; vi < m->nv && fabs(m->vs[vi] - v) > 1e-9 * fabs(v) + 1e-12; vi++) {}
  if (gi == m->ng || qi == m->nq || vi == m->nv) return 0;
  cell *c = &m->cells[(gi * m->nq + qi) * m->nv + vi];
  c->exists = 1;
  row_note(&m->row[gi], vals, types, g0 + 7);
  if (strcmp(vals[g0 + 2] ? vals[g0 + 2] : "", "done")) return 0;
  for (int k = 0; k < NV; k++)
    c->sum[k] += types[g0 + 3 + k] == DB_NULL ? NAN : strtod(vals[g0 + 3 + k], NULL);
  int ci = class_index(vals[g0 + 6]);
  if (ci >= 0) c->cls[ci]++;
  c->n++;
  return 0;
}

/* viridis, sampled at 9 points and interpolated */
static void colour(double t, double *r, double *g, double *b)
{
  static const double cm[9][3] = {
      {0.267, 0.005, 0.329}, {0.283, 0.141, 0.458}, {0.254, 0.265, 0.530},
      {0.207, 0.372, 0.553}, {0.164, 0.471, 0.558}, {0.128, 0.567, 0.551},
      {0.135, 0.659, 0.518}, {0.478, 0.821, 0.318}, {0.993, 0.906, 0.144}};
  if (!isfinite(t)) t = 0;
  t = fmin(1, fmax(0, t)) * 8;
  int i = (int)floor(t);
  if (i >= 8) i = 7;
  double f = t - i;
  *r = cm[i][0] + f * (cm[i + 1][0] - cm[i][0]);
  *g = cm[i][1] + f * (cm[i + 1][1] - cm[i][1]);
  *b = cm[i][2] + f * (cm[i + 1][2] - cm[i][2]);
}

void sch_map_text(cairo_t *cr, double x, double y, double size, double align, const char *s)
{
  cairo_text_extents_t e;
  cairo_set_font_size(cr, size);
  cairo_text_extents(cr, s, &e);
  cairo_move_to(cr, x - align * e.x_advance, y);
  cairo_show_text(cr, s);
}

static void text_vertical(cairo_t *cr, double x, double y, double size, const char *s)
{
  cairo_save(cr);
  cairo_translate(cr, x, y);
  cairo_rotate(cr, -M_PI / 2);
  sch_map_text(cr, 0, 0, size, 0.5, s);
  cairo_restore(cr);
}

static void hatch(cairo_t *cr, double x, double y, double w, double h)
{
  cairo_save(cr);
  cairo_rectangle(cr, x, y, w, h);
  cairo_set_source_rgb(cr, 0.85, 0.85, 0.85);
  cairo_fill_preserve(cr);
  cairo_clip(cr);
  cairo_set_source_rgb(cr, 0.55, 0.55, 0.55);
  cairo_set_line_width(cr, 1);
  for (double d = -h; d < w; d += 7) {
    cairo_move_to(cr, x + d, y + h);
    cairo_line_to(cr, x + d + h, y);
  }
  cairo_stroke(cr);
  cairo_restore(cr);
}

/* Cell edges of sorted grid values: the midpoints to the neighbours; the outer cells
 * extend as far as their inner half (a single value gets +-10 % of itself, or +-0.5). */
static void edges(const double *v, size_t n, size_t i, double *lo, double *hi)
{
  double w1 = n > 1 ? 0 : (v[0] != 0 ? 0.1 * fabs(v[0]) : 0.5);
  *lo = i > 0 ? 0.5 * (v[i - 1] + v[i]) : n > 1 ? v[0] - 0.5 * (v[1] - v[0]) : v[0] - w1;
  *hi = i + 1 < n ? 0.5 * (v[i] + v[i + 1])
        : n > 1   ? v[n - 1] + 0.5 * (v[n - 1] - v[n - 2])
                  : v[0] + w1;
}

static void extent(const double *v, size_t n, double *a, double *b)
{
  double t;
  edges(v, n, 0, a, &t);
  edges(v, n, n - 1, &t, b);
}

static void class_colour(int k, double *r, double *g, double *b)
{
  static const double c[3][3] = {{0.55, 0.75, 0.95}, {0.99, 0.70, 0.30}, {0.65, 0.10, 0.12}};
  *r = c[k][0], *g = c[k][1], *b = c[k][2];
}

/* The cell's colour for quantity k; 0 when it has no value (hatched). */
static int cell_colour(const cell *c, int k, double lo, double hi, double *r, double *g, double *b)
{
  if (k == NV) {
    int best = -1;
    for (int i = 0; i < 3; i++)
      if (c->cls[i] > 0 && (best < 0 || c->cls[i] > c->cls[best])) best = i;
    if (best < 0) return 0;
    class_colour(best, r, g, b);
    return 1;
  }
  double val = c->n ? c->sum[k] / c->n : NAN;
  if (!isfinite(val)) return 0;
  colour(hi > lo ? (val - lo) / (hi - lo) : 0.5, r, g, b);
  return 1;
}

static void axis_ticks(cairo_t *cr, double a, double b, int vertical, double x0, double y0)
{
  double t[64];
  char buf[32];
  int n = sch_ticks(a, b, vertical ? 5 : 6, t, 64);
  cairo_set_source_rgb(cr, 0, 0, 0);
  for (int i = 0; i < n; i++) {
    snprintf(buf, sizeof buf, "%g", t[i]);
    double f = (t[i] - a) / (b - a);
    if (vertical) {
      double y = y0 + PH - f * PH;
      cairo_move_to(cr, x0 - 4, y);
      cairo_line_to(cr, x0, y);
      cairo_stroke(cr);
      sch_map_text(cr, x0 - 6, y + 4, 10, 1.0, buf);
    } else {
      double x = x0 + f * PW;
      cairo_move_to(cr, x, y0 + PH);
      cairo_line_to(cr, x, y0 + PH + 4);
      cairo_stroke(cr);
      sch_map_text(cr, x, y0 + PH + 14, 10, 0.5, buf);
    }
  }
}

/* q = d_limit across the panel: black under white dashes, visible on any colour. */
void sch_map_d_limit_line(cairo_t *cr, double x0, double x1, double y)
{
  double dash[] = {6, 4};
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 4);
  cairo_move_to(cr, x0, y);
  cairo_line_to(cr, x1, y);
  cairo_stroke(cr);
  cairo_set_dash(cr, dash, 2, 0);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_set_line_width(cr, 2);
  cairo_move_to(cr, x0, y);
  cairo_line_to(cr, x1, y);
  cairo_stroke(cr);
  cairo_set_dash(cr, NULL, 0, 0);
}

static void panel(cairo_t *cr, const mapdata *m, size_t g, int k, double lo, double hi, double x0,
                  double y0, double d_limit)
{
  double va, vb, qa, qb;
  extent(m->vs, m->nv, &va, &vb);
  extent(m->qs, m->nq, &qa, &qb);
  for (size_t qi = 0; qi < m->nq; qi++)
    for (size_t vi = 0; vi < m->nv; vi++) {
      const cell *c = &m->cells[(g * m->nq + qi) * m->nv + vi];
      if (!c->exists) continue; /* not a point of the campaign: left blank */
      double v0, v1, q0, q1;
      edges(m->vs, m->nv, vi, &v0, &v1);
      edges(m->qs, m->nq, qi, &q0, &q1);
      double x = x0 + (v0 - va) / (vb - va) * PW, w = (v1 - v0) / (vb - va) * PW;
      double y = y0 + PH - (q1 - qa) / (qb - qa) * PH, h = (q1 - q0) / (qb - qa) * PH;
      double r, gg, b;
      if (!cell_colour(c, k, lo, hi, &r, &gg, &b)) {
        hatch(cr, x, y, w, h);
        continue;
      }
      cairo_set_source_rgb(cr, r, gg, b);
      cairo_rectangle(cr, x, y, w + 0.5, h + 0.5);
      cairo_fill(cr);
    }
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 1);
  cairo_rectangle(cr, x0, y0, PW, PH);
  cairo_stroke(cr);
  axis_ticks(cr, va, vb, 0, x0, y0);
  axis_ticks(cr, qa, qb, 1, x0, y0);
  sch_map_text(cr, x0 + PW / 2.0, y0 + PH + 30, 11, 0.5, "V_inf (km/s)");
  text_vertical(cr, x0 - 42, y0 + PH / 2.0, 11, "q (planet radii)");
  if (d_limit >= qa && d_limit <= qb)
    sch_map_d_limit_line(cr, x0, x0 + PW, y0 + PH - (d_limit - qa) / (qb - qa) * PH);
}

/* Round ticks under a colour bar of width w whose top is at y0 (its height is 14). */
void sch_map_bar_ticks(cairo_t *cr, double x0, double w, double y0, double lo, double hi)
{
  char buf[32];
  double t[32];
  int n = sch_ticks(lo, hi, 5, t, 32);
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 1);
  for (int i = 0; i < n; i++) {
    snprintf(buf, sizeof buf, "%g", t[i]);
    double x = x0 + w * (t[i] - lo) / (hi - lo);
    cairo_move_to(cr, x, y0 + 14);
    cairo_line_to(cr, x, y0 + 18);
    cairo_stroke(cr);
    sch_map_text(cr, x, y0 + 28, 10, 0.5, buf);
  }
}

void sch_map_colour_bar(cairo_t *cr, double x0, double y0, double lo, double hi, const char *title)
{
  for (int i = 0; i < PW; i++) {
    double r, g, b;
    colour((double)i / (PW - 1), &r, &g, &b);
    cairo_set_source_rgb(cr, r, g, b);
    cairo_rectangle(cr, x0 + i, y0, 1.5, 14);
    cairo_fill(cr);
  }
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 1);
  cairo_rectangle(cr, x0, y0, PW, 14);
  cairo_stroke(cr);
  sch_map_bar_ticks(cr, x0, PW, y0, lo, hi);
  sch_map_text(cr, x0 + PW / 2.0, y0 + 42, 11, 0.5, title);
}

/* The class panel's key, with the thresholds of engine/outcome.c. */
static void class_key(cairo_t *cr, double x0, double y0)
{
  static const char *const what[3] = {"deformation: no particle left the LR",
                                      "shedding: mass lost, M_lr/M0 >= 0.9",
                                      "disruption: M_lr/M0 < 0.9"};
  for (int k = 0; k < 3; k++) {
    double r, g, b;
    class_colour(k, &r, &g, &b);
    cairo_set_source_rgb(cr, r, g, b);
    cairo_rectangle(cr, x0, y0 + 14 * k, 12, 11);
    cairo_fill(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    sch_map_text(cr, x0 + 18, y0 + 14 * k + 10, 10, 0, what[k]);
  }
}

/* The row's Holsapple d_limit in planet radii (NAN with why said in note when there is
 * none): the friction angle of its material (sch_material_phi), the mean bulk density
 * M0 / body volume of its done runs, its P0 and planet. */
static double row_d_limit(const rowinfo *ri, char *note, size_t len)
{
  double phi = sch_material_phi(ri->packing, ri->mu_s, ri->beta);
  if (!(phi > 0)) {
    snprintf(note, len, "no d_limit: no friction angle known for %s (mu_S, beta) = (%g, %g)",
             ri->packing[0] ? ri->packing : "?", ri->mu_s, ri->beta);
    return NAN;
  }
  if (ri->rho_n == 0 || !(ri->planet_radius > 0)) {
    snprintf(note, len, "no d_limit: no done run to measure the progenitor's density");
    return NAN;
  }
  double rho = ri->rho_sum / ri->rho_n, d = NAN;
  char err[256];
  if (eng_theory_d_limit(phi, ri->period * 3600.0, rho * 1000.0, ri->planet_mass,
                         ri->planet_radius * 1000.0, &d, err, sizeof err) != ENG_OK) {
    snprintf(note, len, "no d_limit: %.200s", err);
    return NAN;
  }
  d /= ri->planet_radius * 1000.0;
  snprintf(note, len, "d_limit = %.2f R_p (Holsapple: phi = %g deg, rho = %.2f g/cm^3, P0 = %g h)",
           d, phi, rho, ri->period);
  return d;
}

int sch_map_finish(cairo_t *cr, cairo_surface_t *s, int svg, const char *out, char *err,
                   size_t errlen)
{
  cairo_destroy(cr);
  cairo_status_t st = CAIRO_STATUS_SUCCESS;
  if (!svg) st = cairo_surface_write_to_png(s, out);
  cairo_surface_finish(s);
  if (st == CAIRO_STATUS_SUCCESS) st = cairo_surface_status(s);
  cairo_surface_destroy(s);
  /* drop cairo's font caches (fontconfig patterns) so leak checkers see a clean exit */
  cairo_debug_reset_static_data();
#ifdef SCH_HAVE_FONTCONFIG
  FcFini();
#endif
  if (st == CAIRO_STATUS_SUCCESS) return 0;
  snprintf(err, errlen, "%s: %s", out, cairo_status_to_string(st));
  return -1;
}

typedef struct camp_ud {
  char name[256];
  char axes[4096];
  int n;
} camp_ud;

static int camp_cb(void *ud, const db_campaign_info *c)
{
  camp_ud *u = ud;
  u->n++;
  snprintf(u->name, sizeof u->name, "%s", c->name);
  snprintf(u->axes, sizeof u->axes, "%s", c->axes);
  return 0;
}

int sch_map_campaign(db *d, const char *campaign, char *name, size_t namelen, cJSON **axes,
                     const char **cols, size_t maxc, size_t *nc, char *err, size_t errlen)
{
  camp_ud cu = {0};
  *axes = NULL;
  *nc = 0;
  if (db_campaign_list(d, campaign, camp_cb, &cu, err, errlen)) return -1;
  if (cu.n != 1) {
    snprintf(err, errlen,
             cu.n ? "the database holds %d campaigns: give --campaign NAME"
                  : "the database holds no campaign",
             cu.n);
    return -1;
  }
  snprintf(name, namelen, "%s", cu.name);
  *axes = cJSON_Parse(cu.axes);
  for (const cJSON *a = *axes ? (*axes)->child : NULL; a && *nc < maxc; a = a->next)
    if (cJSON_IsString(a) && strcmp(a->valuestring, "q") && strcmp(a->valuestring, "v_inf") &&
        strcmp(a->valuestring, "seed") && strcmp(a->valuestring, "perturb_m"))
      cols[(*nc)++] = a->valuestring;
  return 0;
}

static int draw(const mapdata *m, const sch_map_opts *o, const char *campaign, sch_map_info *info,
                char *err, size_t errlen)
{
  int W, H, rows = (int)m->ng;
  sch_map_size(rows, NQ, &W, &H);
  size_t len = strlen(o->out);
  int svg = len > 4 && !strcmp(o->out + len - 4, ".svg");
  cairo_surface_t *s = svg ? cairo_svg_surface_create(o->out, W, H)
                           : cairo_image_surface_create(CAIRO_FORMAT_RGB24, W, H);
  cairo_t *cr = cairo_create(s);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_set_source_rgb(cr, 0, 0, 0);
  char title[512];
  snprintf(title, sizeof title,
           "rubble outcome map: campaign %s (%d of %d points done; hatched: no result yet)",
           campaign, info->points - info->missing, info->points);
  sch_map_text(cr, 20, 24, 14, 0, title);
  /* colour ranges per quantity: M_lr/M0 on [0, 1] as in the paper, the others on the data */
  double lo[NQ] = {0, 0, INFINITY, 0}, hi[NQ] = {1, -INFINITY, -INFINITY, 1};
  size_t nc = m->ng * m->nq * m->nv;
  for (size_t i = 0; i < nc; i++)
    for (int k = 1; k < NV; k++)
      if (m->cells[i].n && isfinite(m->cells[i].sum[k])) {
        double v = m->cells[i].sum[k] / m->cells[i].n;
        lo[k] = fmin(lo[k], v);
        hi[k] = fmax(hi[k], v);
      }
  if (!(hi[1] > lo[1])) hi[1] = lo[1] + 1;
  hi[1] = fmax(hi[1], 0.05); /* a round top for a map of near-spheres */
  if (!isfinite(lo[2])) lo[2] = 0.5, hi[2] = 1.5;
  int p_clipped = hi[2] > SCH_MAP_P_CAP && lo[2] < SCH_MAP_P_CAP;
  if (p_clipped) hi[2] = SCH_MAP_P_CAP;
  if (!(hi[2] > lo[2])) lo[2] -= 0.5, hi[2] += 0.5;
  for (int k = 0; k < NQ; k++)
    sch_map_text(cr, 20 + k * CW + ML + PW / 2.0, TOP - 12, 13, 0.5, q_titles[k]);
  double qa, qb, tmp;
  edges(m->qs, m->nq, 0, &qa, &tmp);
  edges(m->qs, m->nq, m->nq - 1, &tmp, &qb);
  for (int g = 0; g < rows; g++) {
    double y0 = TOP + g * RH;
    char note[256], label[1024];
    double dl = o->d_limit > 0   ? o->d_limit
                : o->d_limit < 0 ? NAN
                                 : row_d_limit(&m->row[g], note, sizeof note);
    if (o->d_limit > 0) snprintf(note, sizeof note, "d_limit = %g R_p (given)", o->d_limit);
    if (o->d_limit < 0) note[0] = '\0';
    if (isfinite(dl) && (dl < qa || dl > qb))
      snprintf(note + strlen(note), sizeof note - strlen(note), ": %s the q range, no line",
               dl > qb ? "above" : "below");
    snprintf(label, sizeof label, "%s%s%s", m->groups[g], *m->groups[g] && note[0] ? "   " : "",
             note);
    info->d_limit[g < 64 ? g : 63] = dl;
    cairo_set_source_rgb(cr, 0, 0, 0);
    sch_map_text(cr, 20, y0 + 16, 12, 0, label);
    for (int k = 0; k < NQ; k++)
      panel(cr, m, (size_t)g, k, lo[k], hi[k], 20 + k * CW + ML, y0 + RL, dl);
  }
  char ptitle[96];
  snprintf(ptitle, sizeof ptitle, SCH_MAP_P_CAP_TITLE, SCH_MAP_P_CAP);
  for (int k = 0; k < NV; k++)
    sch_map_colour_bar(cr, 20 + k * CW + ML, TOP + rows * RH + 8, lo[k], hi[k],
                       k == 2 && p_clipped ? ptitle : q_titles[k]);
  info->p_lo = lo[2], info->p_hi = hi[2];
  class_key(cr, 20 + NV * CW + ML, TOP + rows * RH + 8);
  if (sch_map_finish(cr, s, svg, o->out, err, errlen)) return -1;
  info->width = W;
  info->height = H;
  info->rows = rows;
  info->cols = NQ;
  info->panels = rows * NQ;
  return 0;
}

/* The campaign's rows, points and cells (two passes over the outcomes view: the values,
 * then the cells). On success the caller frees with release(). */
static int collect(db *d, const char *campaign, mapdata *m, char *name, size_t namelen, char *err,
                   size_t errlen)
{
  cJSON *axes;
  const char *cols[80];
  size_t nc;
  if (sch_map_campaign(d, campaign, name, namelen, &axes, cols, 60, &nc, err, errlen)) return -1;
  memset(m, 0, sizeof *m);
  m->axes = cols;
  m->ngroup_axes = nc;
  static const char *const tail[] = {"q",
                                     "v_inf",
                                     "state",
                                     "m_lr_over_m0",
                                     "eps_lr",
                                     "p_lr_over_p0",
                                     "outcome_class",
                                     "packing",
                                     "mu_s",
                                     "beta",
                                     "period",
                                     "planet_mass",
                                     "planet_radius",
                                     "m0_kg",
                                     "body_radius"};
  enum { NT = sizeof tail / sizeof tail[0] };
  for (size_t i = 0; i < NT; i++) cols[nc + i] = tail[i];
  int rc = 0;
  if (db_outcomes(d, name, cols, nc + NT, NULL, 0, NULL, 0, row_cb, m, err, errlen)) rc = -1;
  if (!rc && m->overflow) {
    snprintf(err, errlen, "the map holds at most 512 q or V_inf values and 64 panel rows");
    rc = -1;
  }
  if (!rc && (m->nq == 0 || m->nv == 0)) {
    snprintf(err, errlen, "campaign %s has no jobs with q and v_inf", name);
    rc = -1;
  }
  if (!rc) {
    qsort(m->qs, m->nq, sizeof *m->qs, dbl_cmp);
    qsort(m->vs, m->nv, sizeof *m->vs, dbl_cmp);
    qsort(m->groups, m->ng, sizeof *m->groups, str_cmp);
    m->cells = calloc(m->ng * m->nq * m->nv, sizeof *m->cells);
    m->pass = 1;
    if (db_outcomes(d, name, cols, nc + NT, NULL, 0, NULL, 0, row_cb, m, err, errlen)) rc = -1;
  }
  m->axes = NULL; /* cols dies here; the group keys are already formatted */
  cJSON_Delete(axes);
  return rc;
}

static void release(mapdata *m)
{
  for (size_t i = 0; i < m->ng; i++) free(m->groups[i]);
  free(m->cells);
}

int sch_map_draw(db *d, const sch_map_opts *o, sch_map_info *info, char *err, size_t errlen)
{
  int tiles = 0;
  if (sch_map_spread(d, o, info, &tiles, err, errlen)) return -1;
  if (tiles) return 0;
  mapdata m;
  char name[256];
  int rc = collect(d, o->campaign, &m, name, sizeof name, err, errlen);
  if (!rc) {
    size_t n = m.ng * m.nq * m.nv;
    info->points = info->missing = 0;
    for (size_t i = 0; i < n; i++) {
      info->points += m.cells[i].exists;
      info->missing += m.cells[i].exists && m.cells[i].n == 0;
    }
    rc = draw(&m, o, name, info, err, errlen);
  }
  release(&m);
  return rc;
}

/* The tile map's rows (map_spread.c) get the same d_limit as this map's rows: found by the
 * same group key; NAN with the reason in note when there is none. */
int sch_map_row_limits(db *d, const sch_map_opts *o, char *const *keys, size_t nk, double *dl,
                       char (*note)[256], char *err, size_t errlen)
{
  for (size_t k = 0; k < nk; k++) {
    dl[k] = o->d_limit > 0 ? o->d_limit : NAN;
    if (o->d_limit > 0)
      snprintf(note[k], 256, "d_limit = %g R_p (given)", o->d_limit);
    else
      note[k][0] = '\0';
  }
  if (o->d_limit != 0) return 0;
  mapdata m;
  char name[256];
  int rc = collect(d, o->campaign, &m, name, sizeof name, err, errlen);
  for (size_t k = 0; !rc && k < nk; k++)
    for (size_t g = 0; g < m.ng; g++)
      if (!strcmp(m.groups[g], keys[k])) dl[k] = row_d_limit(&m.row[g], note[k], 256);
  release(&m);
  return rc;
}

void sch_map_colour(double t, double *r, double *g, double *b) { colour(t, r, g, b); }
