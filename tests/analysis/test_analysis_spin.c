/* Spin of a rigid rotation.
 *
 * A rigid rotation with spin w about the centre of mass has v_i = V + w x r_i and
 * w_i = w, so L = sum m_i r_i x (w x r_i) + sum 0.4 m_i s_i^2 w = I w exactly (docs/design.md
 * section 7's I includes each sphere's own inertia). w = I^-1 L must therefore return the
 * imposed w up to rounding: a few ulps per term of sums of ~1e3 terms and a 3x3 solve of
 * a tensor with condition number I3/I1 < 10, i.e. far below the 1e-12 relative required.
 *
 * Rotation index: for w along a principal axis e_k, L = I_k w and I_d = |L|^2/(w.L) = I_k,
 * so the index is +1 for e_3 (short-axis mode), -1 for e_1 (long-axis mode), no
 * tumbling. For w = W (e_2 + e_3)/sqrt 2, L = W (I2 e2 + I3 e3)/sqrt 2 and
 * I_d = (I2^2 + I3^2)/(I2 + I3), so the index is (I_d - I2)/(I3 - I2) = I3/(I2 + I3),
 * about 0.5: tumbling. */
#include "../common/check.h"

static eng_particles body(void)
{
  /* random spheres (radii 20-40 m) in a tilted triaxial ellipsoid 1000 x 600 x 400 m,
   * with a bulk velocity; overlaps do not matter to the analysis */
  uint64_t seed = 42;
  size_t n = 1500;
  eng_particles p = check_particles(n);
  double c = cos(0.4), s = sin(0.4), c2 = cos(0.9), s2 = sin(0.9);
  for (size_t i = 0; i < n;) {
    double x = 2 * check_uniform(&seed) - 1, y = 2 * check_uniform(&seed) - 1,
           z = 2 * check_uniform(&seed) - 1;
    if (x * x + y * y + z * z > 1) continue;
    x *= 1000;
    y *= 600;
    z *= 400;
    /* tilt: about z by 0.4 rad, then about x by 0.9 rad */
    double x1 = c * x - s * y, y1 = s * x + c * y;
    double y2 = c2 * y1 - s2 * z, z2 = s2 * y1 + c2 * z;
    p.x[i] = x1 + 5.0e6;
    p.y[i] = y2 - 3.0e5;
    p.z[i] = z2 + 1.0e4; /* far from the origin */
    p.s[i] = 20 + 20 * check_uniform(&seed);
    p.m[i] = 3000.0 * 4.0 / 3.0 * M_PI * p.s[i] * p.s[i] * p.s[i];
    i++;
  }
  return p;
}

static void spin(eng_particles *p, const double w[3], const double V[3])
{
  for (size_t i = 0; i < p->n; i++) {
    double r[3] = {p->x[i], p->y[i], p->z[i]}; /* about the origin: any point will do */
    p->vx[i] = V[0] + w[1] * r[2] - w[2] * r[1];
    p->vy[i] = V[1] + w[2] * r[0] - w[0] * r[2];
    p->vz[i] = V[2] + w[0] * r[1] - w[1] * r[0];
    p->wx[i] = w[0];
    p->wy[i] = w[1];
    p->wz[i] = w[2];
  }
}

static double rel_err(const double a[3], const double b[3])
{
  double d = 0, n = 0;
  for (int k = 0; k < 3; k++) {
    d += (a[k] - b[k]) * (a[k] - b[k]);
    n += b[k] * b[k];
  }
  return sqrt(d / n);
}

int main(void)
{
  check_traps();
  eng_particles p = body();
  size_t *idx = malloc(p.n * sizeof *idx);
  for (size_t i = 0; i < p.n; i++) idx[i] = i;
  eng_analysis_params ap;
  eng_analysis_default(&ap);
  char err[256];
  eng_shape s0, s;
  double V[3] = {3.0, -1.0, 0.5};
  double zero[3] = {0, 0, 0};
  spin(&p, zero, zero); /* at rest: L = 0 exactly */
  CHECK(eng_shape_compute(&p, idx, p.n, &ap, &s0, err, sizeof err) == ENG_OK, "not spinning");
  CHECK(isinf(s0.period) && s0.rot_index == 1.0 && !s0.tumbling,
        "not spinning: period infinite, index +1, not tumbling");

  /* tilted generic axis */
  double W = 2 * M_PI / (4.3 * 3600);
  double w[3] = {0.3 * W, -0.5 * W, 0.81 * W};
  spin(&p, w, V);
  eng_shape_compute(&p, idx, p.n, &ap, &s, err, sizeof err);
  double e = rel_err(s.w, w);
  CHECK(e < 1e-12, "tilted w recovered: relative error %.3g < 1e-12", e);
  double wn = sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
  CHECK(fabs(s.period * wn / (2 * M_PI) - 1) < 1e-12, "period = 2 pi/|w|");
  /* spin() rotates about the origin, so the centre of mass moves at V + w x com */
  double vc[3] = {V[0] + w[1] * s.com[2] - w[2] * s.com[1],
                  V[1] + w[2] * s.com[0] - w[0] * s.com[2],
                  V[2] + w[0] * s.com[1] - w[1] * s.com[0]};
  CHECK(rel_err(s.vel, vc) < 1e-12, "centre-of-mass velocity recovered (%.3g)", rel_err(s.vel, vc));

  /* principal axes */
  for (int k = 0; k < 3; k += 2) {
    double wk[3];
    for (int d = 0; d < 3; d++) wk[d] = W * s0.axis[k][d];
    spin(&p, wk, V);
    eng_shape_compute(&p, idx, p.n, &ap, &s, err, sizeof err);
    double want = k == 2 ? 1.0 : -1.0;
    CHECK(fabs(s.rot_index - want) < 1e-9 && !s.tumbling,
          "spin along principal axis %d: index %.12f (want %+.0f), not tumbling", k + 1,
          s.rot_index, want);
    CHECK(rel_err(s.w, wk) < 1e-12, "principal-axis w recovered (%.3g)", rel_err(s.w, wk));
  }
  /* off the principal axes: w = W (e2 + e3)/sqrt 2 */
  double wo[3];
  for (int d = 0; d < 3; d++) wo[d] = W * (s0.axis[1][d] + s0.axis[2][d]) / sqrt(2.0);
  spin(&p, wo, V);
  eng_shape_compute(&p, idx, p.n, &ap, &s, err, sizeof err);
  double want = s0.moments[2] / (s0.moments[1] + s0.moments[2]);
  CHECK(fabs(s.rot_index - want) < 1e-9, "off-axis index %.12f = I3/(I2+I3) = %.12f", s.rot_index,
        want);
  CHECK(s.tumbling, "off-axis rotation flagged as tumbling");

  /* the Jacobi solver on a matrix with a repeated eigenvalue (prolate inertia) */
  double M[3][3] = {{2, 0, 0}, {0, 5, 0}, {0, 0, 5}}, Q[3][3], A[3][3], val[3], vec[3][3];
  double u[3] = {1 / sqrt(3.0), 1 / sqrt(3.0), 1 / sqrt(3.0)}, t = 1.1;
  for (int i = 0; i < 3; i++) { /* Rodrigues rotation Q, A = Q M Q^T */
    for (int j = 0; j < 3; j++) Q[i][j] = (1 - cos(t)) * u[i] * u[j] + (i == j ? cos(t) : 0);
  }
  Q[0][1] -= sin(t) * u[2];
  Q[1][0] += sin(t) * u[2];
  Q[0][2] += sin(t) * u[1];
  Q[2][0] -= sin(t) * u[1];
  Q[1][2] -= sin(t) * u[0];
  Q[2][1] += sin(t) * u[0];
  for (int i = 0; i < 3; i++) {
    for (int j = 0; j < 3; j++) {
      A[i][j] = 0;
      for (int k = 0; k < 3; k++) A[i][j] += Q[i][k] * M[k][k] * Q[j][k];
    }
  }
  eng_sym3_eigen(A, val, vec);
  double res = 0;
  for (int k = 0; k < 3; k++) {
    for (int i = 0; i < 3; i++) {
      double av = A[i][0] * vec[k][0] + A[i][1] * vec[k][1] + A[i][2] * vec[k][2];
      res = fmax(res, fabs(av - val[k] * vec[k][i]));
    }
  }
  CHECK(fabs(val[0] - 2) < 1e-13 && fabs(val[1] - 5) < 1e-13 && fabs(val[2] - 5) < 1e-13,
        "eigenvalues 2, 5, 5 (%.15g %.15g %.15g)", val[0], val[1], val[2]);
  CHECK(res < 1e-13, "eigenvector residual %.3g", res);
  double dot = fabs(vec[0][0] * Q[0][0] + vec[0][1] * Q[1][0] + vec[0][2] * Q[2][0]);
  CHECK(fabs(dot - 1) < 1e-13, "single eigenvector is Q's first column");

  /* an off-diagonal element far below rounding must neither trap (theta^2 would overflow)
   * nor disturb the eigenvalues */
  double D[3][3] = {{1, 1e-300, 0}, {1e-300, 2, 1e-200}, {0, 1e-200, 2 + 1e-15}};
  eng_sym3_eigen(D, val, vec);
  CHECK(val[0] == 1 && val[1] == 2 && val[2] == 2 + 1e-15, "tiny off-diagonals: eigenvalues "
                                                           "exact, no floating-point trap");

  free(idx);
  check_particles_free(&p);
  return check_done();
}
