/* The sub-leading series of a stretched-exponential tail (doc/theory.md,
 * "The sub-leading series").  With x = c d(-ln f)/dc and t = c^(-b s),
 * s = (sigma+1)/2, the steady tail equation at large c reads
 *   WN: y^2 = 1 - kappa t y^(-s) + (B / beta b) c^-b y,   B = b + d - 2,
 *   NF: y   = 1 - kappa t y^(-s) + (B / beta b) c^-b,     B = d - 1 + theta,
 * for y = x / (beta b c^b), where kappa t = K_sigma c^(-b s) is the grazing
 * gain.  Lagrange inversion gives the coefficient of t^j in y in closed form,
 *   WN: (-kappa)^j / (2j) binom(-(1 + j s)/2, j - 1),
 *   NF: (-kappa)^j / j    binom(-j s, j - 1),
 * each of which becomes a term beta_j c^(b_j), b_j = b (1 - j s), of ln f
 * while j s < 1.  The c^-b term gives chi = -B/2 (WN) or -B (NF); when
 * 1/s = k is an integer, t^k is c^-b too and adds the resonant part
 * kappa^k beta b / (2k) (WN) or / k (NF) to chi: at sigma = 1 (k = 1) this
 * is the q-term of chi, at sigma = -1/2 (k = 4) it is Fig. 1 left's. */
#include <math.h>
#include <gsl/gsl_math.h>

#include "dsmc.h"

/* 2/(sigma+1) within this of an integer is a resonance */
#define RESONANCE_TOL 1e-9

/* binom(x, m) = x (x-1) ... (x-m+1) / m! for real x */
static double binom_real(double x, int m) {
  double r = 1;
  for (int i = 0; i < m; i++) r *= (x - i) / (i + 1);
  return r;
}

/* The coefficient of t^j in y divided by (-kappa)^j. */
static double series_coef(int j, double s, int negative_friction) {
  if (negative_friction) return binom_real(-j * s, j - 1) / j;
  return binom_real(-0.5 * (1 + j * s), j - 1) / (2.0 * j);
}

/* k when 1/s = k is an integer, else 0. */
static int resonance_order(double s) {
  double k = 1 / s;
  return fabs(k - nearbyint(k)) <= RESONANCE_TOL * k ? (int)nearbyint(k) : 0;
}

static int tail_terms(const dsmc_theory_tail *t, int d, double sigma, double alpha, int nf,
                      double theta, size_t cap, double *b_j, double *beta_j, size_t *n,
                      double *chi) {
  if (!t || !n || !chi || (cap && (!b_j || !beta_j))) return DSMC_EINVAL;
  if (dsmc_theory_check_model(d, sigma, alpha) || !(t->b > 0) || !(t->beta_b > 0))
    return DSMC_EINVAL;
  if (nf && !isfinite(theta)) return DSMC_EINVAL;
  double B = nf ? d - 1 + theta : t->b + d - 2, kappa = 0;
  *n = 0;
  *chi = nf ? -B : -0.5 * B;
  if (d == 1 || sigma > 1 + DSMC_THEORY_SIGMA1_TOL) return 0; /* no gain at order c^-b */
  double s = 0.5 * (sigma + 1);
  int st = dsmc_theory_k_sigma(d, sigma, alpha, t->beta_b, &kappa);
  if (st) return st;
  for (int j = 1; j * s < 1 - RESONANCE_TOL; j++, (*n)++) {
    if (*n >= cap) continue;
    double y = series_coef(j, s, nf) * gsl_pow_int(-kappa, j);
    b_j[*n] = t->b * (1 - j * s);
    beta_j[*n] = -t->beta_b * y / b_j[*n]; /* ln f gains -int beta b c^(b-1) y_j t^j dc */
  }
  int k = resonance_order(s);
  if (k) *chi -= t->beta_b * series_coef(k, s, nf) * gsl_pow_int(-kappa, k);
  return 0;
}

int dsmc_theory_terms_wn(const dsmc_theory_tail *t, int d, double sigma, double alpha, size_t cap,
                         double *b_j, double *beta_j, size_t *n, double *chi) {
  return tail_terms(t, d, sigma, alpha, 0, 0, cap, b_j, beta_j, n, chi);
}

int dsmc_theory_terms_nf(const dsmc_theory_tail *t, int d, double sigma, double alpha,
                         double theta, size_t cap, double *b_j, double *beta_j, size_t *n,
                         double *chi) {
  return tail_terms(t, d, sigma, alpha, 1, theta, cap, b_j, beta_j, n, chi);
}
