/* The weighted-particle mode inside a sim (weighted.c, weighted-step.c,
 * weighted-observe.c): the weights stage's store and loop driven by the
 * sim's clock, flows, counters and observers.  Not installed. */
#ifndef DSMC_SIM_WEIGHTED_H
#define DSMC_SIM_WEIGHTED_H

#include <gsl/gsl_histogram.h>

#include "sim/sim.h"
#include "scene/scene-weights.h"
#include "weights/weights.h"

typedef struct dsmc_weights {
  dsmc_wplan plan;
  dsmc_wstore st;
  dsmc_wtarget tg;
  dsmc_wreduce red;
  dsmc_wreduce_stats rstats;
  dsmc_wspeed speed;  /* nu > 0: the speed-biased candidates (speed.s NULL: not used) */
  uint64_t splits, copies, accepted;
  size_t most;      /* the largest count reached */
  dsmc_scale_flow scale; /* the thermostat or friction on log_scale (kind 0: none) */
  double noise_D;   /* white noise (physical D), 0: none */
  double source_rate; /* the energy source: events per particle per unit time (0: none) */
  dsmc_wsource source; /* its V, mode and stream; its batch's momentum and energy */
  gsl_rng *noise_rng;
} dsmc_weights;
/* Sets up the mode when the scene has [weights] (sim->weights stays NULL
 * otherwise): the particles drawn by the sim become equal weights. */
int dsmc__weights_create(dsmc_sim *sim, const dsmc_scene *sc);
void dsmc__weights_free(dsmc_weights *w);
/* The sim's step (sim->advance). */
int dsmc__weights_advance(dsmc_sim *sim, double duration, double until_cpp);

/* Observers: moments and a histogram snapshot in one pass, pair moments. */
int dsmc__weights_observe(dsmc_sim *sim, const double *s, size_t ns, double *out, dsmc_hist *h);
int dsmc__weights_pair_moments(dsmc_sim *sim, const double *s, size_t n, size_t pairs,
                               double *out, double *err);
/* Snapshots: the mode's whole state after the plain sim's (weighted.c). */
struct reader;
void dsmc__weights_save(FILE *fp, const dsmc_weights *w);
int dsmc__weights_restore(struct reader *r, dsmc_weights *w, char *err, const char *path);

/* The message of a call the mode does not serve. */
int dsmc__weights_refuse(const dsmc_sim *sim, const char *what);

/* The histogram's GSL object and its weighted-error slot (hist.c). */
gsl_histogram *dsmc__hist_gsl(dsmc_hist *h);
dsmc_whist **dsmc__hist_weighted(dsmc_hist *h);

#endif
