/* Self-gravity: Barnes-Hut tree and direct summation (docs/design.md section 3.3), and the
 * slow-force interface the integrator calls every K steps (r-RESPA outer force).
 * Included by engine.h after eng_sim.h.
 *
 * Softening (docs/design.md section 7, as pkdgrav): the cubic-spline kernel of Monaghan &
 * Lattanzio (1985) in the force/potential form of Hernquist & Katz (1989) / GADGET-2,
 * with softening length eps_ij = (s_i + s_j)/2 and support h_ij = 2 eps_ij = s_i + s_j.
 * The pair force is exactly Newtonian for r >= s_i + s_j, so touching or separated
 * spheres feel G m_i m_j / r^2 exactly; only overlapping pairs feel softened gravity
 * (at r -> 0 the potential is -1.4 G m_i m_j / eps_ij and the force goes to zero). */
/* engine.h includes every eng_*.h in the order of their types: start from it */
#include "engine.h"
#ifndef RUBBLE_ENG_GRAVITY_H
#define RUBBLE_ENG_GRAVITY_H

/* Checks the gravity fields of a config (gravity kind, G > 0 and finite, theta in
 * (0, 1.5] for the tree); names the field on failure. */
eng_status eng_gravity_check(const eng_config *cfg, char *err, size_t errlen);

/* The softened pair interaction for separation r2 = r^2 and support hs = s_i + s_j:
 * *fac = (1/r) dphi/dr per unit G m (so a_i = G m_j fac (x_j - x_i)), *pot = phi per
 * unit G m (negative; -1/r for r >= hs). */
void eng_gravity_kernel(double r2, double hs, double *fac, double *pot);

/* Direct O(N^2) summation with the same softening: the reference. Overwrites ax, ay, az
 * (length p->n, m/s^2); *pot (may be NULL) gets the potential energy
 * W = -sum_{i<j} G m_i m_j (kernel), J. */
eng_status eng_gravity_direct(const eng_particles *p, double G, double *ax, double *ay, double *az,
                              double *pot, char *err, size_t errlen);

/* Barnes-Hut octree with quadrupole moments about each cell's centre of mass.
 * Leaves hold up to 16 particles; targets are walked in groups (runs of sibling cells,
 * up to 96 particles: tree_internal.h) that share one interaction list, found by a
 * hierarchical (check-list) walk. A source cell is used
 * as a multipole for a group when d > l/theta + delta (the Barnes-Hut rule l/d < theta
 * in Barnes' 1994 form: l the longest side of the cell's box, delta the offset of its
 * centre of mass from the box centre) and d - b >= smax_group + smax_cell, with d the
 * distance from the cell's centre of mass to the group's bounding box and b the
 * distance from the centre of mass to the cell box's farthest corner; the second rule
 * keeps every softened (overlapping) pair in the exact particle-particle sum.
 * Accepted cells of at most 2 particles are summed exactly. Two distinct particles at
 * exactly the same position do not see each other in the tree (the pair sum skips
 * r = 0, which is how it skips the target itself): zero force either way, but their
 * softened potential -2.8 G m_i m_j/(s_i + s_j) is missing from W. */
typedef struct eng_tree eng_tree;

typedef struct eng_tree_stats {
  size_t n;     /* particles */
  size_t cells; /* cells, leaves included */
  size_t leaves;
  size_t groups;
  double p2p_per_particle; /* particle-particle interactions per particle, last walk */
  double m2p_per_particle; /* cell (multipole) interactions per particle, last walk */
  long builds, refits;     /* counts since eng_tree_new */
} eng_tree_stats;

eng_status eng_tree_new(eng_tree **out, char *err, size_t errlen);
void eng_tree_free(eng_tree *t);
/* Sorts the particles into a fresh octree (Morton order inside the bounding cube)
 * and computes the moments. */
eng_status eng_tree_build(eng_tree *t, const eng_particles *p, char *err, size_t errlen);
/* Keeps the topology and particle order of the last build, recomputes positions,
 * boxes and moments from p (same n): exact moments, only the cells get less compact. */
eng_status eng_tree_refit(eng_tree *t, const eng_particles *p, char *err, size_t errlen);
/* Accelerations from the tree as last built/refitted (p supplies n and the output
 * order only). Overwrites ax, ay, az; *pot (may be NULL) gets W, J. */
eng_status eng_tree_accel(eng_tree *t, const eng_particles *p, double G, double theta, double *ax,
                          double *ay, double *az, double *pot, char *err, size_t errlen);
void eng_tree_get_stats(const eng_tree *t, eng_tree_stats *st);
/* Unit round-off of the tree's interaction kernels: 2^-53 (portable double kernels) or
 * 2^-24 (AVX-512 builds: single-precision kernels relative to each group's centre, as
 * pkdgrav3; ~1e-6 per pair interaction, 2e-4 per multipole interaction (unrefined
 * rsqrt14), both below the opening-angle error; see tree_walk.c). */
double eng_tree_kernel_eps(void);
/* Cost of the last walk in P2P-equivalent interactions (p2p + 2 m2p), all particles. */
double eng_tree_work(const eng_tree *t);

/* One-shot: build a tree, evaluate, free. */
eng_status eng_gravity_tree(const eng_particles *p, double G, double theta, double *ax, double *ay,
                            double *az, double *pot, char *err, size_t errlen);

/* Slow forces = self-gravity (cfg->gravity) + planet tide (cfg->tide). */
typedef struct eng_slow eng_slow;

eng_status eng_slow_new(eng_slow **out, const eng_config *cfg, size_t n, char *err, size_t errlen);
void eng_slow_free(eng_slow *s);
/* Overwrites ax, ay, az (length p->n) with the slow accelerations at time t.
 * Tree mode: rebuilds after eng_slow_invalidate() or when the refitted tree's walk has
 * cost more than a rebuild would have saved (accumulated excess work since the last
 * build > ENG_SLOW_REBUILD_COST = 0.03 walks, slow.c); the decision depends only on
 * the particle states seen since the last build, so a run restored at a sync point
 * repeats bit for bit. */
eng_status eng_slow_accel(eng_slow *s, const eng_particles *p, double t, double *ax, double *ay,
                          double *az, char *err, size_t errlen);
/* The particle order changed (re-sort) or the state was restored: rebuild, never refit,
 * on the next call. Called by the integrator at every sync point. */
void eng_slow_invalidate(eng_slow *s);
/* Self-gravity potential energy of the last eng_slow_accel call, J (0 when off). */
double eng_slow_potential(const eng_slow *s);

typedef struct eng_slow_stats {
  long evals, builds, refits;
  eng_tree_stats tree; /* zero unless gravity is TREE */
} eng_slow_stats;
void eng_slow_get_stats(const eng_slow *s, eng_slow_stats *st);

#endif
