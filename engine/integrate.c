/* Kick-drift-kick leapfrog with an r-RESPA split for the slow forces (docs/design.md sections
 * 3.3 and 7), the neighbour-list upkeep and the numerical guard. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include "sim_internal.h"

double eng_now(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Rebuilds the Verlet list (after a re-sort along the curve when resort), carrying the
 * history of the live contacts. Allocates only when the list outgrows its capacity. */
eng_status eng_sim_rebuild(eng_sim *sim, int resort)
{
  double t0 = eng_now();
  if (resort) {
    eng_sfc_order(&sim->p, sim->sortbuf, sim->perm, sim->iperm);
    eng_sfc_apply(sim);
  }
  eng_pairs tmp = sim->pairs_old;
  sim->pairs_old = sim->pairs;
  sim->pairs = tmp;
  eng_status st =
      eng_neighbors_build(&sim->grid, &sim->pairs, &sim->p, sim->skin, sim->smax, sim->nthreads);
  if (st) return st;
  eng_history_carry(&sim->pairs_old, &sim->pairs, resort ? sim->iperm : NULL, sim->nthreads);
  memcpy(sim->x0, sim->p.x, sim->p.n * sizeof(double));
  memcpy(sim->y0, sim->p.y, sim->p.n * sizeof(double));
  memcpy(sim->z0, sim->p.z, sim->p.n * sizeof(double));
  if (sim->recs_cap < sim->pairs.cap) {
    eng_contact_rec *r = realloc(sim->recs, sim->pairs.cap * sizeof *r);
    if (!r) return ENG_ERR_NOMEM;
    sim->recs = r;
    sim->recs_cap = sim->pairs.cap;
  }
  sim->n_rebuilds++;
  sim->need_rebuild = 0;
  sim->t_nb += eng_now() - t0;
  return ENG_OK;
}

eng_status eng_slow_eval(eng_sim *sim, char *err, size_t errlen)
{
  return eng_slow_accel(sim->slow, &sim->p, sim->t, sim->asx, sim->asy, sim->asz, err, errlen);
}

/* The kick: v += (h/2)(a_fast + kslow a_slow), spins with torque / (0.4 m s^2); kslow = K
 * when a K-block opens or closes, else 0 (the slow term is then left out, not
 * multiplied). With kslow = 1 the sum is exactly a_fast + a_slow: plain leapfrog bit for
 * bit. The drift: x += h v. Both in open_step and close_step below. */

/* Inside a parallel region: this thread's share of the loop that follows, no barrier after
 * it (static schedule: loops of equal bounds give each thread the same indices). */
#ifdef _OPENMP
#define ENG_FOR_NOWAIT _Pragma("omp for schedule(static) nowait")
#else
#define ENG_FOR_NOWAIT
#endif

/* The contact kernel's particle records: position, radius, 1/m and the predicted
 * velocities for the dashpots and spring increments: the closing kick of this step
 * applied to the half-kicked v with the forces held from the last evaluation, v + (h/2)
 * (a_fast + k a_slow), k = K at a K-block's edge and 0 inside it, as the kick does
 * (docs/design.md section 7; tests/gravity/test_respa.c (c)). Without the slow term the
 * contact-point velocity of two resting neighbours was off by (h/2) times the difference
 * of their gravity, a steady bias that charged the tangential, rolling and twisting
 * springs of a settled pile without end (tests/stress/test_stress_isolated.c); with it at
 * every inner step (k = 1, before physics 4) the prediction was off by (h/2) a_slow inside
 * a block and by -(K - 1)(h/2) a_slow at its edge. first: no previous force (the initial
 * evaluation). */
static inline void predict_loop(eng_sim *sim, int first, long step)
{
  eng_particles *p = &sim->p;
  const double hh = first ? 0.0 : 0.5 * sim->cfg.h;
  const double *restrict im = sim->im, *restrict iI = sim->iI;
  /* the slow term the closing kick of this step adds (K a_slow at a K-block's edge, none
   * inside), so the prediction is the velocity the step ends with (physics version 4) */
  const long K = sim->cfg.grav_every;
  const double hs = sim->slow_on && step % K == 0 ? hh * (double)K : 0.0;
  const double *restrict asx = sim->asx, *restrict asy = sim->asy, *restrict asz = sim->asz;
  const size_t n = p->n;
  ENG_FOR_NOWAIT
  for (size_t i = 0; i < n; i++) {
    double *restrict r = sim->kr + i * ENG_KR;
    r[ENG_KR_X] = p->x[i];
    r[ENG_KR_Y] = p->y[i];
    r[ENG_KR_Z] = p->z[i];
    r[ENG_KR_S] = p->s[i];
    r[ENG_KR_VX] = p->vx[i] + (hh * (p->fx[i] * im[i]) + hs * asx[i]);
    r[ENG_KR_VY] = p->vy[i] + (hh * (p->fy[i] * im[i]) + hs * asy[i]);
    r[ENG_KR_VZ] = p->vz[i] + (hh * (p->fz[i] * im[i]) + hs * asz[i]);
    r[ENG_KR_IM] = im[i];
    r[ENG_KR_WX] = p->wx[i] + hh * (p->tx[i] * iI[i]);
    r[ENG_KR_WY] = p->wy[i] + hh * (p->ty[i] * iI[i]);
    r[ENG_KR_WZ] = p->wz[i] + hh * (p->tz[i] * iI[i]);
  }
}

static void predict(eng_sim *sim, int first)
{
  const int nthr = sim->nthreads;
  (void)nthr;
#ifdef _OPENMP
#pragma omp parallel num_threads(nthr) if (nthr > 1)
#endif
  predict_loop(sim, first, sim->step);
}

void eng_sim_fast_forces(eng_sim *sim, int first)
{
  double t0 = eng_now();
  predict(sim, first);
  eng_contact_forces(sim);
  sim->t_ct += eng_now() - t0;
}

/* One kick of every particle (the loop of the header above); inside a parallel region,
 * its own share of the static schedule. */
static inline void kick_loop(eng_sim *sim, double kslow)
{
  eng_particles *p = &sim->p;
  const double hh = 0.5 * sim->cfg.h;
  const double *restrict im = sim->im, *restrict iI = sim->iI, *restrict mob = sim->mob;
  const double *restrict asx = sim->asx, *restrict asy = sim->asy, *restrict asz = sim->asz;
  const size_t n = p->n;
  if (kslow != 0) {
    ENG_FOR_NOWAIT
    for (size_t i = 0; i < n; i++) {
      p->vx[i] += mob[i] * (hh * (p->fx[i] * im[i] + kslow * asx[i]));
      p->vy[i] += mob[i] * (hh * (p->fy[i] * im[i] + kslow * asy[i]));
      p->vz[i] += mob[i] * (hh * (p->fz[i] * im[i] + kslow * asz[i]));
      p->wx[i] += hh * (p->tx[i] * iI[i]);
      p->wy[i] += hh * (p->ty[i] * iI[i]);
      p->wz[i] += hh * (p->tz[i] * iI[i]);
    }
  } else {
    ENG_FOR_NOWAIT
    for (size_t i = 0; i < n; i++) {
      p->vx[i] += mob[i] * (hh * (p->fx[i] * im[i]));
      p->vy[i] += mob[i] * (hh * (p->fy[i] * im[i]));
      p->vz[i] += mob[i] * (hh * (p->fz[i] * im[i]));
      p->wx[i] += hh * (p->tx[i] * iI[i]);
      p->wy[i] += hh * (p->ty[i] * iI[i]);
      p->wz[i] += hh * (p->tz[i] * iI[i]);
    }
  }
}

/* The opening half of a step in one parallel region without an inner barrier (fewer
 * than the kick, drift and prediction as separate loops): kick, drift and the kernel's
 * records for step count `next` (the one the step ends with). The loops share one static
 * schedule, so each thread's particles are the same in all three (OpenMP's rule for
 * static schedules of equal bounds): per particle the same operations in the same order
 * as the separate loops, the same bits. Returns the largest squared displacement since
 * the last list build. */
static double open_step(eng_sim *sim, double kslow, long next)
{
  eng_particles *p = &sim->p;
  const double h = sim->cfg.h;
  double *restrict x = p->x, *restrict y = p->y, *restrict z = p->z;
  const double *restrict vx = p->vx, *restrict vy = p->vy, *restrict vz = p->vz;
  const double *restrict x0 = sim->x0, *restrict y0 = sim->y0, *restrict z0 = sim->z0;
  const size_t n = p->n;
  double dmax = 0;
  const int nthr = sim->nthreads;
  (void)nthr;
#ifdef _OPENMP
#pragma omp parallel num_threads(nthr) if (nthr > 1)
#endif
  {
    kick_loop(sim, kslow);
#ifdef _OPENMP
#pragma omp for schedule(static) nowait reduction(max : dmax)
#endif
    for (size_t i = 0; i < n; i++) {
      x[i] += h * vx[i];
      y[i] += h * vy[i];
      z[i] += h * vz[i];
      double dx = x[i] - x0[i], dy = y[i] - y0[i], dz = z[i] - z0[i];
      double d2 = dx * dx + dy * dy + dz * dz;
      dmax = d2 > dmax ? d2 : dmax;
    }
    predict_loop(sim, 0, next);
  }
  return dmax;
}

/* The closing kick and the guard's per-particle checks, one parallel region: *bad = 1 if
 * some v^2 + w^2 (+ 0 x) is not finite, *vmax2 the largest v^2 (a flag and a maximum: the
 * same for any thread count). */
static void close_step(eng_sim *sim, double kslow, int *bad, double *vmax2)
{
  const eng_particles *p = &sim->p;
  const size_t n = p->n;
  int nf = 0;
  double vm = 0;
  const int nthr = sim->nthreads;
  (void)nthr;
#ifdef _OPENMP
#pragma omp parallel num_threads(nthr) if (nthr > 1)
#endif
  {
    kick_loop(sim, kslow);
#ifdef _OPENMP
#pragma omp for schedule(static) nowait reduction(max : vm) reduction(| : nf)
#endif
    for (size_t i = 0; i < n; i++) {
      double v2 = p->vx[i] * p->vx[i] + p->vy[i] * p->vy[i] + p->vz[i] * p->vz[i];
      double w2 = p->wx[i] * p->wx[i] + p->wy[i] * p->wy[i] + p->wz[i] * p->wz[i];
      nf |= !isfinite(v2 + w2 + p->x[i] * 0.0);
      vm = v2 > vm ? v2 : vm;
    }
  }
  *bad = nf;
  *vmax2 = vm;
}

/* The guard (docs/design.md section 7): only a final check per step in the hot path (bad and
 * vmax2 from close_step); the scan that names the particle runs once, on failure. */
static eng_status guard(eng_sim *sim, int bad, double vmax2, char *err, size_t errlen)
{
  const eng_particles *p = &sim->p;
  if (bad) {
    for (size_t i = 0; i < p->n; i++) {
      double v[9] = {p->x[i],  p->y[i],  p->z[i],  p->vx[i], p->vy[i],
                     p->vz[i], p->wx[i], p->wy[i], p->wz[i]};
      for (int c = 0; c < 9; c++)
        if (!isfinite(v[c])) {
          if (err)
            snprintf(err, errlen,
                     "step %ld: particle id %llu has a non-finite %s (probable cause: a "
                     "time step too large for the contact stiffness, or a bad input force)",
                     sim->step, (unsigned long long)p->id[i],
                     c < 3   ? "position"
                     : c < 6 ? "velocity"
                             : "spin");
          return ENG_ERR_NUMERICAL;
        }
    }
  }
  if (sim->last_max_ov > 0.5) {
    const eng_pairs *pr = &sim->pairs;
    for (size_t k = 0; k < pr->n; k++) {
      uint32_t i = pr->i[k], j = pr->j[k];
      double rx = p->x[j] - p->x[i], ry = p->y[j] - p->y[i], rz = p->z[j] - p->z[i];
      double xo = p->s[i] + p->s[j] - sqrt(rx * rx + ry * ry + rz * rz);
      double f = xo / fmin(p->s[i], p->s[j]);
      if (f >= sim->last_max_ov) {
        if (err)
          snprintf(err, errlen,
                   "step %ld: overlap of particles id %llu and id %llu is %.3g of the "
                   "smaller radius, above 50 %% (probable cause: impact speed too high "
                   "for k_N = %.3g N/m, or h too large)",
                   sim->step, (unsigned long long)p->id[i], (unsigned long long)p->id[j], f,
                   sim->cfg.mat.k_n);
        return ENG_ERR_NUMERICAL;
      }
    }
    if (err) snprintf(err, errlen, "step %ld: overlap above 50 %% of a radius", sim->step);
    return ENG_ERR_NUMERICAL;
  }
  double vb = sim->cfg.v_max;
  if (vb > 0 && vmax2 > vb * vb) {
    for (size_t i = 0; i < p->n; i++) {
      double v2 = p->vx[i] * p->vx[i] + p->vy[i] * p->vy[i] + p->vz[i] * p->vz[i];
      if (v2 >= vmax2) {
        if (err)
          snprintf(err, errlen,
                   "step %ld: particle id %llu moves at %.3g m/s, above v_max = %.3g m/s "
                   "(probable cause: a numerical instability or a violent collision)",
                   sim->step, (unsigned long long)p->id[i], sqrt(v2), vb);
        return ENG_ERR_NUMERICAL;
      }
    }
  }
  return ENG_OK;
}

/* One step, r-RESPA with K = grav_every (see eng_sim.h): the opening kick, drift and
 * prediction in one pass, the list upkeep, the contact forces, the slow forces where a
 * block closes, the closing kick with the guard's checks in one pass. */
static eng_status step(eng_sim *sim, char *err, size_t errlen)
{
  const long K = sim->cfg.grav_every;
  const double kslow = sim->slow_on ? (double)K : 0.0;
  double t0 = eng_now();
  double disp2 = open_step(sim, sim->step % K == 0 ? kslow : 0.0, sim->step + 1);
  sim->step++;
  sim->t = sim->t_base + (double)(sim->step - sim->step_base) * sim->cfg.h;
  sim->t_in += eng_now() - t0;
  int sync = sim->step % sim->sync == 0;
  double half = 0.5 * sim->skin;
  eng_status st = ENG_OK;
  if (sync || sim->need_rebuild || disp2 > half * half) {
    st = eng_sim_rebuild(sim, sync);
    /* a re-sort moved the particles: their records again, in the new order */
    if (st == ENG_OK && sync) predict(sim, 0);
  }
  if (st) {
    if (err)
      snprintf(err, errlen, "step %ld: out of memory rebuilding the neighbour list", sim->step);
    return st;
  }
  if (sync) {
    sim->t_base = sim->t;
    sim->step_base = sim->step;
    if (sim->slow_on) eng_slow_invalidate(sim->slow);
  }
  t0 = eng_now();
  eng_contact_forces(sim);
  sim->t_ct += eng_now() - t0;
  t0 = eng_now();
  int closes = sim->step % K == 0;
  if (sim->slow_on && closes) {
    st = eng_slow_eval(sim, err, errlen);
    if (st) return st;
  }
  int bad;
  double vmax2;
  close_step(sim, closes ? kslow : 0.0, &bad, &vmax2);
  st = guard(sim, bad, vmax2, err, errlen);
  sim->t_in += eng_now() - t0;
  return st;
}

void eng_sim_refresh_derived(eng_sim *sim);

eng_status eng_sim_run(eng_sim *sim, long nsteps, eng_progress_fn cb, long every, void *user,
                       char *err, size_t errlen)
{
  if (nsteps < 0) {
    if (err) snprintf(err, errlen, "nsteps: must be >= 0, got %ld", nsteps);
    return ENG_ERR_STATE;
  }
  if (sim->need_rebuild) eng_sim_refresh_derived(sim);
  for (long k = 1; k <= nsteps; k++) {
    eng_status st = step(sim, err, errlen);
    if (st) return st;
    if (cb && every > 0 && k % every == 0 && cb(sim, user)) return ENG_STOPPED;
  }
  return ENG_OK;
}
