/* The rigid rotation listens (engine/approach.c, eng_poll_fn):
 * 1. A poll that never asks to stop is called every ENG_POLL_EVERY RK4 sub-steps and
 *    changes nothing: the orientation is bit-identical to the advance without a poll.
 * 2. A poll that asks to stop at its third call stops the advance there (stopped = 1, the
 *    time not advanced) and eng_rigid_status says ENG_STOPPED.
 * 3. A rotation that would need more than ENG_RIGID_MAX_SUBSTEPS sub-steps is refused
 *    (stopped = 2, ENG_ERR_CONFIG naming the bound), never taken with coarser sub-steps;
 *    before, the count was capped at 1e9 and each sub-step turned the body further than
 *    max_angle. */
#include "st.h"

typedef struct polls {
  int calls, stop_at;
} polls;

static int poll_fn(double fraction, void *user)
{
  polls *p = user;
  p->calls++;
  return (fraction > 0 && fraction < 1 && p->stop_at > 0 && p->calls >= p->stop_at);
}

/* A spinning pair of spheres: |w| = 1e-3 rad/s, so dt = 1e5 s is at least 1e5 sub-steps
 * of 1e-3 rad. */
static void body(eng_rigid *rb)
{
  eng_particles p;
  st_alloc(&p, 2);
  p.x[0] = -2;
  p.x[1] = 2;
  p.vy[0] = -2e-3;
  p.vy[1] = 2e-3;
  p.wz[0] = p.wz[1] = 1e-3;
  char err[256];
  if (eng_rigid_init(rb, &p, NULL, 0, err, sizeof err) != ENG_OK) {
    check_bail("%s", err);
    exit(1);
  }
  eng_particles_free(&p);
}

int main(void)
{
  check_traps();
  eng_rigid a, b, c, d;
  body(&a);
  b = c = d = a;
  double dt = 1e5;
  eng_rigid_advance(&a, dt);
  polls pb = {0, 0};
  b.poll = poll_fn;
  b.poll_user = &pb;
  eng_rigid_advance(&b, dt);
  check(memcmp(a.q, b.q, sizeof a.q) == 0 && a.t == b.t && !b.stopped,
        "a poll that never stops leaves the rotation bit-identical");
  /* the sub-step count comes from a bound on |w| (>= 1e5 here): calls = count / ENG_POLL_EVERY */
  check(pb.calls >= 6 && pb.calls < 10000,
        "the poll was called every %d sub-steps (%d calls, for >= 1e5 sub-steps)", ENG_POLL_EVERY,
        pb.calls);
  polls pc = {0, 3};
  c.poll = poll_fn;
  c.poll_user = &pc;
  eng_rigid_advance(&c, dt);
  char err[256] = "";
  eng_status st = eng_rigid_status(&c, "test", dt, err, sizeof err);
  check(c.stopped == 1 && pc.calls == 3 && c.t == 0 && st == ENG_STOPPED,
        "a poll asking to stop at its 3rd call stops the advance (stopped %d, t %g, status %d: %s)",
        c.stopped, c.t, (int)st, err);
  eng_rigid_advance(&d, 1e13); /* 1e13 sub-steps needed */
  st = eng_rigid_status(&d, "test", 1e13, err, sizeof err);
  check(d.stopped == 2 && st == ENG_ERR_CONFIG && strstr(err, "more than 1e+09 RK4 sub-steps") &&
            d.t == 0,
        "a rotation needing more than 1e9 sub-steps is refused: %s", err);
  return check_done();
}
