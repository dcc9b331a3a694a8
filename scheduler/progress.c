/* Progress display of `rubble run` on stderr. On a terminal (and without NO_COLOR or
 * TERM=dumb) one line is redrawn in place: a bar, done/running/failed counts and an ETA.
 * Otherwise (a pipe, a log file, NO_COLOR) plain lines every RUBBLE_PROGRESS_EVERY
 * seconds (default 10), nothing animated; --json gives them as JSON lines. */
#define _GNU_SOURCE
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "sch.h"

struct sch_progress {
  long long total;
  int tty, json;
  double t0, last, every;
  int drawn;
};

static double mono(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

sch_progress *sch_progress_new(long long total, int json)
{
  sch_progress *p = calloc(1, sizeof *p);
  if (!p) abort();
  const char *nc = getenv("NO_COLOR"), *term = getenv("TERM"),
             *ev = getenv("RUBBLE_PROGRESS_EVERY");
  p->total = total;
  p->json = json;
  p->tty = !json && isatty(STDERR_FILENO) && !(nc && *nc) && !(term && !strcmp(term, "dumb"));
  p->t0 = p->last = mono();
  p->every = p->tty ? 0.25 : (ev && atof(ev) > 0 ? atof(ev) : 10.0);
  return p;
}

static void fmt_eta(double s, char *out, size_t n)
{
  if (!isfinite(s) || s < 0)
    snprintf(out, n, "--");
  else if (s < 90)
    snprintf(out, n, "%.0fs", s);
  else if (s < 5400)
    snprintf(out, n, "%.0fm%02.0fs", floor(s / 60), fmod(s, 60));
  else
    snprintf(out, n, "%.0fh%02.0fm", floor(s / 3600), floor(fmod(s, 3600) / 60));
}

void sch_progress_update(sch_progress *p, long long done, long long running, long long failed,
                         long long pending, double running_fraction, int force)
{
  double now = mono();
  if (!force && now - p->last < p->every) return;
  p->last = now;
  double el = now - p->t0;
  /* work units: a finished job is 1, a running one its reported fraction */
  double work = (double)(done + failed) + running_fraction;
  double left = (double)(pending + running) - running_fraction;
  /* no estimate before a job of this run has finished and 1 % of the work is done: the
   * first heartbeats alone extrapolate wildly (a job's fraction grows unevenly: the pile
   * and the approach come first) */
  double eta = done + failed > 0 && work > 0.01 * (work + left) ? el * left / work : NAN;
  char e[32];
  fmt_eta(eta, e, sizeof e);
  if (p->json) {
    fprintf(stderr,
            "{\"type\":\"progress\",\"done\":%lld,\"running\":%lld,\"failed\":%lld,"
            "\"pending\":%lld,\"total\":%lld,\"elapsed_s\":%.1f,\"eta_s\":%.1f}\n",
            done, running, failed, pending, p->total, el, isfinite(eta) ? eta : -1.0);
  } else if (p->tty) {
    int width = 30, fill = p->total > 0 ? (int)(width * (work / (double)p->total)) : width;
    if (fill > width) fill = width;
    char bar[64];
    for (int i = 0; i < width; i++) bar[i] = i < fill ? '#' : '-';
    bar[width] = '\0';
    fprintf(stderr, "\r[%s] %lld/%lld done, %lld running, %lld failed, ETA %s  ", bar, done,
            p->total, running, failed, e);
    p->drawn = 1;
  } else {
    fprintf(stderr,
            "rubble run: %lld/%lld done, %lld running, %lld failed, %lld pending, "
            "elapsed %.0fs, ETA %s\n",
            done, p->total, running, failed, pending, el, e);
  }
  fflush(stderr);
}

void sch_progress_finish(sch_progress *p)
{
  if (p->tty && p->drawn) fputc('\n', stderr);
}

void sch_progress_free(sch_progress *p) { free(p); }
