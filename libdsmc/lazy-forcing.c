/* Lazy Brownian forcing: see lazy-forcing.h. */
#include "lazy-forcing.h"

#include <stdlib.h>

/* The margin as a fraction of the speed bound (0.5: wn-hard-2d took 1.99 s
 * CPU, 1.0: 2.06 s, 0.25: 3.05 s, flush-bound): a larger one lowers the
 * acceptance (by 1 / (1 + f) for nu = 1), a smaller one flushes more often
 * (lag_max ~ f^2). */
#define DSMC_LAZY_MARGIN 0.5

int dsmc__lazy_init(dsmc_lazy *lz, size_t n, double D, gsl_rng *rng) {
  *lz = (dsmc_lazy){.active = 1, .D = D, .rng = rng, .lag_max = INFINITY};
  lz->t_last = calloc(n ? n : 1, sizeof *lz->t_last);
  return lz->t_last ? 0 : DSMC_ENOMEM;
}

void dsmc__lazy_free(dsmc_lazy *lz) {
  free(lz->t_last);
  lz->t_last = NULL;
}

/* Internal variance per internal time: physical v = s u and physical time
 * t = tau s^-nu, so Var(du) = 2 D dt / s^2 = 2 D s^-(2+nu) dtau.
 * nu > 0: an untouched particle moves by |w|, |w|^2 ~ kappa lag chi^2_d;
 * P(chi_d > 7 + sqrt(d)) < 1e-11 for every d, so with lag <= lag_max its
 * speed stays below vmax + margin but for a measured-zero count. */
void dsmc__lazy_set_scale(dsmc_lazy *lz, int d, double nu, double log_scale, double vmax) {
  lz->kappa = 2 * lz->D * exp(-(2 + nu) * log_scale);
  if (nu > 0) {
    double z = 7 + sqrt((double)d);
    lz->margin = DSMC_LAZY_MARGIN * vmax;
    lz->lag_max = lz->margin * lz->margin / (z * z * lz->kappa);
  } else {
    lz->margin = 0;
    lz->lag_max = INFINITY;
  }
}

void dsmc__lazy_flush(dsmc_lazy *lz, dsmc_store *store, double t) {
  const int d = store->d;
  double *v = store->v;
  uint64_t touches = lz->touches; /* a flush is counted apart */
  for (size_t i = 0; i < store->n; i++) {
    dsmc__lazy_touch(lz, v + i * (size_t)d, i, d, t);
    lz->t_last[i] = 0;
  }
  lz->touches = touches;
  lz->flushes++;
  lz->now = 0;
}
