/* The observation passes on the sim's threads, with sums that do not
 * depend on their count: the particles (or pairs) fall in fixed blocks of
 * DSMC_OBS_BLOCK, each block is summed in index order, and the blocks'
 * sums are added in block order.  Histogram counts are whole numbers (exact
 * in a double to 2^53), so per-thread counts add to the same bins in any
 * order. */
#include "sim.h"

#include <gsl/gsl_histogram.h>
#include <stdlib.h>
#include <string.h>

#ifdef _OPENMP
#include <omp.h>
#endif

enum { DSMC_OBS_BLOCK = 4096, DSMC_OBS_PAIRS = 1 << 16 };

static inline double power_of(double c2, double s) {
  return s == 2 ? c2 : s == 4 ? c2 * c2 : s == 6 ? c2 * c2 * c2 : pow(c2, 0.5 * s);
}

/* Block b of the particles: its sums of c^s[k] into part, and its speeds'
 * bins into counts (when the histogram is observed). */
static void moments_block(const dsmc_sim *sim, size_t b, double inv_v0_2, const double *s,
                          size_t ns, double *part, gsl_histogram *bins, double *counts) {
  const double *v = sim->store.v;
  const int d = sim->d;
  size_t lo = b * DSMC_OBS_BLOCK, hi = lo + DSMC_OBS_BLOCK < sim->n ? lo + DSMC_OBS_BLOCK : sim->n;
  for (size_t k = 0; k < ns; k++) part[k] = 0;
  for (size_t i = lo; i < hi; i++) {
    double c2 = 0;
    for (int j = 0; j < d; j++) c2 += v[i * d + j] * v[i * d + j];
    c2 *= inv_v0_2;
    for (size_t k = 0; k < ns; k++) part[k] += power_of(c2, s[k]);
    double c = sqrt(c2);
    size_t at; /* out of range: ignored, and never given to gsl_histogram_find, which
                * would call GSL's process-wide error handler */
    if (counts && c >= bins->range[0] && c < bins->range[bins->n] &&
        !gsl_histogram_find(bins, c, &at))
      counts[at] += 1;
  }
}

int dsmc__observe_threads(dsmc_sim *sim, const double *s, size_t ns, double *out,
                          gsl_histogram *bins) {
  const int T = sim->blocks.threads;
  size_t nb = (sim->n + DSMC_OBS_BLOCK - 1) / DSMC_OBS_BLOCK, nbins = bins ? bins->n : 0;
  double v0 = dsmc__store_v0(&sim->store), inv_v0_2 = 1 / (v0 * v0);
  double *part = malloc((nb * ns + 1) * sizeof *part);
  double *counts = bins ? calloc((size_t)T * nbins, sizeof *counts) : NULL;
  if (!part || (bins && !counts)) {
    free(part);
    free(counts);
    return DSMC_ENOMEM;
  }
#pragma omp parallel for num_threads(T) schedule(static)
  for (size_t b = 0; b < nb; b++) {
    int th = 0;
#ifdef _OPENMP
    th = omp_get_thread_num();
#endif
    moments_block(sim, b, inv_v0_2, s, ns, part + b * ns, bins,
                  counts ? counts + (size_t)th * nbins : NULL);
  }
  for (size_t k = 0; k < ns; k++) out[k] = 0;
  for (size_t b = 0; b < nb; b++)
    for (size_t k = 0; k < ns; k++) out[k] += part[b * ns + k];
  for (int t = 0; t < T && bins; t++)
    for (size_t k = 0; k < nbins; k++) bins->bin[k] += counts[(size_t)t * nbins + k];
  free(part);
  free(counts);
  return 0;
}

/* Pairs [lo, hi) of a drawn set: sums of g^s[k] and of their squares. */
static void pairs_block(const dsmc_sim *sim, const uint32_t *pi, const uint32_t *pj, size_t lo,
                        size_t hi, double inv_v0_2, const double *s, size_t ns, double *sum,
                        double *sum2) {
  const int d = sim->d;
  const double *v = sim->store.v;
  for (size_t k = 0; k < ns; k++) sum[k] = sum2[k] = 0;
  for (size_t m = lo; m < hi; m++) {
    double g2 = 0;
    for (int c = 0; c < d; c++) {
      double g = v[(size_t)pi[m] * d + c] - v[(size_t)pj[m] * d + c];
      g2 += g * g;
    }
    g2 *= inv_v0_2;
    for (size_t k = 0; k < ns; k++) {
      double x = pow(g2, 0.5 * s[k]);
      sum[k] += x;
      sum2[k] += x * x;
    }
  }
}

int dsmc__pair_sums_threads(dsmc_sim *sim, const double *s, size_t ns, size_t pairs, double *sum,
                            double *sum2) {
  const int T = sim->blocks.threads;
  const size_t nb = DSMC_OBS_PAIRS / DSMC_OBS_BLOCK;
  double v0 = dsmc__store_v0(&sim->store), inv_v0_2 = 1 / (v0 * v0);
  uint32_t *pi = malloc(2 * DSMC_OBS_PAIRS * sizeof *pi), *pj = pi ? pi + DSMC_OBS_PAIRS : NULL;
  double *part = malloc((2 * nb * ns + 1) * sizeof *part);
  if (!pi || !part) {
    free(pi);
    free(part);
    return DSMC_ENOMEM;
  }
  for (size_t k = 0; k < ns; k++) sum[k] = sum2[k] = 0;
  for (size_t m0 = 0; m0 < pairs; m0 += DSMC_OBS_PAIRS) {
    size_t len = pairs - m0 < DSMC_OBS_PAIRS ? pairs - m0 : DSMC_OBS_PAIRS;
    for (size_t m = 0; m < len; m++) { /* the observation stream, in order */
      size_t i = dsmc_rng_index(sim->obs_rng, sim->n), j = dsmc_rng_index(sim->obs_rng, sim->n - 1);
      pi[m] = (uint32_t)i;
      pj[m] = (uint32_t)(j + (j >= i));
    }
    size_t used = (len + DSMC_OBS_BLOCK - 1) / DSMC_OBS_BLOCK;
#pragma omp parallel for num_threads(T) schedule(static)
    for (size_t b = 0; b < used; b++) {
      size_t hi = (b + 1) * DSMC_OBS_BLOCK < len ? (b + 1) * DSMC_OBS_BLOCK : len;
      pairs_block(sim, pi, pj, b * DSMC_OBS_BLOCK, hi, inv_v0_2, s, ns, part + 2 * b * ns,
                  part + (2 * b + 1) * ns);
    }
    for (size_t b = 0; b < used; b++)
      for (size_t k = 0; k < ns; k++) {
        sum[k] += part[2 * b * ns + k];
        sum2[k] += part[(2 * b + 1) * ns + k];
      }
  }
  free(pi);
  free(part);
  return 0;
}
