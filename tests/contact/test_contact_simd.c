/* The AVX-512 contact kernel against the scalar reference (STYLE: keep the simple version
 * next to the fast one and test one against the other). Both perform the same IEEE
 * operations in the same order without FMA contraction, so trajectories must agree bit
 * for bit; any difference is a transcription error in one of them. Skipped (77) on CPUs
 * without AVX-512. Scene: the pile of the determinism test (sliding, rolling, twisting
 * and slipping contacts, re-sorts), 1000 steps. */
#include "scene.h"
#include "sim_internal.h"

int main(void)
{
  check_traps();
  if (!eng_contact_simd_available()) {
    printf("1..0 # SKIP no AVX-512 on this CPU\n");
    return 77;
  }
  eng_particles p;
  eng_config cfg;
  scene_pile(&p, &cfg, 6, 4, 0.02);
  eng_sim *a = tc_new(&cfg, &p), *b = tc_new(&cfg, &p);
  a->simd = 1;
  b->simd = 0;
  int same = 1;
  size_t maxc = 0;
  long first_bad = -1;
  for (int k = 0; k < 100; k++) {
    tc_run(a, 10);
    tc_run(b, 10);
    if (eng_sim_contact_count(a) > maxc) maxc = eng_sim_contact_count(a);
    int s = scene_same(eng_sim_particles(a), eng_sim_particles(b));
    if (!s && first_bad < 0) first_bad = eng_sim_step_count(a);
    same &= s;
  }
  check(maxc > 50, "the scene has contacts (up to %zu)", maxc);
  check(same,
        "AVX-512 and scalar kernels agree bit for bit over 1000 steps (first "
        "difference at step %ld)",
        first_bad);
  eng_sim_free(a);
  eng_sim_free(b);
  eng_particles_free(&p);
  return check_done();
}
