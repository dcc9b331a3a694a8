/* rubble engine: soft-sphere DEM, self-gravity and planetary tides (docs/design.md section 3).
 *
 * Pure computation: this library never opens a file, never prints and never exits.
 * Functions return an eng_status and, on failure, write one sentence naming the field
 * or the physical cause into the caller's error buffer (err, errlen; err may be NULL).
 * SI units everywhere inside the engine.
 */
#ifndef RUBBLE_ENGINE_H
#define RUBBLE_ENGINE_H

#include <stddef.h>
#include <stdint.h>

/* Bump when a change alters any physical result: it is part of every job id. */
/* 2: the contact predictor includes the slow kick; 3: the Coulomb slider holds at its
 * limit, the springs are kept tangent, the limits use the compressive normal force;
 * 4: under r-RESPA the predictor adds the slow kick only where the closing kick does
 * (K a_slow at a block's edge); the departure skip carries the clumps under the planet
 * and each other, and waits until no two can meet (engine/skip_depart.c);
 * 5: the spring carry's sin and 1 - cos of turns up to 1/16 rad by their direct series
 * (engine/contact.c sincos_omc; a last-ulp change) */
#define ENG_PHYSICS_VERSION "5"

#define ENG_G 6.67430e-11 /* gravitational constant, m^3 kg^-1 s^-2 (CODATA 2018) */

typedef enum eng_status {
  ENG_OK = 0,
  ENG_ERR_CONFIG,    /* a parameter is out of range: the message names it */
  ENG_ERR_TIMESTEP,  /* h too large for the contact time */
  ENG_ERR_NOMEM,     /* allocation failed */
  ENG_ERR_NUMERICAL, /* NaN/Inf, runaway overlap or velocity: the message gives the cause */
  ENG_ERR_STATE,     /* API misuse (wrong sizes, restoring foreign state) */
  ENG_ERR_PHYSICAL,  /* a physical outcome, not an error of the numerics: the body cannot
                      * hold the state asked for (a spin beyond its strength) */
  ENG_STOPPED        /* the progress callback asked to stop; the state is consistent */
} eng_status;

const char *eng_status_name(eng_status s);

/* Particle state, structure of arrays, double precision (docs/design.md section 3.1).
 * Spheres: moment of inertia 0.4 m s^2. Order changes when particles are re-sorted
 * along a space-filling curve; id[] follows each particle. */
typedef struct eng_particles {
  size_t n;             /* particles in use */
  size_t cap;           /* allocated */
  double *x, *y, *z;    /* position, m */
  double *vx, *vy, *vz; /* velocity, m/s */
  double *wx, *wy, *wz; /* angular velocity, rad/s */
  double *fx, *fy, *fz; /* force, N (output of the last force evaluation) */
  double *tx, *ty, *tz; /* torque, N m */
  double *m;            /* mass, kg */
  double *s;            /* radius, m */
  uint8_t *fixed;       /* 1: never moves (walls and plates made of spheres) */
  uint64_t *id;         /* stable particle id */
} eng_particles;

eng_status eng_particles_alloc(eng_particles *p, size_t n, char *err, size_t errlen);
void eng_particles_free(eng_particles *p);
/* q = a fresh copy of p (every array, ids and flags); free it with eng_particles_free. */
eng_status eng_particles_copy(const eng_particles *p, eng_particles *q, char *err, size_t errlen);
/* Particles by id: the (id, index) pairs of p sorted by id (NULL: out of memory; free()
 * it), and the index of an id in them by bisection (-1: none). */
typedef struct eng_id_index {
  uint64_t id;
  uint32_t idx;
} eng_id_index;
eng_id_index *eng_id_index_build(const eng_particles *p);
long eng_id_lookup(const eng_id_index *t, size_t n, uint64_t id);
/* Checks masses, radii and finiteness of every value; names the particle and field. */
eng_status eng_particles_check(const eng_particles *p, char *err, size_t errlen);

/* Contact material (docs/design.md section 7). */
typedef struct eng_material {
  double k_n;   /* normal stiffness, N/m */
  double k_s;   /* tangential stiffness, N/m (default 2/7 k_n) */
  double eps_n; /* normal restitution, (0, 1] */
  double eps_s; /* tangential restitution, (0, 1] */
  double mu_s;  /* static (sliding) friction coefficient, >= 0 */
  double mu_r;  /* rolling friction coefficient, >= 0 */
  double mu_t;  /* twisting friction coefficient, >= 0 */
  double beta;  /* shape parameter, >= 0 (rolling/twisting lever b = beta R*) */
} eng_material;

/* The paper's reference material: k_N = 3.9e9, k_S = 2/7 k_N, eps = 0.55, (mu_S, beta) =
 * (0.2, 0.3), mu_R = 1.05, mu_T = 1.3 (docs/design.md section 8). */
void eng_material_default(eng_material *mat);
eng_status eng_material_check(const eng_material *mat, char *err, size_t errlen);

#include "eng_kepler.h"
#include "eng_sim.h"
#include "eng_gravity.h"
#include "eng_analysis.h"
#include "eng_pack.h"
#include "eng_theory.h"
#include "eng_skip.h"

#endif
