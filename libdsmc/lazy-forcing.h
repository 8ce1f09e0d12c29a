/* Lazy Brownian forcing: white noise applied to a particle only when it is
 * touched, exactly.  Brownian increments over disjoint intervals are
 * independent Gaussians whose variances add, so a particle last brought up
 * to date at internal time t_i is at time t in law
 *     v_i(t) = v_i(t_i) + sqrt(kappa (t - t_i)) N(0, 1)   (per component)
 * whatever happened to the others in between.  The collision loop calls
 * dsmc__lazy_touch on both rows of every candidate before it reads them;
 * observations, renormalisations and snapshots flush everybody.
 *
 * Times are internal (the collision loop's clock) since the last flush, the
 * epoch: the scale log_scale is constant between flushes, so kappa is too.
 * Not installed. */
#ifndef DSMC_LAZY_FORCING_H
#define DSMC_LAZY_FORCING_H

#include "dsmc-sdk.h"
#include "store.h"

typedef struct dsmc_lazy {
  int active;       /* a Brownian flow is applied lazily */
  double D;         /* physical noise strength: variance 2 D per unit physical time */
  double kappa;     /* internal variance per component per unit internal time */
  double *t_last;   /* per particle: internal time of its last update since the epoch */
  double now;       /* internal time since the epoch at the start of the batch */
  double margin;    /* nu > 0: the majorant uses vmax + margin (untouched particles) */
  double lag_max;   /* nu > 0: flush before the epoch is older than this */
  double dE;        /* sum of |v|^2 changes by increments since it was read (internal) */
  uint64_t touches; /* particles brought up to date by the loop */
  uint64_t flushes; /* passes that brought everyone up to date */
  uint64_t over_bound; /* nu > 0: candidates whose g exceeded the majorant's bound */
  gsl_rng *rng;     /* the forcing's own stream */
} dsmc_lazy;

/* Allocates t_last (zeroed); returns 0 or DSMC_ENOMEM. */
int dsmc__lazy_init(dsmc_lazy *lz, size_t n, double D, gsl_rng *rng);
void dsmc__lazy_free(dsmc_lazy *lz);

/* Sets kappa, margin and lag_max for the current scale and speed bound
 * (after a flush: the epoch is then 0). */
void dsmc__lazy_set_scale(dsmc_lazy *lz, int d, double nu, double log_scale, double vmax);

/* Brings every particle up to internal time `t` (since the epoch) and starts
 * a new epoch.  One pass.  The energy change waits in dE for the caller. */
void dsmc__lazy_flush(dsmc_lazy *lz, dsmc_store *store, double t);

/* Brings row i (vi = v + i d) up to internal time t since the epoch. */
static inline DSMC_ALWAYS_INLINE_ void dsmc__lazy_touch(dsmc_lazy *lz, double *vi, size_t i,
                                                        int d, double t) {
  double lag = t - lz->t_last[i];
  if (!(lag > 0)) return;
  double a = sqrt(lz->kappa * lag), e = 0;
  for (int k = 0; k < d; k++) {
    double x = vi[k], y = x + a * dsmc_rng_gaussian(lz->rng);
    e += y * y - x * x;
    vi[k] = y;
  }
  lz->dE += e;
  lz->t_last[i] = t;
  lz->touches++;
}

#endif
