/* The job queue: pending -> running -> done | failed, retries, recovery after a crash. */
#define _GNU_SOURCE
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "db_int.h"

static const char *const result_cols[] = {"m_lr_over_m0",
                                          "m_bound_over_m0",
                                          "eps_lr",
                                          "alpha1",
                                          "alpha2",
                                          "a_m",
                                          "b_m",
                                          "c_m",
                                          "a_eq_m",
                                          "b_eq_m",
                                          "c_eq_m",
                                          "p_lr_h",
                                          "p_lr_over_p0",
                                          "omega_hat_lr",
                                          "rot_index_lr",
                                          "tumbling_lr",
                                          "bulk_density_lr",
                                          "outcome_class",
                                          "n_fragments",
                                          "n_clumps",
                                          "n_lost",
                                          "n_particles",
                                          "m0_kg",
                                          "t_end_s",
                                          "steps",
                                          "wall_s",
                                          "energy_err",
                                          "angmom_err",
                                          "max_overlap_frac",
                                          "engine_version",
                                          "build_id",
                                          "final_state_hash",
                                          "settings",
                                          "cpu_s",
                                          "omega_hat_lr_rho0",
                                          "progenitor_eps",
                                          "progenitor_alpha1",
                                          "progenitor_alpha2",
                                          "progenitor_p_h",
                                          "progenitor_omega_hat",
                                          "progenitor_bulk_density",
                                          "progenitor_rot_index",
                                          "progenitor_tumbling"};
#define N_RESULT_COLS (sizeof result_cols / sizeof result_cols[0])

/* held == NULL: the pending jobs; else the running ones whose worker starts with held. */
static int queue_select(db *d, const char *campaign, const char *held, db_queued **out, size_t *n,
                        char *err, size_t errlen)
{
  sqlite3_stmt *st;
  *out = NULL;
  *n = 0;
  /* A job held by several campaigns is dispatched once, at its earliest place; the bare
   * columns come from the row that gives min(k) (SQLite's min/max rule). */
  int rc = db_prep(d,
                   "SELECT j.id, j.params, c.retries, c.heartbeat_s, j.worker, j.worker_start, "
                   "min(c.id * 4294967296 + cj.ord) AS k "
                   "FROM jobs j JOIN campaign_jobs cj ON cj.job_id = j.id "
                   "JOIN campaigns c ON c.id = cj.campaign_id "
                   "WHERE (?2 IS NULL AND j.state = 'pending' OR j.state = 'running' AND "
                   "substr(j.worker, 1, length(?2)) = ?2) AND (?1 IS NULL OR c.name = ?1) "
                   "GROUP BY j.id ORDER BY k",
                   &st, err, errlen);
  if (rc) return rc;
  sqlite3_bind_text(st, 1, campaign, -1, SQLITE_STATIC);
  sqlite3_bind_text(st, 2, held, -1, SQLITE_STATIC);
  size_t cap = 0;
  db_queued *q = NULL;
  for (;;) {
    int s = sqlite3_step(st);
    if (s == SQLITE_DONE) break;
    if (s != SQLITE_ROW) {
      rc = db_sql_err(d, err, errlen, "pending jobs");
      break;
    }
    if (*n == cap) {
      cap = cap ? 2 * cap : 256;
      db_queued *nq = realloc(q, cap * sizeof *q);
      if (!nq) {
        rc = db_errf(DB_ERR_SQL, err, errlen, "pending jobs: out of memory");
        break;
      }
      q = nq;
    }
    q[*n].id = strdup((const char *)sqlite3_column_text(st, 0));
    q[*n].params = strdup((const char *)sqlite3_column_text(st, 1));
    q[*n].retries = sqlite3_column_int(st, 2);
    q[*n].heartbeat_s = sqlite3_column_double(st, 3);
    const char *w = (const char *)sqlite3_column_text(st, 4);
    q[*n].worker = w ? strdup(w) : NULL;
    const char *note = (const char *)sqlite3_column_text(st, 5);
    q[*n].note = note ? strdup(note) : NULL;
    (*n)++;
  }
  sqlite3_finalize(st);
  if (rc) {
    db_queued_free(q, *n);
    *n = 0;
    return rc;
  }
  *out = q;
  return DB_OK;
}

int db_queue_pending(db *d, const char *campaign, db_queued **out, size_t *n, char *err,
                     size_t errlen)
{
  return queue_select(d, campaign, NULL, out, n, err, errlen);
}

int db_queue_held(db *d, const char *campaign, const char *prefix, db_queued **out, size_t *n,
                  char *err, size_t errlen)
{
  return queue_select(d, campaign, prefix, out, n, err, errlen);
}

void db_queued_free(db_queued *q, size_t n)
{
  for (size_t i = 0; i < n; i++) {
    free(q[i].worker);
    free(q[i].note);
    free(q[i].id);
    free(q[i].params);
  }
  free(q);
}

int db_queue_running(db *d, db_running_cb cb, void *ud, char *err, size_t errlen)
{
  sqlite3_stmt *st;
  int rc = db_prep(
      d, "SELECT id, worker_pid, worker_start FROM jobs WHERE state = 'running' AND " DB_LOCAL_JOB,
      &st, err, errlen);
  if (rc) return rc;
  while ((rc = sqlite3_step(st)) == SQLITE_ROW) {
    const char *start = (const char *)sqlite3_column_text(st, 2);
    if (cb(ud, (const char *)sqlite3_column_text(st, 0), sqlite3_column_int64(st, 1),
           start ? start : ""))
      break;
  }
  rc = (rc == SQLITE_DONE || rc == SQLITE_ROW) ? DB_OK : db_sql_err(d, err, errlen, "running jobs");
  sqlite3_finalize(st);
  return rc;
}

int db_event_add(db *d, const char *id, const char *kind, const char *msg, char *err, size_t errlen)
{
  sqlite3_stmt *st;
  int rc = db_stmt(d, "INSERT INTO events (job_id, at, kind, message) VALUES (?1, ?2, ?3, ?4)", &st,
                   err, errlen);
  if (rc) return rc;
  sqlite3_bind_text(st, 1, id, -1, SQLITE_STATIC);
  sqlite3_bind_double(st, 2, db_now());
  sqlite3_bind_text(st, 3, kind, -1, SQLITE_STATIC);
  sqlite3_bind_text(st, 4, msg, -1, SQLITE_STATIC);
  rc = sqlite3_step(st) == SQLITE_DONE ? DB_OK : db_sql_err(d, err, errlen, "event");
  db_release(st);
  return rc;
}

int db_queue_recover(db *d, size_t *n, char *err, size_t errlen)
{
  int mine, rc;
  *n = 0;
  if ((rc = db_tx_enter(d, &mine, err, errlen))) return rc;
  rc = db_exec(d,
               "INSERT INTO events (job_id, at, kind, message) SELECT id, "
               "(julianday('now') - 2440587.5) * 86400.0, 'recovered', 'left running by a "
               "scheduler that stopped; "
               "back to pending' FROM jobs WHERE state = 'running' AND " DB_LOCAL_JOB,
               err, errlen);
  if (!rc)
    rc = db_exec(d, "UPDATE jobs SET state = 'pending' WHERE state = 'running' AND " DB_LOCAL_JOB,
                 err, errlen);
  if (!rc) *n = (size_t)sqlite3_changes(d->h);
  return db_tx_leave(d, mine, rc, err, errlen);
}

int db_job_start(db *d, const char *id, const char *worker, long long pid, const char *start,
                 char *err, size_t errlen)
{
  sqlite3_stmt *st;
  int mine, rc;
  if ((rc = db_tx_enter(d, &mine, err, errlen))) return rc;
  rc = db_stmt(d,
               "UPDATE jobs SET state = 'running', attempts = attempts + 1, started_at = ?2, "
               "worker = ?3, worker_pid = ?4, worker_start = ?5, progress = 0, sim_t = NULL, "
               "eta_s = NULL WHERE id = ?1 AND state = 'pending'",
               &st, err, errlen);
  if (!rc) {
    sqlite3_bind_text(st, 1, id, -1, SQLITE_STATIC);
    sqlite3_bind_double(st, 2, db_now());
    sqlite3_bind_text(st, 3, worker, -1, SQLITE_STATIC);
    sqlite3_bind_int64(st, 4, pid);
    sqlite3_bind_text(st, 5, start, -1, SQLITE_STATIC);
    if (sqlite3_step(st) != SQLITE_DONE)
      rc = db_sql_err(d, err, errlen, "job start");
    else if (sqlite3_changes(d->h) == 0)
      rc = db_errf(DB_ERR_NOTFOUND, err, errlen, "job %s is not pending", id);
    db_release(st);
  }
  return db_tx_leave(d, mine, rc, err, errlen);
}

int db_job_progress(db *d, const char *id, double fraction, double sim_t, double eta_s, char *err,
                    size_t errlen)
{
  sqlite3_stmt *st;
  int mine, rc;
  if ((rc = db_tx_enter(d, &mine, err, errlen))) return rc;
  rc = db_stmt(d,
               "UPDATE jobs SET progress = ?2, sim_t = ?3, eta_s = ?4 "
               "WHERE id = ?1 AND state = 'running'",
               &st, err, errlen);
  if (!rc) {
    sqlite3_bind_text(st, 1, id, -1, SQLITE_STATIC);
    sqlite3_bind_double(st, 2, fraction);
    sqlite3_bind_double(st, 3, sim_t);
    sqlite3_bind_double(st, 4, eta_s);
    if (sqlite3_step(st) != SQLITE_DONE) rc = db_sql_err(d, err, errlen, "job progress");
    db_release(st);
  }
  return db_tx_leave(d, mine, rc, err, errlen);
}

/* The result line's series rows (schemas/result.schema.json: [t_s, distance_m, eps, alpha1,
 * alpha2, period_h, omega_hat, m_lr_over_m0, then the bound particles' eps, alpha1, alpha2,
 * period_h, omega_hat]: NULL for the 8-column rows of older workers); none for a line
 * without one. */
static int insert_series(db *d, const char *id, const char *json, char *err, size_t errlen)
{
  sqlite3_stmt *st;
  int rc = db_stmt(d,
                   "INSERT INTO series (job_id, idx, t_s, t_peri_s, distance_m, eps, alpha1, "
                   "alpha2, period_h, omega_hat, m_lr_over_m0, bound_eps, bound_alpha1, "
                   "bound_alpha2, bound_period_h, bound_omega_hat) SELECT ?1, CAST(key AS INTEGER), "
                   "json_extract(value, '$[0]'), "
                   "json_extract(value, '$[0]') - json_extract(?2, '$.settings.t_peri_s'), "
                   "json_extract(value, '$[1]'), json_extract(value, '$[2]'), "
                   "json_extract(value, '$[3]'), json_extract(value, '$[4]'), "
                   "json_extract(value, '$[5]'), json_extract(value, '$[6]'), "
                   "json_extract(value, '$[7]'), json_extract(value, '$[8]'), "
                   "json_extract(value, '$[9]'), json_extract(value, '$[10]'), "
                   "json_extract(value, '$[11]'), json_extract(value, '$[12]') "
                   "FROM json_each(?2, '$.series')",
                   &st, err, errlen);
  if (rc) return rc;
  sqlite3_bind_text(st, 1, id, -1, SQLITE_STATIC);
  sqlite3_bind_text(st, 2, json, -1, SQLITE_STATIC);
  rc = sqlite3_step(st) == SQLITE_DONE ? DB_OK : db_sql_err(d, err, errlen, "series insert");
  db_release(st);
  return rc;
}

static int insert_result(db *d, const char *id, const char *json, char *err, size_t errlen)
{
  /* built once: the cached statement is keyed by this buffer's address */
  static char sql[4096];
  if (!sql[0]) {
    size_t o = (size_t)snprintf(sql, sizeof sql, "INSERT INTO results (job_id, raw, recorded_at");
    for (size_t i = 0; i < N_RESULT_COLS; i++)
      o += (size_t)snprintf(sql + o, sizeof sql - o, ", %s", result_cols[i]);
    o += (size_t)snprintf(sql + o, sizeof sql - o, ") VALUES (?1, json_remove(?2, '$.series'), ?3");
    for (size_t i = 0; i < N_RESULT_COLS; i++)
      o += (size_t)snprintf(sql + o, sizeof sql - o, ", json_extract(?2, '$.%s')", result_cols[i]);
    snprintf(sql + o, sizeof sql - o, ")");
  }
  sqlite3_stmt *st;
  int rc = db_stmt(d, sql, &st, err, errlen);
  if (rc) return rc;
  sqlite3_bind_text(st, 1, id, -1, SQLITE_STATIC);
  sqlite3_bind_text(st, 2, json, -1, SQLITE_STATIC);
  sqlite3_bind_double(st, 3, db_now());
  rc = sqlite3_step(st) == SQLITE_DONE ? DB_OK : db_sql_err(d, err, errlen, "result insert");
  db_release(st);
  if (rc) return rc;
  rc = db_stmt(d,
               "INSERT INTO fragments (job_id, idx, mass_kg, n, a_m, b_m, c_m, p_h, "
               "v_rel_lr_ms, v_rel_nearest_ms, mass_frac, bound) SELECT ?1, CAST(key AS INTEGER), "
               "json_extract(value, '$.mass_kg'), json_extract(value, '$.n'), "
               "json_extract(value, '$.a_m'), json_extract(value, '$.b_m'), "
               "json_extract(value, '$.c_m'), json_extract(value, '$.p_h'), "
               "json_extract(value, '$.v_rel_lr_ms'), json_extract(value, '$.v_rel_nearest_ms'), "
               "json_extract(value, '$.mass_frac'), json_extract(value, '$.bound') "
               "FROM json_each(?2, '$.fragments')",
               &st, err, errlen);
  if (rc) return rc;
  sqlite3_bind_text(st, 1, id, -1, SQLITE_STATIC);
  sqlite3_bind_text(st, 2, json, -1, SQLITE_STATIC);
  rc = sqlite3_step(st) == SQLITE_DONE ? DB_OK : db_sql_err(d, err, errlen, "fragments insert");
  db_release(st);
  return rc ? rc : insert_series(d, id, json, err, errlen);
}

int db_job_done(db *d, const char *id, const char *result_json, double run_s, int *recorded,
                char *err, size_t errlen)
{
  sqlite3_stmt *st;
  int mine, rc;
  *recorded = 0;
  if ((rc = db_tx_enter(d, &mine, err, errlen))) return rc;
  /* all or nothing inside the caller's transaction: a result line SQLite cannot store
   * (malformed JSON, two fragments with one index) leaves the job running */
  if ((rc = db_exec(d, "SAVEPOINT job_done", err, errlen)))
    return db_tx_leave(d, mine, rc, err, errlen);
  rc = db_stmt(d,
               "UPDATE jobs SET state = 'done', finished_at = ?2, run_s = ?3, progress = 1, "
               "eta_s = 0 WHERE id = ?1 AND state = 'running'",
               &st, err, errlen);
  if (!rc) {
    sqlite3_bind_text(st, 1, id, -1, SQLITE_STATIC);
    sqlite3_bind_double(st, 2, db_now());
    sqlite3_bind_double(st, 3, run_s);
    if (sqlite3_step(st) != SQLITE_DONE)
      rc = db_sql_err(d, err, errlen, "job done");
    else
      *recorded = sqlite3_changes(d->h) > 0;
    db_release(st);
  }
  if (!rc && *recorded) rc = insert_result(d, id, result_json, err, errlen);
  if (rc) {
    *recorded = 0;
    sqlite3_exec(d->h, "ROLLBACK TO job_done", NULL, NULL, NULL);
  }
  sqlite3_exec(d->h, "RELEASE job_done", NULL, NULL, NULL);
  return db_tx_leave(d, mine, rc, err, errlen);
}

int db_job_fail(db *d, const char *id, const char *reason, int retries, int permanent,
                const char **new_state, char *err, size_t errlen)
{
  sqlite3_stmt *st;
  int mine, rc;
  *new_state = "failed";
  if ((rc = db_tx_enter(d, &mine, err, errlen))) return rc;
  rc = db_stmt(d,
               "UPDATE jobs SET failures = failures + 1, last_error = ?2, "
               "state = CASE WHEN ?4 OR failures + 1 > ?3 THEN 'failed' ELSE 'pending' END, "
               "finished_at = CASE WHEN ?4 OR failures + 1 > ?3 THEN ?5 ELSE finished_at END "
               "WHERE id = ?1 AND state = 'running' RETURNING state",
               &st, err, errlen);
  if (!rc) {
    sqlite3_bind_text(st, 1, id, -1, SQLITE_STATIC);
    sqlite3_bind_text(st, 2, reason, -1, SQLITE_STATIC);
    sqlite3_bind_int(st, 3, retries);
    sqlite3_bind_int(st, 4, permanent ? 1 : 0);
    sqlite3_bind_double(st, 5, db_now());
    int s = sqlite3_step(st);
    if (s == SQLITE_ROW) {
      const char *ns = (const char *)sqlite3_column_text(st, 0);
      *new_state = ns && !strcmp(ns, "pending") ? "pending" : "failed";
      s = sqlite3_step(st);
    }
    if (s != SQLITE_DONE) rc = db_sql_err(d, err, errlen, "job failure");
    db_release(st);
  }
  if (!rc) rc = db_event_add(d, id, "failure", reason, err, errlen);
  return db_tx_leave(d, mine, rc, err, errlen);
}

int db_job_requeue(db *d, const char *id, const char *reason, char *err, size_t errlen)
{
  sqlite3_stmt *st;
  int mine, rc;
  if ((rc = db_tx_enter(d, &mine, err, errlen))) return rc;
  rc = db_stmt(d, "UPDATE jobs SET state = 'pending' WHERE id = ?1 AND state = 'running'", &st, err,
               errlen);
  if (!rc) {
    sqlite3_bind_text(st, 1, id, -1, SQLITE_STATIC);
    if (sqlite3_step(st) != SQLITE_DONE) rc = db_sql_err(d, err, errlen, "job requeue");
    db_release(st);
  }
  if (!rc) rc = db_event_add(d, id, "interrupted", reason, err, errlen);
  return db_tx_leave(d, mine, rc, err, errlen);
}

int db_job_relabel(db *d, const char *id, const char *worker, const char *note, char *err,
                   size_t errlen)
{
  sqlite3_stmt *st;
  int mine, rc;
  if ((rc = db_tx_enter(d, &mine, err, errlen))) return rc;
  rc = db_stmt(d,
               "UPDATE jobs SET worker = ?2, worker_start = ?3 WHERE id = ?1 AND state = 'running'",
               &st, err, errlen);
  if (!rc) {
    sqlite3_bind_text(st, 1, id, -1, SQLITE_STATIC);
    sqlite3_bind_text(st, 2, worker, -1, SQLITE_STATIC);
    sqlite3_bind_text(st, 3, note, -1, SQLITE_STATIC);
    if (sqlite3_step(st) != SQLITE_DONE) rc = db_sql_err(d, err, errlen, "job relabel");
    db_release(st);
  }
  return db_tx_leave(d, mine, rc, err, errlen);
}
