/* Private to the map drawers (map.c, map_spread.c): what they share. */
#ifndef RUBBLE_MAP_INT_H
#define RUBBLE_MAP_INT_H

#include <cairo.h>
#include <cjson/cJSON.h>

#include "sch.h"

/* The layout both drawers share, pixels: a panel PW x PH with margins ML (left) and MR,
 * CW a column; rows RH = RL (label) + PH + RB (axis) under TOP, and CB for the bars. */
enum {
  ML = 70,
  PW = 260,
  MR = 30,
  CW = ML + PW + MR,
  TOP = 60,
  RL = 24,
  PH = 200,
  RB = 42,
  RH = RL + PH + RB,
  CB = 74,
};

/* Text at (x, y) in points of size; align 0 left, 0.5 centred, 1 right (map.c). */
void sch_map_text(cairo_t *cr, double x, double y, double size, double align, const char *s);
/* A colour bar of width PW at (x0, y0) with round ticks and its title (map.c). */
void sch_map_colour_bar(cairo_t *cr, double x0, double y0, double lo, double hi, const char *title);
/* The top of the P_lr/P0 colour scale when the data reach beyond it (both maps): a nearly
 * non-spinning LR (P_lr/P0 ~ 60) would leave every other cell one colour, so higher values
 * take the top colour and the bar says so (SCH_MAP_P_CAP_TITLE). */
#define SCH_MAP_P_CAP       4.0
#define SCH_MAP_P_CAP_TITLE "P_lr / P0 (%g and above: the top colour)"
/* Ends a drawing: the PNG written (SVG: the surface's own file), cairo and fontconfig
 * caches dropped; -1 with the reason in err (map.c). */
int sch_map_finish(cairo_t *cr, cairo_surface_t *s, int svg, const char *out, char *err,
                   size_t errlen);
/* The one campaign a map draws (campaign, or the database's only one): its name and its
 * group axes (the swept fields but q, V_inf, seed and perturb_m) in cols[0..*nc), pointing
 * into *axes, which the caller frees with cJSON_Delete (map.c). */
int sch_map_campaign(db *d, const char *campaign, char *name, size_t namelen, cJSON **axes,
                     const char **cols, size_t maxc, size_t *nc, char *err, size_t errlen);
/* The colour scale (viridis) at t in [0, 1] (map.c). */
void sch_map_colour(double t, double *r, double *g, double *b);
/* q = d_limit from x0 to x1: black under white dashes, visible on any colour (map.c). */
void sch_map_d_limit_line(cairo_t *cr, double x0, double x1, double y);
/* Round ticks under a colour bar of width w, top y0, height 14 (map.c). */
void sch_map_bar_ticks(cairo_t *cr, double x0, double w, double y0, double lo, double hi);
/* Draws the campaign's points as tiles with their spread when o->cells asks for it, or
 * (SCH_MAP_AUTO) when the campaign has replicas or is not a full grid: *handled = 1 and
 * info filled. *handled = 0: map.c draws its grid of cells. */
int sch_map_spread(db *d, const sch_map_opts *o, sch_map_info *info, int *handled, char *err,
                   size_t errlen);
/* The d_limit of each row key as map.c draws it (given, Holsapple per row, or none: NAN),
 * with the row label's note (map.c). */
int sch_map_row_limits(db *d, const sch_map_opts *o, char *const *keys, size_t nk, double *dl,
                       char (*note)[256], char *err, size_t errlen);

#endif
