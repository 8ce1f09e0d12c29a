/* Forcings applied by their exact flows (no splitting).
 *
 * 1. The inline ziggurat Gaussian (dsmc-sdk.h): mean, variance, fourth
 *    moment and the tail fraction beyond the base layer's r = 3.4426 (the
 *    tail algorithm) against N(0,1), 4 sigma of their sampling errors; the
 *    lazy flow's exponential ziggurat and buffered Gaussians likewise, with
 *    the independence of the two deviates each 64-bit draw gives.
 * 2. White noise on 3D Maxwell molecules (alpha = 0.5, sigma = 0): the flow
 *    is applied exactly per particle when touched, so the stationary
 *    R = <c^4>/<c^2>^2 has no time-step term: at step lengths 0.02 and 2
 *    (100x apart) it equals the exact R_WN = (B + 2(d+2) lambda_2/d)/A =
 *    1.78812, 4 batch-mean standard errors, and the two agree with each
 *    other (4 combined standard errors); no forcing sub-step is taken.
 * 3. Energy balance identity, exact to rounding, for each exact flow:
 *    physical <v^2>(t) - <v^2>(0) = energy_injected - energy_lost.
 * 4. nf theta = 1 and the Gaussian thermostat on the same Maxwell gas both
 *    sample the homogeneous cooling state, R_HCS = B / (A - 2 lambda_2) =
 *    2.01149 (4 standard errors each).
 * 5. White noise on hard disks (nu = 1, the majorant needs the margin):
 *    no candidate exceeded its bound, the injected power equals
 *    2 d D (1 - 1/N) (4 sigma of its martingale fluctuation), and the
 *    steady <c^4> agrees with the split scheme at a small dt (4 combined
 *    standard errors). */
#include "energy-identity.h"
#include "tap.h"
#include "test-forcing-util.h"
#include "testutil.h"

#include <dsmc-sdk.h>
#include <gsl/gsl_cdf.h>

#include "flows/lazy-forcing.h" /* internal: compiled into this test */

static void gaussian_check(void) {
  gsl_rng *r = dsmc_rng_stream(7, 0);
  const long n = 2000000;
  double s1 = 0, s2 = 0, s4 = 0, tail = 0;
  for (long k = 0; k < n; k++) {
    double x = dsmc_rng_gaussian(r);
    s1 += x, s2 += x * x, s4 += x * x * x * x;
    tail += fabs(x) > 3.442619855899;
  }
  gsl_rng_free(r);
  double pt = 2 * gsl_cdf_ugaussian_Q(3.442619855899);
  tap_near(s1 / n, 0, 4 * sqrt(1.0 / n), "ziggurat: mean 0");
  tap_near(s2 / n, 1, 4 * sqrt(2.0 / n), "ziggurat: variance 1");
  tap_near(s4 / n, 3, 4 * sqrt(96.0 / n), "ziggurat: <x^4> = 3");
  tap_near(tail / n, pt, 4 * sqrt(pt / n), "ziggurat: tail beyond r");
}

/* The lazy flow's exponential ziggurat (the gaps between candidates) and
 * its buffered Gaussians: moments and tails against Exp(1) and N(0, 1),
 * 4 sigma of their sampling errors.  Both take two deviates from each 64-bit
 * draw (24-bit uniforms, slots 2m and 2m + 1 before the slow draws): the
 * pairs are checked for independence, <x y> = 0 and <x^2 y^2> = 1 for the
 * Gaussians (Var(x y) = 1, Var(x^2 y^2) = 9 - 1 = 8) and
 * <(x - 1)(y - 1)> = 0 for the exponentials (variance 1). */
static void lazy_deviates_check(void) {
  dsmc_lazy lz = {.rng = dsmc_rng_stream(9, 0)};
  const long blocks = 10000, n = blocks * DSMC_LAZY_BUF, pairs = n / 2;
  const double r = 7.69711747013105; /* the base layer's edge */
  const double gr = 3.442619855899;  /* the Gaussian's */
  double e1 = 0, e2 = 0, e3 = 0, tail = 0, g1 = 0, g2 = 0, g4 = 0, gt25 = 0, gtr = 0;
  double gxy = 0, gxy2 = 0, exy = 0;
  for (long b = 0; b < blocks; b++) {
    dsmc__lazy_fill_expo(&lz);
    dsmc__lazy_fill_gauss(&lz);
    for (int k = 0; k < DSMC_LAZY_BUF; k++) {
      double x = lz.expo[k], y = lz.gauss[k];
      e1 += x, e2 += x * x, e3 += x * x * x, tail += x > r;
      g1 += y, g2 += y * y, g4 += y * y * y * y;
      gt25 += fabs(y) > 2.5, gtr += fabs(y) > gr;
    }
    for (int k = 0; k < DSMC_LAZY_BUF; k += 2) {
      double x = lz.gauss[k], y = lz.gauss[k + 1];
      gxy += x * y, gxy2 += x * x * y * y;
      exy += (lz.expo[k] - 1) * (lz.expo[k + 1] - 1);
    }
  }
  gsl_rng_free(lz.rng);
  double pt = exp(-r);
  /* Exp(1): <x^k> = k!, so Var(x) = 1, Var(x^2) = 20, Var(x^3) = 684 */
  tap_near(e1 / n, 1, 4 * sqrt(1.0 / n), "exponential ziggurat: mean 1");
  tap_near(e2 / n, 2, 4 * sqrt(20.0 / n), "exponential ziggurat: <x^2> = 2");
  tap_near(e3 / n, 6, 4 * sqrt(684.0 / n), "exponential ziggurat: <x^3> = 6");
  tap_near(tail / n, pt, 4 * sqrt(pt / n), "exponential ziggurat: tail beyond r");
  tap_near(g1 / n, 0, 4 * sqrt(1.0 / n), "buffered Gaussians: mean 0");
  tap_near(g2 / n, 1, 4 * sqrt(2.0 / n), "buffered Gaussians: variance 1");
  tap_near(g4 / n, 3, 4 * sqrt(96.0 / n), "buffered Gaussians: <x^4> = 3");
  double p25 = 2 * gsl_cdf_ugaussian_Q(2.5), pr = 2 * gsl_cdf_ugaussian_Q(gr);
  tap_near(gt25 / n, p25, 4 * sqrt(p25 * (1 - p25) / n), "buffered Gaussians: P(|x| > 2.5)");
  tap_near(gtr / n, pr, 4 * sqrt(pr * (1 - pr) / n), "buffered Gaussians: tail beyond r");
  tap_near(gxy / pairs, 0, 4 * sqrt(1.0 / pairs), "buffered Gaussians, one draw's pair: <x y> = 0");
  tap_near(gxy2 / pairs, 1, 4 * sqrt(8.0 / pairs),
           "buffered Gaussians, one draw's pair: <x^2 y^2> = 1");
  tap_near(exy / pairs, 0, 4 * sqrt(1.0 / pairs),
           "exponentials, one draw's pair: <(x - 1)(y - 1)> = 0");
}

/* Maxwell d = 3, alpha = 0.5, sigma = 0: A, B, lambda_2 of the exact moments. */
static const double A_ = 0.3859375, B_ = 0.2734375, L2_ = 0.125;

static void maxwell_R(const char *name, const char *forcing, double step, double *R, double *se,
                      int seed) {
  char scene[512];
  snprintf(scene, sizeof scene,
           "[system]\ndim = 3\nparticles = 10000\nseed = %d\n[kernel maxwell]\nalpha = 0.5\n"
           "sigma = 0\n%s[run]\nduration = 1\ndt = %g\n",
           seed, forcing, step);
  dsmc_sim *sim = test_sim(scene);
  int st = dsmc_sim_step(sim, 20);
  tf_series m = {0};
  const double s[2] = {2, 4};
  /* one sample per unit time whatever the step */
  long every = step < 1 ? lround(1 / step) : 1, steps = lround(400 / step);
  for (long k = 1; !st && k <= steps; k++) {
    st = dsmc_sim_step(sim, step);
    if (k % every) continue;
    double c[2];
    dsmc_sim_moments(sim, s, 2, c);
    tf_push(&m, c[1] / (c[0] * c[0]));
  }
  dsmc_work w;
  dsmc_sim_work(sim, &w);
  tap_ok(st == 0 && w.forcing_calls == 0, "%s, step %g: ran with no forcing sub-step (%s)", name,
         step, st ? dsmc_sim_errmsg(sim) : "ok");
  *R = tf_mean(&m), *se = tf_batch_err(&m, 10);
  tf_free(&m);
  dsmc_sim_free(sim);
}

static void balance(const char *scene, const char *what) {
  dsmc_sim *sim = test_sim(scene);
  dsmc_state a, b;
  dsmc_sim_state(sim, &a);
  int st = dsmc_sim_step_collisions(sim, 20);
  dsmc_sim_state(sim, &b);
  tf_energy e = tf_energy_sides(&a, &b);
  tap_ok(st == 0 && tf_energy_holds(e),
         "%s: d<v^2> = %.12g, injected - lost = %.12g (injected %.6g)", what, e.dE, e.bal,
         b.energy_injected);
  dsmc_sim_free(sim);
}

static void hard_disks(int split, double *c4, double *se, dsmc_work *w, double *inj, double *t) {
  char scene[512];
  snprintf(scene, sizeof scene,
           "[system]\ndim = 2\nparticles = 4000\nseed = 5\n[kernel hard]\nalpha = 0.5\n"
           "[forcing wn]\nD = 0.0748\n[run]\nduration = 1\ndt = 0.01\nflows = %s\n",
           split ? "split" : "exact");
  dsmc_sim *sim = test_sim(scene);
  int st = dsmc_sim_step_collisions(sim, 20);
  dsmc_state a, b;
  dsmc_sim_state(sim, &a);
  tf_series m = {0};
  const double s4 = 4;
  for (int k = 0; !st && k < 300; k++) {
    st = dsmc_sim_step_collisions(sim, 0.5);
    double c;
    dsmc_sim_moments(sim, &s4, 1, &c);
    tf_push(&m, c);
  }
  dsmc_sim_state(sim, &b);
  tap_ok(st == 0, "hard disks, %s: run (%s)", split ? "split" : "exact",
         st ? dsmc_sim_errmsg(sim) : "ok");
  dsmc_sim_work(sim, w);
  *inj = b.energy_injected - a.energy_injected;
  *t = b.time - a.time;
  *c4 = tf_mean(&m), *se = tf_batch_err(&m, 10);
  tf_free(&m);
  dsmc_sim_free(sim);
}

int main(void) {
  gaussian_check();
  lazy_deviates_check();

  const int d = 3;
  double Rwn = (B_ + 2 * (d + 2) * L2_ / d) / A_, Rhcs = B_ / (A_ - 2 * L2_);
  tap_near(Rwn, 1.78812, 1e-5, "R_WN (exact) = 1.78812");
  tap_near(Rhcs, 2.01149, 1e-5, "R_HCS (exact) = 2.01149");
  double R1, e1, R2, e2;
  const char *wn = "[forcing wn]\nD = 0.03125\n";
  maxwell_R("wn", wn, 0.02, &R1, &e1, 11);
  maxwell_R("wn", wn, 2.0, &R2, &e2, 12);
  tap_diag("WN Maxwell: R(step 0.02) = %.5f +- %.5f, R(step 2) = %.5f +- %.5f, exact %.5f", R1,
           e1, R2, e2, Rwn);
  tap_near(R1, Rwn, 4 * e1, "WN Maxwell, step 0.02: R = exact R_WN (no dt term)");
  tap_near(R2, Rwn, 4 * e2, "WN Maxwell, step 2: R = exact R_WN (no dt term)");
  tap_near(R1, R2, 4 * hypot(e1, e2), "WN Maxwell: R independent of the step");

  double Rn, en, Rg, eg;
  maxwell_R("nf theta = 1", "[forcing nf]\ngamma = 0.2\ntheta = 1\n", 0.5, &Rn, &en, 13);
  maxwell_R("gaussian", "[forcing gaussian]\n", 0.5, &Rg, &eg, 14);
  tap_diag("HCS: nf theta=1 R = %.5f +- %.5f, thermostat R = %.5f +- %.5f, exact %.5f", Rn, en, Rg,
           eg, Rhcs);
  tap_near(Rn, Rhcs, 4 * en, "nf theta = 1 (exact scale flow): R = R_HCS");
  tap_near(Rg, Rhcs, 4 * eg, "Gaussian thermostat (exact): R = R_HCS");

  const char *head = "[system]\ndim = %d\nparticles = 3000\nseed = 3\n[kernel %s]\nalpha = 0.5\n"
                     "%s[run]\nduration = 1\ndt = 0.1\n";
  char sc[512];
  snprintf(sc, sizeof sc, head, 3, "maxwell", "[forcing wn]\nD = 0.03125\n");
  balance(sc, "wn, maxwell d=3");
  snprintf(sc, sizeof sc, head, 2, "hard", "[forcing wn]\nD = 0.0748\n");
  balance(sc, "wn, hard d=2");
  snprintf(sc, sizeof sc, head, 2, "hard", "[forcing nf]\ngamma = 0.3\ntheta = 1\n");
  balance(sc, "nf theta=1, hard d=2");
  snprintf(sc, sizeof sc, head, 3, "maxwell", "[forcing gaussian]\n");
  balance(sc, "thermostat, maxwell d=3");
  snprintf(sc, sizeof sc, head, 2, "hard", "[forcing gaussian]\n");
  balance(sc, "thermostat, hard d=2");

  double c4x, ex, c4s, es, injx, tx, injs, ts;
  dsmc_work wx, ws;
  hard_disks(0, &c4x, &ex, &wx, &injx, &tx);
  hard_disks(1, &c4s, &es, &ws, &injs, &ts);
  tap_ok(wx.over_bound == 0 && wx.flow_touches > 0 && wx.forcing_calls == 0,
         "hard disks, exact: over_bound = %llu (touches %llu, flushes %llu, sub-steps %llu)",
         (unsigned long long)wx.over_bound, (unsigned long long)wx.flow_touches,
         (unsigned long long)wx.flow_flushes, (unsigned long long)wx.forcing_calls);
  const double D = 0.0748, N = 4000;
  double power = 2 * 2 * D * (1 - 1 / N);
  /* martingale part of the injection: 2 sum_i int v_i.dW_i / N, variance
   * 8 D <v^2> t / N with <v^2> ~ 1 (v0 ~ 1 at this D) */
  double sd = sqrt(8 * D * 1.2 * tx / N) / tx;
  tap_near(injx / tx, power, 4 * sd, "hard disks, exact: injected power = 2 d D (1 - 1/N)");
  tap_diag("hard disks: <c^4> exact %.5f +- %.5f, split(dt = 0.01) %.5f +- %.5f", c4x, ex, c4s, es);
  tap_near(c4x, c4s, 4 * hypot(ex, es), "hard disks: steady <c^4> exact = split at small dt");
  return tap_done();
}
