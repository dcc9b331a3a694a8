/* Result line: flat snake_case scalars in SI unless the name says otherwise
 * (schemas/result.schema.json), JSON null for quantities that are not defined. */
#define _GNU_SOURCE
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <xxhash.h>
#include "result.h"

static void add_num(cJSON *o, const char *k, double v)
{
  if (isfinite(v))
    cJSON_AddNumberToObject(o, k, v);
  else
    cJSON_AddNullToObject(o, k);
}

static cJSON *fragment_json(const eng_outcome *o, const eng_fragment *f)
{
  const eng_shape *s = &o->shape[f->clump];
  cJSON *j = cJSON_CreateObject();
  add_num(j, "mass_kg", s->mass);
  cJSON_AddNumberToObject(j, "n", (double)s->n);
  add_num(j, "a_m", s->a);
  add_num(j, "b_m", s->b);
  add_num(j, "c_m", s->c);
  add_num(j, "p_h", s->period / 3600.0);
  add_num(j, "v_rel_lr_ms", f->v_rel_lr);
  add_num(j, "v_rel_nearest_ms", f->v_rel_nearest);
  add_num(j, "mass_frac", o->m0 > 0 ? s->mass / o->m0 : NAN);
  cJSON_AddBoolToObject(j, "bound", o->bound[f->clump] != 0);
  return j;
}

/* The settled progenitor's own shape and spin (before the encounter): the reference the
 * final eps_lr and Omega_hat are read against (a settled RCP pile is not a sphere). */
static void progenitor_json(cJSON *r, const eng_shape *s)
{
  add_num(r, "progenitor_eps", s ? s->eps : NAN);
  add_num(r, "progenitor_alpha1", s ? s->alpha1 : NAN);
  add_num(r, "progenitor_alpha2", s ? s->alpha2 : NAN);
  add_num(r, "progenitor_p_h", s ? s->period / 3600.0 : NAN);
  add_num(r, "progenitor_omega_hat", s ? s->omega_hat : NAN);
  add_num(r, "progenitor_bulk_density", s ? s->bulk_density / 1e3 : NAN);
  add_num(r, "progenitor_rot_index", s ? s->rot_index : NAN);
  if (s)
    cJSON_AddBoolToObject(r, "progenitor_tumbling", s->tumbling != 0);
  else
    cJSON_AddNullToObject(r, "progenitor_tumbling");
}

/* |w| / sqrt(4 pi rho G/3) of the LR with rho the progenitor's bulk density instead of
 * the LR's own extent-ellipsoid density (ZM20 4.4 and Holsapple use the body's bulk
 * density; a shedding remnant's extent ellipsoid holds voids at its tips). */
static double omega_hat_rho0(const eng_shape *lr, const eng_shape *prog)
{
  if (!prog || !(prog->bulk_density > 0) || !(lr->bulk_density > 0)) return NAN;
  return lr->omega_hat * sqrt(lr->bulk_density / prog->bulk_density);
}

static cJSON *num_or_null(double v)
{
  return isfinite(v) ? cJSON_CreateNumber(v) : cJSON_CreateNull();
}

/* series: [t_s, distance_m, eps, alpha1, alpha2, period_h, omega_hat, m_lr_over_m0] of the
 * largest clump at each output, then [eps, alpha1, alpha2, period_h, omega_hat] of the
 * bound particles (the final LR's, worker/bound.h; null where the row has no record) per
 * row (schemas/result.schema.json), thinned to WRK_RESULT_SERIES_MAX rows. */
static void series_row_json(cJSON *a, const wrk_series_row *w, const wrk_bound_row *b, double m0)
{
  int hb = b && b->have;
  double v[13] = {w->time,   w->distance, w->eps,       w->alpha1,
                  w->alpha2, w->period / 3600.0, w->omega_hat, m0 > 0 ? w->m_lr / m0 : NAN,
                  hb ? b->eps : NAN, hb ? b->alpha1 : NAN, hb ? b->alpha2 : NAN,
                  hb ? b->period / 3600.0 : NAN, hb ? b->omega_hat : NAN};
  cJSON *row = cJSON_CreateArray();
  for (int k = 0; k < 13; k++) cJSON_AddItemToArray(row, num_or_null(v[k]));
  cJSON_AddItemToArray(a, row);
}

static void series_json(cJSON *r, const wrk_run_stats *st)
{
  cJSON *a = cJSON_AddArrayToObject(r, "series");
  long n = st->series ? st->n_series : 0;
  /* every stride-th row and the last: at most (n - 1)/stride + 2 <= MAX rows; a multiple
   * of bound_every, so that every row kept carries its bound-particle record */
  long stride = n > WRK_RESULT_SERIES_MAX ? (n + WRK_RESULT_SERIES_MAX - 3) / (WRK_RESULT_SERIES_MAX - 2) : 1;
  long be = st->bound && st->bound_every > 1 ? st->bound_every : 1;
  stride = (stride + be - 1) / be * be;
  const wrk_bound_row *b = st->bound;
  for (long i = 0; i < n; i += stride) series_row_json(a, &st->series[i], b ? &b[i] : NULL, st->m0);
  if (n > 0 && (n - 1) % stride != 0)
    series_row_json(a, &st->series[n - 1], b ? &b[n - 1] : NULL, st->m0);
}

cJSON *wrk_result_build(const char *job_id, const eng_outcome *o, const wrk_run_stats *st,
                        cJSON *settings)
{
  const eng_shape *lr = &o->shape[0];
  cJSON *r = cJSON_CreateObject();
  cJSON_AddStringToObject(r, "type", "result");
  cJSON_AddStringToObject(r, "job", job_id);
  add_num(r, "m_lr_over_m0", o->m_lr_over_m0);
  add_num(r, "m_bound_over_m0", o->m_bound_over_m0);
  add_num(r, "eps_lr", o->eps_lr);
  add_num(r, "alpha1", lr->alpha1);
  add_num(r, "alpha2", lr->alpha2);
  add_num(r, "a_m", lr->a);
  add_num(r, "b_m", lr->b);
  add_num(r, "c_m", lr->c);
  add_num(r, "a_eq_m", lr->a_eq);
  add_num(r, "b_eq_m", lr->b_eq);
  add_num(r, "c_eq_m", lr->c_eq);
  add_num(r, "p_lr_h", o->p_lr / 3600.0);
  add_num(r, "p_lr_over_p0", o->p_lr_over_p0);
  add_num(r, "omega_hat_lr", lr->omega_hat);
  add_num(r, "omega_hat_lr_rho0", omega_hat_rho0(lr, st->progenitor));
  add_num(r, "rot_index_lr", lr->rot_index);
  cJSON_AddBoolToObject(r, "tumbling_lr", lr->tumbling != 0);
  add_num(r, "bulk_density_lr", lr->bulk_density / 1e3);
  cJSON_AddStringToObject(r, "outcome_class", eng_outcome_class_name(o->cls));
  cJSON_AddNumberToObject(r, "n_fragments", (double)o->n_fragments);
  cJSON_AddNumberToObject(r, "n_clumps", (double)o->clumps.nclumps);
  cJSON_AddNumberToObject(r, "n_lost", (double)o->n_lost);
  cJSON_AddNumberToObject(r, "n_particles", (double)st->n0);
  add_num(r, "m0_kg", st->m0);
  add_num(r, "t_end_s", st->t_end);
  cJSON_AddNumberToObject(r, "steps", (double)st->steps);
  add_num(r, "wall_s", st->wall);
  add_num(r, "cpu_s", st->cpu);
  add_num(r, "energy_err", st->energy_err);
  add_num(r, "angmom_err", st->angmom_err);
  add_num(r, "max_overlap_frac", st->max_overlap_frac);
  cJSON_AddStringToObject(r, "engine_version", RUBBLE_VERSION "+physics." ENG_PHYSICS_VERSION);
  cJSON_AddStringToObject(r, "build_id", RUBBLE_BUILD_ID);
  cJSON_AddStringToObject(r, "final_state_hash", st->state_hash);
  progenitor_json(r, st->progenitor);
  cJSON_AddItemToObject(r, "settings", settings ? settings : cJSON_CreateObject());
  cJSON *fr = cJSON_AddArrayToObject(r, "fragments");
  for (size_t k = 0; k < o->n_fragments; k++)
    cJSON_AddItemToArray(fr, fragment_json(o, &o->fragment[k]));
  series_json(r, st);
  return r;
}

static const uint64_t *hash_ids;
static int cmp_id(const void *a, const void *b)
{
  uint64_t x = hash_ids[*(const size_t *)a], y = hash_ids[*(const size_t *)b];
  return (x > y) - (x < y);
}

void wrk_state_hash(const eng_particles *p, char out[33])
{
  size_t *ord = malloc((p->n ? p->n : 1) * sizeof *ord);
  XXH3_state_t *st = XXH3_createState();
  XXH3_128bits_reset(st);
  if (ord) {
    for (size_t i = 0; i < p->n; i++) ord[i] = i;
    hash_ids = p->id;
    qsort(ord, p->n, sizeof *ord, cmp_id);
    for (size_t i = 0; i < p->n; i++) {
      size_t k = ord[i];
      double v[9] = {p->x[k],  p->y[k],  p->z[k],  p->vx[k], p->vy[k],
                     p->vz[k], p->wx[k], p->wy[k], p->wz[k]};
      XXH3_128bits_update(st, &p->id[k], sizeof p->id[k]);
      XXH3_128bits_update(st, v, sizeof v);
    }
  }
  XXH128_canonical_t cs;
  XXH128_canonicalFromHash(&cs, XXH3_128bits_digest(st));
  XXH3_freeState(st);
  free(ord);
  for (size_t i = 0; i < sizeof cs.digest; i++) snprintf(out + 2 * i, 3, "%02x", cs.digest[i]);
}
