/* Energy source at infinity, d = 1, Maxwell molecules (alpha = 0.5): between
 * the bulk and V the speed distribution falls as c^-2 (the seed's
 * h ~ c^-(2+nu), s* = 1; in d = 1 the Cauchy law is an exact stationary law
 * of the collision operator, doc/theory.md).  rate = 2e-4 per particle, V = 100
 * (physical): in the steady state V ~ 30 v0 and the bulk width ~ 0.02 v0, so
 * the fit window c in [0.1, 3] lies well inside the power-law range.
 * The exponent is fitted (least squares of ln f on ln c, Poisson weights)
 * on each of 10 consecutive blocks of the run, each with its own histogram
 * (dsmc_hist_*); the mean over blocks and its standard error give the
 * measurement, which must be within 4 standard errors of -2. */
#include "tap.h"
#include "test-forcing-util.h"
#include "testutil.h"

int main(void) {
  dsmc_sim *sim = test_sim("[system]\ndim = 1\nparticles = 20000\nseed = 13\n"
                           "[kernel maxwell]\nalpha = 0.5\n"
                           "[forcing source]\nrate = 2e-4\nV = 100\n"
                           "[run]\nduration = 1\ndt = 0.1\n");
  int st = dsmc_sim_step(sim, 30);
  tf_series slopes = {0}, lv0 = {0};
  for (int b = 0; !st && b < 10; b++) {
    dsmc_hist *h;
    dsmc_hist_new(1, 0.001, 1000, 5, &h);
    for (int m = 0; !st && m < 400; m++) {
      st = dsmc_sim_step(sim, 0.5);
      dsmc_hist_accumulate(h, sim);
      dsmc_state s;
      dsmc_sim_state(sim, &s);
      tf_push(&lv0, s.log_v0);
    }
    tf_push(&slopes, tf_hist_slope(h, 0.1, 3.2));
    dsmc_hist_free(h);
  }
  tap_ok(st == 0, "run (%s)", st ? dsmc_sim_errmsg(sim) : "ok");
  double m = tf_mean(&slopes), e = 0;
  for (size_t k = 0; k < slopes.n; k++) e += pow(slopes.x[k] - m, 2);
  e = sqrt(e / (slopes.n - 1) / slopes.n);
  tap_diag("steady <ln v0> = %.4g: V / v0 = %.3g", tf_mean(&lv0), 100 / exp(tf_mean(&lv0)));
  tap_diag("tail exponent over c in [0.1, 3.2]: %.4f +- %.4f (10 blocks)", m, e);
  tap_near(m, -2, 4 * e, "f(c) ~ c^-2 between bulk and V");
  tap_ok(e < 0.05, "exponent measured to better than 0.05 (%.3g)", e);
  tf_free(&slopes);
  tf_free(&lv0);
  dsmc_sim_free(sim);
  return tap_done();
}
