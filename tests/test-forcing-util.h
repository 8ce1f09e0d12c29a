/* Helpers shared by the forcing tests: exact rates, batch-mean errors and
 * the slope of ln f against ln c. */
#ifndef DSMC_TEST_FORCING_UTIL_H
#define DSMC_TEST_FORCING_UTIL_H
#include <dsmc.h>
#include <math.h>
#include <stdlib.h>

/* beta_s = Gamma(d/2) Gamma((s+1)/2) / (sqrt(pi) Gamma((s+d)/2)); 1 in d = 1. */
static inline double tf_beta(int d, double s) {
  if (d == 1) return 1;
  return exp(lgamma(0.5 * d) + lgamma(0.5 * (s + 1)) - 0.5 * log(M_PI) - lgamma(0.5 * (s + d)));
}
/* lambda_2 = 2 p q beta_(sigma+2). */
static inline double tf_lambda2(int d, double alpha, double sigma) {
  double p = 0.5 * (1 + alpha);
  return 2 * p * (1 - p) * tf_beta(d, d == 1 ? 2 : sigma + 2);
}

/* Samples of a time series; mean and batch-means standard error over nb
 * contiguous blocks (valid when a block is longer than the correlation time). */
typedef struct tf_series {
  double *x;
  size_t n, cap;
} tf_series;
static inline void tf_push(tf_series *s, double v) {
  if (s->n == s->cap) {
    s->cap = s->cap ? 2 * s->cap : 256;
    s->x = realloc(s->x, s->cap * sizeof *s->x);
  }
  s->x[s->n++] = v;
}
static inline double tf_mean(const tf_series *s) {
  double m = 0;
  for (size_t k = 0; k < s->n; k++) m += s->x[k];
  return m / (double)s->n;
}
static inline double tf_batch_err(const tf_series *s, int nb) {
  double m = tf_mean(s), v = 0;
  for (int b = 0; b < nb; b++) {
    size_t lo = s->n * b / nb, hi = s->n * (b + 1) / nb;
    double bm = 0;
    for (size_t k = lo; k < hi; k++) bm += s->x[k];
    bm /= (double)(hi - lo);
    v += (bm - m) * (bm - m);
  }
  return sqrt(v / (nb - 1) / nb);
}
/* Mean and its standard error from the sample spread (independent samples). */
static inline double tf_mean_se(const tf_series *s, double *se) {
  double m = tf_mean(s), e = 0;
  for (size_t k = 0; k < s->n; k++) e += (s->x[k] - m) * (s->x[k] - m);
  *se = sqrt(e / (double)(s->n - 1) / (double)s->n);
  return m;
}
/* Least-squares slope of ln f on ln c over the bins inside [cmin, cmax]
 * with at least 10 particles, each weighted by its count (var ln f ~ 1/n). */
static inline double tf_hist_slope(const dsmc_hist *h, double cmin, double cmax) {
  double sw = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (size_t k = 0; k < dsmc_hist_bins(h); k++) {
    double lo, hi, f, e, n;
    dsmc_hist_bin(h, k, &lo, &hi, &f, &e, &n);
    if (lo < cmin || hi > cmax || n < 10) continue;
    double x = 0.5 * (log(lo) + log(hi)), y = log(f), w = n;
    sw += w, sx += w * x, sy += w * y, sxx += w * x * x, sxy += w * x * y;
  }
  return (sw * sxy - sx * sy) / (sw * sxx - sx * sx);
}
static inline void tf_free(tf_series *s) {
  free(s->x);
  s->x = NULL;
  s->n = s->cap = 0;
}
#endif
