/* Rubble piles (RCP part, reduced N; the paper's N is in test_piles_paper, suite slow).
 *
 * Packing: frictionless spheres collapsed under gravity jam at random close packing,
 * phi ~ 0.64 (Scott & Kilgour 0.637; O'Hern et al. 2003: 0.639). Carving centres inside R
 * makes N (r/R)^3 an unbiased estimate of it; at r = 100 m (N ~ 640) the Poisson scatter
 * of a count would be 1/sqrt(N) = 4 % (jammed packings are hyperuniform, so the real scatter
 * is smaller), and the few surface spheres dropped for lack of support lower it by ~1 %:
 * we require 0.60 <= phi <= 0.68, which a loose random packing (~0.55-0.60) or a packing
 * that never collapsed fails.
 * Overlap: settled at the material's k_N = 3.9e9 N/m the central contact force ~ P_c (2r)^2
 * with P_c = (2 pi/3) G rho^2 R^2 ~ 850 Pa gives x ~ 3.4e7 N / 3.9e9 N/m ~ 1e-4 r; force
 * chains carry a few times the mean: we require < 1e-3 r.
 * Density: with a wanted bulk density the particle density is bulk / packing, so
 * M / (4/3 pi R^3) equals it to rounding (1e-12).
 * Determinism: the builder uses its own generator and a single-threaded engine, so the
 * same parameters give the same bits, and another seed gives another packing. */
#include "../common/check.h"

static eng_status build(double r, uint64_t seed, double bulk, eng_particles *p,
                        eng_pile_report *rep, char *err)
{
  eng_pile_params pp;
  eng_pile_default(&pp, ENG_PACK_RCP);
  pp.particle_radius = r;
  pp.seed = seed;
  if (bulk > 0) {
    pp.particle_density = 0;
    pp.bulk_density = bulk;
  }
  return eng_pack_rcp(&pp, p, rep, NULL, NULL, err, 256);
}

static int same_bits(const eng_particles *a, const eng_particles *b)
{
  if (a->n != b->n) return 0;
  return !memcmp(a->x, b->x, a->n * sizeof *a->x) && !memcmp(a->y, b->y, a->n * sizeof *a->y) &&
         !memcmp(a->z, b->z, a->n * sizeof *a->z) && !memcmp(a->m, b->m, a->n * sizeof *a->m);
}

int main(void)
{
  check_traps();
  char err[256];
  eng_particles p, q, s;
  eng_pile_report rep;
  eng_status st = build(100, 1, 0, &p, &rep, err);
  CHECK(st == ENG_OK, "r = 100 m built %s", st == ENG_OK ? "" : err);
  if (st != ENG_OK) return 1;
  printf("# r = 100 m: N = %zu, packing %.4f, bulk %.4f g/cm^3, collapse %.0f s simulated, "
         "%ld steps\n",
         rep.n, rep.packing_fraction, rep.bulk_density / 1000, rep.collapse_time, rep.steps);
  CHECK(rep.packing_fraction >= 0.60 && rep.packing_fraction <= 0.68,
        "packing fraction %.4f in [0.60, 0.68]", rep.packing_fraction);
  double ov = check_max_overlap(&p);
  CHECK(ov < 1e-3, "largest overlap %.2e r < 1e-3 r", ov);
  int ids = 1;
  for (size_t i = 0; i < p.n; i++) ids &= p.id[i] == i;
  CHECK(ids, "ids 0..N-1");
  double R = 1000.0, M = check_total_mass(&p);
  CHECK(fabs(rep.bulk_density / (M / (4.0 / 3.0 * M_PI * R * R * R)) - 1) < 1e-12 &&
            fabs(rep.bulk_density / (3850 * rep.packing_fraction) - 1) < 1e-12,
        "bulk density = rho_p * packing");
  eng_particles_free(&p);

  CHECK(build(150, 7, 2470, &p, &rep, err) == ENG_OK, "r = 150 m, bulk 2.47 g/cm^3 built");
  M = check_total_mass(&p);
  CHECK(fabs(M / (4.0 / 3.0 * M_PI * R * R * R) / 2470 - 1) < 1e-12,
        "bulk density 2470 kg/m^3 reproduced (particle density %.1f)", rep.particle_density);
  CHECK(build(150, 7, 2470, &q, &rep, err) == ENG_OK && same_bits(&p, &q),
        "same parameters: same bits");
  CHECK(build(150, 8, 2470, &s, &rep, err) == ENG_OK && !same_bits(&p, &s),
        "another seed: another packing");
  eng_particles_free(&p);
  eng_particles_free(&q);
  eng_particles_free(&s);
  return check_done();
}
