/* Ellipsoids carved from an HCP lattice with known semi-axes.
 *
 * Lattice (docs/design.md section 7, spheres of radius r): dx = 2r, dy = sqrt(3) r,
 * dz = (2/3) sqrt(6) r, x = i dx + ((j + k) mod 2) dx/2, y = j dy + (k mod 2) dy/3,
 * z = k dz. We keep every sphere whose CENTRE lies inside the ellipsoid (A, B, C), centred
 * on a lattice site, then rotate the body by a known tilted rotation.
 *
 * Extent axes, expected within one particle radius of (A, B, C):
 *  - upper bound: a centre inside the ellipsoid has |x| <= A, so half the extent along the
 *    ellipsoid's axis is at most A + r;
 *  - lower bound: near the tip (A, 0, 0) the rows j = 0 and j = 1 (offset by dx/2 = r, at
 *    y = dy) hold sites every r in x, so the outermost site is within r + delta of A,
 *    delta = A dy^2 / (2 B^2) the tip's recession at y = dy: half-extent >= A + r - r -
 *    delta. Along y, sites of the layers k = 0, +-1 come every dy/3 ... 2dy/3 <= 1.155 r;
 *    along z the layers are dz = 1.633 r apart: half-extent >= C + r - 1.633 r - delta.
 *  So every extent axis lies in [axis - 0.633 r - delta, axis + r]: within one radius when
 *  delta < 0.37 r, which holds for the sizes below (A = 1000, B, C >= 400, r = 19:
 *  delta = 1000 * 3 * 361 / (2 * 160000) m = 3.4 m = 0.18 r). r = 19 m rather than 20 m
 *  keeps lattice sites off the ellipsoid's tips (A / 2r = 25 would put one exactly on the
 *  surface, making the upper bound an equality decided by rounding).
 *  Principal axes of the carved lattice deviate from the ellipsoid's by angles of the order
 *  of the lattice's relative asymmetry; the extent changes by ~A theta^2, negligible.
 *
 * Equivalent-ellipsoid axes, ratios within 3 %: a uniform ellipsoid has
 * A1 = M (B^2 + C^2)/5 etc., so the formula returns its axes exactly; the lattice samples
 * the ellipsoid's volume uniformly (one site per Voronoi cell of volume 4 sqrt(2) r^3), with
 * a surface sampling error of relative order (r / C) ~ 5 % at worst on a single moment and
 * much less on average, and each sphere's own 0.4 m r^2 adds r^2 to every a_eq^2
 * (relative (r/C)^2/2 = 0.1 %). The 3 % bound is the acceptance criterion. */
#include "../common/check.h"

static void rotation(double R[3][3])
{
  /* rotation about the unit axis (1, 2, 3)/sqrt(14) by 0.7 rad (Rodrigues) */
  double u[3] = {1 / sqrt(14.0), 2 / sqrt(14.0), 3 / sqrt(14.0)}, t = 0.7;
  double c = cos(t), s = sin(t);
  for (int i = 0; i < 3; i++) {
    for (int j = 0; j < 3; j++) R[i][j] = (1 - c) * u[i] * u[j] + (i == j ? c : 0.0);
  }
  R[0][1] -= s * u[2];
  R[1][0] += s * u[2];
  R[0][2] += s * u[1];
  R[2][0] -= s * u[1];
  R[1][2] -= s * u[0];
  R[2][1] += s * u[0];
}

static eng_particles carve(double A, double B, double C, double r)
{
  double dx = 2 * r, dy = sqrt(3.0) * r, dz = 2.0 / 3.0 * sqrt(6.0) * r;
  int ni = (int)(A / dx) + 2, nj = (int)(B / dy) + 2, nk = (int)(C / dz) + 2;
  size_t cap = (size_t)(2 * ni + 1) * (size_t)(2 * nj + 1) * (size_t)(2 * nk + 1);
  eng_particles p = check_particles(cap);
  double R[3][3];
  rotation(R);
  size_t n = 0;
  for (int k = -nk; k <= nk; k++) {
    for (int j = -nj; j <= nj; j++) {
      for (int i = -ni; i <= ni; i++) {
        double x = i * dx + (((j + k) % 2 + 2) % 2) * dx / 2;
        double y = j * dy + ((k % 2 + 2) % 2) * dy / 3, z = k * dz;
        if (x * x / (A * A) + y * y / (B * B) + z * z / (C * C) > 1.0) continue;
        double q[3] = {x, y, z};
        p.x[n] = R[0][0] * q[0] + R[0][1] * q[1] + R[0][2] * q[2];
        p.y[n] = R[1][0] * q[0] + R[1][1] * q[1] + R[1][2] * q[2];
        p.z[n] = R[2][0] * q[0] + R[2][1] * q[1] + R[2][2] * q[2];
        p.s[n] = r;
        p.m[n] = 3340.0 * 4.0 / 3.0 * M_PI * r * r * r;
        n++;
      }
    }
  }
  p.n = n;
  return p;
}

static void one(double A, double B, double C, double r, const char *name)
{
  eng_particles p = carve(A, B, C, r);
  size_t *idx = malloc(p.n * sizeof *idx);
  for (size_t i = 0; i < p.n; i++) idx[i] = i;
  eng_analysis_params ap;
  eng_analysis_default(&ap);
  eng_shape s;
  char err[256];
  eng_status st = eng_shape_compute(&p, idx, p.n, &ap, &s, err, sizeof err);
  CHECK(st == ENG_OK, "%s: shape computed (%s)", name, st == ENG_OK ? "" : err);
  printf("# %s: N = %zu, extent (%.2f, %.2f, %.2f) m, equivalent (%.2f, %.2f, %.2f) m\n", name, p.n,
         s.a, s.b, s.c, s.a_eq, s.b_eq, s.c_eq);
  CHECK(fabs(s.a - A) <= r, "%s: a = %.3f within r of %g", name, s.a, A);
  CHECK(fabs(s.b - B) <= r, "%s: b = %.3f within r of %g", name, s.b, B);
  CHECK(fabs(s.c - C) <= r, "%s: c = %.3f within r of %g", name, s.c, C);
  double r2 = s.b_eq / s.a_eq, r1 = s.c_eq / s.a_eq;
  CHECK(fabs(r2 / (B / A) - 1) <= 0.03, "%s: b_eq/a_eq = %.4f within 3 %% of %.4f", name, r2,
        B / A);
  CHECK(fabs(r1 / (C / A) - 1) <= 0.03, "%s: c_eq/a_eq = %.4f within 3 %% of %.4f", name, r1,
        C / A);
  /* the longest principal axis (smallest moment) must be the rotated x axis */
  double R[3][3];
  rotation(R);
  double dot = fabs(s.axis[0][0] * R[0][0] + s.axis[0][1] * R[1][0] + s.axis[0][2] * R[2][0]);
  CHECK(dot > 0.999, "%s: long axis along the rotated x axis (|cos| = %.6f)", name, dot);
  /* alpha and eps follow from the extent axes by definition */
  CHECK(fabs(s.eps - (1 - 0.5 * (s.c / s.a + s.b / s.a))) < 1e-15, "%s: eps definition", name);
  free(idx);
  check_particles_free(&p);
}

/* An HCP ball centred on a site has 3-fold symmetry about the lattice's z axis, so two
 * principal moments are equal and every direction in their plane is principal; its width
 * is not the same in every such direction (corners vs faces). The analysis then takes the
 * widest direction (searched to 0.125 degree after a 5 degree scan: a is found to
 * a (1 - cos 0.125 deg) = 2.4e-6 a when the scan lands on the right peak, and b,
 * perpendicular to it, moves by at most |dW/dtheta| 0.125 deg <= 0.0022 a; we allow
 * 4e-5 a for a in case a peak narrower than 5 degrees is missed by one step), so rotating
 * the body about that axis must not change a, b, c beyond those bounds. */
static void degenerate_invariance(void)
{
  eng_particles p = carve(600, 600, 600, 19), q = check_particles(p.n);
  double R[3][3];
  rotation(R);
  double u[3] = {R[0][2], R[1][2], R[2][2]}; /* the lattice z axis, tilted */
  size_t *idx = malloc(p.n * sizeof *idx);
  for (size_t i = 0; i < p.n; i++) idx[i] = i;
  eng_analysis_params ap;
  eng_analysis_default(&ap);
  char err[256];
  eng_shape s0, s;
  eng_shape_compute(&p, idx, p.n, &ap, &s0, err, sizeof err);
  double worst_a = 0, worst_b = 0, worst_c = 0;
  for (int k = 1; k <= 5; k++) {
    double t = 0.37 * k, c = cos(t), sn = sin(t);
    for (size_t i = 0; i < p.n; i++) { /* Rodrigues rotation of each position about u */
      double r[3] = {p.x[i], p.y[i], p.z[i]};
      double d = u[0] * r[0] + u[1] * r[1] + u[2] * r[2];
      double x[3] = {u[1] * r[2] - u[2] * r[1], u[2] * r[0] - u[0] * r[2],
                     u[0] * r[1] - u[1] * r[0]};
      q.x[i] = r[0] * c + x[0] * sn + u[0] * d * (1 - c);
      q.y[i] = r[1] * c + x[1] * sn + u[1] * d * (1 - c);
      q.z[i] = r[2] * c + x[2] * sn + u[2] * d * (1 - c);
      q.m[i] = p.m[i];
      q.s[i] = p.s[i];
    }
    eng_shape_compute(&q, idx, q.n, &ap, &s, err, sizeof err);
    worst_a = fmax(worst_a, fabs(s.a - s0.a));
    worst_b = fmax(worst_b, fabs(s.b - s0.b));
    worst_c = fmax(worst_c, fabs(s.c - s0.c));
  }
  printf("# degenerate ball: a b c = %.3f %.3f %.3f, moments %.9e %.9e %.9e\n", s0.a, s0.b, s0.c,
         s0.moments[0], s0.moments[1], s0.moments[2]);
  CHECK(worst_a <= 4e-5 * s0.a + 1e-9 && worst_b <= 0.0022 * s0.a && worst_c <= 1e-9 * s0.a,
        "degenerate moments: extents invariant under rotation about the symmetry axis "
        "(max changes %.2e, %.2e, %.2e m)",
        worst_a, worst_b, worst_c);
  free(idx);
  check_particles_free(&p);
  check_particles_free(&q);
}

int main(void)
{
  check_traps();
  degenerate_invariance();
  one(1000, 700, 500, 19, "triaxial 1:0.7:0.5");
  one(1000, 400, 400, 19, "prolate 1:0.4:0.4");
  return check_done();
}
