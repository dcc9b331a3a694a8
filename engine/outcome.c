/* The whole-run outcome (docs/design.md section 3.6): clumps and their shapes, the mass bound to
 * the largest remnant, fragments, their speeds, and the outcome class. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "engine.h"

const char *eng_outcome_class_name(eng_outcome_class c)
{
  switch (c) {
  case ENG_OUTCOME_DEFORMATION: return "deformation";
  case ENG_OUTCOME_SHEDDING: return "shedding";
  case ENG_OUTCOME_DISRUPTION: return "disruption";
  }
  return "unknown";
}

static double dist3(const double a[3], const double b[3])
{
  double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
  return sqrt(dx * dx + dy * dy + dz * dz);
}

/* Two-body energy of clump j about the LR: mu v^2/2 - G M m / d < 0 means bound. */
static int bound_to_lr(const eng_shape *lr, const eng_shape *c, double G)
{
  double d = dist3(lr->com, c->com);
  if (!(d > 0.0)) return 1; /* coincident centres of mass: inside the LR */
  double v = dist3(lr->vel, c->vel);
  double mu = lr->mass * c->mass / (lr->mass + c->mass);
  return 0.5 * mu * v * v - G * lr->mass * c->mass / d < 0.0;
}

/* Fragments (clumps above fragment_frac M0; the LR always) with their speeds relative to
 * the LR and to the fragment whose centre of mass is nearest (O(F^2), F is small). */
static eng_status fragments(eng_outcome *o, const eng_analysis_params *ap, char *err, size_t errlen)
{
  size_t nc = o->clumps.nclumps, nf = 1;
  while (nf < nc && o->shape[nf].mass > ap->fragment_frac * o->m0) nf++;
  o->fragment = calloc(nf, sizeof *o->fragment);
  if (!o->fragment) {
    if (err) snprintf(err, errlen, "outcome: out of memory");
    return ENG_ERR_NOMEM;
  }
  o->n_fragments = nf;
  double cum = 0.0;
  for (size_t f = 0; f < nf; f++) {
    eng_fragment *fr = &o->fragment[f];
    const eng_shape *s = &o->shape[f];
    fr->clump = f;
    fr->v_rel_lr = dist3(s->vel, o->shape[0].vel);
    double best = INFINITY;
    for (size_t g = 0; g < nf; g++) {
      if (g == f) continue;
      double d = dist3(s->com, o->shape[g].com);
      if (d < best) {
        best = d;
        fr->v_rel_nearest = dist3(s->vel, o->shape[g].vel);
      }
    }
    cum += s->mass;
    fr->cum_number = (double)(f + 1);
    fr->cum_mass_frac = cum / o->m0;
  }
  return ENG_OK;
}

eng_status eng_outcome_compute(const eng_particles *p, const eng_analysis_params *ap,
                               eng_outcome *o, char *err, size_t errlen)
{
  memset(o, 0, sizeof *o);
  eng_status st = eng_analysis_check(ap, err, errlen);
  if (st != ENG_OK) return st;
  if (p->n == 0) {
    if (err) snprintf(err, errlen, "outcome: no particles to analyse");
    return ENG_ERR_STATE;
  }
  st = eng_clumps_find(p, ap->link, &o->clumps, err, errlen);
  if (st != ENG_OK) return st;
  size_t nc = o->clumps.nclumps;
  o->shape = calloc(nc, sizeof *o->shape);
  o->bound = calloc(nc, sizeof *o->bound);
  if (!o->shape || !o->bound) {
    eng_outcome_free(o);
    if (err) snprintf(err, errlen, "outcome: out of memory");
    return ENG_ERR_NOMEM;
  }
  double mtot = 0.0;
  for (size_t k = 0; k < nc; k++) {
    const size_t *mem = o->clumps.member + o->clumps.start[k];
    size_t nk = o->clumps.start[k + 1] - o->clumps.start[k];
    st = eng_shape_compute(p, mem, nk, ap, &o->shape[k], err, errlen);
    if (st != ENG_OK) {
      eng_outcome_free(o);
      return st;
    }
    mtot += o->shape[k].mass;
  }
  const eng_shape *lr = &o->shape[0];
  o->m0 = ap->m0 > 0.0 ? ap->m0 : mtot;
  size_t n0 = ap->n0 > 0 ? ap->n0 : p->n;
  double mb = lr->mass;
  o->bound[0] = 1;
  for (size_t k = 1; k < nc; k++) {
    o->bound[k] = bound_to_lr(lr, &o->shape[k], ap->G);
    if (o->bound[k]) mb += o->shape[k].mass;
  }
  o->m_lr_over_m0 = lr->mass / o->m0;
  o->m_bound_over_m0 = mb / o->m0;
  o->eps_lr = lr->eps;
  o->p_lr = lr->period;
  o->p_lr_over_p0 = ap->p0 > 0.0 ? lr->period / ap->p0 : 0.0;
  o->n_lost = (long)n0 - (long)lr->n;
  if (o->n_lost <= ap->deform_max_lost)
    o->cls = ENG_OUTCOME_DEFORMATION;
  else if (o->m_lr_over_m0 < ap->disrupt_frac)
    o->cls = ENG_OUTCOME_DISRUPTION;
  else
    o->cls = ENG_OUTCOME_SHEDDING;
  st = fragments(o, ap, err, errlen);
  if (st != ENG_OK) eng_outcome_free(o);
  return st;
}

void eng_outcome_free(eng_outcome *o)
{
  if (!o) return;
  eng_clumps_free(&o->clumps);
  free(o->shape);
  free(o->bound);
  free(o->fragment);
  memset(o, 0, sizeof *o);
}
