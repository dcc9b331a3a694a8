/* Determinism: the same scene run twice gives the same bits. The
 * engine has no hidden state (no time, no addresses, no threads in the physics), so any
 * difference is a defect: compared bitwise, in the same order, every 100 steps. */
#include "scene.h"

int main(void)
{
  check_traps();
  eng_particles p;
  eng_config cfg;
  scene_pile(&p, &cfg, 6, 4, 0.02);
  eng_sim *a = tc_new(&cfg, &p), *b = tc_new(&cfg, &p);
  int same = 1;
  size_t maxc = 0;
  for (int k = 0; k < 10; k++) {
    tc_run(a, 100);
    tc_run(b, 100);
    if (eng_sim_contact_count(a) > maxc) maxc = eng_sim_contact_count(a);
    same &= scene_same(eng_sim_particles(a), eng_sim_particles(b));
  }
  check(maxc > 50, "the scene has contacts (up to %zu)", maxc);
  check(same, "two runs of the same scene are bit-identical over 1000 steps");
  eng_sim_free(a);
  eng_sim_free(b);
  eng_particles_free(&p);
  return check_done();
}
