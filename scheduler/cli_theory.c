/* rubble theory: Holsapple's static limits from the engine (engine/eng_theory.h):
 * the tidal failure distance d_limit and the spin limits of prolate ellipsoids. */
#define _GNU_SOURCE
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "engine.h"
#include "sch.h"

static void help(FILE *f)
{
  fprintf(f,
          "usage: rubble theory d-limit --phi DEG --period HOURS --density G_CM3\n"
          "                             [--planet earth|jupiter] [--axes B/A,C/A] [--json]\n"
          "       rubble theory spin-limits --phi DEG [--from A] [--to A] [--step S] [--json]\n\n"
          "d-limit: the distance (planet radii) inside which a cohesionless body with friction\n"
          "  angle phi, bulk density and spin period (0 = not spinning) fails (Holsapple's\n"
          "  Drucker-Prager limit); a sphere unless --axes gives b/a and c/a (a axis towards\n"
          "  the planet). The paper's body (2.47 g/cm^3, 4.3 h, Earth) gives 2.51, 2.07 and\n"
          "  1.92 R_E for phi = 18, 27 and 32 deg.\n"
          "spin-limits: the permitted scaled spin Omega_hat = w / sqrt(4 pi rho G / 3) of an\n"
          "  isolated prolate ellipsoid (b/a = c/a) spinning about its short axis, against\n"
          "  the axis ratio (default 0.30 to 1.00 in steps of 0.05).\n");
}

typedef struct planet {
  const char *name;
  double mass;   /* kg */
  double radius; /* m */
} planet;

/* docs/design.md section 8 (Earth); Jupiter: IAU nominal equatorial radius, GM / G */
static const planet planets[] = {{"earth", 5.97e24, 6.378e6}, {"jupiter", 1.898e27, 7.1492e7}};

static int num_arg(const char *opt, const char *v, double *x)
{
  char *end;
  *x = strtod(v, &end);
  if (*end || !isfinite(*x)) {
    fprintf(stderr, "rubble theory: %s %s: expected a number\n", opt, v);
    return -1;
  }
  return 0;
}

static int d_limit(int argc, char **argv)
{
  static const struct option opts[] = {
      {"phi", required_argument, NULL, 'p'},     {"period", required_argument, NULL, 'P'},
      {"density", required_argument, NULL, 'd'}, {"planet", required_argument, NULL, 'l'},
      {"axes", required_argument, NULL, 'a'},    {"json", no_argument, NULL, 'j'},
      {"help", no_argument, NULL, 'h'},          {0, 0, 0, 0}};
  double phi = NAN, period = NAN, rho = NAN, ba = 1, ca = 1;
  const planet *pl = &planets[0];
  int c, json = 0, axes = 0;
  while ((c = getopt_long(argc, argv, "h", opts, NULL)) != -1) {
    switch (c) {
    case 'p':
      if (num_arg("--phi", optarg, &phi)) return 2;
      break;
    case 'P':
      if (num_arg("--period", optarg, &period)) return 2;
      break;
    case 'd':
      if (num_arg("--density", optarg, &rho)) return 2;
      break;
    case 'j': json = 1; break;
    case 'l':
      if (!strcmp(optarg, "earth"))
        pl = &planets[0];
      else if (!strcmp(optarg, "jupiter"))
        pl = &planets[1];
      else {
        fprintf(stderr, "rubble theory: --planet %s: expected earth or jupiter\n", optarg);
        return 2;
      }
      break;
    case 'a':
      if (sscanf(optarg, "%lf,%lf", &ba, &ca) != 2 || !(ba > 0) || !(ca > 0)) {
        fprintf(stderr, "rubble theory: --axes %s: expected B/A,C/A such as 0.8,0.6\n", optarg);
        return 2;
      }
      axes = 1;
      break;
    case 'h': help(stdout); return 0;
    default: help(stderr); return 2;
    }
  }
  const char *missing = isnan(phi)      ? "--phi"
                        : isnan(period) ? "--period"
                        : isnan(rho)    ? "--density"
                                        : NULL;
  if (missing) {
    fprintf(stderr, "rubble theory d-limit: %s is required\n", missing);
    return 2;
  }
  char err[512];
  double d = 0;
  eng_status s = axes ? eng_theory_d_limit_ellipsoid(phi, ba, ca, period * 3600.0, rho * 1000.0,
                                                     pl->mass, &d, err, sizeof err)
                      : eng_theory_d_limit(phi, period * 3600.0, rho * 1000.0, pl->mass, pl->radius,
                                           &d, err, sizeof err);
  if (s != ENG_OK) {
    fprintf(stderr, "rubble theory d-limit: %s\n", err);
    return 1;
  }
  if (json) {
    cJSON *o = cJSON_CreateObject();
    cJSON_AddNumberToObject(o, "phi_deg", phi);
    cJSON_AddNumberToObject(o, "period_h", period);
    cJSON_AddNumberToObject(o, "density_g_cm3", rho);
    cJSON_AddStringToObject(o, "planet", pl->name);
    cJSON_AddNumberToObject(o, "b_over_a", ba);
    cJSON_AddNumberToObject(o, "c_over_a", ca);
    cJSON_AddNumberToObject(o, "d_limit_planet_radii", d / pl->radius);
    cJSON_AddNumberToObject(o, "d_limit_km", d / 1000.0);
    sch_json_print(o);
    cJSON_Delete(o);
  } else {
    printf("d_limit = %.4f planet radii (%.0f km) at %s for phi = %g deg, P = %g h, "
           "rho = %g g/cm^3%s\n",
           d / pl->radius, d / 1000.0, pl->name, phi, period, rho,
           axes ? " (ellipsoid)" : " (sphere)");
  }
  return 0;
}

static int spin_limits(int argc, char **argv)
{
  static const struct option opts[] = {{"phi", required_argument, NULL, 'p'},
                                       {"from", required_argument, NULL, 'f'},
                                       {"to", required_argument, NULL, 't'},
                                       {"step", required_argument, NULL, 's'},
                                       {"json", no_argument, NULL, 'j'},
                                       {"help", no_argument, NULL, 'h'},
                                       {0, 0, 0, 0}};
  double phi = NAN, from = 0.3, to = 1.0, step = 0.05;
  int c, json = 0;
  while ((c = getopt_long(argc, argv, "h", opts, NULL)) != -1) {
    switch (c) {
    case 'p':
      if (num_arg("--phi", optarg, &phi)) return 2;
      break;
    case 'f':
      if (num_arg("--from", optarg, &from)) return 2;
      break;
    case 't':
      if (num_arg("--to", optarg, &to)) return 2;
      break;
    case 's':
      if (num_arg("--step", optarg, &step)) return 2;
      break;
    case 'j': json = 1; break;
    case 'h': help(stdout); return 0;
    default: help(stderr); return 2;
    }
  }
  if (isnan(phi)) {
    fprintf(stderr, "rubble theory spin-limits: --phi is required\n");
    return 2;
  }
  if (!(step > 0) || !(from > 0) || !(to <= 1) || from > to) {
    fprintf(stderr, "rubble theory spin-limits: need 0 < --from <= --to <= 1 and --step > 0\n");
    return 2;
  }
  cJSON *arr = cJSON_CreateArray();
  if (!json) printf("%-10s %-10s %-10s\n", "c/a=b/a", "omega_min", "omega_max");
  int rc = 0;
  for (double r = from; r <= to + 1e-9; r += step) {
    double x = sch_round12(r), lo = 0, hi = 0;
    char err[512];
    eng_status s = eng_theory_spin_limits(phi, x, x, &lo, &hi, err, sizeof err);
    if (s != ENG_OK && s != ENG_ERR_CONFIG) {
      fprintf(stderr, "rubble theory spin-limits: %s\n", err);
      rc = 1;
      break;
    }
    if (json) {
      cJSON *o = cJSON_CreateObject();
      cJSON_AddNumberToObject(o, "axis_ratio", x);
      if (s == ENG_OK) {
        cJSON_AddNumberToObject(o, "omega_hat_min", lo);
        cJSON_AddNumberToObject(o, "omega_hat_max", hi);
      } else {
        cJSON_AddNullToObject(o, "omega_hat_min");
        cJSON_AddNullToObject(o, "omega_hat_max");
      }
      cJSON_AddItemToArray(arr, o);
    } else if (s == ENG_OK) {
      printf("%-10.4g %-10.4f %-10.4f\n", x, lo, hi);
    } else {
      printf("%-10.4g %-10s %-10s\n", x, "none", "none");
    }
  }
  if (json && !rc) {
    cJSON *o = cJSON_CreateObject();
    cJSON_AddNumberToObject(o, "phi_deg", phi);
    cJSON_AddItemToObject(o, "limits", arr);
    sch_json_print(o);
    cJSON_Delete(o);
  } else {
    cJSON_Delete(arr);
  }
  return rc;
}

int sch_cli_theory(int argc, char **argv)
{
  if (argc < 2 || !strcmp(argv[1], "--help") || !strcmp(argv[1], "-h")) {
    help(argc < 2 ? stderr : stdout);
    return argc < 2 ? 2 : 0;
  }
  if (!strcmp(argv[1], "d-limit")) return d_limit(argc - 1, argv + 1);
  if (!strcmp(argv[1], "spin-limits")) return spin_limits(argc - 1, argv + 1);
  fprintf(stderr, "rubble theory: unknown topic '%s' (d-limit, spin-limits)\n", argv[1]);
  return 2;
}
