/* RCP progenitor (docs/design.md sections 3.5 and 7): random sequential placement without overlap
 * in a sphere larger than the body, dissipative collapse under self-gravity with friction
 * off, settling, carving to the body radius.
 *
 * Numerics (chosen to be fast yet keep the physics of a frictionless gravitational pile):
 *  - the cloud: N_cloud = 0.64 ((R + margin r)/r)^3 spheres in a sphere rcp_cloud (1.4)
 *    times the collapsed radius: volume fraction 0.64 / 1.4^3 = 0.23, easily reached by
 *    sequential placement (its jamming limit is ~0.38); the margin (2 radii) is the loose
 *    surface layer that carving removes;
 *  - collapse with k_N scaled by rcp_k_scale (0.01): the static overlap at the centre of a
 *    1 km body of 2.5 g/cm^3 is F/k ~ 7e6 N / 3.9e7 N/m = 0.17 m = 0.4 % of r, still
 *    a hard-sphere packing, while t_c grows 10x and so does the step h = t_c/20 (t_c/10
 *    is the integrator's limit); restitution rcp_eps_n (0.2) dissipates the infall;
 *  - free fall for one free-fall time of the cloud, sqrt(3 pi/(32 G rho_cloud)), then a
 *    drag on the motion relative to the rigid rotation (e-folding rcp_drag_time, 300 s,
 *    ~1/7 of the free-fall time) until the kinetic energy of the spheres within R is
 *    below settle_frac G M^2/R, or for at most another free-fall time: without friction
 *    the loose surface creeps at ~0.05 m/s for hours, and carving removes it anyway;
 *  - k_N is then raised back to the material's by factors rcp_k_step = 10^(1/4), each
 *    followed by a settle of 20 contact times with a drag of e-folding 5 t_c: a jump by f
 *    releases (f - 1) times the stored spring energy; a single jump by 10 was measured to
 *    give ~2 % of the binding energy, enough to lift the pile off most of its contacts;
 *  - gravity by the tree (theta 0.5) every grav_every (5) steps: the outer step, at most
 *    5 x 0.64 s, is 1/700 of the dynamical time ~2200 s.
 * Carving keeps spheres by pp->carve about the pile's centre: centres inside the body
 * radius (eng_pile_default for RCP), which makes N (r/R)^3 the bulk packing fraction as in
 * the paper (0.641); "wholly inside" loses the outer shell of radius r (0.64 * 0.96^3).
 * Outer-shell spheres left with fewer than 3 contacts are dropped (see carve()). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "engine.h"
#include "pile_internal.h"

#define RCP_PHI 0.64 /* random close packing of frictionless spheres, for sizing */

eng_status eng_pack_rcp_place(const eng_pile_params *pp, size_t n, double radius,
                              eng_particles *out, eng_pile_progress_fn cb, void *user, char *err,
                              size_t errlen)
{
  double r = pp->particle_radius, lim = radius - r;
  if (!(lim > 0.0)) {
    if (err)
      snprintf(err, errlen,
               "rcp: placement sphere of radius %g m cannot hold a sphere "
               "of radius %g m",
               radius, r);
    return ENG_ERR_CONFIG;
  }
  double side = 2.0 * r;
  long g = (long)ceil(2.0 * radius / side) + 1;
  size_t ncell = (size_t)g * (size_t)g * (size_t)g;
  size_t *head = malloc(ncell * sizeof *head), *next = malloc((n ? n : 1) * sizeof *next);
  eng_status st = eng_particles_alloc(out, n, err, errlen);
  if (!head || !next || st != ENG_OK) {
    free(head);
    free(next);
    if (st == ENG_OK) eng_particles_free(out);
    if (err) snprintf(err, errlen, "rcp: out of memory placing %zu spheres", n);
    return ENG_ERR_NOMEM;
  }
  for (size_t c = 0; c < ncell; c++) head[c] = SIZE_MAX;
  eng_rng rng;
  eng_rng_seed(&rng, pp->seed);
  long tries = 0, max_tries = 2000L * (long)n + 100000L;
  for (size_t i = 0; i < n;) {
    if (++tries > max_tries) {
      free(head);
      free(next);
      eng_particles_free(out);
      if (err)
        snprintf(err, errlen,
                 "rcp: placed only %zu of %zu spheres of radius %g m in "
                 "a sphere of radius %g m (volume fraction too high for sequential "
                 "placement: raise body.rcp_cloud)",
                 i, n, r, radius);
      return ENG_ERR_CONFIG;
    }
    double x = (2.0 * eng_rng_uniform(&rng) - 1.0) * lim;
    double y = (2.0 * eng_rng_uniform(&rng) - 1.0) * lim;
    double z = (2.0 * eng_rng_uniform(&rng) - 1.0) * lim;
    if (x * x + y * y + z * z > lim * lim) continue;
    long cx = (long)((x + radius) / side), cy = (long)((y + radius) / side),
         cz = (long)((z + radius) / side);
    int free_spot = 1;
    for (long a = cx - 1; free_spot && a <= cx + 1; a++) {
      for (long b = cy - 1; free_spot && b <= cy + 1; b++) {
        for (long c = cz - 1; free_spot && c <= cz + 1; c++) {
          if (a < 0 || b < 0 || c < 0 || a >= g || b >= g || c >= g) continue;
          for (size_t j = head[(a * g + b) * g + c]; j != SIZE_MAX; j = next[j]) {
            double dx = x - out->x[j], dy = y - out->y[j], dz = z - out->z[j];
            if (dx * dx + dy * dy + dz * dz < side * side) {
              free_spot = 0;
              break;
            }
          }
        }
      }
    }
    if (!free_spot) continue;
    out->x[i] = x;
    out->y[i] = y;
    out->z[i] = z;
    out->s[i] = r;
    size_t cell = (size_t)((cx * g + cy) * g + cz);
    next[i] = head[cell];
    head[cell] = i;
    i++;
    if (cb && i % 2000 == 0 && cb("place", (double)i / (double)n, user)) {
      free(head);
      free(next);
      eng_particles_free(out);
      return ENG_STOPPED;
    }
  }
  free(head);
  free(next);
  eng_pile_set_density(pp, out);
  return ENG_OK;
}

/* One stage of the collapse: a sim with k_N scaled by k_scale, friction off; t_free of
 * free fall, then a settle of 20 to max(20 t_c, t_free) with drag e-folding drag_time. */
static eng_status collapse_stage(const eng_pile_params *pp, eng_particles *p, double k_scale,
                                 double t_free, double drag_time, double ke_stop,
                                 eng_pile_report *rep, eng_pile_progress_fn cb, void *user,
                                 char *err, size_t errlen)
{
  eng_config cfg;
  eng_config_default(&cfg);
  cfg.mat = pp->mat;
  cfg.mat.k_n *= k_scale;
  cfg.mat.k_s *= k_scale;
  cfg.mat.eps_n = cfg.mat.eps_s = pp->rcp_eps_n;
  cfg.mat.mu_s = cfg.mat.mu_r = cfg.mat.mu_t = cfg.mat.beta = 0.0; /* friction off */
  double tc = eng_contact_time(&cfg.mat, p);
  cfg.h = tc / 20.0;
  cfg.gravity = ENG_GRAVITY_TREE;
  cfg.theta = pp->theta;
  cfg.grav_every = pp->grav_every;
  eng_sim *sim;
  eng_status st = eng_sim_new(&sim, &cfg, p, err, errlen);
  if (st != ENG_OK) return st;
  long chunk = 10L * pp->grav_every;
  long nfree = (long)ceil(t_free / cfg.h / (double)chunk);
  for (long c = 0; c < nfree && st == ENG_OK; c++) { /* free fall: no drag */
    double frac = (double)c / (double)nfree;
    if (cb && cb("collapse", frac, user))
      st = ENG_STOPPED;
    else
      st = eng_pile_run(sim, chunk, "collapse", frac, cb, user, err, errlen);
  }
  if (st == ENG_OK) {
    eng_pile_settle_opts o = {"settle",  20.0 * tc, fmax(20.0 * tc, t_free), ke_stop,
                              drag_time, chunk,     pp->body_radius,         1};
    st = eng_pile_settle(sim, &o, cb, user, NULL, NULL, err, errlen);
  }
  if (st == ENG_OK) {
    rep->collapse_time += eng_sim_time(sim);
    rep->steps += eng_sim_step_count(sim);
    eng_particles q;
    st = eng_pile_copy_by_id(eng_sim_particles(sim), &q, err, errlen);
    if (st == ENG_OK) {
      eng_particles_free(p);
      *p = q;
    }
  }
  eng_sim_free(sim);
  return st;
}

typedef struct xi {
  double x;
  size_t i;
} xi;

static int xi_cmp(const void *a, const void *b)
{
  const xi *p = a, *q = b;
  if (p->x != q->x) return p->x < q->x ? -1 : 1;
  return (p->i > q->i) - (p->i < q->i);
}

/* Contacts of each kept particle among the kept ones (touching within 1e-4 of the radii
 * sum: at the material's k_N a settled contact overlaps by ~1e-5 r), by a sweep along x. */
static eng_status count_contacts(const eng_particles *p, const uint8_t *keep, int *nc)
{
  size_t n = p->n;
  xi *o = malloc((n ? n : 1) * sizeof *o);
  if (!o) return ENG_ERR_NOMEM;
  size_t m = 0;
  double smax = 0.0;
  for (size_t i = 0; i < n; i++) {
    nc[i] = 0;
    if (!keep[i]) continue;
    o[m].x = p->x[i];
    o[m].i = i;
    m++;
    smax = fmax(smax, p->s[i]);
  }
  qsort(o, m, sizeof *o, xi_cmp);
  for (size_t a = 0; a < m; a++) {
    size_t i = o[a].i;
    for (size_t b = a + 1; b < m && o[b].x - o[a].x <= 2.0 * smax * (1.0 + 1e-4); b++) {
      size_t j = o[b].i;
      double dx = p->x[i] - p->x[j], dy = p->y[i] - p->y[j], dz = p->z[i] - p->z[j];
      double l = (p->s[i] + p->s[j]) * (1.0 + 1e-4);
      if (dx * dx + dy * dy + dz * dz < l * l) {
        nc[i]++;
        nc[j]++;
      }
    }
  }
  free(o);
  return ENG_OK;
}

/* Keeps the spheres inside the body radius about the pile's centre (by pp->carve), then
 * drops, from the outer shell (beyond R - 2r), spheres left with fewer than 3 contacts:
 * carving removed their support, and on a body whose surface gravity is ~1e-3 m/s^2 they
 * would roll for hours before finding a pocket. Survivors are renumbered 0..N-1 in id
 * order and set at rest. */
/* Moves the origin to the centre of mass of the pile proper: a sphere ejected during the
 * collapse to 100 km would shift the plain centre of mass by metres. Two passes: the
 * centre of mass of all, then of those within 1.5 (R + margin r) of it. */
static void centre_on_pile(const eng_pile_params *pp, eng_particles *p)
{
  eng_pile_recentre(p);
  double lim = 1.5 * (pp->body_radius + pp->rcp_margin * pp->particle_radius), m = 0;
  double c[3] = {0, 0, 0};
  for (size_t i = 0; i < p->n; i++) {
    if (p->x[i] * p->x[i] + p->y[i] * p->y[i] + p->z[i] * p->z[i] > lim * lim) continue;
    m += p->m[i];
    c[0] += p->m[i] * p->x[i];
    c[1] += p->m[i] * p->y[i];
    c[2] += p->m[i] * p->z[i];
  }
  if (!(m > 0.0)) return;
  for (size_t i = 0; i < p->n; i++) {
    p->x[i] -= c[0] / m;
    p->y[i] -= c[1] / m;
    p->z[i] -= c[2] / m;
  }
}

static eng_status carve(const eng_pile_params *pp, eng_particles *p, char *err, size_t errlen)
{
  centre_on_pile(pp, p);
  double R = pp->body_radius, shell = R - 2.0 * pp->particle_radius;
  size_t n = p->n;
  uint8_t *keep = malloc(n ? n : 1);
  int *nc = malloc((n ? n : 1) * sizeof *nc);
  if (!keep || !nc) {
    free(keep);
    free(nc);
    if (err) snprintf(err, errlen, "rcp: out of memory carving");
    return ENG_ERR_NOMEM;
  }
  for (size_t i = 0; i < n; i++) {
    double d = sqrt(p->x[i] * p->x[i] + p->y[i] * p->y[i] + p->z[i] * p->z[i]);
    keep[i] = (pp->carve == ENG_CARVE_WHOLLY ? d + p->s[i] : d) <= R;
  }
  for (int pass = 0; pass < 20; pass++) { /* removing one may unsettle another */
    if (count_contacts(p, keep, nc) != ENG_OK) {
      free(keep);
      free(nc);
      if (err) snprintf(err, errlen, "rcp: out of memory carving");
      return ENG_ERR_NOMEM;
    }
    size_t dropped = 0;
    for (size_t i = 0; i < n; i++) {
      if (!keep[i] || nc[i] >= 3) continue;
      double d = sqrt(p->x[i] * p->x[i] + p->y[i] * p->y[i] + p->z[i] * p->z[i]);
      if (d > shell) {
        keep[i] = 0;
        dropped++;
      }
    }
    if (!dropped) break;
  }
  size_t k = 0;
  for (size_t i = 0; i < n; i++) {
    if (!keep[i]) continue;
    p->x[k] = p->x[i];
    p->y[k] = p->y[i];
    p->z[k] = p->z[i];
    p->s[k] = p->s[i];
    p->id[k] = (uint64_t)k;
    k++;
  }
  free(keep);
  free(nc);
  if (k == 0) {
    if (err) snprintf(err, errlen, "rcp: no sphere left after carving to %g m", R);
    return ENG_ERR_NUMERICAL;
  }
  p->n = k;
  size_t bytes = k * sizeof(double);
  double *zero[] = {p->vx, p->vy, p->vz, p->wx, p->wy, p->wz,
                    p->fx, p->fy, p->fz, p->tx, p->ty, p->tz};
  for (size_t a = 0; a < sizeof zero / sizeof zero[0]; a++) memset(zero[a], 0, bytes);
  memset(p->fixed, 0, k);
  eng_pile_set_density(pp, p);
  eng_pile_recentre(p);
  return ENG_OK;
}

eng_status eng_pack_rcp(const eng_pile_params *pp, eng_particles *out, eng_pile_report *rep,
                        eng_pile_progress_fn cb, void *user, char *err, size_t errlen)
{
  memset(rep, 0, sizeof *rep);
  memset(out, 0, sizeof *out);
  eng_status st = eng_pile_check(pp, err, errlen);
  if (st != ENG_OK) return st;
  double r = pp->particle_radius, Rc = pp->body_radius + pp->rcp_margin * r;
  size_t n = (size_t)ceil(RCP_PHI * pow(Rc / r, 3.0));
  double rcl = pp->rcp_cloud * Rc;
  /* density during the collapse: the wanted one, or bulk / 0.64 until carving fixes it */
  eng_pile_params q = *pp;
  if (q.particle_density == 0.0) q.particle_density = pp->bulk_density / RCP_PHI;
  st = eng_pack_rcp_place(&q, n, rcl, out, cb, user, err, errlen);
  if (st != ENG_OK) return st;
  double mass = 0.0;
  for (size_t i = 0; i < n; i++) mass += out->m[i];
  double rho_cloud = mass / (4.0 / 3.0 * M_PI * rcl * rcl * rcl);
  double t_ff = sqrt(3.0 * M_PI / (32.0 * ENG_G * rho_cloud));
  double ke_stop = pp->settle_frac * ENG_G * mass * mass / pp->body_radius;
  double scale = pp->rcp_k_scale;
  st = collapse_stage(&q, out, scale, t_ff, pp->rcp_drag_time, ke_stop, rep, cb, user, err, errlen);
  while (st == ENG_OK && scale < 1.0) { /* stiffen step by step, damping each jump */
    scale = fmin(1.0, scale * pp->rcp_k_step);
    eng_material m = pp->mat;
    m.k_n *= scale;
    m.eps_n = pp->rcp_eps_n;
    double drag = fmin(pp->rcp_drag_time, 5.0 * eng_contact_time(&m, out));
    st = collapse_stage(&q, out, scale, 0.0, drag, ke_stop, rep, cb, user, err, errlen);
  }
  if (st == ENG_OK) st = carve(pp, out, err, errlen);
  if (st != ENG_OK) {
    eng_particles_free(out);
    return st;
  }
  long steps = rep->steps;
  double tc = rep->collapse_time;
  eng_pile_report_basic(pp, out, rep);
  rep->steps = steps;
  rep->collapse_time = tc;
  return ENG_OK;
}
