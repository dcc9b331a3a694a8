/* rubble map: the paper's outcome-map figure from a campaign (drawn by map.c). */
#define _GNU_SOURCE
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sch.h"

static void help(FILE *f)
{
  fprintf(f,
          "usage: rubble map [--db FILE] [--campaign NAME] [-o OUT.png|OUT.svg] [--d-limit Q] "
          "[--json]\n"
          "                  [--cells auto|grid|voronoi] [--sd]\n\n"
          "Panels of M_lr/M0, eps_lr, P_lr/P0 and the outcome class over (V_inf, q), one row\n"
          "per combination of the other swept parameters (material, packing, N, ...), on\n"
          "continuous axes (each point owns the cell to the midpoints of its neighbours), with\n"
          "colour bars and axis labels. Only the campaign's points are drawn; those not done\n"
          "yet hatched grey. Each row gets Holsapple's tidal failure distance d_limit for its\n"
          "material (friction angle of ZM20), measured density and P0 (the row label says\n"
          "when it lies outside the q range or is unknown); --d-limit Q draws Q (planet radii)\n"
          "in every row instead, --d-limit none no line. Replicas (seeds) are averaged, the\n"
          "class is the most frequent. Default output: CAMPAIGN-map.png.\n"
          "  --cells voronoi  one tile per grid point (its Voronoi cell over continuous axes),\n"
          "                   the replicas' mean, a fourth panel of the majority outcome class,\n"
          "                   points whose replicas disagree on the class ringed and hatched;\n"
          "                   auto (default): so when the campaign has replicas or is not a\n"
          "                   full grid (refined), else grid\n"
          "  --sd             the tiles give the replicas' standard deviations instead\n");
}

int sch_cli_map(int argc, char **argv)
{
  static const struct option opts[] = {{"db", required_argument, NULL, 'd'},
                                       {"campaign", required_argument, NULL, 'c'},
                                       {"output", required_argument, NULL, 'o'},
                                       {"d-limit", required_argument, NULL, 'L'},
                                       {"json", no_argument, NULL, 'j'},
                                       {"cells", required_argument, NULL, 'C'},
                                       {"sd", no_argument, NULL, 'S'},
                                       {"help", no_argument, NULL, 'h'},
                                       {0, 0, 0, 0}};
  const char *dbp = sch_default_db();
  sch_map_opts o = {0};
  int c;
  char *end, outbuf[1024];
  while ((c = getopt_long(argc, argv, "hd:c:o:", opts, NULL)) != -1) {
    switch (c) {
    case 'd': dbp = optarg; break;
    case 'c': o.campaign = optarg; break;
    case 'o': o.out = optarg; break;
    case 'j': o.json = 1; break;
    case 'S': o.sd = 1; break;
    case 'C':
      if (!strcmp(optarg, "auto") || !strcmp(optarg, "grid") || !strcmp(optarg, "voronoi")) {
        o.cells = optarg[0] == 'a'   ? SCH_MAP_AUTO
                  : optarg[0] == 'g' ? SCH_MAP_GRID
                                     : SCH_MAP_VORONOI;
        break;
      }
      fprintf(stderr, "rubble map: --cells %s: expected auto, grid or voronoi\n", optarg);
      return 2;
    case 'L':
      if (!strcmp(optarg, "none")) {
        o.d_limit = -1;
        break;
      }
      o.d_limit = strtod(optarg, &end);
      if (*end || !(o.d_limit > 0)) {
        fprintf(stderr, "rubble map: --d-limit %s: expected planet radii > 0 or none\n", optarg);
        return 2;
      }
      break;
    case 'h': help(stdout); return 0;
    default: help(stderr); return 2;
    }
  }
  db *d;
  if (sch_open_db(dbp, DB_READ, &d)) return 1;
  char err[1024];
  if (!o.out) {
    snprintf(outbuf, sizeof outbuf, "%s-map.png", o.campaign ? o.campaign : "rubble");
    o.out = outbuf;
  }
  sch_map_info info = {0};
  int rc = sch_map_draw(d, &o, &info, err, sizeof err);
  db_close(d);
  if (rc) {
    fprintf(stderr, "rubble map: %s\n", err);
    return 1;
  }
  if (o.json) {
    cJSON *j = cJSON_CreateObject();
    cJSON_AddStringToObject(j, "output", o.out);
    cJSON_AddNumberToObject(j, "panels", info.panels);
    cJSON_AddNumberToObject(j, "rows", info.rows);
    cJSON_AddNumberToObject(j, "cols", info.cols);
    cJSON_AddNumberToObject(j, "width", info.width);
    cJSON_AddNumberToObject(j, "height", info.height);
    cJSON_AddNumberToObject(j, "points", info.points);
    cJSON_AddNumberToObject(j, "missing", info.missing);
    cJSON_AddNumberToObject(j, "mixed", info.mixed);
    cJSON *ps = cJSON_AddArrayToObject(j, "p_scale"); /* the P_lr/P0 colour scale drawn */
    cJSON_AddItemToArray(ps, cJSON_CreateNumber(info.p_lo));
    cJSON_AddItemToArray(ps, cJSON_CreateNumber(info.p_hi));
    cJSON *dl = cJSON_AddArrayToObject(j, "d_limit"); /* per row, planet radii; null: none */
    for (int g = 0; g < info.rows && g < 64; g++)
      cJSON_AddItemToArray(dl, isfinite(info.d_limit[g]) ? cJSON_CreateNumber(info.d_limit[g])
                                                         : cJSON_CreateNull());
    char *t = cJSON_PrintUnformatted(j);
    puts(t);
    free(t);
    cJSON_Delete(j);
  } else
    printf("%s: %d panels (%d rows x %d), %d points, %d missing\n", o.out, info.panels, info.rows,
           info.cols, info.points, info.missing);
  return 0;
}
