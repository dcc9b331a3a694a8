/* Checkpoint/restore (eng_sim.h): a sim restored at a sync point from the exported
 * particles (forces included), time, step count and contact records continues bit for
 * bit like the uninterrupted one. The records travel in id frame, so the restored sim
 * may be a fresh one created from the initial particles. Also: a restore at a step that
 * is not a sync point is refused, and so are records naming unknown ids. */
#include "scene.h"

static void copy_particles(eng_particles *dst, const eng_particles *src)
{
  tc_alloc(dst, src->n);
  size_t n = src->n, b = n * sizeof(double);
  memcpy(dst->x, src->x, b);
  memcpy(dst->y, src->y, b);
  memcpy(dst->z, src->z, b);
  memcpy(dst->vx, src->vx, b);
  memcpy(dst->vy, src->vy, b);
  memcpy(dst->vz, src->vz, b);
  memcpy(dst->wx, src->wx, b);
  memcpy(dst->wy, src->wy, b);
  memcpy(dst->wz, src->wz, b);
  memcpy(dst->fx, src->fx, b);
  memcpy(dst->fy, src->fy, b);
  memcpy(dst->fz, src->fz, b);
  memcpy(dst->tx, src->tx, b);
  memcpy(dst->ty, src->ty, b);
  memcpy(dst->tz, src->tz, b);
  memcpy(dst->m, src->m, b);
  memcpy(dst->s, src->s, b);
  memcpy(dst->fixed, src->fixed, n);
  memcpy(dst->id, src->id, n * sizeof *src->id);
}

int main(void)
{
  check_traps();
  eng_particles p;
  eng_config cfg;
  scene_pile(&p, &cfg, 6, 4, 0.02);
  eng_sim *a = tc_new(&cfg, &p), *b = tc_new(&cfg, &p);
  long sync = eng_sim_sync_interval(a);
  check(sync == 50, "sync interval = sort_every (%ld)", sync);
  tc_run(a, 6 * sync);
  tc_run(b, 3 * sync);
  check(eng_sim_at_sync(b), "at a sync point after 3 intervals");
  /* checkpoint b */
  eng_particles ck;
  copy_particles(&ck, eng_sim_particles(b));
  const eng_contact_rec *r;
  size_t nr = eng_sim_contacts(b, &r);
  eng_contact_rec *recs = malloc(nr * sizeof *recs);
  memcpy(recs, r, nr * sizeof *recs);
  double t = eng_sim_time(b);
  long step = eng_sim_step_count(b);
  check(nr > 50, "checkpoint holds contact history (%zu records)", nr);
  eng_sim_free(b);

  char err[256];
  eng_sim *c = tc_new(&cfg, &p);
  eng_status st = eng_sim_restore(c, &ck, t, step + 1, recs, nr, err, sizeof err);
  check(st == ENG_ERR_STATE, "restore off a sync point refused: %s", err);
  eng_contact_rec bad = recs[0];
  bad.id_b = 999999;
  st = eng_sim_restore(c, &ck, t, step, &bad, 1, err, sizeof err);
  check(st == ENG_ERR_STATE, "record with an unknown id refused: %s", err);
  st = eng_sim_restore(c, &ck, t, step, recs, nr, err, sizeof err);
  check(st == ENG_OK, "restore at the sync point");
  tc_run(c, 3 * sync);
  check(eng_sim_step_count(c) == eng_sim_step_count(a) && eng_sim_time(c) == eng_sim_time(a),
        "same step count and time");
  check(scene_same(eng_sim_particles(a), eng_sim_particles(c)),
        "restored run is bit-identical to the uninterrupted one");
  eng_sim_free(a);
  eng_sim_free(c);
  free(recs);
  eng_particles_free(&ck);
  eng_particles_free(&p);
  return check_done();
}
