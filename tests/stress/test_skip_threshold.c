/* The approach skip's switch point (engine/skip_approach.c).
 *
 * The tidal acceleration at the sub-planet point of a body of radius r at distance d is
 * G M_p (1/(d - r)^2 - 1/d^2) = (2 G M_p r/d^3)(1 + 3r/(2d) + ...), the surface gravity
 * G M_b/r^2, so chi(d) = 2 (M_p/M_b)(r/d)^3 to relative O(r/d) and the switch distance
 * for chi = f is d_f = r (2 M_p/(f M_b))^(1/3). Checks, for the paper's body (R = 1 km,
 * bulk 2.47 g/cm^3) at Earth on (q, V_inf) = (1.6 R_E, 6 km/s):
 * - chi at 10 d_limit = 25 R_E is docs/design.md 3.7's ~3e-4: 2 (5.97e24/1.0346e13)(1e3/1.5945e8)^3
 *   = 2.847e-4 (to 1e-3 relative: the inputs of that hand evaluation are rounded to 4 figures);
 * - chi(d_f) = f to round-off, and the exact tide of eng_tide_accel (an independent
 *   code: the frame's exact differential acceleration) at the sub-planet surface point
 *   at t_switch, over G M_b/r^2, is f to within 3 r/d (the expansion's next term);
 * - |R(t_switch)| = d_f to 1e-9 (the Kepler solver converges to ~1e-15; 1e-9 leaves
 *   room for the time-to-periapse inversion's conditioning) and the body is incoming;
 * - the d_limit criterion: k d_limit wins when it is the larger distance, and both off
 *   gives 0; a switch distance inside periapse is refused naming the field. */
#include "st.h"

int main(void)
{
  check_traps();
  char err[512];
  const double RE = ENG_EARTH_RADIUS, Mp = ENG_EARTH_MASS, r = 1000;
  const double Mb = 4.0 / 3.0 * M_PI * r * r * r * 2470;
  double chi10 = eng_approach_ratio(Mp, Mb, r, 25 * RE);
  check(fabs(chi10 / 2.847e-4 - 1) < 1e-3,
        "chi at 25 R_E = %.4g (docs/design.md 3.7: ~3e-4; 2.847e-4)", chi10);

  eng_orbit o;
  if (eng_orbit_from_vinf(&o, ENG_G * Mp, 1.6 * RE, 6000, 50000, err, sizeof err)) {
    check_bail("orbit: %s", err);
  }
  const double fs[4] = {1e-3, 3e-3, 1e-2, 3e-2};
  for (int k = 0; k < 4; k++) {
    double f = fs[k];
    double d = eng_approach_switch_distance(Mp, Mb, r, f, 0, 0);
    double want = r * cbrt(2 * Mp / (f * Mb));
    check(fabs(d / want - 1) < 1e-14 && fabs(eng_approach_ratio(Mp, Mb, r, d) / f - 1) < 1e-13,
          "f = %g: d_switch = %.6g R_E = r (2 M_p/(f M_b))^(1/3), chi(d) = %.15g", f, d / RE,
          eng_approach_ratio(Mp, Mb, r, d));
    double ts;
    eng_status st = eng_approach_switch_time(&o, d, &ts, err, sizeof err);
    if (!check(st == ENG_OK, "f = %g: switch time: %s", f, st ? err : "ok")) continue;
    double R[3], V[3];
    eng_orbit_state(&o, ts, R, V);
    double dn = sqrt(R[0] * R[0] + R[1] * R[1] + R[2] * R[2]);
    double vr = (R[0] * V[0] + R[1] * V[1] + R[2] * V[2]) / dn;
    check(fabs(dn / d - 1) < 1e-9 && vr < 0 && ts < o.t_peri,
          "f = %g: |R(t_switch)| / d_switch - 1 = %.2g, incoming (v_r = %.3g m/s), %.0f s before "
          "periapse",
          f, dn / d - 1, vr, o.t_peri - ts);
    /* exact tide at the sub-planet surface point, frame riding R(t_switch) */
    eng_particles p;
    st_alloc(&p, 1);
    p.x[0] = -r * R[0] / dn;
    p.y[0] = -r * R[1] / dn;
    p.z[0] = -r * R[2] / dn;
    double ax = 0, ay = 0, az = 0;
    eng_tide_accel(&o, ts, &p, &ax, &ay, &az);
    double ratio = sqrt(ax * ax + ay * ay + az * az) / (ENG_G * Mb / (r * r));
    check(fabs(ratio / f - 1) < 3 * r / d,
          "f = %g: exact tide / surface gravity at the switch = %.6g (|rel - 1| = %.2g < 3 r/d = "
          "%.2g)",
          f, ratio, fabs(ratio / f - 1), 3 * r / d);
    eng_particles_free(&p);
  }
  /* the distance criterion and its combination */
  double dl = 2.5 * RE;
  double d_f = eng_approach_switch_distance(Mp, Mb, r, 1e-2, 0, 0);
  double d_both = eng_approach_switch_distance(Mp, Mb, r, 1e-2, 5, dl);
  check(d_both == fmax(d_f, 5 * dl), "f = 0.01 or 5 d_limit: the larger distance, %.4g R_E",
        d_both / RE);
  check(eng_approach_switch_distance(Mp, Mb, r, 1e-2, 2, dl) == d_f,
        "f = 0.01 (%.4g R_E) beats 2 d_limit", d_f / RE);
  check(eng_approach_switch_distance(Mp, Mb, r, 0, 0, dl) == 0, "both criteria off: 0");
  double ts;
  eng_status st = eng_approach_switch_time(&o, 1.5 * RE, &ts, err, sizeof err);
  check(st == ENG_ERR_CONFIG && strstr(err, "switch distance"), "inside periapse refused: %s", err);
  /* eng_body_size on a two-sphere body */
  eng_particles b;
  st_alloc(&b, 2);
  b.x[0] = -10;
  b.x[1] = 30;
  b.m[0] = 3;
  b.m[1] = 1;
  b.s[0] = 2;
  b.s[1] = 5;
  double m, rr;
  eng_body_size(&b, &m, &rr);
  /* com at 0: outer radius = max(10 + 2, 30 + 5) = 35 */
  check(m == 4 && fabs(rr - 35) < 1e-12, "body size: mass %g kg, radius %g m (4, 35)", m, rr);
  eng_particles_free(&b);
  return check_done();
}
