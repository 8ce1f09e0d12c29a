/* libdsmc theory module: the analytic predictions of Ernst, Trizac and
 * Barrat, computed with GSL, so that every simulation can be put beside
 * its prediction.  See doc/theory.md for the formulas, their range of
 * validity and where each comes from in the paper.
 *
 * Model parameters are always given in the order (d, sigma, alpha):
 *   d      space dimension, d >= 1
 *   sigma  angular exponent of the kernel |g_hat.n|^sigma, sigma > -1
 *   alpha  coefficient of normal restitution, 0 <= alpha <= 1
 * and p = (1 + alpha)/2, q = 1 - p.  A bad value gives DSMC_EINVAL.
 *
 * Like the rest of libdsmc these functions return 0 or a negative DSMC_E*
 * status and pass results through pointers; they never print or abort.
 * They switch GSL's error handler off while they run and restore the
 * caller's handler before returning (so they are not safe to call while
 * another thread relies on GSL's handler). */
#ifndef DSMC_THEORY_H
#define DSMC_THEORY_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* 0, or DSMC_EINVAL when d < 1, sigma <= -1 or alpha is outside [0, 1]
 * (NaN is never valid). */
int dsmc_theory_check_model(int d, double sigma, double alpha);

/* ---- angular averages and the eigenvalues lambda_s ---------------------- */

/* beta_s = <|a_hat.n|^s> over the unit sphere in d dimensions,
 *        = Gamma(d/2) Gamma((s+1)/2) / (sqrt(pi) Gamma((s+d)/2)),
 * finite for s > -1; beta_s = 1 in d = 1. */
int dsmc_theory_beta(int d, double s, double *beta);

/* lambda_2 = 2 p q beta_(sigma+2), the energy decay rate (closed form). */
int dsmc_theory_lambda2(int d, double sigma, double alpha, double *lambda2);

/* How dsmc_theory_lambda_ex() obtained a value. */
typedef enum dsmc_theory_method {
  DSMC_THEORY_ZERO = 0,        /* s = 0: lambda_0 = 0, an isolated eigenvalue */
  DSMC_THEORY_CLOSED_FORM = 1, /* d = 1: lambda_s = 1 - p^s - q^s */
  DSMC_THEORY_GAUSS_SUM = 2,   /* alpha = 1: 2F1 at argument 1, by Gauss's sum */
  DSMC_THEORY_GSL_2F1 = 3,     /* gsl_sf_hyperg_2F1 (Euler-transformed, positive series) */
  DSMC_THEORY_QUADRATURE = 4   /* Euler's integral for 2F1 by gsl_integration_qaws */
} dsmc_theory_method;

/* The eigenvalue of seed Eq. (eigenvalue), s >= 0:
 *   lambda_s = beta_sigma [1 - 2F1(-s/2, (sigma+1)/2; (sigma+d)/2 | 1 - q^2)]
 *              - p^s beta_(s+sigma),
 * with lambda_0 = 0 (the formula itself tends to -beta_sigma as s -> 0+).
 * Accurate to a few 1e-12 max(1, |lambda_s|) for every d, sigma > -1,
 * 0 <= alpha <= 1 and s (checked up to s = 1000; see doc/theory.md).
 * DSMC_EINVAL for s < 0, DSMC_ENUMERIC if no method succeeds. */
int dsmc_theory_lambda(int d, double sigma, double alpha, double s, double *lambda);
/* The same, also telling which method produced the value (method may be NULL). */
int dsmc_theory_lambda_ex(int d, double sigma, double alpha, double s, double *lambda,
                          dsmc_theory_method *method);

/* Independent oracle for tests: the direct angular average
 *   lambda_s = < |u|^sigma [1 - (1 - (1-q^2) u^2)^(s/2) - p^s |u|^s] >
 * over the d-sphere (u = cosine to a fixed axis), by adaptive quadrature
 * (gsl_integration_qags/qagp, with substitutions that remove the endpoint
 * singularities).  It never calls 2F1 or uses the beta_s formula.  abserr
 * (may be NULL) gets the quadrature's error estimate.  Slower than
 * dsmc_theory_lambda(); d = 1 uses the closed form. */
int dsmc_theory_lambda_quad(int d, double sigma, double alpha, double s, double *lambda,
                            double *abserr);

/* ---- stability (seed Eq. v0) --------------------------------------------- */

typedef enum dsmc_theory_stability {
  DSMC_THEORY_UNSTABLE = -1, /* b < 0: no steady state */
  DSMC_THEORY_MARGINAL = 0,  /* b = 0: power-law tail */
  DSMC_THEORY_STABLE = 1     /* b > 0: stretched exponential tail exp(-beta c^b) */
} dsmc_theory_stability;

/* |b| below this counts as b = 0 (marginal): b is a difference of O(1)
 * exponents given to double precision, so only rounding can make it nonzero. */
#define DSMC_THEORY_MARGINAL_TOL 1e-12

int dsmc_theory_b_wn(double nu, double *b);               /* b_WN = 1 + nu/2 */
int dsmc_theory_b_nf(double nu, double theta, double *b); /* b_NF = 1 + nu - theta */
/* DSMC_EINVAL for NaN. */
int dsmc_theory_classify(double b, dsmc_theory_stability *out);

/* ---- stretched exponential tails (seed Eqs. f-asympt, beta, chi) ---------
 * ln f(c) ~ -beta c^b + beta' c^b' + chi ln c, for c >> 1, in the units
 * <c^2> = d/2.  Inputs g_moment = <<g^(nu+2)>> (pair average) and, for NF,
 * c_moment = <c^(theta+1)>, both measured in the same units. */
typedef enum dsmc_theory_regime {
  DSMC_THEORY_SIGMA_BELOW_1 = -1, /* b' = b (1 - sigma)/2, beta' and chi from the series below */
  DSMC_THEORY_SIGMA_1 = 0,        /* beta' = 0, chi from seed Eq. (chi) */
  DSMC_THEORY_SIGMA_ABOVE_1 = 1   /* beta' = 0, chi_WN = (1-d)/2 - nu/4, chi_NF = 1 - d - theta */
} dsmc_theory_regime;

/* |sigma - 1| below this is the hard-sphere angular law sigma = 1. */
#define DSMC_THEORY_SIGMA1_TOL 1e-12

typedef struct dsmc_theory_tail {
  double b;                        /* leading exponent */
  dsmc_theory_stability stability; /* classification of b */
  dsmc_theory_regime regime;       /* which sub-leading formulas apply */
  /* beta b = sqrt(2 d beta_sigma / (p q beta_(sigma+2) <<g^(nu+2)>>))   (WN)
   *        = 2 beta_sigma <c^(theta+1)> / (p q beta_(sigma+2) <<g^(nu+2)>>) (NF):
   * the leading-order balance; at sigma = 1 (beta_1/beta_3 = (d+1)/2) these
   * are exactly the seed's Eq. (beta), which lists only sigma = 1. */
  double beta_b;
  double beta;                     /* beta_b / b */
  double b_prime;                  /* b' (sigma < 1, d >= 2), NaN where there is no such term */
  int beta_prime_zero;             /* 1: beta' = 0; 0: beta' != 0, given by dsmc_theory_terms_* */
  /* coefficient of ln c: the prediction of the large-c analysis in
   * doc/theory.md.  It equals the seed's value except in d >= 2 at
   * sigma = 1 for WN, where the seed's Eq. (chi) has the q-term with the
   * wrong sign (and the project's runs exclude the seed's value), and at
   * sigma < 1, where the seed prints chi = 0 and the analysis gives
   * (2-d-b)/2 (WN) or 1-d-theta (NF), plus a resonant part when
   * 2/(sigma+1) is an integer (dsmc_theory_terms_*). */
  double chi;
  double chi_seed;                 /* the seed's printed value, for comparison */
} dsmc_theory_tail;

/* Fill *out for WN (white noise) or NF (negative friction, exponent theta).
 * Returns 0 when the state is stable (b > 0).  When b <= 0 only b and
 * stability are set (the rest NaN) and the status is DSMC_EUNSTABLE (b < 0)
 * or DSMC_ERANGE (b = 0: the tail is a power law, see the root functions).
 * alpha = 1 gives DSMC_ERANGE (elastic: the steady state is Maxwellian).
 * In d = 1 the angular law is irrelevant (|g_hat.n| = 1), so the sigma = 1
 * formulas are used whatever sigma is. */
int dsmc_theory_tail_wn(int d, double sigma, double alpha, double nu, double g_moment,
                        dsmc_theory_tail *out);
int dsmc_theory_tail_nf(int d, double sigma, double alpha, double nu, double theta,
                        double g_moment, double c_moment, dsmc_theory_tail *out);

/* The sub-leading series of a stable tail t (from dsmc_theory_tail_wn/_nf
 * with the same d, sigma, alpha and, for NF, theta):
 *   ln f(c) = -beta c^b + sum_j beta_j c^(b_j) + chi ln c + O(1),
 *   b_j = b (1 - j (sigma+1)/2) > 0,  j = 1, 2, ...
 * The terms exist for sigma < 1 in d >= 2 (beta_1 c^(b_1) is the seed's
 * beta' c^b'); they come from repeated grazing gains, in closed form by
 * Lagrange inversion (doc/theory.md).  Writes the first min(cap, *n)
 * exponents and coefficients; *n is the number of terms there are, *chi
 * the coefficient of ln c, including the resonant part that appears when
 * 2/(sigma+1) is an integer (sigma = 1: the q-term; sigma = -1/2: Fig. 1
 * left's).  b_j and beta_j may be NULL when cap = 0. */
int dsmc_theory_terms_wn(const dsmc_theory_tail *t, int d, double sigma, double alpha, size_t cap,
                         double *b_j, double *beta_j, size_t *n, double *chi);
int dsmc_theory_terms_nf(const dsmc_theory_tail *t, int d, double sigma, double alpha,
                         double theta, size_t cap, double *b_j, double *beta_j, size_t *n,
                         double *chi);

/* chi for WN at sigma = 1, from the large-c analysis (doc/theory.md):
 *   chi_WN = -nu/4 + (d-1) q^2 / (2 (1-q^2)).
 * The same algebra gives the seed's chi_NF and its sigma > 1 row; for WN the
 * seed prints the q-term with a minus sign (dsmc_theory_chi_wn_seed).
 * DSMC_ERANGE at alpha = 1 (elastic: the steady state is Maxwellian). */
int dsmc_theory_chi_wn(int d, double alpha, double nu, double *chi);
/* The seed's Eq. (chi), WN row as printed: -nu/4 - (d-1) q^2 / (2 (1-q^2)). */
int dsmc_theory_chi_wn_seed(int d, double alpha, double nu, double *chi);
/* Former name of dsmc_theory_chi_wn(), kept for existing callers. */
int dsmc_theory_chi_wn_alt(int d, double alpha, double nu, double *chi);

/* K_sigma of the seed's Eq. (I-asympt), I ~ -beta_sigma c^nu [1 - K_sigma
 * c^(-b (sigma+1)/2)] f for f ~ exp(-beta c^b): the gain from grazing
 * collisions with the bulk, to leading order (doc/theory.md),
 *   K_sigma = w_d(0) Gamma((sigma+1)/2) / (2 beta_sigma) (2 / ((1-q^2) beta b))^((sigma+1)/2),
 * w_d(0) = 2 / B(1/2, (d-1)/2) (= (d-1) beta_1); K_1 = (d-1) / ((1-q^2) beta b).
 * K = 0 in d = 1.  beta_b > 0 is the leading coefficient beta b. */
int dsmc_theory_k_sigma(int d, double sigma, double alpha, double beta_b, double *k);

/* ---- power laws at marginal stability (seed Eq. TE, energy source) -------- */

/* The threshold equations as functions G(s) whose roots are wanted:
 *   WN:  G(s) = lambda_s - s (s+d-2) lambda_2 / (4d)
 *   NF:  G(s) = lambda_s - (s/2) lambda_2 Gamma,  Gamma = Gamma(theta) > 0
 * Gamma(theta) = <<g^(theta+1)>> / (2 <c^(theta+1)>) (doc/theory.md; the
 * seed's shorthand drops the 2), Gamma(1) = 1.  For the energy source G = lambda_s. */
int dsmc_theory_te_wn(int d, double sigma, double alpha, double s, double *g);
int dsmc_theory_te_nf(int d, double sigma, double alpha, double gamma_theta, double s,
                      double *g);

/* Brackets grow by doubling up to this s; beyond it DSMC_ENUMERIC with
 * why = DSMC_THEORY_ROOT_LIMIT.  s* grows like 1/q (NF) or 1/sqrt(q) (WN)
 * as alpha -> 1 (NF: s* ~ 2 (sigma+d) / ((sigma+1)(1-alpha))), so the limit
 * is reached only for 1 - alpha below about 2 (sigma+d)/((sigma+1) 1e6). */
#define DSMC_THEORY_S_MAX 1e6

typedef enum dsmc_theory_root_why {
  DSMC_THEORY_ROOT_FOUND = 0,
  DSMC_THEORY_ROOT_ELASTIC = 1,      /* alpha = 1: lambda_2 = 0, only the trivial root s = 2 */
  DSMC_THEORY_ROOT_NO_CROSSING = 2,  /* NF: Gamma so large that lambda_s < (s/2) lambda_2 Gamma for all s */
  DSMC_THEORY_ROOT_TRIVIAL_ONLY = 3, /* NF: the largest root is the trivial s = 2 */
  DSMC_THEORY_ROOT_LIMIT = 4,        /* no sign change below DSMC_THEORY_S_MAX */
  DSMC_THEORY_ROOT_SOLVER = 5        /* lambda_s or the GSL solver failed */
} dsmc_theory_root_why;

typedef struct dsmc_theory_root {
  double s;                 /* the physical root s*, NaN if none */
  double a;                 /* tail exponent: f(c) ~ c^-a (source: h(c) ~ c^-a), NaN if none */
  double residual;          /* G(s*) */
  double lo, hi;            /* final bracket of s* */
  int evaluations;          /* number of lambda_s evaluations */
  dsmc_theory_root_why why; /* DSMC_THEORY_ROOT_FOUND, or why there is no root */
} dsmc_theory_root;

/* WN at its threshold nu = -2: the largest root s* of the WN equation,
 * bracketed on (2, inf) (G_WN(2) = lambda_2/2 > 0 excludes the lower,
 * spurious root); a = s* + d - 2 (= s* + d + nu). */
int dsmc_theory_root_wn(int d, double sigma, double alpha, dsmc_theory_root *out);
/* NF at its threshold nu = theta - 1: the largest root of the NF equation
 * (never the trivial s = 2 of Gamma = 1); a = s* + d + theta - 1. */
int dsmc_theory_root_nf(int d, double sigma, double alpha, double theta, double gamma_theta,
                        dsmc_theory_root *out);
/* Energy source at infinity, any nu: the unique root of lambda_s = 0 (in
 * (0, 2)); a = s* + d + nu. */
int dsmc_theory_root_source(int d, double sigma, double alpha, double nu, dsmc_theory_root *out);
/* All three return 0 with why = DSMC_THEORY_ROOT_FOUND, or DSMC_ENUMERIC
 * with why saying why there is no root (out->s = NaN), or DSMC_EINVAL. */

/* A short English description of a dsmc_theory_root_why value. */
const char *dsmc_theory_root_reason(dsmc_theory_root_why why);

/* ---- Maxwellian moments ------------------------------------------------- */

/* For the scaled Maxwellian pi^(-d/2) exp(-c^2) (thermal speed 1):
 *   <c^s>   = Gamma((d+s)/2) / Gamma(d/2),
 *   <<g^s>> = 2^(s/2) <c^s>  (g = |c1 - c2| of two independent particles,
 *             sqrt 2 |c| in distribution),
 * the stand-ins for measured moments before a run.  DSMC_EINVAL unless
 * s > -d (finite), DSMC_ENUMERIC when the value overflows.  No GSL call:
 * safe in threads. */
int dsmc_theory_maxwell_c_moment(int d, double s, double *m);
int dsmc_theory_maxwell_g_moment(int d, double s, double *m);

/* ---- Maxwell kernels (nu = 0): exact stationary fourth moment ------------ */

typedef struct dsmc_theory_maxwell {
  double lambda2;  /* dm2/dt = -lambda2 m2 */
  double A, B;     /* dm4/dt = -A m4 + B m2^2 (A = lambda_4) */
  double R_wn;     /* <c^4>/<c^2>^2 under white noise = (B + 2(d+2) lambda2/d) / A */
  double a2_wn;    /* d R / (d+2) - 1 */
  int hcs_finite;  /* 1 if the cooling (Gaussian thermostat) state has a finite <c^4> */
  double R_hcs;    /* B / (A - 2 lambda2), NaN when hcs_finite = 0 */
  double a2_hcs;   /* NaN when hcs_finite = 0 */
} dsmc_theory_maxwell;

/* Moments from the closed moment equations.  When A - 2 lambda_2 <= 0 (always
 * in d = 1; in d = 2 when q^2 (sigma+3) >= 1) the cooling state's fourth
 * moment is infinite: hcs_finite = 0, R_hcs = a2_hcs = NaN, status still 0.
 * DSMC_ENUMERIC when A <= 0 (d = 1, alpha = 1: collisions change nothing). */
int dsmc_theory_maxwell_moments(int d, double sigma, double alpha, dsmc_theory_maxwell *out);

/* ---- temperature laws (energy balance of the scaling state) -------------
 * d<v^2>/dt = 2 d D - (lambda_2/2) <<g^(nu+2)>>, T = <v^2>/d = v0^2/2, and
 * <<g^(nu+2)>> = g_moment v0^(nu+2) with g_moment the pair moment in the
 * scaled units (constant in a scaling state; the measured one makes these
 * exact, dsmc_theory_maxwell_g_moment a Maxwellian estimate).  For Maxwell
 * kernels (nu = 0) g_moment = <<g^2>> = d for any distribution: exact.
 * N -> infinity: at finite N the Maxwell loss carries N/(N-1) and the white
 * noise 1 - 1/N (the centre of mass is removed).
 *
 * Free cooling (Haff's law): T(t) = T(0) (1 + t/t0)^(-2/nu), and for nu = 0
 * T(0) exp(-rate0 t).  g_nu_moment = <<g^nu>> (scaled) gives the rate per
 * collision.  nu < 0: t0 < 0, T reaches 0 at t = -t0 (the collapse).
 * DSMC_ERANGE at alpha = 1 (no cooling; the fields are still set). */
typedef struct dsmc_theory_cooling {
  double rate0;         /* -d ln T/dt at t = 0: lambda_2 g_moment v0(0)^nu / d */
  double t0;            /* 2 / (nu rate0); +Inf for nu = 0 */
  double exponent;      /* 2/nu: T ~ t^-exponent for t >> t0; 0 for nu = 0 */
  double per_collision; /* -d ln T / d(collisions per particle)
                         * = lambda_2 g_moment / (d beta_sigma g_nu_moment) */
} dsmc_theory_cooling;
int dsmc_theory_haff(int d, double sigma, double alpha, double nu, double g_moment,
                     double g_nu_moment, double T0, dsmc_theory_cooling *out);
/* The white-noise steady temperature T(D) = (1/2) (4 d D / (lambda_2
 * g_moment))^(2/(nu+2)); T = 2 D / lambda_2 for nu = 0.  DSMC_ERANGE for
 * nu <= -2 or alpha = 1 (no steady temperature), DSMC_EINVAL for D <= 0. */
int dsmc_theory_wn_temperature(int d, double sigma, double alpha, double nu, double D,
                               double g_moment, double *T);

/* ---- hard spheres (nu = sigma = 1): first Sonine approximation ---------- */

/* a2 = d <c^4> / ((d+2) <c^2>^2) - 1 in the first Sonine approximation
 * (van Noije and Ernst 1998), any d >= 1 and 0 <= alpha <= 1:
 *   cooling state (free cooling, Gaussian thermostat):
 *     a2 = 16 (1-alpha)(1-2 alpha^2) / (9 + 24d - alpha (41 - 8d) + 30 (1-alpha) alpha^2)
 *   white noise:
 *     a2 = 16 (1-alpha)(1-2 alpha^2) / (73 + 56d - 3 alpha (35 + 8d) + 30 (1-alpha) alpha^2)
 * a2 = 0 at alpha = 1 and at alpha = 1/sqrt 2.  In d = 1 the common factor
 * 1 - alpha is cancelled, and alpha = 1 gives DSMC_ERANGE (elastic rods only
 * swap velocities, so no state is selected). */
int dsmc_theory_sonine_a2_cooling(int d, double alpha, double *a2);
int dsmc_theory_sonine_a2_wn(int d, double alpha, double *a2);

#ifdef __cplusplus
}
#endif
#endif
