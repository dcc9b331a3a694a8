/* Read-only queries: the outcomes view with bound filters, fragments, one job, failures.
 * Column names come only from the view's own column list; values are only bound. */
#define _GNU_SOURCE
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "db_int.h"

typedef struct sqlbuf {
  char *s;
  size_t len, cap;
  int oom;
} sqlbuf;

static void sb_add(sqlbuf *b, const char *t)
{
  size_t n = strlen(t);
  if (b->len + n + 1 > b->cap) {
    size_t cap = (b->cap ? b->cap * 2 : 1024) + n;
    char *s = realloc(b->s, cap);
    if (!s) {
      b->oom = 1;
      return;
    }
    b->s = s;
    b->cap = cap;
  }
  memcpy(b->s + b->len, t, n + 1);
  b->len += n;
}

static void sb_ident(sqlbuf *b, const char *prefix, const char *col)
{
  sb_add(b, prefix);
  sb_add(b, "\"");
  sb_add(b, col); /* whitelisted view column: letters, digits, underscore */
  sb_add(b, "\"");
}

static int as_number(const char *v, double *x)
{
  char *end;
  if (!v || !*v) return 0;
  *x = strtod(v, &end);
  return *end == '\0' && isfinite(*x);
}

/* Binding plan for the WHERE clause: each value becomes one or two parameters. */
typedef struct binds {
  int n;
  int kind[256]; /* 0 text, 1 real */
  const char *text[256];
  double real[256];
} binds;

static int bind_add_text(binds *p, const char *t)
{
  if (p->n >= 256) return -1;
  p->kind[p->n] = 0;
  p->text[p->n++] = t;
  return 0;
}

static int bind_add_real(binds *p, double x)
{
  if (p->n >= 256) return -1;
  p->kind[p->n] = 1;
  p->real[p->n++] = x;
  return 0;
}

/* One value: numbers match within a relative 1e-9 (grid values are rounded to 12
 * significant digits when enumerated), text matches exactly. */
static int where_eq(sqlbuf *b, binds *p, const char *col, const char *v)
{
  double x;
  if (as_number(v, &x)) {
    double tol = 1e-9 * fabs(x) + 1e-12;
    sb_add(b, col);
    sb_add(b, " BETWEEN ? AND ?");
    return bind_add_real(p, x - tol) || bind_add_real(p, x + tol);
  }
  sb_add(b, col);
  sb_add(b, " = ?");
  return bind_add_text(p, v);
}

static int build_where(char *const *cols, sqlbuf *b, binds *p, const char *prefix,
                       const db_filter *f, size_t nf, char *err, size_t errlen)
{
  for (size_t i = 0; i < nf; i++) {
    if (!db_col_in(cols, f[i].column))
      return db_errf(
          DB_ERR_ARG, err, errlen,
          "--where %s: no such parameter or result column (see `rubble query --list-columns`)",
          f[i].column);
    sb_add(b, " AND (");
    char col[256];
    snprintf(col, sizeof col, "%s\"%s\"", prefix, f[i].column);
    int rc = 0;
    if (f[i].kind == DB_F_RANGE) {
      double lo, hi;
      if (f[i].n != 2 || !as_number(f[i].values[0], &lo) || !as_number(f[i].values[1], &hi))
        return db_errf(DB_ERR_ARG, err, errlen, "--where %s: a range lo:hi needs two numbers",
                       f[i].column);
      double tol = 1e-9 * fmax(fabs(lo), fabs(hi)) + 1e-12;
      sb_add(b, col);
      sb_add(b, " BETWEEN ? AND ?");
      rc = bind_add_real(p, fmin(lo, hi) - tol) || bind_add_real(p, fmax(lo, hi) + tol);
    } else {
      for (size_t k = 0; k < f[i].n && !rc; k++) {
        if (k) sb_add(b, " OR ");
        rc = where_eq(b, p, col, f[i].values[k]);
      }
    }
    if (rc) return db_errf(DB_ERR_ARG, err, errlen, "--where: too many values");
    sb_add(b, ")");
  }
  return DB_OK;
}

static void bind_all(sqlite3_stmt *st, const binds *p, int first)
{
  for (int i = 0; i < p->n; i++) {
    if (p->kind[i])
      sqlite3_bind_double(st, first + i, p->real[i]);
    else
      sqlite3_bind_text(st, first + i, p->text[i], -1, SQLITE_STATIC);
  }
}

static int run_select(db *d, sqlbuf *b, const char *campaign, const binds *p, db_row_cb cb,
                      void *ud, char *err, size_t errlen)
{
  if (b->oom) {
    free(b->s);
    return db_errf(DB_ERR_SQL, err, errlen, "query: out of memory");
  }
  sqlite3_stmt *st;
  int rc = db_prep(d, b->s, &st, err, errlen);
  free(b->s);
  if (rc) return rc;
  sqlite3_bind_text(st, 1, campaign, -1, SQLITE_STATIC);
  bind_all(st, p, 2);
  rc = db_rows(d, st, cb, ud, err, errlen);
  sqlite3_finalize(st);
  return rc;
}

/* SELECT columns FROM view (outcomes or outcome_stats, whose column list is cols). */
static int select_view(db *d, const char *view, char *const *cols, const char *campaign,
                       const char *const *columns, size_t ncol, const db_filter *f, size_t nf,
                       const char *const *sort, size_t nsort, db_row_cb cb, void *ud, char *err,
                       size_t errlen)
{
  sqlbuf b = {0};
  binds p = {0};
  sb_add(&b, "SELECT ");
  if (!columns || !ncol) sb_add(&b, "*");
  for (size_t i = 0; columns && i < ncol; i++) {
    if (!db_col_in(cols, columns[i])) {
      free(b.s);
      return db_errf(DB_ERR_ARG, err, errlen, "column '%s' is not in the %s view", columns[i],
                     view);
    }
    sb_ident(&b, i ? ", " : "", columns[i]);
  }
  sb_add(&b, " FROM ");
  sb_add(&b, view); /* one of two names given by this file */
  sb_add(&b, " WHERE (?1 IS NULL OR campaign = ?1)");
  int rc = build_where(cols, &b, &p, "", f, nf, err, errlen);
  if (rc) {
    free(b.s);
    return rc;
  }
  sb_add(&b, " ORDER BY ");
  for (size_t i = 0; sort && i < nsort; i++) {
    if (!db_col_in(cols, sort[i])) {
      free(b.s);
      return db_errf(DB_ERR_ARG, err, errlen, "sort column '%s' is not in the %s view", sort[i],
                     view);
    }
    sb_ident(&b, "", sort[i]);
    sb_add(&b, ", ");
  }
  sb_add(&b, "campaign, ord");
  return run_select(d, &b, campaign, &p, cb, ud, err, errlen);
}

int db_outcomes(db *d, const char *campaign, const char *const *columns, size_t ncol,
                const db_filter *f, size_t nf, const char *const *sort, size_t nsort, db_row_cb cb,
                void *ud, char *err, size_t errlen)
{
  return select_view(d, "outcomes", d->cols, campaign, columns, ncol, f, nf, sort, nsort, cb, ud,
                     err, errlen);
}

int db_outcome_stats(db *d, const char *campaign, const char *const *columns, size_t ncol,
                     const db_filter *f, size_t nf, const char *const *sort, size_t nsort,
                     db_row_cb cb, void *ud, char *err, size_t errlen)
{
  return select_view(d, "outcome_stats", d->scols, campaign, columns, ncol, f, nf, sort, nsort, cb,
                     ud, err, errlen);
}

int db_fragments(db *d, const char *campaign, const db_filter *f, size_t nf, db_row_cb cb, void *ud,
                 char *err, size_t errlen)
{
  sqlbuf b = {0};
  binds p = {0};
  sb_add(&b,
         "SELECT o.campaign, o.job, fr.idx, fr.mass_kg, fr.n, fr.a_m, fr.b_m, fr.c_m, "
         "fr.p_h, fr.v_rel_lr_ms, fr.v_rel_nearest_ms, fr.mass_frac, fr.bound FROM fragments fr "
         "JOIN outcomes o ON o.job = fr.job_id WHERE (?1 IS NULL OR o.campaign = ?1)");
  int rc = build_where(d->cols, &b, &p, "o.", f, nf, err, errlen);
  if (rc) {
    free(b.s);
    return rc;
  }
  sb_add(&b, " ORDER BY o.campaign, o.ord, fr.idx");
  return run_select(d, &b, campaign, &p, cb, ud, err, errlen);
}

/* The rows of sql with its one text parameter ?1 (NULL binds NULL) passed to cb. */
static int text_rows(db *d, const char *sql, const char *v1, db_row_cb cb, void *ud, char *err,
                     size_t errlen)
{
  if (!cb) return DB_OK;
  sqlite3_stmt *st;
  int rc = db_prep(d, sql, &st, err, errlen);
  if (rc) return rc;
  sqlite3_bind_text(st, 1, v1, -1, SQLITE_STATIC);
  rc = db_rows(d, st, cb, ud, err, errlen);
  sqlite3_finalize(st);
  return rc;
}

int db_job_show(db *d, const char *id_prefix, db_row_cb job_cb, db_row_cb result_cb,
                db_row_cb fragment_cb, db_row_cb event_cb, void *ud, char *err, size_t errlen)
{
  sqlite3_stmt *st;
  int rc = db_prep(d, "SELECT id FROM jobs WHERE substr(id, 1, length(?1)) = ?1 LIMIT 2", &st, err,
                   errlen);
  if (rc) return rc;
  sqlite3_bind_text(st, 1, id_prefix, -1, SQLITE_STATIC);
  char id[128] = "";
  int n = 0;
  while (sqlite3_step(st) == SQLITE_ROW) {
    if (!n) snprintf(id, sizeof id, "%s", (const char *)sqlite3_column_text(st, 0));
    n++;
  }
  sqlite3_finalize(st);
  if (n == 0) return db_errf(DB_ERR_NOTFOUND, err, errlen, "job %s: no such job", id_prefix);
  if (n > 1)
    return db_errf(DB_ERR_NOTFOUND, err, errlen,
                   "job %s: prefix matches several jobs; give more digits", id_prefix);
  rc = text_rows(d,
                 "SELECT j.*, (SELECT group_concat(c.name, ',') FROM campaign_jobs cj "
                 "JOIN campaigns c ON c.id = cj.campaign_id WHERE cj.job_id = j.id) AS campaigns "
                 "FROM jobs j WHERE j.id = ?1",
                 id, job_cb, ud, err, errlen);
  if (!rc)
    rc = text_rows(d, "SELECT * FROM results WHERE job_id = ?1", id, result_cb, ud, err, errlen);
  if (!rc)
    rc = text_rows(d, "SELECT * FROM fragments WHERE job_id = ?1 ORDER BY idx", id, fragment_cb, ud,
                   err, errlen);
  if (!rc)
    rc = text_rows(d, "SELECT at, kind, message FROM events WHERE job_id = ?1 ORDER BY id", id,
                   event_cb, ud, err, errlen);
  return rc;
}

int db_failed(db *d, const char *campaign, db_row_cb cb, void *ud, char *err, size_t errlen)
{
  return text_rows(d,
                   "SELECT campaign, job, attempts, failures, last_error FROM outcomes "
                   "WHERE state = 'failed' AND (?1 IS NULL OR campaign = ?1) "
                   "ORDER BY campaign, ord",
                   campaign, cb, ud, err, errlen);
}

int db_backends(db *d, const char *campaign, db_row_cb cb, void *ud, char *err, size_t errlen)
{
  return text_rows(
      d,
      "SELECT c.name AS campaign, CASE WHEN j.worker LIKE 'slurm:%' THEN 'slurm' ELSE 'local' END "
      "AS backend, CASE WHEN j.state = 'running' AND j.worker LIKE 'slurm:%' THEN "
      "coalesce(j.worker_start, 'queued') ELSE j.state END AS state, count(*) AS jobs, "
      "avg(j.run_s) AS mean_run_s, max(j.run_s) AS max_run_s FROM jobs j "
      "JOIN campaign_jobs cj ON cj.job_id = j.id JOIN campaigns c ON c.id = cj.campaign_id "
      "WHERE j.state != 'pending' AND (?1 IS NULL OR c.name = ?1) "
      "GROUP BY c.id, 2, 3 ORDER BY c.id, 2, 3",
      campaign, cb, ud, err, errlen);
}

int db_series(db *d, const char *campaign, db_row_cb cb, void *ud, char *err, size_t errlen)
{
  return text_rows(d,
                   "SELECT s.job_id AS job, s.idx, s.t_peri_s, s.eps, s.alpha1, s.alpha2, "
                   "s.period_h, s.omega_hat, s.m_lr_over_m0, s.bound_eps, s.bound_alpha1, "
                   "s.bound_alpha2, s.bound_period_h, s.bound_omega_hat FROM campaign_jobs cj "
                   "JOIN campaigns c ON c.id = cj.campaign_id JOIN series s ON s.job_id = cj.job_id "
                   "WHERE ?1 IS NULL OR c.name = ?1 ORDER BY cj.ord, s.idx",
                   campaign, cb, ud, err, errlen);
}
