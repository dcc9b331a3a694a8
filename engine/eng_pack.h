/* Rubble piles: HCP and RCP packings, spin-up and settling (docs/design.md sections 3.5 and 7).
 * Included by engine.h.
 *
 * A settled progenitor is a deterministic function of eng_pile_params (and
 * ENG_PILE_VERSION): same parameters, same bits, on any machine with IEEE doubles and the
 * same libm. eng_pile_key() writes the parameters as one canonical line of text that the
 * worker hashes into its cache key; any field that can change the result is in it. */
/* engine.h includes every eng_*.h in the order of their types: start from it */
#include "engine.h"
#ifndef RUBBLE_ENG_PACK_H
#define RUBBLE_ENG_PACK_H

/* Bump when the pile builders change their output for the same parameters. */
#define ENG_PILE_VERSION "3" /* 3: settled with physics 2 */

/* ---- deterministic random numbers (engine/rng.c): xoshiro256** seeded by splitmix64 ---- */
typedef struct eng_rng {
  uint64_t s[4];
} eng_rng;

void eng_rng_seed(eng_rng *r, uint64_t seed);
uint64_t eng_rng_next(eng_rng *r);
double eng_rng_uniform(eng_rng *r); /* [0, 1), 53 random bits */

/* ---- parameters ---- */
typedef enum eng_packing { ENG_PACK_HCP = 0, ENG_PACK_RCP } eng_packing;

/* Carving: docs/design.md section 7 keeps HCP spheres wholly inside the body radius; the paper's
 * HCP N = 11,577 at r = 40 m (and its bulk density 2.47 g/cm^3), and its RCP packing
 * fraction 0.641 = N (r/R)^3, match keeping every sphere whose centre lies inside it. */
typedef enum eng_carve { ENG_CARVE_WHOLLY = 0, ENG_CARVE_CENTRE } eng_carve;

typedef struct eng_pile_params {
  eng_packing packing;
  double body_radius;      /* bulk radius of the sphere carved, m (1000) */
  double particle_radius;  /* m (40) */
  double particle_density; /* kg/m^3; 0 = derived as bulk_density / packing fraction */
  double bulk_density;     /* kg/m^3, used when particle_density = 0 */
  eng_carve carve;         /* HCP: ENG_CARVE_WHOLLY (docs/design.md); RCP: ENG_CARVE_CENTRE */
  uint64_t seed;           /* RCP placement (1) */
  /* spin-up and the settling that follows (both packings) */
  eng_material mat;    /* material switched on for the spin-up (paper default) */
  double period;       /* P0, s (4.3 h; 0 = not spinning) */
  double spin_axis[3]; /* rotation axis, normalised on use ((0, 0, 1): prograde,
                            * the orbit normal of eng_kepler.h) */
  int spin_principal;  /* 1: before the spin-up the pile at rest is turned about its centre
                            * of mass so that its axis of largest moment of inertia lies
                            * along spin_axis, and spins about a principal axis (no free
                            * precession); 0 (default): spun about spin_axis whatever its
                            * principal axes (a coarse pile then tumbles from the start) */
  double settle_frac;  /* settled when the kinetic energy in the co-rotating frame is
                            * below settle_frac G M^2 / R (1e-6: rms speed relative to the
                            * rigid rotation ~ sqrt(2e-6 G M/R) ~ 1.6e-3 m/s for the paper's
                            * body, 0.4 % of its equatorial speed at P0 = 4.3 h) */
  double settle_min;   /* settle at least this long, s (200) */
  double settle_max;   /* and at most this long, s (3000): then ENG_ERR_NUMERICAL */
  double settle_drag;  /* e-folding time of a drag on the motion relative to the rigid
                            * rotation while settling, s (100; 0 = none): it stops the few
                            * loose surface grains that otherwise roll for hours, and
                            * leaves L and the rigid spin untouched */
  /* RCP numerics (docs/design.md section 7: random sequential placement, dissipative collapse
   * under self-gravity with friction off, settle, carve) */
  double rcp_cloud;     /* placement sphere radius / collapsed radius (1.4) */
  double rcp_margin;    /* collapsed pile radius = body radius + margin particle radii,
                            * so that carving removes the loose surface layer (2) */
  double rcp_k_scale;   /* collapse with k_N scaled by this (0.01: static overlaps stay
                            * ~0.5 % of r, steps 10x longer), then restored and settled */
  double rcp_k_step;    /* k_N is then raised back to the material's by this factor per
                            * stage (10^0.25): a sudden factor f releases (f - 1) times
                            * the stored spring energy and lifts the pile off its contacts */
  double rcp_eps_n;     /* normal restitution during the collapse (0.2) */
  double rcp_drag_time; /* e-folding time of a velocity drag during the collapse's
                            * settling phase, s (300) */
  int grav_every;       /* K for the builders' runs (5) */
  double theta;         /* tree opening angle (0.5) */
} eng_pile_params;

/* The paper's reference progenitor (docs/design.md section 8) for the given packing: R = 1 km,
 * r = 40 m, particle density 3.34 (HCP) or 3.85 g/cm^3 (RCP), P0 = 4.3 h about +z, the
 * default material, seed 1, and the builder numerics above. */
void eng_pile_default(eng_pile_params *pp, eng_packing packing);
eng_status eng_pile_check(const eng_pile_params *pp, char *err, size_t errlen);
/* The canonical key text: "pile v<ENG_PILE_VERSION> phys v<ENG_PHYSICS_VERSION> field=value
 * ..." with every field of pp in a fixed order, doubles as %.17g (spin_principal only when
 * set, so that the keys of piles from before it stay). Returns the length
 * needed (like snprintf); a buffer of 2048 bytes always suffices. */
int eng_pile_key(const eng_pile_params *pp, char *buf, size_t len);

/* ---- progress ---- */
/* Called now and then from inside the builders (never after an error return): stage is
 * "place", "collapse", "settle", "spin-up"; fraction in [0, 1] is an estimate within the
 * stage. Return nonzero to stop: the builder returns ENG_STOPPED and frees its work. */
typedef int (*eng_pile_progress_fn)(const char *stage, double fraction, void *user);

/* ---- what a build reports ---- */
typedef struct eng_pile_report {
  size_t n;                /* particles */
  double mass;             /* kg */
  double packing_fraction; /* N (r / R)^3: the particles' volume over the body's sphere */
  double particle_density; /* kg/m^3 */
  double bulk_density;     /* mass / ((4 pi / 3) R^3), kg/m^3 */
  double collapse_time;    /* RCP: simulated time of collapse and settling, s */
  double settle_time;      /* simulated spin-up settling time, s */
  double ke_rel;           /* final kinetic energy in the co-rotating frame / (G M^2/R) */
  long steps;              /* integrator steps, all stages */
  eng_shape shape;         /* the settled body (docs/design.md section 7 analysis): P, eps, ... */
} eng_pile_report;

/* ---- builders: each overwrites *out (allocated with eng_particles_alloc; the caller
 * frees it with eng_particles_free), positions about the centre of mass, at rest ---- */

/* HCP lattice of docs/design.md section 7 with lattice site (i, j, k) = (0, 0, 0) at the body's
 * centre, carved by pp->carve; ids 0..N-1 in lattice order; masses from the density. */
eng_status eng_pack_hcp(const eng_pile_params *pp, eng_particles *out, char *err, size_t errlen);
/* Random sequential placement without overlap of n spheres in a sphere of radius
 * `radius` (deterministic in seed). */
eng_status eng_pack_rcp_place(const eng_pile_params *pp, size_t n, double radius,
                              eng_particles *out, eng_pile_progress_fn cb, void *user, char *err,
                              size_t errlen);
/* RCP: placement, collapse, settle and carve to the body radius (not spun, no friction
 * yet). rep gets n, mass, packing, densities, collapse_time and steps. */
eng_status eng_pack_rcp(const eng_pile_params *pp, eng_particles *out, eng_pile_report *rep,
                        eng_pile_progress_fn cb, void *user, char *err, size_t errlen);
/* Spin-up: rigid rotation with period pp->period about pp->spin_axis through the centre
 * of mass, material pp->mat, self-gravity (tree), settled until the co-rotating kinetic
 * energy falls below settle_frac G M^2/R (after at least settle_min). Replaces p by the
 * settled state (ordered by id, positions about the centre of mass, spinning) and fills
 * rep; rep must come zeroed or from eng_pack_rcp, whose collapse_time and steps it keeps. */
eng_status eng_pile_spinup(const eng_pile_params *pp, eng_particles *p, eng_pile_report *rep,
                           eng_pile_progress_fn cb, void *user, char *err, size_t errlen);
/* The whole progenitor: eng_pack_hcp or eng_pack_rcp, then eng_pile_spinup. */
eng_status eng_pile_build(const eng_pile_params *pp, eng_particles *out, eng_pile_report *rep,
                          eng_pile_progress_fn cb, void *user, char *err, size_t errlen);

/* Kinetic energy in the frame rotating rigidly with w = I^-1 L about the centre of mass
 * (translation and each sphere's spin relative to w included), J; 0 for no particles. */
double eng_pile_ke_corotating(const eng_particles *p);

#endif
