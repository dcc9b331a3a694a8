/* The campaign manager's internal interfaces (scheduler/). Each file is one concern:
 * fields.c (the job fields, their units and columns), canon.c (canonical JSON, job ids),
 * spec.c (campaign spec validation), grid.c (enumeration and ordering), pool.c (the libuv
 * worker pool), progress.c (the progress display), map.c (outcome maps with cairo),
 * map_spread.c (maps of scattered points with their replicas' spread), refine.c
 * (midpoints along outcome boundaries), serve*.c (the read-only web page; serve.h),
 * cli_*.c (one per subcommand). Functions return 0 or -1 and fill (err, errlen). */
#ifndef RUBBLE_SCH_H
#define RUBBLE_SCH_H

#include <stddef.h>

#include <cjson/cJSON.h>

#include "db.h"

/* snprintf that may cut: paths and messages are bounded for display, not for truth. */
int sch_snprintf(char *dst, size_t n, const char *fmt, ...) __attribute__((format(printf, 3, 4)));

/* ---- fields.c: every job JSON field the scheduler knows (schemas/job.schema.json) ---- */
typedef enum sch_kind {
  SCH_NUM,  /* finite number in the field's unit */
  SCH_INT,  /* integer */
  SCH_ENUM, /* one of a list of strings */
  SCH_STR,  /* any string */
  SCH_SPIN  /* "prograde" or [x, y, z] */
} sch_kind;

typedef struct sch_unit {
  const char *name;
  double factor; /* value in the field's unit = value in this unit * factor */
} sch_unit;

typedef struct sch_field {
  const char *path; /* "encounter.v_inf" */
  sch_kind kind;
  const char *unit;      /* the field's unit as written in the schema, "" = none */
  const sch_unit *units; /* accepted units (NULL-name terminated), NULL = none */
  int identity;          /* 0: does not change results (not part of the job id) */
  const char *column;    /* outcomes view column, NULL = none */
} sch_field;

const sch_field *sch_field_find(const char *path);
/* The fields of one group ("encounter"), for error messages: "q, v_inf, ..." */
void sch_field_names(const char *group, char *out, size_t outlen);
int sch_field_is_group(const char *name);
/* Validates one value of a field (number, "3 km/s", enum string) and returns it as a new
 * cJSON item in the field's unit. axis_unit: a unit given for a whole axis, or NULL.
 * Errors name `where` (the JSON path). */
cJSON *sch_field_value(const sch_field *f, const cJSON *v, const char *axis_unit, const char *where,
                       char *err, size_t errlen);
/* A number, or "<number> <unit>", converted to the field's unit; no range check. */
int sch_field_number(const sch_field *f, const cJSON *v, const char *axis_unit, const char *where,
                     double *x, char *err, size_t errlen);
/* Integer and range check of a value in the field's unit, by the job schema's validator
 * (the field's range is the schema's, nowhere else). */
int sch_field_check(const sch_field *f, double x, const char *where, char *err, size_t errlen);
/* The job schema's subschema of a field path ("encounter.q"), or NULL. */
const cJSON *sch_field_schema(const char *path);
/* Every enumerated job checked by the worker's own validator (wrk_job_check), so that
 * `rubble init` refuses what the worker would refuse; also an absolute output.dir (a
 * campaign's files stay in the run tree beside its database). 0, or -1 with err. */
int sch_job_check(const cJSON *job, char *err, size_t errlen);
/* Rounds to 12 significant digits: grid arithmetic (1.1 + 2 * 0.2) and unit conversion
 * give the value a person would write. */
double sch_round12(double x);

/* ---- canon.c ---- */
/* Canonical text: sorted keys, no spaces, numbers in the shortest round-trip form. */
char *sch_canon_json(const cJSON *v);
/* Job id: XXH3-128 (hex, 32 digits) of the canonical identity JSON (job without the
 * fields that do not change results) + "\n" + ENG_PHYSICS_VERSION. */
void sch_job_id(const cJSON *job, char out[33]);
/* Copy of the job without non-identity fields. */
cJSON *sch_job_identity(const cJSON *job);

/* ---- spec.c + grid.c ---- */
typedef struct sch_point {
  char id[33];
  char *params; /* canonical job JSON */
} sch_point;

typedef struct sch_campaign {
  char *name;
  char *spec_text; /* the spec as parsed, compact JSON */
  char *axes_json; /* JSON array of swept columns */
  int retries;
  double heartbeat_s;
  sch_point *points; /* in dispatch order */
  size_t n_points;
} sch_campaign;

/* Parses, validates and enumerates a spec file. Errors name the JSON path. */
/* preset: SCH_PRESET_* (0: as written), the campaign at that numerics.accuracy
 * (scheduler/reference.c). "reference" is converged's former name, kept so that an old
 * campaign re-initialised keeps its name and job ids. */
enum { SCH_PRESET_NONE = 0, SCH_PRESET_REFERENCE, SCH_PRESET_CONVERGED, SCH_PRESET_PAPER };
/* SCH_PRESET_* of a --accuracy value, -1 when unknown ("default" is SCH_PRESET_NONE). */
int sch_preset_of(const char *name);
int sch_spec_load(const char *path, int preset, sch_campaign *c, char *err, size_t errlen);
int sch_spec_parse(const char *text, const char *source, int preset, sch_campaign *c, char *err,
                   size_t errlen);
/* Rewrites a parsed spec tree for --accuracy PRESET; -1 (err set) if it sweeps a fixed field. */
int sch_spec_reference(cJSON *root, int preset, char *err, size_t errlen);
void sch_campaign_free(sch_campaign *c);
/* Lowers the grid size limit (1e6 points) for this process: the fuzz harness's inputs
 * must not spend seconds enumerating a legal million-point grid. */
void sch_spec_set_max_points(size_t n);
/* Interleaved order: returns the order of n points with index tuples idx[n][na] over axes of
 * sizes dims[na] so that coarse sub-grids come first (grid.c). perm gets point indices. */
void sch_grid_interleave(size_t n, size_t na, const size_t *idx, const size_t *dims, size_t *perm);

/* ---- pool.c ---- */
typedef struct sch_run_opts {
  const char *db_path;
  const char *campaign; /* NULL: all */
  const char *worker;   /* worker executable */
  int workers;
  int retries;         /* -1: the campaign's */
  double heartbeat_s;  /* <= 0: the campaign's */
  double stop_grace_s; /* after SIGINT, wait this long before SIGKILL */
  int json;            /* progress as JSON lines */
} sch_run_opts;

typedef struct sch_run_stats {
  long long done, failed, retried, requeued, total;
  double wall_s;
  int interrupted;
} sch_run_stats;

int sch_pool_run(db *d, const sch_run_opts *o, sch_run_stats *st, char *err, size_t errlen);
/* Waits for workers a dead scheduler left behind, then running -> pending. */
int sch_pool_recover(db *d, double wait_s, size_t *n, char *err, size_t errlen);
/* /proc start time of a process, "" if unknown (pid reuse guard). */
void sch_proc_start(long long pid, char *out, size_t outlen);

/* Worker error kinds that repeat identically (the run is deterministic): no retry. */
int sch_error_permanent(const char *kind);

/* ---- slurm.c: the Slurm backend of `rubble run`; slurm_task.c: one array task ---- */
#define SCH_SLURM_EXTRA 32
typedef struct sch_slurm_opts {
  const char *partition, *account, *time; /* NULL: Slurm's defaults */
  int cpus_per_task;                      /* 0: Slurm's default */
  int array_limit;                        /* 0: no %K limit */
  int jobs_per_task;                      /* >= 1 */
  double poll_s;                          /* squeue and results/ every poll_s (5) */
  const char *extra[SCH_SLURM_EXTRA];     /* --sbatch-arg, one argv element each */
  int n_extra;
} sch_slurm_opts;
/* One option (name without "--") of `rubble run --backend slurm`; -1 and err if bad. */
int sch_slurm_opt(sch_slurm_opts *so, const char *name, const char *arg, char *err, size_t errlen);
/* Submits the pending jobs (o->campaign, o->worker, o->retries apply) and polls until
 * every job is done or failed, or Ctrl-C (the Slurm jobs keep running: st->interrupted). */
int sch_slurm_run(db *d, const sch_run_opts *o, const sch_slurm_opts *so, sch_run_stats *st,
                  char *err, size_t errlen);
/* Writes text to path through a temporary file, fsync and rename (and fsyncs the folder). */
int sch_write_atomic(const char *path, const char *text, char *err, size_t errlen);

/* ---- progress.c ---- */
typedef struct sch_progress sch_progress;
sch_progress *sch_progress_new(long long total, int json);
void sch_progress_update(sch_progress *p, long long done, long long running, long long failed,
                         long long pending, double running_fraction, int force);
void sch_progress_finish(sch_progress *p);
void sch_progress_free(sch_progress *p);

/* ---- ticks.c ---- */
/* A round step (1, 2, 2.5 or 5 x 10^k) giving about `want` intervals over [lo, hi]; 0
 * when the range is empty. */
double sch_tick_step(double lo, double hi, int want);
/* The multiples of that step inside [lo, hi] into out (at most max); their count. */
int sch_ticks(double lo, double hi, int want, double *out, int max);

/* ---- plot.c: figures of line and point panels for `rubble report` (cairo) ---- */
typedef struct sch_fig sch_fig;
enum { SCH_FIG_LOGX = 1, SCH_FIG_LOGY = 2, SCH_FIG_EQUAL = 4 };          /* panel flags */
enum { SCH_FIG_LINE = 0, SCH_FIG_POINTS = 1, SCH_FIG_DASHED = 2, SCH_FIG_THIN = 4,
       SCH_FIG_TINY = 8, SCH_FIG_BIG = 16 };                              /* series styles */
/* Pixel size of a figure of cols x rows panels (tests check it). */
void sch_fig_size(int cols, int rows, int *width, int *height);
sch_fig *sch_fig_new(int cols, int rows, const char *title);
/* Panel k (row-major) titles and flags; a panel without data says "no data". */
void sch_fig_panel(sch_fig *f, int panel, const char *title, const char *xlabel,
                   const char *ylabel, int flags);
void sch_fig_range(sch_fig *f, int panel, double x0, double x1, double y0, double y1);
void sch_fig_note(sch_fig *f, int panel, const char *text);
void sch_fig_caption(sch_fig *f, const char *text);
/* Adds a copy of n points; colour: palette index (< 0: grey); label NULL: not in the legend;
 * non-finite points break a line. */
void sch_fig_add(sch_fig *f, int panel, const double *x, const double *y, size_t n, int colour,
                 int style, const char *label);
/* Writes BASE.png and BASE.svg; the PNG's size in *width, *height. */
int sch_fig_save(const sch_fig *f, const char *base, int *width, int *height, char *err,
                 size_t errlen);
void sch_fig_free(sch_fig *f);

/* ---- phi.c ---- */
/* The friction angle (deg) ZM20 2.1-2.2 measured for a packing and (mu_S, beta): RCP
 * (0.2, 0.3) 18, (0.6, 0.5) 27, (1.0, 0.8) 32; HCP ~40 (interlocking) whatever the
 * material; 0 when unknown. */
double sch_material_phi(const char *packing, double mu_s, double beta);

/* ---- map.c ---- */
typedef enum sch_map_cells { SCH_MAP_AUTO, SCH_MAP_GRID, SCH_MAP_VORONOI } sch_map_cells;
typedef struct sch_map_opts {
  const char *campaign;
  const char *out; /* .png or .svg */
  double d_limit;  /* > 0: draw q = d_limit (planet radii) in every row; 0: each row's
                    * Holsapple d_limit (its material, measured density, P0); < 0: none */
  int json;
  sch_map_cells cells; /* grid cells or a point's tile (map_spread.c) */
  int sd;              /* tiles of the replicas' standard deviations instead of means */
} sch_map_opts;
typedef struct sch_map_info {
  int panels, rows, cols, width, height, points, missing;
  int mixed; /* points whose replicas disagree on the outcome class (tiles only) */
  double d_limit[64]; /* per row as drawn or stated, planet radii; NAN: none */
  double p_lo, p_hi;  /* the P_lr/P0 colour scale as drawn (capped at SCH_MAP_P_CAP) */
} sch_map_info;
int sch_map_draw(db *d, const sch_map_opts *o, sch_map_info *info, char *err, size_t errlen);
/* Layout: pixel size of the picture for rows x cols panels (tests check it). */
void sch_map_size(int rows, int cols, int *width, int *height);
/* The same for the tiles of map_spread.c (four panels a row). */
void sch_map_spread_size(int rows, int *width, int *height);

/* ---- refine.c: midpoints between neighbours whose outcomes differ ---- */
typedef enum sch_refine_metric {
  SCH_REFINE_CLASS, /* majority outcome classes differ */
  SCH_REFINE_M,     /* means of M_lr/M0 differ by more than the threshold */
  SCH_REFINE_EPS    /* means of eps_lr differ by more than the threshold */
} sch_refine_metric;
typedef struct sch_refine_opts {
  const char *campaign;
  sch_refine_metric metric;
  double threshold;      /* for the numeric metrics (0.05) */
  long max_new;          /* at most this many new jobs (1000) */
  double min_dq, min_dv; /* no midpoint of a pair closer than this (0.05 R_p, 1 km/s) */
  int dry_run;           /* count, add nothing */
} sch_refine_opts;
typedef struct sch_refine_stats {
  size_t points;      /* grid points of the campaign */
  size_t pairs;       /* neighbours that differ */
  size_t resolved;    /* of them, closer than the minimum step */
  size_t midpoints;   /* midpoints made */
  size_t over_budget; /* midpoints left for want of --max-new */
  size_t jobs;        /* their jobs (replicas) */
  size_t jobs_new, jobs_linked;
} sch_refine_stats;
void sch_refine_defaults(sch_refine_opts *o);
/* One option by name without "--" (metric, threshold, max-new, min-step); -1 and err. */
int sch_refine_opt(sch_refine_opts *o, const char *name, const char *arg, char *err, size_t errlen);
int sch_refine(db *d, const sch_refine_opts *o, sch_refine_stats *st, char *err, size_t errlen);
/* The summary line (cli_refine.c), or one JSON object. */
void sch_refine_print(const sch_refine_opts *o, const sch_refine_stats *st, int json);

/* ---- rubble report (cli_report.c; figures in report_*.c, report_none.c without cairo) ---- */
/* One outcome row of a campaign, the fields the figures use (NAN where NULL). */
typedef struct sch_run {
  char job[40], state[12], packing[8], cls[16];
  double q, v_inf, mu_s, beta, n, radius_p, bulk, period;
  double m_lr, eps, alpha1, omega, omega_rho0, p_ratio, n_frag, prog_eps, prog_omega;
  double bulk_lr, m0, body_r; /* g/cm^3, kg, m */
  double omega_nom; /* Omega_hat of the LR with the body's density M0 / ((4 pi/3) R^3) */
} sch_run;
typedef struct sch_runs {
  char campaign[128];
  sch_run *r;
  size_t n, done;
} sch_runs;
int sch_runs_load(db *d, const char *campaign, sch_runs *out, char *err, size_t errlen);
void sch_runs_free(sch_runs *rs);
/* Index of a job in rs, or -1. */
long sch_runs_find(const sch_runs *rs, const char *job);
/* A short label of what varies between the runs of rs for run i ("q=1.3 V=5", "mu_S=0.2
 * beta=0.5", "hcp N=527"). */
void sch_run_label(const sch_runs *rs, size_t i, char *buf, size_t len);

/* One figure of the report: files DIR/base.png and DIR/base.svg. */
typedef struct sch_rep_fig {
  char base[256], title[256], campaign[512];
  char missing[1024]; /* what the figure lacks, for report.md */
  char notes[2048];   /* what it shows, in numbers */
  int width, height, drawn;
} sch_rep_fig;
/* The figures; each returns 0 (f->drawn says whether a file was written, f->missing why
 * not) or -1 with err (a write that failed). */
int sch_rep_map(db *d, const sch_runs *rs, const char *dir, sch_rep_fig *f, char *err,
                size_t errlen);
int sch_rep_timeseries(db *d, const sch_runs *rs, int split, const char *dir, sch_rep_fig *f,
                       char *err, size_t errlen); /* split: 0 none, 1 packing, 2 mu_S | beta */
int sch_rep_spin_path(db *d, const sch_runs *rs, const char *dir, sch_rep_fig *f, char *err,
                      size_t errlen);
int sch_rep_lr(const sch_runs *const *rs, size_t nrs, const char *dir, sch_rep_fig *f, char *err,
               size_t errlen);
/* which: 0 cumulative mass, 1 speed to the LR, 2 speed to the nearest fragment */
int sch_rep_frag(db *d, const sch_runs *rs, int which, const char *dir, sch_rep_fig *f,
                 char *err, size_t errlen);
/* f[0]: fragment count and M_lr against density; f[1]: the final particles projected on
 * the orbit plane, from runs/<job>/snap_*.h5 beside the database (rundir). */
int sch_rep_sl9(db *d, const sch_runs *rs, const char *rundir, const char *dir, sch_rep_fig f[2],
                char *err, size_t errlen);
/* ZM20 Figs. snapshot and velocityevolution from runs/<job>/snap_*.h5 beside the database
 * (report_snap.c): each run's particles on the orbit plane at five moments; the velocities
 * of the cross-section through the centre of mass at four stages. */
int sch_rep_snapshots(db *d, const sch_runs *rs, const char *rundir, const char *dir,
                      sch_rep_fig *f, char *err, size_t errlen);
int sch_rep_velocity(db *d, const sch_runs *rs, const char *rundir, const char *dir,
                     sch_rep_fig *f, char *err, size_t errlen);

/* ---- table.c: row output (a db_row_cb) ---- */
#include <stdio.h>
typedef enum sch_fmt { SCH_FMT_TABLE, SCH_FMT_CSV, SCH_FMT_JSON } sch_fmt;
typedef struct sch_table sch_table;
sch_table *sch_table_new(sch_fmt fmt, FILE *out);
void sch_table_columns(sch_table *t, int ncol, const char *const *names);
int sch_table_row(void *ud, int ncol, const char *const *names, const char *const *vals,
                  const int *types);
/* One row as a JSON object (numbers typed); sch_row_json appends to a cJSON array ud. */
cJSON *sch_row_object(int ncol, const char *const *names, const char *const *vals,
                      const int *types);
int sch_row_json(void *ud, int ncol, const char *const *names, const char *const *vals,
                 const int *types);
size_t sch_table_rows(const sch_table *t);
void sch_table_end(sch_table *t);
void sch_table_free(sch_table *t);
int sch_parse_format(const char *s, sch_fmt *f);

/* ---- where.c: --where NAME=V, NAME=LO:HI, NAME=A,B,C ---- */
typedef struct sch_where {
  db_filter f[64];
  size_t n;
  char *store[64];
  const char *vals[64][64];
} sch_where;
int sch_where_add(sch_where *w, const char *arg, char *err, size_t errlen);
void sch_where_free(sch_where *w);
/* Maps a user name ("q", "encounter.q", "N") to a view column. */
const char *sch_column_name(const char *name);

/* ---- cli_common.c ---- */
const char *sch_default_db(void);
/* The worker: --worker, then RUBBLE_WORKER, then beside this binary (build tree
 * ../worker/rubble-worker, installed ./rubble-worker), then PATH. */
int sch_find_worker(const char *given, char *out, size_t outlen, char *err, size_t errlen);
/* mode: DB_READ (status, query: works on a read-only file), DB_WRITE or DB_CREATE. */
int sch_open_db(const char *path, int mode, db **d);
/* Takes the per-database lock (FILE.lock beside the resolved path) that one `rubble run`,
 * retry or remove holds; returns the fd to close, or -1 after printing why (who: prefix). */
int sch_lock_db(const char *dbp, const char *who);
/* Jobs pending or running in one campaign (NULL: all; a job of two campaigns counts twice). */
int sch_jobs_left(const char *dbp, const char *campaign, long long *n);
void sch_json_print(const cJSON *v); /* formatted JSON to stdout */
/* Formats a row value for text output */
const char *sch_cell(const char *v, int type, char *buf, size_t buflen);

int sch_cli_init(int argc, char **argv);
int sch_cli_run(int argc, char **argv);
int sch_cli_status(int argc, char **argv);
int sch_cli_query(int argc, char **argv);
int sch_cli_export(int argc, char **argv);
int sch_cli_show(int argc, char **argv);
int sch_cli_map(int argc, char **argv);
int sch_cli_theory(int argc, char **argv);
int sch_cli_report(int argc, char **argv);
int sch_cli_retry(int argc, char **argv); /* cli_edit.c */
int sch_cli_remove(int argc, char **argv);
int sch_cli_slurm_task(int argc, char **argv);
int sch_cli_refine(int argc, char **argv);
int sch_cli_serve(int argc, char **argv); /* serve.c */

#endif
