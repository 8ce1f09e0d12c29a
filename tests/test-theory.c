/* Theory module: closed forms, the 2F1 path against the quadrature oracle,
 * the seed's numbers, root finding, the Maxwell moment equations.
 * Every tolerance says why it is what it is. */
#include <math.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_math.h>
#include <dsmc.h>

#include "tap.h"

/* Double-precision identities evaluated through lgamma/exp/pow lose a few
 * ulps each: 1e-13 leaves a factor ~100 over the rounding actually seen. */
#define EXACT_TOL 1e-13
/* The production lambda_s and the oracle are each good to ~1e-12
 * max(1,|lambda|) (internal target); the issue asks for agreement to 1e-10. */
#define PATHS_TOL 1e-10
/* Residual of a root: G is O(1) with O(1) slope near s*, Brent stops at
 * 1e-12 relative, and lambda_s is good to 1e-12: 1e-10 is comfortably met. */
#define RESIDUAL_TOL 1e-10

static int handler_calls = 0;
static void counting_handler(const char *reason, const char *file, int line, int err) {
  (void)reason, (void)file, (void)line, (void)err;
  handler_calls++;
}

static double relerr(double got, double want) { return fabs(got - want) / fmax(1.0, fabs(want)); }

/* ---------------------------------------------------------------------- */
static void test_arguments(void) {
  double x;
  dsmc_theory_root r;
  dsmc_theory_tail t;
  tap_ok(dsmc_theory_lambda(0, 1, 0.5, 2, &x) == DSMC_EINVAL, "d = 0 rejected");
  tap_ok(dsmc_theory_lambda(2, -1, 0.5, 2, &x) == DSMC_EINVAL, "sigma = -1 rejected");
  tap_ok(dsmc_theory_lambda(2, NAN, 0.5, 2, &x) == DSMC_EINVAL, "sigma = NaN rejected");
  tap_ok(dsmc_theory_lambda(2, 1, 1.01, 2, &x) == DSMC_EINVAL, "alpha > 1 rejected");
  tap_ok(dsmc_theory_lambda(2, 1, -0.01, 2, &x) == DSMC_EINVAL, "alpha < 0 rejected");
  tap_ok(dsmc_theory_lambda(2, 1, 0.5, -1, &x) == DSMC_EINVAL, "s < 0 rejected");
  tap_ok(dsmc_theory_lambda(2, 1, 0.5, 2, NULL) == DSMC_EINVAL, "NULL result rejected");
  tap_ok(dsmc_theory_beta(3, -1, &x) == DSMC_EINVAL, "beta_(-1) rejected");
  tap_ok(dsmc_theory_root_nf(2, 1, 0.5, 1, 0.0, &r) == DSMC_EINVAL, "Gamma = 0 rejected");
  tap_ok(dsmc_theory_tail_wn(2, 1, 0.5, 0, -1.0, &t) == DSMC_EINVAL, "<<g>> < 0 rejected");
}

/* The library must neither call nor replace the caller's GSL handler, even
 * on paths where GSL itself reports errors (2F1 fails at large s). */
static void test_gsl_handler(void) {
  gsl_error_handler_t *prev = gsl_set_error_handler(counting_handler);
  double x;
  dsmc_theory_root r;
  dsmc_theory_lambda(2, 1, 0.3, 60, &x);
  dsmc_theory_lambda(4, -0.9, 0.999, 7, &x);
  dsmc_theory_lambda_quad(3, 0.5, 0.2, 5, &x, NULL);
  dsmc_theory_root_nf(3, 1, 0.95, 1, 1, &r);
  gsl_error_handler_t *now = gsl_set_error_handler(prev);
  tap_ok(now == counting_handler, "caller's GSL error handler restored");
  tap_ok(handler_calls == 0, "GSL error handler never called (%d calls)", handler_calls);
}

/* ---------------------------------------------------------------------- */
static void test_beta(void) {
  double b, worst = 0;
  dsmc_theory_beta(1, 3.7, &b);
  tap_ok(b == 1.0, "beta_s = 1 in d = 1");
  /* <u^2> = 1/d: sum of the d squared direction cosines is 1 */
  for (int d = 1; d <= 8; d++) {
    dsmc_theory_beta(d, 2, &b);
    worst = fmax(worst, relerr(b, 1.0 / d));
  }
  tap_ok(worst <= EXACT_TOL, "beta_2 = 1/d, d = 1..8 (max err %.2g)", worst);
  dsmc_theory_beta(3, 4, &b);
  tap_near(b, 0.2, EXACT_TOL, "d = 3: beta_4 = 1/5");
  dsmc_theory_beta(2, 1, &b);
  tap_near(b, 2 / M_PI, EXACT_TOL, "d = 2: beta_1 = 2/pi");
}

static void test_closed_forms(void) {
  double worst = 0, l;
  int bad = 0;
  for (double a = 0; a <= 1.0; a += 0.125)
    for (double s = 0.25; s <= 60; s *= 1.7) {
      double p = (1 + a) / 2, q = 1 - p;
      if (dsmc_theory_lambda(1, 0.3, a, s, &l)) bad++;
      worst = fmax(worst, relerr(l, 1 - pow(p, s) - pow(q, s)));
    }
  tap_ok(!bad && worst <= EXACT_TOL, "d = 1: lambda_s = 1 - p^s - q^s (max err %.2g)", worst);

  dsmc_theory_lambda(3, 0.5, 0.4, 0, &l);
  tap_ok(l == 0.0, "lambda_0 = 0 exactly");
  /* lambda_s = -beta_sigma + O(s): at s = 1e-9 the distance is ~1e-9 * lambda'(0) */
  double bs;
  dsmc_theory_beta(3, 0.5, &bs);
  dsmc_theory_lambda(3, 0.5, 0.4, 1e-9, &l);
  tap_near(l, -bs, 1e-7, "lambda_(0+) -> -beta_sigma (the formula, not lambda_0)");

  /* lambda_2 = 2 p q beta_(sigma+2) for every d and sigma, both paths */
  double wp = 0, wq = 0;
  bad = 0;
  double sig[] = {-0.9, -0.5, 0, 0.5, 1, 2, 3.5};
  double al[] = {0, 0.3, 0.7, 0.9, 0.999, 1};
  for (int d = 1; d <= 8; d++)
    for (size_t i = 0; i < sizeof sig / sizeof *sig; i++)
      for (size_t j = 0; j < sizeof al / sizeof *al; j++) {
        double want, got, oracle, bs;
        dsmc_theory_lambda2(d, sig[i], al[j], &want);
        dsmc_theory_beta(d, sig[i], &bs);
        if (dsmc_theory_lambda(d, sig[i], al[j], 2, &got)) bad++;
        if (dsmc_theory_lambda_quad(d, sig[i], al[j], 2, &oracle, NULL)) bad++;
        /* lambda_2 is a difference of two terms of size beta_sigma (~19 at
         * sigma = -0.9, d = 8): rounding scales with that, not with lambda_2 */
        wp = fmax(wp, fabs(got - want) / fmax(1.0, bs));
        wq = fmax(wq, fabs(oracle - want) / fmax(1.0, bs));
      }
  /* EXACT_TOL for the 2F1 path; the oracle's quadrature targets 1e-13 */
  tap_ok(!bad && wp <= EXACT_TOL, "lambda_2 = 2pq beta_(sigma+2), d = 1..8, 7 sigma, 6 alpha (max %.2g of beta_sigma)", wp);
  tap_ok(!bad && wq <= 1e-12, "... and the quadrature oracle agrees (max %.2g)", wq);

  /* d = 2, sigma = 1, alpha = 0: lambda_4 = 2 lambda_2 = 4/(3 pi) */
  double l2, l4;
  dsmc_theory_lambda(2, 1, 0, 2, &l2);
  dsmc_theory_lambda(2, 1, 0, 4, &l4);
  tap_near(l2, 2 / (3 * M_PI), EXACT_TOL, "d = 2, sigma = 1, alpha = 0: lambda_2 = 2/(3 pi)");
  tap_near(l4, 4 / (3 * M_PI), EXACT_TOL, "... lambda_4 = 4/(3 pi)");

  /* Maxwell A = lambda_4 (doc/theory.md): a polynomial 2F1, independent formula */
  dsmc_theory_maxwell m;
  dsmc_theory_maxwell_moments(5, 0.7, 0.35, &m);
  dsmc_theory_lambda(5, 0.7, 0.35, 4, &l4);
  tap_near(l4, m.A, EXACT_TOL, "d = 5: lambda_4 equals the moment-equation rate A");
}

/* ---------------------------------------------------------------------- */
static void test_paths_agree(void) {
  int dims[] = {2, 3, 4, 5, 8};
  double sig[] = {-0.95, -0.9, -0.5, 0, 0.5, 1, 2, 3};
  double al[] = {0, 0.2, 0.5, 0.8, 0.85, 0.86, 0.9, 0.99, 0.999, 0.999999, 1};
  double ss[] = {0.01, 0.3, 1, 2.5, 3, 4, 7, 10, 19, 20, 21, 30, 45, 60};
  int used[5] = {0}, bad = 0, n = 0;
  double worst = 0, worst_at[4] = {0};
  for (size_t id = 0; id < sizeof dims / sizeof *dims; id++)
    for (size_t is = 0; is < sizeof sig / sizeof *sig; is++)
      for (size_t ia = 0; ia < sizeof al / sizeof *al; ia++)
        for (size_t k = 0; k < sizeof ss / sizeof *ss; k++) {
          double l, o;
          dsmc_theory_method how;
          int st = dsmc_theory_lambda_ex(dims[id], sig[is], al[ia], ss[k], &l, &how);
          st |= dsmc_theory_lambda_quad(dims[id], sig[is], al[ia], ss[k], &o, NULL);
          if (st) {
            bad++;
            continue;
          }
          n++;
          used[how]++;
          double e = relerr(l, o);
          if (e > worst) {
            worst = e;
            worst_at[0] = dims[id], worst_at[1] = sig[is], worst_at[2] = al[ia], worst_at[3] = ss[k];
          }
        }
  tap_diag("%d points: %d by GSL 2F1, %d by quadrature, %d by Gauss's sum; worst at d=%g sigma=%g "
           "alpha=%g s=%g",
           n, used[DSMC_THEORY_GSL_2F1], used[DSMC_THEORY_QUADRATURE], used[DSMC_THEORY_GAUSS_SUM],
           worst_at[0], worst_at[1], worst_at[2], worst_at[3]);
  tap_ok(!bad, "every grid point evaluated (%d failures)", bad);
  tap_ok(worst <= PATHS_TOL, "lambda_s (2F1 path) = oracle to 1e-10 on the grid (max %.2g)", worst);
  tap_ok(used[DSMC_THEORY_GSL_2F1] && used[DSMC_THEORY_QUADRATURE] && used[DSMC_THEORY_GAUSS_SUM],
         "the grid exercises all three methods");

  /* Where GSL's 2F1 on the seed's own arguments is silently wrong in GSL 2.7
   * (c-a-b = (d-1+s)/2 = 1, error estimate ~1e-14): the library must not
   * be.  Reference from mpmath hyp2f1 at 30 digits. */
  double l;
  dsmc_theory_lambda(2, -0.5, 0, 1, &l);
  tap_near(l, -0.129116472685575171866945982393, EXACT_TOL,
           "d = 2, sigma = -1/2, alpha = 0, s = 1 (GSL 2F1 trap)");
  dsmc_theory_lambda(6, -0.99, 0.5, 1e-6, &l);
  /* beta_sigma = 169 here: 1e-13 of it, as above */
  tap_near(l, -168.667334190761622117961994073, EXACT_TOL * 169,
           "d = 6, sigma = -0.99, s = 1e-6 (mpmath)");

  /* continuity where the method changes (x = 0.995, alpha = 0.858578...) and
   * as alpha -> 1: the jump is the sum of the two methods' errors */
  double a_switch = 1 - 2 * sqrt(0.005), lo, hi;
  dsmc_theory_method m_lo, m_hi;
  dsmc_theory_lambda_ex(3, 1, a_switch - 1e-12, 3.3, &lo, &m_lo);
  dsmc_theory_lambda_ex(3, 1, a_switch + 1e-12, 3.3, &hi, &m_hi);
  tap_ok(m_lo == DSMC_THEORY_GSL_2F1 && m_hi == DSMC_THEORY_QUADRATURE && fabs(hi - lo) < 1e-11,
         "continuous across the 2F1 -> quadrature switch (jump %.2g)", fabs(hi - lo));
  dsmc_theory_lambda(2, -0.5, 1 - 1e-10, 2.7, &lo);
  dsmc_theory_lambda_ex(2, -0.5, 1, 2.7, &hi, &m_hi);
  /* lambda_s is smooth in q with slope O(1): the gap at q = 5e-11 is ~5e-11 */
  tap_ok(m_hi == DSMC_THEORY_GAUSS_SUM && fabs(hi - lo) < 1e-9,
         "continuous as alpha -> 1 (gap %.2g at 1 - alpha = 1e-10)", fabs(hi - lo));
}

/* ---------------------------------------------------------------------- */
static void test_stability_and_tails(void) {
  double b;
  dsmc_theory_stability c;
  dsmc_theory_b_wn(-0.5, &b);
  tap_near(b, 0.75, 0, "b_WN(nu = -1/2) = 3/4");
  dsmc_theory_b_nf(0.5, 1.5, &b);
  dsmc_theory_classify(b, &c);
  tap_ok(b == 0 && c == DSMC_THEORY_MARGINAL, "b_NF(nu = 1/2, theta = 3/2) = 0: marginal");
  dsmc_theory_b_wn(-2.5, &b);
  dsmc_theory_classify(b, &c);
  tap_ok(c == DSMC_THEORY_UNSTABLE, "b_WN(nu = -5/2) < 0: unstable");
  dsmc_theory_classify(1e-15, &c);
  tap_ok(c == DSMC_THEORY_MARGINAL, "|b| = 1e-15 counts as marginal");

  /* seed Fig. 1 left: WN, d = 2, alpha = 1/2, sigma = nu = -1/2 */
  dsmc_theory_tail t;
  int st = dsmc_theory_tail_wn(2, -0.5, 0.5, -0.5, 1.3, &t);
  /* chi: the seed prints 0; the series gives -3/8 plus the resonant K^4 beta b / 8,
   * K at beta b = 1 from its closed form (2/pi) Gamma(1/4) / (2 beta_(-1/2)) (2/(1-q^2))^(1/4) */
  double bsm, Kt;
  dsmc_theory_beta(2, -0.5, &bsm);
  Kt = (2 / M_PI) * tgamma(0.25) / (2 * bsm) * pow(2 / (1 - 0.0625), 0.25);
  tap_ok(st == 0 && t.b == 0.75 && t.b_prime == 0.5625 && !t.beta_prime_zero && t.chi_seed == 0 &&
             fabs(t.chi - (-0.375 + pow(Kt, 4) / 8)) < 1e-13 && fabs(t.chi + 0.3141) < 1e-4,
         "Fig. 1 left: b = 3/4, b' = 9/16, beta' != 0, chi = %.6f (seed: 0)", t.chi);

  /* sigma = 1: (beta b) is the seed's Eq. (beta) */
  double g = 2.7, cm = 1.9, a = 0.3, p = 0.65, q = 0.35;
  for (int d = 1; d <= 3; d++) {
    dsmc_theory_tail_wn(d, 1, a, 0.4, g, &t);
    tap_near(t.beta_b, sqrt(d * (d + 1) / (p * q * g)), EXACT_TOL, "WN sigma = 1: (beta b) of Eq. beta");
    tap_near(t.chi, -0.1 + (d - 1) * q * q / (2 * (1 - q * q)), EXACT_TOL,
             "WN sigma = 1: chi of the large-c analysis");
    tap_near(t.chi_seed, -0.1 - (d - 1) * q * q / (2 * (1 - q * q)), EXACT_TOL,
             "WN sigma = 1: the seed's Eq. chi beside it");
    tap_ok(t.beta_prime_zero, "WN sigma = 1: beta' = 0");
    dsmc_theory_tail_nf(d, 1, a, 1.2, 0.5, g, cm, &t);
    tap_near(t.beta_b, (d + 1) * cm / (p * q * g), EXACT_TOL, "NF sigma = 1: (beta b) of Eq. beta");
    tap_ok(t.chi == -0.5 + (d - 1) * q * q / (1 - q * q) && t.chi_seed == t.chi,
           "NF sigma = 1: chi of Eq. chi (analysis and seed agree)");
  }
  dsmc_theory_tail_wn(3, 2, a, 0.4, g, &t);
  tap_near(t.chi, -1 - 0.1, EXACT_TOL, "WN sigma > 1: chi = (1-d)/2 - nu/4");
  dsmc_theory_tail_nf(3, 2, a, 1.2, 0.5, g, cm, &t);
  tap_near(t.chi, -2 - 0.5, EXACT_TOL, "NF sigma > 1: chi = 1 - d - theta");
  dsmc_theory_tail_wn(1, -0.5, a, 0.4, g, &t);
  tap_ok(t.regime == DSMC_THEORY_SIGMA_1 && t.beta_prime_zero,
         "d = 1: sigma is irrelevant, no c^b' correction");
  dsmc_theory_tail_wn(2, 1, 0, 1, g, &t);
  tap_near(t.chi, -1.0 / 12, EXACT_TOL, "WN hard disks, alpha = 0: chi = -1/12");
  tap_near(t.chi - t.chi_seed, 1.0 / 3, EXACT_TOL, "... 1/3 above the seed's -5/12");

  tap_ok(dsmc_theory_tail_wn(2, 1, 0.5, -2.5, g, &t) == DSMC_EUNSTABLE && isnan(t.beta),
         "b < 0 reported (DSMC_EUNSTABLE), not turned into numbers");
  tap_ok(dsmc_theory_tail_nf(2, 1, 0.5, 0.5, 1.5, g, cm, &t) == DSMC_ERANGE,
         "b = 0: stretched-exponential formulas do not apply (DSMC_ERANGE)");
  tap_ok(dsmc_theory_tail_wn(2, 1, 1.0, 1, g, &t) == DSMC_ERANGE, "alpha = 1: no inelastic tail");
}

/* ---------------------------------------------------------------------- */
static void test_roots_exact(void) {
  dsmc_theory_root r;
  int st;
  for (double a = 0; a <= 0.9; a += 0.3) {
    st = dsmc_theory_root_wn(1, 1, a, &r);
    /* the d = 1 equations are polynomials in p^s, q^s: 1e-12 is Brent's stop */
    tap_ok(!st && fabs(r.s - 3) < 1e-11 && fabs(r.a - 2) < 1e-11, "d = 1 WN: s* = 3, f ~ c^-2 (alpha %.1f)", a);
    st = dsmc_theory_root_nf(1, 1, a, 1, 1, &r);
    tap_ok(!st && fabs(r.s - 3) < 1e-11 && fabs(r.a - 4) < 1e-11, "d = 1 NF theta = 1: s* = 3, f ~ c^-4 (alpha %.1f)", a);
    st = dsmc_theory_root_source(1, 1, a, 0.5, &r);
    tap_ok(!st && fabs(r.s - 1) < 1e-11 && fabs(r.a - 2.5) < 1e-11, "d = 1 source: s* = 1, h ~ c^-(2+nu) (alpha %.1f)", a);
  }
  st = dsmc_theory_root_wn(2, 1, 0, &r);
  tap_ok(!st && fabs(r.s - 4) < 1e-10, "d = 2, sigma = 1, alpha = 0: WN s* = 4 (%.12g)", r.s);
  st = dsmc_theory_root_nf(2, 1, 0, 1, 1, &r);
  tap_ok(!st && fabs(r.s - 4) < 1e-10, "d = 2, sigma = 1, alpha = 0: NF s* = 4 (%.12g)", r.s);

  /* alpha = 1 exactly: both sides of TE vanish at s = 2, nothing else */
  st = dsmc_theory_root_wn(3, 1, 1, &r);
  tap_ok(st == DSMC_ENUMERIC && r.why == DSMC_THEORY_ROOT_ELASTIC && isnan(r.s), "WN alpha = 1: no root, reported");
  st = dsmc_theory_root_nf(2, 1, 1, 1, 1, &r);
  tap_ok(st == DSMC_ENUMERIC && r.why == DSMC_THEORY_ROOT_ELASTIC, "NF alpha = 1: no root, reported");
  st = dsmc_theory_root_source(2, 1, 1, 0, &r);
  tap_ok(st == DSMC_ENUMERIC && r.why == DSMC_THEORY_ROOT_ELASTIC, "source alpha = 1: no root, reported");
  /* 1 - alpha = 1e-8: s*_NF ~ 1/q ~ 3e8 > DSMC_THEORY_S_MAX */
  st = dsmc_theory_root_nf(2, 1, 1 - 1e-8, 1, 1, &r);
  tap_ok(st == DSMC_ENUMERIC && r.why == DSMC_THEORY_ROOT_LIMIT, "NF 1 - alpha = 1e-8: bracket limit reported");
  st = dsmc_theory_root_nf(3, 1, 0.5, 2, 10.0, &r);
  tap_ok(st == DSMC_ENUMERIC && r.why == DSMC_THEORY_ROOT_NO_CROSSING, "NF Gamma = 10: no crossing, reported");
  /* Gamma < 1 lowers the right-hand side: the physical root moves up */
  dsmc_theory_root r1;
  dsmc_theory_root_nf(3, 1, 0.5, 1, 1, &r1);
  st = dsmc_theory_root_nf(3, 1, 0.5, 0.5, 0.8, &r);
  tap_ok(!st && r.s > r1.s && fabs(r.a - (r.s + 3 - 0.5)) < 1e-12, "NF Gamma = 0.8: s* above Gamma = 1's, a = s* + d + theta - 1");
}

/* G(s*) ~ 0, s* > 2, and s* is the largest root: G < 0 beyond it, G > 0
 * just below (and, NF theta = 1, on all of (2, s*)). */
static void test_roots_grid(void) {
  int fail_wn = 0, fail_nf = 0, fail_src = 0, n = 0;
  double prev_wn[2] = {0, 0}, prev_nf[2] = {0, 0};
  for (int di = 0; di < 2; di++) {
    int d = 2 + di;
    double sigmas[] = {1, 0, -0.5};
    for (size_t si = 0; si < 3; si++) {
      double sigma = sigmas[si];
      prev_wn[di] = prev_nf[di] = 0;
      for (int k = 0; k <= 99; k++) {
        double alpha = 0.01 * k, g, gl, gh, gm;
        dsmc_theory_root r;
        n++;
        /* WN */
        int st = dsmc_theory_root_wn(d, sigma, alpha, &r);
        dsmc_theory_te_wn(d, sigma, alpha, r.s * (1 - 1e-6), &gl);
        dsmc_theory_te_wn(d, sigma, alpha, r.s * 2, &gh);
        g = r.residual;
        if (st || !(r.s > 2) || !(fabs(g) < RESIDUAL_TOL) || !(gl > 0) || !(gh < 0) ||
            !(r.s > prev_wn[di]) || fabs(r.a - (r.s + d - 2)) > 1e-12) {
          if (!fail_wn++) tap_diag("WN fails at d=%d sigma=%g alpha=%g: st=%d s=%g", d, sigma, alpha, st, r.s);
        }
        prev_wn[di] = r.s;
        /* NF, theta = 1 */
        st = dsmc_theory_root_nf(d, sigma, alpha, 1, 1, &r);
        dsmc_theory_te_nf(d, sigma, alpha, 1, r.s * (1 - 1e-6), &gl);
        dsmc_theory_te_nf(d, sigma, alpha, 1, r.s * 2, &gh);
        dsmc_theory_te_nf(d, sigma, alpha, 1, 0.5 * (2 + r.s), &gm);
        g = r.residual;
        if (st || !(r.s > 2) || !(fabs(g) < RESIDUAL_TOL) || !(gl > 0) || !(gh < 0) || !(gm > 0) ||
            !(r.s > prev_nf[di])) {
          if (!fail_nf++) tap_diag("NF fails at d=%d sigma=%g alpha=%g: st=%d s=%g", d, sigma, alpha, st, r.s);
        }
        prev_nf[di] = r.s;
        /* energy source */
        st = dsmc_theory_root_source(d, sigma, alpha, 0, &r);
        dsmc_theory_lambda(d, sigma, alpha, r.s * 0.999, &gl);
        dsmc_theory_lambda(d, sigma, alpha, r.s * 1.001, &gh);
        if (st || !(r.s > 0 && r.s < 2) || !(fabs(r.residual) < RESIDUAL_TOL) || !(gl < 0) || !(gh > 0)) {
          if (!fail_src++) tap_diag("source fails at d=%d sigma=%g alpha=%g: st=%d s=%g", d, sigma, alpha, st, r.s);
        }
      }
    }
  }
  tap_ok(!fail_wn, "WN: non-trivial root, s* > 2, G(s*) ~ 0, sign change, increasing in alpha (%d cases, %d bad)", n, fail_wn);
  tap_ok(!fail_nf, "NF theta = 1: s* > 2, G(s*) ~ 0, G > 0 on (2, s*), increasing in alpha (%d cases, %d bad)", n, fail_nf);
  tap_ok(!fail_src, "source: unique root in (0, 2), lambda changes sign (%d cases, %d bad)", n, fail_src);

  dsmc_theory_root r;
  int st = dsmc_theory_root_nf(3, 1, 0.9, 1, 1, &r);
  tap_diag("s*_NF(d = 3, sigma = 1, alpha = 0.9) = %.10g after %d lambda evaluations", r.s, r.evaluations);
  st |= dsmc_theory_root_nf(2, 1, 0.99, 1, 1, &r);
  tap_ok(!st && r.s > 200, "NF near alpha = 1: brackets grow (d = 2, alpha = 0.99: s* = %.6g)", r.s);
}

/* ---------------------------------------------------------------------- */
static void test_maxwell(void) {
  dsmc_theory_maxwell m;
  /* doc/theory.md quotes these values to 6 digits: 5e-6 is half their last digit */
  int st = dsmc_theory_maxwell_moments(3, 0, 0.5, &m);
  tap_ok(!st && fabs(m.A - 0.3859375) < EXACT_TOL && fabs(m.B - 0.2734375) < EXACT_TOL,
         "d = 3, alpha = 1/2, sigma = 0: A = 0.3859375, B = 0.2734375");
  tap_near(m.R_hcs, 2.01149, 5e-6, "... R_HCS");
  tap_near(m.R_wn, 1.78812, 5e-6, "... R_WN");
  tap_near(m.a2_wn, 3 * m.R_wn / 5 - 1, EXACT_TOL, "... a2 = d R/(d+2) - 1");
  dsmc_theory_maxwell_moments(3, 1, 0.5, &m);
  tap_near(m.R_hcs, 2.14286, 5e-6, "sigma = 1: R_HCS");
  tap_near(m.R_wn, 1.81159, 5e-6, "sigma = 1: R_WN");
  st = dsmc_theory_maxwell_moments(1, 0, 0, &m);
  tap_ok(!st && fabs(m.R_wn - 27.0 / 7) < EXACT_TOL, "d = 1, alpha = 0, WN: R = 27/7");
  tap_ok(!m.hcs_finite && isnan(m.R_hcs), "d = 1: cooling state has infinite <c^4>, flagged");
  dsmc_theory_maxwell_moments(4, 0.3, 1, &m);
  tap_near(m.R_hcs, 1.5, EXACT_TOL, "alpha = 1: R = (d+2)/d, the Gaussian");
  st = dsmc_theory_maxwell_moments(1, 0, 1, &m);
  tap_ok(st == DSMC_ENUMERIC, "d = 1, alpha = 1: nothing relaxes, reported");
}

/* The Maxwellian pi^(-d/2) exp(-c^2): <c^2> = d/2 (thermal speed 1), <c^4> =
 * d(d+2)/4, <|c|> = 2/sqrt(pi) in d = 3 and sqrt(pi)/2 in d = 2; the
 * relative speed of two particles is a Maxwellian of twice the variance, so
 * <<g^2>> = d and <<g^s>> = 2^(s/2) <c^s>. */
static void test_maxwellian_moments(void) {
  double c, g;
  int ok = 1;
  for (int d = 1; d <= 4; d++) {
    ok &= !dsmc_theory_maxwell_c_moment(d, 2, &c) && relerr(c, d / 2.0) < EXACT_TOL;
    ok &= !dsmc_theory_maxwell_c_moment(d, 4, &c) && relerr(c, d * (d + 2) / 4.0) < EXACT_TOL;
    ok &= !dsmc_theory_maxwell_g_moment(d, 2, &g) && relerr(g, d) < EXACT_TOL;
    ok &= !dsmc_theory_maxwell_g_moment(d, 0, &g) && g == 1;
  }
  tap_ok(ok, "Maxwellian <c^2> = d/2, <c^4> = d(d+2)/4, <<g^2>> = d, <<g^0>> = 1 (d = 1..4)");
  dsmc_theory_maxwell_c_moment(3, 1, &c);
  tap_near(c, 2 / sqrt(M_PI), EXACT_TOL, "d = 3: <|c|> = 2/sqrt(pi)");
  dsmc_theory_maxwell_c_moment(2, 1, &c);
  dsmc_theory_maxwell_g_moment(2, 1, &g);
  tap_near(g, M_SQRT2 * sqrt(M_PI) / 2, EXACT_TOL, "d = 2: <<g>> = sqrt(2) sqrt(pi)/2");
  tap_ok(dsmc_theory_maxwell_g_moment(2, -2, &g) == DSMC_EINVAL &&
             dsmc_theory_maxwell_c_moment(3, -3.5, &c) == DSMC_EINVAL &&
             dsmc_theory_maxwell_g_moment(2, NAN, &g) == DSMC_EINVAL &&
             dsmc_theory_maxwell_g_moment(2, 1, NULL) == DSMC_EINVAL,
         "s <= -d (divergent), NaN and NULL are rejected");
  tap_ok(dsmc_theory_maxwell_g_moment(2, 1e4, &g) == DSMC_ENUMERIC, "an overflow is reported");
}

int main(void) {
  test_arguments();
  test_maxwellian_moments();
  test_gsl_handler();
  test_beta();
  test_closed_forms();
  test_paths_agree();
  test_stability_and_tails();
  test_roots_exact();
  test_roots_grid();
  test_maxwell();
  return tap_done();
}
