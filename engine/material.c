/* Contact material: defaults, validation, contact duration (docs/design.md section 7). */
#include <math.h>
#include <stdio.h>
#include "engine.h"

void eng_material_default(eng_material *mat)
{
  mat->k_n = 3.9e9;
  mat->k_s = 2.0 / 7.0 * mat->k_n;
  mat->eps_n = 0.55;
  mat->eps_s = 0.55;
  mat->mu_s = 0.2;
  mat->mu_r = 1.05;
  mat->mu_t = 1.3;
  mat->beta = 0.3;
}

static eng_status bad(char *err, size_t errlen, const char *field, const char *want, double got)
{
  if (err) snprintf(err, errlen, "material.%s: must be %s, got %g", field, want, got);
  return ENG_ERR_CONFIG;
}

eng_status eng_material_check(const eng_material *mat, char *err, size_t errlen)
{
  if (!(isfinite(mat->k_n) && mat->k_n > 0))
    return bad(err, errlen, "k_n", "finite and > 0 N/m", mat->k_n);
  if (!(isfinite(mat->k_s) && mat->k_s > 0))
    return bad(err, errlen, "k_s", "finite and > 0 N/m", mat->k_s);
  if (!(isfinite(mat->eps_n) && mat->eps_n > 0 && mat->eps_n <= 1))
    return bad(err, errlen, "eps_n", "in (0, 1]", mat->eps_n);
  if (!(isfinite(mat->eps_s) && mat->eps_s > 0 && mat->eps_s <= 1))
    return bad(err, errlen, "eps_s", "in (0, 1]", mat->eps_s);
  if (!(isfinite(mat->mu_s) && mat->mu_s >= 0))
    return bad(err, errlen, "mu_s", "finite and >= 0", mat->mu_s);
  if (!(isfinite(mat->mu_r) && mat->mu_r >= 0))
    return bad(err, errlen, "mu_r", "finite and >= 0", mat->mu_r);
  if (!(isfinite(mat->mu_t) && mat->mu_t >= 0))
    return bad(err, errlen, "mu_t", "finite and >= 0", mat->mu_t);
  if (!(isfinite(mat->beta) && mat->beta >= 0))
    return bad(err, errlen, "beta", "finite and >= 0", mat->beta);
  return ENG_OK;
}

/* Smallest reduced mass over the pairs these particles can form: the two lightest free
 * particles, or the lightest free one against a fixed (infinitely heavy) particle. */
double eng_min_reduced_mass(const eng_particles *p)
{
  double m1 = INFINITY, m2 = INFINITY;
  int any_fixed = 0;
  for (size_t i = 0; i < p->n; i++) {
    if (p->fixed[i]) {
      any_fixed = 1;
      continue;
    }
    double m = p->m[i];
    if (m < m1) {
      m2 = m1;
      m1 = m;
    } else if (m < m2) {
      m2 = m;
    }
  }
  if (!isfinite(m1)) return INFINITY;           /* nothing moves */
  if (isfinite(m2)) return m1 * m2 / (m1 + m2); /* <= m1, so below any fixed pair too */
  return any_fixed ? m1 : 0.5 * m1;             /* one free particle */
}

/* t_c = sqrt(mu (pi^2 + ln^2 eps_N) / k_N): the half period of the damped normal
 * oscillator, the duration of a head-on contact (docs/design.md section 7). */
double eng_contact_time(const eng_material *mat, const eng_particles *p)
{
  double mu = eng_min_reduced_mass(p);
  double le = log(mat->eps_n);
  return sqrt(mu * (M_PI * M_PI + le * le) / mat->k_n);
}

double eng_sim_default_h(const eng_material *mat, const eng_particles *p)
{
  return eng_contact_time(mat, p) / 30.0;
}
