/* Helpers shared by the pile builders (pack_hcp.c, pack_rcp.c, spinup.c); not public. */
#ifndef RUBBLE_PILE_INTERNAL_H
#define RUBBLE_PILE_INTERNAL_H
#include "engine.h"

/* Packing fraction N (r/R)^3 of equal spheres in the body's sphere. */
double eng_pile_packing(const eng_pile_params *pp, size_t n);
/* Sets every mass from pp's particle density, or from bulk_density / packing. */
void eng_pile_set_density(const eng_pile_params *pp, eng_particles *p);
/* Moves the centre of mass to the origin and removes the mean velocity. */
void eng_pile_recentre(eng_particles *p);
/* Fills a report's n, mass, packing and densities. */
void eng_pile_report_basic(const eng_pile_params *pp, const eng_particles *p, eng_pile_report *rep);

/* Runs sim until the kinetic energy in the co-rotating frame (eng_pile_ke_corotating,
 * within r_measure) falls below ke_stop, checked every `chunk` steps once t_min has passed. With
 * drag_time > 0 the motion relative to the rigid rotation w = I^-1 L is damped by
 * exp(-dt / drag_time) at each check: L and the rigid spin are untouched. Reaching t_max
 * unsettled is ENG_ERR_NUMERICAL naming the stage and the energies, unless accept_at_max. */
typedef struct eng_pile_settle_opts {
  const char *stage;   /* for progress and messages */
  double t_min, t_max; /* s of simulated time in this call */
  double ke_stop;      /* J */
  double drag_time;    /* s, 0 = none */
  long chunk;          /* steps between checks (a multiple of grav_every) */
  double r_measure;    /* count only particles within this distance of the centre of
                        * mass, m (0 = all): the RCP collapse's loose surface, which
                        * carving removes, creeps for ever without friction */
  int accept_at_max;   /* 1: reaching t_max ends the settle without an error */
} eng_pile_settle_opts;

eng_status eng_pile_settle(eng_sim *sim, const eng_pile_settle_opts *o, eng_pile_progress_fn cb,
                           void *user, double *t_used, double *ke_end, char *err, size_t errlen);
/* eng_sim_run for nsteps with cb(stage, fraction, user) polled after every step (a chunk
 * of a large pile takes seconds: heartbeats and stop requests must not wait for its end);
 * cb nonzero: ENG_STOPPED. cb may be NULL. The callback changes no state. */
eng_status eng_pile_run(eng_sim *sim, long nsteps, const char *stage, double fraction,
                        eng_pile_progress_fn cb, void *user, char *err, size_t errlen);
/* Copies the sim's particles into dst (allocated here), ordered by id. */
eng_status eng_pile_copy_by_id(const eng_particles *src, eng_particles *dst, char *err,
                               size_t errlen);

#endif
