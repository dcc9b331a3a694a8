/* Outcome analysis: clumps, shapes, spins, the whole-run outcome (docs/design.md section 3.6,
 * conventions of section 7). Included by engine.h.
 *
 * Everything here depends only on eng_particles. Results do not depend on the order of
 * the particles in memory (the integrator re-sorts them): every sum runs over the clump's
 * members in increasing id, and clumps are numbered by decreasing mass, ties broken by the
 * smallest member id. */
/* engine.h includes every eng_*.h in the order of their types: start from it */
#include "engine.h"
#ifndef RUBBLE_ENG_ANALYSIS_H
#define RUBBLE_ENG_ANALYSIS_H

#define ENG_FOF_LINK 1.1 /* docs/design.md section 7: i, j linked when d_ij <= 1.1 (s_i + s_j) */

/* ---- Clumps: friends-of-friends (engine/clumps.c) ---- */

/* A partition of the particles into clumps. Clump k's members are
 * member[start[k]] .. member[start[k+1] - 1] (particle indices into the eng_particles the
 * clumps were found on, sorted by increasing id). label[i] is particle i's clump. */
typedef struct eng_clumps {
  size_t n;       /* particles */
  size_t nclumps; /* clumps, >= 1 when n >= 1 */
  size_t *label;  /* n entries */
  size_t *start;  /* nclumps + 1 entries */
  size_t *member; /* n entries */
  double *mass;   /* nclumps entries, kg; mass[0] >= mass[1] >= ... */
} eng_clumps;

/* Friends-of-friends with linking factor `link` (> 0; ENG_FOF_LINK is the convention):
 * a cell grid of side 2 link max(s), hashed by sorting the cell keys, so memory grows with
 * N and never with the bounding box, plus union-find: O(N log N). `out` is overwritten;
 * free it with eng_clumps_free. Positions must be finite (ENG_ERR_NUMERICAL otherwise). */
eng_status eng_clumps_find(const eng_particles *p, double link, eng_clumps *out, char *err,
                           size_t errlen);
/* The O(N^2) reference: every pair tested; same numbering. For tests. */
eng_status eng_clumps_find_direct(const eng_particles *p, double link, eng_clumps *out, char *err,
                                  size_t errlen);
void eng_clumps_free(eng_clumps *c);

/* ---- Shape and spin of a set of particles (engine/shape.c) ---- */

typedef struct eng_shape {
  size_t n;                /* particles in the set */
  double mass;             /* kg */
  double com[3];           /* centre of mass, m */
  double vel[3];           /* centre-of-mass velocity, m/s */
  double inertia[3][3];    /* about the centre of mass, sum m [(0.4 s^2 + r^2) 1 - r r^T], kg m^2 */
  double moments[3];       /* principal moments I1 <= I2 <= I3, kg m^2 */
  double axis[3][3];       /* axis[k]: unit principal axis of moments[k]; right-handed */
  double a, b, c;          /* extent semi-axes a >= b >= c, m: half the extent along each
                          * principal axis, particle radii included (sorted) */
  double a_eq, b_eq, c_eq; /* equivalent-ellipsoid semi-axes from the moments, m */
  double alpha1, alpha2;   /* c/a, b/a (extent axes) */
  double eps;              /* elongation 1 - (alpha1 + alpha2)/2 */
  double L[3];         /* angular momentum about the centre of mass (orbital + spins), kg m^2/s */
  double w[3];         /* spin I^-1 L, rad/s */
  double period;       /* 2 pi/|w|, s; +INFINITY when |w| = 0 */
  double bulk_density; /* mass / ((4 pi/3) a b c), kg/m^3 */
  double omega_hat;    /* |w| / sqrt(4 pi bulk_density G/3) */
  double rot_index;    /* docs/design.md section 7; +1 short-axis, -1 long-axis principal rotation
                          * (moments within spin_degenerate merged, see the params) */
  double spin_angle;   /* angle between w and L, rad (0 when not spinning) */
  int tumbling;        /* 1 when |rot_index| < 1 - tumble_tol and spin_angle > tumble_angle */
} eng_shape;

/* Parameters of the analysis, with their defaults from eng_analysis_default. */
typedef struct eng_analysis_params {
  double link;            /* FoF linking factor (1.1) */
  double G;               /* gravitational constant for Omega_hat and boundness (ENG_G) */
  double tumble_tol;      /* tumbling when |rot_index| < 1 - tumble_tol (0.02: for rotation
                         * about a line in the I2-I3 plane, 1 - index = sin^2 of the angle
                         * between L and the I3 axis, so 0.02 is ~8 degrees) */
  double degenerate;      /* moments closer than this fraction of I3 count as equal for the
                         * extent axes (1e-6): in their plane the axes are taken along its
                         * widest direction and the perpendicular, not the solver's pick */
  double tumble_angle;    /* tumbling needs w = I^-1 L at more than this angle from L, rad
                         * (0.0175 = 1 degree): below it the spin axis nutates by less than
                         * a degree about the fixed L, i.e. a uniform spin for any lightcurve
                         * or outcome; near-spheres (I3/I1 - 1 < 2 tumble_angle) can never
                         * exceed it, since sin(angle(w, Iw)) <= (I3 - I1)/(I3 + I1) */
  double spin_degenerate; /* for the rotation index, moments within this fraction of I3
                         * are merged (0.03): a rotation in their plane is principal, index
                         * +1 (I2 ~ I3) or -1 (I1 ~ I2), and the index runs linearly in I_d
                         * between the merged pair and the third moment; all three within
                         * it: index +1. 0.03 < 2 tumble_angle: in such a plane w is never
                         * more than tumble_angle from L, so merging agrees with the angle
                         * test. (The raw docs/design.md 7 index is ill-conditioned there.) */
  double m0;              /* initial mass, kg (0: total mass of the particles analysed) */
  size_t n0;              /* initial number of particles (0: p->n) */
  double p0;              /* initial spin period, s (0: not spinning; p_lr_over_p0 = 0) */
  long deform_max_lost;   /* deformation when at most this many particles left the LR (0) */
  double disrupt_frac;    /* disruption when M_lr/M0 < disrupt_frac (0.9); shedding between */
  double fragment_frac;   /* fragments are clumps above fragment_frac M0 (0.01), LR included */
} eng_analysis_params;

void eng_analysis_default(eng_analysis_params *ap);
eng_status eng_analysis_check(const eng_analysis_params *ap, char *err, size_t errlen);

/* Shape and spin of the particles idx[0..n-1] (n >= 1; idx NULL: particles 0..n-1) by
 * docs/design.md section 7. The result
 * depends on the order of idx only through rounding; eng_clumps members are id-sorted. */
eng_status eng_shape_compute(const eng_particles *p, const size_t *idx, size_t n,
                             const eng_analysis_params *ap, eng_shape *out, char *err,
                             size_t errlen);

/* Eigen-decomposition of a symmetric 3x3 matrix by cyclic Jacobi rotations: val ascending,
 * vec[k] the unit eigenvector of val[k], right-handed. Robust for repeated eigenvalues. */
void eng_sym3_eigen(double a[3][3], double val[3], double vec[3][3]); /* a is not modified */

/* ---- Whole-run outcome (engine/outcome.c) ---- */

typedef enum eng_outcome_class {
  ENG_OUTCOME_DEFORMATION = 0, /* no particle (beyond deform_max_lost) left the LR */
  ENG_OUTCOME_SHEDDING,        /* some mass lost, M_lr/M0 >= disrupt_frac */
  ENG_OUTCOME_DISRUPTION       /* M_lr/M0 < disrupt_frac */
} eng_outcome_class;

const char *eng_outcome_class_name(eng_outcome_class c); /* "deformation", ... */

/* One fragment: a clump above fragment_frac M0 (the LR is fragment 0). */
typedef struct eng_fragment {
  size_t clump;         /* index into the clumps (and shape[]) */
  double v_rel_lr;      /* |v - v_lr|, m/s (0 for the LR) */
  double v_rel_nearest; /* |v - v_k| for the fragment k whose centre of mass is nearest,
                          * m/s (0 when there is no other fragment) */
  double cum_number;    /* fragments with mass >= this one's (cumulative distribution) */
  double cum_mass_frac; /* their total mass / M0 */
} eng_fragment;

typedef struct eng_outcome {
  eng_clumps clumps;
  eng_shape *shape; /* clumps.nclumps entries, shape[0] is the LR */
  int *bound;       /* clumps.nclumps entries: 1 when bound to the LR (two-body
                          * energy about it < 0); bound[0] = 1 */
  double m0;        /* kg */
  double m_lr_over_m0;
  double m_bound_over_m0; /* LR plus every clump bound to it */
  double eps_lr;
  double p_lr;         /* s */
  double p_lr_over_p0; /* 0 when p0 = 0 */
  long n_lost;         /* n0 - particles in the LR */
  eng_outcome_class cls;
  size_t n_fragments;
  eng_fragment *fragment; /* n_fragments entries, by decreasing mass */
} eng_outcome;

/* Clumps, every clump's shape, boundness, fragments and class. `out` is overwritten;
 * free it with eng_outcome_free. Needs p->n >= 1. */
eng_status eng_outcome_compute(const eng_particles *p, const eng_analysis_params *ap,
                               eng_outcome *out, char *err, size_t errlen);
void eng_outcome_free(eng_outcome *o);

/* ---- Bound-particle tracking (engine/track.c) ---- */

/* The ids of a set of particles (e.g. the final LR's), sorted, to follow through time. */
typedef struct eng_track {
  size_t n;
  uint64_t *ids; /* n entries, increasing */
  size_t *idx;   /* scratch: the indices found by the last eng_track_shape */
} eng_track;

/* From a list of ids (any order; duplicates are ENG_ERR_CONFIG). */
eng_status eng_track_new(eng_track *t, const uint64_t *ids, size_t n, char *err, size_t errlen);
/* From clump k of an analysis of p. */
eng_status eng_track_from_clump(eng_track *t, const eng_particles *p, const eng_clumps *c, size_t k,
                                char *err, size_t errlen);
/* The shape and spin quantities of the tracked set in the state p (any particle order):
 * O(N log n). Every tracked id must be present (ENG_ERR_STATE naming how many are not). */
eng_status eng_track_shape(eng_track *t, const eng_particles *p, const eng_analysis_params *ap,
                           eng_shape *out, char *err, size_t errlen);
void eng_track_free(eng_track *t);

#endif
