/* Far-apart clusters: after a disruption fragments spread over thousands of km,
 * so the cell grid must be hashed: memory grows with N, never with the bounding box. Two
 * dense clusters of 500 spheres (r ~ 1 m) 1e7 m apart: a dense grid of 2 m cells would
 * need (5e6)^1 cells along the line joining them even in 1-D; the sim must hold less than
 * 4 kB per particle in all (particles, pairs, grid), and its contacts must still equal the
 * brute-force set, cluster by cluster. A third particle far off-axis (1e7 m in y and z)
 * makes the box 3-D. */
#include "tc.h"

int main(void)
{
  check_traps();
  const size_t n = 1001;
  eng_particles p;
  tc_alloc(&p, n);
  for (size_t i = 0; i < n - 1; i++) {
    double off = i < n / 2 ? 0 : 1e7;
    p.x[i] = off + 12 * tc_uniform();
    p.y[i] = 12 * tc_uniform();
    p.z[i] = 12 * tc_uniform();
    p.s[i] = 0.8 + 0.4 * tc_uniform();
    p.m[i] = 1;
  }
  p.x[n - 1] = 5e6;
  p.y[n - 1] = 1e7;
  p.z[n - 1] = -1e7;
  p.s[n - 1] = 1;
  p.m[n - 1] = 1;
  eng_config cfg;
  eng_config_default(&cfg);
  cfg.mat.k_n = 1e4;
  cfg.mat.k_s = 2e3;
  cfg.h = eng_sim_default_h(&cfg.mat, &p);
  eng_sim *sim = tc_new(&cfg, &p);
  size_t bytes = eng_sim_memory_bytes(sim);
  printf("# %zu bytes for %zu particles (%.0f per particle)\n", bytes, n, (double)bytes / n);
  check(bytes < 4096 * n, "memory grows with N, not with the 1e7 m box");
  /* brute force, by id */
  const eng_particles *q = eng_sim_particles(sim);
  size_t nb = 0;
  for (size_t i = 0; i < n; i++)
    for (size_t j = i + 1; j < n; j++) {
      double rx = q->x[j] - q->x[i], ry = q->y[j] - q->y[i], rz = q->z[j] - q->z[i];
      double ss = q->s[i] + q->s[j];
      nb += rx * rx + ry * ry + rz * rz < ss * ss;
    }
  const eng_contact_rec *r;
  size_t nr = eng_sim_contacts(sim, &r);
  int cross = 0;
  for (size_t k = 0; k < nr; k++) cross |= (r[k].id_a < n / 2) != (r[k].id_b < n / 2);
  check(nr == nb && nb > 100, "contact count = brute force (%zu vs %zu)", nr, nb);
  check(!cross, "no contact across the 1e7 m gap");
  eng_sim_free(sim);
  eng_particles_free(&p);
  return check_done();
}
