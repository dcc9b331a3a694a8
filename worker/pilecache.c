/* Pile cache: content-keyed HDF5 files of settled piles. */
#define _GNU_SOURCE
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <xxhash.h>
#include "canon.h"
#include "h5util.h"
#include "pile.h"
#include "pilecache.h"

cJSON *wrk_pile_params(const wrk_job *job)
{
  /* The engine's own canonical key text names every field that changes the pile
   * (builder numerics and versions included); the JSON wraps it with the worker's view. */
  eng_pile_params pp;
  wrk_pile_engine_params(job, &pp);
  char text[4096];
  eng_pile_key(&pp, text, sizeof text);
  cJSON *o = cJSON_CreateObject();
  cJSON_AddStringToObject(o, "engine_key", text);
  cJSON_AddStringToObject(o, "packing", job->body.packing == WRK_PACK_HCP ? "hcp" : "rcp");
  cJSON_AddNumberToObject(o, "particle_radius_m", job->body.particle_radius);
  cJSON_AddNumberToObject(o, "radius_m", job->body.radius);
  cJSON_AddNumberToObject(o, "seed", (double)job->body.seed);
  return o;
}

int wrk_pile_key(const wrk_job *job, char key[33])
{
  cJSON *o = wrk_pile_params(job);
  int r = o ? wrk_canon_hash(o, key) : -1;
  cJSON_Delete(o);
  return r;
}

static const char *const pnames[9] = {"x", "y", "z", "vx", "vy", "vz", "wx", "wy", "wz"};

static void parrays(const eng_particles *p, double *a[9])
{
  double *t[9] = {p->x, p->y, p->z, p->vx, p->vy, p->vz, p->wx, p->wy, p->wz};
  memcpy(a, t, sizeof t);
}

/* Checksum over the stored arrays: a torn or bit-rotted cache file is rebuilt. */
static void pile_sum(const eng_particles *p, char out[33])
{
  XXH3_state_t *st = XXH3_createState();
  XXH3_128bits_reset(st);
  double *a[9];
  parrays(p, a);
  for (int k = 0; k < 9; k++) XXH3_128bits_update(st, a[k], p->n * sizeof(double));
  XXH3_128bits_update(st, p->m, p->n * sizeof(double));
  XXH3_128bits_update(st, p->s, p->n * sizeof(double));
  XXH3_128bits_update(st, p->id, p->n * sizeof(uint64_t));
  XXH128_canonical_t cs;
  XXH128_canonicalFromHash(&cs, XXH3_128bits_digest(st));
  XXH3_freeState(st);
  for (size_t i = 0; i < sizeof cs.digest; i++) snprintf(out + 2 * i, 3, "%02x", cs.digest[i]);
}

int wrk_pile_load(const char *dir, const char *key, eng_particles *p, char *err, size_t errlen)
{
  char path[4200];
  snprintf(path, sizeof path, "%s/%s.h5", dir, key);
  memset(p, 0, sizeof *p);
  if (access(path, F_OK) != 0) return 0;
  wrk_h5_quiet();
  hid_t f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) {
    snprintf(err, errlen, "%s: unreadable HDF5 file", path);
    return -1;
  }
  int64_t n = -1;
  char *sum = wrk_h5_attr_read_str(f, "checksum");
  int r = (wrk_h5_attr_read_i64(f, "n", &n) != 0 || n < 1 || !sum) ? -1 : 0;
  if (r == 0 && eng_particles_alloc(p, (size_t)n, err, errlen) != ENG_OK) r = -1;
  double *a[9];
  if (r == 0) parrays(p, a);
  for (int k = 0; k < 9 && r == 0; k++)
    r = wrk_h5_read(f, pnames[k], H5T_NATIVE_DOUBLE, a[k], (size_t)n, 1);
  if (r == 0) r = wrk_h5_read(f, "m", H5T_NATIVE_DOUBLE, p->m, (size_t)n, 1);
  if (r == 0) r = wrk_h5_read(f, "s", H5T_NATIVE_DOUBLE, p->s, (size_t)n, 1);
  if (r == 0) r = wrk_h5_read(f, "id", H5T_NATIVE_UINT64, p->id, (size_t)n, 1);
  H5Fclose(f);
  char want[33];
  if (r == 0) {
    pile_sum(p, want);
    if (strcmp(want, sum) != 0) r = -1;
  }
  free(sum);
  if (r) {
    eng_particles_free(p);
    snprintf(err, errlen, "%s: incomplete or corrupted cache file", path);
    return -1;
  }
  return 1;
}

int wrk_pile_store(const char *dir, const char *key, const char *params_json,
                   const eng_particles *p, char *err, size_t errlen)
{
  char path[4200], tmp[4300];
  snprintf(path, sizeof path, "%s/%s.h5", dir, key);
  /* the pid keeps two workers that build the same pile from sharing a temporary file */
  snprintf(tmp, sizeof tmp, "%s.%ld.tmp", path, (long)getpid());
  if (wrk_mkdirs(dir) != 0) {
    snprintf(err, errlen, "%s: cannot create the directory", dir);
    return -1;
  }
  wrk_h5_quiet();
  hid_t f = H5Fcreate(tmp, H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  int r = f < 0 ? -1 : 0;
  if (r == 0) {
    double *a[9];
    parrays(p, a);
    for (int k = 0; k < 9 && r == 0; k++)
      r = wrk_h5_write(f, pnames[k], H5T_NATIVE_DOUBLE, a[k], p->n, 1, 0, NULL);
    char sum[33];
    pile_sum(p, sum);
    r |= wrk_h5_write(f, "m", H5T_NATIVE_DOUBLE, p->m, p->n, 1, 0, "kg") |
         wrk_h5_write(f, "s", H5T_NATIVE_DOUBLE, p->s, p->n, 1, 0, "m") |
         wrk_h5_write(f, "id", H5T_NATIVE_UINT64, p->id, p->n, 1, 0, NULL) |
         wrk_h5_attr_i64(f, "n", (int64_t)p->n) | wrk_h5_attr_str(f, "key", key) |
         wrk_h5_attr_str(f, "params", params_json) | wrk_h5_attr_str(f, "version", RUBBLE_VERSION) |
         wrk_h5_attr_str(f, "checksum", sum);
    if (H5Fclose(f) < 0) r = -1;
  }
  if (r == 0 && (wrk_fsync_path(tmp) != 0 || rename(tmp, path) != 0)) r = -1;
  if (r) {
    remove(tmp);
    snprintf(err, errlen, "%s: cannot write the pile cache file", path);
    return -1;
  }
  wrk_fsync_path(dir);
  return 0;
}

int wrk_health_key(const char *pile_key, const eng_config *cfg, long nsteps, char key[33])
{
  const eng_material *m = &cfg->mat;
  char text[1024];
  snprintf(
      text, sizeof text,
      "health v1 pile %s pile v%s phys v%s steps %ld h %a G %a theta %a gravity %d K %d "
      "skin %a sort %d v_max %a k_n %a k_s %a eps_n %a eps_s %a mu_s %a mu_r %a mu_t %a beta %a",
      pile_key, ENG_PILE_VERSION, ENG_PHYSICS_VERSION, nsteps, cfg->h, cfg->G, cfg->theta,
      (int)cfg->gravity, cfg->grav_every, cfg->skin, cfg->sort_every, cfg->v_max, m->k_n, m->k_s,
      m->eps_n, m->eps_s, m->mu_s, m->mu_r, m->mu_t, m->beta);
  wrk_hash128_hex(text, strlen(text), key);
  return 0;
}

static void health_path(char *path, size_t len, const char *dir, const char *pile_key,
                        const char *key)
{
  snprintf(path, len, "%s/%s.health-%s.json", dir, pile_key, key);
}

static double num_or_nan(const cJSON *o, const char *k)
{
  const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, k);
  return cJSON_IsNumber(v) ? v->valuedouble : NAN;
}

int wrk_health_load(const char *dir, const char *pile_key, const char *key, wrk_pile_info *info)
{
  char path[4300];
  health_path(path, sizeof path, dir, pile_key, key);
  char *text = wrk_read_text(path);
  if (!text) return 0;
  cJSON *o = cJSON_Parse(text);
  free(text);
  const cJSON *k = cJSON_GetObjectItemCaseSensitive(o, "key");
  const cJSON *st = cJSON_GetObjectItemCaseSensitive(o, "n_steps");
  int ok = cJSON_IsString(k) && strcmp(k->valuestring, key) == 0 && cJSON_IsNumber(st) &&
           st->valuedouble >= 1;
  if (ok) {
    info->energy_err = num_or_nan(o, "energy_err");
    info->angmom_err = num_or_nan(o, "angmom_err");
    info->energy_dissipated_frac = num_or_nan(o, "energy_dissipated_frac");
    info->health_steps = (long)st->valuedouble;
  }
  cJSON_Delete(o);
  return ok;
}

int wrk_health_store(const char *dir, const char *pile_key, const char *key,
                     const wrk_pile_info *info, char *err, size_t errlen)
{
  char path[4300], tmp[4400];
  health_path(path, sizeof path, dir, pile_key, key);
  snprintf(tmp, sizeof tmp, "%s.%ld.tmp", path, (long)getpid());
  cJSON *o = cJSON_CreateObject();
  cJSON_AddStringToObject(o, "key", key);
  cJSON_AddStringToObject(o, "pile_key", pile_key);
  cJSON_AddNumberToObject(o, "n_steps", (double)info->health_steps);
  /* cJSON prints NaN as null, and finite doubles so that they read back to the same bits */
  cJSON_AddNumberToObject(o, "energy_err", info->energy_err);
  cJSON_AddNumberToObject(o, "angmom_err", info->angmom_err);
  cJSON_AddNumberToObject(o, "energy_dissipated_frac", info->energy_dissipated_frac);
  char *text = cJSON_PrintUnformatted(o);
  cJSON_Delete(o);
  FILE *f = text && wrk_mkdirs(dir) == 0 ? fopen(tmp, "w") : NULL;
  int bad = !f || fputs(text, f) < 0;
  if (f && fclose(f) != 0) bad = 1;
  free(text);
  if (!bad && (wrk_fsync_path(tmp) != 0 || rename(tmp, path) != 0)) bad = 1;
  if (bad) {
    remove(tmp);
    snprintf(err, errlen, "%s: cannot write the health cache file", path);
    return -1;
  }
  return 0;
}
