/* The N-dependence study of tests/test-forcing-cauchy-1d: d = 1 Maxwell
 * molecules (alpha = 0.5) under the Gaussian thermostat, whose scaled state
 * is f(c) = 2 / (pi (1 + c^2)^2).  Prints one TSV row per run: the quantile
 * ratios q50/q25, q75/q50, q90/q50 of |c| averaged over snapshots one unit
 * of time apart, their batch-mean standard errors (10 blocks) and their
 * deviations from the exact ratios in standard errors.
 *   usage: cauchy-quantiles N SEED exact|split [SNAPSHOTS] [HEADER] */
#include <dsmc.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../../tests/cauchy-1d.h"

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
  double want[3];
  cauchy_exact_ratios(want);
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
  tf_series r[3] = {{0}};
  int st = cauchy_sample_ratios(sim, N, snaps, r);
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
  dsmc_sim_free(sim);
  return 0;
}
