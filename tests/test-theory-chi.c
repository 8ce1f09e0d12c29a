/* The large-c analysis behind chi (doc/theory.md, "The large-c analysis"):
 * 1. its one non-trivial input, the grazing gain K_sigma c^(-b(sigma+1)/2),
 *    against the gain integral of a partner at rest evaluated by quadrature
 *    for f = exp(-beta c^b) at c up to 1e4;
 * 2. chi_WN and chi_NF from the balance at order c^(nu-b), written out here
 *    from K_1 and the Laplacian / divergence of f, against the library;
 * 3. closed forms and limits of dsmc_theory_chi_wn and _seed;
 * 4. the sub-leading series (dsmc_theory_terms_wn/_nf) against a direct
 *    numerical solution of the reduced tail equation it expands. */
#include <math.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>
#include <gsl/gsl_roots.h>
#include <gsl/gsl_sf_gamma.h>
#include <dsmc.h>

#include "tap.h"

/* identities through pow/lgamma: a few ulps each */
#define EXACT_TOL 1e-13

typedef struct gain_args {
  int d;
  double sigma, q, beta, b, c, nu;
} gain_args;

/* Integrand of gain / (beta_sigma c^nu f(c)) over u = |cos(c, n)| in [0, 1]:
 * the pre-collision velocity is c1 = c sqrt(1 + k u^2), k = (1-q^2)/q^2, the
 * Jacobian of v -> v - p (v.n) n is 1/q, |c1_hat.n| = u / (q sqrt(1 + k u^2)),
 * and u has the density (1-u^2)^((d-3)/2) / (B(1/2,(d-1)/2)/2). */
static double gain_integrand(double u, void *vp) {
  const gain_args *a = vp;
  double k = (1 - a->q * a->q) / (a->q * a->q), s = 1 + k * u * u;
  double dexp = a->beta * pow(a->c, a->b) * expm1(0.5 * a->b * log1p(k * u * u));
  double w = 2 * pow(1 - u * u, 0.5 * (a->d - 3)) / gsl_sf_beta(0.5, 0.5 * (a->d - 1));
  return w * pow(s, 0.5 * a->nu) * pow(u / (a->q * sqrt(s)), a->sigma) * exp(-dexp) / a->q;
}

static double gain_ratio(gain_args *a, double beta_sigma) {
  gsl_integration_workspace *ws = gsl_integration_workspace_alloc(2000);
  gsl_function F = {gain_integrand, a};
  /* the contributing u are ~ q / sqrt(beta b c^b (1-q^2)/2): resolve them */
  double width = a->q / sqrt(0.5 * a->beta * a->b * pow(a->c, a->b) * (1 - a->q * a->q));
  double pts[4] = {0, fmin(width, 0.5), fmin(30 * width, 0.9), 1}, r1, e1;
  gsl_integration_qagp(&F, pts, 4, 0, 1e-11, 2000, ws, &r1, &e1);
  gsl_integration_workspace_free(ws);
  return r1 / beta_sigma;
}

static void test_grazing_gain(void) {
  /* sigma = 1 (hard spheres), sigma != 1 for the exponent (sigma+1)/2 */
  const double sigmas[] = {1, 0.5, -0.5, 2}, alphas[] = {0, 0.5, 0.9};
  for (int d = 2; d <= 3; d++)
    for (size_t is = 0; is < 4; is++)
      for (size_t ia = 0; ia < 3; ia++) {
        double sigma = sigmas[is], alpha = alphas[ia], q = 0.5 * (1 - alpha), beta = 1.7, b = 1.5;
        double bs, K;
        dsmc_theory_beta(d, sigma, &bs);
        dsmc_theory_k_sigma(d, sigma, alpha, beta * b, &K);
        double dev[3];
        const double cs[3] = {1e2, 1e3, 1e4};
        for (int ic = 0; ic < 3; ic++) {
          gain_args a = {d, sigma, q, beta, b, cs[ic], 1.0};
          double want = K * pow(cs[ic], -b * (sigma + 1) / 2);
          dev[ic] = gain_ratio(&a, bs) / want - 1;
        }
        /* the next terms are relative O(c^-b) (curvature of (1+k u^2)^(b/2)
         * and of the u density): the deviation must fall by about
         * 10^1.5 = 32 per decade; require 10 and an absolute 2e-3 at 1e4 */
        tap_ok(fabs(dev[2]) < 2e-3 && fabs(dev[1]) < fabs(dev[0]) / 10 &&
                   fabs(dev[2]) < fabs(dev[1]) / 10,
               "grazing gain d = %d, sigma = %g, alpha = %g: quadrature / K c^-b(s+1)/2 - 1 ="
               " %.2e, %.2e, %.2e at c = 1e2, 1e3, 1e4",
               d, sigma, alpha, dev[0], dev[1], dev[2]);
      }
  double K;
  dsmc_theory_k_sigma(3, 1, 0.5, 2.0, &K);
  tap_near(K, 2 / ((1 - 0.0625) * 2.0), EXACT_TOL, "K_1 = (d-1)/((1-q^2) beta b), d = 3");
  dsmc_theory_k_sigma(1, 0.3, 0.5, 2.0, &K);
  tap_ok(K == 0, "K = 0 in d = 1 (no grazing collisions)");
  tap_ok(dsmc_theory_k_sigma(2, 1, 0.5, 0, &K) == DSMC_EINVAL &&
             dsmc_theory_k_sigma(2, -1, 0.5, 1, &K) == DSMC_EINVAL,
         "K_sigma: beta b <= 0 or sigma <= -1 rejected");
}

/* The balance at order c^(nu-b), redone here from its ingredients:
 *   WN: Laplacian of exp(-beta c^b) c^chi / f = (beta b)^2 c^(2b-2)
 *         - beta b (2 chi + b + d - 2) c^(b-2) + ...;  beta_1 K = D' beta b (...)
 *       with D' = beta_1 / (beta b)^2, so 2 chi + b + d - 2 = K beta b.
 *   NF: div(c_hat c^theta f) / f = -beta b c^(theta+b-1) + (d-1+theta+chi) c^(theta-1),
 *       with gamma' = beta_1 / (beta b), so d - 1 + theta + chi = K beta b. */
static void test_balance(void) {
  for (int d = 1; d <= 4; d++)
    for (double alpha = 0; alpha < 0.95; alpha += 0.3)
      for (double nu = -0.5; nu <= 2; nu += 0.75) {
        double betab = 1.3, K, chi, theta = 0.7;
        dsmc_theory_k_sigma(d, 1, alpha, betab, &K);
        double b = 1 + nu / 2;
        dsmc_theory_chi_wn(d, alpha, nu, &chi);
        tap_near(chi, 0.5 * (K * betab - b - d + 2), EXACT_TOL,
                 "WN: chi from the order c^(nu-b) balance");
        dsmc_theory_tail t;
        dsmc_theory_tail_nf(d, 1, alpha, nu + theta, theta, 2.0, 1.0, &t);
        tap_near(t.chi, K * betab - d + 1 - theta, EXACT_TOL,
                 "NF: the same balance gives the seed's chi_NF");
      }
  /* sigma > 1: the gain is o(c^-b), so K drops out of both balances */
  dsmc_theory_tail t;
  dsmc_theory_tail_wn(3, 1.5, 0.4, 1, 2.0, &t);
  tap_near(t.chi, 0.5 * (-1.5 - 3 + 2), EXACT_TOL, "WN sigma > 1: 2 chi + b + d - 2 = 0");
}

static void test_closed_forms(void) {
  double chi, seed;
  dsmc_theory_chi_wn(2, 0, 1, &chi);
  dsmc_theory_chi_wn_seed(2, 0, 1, &seed);
  tap_near(chi, -1.0 / 12, EXACT_TOL, "hard disks, alpha = 0: chi_WN = -1/4 + 1/6 = -1/12");
  tap_near(seed, -5.0 / 12, EXACT_TOL, "... the seed's -1/4 - 1/6 = -5/12");
  dsmc_theory_chi_wn(3, 0.5, 1, &chi);
  tap_near(chi, -0.25 + 2 * 0.0625 / (2 * 0.9375), EXACT_TOL, "hard spheres, alpha = 1/2: -1/4 + 1/15");
  dsmc_theory_chi_wn(1, 0.3, 1, &chi);
  dsmc_theory_chi_wn_seed(1, 0.3, 1, &seed);
  tap_ok(chi == -0.25 && seed == -0.25, "d = 1: no q-term, both -nu/4");
  dsmc_theory_chi_wn(2, 1 - 1e-9, -1, &chi);
  tap_near(chi, 0.25, 1e-17, "alpha -> 1: chi -> -nu/4 (q^2 = 2.5e-19)");
  dsmc_theory_chi_wn(2, 0, 0, &chi);
  dsmc_theory_chi_wn_seed(2, 0, 0, &seed);
  tap_near(chi, -seed, EXACT_TOL, "nu = 0: the two differ only in the sign of the q-term");
  tap_ok(dsmc_theory_chi_wn(2, 1, 1, &chi) == DSMC_ERANGE &&
             dsmc_theory_chi_wn_seed(2, 1, 1, &chi) == DSMC_ERANGE,
         "alpha = 1: DSMC_ERANGE (elastic: Maxwellian)");
  tap_ok(dsmc_theory_chi_wn(0, 0.5, 1, &chi) == DSMC_EINVAL &&
             dsmc_theory_chi_wn(2, 1.5, 1, &chi) == DSMC_EINVAL &&
             dsmc_theory_chi_wn(2, 0.5, NAN, &chi) == DSMC_EINVAL &&
             dsmc_theory_chi_wn(2, 0.5, 1, NULL) == DSMC_EINVAL,
         "bad d, alpha, nu or NULL: DSMC_EINVAL");
  double alt;
  dsmc_theory_chi_wn(3, 0.2, 0.4, &chi);
  dsmc_theory_chi_wn_alt(3, 0.2, 0.4, &alt);
  tap_ok(chi == alt, "dsmc_theory_chi_wn_alt is the same function");
}

/* The reduced tail equation for y = x / (beta b c^b), x = c d(-ln f)/dc
 * (doc/theory.md, "The sub-leading series"), solved by bisection-safe Brent
 * at one c: WN y^2 - 1 + kappa t y^-s - (B/bb) c^-b y, NF y - 1 + kappa t
 * y^-s - (B/bb) c^-b, with t = c^(-b s). */
typedef struct reduced_args {
  int nf;
  double kappa, s, t, B, bb, cb; /* cb = c^-b */
} reduced_args;

static double reduced_eq(double y, void *vp) {
  const reduced_args *r = vp;
  double gain = r->kappa * r->t * pow(y, -r->s);
  if (r->nf) return y - 1 + gain - r->B / r->bb * r->cb;
  return y * y - 1 + gain - r->B / r->bb * r->cb * y;
}

static double reduced_root(reduced_args *r) {
  gsl_root_fsolver *fs = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
  gsl_function F = {reduced_eq, r};
  double lo = 0.5, hi = 1.5, y = 1;
  gsl_root_fsolver_set(fs, &F, lo, hi);
  for (int it = 0; it < 200; it++) {
    gsl_root_fsolver_iterate(fs);
    y = gsl_root_fsolver_root(fs);
    lo = gsl_root_fsolver_x_lower(fs);
    hi = gsl_root_fsolver_x_upper(fs);
    if (hi - lo < 1e-15) break;
  }
  gsl_root_fsolver_free(fs);
  return y;
}

/* The series the library returns, rebuilt as y(c): a term beta_j c^(b_j)
 * of ln f is -beta_j b_j / (beta b) c^(-b j s) in y, chi ln c is -chi /
 * (beta b) c^-b.  The direct root minus this must be o(c^-b): divided by
 * c^-b it must fall like t (the next order) as c grows. */
static void check_series(int nf, int d, double sigma, double alpha, double theta) {
  dsmc_theory_tail t;
  double nu = nf ? theta - 0.5 : -0.5; /* b = 3/4 (WN) or 1/2 (NF) */
  if (nf) dsmc_theory_tail_nf(d, sigma, alpha, nu, theta, 2.0, 1.0, &t);
  else dsmc_theory_tail_wn(d, sigma, alpha, nu, 2.0, &t);
  double bj[16], betaj[16], chi, kappa;
  size_t n;
  int st = nf ? dsmc_theory_terms_nf(&t, d, sigma, alpha, theta, 16, bj, betaj, &n, &chi)
              : dsmc_theory_terms_wn(&t, d, sigma, alpha, 16, bj, betaj, &n, &chi);
  dsmc_theory_k_sigma(d, sigma, alpha, t.beta_b, &kappa);
  double s = 0.5 * (sigma + 1), ratio[3];
  /* the first power left out is t^ceil(1/s), t^e times c^-b with
   * e = ceil(1/s) - 1/s, or e = 1 at a resonance (1/s an integer): halving t
   * must shrink the remainder by 2^e; require 2^(0.8 e).  Without a
   * resonance e is small and the next powers are close: start at smaller t */
  double e = ceil(1 / s - 1e-9) - 1 / s, shrink;
  if (e < 1e-6) e = 1;
  shrink = pow(2, 0.8 * e);
  const double t0 = e == 1 ? 0.08 : 0.01, ts[3] = {t0, t0 / 2, t0 / 4};
  for (int i = 0; i < 3; i++) {
    double c = pow(ts[i], -1 / (t.b * s)), cb = pow(c, -t.b), ys = 1 - chi / t.beta_b * cb;
    for (size_t j = 0; j < n; j++) ys -= betaj[j] * bj[j] / t.beta_b * pow(c, bj[j] - t.b);
    reduced_args r = {nf, kappa, s, ts[i], nf ? d - 1 + theta : t.b + d - 2, t.beta_b, cb};
    ratio[i] = (reduced_root(&r) - ys) / cb;
  }
  tap_ok(st == 0 && chi == t.chi && fabs(ratio[1]) < fabs(ratio[0]) / shrink &&
             fabs(ratio[2]) < fabs(ratio[1]) / shrink,
         "%s d = %d, sigma = %g, alpha = %g: %zu terms, chi = %.6f; (root - series) / c^-b = "
         "%.2e, %.2e, %.2e at t = %g, %g, %g",
         nf ? "NF" : "WN", d, sigma, alpha, n, chi, ratio[0], ratio[1], ratio[2], ts[0], ts[1],
         ts[2]);
}

static void test_series(void) {
  const double sigmas[] = {-0.5, 0, -1.0 / 3, 0.2, -0.3}; /* resonant k = 4, 2, 3; two not */
  for (int nf = 0; nf <= 1; nf++)
    for (int d = 2; d <= 3; d++)
      for (size_t is = 0; is < 5; is++) check_series(nf, d, sigmas[is], 0.5, 0.7);
  /* Fig. 1 left: d = 2, alpha = 1/2, sigma = nu = -1/2, b = 3/4 */
  dsmc_theory_tail t;
  dsmc_theory_tail_wn(2, -0.5, 0.5, -0.5, 2.0, &t);
  double bj[4], betaj[4], chi, K, Kt;
  size_t n;
  dsmc_theory_terms_wn(&t, 2, -0.5, 0.5, 4, bj, betaj, &n, &chi);
  dsmc_theory_k_sigma(2, -0.5, 0.5, t.beta_b, &K);
  dsmc_theory_k_sigma(2, -0.5, 0.5, 1.0, &Kt); /* K at beta b = 1: kappa^4 beta b */
  tap_ok(n == 3 && fabs(bj[0] - 9.0 / 16) < EXACT_TOL && fabs(bj[1] - 3.0 / 8) < EXACT_TOL &&
             fabs(bj[2] - 3.0 / 16) < EXACT_TOL,
         "Fig. 1 left: three stretched terms, b_j = 9/16, 3/8, 3/16");
  tap_near(betaj[0], K * t.beta_b / (2 * bj[0]), EXACT_TOL,
           "Fig. 1 left: beta' = K_sigma beta b / (2 b'), the first-order balance");
  tap_near(chi, -3.0 / 8 + pow(Kt, 4) / 8, EXACT_TOL,
           "Fig. 1 left: chi = -3/8 + K^4 beta b / 8 (resonance at 2/(sigma+1) = 4)");
  tap_ok(t.chi == chi && t.chi_seed == 0, "the tail reports chi = %.6f beside the seed's 0", chi);
  /* sigma = 1: one resonance, no stretched term, the q-term of chi_WN */
  double chi1;
  dsmc_theory_tail_wn(3, 1, 0.3, 1, 2.0, &t);
  dsmc_theory_terms_wn(&t, 3, 1, 0.3, 0, NULL, NULL, &n, &chi);
  dsmc_theory_chi_wn(3, 0.3, 1, &chi1);
  tap_ok(n == 0 && fabs(chi - chi1) < EXACT_TOL, "sigma = 1: the series gives chi_WN");
  dsmc_theory_tail_nf(3, 1, 0.3, 1.5, 0.7, 2.0, 1.0, &t);
  dsmc_theory_terms_nf(&t, 3, 1, 0.3, 0.7, 0, NULL, NULL, &n, &chi);
  tap_ok(n == 0 && fabs(chi - t.chi) < EXACT_TOL, "sigma = 1: the series gives chi_NF");
  tap_ok(dsmc_theory_terms_wn(&t, 2, 0.5, 0.5, 2, NULL, NULL, &n, &chi) == DSMC_EINVAL &&
             dsmc_theory_terms_wn(NULL, 2, 0.5, 0.5, 0, NULL, NULL, &n, &chi) == DSMC_EINVAL &&
             dsmc_theory_terms_nf(&t, 2, 0.5, 0.5, NAN, 0, NULL, NULL, &n, &chi) == DSMC_EINVAL,
         "terms: NULL arrays with cap > 0, NULL tail or NaN theta rejected");
}

int main(void) {
  gsl_set_error_handler_off();
  test_grazing_gain();
  test_balance();
  test_closed_forms();
  test_series();
  return tap_done();
}
