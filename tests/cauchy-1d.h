/* The d = 1 Gaussian-thermostat Maxwell gas at alpha = 1/2, whose scaled
 * steady state is known in closed form, f(c) = 2 / (pi (1 + c^2)^2): its
 * exact quantiles of |c| and the quantile ratios of simulated snapshots.
 * Shared by tests/test-forcing-cauchy-1d.c and
 * examples/benchmarks/cauchy-quantiles.c (header-only, test code). */
#ifndef DSMC_TESTS_CAUCHY_1D_H
#define DSMC_TESTS_CAUCHY_1D_H
#include <dsmc.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_roots.h>
#include <gsl/gsl_sort.h>
#include <math.h>
#include <stdlib.h>

#include "test-forcing-util.h"

/* the probabilities whose quantiles are compared: ratios q50/q25, q75/q50, q90/q50 */
static const double cauchy_P[4] = {0.25, 0.5, 0.75, 0.9};

static double cauchy_cdf_minus(double x, void *P) { /* P(|c| < x) - P */
  return (2 / M_PI) * (atan(x) + x / (1 + x * x)) - *(double *)P;
}

/* the exact quantile of |c| at probability P (0 < P < 1), by Brent's method */
static inline double cauchy_quantile(double P) {
  gsl_function F = {cauchy_cdf_minus, &P};
  gsl_root_fsolver *s = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
  gsl_root_fsolver_set(s, &F, 0, 1e6);
  double x = 0;
  for (int it = 0; it < 200; it++) {
    gsl_root_fsolver_iterate(s);
    x = gsl_root_fsolver_root(s);
    if (gsl_root_test_interval(gsl_root_fsolver_x_lower(s), gsl_root_fsolver_x_upper(s), 0,
                               1e-14) != GSL_CONTINUE)
      break;
  }
  gsl_root_fsolver_free(s);
  return x;
}

/* the exact ratios q50/q25, q75/q50, q90/q50 */
static inline void cauchy_exact_ratios(double want[3]) {
  double q[4];
  for (int k = 0; k < 4; k++) q[k] = cauchy_quantile(cauchy_P[k]);
  want[0] = q[1] / q[0];
  want[1] = q[2] / q[1];
  want[2] = q[3] / q[1];
}

/* steps sim (N particles) 100 units for the c^-4 tail to build up from the
 * Maxwellian, then pushes the three ratios of `snaps` snapshots one unit
 * apart into r; returns dsmc_sim_step's status */
static inline int cauchy_sample_ratios(dsmc_sim *sim, size_t N, int snaps, tf_series r[3]) {
  int st = dsmc_sim_step(sim, 100);
  double *c = malloc(N * sizeof *c);
  if (!c) return DSMC_ENOMEM;
  for (int m = 0; !st && m < snaps; m++) {
    st = dsmc_sim_step(sim, 1);
    dsmc_sim_scaled_velocities(sim, c, N);
    for (size_t i = 0; i < N; i++) c[i] = fabs(c[i]);
    gsl_sort(c, 1, N);
    double x[4];
    for (int k = 0; k < 4; k++) x[k] = c[(size_t)(cauchy_P[k] * (N - 1))];
    tf_push(&r[0], x[1] / x[0]);
    tf_push(&r[1], x[2] / x[1]);
    tf_push(&r[2], x[3] / x[1]);
  }
  free(c);
  return st;
}
#endif
