/* Opening a campaign database: pragmas, schema version, migrations. */
#define _GNU_SOURCE
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "db_int.h"
#include "db_schema_sql.h"

/* Migrations from version i to i + 1, index i - 1: the ALTER/CREATE statements of each
 * schema change, appended here when DB_SCHEMA_VERSION and schemas/schema.sql are bumped
 * together. Views hold no data: after any migration they are made anew from schema.sql
 * (recreate_views), so a change of the outcomes view alone needs no statement here.
 * 1 -> 2 up to 4 -> 5: the outcomes view only. 5 -> 6: results' CPU time, progenitor and
 * omega_hat_lr_rho0 columns and the series table (NULL / empty for older results).
 * 6 -> 7: the outcome_stats view only. 7 -> 8: the series' bound-particle columns and the
 * results' progenitor_rot_index, progenitor_tumbling (NULL for older results). */
static const char *const migrations[] = {
    NULL, NULL, NULL, NULL,
    "ALTER TABLE results ADD COLUMN cpu_s REAL;"
    "ALTER TABLE results ADD COLUMN omega_hat_lr_rho0 REAL;"
    "ALTER TABLE results ADD COLUMN progenitor_eps REAL;"
    "ALTER TABLE results ADD COLUMN progenitor_alpha1 REAL;"
    "ALTER TABLE results ADD COLUMN progenitor_alpha2 REAL;"
    "ALTER TABLE results ADD COLUMN progenitor_p_h REAL;"
    "ALTER TABLE results ADD COLUMN progenitor_omega_hat REAL;"
    "ALTER TABLE results ADD COLUMN progenitor_bulk_density REAL;"
    "CREATE TABLE series (job_id TEXT NOT NULL REFERENCES jobs (id), idx INTEGER NOT NULL, "
    "t_s REAL, t_peri_s REAL, distance_m REAL, eps REAL, alpha1 REAL, alpha2 REAL, "
    "period_h REAL, omega_hat REAL, m_lr_over_m0 REAL, PRIMARY KEY (job_id, idx));",
    NULL /* 6 -> 7 */,
    "ALTER TABLE series ADD COLUMN bound_eps REAL;"
    "ALTER TABLE series ADD COLUMN bound_alpha1 REAL;"
    "ALTER TABLE series ADD COLUMN bound_alpha2 REAL;"
    "ALTER TABLE series ADD COLUMN bound_period_h REAL;"
    "ALTER TABLE series ADD COLUMN bound_omega_hat REAL;"
    "ALTER TABLE results ADD COLUMN progenitor_rot_index REAL;"
    "ALTER TABLE results ADD COLUMN progenitor_tumbling INTEGER;"};

/* DROP and CREATE again every view, taking their text from the embedded schema (a view
 * is "CREATE VIEW name AS ... ;" ending at a line's end). Dropped first, all of them: a
 * view may read another. */
static int recreate_views(db *d, char *err, size_t errlen)
{
  static const char key[] = "CREATE VIEW ";
  int rc = DB_OK;
  for (int pass = 0; pass < 2 && !rc; pass++)
    for (const char *v = strstr(db_schema_sql, key); v && !rc; v = strstr(v + 1, key)) {
      const char *e = strstr(v, ";\n"), *name = v + sizeof key - 1;
      size_t nl = strcspn(name, " \n");
      if (!e || !nl)
        return db_errf(DB_ERR_SCHEMA, err, errlen, "schema.sql: a CREATE VIEW without its ;");
      char *sql = NULL;
      int n = pass ? asprintf(&sql, "%.*s;", (int)(e - v), v)
                   : asprintf(&sql, "DROP VIEW IF EXISTS %.*s;", (int)nl, name);
      if (n < 0) return db_errf(DB_ERR_SQL, err, errlen, "database: out of memory");
      rc = db_exec(d, sql, err, errlen);
      free(sql);
    }
  return rc;
}

static int read_version(db *d, int *version, char *err, size_t errlen)
{
  sqlite3_stmt *st;
  *version = 0;
  int rc = db_prep(d, "SELECT count(*) FROM sqlite_master WHERE type = 'table' AND name = 'meta'",
                   &st, err, errlen);
  if (rc) return rc;
  int have_meta = sqlite3_step(st) == SQLITE_ROW && sqlite3_column_int(st, 0) > 0;
  sqlite3_finalize(st);
  if (!have_meta) return DB_OK;
  rc = db_prep(d, "SELECT value FROM meta WHERE key = 'schema_version'", &st, err, errlen);
  if (rc) return rc;
  if (sqlite3_step(st) == SQLITE_ROW) *version = atoi((const char *)sqlite3_column_text(st, 0));
  sqlite3_finalize(st);
  return DB_OK;
}

static int set_version(db *d, int version, char *err, size_t errlen)
{
  sqlite3_stmt *st;
  int rc = db_prep(d,
                   "INSERT INTO meta (key, value) VALUES ('schema_version', ?1) "
                   "ON CONFLICT (key) DO UPDATE SET value = excluded.value",
                   &st, err, errlen);
  if (rc) return rc;
  sqlite3_bind_int(st, 1, version);
  rc = sqlite3_step(st) == SQLITE_DONE ? DB_OK : db_sql_err(d, err, errlen, "schema version");
  sqlite3_finalize(st);
  return rc;
}

static int migrate(db *d, char *err, size_t errlen)
{
  int version, rc;
  if ((rc = db_tx_begin(d, err, errlen))) return rc;
  if ((rc = read_version(d, &version, err, errlen))) goto fail;
  if (version > DB_SCHEMA_VERSION) {
    rc = db_errf(DB_ERR_SCHEMA, err, errlen,
                 "database schema version %d is newer than this rubble's (%d): upgrade rubble",
                 version, DB_SCHEMA_VERSION);
    goto fail;
  }
  if (version == 0) {
    if ((rc = db_exec(d, db_schema_sql, err, errlen))) goto fail;
    version = DB_SCHEMA_VERSION;
  }
  int migrated = version < DB_SCHEMA_VERSION;
  for (; version < DB_SCHEMA_VERSION; version++) {
    const char *m = migrations[version - 1];
    if (m && (rc = db_exec(d, m, err, errlen))) goto fail;
  }
  if (migrated && (rc = recreate_views(d, err, errlen))) goto fail;
  if ((rc = set_version(d, version, err, errlen))) goto fail;
  return db_tx_commit(d, err, errlen);
fail:
  db_tx_rollback(d);
  return rc;
}

static int load_columns(db *d, const char *view, char ***out, size_t *nout, char *err,
                        size_t errlen)
{
  sqlite3_stmt *st;
  char sql[96];
  snprintf(sql, sizeof sql, "SELECT * FROM %s LIMIT 0", view);
  int rc = db_prep(d, sql, &st, err, errlen);
  if (rc) return rc;
  int n = sqlite3_column_count(st);
  char **cols = calloc((size_t)n + 1, sizeof *cols);
  if (!cols) {
    sqlite3_finalize(st);
    return db_errf(DB_ERR_SQL, err, errlen, "database: out of memory");
  }
  for (int i = 0; i < n; i++) cols[i] = strdup(sqlite3_column_name(st, i));
  *out = cols;
  *nout = (size_t)n;
  sqlite3_finalize(st);
  return DB_OK;
}

/* A reader needs no write access: no pragmas that write, no migration. A WAL database in
 * a folder the reader cannot write (no -shm to create) opens as immutable: it is read
 * as it stands. */
static int open_read(db *d, const char *path, char *err, size_t errlen)
{
  int flags = SQLITE_OPEN_READONLY | SQLITE_OPEN_URI;
  int rc = sqlite3_open_v2(path, &d->h, flags, NULL);
  if (rc == SQLITE_OK)
    rc = sqlite3_exec(d->h, "SELECT count(*) FROM sqlite_master", NULL, NULL, NULL);
  if (rc != SQLITE_OK) {
    sqlite3_close_v2(d->h);
    d->h = NULL;
    /* '?' and '#' would end a URI's path; '%' would start an escape */
    char *uri = strpbrk(path, "?#%") ? NULL : sqlite3_mprintf("file:%s?immutable=1", path);
    rc = uri ? sqlite3_open_v2(uri, &d->h, flags, NULL) : SQLITE_CANTOPEN;
    sqlite3_free(uri);
  }
  if (rc != SQLITE_OK)
    return db_errf(DB_ERR_OPEN, err, errlen, "database %s: %s", path,
                   d->h ? sqlite3_errmsg(d->h) : "cannot open");
  sqlite3_busy_timeout(d->h, 10000);
  int version = 0;
  if ((rc = read_version(d, &version, err, errlen))) return rc;
  if (version != DB_SCHEMA_VERSION)
    return db_errf(
        DB_ERR_SCHEMA, err, errlen, "database %s has schema version %d, this rubble reads %d%s",
        path, version, DB_SCHEMA_VERSION,
        version < DB_SCHEMA_VERSION
            ? " (a writing command such as `rubble run`, by a user who may write the file, "
              "migrates it)"
            : ": upgrade rubble");
  return DB_OK;
}

static int open_write(db *d, const char *path, int create, char *err, size_t errlen)
{
  int flags = SQLITE_OPEN_READWRITE | (create ? SQLITE_OPEN_CREATE : 0);
  if (sqlite3_open_v2(path, &d->h, flags, NULL) != SQLITE_OK)
    return db_errf(DB_ERR_OPEN, err, errlen, "database %s: %s", path,
                   d->h ? sqlite3_errmsg(d->h) : "cannot open");
  if (sqlite3_db_readonly(d->h, "main") == 1)
    return db_errf(DB_ERR_OPEN, err, errlen,
                   "database %s: no write access (status, query, "
                   "show, export and map read it without)",
                   path);
  /* WAL: readers (sqlite3, pandas) never block the one writer; busy_timeout waits out
   * a reader's checkpoint instead of failing; FULL makes every commit durable, which
   * is what "done" needs (docs/design.md section 5). */
  sqlite3_busy_timeout(d->h, 10000);
  int rc = db_exec(d,
                   "PRAGMA journal_mode = WAL; PRAGMA synchronous = FULL; "
                   "PRAGMA foreign_keys = ON;",
                   err, errlen);
  return rc ? rc : migrate(d, err, errlen);
}

int db_open(db **out, const char *path, int mode, char *err, size_t errlen)
{
  *out = NULL;
  if (mode != DB_CREATE && access(path, F_OK) != 0)
    return db_errf(DB_ERR_OPEN, err, errlen,
                   "database %s does not exist (create it with `rubble init SPEC --db %s`)", path,
                   path);
  db *d = calloc(1, sizeof *d);
  if (!d) return db_errf(DB_ERR_OPEN, err, errlen, "database: out of memory");
  /* a reader that may write opens for writing, so that an older schema is migrated */
  int read = mode == DB_READONLY || (mode == DB_READ && access(path, W_OK) != 0);
  int rc =
      read ? open_read(d, path, err, errlen) : open_write(d, path, mode == DB_CREATE, err, errlen);
  /* a query or status joins every job of a large grid by its hash id: with the file
   * mapped and a larger page cache those lookups are memory reads, not pread calls */
  if (!rc)
    rc = db_exec(d, "PRAGMA mmap_size = 1073741824; PRAGMA cache_size = -65536;", err, errlen);
  if (!rc) rc = load_columns(d, "outcomes", &d->cols, &d->ncols, err, errlen);
  if (!rc) rc = load_columns(d, "outcome_stats", &d->scols, &d->nscols, err, errlen);
  if (rc) {
    db_close(d);
    return rc;
  }
  *out = d;
  return DB_OK;
}

void db_close(db *d)
{
  if (!d) return;
  for (size_t i = 0; i < d->ncols; i++) free(d->cols[i]);
  free(d->cols);
  for (size_t i = 0; i < d->nscols; i++) free(d->scols[i]);
  free(d->scols);
  db_stmt_cache_free(d);
  if (d->h) sqlite3_close_v2(d->h);
  free(d);
}

int db_schema_version(db *d)
{
  int v = 0;
  read_version(d, &v, NULL, 0);
  return v;
}

const char *const *db_outcome_columns(db *d) { return (const char *const *)d->cols; }

int db_col_in(char *const *cols, const char *name)
{
  for (size_t i = 0; cols && cols[i]; i++)
    if (!strcmp(cols[i], name)) return 1;
  return 0;
}

int db_is_outcome_column(db *d, const char *name) { return db_col_in(d->cols, name); }

const char *const *db_stats_columns(db *d) { return (const char *const *)d->scols; }
