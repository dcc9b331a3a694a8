/* The scene: pile -> encounter -> outcome (docs/design.md section 4). */
#define _GNU_SOURCE
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>
#include "canon.h"
#include "checkpoint.h"
#include "h5util.h"
#include "pile.h"
#include "bound.h"
#include "replay.h"
#include "result.h"
#include "scene.h"
#include "series.h"
#include "snapshot.h"

double wrk_now(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* CPU time of the whole worker process (all its threads), s. */
static double cpu_now(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

enum { STOP_NONE = 0, STOP_CHECKPOINT, STOP_TERM, STOP_EOF, STOP_WALL };

typedef struct run {
  const wrk_job *job;
  wrk_ctx *ctx;
  eng_sim *sim;
  eng_encounter enc;
  char dir[4096];
  char *resolved; /* resolved job JSON text */
  wrk_pile_info pile;
  int health_hit; /* the health check came from the cache */
  long total_steps;
  double t_end;                  /* the run's end, t_peri + end_after_periapse, s */
  long snap_every, series_every; /* in steps; 0 = off */
  int64_t next_snap;             /* index */
  int64_t next_snap_step, next_series_step;
  int64_t series_rows;
  long bound_every; /* series rows between bound-particle records (worker/bound.h) */
  double max_overlap;
  double wall0, wall_before; /* this attempt's start; wall spent in earlier attempts */
  double cpu0, cpu_before;   /* the same for the process's CPU time */
  double last_beat, last_poll, last_ckpt;
  long step0;
  double skipped_here; /* steps jumped by skips in this attempt (not integrated) */
  double last_frac;    /* the last fraction reported: never decreases */
  struct {
    char name[32];
    int index;
    double fraction;
  } stage;           /* pile build, reported */
  int stop;          /* STOP_* requested by the callback */
  long resumed_from; /* step, or -1 */
  /* skips (docs/design.md 3.7, eng_skip.h); their state travels in the checkpoint */
  int approach_pending; /* rigid approach still to be tried (before the first step) */
  struct {
    double skipped, t_switch;
  } approach;        /* steps skipped, switch time (s) */
  int settle_on;     /* run.end = "settled" */
  eng_settle settle; /* the settled-end tracker */
  int settled;       /* the tracker said SETTLED */
  int depart_on;     /* numerics.departure_f > 0 (and series rows to test it on) */
  struct {
    double pending, done, skipped, t_switch, retry_at;
  } depart;  /* rigid departure: due at the
                            * next sync point, done; steps skipped, switch time (s); not
                            * tested again before retry_at (s: two clumps meet then) */
  double m0; /* initial mass, kg */
  /* body.perturb_at = "tide": perturb_m is added at step perturb_step (t perturb_t, at
   * distance perturb_d) while perturb_pending; step -1 when it is never applied */
  int perturb_pending;
  long perturb_step;
  double perturb_t, perturb_d;
  eng_shape prog; /* the settled progenitor's shape and spin before the encounter */
  int prog_ok;
} run;

/* What the worker does after an error line of this kind. */
int wrk_scene_threads(int requested)
{
  const char *cap = getenv("RUBBLE_THREADS_MAX");
  long c = cap ? strtol(cap, NULL, 10) : 0;
  if (c >= 1 && c < requested) return (int)c;
  return requested >= 1 ? requested : 1;
}

static wrk_job_rc job_rc(wrk_err kind)
{
  switch (kind) {
  case WRK_ERR_IO: return WRK_JOB_IO;
  case WRK_ERR_INTERNAL: return WRK_JOB_INTERNAL;
  case WRK_ERR_TIMEOUT: return WRK_JOB_TIMEOUT;
  case WRK_ERR_STOPPED: return WRK_JOB_STOPPED;
  case WRK_ERR_BAD_INPUT:
  case WRK_ERR_NUMERICAL:
  case WRK_ERR_PHYSICAL: return WRK_JOB_FAILED;
  }
  return WRK_JOB_INTERNAL;
}

static double wall_used(const run *r) { return r->wall_before + wrk_now() - r->wall0; }
static double cpu_used(const run *r) { return r->cpu_before + cpu_now() - r->cpu0; }

/* A heartbeat. fraction: steps of the clock (skipped ones too) over the run's total,
 * never decreasing. eta_s: the steps still to the cap at the measured rate of integrated
 * steps (skipped ones excluded); eta_kind says what it is worth: "cap" when the settled
 * end or the departure skip may end the run sooner (an upper bound: which phases lie
 * ahead is not known), "end" when the run ends there, "unknown" before a rate exists. */
static void beat(run *r, double now)
{
  long step = eng_sim_step_count(r->sim);
  double frac = r->total_steps > 0 ? (double)step / (double)r->total_steps : 1;
  if (frac < r->last_frac) frac = r->last_frac;
  r->last_frac = frac;
  double done = (double)(step - r->step0) - r->skipped_here;
  double rate = now > r->wall0 ? done / (now - r->wall0) : 0;
  double eta = rate > 0 ? (double)(r->total_steps - step) / rate : 0;
  int may_cut = (r->settle_on || r->depart_on) && !r->depart.done;
  wrk_proto_progress(r->job->id, eng_sim_time(r->sim), step, frac, eta,
                     !(rate > 0) ? "unknown"
                     : may_cut   ? "cap"
                                 : "end");
  r->last_beat = now;
}

/* Samples the stop requests every 50 ms: SIGTERM, EOF on stdin, max_wall, a due
 * checkpoint (the strongest wins). */
static void poll_stop(run *r, double now)
{
  if (now - r->last_poll < 0.05) return;
  r->last_poll = now;
  int want = STOP_NONE;
  if (*r->ctx->term)
    want = STOP_TERM;
  else if (r->ctx->in && wrk_input_poll(r->ctx->in))
    want = STOP_EOF;
  else if (r->job->run.max_wall > 0 && now - r->wall0 >= r->job->run.max_wall)
    want = STOP_WALL;
  else if (r->job->run.checkpoint_every > 0 && now - r->last_ckpt >= r->job->run.checkpoint_every)
    want = STOP_CHECKPOINT;
  if (want > r->stop) r->stop = want;
}

/* Called after every step: heartbeats, and stops at a sync point when a checkpoint is
 * due or the worker must go (SIGTERM, EOF on stdin, max_wall). */
static int on_step(const eng_sim *sim, void *user)
{
  (void)sim;
  run *r = user;
  double now = wrk_now();
  if (now - r->last_beat >= r->ctx->heartbeat) beat(r, now);
  poll_stop(r, now);
  return r->stop != STOP_NONE && eng_sim_at_sync(r->sim);
}

/* Polled inside the skips and the health check (eng_poll_fn, wrk_poll_fn): heartbeats,
 * and a stop for SIGTERM, EOF or max_wall; a due checkpoint waits for the end. */
static int on_skip(double fraction, void *user)
{
  (void)fraction;
  run *r = user;
  double now = wrk_now();
  if (now - r->last_beat >= r->ctx->heartbeat) beat(r, now);
  poll_stop(r, now);
  return r->stop > STOP_CHECKPOINT;
}

static int on_health(void *user) { return on_skip(0, user); }

/* Heartbeats and stop requests while the pile is being built (before the sim exists). */
static int on_pile(const char *stage, double fraction, void *user)
{
  run *r = user;
  double now = wrk_now();
  /* (stage_index, stage_fraction) never decreases: a new stage, or a new pass of one
   * (a fraction that falls back), is counted and starts its own fraction */
  if (strcmp(stage, r->stage.name) != 0 || fraction < r->stage.fraction) {
    snprintf(r->stage.name, sizeof r->stage.name, "%s", stage);
    r->stage.index++;
    r->stage.fraction = 0;
  }
  if (fraction > r->stage.fraction) r->stage.fraction = fraction;
  if (now - r->last_beat >= r->ctx->heartbeat) {
    cJSON *o = cJSON_CreateObject();
    cJSON_AddStringToObject(o, "type", "progress");
    cJSON_AddStringToObject(o, "job", r->job->id);
    cJSON_AddNumberToObject(o, "t", 0);
    cJSON_AddNumberToObject(o, "step", 0);
    cJSON_AddNumberToObject(o, "fraction", 0);
    cJSON_AddNumberToObject(o, "eta_s", 0);
    cJSON_AddStringToObject(o, "eta_kind", "unknown");
    cJSON_AddStringToObject(o, "phase", "pile");
    cJSON_AddStringToObject(o, "stage", stage);
    cJSON_AddNumberToObject(o, "stage_index", r->stage.index);
    cJSON_AddNumberToObject(o, "stage_fraction", r->stage.fraction);
    wrk_proto_emit(o);
    cJSON_Delete(o);
    r->last_beat = now;
  }
  if (now - r->last_poll < 0.05) return *r->ctx->term; /* called every step: poll stdin at 20 Hz */
  r->last_poll = now;
  return *r->ctx->term || (r->ctx->in && wrk_input_poll(r->ctx->in));
}

static int write_checkpoint(run *r, char *err, size_t errlen)
{
  wrk_ckpt c;
  memset(&c, 0, sizeof c);
  const eng_particles *p = eng_sim_particles(r->sim);
  c.p = *p; /* borrowed: not freed below */
  c.step = eng_sim_step_count(r->sim);
  c.time = eng_sim_time(r->sim);
  c.job = r->job->canonical;
  c.pile_key = r->pile.key;
  c.next_snap = r->next_snap;
  c.next_snap_step = r->next_snap_step;
  c.next_series_step = r->next_series_step;
  c.series_rows = r->series_rows;
  c.max_overlap = fmax(r->max_overlap, eng_sim_max_overlap(r->sim));
  c.wall_used = wall_used(r);
  c.cpu_used = cpu_used(r);
  const eng_contact_rec *recs;
  size_t nrec = eng_sim_contacts(r->sim, &recs);
  uint64_t rec_size = sizeof *recs; /* so that a resume can tell another record layout */
  int rc = wrk_ckpt_add_blob(&c, "contacts", recs, nrec * sizeof *recs) |
           wrk_ckpt_add_blob(&c, "approach", &r->approach, sizeof r->approach) |
           wrk_ckpt_add_blob(&c, "settle", &r->settle, sizeof r->settle) |
           wrk_ckpt_add_blob(&c, "departure", &r->depart, sizeof r->depart) |
           wrk_ckpt_add_blob(&c, "contact_rec_size", &rec_size, sizeof rec_size);
  char path[4200];
  snprintf(path, sizeof path, "%s/checkpoint.h5", r->dir);
  if (rc == 0)
    rc = wrk_ckpt_write(path, &c, err, errlen);
  else
    snprintf(err, errlen, "checkpoint: out of memory for %zu contacts", nrec);
  for (size_t b = 0; b < c.nblobs; b++) free(c.blob[b].data);
  r->last_ckpt = wrk_now();
  if (rc == 0)
    fprintf(stderr, "rubble-worker: job %s: checkpoint at step %ld (t = %.6g s)\n", r->job->id,
            c.step, c.time);
  return rc;
}

/* The checkpoint's blocks are those this build writes, each of this build's size: a
 * resume never mixes fresh state into restored state. Sets why otherwise. */
static void ckpt_layout_check(const run *r, const wrk_ckpt *c, char *why, size_t len)
{
  static const char *const names[] = {"approach", "contact_rec_size", "contacts", "departure",
                                      "settle"};
  const size_t sizes[] = {sizeof r->approach, sizeof(uint64_t), 0, sizeof r->depart,
                          sizeof r->settle};
  if (c->nblobs != sizeof names / sizeof names[0]) {
    snprintf(why, len, "checkpoint of another layout (%zu engine blocks, this build writes %zu)",
             c->nblobs, sizeof names / sizeof names[0]);
    return;
  }
  for (size_t k = 0; k < sizeof names / sizeof names[0]; k++) {
    const wrk_blob *b = wrk_ckpt_blob(c, names[k]);
    size_t want = sizes[k];
    int ok = b && (want ? b->size == want : b->size % sizeof(eng_contact_rec) == 0);
    if (!ok) {
      if (!b)
        snprintf(why, len, "checkpoint of another layout (no block %s)", names[k]);
      else
        snprintf(why, len,
                 "checkpoint of another layout (block %s is %zu bytes, this build's %s %zu)",
                 names[k], b->size, want ? "is" : "is a multiple of",
                 want ? want : sizeof(eng_contact_rec));
      return;
    }
  }
  uint64_t rec;
  memcpy(&rec, wrk_ckpt_blob(c, "contact_rec_size")->data, sizeof rec);
  if (rec != sizeof(eng_contact_rec))
    snprintf(why, len,
             "checkpoint of another layout (contact records of %llu bytes, this build's are %zu)",
             (unsigned long long)rec, sizeof(eng_contact_rec));
}

/* A fresh start in a directory that may hold an earlier attempt's files: its series rows
 * and snapshots go, so that nothing of it mixes into this run. */
static void start_over(run *r)
{
  char path[4200];
  snprintf(path, sizeof path, "%s/series.h5", r->dir);
  remove(path);
  snprintf(path, sizeof path, "%s/bound.rows", r->dir);
  remove(path);
  for (int k = 0;; k++) {
    snprintf(path, sizeof path, "%s/snap_%04d.h5", r->dir, k);
    if (remove(path) != 0) break;
    snprintf(path, sizeof path, "%s/snap_%04d.xmf", r->dir, k);
    remove(path);
  }
}

/* Restores the sim from dir/checkpoint.h5 (or .prev) when it belongs to this job and
 * this build; otherwise the job starts over (start_over). */
static void try_resume(run *r)
{
  char path[4200], note[1600];
  snprintf(path, sizeof path, "%s/checkpoint.h5", r->dir);
  wrk_ckpt c;
  int which = wrk_ckpt_load(path, &c, note, sizeof note);
  if (which < 0) {
    if (strstr(note, "no checkpoint") == NULL)
      fprintf(stderr, "rubble-worker: job %s: %s\n", r->job->id, note);
    start_over(r);
    return;
  }
  char why[600] = "";
  if (strcmp(c.job, r->job->canonical) != 0 || strcmp(c.pile_key, r->pile.key) != 0)
    snprintf(why, sizeof why, "the checkpoint in %.300s belongs to another job", r->dir);
  else if (strcmp(c.build_id, RUBBLE_BUILD_ID) != 0)
    snprintf(why, sizeof why, "checkpoint of build %.100s, this is build %s",
             c.build_id[0] ? c.build_id : "(unknown)", RUBBLE_BUILD_ID);
  else if (strcmp(c.physics, ENG_PHYSICS_VERSION) != 0)
    snprintf(why, sizeof why, "checkpoint of physics version %.40s, this is physics version %s",
             c.physics[0] ? c.physics : "(unknown)", ENG_PHYSICS_VERSION);
  else
    ckpt_layout_check(r, &c, why, sizeof why);
  const wrk_blob *b = wrk_ckpt_blob(&c, "contacts");
  char err[512];
  eng_status st = why[0] ? ENG_ERR_STATE
                         : eng_sim_restore(r->sim, &c.p, c.time, c.step, b->data,
                                           b->size / sizeof(eng_contact_rec), err, sizeof err);
  if (!why[0] && st != ENG_OK)
    snprintf(why, sizeof why, "cannot restore the checkpoint (%.500s)", err);
  if (why[0]) {
    fprintf(stderr, "rubble-worker: job %s: %s: starting the job over\n", r->job->id, why);
    wrk_ckpt_free(&c);
    start_over(r);
    return;
  }
  fprintf(stderr, "rubble-worker: job %s: %s\n", r->job->id, note);
  memcpy(&r->approach, wrk_ckpt_blob(&c, "approach")->data, sizeof r->approach);
  memcpy(&r->settle, wrk_ckpt_blob(&c, "settle")->data, sizeof r->settle);
  memcpy(&r->depart, wrk_ckpt_blob(&c, "departure")->data, sizeof r->depart);
  r->approach_pending = 0; /* the skip happens before the first step, never after a checkpoint */
  /* a checkpoint at perturb_step is written after the displacement (tide_perturb) */
  r->perturb_pending = r->perturb_pending && c.step < r->perturb_step;
  r->next_snap = c.next_snap;
  r->next_snap_step = c.next_snap_step;
  r->next_series_step = c.next_series_step;
  r->series_rows = c.series_rows;
  r->max_overlap = c.max_overlap;
  r->wall_before = c.wall_used;
  r->cpu_before = c.cpu_used;
  r->resumed_from = c.step;
  wrk_ckpt_free(&c);
  snprintf(path, sizeof path, "%s/series.h5", r->dir);
  if (wrk_series_truncate(path, (long)r->series_rows, err, sizeof err) != 0)
    fprintf(stderr, "rubble-worker: job %s: %s\n", r->job->id, err);
  snprintf(path, sizeof path, "%s/bound.rows", r->dir);
  if (wrk_bound_truncate(path, (long)r->series_rows, err, sizeof err) != 0)
    fprintf(stderr, "rubble-worker: job %s: %s\n", r->job->id, err);
}

/* Clump label per particle (0 = largest remnant), or NULL when the analysis failed. */
static int64_t *clump_labels(const eng_particles *p, eng_clumps *cl)
{
  int64_t *lab = malloc((p->n ? p->n : 1) * sizeof *lab);
  if (!lab) return NULL;
  for (size_t i = 0; i < p->n; i++) lab[i] = (int64_t)cl->label[i];
  return lab;
}

static int snapshot(run *r, const int64_t *labels, char *err, size_t errlen)
{
  const eng_particles *p = eng_sim_particles(r->sim);
  double R[3];
  double t = eng_sim_time(r->sim);
  eng_orbit_state(&r->enc.orbit, t, R, NULL);
  wrk_snapinfo info = {.time = t,
                       .step = eng_sim_step_count(r->sim),
                       .planet_pos = {-R[0], -R[1], -R[2]},
                       .job_json = r->job->canonical,
                       .resolved_json = r->resolved};
  int64_t *own = NULL;
  eng_clumps cl;
  if (!labels && eng_clumps_find(p, ENG_FOF_LINK, &cl, NULL, 0) == ENG_OK) {
    labels = own = clump_labels(p, &cl);
    eng_clumps_free(&cl);
  }
  char path[4200];
  int k = (int)r->next_snap;
  snprintf(path, sizeof path, "%s/snap_%04d.h5", r->dir, k);
  int rc = wrk_snapshot_write(path, p, labels, &info, err, errlen);
  free(own);
  if (rc == 0) rc = wrk_xdmf_snapshot(r->dir, k, p->n, t, err, errlen);
  if (rc == 0) rc = wrk_xdmf_series(r->dir, k + 1, err, errlen);
  if (rc == 0) r->next_snap++;
  return rc;
}

/* The departure skip's test at a series row (eng_skip.h, 3): past periapse, the tide on
 * the LR below departure_f of its surface gravity, the LR quiet (eng_settle_quiet) and
 * no two clumps able to meet before the end; when two would, not tested again before
 * they do (the paths it integrates cost O(clumps^2) a step). */
static int departure_due(run *r, const eng_particles *p, const eng_clumps *cl, double d, double G)
{
  double t = eng_sim_time(r->sim);
  if (t <= r->enc.t_to_peri || t < r->depart.retry_at || !eng_settle_quiet(&r->settle)) return 0;
  eng_clump_body lr;
  eng_clump_state(p, cl, 0, &lr);
  double chi = eng_approach_ratio(r->job->enc.planet.mass, lr.mass, lr.radius, d);
  if (!(chi < r->job->num.departure_f)) return 0;
  eng_depart_block why;
  if (eng_depart_clear(p, cl, G, &r->enc.orbit, t, r->t_end, &why)) return 1;
  r->depart.retry_at = why.t;
  return 0;
}

/* The bound-particle record of the row just appended: every bound_every-th and the last
 * (the final state's, `last`), about the largest clump's centre of mass. */
static int bound_record(run *r, const eng_particles *p, const eng_shape *sh, int last, char *err,
                        size_t errlen)
{
  int64_t row = r->series_rows - 1;
  if (!last && row % r->bound_every != 0) return 0;
  double ref[6] = {sh->com[0], sh->com[1], sh->com[2], sh->vel[0], sh->vel[1], sh->vel[2]};
  char path[4200];
  snprintf(path, sizeof path, "%s/bound.rows", r->dir);
  return wrk_bound_append(path, p, ref, row, err, errlen);
}

static int series_row(run *r, int last, char *err, size_t errlen)
{
  const eng_particles *p = eng_sim_particles(r->sim);
  eng_analysis_params ap;
  eng_analysis_default(&ap);
  eng_clumps cl;
  eng_shape sh;
  if (eng_clumps_find(p, ap.link, &cl, err, errlen) != ENG_OK) return -1;
  size_t n0 = cl.start[1] - cl.start[0];
  eng_status st = eng_shape_compute(p, cl.member + cl.start[0], n0, &ap, &sh, err, errlen);
  double ke_int = st == ENG_OK ? eng_settle_internal_ke(p, cl.member + cl.start[0], n0, &sh) : 0;
  double kin = 0;
  for (size_t q = cl.start[0]; st == ENG_OK && q < cl.start[1]; q++) {
    size_t i = cl.member[q];
    double ux = p->vx[i] - sh.vel[0], uy = p->vy[i] - sh.vel[1], uz = p->vz[i] - sh.vel[2];
    double w2 = p->wx[i] * p->wx[i] + p->wy[i] * p->wy[i] + p->wz[i] * p->wz[i];
    kin += 0.5 * p->m[i] * (ux * ux + uy * uy + uz * uz) + 0.2 * p->m[i] * p->s[i] * p->s[i] * w2;
  }
  if (st != ENG_OK) {
    eng_clumps_free(&cl);
    return -1;
  }
  double R[3], t = eng_sim_time(r->sim);
  eng_orbit_state(&r->enc.orbit, t, R, NULL);
  double d = sqrt(pow(R[0] + sh.com[0], 2) + pow(R[1] + sh.com[1], 2) + pow(R[2] + sh.com[2], 2));
  wrk_series_row row = {t,         eng_sim_step_count(r->sim),
                        d,         sh.eps,
                        sh.alpha1, sh.alpha2,
                        sh.period, sh.omega_hat,
                        sh.mass,   (int64_t)sh.n,
                        kin};
  char path[4200];
  snprintf(path, sizeof path, "%s/series.h5", r->dir);
  int rc = wrk_series_append(path, &row, err, errlen);
  if (rc == 0) r->series_rows++;
  if (rc == 0) rc = bound_record(r, p, &sh, last, err, errlen);
  if (rc == 0 && (r->settle_on || r->depart_on) && !r->settled && !r->depart.done) {
    /* P_lr/P0, or P_lr in hours for a progenitor that did not spin; 0 when not spinning */
    double p0 = r->job->body.period > 0 ? r->job->body.period : 3600.0;
    eng_settle_sample x = {t, sh.mass / r->m0, sh.eps, isfinite(sh.period) ? sh.period / p0 : 0,
                           ke_int};
    eng_settle_verdict v;
    rc = eng_settle_feed(&r->settle, &x, &v, err, errlen) != ENG_OK ? -1 : 0;
    r->settled = r->settle_on && v == ENG_SETTLE_SETTLED;
    if (rc == 0 && !r->settled && r->depart_on && departure_due(r, p, &cl, d, ap.G))
      r->depart.pending = 1;
  }
  eng_clumps_free(&cl);
  return rc;
}

static cJSON *settings_json(const run *r)
{
  const eng_config *cfg = eng_sim_config(r->sim);
  cJSON *s = cJSON_CreateObject();
  cJSON_AddNumberToObject(s, "h_s", cfg->h);
  cJSON_AddNumberToObject(s, "t_contact_s", eng_contact_time(&cfg->mat, eng_sim_particles(r->sim)));
  cJSON_AddNumberToObject(s, "theta", cfg->theta);
  cJSON_AddStringToObject(s, "gravity",
                          cfg->gravity == ENG_GRAVITY_DIRECT ? "direct"
                          : cfg->gravity == ENG_GRAVITY_TREE ? "tree"
                                                             : "off");
  cJSON_AddNumberToObject(s, "gravity_every", cfg->grav_every);
  cJSON_AddNumberToObject(s, "skin_m", cfg->skin);
  cJSON_AddNumberToObject(s, "sync_interval", (double)eng_sim_sync_interval(r->sim));
  cJSON_AddStringToObject(s, "accuracy", wrk_accuracy_name(r->job->num.accuracy));
  cJSON *skips = cJSON_AddArrayToObject(s, "skips");
  if (r->approach.skipped > 0) cJSON_AddItemToArray(skips, cJSON_CreateString("approach_rigid"));
  if (r->settled) cJSON_AddItemToArray(skips, cJSON_CreateString("settled_end"));
  if (r->depart.skipped > 0) cJSON_AddItemToArray(skips, cJSON_CreateString("departure_rigid"));
  if (r->job->mat.mu_r == 0 && r->job->mat.mu_t == 0)
    cJSON_AddItemToArray(skips, cJSON_CreateString("rolling_twisting_off"));
  if (cfg->grav_every > 1) cJSON_AddItemToArray(skips, cJSON_CreateString("gravity_every_k"));
  cJSON_AddStringToObject(s, "end_criterion",
                          r->settled              ? "settled"
                          : r->depart.skipped > 0 ? "departure_rigid_to_cap"
                          : !r->settle_on         ? "fixed_time_after_periapse"
                                                  : "settled_not_reached_cap");
  cJSON_AddNumberToObject(s, "approach_skipped_steps", r->approach.skipped);
  if (r->approach.skipped > 0)
    cJSON_AddNumberToObject(s, "approach_t_switch_s", r->approach.t_switch);
  cJSON_AddNumberToObject(s, "departure_skipped_steps", r->depart.skipped);
  if (r->depart.skipped > 0) cJSON_AddNumberToObject(s, "departure_t_switch_s", r->depart.t_switch);
  cJSON *pt = cJSON_AddObjectToObject(s, "perturbation");
  cJSON_AddStringToObject(pt, "at", r->job->body.perturb_tide ? "tide" : "start");
  cJSON_AddNumberToObject(pt, "m", r->job->body.perturb_m);
  int applied = r->perturb_step >= 0 && !r->perturb_pending;
  cJSON_AddNumberToObject(pt, "step", applied ? (double)r->perturb_step : -1);
  cJSON_AddItemToObject(pt, "t_s", applied ? cJSON_CreateNumber(r->perturb_t) : cJSON_CreateNull());
  cJSON_AddItemToObject(pt, "distance_m",
                        applied ? cJSON_CreateNumber(r->perturb_d) : cJSON_CreateNull());
  cJSON_AddNumberToObject(s, "t_peri_s", r->enc.t_to_peri);
  cJSON_AddNumberToObject(s, "start_distance_m", r->enc.d0);
  cJSON_AddNumberToObject(s, "eccentricity", r->enc.orbit.e);
  cJSON_AddStringToObject(s, "pile_key", r->pile.key);
  cJSON_AddStringToObject(s, "pile_cache", r->pile.cache_hit ? "hit" : "miss");
  cJSON_AddStringToObject(s, "pile_builder", r->pile.builder);
  cJSON_AddNumberToObject(s, "resumed_from_step", (double)r->resumed_from);
  /* the job with every default filled in: what it ran with, for the outcomes view */
  cJSON_AddItemToObject(s, "resolved", cJSON_Parse(r->resolved));
  cJSON *hl = cJSON_AddObjectToObject(s, "health");
  cJSON_AddNumberToObject(hl, "n_steps", (double)r->pile.health_steps);
  cJSON_AddNumberToObject(hl, "t_s", (double)r->pile.health_steps * cfg->h);
  cJSON_AddStringToObject(hl, "cache", r->health_hit ? "hit" : "miss");
  if (isfinite(r->pile.energy_dissipated_frac))
    cJSON_AddNumberToObject(hl, "energy_dissipated_frac", r->pile.energy_dissipated_frac);
  else
    cJSON_AddNullToObject(hl, "energy_dissipated_frac");
  cJSON_AddStringToObject(s, "run_dir", r->dir);
  return s;
}

static int write_text(const char *path, const char *text)
{
  char tmp[4300];
  snprintf(tmp, sizeof tmp, "%s.tmp", path);
  FILE *f = fopen(tmp, "w");
  if (!f) return -1;
  int bad = fputs(text, f) < 0 || fputc('\n', f) < 0;
  if (fclose(f) != 0 || bad || rename(tmp, path) != 0) {
    remove(tmp);
    return -1;
  }
  return 0;
}

/* The bound particles' series (worker/bound.h) for the rows of series.h5, their columns
 * added to it; NULL when there is none. A failure costs only these columns (the result's
 * bound entries are then null), never the run. */
static wrk_bound_row *bound_series(run *r, const eng_particles *p, const eng_clumps *cl,
                                   const wrk_series_row *rows, long nrows)
{
  char path[4200], err[512];
  if (nrows <= 0 || !rows) return NULL;
  wrk_bound_row *b = calloc((size_t)nrows, sizeof *b);
  eng_analysis_params ap;
  eng_analysis_default(&ap);
  snprintf(path, sizeof path, "%s/bound.rows", r->dir);
  long got = b ? wrk_bound_series(path, p, cl, &ap, b, nrows, err, sizeof err) : -1;
  if (got > 0) {
    for (long i = 0; i < nrows; i++) {
      if (!b[i].have) continue;
      double R[3];
      eng_orbit_state(&r->enc.orbit, rows[i].time, R, NULL);
      b[i].distance = sqrt(pow(R[0] + b[i].com[0], 2) + pow(R[1] + b[i].com[1], 2) +
                           pow(R[2] + b[i].com[2], 2));
    }
    snprintf(path, sizeof path, "%s/series.h5", r->dir);
    if (wrk_series_write_bound(path, b, nrows, err, sizeof err) != 0) got = -1;
  }
  if (got <= 0) {
    if (got < 0)
      fprintf(stderr, "rubble-worker: job %s: the bound-particle series: %s\n", r->job->id, err);
    free(b);
    return NULL;
  }
  return b;
}

/* Analysis, final snapshot and the result line. */
static wrk_job_rc finish(run *r)
{
  char err[1024], path[4200];
  if (eng_sim_step_count(r->sim) <= 0 && r->total_steps > 0) {
    snprintf(err, sizeof err,
             "the run ended after 0 of %ld steps: no result (a run is never empty)",
             r->total_steps);
    wrk_proto_error(r->job->id, WRK_ERR_INTERNAL, err, NULL);
    return WRK_JOB_INTERNAL;
  }
  const eng_particles *p = eng_sim_particles(r->sim);
  eng_analysis_params ap;
  eng_analysis_default(&ap);
  ap.p0 = r->job->body.period;
  eng_outcome o;
  if (eng_outcome_compute(p, &ap, &o, err, sizeof err) != ENG_OK) {
    wrk_proto_error(r->job->id, WRK_ERR_NUMERICAL, err, NULL);
    return WRK_JOB_FAILED;
  }
  int64_t *lab = clump_labels(p, &o.clumps);
  int rc = snapshot(r, lab, err, sizeof err);
  free(lab);
  if (rc == 0 && r->series_every > 0) rc = series_row(r, 1, err, sizeof err);
  if (rc != 0) {
    eng_outcome_free(&o);
    wrk_proto_error(r->job->id, WRK_ERR_IO, err, NULL);
    return WRK_JOB_IO;
  }
  wrk_series_row *rows = NULL;
  snprintf(path, sizeof path, "%s/series.h5", r->dir);
  long nrows = r->series_every > 0 ? wrk_series_read(path, &rows) : 0;
  if (nrows < 0)
    fprintf(stderr, "rubble-worker: job %s: %s unreadable: the result carries no series\n",
            r->job->id, path);
  wrk_bound_row *brows = bound_series(r, p, &o.clumps, rows, nrows);
  wrk_run_stats st = {.t_end = eng_sim_time(r->sim),
                      .steps = eng_sim_step_count(r->sim),
                      .wall = wall_used(r),
                      .cpu = cpu_used(r),
                      .progenitor = r->prog_ok ? &r->prog : NULL,
                      .series = rows,
                      .n_series = nrows > 0 ? nrows : 0,
                      .bound = brows,
                      .bound_every = r->bound_every,
                      .energy_err = r->pile.energy_err,
                      .angmom_err = r->pile.angmom_err,
                      .max_overlap_frac = fmax(r->max_overlap, eng_sim_max_overlap(r->sim)),
                      .m0 = o.m0,
                      .n0 = p->n};
  wrk_state_hash(p, st.state_hash);
  cJSON *res = wrk_result_build(r->job->id, &o, &st, settings_json(r));
  eng_outcome_free(&o);
  free(rows);
  free(brows);
  snprintf(path, sizeof path, "%s/result.json", r->dir);
  char *text = cJSON_PrintUnformatted(res);
  if (!text || write_text(path, text) != 0)
    fprintf(stderr, "rubble-worker: %s: cannot write\n", path);
  free(text);
  wrk_proto_emit(res);
  cJSON_Delete(res);
  /* the job is done: its checkpoints and bound-particle records are no longer needed */
  snprintf(path, sizeof path, "%s/bound.rows", r->dir);
  remove(path);
  snprintf(path, sizeof path, "%s/checkpoint.h5", r->dir);
  remove(path);
  strcat(path, ".prev");
  remove(path);
  return WRK_JOB_OK;
}

static wrk_job_rc stopped(run *r)
{
  char err[1024];
  if (write_checkpoint(r, err, sizeof err) != 0) {
    wrk_proto_error(r->job->id, WRK_ERR_IO, err, NULL);
    return WRK_JOB_IO;
  }
  if (r->stop == STOP_WALL) {
    char msg[512];
    snprintf(msg, sizeof msg,
             "run.max_wall = %g s spent in this attempt at step %ld (t = %.6g s); checkpointed, "
             "sending the job again resumes",
             r->job->run.max_wall, eng_sim_step_count(r->sim), eng_sim_time(r->sim));
    wrk_proto_error(r->job->id, WRK_ERR_TIMEOUT, msg, NULL);
    return WRK_JOB_TIMEOUT;
  } else {
    fprintf(stderr, "rubble-worker: job %s: stopped by %s; checkpointed\n", r->job->id,
            r->stop == STOP_TERM ? "a signal" : "EOF on stdin");
  }
  return WRK_JOB_STOPPED;
}

/* A stop request before anything was integrated (the health check, the rigid approach):
 * no checkpoint, since none is needed: the job starts over when sent again (for
 * max_wall, an error line of kind timeout says so). */
static wrk_job_rc stopped_early(run *r, const char *during)
{
  if (r->stop == STOP_WALL) {
    char msg[512];
    snprintf(msg, sizeof msg,
             "run.max_wall = %g s spent during %s, before the first step: nothing to checkpoint, "
             "sending the job again starts it over",
             r->job->run.max_wall, during);
    wrk_proto_error(r->job->id, WRK_ERR_TIMEOUT, msg, NULL);
    return WRK_JOB_TIMEOUT;
  }
  fprintf(stderr, "rubble-worker: job %s: stopped by %s during %s (nothing to checkpoint)\n",
          r->job->id, r->stop == STOP_TERM ? "a signal" : "EOF on stdin", during);
  return WRK_JOB_STOPPED;
}

static wrk_job_rc engine_error(run *r, eng_status st, const char *err)
{
  char msg[1400];
  snprintf(msg, sizeof msg, "step %ld, t = %.9g s: %s: %s", eng_sim_step_count(r->sim),
           eng_sim_time(r->sim), eng_status_name(st), err);
  wrk_err kind = st == ENG_ERR_NUMERICAL                            ? WRK_ERR_NUMERICAL
                 : st == ENG_ERR_PHYSICAL                           ? WRK_ERR_PHYSICAL
                 : (st == ENG_ERR_CONFIG || st == ENG_ERR_TIMESTEP) ? WRK_ERR_BAD_INPUT
                                                                    : WRK_ERR_INTERNAL;
  /* the error line, plus where it happened as numbers (added fields "step", "t") */
  cJSON *o = cJSON_CreateObject();
  cJSON_AddStringToObject(o, "type", "error");
  cJSON_AddStringToObject(o, "job", r->job->id);
  cJSON_AddStringToObject(o, "kind", wrk_err_name(kind));
  cJSON_AddStringToObject(o, "message", msg);
  cJSON_AddNumberToObject(o, "step", (double)eng_sim_step_count(r->sim));
  cJSON_AddNumberToObject(o, "t", eng_sim_time(r->sim));
  wrk_proto_emit(o);
  cJSON_Delete(o);
  return job_rc(kind);
}

/* After a skip: the snapshots and series rows that fell inside the skipped interval are
 * not written. */
static void skip_events(run *r)
{
  long step = eng_sim_step_count(r->sim);
  while (r->snap_every > 0 && r->next_snap_step < step) r->next_snap_step += r->snap_every;
  while (r->series_every > 0 && r->next_series_step < step) r->next_series_step += r->series_every;
}

/* Rigid approach (eng_approach_skip_poll) from the start to the switch distance;
 * ENG_STOPPED when a stop request came during the rotation (the sim untouched). */
static eng_status approach(run *r, char *err, size_t errlen)
{
  const wrk_job *job = r->job;
  double mb, rb, t_sw;
  eng_body_size(eng_sim_particles(r->sim), &mb, &rb);
  double d_sw = eng_approach_switch_distance(job->enc.planet.mass, mb, rb, job->num.approach_f,
                                             job->num.approach_dlimit, job->enc.d_limit);
  if (!(d_sw > r->enc.orbit.q) || d_sw >= r->enc.d0) return ENG_OK; /* switch at once, or never */
  eng_status st = eng_approach_switch_time(&r->enc.orbit, d_sw, &t_sw, err, errlen);
  long k = 0;
  if (st == ENG_OK) st = eng_approach_skip_poll(r->sim, t_sw, on_skip, r, &k, err, errlen);
  if (st != ENG_OK) return st;
  r->approach.skipped = (double)k;
  r->skipped_here += (double)k;
  r->approach.t_switch = t_sw;
  skip_events(r);
  fprintf(stderr,
          "rubble-worker: job %s: approach as a rigid rotator to d = %.4g m (t = %.6g s): %ld "
          "steps skipped\n",
          job->id, d_sw, t_sw, k);
  return ENG_OK;
}

/* Rigid departure (eng_depart_skip_poll) from this sync point to the end; ENG_STOPPED
 * when a stop request came first (the sim untouched, the departure still pending). */
static eng_status departure(run *r, char *err, size_t errlen)
{
  double t_sw = eng_sim_time(r->sim);
  long k = 0;
  eng_status st = eng_depart_skip_poll(r->sim, r->t_end, on_skip, r, &k, err, errlen);
  if (st != ENG_OK) return st;
  r->depart.pending = 0;
  if (k == 0) return ENG_OK; /* two clumps would meet after all: tested again later */
  r->skipped_here += (double)k;
  r->depart.done = 1;
  r->depart.skipped = (double)k;
  r->depart.t_switch = t_sw;
  skip_events(r);
  fprintf(stderr,
          "rubble-worker: job %s: departure as rigid bodies from t = %.6g s: %ld steps skipped\n",
          r->job->id, t_sw, k);
  return ENG_OK;
}

/* body.perturb_at = "tide": the time the tide starts to act (schemas/job.schema.json,
 * body.perturb_at), the later of the orbit reaching 3 d_limit on the way in and the
 * approach skip's switch (the same switch time as approach() computes). */
static double tide_time(const run *r, const eng_particles *pile)
{
  const wrk_job *job = r->job;
  const eng_orbit *o = &r->enc.orbit;
  double t = r->enc.t0, ts, mb, rb, d3 = 3.0 * job->enc.d_limit;
  char e[256];
  if (d3 <= o->q)
    t = r->enc.t0 + r->enc.t_to_peri; /* never inside 3 d_limit: the closest approach */
  else if (d3 < r->enc.d0 && eng_approach_switch_time(o, d3, &ts, e, sizeof e) == ENG_OK)
    t = ts;
  if (job->num.approach_f > 0 || job->num.approach_dlimit > 0) {
    eng_body_size(pile, &mb, &rb);
    double d_sw = eng_approach_switch_distance(job->enc.planet.mass, mb, rb, job->num.approach_f,
                                               job->num.approach_dlimit, job->enc.d_limit);
    if (d_sw > o->q && d_sw < r->enc.d0 &&
        eng_approach_switch_time(o, d_sw, &ts, e, sizeof e) == ENG_OK && ts > t)
      t = ts;
  }
  return t;
}

/* Adds body.perturb_m to particle id 0's x when the run stands at perturb_step: called
 * right after the integration that reaches it (and after the approach skip, which may
 * land there), so that no checkpoint, snapshot or series row sees the step unperturbed.
 * The displaced state goes in through eng_sim_restore, the path a resume from the
 * checkpoint written next takes (held slow forces re-evaluated, lists rebuilt), so that
 * resumed == uninterrupted. */
static eng_status tide_perturb(run *r, char *err, size_t errlen)
{
  if (!r->perturb_pending || eng_sim_step_count(r->sim) != r->perturb_step) return ENG_OK;
  eng_particles q;
  eng_status st = eng_particles_copy(eng_sim_particles(r->sim), &q, err, errlen);
  if (st != ENG_OK) return st;
  for (size_t k = 0; k < q.n; k++)
    if (q.id[k] == 0) q.x[k] += r->job->body.perturb_m;
  const eng_contact_rec *rc;
  size_t nrec = eng_sim_contacts(r->sim, &rc);
  eng_contact_rec *recs = malloc((nrec ? nrec : 1) * sizeof *recs);
  if (!recs) {
    eng_particles_free(&q);
    snprintf(err, errlen, "perturb_at: out of memory for %zu contact records", nrec);
    return ENG_ERR_NOMEM;
  }
  if (nrec) memcpy(recs, rc, nrec * sizeof *recs);
  r->max_overlap = fmax(r->max_overlap, eng_sim_max_overlap(r->sim)); /* as a checkpoint keeps it */
  st = eng_sim_restore(r->sim, &q, eng_sim_time(r->sim), r->perturb_step, recs, nrec, err, errlen);
  free(recs);
  eng_particles_free(&q);
  if (st != ENG_OK) return st;
  r->perturb_pending = 0;
  fprintf(stderr,
          "rubble-worker: job %s: perturb_m = %g m added at step %ld (t = %.6g s, d = %.4g m)\n",
          r->job->id, r->job->body.perturb_m, r->perturb_step, r->perturb_t, r->perturb_d);
  return ENG_OK;
}

static long next_event(const run *r, long step)
{
  long e = r->total_steps;
  if (r->depart.pending) {
    long sync = eng_sim_sync_interval(r->sim), ns = (step / sync + 1) * sync;
    if (ns < e) e = ns;
  }
  if (r->perturb_pending && r->perturb_step > step && r->perturb_step < e) e = r->perturb_step;
  if (r->snap_every > 0 && r->next_snap_step > step && r->next_snap_step < e)
    e = (long)r->next_snap_step;
  if (r->series_every > 0 && r->next_series_step > step && r->next_series_step < e)
    e = (long)r->next_series_step;
  return e;
}

/* The main loop: advance to the next event (snapshot, series row, end), handling the
 * callback's stops (checkpoint, or leave). */
static wrk_job_rc advance(run *r)
{
  char err[1024];
  for (;;) {
    long step = eng_sim_step_count(r->sim);
    /* events due at the last step are left to finish(), which writes the final ones */
    if (r->snap_every > 0 && step == r->next_snap_step && step < r->total_steps) {
      if (snapshot(r, NULL, err, sizeof err) != 0) {
        wrk_proto_error(r->job->id, WRK_ERR_IO, err, NULL);
        return WRK_JOB_IO;
      }
      r->next_snap_step += r->snap_every;
    }
    if (r->series_every > 0 && step == r->next_series_step && step < r->total_steps) {
      if (series_row(r, 0, err, sizeof err) != 0) {
        wrk_proto_error(r->job->id, WRK_ERR_IO, err, NULL);
        return WRK_JOB_IO;
      }
      r->next_series_step += r->series_every;
    }
    if (step >= r->total_steps || r->settled) return finish(r);
    if (r->approach_pending) {
      r->approach_pending = 0;
      eng_status st = approach(r, err, sizeof err);
      if (st == ENG_STOPPED) return stopped_early(r, "the rigid approach");
      if (st == ENG_OK) st = tide_perturb(r, err, sizeof err);
      if (st != ENG_OK) return engine_error(r, st, err);
      continue;
    }
    if (r->depart.pending && eng_sim_at_sync(r->sim)) {
      eng_status st = departure(r, err, sizeof err);
      if (st == ENG_STOPPED) return stopped(r);
      if (st != ENG_OK) return engine_error(r, st, err);
      continue;
    }
    eng_status st = eng_sim_run(r->sim, next_event(r, step) - step, on_step, 1, r, err, sizeof err);
    if (st == ENG_OK || st == ENG_STOPPED) { /* before any checkpoint */
      eng_status ps = tide_perturb(r, err, sizeof err);
      if (ps != ENG_OK) return engine_error(r, ps, err);
    }
    if (st == ENG_STOPPED) {
      if (r->stop != STOP_CHECKPOINT) return stopped(r);
      r->stop = STOP_NONE;
      if (write_checkpoint(r, err, sizeof err) != 0) {
        wrk_proto_error(r->job->id, WRK_ERR_IO, err, NULL);
        return WRK_JOB_IO;
      }
    } else if (st != ENG_OK) {
      return engine_error(r, st, err);
    }
  }
}

/* The simulation of the pile, with body.perturb_m added to particle id 0's x only in the
 * simulation's copy (the pile, its cache and health check, stays the unperturbed one):
 * at the start, or (perturb_at = "tide") at the first sync point at or after tide_time,
 * step 0 when that is the start. */
static eng_status new_sim(run *r, const eng_config *cfg, eng_particles *pile, char *err,
                          size_t errlen)
{
  const wrk_job *job = r->job;
  double t_tide = job->body.perturb_tide ? tide_time(r, pile) : cfg->t0;
  int later = t_tide > cfg->t0 && job->body.perturb_m != 0;
  size_t k = 0;
  while (k < pile->n && pile->id[k] != 0) k++;
  double x0 = k < pile->n ? pile->x[k] : 0;
  if (k < pile->n && !later) pile->x[k] += job->body.perturb_m;
  eng_status st = eng_sim_new(&r->sim, cfg, pile, err, errlen);
  if (k < pile->n) pile->x[k] = x0;
  r->perturb_step = job->body.perturb_m != 0 && k < pile->n ? 0 : -1;
  r->perturb_t = cfg->t0;
  if (st == ENG_OK && later && r->perturb_step == 0) {
    double sync = (double)eng_sim_sync_interval(r->sim);
    double blocks = ceil((t_tide - cfg->t0) / (cfg->h * sync));
    r->perturb_step = blocks * sync <= 0x1p62 ? (long)(blocks * sync) : -1;
    r->perturb_t = cfg->t0 + (double)r->perturb_step * cfg->h;
    r->perturb_pending = r->perturb_step > 0;
  }
  double pos[3], vel[3];
  eng_orbit_state(&r->enc.orbit, r->perturb_t, pos, vel);
  r->perturb_d = sqrt(pos[0] * pos[0] + pos[1] * pos[1] + pos[2] * pos[2]);
  return st;
}

/* A run that cannot be what it claims is refused before it starts (README "Bounds"):
 * more than WRK_MAX_STEPS steps from the start to the end (skipped steps count: they are
 * steps of the clock), a periapse passage q / v_q of fewer than WRK_MIN_PASSAGE_STEPS
 * steps (the encounter would be over inside a few steps), more than WRK_MAX_SNAPSHOTS
 * snapshots or WRK_MAX_SERIES_ROWS series rows. Computed in doubles: no cast overflows. */
static int check_bounds(const run *r, double t0, double h, char *err, size_t errlen)
{
  const wrk_job *job = r->job;
  const eng_orbit *o = &r->enc.orbit;
  double steps = ceil((r->t_end - t0) / h);
  if (!(steps <= WRK_MAX_STEPS)) {
    snprintf(err, errlen,
             "the run would take %.3g steps (%.4g s from the start at %.4g R_p to %g h after "
             "periapse, at h = %.3g s), more than the bound %.0e: check numerics.h, "
             "numerics.steps_per_contact, run.end_after_periapse and encounter.start_distance",
             steps, r->t_end - t0, r->enc.d0 / job->enc.planet.radius,
             job->run.end_after_periapse / 3600.0, h, WRK_MAX_STEPS);
    return -1;
  }
  double vq = sqrt(o->gm * (1.0 + o->e) / o->q), pass = o->q / vq / h;
  if (!(pass >= WRK_MIN_PASSAGE_STEPS)) {
    snprintf(err, errlen,
             "%s: the periapse passage q / v_q = %.3g s (v_q = %.4g km/s) would last %.3g steps of "
             "h = %.3g s, fewer than %d: the encounter would be over within a few steps",
             job->enc.use_e ? "encounter.e" : "encounter.v_inf", o->q / vq, vq / 1e3, pass, h,
             WRK_MIN_PASSAGE_STEPS);
    return -1;
  }
  double se = job->run.series_every > 0 ? job->run.series_every : job->run.snapshot_every;
  double snaps = job->run.snapshot_every > 0
                     ? floor(steps / fmax(1, round(job->run.snapshot_every / h))) + 2
                     : 2;
  double rows = se > 0 ? floor(steps / fmax(1, round(se / h))) + 1 : 0;
  if (snaps > WRK_MAX_SNAPSHOTS) {
    snprintf(err, errlen,
             "run.snapshot_every: %g s would write about %.3g snapshots over %.3g steps, more than "
             "the bound %.0e",
             job->run.snapshot_every, snaps, steps, WRK_MAX_SNAPSHOTS);
    return -1;
  }
  if (rows > WRK_MAX_SERIES_ROWS) {
    snprintf(
        err, errlen,
        "%s: %g s would write about %.3g series rows over %.3g steps, more than the bound %.0e",
        job->run.series_every > 0 ? "run.series_every" : "run.snapshot_every", se, rows, steps,
        WRK_MAX_SERIES_ROWS);
    return -1;
  }
  return 0;
}

/* The settled pile's own eps, P and Omega_hat before the encounter (all its particles:
 * the pile is one body); a failure only leaves the result's progenitor fields null. */
static void progenitor_shape(run *r, const eng_particles *pile)
{
  eng_analysis_params ap;
  eng_analysis_default(&ap);
  size_t *idx = malloc((pile->n ? pile->n : 1) * sizeof *idx);
  char err[256];
  for (size_t i = 0; idx && i < pile->n; i++) idx[i] = i;
  r->prog_ok = idx && eng_shape_compute(pile, idx, pile->n, &ap, &r->prog, err, sizeof err) == ENG_OK;
  free(idx);
}

static int setup_sim(run *r, eng_particles *pile, char *err, size_t errlen, wrk_err *kind)
{
  const wrk_job *job = r->job;
  *kind = WRK_ERR_BAD_INPUT;
  if (eng_encounter_setup(&job->enc, &r->enc, err, errlen) != ENG_OK) return -1;
  eng_config cfg;
  eng_config_default(&cfg);
  cfg.mat = job->mat;
  if (eng_material_check(&cfg.mat, err, errlen) != ENG_OK) return -1;
  double tc = eng_contact_time(&cfg.mat, pile);
  cfg.h = job->num.h > 0 ? job->num.h : tc / job->num.steps_per_contact;
  cfg.skin = job->num.skin;
  cfg.gravity = job->num.gravity;
  cfg.theta = job->num.theta;
  cfg.grav_every = job->num.gravity_every;
  cfg.threads = wrk_scene_threads(job->num.threads);
  cfg.tide = 1;
  cfg.orbit = r->enc.orbit;
  cfg.t0 = r->enc.t0;
  /* Runaway guard: no physical motion in the frame riding the orbit is faster than twice
   * the periapse speed sqrt(GM (1 + e)/q) (tidally separated fragments differ from R(t) by
   * far less); a particle that is faster comes from a numerical blow-up. */
  cfg.v_max = 2.0 * sqrt(r->enc.orbit.gm * (1.0 + r->enc.orbit.e) / r->enc.orbit.q);
  eng_status st = eng_config_check(&cfg, pile, err, errlen);
  if (st != ENG_OK) {
    /* name the job field behind the engine's message */
    char m[1024];
    snprintf(m, sizeof m, "%s%.980s",
             st == ENG_ERR_TIMESTEP
                 ? (job->num.h > 0 ? "numerics.h: " : "numerics.steps_per_contact: ")
                 : "",
             err);
    snprintf(err, errlen, "%s", m);
    return -1;
  }
  st = new_sim(r, &cfg, pile, err, errlen);
  if (st != ENG_OK) {
    *kind = st == ENG_ERR_NOMEM ? WRK_ERR_INTERNAL : WRK_ERR_BAD_INPUT;
    return -1;
  }
  double t_end = r->t_end = r->enc.t_to_peri + job->run.end_after_periapse;
  if (check_bounds(r, cfg.t0, cfg.h, err, errlen) != 0) return -1;
  r->total_steps = (long)ceil((t_end - cfg.t0) / cfg.h);
  r->snap_every =
      job->run.snapshot_every > 0 ? (long)fmax(1, round(job->run.snapshot_every / cfg.h)) : 0;
  double se = job->run.series_every > 0 ? job->run.series_every : job->run.snapshot_every;
  r->series_every = se > 0 ? (long)fmax(1, round(se / cfg.h)) : 0;
  /* at most WRK_BOUND_MAX_RECORDS records over the rows the whole run could write (fewer
   * when a skip or the settled end cuts it): fixed by the job, so a resume keeps it */
  double rows_max = r->series_every > 0 ? floor((double)r->total_steps / (double)r->series_every) + 1 : 1;
  r->bound_every = (long)fmax(1, ceil(rows_max / WRK_BOUND_MAX_RECORDS));
  if (r->snap_every == 0) r->snap_every = r->total_steps + 1; /* initial (step 0) only */
  double mb, rb;
  eng_body_size(pile, &mb, &rb);
  r->m0 = mb;
  progenitor_shape(r, pile);
  /* (accuracy = converged or paper has no skips: the parser refuses them, worker/job.c) */
  r->approach_pending = job->num.approach_f > 0 || job->num.approach_dlimit > 0;
  /* a cap at or before settle_min_after_periapse leaves the settled end nothing to cut:
   * the run ends at the cap, reported as a fixed end */
  int cut = r->enc.t_to_peri + job->run.settle_min < t_end;
  r->settle_on = job->run.settled_end && cut;
  /* the departure is tested on the settle tracker's samples, taken at the series rows */
  r->depart_on = job->num.departure_f > 0 && r->series_every > 0 && cut;
  if (r->settle_on || r->depart_on) {
    eng_settle_params sp;
    eng_settle_default(&sp);
    sp.tol_m = sp.tol_eps = sp.tol_p = job->run.settle_tol;
    sp.window = job->run.settle_window;
    sp.t_min = r->enc.t_to_peri + job->run.settle_min;
    sp.t_max = t_end;
    if (eng_settle_init(&r->settle, &sp, err, errlen) != ENG_OK) return -1;
  }
  return 0;
}

wrk_job_rc wrk_scene_run(const wrk_job *job, wrk_ctx *ctx)
{
  run r;
  memset(&r, 0, sizeof r);
  r.job = job;
  r.ctx = ctx;
  r.resumed_from = -1;
  r.wall0 = r.last_beat = r.last_poll = r.last_ckpt = wrk_now();
  r.cpu0 = cpu_now();
  char err[1024];
  wrk_err kind = WRK_ERR_IO;
  snprintf(r.dir, sizeof r.dir, "%s/%s", job->out_dir, job->id);
  if (wrk_mkdirs(r.dir) != 0) {
    snprintf(err, sizeof err, "output.dir: cannot create %.900s", r.dir);
    wrk_proto_error(job->id, WRK_ERR_IO, err, NULL);
    return WRK_JOB_IO;
  }
  if (wrk_replay_result(job, r.dir)) return WRK_JOB_OK;
  cJSON *res = wrk_job_resolved_json(job);
  r.resolved = wrk_canon_print(res);
  cJSON_Delete(res);
  char path[4200];
  snprintf(path, sizeof path, "%s/job.json", r.dir);
  if (write_text(path, job->canonical) != 0)
    fprintf(stderr, "rubble-worker: %s: cannot write\n", path);
  wrk_proto_progress(job->id, 0, 0, 0, 0,
                     "unknown"); /* heartbeat before the pile, which may take a while */
  eng_particles pile;
  wrk_job_rc rc = WRK_JOB_OK;
  if (wrk_pile_get(job, ctx->packings, &pile, &r.pile, on_pile, &r, &kind, err, sizeof err) != 0) {
    free(r.resolved);
    if (kind == WRK_ERR_STOPPED) {
      fprintf(stderr,
              "rubble-worker: job %s: stopped while building the pile (nothing to checkpoint)\n",
              job->id);
      return WRK_JOB_STOPPED;
    }
    wrk_proto_error(job->id, kind, err, NULL);
    return job_rc(kind);
  }
  if (setup_sim(&r, &pile, err, sizeof err, &kind) != 0) {
    wrk_proto_error(job->id, kind, err, NULL);
    rc = job_rc(kind);
  } else {
    /* numerical health (docs/design.md 3.6): the settled pile alone under this job's numerics,
     * cached beside the pile per numerics (a hit has the bits of a recomputation) */
    if (wrk_pile_health_cached(eng_sim_config(r.sim), &pile, WRK_HEALTH_STEPS, ctx->packings,
                               &r.pile, &r.health_hit, on_health, &r, err, sizeof err) != 0 &&
        r.stop <= STOP_CHECKPOINT)
      fprintf(stderr,
              "rubble-worker: job %s: health check of the pile failed (%s); energy_err and "
              "angmom_err are null\n",
              job->id, err);
    if (r.stop > STOP_CHECKPOINT) {
      rc = stopped_early(&r, "the health check");
    } else {
      r.stop = STOP_NONE;
      try_resume(&r);
      if (r.series_rows == 0) { /* a fresh start: no rows of an earlier attempt stay */
        char sp[4200];
        snprintf(sp, sizeof sp, "%s/series.h5", r.dir);
        if (wrk_series_truncate(sp, 0, err, sizeof err) != 0)
          fprintf(stderr, "rubble-worker: job %s: %s\n", job->id, err);
        snprintf(sp, sizeof sp, "%s/bound.rows", r.dir);
        if (wrk_bound_truncate(sp, 0, err, sizeof err) != 0)
          fprintf(stderr, "rubble-worker: job %s: %s\n", job->id, err);
      }
      r.step0 = eng_sim_step_count(r.sim);
      r.wall0 = wrk_now();
      r.cpu0 = cpu_now();
      rc = advance(&r);
    }
  }
  eng_sim_free(r.sim);
  eng_particles_free(&pile);
  free(r.resolved);
  return rc;
}
