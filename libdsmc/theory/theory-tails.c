/* Stretched exponential tails in stable states (seed Eqs. f-asympt, beta,
 * chi and the paragraph after them):
 *   ln f(c) ~ -beta c^b + beta' c^b' + chi ln c,  c >> 1. */
#include <math.h>
#include <gsl/gsl_math.h>
#include <gsl/gsl_sf_gamma.h>

#include "dsmc.h"

static void tail_unset(dsmc_theory_tail *t) {
  t->beta_b = t->beta = t->b_prime = t->chi = t->chi_seed = GSL_NAN;
  t->beta_prime_zero = 0;
  t->regime = DSMC_THEORY_SIGMA_1;
}

/* The parts common to WN and NF: b, its class, the regime in sigma, and
 * beta_sigma / (p q beta_(sigma+2)), the factor in beta b. */
static int tail_start(int d, double sigma, double alpha, double nu, double b, double g_moment,
                      dsmc_theory_tail *out, double *ratio) {
  if (!out || dsmc_theory_check_model(d, sigma, alpha) || !isfinite(nu) || isnan(b))
    return DSMC_EINVAL;
  if (!(g_moment > 0.0) || !isfinite(g_moment)) return DSMC_EINVAL;
  tail_unset(out);
  out->b = b;
  dsmc_theory_classify(b, &out->stability);
  if (out->stability == DSMC_THEORY_UNSTABLE) return DSMC_EUNSTABLE;
  if (out->stability == DSMC_THEORY_MARGINAL) return DSMC_ERANGE;
  if (alpha == 1.0) return DSMC_ERANGE; /* elastic: Maxwellian, no inelastic tail */
  /* in d = 1, |g_hat.n| = 1: sigma means nothing, and the sigma = 1 results
   * (whose q-terms carry a factor d - 1) are the ones that hold */
  if (d == 1 || fabs(sigma - 1.0) <= DSMC_THEORY_SIGMA1_TOL) out->regime = DSMC_THEORY_SIGMA_1;
  else out->regime = sigma < 1.0 ? DSMC_THEORY_SIGMA_BELOW_1 : DSMC_THEORY_SIGMA_ABOVE_1;
  double bs, bs2, p = 0.5 * (1.0 + alpha), q = 0.5 * (1.0 - alpha);
  int st = dsmc_theory_beta(d, sigma, &bs);
  if (!st) st = dsmc_theory_beta(d, sigma + 2.0, &bs2);
  if (st) return st;
  *ratio = bs / (p * q * bs2);
  return 0;
}

/* beta' and b' for the regimes; chi is set by the caller. */
static void tail_subleading(int d, double sigma, dsmc_theory_tail *out) {
  if (out->regime == DSMC_THEORY_SIGMA_BELOW_1 && d > 1) {
    out->b_prime = 0.5 * out->b * (1.0 - sigma);
    out->beta_prime_zero = 0; /* beta' = beta_1 of dsmc_theory_terms_* */
  } else {
    out->b_prime = GSL_NAN; /* no c^b' term */
    out->beta_prime_zero = 1;
  }
}

int dsmc_theory_tail_wn(int d, double sigma, double alpha, double nu, double g_moment,
                        dsmc_theory_tail *out) {
  double b, ratio;
  if (dsmc_theory_b_wn(nu, &b)) return DSMC_EINVAL;
  int st = tail_start(d, sigma, alpha, nu, b, g_moment, out, &ratio);
  if (st) return st;
  /* -beta_sigma c^nu f = -(lambda_2/4d) <<g^(nu+2)>> (beta b)^2 c^(2b-2) f */
  out->beta_b = sqrt(2.0 * d * ratio / g_moment);
  out->beta = out->beta_b / b;
  tail_subleading(d, sigma, out);
  switch (out->regime) {
  case DSMC_THEORY_SIGMA_1:
    dsmc_theory_chi_wn(d, alpha, nu, &out->chi);
    dsmc_theory_chi_wn_seed(d, alpha, nu, &out->chi_seed);
    break;
  case DSMC_THEORY_SIGMA_ABOVE_1: out->chi = out->chi_seed = 0.5 * (1 - d) - 0.25 * nu; break;
  case DSMC_THEORY_SIGMA_BELOW_1: {
    size_t n;
    out->chi_seed = 0.0; /* the seed's "chi = 0" for sigma < 1 */
    return dsmc_theory_terms_wn(out, d, sigma, alpha, 0, NULL, NULL, &n, &out->chi);
  }
  }
  return 0;
}

int dsmc_theory_tail_nf(int d, double sigma, double alpha, double nu, double theta,
                        double g_moment, double c_moment, dsmc_theory_tail *out) {
  double b, ratio;
  if (dsmc_theory_b_nf(nu, theta, &b)) return DSMC_EINVAL;
  if (!(c_moment > 0.0) || !isfinite(c_moment)) return DSMC_EINVAL;
  int st = tail_start(d, sigma, alpha, nu, b, g_moment, out, &ratio);
  if (st) return st;
  double q = 0.5 * (1.0 - alpha);
  /* -beta_sigma c^nu f = -(lambda_2 <<g^(nu+2)>> / (4 <c^(theta+1)>)) beta b c^(theta+b-1) f */
  out->beta_b = 2.0 * ratio * c_moment / g_moment;
  out->beta = out->beta_b / b;
  tail_subleading(d, sigma, out);
  switch (out->regime) {
  case DSMC_THEORY_SIGMA_1: out->chi = -theta + (d - 1) * q * q / (1.0 - q * q); break;
  case DSMC_THEORY_SIGMA_ABOVE_1: out->chi = 1.0 - d - theta; break;
  case DSMC_THEORY_SIGMA_BELOW_1: {
    size_t n;
    out->chi_seed = 0.0; /* the seed's "chi = 0" for sigma < 1 */
    return dsmc_theory_terms_nf(out, d, sigma, alpha, theta, 0, NULL, NULL, &n, &out->chi);
  }
  }
  out->chi_seed = out->chi; /* the large-c analysis agrees with the seed for NF at sigma >= 1 */
  return 0;
}

/* WN, sigma = 1: balancing the grazing-collision gain, of relative order
 * (d-1) c^-b / ((1-q^2) beta b), against the c^(b-2) terms of the noise
 * Laplacian gives 2 chi + b + d - 2 = (d-1)/(1-q^2) (doc/theory.md). */
int dsmc_theory_chi_wn(int d, double alpha, double nu, double *chi) {
  if (!chi || dsmc_theory_check_model(d, 1.0, alpha) || !isfinite(nu)) return DSMC_EINVAL;
  if (alpha == 1.0) return DSMC_ERANGE; /* elastic: no tail to speak of, and 1-q^2 = 1 anyway */
  double q = 0.5 * (1.0 - alpha);
  *chi = -0.25 * nu + (d - 1) * q * q / (2.0 * (1.0 - q * q));
  return 0;
}

/* The seed's Eq. (chi), WN row, as printed: the q-term with a minus sign. */
int dsmc_theory_chi_wn_seed(int d, double alpha, double nu, double *chi) {
  if (!chi || dsmc_theory_check_model(d, 1.0, alpha) || !isfinite(nu)) return DSMC_EINVAL;
  if (alpha == 1.0) return DSMC_ERANGE;
  double q = 0.5 * (1.0 - alpha);
  *chi = -0.25 * nu - (d - 1) * q * q / (2.0 * (1.0 - q * q));
  return 0;
}

int dsmc_theory_chi_wn_alt(int d, double alpha, double nu, double *chi) {
  return dsmc_theory_chi_wn(d, alpha, nu, chi);
}

/* Grazing collisions with a partner at rest: a particle arriving at speed c
 * came from c1 = c (1 + (1-q^2) u^2 / q^2)^(1/2), u = cos(c, n), so for
 * f ~ exp(-beta c^b) only u ~ c^(-b/2) contributes, and the gain over the
 * loss beta_sigma c^nu f is w_d(0) Gamma((sigma+1)/2) / (2 beta_sigma)
 * (2 / ((1-q^2) beta b c^b))^((sigma+1)/2), with w_d(0) = 2 / B(1/2, (d-1)/2)
 * the density of u = |cos| at 0 (the q's of the Jacobian 1/q and of
 * |c1_hat.n| = u/q cancel).  doc/theory.md, "The large-c analysis". */
int dsmc_theory_k_sigma(int d, double sigma, double alpha, double beta_b, double *k) {
  if (!k || dsmc_theory_check_model(d, sigma, alpha) || !(beta_b > 0.0) || !isfinite(beta_b))
    return DSMC_EINVAL;
  if (d == 1) { /* |u| = 1 always: no grazing collisions */
    *k = 0.0;
    return 0;
  }
  double bs, q = 0.5 * (1.0 - alpha), e = 0.5 * (sigma + 1.0);
  int st = dsmc_theory_beta(d, sigma, &bs);
  if (st) return st;
  double w0 = 2.0 / gsl_sf_beta(0.5, 0.5 * (d - 1));
  *k = w0 * gsl_sf_gamma(e) / (2.0 * bs) * pow(2.0 / ((1.0 - q * q) * beta_b), e);
  return 0;
}
