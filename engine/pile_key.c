/* Pile parameters: defaults, checks, the canonical cache-key text, and the quantities
 * derived from them (packing fraction, particle density). */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "engine.h"
#include "eng_gravity.h"
#include "pile_internal.h"

void eng_pile_default(eng_pile_params *pp, eng_packing packing)
{
  memset(pp, 0, sizeof *pp);
  pp->packing = packing;
  pp->body_radius = 1000.0;
  pp->particle_radius = 40.0;
  pp->particle_density = packing == ENG_PACK_HCP ? 3340.0 : 3850.0; /* docs/design.md section 8 */
  pp->bulk_density = 0.0;
  pp->carve = packing == ENG_PACK_HCP ? ENG_CARVE_WHOLLY : ENG_CARVE_CENTRE;
  pp->seed = 1;
  eng_material_default(&pp->mat);
  pp->period = 4.3 * 3600.0;
  pp->spin_axis[2] = 1.0;
  pp->settle_frac = 1e-6;
  pp->settle_min = 200.0;
  pp->settle_max = 3000.0;
  pp->settle_drag = 100.0;
  pp->rcp_cloud = 1.4;
  pp->rcp_margin = 2.0;
  pp->rcp_k_scale = 0.01;
  pp->rcp_k_step = 1.7782794100389228; /* 10^(1/4) */
  pp->rcp_eps_n = 0.2;
  pp->rcp_drag_time = 300.0;
  pp->grav_every = 5;
  pp->theta = 0.5;
}

static eng_status bad(char *err, size_t errlen, const char *field, const char *want, double got)
{
  if (err) snprintf(err, errlen, "body.%s: must be %s, got %g", field, want, got);
  return ENG_ERR_CONFIG;
}

#define POS(f) (pp->f > 0.0 && isfinite(pp->f))

eng_status eng_pile_check(const eng_pile_params *pp, char *err, size_t errlen)
{
  if (pp->packing != ENG_PACK_HCP && pp->packing != ENG_PACK_RCP)
    return bad(err, errlen, "packing", "hcp (0) or rcp (1)", (double)pp->packing);
  if (!POS(body_radius)) return bad(err, errlen, "radius", "> 0 m", pp->body_radius);
  if (!POS(particle_radius))
    return bad(err, errlen, "particle_radius", "> 0 m", pp->particle_radius);
  if (pp->particle_radius > pp->body_radius)
    return bad(err, errlen, "particle_radius", "<= body.radius", pp->particle_radius);
  if (!(pp->particle_density >= 0.0) || !isfinite(pp->particle_density))
    return bad(err, errlen, "particle_density", ">= 0 kg/m^3", pp->particle_density);
  if (pp->particle_density == 0.0 && !POS(bulk_density))
    return bad(err, errlen, "bulk_density", "> 0 kg/m^3 when particle_density is not given",
               pp->bulk_density);
  if (pp->carve != ENG_CARVE_WHOLLY && pp->carve != ENG_CARVE_CENTRE)
    return bad(err, errlen, "carve", "0 (wholly inside) or 1 (centre inside)", (double)pp->carve);
  if (!(pp->period >= 0.0) || !isfinite(pp->period))
    return bad(err, errlen, "period", ">= 0 s", pp->period);
  if (pp->spin_principal != 0 && pp->spin_principal != 1)
    return bad(err, errlen, "spin_principal", "0 or 1", (double)pp->spin_principal);
  double ax = sqrt(pp->spin_axis[0] * pp->spin_axis[0] + pp->spin_axis[1] * pp->spin_axis[1] +
                   pp->spin_axis[2] * pp->spin_axis[2]);
  if (!(ax > 0.0) || !isfinite(ax)) return bad(err, errlen, "spin_axis", "a non-zero vector", ax);
  if (!POS(settle_frac)) return bad(err, errlen, "settle_frac", "> 0", pp->settle_frac);
  if (!(pp->settle_min >= 0.0)) return bad(err, errlen, "settle_min", ">= 0 s", pp->settle_min);
  if (!(pp->settle_max >= pp->settle_min) || !isfinite(pp->settle_max))
    return bad(err, errlen, "settle_max", ">= settle_min", pp->settle_max);
  if (!(pp->settle_drag >= 0.0) || !isfinite(pp->settle_drag))
    return bad(err, errlen, "settle_drag", ">= 0 s", pp->settle_drag);
  if (!(pp->rcp_cloud > 1.0) || !isfinite(pp->rcp_cloud))
    return bad(err, errlen, "rcp_cloud", "> 1", pp->rcp_cloud);
  if (!(pp->rcp_margin >= 0.0) || !isfinite(pp->rcp_margin))
    return bad(err, errlen, "rcp_margin", ">= 0", pp->rcp_margin);
  if (!(pp->rcp_k_scale > 0.0 && pp->rcp_k_scale <= 1.0))
    return bad(err, errlen, "rcp_k_scale", "in (0, 1]", pp->rcp_k_scale);
  if (!(pp->rcp_k_step > 1.0) || !isfinite(pp->rcp_k_step))
    return bad(err, errlen, "rcp_k_step", "> 1", pp->rcp_k_step);
  if (!(pp->rcp_eps_n > 0.0 && pp->rcp_eps_n <= 1.0))
    return bad(err, errlen, "rcp_eps_n", "in (0, 1]", pp->rcp_eps_n);
  if (!POS(rcp_drag_time)) return bad(err, errlen, "rcp_drag_time", "> 0 s", pp->rcp_drag_time);
  if (pp->grav_every < 1) return bad(err, errlen, "grav_every", ">= 1", pp->grav_every);
  if (!(pp->theta > 0.0 && pp->theta <= 1.0))
    return bad(err, errlen, "theta", "in (0, 1]", pp->theta);
  return eng_material_check(&pp->mat, err, errlen);
}

int eng_pile_key(const eng_pile_params *pp, char *buf, size_t len)
{
  const eng_material *m = &pp->mat;
  return snprintf(
      buf, len,
      "pile v%s phys v%s packing=%s body_radius=%.17g particle_radius=%.17g "
      "particle_density=%.17g bulk_density=%.17g carve=%d seed=%llu "
      "k_n=%.17g k_s=%.17g eps_n=%.17g eps_s=%.17g mu_s=%.17g mu_r=%.17g mu_t=%.17g "
      "beta=%.17g period=%.17g spin_axis=%.17g,%.17g,%.17g settle_frac=%.17g "
      "settle_min=%.17g settle_max=%.17g settle_drag=%.17g rcp_cloud=%.17g rcp_margin=%.17g "
      "rcp_k_scale=%.17g rcp_k_step=%.17g rcp_eps_n=%.17g rcp_drag_time=%.17g grav_every=%d "
      "theta=%.17g "
      "tree_eps=%.17g%s",
      ENG_PILE_VERSION, ENG_PHYSICS_VERSION, pp->packing == ENG_PACK_HCP ? "hcp" : "rcp",
      pp->body_radius, pp->particle_radius, pp->particle_density, pp->bulk_density, (int)pp->carve,
      (unsigned long long)pp->seed, m->k_n, m->k_s, m->eps_n, m->eps_s, m->mu_s, m->mu_r, m->mu_t,
      m->beta, pp->period, pp->spin_axis[0], pp->spin_axis[1], pp->spin_axis[2], pp->settle_frac,
      pp->settle_min, pp->settle_max, pp->settle_drag, pp->rcp_cloud, pp->rcp_margin,
      pp->rcp_k_scale, pp->rcp_k_step, pp->rcp_eps_n, pp->rcp_drag_time, pp->grav_every, pp->theta,
      eng_tree_kernel_eps(), /* the build's tree kernels settle the pile to other bits */
      pp->spin_principal ? " spin_principal=1" : "");
}

double eng_pile_packing(const eng_pile_params *pp, size_t n)
{
  double q = pp->particle_radius / pp->body_radius;
  return (double)n * q * q * q;
}

void eng_pile_set_density(const eng_pile_params *pp, eng_particles *p)
{
  double rho = pp->particle_density > 0.0 ? pp->particle_density
                                          : pp->bulk_density / eng_pile_packing(pp, p->n);
  for (size_t i = 0; i < p->n; i++) {
    p->m[i] = rho * 4.0 / 3.0 * M_PI * p->s[i] * p->s[i] * p->s[i];
  }
}

void eng_pile_recentre(eng_particles *p)
{
  double m = 0, c[3] = {0, 0, 0}, v[3] = {0, 0, 0};
  for (size_t i = 0; i < p->n; i++) {
    m += p->m[i];
    c[0] += p->m[i] * p->x[i];
    c[1] += p->m[i] * p->y[i];
    c[2] += p->m[i] * p->z[i];
    v[0] += p->m[i] * p->vx[i];
    v[1] += p->m[i] * p->vy[i];
    v[2] += p->m[i] * p->vz[i];
  }
  for (int d = 0; d < 3; d++) {
    c[d] /= m;
    v[d] /= m;
  }
  for (size_t i = 0; i < p->n; i++) {
    p->x[i] -= c[0];
    p->y[i] -= c[1];
    p->z[i] -= c[2];
    p->vx[i] -= v[0];
    p->vy[i] -= v[1];
    p->vz[i] -= v[2];
  }
}

void eng_pile_report_basic(const eng_pile_params *pp, const eng_particles *p, eng_pile_report *rep)
{
  double m = 0;
  for (size_t i = 0; i < p->n; i++) m += p->m[i];
  double R = pp->body_radius;
  rep->n = p->n;
  rep->mass = m;
  rep->packing_fraction = eng_pile_packing(pp, p->n);
  rep->particle_density = p->n ? p->m[0] / (4.0 / 3.0 * M_PI * pow(p->s[0], 3)) : 0.0;
  rep->bulk_density = m / (4.0 / 3.0 * M_PI * R * R * R);
}
