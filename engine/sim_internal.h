/* Private to the contact/integrator files: the sim's layout and the helpers between
 * neighbors.c, history.c, sfc.c, contact.c, integrate.c and sim.c. */
#ifndef RUBBLE_SIM_INTERNAL_H
#define RUBBLE_SIM_INTERNAL_H

#include "engine.h"

/* Contact history per listed pair (docs/design.md section 7), one array per component so that
 * the contact kernel streams them. n_old = 0 marks a pair not touching at the last
 * evaluation (a live contact has |n_old| = 1). */
enum {
  ENG_KR_X,
  ENG_KR_Y,
  ENG_KR_Z,
  ENG_KR_S,
  ENG_KR_VX,
  ENG_KR_VY,
  ENG_KR_VZ,
  ENG_KR_IM,
  ENG_KR_WX,
  ENG_KR_WY,
  ENG_KR_WZ,
  ENG_KR = 16
};
enum {
  ENG_H_SX,
  ENG_H_SY,
  ENG_H_SZ,
  ENG_H_RX,
  ENG_H_RY,
  ENG_H_RZ,
  ENG_H_TT,
  ENG_H_NX,
  ENG_H_NY,
  ENG_H_NZ,
  ENG_H_COUNT
};

/* Verlet list: pairs (i, j), i < j, within s_i + s_j + skin at the build, sorted by
 * (i, j) so that the force sum has one canonical order whatever the skin. */
typedef struct eng_pairs {
  size_t n, cap;
  uint32_t *i, *j;
  double *h[ENG_H_COUNT];
} eng_pairs;

/* Cell grid hashed by integer cell coordinates: memory grows with N only. */
typedef struct eng_grid {
  size_t ncap;              /* particle capacity */
  int64_t *cx, *cy, *cz;    /* cell of each particle */
  uint32_t *cell;           /* cell index of each particle */
  uint32_t *order;          /* particles grouped by cell, increasing index inside */
  uint32_t *cstart, *cfill; /* per cell (<= n cells) */
  int64_t *ckey;            /* 3 per cell: the cell coordinates */
  size_t hcap;              /* hash slots, power of 2, >= 2 n */
  int32_t *slot;            /* cell index or -1 */
  uint32_t *rowc;           /* n + 1: pairs per row, then row starts */
  struct eng_pbuf {         /* unsorted pairs, one buffer per thread of the build */
    uint32_t *i, *j;
    size_t n, cap;
  } buf[ENG_MAX_THREADS];
} eng_grid;

struct eng_sim {
  eng_config cfg;
  eng_particles p;
  double *im, *iI, *mob;   /* 1/m, 1/(0.4 m s^2), 1 (free) or 0 (fixed) */
  double *kr;              /* per particle ENG_KR doubles for the contact kernel:
                                  x, y, z, s, predicted v (damping terms), 1/m, predicted w;
                                  one record per particle keeps a pair's reads on 2 lines */
  double *x0, *y0, *z0;    /* positions at the last list build */
  double *asx, *asy, *asz; /* slow accelerations of the last slow evaluation */
  double *tmp;             /* n scratch doubles (permutations) */
  uint32_t *perm, *iperm;  /* scratch: new -> old index, old -> new */
  void *sortbuf;           /* scratch: eng_sfc_scratch_bytes(n) */
  eng_slow *slow;
  int slow_on;
  eng_grid grid;
  eng_pairs pairs, pairs_old;
  eng_contact_rec *recs; /* export buffer, cap = pairs.cap */
  size_t recs_cap;
  int simd;     /* 1: AVX-512 contact kernel (same bits as the scalar one) */
  int nthreads; /* threads of the step loop (cfg.threads, >= 1) */
  /* the contact sum over threads (contact.c), for the list of rebuild count tl_rebuilds,
   * tl_n pairs, tl_nn particles and tl_threads threads */
  uint32_t part[ENG_MAX_THREADS + 1];    /* thread t sums the rows of particles part[t].. */
  uint32_t bfirst[ENG_MAX_THREADS + 1];  /* its first boundary particle in blist */
  uint32_t bpfirst[ENG_MAX_THREADS + 1]; /* its first boundary pair in bpair */
  uint32_t *rstart;                      /* n + 1: row starts */
  uint8_t *bnd;                          /* n: 1 where another thread's row names it as j */
  double *rsum;                          /* 6 n: row sums of the boundary particles */
  uint32_t *bstart, *blist;              /* n + 2: slots of each particle; the boundary ones */
  uint32_t *bpair, *bslot;               /* pairs naming a boundary j; their slots by j */
  double *po;                            /* 6 per boundary pair: force, torque on j */
  size_t nbp, tl_ncap, tl_pcap, tl_n, tl_nn;
  int tl_threads;
  long tl_rebuilds;
  double skin, smax;
  long sync;        /* sync interval, steps */
  double t, t_base; /* t = t_base + (step - step_base) h */
  long step, step_base;
  int need_rebuild;
  double cn_coef, cs_coef; /* C_N / sqrt(mu), C_S / sqrt(mu) */
  double max_ov;           /* since reset */
  double last_max_ov;      /* of the last evaluation */
  long n_warn;
  size_t n_contacts;
  long n_rebuilds;
  double t_nb, t_ct, t_in; /* timers, s */
};

double eng_min_reduced_mass(const eng_particles *p);

/* neighbors.c */
void eng_grid_free(eng_grid *g);
void eng_pairs_free(eng_pairs *pr);
eng_status eng_pairs_reserve(eng_pairs *pr, size_t cap);
/* Builds pr (sorted (i, j), history zeroed) from the positions of p, the cells split over
 * nthreads (the sorted list is the same for any count). Pairs of two fixed particles are
 * left out. */
eng_status eng_neighbors_build(eng_grid *g, eng_pairs *pr, const eng_particles *p, double skin,
                               double smax, int nthreads);
size_t eng_grid_bytes(const eng_grid *g);

/* history.c: moves the history of the live contacts of `old` into `nw`; iperm maps old
 * particle index -> new (NULL: unchanged order); over nthreads. */
void eng_history_carry(const eng_pairs *old, eng_pairs *nw, const uint32_t *iperm, int nthreads);
/* Copies pair ko of old into pair kn of nw, flipping the frame when swap. */
void eng_history_copy(const eng_pairs *old, size_t ko, eng_pairs *nw, size_t kn, int swap);
/* Looks up pair (a, b), a < b, in the sorted list; -1 if absent. */
long eng_pairs_find(const eng_pairs *pr, uint32_t a, uint32_t b);

/* sfc.c: perm[k] = old index of the particle that goes to position k; iperm inverse. */
size_t eng_sfc_scratch_bytes(size_t n);
void eng_sfc_order(const eng_particles *p, void *scratch, uint32_t *perm, uint32_t *iperm);
/* Applies perm to every per-particle array of the sim (tmp: n doubles scratch). */
void eng_sfc_apply(eng_sim *sim);

/* contact.c: forces and torques of all contacts plus g and central pull into p->f, p->t
 * (overwritten); updates the history; sets n_contacts, last_max_ov, n_warn. */
void eng_contact_forces(eng_sim *sim);
/* Frees the threaded contact sum's arrays. */
void eng_contact_free(eng_sim *sim);
/* 1 when this CPU runs the AVX-512 contact kernel. */
int eng_contact_simd_available(void);
/* Spring energy of the live contacts at the current positions, J. */
double eng_contact_spring_energy(const eng_sim *sim);

/* integrate.c */
eng_status eng_sim_rebuild(eng_sim *sim, int resort);
eng_status eng_slow_eval(eng_sim *sim, char *err, size_t errlen);
double eng_now(void);

#endif
