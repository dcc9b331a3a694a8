/* libdb: the only code that speaks SQL (docs/design.md section 5). The campaign database:
 * schema and migrations, the job queue, results and fragments, and read-only queries
 * of the `outcomes` view. Only the scheduler process opens a database for writing.
 *
 * Every function returns 0 on success or a negative DB_ERR_* code and then writes one
 * sentence into (err, errlen) (err may be NULL). Functions that change state run in a
 * BEGIN IMMEDIATE transaction of their own unless the caller holds one (db_tx_begin),
 * so that a caller can group "job A done + job B started" into one commit.
 * Row callbacks are called once per row, in order, and never after an error return;
 * a callback returning non-zero stops the iteration (the function then returns 0). */
#ifndef RUBBLE_DB_H
#define RUBBLE_DB_H

#include <stddef.h>

#define DB_SCHEMA_VERSION                                                                          \
  8 /* 2: outcomes gains approach_f, approach_dlimit, run_end, perturb_m;
                             * 3: and departure_f; 4: defaults from results.settings;
                             * 5: and the view scans jobs first (speed);
                             * 6: results' cpu_s, progenitor_*, omega_hat_lr_rho0, table series;
                             * 7: the outcome_stats view (replicas per point);
                             * 8: series gains the bound particles' bound_* columns,
                             * results progenitor_rot_index and progenitor_tumbling */

enum {
  DB_OK = 0,
  DB_ERR_OPEN = -1,     /* cannot open or create the file */
  DB_ERR_SCHEMA = -2,   /* schema too new, or migration failed */
  DB_ERR_SQL = -3,      /* SQLite reported an error (message included) */
  DB_ERR_ARG = -4,      /* bad argument: unknown column, bad filter */
  DB_ERR_NOTFOUND = -5, /* no such job or campaign */
  DB_ERR_FULL = -6      /* the disk refused a write (full, quota, I/O error): nothing of
                         * the transaction was kept; the same writes can be made again */
};

typedef struct db db;

/* DB_WRITE opens an existing database, DB_CREATE creates it if missing; both set WAL,
 * busy_timeout, foreign keys and apply or migrate the schema. DB_READ is for readers:
 * on a file this user cannot write it opens read-only (no pragma, no migration; the
 * schema must be this version), else as DB_WRITE. A missing file is DB_ERR_OPEN unless
 * DB_CREATE. */
/* DB_READONLY: read-only whatever the file's permissions (rubble serve): never a write,
 * never a migration. */
enum { DB_READ = 0, DB_WRITE = 1, DB_CREATE = 2, DB_READONLY = 3 };
int db_open(db **out, const char *path, int mode, char *err, size_t errlen);
void db_close(db *d);
int db_schema_version(db *d);

int db_tx_begin(db *d, char *err, size_t errlen); /* BEGIN IMMEDIATE */
int db_tx_commit(db *d, char *err, size_t errlen);
void db_tx_rollback(db *d);

/* ---- campaigns and jobs (db_campaign.c) ---- */
typedef struct db_job_new {
  const char *id;     /* content hash, hex */
  const char *params; /* canonical job JSON */
} db_job_new;

typedef struct db_campaign_def {
  const char *name;
  const char *spec; /* the spec as given, JSON text */
  const char *axes; /* JSON array of swept view column names */
  int retries;
  double heartbeat_s;
  const char *physics_version;
} db_campaign_def;

/* Inserts or updates the campaign and its jobs in one transaction: jobs already present
 * (same id) are kept as they are; the dispatch order follows the array.
 * *n_new: jobs that did not exist before; *n_linked: jobs newly joined to this campaign. */
int db_campaign_upsert(db *d, const db_campaign_def *c, const db_job_new *jobs, size_t n,
                       size_t *n_new, size_t *n_linked, char *err, size_t errlen);

typedef struct db_campaign_info {
  const char *name, *axes, *spec;
  long long n_jobs, n_pending, n_running, n_done, n_failed;
} db_campaign_info;
typedef int (*db_campaign_cb)(void *ud, const db_campaign_info *c);
int db_campaigns(db *d, const char *name, db_campaign_cb cb, void *ud, char *err, size_t errlen);
/* The same without the counts (n_* = -1): no pass over the jobs of a large grid. */
int db_campaign_list(db *d, const char *name, db_campaign_cb cb, void *ud, char *err,
                     size_t errlen);

/* ---- the queue (db_queue.c) ---- */
typedef struct db_queued {
  char *id;
  char *params;
  int retries; /* of the first campaign holding it */
  double heartbeat_s;
  char *worker; /* the last attempt's worker ("slurm:<array job>_<task>"), or NULL */
  char *note;   /* its worker_start (Slurm: "queued" or "running"), or NULL */
} db_queued;

/* Pending jobs in dispatch order (campaign creation order, then ord), optionally of one
 * campaign. Caller frees with db_queued_free. */
int db_queue_pending(db *d, const char *campaign, db_queued **out, size_t *n, char *err,
                     size_t errlen);
void db_queued_free(db_queued *q, size_t n);
/* Running jobs whose worker starts with prefix ("slurm:"), in the same order and form. */
int db_queue_held(db *d, const char *campaign, const char *prefix, db_queued **out, size_t *n,
                  char *err, size_t errlen);
/* A running job's worker and its note (worker_start; Slurm jobs: "queued" or "running"). */
int db_job_relabel(db *d, const char *id, const char *worker, const char *note, char *err,
                   size_t errlen);

/* Jobs left 'running' by a local pool (a scheduler that died): id, worker pid, its start
 * stamp. Jobs held by Slurm are not touched here or by db_queue_recover. */
typedef int (*db_running_cb)(void *ud, const char *id, long long pid, const char *start);
int db_queue_running(db *d, db_running_cb cb, void *ud, char *err, size_t errlen);
/* Every 'running' job back to 'pending' (attempts kept), with an event each. */
int db_queue_recover(db *d, size_t *n, char *err, size_t errlen);

/* pending -> running, attempts + 1. Returns DB_ERR_NOTFOUND if the job is not pending. */
int db_job_start(db *d, const char *id, const char *worker, long long pid, const char *start,
                 char *err, size_t errlen);
int db_job_progress(db *d, const char *id, double fraction, double sim_t, double eta_s, char *err,
                    size_t errlen);
/* running -> done with the result line (every scalar becomes a column, fragments rows),
 * committed with synchronous = FULL. A job that is not running is left alone and
 * *recorded = 0 (a duplicate result). A line that cannot be stored changes nothing
 * (DB_ERR_SQL; the job stays running). */
int db_job_done(db *d, const char *id, const char *result_json, double run_s, int *recorded,
                char *err, size_t errlen);
/* A failed attempt: failures + 1 and the reason; back to pending while failures <= retries
 * and !permanent, else failed. *new_state gets "pending" or "failed" (static string). */
int db_job_fail(db *d, const char *id, const char *reason, int retries, int permanent,
                const char **new_state, char *err, size_t errlen);
/* An interrupted attempt (Ctrl-C, worker asked to stop): back to pending, no failure. */
int db_job_requeue(db *d, const char *id, const char *reason, char *err, size_t errlen);

/* ---- editing the queue by hand (db_edit.c); each call all or nothing, an event per job ---- */
/* Failed jobs back to pending with failures = 0: ids (full or unique prefixes; each must
 * be failed), or ids == NULL: every failed job (of campaign, NULL: all). */
int db_jobs_retry(db *d, const char *campaign, const char *const *ids, size_t n, size_t *n_reset,
                  char *err, size_t errlen);
/* Jobs (not running) out of the database with their results, fragments and links. */
int db_jobs_remove(db *d, const char *const *ids, size_t n, size_t *n_removed, char *err,
                   size_t errlen);
/* A campaign out: its jobs that no other campaign holds are removed (*n_removed), the
 * shared ones stay (*n_kept). Refused while one of its jobs is running. */
int db_campaign_remove(db *d, const char *name, size_t *n_removed, size_t *n_kept, char *err,
                       size_t errlen);

/* ---- reading (db_query.c) ---- */
enum { DB_NULL = 0, DB_INT = 1, DB_REAL = 2, DB_TEXT = 3 };
typedef int (*db_row_cb)(void *ud, int ncol, const char *const *names, const char *const *vals,
                         const int *types);

typedef enum db_filter_kind { DB_F_EQ, DB_F_RANGE, DB_F_IN } db_filter_kind;
typedef struct db_filter {
  const char *column; /* a column of the outcomes view */
  db_filter_kind kind;
  size_t n;                  /* EQ: 1, RANGE: 2 (lo, hi inclusive), IN: n */
  const char *const *values; /* numbers compare numerically (relative 1e-9), others as text */
} db_filter;

/* Column names of the outcomes view, NULL-terminated static-lifetime array owned by d. */
const char *const *db_outcome_columns(db *d);
int db_is_outcome_column(db *d, const char *name);

/* Rows of `outcomes` (columns: NULL = all) for one campaign (NULL: all), filtered,
 * ordered by the sort columns (may be NULL), then campaign and dispatch order. Values
 * are only ever bound, never pasted; column names must be view columns. */
int db_outcomes(db *d, const char *campaign, const char *const *columns, size_t ncol,
                const db_filter *f, size_t nf, const char *const *sort, size_t nsort, db_row_cb cb,
                void *ud, char *err, size_t errlen);
/* The same over the outcome_stats view (one row per grid point of a campaign: its
 * replicas' counts, means, standard deviations and class fractions; docs/database.md);
 * filters and columns are that view's (db_stats_columns). */
int db_outcome_stats(db *d, const char *campaign, const char *const *columns, size_t ncol,
                     const db_filter *f, size_t nf, const char *const *sort, size_t nsort,
                     db_row_cb cb, void *ud, char *err, size_t errlen);
const char *const *db_stats_columns(db *d);
/* Fragments of the jobs selected the same way (campaign, job, state + fragment columns). */
int db_fragments(db *d, const char *campaign, const db_filter *f, size_t nf, db_row_cb cb, void *ud,
                 char *err, size_t errlen);

/* The series rows (table series) of one campaign's done jobs (NULL: all), in dispatch
 * order then row: job, idx, t_peri_s, eps, alpha1, alpha2, period_h, omega_hat,
 * m_lr_over_m0 (the largest clump at each output), bound_eps, bound_alpha1, bound_alpha2,
 * bound_period_h, bound_omega_hat (the final LR's particles; NULL before schema 8). */
int db_series(db *d, const char *campaign, db_row_cb cb, void *ud, char *err, size_t errlen);

/* One job by id or unique id prefix: its row, then its result row (if any). */
int db_job_show(db *d, const char *id_prefix, db_row_cb job_cb, db_row_cb result_cb,
                db_row_cb fragment_cb, db_row_cb event_cb, void *ud, char *err, size_t errlen);

/* Per campaign and backend ("local" or "slurm", from the last attempt's worker) the jobs
 * that are not pending by state (a Slurm job running: "queued" or "running"), with the
 * mean and longest run_s of the done ones: columns campaign, backend, state, jobs,
 * mean_run_s, max_run_s. */
int db_backends(db *d, const char *campaign, db_row_cb cb, void *ud, char *err, size_t errlen);

/* Failed jobs with their reasons. */
int db_failed(db *d, const char *campaign, db_row_cb cb, void *ud, char *err, size_t errlen);

/* Adaptive refinement (db_refine.c). The campaign's jobs in dispatch order: columns job,
 * params, point (the job without its replica fields: outcome_points.point), state. */
int db_campaign_points(db *d, const char *campaign, db_row_cb cb, void *ud, char *err,
                       size_t errlen);
/* Appends jobs to an existing campaign (after its last ord), in one transaction: a job
 * already there is kept, one already linked is not linked again. The spec is untouched
 * (a later `rubble init` of it keeps these jobs). *n_new: jobs new to the database;
 * *n_linked: jobs newly joined to the campaign. */
int db_campaign_add(db *d, const char *campaign, const db_job_new *jobs, size_t n,
                    const char *physics_version, size_t *n_new, size_t *n_linked, char *err,
                    size_t errlen);

#endif
