/* Encounter set-up (docs/design.md section 3.4): planet presets, the orbit from the job's
 * encounter fields, the start point on the incoming branch, and the spin axis.
 *
 * Time convention: the run starts at t0 = 0 at distance d0 and reaches periapse at
 * t_peri = time_to_peri(d0), so sim time is orbit time (eng_config.orbit, cfg.t0 = 0). */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "engine.h"

eng_status eng_planet_preset(const char *name, eng_planet *pl, char *err, size_t errlen)
{
  if (name && strcmp(name, "earth") == 0) {
    pl->mass = ENG_EARTH_MASS;
    pl->radius = ENG_EARTH_RADIUS;
  } else if (name && strcmp(name, "jupiter") == 0) {
    pl->mass = ENG_JUPITER_MASS;
    pl->radius = ENG_JUPITER_RADIUS;
  } else {
    if (err)
      snprintf(err, errlen, "planet.name: must be \"earth\" or \"jupiter\", got \"%s\"",
               name ? name : "(null)");
    return ENG_ERR_CONFIG;
  }
  return ENG_OK;
}

void eng_encounter_spec_default(eng_encounter_spec *s)
{
  memset(s, 0, sizeof *s);
  s->planet.mass = ENG_EARTH_MASS;
  s->planet.radius = ENG_EARTH_RADIUS;
  s->d_limit = 2.5 * ENG_EARTH_RADIUS;
  s->start_factor = 10.0;
}

static eng_status bad(char *err, size_t errlen, const char *field, const char *want, double got)
{
  if (err) snprintf(err, errlen, "%s: must be %s, got %g", field, want, got);
  return ENG_ERR_CONFIG;
}

static eng_status check_spec(const eng_encounter_spec *s, char *err, size_t errlen)
{
  if (!(isfinite(s->planet.mass) && s->planet.mass > 0.0))
    return bad(err, errlen, "planet.mass", "> 0 kg", s->planet.mass);
  if (!(isfinite(s->planet.radius) && s->planet.radius > 0.0))
    return bad(err, errlen, "planet.radius", "> 0 m", s->planet.radius);
  if (!(isfinite(s->q) && s->q > 0.0)) return bad(err, errlen, "encounter.q", "> 0", s->q);
  if (s->use_e && !(isfinite(s->e) && s->e >= 0.0))
    return bad(err, errlen, "encounter.e", ">= 0", s->e);
  if (!s->use_e && !(isfinite(s->v_inf) && s->v_inf >= 0.0))
    return bad(err, errlen, "encounter.v_inf", ">= 0", s->v_inf);
  if (!(isfinite(s->start_distance) && s->start_distance >= 0.0))
    return bad(err, errlen, "encounter.start_distance", ">= 0 (0 = use start_factor)",
               s->start_distance);
  if (s->start_distance == 0.0) {
    if (!(isfinite(s->d_limit) && s->d_limit > 0.0))
      return bad(err, errlen, "encounter.d_limit", "> 0", s->d_limit);
    if (!(isfinite(s->start_factor) && s->start_factor > 0.0))
      return bad(err, errlen, "encounter.start_factor", "> 0", s->start_factor);
  }
  return ENG_OK;
}

eng_status eng_encounter_setup(const eng_encounter_spec *s, eng_encounter *enc, char *err,
                               size_t errlen)
{
  eng_status st = check_spec(s, err, errlen);
  if (st != ENG_OK) return st;
  double gm = ENG_G * s->planet.mass;
  double d0 = s->start_distance > 0.0 ? s->start_distance : s->start_factor * s->d_limit;
  const char *dfield =
      s->start_distance > 0.0 ? "encounter.start_distance" : "encounter.start_factor * d_limit";
  if (!(d0 > s->q)) {
    if (err)
      snprintf(err, errlen,
               "%s: start distance %g m must lie outside periapse "
               "q = %g m",
               dfield, d0, s->q);
    return ENG_ERR_CONFIG;
  }
  eng_orbit o;
  st = s->use_e ? eng_orbit_from_e(&o, gm, s->q, s->e, 0.0, err, errlen)
                : eng_orbit_from_vinf(&o, gm, s->q, s->v_inf, 0.0, err, errlen);
  if (st != ENG_OK) return st;
  if (o.e < 1.0 && d0 > o.q * (1.0 + o.e) / (1.0 - o.e)) {
    if (err)
      snprintf(err, errlen,
               "%s: start distance %g m lies beyond the apoapse %g m of "
               "the ellipse (e = %g)",
               dfield, d0, o.q * (1.0 + o.e) / (1.0 - o.e), o.e);
    return ENG_ERR_CONFIG;
  }
  double dt;
  st = eng_orbit_time_to_peri(&o, d0, &dt, err, errlen);
  if (st != ENG_OK) return st;
  o.t_peri = dt;
  enc->orbit = o;
  enc->t0 = 0.0;
  enc->d0 = d0;
  enc->t_to_peri = dt;
  eng_orbit_state(&o, 0.0, enc->R0, enc->V0);
  return ENG_OK;
}

void eng_spin_axis_prograde(double axis[3])
{
  axis[0] = 0.0;
  axis[1] = 0.0;
  axis[2] = 1.0;
}

/* Rotation matrix taking +z to the unit vector u (Rodrigues about z x u). */
static void rot_z_to(const double u[3], double Rm[3][3])
{
  double c = u[2];
  if (c < -1.0 + 1e-15) { /* u = -z: half turn about x */
    double f[3][3] = {{1, 0, 0}, {0, -1, 0}, {0, 0, -1}};
    memcpy(Rm, f, sizeof f);
    return;
  }
  /* k = z x u = (-u_y, u_x, 0); R = I + [k]x + [k]x^2 / (1 + c) */
  double kx = -u[1], ky = u[0], h = 1.0 / (1.0 + c);
  double g[3][3] = {
      {1.0 - h * ky * ky, h * kx * ky, ky}, {h * kx * ky, 1.0 - h * kx * kx, -kx}, {-ky, kx, c}};
  memcpy(Rm, g, sizeof g);
}

static void rotate(double Rm[3][3], double *x, double *y, double *z)
{
  double a = *x, b = *y, c = *z;
  *x = Rm[0][0] * a + Rm[0][1] * b + Rm[0][2] * c;
  *y = Rm[1][0] * a + Rm[1][1] * b + Rm[1][2] * c;
  *z = Rm[2][0] * a + Rm[2][1] * b + Rm[2][2] * c;
}

eng_status eng_particles_orient_spin(eng_particles *p, const double axis[3], char *err,
                                     size_t errlen)
{
  double n = sqrt(axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]);
  if (!(isfinite(n) && n > 0.0)) {
    if (err)
      snprintf(err, errlen,
               "body.spin_axis: must be a nonzero finite vector, got "
               "[%g, %g, %g]",
               axis[0], axis[1], axis[2]);
    return ENG_ERR_CONFIG;
  }
  double u[3] = {axis[0] / n, axis[1] / n, axis[2] / n}, Rm[3][3];
  rot_z_to(u, Rm);
  double M = 0.0, c[3] = {0, 0, 0}, v[3] = {0, 0, 0};
  for (size_t i = 0; i < p->n; i++) {
    M += p->m[i];
    c[0] += p->m[i] * p->x[i];
    c[1] += p->m[i] * p->y[i];
    c[2] += p->m[i] * p->z[i];
    v[0] += p->m[i] * p->vx[i];
    v[1] += p->m[i] * p->vy[i];
    v[2] += p->m[i] * p->vz[i];
  }
  if (!(M > 0.0)) {
    if (err) snprintf(err, errlen, "body: total mass must be > 0 to orient the spin, got %g", M);
    return ENG_ERR_STATE;
  }
  for (int k = 0; k < 3; k++) {
    c[k] /= M;
    v[k] /= M;
  }
  for (size_t i = 0; i < p->n; i++) {
    double x = p->x[i] - c[0], y = p->y[i] - c[1], z = p->z[i] - c[2];
    rotate(Rm, &x, &y, &z);
    p->x[i] = c[0] + x;
    p->y[i] = c[1] + y;
    p->z[i] = c[2] + z;
    double vx = p->vx[i] - v[0], vy = p->vy[i] - v[1], vz = p->vz[i] - v[2];
    rotate(Rm, &vx, &vy, &vz);
    p->vx[i] = v[0] + vx;
    p->vy[i] = v[1] + vy;
    p->vz[i] = v[2] + vz;
    rotate(Rm, &p->wx[i], &p->wy[i], &p->wz[i]);
  }
  return ENG_OK;
}
