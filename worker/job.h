/* One job: parsed from JSON, validated against schemas/job.schema.json plus the rules a
 * schema cannot say (field combinations), defaults filled (docs/design.md section 8), converted
 * to SI once. */
#ifndef RUBBLE_WRK_JOB_H
#define RUBBLE_WRK_JOB_H

#include <stdint.h>
#include <cjson/cJSON.h>
#include "engine.h"
#include "validate.h"

typedef enum wrk_packing { WRK_PACK_RCP = 0, WRK_PACK_HCP = 1 } wrk_packing;

typedef struct wrk_body {
  wrk_packing packing;
  long n;                  /* particles; 0 = follows from particle_radius */
  double particle_radius;  /* m */
  double radius;           /* bulk radius, m */
  double particle_density; /* kg/m^3; 0 when bulk_density is given */
  double bulk_density;     /* kg/m^3; 0 = not given */
  double period;           /* initial spin period, s; 0 = not spinning */
  double spin_axis[3];     /* unit vector, orbit frame */
  uint64_t seed;           /* packing seed */
  double perturb_m;        /* displacement of particle id 0 along x, m: the round-off
                            * spread of a chaotic run (docs/performance.md) */
  int perturb_tide;        /* perturb_at = "tide": perturb_m applied when the tide starts
                            * to act (worker/scene.c), not at the start */
  int spin_principal;      /* spin_about = "principal": the pile is turned so that its axis
                            * of largest moment lies along spin_axis before it is spun */
  int carve_centre;        /* carve = "centre": keep every sphere whose centre is inside the
                            * body radius (RCP always; HCP on request), not only those wholly
                            * inside (HCP's default, "inside") */
} wrk_body;

/* Defaults of the numerics and skips (chosen by the accuracy benchmark,
 * docs/performance.md), the converged values that accuracy = "converged" fixes, and the
 * paper's own scheme that accuracy = "paper" fixes (Zhang & Michel 2020, section 2: h =
 * 0.03 s for r = 40 m and its material, t_c/39; gravity every step; start at 10 d_limit;
 * the end when settled, 1-2 days after periapse). */
#define WRK_DEF_STEPS_PER_CONTACT 30
#define WRK_DEF_THETA             0.7
#define WRK_DEF_GRAVITY_EVERY     20
#define WRK_DEF_APPROACH_F        0.01
#define WRK_DEF_DEPARTURE_F       0.01
#define WRK_DEF_END               "settled"
#define WRK_REF_STEPS_PER_CONTACT   50
#define WRK_REF_THETA               0.3
#define WRK_PAPER_STEPS_PER_CONTACT 39

/* numerics.accuracy ("reference" is converged's former name, read as converged) */
typedef enum wrk_accuracy { WRK_ACC_DEFAULT = 0, WRK_ACC_CONVERGED, WRK_ACC_PAPER } wrk_accuracy;

typedef struct wrk_numerics {
  double h; /* s; 0 = t_c / steps_per_contact */
  double steps_per_contact;
  double theta; /* opening angle */
  eng_gravity_kind gravity;
  int gravity_every;      /* K */
  double skin;            /* m; 0 = integrator's choice */
  int threads;            /* of the step loop (not part of the id: same bits for any) */
  wrk_accuracy accuracy;  /* a preset that fixes the numerics, skips and end rule */
  double approach_f;      /* rigid approach until chi = f (0 = off) */
  double approach_dlimit; /* ... or until approach_dlimit * d_limit (0 = off) */
  double departure_f;     /* rigid departure once chi < f after periapse (0 = off) */
} wrk_numerics;

typedef struct wrk_runctl {
  double end_after_periapse; /* s of simulation time */
  double snapshot_every;     /* s of simulation time; 0 = initial and final only */
  double series_every;       /* s of simulation time; 0 = at snapshots */
  double checkpoint_every;   /* s of wall time; 0 = only when stopped */
  double max_wall;           /* s of wall time per attempt; 0 = none */
  int settled_end;           /* end = "settled" */
  double settle_tol;         /* on M_lr/M0, eps_lr, P_lr/P0 */
  double settle_window;      /* s of simulation time */
  double settle_min;         /* s after periapse */
} wrk_runctl;

typedef struct wrk_job {
  char id[129]; /* the job's id, or the hash of its canonical JSON */
  int id_given;
  char planet_name[16];
  eng_encounter_spec enc; /* SI; start_distance resolved (> 0) */
  wrk_body body;
  eng_material mat;
  char preset[8]; /* "" when none */
  wrk_numerics num;
  wrk_runctl run;
  char *out_dir;   /* output root */
  cJSON *given;    /* the job as received, "type" removed */
  char *canonical; /* canonical JSON of given (without "id") */
} wrk_job;

/* Parses (wrk_json_parse_strict: one value, no duplicate keys, no NUL) and validates one
 * job. Every problem goes to errs (path + reason). Returns 0
 * on success; -1 with errs filled otherwise (job->id is still set when it could be
 * read, so that the error line names the job). The caller frees with wrk_job_free. */
int wrk_job_parse(const char *text, size_t len, wrk_job *job, wrk_errlist *errs);
int wrk_job_from_json(const cJSON *j, wrk_job *job, wrk_errlist *errs);
/* The same checks without the job's identity (id, canonical JSON, the given copy): for
 * `rubble init`, which checks every job of a grid. */
int wrk_job_check(const cJSON *j, wrk_job *job, wrk_errlist *errs);
void wrk_job_free(wrk_job *job);

/* The job with every default filled in, in the schema's units (for /Parameters, the
 * result's settings and the schema-defaults test). The caller cJSON_Deletes it. */
cJSON *wrk_job_resolved_json(const wrk_job *job);

/* "default", "converged" or "paper". */
const char *wrk_accuracy_name(wrk_accuracy a);
/* The body's defaults that a job id leaves out (scheduler/canon.c), as the worker applies
 * them: body.carve is the packing's own rule ("inside" for "hcp", "centre" otherwise), and
 * body.spin_about is WRK_DEF_SPIN_ABOUT. */
#define WRK_DEF_SPIN_ABOUT "axis"
const char *wrk_default_carve(const char *packing);

/* The embedded schemas/job.schema.json (parsed once, never freed). */
const cJSON *wrk_job_schema(void);

#endif
