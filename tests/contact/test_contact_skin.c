/* Skin independence: the contact sum runs over the Verlet list in (i, j)
 * order and listed pairs that do not touch add exactly +0 (forces start at a non-negative
 * zero), so a small and a large skin must give bit-identical trajectories, although the
 * small skin rebuilds the list far more often. Scene: spheres falling onto and sliding
 * over a bumpy floor of fixed spheres (long sliding contacts that start and end), with
 * re-sorts every 50 steps. */
#include "scene.h"

int main(void)
{
  check_traps();
  eng_particles p1, p2;
  eng_config c1, c2;
  scene_pile(&p1, &c1, 5, 3, 0.002);
  scene_pile(&p2, &c2, 5, 3, 0.3);
  eng_sim *a = tc_new(&c1, &p1), *b = tc_new(&c2, &p2);
  int same = 1;
  size_t maxc = 0;
  for (int k = 0; k < 15; k++) {
    tc_run(a, 100);
    tc_run(b, 100);
    if (eng_sim_contact_count(a) > maxc) maxc = eng_sim_contact_count(a);
    same &= scene_same(eng_sim_particles(a), eng_sim_particles(b));
  }
  printf("# rebuilds: %ld (skin 0.002) vs %ld (skin 0.3); contacts %zu\n", eng_sim_rebuilds(a),
         eng_sim_rebuilds(b), eng_sim_contact_count(a));
  check(eng_sim_rebuilds(a) > eng_sim_rebuilds(b) + 50, "the small skin rebuilds more often");
  check(maxc > 30, "the scene has contacts (up to %zu)", maxc);
  check(same, "small and large skin give bit-identical trajectories over 1500 steps");
  eng_sim_free(a);
  eng_sim_free(b);
  eng_particles_free(&p1);
  eng_particles_free(&p2);
  return check_done();
}
