/* The N-dependence study of tests/test-forcing-cauchy-1d: d = 1 Maxwell
 * molecules (alpha = 0.5) under the Gaussian thermostat, whose scaled state
 * is f(c) = 2 / (pi (1 + c^2)^2).  Prints one TSV row per run: the quantile
 * ratios q50/q25, q75/q50, q90/q50 of |c| averaged over snapshots one unit
 * of time apart, their batch-mean standard errors (10 blocks) and their
 * deviations from the exact ratios in standard errors.
 *   usage: cauchy-quantiles N SEED exact|split [SNAPSHOTS] [HEADER] */
#include <dsmc.h>
#include <gsl/gsl_sort.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../../tests/test-forcing-util.h"

static double cdf(double x) { return (2 / M_PI) * (atan(x) + x / (1 + x * x)); }
static double quant(double P) { /* bisection on the exact P(|c| < x) */
  double lo = 0, hi = 1e6;
  for (int k = 0; k < 200; k++) {
    double mid = 0.5 * (lo + hi);
    if (cdf(mid) < P) lo = mid;
    else hi = mid;
  }
  return 0.5 * (lo + hi);
}

int main(int argc, char **argv) {
  if (argc < 4) {
    fprintf(stderr, "usage: cauchy-quantiles N SEED exact|split [SNAPSHOTS] [header]\n");
    return 2;
  }
  size_t N = (size_t)atof(argv[1]);
  long seed = atol(argv[2]);
  const char *flows = argv[3];
  int snaps = argc > 4 ? atoi(argv[4]) : 2000;
  if (argc > 5)
    printf("N\tseed\tflows\tsnapshots\tq50_q25\tse1\tdev1\tq75_q50\tse2\tdev2\tq90_q50\tse3\tdev3\n");
  const double P[4] = {0.25, 0.5, 0.75, 0.9};
  double q[4];
  for (int k = 0; k < 4; k++) q[k] = quant(P[k]);
  double want[3] = {q[1] / q[0], q[2] / q[1], q[3] / q[1]};
  char text[512];
  snprintf(text, sizeof text,
           "[system]\ndim = 1\nparticles = %zu\nseed = %ld\n[kernel maxwell]\nalpha = 0.5\n"
           "[forcing gaussian]\n[run]\nduration = 1\ndt = 0.5\nflows = %s\n",
           N, seed, flows);
  dsmc_scene *sc;
  dsmc_sim *sim;
  dsmc_scene_new(&sc);
  if (dsmc_scene_load_string(sc, text, "cauchy") || dsmc_sim_create(sc, &sim)) {
    fprintf(stderr, "cauchy-quantiles: %s\n", dsmc_scene_errmsg(sc));
    return 1;
  }
  dsmc_scene_free(sc);
  int st = dsmc_sim_step(sim, 100); /* the c^-4 tail builds up from the Maxwellian */
  double *c = malloc(N * sizeof *c);
  tf_series r[3] = {{0}};
  for (int m = 0; !st && m < snaps; m++) {
    st = dsmc_sim_step(sim, 1);
    dsmc_sim_scaled_velocities(sim, c, N);
    for (size_t i = 0; i < N; i++) c[i] = fabs(c[i]);
    gsl_sort(c, 1, N);
    double x[4];
    for (int k = 0; k < 4; k++) x[k] = c[(size_t)(P[k] * (N - 1))];
    tf_push(&r[0], x[1] / x[0]);
    tf_push(&r[1], x[2] / x[1]);
    tf_push(&r[2], x[3] / x[1]);
  }
  if (st) {
    fprintf(stderr, "cauchy-quantiles: %s\n", dsmc_sim_errmsg(sim));
    return 1;
  }
  printf("%zu\t%ld\t%s\t%d", N, seed, flows, snaps);
  for (int k = 0; k < 3; k++) {
    double m = tf_mean(&r[k]), e = tf_batch_err(&r[k], 10);
    printf("\t%.5f\t%.5f\t%.2f", m, e, (m - want[k]) / e);
    tf_free(&r[k]);
  }
  printf("\n");
  free(c);
  dsmc_sim_free(sim);
  return 0;
}
