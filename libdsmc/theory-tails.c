/* Stretched exponential tails in stable states (seed Eqs. f-asympt, beta,
 * chi and the paragraph after them):
 *   ln f(c) ~ -beta c^b + beta' c^b' + chi ln c,  c >> 1. */
#include <math.h>
#include <gsl/gsl_math.h>

#include "dsmc.h"

static void tail_unset(dsmc_theory_tail *t) {
  t->beta_b = t->beta = t->b_prime = t->chi = GSL_NAN;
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
    out->beta_prime_zero = 0; /* beta' ~ beta K_sigma; K_sigma is not given in the seed */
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
  double q = 0.5 * (1.0 - alpha);
  /* -beta_sigma c^nu f = -(lambda_2/4d) <<g^(nu+2)>> (beta b)^2 c^(2b-2) f */
  out->beta_b = sqrt(2.0 * d * ratio / g_moment);
  out->beta = out->beta_b / b;
  tail_subleading(d, sigma, out);
  switch (out->regime) {
  case DSMC_THEORY_SIGMA_1: out->chi = -0.25 * nu - (d - 1) * q * q / (2.0 * (1.0 - q * q)); break;
  case DSMC_THEORY_SIGMA_ABOVE_1: out->chi = 0.5 * (1 - d) - 0.25 * nu; break;
  case DSMC_THEORY_SIGMA_BELOW_1: out->chi = 0.0; break;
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
  case DSMC_THEORY_SIGMA_BELOW_1: out->chi = 0.0; break;
  }
  return 0;
}

int dsmc_theory_chi_wn_alt(int d, double alpha, double nu, double *chi) {
  if (!chi || dsmc_theory_check_model(d, 1.0, alpha) || !isfinite(nu)) return DSMC_EINVAL;
  double q = 0.5 * (1.0 - alpha);
  *chi = -0.25 * nu + (d - 1) * q * q / (2.0 * (1.0 - q * q));
  return 0;
}
