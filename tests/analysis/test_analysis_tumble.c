/* Tumbling flag for near-spherical and symmetric bodies (eng_shape_compute, docs/design.md 7).
 *
 * Bodies: six small spheres (s = 1 m, m = 1e9 kg) at +-A e1, +-B e2, +-C e3 of a body
 * frame turned by a generic rotation Q into the world, so the principal axes are Q's
 * columns (an off-diagonal tensor for the solver) with I_x = 2m(B^2 + C^2) + 2.4 m s^2,
 * I_y = 2m(A^2 + C^2) + ..., I_z = 2m(A^2 + B^2) + ...; and the HCP lattice ball of the
 * engine's builder (a near-sphere). Every body spins rigidly
 * (v = w x r, w_i = w), so L = I w exactly and w = I^-1 L comes back to rounding.
 *
 * Facts used (A SPD with eigenvalues I1 <= I3): the angle between w and L = I w obeys
 * sin(angle) <= (I3 - I1)/(I3 + I1) (Kantorovich / Wielandt), so a body whose moments agree
 * to 1e-4 has w within 5e-5 rad of L whatever the axis, far below tumble_angle (1 degree);
 * for w = W (e_j + e_k)/sqrt 2 the angle is atan((I_k - I_j)/(I_k + I_j)) exactly. */
#include "../common/check.h"

static double Q[3][3];

static void make_q(void)
{
  double u[3] = {1 / sqrt(14.0), 2 / sqrt(14.0), 3 / sqrt(14.0)}, t = 0.7, c = cos(t), s = sin(t);
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) Q[i][j] = (1 - c) * u[i] * u[j] + (i == j ? c : 0);
  Q[0][1] -= s * u[2];
  Q[1][0] += s * u[2];
  Q[0][2] += s * u[1];
  Q[2][0] -= s * u[1];
  Q[1][2] -= s * u[0];
  Q[2][1] += s * u[0];
}

/* body-frame vector b to the world */
static void world(const double b[3], double out[3])
{
  for (int i = 0; i < 3; i++) out[i] = Q[i][0] * b[0] + Q[i][1] * b[1] + Q[i][2] * b[2];
}

static eng_particles six(double A, double B, double C)
{
  eng_particles p = check_particles(6);
  double d[3] = {A, B, C};
  for (int k = 0; k < 6; k++) {
    double b[3] = {0, 0, 0}, w[3];
    b[k / 2] = (k % 2 ? -1 : 1) * d[k / 2];
    world(b, w);
    p.x[k] = w[0] + 2.0e5;
    p.y[k] = w[1] - 1.0e5;
    p.z[k] = w[2] + 3.0e4;
    p.s[k] = 1.0;
    p.m[k] = 1e9;
  }
  return p;
}

static void spin(eng_particles *p, const double w[3])
{
  for (size_t i = 0; i < p->n; i++) {
    double r[3] = {p->x[i], p->y[i], p->z[i]};
    p->vx[i] = w[1] * r[2] - w[2] * r[1];
    p->vy[i] = w[2] * r[0] - w[0] * r[2];
    p->vz[i] = w[0] * r[1] - w[1] * r[0];
    p->wx[i] = w[0];
    p->wy[i] = w[1];
    p->wz[i] = w[2];
  }
}

static const double W = 2 * M_PI / (4.3 * 3600);

/* spin about the body-frame direction b (normalised here) and analyse */
static eng_shape run(eng_particles *p, const double b[3], const eng_analysis_params *ap)
{
  double n = sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2]), bw[3], w[3];
  for (int k = 0; k < 3; k++) bw[k] = W * b[k] / n;
  world(bw, w);
  spin(p, w);
  eng_shape s;
  char err[256];
  if (eng_shape_compute(p, NULL, p->n, ap, &s, err, sizeof err) != ENG_OK) {
    check_bail("%s", err);
  }
  return s;
}

int main(void)
{
  check_traps();
  make_q();
  eng_analysis_params ap;
  eng_analysis_default(&ap);
  char err[256];
  CHECK(eng_analysis_check(&ap, err, sizeof err) == ENG_OK, "defaults pass the check");
  eng_analysis_params bad = ap;
  bad.tumble_angle = -1;
  CHECK(eng_analysis_check(&bad, err, sizeof err) != ENG_OK && strstr(err, "tumble_angle"),
        "tumble_angle < 0 refused: %s", err);
  bad = ap;
  bad.spin_degenerate = 1;
  CHECK(eng_analysis_check(&bad, err, sizeof err) != ENG_OK && strstr(err, "spin_degenerate"),
        "spin_degenerate = 1 refused: %s", err);
  const double tilt[3] = {0.3, -0.5, 0.81};

  /* 1. Near-sphere: B, C longer than A by 30 and 60 ppm, so (I3 - I1)/I3 ~ 6e-5 (the
   * moments agree to 1e-4). Rigid rotation about a tilted axis: not tumbling, index +1
   * (all three moments merged), angle(w, L) <= (I3 - I1)/(I3 + I1). */
  eng_particles p = six(1000.0, 1000.03, 1000.06);
  eng_shape s = run(&p, tilt, &ap);
  double an = (s.moments[2] - s.moments[0]) / s.moments[2];
  double amax = asin((s.moments[2] - s.moments[0]) / (s.moments[2] + s.moments[0]));
  printf("# near-sphere: (I3 - I1)/I3 = %.3g, index %.6f, angle %.3g rad (max %.3g)\n", an,
         s.rot_index, s.spin_angle, amax);
  CHECK(an < 1e-4 && an > 0, "near-sphere moments agree to 1e-4 (%.3g)", an);
  CHECK(!s.tumbling && s.rot_index == 1.0,
        "near-sphere, tilted rigid rotation: not tumbling, index +1");
  CHECK(s.spin_angle <= amax * (1 + 1e-6) + 1e-12,
        "angle(w, L) %.3g <= asin((I3-I1)/(I3+I1)) = %.3g", s.spin_angle, amax);
  /* the angle test alone, without merging: the raw index is ill-conditioned (anything in
   * [-1, 1]) but w stays parallel to L, so still not tumbling */
  eng_analysis_params raw = ap;
  raw.spin_degenerate = 0;
  s = run(&p, tilt, &raw);
  printf("# near-sphere, moments not merged: raw index %.6f, angle %.3g rad\n", s.rot_index,
         s.spin_angle);
  CHECK(!s.tumbling, "near-sphere without merging: not tumbling (angle %.3g < %.3g)", s.spin_angle,
        raw.tumble_angle);
  check_particles_free(&p);

  /* 2. The near-sphere: the builder's HCP ball (r = 40 m, R = 1 km), rigidly spinning
   * about a tilted axis. A lattice ball is isotropic to its surface granularity (relative
   * moment spread ~ r/R ~ 1e-2 or less): if (I3 - I1)/(I3 + I1) < sin(tumble_angle), no
   * rotation can tumble by the angle test, whatever the raw index. */
  eng_pile_params pp;
  eng_pile_default(&pp, ENG_PACK_HCP);
  eng_particles h;
  if (eng_pack_hcp(&pp, &h, err, sizeof err) != ENG_OK) check_bail("%s", err);
  double ht[3] = {0.2, 0.1, 1.0};
  s = run(&h, ht, &ap);
  double hk = (s.moments[2] - s.moments[0]) / (s.moments[2] + s.moments[0]);
  printf("# HCP ball N = %zu: moments %.6e %.6e %.6e, index %.6f, angle %.3g\n", h.n, s.moments[0],
         s.moments[1], s.moments[2], s.rot_index, s.spin_angle);
  CHECK(hk < sin(ap.tumble_angle), "HCP ball: (I3-I1)/(I3+I1) = %.3g < sin(tumble_angle)", hk);
  CHECK(!s.tumbling && fabs(s.rot_index) == 1.0,
        "HCP ball, tilted rigid spin: not tumbling, index %+.0f", s.rot_index);
  eng_particles_free(&h);

  /* 3. Clearly triaxial (A, B, C = 1000, 700, 400 m: I1 : I2 : I3 = 0.65 : 1.16 : 1.49),
   * w = W (e1 + e3)/sqrt 2 (body frame): L = W (I1 e1 + I3 e3)/sqrt 2, the angle is
   * atan((I3 - I1)/(I3 + I1)) = 0.39 rad, I_d = (I1^2 + I3^2)/(I1 + I3) lies between I1
   * and I3: tumbling, index from docs/design.md 7. And the generic tilted axis: tumbling too. */
  p = six(1000.0, 700.0, 400.0);
  const double e13[3] = {1, 0, 1};
  s = run(&p, e13, &ap);
  const double *mo = s.moments;
  double id = (mo[0] * mo[0] + mo[2] * mo[2]) / (mo[0] + mo[2]);
  double want = id >= mo[1] ? (id - mo[1]) / (mo[2] - mo[1]) : (id - mo[1]) / (mo[1] - mo[0]);
  double wang = atan((mo[2] - mo[0]) / (mo[2] + mo[0]));
  printf("# triaxial: moments %.4e %.4e %.4e, index %.9f (want %.9f), angle %.6f (want %.6f)\n",
         mo[0], mo[1], mo[2], s.rot_index, want, s.spin_angle, wang);
  CHECK(s.tumbling, "triaxial body spinning between e1 and e3: tumbling");
  CHECK(fabs(s.rot_index - want) < 1e-9, "its index %.9f = docs/design.md 7 value %.9f",
        s.rot_index, want);
  CHECK(fabs(s.spin_angle - wang) < 1e-9, "its angle(w, L) %.9f = atan((I3-I1)/(I3+I1)) = %.9f",
        s.spin_angle, wang);
  s = run(&p, tilt, &ap);
  CHECK(s.tumbling, "triaxial body, generic tilted axis: tumbling (index %.4f, angle %.3g)",
        s.rot_index, s.spin_angle);
  const double e3[3] = {0, 0, 1}, e1[3] = {1, 0, 0};
  s = run(&p, e3, &ap);
  CHECK(!s.tumbling && fabs(s.rot_index - 1) < 1e-9,
        "triaxial about e3 (largest moment): index +1, not tumbling");
  s = run(&p, e1, &ap);
  CHECK(!s.tumbling && fabs(s.rot_index + 1) < 1e-9,
        "triaxial about e1 (smallest moment): index -1, not tumbling");
  check_particles_free(&p);

  /* 4. Symmetric tops (a pair of equal moments, merged): prolate A = 1000, B = C = 500,
   * I1 < I2 = I3. Rotation about any axis in the e2-e3 plane is principal: +1. Rotation
   * at 45 degrees between e1 and e2: I_d = (I1^2 + I2^2)/(I1 + I2), index
   * 2 (I_d - I1)/(I2 - I1) - 1 = (I2 - I1)/(I1 + I2), a precessing top: tumbling. */
  p = six(1000.0, 500.0, 500.0);
  const double e23[3] = {0, 0.6, 0.8}, e12[3] = {1, 1, 0};
  s = run(&p, e23, &ap);
  CHECK(!s.tumbling && s.rot_index == 1.0,
        "prolate top, axis in the degenerate plane: index +1 (%.9f), not tumbling", s.rot_index);
  s = run(&p, e12, &ap);
  want = (s.moments[1] - s.moments[0]) / (s.moments[0] + s.moments[1]);
  CHECK(s.tumbling && fabs(s.rot_index - want) < 1e-9,
        "prolate top at 45 degrees: tumbling, index %.9f = (I2-I1)/(I1+I2) = %.9f", s.rot_index,
        want);
  check_particles_free(&p);
  /* oblate A = B = 1000, C = 500: I1 = I2 < I3; a rotation in the e1-e2 plane is -1 */
  p = six(1000.0, 1000.0, 500.0);
  const double e12b[3] = {0.8, -0.6, 0};
  s = run(&p, e12b, &ap);
  CHECK(!s.tumbling && s.rot_index == -1.0,
        "oblate top, axis in the degenerate plane: index -1 (%.9f), not tumbling", s.rot_index);
  s = run(&p, e3, &ap);
  CHECK(!s.tumbling && fabs(s.rot_index - 1) < 1e-9,
        "oblate top about its symmetry axis: index +1");
  check_particles_free(&p);
  return check_done();
}
