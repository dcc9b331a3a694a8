/* The simulation object: configuration checks, set-up, accessors, diagnostics and the
 * checkpoint export/restore (docs/design.md sections 3.2, 4 and 7). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "sim_internal.h"

void eng_sim_fast_forces(eng_sim *sim, int first);
void eng_sim_refresh_derived(eng_sim *sim);

enum { DEFAULT_SORT_EVERY = 200 };

void eng_config_default(eng_config *cfg)
{
  memset(cfg, 0, sizeof *cfg);
  eng_material_default(&cfg->mat);
  cfg->gravity = ENG_GRAVITY_OFF;
  cfg->G = ENG_G;
  cfg->theta = 0.5;
  cfg->grav_every = 1;
  cfg->threads = 1;
}

static eng_status cfg_bad(char *err, size_t errlen, const char *field, const char *want, double got)
{
  if (err) snprintf(err, errlen, "%s: must be %s, got %g", field, want, got);
  return ENG_ERR_CONFIG;
}

#define FIN_GE0(v) (isfinite(v) && (v) >= 0)
#define FIN_GT0(v) (isfinite(v) && (v) > 0)

eng_status eng_config_check(const eng_config *cfg, const eng_particles *p, char *err, size_t errlen)
{
  eng_status st = eng_material_check(&cfg->mat, err, errlen);
  if (st) return st;
  if (!FIN_GT0(cfg->h)) return cfg_bad(err, errlen, "cfg.h", "finite and > 0 s", cfg->h);
  static const char *gname[3] = {"cfg.g[0]", "cfg.g[1]", "cfg.g[2]"};
  for (int a = 0; a < 3; a++)
    if (!isfinite(cfg->g[a])) return cfg_bad(err, errlen, gname[a], "finite", cfg->g[a]);
  if (!FIN_GE0(cfg->central_pull))
    return cfg_bad(err, errlen, "cfg.central_pull", "finite and >= 0 m/s^2", cfg->central_pull);
  if (!FIN_GE0(cfg->skin))
    return cfg_bad(err, errlen, "cfg.skin", "finite and >= 0 m (0 = automatic)", cfg->skin);
  if (cfg->sort_every < 0)
    return cfg_bad(err, errlen, "cfg.sort_every", ">= 0 (0 = automatic)", cfg->sort_every);
  if (cfg->gravity != ENG_GRAVITY_OFF && cfg->gravity != ENG_GRAVITY_TREE &&
      cfg->gravity != ENG_GRAVITY_DIRECT)
    return cfg_bad(err, errlen, "cfg.gravity", "OFF, TREE or DIRECT", (double)cfg->gravity);
  if (cfg->gravity != ENG_GRAVITY_OFF && !FIN_GT0(cfg->G))
    return cfg_bad(err, errlen, "cfg.G", "finite and > 0", cfg->G);
  if (cfg->gravity == ENG_GRAVITY_TREE && !(FIN_GT0(cfg->theta) && cfg->theta <= 1.5))
    return cfg_bad(err, errlen, "cfg.theta", "in (0, 1.5]", cfg->theta);
  if (cfg->grav_every < 1)
    return cfg_bad(err, errlen, "cfg.grav_every", ">= 1", (double)cfg->grav_every);
  if (cfg->tide != 0 && cfg->tide != 1)
    return cfg_bad(err, errlen, "cfg.tide", "0 or 1", (double)cfg->tide);
  if (cfg->tide) {
    if (!FIN_GT0(cfg->orbit.gm))
      return cfg_bad(err, errlen, "cfg.orbit.gm", "finite and > 0 m^3/s^2", cfg->orbit.gm);
    if (!FIN_GT0(cfg->orbit.q))
      return cfg_bad(err, errlen, "cfg.orbit.q", "finite and > 0 m", cfg->orbit.q);
    if (!FIN_GE0(cfg->orbit.e))
      return cfg_bad(err, errlen, "cfg.orbit.e", "finite and >= 0", cfg->orbit.e);
    if (!isfinite(cfg->orbit.t_peri))
      return cfg_bad(err, errlen, "cfg.orbit.t_peri", "finite", cfg->orbit.t_peri);
  }
  if (!isfinite(cfg->t0)) return cfg_bad(err, errlen, "cfg.t0", "finite", cfg->t0);
  if (!FIN_GE0(cfg->v_max))
    return cfg_bad(err, errlen, "cfg.v_max", "finite and >= 0 m/s (0 = off)", cfg->v_max);
  if (cfg->threads < 0 || cfg->threads > ENG_MAX_THREADS)
    return cfg_bad(err, errlen, "cfg.threads", "in [0, 64] (0 = 1)", (double)cfg->threads);
  st = eng_particles_check(p, err, errlen);
  if (st) return st;
  double tc = eng_contact_time(&cfg->mat, p);
  if (cfg->h > tc / 10) {
    if (err)
      snprintf(err, errlen,
               "cfg.h = %.3g s exceeds t_contact/10 = %.3g s (k_N = %.3g N/m, smallest "
               "reduced mass %.3g kg; default h = t_contact/30 = %.3g s)",
               cfg->h, tc / 10, cfg->mat.k_n, eng_min_reduced_mass(p), tc / 30);
    return ENG_ERR_TIMESTEP;
  }
  return ENG_OK;
}

/* ---- set-up ------------------------------------------------------------------------ */

static void free_arrays(eng_sim *sim)
{
  eng_particles_free(&sim->p);
  double **d[] = {&sim->im, &sim->iI,  &sim->mob, &sim->kr,  &sim->x0, &sim->y0,
                  &sim->z0, &sim->asx, &sim->asy, &sim->asz, &sim->tmp};
  for (size_t k = 0; k < sizeof d / sizeof d[0]; k++) {
    free(*d[k]);
    *d[k] = NULL;
  }
  free(sim->perm);
  free(sim->iperm);
  free(sim->sortbuf);
  sim->perm = sim->iperm = NULL;
  sim->sortbuf = NULL;
}

void eng_sim_refresh_derived(eng_sim *sim)
{
  eng_particles *p = &sim->p;
  double smax = 0;
  for (size_t i = 0; i < p->n; i++) {
    double mob = p->fixed[i] ? 0.0 : 1.0;
    sim->mob[i] = mob;
    sim->im[i] = mob / p->m[i];
    sim->iI[i] = mob / (0.4 * p->m[i] * p->s[i] * p->s[i]);
    if (p->fixed[i]) {
      p->vx[i] = p->vy[i] = p->vz[i] = 0;
      p->wx[i] = p->wy[i] = p->wz[i] = 0;
    }
    smax = fmax(smax, p->s[i]);
  }
  sim->smax = smax;
  sim->need_rebuild = 1;
}

/* (Re)allocates every per-particle array for p->n and copies p in. */
static eng_status setup(eng_sim *sim, const eng_particles *p)
{
  free_arrays(sim);
  size_t n = p->n;
  eng_status st = eng_particles_alloc(&sim->p, n, NULL, 0);
  if (st) return st;
  const double *src[] = {p->x,  p->y,  p->z,  p->vx, p->vy, p->vz, p->wx, p->wy, p->wz,
                         p->fx, p->fy, p->fz, p->tx, p->ty, p->tz, p->m,  p->s};
  double *dst[] = {sim->p.x,  sim->p.y,  sim->p.z,  sim->p.vx, sim->p.vy, sim->p.vz,
                   sim->p.wx, sim->p.wy, sim->p.wz, sim->p.fx, sim->p.fy, sim->p.fz,
                   sim->p.tx, sim->p.ty, sim->p.tz, sim->p.m,  sim->p.s};
  for (size_t k = 0; k < sizeof src / sizeof src[0]; k++)
    memcpy(dst[k], src[k], n * sizeof(double));
  memcpy(sim->p.fixed, p->fixed, n);
  memcpy(sim->p.id, p->id, n * sizeof *p->id);
  double **d[] = {&sim->im, &sim->iI,  &sim->mob, &sim->x0,  &sim->y0,
                  &sim->z0, &sim->asx, &sim->asy, &sim->asz, &sim->tmp};
  int bad = 0;
  sim->kr = aligned_alloc(64, n * ENG_KR * sizeof(double));
  bad |= sim->kr == NULL;
  /* the SIMD kernel loads whole records, padding included: keep it defined */
  if (sim->kr) memset(sim->kr, 0, n * ENG_KR * sizeof(double));
  for (size_t k = 0; k < sizeof d / sizeof d[0]; k++) {
    *d[k] = calloc(n, sizeof(double));
    bad |= *d[k] == NULL;
  }
  sim->perm = malloc(n * sizeof *sim->perm);
  sim->iperm = malloc(n * sizeof *sim->iperm);
  sim->sortbuf = malloc(eng_sfc_scratch_bytes(n));
  if (bad || !sim->perm || !sim->iperm || !sim->sortbuf) return ENG_ERR_NOMEM;
  eng_sim_refresh_derived(sim);
  return ENG_OK;
}

static int cmp_u64(const void *a, const void *b)
{
  uint64_t x = *(const uint64_t *)a, y = *(const uint64_t *)b;
  return x < y ? -1 : x > y;
}

/* Contact history is keyed by id: ids must be unique. */
static eng_status check_ids(const eng_particles *p, char *err, size_t errlen)
{
  uint64_t *ids = malloc(p->n * sizeof *ids);
  if (!ids) return ENG_ERR_NOMEM;
  memcpy(ids, p->id, p->n * sizeof *ids);
  qsort(ids, p->n, sizeof *ids, cmp_u64);
  for (size_t k = 1; k < p->n; k++)
    if (ids[k] == ids[k - 1]) {
      if (err)
        snprintf(err, errlen, "particles.id: must be unique, id %llu appears twice",
                 (unsigned long long)ids[k]);
      free(ids);
      return ENG_ERR_CONFIG;
    }
  free(ids);
  return ENG_OK;
}

static double auto_skin(const eng_particles *p)
{
  double smin = INFINITY;
  for (size_t i = 0; i < p->n; i++) smin = fmin(smin, p->s[i]);
  return 0.1 * smin;
}

eng_status eng_sim_new(eng_sim **out, const eng_config *cfg, const eng_particles *p, char *err,
                       size_t errlen)
{
  *out = NULL;
  eng_status st = eng_config_check(cfg, p, err, errlen);
  if (st) return st;
  st = check_ids(p, err, errlen);
  if (st) return st;
  eng_sim *sim = calloc(1, sizeof *sim);
  if (!sim) return ENG_ERR_NOMEM;
  sim->cfg = *cfg;
  st = setup(sim, p);
  if (st) {
    eng_sim_free(sim);
    if (err) snprintf(err, errlen, "cannot allocate the sim for %zu particles", p->n);
    return st;
  }
  sim->skin = cfg->skin > 0 ? cfg->skin : auto_skin(p);
  long every = cfg->sort_every > 0 ? cfg->sort_every : DEFAULT_SORT_EVERY;
  long K = cfg->grav_every;
  sim->sync = (every + K - 1) / K * K;
  double le = log(cfg->mat.eps_n), ls = log(cfg->mat.eps_s);
  sim->cn_coef = -2 * le * sqrt(cfg->mat.k_n / (M_PI * M_PI + le * le));
  sim->cs_coef = -2 * ls * sqrt(cfg->mat.k_s / (M_PI * M_PI + ls * ls));
  sim->slow_on = cfg->gravity != ENG_GRAVITY_OFF || cfg->tide;
  sim->simd = eng_contact_simd_available();
  sim->nthreads = cfg->threads > 1 ? cfg->threads : 1;
  sim->tl_rebuilds = -1;
  sim->t = sim->t_base = cfg->t0;
  if (sim->slow_on) {
    st = eng_slow_new(&sim->slow, cfg, p->n, err, errlen);
    if (st) {
      eng_sim_free(sim);
      return st;
    }
  }
  st = eng_sim_rebuild(sim, 1);
  if (st) {
    eng_sim_free(sim);
    if (err) snprintf(err, errlen, "cannot allocate the neighbour list");
    return st;
  }
  eng_sim_fast_forces(sim, 1);
  if (sim->slow_on) {
    st = eng_slow_eval(sim, err, errlen);
    if (st) {
      eng_sim_free(sim);
      return st;
    }
  }
  *out = sim;
  return ENG_OK;
}

void eng_sim_free(eng_sim *sim)
{
  if (!sim) return;
  free_arrays(sim);
  eng_grid_free(&sim->grid);
  eng_pairs_free(&sim->pairs);
  eng_pairs_free(&sim->pairs_old);
  free(sim->recs);
  eng_contact_free(sim);
  if (sim->slow) eng_slow_free(sim->slow);
  free(sim);
}

/* ---- accessors --------------------------------------------------------------------- */

const eng_particles *eng_sim_particles(const eng_sim *sim) { return &sim->p; }
eng_particles *eng_sim_particles_mut(eng_sim *sim)
{
  sim->need_rebuild = 1;
  return &sim->p;
}
const eng_config *eng_sim_config(const eng_sim *sim) { return &sim->cfg; }
double eng_sim_time(const eng_sim *sim) { return sim->t; }
long eng_sim_step_count(const eng_sim *sim) { return sim->step; }
long eng_sim_sync_interval(const eng_sim *sim) { return sim->sync; }

long eng_sim_sync_steps_until(const eng_sim *sim, double t)
{
  double blocks = floor((t - sim->t) / (sim->cfg.h * (double)sim->sync));
  return blocks >= 1 ? (long)blocks * sim->sync : 0; /* NaN, past or under one interval: 0 */
}
int eng_sim_at_sync(const eng_sim *sim) { return sim->step % sim->sync == 0 && !sim->need_rebuild; }
double eng_sim_max_overlap(const eng_sim *sim) { return sim->max_ov; }
void eng_sim_reset_max_overlap(eng_sim *sim) { sim->max_ov = 0; }
long eng_sim_overlap_warnings(const eng_sim *sim) { return sim->n_warn; }
size_t eng_sim_contact_count(const eng_sim *sim) { return sim->n_contacts; }
long eng_sim_rebuilds(const eng_sim *sim) { return sim->n_rebuilds; }

void eng_sim_timers(const eng_sim *sim, double *neighbours, double *contacts, double *integration)
{
  if (neighbours) *neighbours = sim->t_nb;
  if (contacts) *contacts = sim->t_ct;
  if (integration) *integration = sim->t_in;
}

size_t eng_sim_memory_bytes(const eng_sim *sim)
{
  size_t n = sim->p.cap;
  size_t per_particle = 17 * sizeof(double) + 1 + sizeof(uint64_t) + 26 * sizeof(double) +
                        2 * sizeof(uint32_t) + eng_sfc_scratch_bytes(1);
  size_t per_pair = 2 * sizeof(uint32_t) + ENG_H_COUNT * sizeof(double);
  return n * per_particle + (sim->pairs.cap + sim->pairs_old.cap) * per_pair +
         sim->recs_cap * sizeof(eng_contact_rec) + eng_grid_bytes(&sim->grid);
}

/* ---- diagnostics ------------------------------------------------------------------- */

static void cross_add(double *l, double m, double rx, double ry, double rz, double vx, double vy,
                      double vz)
{
  l[0] += m * (ry * vz - rz * vy);
  l[1] += m * (rz * vx - rx * vz);
  l[2] += m * (rx * vy - ry * vx);
}

void eng_sim_energy(const eng_sim *sim, eng_energy *e)
{
  const eng_particles *p = &sim->p;
  memset(e, 0, sizeof *e);
  double c = sim->cfg.central_pull, mv[3] = {0, 0, 0};
  for (size_t i = 0; i < p->n; i++) {
    if (p->fixed[i]) continue;
    double m = p->m[i], I = 0.4 * m * p->s[i] * p->s[i];
    double v2 = p->vx[i] * p->vx[i] + p->vy[i] * p->vy[i] + p->vz[i] * p->vz[i];
    double w2 = p->wx[i] * p->wx[i] + p->wy[i] * p->wy[i] + p->wz[i] * p->wz[i];
    e->kin_trans += 0.5 * m * v2;
    e->kin_rot += 0.5 * I * w2;
    double r = sqrt(p->x[i] * p->x[i] + p->y[i] * p->y[i] + p->z[i] * p->z[i]);
    e->external +=
        -m * (sim->cfg.g[0] * p->x[i] + sim->cfg.g[1] * p->y[i] + sim->cfg.g[2] * p->z[i]) +
        m * c * r;
    e->mass += m;
    e->com[0] += m * p->x[i];
    e->com[1] += m * p->y[i];
    e->com[2] += m * p->z[i];
    mv[0] += m * p->vx[i];
    mv[1] += m * p->vy[i];
    mv[2] += m * p->vz[i];
    cross_add(e->l_origin, m, p->x[i], p->y[i], p->z[i], p->vx[i], p->vy[i], p->vz[i]);
    e->l_origin[0] += I * p->wx[i];
    e->l_origin[1] += I * p->wy[i];
    e->l_origin[2] += I * p->wz[i];
  }
  for (int a = 0; a < 3; a++) {
    e->p[a] = mv[a];
    if (e->mass > 0) e->com[a] /= e->mass;
  }
  double vc[3] = {0, 0, 0};
  for (int a = 0; a < 3; a++) vc[a] = e->mass > 0 ? mv[a] / e->mass : 0;
  for (size_t i = 0; i < p->n; i++) {
    if (p->fixed[i]) continue;
    double m = p->m[i], I = 0.4 * m * p->s[i] * p->s[i];
    cross_add(e->l_com, m, p->x[i] - e->com[0], p->y[i] - e->com[1], p->z[i] - e->com[2],
              p->vx[i] - vc[0], p->vy[i] - vc[1], p->vz[i] - vc[2]);
    e->l_com[0] += I * p->wx[i];
    e->l_com[1] += I * p->wy[i];
    e->l_com[2] += I * p->wz[i];
  }
  e->spring = eng_contact_spring_energy(sim);
  e->grav = sim->slow ? eng_slow_potential(sim->slow) : 0.0;
  e->total = e->kin_trans + e->kin_rot + e->spring + e->grav + e->external;
  e->contacts = sim->n_contacts;
  e->max_overlap = sim->max_ov;
}

/* ---- checkpoints ------------------------------------------------------------------- */

size_t eng_sim_contacts(const eng_sim *sim, const eng_contact_rec **recs)
{
  const eng_pairs *pr = &sim->pairs;
  const eng_particles *p = &sim->p;
  size_t nr = 0;
  for (size_t k = 0; k < pr->n; k++) {
    double nx = pr->h[ENG_H_NX][k], ny = pr->h[ENG_H_NY][k], nz = pr->h[ENG_H_NZ][k];
    if (nx == 0 && ny == 0 && nz == 0) continue;
    uint64_t a = p->id[pr->i[k]], b = p->id[pr->j[k]];
    double sg = a < b ? 1.0 : -1.0; /* records are in the frame id_a -> id_b */
    eng_contact_rec *r = &sim->recs[nr++];
    r->id_a = a < b ? a : b;
    r->id_b = a < b ? b : a;
    r->s[0] = sg * pr->h[ENG_H_SX][k];
    r->s[1] = sg * pr->h[ENG_H_SY][k];
    r->s[2] = sg * pr->h[ENG_H_SZ][k];
    r->theta_r[0] = sg * pr->h[ENG_H_RX][k];
    r->theta_r[1] = sg * pr->h[ENG_H_RY][k];
    r->theta_r[2] = sg * pr->h[ENG_H_RZ][k];
    r->theta_t = pr->h[ENG_H_TT][k];
    r->n_old[0] = sg * nx;
    r->n_old[1] = sg * ny;
    r->n_old[2] = sg * nz;
  }
  *recs = sim->recs;
  return nr;
}

static eng_status apply_records(eng_sim *sim, const eng_contact_rec *recs, size_t nrec, char *err,
                                size_t errlen)
{
  size_t n = sim->p.n;
  eng_id_index *t = eng_id_index_build(&sim->p);
  if (!t) return ENG_ERR_NOMEM;
  eng_pairs *pr = &sim->pairs;
  for (size_t r = 0; r < nrec; r++) {
    long ia = eng_id_lookup(t, n, recs[r].id_a), ib = eng_id_lookup(t, n, recs[r].id_b);
    long k = -1;
    if (ia >= 0 && ib >= 0 && ia != ib)
      k = ia < ib ? eng_pairs_find(pr, (uint32_t)ia, (uint32_t)ib)
                  : eng_pairs_find(pr, (uint32_t)ib, (uint32_t)ia);
    if (k < 0) {
      if (err)
        snprintf(err, errlen, "contact record %zu (ids %llu, %llu): %s", r,
                 (unsigned long long)recs[r].id_a, (unsigned long long)recs[r].id_b,
                 ia < 0 || ib < 0 ? "unknown particle id" : "the particles are not neighbours");
      free(t);
      return ENG_ERR_STATE;
    }
    double sg = ia < ib ? 1.0 : -1.0;
    const eng_contact_rec *c = &recs[r];
    double v[ENG_H_COUNT] = {c->s[0],       c->s[1],    c->s[2],     c->theta_r[0], c->theta_r[1],
                             c->theta_r[2], c->theta_t, c->n_old[0], c->n_old[1],   c->n_old[2]};
    for (int q = 0; q < ENG_H_COUNT; q++) pr->h[q][k] = q == ENG_H_TT ? v[q] : sg * v[q];
  }
  free(t);
  sim->n_contacts = nrec;
  return ENG_OK;
}

eng_status eng_sim_restore(eng_sim *sim, const eng_particles *p, double t, long step,
                           const eng_contact_rec *recs, size_t nrec, char *err, size_t errlen)
{
  if (step < 0 || step % sim->sync != 0) {
    if (err)
      snprintf(err, errlen, "restore: step %ld is not a sync point (interval %ld)", step,
               sim->sync);
    return ENG_ERR_STATE;
  }
  if (!isfinite(t)) {
    if (err) snprintf(err, errlen, "restore: t must be finite, got %g", t);
    return ENG_ERR_STATE;
  }
  eng_status st = eng_particles_check(p, err, errlen);
  if (st) return st;
  st = check_ids(p, err, errlen);
  if (st) return st;
  st = setup(sim, p);
  sim->pairs.n = 0; /* the old list's history belongs to the replaced state */
  if (st == ENG_OK) st = eng_sim_rebuild(sim, 0);
  if (st) {
    if (err) snprintf(err, errlen, "restore: cannot allocate for %zu particles", p->n);
    return st;
  }
  st = apply_records(sim, recs, nrec, err, errlen);
  if (st) return st;
  sim->t = sim->t_base = t;
  sim->step = sim->step_base = step;
  sim->last_max_ov = 0;
  if (sim->slow_on) {
    eng_slow_invalidate(sim->slow);
    st = eng_slow_eval(sim, err, errlen);
    if (st) return st;
  }
  return ENG_OK;
}
