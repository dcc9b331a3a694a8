/* The frame test continued (test_tide_frame.c): the simulation's kick-drift-kick leapfrog with the planet's
 * tide as its only force (cfg.tide = 1, no gravity, no contacts: one particle) converges
 * at second order to the exact frame motion.
 *
 * Oracle as in test_tide_frame.c: the particle's own Kepler orbit is the reference orbit
 * rotated by alpha = 1e-5 about a tilted axis and shifted by tau = 0.3 s, so its frame
 * offset is r(t) = Rot R(t + tau) - R(t), exact to ~1e-10 relative. Leapfrog's global
 * error is C h^2 + O(h^4): over the encounter (q = 1.1 R_E, V_inf = 0, start at 25 R_E,
 * to the same distance out) with h = 40, 20, 10 s the tidal frequency at periapse
 * sqrt(3 GM/q^3) ~ 1.9e-3/s gives (omega h)^2 <= 6e-3, so the O(h^4) part shifts the
 * error ratio e(2h)/e(h) from 4 by under ~1 %; checked in [3.8, 4.2] for both halvings.
 * An integrator that evaluates the tide at the wrong time (e.g. t instead of t + h in the
 * closing kick) is first order (ratio ~2) and fails; one that converges to anything but
 * the exact motion (a dropped or approximated tide) has errors tending to a constant,
 * ratios tending to 1, and fails too.
 * The particle gets a huge mass (1e20 kg) so that its contact time, never used with one
 * particle, does not forbid the step; self-gravity is off, so the mass plays no role. */
#define _GNU_SOURCE
#include <fenv.h>
#include <math.h>
#include <stdio.h>
#include "../common/check.h"

static void rot(const double n[3], double al, const double v[3], double out[3])
{
  double c = cos(al), s = sin(al), d = n[0] * v[0] + n[1] * v[1] + n[2] * v[2];
  double x[3] = {n[1] * v[2] - n[2] * v[1], n[2] * v[0] - n[0] * v[2], n[0] * v[1] - n[1] * v[0]};
  for (int k = 0; k < 3; k++) out[k] = v[k] * c + x[k] * s + n[k] * d * (1.0 - c);
}

static const double axis[3] = {0.267261241912424, 0.534522483824849, 0.801783725737273};

static void oracle(const eng_orbit *o, double t, double r[3], double v[3])
{
  double R[3], V[3], Rs[3], Vs[3], P[3], Pd[3];
  eng_orbit_state(o, t, R, V);
  eng_orbit_state(o, t + 0.3, Rs, Vs);
  rot(axis, 1e-5, Rs, P);
  rot(axis, 1e-5, Vs, Pd);
  for (int k = 0; k < 3; k++) {
    r[k] = P[k] - R[k];
    v[k] = Pd[k] - V[k];
  }
}

/* relative position error after t_end with step h; < 0 on failure */
static double run(const eng_encounter *enc, double h, double t_end)
{
  char err[512];
  eng_particles p;
  if (eng_particles_alloc(&p, 1, err, sizeof err) != ENG_OK) return -1.0;
  double r[3], v[3];
  oracle(&enc->orbit, 0.0, r, v);
  p.x[0] = r[0];
  p.y[0] = r[1];
  p.z[0] = r[2];
  p.vx[0] = v[0];
  p.vy[0] = v[1];
  p.vz[0] = v[2];
  p.m[0] = 1e20;
  p.s[0] = 1.0;
  eng_config cfg;
  eng_config_default(&cfg);
  cfg.h = h;
  cfg.tide = 1;
  cfg.orbit = enc->orbit;
  cfg.t0 = enc->t0;
  eng_sim *sim = NULL;
  double rel = -1.0;
  eng_status st = eng_sim_new(&sim, &cfg, &p, err, sizeof err);
  if (st == ENG_OK) st = eng_sim_run(sim, lround(t_end / h), NULL, 0, NULL, err, sizeof err);
  if (st == ENG_OK) {
    const eng_particles *q = eng_sim_particles(sim);
    oracle(&enc->orbit, eng_sim_time(sim), r, v);
    double d = sqrt((q->x[0] - r[0]) * (q->x[0] - r[0]) + (q->y[0] - r[1]) * (q->y[0] - r[1]) +
                    (q->z[0] - r[2]) * (q->z[0] - r[2]));
    rel = d / sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
    if (!check(fabs(eng_sim_time(sim) - t_end) <= 1e-9 * t_end, "h = %g: sim time %.9g = %.9g", h,
               eng_sim_time(sim), t_end))
      rel = -1.0;
  } else {
    check(0, "h = %g: %s", h, err);
  }
  eng_sim_free(sim);
  eng_particles_free(&p);
  return rel;
}

int main(void)
{
  check_traps();
  char err[256];
  eng_encounter_spec s;
  eng_encounter_spec_default(&s);
  s.q = 1.1 * ENG_EARTH_RADIUS;
  eng_encounter enc;
  if (eng_encounter_setup(&s, &enc, err, sizeof err) != ENG_OK) { check_bail("%s", err); }
  double t_end = 40.0 * floor(2.0 * enc.t_to_peri / 40.0);
  double e40 = run(&enc, 40.0, t_end), e20 = run(&enc, 20.0, t_end), e10 = run(&enc, 10.0, t_end);
  printf("# leapfrog relative error over %.0f s: h=40 %.3e, h=20 %.3e, h=10 %.3e; "
         "ratios %.3f %.3f\n",
         t_end, e40, e20, e10, e40 / e20, e20 / e10);
  CHECK(e40 > 0 && e20 > 0 && e10 > 0 && e40 / e20 >= 3.8 && e40 / e20 <= 4.2 && e20 / e10 >= 3.8 &&
            e20 / e10 <= 4.2,
        "leapfrog with the tide is second order in h: error ratios in [3.8, 4.2]");
  return check_done();
}
