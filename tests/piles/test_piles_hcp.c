/* Rubble piles (HCP part, the paper's sizes; a lattice costs milliseconds).
 *
 * N: HCP fills space at pi/(3 sqrt 2) = 0.74048, one site per 4 sqrt(2) r^3. Keeping the
 * spheres wholly inside R keeps the sites within R - r, so N ~ 0.74048 ((R - r)/r)^3;
 * keeping centres inside R gives N ~ 0.74048 (R/r)^3. The lattice-point count of a ball
 * deviates from that volume estimate by a surface term: only sites whose Voronoi cell
 * (circumradius sqrt(2) r) is cut by the sphere are in doubt, a relative band of
 * 3 * 2 sqrt(2) r / R = 8.5 r/R (51 % at r = 60 m), and cut cells fall in and out in
 * nearly equal measure, so the net term is a small fraction of that band: we allow 2.5 %
 * (1/20 of the band at r = 60 m, 1/14 at 40 m). The exact N is checked against an
 * independent enumeration of the docs/design.md section 7 formula (another loop order and bounds).
 * Packing fraction N (r/R)^3 and bulk density rho_p N (r/R)^3 follow by definition; with a
 * wanted bulk density, the particle density is bulk / packing so that M / (4/3 pi R^3)
 * equals it to rounding.
 * Lattice: every sphere at least 3r inside the surface has the 12 touching neighbours of
 * close packing, at exactly 2r (to rounding), and no pair overlaps. */
#include "../common/check.h"

static void lattice_checks(const eng_particles *p, double R, double r, const char *name)
{
  size_t bad = 0, interior = 0;
  double minsep = INFINITY;
  for (size_t i = 0; i < p->n; i++) {
    double ri = sqrt(p->x[i] * p->x[i] + p->y[i] * p->y[i] + p->z[i] * p->z[i]);
    int nb = 0;
    for (size_t j = 0; j < p->n; j++) {
      if (j == i) continue;
      double dx = p->x[i] - p->x[j];
      if (fabs(dx) > 2.5 * r) continue;
      double dy = p->y[i] - p->y[j], dz = p->z[i] - p->z[j];
      double d = sqrt(dx * dx + dy * dy + dz * dz);
      if (d < minsep) minsep = d;
      if (fabs(d - 2 * r) < 1e-9 * r) nb++;
    }
    if (ri < R - 3 * r) {
      interior++;
      bad += nb != 12;
    }
  }
  CHECK(interior > 0 && bad == 0, "%s: all %zu interior spheres have 12 touching neighbours", name,
        interior);
  CHECK(minsep >= 2 * r * (1 - 1e-12), "%s: no overlap (closest pair %.12g r)", name, minsep / r);
}

static size_t recount(double R, double r, eng_carve carve)
{
  double lim = carve == ENG_CARVE_WHOLLY ? R - r : R;
  size_t n = 0;
  for (int i = 100; i >= -100; i--) {
    for (int k = -100; k <= 100; k++) {
      for (int j = -100; j <= 100; j++) {
        double x = 2 * r * i + ((j + k) & 1) * r; /* (j+k) & 1 is (j+k) mod 2 for negatives */
        double y = sqrt(3.0) * r * j + (k & 1) * sqrt(3.0) * r / 3;
        double z = 2.0 / 3.0 * sqrt(6.0) * r * k;
        n += x * x + y * y + z * z <= lim * lim;
      }
    }
  }
  return n;
}

static void one(double r, eng_carve carve, const char *name)
{
  eng_pile_params pp;
  eng_pile_default(&pp, ENG_PACK_HCP);
  pp.particle_radius = r;
  pp.carve = carve;
  eng_particles p;
  char err[256];
  eng_status st = eng_pack_hcp(&pp, &p, err, sizeof err);
  CHECK(st == ENG_OK, "%s: built %s", name, st == ENG_OK ? "" : err);
  if (st != ENG_OK) return;
  double R = pp.body_radius, phi = M_PI / (3 * sqrt(2.0));
  double reff = carve == ENG_CARVE_WHOLLY ? R - r : R;
  double want = phi * pow(reff / r, 3);
  double pack = (double)p.n * pow(r / R, 3);
  double bulk = check_total_mass(&p) / (4.0 / 3.0 * M_PI * R * R * R);
  printf("# %s: N = %zu (volume estimate %.0f), packing %.4f, bulk %.4f g/cm^3\n", name, p.n, want,
         pack, bulk / 1000);
  CHECK(fabs(p.n / want - 1) < 0.025, "%s: N = %zu within 2.5 %% of %.0f", name, p.n, want);
  CHECK(p.n == recount(R, r, carve), "%s: N equals an independent count of the lattice", name);
  CHECK(fabs(bulk / (3340.0 * pack) - 1) < 1e-12, "%s: bulk = rho_p N (r/R)^3", name);
  double c[3] = {0, 0, 0};
  for (size_t i = 0; i < p.n; i++) {
    c[0] += p.x[i];
    c[1] += p.y[i];
    c[2] += p.z[i];
  }
  CHECK(fabs(c[0]) + fabs(c[1]) + fabs(c[2]) < 1e-9 * R * (double)p.n, "%s: centred", name);
  lattice_checks(&p, R, r, name);
  eng_particles_free(&p);
}

int main(void)
{
  check_traps();
  one(40, ENG_CARVE_WHOLLY, "r = 40 m, wholly inside (docs/design.md)");
  one(40, ENG_CARVE_CENTRE, "r = 40 m, centres inside (paper: 11,577)");
  one(60, ENG_CARVE_WHOLLY, "r = 60 m, wholly inside (docs/design.md)");
  one(60, ENG_CARVE_CENTRE, "r = 60 m, centres inside (paper: 2,953)");

  /* particle density from a wanted bulk density */
  eng_pile_params pp;
  eng_pile_default(&pp, ENG_PACK_HCP);
  pp.particle_density = 0;
  pp.bulk_density = 2470;
  eng_particles p;
  char err[256];
  CHECK(eng_pack_hcp(&pp, &p, err, sizeof err) == ENG_OK, "bulk-density mode built");
  double bulk = check_total_mass(&p) / (4.0 / 3.0 * M_PI * pow(pp.body_radius, 3));
  CHECK(fabs(bulk / 2470 - 1) < 1e-12, "bulk density 2470 kg/m^3 reproduced (%.6f)", bulk);
  eng_particles_free(&p);

  /* bad input names the field */
  pp.bulk_density = 0;
  CHECK(eng_pack_hcp(&pp, &p, err, sizeof err) == ENG_ERR_CONFIG && strstr(err, "bulk_density"),
        "no density at all: %s", err);
  eng_pile_default(&pp, ENG_PACK_HCP);
  pp.particle_radius = -40;
  CHECK(eng_pack_hcp(&pp, &p, err, sizeof err) == ENG_ERR_CONFIG && strstr(err, "particle_radius"),
        "negative radius: %s", err);

  /* the cache key: stable, complete, short */
  char k1[2048], k2[2048];
  eng_pile_default(&pp, ENG_PACK_RCP);
  int len = eng_pile_key(&pp, k1, sizeof k1);
  CHECK(len > 0 && len < 2048, "key fits (%d bytes): %s", len, k1);
  eng_pile_key(&pp, k2, sizeof k2);
  CHECK(strcmp(k1, k2) == 0, "same parameters, same key");
  double *fields[] = {&pp.body_radius,  &pp.particle_radius, &pp.particle_density,
                      &pp.mat.mu_s,     &pp.mat.beta,        &pp.period,
                      &pp.spin_axis[0], &pp.settle_frac,     &pp.rcp_k_scale};
  int differ = 1;
  for (size_t f = 0; f < sizeof fields / sizeof fields[0]; f++) {
    double keep = *fields[f];
    *fields[f] = keep * 1.0000001 + 1e-9;
    eng_pile_key(&pp, k2, sizeof k2);
    differ &= strcmp(k1, k2) != 0;
    *fields[f] = keep;
  }
  pp.seed = 2;
  eng_pile_key(&pp, k2, sizeof k2);
  differ &= strcmp(k1, k2) != 0;
  CHECK(differ, "any changed field (incl. seed) changes the key");
  /* a native build's single-precision tree settles a pile to other bits than the portable
   * one: the key names the build's tree kernels, so the two never share a cache entry */
  char want[64];
  snprintf(want, sizeof want, "tree_eps=%.17g", eng_tree_kernel_eps());
  CHECK(strstr(k1, want) != NULL, "key names the tree kernels (%s)", want);
  return check_done();
}
