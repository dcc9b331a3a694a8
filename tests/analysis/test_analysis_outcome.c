/* Whole-run outcome and bound-particle tracking.
 *
 * Scene: a largest remnant (6^3 touching spheres, at rest, spinning rigidly with period
 * P about z), clump B (2^3 spheres) at d_B = 2000 m moving at 0.5 v_esc, clump C (2^3)
 * at d_C = 3000 m on the other side at 2 v_esc, and one lone sphere 1e5 m away at 10 m/s.
 * Two-body energy mu v^2/2 - G M m/d < 0 exactly when v^2 < v_esc^2 = 2 G (M + m)/d, so B
 * is bound and C is not (factors 4 from the threshold: rounding cannot decide); the lone
 * sphere's v_esc is ~ sqrt(2 * 6.7e-11 * 1.7e11 / 1e5) = 0.015 m/s << 10 m/s: unbound.
 * Masses: every sphere is m, so M_lr/M0 = 216/233, M_bound/M0 = 224/233; B and C carry
 * 8/233 = 3.4 % > 1 %: fragments; the lone sphere 0.43 %: not. 17 particles left the LR,
 * so the class is shedding for disrupt_frac = 0.9 (216/233 = 0.927) and disruption for
 * 0.95; all particles in one clump is deformation.
 * Fragment speeds: B's nearest fragment is the LR (2000 m vs 5000 m to C), C's too.
 * Tracking: the LR's members followed by id after shuffling the particle order must give
 * bit-for-bit the LR's shape, because both sum over the same particles in id order. */
#include "../common/check.h"

static const double R = 40.0, RHO = 3000.0;

static size_t cube(eng_particles *p, size_t n, int side, double cx, double v)
{
  double m = RHO * 4.0 / 3.0 * M_PI * R * R * R;
  for (int i = 0; i < side; i++) {
    for (int j = 0; j < side; j++) {
      for (int k = 0; k < side; k++) {
        p->x[n] = cx + 2 * R * (i - 0.5 * (side - 1));
        p->y[n] = 2 * R * (j - 0.5 * (side - 1));
        p->z[n] = 2 * R * (k - 0.5 * (side - 1));
        p->vx[n] = v;
        p->s[n] = R;
        p->m[n] = m;
        n++;
      }
    }
  }
  return n;
}

int main(void)
{
  check_traps();
  double m = RHO * 4.0 / 3.0 * M_PI * R * R * R, M = 216 * m, P = 4.3 * 3600;
  double vB = 0.5 * sqrt(2 * ENG_G * (M + 8 * m) / 2000.0);
  double vC = 2.0 * sqrt(2 * ENG_G * (M + 8 * m) / 3000.0);
  eng_particles p = check_particles(233);
  size_t n = cube(&p, 0, 6, 0.0, 0.0);
  double W = 2 * M_PI / P;
  for (size_t i = 0; i < n; i++) {
    p.vx[i] = -W * p.y[i];
    p.vy[i] = W * p.x[i];
    p.wz[i] = W;
  }
  n = cube(&p, n, 2, 2000.0, vB);
  n = cube(&p, n, 2, -3000.0, -vC);
  p.x[n] = 1e5;
  p.vy[n] = 10;
  p.s[n] = R;
  p.m[n] = m;
  n++;
  check_particles_shuffle(&p, 9);

  eng_analysis_params ap;
  eng_analysis_default(&ap);
  ap.p0 = P / 2;
  eng_outcome o;
  char err[256];
  eng_status st = eng_outcome_compute(&p, &ap, &o, err, sizeof err);
  CHECK(st == ENG_OK, "outcome computed %s", st == ENG_OK ? "" : err);
  CHECK(o.clumps.nclumps == 4, "four clumps (%zu)", o.clumps.nclumps);
  CHECK(o.shape[0].n == 216 && o.shape[1].n == 8 && o.shape[2].n == 8 && o.shape[3].n == 1,
        "clump sizes 216, 8, 8, 1");
  CHECK(fabs(o.m_lr_over_m0 - 216.0 / 233) < 1e-14, "M_lr/M0 = 216/233 (%.15f)", o.m_lr_over_m0);
  CHECK(fabs(o.m_bound_over_m0 - 224.0 / 233) < 1e-14, "M_bound/M0 = 224/233 (%.15f)",
        o.m_bound_over_m0);
  /* B and C have equal mass: the tie goes to the smaller id; B's ids are 216..223 */
  int b =
      p.id[o.clumps.member[o.clumps.start[1]]] < p.id[o.clumps.member[o.clumps.start[2]]] ? 1 : 2;
  CHECK(b == 1, "equal-mass tie broken by the smallest id");
  CHECK(o.bound[1] == 1 && o.bound[2] == 0 && o.bound[3] == 0, "B bound, C and the lone "
                                                               "sphere not");
  CHECK(o.cls == ENG_OUTCOME_SHEDDING && o.n_lost == 17, "class shedding, 17 lost (%s, %ld)",
        eng_outcome_class_name(o.cls), o.n_lost);
  CHECK(fabs(o.p_lr / P - 1) < 1e-12 && fabs(o.p_lr_over_p0 - 2) < 1e-12, "P_lr = P, P_lr/P0 = 2");
  CHECK(o.n_fragments == 3, "three fragments above 1 %% of M0 (%zu)", o.n_fragments);
  if (o.n_fragments == 3) {
    eng_fragment *f = o.fragment;
    CHECK(f[0].v_rel_lr == 0 && fabs(f[1].v_rel_lr - vB) < 1e-12 * vB &&
              fabs(f[2].v_rel_lr - vC) < 1e-12 * vC,
          "speeds relative to the LR");
    CHECK(fabs(f[0].v_rel_nearest - vB) < 1e-12 * vB &&
              fabs(f[1].v_rel_nearest - vB) < 1e-12 * vB &&
              fabs(f[2].v_rel_nearest - vC) < 1e-12 * vC,
          "speeds relative to the nearest fragment");
    CHECK(f[2].cum_number == 3 && fabs(f[1].cum_mass_frac - 224.0 / 233) < 1e-14,
          "cumulative distribution");
  }
  eng_outcome_free(&o);
  ap.disrupt_frac = 0.95;
  eng_outcome_compute(&p, &ap, &o, err, sizeof err);
  CHECK(o.cls == ENG_OUTCOME_DISRUPTION, "disrupt_frac 0.95: disruption");
  ap.deform_max_lost = 17;
  eng_outcome_free(&o);
  eng_outcome_compute(&p, &ap, &o, err, sizeof err);
  CHECK(o.cls == ENG_OUTCOME_DEFORMATION, "deform_max_lost 17: deformation");

  /* tracking the LR after a shuffle and a rigid translation */
  eng_track t;
  CHECK(eng_track_from_clump(&t, &p, &o.clumps, 0, err, sizeof err) == ENG_OK, "track made");
  eng_shape lr = o.shape[0], ts;
  check_particles_shuffle(&p, 77);
  st = eng_track_shape(&t, &p, &ap, &ts, err, sizeof err);
  CHECK(st == ENG_OK && ts.n == 216, "tracked shape computed");
  CHECK(ts.mass == lr.mass && ts.w[2] == lr.w[2] && ts.eps == lr.eps && ts.a == lr.a,
        "tracked shape is bit-for-bit the LR's");
  eng_particles q = p;
  q.n = 100; /* an earlier state lacking some tracked particles */
  CHECK(eng_track_shape(&t, &q, &ap, &ts, err, sizeof err) == ENG_ERR_STATE, "missing ids: %s",
        err);
  eng_track_free(&t);
  uint64_t dup[3] = {1, 5, 1};
  CHECK(eng_track_new(&t, dup, 3, err, sizeof err) == ENG_ERR_CONFIG, "duplicate ids: %s", err);
  eng_outcome_free(&o);

  /* everything in one clump: deformation */
  eng_analysis_default(&ap);
  p.n = 216;
  eng_particles lr_only = check_particles(216);
  n = cube(&lr_only, 0, 6, 0.0, 0.0);
  eng_outcome_compute(&lr_only, &ap, &o, err, sizeof err);
  CHECK(o.cls == ENG_OUTCOME_DEFORMATION && o.n_fragments == 1 && o.m_lr_over_m0 == 1.0,
        "one clump: deformation, one fragment, M_lr/M0 = 1");
  eng_outcome_free(&o);
  check_particles_free(&lr_only);
  p.n = 233;
  check_particles_free(&p);
  return check_done();
}
