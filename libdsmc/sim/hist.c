/* The speed distribution f(c) on logarithmic bins, normalised as a
 * d-dimensional density: f = count / (snapshots N V_bin), with V_bin the
 * volume of the spherical shell, so that the integral of f over d^d c is 1. */
#include "sim.h"
#include "weighted.h"

#include <gsl/gsl_histogram.h>
#include <gsl/gsl_sf_gamma.h>
#include <stdlib.h>

struct dsmc_hist {
  int dim;
  gsl_histogram *h;
  double snapshots, samples;
  double log_unit_ball; /* ln of the volume of the unit d-ball */
  dsmc_whist *weighted; /* a weighted sim's batch-means errors (NULL: Poisson) */
};

gsl_histogram *dsmc__hist_gsl(dsmc_hist *h) { return h->h; }
dsmc_whist **dsmc__hist_weighted(dsmc_hist *h) { return &h->weighted; }

int dsmc_hist_new(int dim, double cmin, double cmax, int bins_per_decade, dsmc_hist **out) {
  if (!out || dim < 1 || !(cmin > 0) || !(cmax > cmin) || bins_per_decade < 1 ||
      !isfinite(cmax))
    return DSMC_EINVAL;
  size_t nb = (size_t)ceil(log10(cmax / cmin) * bins_per_decade);
  if (nb < 1) nb = 1;
  if (nb > 100000) return DSMC_ERANGE;
  dsmc_hist *h = calloc(1, sizeof *h);
  if (!h) return DSMC_ENOMEM;
  h->dim = dim;
  /* the histogram's fields are public (GSL manual); gsl_histogram_alloc
   * would call GSL's process-wide error handler (abort) on ENOMEM, so it
   * is built here and gsl_histogram_free releases it as usual */
  h->h = malloc(sizeof *h->h);
  if (h->h) {
    h->h->n = nb;
    h->h->range = malloc((nb + 1) * sizeof *h->h->range);
    h->h->bin = calloc(nb, sizeof *h->h->bin);
  }
  if (!h->h || !h->h->range || !h->h->bin) {
    dsmc_hist_free(h);
    return DSMC_ENOMEM;
  }
  for (size_t k = 0; k <= nb; k++) h->h->range[k] = cmin * pow(cmax / cmin, (double)k / nb);
  h->log_unit_ball = 0.5 * dim * log(M_PI) - gsl_sf_lngamma(0.5 * dim + 1);
  *out = h;
  return 0;
}

void dsmc_hist_free(dsmc_hist *h) {
  if (!h) return;
  if (h->h) gsl_histogram_free(h->h);
  dsmc__whist_free(h->weighted);
  free(h);
}

void dsmc__hist_snapshot(dsmc_hist *h, double n) {
  h->snapshots += 1;
  h->samples += n;
}

double *dsmc__hist_accumulators(dsmc_hist *h, size_t *bins, double **snapshots,
                                double **samples) {
  *bins = gsl_histogram_bins(h->h);
  *snapshots = &h->snapshots;
  *samples = &h->samples;
  return h->h->bin;
}

int dsmc_hist_accumulate(dsmc_hist *h, dsmc_sim *sim) {
  if (!h || !sim || sim->d != h->dim) return DSMC_EINVAL;
  return dsmc__observe_pass(sim, NULL, 0, NULL, h);
}

size_t dsmc_hist_bins(const dsmc_hist *h) { return h ? gsl_histogram_bins(h->h) : 0; }
double dsmc_hist_snapshots(const dsmc_hist *h) { return h ? h->snapshots : 0; }

int dsmc_hist_bin(const dsmc_hist *h, size_t k, double *lo, double *hi, double *f, double *err,
                  double *count) {
  if (!h || k >= gsl_histogram_bins(h->h)) return DSMC_EINVAL;
  double a, b;
  gsl_histogram_get_range(h->h, k, &a, &b);
  double n = gsl_histogram_get(h->h, k);
  double vol = exp(h->log_unit_ball) * (pow(b, h->dim) - pow(a, h->dim));
  double norm = h->samples > 0 ? 1 / (h->samples * vol) : 0;
  if (lo) *lo = a;
  if (hi) *hi = b;
  if (f) *f = n * norm;
  if (err) *err = sqrt(n) * norm; /* Poisson; snapshots are correlated, see doc */
  if (count) *count = n;
  /* weights: f_err by batch means, count = particles that landed */
  if (h->weighted) dsmc__whist_bin(h->weighted, k, err, count);
  if (h->weighted && err) *err *= h->snapshots * norm;
  return 0;
}
