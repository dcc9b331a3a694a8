/* Private: the octree's layout, shared by tree.c (build, refit, moments) and
 * tree_walk.c (interaction lists and kernels). */
#ifndef RUBBLE_TREE_INTERNAL_H
#define RUBBLE_TREE_INTERNAL_H

#include <stdint.h>
#include "engine.h"

#ifndef ENG_TREE_LEAF
#define ENG_TREE_LEAF 16 /* most particles in a leaf (more only at ENG_TREE_LEVELS) */
#endif
#ifndef ENG_TREE_GROUP
#define ENG_TREE_GROUP                                                                             \
  96 /* most targets sharing one interaction list: sibling
                               * cells are merged up to this */
#endif
#define ENG_TREE_LEVELS 21 /* Morton key bits per dimension (and most tree levels) */
#ifndef ENG_TREE_P2P_CELL
#define ENG_TREE_P2P_CELL                                                                          \
  2 /* an accepted cell this small is summed exactly: cheaper
                               * than its quadrupole and exact */
#endif

/* Hot fields first: the walk reads cx..count, the M2P gather reads m and q. */
typedef struct eng_tree_cell {
  double cx, cy, cz;      /* centre of mass, m */
  double bmax;            /* centre of mass to the box's farthest corner, m */
  double len;             /* the box's longest side l, m */
  double delta;           /* offset of the centre of mass from the box centre, m: the cell
                        * is opened within l/theta + delta (Barnes 1994) */
  double smax;            /* largest particle radius inside, m */
  uint32_t first, count;  /* particle range in tree order */
  uint32_t child, nchild; /* children are cells child..child+nchild-1; nchild 0: leaf */
  double m;               /* mass, kg */
  double q[6];            /* traceless quadrupole about the centre of mass, sum m (3 d d - d^2 1):
                        * xx, xy, xz, yy, yz, zz, kg m^2 */
  double lo[3], hi[3];    /* bounding box of the particle centres, m */
} eng_tree_cell;

/* What the walk reads of a cell, packed into one 64-byte line (copied from the cells
 * by eng_tree_moments). */
typedef struct eng_tree_wcell {
  double cx, cy, cz; /* centre of mass, m */
  double len, delta; /* opening: d > len/theta + delta */
  double reach;      /* bmax + smax: d - reach >= smax_group keeps softened pairs exact */
  uint32_t child, nchild, count;
  uint32_t first; /* first particle */
} eng_tree_wcell;

/* A target group: consecutive sibling cells (particles first..first+count-1). */
typedef struct eng_tree_group {
  uint32_t first, count;
  double lo[3], hi[3]; /* box of the particle centres, m */
  double smax;         /* largest radius, m */
} eng_tree_group;

/* NaN-free min/max that compile to one instruction (libm's fmin/fmax are calls). */
static inline double eng_tree_max(double a, double b) { return a > b ? a : b; }
static inline double eng_tree_min(double a, double b) { return a < b ? a : b; }

struct eng_tree {
  size_t n, cap;             /* particles in the last build; allocated */
  double *x, *y, *z, *m, *s; /* particles in tree order */
  uint32_t *perm;            /* tree slot -> caller's index */
  uint64_t *key, *key2;      /* build scratch: Morton keys */
  uint32_t *idx2;            /* build scratch */
  eng_tree_cell *cell;
  eng_tree_wcell *wc; /* walk view of the cells, same indices */
  double *wv[6];      /* the same as arrays (cx cy cz len delta reach), for
                                  * testing all children of a cell at once */
  uint32_t *wchild, *wnchild, *wcount;
  float *fmq[7]; /* m and q[6] of every cell in single precision */
  size_t ncell, cellcap;
  eng_tree_group *group; /* targets that share one interaction list */
  size_t ngroup, groupcap;
  /* walk scratch, sized at build */
  double *ax, *ay, *az, *phi; /* results in tree order (per unit G) */
  uint32_t *lp, *lc;          /* walk output: P2P cells, M2P cells */
  uint32_t *pend;             /* cells still undecided, one segment per level */
  size_t pendcap;
  double *bx, *by, *bz, *bm, *bs;    /* gathered P2P sources (double kernels) */
  double *cx, *cy, *cz, *cm, *cq[6]; /* gathered M2P cells (double kernels) */
  float *fb[5];                      /* gathered P2P sources (float kernels): x y z m s */
  float *fc[10];                     /* gathered M2P cells (float kernels): x y z m q[6] */
  size_t lpcap, bufcap, cbufcap;
  /* statistics */
  double p2p, m2p; /* interactions of the last walk */
  long builds, refits;
};

/* tree.c */
void eng_tree_moments(eng_tree *t);
/* tree_walk.c: frees the walk's buffers */
void eng_tree_walk_free(eng_tree *t);

#endif
