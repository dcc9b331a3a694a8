/* Holsapple's static Drucker-Prager limits for ellipsoids: spin limits and the tidal
 * failure distance. Included by engine.h.
 *
 * Theory (Holsapple 2001, 2004; Holsapple & Michel 2006, 2008): a homogeneous,
 * cohesionless ellipsoid a >= b >= c (alpha = c/a, beta = b/a) of density rho spins with
 * w about its c axis; in a planet's field its a axis points at the planet (distance d,
 * tidal parameter T = G M_p/d^3). Body forces are linear in position, so the
 * volume-averaged stresses are exact integrals (tension positive):
 *   sigma_x = rho a^2/5 (w^2 + 2T - 2 pi G rho A_x)
 *   sigma_y = rho b^2/5 (w^2 -  T - 2 pi G rho A_y)
 *   sigma_z = rho c^2/5 (    -  T - 2 pi G rho A_z)
 * with A_i the ellipsoid gravity coefficients (Chandrasekhar; A_x + A_y + A_z = 2,
 * sphere 2/3 each). The body survives while sqrt(J2) <= -3 s p (Drucker-Prager, no
 * cohesion), p the mean stress, s = 2 sin(phi) / (sqrt(3) (3 - sin(phi))).
 * Scaled spin: Omega_hat = w / sqrt(4 pi rho G / 3). */
/* engine.h includes every eng_*.h in the order of their types: start from it */
#include "engine.h"
#ifndef RUBBLE_ENG_THEORY_H
#define RUBBLE_ENG_THEORY_H

/* period_s value for a synchronous spin, w^2 = G M_p / d^3 (tidally locked). */
#define ENG_THEORY_SYNCHRONOUS (-1.0)

/* ---- ellipsoid gravity (engine/ellipsoid.c) ---- */

/* Carlson's symmetric elliptic integral R_D(x, y, z) (x, y >= 0, at most one zero,
 * z > 0), by duplication to ~1e-16 relative. */
double eng_carlson_rd(double x, double y, double z);
/* Dimensionless gravity coefficients of a homogeneous ellipsoid with semi-axes
 * 1 : b_over_a : c_over_a (any order, all > 0): the interior field is
 * g_i = -2 pi G rho A_i x_i. A_i = alpha beta integral_0^inf du /((u + a_i^2/a^2)
 * Delta(u)), Delta^2 = (u + 1)(u + beta^2)(u + alpha^2); in closed form
 * A_x = (2/3) alpha beta R_D(beta^2, alpha^2, 1) and cyclic. */
void eng_ellipsoid_coeffs(double b_over_a, double c_over_a, double A[3]);

/* The fluid (phi -> 0) limit: Roche's sequence of synchronous equilibrium ellipsoids
 * (small body's mass neglected beside the planet's) and its most critical member, where
 * mu = T/(pi G rho) is largest: mu = 0.09009 at 1 : 0.511 : 0.483, i.e. the classical
 * d = (4/(3 mu))^(1/3) (rho_p/rho)^(1/3) R_p = 2.455 (rho_p/rho)^(1/3) R_p. */
eng_status eng_theory_roche_critical(double *b_over_a, double *c_over_a, double *mu_max, char *err,
                                     size_t errlen);
/* The member of Roche's sequence with c/a = c_over_a: its b/a and mu. */
eng_status eng_theory_roche_member(double c_over_a, double *b_over_a, double *mu, char *err,
                                   size_t errlen);

/* ---- Drucker-Prager limits (engine/theory.c) ---- */

/* s(phi) = 2 sin(phi) / (sqrt(3) (3 - sin(phi))). */
double eng_theory_dp_slope(double phi_deg);

/* Spin limits of an isolated ellipsoid 1 : b/a : c/a spinning about its c axis
 * (prolate: b/a = c/a): the permissible Omega_hat lie in [omega_min, omega_max]
 * (omega_min = 0 when the body stands without spin). Needs 0 < c/a <= b/a <= 1 and
 * 0 < phi_deg <= 90. A shape that no spin can hold is ENG_ERR_CONFIG with a message
 * that says so (its outputs are set to 0). Where the permitted set has two pieces the
 * lower one is reported. */
eng_status eng_theory_spin_limits(double phi_deg, double b_over_a, double c_over_a,
                                  double *omega_min, double *omega_max, char *err, size_t errlen);

/* Tidal failure distance of a sphere of bulk density (kg/m^3) spinning with period_s
 * (s; 0 = not spinning; ENG_THEORY_SYNCHRONOUS) about the orbit normal, at the planet
 * of given mass (kg) and radius (m; only checked): the largest distance at which the
 * criterion fails, in m. The paper's reference body (2470 kg/m^3, 4.3 h, Earth) gives
 * 2.51, 2.07 and 1.92 R_E for phi = 18, 27 and 32 deg. */
eng_status eng_theory_d_limit(double phi_deg, double period_s, double bulk_density,
                              double planet_mass, double planet_radius, double *d_limit_m,
                              char *err, size_t errlen);

/* The same for an ellipsoid 1 : b/a : c/a with its a axis towards the planet and the
 * spin about c. Coming in from far away, d_limit is where the body leaves the first
 * permitted range of distances (for a shape that cannot stand even far away, such as a
 * Roche ellipsoid in the fluid limit, the innermost distance of its permitted range).
 * A shape with no permitted distance is ENG_ERR_CONFIG. */
eng_status eng_theory_d_limit_ellipsoid(double phi_deg, double b_over_a, double c_over_a,
                                        double period_s, double bulk_density, double planet_mass,
                                        double *d_limit_m, char *err, size_t errlen);

#endif
