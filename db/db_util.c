/* Statement helpers shared by the libdb files: errors, transactions, row iteration. */
#define _GNU_SOURCE
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "db_int.h"

int db_errf(int code, char *err, size_t errlen, const char *fmt, ...)
{
  if (err && errlen) {
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err, errlen, fmt, ap);
    va_end(ap);
  }
  return code;
}

/* A write the disk refused (full, quota, file size limit, I/O error): the caller can stop
 * cleanly and write again once there is room, where other errors are bugs. */
static int sql_code(db *d)
{
  int c = sqlite3_errcode(d->h) & 0xff;
  return c == SQLITE_FULL || c == SQLITE_IOERR ? DB_ERR_FULL : DB_ERR_SQL;
}

int db_sql_err(db *d, char *err, size_t errlen, const char *what)
{
  return db_errf(sql_code(d), err, errlen, "%s: %s", what, sqlite3_errmsg(d->h));
}

int db_exec(db *d, const char *sql, char *err, size_t errlen)
{
  char *msg = NULL;
  if (sqlite3_exec(d->h, sql, NULL, NULL, &msg) != SQLITE_OK) {
    int code = sql_code(d);
    db_errf(code, err, errlen, "database: %s", msg ? msg : "unknown error");
    sqlite3_free(msg);
    return code;
  }
  return DB_OK;
}

int db_prep(db *d, const char *sql, sqlite3_stmt **st, char *err, size_t errlen)
{
  if (sqlite3_prepare_v2(d->h, sql, -1, st, NULL) != SQLITE_OK) {
    *st = NULL;
    return db_sql_err(d, err, errlen, "database: preparing a statement");
  }
  return DB_OK;
}

int db_stmt(db *d, const char *sql, sqlite3_stmt **st, char *err, size_t errlen)
{
  int i;
  for (i = 0; i < DB_STMT_CACHE && d->cache[i].sql; i++)
    if (d->cache[i].sql == sql) {
      *st = d->cache[i].st;
      return DB_OK;
    }
  int rc = db_prep(d, sql, st, err, errlen);
  if (rc || i == DB_STMT_CACHE) return rc; /* full: the caller's statement stays uncached */
  d->cache[i].sql = sql;
  d->cache[i].st = *st;
  return DB_OK;
}

void db_release(sqlite3_stmt *st)
{
  sqlite3_reset(st);
  sqlite3_clear_bindings(st);
}

void db_stmt_cache_free(db *d)
{
  for (int i = 0; i < DB_STMT_CACHE && d->cache[i].sql; i++) {
    sqlite3_finalize(d->cache[i].st);
    d->cache[i].sql = NULL;
  }
}

int db_rows(db *d, sqlite3_stmt *st, db_row_cb cb, void *ud, char *err, size_t errlen)
{
  int ncol = sqlite3_column_count(st);
  const char **names = calloc((size_t)ncol + 1, sizeof *names);
  const char **vals = calloc((size_t)ncol + 1, sizeof *vals);
  int *types = calloc((size_t)ncol + 1, sizeof *types);
  int rc = DB_OK;
  if (!names || !vals || !types) {
    rc = db_errf(DB_ERR_SQL, err, errlen, "database: out of memory");
    goto out;
  }
  for (int i = 0; i < ncol; i++) names[i] = sqlite3_column_name(st, i);
  /* REAL as the shortest text that reads back to the same double (SQLite's own text
   * has 15 digits, which loses the last bits in a CSV export) */
  char(*num)[32] = calloc((size_t)ncol + 1, sizeof *num);
  if (!num) {
    rc = db_errf(DB_ERR_SQL, err, errlen, "database: out of memory");
    goto out;
  }
  for (;;) {
    int s = sqlite3_step(st);
    if (s == SQLITE_DONE) break;
    if (s != SQLITE_ROW) {
      rc = db_sql_err(d, err, errlen, "database: reading rows");
      break;
    }
    for (int i = 0; i < ncol; i++) {
      switch (sqlite3_column_type(st, i)) {
      case SQLITE_INTEGER: types[i] = DB_INT; break;
      case SQLITE_FLOAT: types[i] = DB_REAL; break;
      case SQLITE_NULL: types[i] = DB_NULL; break;
      default: types[i] = DB_TEXT; break;
      }
      if (types[i] == DB_REAL) {
        double x = sqlite3_column_double(st, i);
        for (int prec = 15; prec <= 17; prec++) {
          snprintf(num[i], sizeof num[i], "%.*g", prec, x);
          if (strtod(num[i], NULL) == x) break;
        }
        vals[i] = num[i];
      } else {
        vals[i] = (const char *)sqlite3_column_text(st, i);
      }
    }
    if (cb && cb(ud, ncol, names, vals, types)) break;
  }
  free(num);
out:
  free(names);
  free(vals);
  free(types);
  return rc;
}

static int run_cached(db *d, const char *sql, const char *what, char *err, size_t errlen)
{
  sqlite3_stmt *st;
  int rc = db_stmt(d, sql, &st, err, errlen);
  if (rc) return rc;
  rc = sqlite3_step(st) == SQLITE_DONE ? DB_OK : db_sql_err(d, err, errlen, what);
  db_release(st);
  return rc;
}

int db_tx_begin(db *d, char *err, size_t errlen)
{
  return run_cached(d, "BEGIN IMMEDIATE", "database: begin", err, errlen);
}

int db_tx_commit(db *d, char *err, size_t errlen)
{
  return run_cached(d, "COMMIT", "database: commit", err, errlen);
}

void db_tx_rollback(db *d)
{
  if (!sqlite3_get_autocommit(d->h)) sqlite3_exec(d->h, "ROLLBACK", NULL, NULL, NULL);
}

int db_tx_enter(db *d, int *mine, char *err, size_t errlen)
{
  *mine = sqlite3_get_autocommit(d->h);
  return *mine ? db_tx_begin(d, err, errlen) : DB_OK;
}

int db_tx_leave(db *d, int mine, int rc, char *err, size_t errlen)
{
  if (!mine) return rc;
  if (rc != DB_OK) {
    db_tx_rollback(d);
    return rc;
  }
  return db_tx_commit(d, err, errlen);
}

double db_now(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_REALTIME, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}
