/* Observables of the scaled state c = v / v0: moments, a2, pair moments.
 * Each is computed only when called (velocities.c gives the velocities). */
#include "sim.h"
#include "weighted.h"

#include <stdlib.h>
#include <string.h>

/* Internal velocities have <v^2> = d/2 after normalisation, but a step may
 * end between normalisations: each observer scales by the store's actual v0. */

/* The one pass of an observation (observe-pass.c, on the sim's threads):
 * each moment is summed in its own accumulators, so values do not depend on
 * what else is observed, and the histogram gets c from the same c^2. */
int dsmc__observe_pass(dsmc_sim *sim, const double *s, size_t n, double *out, dsmc_hist *h) {
  if (sim->weights) return dsmc__weights_observe(sim, s, n, out, h);
  int st = dsmc__observe_threads(sim, s, n, out, h ? dsmc__hist_gsl(h) : NULL);
  if (st) return st;
  for (size_t k = 0; k < n; k++) out[k] /= (double)sim->n;
  if (n) sim->work.moment_evals++;
  if (h) {
    dsmc__hist_snapshot(h, (double)sim->n);
    sim->work.hist_evals++;
  }
  return 0;
}

int dsmc_sim_moments(dsmc_sim *sim, const double *s, size_t n, double *out) {
  if (!sim || (n && (!s || !out))) return DSMC_EINVAL;
  for (size_t k = 0; k < n; k++)
    if (!(s[k] > -sim->d)) return DSMC_ERANGE;
  return dsmc__observe_pass(sim, s, n, out, NULL);
}

int dsmc_sim_a2(dsmc_sim *sim, double *a2) {
  if (!sim || !a2) return DSMC_EINVAL;
  const double s[2] = {2, 4};
  double m[2];
  int st = dsmc_sim_moments(sim, s, 2, m);
  if (st) return st;
  *a2 = sim->d / (sim->d + 2.0) * m[1] / (m[0] * m[0]) - 1;
  return 0;
}

int dsmc_sim_pair_moments(dsmc_sim *sim, const double *s, size_t n, size_t pairs, double *out,
                          double *err) {
  if (!sim || (n && (!s || !out)) || pairs < 2) return DSMC_EINVAL;
  for (size_t k = 0; k < n; k++)
    if (!(s[k] > -sim->d)) return DSMC_ERANGE;
  if (sim->weights) return dsmc__weights_pair_moments(sim, s, n, pairs, out, err);
  double *sum = calloc(2 * n + 1, sizeof *sum), *sum2 = sum + n;
  if (!sum) return DSMC_ENOMEM;
  int st = dsmc__pair_sums_threads(sim, s, n, pairs, sum, sum2);
  if (st) {
    free(sum);
    return st;
  }
  for (size_t k = 0; k < n; k++) {
    double mean = sum[k] / (double)pairs;
    out[k] = mean;
    if (err) {
      double var = (sum2[k] / (double)pairs - mean * mean) * pairs / (pairs - 1.0);
      err[k] = sqrt(fmax(var, 0) / (double)pairs);
    }
  }
  free(sum);
  sim->work.pair_evals++;
  return 0;
}
