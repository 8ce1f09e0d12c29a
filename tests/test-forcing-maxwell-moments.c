/* Maxwell molecules (nu = 0) under the Gaussian thermostat and under white
 * noise: the stationary <c^4> against the exact closed moment equations
 * (doc/theory.md):
 *   dm4/dt = -A m4 + B m2^2,  A = 2p(1+q) B2 - 2p^2 (1+q^2) B4,
 *   B = 2p^2 B2 + (4p^2/d)(B2 - B4) - 2p^2 B4 (1 - q^2 (1 + 2/d)),
 *   R_HCS = B / (A - 2 lambda_2),  R_WN = (B + 2(d+2) lambda_2 / d) / A,
 * with R = m4 / m2^2 = <c^4> / (d/2)^2.  Cases: d = 2, 3, several alpha and
 * sigma (kept where the HCS <c^4> is not dominated by its power-law tail:
 * R_HCS <= 2.5; at alpha = 0.3, d = 2, sigma = 1, R = 5.8 and N = 1e4 under-
 * samples the tail by 20%), and d = 1 under WN (the HCS fourth moment is infinite in d = 1:
 * test-forcing-cauchy-1d checks that state by its shape instead).
 * <c^4> is averaged over snapshots of one run (after a relaxation of
 * 8 / (relaxation rate of m4)); its error is from 10 batch means and the
 * tolerance is 4 of those errors.  The Gaussian thermostat has no time-step
 * error; WN uses dt = 0.02 collision times, whose O(dt^2) bias
 * (test-forcing-splitting) is below 1e-4 relative. */
#include "tap.h"
#include "test-forcing-util.h"
#include "testutil.h"

static void closed(int d, double alpha, double sigma, double *A, double *B, double *lam2) {
  double p = 0.5 * (1 + alpha), q = 1 - p;
  double B2 = tf_beta(d, sigma + 2), B4 = tf_beta(d, sigma + 4);
  *A = 2 * p * (1 + q) * B2 - 2 * p * p * (1 + q * q) * B4;
  *B = 2 * p * p * B2 + (4 * p * p / d) * (B2 - B4) - 2 * p * p * B4 * (1 - q * q * (1 + 2.0 / d));
  *lam2 = 2 * p * q * B2;
}

static void run_case(int d, double alpha, double sigma, int wn, size_t n, double length) {
  double A, B, lam2;
  closed(d, alpha, sigma, &A, &B, &lam2);
  double R = wn ? (B + 2 * (d + 2) * lam2 / d) / A : B / (A - 2 * lam2);
  double relax = wn ? A : A - 2 * lam2; /* decay rate of m4 towards R m2^2 */
  double tc = 1 / tf_beta(d, sigma);    /* collision time */
  char scene[1024];
  /* WN: D such that the steady v0 = 1, 2 d D = lambda_2 <v^2> N/(N-1) */
  char fsec[128];
  if (wn) snprintf(fsec, sizeof fsec, "[forcing wn]\nD = %.10g\n", lam2 * 0.5 * d / (2 * d));
  else snprintf(fsec, sizeof fsec, "[forcing gaussian]\n");
  snprintf(scene, sizeof scene,
           "[system]\ndim = %d\nparticles = %zu\nseed = 11\n[kernel maxwell]\nalpha = %g\n"
           "sigma = %g\n%s[run]\nduration = 1\ndt = %g\n",
           d, n, alpha, sigma, fsec, wn ? 0.02 * tc : 0.5 * tc);
  dsmc_sim *sim = test_sim(scene);
  int st = dsmc_sim_step(sim, 8 / relax);
  tf_series m4 = {0};
  const double s4 = 4;
  double every = 0.5 * tc;
  for (double t = 0; !st && t < length / relax; t += every) {
    st = dsmc_sim_step(sim, every);
    double c4;
    dsmc_sim_moments(sim, &s4, 1, &c4);
    tf_push(&m4, c4);
  }
  tap_ok(st == 0, "d=%d alpha=%g sigma=%g %s: run (%s)", d, alpha, sigma, wn ? "wn" : "gaussian",
         st ? dsmc_sim_errmsg(sim) : "ok");
  double want = R * 0.25 * d * d, got = tf_mean(&m4), err = tf_batch_err(&m4, 10);
  tap_diag("  R exact %.6g, DSMC %.6g +- %.2g (%zu snapshots, N = %zu)", R, got / (0.25 * d * d),
           err / (0.25 * d * d), m4.n, n);
  char name[128];
  snprintf(name, sizeof name, "  <c^4> = R (d/2)^2, d=%d alpha=%g sigma=%g %s", d, alpha, sigma,
           wn ? "wn" : "gaussian");
  tap_near(got, want, 4 * err, name);
  tf_free(&m4);
  dsmc_sim_free(sim);
}

int main(void) {
  /* the test's own formulas against the checked values of doc/theory.md */
  double A, B, lam2;
  closed(3, 0.5, 0, &A, &B, &lam2);
  tap_near(A, 0.3859375, 1e-12, "A (d=3, alpha=0.5, sigma=0)");
  tap_near(B, 0.2734375, 1e-12, "B (d=3, alpha=0.5, sigma=0)");
  tap_near(B / (A - 2 * lam2), 2.01149, 1e-5, "R_HCS (d=3, alpha=0.5, sigma=0)");
  tap_near((B + 2 * 5 * lam2 / 3) / A, 1.78812, 1e-5, "R_WN (d=3, alpha=0.5, sigma=0)");
  closed(1, 0, 0, &A, &B, &lam2);
  tap_near((B + 2 * 3 * lam2) / A, 27.0 / 7, 1e-12, "R_WN (d=1, alpha=0) = 27/7");

  struct { int d; double alpha, sigma; } cases[] = {
      {3, 0.5, 0}, {3, 0.5, 1}, {3, 0.8, 0.5}, {2, 0.8, 0}, {2, 0.6, 1}};
  for (size_t k = 0; k < sizeof cases / sizeof *cases; k++) {
    run_case(cases[k].d, cases[k].alpha, cases[k].sigma, 0, 10000, 60);
    run_case(cases[k].d, cases[k].alpha, cases[k].sigma, 1, 10000, 60);
  }
  run_case(1, 0.0, 0, 1, 10000, 200);
  run_case(1, 0.6, 0, 1, 10000, 200);
  return tap_done();
}
