/* Threads: the same scene on 1, 2 and 3 threads gives the same bits. The threaded step
 * (each thread's rows summed in list order, the boundary particles deferred to a gather in
 * the serial sum's order, the fused kick-drift-prediction and kick-guard loops, the
 * neighbour build and the history carry split over the threads) has no reduction whose
 * order depends on the thread count, so any difference is a defect: positions,
 * velocities and spins compared bitwise every 100 steps over 2,000 (list rebuilds and
 * re-sorts included), the contact history at the end. A second scene adds self-gravity
 * under r-RESPA (grav_every 3: the slow kicks and the predictor's slow term at a block's
 * edge) on 1 and 2 threads over 1,000 steps. Control (first scene): a copy whose one
 * particle starts 1 ulp off must differ, showing the comparison sees a round-off-sized
 * change within the run. */
#include "scene.h"

static int same_history(const eng_sim *a, const eng_sim *b)
{
  const eng_contact_rec *ra, *rb;
  size_t na = eng_sim_contacts(a, &ra), nb = eng_sim_contacts(b, &rb);
  return na == nb && memcmp(ra, rb, na * sizeof *ra) == 0;
}

/* Scene (a) on 1..3 threads and a control, or scene (b) with gravity on 1 and 2 (the
 * control of (a) shows the comparison's sensitivity for both). */
static void run_scene(int gravity)
{
  eng_particles p;
  eng_config cfg;
  scene_pile(&p, &cfg, 12, 8, 0.02);
  if (gravity) {
    cfg.gravity = ENG_GRAVITY_TREE;
    cfg.grav_every = 3;
    cfg.G = 1e3 * ENG_G; /* a pull that matters beside g over 2,000 steps */
  }
  const int tmax = gravity ? 2 : 3;
  eng_sim *s[5];
  for (int t = 1; t <= tmax; t++) {
    cfg.threads = t;
    s[t] = tc_new(&cfg, &p);
  }
  const int t0 = gravity ? 1 : 0, blocks = gravity ? 10 : 20;
  eng_particles q;
  if (!gravity) {
    cfg.threads = 2;
    char err[256];
    check(eng_particles_copy(&p, &q, err, sizeof err) == ENG_OK, "copy for the control");
    q.x[q.n - 1] = nextafter(q.x[q.n - 1], INFINITY);
    s[0] = tc_new(&cfg, &q);
  }
  int same[5] = {1, 1, 1, 1, 1}, ctl = 1;
  size_t maxc = 0;
  for (int k = 0; k < blocks; k++) {
    for (int t = t0; t <= tmax; t++) tc_run(s[t], 100);
    if (eng_sim_contact_count(s[1]) > maxc) maxc = eng_sim_contact_count(s[1]);
    for (int t = 2; t <= tmax; t++)
      same[t] &= scene_same(eng_sim_particles(s[1]), eng_sim_particles(s[t]));
    if (!gravity) ctl &= scene_same(eng_sim_particles(s[1]), eng_sim_particles(s[0]));
  }
  const char *tag = gravity ? "with gravity (K 3)" : "contacts";
  check(maxc > 768, "%s: the scene has contacts (up to %zu), over 3 chunks of 256 pairs", tag,
        maxc);
  for (int t = 2; t <= tmax; t++)
    check(same[t] && same_history(s[1], s[t]), "%s, %d threads: bit-identical to 1 over %d steps",
          tag, t, 100 * blocks);
  if (!gravity) check(!ctl, "control: a start 1 ulp off differs (the comparison is sensitive)");
  for (int t = t0; t <= tmax; t++) eng_sim_free(s[t]);
  if (!gravity) eng_particles_free(&q);
  eng_particles_free(&p);
}

int main(void)
{
  check_traps();
  run_scene(0);
  run_scene(1);
  return check_done();
}
