/* rubble report without cairo (libcairo2-dev missing at build time): report.md is still
 * written, every figure listed as not drawn with the reason. */
#include <stdio.h>

#include "sch.h"

static int none(const sch_runs *rs, const char *what, sch_rep_fig *f)
{
  snprintf(f->base, sizeof f->base, "%s_%s", what, rs ? rs->campaign : "all");
  snprintf(f->title, sizeof f->title, "%s of %s", what, rs ? rs->campaign : "the map campaigns");
  snprintf(f->missing, sizeof f->missing,
           "not drawn: this rubble was built without cairo (install libcairo2-dev and rebuild)");
  f->drawn = 0;
  return 0;
}

int sch_rep_map(db *d, const sch_runs *rs, const char *dir, sch_rep_fig *f, char *err,
                size_t errlen)
{
  (void)d, (void)dir, (void)err, (void)errlen;
  return none(rs, "map", f);
}

int sch_rep_timeseries(db *d, const sch_runs *rs, int split, const char *dir, sch_rep_fig *f,
                       char *err, size_t errlen)
{
  (void)d, (void)split, (void)dir, (void)err, (void)errlen;
  return none(rs, "series", f);
}

int sch_rep_spin_path(db *d, const sch_runs *rs, const char *dir, sch_rep_fig *f, char *err,
                      size_t errlen)
{
  (void)d, (void)dir, (void)err, (void)errlen;
  return none(rs, "spin_path", f);
}

int sch_rep_lr(const sch_runs *const *rs, size_t nrs, const char *dir, sch_rep_fig *f, char *err,
               size_t errlen)
{
  (void)rs, (void)nrs, (void)dir, (void)err, (void)errlen;
  return none(NULL, "lr_distribution", f);
}

int sch_rep_frag(db *d, const sch_runs *rs, int which, const char *dir, sch_rep_fig *f,
                 char *err, size_t errlen)
{
  (void)d, (void)dir, (void)err, (void)errlen;
  return none(rs, which == 0 ? "fragment_mass" : which == 1 ? "pd_speed" : "rel_speed", f);
}

int sch_rep_snapshots(db *d, const sch_runs *rs, const char *rundir, const char *dir,
                      sch_rep_fig *f, char *err, size_t errlen)
{
  (void)d, (void)rundir, (void)dir, (void)err, (void)errlen;
  return none(rs, "snapshots", f);
}

int sch_rep_velocity(db *d, const sch_runs *rs, const char *rundir, const char *dir,
                     sch_rep_fig *f, char *err, size_t errlen)
{
  (void)d, (void)rundir, (void)dir, (void)err, (void)errlen;
  return none(rs, "velocity", f);
}

int sch_rep_sl9(db *d, const sch_runs *rs, const char *rundir, const char *dir, sch_rep_fig f[2],
                char *err, size_t errlen)
{
  (void)d, (void)rundir, (void)dir, (void)err, (void)errlen;
  none(rs, "sl9_counts", &f[0]);
  return none(rs, "sl9_snapshots", &f[1]);
}
