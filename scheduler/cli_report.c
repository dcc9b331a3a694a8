/* rubble report: the seed paper's figure set from campaigns of a database, and report.md
 * listing every figure with its campaign, runs, resolution, numerics and what is missing.
 * Which figures a campaign gets follows from its name (the preset of examples/paper/ it
 * starts with) or, for other campaigns, from its grid (a q x V_inf grid gets a map). */
#define _GNU_SOURCE
#include <errno.h>
#include <getopt.h>
#include <libgen.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "sch.h"

/* ---- the runs of a campaign ---- */

static const char *const run_cols[] = {
    "job",    "state",  "packing", "outcome_class", "q",    "v_inf",
    "mu_s",   "beta",   "n_particles", "particle_radius", "bulk_density", "period",
    "m_lr_over_m0", "eps_lr", "alpha1", "omega_hat_lr", "omega_hat_lr_rho0", "p_lr_over_p0",
    "n_fragments", "progenitor_eps", "progenitor_omega_hat", "bulk_density_lr", "m0_kg",
    "body_radius"};
enum { NRC = sizeof run_cols / sizeof run_cols[0], NTXT = 4 };

static int run_cb(void *ud, int ncol, const char *const *names, const char *const *vals,
                  const int *types)
{
  sch_runs *rs = ud;
  (void)names;
  if (ncol < NRC) return 0;
  sch_run *nr = realloc(rs->r, (rs->n + 1) * sizeof *nr);
  if (!nr) return 1;
  rs->r = nr;
  sch_run *r = &rs->r[rs->n++];
  memset(r, 0, sizeof *r);
  char *t[NTXT] = {r->job, r->state, r->packing, r->cls};
  size_t tl[NTXT] = {sizeof r->job, sizeof r->state, sizeof r->packing, sizeof r->cls};
  for (int k = 0; k < NTXT; k++) snprintf(t[k], tl[k], "%s", vals[k] ? vals[k] : "");
  double *f[] = {&r->q,     &r->v_inf,   &r->mu_s,       &r->beta,  &r->n,
                 &r->radius_p, &r->bulk, &r->period,    &r->m_lr,  &r->eps,
                 &r->alpha1, &r->omega,  &r->omega_rho0, &r->p_ratio, &r->n_frag,
                 &r->prog_eps, &r->prog_omega, &r->bulk_lr, &r->m0, &r->body_r};
  for (int k = NTXT; k < NRC; k++)
    *f[k - NTXT] = types[k] == DB_NULL ? NAN : strtod(vals[k], NULL);
  /* Omega_hat scales as rho^-1/2: the LR's own density swapped for the body's */
  double rho_nom = r->m0 / (4.0 / 3.0 * M_PI * pow(r->body_r, 3)) / 1e3;
  r->omega_nom = r->omega * sqrt(r->bulk_lr / rho_nom);
  if (!strcmp(r->state, "done")) rs->done++;
  return 0;
}

int sch_runs_load(db *d, const char *campaign, sch_runs *out, char *err, size_t errlen)
{
  memset(out, 0, sizeof *out);
  snprintf(out->campaign, sizeof out->campaign, "%s", campaign);
  return db_outcomes(d, campaign, run_cols, NRC, NULL, 0, NULL, 0, run_cb, out, err, errlen) ? -1
                                                                                             : 0;
}

void sch_runs_free(sch_runs *rs)
{
  free(rs->r);
  rs->r = NULL;
  rs->n = rs->done = 0;
}

long sch_runs_find(const sch_runs *rs, const char *job)
{
  for (size_t i = 0; i < rs->n; i++)
    if (!strcmp(rs->r[i].job, job)) return (long)i;
  return -1;
}

/* Does field k (an offset into sch_run) vary across the runs? */
static int varies(const sch_runs *rs, size_t off)
{
  for (size_t i = 1; i < rs->n; i++) {
    double a = *(const double *)((const char *)&rs->r[0] + off);
    double b = *(const double *)((const char *)&rs->r[i] + off);
    if (!(a == b) && !(isnan(a) && isnan(b))) return 1;
  }
  return 0;
}

void sch_run_label(const sch_runs *rs, size_t i, char *buf, size_t len)
{
  static const struct {
    const char *name;
    size_t off;
  } f[] = {{"q=", offsetof(sch_run, q)},         {"V=", offsetof(sch_run, v_inf)},
           {"mu_S=", offsetof(sch_run, mu_s)},   {"beta=", offsetof(sch_run, beta)},
           {"rho=", offsetof(sch_run, bulk)},    {"N=", offsetof(sch_run, n)}};
  size_t o = 0;
  buf[0] = '\0';
  int packs = 0;
  for (size_t k = 1; k < rs->n; k++) packs |= strcmp(rs->r[k].packing, rs->r[0].packing) != 0;
  if (packs) o += (size_t)snprintf(buf + o, len - o, "%s ", rs->r[i].packing);
  for (size_t k = 0; k < sizeof f / sizeof f[0] && o < len; k++)
    if (varies(rs, f[k].off) || (packs && !strcmp(f[k].name, "N=")))
      o += (size_t)snprintf(buf + o, len - o, "%s%g ", f[k].name,
                            *(const double *)((const char *)&rs->r[i] + f[k].off));
  if (o > 0 && o < len) buf[o - 1] = '\0';
  if (!buf[0]) snprintf(buf, len, "run %zu", i + 1);
}

/* ---- what report.md says about a campaign ---- */

typedef struct facts {
  char resolution[512], numerics[1024];
  double cpu_s, wall_s;
} facts;

static void add_distinct(char *list, size_t len, const char *v)
{
  if (!v || !*v) return;
  char key[160];
  snprintf(key, sizeof key, "%s", v);
  for (char *p = strstr(list, key); p; p = strstr(p + 1, key)) {
    size_t n = strlen(key);
    if ((p == list || p[-1] == ' ') && (p[n] == ',' || p[n] == '\0')) return;
  }
  size_t o = strlen(list);
  if (o + strlen(key) + 3 < len) snprintf(list + o, len - o, "%s%s", o ? ", " : "", key);
}

static int facts_cb(void *ud, int ncol, const char *const *names, const char *const *vals,
                    const int *types)
{
  facts *f = ud;
  char buf[256];
  if (ncol < 12) return 0;
  if (types[10] != DB_NULL) f->cpu_s += strtod(vals[10], NULL);
  if (types[11] != DB_NULL) f->wall_s += strtod(vals[11], NULL);
  ncol = 10; /* the rest are the numerics */
  if (!vals[3]) return 0; /* N (RCP) and numerics are known once done */
  snprintf(buf, sizeof buf, "%s N = %s (r = %s m)", vals[0] ? vals[0] : "?",
           vals[1] ? vals[1] : "?", vals[2] ? vals[2] : "?");
  add_distinct(f->resolution, sizeof f->resolution, buf);
  size_t o = 0;
  for (int k = 3; k < ncol && o < sizeof buf; k++) {
    char num[32];
    if (types[k] == DB_REAL) snprintf(num, sizeof num, "%.4g", strtod(vals[k], NULL));
    o += (size_t)snprintf(buf + o, sizeof buf - o, "%s%s = %s", k > 3 ? " " : "", names[k],
                          types[k] == DB_REAL ? num : vals[k] ? vals[k] : "NULL");
  }
  add_distinct(f->numerics, sizeof f->numerics, buf);
  return 0;
}

static void campaign_facts(db *d, const char *campaign, facts *f)
{
  static const char *const cols[] = {"packing", "n_particles", "particle_radius", "h",
                                     "gravity_every", "theta", "accuracy", "run_end",
                                     "approach_f", "departure_f", "cpu_s", "wall_s"};
  char err[256];
  memset(f, 0, sizeof *f);
  if (db_outcomes(d, campaign, cols, sizeof cols / sizeof cols[0], NULL, 0, NULL, 0, facts_cb, f,
                  err, sizeof err))
    snprintf(f->numerics, sizeof f->numerics, "(unreadable: %s)", err);
  if (!f->numerics[0]) snprintf(f->numerics, sizeof f->numerics, "(no run done yet)");
}

/* ---- the campaigns and their figures ---- */

typedef struct campaigns {
  char *name[256];
  size_t n;
} campaigns;

static int list_cb(void *ud, const db_campaign_info *c)
{
  campaigns *cs = ud;
  if (cs->n < 256) cs->name[cs->n++] = strdup(c->name);
  return 0;
}

/* The preset a campaign name starts with (examples/paper/NAME.json), or NULL. */
static const char *preset_of(const char *name)
{
  static const char *const p[] = {"frictioneffect",  "resolutioneffect", "tidalprocess_vinf5",
                                  "tidalprocess_q16", "rollingfrictionv10", "rollingfrictionv6",
                                  "rollingfrictionv2v3", "spin_path", "pd_speed", "rel_speed",
                                  "sl9", "snapshot", "velocityevolution"};
  const char *best = NULL;
  for (size_t i = 0; i < sizeof p / sizeof p[0]; i++)
    if (!strncmp(name, p[i], strlen(p[i])) && (!best || strlen(p[i]) > strlen(best))) best = p[i];
  return best;
}

static int is_grid(const sch_runs *rs)
{
  double q[2] = {NAN, NAN}, v[2] = {NAN, NAN};
  for (size_t i = 0; i < rs->n; i++) {
    if (isnan(q[0])) q[0] = rs->r[i].q;
    else if (rs->r[i].q != q[0]) q[1] = rs->r[i].q;
    if (isnan(v[0])) v[0] = rs->r[i].v_inf;
    else if (rs->r[i].v_inf != v[0]) v[1] = rs->r[i].v_inf;
  }
  return isfinite(q[1]) && isfinite(v[1]);
}

typedef struct report {
  sch_rep_fig fig[512];
  size_t n;
  const char *dir;
} report;

static sch_rep_fig *next_fig(report *r, const char *campaign)
{
  if (r->n >= 512) return NULL;
  sch_rep_fig *f = &r->fig[r->n++];
  memset(f, 0, sizeof *f);
  snprintf(f->campaign, sizeof f->campaign, "%s", campaign);
  return f;
}

static int figures_of(db *d, const sch_runs *rs, const char *rundir, report *r, char *err,
                      size_t errlen)
{
  const char *p = preset_of(rs->campaign);
  const char *c = rs->campaign;
  sch_rep_fig *f = next_fig(r, c);
  if (!f) return 0;
  if (p && !strcmp(p, "spin_path")) return sch_rep_spin_path(d, rs, r->dir, f, err, errlen);
  if (p && !strcmp(p, "rollingfrictionv2v3")) return sch_rep_frag(d, rs, 0, r->dir, f, err, errlen);
  if (p && !strcmp(p, "pd_speed")) return sch_rep_frag(d, rs, 1, r->dir, f, err, errlen);
  if (p && !strcmp(p, "rel_speed")) return sch_rep_frag(d, rs, 2, r->dir, f, err, errlen);
  if (p && !strcmp(p, "sl9")) {
    sch_rep_fig *g = next_fig(r, c);
    if (!g) return 0;
    sch_rep_fig two[2];
    memset(two, 0, sizeof two);
    snprintf(two[0].campaign, sizeof two[0].campaign, "%s", c);
    snprintf(two[1].campaign, sizeof two[1].campaign, "%s", c);
    int rc = sch_rep_sl9(d, rs, rundir, r->dir, two, err, errlen);
    *f = two[0];
    *g = two[1];
    return rc;
  }
  if ((p && (!strcmp(p, "frictioneffect") || !strcmp(p, "resolutioneffect"))) || (!p && is_grid(rs)))
    return sch_rep_map(d, rs, r->dir, f, err, errlen);
  int split = p && !strncmp(p, "rollingfriction", 15) ? 2 : 1;
  if (sch_rep_timeseries(d, rs, split, r->dir, f, err, errlen)) return -1;
  /* the particle figures of the snapshot presets, beside their series */
  int snaps = p && !strcmp(p, "snapshot"), vel = p && !strcmp(p, "velocityevolution");
  sch_rep_fig *g = snaps || vel ? next_fig(r, c) : NULL;
  if (!g) return 0;
  return snaps ? sch_rep_snapshots(d, rs, rundir, r->dir, g, err, errlen)
               : sch_rep_velocity(d, rs, rundir, r->dir, g, err, errlen);
}

static void md_figure(FILE *o, const sch_rep_fig *f, int k, db *d, const sch_runs *rs)
{
  facts fa;
  fprintf(o, "## Figure %d: %s\n\n", k, f->title);
  if (f->drawn) fprintf(o, "![%s](%s.png)\n\n[SVG](%s.svg)\n\n", f->title, f->base, f->base);
  fprintf(o, "- campaign: %s\n", f->campaign);
  if (rs) {
    campaign_facts(d, rs->campaign, &fa);
    fprintf(o, "- runs: %zu done of %zu\n", rs->done, rs->n);
    fprintf(o, "- resolution: %s\n", fa.resolution[0] ? fa.resolution : "(unknown)");
    fprintf(o, "- numerics: %s\n", fa.numerics);
    fprintf(o, "- cost: %.0f s CPU, %.0f s wall over the done runs\n", fa.cpu_s, fa.wall_s);
  }
  fprintf(o, "- file: %s\n", f->drawn ? f->base : "(not drawn)");
  fprintf(o, "- missing: %s\n", f->missing[0] ? f->missing : "nothing");
  if (f->notes[0]) fprintf(o, "- shows: %s\n", f->notes);
  fputc('\n', o);
}

static void help(FILE *f)
{
  fprintf(f, "usage: rubble report [--db FILE] [--campaign NAME ...] -o DIR\n\n"
             "The seed paper's figures from the database's campaigns (all, or those named),\n"
             "as DIR/*.png and DIR/*.svg, and DIR/report.md listing every figure with its\n"
             "campaign, runs, resolution, numerics (results.settings) and what is missing.\n"
             "A campaign named after a preset of examples/paper/ (a prefix: frictioneffect-\n"
             "reduced counts) gets that figure; another gets a map when it sweeps q and V_inf,\n"
             "else the time series of its runs. The map campaigns also make the spin-shape\n"
             "diagram (final Omega_hat against alpha1 with Holsapple's limits).\n");
}

static int mkdir_p(const char *dir)
{
  char buf[4096];
  snprintf(buf, sizeof buf, "%s", dir);
  for (char *p = buf + 1; *p; p++)
    if (*p == '/') {
      *p = '\0';
      if (mkdir(buf, 0777) && errno != EEXIST) return -1;
      *p = '/';
    }
  return mkdir(buf, 0777) && errno != EEXIST ? -1 : 0;
}

static int write_md(db *d, report *r, sch_runs *rs, size_t nrs, const char *dbp, char *err,
                    size_t errlen)
{
  char path[4096];
  snprintf(path, sizeof path, "%s/report.md", r->dir);
  FILE *o = fopen(path, "w");
  if (!o) {
    snprintf(err, errlen, "%.900s: %s", path, strerror(errno));
    return -1;
  }
  fprintf(o, "# rubble report\n\nDatabase: `%s`. Figures: %zu. Made by `rubble report`; every "
             "figure is DIR/NAME.png and DIR/NAME.svg.\n\n",
          dbp, r->n);
  for (size_t k = 0; k < r->n; k++) {
    const sch_runs *which = NULL;
    for (size_t i = 0; i < nrs; i++)
      if (!strcmp(rs[i].campaign, r->fig[k].campaign)) which = &rs[i];
    md_figure(o, &r->fig[k], (int)k + 1, d, which);
  }
  if (fclose(o) != 0) {
    snprintf(err, errlen, "%.900s: %s", path, strerror(errno));
    return -1;
  }
  return 0;
}

int sch_cli_report(int argc, char **argv)
{
  static const struct option opts[] = {{"db", required_argument, NULL, 'd'},
                                       {"campaign", required_argument, NULL, 'c'},
                                       {"output", required_argument, NULL, 'o'},
                                       {"help", no_argument, NULL, 'h'},
                                       {0, 0, 0, 0}};
  const char *dbp = sch_default_db(), *dir = NULL;
  campaigns want = {0};
  int c;
  while ((c = getopt_long(argc, argv, "hd:c:o:", opts, NULL)) != -1) {
    switch (c) {
    case 'd': dbp = optarg; break;
    case 'c':
      if (want.n < 256) want.name[want.n++] = strdup(optarg);
      break;
    case 'o': dir = optarg; break;
    case 'h': help(stdout); return 0;
    default: help(stderr); return 2;
    }
  }
  if (!dir) {
    fprintf(stderr, "rubble report: -o DIR is required\n");
    help(stderr);
    return 2;
  }
  db *d;
  if (sch_open_db(dbp, DB_READ, &d)) return 1;
  char err[1024];
  int rc = 0;
  if (want.n == 0 && db_campaign_list(d, NULL, list_cb, &want, err, sizeof err)) rc = 1;
  if (!rc && mkdir_p(dir)) {
    snprintf(err, sizeof err, "%s: cannot create (%s)", dir, strerror(errno));
    rc = 1;
  }
  sch_runs *rs = calloc(want.n ? want.n : 1, sizeof *rs);
  report *r = calloc(1, sizeof *r);
  char dbcopy[4096];
  snprintf(dbcopy, sizeof dbcopy, "%s", dbp);
  char rundir[4200];
  snprintf(rundir, sizeof rundir, "%s/runs", dirname(dbcopy));
  size_t nrs = 0;
  const sch_runs *maps[256];
  size_t nmaps = 0;
  if (!rs || !r) rc = 1, snprintf(err, sizeof err, "out of memory");
  if (r) r->dir = dir;
  for (size_t i = 0; !rc && i < want.n; i++) {
    if (sch_runs_load(d, want.name[i], &rs[nrs], err, sizeof err)) {
      rc = 1;
      break;
    }
    if (rs[nrs].n == 0) {
      snprintf(err, sizeof err, "campaign %s: no such campaign, or no jobs", want.name[i]);
      rc = 1;
      break;
    }
    const char *p = preset_of(rs[nrs].campaign);
    if ((p && strstr(p, "effect")) || (!p && is_grid(&rs[nrs]))) maps[nmaps++] = &rs[nrs];
    if (figures_of(d, &rs[nrs], rundir, r, err, sizeof err)) rc = 1;
    nrs++;
  }
  if (!rc && nmaps > 0) {
    sch_rep_fig *f = next_fig(r, "");
    size_t o = 0;
    for (size_t i = 0; f && i < nmaps; i++)
      o += (size_t)snprintf(f->campaign + o, sizeof f->campaign - o, "%s%s", i ? ", " : "",
                            maps[i]->campaign);
    if (f && sch_rep_lr(maps, nmaps, dir, f, err, sizeof err)) rc = 1;
  }
  if (!rc && write_md(d, r, rs, nrs, dbp, err, sizeof err)) rc = 1;
  if (!rc) {
    size_t drawn = 0;
    for (size_t k = 0; k < r->n; k++) drawn += r->fig[k].drawn != 0;
    printf("%s/report.md: %zu figures (%zu drawn) from %zu campaigns\n", dir, r->n, drawn, nrs);
  } else
    fprintf(stderr, "rubble report: %s\n", err);
  for (size_t i = 0; i < nrs; i++) sch_runs_free(&rs[i]);
  for (size_t i = 0; i < want.n; i++) free(want.name[i]);
  free(rs);
  free(r);
  db_close(d);
  return rc;
}
